/* SPDX-License-Identifier: MIT */
/* ui_paint: what the screen's views draw with: the colours as roles (a
 * colour scheme, or a monochrome one under NO_COLOR), an ASCII and a UTF-8
 * row of glyphs, the words of results still of the design before, text
 * clipped to cells (never a character cut) or wrapped at words, a plot grid
 * (plot.h) copied to the screen, a frame, numbers in the screen's 5 digits.
 * Only the main loop's drawing calls it (src/ui.c, src/ui_overlay.c,
 * src/ui_plots.c). */
#ifndef DEPLOYSIM_UI_PAINT_H
#define DEPLOYSIM_UI_PAINT_H

#include <curses.h>
#include <stddef.h>

#include "plot.h"
#include "ui_app.h"

/* ---- colours are roles, mapped by a scheme ---------------------------- */

typedef enum ui_paint_role {
    UI_PAINT_NORMAL, UI_PAINT_TITLE, UI_PAINT_HEADING, UI_PAINT_CURSOR, UI_PAINT_DERIVED, UI_PAINT_RESULT, UI_PAINT_WARNING,
    UI_PAINT_ERROR, UI_PAINT_AXIS, UI_PAINT_TICK, UI_PAINT_REFLINE, UI_PAINT_LEGEND, UI_PAINT_CURRENT, UI_PAINT_MARK, UI_PAINT_PCURSOR, UI_PAINT_PASS, UI_PAINT_FAIL, UI_PAINT_SUMMARY,
    UI_PAINT_STALE, /* the results of the design before, while it runs again */
    UI_PAINT_SERIES0,
    UI_PAINT_COUNT = UI_PAINT_SERIES0 + PLOT_FAMILY_GLYPHS
} ui_paint_role;

/* Start the colours (NO_COLOR, a terminal without them or too few pairs:
 * the monochrome scheme); ui_paint_has_color says which. */
void ui_paint_init(void);
int ui_paint_has_color(void);

/* The attributes of role R in the scheme in use. */
attr_t ui_paint_attr(ui_paint_role r);

/* A plot grid's role as a colour role. */
ui_paint_role ui_paint_plot_role(plot_role r);

/* ---- glyphs: an ASCII and a UTF-8 row ---------------------------------- */

typedef struct ui_paint_glyph_row {
    const char *ohm, *deg, *deg_s, *modified, *sep, *warn;
    const char *pass, *fail;   /* a requirement's state, for NO_COLOR too */
} ui_paint_glyph_row;

/* The row APP draws with (app->utf8). */
const ui_paint_glyph_row *ui_paint_glyphs(const ui_app *app);

/* The words beside what is still of the design before while it runs again
 * (the results heading, the plot's title, the r table, the info line):
 * drawn in UI_PAINT_STALE, they say it without colour too. */
#define UI_PAINT_STALE_TAG "previous design, rerunning"

/* Whether the results shown are of the design before: its change runs on
 * the worker and they have not been adopted yet (none yet: nothing). */
int ui_paint_stale(const ui_app *app);

/* ---- text, grids, frames ------------------------------------------------- */

/* Cells taken by the first N bytes of UTF-8 text S (a wide character 2, a
 * combining mark 0: utf8.h). */
int ui_paint_cells(const char *s, size_t n);

/* S in at most W cells from (Y, X): cut between characters, never inside
 * one (nor a wide character in half); returns the cells drawn. */
int ui_paint_clipped(int y, int x, int w, const char *s);

/* TEXT wrapped at word boundaries into rows Y0.. of W cells from column X
 * (the first line after PREFIX, the others indented to match); at most
 * MAXROWS rows.  Returns the rows used; ui_paint_wrapped_rows, the rows it
 * would take. */
int ui_paint_wrapped(int y0, int x, int w, int maxrows, const char *prefix, const char *text);
int ui_paint_wrapped_rows(int w, const char *prefix, const char *text);

/* Copy a plot grid to the screen at (y0, x0); IS_STALE: all of it in
 * UI_PAINT_STALE (the runs of the design before). */
void ui_paint_grid(const plot_grid *g, int y0, int x0, int is_stale);

/* A box of ACS lines (ASCII on terminals without them). */
void ui_paint_frame(int y0, int x0, int h, int w);

/* V in the screen's 5 digits (sheet_format_number). */
void ui_paint_num(char *buf, size_t len, double v);

#endif
