/* SPDX-License-Identifier: MIT */
/* plot: line plots drawn into a character grid (see include/plot.h): the
 * grid, the layout of a plot's area (ranges, rows, axes, columns) and the
 * drawing of its parts; an axis's tick values and labels are plot_tick's. */
#include "plot.h"
#include "plot_tick.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TICKS 32        /* tick buffer size of one axis               */
#define TICK_LABEL_MAX 32   /* bytes of one formatted tick label          */
#define FAR_SUBPIXELS 1e12  /* sample coordinates are clamped to +- this  */

/* ---- glyph tables: one row per mode ------------------------------------ */

typedef struct glyph_table {
    const char *hline, *vline, *corner, *xtick, *ytick;
    const char *ref;          /* reference line cell                       */
    int ref_dashed;           /* 1: only every other column                */
    int sub_w, sub_h;         /* dots per cell                             */
    /* Series glyphs: [0] the current design, [1 + k] family series k.  In
     * braille mode they are the markers and legend glyphs; both rows are
     * plain ASCII so that they are one column wide on every terminal. */
    const char *series[1 + PLOT_FAMILY_GLYPHS];
} glyph_table;

static const glyph_table GLYPHS[PLOT_GLYPHS_COUNT] = {
    [PLOT_GLYPHS_ASCII] = {
        "-", "|", "+", "+", "+", "-", 1, 1, 1,
        { "*", "o", "+", "x", "#", "%", "@", "&", "=" } },
    [PLOT_GLYPHS_BRAILLE] = {
        "\xe2\x94\x80",       /* U+2500 ─ */
        "\xe2\x94\x82",       /* U+2502 │ */
        "\xe2\x94\x94",       /* U+2514 └ */
        "\xe2\x94\xac",       /* U+252C ┬ */
        "\xe2\x94\xa4",       /* U+2524 ┤ */
        "\xe2\x94\x84",       /* U+2504 ┄ */
        0, 2, 4,
        { "*", "o", "+", "x", "#", "%", "@", "&", "=" } },
};

/* Braille dot bit of the dot at row r (0 top .. 3), column c (0, 1). */
static const unsigned char BRAILLE_BIT[4][2] = {
    { 0x01, 0x08 }, { 0x02, 0x10 }, { 0x04, 0x20 }, { 0x40, 0x80 }
};

/* ---- small helpers ----------------------------------------------------- */

/* Length in bytes of the UTF-8 character at S, or 0 if S is not a valid
 * lead byte followed by its continuation bytes. */
static int utf8_char_len(const unsigned char *s)
{
    int n;
    if (s[0] < 0x80)
        return 1;
    else if (s[0] >= 0xC2 && s[0] <= 0xDF)
        n = 2;
    else if (s[0] >= 0xE0 && s[0] <= 0xEF)
        n = 3;
    else if (s[0] >= 0xF0 && s[0] <= 0xF4)
        n = 4;
    else
        return 0;
    for (int i = 1; i < n; i++)
        if ((s[i] & 0xC0) != 0x80)
            return 0;
    return n;
}

/* Number of cells TEXT takes (one per code point; invalid bytes count one). */
static int text_cells(const char *text)
{
    int cells = 0;
    if (!text)
        return 0;
    for (const unsigned char *s = (const unsigned char *)text; *s; cells++) {
        int n = utf8_char_len(s);
        s += n ? n : 1;
    }
    return cells;
}

static plot_cell *cell_at(plot_grid *g, int x, int y)
{
    if (x < 0 || y < 0 || x >= g->width || y >= g->height)
        return NULL;
    return &g->cells[(size_t)y * (size_t)g->width + (size_t)x];
}

static void put_cell(plot_grid *g, int x, int y, const char *glyph, plot_role role)
{
    plot_cell *c = cell_at(g, x, y);
    if (!c)
        return;
    size_t n = strlen(glyph);
    if (n > sizeof c->glyph - 1)
        n = sizeof c->glyph - 1;
    memcpy(c->glyph, glyph, n);
    c->glyph[n] = '\0';
    c->role = role;
}

/* Write TEXT from (x, y) rightwards, at most MAXW cells; returns cells used. */
static int put_text(plot_grid *g, int x, int y, int maxw, const char *text, plot_role role)
{
    int used = 0;
    if (!text)
        return 0;
    const unsigned char *s = (const unsigned char *)text;
    while (*s && used < maxw) {
        char ch[5];
        int n = utf8_char_len(s);
        if (n == 0) {
            ch[0] = '?';
            ch[1] = '\0';
            s++;
        } else {
            memcpy(ch, s, (size_t)n);
            ch[n] = '\0';
            s += n;
        }
        put_cell(g, x + used, y, ch, role);
        used++;
    }
    return used;
}

/* ---- public helpers ---------------------------------------------------- */

plot_spec plot_spec_default(void)
{
    plot_spec s;
    memset(&s, 0, sizeof s);
    s.auto_x = 1;
    s.auto_y = 1;
    s.show_x_labels = 1;
    s.legend = 1;
    s.x_max = 1.0;
    s.y_max = 1.0;
    return s;
}

const char *plot_series_glyph(int current, size_t family_index)
{
    const glyph_table *t = &GLYPHS[PLOT_GLYPHS_ASCII];
    return current ? t->series[0] : t->series[1 + family_index % PLOT_FAMILY_GLYPHS];
}

const char *plot_strerror(int code)
{
    switch (code) {
    case PLOT_OK: return "ok";
    case PLOT_ERR_NONFINITE: return "a plotted sample is NaN or infinite";
    case PLOT_ERR_TOO_SMALL: return "the plot area is too small";
    case PLOT_ERR_ARG: return "bad plot arguments";
    case PLOT_ERR_NOMEM: return "out of memory";
    default: return "unknown plot error";
    }
}

/* ---- grid -------------------------------------------------------------- */

int plot_grid_init(plot_grid *g, int width, int height)
{
    if (!g)
        return PLOT_ERR_ARG;
    g->width = g->height = 0;
    g->cells = NULL;
    if (width < 1 || height < 1 || width > PLOT_GRID_MAX || height > PLOT_GRID_MAX)
        return PLOT_ERR_ARG;
    g->cells = calloc((size_t)width * (size_t)height, sizeof *g->cells);
    if (!g->cells)
        return PLOT_ERR_NOMEM;
    g->width = width;
    g->height = height;
    plot_grid_clear(g);
    return PLOT_OK;
}

void plot_grid_free(plot_grid *g)
{
    if (!g)
        return;
    free(g->cells);
    g->cells = NULL;
    g->width = g->height = 0;
}

static void clear_rect(plot_grid *g, int x0, int y0, int w, int h)
{
    for (int y = y0; y < y0 + h; y++)
        for (int x = x0; x < x0 + w; x++)
            put_cell(g, x, y, " ", PLOT_ROLE_EMPTY);
}

void plot_grid_clear(plot_grid *g)
{
    if (g && g->cells)
        clear_rect(g, 0, 0, g->width, g->height);
}

const plot_cell *plot_grid_cell(const plot_grid *g, int x, int y)
{
    if (!g || !g->cells || x < 0 || y < 0 || x >= g->width || y >= g->height)
        return NULL;
    return &g->cells[(size_t)y * (size_t)g->width + (size_t)x];
}

size_t plot_grid_to_text(const plot_grid *g, char *buf, size_t len)
{
    size_t need = 0, pos = 0;
    int full = (len == 0);
    if (!g || !g->cells) {
        if (buf && len)
            buf[0] = '\0';
        return 0;
    }
    for (int y = 0; y < g->height; y++) {
        for (int x = -1; x < g->width; x++) {
            const char *s;
            if (x < 0) {
                if (y == 0)
                    continue;
                s = "\n";
            } else {
                s = g->cells[(size_t)y * (size_t)g->width + (size_t)x].glyph;
                if (!s[0])
                    s = " ";
            }
            size_t n = strnlen(s, sizeof g->cells[0].glyph - 1);
            need += n;
            if (!full && buf && pos + n < len) {
                memcpy(buf + pos, s, n);
                pos += n;
            } else {
                full = 1;
            }
        }
    }
    if (buf && len)
        buf[pos] = '\0';
    return need;
}

/* ---- ticks and labels: plot_tick's, under the names plot.h gives them -- */

int plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int *nticks, double *step)
{
    return plot_tick_nice(lo, hi, max_ticks, ticks, nticks, step);
}

int plot_format_tick(double v, double step, char *buf, size_t len)
{
    return plot_tick_format(v, step, buf, len);
}

/* ---- rendering --------------------------------------------------------- */

typedef struct axis {
    double lo, hi;                    /* the range the data area spans   */
    double tick[MAX_TICKS];
    char label[MAX_TICKS][TICK_LABEL_MAX];
    int n;                            /* number of ticks                 */
    int label_w;                      /* widest label (cells)            */
} axis;

typedef struct render {
    plot_grid *g;
    int x0, y0, w, h;
    const plot_spec *spec;
    const plot_series *s;
    size_t ns;
    const glyph_table *gt;
    int braille;
    int data_x, data_y, data_w, data_h;
    int sub_w, sub_h, ws, hs;         /* dots per cell; data area in dots */
    axis ax, ay;
    unsigned char *bits;              /* per data cell: braille dots      */
    long *owner;                      /* per data cell: series or -1      */
    int *mark;                        /* per data column: marker row      */
    int mark_every, mark_phase;
    size_t cur_series;
} render;

/* Series I beats series J for a cell: current first, then lower index. */
static int beats(const render *r, size_t i, long j)
{
    if (j < 0)
        return 1;
    int ci = r->s[i].current != 0, cj = r->s[(size_t)j].current != 0;
    if (ci != cj)
        return ci;
    return (long)i < j;
}

static size_t family_index(const render *r, size_t i)
{
    size_t k = 0;
    if (r->spec->slots && r->spec->slots[i] >= 0)
        return (size_t)r->spec->slots[i];
    for (size_t j = 0; j < i; j++)
        if (!r->s[j].current)
            k++;
    return k;
}

static plot_role series_role(const render *r, size_t i)
{
    if (r->s[i].current)
        return PLOT_ROLE_CURRENT;
    return (plot_role)(PLOT_ROLE_SERIES0 + (int)(family_index(r, i) % PLOT_FAMILY_GLYPHS));
}

static const char *series_glyph(const render *r, size_t i)
{
    if (r->s[i].current)
        return r->gt->series[0];
    return r->gt->series[1 + family_index(r, i) % PLOT_FAMILY_GLYPHS];
}

/* Dot coordinate of a value: 0 .. ndots - 1 (unclamped, as a double). */
static double to_dots(double v, double lo, double hi, int ndots)
{
    double f = (v - lo) / (hi - lo) * (ndots - 1);
    if (isnan(f))
        f = 0.0;
    if (f > FAR_SUBPIXELS)
        f = FAR_SUBPIXELS;
    if (f < -FAR_SUBPIXELS)
        f = -FAR_SUBPIXELS;
    return f;
}

static int clamp_round(double f, int n)
{
    long v = lround(f);
    if (v < 0)
        v = 0;
    if (v > n - 1)
        v = n - 1;
    return (int)v;
}

static int col_of_x(const render *r, double x)
{
    return r->data_x + clamp_round(to_dots(x, r->ax.lo, r->ax.hi, r->ws), r->ws) / r->sub_w;
}

static int row_of_y(const render *r, double y)
{
    int sy = clamp_round(to_dots(y, r->ay.lo, r->ay.hi, r->hs), r->hs);
    return r->data_y + (r->hs - 1 - sy) / r->sub_h;
}

/* Ticks of an axis: data range [lo, hi] (auto: widened to the outer ticks)
 * or a fixed range (ticks inside it only). */
static void make_axis(axis *a, double lo, double hi, int autorange, int max_ticks)
{
    double step = 0.0;
    int n = 0;
    if (max_ticks > MAX_TICKS)
        max_ticks = MAX_TICKS;
    if (max_ticks < 2)
        max_ticks = 2;
    if (autorange)
        plot_tick_widen(&lo, &hi);
    a->lo = lo;
    a->hi = hi;
    a->n = 0;
    a->label_w = 0;
    if (plot_nice_ticks(lo, hi, max_ticks, a->tick, &n, &step) != 0)
        return; /* no ticks: the raw range is used */
    if (autorange) {
        a->lo = a->tick[0];
        a->hi = a->tick[n - 1];
        a->n = n;
    } else {
        double eps = (hi - lo) * 1e-9;
        for (int i = 0; i < n; i++)
            if (a->tick[i] >= lo - eps && a->tick[i] <= hi + eps)
                a->tick[a->n++] = a->tick[i];
    }
    for (int i = 0; i < a->n; i++) {
        plot_format_tick(a->tick[i], step, a->label[i], sizeof a->label[i]);
        int lw = text_cells(a->label[i]);
        if (lw > a->label_w)
            a->label_w = lw;
    }
}

static void draw_message(render *r, const char *text)
{
    int n = (int)strlen(text);
    if (n <= r->w && r->h >= 1)
        put_text(r->g, r->x0 + (r->w - n) / 2, r->y0 + (r->h - 1) / 2, n, text,
                 PLOT_ROLE_TITLE);
}

/* Legend: items "G label" separated by two spaces, wrapped greedily into
 * lines of at most w cells.  Returns the number of lines; draws the first
 * MAXLINES of them right-aligned from row Y when DRAW. */
static int legend_lines(render *r, int draw, int y, int maxlines)
{
    int lines = 0;
    size_t i = 0;
    while (i < r->ns) {
        size_t first = i;
        int width = 0;
        for (; i < r->ns; i++) {
            int lw = text_cells(r->s[i].label);
            int iw = 1 + (lw ? 1 + lw : 0);
            int add = (i == first ? iw : 2 + iw);
            if (i > first && width + add > r->w)
                break;
            width += add;
        }
        if (draw && lines < maxlines) {
            int x = r->x0 + r->w - width;
            if (x < r->x0)
                x = r->x0;
            int end = r->x0 + r->w;
            for (size_t j = first; j < i && x < end; j++) {
                if (j > first)
                    x += 2;
                if (x >= end)
                    break;
                put_cell(r->g, x, y + lines, series_glyph(r, j), series_role(r, j));
                x += 1;
                if (r->s[j].label && r->s[j].label[0] && x + 1 < end) {
                    x += 1;
                    x += put_text(r->g, x, y + lines, end - x, r->s[j].label,
                                  PLOT_ROLE_LEGEND);
                }
            }
        }
        lines++;
    }
    return lines;
}

static void draw_header(render *r)
{
    const char *yt = r->spec->y_title, *t = r->spec->title;
    int yw = put_text(r->g, r->x0, r->y0, r->w, yt, PLOT_ROLE_TITLE);
    int tw = text_cells(t);
    if (tw == 0)
        return;
    int x = r->x0 + (r->w - tw) / 2;
    if (yw > 0 && x < r->x0 + yw + 2)
        x = r->x0 + yw + 2;
    if (x < r->x0)
        x = r->x0;
    if (x < r->x0 + r->w)
        put_text(r->g, x, r->y0, r->x0 + r->w - x, t, PLOT_ROLE_TITLE);
}

static void draw_axes(render *r)
{
    const glyph_table *gt = r->gt;
    int ac = r->data_x - 1, ar = r->data_y + r->data_h;
    for (int y = r->data_y; y < ar; y++)
        put_cell(r->g, ac, y, gt->vline, PLOT_ROLE_AXIS);
    put_cell(r->g, ac, ar, gt->corner, PLOT_ROLE_AXIS);
    for (int x = r->data_x; x < r->data_x + r->data_w; x++)
        put_cell(r->g, x, ar, gt->hline, PLOT_ROLE_AXIS);

    for (int i = 0; i < r->ay.n; i++) {
        int row = row_of_y(r, r->ay.tick[i]);
        put_cell(r->g, ac, row, gt->ytick, PLOT_ROLE_AXIS);
        int lw = text_cells(r->ay.label[i]);
        put_text(r->g, ac - lw, row, lw, r->ay.label[i], PLOT_ROLE_TICK_LABEL);
    }
    int prev_end = r->x0 - 1; /* first free column after the previous label */
    for (int i = 0; i < r->ax.n; i++) {
        int col = col_of_x(r, r->ax.tick[i]);
        put_cell(r->g, col, ar, gt->xtick, PLOT_ROLE_AXIS);
        if (!r->spec->show_x_labels)
            continue;
        int lw = text_cells(r->ax.label[i]);
        int x = col - lw / 2;
        if (x + lw > r->x0 + r->w)
            x = r->x0 + r->w - lw;
        if (x < r->x0)
            x = r->x0;
        if (i > 0 && x <= prev_end)
            continue; /* would touch the previous label */
        put_text(r->g, x, ar + 1, lw, r->ax.label[i], PLOT_ROLE_TICK_LABEL);
        prev_end = x + lw;
    }
}

/* Dot visitors. */
typedef void (*visit_fn)(render *r, size_t si, int sx, int sy);

static void visit_set(render *r, size_t si, int sx, int sy)
{
    int top = r->hs - 1 - sy;
    size_t c = (size_t)(top / r->sub_h) * (size_t)r->data_w + (size_t)(sx / r->sub_w);
    if (r->braille)
        r->bits[c] |= BRAILLE_BIT[top % r->sub_h][sx % r->sub_w];
    if (beats(r, si, r->owner[c]))
        r->owner[c] = (long)si;
}

static void visit_mark(render *r, size_t si, int sx, int sy)
{
    int top = r->hs - 1 - sy;
    int cx = sx / r->sub_w, cy = top / r->sub_h;
    if (cx % r->mark_every != r->mark_phase || r->mark[cx] >= 0)
        return;
    if (r->owner[(size_t)cy * (size_t)r->data_w + (size_t)cx] == (long)si)
        r->mark[cx] = cy;
}

static void bresenham(render *r, size_t si, int x0, int y0, int x1, int y1, visit_fn fn)
{
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        fn(r, si, x0, y0);
        if (x0 == x1 && y0 == y1)
            break;
        int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

int plot_clip_segment(double *ax, double *ay, double *bx, double *by,
                      double xmin, double xmax, double ymin, double ymax)
{
    double t0 = 0.0, t1 = 1.0, dx = *bx - *ax, dy = *by - *ay;
    double p[4] = { -dx, dx, -dy, dy };
    double q[4] = { *ax - xmin, xmax - *ax, *ay - ymin, ymax - *ay };
    for (int k = 0; k < 4; k++) {
        if (p[k] == 0.0) {
            if (q[k] < 0.0)
                return 0;
        } else {
            double t = q[k] / p[k];
            if (p[k] < 0.0) {
                if (t > t1)
                    return 0;
                if (t > t0)
                    t0 = t;
            } else {
                if (t < t0)
                    return 0;
                if (t < t1)
                    t1 = t;
            }
        }
    }
    double nax = *ax + t0 * dx, nay = *ay + t0 * dy;
    double nbx = *ax + t1 * dx, nby = *ay + t1 * dy;
    *ax = nax;
    *ay = nay;
    *bx = nbx;
    *by = nby;
    return 1;
}

static void raster_series(render *r, size_t si, visit_fn fn)
{
    const plot_series *s = &r->s[si];
    double xmin = -0.5, xmax = r->ws - 0.5, ymin = -0.5, ymax = r->hs - 0.5;
    for (size_t k = 0; k < s->n; k++) {
        double ax = to_dots(s->x[k], r->ax.lo, r->ax.hi, r->ws);
        double ay = to_dots(s->y[k], r->ay.lo, r->ay.hi, r->hs);
        double bx = ax, by = ay;
        if (k + 1 < s->n) {
            bx = to_dots(s->x[k + 1], r->ax.lo, r->ax.hi, r->ws);
            by = to_dots(s->y[k + 1], r->ay.lo, r->ay.hi, r->hs);
        } else if (s->n > 1) {
            break; /* the last sample ended the previous segment */
        }
        if (!plot_clip_segment(&ax, &ay, &bx, &by, xmin, xmax, ymin, ymax))
            continue;
        bresenham(r, si, clamp_round(ax, r->ws), clamp_round(ay, r->hs),
                  clamp_round(bx, r->ws), clamp_round(by, r->hs), fn);
    }
}

static void draw_series(render *r)
{
    size_t ncells = (size_t)r->data_w * (size_t)r->data_h;
    for (size_t c = 0; c < ncells; c++) {
        r->bits[c] = 0;
        r->owner[c] = -1;
    }
    for (size_t i = 0; i < r->ns; i++)
        raster_series(r, i, visit_set);
    for (int cy = 0; cy < r->data_h; cy++) {
        for (int cx = 0; cx < r->data_w; cx++) {
            size_t c = (size_t)cy * (size_t)r->data_w + (size_t)cx;
            if (r->owner[c] < 0)
                continue;
            size_t si = (size_t)r->owner[c];
            char glyph[5];
            if (r->braille) {
                unsigned cp = 0x2800u + r->bits[c];
                glyph[0] = (char)(0xE0 | (cp >> 12));
                glyph[1] = (char)(0x80 | ((cp >> 6) & 0x3F));
                glyph[2] = (char)(0x80 | (cp & 0x3F));
                glyph[3] = '\0';
            } else {
                snprintf(glyph, sizeof glyph, "%s", series_glyph(r, si));
            }
            put_cell(r->g, r->data_x + cx, r->data_y + cy, glyph, series_role(r, si));
        }
    }
    /* Braille markers, so that curves can be told apart without colour. */
    if (!r->braille || r->ns < 2 || r->ns > (size_t)PLOT_GRID_MAX || r->spec->marker_every < 0)
        return;
    int every = r->spec->marker_every ? r->spec->marker_every : PLOT_MARKER_EVERY;
    if ((size_t)every < r->ns)
        every = (int)r->ns; /* distinct phases (ns <= every after this) */
    r->mark_every = every;
    for (size_t i = 0; i < r->ns; i++) {
        r->mark_phase = (int)((i * (size_t)every) / r->ns);
        for (int cx = 0; cx < r->data_w; cx++)
            r->mark[cx] = -1;
        raster_series(r, i, visit_mark);
        for (int cx = 0; cx < r->data_w; cx++)
            if (r->mark[cx] >= 0)
                put_cell(r->g, r->data_x + cx, r->data_y + r->mark[cx],
                         series_glyph(r, i), series_role(r, i));
    }
}

/* A vertical line at X across the data area: dotted (every other row) or
 * solid. */
static void draw_vline(render *r, double x, const char *glyph, int dotted, plot_role role)
{
    double eps = (r->ax.hi - r->ax.lo) * 1e-9;
    if (!isfinite(x) || x < r->ax.lo - eps || x > r->ax.hi + eps)
        return;
    int col = col_of_x(r, x);
    for (int y = 0; y < r->data_h; y++)
        if (!dotted || y % 2 == 1)
            put_cell(r->g, col, r->data_y + y, glyph, role);
}

static int is_series_role(plot_role role)
{
    return role == PLOT_ROLE_CURRENT ||
           (role >= PLOT_ROLE_SERIES0 && role <= PLOT_ROLE_SERIES_LAST);
}

static void draw_ref_line(render *r, int label)
{
    const plot_spec *sp = r->spec;
    double eps = (r->ay.hi - r->ay.lo) * 1e-9;
    if (!sp->has_ref || sp->ref_y < r->ay.lo - eps || sp->ref_y > r->ay.hi + eps)
        return;
    int row = row_of_y(r, sp->ref_y);
    if (!label) {
        for (int c = 0; c < r->data_w; c++)
            if (!r->gt->ref_dashed || c % 2 == 0)
                put_cell(r->g, r->data_x + c, row, r->gt->ref, PLOT_ROLE_REFLINE);
        return;
    }
    /* The label goes at the end of the line where it hides fewer curve
     * cells (the right end on a tie), one cell in from the edge. */
    int lw = text_cells(sp->ref_label);
    if (lw == 0)
        return;
    if (lw > r->data_w - 2)
        lw = r->data_w - 2;
    if (lw <= 0)
        return;
    int left = r->data_x + 1, right = r->data_x + r->data_w - 1 - lw;
    int nl = 0, nr = 0;
    for (int i = 0; i < lw; i++) {
        nl += is_series_role(plot_grid_cell(r->g, left + i, row)->role);
        nr += is_series_role(plot_grid_cell(r->g, right + i, row)->role);
    }
    put_text(r->g, nl < nr ? left : right, row, lw, sp->ref_label, PLOT_ROLE_REFLINE);
}

/* The arguments plot_render refuses: PLOT_ERR_ARG, else PLOT_OK. */
static int check_args(const plot_grid *g, int x0, int y0, int w, int h, const plot_spec *spec,
                      const plot_series *series, size_t nseries, plot_glyphs mode)
{
    if (!g || !g->cells || !spec || (nseries > 0 && !series) ||
        (int)mode < 0 || mode >= PLOT_GLYPHS_COUNT)
        return PLOT_ERR_ARG;
    if (w < 1 || h < 1 || x0 < 0 || y0 < 0 || w > g->width - x0 || h > g->height - y0)
        return PLOT_ERR_ARG;
    if (!spec->auto_x && !(isfinite(spec->x_min) && isfinite(spec->x_max) &&
                           spec->x_min < spec->x_max && isfinite(spec->x_max - spec->x_min)))
        return PLOT_ERR_ARG;
    if (!spec->auto_y && !(isfinite(spec->y_min) && isfinite(spec->y_max) &&
                           spec->y_min < spec->y_max && isfinite(spec->y_max - spec->y_min)))
        return PLOT_ERR_ARG;
    if (spec->has_ref && !isfinite(spec->ref_y))
        return PLOT_ERR_ARG;
    for (size_t i = 0; i < nseries; i++)
        if (series[i].n > 0 && (!series[i].x || !series[i].y))
            return PLOT_ERR_ARG;
    return PLOT_OK;
}

/* The ranges to plot: the data's extent (the reference line's value with
 * it; y only of the current series with y_from_current), or the spec's
 * fixed range; flat ranges widened.  NaN and Inf are refused
 * (PLOT_ERR_NONFINITE, with a message in the area); so is a range too
 * wide to scale (PLOT_ERR_ARG). */
static int data_range(render *r, double *xlo_out, double *xhi_out, double *ylo_out, double *yhi_out)
{
    const plot_spec *spec = r->spec;
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (size_t i = 0; i < r->ns; i++) {
        for (size_t k = 0; k < r->s[i].n; k++) {
            double x = r->s[i].x[k], y = r->s[i].y[k];
            if (!isfinite(x) || !isfinite(y)) {
                draw_message(r, "non-finite data");
                return PLOT_ERR_NONFINITE;
            }
            xlo = fmin(xlo, x);
            xhi = fmax(xhi, x);
            if (spec->y_from_current && !r->s[i].current)
                continue;
            ylo = fmin(ylo, y);
            yhi = fmax(yhi, y);
        }
    }
    if (spec->has_ref) {
        ylo = fmin(ylo, spec->ref_y);
        yhi = fmax(yhi, spec->ref_y);
    }
    if (xlo > xhi) {
        xlo = 0.0;
        xhi = 1.0;
    }
    if (ylo > yhi) {
        ylo = 0.0;
        yhi = 1.0;
    }
    if (!spec->auto_x) {
        xlo = spec->x_min;
        xhi = spec->x_max;
    }
    if (!spec->auto_y) {
        ylo = spec->y_min;
        yhi = spec->y_max;
    }
    if (spec->auto_x)
        plot_tick_widen(&xlo, &xhi);
    if (spec->auto_y)
        plot_tick_widen(&ylo, &yhi);
    if (!isfinite(xlo) || !isfinite(xhi) || !isfinite(ylo) || !isfinite(yhi) ||
        !isfinite(xhi - xlo) || !isfinite(yhi - ylo))
        return PLOT_ERR_ARG; /* range too wide to scale */
    *xlo_out = xlo;
    *xhi_out = xhi;
    *ylo_out = ylo;
    *yhi_out = yhi;
    return PLOT_OK;
}

/* The rows of the area, top to bottom: the header, the legend, the data,
 * the x axis, its labels and its title.  While the data would get fewer
 * than PLOT_MIN_DATA_H rows, the legend shrinks, then the x title, the
 * legend and the header go.  Sets *HEADER, *LEG (legend lines) and *XT
 * (x title shown) and r's data rows; PLOT_ERR_TOO_SMALL when even that
 * does not leave the data enough. */
static int layout_rows(render *r, int *header_out, int *leg_out, int *xt_out)
{
    const plot_spec *spec = r->spec;
    int header = text_cells(spec->title) > 0 || text_cells(spec->y_title) > 0;
    int leg = (spec->legend && r->ns > 0) ? legend_lines(r, 0, 0, 0) : 0;
    int xl = spec->show_x_labels != 0;
    int xt = text_cells(spec->x_title) > 0;
    int data_h;
    for (;;) {
        data_h = r->h - header - leg - 1 - xl - xt;
        if (data_h >= PLOT_MIN_DATA_H)
            break;
        if (leg > 1)
            leg--;
        else if (xt)
            xt = 0;
        else if (leg)
            leg = 0;
        else if (header)
            header = 0;
        else
            break;
    }
    if (data_h < PLOT_MIN_DATA_H) {
        draw_message(r, "too small");
        return PLOT_ERR_TOO_SMALL;
    }
    r->data_h = data_h;
    r->data_y = r->y0 + header + leg;
    r->hs = data_h * r->sub_h;
    *header_out = header;
    *leg_out = leg;
    *xt_out = xt;
    return PLOT_OK;
}

/* The y axis over [YLO, YHI] on r's data rows (the y labels depend on
 * those only): ticks at least two rows apart, but 3 allowed (-d, 0, d
 * need them). */
static void layout_y_axis(render *r, double ylo, double yhi)
{
    int data_h = r->data_h;
    int max_y = (data_h - 1) / 2 + 1;
    if (max_y < 3)
        max_y = 3;
    if (r->spec->auto_y) {
        /* of the tick counts allowed, the most ticks that leave at most a
         * sixth of the rows blank above the top tick; else the fewest
         * blank rows */
        int best = max_y, best_left = data_h, best_n = 0, fine = -1;
        int slack = (data_h - 1) / 6 > 1 ? (data_h - 1) / 6 : 1;
        for (int m = max_y; m >= 2; m--) {
            make_axis(&r->ay, ylo, yhi, 1, m);
            if (r->ay.n < 2)
                continue;
            int k = (data_h - 1) / (r->ay.n - 1);
            int left = k >= 1 ? (data_h - 1) - k * (r->ay.n - 1) : data_h;
            if (left <= slack && r->ay.n > best_n) {
                best_n = r->ay.n;
                fine = m;
            }
            if (left < best_left) {
                best_left = left;
                best = m;
            }
        }
        max_y = fine > 0 ? fine : best;
    }
    make_axis(&r->ay, ylo, yhi, r->spec->auto_y, max_y);
    if (r->spec->auto_y && r->ay.n >= 2) {
        /* ticks a whole number K of rows apart: each lands on its own row,
         * the rows between them evenly; the range runs to the top row */
        int k = (data_h - 1) / (r->ay.n - 1);
        if (k >= 1) {
            double step = (r->ay.tick[r->ay.n - 1] - r->ay.tick[0]) / (r->ay.n - 1);
            r->ay.hi = r->ay.lo + (double)(r->hs - 1) * step / ((double)k * r->sub_h);
        }
    }
}

/* The columns: the y labels' width (*LABEL_W), the data columns after
 * them, and the x axis over [XLO, XHI] with the most ticks whose labels
 * keep a blank cell between them.  PLOT_ERR_TOO_SMALL when the data would
 * get fewer than PLOT_MIN_DATA_W columns. */
static int layout_columns(render *r, double xlo, double xhi, int *label_w_out)
{
    int label_w = r->ay.label_w;
    if (r->spec->y_label_width > label_w)
        label_w = r->spec->y_label_width;
    if (label_w > r->w)
        label_w = r->w;
    r->data_x = r->x0 + label_w + 1;
    r->data_w = r->w - label_w - 1;
    if (r->data_w < PLOT_MIN_DATA_W) {
        draw_message(r, "too small");
        return PLOT_ERR_TOO_SMALL;
    }
    r->ws = r->data_w * r->sub_w;
    int m0 = r->data_w / 2 + 1;
    if (m0 > MAX_TICKS)
        m0 = MAX_TICKS;
    for (int m = m0; m >= 2; m--) {
        make_axis(&r->ax, xlo, xhi, r->spec->auto_x, m);
        int ok = r->ax.n > 0;
        for (int i = 1; i < r->ax.n && ok; i++)
            ok = col_of_x(r, r->ax.tick[i]) - col_of_x(r, r->ax.tick[i - 1]) >= r->ax.label_w + 1;
        if (ok)
            break;
    }
    if (r->ax.n == 0) /* lo < 0 < hi needs 3 ticks; labels may then be skipped */
        make_axis(&r->ax, xlo, xhi, r->spec->auto_x, 3);
    *label_w_out = label_w;
    return PLOT_OK;
}

/* Everything into the laid-out area, back to front: the header, the
 * legend, the axes and the x title, the reference line under the series,
 * the mark, the series, the reference line's label, the series' marks on
 * the x axis and the cursor on top.  PLOT_ERR_NOMEM when the series'
 * rasters cannot be had. */
static int draw_all(render *r, int header, int leg, int xt)
{
    const plot_spec *spec = r->spec;
    plot_grid *g = r->g;
    size_t ncells = (size_t)r->data_w * (size_t)r->data_h;
    int rc = PLOT_OK;
    r->bits = malloc(ncells);
    r->owner = malloc(ncells * sizeof *r->owner);
    r->mark = malloc((size_t)r->data_w * sizeof *r->mark);
    if (!r->bits || !r->owner || !r->mark) {
        rc = PLOT_ERR_NOMEM;
        goto cleanup;
    }
    if (header)
        draw_header(r);
    if (leg)
        legend_lines(r, 1, r->y0 + header, leg);
    draw_axes(r);
    if (xt) {
        int tw = text_cells(spec->x_title);
        int x = r->data_x + (r->data_w - tw) / 2;
        if (x < r->x0)
            x = r->x0;
        put_text(g, x, r->data_y + r->data_h + 1 + (spec->show_x_labels != 0), r->x0 + r->w - x, spec->x_title,
                 PLOT_ROLE_TITLE);
    }
    draw_ref_line(r, 0);
    if (spec->has_mark)
        draw_vline(r, spec->mark_x, r->braille ? "\xe2\x94\x8a" : ":", 1, PLOT_ROLE_MARK); /* ┊ */
    draw_series(r);
    draw_ref_line(r, 1);
    if (spec->axis_marks)
        for (size_t i = 0; i < r->ns; i++) {
            double mx = spec->axis_marks[i];
            double eps = (r->ax.hi - r->ax.lo) * 1e-9;
            if (isfinite(mx) && mx >= r->ax.lo - eps && mx <= r->ax.hi + eps)
                put_cell(g, col_of_x(r, mx), r->data_y + r->data_h, series_glyph(r, i), series_role(r, i));
        }
    if (spec->has_cursor)
        draw_vline(r, spec->cursor_x, r->braille ? "\xe2\x94\x83" : "|", 0, PLOT_ROLE_CURSOR); /* ┃ */
cleanup:
    free(r->bits);
    free(r->owner);
    free(r->mark);
    return rc;
}

int plot_render(plot_grid *g, int x0, int y0, int w, int h,
                const plot_spec *spec, const plot_series *series,
                size_t nseries, plot_glyphs mode, plot_layout *layout)
{
    int rc = check_args(g, x0, y0, w, h, spec, series, nseries, mode);
    if (rc != PLOT_OK)
        return rc;

    render r;
    memset(&r, 0, sizeof r);
    r.g = g;
    r.x0 = x0;
    r.y0 = y0;
    r.w = w;
    r.h = h;
    r.spec = spec;
    r.s = series;
    r.ns = nseries;
    r.gt = &GLYPHS[mode];
    r.braille = (mode == PLOT_GLYPHS_BRAILLE);
    r.sub_w = r.gt->sub_w;
    r.sub_h = r.gt->sub_h;
    clear_rect(g, x0, y0, w, h);

    double xlo, xhi, ylo, yhi;
    int header, leg, xt, label_w;
    if ((rc = data_range(&r, &xlo, &xhi, &ylo, &yhi)) != PLOT_OK)
        return rc;
    if (w < PLOT_MIN_W || h < PLOT_MIN_H) {
        draw_message(&r, "too small");
        return PLOT_ERR_TOO_SMALL;
    }
    if ((rc = layout_rows(&r, &header, &leg, &xt)) != PLOT_OK)
        return rc;
    layout_y_axis(&r, ylo, yhi);
    if ((rc = layout_columns(&r, xlo, xhi, &label_w)) != PLOT_OK || (rc = draw_all(&r, header, leg, xt)) != PLOT_OK)
        return rc;

    if (layout) {
        layout->data_x = r.data_x;
        layout->data_y = r.data_y;
        layout->data_w = r.data_w;
        layout->data_h = r.data_h;
        layout->axis_col = r.data_x - 1;
        layout->axis_row = r.data_y + r.data_h;
        layout->label_w = label_w;
        layout->sub_w = r.sub_w;
        layout->sub_h = r.sub_h;
        layout->x_min = r.ax.lo;
        layout->x_max = r.ax.hi;
        layout->y_min = r.ay.lo;
        layout->y_max = r.ay.hi;
        layout->nx_ticks = r.ax.n;
        layout->ny_ticks = r.ay.n;
    }
    return PLOT_OK;
}
