/* SPDX-License-Identifier: MIT */
/* sheet_select: the screen's hardware trade, without drawing (see
 * include/sheet_select.h). */
#include "sheet_select.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cpus.h"
#include "selreport.h"

void sheet_select_free(sheet_select *tr)
{
    sel_free(&tr->t);
    memset(tr, 0, sizeof *tr);
}

ds_status sheet_select_run(sheet_select *tr, const design *d, sel_progress_fn progress, void *user, diag *e)
{
    sel_opts o = { NULL, NULL, SEL_RANK_WINDOW, cpus_threads(SHEET_SELECT_THREADS_MAX), progress, user };
    sheet_select_free(tr);
    ds_status st = sel_run(d, &o, &tr->t, e);
    if (st == DS_ERR_INTERRUPTED) {
        tr->stopped = 1;
        st = DS_OK;
    }
    if (st != DS_OK)
        return st;
    tr->valid = 1;
    return DS_OK;
}

ds_status sheet_select_load(sheet *s, const sheet_select *tr, size_t k, diag *e)
{
    static design w; /* large: off the stack (the screen's main thread only) */
    if (!tr->valid || k >= tr->t.n)
        return diag_fail(e, DS_ERR_INPUT, "no row to load (H runs the trade)");
    if (tr->gen != s->gen)
        return diag_fail(e, DS_ERR_INPUT, "the design changed since the trade ran: its rows are of the design "
                         "before (H runs it again)");
    const sel_row *r = &tr->t.rows[k];
    ds_status st = sel_row_design(&s->d, r, &w, e);
    if (st != DS_OK)
        return st;
    return sheet_replace(s, &w, e);
}

void sheet_select_row_info(const sheet_select *tr, const design *d, size_t k, char *buf, size_t len)
{
    buf[0] = '\0';
    if (!tr->valid || k >= tr->t.n)
        return;
    const sel_row *r = &tr->t.rows[k];
    const char *words[1] = { d->path };
    char cmd[2048];
    size_t n = 0;
    /* first what a narrow screen cuts off the row: R_ext and its window */
    if (isfinite(r->r_ext))
        n += (size_t)snprintf(buf, len, "R_ext %.4g ohm in %.4g .. %.4g ohm; ", r->r_ext, r->win_from, r->win_to);
    if (n < len && r->fails[0])
        n += (size_t)snprintf(buf + n, len - n, "%s: %s; ", r->verdict == SEL_UNREACHABLE ? "why" : "fails",
                              r->fails);
    for (size_t j = 0; j < r->nwarnings && n < len; j++)
        n += (size_t)snprintf(buf + n, len - n, "warning: %s; ", r->warnings[j]);
    if (n < len) {
        selreport_command(r, words, d->path[0] ? 1 : 0, 0, cmd, sizeof cmd);
        snprintf(buf + n, len - n, "check (on the file as written, without the sheet's own changes): %s", cmd);
    }
}
