/* SPDX-License-Identifier: MIT */
/* ui_keys: the key table (dispatch and help come from it), the handlers,
 * the line editor and confirmations.  Handlers change state and return
 * flags; they never draw. */
#include "ui_keys.h"

#include <ctype.h>
#include <curses.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "design_edit.h"
#include "fileprompt.h"
#include "sheet_row.h"
#include "ui_picker.h"
#include "ui_job.h"
#include "units.h"
#include "design_read.h"
#include "design_write.h"

#define CTRL(c) ((c) & 0x1f)
#define KEY_ESC 27

unsigned ui_keys_log(ui_app *app, int key)
{
    switch (key) {
    case KEY_UP: case 'k': if (app->log_top > 0) app->log_top--; return UI_REDRAW;
    case KEY_DOWN: case 'j': app->log_top++; return UI_REDRAW;
    case KEY_PPAGE: app->log_top = app->log_top > 10 ? app->log_top - 10 : 0; return UI_REDRAW;
    case KEY_NPAGE: case ' ': app->log_top += 10; return UI_REDRAW;
    case KEY_HOME: app->log_top = 0; return UI_REDRAW;
    case KEY_END: app->log_top = (size_t)-1 / 2; return UI_REDRAW;
    default: app->mode = MODE_NORMAL; return UI_REDRAW;
    }
}

static void line_start(ui_app *app, const char *text)
{
    app->message[0] = '\0'; /* the prompt's own messages show above it */
    snprintf(app->line.buf, sizeof app->line.buf, "%s", text);
    app->line.len = app->line.pos = strlen(app->line.buf);
}

/* The editor holds UTF-8: curses hands over a multibyte character one byte
 * at a time, and the cursor moves and deletes whole characters. */
static int continuation(char c)
{
    return ((unsigned char)c & 0xC0) == 0x80;
}

static size_t prev_char(const ui_app_line *l, size_t pos)
{
    while (pos > 0 && continuation(l->buf[--pos]))
        ;
    return pos;
}

static size_t next_char(const ui_app_line *l, size_t pos)
{
    if (pos < l->len)
        pos++;
    while (pos < l->len && continuation(l->buf[pos]))
        pos++;
    return pos;
}

static void erase_range(ui_app_line *l, size_t from, size_t to)
{
    memmove(l->buf + from, l->buf + to, l->len - to + 1);
    l->len -= to - from;
    l->pos = from;
}

static unsigned key_up(ui_app *app, int key)
{
    (void)key;
    sheet_move(&app->sh, -1);
    return UI_REDRAW;
}

static unsigned key_down(ui_app *app, int key)
{
    (void)key;
    sheet_move(&app->sh, +1);
    return UI_REDRAW;
}

static unsigned key_page_top(ui_app *app, int key)
{
    (void)key;
    sheet_move(&app->sh, key == KEY_HOME ? -1000 : 1000);
    return UI_REDRAW;
}

static unsigned key_edit(ui_app *app, int key);

static unsigned nudge(ui_app *app, settings_id id, int steps)
{
    diag e = { "" };
    ds_status st = sheet_nudge(&app->sh, id, steps, &e);
    if (st != DS_OK) {
        /* at 0 with nothing to size a step on: ask for the value */
        int ask = st == DS_ERR_NEEDS_VALUE && id == sheet_current(&app->sh) &&
                  sheet_on_setting(&app->sh);
        ui_app_set_message(app, ask ? 0 : 1, "%s", e.msg);
        if (ask)
            key_edit(app, 0);
        return UI_REDRAW;
    }
    app->message[0] = '\0';
    return UI_RERUN;
}

/* The cursor is on a derived or result row: say so. */
static unsigned read_only(ui_app *app)
{
    ui_app_set_message(app, 0, "a %s row: read-only (it follows from the values above)",
                   app->sh.rows[app->sh.cursor].kind == ROW_DERIVED ? "derived" : "result");
    return UI_REDRAW;
}

static unsigned key_left(ui_app *app, int key)
{
    (void)key;
    if (!sheet_on_setting(&app->sh))
        return read_only(app);
    return nudge(app, sheet_current(&app->sh), -1);
}

static unsigned key_right(ui_app *app, int key)
{
    (void)key;
    if (!sheet_on_setting(&app->sh))
        return read_only(app);
    return nudge(app, sheet_current(&app->sh), +1);
}

static unsigned key_rext_up(ui_app *app, int key)
{
    (void)key;
    return nudge(app, S_CIRCUIT_REXT, +1);
}

static unsigned key_rext_down(ui_app *app, int key)
{
    (void)key;
    return nudge(app, S_CIRCUIT_REXT, -1);
}

static unsigned key_rext_coarse_up(ui_app *app, int key)
{
    (void)key;
    return nudge(app, S_CIRCUIT_REXT, +10);
}

static unsigned key_rext_coarse_down(ui_app *app, int key)
{
    (void)key;
    return nudge(app, S_CIRCUIT_REXT, -10);
}

static unsigned key_edit(ui_app *app, int key)
{
    (void)key;
    char value[128];
    if (!sheet_on_setting(&app->sh))
        return read_only(app);
    settings_id id = sheet_current(&app->sh);
    const settings_info *in = &settings_table[id];
    char unit[64];
    snprintf(unit, sizeof unit, "%s", sheet_unit(&app->sh, id));
    if (in->type == SET_REAL)
        sheet_value_text(&app->sh, id, value, sizeof value, unit, sizeof unit); /* reads back exactly */
    else
        design_format_value(&app->sh.d, id, value, sizeof value);
    /* edit "value unit" so that what is shown is what is parsed back */
    char keep[sizeof app->message]; /* why the editor opened, if it says */
    memcpy(keep, app->message, sizeof keep);
    if (in->type == SET_REAL && unit[0] && value[0] && strcmp(value, "-") != 0) {
        char with[200];
        snprintf(with, sizeof with, "%s %s", value, unit);
        line_start(app, with);
    } else {
        line_start(app, strcmp(value, "-") == 0 ? "" : value);
    }
    memcpy(app->message, keep, sizeof keep);
    snprintf(app->edit_orig, sizeof app->edit_orig, "%s", app->line.buf);
    app->mode = MODE_EDIT;
    return UI_REDRAW;
}

/* Undo or redo, saying what changed: "undone: circuit.external_resistance
 * 51 -> 50 ohm". */
static unsigned undo_redo(ui_app *app, int redo)
{
    static design before; /* large: off the stack */
    double fam[SHEET_MAX_FAMILY];
    size_t nfam = app->sh.nfamily;
    char what[400];
    before = app->sh.d;
    memcpy(fam, app->sh.family, sizeof fam);
    if (!(redo ? sheet_redo(&app->sh) : sheet_undo(&app->sh))) {
        ui_app_set_message(app, 0, redo ? "nothing to redo" : "nothing to undo");
        return UI_REDRAW;
    }
    sheet_describe_change(&app->sh, &before, fam, nfam, what, sizeof what);
    ui_app_set_message(app, 0, "%s: %s", redo ? "redone" : "undone", what);
    return UI_RERUN;
}

static unsigned key_undo(ui_app *app, int key)
{
    (void)key;
    return undo_redo(app, 0);
}

static unsigned key_redo(ui_app *app, int key)
{
    (void)key;
    return undo_redo(app, 1);
}

/* PgUp/PgDn: a page of rows, as in sc-im and htop. */
static unsigned key_page(ui_app *app, int key)
{
    int page = app->page > 2 ? app->page - 1 : 10;
    sheet_move(&app->sh, key == KEY_PPAGE ? -page : page);
    return UI_REDRAW;
}

static unsigned key_search(ui_app *app, int key)
{
    (void)key;
    line_start(app, "");
    app->prompt = PROMPT_SEARCH;
    app->mode = MODE_PROMPT;
    return UI_REDRAW;
}

static unsigned search_next(ui_app *app, int dir)
{
    size_t r;
    if (!app->search[0]) {
        ui_app_set_message(app, 0, "no search yet: / searches the rows by key or label");
        return UI_REDRAW;
    }
    if (!sheet_row_find(&app->sh, app->search, dir, &r)) {
        ui_app_set_message(app, 1, "no row matches \"%s\"", app->search);
        return UI_REDRAW;
    }
    if (dir >= 0 ? r <= app->sh.cursor : r >= app->sh.cursor)
        ui_app_set_message(app, 0, "search wrapped round: \"%s\"", app->search);
    app->sh.cursor = r;
    return UI_REDRAW;
}

static unsigned key_search_next(ui_app *app, int key)
{
    return search_next(app, key == 'N' ? -1 : 1);
}

/* The name offered by `w`: the design's own file, unless it is the shipped
 * default, which is offered as ./design.cfg instead. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

static void default_write_name(const ui_app *app, char *buf, size_t len)
{
    if (app->sh.path[0] && !same_file(app->sh.path, app->default_path))
        snprintf(buf, len, "%s", app->sh.path);
    else
        snprintf(buf, len, "design.cfg");
}

static unsigned key_write(ui_app *app, int key)
{
    (void)key;
    char name[1024];
    default_write_name(app, name, sizeof name);
    line_start(app, name);
    app->prompt = PROMPT_WRITE;
    app->mode = MODE_PROMPT;
    return UI_REDRAW;
}

static unsigned key_open(ui_app *app, int key)
{
    (void)key;
    /* after the recovery notice, o offers the file it names */
    line_start(app, app->recovery_file);
    app->prompt = PROMPT_OPEN;
    app->mode = MODE_PROMPT;
    return UI_REDRAW;
}

static unsigned key_family(ui_app *app, int key)
{
    (void)key;
    char buf[256];
    sheet_format_family(&app->sh, buf, sizeof buf);
    line_start(app, buf);
    app->prompt = PROMPT_FAMILY;
    app->mode = MODE_PROMPT;
    return UI_REDRAW;
}

static unsigned key_current_plot(ui_app *app, int key)
{
    (void)key;
    app->show_current = !app->show_current;
    return UI_REDRAW;
}

static unsigned key_margin_plot(ui_app *app, int key)
{
    (void)key;
    app->show_margin = !app->show_margin;
    return UI_REDRAW;
}

static unsigned key_log(ui_app *app, int key)
{
    (void)key;
    app->mode = MODE_LOG;
    app->log_top = (size_t)-1 / 2; /* the newest at the bottom */
    return UI_REDRAW;
}

static unsigned key_table(ui_app *app, int key)
{
    (void)key;
    app->mode = MODE_TABLE;
    return UI_REDRAW;
}

/* T: the tornado view of the sensitivities, kept current on the worker
 * (ui_job.h); T again, after a stop or a failure, runs it again. */
static unsigned key_tornado(ui_app *app, int key)
{
    (void)key;
    if (app->sens.gen == app->sh.gen && (app->sens.stopped || app->sens.failed))
        app->sens.gen = (unsigned long)-1; /* not current: computed again */
    app->mode = MODE_TORNADO;
    return UI_REDRAW | ui_job_tornado_follow(app);
}

/* The keys inside the tornado view: the quantity, scrolling, R_ext and
 * undo (the view follows the change), Esc stops its runs or leaves, q
 * leaves. */
unsigned ui_keys_tornado(ui_app *app, int key)
{
    const sens_result *r = &app->sens.r;
    sens_qty q = sheet_sens_quantity(r, (sens_qty)app->sens_q);
    switch (key) {
    case '\t': case KEY_RIGHT: case ' ': case 'l':
        app->sens_q = (int)sheet_sens_next_quantity(r, q, +1);
        app->sens_top = 0;
        return UI_REDRAW;
    case KEY_BTAB: case KEY_LEFT: case 'h':
        app->sens_q = (int)sheet_sens_next_quantity(r, q, -1);
        app->sens_top = 0;
        return UI_REDRAW;
    case KEY_DOWN: case 'j': app->sens_top++; return UI_REDRAW;
    case KEY_UP: case 'k': if (app->sens_top > 0) app->sens_top--; return UI_REDRAW;
    case KEY_NPAGE: app->sens_top += 10; return UI_REDRAW;
    case KEY_PPAGE: app->sens_top = app->sens_top > 10 ? app->sens_top - 10 : 0; return UI_REDRAW;
    case '+': case '-': case '>': case '<': case 'u': case CTRL('r'): case 'T': case CTRL('l'):
        return ui_keys_dispatch(app, key);
    case KEY_ESC:
        if (ui_job_tornado_escape(app)) {
            ui_app_set_message(app, 0, "stopping the tornado's runs ...");
            return UI_REDRAW;
        }
        break;
    case 'q':
        break;
    default:
        ui_app_set_message(app, 0, "in the tornado: Tab / Shift-Tab the quantity, +/- R_ext, u undo, Up/Down scroll, "
                       "Esc or q back to the sheet");
        return UI_REDRAW;
    }
    app->mode = MODE_NORMAL;
    return UI_REDRAW | ui_job_tornado_follow(app); /* its runs under way stop */
}

static unsigned key_zoom(ui_app *app, int key)
{
    (void)key;
    app->zoom = !app->zoom;
    ui_app_set_message(app, 0, app->zoom ? "time axis: the current design (z: the whole family)"
                                     : "time axis: the whole family");
    return UI_REDRAW;
}

/* The read-out cursor moves by 1/100 (1/10 with { }) of the time axis. */
static unsigned key_cursor(ui_app *app, int key)
{
    double t_end = sheet_time_axis_end(&app->sh, app->zoom ? 1 : app->sh.ncases);
    double step = t_end / ((key == '{' || key == '}') ? 10.0 : 100.0);
    if (!app->cursor_on) {
        app->cursor_on = 1;
        const model_result *r = &app->sh.cases[0].run.model;
        app->cursor_t = app->sh.ncases && r->deployed ? r->deploy_time / 2 : t_end / 2;
    } else {
        app->cursor_t += (key == '[' || key == '{') ? -step : step;
    }
    if (app->cursor_t < 0) app->cursor_t = 0;
    if (app->cursor_t > t_end) app->cursor_t = t_end;
    return UI_REDRAW;
}

static unsigned key_cursor_off(ui_app *app, int key)
{
    (void)key;
    app->cursor_on = 0;
    return UI_REDRAW;
}

static unsigned key_sweep_view(ui_app *app, int key)
{
    (void)key;
    app->sh.sweep.enabled = !app->sh.sweep.enabled;
    app->sh.sweep.stopped = 0; /* shown again: computed again if stopped */
    if (!app->sh.sweep.enabled)
        ui_job_sweep_follow(app); /* hidden: its runs under way stop */
    return app->sh.sweep.enabled ? UI_RERUN : UI_REDRAW;
}

static unsigned key_solve(ui_app *app, int key)
{
    (void)key;
    line_start(app, app->last_target[0] ? app->last_target : "deploy_time=");
    app->prompt = PROMPT_SOLVE;
    app->mode = MODE_PROMPT;
    return UI_REDRAW;
}

static unsigned key_help(ui_app *app, int key)
{
    (void)key;
    app->mode = MODE_HELP;
    app->help_top = 0;
    return UI_REDRAW;
}

static unsigned key_quit(ui_app *app, int key)
{
    (void)key;
    if (app->sh.modified) {
        app->confirm = CONFIRM_QUIT;
        app->mode = MODE_CONFIRM;
        return UI_REDRAW;
    }
    return UI_QUIT;
}

/* ---- the preset picker (ui_picker.h) -------------------------------------- */

static unsigned key_pick_motor(ui_app *app, int key)
{
    (void)key;
    return ui_picker_open(app, PRESET_MOTOR);
}

static unsigned key_pick_gearhead(ui_app *app, int key)
{
    (void)key;
    return ui_picker_open(app, PRESET_GEARHEAD);
}

static unsigned key_pick_panel(ui_app *app, int key)
{
    (void)key;
    return ui_picker_open(app, PRESET_PANEL);
}

/* H: the hardware trade's table; the trade runs (in the background) when
 * there is none of the present design. */
static unsigned key_trade(ui_app *app, int key)
{
    (void)key;
    const sheet_select *t = &app->trade;
    if (ui_job_trade_running(app) || (t->valid && !t->stopped && t->gen == app->sh.gen)) {
        app->mode = MODE_TRADE;
        return UI_REDRAW;
    }
    unsigned flags = ui_job_trade_start(app);
    if (ui_job_trade_running(app)) {
        app->mode = MODE_TRADE;
        ui_app_set_message(app, 0, "H: the hardware trade runs in the background (Esc stops it, keeping what is "
                       "done; q returns to the sheet while it runs)");
    }
    return flags;
}

unsigned ui_keys_trade(ui_app *app, int key)
{
    sheet_select *t = &app->trade;
    size_t n = t->valid ? t->t.n : 0;
    switch (key) {
    case KEY_UP: case 'k': if (t->sel > 0) t->sel--; return UI_REDRAW;
    case KEY_DOWN: case 'j': if (t->sel + 1 < n) t->sel++; return UI_REDRAW;
    case KEY_PPAGE: t->sel = t->sel > 10 ? t->sel - 10 : 0; return UI_REDRAW;
    case KEY_NPAGE: case ' ': t->sel = t->sel + 10 < n ? t->sel + 10 : n ? n - 1 : 0; return UI_REDRAW;
    case KEY_HOME: t->sel = 0; return UI_REDRAW;
    case KEY_END: t->sel = n ? n - 1 : 0; return UI_REDRAW;
    case KEY_ESC:
        if (ui_job_trade_running(app)) {
            ui_job_trade_stop(app);
            ui_app_set_message(app, 0, "stopping the trade ... (the rows judged stay)");
            return UI_REDRAW;
        }
        break;
    case 'H':
        if (!ui_job_trade_running(app) && (!t->valid || t->stopped || t->gen != app->sh.gen))
            return key_trade(app, key); /* again, for the present design */
        break;
    case '\n': case '\r': case KEY_ENTER: {
        diag e = { "" };
        if (ui_job_trade_running(app) || n == 0)
            return UI_REDRAW;
        const sel_row *r = &t->t.rows[t->sel];
        if (sheet_select_load(&app->sh, t, t->sel, &e) != DS_OK) {
            ui_app_set_message(app, 1, "%s", e.msg);
            return UI_REDRAW;
        }
        /* the table is of the design before the load now; it stays to look at */
        t->gen = app->sh.gen;
        app->mode = MODE_NORMAL;
        ui_app_set_message(app, 0, "row %zu loaded: motor %s, gearbox %s (%g:1), R_ext %.5g ohm (u undoes)", t->sel + 1,
                       r->motor, r->gearhead, r->ratio, design_get(&app->sh.d, S_CIRCUIT_REXT));
        return UI_RERUN;
    }
    default: break;
    }
    app->mode = MODE_NORMAL;
    app->message[0] = '\0'; /* the status line shows the trade's progress while it runs */
    return UI_REDRAW;
}

static unsigned key_refresh(ui_app *app, int key)
{
    (void)app;
    (void)key;
    clearok(curscr, TRUE);
    return UI_REDRAW;
}

const ui_keys_entry ui_keys[] = {
    { KEY_UP, "Up/k", "move to the previous value", key_up },
    { 'k', NULL, NULL, key_up },
    { KEY_DOWN, "Down/j", "move to the next value", key_down },
    { 'j', NULL, NULL, key_down },
    { KEY_HOME, "Home/End", "first value / last row (the results and warnings)", key_page_top },
    { KEY_END, NULL, NULL, key_page_top },
    { KEY_PPAGE, "PgUp/PgDn", "a page of rows up / down", key_page },
    { KEY_NPAGE, NULL, NULL, key_page },
    { '/', "/", "search the rows by key, label or section heading (\"induct\", \"motor.\", \"latch\", \"results\")", key_search },
    { 'n', "n / N", "the next / previous row matching the last search", key_search_next },
    { 'N', NULL, NULL, key_search_next },
    { KEY_LEFT, "Left/h", "nudge the value down (1 %, 1 deg, 1 ohm; from 0 by 0.01 of its unit, at most 1 % of related values)", key_left },
    { 'h', NULL, NULL, key_left },
    { KEY_RIGHT, "Right/l", "nudge the value up", key_right },
    { 'l', NULL, NULL, key_right },
    { '+', "+ / -", "R_ext up / down by 1 ohm, from anywhere", key_rext_up },
    { '-', NULL, NULL, key_rext_down },
    { '>', "> / <", "R_ext up / down by 10 ohm", key_rext_coarse_up },
    { '<', NULL, NULL, key_rext_coarse_down },
    { '\n', "Enter/e", "edit the value (with or without a unit); Esc cancels", key_edit },
    { KEY_ENTER, NULL, NULL, key_edit },
    { '\r', NULL, NULL, key_edit },
    { 'e', NULL, NULL, key_edit },
    { 'u', "u", "undo the last change", key_undo },
    { CTRL('r'), "Ctrl-R", "redo", key_redo },
    { 'f', "f", "edit the R_ext family overlaid on the plots", key_family },
    { 'c', "c", "show / hide the current i(t) plot", key_current_plot },
    { 's', "s", "sweep view: deployment time and latch speed against R_ext, limits, feasible band (in the background; Esc stops)", key_sweep_view },
    { '=', "=", "solve for R_ext: type a target (deploy_time=8s, latch_speed=5deg/s, ...)", key_solve },
    { 'C', "C", "overlay the named cases (nominal, cold, hot, ...) instead of the R_ext family, or back", ui_cases_key_overlay },
    { 'W', "W", "worst case and a quick Monte Carlo (2000 samples) of the tolerances, in the results; Esc stops, keeping what is done", ui_cases_key_tolerance },
    { 'T', "T", "tornado: each toleranced key's swing of deploy time (Tab: latch speed, peak current, latch energy, margins, ...) with its end values, sorted; without tolerances every numeric key at +-10 %; kept current in the background as the design changes (+/- and u work in it; Esc stops, q back)", key_tornado },
    { 'H', "H", "hardware trade: every motor and gearhead preset (and ratio) judged by the requirements, ranked as --batch --select (in the background; Esc stops, keeping what is done); Enter loads the chosen row (u undoes)", key_trade },
    { 'M', "M", "show the motorisation margins over the travel instead of the plots", key_margin_plot },
    { 'm', "m", "pick a motor preset (type to filter, Enter takes it)", key_pick_motor },
    { 'g', "g", "pick a gearhead preset", key_pick_gearhead },
    { 'p', "p", "pick a panel preset", key_pick_panel },
    { 'w', "w", "write the design (over a design file: only the changed values, the rest as written; asks first when another session wrote the file meanwhile)", key_write },
    { 'o', "o", "open another design file (Tab completes, ~ is home)", key_open },
    { 'z', "z", "zoom the plots to the current design (time and y) / the whole family", key_zoom },
    { '[', "[ / ]", "move the plots' read-out cursor (t, theta, omega) back / on", key_cursor },
    { ']', NULL, NULL, key_cursor },
    { '{', "{ / }", "move the read-out cursor in bigger steps", key_cursor },
    { '}', NULL, NULL, key_cursor },
    { KEY_ESC, "Esc", "stop the background work (W, =, the sweep view's runs), keeping what is done; else hide the read-out cursor", key_cursor_off },
    { 'r', "r", "results table of the R_ext family (of the cases with C on), with each requirement's margin", key_table },
    { 'L', "L", "all messages and warnings of this session (scrollable)", key_log },
    { CTRL('l'), "Ctrl-L", "redraw the screen", key_refresh },
    { '?', "?/F1", "this help", key_help },
    { KEY_F(1), NULL, NULL, key_help },
    { 'q', "q", "quit (asks first if there are unsaved changes)", key_quit },
};
const size_t ui_nkeys = sizeof ui_keys / sizeof ui_keys[0];

void ui_keys_write_man(FILE *out)
{
    for (size_t k = 0; k < ui_nkeys; k++) {
        if (!ui_keys[k].help)
            continue;
        fprintf(out, ".TP\n.B %s\n", ui_keys[k].name);
        for (const char *c = ui_keys[k].help; *c; c++) {
            if (*c == '-') fputs("\\-", out);
            else fputc(*c, out);
        }
        fputs("\n", out);
    }
}

unsigned ui_keys_dispatch(ui_app *app, int key)
{
    for (size_t k = 0; k < ui_nkeys; k++)
        if (ui_keys[k].key == key)
            return ui_keys[k].fn(app, key);
    if (key != ERR && key != KEY_ESC)
        ui_app_set_message(app, 0, "key not bound; press ? for help");
    return UI_REDRAW;
}

/* ---- prompts ------------------------------------------------------------ */

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

static int is_directory(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* After a write to PATH: a recovery file whose changes are now in their
 * design (PATH is the one it names) is removed; what the status says. */
static const char *written_back(ui_app *app, const char *path)
{
    char of[1024];
    char *real = realpath(path, NULL);
    int back = app->recovered_from[0] && real && ui_recovery_design_of(app->recovered_from, of, sizeof of) &&
               strcmp(of, real) == 0;
    free(real);
    if (!back)
        return "";
    int gone = ui_recovery_remove(app->recovered_from) == 0;
    app->recovered_from[0] = '\0';
    return gone ? "; the recovery file is removed (its changes are in the design now)" : "";
}

/* Write the design to PATH: over an existing design file by editing it in
 * place (what the user wrote stays), else in the generated form. */
static unsigned do_write(ui_app *app, const char *path)
{
    diag e = { "" };
    int nchanged = 0;
    if (file_exists(path)) {
        if (design_edit_write(&app->sh.d, path, &nchanged, &e) != DS_OK) {
            ui_app_set_message(app, 1, "write failed, %s is unchanged: %s", path, e.msg);
            return UI_REDRAW;
        }
        sheet_mark_saved(&app->sh, path);
        ui_app_set_message(app, 0, "wrote %s: %d value%s changed, the rest of the file as it was%s", path, nchanged,
                       nchanged == 1 ? "" : "s", written_back(app, path));
        return UI_REDRAW;
    }
    if (design_write_export(&app->sh.d, path, 0, &e) != DS_OK) {
        ui_app_set_message(app, 1, "write failed, nothing written: %s", e.msg);
        return UI_REDRAW;
    }
    sheet_mark_saved(&app->sh, path);
    ui_app_set_message(app, 0, "wrote %s%s", path, written_back(app, path));
    return UI_REDRAW;
}

/* Open recovery file PATH (RECOVERED, loaded) of the design at OF: the
 * design as its file is now, then the recovered changes over it as one
 * undo step, so that w writes them back into OF (not into the state
 * folder) and u shows the file as it is. */
static unsigned open_recovery(ui_app *app, const char *path, const design *recovered, const char *of)
{
    static design orig; /* large: off the stack */
    diag e = { "" };
    design_init(&orig);
    if (design_load(&orig, of, &e) != DS_OK) {
        /* the design is gone or unreadable: the changes alone, to write elsewhere */
        char why[sizeof e.msg];
        snprintf(why, sizeof why, "%s", e.msg);
        if (sheet_open(&app->sh, recovered, "", &e) != DS_OK) {
            ui_app_set_message(app, 1, "%s", e.msg);
            return UI_REDRAW;
        }
        app->sh.modified = 1;
        ui_app_set_message(app, 1, "opened the recovery file %s, but its design %s cannot be read (%s): w writes "
                       "it to a file you name", path, of, why);
    } else if (sheet_open(&app->sh, &orig, of, &e) != DS_OK || sheet_replace(&app->sh, recovered, &e) != DS_OK) {
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_RERUN;
    } else {
        ui_app_set_message(app, 0, "opened the recovery of %s (%s): its unsaved changes are on the sheet; w writes "
                       "them into %s (u shows the file as it is)", of, path, of);
    }
    snprintf(app->recovered_from, sizeof app->recovered_from, "%s", path);
    app->recovery_file[0] = '\0';
    return UI_RERUN;
}

static unsigned do_open(ui_app *app, const char *path)
{
    static design d; /* large: off the stack */
    diag e = { "" };
    char of[1024];
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK) {
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_REDRAW;
    }
    if (ui_recovery_design_of(path, of, sizeof of))
        return open_recovery(app, path, &d, of);
    if (sheet_open(&app->sh, &d, path, &e) != DS_OK) {
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_REDRAW;
    }
    ui_app_set_message(app, 0, "opened %s", path);
    app->recovery_file[0] = '\0';
    app->recovered_from[0] = '\0';
    return UI_RERUN;
}

static unsigned finish_line(ui_app *app)
{
    diag e = { "" };
    const char *text = app->line.buf;
    if (app->mode == MODE_EDIT) {
        app->mode = MODE_NORMAL;
        /* Enter on the text as offered changes nothing (it is rounded) */
        if (strcmp(text, app->edit_orig) == 0)
            return UI_REDRAW;
        if (sheet_edit(&app->sh, sheet_current(&app->sh), text, &e) != DS_OK) {
            ui_app_set_message(app, 1, "%s (kept the old value)", e.msg);
            return UI_REDRAW;
        }
        app->message[0] = '\0';
        return UI_RERUN;
    }
    app->mode = MODE_NORMAL;
    char path[1024];
    if (app->prompt == PROMPT_WRITE || app->prompt == PROMPT_OPEN) {
        if (!text[0]) {
            ui_app_set_message(app, 1, "no file name given: %s", app->prompt == PROMPT_WRITE ? "nothing written"
                                                                                         : "nothing opened");
            return UI_REDRAW;
        }
        if (fileprompt_expand(text, path, sizeof path) != 0) {
            ui_app_set_message(app, 1, "%s: cannot expand ~ (HOME is not set) or the name is too long", text);
            return UI_REDRAW;
        }
        text = path;
    }
    switch (app->prompt) {
    case PROMPT_WRITE:
        if (is_directory(text)) {
            ui_app_set_message(app, 1, "%s is a folder: nothing written (give a file name)", text);
            return UI_REDRAW;
        }
        if (file_exists(text)) {
            /* the design's own file, written meanwhile by another session
             * or an editor: writing over it would put back its old values */
            int changed = same_file(text, app->sh.path) && sheet_file_changed(&app->sh);
            snprintf(app->pending_path, sizeof app->pending_path, "%s", text);
            app->confirm = changed ? CONFIRM_CHANGED : CONFIRM_OVERWRITE;
            app->mode = MODE_CONFIRM;
            return UI_REDRAW;
        }
        return do_write(app, text);
    case PROMPT_OPEN:
        if (app->sh.modified) {
            snprintf(app->pending_path, sizeof app->pending_path, "%s", text);
            app->confirm = CONFIRM_OPEN;
            app->mode = MODE_CONFIRM;
            return UI_REDRAW;
        }
        return do_open(app, text);
    case PROMPT_FAMILY:
        if (sheet_set_family(&app->sh, text, &e) != DS_OK) {
            ui_app_set_message(app, 1, "%s", e.msg);
            return UI_REDRAW;
        }
        return UI_RERUN;
    case PROMPT_SEARCH:
        if (!text[0])
            return UI_REDRAW;
        snprintf(app->search, sizeof app->search, "%.120s", text);
        return search_next(app, 1);
    case PROMPT_SOLVE:
        if (!text[0]) return UI_REDRAW;
        snprintf(app->last_target, sizeof app->last_target, "%.120s", text);
        return ui_job_solve_start(app, text); /* on a thread: R_ext is set when done */
    }
    return UI_REDRAW;
}

unsigned ui_keys_line(ui_app *app, int key)
{
    ui_app_line *l = &app->line;
    switch (key) {
    case KEY_ESC:
        app->mode = MODE_NORMAL;
        ui_app_set_message(app, 0, "cancelled");
        return UI_REDRAW;
    case '\n':
    case '\r':
    case KEY_ENTER:
        return finish_line(app);
    case KEY_LEFT:
        l->pos = prev_char(l, l->pos);
        return UI_REDRAW;
    case KEY_RIGHT:
        l->pos = next_char(l, l->pos);
        return UI_REDRAW;
    case KEY_HOME:
    case CTRL('a'):
        l->pos = 0;
        return UI_REDRAW;
    case KEY_END:
    case CTRL('e'):
        l->pos = l->len;
        return UI_REDRAW;
    case KEY_BACKSPACE:
    case 127:
    case CTRL('h'):
        if (l->pos > 0)
            erase_range(l, prev_char(l, l->pos), l->pos);
        return UI_REDRAW;
    case KEY_DC:
        if (l->pos < l->len)
            erase_range(l, l->pos, next_char(l, l->pos));
        return UI_REDRAW;
    case CTRL('u'):
        l->len = l->pos = 0;
        l->buf[0] = '\0';
        return UI_REDRAW;
    case '\t':
        if (app->mode == MODE_PROMPT && (app->prompt == PROMPT_WRITE || app->prompt == PROMPT_OPEN)) {
            char matches[400];
            l->buf[l->pos] = '\0'; /* complete what is before the cursor */
            int n = fileprompt_complete(l->buf, sizeof l->buf, matches, sizeof matches);
            l->len = l->pos = strlen(l->buf);
            if (n == 0)
                ui_app_set_message(app, 0, "no file matches");
            else if (n > 1)
                ui_app_set_message(app, 0, "%d matches: %s", n, matches);
        }
        return UI_REDRAW;
    default:
        /* printable ASCII, and the bytes of UTF-8 characters */
        if (((key >= 0x20 && key < 0x7f) || (key >= 0x80 && key <= 0xff)) && l->len + 1 < sizeof l->buf) {
            memmove(l->buf + l->pos + 1, l->buf + l->pos, l->len - l->pos + 1);
            l->buf[l->pos++] = (char)key;
            l->len++;
        }
        return UI_REDRAW;
    }
}

/* The design's file as it is on disk now, as one undo step (u brings back
 * the session's design). */
static unsigned do_reload(ui_app *app, const char *path)
{
    design *d = malloc(sizeof *d);
    diag e = { "" };
    if (!d) {
        ui_app_set_message(app, 1, "out of memory: nothing reloaded");
        return UI_REDRAW;
    }
    design_init(d);
    if (design_load(d, path, &e) != DS_OK || sheet_reload(&app->sh, d, &e) != DS_OK) {
        free(d);
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_REDRAW;
    }
    free(d);
    ui_app_set_message(app, 0, "reloaded %s as it is on disk now (u brings back this session's design)", path);
    return UI_RERUN;
}

/* r, o or e after "changed on disk since it was read". */
static unsigned confirm_changed(ui_app *app, int key)
{
    app->mode = MODE_NORMAL;
    switch (key) {
    case 'r': case 'R':
        return do_reload(app, app->pending_path);
    case 'o': case 'O':
        return do_write(app, app->pending_path);
    case 'e': case 'E':
        line_start(app, app->pending_path);
        app->prompt = PROMPT_WRITE;
        app->mode = MODE_PROMPT;
        ui_app_set_message(app, 0, "write elsewhere: give another file name");
        return UI_REDRAW;
    default:
        ui_app_set_message(app, 0, "cancelled: %s is as the other writer left it", app->pending_path);
        return UI_REDRAW;
    }
}

unsigned ui_keys_confirm(ui_app *app, int key)
{
    if (app->confirm == CONFIRM_CHANGED)
        return confirm_changed(app, key);
    int yes = (key == 'y' || key == 'Y');
    app->mode = MODE_NORMAL;
    if (!yes) {
        ui_app_set_message(app, 0, "cancelled");
        return UI_REDRAW;
    }
    switch (app->confirm) {
    case CONFIRM_OVERWRITE:
        return do_write(app, app->pending_path);
    case CONFIRM_QUIT:
        return UI_QUIT;
    case CONFIRM_OPEN:
        return do_open(app, app->pending_path);
    case CONFIRM_CHANGED:
        break;
    }
    return UI_REDRAW;
}
