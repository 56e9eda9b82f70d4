/* SPDX-License-Identifier: MIT */
/* batch: the batch face of plain runs, sweeps, --solve, --design-window
 * and --cases, and --list-presets and --list-cases (the other batch faces:
 * batch_tol.h, batch_calib.h, batch_select.h).  Each returns the process
 * exit status; results go to OUT, messages to ERR. */
#ifndef DEPLOYSIM_BATCH_H
#define DEPLOYSIM_BATCH_H

#include <stdio.h>
#include "cli.h"

/* Batch mode's runs: plain runs, sweeps, --solve, --design-window, --case
 * and --cases (main hands --calibrate, --select and the tolerance studies
 * to their own faces). */
int batch_main(const cli_options *o, FILE *out, FILE *err);

/* --list-presets: name, kind, source and key figures; 2 when a preset file
 * does not load. */
int batch_list_presets(const cli_options *o, FILE *out, FILE *err);

/* --list-cases: the case names of the design the options name (after
 * --set), one a line; JSON: one object per case with the values it sets
 * (SI).  Nothing for a design without cases; 2 when it does not load. */
int batch_list_cases(const cli_options *o, FILE *out, FILE *err);

#endif
