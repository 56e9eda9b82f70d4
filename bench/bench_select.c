/* SPDX-License-Identifier: MIT */
/* bench_select: the whole hardware trade (--select, include/select.h) over
 * the shipped catalogue on the default design, its wall time and model runs,
 * on 1 and 2 worker threads (the table must not change with the count).
 *
 * The problem: configs/default.cfg as shipped with deploy_time_max = 8 s and
 * latch_speed_max = 10 deg/s (the README's design window), every motor
 * preset times every gearhead preset and ratio of ../configs.
 *
 *   usage: bench_select [DESIGN.cfg]     (default ../configs/default.cfg)
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "design.h"
#include "design_read.h"
#include "select.h"
#include "bench_time.h"

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "../configs/default.cfg";
    static design d;
    diag e = { "" };
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK ||
        design_set_text(&d, S_REQ_TIME_MAX, "8 s", "bench", &e) != DS_OK ||
        design_set_text(&d, S_REQ_LATCH_SPEED, "10 deg/s", "bench", &e) != DS_OK ||
        design_validate(&d, &e) != DS_OK) {
        fprintf(stderr, "bench_select: %s\n", e.msg);
        return 2;
    }
    sel_table t1 = { 0 }, t2 = { 0 };
    sel_opts o = { NULL, NULL, SEL_RANK_WINDOW, 1, NULL, NULL };
    double w0 = bench_wall_s(), c0 = bench_cpu_s();
    if (sel_run(&d, &o, &t1, &e) != DS_OK) {
        fprintf(stderr, "bench_select: %s\n", e.msg);
        return 2;
    }
    double w1 = bench_wall_s(), c1 = bench_cpu_s();
    o.threads = 2;
    if (sel_run(&d, &o, &t2, &e) != DS_OK) {
        fprintf(stderr, "bench_select: %s\n", e.msg);
        return 2;
    }
    double w2 = bench_wall_s(), c2 = bench_cpu_s();
    size_t np = 0, nf = 0, nu = 0, same = t1.n == t2.n;
    for (size_t k = 0; k < t1.n; k++) {
        np += t1.rows[k].verdict == SEL_PASSES;
        nf += t1.rows[k].verdict == SEL_FAILS;
        nu += t1.rows[k].verdict == SEL_UNREACHABLE;
        if (same && (strcmp(t1.rows[k].motor, t2.rows[k].motor) != 0 ||
                     strcmp(t1.rows[k].gearhead, t2.rows[k].gearhead) != 0 ||
                     t1.rows[k].ratio != t2.rows[k].ratio || t1.rows[k].verdict != t2.rows[k].verdict ||
                     strcmp(t1.rows[k].fails, t2.rows[k].fails) != 0 ||
                     !(t1.rows[k].r_ext == t2.rows[k].r_ext || (isnan(t1.rows[k].r_ext) && isnan(t2.rows[k].r_ext)))))
            same = 0;
    }
    printf("bench_select: %s, deploy_time_max 8 s, latch_speed_max 10 deg/s\n", path);
    printf("combinations %zu: %zu pass, %zu fail, %zu unreachable at R_ext = 0 (no search)\n", t1.n, np, nf, nu);
    printf("model runs %zu (%.0f a combination searched)\n", t1.runs,
           np + nf ? (double)t1.runs / (double)(np + nf) : 0.0);
    printf("1 thread:  wall %.2f s, CPU %.2f s\n", w1 - w0, c1 - c0);
    printf("2 threads: wall %.2f s, CPU %.2f s (speed-up %.2f)\n", w2 - w1, c2 - c1, (w1 - w0) / (w2 - w1));
    printf("tables on 1 and 2 threads: %s\n", same ? "identical" : "DIFFER");
    sel_free(&t1);
    sel_free(&t2);
    return same ? 0 : 1;
}
