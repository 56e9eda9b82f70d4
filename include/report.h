/* SPDX-License-Identifier: MIT */
/* report: batch results as an aligned text table, JSON lines or CSV.
 *
 * Threads: the writers may be called from any thread (their row buffers and
 * the JSON notes' cache are per thread, _Thread_local); a stream is written
 * by one thread at a time. */
#ifndef DEPLOYSIM_REPORT_H
#define DEPLOYSIM_REPORT_H

#include <stdio.h>
#include "diag.h"
#include "model.h"
#include "study.h"

typedef enum report_format { REPORT_TEXT = 0, REPORT_JSON, REPORT_CSV } report_format;

int report_format_parse(const char *s, report_format *f);

/* After a text table on OUT: the notes (unless QUIET) and the warnings, one
 * "deploysim: note: ..." / "deploysim: warning: ..." line each, on ERR, so
 * that stdout holds the table alone.  JSON and CSV: nothing (their rows
 * carry the warnings and notes in-band). */
void report_end(FILE *out, FILE *err, report_format f, int quiet, const diag_warnings *design_w,
                const diag_warnings *runs_w, const diag_warnings *notes);

/* What a table's rows carry besides a run (fixed for the whole table, so
 * that the CSV and text headers can name the columns): the requirements the
 * design sets, the swept keys, whether rows are a solve's answers. */
#define REPORT_CAL_MAX 4                     /* CALIB_MAX_KEYS (calibrate.h) */

typedef struct report_columns {
    size_t nreq;
    settings_id req_key[RUN_REQ_MAX];
    size_t nsweep;
    settings_id sweep_key[STUDY_MAX_AXES];
    int solved;
    int window;                          /* rows carry the design window   */
    int cased;                           /* rows carry "case"              */
    int worst;                           /* rows carry "worst_case" and the
                                            toleranced keys' "values"      */
    size_t nvalues;
    settings_id value_key[DESIGN_TOL_MAX];
    /* CSV of a calibration: the fit on every row (one table): each fitted
       key's value, its uncertainty and whether it is held at a bound, then
       identifiable and the fit's rms */
    size_t ncal;
    settings_id cal_key[REPORT_CAL_MAX];
} report_columns;

/* The extras of one row (NULL members: none). */
typedef struct report_extra {
    const run_reqs *reqs;              /* requirements judged on the run */
    double sweep_value[STUDY_MAX_AXES];  /* SI, one per report_columns key */
    /* solved: "solved": {"key", "value", "target", "residual",
       "resolution": {"absolute", "relative"}} (what the search can miss) */
    settings_id solved_key;
    double solved_value, solved_target, solved_residual;
    study_search_res solved_res;
    /* window: the design window (CSV and text; JSON prints its own line) */
    const study_window *window;
    const char *case_name;               /* "nominal", "cold" (cased)      */
    const char *worst_case;              /* "longest_deploy_time" (worst)  */
    const char *worst_method;            /* "corners", "corners+interior",
                                            "search" (worst; JSON "method") */
    double values[DESIGN_TOL_MAX];       /* SI, one per value_key (worst)  */
    double cal_value[REPORT_CAL_MAX], cal_sigma[REPORT_CAL_MAX]; /* SI; NaN: none */
    int cal_at_bound[REPORT_CAL_MAX];
    int cal_identifiable;
    double cal_rms;
} report_extra;

/* The columns for design D with the given swept keys. */
void report_columns_for(report_columns *c, const design *d, const settings_id *sweep, size_t nsweep);

/* Add a column for each requirement design D sets that C lacks (a named
 * case's own requirement, when the rows are the cases'), in the order the
 * requirements are judged.  A row's cell is its requirement of the same
 * key ("-" where the row's design does not set it). */
void report_columns_add_reqs(report_columns *c, const design *d);

/* The rows are those of D's cases FIRST..LAST (0: nominal): a column for
 * every requirement one of them sets, so that a requirement set only in a
 * case is judged in the text and CSV too. */
ds_status report_columns_add_cases(report_columns *c, const design *d, size_t first, size_t last, diag *e);

/* Before the runs: the text table's title and header, or the CSV header
 * (C: the columns; NULL: a run's own). */
void report_begin_cols(FILE *out, report_format f, const char *design_name, const report_columns *c);

/* One judged run RR (run.h's record: the model's result, the design's
 * motorisation margins, not valid: empty margin cells; its run warnings,
 * listed by run_result_texts).  DESIGN_W are the design's warnings
 * (run_design_info's), carried in every JSON/CSV row before the run's own;
 * NOTES say which presets the parts came from and which values
 * were derived (JSON rows carry them; the text table prints both once in
 * report_end).  C and X (may be NULL): the table's columns and what this
 * row carries besides the run. */
void report_run_ex(FILE *out, report_format f, const run_result *rr, const diag_warnings *design_w,
                   const diag_warnings *notes, const report_columns *c, const report_extra *x);

/* The design window as one JSON object line, or a text line ("design
 * window: ..."); CSV carries it in the row (report_extra.window).  D is
 * the design searched, CASE_NAME its case (NULL: the nominal design): what
 * the window does not cover (D's other named cases, its tolerances) is
 * said ("case", "cases_not_covered", "tolerances_not_covered" in JSON). */
void report_window(FILE *out, report_format f, const study_window *w, const study_search *s, const design *d,
                   const char *case_name);

/* Write S as a JSON string literal (with quotes). */
void report_json_string(FILE *out, const char *s);

#endif
