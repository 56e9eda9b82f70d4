/* SPDX-License-Identifier: MIT */
/* sheet: the interactive screen's state, with no drawing: the design being
 * edited, its rows (settings, derived formulas, results), the cursor,
 * undo/redo, the R_ext family and the latest results of the rerun.  The
 * rows' texts are sheet_row.h's, the nudges' steps sheet_nudge.h's, the
 * sweep view's data sheet_sweep.h's. */
#ifndef DEPLOYSIM_SHEET_H
#define DEPLOYSIM_SHEET_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "model.h"
#include "run.h"
#include "study.h"
#include "sheet_sweep.h"
#include "sheet_tol.h"

typedef enum sheet_row_kind {
    ROW_GROUP,     /* a part's heading: "motor"                  */
    ROW_SETTING,   /* an editable design value                   */
    ROW_DERIVED,   /* a read-only formula row                    */
    ROW_RESULT,    /* a read-only result of the current design   */
    ROW_REQUIREMENT, /* a requirement judged on the current run:
                       id is its settings_id (requirements group) */
    ROW_TOLERANCE  /* a row of the worst case / Monte Carlo table:
                      id is an enum sheet_tol_row                   */
} sheet_row_kind;

enum sheet_derived {
    DER_R_T, DER_K_T, /* R and k_t at environment.temperature */
    DER_RTOT, DER_JTOT, DER_FTOT, DER_CMOTOR, DER_TAU_E, DER_TAU_FAST, DER_TAU_SLOW,
    DER_ZETA, DER_MODEL, DER_COUNT
};

enum sheet_result {
    RES_OUTCOME, RES_TIME, RES_LATCH, RES_PEAK, RES_CURRENT, RES_KE, RES_ESPRING, RES_EEXT,
    RES_MARGIN,   /* motorisation margins, ECSS / NASA (margin.h) */
    RES_LATCH_T, RES_GEAR_T, /* the lock-up's peak torques ("-": rigid latch) */
    RES_COUNT
};

typedef struct sheet_row {
    sheet_row_kind kind;
    int id;             /* settings_id, enum sheet_derived or sheet_result */
    const char *title;  /* group or section name for ROW_GROUP             */
} sheet_row;

#define SHEET_MAX_ROWS (S_COUNT + DER_COUNT + RES_COUNT + RUN_REQ_MAX + SHEET_TOL_ROW_COUNT + TOL_GOALS + 32)
/* Significant digits of every number on the screen (sheet rows, summary,
 * results pane, family table): one precision, so that the same quantity
 * reads the same wherever it is shown. */
#define SHEET_DIGITS 5
#define SHEET_UNDO 128
#define SHEET_MAX_FAMILY 8

/* What undo restores: the design and the R_ext family. */
typedef struct sheet_state {
    design d;
    double family[SHEET_MAX_FAMILY];
    size_t nfamily;
} sheet_state;

typedef struct sheet {
    design d;                          /* the design as edited               */
    char path[1024];                   /* its file ("" for none)             */
    int modified;                      /* differs from *saved                */
    sheet_row rows[SHEET_MAX_ROWS];
    size_t nrows;
    size_t cursor;                     /* index into rows (a ROW_SETTING)    */
    struct sheet_state *undo;          /* SHEET_UNDO earlier states, oldest 1st */
    size_t undo_len;
    struct sheet_state *redo;          /* SHEET_UNDO undone states, newest last */
    size_t redo_len;
    design *saved;                     /* the state last loaded or written   */
    double family[SHEET_MAX_FAMILY];   /* the other R_ext values, ohm        */
    size_t nfamily;
    run_case cases[1 + SHEET_MAX_FAMILY]; /* [0] the design itself        */
    size_t ncases;
    int case_slot[1 + SHEET_MAX_FAMILY]; /* family index of each case (-1 for
                                            [0]): its glyph and colour, kept
                                            when a member equals R_ext     */
    model_derived derived;
    model_params params;               /* the current design's parameters at
                                          its R_ext (sheet_rerun_prepare)    */
    model_kind used;                   /* model of the current design        */
    diag_warnings warnings;            /* the design's physics warnings and,
                                          after them, the current run's (as
                                          batch mode prints them)           */
    size_t n_design_warnings;          /* how many of them are the design's  */
    diag_warnings family_warnings;     /* the other runs' (family) warnings;
                                          with the named cases overlaid (C),
                                          each case's design warnings that
                                          the nominal design lacks, then its
                                          run's, as "case NAME: ..." (as
                                          --cases gives them)               */
    diag_warnings case_design_warnings; /* C: those design warnings, kept by
                                          the rerun                         */
    unsigned char warned[SHEET_MAX_ROWS]; /* rows a warning is about        */
    double dt;                         /* trajectory sample interval, s      */
    run_reqs reqs;                   /* requirements judged on cases[0]    */
    sheet_sweep sweep;                 /* the sweep view's data              */
    int family_cases;                  /* overlay the named cases, not the
                                          R_ext family (the C key)           */
    char case_label[1 + SHEET_MAX_FAMILY][DESIGN_NAME_MAX]; /* per cases[k]  */
    run_reqs case_reqs[1 + SHEET_MAX_FAMILY]; /* the requirements judged on
                                          cases[k]: its case's design's (C),
                                          else the design's at its R_ext;
                                          n = 0 for a failed run            */
    sheet_tol tol;                     /* the W key's table                  */
    design *sweep_d;                   /* the design the sweep data are of   */
    char tol_heading[96];              /* the table's heading, with verdict  */
    unsigned long gen;                 /* counts changes of d (undo included) */
    int temp_celsius;                  /* temperatures shown and edited in C
                                          (the file wrote one in C)          */
    unsigned long long disk_print;     /* path's bytes when last read or
                                          written (outfile_fingerprint)      */
    int disk_known;                    /* disk_print is of path              */
    const char *deg;                   /* the degree text of the outcome row
                                          (the screen's glyph; NULL: "deg") */
    int runs_pending;                  /* the design changed and its runs are
                                          still being made (sheet_runs): the
                                          results shown are of the design
                                          before                            */
} sheet;

/* The runs of a rerun, apart from the sheet: the design and its family
 * (or, while family_cases, its named cases, at most SHEET_MAX_FAMILY, at the
 * present R_ext), with their results. */
typedef struct sheet_runs {
    design d;                          /* in: the design                     */
    double dt;                         /* in: the sample interval; out: the
                                          one the traces have               */
    int family_cases;                  /* in: the named cases (C)            */
    diag_warnings notes;               /* in: the design's own warnings      */
    model_params base;                 /* in: the design's parameters (at its
                                          R_ext): its family derives no more */
    run_case cases[1 + SHEET_MAX_FAMILY]; /* r_ext in; results out        */
    size_t ncases;
    int case_slot[1 + SHEET_MAX_FAMILY];
    char case_label[1 + SHEET_MAX_FAMILY][DESIGN_NAME_MAX];
    diag_warnings case_design_warnings; /* out: the cases' own (C)          */
    run_reqs case_reqs[1 + SHEET_MAX_FAMILY]; /* out (C): each case's
                                          requirements by its own limits    */
} sheet_runs;

/* Start with design D (valid) loaded from PATH (NULL/"" for none). */
ds_status sheet_init(sheet *s, const design *d, const char *path, diag *e);
void sheet_free(sheet *s);

/* Replace the whole design (pick a preset) as one undo step. */
ds_status sheet_replace(sheet *s, const design *d, diag *e);

/* The design's file read again (D, as it is on disk now): it replaces the
 * design as one undo step (u brings back the session's) and is the saved
 * state. */
ds_status sheet_reload(sheet *s, const design *d, diag *e);

/* Open another design (no undo across files). */
ds_status sheet_open(sheet *s, const design *d, const char *path, diag *e);

/* The design was written to PATH: it is the saved state now. */
void sheet_mark_saved(sheet *s, const char *path);

/* Whether the file the design was read from (or last written to) holds
 * other bytes now than it did then: another session or an editor wrote
 * it.  0 when it cannot be read (writing makes it anew). */
int sheet_file_changed(const sheet *s);

/* The setting under the cursor. */
settings_id sheet_current(const sheet *s);

/* Whether the cursor is on a setting (else on a derived or result row,
 * which can be read but not edited). */
int sheet_on_setting(const sheet *s);

/* Move the cursor by DELTA rows (clamped; group headings are skipped): over
 * the settings, then the derived and result rows; to the first (-big) etc. */
void sheet_move(sheet *s, int delta);

/* Set ID from text as typed ("180 uH", "4.3"); on error nothing changes.
 * An optional key (a datasheet figure, a requirement) is cleared by "" or
 * "-". */
ds_status sheet_edit(sheet *s, settings_id id, const char *text, diag *e);

/* Nudge ID by STEPS (+-1 fine, +-10 coarse) as one undo step: the step
 * sheet_nudge.h's sheet_nudge_value says (a number is set as a number). */
ds_status sheet_nudge(sheet *s, settings_id id, int steps, diag *e);

int sheet_undo(sheet *s);   /* 1 if something was undone */
/* What differs between BEFORE (and its family) and the present state, in
 * words: "circuit.external_resistance 51 -> 50 ohm and 2 more values". */
void sheet_describe_change(const sheet *s, const design *before, const double *family_before,
                           size_t nfamily_before, char *buf, size_t len);
int sheet_redo(sheet *s);

/* Parse a family list "0,10,20,30,50" or "0 10 20" (ohm; a value may carry
 * its unit: "0, 1 kohm"), as one undo step. */
ds_status sheet_set_family(sheet *s, const char *list, diag *e);
void sheet_format_family(const sheet *s, char *buf, size_t len);

/* Recompute derived rows and rerun the design and its family (or its
 * named cases, while family_cases): the three steps below in one. */
ds_status sheet_rerun(sheet *s, diag *e);

/* The rerun in three steps, for a caller that makes the runs elsewhere
 * (the screen's worker thread, so that a run of minutes never freezes it):
 * sheet_rerun_prepare, on the sheet and quick: the derived rows, the
 * design's own warnings and the runs to make, into R (runs_pending set);
 * sheet_runs_compute, on R alone (any thread; the thread's stop hook,
 * model.h, stops it mid-run: DS_ERR_INTERRUPTED, the cases not run say
 * so); sheet_rerun_adopt, on the sheet: R's results become the sheet's
 * (the cases swap, each keeping its trace's buffers: free R with
 * sheet_runs_free), the run's warnings and requirements with them. */
ds_status sheet_rerun_prepare(sheet *s, sheet_runs *r, diag *e);
ds_status sheet_runs_compute(sheet_runs *r, diag *e);
ds_status sheet_rerun_adopt(sheet *s, sheet_runs *r, diag *e);
void sheet_runs_free(sheet_runs *r);

/* Set numeric key ID to SI value SI as one undo step (the solve key). */
ds_status sheet_set_value(sheet *s, settings_id id, double si, diag *e);

/* Solve for R_ext: TARGET as typed ("deploy_time=8s"); on success R_ext
 * is set to the answer (the root nearest the present R_ext when there are
 * several) as one undo step and MSG says what was done; otherwise nothing
 * changes and E says why (the reachable range when it is out of reach).
 * A design on the full model is solved on the reduced one (MSG says so). */
ds_status sheet_solve(sheet *s, const char *target, char *msg, size_t len, diag *e);
/* The search of sheet_solve on design D (its model in use USED), touching
 * no sheet (a worker thread runs it on a copy): the answer into *X and
 * MSG, nothing set. */
ds_status sheet_solve_on(const design *d, model_kind used, const char *target, double *x, char *msg,
                         size_t len, diag *e);

/* The requirement of row ROW (a ROW_REQUIREMENT), or NULL when the design
 * does not set it or the run failed. */
const run_req *sheet_requirement(const sheet *s, const sheet_row *row);

/* Recompute the sweep view's data (done by sheet_rerun while enabled).  The
 * points do not depend on the present R_ext, only on the rest of the design
 * and the range: a change of R_ext alone that leaves the range where it was
 * (the requirements' edge sets it) reuses them, and one that moves the
 * range reuses the coarse scan of the requirements' edge (sheet_sweep.h). */
ds_status sheet_sweep_update(sheet *s, diag *e);
/* Whether the sweep data serve the present design as they are (only R_ext
 * moved, within their range): nothing to compute. */
int sheet_sweep_fresh(const sheet *s);
/* Whether the sweep data are of the present design, R_ext aside (complete,
 * or stopped with the points done): else they must not be shown as its. */
int sheet_sweep_current(const sheet *s);

/* The table's rows (worst case and Monte Carlo, include/sheet_tol.h):
 * appended by the row builder. */
void sheet_tol_append_rows(sheet *s);
/* Whether s->tol is of the present design (a change makes it stale). */
int sheet_tol_current(const sheet *s);
/* The table the rows show: s->tol when current, else an empty one. */
const sheet_tol *sheet_tol_shown(const sheet *s);
/* Take table T (run on the design at generation GEN) as s->tol. */
void sheet_tol_adopt(sheet *s, const sheet_tol *t, unsigned long gen);

/* The summary's verdict: NONE while the design's runs are being made
 * (runs_pending) or when its run was stopped; FAIL when the run failed, did not latch, a
 * requirement fails, or the worst case / Monte Carlo shown for this design
 * (W) fails (sheet_verdict_study); PASS when requirements are set and all
 * pass; NONE when it latched and nothing is required. */
enum sheet_verdict sheet_verdict(const sheet *s);

/* Whether the W table shown for the design fails (a worst case failing a
 * requirement, the Monte Carlo's deployed or yield row below 100 %), and
 * then what, into BUF (may be NULL): "4 of 5 worst cases FAIL". */
int sheet_verdict_study(const sheet *s, char *buf, size_t len);

/* Look at the design file for the units it writes (temperatures in C or
 * K); sheet_init and sheet_open call it. */
void sheet_detect_units(sheet *s);
/* The unit setting ID is shown and edited in on the sheet: its display
 * unit, but C for a temperature when the file writes temperatures in C. */
const char *sheet_unit(const sheet *s, settings_id id);
/* The shortest number that, followed by sheet_unit(), reads back to the
 * value of setting ID exactly ("" when it is not given). */
void sheet_value_number(const sheet *s, settings_id id, char *buf, size_t len);
/* The same in sheet_unit() into NUM and UNIT, unless that number takes
 * binary noise and another unit gives a clean one (units.h's
 * units_clean_number: "0.00018 H", not "180.00000000000003 uH");
 * NUM "" when the value is not given.  What the row's info line shows and
 * the editor starts with. */
void sheet_value_text(const sheet *s, settings_id id, char *num, size_t nlen, char *unit, size_t ulen);
/* SI value X of setting ID in the unit the sheet shows it in (sheet_unit). */
double sheet_display_value(const sheet *s, settings_id id, double x);

/* V with SHEET_DIGITS significant digits, compactly ("1.5775", "8.6249e-5",
 * "0", "-"); with at most WIDTH cells (0: no limit), fewer digits as needed
 * but never a cut exponent. */
void sheet_format_number(double v, int width, char *buf, size_t len);

/* The end of the time axis: shortly after the last case of the first
 * NCASES ends (a latched case at its latch, one that rests short of the
 * latch when it comes to rest, not at max_time). */
double sheet_time_axis_end(const sheet *s, size_t ncases);

/* A run's outcome for the screen: the outcome's word, and for a panel that
 * did not latch where it ended ("latched", "rests at 70.434 °"), in
 * sheet_format_number's digits and the degree text DEG (the screen's
 * glyph; NULL: "deg").  Batch mode's text (model_outcome_short) is apart. */
void sheet_outcome_text(const model_result *r, const char *deg, char *buf, size_t len);

/* Derived: the oscillation of the linearised system J s^2 + c s + k_s. */
int sheet_underdamped(const sheet *s, double *period, double *decay_time);

#endif
