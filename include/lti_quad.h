/* SPDX-License-Identifier: MIT */
/* lti_quad: integrals over a piece of x' = A x + b (lti.h's "Integrals"):
 * int phi phi^T and int phi over [0, h] in closed form, and from them the
 * integral of a quadratic function of the state (the energy ledger's
 * terms), exact to rounding.  Reentrant. */
#ifndef DEPLOYSIM_LTI_QUAD_H
#define DEPLOYSIM_LTI_QUAD_H

#include "lti.h"

/* The integrals of phi over [0, h]. */
typedef struct lti_quad_ints {
    double G[3][3];           /* int phi phi^T dt (symmetric)                 */
    double I[3];              /* int phi dt                                   */
} lti_quad_ints;

void lti_quad_gram(const lti_mode *m, double h, lti_quad_ints *g);

/* The same given lti_phi's values at h (PHI_H; NULL: computed here). */
void lti_quad_gram_phi(const lti_mode *m, double h, const double phi_h[LTI_NPHI], lti_quad_ints *g);

/* int_0^h of x^T Q x + l . x + c0 (Q symmetric n x n, row-major), given
 * lti_quad_gram's integrals G over the same [0, h]. */
double lti_quad_integral(const lti_piece *p, const double *Q, const double *l, double c0, double h,
                         const lti_quad_ints *g);

/* The same in three parts, for several integrands over one piece.  With
 * y = x - x_eq = sum_k phi_k w_k the integral is
 *   ceq h + L . int y + sum_ij Q_ij int y_i y_j,
 *   ceq = x_eq^T Q x_eq + l . x_eq + c0,  L = 2 Q x_eq + l:
 * lti_quad_prepare gives the mode's L and ceq for an integrand,
 * lti_quad_moments_of the piece's int y (m1) and int y y^T (m2) from G, and
 * lti_quad_from_moments an integrand's integral from those. */
typedef struct lti_quad_moments {
    double m1[LTI_MAX], m2[LTI_MAX][LTI_MAX];
} lti_quad_moments;

void lti_quad_prepare(const lti_mode *m, const double *Q, const double *l, double c0, double *L, double *ceq);
void lti_quad_moments_of(const lti_piece *p, const lti_quad_ints *g, lti_quad_moments *mo);
double lti_quad_from_moments(int n, const lti_quad_moments *mo, const double *Q, const double *L, double ceq, double h);

#endif
