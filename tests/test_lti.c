/* SPDX-License-Identifier: MIT */
/* test_lti: the closed-form solver against an independent matrix
 * exponential written here (Taylor series with scaling and squaring in long
 * double), integrals against Van Loan's block exponential, and roots
 * against a dense scan with bisection. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "lti.h"
#include "lti_quad.h"
#include "lti_root.h"
#include "expm.h"

/* Gauss-Legendre nodes and weights on [-1, 1], NG points: Newton on the
 * Legendre polynomial from Tricomi's first guess. */
#define NG 20
static double gl_x[NG], gl_w[NG];
static void gl_init(void)
{
    for (int i = 0; i < NG; i++) {
        long double x = cosl(3.14159265358979323846264L * (i + 0.75L) / (NG + 0.5L)), dp = 1;
        for (int it = 0; it < 100; it++) {
            long double p0 = 1, p1 = x;
            for (int k = 2; k <= NG; k++) {
                long double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = NG * (x * p1 - p0) / (x * x - 1);
            long double dx = p1 / dp;
            x -= dx;
            if (fabsl(dx) < 1e-19L)
                break;
        }
        gl_x[i] = (double)x;
        gl_w[i] = (double)(2 / ((1 - x * x) * dp * dp));
    }
}

/* int_0^h z^T W z dt, z = (x, 1), W (n+1) x (n+1) symmetric: Gauss-Legendre
 * with NG points on a mesh graded from RHO^-1 / 10 (the fastest mode's
 * time scale, RHO the matrix's norm) by 1.2 up to h / 400, the state at
 * each node from the matrix exponential.  Every integrand is a sum of
 * exponentials and of damped sines, so NG = 20 points on cells where they
 * change by at most a few e-folds or radians are exact to rounding. */
static double truth_quad(int n, const double *A, const double *b, const double *x0, const double *W, double h)
{
    int m = n + 1;
    double rho = 0;
    for (int i = 0; i < n; i++) {
        double r = 0;
        for (int j = 0; j < n; j++)
            r += fabs(A[i * n + j]);
        rho = fmax(rho, r);
    }
    if (!gl_w[0])
        gl_init();
    long double acc = 0;
    double t = 0, d = fmin(0.1 / rho, h / 400);
    while (t < h) {
        double d1 = fmin(d, h - t);
        for (int g = 0; g < NG; g++) {
            double tg = t + 0.5 * d1 * (gl_x[g] + 1), z[4];
            truth_state(n, A, b, x0, tg, z);
            z[n] = 1;
            long double q = 0;
            for (int i = 0; i < m; i++)
                for (int j = 0; j < m; j++)
                    q += (long double)z[i] * W[i * m + j] * z[j];
            acc += 0.5L * d1 * gl_w[g] * q;
        }
        t += d1;
        d = fmin(d * 1.2, h / 400);
    }
    return (double)acc;
}

typedef struct lti_case {
    const char *name;
    int n;
    double A[9], b[3], x0[3], T; /* T: a time scale to test over */
} lti_case;

/* A mechanical pair J th'' + c th' + k th = k th_pre, as [[0, 1], [-k/J, -c/J]] */
#define PAIR(k, c, J, pre) { 0, 1, -(k) / (J), -(c) / (J) }, { 0, (k) * (pre) / (J) }

static const lti_case cases[] = {
    { "underdamped", 2, PAIR(0.15, 0.05, 0.18, 3.14159), { 0, 0 }, 5 },
    { "overdamped", 2, PAIR(0.15, 2.0, 0.18, 3.14159), { 0, 0 }, 50 },
    { "heavily overdamped", 2, PAIR(0.15, 200.0, 0.18, 3.14159), { 0.3, -1 }, 2000 },
    /* c = 2 sqrt(k J) exactly in the entries: a repeated root */
    { "critical", 2, { 0, 1, -4, -4 }, { 0, 4 }, { 0, 0 }, 10 },
    { "near critical above", 2, { 0, 1, -4, -4.0000001 }, { 0, 4 }, { 0.5, 0 }, 10 },
    { "near critical below", 2, { 0, 1, -4, -3.9999999 }, { 0, 4 }, { 0.5, 0 }, 10 },
    { "lightly damped contact", 2, { 0, 1, -5e6, -3 }, { 0, 5e6 * 1.5707 }, { 1.5708, 0.3 }, 0.01 },
    /* the full model: a stiff electrical pole at -R/L with the mechanics */
    { "stiff full model", 3, { 0, 1, 0, -0.8333, -0.0056, 14.13, 0, -14841, -25000 }, { 0, 2.618, 0 },
      { 0, 0, 0 }, 10 },
    { "full model, large L", 3, { 0, 1, 0, -0.8333, -0.0056, 14.13, 0, -1.484, -2.5 }, { 0, 2.618, 0 },
      { 0.2, 0.1, -0.01 }, 20 },
    { "three real roots", 3, { -1, 0.2, 0, 0, -3, 0.1, 0.05, 0, -40 }, { 1, 2, 3 }, { 0, 1, 0 }, 5 },
    /* the default design's full model with L = 0.08 and 0.095 H at R_ext = 0:
     * one slow real root (-0.056) and a complex pair (about -25 +- 9i),
     * where Newton on the characteristic cubic from -c2 wandered about the
     * pair without |p| falling and the real root was taken where |p| was
     * 1.4e3 (found by a random comparison with rodas4: the peak current
     * was 43 % off) */
    { "full model, Newton wanders (L 0.08 H)", 3, { 0, 1, 0, -0.765262, -0.0861425, 21.6314, 0, -31.8851, -50.7232 },
      { 0, 2.40414, 0 }, { 0, 0, 0 }, 20 },
    { "full model, Newton wanders (L 0.095 H)", 3, { 0, 1, 0, -0.765262, -0.0861425, 21.6314, 0, -26.8506, -42.7142 },
      { 0, 2.40414, 0 }, { 0, 0, 0 }, 20 },
};
#define NCASES (sizeof cases / sizeof cases[0])

static void state_matches_the_matrix_exponential(void **state)
{
    (void)state;
    for (size_t c = 0; c < NCASES; c++) {
        const lti_case *k = &cases[c];
        lti_mode m;
        lti_status st = lti_mode_init(&m, k->n, k->A, k->b);
        if (st != LTI_OK)
            fail_msg("%s: %s", k->name, lti_status_text(st));
        lti_piece p;
        lti_piece_init(&p, &m, k->x0);
        double worst = 0;
        for (int j = 0; j <= 200; j++) {
            double t = k->T * j / 200.0 * (j % 2 ? 1.0 : 0.37), x[3], xt[3], dx[3];
            lti_state(&p, t, x, dx);
            truth_state(k->n, k->A, k->b, k->x0, t, xt);
            double scale = 0;
            for (int i = 0; i < k->n; i++)
                scale = fmax(scale, fabs(xt[i]) + fabs(k->x0[i]) + fabs(m.x_eq[i]));
            for (int i = 0; i < k->n; i++) {
                double e = fabs(x[i] - xt[i]) / scale;
                if (e > worst)
                    worst = e;
                /* the derivative is A x + b */
                double f = k->b[i];
                for (int q = 0; q < k->n; q++)
                    f += k->A[i * k->n + q] * x[q];
                double fs = fabs(k->b[i]);
                for (int q = 0; q < k->n; q++)
                    fs += fabs(k->A[i * k->n + q]) * scale;
                if (fabs(dx[i] - f) > 1e-11 * fs + 1e-300)
                    fail_msg("%s: x'[%d] at t = %g: %.17g, A x + b = %.17g", k->name, i, t, dx[i], f);
            }
        }
        if (worst > 1e-12)
            fail_msg("%s: worst relative error %.3g against the matrix exponential", k->name, worst);
    }
}

/* The default design's full model [[0, 1, 0], [-k/J, -c/J, n kt/(eta J)],
 * [0, -ke n / L, -R / L]] over a grid of L (10 uH .. 10 H, 16 a decade)
 * and R (0.5 .. 500 ohm, 8 a decade): the fast pole decoupled, three real
 * roots, a complex electrical pair beside the slow root; the cubic's
 * Newton wandered about that pair on a thin ridge L ~ R^2 (29 of these
 * points); each mode's state against the matrix exponential. */
static void full_model_modes_over_L_and_R_match_the_matrix_exponential(void **state)
{
    (void)state;
    int tried = 0;
    for (int i = 0; i <= 96; i++)
        for (int j = 0; j <= 24; j++) {
            double L = 1e-5 * pow(10.0, 6.0 * i / 96.0), R = 0.5 * pow(10.0, 3.0 * j / 24.0);
            double A[9] = { 0, 1, 0, -0.765262, -0.0861425, 21.6314, 0, -0.016043 * 159 / L, -R / L };
            double b[3] = { 0, 2.40414, 0 }, x0[3] = { 0, 0, 0 };
            lti_mode m;
            lti_status st = lti_mode_init(&m, 3, A, b);
            if (st != LTI_OK)
                fail_msg("L %g H, R %g ohm: %s", L, R, lti_status_text(st));
            lti_piece p;
            lti_piece_init(&p, &m, x0);
            for (int k = 1; k <= 2; k++) {
                double t = 0.37 * k * k, x[3], xt[3];
                lti_state(&p, t, x, NULL);
                truth_state(3, A, b, x0, t, xt);
                double scale = 0;
                for (int q = 0; q < 3; q++)
                    scale = fmax(scale, fabs(xt[q]) + fabs(m.x_eq[q]));
                for (int q = 0; q < 3; q++)
                    if (fabs(x[q] - xt[q]) > 1e-11 * scale)
                        fail_msg("L %g H, R %g ohm: x[%d] at t = %g: %.17g, the matrix exponential %.17g", L, R, q,
                                 t, x[q], xt[q]);
            }
            tried++;
        }
    assert_int_equal(tried, 97 * 25);
}

static void integrals_match_van_loan(void **state)
{
    (void)state;
    srand(7);
    for (size_t c = 0; c < NCASES; c++) {
        const lti_case *k = &cases[c];
        int n = k->n, m1 = n + 1;
        lti_mode m;
        assert_int_equal(lti_mode_init(&m, n, k->A, k->b), LTI_OK);
        lti_piece p;
        lti_piece_init(&p, &m, k->x0);
        for (int trial = 0; trial < 3; trial++) {
            /* a random quadratic x^T Q x + l . x + c0 as W on z = (x, 1) */
            double Q[9] = { 0 }, l[3] = { 0 }, c0 = 0, W[16] = { 0 };
            for (int i = 0; i < n; i++)
                for (int j = 0; j <= i; j++)
                    Q[i * n + j] = Q[j * n + i] = (double)rand() / RAND_MAX - 0.5;
            for (int i = 0; i < n; i++)
                l[i] = (double)rand() / RAND_MAX - 0.5;
            c0 = (double)rand() / RAND_MAX;
            for (int i = 0; i < n; i++) {
                for (int j = 0; j < n; j++)
                    W[i * m1 + j] = Q[i * n + j];
                W[i * m1 + n] = W[n * m1 + i] = 0.5 * l[i];
            }
            W[n * m1 + n] = c0;
            double hs[3] = { k->T * 1e-4, k->T * 0.3, k->T };
            for (int q = 0; q < 3; q++) {
                lti_quad_ints G;
                lti_quad_gram(&m, hs[q], &G);
                double got = lti_quad_integral(&p, Q, l, c0, hs[q], &G);
                double want = truth_quad(n, k->A, k->b, k->x0, W, hs[q]);
                /* the scale: the same integral of |terms| */
                double Qa[9], la[3], Wa[16] = { 0 };
                for (int i = 0; i < n * n; i++)
                    Qa[i] = fabs(Q[i]);
                for (int i = 0; i < n; i++)
                    la[i] = fabs(l[i]);
                (void)Qa;
                (void)la;
                (void)Wa;
                double scale = fabs(want) + fabs(c0) * hs[q] + 1e-300;
                if (fabs(got - want) > 1e-11 * scale)
                    fail_msg("%s, h = %g, trial %d: integral %.17g, Van Loan %.17g", k->name, hs[q], trial,
                             got, want);
            }
        }
    }
}

/* g(t) = c . x(t) + d by the matrix exponential */
static double truth_g(const lti_case *k, const double *c, double d, double t)
{
    double x[3];
    truth_state(k->n, k->A, k->b, k->x0, t, x);
    double g = d;
    for (int i = 0; i < k->n; i++)
        g += c[i] * x[i];
    return g;
}

/* Case K's mode in M and its piece from x0 in P. */
static void start(const lti_case *k, lti_mode *m, lti_piece *p)
{
    assert_int_equal(lti_mode_init(m, k->n, k->A, k->b), LTI_OK);
    lti_piece_init(p, m, k->x0);
}

/* A random c for an affine function c . x + d of case K's state. */
static void random_c(const lti_case *k, double cv[3])
{
    cv[0] = cv[1] = cv[2] = 0.0;
    for (int i = 0; i < k->n; i++)
        cv[i] = (double)rand() / RAND_MAX - 0.5;
}

static void first_root_is_never_stepped_over(void **state)
{
    (void)state;
    srand(11);
    int found = 0;
    for (size_t c = 0; c < NCASES; c++) {
        const lti_case *k = &cases[c];
        lti_mode m;
        lti_piece p;
        start(k, &m, &p);
        for (int trial = 0; trial < 12; trial++) {
            double cv[3], d;
            random_c(k, cv);
            /* d so that g crosses somewhere: minus g at a random time,
             * nudged */
            double tr = k->T * (double)rand() / RAND_MAX;
            d = -(truth_g(k, cv, 0.0, tr)) + 1e-3 * ((double)rand() / RAND_MAX - 0.5);
            lti_fn f = lti_fn_affine(&p, cv, d, truth_g(k, cv, d, 0.0));
            double g0 = truth_g(k, cv, d, 0.0);
            if (g0 == 0.0)
                continue;
            int sg = g0 > 0 ? 1 : -1, which;
            double t;
            assert_int_equal(lti_root_first(&p, &f, &sg, 1, 0.0, k->T, 0.0, &which, &t), LTI_OK);
            /* the truth: a dense scan, then bisection */
            enum { N = 4000 };
            double tt = -1, prev = g0, a = 0;
            for (int j = 1; j <= N; j++) {
                double tj = k->T * j / N, gj = truth_g(k, cv, d, tj);
                if (sg * gj <= 0) {
                    double lo = a, hi = tj;
                    for (int it = 0; it < 80; it++) {
                        double mid = 0.5 * (lo + hi);
                        if (sg * truth_g(k, cv, d, mid) > 0)
                            lo = mid;
                        else
                            hi = mid;
                    }
                    tt = hi;
                    break;
                }
                prev = gj;
                a = tj;
            }
            (void)prev;
            if (tt < 0) {
                /* the scan saw none; the solver may have found one it
                 * skipped (a pair of roots within one grid cell) */
                if (which >= 0 && sg * truth_g(k, cv, d, t) > 0)
                    fail_msg("%s trial %d: a root at %.17g where g keeps its sign", k->name, trial, t);
                continue;
            }
            found++;
            if (which != 0)
                fail_msg("%s trial %d: no root found; the scan has one at %.17g", k->name, trial, tt);
            if (t > tt + 1e-9 * k->T)
                fail_msg("%s trial %d: root at %.17g, after the scan's first %.17g", k->name, trial, t, tt);
            /* an earlier root than the scan's must be real: g changed sign */
            if (t < tt - 1e-9 * k->T && sg * truth_g(k, cv, d, t) > 1e-12)
                fail_msg("%s trial %d: root at %.17g is not one", k->name, trial, t);
            /* the same root: to 1e-12 in time, or (an ill-conditioned
             * root, g flat there) g vanishes there to rounding */
            double gs = fabs(d);
            {
                double x[3];
                truth_state(k->n, k->A, k->b, k->x0, t, x);
                for (int i = 0; i < k->n; i++)
                    gs += fabs(cv[i] * x[i]);
            }
            if (fabs(t - tt) <= 1e-9 * k->T && fabs(t - tt) > 1e-12 * fmax(tt, k->T * 1e-3)
                && fabs(truth_g(k, cv, d, t)) > 1e-14 * gs)
                fail_msg("%s trial %d: root %.17g, bisection %.17g", k->name, trial, t, tt);
        }
    }
    assert_true(found > 40);
}

/* lti_fn_bound bounds |f| over the piece's whole future (a dense scan of
 * the independent exponential, out to 40 time scales), and not loosely:
 * within a factor 4 of the scan's largest |f - f_eq| plus |f_eq|. */
static void a_functions_bound_holds_for_ever(void **state)
{
    (void)state;
    srand(29);
    for (size_t c = 0; c < NCASES; c++) {
        const lti_case *k = &cases[c];
        lti_mode m;
        lti_piece p;
        start(k, &m, &p);
        for (int trial = 0; trial < 8; trial++) {
            double cv[3], d = (double)rand() / RAND_MAX - 0.5;
            random_c(k, cv);
            lti_fn f = lti_fn_affine(&p, cv, d, truth_g(k, cv, d, 0.0));
            double bound = lti_fn_bound(&p, &f), feq = d, most = 0.0, dev = 0.0;
            for (int i = 0; i < k->n; i++)
                feq += cv[i] * m.x_eq[i];
            enum { N = 20000 };
            for (int j = 0; j <= N; j++) {
                /* fine near the start (the fast pole), then out to 40 T */
                double u = (double)j / N, tj = 40.0 * k->T * u * u * u;
                double g = truth_g(k, cv, d, tj);
                most = fmax(most, fabs(g));
                dev = fmax(dev, fabs(g - feq));
            }
            if (!(most <= bound * (1.0 + 1e-9) + 1e-12))
                fail_msg("%s trial %d: |f| reaches %.17g above its bound %.17g", k->name, trial, most, bound);
            if (!(bound <= 4.0 * (dev + fabs(feq)) + 1e-9 * bound))
                fail_msg("%s trial %d: the bound %.17g is loose (|f_eq| %.3g, largest deviation %.3g)", k->name,
                         trial, bound, fabs(feq), dev);
        }
    }
}

static void a_grazing_function_is_not_stepped_over(void **state)
{
    (void)state;
    /* th of an underdamped pair peaks once at th_max: a threshold just
     * below the peak is crossed twice within a short time */
    const lti_case *k = &cases[0];
    lti_mode m;
    assert_int_equal(lti_mode_init(&m, 2, k->A, k->b), LTI_OK);
    lti_piece p;
    lti_piece_init(&p, &m, k->x0);
    double c[2] = { 0, 1 }, tmax = 0;
    /* the speed's first zero: the peak of th */
    lti_fn w = lti_fn_affine(&p, c, 0.0, k->x0[1]);
    int sg = 1, which;
        assert_int_equal(lti_root_first(&p, &w, &sg, 1, 1e-9, 100.0, 0.0, &which, &tmax), LTI_OK);
    assert_int_equal(which, 0);
    double x[2];
    lti_state(&p, tmax, x, NULL);
    for (int e = 3; e <= 12; e++) {
        double cth[2] = { 1, 0 };
        lti_fn f = lti_fn_affine(&p, cth, -(x[0] - pow(10.0, -e)), k->x0[0] - (x[0] - pow(10.0, -e)));
        int s2 = -1, w2;
        double t;
        assert_int_equal(lti_root_first(&p, &f, &s2, 1, 0.0, 100.0, 0.0, &w2, &t), LTI_OK);
        if (w2 != 0 || !(t < tmax))
            fail_msg("threshold 1e-%d below the peak: root %d at %.17g (peak at %.17g)", e, w2, t, tmax);
    }
}

/* Where the fast pole's term is 0 (from mu t = -746 on, or everywhere
 * without one) a function's largest |f| over an interval is at its ends or
 * at the stationary points lti_root_pair_zeros gives in closed form, of
 * which it returns the first two however many oscillations the interval
 * holds: against a dense scan of the independent exponential, refined by
 * golden section around its best point (a constant of either sign and up
 * to 1.5 times the swing). */
static void a_functions_extremes_are_its_closed_form_stationary_points(void **state)
{
    (void)state;
    srand(41);
    int looked = 0;
    for (size_t c = 0; c < NCASES; c++) {
        const lti_case *k = &cases[c];
        lti_mode m;
        lti_piece p;
        start(k, &m, &p);
        double t_lo = m.has_mu ? 746.0 / -m.mu : 0.0, t_hi = t_lo + 3.0 * k->T;
        for (int trial = 0; trial < 12; trial++) {
            double cv[3], x[3];
            random_c(k, cv);
            /* the constant: about the size of the motion's swing, of
             * either sign */
            truth_state(k->n, k->A, k->b, k->x0, t_lo, x);
            double swing = 0.0, feq = 0.0;
            for (int i = 0; i < k->n; i++) {
                swing += fabs(cv[i] * (x[i] - m.x_eq[i]));
                feq += cv[i] * m.x_eq[i];
            }
            double d = -feq + 3.0 * swing * ((double)rand() / RAND_MAX - 0.5);
            lti_fn f = lti_fn_affine(&p, cv, d, truth_g(k, cv, d, 0.0));
            lti_fn df = lti_fn_deriv(&p, &f);
            double z[2], phi[LTI_NPHI];
            size_t nz = lti_root_pair_zeros(&m, df.k[1], df.k[2], t_lo, t_hi, z);
            double got = 0.0;
            double ends[2] = { t_lo, t_hi };
            for (int e = 0; e < 2; e++) {
                lti_phi(&m, ends[e], phi, NULL);
                got = fmax(got, fabs(lti_fn_eval(&f, phi)));
            }
            for (size_t i = 0; i < nz; i++) {
                if (!(z[i] > t_lo && z[i] <= t_hi) || (i > 0 && !(z[i] > z[i - 1])))
                    fail_msg("%s trial %d: zero %zu at %.17g out of (%g, %g] or order", k->name, trial, i, z[i],
                             t_lo, t_hi);
                lti_phi(&m, z[i], phi, NULL);
                got = fmax(got, fabs(lti_fn_eval(&f, phi)));
            }
            /* the truth: the scan's largest |g|, then golden section on
             * the two cells about it */
            enum { N = 4000 };
            double best = -1.0, tb = t_lo, scale = fabs(d) + fabs(feq) + swing;
            for (int j = 0; j <= N; j++) {
                double tj = t_lo + (t_hi - t_lo) * j / N, g = fabs(truth_g(k, cv, d, tj));
                if (g > best) {
                    best = g;
                    tb = tj;
                }
            }
            double a = fmax(t_lo, tb - (t_hi - t_lo) / N), bq = fmin(t_hi, tb + (t_hi - t_lo) / N);
            const double gr = 0.6180339887498949;
            for (int it = 0; it < 100; it++) {
                double u = bq - gr * (bq - a), v = a + gr * (bq - a);
                if (fabs(truth_g(k, cv, d, u)) > fabs(truth_g(k, cv, d, v)))
                    bq = v;
                else
                    a = u;
            }
            best = fmax(best, fabs(truth_g(k, cv, d, 0.5 * (a + bq))));
            if (fabs(got - best) > 1e-10 * scale)
                fail_msg("%s trial %d: largest |f| %.17g from %zu stationary points, the scan's %.17g", k->name,
                         trial, got, nz, best);
            looked++;
        }
    }
    assert_true(looked >= 100);
}

static void unstable_and_inseparable_modes_are_refused(void **state)
{
    (void)state;
    lti_mode m;
    double A1[4] = { 0, 1, -1, 0.1 }, b[3] = { 0, 0, 0 };
    assert_int_equal(lti_mode_init(&m, 2, A1, b), LTI_UNSTABLE);
    double A2[4] = { 0, 1, 0, -1 };
    assert_int_equal(lti_mode_init(&m, 2, A2, b), LTI_UNSTABLE);
    /* a triple root at -1: (s + 1)^3 as a companion matrix */
    double A3[9] = { 0, 1, 0, 0, 0, 1, -1, -3, -3 };
    assert_int_equal(lti_mode_init(&m, 3, A3, b), LTI_CLOSE_ROOTS);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(state_matches_the_matrix_exponential),
        cmocka_unit_test(full_model_modes_over_L_and_R_match_the_matrix_exponential),
        cmocka_unit_test(integrals_match_van_loan),
        cmocka_unit_test(first_root_is_never_stepped_over),
        cmocka_unit_test(a_grazing_function_is_not_stepped_over),
        cmocka_unit_test(a_functions_bound_holds_for_ever),
        cmocka_unit_test(a_functions_extremes_are_its_closed_form_stationary_points),
        cmocka_unit_test(unstable_and_inseparable_modes_are_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
