/* sheet_tol: the screen's cases overlay and its worst case / Monte Carlo
 * table, without drawing (see include/sheet.h): the same study functions
 * batch mode calls (tolerance.h, montecarlo.h). */
#include "sheet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "units.h"

ds_status sheet_rerun_cases(sheet *s, diag *e)
{
    design *dc = malloc(sizeof *dc);
    ds_status st = DS_OK;
    if (!dc)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    size_t n = 1 + (s->d.ncases < SHEET_MAX_FAMILY ? s->d.ncases : SHEET_MAX_FAMILY);
    s->ncases = n;
    for (size_t k = 0; k < n && st == DS_OK; k++) {
        snprintf(s->case_label[k], sizeof s->case_label[k], "%s", tol_case_name(&s->d, k));
        s->cases[k].r_ext = design_get(&s->d, S_CIRCUIT_REXT);
        if ((st = tol_case_design(&s->d, k, dc, e)) == DS_OK)
            st = model_run_cases(dc, &s->cases[k], 1, s->dt, e);
    }
    free(dc);
    return st;
}

ds_status sheet_tol_run(sheet *s, mc_progress_fn progress, void *user, diag *e)
{
    return sheet_tol_run_ex(s, NULL, progress, user, e);
}

ds_status sheet_tol_run_ex(sheet *s, tol_progress_fn wc_progress, mc_progress_fn progress, void *user,
                           diag *e)
{
    mc_record *recs = NULL;
    ds_status st;
    s->tol.valid = 0;
    if (s->d.ntol == 0)
        return diag_fail(e, DS_ERR_INPUT, "the design has no tolerances (tolerances = { spring = { stiffness "
                         "= \"10 %%\"; }; }; in the design file)");
    if ((st = tol_worst_case_ex(&s->d, 0, s->d.ncases, wc_progress, user, &s->tol.worst, e)) != DS_OK)
        return st;
    long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    mc_opts o = { SHEET_TOL_SAMPLES, 0, SHEET_TOL_SAMPLES, 1, cpus < 1 ? 1u : cpus > 8 ? 8u : (unsigned)cpus,
                  NULL, progress, user };
    if ((st = mc_run(&s->d, &o, &recs, &s->tol.reqs, e)) != DS_OK)
        return st;
    st = mc_summarize(recs, SHEET_TOL_SAMPLES, o.seed, &s->tol.reqs, &s->tol.mc, e);
    free(recs);
    s->tol.valid = st == DS_OK;
    return st;
}

void sheet_tol_append_rows(sheet *s)
{
    if (s->nrows + 1 + TOLROW_COUNT > SHEET_MAX_ROWS)
        return;
    s->rows[s->nrows++] = (sheet_row){ ROW_GROUP, 0, "worst case, Monte Carlo (W)" };
    for (int i = 0; i < TOLROW_COUNT; i++)
        s->rows[s->nrows++] = (sheet_row){ ROW_TOLERANCE, i, NULL };
}

static void put(char *buf, size_t len, const char *text)
{
    if (buf)
        snprintf(buf, len, "%s", text);
}

void sheet_tol_row_text(const sheet *s, int id, char *label, size_t llen, char *value, size_t vlen,
                        char *unit, size_t ulen)
{
    static const char *const labels[TOLROW_COUNT] = {
        "longest deployment", "shortest deployment", "highest latch speed", "highest latch energy",
        "largest peak current", "MC deploy p01", "MC deploy p99", "MC deployed", "MC yield"
    };
    static const char *const units[TOLROW_COUNT] = { "s", "s", "deg/s", "mJ", "A", "s", "s", "%", "%" };
    const sheet_tol *t = &s->tol;
    char v[64] = "-", l[128];
    snprintf(l, sizeof l, "%s", (unsigned)id < TOLROW_COUNT ? labels[id] : "");
    put(unit, ulen, (unsigned)id < TOLROW_COUNT ? units[id] : "");
    if (t->valid && id <= TOLROW_CURRENT) {
        /* the case in the label: the value column is narrow */
        const tol_worst_one *w = &t->worst.w[id];
        const model_result *r = &w->result;
        double q = id == TOLROW_LONGEST || id == TOLROW_SHORTEST ? r->deploy_time
                 : id == TOLROW_SPEED ? r->latch_speed / UNITS_DEG
                 : id == TOLROW_ENERGY ? r->latch_ke * 1e3 : r->peak_current;
        if (w->found) {
            snprintf(l, sizeof l, "%s (%s)", labels[id], tol_case_name(&s->d, w->case_index));
            if (id == TOLROW_LONGEST && !r->deployed)
                snprintf(v, sizeof v, "no latch");
            else
                snprintf(v, sizeof v, "%.5g", q);
        }
    } else if (t->valid) {
        const mc_summary *m = &t->mc;
        switch (id) {
        case TOLROW_MC_TIME:
            snprintf(v, sizeof v, "%.5g", m->deploy_time_s.p01);
            break;
        case TOLROW_MC_P99:
            snprintf(v, sizeof v, "%.5g", m->deploy_time_s.p99);
            break;
        case TOLROW_MC_DEPLOYED:
            snprintf(v, sizeof v, "%.4g", 100.0 * m->deployed_fraction);
            break;
        case TOLROW_MC_YIELD:
            if (m->nreq > 0)
                snprintf(v, sizeof v, "%.4g", 100.0 * m->yield);
            if (m->nreq > 0 && m->most_failed >= 0)
                snprintf(l, sizeof l, "MC yield (%s fails most)", t->reqs.name[m->most_failed]);
            else if (m->nreq == 0)
                snprintf(l, sizeof l, "MC yield (no requirements)");
            break;
        default:
            break;
        }
    }
    put(label, llen, l);
    put(value, vlen, v);
}
