/* SPDX-License-Identifier: MIT */
/* tornado: the tornado chart of the one-at-a-time sensitivities
 * (sensitivity.h) as a self-contained SVG, for --report's figure and
 * --plot with --sensitivity.  It reads without colour: one bar a key,
 * largest swing on top, from the quantity at the key's low end to the
 * value at its high end across a line at the nominal value; the low end's
 * part hatched, the high end's solid grey, a legend that says so, the end
 * values written at the bar ends and each key's range beside its name.  A
 * key whose ends give different outcomes gets the words instead of a bar.
 * Each bar is a <g class="bar" data-key=... data-low=... data-high=...>
 * so that a test can read it back. */
#ifndef DEPLOYSIM_TORNADO_H
#define DEPLOYSIM_TORNADO_H

#include <stdio.h>
#include "design.h"
#include "diag.h"
#include "sensitivity.h"

/* The quantity a chart of S shows: the deployment time, or where the
 * nominal design does not latch (it has none) the peak current. */
sens_qty tornado_quantity(const sens_result *s);

/* The chart of quantity Q of S (design D, case CASE_NAME or NULL for the
 * nominal design).  DS_ERR_IO on a write error; DS_ERR_INPUT when Q is not
 * reported or no key has a swing. */
ds_status tornado_svg(FILE *out, const design *d, const sens_result *s, sens_qty q, const char *case_name,
                      diag *e);

#endif
