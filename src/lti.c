/* SPDX-License-Identifier: MIT */
/* lti: closed-form solution of x' = A x + b between events (see
 * include/lti.h for the method and its sources): the mode's spectrum and
 * equilibrium, a piece's basis vectors, the state and affine functions of
 * it.  The root search is lti_root's, the integrals lti_quad's. */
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

/* A real root of the cubic inside the bracket [lo, hi], p(lo) < 0 < p(hi):
 * Newton from the middle, a step that leaves the bracket or is not below
 * half the step before (it does not converge) a bisection instead
 * (Numerical Recipes' rtsafe), so that the bracket closes on a root
 * whatever Newton does.  It ends where the Newton step is at the rounding
 * of s, or the bracket at a few units of it (near a multiple root, where
 * p's sign is rounding's). */
static double cubic_bracketed(double c2, double c1, double c0, double lo, double hi)
{
    double dp, s = 0.5 * (lo + hi), step_old = hi - lo;
    for (int it = 0; it < 2200; it++) {
        double ps = cubic(c2, c1, c0, s, &dp);
        if (ps == 0.0)
            return s;
        if (ps < 0)
            lo = s;
        else
            hi = s;
        if (!(hi - lo > 4.0 * DBL_EPSILON * fmax(fabs(lo), fabs(hi))))
            return s;
        double sn = dp != 0.0 ? s - ps / dp : NAN;
        if (!(sn > lo && sn < hi) || !(fabs(sn - s) <= 0.5 * step_old))
            sn = 0.5 * (lo + hi);
        step_old = fabs(sn - s);
        if (step_old <= 2.0 * DBL_EPSILON * fabs(sn))
            return sn;
        s = sn;
    }
    return s;
}

/* A real root of the cubic: Newton from -c2 (the sum of the roots, near the
 * largest one when one dominates), kept inside a bracket that Fujiwara's
 * bound gives (every root has |s| <= 2 max(|c2|, |c1|^1/2, |c0/2|^1/3)).
 * Where |p| stops falling for three steps, its least value is a root when
 * it is at the rounding of p's terms (64 units of them); it is not where
 * Newton wanders about a complex pair's minimum of |p| (from -c2 near the
 * pair's real part: with L = 0.08 H and no resistor the full model's
 * "root" had |p| = 1.4e3), and cubic_bracketed finishes on the bracket. */
static double cubic_real_root(double c2, double c1, double c0)
{
    double B = 2.0 * fmax(fabs(c2), fmax(sqrt(fabs(c1)), cbrt(fabs(c0) / 2.0))) + 1e-300;
    double lo = -B, hi = B, dp, s = -c2, best = HUGE_VAL, s_best = s;
    if (!(s > lo && s < hi))
        s = 0.0;
    /* Newton inside the bracket; it stops where |p| no longer falls (the
     * rounding floor of p near its root, or a wandering) */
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
    double a = fabs(s_best);
    if (best <= 64.0 * DBL_EPSILON * (((a + fabs(c2)) * a + fabs(c1)) * a + fabs(c0)))
        return s_best;
    return cubic_bracketed(c2, c1, c0, lo, hi);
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
 * full model's fast pole long after its transient).  0 from where e^x
 * would be subnormal (x < -708, e^x < 2.2e-308), not from where it
 * underflows altogether (-745): a subnormal term has lost its relative
 * precision, and a function whose terms were all subnormal rounded to
 * either sign at random, so that the search near a fast pair's underflow
 * found a root every few microseconds for ever (a viscous friction of 1 N m
 * s/rad with no spring); next to a normal term one of 1e-308 adds nothing. */
static double exp_u(double x)
{
    return x < -708.0 ? 0.0 : exp(x);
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
void lti_basis(const lti_mode *m, double t, double out[3])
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


/* A root's place and a value's sign do not depend on the function's
 * scale, and scaling by a power of 2 is exact; but a function whose terms
 * are near the subnormal range (a current of 1e-300 A with a gear
 * efficiency of 1e-300) has no relative precision left there: its value
 * rounds to +-4.9e-324 or 0 at random and the search found a "root" every
 * 2e-14 s for ever.  Scaled so that its largest term is near 1 it is
 * evaluated in full precision.  Functions of ordinary size (terms within
 * 2^-64 .. 2^64 of 1) are left as they are, so their bits do not change. */
void lti_fn_normalize(lti_fn *f)
{
    /* the largest term, by comparisons (this runs for every function of
     * every piece; n0 >= |k0| and na >= |ka| by their definitions) */
    double s = f->n0 > f->na ? f->n0 : f->na;
    for (int k = 0; k < 3; k++) {
        double a = fabs(f->k[k]);
        if (a > s)
            s = a;
    }
    if ((s >= 0x1p-64 && s <= 0x1p64) || !(s > 0.0) || !isfinite(s))
        return;
    int e = ilogb(s);
    f->k0 = ldexp(f->k0, -e);
    f->n0 = ldexp(f->n0, -e);
    f->ka = ldexp(f->ka, -e);
    f->na = ldexp(f->na, -e);
    for (int k = 0; k < 3; k++)
        f->k[k] = ldexp(f->k[k], -e);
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
