/* SPDX-License-Identifier: MIT */
/* model_event: what a run's events do (include/model_event.h), the
 * sampler's calls and the energy ledger. */
#include "model_event.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Whether the stop hook asks the run to stop at T (asked every 16 steps). */
int model_event_stop_asked(model_event_run *rc, double t)
{
    if (!rc->stop.fn || (++rc->stop_k & 15u) != 0)
        return 0;
    if (rc->stop.fn(t, rc->stop.user) != 0)
        rc->stopped = 1;
    return rc->stopped;
}

/* Start moving in direction DIR from rest: the gear's mode follows the sign
 * of the power through it, dir tau_m (tau_m's sign at w = 0 is that of
 * model_sys_gear_torque, which does not depend on the mode). */
void model_event_start_moving(model_event_run *rc, int dir, const double *y)
{
    model_sys_ctx *c = &rc->sys;
    c->th_hint = y[0];
    model_sys_set_mode(c, dir, 1);
    if (c->lossy)
        model_sys_set_mode(c, dir, dir * model_sys_gear_torque(c, y) >= 0.0);
    if (rc->last_dir != 0 && dir != rc->last_dir)
        rc->r->reversals++;
    if (dir < 0)
        rc->r->turned_back = 1;
    rc->last_dir = dir;
}

/* The panel is at rest at Y (w = 0): move off, or stick (for good or while
 * a current decays).  Returns the driver's action. */
static int come_to_rest(model_event_run *rc, double t, double *y)
{
    y[1] = 0.0; /* the event's own zero */
    int dir = model_sys_rest_decision(&rc->sys, y);
    if (dir != 0) {
        model_event_start_moving(rc, dir, y);
        return ODE_EVENT_RESTART;
    }
    rc->r->sticks++;
    if (model_sys_stuck_for_good(&rc->sys, y)) {
        rc->at_rest = 1;
        rc->r->rest_time = t;
        rc->r->rest_angle = y[0];
        model_sys_set_mode(&rc->sys, 0, rc->sys.backdrive);
        return ODE_EVENT_STOP;
    }
    model_sys_set_mode(&rc->sys, 0, rc->sys.backdrive);
    return ODE_EVENT_RESTART;
}

/* The run ends at rest in the band about th_eq. */
static int settle(model_event_run *rc, double t)
{
    rc->at_rest = 1;
    rc->r->rest_time = t;
    rc->r->rest_angle = rc->sys.th_eq;
    return ODE_EVENT_STOP;
}

/* The Coulomb torque changed (the cam starts or ends): new constants, and
 * the gear's mode anew from the sign of the power through it (the jump of
 * the torque may reverse it). */
static void latch_remode(model_event_run *rc, const double *y)
{
    model_sys_ctx *c = &rc->sys;
    c->T_out_now = c->p->T_out + model_sys_latch_cam_now(c);
    model_sys_set_mode(c, c->dir, c->backdrive);
    if (c->lossy && c->dir != 0) {
        int bd = c->dir * model_sys_gear_torque(c, y) >= 0.0;
        if (bd != c->backdrive) {
            model_sys_set_mode(c, c->dir, bd);
            rc->r->mode_switches++;
        }
    }
}

/* A contact begun at closing speed V (> 0) is an impact when V is at least
 * latch.impact_threshold of the latch speed (the first contact's).  A
 * contact at a face the panel rests against with no free play (the stop
 * and the pawl together) chatters at speeds that fall without end; how many
 * of those crossings a solver resolves depends on its tolerances, so that
 * counting every contact does not converge.  Above a fixed fraction of the
 * latch speed the count is the physics' (a bounce at 1 % of the latch speed
 * carries 1e-4 of its energy). */
static int is_impact(const model_event_run *rc, double v)
{
    return v > 0 && v >= rc->sys.p->latch_impact_frac * rc->r->latch_speed;
}

/* Whether an event at T sees the face crossing located at T_PREV again:
 * within 1e-12 of the time (at least 1e-12 s).  Two events may locate one
 * crossing at times that differ by their rounding (exact, without free play:
 * the stop's root at t and the pawl's, the same function, at t + 2e-14 s,
 * and the contact was counted twice); a real contact lasts microseconds at
 * least, so no second one begins that soon. */
static int same_crossing(double t, double t_prev)
{
    return fabs(t - t_prev) <= 1e-12 * fmax(1.0, fabs(t));
}

/* The panel crosses the stop's face: the first contact latches it (the
 * deployment's time and speed), the pawl has dropped, the cam is done. */
static int latch_stop_event(model_event_run *rc, double t, const double *y)
{
    model_sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    model_result *r = rc->r;
    /* (the stop's face crossed once may be seen by two events: the stop's,
     * and the pawl's located just past it) */
    if (y[1] > 0 && !same_crossing(t, rc->t_stop_contact)) {
        rc->t_stop_contact = t;
        if (!c->contacted || is_impact(rc, y[1]))
            r->latch_impacts++;
    }
    if (!c->contacted) {
        c->contacted = 1;
        c->armed = 1;
        c->in_cam = 0;
        r->deploy_time = t;
        r->latch_speed = y[1];
        rc->contact_ke = 0.5 * (p->J_out + p->n * p->n * p->J_r) * y[1] * y[1];
        rc->contact_ke_panel = 0.5 * p->J_out * y[1] * y[1];
        latch_remode(rc, y);
    }
    return ODE_EVENT_RESTART;
}

static int latch_event(model_event_run *rc, int index, double t, const double *y)
{
    model_sys_ctx *c = &rc->sys;
    /* an event at the stop's face (the pawl's, without free play) may be
     * located just past it, or on it: the stop's own is then not seen to
     * cross (its function is 0 where the step restarts) */
    if (c->compliant && y[0] >= c->p->th_latch && y[1] > 0
        && (!c->contacted || (index == EV_L_PAWL && c->th_pawl == c->p->th_latch)))
        latch_stop_event(rc, t, y);
    if (index == EV_L_PAWL) {
        if (y[1] > 0 && !c->armed) {
            c->armed = 1; /* passed: it holds from now on */
            model_sys_set_mode(c, c->dir, c->backdrive);
        } else if (y[1] < 0 && c->armed && !same_crossing(t, rc->t_pawl_contact)) {
            rc->t_pawl_contact = t;
            if (is_impact(rc, -y[1]))
                rc->r->latch_impacts++;
        }
    } else if (index == EV_L_CAM) {
        c->in_cam = y[1] > 0;
        latch_remode(rc, y);
    }
    return ODE_EVENT_RESTART;
}

int model_event_handle(int index, double t, double *y, void *user)
{
    model_event_run *rc = user;
    int act;
    rc->sys.th_hint = y[0];
    switch (index) {
    case EV_LATCH:
        if (!rc->sys.compliant)
            return ODE_EVENT_STOP;
        act = latch_stop_event(rc, t, y);
        /* with no free play the pawl's face is the stop's: one crossing,
         * located once (the stop's, the first event), begins the pawl's
         * contact too when the panel falls back */
        if (rc->sys.th_pawl == rc->sys.p->th_latch && y[1] < 0)
            act = latch_event(rc, EV_L_PAWL, t, y);
        break;
    case EV_L_PAWL:
    case EV_L_CAM:
    case EV_L_S1:
    case EV_L_S2:
    case EV_L_P1:
    case EV_L_P2:
        act = latch_event(rc, index, t, y);
        break;
    case EV_STOP:
        act = come_to_rest(rc, t, y);
        break;
    case EV_GEAR:
        model_sys_set_mode(&rc->sys, rc->sys.dir, !rc->sys.backdrive);
        rc->r->mode_switches++;
        act = ODE_EVENT_RESTART;
        break;
    case EV_BREAK_FWD:
    case EV_BREAK_BWD:
        model_event_start_moving(rc, index == EV_BREAK_FWD ? +1 : -1, y);
        act = ODE_EVENT_RESTART;
        break;
    case EV_REST:
        return settle(rc, t);
    default:
        return ODE_EVENT_CONTINUE;
    }
    if (rc->sys.compliant)
        model_sys_latch_pieces_after(&rc->sys, t, y);
    /* a new mode may start inside the band already (V of the new mode or
     * direction, not crossing it): then it has settled here */
    if (act == ODE_EVENT_RESTART && rc->sys.eq_valid && model_sys_rest_gap(&rc->sys, y) <= 0)
        return settle(rc, t);
    return act;
}

/* The sampler's calls for a stretch of the trajectory ending at T1: each
 * grid point up to T1 (or T1 itself when dt <= 0), the state from AT(SRC,
 * t, y).  Returns 0, or 1 when the sampler failed. */

/* One sample at TS; 0, MODEL_SAMPLE_COARSER, or 1 when the sampler failed. */
static int sample_one(model_event_run *rc, double ts, model_event_state_fn at, const void *src)
{
    double y[ODE_MAX_DIM];
    at(src, ts, y);
    int sr = rc->sample(ts, y[0], y[1], model_sys_current(&rc->sys, y), rc->user);
    if (sr != 0 && sr != MODEL_SAMPLE_COARSER) {
        rc->sample_failed = 1;
        return 1;
    }
    rc->last_sample_t = ts;
    return sr;
}

int model_event_sample_until(model_event_run *rc, double t1, model_event_state_fn at, const void *src)
{
    while (rc->dt > 0 && rc->next_sample <= t1) {
        double ts = rc->next_sample;
        int sr = sample_one(rc, ts, at, src);
        if (sr == 1)
            return 1;
        if (sr == MODEL_SAMPLE_COARSER) {
            rc->dt *= 2.0;
            rc->sample_k = (size_t)floor(ts / rc->dt);
        }
        do { /* the next grid point strictly after this one */
            rc->sample_k++;
            rc->next_sample = (double)rc->sample_k * rc->dt;
        } while (rc->next_sample <= ts);
    }
    if (rc->dt <= 0 && sample_one(rc, t1, at, src) == 1)
        return 1;
    return 0;
}

/* The ground test's ledger entries (0 in orbit: none is computed). */
static void ground_ledger(const model_sys_ctx *c, const double *y, model_result *r)
{
    const model_params *p = c->p;
    r->e_air = c->q_air >= 0 ? y[c->q_air] : 0.0;
    r->e_rig = p->T_rig != 0.0 ? p->T_rig * y[c->q_path] : 0.0;
    if (p->G != 0.0)
        r->e_gravity = p->G * (cos(p->th0 - p->th_down) - cos(y[0] - p->th_down));
    if (p->k_h != 0.0) {
        double h0 = p->th0 - p->th_h, h1 = y[0] - p->th_h;
        r->e_harness = 0.5 * p->k_h * (h1 * h1 - h0 * h0);
    }
}

/* The energy ledger and the kinetic energies from the final state Y. */
void model_event_ledger(const model_sys_ctx *c, const double *y, model_result *r)
{
    const model_params *p = c->p;
    double n = p->n;
    double J_kin = p->J_out + n * n * p->J_r;
    double w2 = y[c->q_w2];
    double i2 = c->full ? y[c->q_i2]
                        : w2 * (p->k_e * n / p->R_tot) * (p->k_e * n / p->R_tot);
    double a0 = p->th_pre - p->th0, a1 = p->th_pre - y[0];
    r->e_spring = 0.5 * p->k_s * (a0 * a0 - a1 * a1);
    r->e_kinetic = 0.5 * J_kin * y[1] * y[1];
    r->e_magnetic = c->full ? 0.5 * p->L * y[2] * y[2] : 0.0;
    r->e_winding = p->R * i2;
    r->e_external = p->R_ext * i2;
    r->e_viscous = (p->F_out + p->F_r * n * n) * w2;
    r->e_coulomb = (p->T_out - p->T_rig + n * p->T_r) * y[c->q_path];
    r->e_gear = c->q_gear >= 0 ? y[c->q_gear] : 0.0;
    ground_ledger(c, y, r);
    r->latch_ke = r->deployed ? r->e_kinetic : 0.0;
    r->latch_ke_panel = r->deployed ? 0.5 * p->J_out * y[1] * y[1] : 0.0;
    double sum = r->e_kinetic + r->e_magnetic + r->e_winding + r->e_external + r->e_viscous
                 + r->e_coulomb + r->e_gear + r->e_air + r->e_gravity + r->e_rig + r->e_harness;
    if (c->latch) {
        r->e_latch_elastic = c->compliant ? model_sys_latch_elastic(c, y[0]) : 0.0;
        r->e_latch_damping = c->q_latch >= 0 ? y[c->q_latch] : 0.0;
        r->e_latch_cam = c->q_cam >= 0 ? y[c->q_cam] : 0.0;
        sum += r->e_latch_elastic + r->e_latch_damping + r->e_latch_cam;
    }
    r->energy_imbalance = r->e_spring != 0 ? (r->e_spring - sum) / r->e_spring : 0.0;
}
