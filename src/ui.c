/* SPDX-License-Identifier: MIT */
/* ui: the terminal: setup and restore, signals, colours as roles, and
 * drawing of the sheet, the plots, the summary and status lines.  The main
 * loop is the only place that draws. */
#include "ui.h"

#include <curses.h>
#include <errno.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <term.h>
#include <time.h>
#include <unistd.h>

#include "margin.h"
#include "plot.h"
#include "selreport.h"
#include "textwrap.h"
#include "utf8.h"
#include "ui_job.h"
#include "ui_keys.h"
#include "ui_sweep.h"
#include "ui_tornado.h"
#include "units.h"
#include "design_read.h"
#include "design_write.h"

#define MIN_W 60
#define MIN_H 16

/* ---- colours are roles, mapped by a scheme ---------------------------- */

enum color_role {
    CR_NORMAL, CR_TITLE, CR_HEADING, CR_CURSOR, CR_DERIVED, CR_RESULT, CR_WARNING,
    CR_ERROR, CR_AXIS, CR_TICK, CR_REFLINE, CR_LEGEND, CR_CURRENT, CR_MARK, CR_PCURSOR, CR_PASS, CR_FAIL, CR_SUMMARY,
    CR_STALE, /* the results of the design before, while it runs again */
    CR_SERIES0,
    CR_COUNT = CR_SERIES0 + PLOT_FAMILY_GLYPHS
};

typedef struct scheme_entry {
    short fg, bg;   /* curses colours (-1: terminal default)        */
    attr_t attr;    /* attributes added to the pair                  */
} scheme_entry;

/* [0]: colour terminals; [1]: monochrome (NO_COLOR, or no colours) */
static const scheme_entry schemes[2][CR_COUNT] = {
    {
        [CR_NORMAL] = { -1, -1, A_NORMAL },
        [CR_TITLE] = { COLOR_BLACK, COLOR_CYAN, A_NORMAL },
        [CR_HEADING] = { COLOR_CYAN, -1, A_BOLD },
        [CR_CURSOR] = { COLOR_BLACK, COLOR_YELLOW, A_NORMAL },
        [CR_DERIVED] = { COLOR_BLUE, -1, A_NORMAL },
        [CR_RESULT] = { COLOR_GREEN, -1, A_BOLD },
        [CR_WARNING] = { COLOR_YELLOW, -1, A_BOLD },
        [CR_ERROR] = { COLOR_RED, -1, A_BOLD },
        [CR_AXIS] = { -1, -1, A_DIM },
        [CR_TICK] = { -1, -1, A_NORMAL },
        [CR_REFLINE] = { COLOR_RED, -1, A_NORMAL },
        [CR_LEGEND] = { -1, -1, A_NORMAL },
        [CR_CURRENT] = { COLOR_YELLOW, -1, A_BOLD },
        [CR_MARK] = { COLOR_YELLOW, -1, A_NORMAL },
        [CR_PCURSOR] = { COLOR_WHITE, -1, A_BOLD },
        [CR_PASS] = { COLOR_GREEN, -1, A_NORMAL },
        [CR_FAIL] = { COLOR_RED, -1, A_BOLD },
        [CR_SUMMARY] = { -1, -1, A_BOLD },
        [CR_STALE] = { COLOR_WHITE, -1, A_DIM },
        [CR_SERIES0 + 0] = { COLOR_CYAN, -1, A_NORMAL },
        [CR_SERIES0 + 1] = { COLOR_MAGENTA, -1, A_NORMAL },
        [CR_SERIES0 + 2] = { COLOR_GREEN, -1, A_NORMAL },
        [CR_SERIES0 + 3] = { COLOR_BLUE, -1, A_NORMAL },
        [CR_SERIES0 + 4] = { COLOR_RED, -1, A_NORMAL },
        [CR_SERIES0 + 5] = { COLOR_WHITE, -1, A_NORMAL },
        [CR_SERIES0 + 6] = { COLOR_CYAN, -1, A_DIM },
        [CR_SERIES0 + 7] = { COLOR_MAGENTA, -1, A_DIM },
    },
    {
        [CR_NORMAL] = { -1, -1, A_NORMAL },
        [CR_TITLE] = { -1, -1, A_REVERSE },
        [CR_HEADING] = { -1, -1, A_BOLD },
        [CR_CURSOR] = { -1, -1, A_REVERSE },
        [CR_DERIVED] = { -1, -1, A_DIM },
        [CR_RESULT] = { -1, -1, A_BOLD },
        [CR_WARNING] = { -1, -1, A_BOLD },
        [CR_ERROR] = { -1, -1, A_BOLD | A_UNDERLINE },
        [CR_AXIS] = { -1, -1, A_NORMAL },
        [CR_TICK] = { -1, -1, A_NORMAL },
        [CR_REFLINE] = { -1, -1, A_NORMAL },
        [CR_LEGEND] = { -1, -1, A_NORMAL },
        [CR_CURRENT] = { -1, -1, A_BOLD },
        [CR_MARK] = { -1, -1, A_NORMAL },
        [CR_PCURSOR] = { -1, -1, A_BOLD },
        [CR_PASS] = { -1, -1, A_NORMAL },
        [CR_FAIL] = { -1, -1, A_BOLD },
        [CR_SUMMARY] = { -1, -1, A_BOLD },
        [CR_STALE] = { -1, -1, A_DIM }, /* the words say it too */
        [CR_SERIES0 + 0] = { -1, -1, A_NORMAL }, [CR_SERIES0 + 1] = { -1, -1, A_NORMAL },
        [CR_SERIES0 + 2] = { -1, -1, A_NORMAL }, [CR_SERIES0 + 3] = { -1, -1, A_NORMAL },
        [CR_SERIES0 + 4] = { -1, -1, A_NORMAL }, [CR_SERIES0 + 5] = { -1, -1, A_NORMAL },
        [CR_SERIES0 + 6] = { -1, -1, A_NORMAL }, [CR_SERIES0 + 7] = { -1, -1, A_NORMAL },
    },
};

static int g_color; /* 1: colour scheme with pairs initialised */

static attr_t role_attr(enum color_role r)
{
    const scheme_entry *s = &schemes[g_color ? 0 : 1][r];
    return s->attr | (g_color ? COLOR_PAIR(r + 1) : 0);
}

static void init_colors(void)
{
    g_color = 0;
    if (getenv("NO_COLOR") && getenv("NO_COLOR")[0])
        return;
    if (!has_colors() || start_color() == ERR)
        return;
    use_default_colors();
    if (COLOR_PAIRS < CR_COUNT + 1)
        return;
    for (int r = 0; r < CR_COUNT; r++)
        init_pair((short)(r + 1), schemes[0][r].fg, schemes[0][r].bg);
    g_color = 1;
}

static enum color_role plot_color(plot_role r)
{
    switch (r) {
    case PLOT_ROLE_AXIS: return CR_AXIS;
    case PLOT_ROLE_TICK_LABEL: return CR_TICK;
    case PLOT_ROLE_TITLE: return CR_HEADING;
    case PLOT_ROLE_REFLINE: return CR_REFLINE;
    case PLOT_ROLE_LEGEND: return CR_LEGEND;
    case PLOT_ROLE_CURRENT: return CR_CURRENT;
    case PLOT_ROLE_MARK: return CR_MARK;
    case PLOT_ROLE_CURSOR: return CR_PCURSOR;
    default:
        if (r >= PLOT_ROLE_SERIES0 && r <= PLOT_ROLE_SERIES_LAST)
            return (enum color_role)(CR_SERIES0 + (r - PLOT_ROLE_SERIES0));
        return CR_NORMAL;
    }
}

static void num(char *buf, size_t len, double v);

/* ---- glyphs: an ASCII and a UTF-8 row ---------------------------------- */

typedef struct ui_glyphs {
    const char *ohm, *deg, *deg_s, *modified, *sep, *warn;
    const char *pass, *fail;   /* a requirement's state, for NO_COLOR too */
} ui_glyphs;

static const ui_glyphs glyph_rows[2] = {
    { "ohm", "deg", "deg/s", "[modified]", " | ", "!", "+", "x" },
    { "\xce\xa9", "\xc2\xb0", "\xc2\xb0/s", "\xe2\x97\x8f modified", " \xe2\x94\x82 ", "\xe2\x9a\xa0",
      "\xe2\x9c\x93", "\xe2\x9c\x97" },
};

static const ui_glyphs *G(const ui_app *app)
{
    return &glyph_rows[app->utf8 ? 1 : 0];
}

/* The words beside what is still of the design before while it runs again
 * (the results heading, the plot's title, the r table, the info line):
 * drawn in CR_STALE, they say it without colour too. */
#define STALE_TAG "previous design, rerunning"

/* Whether the results shown are of the design before: its change runs on
 * the worker and they have not been adopted yet (none yet: nothing). */
static int stale(const ui_app *app)
{
    return app->sh.runs_pending && app->sh.ncases > 0;
}

/* ---- signals: flags only; the loop acts on them ------------------------ */

static volatile sig_atomic_t g_signal;

static void on_signal(int sig)
{
    g_signal = sig;
}

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: getch returns so the loop sees it */
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGHUP, &sa, NULL);
    sigaction(SIGQUIT, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
}

/* The terminal has gone with no signal reaching us (a pane or connection
 * closed while the hangup went elsewhere, a read that fails at once): the
 * terminal says POLLHUP, or getch returns ERR at once instead of after its
 * timeout, time after time.  Then the loop leaves as on SIGHUP instead of
 * spinning on a dead terminal.  FAST counts the ERRs in a row that came
 * back in under a millisecond. */
static int terminal_gone(double waited_s, int *fast)
{
    struct pollfd pf = { STDIN_FILENO, POLLIN, 0 };
    if (poll(&pf, 1, 0) > 0 && (pf.revents & (POLLHUP | POLLERR | POLLNVAL)))
        return 1;
    *fast = waited_s < 1e-3 ? *fast + 1 : 0;
    return *fast >= 200;
}

static double mono_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- drawing -------------------------------------------------------------- */

/* Cells taken by the first N bytes of UTF-8 text S (a wide character 2, a
 * combining mark 0: utf8.h). */
static int cells(const char *s, size_t n)
{
    return utf8_cells(s, n);
}

/* S in at most W cells from (Y, X): cut between characters, never inside
 * one (nor a wide character in half); returns the cells drawn. */
static int put_clipped(int y, int x, int w, const char *s)
{
    int used;
    size_t n = utf8_fit(s, (size_t)-1, w < 0 ? 0 : w, &used);
    mvaddnstr(y, x, s, (int)n);
    return used;
}

/* A label S in at most W cells from (Y, X), as put_clipped, but a label
 * that does not fit ends in '~' (so that two cut names never read alike);
 * returns the cells drawn. */
static int put_cut(int y, int x, int w, const char *s)
{
    size_t len = strlen(s);
    if (w < 1 || utf8_cells(s, len) <= w)
        return put_clipped(y, x, w, s);
    int used;
    size_t n = utf8_fit(s, len, w - 1, &used);
    mvaddnstr(y, x, s, (int)n);
    mvaddstr(y, x + used, "~");
    return used + 1;
}

/* Draw the line editor's text in W cells at (Y, X), scrolled so that the
 * cursor shows; returns the cursor's column. */
static int put_line(const ui_line *l, int y, int x, int w)
{
    size_t start = 0;
    while (start < l->pos && cells(l->buf + start, l->pos - start) >= w) {
        start++;
        while (start < l->pos && ((unsigned char)l->buf[start] & 0xC0) == 0x80)
            start++;
    }
    mvhline(y, x, ' ', w);
    put_clipped(y, x, w, l->buf + start);
    return x + cells(l->buf + start, l->pos - start);
}

static void draw_title(ui_app *app, int w)
{
    char left[UTF8_ESCAPED_MAX(sizeof app->sh.path) + 64], right[64], shown[UTF8_ESCAPED_MAX(sizeof app->sh.path)];
    char from[sizeof app->origin + 32];
    snprintf(from, sizeof from, "(new design: %s)", app->origin);
    const char *name = app->sh.path[0] ? utf8_escape(app->sh.path, shown, sizeof shown)
                     : app->origin[0] ? utf8_escape(from, shown, sizeof shown) : "(new design)";
    snprintf(left, sizeof left, " deploysim  %s%s%s", name, app->sh.modified ? "  " : "",
             app->sh.modified ? G(app)->modified : "");
    snprintf(right, sizeof right, "? help  q quit ");
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    put_clipped(0, 0, w, left);
    int rl = (int)strlen(right);
    if (cells(left, strlen(left)) + rl + 2 < w)
        mvaddstr(0, w - rl, right);
    attrset(A_NORMAL);
}

/* Draw TEXT wrapped at word boundaries into rows Y0.. of W cells from
 * column X (the first line after PREFIX, the others indented to match);
 * at most MAXROWS rows.  Returns the rows used. */
static int put_wrapped(int y0, int x, int w, int maxrows, const char *prefix, const char *text)
{
    int pw = textwrap_cells(prefix, strlen(prefix));
    int rows = 0;
    size_t off = 0, next;
    if (w - pw < 4)
        pw = 0;
    while (rows < maxrows && text[off]) {
        size_t n = textwrap_line(text + off, w - pw, &next);
        if (rows == 0 && pw)
            mvaddstr(y0, x, prefix);
        mvaddnstr(y0 + rows, x + pw, text + off, (int)n);
        rows++;
        if (!next)
            break;
        off += next;
    }
    return rows;
}

static int wrapped_rows(int w, const char *prefix, const char *text)
{
    int pw = textwrap_cells(prefix, strlen(prefix));
    if (w - pw < 4)
        pw = 0;
    return textwrap_count(text, w - pw);
}

/* The sheet's width for a terminal W wide: room for labels, values and
 * units, and more for long text values on a wide terminal. */
static int sheet_width(const ui_app *app, int w)
{
    int label_w = 0;
    for (size_t r = 0; r < app->sh.nrows; r++) {
        char label[96];
        sheet_row_text(&app->sh, &app->sh.rows[r], label, sizeof label, NULL, 0, NULL, 0);
        int l = cells(label, strlen(label));
        if (app->sh.rows[r].kind != ROW_GROUP && l > label_w)
            label_w = l;
    }
    int full = 2 + label_w + 1 + 11 + 1 + 9;
    int sw = w < 100 ? w * 57 / 100 : w * 40 / 100;
    if (w >= 100 && sw < full)
        sw = full;
    if (sw > full + 40)
        sw = full + 40;
    if (sw < 30)
        sw = 30;
    return sw;
}

static void draw_sheet(ui_app *app, int y0, int h, int w)
{
    sheet *s = &app->sh;
    int unit_w = 9, label_w = 0;
    for (size_t r = 0; r < s->nrows; r++) {
        char label[96];
        sheet_row_text(s, &s->rows[r], label, sizeof label, NULL, 0, NULL, 0);
        if (s->rows[r].kind != ROW_GROUP && cells(label, strlen(label)) > label_w)
            label_w = cells(label, strlen(label));
    }
    if (label_w > w - 2 - 8 - 1 - unit_w - 1)
        label_w = w - 2 - 8 - 1 - unit_w - 1;
    if (label_w < 8) label_w = 8;
    int vx = 2 + label_w + 1;
    int value_w = w - vx - 1 - unit_w;
    if (value_w > 14) { /* numbers need no more: give it to text values */
        value_w = 14;
    }
    /* the lines below the rows: the warnings, wrapped in full */
    int wlines = 0;
    for (size_t k = 0; k < s->warnings.n; k++)
        wlines += wrapped_rows(w, "! ", s->warnings.msg[k]);
    size_t total = s->nrows + (size_t)wlines;
    /* keep the cursor visible, with a heading above it when possible */
    if (s->cursor < app->top + 1)
        app->top = s->cursor > 0 ? s->cursor - 1 : 0;
    if (s->cursor >= app->top + (size_t)h)
        app->top = s->cursor - (size_t)h + 1;
    /* on the last row, show everything below it (the warnings), as far as
     * the cursor stays on screen */
    if (s->cursor == s->nrows - 1) {
        size_t want = total > (size_t)h ? total - (size_t)h : 0;
        if (want > s->cursor) want = s->cursor;
        if (want > app->top) app->top = want;
    }
    int cursor_y = -1, cursor_x = 0;
    int row_y = y0;
    const int is_stale = stale(app); /* the results, the verdicts: of the design before */
    for (size_t r = app->top; r < s->nrows && row_y < y0 + h; r++, row_y++) {
        const sheet_row *row = &s->rows[r];
        char label[96], value[160], unit[32];
        sheet_row_text(s, row, label, sizeof label, NULL, 0, unit, sizeof unit);
        if (row->kind == ROW_GROUP) {
            attrset(role_attr(CR_HEADING));
            int lw = put_cut(row_y, 0, w, label);
            if (is_stale && r + 1 < s->nrows && s->rows[r + 1].kind == ROW_RESULT && lw + 2 < w) {
                attrset(role_attr(CR_STALE));
                put_cut(row_y, lw + 1, w - lw - 1, "(" STALE_TAG ")");
            }
            attrset(A_NORMAL);
            continue;
        }
        int is_text = row->kind == ROW_SETTING && settings_table[row->id].type != SET_REAL &&
                      settings_table[row->id].type != SET_COUNT;
        if (row->kind == ROW_RESULT && row->id == RES_OUTCOME)
            is_text = 1;
        if (row->kind == ROW_DERIVED && row->id == DER_MODEL)
            is_text = 1;
        sheet_row_value_fit(s, row, is_text ? w - vx : value_w, value, sizeof value);
        /* formulas, and values derived from datasheet figures, look alike:
         * '=' in the margin (also without colour); '!' a warning's row */
        int derived = row->kind == ROW_DERIVED ||
                      (row->kind == ROW_SETTING && design_derivation(&s->d, (settings_id)row->id, NULL, 0));
        enum color_role cr = derived ? CR_DERIVED : row->kind == ROW_RESULT ? CR_RESULT : CR_NORMAL;
        const run_req *req = row->kind == ROW_REQUIREMENT ? sheet_requirement(s, row) : NULL;
        /* a verdict: a requirement's, or a worst case's / Monte Carlo's */
        enum sheet_verdict verdict = req ? (req->pass ? VERDICT_PASS : VERDICT_FAIL)
                                   : row->kind == ROW_TOLERANCE ? sheet_tol_row_verdict(sheet_tol_shown(s), row->id)
                                                                : VERDICT_NONE;
        if (is_stale && row->kind == ROW_REQUIREMENT)
            verdict = VERDICT_NONE; /* the limit is this design's; a verdict would be the one before's */
        if (verdict != VERDICT_NONE)
            cr = verdict == VERDICT_PASS ? CR_PASS : CR_FAIL; /* ELSEWHERE too */
        if (is_stale && row->kind == ROW_RESULT)
            cr = CR_STALE;
        int is_cursor = (r == s->cursor);
        attrset(role_attr(is_cursor ? CR_CURSOR : cr));
        mvhline(row_y, 0, ' ', w);
        put_cut(row_y, 2, label_w, label);
        if (is_cursor && app->mode == MODE_EDIT) {
            cursor_y = row_y;
            cursor_x = put_line(&app->line, row_y, vx, w - vx);
        } else if (is_text) {
            put_clipped(row_y, vx, w - vx, value);
        } else {
            /* right-aligned; a number too wide even with one digit runs
             * left into the label's space rather than lose its exponent */
            int vl = cells(value, strlen(value));
            int x = vx + value_w - vl;
            if (x < 2) x = 2;
            put_clipped(row_y, x, vl, value);
            put_clipped(row_y, vx + value_w + 1, unit_w, unit);
        }
        if (s->warned[r]) {
            attrset(role_attr(CR_WARNING));
            mvaddstr(row_y, 0, G(app)->warn);
        } else if (verdict != VERDICT_NONE) { /* the glyph says it without colour */
            attrset(role_attr(is_cursor ? CR_CURSOR : cr));
            mvaddstr(row_y, 0, verdict == VERDICT_PASS ? G(app)->pass
                               : verdict == VERDICT_ELSEWHERE ? G(app)->warn : G(app)->fail);
        } else if (derived) {
            mvaddstr(row_y, 0, "=");
        }
        attrset(A_NORMAL);
    }
    /* the warnings stay visible under the results, in full */
    size_t skip = app->top > s->nrows ? app->top - s->nrows : 0;
    for (size_t k = 0; k < s->warnings.n && row_y < y0 + h; k++) {
        attrset(role_attr(CR_WARNING));
        char prefix[8];
        snprintf(prefix, sizeof prefix, "%s ", G(app)->warn);
        int need = wrapped_rows(w, "! ", s->warnings.msg[k]);
        if (skip >= (size_t)need) {
            skip -= (size_t)need;
            continue;
        }
        row_y += put_wrapped(row_y, 0, w, y0 + h - row_y, prefix, s->warnings.msg[k]);
        attrset(A_NORMAL);
    }
    attrset(A_NORMAL);
    /* say when there is more above or below: in the blank column between
     * the sheet and the plots, over no label, value or unit */
    attrset(role_attr(CR_HEADING));
    if (app->top > 0)
        mvaddstr(y0, w, app->utf8 ? "\xe2\x96\xb2" : "^");
    if (app->top + (size_t)h < total)
        mvaddstr(y0 + h - 1, w, app->utf8 ? "\xe2\x96\xbc" : "v");
    attrset(A_NORMAL);
    if (cursor_y >= 0) {
        move(cursor_y, cursor_x);
        curs_set(1);
    }
}

/* Copy a plot grid to the screen at (y0, x0); STALE: all of it in
 * CR_STALE (the runs of the design before). */
static void blit(const plot_grid *g, int y0, int x0, int is_stale)
{
    for (int y = 0; y < g->height; y++) {
        for (int x = 0; x < g->width; x++) {
            const plot_cell *c = plot_grid_cell(g, x, y);
            if (c->role == PLOT_ROLE_EMPTY && c->glyph[0] == ' ')
                continue;
            attrset(role_attr(is_stale ? CR_STALE : plot_color(c->role)));
            mvaddstr(y0 + y, x0 + x, c->glyph);
        }
    }
    attrset(A_NORMAL);
}

typedef enum { PLOT_THETA, PLOT_OMEGA, PLOT_CURRENT } plot_kind;

/* The time axis the plots show: 0 .. shortly after the last run ends (the
 * current design's only when zoomed). */
static double plot_t_end(const ui_app *app)
{
    return sheet_time_axis_end(&app->sh, app->zoom ? 1 : app->sh.ncases);
}

/* Zoomed on a design with a compliant latch (issue 18): the impact's own
 * window, a quarter contact period before the first contact to 25 periods
 * after it (or the run's end); 0 otherwise. */
static int impact_window(const ui_app *app, double *t0, double *t1)
{
    const sheet *s = &app->sh;
    model_params p;
    diag e = { "" };
    if (!app->zoom || s->ncases == 0 || s->cases[0].status != DS_OK || !s->cases[0].result.latch_compliant
        || !s->cases[0].result.deployed
        || model_params_from_design(&s->d, s->cases[0].r_ext, MODEL_AUTO, &p, &e) != DS_OK)
        return 0;
    const model_result *r = &s->cases[0].result;
    double T = model_latch_period(&p);
    *t0 = r->deploy_time - 0.25 * T;
    *t1 = fmin(r->final_time, r->deploy_time + 25 * T);
    return *t1 > *t0;
}

/* The current design's state at time T, interpolated in its trace. */
static int trace_at(const run_trace *tr, double t, double *th, double *om, double *cur)
{
    if (tr->n == 0)
        return 0;
    size_t i = 0;
    while (i + 1 < tr->n && tr->t[i + 1] < t)
        i++;
    if (i + 1 >= tr->n || t <= tr->t[0]) {
        size_t j = t <= tr->t[0] ? 0 : tr->n - 1;
        *th = tr->theta[j], *om = tr->omega[j], *cur = tr->current[j];
        return t <= tr->t[tr->n - 1] + 1e-12;
    }
    double f = (t - tr->t[i]) / (tr->t[i + 1] - tr->t[i]);
    *th = tr->theta[i] + f * (tr->theta[i + 1] - tr->theta[i]);
    *om = tr->omega[i] + f * (tr->omega[i + 1] - tr->omega[i]);
    *cur = tr->current[i] + f * (tr->current[i + 1] - tr->current[i]);
    return 1;
}

static void draw_plots(ui_app *app, int y0, int x0, int h, int w)
{
    sheet *s = &app->sh;
    if (s->sweep.enabled) {
        plot_grid sg = { 0, 0, NULL };
        char busy[64];
        ui_sweep_progress(app, busy, sizeof busy);
        if (plot_grid_init(&sg, w, h) == PLOT_OK &&
            ui_sweep_render(&app->sh, app->utf8, app->braille, busy, &sg) == PLOT_OK)
            blit(&sg, y0, x0, 0);
        plot_grid_free(&sg);
        return;
    }
    size_t n = s->ncases;
    int nplots = app->show_current ? 3 : 2;
    plot_grid g = { 0, 0, NULL };
    plot_series series[3][1 + SHEET_MAX_FAMILY];
    double *ybuf[3][1 + SHEET_MAX_FAMILY] = { { 0 } };
    char labels[1 + SHEET_MAX_FAMILY][48];
    int slots[1 + SHEET_MAX_FAMILY];
    double marks[1 + SHEET_MAX_FAMILY];
    double t_end = plot_t_end(app), t_start = 0.0;
    int impact = impact_window(app, &t_start, &t_end);
    if (w < PLOT_MIN_W || h < PLOT_MIN_H * nplots)
        nplots = 2;
    if (plot_grid_init(&g, w, h) != PLOT_OK)
        return;
    /* each plot's series, in display units, once for both passes; up to
     * the end of the time axis (so that the y range fits what is shown) */
    for (size_t k = 0; k < n; k++) {
        char r[32];
        sheet_format_number(s->cases[k].r_ext, 0, r, sizeof r);
        if (s->family_cases)
            snprintf(labels[k], sizeof labels[k], "%s", s->case_label[k]);
        else
            snprintf(labels[k], sizeof labels[k], "%s %s", r, G(app)->ohm);
        slots[k] = s->case_slot[k];
        const run_case *c = &s->cases[k];
        marks[k] = c->status == DS_OK && c->result.deployed ? c->result.deploy_time : NAN;
    }
    for (int pk = 0; pk < nplots; pk++) {
        for (size_t k = 0; k < n; k++) {
            const run_case *c = &s->cases[k];
            size_t m = c->status == DS_OK ? c->trace.n : 0;
            size_t shown = 0, first = 0;
            while (impact && first + 1 < m && c->trace.t[first + 1] < t_start)
                first++; /* the impact's window: from its start */
            while (shown < m && c->trace.t[shown] <= t_end)
                shown++;
            if (shown < m)
                shown++; /* one more: the line runs to the edge */
            m = shown > first ? shown - first : 0;
            const double *src = pk == PLOT_THETA ? c->trace.theta
                              : pk == PLOT_OMEGA ? c->trace.omega : c->trace.current;
            double scale = pk == PLOT_CURRENT ? 1.0 : 1.0 / UNITS_DEG;
            if (m > 0 && (ybuf[pk][k] = malloc(m * sizeof(double))) == NULL)
                m = 0;
            for (size_t i = 0; i < m; i++)
                ybuf[pk][k][i] = src[first + i] * scale;
            series[pk][k] = (plot_series){ m ? c->trace.t + first : NULL, ybuf[pk][k], m, labels[k], k == 0 };
        }
    }
    const model_result *r0 = &s->cases[0].result;
    int latched = n > 0 && s->cases[0].status == DS_OK && r0->deployed;
    /* render twice: the second pass aligns the stacked plots' data areas */
    int label_w = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int pk = 0; pk < nplots; pk++) {
            int py = pk * h / nplots, ph = (pk + 1) * h / nplots - py;
            plot_spec sp = plot_spec_default();
            char yt[96], ref[48];
            if (pk == PLOT_THETA) {
                snprintf(yt, sizeof yt, "theta [%s]%s%s", G(app)->deg,
                         impact ? "  (the impact: z)" : app->zoom ? "  (zoom: z)" : "",
                         stale(app) ? "  (" STALE_TAG ")" : "");
                sp.has_ref = 1;
                sp.ref_y = design_get(&s->d, S_DEPLOY_LATCH) / UNITS_DEG;
                char lv[32];
                num(lv, sizeof lv, sp.ref_y);
                snprintf(ref, sizeof ref, "latch %s%s", lv, G(app)->deg);
                sp.ref_label = ref;
                sp.legend = 1;
            } else if (pk == PLOT_OMEGA) {
                snprintf(yt, sizeof yt, "omega [%s]", G(app)->deg_s);
                sp.legend = 0;
            } else {
                snprintf(yt, sizeof yt, "current [A]");
                sp.legend = 0;
            }
            sp.auto_x = 0;
            sp.x_min = t_start;
            sp.x_max = t_end;
            sp.slots = slots;
            sp.has_mark = latched;
            sp.mark_x = latched ? r0->deploy_time : 0.0;
            sp.axis_marks = marks;
            sp.y_from_current = app->zoom; /* zoomed: the current design fills the plot */
            sp.has_cursor = app->cursor_on;
            sp.cursor_x = app->cursor_t;
            sp.y_title = yt;
            sp.show_x_labels = (pk == nplots - 1);
            sp.x_title = (pk == nplots - 1) ? "t [s]" : NULL;
            sp.y_label_width = label_w;
            plot_layout lay;
            int rc = plot_render(&g, 0, py, w, ph, &sp, series[pk], n,
                                 app->braille ? PLOT_GLYPHS_BRAILLE : PLOT_GLYPHS_ASCII, &lay);
            if (rc == PLOT_OK && lay.label_w > label_w)
                label_w = lay.label_w;
        }
    }
    blit(&g, y0, x0, stale(app));
    for (int pk = 0; pk < 3; pk++)
        for (size_t k = 0; k < n; k++)
            free(ybuf[pk][k]);
    plot_grid_free(&g);
}

/* The motorisation margins (margin.h) over the travel, both standards, with
 * the line at 0: what the M key shows in place of theta(t) and omega(t). */
#define MARGIN_SAMPLES 91

static void draw_margin_plot(ui_app *app, int y0, int x0, int h, int w)
{
    const sheet *s = &app->sh;
    margin_inputs in;
    double th[MARGIN_SAMPLES], me[MARGIN_SAMPLES], mn[MARGIN_SAMPLES];
    plot_grid g = { 0, 0, NULL };
    margin_inputs_from_design(&s->d, &in);
    int finite = 1;
    margin_curve(&in, MARGIN_SAMPLES, th, me, mn);
    for (int k = 0; k < MARGIN_SAMPLES; k++) {
        th[k] /= UNITS_DEG;
        finite &= isfinite(me[k]) && isfinite(mn[k]);
    }
    if (!finite) {
        attrset(role_attr(CR_RESULT));
        put_clipped(y0 + 1, x0, w, " motorisation margins: infinite (no resistive torque)");
        put_clipped(y0 + 2, x0, w, " M: back to the plots of theta(t) and omega(t)");
        attrset(A_NORMAL);
        return;
    }
    if (plot_grid_init(&g, w, h) != PLOT_OK)
        return;
    plot_series ser[2] = { { th, me, MARGIN_SAMPLES, "ECSS-E-ST-33-01C", 1 },
                           { th, mn, MARGIN_SAMPLES, "NASA-STD-5017B", 0 } };
    plot_spec sp = plot_spec_default();
    char title[96], xt[32];
    snprintf(title, sizeof title, "motorisation margin, %s factors", margin_factors_name(in.factors));
    snprintf(xt, sizeof xt, "theta [%s]", G(app)->deg);
    sp.title = title;
    sp.y_title = "margin [-]";
    sp.x_title = xt;
    sp.has_ref = 1;
    sp.ref_y = 0.0;
    sp.ref_label = "0";
    sp.legend = 1;
    plot_layout lay;
    plot_render(&g, 0, 0, w, h, &sp, ser, 2, app->braille ? PLOT_GLYPHS_BRAILLE : PLOT_GLYPHS_ASCII, &lay);
    blit(&g, y0, x0, 0); /* of the design itself: never stale */
    plot_grid_free(&g);
}

/* A line of fields separated by SEP: the fields of lowest importance (the
 * highest PRIO) are dropped until the rest fit in W cells; a field is never
 * cut. */
typedef struct field {
    char text[160];
    int prio;   /* 0 most important */
} field;

static void put_fields(int y, int w, const field *f, size_t n, const char *sep)
{
    char buf[1200];
    int maxprio = 0;
    for (size_t i = 0; i < n; i++)
        if (f[i].prio > maxprio) maxprio = f[i].prio;
    for (int limit = maxprio; limit >= 0; limit--) {
        size_t used = 0;
        buf[0] = '\0';
        for (size_t i = 0; i < n; i++) {
            if (f[i].prio > limit || !f[i].text[0])
                continue;
            used += (size_t)snprintf(buf + used, sizeof buf - used, "%s%s", used ? sep : " ", f[i].text);
            if (used >= sizeof buf) used = sizeof buf - 1;
        }
        if (textwrap_cells(buf, strlen(buf)) <= w || limit == 0)
            break;
    }
    put_clipped(y, 0, w, buf);
}

static void num(char *buf, size_t len, double v)
{
    sheet_format_number(v, 0, buf, len);
}

static void draw_summary(ui_app *app, int y, int w)
{
    const sheet *s = &app->sh;
    const run_case *c = &s->cases[0];
    const model_result *r = &c->result;
    const ui_glyphs *gl = G(app);
    field f[10];
    size_t n = 0;
    char a[32], b[32];
    memset(f, 0, sizeof f);
    /* the verdict leads, as a glyph too (NO_COLOR) */
    enum sheet_verdict verdict = sheet_verdict(s);
    num(a, sizeof a, design_get(&s->d, S_CIRCUIT_REXT));
    snprintf(f[n].text, sizeof f[n].text, "%s%sR_ext %s %s", verdict == VERDICT_PASS ? gl->pass
             : verdict == VERDICT_FAIL ? gl->fail : "", verdict == VERDICT_NONE ? "" : " ", a, gl->ohm),
        f[n++].prio = 0;
    if (s->runs_pending) {
        /* nothing of the design before is shown as this one's */
        snprintf(f[n].text, sizeof f[n].text, "running the design ..."), f[n++].prio = 0;
        snprintf(f[n].text, sizeof f[n].text, "%s model", model_kind_name(s->used)), f[n++].prio = 3;
        attrset(role_attr(CR_SUMMARY));
        mvhline(y, 0, ' ', w);
        put_fields(y, w, f, n, gl->sep);
        attrset(A_NORMAL);
        return;
    }
    if (s->ncases == 0 || c->status != DS_OK) {
        snprintf(f[n].text, sizeof f[n].text, "%s", c->status == DS_ERR_INTERRUPTED ? "stopped: no result"
                 : "solver failed"), f[n++].prio = 0;
    } else if (r->deployed) {
        num(a, sizeof a, r->deploy_time);
        snprintf(f[n].text, sizeof f[n].text, "deploy %s s", a), f[n++].prio = 0;
        num(a, sizeof a, r->latch_speed / UNITS_DEG);
        snprintf(f[n].text, sizeof f[n].text, "latch %s %s", a, gl->deg_s), f[n++].prio = 1;
    } else {
        sheet_outcome_text(r, gl->deg, f[n].text, sizeof f[n].text), f[n++].prio = 0;
        num(b, sizeof b, r->final_time);
        snprintf(f[n].text, sizeof f[n].text, "t %s s", b), f[n++].prio = 2;
    }
    if (s->reqs.n > 0) {
        /* which requirements fail, or that all pass */
        size_t nf = 0, used = 0;
        for (size_t k = 0; k < s->reqs.n; k++)
            if (!s->reqs.r[k].pass) {
                used += (size_t)snprintf(f[n].text + used, sizeof f[n].text - used, "%s%s",
                                         nf++ ? ", " : "FAIL ", s->reqs.r[k].name);
                if (used >= sizeof f[n].text) used = sizeof f[n].text - 1;
            }
        if (nf == 0)
            snprintf(f[n].text, sizeof f[n].text, "%zu requirement%s pass", s->reqs.n, s->reqs.n == 1 ? "" : "s");
        f[n++].prio = 0;
    }
    /* a shown study that fails is in the summary, beside the cross */
    if (sheet_verdict_study(s, f[n].text, sizeof f[n].text))
        f[n++].prio = 0;
    if (s->ncases > 0 && c->status == DS_OK) {
        num(a, sizeof a, r->peak_speed / UNITS_DEG);
        snprintf(f[n].text, sizeof f[n].text, "peak %s %s", a, gl->deg_s), f[n++].prio = 2;
        if (r->latch_compliant) { /* the lock-up (issue 18) */
            num(a, sizeof a, run_latch_reached(r) ? r->latch_peak_torque : NAN);
            num(b, sizeof b, r->gear_peak_torque);
            snprintf(f[n].text, sizeof f[n].text, "latch T %s N m", a), f[n++].prio = 1;
            snprintf(f[n].text, sizeof f[n].text, "gear T %s N m", b), f[n++].prio = 2;
        }
    }
    /* the run's model (auto may have fallen back) and solver */
    if (s->ncases > 0)
        snprintf(f[n].text, sizeof f[n].text, "%s model, %s", model_kind_name(r->used),
                 model_solver_name(r->solver)), f[n++].prio = 3;
    else
        snprintf(f[n].text, sizeof f[n].text, "%s model", model_kind_name(s->used)), f[n++].prio = 3;
    attrset(role_attr(verdict == VERDICT_PASS ? CR_PASS : verdict == VERDICT_FAIL ? CR_FAIL : CR_SUMMARY));
    mvhline(y, 0, ' ', w);
    put_fields(y, w, f, n, gl->sep);
    attrset(A_NORMAL);
}

/* The results pane: damping, latch energy, peak current, warnings. */
static void draw_results(ui_app *app, int y, int w)
{
    const sheet *s = &app->sh;
    const run_case *c = &s->cases[0];
    const model_result *r = &c->result;
    const ui_glyphs *gl = G(app);
    /* while the design runs again, its run's figures are not shown (as in
       the summary): ζ and the period follow the change at once */
    int ok = s->ncases > 0 && c->status == DS_OK && !stale(app);
    field f[8];
    size_t n = 0;
    char a[32], b[32];
    memset(f, 0, sizeof f);
    double per, decay;
    const char *z = app->utf8 ? "\xce\xb6" : "zeta";
    num(a, sizeof a, s->derived.zeta);
    if (sheet_underdamped(s, &per, &decay)) {
        num(b, sizeof b, per);
        snprintf(f[n].text, sizeof f[n].text, "%s %s underdamped", z, a), f[n++].prio = 0;
        snprintf(f[n].text, sizeof f[n].text, "period %s s", b), f[n++].prio = 4;
    } else {
        snprintf(f[n].text, sizeof f[n].text, "%s %s %s", z, a, s->derived.zeta > 1 ? "overdamped" : "critical"),
            f[n++].prio = 0;
    }
    if (ok) {
        if (r->deployed)
            num(a, sizeof a, r->latch_ke);
        snprintf(f[n].text, sizeof f[n].text, "latch KE %s%s", r->deployed ? a : "-", r->deployed ? " J" : ""),
            f[n++].prio = 1;
        num(a, sizeof a, r->peak_current);
        snprintf(f[n].text, sizeof f[n].text, "peak I %s A", a), f[n++].prio = 2;
        num(a, sizeof a, r->e_external);
        snprintf(f[n].text, sizeof f[n].text, "E(R_ext) %s J", a), f[n++].prio = 5;
    }
    if (s->warnings.n)
        snprintf(f[n].text, sizeof f[n].text, "%s %zu warning%s", gl->warn, s->warnings.n,
                 s->warnings.n == 1 ? "" : "s"), f[n++].prio = 0;
    else
        snprintf(f[n].text, sizeof f[n].text, "no warnings"), f[n++].prio = 3;
    if (s->warnings.n)
        snprintf(f[n].text, sizeof f[n].text, "L lists them"), f[n++].prio = 3;
    attrset(role_attr(s->warnings.n ? CR_WARNING : CR_NORMAL));
    mvhline(y, 0, ' ', w);
    put_fields(y, w, f, n, gl->sep);
    attrset(A_NORMAL);
}

/* While a value is edited: its unit and the forms it takes. */
static void edit_hint(const ui_app *app, char *buf, size_t len)
{
    settings_id id = sheet_current(&app->sh);
    const settings_info *in = &settings_table[id];
    const char *u = sheet_unit(&app->sh, id);
    if (in->type == SET_CHOICE) {
        const char *const *ch = settings_choices(id);
        size_t n = (size_t)snprintf(buf, len, "one of:");
        for (; *ch && n < len; ch++)
            n += (size_t)snprintf(buf + n, len - n, " %s", *ch);
        if (n < len)
            snprintf(buf + n, len - n, "; Esc cancels");
    } else if (in->type == SET_TEXT) {
        snprintf(buf, len, "text; Esc cancels");
    } else if (in->type == SET_COUNT) {
        snprintf(buf, len, "a whole number; Esc cancels");
    } else if (in->dim == DIM_TEMPERATURE) {
        snprintf(buf, len, "%s here: -40, -40 C or 233.15 K (in files with the unit); Esc cancels", u);
    } else if (u[0]) {
        snprintf(buf, len, "%s here (12 = 12 %s) or any %s unit; in files bare = SI (%s)%s; Esc cancels", u, u,
                 units_dim_name(in->dim), units_si_name(in->dim), (in->flags & SETF_OPTIONAL) ? "; - clears" : "");
    } else {
        snprintf(buf, len, "a plain number%s; Esc cancels", (in->flags & SETF_OPTIONAL) ? "; - clears" : "");
    }
}

/* The line above the summary: the plot cursor's read-out, or the selected
 * row's full value and where it comes from. */
static void draw_info(ui_app *app, int y, int w)
{
    const sheet *s = &app->sh;
    char buf[1400];
    mvhline(y, 0, ' ', w);
    if (app->cursor_on && s->ncases > 0 && s->cases[0].status == DS_OK) {
        double th, om, cur;
        char t[32], a[32], b[32], c[32];
        const char *was = stale(app) ? STALE_TAG ": " : ""; /* the trace is the design before's */
        num(t, sizeof t, app->cursor_t);
        if (trace_at(&s->cases[0].trace, app->cursor_t, &th, &om, &cur)) {
            num(a, sizeof a, th / UNITS_DEG);
            num(b, sizeof b, om / UNITS_DEG);
            num(c, sizeof c, cur);
            snprintf(buf, sizeof buf, " %scursor t %s s%s%s %s%s%s%s %s %s%si %s A   ([ ] move, Esc hides)", was, t,
                     G(app)->sep, app->utf8 ? "\xce\xb8" : "theta", a, G(app)->deg, G(app)->sep,
                     app->utf8 ? "\xcf\x89" : "omega", b, G(app)->deg_s, G(app)->sep, c);
        } else {
            snprintf(buf, sizeof buf, " %scursor t %s s: after the run ended   ([ ] move, Esc hides)", was, t);
        }
        attrset(role_attr(stale(app) ? CR_STALE : CR_HEADING));
        put_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    buf[0] = ' ';
    /* a result's line while the design runs again: the one before's */
    int old = app->mode != MODE_EDIT && stale(app) && s->rows[s->cursor].kind == ROW_RESULT;
    size_t at = old ? (size_t)snprintf(buf, sizeof buf, " " STALE_TAG ": ") - 1 : 0;
    if (app->mode == MODE_EDIT)
        edit_hint(app, buf + 1, sizeof buf - 1);
    else
        sheet_row_info(s, &s->rows[s->cursor], buf + 1 + at, sizeof buf - 1 - at);
    attrset(role_attr(app->mode == MODE_EDIT ? CR_HEADING : old ? CR_STALE : CR_DERIVED));
    put_clipped(y, 0, w, buf);
    attrset(A_NORMAL);
}

static void draw_status(ui_app *app, int y, int w)
{
    char buf[1200];
    mvhline(y, 0, ' ', w);
    if (app->mode == MODE_PROMPT) {
        const char *what = app->prompt == PROMPT_WRITE ? "write to: "
                         : app->prompt == PROMPT_OPEN ? "open: "
                         : app->prompt == PROMPT_SOLVE ? "solve for R_ext, e.g. deploy_time=8s: "
                         : app->prompt == PROMPT_SEARCH ? "search rows (key or label): "
                         : "R_ext family (ohm; 0,10,20 or 0:50:10): ";
        int pw = (int)strlen(what);
        if (app->message[0]) {
            /* what Tab found (the matches), or why Enter did not go on:
               on the lines above the prompt */
            attrset(role_attr(app->message_is_error ? CR_ERROR : CR_NORMAL));
            int n = textwrap_count(app->message, w);
            if (n > 3) n = 3;
            for (int k = 0; k < n; k++)
                mvhline(y - n + k, 0, ' ', w);
            put_wrapped(y - n, 0, w, n, "", app->message);
        }
        attrset(role_attr(CR_HEADING));
        mvaddstr(y, 0, what);
        attrset(A_NORMAL);
        move(y, put_line(&app->line, y, pw, w - pw - 1));
        curs_set(1);
        return;
    }
    if (app->mode == MODE_CONFIRM) {
        if (app->confirm == CONFIRM_OVERWRITE)
            snprintf(buf, sizeof buf, "%s exists: overwrite? (y/n)", app->pending_path);
        else if (app->confirm == CONFIRM_QUIT)
            snprintf(buf, sizeof buf, "unsaved changes: quit anyway? (y/n)");
        else if (app->confirm == CONFIRM_CHANGED)
            snprintf(buf, sizeof buf, "changed on disk since it was read: r reload, o overwrite, "
                     "e write elsewhere, Esc cancel (%s)", app->pending_path);
        else
            snprintf(buf, sizeof buf, "unsaved changes: open %s anyway? (y/n)", app->pending_path);
        attrset(role_attr(CR_WARNING));
        put_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    if (!app->message[0] && ui_job_running(app)) {
        ui_job_status(app, buf, sizeof buf);
        attrset(role_attr(CR_HEADING));
        put_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    if (app->message[0]) {
        /* a long message takes the lines above, wrapped at word boundaries,
         * in full (up to 4 lines; L shows it again) */
        attrset(role_attr(app->message_is_error ? CR_ERROR : CR_NORMAL));
        int n = textwrap_count(app->message, w);
        if (n > 4) n = 4;
        for (int k = 0; k < n; k++)
            mvhline(y - n + 1 + k, 0, ' ', w);
        put_wrapped(y - n + 1, 0, w, n, "", app->message);
    } else {
        static const struct { const char *text; int prio; } hints[] = {
            { "Enter edit", 0 }, { "+/- R_ext", 0 }, { "/ search", 1 }, { "u undo", 1 }, { "w write", 1 },
            { "s sweep", 1 }, { "= solve", 1 }, { "C cases", 2 }, { "W worst", 2 }, { "o open", 3 },
            { "f family", 3 }, { "z zoom", 4 }, { "r table", 4 }, { "L log", 2 }, { "? help", 0 },
        };
        field f[16];
        size_t n = 0;
        for (size_t i = 0; i < sizeof hints / sizeof hints[0]; i++) {
            snprintf(f[n].text, sizeof f[n].text, "%s", hints[i].text);
            f[n++].prio = hints[i].prio;
        }
        put_fields(y, w, f, n, "  ");
    }
    attrset(A_NORMAL);
}

static void draw_help(ui_app *app, int h, int w)
{
    erase();
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    mvaddstr(0, 1, "deploysim keys (Up/Down scroll, any other key returns)");
    attrset(A_NORMAL);
    /* one column, each key's help wrapped in full; scrolled by help_top */
    int rows = h - 3, line = 0, y = 2;
    int hw = w - 14;
    /* more below (the keys from the first one shown do not all fit): its
     * mark has the last row to itself, never over a key's text */
    int rest = 0, seen = 0;
    for (size_t k = 0; k < ui_nkeys; k++) {
        if (!ui_keys[k].help)
            continue;
        int need = textwrap_count(ui_keys[k].help, hw);
        if (seen + need > (int)app->help_top)
            rest += need;
        seen += need;
    }
    int more = rest > rows;
    int text_rows = more ? rows - 1 : rows;
    for (size_t k = 0; k < ui_nkeys; k++) {
        if (!ui_keys[k].help)
            continue;
        int need = textwrap_count(ui_keys[k].help, hw);
        if (line + need <= (int)app->help_top) {
            line += need;
            continue;
        }
        if (y + need > 2 + text_rows)
            break;
        attrset(role_attr(CR_HEADING));
        put_clipped(y, 1, 11, ui_keys[k].name);
        attrset(A_NORMAL);
        y += put_wrapped(y, 13, hw, need, "", ui_keys[k].help);
        line += need;
    }
    if (more) {
        attrset(role_attr(CR_HEADING));
        mvaddstr(2 + rows - 1, w - 12, app->utf8 ? " \xe2\x96\xbcmore" : " vmore");
        attrset(A_NORMAL);
    }
    put_clipped(h - 1, 1, w - 2, "Editing: Enter accepts, Esc cancels, Ctrl-U clears, Tab completes a file name.  "
                "Margin: = derived, ! a warning is about it.");
}

/* The message log: every message of the session, wrapped, newest last. */
static void draw_log(ui_app *app, int h, int w)
{
    erase();
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    char title[128];
    snprintf(title, sizeof title, " messages of this session (%zu)   Up/Down PgUp/PgDn scroll, any other key returns",
             app->log_total);
    put_clipped(0, 0, w, title);
    attrset(A_NORMAL);
    /* lines of all entries */
    int total = 0;
    for (size_t i = 0; i < app->log_n; i++)
        total += wrapped_rows(w - 1, "- ", ui_log_entry(app, i));
    int rows = h - 1;
    if (app->log_top > (size_t)(total > rows ? total - rows : 0))
        app->log_top = (size_t)(total > rows ? total - rows : 0);
    int line = 0, y = 1;
    for (size_t i = 0; i < app->log_n && y < h; i++) {
        const char *m = ui_log_entry(app, i);
        int need = wrapped_rows(w - 1, "- ", m);
        if (line + need <= (int)app->log_top) {
            line += need;
            continue;
        }
        /* draw the entry, skipping the lines above the view */
        int pw = 2;
        size_t off = 0, next;
        int k = 0;
        while (m[off] && y < h) {
            size_t nb = textwrap_line(m + off, w - 1 - pw, &next);
            if (line + k >= (int)app->log_top) {
                int warn = strncmp(m, "warning:", 8) == 0;
                attrset(role_attr(warn ? CR_WARNING : CR_NORMAL));
                if (k == 0)
                    mvaddstr(y, 0, "-");
                mvaddnstr(y, pw, m + off, (int)nb);
                y++;
            }
            k++;
            if (!next)
                break;
            off += next;
        }
        line += need;
    }
    attrset(A_NORMAL);
    if (app->log_n == 0)
        mvaddstr(2, 2, "(no messages yet)");
}

/* H: the hardware trade's ranked table, each row as --batch --select
 * prints it after a verdict mark (the pass and fail glyphs say it without
 * colour; unreachable is '-'), the chosen row's info below it, and the
 * trade's progress while it runs. */
static void draw_trade(ui_app *app, int h, int w)
{
    sheet_trade *t = &app->trade;
    char line[512], info[2048];
    erase();
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    put_clipped(0, 0, w, " hardware trade (H), ranked as --batch --select: Up/Down choose, Enter loads the row "
                "(u undoes), Esc stops it / returns");
    attrset(A_NORMAL);
    int running = ui_trade_running(app), rows = h - 6;
    if (running) {
        ui_job_status(app, info, sizeof info);
        attrset(role_attr(CR_WARNING));
        put_clipped(h - 1, 0, w, info);
        attrset(A_NORMAL);
    } else if (app->message[0]) {
        attrset(role_attr(app->message_is_error ? CR_ERROR : CR_NORMAL));
        put_clipped(h - 1, 0, w, app->message);
        attrset(A_NORMAL);
    }
    if (!t->valid) {
        put_clipped(2, 2, w - 2, running ? "the trade runs: its table shows when it is done (or stopped)"
                                         : "no trade yet (H runs it)");
        return;
    }
    attrset(role_attr(CR_HEADING));
    for (int k = 0; k < 2; k++) {
        selreport_text_head(k, line, sizeof line);
        put_clipped(1 + k, 2, w - 2, line);
    }
    attrset(A_NORMAL);
    if (t->sel >= t->t.n)
        t->sel = t->t.n ? t->t.n - 1 : 0;
    if (t->sel < t->top)
        t->top = t->sel;
    if (rows > 0 && t->sel >= t->top + (size_t)rows)
        t->top = t->sel - (size_t)rows + 1;
    for (int y = 0; y < rows && t->top + (size_t)y < t->t.n; y++) {
        size_t k = t->top + (size_t)y;
        const sel_row *r = &t->t.rows[k];
        enum color_role cr = r->verdict == SEL_PASSES ? CR_PASS : r->verdict == SEL_FAILS ? CR_FAIL : CR_DERIVED;
        attrset(role_attr(cr));
        mvaddstr(3 + y, 0, r->verdict == SEL_PASSES ? G(app)->pass : r->verdict == SEL_FAILS ? G(app)->fail : "-");
        selreport_text_row(r, k + 1, line, sizeof line);
        attrset(role_attr(k == t->sel ? CR_CURSOR : cr));
        put_clipped(3 + y, 2, w - 2, line);
        attrset(A_NORMAL);
    }
    size_t np = 0, nf = 0, nu = 0;
    for (size_t k = 0; k < t->t.n; k++) {
        np += t->t.rows[k].verdict == SEL_PASSES;
        nf += t->t.rows[k].verdict == SEL_FAILS;
        nu += t->t.rows[k].verdict == SEL_UNREACHABLE;
    }
    int n = snprintf(info, sizeof info, "%zu combinations: %zu pass, %zu fail, %zu unreachable", t->t.n, np, nf,
                     nu);
    if (t->stopped && n > 0 && (size_t)n < sizeof info)
        n += snprintf(info + n, sizeof info - (size_t)n, " (stopped: %zu of %zu judged)", t->t.n, t->t.total);
    if (t->gen != app->sh.gen && n > 0 && (size_t)n < sizeof info)
        snprintf(info + n, sizeof info - (size_t)n, "; of the design before your last change (H runs it again)");
    attrset(role_attr(CR_SUMMARY));
    put_clipped(h - 3, 0, w, info);
    attrset(A_NORMAL);
    sheet_trade_row_info(t, &app->sh.d, t->sel, info, sizeof info);
    put_clipped(h - 2, 0, w, info);
}

/* The results of the whole family, one row per R_ext, or with the cases
 * overlaid (C) one per case, named, in the design's order; a column per
 * requirement (the union of the rows'): its signed margin in the limit's
 * unit and ok/FAIL, judged by the row's own design (a case's limits). */
static void draw_table(ui_app *app, int h, int w)
{
    const sheet *s = &app->sh;
    const int cased = s->family_cases;
    erase();
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    const int is_stale = stale(app);
    char title[160];
    snprintf(title, sizeof title, " results of the %s%s (any key returns; L lists the warnings)",
             cased ? "named cases" : "R_ext family", is_stale ? ", " STALE_TAG : "");
    put_clipped(0, 0, w, title);
    attrset(A_NORMAL);
    /* the columns, in the order they are dropped from the right when the
       terminal is narrow: the case, R_ext, outcome, the times and speeds,
       the requirements, then the rest */
    enum { FIXED_FIRST = 5, FIXED_REST = 5, MAXCOL = 1 + FIXED_FIRST + RUN_REQ_MAX + FIXED_REST };
    static const char *first[FIXED_FIRST] = { "R_ext ohm", "outcome", "deploy s", "latch deg/s", "peak deg/s" };
    static const char *rest[FIXED_REST] = { "peak I A", "latch KE J", "E(R_ext) J", "final deg", "warnings" };
    const char *head[MAXCOL];
    char reqhead[RUN_REQ_MAX][48];
    const char *reqname[RUN_REQ_MAX];
    settings_id reqkey[RUN_REQ_MAX];
    int ncol = 0, nreq = 0, col_case = -1, col_req0;
    static char cellv[1 + SHEET_MAX_FAMILY][MAXCOL][64]; /* large: off the stack */
    int cw[MAXCOL], left[MAXCOL];
    size_t order[1 + SHEET_MAX_FAMILY];
    size_t n = s->ncases;
    /* the requirements of any row, by name, in the order judged */
    for (size_t k = 0; k < n; k++)
        for (size_t j = 0; j < s->case_reqs[k].n; j++) {
            const run_req *q = &s->case_reqs[k].r[j];
            int seen = 0;
            for (int i = 0; i < nreq && !seen; i++)
                seen = strcmp(reqname[i], q->name) == 0;
            if (!seen && nreq < RUN_REQ_MAX) {
                double f;
                const char *u = study_key_unit(q->key, &f);
                reqname[nreq] = q->name;
                reqkey[nreq] = q->key;
                snprintf(reqhead[nreq], sizeof reqhead[nreq], "%s%s%s", q->name, u[0] ? " " : "", u);
                nreq++;
            }
        }
    if (cased) {
        col_case = ncol;
        head[ncol++] = "case";
    }
    for (int i = 0; i < FIXED_FIRST; i++)
        head[ncol++] = first[i];
    col_req0 = ncol;
    for (int i = 0; i < nreq; i++)
        head[ncol++] = reqhead[i];
    for (int i = 0; i < FIXED_REST; i++)
        head[ncol++] = rest[i];
    for (size_t k = 0; k < n; k++)
        order[k] = k;
    for (size_t a = 1; a < n && !cased; a++) /* by R_ext; the cases as the design gives them */
        for (size_t b = a; b > 0 && s->cases[order[b]].r_ext < s->cases[order[b - 1]].r_ext; b--) {
            size_t t = order[b]; order[b] = order[b - 1]; order[b - 1] = t;
        }
    for (int c = 0; c < ncol; c++) {
        cw[c] = (int)strlen(head[c]);
        left[c] = c == col_case || c == col_case + 2 /* outcome */ || (c >= col_req0 && c < col_req0 + nreq);
    }
    for (size_t k = 0; k < n; k++) {
        const run_case *c = &s->cases[order[k]];
        const model_result *r = &c->result;
        int ok = c->status == DS_OK, x = 0;
        if (cased)
            snprintf(cellv[k][x++], 64, "%s", s->case_label[order[k]]);
        num(cellv[k][x++], 64, c->r_ext);
        snprintf(cellv[k][x++], 64, "%s", ok ? model_outcome_name(r->outcome) : "solver failed");
        num(cellv[k][x++], 64, ok && r->deployed ? r->deploy_time : NAN);
        num(cellv[k][x++], 64, ok && r->deployed ? r->latch_speed / UNITS_DEG : NAN);
        num(cellv[k][x++], 64, ok ? r->peak_speed / UNITS_DEG : NAN);
        for (int i = 0; i < nreq; i++, x++) {
            const run_req *q = NULL;
            for (size_t j = 0; j < s->case_reqs[order[k]].n && !q; j++)
                if (strcmp(s->case_reqs[order[k]].r[j].name, reqname[i]) == 0)
                    q = &s->case_reqs[order[k]].r[j];
            if (!q) {
                snprintf(cellv[k][x], 64, "-");
                continue;
            }
            double f;
            char m[40];
            study_key_unit(reqkey[i], &f);
            if (isfinite(q->margin)) {
                num(m, sizeof m, q->margin / f);
                snprintf(cellv[k][x], 64, "%s%s %s", q->margin > 0 ? "+" : "", m, q->pass ? "ok" : "FAIL");
            } else {
                snprintf(cellv[k][x], 64, "%s", q->pass ? "ok" : "FAIL (no latch)");
            }
        }
        num(cellv[k][x++], 64, ok ? r->peak_current : NAN);
        num(cellv[k][x++], 64, ok && r->deployed ? r->latch_ke : NAN);
        num(cellv[k][x++], 64, ok ? r->e_external : NAN);
        num(cellv[k][x++], 64, ok ? r->final_angle / UNITS_DEG : NAN);
        /* the run's own warnings, as batch mode prints them for it */
        diag_warnings rw = { 0 };
        if (ok)
            run_warnings(r, &rw);
        snprintf(cellv[k][x++], 64, "%zu", rw.n);
        for (int col = 0; col < ncol; col++)
            if ((int)strlen(cellv[k][col]) > cw[col])
                cw[col] = (int)strlen(cellv[k][col]);
    }
    /* as many columns as fit, in this order */
    int x = 1, shown = 0;
    for (int col = 0; col < ncol && x + cw[col] <= w; col++, shown++)
        x += cw[col] + 2;
    attrset(role_attr(CR_HEADING));
    x = 1;
    for (int col = 0; col < shown; col++) {
        mvprintw(2, x, left[col] ? "%-*s" : "%*s", cw[col], head[col]);
        x += cw[col] + 2;
    }
    attrset(A_NORMAL);
    for (size_t k = 0; k < n && 3 + (int)k < h; k++) {
        int cur = order[k] == 0;
        attrset(role_attr(is_stale ? CR_STALE : cur ? CR_RESULT : CR_NORMAL));
        x = 1;
        for (int col = 0; col < shown; col++) {
            mvprintw(3 + (int)k, x, left[col] ? "%-*s" : "%*s", cw[col], cellv[k][col]);
            x += cw[col] + 2;
        }
        if (cur && x + 10 < w)
            mvaddstr(3 + (int)k, x, is_stale ? "(the design before)" : cased ? "(the design)" : "(this design)");
    }
    attrset(A_NORMAL);
}

/* A box of ACS lines (ASCII on terminals without them). */
static void frame(int y0, int x0, int h, int w)
{
    mvaddch(y0, x0, ACS_ULCORNER);
    mvhline(y0, x0 + 1, ACS_HLINE, w - 2);
    mvaddch(y0, x0 + w - 1, ACS_URCORNER);
    mvvline(y0 + 1, x0, ACS_VLINE, h - 2);
    mvvline(y0 + 1, x0 + w - 1, ACS_VLINE, h - 2);
    mvaddch(y0 + h - 1, x0, ACS_LLCORNER);
    mvhline(y0 + h - 1, x0 + 1, ACS_HLINE, w - 2);
    mvaddch(y0 + h - 1, x0 + w - 1, ACS_LRCORNER);
}

/* A list of figures ("ratio 159, efficiency 0.7, ...") in W cells: whole
 * figures only, a cut list ending in "~" -- never "efficiency 0.". */
static void put_figures(int y, int x, int w, const char *figs)
{
    int n = textwrap_cells(figs, strlen(figs));
    if (n <= w) {
        put_clipped(y, x, w, figs);
        return;
    }
    size_t keep = 0;
    for (const char *p = strstr(figs, ", "); p; p = strstr(p + 1, ", "))
        if (textwrap_cells(figs, (size_t)(p - figs)) + 3 <= w)
            keep = (size_t)(p - figs);
    if (keep == 0)
        return;
    mvaddnstr(y, x, figs, (int)keep);
    addstr(", ~");
}

static void draw_picker(ui_app *app, int h, int w)
{
    const ui_picker *pk = &app->picker;
    int bw = w < 140 ? w : 140;
    int bh = (int)(pk->nshown ? pk->nshown : 1) + 3 + 5;
    if (bh > h - 2) bh = h - 2;
    int x0 = (w - bw) / 2, y0 = 1;
    char buf[600];
    /* blank the box, then frame it */
    attrset(role_attr(CR_NORMAL));
    for (int y = y0; y < y0 + bh; y++)
        mvhline(y, x0, ' ', bw);
    attrset(role_attr(CR_HEADING));
    frame(y0, x0, bh, bw);
    snprintf(buf, sizeof buf, " %s presets   filter: %s_   (type to filter, Enter takes, Esc cancels) ",
             preset_kind_name(pk->kind), pk->filter);
    put_clipped(y0, x0 + 2, bw - 4, buf);
    attrset(A_NORMAL);
    int iw = bw - 4; /* inner width */
    int ix = x0 + 2;
    /* columns: name, title, key figures, each as wide as its widest */
    int nw = 4, tw = 5;
    for (size_t k = 0; k < pk->nshown; k++) {
        const preset_info *p = &pk->list[pk->shown[k]];
        if (cells(p->name, strlen(p->name)) > nw) nw = cells(p->name, strlen(p->name));
        if (cells(p->title, strlen(p->title)) > tw) tw = cells(p->title, strlen(p->title));
    }
    if (nw > iw / 3) nw = iw / 3;
    if (tw > iw - nw - 2 - 20) tw = iw - nw - 2 - 20;
    if (tw < 8) tw = 8;
    int fx = nw + 2 + tw + 2;
    attrset(role_attr(CR_HEADING));
    snprintf(buf, sizeof buf, "%-*s  %-*s  %s", nw, "name", tw, "title", "key figures");
    put_clipped(y0 + 1, ix, iw, buf);
    attrset(A_NORMAL);
    int detail = 4; /* rows for the selected preset's full figures */
    int rows = bh - 3 - detail;
    if (rows < 1) { rows = bh - 3; detail = 0; }
    size_t top = pk->sel >= (size_t)rows ? pk->sel - (size_t)rows + 1 : 0;
    if (pk->nshown == 0) {
        attrset(role_attr(CR_WARNING));
        snprintf(buf, sizeof buf, "no preset matches \"%s\" (Backspace widens the filter)", pk->filter);
        put_clipped(y0 + 2, ix, iw, buf);
        attrset(A_NORMAL);
    }
    for (int r = 0; r < rows; r++) {
        size_t k = top + (size_t)r;
        if (k >= pk->nshown)
            break;
        int y = y0 + 2 + r;
        const preset_info *p = &pk->list[pk->shown[k]];
        char figs[400];
        preset_figures_text(p, figs, sizeof figs);
        attrset(role_attr(k == pk->sel ? CR_CURSOR : CR_NORMAL));
        mvhline(y, ix, ' ', iw);
        put_clipped(y, ix, nw, p->name);
        put_clipped(y, ix + nw + 2, tw, p->title);
        if (fx < iw)
            put_figures(y, ix + fx, iw - fx, figs);
        attrset(A_NORMAL);
    }
    if (detail && pk->nshown > 0) {
        const preset_info *p = &pk->list[pk->shown[pk->sel]];
        char figs[400];
        int y = y0 + bh - 1 - detail;
        attrset(role_attr(CR_HEADING));
        mvhline(y, x0 + 1, ACS_HLINE, bw - 2);
        attrset(A_NORMAL);
        preset_figures_text(p, figs, sizeof figs);
        snprintf(buf, sizeof buf, "selected: %s", p->title);
        put_clipped(y + 1, ix, iw, buf);
        int used = put_wrapped(y + 2, ix, iw, detail - 2, "", figs);
        snprintf(buf, sizeof buf, "source: %s", p->source[0] ? p->source : "(none given)");
        put_wrapped(y + 2 + used, ix, iw, detail - 2 - used > 0 ? detail - 2 - used : 0, "", buf);
    }
}

/* The tornado view (T): its grid between the title and the status line. */
static void draw_tornado(ui_app *app, int h, int w)
{
    char busy[96];
    plot_grid g = { 0, 0, NULL };
    ui_tornado_progress(app, busy, sizeof busy);
    ui_tornado_state st = { ui_tornado_current(app), busy, app->utf8, 0 };
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    put_clipped(0, 0, w, " deploysim  tornado  (Tab quantity, +/- R_ext, u undo, Up/Down scroll, Esc/q back)");
    attrset(A_NORMAL);
    if (plot_grid_init(&g, w, h - 2) == PLOT_OK) {
        size_t rows = ui_tornado_rows(&g), n = app->sens.r.nkeys;
        if (app->sens_top + rows > n) /* scrolled no further than the last key */
            app->sens_top = n > rows ? n - rows : 0;
        st.top = app->sens_top;
        ui_tornado_render(&app->sens, sheet_sens_quantity(&app->sens.r, (sens_qty)app->sens_q), &st, &g);
        blit(&g, 1, 0, !ui_tornado_current(app));
    }
    plot_grid_free(&g);
    if (app->message[0] || ui_job_running(app)) {
        draw_status(app, h - 1, w);
        return;
    }
    attrset(role_attr(CR_NORMAL));
    put_clipped(h - 1, 0, w, " Tab/Shift-Tab quantity  +/- R_ext  u undo  Up/Down scroll  Esc/q back to the sheet");
    attrset(A_NORMAL);
}

static void draw(ui_app *app)
{
    int h, w;
    getmaxyx(stdscr, h, w);
    erase(); /* only the changed cells go out: no clear() */
    curs_set(0);
    if (w < MIN_W || h < MIN_H) {
        char msg[128];
        snprintf(msg, sizeof msg, "terminal too small: %dx%d, need %dx%d", w, h, MIN_W, MIN_H);
        attrset(role_attr(CR_WARNING));
        put_clipped(h / 2, 0, w, msg);
        attrset(A_NORMAL);
        refresh();
        return;
    }
    if (app->mode == MODE_HELP) {
        draw_help(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_LOG) {
        draw_log(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_TABLE) {
        draw_table(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_TORNADO) {
        draw_tornado(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_TRADE) {
        draw_trade(app, h, w);
        refresh();
        return;
    }
    int sw = sheet_width(app, w); /* the sheet; the plots get the rest */
    int body = h - 5;
    app->page = body;
    draw_title(app, w);
    if (app->show_margin)
        draw_margin_plot(app, 1, sw + 1, body, w - sw - 1);
    else
        draw_plots(app, 1, sw + 1, body, w - sw - 1);
    if (app->mode != MODE_PICKER)
        draw_info(app, h - 4, w);
    draw_summary(app, h - 3, w);
    draw_results(app, h - 2, w);
    draw_status(app, h - 1, w);
    draw_sheet(app, 1, body, sw); /* last: it may place the edit cursor */
    if (app->mode == MODE_PROMPT)
        draw_status(app, h - 1, w);
    if (app->mode == MODE_PICKER)
        draw_picker(app, h, w);
    refresh();
}

/* Leave curses.  A terminal without an alternate screen (TERM=vt100 has no
 * smcup/rmcup) keeps whatever was last drawn after endwin, the shell's
 * prompt printed over the sheet: it is cleared first, so the prompt comes
 * back on a clean screen, on its bottom line (where endwin leaves the
 * cursor).  A terminal with one gets back what it showed before. */
static void leave_screen(void)
{
    const char *rmcup = tigetstr("rmcup");
    if (!rmcup || rmcup == (char *)-1 || !rmcup[0]) {
        attrset(A_NORMAL);
        curs_set(1);
        clear();
        refresh();
    }
    endwin();
}

/* ---- the loop ------------------------------------------------------------ */

/* One key, in whatever mode the screen is in; returns the handler's flags. */
static unsigned handle_key(ui_app *app, int ch)
{
    if (ch == KEY_RESIZE)
        return UI_REDRAW;
    if (app->mode == MODE_NORMAL && ui_job_running(app) && ch == 27) {
        /* the loop takes what is done when it ends */
        ui_set_message(app, 0, "stopping %s ...", ui_job_escape(app));
        return UI_REDRAW;
    }
    if (app->mode == MODE_NORMAL || app->mode == MODE_TORNADO)
        app->message[0] = '\0';
    switch (app->mode) {
    case MODE_NORMAL: return ui_dispatch(app, ch);
    case MODE_EDIT:
    case MODE_PROMPT: return ui_line_key(app, ch);
    case MODE_CONFIRM: return ui_confirm_key(app, ch);
    case MODE_PICKER: return ui_picker_key(app, ch);
    case MODE_LOG: return ui_log_key(app, ch);
    case MODE_TORNADO: return ui_tornado_key(app, ch);
    case MODE_HELP:
        if (ch == KEY_DOWN || ch == 'j' || ch == KEY_NPAGE || ch == ' ') {
            app->help_top += ch == KEY_NPAGE || ch == ' ' ? 10 : 1;
            return UI_REDRAW;
        }
        if (ch == KEY_UP || ch == 'k' || ch == KEY_PPAGE) {
            size_t d = ch == KEY_PPAGE ? 10 : 1;
            app->help_top = app->help_top > d ? app->help_top - d : 0;
            return UI_REDRAW;
        }
        break;
    case MODE_TABLE: break;
    case MODE_TRADE: return ui_trade_key(app, ch);
    }
    app->mode = MODE_NORMAL;
    return UI_REDRAW;
}

static int locale_is_utf8(void)
{
    const char *cs = nl_langinfo(CODESET);
    return cs && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0);
}

int ui_need_terminal(void)
{
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fputs("deploysim: the interactive screen needs a terminal; use --batch\n", stderr);
        return 2;
    }
    return 0;
}

int ui_main(const design *d, const char *default_path, int ascii, const char *origin)
{
    static ui_app app; /* large: keep it off the stack */
    diag e = { "" };
    ds_status s;
    SCREEN *scr = NULL;
    int status = 0, caught = 0, saved_recovery = 0;
    char recov[1024], recov_err[1100] = "";

    setlocale(LC_ALL, "");
    setlocale(LC_NUMERIC, "C"); /* files and numbers use "." whatever the locale */
    if ((status = ui_need_terminal()) != 0)
        return status;
    memset(&app, 0, sizeof app);
    /* this session's recovery file: a state folder too long to name is
     * refused now, not found out when the changes could not be saved */
    if (ui_recovery_init(&app.recovery, d->path, time(NULL), (long)getpid()) == -2) {
        fprintf(stderr, "deploysim: %s\n", app.recovery.why);
        return 2;
    }
    if ((s = sheet_init(&app.sh, d, d->path, &e)) != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    app.sh.sweep.by_caller = 1; /* its runs go to the worker (ui_job.h) */
    snprintf(app.default_path, sizeof app.default_path, "%s", default_path ? default_path : "");
    snprintf(app.origin, sizeof app.origin, "%s", origin ? origin : "");
    app.utf8 = !ascii && locale_is_utf8();
    /* the Linux console's font has no braille: its plots are ASCII */
    const char *term = getenv("TERM");
    app.braille = app.utf8 && !(term && strncmp(term, "linux", 5) == 0);
    app.sh.deg = G(&app)->deg; /* the outcome row says ° as the plots do */
    /* every dropped session's recovery file of this design, until it is
       written back (o offers the newest; the log, L, has each) */
    static ui_recovery_name found[UI_RECOVERY_LIST_MAX];
    size_t nfound = ui_recovery_list(&app.recovery, found, UI_RECOVERY_LIST_MAX);
    if (nfound > 0) {
        size_t used = 0;
        recov[0] = '\0';
        for (size_t k = 0; k < nfound && used < sizeof recov; k++) {
            ui_set_message(&app, 0, "recovery file of this design: %s", found[k].path);
            used += (size_t)snprintf(recov + used, sizeof recov - used, "%s%s", k ? ", " : "", found[k].path);
        }
        snprintf(app.recovery_file, sizeof app.recovery_file, "%s", found[0].path);
        if (nfound == 1)
            ui_set_message(&app, 0, "a dropped session's unsaved changes to this design were saved to %s "
                           "(o opens it)", recov);
        else
            ui_set_message(&app, 0, "%zu dropped sessions' unsaved changes to this design were saved: %s "
                           "(o opens the newest; L lists them)", nfound, recov);
    }

    scr = newterm(NULL, stdout, stdin);
    if (!scr) {
        fprintf(stderr, "deploysim: cannot open the terminal (TERM=%s); use --batch\n",
                getenv("TERM") ? getenv("TERM") : "");
        sheet_free(&app.sh);
        return 2;
    }
    if (!tigetstr("cup") || tigetstr("cup") == (char *)-1) {
        endwin();
        delscreen(scr);
        sheet_free(&app.sh);
        fprintf(stderr, "deploysim: the terminal (TERM=%s) cannot position the cursor; use --batch\n",
                getenv("TERM") ? getenv("TERM") : "");
        return 2;
    }
    install_signals();
    cbreak();
    noecho();
    nonl();
    keypad(stdscr, TRUE);
    /* Home/End/F1 as every terminal sends them, whatever TERM says: tmux
     * and screen pass \e[1~ and \e[4~ under xterm-256color and vt100 */
    static const struct { const char *seq; int key; } keys[] = {
        { "\033[1~", KEY_HOME }, { "\033[4~", KEY_END }, { "\033[7~", KEY_HOME }, { "\033[8~", KEY_END },
        { "\033[H", KEY_HOME }, { "\033[F", KEY_END }, { "\033OH", KEY_HOME }, { "\033OF", KEY_END },
        { "\033[5~", KEY_PPAGE }, { "\033[6~", KEY_NPAGE }, { "\033OP", KEY_F(1) }, { "\033[11~", KEY_F(1) },
    };
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
        if (key_defined(keys[k].seq) <= 0)
            define_key(keys[k].seq, keys[k].key);
    set_escdelay(50); /* short, yet an arrow key split over SSH survives */
    timeout(250); /* wake up to notice signals */
    init_colors();
    app.color = g_color;

    unsigned flags = UI_RERUN;
    int fast_errs = 0; /* getch's ERRs in a row at once (terminal_gone) */
    for (;;) {
        if ((flags & UI_RERUN) == UI_RERUN) {
            /* the design's runs go to the worker: however long they take,
               the loop goes on handling keys and signals */
            flags |= ui_rerun_start(&app);
            ui_log_new_warnings(&app);
            ui_sweep_follow(&app); /* the sweep's runs, when the view needs them */
            ui_tornado_follow(&app); /* the tornado's, the same */
        }
        if (flags & UI_REDRAW)
            draw(&app);
        flags = UI_NONE;
        timeout(ui_job_running(&app) ? 20 : 250); /* wake up to notice signals, and jobs done */
        double t_wait = mono_s();
        int ch = getch();
        if (ch == ERR && !g_signal && terminal_gone(mono_s() - t_wait, &fast_errs))
            g_signal = SIGHUP;
        else if (ch != ERR)
            fast_errs = 0;
        if (g_signal) {
            /* Ctrl-C, SIGTERM, SIGHUP: leave at once, restoring the
             * terminal; unsaved changes go to the recovery file first,
             * then the background work is stopped */
            caught = g_signal;
            if (app.sh.modified) {
                if (ui_recovery_write(&app.recovery, &app.sh.d, &e) == DS_OK)
                    saved_recovery = 1;
                else
                    snprintf(recov_err, sizeof recov_err, "%s", e.msg);
            }
            status = 128 + caught;
            break;
        }
        if (ui_job_running(&app))
            flags |= ui_job_poll(&app);
        if (ch == ERR)
            continue;
        flags |= handle_key(&app, ch);
        /* keys typed ahead (a held key, a paste) are taken together, so
         * that they cost one rerun and one redraw, not one each */
        timeout(0);
        while (!(flags & UI_QUIT) && !g_signal && (ch = getch()) != ERR)
            flags |= handle_key(&app, ch);
        if (flags & UI_QUIT)
            break;
    }
    /* the terminal first, then the work: every run stops within a few
       steps (the jobs' stop hook), and one that does not is not waited
       for long (the process ends with it) */
    leave_screen();
    char unfinished[1024] = ""; /* the work under way, said on the way out */
    if (ui_job_running(&app))
        ui_job_status(&app, unfinished, sizeof unfinished);
    ui_job_stop(&app, 150);
    delscreen(scr);
    if (app.mode == MODE_PICKER)
        ui_picker_close(&app);
    sheet_free(&app.sh);
    sheet_trade_free(&app.trade);
    /* never a silent exit: say what became of the changes */
    if (caught && saved_recovery)
        fprintf(stderr, "deploysim: %s: unsaved changes were written to %s\n", strsignal(caught),
                app.recovery.path);
    else if (caught && recov_err[0])
        fprintf(stderr, "deploysim: %s: unsaved changes could NOT be saved: %s\n", strsignal(caught), recov_err);
    else if (caught)
        fprintf(stderr, "deploysim: %s: no unsaved changes\n", strsignal(caught));
    if (unfinished[0]) {
        /* without the key hints: nothing is left to stop */
        for (char *hint = strstr(unfinished, " ... (Esc"); hint; hint = strstr(hint + 4, " ... (Esc")) {
            char *end = strchr(hint, ')');
            const char *rest = end ? end + 1 : hint + strlen(hint);
            memmove(hint + 4, rest, strlen(rest) + 1);
        }
        fprintf(stderr, "deploysim: stopped unfinished: %s\n", unfinished);
    }
    return status;
}
