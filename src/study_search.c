/* SPDX-License-Identifier: MIT */
/* study_search: the search over one key (see include/study_search.h): its
 * default range, base grid and resolution, the runs at values of the key
 * on one copy of the design, the refined scan and Brent's root finder.
 * Threads: no global state; a worker thread may run a scan on its own
 * design. */
#include "study_search.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

ds_status study_search_ctx_init(study_search_ctx *c, const design *d, settings_id key, diag *e)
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

void study_search_ctx_free(study_search_ctx *c)
{
    free(c->work);
    c->work = NULL;
}

ds_status study_search_set_key(design *w, settings_id key, double x, int validate, const char *origin, diag *e)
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
ds_status study_search_ctx_run(study_search_ctx *c, double x, run_result *r, diag *e)
{
    ds_status st = study_search_set_key(c->work, c->key, x, c->validate, "the search", e);
    if (st != DS_OK)
        return st;
    c->runs++;
    return run_design(c->work, r, e);
}

/* Whether the design is valid (and runs) with KEY at X; W is scratch. */
static int valid_at(design *w, const design *d, settings_id key, double x)
{
    diag e = { "" };
    model_params p;
    *w = *d;
    if (study_search_set_key(w, key, x, key != S_CIRCUIT_REXT, "the search", &e) != DS_OK)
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

study_search_res study_search_resolution(const study_search *s)
{
    size_t n = s->scan < 3 ? 3 : s->scan;
    study_search_res r = { 0.0, 0.0, NAN, NAN, NAN, NAN };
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

/* The spacing the guarantee allows at X. */
double study_search_res_at(const study_search_res *r, double x)
{
    return fmax(r->absolute, r->relative * fabs(x));
}

/* Brent's root finder (R. P. Brent, Algorithms for Minimization without
 * Derivatives, 1973, ch. 4, "zero"): inverse quadratic interpolation or the
 * secant where it stays inside the bracket [b, c] and shrinks it fast
 * enough, else bisection.  F(a) and F(b) have opposite signs.  Returns the
 * end of the final bracket (width <= 4 eps |b| + tol) where |F| is least;
 * *OK is 0 when F returned NaN inside the bracket. */

double study_search_brent(study_search_root_fn f, void *u, double a, double b, double fa, double fb, double tol,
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

ds_status study_search_scan_init(study_search_scan *sc, const design *d, const study_search *s, int track_q,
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
    return study_search_ctx_init(&sc->c, d, s->key, e);
}

void study_search_scan_free(study_search_scan *sc)
{
    study_search_ctx_free(&sc->c);
    free(sc->v);
    sc->v = NULL;
}

/* Run at X into *P; a failed solver is a sample too (ok = 0). */
ds_status study_search_scan_eval(study_search_scan *sc, double x, study_search_sample *p)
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
    ds_status st = study_search_ctx_run(&sc->c, x, &rr, &ce);
    if (st != DS_OK && st != DS_ERR_SOLVER) {
        sc->hard = st;
        return diag_fail(sc->e, st, "%s", ce.msg);
    }
    if (sc->s.progress) {
        study_search_progress_info pi = { sc->c.runs, sc->grid_done, sc->s.scan, st == DS_OK ? &rr : NULL };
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
ds_status study_search_scan_add(study_search_scan *sc, double x, study_search_sample *out)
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
        study_search_sample *nv = realloc(sc->v, cap * sizeof *nv);
        if (!nv)
            return sc->hard = diag_fail(sc->e, DS_ERR_NOMEM, "out of memory");
        sc->v = nv;
        sc->cap = cap;
    }
    study_search_sample p;
    ds_status st = study_search_scan_eval(sc, x, &p);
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
static int differ(const study_search_sample *a, const study_search_sample *b)
{
    return a->ok != b->ok || a->outcome != b->outcome || a->reversals != b->reversals ||
           a->sticks != b->sticks || a->switches != b->switches;
}

/* The curves the refinement follows: the quantity (solve) or each margin. */
static size_t ncurves(const study_search_scan *sc)
{
    return sc->track_q ? 1 : sc->nreq;
}

/* (curve nreq, past the margins, is the smallest margin) */
double study_search_curve(const study_search_scan *sc, const study_search_sample *p, size_t c)
{
    return sc->track_q ? p->q : c < sc->nreq ? p->m[c] : p->g;
}

/* x for interpolation: log x on a log grid (away from 0) */
static double ix(const study_search_scan *sc, double x)
{
    return sc->res.relative > 0 && x > 0 ? log(x) : x;
}

/* Mark intervals (i, i + 1) to split: 1 down to the fine width (a change
 * of kind), 2 down to a sixteenth of the resolution (a pass flag, a bend, a
 * turn of the curve). */
static void mark_splits(const study_search_scan *sc, unsigned char *mark)
{
    size_t nc = ncurves(sc);
    double spread[RUN_REQ_MAX + 1];
    for (size_t c = 0; c < nc; c++) {
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (size_t k = 0; k < sc->n; k++) {
            double y = study_search_curve(sc, &sc->v[k], c);
            if (isfinite(y)) {
                lo = fmin(lo, y);
                hi = fmax(hi, y);
            }
        }
        spread[c] = hi > lo ? hi - lo : 0.0;
    }
    memset(mark, 0, sc->n);
    for (size_t k = 0; k + 1 < sc->n; k++) {
        const study_search_sample *a = &sc->v[k], *b = &sc->v[k + 1];
        if (differ(a, b))
            mark[k] = 1;
        else if (a->pass != b->pass)
            mark[k] = 2;
    }
    for (size_t k = 1; k + 1 < sc->n; k++) {
        const study_search_sample *a = &sc->v[k - 1], *b = &sc->v[k], *c3 = &sc->v[k + 1];
        for (size_t c = 0; c < nc; c++) {
            double ya = study_search_curve(sc, a, c), yb = study_search_curve(sc, b, c),
                   yc = study_search_curve(sc, c3, c);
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
ds_status study_search_scan_refine(study_search_scan *sc)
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
            double floor_w = mark[k] == 1 ? 1e-9 * scale : study_search_res_at(&sc->res, a) / 16.0;
            if (b - a <= floor_w)
                continue;
            double m = a > 0 && sc->res.relative > 0 && b / a < 1e6 ? sqrt(a) * sqrt(b) : 0.5 * (a + b);
            if (m > a && m < b)
                mids[nmid++] = m;
        }
        if (nmid == 0)
            break;
        for (size_t j = 0; j < nmid && sc->budget > 0; j++, sc->budget--)
            if ((st = study_search_scan_add(sc, mids[j], NULL)) != DS_OK)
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
ds_status study_search_scan_cliffs(study_search_scan *sc)
{
    double lo[SCAN_CLIFFS_MAX], hi[SCAN_CLIFFS_MAX];
    size_t n = 0;
    for (size_t k = 0; k + 1 < sc->n && n < SCAN_CLIFFS_MAX; k++) {
        const study_search_sample *a = &sc->v[k], *b = &sc->v[k + 1];
        if (a->ok && b->ok && (a->outcome == OUTCOME_LATCHED) != (b->outcome == OUTCOME_LATCHED)) {
            lo[n] = a->x;
            hi[n++] = b->x;
        }
    }
    for (size_t j = 0; j < n; j++) {
        study_search_sample pa, pm;
        ds_status st = study_search_scan_add(sc, lo[j], &pa);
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
            if ((st = study_search_scan_add(sc, m, &pm)) != DS_OK)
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

/* The base grid, then (study_search_scan_latched) the grid again over a sliver where
 * it latches. */
ds_status study_search_scan_grid(study_search_scan *sc)
{
    ds_status st;
    for (size_t k = 0; k < sc->s.scan; k++, sc->grid_done = k)
        if ((st = study_search_scan_add(sc, study_search_point(&sc->s, k), NULL)) != DS_OK)
            return st;
    return DS_OK;
}

int study_search_latched(const study_search_sample *p)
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
ds_status study_search_scan_latched(study_search_scan *sc)
{
    double a = NAN, b = NAN;
    for (size_t k = 0; k < sc->n; k++) {
        if (!study_search_latched(&sc->v[k]))
            continue;
        size_t j = k;
        while (j + 1 < sc->n && study_search_latched(&sc->v[j + 1]))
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
    study_search_res r = study_search_resolution(&fine);
    sc->res.fine_from = a;
    sc->res.fine_to = b;
    sc->res.fine_absolute = r.absolute;
    sc->res.fine_relative = r.relative;
    for (size_t k = 0; k < fine.scan; k++) {
        ds_status st = study_search_scan_add(sc, study_search_point(&fine, k), NULL);
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}

/* Curve C (times SIGN) at X, judged and kept as a sample. */
static ds_status scan_at(study_search_scan *sc, double x, size_t c, double sign, double *f)
{
    study_search_sample p;
    ds_status st = study_search_scan_add(sc, x, &p);
    *f = sign * study_search_curve(sc, &p, c);
    return st;
}

/* Golden-section search on [A, B] for the extreme of curve C (SIGN +1: the
 * largest, -1: the smallest), to width TOL; every run becomes a sample. */
ds_status study_search_scan_golden(study_search_scan *sc, size_t c, double sign, double a, double b, double tol)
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
ds_status study_search_scan_turns(study_search_scan *sc, size_t c, double sign, size_t max, double above)
{
    double xs[16][2];
    double fs[16];
    size_t nt = 0;
    if (max > 16)
        max = 16;
    for (size_t k = 1; k + 1 < sc->n; k++) {
        double ya = sign * study_search_curve(sc, &sc->v[k - 1], c), yb = sign * study_search_curve(sc, &sc->v[k], c),
               yc = sign * study_search_curve(sc, &sc->v[k + 1], c);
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
        ds_status st = study_search_scan_golden(sc, c, sign, a, b,
                                                1e-10 * fmax(fmax(fabs(a), fabs(b)), sc->res.absolute));
        if (st != DS_OK)
            return st;
    }
    return DS_OK;
}
