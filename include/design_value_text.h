/* SPDX-License-Identifier: MIT */
/* design_value_text: a design's value as the text of a design file's
 * value, for editing it in place (design_edit): a text quoted as a
 * libconfig string, a number in the unit the file's old value had (else
 * the key's display unit, or a bare SI number), a tolerance band in the
 * old band's unit and with its distribution word.  Each reads back
 * (design_read) to the value.  No state: every function is reentrant. */
#ifndef DEPLOYSIM_DESIGN_VALUE_TEXT_H
#define DEPLOYSIM_DESIGN_VALUE_TEXT_H

#include <stddef.h>
#include "design.h"

/* S as a libconfig string literal into BUF. */
void design_value_text_quote(const char *s, char *buf, size_t len);

/* The new text of numeric key ID's value V for a line whose value was OLD
 * (OLDN bytes; NULL: a new line): in OLD's unit when it had one, else as a
 * bare number.  0, or -1 (V is not finite, or has no clean text). */
int design_value_text_number(settings_id id, double v, const char *old, size_t oldn, char *buf, size_t len);

/* The new text of ID's value in D (a text key's quoted; see
 * design_value_text_number). */
int design_value_text_of(const design *d, settings_id id, const char *old, size_t oldn, char *buf, size_t len);

/* Tolerance T as the text of a value (design_cases_tolerance_parse reads it back
 * to T), in the unit and with the distribution word of OLD (NULL: a new
 * line) where it had them.  0, or -1. */
int design_value_text_tolerance(const design_tolerance *t, const char *old, size_t oldn, char *buf,
                                size_t len);

#endif
