/* SPDX-License-Identifier: MIT */
/* lti: the closed-form solution of a linear time-invariant system
 *
 *   x' = A x + b,   x in R^n, n = 2 or 3, A stable (every eigenvalue in the
 *                   open left half-plane, so A is invertible),
 *
 * between two events: the state at any time, the first root of an affine
 * function of the state (never stepped over), and the integral of a
 * quadratic function of the state, each exact to rounding.  The solver
 * layer under the model, beside ode: it knows nothing about panels.
 *
 * Method.  With x_eq = -A^-1 b and y = x - x_eq, y' = A y.  The spectrum is
 * split into at most one real eigenvalue mu (n = 3: the one farthest from
 * the other two) and a pair alpha +- gamma, the roots of
 * q(s) = s^2 - 2 alpha s + delta, gamma^2 = alpha^2 - delta (< 0: a complex
 * pair).  On the pair's invariant subspace (A - alpha I)^2 = gamma^2 I
 * (Cayley-Hamilton), so there
 *   e^{A t} u = a(t) u + b(t) (A - alpha I) u,
 *   a = e^{alpha t} cosh(gamma t),  b = e^{alpha t} sinh(gamma t) / gamma,
 * entire functions of gamma^2 (cos and sin / beta for a complex pair,
 * t e^{alpha t} at gamma = 0): Putzer's and Lagrange-Sylvester's polynomial
 * form of the exponential (E. J. Putzer, "Avoiding the Jordan canonical form
 * in the discussion of linear systems with constant coefficients", Amer.
 * Math. Monthly 73 (1966) 2-7; C. Moler and C. Van Loan, "Nineteen dubious
 * ways to compute the exponential of a matrix, twenty-five years later",
 * SIAM Review 45 (2003) 3-49, section 4).  It is evaluated as sums of
 * exponentials with expm1 (b = e^{l1 t} (1 - e^{-2 gamma t}) / (2 gamma)),
 * so it stays exact to rounding through a repeated root (critical damping)
 * and needs no eigenvectors.  (Real roots far apart, gamma >= |alpha| / 2,
 * use the eigenvector form e^{lam1 t}, e^{lam2 t} instead, where a and b
 * would cancel.)  The real eigenvalue's part comes from its
 * spectral projector q(A) / q(mu), which needs mu well apart from the pair
 * (|q(mu)| >= 1e-4 (mu^2 + |delta|)); the full model's fast
 * electrical pole is.  So
 *
 *   y(t) = E(t) v + a(t) u + b(t) u',  phi = (E, a, b),  E = e^{mu t},
 *   v = q(A) y0 / q(mu),  u = y0 - v,  u' = (A - alpha I) u,
 *   x(t) = x0 + (phi(t) - phi(0)) . (v, u, u')
 *
 * (the increments phi(t) - phi(0) by expm1, so that x(t) - x0 carries the
 * rounding of the motion, not of x_eq), and every affine function of x is
 * k0 + k . (phi(t) - phi(0)).
 *
 * Roots.  phi' = (mu E, alpha a + gamma^2 b, a + alpha b), and for s >= 0
 * |E(t+s)| <= E(t), |a(t+s)| <= Kc |a| + Kg |b|, |b(t+s)| <= Ks |a| + Kc |b|
 * (sup over s >= 0 of the pair's propagator's entries, from alpha, gamma).
 * That bounds |g''| by M on [t, oo), so g keeps its sign while
 * |g(t)| + sign(g) g'(t) s - M s^2 / 2 > 0: the search steps by that bound
 * (a root cannot lie inside a step), then brackets and refines the root by
 * safeguarded Newton to 1e-14 relative in time.
 *
 * Integrals.  int phi phi^T over [0, h]: the E terms by expm1, the pair's
 * by the Lyapunov equation N G + G N^T = z z^T |_0^h of its coordinates
 * z = (a, b), z' = N z, N = [[alpha, gamma^2], [1, alpha]] (a damped pair),
 * or by complex exponentials (a lightly damped one, beta > |alpha|), the
 * mixed ones by (N + mu I)^-1 (E z)|_0^h. */
#ifndef DEPLOYSIM_LTI_H
#define DEPLOYSIM_LTI_H

#include <math.h>
#include <stddef.h>

#define LTI_MAX 3
#define LTI_NPHI 6 /* lti_phi's values: phi(t) - phi(0), then phi(t) */

typedef enum lti_status {
    LTI_OK = 0,
    LTI_UNSTABLE,     /* an eigenvalue is not in the open left half-plane    */
    LTI_CLOSE_ROOTS,  /* n = 3 and no eigenvalue is well apart from the rest */
    LTI_BADARG,
    LTI_NO_PROGRESS   /* the root search stalled (an iteration limit)        */
} lti_status;

const char *lti_status_text(lti_status s);

/* One mode: A and b, and what follows from them alone. */
typedef struct lti_mode {
    int n;
    double A[LTI_MAX][LTI_MAX], b[LTI_MAX];
    double x_eq[LTI_MAX];     /* -A^-1 b                                     */
    int has_mu;               /* n = 3: the separate real eigenvalue          */
    double mu;                /* it (0 when !has_mu)                          */
    double alpha, delta, gam2;/* the pair: q(s) = s^2 - 2 alpha s + delta     */
    double lam1, lam2, gam;   /* gam2 > 0: the real roots (lam1 = delta/lam2
                                 the slow one, lam2 = alpha - gam); gam2 < 0:
                                 gam = beta, the imaginary part              */
    double qmu;               /* q(mu)                                        */
    int eig;                  /* real roots far apart (gamma >= |alpha| / 2):
                                 phi = (E, e^{lam1 t}, e^{lam2 t}) and the
                                 eigenvector basis instead of (a, b)         */
    int decoupled;            /* n = 3, the third state fast: Kokotovic's
                                 decoupling (lti.c) instead of q(A)/q(mu)    */
    double s[2], p[2];        /* its slow subspace x_3 = s x_m, fast p       */
    double As[2][2];          /* and the slow 2 x 2 system                    */
    double t_floor;           /* the root search's least step: 1e-15 of the
                                 fastest time constant                        */
    double Kc, Ks, Kg;        /* sup over s >= 0 of e^{alpha s} |cosh|,
                                 |sinh / gamma| and |gamma^2 sinh / gamma|    */
    int have_phi0;            /* phi0, dphi0 set (lti_mode_init's last act)   */
    double phi0[LTI_NPHI], dphi0[3]; /* lti_phi at t = +0, every piece's start
                                 (lti_phi returns them, the same values)     */
} lti_mode;

/* A piece: a mode started from x0 at local time 0. */
typedef struct lti_piece {
    const lti_mode *m;
    double x0[LTI_MAX];       /* the state at the start                       */
    double w[3][LTI_MAX];     /* the basis vectors v, u, u' (v = 0 if !has_mu) */
} lti_piece;

/* An affine function of the state in the piece's terms, in two forms:
 * k0 + k . (phi(t) - phi(0)), k0 its value at the start, and
 * ka + k . phi(t), ka = c . x_eq + d; n0, na the size of the terms that
 * made k0 and ka.  lti_fn_eval takes the form whose terms are smaller:
 * relative to the start while near it (for a stiff contact's k (th -
 * th_latch), c . x_eq alone would carry eps k th_latch), relative to the
 * equilibrium once decayed to it (so that a speed decaying to 0 gets
 * there, not to the rounding of its start value). */
typedef struct lti_fn {
    double k0, n0, ka, na, k[3];
} lti_fn;

/* Set up mode M from A (n x n, row-major) and B.  LTI_UNSTABLE or
 * LTI_CLOSE_ROOTS when the closed form does not apply. */
lti_status lti_mode_init(lti_mode *m, int n, const double *A, const double *b);

/* Start a piece of M at state X0. */
void lti_piece_init(lti_piece *p, const lti_mode *m, const double *x0);

/* PHI[0..2] = phi(t) - phi(0) (the increments, each computed without
 * cancellation), PHI[3..5] = phi(t); when DPHI is not NULL, phi'(t). */
void lti_phi(const lti_mode *m, double t, double phi[LTI_NPHI], double dphi[3]);

/* The state x(t) and, when DX is not NULL, x'(t). */
void lti_state(const lti_piece *p, double t, double *x, double *dx);

/* The same from lti_phi's values at t (PHI; DPHI, needed only for DX). */
void lti_state_phi(const lti_piece *p, const double phi[LTI_NPHI], const double dphi[3], double *x, double *dx);

/* The function c . x + d of the piece, G0 its value at the start (the
 * caller's own evaluation); and its time derivative.  lti_fn_eval takes
 * lti_phi's values. */
lti_fn lti_fn_affine(const lti_piece *p, const double *c, double d, double g0);

/* The same with the mode's part given: KA = c . x_eq + d and NA = |d| +
 * sum |c_i x_eq_i| (lti_fn_eq, once for the mode and every piece of it;
 * the same bits as lti_fn_affine's). */
void lti_fn_eq(const lti_mode *m, const double *c, double d, double *ka, double *na);
lti_fn lti_fn_affine_eq(const lti_piece *p, const double *c, double ka, double na, double g0);
lti_fn lti_fn_deriv(const lti_piece *p, const lti_fn *f);
/* F scaled by a power of 2 (exactly) so that its largest term is near 1,
 * when it is far from it (beyond 2^+-64): a function only searched for
 * its roots and signs, whose tiny terms would otherwise round in the
 * subnormal range. */
void lti_fn_normalize(lti_fn *f);
/* lti_fn_eval: F's value from lti_phi's values (inline: the root search
 * calls it at every point it visits). */
static inline double lti_fn_eval(const lti_fn *f, const double phi[LTI_NPHI])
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

/* PHI[3..5] of lti_phi alone: phi(t), without the increments (the same
 * values). */
void lti_basis(const lti_mode *m, double t, double out[3]);

/* A bound on |f(t)| over every t >= 0 (the piece's whole future), from its
 * equilibrium form ka + k . phi(t): |ka| plus each term's supremum (E <= 1;
 * the pair's coordinates by Kc and Ks, or a complex pair's by its
 * amplitude sqrt(k1^2 + (k2 / beta)^2) where smaller, eigenvector terms by
 * 1).  Exact arithmetic's
 * bound: a caller adds the rounding of f's own evaluation. */
double lti_fn_bound(const lti_piece *p, const lti_fn *f);

#endif
