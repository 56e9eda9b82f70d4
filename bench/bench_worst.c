/* SPDX-License-Identifier: MIT */
/* bench_worst: the worst-case search with a compliant latch on the cases'
 * threads against the same search on one thread, in the same run.
 *
 * The problem: configs/cases-example.cfg (3 cases, 4 toleranced keys:
 * 16 corners, the 3^4 grid and the compass search inside the box, about
 * 1400 runs) with latch.stiffness = 1e6 N m/rad and latch.damping = 1 N m
 * s/rad, as `deploysim --batch configs/cases-example.cfg --set
 * "latch.stiffness=1e6 N m/rad" --set "latch.damping=1 N m s/rad"
 * --worst-case` runs it.
 *
 *   - the peer: what --worst-case ran before (49004c3 and earlier): the
 *     search on one thread, then the search for a motorisation margin
 *     below 0 (tol_margin_below_zero, the design sets no margin
 *     requirement), each running all its points;
 *   - the same two searches on every CPU (tol_threads_set(0)), the cases
 *     on threads of their own, each point still run twice;
 *   - as --worst-case runs them now: on every CPU, the second search on the
 *     first's runs (tol_memo).
 *
 * Wall time, the median of ROUNDS rounds, the two interleaved round by
 * round (a change in the machine's load hits both alike); the CPU time of
 * each too.  It checks that all three give the same answers (every goal's
 * objective and point, and the run count, of both searches, and the same
 * warning) and exits 1 when not.
 *
 *   usage: bench_worst [DESIGN.cfg [ROUNDS]]   (default ../configs/cases-example.cfg 3)
 */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cpus.h"
#include "design.h"
#include "design_read.h"
#include "tolerance.h"
#include "bench_time.h"

#define ROUNDS_MAX 15

static int same(const tol_worst *a, const tol_worst *b)
{
    if (a->runs != b->runs || a->ncases != b->ncases)
        return 0;
    for (int g = 0; g < TOL_GOALS; g++) {
        const tol_worst_one *x = &a->w[g], *y = &b->w[g];
        if (x->found != y->found || (x->found && (x->objective != y->objective || x->case_index != y->case_index
                                                  || memcmp(x->u, y->u, sizeof x->u) != 0)))
            return 0;
    }
    return 1;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "../configs/cases-example.cfg";
    int rounds = argc > 2 ? atoi(argv[2]) : 3;
    if (rounds < 1 || rounds > ROUNDS_MAX)
        rounds = 3;
    static design d;
    diag e = { "" };
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK
        || design_set_text(&d, S_LATCH_K, "1e6 N m/rad", "bench", &e) != DS_OK
        || design_set_text(&d, S_LATCH_D, "1 N m s/rad", "bench", &e) != DS_OK
        || design_validate(&d, &e) != DS_OK) {
        fprintf(stderr, "bench_worst: %s\n", e.msg);
        return 2;
    }
    enum { PEER, THREADS, MEMO, NK };
    static const char *name[NK] = { "peer: both searches on 1 thread", "both on every CPU",
                                    "both on every CPU, the memo (now)" };
    tol_worst *w[NK], *m[NK];
    diag_warnings rw[NK];
    for (int k = 0; k < NK; k++) {
        w[k] = malloc(sizeof *w[k]);
        m[k] = malloc(sizeof *m[k]);
        if (!w[k] || !m[k])
            return 1;
    }
    double wall[NK][ROUNDS_MAX], cpu[NK][ROUNDS_MAX];
    for (int r = 0; r < rounds; r++)
        for (int k = 0; k < NK; k++) {
            tol_threads_set(k == PEER ? 1 : 0);
            memset(&rw[k], 0, sizeof rw[k]);
            tol_memo *memo = k == MEMO ? tol_memo_new() : NULL;
            double t0 = bench_wall_s(), c0 = bench_cpu_s();
            if (tol_worst_case_memo(&d, 0, d.ncases, NULL, NULL, memo, w[k], &e) != DS_OK
                || tol_margin_below_zero(&d, 0, d.ncases, NULL, NULL, memo, m[k], &rw[k], &e) != DS_OK) {
                fprintf(stderr, "bench_worst: %s\n", e.msg);
                return 1;
            }
            wall[k][r] = bench_wall_s() - t0;
            cpu[k][r] = bench_cpu_s() - c0;
            tol_memo_free(memo);
        }
    tol_threads_set(0);
    double wm[NK], cm[NK];
    for (int k = 0; k < NK; k++) {
        wm[k] = bench_median(wall[k], rounds);
        cm[k] = bench_median(cpu[k], rounds);
    }
    printf("design: %s with latch.stiffness 1e6 N m/rad, latch.damping 1 N m s/rad; %zu cases, %zu keys, "
           "%zu + %zu points; %u CPUs; median of %d rounds\n", path, d.ncases + 1, d.ntol, w[PEER]->runs,
           m[PEER]->runs, cpus_threads(64), rounds);
    for (int k = 0; k < NK; k++)
        printf("%-38s %8.3f s wall %8.3f s CPU   %5.2f x peer (wall)\n", name[k], wm[k], cm[k], wm[k] / wm[PEER]);
    int ok = 1;
    for (int k = 1; k < NK; k++)
        ok &= same(w[0], w[k]) && same(m[0], m[k]) && rw[k].n == rw[0].n
              && (rw[0].n == 0 || strcmp(rw[0].msg[0], rw[k].msg[0]) == 0);
    printf("the same answers on all three: %s\n", ok ? "yes" : "NO");
    for (int k = 0; k < NK; k++) {
        free(w[k]);
        free(m[k]);
    }
    return ok ? 0 : 1;
}
