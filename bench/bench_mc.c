/* SPDX-License-Identifier: MIT */
/* bench_mc: Monte Carlo throughput and the worst-case search, against GSL's
 * rkf45 in the same run.
 *
 * The problem (issue 8): the default design (configs/default.cfg), reduced
 * model, rtol 1e-6, atol 1e-9, R_ext 10 ohm, with the tolerances
 * (spring.stiffness 10 %, panel.inertia 5 %, motor.terminal_resistance 8 %,
 * gearbox.backdrive_efficiency 0.05).  Measured, wall clock (the samples
 * run on threads):
 *
 *   - GSL rkf45: one whole in-process solve to the latch of the nominal
 *     design, the median over REPEATS batches of SOLVES;
 *   - mc_run of SAMPLES samples on 1 and on 2 threads: wall time per
 *     sample, samples per second, and the ratio to the rkf45 solve (the
 *     target: <= 1 on both cores);
 *   - `--batch DESIGN --monte-carlo N --threads 2` through the command line
 *     (cli_parse and batch_main in process, the summary into /dev/null):
 *     the marginal cost of a sample, (T(2N) - T(N)) / N, so that loading
 *     the design is left out, against the same peer (issue 16's target:
 *     <= 1 on 2 threads);
 *   - tol_worst_case with 8 toleranced keys (the four above and
 *     motor.torque_constant 3 %, panel.hinge_friction 20 %, gearbox.ratio
 *     0.5 %, spring.preload_angle 1 deg): 256 corners, whole.
 *
 * The machine may be shared: each time is the median of REPEATS.
 *
 *   usage: bench_mc [DESIGN.cfg] [SAMPLES]   (default ../configs/default.cfg 20000)
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench_batch.h"
#include "gsl_peer.h"
#include "montecarlo.h"
#include "tolerance.h"
#include "bench_time.h"
#include "design_read.h"

#define RTOL 1e-6
#define ATOL 1e-9
#define SOLVES 2000
#define REPEATS 5

#define wall_s bench_wall_s
#define median bench_median

static void set(design *d, const char *a)
{
    diag e = { "" };
    if (design_set_assignment(d, a, &e) != DS_OK) {
        fprintf(stderr, "bench_mc: %s\n", e.msg);
        exit(2);
    }
}

/* `deploysim --batch PATH --monte-carlo N --threads 2` with the bench's
 * model and tolerances, in process: its wall time in s. */
static double batch_mc_time(const char *path, unsigned long n)
{
    char count[32];
    snprintf(count, sizeof count, "%lu", n);
    char *argv[] = { "deploysim", "--batch", (char *)path, "--monte-carlo", count, "--threads", "2",
                     "--rext", "10", "--set", "simulation.rtol=1e-6", "--set", "simulation.atol=1e-9",
                     "--set", "simulation.model=reduced", "--set", "tolerances.spring.stiffness=10 %",
                     "--set", "tolerances.panel.inertia=5 %", "--set", "tolerances.motor.terminal_resistance=8 %",
                     "--set", "tolerances.gearbox.backdrive_efficiency=0.05", NULL };
    int argc = (int)(sizeof argv / sizeof argv[0]) - 1;
    /* exit 1 is a yield below 100 %: a result, not a failure */
    return bench_batch(argc, argv, wall_s, 3u, "bench_mc");
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "../configs/default.cfg";
    unsigned long samples = argc > 2 ? strtoul(argv[2], NULL, 10) : 20000;
    static design d, w8;
    diag e = { "" };
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK) {
        fprintf(stderr, "bench_mc: %s\n", e.msg);
        return 2;
    }
    set(&d, "simulation.rtol=1e-6");
    set(&d, "simulation.atol=1e-9");
    set(&d, "simulation.model=reduced");
    set(&d, "circuit.external_resistance=10 ohm");
    set(&d, "tolerances.spring.stiffness=10 %");
    set(&d, "tolerances.panel.inertia=5 %");
    set(&d, "tolerances.motor.terminal_resistance=8 %");
    set(&d, "tolerances.gearbox.backdrive_efficiency=0.05");
    if (design_validate(&d, &e) != DS_OK) {
        fprintf(stderr, "bench_mc: %s\n", e.msg);
        return 2;
    }
    printf("bench_mc: %s, reduced model, rtol %g, atol %g, R_ext 10 ohm, %zu toleranced keys, median of %d\n",
           path, RTOL, ATOL, d.ntol, REPEATS);

    /* the peer: GSL rkf45, one solve of the nominal design */
    model_params p;
    if (model_params_from_design(&d, 10.0, MODEL_REDUCED, &p, &e) != DS_OK) {
        fprintf(stderr, "bench_mc: %s\n", e.msg);
        return 2;
    }
    gsl_set_error_handler_off();
    gsl_odeiv2_system sys = { peer_rhs, NULL, 2, &p };
    gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_standard_new(&sys, gsl_odeiv2_step_rkf45, 1e-3, ATOL,
                                                                  RTOL, 1.0, 0.0);
    double reps[REPEATS], check = 0;
    for (int r = 0; r < REPEATS; r++) {
        double t0 = wall_s();
        for (int k = 0; k < SOLVES; k++)
            check += peer_solve(drv, &sys, &p);
        reps[r] = (wall_s() - t0) / SOLVES * 1e6;
    }
    gsl_odeiv2_driver_free(drv);
    double gsl_us = median(reps, REPEATS);
    if (!isfinite(check)) {
        fprintf(stderr, "bench_mc: the peer did not latch\n");
        return 2;
    }
    printf("\n%-44s %10s %12s %8s\n", "", "us/run", "runs/s", "x rkf45");
    printf("%-44s %10.2f %12.0f %8.2f\n", "GSL rkf45 solve, 1 thread (peer)", gsl_us, 1e6 / gsl_us, 1.0);

    for (unsigned th = 1; th <= 2; th++) {
        mc_opts o = { samples, 0, samples, 1, th, NULL, NULL, NULL };
        for (int r = 0; r < REPEATS; r++) {
            mc_record *recs;
            mc_reqs q;
            double t0 = wall_s();
            if (mc_run(&d, &o, &recs, &q, &e) != DS_OK) {
                fprintf(stderr, "bench_mc: %s\n", e.msg);
                return 2;
            }
            reps[r] = (wall_s() - t0) / (double)samples * 1e6;
            free(recs);
        }
        double us = median(reps, REPEATS);
        char label[64];
        snprintf(label, sizeof label, "Monte Carlo, %lu samples, %u thread%s", samples, th, th > 1 ? "s" : "");
        printf("%-44s %10.2f %12.0f %8.2f\n", label, us, 1e6 / us, us / gsl_us);
    }

    for (int r = 0; r < REPEATS; r++) {
        double t1 = batch_mc_time(path, samples), t2 = batch_mc_time(path, 2 * samples);
        reps[r] = (t2 - t1) / (double)samples * 1e6;
    }
    {
        double us = median(reps, REPEATS);
        char label[64];
        snprintf(label, sizeof label, "--monte-carlo %lu, 2 threads, marginal", samples);
        printf("%-44s %10.2f %12.0f %8.2f\n", label, us, 1e6 / us, us / gsl_us);
    }

    w8 = d;
    set(&w8, "tolerances.motor.torque_constant=3 %");
    set(&w8, "tolerances.panel.hinge_friction=20 %");
    set(&w8, "tolerances.gearbox.ratio=0.5 %");
    set(&w8, "tolerances.spring.preload_angle=1 deg");
    tol_worst *wc = malloc(sizeof *wc);
    if (!wc)
        return 2;
    for (int r = 0; r < REPEATS; r++) {
        double t0 = wall_s();
        if (tol_worst_case(&w8, 0, 0, wc, &e) != DS_OK) {
            fprintf(stderr, "bench_mc: %s\n", e.msg);
            return 2;
        }
        reps[r] = (wall_s() - t0) * 1e3;
    }
    printf("\nworst case, %zu toleranced keys: %zu corners in %.2f ms (%.2f us per corner, %.2f x rkf45)\n",
           wc->ntol, wc->runs, median(reps, REPEATS), median(reps, REPEATS) * 1e3 / (double)wc->runs,
           median(reps, REPEATS) * 1e3 / (double)wc->runs / gsl_us);
    free(wc);
    return 0;
}
