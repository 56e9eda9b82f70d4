/* SPDX-License-Identifier: MIT */
/* batch: the batch faces -- plain runs, sweeps, --solve, --design-window
 * and --cases (src/batch.c), the tolerance studies (--worst-case,
 * --monte-carlo, --summarize: src/batch_tol.c, include/batch_tol.h) and
 * --list-presets and --list-cases.  Each returns the process exit status; results go to
 * OUT, messages to ERR. */
#ifndef DEPLOYSIM_BATCH_H
#define DEPLOYSIM_BATCH_H

#include <stdio.h>
#include "cli.h"

/* Batch mode (--calibrate and the tolerance studies are dispatched from
 * here too). */
int batch_main(const cli_options *o, FILE *out, FILE *err);

/* --list-presets: name, kind, source and key figures; 2 when a preset file
 * does not load. */
int batch_list_presets(const cli_options *o, FILE *out, FILE *err);

/* --list-cases: the case names of the design the options name (after
 * --set), one a line; JSON: one object per case with the values it sets
 * (SI).  Nothing for a design without cases; 2 when it does not load. */
int batch_list_cases(const cli_options *o, FILE *out, FILE *err);

#endif
