/* SPDX-License-Identifier: MIT */
/* mcrank: Spearman's rank correlation of the keys with the quantities of a
 * Monte Carlo (see include/mcrank.h). */
#include "mcrank.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct ranked {
    double v;
    size_t i;
} ranked;

static int cmp_ranked(const void *a, const void *b)
{
    const ranked *x = a, *y = b;
    if (x->v != y->v)
        return x->v < y->v ? -1 : 1;
    return (x->i > y->i) - (x->i < y->i);
}

/* The ranks (1..m, ties averaged) of V[0..m) into R; S is scratch. */
static void ranks(const double *v, size_t m, double *r, ranked *s)
{
    for (size_t i = 0; i < m; i++) {
        s[i].v = v[i];
        s[i].i = i;
    }
    qsort(s, m, sizeof *s, cmp_ranked);
    for (size_t a = 0; a < m;) {
        size_t b = a + 1;
        while (b < m && s[b].v == s[a].v)
            b++;
        double avg = 0.5 * (double)(a + 1 + b); /* mean of a+1 .. b */
        for (size_t k = a; k < b; k++)
            r[s[k].i] = avg;
        a = b;
    }
}

/* Pearson's correlation of X and Y (M values); NaN when one is constant. */
static double pearson(const double *x, const double *y, size_t m)
{
    double mx = 0, my = 0, sxy = 0, sxx = 0, syy = 0;
    for (size_t i = 0; i < m; i++) {
        mx += x[i];
        my += y[i];
    }
    mx /= (double)m;
    my /= (double)m;
    for (size_t i = 0; i < m; i++) {
        double a = x[i] - mx, b = y[i] - my;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    if (!(sxx > 0) || !(syy > 0))
        return NAN;
    double r = sxy / sqrt(sxx * syy);
    return r > 1 ? 1 : r < -1 ? -1 : r;
}

static void cell_of(double rho, size_t m, mcrank_cell *c)
{
    c->n = m;
    c->rho = c->se = c->lo = c->hi = NAN;
    if (m < 4 || isnan(rho))
        return;
    double sz = sqrt(1.06 / (double)(m - 3));
    c->rho = rho;
    c->se = (1.0 - rho * rho) * sz;
    if (fabs(rho) >= 1.0) {
        c->lo = c->hi = rho;
        return;
    }
    double z = atanh(rho);
    c->lo = tanh(z - 1.96 * sz);
    c->hi = tanh(z + 1.96 * sz);
}

/* The quantity J of record R, or NaN. */
static double qty_of(const mc_record *r, size_t j)
{
    switch (j) {
    case 0: return r->deploy_time_s;
    case 1: return r->latch_speed_deg_s;
    case 2: return r->latch_kinetic_energy_j;
    case 3: return r->peak_current_a;
    case 4: return r->latch_peak_torque_nm;
    case 5: return r->gear_peak_torque_nm;
    default: return (double)((r->fails >> (j - 6)) & 1u);
    }
}

ds_status mcrank_compute(const mc_record *recs, const double *values, size_t n, const char (*keys)[80],
                         size_t nkeys, const mc_reqs *reqs, mcrank *out, diag *e)
{
    static const char *const qname[6] = {
        "deploy_time_s", "latch_speed_deg_s", "latch_kinetic_energy_j", "peak_current_a",
        "latch_peak_torque_nm", "gear_peak_torque_nm",
    };
    memset(out, 0, sizeof *out);
    if (nkeys > DESIGN_TOL_MAX)
        nkeys = DESIGN_TOL_MAX;
    out->nkeys = nkeys;
    for (size_t k = 0; k < nkeys; k++)
        snprintf(out->key[k], sizeof out->key[k], "%s", keys[k]);
    double *qy = malloc((n ? n : 1) * sizeof *qy), *kx = malloc((n ? n : 1) * sizeof *kx);
    double *ry = malloc((n ? n : 1) * sizeof *ry), *rx = malloc((n ? n : 1) * sizeof *rx);
    size_t *at = malloc((n ? n : 1) * sizeof *at);
    ranked *scratch = malloc((n ? n : 1) * sizeof *scratch);
    if (!qy || !kx || !ry || !rx || !at || !scratch) {
        free(qy), free(kx), free(ry), free(rx), free(at), free(scratch);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory for the ranking of %zu samples", n);
    }
    for (size_t j = 0; j < 6 + reqs->n && out->nq < MCRANK_QTY_MAX; j++) {
        size_t m = 0;
        for (size_t i = 0; i < n; i++) {
            double y = qty_of(&recs[i], j);
            if (!isnan(y)) {
                qy[m] = y;
                at[m++] = i;
            }
        }
        if (j >= 4 && j < 6 && m == 0)
            continue; /* the lock-up's: only with a compliant latch */
        size_t q = out->nq++;
        if (j < 6)
            snprintf(out->quantity[q], sizeof out->quantity[q], "%s", qname[j]);
        else
            snprintf(out->quantity[q], sizeof out->quantity[q], "%.31s_fails", reqs->name[j - 6]);
        if (m > 0)
            ranks(qy, m, ry, scratch);
        for (size_t k = 0; k < nkeys; k++) {
            double rho = NAN;
            if (m > 0) {
                for (size_t t = 0; t < m; t++)
                    kx[t] = values[at[t] * nkeys + k];
                ranks(kx, m, rx, scratch);
                rho = pearson(rx, ry, m);
            }
            cell_of(rho, m, &out->c[q][k]);
        }
        /* the keys by |rho|, largest first; no rho last; ties by key order */
        size_t *o = out->order[q];
        for (size_t k = 0; k < nkeys; k++) {
            size_t v = k, t = k;
            double av = fabs(out->c[q][v].rho);
            while (t > 0) {
                double au = fabs(out->c[q][o[t - 1]].rho);
                int later = isnan(au) ? !isnan(av) : (!isnan(av) && av > au);
                if (!later)
                    break;
                o[t] = o[t - 1];
                t--;
            }
            o[t] = v;
        }
    }
    free(qy), free(kx), free(ry), free(rx), free(at), free(scratch);
    return DS_OK;
}
