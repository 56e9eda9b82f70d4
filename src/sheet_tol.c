/* SPDX-License-Identifier: MIT */
/* sheet_tol: the screen's worst case / Monte Carlo table, without drawing
 * (see include/sheet_tol.h): the same study functions batch mode calls
 * (tolerance.h, montecarlo.h). */
#include "sheet_tol.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cpus.h"
#include "study.h"
#include "units.h"

/* V as the sheet shows numbers: 5 significant digits, compact exponent
 * (sheet_format_number's SHEET_DIGITS; sheet.h includes this header). */
static void num(double v, char *buf, size_t len)
{
    if (!isfinite(v)) {
        snprintf(buf, len, "-");
        return;
    }
    snprintf(buf, len, "%.5g", v + 0.0);
    units_compact_exponent(buf);
}

/* The Monte Carlo in small slices over a few threads, so that a stop keeps
 * the samples done: sample i is drawn from (seed, i) alone, so the first k
 * samples are exactly a Monte Carlo of k samples.  A worker asks PROGRESS
 * after each slice it adds, under the lock (one caller at a time, DONE never
 * decreasing): a stop is seen before any further slice is claimed, whatever
 * the machine's load.  No sample is claimed MC_AHEAD or more past the first
 * not done (a worker waits), so a stop asked at DONE keeps fewer than DONE +
 * MC_AHEAD + 32 samples, however the threads are scheduled. */
#define MC_AHEAD 256
typedef struct mc_pool {
    const design *d;
    mc_record *recs;
    unsigned char *ready;       /* per sample: its record is in recs      */
    pthread_mutex_t lock;
    pthread_cond_t moved;       /* prefix advanced, or stop set           */
    size_t next, prefix, n;     /* next to claim; first not ready; total */
    int stop;                   /* asked to stop, or a sample failed      */
    mc_progress_fn progress;    /* NULL, or asked after each slice        */
    void *user;
    ds_status st;
    diag e;
    mc_reqs reqs;
    model_stop hook;            /* the starting thread's stop hook        */
} mc_pool;

static double mono_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void *mc_slices(void *arg)
{
    mc_pool *p = arg;
    model_stop_set(p->hook);
    size_t c = 1; /* samples per slice: doubled while a slice is quick */
    for (;;) {
        pthread_mutex_lock(&p->lock);
        while (!p->stop && p->next < p->n && p->next >= p->prefix + MC_AHEAD)
            pthread_cond_wait(&p->moved, &p->lock);
        if (p->stop || p->next >= p->n) {
            pthread_mutex_unlock(&p->lock);
            break;
        }
        size_t a = p->next, b = a + c < p->n ? a + c : p->n;
        p->next = b;
        pthread_mutex_unlock(&p->lock);
        double t0 = mono_ms();
        mc_opts o = { p->n, a, b, 1, 1, NULL, NULL, NULL };
        mc_record *r = NULL;
        mc_reqs q;
        diag e = { "" };
        ds_status st = mc_run(p->d, &o, &r, &q, &e);
        pthread_mutex_lock(&p->lock);
        if (st != DS_OK) {
            if (p->st == DS_OK) {
                p->st = st;
                p->e = e;
            }
            p->stop = 1;
        } else {
            memcpy(p->recs + a, r, (b - a) * sizeof *r);
            memset(p->ready + a, 1, b - a);
            while (p->prefix < p->n && p->ready[p->prefix])
                p->prefix++;
            p->reqs = q;
            if (p->progress && !p->stop && p->progress(p->prefix, p->n, p->user))
                p->stop = 1;
        }
        pthread_cond_broadcast(&p->moved);
        pthread_mutex_unlock(&p->lock);
        free(r);
        if (st != DS_OK)
            break;
        if (mono_ms() - t0 < 10.0 && c < 32)
            c *= 2;
    }
    return NULL;
}

ds_status sheet_tol_run(sheet_tol *t, const design *d, tol_progress_fn wc_progress,
                        mc_progress_fn progress, void *user, diag *e)
{
    ds_status st;
    pthread_t th[SHEET_TOL_THREADS_MAX];
    t->valid = 0;
    t->mc_done = 0;
    t->mc_total = SHEET_TOL_SAMPLES;
    if (d->ntol == 0)
        return diag_fail(e, DS_ERR_INPUT, "the design has no tolerances (tolerances = { spring = { stiffness "
                         "= \"10 %%\"; }; }; in the design file)");
    if ((st = tol_worst_case_ex(d, 0, d->ncases, wc_progress, user, &t->worst, e)) != DS_OK)
        return st;
    /* the worst case is done: it stays, whatever the samples do */
    t->valid = 1;
    memset(&t->reqs, 0, sizeof t->reqs);
    t->warnings.n = t->warnings.dropped = 0;
    static const mc_pool none;
    mc_pool p = none;
    p.d = d;
    p.n = SHEET_TOL_SAMPLES;
    p.st = DS_OK;
    p.recs = malloc(p.n * sizeof *p.recs);
    p.ready = calloc(p.n, 1);
    if (!p.recs || !p.ready) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    pthread_mutex_init(&p.lock, NULL);
    pthread_cond_init(&p.moved, NULL);
    p.progress = progress;
    p.user = user;
    p.hook = model_stop_get();
    if (progress && progress(0, p.n, user))
        p.stop = 1; /* stopped before the first sample */
    unsigned want = cpus_threads(SHEET_TOL_THREADS_MAX), nth = 0;
    for (; nth < want; nth++)
        if (pthread_create(&th[nth], NULL, mc_slices, &p) != 0)
            break;
    if (nth == 0)
        mc_slices(&p); /* no thread could start: run here */
    for (unsigned k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_cond_destroy(&p.moved);
    pthread_mutex_destroy(&p.lock);
    t->reqs = p.reqs;
    st = p.st;
    if (st != DS_OK)
        *e = p.e;
    if (p.prefix > 0) {
        /* the summary of the first samples done (a failed sample's error stays) */
        diag se = { "" };
        ds_status sst = mc_summarize(p.recs, p.prefix, 1, &t->reqs, &t->mc, &se);
        if (sst == DS_OK) {
            t->mc_done = p.prefix;
            mc_run_warnings(p.recs, p.prefix, &t->warnings);
        }
        else if (st == DS_OK) {
            st = sst;
            *e = se;
        }
    }
cleanup:
    free(p.recs);
    free(p.ready);
    return st;
}

/* The heading says the worst cases' verdict at a glance: --worst-case's. */
void sheet_tol_heading(const sheet_tol *t, char *buf, size_t len)
{
    int fails = 0, judged = 0;
    if (t->valid)
        tol_worst_verdict(NULL, &t->worst, &fails, &judged, NULL, 0);
    const char *h = "worst case, Monte Carlo (W)";
    if (!t->valid)
        snprintf(buf, len, "%s", h);
    else if (judged == 0)
        snprintf(buf, len, "%s: no requirements", h);
    else if (fails)
        snprintf(buf, len, "%s: %d of %d worst cases FAIL", h, fails, judged);
    else
        snprintf(buf, len, "%s: all %d worst cases pass", h, judged);
}

static void put(char *buf, size_t len, const char *text)
{
    if (buf)
        snprintf(buf, len, "%s", text);
}

static const char *const tol_labels[SHEET_TOL_ROW_COUNT] = {
    "longest deployment", "shortest deployment", "highest latch speed", "highest latch energy",
    "largest peak current", "MC samples", "MC deploy p01", "MC deploy p99", "MC deployed", "MC yield"
};
static const char *const tol_units[SHEET_TOL_ROW_COUNT] = { "s", "s", "deg/s", "mJ", "A", "", "s", "s", "%", "%" };

/* The goal row ID shows, or -1 for a Monte Carlo row. */
static int goal_of(int id)
{
    if (id >= 0 && id <= SHEET_TOL_ROW_CURRENT)
        return id;
    if (id > SHEET_TOL_ROW_GOAL(TOL_MAX_PEAK_CURRENT) && id < SHEET_TOL_ROW_ALL)
        return id - SHEET_TOL_ROW_COUNT;
    return -1;
}

/* Row ID's label ("lowest motorisation margin") and unit. */
static const char *row_label(int id, char *buf, size_t len)
{
    int g = goal_of(id);
    if (id >= 0 && id < SHEET_TOL_ROW_COUNT)
        return tol_labels[id];
    if (g < 0)
        return "";
    snprintf(buf, len, "%s", tol_goal_name((tol_goal)g));
    for (char *c = buf; *c; c++)
        if (*c == '_')
            *c = ' ';
    return buf;
}

static const char *row_unit(int id)
{
    int g = goal_of(id);
    if (id >= 0 && id < SHEET_TOL_ROW_COUNT)
        return tol_units[id];
    return g < 0 ? "" : run_quantity_unit(tol_goal_quantity((tol_goal)g), NULL);
}

static int mc_ready(const sheet_tol *t)
{
    return t->valid && t->mc_done > 0;
}

enum sheet_verdict sheet_tol_row_verdict(const sheet_tol *t, int id)
{
    if (!t->valid || (goal_of(id) < 0 && (id < 0 || id >= SHEET_TOL_ROW_COUNT)))
        return VERDICT_NONE;
    if (goal_of(id) >= 0) {
        const tol_worst_one *w = &t->worst.w[goal_of(id)];
        if (!w->found || w->run.reqs.n == 0)
            return VERDICT_NONE;
        if (w->run.reqs.all_pass)
            return VERDICT_PASS;
        /* a cross where the row's own quantity fails its limit; the run
           failing only others is said apart (its info line names them) */
        run_quantity q = tol_goal_quantity((tol_goal)goal_of(id));
        for (size_t k = 0; k < w->run.reqs.n; k++)
            if (!w->run.reqs.r[k].pass && w->run.reqs.r[k].q == q)
                return VERDICT_FAIL;
        return VERDICT_ELSEWHERE;
    }
    if (!mc_ready(t))
        return VERDICT_NONE;
    if (id == SHEET_TOL_ROW_MC_DEPLOYED)
        return t->mc.deployed_fraction >= 1.0 ? VERDICT_PASS : VERDICT_FAIL;
    if (id == SHEET_TOL_ROW_MC_YIELD && t->mc.nreq > 0)
        return t->mc.yield >= 1.0 ? VERDICT_PASS : VERDICT_FAIL;
    return VERDICT_NONE;
}

void sheet_tol_row_info(const sheet_tol *t, const design *d, int id, char *buf, size_t len)
{
    size_t n = 0;
    char lb[64];
    const char *label = row_label(id, lb, sizeof lb);
    buf[0] = '\0';
    if (goal_of(id) < 0 && (id < 0 || id >= SHEET_TOL_ROW_COUNT))
        return;
    if (!t->valid) {
        snprintf(buf, len, "%s: press W to run the worst case and a Monte Carlo of this design", label);
        return;
    }
    if (goal_of(id) >= 0) {
        const tol_worst_one *w = &t->worst.w[goal_of(id)];
        if (!w->found) {
            snprintf(buf, len, "%s: %s", label, w->searched ? "no run counts for it"
                                                            : "no requirement asks for it");
            return;
        }
        n = (size_t)snprintf(buf, len, "worst %s: case %s, corner of %zu tolerances;", label,
                             tol_case_name(d, w->case_index), t->worst.ntol);
        if (w->run.reqs.n == 0 && n < len)
            snprintf(buf + n, len - n, " no requirements set");
        for (size_t k = 0; k < w->run.reqs.n && n < len; k++) {
            const run_req *q = &w->run.reqs.r[k];
            double f;
            const char *u = study_key_unit(q->key, &f);
            char m[48];
            if (isfinite(q->margin))
                num(q->margin / f, m, sizeof m);
            else
                snprintf(m, sizeof m, "no latch");
            n += (size_t)snprintf(buf + n, len - n, "%s %s %s%s%s %s", k ? "," : "", q->name,
                                  isfinite(q->margin) && q->margin > 0 ? "+" : "", m,
                                  isfinite(q->margin) && u[0] ? " " : "", isfinite(q->margin) ? u : "");
            if (n < len)
                n += (size_t)snprintf(buf + n, len - n, " %s", q->pass ? "ok" : "FAIL");
        }
        return;
    }
    if (!mc_ready(t)) {
        snprintf(buf, len, "Monte Carlo stopped before its first samples: the worst-case rows above are complete; "
                 "W runs it again");
        return;
    }
    if (t->mc_done < t->mc_total)
        n = (size_t)snprintf(buf, len, "MC of the nominal case only, on the first %zu samples of %zu (stopped; "
                             "W runs all), seed %llu", t->mc_done, t->mc_total, (unsigned long long)t->mc.seed);
    else
        n = (size_t)snprintf(buf, len, "MC of the nominal case only, %llu samples, seed %llu",
                             (unsigned long long)t->mc.samples, (unsigned long long)t->mc.seed);
    if (id == SHEET_TOL_ROW_MC_YIELD || id == SHEET_TOL_ROW_MC_DEPLOYED) {
        for (size_t k = 0; k < t->mc.nreq && k < t->reqs.n && n < len; k++) {
            char f[32];
            num(100.0 * t->mc.fail_fraction[k], f, sizeof f);
            n += (size_t)snprintf(buf + n, len - n, "%s %s fails %s %%", k ? "," : ":", t->reqs.name[k], f);
        }
    }
}

void sheet_tol_row_text(const sheet_tol *t, const design *d, int id, char *label, size_t llen,
                        char *value, size_t vlen, char *unit, size_t ulen)
{
    char v[64] = "-", l[128], lb[64];
    snprintf(l, sizeof l, "%s", row_label(id, lb, sizeof lb));
    put(unit, ulen, row_unit(id));
    int current = t->valid;
    if (current && goal_of(id) > SHEET_TOL_ROW_CURRENT) {
        /* the other goals: the value of the goal's quantity */
        const tol_worst_one *w = &t->worst.w[goal_of(id)];
        run_quantity q = tol_goal_quantity((tol_goal)goal_of(id));
        double f, x = run_quantity_value(&w->run.model, &w->run.margins, q);
        run_quantity_unit(q, &f);
        if (w->found) {
            snprintf(l, sizeof l, "%s (%s)", lb, tol_case_name(d, w->case_index));
            if (isnan(x))
                snprintf(v, sizeof v, "%s", w->run.model.deployed ? "-" : "no latch");
            else
                num(x / f, v, sizeof v);
        }
    } else if (current && id >= 0 && id <= SHEET_TOL_ROW_CURRENT) {
        /* the case in the label: the value column is narrow */
        const tol_worst_one *w = &t->worst.w[id];
        const model_result *r = &w->run.model;
        double q = id == SHEET_TOL_ROW_LONGEST || id == SHEET_TOL_ROW_SHORTEST ? r->deploy_time
                 : id == SHEET_TOL_ROW_SPEED ? r->latch_speed / UNITS_DEG
                 : id == SHEET_TOL_ROW_ENERGY ? r->latch_ke * 1e3 : r->peak_current;
        if (w->found) {
            snprintf(l, sizeof l, "%s (%s)", tol_labels[id], tol_case_name(d, w->case_index));
            if (id == SHEET_TOL_ROW_LONGEST && !r->deployed)
                snprintf(v, sizeof v, "no latch");
            else
                num(q, v, sizeof v);
        }
    } else if (current && id == SHEET_TOL_ROW_MC_SAMPLES) {
        /* how many samples the rows below are of */
        snprintf(v, sizeof v, "%zu", t->mc_done);
        if (t->mc_done < t->mc_total)
            snprintf(l, sizeof l, "MC samples (stopped at %zu of %zu)", t->mc_done, t->mc_total);
    } else if (current && t->mc_done == 0) {
        snprintf(v, sizeof v, "stopped");
    } else if (current) {
        const mc_summary *m = &t->mc;
        switch (id) {
        case SHEET_TOL_ROW_MC_TIME:
            num(m->deploy_time_s.p01, v, sizeof v);
            break;
        case SHEET_TOL_ROW_MC_P99:
            num(m->deploy_time_s.p99, v, sizeof v);
            break;
        case SHEET_TOL_ROW_MC_DEPLOYED:
            num(100.0 * m->deployed_fraction, v, sizeof v);
            break;
        case SHEET_TOL_ROW_MC_YIELD:
            if (m->nreq > 0)
                num(100.0 * m->yield, v, sizeof v);
            if (m->nreq > 0 && m->most_failed >= 0)
                snprintf(l, sizeof l, "MC yield, nominal (%s fails most)", t->reqs.name[m->most_failed]);
            else if (m->nreq == 0)
                snprintf(l, sizeof l, "MC yield, nominal (no requirements)");
            else
                snprintf(l, sizeof l, "MC yield, nominal case");
            break;
        default:
            break;
        }
    }
    if (id == SHEET_TOL_ROW_MC_YIELD && !current)
        snprintf(l, sizeof l, "MC yield, nominal case");
    put(label, llen, l);
    put(value, vlen, v);
}
