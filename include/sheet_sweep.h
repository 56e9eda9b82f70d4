/* SPDX-License-Identifier: MIT */
/* sheet_sweep: the sweep view's data, without drawing: deployment time and
 * latch speed of a design against R_ext (study.h's sweep), the range the
 * requirements' edge sets, and whether data already computed serve a
 * design.  It knows no sheet: the sheet (sheet.h) keeps one and updates it
 * on rerun; the screen's worker thread computes one on copies. */
#ifndef DEPLOYSIM_SHEET_SWEEP_H
#define DEPLOYSIM_SHEET_SWEEP_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "model.h"

/* The sweep view's data: deployment time and latch speed of the design
 * against R_ext, recomputed with the design while the view is shown. */
#define SHEET_SWEEP_POINTS 150
typedef struct sheet_sweep {
    int enabled;                          /* keep it current on rerun     */
    size_t n;                             /* points computed              */
    double from, to;                      /* R_ext range, ohm             */
    double r_ext[SHEET_SWEEP_POINTS];
    double deploy_time[SHEET_SWEEP_POINTS];   /* s, NaN: no latch         */
    double latch_speed[SHEET_SWEEP_POINTS];   /* rad/s, NaN: no latch     */
    unsigned char pass[SHEET_SWEEP_POINTS];   /* every requirement passes */
    size_t nreq;                          /* requirements set            */
    model_kind kind;                      /* the model the sweep ran      */
    int failed;                           /* points the solver failed on  */
    int cached;                           /* *OF (sheet_sweep_compute) is
                                             the design the data are of,
                                             R_ext aside                  */
    double scan_hi;                       /* the coarse scan's range end
                                             (NaN: no edge below 10 kohm) */
    size_t scans, reuses;                 /* updates that ran / reused     */
    int stopped;                          /* stopped before its end: the
                                             first n points are kept      */
    int by_caller;                        /* sheet_rerun leaves the data
                                             alone: the screen computes
                                             them on its worker thread    */
} sheet_sweep;

/* Progress of a long computation: DONE of TOTAL runs; != 0 stops it. */
typedef int (*sheet_sweep_progress_fn)(size_t done, size_t total, void *user);

/* Compute the data on design D (its model in use USED), touching no sheet
 * (a worker thread runs it on copies; sheet_sweep_update on the sheet's): SW holds the data of design *OF on
 * entry and of D on return (*OF then is D).  PROGRESS (NULL: none) may stop
 * it, and so may the thread's stop hook (model.h) mid-run: then DS_OK with
 * SW->stopped, the points done kept (SW->n of them, in order; none when it
 * stopped in the coarse scan). */
ds_status sheet_sweep_compute(sheet_sweep *sw, design *of, const design *d, model_kind used,
                              sheet_sweep_progress_fn progress, void *user, diag *e);
/* Whether designs A and B run alike at every R_ext: every value but R_ext
 * is the same. */
int sheet_sweep_same_but_rext(const design *a, const design *b);
/* Whether SW (the data of design *OF) serve D (its model in use USED) as
 * they are: the same design but for R_ext, every point computed, and the
 * range they cover holds what is needed and not more than twice that. */
int sheet_sweep_reusable(const sheet_sweep *sw, const design *of, const design *d, model_kind used);

#endif
