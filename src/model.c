/* SPDX-License-Identifier: MIT */
/* model: one deployment run (model_run): the system set up from the
 * parameters, the start, the solver (exact, or dp45/rodas4 step by step),
 * the outcome and the ledger; the stop hook; the latch's torque and period
 * for the impact figure; the Jacobian's check. */
#include "model.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model_event.h"
#include "model_exact.h"
#include "model_ode.h"
#include "model_sys.h"
#include "ode.h"

/* The thread's stop hook (model_stop_set). */
static _Thread_local model_stop g_stop;

void model_stop_set(model_stop hook)
{
    g_stop = hook;
}

model_stop model_stop_get(void)
{
    return g_stop;
}

double model_jacobian_check(const model_params *p, const double *y0, int dir)
{
    model_sys_ctx c;
    memset(&c, 0, sizeof c);
    size_t n = model_sys_init(&c, p), ns = c.full ? 3 : 2;
    model_sys_set_mode(&c, dir, 1);
    double y[ODE_MAX_DIM] = { 0 }, J[ODE_MAX_DIM * ODE_MAX_DIM], dfdt[ODE_MAX_DIM];
    double fp[ODE_MAX_DIM], fm[ODE_MAX_DIM];
    memcpy(y, y0, ns * sizeof *y);
    model_sys_jacobian(0.0, y, J, dfdt, &c);
    double worst = 0.0;
    for (size_t j = 0; j < ns; j++) {
        double h = 1e-6 * fmax(1.0, fabs(y[j])), yj = y[j];
        y[j] = yj + h;
        model_sys_rhs(0.0, y, fp, &c);
        y[j] = yj - h;
        model_sys_rhs(0.0, y, fm, &c);
        y[j] = yj;
        for (size_t i = 0; i < n; i++) {
            double fd = (fp[i] - fm[i]) / (2 * h), an = J[i * n + j];
            double err = fabs(an - fd) / fmax(fabs(fd), 1e-12);
            if (err > worst)
                worst = err;
        }
    }
    return worst;
}

/* The latch's part of the system: its quadratures after the others, the
 * pawl's and the cam's places, whether the panel starts inside the cam. */
static void latch_setup(model_event_run *rc, size_t *dim)
{
    model_sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    c->latch = 1;
    c->compliant = p->latch_k > 0;
    c->th_pawl = p->th_latch - p->latch_free_play;
    c->th_cam = p->th_latch - p->latch_cam_travel;
    c->in_cam = p->latch_cam_T > 0 && p->latch_cam_travel > 0 && p->th0 >= c->th_cam && p->th0 < p->th_latch;
    c->T_out_now = p->T_out + model_sys_latch_cam_now(c);
    c->reg_stop = c->reg_pawl = LR_APART;
    if (c->compliant) {
        c->q_latch = (int)(*dim)++;
        c->h_contact = model_latch_period(p) / 8.0;
    }
    if (p->latch_cam_T > 0 && p->latch_cam_travel > 0)
        c->q_cam = (int)(*dim)++;
    rc->r->latch_compliant = c->compliant;
    if (c->compliant) {
        rc->r->latch_peak_torque = rc->r->gear_peak_torque = rc->r->latch_rebound = 0.0;
    }
}

/* The result's values before the run: what P says of it, NaN for what
 * only an outcome defines. */
static void result_start(const model_params *p, model_result *r)
{
    memset(r, 0, sizeof *r);
    r->r_ext = p->R_ext_label != 0.0 ? p->R_ext_label : p->R_ext;
    r->used = p->used;
    if (p->solver != SOLVER_AUTO) {
        r->solver = p->solver;
    } else {
        model_params q = *p;
        q.solver_requested = SOLVER_AUTO;
        model_params_pick_solver(&q);
        r->solver = q.solver;
    }
    r->fell_back = p->fell_back;
    r->deploy_time = r->latch_speed = r->rest_angle = r->rest_time = NAN;
    r->latch_peak_torque = r->gear_peak_torque = r->latch_rebound = r->latch_settle_time = NAN;
    r->gear_rated_T = p->gear_rated_T;
    r->gear_peak_T = p->gear_peak_T;
}

/* A run the solver S could not finish (ST: where it stopped): the message
 * with what to change, which depends on the solver and the model. */
static ds_status solver_failed(const model_params *p, const model_result *r, const ode_stats *st, ode_status s,
                               int compliant, diag *e)
{
    return diag_fail(e, DS_ERR_SOLVER,
                     "R_ext %g ohm, %s model, %s: the solver stopped at t = %.6g s: %s "
                     "(%zu steps, %zu rejected)%s",
                     p->R_ext, model_kind_name(p->used), model_solver_name(r->solver), st->t,
                     ode_status_text(s),
                     st->steps, st->rejected,
                     s != ODE_ERR_MAX_STEPS ? ""
                     /* the exact solver's steps are the model's pieces
                        (contacts, reversals): no tolerance changes them */
                     : r->solver == SOLVER_EXACT && compliant
                         ? "; the exact solver steps from event to event, so the tolerances do not change "
                           "the count: a latch that bounces without end needs latch.damping, a shorter "
                           "simulation.max_time or a larger simulation.max_steps"
                     : r->solver == SOLVER_EXACT
                         ? "; the exact solver steps from event to event, so the tolerances do not change "
                           "the count: raise simulation.max_steps or shorten simulation.max_time"
                     : r->solver == SOLVER_DP45 && p->used == MODEL_FULL
                         ? "; the full model is stiff: use the stiff solver (--solver rodas4), "
                           "or raise simulation.max_steps"
                     : p->used == MODEL_FULL ? "; raise simulation.max_steps, or use the "
                                               "reduced model (--model reduced)"
                                             : "; raise simulation.max_steps or loosen simulation.rtol");
}

static ds_status run_once(const model_params *p, model_result *r, double dt,
                          model_sample_fn sample, void *user, diag *e)
{
    model_event_run rc;
    double y[ODE_MAX_DIM] = { 0 };
    ode_event events[EV_ALL];

    model_sys_events(events);
    memset(&rc, 0, sizeof rc);
    rc.t_stop_contact = rc.t_pawl_contact = -HUGE_VAL;
    rc.stop = g_stop;
    result_start(p, r);
    size_t dim = model_sys_init(&rc.sys, p);
    rc.r = r;
    if (p->latch_path)
        latch_setup(&rc, &dim);
    rc.dt = dt;
    rc.sample = sample;
    rc.user = user;
    rc.last_sample_t = -1.0;

    y[0] = p->th0;
    r->max_angle = p->th0;
    if (rc.sys.compliant)
        model_sys_latch_pieces(&rc.sys, y);
    /* Does it start?  At rest with no current, the panel moves off only if
     * the spring torque leaves the band the friction and the gear hold. */
    int dir = model_sys_rest_decision(&rc.sys, y);
    if (dir == 0) {
        r->outcome = OUTCOME_NOT_STARTED;
        r->final_angle = p->th0;
        if (sample && sample(0.0, p->th0, 0.0, 0.0, user) != 0)
            return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
        return DS_OK;
    }
    model_event_start_moving(&rc, dir, y);
    if (rc.sys.eq_valid && model_sys_rest_gap(&rc.sys, y) <= 0) {
        /* it starts within the rest band of where it moves to */
        rc.at_rest = 1;
        r->rest_time = 0.0;
        r->rest_angle = rc.sys.th_eq;
    }

    rc.sys.dim = dim;
    rc.step_sys = rc.sys;
    /* with a compliant latch the quadratures (the ledger) are error-controlled
     * too: the impacts' short, sharp transients would otherwise be integrated
     * at the states' step size alone */
    ode_system sys = { model_sys_rhs, dim, rc.sys.compliant ? dim : rc.sys.full ? 3u : 2u, &rc.sys, model_sys_jacobian };
    ode_options opt;
    ode_options_default(&opt);
    opt.method = r->solver == SOLVER_RODAS4 ? ODE_RODAS4 : ODE_DP45;
    opt.rtol = p->rtol;
    opt.atol = p->atol;
    opt.max_steps = p->max_steps;
    if (rc.sys.compliant) {
        opt.hmax_fn = model_sys_latch_hmax;
        opt.event_restep = 1; /* five restarts an impact: exact event states */
    }
    ode_stats st;
    memset(&st, 0, sizeof st);
    st.stop_event = -1;
    if (rc.sys.compliant)
        events[EV_LATCH].direction = 0; /* the stop's face, both ways */
    size_t nev = p->latch_path ? EV_ALL : EV_COUNT;
    int unsupported = 0;
    ode_status s = rc.at_rest ? ODE_STOPPED
                   : r->solver == SOLVER_EXACT ? model_exact_solve(&rc, y, p->max_time, events, nev, &st, &unsupported)
                   : ode_solve(&sys, 0.0, y, p->max_time, &opt, events, nev, model_event_handle, model_ode_on_step, &rc, &st);
    if (unsupported) {
        /* a mode the closed form does not take (lti_mode_init): the whole
         * run by Rodas4, the sampler starting again at t = 0 */
        model_params q = *p;
        q.solver = SOLVER_RODAS4;
        return run_once(&q, r, dt, sample, user, e);
    }
    r->steps = st.steps;
    r->rejected = st.rejected;
    r->rhs_evals = st.rhs_evals;
    if (rc.stopped)
        return diag_fail(e, DS_ERR_INTERRUPTED, "R_ext %g ohm: the run was stopped at t = %.6g s", p->R_ext, st.t);
    if (rc.sample_failed)
        return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
    if (s != ODE_OK && s != ODE_STOPPED)
        return solver_failed(p, r, &st, s, rc.sys.compliant, e);
    if (rc.sys.compliant && rc.sys.contacted) {
        /* latched at the first contact; it went on until settled */
        r->outcome = OUTCOME_LATCHED;
        r->latch_settle_time = rc.at_rest ? r->rest_time : NAN;
        r->rest_time = r->rest_angle = NAN;
    } else if (s == ODE_STOPPED && st.stop_event == EV_LATCH) {
        r->outcome = OUTCOME_LATCHED;
        r->deploy_time = st.t;
        r->latch_speed = y[1];
    } else if (s == ODE_STOPPED && rc.at_rest) {
        r->outcome = r->turned_back ? OUTCOME_TURNED_BACK_RESTS : OUTCOME_RESTS;
    } else {
        r->outcome = (r->turned_back && r->reversals >= 2) ? OUTCOME_TURNED_BACK_OSCILLATES
                                                          : OUTCOME_TIMEOUT;
    }
    r->deployed = (r->outcome == OUTCOME_LATCHED);
    r->final_time = st.t;
    r->final_angle = y[0];
    r->final_speed = y[1];
    r->final_current = model_sys_current(&rc.sys, y);
    if (y[0] > r->max_angle)
        r->max_angle = y[0];
    if (!rc.sys.full)
        r->peak_current = p->k_e * p->n * r->peak_speed / p->R_tot;
    if (sample && (rc.last_sample_t < st.t || rc.last_sample_t < 0)) {
        int sr = sample(st.t, y[0], y[1], r->final_current, user);
        if (sr != 0 && sr != MODEL_SAMPLE_COARSER)
            return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
    }
    model_event_ledger(&rc.sys, y, r);
    if (rc.sys.compliant && rc.sys.contacted) {
        r->latch_ke = rc.contact_ke;
        r->latch_ke_panel = rc.contact_ke_panel;
    }
    return DS_OK;
}

double model_latch_torque(const model_params *p, double th, double w, int armed)
{
    if (!(p->latch_k > 0))
        return 0.0;
    model_sys_eb_eval st, pw;
    double th_pawl = p->th_latch - p->latch_free_play;
    model_sys_eb_law(model_sys_eb_piece(p->latch_k, p->latch_d, th - p->th_latch, w), p->latch_k, p->latch_d, th - p->th_latch, w,
           &st);
    if (armed)
        model_sys_eb_law(model_sys_eb_piece(p->latch_k, p->latch_d, th_pawl - th, -w), p->latch_k, p->latch_d, th_pawl - th, -w, &pw);
    else
        pw.tau = 0.0;
    return st.tau - pw.tau;
}

double model_latch_period(const model_params *p)
{
    if (!(p->latch_k > 0))
        return 0.0;
    double J = p->J_out + p->eta_f * p->n * p->n * p->J_r;
    return 2.0 * 3.14159265358979323846 * sqrt(J / (p->latch_k + p->k_s));
}

/* The "auto" fall-back is the model's own rule, applied here for every
 * caller: a full-model run the solver could not finish under "auto" is run
 * again with the reduced model (model_params_fall_back), and the sampler
 * sees the rerun start again at t = 0. */
ds_status model_run(const model_params *p, model_result *r, double dt,
                    model_sample_fn sample, void *user, diag *e)
{
    ds_status st = run_once(p, r, dt, sample, user, e);
    model_params q = *p;
    if (st == DS_ERR_SOLVER && model_params_fall_back(&q)) {
        if (e)
            e->msg[0] = '\0';
        st = run_once(&q, r, dt, sample, user, e);
    }
    return st;
}
