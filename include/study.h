/* SPDX-License-Identifier: MIT */
/* study: questions asked of many runs of one design, above the model and
 * below batch mode and the screen (both call the same functions):
 *
 *   - (the quantities of a run and the design's requirements judged on it
 *     are the run layer's: include/run.h);
 *   - (value ranges as users type them, "0:100:0.5", "1:1000*40",
 *     "0,10,20", are include/study_range.h's: this header includes it);
 *   - sweeps over one or more keys (a grid, the last axis fastest), streamed
 *     point by point to a callback: memory does not grow with the count;
 *   - solving a key for a target ("deploy_time=8s"): bracket by a scan over
 *     a range, refine by Brent's method; every root, or the reachable range;
 *   - the design window: where along a key every requirement passes, and the
 *     value with the largest smallest relative margin.
 *
 * Quantities and limits are SI (s, rad/s, J, A).  A panel that does not
 * latch has no deployment time, latch speed or latch energy: those
 * quantities are NaN and every time, speed and latch-energy requirement
 * fails.
 *
 * Threads: no global state: a search or sweep may run on a worker thread on
 * a copy of the design (the screen's solve and sweep jobs); its progress
 * hook is called from the thread running it.
 */
#ifndef DEPLOYSIM_STUDY_H
#define DEPLOYSIM_STUDY_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "model.h"
#include "run.h"
#include "study_range.h"
#include "study_search.h"
#include "units.h"

/* ---- sweeps --------------------------------------------------------------- */

#define STUDY_MAX_AXES 4

typedef struct study_axis {
    settings_id key;
    const study_range *range;
} study_axis;

/* One point of a sweep, handed to the callback. */
typedef struct study_point {
    size_t index;                    /* 0, 1, ... in output order            */
    size_t naxes;
    const study_axis *axes;
    double values[STUDY_MAX_AXES];   /* SI value of each axis' key            */
    double r_ext;                    /* the run's R_ext, ohm                  */
    ds_status status;                /* DS_OK, or DS_ERR_SOLVER (see error)   */
    const char *error;               /* the solver's message when it failed   */
    const run_result *run;           /* the judged run (model result, margins,
                                        requirements, its warning codes):
                                        NULL before the run (see before) and
                                        when its solver failed               */
    const design *design;            /* the design the point runs: the base
                                        with each axis' value set            */
} study_point;

/* Return 0 to go on, anything else to stop the sweep (returned as
 * DS_ERR_IO: the callback says why). */
typedef int (*study_point_fn)(const study_point *pt, void *user);

typedef struct study_sweep_opts {
    double dt;                  /* trajectory sample interval (with sample) */
    model_sample_fn sample;     /* NULL: no trajectory; a point whose full
                                   model "auto" reruns reduced starts again
                                   at t = 0                                 */
    void *sample_user;
    study_point_fn before;      /* NULL, or called before each point's run  */
    model_kind kind;            /* MODEL_AUTO (simulation.model) or forced   */
} study_sweep_opts;

/* Whether every point of the grid gives a valid design (the cross-key
 * rules: latch beyond start, R + R_ext > 0), checked at the grid's corners
 * and every list value; study_sweep checks it too, before its first run. */
ds_status study_sweep_check(const design *d, const study_axis *axes, size_t naxes, diag *e);

/* Run D at every point of the grid of AXES (the first axis outermost),
 * calling FN after each run.  Memory is one design copy whatever the count.
 * A solver failure is a point with status DS_ERR_SOLVER, not an error; an
 * invalid design at a point (a swept angle crossing another) is. */
ds_status study_sweep(const design *d, const study_axis *axes, size_t naxes,
                      const study_sweep_opts *opts, study_point_fn fn, void *user, diag *e);

/* ---- searches over one key: solve and design window ------------------- */

/* (the search, its base grid and resolution are include/study_search.h's) */

/* "0.1 ohm near 0, 2.9 % of the value above it", and when there is a
 * latching stretch's grid "; within 0 .. 0.226 N m/rad, where it latches:
 * 2.3e-07 N m/rad near 0, 0.288 % of the value above it" */
void study_resolution_describe(const study_search_res *r, settings_id key, char *buf, size_t len);

typedef struct study_target {
    run_quantity q;
    double value;               /* SI                                        */
} study_target;

/* Parse "deploy_time=8s", "latch_speed=5deg/s", "latch_energy=2mJ",
 * "peak_current=0.1A" (a bare number is SI).  0, or -1 + ERR. */
int study_target_parse(const char *text, study_target *t, char *err, size_t len);

#define STUDY_MAX_ROOTS 16

typedef struct study_solution {
    size_t nroots;
    double x[STUDY_MAX_ROOTS];           /* the key's SI value at each root   */
    double residual[STUDY_MAX_ROOTS];    /* quantity - target there, SI       */
    model_result result[STUDY_MAX_ROOTS];
    /* the quantity over the scan (for "unreachable"): its range, where the
       ends occur, and the scan points where it is undefined (no latch) */
    double q_min, q_max, x_at_min, x_at_max;
    size_t n_defined, n_undefined;
    double undef_from, undef_to;         /* smallest, largest such x          */
    size_t runs;                          /* model runs spent                  */
    int solver_failures;                  /* scan points where the solver failed */
    size_t nfound;                        /* roots found (> nroots: not kept)   */
    study_search_res res;                 /* what the scan can miss (study_search.h)     */
} study_solution;

/* Find every value of S->key in [from, to] where T's quantity equals its
 * value: the refined scan (study_search.h) brackets sign changes, its local maxima
 * and minima are searched (golden section) so that a target reached only
 * between two runs is bracketed too, and Brent's method refines each root
 * to about 1e-13 of the range.  The reachable range (q_min .. q_max) comes
 * from the same refined scan.  DS_OK also when nothing is found (nroots 0;
 * study_solution_explain says why). */
ds_status study_solve(const design *d, const study_target *t, const study_search *s,
                      study_solution *out, diag *e);

/* "deploy_time = 30 s is not reachable: over circuit.external_resistance
 * 0 .. 10000 ohm it ranges from 1.23 s (at 10000 ohm) to 12.3 s (at 0 ohm)" */
void study_solution_explain(const study_solution *sol, const study_target *t,
                            const study_search *s, char *buf, size_t len);

#define STUDY_MAX_WINDOWS 16
#define STUDY_MAX_EXCL 8

/* The recommended value keeps this fraction of its value from a window
 * edge that is a latching cliff (the run just outside does not latch): a
 * little less R_ext, a little more friction, and the panel would not latch.
 * A window too narrow for the guard is recommended at its middle. */
#define STUDY_CLIFF_GUARD 0.10

typedef struct study_window {
    size_t nwindows;
    double from[STUDY_MAX_WINDOWS], to[STUDY_MAX_WINDOWS]; /* SI, refined   */
    double recommended;          /* NaN when there is no window             */
    double min_margin_rel;       /* smallest relative margin there          */
    double cliff;                /* the latching cliff the recommendation is
                                    kept from (STUDY_CLIFF_GUARD), or NaN   */
    /* per requirement, where it fails along the search (refined edges) */
    size_t nreq;
    struct {
        const char *name;
        size_t nfail;
        double fail_from[STUDY_MAX_EXCL], fail_to[STUDY_MAX_EXCL];
    } excl[RUN_REQ_MAX];
    size_t runs;
    study_search_res res;        /* what the scan can miss (study_search.h)          */
    size_t solver_failures;      /* scan points where the solver failed     */
} study_window;

/* The intervals of S->key where every requirement of D passes, from the
 * refined scan (study_search.h): each window's edges by Brent's method on the margin
 * that crosses 0 (to about 1e-12 of the range; where that point still fails,
 * by bisection on passing itself: an edge is a passing run within that of a
 * failing one), its interior checked at
 * runs no further apart than the resolution (a window is split where one
 * fails), and the value that maximises the smallest relative margin, kept
 * STUDY_CLIFF_GUARD of its value from an edge that is a latching cliff.  DS_ERR_INPUT when D sets no
 * requirement; an empty window is DS_OK (nwindows 0). */
ds_status study_design_window(const design *d, const study_search *s, study_window *w, diag *e);

/* "no circuit.external_resistance in 0 .. 10000 ohm meets every
 * requirement: deploy_time_max fails on 0 .. 3.2 ohm; ..." */
void study_window_explain(const study_window *w, const study_search *s, char *buf, size_t len);

/* Why quantity Q of design D cannot change with KEY, from the model's
 * structure (not from runs), or NULL when it may: the motorisation margin
 * is quasi-static (no R_ext in it); the deployment time, latch speed and
 * latch energy are taken at the first arrival at the latch, before any
 * contact, so the contact law's keys cannot reach them when the pawl sits
 * at the stop (latch.free_play = 0); latch.impact_threshold only decides
 * which contacts count in latch_impacts. */
const char *study_quantity_independent(const design *d, run_quantity q, settings_id key);

/* Run D with KEY at SI value X (R_ext or any numeric key) and judge it
 * (run_design): the building block of the searches, for callers that rerun
 * at a found value. */
ds_status study_run_at(const design *d, settings_id key, double x, run_result *r, diag *e);

/* "ohm" or the key's display unit, and the factor from SI to it. */
const char *study_key_unit(settings_id key, double *si_per_unit);

#endif
