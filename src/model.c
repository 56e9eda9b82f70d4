/* model: the panel deployment as an ODE system (see include/model.h for the
 * equations), the "auto" model rule, and one deployment run with its
 * results and energy ledger. */
#include "model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ode.h"

const char *model_kind_name(model_kind k)
{
    switch (k) {
    case MODEL_FULL: return "full";
    case MODEL_REDUCED: return "reduced";
    default: return "auto";
    }
}

int model_kind_parse(const char *s, model_kind *k)
{
    if (strcmp(s, "auto") == 0) *k = MODEL_AUTO;
    else if (strcmp(s, "full") == 0) *k = MODEL_FULL;
    else if (strcmp(s, "reduced") == 0) *k = MODEL_REDUCED;
    else return -1;
    return 0;
}

const char *model_solver_name(model_solver s)
{
    switch (s) {
    case SOLVER_DP45: return "dp45";
    case SOLVER_RODAS4: return "rodas4";
    default: return "auto";
    }
}

int model_solver_parse(const char *s, model_solver *out)
{
    if (strcmp(s, "auto") == 0) *out = SOLVER_AUTO;
    else if (strcmp(s, "dp45") == 0) *out = SOLVER_DP45;
    else if (strcmp(s, "rodas4") == 0) *out = SOLVER_RODAS4;
    else return -1;
    return 0;
}

const char *model_outcome_name(model_outcome o)
{
    switch (o) {
    case OUTCOME_LATCHED: return "latched";
    case OUTCOME_STALLED: return "stalled";
    case OUTCOME_NOT_STARTED: return "did not start";
    case OUTCOME_TIMEOUT: return "not latched by max_time";
    }
    return "?";
}

void model_derive(const model_params *p, model_derived *out)
{
    double n2 = p->n * p->n;
    out->R_tot = p->R_tot;
    out->J_tot = p->J_out + n2 * p->J_r / p->eta_b;
    out->F_tot = p->F_out + n2 * p->F_r / p->eta_b;
    out->c_motor = n2 * p->k_t * p->k_e / (p->eta_b * p->R_tot);
    out->c_tot = out->F_tot + out->c_motor;
    out->tau_e = p->L / p->R_tot;
    /* roots of J s^2 + c s + k = 0 */
    double J = out->J_tot, c = out->c_tot, k = p->k_s;
    double disc = c * c - 4.0 * J * k;
    if (disc >= 0) {
        double sq = sqrt(disc);
        double l_fast = (c + sq) / (2.0 * J);
        /* small root without cancellation: l_fast * l_slow = k / J */
        double l_slow = (k / J) / l_fast;
        out->tau_mech_fast = 1.0 / l_fast;
        out->tau_mech_slow = 1.0 / l_slow;
    } else {
        double mag = sqrt(k / J);
        out->tau_mech_fast = out->tau_mech_slow = 1.0 / mag;
    }
    out->zeta = c / (2.0 * sqrt(k * J));
}

ds_status model_params_from_design(const design *d, double r_ext, model_kind kind,
                                   model_params *p, diag *e)
{
    memset(p, 0, sizeof *p);
    p->n = design_get(d, S_GEAR_N);
    p->eta_f = design_get(d, S_GEAR_ETA);
    p->eta_b = design_get(d, S_GEAR_ETA_B);
    p->R = design_get(d, S_MOTOR_R);
    p->R_ext = r_ext;
    p->R_tot = p->R + r_ext;
    p->L = design_get(d, S_MOTOR_L);
    p->k_e = design_get(d, S_MOTOR_KE);
    p->k_t = design_get(d, S_MOTOR_KT);
    p->J_out = design_get(d, S_PANEL_J) + design_get(d, S_GEAR_J);
    p->J_r = design_get(d, S_MOTOR_J);
    p->F_out = design_get(d, S_PANEL_F) + design_get(d, S_GEAR_F);
    p->F_r = design_get(d, S_MOTOR_F);
    p->T_out = design_get(d, S_PANEL_TF) + design_get(d, S_PANEL_HARNESS) + design_get(d, S_GEAR_TF);
    p->T_r = design_get(d, S_MOTOR_TF);
    p->k_s = design_get(d, S_SPRING_K);
    p->th_pre = design_get(d, S_SPRING_PRE);
    p->th0 = design_get(d, S_DEPLOY_START);
    p->th_latch = design_get(d, S_DEPLOY_LATCH);
    p->rtol = design_get(d, S_SIM_RTOL);
    p->atol = design_get(d, S_SIM_ATOL);
    p->max_time = design_get(d, S_SIM_MAX_TIME);
    p->max_steps = (size_t)design_get(d, S_SIM_MAX_STEPS);
    if (model_kind_parse(d->text[S_SIM_MODEL][0] ? d->text[S_SIM_MODEL] : "auto", &p->requested) != 0)
        p->requested = MODEL_AUTO;
    if (kind != MODEL_AUTO)
        p->requested = kind;
    if (!(r_ext >= 0) || !isfinite(r_ext))
        return diag_fail(e, DS_ERR_INPUT, "R_ext %g ohm: must be a finite value >= 0", r_ext);
    if (!(p->R_tot > 0))
        return diag_fail(e, DS_ERR_INPUT, "R + R_ext must be > 0");
    if (p->requested == MODEL_FULL && !(p->L > 0))
        return diag_fail(e, DS_ERR_INPUT,
                         "motor.inductance: the full model needs an inductance > 0");
    if (p->requested == MODEL_AUTO) {
        /* The reduced model is the full one's outer (slow-manifold)
         * solution: their difference is O(eps) relative, eps = (L/R_tot) /
         * tau_mech_fast (Tikhonov).  It is provably as accurate as the solve
         * only when eps is below rtol; then it is also the cheaper one. */
        model_derived dv;
        model_derive(p, &dv);
        p->used = (p->L > 0 && !(dv.tau_e < p->rtol * dv.tau_mech_fast)) ? MODEL_FULL : MODEL_REDUCED;
    } else {
        p->used = p->requested;
    }
    p->solver_requested = SOLVER_AUTO;
    if (d->text[S_SIM_SOLVER][0] &&
        model_solver_parse(d->text[S_SIM_SOLVER], &p->solver_requested) != 0)
        p->solver_requested = SOLVER_AUTO;
    model_params_pick_solver(p);
    return DS_OK;
}

void model_params_pick_solver(model_params *p)
{
    if (p->solver_requested != SOLVER_AUTO)
        p->solver = p->solver_requested;
    else
        p->solver = p->used == MODEL_FULL ? SOLVER_RODAS4 : SOLVER_DP45;
}

int model_params_fall_back(model_params *p)
{
    if (p->requested != MODEL_AUTO || p->used != MODEL_FULL)
        return 0;
    p->used = MODEL_REDUCED;
    p->fell_back = 1;
    model_params_pick_solver(p);
    return 1;
}

/* ---- the ODE system ------------------------------------------------------ */

/* Quadrature states after the mechanical (and electrical) ones: only the
 * integrals the ledger cannot get otherwise.  Viscous losses are F w^2, so
 * one integral of w^2 serves them all; the resistors dissipate R i^2, so one
 * of i^2 (in the reduced model i is proportional to w: none); Coulomb
 * friction does T (theta - theta0) of work: none; the gearhead loses
 * (f - 1) n tau_m w, an integral only when it has losses. */

typedef struct sys_ctx {
    const model_params *p;
    int full;          /* 1: state i is integrated                         */
    size_t q_w2;       /* index of the integral of w^2                    */
    int q_i2;          /* index of the integral of i^2 (full model), or -1*/
    int q_gear;        /* index of the gear losses (lossy gearhead), or -1 */
    double f;          /* reflection factor: 1/eta_b back-driving, eta_f
                          when the motor side drives the output           */
    int backdrive;     /* 1 while the panel back-drives the motor          */
    /* constants of the right-hand side, set by set_mode() */
    double s0;         /* k_s th_pre - T_out                               */
    double c_i;        /* reduced model: i = c_i w, c_i = -k_e n / R_tot    */
    double q0, q_w;    /* q = q0 + q_w w - k_t i: T_r and F_r n            */
    double fn;         /* f n                                              */
    double inv_j;      /* 1 / (J_out + f n^2 J_r)                          */
    double e_w, e_i;   /* full model: di/dt = e_w w + e_i i                */
} sys_ctx;

/* Fix the gear's mode (back-driven or driving) and the constants. */
static void set_mode(sys_ctx *c, int backdrive)
{
    const model_params *p = c->p;
    c->backdrive = backdrive;
    c->f = backdrive ? 1.0 / p->eta_b : p->eta_f;
    c->s0 = p->k_s * p->th_pre - p->T_out;
    c->c_i = -p->k_e * p->n / p->R_tot;
    c->q0 = p->T_r;
    c->q_w = p->F_r * p->n;
    c->fn = c->f * p->n;
    c->inv_j = 1.0 / (p->J_out + c->f * p->n * p->n * p->J_r);
    if (c->full) {
        c->e_w = -p->k_e * p->n / p->L;
        c->e_i = -p->R_tot / p->L;
    }
}

static double current_of(const sys_ctx *c, const double *y)
{
    return c->full ? y[2] : c->c_i * y[1];
}

/* The output-side torque balance: S = spring - output friction, q = the
 * motor-side load torque without the rotor's inertia.  Then
 *   (J_out + f n^2 J_r) w' = S - f n q,   tau_m = J_r n w' + q. */
static void torques(const sys_ctx *c, const double *y, double i, double *S, double *q)
{
    const model_params *p = c->p;
    double w = y[1];
    *S = c->s0 - p->k_s * y[0] - p->F_out * w;
    *q = c->q0 + c->q_w * w - p->k_t * i;
}

static int rhs(double t, const double *y, double *dy, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    double w = y[1], i = current_of(c, y), S, q;
    torques(c, y, i, &S, &q);
    double wdot = (S - c->fn * q) * c->inv_j;
    dy[0] = w;
    dy[1] = wdot;
    if (c->full)
        dy[2] = c->e_w * w + c->e_i * i;
    dy[c->q_w2] = w * w;
    if (c->q_i2 >= 0)
        dy[c->q_i2] = i * i;
    if (c->q_gear >= 0) {
        double tau_m = c->p->J_r * c->p->n * wdot + q;
        dy[c->q_gear] = (c->f - 1.0) * c->p->n * tau_m * w;
    }
    return 0;
}

/* The analytic Jacobian of rhs() (Rodas4), row-major dim x dim; df/dt = 0.
 * Within a gear mode the mechanical and electrical rows are constant; the
 * quadrature rows are the integrands' derivatives (their columns are zero:
 * the quadratures do not feed back). */
static int jacobian(double t, const double *y, double *J, double *dfdt, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    size_t n = c->q_w2 + 1; /* the dimension: past the last quadrature */
    if (c->q_i2 >= 0 && (size_t)c->q_i2 + 1 > n) n = (size_t)c->q_i2 + 1;
    if (c->q_gear >= 0 && (size_t)c->q_gear + 1 > n) n = (size_t)c->q_gear + 1;
    double w = y[1], i = current_of(c, y);
    /* d wdot / d(theta, omega, i); d q / d(omega, i); in the reduced model i
     * = c_i w folds into the omega column */
    double dq_dw = c->full ? c->q_w : c->q_w - p->k_t * c->c_i;
    double dq_di = c->full ? -p->k_t : 0.0;
    double dwd[3] = { -p->k_s * c->inv_j, (-p->F_out - c->fn * dq_dw) * c->inv_j,
                      -c->fn * dq_di * c->inv_j };
    memset(J, 0, n * n * sizeof *J);
    memset(dfdt, 0, n * sizeof *dfdt);
    J[0 * n + 1] = 1.0;
    J[1 * n + 0] = dwd[0];
    J[1 * n + 1] = dwd[1];
    if (c->full) {
        J[1 * n + 2] = dwd[2];
        J[2 * n + 1] = c->e_w;
        J[2 * n + 2] = c->e_i;
    }
    J[c->q_w2 * n + 1] = 2.0 * w;
    if (c->q_i2 >= 0)
        J[(size_t)c->q_i2 * n + 2] = 2.0 * i;
    if (c->q_gear >= 0) {
        /* g = (f - 1) n tau_m w, tau_m = J_r n wdot + q */
        double S, q;
        torques(c, y, i, &S, &q);
        double wdot = (S - c->fn * q) * c->inv_j;
        double tau_m = p->J_r * p->n * wdot + q, g = (c->f - 1.0) * p->n;
        double *row = &J[(size_t)c->q_gear * n];
        row[0] = g * (p->J_r * p->n * dwd[0]) * w;
        row[1] = g * ((p->J_r * p->n * dwd[1] + dq_dw) * w + tau_m);
        if (c->full)
            row[2] = g * (p->J_r * p->n * dwd[2] + dq_di) * w;
    }
    return 0;
}

enum { EV_LATCH, EV_STALL, EV_GEAR, EV_COUNT };

static double ev_latch(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return y[0] - c->p->th_latch;
}

static double ev_stall(double t, const double *y, void *params)
{
    (void)t;
    (void)params;
    return y[1];
}

/* Sign of the motor-side load torque tau_m.  Multiplying tau_m by the
 * positive (J_out + f n^2 J_r) gives J_r n S + J_out q, which does not depend
 * on f: both sides of the switch agree on it, so the switch cannot chatter. */
static double ev_gear(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    double S, q;
    torques(c, y, current_of(c, y), &S, &q);
    return c->p->J_r * c->p->n * S + c->p->J_out * q;
}

typedef struct run_ctx {
    sys_ctx sys;
    model_result *r;
    double dt, next_sample;
    size_t sample_k;
    model_sample_fn sample;
    void *user;
    int sample_failed;
    double last_sample_t;
} run_ctx;

static int on_event(int index, double t, double *y, void *user)
{
    run_ctx *rc = user;
    (void)t;
    (void)y;
    switch (index) {
    case EV_LATCH:
    case EV_STALL:
        return ODE_EVENT_STOP;
    case EV_GEAR:
        set_mode(&rc->sys, !rc->sys.backdrive);
        rc->r->mode_switches++;
        return ODE_EVENT_RESTART;
    default:
        return ODE_EVENT_CONTINUE;
    }
}

/* Largest value of component IDX on the step, where its derivative changes
 * sign from + to - inside: bisection on the interpolant's derivative. */
static double interior_max(const ode_dense *d, size_t idx, double sign)
{
    double a = d->t0, b = d->t1;
    double da = sign * ode_dense_deriv1(d, idx, a), db;
    if (!(da > 0) || !((db = sign * ode_dense_deriv1(d, idx, b)) < 0))
        return -HUGE_VAL;
    /* the root of the derivative by the Illinois variant of regula falsi */
    int side = 0;
    for (int it = 0; it < 100 && b - a > 1e-14 * fmax(1.0, fabs(b)); it++) {
        double m = b - db * (b - a) / (db - da);
        if (!(m > a && m < b))
            m = 0.5 * (a + b);
        double dm = sign * ode_dense_deriv1(d, idx, m);
        if (dm > 0) {
            a = m;
            da = dm;
            if (side == 1) db *= 0.5;
            side = 1;
        } else {
            b = m;
            db = dm;
            if (side == -1) da *= 0.5;
            side = -1;
            if (dm == 0) break;
        }
    }
    return sign * ode_dense_eval1(d, idx, 0.5 * (a + b));
}

static int on_step(const ode_dense *d, void *user)
{
    run_ctx *rc = user;
    model_result *r = rc->r;
    const sys_ctx *c = &rc->sys;
    double y[ODE_MAX_DIM];

    /* peaks: at the step's end, and inside where the derivative turns */
    double w_end = ode_dense_eval1(d, 1, d->t1);
    double w_in = interior_max(d, 1, 1.0);
    double w_pk = fmax(w_end, w_in);
    if (w_pk > r->peak_speed)
        r->peak_speed = w_pk;
    if (c->full) {
        double i_end = fabs(ode_dense_eval1(d, 2, d->t1));
        double i_pk = fmax(i_end, fmax(interior_max(d, 2, 1.0), interior_max(d, 2, -1.0)));
        if (i_pk > r->peak_current)
            r->peak_current = i_pk;
    }
    if (rc->sample) {
        while (rc->dt > 0 && rc->next_sample <= d->t1) {
            double ts = rc->next_sample;
            ode_dense_eval(d, ts, y);
            int sr = rc->sample(ts, y[0], y[1], current_of(c, y), rc->user);
            if (sr != 0 && sr != MODEL_SAMPLE_COARSER) {
                rc->sample_failed = 1;
                return 1;
            }
            rc->last_sample_t = ts;
            if (sr == MODEL_SAMPLE_COARSER) {
                rc->dt *= 2.0;
                rc->sample_k = (size_t)floor(ts / rc->dt);
            }
            do { /* the next grid point strictly after this one */
                rc->sample_k++;
                rc->next_sample = (double)rc->sample_k * rc->dt;
            } while (rc->next_sample <= ts);
        }
        if (rc->dt <= 0) {
            ode_dense_eval(d, d->t1, y);
            int sr = rc->sample(d->t1, y[0], y[1], current_of(c, y), rc->user);
            if (sr != 0 && sr != MODEL_SAMPLE_COARSER) {
                rc->sample_failed = 1;
                return 1;
            }
            rc->last_sample_t = d->t1;
        }
    }
    return 0;
}

ds_status model_run(const model_params *p, model_result *r, double dt,
                    model_sample_fn sample, void *user, diag *e)
{
    run_ctx rc;
    double y[ODE_MAX_DIM] = { 0 };
    ode_event events[EV_COUNT] = {
        [EV_LATCH] = { ev_latch, +1 },
        [EV_STALL] = { ev_stall, -1 },
        [EV_GEAR] = { ev_gear, 0 },
    };
    size_t nevents = (p->eta_b != 1.0 || p->eta_f != 1.0) ? EV_COUNT : EV_GEAR;
    /* (the gear's mode matters only when it has losses) */

    memset(r, 0, sizeof *r);
    memset(&rc, 0, sizeof rc);
    r->r_ext = p->R_ext;
    r->used = p->used;
    r->solver = p->solver != SOLVER_AUTO ? p->solver
                : p->used == MODEL_FULL ? SOLVER_RODAS4 : SOLVER_DP45;
    r->fell_back = p->fell_back;
    r->deploy_time = r->latch_speed = NAN;
    rc.sys.p = p;
    rc.sys.full = (p->used == MODEL_FULL);
    int lossy = (p->eta_b != 1.0 || p->eta_f != 1.0);
    size_t dim = rc.sys.full ? 3 : 2;
    rc.sys.q_w2 = dim++;
    rc.sys.q_i2 = rc.sys.full ? (int)dim++ : -1;
    rc.sys.q_gear = lossy ? (int)dim++ : -1;
    set_mode(&rc.sys, 1);
    rc.r = r;
    rc.dt = dt;
    rc.sample = sample;
    rc.user = user;
    rc.last_sample_t = -1.0;

    y[0] = p->th0;
    double n = p->n;
    /* Does it start?  At rest the panel moves only if the spring torque
     * beats the output friction plus the motor's, reflected as n/eta_b. */
    double start_torque = p->k_s * (p->th_pre - p->th0);
    double hold = p->T_out + n * p->T_r / p->eta_b;
    if (!(start_torque > hold)) {
        r->outcome = OUTCOME_NOT_STARTED;
        r->final_angle = p->th0;
        if (sample && sample(0.0, p->th0, 0.0, 0.0, user) != 0)
            return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
        return DS_OK;
    }
    /* The motor side is back-driven at the start unless the rotor's own
     * friction would have to be overcome from the output (ev_gear > 0). */
    set_mode(&rc.sys, ev_gear(0.0, y, &rc.sys) >= 0.0);

    ode_system sys = { rhs, dim, rc.sys.full ? 3 : 2, &rc.sys, jacobian };
    ode_options opt;
    ode_options_default(&opt);
    opt.method = r->solver == SOLVER_RODAS4 ? ODE_RODAS4 : ODE_DP45;
    opt.rtol = p->rtol;
    opt.atol = p->atol;
    opt.max_steps = p->max_steps;
    ode_stats st;
    ode_status s = ode_solve(&sys, 0.0, y, p->max_time, &opt, events, nevents, on_event,
                             on_step, &rc, &st);
    r->steps = st.steps;
    r->rejected = st.rejected;
    r->rhs_evals = st.rhs_evals;
    if (rc.sample_failed)
        return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
    if (s != ODE_OK && s != ODE_STOPPED)
        return diag_fail(e, DS_ERR_SOLVER,
                         "R_ext %g ohm, %s model, %s: the solver stopped at t = %.6g s: %s "
                         "(%zu steps, %zu rejected)%s",
                         p->R_ext, model_kind_name(p->used), model_solver_name(r->solver), st.t,
                         ode_status_text(s),
                         st.steps, st.rejected,
                         s != ODE_ERR_MAX_STEPS ? ""
                         : r->solver == SOLVER_DP45 && p->used == MODEL_FULL
                             ? "; the full model is stiff: use the stiff solver (--solver rodas4), "
                               "or raise simulation.max_steps"
                         : p->used == MODEL_FULL ? "; raise simulation.max_steps, or use the "
                                                   "reduced model (--model reduced)"
                                                 : "; raise simulation.max_steps or loosen simulation.rtol");
    if (s == ODE_STOPPED && st.stop_event == EV_LATCH) {
        r->outcome = OUTCOME_LATCHED;
        r->deploy_time = st.t;
        r->latch_speed = y[1];
    } else if (s == ODE_STOPPED && st.stop_event == EV_STALL) {
        r->outcome = OUTCOME_STALLED;
        y[1] = 0.0; /* the event's own zero */
    } else {
        r->outcome = OUTCOME_TIMEOUT;
    }
    r->deployed = (r->outcome == OUTCOME_LATCHED);
    r->final_time = st.t;
    r->final_angle = y[0];
    r->final_speed = y[1];
    r->final_current = current_of(&rc.sys, y);
    if (!rc.sys.full)
        r->peak_current = p->k_e * n * r->peak_speed / p->R_tot;
    if (sample && rc.last_sample_t < st.t) {
        int sr = sample(st.t, y[0], y[1], r->final_current, user);
        if (sr != 0 && sr != MODEL_SAMPLE_COARSER)
            return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
    }

    double J_kin = p->J_out + n * n * p->J_r;
    double w2 = y[rc.sys.q_w2];
    double i2 = rc.sys.full ? y[rc.sys.q_i2]
                            : w2 * (p->k_e * n / p->R_tot) * (p->k_e * n / p->R_tot);
    double a0 = p->th_pre - p->th0, a1 = p->th_pre - y[0];
    r->e_spring = 0.5 * p->k_s * (a0 * a0 - a1 * a1);
    r->e_kinetic = 0.5 * J_kin * y[1] * y[1];
    r->e_magnetic = rc.sys.full ? 0.5 * p->L * y[2] * y[2] : 0.0;
    r->e_winding = p->R * i2;
    r->e_external = p->R_ext * i2;
    r->e_viscous = (p->F_out + p->F_r * n * n) * w2;
    r->e_coulomb = (p->T_out + n * p->T_r) * (y[0] - p->th0);
    r->e_gear = rc.sys.q_gear >= 0 ? y[rc.sys.q_gear] : 0.0;
    r->latch_ke = r->deployed ? r->e_kinetic : 0.0;
    double sum = r->e_kinetic + r->e_magnetic + r->e_winding + r->e_external + r->e_viscous
                 + r->e_coulomb + r->e_gear;
    r->energy_imbalance = r->e_spring != 0 ? (r->e_spring - sum) / r->e_spring : 0.0;
    return DS_OK;
}

/* ---- families of runs (the screen's rerun) ------------------------------ */

void model_trace_free(model_trace *tr)
{
    free(tr->t);
    free(tr->theta);
    free(tr->omega);
    free(tr->current);
    memset(tr, 0, sizeof *tr);
}

/* Append a sample; at MODEL_TRACE_MAX keep every other one and ask for a
 * grid twice as coarse, so that memory and time stay bounded however long
 * the run (the final sample is always appended). */
static int trace_push(double t, double th, double w, double i, void *user)
{
    model_trace *tr = user;
    int coarser = 0;
    if (tr->n == MODEL_TRACE_MAX) {
        size_t k = 0;
        for (size_t j = 0; j < tr->n; j += 2, k++) {
            tr->t[k] = tr->t[j];
            tr->theta[k] = tr->theta[j];
            tr->omega[k] = tr->omega[j];
            tr->current[k] = tr->current[j];
        }
        tr->n = k;
        coarser = 1;
    }
    if (tr->n == tr->cap) {
        size_t cap = tr->cap ? 2 * tr->cap : 1024;
        if (cap > MODEL_TRACE_MAX + 1)
            cap = MODEL_TRACE_MAX + 1;
        double *a = realloc(tr->t, cap * sizeof *a);
        if (!a) return 1;
        tr->t = a;
        if (!(a = realloc(tr->theta, cap * sizeof *a))) return 1;
        tr->theta = a;
        if (!(a = realloc(tr->omega, cap * sizeof *a))) return 1;
        tr->omega = a;
        if (!(a = realloc(tr->current, cap * sizeof *a))) return 1;
        tr->current = a;
        tr->cap = cap;
    }
    tr->t[tr->n] = t;
    tr->theta[tr->n] = th;
    tr->omega[tr->n] = w;
    tr->current[tr->n] = i;
    tr->n++;
    return coarser ? MODEL_SAMPLE_COARSER : 0;
}

ds_status model_run_cases(const design *d, model_case *cases, size_t n, double dt, diag *e)
{
    for (size_t k = 0; k < n; k++) {
        model_case *c = &cases[k];
        model_params p;
        diag ce = { "" };
        ds_status s = model_params_from_design(d, c->r_ext, MODEL_AUTO, &p, e);
        if (s != DS_OK)
            return s;
        c->trace.n = 0;
        c->error[0] = '\0';
        c->status = model_run(&p, &c->result, dt, trace_push, &c->trace, &ce);
        if (c->status == DS_ERR_SOLVER && model_params_fall_back(&p)) {
            c->trace.n = 0;
            ce.msg[0] = '\0';
            c->status = model_run(&p, &c->result, dt, trace_push, &c->trace, &ce);
        }
        margin_from_design(d, &c->result.margins);
        if (c->status == DS_ERR_NOMEM)
            return diag_fail(e, DS_ERR_NOMEM, "%s", ce.msg);
        if (c->status != DS_OK)
            snprintf(c->error, sizeof c->error, "%.255s", ce.msg);
    }
    return DS_OK;
}
