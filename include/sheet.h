/* sheet: the interactive screen's state, with no drawing: the design being
 * edited, its rows (settings, derived formulas, results), the cursor,
 * undo/redo, the R_ext family and the latest results of the rerun. */
#ifndef DEPLOYSIM_SHEET_H
#define DEPLOYSIM_SHEET_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "model.h"
#include "study.h"

typedef enum sheet_row_kind {
    ROW_GROUP,     /* a part's heading: "motor"                  */
    ROW_SETTING,   /* an editable design value                   */
    ROW_DERIVED,   /* a read-only formula row                    */
    ROW_RESULT,    /* a read-only result of the current design   */
    ROW_REQUIREMENT /* a requirement judged on the current run:
                       id is its settings_id (requirements group) */
} sheet_row_kind;

enum sheet_derived {
    DER_RTOT, DER_JTOT, DER_FTOT, DER_CMOTOR, DER_TAU_E, DER_TAU_FAST, DER_TAU_SLOW,
    DER_ZETA, DER_MODEL, DER_COUNT
};

enum sheet_result {
    RES_OUTCOME, RES_TIME, RES_LATCH, RES_PEAK, RES_CURRENT, RES_KE, RES_EEXT, RES_COUNT
};

typedef struct sheet_row {
    sheet_row_kind kind;
    int id;             /* settings_id, enum sheet_derived or sheet_result */
    const char *title;  /* group or section name for ROW_GROUP             */
} sheet_row;

#define SHEET_MAX_ROWS (S_COUNT + DER_COUNT + RES_COUNT + STUDY_REQ_MAX + 16)
#define SHEET_UNDO 128
#define SHEET_MAX_FAMILY 8

/* The sweep view's data: deployment time and latch speed of the design
 * against R_ext, recomputed with the design while the view is shown. */
#define SHEET_SWEEP_POINTS 150
typedef struct sheet_sweep {
    int enabled;                          /* keep it current on rerun     */
    size_t n;                             /* points computed              */
    double from, to;                      /* R_ext range, ohm             */
    double r_ext[SHEET_SWEEP_POINTS];
    double deploy_time[SHEET_SWEEP_POINTS];   /* s, NaN: no latch         */
    double latch_speed[SHEET_SWEEP_POINTS];   /* rad/s, NaN: no latch     */
    unsigned char pass[SHEET_SWEEP_POINTS];   /* every requirement passes */
    size_t nreq;                          /* requirements set            */
    model_kind kind;                      /* the model the sweep ran      */
    int failed;                           /* points the solver failed on  */
} sheet_sweep;

typedef struct sheet {
    design d;                          /* the design as edited               */
    char path[1024];                   /* its file ("" for none)             */
    int modified;                      /* differs from *saved                */
    sheet_row rows[SHEET_MAX_ROWS];
    size_t nrows;
    size_t cursor;                     /* index into rows (a ROW_SETTING)    */
    design *undo;                      /* SHEET_UNDO earlier states, oldest 1st */
    size_t undo_len;
    design *redo;                      /* SHEET_UNDO undone states, newest last */
    size_t redo_len;
    design *saved;                     /* the state last loaded or written   */
    double family[SHEET_MAX_FAMILY];   /* the other R_ext values, ohm        */
    size_t nfamily;
    model_case cases[1 + SHEET_MAX_FAMILY]; /* [0] the design itself        */
    size_t ncases;
    model_derived derived;
    model_kind used;                   /* model of the current design        */
    diag_warnings warnings;            /* the design's physics warnings      */
    double dt;                         /* trajectory sample interval, s      */
    study_reqs reqs;                   /* requirements judged on cases[0]    */
    sheet_sweep sweep;                 /* the sweep view's data              */
} sheet;

/* Start with design D (valid) loaded from PATH (NULL/"" for none). */
ds_status sheet_init(sheet *s, const design *d, const char *path, diag *e);
void sheet_free(sheet *s);

/* Replace the whole design (pick a preset) as one undo step. */
ds_status sheet_replace(sheet *s, const design *d, diag *e);

/* Open another design (no undo across files). */
ds_status sheet_open(sheet *s, const design *d, const char *path, diag *e);

/* The design was written to PATH: it is the saved state now. */
void sheet_mark_saved(sheet *s, const char *path);

/* The setting under the cursor. */
settings_id sheet_current(const sheet *s);

/* Move the cursor by DELTA setting rows (clamped); to the first (-big) etc. */
void sheet_move(sheet *s, int delta);

/* Set ID from text as typed ("180 uH", "4.3"); on error nothing changes.
 * An optional key (a datasheet figure, a requirement) is cleared by "" or
 * "-". */
ds_status sheet_edit(sheet *s, settings_id id, const char *text, diag *e);

/* Nudge ID by STEPS (+-1 fine, +-10 coarse): R_ext by 1 ohm per step,
 * angles by 1 deg, other numbers by 1 % (from 0: by 0.1 display unit), a
 * choice to the next/previous word; clamped to the valid range. */
ds_status sheet_nudge(sheet *s, settings_id id, int steps, diag *e);

int sheet_undo(sheet *s);   /* 1 if something was undone */
int sheet_redo(sheet *s);

/* Parse a family list "0,10,20,30,50" (ohm). */
ds_status sheet_set_family(sheet *s, const char *list, diag *e);
void sheet_format_family(const sheet *s, char *buf, size_t len);

/* Recompute derived rows and rerun the design and its family. */
ds_status sheet_rerun(sheet *s, diag *e);

/* Set numeric key ID to SI value SI as one undo step (the solve key). */
ds_status sheet_set_value(sheet *s, settings_id id, double si, diag *e);

/* Solve for R_ext: TARGET as typed ("deploy_time=8s"); on success R_ext
 * is set to the answer (the root nearest the present R_ext when there are
 * several) as one undo step and MSG says what was done; otherwise nothing
 * changes and E says why (the reachable range when it is out of reach).
 * A design on the full model is solved on the reduced one (MSG says so). */
ds_status sheet_solve(sheet *s, const char *target, char *msg, size_t len, diag *e);

/* The requirement of row ROW (a ROW_REQUIREMENT), or NULL when the design
 * does not set it or the run failed. */
const study_req *sheet_requirement(const sheet *s, const sheet_row *row);

/* Recompute the sweep view's data (done by sheet_rerun while enabled). */
ds_status sheet_sweep_update(sheet *s, diag *e);

/* Texts of a row: label, value and unit (any may be NULL). */
void sheet_row_text(const sheet *s, const sheet_row *row, char *label, size_t llen,
                    char *value, size_t vlen, char *unit, size_t ulen);

#endif
