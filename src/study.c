/* SPDX-License-Identifier: MIT */
/* study: running a design at values of one key, sweeps, solving for a key
 * and the design window (see include/study.h; the ranges are
 * study_range.c's).  Threads: no global state; a worker thread may call
 * any of it on its own design. */
#include "study.h"

#include "margin.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- running the design at a value ------------------------------------- */

const char *study_key_unit(settings_id key, double *si_per_unit)
{
    const settings_info *s = &settings_table[key];
    const char *unit = s->display_unit[0] ? s->display_unit : units_si_name(s->dim);
    if (si_per_unit)
        *si_per_unit = settings_display_factor(key);
    return unit;
}

/* One copy of the design, changed at one key per run. */
typedef struct evalctx {
    design *work;
    settings_id key;
    int validate;            /* the key takes part in cross-key rules       */
    size_t runs;
} evalctx;

static ds_status ctx_init(evalctx *c, const design *d, settings_id key, diag *e)
{
    c->key = key;
    c->validate = key != S_CIRCUIT_REXT;
    c->runs = 0;
    c->work = malloc(sizeof *c->work);
    if (!c->work)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    *c->work = *d;
    return DS_OK;
}

static void ctx_free(evalctx *c)
{
    free(c->work);
    c->work = NULL;
}

static ds_status set_key(design *w, settings_id key, double x, int validate, const char *origin, diag *e)
{
    ds_status st;
    if (key == S_CIRCUIT_REXT && x >= 0 && x <= settings_table[key].max) {
        design_assign_number(w, key, x); /* the sweep's hot path: no origin text */
        return DS_OK;
    }
    if ((st = design_set_value(w, key, x, origin, e)) != DS_OK)
        return st;
    if (validate && (st = design_validate(w, e)) != DS_OK)
        return st;
    return DS_OK;
}

/* Run at X; DS_ERR_SOLVER is a failed point (message in E). */
static ds_status ctx_run(evalctx *c, double x, run_result *r, diag *e)
{
    ds_status st = set_key(c->work, c->key, x, c->validate, "the search", e);
    if (st != DS_OK)
        return st;
    c->runs++;
    return run_design(c->work, r, e);
}

const char *study_quantity_independent(const design *d, run_quantity q, settings_id key)
{
    if (key == S_LATCH_IMPACT_FRAC)
        return "it only decides which contacts count in latch_impacts";
    if (q == RUN_Q_MOTOR_MARGIN && key == S_CIRCUIT_REXT)
        return "a quasi-static margin: the motor is not turning";
    int at_arrival = q == RUN_Q_DEPLOY_TIME || q == RUN_Q_LATCH_SPEED || q == RUN_Q_LATCH_ENERGY;
    if (at_arrival && (key == S_LATCH_K || key == S_LATCH_D) && design_get(d, S_LATCH_FREE_PLAY) == 0.0)
        return "it is taken at the first arrival at the latch, before any contact with the stop or the pawl, "
               "which sits at the stop with latch.free_play = 0";
    return NULL;
}

ds_status study_run_at(const design *d, settings_id key, double x, run_result *r, diag *e)
{
    evalctx c;
    ds_status st = ctx_init(&c, d, key, e);
    if (st != DS_OK)
        return st;
    st = ctx_run(&c, x, r, e);
    ctx_free(&c);
    return st;
}

/* ---- sweeps ----------------------------------------------------------------- */

/* The values of an axis worth checking: both ends of a range, every value
 * of a list. */
static size_t corner_count(const study_range *r)
{
    return r->kind == STUDY_RANGE_LIST ? r->n : (r->n > 1 ? 2 : 1);
}

static double corner_value(const study_range *r, size_t k)
{
    return r->kind == STUDY_RANGE_LIST ? r->list[k] : study_range_value(r, k == 0 ? 0 : r->n - 1);
}

static ds_status check_corners(const design *d, design *w, const study_axis *axes, size_t naxes, diag *e)
{
    int any = 0;
    for (size_t a = 0; a < naxes; a++)
        any |= axes[a].key != S_CIRCUIT_REXT;
    if (!any)
        return DS_OK;
    size_t idx[STUDY_MAX_AXES] = { 0 }, total = 1;
    for (size_t a = 0; a < naxes; a++) {
        size_t c = corner_count(axes[a].range);
        if (total > 100000 / c)
            return DS_OK; /* long lists on several axes: checked as they run */
        total *= c;
    }
    for (size_t i = 0; i < total; i++) {
        ds_status st;
        *w = *d;
        for (size_t a = 0; a < naxes; a++)
            if ((st = set_key(w, axes[a].key, corner_value(axes[a].range, idx[a]), 0, "the sweep", e)) != DS_OK)
                return st;
        if ((st = design_validate(w, e)) != DS_OK)
            return st;
        for (size_t a = naxes; a-- > 0;) {
            if (++idx[a] < corner_count(axes[a].range))
                break;
            idx[a] = 0;
        }
    }
    return DS_OK;
}

ds_status study_sweep_check(const design *d, const study_axis *axes, size_t naxes, diag *e)
{
    design *w = malloc(sizeof *w);
    if (!w)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    ds_status st = check_corners(d, w, axes, naxes, e);
    free(w);
    return st;
}

ds_status study_sweep(const design *d, const study_axis *axes, size_t naxes,
                      const study_sweep_opts *opts, study_point_fn fn, void *user, diag *e)
{
    study_sweep_opts none = { 0.0, NULL, NULL, NULL, MODEL_AUTO };
    size_t idx[STUDY_MAX_AXES] = { 0 }, total = 1;
    ds_status st = DS_OK;
    int validate = 0;
    if (!opts)
        opts = &none;
    if (naxes > STUDY_MAX_AXES)
        return diag_fail(e, DS_ERR_INPUT, "at most %d swept keys", STUDY_MAX_AXES);
    for (size_t a = 0; a < naxes; a++) {
        if (axes[a].range->n == 0)
            return DS_OK;
        if (total > (size_t)STUDY_RANGE_MAX / axes[a].range->n)
            return diag_fail(e, DS_ERR_INPUT, "the sweep's grid has more than %u points", STUDY_RANGE_MAX);
        total *= axes[a].range->n;
        validate |= axes[a].key != S_CIRCUIT_REXT;
    }
    design *w = malloc(sizeof *w);
    if (!w)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    /* the cross-key rules (latch beyond start, R + R_ext > 0) are monotone
       in each value: checking every corner of the grid (each list value)
       finds a bad point before any row is written */
    if ((st = check_corners(d, w, axes, naxes, e)) != DS_OK) {
        free(w);
        return st;
    }
    *w = *d;
    study_point pt;
    run_result rr;
    diag ce = { "" };
    /* the margins do not depend on R_ext: computed again only where
     * another key changed */
    margin_report *margins = malloc(sizeof *margins);
    int margins_stale = 1;
    if (!margins) {
        free(w);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    memset(&pt, 0, sizeof pt);
    pt.naxes = naxes;
    pt.axes = axes;
    pt.design = w;
    for (size_t i = 0; i < total; i++) {
        for (size_t a = 0; a < naxes; a++) {
            double v = study_range_value(axes[a].range, idx[a]);
            if (i > 0 && v == pt.values[a])
                continue;
            pt.values[a] = v;
            if ((st = set_key(w, axes[a].key, v, 0, "the sweep", e)) != DS_OK)
                goto done;
            margins_stale |= axes[a].key != S_CIRCUIT_REXT;
        }
        if (margins_stale) {
            margin_from_design(w, margins);
            margins_stale = 0;
        }
        if (validate && (st = design_validate(w, e)) != DS_OK)
            goto done;
        pt.index = i;
        pt.r_ext = design_get(w, S_CIRCUIT_REXT);
        pt.result = NULL;
        pt.margins = margins;
        pt.reqs = NULL;
        pt.status = DS_OK;
        pt.error = NULL;
        if (opts->before && opts->before(&pt, user) != 0) {
            st = diag_fail(e, DS_ERR_IO, "the sweep was stopped");
            goto done;
        }
        /* "auto" never fails where the reduced model runs (model_run falls
         * back); the sample callback sees the rerun start again at t = 0 */
        st = run_design_at_margins(w, pt.r_ext, opts->kind, opts->dt, opts->sample, opts->sample_user, margins, &rr,
                                   &ce);
        if (st == DS_ERR_SOLVER) {
            pt.status = DS_ERR_SOLVER;
            pt.error = ce.msg;
        } else if (st != DS_OK) {
            diag_fail(e, st, "%s", ce.msg);
            goto done;
        } else {
            pt.reqs = &rr.reqs;
        }
        st = DS_OK;
        pt.result = &rr.model;
        if (fn && fn(&pt, user) != 0) {
            st = diag_fail(e, DS_ERR_IO, "the sweep was stopped");
            goto done;
        }
        for (size_t a = naxes; a-- > 0;) {
            if (++idx[a] < axes[a].range->n)
                break;
            idx[a] = 0;
        }
    }
done:
    free(w);
    free(margins);
    return st;
}

/* ---- searches ------------------------------------------------------------- */

/* Whether the design is valid (and runs) with KEY at X; W is scratch. */
static int valid_at(design *w, const design *d, settings_id key, double x)
{
    diag e = { "" };
    model_params p;
    *w = *d;
    if (set_key(w, key, x, key != S_CIRCUIT_REXT, "the search", &e) != DS_OK)
        return 0;
    return model_params_from_design(w, design_get(w, S_CIRCUIT_REXT), MODEL_AUTO, &p, &e) == DS_OK;
}

/* END, or where the design stops being valid between the valid V and END
 * (bisected), a thousandth of the way back towards V. */
static double valid_end(design *w, const design *d, settings_id key, double end, double v)
{
    if (valid_at(w, d, key, end))
        return end;
    double good = v, bad = end;
    for (int i = 0; i < 60; i++) {
        double m = 0.5 * (good + bad);
        if (valid_at(w, d, key, m))
            good = m;
        else
            bad = m;
    }
    return good + (v - good) * 1e-3;
}

void study_search_default(const design *d, settings_id key, study_search *s)
{
    const settings_info *in = &settings_table[key];
    s->key = key;
    s->progress = NULL;
    s->progress_user = NULL;
    /* the exact solver's runs cost microseconds: a grid ten times finer
       than a compliant latch's costs less than its grid did on rodas4 */
    int cheap = !(design_get(d, S_LATCH_K) > 0) && key != S_LATCH_K;
    s->scan = cheap ? 4800 : 400;
    s->log_floor = cheap ? 1e-6 : 1e-5;
    if (key == S_CIRCUIT_REXT) {
        s->from = 0.0;
        s->to = 1e4;
        return;
    }
    double v = design_get(d, key), lo = in->min, hi = in->max;
    if (in->dim == DIM_TEMPERATURE && isfinite(v)) {
        lo = fmax(lo, v - 200.0);
        hi = fmin(hi, v + 200.0);
    } else if (isfinite(v) && v > 0) {
        lo = fmax(lo, v / 1000.0);
        hi = fmin(hi, v * 1000.0);
    } else if (isfinite(v) && v < 0) {
        lo = fmax(lo, v * 1000.0);
        hi = fmin(hi, v / 1000.0);
    }
    if ((in->flags & SETF_MIN_OPEN) && lo <= in->min)
        lo = in->min + (hi - in->min) * 1e-9;
    /* where the design stops being valid (a winding resistance that turns
       negative at a low temperature), the search stops too */
    design *w = isfinite(v) ? malloc(sizeof *w) : NULL;
    if (w && valid_at(w, d, key, v)) {
        lo = valid_end(w, d, key, lo, v);
        hi = valid_end(w, d, key, hi, v);
    }
    free(w);
    s->from = lo;
    s->to = hi;
}

int study_search_is_log(const study_search *s)
{
    units_dim dim = settings_table[s->key].dim;
    return dim != DIM_ANGLE && dim != DIM_TEMPERATURE && s->from >= 0 && s->to > 0 &&
           (s->from == 0 || s->to / s->from > 100.0);
}

/* The first point of a log grid's logarithmic part. */
static double log_lo(const study_search *s)
{
    return fmax(s->from, s->to * (s->log_floor > 0 ? s->log_floor : 1e-5));
}

double study_search_point(const study_search *s, size_t k)
{
    size_t n = s->scan < 3 ? 3 : s->scan;
    if (k + 1 >= n)
        return s->to;
    if (k == 0)
        return s->from;
    if (study_search_is_log(s)) {
        double lo = log_lo(s);
        if (lo > s->from) /* from, then n - 1 points evenly in log lo .. to */
            return lo * exp(log(s->to / lo) * (double)(k - 1) / (double)(n - 2));
        return lo * exp(log(s->to / lo) * (double)k / (double)(n - 1));
    }
    return s->from + (s->to - s->from) * (double)k / (double)(n - 1);
}

study_resolution study_search_resolution(const study_search *s)
{
    size_t n = s->scan < 3 ? 3 : s->scan;
    study_resolution r = { 0.0, 0.0, NAN, NAN, NAN, NAN };
    if (study_search_is_log(s)) {
        double lo = log_lo(s);
        size_t m = lo > s->from ? n - 1 : n;
        r.absolute = lo - s->from;
        r.relative = expm1(log(s->to / lo) / (double)(m - 1));
    } else {
        r.absolute = (s->to - s->from) / (double)(n - 1);
    }
    return r;
}

static void describe_spacing(double absolute, double relative, double f, const char *u, char *buf, size_t len)
{
    if (relative > 0 && absolute > 0)
        snprintf(buf, len, "%.3g%s%s near 0, %.3g %% of the value above it", absolute / f, u[0] ? " " : "", u,
                 100.0 * relative);
    else if (relative > 0)
        snprintf(buf, len, "%.3g %% of the value", 100.0 * relative);
    else
        snprintf(buf, len, "%.3g%s%s", absolute / f, u[0] ? " " : "", u);
}

void study_resolution_describe(const study_resolution *r, settings_id key, char *buf, size_t len)
{
    double f;
    const char *u = study_key_unit(key, &f);
    describe_spacing(r->absolute, r->relative, f, u, buf, len);
    size_t n = strlen(buf);
    if (r->fine_to > r->fine_from && n < len) {
        char fine[160];
        describe_spacing(r->fine_absolute, r->fine_relative, f, u, fine, sizeof fine);
        snprintf(buf + n, len - n, "; within %.6g .. %.6g%s%s, where it latches: %s", r->fine_from / f,
                 r->fine_to / f, u[0] ? " " : "", u, fine);
    }
}

/* The spacing the guarantee allows at X. */
static double res_at(const study_resolution *r, double x)
{
    return fmax(r->absolute, r->relative * fabs(x));
}

/* Brent's root finder (R. P. Brent, Algorithms for Minimization without
 * Derivatives, 1973, ch. 4, "zero"): inverse quadratic interpolation or the
 * secant where it stays inside the bracket [b, c] and shrinks it fast
 * enough, else bisection.  F(a) and F(b) have opposite signs.  Returns the
 * end of the final bracket (width <= 4 eps |b| + tol) where |F| is least;
 * *OK is 0 when F returned NaN inside the bracket. */
typedef double (*root_fn)(double x, void *user);

static double brent_zero(root_fn f, void *u, double a, double b, double fa, double fb, double tol,
                         int *ok)
{
    double c = a, fc = fa, d = b - a, e = d;
    *ok = 1;
    for (int it = 0; it < 300; it++) {
        if (fabs(fc) < fabs(fb)) {
            a = b; b = c; c = a;
            fa = fb; fb = fc; fc = fa;
        }
        double tol1 = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * tol;
        double xm = 0.5 * (c - b);
        if (fabs(xm) <= tol1 || fb == 0.0)
            return b;
        if (fabs(e) >= tol1 && fabs(fa) > fabs(fb)) {
            double s = fb / fa, p, q;
            if (a == c) {
                p = 2.0 * xm * s;         /* secant */
                q = 1.0 - s;
            } else {                       /* inverse quadratic */
                double qq = fa / fc, r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0) q = -q; else p = -p;
            if (2.0 * p < fmin(3.0 * xm * q - fabs(tol1 * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol1 ? d : (xm > 0 ? tol1 : -tol1);
        fb = f(b, u);
        if (isnan(fb)) {
            *ok = 0;
            return fabs(fa) < fabs(fc) ? a : c;
        }
        if ((fb > 0 && fc > 0) || (fb <= 0 && fc <= 0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
    }
    return b;
}

/* ---- the refined scan (solve and design window) -------------------------- */

/* One judged run of the scan. */
typedef struct sample {
    double x;
    int ok;                      /* the run finished (else: solver failure) */
    int outcome;
    size_t reversals, sticks, switches;
    unsigned pass;               /* bit i: requirement i passes             */
    double q;                    /* the tracked quantity, SI; NaN: undefined */
    double g;                    /* smallest relative margin, -1: none      */
    double m[RUN_REQ_MAX];     /* each requirement's; NaN: undefined      */
} sample;

typedef struct scanner {
    evalctx c;
    study_search s;
    int track_q;                 /* 1: T's quantity (solve); 0: margins     */
    run_quantity q;
    size_t nreq;
    sample *v;
    size_t n, cap;
    study_resolution res;
    size_t budget;               /* runs the refinement may still spend     */
    size_t grid_done;            /* base grid points run (progress)         */
    ds_status hard;              /* an error that is not a failed point     */
    diag *e;
    int solver_failures;
} scanner;

static ds_status scan_init(scanner *sc, const design *d, const study_search *s, int track_q,
                           run_quantity q, diag *e)
{
    memset(sc, 0, sizeof *sc);
    sc->s = *s;
    if (sc->s.scan < 3)
        sc->s.scan = 3;
    sc->track_q = track_q;
    sc->q = q;
    sc->nreq = run_requirements_count(d);
    sc->res = study_search_resolution(&sc->s);
    sc->budget = 2 * sc->s.scan;
    sc->e = e;
    return ctx_init(&sc->c, d, s->key, e);
}

static void scan_free(scanner *sc)
{
    ctx_free(&sc->c);
    free(sc->v);
    sc->v = NULL;
}

/* Run at X into *P; a failed solver is a sample too (ok = 0). */
static ds_status scan_eval(scanner *sc, double x, sample *p)
{
    run_result rr;
    const model_result *r = &rr.model;
    const run_reqs *q = &rr.reqs;
    diag ce = { "" };
    memset(p, 0, sizeof *p);
    p->x = x;
    p->q = NAN;
    p->g = -1.0;
    for (size_t i = 0; i < RUN_REQ_MAX; i++)
        p->m[i] = NAN;
    ds_status st = ctx_run(&sc->c, x, &rr, &ce);
    if (st != DS_OK && st != DS_ERR_SOLVER) {
        sc->hard = st;
        return diag_fail(sc->e, st, "%s", ce.msg);
    }
    if (sc->s.progress) {
        study_progress_info pi = { sc->c.runs, sc->grid_done, sc->s.scan, st == DS_OK ? &rr : NULL };
        if (sc->s.progress(&pi, sc->s.progress_user)) {
            sc->hard = DS_ERR_INTERRUPTED;
            return diag_fail(sc->e, DS_ERR_INTERRUPTED, "stopped after %zu runs (the base grid: %zu of %zu)",
                             sc->c.runs, sc->grid_done, sc->s.scan);
        }
    }
    if (st == DS_ERR_SOLVER) {
        sc->solver_failures++;
        return DS_OK;
    }
    p->ok = 1;
    p->outcome = (int)r->outcome;
    p->reversals = r->reversals;
    p->sticks = r->sticks;
    p->switches = r->mode_switches;
    p->q = sc->track_q ? run_quantity_value(r, &rr.margins, sc->q) : NAN;
    p->g = q->n ? q->min_margin : 1.0;
    for (size_t i = 0; i < q->n && i < RUN_REQ_MAX; i++) {
        p->m[i] = q->r[i].margin_rel;
        if (q->r[i].pass)
            p->pass |= 1u << i;
    }
    return DS_OK;
}

/* Judge X and insert it in order (nothing when it is there already).
 * Returns the hard error, if any. */
static ds_status scan_add(scanner *sc, double x, sample *out)
{
    size_t lo = 0, hi = sc->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (sc->v[mid].x < x)
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo < sc->n && sc->v[lo].x == x) {
        if (out)
            *out = sc->v[lo];
        return DS_OK;
    }
    if (sc->n == sc->cap) {
        size_t cap = sc->cap ? 2 * sc->cap : 512;
        sample *nv = realloc(sc->v, cap * sizeof *nv);
        if (!nv)
            return sc->hard = diag_fail(sc->e, DS_ERR_NOMEM, "out of memory");
        sc->v = nv;
        sc->cap = cap;
    }
    sample p;
    ds_status st = scan_eval(sc, x, &p);
    if (st != DS_OK)
        return st;
    memmove(&sc->v[lo + 1], &sc->v[lo], (sc->n - lo) * sizeof *sc->v);
    sc->v[lo] = p;
    if (out)
        *out = p;
    sc->n++;
    return DS_OK;
}

/* Whether two runs differ in kind: outcome, reversals, sticks, gear-mode
 * switches, a failed solver. */
static int differ(const sample *a, const sample *b)
{
    return a->ok != b->ok || a->outcome != b->outcome || a->reversals != b->reversals ||
           a->sticks != b->sticks || a->switches != b->switches;
}

/* The curves the refinement follows: the quantity (solve) or each margin. */
static size_t ncurves(const scanner *sc)
{
    return sc->track_q ? 1 : sc->nreq;
}

/* (curve nreq, past the margins, is the smallest margin) */
static double curve(const scanner *sc, const sample *p, size_t c)
{
    return sc->track_q ? p->q : c < sc->nreq ? p->m[c] : p->g;
}

/* x for interpolation: log x on a log grid (away from 0) */
static double ix(const scanner *sc, double x)
{
    return sc->res.relative > 0 && x > 0 ? log(x) : x;
}

/* Mark intervals (i, i + 1) to split: 1 down to the fine width (a change
 * of kind), 2 down to a sixteenth of the resolution (a pass flag, a bend, a
 * turn of the curve). */
static void mark_splits(const scanner *sc, unsigned char *mark)
{
    size_t nc = ncurves(sc);
    double spread[RUN_REQ_MAX + 1];
    for (size_t c = 0; c < nc; c++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t k = 0; k < sc->n; k++) {
            double y = curve(sc, &sc->v[k], c);
            if (isfinite(y)) {
                lo = fmin(lo, y);
                hi = fmax(hi, y);
            }
        }
        spread[c] = hi > lo ? hi - lo : 0.0;
    }
    memset(mark, 0, sc->n);
    for (size_t k = 0; k + 1 < sc->n; k++) {
        const sample *a = &sc->v[k], *b = &sc->v[k + 1];
        if (differ(a, b))
            mark[k] = 1;
        else if (a->pass != b->pass)
            mark[k] = 2;
    }
    for (size_t k = 1; k + 1 < sc->n; k++) {
        const sample *a = &sc->v[k - 1], *b = &sc->v[k], *c3 = &sc->v[k + 1];
        for (size_t c = 0; c < nc; c++) {
            double ya = curve(sc, a, c), yb = curve(sc, b, c), yc = curve(sc, c3, c);
            if (!isfinite(ya) || !isfinite(yb) || !isfinite(yc) || spread[c] == 0)
                continue;
            double noise = 1e-6 * (spread[c] + fabs(yb));
            int turns = (yb - ya > noise && yb - yc > noise) || (ya - yb > noise && yc - yb > noise);
            double xa = ix(sc, a->x), xb = ix(sc, b->x), xc = ix(sc, c3->x);
            double lin = ya + (yc - ya) * (xb - xa) / (xc - xa);
            if (turns || fabs(yb - lin) > 1e-2 * spread[c]) {
                if (!mark[k - 1])
                    mark[k - 1] = 2;
                if (!mark[k])
                    mark[k] = 2;
            }
        }
    }
}

/* Refine: split marked intervals at their middle (in log on a log grid)
 * until none is marked or the budget is spent. */
static ds_status scan_refine(scanner *sc)
{
    unsigned char *mark = NULL;
    double *mids = NULL;
    ds_status st = DS_OK;
    for (int pass = 0; pass < 64 && sc->budget > 0; pass++) {
        unsigned char *nm = realloc(mark, sc->n);
        double *nd = realloc(mids, sc->n * sizeof *nd);
        if (!nm || !nd) {
            free(nm ? nm : mark);
            free(nd ? nd : mids);
            return sc->hard = diag_fail(sc->e, DS_ERR_NOMEM, "out of memory");
        }
        mark = nm;
        mids = nd;
        mark_splits(sc, mark);
        size_t nmid = 0;
        for (size_t k = 0; k + 1 < sc->n; k++) {
            if (!mark[k])
                continue;
            double a = sc->v[k].x, b = sc->v[k + 1].x;
            double scale = fmax(fmax(fabs(a), fabs(b)), sc->res.absolute);
            double floor_w = mark[k] == 1 ? 1e-9 * scale : res_at(&sc->res, a) / 16.0;
            if (b - a <= floor_w)
                continue;
            double m = a > 0 && sc->res.relative > 0 && b / a < 1e6 ? sqrt(a) * sqrt(b) : 0.5 * (a + b);
            if (m > a && m < b)
                mids[nmid++] = m;
        }
        if (nmid == 0)
            break;
        for (size_t j = 0; j < nmid && sc->budget > 0; j++, sc->budget--)
            if ((st = scan_add(sc, mids[j], NULL)) != DS_OK)
                goto done;
    }
done:
    free(mark);
    free(mids);
    return st;
}

/* The latching cliffs first: between neighbours where one run latches and
 * the other does not, bisect on "latches" down to 1e-9 of the value (at
 * most SCAN_CLIFFS_MAX of them), whatever else changes in between.  The
 * general refinement marks every change of kind, and with a compliant
 * latch (impacts, rebounds, sticks) there are many near a cliff: its budget
 * could be spent before the cliff itself was found, and a target just
 * below the cliff's steep rise called "not reachable". */
#define SCAN_CLIFFS_MAX 32
static ds_status scan_cliffs(scanner *sc)
{
    double lo[SCAN_CLIFFS_MAX], hi[SCAN_CLIFFS_MAX];
    size_t n = 0;
    for (size_t k = 0; k + 1 < sc->n && n < SCAN_CLIFFS_MAX; k++) {
        const sample *a = &sc->v[k], *b = &sc->v[k + 1];
        if (a->ok && b->ok && (a->outcome == OUTCOME_LATCHED) != (b->outcome == OUTCOME_LATCHED)) {
            lo[n] = a->x;
            hi[n++] = b->x;
        }
    }
    for (size_t j = 0; j < n; j++) {
        sample pa, pm;
        ds_status st = scan_add(sc, lo[j], &pa);
        if (st != DS_OK)
            return st;
        double a = lo[j], b = hi[j];
        int latched_a = pa.outcome == OUTCOME_LATCHED;
        for (int it = 0; it < 64; it++) {
            double scale = fmax(fmax(fabs(a), fabs(b)), sc->res.absolute);
            if (b - a <= 1e-9 * scale)
                break;
            double m = a > 0 && sc->res.relative > 0 && b / a < 1e6 ? sqrt(a) * sqrt(b) : 0.5 * (a + b);
            if (!(m > a && m < b))
                break;
            if ((st = scan_add(sc, m, &pm)) != DS_OK)
                return st;
            if (!pm.ok)
                break; /* a solver failure: the general refinement takes it */
            if ((pm.outcome == OUTCOME_LATCHED) == latched_a)
                a = m;
            else
                b = m;
        }
    }
    return DS_OK;
}

/* The base grid, then (scan_latched) the grid again over a sliver where
 * it latches. */
static ds_status scan_latched(scanner *sc);

static ds_status scan_grid(scanner *sc)
{
    ds_status st;
    for (size_t k = 0; k < sc->s.scan; k++, sc->grid_done = k)
        if ((st = scan_add(sc, study_search_point(&sc->s, k), NULL)) != DS_OK)
            return st;
    return DS_OK;
}

static int latched(const sample *p)
{
    return p->ok && p->outcome == OUTCOME_LATCHED;
}

/* After the base grid and the cliffs' bisection: the widest stretch of
 * latching runs, from the run before it to the run after it (both next to
 * a refined cliff, or the range's ends).  When it holds fewer than a
 * quarter of the base grid's points and is not the whole range, the base
 * grid is laid again over it (the same count, the same log rule), and its
 * spacing is the resolution stated there (sc->res.fine_*): a design that
 * latches only below 0.23 N m/rad of a search over 0 .. 1e6 is searched
 * where it can have an answer. */
static ds_status scan_latched(scanner *sc)
{
    double a = NAN, b = NAN;
    for (size_t k = 0; k < sc->n; k++) {
        if (!latched(&sc->v[k]))
            continue;
        size_t j = k;
        while (j + 1 < sc->n && latched(&sc->v[j + 1]))
            j++;
        double lo = k == 0 ? sc->v[0].x : sc->v[k - 1].x, hi = j + 1 == sc->n ? sc->v[j].x : sc->v[j + 1].x;
        if (!(hi - lo <= b - a))
            a = lo, b = hi;
        k = j;
    }
    if (!(b > a) || (a <= sc->s.from && b >= sc->s.to))
        return DS_OK;
    size_t inside = 0;
    for (size_t k = 0; k < sc->s.scan; k++) {
        double x = study_search_point(&sc->s, k);
        inside += x >= a && x <= b;
    }
    if (inside * 4 >= sc->s.scan)
        return DS_OK;
    study_search fine = sc->s;
    fine.from = a;
    fine.to = b;
    study_resolution r = study_search_resolution(&fine);
    sc->res.fine_from = a;
    sc->res.fine_to = b;
    sc->res.fine_absolute = r.absolute;
    sc->res.fine_relative = r.relative;
    for (size_t k = 0; k < fine.scan; k++) {
        ds_status st = scan_add(sc, study_search_point(&fine, k), NULL);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* Curve C (times SIGN) at X, judged and kept as a sample. */
static ds_status scan_at(scanner *sc, double x, size_t c, double sign, double *f)
{
    sample p;
    ds_status st = scan_add(sc, x, &p);
    *f = sign * curve(sc, &p, c);
    return st;
}

/* Golden-section search on [A, B] for the extreme of curve C (SIGN +1: the
 * largest, -1: the smallest), to width TOL; every run becomes a sample. */
static ds_status scan_golden(scanner *sc, size_t c, double sign, double a, double b, double tol)
{
    const double r = 0.6180339887498949;
    ds_status st;
    double x1 = b - r * (b - a), x2 = a + r * (b - a), f1, f2;
    if ((st = scan_at(sc, x1, c, sign, &f1)) != DS_OK || (st = scan_at(sc, x2, c, sign, &f2)) != DS_OK)
        return st;
    for (int it = 0; it < 80 && b - a > tol && isfinite(f1) && isfinite(f2); it++) {
        if (f1 >= f2) {
            b = x2; x2 = x1; f2 = f1;
            x1 = b - r * (b - a);
            st = scan_at(sc, x1, c, sign, &f1);
        } else {
            a = x1; x1 = x2; f1 = f2;
            x2 = a + r * (b - a);
            st = scan_at(sc, x2, c, sign, &f2);
        }
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* Search every interior turn of curve C among the samples (a local
 * maximum for SIGN +1, minimum for -1) with golden sections: at most MAX
 * of them, those with the most extreme values first, and only those whose
 * value (times SIGN) is above ABOVE (a margin's dip that might reach 0). */
static ds_status scan_turns(scanner *sc, size_t c, double sign, size_t max, double above)
{
    double xs[16][2];
    double fs[16];
    size_t nt = 0;
    if (max > 16)
        max = 16;
    for (size_t k = 1; k + 1 < sc->n; k++) {
        double ya = sign * curve(sc, &sc->v[k - 1], c), yb = sign * curve(sc, &sc->v[k], c),
               yc = sign * curve(sc, &sc->v[k + 1], c);
        if (!isfinite(ya) || !isfinite(yb) || !isfinite(yc) || !(yb >= ya && yb >= yc) || !(yb > ya || yb > yc))
            continue;
        if (!(yb > above))
            continue;
        size_t at = nt < max ? nt++ : max;
        if (at == max) {   /* full: replace the least extreme */
            size_t w = 0;
            for (size_t j = 1; j < nt; j++)
                if (fs[j] < fs[w])
                    w = j;
            if (!(yb > fs[w]))
                continue;
            at = w;
        }
        xs[at][0] = sc->v[k - 1].x;
        xs[at][1] = sc->v[k + 1].x;
        fs[at] = yb;
    }
    for (size_t j = 0; j < nt; j++) {
        double a = xs[j][0], b = xs[j][1];
        ds_status st = scan_golden(sc, c, sign, a, b, 1e-10 * fmax(fmax(fabs(a), fabs(b)), sc->res.absolute));
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* ---- solve ---------------------------------------------------------------- */

typedef struct root_ctx {
    scanner *sc;
    double target;
    int which;               /* window: -1 the smallest margin, else req i */
} root_ctx;

/* quantity - target at X; NaN where undefined or the solver failed */
static double solve_f(double x, void *user)
{
    root_ctx *r = user;
    sample p;
    if (r->sc->hard != DS_OK || scan_eval(r->sc, x, &p) != DS_OK)
        return NAN;
    return p.q - r->target;
}

static ds_status check_search(const study_search *s, diag *e)
{
    const settings_info *in = &settings_table[s->key];
    char why[512];
    if (in->type != SET_REAL)
        return diag_fail(e, DS_ERR_INPUT, "%s.%s is not a numeric key", in->group, in->name);
    if (!(s->from < s->to) || !isfinite(s->from) || !isfinite(s->to))
        return diag_fail(e, DS_ERR_INPUT, "%s.%s: the search range needs from < to", in->group, in->name);
    if (design_check_value(s->key, s->from, why, sizeof why) != 0 ||
        design_check_value(s->key, s->to, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s.%s: the search range: %s", in->group, in->name, why);
    return DS_OK;
}

ds_status study_solve(const design *d, const study_target *t, const study_search *srch,
                      study_solution *out, diag *e)
{
    scanner sc;
    ds_status st;
    memset(out, 0, sizeof *out);
    out->q_min = out->q_max = out->x_at_min = out->x_at_max = NAN;
    out->undef_from = out->undef_to = NAN;
    if ((st = check_search(srch, e)) != DS_OK)
        return st;
    const char *why = study_quantity_independent(d, t->q, srch->key);
    if (why)
        return diag_fail(e, DS_ERR_INPUT, "%s does not depend on %s.%s (%s): solve it --for another key, "
                         "e.g. --for %s", run_quantity_name(t->q), settings_table[srch->key].group,
                         settings_table[srch->key].name, why,
                         t->q == RUN_Q_MOTOR_MARGIN ? "spring.stiffness" : "circuit.external_resistance");
    if (!isfinite(t->value))
        return diag_fail(e, DS_ERR_INPUT, "%s: the target must be a finite number", run_quantity_name(t->q));
    if ((st = scan_init(&sc, d, srch, 1, t->q, e)) != DS_OK)
        return st;
    if ((st = scan_grid(&sc)) != DS_OK || (st = scan_cliffs(&sc)) != DS_OK || (st = scan_latched(&sc)) != DS_OK ||
        (st = scan_cliffs(&sc)) != DS_OK || (st = scan_refine(&sc)) != DS_OK ||
        (st = scan_turns(&sc, 0, 1.0, 8, -HUGE_VAL)) != DS_OK ||
        (st = scan_turns(&sc, 0, -1.0, 8, -HUGE_VAL)) != DS_OK)
        goto done;
    for (size_t k = 0; k < sc.n; k++) {
        double x = sc.v[k].x, q = sc.v[k].q;
        if (isnan(q)) {
            if (!(out->n_undefined++))
                out->undef_from = x;
            out->undef_to = x;
            continue;
        }
        if (!out->n_defined++ || q < out->q_min) {
            out->q_min = q;
            out->x_at_min = x;
        }
        if (out->n_defined == 1 || q > out->q_max) {
            out->q_max = q;
            out->x_at_max = x;
        }
    }
    double tol = 1e-13 * (sc.res.fine_to > sc.res.fine_from ? sc.res.fine_to - sc.res.fine_from
                                                            : srch->to - srch->from), last = NAN;
    root_ctx rc = { &sc, t->value, -1 };
    for (size_t k = 0; k < sc.n; k++) {
        double fa = sc.v[k].q - t->value, x;
        if (fa == 0.0) {
            x = sc.v[k].x;
        } else if (k + 1 < sc.n && !isnan(fa) && !isnan(sc.v[k + 1].q) && sc.v[k + 1].q != t->value &&
                   (fa < 0) != (sc.v[k + 1].q < t->value)) {
            int ok;
            /* to the last bits of x (Brent's 2 eps |x|): a run costs
               microseconds; TOL only tells one root from another */
            x = brent_zero(solve_f, &rc, sc.v[k].x, sc.v[k + 1].x, fa, sc.v[k + 1].q - t->value, 0.0, &ok);
            if (sc.hard != DS_OK) {
                st = sc.hard;
                goto done;
            }
        } else {
            continue;
        }
        if (x - last <= 2 * tol)
            continue; /* the same root from both sides of a sample */
        last = x;
        out->nfound++;
        if (out->nroots == STUDY_MAX_ROOTS)
            continue;
        size_t i = out->nroots;
        diag ce = { "" };
        run_result rr;
        st = ctx_run(&sc.c, x, &rr, &ce);
        if (st == DS_ERR_SOLVER) {
            sc.solver_failures++;
            continue;
        }
        if (st != DS_OK) {
            diag_fail(e, st, "%s", ce.msg);
            goto done;
        }
        out->x[i] = x;
        out->result[i] = rr.model;
        out->residual[i] = run_quantity_value(&rr.model, &rr.margins, t->q) - t->value;
        out->nroots++;
    }
    st = DS_OK;
done:
    out->res = sc.res;
    out->runs = sc.c.runs;
    out->solver_failures = sc.solver_failures;
    scan_free(&sc);
    return st;
}

/* "12.3 s" in the quantity's display unit */
static void fmt_q(run_quantity q, double v, char *buf, size_t len)
{
    double f;
    const char *u = run_quantity_unit(q, &f);
    if (isinf(v) && q == RUN_Q_MOTOR_MARGIN)
        snprintf(buf, len, "inf (nothing resists the spring)");
    else
        snprintf(buf, len, "%.6g%s%s", v / f, u[0] ? " " : "", u);
}

static void fmt_key_digits(settings_id key, double v, int digits, char *buf, size_t len)
{
    double f;
    const char *u = study_key_unit(key, &f);
    snprintf(buf, len, "%.*g%s%s", digits, v / f, u[0] ? " " : "", u);
}

static void fmt_key(settings_id key, double v, char *buf, size_t len)
{
    fmt_key_digits(key, v, 6, buf, len);
}

void study_solution_explain(const study_solution *sol, const study_target *t,
                            const study_search *s, char *buf, size_t len)
{
    char tv[64], lo[64], hi[64], xa[64], xb[64], from[64], to[64];
    const settings_info *in = &settings_table[s->key];
    fmt_q(t->q, t->value, tv, sizeof tv);
    fmt_key(s->key, s->from, from, sizeof from);
    fmt_key(s->key, s->to, to, sizeof to);
    if (sol->nroots > 0) {
        snprintf(buf, len, "%zu value%s of %s.%s give%s %s = %s", sol->nroots, sol->nroots > 1 ? "s" : "",
                 in->group, in->name, sol->nroots > 1 ? "" : "s", run_quantity_name(t->q), tv);
        return;
    }
    if (sol->n_defined == 0) {
        snprintf(buf, len, "%s = %s is not reachable: the panel does not latch anywhere over %s.%s "
                 "%s .. %s", run_quantity_name(t->q), tv, in->group, in->name, from, to);
        return;
    }
    fmt_q(t->q, sol->q_min, lo, sizeof lo);
    fmt_q(t->q, sol->q_max, hi, sizeof hi);
    if (sol->q_min == sol->q_max && sol->n_undefined == 0) {
        snprintf(buf, len, "%s = %s is not reachable: over %s.%s %s .. %s it is %s everywhere", run_quantity_name(t->q),
                 tv, in->group, in->name, from, to, lo);
        return;
    }
    /* where the ends occur, to rerun them (a cliff's edge needs the digits) */
    fmt_key_digits(s->key, sol->x_at_min, 10, xa, sizeof xa);
    fmt_key_digits(s->key, sol->x_at_max, 10, xb, sizeof xb);
    size_t n = (size_t)snprintf(buf, len, "%s = %s is not reachable: over %s.%s %s .. %s it ranges "
                                "from %s (at %s) to %s (at %s)", run_quantity_name(t->q), tv,
                                in->group, in->name, from, to, lo, xa, hi, xb);
    if (sol->n_undefined > 0 && n < len) {
        fmt_key(s->key, sol->undef_from, xa, sizeof xa);
        fmt_key(s->key, sol->undef_to, xb, sizeof xb);
        n += (size_t)snprintf(buf + n, len - n, "; the panel does not latch at %zu of the %zu scanned values "
                              "(between %s and %s)", sol->n_undefined, sol->n_undefined + sol->n_defined, xa, xb);
    }
    if (n < len) {
        char res[128];
        study_resolution_describe(&sol->res, s->key, res, sizeof res);
        snprintf(buf + n, len - n, "; resolution %s", res);
    }
}

/* ---- design window -------------------------------------------------------- */

static double margin_of(const sample *p, int which)
{
    if (which < 0)
        return p->g;
    return isnan(p->m[which]) ? -1.0 : p->m[which];
}

/* The margin the edge search follows at X: a failure without a margin (no
 * latch, a failed solver) counts as -1. */
static double window_g(double x, void *user)
{
    root_ctx *r = user;
    sample p;
    if (r->sc->hard != DS_OK || scan_eval(r->sc, x, &p) != DS_OK)
        return -1.0;
    return margin_of(&p, r->which);
}

static int passes(const scanner *sc, const sample *p, int which)
{
    unsigned all = sc->nreq >= 32 ? ~0u : (1u << sc->nreq) - 1u;
    return p->ok && (which < 0 ? (p->pass & all) == all : (p->pass >> which) & 1u);
}

/* The edge between samples KF (fails WHICH: -1 every requirement, else
 * requirement WHICH) and KP (passes), by Brent's method on the margin that
 * crosses (the one requirement that changes, else the smallest margin), as
 * the side of it that passes. */
static double scan_edge(scanner *sc, size_t kf, size_t kp, int which, double tol)
{
    const sample *f = &sc->v[kf], *p = &sc->v[kp];
    int by = which;
    if (which < 0) {
        unsigned flips = p->pass & ~f->pass;
        if (f->ok && flips && !(flips & (flips - 1))) {
            int j = 0;
            while (!((flips >> j) & 1u))
                j++;
            if (!isnan(f->m[j]) && !isnan(p->m[j]))
                by = j;
        }
    }
    double ga = margin_of(f, by), gb = margin_of(p, by);
    if (!(ga < 0 && gb >= 0)) {
        by = which;
        ga = margin_of(f, by);
        gb = margin_of(p, by);
    }
    root_ctx rc = { sc, 0.0, by };
    int ok;
    double x = brent_zero(window_g, &rc, f->x, p->x, ga, gb, tol, &ok);
    /* the edge itself must pass: step to the passing side within tol */
    double step = (p->x > f->x ? 1 : -1) * tol, bad = f->x;
    for (int i = 0; i < 6; i++) {
        sample s;
        if (scan_eval(sc, x, &s) != DS_OK)
            return p->x;
        if (passes(sc, &s, which))
            return x;
        bad = x;
        x += step;
        if ((step > 0 && x >= p->x) || (step < 0 && x <= p->x))
            break;
    }
    /* Still failing there (a margin that does not decide alone where the
     * runs pass, or one that varies by the solver's noise): bisect on
     * passing itself between the last failing run and P, so that the edge
     * is a passing run within tol of a failing one rather than P, which
     * may lie a sixteenth of the resolution or more inside (issue 26,
     * item 3). */
    double good = p->x;
    while (fabs(good - bad) > tol) {
        double m = 0.5 * (good + bad);
        sample s;
        if (m == good || m == bad || scan_eval(sc, m, &s) != DS_OK)
            break;
        if (passes(sc, &s, which))
            good = m;
        else
            bad = m;
    }
    return good;
}

/* Where margin WHICH crosses 0 between samples KA and KB (Brent). */
static double edge_between(scanner *sc, size_t ka, size_t kb, int which, double tol)
{
    double ga = margin_of(&sc->v[ka], which), gb = margin_of(&sc->v[kb], which);
    root_ctx rc = { sc, 0.0, which };
    int ok;
    if ((ga < 0) == (gb < 0))
        return 0.5 * (sc->v[ka].x + sc->v[kb].x);
    return brent_zero(window_g, &rc, sc->v[ka].x, sc->v[kb].x, ga, gb, tol, &ok);
}

/* Inside every run of samples that pass all requirements, add runs until
 * no two neighbours are further apart than the resolution: a failing band
 * wider than it cannot hide there. */
static ds_status scan_fill(scanner *sc)
{
    for (int round = 0; round < 8; round++) {
        size_t need = 0;
        for (size_t k = 0; k + 1 < sc->n; k++)
            if (passes(sc, &sc->v[k], -1) && passes(sc, &sc->v[k + 1], -1)) {
                double gap = sc->v[k + 1].x - sc->v[k].x, allow = res_at(&sc->res, sc->v[k].x) * (1 + 1e-9);
                if (gap > allow)
                    need += (size_t)ceil(gap / allow);
            }
        if (need == 0)
            return DS_OK;
        double *xs = malloc(need * sizeof *xs);
        size_t nx = 0;
        if (!xs)
            return sc->hard = diag_fail(sc->e, DS_ERR_NOMEM, "out of memory");
        for (size_t k = 0; k + 1 < sc->n; k++)
            if (passes(sc, &sc->v[k], -1) && passes(sc, &sc->v[k + 1], -1)) {
                double a = sc->v[k].x, gap = sc->v[k + 1].x - a, allow = res_at(&sc->res, a) * (1 + 1e-9);
                if (gap <= allow)
                    continue;
                size_t parts = (size_t)ceil(gap / allow);
                for (size_t j = 1; j < parts && nx < need; j++)
                    xs[nx++] = a + gap * (double)j / (double)parts;
            }
        ds_status st = DS_OK;
        for (size_t j = 0; j < nx && st == DS_OK; j++)
            st = scan_add(sc, xs[j], NULL);
        free(xs);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* The windows (stretches of passing runs, edges refined, the best run's
 * value recommended) and, per requirement, where it fails, from the runs
 * so far; OUT's earlier windows and exclusions are replaced. */
static ds_status window_collect(scanner *sc, const design *d, size_t nreq, double tol, study_window *out)
{
    double best = -HUGE_VAL;
    out->nwindows = 0;
    out->recommended = out->min_margin_rel = NAN;
    for (size_t k = 0; k < sc->n; k++) {
        if (!passes(sc, &sc->v[k], -1))
            continue;
        size_t j = k;
        while (j + 1 < sc->n && passes(sc, &sc->v[j + 1], -1))
            j++;
        if (out->nwindows < STUDY_MAX_WINDOWS) {
            size_t w = out->nwindows++;
            out->from[w] = k == 0 ? sc->v[0].x : scan_edge(sc, k - 1, k, -1, tol);
            out->to[w] = j + 1 == sc->n ? sc->v[j].x : scan_edge(sc, j + 1, j, -1, tol);
            for (size_t i = k; i <= j; i++)
                if (sc->v[i].g > best) {
                    best = sc->v[i].g;
                    out->recommended = sc->v[i].x;
                    out->min_margin_rel = sc->v[i].g;
                }
        }
        if (sc->hard != DS_OK)
            return sc->hard;
        k = j;
    }
    /* what excludes what: where each requirement fails */
    run_reqs q0;
    run_requirements_list(d, &q0);
    out->nreq = nreq;
    for (size_t i = 0; i < nreq; i++) {
        out->excl[i].name = q0.n > i ? q0.r[i].name : "?";
        out->excl[i].nfail = 0;
        for (size_t k = 0; k < sc->n; k++) {
            if (passes(sc, &sc->v[k], (int)i))
                continue;
            size_t j = k;
            while (j + 1 < sc->n && !passes(sc, &sc->v[j + 1], (int)i))
                j++;
            size_t m = out->excl[i].nfail;
            if (m < STUDY_MAX_EXCL) {
                out->excl[i].fail_from[m] = k == 0 ? sc->v[0].x : edge_between(sc, k - 1, k, (int)i, tol);
                out->excl[i].fail_to[m] = j + 1 == sc->n ? sc->v[j].x : edge_between(sc, j + 1, j, (int)i, tol);
                out->excl[i].nfail++;
            }
            k = j;
        }
    }
    return sc->hard;
}

/* Whether the run just outside window edge X (below it for SIDE -1, above
 * for +1) exists and does not latch while the edge's inside does. */
static int cliff_edge(const scanner *sc, double x, int side)
{
    size_t lo = 0, hi = sc->n;  /* the first sample >= x */
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (sc->v[mid].x < x) lo = mid + 1;
        else hi = mid;
    }
    if (side < 0)
        return lo > 0 && sc->v[lo - 1].ok && !latched(&sc->v[lo - 1]);
    while (lo < sc->n && sc->v[lo].x <= x)
        lo++;
    return lo < sc->n && sc->v[lo].ok && !latched(&sc->v[lo]);
}

/* The recommendation: the passing run with the largest smallest margin,
 * within each window less STUDY_CLIFF_GUARD of the value at an edge that is
 * a latching cliff (the guard's end run too: a margin that grows towards
 * the cliff is best there), or at the middle of a window narrower than
 * that. */
static ds_status window_recommend(scanner *sc, study_window *out)
{
    double lo[STUDY_MAX_WINDOWS], hi[STUDY_MAX_WINDOWS], cliff[STUDY_MAX_WINDOWS];
    ds_status st;
    for (size_t w = 0; w < out->nwindows; w++) {
        double a = out->from[w], b = out->to[w];
        cliff[w] = NAN;
        lo[w] = a;
        hi[w] = b;
        if (cliff_edge(sc, a, -1)) {
            lo[w] = a + STUDY_CLIFF_GUARD * fmax(fabs(a), sc->res.absolute);
            cliff[w] = a;
        }
        if (cliff_edge(sc, b, +1)) {
            hi[w] = b - STUDY_CLIFF_GUARD * fmax(fabs(b), sc->res.absolute);
            cliff[w] = b;
        }
        if (lo[w] > hi[w])
            lo[w] = hi[w] = 0.5 * (a + b);
    }
    for (size_t w = 0; w < out->nwindows; w++)
        if (!isnan(cliff[w]) && ((st = scan_add(sc, lo[w], NULL)) != DS_OK || (st = scan_add(sc, hi[w], NULL)) != DS_OK))
            return st;
    double best = -HUGE_VAL;
    out->recommended = out->min_margin_rel = out->cliff = NAN;
    for (size_t w = 0; w < out->nwindows; w++)
        for (size_t k = 0; k < sc->n; k++) {
            const sample *p = &sc->v[k];
            if (p->x < lo[w] || p->x > hi[w] || !passes(sc, p, -1) || !(p->g > best))
                continue;
            best = p->g;
            out->recommended = p->x;
            out->min_margin_rel = p->g;
            out->cliff = cliff[w];
        }
    return sc->hard;
}

/* Where no requirement fails by the exclusions and no window lies: the
 * gaps (at most MAX) in the union of the failing stretches within the
 * search range, outside every window.  0 when they agree. */
static size_t window_gaps(const scanner *sc, const study_window *w, double gap[][2], size_t max)
{
    /* the failing stretches and the windows, sorted by start: what is covered */
    double iv[RUN_REQ_MAX * STUDY_MAX_EXCL + STUDY_MAX_WINDOWS][2];
    size_t n = 0, ng = 0;
    for (size_t i = 0; i < w->nreq; i++)
        for (size_t m = 0; m < w->excl[i].nfail && m < STUDY_MAX_EXCL; m++) {
            iv[n][0] = w->excl[i].fail_from[m];
            iv[n++][1] = w->excl[i].fail_to[m];
        }
    for (size_t k = 0; k < w->nwindows; k++) {
        iv[n][0] = w->from[k];
        iv[n++][1] = w->to[k];
    }
    for (size_t a = 1; a < n; a++) /* insertion sort: a few dozen at most */
        for (size_t b = a; b > 0 && iv[b][0] < iv[b - 1][0]; b--) {
            double t0 = iv[b][0], t1 = iv[b][1];
            iv[b][0] = iv[b - 1][0], iv[b][1] = iv[b - 1][1];
            iv[b - 1][0] = t0, iv[b - 1][1] = t1;
        }
    /* a gap narrower than the edges' accuracy is the edges meeting */
    double reach = sc->s.from, slack = 1e-9 * (sc->s.to - sc->s.from);
    if (sc->res.fine_to > sc->res.fine_from)
        slack = 1e-9 * (sc->res.fine_to - sc->res.fine_from);
    for (size_t k = 0; k <= n && ng < max; k++) {
        double next = k < n ? iv[k][0] : sc->s.to;
        if (next - reach > slack + 1e-12 * fabs(reach)) {
            gap[ng][0] = reach;
            gap[ng++][1] = next;
        }
        if (k < n && iv[k][1] > reach)
            reach = iv[k][1];
    }
    return ng;
}

ds_status study_design_window(const design *d, const study_search *srch, study_window *out, diag *e)
{
    scanner sc;
    ds_status st;
    size_t nreq = run_requirements_count(d);
    memset(out, 0, sizeof *out);
    out->recommended = out->min_margin_rel = out->cliff = NAN;
    if (nreq == 0)
        return diag_fail(e, DS_ERR_INPUT, "the design sets no requirement (set e.g. "
                         "requirements.deploy_time_max = \"20 s\", or --set requirements.deploy_time_max=20s)");
    if ((st = check_search(srch, e)) != DS_OK)
        return st;
    if ((st = scan_init(&sc, d, srch, 0, RUN_Q_DEPLOY_TIME, e)) != DS_OK)
        return st;
    if ((st = scan_grid(&sc)) != DS_OK || (st = scan_cliffs(&sc)) != DS_OK || (st = scan_latched(&sc)) != DS_OK ||
        (st = scan_cliffs(&sc)) != DS_OK || (st = scan_refine(&sc)) != DS_OK)
        goto done;
    /* a margin's dip between runs that might reach 0 */
    for (size_t i = 0; i < nreq; i++)
        if ((st = scan_turns(&sc, i, -1.0, 8, -0.25)) != DS_OK)
            goto done;
    /* the largest smallest margin, around the best run of each stretch that
       passes (before the check below, which sees its runs too) */
    {
        double around[STUDY_MAX_WINDOWS][2];
        size_t na = 0;
        for (size_t k = 0; k < sc.n && na < STUDY_MAX_WINDOWS; k++) {
            if (!passes(&sc, &sc.v[k], -1))
                continue;
            size_t j = k, kb = k;
            while (j + 1 < sc.n && passes(&sc, &sc.v[j + 1], -1))
                if (sc.v[++j].g > sc.v[kb].g)
                    kb = j;
            around[na][0] = sc.v[kb > k ? kb - 1 : kb].x;
            around[na][1] = sc.v[kb < j ? kb + 1 : kb].x;
            na++;
            k = j;
        }
        for (size_t j = 0; j < na; j++)
            if (around[j][1] > around[j][0] &&
                (st = scan_golden(&sc, nreq, 1.0, around[j][0], around[j][1],
                                  1e-12 * (srch->to - srch->from))) != DS_OK)
                goto done;
    }
    if ((st = scan_fill(&sc)) != DS_OK)
        goto done;
    /* edges to about 1e-12 of the range, or of the latching stretch where
       the grid was laid again */
    double tol = 1e-12 * (sc.res.fine_to > sc.res.fine_from ? sc.res.fine_to - sc.res.fine_from
                                                            : srch->to - srch->from);
    /* the windows and what excludes the rest, until they agree: where the
       requirements' failing stretches leave a gap that no window covers
       (each requirement passes there, but no run passing them all was
       seen), runs inside the gap decide, and both are found again */
    for (int round = 0; round < 8; round++) {
        if ((st = window_collect(&sc, d, nreq, tol, out)) != DS_OK)
            goto done;
        double gap[STUDY_MAX_WINDOWS][2];
        size_t ng = window_gaps(&sc, out, gap, STUDY_MAX_WINDOWS);
        if (ng == 0)
            break;
        for (size_t g = 0; g < ng; g++)
            for (int q = 1; q <= 3; q++)
                if ((st = scan_add(&sc, gap[g][0] + (gap[g][1] - gap[g][0]) * q / 4.0, NULL)) != DS_OK)
                    goto done;
    }
    if ((st = window_recommend(&sc, out)) != DS_OK)
        goto done;
    st = sc.hard;
done:
    out->res = sc.res;
    out->runs = sc.c.runs;
    out->solver_failures = (size_t)sc.solver_failures;
    scan_free(&sc);
    return st;
}

void study_window_explain(const study_window *w, const study_search *s, char *buf, size_t len)
{
    const settings_info *in = &settings_table[s->key];
    char a[64], b[64];
    size_t n;
    if (!len)
        return;
    fmt_key(s->key, s->from, a, sizeof a);
    fmt_key(s->key, s->to, b, sizeof b);
    if (w->nwindows > 0) {
        n = (size_t)snprintf(buf, len, "%s.%s meets every requirement on", in->group, in->name);
        for (size_t j = 0; j < w->nwindows && n < len; j++) {
            fmt_key(s->key, w->from[j], a, sizeof a);
            fmt_key(s->key, w->to[j], b, sizeof b);
            n += (size_t)snprintf(buf + n, len - n, "%s %s .. %s", j ? "," : "", a, b);
        }
        if (n < len) {
            char res[128];
            fmt_key(s->key, w->recommended, a, sizeof a);
            study_resolution_describe(&w->res, s->key, res, sizeof res);
            char kept[160] = "";
            if (!isnan(w->cliff)) {
                fmt_key(s->key, w->cliff, b, sizeof b);
                snprintf(kept, sizeof kept, ", kept %.0f %% of the value from the latching cliff at %s",
                         100.0 * STUDY_CLIFF_GUARD, b);
            }
            n += (size_t)snprintf(buf + n, len - n, "; recommended %s (smallest relative margin %.3g%s); resolution %s",
                                  a, w->min_margin_rel, kept, res);
        }
        if (w->solver_failures && n < len)
            snprintf(buf + n, len - n, "; %zu run%s failed in the solver (raise simulation.max_steps or relax "
                     "simulation.rtol): a window edge next to them is the solver's, not a requirement's",
                     w->solver_failures, w->solver_failures == 1 ? "" : "s");
        return;
    }
    n = (size_t)snprintf(buf, len, "no %s.%s in %s .. %s meets every requirement:", in->group, in->name,
                         a, b);
    for (size_t i = 0; i < w->nreq && n < len; i++) {
        if (w->excl[i].nfail == 0) {
            n += (size_t)snprintf(buf + n, len - n, " %s passes everywhere;", w->excl[i].name);
            continue;
        }
        n += (size_t)snprintf(buf + n, len - n, " %s fails on", w->excl[i].name);
        for (size_t m = 0; m < w->excl[i].nfail && n < len; m++) {
            fmt_key(s->key, w->excl[i].fail_from[m], a, sizeof a);
            fmt_key(s->key, w->excl[i].fail_to[m], b, sizeof b);
            n += (size_t)snprintf(buf + n, len - n, "%s %s .. %s", m ? "," : "", a, b);
        }
        if (n < len)
            n += (size_t)snprintf(buf + n, len - n, ";");
    }
    if (n > 0 && n < len && buf[n - 1] == ';')
        buf[--n] = '\0';
    if (n < len) {
        char res[128];
        study_resolution_describe(&w->res, s->key, res, sizeof res);
        n += (size_t)snprintf(buf + n, len - n, "; resolution %s", res);
    }
    if (w->solver_failures && n < len)
        snprintf(buf + n, len - n, "; %zu run%s failed in the solver (raise simulation.max_steps or relax "
                 "simulation.rtol)", w->solver_failures, w->solver_failures == 1 ? "" : "s");
}

int study_target_parse(const char *text, study_target *t, char *err, size_t len)
{
    char name[64];
    const char *eq = strchr(text, '=');
    if (!eq || (size_t)(eq - text) >= sizeof name) {
        snprintf(err, len, "\"%s\": expected QUANTITY=VALUE, e.g. deploy_time=8s, latch_speed=5deg/s, "
                 "latch_energy=2mJ, peak_current=0.1A", text);
        return -1;
    }
    /* the quantity's name without the blanks around it */
    const char *from = text + strspn(text, " \t");
    size_t nl = (size_t)(eq - from);
    while (nl > 0 && (from[nl - 1] == ' ' || from[nl - 1] == '\t'))
        nl--;
    snprintf(name, sizeof name, "%.*s", (int)nl, from);
    char *nm = name;
    if (run_quantity_parse(nm, &t->q) != 0) {
        char names[256] = "";
        for (int q = 0, n = 0; q < RUN_Q_COUNT && n >= 0 && (size_t)n < sizeof names; q++)
            n += snprintf(names + n, sizeof names - (size_t)n, "%s%s", q ? ", " : "",
                          run_quantity_name((run_quantity)q));
        snprintf(err, len, "\"%s\": unknown quantity \"%s\" (%s)", text, nm, names);
        return -1;
    }
    char why[256];
    if (units_parse(eq + 1, run_quantity_dim(t->q), &t->value, why, sizeof why) != 0) {
        snprintf(err, len, "\"%s\": %s", text, why);
        return -1;
    }
    return 0;
}
