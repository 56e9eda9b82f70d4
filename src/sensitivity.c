/* SPDX-License-Identifier: MIT */
/* sensitivity: one key at a time, its swing and its elasticity (see
 * include/sensitivity.h). */
#include "sensitivity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study.h"
#include "tolerance.h"
#include "units.h"

static const struct {
    const char *name, *unit;
} QTY[SENS_Q_COUNT] = {
    [SENS_Q_DEPLOY_TIME] = { "deploy_time_s", "s" },
    [SENS_Q_LATCH_SPEED] = { "latch_speed_deg_s", "deg/s" },
    [SENS_Q_PEAK_CURRENT] = { "peak_current_a", "A" },
    [SENS_Q_LATCH_ENERGY] = { "latch_kinetic_energy_j", "J" },
    [SENS_Q_LATCH_TORQUE] = { "latch_peak_torque_nm", "N m" },
    [SENS_Q_GEAR_TORQUE] = { "gear_peak_torque_nm", "N m" },
    [SENS_Q_MARGIN_ECSS] = { "margin_ecss_min", "" },
    [SENS_Q_MARGIN_NASA] = { "margin_nasa_min", "" },
};

const char *sens_qty_name(sens_qty q)
{
    return q < SENS_Q_COUNT ? QTY[q].name : "?";
}

const char *sens_qty_unit(sens_qty q)
{
    return q < SENS_Q_COUNT ? QTY[q].unit : "";
}

int sens_qty_at_latch(sens_qty q)
{
    return q == SENS_Q_DEPLOY_TIME || q == SENS_Q_LATCH_SPEED || q == SENS_Q_LATCH_ENERGY;
}

double sens_qty_value(const run_result *r, sens_qty q)
{
    const model_result *m = &r->model;
    switch (q) {
    case SENS_Q_DEPLOY_TIME: return run_quantity_value(m, &r->margins, RUN_Q_DEPLOY_TIME);
    case SENS_Q_LATCH_SPEED: return run_quantity_value(m, &r->margins, RUN_Q_LATCH_SPEED) / UNITS_DEG;
    case SENS_Q_PEAK_CURRENT: return run_quantity_value(m, &r->margins, RUN_Q_PEAK_CURRENT);
    case SENS_Q_LATCH_ENERGY: return run_quantity_value(m, &r->margins, RUN_Q_LATCH_ENERGY);
    case SENS_Q_LATCH_TORQUE: return run_quantity_value(m, &r->margins, RUN_Q_LATCH_TORQUE);
    case SENS_Q_GEAR_TORQUE: return run_quantity_value(m, &r->margins, RUN_Q_GEAR_TORQUE);
    case SENS_Q_MARGIN_ECSS: return r->margins.valid ? r->margins.ecss.min : NAN;
    case SENS_Q_MARGIN_NASA: return r->margins.valid ? r->margins.nasa.min : NAN;
    default: return NAN;
    }
}

static void end_of(const run_result *r, double x, sens_end *out)
{
    out->x = x;
    out->outcome = r->model.outcome;
    out->deployed = r->model.deployed;
    for (int q = 0; q < SENS_Q_COUNT; q++)
        out->y[q] = sens_qty_value(r, (sens_qty)q);
}

/* Whether ID is a key --sensitivity-all moves: a number of the design
 * itself (not a requirement's limit, not the solver's settings), given or
 * defaulted (an optional datasheet figure left out is no value). */
static int movable(const design *d, settings_id id)
{
    const settings_info *s = &settings_table[id];
    if (s->type != SET_REAL)
        return 0;
    if (!strcmp(s->group, "requirements") || !strcmp(s->group, "simulation"))
        return 0;
    return isfinite(design_get(d, id));
}

/* X held within ID's valid range; *CLIPPED set when it had to be. */
static double in_range(settings_id id, double x, int *clipped)
{
    const settings_info *s = &settings_table[id];
    char why[16];
    if (design_check_value(id, x, why, sizeof why) == 0)
        return x;
    *clipped = 1;
    if (x > s->max)
        return s->max;
    return s->min;
}

/* Run D with KEY at X; DS_ERR_INPUT: the design is invalid there. */
static ds_status run_at(const design *d, settings_id key, double x, run_result *r, size_t *runs, diag *e)
{
    (*runs)++;
    return study_run_at(d, key, x, r, e);
}

/* The elasticities of key K at nominal X0 (nonzero): central where both
 * x0 (1 +- h) run, else one-sided; NaN where a quantity is undefined or 0. */
static ds_status elasticities(const design *d, sens_key *k, const sens_end *nom, size_t *runs, diag *e)
{
    double x0 = k->nominal, h = SENS_STEP;
    double xs[2] = { x0 * (1.0 - h), x0 * (1.0 + h) };
    sens_end ends[2];
    int ok[2];
    for (int q = 0; q < SENS_Q_COUNT; q++)
        k->elasticity[q] = NAN;
    if (x0 == 0.0 || !isfinite(x0))
        return DS_OK;
    for (int s = 0; s < 2; s++) {
        run_result r;
        diag e2 = { "" };
        char why[16];
        ok[s] = design_check_value(k->key, xs[s], why, sizeof why) == 0;
        if (!ok[s])
            continue;
        ds_status st = run_at(d, k->key, xs[s], &r, runs, &e2);
        if (st == DS_ERR_INPUT) {
            ok[s] = 0;
            continue;
        }
        if (st != DS_OK) {
            *e = e2;
            return st;
        }
        end_of(&r, xs[s], &ends[s]);
    }
    if (!ok[0] && !ok[1])
        return DS_OK;
    const sens_end *a = ok[0] ? &ends[0] : nom, *b = ok[1] ? &ends[1] : nom;
    double xa = ok[0] ? xs[0] : x0, xb = ok[1] ? xs[1] : x0;
    k->one_sided = !(ok[0] && ok[1]);
    for (int q = 0; q < SENS_Q_COUNT; q++) {
        double y0 = nom->y[q], ya = a->y[q], yb = b->y[q];
        if (!isfinite(y0) || !isfinite(ya) || !isfinite(yb) || y0 == 0.0)
            continue;
        if (a->outcome != nom->outcome || b->outcome != nom->outcome)
            continue;
        k->elasticity[q] = (x0 / y0) * (yb - ya) / (xb - xa);
    }
    return DS_OK;
}

/* Key K's run at end X into END; an error names the key. */
static ds_status run_end(const design *d, settings_id key, double x, sens_end *end, size_t *runs, diag *e)
{
    run_result r;
    diag e2 = { "" };
    ds_status st = run_at(d, key, x, &r, runs, &e2);
    if (st != DS_OK) {
        char name[96], v[40];
        units_format_roundtrip(x, v, sizeof v);
        return diag_fail(e, st, "--sensitivity: %s = %s (SI): %s", design_key_name(key, name), v, e2.msg);
    }
    end_of(&r, x, end);
    return DS_OK;
}

ds_status sens_run(const design *d, int all, double fraction, sens_progress_fn progress, void *user,
                   sens_result *out, diag *e)
{
    ds_status st;
    run_result r;
    memset(out, 0, sizeof *out);
    out->all = all;
    out->fraction = fraction;
    if (!all) {
        if (d->ntol == 0)
            return diag_fail(e, DS_ERR_INPUT, "--sensitivity: the design has no tolerances (give tolerances = "
                             "{ ... }; or --set tolerances.spring.stiffness=\"10 %%\"; or --sensitivity-all 10%%)");
        if ((st = tol_check(d, e)) != DS_OK)
            return st;
    } else if (!(fraction > 0.0 && fraction < 1.0)) {
        return diag_fail(e, DS_ERR_INPUT, "--sensitivity-all: the move must be above 0 and below 100 %%");
    }
    out->runs++;
    if ((st = run_design(d, &r, e)) != DS_OK)
        return st;
    end_of(&r, NAN, &out->nominal);
    for (int q = 0; q < SENS_Q_COUNT; q++)
        out->reported[q] = 1;
    out->reported[SENS_Q_LATCH_TORQUE] = out->reported[SENS_Q_GEAR_TORQUE] = design_get(d, S_LATCH_K) > 0.0;
    out->reported[SENS_Q_MARGIN_ECSS] = isfinite(out->nominal.y[SENS_Q_MARGIN_ECSS]);
    out->reported[SENS_Q_MARGIN_NASA] = isfinite(out->nominal.y[SENS_Q_MARGIN_NASA]);
    /* the keys */
    settings_id keys[SENS_KEYS_MAX];
    double lo[SENS_KEYS_MAX], hi[SENS_KEYS_MAX];
    int clipped[SENS_KEYS_MAX] = { 0 };
    size_t nk = 0;
    if (!all) {
        for (size_t t = 0; t < d->ntol && nk < SENS_KEYS_MAX; t++) {
            double x = tol_nominal(d, &d->tol[t]), b = tol_band(d, &d->tol[t]);
            keys[nk] = d->tol[t].key;
            lo[nk] = x - b;
            hi[nk] = x + b;
            nk++;
        }
    } else {
        for (int id = 0; id < S_COUNT && nk < SENS_KEYS_MAX; id++) {
            if (!movable(d, (settings_id)id))
                continue;
            double x = design_get(d, (settings_id)id);
            if (x == 0.0) {
                out->nzero++;
                continue;
            }
            keys[nk] = (settings_id)id;
            double a = x * (1.0 - fraction), b = x * (1.0 + fraction);
            lo[nk] = in_range((settings_id)id, fmin(a, b), &clipped[nk]);
            hi[nk] = in_range((settings_id)id, fmax(a, b), &clipped[nk]);
            nk++;
        }
    }
    for (size_t j = 0; j < nk; j++) {
        sens_key *k = &out->k[out->nkeys];
        memset(k, 0, sizeof *k);
        k->key = keys[j];
        k->nominal = design_get(d, keys[j]);
        k->clipped = clipped[j];
        if ((st = run_end(d, keys[j], lo[j], &k->low, &out->runs, e)) == DS_OK)
            st = run_end(d, keys[j], hi[j], &k->high, &out->runs, e);
        if (st == DS_ERR_INPUT && all) {
            /* a move the design's rules refuse (the latch beyond the
               preload, ...): the key is left out, and said so */
            if (out->nskipped < SENS_KEYS_MAX) {
                out->skipped[out->nskipped] = keys[j];
                snprintf(out->skipped_why[out->nskipped], sizeof out->skipped_why[0], "%.150s", e->msg);
                out->nskipped++;
            }
            continue;
        }
        if (st != DS_OK)
            return st;
        if ((st = elasticities(d, k, &out->nominal, &out->runs, e)) != DS_OK)
            return st;
        out->nkeys++;
        if (progress && progress(j + 1, nk, user))
            return diag_fail(e, DS_ERR_INTERRUPTED, "stopped after %zu of %zu keys", j + 1, nk);
    }
    return DS_OK;
}

int sens_outcome_changes(const sens_key *k, char *why, size_t len)
{
    if (k->low.outcome == k->high.outcome)
        return 0;
    if (why)
        snprintf(why, len, "%s at key_low but %s at key_high", model_outcome_name(k->low.outcome),
                 model_outcome_name(k->high.outcome));
    return 1;
}

double sens_swing(const sens_key *k, sens_qty q)
{
    double a = k->low.y[q], b = k->high.y[q];
    if (!isfinite(a) || !isfinite(b))
        return NAN;
    return fabs(b - a);
}

/* The sort's rank of key K for Q: outcome changes (2), a swing (1), none (0). */
static int klass(const sens_key *k, sens_qty q)
{
    if (sens_qty_at_latch(q) && sens_outcome_changes(k, NULL, 0))
        return 2;
    return isfinite(sens_swing(k, q)) ? 1 : 0;
}

/* Whether key A goes after key B in Q's order. */
static int after(const sens_result *s, sens_qty q, size_t a, size_t b)
{
    const sens_key *ka = &s->k[a], *kb = &s->k[b];
    int ca = klass(ka, q), cb = klass(kb, q);
    if (ca != cb)
        return ca < cb;
    if (ca == 1) {
        double sa = sens_swing(ka, q), sb = sens_swing(kb, q);
        if (sa != sb)
            return sa < sb;
    }
    return a > b;
}

void sens_order(const sens_result *s, sens_qty q, size_t *idx)
{
    for (size_t i = 0; i < s->nkeys; i++)
        idx[i] = i;
    /* insertion sort: stable, a few dozen keys */
    for (size_t i = 1; i < s->nkeys; i++) {
        size_t v = idx[i], j = i;
        while (j > 0 && after(s, q, idx[j - 1], v)) {
            idx[j] = idx[j - 1];
            j--;
        }
        idx[j] = v;
    }
}
