/* SPDX-License-Identifier: MIT */
/* tol_memo: a memo of a worst-case search's model runs, by case and point
 * (tolerance.h includes this header; tol_worst_case_memo says what it is
 * for).  The caller owns it: one memo for one design (a new one for
 * another R_ext, case set or tolerance).
 *
 * Threads: every function takes the memo's lock: the worker threads of
 * one search (its corners, or its cases) share one memo.
 */
#ifndef DEPLOYSIM_TOL_MEMO_H
#define DEPLOYSIM_TOL_MEMO_H

#include <stddef.h>
#include "design.h"
#include "model.h"

typedef struct tol_memo tol_memo;
tol_memo *tol_memo_new(void);    /* NULL: out of memory (then pass NULL)  */
void tol_memo_free(tol_memo *m);
size_t tol_memo_hits(tol_memo *m); /* the points judged from it so far   */

/* The model result of case C's point U (its K keys' u) into *OUT: 1 (a
 * hit, counted), or 0 when the memo does not hold it. */
int tol_memo_get(tol_memo *m, size_t c, const double *u, size_t k, model_result *out);

/* Keep case C's point U's result R (out of memory: not kept, only run
 * again). */
void tol_memo_put(tol_memo *m, size_t c, const double *u, size_t k, const model_result *r);

#endif
