/* SPDX-License-Identifier: MIT */
/* tol_threads: the worst-case search's threads (tolerance.h includes this
 * header): how many (tol_threads_set, tol_threads_get), and the pool that
 * searches the cases on them, each case on one thread.
 *
 * Threads: the count is an atomic, set and read from any thread;
 * tol_threads_cases calls its progress hook from the thread that called it
 * only, and each case's search from a worker (with the caller's model stop
 * hook).
 */
#ifndef DEPLOYSIM_TOL_THREADS_H
#define DEPLOYSIM_TOL_THREADS_H

#include <stddef.h>
#include "diag.h"

#define TOL_THREADS_MAX 8           /* the most threads a search starts    */

/* The worst-case search's thread count: N (1 .. 8; 0 restores the default,
 * every CPU up to 8).  Set it before a search starts (--threads). */
void tol_threads_set(unsigned n);
unsigned tol_threads_get(void);

/* PROGRESS(runs done, runs planned, USER): nonzero stops (tol_progress_fn's
 * shape). */
typedef int (*tol_threads_progress_fn)(size_t done, size_t total, void *user);

/* Case C's search, calling PROGRESS(done, planned, PUSER) as it runs (a
 * nonzero return: stop); USER is tol_threads_cases' FN_USER. */
typedef ds_status (*tol_threads_case_fn)(size_t c, tol_threads_progress_fn progress, void *puser, void *user,
                                         diag *e);

/* The cases FIRST..LAST on NTH threads (at most TOL_THREADS_MAX, and no
 * more than the cases): each worker takes the next case not taken and
 * runs FN on it alone (its own passes on one thread, into a place of the
 * case's own); the caller merges them in case order, as the sequential
 * loop does, so the answer and the run count are the sequential ones.
 * PROGRESS (may be NULL) is called from this thread only, first with EST
 * runs planned, then with the runs of every case so far against the
 * planned runs of the cases begun (an estimate for the others from them);
 * a stop it asks for reaches every worker at its next run.  The first case
 * (in order) that failed is the error, as the sequential loop would report
 * it; else a stop is DS_ERR_INTERRUPTED. */
ds_status tol_threads_cases(size_t first, size_t last, unsigned nth, size_t est, tol_threads_case_fn fn,
                            void *fn_user, tol_threads_progress_fn progress, void *user, diag *e);

#endif
