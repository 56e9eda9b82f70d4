/* SPDX-License-Identifier: MIT */
/* model_ode: the step-by-step path's step hook (include/model_ode.h):
 * samples and peaks on each step's dense output. */
#include "model_ode.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
static double latch_torque_at(const model_sys_ctx *c, const double *y)
{
    model_sys_latch_eval L;
    model_sys_latch_contact(c, y[0], y[1], &L);
    return fmax(L.tau_stop, L.tau_pawl);
}

/* The torque through the gear's output at Y, signed: J_out w' = S - f n
 * tau_m, the gear passes f n tau_m (f for the way power flows).  Stuck (w
 * held at 0) it is not counted: it is then within the friction band.
 * Affine in the state within a step of a linear design. */
static double gear_signed_at(const model_sys_ctx *c, const double *y)
{
    if (c->dir == 0)
        return 0.0;
    double S, q;
    model_sys_torques(c, y, model_sys_current(c, y), &S, &q);
    double wdot = (S - c->fn * q) * c->inv_j;
    return c->fn * (c->p->J_r * c->p->n * wdot + q);
}

/* |torque through the gear's output| at Y. */
static double gear_torque_at(const model_sys_ctx *c, const double *y)
{
    return fabs(gear_signed_at(c, y));
}

/* The largest value of F along the step's interpolant: 8 equal parts,
 * then golden-section search about the best of them. */
static double step_fmax(const ode_dense *d, const model_sys_ctx *c,
                        double (*F)(const model_sys_ctx *, const double *))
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
static double stop_torque_at(const model_sys_ctx *c, const double *y)
{
    model_sys_latch_eval L;
    model_sys_latch_contact(c, y[0], y[1], &L);
    return L.tau_stop;
}

static double pawl_torque_at(const model_sys_ctx *c, const double *y)
{
    model_sys_latch_eval L;
    model_sys_latch_contact(c, y[0], y[1], &L);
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
static void step_affine_range(const ode_dense *d, const model_sys_ctx *c,
                              double (*F)(const model_sys_ctx *, const double *), double *lo, double *hi)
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
static void latch_step(model_event_run *rc, const ode_dense *d)
{
    const model_sys_ctx *c = &rc->step_sys;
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

static void dense_at(const void *src, double t, double *y)
{
    ode_dense_eval(src, t, y);
}

int model_ode_on_step(const ode_dense *d, void *user)
{
    model_event_run *rc = user;
    model_result *r = rc->r;
    const model_sys_ctx *c = &rc->sys;

    if (model_event_stop_asked(rc, d->t1))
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
    if (rc->sample && model_event_sample_until(rc, d->t1, dense_at, d))
        return 1;
    return 0;
}
