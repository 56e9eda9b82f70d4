/* SPDX-License-Identifier: MIT */
/* bench_exact_quick: bench_exact's rigid rows in seconds, for iterating
 * and for a profile: GSL rkf45's solve of the reduced default design (the
 * peer, gsl_peer.h), model_run with exact on the default design (full
 * model, its own tolerances) and on the reduced model, and Monte Carlo per
 * sample (bench_exact's tolerances) on 1 thread; and bench_exact's
 * compliant latch (1e6 N m/rad, 1 N m s/rad) on exact against the same on
 * rodas4 (its peer); CPU time, median of 9 rounds, interleaved.
 *
 *   usage: bench_exact_quick [CONFIGS_DIR [ROUNDS_SCALE]]
 *   perf:  perf record ./bench_exact_quick ../configs 5
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BENCH_NAME "bench_exact_quick"
#include "bench_run.h"
#include "montecarlo.h"

#define ROUNDS 9

/* CPU time per sample of mc_run on 1 thread */
static double time_mc(const design *d, unsigned long samples)
{
    mc_opts o = { samples, 0, samples, 1, 1, NULL, NULL, NULL };
    mc_record *recs;
    mc_reqs q;
    diag e = { "" };
    double c0 = bench_cpu_s();
    if (mc_run(d, &o, &recs, &q, &e) != DS_OK) {
        fprintf(stderr, "bench_exact_quick: %s\n", e.msg);
        exit(2);
    }
    double us = (bench_cpu_s() - c0) / (double)samples * 1e6;
    free(recs);
    return us;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "../configs";
    int scale = argc > 2 ? atoi(argv[2]) : 1;
    char def[512];
    snprintf(def, sizeof def, "%s/default.cfg", dir);
    static design d, dmc;
    bench_load(&d, def);
    model_params pp;
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *drv = bench_peer_new(&d, &pp, &sys);
    model_params px = bench_params(&d, MODEL_AUTO, SOLVER_EXACT), pxr = bench_params(&d, MODEL_REDUCED, SOLVER_EXACT);
    dmc = d;
    bench_mc_design(&dmc);
    bench_set(&dmc, "simulation.solver=exact");
    static design dl;
    dl = d;
    bench_set(&dl, "latch.stiffness=1e6 N m/rad");
    bench_set(&dl, "latch.damping=1 N m s/rad");
    model_params pl = bench_params(&dl, MODEL_AUTO, SOLVER_EXACT), plr = bench_params(&dl, MODEL_AUTO, SOLVER_RODAS4);
    enum { PEER, EXACT, EXACT_RED, MC, LATCH, LATCH_RODAS4, NT };
    static const char *name[NT] = { "GSL rkf45 solve, reduced, rtol 1e-6 (peer)",
                                     "model_run exact, default design (full)", "model_run exact, reduced model",
                                     "Monte Carlo per sample, exact, 1 thread",
                                     "compliant latch, exact", "compliant latch, rodas4 (its peer)" };
    double t[NT][ROUNDS];
    model_result r[NT];
    for (int k = 0; k < ROUNDS; k++) {
        t[PEER][k] = bench_time_peer(drv, &sys, &pp, 4000 * scale);
        t[EXACT][k] = bench_time_run(&px, 20000 * scale, &r[EXACT]);
        t[EXACT_RED][k] = bench_time_run(&pxr, 20000 * scale, &r[EXACT_RED]);
        t[MC][k] = time_mc(&dmc, 10000ul * (unsigned long)scale);
        t[LATCH][k] = bench_time_run(&pl, 40 * scale, &r[LATCH]);
        t[LATCH_RODAS4][k] = bench_time_run(&plr, 4 * scale, &r[LATCH_RODAS4]);
    }
    gsl_odeiv2_driver_free(drv);
    printf("bench_exact_quick: %s, median of %d rounds, CPU time\n\n", def, ROUNDS);
    printf("%-48s %10s %10s %10s %10s\n", "", "us", "x rkf45", "min", "max");
    double peer = bench_median(t[PEER], ROUNDS);
    for (int i = 0; i < NT; i++) {
        double med = i == PEER ? peer : bench_median(t[i], ROUNDS);
        printf("%-48s %10.3f %10.3f %10.3f %10.3f\n", name[i], med, med / peer, t[i][0], t[i][ROUNDS - 1]);
    }
    printf("\nlatch time: exact %.15g s (full), %.15g s (reduced); %zu and %zu pieces\n", r[EXACT].deploy_time,
           r[EXACT_RED].deploy_time, r[EXACT].steps, r[EXACT_RED].steps);
    double lr = bench_median(t[LATCH_RODAS4], ROUNDS);
    printf("compliant latch: exact %.1f us, %zu pieces, %zu impacts; rodas4 %.1f us, %zu steps; "
           "exact / rodas4 = %.4f\n", bench_median(t[LATCH], ROUNDS), r[LATCH].steps, r[LATCH].latch_impacts, lr,
           r[LATCH_RODAS4].steps, bench_median(t[LATCH], ROUNDS) / lr);
    return 0;
}
