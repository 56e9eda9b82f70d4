/* SPDX-License-Identifier: MIT */
/* svg: self-contained SVG line plots (one or more panels stacked, sharing
 * a width), written to a stream with no dependency: axes with nice ticks
 * (plot_nice_ticks, as the screen's plots), axis labels with units, a
 * legend, horizontal and vertical reference lines (the latch angle,
 * requirement limits).  Each panel's plot area carries its data range as
 * attributes (data-x-min ... on the <g class="panel">, with the area's
 * pixel rectangle) so that a test can map data to pixels. */
#ifndef DEPLOYSIM_SVG_H
#define DEPLOYSIM_SVG_H

#include <stddef.h>
#include <stdio.h>
#include "diag.h"

typedef struct svg_series {
    const double *x, *y;          /* n points, in the axis units            */
    size_t n;
    const char *label;            /* legend text ("R_ext = 50 ohm")         */
} svg_series;

typedef struct svg_ref {
    int vertical;                 /* 1: x = value, 0: y = value             */
    double value;
    const char *label;            /* drawn beside the line                  */
} svg_ref;

typedef struct svg_panel {
    const char *title;
    const char *x_label, *y_label;/* with units: "t [s]", "theta [deg]"     */
    const svg_series *series;
    size_t nseries;
    const svg_ref *refs;
    size_t nrefs;
} svg_panel;

#define SVG_WIDTH 820             /* px                                      */
#define SVG_PANEL_HEIGHT 320      /* px per panel                            */

/* Write the panels stacked, one legend (the first panel's series labels;
 * series K has the same colour and dash in every panel).  The x range is
 * shared when SHARE_X (the union of all panels' data and vertical refs).
 * Returns DS_ERR_IO on a write error, DS_ERR_INPUT when a panel has no
 * finite data. */
ds_status svg_write(FILE *out, const char *title, const svg_panel *panels, size_t npanels,
                    int share_x, diag *e);

/* S as XML character data or an attribute's value (entities for & < > ",
 * what XML does not allow escaped as a terminal shows it): for the other
 * figures' writers (tornado.h). */
void svg_xml_text(FILE *out, const char *s);

#endif
