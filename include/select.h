/* SPDX-License-Identifier: MIT */
/* select: the hardware trade (--select) -- every motor preset times every
 * gearhead preset (times each ratio of a gearhead's family) judged for the
 * user's design: the short-circuit damping c0 = n^2 k_t k_e / R at the gear
 * output; a combination that misses a requirement even at R_ext = 0 (the
 * most damping it has) is "unreachable" without a search; for the others
 * the design window over R_ext in the nominal design and every named case
 * (study_design_window, its resolution), the recommended R_ext, its worst
 * case (tol_worst_case, when the design has tolerances), the lock-up gear
 * torque against the gearhead's ratings, the motorisation margins, the mass;
 * a verdict per row and a deterministic ranking.
 *
 * A row's design is the user's with "motor=M", "gearbox=G" and the
 * member's "gearbox.KEY=VALUE" assignments applied (design_set_assignment)
 * and R_ext set: sel_row_design rebuilds it, and the assignments are what
 * the faces print for a user to rerun.  The study layer: it writes to no
 * stream.
 *
 * Threads: sel_run runs the rows on NTHREADS workers, each on designs of
 * its own; the rows and their order do not depend on the count.
 */
#ifndef DEPLOYSIM_SELECT_H
#define DEPLOYSIM_SELECT_H

#include <stddef.h>
#include "design.h"
#include "design_read.h"
#include "diag.h"

typedef enum sel_verdict { SEL_PASSES = 0, SEL_FAILS, SEL_UNREACHABLE } sel_verdict;
const char *sel_verdict_name(sel_verdict v);   /* "passes", "fails", "unreachable" */

typedef enum sel_rank { SEL_RANK_WINDOW = 0, SEL_RANK_MARGIN, SEL_RANK_GEAR_TORQUE, SEL_RANK_MASS } sel_rank;
/* "window", "margin", "gear_torque", "mass": 0, or -1 */
int sel_rank_parse(const char *s, sel_rank *r);
const char *sel_rank_name(sel_rank r);         /* the inverse: "window", ... */

#define SEL_SETS_MAX (PRESET_FAMILY_MEMBER_SETS + 3)
#define SEL_WARNINGS_MAX 4          /* a row's design warnings kept         */

typedef struct sel_row {
    char motor[64], gearhead[64];   /* preset names                          */
    double ratio;
    int stages;                     /* 0: not given                          */
    size_t nsets;                   /* the assignments that make the row's   */
    char set[SEL_SETS_MAX][100];    /* design: motor=, gearbox=, gearbox.*= */
    double c0;                      /* n^2 k_t k_e / R, N m s/rad            */
    sel_verdict verdict;
    char fails[512];                /* what fails, or why unreachable; ""    */
    /* the window (all cases): the interval holding r_ext, NaN when none    */
    double win_from, win_to, window_rel; /* window_rel: (to - from) / r_ext  */
    size_t nwindows;
    double r_ext;                   /* the recommended R_ext, ohm; NaN       */
    double min_margin_rel;          /* smallest relative requirement margin  */
    double resolution_rel;          /* the window's relative resolution      */
    int worst_judged;               /* 1: the design has tolerances          */
    int worst_fails;                /* worst cases failing a requirement     */
    char worst[256];                /* tol_worst_verdict's words             */
    int rigid;                      /* 1: rigid latch, no lock-up figure     */
    double gear_torque;             /* N m at r_ext (compliant latch), NaN   */
    double rated_torque, peak_torque; /* the gearhead's, NaN: not given      */
    double gear_torque_margin;      /* (peak - T) / peak (rated without a
                                       peak rating); NaN: no figure          */
    double margin_ecss, margin_nasa;/* motorisation margins (independent of R_ext) */
    double mass;                    /* kg, motor + gearhead; NaN unless both */
    int eta_given;                  /* 0: the gearhead gives no efficiency:
                                       judged lossless (the default 1)      */
    size_t runs;
    size_t nwarnings;               /* the row's design's own warnings at   */
    char warnings[SEL_WARNINGS_MAX][320]; /* r_ext (run_design_notes)       */
    int done;                       /* 1: judged (a stop leaves rows undone) */
} sel_row;

/* After each row judged: DONE of TOTAL rows, RUNS so far.  Called from
 * the worker threads, one call at a time; nonzero stops the trade (no row
 * is started after it). */
typedef int (*sel_progress_fn)(size_t done, size_t total, size_t runs, void *user);

typedef struct sel_opts {
    const char *motors, *gearheads; /* fnmatch globs on preset names; NULL: all */
    sel_rank rank;
    unsigned threads;               /* workers, at least 1                   */
    sel_progress_fn progress;       /* NULL, or see above                    */
    void *progress_user;
} sel_opts;

typedef struct sel_skip {
    char name[64];
    char why[256];
} sel_skip;

typedef struct sel_table {
    size_t n;
    sel_row *rows;                  /* ranked                                */
    size_t nskip;                   /* presets not judged (a gearhead without
                                       ratio, a file that does not load)     */
    sel_skip skip[32];
    size_t runs;
    size_t total;                   /* rows planned: n < total after a stop  */
    /* The damping the design's requirements need, whatever the motor: the
     * design window over gearbox.viscous_friction (output side) of the
     * user's design with the motor open-circuited (R_ext 1e9 ohm): its
     * interval nearest 0 (NaN: none, need_why says why).  A combination
     * whose c0 (plus the friction the design has) is below need_from
     * cannot reach it. */
    double need_from, need_to;
    char need_why[512];
} sel_table;

/* The rows of the trade for design D (loaded from D->path, whose folder
 * is searched first), ranked.  DS_ERR_INPUT when no motor or no gearhead
 * matches, naming the glob.  A stop (O->progress, or a run stopped by the
 * calling thread's model stop hook, which the workers are handed) returns
 * DS_ERR_INTERRUPTED with T holding the rows judged before it, ranked
 * (T->n of T->total), E saying so. */
ds_status sel_run(const design *d, const sel_opts *o, sel_table *t, diag *e);
void sel_free(sel_table *t);

/* The design of ROW: D with the row's assignments and R_ext (the
 * recommended, or D's own when there is none). */
ds_status sel_row_design(const design *d, const sel_row *row, design *out, diag *e);

#endif
