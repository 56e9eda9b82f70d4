/* SPDX-License-Identifier: MIT */
/* ui_overlay: the views drawn over the whole screen (see
 * include/ui_overlay.h). */
#include "ui_overlay.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "selreport.h"
#include "textwrap.h"
#include "ui_job.h"
#include "ui_keys.h"
#include "ui_paint.h"
#include "utf8.h"
#include "units.h"
#include "design_read.h"

void ui_overlay_help(ui_app *app, int h, int w)
{
    erase();
    attrset(ui_paint_attr(UI_PAINT_TITLE));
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
        attrset(ui_paint_attr(UI_PAINT_HEADING));
        ui_paint_clipped(y, 1, 11, ui_keys[k].name);
        attrset(A_NORMAL);
        y += ui_paint_wrapped(y, 13, hw, need, "", ui_keys[k].help);
        line += need;
    }
    if (more) {
        attrset(ui_paint_attr(UI_PAINT_HEADING));
        mvaddstr(2 + rows - 1, w - 12, app->utf8 ? " \xe2\x96\xbcmore" : " vmore");
        attrset(A_NORMAL);
    }
    ui_paint_clipped(h - 1, 1, w - 2, "Editing: Enter accepts, Esc cancels, Ctrl-U clears, Tab completes a file name.  "
                "Margin: = derived, ! a warning is about it.");
}

/* The message log: every message of the session, wrapped, newest last. */
void ui_overlay_log(ui_app *app, int h, int w)
{
    erase();
    attrset(ui_paint_attr(UI_PAINT_TITLE));
    mvhline(0, 0, ' ', w);
    char title[128];
    snprintf(title, sizeof title, " messages of this session (%zu)   Up/Down PgUp/PgDn scroll, any other key returns",
             app->log_total);
    ui_paint_clipped(0, 0, w, title);
    attrset(A_NORMAL);
    /* lines of all entries */
    int total = 0;
    for (size_t i = 0; i < app->log_n; i++)
        total += ui_paint_wrapped_rows(w - 1, "- ", ui_app_log_entry(app, i));
    int rows = h - 1;
    if (app->log_top > (size_t)(total > rows ? total - rows : 0))
        app->log_top = (size_t)(total > rows ? total - rows : 0);
    int line = 0, y = 1;
    for (size_t i = 0; i < app->log_n && y < h; i++) {
        const char *m = ui_app_log_entry(app, i);
        int need = ui_paint_wrapped_rows(w - 1, "- ", m);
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
                attrset(ui_paint_attr(warn ? UI_PAINT_WARNING : UI_PAINT_NORMAL));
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
void ui_overlay_trade(ui_app *app, int h, int w)
{
    sheet_select *t = &app->trade;
    char line[512], info[2048];
    erase();
    attrset(ui_paint_attr(UI_PAINT_TITLE));
    mvhline(0, 0, ' ', w);
    ui_paint_clipped(0, 0, w, " hardware trade (H), ranked as --batch --select: Up/Down choose, Enter loads the row "
                "(u undoes), Esc stops it / returns");
    attrset(A_NORMAL);
    int running = ui_job_trade_running(app), rows = h - 6;
    if (running) {
        ui_job_status(app, info, sizeof info);
        attrset(ui_paint_attr(UI_PAINT_WARNING));
        ui_paint_clipped(h - 1, 0, w, info);
        attrset(A_NORMAL);
    } else if (app->message[0]) {
        attrset(ui_paint_attr(app->message_is_error ? UI_PAINT_ERROR : UI_PAINT_NORMAL));
        ui_paint_clipped(h - 1, 0, w, app->message);
        attrset(A_NORMAL);
    }
    if (!t->valid) {
        ui_paint_clipped(2, 2, w - 2, running ? "the trade runs: its table shows when it is done (or stopped)"
                                         : "no trade yet (H runs it)");
        return;
    }
    attrset(ui_paint_attr(UI_PAINT_HEADING));
    for (int k = 0; k < 2; k++) {
        selreport_text_head(k, line, sizeof line);
        ui_paint_clipped(1 + k, 2, w - 2, line);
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
        ui_paint_role cr = r->verdict == SEL_PASSES ? UI_PAINT_PASS : r->verdict == SEL_FAILS ? UI_PAINT_FAIL : UI_PAINT_DERIVED;
        attrset(ui_paint_attr(cr));
        mvaddstr(3 + y, 0, r->verdict == SEL_PASSES ? ui_paint_glyphs(app)->pass : r->verdict == SEL_FAILS ? ui_paint_glyphs(app)->fail : "-");
        selreport_text_row(r, k + 1, line, sizeof line);
        attrset(ui_paint_attr(k == t->sel ? UI_PAINT_CURSOR : cr));
        ui_paint_clipped(3 + y, 2, w - 2, line);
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
    attrset(ui_paint_attr(UI_PAINT_SUMMARY));
    ui_paint_clipped(h - 3, 0, w, info);
    attrset(A_NORMAL);
    sheet_select_row_info(t, &app->sh.d, t->sel, info, sizeof info);
    ui_paint_clipped(h - 2, 0, w, info);
}

/* The results of the whole family, one row per R_ext, or with the cases
 * overlaid (C) one per case, named, in the design's order; a column per
 * requirement (the union of the rows'): its signed margin in the limit's
 * unit and ok/FAIL, judged by the row's own design (a case's limits). */
void ui_overlay_table(ui_app *app, int h, int w)
{
    const sheet *s = &app->sh;
    const int cased = s->family_cases;
    erase();
    attrset(ui_paint_attr(UI_PAINT_TITLE));
    mvhline(0, 0, ' ', w);
    const int is_stale = ui_paint_stale(app);
    char title[160];
    snprintf(title, sizeof title, " results of the %s%s (any key returns; L lists the warnings)",
             cased ? "named cases" : "R_ext family", is_stale ? ", " UI_PAINT_STALE_TAG : "");
    ui_paint_clipped(0, 0, w, title);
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
        const model_result *r = &c->run.model;
        int ok = c->status == DS_OK, x = 0;
        if (cased)
            snprintf(cellv[k][x++], 64, "%s", s->case_label[order[k]]);
        ui_paint_num(cellv[k][x++], 64, c->r_ext);
        snprintf(cellv[k][x++], 64, "%s", ok ? model_outcome_name(r->outcome) : "solver failed");
        ui_paint_num(cellv[k][x++], 64, ok && r->deployed ? r->deploy_time : NAN);
        ui_paint_num(cellv[k][x++], 64, ok && r->deployed ? r->latch_speed / UNITS_DEG : NAN);
        ui_paint_num(cellv[k][x++], 64, ok ? r->peak_speed / UNITS_DEG : NAN);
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
                ui_paint_num(m, sizeof m, q->margin / f);
                snprintf(cellv[k][x], 64, "%s%s %s", q->margin > 0 ? "+" : "", m, q->pass ? "ok" : "FAIL");
            } else {
                snprintf(cellv[k][x], 64, "%s", q->pass ? "ok" : "FAIL (no latch)");
            }
        }
        ui_paint_num(cellv[k][x++], 64, ok ? r->peak_current : NAN);
        ui_paint_num(cellv[k][x++], 64, ok && r->deployed ? r->latch_ke : NAN);
        ui_paint_num(cellv[k][x++], 64, ok ? r->e_external : NAN);
        ui_paint_num(cellv[k][x++], 64, ok ? r->final_angle / UNITS_DEG : NAN);
        /* the run's own warnings (run_family's, as batch mode prints them) */
        snprintf(cellv[k][x++], 64, "%zu", ok ? c->warnings.n : (size_t)0);
        for (int col = 0; col < ncol; col++)
            if ((int)strlen(cellv[k][col]) > cw[col])
                cw[col] = (int)strlen(cellv[k][col]);
    }
    /* as many columns as fit, in this order */
    int x = 1, shown = 0;
    for (int col = 0; col < ncol && x + cw[col] <= w; col++, shown++)
        x += cw[col] + 2;
    attrset(ui_paint_attr(UI_PAINT_HEADING));
    x = 1;
    for (int col = 0; col < shown; col++) {
        mvprintw(2, x, left[col] ? "%-*s" : "%*s", cw[col], head[col]);
        x += cw[col] + 2;
    }
    attrset(A_NORMAL);
    for (size_t k = 0; k < n && 3 + (int)k < h; k++) {
        int cur = order[k] == 0;
        attrset(ui_paint_attr(is_stale ? UI_PAINT_STALE : cur ? UI_PAINT_RESULT : UI_PAINT_NORMAL));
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

/* A list of figures ("ratio 159, efficiency 0.7, ...") in W cells: whole
 * figures only, a cut list ending in "~" -- never "efficiency 0.". */
static void put_figures(int y, int x, int w, const char *figs)
{
    int n = textwrap_cells(figs, strlen(figs));
    if (n <= w) {
        ui_paint_clipped(y, x, w, figs);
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

void ui_overlay_picker(ui_app *app, int h, int w)
{
    const ui_app_picker *pk = &app->picker;
    int bw = w < 140 ? w : 140;
    int bh = (int)(pk->nshown ? pk->nshown : 1) + 3 + 5;
    if (bh > h - 2) bh = h - 2;
    int x0 = (w - bw) / 2, y0 = 1;
    char buf[600];
    /* blank the box, then frame it */
    attrset(ui_paint_attr(UI_PAINT_NORMAL));
    for (int y = y0; y < y0 + bh; y++)
        mvhline(y, x0, ' ', bw);
    attrset(ui_paint_attr(UI_PAINT_HEADING));
    ui_paint_frame(y0, x0, bh, bw);
    snprintf(buf, sizeof buf, " %s presets   filter: %s_   (type to filter, Enter takes, Esc cancels) ",
             preset_kind_name(pk->kind), pk->filter);
    ui_paint_clipped(y0, x0 + 2, bw - 4, buf);
    attrset(A_NORMAL);
    int iw = bw - 4; /* inner width */
    int ix = x0 + 2;
    /* columns: name, title, key figures, each as wide as its widest */
    int nw = 4, tw = 5;
    for (size_t k = 0; k < pk->nshown; k++) {
        const preset_info *p = &pk->list[pk->shown[k]];
        if (ui_paint_cells(p->name, strlen(p->name)) > nw) nw = ui_paint_cells(p->name, strlen(p->name));
        if (ui_paint_cells(p->title, strlen(p->title)) > tw) tw = ui_paint_cells(p->title, strlen(p->title));
    }
    if (nw > iw / 3) nw = iw / 3;
    if (tw > iw - nw - 2 - 20) tw = iw - nw - 2 - 20;
    if (tw < 8) tw = 8;
    int fx = nw + 2 + tw + 2;
    attrset(ui_paint_attr(UI_PAINT_HEADING));
    snprintf(buf, sizeof buf, "%-*s  %-*s  %s", nw, "name", tw, "title", "key figures");
    ui_paint_clipped(y0 + 1, ix, iw, buf);
    attrset(A_NORMAL);
    int detail = 4; /* rows for the selected preset's full figures */
    int rows = bh - 3 - detail;
    if (rows < 1) { rows = bh - 3; detail = 0; }
    size_t top = pk->sel >= (size_t)rows ? pk->sel - (size_t)rows + 1 : 0;
    if (pk->nshown == 0) {
        attrset(ui_paint_attr(UI_PAINT_WARNING));
        snprintf(buf, sizeof buf, "no preset matches \"%s\" (Backspace widens the filter)", pk->filter);
        ui_paint_clipped(y0 + 2, ix, iw, buf);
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
        attrset(ui_paint_attr(k == pk->sel ? UI_PAINT_CURSOR : UI_PAINT_NORMAL));
        mvhline(y, ix, ' ', iw);
        ui_paint_clipped(y, ix, nw, p->name);
        ui_paint_clipped(y, ix + nw + 2, tw, p->title);
        if (fx < iw)
            put_figures(y, ix + fx, iw - fx, figs);
        attrset(A_NORMAL);
    }
    if (detail && pk->nshown > 0) {
        const preset_info *p = &pk->list[pk->shown[pk->sel]];
        char figs[400];
        int y = y0 + bh - 1 - detail;
        attrset(ui_paint_attr(UI_PAINT_HEADING));
        mvhline(y, x0 + 1, ACS_HLINE, bw - 2);
        attrset(A_NORMAL);
        preset_figures_text(p, figs, sizeof figs);
        snprintf(buf, sizeof buf, "selected: %s", p->title);
        ui_paint_clipped(y + 1, ix, iw, buf);
        int used = ui_paint_wrapped(y + 2, ix, iw, detail - 2, "", figs);
        snprintf(buf, sizeof buf, "source: %s", p->source[0] ? p->source : "(none given)");
        ui_paint_wrapped(y + 2 + used, ix, iw, detail - 2 - used > 0 ? detail - 2 - used : 0, "", buf);
    }
}
