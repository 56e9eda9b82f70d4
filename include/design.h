/* design: one mechanism design (motor, gearbox, panel, spring, deployment,
 * circuit, simulation values) as the settings table describes it; loading it
 * from libconfig files (with @include), overriding single keys (--set, the
 * sheet), validating it, and writing it back out atomically.
 */
#ifndef DEPLOYSIM_DESIGN_H
#define DEPLOYSIM_DESIGN_H

#include <stdio.h>
#include "diag.h"
#include "settings.h"

#define DESIGN_TEXT_MAX 128
#define DESIGN_ORIGIN_MAX 320

typedef struct design {
    double num[S_COUNT];                    /* SI value of SET_REAL/SET_COUNT  */
    char text[S_COUNT][DESIGN_TEXT_MAX];    /* value of SET_TEXT/SET_CHOICE    */
    unsigned char given[S_COUNT];           /* 1: set by a file or --set       */
    char origin[S_COUNT][DESIGN_ORIGIN_MAX];/* "file:line", "--set", "" default*/
    char path[1024];                        /* the file last loaded, or ""     */
    char preset[3][64];                     /* preset each of motor, gearbox,
                                               panel came from (preset_kind) */
} design;

/* Every setting at its default; required ones unset (NaN). */
void design_init(design *d);

/* Load PATH onto D (keys not in the file keep their current values).
 * "@include "other.cfg"" lines are resolved relative to the including file;
 * an included file's keys are applied first, so the including file's own
 * keys override them; include loops are errors.  Errors name file:line and
 * the key.  D is unchanged on failure. */
ds_status design_load(design *d, const char *path, diag *e);

/* One budget covers everything one load reads: the file, its includes,
 * the presets it names and theirs (at most the DESIGN_LOAD_* figures in all;
 * one file is at most 1 MB and 4096 settings and list items).  A task that
 * loads many designs (--list-presets, the screen's picker) opens its own
 * budget around them (FILES files, BYTES bytes and ENTRIES entries in all,
 * WHAT naming it in messages: "the preset listing"); each design load in it
 * still has its own default budget too.  Calls nest. */
#define DESIGN_LOAD_FILES_MAX 256
#define DESIGN_LOAD_BYTES_MAX (4L << 20)
#define DESIGN_LOAD_ENTRIES_MAX 16384L
void design_budget_begin(const char *what, long files, long bytes, long entries);
void design_budget_end(void);
/* Whether the open budget ran out (every further load would fail). */
int design_budget_exhausted(void);

/* Load from a string (NAME is used in messages and to resolve includes). */
ds_status design_load_string(design *d, const char *text, const char *name, diag *e);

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

/* Parse "group.key=value" (as --set takes it) and apply it. */
ds_status design_set_assignment(design *d, const char *assignment, diag *e);

/* The effective SI value: a SETF_DEFAULT_FROM default resolved, and a
 * SETF_DERIVABLE value that was not given derived from the datasheet
 * figures (see design_derivation). */
double design_get(const design *d, settings_id id);

/* Whether ID's effective value is derived rather than given; HOW (may be
 * NULL) receives how, e.g. "from the torque constant (k_e = k_t in SI)". */
int design_derivation(const design *d, settings_id id, char *how, size_t len);

/* Lines for a summary: which preset each part came from, and which values
 * were derived and how.  Appends to N. */
void design_notes(const design *d, diag_warnings *n);

/* Replace GROUP ("motor", "gearbox" or "panel") by preset NAME, found on
 * the preset search path next to NEAR_FILE (the design file, may be "").
 * The group's other keys return to their defaults first.  ORIGIN names who
 * asked ("design.cfg:3", "--set").  D is unchanged on failure. */
ds_status design_use_preset(design *d, const char *group, const char *name,
                            const char *near_file, const char *origin, diag *e);

/* The same with the preset file PATH already found.  A preset file holds
 * only its group (motor = { ... }; for a motor preset). */
ds_status design_load_preset_file(design *d, const char *group, const char *path,
                                  const char *name, const char *origin, diag *e);

/* Check completeness and cross-key rules (required keys present, latch angle
 * beyond start angle, ...).  Errors name the key and where it was set. */
ds_status design_validate(const design *d, diag *e);

/* Physics checks that are warnings, not errors: k_e vs k_t in SI (with the
 * factor, and whether it is 2*pi or 60), the spring unable to reach the latch
 * against friction, preload short of the latch angle.  Appends to W (the
 * caller clears W->n). */
void design_physics_warnings(const design *d, diag_warnings *w);

/* Write D as a design file that loads back to the same values bit for bit. */
ds_status design_write(const design *d, FILE *out, diag *e);

/* Validate, then write to PATH atomically (temporary file in the same folder,
 * fsync, rename).  Refuses to overwrite an existing file unless FORCE.
 * Nothing is written for an invalid design. */
ds_status design_export(const design *d, const char *path, int force, diag *e);

/* Format an SI value of setting ID in its display unit ("4.09", "ohm"). */
void design_format_value(const design *d, settings_id id, char *buf, size_t len);

#endif
