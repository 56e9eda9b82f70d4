/* SPDX-License-Identifier: MIT */
/* ui_tornado: the tornado view (key T) drawn into a plot grid, without
 * curses: for each key of the sheet's sensitivities (sheet_sens.h), largest
 * swing of the chosen quantity on top, a bar from the quantity at the key's
 * low end to the value at its high end across a line at the nominal value,
 * the two end values printed beside it (in the screen's 5 digits, the
 * numbers --batch --sensitivity gives) and the swing; a key whose ends give
 * different outcomes says so in words instead of a bar.  It reads without
 * colour: the low end's part and the high end's are different glyphs, a
 * legend says which.  ui.c copies the grid to the screen. */
#ifndef DEPLOYSIM_UI_TORNADO_H
#define DEPLOYSIM_UI_TORNADO_H

#include <stddef.h>

#include "plot.h"
#include "sheet_sens.h"

/* What the view's state line says besides the bars. */
typedef struct ui_tornado_state {
    int current;            /* T is of the present design                   */
    const char *busy;       /* the runs under way ("2 of 4 keys"), or NULL  */
    int utf8;               /* UTF-8 glyphs (else ASCII)                    */
    size_t top;             /* the first key shown (scrolled)               */
} ui_tornado_state;

/* Draw quantity Q of T into the whole grid G.  Returns PLOT_OK, or
 * PLOT_ERR_TOO_SMALL (the grid then says so where it fits). */
int ui_tornado_render(const sheet_sens *t, sens_qty q, const ui_tornado_state *st, plot_grid *g);

/* The keys the grid G shows at once (the page for scrolling). */
size_t ui_tornado_rows(const plot_grid *g);

#endif
