/* SPDX-License-Identifier: MIT */
/* lti: closed-form solution of x' = A x + b between events (see
 * include/lti.h for the method and its sources): the mode's spectrum and
 * equilibrium, a piece's basis vectors, evaluation, root search with a
 * guaranteed bound on the second derivative, and integrals. */
#include "lti.h"

#include <float.h>
#include <math.h>
#include <string.h>

const char *lti_status_text(lti_status s)
{
    switch (s) {
    case LTI_OK: return "ok";
    case LTI_UNSTABLE: return "an eigenvalue is not in the open left half-plane";
    case LTI_CLOSE_ROOTS: return "no eigenvalue is well apart from the others";
    case LTI_BADARG: return "invalid argument";
    case LTI_NO_PROGRESS: return "the root search made no progress";
    }
    return "?";
}

/* Solve A x = r (n x n, partial pivoting); 0, or -1 when singular. */
static int solve_small(int n, const double A[LTI_MAX][LTI_MAX], const double *r, double *x)
{
    double M[LTI_MAX][LTI_MAX + 1];
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++)
            M[i][j] = A[i][j];
        M[i][n] = r[i];
    }
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(M[i][k]) > fabs(M[p][k]))
                p = i;
        if (!(M[p][k] != 0.0))
            return -1;
        if (p != k)
            for (int j = 0; j <= n; j++) {
                double t = M[k][j];
                M[k][j] = M[p][j];
                M[p][j] = t;
            }
        for (int i = k + 1; i < n; i++) {
            double f = M[i][k] / M[k][k];
            for (int j = k; j <= n; j++)
                M[i][j] -= f * M[k][j];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = M[i][n];
        for (int j = i + 1; j < n; j++)
            s -= M[i][j] * x[j];
        x[i] = s / M[i][i];
    }
    return 0;
}

/* p(s) = s^3 + c2 s^2 + c1 s + c0 and p'(s). */
static double cubic(double c2, double c1, double c0, double s, double *dp)
{
    *dp = (3.0 * s + 2.0 * c2) * s + c1;
    return ((s + c2) * s + c1) * s + c0;
}

/* A real root of the cubic: Newton from -c2 (the sum of the roots, near the
 * largest one when one dominates), kept inside a bracket that Fujiwara's
 * bound gives (every root has |s| <= 2 max(|c2|, |c1|^1/2, |c0/2|^1/3)). */
static double cubic_real_root(double c2, double c1, double c0)
{
    double B = 2.0 * fmax(fabs(c2), fmax(sqrt(fabs(c1)), cbrt(fabs(c0) / 2.0))) + 1e-300;
    double lo = -B, hi = B, dp, s = -c2, best = HUGE_VAL, s_best = s;
    if (!(s > lo && s < hi))
        s = 0.0;
    /* Newton inside the bracket; it stops where |p| no longer falls (the
     * rounding floor of p near its root) */
    for (int it = 0, stalls = 0; it < 200 && stalls < 3; it++) {
        double ps = cubic(c2, c1, c0, s, &dp);
        if (ps == 0.0)
            return s;
        if (fabs(ps) < best) {
            best = fabs(ps);
            s_best = s;
            stalls = 0;
        } else {
            stalls++;
        }
        if (ps < 0)
            lo = s;
        else
            hi = s;
        double sn = dp != 0.0 ? s - ps / dp : 0.5 * (lo + hi);
        if (!(sn > lo && sn < hi))
            sn = 0.5 * (lo + hi);
        if (fabs(sn - s) <= 2.0 * DBL_EPSILON * fabs(sn))
            return sn;
        s = sn;
    }
    return s_best;
}

/* The sup bounds of the pair's propagator over s >= 0 (lti.h). */
static void pair_bounds(lti_mode *m)
{
    const double e = 2.718281828459045;
    m->Kc = 1.0;
    if (m->gam2 < 0) {
        double beta = m->gam;
        m->Ks = fmin(1.0 / beta, 1.0 / (e * fabs(m->alpha)));
        m->Kg = fmin(beta, beta * beta / (e * fabs(m->alpha)));
    } else {
        double s = 1.0 / (e * fabs(m->lam1));
        if (m->gam > 0)
            s = fmin(s, 0.5 / m->gam);
        m->Ks = s;
        m->Kg = m->gam2 * s;
    }
}

/* n = 3 with a fast third state (the full model's current): decouple
 * it.  With x = (m, f), m the first two states, the row vector s of the
 * slow invariant subspace f = s m solves the Riccati equation
 *   s A_mm + (s A_mf) s - A_fm = a s,   a = A_ff,
 * by the fixed point s <- (s A_mm + (s A_mf) s - A_fm) / a, a contraction
 * when |a| is far above the slow block (P. V. Kokotovic, "A Riccati
 * equation for block-diagonalization of ill-conditioned systems", IEEE
 * Trans. Automatic Control 20 (1975) 812-814).  Then
 *   A_s = A_mm + A_mf s (the slow 2 x 2 system), mu = a - s A_mf,
 * and p = -(A_s - mu I)^-1 A_mf the fast direction's slow part: x = T z,
 * T = [[I, p], [s, 1 + s p]], z' = diag(A_s, mu) z.  The pair's basis is
 * then formed in the slow coordinates, so the current along it is s times
 * a well-scaled vector, not a difference of terms |a| times larger.
 * Returns 0 when the third state is not fast enough (|a| below 100 times
 * the rest). */
static int decouple(lti_mode *m)
{
    double (*a)[LTI_MAX] = m->A, af = a[2][2];
    double slow = fabs(a[0][0]) + fabs(a[0][1]) + fabs(a[1][0]) + fabs(a[1][1])
                  + sqrt((fabs(a[0][2]) + fabs(a[1][2])) * (fabs(a[2][0]) + fabs(a[2][1])));
    if (!(fabs(af) >= 100.0 * slow))
        return 0;
    double s0 = -a[2][0] / af, s1 = -a[2][1] / af;
    for (int it = 0; it < 60; it++) {
        double sa = s0 * a[0][2] + s1 * a[1][2];
        double n0 = (s0 * a[0][0] + s1 * a[1][0] + sa * s0 - a[2][0]) / af;
        double n1 = (s0 * a[0][1] + s1 * a[1][1] + sa * s1 - a[2][1]) / af;
        int same = n0 == s0 && n1 == s1;
        s0 = n0;
        s1 = n1;
        if (same)
            break;
    }
    double s[2] = { s0, s1 };
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
            m->As[i][j] = a[i][j] + a[i][2] * s[j];
    m->mu = af - (s0 * a[0][2] + s1 * a[1][2]);
    /* (A_s - mu I) p = -A_mf */
    double d00 = m->As[0][0] - m->mu, d11 = m->As[1][1] - m->mu, d01 = m->As[0][1], d10 = m->As[1][0];
    double det = d00 * d11 - d01 * d10;
    if (!(fabs(det) > 0) || !isfinite(det))
        return 0;
    m->p[0] = (-a[0][2] * d11 + d01 * a[1][2]) / det;
    m->p[1] = (-d00 * a[1][2] + d10 * a[0][2]) / det;
    m->s[0] = s0;
    m->s[1] = s1;
    m->alpha = 0.5 * (m->As[0][0] + m->As[1][1]);
    m->delta = m->As[0][0] * m->As[1][1] - m->As[0][1] * m->As[1][0];
    m->decoupled = 1;
    m->has_mu = 1;
    return 1;
}

lti_status lti_mode_init(lti_mode *m, int n, const double *A, const double *b)
{
    memset(m, 0, sizeof *m);
    if (n < 2 || n > LTI_MAX)
        return LTI_BADARG;
    m->n = n;
    for (int i = 0; i < n; i++) {
        m->b[i] = b[i];
        for (int j = 0; j < n; j++)
            m->A[i][j] = A[i * n + j];
    }
    double (*a)[LTI_MAX] = m->A;
    if (n == 2) {
        m->alpha = 0.5 * (a[0][0] + a[1][1]);
        m->delta = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    } else if (decouple(m)) {
        if (!(m->mu < 0))
            return LTI_UNSTABLE;
    } else {
        /* the characteristic polynomial s^3 + c2 s^2 + c1 s + c0 */
        double c2 = -(a[0][0] + a[1][1] + a[2][2]);
        double c1 = (a[0][0] * a[1][1] - a[0][1] * a[1][0]) + (a[0][0] * a[2][2] - a[0][2] * a[2][0])
                    + (a[1][1] * a[2][2] - a[1][2] * a[2][1]);
        double det = a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                     - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                     + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0]);
        double c0 = -det;
        double r1 = cubic_real_root(c2, c1, c0);
        if (!(r1 < 0) || !isfinite(r1))
            return LTI_UNSTABLE;
        /* deflate: (s - r1)(s^2 + p1 s + p0); from the constant term when
         * r1 is the larger root (|r1|^3 >= |c0|), else from the top */
        double p1, p0;
        if (fabs(r1 * r1 * r1) >= fabs(c0)) {
            p0 = -c0 / r1;
            p1 = (p0 - c1) / r1;
        } else {
            p1 = c2 + r1;
            p0 = c1 + r1 * p1;
        }
        double al = -0.5 * p1, de = p0, g2 = al * al - de;
        m->mu = r1;
        if (g2 >= 0 && al < 0 && de > 0) {
            /* three real roots: the most separated one is mu */
            double big = al - sqrt(g2), small = de / big;
            double r[3] = { r1, big, small }, sep[3];
            for (int i = 0; i < 3; i++)
                sep[i] = fmin(fabs(r[i] - r[(i + 1) % 3]), fabs(r[i] - r[(i + 2) % 3]));
            int k = sep[0] >= sep[1] ? (sep[0] >= sep[2] ? 0 : 2) : (sep[1] >= sep[2] ? 1 : 2);
            double x = r[(k + 1) % 3], y = r[(k + 2) % 3];
            m->mu = r[k];
            al = 0.5 * (x + y);
            de = x * y;
        }
        m->has_mu = 1;
        m->alpha = al;
        m->delta = de;
    }
    m->gam2 = m->alpha * m->alpha - m->delta;
    if (!(m->alpha < 0) || !(m->delta > 0) || !isfinite(m->gam2))
        return LTI_UNSTABLE;
    if (m->gam2 > 0) {
        m->gam = sqrt(m->gam2);
        m->lam2 = m->alpha - m->gam;
        m->lam1 = m->delta / m->lam2;
    } else if (m->gam2 < 0) {
        m->gam = sqrt(-m->gam2);
        m->lam1 = m->lam2 = m->alpha;
    } else {
        m->gam = 0.0;
        m->lam1 = m->lam2 = m->alpha;
    }
    if (!(m->lam1 < 0))
        return LTI_UNSTABLE;
    /* well-separated real roots: the eigenvector form (the (a, b) form
     * would cancel, alpha a + gamma^2 b ~ lam1 a for gamma near |alpha|) */
    m->eig = m->gam2 > 0 && m->gam >= 0.5 * fabs(m->alpha);
    if (m->has_mu && !m->decoupled) {
        double dm = m->mu - m->alpha;
        m->qmu = dm * dm - m->gam2;
        if (!(fabs(m->qmu) >= 1e-4 * (m->mu * m->mu + fabs(m->delta))))
            return LTI_CLOSE_ROOTS;
    }
    pair_bounds(m);
    m->t_floor = 1e-15 / fmax(fabs(m->mu), fabs(m->alpha) + sqrt(fabs(m->gam2)));
    double nb[LTI_MAX];
    for (int i = 0; i < n; i++)
        nb[i] = -b[i];
    if (solve_small(n, (const double (*)[LTI_MAX])m->A, nb, m->x_eq) != 0)
        return LTI_UNSTABLE;
    lti_phi(m, 0.0, m->phi0, m->dphi0);
    m->have_phi0 = 1;
    return LTI_OK;
}

static void matvec(const lti_mode *m, const double *x, double *y)
{
    for (int i = 0; i < m->n; i++) {
        double s = 0.0;
        for (int j = 0; j < m->n; j++)
            s += m->A[i][j] * x[j];
        y[i] = s;
    }
}

void lti_piece_init(lti_piece *p, const lti_mode *m, const double *x0)
{
    int n = m->n;
    double y0[LTI_MAX], Ay[LTI_MAX], AAy[LTI_MAX], Au[LTI_MAX];
    memset(p, 0, sizeof *p);
    p->m = m;
    for (int i = 0; i < n; i++) {
        p->x0[i] = x0[i];
        y0[i] = x0[i] - m->x_eq[i];
    }
    if (m->decoupled) {
        /* z = T^-1 y0: f = y_3 - s y_m, z_m = y_m - p f; the basis in z,
         * mapped back by T: (z_m, 0) -> (z_m, s z_m), (0, f) -> (p f, (1 + s p) f) */
        double f = y0[2] - (m->s[0] * y0[0] + m->s[1] * y0[1]);
        double u[2] = { y0[0] - m->p[0] * f, y0[1] - m->p[1] * f }, Au2[2], w1[2], w2[2];
        for (int i = 0; i < 2; i++)
            Au2[i] = m->As[i][0] * u[0] + m->As[i][1] * u[1];
        for (int i = 0; i < 2; i++) {
            if (m->eig) {
                double d = m->lam1 - m->lam2;
                w1[i] = (Au2[i] - m->lam2 * u[i]) / d;
                w2[i] = (m->lam1 * u[i] - Au2[i]) / d;
            } else {
                w1[i] = u[i];
                w2[i] = Au2[i] - m->alpha * u[i];
            }
        }
        p->w[0][0] = m->p[0] * f;
        p->w[0][1] = m->p[1] * f;
        p->w[0][2] = (1.0 + m->s[0] * m->p[0] + m->s[1] * m->p[1]) * f;
        for (int i = 0; i < 2; i++) {
            p->w[1][i] = w1[i];
            p->w[2][i] = w2[i];
        }
        p->w[1][2] = m->s[0] * w1[0] + m->s[1] * w1[1];
        p->w[2][2] = m->s[0] * w2[0] + m->s[1] * w2[1];
        return;
    }
    if (m->has_mu) {
        /* v = q(A) y0 / q(mu): the real eigenvalue's spectral projection */
        matvec(m, y0, Ay);
        matvec(m, Ay, AAy);
        for (int i = 0; i < n; i++)
            p->w[0][i] = (AAy[i] - 2.0 * m->alpha * Ay[i] + m->delta * y0[i]) / m->qmu;
    }
    for (int i = 0; i < n; i++)
        p->w[1][i] = y0[i] - p->w[0][i];
    matvec(m, p->w[1], Au);
    if (m->eig) {
        /* the projections (A - lam2) u / (lam1 - lam2), (A - lam1) u / (lam2 - lam1) */
        double u[LTI_MAX], d = m->lam1 - m->lam2;
        memcpy(u, p->w[1], sizeof u);
        for (int i = 0; i < n; i++) {
            p->w[1][i] = (Au[i] - m->lam2 * u[i]) / d;
            p->w[2][i] = (m->lam1 * u[i] - Au[i]) / d;
        }
        return;
    }
    for (int i = 0; i < n; i++)
        p->w[2][i] = Au[i] - m->alpha * p->w[1][i];
}

/* e^x and e^x - 1 without libm's slow path for an underflowing e^x (the
 * full model's fast pole long after its transient). */
static double exp_u(double x)
{
    return x < -745.0 ? 0.0 : exp(x);
}

static double expm1_u(double x)
{
    return x < -40.0 ? -1.0 + exp_u(x) : expm1(x);
}

/* e^x - 1 given E = exp_u(x): E - 1 where E <= 1/2 (x < -ln 2), which
 * does not cancel: E's rounding, at most half an ulp of E <= 1/2, is at
 * most a quarter ulp of E - 1 in (-1, -1/2], and the subtraction adds at
 * most half an ulp (within an ulp, as expm1 itself, and one libm call
 * fewer); expm1 nearer 0, where E - 1 would. */
static double expm1_of(double x, double e)
{
    return x < -0.6931471805599453 ? e - 1.0 : expm1(x);
}

/* The pair's coordinates a(t), b(t) (not in the eigenvector form) and,
 * when INC is not NULL, a(t) - 1 without cancellation: cos bt = 1 - 2
 * sin^2(bt/2), sin bt = 2 sin(bt/2) cos(bt/2) (one sine and cosine for
 * all), e^{al t} cos(bt) - 1 = expm1(al t) cos(bt) - 2 sin^2(bt / 2);
 * e^{l2 t} = e^{l1 t} e^{-2 gamma t} (no cancellation in b), e^{l1 t} (1 +
 * em / 2) - 1 = expm1(l1 t) + e^{l1 t} em / 2. */
static inline void pair_at(const lti_mode *m, double t, double *a, double *b, double *inc)
{
    if (m->gam2 < 0) {
        double ea = exp_u(m->alpha * t), bt = m->gam * t, sh = sin(0.5 * bt), ch = cos(0.5 * bt);
        double cb = 1.0 - 2.0 * sh * sh, sb = 2.0 * sh * ch;
        *a = ea * cb;
        *b = ea * sb / m->gam;
        if (inc)
            *inc = expm1_of(m->alpha * t, ea) * cb - 2.0 * sh * sh;
    } else if (m->gam2 > 0) {
        double e1 = exp_u(m->lam1 * t), em = expm1_u(-2.0 * m->gam * t);
        *a = e1 * (1.0 + 0.5 * em);
        *b = -e1 * em / (2.0 * m->gam);
        if (inc)
            *inc = expm1_of(m->lam1 * t, e1) + 0.5 * e1 * em;
    } else {
        double ea = exp_u(m->alpha * t);
        *a = ea;
        *b = t * ea;
        if (inc)
            *inc = expm1_of(m->alpha * t, ea);
    }
}

void lti_phi(const lti_mode *m, double t, double phi[LTI_NPHI], double dphi[3])
{
    if (t == 0.0 && m->have_phi0 && !signbit(t)) {
        /* a piece's start: lti_mode_init's own values */
        memcpy(phi, m->phi0, sizeof m->phi0);
        if (dphi)
            memcpy(dphi, m->dphi0, sizeof m->dphi0);
        return;
    }
    /* the increments phi(t) - phi(0), each without cancellation (e^{x} -
     * 1 by expm1 or expm1_of, the pair's by pair_at), and phi(t) itself, which a
     * decaying function needs to reach 0 */
    double E = m->has_mu ? exp_u(m->mu * t) : 0.0, a, b;
    phi[0] = m->has_mu ? expm1_of(m->mu * t, E) : 0.0;
    phi[3] = E;
    if (m->eig) {
        double e1 = exp_u(m->lam1 * t), e2 = exp_u(m->lam2 * t);
        phi[1] = expm1_of(m->lam1 * t, e1);
        phi[2] = expm1_of(m->lam2 * t, e2);
        phi[4] = e1;
        phi[5] = e2;
        if (dphi) {
            dphi[0] = m->mu * E;
            dphi[1] = m->lam1 * e1;
            dphi[2] = m->lam2 * e2;
        }
        return;
    }
    pair_at(m, t, &a, &b, &phi[1]);
    phi[2] = b;
    phi[4] = a;
    phi[5] = b;
    if (dphi) {
        dphi[0] = m->mu * E;
        dphi[1] = m->alpha * a + m->gam2 * b;
        dphi[2] = a + m->alpha * b;
    }
}

/* phi(t) itself, lti_phi's PHI[3..5] (the same values) without the
 * increments. */
static void basis(const lti_mode *m, double t, double out[3])
{
    if (t == 0.0 && m->have_phi0 && !signbit(t)) {
        memcpy(out, m->phi0 + 3, 3 * sizeof *out);
        return;
    }
    out[0] = m->has_mu ? exp_u(m->mu * t) : 0.0;
    if (m->eig) {
        out[1] = exp_u(m->lam1 * t);
        out[2] = exp_u(m->lam2 * t);
    } else {
        pair_at(m, t, &out[1], &out[2], NULL);
    }
}

void lti_state(const lti_piece *p, double t, double *x, double *dx)
{
    double phi[LTI_NPHI], dphi[3];
    lti_phi(p->m, t, phi, dx ? dphi : NULL);
    lti_state_phi(p, phi, dphi, x, dx);
}

void lti_state_phi(const lti_piece *p, const double phi[LTI_NPHI], const double dphi[3], double *x, double *dx)
{
    const lti_mode *m = p->m;
    for (int i = 0; i < m->n; i++) {
        x[i] = p->x0[i] + (phi[0] * p->w[0][i] + phi[1] * p->w[1][i] + phi[2] * p->w[2][i]);
        if (dx)
            dx[i] = dphi[0] * p->w[0][i] + dphi[1] * p->w[1][i] + dphi[2] * p->w[2][i];
    }
}

void lti_fn_eq(const lti_mode *m, const double *c, double d, double *ka, double *na)
{
    double geq = d, mag = fabs(d);
    for (int i = 0; i < m->n; i++) {
        geq += c[i] * m->x_eq[i];
        mag += fabs(c[i] * m->x_eq[i]);
    }
    *ka = geq;
    *na = mag;
}

lti_fn lti_fn_affine_eq(const lti_piece *p, const double *c, double ka, double na, double g0)
{
    lti_fn f;
    const double (*w)[LTI_MAX] = (const double (*)[LTI_MAX])p->w;
    if (p->m->n == 3) {
        for (int k = 0; k < 3; k++)
            f.k[k] = 0.0 + c[0] * w[k][0] + c[1] * w[k][1] + c[2] * w[k][2];
    } else {
        for (int k = 0; k < 3; k++)
            f.k[k] = 0.0 + c[0] * w[k][0] + c[1] * w[k][1];
    }
    f.k0 = g0;
    f.n0 = fabs(g0);
    f.ka = ka;
    f.na = na;
    return f;
}

lti_fn lti_fn_affine(const lti_piece *p, const double *c, double d, double g0)
{
    double ka, na;
    lti_fn_eq(p->m, c, d, &ka, &na);
    return lti_fn_affine_eq(p, c, ka, na, g0);
}

lti_fn lti_fn_deriv(const lti_piece *p, const lti_fn *f)
{
    const lti_mode *m = p->m;
    lti_fn g;
    g.k[0] = m->mu * f->k[0];
    if (m->eig) {
        g.k[1] = m->lam1 * f->k[1];
        g.k[2] = m->lam2 * f->k[2];
    } else {
        g.k[1] = m->alpha * f->k[1] + f->k[2];
        g.k[2] = m->gam2 * f->k[1] + m->alpha * f->k[2];
    }
    /* f'(t) = g.k . phi(t), its equilibrium value 0; its value at the
     * start g.k . phi(0), phi(0) = (1, 1, 0) or (1, 1, 1) */
    double z[3] = { m->has_mu ? 1.0 : 0.0, 1.0, m->eig ? 1.0 : 0.0 };
    g.k0 = g.n0 = 0.0;
    for (int k = 0; k < 3; k++) {
        g.k0 += g.k[k] * z[k];
        g.n0 += fabs(g.k[k] * z[k]);
    }
    g.ka = g.na = 0.0;
    return g;
}

double lti_fn_eval(const lti_fn *f, const double phi[LTI_NPHI])
{
    /* both forms, k0 + k . (phi - phi(0)) and ka + k . phi; the one whose
     * terms are smaller carries less rounding (near the start the first,
     * once the motion has decayed to its equilibrium the second) */
    double r = f->k0, mr = f->n0, a = f->ka, ma = f->na;
    for (int k = 0; k < 3; k++) {
        double tr = f->k[k] * phi[k], ta = f->k[k] * phi[3 + k];
        r += tr;
        mr += fabs(tr);
        a += ta;
        ma += fabs(ta);
    }
    return mr <= ma ? r : a;
}

double lti_fn_bound(const lti_piece *p, const lti_fn *f)
{
    const lti_mode *m = p->m;
    double pair;
    if (m->eig)
        pair = fabs(f->k[1]) + fabs(f->k[2]);               /* e^{lam t} <= 1 */
    else
        pair = fabs(f->k[1]) * m->Kc + fabs(f->k[2]) * m->Ks;
    if (!m->eig && m->gam2 < 0) {
        /* e^{al t} (k1 cos + k2 / beta sin): its amplitude (by sqrt, not
         * hypot's slower care: where the squares could underflow the
         * bound above stays) */
        double u = f->k[1], v = f->k[2] / m->gam, big = fmax(fabs(u), fabs(v));
        if (big > 1e-150)
            pair = fmin(pair, sqrt(u * u + v * v) * (1.0 + 4.0 * DBL_EPSILON));
    }
    return fabs(f->ka) + (m->has_mu ? fabs(f->k[0]) : 0.0) + pair;
}

/* The bound on |f''| over [t, oo) from phi(t) (lti.h): the real
 * eigenvalue's term decays; the pair's coordinates after s are the
 * propagator e^{N s} applied to (a, b), whose entries are bounded. */
static double second_bound(const lti_mode *m, const lti_fn *f, const double all[LTI_NPHI])
{
    const double *phi = all + 3;
    double al = m->alpha, g2 = m->gam2, s2 = al * al + g2;
    if (m->eig)
        return fabs(f->k[0]) * m->mu * m->mu * fabs(phi[0]) + fabs(f->k[1]) * m->lam1 * m->lam1 * phi[1]
               + fabs(f->k[2]) * m->lam2 * m->lam2 * phi[2];
    double w1 = f->k[1] * s2 + 2.0 * al * f->k[2];
    double w2 = 2.0 * al * g2 * f->k[1] + s2 * f->k[2];
    double A = fabs(phi[1]), B = fabs(phi[2]);
    return fabs(f->k[0]) * m->mu * m->mu * fabs(phi[0]) + fabs(w1) * (m->Kc * A + m->Kg * B)
           + fabs(w2) * (m->Ks * A + m->Kc * B);
}

/* sqrt(r^2 + x) without overflow for a large |r| */
static double root_sum(double r, double x)
{
    double a = fabs(r);
    return a > 1e100 ? a * sqrt(1.0 + x / a / a) : sqrt(r * r + x);
}

/* The step s over which G + D s - M s^2 / 2 stays positive; in the ratios
 * r = D / G, q = M / G, so that a function decayed to 1e-300 steps as one
 * of size 1. */
static double safe_step(double G, double D, double M)
{
    if (!(M > 0))
        return D >= 0 ? HUGE_VAL : G / -D;
    if (!(G > 0))
        return D > 0 ? 2.0 * D / M : 0.0;
    double r = D / G, q = M / G, sq = root_sum(r, 2.0 * q);
    return r >= 0 ? (r + sq) / q : 2.0 / (sq - r);
}

/* With D < 0: the step by which G + D s + M s^2 / 2 has reached 0, where
 * the root is then certain, or HUGE_VAL when it never does (D^2 < 2 M G). */
static double sure_step(double G, double D, double M)
{
    if (!(D < 0) || !(G > 0))
        return HUGE_VAL;
    if (!(M > 0))
        return G / -D;
    double r = D / G, q = M / G;
    if (!(r * r >= 2.0 * q) && !(fabs(r) > 1e100))
        return HUGE_VAL;
    return 2.0 / (-r + root_sum(r, -2.0 * q));
}

static double time_tol(double t_abs, double t)
{
    return fmax(fmax(1e-14 * fabs(t_abs + t), 4.0 * DBL_EPSILON * fabs(t)), 1e-30);
}

/* lti_phi's values at one time. */
typedef struct basis_at {
    double phi[LTI_NPHI], dphi[3];
} basis_at;

/* The root of F in [*ta, *tb], S f(ta) > 0 >= S f(tb) (A, B: the basis at
 * the two ends): Newton from the end with the smaller |f|, kept inside the
 * bracket (bisection when it leaves it, or every sixth step), one
 * evaluation a step, until the bracket is time_tol wide.  *OUT: the basis
 * at the new *tb. */
static void refine(const lti_mode *m, const lti_fn *f, int S, double *pa, double *pb, const basis_at *A,
                   const basis_at *B, double t_abs, basis_at *out)
{
    double ta = *pa, tb = *pb;
    double ga = S * lti_fn_eval(f, A->phi), da = S * (f->k[0] * A->dphi[0] + f->k[1] * A->dphi[1] + f->k[2] * A->dphi[2]);
    double gb = S * lti_fn_eval(f, B->phi), db = S * (f->k[0] * B->dphi[0] + f->k[1] * B->dphi[1] + f->k[2] * B->dphi[2]);
    basis_at bn[2];
    const basis_at *at_b = B;
    int k = 0;
    for (int it = 0; it < 200; it++) {
        double tol = time_tol(t_abs, tb);
        if (tb - ta <= tol)
            break;
        /* Newton from the nearer end, at least half the tolerance inward:
         * a step below it would not narrow the bracket */
        double tn;
        if (-gb < ga && db != 0.0)
            tn = fmin(tb - gb / db, tb - 0.5 * tol);
        else if (da != 0.0)
            tn = fmax(ta - ga / da, ta + 0.5 * tol);
        else
            tn = 0.5 * (ta + tb);
        if (!(tn > ta && tn < tb) || (it % 6) == 5)
            tn = 0.5 * (ta + tb);
        if (!(tn > ta && tn < tb))
            break;
        /* S f and S f' at tn, into the buffer the bracket's end is not in */
        basis_at *nb = &bn[k];
        lti_phi(m, tn, nb->phi, nb->dphi);
        double dn = S * (f->k[0] * nb->dphi[0] + f->k[1] * nb->dphi[1] + f->k[2] * nb->dphi[2]);
        double gn = S * lti_fn_eval(f, nb->phi);
        if (gn > 0) {
            ta = tn;
            ga = gn;
            da = dn;
        } else {
            tb = tn;
            gb = gn;
            db = dn;
            at_b = nb;
            k ^= 1;
        }
    }
    *pa = ta;
    *pb = tb;
    *out = *at_b;
}

/* Of the functions whose sign has changed at TN (each with one root in
 * [t, tn]: none changed on [t, tn) by step_search's bound, or each is
 * monotone there by break_search's), the earliest root; -1 if none.  BT,
 * BN: the basis at t and at tn; *OUT the basis at the root.  The
 * candidates are refined in the order of their secant estimates; once one
 * root b is known, a candidate still on its side at b has its root after b
 * (its only one in [t, tn]) and is not refined, another is refined on
 * [t, b] alone.  Ties go to the lowest index. */
static int crossed_at(const lti_piece *p, const lti_fn *f, const int *sign, size_t n, double t, double tn,
                      const basis_at *bt, const basis_at *bnn, double t_abs, double *t_out, basis_at *out)
{
    int best = -1, cand[64];
    double est[64];
    size_t nc = 0;
    for (size_t j = 0; j < n; j++) {
        if (!sign[j])
            continue;
        double gb = sign[j] * lti_fn_eval(&f[j], bnn->phi);
        if (gb > 0)
            continue;
        double ga = sign[j] * lti_fn_eval(&f[j], bt->phi), e = t + (tn - t) * (ga / (ga - gb));
        if (!(e >= t && e <= tn))
            e = tn;
        /* insertion by (estimate, index) */
        size_t i = nc++;
        while (i > 0 && est[i - 1] > e) {
            est[i] = est[i - 1];
            cand[i] = cand[i - 1];
            i--;
        }
        est[i] = e;
        cand[i] = (int)j;
    }
    for (size_t c = 0; c < nc; c++) {
        int j = cand[c];
        double a = t, b = tn;
        basis_at bb;
        if (best >= 0) {
            if (sign[j] * lti_fn_eval(&f[j], out->phi) > 0)
                continue; /* its root is after the best one's */
            b = *t_out;
            basis_at at_best = *out;
            refine(p->m, &f[j], sign[j], &a, &b, bt, &at_best, t_abs, &bb);
        } else {
            refine(p->m, &f[j], sign[j], &a, &b, bt, bnn, t_abs, &bb);
        }
        if (best < 0 || b < *t_out || (b == *t_out && j < best)) {
            best = j;
            *t_out = b;
            *out = bb;
        }
    }
    return best;
}

/* The search by steps from t_lo (BLO: the basis there) to t_hi, each step
 * one over which no function can change sign by its second-derivative
 * bound (lti.h); *OUT: the basis at *t_out. */
static lti_status step_search(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                              double t_lo, double t_hi, double t_abs, const basis_at *blo, int *which,
                              double *t_out, basis_at *out)
{
    const lti_mode *m = p->m;
    basis_at cur = *blo, nxt;
    double t = t_lo, sj[64];
    const double *phi = cur.phi, *dphi = cur.dphi;
    *which = -1;
    *t_out = t_hi;
    if (!(t_hi > t_lo)) {
        if (t_hi == t_lo)
            *out = *blo;
        else
            lti_phi(m, t_hi, out->phi, out->dphi);
        return LTI_OK;
    }
    for (long it = 0; it < 1000000; it++) {
        double s_min = HUGE_VAL, sure = HUGE_VAL;
        int j_sure = -1;
        for (size_t j = 0; j < n; j++) {
            sj[j] = HUGE_VAL;
            if (!sign[j])
                continue;
            const lti_fn *g = &f[j];
            double G = sign[j] * lti_fn_eval(g, phi);
            double D = sign[j] * (g->k[0] * dphi[0] + g->k[1] * dphi[1] + g->k[2] * dphi[2]);
            double M = second_bound(m, g, phi);
            if (G < 0)
                G = 0.0;
            sj[j] = safe_step(G, D, M);
            if (sj[j] < s_min)
                s_min = sj[j];
            {
                double su = sure_step(G, D, M);
                if (su < sure) {
                    sure = su;
                    j_sure = (int)j;
                }
            }
        }
        /* no step below a few units of rounding of t, nor below 1e-15 of
         * the fastest time constant (a function at zero within rounding) */
        double floor_s = fmax(4.0 * DBL_EPSILON * fabs(t_abs + t), m->t_floor);
        if (s_min < floor_s)
            s_min = floor_s;
        if (j_sure >= 0) {
            /* A root of j_sure is certain by t + sure, and it is its only
             * one there: g' <= D + M s < 0 up to -D / M >= sure.  Bracket
             * and refine it; then the functions whose own bound does not
             * reach it are searched up to it. */
            double tp = t + sure * (1.0 + 1e-9) + floor_s;
            if (tp <= t_hi) {
                lti_phi(m, tp, nxt.phi, nxt.dphi);
                if (sign[j_sure] * lti_fn_eval(&f[j_sure], nxt.phi) <= 0) {
                    double a = t, b = tp;
                    basis_at bb;
                    refine(m, &f[j_sure], sign[j_sure], &a, &b, &cur, &nxt, t_abs, &bb);
                    int sub[64], any = 0;
                    for (size_t j = 0; j < n; j++) {
                        sub[j] = (int)j != j_sure && sj[j] < b - t ? sign[j] : 0;
                        any |= sub[j] != 0;
                    }
                    int w2 = -1;
                    double t2 = b;
                    basis_at b2;
                    if (any) {
                        lti_status st = step_search(p, f, sub, n, t, b, t_abs, &cur, &w2, &t2, &b2);
                        if (st != LTI_OK)
                            return st;
                    }
                    if (w2 >= 0 && (t2 < b || w2 < j_sure)) {
                        *which = w2;
                        *t_out = t2;
                        *out = b2;
                    } else {
                        *which = j_sure;
                        *t_out = b;
                        *out = bb;
                    }
                    return LTI_OK;
                }
            }
        }
        double tn = t + s_min < t_hi ? t + s_min : t_hi;
        if (!(tn > t))
            return LTI_NO_PROGRESS;
        /* every function keeps its sign on [t, tn) by its bound; look at tn */
        double tb = tn;
        lti_phi(m, tn, nxt.phi, nxt.dphi);
        int best = crossed_at(p, f, sign, n, t, tn, &cur, &nxt, t_abs, &tb, out);
        if (best >= 0) {
            *which = best;
            *t_out = tb;
            return LTI_OK;
        }
        if (tn >= t_hi) {
            *out = nxt;
            return LTI_OK;
        }
        t = tn;
        cur = nxt;
    }
    return LTI_NO_PROGRESS;
}

/* The zeros of the pair part of f', g1 p1(t) + g2 p2(t) (p1, p2: phi's
 * second and third entries), in closed form.  Between two such zeros the
 * pair part of f is monotone.
 *   - real roots, the eigenvector form: g1 e^{l1 t} + g2 e^{l2 t} = 0 at
 *     e^{(l1 - l2) t} = -g2 / g1 (one zero at most);
 *   - a complex pair: e^{al t} (g1 cos bt + (g2 / b) sin bt) = e^{al t} R
 *     cos(bt - th), th = atan2(g2 / b, g1), zero at bt = th + pi/2 + k pi
 *     (one every pi / b);
 *   - close real roots: e^{al t} (g1 cosh gt + g2 sinh(gt) / g) = 0 at
 *     tanh(gt) = -g g1 / g2, t = atanh(-g g1 / g2) / g (one at most; it
 *     tends to -g1 / g2 as g -> 0);
 *   - a repeated root: e^{al t} (g1 + g2 t) = 0 at t = -g1 / g2.
 * They are kept as one number (break_raw): the zero itself
 * (-HUGE_VAL: none), or for a complex pair the phase th + pi/2 of the
 * zeros (NaN: none); the first one after T from it (break_next).  The
 * value depends on g1, g2 and the mode's roots alone, so it is kept, for
 * each of the search's function slots, until they change: the searches
 * of one piece (one for each root on the way) compute each once. */
typedef struct break_memo {
    double g1, g2, r1, r2, v;
    int kind;
} break_memo;

static _Thread_local break_memo memo[64];

static double break_raw(const lti_mode *m, double g1, double g2, size_t slot)
{
    int kind = m->eig ? 1 : m->gam2 < 0 ? 2 : m->gam2 > 0 ? 3 : 4;
    double r1 = m->eig ? m->lam1 : m->gam, r2 = m->eig ? m->lam2 : 0.0, v = -HUGE_VAL;
    break_memo *c = &memo[slot];
    if (c->kind == kind && c->g1 == g1 && c->g2 == g2 && c->r1 == r1 && c->r2 == r2)
        return c->v;
    if (kind == 1) {
        double r = g1 != 0.0 ? -g2 / g1 : 0.0;
        if (r > 0)
            v = log(r) / (m->lam1 - m->lam2);
    } else if (kind == 2) {
        v = g1 == 0.0 && g2 == 0.0 ? NAN : atan2(g2 / m->gam, g1) + 0.5 * 3.14159265358979323846;
    } else if (kind == 3) {
        double x = g2 != 0.0 ? -m->gam * g1 / g2 : 2.0;
        if (fabs(x) < 1.0)
            v = atanh(x) / m->gam;
    } else if (g2 != 0.0) {
        v = -g1 / g2;
    }
    c->kind = kind;
    c->g1 = g1;
    c->g2 = g2;
    c->r1 = r1;
    c->r2 = r2;
    c->v = v;
    return v;
}

static double break_next(const lti_mode *m, double v, double t)
{
    if (!m->eig && m->gam2 < 0) {
        if (isnan(v))
            return HUGE_VAL;
        const double pi = 3.14159265358979323846;
        double beta = m->gam, k = floor((beta * t - v) / pi) + 1.0, z = (v + k * pi) / beta;
        if (!(z > t))
            z = (v + (k + 1.0) * pi) / beta;
        return z;
    }
    return v > t ? v : HUGE_VAL;
}

/* The search by the functions' structure from t_lo (BLO: the basis there)
 * to t_hi, where no function has an E term (none in the mode, or it has
 * underflowed to 0: the functions as evaluated are those of the pair
 * alone).  Each function f is then monotone between consecutive zeros of
 * its derivative, which break_raw and break_next give in closed form; so is every
 * function between consecutive points of the union of those zeros.  The
 * search visits those points (and t_hi) in order: a function whose sign
 * has changed at one has exactly one root since the last, which refine
 * brackets and narrows; one whose sign has not has none there.  No root is
 * sampled over: every one is found. */
static lti_status break_search(const lti_piece *p, const lti_fn *f, const int *sign, size_t n, double t_lo,
                               double t_hi, double t_abs, const basis_at *blo, int *which, double *t_out,
                               basis_at *out)
{
    const lti_mode *m = p->m;
    double g1[64], g2[64], z[64], raw[64], t = t_lo;
    double half_period = m->gam > 0 ? 3.14159265358979323846 / m->gam : HUGE_VAL;
    basis_at cur = *blo, nxt;
    *which = -1;
    *t_out = t_hi;
    for (size_t j = 0; j < n; j++) {
        z[j] = HUGE_VAL;
        if (!sign[j])
            continue;
        /* the pair part of f' (lti_fn_deriv) */
        const double *k = f[j].k;
        if (m->eig) {
            g1[j] = m->lam1 * k[1];
            g2[j] = m->lam2 * k[2];
        } else {
            g1[j] = m->alpha * k[1] + k[2];
            g2[j] = m->gam2 * k[1] + m->alpha * k[2];
        }
        raw[j] = break_raw(m, g1[j], g2[j], j);
        z[j] = break_next(m, raw[j], t);
    }
    for (long it = 0; it < 1000000; it++) {
        double tn = t_hi;
        for (size_t j = 0; j < n; j++)
            if (z[j] < tn)
                tn = z[j];
        if (!(tn > t)) {
            if (tn == t && t == t_hi) {
                *out = cur;
                return LTI_OK;
            }
            return LTI_NO_PROGRESS;
        }
        lti_phi(m, tn, nxt.phi, nxt.dphi);
        double tb = tn;
        int best = crossed_at(p, f, sign, n, t, tn, &cur, &nxt, t_abs, &tb, out);
        if (best >= 0) {
            *which = best;
            *t_out = tb;
            return LTI_OK;
        }
        if (tn >= t_hi) {
            *out = nxt;
            return LTI_OK;
        }
        /* the passed zeros' successors: a complex pair's are pi / beta
         * apart (no inverse tangent again) */
        for (size_t j = 0; j < n; j++)
            if (sign[j] && z[j] <= tn) {
                if (!m->eig && m->gam2 < 0)
                    while (z[j] <= tn)
                        z[j] += half_period;
                else
                    z[j] = break_next(m, raw[j], tn);
            }
        t = tn;
        cur = nxt;
    }
    return LTI_NO_PROGRESS;
}

/* The search from t_lo (BLO: the basis there) to t_hi; *OUT: the basis at
 * *t_out.  While a watched function's E term (the mode's separate real
 * eigenvalue) is on, by steps (step_search); from where e^{mu t} has
 * underflowed to 0 (mu t < -745, exp_u; e^{mu t} - 1 is then -1 exactly),
 * or from t_lo when no function has one, by the pair's structure
 * (break_search). */
static lti_status first_root(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                             double t_lo, double t_hi, double t_abs, const basis_at *blo, int *which,
                             double *t_out, basis_at *out)
{
    const lti_mode *m = p->m;
    double t_u = t_lo;
    if (m->has_mu)
        for (size_t j = 0; j < n; j++)
            if (sign[j] && f[j].k[0] != 0.0) {
                t_u = fmax(t_lo, 746.0 / -m->mu);
                break;
            }
    if (!(t_hi > t_lo))
        return step_search(p, f, sign, n, t_lo, t_hi, t_abs, blo, which, t_out, out);
    if (t_u >= t_hi)
        return step_search(p, f, sign, n, t_lo, t_hi, t_abs, blo, which, t_out, out);
    if (t_u > t_lo) {
        basis_at bu;
        lti_status st = step_search(p, f, sign, n, t_lo, t_u, t_abs, blo, which, t_out, &bu);
        if (st != LTI_OK || *which >= 0) {
            *out = bu;
            return st;
        }
        return break_search(p, f, sign, n, t_u, t_hi, t_abs, &bu, which, t_out, out);
    }
    return break_search(p, f, sign, n, t_lo, t_hi, t_abs, blo, which, t_out, out);
}

/* The search proper (first_root) needs each function strictly on its side
 * at t_lo.  A function on the other side by rounding (its value within
 * the noise of the closed form's constant term) that moves to its side is
 * watched until it gets there; one that moves across crosses at t_lo. */
lti_status lti_first_root(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                          double t_lo, double t_hi, double t_abs, int *which, double *t_out)
{
    return lti_first_root_phi(p, f, sign, n, t_lo, t_hi, t_abs, NULL, NULL, which, t_out, NULL, NULL);
}

lti_status lti_first_root_phi(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                              double t_lo, double t_hi, double t_abs, const double *phi_lo,
                              const double *dphi_lo, int *which, double *t_out, double *phi_t, double *dphi_t)
{
    int s[64], armed[64];
    basis_at at, root;
    if (n > 64)
        return LTI_BADARG;
    *which = -1;
    *t_out = t_hi;
    if (phi_lo && dphi_lo) {
        memcpy(at.phi, phi_lo, sizeof at.phi);
        memcpy(at.dphi, dphi_lo, sizeof at.dphi);
    } else {
        lti_phi(p->m, t_lo, at.phi, at.dphi);
    }
    const double *phi = at.phi, *dphi = at.dphi;
    for (size_t j = 0; j < n; j++) {
        s[j] = sign[j];
        armed[j] = 1;
        if (!sign[j])
            continue; /* not watched: F[j] may be unset */
        double G = sign[j] * lti_fn_eval(&f[j], phi);
        if (G > 0)
            continue;
        double D = sign[j] * (f[j].k[0] * dphi[0] + f[j].k[1] * dphi[1] + f[j].k[2] * dphi[2]);
        if (D > 0 && G == 0)
            continue; /* at zero, moving to its side: on it at once */
        if (D > 0) {
            armed[j] = 0;
            s[j] = -sign[j];
        } else {
            *which = (int)j;
            *t_out = t_lo;
            root = at;
            goto found;
        }
    }
    for (;;) {
        int w;
        double t;
        lti_status st = first_root(p, f, s, n, t_lo, t_hi, t_abs, &at, &w, &t, &root);
        if (st != LTI_OK)
            return st;
        if (w < 0 || armed[w]) {
            *which = w;
            *t_out = t;
            goto found;
        }
        armed[w] = 1;
        s[w] = sign[w];
        t_lo = t;
        at = root;
    }
found:
    if (phi_t)
        memcpy(phi_t, root.phi, sizeof root.phi);
    if (dphi_t)
        memcpy(dphi_t, root.dphi, sizeof root.dphi);
    return LTI_OK;
}

int lti_sign_after(const lti_piece *p, const lti_fn *f, double t, int at_zero)
{
    double phi[LTI_NPHI];
    lti_phi(p->m, t, phi, NULL);
    double g = lti_fn_eval(f, phi);
    if (!at_zero && g != 0.0)
        return g > 0 ? 1 : -1;
    lti_fn d1 = lti_fn_deriv(p, f);
    double v = lti_fn_eval(&d1, phi);
    if (v == 0.0) {
        lti_fn d2 = lti_fn_deriv(p, &d1);
        v = lti_fn_eval(&d2, phi);
    }
    if (v == 0.0)
        v = g;
    return v > 0 ? 1 : v < 0 ? -1 : 0;
}

/* (e^z - 1) / z for complex z = x + i y, as (re, im). */
static void cphi1(double x, double y, double h, double *re, double *im)
{
    /* e^{z h} - 1 = expm1(x h) cos(y h) - 2 sin^2(y h / 2) + i e^{x h} sin(y h) */
    double sh = sin(0.5 * y * h);
    double nr = expm1(x * h) * cos(y * h) - 2.0 * sh * sh, ni = exp(x * h) * sin(y * h);
    double d = x * x + y * y;
    *re = (nr * x + ni * y) / d;
    *im = (ni * x - nr * y) / d;
}

/* Gauss-Legendre on [-1, 1], 3, 5 and 8 points (nodes +-x, weights w;
 * Abramowitz and Stegun, Table 25.4).  The error of n points on a piece
 * over which the basis changes by rho h (rho its fastest rate) is about
 * (rho h)^2n / (2n)!: below 1e-16 relative for 3 points at rho h <= 0.01,
 * 5 at <= 0.1 and 8 at <= 0.5, where the closed forms below would cancel
 * (a short piece: a - 1 ~ h). */
static const double GL3_X[2] = { 0.0, 0.77459666924148337704 };
static const double GL3_W[2] = { 0.88888888888888888889, 0.55555555555555555556 };
static const double GL5_X[3] = { 0.0, 0.53846931010568309104, 0.90617984593866399280 };
static const double GL5_W[3] = { 0.56888888888888888889, 0.47862867049936646804, 0.23692688505618908751 };
static const double GL8_X[4] = { 0.18343464249564980494, 0.52553240991632898582, 0.79666647741362673959,
                                 0.96028985649753623168 };
static const double GL8_W[4] = { 0.36268378337836198297, 0.31370664587788728734, 0.22238103445337447054,
                                 0.10122853629037625915 };

static void gl_add(const lti_mode *m, double h, double x, double w, double G[3][3], double I[3])
{
    double phi[3];
    basis(m, 0.5 * h * (1.0 + x), phi);
    w *= 0.5 * h;
    for (int i = 0; i < 3; i++) {
        I[i] += w * phi[i];
        for (int j = 0; j < 3; j++)
            G[i][j] += w * phi[i] * phi[j];
    }
}

/* int phi phi^T and int phi over [0, h] by Gauss-Legendre, RH = rho h */
static void gram_gl(const lti_mode *m, double h, double rh, double G[3][3], double I[3])
{
    memset(G, 0, 9 * sizeof G[0][0]);
    memset(I, 0, 3 * sizeof I[0]);
    const double *X = rh <= 0.01 ? GL3_X : rh <= 0.1 ? GL5_X : GL8_X;
    const double *W = rh <= 0.01 ? GL3_W : rh <= 0.1 ? GL5_W : GL8_W;
    int k = rh <= 0.01 ? 2 : rh <= 0.1 ? 3 : 4;
    for (int q = 0; q < k; q++) {
        if (X[q] == 0.0) {
            gl_add(m, h, 0.0, W[q], G, I);
        } else {
            gl_add(m, h, -X[q], W[q], G, I);
            gl_add(m, h, X[q], W[q], G, I);
        }
    }
}

void lti_gram(const lti_mode *m, double h, lti_ints *g)
{
    lti_gram_phi(m, h, NULL, g);
}

void lti_gram_phi(const lti_mode *m, double h, const double phi_h[LTI_NPHI], lti_ints *g)
{
    double inc[LTI_NPHI], (*G)[3] = g->G, *I = g->I;
    memset(g, 0, sizeof *g);
    if (m->eig) {
        /* int e^{(l_i + l_j) t} = expm1((l_i + l_j) h) / (l_i + l_j) */
        double l[3] = { m->mu, m->lam1, m->lam2 };
        int k0 = m->has_mu ? 0 : 1;
        for (int i = k0; i < 3; i++) {
            I[i] = expm1(l[i] * h) / l[i];
            for (int j = k0; j < 3; j++)
                G[i][j] = expm1((l[i] + l[j]) * h) / (l[i] + l[j]);
        }
        return;
    }
    double al = m->alpha, g2 = m->gam2, de = m->delta;
    double rp = (fabs(al) + sqrt(fabs(g2))) * h, rm = m->has_mu ? fabs(m->mu) * h : 0.0;
    int gl_pair = rp <= 0.5, gl_mu = rm <= 0.5;
    if (gl_pair && gl_mu) {
        gram_gl(m, h, fmax(rp, rm), G, I);
        if (!m->has_mu) {
            I[0] = G[0][0] = G[0][1] = G[0][2] = G[1][0] = G[2][0] = 0.0;
        }
        return;
    }
    if (phi_h)
        memcpy(inc, phi_h, sizeof inc);
    else
        lti_phi(m, h, inc, NULL);
    double ah1 = inc[1], ah = 1.0 + ah1, bh = inc[2];
    if (gl_pair) {
        double Gq[3][3], Iq[3];
        gram_gl(m, h, rp, Gq, Iq);
        for (int i = 1; i < 3; i++) {
            I[i] = Iq[i];
            for (int j = 1; j < 3; j++)
                G[i][j] = Gq[i][j];
        }
    } else {
        /* int (a, b) = N^-1 (z(h) - z(0)), N^-1 = [[al, -g2], [-1, al]] / delta */
        I[1] = (al * ah1 - g2 * bh) / de;
        I[2] = (-ah1 + al * bh) / de;
        if (m->gam2 < 0 && m->gam > fabs(al)) {
            /* a lightly damped pair: a^2 = e^{2 al t} (1 + cos 2 beta t) / 2 and so on */
            double beta = m->gam, I0 = expm1(2.0 * al * h) / (2.0 * al), cr, ci;
            cphi1(2.0 * al, 2.0 * beta, h, &cr, &ci);
            G[1][1] = 0.5 * (I0 + cr);
            G[1][2] = ci / (2.0 * beta);
            G[2][2] = (I0 - cr) / (2.0 * beta * beta);
        } else {
            /* the Lyapunov equation N G + G N^T = z z^T |_0^h */
            double r1 = 0.5 * ah1 * (ah + 1.0), r2 = ah * bh, r3 = 0.5 * bh * bh;
            double g12 = (al * r2 - r1 - g2 * r3) / (2.0 * de);
            G[1][2] = g12;
            G[1][1] = (r1 - g2 * g12) / al;
            G[2][2] = (r3 - g12) / al;
        }
        G[2][1] = G[1][2];
    }
    if (m->has_mu) {
        double mu = m->mu, E = 1.0 + inc[0];
        I[0] = expm1(mu * h) / mu;
        G[0][0] = expm1(2.0 * mu * h) / (2.0 * mu);
        /* int E (a, b) = (N + mu I)^-1 (E z)|_0^h */
        double s = al + mu, dt = s * s - g2, ra = inc[0] + E * ah1, rb = E * bh;
        G[0][1] = G[1][0] = (s * ra - g2 * rb) / dt;
        G[0][2] = G[2][0] = (-ra + s * rb) / dt;
    }
}

void lti_quad_prepare(const lti_mode *m, const double *Q, const double *l, double c0, double *L, double *ceq)
{
    int n = m->n;
    double c = c0;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += Q[i * n + j] * m->x_eq[j];
        c += m->x_eq[i] * (s + l[i]);
        L[i] = 2.0 * s + l[i];
    }
    *ceq = c;
}

void lti_moments_of(const lti_piece *p, const lti_ints *g, lti_moments *mo)
{
    const lti_mode *m = p->m;
    int n = m->n, k0 = m->has_mu ? 0 : 1;
    double GW[3][LTI_MAX];
    for (int k = k0; k < 3; k++)
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int l = k0; l < 3; l++)
                s += g->G[k][l] * p->w[l][j];
            GW[k][j] = s;
        }
    for (int i = 0; i < n; i++) {
        double s1 = 0.0;
        for (int k = k0; k < 3; k++)
            s1 += p->w[k][i] * g->I[k];
        mo->m1[i] = s1;
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int k = k0; k < 3; k++)
                s += p->w[k][i] * GW[k][j];
            mo->m2[i][j] = s;
        }
    }
}

double lti_quad_moments(int n, const lti_moments *mo, const double *Q, const double *L, double ceq, double h)
{
    double tot = ceq * h;
    for (int i = 0; i < n; i++) {
        double s = L[i] * mo->m1[i];
        for (int j = 0; j < n; j++)
            s += Q[i * n + j] * mo->m2[i][j];
        tot += s;
    }
    return tot;
}

double lti_quad_integral(const lti_piece *p, const double *Q, const double *l, double c0, double h,
                         const lti_ints *g)
{
    double L[LTI_MAX], ceq;
    lti_moments mo;
    lti_quad_prepare(p->m, Q, l, c0, L, &ceq);
    lti_moments_of(p, g, &mo);
    return lti_quad_moments(p->m->n, &mo, Q, L, ceq, h);
}
