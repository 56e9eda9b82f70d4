/* SPDX-License-Identifier: MIT */
/* design: one mechanism design (motor, gearbox, panel, spring, deployment,
 * circuit, environment, requirements, simulation values, and its named cases
 * and tolerances) as the settings table describes it: its values, setting
 * single keys (--set, the sheet), derivation from datasheet figures,
 * validation and the physics warnings.  Reading it from files is
 * design_read.h's, writing it out design_write.h's.
 *
 * Threads: a design is plain data: many threads may read one at once; a
 * thread that sets values works on a copy of its own (every study's
 * worker does).  Values are set through the setters here (design_assign,
 * design_assign_number, design_set_*), never by writing num[] or given[].
 */
#ifndef DEPLOYSIM_DESIGN_H
#define DEPLOYSIM_DESIGN_H

#include <stdio.h>
#include "diag.h"
#include "settings.h"

#define DESIGN_TEXT_MAX 128
#define DESIGN_ORIGIN_MAX 320

/* Named cases and tolerances (the design file's "cases" and "tolerances"
 * groups, which mirror the design's groups: cases = { cold = { environment =
 * { temperature = "-40 C"; }; }; }; tolerances = { spring = { stiffness =
 * "10 %"; }; };).  Bounded, so that a design copies as one value. */
#define DESIGN_CASES_MAX 16          /* named cases                         */
#define DESIGN_CASE_KEYS_MAX 32      /* overrides in one case               */
#define DESIGN_NOTES_MAX 8           /* design_add_note's                    */
#define DESIGN_TOL_MAX 32            /* toleranced keys                     */
#define DESIGN_NAME_MAX 32           /* a case's name, with the NUL         */
#define DESIGN_WHERE_MAX 64          /* "file:line" of an entry             */

typedef struct design_override {
    settings_id key;                 /* a numeric key                       */
    double value;                    /* SI                                  */
    char origin[DESIGN_WHERE_MAX];
} design_override;

typedef struct design_case {
    char name[DESIGN_NAME_MAX];
    size_t n;
    design_override o[DESIGN_CASE_KEYS_MAX];
} design_case;

typedef enum design_dist {
    DESIGN_DIST_UNIFORM = 0,         /* uniform on [-band, +band]           */
    DESIGN_DIST_NORMAL               /* normal, 3 sigma = band, truncated at
                                        +-band so the corners stay bounds   */
} design_dist;

/* A symmetric band about the (case's) nominal value x: x (1 +- pct/100)
 * when relative, x +- band (SI) when absolute. */
typedef struct design_tolerance {
    settings_id key;
    int relative;                    /* 1: "10 %"                           */
    double amount;                   /* percent when relative, else SI      */
    design_dist dist;
    char origin[DESIGN_WHERE_MAX];
} design_tolerance;

typedef struct design {
    double num[S_COUNT];                    /* SI value of SET_REAL/SET_COUNT  */
    char text[S_COUNT][DESIGN_TEXT_MAX];    /* value of SET_TEXT/SET_CHOICE    */
    unsigned char given[S_COUNT];           /* 1: set by a file or --set       */
    char origin[S_COUNT][DESIGN_ORIGIN_MAX];/* "file:line", "--set", "" default*/
    char path[1024];                        /* the file last loaded, or ""     */
    char preset[3][64];                     /* preset each of motor, gearbox,
                                               panel came from (preset_kind) */
    size_t ncases;                          /* named cases, in file order     */
    design_case cases[DESIGN_CASES_MAX];
    size_t ntol;                            /* toleranced keys, in file order */
    design_tolerance tol[DESIGN_TOL_MAX];
    size_t nnotes;                          /* the command line's replacements
                                               of the cases' own values, for
                                               design_notes                   */
    char notes[DESIGN_NOTES_MAX][400];
} design;

/* Every setting at its default; required ones unset (NaN). */
void design_init(design *d);

/* Set one key from text as a user types it ("0.075 N m/rad", "30", "deg"
 * values need a unit).  ORIGIN is recorded ("--set").  D unchanged on error. */
ds_status design_set_text(design *d, settings_id id, const char *value,
                          const char *origin, diag *e);

/* Set numeric key ID to SI value SI (a sweep's or a solve's value), checked
 * against the key's valid range.  D unchanged on error. */
ds_status design_set_value(design *d, settings_id id, double si, const char *origin, diag *e);

/* Whether SI is a valid value of ID: 0, or -1 with WHY ("20 H is out of
 * range [0, 10] H"). */
int design_check_value(settings_id id, double si, char *why, size_t len);

/* The effective SI value: a SETF_DEFAULT_FROM default resolved, and a
 * SETF_DERIVABLE value that was not given derived from the datasheet
 * figures (see design_derivation). */
double design_get(const design *d, settings_id id);

/* Whether ID's effective value is derived rather than given; HOW (may be
 * NULL) receives how, e.g. "from the torque constant (k_e = k_t in SI)". */
int design_derivation(const design *d, settings_id id, char *how, size_t len);

/* Lines for a summary: which preset each part came from, which values
 * were derived and how, and the notes added (design_add_note).  Appends
 * to N. */
void design_notes(const design *d, diag_warnings *n);

/* Drop every case's own value of KEY: the command line (--set KEY=VALUE,
 * --rext, a swept or searched key) has the last word over the cases too.
 * NAMES gets "hot (30 ohm), cold (20 ohm)"; returns how many cases had
 * one. */
size_t design_drop_case_values(design *d, settings_id key, char *names, size_t len);

/* A note design_notes gives (beyond DESIGN_NOTES_MAX: dropped). */
void design_add_note(design *d, const char *text);

/* Check completeness and cross-key rules (required keys present, latch angle
 * beyond start angle, ...).  Errors name the key and where it was set. */
ds_status design_validate(const design *d, diag *e);

/* Physics checks that are warnings, not errors: k_e vs k_t in SI (with the
 * factor, and whether it is 2*pi or 60), the spring unable to reach the latch
 * against friction, preload short of the latch angle.  Appends to W (the
 * caller clears W->n). */
void design_physics_warnings(const design *d, diag_warnings *w);

/* The case named NAME, or NULL. */
const design_case *design_find_case(const design *d, const char *name);

/* Apply case C's overrides to D (checked against each key's range).
 * D is unchanged on error, which names the case, key and origin. */
ds_status design_apply_case(design *d, const design_case *c, diag *e);

/* The value ID takes from TEXT (a file's string or what a user typed):
 * numbers to *NUM (SI, checked against the key's range), text to TXT.
 * 0, or -1 with WHY.  The reader's building blocks, with the two below. */
int design_value_from_text(settings_id id, const char *text, double *num, char txt[DESIGN_TEXT_MAX],
                           char *why, size_t len);

/* The value ID takes from a bare number V (a file's unquoted number). */
int design_value_from_number(settings_id id, double v, double *num, char *why, size_t len);

/* Store a checked value of ID (NUM for a number, TXT for text) as given by
 * ORIGIN. */
void design_assign(design *d, settings_id id, double num, const char *txt, const char *origin);

/* Store a checked number NUM of numeric ID as given, its origin kept (a
 * study's sample inside a checked band: the loops that set keys per run go
 * through here, never through d->num[] and d->given[] themselves). */
void design_assign_number(design *d, settings_id id, double num);

/* Clear optional numeric ID: not given, no value (NaN), no origin (the
 * sheet's empty entry for a datasheet figure or a requirement). */
void design_clear(design *d, settings_id id);

/* The enum value of SET_CHOICE key ID: the index of its word among the
 * table's choices (SETTINGS_CHOICES: model_kind for simulation.model,
 * model_solver for simulation.solver, margin_factors for margins.factors);
 * 0, the default, when it is unset.  The one place a choice is read. */
int design_choice(const design *d, settings_id id);

/* "group.name" of ID, in BUF. */
const char *design_key_name(settings_id id, char buf[96]);

/* Format an SI value of setting ID in its display unit ("4.09", "ohm"). */
void design_format_value(const design *d, settings_id id, char *buf, size_t len);

#endif
