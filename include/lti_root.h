/* SPDX-License-Identifier: MIT */
/* lti_root: the first root of affine functions of a piece's state (lti.h),
 * never stepped over (the method is lti.h's "Roots"): while the fast real
 * eigenvalue's term is on, by steps over which a bound on |f''| forbids a
 * sign change, or over a whole interval where each function's part
 * without that term is monotone and clears the term's bound at both ends;
 * then by the pair's structure, the closed-form zeros of the
 * functions' derivatives between which each is monotone; each root
 * bracketed and refined by safeguarded Newton to 1e-14 relative in time.
 * Reentrant (its memo is per thread): the model's runs call it on many
 * threads at once. */
#ifndef DEPLOYSIM_LTI_ROOT_H
#define DEPLOYSIM_LTI_ROOT_H

#include <stddef.h>
#include "lti.h"

/* The first time t in (t_lo, t_hi] at which one of the N functions F with
 * SIGN[j] = +1 or -1 (the sign they have just after t_lo; 0: not watched)
 * reaches zero or the other sign.  Returns its index in *WHICH (-1: none in
 * the interval) and the time in *T, the far end of a bracket at most
 * 1e-14 (T_ABS + t) wide (T_ABS: the piece's start in absolute time, for
 * the tolerance), so that the sign has changed at *T.  Ties go to the
 * lowest index. */
lti_status lti_root_first(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                          double t_lo, double t_hi, double t_abs, int *which, double *t);

/* The same, given lti_phi's values at t_lo (PHI_LO, DPHI_LO; both NULL:
 * computed here), and returning them at *T in PHI_T, DPHI_T (each may be
 * NULL): a caller that goes on from *T, or evaluates there, need not
 * compute them again.  The same roots, to the bit. */
lti_status lti_root_first_phi(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                              double t_lo, double t_hi, double t_abs, const double *phi_lo,
                              const double *dphi_lo, int *which, double *t, double *phi_t, double *dphi_t);

/* The zeros in (T_LO, T_HI] of g1 p1(t) + g2 p2(t), p1 and p2 the pair's
 * entries of lti_phi's phi(t) (PHI[4], PHI[5]), in closed form: for real
 * roots one at most (e^{(l1 - l2) t} = -g2 / g1, tanh(g t) = -g g1 / g2,
 * or t = -g1 / g2), for a complex pair one every pi / beta, of which Z
 * gets the first two.  Returns how many, in increasing order.  They are a
 * function's stationary points where its E term is 0 (G: the pair part of
 * its derivative).  For a complex pair its values there are
 * f_k = c + (-1)^k C e^{alpha t_k}, c its constant: |f_k| is largest at the
 * first two (the first with C's sign matching c's gives |c| + C e^{alpha
 * t}, which no later one of either sign exceeds), so the function's
 * largest |f| over the interval is at these or at its ends. */
size_t lti_root_pair_zeros(const lti_mode *m, double g1, double g2, double t_lo, double t_hi, double z[2]);

/* The sign of F just after t: its value's, else (or when AT_ZERO: F is
 * known to be 0 at t, its value only rounding) its first or second
 * derivative's; 0 when all vanish. */
int lti_root_sign_after(const lti_piece *p, const lti_fn *f, double t, int at_zero);

#endif
