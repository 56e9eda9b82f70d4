/* SPDX-License-Identifier: MIT */
/* ui_tornado: the tornado view drawn into a plot grid (see
 * include/ui_tornado.h).  No curses here. */
#include "ui_tornado.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sheet.h"
#include "utf8.h"

/* Rows above the keys (heading, what, quantities, state, column heads) and
 * below them (legend, more). */
#define HEAD_ROWS 5
#define FOOT_ROWS 2

size_t ui_tornado_rows(const plot_grid *g)
{
    return g->height > HEAD_ROWS + FOOT_ROWS ? (size_t)(g->height - HEAD_ROWS - FOOT_ROWS) : 0;
}

/* Put the UTF-8 text S at (X, Y), one code point a cell, at most W cells;
 * returns the cells used. */
static int put(plot_grid *g, int x, int y, int w, const char *s, plot_role role)
{
    int used = 0;
    if (y < 0 || y >= g->height)
        return 0;
    while (*s && used < w && x + used < g->width) {
        unsigned char c = (unsigned char)*s;
        size_t n = c < 0x80 ? 1 : c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc0 ? 2 : 1;
        plot_cell *cell = &g->cells[y * g->width + x + used];
        size_t k = 0;
        for (; k < n && s[k]; k++)
            cell->glyph[k] = s[k];
        cell->glyph[k] = '\0';
        cell->role = role;
        s += k;
        used++;
    }
    return used;
}

/* S cut to W cells, ending in '~' when cut. */
static void put_cut(plot_grid *g, int x, int y, int w, const char *s, plot_role role)
{
    int cells = utf8_cells(s, strlen(s));
    if (cells <= w) {
        put(g, x, y, w, s, role);
        return;
    }
    put(g, x, y, w - 1, s, role);
    put(g, x + w - 1, y, 1, "~", role);
}

/* Right-aligned in W cells. */
static void put_right(plot_grid *g, int x, int y, int w, const char *s, plot_role role)
{
    int cells = utf8_cells(s, strlen(s));
    put(g, x + (cells < w ? w - cells : 0), y, w, s, role);
}

static void num(double v, char *buf, size_t len)
{
    sheet_format_number(v, 0, buf, len); /* the screen's 5 digits */
}

/* The quantity's unit as the screen writes it. */
static const char *unit_of(sens_qty q, int utf8)
{
    if (q == SENS_Q_LATCH_SPEED)
        return utf8 ? "\xc2\xb0/s" : "deg/s";
    return sens_qty_unit(q);
}

/* The column of V on a bar of W cells over LO .. HI. */
static int col_of(double v, double lo, double hi, int w)
{
    double f = hi > lo ? (v - lo) / (hi - lo) : 0.5;
    int c = (int)lround(f * (w - 1));
    return c < 0 ? 0 : c >= w ? w - 1 : c;
}

/* The glyphs of the view (UTF-8 or ASCII). */
typedef struct glyphs {
    const char *vline, *lowg, *highg, *ohm;
} glyphs;

/* The columns: name, the left end's value, the bar, the right end's value
 * (each beside its end of the bar: the glyph says which end of the key it
 * is), swing, elasticity; the bar over LO .. HI, the nominal Y0 at its
 * column N0. */
typedef struct layout {
    int name_w, val_w, sw_w, el_w, bar_w;
    int show_swing, show_el;
    int lx, bx, rx, sx, ex;
    double y0, lo, hi;
    int n0;
} layout;

/* No data yet, or a failed study: say so, nothing else. */
static void draw_invalid(const sheet_sens *t, const ui_tornado_state *st, const char *busy, plot_grid *g)
{
    char buf[1200];
    int w = g->width;
    put(g, 0, 0, w, "tornado: what moves the results most, one key at a time", PLOT_ROLE_TITLE);
    if (t->failed && st->current)
        snprintf(buf, sizeof buf, "the sensitivities failed: %s", t->error);
    else if (busy)
        snprintf(buf, sizeof buf, "computing the sensitivities: %s ...", busy);
    else if (t->stopped)
        snprintf(buf, sizeof buf, "stopped before the first key was done (T runs it again)");
    else
        snprintf(buf, sizeof buf, "not computed yet");
    put_cut(g, 0, 2, w, buf, PLOT_ROLE_MARK);
}

/* Rows 0 to 3: the quantity Q, its nominal value and the design's R_ext;
 * the keys; the quantities (the one shown in brackets); the state. */
static void draw_head(const sheet_sens *t, sens_qty q, const ui_tornado_state *st, const char *busy,
                      const glyphs *gl, plot_grid *g)
{
    const sens_result *r = &t->r;
    const char *unit = unit_of(q, st->utf8);
    char buf[1200], a[40], b[40];
    int w = g->width;
    num(r->nominal.y[q], a, sizeof a);
    num(t->r_ext, b, sizeof b);
    snprintf(buf, sizeof buf, "tornado of %s%s%s%s: nominal %s%s%s at R_ext %s %s; sorted by swing",
             sheet_sens_quantity_words(q), unit[0] ? " [" : "", unit, unit[0] ? "]" : "", a, unit[0] ? " " : "",
             unit, b, gl->ohm);
    put_cut(g, 0, 0, w, buf, PLOT_ROLE_TITLE);
    sheet_sens_describe(t, buf, sizeof buf);
    put_cut(g, 0, 1, w, buf, PLOT_ROLE_LEGEND);
    int x = put(g, 0, 2, w, "Tab: ", PLOT_ROLE_LEGEND);
    for (int k = 0; k < SENS_Q_COUNT; k++) {
        if (!r->reported[k])
            continue;
        snprintf(buf, sizeof buf, k == (int)q ? "[%s]" : " %s ", sheet_sens_quantity_words((sens_qty)k));
        if (x + utf8_cells(buf, strlen(buf)) > w)
            break;
        x += put(g, x, 2, w - x, buf, k == (int)q ? PLOT_ROLE_CURRENT : PLOT_ROLE_LEGEND);
    }
    size_t total = t->total > r->nkeys ? t->total : r->nkeys;
    buf[0] = '\0';
    if (!st->current && busy)
        snprintf(buf, sizeof buf, "recomputing for the change (%s): the bars are of the design before", busy);
    else if (!st->current)
        snprintf(buf, sizeof buf, "of the design before your last change (T recomputes)");
    else if (t->stopped)
        snprintf(buf, sizeof buf, "stopped after %zu of %zu keys: only those are shown (T runs it again)", r->nkeys,
                 total);
    else if (busy)
        snprintf(buf, sizeof buf, "computing: %s", busy);
    put_cut(g, 0, 3, w, buf, PLOT_ROLE_MARK);
}

/* The columns' widths and places for quantity Q of R on a grid W cells
 * wide: the bar takes what is left; the elasticity, then the swing give
 * way on a narrow screen. */
static void measure(const sens_result *r, sens_qty q, int w, layout *L)
{
    char a[40];
    L->name_w = 3;
    L->val_w = 5;
    L->sw_w = 5;
    L->el_w = 10;
    L->y0 = r->nominal.y[q];
    L->lo = L->hi = L->y0;
    for (size_t j = 0; j < r->nkeys; j++) {
        const sens_key *k = &r->k[j];
        char name[96];
        int n = (int)strlen(design_key_name(k->key, name));
        if (n > L->name_w)
            L->name_w = n;
        const double v[2] = { k->low.y[q], k->high.y[q] };
        for (int e = 0; e < 2; e++) {
            if (!isfinite(v[e]))
                continue;
            num(v[e], a, sizeof a);
            if ((int)strlen(a) > L->val_w)
                L->val_w = (int)strlen(a);
            L->lo = fmin(L->lo, v[e]);
            L->hi = fmax(L->hi, v[e]);
        }
        num(sens_swing(k, q), a, sizeof a);
        if ((int)strlen(a) > L->sw_w)
            L->sw_w = (int)strlen(a);
    }
    if (!isfinite(L->lo) || !isfinite(L->hi))
        L->lo = L->hi = 0.0;
    if (L->name_w > w / 3)
        L->name_w = w / 3;
    L->show_swing = L->show_el = 1;
    L->bar_w = w - L->name_w - 1 - L->val_w - 1 - 1 - L->val_w - 2 - L->sw_w - 2 - L->el_w;
    if (L->bar_w < 24) {
        L->show_el = 0;
        L->bar_w += 2 + L->el_w;
    }
    if (L->bar_w < 12) {
        L->show_swing = 0;
        L->bar_w += 2 + L->sw_w;
    }
    L->lx = L->name_w + 1;
    L->bx = L->lx + L->val_w + 1;
    L->rx = L->bx + L->bar_w + 1;
    L->sx = L->rx + L->val_w + 2;
    L->ex = L->sx + L->sw_w + 2;
    L->n0 = col_of(L->y0, L->lo, L->hi, L->bar_w);
}

/* A swing too small for a cell still shows on its side: the column C of
 * value V beside the nominal's. */
static int off_nominal(int c, double v, const layout *L)
{
    int n0 = L->n0;
    if (c == n0 && v != L->y0)
        c = v < L->y0 ? (n0 > 0 ? n0 - 1 : n0) : (n0 + 1 < L->bar_w ? n0 + 1 : n0);
    return c;
}

/* Key K's row at Y: its name, its bar (or the words where the outcome
 * changes or an end has no value), the end values, swing, elasticity. */
static void draw_key(const sens_key *k, sens_qty q, int y, const layout *L, const glyphs *gl, plot_grid *g)
{
    char name[96], why[128], buf[1200], a[40], b[40];
    int bx = L->bx, n0 = L->n0;
    put_cut(g, 0, y, L->name_w, design_key_name(k->key, name), PLOT_ROLE_LEGEND);
    double vl = k->low.y[q], vh = k->high.y[q];
    if (L->show_el) {
        num(k->elasticity[q], a, sizeof a);
        put_right(g, L->ex, y, L->el_w, a, PLOT_ROLE_TICK_LABEL);
    }
    if (sens_qty_at_latch(q) && sens_outcome_changes(k, why, sizeof why)) {
        /* no bar, no swing: the words, over the bar's and the end
           values' columns */
        snprintf(buf, sizeof buf, "the outcome changes: %s", why);
        put_cut(g, L->lx, y, (L->show_el ? L->ex : g->width) - 1 - L->lx, buf, PLOT_ROLE_REFLINE);
        return;
    }
    if (!isfinite(vl) || !isfinite(vh)) {
        num(vl, a, sizeof a);
        num(vh, b, sizeof b);
        put_right(g, L->lx, y, L->val_w, a, PLOT_ROLE_TICK_LABEL);
        put(g, L->rx, y, L->val_w, b, PLOT_ROLE_TICK_LABEL);
        put_cut(g, bx, y, L->bar_w, "no value at one end", PLOT_ROLE_REFLINE);
        return;
    }
    int cl = off_nominal(col_of(vl, L->lo, L->hi, L->bar_w), vl, L);
    int ch = off_nominal(col_of(vh, L->lo, L->hi, L->bar_w), vh, L);
    for (int c = cl < n0 ? cl : n0 + 1; c <= (cl < n0 ? n0 - 1 : cl); c++)
        put(g, bx + c, y, 1, gl->lowg, PLOT_ROLE_SERIES0);
    for (int c = ch < n0 ? ch : n0 + 1; c <= (ch < n0 ? n0 - 1 : ch); c++)
        put(g, bx + c, y, 1, gl->highg, PLOT_ROLE_CURRENT);
    put(g, bx + n0, y, 1, gl->vline, PLOT_ROLE_AXIS);
    /* each end's value beside its end of the bar */
    int low_left = vl < vh || (vl == vh && cl <= ch);
    int left = low_left ? cl : ch, right = low_left ? ch : cl;
    if (left > n0)
        left = n0;
    if (right < n0)
        right = n0;
    num(low_left ? vl : vh, a, sizeof a);
    num(low_left ? vh : vl, b, sizeof b);
    put_right(g, bx + left - 1 - L->val_w, y, L->val_w, a, PLOT_ROLE_TICK_LABEL);
    put(g, bx + right + 2, y, L->val_w, b, PLOT_ROLE_TICK_LABEL);
    if (L->show_swing) {
        num(sens_swing(k, q), a, sizeof a);
        put_right(g, L->sx, y, L->sw_w, a, PLOT_ROLE_TICK_LABEL);
    }
}

/* The legend, and what is above or below the keys shown (TOP, ROWS). */
static void draw_foot(const sens_result *r, sens_qty q, const ui_tornado_state *st, const glyphs *gl, size_t top,
                      size_t rows, plot_grid *g)
{
    char buf[1200], a[40];
    int w = g->width, h = g->height;
    const char *unit = unit_of(q, st->utf8);
    num(r->nominal.y[q], a, sizeof a);
    snprintf(buf, sizeof buf, "%s the key at its low end  %s at its high end  %s nominal %s%s%s", gl->lowg,
             gl->highg, gl->vline, a, unit[0] ? " " : "", unit);
    put_cut(g, 0, h - 2, w, buf, PLOT_ROLE_LEGEND);
    if (r->nkeys == 0)
        put_cut(g, 0, HEAD_ROWS, w, "no key could be moved", PLOT_ROLE_REFLINE);
    if (top + rows < r->nkeys) {
        snprintf(buf, sizeof buf, "%zu more key%s below, smaller swings (Down/PgDn scroll)", r->nkeys - top - rows,
                 r->nkeys - top - rows == 1 ? "" : "s");
        put_cut(g, 0, h - 1, w, buf, PLOT_ROLE_MARK);
    } else if (top > 0) {
        snprintf(buf, sizeof buf, "%zu larger swing%s above (Up/PgUp scroll)", top, top == 1 ? "" : "s");
        put_cut(g, 0, h - 1, w, buf, PLOT_ROLE_MARK);
    }
}

int ui_tornado_render(const sheet_sens *t, sens_qty q, const ui_tornado_state *st, plot_grid *g)
{
    const sens_result *r = &t->r;
    glyphs gl = { st->utf8 ? "\xe2\x94\x82" : "|", st->utf8 ? "\xe2\x96\x91" : "=",
                  st->utf8 ? "\xe2\x96\x88" : "#", st->utf8 ? "\xce\xa9" : "ohm" };
    int w = g->width, h = g->height;
    plot_grid_clear(g);
    if (w < 40 || h < HEAD_ROWS + FOOT_ROWS + 1) {
        put(g, 0, 0, w, "too small for the tornado", PLOT_ROLE_TITLE);
        return PLOT_ERR_TOO_SMALL;
    }
    const char *busy = st->busy && st->busy[0] ? st->busy : NULL;
    if (!t->valid) {
        draw_invalid(t, st, busy, g);
        return PLOT_OK;
    }
    q = sheet_sens_quantity(r, q);
    draw_head(t, q, st, busy, &gl, g);
    size_t idx[SENS_KEYS_MAX];
    sens_order(r, q, idx);
    layout L;
    measure(r, q, w, &L);
    put(g, 0, 4, L.name_w, "key", PLOT_ROLE_LEGEND);
    put(g, L.bx + L.n0, 4, 1, gl.vline, PLOT_ROLE_AXIS);
    if (L.show_swing)
        put_right(g, L.sx, 4, L.sw_w, "swing", PLOT_ROLE_LEGEND);
    if (L.show_el)
        put_right(g, L.ex, 4, L.el_w, "elasticity", PLOT_ROLE_LEGEND);
    size_t rows = ui_tornado_rows(g), top = st->top;
    if (top + rows > r->nkeys)
        top = r->nkeys > rows ? r->nkeys - rows : 0;
    for (size_t j = top; j < r->nkeys && j < top + rows; j++)
        draw_key(&r->k[idx[j]], q, HEAD_ROWS + (int)(j - top), &L, &gl, g);
    draw_foot(r, q, st, &gl, top, rows, g);
    return PLOT_OK;
}
