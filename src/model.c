/* SPDX-License-Identifier: MIT */
/* model: the panel deployment as an ODE system (see include/model.h for the
 * equations), the "auto" model rule, and one deployment run with its
 * results and energy ledger. */
#include "model.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ground.h"
#include "lti.h"
#include "lti_quad.h"
#include "lti_root.h"
#include "ode.h"

/* The words are the settings table's (SETTINGS_CHOICES), in enum order. */
const char *model_kind_name(model_kind k)
{
    return (unsigned)k <= MODEL_REDUCED ? settings_choices(S_SIM_MODEL)[k] : "auto";
}

int model_kind_parse(const char *s, model_kind *k)
{
    int i = settings_choice_index(S_SIM_MODEL, s);
    if (i < 0)
        return -1;
    *k = (model_kind)i;
    return 0;
}

const char *model_solver_name(model_solver s)
{
    return (unsigned)s <= SOLVER_EXACT ? settings_choices(S_SIM_SOLVER)[s] : "auto";
}

int model_solver_parse(const char *s, model_solver *out)
{
    int i = settings_choice_index(S_SIM_SOLVER, s);
    if (i < 0)
        return -1;
    *out = (model_solver)i;
    return 0;
}

const char *model_outcome_name(model_outcome o)
{
    switch (o) {
    case OUTCOME_LATCHED: return "latched";
    case OUTCOME_NOT_STARTED: return "not_started";
    case OUTCOME_TIMEOUT: return "timeout";
    case OUTCOME_RESTS: return "rests";
    case OUTCOME_TURNED_BACK_RESTS: return "turned_back_rests";
    case OUTCOME_TURNED_BACK_OSCILLATES: return "turned_back_oscillates";
    }
    return "?";
}

void model_outcome_describe(const model_result *r, char *buf, size_t len)
{
    const double deg = 180.0 / 3.14159265358979323846;
    const char *w = model_outcome_name(r->outcome);
    switch (r->outcome) {
    case OUTCOME_LATCHED:
        snprintf(buf, len, "%s after %.6g s at %.5g deg/s", w, r->deploy_time, r->latch_speed * deg);
        break;
    case OUTCOME_NOT_STARTED:
        snprintf(buf, len, "%s: the spring torque does not overcome the friction at %.5g deg", w,
                 r->final_angle * deg);
        break;
    case OUTCOME_RESTS:
        snprintf(buf, len, "%s at %.7g deg after %.5g s", w, r->rest_angle * deg, r->rest_time);
        break;
    case OUTCOME_TURNED_BACK_RESTS:
        snprintf(buf, len, "%s: turned back at %.5g deg, rests at %.7g deg after %.5g s", w,
                 r->max_angle * deg, r->rest_angle * deg, r->rest_time);
        break;
    case OUTCOME_TURNED_BACK_OSCILLATES:
        snprintf(buf, len, "%s: turned back at %.5g deg, still moving at %.5g deg after %.5g s", w,
                 r->max_angle * deg, r->final_angle * deg, r->final_time);
        break;
    case OUTCOME_TIMEOUT:
    default:
        snprintf(buf, len, "%s: not latched after %.5g s, at %.5g deg", w, r->final_time,
                 r->final_angle * deg);
        break;
    }
}

void model_outcome_short(const model_result *r, char *buf, size_t len)
{
    const double deg = 180.0 / 3.14159265358979323846;
    const char *w = model_outcome_name(r->outcome);
    switch (r->outcome) {
    case OUTCOME_RESTS:
    case OUTCOME_TURNED_BACK_RESTS:
        snprintf(buf, len, "%s at %.4g deg", w, r->rest_angle * deg);
        break;
    case OUTCOME_TURNED_BACK_OSCILLATES:
        snprintf(buf, len, "%s (max %.4g deg)", w, r->max_angle * deg);
        break;
    case OUTCOME_TIMEOUT:
        snprintf(buf, len, "%s at %.4g deg", w, r->final_angle * deg);
        break;
    default:
        snprintf(buf, len, "%s", w);
        break;
    }
}

void model_derive(const model_params *p, model_derived *out)
{
    double n2 = p->n * p->n;
    out->R = p->R;
    out->k_t = p->k_t;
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

/* ---- the ground test's torques (include/ground.h) ------------------------
 * Kept apart from the paper's model: with every term 0 (orbit, the defaults)
 * none of them is evaluated, so today's results stay identical bit for bit. */

/* P's terms from T (after J_out and T_out hold the paper's values). */
static void ground_params(const ground_terms *t, model_params *p)
{
    p->J_out += t->rig_inertia;
    p->T_out += t->bearing + t->rig_friction;
    p->T_rig = t->rig_friction;
    p->G = t->gravity;
    p->th_down = t->down;
    p->k_air = t->air;
    p->k_h = t->harness_k;
    p->th_h = t->harness_th;
}

/* Any ground torque beyond the Coulomb ones and the rig's inertia. */
static int ground_on(const model_params *p)
{
    return p->G != 0.0 || p->k_h != 0.0 || p->k_air != 0.0 || p->ground_path;
}

/* The harness's elastic torque, gravity's and the air's at (th, w), and
 * their derivatives by th and w.  A term that is 0 (gravity on a vertical
 * hinge or in orbit, no air, no harness spring) is not evaluated: the
 * ground case of configs/ground-vs-orbit.cfg has air and a vertical hinge,
 * and its sine and cosine of an angle times G = 0 cost a run 18 %. */
static double ground_torque(const model_params *p, double th, double w)
{
    double T = p->k_h != 0.0 ? -p->k_h * (th - p->th_h) : 0.0;
    if (p->G != 0.0)
        T -= p->G * sin(th - p->th_down);
    if (p->k_air != 0.0)
        T -= p->k_air * w * fabs(w);
    return T;
}

static void ground_dtorque(const model_params *p, double th, double w, double *d_th, double *d_w)
{
    *d_th = p->G != 0.0 ? -p->k_h - p->G * cos(th - p->th_down) : -p->k_h;
    *d_w = p->k_air != 0.0 ? -2.0 * p->k_air * fabs(w) : 0.0;
}

/* The angle-dependent torque at rest (w = 0): spring, harness, gravity. */
static double static_torque(const model_params *p, double th)
{
    double A = p->k_s * (p->th_pre - th);
    return ground_on(p) ? A + ground_torque(p, th, 0.0) : A;
}

/* A torque at rest as a function of the angle, with its context. */
typedef double (*rest_torque_fn)(const void *ctx, double th);

/* The root of H in [LO, HI] nearest HINT: scanned for a sign change in
 * steps of 0.01 rad outward from HINT, then bisected to the last bit (not
 * found, from rounding at the ends: the middle of [LO, HI]).  (Missing a
 * closer pair of roots within one step only leaves the rest band unused:
 * rest_gap's band test keeps it from ending a run anywhere else.) */
static double rest_root(rest_torque_fn h, const void *ctx, double lo, double hi, double hint, double th_c)
{
    double h0 = fmin(fmax(isfinite(hint) ? hint : th_c, lo), hi), step = 0.01;
    double a = lo, b = hi;      /* the bracket found: h(a), h(b) of opposite signs */
    double fa = h(ctx, a);
    for (int j = 1;; j++) {
        double r0 = h0 + (j - 1) * step, r1 = fmin(h0 + j * step, hi);
        double l0 = h0 - (j - 1) * step, l1 = fmax(h0 - j * step, lo);
        int more = 0;
        if (r0 < hi) {
            double f0 = h(ctx, r0), f1 = h(ctx, r1);
            if ((f0 >= 0) != (f1 >= 0) || f0 == 0) { a = r0; b = r1; fa = f0; break; }
            more = 1;
        }
        if (l0 > lo) {
            double f0 = h(ctx, l1), f1 = h(ctx, l0);
            if ((f0 >= 0) != (f1 >= 0) || f1 == 0) { a = l1; b = l0; fa = f0; break; }
            more = 1;
        }
        if (!more)
            break;              /* not found (rounding at the ends): [lo, hi] */
    }
    for (int it = 0; it < 200; it++) {
        double m = 0.5 * (a + b);
        if (!(m > a && m < b))
            break;
        if ((h(ctx, m) >= 0) == (fa >= 0))
            a = m;
        else
            b = m;
    }
    return 0.5 * (a + b);
}

/* The least curvature K + G cos(th - th_down) of the springs' (K) and
 * gravity's potential within BAND of TH (|cos a - cos b| <= |a - b|). */
static double rest_stiffness(const model_params *p, double k, double th, double band)
{
    return p->G == 0.0 ? k : k + p->G * cos(th - p->th_down) - fabs(p->G) * band;
}

typedef struct static_rest { const model_params *p; int dir; double C; } static_rest;

static double static_rest_torque(const void *ctx, double th)
{
    const static_rest *s = ctx;
    return static_torque(s->p, th) - s->dir * s->C;
}

/* The rest angle of a motion in direction DIR with the Coulomb torque C
 * against it: a root of h(th) = static_torque(th) - dir C.  Without gravity
 * h is linear; with it every root lies in [th_c - G/k, th_c + G/k] (th_c the
 * root without gravity, k = k_s + k_h), where h changes sign, and gravity
 * stronger than the springs makes several: the one nearest HINT (the angle
 * the motion starts from) is taken (rest_root).  *K_REST: the least
 * curvature of the potential within MODEL_REST_BAND of it, the band's
 * stiffness. */
static double ground_rest_angle(const model_params *p, int dir, double C, double hint, double *k_rest)
{
    double k = p->k_s + p->k_h;
    if (!(k > 0)) {             /* nothing restores: no rest band */
        *k_rest = -1.0;
        return p->th_pre;
    }
    double th_c = (p->k_s * p->th_pre + p->k_h * p->th_h - dir * C) / k;
    if (p->G == 0.0) {
        *k_rest = k;
        return th_c;
    }
    double G = fabs(p->G);
    static_rest s = { p, dir, C };
    double th = rest_root(static_rest_torque, &s, th_c - G / k, th_c + G / k, hint, th_c);
    *k_rest = rest_stiffness(p, k, th, MODEL_REST_BAND);
    return th;
}

/* The potential energy about the rest angle TH_EQ, U(th) - U(th_eq), of the
 * static torque and the Coulomb torque: 1/2 k x^2 - G (cos(th - d) -
 * cos(th_eq - d) + sin(th_eq - d) x), x = th - th_eq (U'(th_eq) = 0 gives
 * the linear term). */
static double ground_potential(const model_params *p, double th, double th_eq)
{
    double x = th - th_eq, k = p->k_s + p->k_h;
    double dU = 0.5 * k * x * x;
    if (p->G != 0.0) {
        double dcos = -2.0 * sin(0.5 * (th + th_eq) - p->th_down) * sin(0.5 * x);
        dU -= p->G * (dcos + sin(th_eq - p->th_down) * x);
    }
    return dU;
}

ds_status model_params_from_design(const design *d, double r_ext, model_kind kind,
                                   model_params *p, diag *e)
{
    memset(p, 0, sizeof *p);
    ground_terms gt;
    ds_status gs = ground_terms_from_design(d, &gt, e);
    if (gs != DS_OK)
        return gs;
    p->n = design_get(d, S_GEAR_N);
    p->eta_f = design_get(d, S_GEAR_ETA);
    p->eta_b = design_get(d, S_GEAR_ETA_B);
    /* at the environment's temperature T: R(T) = R_ref (1 + alpha (T - T_ref)),
       k(T) = k_ref (1 + beta (T - T_ref)) for k_e and k_t, and
       R_ext(T) = R_ext (1 + tcr (T - T_ref,ext)) */
    double T = design_get(d, S_ENV_T);
    double fr = 1.0 + design_get(d, S_MOTOR_ALPHA) * (T - design_get(d, S_MOTOR_TREF));
    double fk = 1.0 + design_get(d, S_MOTOR_BETA) * (T - design_get(d, S_MOTOR_TREF));
    double fx = 1.0 + design_get(d, S_CIRCUIT_TCR) * (T - design_get(d, S_CIRCUIT_TREF));
    p->R = design_get(d, S_MOTOR_R) * fr;
    p->R_ext = r_ext * fx;
    p->R_ext_label = r_ext;
    p->R_tot = p->R + p->R_ext;
    p->L = design_get(d, S_MOTOR_L);
    p->k_e = design_get(d, S_MOTOR_KE) * fk;
    p->k_t = design_get(d, S_MOTOR_KT) * fk;
    p->J_out = design_get(d, S_PANEL_J) + design_get(d, S_GEAR_J);
    p->J_r = design_get(d, S_MOTOR_J);
    p->F_out = design_get(d, S_PANEL_F) + design_get(d, S_GEAR_F);
    p->F_r = design_get(d, S_MOTOR_F);
    p->T_out = design_get(d, S_PANEL_TF) + gt.harness + design_get(d, S_GEAR_TF);
    ground_params(&gt, p);
    p->T_r = design_get(d, S_MOTOR_TF);
    p->k_s = design_get(d, S_SPRING_K);
    p->th_pre = design_get(d, S_SPRING_PRE);
    p->th0 = design_get(d, S_DEPLOY_START);
    p->th_latch = design_get(d, S_DEPLOY_LATCH);
    p->rtol = design_get(d, S_SIM_RTOL);
    p->atol = design_get(d, S_SIM_ATOL);
    p->max_time = design_get(d, S_SIM_MAX_TIME);
    p->max_steps = (size_t)design_get(d, S_SIM_MAX_STEPS);
    p->latch_k = design_get(d, S_LATCH_K);
    p->latch_d = design_get(d, S_LATCH_D);
    p->latch_free_play = design_get(d, S_LATCH_FREE_PLAY);
    p->latch_impact_frac = design_get(d, S_LATCH_IMPACT_FRAC);
    p->latch_cam_T = design_get(d, S_LATCH_CAM_T);
    p->latch_cam_travel = design_get(d, S_LATCH_CAM_TRAVEL);
    p->gear_rated_T = d->num[S_GEAR_RATED_T];
    p->gear_peak_T = d->num[S_GEAR_PEAK_T];
    p->latch_path = p->latch_k > 0 || (p->latch_cam_T > 0 && p->latch_cam_travel > 0);
    p->requested = (model_kind)design_choice(d, S_SIM_MODEL);
    if (kind != MODEL_AUTO)
        p->requested = kind;
    if (!(r_ext >= 0) || !isfinite(r_ext))
        return diag_fail(e, DS_ERR_INPUT, "R_ext %g ohm: must be a finite value >= 0", r_ext);
    if (!(fr > 0) || !(fk > 0) || !(fx > 0))
        return diag_fail(e, DS_ERR_INPUT, "at environment.temperature %.6g K the %s would not be "
                         "positive: check the temperature coefficients", T,
                         !(fr > 0) ? "winding resistance" : !(fk > 0) ? "motor constant" : "external resistance");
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
        model_params stiff = *p;
        stiff.k_s += p->latch_k; /* in contact the stop's stiffness adds */
        model_derive(&stiff, &dv);
        p->used = (p->L > 0 && !(dv.tau_e < p->rtol * dv.tau_mech_fast)) ? MODEL_FULL : MODEL_REDUCED;
    } else {
        p->used = p->requested;
    }
    p->solver_requested = (model_solver)design_choice(d, S_SIM_SOLVER);
    if (p->solver_requested == SOLVER_EXACT && !model_params_linear(p))
        return diag_fail(e, DS_ERR_INPUT,
                         "simulation.solver = exact needs a model that is linear between events, and %s "
                         "(%s): use auto, rodas4 or dp45",
                         p->k_air != 0.0 ? "environment.air_density > 0 adds air drag"
                                         : "environment.hinge_tilt > 0 with environment.gravity > 0 adds gravity",
                         p->k_air != 0.0 ? "a torque in w|w|" : "a torque in sin(theta)");
    model_params_pick_solver(p);
    return DS_OK;
}

int model_params_linear(const model_params *p)
{
    return p->G == 0.0 && p->k_air == 0.0;
}

void model_params_pick_solver(model_params *p)
{
    if (p->solver_requested != SOLVER_AUTO)
        p->solver = p->solver_requested;
    else if (model_params_linear(p))
        p->solver = SOLVER_EXACT;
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
 * friction does T |w| of work: one integral of |w| (the path); the gearhead
 * loses (f - 1) n tau_m w, an integral only when it has losses. */

typedef struct sys_ctx {
    const model_params *p;
    int full;          /* 1: state i is integrated                         */
    int lossy;         /* the gear has losses: its mode matters            */
    size_t dim;        /* number of states, quadratures included          */
    size_t q_w2;       /* index of the integral of w^2                    */
    size_t q_path;     /* index of the integral of |w|                    */
    int q_i2;          /* index of the integral of i^2 (full model), or -1*/
    int q_gear;        /* index of the gear losses (lossy gearhead), or -1 */
    int q_air;         /* index of the air drag's work (k_air > 0), or -1 */
    int ground;        /* ground_on(p): the ground torques are evaluated  */
    double k_rest;     /* with them: the rest band's stiffness            */
    double th_hint;    /* the angle a mode starts from (ground_rest_angle)*/
    int dir;           /* +1 deploying, -1 turning back, 0 stuck (w = 0)   */
    double f;          /* reflection factor: 1/eta_b back-driving, eta_f
                          when the motor side drives the output           */
    int backdrive;     /* 1 while the panel back-drives the motor          */
    /* constants of the right-hand side, set by set_mode() */
    double s0;         /* k_s th_pre - dir T_out                           */
    double c_i;        /* reduced model: i = c_i w, c_i = -k_e n / R_tot    */
    double q0, q_w;    /* q = q0 + q_w w - k_t i: dir T_r and F_r n        */
    double fn;         /* f n                                              */
    double J_f;        /* J_out + f n^2 J_r                                */
    double inv_j;      /* 1 / J_f                                          */
    double e_w, e_i;   /* full model: di/dt = e_w w + e_i i                */
    double th_eq;      /* rest angle of the current motion (see rest_gap)  */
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
} sys_ctx;

/* ---- the latch (lock-up; see include/model.h) ------------------------- */

/* The law's pieces: apart (x <= 0); parted while x > 0 (tau_c + tau_d
 * <= 0: no pulling); tau_c + tau_c (tau_d >= tau_c, as at first contact);
 * tau_c + tau_d.  A contact's piece is fixed between events (the piece's
 * formula continues across its boundary within a step, and the boundary's
 * event restarts the solver with the next piece), so that no step
 * integrates across a kink and event states and quadratures are the
 * interpolant's of a smooth solution. */
enum { LR_APART, LR_PARTED, LR_2K, LR_KD };

/* The piece at (X, XD); at x = 0 exactly the contact begins if x' > 0. */
static int eb_piece(double k, double d, double x, double xd)
{
    if (x < 0 || (x == 0 && !(xd > 0)))
        return LR_APART;
    double tc = k * x, td = d * xd;
    if (x > 0 && tc + td <= 0)
        return LR_PARTED;
    if (d > 0 && td >= tc)
        return LR_2K;
    return LR_KD;
}

/* MSL ElastoBacklash's law on piece REG at penetration X with rate XD: the
 * torque and its partial derivatives, and the power the law dissipates,
 * g = (tau - k x) xd (tau - k x is its non-elastic part; the elastic
 * energy is 1/2 k x^2 for x > 0), with g's partials. */
typedef struct eb_eval {
    double tau, dtau_dx, dtau_dxd, g, dg_dx, dg_dxd;
} eb_eval;

static void eb_law(int reg, double k, double d, double x, double xd, eb_eval *o)
{
    memset(o, 0, sizeof *o);
    if (reg == LR_APART)
        return;
    double tc = k * x, td = d * xd;
    if (reg == LR_PARTED) {
        /* no pulling: the bodies part while x > 0, the elastic energy is
           lost: g = -k x xd >= 0 */
        o->g = -tc * xd;
        o->dg_dx = -k * xd;
        o->dg_dxd = -tc;
    } else if (reg == LR_2K) {
        /* tau_c + min(tau_c, tau_d) = 2 tau_c: no jump at first contact */
        o->tau = 2.0 * tc;
        o->dtau_dx = 2.0 * k;
        o->g = tc * xd;
        o->dg_dx = k * xd;
        o->dg_dxd = tc;
    } else {
        o->tau = tc + td;
        o->dtau_dx = k;
        o->dtau_dxd = d;
        o->g = td * xd;
        o->dg_dxd = 2.0 * td;
    }
}

/* The latch's torque on the panel at (TH, W) and its partials, the power
 * it dissipates with its partials, and each contact's torque. */
typedef struct latch_eval {
    double tau, dth, dw, g, g_dth, g_dw, tau_stop, tau_pawl;
} latch_eval;

static void latch_contact(const sys_ctx *c, double th, double w, latch_eval *o)
{
    const model_params *p = c->p;
    eb_eval st, pw;
    eb_law(c->reg_stop, p->latch_k, p->latch_d, th - p->th_latch, w, &st);
    eb_law(c->armed ? c->reg_pawl : LR_APART, p->latch_k, p->latch_d, c->th_pawl - th, -w, &pw);
    o->tau_stop = st.tau;
    o->tau_pawl = pw.tau;
    o->tau = pw.tau - st.tau;
    o->dth = -st.dtau_dx - pw.dtau_dx;
    o->dw = -st.dtau_dxd - pw.dtau_dxd;
    o->g = st.g + pw.g;
    o->g_dth = st.dg_dx - pw.dg_dx;
    o->g_dw = st.dg_dxd - pw.dg_dxd;
}

/* Each contact's piece at Y (after an event). */
static void latch_pieces(sys_ctx *c, const double *y)
{
    const model_params *p = c->p;
    c->reg_stop = eb_piece(p->latch_k, p->latch_d, y[0] - p->th_latch, y[1]);
    c->reg_pawl = c->armed ? eb_piece(p->latch_k, p->latch_d, c->th_pawl - y[0], -y[1]) : LR_APART;
}

static int rhs(double t, const double *y, double *dy, void *params);

/* The pieces just after an event at (T, Y): decided at the state a moment
 * later, y + eps y', eps = 1e-6 of the contact's step cap (far above the
 * event's 1e-12 s location, far below any piece's length), so that a
 * boundary the event sits on is taken on the side the motion goes to. */
static void latch_pieces_after(sys_ctx *c, double t, const double *y)
{
    double dy[ODE_MAX_DIM], yn[ODE_MAX_DIM];
    memcpy(yn, y, c->dim * sizeof *yn);
    if (rhs(t, y, dy, c) == 0) {
        double eps = 1e-6 * c->h_contact;
        yn[0] += eps * dy[0];
        yn[1] += eps * dy[1];
    }
    latch_pieces(c, yn);
}

/* The elastic energy stored in the stop and the pawl at TH. */
static double latch_elastic(const sys_ctx *c, double th)
{
    const model_params *p = c->p;
    double xs = th - p->th_latch, xp = c->th_pawl - th, e = 0.0;
    if (xs > 0)
        e += 0.5 * p->latch_k * xs * xs;
    if (c->armed && xp > 0)
        e += 0.5 * p->latch_k * xp * xp;
    return e;
}

static double rest_torque(const sys_ctx *c, double th);

typedef struct contact_rest { const sys_ctx *c; int dir; double C; } contact_rest;

static double contact_rest_torque(const void *ctx, double th)
{
    const contact_rest *s = ctx;
    return rest_torque(s->c, th) - s->dir * s->C;
}

/* The rest angle against the stop or pawl of a motion in direction DIR
 * with the Coulomb torque C against it, TC = dir C: a minimum of
 *   U(th) = 1/2 k_s (th_pre - th)^2 + 1/2 k_h (th - th_h)^2 - G cos(th - d)
 *           + TC th + latch_elastic(th).
 * Without gravity U is convex: U' = K (th - th_s) + TC + k (th - th_latch)+
 * - k (th_pawl - th)+, K = k_s + k_h, th_s = (k_s th_pre + k_h th_h) / K,
 * is increasing and piecewise linear, its root th_c in the stop's, the
 * pawl's or the free region.  Gravity adds G sin(th - d), so every root
 * lies within G/K of th_c: the one nearest the angle the motion starts
 * from (rest_root, as ground_rest_angle).  *K_REST: the band's stiffness,
 * the least curvature of the springs' and gravity's potential within
 * MODEL_LATCH_BAND of the rest, K + G cos(th_eq - d) - |G| band (k_s alone
 * without harness and gravity: the energy of a 0.01 deg offset on the
 * spring); where gravity leaves that <= 0, the stiffness of a contact that
 * holds across the whole band counts too (it holds the panel against
 * gravity), and <= 0 still: no band. */
static double latch_rest_angle(const sys_ctx *c, int dir, double C, double *k_rest)
{
    const model_params *p = c->p;
    double ks = p->k_s, pre = p->th_pre, k = p->latch_k, TC = dir * C;
    if (p->k_h != 0.0) {
        ks = p->k_s + p->k_h;
        pre = (p->k_s * p->th_pre + p->k_h * p->th_h) / ks;
    }
    double a = pre - TC / ks, th;
    if (a > p->th_latch)
        th = (ks * pre - TC + k * p->th_latch) / (ks + k);
    else if (c->armed && a < c->th_pawl)
        th = (ks * pre - TC + k * c->th_pawl) / (ks + k);
    else
        th = a;
    *k_rest = ks;
    if (p->G == 0.0)
        return th;
    double G = fabs(p->G), band = MODEL_LATCH_BAND;
    contact_rest s = { c, dir, C };
    th = rest_root(contact_rest_torque, &s, th - G / ks, th + G / ks, c->th_hint, th);
    *k_rest = rest_stiffness(p, ks, th, band);
    if (!(*k_rest > 0)) {
        if (th - band > p->th_latch)
            *k_rest += k;
        if (c->armed && th + band < c->th_pawl)
            *k_rest += k;
    }
    return th;
}

/* U(th) - U(th_eq) (above), computed without forming U: each term's
 * difference as a product with th - th_eq. */
static double latch_potential_gap(const sys_ctx *c, double th, double TC)
{
    const model_params *p = c->p;
    double e = c->th_eq;
    double dU = 0.5 * p->k_s * (e - th) * (2.0 * p->th_pre - th - e) + TC * (th - e)
                + latch_elastic(c, th) - latch_elastic(c, e);
    if (p->k_h != 0.0)
        dU += 0.5 * p->k_h * (th - e) * (th + e - 2.0 * p->th_h);
    if (p->G != 0.0)
        /* -G (cos(th - d) - cos(e - d)) */
        dU += 2.0 * p->G * sin(0.5 * (th + e) - p->th_down) * sin(0.5 * (th - e));
    return dU;
}

/* The cam's torque now (0 outside its travel or once the stop is reached). */
static double latch_cam_now(const sys_ctx *c)
{
    return c->in_cam ? c->p->latch_cam_T : 0.0;
}

/* Fix the direction of motion (or stuck, DIR = 0), the gear's mode
 * (back-driven or driving) and the constants. */
static void set_mode(sys_ctx *c, int dir, int backdrive)
{
    const model_params *p = c->p;
    c->dir = dir;
    c->backdrive = backdrive;
    c->f = backdrive ? 1.0 / p->eta_b : p->eta_f;
    c->s0 = p->k_s * p->th_pre - dir * c->T_out_now;
    c->c_i = -p->k_e * p->n / p->R_tot;
    c->q0 = dir * p->T_r;
    c->q_w = p->F_r * p->n;
    c->fn = c->f * p->n;
    c->J_f = p->J_out + c->f * p->n * p->n * p->J_r;
    c->inv_j = 1.0 / c->J_f;
    if (c->full) {
        c->e_w = -p->k_e * p->n / p->L;
        c->e_i = -p->R_tot / p->L;
    }
    /* w = 0, i = 0: k_s (th_pre - th_eq) = dir (T_out + f n T_r).  The
     * motion can settle there only in the mode that holds at that point:
     * tau_m = dir T_r there, back-driven unless T_r = 0 (then both modes
     * share th_eq). */
    c->th_eq = p->th_pre - dir * (c->T_out_now + c->f * p->n * p->T_r) / p->k_s;
    c->eq_valid = dir != 0 && (backdrive || p->T_r == 0.0);
    if (c->compliant && c->contacted) {
        c->th_eq = latch_rest_angle(c, dir, c->T_out_now + c->f * p->n * p->T_r, &c->k_rest);
        c->eq_valid = c->eq_valid && c->k_rest > 0;
    } else if (c->ground) {
        c->th_eq = ground_rest_angle(p, dir, c->T_out_now + c->f * p->n * p->T_r, c->th_hint, &c->k_rest);
        c->eq_valid = c->eq_valid && c->k_rest > 0;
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
    if (c->ground)
        *S += ground_torque(p, y[0], w);
    *q = c->q0 + c->q_w * w - p->k_t * i;
    if (c->compliant) {
        latch_eval L;
        latch_contact(c, y[0], w, &L);
        *S += L.tau;
    }
}

static int rhs(double t, const double *y, double *dy, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    double w = y[1], i = current_of(c, y), S, q;
    if (c->dir == 0) {
        /* stuck: w stays 0, the current decays through the resistors */
        dy[0] = dy[1] = 0.0;
        if (c->full)
            dy[2] = c->e_i * i;
        dy[c->q_w2] = dy[c->q_path] = 0.0;
        if (c->q_i2 >= 0)
            dy[c->q_i2] = i * i;
        if (c->q_gear >= 0)
            dy[c->q_gear] = 0.0;
        if (c->q_latch >= 0)
            dy[c->q_latch] = 0.0;
        if (c->q_cam >= 0)
            dy[c->q_cam] = 0.0;
        if (c->q_air >= 0)
            dy[c->q_air] = 0.0;
        return 0;
    }
    torques(c, y, i, &S, &q);
    double wdot = (S - c->fn * q) * c->inv_j;
    dy[0] = w;
    dy[1] = wdot;
    if (c->full)
        dy[2] = c->e_w * w + c->e_i * i;
    dy[c->q_w2] = w * w;
    dy[c->q_path] = c->dir * w;
    if (c->q_i2 >= 0)
        dy[c->q_i2] = i * i;
    if (c->q_gear >= 0) {
        double tau_m = p->J_r * p->n * wdot + q;
        dy[c->q_gear] = (c->f - 1.0) * p->n * tau_m * w;
    }
    if (c->q_latch >= 0) {
        latch_eval L;
        latch_contact(c, y[0], w, &L);
        dy[c->q_latch] = L.g;
    }
    if (c->q_cam >= 0)
        dy[c->q_cam] = latch_cam_now(c) * c->dir * w;
    if (c->q_air >= 0)
        dy[c->q_air] = p->k_air * w * w * (c->dir * w);
    return 0;
}

/* The analytic Jacobian of rhs() (Rodas4), row-major dim x dim; df/dt = 0.
 * Within a mode (direction and gear mode, or stuck) the mechanical and
 * electrical rows are constant; the quadrature rows are the integrands'
 * derivatives (their columns are zero: the quadratures do not feed back).
 * Stuck, only the current's row (and its integral's) is left. */
static int jacobian(double t, const double *y, double *J, double *dfdt, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    const size_t n = c->dim;
    double w = y[1], i = current_of(c, y);
    memset(J, 0, n * n * sizeof *J);
    memset(dfdt, 0, n * sizeof *dfdt);
    if (c->dir == 0) {
        if (c->full) {
            J[2 * n + 2] = c->e_i;
            J[(size_t)c->q_i2 * n + 2] = 2.0 * i;
        }
        return 0;
    }
    /* d wdot / d(theta, omega, i); d q / d(omega, i); in the reduced model i
     * = c_i w folds into the omega column */
    double dq_dw = c->full ? c->q_w : c->q_w - p->k_t * c->c_i;
    double dq_di = c->full ? -p->k_t : 0.0;
    /* the spring's and the output's viscous slopes; in contact the
     * latch's (its torque is part of S) */
    double kS = p->k_s, cS = p->F_out;
    latch_eval L = { 0 };
    if (c->compliant) {
        latch_contact(c, y[0], w, &L);
        kS -= L.dth;
        cS -= L.dw;
    }
    double dwd[3] = { -kS * c->inv_j, (-cS - c->fn * dq_dw) * c->inv_j,
                      -c->fn * dq_di * c->inv_j };
    if (c->ground) {
        double g_th, g_w;
        ground_dtorque(p, y[0], w, &g_th, &g_w);
        dwd[0] += g_th * c->inv_j;
        dwd[1] += g_w * c->inv_j;
    }
    if (c->q_air >= 0)
        J[(size_t)c->q_air * n + 1] = 3.0 * p->k_air * w * (c->dir * w);
    J[0 * n + 1] = 1.0;
    J[1 * n + 0] = dwd[0];
    J[1 * n + 1] = dwd[1];
    if (c->full) {
        J[1 * n + 2] = dwd[2];
        J[2 * n + 1] = c->e_w;
        J[2 * n + 2] = c->e_i;
    }
    J[c->q_w2 * n + 1] = 2.0 * w;
    J[c->q_path * n + 1] = (double)c->dir;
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
    if (c->q_latch >= 0) {
        J[(size_t)c->q_latch * n + 0] = L.g_dth;
        J[(size_t)c->q_latch * n + 1] = L.g_dw;
    }
    if (c->q_cam >= 0)
        J[(size_t)c->q_cam * n + 1] = latch_cam_now(c) * c->dir;
    return 0;
}

/* ---- the gear's rest band and the break-away test --------------------- */

/* The output torque range a gear at rest passes for motor-side torque x
 * (times n): between eta_f x and x / eta_b, ordered by the sign of x. */
static double gear_hi(const model_params *p, double x)
{
    return x > 0 ? x / p->eta_b : p->eta_f * x;
}

static double gear_lo(const model_params *p, double x)
{
    return x > 0 ? p->eta_f * x : x / p->eta_b;
}

/* > 0 when the spring torque at rest beats the most the friction and the
 * gear can hold forward (break away forward), resp. backward. */
/* The torque on the panel at rest at TH: the spring's, and in contact the
 * latch's (its elastic part: at rest the law is k x). */
static double rest_torque(const sys_ctx *c, double th)
{
    const model_params *p = c->p;
    double A = static_torque(p, th);
    if (c->compliant) {
        if (th > p->th_latch)
            A -= p->latch_k * (th - p->th_latch);
        if (c->armed && th < c->th_pawl)
            A += p->latch_k * (c->th_pawl - th);
    }
    return A;
}

static double break_fwd(const sys_ctx *c, double th, double i)
{
    const model_params *p = c->p;
    double A = rest_torque(c, th);
    return A - c->T_out_now - p->n * gear_hi(p, p->T_r - p->k_t * i);
}

static double break_bwd(const sys_ctx *c, double th, double i)
{
    const model_params *p = c->p;
    double A = rest_torque(c, th);
    return p->n * gear_lo(p, -p->T_r - p->k_t * i) - A - c->T_out_now;
}

/* The direction the panel at rest in state Y moves off in, or 0 if it
 * stays.  Both cannot be positive: hi >= lo and hi, lo are increasing. */
static int rest_decision(const sys_ctx *c, const double *y)
{
    double i = c->full ? y[2] : 0.0;
    if (break_fwd(c, y[0], i) > 0) return +1;
    if (break_bwd(c, y[0], i) > 0) return -1;
    return 0;
}

/* Stuck for good: the current decays monotonically to 0 and the break-away
 * functions are monotone in i, so the band holds forever if it holds now
 * and at i = 0. */
static int stuck_for_good(const sys_ctx *c, const double *y)
{
    return !(break_fwd(c, y[0], 0.0) > 0) && !(break_bwd(c, y[0], 0.0) > 0);
}

/* ---- events --------------------------------------------------------------
 * Each event function is defined in every mode; where it does not apply it
 * is a positive constant (the driver takes every sign anew at a restart). */

enum { EV_LATCH, EV_STOP, EV_GEAR, EV_BREAK_FWD, EV_BREAK_BWD, EV_REST, EV_COUNT,
       /* the latch's, only when it runs (p->latch_path) */
       EV_L_PAWL = EV_COUNT, EV_L_CAM, EV_L_S1, EV_L_S2, EV_L_P1, EV_L_P2, EV_ALL };

static double ev_latch(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return y[0] - c->p->th_latch;
}

/* The speed in the direction of motion falls to 0 (to stick or turn). */
static double ev_stop(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return c->dir == 0 ? 1.0 : c->dir * y[1];
}

/* Motor-side load torque tau_m times the positive (J_out + f n^2 J_r):
 * J_r n S + J_out q, which does not depend on f: both sides of the switch
 * agree on it, so the switch cannot chatter. */
static double gear_torque(const sys_ctx *c, const double *y)
{
    double S, q;
    torques(c, y, current_of(c, y), &S, &q);
    return c->p->J_r * c->p->n * S + c->p->J_out * q;
}

static double ev_gear(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return (c->dir == 0 || !c->lossy) ? 1.0 : gear_torque(c, y);
}

static double ev_break_fwd(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return c->dir != 0 || !c->full ? -1.0 : break_fwd(c, y[0], y[2]);
}

static double ev_break_bwd(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return c->dir != 0 || !c->full ? -1.0 : break_bwd(c, y[0], y[2]);
}

/* V - 1/2 k_s band^2 with V the energy about th_eq (see MODEL_REST_BAND),
 * x = th - th_eq.  Without motor Coulomb friction th_eq is the same in both
 * gear modes and the whole system's energy
 *   V = 1/2 (J_out + n^2 J_r) w^2 + 1/2 k_s x^2 + 1/2 (k_t/k_e) L i^2
 * has dV/dt = -(F_out + n^2 F_r) w^2 - (k_t/k_e) R_tot i^2 - gear losses
 * <= 0 in either mode.  With T_r > 0 the motion can settle only back-
 * driving; there V = 1/2 J_f w^2 + 1/2 k_s x^2 + 1/2 f (k_t/k_e) L i^2 has
 * dV/dt = -(F_out + f n^2 F_r) w^2 - f (k_t/k_e) R_tot i^2 <= 0.  (Both by
 * the equations of motion, whatever k_e and k_t.) */
static double rest_gap(const sys_ctx *c, const double *y)
{
    const model_params *p = c->p;
    double x = y[0] - c->th_eq, w = y[1];
    double J = p->T_r == 0.0 ? p->J_out + p->n * p->n * p->J_r : c->J_f;
    double fl = p->T_r == 0.0 ? 1.0 : c->f;
    if (c->compliant && c->contacted) {
        /* against the stop or pawl: U(th) - U(th_eq) of the springs,
         * gravity, the contact and the Coulomb torques */
        double TC = c->dir * (c->T_out_now + c->f * p->n * p->T_r);
        double V = 0.5 * J * w * w + latch_potential_gap(c, y[0], TC);
        if (c->full)
            V += 0.5 * fl * (p->k_t / p->k_e) * p->L * y[2] * y[2];
        if (p->G != 0.0)
            /* as below: gravity may have other wells */
            return fmax(V - 0.5 * c->k_rest * MODEL_LATCH_BAND * MODEL_LATCH_BAND, fabs(x) - MODEL_LATCH_BAND);
        return V - 0.5 * c->k_rest * MODEL_LATCH_BAND * MODEL_LATCH_BAND;
    }
    double V = 0.5 * J * w * w + (c->ground ? ground_potential(p, y[0], c->th_eq) : 0.5 * p->k_s * x * x);
    if (c->full)
        V += 0.5 * fl * (p->k_t / p->k_e) * p->L * y[2] * y[2];
    if (c->ground)
        /* within the band U - U(th_eq) >= 1/2 k_rest x^2, so V below 1/2
         * k_rest band^2 with |x| < band keeps |x| < band; gravity may have
         * other wells below it, hence the band's own test */
        return fmax(V - 0.5 * c->k_rest * MODEL_REST_BAND * MODEL_REST_BAND, fabs(x) - MODEL_REST_BAND);
    return V - 0.5 * p->k_s * MODEL_REST_BAND * MODEL_REST_BAND;
}

static double ev_rest(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return c->eq_valid ? rest_gap(c, y) : 1.0;
}

/* The latch's events.  The pawl's position (it arms, or a contact
 * begins), the cam's start, and each law's switches (tau_c = tau_d and
 * tau_c + tau_d = 0, with d > 0): restarts, so that no step spans a kink
 * of the torque. */
static double ev_l_pawl(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return c->compliant ? c->th_pawl - y[0] : 1.0;
}

static double ev_l_cam(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    return c->p->latch_cam_T > 0 && c->p->latch_cam_travel > 0 && !c->contacted ? y[0] - c->th_cam : 1.0;
}

static double ev_l_s1(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    return c->compliant && p->latch_d > 0 ? p->latch_k * (y[0] - p->th_latch) - p->latch_d * y[1] : 1.0;
}

static double ev_l_s2(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    return c->compliant && p->latch_d > 0 ? p->latch_k * (y[0] - p->th_latch) + p->latch_d * y[1] : 1.0;
}

static double ev_l_p1(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    return c->armed && p->latch_d > 0 ? p->latch_k * (c->th_pawl - y[0]) + p->latch_d * y[1] : 1.0;
}

static double ev_l_p2(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    return c->armed && p->latch_d > 0 ? p->latch_k * (c->th_pawl - y[0]) - p->latch_d * y[1] : 1.0;
}

/* The step cap with a compliant latch: a step must not jump over a
 * contact (in and out again, no sign change at its ends).  In contact
 * 1/8 of the contact's period 2 pi sqrt(J / (k + k_s)) with the smallest
 * inertia J; approaching a stop, half the time to reach it at the present
 * speed, but not below that. */
static double latch_hmax(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    const model_params *p = c->p;
    double th = y[0], w = y[1], gap;
    if (th > p->th_latch || (c->armed && th < c->th_pawl))
        return c->h_contact;
    if (w > 0)
        gap = p->th_latch - th;
    else if (w < 0 && c->armed)
        gap = th - c->th_pawl;
    else
        return 0.0;
    return fmax(c->h_contact, 0.5 * gap / fabs(w));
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
    int last_dir;      /* the last direction of motion (+1 or -1)          */
    int at_rest;       /* the run ended at rest (stuck for good or settled)*/
    sys_ctx step_sys;  /* the system as it was during the step on_step is
                          handed (handlers change sys at the step's end)  */
    double contact_ke, contact_ke_panel; /* kinetic energies at contact   */
    double t_stop_contact;        /* when the stop's and the pawl's last   */
    double t_pawl_contact;        /* contacts began (a face crossed once may
                                     be seen by two events: counted once)   */
    unsigned stop_k;   /* steps since the stop hook was last asked        */
    int stopped;       /* the stop hook stopped the run                   */
} run_ctx;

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

/* Whether the stop hook asks the run to stop at T (asked every 16 steps). */
static int stop_asked(run_ctx *rc, double t)
{
    if (!g_stop.fn || (++rc->stop_k & 15u) != 0)
        return 0;
    if (g_stop.fn(t, g_stop.user) != 0)
        rc->stopped = 1;
    return rc->stopped;
}

/* Start moving in direction DIR from rest: the gear's mode follows the sign
 * of the power through it, dir tau_m (tau_m's sign at w = 0 is that of
 * gear_torque, which does not depend on the mode). */
static void start_moving(run_ctx *rc, int dir, const double *y)
{
    sys_ctx *c = &rc->sys;
    c->th_hint = y[0];
    set_mode(c, dir, 1);
    if (c->lossy)
        set_mode(c, dir, dir * gear_torque(c, y) >= 0.0);
    if (rc->last_dir != 0 && dir != rc->last_dir)
        rc->r->reversals++;
    if (dir < 0)
        rc->r->turned_back = 1;
    rc->last_dir = dir;
}

/* The panel is at rest at Y (w = 0): move off, or stick (for good or while
 * a current decays).  Returns the driver's action. */
static int come_to_rest(run_ctx *rc, double t, double *y)
{
    y[1] = 0.0; /* the event's own zero */
    int dir = rest_decision(&rc->sys, y);
    if (dir != 0) {
        start_moving(rc, dir, y);
        return ODE_EVENT_RESTART;
    }
    rc->r->sticks++;
    if (stuck_for_good(&rc->sys, y)) {
        rc->at_rest = 1;
        rc->r->rest_time = t;
        rc->r->rest_angle = y[0];
        set_mode(&rc->sys, 0, rc->sys.backdrive);
        return ODE_EVENT_STOP;
    }
    set_mode(&rc->sys, 0, rc->sys.backdrive);
    return ODE_EVENT_RESTART;
}

/* The run ends at rest in the band about th_eq. */
static int settle(run_ctx *rc, double t)
{
    rc->at_rest = 1;
    rc->r->rest_time = t;
    rc->r->rest_angle = rc->sys.th_eq;
    return ODE_EVENT_STOP;
}

/* The Coulomb torque changed (the cam starts or ends): new constants, and
 * the gear's mode anew from the sign of the power through it (the jump of
 * the torque may reverse it). */
static void latch_remode(run_ctx *rc, const double *y)
{
    sys_ctx *c = &rc->sys;
    c->T_out_now = c->p->T_out + latch_cam_now(c);
    set_mode(c, c->dir, c->backdrive);
    if (c->lossy && c->dir != 0) {
        int bd = c->dir * gear_torque(c, y) >= 0.0;
        if (bd != c->backdrive) {
            set_mode(c, c->dir, bd);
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
static int is_impact(const run_ctx *rc, double v)
{
    return v > 0 && v >= rc->sys.p->latch_impact_frac * rc->r->latch_speed;
}

/* The panel crosses the stop's face: the first contact latches it (the
 * deployment's time and speed), the pawl has dropped, the cam is done. */
static int latch_stop_event(run_ctx *rc, double t, const double *y)
{
    sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    model_result *r = rc->r;
    /* (the stop's face crossed once may be seen by two events: the stop's,
     * and the pawl's located just past it) */
    if (y[1] > 0 && t != rc->t_stop_contact) {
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

static int latch_event(run_ctx *rc, int index, double t, const double *y)
{
    sys_ctx *c = &rc->sys;
    /* an event at the stop's face (the pawl's, without free play) may be
     * located just past it, or on it: the stop's own is then not seen to
     * cross (its function is 0 where the step restarts) */
    if (c->compliant && y[0] >= c->p->th_latch && y[1] > 0
        && (!c->contacted || (index == EV_L_PAWL && c->th_pawl == c->p->th_latch)))
        latch_stop_event(rc, t, y);
    if (index == EV_L_PAWL) {
        if (y[1] > 0 && !c->armed) {
            c->armed = 1; /* passed: it holds from now on */
            set_mode(c, c->dir, c->backdrive);
        } else if (y[1] < 0 && c->armed && t != rc->t_pawl_contact) {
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

static int on_event(int index, double t, double *y, void *user)
{
    run_ctx *rc = user;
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
        set_mode(&rc->sys, rc->sys.dir, !rc->sys.backdrive);
        rc->r->mode_switches++;
        act = ODE_EVENT_RESTART;
        break;
    case EV_BREAK_FWD:
    case EV_BREAK_BWD:
        start_moving(rc, index == EV_BREAK_FWD ? +1 : -1, y);
        act = ODE_EVENT_RESTART;
        break;
    case EV_REST:
        return settle(rc, t);
    default:
        return ODE_EVENT_CONTINUE;
    }
    if (rc->sys.compliant)
        latch_pieces_after(&rc->sys, t, y);
    /* a new mode may start inside the band already (V of the new mode or
     * direction, not crossing it): then it has settled here */
    if (act == ODE_EVENT_RESTART && rc->sys.eq_valid && rest_gap(&rc->sys, y) <= 0)
        return settle(rc, t);
    return act;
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

/* Largest magnitude of component IDX on the step: the ends and the
 * interior extrema of either sign. */
static double step_peak(const ode_dense *d, size_t idx)
{
    double end = fabs(ode_dense_eval1(d, idx, d->t1));
    return fmax(end, fmax(interior_max(d, idx, 1.0), interior_max(d, idx, -1.0)));
}

/* The largest contact torque (stop or pawl) at Y. */
static double latch_torque_at(const sys_ctx *c, const double *y)
{
    latch_eval L;
    latch_contact(c, y[0], y[1], &L);
    return fmax(L.tau_stop, L.tau_pawl);
}

/* The torque through the gear's output at Y, signed: J_out w' = S - f n
 * tau_m, the gear passes f n tau_m (f for the way power flows).  Stuck (w
 * held at 0) it is not counted: it is then within the friction band.
 * Affine in the state within a step of a linear design. */
static double gear_signed_at(const sys_ctx *c, const double *y)
{
    if (c->dir == 0)
        return 0.0;
    double S, q;
    torques(c, y, current_of(c, y), &S, &q);
    double wdot = (S - c->fn * q) * c->inv_j;
    return c->fn * (c->p->J_r * c->p->n * wdot + q);
}

/* |torque through the gear's output| at Y. */
static double gear_torque_at(const sys_ctx *c, const double *y)
{
    return fabs(gear_signed_at(c, y));
}

/* The largest value of F along the step's interpolant: 8 equal parts,
 * then golden-section search about the best of them. */
static double step_fmax(const ode_dense *d, const sys_ctx *c,
                        double (*F)(const sys_ctx *, const double *))
{
    enum { PARTS = 8 };
    double y[ODE_MAX_DIM], best = -HUGE_VAL, h = (d->t1 - d->t0) / PARTS;
    int jb = 0;
    for (int j = 0; j <= PARTS; j++) {
        ode_dense_eval(d, j == PARTS ? d->t1 : d->t0 + j * h, y);
        double v = F(c, y);
        if (v > best) {
            best = v;
            jb = j;
        }
    }
    if (!(h > 0))
        return best;
    const double gr = 0.6180339887498949;
    double a = d->t0 + (jb > 0 ? jb - 1 : 0) * h, b = jb < PARTS ? d->t0 + (jb + 1) * h : d->t1;
    double x1 = b - gr * (b - a), x2 = a + gr * (b - a), f1, f2;
    ode_dense_eval(d, x1, y);
    f1 = F(c, y);
    ode_dense_eval(d, x2, y);
    f2 = F(c, y);
    for (int it = 0; it < 40; it++) {
        if (f1 > f2) {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - gr * (b - a);
            ode_dense_eval(d, x1, y);
            f1 = F(c, y);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + gr * (b - a);
            ode_dense_eval(d, x2, y);
            f2 = F(c, y);
        }
    }
    return fmax(best, fmax(f1, f2));
}

/* Each contact's torque at Y: affine in the state within a step of a
 * linear design, whose modes and contact pieces are fixed between events. */
static double stop_torque_at(const sys_ctx *c, const double *y)
{
    latch_eval L;
    latch_contact(c, y[0], y[1], &L);
    return L.tau_stop;
}

static double pawl_torque_at(const sys_ctx *c, const double *y)
{
    latch_eval L;
    latch_contact(c, y[0], y[1], &L);
    return L.tau_pawl;
}

/* P'(s) for P(s) = sum_k p_k s^k of degree 4 at most. */
static double poly_d1(const double *p, double s)
{
    return p[1] + s * (2.0 * p[2] + s * (3.0 * p[3] + s * 4.0 * p[4]));
}

/* The stationary points of P (degree <= 4, p[0..4]) in (0, SMAX): P' is
 * monotone between the roots of P'' (a quadratic, solved in closed form
 * with the cancellation-free form of its roots), so each of those pieces
 * holds at most one root of P', found by bisection when P' changes sign
 * over it (to the last bit: at most 64 halvings).  Returns how many. */
static int poly_stationary(const double *p, double smax, double *out)
{
    double e0 = 2.0 * p[2], e1 = 6.0 * p[3], e2 = 12.0 * p[4];   /* P'' */
    double brk[4] = { 0.0 };
    int nb = 1, n = 0;
    if (e2 != 0.0) {
        double disc = e1 * e1 - 4.0 * e2 * e0;
        if (disc >= 0.0) {
            double qq = -0.5 * (e1 + copysign(sqrt(disc), e1));
            double r1 = qq / e2, r2 = qq != 0.0 ? e0 / qq : r1;
            if (r1 > r2) { double tmp = r1; r1 = r2; r2 = tmp; }
            if (r1 > 0.0 && r1 < smax) brk[nb++] = r1;
            if (r2 > 0.0 && r2 < smax && r2 != r1) brk[nb++] = r2;
        }
    } else if (e1 != 0.0) {
        double r1 = -e0 / e1;
        if (r1 > 0.0 && r1 < smax) brk[nb++] = r1;
    }
    brk[nb++] = smax;
    for (int j = 0; j + 1 < nb; j++) {
        double a = brk[j], b = brk[j + 1], fa = poly_d1(p, a), fb = poly_d1(p, b);
        if (fa == 0.0) {
            if (a > 0.0) out[n++] = a;
            continue;
        }
        if (!(fa * fb < 0.0))
            continue;
        for (int it = 0; it < 64; it++) {
            double m = 0.5 * (a + b), fm = poly_d1(p, m);
            if (!(m > a && m < b))
                break;
            if ((fm < 0.0) == (fa < 0.0)) { a = m; fa = fm; } else b = m;
        }
        out[n++] = 0.5 * (a + b);
    }
    return n;
}

/* The least and largest values, *LO and *HI, of F over the step, F affine in the state (a
 * linear design's function within one mode and contact piece): F along the
 * interpolant is then a polynomial in s = (t - t0)/h of the interpolant's
 * degree (3 for RODAS4, 4 for DP45), whose extrema over [t0, t1] are at
 * its ends or at its stationary points, all found (poly_stationary);
 * F itself is evaluated there, the polynomial only places them.  F's
 * coefficients are read off at 0 and the unit states. */
static void step_affine_range(const ode_dense *d, const sys_ctx *c,
                              double (*F)(const sys_ctx *, const double *), double *lo, double *hi)
{
    int n = c->full ? 3 : 2;
    double y[ODE_MAX_DIM] = { 0 }, cv[3], f0 = F(c, y);
    for (int j = 0; j < n; j++) {
        y[j] = 1.0;
        cv[j] = F(c, y) - f0;
        y[j] = 0.0;
    }
    /* the interpolant's monomial coefficients, component by component */
    double p[5] = { 0 };
    for (int j = 0; j < n; j++) {
        const double r0 = d->r[0][j], r1 = d->r[1][j], r2 = d->r[2][j], r3 = d->r[3][j];
        double m[5];
        if (d->method == ODE_RODAS4) {
            /* (1-s) r0 + s r1 + s(1-s) r2 + s^2 (1-s) r3 */
            m[0] = r0; m[1] = (r1 - r0) + r2; m[2] = r3 - r2; m[3] = -r3; m[4] = 0.0;
        } else {
            /* r0 + s r1 + s(1-s) r2 + s^2 (1-s) r3 + s^2 (1-s)^2 r4 */
            const double r4 = d->r[4][j];
            m[0] = r0; m[1] = r1 + r2; m[2] = (r3 - r2) + r4; m[3] = -r3 - 2.0 * r4; m[4] = r4;
        }
        for (int k = 1; k < 5; k++)
            p[k] += cv[j] * m[k];
    }
    double st[3], v = F(c, (ode_dense_eval(d, d->t0, y), y));
    *lo = *hi = v;
    ode_dense_eval(d, d->t1, y);
    v = F(c, y);
    *lo = fmin(*lo, v);
    *hi = fmax(*hi, v);
    int ns = poly_stationary(p, (d->t1 - d->t0) / d->h, st);
    for (int k = 0; k < ns; k++) {
        ode_dense_eval(d, d->t0 + st[k] * d->h, y);
        v = F(c, y);
        *lo = fmin(*lo, v);
        *hi = fmax(*hi, v);
    }
}

/* The latch's peaks over a step, with the system as it was in the step.
 * A linear design's are the affine functions' maxima on the interpolant
 * (a contact whose piece carries no torque is skipped); a nonlinear one's
 * (air drag, gravity on a tilted hinge) the sampled search of step_fmax. */
static void latch_step(run_ctx *rc, const ode_dense *d)
{
    const sys_ctx *c = &rc->step_sys;
    model_result *r = rc->r;
    if (!c->compliant)
        return;
    double lt, gt;
    if (model_params_linear(c->p) && d->h > 0.0) {
        double lo, hi;
        lt = gt = 0.0;
        if (c->reg_stop == LR_2K || c->reg_stop == LR_KD) {
            step_affine_range(d, c, stop_torque_at, &lo, &hi);
            lt = hi;
        }
        if (c->armed && (c->reg_pawl == LR_2K || c->reg_pawl == LR_KD)) {
            step_affine_range(d, c, pawl_torque_at, &lo, &hi);
            lt = fmax(lt, hi);
        }
        if (c->dir != 0) {
            step_affine_range(d, c, gear_signed_at, &lo, &hi);
            gt = fmax(hi, -lo);
        }
    } else {
        lt = step_fmax(d, c, latch_torque_at);
        gt = step_fmax(d, c, gear_torque_at);
    }
    if (lt > r->latch_peak_torque)
        r->latch_peak_torque = lt;
    if (gt > r->gear_peak_torque)
        r->gear_peak_torque = gt;
    if (c->contacted) {
        double th_min = fmin(ode_dense_eval1(d, 0, d->t1), -interior_max(d, 0, -1.0));
        if (c->p->th_latch - th_min > r->latch_rebound)
            r->latch_rebound = c->p->th_latch - th_min;
    }
}

/* The sampler's calls for a stretch of the trajectory ending at T1: each
 * grid point up to T1 (or T1 itself when dt <= 0), the state from AT(SRC,
 * t, y).  Returns 0, or 1 when the sampler failed. */
typedef void (*state_at_fn)(const void *src, double t, double *y);

/* One sample at TS; 0, MODEL_SAMPLE_COARSER, or 1 when the sampler failed. */
static int sample_one(run_ctx *rc, double ts, state_at_fn at, const void *src)
{
    double y[ODE_MAX_DIM];
    at(src, ts, y);
    int sr = rc->sample(ts, y[0], y[1], current_of(&rc->sys, y), rc->user);
    if (sr != 0 && sr != MODEL_SAMPLE_COARSER) {
        rc->sample_failed = 1;
        return 1;
    }
    rc->last_sample_t = ts;
    return sr;
}

static int sample_until(run_ctx *rc, double t1, state_at_fn at, const void *src)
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

static void dense_at(const void *src, double t, double *y)
{
    ode_dense_eval(src, t, y);
}

static int on_step(const ode_dense *d, void *user)
{
    run_ctx *rc = user;
    model_result *r = rc->r;
    const sys_ctx *c = &rc->sys;

    if (stop_asked(rc, d->t1))
        return 1;

    if (rc->sys.latch) {
        latch_step(rc, d);
        rc->step_sys = rc->sys;
    }
    /* peaks: at the step's end, and inside where the derivative turns */
    double w_pk = step_peak(d, 1);
    if (w_pk > r->peak_speed)
        r->peak_speed = w_pk;
    if (c->full) {
        double i_pk = step_peak(d, 2);
        if (i_pk > r->peak_current)
            r->peak_current = i_pk;
    }
    double th_pk = fmax(ode_dense_eval1(d, 0, d->t1), interior_max(d, 0, 1.0));
    if (th_pk > r->max_angle)
        r->max_angle = th_pk;
    if (rc->sample && sample_until(rc, d->t1, dense_at, d))
        return 1;
    return 0;
}

/* The ground test's ledger entries (0 in orbit: none is computed). */
static void ground_ledger(const sys_ctx *c, const double *y, model_result *r)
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

/* The system of P: its states and quadratures; returns the dimension. */
static size_t sys_init(sys_ctx *c, const model_params *p)
{
    c->p = p;
    c->full = (p->used == MODEL_FULL);
    c->lossy = (p->eta_b != 1.0 || p->eta_f != 1.0);
    size_t dim = c->full ? 3 : 2;
    c->q_w2 = dim++;
    c->q_path = dim++;
    c->q_i2 = c->full ? (int)dim++ : -1;
    c->q_gear = c->lossy ? (int)dim++ : -1;
    c->q_air = p->k_air != 0.0 ? (int)dim++ : -1;
    c->ground = ground_on(p);
    c->T_out_now = p->T_out;      /* + the cam's, once the latch is set up */
    c->q_latch = c->q_cam = -1;
    c->dim = dim;
    return dim;
}

double model_jacobian_check(const model_params *p, const double *y0, int dir)
{
    sys_ctx c;
    memset(&c, 0, sizeof c);
    size_t n = sys_init(&c, p), ns = c.full ? 3 : 2;
    set_mode(&c, dir, 1);
    double y[ODE_MAX_DIM] = { 0 }, J[ODE_MAX_DIM * ODE_MAX_DIM], dfdt[ODE_MAX_DIM];
    double fp[ODE_MAX_DIM], fm[ODE_MAX_DIM];
    memcpy(y, y0, ns * sizeof *y);
    jacobian(0.0, y, J, dfdt, &c);
    double worst = 0.0;
    for (size_t j = 0; j < ns; j++) {
        double h = 1e-6 * fmax(1.0, fabs(y[j])), yj = y[j];
        y[j] = yj + h;
        rhs(0.0, y, fp, &c);
        y[j] = yj - h;
        rhs(0.0, y, fm, &c);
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

/* The energy ledger and the kinetic energies from the final state Y. */
static void ledger(const sys_ctx *c, const double *y, model_result *r)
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
        r->e_latch_elastic = c->compliant ? latch_elastic(c, y[0]) : 0.0;
        r->e_latch_damping = c->q_latch >= 0 ? y[c->q_latch] : 0.0;
        r->e_latch_cam = c->q_cam >= 0 ? y[c->q_cam] : 0.0;
        sum += r->e_latch_elastic + r->e_latch_damping + r->e_latch_cam;
    }
    r->energy_imbalance = r->e_spring != 0 ? (r->e_spring - sum) / r->e_spring : 0.0;
}

/* The latch's part of the system: its quadratures after the others, the
 * pawl's and the cam's places, whether the panel starts inside the cam. */
static void latch_setup(run_ctx *rc, size_t *dim)
{
    sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    c->latch = 1;
    c->compliant = p->latch_k > 0;
    c->th_pawl = p->th_latch - p->latch_free_play;
    c->th_cam = p->th_latch - p->latch_cam_travel;
    c->in_cam = p->latch_cam_T > 0 && p->latch_cam_travel > 0 && p->th0 >= c->th_cam && p->th0 < p->th_latch;
    c->T_out_now = p->T_out + latch_cam_now(c);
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

/* ---- the exact solver (simulation.solver = "exact") ----------------------
 * Within a mode (direction, gear mode, the latch's pieces, the Coulomb
 * torques) the system is x' = A x + b, solved in closed form by lti (see
 * include/lti.h): A is the analytic Jacobian's state block and b = rhs(0);
 * every event function but the rest energy is affine in the state, c . x
 * + d with d its value at 0 and c_j its value at the unit vector e_j less
 * d; every quadrature's integrand is quadratic, x^T Q x + l . x + c0 from
 * its values at 0, +-e_j and e_i + e_j.  So the physics is the same
 * right-hand side and the same event functions as the step-by-step
 * solvers', read off as matrices.  Each piece runs to the first event (the
 * lti root search cannot step over one), and the handlers of the step-by-
 * step path (on_event) decide the next mode.  The rest energy V is
 * non-increasing within a mode (rest_gap): it can have fallen below its
 * band within a piece only if it is below at the piece's end, where it is
 * looked at, then located by bisection.  Peaks are the closed form's
 * stationary points (roots of the derivative), the ledger's integrals are
 * lti's closed-form integrals, samples the closed form at their times. */

#define EXACT_NQ 8 /* quadratures: w^2, path, i^2, gear, air, latch, cam */
#define EXACT_CACHE 32 /* modes kept: direction, gear mode and the latch's pieces */

typedef struct exact_piece {
    lti_piece pc;
    int n;                      /* states: 2 (reduced) or 3 (full)          */
    double t0;                  /* the piece's start, absolute time          */
    double x0[ODE_MAX_DIM];     /* the whole state there, quadratures too    */
} exact_piece;

/* The piece's state at absolute time T (quadratures: as at the start). */
static void exact_at(const void *src, double t, double *y)
{
    const exact_piece *e = src;
    memcpy(y, e->x0, sizeof e->x0);
    lti_state(&e->pc, t - e->t0, y, NULL);
}

/* The functions whose peaks a run reports, each affine within a piece:
 * the speed, the current (full model), the latch's contact torques and the
 * gear's signed output torque (compliant latch). */
enum { W_SPEED, W_CURRENT, W_TAU_STOP, W_TAU_PAWL, W_TAU_GEAR, W_COUNT };

static double ev_tau_stop(double t, const double *y, void *params)
{
    (void)t;
    latch_eval L;
    latch_contact(params, y[0], y[1], &L);
    return L.tau_stop;
}

static double ev_tau_pawl(double t, const double *y, void *params)
{
    (void)t;
    latch_eval L;
    latch_contact(params, y[0], y[1], &L);
    return L.tau_pawl;
}

static double ev_tau_gear(double t, const double *y, void *params)
{
    (void)t;
    const sys_ctx *c = params;
    double S, q;
    torques(c, y, current_of(c, y), &S, &q);
    double wdot = (S - c->fn * q) * c->inv_j;
    return c->fn * (c->p->J_r * c->p->n * wdot + q);
}

static double ev_speed(double t, const double *y, void *params)
{
    (void)t;
    (void)params;
    return y[1];
}

static double ev_current(double t, const double *y, void *params)
{
    (void)t;
    return current_of(params, y);
}

static const ode_event_fn watch_fn[W_COUNT] = { ev_speed, ev_current, ev_tau_stop, ev_tau_pawl, ev_tau_gear };

/* The result watched function K's peak goes to. */
static double *peak_of(model_result *r, int k)
{
    return k == W_SPEED ? &r->peak_speed
           : k == W_CURRENT ? &r->peak_current
           : k == W_TAU_GEAR ? &r->gear_peak_torque
                             : &r->latch_peak_torque;
}

/* Whether the run reports watched function K's peak: the current only in
 * the full model, the torques only with a compliant latch. */
static int watched(const sys_ctx *c, int k)
{
    return !((k == W_CURRENT && !c->full) || (k >= W_TAU_STOP && !c->compliant));
}

/* One mode as the closed form needs it, read off the right-hand side and
 * the event functions once (they are affine, the integrands quadratic, in
 * the state) and kept for the mode's next pieces. */
/* What rhs and the event functions depend on beyond P: a mode. */
typedef struct exact_key {
    int dir, backdrive, reg_stop, reg_pawl, armed, contacted, in_cam;
    double T_out_now;
} exact_key;

static exact_key key_of(const sys_ctx *c)
{
    exact_key k = { c->dir, c->backdrive, c->reg_stop, c->reg_pawl, c->armed, c->contacted, c->in_cam,
                    c->T_out_now };
    return k;
}

static int key_eq(const exact_key *a, const exact_key *b)
{
    return a->dir == b->dir && a->backdrive == b->backdrive && a->reg_stop == b->reg_stop
           && a->reg_pawl == b->reg_pawl && a->armed == b->armed && a->contacted == b->contacted
           && a->in_cam == b->in_cam && a->T_out_now == b->T_out_now;
}

typedef struct exact_mode {
    int used;
    unsigned long stamp;          /* last use, for replacement              */
    exact_key key;
    lti_status st;                /* LTI_OK, or why the closed form cannot  */
    lti_mode m;
    double ev_c[EV_ALL][3], ev_d[EV_ALL];   /* event j: ev_c . x + ev_d    */
    double ev_ka[EV_ALL], ev_na[EV_ALL];    /* and its mode part (lti_fn_eq) */
    double w_c[W_COUNT][3], w_d[W_COUNT];   /* the peaks' functions        */
    double w_ka[W_COUNT], w_na[W_COUNT];
    double Q[EXACT_NQ][9], l[EXACT_NQ][3], c0[EXACT_NQ]; /* quadrature k's
                                     integrand x^T Q x + l . x + c0       */
    double L[EXACT_NQ][3], ceq[EXACT_NQ]; /* and lti_quad_prepare's terms  */
} exact_mode;

typedef struct exact_cache {
    exact_mode mode[EXACT_CACHE];
    unsigned long clock;
} exact_cache;

/* c . x + d of the affine function EV: d its value at 0, c_j at e_j less d. */
static void affine_of(ode_event_fn ev, sys_ctx *c, int n, double *cv, double *d)
{
    double y[ODE_MAX_DIM] = { 0 };
    *d = ev(0.0, y, c);
    cv[0] = cv[1] = cv[2] = 0.0;
    for (int j = 0; j < n; j++) {
        y[j] = 1.0;
        cv[j] = ev(0.0, y, c) - *d;
        y[j] = 0.0;
    }
}

/* The quadratures' integrands (rhs's entries from N on) at a state with
 * only y[i] (and y[j]) set. */
static void quad_at(sys_ctx *c, int n, int i, double vi, int j, double vj, double *out)
{
    double y[ODE_MAX_DIM] = { 0 }, dy[ODE_MAX_DIM];
    if (i >= 0)
        y[i] += vi;
    if (j >= 0)
        y[j] += vj;
    rhs(0.0, y, dy, c);
    for (size_t k = (size_t)n; k < c->dim; k++)
        out[k - (size_t)n] = dy[k];
}

/* Fill M for the current mode of C. */
static void exact_mode_fill(exact_mode *M, sys_ctx *c, const ode_event *events, size_t nev)
{
    int n = c->full ? 3 : 2;
    double J[ODE_MAX_DIM * ODE_MAX_DIM], dfdt[ODE_MAX_DIM], dy[ODE_MAX_DIM], z[ODE_MAX_DIM] = { 0 };
    double A[9], b[3];
    jacobian(0.0, z, J, dfdt, c);
    rhs(0.0, z, dy, c);
    for (int i = 0; i < n; i++) {
        b[i] = dy[i];
        for (int j = 0; j < n; j++)
            A[i * n + j] = J[(size_t)i * c->dim + (size_t)j];
    }
    M->st = lti_mode_init(&M->m, n, A, b);
    for (size_t j = 0; j < nev; j++)
        if (j != EV_REST)
            affine_of(events[j].g, c, n, M->ev_c[j], &M->ev_d[j]);
    for (int k = 0; k < W_COUNT; k++)
        if (watched(c, k))
            affine_of(watch_fn[k], c, n, M->w_c[k], &M->w_d[k]);
    /* x^T Q x + l . x + c0 from the values at 0, +-e_i and e_i + e_j */
    size_t nq = c->dim - (size_t)n;
    double f0[EXACT_NQ], fp[3][EXACT_NQ], fm[3][EXACT_NQ], fij[EXACT_NQ];
    if (nq > EXACT_NQ)
        nq = EXACT_NQ;
    quad_at(c, n, -1, 0, -1, 0, f0);
    for (int i = 0; i < n; i++) {
        quad_at(c, n, i, 1.0, -1, 0, fp[i]);
        quad_at(c, n, i, -1.0, -1, 0, fm[i]);
    }
    for (size_t q = 0; q < nq; q++) {
        M->c0[q] = f0[q];
        for (int i = 0; i < n; i++) {
            M->l[q][i] = 0.5 * (fp[i][q] - fm[i][q]);
            M->Q[q][i * n + i] = 0.5 * (fp[i][q] + fm[i][q]) - f0[q];
        }
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            quad_at(c, n, i, 1.0, j, 1.0, fij);
            for (size_t q = 0; q < nq; q++)
                M->Q[q][i * n + j] = M->Q[q][j * n + i] = 0.5 * (fij[q] - fp[i][q] - fp[j][q] + f0[q]);
        }
    if (M->st != LTI_OK)
        return;
    for (size_t q = 0; q < nq; q++)
        lti_quad_prepare(&M->m, M->Q[q], M->l[q], M->c0[q], M->L[q], &M->ceq[q]);
    for (size_t j = 0; j < nev; j++)
        if (j != EV_REST)
            lti_fn_eq(&M->m, M->ev_c[j], M->ev_d[j], &M->ev_ka[j], &M->ev_na[j]);
    for (int k = 0; k < W_COUNT; k++)
        if (watched(c, k))
            lti_fn_eq(&M->m, M->w_c[k], M->w_d[k], &M->w_ka[k], &M->w_na[k]);
}

/* The mode of C from the cache, filled on first use. */
static const exact_mode *exact_mode_of(exact_cache *X, sys_ctx *c, const ode_event *events, size_t nev,
                                       size_t *evals)
{
    exact_mode *M = NULL, *old = &X->mode[0];
    exact_key key = key_of(c);
    for (int k = 0; k < EXACT_CACHE; k++) {
        exact_mode *q = &X->mode[k];
        if (q->used && key_eq(&q->key, &key)) {
            M = q;
            break;
        }
        if (!q->used) {
            old = q; /* the slots fill in order: none used after it */
            break;
        }
        if (q->stamp < old->stamp)
            old = q;
    }
    if (!M) {
        M = old;
        M->used = 1;
        M->key = key;
        exact_mode_fill(M, c, events, nev);
        *evals += c->full ? 12u : 8u;
    }
    M->stamp = ++X->clock;
    return M;
}

/* The ledger's integrals over the piece [0, H], added to Y's quadratures
 * (PHI_H: lti_phi's values at H). */
static void exact_quadratures(const sys_ctx *c, const exact_mode *M, const exact_piece *e, double h,
                              const double *phi_h, double *y)
{
    int n = e->n;
    lti_quad_ints G;
    lti_quad_moments mo;
    lti_quad_gram_phi(&M->m, h, phi_h, &G);
    lti_quad_moments_of(&e->pc, &G, &mo);
    for (size_t k = (size_t)n; k < c->dim && k - (size_t)n < EXACT_NQ; k++) {
        size_t q = k - (size_t)n;
        y[k] += lti_quad_from_moments(n, &mo, M->Q[q], M->L[q], M->ceq[q], h);
    }
}

/* Stuck in the full model: theta and w = 0 held, i = i0 e^{-t / tau_e}.
 * The break-away functions are monotone in i, so in t: each crosses at
 * most once, bracketed by its value at t_hi.  Returns the event (-1: none)
 * and its time after T in *TE. */
static int exact_stuck(run_ctx *rc, double t, double *y, double t_hi, double *te)
{
    sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    double tau = p->L / p->R_tot, i0 = y[2], h = t_hi - t;
    int best = -1;
    double tb = h;
    for (int ev = EV_BREAK_FWD; ev <= EV_BREAK_BWD; ev++) {
        double (*g)(const sys_ctx *, double, double) = ev == EV_BREAK_FWD ? break_fwd : break_bwd;
        if (g(c, y[0], i0) > 0 || !(g(c, y[0], i0 * exp(-h / tau)) > 0))
            continue;
        double a = 0.0, b = h;
        for (int it = 0; it < 200 && b - a > 1e-14 * (t + b); it++) {
            double m = 0.5 * (a + b);
            if (!(m > a && m < b))
                break;
            if (g(c, y[0], i0 * exp(-m / tau)) > 0)
                b = m;
            else
                a = m;
        }
        if (best < 0 || b < tb) {
            best = ev;
            tb = b;
        }
    }
    *te = tb;
    if (c->q_i2 >= 0)
        y[c->q_i2] += i0 * i0 * 0.5 * tau * -expm1(-2.0 * tb / tau);
    return best;
}

static void stuck_at(const void *src, double t, double *y)
{
    const double *s = src; /* t0, tau, then the state */
    memcpy(y, s + 2, ODE_MAX_DIM * sizeof *y);
    y[2] = s[4] * exp(-(t - s[0]) / s[1]);
}

/* The peaks over [0, H] of the watched functions BASE (derivatives D,
 * signs SD): the ends and the roots of the derivatives.  PK[k] >= |base|. */
static lti_status exact_peaks(const exact_piece *e, const lti_fn *base, const lti_fn *d, int *sd, size_t nw,
                              double h, double *pk)
{
    double phi[LTI_NPHI], dphi[3], t = 0.0;
    lti_phi(e->pc.m, 0.0, phi, dphi);
    for (size_t k = 0; k < nw; k++)
        pk[k] = fabs(lti_fn_eval(&base[k], phi));
    for (;;) {
        int w;
        lti_status s = lti_root_first_phi(&e->pc, d, sd, nw, t, h, e->t0, phi, dphi, &w, &t, phi, dphi);
        if (s != LTI_OK || w < 0)
            return s;
        pk[w] = fmax(pk[w], fabs(lti_fn_eval(&base[w], phi)));
        sd[w] = -sd[w];
    }
}

/* The run from (0, Y) to T_END by the closed form.  *UNSUPPORTED: a mode
 * that lti does not take (close roots, no progress): the caller runs again
 * with Rodas4. */
static ode_status exact_solve(run_ctx *rc, double *y, double t_end, const ode_event *events, size_t nev,
                              ode_stats *st, int *unsupported)
{
    sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    model_result *r = rc->r;
    exact_piece e;
    /* one cache per thread, reused run after run (no allocation a run) */
    static _Thread_local exact_cache cache;
    exact_cache *X = &cache;
    double t = 0.0;
    int fired = -1;
    const int n = c->full ? 3 : 2;
    /* each event's function (c, d) and its sign at the last piece's end:
     * a function the new mode leaves as it was keeps its sign (the fired
     * one's flipped), so that rounding in the new piece's closed form at
     * its start cannot make an event fire twice */
    double prev_c[EV_ALL][3], prev_d[EV_ALL];
    int prev_sign[EV_ALL], have_prev = 0;
    ode_status status = ODE_OK;
    *unsupported = 0;
    if (c->dim - (size_t)n > EXACT_NQ)
        goto unsupported;
    X->clock = 0;
    for (int k = 0; k < EXACT_CACHE; k++)
        X->mode[k].used = 0;
    for (;;) {
        if (st->steps >= p->max_steps) {
            status = ODE_ERR_MAX_STEPS;
            goto done;
        }
        if (stop_asked(rc, t)) {
            status = ODE_ERR_CALLBACK;
            goto done;
        }
        st->t = t;
        if (!(t < t_end))
            goto done;
        int which = -1;
        double h;
        if (c->dir == 0) {
            if (!c->full) {
                /* nothing can change: held to the end */
                st->t = t_end;
                goto done;
            }
            double s[2 + ODE_MAX_DIM];
            s[0] = t;
            s[1] = p->L / p->R_tot;
            memcpy(s + 2, y, ODE_MAX_DIM * sizeof *y);
            which = exact_stuck(rc, t, y, t_end, &h);
            have_prev = 0;
            if (rc->sample && sample_until(rc, t + h, stuck_at, s)) {
                status = ODE_ERR_CALLBACK;
                goto done;
            }
            y[2] = s[4] * exp(-h / s[1]);
        } else {
            const exact_mode *M = exact_mode_of(X, c, events, nev, &st->rhs_evals);
            if (M->st != LTI_OK)
                goto unsupported;
            e.n = n;
            e.t0 = t;
            memcpy(e.x0, y, sizeof e.x0);
            lti_piece_init(&e.pc, &M->m, y);
            /* the events' functions and their signs just after t, then the
             * peaks' derivatives: one search for all */
            lti_fn fn[EV_ALL + W_COUNT], base[W_COUNT];
            int sign[EV_ALL + W_COUNT], wk[W_COUNT];
            size_t nw = 0;
            for (size_t j = 0; j < nev; j++) {
                const double *cv = M->ev_c[j];
                double d = M->ev_d[j];
                sign[j] = 0;
                /* a contact law's switches matter only in that contact (its
                 * start is the face's event, which sets the law's piece) */
                if (j == EV_REST || ((j == EV_L_S1 || j == EV_L_S2) && c->reg_stop == LR_APART)
                    || ((j == EV_L_P1 || j == EV_L_P2) && c->reg_pawl == LR_APART))
                    continue;
                int same = have_prev && prev_sign[j] != 0 && d == prev_d[j] && cv[0] == prev_c[j][0]
                           && cv[1] == prev_c[j][1] && cv[2] == prev_c[j][2];
                memcpy(prev_c[j], cv, sizeof prev_c[j]);
                prev_d[j] = d;
                if (cv[0] == 0.0 && cv[1] == 0.0 && cv[2] == 0.0)
                    continue; /* constant in this mode: cannot cross */
                double g0 = events[j].g(t, y, c);
                fn[j] = lti_fn_affine_eq(&e.pc, cv, M->ev_ka[j], M->ev_na[j], g0);
                double noise = 64.0 * DBL_EPSILON * (fabs(d) + fabs(cv[0] * y[0]) + fabs(cv[1] * y[1])
                                                     + (n > 2 ? fabs(cv[2] * y[2]) : 0.0));
                if (same)
                    sign[j] = prev_sign[j];
                else if ((int)j == fired || fabs(g0) <= noise)
                    sign[j] = lti_root_sign_after(&e.pc, &fn[j], 0.0, 1);
                else
                    sign[j] = g0 > 0 ? 1 : -1;
            }
            for (int k = 0; k < W_COUNT; k++) {
                if (!watched(c, k))
                    continue;
                const double *cv = M->w_c[k];
                double d = M->w_d[k];
                if (cv[0] == 0.0 && cv[1] == 0.0 && cv[2] == 0.0 && d == 0.0)
                    continue;
                base[nw] = lti_fn_affine_eq(&e.pc, cv, M->w_ka[k], M->w_na[k], watch_fn[k](t, y, c));
                /* a piece on which |f| cannot reach the run's peak so far
                 * (its bound over the whole future, with room for the
                 * rounding of f's evaluations) leaves the peak as it is:
                 * its stationary points are not looked for */
                double bound = lti_fn_bound(&e.pc, &base[nw]);
                double slack = 1e-12 * (bound + base[nw].na + base[nw].n0)
                               + 64.0 * DBL_EPSILON * (fabs(d) + fabs(cv[0] * y[0]) + fabs(cv[1] * y[1])
                                                       + (n > 2 ? fabs(cv[2] * y[2]) : 0.0));
                if (bound + slack < *peak_of(r, k))
                    continue;
                fn[nev + nw] = lti_fn_deriv(&e.pc, &base[nw]);
                sign[nev + nw] = lti_root_sign_after(&e.pc, &fn[nev + nw], 0.0, 0);
                wk[nw++] = k;
            }
            double tau = 0.0, hmax = t_end - t, pk[W_COUNT];
            int swd[W_COUNT];
            for (size_t k = 0; k < nw; k++) {
                pk[k] = fabs(watch_fn[wk[k]](t, y, c));
                swd[k] = sign[nev + k];
            }
            h = hmax;
            /* lti_phi's values where each search ends (its root, or hmax),
             * from which the next one starts: at the piece's end, those at h */
            double phi_h[LTI_NPHI], dphi_h[3];
            lti_phi(&M->m, tau, phi_h, dphi_h);
            for (;;) {
                int w;
                double tr;
                if (lti_root_first_phi(&e.pc, fn, sign, nev + nw, tau, hmax, t, phi_h, dphi_h, &w, &tr, phi_h,
                                       dphi_h) != LTI_OK)
                    goto unsupported;
                if (w < 0)
                    break;
                if ((size_t)w >= nev) {
                    /* a peak of a watched function */
                    size_t k = (size_t)w - nev;
                    pk[k] = fmax(pk[k], fabs(lti_fn_eval(&base[k], phi_h)));
                    sign[w] = -sign[w];
                    tau = tr;
                    continue;
                }
                int dir = events[w].direction;
                if (dir == 0 || (dir > 0) == (sign[w] < 0)) {
                    which = w;
                    h = tr;
                    break;
                }
                sign[w] = -sign[w]; /* crossed the other way: watch on */
                tau = tr;
            }
            /* the signs at the piece's end, the event's flipped */
            for (size_t j = 0; j < nev; j++)
                prev_sign[j] = (int)j == which ? -sign[j] : sign[j];
            have_prev = 1;
            /* The rest energy V is non-increasing within the mode: below its
             * band by the piece's end, it fell there once (bisection); the
             * peaks are then taken again, up to the rest. */
            if (c->eq_valid) {
                double a = 0.0, bb = h, ye[ODE_MAX_DIM];
                /* at the piece's end: the end state, from phi_h */
                memcpy(ye, e.x0, sizeof e.x0);
                lti_state_phi(&e.pc, phi_h, NULL, ye, NULL);
                if (rest_gap(c, ye) <= 0) {
                    for (int it = 0; it < 200 && bb - a > 1e-14 * (t + bb); it++) {
                        double mid = 0.5 * (a + bb);
                        if (!(mid > a && mid < bb))
                            break;
                        exact_at(&e, t + mid, ye);
                        if (rest_gap(c, ye) <= 0)
                            bb = mid;
                        else
                            a = mid;
                    }
                    if (which < 0 || bb < h) {
                        which = EV_REST;
                        h = bb;
                        lti_phi(&M->m, h, phi_h, dphi_h);
                        /* the peaks again, up to the rest */
                        if (exact_peaks(&e, base, fn + nev, swd, nw, h, pk) != LTI_OK)
                            goto unsupported;
                    }
                }
            }
            {
                for (size_t k = 0; k < nw; k++) {
                    double v = fmax(pk[k], fabs(lti_fn_eval(&base[k], phi_h)));
                    double *dst = peak_of(r, wk[k]);
                    if (v > *dst)
                        *dst = v;
                }
            }
            /* an event at the piece's start (a second face or switch at
             * the instant of the last event) leaves the state and the
             * ledger as they are: nothing to integrate or move */
            if (h > 0.0)
                exact_quadratures(c, M, &e, h, phi_h, y);
            if (rc->sample && sample_until(rc, t + h, exact_at, &e)) {
                status = ODE_ERR_CALLBACK;
                goto done;
            }
            if (h > 0.0)
                lti_state_phi(&e.pc, phi_h, NULL, y, NULL);
            /* theta is monotone within a piece (w keeps its sign) */
            if (y[0] > r->max_angle)
                r->max_angle = y[0];
            if (c->compliant && c->contacted && p->th_latch - y[0] > r->latch_rebound)
                r->latch_rebound = p->th_latch - y[0];
        }
        st->steps++;
        t += h;
        st->t = t;
        if (which < 0) {
            st->t = t_end;
            goto done;
        }
        st->events++;
        int act = on_event(which, t, y, rc);
        if (act < 0) {
            status = ODE_ERR_CALLBACK;
            goto done;
        }
        if (act == ODE_EVENT_STOP) {
            st->stop_event = which;
            status = ODE_STOPPED;
            goto done;
        }
        fired = which;
    }
unsupported:
    *unsupported = 1;
    status = ODE_ERR_BADARG;
done:
    return status;
}

static ds_status run_once(const model_params *p, model_result *r, double dt,
                          model_sample_fn sample, void *user, diag *e)
{
    run_ctx rc;
    double y[ODE_MAX_DIM] = { 0 };
    ode_event events[EV_ALL] = {
        [EV_LATCH] = { ev_latch, +1 },
        [EV_STOP] = { ev_stop, -1 },
        [EV_GEAR] = { ev_gear, 0 },
        [EV_BREAK_FWD] = { ev_break_fwd, +1 },
        [EV_BREAK_BWD] = { ev_break_bwd, +1 },
        [EV_REST] = { ev_rest, -1 },
        [EV_L_PAWL] = { ev_l_pawl, 0 },
        [EV_L_CAM] = { ev_l_cam, 0 },
        [EV_L_S1] = { ev_l_s1, 0 },
        [EV_L_S2] = { ev_l_s2, 0 },
        [EV_L_P1] = { ev_l_p1, 0 },
        [EV_L_P2] = { ev_l_p2, 0 },
    };

    memset(r, 0, sizeof *r);
    memset(&rc, 0, sizeof rc);
    rc.t_stop_contact = rc.t_pawl_contact = -HUGE_VAL;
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
    size_t dim = sys_init(&rc.sys, p);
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
        latch_pieces(&rc.sys, y);
    /* Does it start?  At rest with no current, the panel moves off only if
     * the spring torque leaves the band the friction and the gear hold. */
    int dir = rest_decision(&rc.sys, y);
    if (dir == 0) {
        r->outcome = OUTCOME_NOT_STARTED;
        r->final_angle = p->th0;
        if (sample && sample(0.0, p->th0, 0.0, 0.0, user) != 0)
            return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
        return DS_OK;
    }
    start_moving(&rc, dir, y);
    if (rc.sys.eq_valid && rest_gap(&rc.sys, y) <= 0) {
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
    ode_system sys = { rhs, dim, rc.sys.compliant ? dim : rc.sys.full ? 3u : 2u, &rc.sys, jacobian };
    ode_options opt;
    ode_options_default(&opt);
    opt.method = r->solver == SOLVER_RODAS4 ? ODE_RODAS4 : ODE_DP45;
    opt.rtol = p->rtol;
    opt.atol = p->atol;
    opt.max_steps = p->max_steps;
    if (rc.sys.compliant) {
        opt.hmax_fn = latch_hmax;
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
                   : r->solver == SOLVER_EXACT ? exact_solve(&rc, y, p->max_time, events, nev, &st, &unsupported)
                   : ode_solve(&sys, 0.0, y, p->max_time, &opt, events, nev, on_event, on_step, &rc, &st);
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
        return diag_fail(e, DS_ERR_SOLVER,
                         "R_ext %g ohm, %s model, %s: the solver stopped at t = %.6g s: %s "
                         "(%zu steps, %zu rejected)%s",
                         p->R_ext, model_kind_name(p->used), model_solver_name(r->solver), st.t,
                         ode_status_text(s),
                         st.steps, st.rejected,
                         s != ODE_ERR_MAX_STEPS ? ""
                         /* the exact solver's steps are the model's pieces
                            (contacts, reversals): no tolerance changes them */
                         : r->solver == SOLVER_EXACT && rc.sys.compliant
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
    r->final_current = current_of(&rc.sys, y);
    if (y[0] > r->max_angle)
        r->max_angle = y[0];
    if (!rc.sys.full)
        r->peak_current = p->k_e * p->n * r->peak_speed / p->R_tot;
    if (sample && (rc.last_sample_t < st.t || rc.last_sample_t < 0)) {
        int sr = sample(st.t, y[0], y[1], r->final_current, user);
        if (sr != 0 && sr != MODEL_SAMPLE_COARSER)
            return diag_fail(e, DS_ERR_NOMEM, "the trajectory could not be stored (out of memory or a write error)");
    }
    ledger(&rc.sys, y, r);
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
    eb_eval st, pw;
    double th_pawl = p->th_latch - p->latch_free_play;
    eb_law(eb_piece(p->latch_k, p->latch_d, th - p->th_latch, w), p->latch_k, p->latch_d, th - p->th_latch, w,
           &st);
    if (armed)
        eb_law(eb_piece(p->latch_k, p->latch_d, th_pawl - th, -w), p->latch_k, p->latch_d, th_pawl - th, -w, &pw);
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
