/* SPDX-License-Identifier: MIT */
/* model_sys: the ODE system of the model's equations (model.h): the state
 * and its quadratures (model_sys_ctx), a mode's constants, the right-hand
 * side and its Jacobian, the latch's contact law (MSL ElastoBacklash), the
 * ground test's torques, the rest band and break-away, and the event
 * functions.  Internal to the model's rooms (model_event, model_ode,
 * model_exact, model); reentrant: all state is the caller's context. */
#ifndef DEPLOYSIM_MODEL_SYS_H
#define DEPLOYSIM_MODEL_SYS_H

#include <stddef.h>
#include "model_params.h"
#include "ode.h"

typedef struct model_sys_ctx {
    const model_params *p;
    int full;          /* 1: state i is integrated                         */
    int lossy;         /* the gear has losses: its mode matters            */
    size_t dim;        /* number of states, quadratures included          */
    size_t q_w2;       /* index of the integral of w^2                    */
    size_t q_path;     /* index of the integral of |w|                    */
    int q_i2;          /* index of the integral of i^2 (full model), or -1*/
    int q_gear;        /* index of the gear losses (lossy gearhead), or -1 */
    int q_air;         /* index of the air drag's work (k_air > 0), or -1 */
    int ground;        /* model_sys_ground_on(p): the ground torques are evaluated  */
    double k_rest;     /* with them: the rest band's stiffness            */
    double th_hint;    /* the angle a mode starts from (ground_rest_angle)*/
    int dir;           /* +1 deploying, -1 turning back, 0 stuck (w = 0)   */
    double f;          /* reflection factor: 1/eta_b back-driving, eta_f
                          when the motor side drives the output           */
    int backdrive;     /* 1 while the panel back-drives the motor          */
    /* constants of the right-hand side, set by model_sys_set_mode() */
    double s0;         /* k_s th_pre - dir T_out                           */
    double c_i;        /* reduced model: i = c_i w, c_i = -k_e n / R_tot    */
    double q0, q_w;    /* q = q0 + q_w w - k_t i: dir T_r and F_r n        */
    double fn;         /* f n                                              */
    double J_f;        /* J_out + f n^2 J_r                                */
    double inv_j;      /* 1 / J_f                                          */
    double e_w, e_i;   /* full model: di/dt = e_w w + e_i i                */
    double th_eq;      /* rest angle of the current motion (see model_sys_rest_gap)  */
    int eq_valid;      /* 1 if the motion can end at th_eq in this mode    */
    /* the latch (p->latch_path; see "the latch" below) */
    int latch;         /* the latch code runs                              */
    int compliant;     /* latch.stiffness > 0: the run goes on at the stop */
    int contacted;     /* the panel has reached the stop                   */
    int armed;         /* the pawl has engaged (the panel passed it)       */
    int in_cam;        /* inside the cam's travel, before the stop         */
    double th_pawl, th_cam; /* th_latch - free_play, th_latch - travel     */
    double T_out_now;  /* output-side Coulomb torque now: T_out, + the cam  */
    int q_latch;       /* index of the contact law's dissipation, or -1    */
    int q_cam;         /* index of the cam's work, or -1                   */
    double h_contact;  /* the step cap near a contact: 1/8 of its period   */
    int reg_stop, reg_pawl; /* each contact's piece of the law (LR_*)      */
} model_sys_ctx;

/* The law's pieces: apart (x <= 0); parted while x > 0 (tau_c + tau_d
 * <= 0: no pulling); tau_c + tau_c (tau_d >= tau_c, as at first contact);
 * tau_c + tau_d.  A contact's piece is fixed between events (the piece's
 * formula continues across its boundary within a step, and the boundary's
 * event restarts the solver with the next piece), so that no step
 * integrates across a kink and event states and quadratures are the
 * interpolant's of a smooth solution. */
enum { LR_APART, LR_PARTED, LR_2K, LR_KD };

/* MSL ElastoBacklash's law on piece REG at penetration X with rate XD: the
 * torque and its partial derivatives, and the power the law dissipates,
 * g = (tau - k x) xd (tau - k x is its non-elastic part; the elastic
 * energy is 1/2 k x^2 for x > 0), with g's partials. */
typedef struct model_sys_eb_eval {
    double tau, dtau_dx, dtau_dxd, g, dg_dx, dg_dxd;
} model_sys_eb_eval;

/* The latch's torque on the panel at (TH, W) and its partials, the power
 * it dissipates with its partials, and each contact's torque. */
typedef struct model_sys_latch_eval {
    double tau, dth, dw, g, g_dth, g_dw, tau_stop, tau_pawl;
} model_sys_latch_eval;

enum { EV_LATCH, EV_STOP, EV_GEAR, EV_BREAK_FWD, EV_BREAK_BWD, EV_REST, EV_COUNT,
       /* the latch's, only when it runs (p->latch_path) */
       EV_L_PAWL = EV_COUNT, EV_L_CAM, EV_L_S1, EV_L_S2, EV_L_P1, EV_L_P2, EV_ALL };

double model_sys_break_bwd(const model_sys_ctx *c, double th, double i);

double model_sys_break_fwd(const model_sys_ctx *c, double th, double i);

double model_sys_current(const model_sys_ctx *c, const double *y);

void model_sys_eb_law(int reg, double k, double d, double x, double xd, model_sys_eb_eval *o);

/* The piece at (X, XD); at x = 0 exactly the contact begins if x' > 0. */
int model_sys_eb_piece(double k, double d, double x, double xd);

/* Motor-side load torque tau_m times the positive (J_out + f n^2 J_r):
 * J_r n S + J_out q, which does not depend on f: both sides of the switch
 * agree on it, so the switch cannot chatter. */
double model_sys_gear_torque(const model_sys_ctx *c, const double *y);

/* Any ground torque beyond the Coulomb ones and the rig's inertia. */
int model_sys_ground_on(const model_params *p);

/* The analytic Jacobian of rhs() (Rodas4), row-major dim x dim; df/dt = 0.
 * Within a mode (direction and gear mode, or stuck) the mechanical and
 * electrical rows are constant; the quadrature rows are the integrands'
 * derivatives (their columns are zero: the quadratures do not feed back).
 * Stuck, only the current's row (and its integral's) is left. */
int model_sys_jacobian(double t, const double *y, double *J, double *dfdt, void *params);

/* The cam's torque now (0 outside its travel or once the stop is reached). */
double model_sys_latch_cam_now(const model_sys_ctx *c);

void model_sys_latch_contact(const model_sys_ctx *c, double th, double w, model_sys_latch_eval *o);

/* The elastic energy stored in the stop and the pawl at TH. */
double model_sys_latch_elastic(const model_sys_ctx *c, double th);

/* The step cap with a compliant latch: a step must not jump over a
 * contact (in and out again, no sign change at its ends).  In contact
 * 1/8 of the contact's period 2 pi sqrt(J / (k + k_s)) with the smallest
 * inertia J; approaching a stop, half the time to reach it at the present
 * speed, but not below that. */
double model_sys_latch_hmax(double t, const double *y, void *params);

/* Each contact's piece at Y (after an event). */
void model_sys_latch_pieces(model_sys_ctx *c, const double *y);

/* The pieces just after an event at (T, Y): decided at the state a moment
 * later, y + eps y', eps = 1e-6 of the contact's step cap (far above the
 * event's 1e-12 s location, far below any piece's length), so that a
 * boundary the event sits on is taken on the side the motion goes to. */
void model_sys_latch_pieces_after(model_sys_ctx *c, double t, const double *y);

/* The direction the panel at rest in state Y moves off in, or 0 if it
 * stays.  Both cannot be positive: hi >= lo and hi, lo are increasing. */
int model_sys_rest_decision(const model_sys_ctx *c, const double *y);

/* V - 1/2 k_s band^2 with V the energy about th_eq (see MODEL_REST_BAND),
 * x = th - th_eq.  Without motor Coulomb friction th_eq is the same in both
 * gear modes and the whole system's energy
 *   V = 1/2 (J_out + n^2 J_r) w^2 + 1/2 k_s x^2 + 1/2 (k_t/k_e) L i^2
 * has dV/dt = -(F_out + n^2 F_r) w^2 - (k_t/k_e) R_tot i^2 - gear losses
 * <= 0 in either mode.  With T_r > 0 the motion can settle only back-
 * driving; there V = 1/2 J_f w^2 + 1/2 k_s x^2 + 1/2 f (k_t/k_e) L i^2 has
 * dV/dt = -(F_out + f n^2 F_r) w^2 - f (k_t/k_e) R_tot i^2 <= 0.  (Both by
 * the equations of motion, whatever k_e and k_t.) */
double model_sys_rest_gap(const model_sys_ctx *c, const double *y);

int model_sys_rhs(double t, const double *y, double *dy, void *params);

/* Fix the direction of motion (or stuck, DIR = 0), the gear's mode
 * (back-driven or driving) and the constants. */
void model_sys_set_mode(model_sys_ctx *c, int dir, int backdrive);

/* Stuck for good: the current decays monotonically to 0 and the break-away
 * functions are monotone in i, so the band holds forever if it holds now
 * and at i = 0. */
int model_sys_stuck_for_good(const model_sys_ctx *c, const double *y);

/* The output-side torque balance: S = spring - output friction, q = the
 * motor-side load torque without the rotor's inertia.  Then
 *   (J_out + f n^2 J_r) w' = S - f n q,   tau_m = J_r n w' + q. */
void model_sys_torques(const model_sys_ctx *c, const double *y, double i, double *S, double *q);

/* The system of P: its states and quadratures; returns the dimension. */
size_t model_sys_init(model_sys_ctx *c, const model_params *p);

/* The event functions, in EV_ order, with their directions. */
void model_sys_events(ode_event events[EV_ALL]);

#endif
