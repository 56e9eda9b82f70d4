/* SPDX-License-Identifier: MIT */
/* sheet_sens: the tornado view's data (see include/sheet_sens.h). */
#include "sheet_sens.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tolerance.h"

typedef struct sens_hook {
    sheet_sens *t;
    sens_progress_fn progress;
    void *user;
} sens_hook;

/* The caller's progress, and the total kept. */
static int on_key(size_t done, size_t total, void *user)
{
    sens_hook *h = user;
    h->t->total = total;
    return h->progress ? h->progress(done, total, h->user) : 0;
}

ds_status sheet_sens_run(sheet_sens *t, const design *d, sens_progress_fn progress, void *user, diag *e)
{
    design *dc = malloc(sizeof *dc);
    sens_hook h = { t, progress, user };
    ds_status st;
    memset(t, 0, sizeof *t);
    t->r_ext = design_get(d, S_CIRCUIT_REXT);
    if (!dc) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    /* the nominal case, as --batch --sensitivity without --case */
    if ((st = tol_case_design(d, 0, dc, e)) != DS_OK)
        goto cleanup;
    int all = dc->ntol == 0;
    st = sens_run(dc, all, all ? SHEET_SENS_ALL_FRACTION : 0.0, on_key, &h, &t->r, e);
    if (st == DS_OK && t->total < t->r.nkeys)
        t->total = t->r.nkeys; /* no key reported progress (none moved) */
cleanup:
    t->stopped = st == DS_ERR_INTERRUPTED;
    t->valid = st == DS_OK || (t->stopped && t->r.nkeys > 0);
    t->failed = st != DS_OK && !t->stopped;
    if (t->failed)
        snprintf(t->error, sizeof t->error, "%s", e->msg);
    free(dc);
    return st;
}

sens_qty sheet_sens_next_quantity(const sens_result *r, sens_qty q, int dir)
{
    int n = SENS_Q_COUNT, k = (int)q;
    for (int step = 1; step < n; step++) {
        int c = ((k + dir * step) % n + n) % n;
        if (r->reported[c])
            return (sens_qty)c;
    }
    return q;
}

sens_qty sheet_sens_quantity(const sens_result *r, sens_qty q)
{
    if ((int)q >= 0 && q < SENS_Q_COUNT && r->reported[q])
        return q;
    return sheet_sens_next_quantity(r, (int)q >= 0 && q < SENS_Q_COUNT ? q : SENS_Q_DEPLOY_TIME, +1);
}

const char *sheet_sens_quantity_words(sens_qty q)
{
    static const char *const words[SENS_Q_COUNT] = {
        [SENS_Q_DEPLOY_TIME] = "deploy time",
        [SENS_Q_LATCH_SPEED] = "latch speed",
        [SENS_Q_PEAK_CURRENT] = "peak current",
        [SENS_Q_LATCH_ENERGY] = "latch energy",
        [SENS_Q_LATCH_TORQUE] = "latch peak torque",
        [SENS_Q_GEAR_TORQUE] = "gear peak torque",
        [SENS_Q_MARGIN_ECSS] = "ECSS margin",
        [SENS_Q_MARGIN_NASA] = "NASA margin",
    };
    return (int)q >= 0 && q < SENS_Q_COUNT ? words[q] : "?";
}

void sheet_sens_describe(const sheet_sens *t, char *buf, size_t len)
{
    const sens_result *r = &t->r;
    size_t n = t->total > r->nkeys ? t->total : r->nkeys;
    if (r->all)
        snprintf(buf, len, "no tolerances in the design: %zu numeric keys at %+g %% and %+g %% of their values "
                 "(as --sensitivity-all %g%%)", n, -100.0 * r->fraction, 100.0 * r->fraction, 100.0 * r->fraction);
    else
        snprintf(buf, len, "%zu toleranced key%s, each at the ends of its band, the others nominal", n,
                 n == 1 ? "" : "s");
}
