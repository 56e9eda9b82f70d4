/* SPDX-License-Identifier: MIT */
/* design_write: writing a design back out so that it loads bit for bit
 * (design_edit.h writes over a design file keeping what the user wrote). */
#ifndef DEPLOYSIM_DESIGN_WRITE_H
#define DEPLOYSIM_DESIGN_WRITE_H

#include <stdio.h>
#include "design.h"

/* Write D as a design file that loads back to the same values bit for bit. */
ds_status design_write(const design *d, FILE *out, diag *e);

/* Validate, then write to PATH atomically (temporary file in the same folder,
 * fsync, rename).  Refuses to overwrite an existing file unless FORCE.
 * Nothing is written for an invalid design. */
ds_status design_write_export(const design *d, const char *path, int force, diag *e);

#endif
