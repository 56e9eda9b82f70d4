/* SPDX-License-Identifier: MIT */
/* answers: batch mode's design answers -- the --calibrate / --measured /
 * --measured-trajectory front end (fit, print, export, runs of the fitted
 * design) and the --plot / --report files written after a batch run (the
 * options are parsed in cli.c).  The maths lives in calibrate.c, margin.c,
 * svg.c and mdreport.c. */
#ifndef DEPLOYSIM_ANSWERS_H
#define DEPLOYSIM_ANSWERS_H

#include <stdio.h>
#include "calibrate.h"
#include "cli.h"

/* --measured number INDEX (from 0): 'r_ext=50ohm,deploy_time=10s,latch_speed=40
 * deg/s' -> one or two points appended at PTS[*N] (room for two).  Items are
 * split at commas that begin a new "name=" (so "1,5 s" keeps its decimal
 * comma); without r_ext, R_DEFAULT. */
ds_status answers_parse_measured(const char *spec, size_t index, double r_default, calib_point *pts,
                                 size_t *n, diag *e);

/* --calibrate: returns the process exit status. */
int answers_calibrate_main(const cli_options *o, FILE *out, FILE *err);

/* --plot and --report for design D and its family (the --rext values, else
 * the design's R_ext): atomic files; nothing when neither was asked for. */
ds_status answers_write_files(const cli_options *o, const design *d, diag *e);

/* answers_write_files with the report's "Hardware trade" section TRADE
 * (Markdown, selreport_markdown; --report with --select). */
ds_status answers_write_files_trade(const cli_options *o, const design *d, const char *trade, diag *e);

/* What answers_write_files would refuse of its files' names and places (a
 * file there without --force, ...), the message naming the option: for a
 * command to call before its first run. */
ds_status answers_check_files(const cli_options *o, const design *d, diag *e);

/* The report's figure PATH for report REPORT: REPORT without ".md", then
 * SUFFIX ("-deployment.svg"); LINK receives its name relative to the
 * report's folder. */
ds_status answers_figure_path(const char *report, const char *suffix, char *path, size_t len,
                              const char **link, diag *e);

#endif
