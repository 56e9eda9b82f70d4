/* SPDX-License-Identifier: MIT */
/* montecarlo: tolerance samples on POSIX threads and their summary (see
 * include/montecarlo.h); the samples file is mc_file's, the printers
 * mc_print's. */
#include "montecarlo.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tolerance.h"
#include "units.h"

/* ---- the counter-based stream -------------------------------------------- */

/* SplitMix64's finaliser (Steele, Lea and Flood, "Fast splittable
 * pseudorandom number generators", OOPSLA 2014; the constants are those of
 * java.util.SplittableRandom): a bijection of 64-bit words that mixes every
 * input bit into every output bit. */
static uint64_t mix64(uint64_t z)
{
    z += UINT64_C(0x9E3779B97F4A7C15);
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

/* Draw J of key K in sample I: a uniform double in (0, 1), from the top 53
 * bits of the hash of the counter (seed, i, k, j). */
static double uniform01(uint64_t seed, uint64_t i, unsigned k, unsigned j)
{
    uint64_t h = mix64(mix64(mix64(seed) ^ i) ^ (((uint64_t)k << 32) | j));
    return ((double)(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double mc_draw(uint64_t seed, uint64_t i, unsigned k, design_dist dist)
{
    if (dist != DESIGN_DIST_NORMAL)
        return 2.0 * uniform01(seed, i, k, 0) - 1.0;
    /* Box-Muller: z = sqrt(-2 ln u1) cos(2 pi u2) is standard normal; redrawn
     * (next pair of counters) beyond 3 sigma, so |u| = |z| / 3 <= 1. */
    for (unsigned j = 0; j < 64; j += 2) {
        double u1 = uniform01(seed, i, k, j), u2 = uniform01(seed, i, k, j + 1);
        double z = sqrt(-2.0 * log(u1)) * cos(2.0 * UNITS_PI * u2);
        if (fabs(z) <= 3.0)
            return z / 3.0;
    }
    return 0.0; /* 32 draws beyond 3 sigma: probability 0.0027^32 */
}

/* ---- running ------------------------------------------------------------- */

#define CHUNK 32

typedef struct pool {
    const design *d;
    const mc_opts *o;
    mc_record *recs;
    double *values;               /* (to - from) x ntol, or NULL           */
    pthread_mutex_t lock;
    uint64_t next, done;          /* next sample to claim, samples finished */
    atomic_int stop;              /* set on error or by the progress hook  */
    ds_status status;
    diag err;
    model_stop hook;              /* the starting thread's stop hook       */
} pool;

static void *worker(void *arg)
{
    pool *pl = arg;
    model_stop_set(pl->hook);
    const design *d = pl->d;
    size_t nt = d->ntol;
    design *w = malloc(sizeof *w);
    diag e = { "" };
    ds_status st = DS_OK;
    if (!w) {
        st = diag_fail(&e, DS_ERR_NOMEM, "out of memory");
        goto out;
    }
    *w = *d;
    for (;;) {
        uint64_t a, b;
        pthread_mutex_lock(&pl->lock);
        if (atomic_load(&pl->stop) || pl->next >= pl->o->to) {
            pthread_mutex_unlock(&pl->lock);
            break;
        }
        a = pl->next;
        b = a + CHUNK < pl->o->to ? a + CHUNK : pl->o->to;
        pl->next = b;
        pthread_mutex_unlock(&pl->lock);
        uint64_t i = a;
        for (; i < b && !atomic_load(&pl->stop); i++) {
            double u[DESIGN_TOL_MAX], v[DESIGN_TOL_MAX];
            run_result rr;
            const model_result *r = &rr.model;
            const run_reqs *q = &rr.reqs;
            for (size_t k = 0; k < nt; k++)
                u[k] = mc_draw(pl->o->seed, i, (unsigned)k, d->tol[k].dist);
            tol_values(d, u, v);
            tol_set_values(w, v);
            if ((st = run_design(w, &rr, &e)) != DS_OK) {
                char msg[sizeof e.msg];
                snprintf(msg, sizeof msg, "%s", e.msg);
                diag_fail(&e, st, "sample %llu: %s", (unsigned long long)i, msg);
                goto out;
            }
            mc_record *rec = &pl->recs[i - pl->o->from];
            rec->index = i;
            rec->deployed = r->deployed;
            rec->pass = q->all_pass;
            rec->warned = rr.warned;
            rec->fails = 0;
            for (size_t k = 0; k < q->n; k++)
                if (!q->r[k].pass)
                    rec->fails |= 1u << k;
            rec->deploy_time_s = run_quantity_value(r, &rr.margins, RUN_Q_DEPLOY_TIME);
            rec->latch_speed_deg_s = run_quantity_value(r, &rr.margins, RUN_Q_LATCH_SPEED) / UNITS_DEG;
            rec->latch_kinetic_energy_j = run_quantity_value(r, &rr.margins, RUN_Q_LATCH_ENERGY);
            rec->peak_current_a = run_quantity_value(r, &rr.margins, RUN_Q_PEAK_CURRENT);
            rec->latch_peak_torque_nm = run_quantity_value(r, &rr.margins, RUN_Q_LATCH_TORQUE);
            rec->gear_peak_torque_nm = run_quantity_value(r, &rr.margins, RUN_Q_GEAR_TORQUE);
            if (pl->values)
                memcpy(pl->values + (i - pl->o->from) * nt, v, nt * sizeof *v);
        }
        pthread_mutex_lock(&pl->lock);
        pl->done += i - a;
        pthread_mutex_unlock(&pl->lock);
    }
out:
    if (st != DS_OK) {
        pthread_mutex_lock(&pl->lock);
        if (pl->status == DS_OK) {
            pl->status = st;
            pl->err = e;
        }
        atomic_store(&pl->stop, 1);
        pthread_mutex_unlock(&pl->lock);
    }
    free(w);
    return NULL;
}

void mc_run_warnings(const mc_record *recs, size_t n, diag_warnings *w)
{
    for (int c = DIAG_W_RUN_FIRST; c <= DIAG_W_RUN_LAST; c++) {
        unsigned bit = 1u << (c - DIAG_W_RUN_FIRST);
        size_t count = 0, first = 0;
        for (size_t i = n; i-- > 0;)
            if (recs[i].warned & bit) {
                count++;
                first = i;
            }
        if (count)
            diag_warn_about(w, (diag_warning_code)c, NULL, "monte carlo: %zu of %zu samples (%.3g %%): %s (the first: "
                            "sample %llu)", count, n, 100.0 * (double)count / (double)n,
                            run_warning_what((diag_warning_code)c), (unsigned long long)recs[first].index);
    }
}

static void reqs_of(const design *d, mc_reqs *reqs)
{
    run_reqs q;
    run_requirements_list(d, &q);
    reqs->n = q.n;
    for (size_t k = 0; k < q.n; k++)
        snprintf(reqs->name[k], sizeof reqs->name[k], "%s", q.r[k].name);
}

ds_status mc_run(const design *d, const mc_opts *o, mc_record **recs, mc_reqs *reqs, diag *e)
{
    return mc_run_values(d, o, recs, NULL, reqs, e);
}

ds_status mc_run_values(const design *d, const mc_opts *o, mc_record **recs, double **values, mc_reqs *reqs,
                        diag *e)
{
    pool pl;
    pthread_t th[MC_THREADS_MAX];
    unsigned nth = 0;
    ds_status st;
    *recs = NULL;
    if (values)
        *values = NULL;
    if (!(o->from <= o->to && o->to <= o->samples && o->samples <= MC_SAMPLES_MAX))
        return diag_fail(e, DS_ERR_INPUT, "--sample-range %llu:%llu is not within 0:%llu",
                         (unsigned long long)o->from, (unsigned long long)o->to,
                         (unsigned long long)o->samples);
    if (d->ntol == 0)
        return diag_fail(e, DS_ERR_INPUT, "the design has no tolerances (give tolerances = { ... }; or "
                         "--set tolerances.spring.stiffness=\"10 %%\")");
    if ((st = tol_check(d, e)) != DS_OK)
        return st;
    reqs_of(d, reqs);
    memset(&pl, 0, sizeof pl);
    pl.d = d;
    pl.o = o;
    size_t n = (size_t)(o->to - o->from);
    pl.recs = calloc(n ? n : 1, sizeof *pl.recs);
    if (values)
        pl.values = calloc(n ? n * d->ntol : 1, sizeof *pl.values);
    if (!pl.recs || (values && !pl.values)) {
        free(pl.recs);
        free(pl.values);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory for %zu samples", n);
    }
    for (size_t i = 0; i < n; i++)
        pl.recs[i].index = UINT64_MAX; /* not run (yet) */
    pl.next = o->from;
    pl.hook = model_stop_get();
    atomic_init(&pl.stop, 0);
    /* the hook's first call before any sample: the study shows that it has
       begun however soon it ends, and a stop asked already is honoured */
    if (o->progress && o->progress(0, n, o->user)) {
        atomic_store(&pl.stop, 1);
        pl.status = DS_ERR_INTERRUPTED;
    }
    pthread_mutex_init(&pl.lock, NULL);
    unsigned want = o->threads < 1 ? 1 : o->threads > MC_THREADS_MAX ? MC_THREADS_MAX : o->threads;
    for (; nth < want; nth++)
        if (pthread_create(&th[nth], NULL, worker, &pl) != 0)
            break;
    if (nth == 0)
        worker(&pl); /* no thread could start: run here */
    /* progress from this thread while the workers run */
    while (o->progress && nth > 0) {
        pthread_mutex_lock(&pl.lock);
        uint64_t done = pl.done;
        int over = atomic_load(&pl.stop) || done >= n;
        pthread_mutex_unlock(&pl.lock);
        if (over)
            break;
        if (o->progress((size_t)done, n, o->user)) {
            pthread_mutex_lock(&pl.lock);
            atomic_store(&pl.stop, 1);
            if (pl.status == DS_OK)
                pl.status = DS_ERR_INTERRUPTED;
            pthread_mutex_unlock(&pl.lock);
            break;
        }
        struct timespec ts = { 0, 50 * 1000 * 1000 };
        nanosleep(&ts, NULL);
    }
    for (unsigned k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_mutex_destroy(&pl.lock);
    if (pl.status == DS_ERR_INTERRUPTED) {
        /* the finished samples up to the first gap: the study of that slice */
        size_t k = 0;
        while (k < n && pl.recs[k].index != UINT64_MAX)
            k++;
        if (o->done)
            *o->done = k;
        diag_fail(e, DS_ERR_INTERRUPTED, "stopped: the first %zu of %zu samples are done", k, n);
        if (values)
            *values = pl.values;
        else
            free(pl.values);
        *recs = pl.recs;
        return DS_ERR_INTERRUPTED;
    }
    if (pl.status != DS_OK) {
        *e = pl.err;
        free(pl.recs);
        free(pl.values);
        return pl.status;
    }
    if (values)
        *values = pl.values;
    else
        free(pl.values);
    *recs = pl.recs;
    return DS_OK;
}

/* ---- the summary ------------------------------------------------------------ */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Percentile P of sorted V[0..N) by linear interpolation between order
 * statistics (Hyndman and Fan's definition 7, R's and NumPy's default):
 * h = (n - 1) p, x = v[floor h] + (h - floor h) (v[floor h + 1] - v[floor h]). */
static double percentile(const double *v, size_t n, double p)
{
    double h = (double)(n - 1) * p;
    size_t lo = (size_t)floor(h);
    if (lo + 1 >= n)
        return v[n - 1];
    return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

static void stat_of(double *v, size_t n, mc_stat *s)
{
    s->n = n;
    if (n == 0) {
        s->min = s->p01 = s->median = s->mean = s->p99 = s->max = NAN;
        return;
    }
    qsort(v, n, sizeof *v, cmp_double);
    /* the mean about the middle value, so that a sum of large values cannot
       overflow (equal values give themselves exactly) */
    double mid = v[n / 2], sum = 0.0;
    for (size_t k = 0; k < n; k++)
        sum += v[k] - mid;
    s->min = v[0];
    s->max = v[n - 1];
    s->p01 = percentile(v, n, 0.01);
    s->median = percentile(v, n, 0.5);
    s->p99 = percentile(v, n, 0.99);
    s->mean = mid + sum / (double)n;
}

ds_status mc_summarize(const mc_record *recs, size_t n, uint64_t seed, const mc_reqs *reqs,
                       mc_summary *s, diag *e)
{
    double *v = malloc((n ? n : 1) * sizeof *v);
    size_t m, deployed = 0, passed = 0, fails[RUN_REQ_MAX] = { 0 };
    if (!v)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    memset(s, 0, sizeof *s);
    s->samples = n;
    s->seed = seed;
    for (size_t i = 0; i < n; i++) {
        deployed += recs[i].deployed != 0;
        passed += recs[i].pass != 0;
        for (size_t k = 0; k < reqs->n; k++)
            fails[k] += (recs[i].fails >> k) & 1u;
    }
#define COLLECT(field) \
    do { \
        m = 0; \
        for (size_t i = 0; i < n; i++) \
            if (!isnan(recs[i].field)) \
                v[m++] = recs[i].field; \
        stat_of(v, m, &s->field); \
    } while (0)
    COLLECT(deploy_time_s);
    COLLECT(latch_speed_deg_s);
    COLLECT(latch_kinetic_energy_j);
    COLLECT(peak_current_a);
    COLLECT(latch_peak_torque_nm);
    COLLECT(gear_peak_torque_nm);
#undef COLLECT
    free(v);
    s->deployed_fraction = n ? (double)deployed / (double)n : NAN;
    s->nreq = reqs->n;
    s->yield = reqs->n && n ? (double)passed / (double)n : NAN;
    s->most_failed = -1;
    for (size_t k = 0; k < reqs->n; k++) {
        s->fail_fraction[k] = n ? (double)fails[k] / (double)n : NAN;
        if (fails[k] > 0 && (s->most_failed < 0 || fails[k] > fails[s->most_failed]))
            s->most_failed = (int)k;
    }
    return DS_OK;
}

