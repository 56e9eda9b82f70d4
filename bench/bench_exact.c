/* SPDX-License-Identifier: MIT */
/* bench_exact: the exact solver (simulation.solver = "exact") against its
 * peers, all measured in the same run, interleaved round by round:
 *
 *   - a rigid run of the default design (configs/default.cfg): model_run
 *     with exact and with rodas4 (the design's own tolerances, full model),
 *     and with exact on the reduced model, against GSL rkf45's solve of the
 *     reduced model at rtol 1e-6, atol 1e-9 (gsl_peer.h, bench_mc's peer);
 *   - Monte Carlo per sample (bench_mc's tolerances, 2 threads) with
 *     exact and with the step-by-step solver, against the same peer;
 *   - a compliant-latch run (latch.stiffness 1e6 N m/rad, latch.damping
 *     1 N m s/rad) with exact and with rodas4;
 *   - `--worst-case` on configs/cases-example.cfg with that latch, through
 *     the command line in process, with exact and with rodas4 (wall time);
 *   - the ground case of configs/ground-vs-orbit.cfg (a vertical hinge, so
 *     gravity's torque is 0, and air: not linear, so rodas4), model_run.
 *
 * Each time is the median of REPEATS rounds; CPU time for single-threaded
 * runs (the machine may be shared), wall time for threaded ones.
 *
 *   usage: bench_exact [CONFIGS_DIR]   (default ../configs)
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define BENCH_NAME "bench_exact"
#include "bench_batch.h"
#include "bench_run.h"
#include "montecarlo.h"
#include "tolerance.h"

#define REPEATS 7

/* us per sample of mc_run, wall time (2 threads); *CPU: CPU time per
 * sample, both threads' */
static double time_mc(const design *d, unsigned long samples, double *cpu)
{
    mc_opts o = { samples, 0, samples, 1, 2, NULL, NULL, NULL };
    mc_record *recs;
    mc_reqs q;
    diag e = { "" };
    double t0 = bench_wall_s(), c0 = bench_cpu_s();
    if (mc_run(d, &o, &recs, &q, &e) != DS_OK) {
        fprintf(stderr, "bench_exact: %s\n", e.msg);
        exit(2);
    }
    double us = (bench_wall_s() - t0) / (double)samples * 1e6;
    *cpu = (bench_cpu_s() - c0) / (double)samples * 1e6;
    free(recs);
    return us;
}

/* `deploysim --batch CASES --worst-case` with the compliant latch and SOLVER, s
 * (wall); *CPU: its CPU time, every thread's */
static double time_worst(const char *cases, const char *solver, double *cpu)
{
    char *argv[] = { "deploysim", "--batch", (char *)cases, "--worst-case", "--solver", (char *)solver,
                     "--set", "latch.stiffness=1e6 N m/rad", "--set", "latch.damping=1 N m s/rad", NULL };
    int argc = (int)(sizeof argv / sizeof argv[0]) - 1;
    /* exit 1: a requirement fails at a corner, a result */
    double c0 = bench_cpu_s(), wall = bench_batch(argc, argv, bench_wall_s, 3u, "bench_exact");
    *cpu = bench_cpu_s() - c0;
    return wall;
}

int main(int argc, char **argv)
{
    const char *dir = argc > 1 ? argv[1] : "../configs";
    char def[512], cases[512], gvo[512];
    snprintf(def, sizeof def, "%s/default.cfg", dir);
    snprintf(cases, sizeof cases, "%s/cases-example.cfg", dir);
    snprintf(gvo, sizeof gvo, "%s/ground-vs-orbit.cfg", dir);
    static design d, dl, dmc, dg0, dg;
    bench_load(&d, def);
    dl = d;
    bench_set(&dl, "latch.stiffness=1e6 N m/rad");
    bench_set(&dl, "latch.damping=1 N m s/rad");

    /* the peer: GSL rkf45 on the reduced model, bench_mc's tolerances */
    model_params pp;
    gsl_odeiv2_system sys;
    gsl_odeiv2_driver *drv = bench_peer_new(&d, &pp, &sys);
    model_params px = bench_params(&d, MODEL_AUTO, SOLVER_EXACT), pr = bench_params(&d, MODEL_AUTO, SOLVER_RODAS4);
    model_params pxr = bench_params(&d, MODEL_REDUCED, SOLVER_EXACT);
    model_params lx = bench_params(&dl, MODEL_AUTO, SOLVER_EXACT), lr = bench_params(&dl, MODEL_AUTO, SOLVER_RODAS4);
    /* the ground case (case 1 of ground-vs-orbit.cfg), as "auto" runs it */
    {
        diag e = { "" };
        bench_load(&dg0, gvo);
        if (tol_case_design(&dg0, 1, &dg, &e) != DS_OK) {
            fprintf(stderr, "bench_exact: %s\n", e.msg);
            exit(2);
        }
    }
    model_params pg = bench_params(&dg, MODEL_AUTO, SOLVER_AUTO);

    /* Monte Carlo: bench_mc's design (reduced, rtol 1e-6) with exact and with dp45 */
    dmc = d;
    bench_mc_design(&dmc);
    static design dmx, dmd;
    dmx = dmc;
    bench_set(&dmx, "simulation.solver=exact");
    dmd = dmc;
    bench_set(&dmd, "simulation.solver=dp45");

    enum { PEER, EXACT, RODAS, EXACT_RED, L_EXACT, L_RODAS, MC_EXACT, MC_DP45, WC_EXACT, WC_RODAS, GROUND,
           MC_EXACT_CPU, WC_EXACT_CPU, NT };
    static const char *name[NT] = {
        "GSL rkf45 solve, reduced, rtol 1e-6 (peer)", "model_run exact, default design (full)",
        "model_run rodas4, default design (full)", "model_run exact, reduced model",
        "compliant latch 1e6 N m/rad: model_run exact", "compliant latch 1e6 N m/rad: model_run rodas4",
        "Monte Carlo per sample, exact, 2 threads", "Monte Carlo per sample, dp45, 2 threads",
        "--worst-case cases-example, latch, exact", "--worst-case cases-example, latch, rodas4",
        "ground case of ground-vs-orbit (rodas4)",
        "Monte Carlo per sample, exact: CPU time", "--worst-case ..., exact: CPU time (threads)",
    };
    double t[NT][REPEATS];
    model_result r[NT];
    for (int k = 0; k < REPEATS; k++) {
        t[PEER][k] = bench_time_peer(drv, &sys, &pp, 2000);
        t[EXACT][k] = bench_time_run(&px, 20000, &r[EXACT]);
        t[RODAS][k] = bench_time_run(&pr, 500, &r[RODAS]);
        t[EXACT_RED][k] = bench_time_run(&pxr, 20000, &r[EXACT_RED]);
        t[L_EXACT][k] = bench_time_run(&lx, 20, &r[L_EXACT]);
        t[L_RODAS][k] = bench_time_run(&lr, 1, &r[L_RODAS]);
        double cpu;
        t[MC_EXACT][k] = time_mc(&dmx, 20000, &t[MC_EXACT_CPU][k]);
        t[MC_DP45][k] = time_mc(&dmd, 5000, &cpu);
        t[GROUND][k] = bench_time_run(&pg, 500, &r[GROUND]);
        if (k < 3) {
            t[WC_EXACT][k] = time_worst(cases, "exact", &cpu) * 1e6;
            t[WC_EXACT_CPU][k] = cpu * 1e6;
        }
        if (k < 1) /* about two minutes */
            t[WC_RODAS][k] = time_worst(cases, "rodas4", &cpu) * 1e6;
    }
    gsl_odeiv2_driver_free(drv);
    double med[NT];
    for (int i = 0; i < NT; i++)
        med[i] = bench_median(t[i], i == WC_EXACT || i == WC_EXACT_CPU ? 3 : i == WC_RODAS ? 1 : REPEATS);
    printf("bench_exact: %s, median of %d rounds (--worst-case: 3 with exact, 1 with rodas4), CPU time "
           "(threaded: wall)\n\n", def, REPEATS);
    printf("%-48s %12s %10s %10s\n", "", "us", "x rkf45", "x rodas4");
    for (int i = 0; i < NT; i++) {
        double peer_rodas = i == GROUND ? med[RODAS] : i == MC_EXACT_CPU ? NAN : i == WC_EXACT_CPU ? NAN
                            : i == L_EXACT || i == L_RODAS ? med[L_RODAS]
                            : i >= WC_EXACT ? med[WC_RODAS] : i >= MC_EXACT ? med[MC_DP45] : med[RODAS];
        printf("%-48s %12.3f %10.3f %10.4f\n", name[i], med[i], med[i] / med[PEER], med[i] / peer_rodas);
    }
    printf("\nlatch time: exact %.15g s, rodas4 %.15g s; compliant: %zu pieces (exact), %zu steps (rodas4), "
           "%zu impacts\n",
           r[EXACT].deploy_time, r[RODAS].deploy_time, r[L_EXACT].steps, r[L_RODAS].steps, r[L_EXACT].latch_impacts);
    printf("targets: rigid <= 0.2 x rkf45: %.3f; Monte Carlo <= 0.3 x rkf45: %.3f; compliant <= 0.03 x rodas4: "
           "%.4f; --worst-case < 2 s: %.2f s\n",
           med[EXACT] / med[PEER], med[MC_EXACT] / med[PEER], med[L_EXACT] / med[L_RODAS], med[WC_EXACT] / 1e6);
    return 0;
}
