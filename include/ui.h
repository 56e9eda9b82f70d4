/* SPDX-License-Identifier: MIT */
/* ui: the interactive what-if screen (ncurses).  The state lives in a sheet
 * (include/sheet.h) held by the app (include/ui_keys.h); this layer owns the
 * terminal, the main loop and drawing.  Only src/ui*.c include curses. */
#ifndef DEPLOYSIM_UI_H
#define DEPLOYSIM_UI_H

#include "design.h"

/* 0 when standard input and output are terminals; else say so on stderr
 * and return the exit status (2). */
int ui_need_terminal(void);

/* Run the screen on design D (loaded by the caller); DEFAULT_PATH is the
 * shipped default design's path ("" or NULL: none), ASCII asks for ASCII
 * glyphs only; ORIGIN (NULL: none) says where a design without a path
 * comes from, for the title while it has none ("case ground of
 * configs/ground-vs-orbit.cfg").  Returns the process exit status. */
int ui_main(const design *d, const char *default_path, int ascii, const char *origin);

#endif
