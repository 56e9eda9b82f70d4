/* SPDX-License-Identifier: MIT */
/* batch_calib: the batch face of calibration: --calibrate with --measured
 * and --measured-trajectory (the options are parsed in cli.c): the fit,
 * printed as text, JSON or CSV, the runs of the fitted design, --export,
 * and --plot / --report of the fitted design (batch_files.h).  The maths
 * lives in calibrate.c, the measured trajectory's reader in calib_read.c. */
#ifndef DEPLOYSIM_BATCH_CALIB_H
#define DEPLOYSIM_BATCH_CALIB_H

#include <stdio.h>
#include "calibrate.h"
#include "cli.h"

/* --measured number INDEX (from 0): 'r_ext=50ohm,deploy_time=10s,latch_speed=40
 * deg/s' -> one or two points appended at PTS[*N] (room for two).  Items are
 * split at commas that begin a new "name=" (so "1,5 s" keeps its decimal
 * comma); without r_ext, R_DEFAULT. */
ds_status batch_calib_parse_measured(const char *spec, size_t index, double r_default, calib_point *pts,
                                     size_t *n, diag *e);

/* --calibrate: returns the process exit status. */
int batch_calib_main(const cli_options *o, FILE *out, FILE *err);

#endif
