/* SPDX-License-Identifier: MIT */
/* plot_tick: the numbers of a plot's axis: a flat range widened, nice tick
 * values and their compact labels.  plot.h gives the last two under its
 * own names (plot_nice_ticks, plot_format_tick) as well.  No state: every
 * function is reentrant. */
#ifndef DEPLOYSIM_PLOT_TICK_H
#define DEPLOYSIM_PLOT_TICK_H

#include <stddef.h>

/* Widen a flat range (lo == hi): +-10 % of the value, or -1 .. 1 around
 * zero; any other range is left as it is. */
void plot_tick_widen(double *lo, double *hi);

/* Nice ticks (Heckbert's "nice numbers", steps 1, 2, 2.5 or 5 x 10^k):
 * plot_nice_ticks in plot.h says what they are and when there are none. */
int plot_tick_nice(double lo, double hi, int max_ticks, double *ticks, int *nticks, double *step);

/* Tick value V of an axis of step STEP, compactly: plot_format_tick in
 * plot.h says how. */
int plot_tick_format(double v, double step, char *buf, size_t len);

#endif
