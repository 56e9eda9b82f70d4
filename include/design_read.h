/* SPDX-License-Identifier: MIT */
/* design_read: reading a design -- libconfig files with "@include", one
 * load budget for all a load reads, the cases and tolerances groups, --set
 * assignments, presets (loading one into a design, and the listing).
 */
#ifndef DEPLOYSIM_DESIGN_READ_H
#define DEPLOYSIM_DESIGN_READ_H

#include "design.h"
#include "design_cases.h"     /* design_cases_tolerance_parse, for design_read.h's users */
#include "preset.h"
#include "preset_family.h"    /* preset_family_read, for design_read.h's users */

/* Load PATH onto D (keys not in the file keep their current values).
 * "@include "other.cfg"" lines are resolved relative to the including file;
 * an included file's keys are applied first, so the including file's own
 * keys override them; include loops are errors.  Errors name file:line and
 * the key.  D is unchanged on failure. */
ds_status design_load(design *d, const char *path, diag *e);

/* One budget covers everything one load reads: the file, its includes,
 * the presets it names and theirs (at most the DESIGN_LOAD_* figures in all;
 * one file is at most 1 MB and 4096 settings and list items).  The budget
 * is a value each load makes and passes down, not a process-wide state:
 * preset_list gives every preset's load its own inside one for the whole
 * listing. */
#define DESIGN_LOAD_FILES_MAX 256
#define DESIGN_LOAD_BYTES_MAX (4L << 20)
#define DESIGN_LOAD_ENTRIES_MAX 16384L

/* Load from a string (NAME is used in messages and to resolve includes). */
ds_status design_load_string(design *d, const char *text, const char *name, diag *e);

/* Parse "group.key=value" (as --set takes it) and apply it. */
ds_status design_set_assignment(design *d, const char *assignment, diag *e);

/* The key a plain assignment "group.key=value" sets, read as
 * design_set_assignment reads it; SETTINGS_NONE for a case's or a
 * tolerance's assignment, a preset, or no known key. */
int design_assignment_key(const char *assignment);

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

/* One listed preset and its key figures (SI). */
typedef struct preset_info {
    preset_kind kind;
    char name[64];            /* the file's stem: what a design names     */
    char path[PRESET_PATH_MAX];
    char title[128];          /* its name = "..." value                   */
    char source[128];         /* its source = "..." value                 */
    double fig[4];            /* motor: R, k_t, L, J; gearhead: ratio,
                                 efficiency, back-drive efficiency, -;
                                 panel: inertia, mass, hinge friction, -  */
    char error[400];          /* non-empty: the file does not load        */
} preset_info;

/* The key figures of P in display units, one line ("R 4.09 ohm, k_t ..."). */
void preset_figures_text(const preset_info *p, char *buf, size_t len);

/* List the presets of KIND (-1: all kinds), sorted by kind then name, each
 * name once (first match on the search path).  *OUT is malloc'd. */
ds_status preset_list(int kind, const char *near_file, preset_info **out, size_t *n, diag *e);

#endif
