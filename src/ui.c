/* SPDX-License-Identifier: MIT */
/* ui: the terminal: setup and restore, signals, the main loop (the only
 * place that draws) and the drawing of the sheet, the summary, info and
 * status lines; the plots are ui_plots', the views over the whole screen
 * ui_overlay's, what they all draw with ui_paint's. */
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
#include "sheet_row.h"
#include "textwrap.h"
#include "utf8.h"
#include "ui_job.h"
#include "ui_keys.h"
#include "ui_overlay.h"
#include "ui_paint.h"
#include "ui_plots.h"
#include "ui_picker.h"
#include "ui_sweep.h"
#include "ui_tornado.h"
#include "units.h"
#include "design_read.h"
#include "design_write.h"

#define MIN_W 60
#define MIN_H 16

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

/* A label S in at most W cells from (Y, X), as put_clipped, but a label
 * that does not fit ends in '~' (so that two cut names never read alike);
 * returns the cells drawn. */
static int put_cut(int y, int x, int w, const char *s)
{
    size_t len = strlen(s);
    if (w < 1 || utf8_cells(s, len) <= w)
        return ui_paint_clipped(y, x, w, s);
    int used;
    size_t n = utf8_fit(s, len, w - 1, &used);
    mvaddnstr(y, x, s, (int)n);
    mvaddstr(y, x + used, "~");
    return used + 1;
}

/* Draw the line editor's text in W cells at (Y, X), scrolled so that the
 * cursor shows; returns the cursor's column. */
static int put_line(const ui_app_line *l, int y, int x, int w)
{
    size_t start = 0;
    while (start < l->pos && ui_paint_cells(l->buf + start, l->pos - start) >= w) {
        start++;
        while (start < l->pos && ((unsigned char)l->buf[start] & 0xC0) == 0x80)
            start++;
    }
    mvhline(y, x, ' ', w);
    ui_paint_clipped(y, x, w, l->buf + start);
    return x + ui_paint_cells(l->buf + start, l->pos - start);
}

static void draw_title(ui_app *app, int w)
{
    char left[UTF8_ESCAPED_MAX(sizeof app->sh.path) + 64], right[64], shown[UTF8_ESCAPED_MAX(sizeof app->sh.path)];
    char from[sizeof app->origin + 32];
    snprintf(from, sizeof from, "(new design: %s)", app->origin);
    const char *name = app->sh.path[0] ? utf8_escape(app->sh.path, shown, sizeof shown)
                     : app->origin[0] ? utf8_escape(from, shown, sizeof shown) : "(new design)";
    snprintf(left, sizeof left, " deploysim  %s%s%s", name, app->sh.modified ? "  " : "",
             app->sh.modified ? ui_paint_glyphs(app)->modified : "");
    snprintf(right, sizeof right, "? help  q quit ");
    attrset(ui_paint_attr(UI_PAINT_TITLE));
    mvhline(0, 0, ' ', w);
    ui_paint_clipped(0, 0, w, left);
    int rl = (int)strlen(right);
    if (ui_paint_cells(left, strlen(left)) + rl + 2 < w)
        mvaddstr(0, w - rl, right);
    attrset(A_NORMAL);
}

/* The sheet's width for a terminal W wide: room for labels, values and
 * units, and more for long text values on a wide terminal. */
static int sheet_width(const ui_app *app, int w)
{
    int label_w = 0;
    for (size_t r = 0; r < app->sh.nrows; r++) {
        char label[96];
        sheet_row_text(&app->sh, &app->sh.rows[r], label, sizeof label, NULL, 0, NULL, 0);
        int l = ui_paint_cells(label, strlen(label));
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
        if (s->rows[r].kind != ROW_GROUP && ui_paint_cells(label, strlen(label)) > label_w)
            label_w = ui_paint_cells(label, strlen(label));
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
        wlines += ui_paint_wrapped_rows(w, "! ", s->warnings.msg[k]);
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
    const int is_stale = ui_paint_stale(app); /* the results, the verdicts: of the design before */
    for (size_t r = app->top; r < s->nrows && row_y < y0 + h; r++, row_y++) {
        const sheet_row *row = &s->rows[r];
        char label[96], value[160], unit[32];
        sheet_row_text(s, row, label, sizeof label, NULL, 0, unit, sizeof unit);
        if (row->kind == ROW_GROUP) {
            attrset(ui_paint_attr(UI_PAINT_HEADING));
            int lw = put_cut(row_y, 0, w, label);
            if (is_stale && r + 1 < s->nrows && s->rows[r + 1].kind == ROW_RESULT && lw + 2 < w) {
                attrset(ui_paint_attr(UI_PAINT_STALE));
                put_cut(row_y, lw + 1, w - lw - 1, "(" UI_PAINT_STALE_TAG ")");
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
        ui_paint_role cr = derived ? UI_PAINT_DERIVED : row->kind == ROW_RESULT ? UI_PAINT_RESULT : UI_PAINT_NORMAL;
        const run_req *req = row->kind == ROW_REQUIREMENT ? sheet_requirement(s, row) : NULL;
        /* a verdict: a requirement's, or a worst case's / Monte Carlo's */
        enum sheet_verdict verdict = req ? (req->pass ? VERDICT_PASS : VERDICT_FAIL)
                                   : row->kind == ROW_TOLERANCE ? sheet_tol_row_verdict(sheet_tol_shown(s), row->id)
                                                                : VERDICT_NONE;
        if (is_stale && row->kind == ROW_REQUIREMENT)
            verdict = VERDICT_NONE; /* the limit is this design's; a verdict would be the one before's */
        if (verdict != VERDICT_NONE)
            cr = verdict == VERDICT_PASS ? UI_PAINT_PASS : UI_PAINT_FAIL; /* ELSEWHERE too */
        if (is_stale && row->kind == ROW_RESULT)
            cr = UI_PAINT_STALE;
        int is_cursor = (r == s->cursor);
        attrset(ui_paint_attr(is_cursor ? UI_PAINT_CURSOR : cr));
        mvhline(row_y, 0, ' ', w);
        put_cut(row_y, 2, label_w, label);
        if (is_cursor && app->mode == MODE_EDIT) {
            cursor_y = row_y;
            cursor_x = put_line(&app->line, row_y, vx, w - vx);
        } else if (is_text) {
            ui_paint_clipped(row_y, vx, w - vx, value);
        } else {
            /* right-aligned; a number too wide even with one digit runs
             * left into the label's space rather than lose its exponent */
            int vl = ui_paint_cells(value, strlen(value));
            int x = vx + value_w - vl;
            if (x < 2) x = 2;
            ui_paint_clipped(row_y, x, vl, value);
            ui_paint_clipped(row_y, vx + value_w + 1, unit_w, unit);
        }
        if (s->warned[r]) {
            attrset(ui_paint_attr(UI_PAINT_WARNING));
            mvaddstr(row_y, 0, ui_paint_glyphs(app)->warn);
        } else if (verdict != VERDICT_NONE) { /* the glyph says it without colour */
            attrset(ui_paint_attr(is_cursor ? UI_PAINT_CURSOR : cr));
            mvaddstr(row_y, 0, verdict == VERDICT_PASS ? ui_paint_glyphs(app)->pass
                               : verdict == VERDICT_ELSEWHERE ? ui_paint_glyphs(app)->warn : ui_paint_glyphs(app)->fail);
        } else if (derived) {
            mvaddstr(row_y, 0, "=");
        }
        attrset(A_NORMAL);
    }
    /* the warnings stay visible under the results, in full */
    size_t skip = app->top > s->nrows ? app->top - s->nrows : 0;
    for (size_t k = 0; k < s->warnings.n && row_y < y0 + h; k++) {
        attrset(ui_paint_attr(UI_PAINT_WARNING));
        char prefix[8];
        snprintf(prefix, sizeof prefix, "%s ", ui_paint_glyphs(app)->warn);
        int need = ui_paint_wrapped_rows(w, "! ", s->warnings.msg[k]);
        if (skip >= (size_t)need) {
            skip -= (size_t)need;
            continue;
        }
        row_y += ui_paint_wrapped(row_y, 0, w, y0 + h - row_y, prefix, s->warnings.msg[k]);
        attrset(A_NORMAL);
    }
    attrset(A_NORMAL);
    /* say when there is more above or below: in the blank column between
     * the sheet and the plots, over no label, value or unit */
    attrset(ui_paint_attr(UI_PAINT_HEADING));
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
    ui_paint_clipped(y, 0, w, buf);
}

static void draw_summary(ui_app *app, int y, int w)
{
    const sheet *s = &app->sh;
    const run_case *c = &s->cases[0];
    const model_result *r = &c->run.model;
    const ui_paint_glyph_row *gl = ui_paint_glyphs(app);
    field f[10];
    size_t n = 0;
    char a[32], b[32];
    memset(f, 0, sizeof f);
    /* the verdict leads, as a glyph too (NO_COLOR) */
    enum sheet_verdict verdict = sheet_verdict(s);
    ui_paint_num(a, sizeof a, design_get(&s->d, S_CIRCUIT_REXT));
    snprintf(f[n].text, sizeof f[n].text, "%s%sR_ext %s %s", verdict == VERDICT_PASS ? gl->pass
             : verdict == VERDICT_FAIL ? gl->fail : "", verdict == VERDICT_NONE ? "" : " ", a, gl->ohm),
        f[n++].prio = 0;
    if (s->runs_pending) {
        /* nothing of the design before is shown as this one's */
        snprintf(f[n].text, sizeof f[n].text, "running the design ..."), f[n++].prio = 0;
        snprintf(f[n].text, sizeof f[n].text, "%s model", model_kind_name(s->used)), f[n++].prio = 3;
        attrset(ui_paint_attr(UI_PAINT_SUMMARY));
        mvhline(y, 0, ' ', w);
        put_fields(y, w, f, n, gl->sep);
        attrset(A_NORMAL);
        return;
    }
    if (s->ncases == 0 || c->status != DS_OK) {
        snprintf(f[n].text, sizeof f[n].text, "%s", c->status == DS_ERR_INTERRUPTED ? "stopped: no result"
                 : "solver failed"), f[n++].prio = 0;
    } else if (r->deployed) {
        ui_paint_num(a, sizeof a, r->deploy_time);
        snprintf(f[n].text, sizeof f[n].text, "deploy %s s", a), f[n++].prio = 0;
        ui_paint_num(a, sizeof a, r->latch_speed / UNITS_DEG);
        snprintf(f[n].text, sizeof f[n].text, "latch %s %s", a, gl->deg_s), f[n++].prio = 1;
    } else {
        sheet_outcome_text(r, gl->deg, f[n].text, sizeof f[n].text), f[n++].prio = 0;
        ui_paint_num(b, sizeof b, r->final_time);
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
        ui_paint_num(a, sizeof a, r->peak_speed / UNITS_DEG);
        snprintf(f[n].text, sizeof f[n].text, "peak %s %s", a, gl->deg_s), f[n++].prio = 2;
        if (r->latch_compliant) { /* the lock-up (issue 18) */
            ui_paint_num(a, sizeof a, run_latch_reached(r) ? r->latch_peak_torque : NAN);
            ui_paint_num(b, sizeof b, r->gear_peak_torque);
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
    attrset(ui_paint_attr(verdict == VERDICT_PASS ? UI_PAINT_PASS : verdict == VERDICT_FAIL ? UI_PAINT_FAIL : UI_PAINT_SUMMARY));
    mvhline(y, 0, ' ', w);
    put_fields(y, w, f, n, gl->sep);
    attrset(A_NORMAL);
}

/* The results pane: damping, latch energy, peak current, warnings. */
static void draw_results(ui_app *app, int y, int w)
{
    const sheet *s = &app->sh;
    const run_case *c = &s->cases[0];
    const model_result *r = &c->run.model;
    const ui_paint_glyph_row *gl = ui_paint_glyphs(app);
    /* while the design runs again, its run's figures are not shown (as in
       the summary): ζ and the period follow the change at once */
    int ok = s->ncases > 0 && c->status == DS_OK && !ui_paint_stale(app);
    field f[8];
    size_t n = 0;
    char a[32], b[32];
    memset(f, 0, sizeof f);
    double per, decay;
    const char *z = app->utf8 ? "\xce\xb6" : "zeta";
    ui_paint_num(a, sizeof a, s->derived.zeta);
    if (sheet_underdamped(s, &per, &decay)) {
        ui_paint_num(b, sizeof b, per);
        snprintf(f[n].text, sizeof f[n].text, "%s %s underdamped", z, a), f[n++].prio = 0;
        snprintf(f[n].text, sizeof f[n].text, "period %s s", b), f[n++].prio = 4;
    } else {
        snprintf(f[n].text, sizeof f[n].text, "%s %s %s", z, a, s->derived.zeta > 1 ? "overdamped" : "critical"),
            f[n++].prio = 0;
    }
    if (ok) {
        if (r->deployed)
            ui_paint_num(a, sizeof a, r->latch_ke);
        snprintf(f[n].text, sizeof f[n].text, "latch KE %s%s", r->deployed ? a : "-", r->deployed ? " J" : ""),
            f[n++].prio = 1;
        ui_paint_num(a, sizeof a, r->peak_current);
        snprintf(f[n].text, sizeof f[n].text, "peak I %s A", a), f[n++].prio = 2;
        ui_paint_num(a, sizeof a, r->e_external);
        snprintf(f[n].text, sizeof f[n].text, "E(R_ext) %s J", a), f[n++].prio = 5;
    }
    if (s->warnings.n)
        snprintf(f[n].text, sizeof f[n].text, "%s %zu warning%s", gl->warn, s->warnings.n,
                 s->warnings.n == 1 ? "" : "s"), f[n++].prio = 0;
    else
        snprintf(f[n].text, sizeof f[n].text, "no warnings"), f[n++].prio = 3;
    if (s->warnings.n)
        snprintf(f[n].text, sizeof f[n].text, "L lists them"), f[n++].prio = 3;
    attrset(ui_paint_attr(s->warnings.n ? UI_PAINT_WARNING : UI_PAINT_NORMAL));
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
        const char *was = ui_paint_stale(app) ? UI_PAINT_STALE_TAG ": " : ""; /* the trace is the design before's */
        ui_paint_num(t, sizeof t, app->cursor_t);
        if (ui_plots_trace_at(&s->cases[0].trace, app->cursor_t, &th, &om, &cur)) {
            ui_paint_num(a, sizeof a, th / UNITS_DEG);
            ui_paint_num(b, sizeof b, om / UNITS_DEG);
            ui_paint_num(c, sizeof c, cur);
            snprintf(buf, sizeof buf, " %scursor t %s s%s%s %s%s%s%s %s %s%si %s A   ([ ] move, Esc hides)", was, t,
                     ui_paint_glyphs(app)->sep, app->utf8 ? "\xce\xb8" : "theta", a, ui_paint_glyphs(app)->deg, ui_paint_glyphs(app)->sep,
                     app->utf8 ? "\xcf\x89" : "omega", b, ui_paint_glyphs(app)->deg_s, ui_paint_glyphs(app)->sep, c);
        } else {
            snprintf(buf, sizeof buf, " %scursor t %s s: after the run ended   ([ ] move, Esc hides)", was, t);
        }
        attrset(ui_paint_attr(ui_paint_stale(app) ? UI_PAINT_STALE : UI_PAINT_HEADING));
        ui_paint_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    buf[0] = ' ';
    /* a result's line while the design runs again: the one before's */
    int old = app->mode != MODE_EDIT && ui_paint_stale(app) && s->rows[s->cursor].kind == ROW_RESULT;
    size_t at = old ? (size_t)snprintf(buf, sizeof buf, " " UI_PAINT_STALE_TAG ": ") - 1 : 0;
    if (app->mode == MODE_EDIT)
        edit_hint(app, buf + 1, sizeof buf - 1);
    else
        sheet_row_info(s, &s->rows[s->cursor], buf + 1 + at, sizeof buf - 1 - at);
    attrset(ui_paint_attr(app->mode == MODE_EDIT ? UI_PAINT_HEADING : old ? UI_PAINT_STALE : UI_PAINT_DERIVED));
    ui_paint_clipped(y, 0, w, buf);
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
            attrset(ui_paint_attr(app->message_is_error ? UI_PAINT_ERROR : UI_PAINT_NORMAL));
            int n = textwrap_count(app->message, w);
            if (n > 3) n = 3;
            for (int k = 0; k < n; k++)
                mvhline(y - n + k, 0, ' ', w);
            ui_paint_wrapped(y - n, 0, w, n, "", app->message);
        }
        attrset(ui_paint_attr(UI_PAINT_HEADING));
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
        attrset(ui_paint_attr(UI_PAINT_WARNING));
        ui_paint_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    if (!app->message[0] && ui_job_running(app)) {
        ui_job_status(app, buf, sizeof buf);
        attrset(ui_paint_attr(UI_PAINT_HEADING));
        ui_paint_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    if (app->message[0]) {
        /* a long message takes the lines above, wrapped at word boundaries,
         * in full (up to 4 lines; L shows it again) */
        attrset(ui_paint_attr(app->message_is_error ? UI_PAINT_ERROR : UI_PAINT_NORMAL));
        int n = textwrap_count(app->message, w);
        if (n > 4) n = 4;
        for (int k = 0; k < n; k++)
            mvhline(y - n + 1 + k, 0, ' ', w);
        ui_paint_wrapped(y - n + 1, 0, w, n, "", app->message);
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

/* The tornado view (T): its grid between the title and the status line. */
static void draw_tornado(ui_app *app, int h, int w)
{
    char busy[96];
    plot_grid g = { 0, 0, NULL };
    ui_job_tornado_progress(app, busy, sizeof busy);
    ui_tornado_state st = { ui_job_tornado_current(app), busy, app->utf8, 0 };
    attrset(ui_paint_attr(UI_PAINT_TITLE));
    mvhline(0, 0, ' ', w);
    ui_paint_clipped(0, 0, w, " deploysim  tornado  (Tab quantity, +/- R_ext, u undo, Up/Down scroll, Esc/q back)");
    attrset(A_NORMAL);
    if (plot_grid_init(&g, w, h - 2) == PLOT_OK) {
        size_t rows = ui_tornado_rows(&g), n = app->sens.r.nkeys;
        if (app->sens_top + rows > n) /* scrolled no further than the last key */
            app->sens_top = n > rows ? n - rows : 0;
        st.top = app->sens_top;
        ui_tornado_render(&app->sens, sheet_sens_quantity(&app->sens.r, (sens_qty)app->sens_q), &st, &g);
        ui_paint_grid(&g, 1, 0, !ui_job_tornado_current(app));
    }
    plot_grid_free(&g);
    if (app->message[0] || ui_job_running(app)) {
        draw_status(app, h - 1, w);
        return;
    }
    attrset(ui_paint_attr(UI_PAINT_NORMAL));
    ui_paint_clipped(h - 1, 0, w, " Tab/Shift-Tab quantity  +/- R_ext  u undo  Up/Down scroll  Esc/q back to the sheet");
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
        attrset(ui_paint_attr(UI_PAINT_WARNING));
        ui_paint_clipped(h / 2, 0, w, msg);
        attrset(A_NORMAL);
        refresh();
        return;
    }
    if (app->mode == MODE_HELP) {
        ui_overlay_help(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_LOG) {
        ui_overlay_log(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_TABLE) {
        ui_overlay_table(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_TORNADO) {
        draw_tornado(app, h, w);
        refresh();
        return;
    }
    if (app->mode == MODE_TRADE) {
        ui_overlay_trade(app, h, w);
        refresh();
        return;
    }
    int sw = sheet_width(app, w); /* the sheet; the plots get the rest */
    int body = h - 5;
    app->page = body;
    draw_title(app, w);
    if (app->show_margin)
        ui_plots_margins(app, 1, sw + 1, body, w - sw - 1);
    else
        ui_plots_draw(app, 1, sw + 1, body, w - sw - 1);
    if (app->mode != MODE_PICKER)
        draw_info(app, h - 4, w);
    draw_summary(app, h - 3, w);
    draw_results(app, h - 2, w);
    draw_status(app, h - 1, w);
    draw_sheet(app, 1, body, sw); /* last: it may place the edit cursor */
    if (app->mode == MODE_PROMPT)
        draw_status(app, h - 1, w);
    if (app->mode == MODE_PICKER)
        ui_overlay_picker(app, h, w);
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
        ui_app_set_message(app, 0, "stopping %s ...", ui_job_escape(app));
        return UI_REDRAW;
    }
    if (app->mode == MODE_NORMAL || app->mode == MODE_TORNADO)
        app->message[0] = '\0';
    switch (app->mode) {
    case MODE_NORMAL: return ui_keys_dispatch(app, ch);
    case MODE_EDIT:
    case MODE_PROMPT: return ui_keys_line(app, ch);
    case MODE_CONFIRM: return ui_keys_confirm(app, ch);
    case MODE_PICKER: return ui_picker_key(app, ch);
    case MODE_LOG: return ui_keys_log(app, ch);
    case MODE_TORNADO: return ui_keys_tornado(app, ch);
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
    case MODE_TRADE: return ui_keys_trade(app, ch);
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

/* Every dropped session's recovery file of this design, until it is
 * written back (o offers the newest; the log, L, has each). */
static void say_recovery_files(ui_app *app)
{
    static ui_recovery_name found[UI_RECOVERY_LIST_MAX];
    char recov[1024];
    size_t nfound = ui_recovery_list(&app->recovery, found, UI_RECOVERY_LIST_MAX);
    if (nfound == 0)
        return;
    size_t used = 0;
    recov[0] = '\0';
    for (size_t k = 0; k < nfound && used < sizeof recov; k++) {
        ui_app_set_message(app, 0, "recovery file of this design: %s", found[k].path);
        used += (size_t)snprintf(recov + used, sizeof recov - used, "%s%s", k ? ", " : "", found[k].path);
    }
    snprintf(app->recovery_file, sizeof app->recovery_file, "%s", found[0].path);
    if (nfound == 1)
        ui_app_set_message(app, 0, "a dropped session's unsaved changes to this design were saved to %s "
                       "(o opens it)", recov);
    else
        ui_app_set_message(app, 0, "%zu dropped sessions' unsaved changes to this design were saved: %s "
                       "(o opens the newest; L lists them)", nfound, recov);
}

/* The terminal in curses' hands (*SCR), its keys and colours, the signals
 * caught: 0, or 2 with a message (no such terminal, or one that cannot
 * position the cursor). */
static int open_terminal(SCREEN **scr)
{
    *scr = newterm(NULL, stdout, stdin);
    if (!*scr) {
        fprintf(stderr, "deploysim: cannot open the terminal (TERM=%s); use --batch\n",
                getenv("TERM") ? getenv("TERM") : "");
        return 2;
    }
    if (!tigetstr("cup") || tigetstr("cup") == (char *)-1) {
        endwin();
        delscreen(*scr);
        *scr = NULL;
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
    ui_paint_init();
    return 0;
}

/* What became of a session ended by a signal. */
typedef struct ui_ending {
    int caught;                 /* the signal, or 0                          */
    int saved_recovery;         /* the unsaved changes went to the recovery file */
    char recov_err[1100];       /* else why they could not                   */
} ui_ending;

/* The loop: keys, signals, the jobs' results, until q or a signal.
 * Returns the exit status. */
static int run_loop(ui_app *app, ui_ending *end)
{
    diag e = { "" };
    unsigned flags = UI_RERUN;
    int fast_errs = 0; /* getch's ERRs in a row at once (terminal_gone) */
    for (;;) {
        if ((flags & UI_RERUN) == UI_RERUN) {
            /* the design's runs go to the worker: however long they take,
               the loop goes on handling keys and signals */
            flags |= ui_job_rerun_start(app);
            ui_app_log_new_warnings(app);
            ui_job_sweep_follow(app); /* the sweep's runs, when the view needs them */
            ui_job_tornado_follow(app); /* the tornado's, the same */
        }
        if (flags & UI_REDRAW)
            draw(app);
        flags = UI_NONE;
        timeout(ui_job_running(app) ? 20 : 250); /* wake up to notice signals, and jobs done */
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
            end->caught = g_signal;
            if (app->sh.modified) {
                if (ui_recovery_write(&app->recovery, &app->sh.d, &e) == DS_OK)
                    end->saved_recovery = 1;
                else
                    snprintf(end->recov_err, sizeof end->recov_err, "%s", e.msg);
            }
            return 128 + end->caught;
        }
        if (ui_job_running(app))
            flags |= ui_job_poll(app);
        if (ch == ERR)
            continue;
        flags |= handle_key(app, ch);
        /* keys typed ahead (a held key, a paste) are taken together, so
         * that they cost one rerun and one redraw, not one each */
        timeout(0);
        while (!(flags & UI_QUIT) && !g_signal && (ch = getch()) != ERR)
            flags |= handle_key(app, ch);
        if (flags & UI_QUIT)
            return 0;
    }
}

/* Never a silent exit: say what became of the changes, and the work that
 * was under way (UNFINISHED, without the key hints: nothing is left to
 * stop). */
static void say_ending(const ui_app *app, const ui_ending *end, char *unfinished)
{
    if (end->caught && end->saved_recovery)
        fprintf(stderr, "deploysim: %s: unsaved changes were written to %s\n", strsignal(end->caught),
                app->recovery.path);
    else if (end->caught && end->recov_err[0])
        fprintf(stderr, "deploysim: %s: unsaved changes could NOT be saved: %s\n", strsignal(end->caught),
                end->recov_err);
    else if (end->caught)
        fprintf(stderr, "deploysim: %s: no unsaved changes\n", strsignal(end->caught));
    if (unfinished[0]) {
        for (char *hint = strstr(unfinished, " ... (Esc"); hint; hint = strstr(hint + 4, " ... (Esc")) {
            char *close = strchr(hint, ')');
            const char *rest = close ? close + 1 : hint + strlen(hint);
            memmove(hint + 4, rest, strlen(rest) + 1);
        }
        fprintf(stderr, "deploysim: stopped unfinished: %s\n", unfinished);
    }
}

int ui_main(const design *d, const char *default_path, int ascii, const char *origin)
{
    static ui_app app; /* large: keep it off the stack */
    diag e = { "" };
    ds_status s;
    SCREEN *scr = NULL;
    ui_ending end = { 0, 0, "" };
    int status;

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
    app.sh.deg = ui_paint_glyphs(&app)->deg; /* the outcome row says ° as the plots do */
    say_recovery_files(&app);

    if ((status = open_terminal(&scr)) != 0) {
        sheet_free(&app.sh);
        return status;
    }
    app.color = ui_paint_has_color();
    status = run_loop(&app, &end);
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
    sheet_select_free(&app.trade);
    say_ending(&app, &end, unfinished);
    return status;
}
