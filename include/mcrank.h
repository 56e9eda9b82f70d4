/* SPDX-License-Identifier: MIT */
/* mcrank: what matters most, from a Monte Carlo's samples (--monte-carlo
 * and --summarize with --sensitivity): Spearman's rank correlation of each
 * toleranced key with each quantity of the samples and with each
 * requirement's failures (1 where it fails, 0 where it passes), with its
 * sampling uncertainty.
 *
 * rho is Pearson's correlation of the ranks (ties: their average rank), over
 * the samples where the quantity is defined (a panel that does not latch has
 * no deployment time).  Its uncertainty by Fisher's z = atanh(rho), whose
 * standard error for Spearman's rho is sqrt(1.06 / (n - 3)) (Fieller,
 * Hartley and Pearson, Biometrika 44, 1957): se = (1 - rho^2) sqrt(1.06 /
 * (n - 3)) and the 95 % interval tanh(z -+ 1.96 sqrt(1.06 / (n - 3))).  A
 * constant column (a requirement that never fails) has no rho (NaN).
 *
 * Computed from the records and the keys' values in index order alone, so
 * that --monte-carlo and --summarize of its samples files give the same
 * numbers, bit for bit.
 */
#ifndef DEPLOYSIM_MCRANK_H
#define DEPLOYSIM_MCRANK_H

#include <stddef.h>
#include "diag.h"
#include "montecarlo.h"

#define MCRANK_QTY_MAX (6 + RUN_REQ_MAX)

typedef struct mcrank_cell {
    size_t n;                     /* samples where the quantity is defined  */
    double rho, se, lo, hi;       /* NaN: none (fewer than 4, or constant)   */
} mcrank_cell;

typedef struct mcrank {
    size_t nkeys, nq;
    char key[DESIGN_TOL_MAX][80];       /* "spring.stiffness"               */
    char quantity[MCRANK_QTY_MAX][48];  /* "deploy_time_s", "latch_speed_max_fails" */
    mcrank_cell c[MCRANK_QTY_MAX][DESIGN_TOL_MAX];
    size_t order[MCRANK_QTY_MAX][DESIGN_TOL_MAX]; /* keys by |rho|, largest first */
} mcrank;

/* The ranking of N records RECS (index order) whose keys KEYS[0..NKEYS)
 * take VALUES[i * NKEYS + k] in sample i; REQS name the records' failure
 * bits.  The quantities: deploy_time_s, latch_speed_deg_s,
 * latch_kinetic_energy_j, peak_current_a, latch_peak_torque_nm and
 * gear_peak_torque_nm when some sample has them, then each requirement's
 * "NAME_fails". */
ds_status mcrank_compute(const mc_record *recs, const double *values, size_t n, const char (*keys)[80],
                         size_t nkeys, const mc_reqs *reqs, mcrank *out, diag *e);

#endif
