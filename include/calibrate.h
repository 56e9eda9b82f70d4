/* SPDX-License-Identifier: MIT */
/* calibrate: fit one or a few numeric design keys to test data (deployment
 * times, latch speeds, a measured trajectory theta(t)) by bounded nonlinear
 * least squares on model runs, with the fit's uncertainty and whether the
 * data identify the keys at all.
 *
 * Residuals are made dimensionless so that times, speeds and angles can be
 * fitted together:  a measurement that gives its uncertainty sigma_i
 * ("deploy_time=10s+-0.2s") is weighted by it, scale_i = sigma_i; one that
 * does not, relative to the measured value (an angle relative to the travel,
 * latch - start angle):
 *   w_i = (model_i - measured_i) / scale_i,   cost = 1/2 sum w_i^2.
 * The keys are moved in scaled variables u_k = x_k / s_k (s_k the start
 * value), bounded to each key's valid range in the settings table
 * (projected Levenberg-Marquardt with an active set: a key at a bound whose
 * gradient points out of the range is held there).  The Jacobian is by
 * central differences on runs at tightened solver tolerances (rtol 1e-10),
 * step 1e-4 of the value.  Next to the latching cliff (a slightly slower
 * panel no longer latches; just before it the deployment time rises like
 * a square root) a side whose runs do not latch is no derivative: the step
 * shrinks by 8 until both sides latch and once more (at most 1/8 of the
 * distance to the cliff), else the difference on the side that latches;
 * and a trial step whose runs do not latch is halved along its direction,
 * so the search never steps over the cliff.  With one key, when the fit
 * from the design's value is in doubt (none, the iteration limit, a missed
 * measurement, or a least-squares fit that met the cliff), the roots of
 * each deployment time or latch speed along the key found by --solve's
 * refined scan (study_solve) are starts too; the smallest cost wins.
 * Uncertainty (one sigma) from  Cov = (J^T J)^-1  when every measurement
 * gives its sigma, else  Cov = s^2 (J^T J)^-1,  s^2 = 2 cost / (m - p)
 * (undefined when there are no more measurements than keys: m = p); none
 * for a key held at a bound or when J^T J is singular (calib_result says
 * which).  A fit held at a bound is a result (at_bound) when it is within
 * 3 sigma of every measurement that gives one and within 5 % (of the value;
 * of the travel for an angle) of every other; beyond that the data cannot
 * be reached (DS_ERR_INPUT).  With one key and a missed deployment time
 * or latch speed, that is what --solve's refined scan says as well (it
 * brackets no root: the message gives its reachable range); with more keys
 * it is the fit's own verdict.
 * Identifiability (from the derivatives above, on the latching side): m >=
 * p, every key moves the residuals (a key with no derivative at all -- no
 * run on either side latches -- is not identified, and says so), and no pair's
 * correlation |rho_ij| = |Cov_ij| / sqrt(Cov_ii Cov_jj) exceeds 0.999; the
 * condition number of the column-normalised J is reported with it.
 */
#ifndef DEPLOYSIM_CALIBRATE_H
#define DEPLOYSIM_CALIBRATE_H

#include <stddef.h>
#include "design.h"
#include "diag.h"

#define CALIB_MAX_KEYS 4
#define CALIB_CORR_MAX 0.999      /* above: the keys trade off, not identified */

typedef enum calib_quantity {
    CALIB_DEPLOY_TIME = 0,        /* s, time to the latch                     */
    CALIB_LATCH_SPEED,            /* rad/s at the latch                       */
    CALIB_ANGLE                   /* rad at time t (a trajectory sample)      */
} calib_quantity;

/* "deploy_time", "latch_speed", "theta" */
const char *calib_quantity_name(calib_quantity q);

typedef struct calib_point {
    calib_quantity q;
    double r_ext;                 /* ohm, the run it belongs to               */
    double t;                     /* s, CALIB_ANGLE only                      */
    double value;                 /* measured, SI                             */
    double sigma;                 /* its one-sigma uncertainty, SI; 0: not given */
    char where[96];               /* "--measured 2", "traj.csv:14"            */
} calib_point;

/* Called before each iteration of the fit and after each run of a
 * bracketing scan: RUNS so far, ITERATIONS of the current start; != 0
 * stops the fit (DS_ERR_INTERRUPTED, no result). */
typedef int (*calib_progress_fn)(size_t runs, size_t iterations, void *user);

typedef struct calib_problem {
    settings_id keys[CALIB_MAX_KEYS];
    size_t n_keys;
    const calib_point *pts;
    size_t n_pts;
    calib_progress_fn progress;   /* NULL, or see above                     */
    void *progress_user;
} calib_problem;

typedef struct calib_result {
    double value[CALIB_MAX_KEYS]; /* fitted, SI                               */
    double sigma[CALIB_MAX_KEYS]; /* one sigma, SI; NaN when m = p or at a bound */
    int at_bound[CALIB_MAX_KEYS]; /* held at a bound of the valid range       */
    double *model;                /* n_pts model values at the fit, SI        */
    double *residual;             /* n_pts: model - measured, SI              */
    double rms;                   /* sqrt(mean w_i^2), dimensionless          */
    int identifiable;
    double condition;             /* of the column-normalised J; inf if singular */
    double max_corr;              /* largest |rho_ij|, 0 for one key          */
    char why[320];                /* why not identifiable, or ""              */
    char sigma_why[360];          /* why there is no uncertainty (not at a bound) */
    size_t iterations, runs;
    int converged;                /* 0: stopped at the iteration limit       */
} calib_result;

void calib_result_free(calib_result *r);

/* Fit PB's keys of design D (valid) to PB's points.  OUT receives D with the
 * fitted values (origin "--calibrate").  Returns DS_ERR_INPUT with a message
 * naming the measurement when the data cannot be reached within the keys'
 * valid ranges (the best fit sits at a bound and misses), or when the model
 * cannot produce a measured quantity (the panel does not latch); the
 * solver's errors are DS_ERR_SOLVER, and so is a fit that stopped at the
 * iteration limit short of the data (which shows nothing out of reach). */
ds_status calib_fit(const design *d, const calib_problem *pb, calib_result *res, design *out,
                    diag *e);

/* Every evaluation of the fit runs the model once at each distinct R_ext of
 * the measurements (a run of a trajectory samples it 8192 times), so the
 * fit's time grows with their number: at most CALIB_MAX_REXT, as many as
 * --measured can give and as --calibrate runs after the fit (--rext's 64).
 * The reader (calib_read.h) refuses the sample that brings one more, naming
 * its file and line; calib_fit the point that does. */
#define CALIB_MAX_REXT 64

typedef struct calib_rext_set {
    double v[CALIB_MAX_REXT];     /* ascending                                */
    size_t g[CALIB_MAX_REXT];     /* v[k]'s group: the order of first sight   */
    size_t n;
} calib_rext_set;

/* R's group in S, added as group S->n when new: 0, or -1 when S is full. */
int calib_rext_group(calib_rext_set *s, double r, size_t *g);

/* calib_fit to test data taken in design D's named case CASE_NAME (the
 * ground test of configs/ground-vs-orbit.cfg): the model runs with the
 * case's overrides, and OUT receives D itself -- its own values, cases and
 * tolerances -- with the fitted values, so that its other cases (orbit)
 * predict with them.  DS_ERR_INPUT when D has no such case, or when the case
 * sets a fitted key itself (its value would hide the fitted one). */
ds_status calib_fit_case(const design *d, const char *case_name, const calib_problem *pb,
                         calib_result *res, design *out, diag *e);

#endif
