/* SPDX-License-Identifier: MIT */
/* model_sys: the model's ODE system (include/model_sys.h): the ground
 * test's torques, the rest angles, the latch's law, a mode's constants, the
 * right-hand side and Jacobian, break-away and the event functions. */
#include "model_sys.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ground.h"

/* ---- the ground test's torques (include/ground.h) ------------------------
 * Kept apart from the paper's model: with every term 0 (orbit, the defaults)
 * none of them is evaluated, so today's results stay identical bit for bit. */

/* Any ground torque beyond the Coulomb ones and the rig's inertia. */
int model_sys_ground_on(const model_params *p)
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
    return model_sys_ground_on(p) ? A + ground_torque(p, th, 0.0) : A;
}

/* A torque at rest as a function of the angle, with its context. */
typedef double (*rest_torque_fn)(const void *ctx, double th);

/* The root of H in [LO, HI] nearest HINT: scanned for a sign change in
 * steps of 0.01 rad outward from HINT, then bisected to the last bit (not
 * found, from rounding at the ends: the middle of [LO, HI]).  (Missing a
 * closer pair of roots within one step only leaves the rest band unused:
 * model_sys_rest_gap's band test keeps it from ending a run anywhere else.) */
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

/* ---- the ODE system ------------------------------------------------------ */

/* Quadrature states after the mechanical (and electrical) ones: only the
 * integrals the ledger cannot get otherwise.  Viscous losses are F w^2, so
 * one integral of w^2 serves them all; the resistors dissipate R i^2, so one
 * of i^2 (in the reduced model i is proportional to w: none); Coulomb
 * friction does T |w| of work: one integral of |w| (the path); the gearhead
 * loses (f - 1) n tau_m w, an integral only when it has losses. */


/* ---- the latch (lock-up; see include/model.h) ------------------------- */


/* The piece at (X, XD); at x = 0 exactly the contact begins if x' > 0. */
int model_sys_eb_piece(double k, double d, double x, double xd)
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


void model_sys_eb_law(int reg, double k, double d, double x, double xd, model_sys_eb_eval *o)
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


void model_sys_latch_contact(const model_sys_ctx *c, double th, double w, model_sys_latch_eval *o)
{
    const model_params *p = c->p;
    model_sys_eb_eval st, pw;
    model_sys_eb_law(c->reg_stop, p->latch_k, p->latch_d, th - p->th_latch, w, &st);
    model_sys_eb_law(c->armed ? c->reg_pawl : LR_APART, p->latch_k, p->latch_d, c->th_pawl - th, -w, &pw);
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
void model_sys_latch_pieces(model_sys_ctx *c, const double *y)
{
    const model_params *p = c->p;
    c->reg_stop = model_sys_eb_piece(p->latch_k, p->latch_d, y[0] - p->th_latch, y[1]);
    c->reg_pawl = c->armed ? model_sys_eb_piece(p->latch_k, p->latch_d, c->th_pawl - y[0], -y[1]) : LR_APART;
}


/* The pieces just after an event at (T, Y): decided at the state a moment
 * later, y + eps y', eps = 1e-6 of the contact's step cap (far above the
 * event's 1e-12 s location, far below any piece's length), so that a
 * boundary the event sits on is taken on the side the motion goes to. */
void model_sys_latch_pieces_after(model_sys_ctx *c, double t, const double *y)
{
    double dy[ODE_MAX_DIM], yn[ODE_MAX_DIM];
    memcpy(yn, y, c->dim * sizeof *yn);
    if (model_sys_rhs(t, y, dy, c) == 0) {
        double eps = 1e-6 * c->h_contact;
        yn[0] += eps * dy[0];
        yn[1] += eps * dy[1];
    }
    model_sys_latch_pieces(c, yn);
}

/* The elastic energy stored in the stop and the pawl at TH. */
double model_sys_latch_elastic(const model_sys_ctx *c, double th)
{
    const model_params *p = c->p;
    double xs = th - p->th_latch, xp = c->th_pawl - th, e = 0.0;
    if (xs > 0)
        e += 0.5 * p->latch_k * xs * xs;
    if (c->armed && xp > 0)
        e += 0.5 * p->latch_k * xp * xp;
    return e;
}

static double rest_torque(const model_sys_ctx *c, double th);

typedef struct contact_rest { const model_sys_ctx *c; int dir; double C; } contact_rest;

static double contact_rest_torque(const void *ctx, double th)
{
    const contact_rest *s = ctx;
    return rest_torque(s->c, th) - s->dir * s->C;
}

/* The rest angle against the stop or pawl of a motion in direction DIR
 * with the Coulomb torque C against it, TC = dir C: a minimum of
 *   U(th) = 1/2 k_s (th_pre - th)^2 + 1/2 k_h (th - th_h)^2 - G cos(th - d)
 *           + TC th + model_sys_latch_elastic(th).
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
static double latch_rest_angle(const model_sys_ctx *c, int dir, double C, double *k_rest)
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
static double latch_potential_gap(const model_sys_ctx *c, double th, double TC)
{
    const model_params *p = c->p;
    double e = c->th_eq;
    double dU = 0.5 * p->k_s * (e - th) * (2.0 * p->th_pre - th - e) + TC * (th - e)
                + model_sys_latch_elastic(c, th) - model_sys_latch_elastic(c, e);
    if (p->k_h != 0.0)
        dU += 0.5 * p->k_h * (th - e) * (th + e - 2.0 * p->th_h);
    if (p->G != 0.0)
        /* -G (cos(th - d) - cos(e - d)) */
        dU += 2.0 * p->G * sin(0.5 * (th + e) - p->th_down) * sin(0.5 * (th - e));
    return dU;
}

/* The cam's torque now (0 outside its travel or once the stop is reached). */
double model_sys_latch_cam_now(const model_sys_ctx *c)
{
    return c->in_cam ? c->p->latch_cam_T : 0.0;
}

/* Fix the direction of motion (or stuck, DIR = 0), the gear's mode
 * (back-driven or driving) and the constants. */
void model_sys_set_mode(model_sys_ctx *c, int dir, int backdrive)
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

double model_sys_current(const model_sys_ctx *c, const double *y)
{
    return c->full ? y[2] : c->c_i * y[1];
}

/* The output-side torque balance: S = spring - output friction, q = the
 * motor-side load torque without the rotor's inertia.  Then
 *   (J_out + f n^2 J_r) w' = S - f n q,   tau_m = J_r n w' + q. */
void model_sys_torques(const model_sys_ctx *c, const double *y, double i, double *S, double *q)
{
    const model_params *p = c->p;
    double w = y[1];
    *S = c->s0 - p->k_s * y[0] - p->F_out * w;
    if (c->ground)
        *S += ground_torque(p, y[0], w);
    *q = c->q0 + c->q_w * w - p->k_t * i;
    if (c->compliant) {
        model_sys_latch_eval L;
        model_sys_latch_contact(c, y[0], w, &L);
        *S += L.tau;
    }
}

int model_sys_rhs(double t, const double *y, double *dy, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    const model_params *p = c->p;
    double w = y[1], i = model_sys_current(c, y), S, q;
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
    model_sys_torques(c, y, i, &S, &q);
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
        model_sys_latch_eval L;
        model_sys_latch_contact(c, y[0], w, &L);
        dy[c->q_latch] = L.g;
    }
    if (c->q_cam >= 0)
        dy[c->q_cam] = model_sys_latch_cam_now(c) * c->dir * w;
    if (c->q_air >= 0)
        dy[c->q_air] = p->k_air * w * w * (c->dir * w);
    return 0;
}

/* The analytic Jacobian of rhs() (Rodas4), row-major dim x dim; df/dt = 0.
 * Within a mode (direction and gear mode, or stuck) the mechanical and
 * electrical rows are constant; the quadrature rows are the integrands'
 * derivatives (their columns are zero: the quadratures do not feed back).
 * Stuck, only the current's row (and its integral's) is left. */
int model_sys_jacobian(double t, const double *y, double *J, double *dfdt, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    const model_params *p = c->p;
    const size_t n = c->dim;
    double w = y[1], i = model_sys_current(c, y);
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
    model_sys_latch_eval L = { 0 };
    if (c->compliant) {
        model_sys_latch_contact(c, y[0], w, &L);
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
        model_sys_torques(c, y, i, &S, &q);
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
        J[(size_t)c->q_cam * n + 1] = model_sys_latch_cam_now(c) * c->dir;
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
static double rest_torque(const model_sys_ctx *c, double th)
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

double model_sys_break_fwd(const model_sys_ctx *c, double th, double i)
{
    const model_params *p = c->p;
    double A = rest_torque(c, th);
    return A - c->T_out_now - p->n * gear_hi(p, p->T_r - p->k_t * i);
}

double model_sys_break_bwd(const model_sys_ctx *c, double th, double i)
{
    const model_params *p = c->p;
    double A = rest_torque(c, th);
    return p->n * gear_lo(p, -p->T_r - p->k_t * i) - A - c->T_out_now;
}

/* The direction the panel at rest in state Y moves off in, or 0 if it
 * stays.  Both cannot be positive: hi >= lo and hi, lo are increasing. */
int model_sys_rest_decision(const model_sys_ctx *c, const double *y)
{
    double i = c->full ? y[2] : 0.0;
    if (model_sys_break_fwd(c, y[0], i) > 0) return +1;
    if (model_sys_break_bwd(c, y[0], i) > 0) return -1;
    return 0;
}

/* Stuck for good: the current decays monotonically to 0 and the break-away
 * functions are monotone in i, so the band holds forever if it holds now
 * and at i = 0. */
int model_sys_stuck_for_good(const model_sys_ctx *c, const double *y)
{
    return !(model_sys_break_fwd(c, y[0], 0.0) > 0) && !(model_sys_break_bwd(c, y[0], 0.0) > 0);
}

/* ---- events --------------------------------------------------------------
 * Each event function is defined in every mode; where it does not apply it
 * is a positive constant (the driver takes every sign anew at a restart). */


static double ev_latch(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return y[0] - c->p->th_latch;
}

/* The speed in the direction of motion falls to 0 (to stick or turn). */
static double ev_stop(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return c->dir == 0 ? 1.0 : c->dir * y[1];
}

/* Motor-side load torque tau_m times the positive (J_out + f n^2 J_r):
 * J_r n S + J_out q, which does not depend on f: both sides of the switch
 * agree on it, so the switch cannot chatter. */
double model_sys_gear_torque(const model_sys_ctx *c, const double *y)
{
    double S, q;
    model_sys_torques(c, y, model_sys_current(c, y), &S, &q);
    return c->p->J_r * c->p->n * S + c->p->J_out * q;
}

static double ev_gear(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return (c->dir == 0 || !c->lossy) ? 1.0 : model_sys_gear_torque(c, y);
}

static double ev_break_fwd(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return c->dir != 0 || !c->full ? -1.0 : model_sys_break_fwd(c, y[0], y[2]);
}

static double ev_break_bwd(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return c->dir != 0 || !c->full ? -1.0 : model_sys_break_bwd(c, y[0], y[2]);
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
double model_sys_rest_gap(const model_sys_ctx *c, const double *y)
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
    const model_sys_ctx *c = params;
    return c->eq_valid ? model_sys_rest_gap(c, y) : 1.0;
}

/* The latch's events.  The pawl's position (it arms, or a contact
 * begins), the cam's start, and each law's switches (tau_c = tau_d and
 * tau_c + tau_d = 0, with d > 0): restarts, so that no step spans a kink
 * of the torque. */
static double ev_l_pawl(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return c->compliant ? c->th_pawl - y[0] : 1.0;
}

static double ev_l_cam(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    return c->p->latch_cam_T > 0 && c->p->latch_cam_travel > 0 && !c->contacted ? y[0] - c->th_cam : 1.0;
}

static double ev_l_s1(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    const model_params *p = c->p;
    return c->compliant && p->latch_d > 0 ? p->latch_k * (y[0] - p->th_latch) - p->latch_d * y[1] : 1.0;
}

static double ev_l_s2(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    const model_params *p = c->p;
    return c->compliant && p->latch_d > 0 ? p->latch_k * (y[0] - p->th_latch) + p->latch_d * y[1] : 1.0;
}

static double ev_l_p1(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    const model_params *p = c->p;
    return c->armed && p->latch_d > 0 ? p->latch_k * (c->th_pawl - y[0]) + p->latch_d * y[1] : 1.0;
}

static double ev_l_p2(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    const model_params *p = c->p;
    return c->armed && p->latch_d > 0 ? p->latch_k * (c->th_pawl - y[0]) - p->latch_d * y[1] : 1.0;
}

/* The step cap with a compliant latch: a step must not jump over a
 * contact (in and out again, no sign change at its ends).  In contact
 * 1/8 of the contact's period 2 pi sqrt(J / (k + k_s)) with the smallest
 * inertia J; approaching a stop, half the time to reach it at the present
 * speed, but not below that. */
double model_sys_latch_hmax(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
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

/* The event functions, in EV_ order, with their directions. */
void model_sys_events(ode_event events[EV_ALL])
{
    const ode_event all[EV_ALL] = {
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
    memcpy(events, all, sizeof all);
}

/* The system of P: its states and quadratures; returns the dimension. */
size_t model_sys_init(model_sys_ctx *c, const model_params *p)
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
    c->ground = model_sys_ground_on(p);
    c->T_out_now = p->T_out;      /* + the cam's, once the latch is set up */
    c->q_latch = c->q_cam = -1;
    c->dim = dim;
    return dim;
}
