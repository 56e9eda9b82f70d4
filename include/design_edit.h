/* SPDX-License-Identifier: MIT */
/* design_edit: writing a design over an existing design file the way
 * `git config` edits one: everything the user wrote (comments, layout, units
 * as typed, preset names, @include lines) stays; only values that changed
 * are rewritten, each in the unit its line had, as the shortest decimal that
 * reads back to the value exactly (in another unit of the dimension when
 * that one needs binary noise such as 0.00017999999999999998 H and another
 * does not: 180 uH); keys the file did not set are added in their group
 * (the group is added when missing).  The nested groups are edited the
 * same way: a case's overrides (cases = { cold = { environment = { ... };
 * requirements = { ... }; }; }) and the tolerance bands, each rewritten,
 * added or taken out.  A value the design now derives or follows (a preset
 * picked over a file that gave it) is taken out of the file, its line with
 * it.  After a preset change no comment written for the part before is
 * left as if it were about the new values: a changed value's comment reads
 * "# from preset NAME (was OLD: what it said)" ("set over preset NAME" for
 * a value set after the pick), the preset line's comment names the new
 * preset, and a block of comments naming the part before gets a line after
 * it, "# (deploysim: the motor is now preset NAME, ...)"; a later change
 * updates these marks.  A new file is written in the generated form
 * (design_write_export). */
#ifndef DEPLOYSIM_DESIGN_EDIT_H
#define DEPLOYSIM_DESIGN_EDIT_H

#include "design.h"

/* Edit TEXT, the contents of design file NAME (used for messages and to
 * resolve @include), so that it loads to D's values.  On DS_OK *OUT is the
 * edited text (malloc'd; the caller frees it) and *NCHANGED (may be NULL)
 * the number of values rewritten or added.  Fails (DS_ERR_INPUT, nothing
 * returned) when TEXT is not a design file that loads, when a change cannot
 * be made in this file (a value an @include gives, taken away), or when the
 * edited text would not load back to D (then write to a new file). */
ds_status design_edit_text(const design *d, const char *text, const char *name, char **out,
                           int *nchanged, diag *e);

/* Validate D, read the design file PATH, edit it as design_edit_text does
 * and write it back atomically (src/outfile.c: temporary file, fsync,
 * rename).  PATH is untouched on any failure. */
ds_status design_edit_write(const design *d, const char *path, int *nchanged, diag *e);

/* The same edit of design file FROM for a copy of it at TO (its @include
 * lines and preset names resolved from TO's folder, as the copy will load
 * them): the edited text is written to FP (the caller's temporary file,
 * outfile.h) only on DS_OK; on DS_ERR_INPUT the file cannot be edited into
 * D there (write the generated form instead). */
ds_status design_edit_copy(const design *d, const char *from, const char *to, FILE *fp, int *nchanged, diag *e);

/* The shortest decimal text X such that "X UNIT" reads (units_parse) as
 * exactly SI in dimension DIM; "" when no text of at most 17 digits does.
 * UNIT "" means a bare SI number. */
void design_edit_number_in_unit(double si, units_dim dim, const char *unit, char *buf, size_t len);

#endif
