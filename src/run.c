/* SPDX-License-Identifier: MIT */
/* run: one judged run of a design (see include/run.h). */
#include "run.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cpus.h"

/* ---- quantities ------------------------------------------------------------ */

static const struct {
    const char *name;
    units_dim dim;
    const char *unit;     /* display unit                         */
    double factor;        /* SI per display unit                  */
} QUANT[RUN_Q_COUNT] = {
    [RUN_Q_DEPLOY_TIME] = { "deploy_time", DIM_TIME, "s", 1.0 },
    [RUN_Q_LATCH_SPEED] = { "latch_speed", DIM_SPEED, "deg/s", UNITS_DEG },
    [RUN_Q_LATCH_ENERGY] = { "latch_energy", DIM_ENERGY, "mJ", 1e-3 },
    [RUN_Q_PEAK_CURRENT] = { "peak_current", DIM_CURRENT, "A", 1.0 },
    [RUN_Q_PEAK_SPEED] = { "peak_speed", DIM_SPEED, "deg/s", UNITS_DEG },
    [RUN_Q_MOTOR_MARGIN] = { "motorisation_margin", DIM_NONE, "", 1.0 },
    [RUN_Q_LATCH_TORQUE] = { "latch_torque", DIM_TORQUE, "N m", 1.0 },
    [RUN_Q_GEAR_TORQUE] = { "gear_torque", DIM_TORQUE, "N m", 1.0 },
    [RUN_Q_LATCH_REBOUND] = { "latch_rebound", DIM_ANGLE, "deg", UNITS_DEG },
};

const char *run_quantity_name(run_quantity q)
{
    return q < RUN_Q_COUNT ? QUANT[q].name : "?";
}

int run_quantity_parse(const char *name, run_quantity *q)
{
    for (int i = 0; i < RUN_Q_COUNT; i++)
        if (strcmp(name, QUANT[i].name) == 0) {
            *q = (run_quantity)i;
            return 0;
        }
    return -1;
}

units_dim run_quantity_dim(run_quantity q)
{
    return q < RUN_Q_COUNT ? QUANT[q].dim : DIM_NONE;
}

const char *run_quantity_unit(run_quantity q, double *si_per_unit)
{
    if (si_per_unit)
        *si_per_unit = q < RUN_Q_COUNT ? QUANT[q].factor : 1.0;
    return q < RUN_Q_COUNT ? QUANT[q].unit : "";
}

int run_latch_reached(const model_result *r)
{
    return r->latch_compliant && (r->latch_peak_torque > 0 || r->latch_impacts > 0);
}

double run_quantity_value(const model_result *r, const margin_report *m, run_quantity q)
{
    switch (q) {
    case RUN_Q_DEPLOY_TIME: return r->deployed ? r->deploy_time : NAN;
    case RUN_Q_LATCH_SPEED: return r->deployed ? r->latch_speed : NAN;
    case RUN_Q_LATCH_ENERGY: return r->deployed ? r->latch_ke : NAN;
    case RUN_Q_PEAK_CURRENT: return r->peak_current;
    case RUN_Q_PEAK_SPEED: return r->peak_speed;
    case RUN_Q_MOTOR_MARGIN:
        return m && m->valid ? fmin(m->ecss.min, m->nasa.min) : NAN;
    /* the lock-up: only a compliant latch has it (a rigid one: NaN) */
    case RUN_Q_LATCH_TORQUE: return r->latch_compliant && r->deployed ? r->latch_peak_torque : NAN;
    case RUN_Q_GEAR_TORQUE: return r->latch_compliant ? r->gear_peak_torque : NAN;
    case RUN_Q_LATCH_REBOUND: return r->latch_compliant && r->deployed ? r->latch_rebound : NAN;
    default: return NAN;
    }
}

/* ---- requirements --------------------------------------------------------- */

/* Each requirement key, what it bounds and from which side.  Time and speed
 * requirements (and the latch energy) fail when the panel does not latch. */
static const struct {
    settings_id key;
    run_quantity q;
    int is_min;
    int needs_latch;
} REQS[] = {
    { S_REQ_TIME_MIN, RUN_Q_DEPLOY_TIME, 1, 1 },
    { S_REQ_TIME_MAX, RUN_Q_DEPLOY_TIME, 0, 1 },
    { S_REQ_LATCH_SPEED, RUN_Q_LATCH_SPEED, 0, 1 },
    { S_REQ_LATCH_ENERGY, RUN_Q_LATCH_ENERGY, 0, 1 },
    { S_REQ_PEAK_CURRENT, RUN_Q_PEAK_CURRENT, 0, 0 },
    { S_REQ_PEAK_SPEED, RUN_Q_PEAK_SPEED, 0, 1 },
    { S_REQ_MOTOR_MARGIN, RUN_Q_MOTOR_MARGIN, 1, 0 },
    /* the capture side and the lock-up's shock (issue 18) */
    { S_REQ_LATCH_SPEED_MIN, RUN_Q_LATCH_SPEED, 1, 1 },
    { S_REQ_LATCH_ENERGY_MIN, RUN_Q_LATCH_ENERGY, 1, 1 },
    { S_REQ_LATCH_TORQUE, RUN_Q_LATCH_TORQUE, 0, 1 },
    { S_REQ_GEAR_TORQUE, RUN_Q_GEAR_TORQUE, 0, 0 },
    { S_REQ_LATCH_REBOUND, RUN_Q_LATCH_REBOUND, 0, 1 },
};
#define NREQS (sizeof REQS / sizeof REQS[0])

size_t run_requirements_count(const design *d)
{
    size_t n = 0;
    for (size_t k = 0; k < NREQS; k++)
        n += isfinite(d->num[REQS[k].key]) != 0;
    return n;
}

void run_requirements_list(const design *d, run_reqs *out)
{
    model_result none;
    memset(&none, 0, sizeof none);
    run_requirements_eval(d, &none, NULL, out);
}

int run_requirement_rank(settings_id key)
{
    for (size_t k = 0; k < NREQS; k++)
        if (REQS[k].key == key)
            return (int)k;
    return -1;
}

run_quantity run_requirement_quantity(settings_id key)
{
    int k = run_requirement_rank(key);
    return k < 0 ? RUN_Q_COUNT : REQS[k].q;
}

void run_requirements_eval(const design *d, const model_result *r, const margin_report *m, run_reqs *out)
{
    out->n = 0;
    out->all_pass = 1;
    out->min_margin = HUGE_VAL;
    for (size_t k = 0; k < NREQS && out->n < RUN_REQ_MAX; k++) {
        double limit = d->num[REQS[k].key];
        if (!isfinite(limit))
            continue;
        run_req *q = &out->r[out->n++];
        q->name = settings_table[REQS[k].key].name;
        q->key = REQS[k].key;
        q->q = REQS[k].q;
        q->is_min = REQS[k].is_min;
        q->limit = limit;
        q->value = run_quantity_value(r, m, REQS[k].q);
        /* (a motorisation margin is +inf when nothing resists: a pass) */
        if (isnan(q->value) || (REQS[k].needs_latch && !r->deployed)) {
            q->margin = q->margin_rel = NAN;
            q->pass = 0;
        } else {
            q->margin = q->is_min ? q->value - limit : limit - q->value;
            q->margin_rel = limit != 0.0 ? q->margin / fabs(limit) : q->margin;
            q->pass = q->margin >= 0.0;
        }
        if (!q->pass)
            out->all_pass = 0;
        /* no margin (no latch) is a failure; an infinite one a pass */
        double rel = isnan(q->margin_rel) ? -1.0 : q->margin_rel;
        if (rel < out->min_margin)
            out->min_margin = rel;
    }
}

/* ---- one judged run ---------------------------------------------------------- */

ds_status run_design_at_margins(const design *d, double r_ext, model_kind kind, double dt, model_sample_fn sample,
                                void *user, const margin_report *margins, run_result *out, diag *e)
{
    model_params p;
    ground_terms g;
    margin_report own;
    /* the design's ground terms once, for its parameters and (when the
     * caller has no margins: a design it has just changed) its margins */
    ds_status st = ground_terms_from_design(d, &g, e);
    if (st != DS_OK)
        return st;
    if ((st = model_params_from_design_ground(d, &g, r_ext, kind, &p, e)) != DS_OK)
        return st;
    if ((st = model_run(&p, &out->model, dt, sample, user, e)) != DS_OK)
        return st;
    if (!margins) {
        margin_from_design_ground(d, &g, &own);
        margins = &own;
    }
    run_judge(d, margins, out);
    return DS_OK;
}

void run_judge(const design *d, const margin_report *margins, run_result *out)
{
    if (margins)
        out->margins = *margins;
    else
        margin_from_design(d, &out->margins);
    run_requirements_eval(d, &out->model, &out->margins, &out->reqs);
    out->warned = run_warning_codes(&out->model);
}

ds_status run_design_at(const design *d, double r_ext, model_kind kind, double dt,
                        model_sample_fn sample, void *user, run_result *out, diag *e)
{
    return run_design_at_margins(d, r_ext, kind, dt, sample, user, NULL, out, e);
}

ds_status run_design(const design *d, run_result *out, diag *e)
{
    return run_design_at(d, design_get(d, S_CIRCUIT_REXT), MODEL_AUTO, 0.0, NULL, NULL, out, e);
}

/* ---- warnings and notes ------------------------------------------------------- */

/* The bit of run warning CODE in run_warning_codes. */
#define RUN_WBIT(code) (1u << ((code) - DIAG_W_RUN_FIRST))

unsigned run_warning_codes(const model_result *r)
{
    unsigned bits = 0;
    if (r->fell_back)
        bits |= RUN_WBIT(DIAG_W_RUN_FELL_BACK);
    if (fabs(r->energy_imbalance) > 1e-2)
        bits |= RUN_WBIT(DIAG_W_RUN_ENERGY);
    if (r->latch_compliant) {
        if (isfinite(r->gear_peak_T) && r->gear_peak_torque > r->gear_peak_T)
            bits |= RUN_WBIT(DIAG_W_RUN_GEAR_PEAK);
        else if (isfinite(r->gear_rated_T) && r->gear_peak_torque > r->gear_rated_T)
            bits |= RUN_WBIT(DIAG_W_RUN_GEAR_RATED);
    }
    if (r->outcome != OUTCOME_LATCHED)
        bits |= RUN_WBIT(DIAG_W_RUN_NO_LATCH);
    return bits;
}

const char *run_warning_what(diag_warning_code code)
{
    switch (code) {
    case DIAG_W_RUN_FELL_BACK:
        return "the solver could not finish the full model; the reduced model's result (simulation.model = auto)";
    case DIAG_W_RUN_ENERGY: return "the energy balance is off by more than 1% of the spring energy (k_e and k_t "
                                   "disagree in SI)";
    case DIAG_W_RUN_GEAR_PEAK: return "the torque through the gearhead is above its peak rating gearbox.peak_torque";
    case DIAG_W_RUN_GEAR_RATED: return "the torque through the gearhead is above its rated torque "
                                       "gearbox.rated_torque";
    case DIAG_W_RUN_NO_LATCH: return "the panel does not latch";
    default: return "?";
    }
}

void run_warnings(const model_result *r, diag_warnings *w)
{
    unsigned bits = run_warning_codes(r);
    if (bits & RUN_WBIT(DIAG_W_RUN_FELL_BACK))
        diag_warn_about(w, DIAG_W_RUN_FELL_BACK, DIAG_KEYS(S_SIM_MODEL),
                        "R_ext %g ohm: the solver could not finish the full model; this is the "
                        "reduced model's result (simulation.model = auto)", r->r_ext);
    if (bits & RUN_WBIT(DIAG_W_RUN_ENERGY))
        diag_warn_about(w, DIAG_W_RUN_ENERGY, DIAG_KEYS(S_MOTOR_KE, S_MOTOR_KT),
                        "R_ext %g ohm: the energy balance is off by %.3g%% of the spring energy "
                        "(k_e and k_t disagree in SI)", r->r_ext, 100.0 * r->energy_imbalance);
    /* the gearhead's cited ratings (gearbox.rated_torque, peak_torque) */
    if (bits & RUN_WBIT(DIAG_W_RUN_GEAR_PEAK))
        diag_warn_about(w, DIAG_W_RUN_GEAR_PEAK, DIAG_KEYS(S_GEAR_PEAK_T),
                        "R_ext %g ohm: the torque through the gearhead reaches %.4g N m, above its peak "
                        "rating gearbox.peak_torque = %.4g N m", r->r_ext, r->gear_peak_torque, r->gear_peak_T);
    if (bits & RUN_WBIT(DIAG_W_RUN_GEAR_RATED))
        diag_warn_about(w, DIAG_W_RUN_GEAR_RATED, DIAG_KEYS(S_GEAR_RATED_T),
                        "R_ext %g ohm: the torque through the gearhead reaches %.4g N m, above its rated "
                        "torque gearbox.rated_torque = %.4g N m", r->r_ext, r->gear_peak_torque, r->gear_rated_T);
    if (bits & RUN_WBIT(DIAG_W_RUN_NO_LATCH)) {
        char what[200];
        model_outcome_describe(r, what, sizeof what);
        diag_warn_about(w, DIAG_W_RUN_NO_LATCH, NULL, "R_ext %g ohm: the panel does not latch: %s", r->r_ext, what);
    }
}

void run_design_notes(const design *d, diag_warnings *warnings, diag_warnings *notes)
{
    if (warnings) {
        design_physics_warnings(d, warnings);
        margin_design_warnings(d, warnings);
    }
    if (notes) {
        design_notes(d, notes);
        margin_design_notes(d, notes);
    }
}

/* ---- what a design says of itself, once per design ---------------------- */

void run_design_info_make(const design *d, const margin_report *margins, run_design_info *info)
{
    if (margins)
        info->margins = *margins;
    else
        margin_from_design(d, &info->margins);
    info->warnings.n = info->warnings.dropped = 0;
    info->notes.n = info->notes.dropped = 0;
    run_design_notes(d, &info->warnings, &info->notes);
}

void run_result_texts(const run_design_info *info, const run_result *rr, diag_warnings *design_w,
                      diag_warnings *run_w, diag_warnings *notes)
{
    if (info && design_w)
        diag_warn_append(design_w, &info->warnings, NULL);
    if (info && notes)
        diag_warn_append(notes, &info->notes, NULL);
    if (rr && run_w && rr->warned)
        run_warnings(&rr->model, run_w);
}

/* ---- the warnings and notes of many rows ---------------------------------- */

void run_texts_add(run_texts *acc, const diag_warnings *w, const char *ctx)
{
    acc->rows++;
    for (size_t k = 0; k < w->n; k++) {
        size_t j = 0;
        while (j < acc->n && strcmp(acc->t[j].msg, w->msg[k]) != 0)
            j++;
        /* a text a row has twice counts once */
        if (j < acc->n) {
            if (acc->t[j].rows < acc->rows)
                acc->t[j].rows++;
            continue;
        }
        if (acc->n == RUN_TEXTS_MAX) {
            acc->dropped++;
            continue;
        }
        run_text *t = &acc->t[acc->n++];
        snprintf(t->msg, sizeof t->msg, "%s", w->msg[k]);
        t->code = w->code[k];
        size_t nk = w->nkeys[k] < DIAG_WARN_KEYS ? w->nkeys[k] : DIAG_WARN_KEYS;
        memcpy(t->keys, w->keys[k], nk * sizeof t->keys[0]);
        t->keys[nk] = -1;
        snprintf(t->ctx, sizeof t->ctx, "%s", ctx ? ctx : "");
        t->rows = 1;
    }
}

void run_texts_list(const run_texts *acc, diag_warnings *out)
{
    for (size_t j = 0; j < acc->n; j++) {
        const run_text *t = &acc->t[j];
        if (t->rows == acc->rows || !t->ctx[0])
            diag_warn_about(out, t->code, t->keys, "%s", t->msg);
        else if (t->rows == 1)
            diag_warn_about(out, t->code, t->keys, "%s: %s", t->ctx, t->msg);
        else
            diag_warn_about(out, t->code, t->keys, "%s (and %zu more row%s): %s", t->ctx, t->rows - 1,
                            t->rows == 2 ? "" : "s", t->msg);
    }
    out->dropped += acc->dropped;
}

/* ---- the family with traces (the screen's rerun) ------------------------- */

void run_trace_free(run_trace *tr)
{
    free(tr->t);
    free(tr->theta);
    free(tr->omega);
    free(tr->current);
    memset(tr, 0, sizeof *tr);
}

/* Append a sample; at RUN_TRACE_MAX keep every other one and ask for a
 * grid twice as coarse, so that memory and time stay bounded however long
 * the run (the final sample is always appended). */
static int trace_push(double t, double th, double w, double i, void *user)
{
    run_trace *tr = user;
    int coarser = 0;
    if (t == 0.0)
        tr->n = 0; /* a run (or "auto"'s rerun, model_run) starts */
    if (tr->n == RUN_TRACE_MAX) {
        size_t k = 0;
        for (size_t j = 0; j < tr->n; j += 2, k++) {
            tr->t[k] = tr->t[j];
            tr->theta[k] = tr->theta[j];
            tr->omega[k] = tr->omega[j];
            tr->current[k] = tr->current[j];
        }
        tr->n = k;
        coarser = 1;
    }
    if (tr->n == tr->cap) {
        size_t cap = tr->cap ? 2 * tr->cap : 1024;
        if (cap > RUN_TRACE_MAX + 1)
            cap = RUN_TRACE_MAX + 1;
        double *a = realloc(tr->t, cap * sizeof *a);
        if (!a) return 1;
        tr->t = a;
        if (!(a = realloc(tr->theta, cap * sizeof *a))) return 1;
        tr->theta = a;
        if (!(a = realloc(tr->omega, cap * sizeof *a))) return 1;
        tr->omega = a;
        if (!(a = realloc(tr->current, cap * sizeof *a))) return 1;
        tr->current = a;
        tr->cap = cap;
    }
    tr->t[tr->n] = t;
    tr->theta[tr->n] = th;
    tr->omega[tr->n] = w;
    tr->current[tr->n] = i;
    tr->n++;
    return coarser ? MODEL_SAMPLE_COARSER : 0;
}

/* The family on threads: the parameters of every case first, in order (a
 * case that cannot run is the error it was before any run), then the runs,
 * each worker taking the next case not taken (the calling thread one of
 * them), each with the caller's stop hook.  A run the hook stops, or out of
 * memory, stops the taking; then every case after the first such one (in
 * case order) reads "not run", whatever a worker did there, as the one-
 * thread loop left them. */
#define FAMILY_THREADS_MAX 4

typedef struct family_job {
    const design *d;
    run_case *cases;
    const model_params *p;        /* each case's                            */
    diag *ce;                     /* each case's message                    */
    size_t n;
    double dt;
    const margin_report *margins; /* the design's, computed once            */
    pthread_mutex_t lock;
    size_t next;                  /* the next case to take (lock)           */
    int stop;                     /* a run stopped or out of memory (lock)  */
    model_stop hook;              /* the calling thread's                   */
} family_job;

static void *family_worker(void *arg)
{
    family_job *f = arg;
    model_stop_set(f->hook);
    for (;;) {
        pthread_mutex_lock(&f->lock);
        size_t k = f->stop ? f->n : f->next++;
        pthread_mutex_unlock(&f->lock);
        if (k >= f->n)
            break;
        run_case *c = &f->cases[k];
        c->trace.n = 0;
        c->error[0] = '\0';
        f->ce[k].msg[0] = '\0';
        c->warnings.n = c->warnings.dropped = 0;
        c->run.reqs.n = 0;
        c->run.warned = 0;
        c->status = model_run(&f->p[k], &c->run.model, f->dt, trace_push, &c->trace, &f->ce[k]);
        c->run.margins = *f->margins;
        if (c->status == DS_OK) {
            run_judge(f->d, f->margins, &c->run);
            run_result_texts(NULL, &c->run, NULL, &c->warnings, NULL);
        }
        if (c->status == DS_ERR_NOMEM || c->status == DS_ERR_INTERRUPTED) {
            pthread_mutex_lock(&f->lock);
            f->stop = 1;
            pthread_mutex_unlock(&f->lock);
        }
        if (c->status != DS_OK)
            snprintf(c->error, sizeof c->error, "%.255s", f->ce[k].msg);
    }
    return NULL;
}

ds_status run_family(const design *d, const model_params *base, run_case *cases, size_t n, double dt, diag *e)
{
    model_params *p = malloc((n ? n : 1) * sizeof *p);
    diag *ce = calloc(n ? n : 1, sizeof *ce);
    pthread_t th[FAMILY_THREADS_MAX];
    unsigned nth = 0, want = n < 2 ? 1u : cpus_threads(n < FAMILY_THREADS_MAX ? (unsigned)n : FAMILY_THREADS_MAX);
    ds_status st = DS_OK, pst = DS_OK;
    diag pe = { "" };
    family_job f;
    margin_report margins;
    if (!p || !ce) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    /* the design is read once (BASE, or for the first case): the cases
     * only change R_ext (model_params_at_rext: the same bits as from the
     * design) */
    for (size_t k = 0; k < n; k++)
        if ((pst = base ? model_params_at_rext(base, cases[k].r_ext, &p[k], &pe)
                   : k == 0 ? model_params_from_design(d, cases[k].r_ext, MODEL_AUTO, &p[k], &pe)
                            : model_params_at_rext(&p[0], cases[k].r_ext, &p[k], &pe)) != DS_OK) {
            /* the cases before it run, as the one-thread loop ran them */
            n = k;
            break;
        }
    margin_from_design(d, &margins);
    memset(&f, 0, sizeof f);
    f.d = d;
    f.margins = &margins;
    f.cases = cases;
    f.p = p;
    f.ce = ce;
    f.n = n;
    f.dt = dt;
    f.hook = model_stop_get();
    pthread_mutex_init(&f.lock, NULL);
    for (; nth + 1 < want; nth++)
        if (pthread_create(&th[nth], NULL, family_worker, &f) != 0)
            break;
    family_worker(&f); /* this thread too */
    for (unsigned t = 0; t < nth; t++)
        pthread_join(th[t], NULL);
    pthread_mutex_destroy(&f.lock);
    model_stop_set(f.hook);
    for (size_t k = 0; k < n && st == DS_OK; k++) {
        run_case *c = &cases[k];
        if (c->status != DS_ERR_NOMEM && c->status != DS_ERR_INTERRUPTED)
            continue;
        for (size_t j = k + 1; j < n; j++) {
            cases[j].status = c->status;
            cases[j].trace.n = 0;
            snprintf(cases[j].error, sizeof cases[j].error, "not run: %.240s", ce[k].msg);
        }
        st = diag_fail(e, c->status, "%s", ce[k].msg);
    }
    if (st == DS_OK && pst != DS_OK) {
        st = pst;
        if (e)
            *e = pe;
    }
cleanup:
    free(p);
    free(ce);
    return st;
}
