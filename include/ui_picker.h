/* SPDX-License-Identifier: MIT */
/* ui_app_picker: the screen's preset picker (keys m, g, p; MODE_PICKER): the
 * presets of one kind on the search path (preset_list), filtered by what
 * the user types (a case-insensitive substring of the name or title), the
 * one chosen with Enter loaded into the sheet.  Handlers change the app's
 * state (include/ui_app.h) and return the main loop's flags; only the loop
 * draws. */
#ifndef DEPLOYSIM_UI_PICKER_H
#define DEPLOYSIM_UI_PICKER_H

#include "ui_app.h"
#include "preset.h"

/* Open the picker on the presets of KIND, on the one in use (or say why
 * not: none found, a listing that failed). */
unsigned ui_picker_open(ui_app *app, preset_kind kind);

/* Recompute pk->shown from pk->filter (case-insensitive substring of the
 * name or title). */
void ui_picker_filter(ui_app_picker *pk);

/* A key in MODE_PICKER: move, type to filter, Enter loads, Esc cancels. */
unsigned ui_picker_key(ui_app *app, int key);

/* Close the picker (its lists freed), back to MODE_NORMAL. */
void ui_picker_close(ui_app *app);

#endif
