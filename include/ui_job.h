/* SPDX-License-Identifier: MIT */
/* ui_job: the screen's background work, each on a thread of its own while
 * the loop keeps handling keys, resizes and signals: the design's own runs
 * (every rerun: a design whose run takes minutes never freezes the
 * screen), W (worst case and a
 * quick Monte Carlo), the solve key's search (=), the sweep view's runs
 * (s, and after a change of the design) and the tornado view's (T, the
 * same).  A job works on a copy of the
 * design; its results are taken on the main thread when it is done, and
 * only as the results of the design it started from.  The W or solve job
 * and the sweep job may run together, beside the design's runs.  Every
 * run a job makes is stopped mid-way by a stop (model.h's stop hook), so
 * that Esc, q and the signals take effect at once. */
#ifndef DEPLOYSIM_UI_JOB_H
#define DEPLOYSIM_UI_JOB_H

#include <stddef.h>

#include "ui_app.h"

/* The design's runs and its family's (after a change, and at the start):
 * the derived rows now, the runs on the worker; while they run, the
 * results shown are of the design before (sheet.runs_pending).  A change
 * meanwhile stops them (their results are dropped) and starts them again
 * when they have ended. */
unsigned ui_job_rerun_start(ui_app *app);
/* Whether any background work runs. */
int ui_job_running(const ui_app *app);
/* The status line while it runs: "W: worst case runs 32 of 48 ..." and/or
 * "sweep: 37 of 190 runs ...". */
void ui_job_status(const ui_app *app, char *buf, size_t len);
/* Take finished jobs' results (and start the sweep's runs when the view
 * needs them); UI_REDRAW when there is news to show, at most every 100 ms
 * for progress alone. */
unsigned ui_job_poll(ui_app *app);
/* Ask every job to stop (Esc, a signal; a stopped job keeps what it has
 * done); wait up to WAIT_MS in all for them (then take what is done). */
void ui_job_stop(ui_app *app, int wait_ms);
/* Esc: stop W, the solve and the sweep's runs when any of them runs, else
 * the design's own runs (no wait: the loop takes them when they end);
 * what it stops, in words ("W and the sweep", "the design's run"). */
const char *ui_job_escape(ui_app *app);
/* W: the worst case and the Monte Carlo of the present design. */
unsigned ui_job_tol_start(ui_app *app);
/* The solve key's search (=) for TARGET: R_ext is set to the answer when it
 * is done, if the design has not changed meanwhile. */
unsigned ui_job_solve_start(ui_app *app, const char *target);
/* H: the hardware trade of the present design (sheet_select.h), its
 * table taken into app->trade when it ends; a stop (Esc) keeps the rows
 * judged.  Refused (a message) while W or a solve runs, or when the design
 * sets no requirement. */
unsigned ui_job_trade_start(ui_app *app);
/* Whether the trade runs; ask it to stop (it keeps what it judged). */
int ui_job_trade_running(const ui_app *app);
void ui_job_trade_stop(ui_app *app);
/* The sweep view's data: start its runs on the worker when the view is
 * shown and the data do not serve the present design (sheet_sweep_fresh),
 * stop a run that is for a design since changed; the caller rerun the
 * design just before.  UI_REDRAW when the view changed. */
unsigned ui_job_sweep_follow(ui_app *app);
/* The sweep's progress for its title ("37 of 190 runs"), "" when no sweep
 * runs. */
void ui_job_sweep_progress(const ui_app *app, char *buf, size_t len);

/* The tornado view's data (T): while the view is shown and its data are
 * not of the present design (nor stopped or failed on it), start its runs
 * on the worker; stop runs that are for a design since changed or for a
 * view no longer shown.  UI_REDRAW when the view changed. */
unsigned ui_job_tornado_follow(ui_app *app);
/* Whether app->sens is of the present design (done, stopped or failed). */
int ui_job_tornado_current(const ui_app *app);
/* The tornado's progress ("2 of 4 keys"), "" when none runs. */
void ui_job_tornado_progress(const ui_app *app, char *buf, size_t len);
/* Esc in the view: stop the tornado's runs, keeping the keys done; 0 when
 * none runs. */
int ui_job_tornado_escape(ui_app *app);

#endif
