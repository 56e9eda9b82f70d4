/* SPDX-License-Identifier: MIT */
/* batch_files: the files batch mode writes after its runs, --plot (the
 * family's SVG) and --report (the Markdown report and its figures), for
 * the faces batch, batch_calib and batch_select (the options are parsed
 * in cli.c).  The formats live in mdreport.c, svg.c and tornado.c. */
#ifndef DEPLOYSIM_BATCH_FILES_H
#define DEPLOYSIM_BATCH_FILES_H

#include <stdio.h>
#include "cli.h"

/* What a face adds to the report: the calibration's text summary and its
 * warnings (batch_calib), the "Hardware trade" section (Markdown,
 * selreport_markdown; --report with --select).  Each may be NULL. */
typedef struct batch_files_extras {
    const char *calibration;
    const diag_warnings *warnings;
    const char *trade;
} batch_files_extras;

/* The R_ext values of the family (RETXS: CLI_MAX_FAMILY_REXT): --rext,
 * else the design's. */
ds_status batch_files_rexts(const cli_options *o, const design *d, double *rexts, size_t *nr, diag *e);

/* --plot and --report for design D and its family (the --rext values, else
 * the design's R_ext): atomic files; nothing when neither was asked for. */
ds_status batch_files_write(const cli_options *o, const design *d, diag *e);

/* batch_files_write with the report's "Hardware trade" section TRADE
 * (Markdown, selreport_markdown; --report with --select). */
ds_status batch_files_write_trade(const cli_options *o, const design *d, const char *trade, diag *e);

/* batch_files_write for the family at REXTS[0..NR) with the extras X (or
 * NULL). */
ds_status batch_files_write_at(const cli_options *o, const design *d, const double *rexts, size_t nr,
                               const batch_files_extras *x, diag *e);

/* What batch_files_write would refuse of its files' names and places (a
 * file there without --force, ...), the message naming the option: for a
 * command to call before its first run. */
ds_status batch_files_check(const cli_options *o, const design *d, diag *e);

/* Every output the options name (--export, --trajectory, --samples-out,
 * --plot, --report and the report's figures), checked against each other
 * by file before anything is written (outfile_check_distinct): for every
 * batch face, before it starts. */
ds_status batch_files_check_distinct(const cli_options *o, diag *e);

/* The report's figure PATH for report REPORT: REPORT without ".md", then
 * SUFFIX ("-deployment.svg"); LINK receives its name relative to the
 * report's folder. */
ds_status batch_files_figure_path(const char *report, const char *suffix, char *path, size_t len,
                                  const char **link, diag *e);

#endif
