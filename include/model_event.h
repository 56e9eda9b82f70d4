/* SPDX-License-Identifier: MIT */
/* model_event: one run's state (model_event_run) and what the run's events
 * do to it: moving off, sticking, settling, the latch's contacts and the
 * gear's mode; the sampler's calls; the stop hook's check; the energy
 * ledger at the end.  Shared by the step-by-step path (model_ode) and the
 * closed form (model_exact); internal to the model's rooms; reentrant. */
#ifndef DEPLOYSIM_MODEL_EVENT_H
#define DEPLOYSIM_MODEL_EVENT_H

#include <stddef.h>
#include "model_sys.h"

/* One run's state: the system, the result being filled, the sampler's
 * grid, the latch's contacts and the stop hook. */
typedef struct model_event_run {
    model_sys_ctx sys;
    model_result *r;
    double dt, next_sample;
    size_t sample_k;
    model_sample_fn sample;
    void *user;
    int sample_failed;
    double last_sample_t;
    int last_dir;      /* the last direction of motion (+1 or -1)          */
    int at_rest;       /* the run ended at rest (stuck for good or settled)*/
    model_sys_ctx step_sys;  /* the system as it was during the step model_ode_on_step is
                          handed (handlers change sys at the step's end)  */
    double contact_ke, contact_ke_panel; /* kinetic energies at contact   */
    double t_stop_contact;        /* when the stop's and the pawl's last   */
    double t_pawl_contact;        /* contacts began (a face crossed once may
                                     be seen by two events: counted once)   */
    unsigned stop_k;   /* steps since the stop hook was last asked        */
    int stopped;       /* the stop hook stopped the run                   */
    model_stop stop;   /* the thread's stop hook, as the run began        */
} model_event_run;

/* The state at time T of a stretch of trajectory SRC (a step's dense
 * output, a closed-form piece) into Y. */
typedef void (*model_event_state_fn)(const void *src, double t, double *y);

/* The energy ledger and the kinetic energies from the final state Y. */
void model_event_ledger(const model_sys_ctx *c, const double *y, model_result *r);

int model_event_handle(int index, double t, double *y, void *user);

int model_event_sample_until(model_event_run *rc, double t1, model_event_state_fn at, const void *src);

/* Start moving in direction DIR from rest: the gear's mode follows the sign
 * of the power through it, dir tau_m (tau_m's sign at w = 0 is that of
 * model_sys_gear_torque, which does not depend on the mode). */
void model_event_start_moving(model_event_run *rc, int dir, const double *y);

/* Whether the stop hook asks the run to stop at T (asked every 16 steps). */
int model_event_stop_asked(model_event_run *rc, double t);

#endif
