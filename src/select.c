/* SPDX-License-Identifier: MIT */
/* select: the hardware trade over the motor and gearhead presets
 * (include/select.h). */
#include "select.h"

#include <fnmatch.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "run.h"
#include "settings.h"
#include "study.h"
#include "tolerance.h"

const char *sel_verdict_name(sel_verdict v)
{
    static const char *const names[] = { "passes", "fails", "unreachable" };
    return (unsigned)v < 3 ? names[v] : "?";
}

static const char *const rank_names[] = { "window", "margin", "gear_torque", "mass" };

const char *sel_rank_name(sel_rank r)
{
    return (unsigned)r < 4 ? rank_names[r] : "?";
}

int sel_rank_parse(const char *s, sel_rank *r)
{
    const char *const *names = rank_names;
    for (int k = 0; k < 4; k++)
        if (strcmp(s, names[k]) == 0) {
            *r = (sel_rank)k;
            return 0;
        }
    return -1;
}

/* ---- the rows to judge ------------------------------------------------------ */

static int glob_ok(const char *glob, const char *name)
{
    return !glob || fnmatch(glob, name, 0) == 0;
}

static void skip_add(sel_table *t, const char *name, const char *why)
{
    if (t->nskip >= sizeof t->skip / sizeof t->skip[0])
        return;
    snprintf(t->skip[t->nskip].name, sizeof t->skip[0].name, "%s", name);
    snprintf(t->skip[t->nskip].why, sizeof t->skip[0].why, "%.*s", (int)sizeof t->skip[0].why - 1, why);
    t->nskip++;
}

/* A gearhead member: its assignments after "gearbox=NAME". */
typedef struct member {
    char gearhead[64];
    double ratio;
    int stages;
    size_t nsets;
    char set[SEL_SETS_MAX][100];
} member;

static int add_set(char set[][100], size_t *n, const char *fmt, const char *a, double x)
{
    if (*n >= SEL_SETS_MAX)
        return -1;
    if (a)
        snprintf(set[*n], 100, fmt, a);
    else
        snprintf(set[*n], 100, fmt, x);
    ++*n;
    return 0;
}

static ds_status members_of(const preset_info *g, member **out, size_t *n, size_t *cap, sel_table *t, diag *e)
{
    preset_family_group fam[PRESET_FAMILY_MAX];
    size_t nf = 0;
    diag fe = { "" };
    if (preset_family_read(g->path, fam, PRESET_FAMILY_MAX, &nf, &fe) != DS_OK) {
        skip_add(t, g->name, fe.msg);
        return DS_OK;
    }
    size_t want = 0;
    for (size_t k = 0; k < nf; k++)
        want += fam[k].nratios;
    if (nf == 0) {
        if (!(g->fig[0] > 0)) {
            skip_add(t, g->name, "the preset gives no ratio");
            return DS_OK;
        }
        want = 1;
    }
    if (*n + want > *cap) {
        size_t nc = (*n + want) * 2;
        member *m = realloc(*out, nc * sizeof *m);
        if (!m)
            return diag_fail(e, DS_ERR_NOMEM, "out of memory");
        *out = m;
        *cap = nc;
    }
    if (nf == 0) {
        member *m = &(*out)[(*n)++];
        memset(m, 0, sizeof *m);
        snprintf(m->gearhead, sizeof m->gearhead, "%s", g->name);
        m->ratio = g->fig[0];
        add_set(m->set, &m->nsets, "gearbox=%s", g->name, 0);
        return DS_OK;
    }
    for (size_t k = 0; k < nf; k++)
        for (size_t j = 0; j < fam[k].nratios; j++) {
            member *m = &(*out)[(*n)++];
            memset(m, 0, sizeof *m);
            snprintf(m->gearhead, sizeof m->gearhead, "%s", g->name);
            m->ratio = fam[k].ratio[j];
            m->stages = fam[k].stages;
            add_set(m->set, &m->nsets, "gearbox=%s", g->name, 0);
            add_set(m->set, &m->nsets, "gearbox.ratio=%.10g", NULL, m->ratio);
            for (size_t s = 0; s < fam[k].nsets; s++)
                add_set(m->set, &m->nsets, "%s", fam[k].set[s], 0);
        }
    return DS_OK;
}

/* ---- one row ------------------------------------------------------------------ */

ds_status sel_row_design(const design *d, const sel_row *row, design *out, diag *e)
{
    *out = *d;
    for (size_t k = 0; k < row->nsets; k++) {
        ds_status s = design_set_assignment(out, row->set[k], e);
        if (s != DS_OK)
            return s;
    }
    if (isfinite(row->r_ext))
        design_assign_number(out, S_CIRCUIT_REXT, row->r_ext);
    return design_validate(out, e);
}

/* The requirements that more damping cannot help once they fail at the
 * most damping (R_ext = 0) of a run that latched. */
static int more_damping_helps_not(settings_id key)
{
    return key == S_REQ_TIME_MIN || key == S_REQ_LATCH_SPEED || key == S_REQ_LATCH_ENERGY ||
           key == S_REQ_PEAK_SPEED;
}

static void appendf(char *buf, size_t len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void appendf(char *buf, size_t len, const char *fmt, ...)
{
    size_t n = strlen(buf);
    if (n + 1 >= len)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + n, len - n, fmt, ap);
    va_end(ap);
}

/* Intersect interval lists A (n) with B (m) into A. */
static size_t intersect(double *af, double *at, size_t n, const double *bf, const double *bt, size_t m)
{
    double rf[STUDY_MAX_WINDOWS], rt[STUDY_MAX_WINDOWS];
    size_t r = 0;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < m && r < STUDY_MAX_WINDOWS; j++) {
            double f = fmax(af[i], bf[j]), t = fmin(at[i], bt[j]);
            if (f <= t) {
                rf[r] = f;
                rt[r++] = t;
            }
        }
    memcpy(af, rf, r * sizeof *rf);
    memcpy(at, rt, r * sizeof *rt);
    return r;
}

typedef struct worker_ctx {
    const design *d;
    sel_row *rows;
    size_t n, next, done, runs;
    pthread_mutex_t lock;
    ds_status status;
    diag e;
    const sel_opts *o;
    model_stop hook;                /* the starting thread's stop hook       */
} worker_ctx;

/* Row ROW's design W (from D) and its figures: c0, the gear's torques,
 * the mass, a rigid latch, a given efficiency. */
static ds_status row_figures(const design *d, sel_row *row, design *w, diag *e)
{
    ds_status s;
    row->win_from = row->win_to = row->window_rel = row->r_ext = row->min_margin_rel = NAN;
    row->gear_torque = row->gear_torque_margin = row->mass = NAN;
    row->margin_ecss = row->margin_nasa = row->resolution_rel = NAN;
    if ((s = sel_row_design(d, row, w, e)) != DS_OK)
        return s;
    double n = design_get(w, S_GEAR_N), kt = design_get(w, S_MOTOR_KT), ke = design_get(w, S_MOTOR_KE);
    double R = design_get(w, S_MOTOR_R);
    row->c0 = n * n * kt * ke / R;
    row->rated_torque = design_get(w, S_GEAR_RATED_T);
    row->peak_torque = design_get(w, S_GEAR_PEAK_T);
    double mm = design_get(w, S_MOTOR_MASS), gm = design_get(w, S_GEAR_MASS);
    row->mass = isfinite(mm) && isfinite(gm) ? mm + gm : NAN;
    row->rigid = !(design_get(w, S_LATCH_K) > 0);
    row->eta_given = w->given[S_GEAR_ETA];
    return DS_OK;
}

/* Unreachable: a requirement more damping cannot help fails at R_ext = 0
 * (in a case DC of W). */
static ds_status judge_unreachable(const design *w, design *dc, sel_row *row, diag *e)
{
    ds_status s;
    for (size_t ci = 0; ci <= w->ncases; ci++) {
        run_result rr;
        if ((s = tol_case_design(w, ci, dc, e)) != DS_OK)
            return s;
        s = study_run_at(dc, S_CIRCUIT_REXT, 0.0, &rr, e);
        row->runs++;
        if (s == DS_ERR_SOLVER)
            continue;
        if (s != DS_OK)
            return s;
        if (!isfinite(rr.model.deploy_time))
            continue;
        for (size_t k = 0; k < rr.reqs.n; k++) {
            const run_req *q = &rr.reqs.r[k];
            if (q->pass || !isfinite(q->value) || !more_damping_helps_not(q->key))
                continue;
            double f;
            const char *u = run_quantity_unit(q->q, &f);
            if (row->verdict != SEL_UNREACHABLE)
                snprintf(row->fails, sizeof row->fails, "even at R_ext = 0: ");
            else
                appendf(row->fails, sizeof row->fails, "; ");
            appendf(row->fails, sizeof row->fails, "%s %.4g %s %s %s %.4g %s (%s)", run_quantity_name(q->q),
                    q->value / f, u, q->is_min ? "<" : ">", q->name, q->limit / f, u, tol_case_name(w, ci));
            row->verdict = SEL_UNREACHABLE;
        }
    }
    return DS_OK;
}

/* The window in every case, intersected, and the R_ext recommended in it
 * (row->r_ext); none: the row fails (row->nwindows 0). */
static ds_status judge_window(const design *w, design *dc, study_window *win, sel_row *row, diag *e)
{
    ds_status s;
    double wf[STUDY_MAX_WINDOWS], wt[STUDY_MAX_WINDOWS];
    size_t nw = 0;
    double rec = NAN;
    for (size_t ci = 0; ci <= w->ncases; ci++) {
        study_search srch;
        if ((s = tol_case_design(w, ci, dc, e)) != DS_OK)
            return s;
        study_search_default(dc, S_CIRCUIT_REXT, &srch);
        if ((s = study_design_window(dc, &srch, win, e)) != DS_OK)
            return s;
        row->runs += win->runs;
        if (ci == 0) {
            nw = win->nwindows;
            memcpy(wf, win->from, nw * sizeof *wf);
            memcpy(wt, win->to, nw * sizeof *wt);
            rec = win->recommended;
            row->resolution_rel = win->res.relative;
        } else {
            nw = intersect(wf, wt, nw, win->from, win->to, win->nwindows);
        }
        if (win->nwindows == 0) {
            char why[2048];
            study_window_explain(win, &srch, why, sizeof why);
            snprintf(row->fails, sizeof row->fails, "window (%.40s): %.400s", tol_case_name(w, ci), why);
            nw = 0;
            break;
        }
    }
    row->nwindows = nw;
    if (nw == 0) {
        row->verdict = SEL_FAILS;
        if (!row->fails[0])
            snprintf(row->fails, sizeof row->fails, "window: the cases' windows do not overlap");
        return DS_OK;
    }
    size_t in = nw;
    for (size_t k = 0; k < nw; k++)
        if (rec >= wf[k] && rec <= wt[k])
            in = k;
    if (in == nw) {
        /* the nominal's recommendation is outside a case's window: the
           middle of the widest common interval */
        in = 0;
        for (size_t k = 1; k < nw; k++)
            if (wt[k] - wf[k] > wt[in] - wf[in])
                in = k;
        rec = 0.5 * (wf[in] + wt[in]);
    }
    row->win_from = wf[in];
    row->win_to = wt[in];
    row->r_ext = rec;
    row->window_rel = rec > 0 ? (wt[in] - wf[in]) / rec : INFINITY;
    row->nwindows = nw;
    return DS_OK;
}

/* At the recommended R_ext: the margins, the lock-up, every case. */
static ds_status judge_at_recommended(design *w, design *dc, sel_row *row, diag *e)
{
    ds_status s;
    design_assign_number(w, S_CIRCUIT_REXT, row->r_ext);
    double minm = INFINITY;
    for (size_t ci = 0; ci <= w->ncases; ci++) {
        run_result rr;
        if ((s = tol_case_design(w, ci, dc, e)) != DS_OK)
            return s;
        if ((s = run_design(dc, &rr, e)) != DS_OK)
            return s;
        row->runs++;
        if (rr.reqs.min_margin < minm)
            minm = rr.reqs.min_margin;
        if (ci == 0) {
            row->margin_ecss = rr.margins.ecss.min;
            row->margin_nasa = rr.margins.nasa.min;
        }
        if (!row->rigid && run_latch_reached(&rr.model) &&
            !(rr.model.gear_peak_torque <= row->gear_torque))
            row->gear_torque = rr.model.gear_peak_torque;
    }
    row->min_margin_rel = minm;
    row->verdict = SEL_PASSES;
    if (isfinite(row->gear_torque)) {
        double lim = isfinite(row->peak_torque) ? row->peak_torque : row->rated_torque;
        if (isfinite(lim))
            row->gear_torque_margin = (lim - row->gear_torque) / lim;
        if (isfinite(row->peak_torque) && row->gear_torque > row->peak_torque) {
            row->verdict = SEL_FAILS;
            appendf(row->fails, sizeof row->fails, "%speak_torque (lock-up %.4g N m > %.4g N m)",
                    row->fails[0] ? "; " : "", row->gear_torque, row->peak_torque);
        } else if (isfinite(row->rated_torque) && row->gear_torque > row->rated_torque) {
            row->verdict = SEL_FAILS;
            appendf(row->fails, sizeof row->fails, "%srated_torque (lock-up %.4g N m > %.4g N m)",
                    row->fails[0] ? "; " : "", row->gear_torque, row->rated_torque);
        }
    }
    return DS_OK;
}

/* Row ROW of the trade over D: its design W (and a case of it, DC), the
 * figures, the verdict (unreachable, the window, the margins and the
 * lock-up at the recommended R_ext, the worst case of W's tolerances). */
static ds_status judge_row(const design *d, sel_row *row, design *w, design *dc, study_window *win, tol_worst *tw,
                       diag *e)
{
    ds_status s;
    if ((s = row_figures(d, row, w, e)) != DS_OK)
        return s;
    if ((s = judge_unreachable(w, dc, row, e)) != DS_OK || row->verdict == SEL_UNREACHABLE)
        return s;
    if ((s = judge_window(w, dc, win, row, e)) != DS_OK || row->nwindows == 0)
        return s;
    if ((s = judge_at_recommended(w, dc, row, e)) != DS_OK)
        return s;
    if (w->ntol > 0) {
        int fails = 0, judged = 0;
        row->worst_judged = 1;
        if ((s = tol_worst_case(w, 0, w->ncases, tw, e)) != DS_OK)
            return s;
        row->runs += tw->runs;
        tol_worst_verdict(w, tw, &fails, &judged, row->worst, sizeof row->worst);
        row->worst_fails = fails;
        if (fails > 0) {
            row->verdict = SEL_FAILS;
            appendf(row->fails, sizeof row->fails, "%sworst case: %s", row->fails[0] ? "; " : "", row->worst);
        }
    }
    return DS_OK;
}

/* judge_row, then the design warnings of the row's design as it left it
 * (at the recommended R_ext when there is one) */
static ds_status judge(const design *d, sel_row *row, design *w, design *dc, study_window *win, tol_worst *tw,
                       diag *e)
{
    ds_status s = judge_row(d, row, w, dc, win, tw, e);
    if (s != DS_OK)
        return s;
    diag_warnings dw = { 0 };
    run_design_notes(w, &dw, NULL);
    row->nwarnings = 0;
    for (size_t k = 0; k < dw.n && row->nwarnings < SEL_WARNINGS_MAX; k++)
        snprintf(row->warnings[row->nwarnings++], sizeof row->warnings[0], "%s", dw.msg[k]);
    row->done = 1;
    return DS_OK;
}

static void *worker(void *arg)
{
    worker_ctx *c = arg;
    model_stop_set(c->hook);
    design *w = malloc(sizeof *w), *dc = malloc(sizeof *dc);
    study_window *win = malloc(sizeof *win);
    tol_worst *tw = malloc(sizeof *tw);
    for (;;) {
        pthread_mutex_lock(&c->lock);
        size_t k = c->next++;
        int stop = c->status != DS_OK || k >= c->n || !w || !dc || !win || !tw;
        if (!w || !dc || !win || !tw)
            c->status = DS_ERR_NOMEM;
        pthread_mutex_unlock(&c->lock);
        if (stop)
            break;
        diag e = { "" };
        ds_status s = judge(c->d, &c->rows[k], w, dc, win, tw, &e);
        pthread_mutex_lock(&c->lock);
        if (s != DS_OK && c->status == DS_OK) {
            c->status = s;
            snprintf(c->e.msg, sizeof c->e.msg, "%.63s + %.63s (ratio %g): %.800s", c->rows[k].motor,
                     c->rows[k].gearhead, c->rows[k].ratio, e.msg);
        }
        if (s == DS_OK) {
            c->done++;
            c->runs += c->rows[k].runs;
            if (c->o->progress && c->status == DS_OK &&
                c->o->progress(c->done, c->n, c->runs, c->o->progress_user) != 0) {
                c->status = DS_ERR_INTERRUPTED;
                snprintf(c->e.msg, sizeof c->e.msg, "stopped");
            }
        }
        pthread_mutex_unlock(&c->lock);
    }
    free(w);
    free(dc);
    free(win);
    free(tw);
    return NULL;
}

/* ---- the ranking -------------------------------------------------------------- */

/* NaN last, then larger first (DESC) or smaller first. */
static int cmp_num(double a, double b, int desc)
{
    int na = isnan(a), nb = isnan(b);
    if (na || nb)
        return na - nb;
    if (a == b)
        return 0;
    return (a < b) == !desc ? -1 : 1;
}

static int cmp_rows(const sel_row *a, const sel_row *b, sel_rank rank)
{
    int c;
    if ((c = (int)a->verdict - (int)b->verdict) != 0)
        return c;
    switch (rank) {
    case SEL_RANK_MARGIN: c = cmp_num(a->min_margin_rel, b->min_margin_rel, 1); break;
    case SEL_RANK_GEAR_TORQUE: c = cmp_num(a->gear_torque_margin, b->gear_torque_margin, 1); break;
    case SEL_RANK_MASS: c = cmp_num(a->mass, b->mass, 0); break;
    default: break;
    }
    if (c == 0)
        c = cmp_num(a->window_rel, b->window_rel, 1);
    if (c == 0 && a->verdict == SEL_UNREACHABLE)
        c = cmp_num(a->c0, b->c0, 1);
    if (c == 0)
        c = strcmp(a->motor, b->motor);
    if (c == 0)
        c = strcmp(a->gearhead, b->gearhead);
    if (c == 0)
        c = cmp_num(a->ratio, b->ratio, 0);
    return c;
}

/* An insertion sort of indices (stable, no comparator state outside),
 * then the rows in that order. */
static ds_status rank_rows(sel_row *r, size_t n, sel_rank rank, diag *e)
{
    size_t *ix = malloc((n ? n : 1) * sizeof *ix);
    sel_row *copy = malloc((n ? n : 1) * sizeof *copy);
    if (!ix || !copy) {
        free(ix);
        free(copy);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < n; i++) {
        size_t j = i;
        while (j > 0 && cmp_rows(&r[ix[j - 1]], &r[i], rank) > 0) {
            ix[j] = ix[j - 1];
            j--;
        }
        ix[j] = i;
    }
    memcpy(copy, r, n * sizeof *copy);
    for (size_t i = 0; i < n; i++)
        r[i] = copy[ix[i]];
    free(ix);
    free(copy);
    return DS_OK;
}

/* ---- the trade ------------------------------------------------------------------ */

void sel_free(sel_table *t)
{
    free(t->rows);
    t->rows = NULL;
    t->n = 0;
}

ds_status sel_run(const design *d, const sel_opts *o, sel_table *t, diag *e)
{
    preset_info *mot = NULL, *gear = NULL;
    size_t nm = 0, ng = 0, nmem = 0, cap = 0, nmot = 0;
    member *mem = NULL;
    ds_status s;
    memset(t, 0, sizeof *t);
    if (run_requirements_count(d) == 0)
        return diag_fail(e, DS_ERR_INPUT, "--select: the design sets no requirement (requirements.deploy_time_max, "
                         "...): nothing to judge the hardware by");
    t->need_from = t->need_to = NAN;
    {
        design *w = malloc(sizeof *w);
        study_window *win = malloc(sizeof *win);
        study_search srch;
        s = w && win ? DS_OK : diag_fail(e, DS_ERR_NOMEM, "out of memory");
        if (s == DS_OK) {
            *w = *d;
            design_assign_number(w, S_CIRCUIT_REXT, settings_table[S_CIRCUIT_REXT].max);
            study_search_default(w, S_GEAR_F, &srch);
            s = study_design_window(w, &srch, win, e);
        }
        if (s == DS_OK) {
            t->runs += win->runs;
            if (win->nwindows > 0) {
                t->need_from = win->from[0];
                t->need_to = win->to[0];
            } else {
                study_window_explain(win, &srch, t->need_why, sizeof t->need_why);
            }
        }
        free(w);
        free(win);
        if (s == DS_ERR_INTERRUPTED)
            return diag_fail(e, s, "--select stopped before its first combination (in the search for the "
                             "damping the requirements need)");
        if (s != DS_OK)
            return s;
    }
    const char *near = d->path;
    if ((s = preset_list(PRESET_MOTOR, near, &mot, &nm, e)) != DS_OK)
        return s;
    if ((s = preset_list(PRESET_GEARHEAD, near, &gear, &ng, e)) != DS_OK)
        goto done;
    for (size_t k = 0; k < ng; k++) {
        if (!glob_ok(o->gearheads, gear[k].name))
            continue;
        if (gear[k].error[0]) {
            skip_add(t, gear[k].name, gear[k].error);
            continue;
        }
        if ((s = members_of(&gear[k], &mem, &nmem, &cap, t, e)) != DS_OK)
            goto done;
    }
    for (size_t k = 0; k < nm; k++)
        if (glob_ok(o->motors, mot[k].name)) {
            if (mot[k].error[0])
                skip_add(t, mot[k].name, mot[k].error);
            else
                nmot++;
        }
    if (nmot == 0) {
        s = diag_fail(e, DS_ERR_INPUT, "--motors %s: no motor preset matches on the search path (see "
                      "--list-presets motor)", o->motors ? o->motors : "*");
        goto done;
    }
    if (nmem == 0) {
        s = diag_fail(e, DS_ERR_INPUT, "--gearheads %s: no gearhead preset with a ratio matches on the search "
                      "path (see --list-presets gearhead)", o->gearheads ? o->gearheads : "*");
        goto done;
    }
    t->rows = calloc(nmot * nmem, sizeof *t->rows);
    if (!t->rows) {
        s = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto done;
    }
    for (size_t k = 0; k < nm; k++) {
        if (!glob_ok(o->motors, mot[k].name) || mot[k].error[0])
            continue;
        for (size_t j = 0; j < nmem; j++) {
            sel_row *r = &t->rows[t->n++];
            snprintf(r->motor, sizeof r->motor, "%s", mot[k].name);
            snprintf(r->gearhead, sizeof r->gearhead, "%s", mem[j].gearhead);
            r->ratio = mem[j].ratio;
            r->stages = mem[j].stages;
            add_set(r->set, &r->nsets, "motor=%s", mot[k].name, 0);
            for (size_t i = 0; i < mem[j].nsets; i++)
                add_set(r->set, &r->nsets, "%s", mem[j].set[i], 0);
        }
    }
    t->total = t->n;
    {
        worker_ctx c = { d, t->rows, t->n, 0, 0, t->runs, PTHREAD_MUTEX_INITIALIZER, DS_OK, { "" }, o,
                         model_stop_get() };
        unsigned nt = o->threads ? o->threads : 1;
        if (nt > 64)
            nt = 64;
        if ((size_t)nt > t->n)
            nt = (unsigned)t->n;
        pthread_t th[64];
        unsigned started = 0;
        for (unsigned k = 1; k < nt; k++)
            if (pthread_create(&th[k], NULL, worker, &c) == 0)
                started = k;
            else
                break;
        worker(&c);
        for (unsigned k = 1; k <= started; k++)
            pthread_join(th[k], NULL);
        pthread_mutex_destroy(&c.lock);
        if (c.status != DS_OK && c.status != DS_ERR_INTERRUPTED) {
            s = diag_fail(e, c.status, "--select: %s", c.e.msg);
            goto done;
        }
        s = c.status;
    }
    /* the rows judged, in their order (a stop leaves some undone) */
    size_t nd = 0;
    for (size_t k = 0; k < t->n; k++)
        if (t->rows[k].done) {
            t->runs += t->rows[k].runs;
            t->rows[nd++] = t->rows[k];
        }
    t->n = nd;
    {
        ds_status rs = rank_rows(t->rows, t->n, o->rank, e);
        if (rs != DS_OK)
            s = rs;
        else if (s == DS_ERR_INTERRUPTED)
            diag_fail(e, s, "--select stopped: %zu of %zu combinations judged", t->n, t->total);
    }
done:
    /* a stop keeps the rows judged */
    if (s != DS_OK && s != DS_ERR_INTERRUPTED)
        sel_free(t);
    free(mot);
    free(gear);
    free(mem);
    return s;
}
