/* SPDX-License-Identifier: MIT */
/* study_search: the search over one key that the solve and the design
 * window share (study.h includes this header):
 *
 *   - the search's range, its base grid and what the grid guarantees (the
 *     resolution), with the progress hook the searches call;
 *   - runs of a design at values of one key, on one copy of it
 *     (study_search_ctx; study_run_at and the sweeps run through it too);
 *   - the refined scan: the base grid, the latching cliffs bisected, the
 *     grid laid again over a latching sliver, intervals split where runs
 *     differ or bend, golden sections on a curve's turns (study_search_scan,
 *     whose samples study.c's solve and window read);
 *   - Brent's root finder.
 *
 * Threads: no global state: a scan runs on the thread that calls it, on
 * its own copy of the design; the progress hook is called from that thread.
 */
#ifndef DEPLOYSIM_STUDY_SEARCH_H
#define DEPLOYSIM_STUDY_SEARCH_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "run.h"
#include "settings.h"

/* What a search has done, for a progress line after each run. */
typedef struct study_search_progress_info {
    size_t runs;                /* runs so far, this one included            */
    size_t grid_done, grid;     /* the base grid's points run, of how many
                                   (equal once it is done: then refinement) */
    const run_result *last;     /* the run just done; NULL: the solver failed */
} study_search_progress_info;

/* Return 0 to go on, anything else to stop the search: it returns
 * DS_ERR_INTERRUPTED ("interrupted after N runs"). */
typedef int (*study_search_progress_fn)(const study_search_progress_info *p, void *user);

typedef struct study_search {
    settings_id key;            /* circuit.external_resistance by default   */
    double from, to;            /* SI, from < to                             */
    size_t scan;                /* points of the base grid (see below)       */
    double log_floor;           /* a log grid's first point after from:
                                   to x this (0: 1e-5)                       */
    study_search_progress_fn progress; /* NULL, or called after every run           */
    void *progress_user;
} study_search;

/* The default search of KEY for design D: R_ext from 0 to 10 kohm; another
 * key over its valid range cut to 1/1000 .. 1000 times its present value
 * (when that is not 0), a temperature to its present value +- 200 K, each
 * cut further to where the design stays valid (a winding resistance that
 * stays positive).  The base grid: 4800 points, a log grid's first point
 * after from at 1e-6 of to (R_ext: 0.01 ohm, then 0.288 % a step); with a
 * compliant latch (latch.stiffness > 0, or the search is over it: a run
 * some milliseconds) 400 points from 1e-5 of to (0.1 ohm, then 2.93 %).
 * No progress hook. */
void study_search_default(const design *d, settings_id key, study_search *s);

/* Whether the search's base grid is logarithmic: a key that is not an angle
 * or a temperature, over from >= 0 .. to spanning more than two decades. */
int study_search_is_log(const study_search *s);

/* The base grid's point K of N (N = s->scan, at least 2): evenly spaced,
 * or, when study_search_is_log, FROM (when it is 0) and then evenly in log
 * from max(from, to * 1e-5) to TO. */
double study_search_point(const study_search *s, size_t k);

/* What the searches guarantee.  Every value where the answer could change
 * lies within max(absolute, relative * |x|) of a run that was judged: a
 * feature (a failing band, a window, a root pair, a peak) narrower than that
 * can be missed; anything wider cannot.  Besides the base grid, the scan is
 * refined adaptively between neighbours whose runs differ (outcome,
 * reversals, sticks, gear-mode switches, a requirement's pass flag), where
 * the tracked quantity is not monotone, and where the middle of three runs
 * departs from the line through its neighbours; that can find narrower
 * features, but does not promise to. */
typedef struct study_search_res {
    double absolute;            /* SI, the key's unit                        */
    double relative;            /* of |x|; 0 on a linear grid                */
    /* Where the panel latches on only a sliver of the range (fewer than a
     * quarter of the base grid's points: a key searched over its whole
     * valid range from 0), the base grid is laid again over the widest
     * latching stretch, between its latching cliffs: there the guarantee is
     * that grid's (fine_from < fine_to; both NaN when there is none). */
    double fine_from, fine_to;  /* SI                                        */
    double fine_absolute, fine_relative;
} study_search_res;

/* The resolution of search S's base grid. */
study_search_res study_search_resolution(const study_search *s);

/* ---- runs at values of one key ------------------------------------------ */

/* One copy of the design, changed at one key per run. */
typedef struct study_search_ctx {
    design *work;
    settings_id key;
    int validate;            /* the key takes part in cross-key rules       */
    size_t runs;
} study_search_ctx;

/* Set KEY of W to SI value X (VALIDATE: check the cross-key rules too;
 * ORIGIN names who set it); R_ext in range is set without an origin text
 * (the sweep's hot path). */
ds_status study_search_set_key(design *w, settings_id key, double x, int validate, const char *origin, diag *e);

/* A copy of D to run at values of KEY (study_search_ctx_free frees it). */
ds_status study_search_ctx_init(study_search_ctx *c, const design *d, settings_id key, diag *e);
void study_search_ctx_free(study_search_ctx *c);

/* Run at X; DS_ERR_SOLVER is a failed point (message in E). */
ds_status study_search_ctx_run(study_search_ctx *c, double x, run_result *r, diag *e);

/* ---- the refined scan ------------------------------------------------------ */

/* The spacing the guarantee allows at X. */
double study_search_res_at(const study_search_res *r, double x);

/* Brent's root finder (R. P. Brent, Algorithms for Minimization without
 * Derivatives, 1973, ch. 4, "zero"): inverse quadratic interpolation or the
 * secant where it stays inside the bracket [b, c] and shrinks it fast
 * enough, else bisection.  F(a) and F(b) have opposite signs.  Returns the
 * end of the final bracket (width <= 4 eps |b| + tol) where |F| is least;
 * *OK is 0 when F returned NaN inside the bracket. */
typedef double (*study_search_root_fn)(double x, void *user);

double study_search_brent(study_search_root_fn f, void *u, double a, double b, double fa, double fb, double tol,
                          int *ok);

/* One judged run of the scan. */
typedef struct study_search_sample {
    double x;
    int ok;                      /* the run finished (else: solver failure) */
    int outcome;
    size_t reversals, sticks, switches;
    unsigned pass;               /* bit i: requirement i passes             */
    double q;                    /* the tracked quantity, SI; NaN: undefined */
    double g;                    /* smallest relative margin, -1: none      */
    double m[RUN_REQ_MAX];     /* each requirement's; NaN: undefined      */
} study_search_sample;

typedef struct study_search_scan {
    study_search_ctx c;
    study_search s;
    int track_q;                 /* 1: T's quantity (solve); 0: margins     */
    run_quantity q;
    size_t nreq;
    study_search_sample *v;
    size_t n, cap;
    study_search_res res;
    size_t budget;               /* runs the refinement may still spend     */
    size_t grid_done;            /* base grid points run (progress)         */
    ds_status hard;              /* an error that is not a failed point     */
    diag *e;
    int solver_failures;
} study_search_scan;

/* A scan of D over search S (TRACK_Q 1: quantity Q, the solve; 0: the
 * margins, the design window); study_search_scan_free frees it. */
ds_status study_search_scan_init(study_search_scan *sc, const design *d, const study_search *s, int track_q,
                                 run_quantity q, diag *e);
void study_search_scan_free(study_search_scan *sc);

/* Run at X into *P; a failed solver is a sample too (ok = 0). */
ds_status study_search_scan_eval(study_search_scan *sc, double x, study_search_sample *p);

/* Judge X and insert it in order (nothing when it is there already); *OUT
 * (may be NULL) receives its sample.  Returns the hard error, if any. */
ds_status study_search_scan_add(study_search_scan *sc, double x, study_search_sample *out);

/* Curve C of sample P: the quantity (solve), or margin C (the window;
 * C = nreq: the smallest margin). */
double study_search_curve(const study_search_scan *sc, const study_search_sample *p, size_t c);

/* Whether P's run finished and latched. */
int study_search_latched(const study_search_sample *p);

/* The steps of the refined scan, in the order the searches take them: the
 * base grid; the latching cliffs bisected; the grid again over a latching
 * sliver; the intervals split (refine); golden sections on a curve's turns
 * (turns, golden).  Each returns the hard error, if any. */
ds_status study_search_scan_grid(study_search_scan *sc);
ds_status study_search_scan_cliffs(study_search_scan *sc);
ds_status study_search_scan_latched(study_search_scan *sc);
ds_status study_search_scan_refine(study_search_scan *sc);
ds_status study_search_scan_golden(study_search_scan *sc, size_t c, double sign, double a, double b, double tol);
ds_status study_search_scan_turns(study_search_scan *sc, size_t c, double sign, size_t max, double above);

#endif
