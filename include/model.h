/* SPDX-License-Identifier: MIT */
/* model: the panel-spring-gearhead-motor-resistor system of the paper
 * (sections III-V) with gearhead losses as Modelica's LossyGear and Coulomb
 * friction; builds the ODE system from a design, runs one deployment and
 * reports the results.  It knows nothing about curses or output formats.
 *
 * Threads: every function here may run on many threads at once, each on
 * its own params and result (the Monte Carlo's and the worst case's
 * workers, the screen's jobs): no global state but the exact solver's
 * per-thread cache of its modes and the stop hook (model_stop_set), each
 * _Thread_local.
 *
 *   L di/dt + (R + R_ext) i + k_e n w = 0                       (full model)
 *   i = -k_e n w / (R + R_ext)                                  (reduced, L -> 0)
 *   (J_out + f n^2 J_r) dw/dt = k_s (th_pre - th) - F_out w - s T_out
 *                               - f n (F_r n w + s T_r - k_t i)
 *
 * with J_out = J_panel + J_gear, F_out = F_hinge + F_gear, T_out the output
 * side Coulomb torques and T_r the motor's, opposing the motion: s = sign(w)
 * (+1 deploying, -1 turning back).  The gear's power flow sets f: f = 1/eta_b
 * while the panel back-drives the motor (s tau_m > 0, the motor-side load
 * torque tau_m = J_r n dw/dt + F_r n w + s T_r - k_t i) and f = eta_f while
 * the motor side drives the output (s tau_m < 0); the switch is an event.
 *
 * At w = 0 the panel sticks (w held at 0; in the full model the current
 * still decays, L di/dt = -R_tot i) while the spring torque A = k_s (th_pre
 * - th) lies in the band the friction and the lossy gear can hold:
 *   n lo(-T_r - k_t i) - T_out <= A <= n hi(T_r - k_t i) + T_out,
 *   hi(x) = x/eta_b (x > 0) or eta_f x,  lo(x) = eta_f x (x > 0) or x/eta_b
 * (a gear at rest passes any output torque between eta_f n tau_m and
 * n tau_m / eta_b).  It breaks away forward or backward when A leaves the
 * band; sticking, breaking away and turning back are events.  Static
 * friction equals kinetic friction (the same T_out, T_r).
 */
#ifndef DEPLOYSIM_MODEL_H
#define DEPLOYSIM_MODEL_H

#include <stddef.h>
#include "model_params.h"

/* Run one deployment.  Returns DS_OK (a panel that does not deploy is still
 * DS_OK: see r->outcome) or DS_ERR_SOLVER with a message.  Under "auto"
 * (P->requested MODEL_AUTO) a full-model run the solver cannot finish is run
 * again with the reduced model (model_params_fall_back on a copy of P;
 * r->fell_back says so): the sampler then sees the rerun start again with
 * a sample at t = 0, so a sampler that keeps samples drops them there. */
ds_status model_run(const model_params *p, model_result *r, double dt,
                    model_sample_fn sample, void *user, diag *e);

/* A stop from outside a run (the screen's worker threads, whose studies
 * run the model without a sampler of their own): while a stop hook is set
 * on a thread, every run on that thread calls FN(T, USER) every few steps
 * with the simulated time T reached (a cheap call: a progress read-out may
 * keep T) and, once it returns non-zero, ends with DS_ERR_INTERRUPTED
 * ("stopped at t = ... s").  A study that starts threads of its own hands
 * them the hook of the thread that starts them (model_stop_get, then
 * model_stop_set in the new thread).  FN NULL: none (the default). */
void model_stop_set(model_stop hook);
model_stop model_stop_get(void);

/* The latch's contact torque at (TH, W) by the law above (the stop's
 * torque, positive, minus the pawl's once the panel has passed it,
 * ARMED): the impact figure's curve.  0 for a rigid latch. */
double model_latch_torque(const model_params *p, double th, double w, int armed);

/* The period 2 pi sqrt(J / (k + k_s)) of the panel on the stop, with the
 * smallest inertia J_out + eta_f n^2 J_r (0 for a rigid latch). */
double model_latch_period(const model_params *p);
/* The largest relative difference between the analytic Jacobian Rodas4
 * uses and central differences of the right-hand side, over every row and
 * the state columns, at state Y (theta, omega[, i]) moving in direction DIR
 * (+1, -1) with the gear back-driven: a test's check that the Jacobian has
 * every torque. */
double model_jacobian_check(const model_params *p, const double *y, int dir);

#endif
