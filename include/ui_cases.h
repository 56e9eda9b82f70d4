/* SPDX-License-Identifier: MIT */
/* ui_cases: the screen's keys for cases and tolerances (C: the named cases
 * overlaid instead of the R_ext family; W: the worst case and a quick Monte
 * Carlo into the results), entries of the key table (ui_keys.h). */
#ifndef DEPLOYSIM_UI_CASES_H
#define DEPLOYSIM_UI_CASES_H

#include "ui_app.h"

/* Keys C (overlay the named cases) and W (worst case and a quick Monte
 * Carlo into the results): src/ui_cases.c. */
unsigned ui_cases_key_overlay(ui_app *app, int key);
unsigned ui_cases_key_tolerance(ui_app *app, int key);

#endif
