/* SPDX-License-Identifier: MIT */
/* sheet_select: the screen's hardware trade (the H key), without drawing:
 * the same study batch mode's --select runs (select.h: every motor preset
 * times every gearhead preset and ratio on the design's search path,
 * ranked by the widest window, passing rows first) on the design the sheet
 * holds, on a few threads, stoppable (a stop keeps the rows judged); and
 * the chosen row loaded into the sheet (motor, gearhead, ratio and R_ext)
 * as one undo step. */
#ifndef DEPLOYSIM_SHEET_SELECT_H
#define DEPLOYSIM_SHEET_SELECT_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "select.h"
#include "sheet.h"

#define SHEET_SELECT_THREADS_MAX 8   /* the screen stays responsive        */

typedef struct sheet_select {
    int valid;                /* a table is here (complete or stopped)      */
    int stopped;              /* stopped: the rows are those judged by then */
    unsigned long gen;        /* the sheet's design generation it is of     */
    sel_table t;              /* the rows, ranked                           */
    size_t sel, top;          /* the view's chosen row and first row shown  */
} sheet_select;

/* The trade of design D into TR (freed first), PROGRESS as for sel_run
 * (asked from the worker threads; nonzero stops).  A stop (PROGRESS, or the
 * calling thread's model stop hook) keeps the rows judged: DS_OK with
 * TR->stopped.  On another failure TR is empty and E says why (a design
 * without requirements: DS_ERR_INPUT). */
ds_status sheet_select_run(sheet_select *tr, const design *d, sel_progress_fn progress, void *user, diag *e);
void sheet_select_free(sheet_select *tr);

/* Load row K of TR into sheet S as one undo step: the trade's motor,
 * gearhead (and ratio of its family) and the row's recommended R_ext (the
 * design's own R_ext for a row without one).  DS_ERR_INPUT when TR is of
 * a design since changed (S->gen), naming it. */
ds_status sheet_select_load(sheet *s, const sheet_select *tr, size_t k, diag *e);

/* Row K's info line: what fails (or why unreachable), its design warnings,
 * the command that checks it. */
void sheet_select_row_info(const sheet_select *tr, const design *d, size_t k, char *buf, size_t len);

#endif
