/* SPDX-License-Identifier: MIT */
/* ui_keys: the interactive screen's key table: one table drives dispatch,
 * the help screen and the man page's KEYS, and the keys of the other modes
 * (line editor, confirmation, log; the picker's: ui_picker.h).  Handlers change the app's state
 * (include/ui_app.h) and say what the main loop (src/ui.c) must do; only the
 * loop draws. */
#ifndef DEPLOYSIM_UI_KEYS_H
#define DEPLOYSIM_UI_KEYS_H

#include <stdio.h>

#include "ui_app.h"
#include "ui_cases.h"
#include "design_read.h"

/* Key handlers: one table drives dispatch and the help screen. */
typedef unsigned (*ui_keys_fn)(ui_app *app, int key);

typedef struct ui_keys_entry {
    int key;              /* curses key code or character                 */
    const char *name;     /* as shown in help: "Up/k"                      */
    const char *help;     /* one line; NULL: an alias listed with the first */
    ui_keys_fn fn;
} ui_keys_entry;

extern const ui_keys_entry ui_keys[];
extern const size_t ui_nkeys;

/* Write the key table as the man page's KEYS section (roff). */
void ui_keys_write_man(FILE *out);

/* Dispatch KEY in MODE_NORMAL through the table. */
unsigned ui_keys_dispatch(ui_app *app, int key);

/* Keys in the other modes. */
unsigned ui_keys_line(ui_app *app, int key);
unsigned ui_keys_confirm(ui_app *app, int key);
unsigned ui_keys_log(ui_app *app, int key);
unsigned ui_keys_tornado(ui_app *app, int key);
/* MODE_TRADE (H's table): move, Enter loads the row, Esc stops the trade. */
unsigned ui_keys_trade(ui_app *app, int key);



#endif
