/* SPDX-License-Identifier: MIT */
/* plot: line plots drawn into a plain character grid (no curses here).
 *
 * A plot_grid is width x height cells; each cell holds one UTF-8 character
 * (up to 4 bytes + NUL) and a role.  plot_render() draws one plot into a
 * rectangle of the grid; the UI copies the grid to the screen and maps each
 * role to a colour / attribute (PLOT_ROLE_CURRENT: bold).  Tests and the
 * --dump option read the grid back with plot_grid_to_text().
 *
 * Layout of one plot, top to bottom (rows that have nothing to show are left
 * out):
 *
 *   header    y_title at the left edge, title centred over the rectangle
 *   legend    one or more lines, right-aligned: "* 50 ohm  o 0 ohm  + ..."
 *   data      y tick labels | axis | data area (the curves)
 *   x axis    corner and axis line, tick marks at the x ticks
 *   x labels  x tick labels, centred under their ticks (show_x_labels)
 *   x title   centred under the data area (x_title non-empty)
 *
 * When the rectangle is short, rows are given up in this order so that the
 * data area keeps PLOT_MIN_DATA_H rows: extra legend lines, the x title, the
 * legend, the header.
 *
 * Two stacked plots sharing a time axis: render both with the same x range
 * (auto_x = 0, same x_min/x_max, or identical auto data), the upper one with
 * show_x_labels = 0 and no x_title; to make their data areas start at the
 * same column, render both once, take the larger plot_layout.label_w and
 * render both again with spec.y_label_width set to it.
 *
 * Glyphs, by mode (the tables in plot.c have one row per mode):
 *
 *                    PLOT_GLYPHS_ASCII           PLOT_GLYPHS_BRAILLE
 *   axes             |  -  corner +  ticks +     │  ─  corner └  ticks ┤ ┬
 *   reference line   "- - -" (dashed)            ┄┄┄
 *   curves           one glyph per series        Braille U+2800 + dot bits,
 *                    (current '*', family        2 x 4 dots per cell
 *                    o + x # % @ & = )
 *   markers          (the glyph is the marker)   the series' ASCII glyph
 *                                                every marker_every columns
 *
 * Series identity.  The series with current != 0 is "the current design":
 * glyph '*', role PLOT_ROLE_CURRENT.  The other series (the family, e.g.
 * other R_ext values) get, in array order, family index k = 0, 1, ...: glyph
 * "o+x#%@&="[k % 8] and role PLOT_ROLE_SERIES0 + k % 8 (glyphs and roles
 * repeat after 8).  Where several series fall in the same cell, the cell
 * shows the current series, else the lowest array index (one role per cell;
 * in braille mode the dots of all series in the cell are kept, the role is
 * the winner's).  Telling series apart without colour:
 *   ASCII:   each series has its own glyph, listed in the legend.
 *   Braille: with two or more series, every series also gets its ASCII glyph
 *            as a marker in one cell of every marker_every-th data column
 *            (default PLOT_MARKER_EVERY = 8, at least the number of series);
 *            the series' phases are staggered so that their markers fall in
 *            different columns.  A marker is only put where the series owns
 *            the cell, so family markers never cover the current curve.
 *            The legend shows the marker glyphs.
 *
 * Text (titles, labels) is UTF-8; each code point takes one cell (no
 * double-width or combining characters).  Invalid bytes are shown as '?'.
 */
#ifndef DEPLOYSIM_PLOT_H
#define DEPLOYSIM_PLOT_H

#include <stddef.h>

/* Return codes of the plot functions. */
enum {
    PLOT_OK = 0,
    PLOT_ERR_NONFINITE = -1, /* a sample (x or y) is NaN or infinite          */
    PLOT_ERR_TOO_SMALL = -2, /* the rectangle cannot hold axes and labels     */
    PLOT_ERR_ARG = -3,       /* NULL pointer, rectangle outside the grid, bad
                                fixed range (min >= max or not finite), ref_y
                                not finite, data spanning more than DBL_MAX */
    PLOT_ERR_NOMEM = -4      /* memory allocation failed                      */
};

/* Smallest rectangle plot_render() accepts, and the smallest data area it
 * will keep (after giving up header, legend and x title rows). */
#define PLOT_MIN_W 12
#define PLOT_MIN_H 5
#define PLOT_MIN_DATA_W 6
#define PLOT_MIN_DATA_H 3

#define PLOT_FAMILY_GLYPHS 8     /* distinct family glyphs / roles         */
#define PLOT_MARKER_EVERY 8      /* default braille marker spacing (cells) */
#define PLOT_GRID_MAX 4096       /* largest grid width or height           */

typedef enum plot_role {
    PLOT_ROLE_EMPTY = 0,
    PLOT_ROLE_AXIS,          /* axis lines, corner, tick marks             */
    PLOT_ROLE_TICK_LABEL,
    PLOT_ROLE_TITLE,         /* title, axis titles, error messages         */
    PLOT_ROLE_REFLINE,       /* the reference (latch) line and its label   */
    PLOT_ROLE_LEGEND,        /* legend text (a legend glyph has its
                                series' role)                              */
    PLOT_ROLE_CURRENT,       /* the current design's curve                 */
    PLOT_ROLE_SERIES0,       /* family series k: PLOT_ROLE_SERIES0 + k % 8 */
    PLOT_ROLE_SERIES_LAST = PLOT_ROLE_SERIES0 + PLOT_FAMILY_GLYPHS - 1,
    PLOT_ROLE_MARK,          /* the vertical marker (deployment time)      */
    PLOT_ROLE_CURSOR,        /* the vertical read-out cursor               */
    PLOT_ROLE_COUNT
} plot_role;

typedef enum plot_glyphs {
    PLOT_GLYPHS_ASCII = 0,
    PLOT_GLYPHS_BRAILLE,     /* UTF-8: Braille curves, box-drawing axes    */
    PLOT_GLYPHS_COUNT
} plot_glyphs;

typedef struct plot_cell {
    char glyph[5];           /* one UTF-8 character, NUL-terminated        */
    plot_role role;
} plot_cell;

typedef struct plot_grid {
    int width, height;
    plot_cell *cells;        /* row-major: cells[y * width + x]            */
} plot_grid;

/* One curve.  x and y hold n samples (n = 0 is allowed: nothing is drawn,
 * the series still appears in the legend; x and y may then be NULL).
 * Consecutive samples are joined by straight lines. */
typedef struct plot_series {
    const double *x, *y;
    size_t n;
    const char *label;       /* legend text (UTF-8); NULL: glyph only      */
    int current;             /* non-zero: the current design (bold, '*')   */
} plot_series;

typedef struct plot_spec {
    const char *title;       /* NULL or "" for none                        */
    const char *x_title;     /* with unit, e.g. "t [s]"; NULL: no row      */
    const char *y_title;     /* with unit, e.g. "θ [deg]", header left     */
    double x_min, x_max;     /* range when auto_x == 0 (x_min < x_max)     */
    double y_min, y_max;     /* range when auto_y == 0 (y_min < y_max)     */
    int auto_x, auto_y;      /* non-zero: range from the data (and ref_y),
                                widened to the outer nice ticks; a flat
                                range is widened by 10 % (or +-1 around 0);
                                no data at all gives 0 .. 1               */
    int has_ref;             /* draw a horizontal line at ref_y            */
    double ref_y;
    const char *ref_label;   /* written on the line, e.g. "latch 90 deg",
                                at the end (left or right) where it hides
                                fewer curve cells; the right on a tie     */
    int show_x_labels;       /* 0: no x tick labels (upper stacked plot)   */
    int legend;              /* non-zero: legend lines under the header    */
    int marker_every;        /* braille markers: every N data columns;
                                0: PLOT_MARKER_EVERY; < 0: no markers      */
    int y_label_width;       /* minimum width of the y tick label column   */
    int y_from_current;      /* auto_y from the current series only (and
                                ref_y): the others are clipped            */
    const int *slots;        /* NULL: family glyphs and roles by position
                                among the family series; else slots[i] >= 0
                                is series i's family index, so that a
                                series keeps its glyph and colour when
                                others are left out                       */
    int has_mark;            /* a dotted vertical line at mark_x (the
                                deployment time), under the curves        */
    double mark_x;
    const double *axis_marks; /* NULL, or one x per series (NaN: none): the
                                series' glyph on the x axis at that x (the
                                deployment time of each run)              */
    int has_cursor;          /* a vertical cursor line at cursor_x, over
                                the curves                                */
    double cursor_x;
} plot_spec;

/* With auto_y, every row spans the same value and each y tick sits on the
 * row whose values it is: the ticks are a whole number of rows apart, the
 * lowest at the bottom row's lowest dot; the range runs on from the top
 * tick to the top of the data area (y_max may lie above the last tick).
 * A value v is in row data_y + data_h - 1 - floor((v - y_min) /
 * (y_max - y_min) * (data_h * sub_h - 1) + 0.5) / sub_h. */

/* Where plot_render() put things (grid coordinates) and the final ranges. */
typedef struct plot_layout {
    int data_x, data_y;      /* top-left cell of the data area             */
    int data_w, data_h;      /* size of the data area in cells             */
    int axis_col;            /* column of the y axis (data_x - 1)          */
    int axis_row;            /* row of the x axis (data_y + data_h)        */
    int label_w;             /* width of the y tick label column           */
    int sub_w, sub_h;        /* dots per cell: 1 x 1 ASCII, 2 x 4 braille  */
    double x_min, x_max, y_min, y_max; /* the ranges the data area spans  */
    int nx_ticks, ny_ticks;
} plot_layout;

/* A spec with auto ranges, x labels and legend on, everything else off. */
plot_spec plot_spec_default(void);

/* Allocate a width x height grid of blank cells (' ', PLOT_ROLE_EMPTY).
 * 1 <= width, height <= PLOT_GRID_MAX.  Returns PLOT_OK, PLOT_ERR_ARG or
 * PLOT_ERR_NOMEM (then g->cells is NULL).  plot_grid_free() releases it and
 * may be called on a zeroed or failed grid. */
int plot_grid_init(plot_grid *g, int width, int height);
void plot_grid_free(plot_grid *g);
void plot_grid_clear(plot_grid *g);

/* The cell at column x, row y, or NULL when outside the grid. */
const plot_cell *plot_grid_cell(const plot_grid *g, int x, int y);

/* Draw one plot into the rectangle at (x0, y0), w x h cells, of G (the
 * rectangle is cleared first; it must lie inside the grid).  LAYOUT, when not
 * NULL, receives where things went (only meaningful on PLOT_OK).
 * Returns:
 *   PLOT_OK
 *   PLOT_ERR_ARG        bad arguments (nothing drawn; data spanning more
 *                       than DBL_MAX leave the rectangle cleared)
 *   PLOT_ERR_NONFINITE  a series holds a NaN or infinite x or y sample: the
 *                       data are refused, not skipped; the rectangle is
 *                       cleared and shows "non-finite data" if that fits
 *   PLOT_ERR_TOO_SMALL  w < PLOT_MIN_W, h < PLOT_MIN_H, or no room for a
 *                       PLOT_MIN_DATA_W x PLOT_MIN_DATA_H data area; the
 *                       rectangle is cleared and shows "too small" if that
 *                       fits
 *   PLOT_ERR_NOMEM
 * Samples outside a fixed range are clipped (lines run to the edge). */
int plot_render(plot_grid *g, int x0, int y0, int w, int h,
                const plot_spec *spec, const plot_series *series,
                size_t nseries, plot_glyphs mode, plot_layout *layout);

/* Write the grid as text, rows joined with '\n' (no final newline), into
 * BUF of LEN bytes, always NUL-terminated when LEN > 0 and never cutting a
 * cell's UTF-8 character.  Returns the length the full text needs (without
 * the NUL), like snprintf. */
size_t plot_grid_to_text(const plot_grid *g, char *buf, size_t len);

/* Nice ticks (Heckbert's "nice numbers", steps 1, 2, 2.5 or 5 x 10^k):
 * the smallest such step for which the ticks from floor(lo/step)*step to
 * ceil(hi/step)*step number at most MAX_TICKS.  TICKS (room for MAX_TICKS
 * values) receives them in increasing order, *NTICKS their count and *STEP
 * (may be NULL) the step.  Each tick is the double nearest its decimal value
 * (0.6, not 0.6000000000000001).  A flat range (lo == hi) is first widened
 * as plot_spec.auto_y describes.  Returns 0, or -1 when lo or hi is not
 * finite, lo > hi, max_ticks < 2, a pointer is NULL, the range is too
 * narrow for its magnitude (step below 1e-14 of |lo|), or max_ticks is 2
 * while lo < 0 < hi (0 is always a tick, so that needs 3). */
int plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks,
                    int *nticks, double *step);

/* Format tick value V of an axis with tick step STEP compactly: as many
 * decimals as the step needs, trailing zeros dropped ("0.3", "-2.5", "100",
 * "0"); exponent form when the step is below 1e-3 or at least 1e6 ("1.5e-4",
 * "2e6").  Returns the length written (truncated to LEN - 1). */
int plot_format_tick(double v, double step, char *buf, size_t len);

/* The glyph of a series (as in the legend): '*' for the current one, else
 * the family glyph of FAMILY_INDEX.  The same in both modes. */
const char *plot_series_glyph(int current, size_t family_index);

/* A one-line description of a plot return code. */
const char *plot_strerror(int code);

/* Liang-Barsky: clip segment A-B to [xmin, xmax] x [ymin, ymax] in place;
 * 0 if it misses the box (the renderer's lines, the SVG labels' placement). */
int plot_clip_segment(double *ax, double *ay, double *bx, double *by,
                      double xmin, double xmax, double ymin, double ymax);

#endif
