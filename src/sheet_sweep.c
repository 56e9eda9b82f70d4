/* SPDX-License-Identifier: MIT */
/* sheet_sweep: the sweep view's data (see include/sheet_sweep.h): the
 * design's deployment time and latch speed against R_ext, the coarse scan
 * of the requirements' edge that sets the range, and when the data can be
 * reused. */
#include "sheet_sweep.h"

#include <math.h>
#include <string.h>

#include "run.h"
#include "study.h"

static int sweep_point(const study_point *pt, void *user)
{
    sheet_sweep *sw = user;
    size_t k = pt->index;
    if (k >= SHEET_SWEEP_POINTS)
        return 1;
    sw->r_ext[k] = pt->values[0];
    if (pt->status != DS_OK) {
        sw->deploy_time[k] = sw->latch_speed[k] = NAN;
        sw->pass[k] = 0;
        sw->failed++;
    } else {
        sw->deploy_time[k] = run_quantity_value(&pt->run->model, &pt->run->margins, RUN_Q_DEPLOY_TIME);
        sw->latch_speed[k] = run_quantity_value(&pt->run->model, &pt->run->margins, RUN_Q_LATCH_SPEED);
        sw->pass[k] = (unsigned char)pt->run->reqs.all_pass;
    }
    sw->n = k + 1;
    return 0;
}

typedef struct window_end {
    const double *xs;
    size_t n;
    long last;              /* the last scan point where all pass, or -1 */
} window_end;

static int last_feasible(const study_point *pt, void *user)
{
    window_end *w = user;
    if (pt->status == DS_OK && pt->run->reqs.all_pass)
        w->last = (long)pt->index;
    return 0;
}

/* The model the sweep view runs: the design's own, but the reduced one
 * (L -> 0) for a full model on DP45, whose stiffness would cost seconds per
 * 150 runs (on exact or rodas4 a full-model run costs microseconds). */
static model_kind sweep_model(const design *d, model_kind used)
{
    model_solver sv = (model_solver)design_choice(d, S_SIM_SOLVER);
    return used == MODEL_FULL && sv == SOLVER_DP45 ? MODEL_REDUCED : used;
}

/* The least of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times a power of ten that
 * is >= X (X > 0). */
static double round_up(double x)
{
    static const double m[] = { 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10 };
    if (!(x > 0) || !isfinite(x))
        return x;
    double p = pow(10.0, floor(log10(x)));
    for (size_t k = 0; k < sizeof m / sizeof m[0]; k++)
        if (m[k] * p >= x * (1 - 1e-12))
            return m[k] * p;
    return 10 * p;
}

int sheet_sweep_same_but_rext(const design *a, const design *b)
{
    for (int i = 0; i < S_COUNT; i++)
        if (i != S_CIRCUIT_REXT && memcmp(&a->num[i], &b->num[i], sizeof a->num[i]) != 0)
            return 0;
    return memcmp(a->text, b->text, sizeof a->text) == 0 && memcmp(a->given, b->given, sizeof a->given) == 0;
}

/* The end of the R_ext range the view needs for D at its present R_ext:
 * 0 to 4 x R_ext (at least 10 ohm); with a design window within 10 kohm
 * (SW's coarse scan found its edge), 0 to twice its far edge (and the
 * current design) instead. */
static double sweep_needed_hi(const sheet_sweep *sw, const design *d)
{
    double now = design_get(d, S_CIRCUIT_REXT);
    double hi = fmax(4.0 * now, 10.0);
    if (sw->nreq > 0 && isfinite(sw->scan_hi))
        hi = fmax(sw->scan_hi, 1.1 * now);
    return fmin(hi, settings_table[S_CIRCUIT_REXT].max);
}

/* Whether SW (the data of design *OF) serve D as they are: the same design
 * but for R_ext, every point computed, and the range they cover holds what
 * is needed and not more than twice that. */
int sheet_sweep_reusable(const sheet_sweep *sw, const design *of, const design *d, model_kind used)
{
    if (!sw->cached || !of || !sheet_sweep_same_but_rext(of, d))
        return 0;
    double hi = sweep_needed_hi(sw, d);
    return sw->n == SHEET_SWEEP_POINTS && !sw->failed && sw->to >= hi && sw->to <= 2.0 * hi &&
           sw->kind == sweep_model(d, used);
}


/* The progress of one computation: runs done of the total planned. */
typedef struct sweep_run {
    sheet_sweep *sw;
    window_end *we;              /* the coarse scan's, or NULL             */
    sheet_sweep_progress_fn progress;  /* NULL, or != 0: stop                    */
    void *user;
    size_t done, total;
    int stopped;
} sweep_run;

static int sweep_step(const study_point *pt, void *user)
{
    sweep_run *r = user;
    int stop = r->we ? last_feasible(pt, r->we) : sweep_point(pt, r->sw);
    r->done++;
    if (!stop && r->progress && r->progress(r->done, r->total, r->user))
        stop = r->stopped = 1;
    return stop;
}

ds_status sheet_sweep_compute(sheet_sweep *sw, design *of, const design *d, model_kind used,
                              sheet_sweep_progress_fn progress, void *user, diag *e)
{
    if (sheet_sweep_reusable(sw, of, d, used)) {
        sw->reuses++; /* the same points: the same runs */
        return DS_OK;
    }
    int same = sw->cached && sheet_sweep_same_but_rext(of, d);
    model_kind kind = sweep_model(d, used);
    sw->nreq = run_requirements_count(d);
    int scan = sw->nreq > 0 && !same;
    sweep_run run = { sw, NULL, progress, user, 0, (scan ? 40 : 0) + SHEET_SWEEP_POINTS, 0 };
    sw->stopped = 0;
    if (scan) {
        /* where the feasible values end: a coarse scan of 0 .. 10 kohm (40
           runs, no refinement: the view needs a range, not an edge) */
        study_search srch;
        study_search_default(d, S_CIRCUIT_REXT, &srch);
        srch.scan = 40;
        double xs[40];
        for (size_t k = 0; k < srch.scan; k++)
            xs[k] = study_search_point(&srch, k);
        study_range r = { .kind = STUDY_RANGE_LIST, .n = srch.scan, .from = xs[0], .to = xs[srch.scan - 1], .list = xs };
        study_axis ax = { S_CIRCUIT_REXT, &r };
        study_sweep_opts so = { 0.0, NULL, NULL, NULL, kind };
        window_end we = { xs, srch.scan, -1 };
        diag ce = { "" };
        run.we = &we;
        sw->scan_hi = NAN;
        ds_status sst = study_sweep(d, &ax, 1, &so, sweep_step, &run, &ce);
        if (sst == DS_ERR_INTERRUPTED)
            run.stopped = 1; /* a run stopped mid-way (the thread's stop hook) */
        else if (sst == DS_OK && we.last >= 0 && (size_t)we.last + 1 < srch.scan)
            sw->scan_hi = 2.0 * xs[we.last + 1];
        run.we = NULL;
    }
    /* a new range ends at a round number */
    double hi = fmin(round_up(sweep_needed_hi(sw, d)), settings_table[S_CIRCUIT_REXT].max);
    sw->n = 0;
    sw->failed = 0;
    sw->cached = 0;
    sw->kind = kind;
    sw->from = 0.0;
    sw->to = hi;
    ds_status st = DS_OK;
    if (!run.stopped) {
        study_range r = { .kind = STUDY_RANGE_STEP, .n = SHEET_SWEEP_POINTS, .from = 0.0, .to = hi,
                           .step = hi / (SHEET_SWEEP_POINTS - 1) };
        study_axis ax = { S_CIRCUIT_REXT, &r };
        study_sweep_opts so = { 0.0, NULL, NULL, NULL, kind };
        sw->scans++;
        st = study_sweep(d, &ax, 1, &so, sweep_step, &run, e);
        if (st == DS_ERR_INTERRUPTED)
            run.stopped = 1; /* a run stopped mid-way (the thread's stop hook) */
    }
    if (run.stopped) {
        /* stopped: the points done are kept, as the partial data of D */
        sw->stopped = 1;
        *of = *d;
        return DS_OK;
    }
    if (st == DS_OK) {
        *of = *d;
        sw->cached = 1;
    }
    return st;
}
