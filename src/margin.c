/* SPDX-License-Identifier: MIT */
/* margin: motorisation margins of the spring actuator over the travel
 * (ECSS-E-ST-33-01C 4.7.5.3, NASA-STD-5017B eq. 4-1; see include/margin.h). */
#include "margin.h"

#include <math.h>
#include <string.h>

#include "ground.h"
#include "units.h"

const char *margin_factors_name(margin_factors f)
{
    /* the settings table's words (SETTINGS_CHOICES), in enum order */
    return settings_choices(S_MARGIN_FACTORS)[f == MARGIN_MEASURED ? MARGIN_MEASURED : MARGIN_THEORETICAL];
}

/* ECSS-E-ST-33-01C Table 4-2, minimum uncertainty factors of the resistive
 * components used here: friction FR and harness HA, theoretical / measured. */
static const double ecss_fr[2] = { 3.0, 1.5 };
static const double ecss_ha[2] = { 3.0, 1.5 };
/* 4.7.5.3.1d: Tmin = 2 x (factored resistive torques) + 1.25 TD + TL. */
#define ECSS_MOTORISATION_FACTOR 2.0
/* 4.7.5.3.2e: the torque a spring actuator supplies, times at most 0.8. */
#define ECSS_SPRING_FACTOR 0.8

/* NASA-STD-5017B Table 1, FSv (variable: friction, viscous drag, harness):
 * "Theory or analysis" 3.00; test data (development, qualification, lot
 * acceptance at extremes, acceptance at ambient) 2.50. */
static const double nasa_fsv[2] = { 3.0, 2.5 };

/* The inputs but the harness's (ground_terms) */
static void inputs_but_harness(const design *d, margin_inputs *in)
{
    memset(in, 0, sizeof *in);
    in->k_s = design_get(d, S_SPRING_K);
    in->th_pre = design_get(d, S_SPRING_PRE);
    in->th0 = design_get(d, S_DEPLOY_START);
    in->th_latch = design_get(d, S_DEPLOY_LATCH);
    /* the motor's friction as the output sees it while it is back-driven */
    in->friction = design_get(d, S_PANEL_TF) + design_get(d, S_GEAR_TF)
                   + design_get(d, S_GEAR_N) * design_get(d, S_MOTOR_TF) / design_get(d, S_GEAR_ETA_B);
    in->factors = (margin_factors)design_choice(d, S_MARGIN_FACTORS);
}

/* the harness at the design's temperature (its cold factor), with its
   elastic part */
static void harness_from(const ground_terms *g, margin_inputs *in)
{
    in->harness = g->harness;
    in->harness_k = g->harness_k;
    in->harness_th = g->harness_th;
}

void margin_inputs_from_design(const design *d, margin_inputs *in)
{
    inputs_but_harness(d, in);
    /* a design ground.c refuses runs nowhere, so its factor falls back to
       1 here */
    ground_terms g;
    diag e;
    if (ground_terms_from_design(d, &g, &e) != DS_OK) {
        g.harness = design_get(d, S_PANEL_HARNESS);
        g.harness_k = design_get(d, S_PANEL_HARNESS_K);
        g.harness_th = design_get(d, S_PANEL_HARNESS_TH);
    }
    harness_from(&g, in);
}

/* The harness's resistive torque at TH: the constant part and the elastic
 * part where it resists the deployment (beyond its neutral angle); where it
 * pushes it is not counted as motorisation (ECSS 4.7.5.3.2g: a harness
 * "should not be used as a motorization source"). */
static double harness_at(const margin_inputs *in, double th)
{
    return in->harness_k > 0 ? in->harness + in->harness_k * fmax(0.0, th - in->harness_th)
                             : in->harness;
}

static double ecss_tmin(const margin_inputs *in, double th)
{
    int f = in->factors == MARGIN_MEASURED;
    return ECSS_MOTORISATION_FACTOR * (ecss_fr[f] * in->friction + ecss_ha[f] * harness_at(in, th));
}

static double nasa_resist(const margin_inputs *in, double th)
{
    int f = in->factors == MARGIN_MEASURED;
    return nasa_fsv[f] * (in->friction + harness_at(in, th));
}

/* T / R - 1, +inf when nothing resists (and the spring pushes forward). */
static double ratio_margin(double t, double r)
{
    if (r > 0)
        return t / r - 1.0;
    return t > 0 ? HUGE_VAL : t < 0 ? -HUGE_VAL : -1.0;
}

void margin_at(const margin_inputs *in, double th, double *ecss, double *nasa)
{
    double spring = in->k_s * (in->th_pre - th);
    if (ecss)
        *ecss = ratio_margin(ECSS_SPRING_FACTOR * spring, ecss_tmin(in, th));
    if (nasa)
        *nasa = ratio_margin(spring, nasa_resist(in, th));
}

/* The grid's angle K of N (margin_curve's). */
static double grid_angle(const margin_inputs *in, size_t k, size_t n)
{
    return k + 1 == n ? in->th_latch : in->th0 + (in->th_latch - in->th0) * (double)k / (double)(n - 1);
}

void margin_curve(const margin_inputs *in, size_t n, double *th, double *ecss, double *nasa)
{
    for (size_t k = 0; k < n; k++) {
        th[k] = grid_angle(in, k, n);
        margin_at(in, th[k], &ecss[k], &nasa[k]);
    }
}

/* With a linear spring and resistive torques affine in th on each side of
 * the harness's neutral angle, each margin is a ratio of affine functions
 * (with a positive denominator) on each piece, so monotone there: the
 * minimum over the travel is at an end or at the neutral angle, all of
 * which are evaluated exactly; the travel is also scanned on a grid. */
#define MARGIN_GRID 360

/* The grid scan's minimum of one margin (ECSS: E, else NASA) when the
 * resistive torque is the same at every angle of the travel: the margin at
 * grid point k is then a monotone function of the spring torque there,
 * computed by monotone operations (rounding is monotone) from angles that
 * are monotone in k, so the values are monotone in k too, and the first
 * grid point that attains the least one (the scan's, with ties to the
 * first) is an end of the grid, or the start of the run of points equal
 * to the value at the far end: found from that end inward, a point or two
 * and not 361.  The same minimum and angle as the scan, to the bit. */
static void monotone_min(const margin_inputs *in, size_t n, int dir, int e, margin_value *out)
{
    double v, th;
    size_t k = dir > 0 ? n - 1 : 0;
    th = grid_angle(in, k, n);
    margin_at(in, th, e ? &v : NULL, e ? NULL : &v);
    if (!(v < HUGE_VAL))
        return;                 /* every point +inf: the scan keeps none */
    if (dir > 0)
        /* non-increasing: the least value's run ends the grid */
        for (; k > 0; k--) {
            double u, tu = grid_angle(in, k - 1, n);
            margin_at(in, tu, e ? &u : NULL, e ? NULL : &u);
            if (u != v)
                break;
            th = tu;
        }
    out->min = v;
    out->angle = th;
}

void margin_compute(const margin_inputs *in, margin_report *out)
{
    memset(out, 0, sizeof *out);
    out->valid = 1;
    out->factors = in->factors;
    out->ecss.min = out->nasa.min = HUGE_VAL;
    out->ecss.angle = out->nasa.angle = in->th0;
    {
        /* the resistive torques are constant over the travel when the
         * harness has no elastic part or its neutral angle is at or past
         * the travel's top; the angles are monotone (the last, th_latch
         * itself, checked); the spring's slope is not positive in k */
        size_t n = MARGIN_GRID + 1;
        double hi = fmax(in->th0, in->th_latch);
        int finite = isfinite(in->k_s) && isfinite(in->th_pre) && isfinite(in->th0) && isfinite(in->th_latch)
                     && isfinite(in->friction) && isfinite(in->harness) && isfinite(in->harness_k)
                     && isfinite(in->harness_th);
        int constant = !(in->harness_k > 0) || in->harness_th >= hi;
        double before = grid_angle(in, n - 2, n);
        int dir = in->th_latch > in->th0 ? (before <= in->th_latch ? 1 : 0)
                  : in->th_latch < in->th0 ? (before >= in->th_latch ? -1 : 0) : -1;
        if (finite && constant && dir != 0 && in->k_s >= 0) {
            /* th rises with k: the spring torque falls (dir 1); th falls or
             * stays: it rises or stays (dir -1, the first point least) */
            monotone_min(in, n, dir, 1, &out->ecss);
            monotone_min(in, n, dir, 0, &out->nasa);
            out->ecss_tmin = ecss_tmin(in, out->ecss.angle);
            out->nasa_resist = nasa_resist(in, out->nasa.angle);
            return;
        }
    }
    double th[MARGIN_GRID + 2], me[MARGIN_GRID + 2], mn[MARGIN_GRID + 2];
    margin_curve(in, MARGIN_GRID + 1, th, me, mn);
    size_t n = MARGIN_GRID + 1;
    double lo = fmin(in->th0, in->th_latch), hi = fmax(in->th0, in->th_latch);
    if (in->harness_k > 0 && in->harness_th > lo && in->harness_th < hi) {
        th[n] = in->harness_th;     /* the kink, exactly */
        margin_at(in, th[n], &me[n], &mn[n]);
        n++;
    }
    for (size_t k = 0; k < n; k++) {
        if (me[k] < out->ecss.min) {
            out->ecss.min = me[k];
            out->ecss.angle = th[k];
        }
        if (mn[k] < out->nasa.min) {
            out->nasa.min = mn[k];
            out->nasa.angle = th[k];
        }
    }
    out->ecss_tmin = ecss_tmin(in, out->ecss.angle);
    out->nasa_resist = nasa_resist(in, out->nasa.angle);
}

void margin_from_design(const design *d, margin_report *out)
{
    margin_inputs in;
    margin_inputs_from_design(d, &in);
    margin_compute(&in, out);
}

void margin_from_design_ground(const design *d, const ground_terms *g, margin_report *out)
{
    margin_inputs in;
    inputs_but_harness(d, &in);
    harness_from(g, &in);
    margin_compute(&in, out);
}

void margin_warnings(const margin_report *m, double required, diag_warnings *w)
{
    if (!m->valid)
        return;
    if (m->ecss.min < required)
        diag_warn_about(w, DIAG_W_MARGIN_ECSS, NULL, "motorisation margin %.3g (%s, %s factors) at %.4g deg is below %.3g",
                        m->ecss.min, MARGIN_ECSS_CITE, margin_factors_name(m->factors),
                        m->ecss.angle / UNITS_DEG, required);
    if (m->nasa.min < required)
        diag_warn_about(w, DIAG_W_MARGIN_NASA, NULL, "torque margin %.3g (%s, %s factors) at %.4g deg is below %.3g",
                        m->nasa.min, MARGIN_NASA_CITE, margin_factors_name(m->factors),
                        m->nasa.angle / UNITS_DEG, required);
}

void margin_notes(const margin_report *m, const margin_inputs *in, diag_warnings *n)
{
    int f = m->factors == MARGIN_MEASURED;
    diag_warn(n, "margins (quasi-static, gear output, %s factors): ECSS-E-ST-33-01C (6 March 2009) "
              "4.7.5.3, Table 4-2: Tmin = 2 (%.3g FR + %.3g HA) = %.4g N m vs 0.8 x spring; "
              "NASA-STD-5017B (6 December 2022) eq. 4-1, Table 1: FSv %.2f; FR %.4g N m, HA %.4g N m",
              margin_factors_name(m->factors), ecss_fr[f], ecss_ha[f], m->ecss_tmin, nasa_fsv[f],
              in->friction, harness_at(in, m->nasa.angle));
}

void margin_design_notes(const design *d, diag_warnings *n)
{
    margin_inputs in;
    margin_report m;
    margin_inputs_from_design(d, &in);
    margin_compute(&in, &m);
    margin_notes(&m, &in, n);
}

void margin_design_warnings(const design *d, diag_warnings *w)
{
    margin_report m;
    if (isfinite(d->num[S_REQ_MOTOR_MARGIN]))
        return;
    margin_from_design(d, &m);
    margin_warnings(&m, 0.0, w);
}
