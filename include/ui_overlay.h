/* SPDX-License-Identifier: MIT */
/* ui_overlay: the screen's views over the whole terminal, H high and W
 * wide, instead of the sheet and its plots: the help (?), the log (L), H's
 * hardware trade, the W table (r) and the preset picker (m, g, p).  Drawn
 * by the main loop's draw (src/ui.c) through ui_paint; they change nothing
 * but the scroll positions they keep in view. */
#ifndef DEPLOYSIM_UI_OVERLAY_H
#define DEPLOYSIM_UI_OVERLAY_H

#include "ui_app.h"

void ui_overlay_help(ui_app *app, int h, int w);
void ui_overlay_log(ui_app *app, int h, int w);
void ui_overlay_trade(ui_app *app, int h, int w);
void ui_overlay_table(ui_app *app, int h, int w);
void ui_overlay_picker(ui_app *app, int h, int w);

#endif
