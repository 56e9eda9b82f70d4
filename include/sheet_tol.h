/* SPDX-License-Identifier: MIT */
/* sheet_tol: the screen's worst case / Monte Carlo table (the W key),
 * without drawing: the same study functions batch mode calls
 * (tolerance.h, montecarlo.h), on the design the sheet holds. */
#ifndef DEPLOYSIM_SHEET_TOL_H
#define DEPLOYSIM_SHEET_TOL_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "montecarlo.h"
#include "tolerance.h"

enum sheet_tol_row {
    /* in tol_goal's order */
    SHEET_TOL_ROW_LONGEST, SHEET_TOL_ROW_SHORTEST, SHEET_TOL_ROW_SPEED, SHEET_TOL_ROW_ENERGY,
    SHEET_TOL_ROW_CURRENT,
    SHEET_TOL_ROW_MC_SAMPLES, SHEET_TOL_ROW_MC_TIME, SHEET_TOL_ROW_MC_P99, SHEET_TOL_ROW_MC_DEPLOYED,
    SHEET_TOL_ROW_MC_YIELD, SHEET_TOL_ROW_COUNT
};
/* The rows of the other goals (tol_goal G after TOL_MAX_PEAK_CURRENT: the
 * lock-up's and those a requirement asks for), shown between the goals'
 * rows and the Monte Carlo's; "-" where the worst case has none. */
#define SHEET_TOL_ROW_GOAL(g) (SHEET_TOL_ROW_COUNT + (int)(g))
#define SHEET_TOL_ROW_ALL SHEET_TOL_ROW_GOAL(TOL_GOALS)

/* A row's verdict: no requirement judges it, it fails one, or it passes. */
/* A row's verdict.  VERDICT_ELSEWHERE: a worst case whose run fails a
 * requirement on another quantity than the row's own (which has no limit,
 * or meets it): the screen marks it '!' in the failing colour, not with a
 * cross beside a value nothing limits. */
enum sheet_verdict { VERDICT_NONE = -1, VERDICT_FAIL = 0, VERDICT_PASS = 1, VERDICT_ELSEWHERE = 2 };

/* The worst case and a quick Monte Carlo of a design (the W key). */
#define SHEET_TOL_SAMPLES 2000
#define SHEET_TOL_THREADS_MAX 8   /* the screen stays responsive        */
typedef struct sheet_tol {
    int valid;                /* the worst case is done                     */
    size_t mc_done;           /* samples summarised: the first mc_done of
                                 mc_total (fewer: stopped or failed)        */
    size_t mc_total;          /* samples planned (SHEET_TOL_SAMPLES)        */
    unsigned long gen;        /* the sheet's design generation it is of     */
    tol_worst worst;
    mc_summary mc;
    mc_reqs reqs;
    diag_warnings warnings;   /* the samples' run warnings, a line a kind
                                 with its count (mc_run_warnings: the words
                                 --monte-carlo says them in)                */
} sheet_tol;

/* The worst case over the cases and corners of D, then SHEET_TOL_SAMPLES
 * Monte Carlo samples (PROGRESS may stop them: it is asked from the worker
 * threads, one call at a time, after each slice; WC_PROGRESS, if not NULL,
 * hooks the worst-case search) into T.  Touches nothing else: a worker
 * thread runs it on a copy of the design.  T->valid once the worst case is
 * done (a stopped or failed Monte Carlo keeps it); the samples run in
 * slices, and a stop (DS_OK) or a failed sample (its error) keeps the
 * slices done: T->mc_done of them, summarised in T->mc (the first mc_done
 * samples of the sequence, exactly as a Monte Carlo of that many).
 * DS_ERR_INPUT without tolerances. */
ds_status sheet_tol_run(sheet_tol *t, const design *d, tol_progress_fn wc_progress,
                        mc_progress_fn progress, void *user, diag *e);

/* Texts of the table's row ID (an enum sheet_tol_row) for design D: label,
 * value and unit (any may be NULL). */
void sheet_tol_row_text(const sheet_tol *t, const design *d, int id, char *label, size_t llen,
                        char *value, size_t vlen, char *unit, size_t ulen);

/* Whether row ID passes D's requirements: a worst case passes when its run
 * meets every requirement (as batch mode's --worst-case judges it); the
 * Monte Carlo's deployed and yield rows pass at 100 %.  VERDICT_NONE
 * without a result or requirement to judge by. */
enum sheet_verdict sheet_tol_row_verdict(const sheet_tol *t, int id);

/* The info line of row ID: each requirement's margin and ok/FAIL; what the
 * Monte Carlo covers (the nominal case's tolerances only). */
void sheet_tol_row_info(const sheet_tol *t, const design *d, int id, char *buf, size_t len);

/* The table's heading with the worst cases' verdict ("... 4 of 5 worst
 * cases FAIL"): tol_worst_verdict's, over every goal, as --worst-case. */
void sheet_tol_heading(const sheet_tol *t, char *buf, size_t len);

#endif
