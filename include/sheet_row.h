/* SPDX-License-Identifier: MIT */
/* sheet_row: the texts of the sheet's rows (sheet.h's sheet_row), without
 * drawing: a row's label, value and unit, its value fitted to a width of
 * terminal cells, the info line about the row under the cursor, and the
 * search over the rows' labels and keys.  It reads the sheet and changes
 * nothing; the screen draws what it gives. */
#ifndef DEPLOYSIM_SHEET_ROW_H
#define DEPLOYSIM_SHEET_ROW_H

#include <stddef.h>
#include "sheet.h"

/* Texts of a row: label, value and unit (any may be NULL). */
void sheet_row_text(const sheet *s, const sheet_row *row, char *label, size_t llen,
                    char *value, size_t vlen, char *unit, size_t ulen);

/* The row's value in at most WIDTH terminal cells (utf8.h: a wide
 * character takes 2): a number loses digits (never its exponent) until it
 * fits; text is cut between characters, with a final '~'. */
void sheet_row_value_fit(const sheet *s, const sheet_row *row, int width, char *value, size_t vlen);

/* A line about the row under the cursor: its full value (shortest text that
 * reads back exactly, and SI) and where it comes from ("typed", "from
 * paper.cfg:12", "preset maxon-re25", "derived from ...", a formula). */
void sheet_row_info(const sheet *s, const sheet_row *row, char *buf, size_t len);

/* The next row (DIR >= 0; else the previous one) after the cursor, wrapping
 * round, whose label or key ("motor.inductance") contains TEXT in any case,
 * or the first row under a section heading ("requirements check") that
 * does: 1 with its index in *FOUND, 0 when none does. */
int sheet_row_find(const sheet *s, const char *text, int dir, size_t *found);

#endif
