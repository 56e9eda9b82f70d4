/* SPDX-License-Identifier: MIT */
/* tolerance: a design's named cases and tolerance bands turned into runs,
 * above the model and below batch mode and the screen (both call these):
 *
 *   - the list of cases a study runs: "nominal" and each named case;
 *   - a tolerance point: each toleranced key at nominal + u * band, with u
 *     in [-1, 1] per key (u = +-1: a corner);
 *   - the worst case: over the corners of the tolerance box (every one of
 *     the 2^k for k <= TOL_EXHAUSTIVE_MAX, else searched from the signs of
 *     the sensitivities, then single flips until a whole pass improves
 *     nothing) and over the cases, the runs that give the longest and the
 *     shortest deployment, the highest latch speed and latch energy and the
 *     largest peak current (always), and for every requirement the design
 *     or one of its cases sets, the run that is worst for it: the goal of
 *     its quantity in the direction that fails it (latch_speed_min: the
 *     lowest latch speed; motorisation_margin_min: the lowest margin; see
 *     tol_goal_for).  A requirement without such a goal is an error, never
 *     a silent pass.  The corners are then checked against the
 *     nominal design and a compass search inside the box from the worst
 *     corner and from the nominal (each key moved by 1/2, 1/4, 1/8 of its
 *     band; stopping when no move at 1/8 is worse by more than 1e-6 of the
 *     value): a response that is not monotone in a key can be worst inside
 *     the band, and then that point is the worst case.
 *
 * A panel that does not latch has no deployment time: for the longest
 * deployment it counts as the worst of all (infinitely long); for the
 * shortest, the latch speed and the latch energy it does not count.
 *
 * Threads: each function may run on a worker on a design of its own (the
 * screen's W job); tol_worst_case_ex starts worker threads of its own (the
 * cases, each on a thread of its own, when there are several; else the
 * corners and the grid of the one case), at most tol_threads_get() of
 * them, and calls its progress hook from the thread that called it.  The
 * answer is the one-thread answer whatever the thread count.
 * tol_set_values writes through design_assign_number.
 */
#ifndef DEPLOYSIM_TOLERANCE_H
#define DEPLOYSIM_TOLERANCE_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "model.h"
#include "run.h"
#include "study.h"
#include "tol_goal.h"
#include "tol_memo.h"
#include "tol_threads.h"

#define TOL_EXHAUSTIVE_MAX 12       /* up to 2^12 corners are all run       */
/* After the corners, a grid over the box: the most values a key (3 ..
 * TOL_GRID_LEVELS_MAX, the band's ends included) whose grid holds at most
 * TOL_GRID_RUNS points (TOL_GRID_RUNS_COMPLIANT with a compliant latch);
 * none when 3 values would hold more.  Then the compass search starts from
 * each goal's worst point, grid included. */
#define TOL_GRID_RUNS 1024
#define TOL_GRID_RUNS_COMPLIANT 128
#define TOL_GRID_LEVELS_MAX 33

/* The case list: index 0 is the nominal design, 1..ncases its named cases.
 * tol_case_name(d, 0) is "nominal". */
const char *tol_case_name(const design *d, size_t index);

/* D with case INDEX applied (0: a copy of D) into *OUT. */
ds_status tol_case_design(const design *d, size_t index, design *out, diag *e);

/* The nominal value of tolerance T in design D, and its band (SI, >= 0). */
double tol_nominal(const design *d, const design_tolerance *t);
double tol_band(const design *d, const design_tolerance *t);

/* Check that every tolerance of D keeps its key in range at both ends of
 * its band.  The error names the key and where the tolerance was set. */
ds_status tol_check(const design *d, diag *e);

/* The SI values of D's toleranced keys at point U (u[k] in [-1, 1]). */
void tol_values(const design *d, const double *u, double *values);

/* Set D's toleranced keys to VALUES (as tol_values gives them) in place:
 * the fast path of a sample (no copy of the design). */
void tol_set_values(design *d, const double *values);

/* (the goals, tol_goal and tol_goal_*: tol_goal.h) */

typedef struct tol_worst_one {
    int searched;                   /* 1: the goal was searched (the fixed
                                       goals always; the others when a
                                       requirement asks for them)           */
    const char *requirement;        /* the requirement that asks for it (the
                                       settings key's name), or NULL        */
    int found;                      /* 0: no run counts for this goal        */
    size_t case_index;              /* 0 nominal, 1.. named cases            */
    double u[DESIGN_TOL_MAX];       /* the corner: -1 or +1 per tolerance    */
    double values[DESIGN_TOL_MAX];  /* the toleranced keys' SI values there  */
    double objective;
    /* the judged run (run.h's record: model result, that design's
     * motorisation margins, its requirements, its warning codes) */
    run_result run;
    const char *method;             /* "corners": the worst of every corner;
                                       "corners+interior": a point inside the
                                       box is worse than every corner;
                                       "search": more than TOL_EXHAUSTIVE_MAX
                                       keys, found by the search            */
    double corner_objective;        /* the worst corner's (for the warning)  */
    tol_goal goal;                  /* the row's goal                        */
} tol_worst_one;

#define TOL_OWN_MAX 32

typedef struct tol_worst {
    size_t ntol;                    /* toleranced keys (k)                   */
    size_t ncases;                  /* cases searched                         */
    int exhaustive;                 /* 1: all 2^k corners of every case run   */
    size_t grid_levels;             /* the box grid's values a key, 0: none.
                                       Guarantee: a region of the box where a
                                       goal is worse than its worst case found,
                                       that holds a cube of side 2/(levels-1)
                                       of the bands (the grid's spacing) in
                                       every key, holds a grid run, so it
                                       cannot be missed; narrower peaks can */
    size_t runs;                    /* model runs spent                       */
    tol_worst_one w[TOL_GOALS];     /* each goal's worst over all the cases:
                                       the worst of each case's own search  */
    /* Each case is searched on its own (from its own worst corners), and
     * when the cases set different requirements (own_searched) the worst
     * over all the cases need not be the worst against each case's own:
     * a cold case's own deploy_time_min, a shorter deployment in a hot case
     * that sets none.  own[0..nown) are the cases' worst cases that fail
     * their case's requirement of their goal where w[goal] does not fail
     * it: rows of their own, counted in the verdict (beyond TOL_OWN_MAX:
     * own_dropped, and the verdict says so). */
    int own_searched;
    size_t nown, own_dropped;
    tol_worst_one own[TOL_OWN_MAX];
} tol_worst;

/* W's rows: each goal's (w[0..TOL_GOALS), found or not), then the cases'
 * own (own[0..nown)); row I of tol_worst_rows(W). */
size_t tol_worst_rows(const tol_worst *w);
const tol_worst_one *tol_worst_row(const tol_worst *w, size_t i);

/* The verdict of W's worst cases against the requirements: into *FAILS
 * and *JUDGED the rows that fail one and the rows judged (found, with
 * requirements); BUF (may be NULL) gets "2 of 7 worst cases FAIL:
 * lowest_motorisation_margin (hot) fails motorisation_margin_min, ...",
 * "all 7 worst cases pass" or "no requirements" (D names the cases; it
 * may be NULL when BUF is). */
void tol_worst_verdict(const design *d, const tol_worst *w, int *fails, int *judged, char *buf, size_t len);

/* How W was searched, in words: "all 2^4 corners of 4 toleranced keys in
 * 3 cases, the nominal and a search inside the box (148 runs)", or that
 * the corners came from the sensitivities, with the stopping rule. */
void tol_worst_describe(const tol_worst *w, char *buf, size_t len);

/* For a worst case inside the box (method "corners+interior", or a search
 * that ended inside): "highest_latch_speed is not monotone in
 * motor.inductance: its worst value (7.14) is inside the band, 3.1 % worse
 * than the worst corner's"; "" when the worst case is a corner. */
void tol_worst_warning(const design *d, const tol_worst *w, tol_goal g, char *buf, size_t len);

/* The worst cases of design D (at its own R_ext) over the cases
 * FIRST_CASE .. LAST_CASE (indices as above) and the corners of D's
 * tolerances.  A solver failure at a corner is an error (DS_ERR_SOLVER). */
ds_status tol_worst_case(const design *d, size_t first_case, size_t last_case,
                         tol_worst *out, diag *e);

/* The same, calling PROGRESS(runs done, runs planned, USER) every 64 runs
 * (NULL: never); a nonzero return stops the search (DS_ERR_INPUT,
 * "interrupted"). */
typedef int (*tol_progress_fn)(size_t done, size_t total, void *user);

/* (the thread count, tol_threads_set and tol_threads_get: tol_threads.h) */

ds_status tol_worst_case_ex(const design *d, size_t first_case, size_t last_case, tol_progress_fn progress,
                            void *user, tol_worst *out, diag *e);

/* A memo of a search's model runs, by case and point, for a second search
 * of a design that differs from the first only in its requirements (whose
 * keys no run reads): tol_margin_below_zero after tol_worst_case_ex.  A
 * point found there is judged again (margins, requirements) without a
 * run; the answer is the one without the memo.  The caller owns it: one
 * memo for one design (a new one for another R_ext, case set or
 * tolerance).  (tol_memo_new, tol_memo_free, tol_memo_hits: tol_memo.h.) */
ds_status tol_worst_case_memo(const design *d, size_t first_case, size_t last_case, tol_progress_fn progress,
                              void *user, tol_memo *memo, tol_worst *out, diag *e);

/* Without requirements.motorisation_margin_min set (in D or a case), the
 * standards' own bound, a margin not below 0 (ECSS-E-ST-33-01C 4.7.5.3,
 * NASA-STD-5017B eq. 4-1; margin.h), is still searched over the tolerances
 * of cases FIRST..LAST as that requirement at 0 would be: a corner (or
 * point inside) below 0 is a warning in RW naming it.  W is scratch;
 * PROGRESS as tol_worst_case_ex's; MEMO (NULL: none) the first search's,
 * when it was of D itself.  Every face that searches a worst case adds it
 * (--worst-case, --report). */
ds_status tol_margin_below_zero(const design *d, size_t first, size_t last, tol_progress_fn progress, void *user,
                                tol_memo *memo, tol_worst *w, diag_warnings *rw, diag *e);

/* The design worst case ONE of D ran: its case's design with each
 * toleranced key at the corner's (or interior point's) value, into OUT;
 * for that design's own warnings and notes (run_design_notes). */
ds_status tol_worst_design(const design *d, const tol_worst_one *one, design *out, diag *e);

#endif
