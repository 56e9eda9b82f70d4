/* report: batch results as an aligned text table, JSON lines or CSV. */
#ifndef DEPLOYSIM_REPORT_H
#define DEPLOYSIM_REPORT_H

#include <stdio.h>
#include "diag.h"
#include "model.h"

typedef enum report_format { REPORT_TEXT = 0, REPORT_JSON, REPORT_CSV } report_format;

int report_format_parse(const char *s, report_format *f);

/* Warnings that belong to one run (besides the design's): an energy balance
 * that does not close, a run that did not deploy. */
void report_run_warnings(const model_result *r, diag_warnings *w);

/* Before the runs: the text table's title and header, or the CSV header. */
void report_begin(FILE *out, report_format f, const char *design_name);

/* One run.  DESIGN_W are the design's physics warnings, carried in every
 * JSON/CSV row; NOTES say which presets the parts came from and which values
 * were derived (JSON rows carry them; the text table prints both once in
 * report_end). */
void report_run(FILE *out, report_format f, const model_result *r,
                const diag_warnings *design_w, const diag_warnings *notes);

void report_end(FILE *out, report_format f, const diag_warnings *design_w,
                const diag_warnings *runs_w, const diag_warnings *notes);

/* Write S as a JSON string literal (with quotes). */
void report_json_string(FILE *out, const char *s);

#endif
