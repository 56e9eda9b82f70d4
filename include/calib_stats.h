/* SPDX-License-Identifier: MIT */
/* calib_stats: the calibration fit's small dense linear algebra (n <=
 * CALIB_STATS_MAX: Gaussian elimination, the normal equations J^T J and
 * J^T w, Jacobi's eigenvalues) and its statistics at the fit: the
 * condition number of the column-normalised Jacobian, the covariance
 * (J^T J)^-1 (scaled by the residuals when the measurements give no
 * sigma), the keys' one-sigma uncertainties, their correlations and
 * whether the data identify the keys (calibrate.h gives the formulas).
 * It knows no design and runs nothing; every function is reentrant. */
#ifndef DEPLOYSIM_CALIB_STATS_H
#define DEPLOYSIM_CALIB_STATS_H

#include <stddef.h>

#define CALIB_STATS_MAX 4         /* the largest n: CALIB_MAX_KEYS            */

/* Solve A x = b (n x n, row-major, copied) by Gaussian elimination with
 * partial pivoting; returns -1 when A is singular. */
int calib_stats_solve(size_t n, const double *A, const double *b, double *x);

/* The normal equations of the m x p Jacobian J (row-major) and the
 * weighted residuals W:  A = J^T J  (p x p, row-major) and  g = J^T w
 * (the cost's gradient).  Either of A and G may be NULL (not wanted; W
 * too when G is). */
void calib_stats_normal(size_t m, size_t p, const double *J, const double *w, double *A, double *g);

/* What the statistics are computed from: the fit's Jacobian and cost. */
typedef struct calib_stats_in {
    size_t m, p;                  /* measurements, keys (p <= CALIB_STATS_MAX) */
    const double *J;              /* m x p, row-major: dw_i/du_k at the fit   */
    double cost;                  /* 1/2 sum w_i^2 at the fit                 */
    const double *s;              /* p: the keys' scales, x_k = s_k u_k        */
    const int *held;              /* p: held at a bound (then no sigma)       */
    unsigned no_deriv;            /* bit k: key k has no derivative at the fit */
    int all_sigma;                /* every measurement gives its sigma        */
    double corr_max;              /* |rho| above: the keys trade off          */
    const char *names[CALIB_STATS_MAX]; /* p: the keys' names, "group.name"  */
} calib_stats_in;

/* The statistics (calib_result's fields of the same names). */
typedef struct calib_stats {
    double sigma[CALIB_STATS_MAX]; /* one sigma, SI; NaN where there is none  */
    int identifiable;              /* the data identify every key             */
    double condition;              /* of the column-normalised J; inf if singular */
    double max_corr;               /* largest |rho_ij|, 0 for one key         */
    char why[320];                 /* why not identifiable, or ""             */
    char sigma_why[360];           /* why there is no uncertainty, or ""      */
} calib_stats;

/* The statistics at the fit IN describes, into OUT. */
void calib_stats_at_fit(const calib_stats_in *in, calib_stats *out);

#endif
