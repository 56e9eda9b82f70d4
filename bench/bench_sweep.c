/* SPDX-License-Identifier: MIT */
/* bench_sweep: what a sweep row and a solve cost, against GSL's rkf45 in
 * the same run.
 *
 * The problem: the default design (configs/default.cfg), reduced model,
 * rtol 1e-6, atol 1e-9, R_ext from 0 to 99.9 ohm in 0.1 ohm steps (1000
 * values).  Measured, in microseconds:
 *
 *   - GSL rkf45: one whole in-process solve to the latch per R_ext
 *     (gsl_odeiv2_evolve_apply on the plain right-hand side, the latch
 *     located by cubic Hermite on the last step), the mean over the 1000;
 *   - deploysim's batch mode, in process (batch_main with the options a user
 *     types, results into /dev/null), per format: the marginal cost of one
 *     more R_ext value, (T(2000 values) - T(1000 values)) / 1000, which
 *     leaves out loading the design; and the same without any output
 *     (study_sweep alone);
 *   - a 1000-point R_ext sweep (study_sweep, no output), whole;
 *   - a solve (study_solve, deploy_time = 10 s over 0 .. 10 kohm, 200-point
 *     scan + Brent), whole, and its number of model runs.
 *
 * Each time is the median of REPEATS repetitions.  The ratio is each
 * per-run cost over GSL rkf45's solve; the target (issue 7) is <= 1.5.
 *
 *   usage: bench_sweep [DESIGN.cfg]     (default ../configs/default.cfg)
 */
#define _POSIX_C_SOURCE 200809L
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench_batch.h"
#include "gsl_peer.h"
#include "model.h"
#include "study.h"
#include "bench_time.h"
#include "design_read.h"

#define RTOL 1e-6
#define ATOL 1e-9
#define NPTS 1000
#define REPEATS 7

#define now_s bench_cpu_s
#define median bench_median

/* ---- deploysim's batch mode in process -------------------------------- */
static double batch_time(const char *dpath, const char *format, int npts)
{
    char range[64];
    snprintf(range, sizeof range, "0:%.1f:0.1", (npts - 1) * 0.1);
    char *argv[] = { "deploysim", "--batch", (char *)dpath, "--rext", range, "--format", (char *)format,
                     "--set", "simulation.rtol=1e-6", "--set", "simulation.atol=1e-9",
                     "--set", "simulation.model=reduced", NULL };
    int argc = (int)(sizeof argv / sizeof argv[0]) - 1;
    return bench_batch(argc, argv, now_s, 1u, "bench_sweep");
}

static int count_point(const study_point *pt, void *user)
{
    (void)pt;
    (*(size_t *)user)++;
    return 0;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "../configs/default.cfg";
    design d;
    diag e = { "" };
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK ||
        design_set_text(&d, S_SIM_RTOL, "1e-6", "bench", &e) != DS_OK ||
        design_set_text(&d, S_SIM_ATOL, "1e-9", "bench", &e) != DS_OK ||
        design_set_text(&d, S_SIM_MODEL, "reduced", "bench", &e) != DS_OK ||
        design_validate(&d, &e) != DS_OK) {
        fprintf(stderr, "bench_sweep: %s\n", e.msg);
        return 2;
    }
    gsl_set_error_handler_off();
    printf("bench_sweep: %s, reduced model, rtol %g, atol %g, R_ext 0 .. %.1f ohm (%d values), "
           "median of %d\n", path, RTOL, ATOL, (NPTS - 1) * 0.1, NPTS, REPEATS);

    /* GSL rkf45 per solve, over the same R_ext values */
    model_params p[NPTS];
    for (int k = 0; k < NPTS; k++)
        if (model_params_from_design(&d, k * 0.1, MODEL_REDUCED, &p[k], &e) != DS_OK) {
            fprintf(stderr, "bench_sweep: %s\n", e.msg);
            return 2;
        }
    gsl_odeiv2_system sys = { peer_rhs, NULL, 2, &p[0] };
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_standard_new(&sys, gsl_odeiv2_step_rkf45, 1e-3, ATOL,
                                                                  RTOL, 1.0, 0.0);
    double reps[REPEATS], check = 0;
    for (int r = 0; r < REPEATS; r++) {
        double t0 = now_s();
        for (int k = 0; k < NPTS; k++) {
            sys.params = &p[k];
            check += peer_solve(drv, &sys, &p[k]);
        }
        reps[r] = (now_s() - t0) / NPTS * 1e6;
    }
    gsl_odeiv2_driver_free(drv);
    double gsl_us = median(reps, REPEATS);
    /* and deploysim's model_run alone on the same values */
    for (int r = 0; r < REPEATS; r++) {
        double t0 = now_s();
        for (int k = 0; k < NPTS; k++) {
            model_result res;
            model_run(&p[k], &res, 0.0, NULL, NULL, &e);
            check += res.deploy_time;
        }
        reps[r] = (now_s() - t0) / NPTS * 1e6;
    }
    double run_us = median(reps, REPEATS);
    if (!isfinite(check)) {
        fprintf(stderr, "bench_sweep: a run did not latch\n");
        return 2;
    }
    printf("\n%-40s %10s %8s\n", "per run", "us", "x rkf45");
    printf("%-40s %10.2f %8.2f\n", "GSL rkf45 solve (peer)", gsl_us, 1.0);
    printf("%-40s %10.2f %8.2f\n", "deploysim model_run", run_us, run_us / gsl_us);

    /* the study layer's sweep, no output */
    study_range rr;
    char err[256];
    if (study_range_parse("0:99.9:0.1", DIM_RESISTANCE, &rr, err, sizeof err) != 0)
        return 2;
    study_axis ax = { S_CIRCUIT_REXT, &rr };
    for (int r = 0; r < REPEATS; r++) {
        size_t n = 0;
        double t0 = now_s();
        study_sweep(&d, &ax, 1, NULL, count_point, &n, &e);
        reps[r] = (now_s() - t0) * 1e6;
    }
    double sweep_us = median(reps, REPEATS);
    printf("%-40s %10.2f %8.2f\n", "study_sweep row, no output", sweep_us / NPTS, sweep_us / NPTS / gsl_us);

    /* batch mode, marginal per row, each format */
    static const char *const formats[] = { "text", "json", "csv" };
    for (int f = 0; f < 3; f++) {
        for (int r = 0; r < REPEATS; r++) {
            double t1 = batch_time(path, formats[f], NPTS), t2 = batch_time(path, formats[f], 2 * NPTS);
            reps[r] = (t2 - t1) / NPTS * 1e6;
        }
        double us = median(reps, REPEATS);
        char label[64];
        snprintf(label, sizeof label, "batch --format %s, marginal row", formats[f]);
        printf("%-40s %10.2f %8.2f%s\n", label, us, us / gsl_us, us / gsl_us <= 1.5 ? "" : "  (target 1.5)");
    }

    /* whole operations */
    study_search srch;
    study_search_default(&d, S_CIRCUIT_REXT, &srch);
    study_target tg = { RUN_Q_DEPLOY_TIME, 10.0 };
    study_solution *sol = malloc(sizeof *sol);
    for (int r = 0; r < REPEATS; r++) {
        double t0 = now_s();
        study_solve(&d, &tg, &srch, sol, &e);
        reps[r] = (now_s() - t0) * 1e6;
    }
    double solve_us = median(reps, REPEATS);
    printf("\n%-40s %10s\n", "whole", "us");
    printf("%-40s %10.0f\n", "1000-point R_ext sweep (study_sweep)", sweep_us);
    printf("%-40s %10.0f   (%zu runs, %zu root at %.10g ohm)\n", "solve deploy_time=10s (study_solve)",
           solve_us, sol->runs, sol->nroots, sol->nroots ? sol->x[0] : NAN);
    free(sol);
    study_range_free(&rr);
    return 0;
}
