/* SPDX-License-Identifier: MIT */
/* bench_solvers: deploysim's solvers against GSL's odeiv2 and SUNDIALS CVODE
 * on the paper family (see bench/README.md for what is measured and how to
 * read the output).
 *
 * One run of this program measures, for the reduced (2-state) and the full
 * (3-state, stiff) model at R_ext = 0, 10, 20, 30, 50 ohm:
 *   - deploysim's model_run (the program's own path: DP5(4) on the reduced
 *     model, Rodas4 on the full one, as "auto" picks; dense output, event
 *     location, the energy quadratures as extra states), and on the full
 *     model also model_run forced to DP45;
 *   - deploysim's ode_solve on the plain 2-/3-state right-hand side with only
 *     the latch event (the solver alone, without the model's extras);
 *   - GSL gsl_odeiv2 rkf45, rk8pd and msbdf on the same plain right-hand side
 *     (rkf45 twice: first step 1e-6 s, GSL's example value, and 1e-3 s);
 *   - SUNDIALS CVODE (BDF, dense direct solver with the analytic Jacobian,
 *     its own root finding for the latch) on the same right-hand side;
 * each against the exact latch time of the linear model, computed here from
 * the matrix exponential in long double (no ODE solver involved).
 * Then a work-precision table on the full model (rtol 1e-6, 1e-8, 1e-10,
 * atol = rtol / 100) for ours, CVODE and msbdf; the 5-curve families
 * including formatting one result line per curve, as the interactive screen
 * does; and two single designs loaded from configs/.
 */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "design.h"
#include "model.h"
#include "ode.h"
#include "design_read.h"

#define N_REXT 5
#define MAX_STEPS 5000000UL /* hard cap for every solver: no run can hang   */
#define MAX_TIME 100.0      /* s; every latch of the family is below 10 s   */
#define RTOL 1e-6
#define ATOL 1e-9
#define GSL_H0 1e-6         /* GSL has no starting-step heuristic: first h  */
#define GSL_H0_ALT 1e-3     /* the same rkf45 with a bolder first step      */
#ifndef MIN_LOOP_S
#define MIN_LOOP_S 0.2      /* each timing loop runs at least this long      */
#endif
#define N_REPEAT 5          /* median of this many loops                     */

static const double PI = 3.14159265358979323846;
static const double REXT[N_REXT] = { 0, 10, 20, 30, 50 };

typedef long double ld;

/* ---- the problem ---------------------------------------------------------- */

static void make_params(model_params *p, double r_ext, model_kind kind)
{
    memset(p, 0, sizeof *p);
    p->n = 159;
    p->eta_f = p->eta_b = 1.0;
    p->R = 4.09;
    p->R_ext = r_ext;
    p->R_tot = p->R + r_ext;
    p->L = 180e-6;
    p->k_e = 1.68e-3 * 60.0 / (2.0 * PI);
    p->k_t = 16e-3;
    p->J_out = 0.18;
    p->J_r = 3.8e-7;
    p->F_out = 0.001;
    p->F_r = 3.77e-7;
    p->T_out = p->T_r = 0.0;
    p->k_s = 0.15;
    p->th_pre = PI;
    p->th0 = 0.0;
    p->th_latch = PI / 2.0;
    p->rtol = RTOL;
    p->atol = ATOL;
    p->max_time = MAX_TIME;
    p->max_steps = MAX_STEPS;
    p->requested = p->used = kind;
}

/* ---- exact solution -------------------------------------------------------
 * With x = theta - th_pre the model is linear and homogeneous, z' = A z,
 * z = (x, omega[, i]), z(0) = (th0 - th_pre, 0[, 0]).  theta(t) = th_pre +
 * [expm(A t) z0]_0, expm by scaling and squaring with a Taylor series, all in
 * long double; the latch time by a grid scan for the first crossing and
 * bisection to long double resolution. */
typedef struct linsys {
    int n;
    ld A[3][3];
    ld z0[3];
    ld th_pre, th_latch;
} linsys;

static void linsys_of(const model_params *p, int full, linsys *s)
{
    ld n = p->n, f = 1.0L / (ld)p->eta_b;
    ld J = (ld)p->J_out + f * n * n * (ld)p->J_r;
    ld visc = (ld)p->F_out + f * n * n * (ld)p->F_r;
    memset(s, 0, sizeof *s);
    s->n = full ? 3 : 2;
    s->A[0][1] = 1.0L;
    s->A[1][0] = -(ld)p->k_s / J;
    if (full) {
        s->A[1][1] = -visc / J;
        s->A[1][2] = f * n * (ld)p->k_t / J;
        s->A[2][1] = -(ld)p->k_e * n / (ld)p->L;
        s->A[2][2] = -(ld)p->R_tot / (ld)p->L;
    } else {
        ld c_motor = f * n * n * (ld)p->k_t * (ld)p->k_e / (ld)p->R_tot;
        s->A[1][1] = -(visc + c_motor) / J;
    }
    s->th_pre = p->th_pre;
    s->th_latch = p->th_latch;
    s->z0[0] = (ld)p->th0 - (ld)p->th_pre;
}

static void mat_mul(int n, ld a[3][3], ld b[3][3], ld c[3][3])
{
    ld r[3][3];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            ld s = 0;
            for (int k = 0; k < n; k++)
                s += a[i][k] * b[k][j];
            r[i][j] = s;
        }
    memcpy(c, r, sizeof r);
}

/* expm(A t): scale A t by 2^-s until its 1-norm is <= THRESH, Taylor-sum to
 * long double precision, square s times. */
static void expm(const linsys *s, ld t, ld thresh, ld E[3][3])
{
    int n = s->n, sq = 0;
    ld M[3][3] = { { 0 } }, T[3][3], norm = 0;
    for (int j = 0; j < n; j++) {
        ld col = 0;
        for (int i = 0; i < n; i++)
            col += fabsl(s->A[i][j] * t);
        if (col > norm) norm = col;
    }
    while (norm > thresh) {
        norm *= 0.5L;
        sq++;
    }
    ld scale = ldexpl(t, -sq);
    memset(E, 0, sizeof(ld[3][3]));
    memset(T, 0, sizeof T);
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            M[i][j] = s->A[i][j] * scale;
        E[i][i] = T[i][i] = 1.0L;
    }
    for (int k = 1; k < 60; k++) {
        mat_mul(n, T, M, T);
        ld tmax = 0, emax = 0;
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                T[i][j] /= (ld)k;
                E[i][j] += T[i][j];
                if (fabsl(T[i][j]) > tmax) tmax = fabsl(T[i][j]);
                if (fabsl(E[i][j]) > emax) emax = fabsl(E[i][j]);
            }
        if (tmax <= LDBL_EPSILON * 1e-3L * emax)
            break;
    }
    for (int k = 0; k < sq; k++)
        mat_mul(n, E, E, E);
}

static ld theta_expm(const linsys *s, ld t, ld thresh)
{
    ld E[3][3];
    expm(s, t, thresh, E);
    ld x = 0;
    for (int j = 0; j < s->n; j++)
        x += E[0][j] * s->z0[j];
    return s->th_pre + x;
}

/* theta(t) = th_pre + sum_j c_j exp(lambda_j t) from the roots lambda_j of
 * the characteristic polynomial of A (the fast electrical root by Newton,
 * deflation, the quadratic, Newton polish in complex long double) and c_j by
 * Lagrange from x(0), x'(0), x''(0): an independent check on the expm code. */
typedef long double _Complex lc;

static lc charpoly(const linsys *s, lc z, lc *dp)
{
    const ld (*A)[3] = (const ld (*)[3])s->A;
    if (s->n == 2) {
        /* z^2 - a11 z - a10 */
        *dp = 2.0L * z - A[1][1];
        return z * z - A[1][1] * z - A[1][0];
    }
    ld c2 = -(A[1][1] + A[2][2]);
    ld c1 = A[1][1] * A[2][2] - A[1][2] * A[2][1] - A[1][0];
    ld c0 = A[1][0] * A[2][2];
    *dp = (3.0L * z + 2.0L * c2) * z + c1;
    return ((z + c2) * z + c1) * z + c0;
}

static void quad_roots(ld b1, ld b0, lc *r1, lc *r2)
{
    ld disc = b1 * b1 - 4.0L * b0;
    if (disc >= 0) {
        ld q = -0.5L * (b1 + (b1 >= 0 ? sqrtl(disc) : -sqrtl(disc)));
        *r1 = q;
        *r2 = b0 / q;
    } else {
        *r1 = -0.5L * b1 + 0.5L * sqrtl(-disc) * I;
        *r2 = -0.5L * b1 - 0.5L * sqrtl(-disc) * I;
    }
}

static void linsys_modes(const linsys *s, lc lam[3], lc c[3])
{
    const ld (*A)[3] = (const ld (*)[3])s->A;
    lc dp;
    if (s->n == 2) {
        quad_roots(-A[1][1], -A[1][0], &lam[0], &lam[1]);
    } else {
        ld r = A[2][2]; /* the fast root is near -R_tot/L */
        for (int it = 0; it < 100; it++) {
            lc pz = charpoly(s, r, &dp);
            ld dr = creall(pz / dp);
            r -= dr;
            if (fabsl(dr) <= 4 * LDBL_EPSILON * fabsl(r)) break;
        }
        ld c1 = A[1][1] * A[2][2] - A[1][2] * A[2][1] - A[1][0];
        ld c0 = A[1][0] * A[2][2];
        /* roots: r, q1, q2 with r q1 q2 = -c0, q1 q2 + r (q1 + q2) = c1 */
        ld b0 = -c0 / r, b1 = (b0 - c1) / r;
        quad_roots(b1, b0, &lam[0], &lam[1]);
        lam[2] = r;
    }
    for (int j = 0; j < s->n; j++)
        for (int it = 0; it < 5; it++) {
            lc pz = charpoly(s, lam[j], &dp);
            if (dp != 0) lam[j] -= pz / dp;
        }
    /* x(0), x'(0) = omega(0), x''(0) = omega'(0) */
    ld d0 = s->z0[0], d1 = s->z0[1];
    ld d2 = A[1][0] * s->z0[0] + A[1][1] * s->z0[1] + A[1][2] * s->z0[2];
    for (int j = 0; j < s->n; j++) {
        if (s->n == 2) {
            lc o = lam[1 - j];
            c[j] = (d1 - o * d0) / (lam[j] - o);
        } else {
            lc a = lam[(j + 1) % 3], b = lam[(j + 2) % 3];
            c[j] = (d2 - (a + b) * d1 + a * b * d0) / ((lam[j] - a) * (lam[j] - b));
        }
    }
}

static ld theta_roots(const linsys *s, ld t)
{
    lc lam[3], c[3], x = 0;
    linsys_modes(s, lam, c);
    for (int j = 0; j < s->n; j++)
        x += c[j] * cexpl(lam[j] * t);
    return s->th_pre + creall(x);
}

/* First rising crossing of th_latch: 1 ms grid, then bisection. */
static double exact_latch(const linsys *s, int use_roots, ld thresh)
{
    const ld dt = 1e-3L;
    ld a = 0, b = 0;
    int found = 0;
    for (long k = 1; k * dt <= (ld)MAX_TIME; k++) {
        b = k * dt;
        ld th = use_roots ? theta_roots(s, b) : theta_expm(s, b, thresh);
        if (th >= s->th_latch) {
            found = 1;
            break;
        }
        a = b;
    }
    if (!found)
        return NAN;
    for (int it = 0; it < 200 && b - a > 4 * LDBL_EPSILON * b; it++) {
        ld m = 0.5L * (a + b);
        ld th = use_roots ? theta_roots(s, m) : theta_expm(s, m, thresh);
        if (th >= s->th_latch) b = m;
        else a = m;
    }
    return (double)(0.5L * (a + b));
}

/* ---- the plain right-hand side for GSL (and ode_solve) --------------------
 * Exactly src/model_sys.c's rhs (model_sys_rhs) with f = 1/eta_b and no Coulomb friction, without
 * the energy quadratures.  Counts its evaluations. */
typedef struct gctx {
    const model_params *p;
    int full;
    unsigned long nf, nj;
} gctx;

static int rhs_plain(double t, const double *y, double *dy, void *params)
{
    (void)t;
    gctx *c = params;
    const model_params *p = c->p;
    c->nf++;
    double n = p->n, f = 1.0 / p->eta_b, w = y[1];
    double i = c->full ? y[2] : -p->k_e * n * w / p->R_tot;
    double S = p->k_s * (p->th_pre - y[0]) - p->F_out * w;
    double q = p->F_r * n * w - p->k_t * i;
    dy[0] = w;
    dy[1] = (S - f * n * q) / (p->J_out + f * n * n * p->J_r);
    if (c->full)
        dy[2] = -(p->R_tot * i + p->k_e * n * w) / p->L;
    return GSL_SUCCESS;
}

static int jac_plain(double t, const double y[], double *dfdy, double dfdt[], void *params)
{
    (void)t;
    (void)y;
    gctx *c = params;
    const model_params *p = c->p;
    c->nj++;
    double n = p->n, f = 1.0 / p->eta_b;
    double J = p->J_out + f * n * n * p->J_r;
    if (c->full) {
        double m[9] = { 0, 1, 0,
                        -p->k_s / J, -(p->F_out + f * n * n * p->F_r) / J, f * n * p->k_t / J,
                        0, -p->k_e * n / p->L, -p->R_tot / p->L };
        memcpy(dfdy, m, sizeof m);
        dfdt[0] = dfdt[1] = dfdt[2] = 0;
    } else {
        /* i = -k_e n w / R_tot, so dq/dw = F_r n + k_t k_e n / R_tot */
        double dq_dw = p->F_r * n + p->k_t * p->k_e * n / p->R_tot;
        double m[4] = { 0, 1, -p->k_s / J, (-p->F_out - f * n * dq_dw) / J };
        memcpy(dfdy, m, sizeof m);
        dfdt[0] = dfdt[1] = 0;
    }
    return GSL_SUCCESS;
}

/* ---- runners -------------------------------------------------------------- */

typedef struct run_out {
    int ok;
    unsigned long steps, rejected, nf, nj;
    double t_latch;
    double t_step, th_step, w_step; /* GSL: the last step point (past the latch) */
} run_out;

typedef int (*run_fn)(void *ctx, run_out *o);

/* deploysim's model_run, the program's own path */
typedef struct ds_case {
    model_params p;
} ds_case;

static int run_model(void *vc, run_out *o)
{
    ds_case *c = vc;
    model_result r;
    diag e;
    memset(o, 0, sizeof *o);
    if (model_run(&c->p, &r, 0.0, NULL, NULL, &e) != DS_OK || !r.deployed)
        return -1;
    o->ok = 1;
    o->steps = r.steps;
    o->rejected = r.rejected;
    o->nf = r.rhs_evals;
    o->t_latch = r.deploy_time;
    return 0;
}

/* model_run on a design as loaded (the outcome is not checked) */
static int run_model_any(void *vc, run_out *o)
{
    ds_case *c = vc;
    model_result r;
    diag e;
    memset(o, 0, sizeof *o);
    if (model_run(&c->p, &r, 0.0, NULL, NULL, &e) != DS_OK)
        return -1;
    o->ok = 1;
    o->steps = r.steps;
    o->t_latch = r.final_time;
    return 0;
}

/* deploysim's ode_solve on the plain rhs, latch event only */
typedef struct plain_case {
    model_params p;
    gctx g;
} plain_case;

static double ev_latch_plain(double t, const double *y, void *params)
{
    (void)t;
    const gctx *c = params;
    return y[0] - c->p->th_latch;
}

static int run_plain(void *vc, run_out *o)
{
    plain_case *c = vc;
    double y[3] = { c->p.th0, 0, 0 };
    ode_event ev = { ev_latch_plain, +1 };
    ode_system sys = { rhs_plain, c->g.full ? 3 : 2, 0, &c->g, jac_plain };
    ode_options opt;
    ode_stats st;
    ode_options_default(&opt);
    opt.method = c->g.full ? ODE_RODAS4 : ODE_DP45; /* as model_run's "auto" */
    opt.rtol = c->p.rtol;
    opt.atol = c->p.atol;
    opt.max_steps = MAX_STEPS;
    memset(o, 0, sizeof *o);
    c->g.nf = 0;
    ode_status s = ode_solve(&sys, 0.0, y, MAX_TIME, &opt, &ev, 1, NULL, NULL, NULL, &st);
    if (s != ODE_STOPPED)
        return -1;
    o->ok = 1;
    o->steps = st.steps;
    o->rejected = st.rejected;
    o->nf = st.rhs_evals; /* == c->g.nf */
    o->nj = st.jac_evals;
    o->t_latch = st.t;
    return 0;
}

/* GSL odeiv2 */
enum { LOC_RESTEP, LOC_HERMITE5 };

typedef struct gsl_case {
    model_params p;
    gctx g;
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *d;
    int locate;
    double h0;          /* first step */
} gsl_case;

/* Root of the interpolant F(s) - level on s in [0, 1] (F(0) < level <=
 * F(1)) by bisection. */
typedef struct herm {
    int quintic;
    double h, p0, v0, a0, p1, v1, a1;
} herm;

static double herm_eval(const herm *H, double s)
{
    double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
    if (!H->quintic) {
        double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
        double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
        return h00 * H->p0 + h10 * H->h * H->v0 + h01 * H->p1 + h11 * H->h * H->v1;
    }
    double H0 = 1 - 10 * s3 + 15 * s4 - 6 * s5, H1 = s - 6 * s3 + 8 * s4 - 3 * s5;
    double H2 = 0.5 * s2 - 1.5 * s3 + 1.5 * s4 - 0.5 * s5, H3 = 0.5 * s3 - s4 + 0.5 * s5;
    double H4 = -4 * s3 + 7 * s4 - 3 * s5, H5 = 10 * s3 - 15 * s4 + 6 * s5;
    double h = H->h;
    return H0 * H->p0 + H1 * h * H->v0 + H2 * h * h * H->a0 + H3 * h * h * H->a1
           + H4 * h * H->v1 + H5 * H->p1;
}

static double herm_root(const herm *H, double level)
{
    double a = 0, b = 1;
    for (int it = 0; it < 100 && b - a > 1e-16; it++) {
        double m = 0.5 * (a + b);
        if (herm_eval(H, m) >= level) b = m;
        else a = m;
    }
    return 0.5 * (a + b);
}

static int run_gsl(void *vc, run_out *o)
{
    gsl_case *c = vc;
    gsl_odeiv2_driver *d = c->d;
    const model_params *p = &c->p;
    double y[3] = { p->th0, 0, 0 }, yp[3], t = 0, tp = 0, h = c->h0;
    unsigned long steps = 0;

    memset(o, 0, sizeof *o);
    c->g.nf = c->g.nj = 0;
    gsl_odeiv2_evolve_reset(d->e);
    gsl_odeiv2_step_reset(d->s);
    while (y[0] < p->th_latch) {
        if (steps >= MAX_STEPS || t >= MAX_TIME)
            return -1;
        tp = t;
        memcpy(yp, y, sizeof y);
        if (gsl_odeiv2_evolve_apply(d->e, d->c, d->s, &c->sys, &t, MAX_TIME, &h, y) != GSL_SUCCESS)
            return -1;
        steps++;
        if (t > 0 && !(y[1] > 0))
            return -1; /* stalled: not expected in this family */
    }
    o->steps = steps;
    o->rejected = d->e->failed_steps;
    o->t_step = t;
    o->th_step = y[0];
    o->w_step = y[1];

    /* locate the crossing in [tp, t] */
    double dp[3], d1[3];
    herm H = { 0, t - tp, yp[0], yp[1], 0, y[0], y[1], 0 };
    if (c->locate == LOC_HERMITE5) {
        /* multistep: no re-step from yp possible; quintic Hermite on theta
         * with omega and omega' (2 extra rhs evaluations) */
        rhs_plain(tp, yp, dp, &c->g);
        rhs_plain(t, y, d1, &c->g);
        H.quintic = 1;
        H.a0 = dp[1];
        H.a1 = d1[1];
        o->t_latch = tp + herm_root(&H, p->th_latch) * H.h;
    } else {
        /* one-step: cubic Hermite guess, then Newton on the length tau of a
         * single fixed step from (tp, yp): theta(tp + tau) by the method
         * itself, omega as the derivative */
        double tau = herm_root(&H, p->th_latch) * H.h, yt[3], yerr[3];
        rhs_plain(tp, yp, dp, &c->g);
        for (int it = 0; it < 8; it++) {
            memcpy(yt, yp, sizeof yt);
            if (gsl_odeiv2_step_apply(d->s, tp, tau, yt, yerr, dp, NULL, &c->sys) != GSL_SUCCESS)
                return -1;
            double dtau = (yt[0] - p->th_latch) / yt[1];
            tau -= dtau;
            if (fabs(dtau) <= 1e-12) /* deploysim's event_tol */
                break;
        }
        o->t_latch = tp + tau;
    }
    o->nf = c->g.nf;
    o->nj = c->g.nj;
    o->ok = 1;
    return 0;
}

/* SUNDIALS CVODE: BDF (variable order 1-5), Newton with the dense direct
 * solver and the analytic Jacobian, the latch by CVODE's own root finding
 * (rising only).  Allocated once per problem, CVodeReInit per run. */
typedef struct cv_case {
    model_params p;
    gctx g;
    SUNContext ctx;
    void *mem;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
} cv_case;

static int cv_rhs(sunrealtype t, N_Vector y, N_Vector yd, void *ud)
{
    return rhs_plain(t, NV_DATA_S(y), NV_DATA_S(yd), ud);
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *ud, N_Vector t1,
                  N_Vector t2, N_Vector t3)
{
    (void)fy;
    (void)t1;
    (void)t2;
    (void)t3;
    gctx *c = ud;
    int n = c->full ? 3 : 2;
    double m[9], dt[3];
    jac_plain(t, NV_DATA_S(y), m, dt, ud);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++)
            SM_ELEMENT_D(J, i, j) = m[i * n + j];
    return 0;
}

static int cv_root(sunrealtype t, N_Vector y, sunrealtype *g, void *ud)
{
    (void)t;
    const gctx *c = ud;
    g[0] = NV_Ith_S(y, 0) - c->p->th_latch;
    return 0;
}

static int cv_setup(cv_case *c)
{
    int n = c->g.full ? 3 : 2, dir = 1;
    if (SUNContext_Create(NULL, &c->ctx) != 0) return -1;
    c->y = N_VNew_Serial(n, c->ctx);
    c->A = SUNDenseMatrix(n, n, c->ctx);
    c->mem = CVodeCreate(CV_BDF, c->ctx);
    if (!c->y || !c->A || !c->mem) return -1;
    for (int i = 0; i < n; i++) NV_Ith_S(c->y, i) = 0.0;
    NV_Ith_S(c->y, 0) = c->p.th0;
    c->LS = SUNLinSol_Dense(c->y, c->A, c->ctx);
    if (!c->LS || CVodeInit(c->mem, cv_rhs, 0.0, c->y) != CV_SUCCESS ||
        CVodeSetUserData(c->mem, &c->g) != CV_SUCCESS ||
        CVodeSStolerances(c->mem, c->p.rtol, c->p.atol) != CV_SUCCESS ||
        CVodeSetLinearSolver(c->mem, c->LS, c->A) != CV_SUCCESS ||
        CVodeSetJacFn(c->mem, cv_jac) != CV_SUCCESS ||
        CVodeSetMaxNumSteps(c->mem, (long)MAX_STEPS) != CV_SUCCESS ||
        CVodeRootInit(c->mem, 1, cv_root) != CV_SUCCESS ||
        CVodeSetRootDirection(c->mem, &dir) != CV_SUCCESS)
        return -1;
    return 0;
}

static void cv_free(cv_case *c)
{
    CVodeFree(&c->mem);
    SUNLinSolFree(c->LS);
    SUNMatDestroy(c->A);
    N_VDestroy(c->y);
    SUNContext_Free(&c->ctx);
}

static int run_cvode(void *vc, run_out *o)
{
    cv_case *c = vc;
    int n = c->g.full ? 3 : 2;
    double t = 0;
    memset(o, 0, sizeof *o);
    c->g.nf = c->g.nj = 0;
    for (int i = 0; i < n; i++) NV_Ith_S(c->y, i) = 0.0;
    NV_Ith_S(c->y, 0) = c->p.th0;
    if (CVodeReInit(c->mem, 0.0, c->y) != CV_SUCCESS)
        return -1;
    int flag = CVode(c->mem, MAX_TIME, c->y, &t, CV_NORMAL);
    if (flag != CV_ROOT_RETURN)
        return -1;
    long ns = 0, nf = 0;
    CVodeGetNumSteps(c->mem, &ns);
    CVodeGetNumErrTestFails(c->mem, &nf);
    o->steps = (unsigned long)ns;
    o->rejected = (unsigned long)nf;
    o->nf = c->g.nf;
    o->nj = c->g.nj;
    o->t_latch = t;
    o->ok = 1;
    return 0;
}

/* the 5-curve family of the reduced model including one formatted line each */
typedef struct family_case {
    model_params p[N_REXT];
    char buf[4096];
    size_t len;
} family_case;

static int run_family(void *vc, run_out *o)
{
    family_case *c = vc;
    size_t len = 0;
    memset(o, 0, sizeof *o);
    for (int k = 0; k < N_REXT; k++) {
        model_result r;
        diag e;
        if (model_run(&c->p[k], &r, 0.0, NULL, NULL, &e) != DS_OK)
            return -1;
        int w = snprintf(c->buf + len, sizeof c->buf - len,
                         "R_ext %6.1f ohm  %-7s  %-8s  t = %9.5f s  w = %8.5f rad/s  "
                         "w_pk = %8.5f rad/s  i_pk = %7.4f A  KE = %.4e J  E_ext = %.4e J\n",
                         r.r_ext, model_kind_name(r.used), model_outcome_name(r.outcome),
                         r.deploy_time, r.latch_speed, r.peak_speed, r.peak_current,
                         r.latch_ke, r.e_external);
        if (w < 0 || (size_t)w >= sizeof c->buf - len)
            return -1;
        len += (size_t)w;
        o->steps += r.steps;
        o->nf += r.rhs_evals;
    }
    c->len = len;
    o->ok = 1;
    return 0;
}

/* ---- timing --------------------------------------------------------------- */

/* CLOCK_MONOTONIC; CLOCK_PROCESS_CPUTIME_ID for the one CPU-time figure
 * (the machine may be shared: CPU time leaves out the time others ran) */
static clockid_t g_clock = CLOCK_MONOTONIC;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(g_clock, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static volatile double sink;

static double loop_time(run_fn f, void *ctx, long reps)
{
    run_out o;
    double t0 = now_s();
    for (long k = 0; k < reps; k++) {
        f(ctx, &o);
        sink += o.t_latch;
    }
    return now_s() - t0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* A repetition count whose loop lasts >= MIN_LOOP_S (the calibration loops
 * double as warm-up). */
static long calibrate(run_fn f, void *ctx)
{
    long reps = 1;
    for (;;) {
        double t = loop_time(f, ctx, reps);
        if (t >= MIN_LOOP_S)
            return reps;
        double grow = t > 0 ? 1.25 * MIN_LOOP_S / t : 100.0;
        if (grow < 2.0) grow = 2.0;
        if (grow > 100.0) grow = 100.0;
        reps = (long)ceil((double)reps * grow);
    }
}

/* Microseconds per run: the median of N_REPEAT calibrated loops. */
static double time_us(run_fn f, void *ctx, long *reps_out)
{
    long reps = calibrate(f, ctx);
    double v[N_REPEAT];
    for (int k = 0; k < N_REPEAT; k++)
        v[k] = loop_time(f, ctx, reps) / (double)reps;
    qsort(v, N_REPEAT, sizeof v[0], cmp_double);
    *reps_out = reps;
    return 1e6 * v[N_REPEAT / 2];
}

/* ---- main ----------------------------------------------------------------- */

enum { SV_MODEL, SV_MODEL_DP45, SV_PLAIN, SV_RKF45, SV_RKF45_ALT, SV_RK8PD, SV_MSBDF, SV_CVODE,
       SV_COUNT };
static const char *const SOLVER_NAME[SV_COUNT] = {
    "deploysim model_run", "deploysim run dp45", "deploysim ode_solve", "gsl rkf45",
    "gsl rkf45 h0=1e-3", "gsl rk8pd", "gsl msbdf", "sundials cvode bdf"
};

typedef struct row {
    run_out o;
    double err, us;
    long reps;
} row;

static row R[2][N_REXT][SV_COUNT];
static double STEP_ERR[2][N_REXT]; /* msbdf: |theta error| at its last step, in s */
static double T_EXACT[2][N_REXT], T_RES[2][N_REXT];

static const gsl_odeiv2_step_type *gsl_type(int sv)
{
    switch (sv) {
    case SV_RKF45:
    case SV_RKF45_ALT: return gsl_odeiv2_step_rkf45;
    case SV_RK8PD: return gsl_odeiv2_step_rk8pd;
    case SV_MSBDF: return gsl_odeiv2_step_msbdf;
    default: return NULL;
    }
}

/* Measure the solvers USE[sv] on model M (0 reduced, 1 full) at REXT[k]
 * with RTOL, ATOL: one check run each (into OUT[sv].o, err), then
 * N_REPEAT calibrated loops, all solvers interleaved round by round, so that
 * a change in machine load hits them alike and the ratios stay fair.
 * Returns -1 if a solver could not be set up. */
static int measure(int m, int k, double rtol, double atol, const int use[SV_COUNT],
                   row out[SV_COUNT])
{
    model_kind kind = m ? MODEL_FULL : MODEL_REDUCED;
    static ds_case dc, dc45;
    static plain_case pc;
    static gsl_case gc[SV_COUNT];
    static cv_case cv;
    run_fn fn[SV_COUNT] = { 0 };
    void *ctx[SV_COUNT] = { 0 };
    long reps[SV_COUNT];
    double v[SV_COUNT][N_REPEAT];
    int rc = 0;

    make_params(&dc.p, REXT[k], kind);
    dc.p.rtol = rtol;
    dc.p.atol = atol;
    dc.p.solver = SOLVER_AUTO;
    fn[SV_MODEL] = run_model;
    ctx[SV_MODEL] = &dc;
    dc45 = dc;
    dc45.p.solver = SOLVER_DP45;
    fn[SV_MODEL_DP45] = run_model;
    ctx[SV_MODEL_DP45] = &dc45;
    pc.p = dc.p;
    pc.g.p = &pc.p;
    pc.g.full = m;
    fn[SV_PLAIN] = run_plain;
    ctx[SV_PLAIN] = &pc;
    for (int sv = SV_RKF45; sv <= SV_MSBDF; sv++) {
        gsl_case *g = &gc[sv];
        g->d = NULL;
        if (!use[sv])
            continue;
        g->p = dc.p;
        g->g.p = &g->p;
        g->g.full = m;
        g->sys.function = rhs_plain;
        g->sys.jacobian = jac_plain;
        g->sys.dimension = m ? 3 : 2;
        g->sys.params = &g->g;
        g->locate = (sv == SV_MSBDF) ? LOC_HERMITE5 : LOC_RESTEP;
        g->h0 = (sv == SV_RKF45_ALT) ? GSL_H0_ALT : GSL_H0;
        g->d = gsl_odeiv2_driver_alloc_standard_new(&g->sys, gsl_type(sv), g->h0, atol, rtol,
                                                    1.0, 0.0);
        if (!g->d) {
            fprintf(stderr, "bench_solvers: gsl driver alloc failed\n");
            return -1;
        }
        gsl_odeiv2_driver_set_nmax(g->d, MAX_STEPS);
        fn[sv] = run_gsl;
        ctx[sv] = g;
    }
    if (use[SV_CVODE]) {
        memset(&cv, 0, sizeof cv);
        cv.p = dc.p;
        cv.g.p = &cv.p;
        cv.g.full = m;
        if (cv_setup(&cv) != 0) {
            fprintf(stderr, "bench_solvers: CVODE setup failed\n");
            rc = -1;
            goto cleanup;
        }
        fn[SV_CVODE] = run_cvode;
        ctx[SV_CVODE] = &cv;
    }
    for (int sv = 0; sv < SV_COUNT; sv++) {
        row *r = &out[sv];
        memset(r, 0, sizeof *r);
        r->err = r->us = NAN;
        reps[sv] = 0;
        if (!use[sv])
            continue;
        if (fn[sv](ctx[sv], &r->o) != 0 || !r->o.ok) {
            r->o.ok = 0;
            continue;
        }
        r->err = fabs(r->o.t_latch - T_EXACT[m][k]);
        reps[sv] = r->reps = calibrate(fn[sv], ctx[sv]);
    }
    for (int rep = 0; rep < N_REPEAT; rep++)
        for (int sv = 0; sv < SV_COUNT; sv++)
            if (reps[sv] > 0)
                v[sv][rep] = loop_time(fn[sv], ctx[sv], reps[sv]) / (double)reps[sv];
    for (int sv = 0; sv < SV_COUNT; sv++) {
        row *r = &out[sv];
        if (reps[sv] > 0) {
            qsort(v[sv], N_REPEAT, sizeof v[sv][0], cmp_double);
            r->us = 1e6 * v[sv][N_REPEAT / 2];
        }
        if (use[sv])
            fprintf(stderr, "  measured %-7s R_ext %2.0f rtol %-6g %-20s %10.1f us (%ld per loop)\n",
                    m ? "full" : "reduced", REXT[k], rtol, SOLVER_NAME[sv], r->us, reps[sv]);
    }
cleanup:
    for (int sv = SV_RKF45; sv <= SV_MSBDF; sv++)
        if (gc[sv].d) {
            gsl_odeiv2_driver_free(gc[sv].d);
            gc[sv].d = NULL;
        }
    if (use[SV_CVODE] && cv.ctx)
        cv_free(&cv);
    return rc;
}

/* the work-precision table: full model, ours against the implicit peers */
#define N_WP 3
static const double WP_RTOL[N_WP] = { 1e-6, 1e-8, 1e-10 };
static row WPR[N_WP][N_REXT][SV_COUNT];

int main(void)
{
    gsl_set_error_handler_off();

    time_t now = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S %Z", localtime(&now));
    printf("deploysim solver benchmark, %s\n", date);
    printf("paper family: n=159 eta=1 R=4.09 ohm L=180 uH k_e=1.68 mV/rpm k_t=16 mNm/A "
           "J_out=0.18 J_r=3.8e-7 F_out=0.001 F_r=3.77e-7 k_s=0.15 th_pre=pi th0=0 latch=pi/2\n");
    printf("main table: rtol %g, atol %g for every solver; GSL: gsl_odeiv2_control_standard_new(atol, "
           "rtol, 1, 0), first step %g s (one rkf45 row: %g s); CVODE: CVodeSStolerances(rtol, atol), "
           "BDF, dense Newton, analytic Jacobian, CVodeRootInit\n", RTOL, ATOL, GSL_H0, GSL_H0_ALT);
    printf("timing: median of %d loops of >= %.1f s each, CLOCK_MONOTONIC\n\n", N_REPEAT,
           MIN_LOOP_S);

    /* exact latch times and their self-checks */
    printf("exact latch times (linear model, long double expm + bisection):\n");
    printf("  %-7s %6s  %-20s %-11s  %s\n", "model", "R_ext", "t_exact [s]", "|d roots|",
           "tau_e = L/R_tot");
    double worst_check = 0;
    for (int m = 0; m < 2; m++)
        for (int k = 0; k < N_REXT; k++) {
            model_params p;
            linsys s;
            make_params(&p, REXT[k], m ? MODEL_FULL : MODEL_REDUCED);
            linsys_of(&p, m, &s);
            double te = exact_latch(&s, 0, 0.25L);
            double d_roots = fabs(te - exact_latch(&s, 1, 0));
            if (d_roots > worst_check) worst_check = d_roots;
            T_EXACT[m][k] = te;
            /* what |error| can resolve: the check, or double rounding of t */
            T_RES[m][k] = fmax(d_roots, 2 * DBL_EPSILON * te);
            printf("  %-7s %6.0f  %-20.15f %-11.2e  %.3g us\n", m ? "full" : "reduced", REXT[k],
                   te, d_roots, 1e6 * p.L / p.R_tot);
        }
    printf("  (|d roots|: t_exact against sum_j c_j exp(lambda_j t) from the eigenvalues, "
           "computed independently of expm;\n"
           "   on the full model it is expm's rounding in ~21 squarings: errors below it are "
           "marked * in the table)\n\n");

    for (int m = 0; m < 2; m++)
        for (int k = 0; k < N_REXT; k++) {
            int use[SV_COUNT];
            for (int sv = 0; sv < SV_COUNT; sv++)
                use[sv] = 1;
            use[SV_MODEL_DP45] = m; /* on the reduced model it is model_run itself */
            if (measure(m, k, RTOL, ATOL, use, R[m][k]) != 0)
                return 1;
            const row *r = &R[m][k][SV_MSBDF];
            if (r->o.ok) {
                /* msbdf: the integration's own error at a step point, as a time */
                model_params p;
                linsys ls;
                make_params(&p, REXT[k], m ? MODEL_FULL : MODEL_REDUCED);
                linsys_of(&p, m, &ls);
                ld th = theta_expm(&ls, r->o.t_step, 0.25L);
                STEP_ERR[m][k] = fabs((double)((ld)r->o.th_step - th)) / r->o.w_step;
            }
        }

    /* work-precision: full model */
    for (int q = 0; q < N_WP; q++)
        for (int k = 0; k < N_REXT; k++) {
            int use[SV_COUNT] = { 0 };
            use[SV_MODEL] = use[SV_PLAIN] = use[SV_MSBDF] = use[SV_CVODE] = 1;
            if (measure(1, k, WP_RTOL[q], WP_RTOL[q] / 100, use, WPR[q][k]) != 0)
                return 1;
        }

    static family_case fam, famf;
    for (int k = 0; k < N_REXT; k++) {
        make_params(&fam.p[k], REXT[k], MODEL_REDUCED);
        /* the full family at the design defaults (simulation.rtol 1e-8,
         * atol 1e-10), with the solver "auto" picks: Rodas4 */
        make_params(&famf.p[k], REXT[k], MODEL_FULL);
        famf.p[k].rtol = 1e-8;
        famf.p[k].atol = 1e-10;
        famf.p[k].solver = SOLVER_AUTO;
    }
    run_out fo, ffo;
    long fam_reps = 0;
    double fam_us = NAN, famf_us = NAN;
    if (run_family(&fam, &fo) == 0)
        fam_us = time_us(run_family, &fam, &fam_reps);
    double famf_cpu_us = NAN;
    if (run_family(&famf, &ffo) == 0) {
        famf_us = time_us(run_family, &famf, &fam_reps);
        g_clock = CLOCK_PROCESS_CPUTIME_ID;
        famf_cpu_us = time_us(run_family, &famf, &fam_reps);
        g_clock = CLOCK_MONOTONIC;
    }
    double famf_err = 0;
    for (int k = 0; k < N_REXT; k++) {
        model_result r;
        diag e;
        if (model_run(&famf.p[k], &r, 0.0, NULL, NULL, &e) == DS_OK && r.deployed)
            famf_err = fmax(famf_err, fabs(r.deploy_time - T_EXACT[1][k]) / T_EXACT[1][k]);
        else
            famf_err = NAN;
    }

    /* two designs from configs/, as the program loads them, with the full
     * model forced: the paper's file at 0 ohm, and heavy damping */
    const char *dname[2] = { "paper-table1.cfg at 0 ohm, --model full",
                             "default.cfg with back_emf_constant = 7.9, --model full" };
    double dus[2] = { NAN, NAN };
    size_t dsteps[2] = { 0, 0 };
    int dok[2] = { 0, 0 };
    for (int j = 0; j < 2; j++) {
        design d;
        diag e = { "" };
        static ds_case dcs;
        design_init(&d);
        if (design_load(&d, j == 0 ? "../configs/paper-table1.cfg" : "../configs/default.cfg", &e) != DS_OK ||
            (j == 1 && design_set_assignment(&d, "motor.back_emf_constant=7.9", &e) != DS_OK) ||
            model_params_from_design(&d, j == 0 ? 0.0 : design_get(&d, S_CIRCUIT_REXT), MODEL_FULL,
                                     &dcs.p, &e) != DS_OK) {
            fprintf(stderr, "bench_solvers: %s: %s\n", dname[j], e.msg);
            continue;
        }
        model_result r;
        if (model_run(&dcs.p, &r, 0.0, NULL, NULL, &e) != DS_OK) {
            fprintf(stderr, "bench_solvers: %s: %s\n", dname[j], e.msg);
            continue;
        }
        dok[j] = 1;
        dsteps[j] = r.steps;
        long reps;
        dus[j] = time_us(run_model_any, &dcs, &reps);
    }

    /* table */
    printf("%-7s %5s  %-20s %8s %5s %9s %5s  %-18s %10s %11s %6s\n", "model", "R_ext",
           "solver", "steps", "rej", "rhs", "jac", "latch time [s]", "|error|", "us/run",
           "/rkf45");
    for (int m = 0; m < 2; m++) {
        for (int k = 0; k < N_REXT; k++) {
            double base = R[m][k][SV_RKF45].us;
            for (int sv = 0; sv < SV_COUNT; sv++) {
                const row *r = &R[m][k][sv];
                if (sv == SV_MODEL_DP45 && m == 0)
                    continue; /* model_run is DP45 on the reduced model */
                if (!r->o.ok) {
                    printf("%-7s %5.0f  %-20s  FAILED\n", m ? "full" : "reduced", REXT[k],
                           SOLVER_NAME[sv]);
                    continue;
                }
                printf("%-7s %5.0f  %-20s %8lu %5lu %9lu %5lu  %-18.12f %9.2e%c %11.2f %6.2f\n",
                       m ? "full" : "reduced", REXT[k], SOLVER_NAME[sv], r->o.steps,
                       r->o.rejected, r->o.nf, r->o.nj, r->o.t_latch, r->err,
                       r->err <= T_RES[m][k] ? '*' : ' ', r->us, r->us / base);
            }
        }
        printf("\n");
    }
    printf("rhs: right-hand-side evaluations, including any spent locating the latch "
           "(GSL rkf45/rk8pd: 1 + one fixed re-step per Newton iteration; msbdf: 2 for the "
           "quintic Hermite);\n"
           "model_run's rhs also integrates the energy quadratures (1 reduced, 2 full); jac: Jacobian "
           "evaluations (ode_solve with Rodas4, msbdf, CVODE);\n"
           "deploysim model_run and ode_solve use DP45 on the reduced model and Rodas4 on the full "
           "one (as \"auto\"); \"run dp45\" is model_run forced to DP45\n\n");

    /* summary */
    printf("summary\n");
    printf("  reduced model, deploysim model_run vs gsl rkf45 (first step 1e-6 s; in brackets "
           "with 1e-3 s):\n");
    printf("    %5s %9s %15s %6s   %9s %20s   %8s %13s\n", "R_ext", "rhs ours", "rhs rkf45",
           "ratio", "err ours", "err rkf45", "us ours", "cost/rkf45");
    double lg = 0, lga = 0, lgp = 0, lgpa = 0;
    unsigned long sum_o = 0, sum_g = 0, sum_ga = 0;
    for (int k = 0; k < N_REXT; k++) {
        const row *a = &R[0][k][SV_MODEL], *b = &R[0][k][SV_RKF45], *pl = &R[0][k][SV_PLAIN];
        const row *ba = &R[0][k][SV_RKF45_ALT];
        char c1[32], c2[40], c3[32];
        snprintf(c1, sizeof c1, "%lu (%lu)", b->o.nf, ba->o.nf);
        snprintf(c2, sizeof c2, "%.2e (%.2e)", b->err, ba->err);
        snprintf(c3, sizeof c3, "%.2f (%.2f)", a->us / b->us, a->us / ba->us);
        printf("    %5.0f %9lu %15s %6.2f   %9.2e %20s   %8.2f %13s\n", REXT[k], a->o.nf, c1,
               (double)a->o.nf / (double)b->o.nf, a->err, c2, a->us, c3);
        sum_o += a->o.nf;
        sum_g += b->o.nf;
        sum_ga += ba->o.nf;
        lg += log(a->us / b->us);
        lga += log(a->us / ba->us);
        lgp += log(pl->us / b->us);
        lgpa += log(pl->us / ba->us);
    }
    printf("    total rhs evals: ours %lu, rkf45 %lu (ours %.2fx), rkf45 h0=1e-3 %lu (ours "
           "%.2fx)\n", sum_o, sum_g, (double)sum_o / (double)sum_g, sum_ga,
           (double)sum_o / (double)sum_ga);
    printf("    time / rkf45, geometric mean over R_ext: model_run %.2f (%.2f), ode_solve on "
           "the plain rhs %.2f (%.2f)\n", exp(lg / N_REXT), exp(lga / N_REXT),
           exp(lgp / N_REXT), exp(lgpa / N_REXT));
    printf("  model_run / ode_solve on the plain rhs (same steps, same evals; the difference is "
           "the model's quadratures, peak tracking and bookkeeping):\n    reduced");
    for (int k = 0; k < N_REXT; k++)
        printf(" %.2f", R[0][k][SV_MODEL].us / R[0][k][SV_PLAIN].us);
    printf("   full");
    for (int k = 0; k < N_REXT; k++)
        printf(" %.2f", R[1][k][SV_MODEL].us / R[1][k][SV_PLAIN].us);
    printf("\n");
    printf("  family (reduced, 5 R_ext, model_run + one snprintf line each): %.1f us "
           "(%lu rhs evals, %lu steps in all)\n", fam_us, fo.nf, fo.steps);
    double full_sum = 0;
    for (int k = 0; k < N_REXT; k++)
        full_sum += R[1][k][SV_MODEL].us;
    printf("  full model at rtol %g, us per run (rhs evals); the 5-curve full family costs "
           "about %.3f ms of model_run:\n", RTOL, 1e-3 * full_sum);
    printf("    %5s %22s %22s %22s %22s %22s\n", "R_ext", "model_run (rodas4)", "run dp45",
           "gsl rkf45", "gsl msbdf", "cvode bdf");
    for (int k = 0; k < N_REXT; k++) {
        printf("    %5.0f", REXT[k]);
        const int cols[5] = { SV_MODEL, SV_MODEL_DP45, SV_RKF45, SV_MSBDF, SV_CVODE };
        for (int j = 0; j < 5; j++) {
            const row *r = &R[1][k][cols[j]];
            char cell[64];
            snprintf(cell, sizeof cell, "%.1f (%lu)", r->us, r->o.nf);
            printf(" %22s", cell);
        }
        printf("\n");
    }
    printf("    full/reduced model_run time:");
    for (int k = 0; k < N_REXT; k++)
        printf(" %.0fx", R[1][k][SV_MODEL].us / R[0][k][SV_MODEL].us);
    printf("\n  gsl msbdf, |latch error| vs its integration error at its last step point "
           "(theta error / omega, no interpolation), s:\n");
    for (int m = 0; m < 2; m++) {
        printf("    %-7s", m ? "full" : "reduced");
        for (int k = 0; k < N_REXT; k++)
            printf("  %2.0f: %.1e vs %.1e", REXT[k], R[m][k][SV_MSBDF].err, STEP_ERR[m][k]);
        printf("\n");
    }
    printf("  exact-solution self-check: largest difference %.2e s\n", worst_check);

    /* work-precision */
    printf("\nwork-precision, full model, the 5 R_ext (atol = rtol / 100): worst |latch error| "
           "relative to the exact latch time, and the family's time (sum of the 5 per-run "
           "medians)\n");
    printf("  %-20s", "solver");
    for (int q = 0; q < N_WP; q++)
        printf("   rtol %-6g: %9s %9s %8s", WP_RTOL[q], "rel err", "ms", "rhs");
    printf("\n");
    const int wps[4] = { SV_MODEL, SV_PLAIN, SV_CVODE, SV_MSBDF };
    double wp_err[N_WP][SV_COUNT], wp_ms[N_WP][SV_COUNT];
    for (int j = 0; j < 4; j++) {
        int sv = wps[j];
        printf("  %-20s", SOLVER_NAME[sv]);
        for (int q = 0; q < N_WP; q++) {
            double err = 0, us = 0;
            unsigned long nf = 0;
            for (int k = 0; k < N_REXT; k++) {
                const row *r = &WPR[q][k][sv];
                if (!r->o.ok) {
                    err = NAN;
                    break;
                }
                err = fmax(err, r->err / T_EXACT[1][k]);
                us += r->us;
                nf += r->o.nf;
            }
            wp_err[q][sv] = err;
            wp_ms[q][sv] = 1e-3 * us;
            printf("               %9.2e %9.4f %8lu", err, 1e-3 * us, nf);
        }
        printf("\n");
    }
    printf("  (model_run integrates 2 energy quadratures as well, tracks the peaks on the dense "
           "output and locates the stall event too; the others only the latch)\n");

    /* the targets of issue 9 */
    printf("\ntargets\n");
    printf("  full family at the design defaults (rtol 1e-8, atol 1e-10), model_run (rodas4) + "
           "one snprintf line each: %.4f ms (CPU time: %.4f ms), worst latch error %.2e relative "
           "(%lu steps, %lu rhs in all)  [target <= 0.25 ms, <= 1e-8]\n", 1e-3 * famf_us,
           1e-3 * famf_cpu_us, famf_err, ffo.steps, ffo.nf);
    double ours_err = wp_err[1][SV_MODEL], ours_ms = wp_ms[1][SV_MODEL];
    int best = -1;
    for (int q = 0; q < N_WP; q++)
        if (wp_err[q][SV_CVODE] <= ours_err && (best < 0 || wp_ms[q][SV_CVODE] < wp_ms[best][SV_CVODE]))
            best = q;
    if (best >= 0)
        printf("  CVODE at equal or better accuracy: rtol %g, error %.2e, %.4f ms: ours (rtol 1e-8, "
               "%.2e, %.4f ms) is %.2fx faster  [target >= 3x]\n", WP_RTOL[best],
               wp_err[best][SV_CVODE], wp_ms[best][SV_CVODE], ours_err, ours_ms,
               wp_ms[best][SV_CVODE] / ours_ms);
    else
        printf("  CVODE reaches model_run's error at rtol 1e-8 (%.2e) at none of the rtols "
               "measured\n", ours_err);
    printf("  same rtol 1e-8: CVODE %.4f ms at %.2e; ours %.2fx faster; GSL msbdf %.4f ms at %.2e\n",
           wp_ms[1][SV_CVODE], wp_err[1][SV_CVODE], wp_ms[1][SV_CVODE] / ours_ms,
           wp_ms[1][SV_MSBDF], wp_err[1][SV_MSBDF]);
    for (int j = 0; j < 2; j++)
        if (dok[j])
            printf("  %s: %.3f ms per run (%zu steps)  [target < 10 ms]\n", dname[j],
                   1e-3 * dus[j], dsteps[j]);
        else
            printf("  %s: FAILED\n", dname[j]);
    printf("\nfamily output (last iteration):\n%s", fam.buf);
    printf("full family output (last iteration):\n%s", famf.buf);
    return 0;
}
