/* SPDX-License-Identifier: MIT */
/* ui_plots: the plots beside the sheet, in H rows and W columns from
 * (Y0, X0): the deployment (the angle, the speed, the current, of the
 * design and its family, zoomed or not, with the cursor) and the margins
 * plot (M); and a run's trace read at a time.  Plot grids (plot.h) copied
 * to the screen through ui_paint. */
#ifndef DEPLOYSIM_UI_PLOTS_H
#define DEPLOYSIM_UI_PLOTS_H

#include "run.h"
#include "ui_app.h"

void ui_plots_draw(ui_app *app, int y0, int x0, int h, int w);
void ui_plots_margins(ui_app *app, int y0, int x0, int h, int w);

/* Trace TR at time T (interpolated): the angle, speed and current; 0 when
 * T is outside it. */
int ui_plots_trace_at(const run_trace *tr, double t, double *th, double *om, double *cur);

#endif
