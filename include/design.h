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
} design;

/* Every setting at its default; required ones unset (NaN). */
void design_init(design *d);

/* Load PATH onto D (keys not in the file keep their current values).
 * "@include "other.cfg"" lines are resolved relative to the including file;
 * an included file's keys are applied first, so the including file's own
 * keys override them; include loops are errors.  Errors name file:line and
 * the key.  D is unchanged on failure. */
ds_status design_load(design *d, const char *path, diag *e);

/* Load from a string (NAME is used in messages and to resolve includes). */
ds_status design_load_string(design *d, const char *text, const char *name, diag *e);

/* Set one key from text as a user types it ("0.075 N m/rad", "30", "deg"
 * values need a unit).  ORIGIN is recorded ("--set").  D unchanged on error. */
ds_status design_set_text(design *d, settings_id id, const char *value,
                          const char *origin, diag *e);

/* Parse "group.key=value" (as --set takes it) and apply it. */
ds_status design_set_assignment(design *d, const char *assignment, diag *e);

/* The effective SI value (a SETF_DEFAULT_FROM default resolved). */
double design_get(const design *d, settings_id id);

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
