/* SPDX-License-Identifier: MIT */
/* sheet_nudge: the steps of the sheet's + and - keys, without the sheet:
 * from a design's value to the nudged one (sheet.h's
 * sheet_nudge sets it as one undo step). */
#ifndef DEPLOYSIM_SHEET_NUDGE_H
#define DEPLOYSIM_SHEET_NUDGE_H

#include <stddef.h>
#include "design.h"
#include "diag.h"

/* The text that nudges ID of design D by STEPS (+-1 fine, +-10 coarse):
 * R_ext by 1 ohm per step, angles by 1 deg, temperatures by 1 K, other
 * numbers by 1 %, a choice to the next/previous word; clamped to the valid
 * range.  From 0 a number steps by 0.01 of the row's
 * unit (0 -> 0.01 N m), or less where that would be a jump: by at most 1 %
 * of the largest related value (the same dimension elsewhere in the design,
 * reflected through the gear ratio between motor and output side) and
 * 0.1 % of the valid range; nudging down below that step reaches 0.  A
 * value at a bound fails with a message saying so (DS_ERR_INPUT); at 0 with
 * nothing to size a step from, with DS_ERR_NEEDS_VALUE (the screen asks for
 * the value).  CELSIUS: temperatures are shown in C (else K).  *TYPED 1:
 * the new value is TEXT (LEN bytes; 96 hold any), as typed on the sheet (an
 * angle or a temperature with its unit, a choice's word: sheet_edit); 0:
 * it is the number *NUM, SI, set as a number (no text, no unit parser). */
ds_status sheet_nudge_value(const design *d, int celsius, settings_id id, int steps, double *num, char *text,
                            size_t len, int *typed, diag *e);

#endif
