/* SPDX-License-Identifier: MIT */
/* design_diff: two designs compared bit for bit, as an edited design file
 * must read back (design_edit): a value, a case's override, a tolerance,
 * and the first thing that differs, in words.  NaN equals NaN; 0 and -0
 * differ.  No state: every function is reentrant. */
#ifndef DEPLOYSIM_DESIGN_DIFF_H
#define DEPLOYSIM_DESIGN_DIFF_H

#include <stddef.h>
#include "design.h"

/* X and Y are the same bits (or both NaN). */
int design_diff_same_bits(double x, double y);

/* Key ID has the same value in A and B (a text key: the same text). */
int design_diff_same_value(const design *a, const design *b, settings_id id);

/* Case C's override of KEY (C may be NULL), or NULL. */
const design_override *design_diff_override(const design_case *c, settings_id key);

/* D's tolerance of KEY, or NULL. */
const design_tolerance *design_diff_tolerance(const design *d, settings_id key);

/* A and B (either may be NULL: not the same) are the same band. */
int design_diff_same_tolerance(const design_tolerance *a, const design_tolerance *b);

/* What of A does not read back the same in B -- a key, a case or an
 * override, a tolerance -- in words into BUF (returned); NULL: nothing. */
const char *design_diff_first(const design *a, const design *b, char *buf, size_t len);

#endif
