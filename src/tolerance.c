/* SPDX-License-Identifier: MIT */
/* tolerance: cases, tolerance points and the worst-case search: the
 * corners and the grid of a case's box (on threads too), the search
 * inside it, each case's search and their merge (see include/tolerance.h;
 * the goals are tol_goal.c's, the memo tol_memo.c's, the thread count and
 * the cases on threads tol_threads.c's).  Threads: any function may run on
 * a worker on a design of its own; the corners' workers run run_point. */
#include "tolerance.h"

#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>


const char *tol_case_name(const design *d, size_t index)
{
    if (index == 0 || index > d->ncases)
        return "nominal";
    return d->cases[index - 1].name;
}

void tol_worst_describe(const tol_worst *w, char *buf, size_t len)
{
    const char *own = w->own_searched ? "; the cases set different requirements: each case's worst cases are "
                                        "judged against its own" : "";
    char grid[200] = "";
    if (w->grid_levels)
        snprintf(grid, sizeof grid, ", a grid of %zu values a key over the box (1/%zu of each band apart), ",
                 w->grid_levels, w->grid_levels - 1);
    if (w->exhaustive)
        snprintf(buf, len, "all 2^%zu corners of %zu toleranced key%s in %zu case%s%schecked against the nominal "
                 "and a compass search inside the box down to 1/8 of each band (%zu runs)%s", w->ntol, w->ntol,
                 w->ntol == 1 ? "" : "s", w->ncases, w->ncases == 1 ? "" : "s", grid[0] ? grid : ", ", w->runs,
                 own);
    else
        snprintf(buf, len, "%zu toleranced keys are more than %d: searched from the sensitivities' signs, then "
                 "single flips until a whole pass improves nothing, then a compass search inside the box down to "
                 "1/8 of each band, not every corner (%zu runs in %zu case%s)%s", w->ntol, TOL_EXHAUSTIVE_MAX,
                 w->runs, w->ncases, w->ncases == 1 ? "" : "s", own);
}

static int is_corner(const double *u, size_t k)
{
    for (size_t j = 0; j < k; j++)
        if (fabs(u[j]) != 1.0)
            return 0;
    return 1;
}

void tol_worst_warning(const design *d, const tol_worst *w, tol_goal g, char *buf, size_t len)
{
    const tol_worst_one *o = &w->w[g];
    size_t n = 0, named = 0;
    buf[0] = '\0';
    if (!o->found || is_corner(o->u, w->ntol))
        return;
    n += (size_t)snprintf(buf, len, "%s is not monotone in", tol_goal_name(g));
    for (size_t j = 0; j < w->ntol && n < len; j++)
        if (fabs(o->u[j]) < 1.0) {
            double f;
            const char *un = study_key_unit(d->tol[j].key, &f);
            n += (size_t)snprintf(buf + n, len - n, "%s %s.%s (worst at %.6g%s%s, u = %+.3f of its band)",
                                  named++ ? "," : "", settings_table[d->tol[j].key].group,
                                  settings_table[d->tol[j].key].name, o->values[j] / f, un[0] ? " " : "", un,
                                  o->u[j]);
        }
    if (n < len) {
        double a = fabs(o->objective), c = fabs(o->corner_objective);
        if (isfinite(a) && isfinite(c) && c > 0)
            snprintf(buf + n, len - n, ": its worst value is inside the band, %.3g %% beyond the worst corner's",
                     100.0 * fabs(a - c) / c);
        else
            snprintf(buf + n, len - n, ": its worst value is inside the band");
    }
}

ds_status tol_case_design(const design *d, size_t index, design *out, diag *e)
{
    *out = *d;
    if (index == 0)
        return DS_OK;
    if (index > d->ncases)
        return diag_fail(e, DS_ERR_INPUT, "no case %zu", index);
    ds_status st = design_apply_case(out, &d->cases[index - 1], e);
    if (st == DS_OK)
        st = design_validate(out, e);
    if (st != DS_OK) {
        char msg[sizeof e->msg];
        snprintf(msg, sizeof msg, "%s", e->msg);
        diag_fail(e, st, "case %s: %s", d->cases[index - 1].name, msg);
    }
    return st;
}

double tol_nominal(const design *d, const design_tolerance *t)
{
    return design_get(d, t->key);
}

double tol_band(const design *d, const design_tolerance *t)
{
    return t->relative ? fabs(tol_nominal(d, t)) * t->amount / 100.0 : t->amount;
}

ds_status tol_check(const design *d, diag *e)
{
    char why[512], key[96];
    for (size_t k = 0; k < d->ntol; k++) {
        const design_tolerance *t = &d->tol[k];
        double x = tol_nominal(d, t), b = tol_band(d, t);
        snprintf(key, sizeof key, "%s.%s", settings_table[t->key].group, settings_table[t->key].name);
        if (!isfinite(x))
            return diag_fail(e, DS_ERR_INPUT, "tolerances.%s (%s): the key has no value to vary", key,
                             t->origin[0] ? t->origin : "--set");
        for (int s = -1; s <= 1; s += 2)
            if (design_check_value(t->key, x + s * b, why, sizeof why) != 0)
                return diag_fail(e, DS_ERR_INPUT, "tolerances.%s (%s): at %s the band: %s", key,
                                 t->origin[0] ? t->origin : "--set", s < 0 ? "the low end of" : "the high end of",
                                 why);
    }
    return DS_OK;
}

void tol_values(const design *d, const double *u, double *values)
{
    for (size_t k = 0; k < d->ntol; k++)
        values[k] = tol_nominal(d, &d->tol[k]) + u[k] * tol_band(d, &d->tol[k]);
}

void tol_set_values(design *d, const double *values)
{
    for (size_t k = 0; k < d->ntol; k++)
        design_assign_number(d, d->tol[k].key, values[k]); /* inside the checked band */
}

size_t tol_worst_rows(const tol_worst *w)
{
    return TOL_GOALS + w->nown;
}

const tol_worst_one *tol_worst_row(const tol_worst *w, size_t i)
{
    return i < TOL_GOALS ? &w->w[i] : &w->own[i - TOL_GOALS];
}

void tol_worst_verdict(const design *d, const tol_worst *w, int *fails, int *judged, char *buf, size_t len)
{
    size_t n = 0;
    *fails = *judged = 0;
    size_t rows = tol_worst_rows(w);
    for (size_t i = 0; i < rows; i++) {
        const tol_worst_one *o = tol_worst_row(w, i);
        if (!o->found || o->run.reqs.n == 0)
            continue;
        ++*judged;
        *fails += !o->run.reqs.all_pass;
    }
    *fails += (int)w->own_dropped;
    *judged += (int)w->own_dropped;
    if (!buf)
        return;
    if (*judged == 0) {
        snprintf(buf, len, "no requirements");
        return;
    }
    if (*fails == 0) {
        snprintf(buf, len, "all %d worst cases pass", *judged);
        return;
    }
    n = (size_t)snprintf(buf, len, "%d of %d worst cases FAIL:", *fails, *judged);
    for (size_t i = 0, first = 1; i < rows && n < len; i++) {
        const tol_worst_one *o = tol_worst_row(w, i);
        if (!o->found || o->run.reqs.n == 0 || o->run.reqs.all_pass)
            continue;
        n += (size_t)snprintf(buf + n, len - n, "%s %s (%s%s) fails", first ? "" : ";", tol_goal_name(o->goal),
                              tol_case_name(d, o->case_index), i >= TOL_GOALS ? ", its own requirements" : "");
        first = 0;
        for (size_t k = 0, named = 0; k < o->run.reqs.n && n < len; k++)
            if (!o->run.reqs.r[k].pass)
                n += (size_t)snprintf(buf + n, len - n, "%s %s", named++ ? "," : "", o->run.reqs.r[k].name);
    }
    if (w->own_dropped && n < len)
        snprintf(buf + n, len - n, "; and %zu more of the cases' own worst cases (--worst-case --case NAME shows "
                 "each case's)", w->own_dropped);
}

/* The search's state: the case's nominal design (base), a scratch copy (w)
 * whose toleranced keys each run sets. */
typedef struct search {
    const design *base;
    design *w;
    size_t case_index;
    tol_worst *out;
    tol_progress_fn progress;
    void *user;
    size_t planned;             /* runs over all cases, for the progress */
    double margin;              /* keep a point only when worse by this
                                   fraction (0 on corners; inside the box,
                                   more than the solver's noise)          */
    struct seen *seen;          /* the points the search inside has run   */
    size_t nseen, capseen;
    tol_memo *memo;             /* the runs of an earlier search of the
                                   design (NULL: none; tol_memo)          */
} search;

typedef struct seen {
    double u[DESIGN_TOL_MAX];
    double obj[TOL_GOALS];
} seen;

/* Run corner U and keep it for every goal it is worse for.  *OBJ (may be
 * NULL) receives the objectives. */
static ds_status run_point(search *s, const double *u, double obj[TOL_GOALS], diag *e)
{
    double values[DESIGN_TOL_MAX];
    run_result r;
    size_t k = s->base->ntol;
    ds_status st = DS_OK;
    tol_values(s->base, u, values);
    tol_set_values(s->w, values);
    if (s->memo && tol_memo_get(s->memo, s->case_index, u, k, &r.model)) {
        /* run before on the same design but for its requirements: judged
         * again, with the margins, as run_design judges a run */
        run_judge(s->w, NULL, &r);
    } else {
        st = run_design(s->w, &r, e);
        if (st == DS_OK && s->memo)
            tol_memo_put(s->memo, s->case_index, u, k, &r.model);
    }
    s->out->runs++;
    if (st != DS_OK)
        return st;
    if (s->progress && s->progress(s->out->runs, s->planned, s->user))
        return diag_fail(e, DS_ERR_INTERRUPTED, "the worst-case search stopped after %zu of about %zu runs", s->out->runs,
                         s->planned);
    for (int g = 0; g < TOL_GOALS; g++) {
        tol_worst_one *o = &s->out->w[g];
        double v = o->searched ? tol_goal_value_asked((tol_goal)g, &r, o->requirement != NULL) : -HUGE_VAL;
        if (obj)
            obj[g] = v;
        if (v == -HUGE_VAL || (o->found && !(v > o->objective + s->margin * fabs(o->objective))))
            continue;
        o->found = 1;
        o->objective = v;
        o->case_index = s->case_index;
        memcpy(o->u, u, s->base->ntol * sizeof *u);
        memcpy(o->values, values, s->base->ntol * sizeof *values);
        o->run = r;
    }
    return DS_OK;
}

/* The points of a pass over the box: LEVELS 0, the 2^k corners (bit j of
 * the counter set means u_j = +1); else the grid of LEVELS values per key,
 * u_j = -1 + 2 d_j / (LEVELS - 1) with d the counter's digits in base
 * LEVELS, its corners left out (the corners' pass has run them). */
static size_t pass_count(size_t k, size_t levels)
{
    size_t n = 1;
    for (size_t j = 0; j < k; j++)
        n *= levels ? levels : 2;
    return n;
}

/* Point M of the pass into U; 0 when it is not run (a corner of the grid). */
static int pass_point(size_t m, size_t k, size_t levels, double *u)
{
    int inside = 0;
    for (size_t j = 0; j < k; j++) {
        if (!levels) {
            u[j] = (m >> j) & 1 ? 1.0 : -1.0;
            continue;
        }
        size_t d = m % levels;
        m /= levels;
        u[j] = d == levels - 1 ? 1.0 : -1.0 + 2.0 * (double)d / (double)(levels - 1);
        inside |= d != 0 && d != levels - 1;
    }
    return !levels || inside;
}

/* Every point of the pass (corners or grid), in counter order. */
static ds_status all_corners(search *s, size_t levels, diag *e)
{
    size_t k = s->base->ntol, n = pass_count(k, levels);
    double u[DESIGN_TOL_MAX];
    for (size_t m = 0; m < n; m++) {
        if (!pass_point(m, k, levels, u))
            continue;
        ds_status st = run_point(s, u, NULL, e);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* The box grid's levels per key for K keys: the most, up to TOL_GRID_LEVELS_MAX,
 * whose grid holds at most TOL_GRID_RUNS (TOL_GRID_RUNS_COMPLIANT when the
 * latch is compliant: its runs cost milliseconds) points; 0 (no grid) when
 * 3 levels would hold more. */
static size_t grid_levels(const design *d, size_t k)
{
    size_t budget = design_get(d, S_LATCH_K) > 0 ? TOL_GRID_RUNS_COMPLIANT : TOL_GRID_RUNS, best = 0;
    for (size_t m = 3; m <= TOL_GRID_LEVELS_MAX; m++) {
        size_t n = 1, j = 0;
        for (; j < k && n <= budget; j++)
            n *= m;
        if (n > budget)
            break;
        best = m;
    }
    return best;
}

/* Every corner on threads (no progress hook): the masks split into
 * contiguous blocks, one per thread, each keeping its own worst; merged in
 * block order with the same strict ">" the sequential loop uses, so the
 * earliest corner wins a tie and the answer is the sequential one. */
#define CORNER_THREADS_MAX TOL_THREADS_MAX

typedef struct corner_shared {
    atomic_size_t done;           /* corners run by every thread          */
    atomic_int stop;              /* the progress hook asked to stop      */
    atomic_uint finished;         /* threads that have ended              */
} corner_shared;

typedef struct corner_job {
    const design *base;
    size_t case_index, from, to;  /* pass points [from, to)               */
    size_t levels;                /* the pass: 0 corners, else the grid's  */
    corner_shared *shared;
    tol_worst local;
    ds_status st;
    diag e;
    model_stop stop;              /* the starting thread's stop hook        */
    tol_memo *memo;               /* the search's (NULL: none)              */
} corner_job;

static void *corner_worker(void *arg)
{
    corner_job *j = arg;
    model_stop_set(j->stop);
    design *w = malloc(sizeof *w);
    double u[DESIGN_TOL_MAX];
    size_t k = j->base->ntol;
    if (!w) {
        j->st = diag_fail(&j->e, DS_ERR_NOMEM, "out of memory");
        atomic_fetch_add(&j->shared->finished, 1);
        return NULL;
    }
    *w = *j->base;
    search s = { j->base, w, j->case_index, &j->local, NULL, NULL, 0, 0.0, NULL, 0, 0, j->memo };
    for (size_t m = j->from; m < j->to && j->st == DS_OK && !atomic_load(&j->shared->stop); m++) {
        if (!pass_point(m, k, j->levels, u))
            continue;
        j->st = run_point(&s, u, NULL, &j->e);
        atomic_fetch_add(&j->shared->done, 1);
    }
    atomic_fetch_add(&j->shared->finished, 1);
    free(w);
    return NULL;
}

static ds_status all_corners_threaded(search *s, unsigned nth, size_t levels, diag *e)
{
    size_t n = pass_count(s->base->ntol, levels);
    size_t total = levels ? n - ((size_t)1 << s->base->ntol) : n; /* the points run */
    pthread_t th[CORNER_THREADS_MAX];
    int started[CORNER_THREADS_MAX] = { 0 };
    corner_job *jobs = calloc(nth, sizeof *jobs);
    corner_shared shared;
    size_t before = s->out->runs;
    ds_status st = DS_OK;
    if (!jobs)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    atomic_init(&shared.done, 0);
    atomic_init(&shared.stop, 0);
    atomic_init(&shared.finished, 0);
    /* the hook is called before any corner too: a stop asked already is honoured */
    if (s->progress && s->progress(before, s->planned, s->user))
        atomic_store(&shared.stop, 1);
    for (unsigned t = 0; t < nth; t++) {
        jobs[t].shared = &shared;
        jobs[t].base = s->base;
        jobs[t].case_index = s->case_index;
        jobs[t].from = n * t / nth;
        jobs[t].to = n * (t + 1) / nth;
        jobs[t].levels = levels;
        jobs[t].stop = model_stop_get();
        jobs[t].memo = s->memo;
        for (int g = 0; g < TOL_GOALS; g++) {
            jobs[t].local.w[g].searched = s->out->w[g].searched;
            jobs[t].local.w[g].requirement = s->out->w[g].requirement;
        }
        started[t] = pthread_create(&th[t], NULL, corner_worker, &jobs[t]) == 0;
        if (!started[t])
            corner_worker(&jobs[t]);
    }
    /* progress from this thread while the workers run */
    while (s->progress) {
        size_t done = atomic_load(&shared.done);
        if (done >= total || atomic_load(&shared.finished) >= nth)
            break;
        if (s->progress(before + done, s->planned, s->user)) {
            atomic_store(&shared.stop, 1);
            break;
        }
        struct timespec ts = { 0, 50 * 1000 * 1000 };
        nanosleep(&ts, NULL);
    }
    for (unsigned t = 0; t < nth; t++)
        if (started[t])
            pthread_join(th[t], NULL);
    if (atomic_load(&shared.stop)) {
        size_t done = atomic_load(&shared.done);
        free(jobs);
        s->out->runs = before + done;
        return diag_fail(e, DS_ERR_INTERRUPTED, "the worst-case search stopped after %zu of about %zu runs", s->out->runs,
                         s->planned);
    }
    for (unsigned t = 0; t < nth && st == DS_OK; t++) {
        s->out->runs += jobs[t].local.runs;
        if (jobs[t].st != DS_OK) {
            *e = jobs[t].e;
            st = jobs[t].st;
            break;
        }
        for (int g = 0; g < TOL_GOALS; g++) {
            const tol_worst_one *o = &jobs[t].local.w[g];
            tol_worst_one *dst = &s->out->w[g];
            if (o->found && (!dst->found || o->objective > dst->objective))
                *dst = *o;
        }
    }
    free(jobs);
    return st;
}

/* k > TOL_EXHAUSTIVE_MAX: the sign of each key's effect on each goal from
 * one-at-a-time runs at u_j = +-1, the corner those signs point to, then one
 * pass of single flips from it, kept when they make it worse. */
static ds_status by_sensitivities(search *s, diag *e)
{
    size_t k = s->base->ntol;
    double u[DESIGN_TOL_MAX] = { 0 }, up[DESIGN_TOL_MAX][TOL_GOALS], dn[DESIGN_TOL_MAX][TOL_GOALS];
    double obj[TOL_GOALS];
    ds_status st = run_point(s, u, NULL, e);
    for (size_t j = 0; j < k && st == DS_OK; j++) {
        u[j] = 1.0;
        st = run_point(s, u, up[j], e);
        u[j] = -1.0;
        if (st == DS_OK)
            st = run_point(s, u, dn[j], e);
        u[j] = 0.0;
    }
    for (int g = 0; g < TOL_GOALS && st == DS_OK; g++) {
        double c[DESIGN_TOL_MAX], best;
        if (g >= TOL_MAX_LATCH_TORQUE && !s->out->w[g].found)
            continue; /* not asked for, or a rigid latch: nothing to judge */
        for (size_t j = 0; j < k; j++)
            c[j] = dn[j][g] > up[j][g] ? -1.0 : 1.0;
        if ((st = run_point(s, c, obj, e)) != DS_OK)
            break;
        best = obj[g];
        /* single flips, pass after pass, until a whole pass improves nothing */
        for (size_t pass = 0, better = 1; better && pass < k && st == DS_OK; pass++) {
            better = 0;
            for (size_t j = 0; j < k && st == DS_OK; j++) {
                c[j] = -c[j];
                st = run_point(s, c, obj, e);
                if (st == DS_OK && obj[g] > best + 1e-9 * fabs(best)) {
                    best = obj[g];
                    better = 1;
                } else {
                    c[j] = -c[j];
                }
            }
        }
    }
    return st;
}

/* run_point for the search inside the box: a point it has run already is
 * not run again (the compass returns to its points). */
static ds_status inside_point(search *s, const double *u, double obj[TOL_GOALS], diag *e)
{
    size_t k = s->base->ntol;
    for (size_t i = 0; i < s->nseen; i++)
        if (memcmp(s->seen[i].u, u, k * sizeof *u) == 0) {
            memcpy(obj, s->seen[i].obj, sizeof s->seen[i].obj);
            return DS_OK;
        }
    ds_status st = run_point(s, u, obj, e);
    if (st != DS_OK)
        return st;
    if (s->nseen == s->capseen) {
        size_t cap = s->capseen ? 2 * s->capseen : 256;
        seen *n = realloc(s->seen, cap * sizeof *n);
        if (!n)
            return DS_OK; /* not kept: only run again */
        s->seen = n;
        s->capseen = cap;
    }
    memcpy(s->seen[s->nseen].u, u, k * sizeof *u);
    memcpy(s->seen[s->nseen].obj, obj, sizeof s->seen[s->nseen].obj);
    s->nseen++;
    return DS_OK;
}

#define COMPASS_STEPS 3      /* moves of 1/2, 1/4, 1/8 of a band */

/* Compass search for goal G inside the box from U (changed): poll every
 * key +-h (within the band), move to the worst poll while it is worse by
 * more than s->margin, halve h when none is; stop after h = 1/8. */
static ds_status compass(search *s, int g, double *u, diag *e)
{
    size_t k = s->base->ntol;
    double obj[TOL_GOALS], best;
    ds_status st = inside_point(s, u, obj, e);
    if (st != DS_OK)
        return st;
    best = obj[g];
    if (!isfinite(best))
        return DS_OK; /* does not latch: the longest there is, or does not count */
    double h = 0.5;
    for (int level = 0; level < COMPASS_STEPS; level++, h *= 0.5) {
        for (size_t moves = 0; moves < k + 1; moves++) {
            size_t bj = k;
            double bx = 0.0, bv = best;
            for (size_t j = 0; j < k; j++)
                for (int sg = -1; sg <= 1; sg += 2) {
                    double x = fmax(-1.0, fmin(1.0, u[j] + sg * h)), keep = u[j];
                    if (x == keep)
                        continue;
                    u[j] = x;
                    st = inside_point(s, u, obj, e);
                    u[j] = keep;
                    if (st != DS_OK)
                        return st;
                    if (obj[g] > bv + s->margin * fabs(bv)) {
                        bv = obj[g];
                        bj = j;
                        bx = x;
                    }
                }
            if (bj == k || !isfinite(bv))
                break;
            u[bj] = bx;
            best = bv;
        }
    }
    /* then each key by golden section within +-1/8 of the band about it
       (at an edge of the band: the 1/8 inside it, where a peak just inside
       a corner lies between the corner and the compass's smallest move),
       to 1/1000 of the band */
    for (size_t j = 0; j < k; j++) {
        const double r = 0.6180339887498949;
        double a = fmax(-1.0, u[j] - 0.125), b = fmin(1.0, u[j] + 0.125), keep = u[j];
        double x1 = b - r * (b - a), x2 = a + r * (b - a), f1, f2;
        u[j] = x1;
        if ((st = inside_point(s, u, obj, e)) != DS_OK)
            return st;
        f1 = obj[g];
        u[j] = x2;
        if ((st = inside_point(s, u, obj, e)) != DS_OK)
            return st;
        f2 = obj[g];
        while (b - a > 1e-3 && isfinite(f1) && isfinite(f2)) {
            if (f1 >= f2) {
                b = x2; x2 = x1; f2 = f1;
                x1 = b - r * (b - a);
                u[j] = x1;
            } else {
                a = x1; x1 = x2; f1 = f2;
                x2 = a + r * (b - a);
                u[j] = x2;
            }
            if ((st = inside_point(s, u, obj, e)) != DS_OK)
                return st;
            if (u[j] == x1)
                f1 = obj[g];
            else
                f2 = obj[g];
        }
        double fb = fmax(f1, f2);
        u[j] = fb > best + s->margin * fabs(best) ? (f1 >= f2 ? x1 : x2) : keep;
        if (u[j] != keep)
            best = fb;
    }
    return DS_OK;
}

/* The nominal, and a compass search from the worst point so far of each
 * goal (when it is in this case) and from the nominal. */
static ds_status interior(search *s, diag *e)
{
    size_t k = s->base->ntol;
    double u[DESIGN_TOL_MAX];
    ds_status st = DS_OK;
    double nominal[TOL_GOALS], corner[TOL_GOALS];
    s->margin = 1e-6;
    for (int g = 0; g < TOL_GOALS; g++)
        corner[g] = s->out->w[g].found ? s->out->w[g].objective : -HUGE_VAL;
    memset(u, 0, sizeof u);
    if ((st = inside_point(s, u, nominal, e)) != DS_OK)
        return st;
    for (int g = 0; g < TOL_GOALS && st == DS_OK; g++) {
        tol_worst_one *o = &s->out->w[g];
        if (o->found && o->case_index == s->case_index) {
            memcpy(u, o->u, k * sizeof *u);
            st = compass(s, g, u, e);
        }
        /* from the nominal too when it is worse than every corner */
        memset(u, 0, sizeof u);
        if (st == DS_OK && nominal[g] > corner[g])
            st = compass(s, g, u, e);
    }
    s->margin = 0.0;
    free(s->seen);
    s->seen = NULL;
    s->nseen = s->capseen = 0;
    return st;
}

/* The goals searched: the fixed ones, and for each requirement that the
 * design or one of the cases searched sets, the goal of its failing
 * direction.  A requirement without a goal is an error: it would pass
 * unsearched.  BASE is scratch. */
static ds_status ask_goals(const design *d, size_t first_case, size_t last_case, design *base, tol_worst *out,
                           diag *e)
{
    run_reqs q;
    for (int g = 0; g < TOL_GOALS; g++)
        out->w[g].searched = tol_goal_always((tol_goal)g);
    for (size_t c = first_case; c <= last_case; c++) {
        ds_status st = tol_case_design(d, c, base, e);
        if (st != DS_OK)
            return st;
        run_requirements_list(base, &q);
        for (size_t k = 0; k < q.n; k++) {
            tol_goal g = tol_goal_for(q.r[k].q, q.r[k].is_min);
            if (g == TOL_GOALS)
                return diag_fail(e, DS_ERR_INPUT, "--worst-case cannot judge requirements.%s: no worst-case "
                                 "goal looks for its %s value (a defect of deploysim: please report it)",
                                 q.r[k].name, q.r[k].is_min ? "lowest" : "highest");
            out->w[g].searched = 1;
            out->w[g].requirement = q.r[k].name;
        }
    }
    return DS_OK;
}

/* Whether cases FIRST..LAST of D set different requirements (which keys,
 * or their limits).  BASE is scratch. */
static int reqs_differ(const design *d, size_t first, size_t last, design *base)
{
    run_reqs q0, q;
    for (size_t c = first; c <= last; c++) {
        diag e = { "" };
        if (tol_case_design(d, c, base, &e) != DS_OK)
            return 1;
        run_requirements_list(base, c == first ? &q0 : &q);
        if (c == first)
            continue;
        if (q.n != q0.n)
            return 1;
        for (size_t k = 0; k < q.n; k++)
            if (q.r[k].key != q0.r[k].key || !(q.r[k].limit == q0.r[k].limit))
                return 1;
    }
    return 0;
}

ds_status tol_worst_case(const design *d, size_t first_case, size_t last_case,
                         tol_worst *out, diag *e)
{
    return tol_worst_case_ex(d, first_case, last_case, NULL, NULL, out, e);
}

/* One case C's search: its corners (or the sensitivities' search), then
 * inside its box from its own worst corners, for the goals that the cases
 * ASK_FIRST..ASK_LAST ask for (ask_goals). */
static ds_status search_case(const design *d, size_t c, size_t ask_first, size_t ask_last, unsigned nth,
                             tol_memo *memo, tol_progress_fn progress, void *user, tol_worst *out, diag *e)
{
    design *base = malloc(sizeof *base), *w = malloc(sizeof *w);
    ds_status st = DS_OK;
    memset(out, 0, sizeof *out);
    out->ntol = d->ntol;
    out->exhaustive = d->ntol <= TOL_EXHAUSTIVE_MAX;
    if (!base || !w) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    if ((st = ask_goals(d, ask_first, ask_last, base, out, e)) != DS_OK)
        goto cleanup;
    size_t ngoals = 0;
    for (int g = 0; g < TOL_GOALS; g++)
        ngoals += out->w[g].searched != 0;
    if ((st = tol_case_design(d, c, base, e)) != DS_OK || (st = tol_check(base, e)) != DS_OK)
        goto cleanup;
    *w = *base;
    size_t k = d->ntol, per = out->exhaustive ? (size_t)1 << k : 1 + 2 * k + ngoals * (1 + 2 * k);
    per += 2 * ngoals * (1 + COMPASS_STEPS * 2 * k); /* the search inside, about */
    search s = { base, w, c, out, progress, user, per, 0.0, NULL, 0, 0, memo };
    if (!out->exhaustive)
        st = by_sensitivities(&s, e);
    else if (nth < 2 || ((size_t)1 << k) < 64)
        st = all_corners(&s, 0, e);
    else
        st = all_corners_threaded(&s, nth, 0, e);
    /* then the grid over the box (a worse point between the corners: a
       response with two peaks inside), before the local search */
    out->grid_levels = out->exhaustive ? grid_levels(base, k) : 0;
    if (st == DS_OK && out->grid_levels) {
        size_t levels = out->grid_levels, pts = pass_count(k, levels) - ((size_t)1 << k);
        s.planned += pts;
        st = nth < 2 || pts < 64 ? all_corners(&s, levels, e) : all_corners_threaded(&s, nth, levels, e);
    }
    if (st != DS_OK)
        goto cleanup;
    out->ncases = 1;
    /* the worst corners, then inside the box */
    for (int g = 0; g < TOL_GOALS; g++)
        out->w[g].corner_objective = out->w[g].objective;
    *w = *base;
    search in = { base, w, c, out, progress, user, per > out->runs ? per : out->runs + 1, 0.0, NULL, 0, 0, memo };
    if ((st = interior(&in, e)) != DS_OK)
        goto cleanup;
    for (int g = 0; g < TOL_GOALS; g++) {
        out->w[g].goal = (tol_goal)g;
        out->w[g].method = !out->exhaustive ? "search"
                         : is_corner(out->w[g].u, d->ntol) ? "corners" : "corners+interior";
    }
cleanup:
    free(base);
    free(w);
    return st;
}

/* The progress of case I of N searched one after the other. */
typedef struct case_progress {
    tol_progress_fn fn;
    void *user;
    size_t before;              /* runs of the cases before               */
    size_t left;                /* cases left, this one included          */
} case_progress;

static int case_progress_fn(size_t done, size_t total, void *user)
{
    const case_progress *p = user;
    return p->fn(p->before + done, p->before + total * p->left, p->user);
}

/* The requirement of ONE's case that asks for ONE's goal, when it fails
 * there (NULL: none, or it passes). */
static const run_req *goal_failure(const tol_worst_one *one)
{
    for (size_t k = 0; one->found && k < one->run.reqs.n; k++) {
        const run_req *r = &one->run.reqs.r[k];
        if (tol_goal_for(r->q, r->is_min) == one->goal && !r->pass)
            return r;
    }
    return NULL;
}

/* Whether ONE's run fails requirement KEY. */
static int fails_key(const tol_worst_one *one, settings_id key)
{
    for (size_t k = 0; one->found && k < one->run.reqs.n; k++)
        if (one->run.reqs.r[k].key == key && !one->run.reqs.r[k].pass)
            return 1;
    return 0;
}

/* The cases on threads (tol_threads_cases): each case's search alone, on
 * one thread, into ONES[c - FIRST]. */
typedef struct cases_job {
    const design *d;
    size_t first, last;
    tol_memo *memo;
    tol_worst *ones;
} cases_job;

static ds_status case_job(size_t c, tol_threads_progress_fn progress, void *puser, void *user, diag *e)
{
    const cases_job *j = user;
    return search_case(j->d, c, j->first, j->last, 1, j->memo, progress, puser, &j->ones[c - j->first], e);
}

static ds_status cases_threaded(const design *d, size_t first, size_t last, unsigned nth, tol_memo *memo,
                                tol_progress_fn progress, void *user, tol_worst *ones, diag *e)
{
    /* the runs planned about, until the cases say theirs: the cases'
     * corners, grid and search inside */
    size_t nc = last - first + 1, k = d->ntol, est = k <= TOL_EXHAUSTIVE_MAX ? ((size_t)1 << k) : 1 + 2 * k;
    est = nc * (est + 2 * (1 + COMPASS_STEPS * 2 * k));
    cases_job j = { d, first, last, memo, ones };
    return tol_threads_cases(first, last, nth, est, case_job, &j, progress, user, e);
}

ds_status tol_worst_case_ex(const design *d, size_t first_case, size_t last_case, tol_progress_fn progress,
                            void *user, tol_worst *out, diag *e)
{
    return tol_worst_case_memo(d, first_case, last_case, progress, user, NULL, out, e);
}

ds_status tol_worst_case_memo(const design *d, size_t first_case, size_t last_case, tol_progress_fn progress,
                              void *user, tol_memo *memo, tol_worst *out, diag *e)
{
    if (last_case > d->ncases)
        last_case = d->ncases;
    if (first_case >= last_case)
        return search_case(d, first_case, first_case, first_case, tol_threads_get(), memo, progress, user,
                           out, e);
    /* each case on its own, each goal's worst over them; the cases' own
       failures kept as candidates for the own rows */
    size_t ncand = 0, nc = last_case - first_case + 1;
    tol_worst *one = malloc(sizeof *one), *ones = NULL, *one_buf = one;
    tol_worst_one *cand = malloc(nc * TOL_GOALS * sizeof *cand);
    design *scratch = malloc(sizeof *scratch);
    ds_status st = DS_OK;
    memset(out, 0, sizeof *out);
    out->ntol = d->ntol;
    out->exhaustive = d->ntol <= TOL_EXHAUSTIVE_MAX;
    if (!one || !cand || !scratch) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    unsigned nth = tol_threads_get();
    if (nth >= 2) {
        ones = malloc(nc * sizeof *ones);
        if (!ones) {
            st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
            goto cleanup;
        }
        if ((st = cases_threaded(d, first_case, last_case, nth, memo, progress, user, ones, e)) != DS_OK)
            goto cleanup;
    }
    for (size_t c = first_case; c <= last_case; c++) {
        if (ones) {
            one = &ones[c - first_case];
        } else {
            case_progress cp = { progress, user, out->runs, last_case - c + 1 };
            st = search_case(d, c, first_case, last_case, 1, memo, progress ? case_progress_fn : NULL, &cp, one, e);
            if (st != DS_OK)
                goto cleanup;
        }
        out->runs += one->runs;
        out->ncases++;
        out->grid_levels = one->grid_levels;
        for (int g = 0; g < TOL_GOALS; g++) {
            tol_worst_one *o = &out->w[g];
            const tol_worst_one *n = &one->w[g];
            if (n->found && (!o->found || n->objective > o->objective))
                *o = *n; /* (a later case only when strictly worse) */
            o->searched = n->searched;
            o->requirement = n->requirement;
            o->goal = (tol_goal)g;
            if (goal_failure(n))
                cand[ncand++] = *n;
        }
    }
    out->own_searched = reqs_differ(d, first_case, last_case, scratch);
    for (size_t i = 0; i < ncand; i++) {
        const tol_worst_one *row = &out->w[cand[i].goal];
        const run_req *r = goal_failure(&cand[i]);
        if (cand[i].case_index == row->case_index || fails_key(row, r->key))
            continue; /* the row is that run, or fails that requirement too */
        if (out->nown < TOL_OWN_MAX)
            out->own[out->nown++] = cand[i];
        else
            out->own_dropped++;
    }
cleanup:
    free(one_buf);
    free(ones);
    free(cand);
    free(scratch);
    return st;
}

/* Without motorisation_margin_min set (in the design or a case), the
 * standards' own bound, a margin not below 0 (ECSS-E-ST-33-01C 4.7.5.3,
 * NASA-STD-5017B eq. 4-1; margin.h), is still searched over the
 * tolerances, as that requirement at 0 would be: a corner (or point
 * inside) below 0 is a warning naming it.  W is scratch. */
ds_status tol_margin_below_zero(const design *d, size_t first, size_t last, tol_progress_fn progress, void *user,
                                tol_memo *memo, tol_worst *w, diag_warnings *rw, diag *e)
{
    int set = isfinite(d->num[S_REQ_MOTOR_MARGIN]);
    for (size_t c = 0; c < d->ncases && !set; c++)
        for (size_t k = 0; k < d->cases[c].n && !set; k++)
            set = d->cases[c].o[k].key == S_REQ_MOTOR_MARGIN;
    if (set)
        return DS_OK;
    design *m = malloc(sizeof *m);
    if (!m)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    *m = *d;
    ds_status st = design_set_value(m, S_REQ_MOTOR_MARGIN, 0.0, "--worst-case", e);
    if (st == DS_OK)
        st = tol_worst_case_memo(m, first, last, progress, user, memo, w, e);
    const tol_worst_one *one = &w->w[TOL_MIN_MOTOR_MARGIN];
    double v = st == DS_OK && one->found
                   ? run_quantity_value(&one->run.model, &one->run.margins, RUN_Q_MOTOR_MARGIN) : NAN;
    if (v < 0) {
        char at[640];
        size_t n = 0;
        at[0] = '\0';
        for (size_t k = 0; k < d->ntol && n < sizeof at; k++) {
            double f;
            const char *u = study_key_unit(d->tol[k].key, &f);
            n += (size_t)snprintf(at + n, sizeof at - n, "%s%s.%s = %.6g%s%s", k ? ", " : "",
                                  settings_table[d->tol[k].key].group, settings_table[d->tol[k].key].name,
                                  one->values[k] / f, u[0] ? " " : "", u);
        }
        diag_warn(rw, "the motorisation margin falls to %.3g within the tolerances (case %s: %s), below 0; "
                  "set requirements.motorisation_margin_min to judge it as a requirement", v,
                  tol_case_name(d, one->case_index), at);
    }
    free(m);
    return st;
}

ds_status tol_worst_design(const design *d, const tol_worst_one *one, design *out, diag *e)
{
    ds_status st = tol_case_design(d, one->case_index, out, e);
    for (size_t k = 0; k < d->ntol && st == DS_OK; k++)
        st = design_set_value(out, d->tol[k].key, one->values[k], "the worst case", e);
    return st;
}
