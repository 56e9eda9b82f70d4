/* ui: the terminal: setup and restore, signals, colours as roles, and
 * drawing of the sheet, the plots, the summary and status lines.  The main
 * loop is the only place that draws. */
#include "ui.h"

#include <curses.h>
#include <errno.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <term.h>
#include <time.h>
#include <unistd.h>

#include "margin.h"
#include "plot.h"
#include "units.h"

#define MIN_W 60
#define MIN_H 16

/* ---- colours are roles, mapped by a scheme ---------------------------- */

enum color_role {
    CR_NORMAL, CR_TITLE, CR_HEADING, CR_CURSOR, CR_DERIVED, CR_RESULT, CR_WARNING,
    CR_ERROR, CR_AXIS, CR_TICK, CR_REFLINE, CR_LEGEND, CR_CURRENT, CR_PASS, CR_FAIL, CR_SERIES0,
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
        [CR_PASS] = { COLOR_GREEN, -1, A_NORMAL },
        [CR_FAIL] = { COLOR_RED, -1, A_BOLD },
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
        [CR_DERIVED] = { -1, -1, A_NORMAL },
        [CR_RESULT] = { -1, -1, A_BOLD },
        [CR_WARNING] = { -1, -1, A_BOLD },
        [CR_ERROR] = { -1, -1, A_BOLD | A_UNDERLINE },
        [CR_AXIS] = { -1, -1, A_NORMAL },
        [CR_TICK] = { -1, -1, A_NORMAL },
        [CR_REFLINE] = { -1, -1, A_NORMAL },
        [CR_LEGEND] = { -1, -1, A_NORMAL },
        [CR_CURRENT] = { -1, -1, A_BOLD },
        [CR_PASS] = { -1, -1, A_NORMAL },
        [CR_FAIL] = { -1, -1, A_BOLD },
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
    default:
        if (r >= PLOT_ROLE_SERIES0 && r <= PLOT_ROLE_SERIES_LAST)
            return (enum color_role)(CR_SERIES0 + (r - PLOT_ROLE_SERIES0));
        return CR_NORMAL;
    }
}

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

/* ---- recovery file ------------------------------------------------------ */

static int recovery_path(char *buf, size_t len, int make_dirs)
{
    const char *state = getenv("XDG_STATE_HOME");
    const char *home = getenv("HOME");
    char dir[900];
    if (state && state[0] == '/')
        snprintf(dir, sizeof dir, "%s/deploysim", state);
    else if (home && home[0])
        snprintf(dir, sizeof dir, "%s/.local/state/deploysim", home);
    else
        return -1;
    if (make_dirs) {
        /* mkdir -p */
        for (char *p = dir + 1; *p; p++) {
            if (*p == '/') {
                *p = '\0';
                mkdir(dir, 0700);
                *p = '/';
            }
        }
        if (mkdir(dir, 0700) != 0 && errno != EEXIST)
            return -1;
    }
    snprintf(buf, len, "%s/recovery.cfg", dir);
    return 0;
}

/* ---- drawing -------------------------------------------------------------- */

/* Cells taken by the first N bytes of UTF-8 text S (one per character). */
static int cells(const char *s, size_t n)
{
    int c = 0;
    for (size_t i = 0; i < n && s[i]; i++)
        if (((unsigned char)s[i] & 0xC0) != 0x80)
            c++;
    return c;
}

static void put_clipped(int y, int x, int w, const char *s)
{
    /* count characters so that UTF-8 text is cut at a cell boundary, and
     * never step past the end of a string cut inside a character */
    int ncells = 0;
    const char *p = s;
    while (*p && ncells < w) {
        p++;
        while (((unsigned char)*p & 0xC0) == 0x80)
            p++;
        ncells++;
    }
    mvaddnstr(y, x, s, (int)(p - s));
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
    char left[1200], right[64];
    const char *name = app->sh.path[0] ? app->sh.path : "(new design)";
    snprintf(left, sizeof left, " deploysim  %s%s%s", name, app->sh.modified ? "  " : "",
             app->sh.modified ? G(app)->modified : "");
    snprintf(right, sizeof right, "? help  q quit ");
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    put_clipped(0, 0, w, left);
    int rl = (int)strlen(right);
    if ((int)strlen(left) + rl + 2 < w)
        mvaddstr(0, w - rl, right);
    attrset(A_NORMAL);
}

static void draw_sheet(ui_app *app, int y0, int h, int w)
{
    sheet *s = &app->sh;
    int unit_w = 9, value_w = 9;
    int label_w = w - unit_w - value_w - 3;
    if (label_w < 8) label_w = 8;
    /* keep the cursor visible, with a heading above it when possible */
    if (s->cursor < app->top + 1)
        app->top = s->cursor > 0 ? s->cursor - 1 : 0;
    if (s->cursor >= app->top + (size_t)h)
        app->top = s->cursor - (size_t)h + 1;
    /* on the last value, show what lies below it: derived rows, results and
     * warnings (as far as the cursor stays on screen) */
    size_t last = s->nrows;
    while (last > 0 && s->rows[last - 1].kind != ROW_SETTING)
        last--;
    if (last > 0 && s->cursor == last - 1) {
        size_t total = s->nrows + 2 * s->warnings.n;
        size_t want = total > (size_t)h ? total - (size_t)h : 0;
        if (want > s->cursor) want = s->cursor;
        if (want > app->top) app->top = want;
    }
    int cursor_y = -1, cursor_x = 0;
    int row_y = y0;
    for (size_t r = app->top; r < s->nrows && row_y < y0 + h; r++, row_y++) {
        const sheet_row *row = &s->rows[r];
        char label[96], value[128], unit[32];
        sheet_row_text(s, row, label, sizeof label, value, sizeof value, unit, sizeof unit);
        if (row->kind == ROW_GROUP) {
            attrset(role_attr(CR_HEADING));
            put_clipped(row_y, 0, w, label);
            attrset(A_NORMAL);
            continue;
        }
        /* formulas, and values derived from datasheet figures, look alike */
        int derived = row->kind == ROW_DERIVED ||
                      (row->kind == ROW_SETTING && design_derivation(&s->d, (settings_id)row->id, NULL, 0));
        enum color_role cr = derived ? CR_DERIVED : row->kind == ROW_RESULT ? CR_RESULT : CR_NORMAL;
        const study_req *req = row->kind == ROW_REQUIREMENT ? sheet_requirement(s, row) : NULL;
        if (req)
            cr = req->pass ? CR_PASS : CR_FAIL;
        int is_cursor = (r == s->cursor);
        attrset(role_attr(is_cursor ? CR_CURSOR : cr));
        mvhline(row_y, 0, ' ', w);
        if (req) /* the glyph says it without colour */
            mvaddstr(row_y, 0, req->pass ? G(app)->pass : G(app)->fail);
        put_clipped(row_y, 1, label_w, label);
        int vx = 1 + label_w + 1;
        if (is_cursor && app->mode == MODE_EDIT) {
            cursor_y = row_y;
            cursor_x = put_line(&app->line, row_y, vx, w - vx);
        } else {
            int vl = (int)strlen(value);
            if (row->kind == ROW_SETTING && settings_table[row->id].type == SET_TEXT) {
                put_clipped(row_y, vx, value_w + 1 + unit_w, value);
            } else {
                put_clipped(row_y, vx + (vl < value_w ? value_w - vl : 0), value_w, value);
                put_clipped(row_y, vx + value_w + 1, unit_w, unit);
            }
        }
        attrset(A_NORMAL);
    }
    /* the physics warnings stay visible under the results */
    for (size_t k = 0; k < s->warnings.n && row_y < y0 + h; k++) {
        const char *m = s->warnings.msg[k];
        attrset(role_attr(CR_WARNING));
        size_t len = strlen(m);
        size_t off = 0;
        int first = 1;
        while (off < len && row_y < y0 + h) {
            int cw = w - 2;
            char line[400];
            snprintf(line, sizeof line, "%s%.*s", first ? G(app)->warn : " ", cw, m + off);
            put_clipped(row_y++, 0, w, line);
            off += (size_t)cw;
            first = 0;
        }
        attrset(A_NORMAL);
    }
    if (cursor_y >= 0) {
        move(cursor_y, cursor_x);
        curs_set(1);
    }
}

/* Copy a plot grid to the screen at (y0, x0). */
static void blit(const plot_grid *g, int y0, int x0)
{
    for (int y = 0; y < g->height; y++) {
        for (int x = 0; x < g->width; x++) {
            const plot_cell *c = plot_grid_cell(g, x, y);
            if (c->role == PLOT_ROLE_EMPTY && c->glyph[0] == ' ')
                continue;
            attrset(role_attr(plot_color(c->role)));
            mvaddstr(y0 + y, x0 + x, c->glyph);
        }
    }
    attrset(A_NORMAL);
}

typedef enum { PLOT_THETA, PLOT_OMEGA, PLOT_CURRENT } plot_kind;

static void draw_plots(ui_app *app, int y0, int x0, int h, int w)
{
    sheet *s = &app->sh;
    if (s->sweep.enabled) {
        plot_grid sg = { 0, 0, NULL };
        if (plot_grid_init(&sg, w, h) == PLOT_OK && ui_sweep_render(app, &sg) == PLOT_OK)
            blit(&sg, y0, x0);
        plot_grid_free(&sg);
        return;
    }
    size_t n = s->ncases;
    int nplots = app->show_current ? 3 : 2;
    plot_grid g = { 0, 0, NULL };
    plot_series series[3][1 + SHEET_MAX_FAMILY];
    double *ybuf[3][1 + SHEET_MAX_FAMILY] = { { 0 } };
    char labels[1 + SHEET_MAX_FAMILY][32];
    if (w < PLOT_MIN_W || h < PLOT_MIN_H * nplots)
        nplots = 2;
    if (plot_grid_init(&g, w, h) != PLOT_OK)
        return;
    /* each plot's series, in display units, once for both passes */
    for (size_t k = 0; k < n; k++)
        snprintf(labels[k], sizeof labels[k], "%g %s", s->cases[k].r_ext, G(app)->ohm);
    for (int pk = 0; pk < nplots; pk++) {
        for (size_t k = 0; k < n; k++) {
            const model_case *c = &s->cases[k];
            size_t m = c->status == DS_OK ? c->trace.n : 0;
            const double *src = pk == PLOT_THETA ? c->trace.theta
                              : pk == PLOT_OMEGA ? c->trace.omega : c->trace.current;
            double scale = pk == PLOT_CURRENT ? 1.0 : 1.0 / UNITS_DEG;
            if (m > 0 && (ybuf[pk][k] = malloc(m * sizeof(double))) == NULL)
                m = 0;
            for (size_t i = 0; i < m; i++)
                ybuf[pk][k][i] = src[i] * scale;
            series[pk][k] = (plot_series){ m ? c->trace.t : NULL, ybuf[pk][k], m, labels[k], k == 0 };
        }
    }
    /* render twice: the second pass aligns the stacked plots' data areas */
    int label_w = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int pk = 0; pk < nplots; pk++) {
            int py = pk * h / nplots, ph = (pk + 1) * h / nplots - py;
            plot_spec sp = plot_spec_default();
            char yt[48], ref[48];
            if (pk == PLOT_THETA) {
                snprintf(yt, sizeof yt, "theta [%s]", G(app)->deg);
                sp.has_ref = 1;
                sp.ref_y = design_get(&s->d, S_DEPLOY_LATCH) / UNITS_DEG;
                snprintf(ref, sizeof ref, "latch %g%s", sp.ref_y, G(app)->deg);
                sp.ref_label = ref;
                sp.legend = 1;
            } else if (pk == PLOT_OMEGA) {
                snprintf(yt, sizeof yt, "omega [%s]", G(app)->deg_s);
                sp.legend = 0;
            } else {
                snprintf(yt, sizeof yt, "current [A]");
                sp.legend = 0;
            }
            sp.y_title = yt;
            sp.show_x_labels = (pk == nplots - 1);
            sp.x_title = (pk == nplots - 1) ? "t [s]" : NULL;
            sp.y_label_width = label_w;
            plot_layout lay;
            int rc = plot_render(&g, 0, py, w, ph, &sp, series[pk], n,
                                 app->utf8 ? PLOT_GLYPHS_BRAILLE : PLOT_GLYPHS_ASCII, &lay);
            if (rc == PLOT_OK && lay.label_w > label_w)
                label_w = lay.label_w;
        }
    }
    blit(&g, y0, x0);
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
    for (int k = 0; k < MARGIN_SAMPLES; k++) {
        double a = in.th0 + (in.th_latch - in.th0) * k / (MARGIN_SAMPLES - 1);
        th[k] = a / UNITS_DEG;
        margin_at(&in, a, &me[k], &mn[k]);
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
    plot_render(&g, 0, 0, w, h, &sp, ser, 2, app->utf8 ? PLOT_GLYPHS_BRAILLE : PLOT_GLYPHS_ASCII, &lay);
    blit(&g, y0, x0);
    plot_grid_free(&g);
}

static void draw_summary(ui_app *app, int y, int w)
{
    const sheet *s = &app->sh;
    const model_case *c = &s->cases[0];
    const model_result *r = &c->result;
    const ui_glyphs *gl = G(app);
    char buf[512];
    int n = snprintf(buf, sizeof buf, " R_ext %g %s", design_get(&s->d, S_CIRCUIT_REXT), gl->ohm);
    if (s->ncases == 0 || c->status != DS_OK)
        n += snprintf(buf + n, sizeof buf - (size_t)n, "%ssolver failed", gl->sep);
    else if (r->deployed)
        n += snprintf(buf + n, sizeof buf - (size_t)n, "%sdeploy %.5g s%slatch %.4g %s%speak %.4g %s",
                      gl->sep, r->deploy_time, gl->sep, r->latch_speed / UNITS_DEG, gl->deg_s,
                      gl->sep, r->peak_speed / UNITS_DEG, gl->deg_s);
    else
        n += snprintf(buf + n, sizeof buf - (size_t)n, "%sdeploy - (%s at %.4g%s)%speak %.4g %s",
                      gl->sep, model_outcome_name(r->outcome), r->final_angle / UNITS_DEG, gl->deg,
                      gl->sep, r->peak_speed / UNITS_DEG, gl->deg_s);
    snprintf(buf + n, sizeof buf - (size_t)n, "%s%s model, %s", gl->sep, model_kind_name(r->used),
             model_solver_name(r->solver));
    attrset(role_attr(CR_RESULT));
    mvhline(y, 0, ' ', w);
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
                         : "R_ext family (ohm): ";
        int pw = (int)strlen(what);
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
        else
            snprintf(buf, sizeof buf, "unsaved changes: open %s anyway? (y/n)", app->pending_path);
        attrset(role_attr(CR_WARNING));
        put_clipped(y, 0, w, buf);
        attrset(A_NORMAL);
        return;
    }
    if (app->message[0]) {
        attrset(role_attr(app->message_is_error ? CR_ERROR : CR_NORMAL));
        put_clipped(y, 0, w, app->message);
    } else if (app->sh.warnings.n > 0) {
        snprintf(buf, sizeof buf, "%s %s", G(app)->warn, app->sh.warnings.msg[0]);
        attrset(role_attr(CR_WARNING));
        put_clipped(y, 0, w, buf);
    } else {
        put_clipped(y, 0, w, "Enter edit  +/- R_ext  u undo  w write  o open  f family  ? help");
    }
    attrset(A_NORMAL);
}

static void draw_help(ui_app *app, int h, int w)
{
    (void)app;
    erase();
    attrset(role_attr(CR_TITLE));
    mvhline(0, 0, ' ', w);
    mvaddstr(0, 1, "deploysim keys (any key returns)");
    attrset(A_NORMAL);
    size_t n = 0;
    for (size_t k = 0; k < ui_nkeys; k++)
        n += ui_keys[k].help != NULL;
    int rows = h - 4;
    int cols = (int)n > rows ? 2 : 1; /* two columns on a short terminal */
    int cw = w / cols;
    size_t i = 0;
    for (size_t k = 0; k < ui_nkeys; k++) {
        if (!ui_keys[k].help)
            continue;
        int c = (int)i / rows, y = 2 + (int)i % rows;
        i++;
        if (c >= cols)
            break;
        int x = c * cw;
        attrset(role_attr(CR_HEADING));
        put_clipped(y, x + 1, 11, ui_keys[k].name);
        attrset(A_NORMAL);
        put_clipped(y, x + 13, cw - 14, ui_keys[k].help);
    }
    put_clipped(h - 1, 1, w - 2, "While editing: Enter accepts, Esc cancels, Ctrl-U clears.");
}

static void draw_picker(ui_app *app, int h, int w)
{
    const ui_picker *pk = &app->picker;
    int bw = w - 4 < 96 ? w - 4 : 96, bh = h - 4;
    int x0 = (w - bw) / 2, y0 = 2;
    char buf[400];
    attrset(role_attr(CR_TITLE));
    for (int y = y0; y < y0 + bh; y++)
        mvhline(y, x0, ' ', bw);
    snprintf(buf, sizeof buf, " %s presets  filter: %s_   (Enter takes, Esc cancels)",
             preset_kind_name(pk->kind), pk->filter);
    put_clipped(y0, x0, bw, buf);
    attrset(A_NORMAL);
    int rows = bh - 2;
    size_t top = pk->sel >= (size_t)rows ? pk->sel - (size_t)rows + 1 : 0;
    for (int r = 0; r < rows; r++) {
        int y = y0 + 1 + r;
        attrset(role_attr(CR_NORMAL));
        mvhline(y, x0, ' ', bw);
        size_t k = top + (size_t)r;
        if (k >= pk->nshown)
            continue;
        const preset_info *p = &pk->list[pk->shown[k]];
        char figs[160];
        preset_figures_text(p, figs, sizeof figs);
        snprintf(buf, sizeof buf, " %-24s %-30.30s %s", p->name, p->title, figs);
        attrset(role_attr(k == pk->sel ? CR_CURSOR : CR_NORMAL));
        put_clipped(y, x0, bw, buf);
    }
    attrset(role_attr(CR_TITLE));
    mvhline(y0 + bh - 1, x0, ' ', bw);
    if (pk->nshown > 0) {
        const preset_info *p = &pk->list[pk->shown[pk->sel]];
        snprintf(buf, sizeof buf, " source: %s", p->source[0] ? p->source : "(none given)");
        put_clipped(y0 + bh - 1, x0, bw, buf);
    } else {
        put_clipped(y0 + bh - 1, x0, bw, " nothing matches");
    }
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
    int sw = w * 52 / 100; /* the sheet; the plots get the rest */
    if (sw < 30) sw = 30;
    if (sw > 50) sw = 50;
    draw_title(app, w);
    if (app->show_margin)
        draw_margin_plot(app, 1, sw + 1, h - 3, w - sw - 1);
    else
        draw_plots(app, 1, sw + 1, h - 3, w - sw - 1);
    draw_summary(app, h - 2, w);
    draw_status(app, h - 1, w);
    draw_sheet(app, 1, h - 3, sw); /* last: it may place the edit cursor */
    if (app->mode == MODE_PROMPT)
        draw_status(app, h - 1, w);
    if (app->mode == MODE_PICKER)
        draw_picker(app, h, w);
    refresh();
}

/* ---- the loop ------------------------------------------------------------ */

/* One key, in whatever mode the screen is in; returns the handler's flags. */
static unsigned handle_key(ui_app *app, int ch)
{
    if (ch == KEY_RESIZE)
        return UI_REDRAW;
    if (app->mode == MODE_NORMAL)
        app->message[0] = '\0';
    switch (app->mode) {
    case MODE_NORMAL: return ui_dispatch(app, ch);
    case MODE_EDIT:
    case MODE_PROMPT: return ui_line_key(app, ch);
    case MODE_CONFIRM: return ui_confirm_key(app, ch);
    case MODE_PICKER: return ui_picker_key(app, ch);
    case MODE_HELP: break;
    }
    app->mode = MODE_NORMAL;
    return UI_REDRAW;
}

static int locale_is_utf8(void)
{
    const char *cs = nl_langinfo(CODESET);
    return cs && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0);
}

int ui_main(const cli_options *o)
{
    static ui_app app; /* large: keep it off the stack */
    design d;
    diag e = { "" };
    ds_status s;
    SCREEN *scr = NULL;
    int status = 0, caught = 0, saved_recovery = 0;
    char recov[1024];

    setlocale(LC_ALL, "");
    setlocale(LC_NUMERIC, "C"); /* files and numbers use "." whatever the locale */
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
        fputs("deploysim: the interactive screen needs a terminal; use --batch\n", stderr);
        return 2;
    }
    if ((s = cli_load_design(o, &d, &e)) != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    memset(&app, 0, sizeof app);
    if ((s = sheet_init(&app.sh, &d, d.path, &e)) != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    if (cli_default_design(app.default_path, sizeof app.default_path, &e) != DS_OK)
        app.default_path[0] = '\0';
    app.utf8 = !o->ascii && locale_is_utf8();
    if (recovery_path(recov, sizeof recov, 0) == 0 && access(recov, R_OK) == 0) {
        /* say it once: move it aside under a name with the time */
        char aside[1100];
        time_t now = time(NULL);
        struct tm tmv;
        char stamp[32] = "old";
        if (localtime_r(&now, &tmv))
            strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tmv);
        snprintf(aside, sizeof aside, "%.*s-%s.cfg", (int)(strlen(recov) - 4), recov, stamp);
        const char *where = rename(recov, aside) == 0 ? aside : recov;
        ui_set_message(&app, 0, "a dropped session's unsaved design was saved to %s (o opens it)", where);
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
    set_escdelay(50); /* short, yet an arrow key split over SSH survives */
    timeout(250); /* wake up to notice signals */
    init_colors();
    app.color = g_color;

    unsigned flags = UI_RERUN;
    for (;;) {
        if ((flags & UI_RERUN) == UI_RERUN) {
            if ((s = sheet_rerun(&app.sh, &e)) != DS_OK)
                ui_set_message(&app, 1, "%s", e.msg);
            else if (app.sh.ncases > 0 && app.sh.cases[0].status != DS_OK)
                ui_set_message(&app, 1, "%s", app.sh.cases[0].error);
        }
        if (flags & UI_REDRAW)
            draw(&app);
        flags = UI_NONE;
        int ch = getch();
        if (g_signal) {
            /* Ctrl-C, SIGTERM, SIGHUP: leave at once, restoring the
             * terminal; unsaved changes go to the recovery file */
            caught = g_signal;
            if (app.sh.modified && recovery_path(recov, sizeof recov, 1) == 0 &&
                design_export(&app.sh.d, recov, 1, &e) == DS_OK)
                saved_recovery = 1;
            status = 128 + caught;
            break;
        }
        if (ch == ERR)
            continue;
        flags = handle_key(&app, ch);
        /* keys typed ahead (a held key, a paste) are taken together, so
         * that they cost one rerun and one redraw, not one each */
        timeout(0);
        while (!(flags & UI_QUIT) && !g_signal && (ch = getch()) != ERR)
            flags |= handle_key(&app, ch);
        timeout(250);
        if (flags & UI_QUIT)
            break;
    }
    endwin();
    delscreen(scr);
    if (app.mode == MODE_PICKER)
        ui_picker_close(&app);
    sheet_free(&app.sh);
    if (saved_recovery && caught != SIGHUP)
        fprintf(stderr, "deploysim: unsaved changes were written to %s\n", recov);
    return status;
}
