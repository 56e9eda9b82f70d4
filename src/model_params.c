/* SPDX-License-Identifier: MIT */
/* model_params: the names of the model's kinds, solvers and outcomes, the
 * derived values, and the parameters of a run from a design (units to SI,
 * the ground test's terms, the "auto" rules). */
#include "model_params.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ground.h"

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

/* The model P runs: the requested one, or under "auto" the reduced one
 * where it is as accurate as the solve.  The reduced model is the full
 * one's outer (slow-manifold) solution: their difference is O(eps)
 * relative, eps = (L/R_tot) / tau_mech_fast (Tikhonov).  It is provably as
 * accurate as the solve only when eps is below rtol; then it is also the
 * cheaper one. */
static void pick_model(model_params *p)
{
    if (p->requested == MODEL_AUTO) {
        model_derived dv;
        model_params stiff = *p;
        stiff.k_s += p->latch_k; /* in contact the stop's stiffness adds */
        model_derive(&stiff, &dv);
        p->used = (p->L > 0 && !(dv.tau_e < p->rtol * dv.tau_mech_fast)) ? MODEL_FULL : MODEL_REDUCED;
    } else {
        p->used = p->requested;
    }
}

/* R_ext's checks, in model_params_from_design's words */
static ds_status rext_refused(double r_ext, diag *e)
{
    return diag_fail(e, DS_ERR_INPUT, "R_ext %g ohm: must be a finite value >= 0", r_ext);
}

ds_status model_params_from_design(const design *d, double r_ext, model_kind kind,
                                   model_params *p, diag *e)
{
    ground_terms gt;
    ds_status gs = ground_terms_from_design(d, &gt, e);
    if (gs != DS_OK) {
        memset(p, 0, sizeof *p);
        return gs;
    }
    return model_params_from_design_ground(d, &gt, r_ext, kind, p, e);
}

ds_status model_params_from_design_ground(const design *d, const ground_terms *g, double r_ext, model_kind kind,
                                          model_params *p, diag *e)
{
    memset(p, 0, sizeof *p);
    const ground_terms gt = *g;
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
    p->R_ext_factor = fx;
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
        return rext_refused(r_ext, e);
    if (!(fr > 0) || !(fk > 0) || !(fx > 0))
        return diag_fail(e, DS_ERR_INPUT, "at environment.temperature %.6g K the %s would not be "
                         "positive: check the temperature coefficients", T,
                         !(fr > 0) ? "winding resistance" : !(fk > 0) ? "motor constant" : "external resistance");
    if (!(p->R_tot > 0))
        return diag_fail(e, DS_ERR_INPUT, "R + R_ext must be > 0");
    if (p->requested == MODEL_FULL && !(p->L > 0))
        return diag_fail(e, DS_ERR_INPUT,
                         "motor.inductance: the full model needs an inductance > 0");
    pick_model(p);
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

ds_status model_params_at_rext(const model_params *base, double r_ext, model_params *p, diag *e)
{
    *p = *base;
    p->R_ext = r_ext * base->R_ext_factor;
    p->R_ext_label = r_ext;
    p->R_tot = p->R + p->R_ext;
    if (!(r_ext >= 0) || !isfinite(r_ext))
        return rext_refused(r_ext, e);
    if (!(p->R_tot > 0))
        return diag_fail(e, DS_ERR_INPUT, "R + R_ext must be > 0");
    pick_model(p);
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
