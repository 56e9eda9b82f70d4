/* SPDX-License-Identifier: MIT */
/* bench_window: what the refined design window and solve cost against
 * today's 200-point scan, in the same run.
 *
 * The problem: the default design (configs/default.cfg, as shipped: auto
 * model, rtol 1e-8) with deploy_time_max = 20 s and latch_speed_max =
 * 10 deg/s, searched over circuit.external_resistance 0 .. 10 kohm.
 * Measured, CPU time, the median of REPEATS repetitions:
 *
 *   - the peer: 200 runs at the points of the 200-point scan the design
 *     window and solve used before they were refined (R_ext 0, then 199
 *     points evenly in log from 0.1 ohm to 10 kohm), each judged against
 *     the requirements (study_run_at): what that scan alone cost;
 *   - study_design_window as the program calls it (400-point base grid,
 *     refinement, margin dips, the fill of every window to the resolution,
 *     Brent edges), and its model runs;
 *   - study_solve deploy_time = 10 s over the same range, and its runs.
 *
 * The target (issue 16): the design window at most 3 x the peer.
 *
 *   usage: bench_window [DESIGN.cfg]     (default ../configs/default.cfg)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "design.h"
#include "design_read.h"
#include "model.h"
#include "study.h"
#include "bench_time.h"

#define REPEATS 7


int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "../configs/default.cfg";
    design d;
    diag e = { "" };
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK ||
        design_set_text(&d, S_REQ_TIME_MAX, "20 s", "bench", &e) != DS_OK ||
        design_set_text(&d, S_REQ_LATCH_SPEED, "10 deg/s", "bench", &e) != DS_OK ||
        design_validate(&d, &e) != DS_OK) {
        fprintf(stderr, "bench_window: %s\n", e.msg);
        return 2;
    }
    study_search srch;
    study_search_default(&d, S_CIRCUIT_REXT, &srch);
    study_search old = srch;
    old.scan = 200;
    double tp[REPEATS], tw[REPEATS], ts[REPEATS];
    study_window *w = malloc(sizeof *w);
    study_solution *sol = malloc(sizeof *sol);
    if (!w || !sol)
        return 1;
    study_target tg = { RUN_Q_DEPLOY_TIME, 10.0 };
    for (int r = 0; r < REPEATS; r++) {
        double t0 = bench_cpu_s();
        for (size_t k = 0; k < old.scan; k++) {
            run_result res;
            if (study_run_at(&d, S_CIRCUIT_REXT, study_search_point(&old, k), &res, &e) != DS_OK) {
                fprintf(stderr, "bench_window: %s\n", e.msg);
                return 1;
            }
        }
        double t1 = bench_cpu_s();
        if (study_design_window(&d, &srch, w, &e) != DS_OK) {
            fprintf(stderr, "bench_window: %s\n", e.msg);
            return 1;
        }
        double t2 = bench_cpu_s();
        if (study_solve(&d, &tg, &srch, sol, &e) != DS_OK) {
            fprintf(stderr, "bench_window: %s\n", e.msg);
            return 1;
        }
        double t3 = bench_cpu_s();
        tp[r] = t1 - t0;
        tw[r] = t2 - t1;
        ts[r] = t3 - t2;
    }
    double p = bench_median(tp, REPEATS), wt = bench_median(tw, REPEATS), st = bench_median(ts, REPEATS);
    char res[128];
    study_resolution_describe(&w->res, S_CIRCUIT_REXT, res, sizeof res);
    printf("design: %s; deploy_time_max 20 s, latch_speed_max 10 deg/s; R_ext 0 .. 10 kohm\n", path);
    printf("%-44s %9.2f ms   (200 runs)\n", "peer: today's 200-point scan", 1e3 * p);
    printf("%-44s %9.2f ms   %5.2f x peer   (%zu runs, %zu window%s, resolution %s)\n",
           "design window (study_design_window)", 1e3 * wt, wt / p, w->runs, w->nwindows,
           w->nwindows == 1 ? "" : "s", res);
    printf("%-44s %9.2f ms   %5.2f x peer   (%zu runs, %zu root%s)\n", "solve deploy_time=10s (study_solve)",
           1e3 * st, st / p, sol->runs, sol->nroots, sol->nroots == 1 ? "" : "s");
    free(w);
    free(sol);
    return wt / p <= 3.0 ? 0 : 3;
}
