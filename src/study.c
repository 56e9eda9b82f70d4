/* SPDX-License-Identifier: MIT */
/* study: sweeps, solving for a key and the design window, and the
 * sentences that explain their answers (see include/study.h; the ranges
 * are study_range.c's, the search's grid and its refined scan
 * study_search.c's).  Threads: no global state; a worker thread may call
 * any of it on its own design. */
#include "study.h"

#include "margin.h"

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
    study_search_ctx c;
    ds_status st = study_search_ctx_init(&c, d, key, e);
    if (st != DS_OK)
        return st;
    st = study_search_ctx_run(&c, x, r, e);
    study_search_ctx_free(&c);
    return st;
}

/* The sweeps set a key as the searches' runs do. */
static ds_status set_key(design *w, settings_id key, double x, int validate, const char *origin, diag *e)
{
    return study_search_set_key(w, key, x, validate, origin, e);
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
        pt.run = NULL;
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
            pt.run = &rr;
        }
        st = DS_OK;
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

void study_resolution_describe(const study_search_res *r, settings_id key, char *buf, size_t len)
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


/* The refined scan and its runs (study_search.h), by their short names. */
typedef study_search_scan scanner;
typedef study_search_sample sample;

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
    if (r->sc->hard != DS_OK || study_search_scan_eval(r->sc, x, &p) != DS_OK)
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
    /* the lock-up quantities are a compliant latch's: on a rigid one they
     * have no value at any key, which is no "does not latch" */
    if ((t->q == RUN_Q_LATCH_TORQUE || t->q == RUN_Q_GEAR_TORQUE || t->q == RUN_Q_LATCH_REBOUND)
        && !(design_get(d, S_LATCH_K) > 0) && srch->key != S_LATCH_K)
        return diag_fail(e, DS_ERR_INPUT, "%s is a compliant latch's and the design's latch is rigid "
                         "(latch.stiffness = 0): set latch.stiffness (e.g. --set \"latch.stiffness=1e6 N m/rad\") "
                         "to solve for it, or solve --for latch.stiffness", run_quantity_name(t->q));
    if ((st = study_search_scan_init(&sc, d, srch, 1, t->q, e)) != DS_OK)
        return st;
    if ((st = study_search_scan_grid(&sc)) != DS_OK || (st = study_search_scan_cliffs(&sc)) != DS_OK ||
        (st = study_search_scan_latched(&sc)) != DS_OK || (st = study_search_scan_cliffs(&sc)) != DS_OK || (st = study_search_scan_refine(&sc)) != DS_OK ||
        (st = study_search_scan_turns(&sc, 0, 1.0, 8, -HUGE_VAL)) != DS_OK ||
        (st = study_search_scan_turns(&sc, 0, -1.0, 8, -HUGE_VAL)) != DS_OK)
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
            x = study_search_brent(solve_f, &rc, sc.v[k].x, sc.v[k + 1].x, fa, sc.v[k + 1].q - t->value, 0.0, &ok);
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
        st = study_search_ctx_run(&sc.c, x, &rr, &ce);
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
    study_search_scan_free(&sc);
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
    if (r->sc->hard != DS_OK || study_search_scan_eval(r->sc, x, &p) != DS_OK)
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
    double x = study_search_brent(window_g, &rc, f->x, p->x, ga, gb, tol, &ok);
    /* the edge itself must pass: step to the passing side within tol */
    double step = (p->x > f->x ? 1 : -1) * tol, bad = f->x;
    for (int i = 0; i < 6; i++) {
        sample s;
        if (study_search_scan_eval(sc, x, &s) != DS_OK)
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
        if (m == good || m == bad || study_search_scan_eval(sc, m, &s) != DS_OK)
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
    return study_search_brent(window_g, &rc, sc->v[ka].x, sc->v[kb].x, ga, gb, tol, &ok);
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
                double gap = sc->v[k + 1].x - sc->v[k].x;
                double allow = study_search_res_at(&sc->res, sc->v[k].x) * (1 + 1e-9);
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
                double a = sc->v[k].x, gap = sc->v[k + 1].x - a, allow = study_search_res_at(&sc->res, a) * (1 + 1e-9);
                if (gap <= allow)
                    continue;
                size_t parts = (size_t)ceil(gap / allow);
                for (size_t j = 1; j < parts && nx < need; j++)
                    xs[nx++] = a + gap * (double)j / (double)parts;
            }
        ds_status st = DS_OK;
        for (size_t j = 0; j < nx && st == DS_OK; j++)
            st = study_search_scan_add(sc, xs[j], NULL);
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
        return lo > 0 && sc->v[lo - 1].ok && !study_search_latched(&sc->v[lo - 1]);
    while (lo < sc->n && sc->v[lo].x <= x)
        lo++;
    return lo < sc->n && sc->v[lo].ok && !study_search_latched(&sc->v[lo]);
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
        if (!isnan(cliff[w]) && ((st = study_search_scan_add(sc, lo[w], NULL)) != DS_OK ||
                                 (st = study_search_scan_add(sc, hi[w], NULL)) != DS_OK))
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
    if ((st = study_search_scan_init(&sc, d, srch, 0, RUN_Q_DEPLOY_TIME, e)) != DS_OK)
        return st;
    if ((st = study_search_scan_grid(&sc)) != DS_OK || (st = study_search_scan_cliffs(&sc)) != DS_OK ||
        (st = study_search_scan_latched(&sc)) != DS_OK || (st = study_search_scan_cliffs(&sc)) != DS_OK || (st = study_search_scan_refine(&sc)) != DS_OK)
        goto done;
    /* a margin's dip between runs that might reach 0 */
    for (size_t i = 0; i < nreq; i++)
        if ((st = study_search_scan_turns(&sc, i, -1.0, 8, -0.25)) != DS_OK)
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
                (st = study_search_scan_golden(&sc, nreq, 1.0, around[j][0], around[j][1],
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
                if ((st = study_search_scan_add(&sc, gap[g][0] + (gap[g][1] - gap[g][0]) * q / 4.0, NULL)) != DS_OK)
                    goto done;
    }
    if ((st = window_recommend(&sc, out)) != DS_OK)
        goto done;
    st = sc.hard;
done:
    out->res = sc.res;
    out->runs = sc.c.runs;
    out->solver_failures = (size_t)sc.solver_failures;
    study_search_scan_free(&sc);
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
