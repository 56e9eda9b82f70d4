/* SPDX-License-Identifier: MIT */
/* bench_run: what bench_exact and bench_exact_quick share: a design's
 * loading and assignments, its model_params with a solver, and the CPU
 * time of model_run and of the GSL peer (gsl_peer.h).  BENCH_NAME names
 * the program in its messages. */
#ifndef DEPLOYSIM_BENCH_RUN_H
#define DEPLOYSIM_BENCH_RUN_H

#include <stdio.h>
#include <stdlib.h>

#include "bench_time.h"
#include "design_read.h"
#include "gsl_peer.h"

static inline void bench_set(design *d, const char *a)
{
    diag e = { "" };
    if (design_set_assignment(d, a, &e) != DS_OK) {
        fprintf(stderr, "%s: %s\n", BENCH_NAME, e.msg);
        exit(2);
    }
}

static inline void bench_load(design *d, const char *path)
{
    diag e = { "" };
    design_init(d);
    if (design_load(d, path, &e) != DS_OK) {
        fprintf(stderr, "%s: %s\n", BENCH_NAME, e.msg);
        exit(2);
    }
}

static inline model_params bench_params(const design *d, model_kind kind, model_solver solver)
{
    model_params p;
    diag e = { "" };
    if (model_params_from_design(d, design_get(d, S_CIRCUIT_REXT), kind, &p, &e) != DS_OK) {
        fprintf(stderr, "%s: %s\n", BENCH_NAME, e.msg);
        exit(2);
    }
    p.solver_requested = solver;
    model_params_pick_solver(&p);
    return p;
}

/* us per model_run of P over N runs, CPU time; the run's result in R */
static inline double bench_time_run(const model_params *p, int n, model_result *r)
{
    diag e = { "" };
    double t0 = bench_cpu_s();
    for (int k = 0; k < n; k++)
        if (model_run(p, r, 0.0, NULL, NULL, &e) != DS_OK) {
            fprintf(stderr, "%s: %s\n", BENCH_NAME, e.msg);
            exit(2);
        }
    return (bench_cpu_s() - t0) / n * 1e6;
}

/* N runs of the peer, us each (CPU time) */
static inline double bench_time_peer(gsl_odeiv2_driver *drv, gsl_odeiv2_system *sys, const model_params *p, int n)
{
    double check = 0, t0 = bench_cpu_s();
    for (int k = 0; k < n; k++)
        check += peer_solve(drv, sys, p);
    double us = (bench_cpu_s() - t0) / n * 1e6;
    if (!isfinite(check)) {
        fprintf(stderr, "%s: the peer did not latch\n", BENCH_NAME);
        exit(2);
    }
    return us;
}

/* The peer of D: GSL rkf45 on the reduced model at bench_mc's tolerances
 * (rtol 1e-6, atol 1e-9); *PP its parameters, SYS its system (which points
 * at *PP). */
static inline gsl_odeiv2_driver *bench_peer_new(const design *d, model_params *pp, gsl_odeiv2_system *sys)
{
    *pp = bench_params(d, MODEL_REDUCED, SOLVER_DP45);
    pp->rtol = 1e-6;
    pp->atol = 1e-9;
    gsl_set_error_handler_off();
    gsl_odeiv2_system s = { peer_rhs, NULL, 2, pp };
    *sys = s;
    return gsl_odeiv2_driver_alloc_standard_new(sys, gsl_odeiv2_step_rkf45, 1e-3, pp->atol, pp->rtol, 1.0, 0.0);
}

/* Monte Carlo's design: D (reduced, rtol 1e-6, R_ext 10 ohm) with bench_mc's
 * four tolerances */
static inline void bench_mc_design(design *d)
{
    bench_set(d, "simulation.rtol=1e-6");
    bench_set(d, "simulation.atol=1e-9");
    bench_set(d, "simulation.model=reduced");
    bench_set(d, "circuit.external_resistance=10 ohm");
    bench_set(d, "tolerances.spring.stiffness=10 %");
    bench_set(d, "tolerances.panel.inertia=5 %");
    bench_set(d, "tolerances.motor.terminal_resistance=8 %");
    bench_set(d, "tolerances.gearbox.backdrive_efficiency=0.05");
}

#endif
