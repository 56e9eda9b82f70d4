/* SPDX-License-Identifier: MIT */
/* sheet_sens: the screen's tornado view's data (the T key), without
 * drawing: the one-at-a-time sensitivities of the design the sheet holds,
 * by the very computation --batch --sensitivity makes (sensitivity.h's
 * sens_run on the nominal case), so that the screen's bars and end values
 * are batch mode's numbers.  A design without tolerances gets every
 * numeric key at +-SHEET_SENS_ALL_FRACTION, as --sensitivity-all 10% does
 * (and the view says so).  A worker thread runs it on a copy of the
 * design (ui_job.h); the quantity the view shows cycles over the ones the
 * design reports. */
#ifndef DEPLOYSIM_SHEET_SENS_H
#define DEPLOYSIM_SHEET_SENS_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "sensitivity.h"

/* The move of every numeric key when the design has no tolerances. */
#define SHEET_SENS_ALL_FRACTION 0.10

typedef struct sheet_sens {
    int valid;              /* r holds keys: complete, or stopped part-way */
    int stopped;            /* stopped (Esc) after r.nkeys of total keys   */
    int failed;             /* the study failed: error says why            */
    size_t total;           /* the keys it moves (known after the nominal) */
    unsigned long gen;      /* the sheet's design generation it is of      */
    double r_ext;           /* the design's R_ext, ohm                     */
    char error[1024];
    sens_result r;
} sheet_sens;

/* The sensitivities of design D (the sheet's: its nominal case, as batch
 * mode's --sensitivity without --case) into T: its toleranced keys, or
 * without tolerances every numeric key at +-SHEET_SENS_ALL_FRACTION.
 * PROGRESS (NULL: none) after every key; a nonzero return, or the model's
 * stop hook, stops it: DS_ERR_INTERRUPTED, T keeping the keys done
 * (T->stopped).  Another error: T->failed and T->error.  Touches nothing
 * else (a worker thread runs it). */
ds_status sheet_sens_run(sheet_sens *t, const design *d, sens_progress_fn progress, void *user, diag *e);

/* The next quantity after Q (DIR +1) or before it (DIR -1) of those R
 * reports, wrapping round; Q itself when it is the only one. */
sens_qty sheet_sens_next_quantity(const sens_result *r, sens_qty q, int dir);

/* The quantity the view shows for Q asked: Q when R reports it, else the
 * first one R reports at or after it. */
sens_qty sheet_sens_quantity(const sens_result *r, sens_qty q);

/* Words for quantity Q ("deploy time", "ECSS margin"). */
const char *sheet_sens_quantity_words(sens_qty q);

/* What the keys are, in words: "4 toleranced keys, each at the ends of its
 * band" or "no tolerances in the design: 31 numeric keys at -10 % and
 * +10 % of their values (as --sensitivity-all 10%)". */
void sheet_sens_describe(const sheet_sens *t, char *buf, size_t len);

#endif
