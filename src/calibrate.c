/* SPDX-License-Identifier: MIT */
/* calibrate: bounded least-squares fit of design keys to test data (see
 * include/calibrate.h for the residuals, the scaling and the statistics):
 * the model runs of an evaluation, the Jacobian by differences, the
 * projected Levenberg-Marquardt search, the bracketed starts of one key
 * and the verdict on data out of reach; the linear algebra and the
 * statistics at the fit are calib_stats's. */
#include "calibrate.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib_stats.h"
#include "model.h"
#include "study.h"
#include "units.h"

#define CALIB_RTOL 1e-10          /* solver tolerances of the fit's runs      */
#define CALIB_ATOL 1e-12
#define CALIB_FD_STEP 1e-4        /* central-difference step, relative        */
#define CALIB_FD_SHRINK 8.0       /* ... divided by this while a side fails   */
#define CALIB_FD_LEVELS 9         /* ... down to 1e-4 / 8^8 = 6e-12 relative   */
#define CALIB_BRACKET_MAX 8       /* scalar measurements bracketed by a scan  */
#define CALIB_MAX_ITER 100
#define CALIB_TRACE_STEPS 8192    /* samples of a trajectory run to t_max     */
#define CALIB_SCAN 13             /* log-spaced start values over the range   */
#define CALIB_MISS_SIGMA 3.0      /* at a bound: beyond 3 sigma is a miss     */
#define CALIB_MISS_REL 0.05       /* ... or beyond 5 % without a sigma        */

_Static_assert(CALIB_MAX_KEYS <= CALIB_STATS_MAX, "calib_stats works on at most CALIB_STATS_MAX keys");
_Static_assert(sizeof ((calib_result *)0)->why == sizeof ((calib_stats *)0)->why
               && sizeof ((calib_result *)0)->sigma_why == sizeof ((calib_stats *)0)->sigma_why,
               "calib_stats's messages are calib_result's");

const char *calib_quantity_name(calib_quantity q)
{
    switch (q) {
    case CALIB_DEPLOY_TIME: return "deploy_time";
    case CALIB_LATCH_SPEED: return "latch_speed";
    case CALIB_ANGLE: return "theta";
    }
    return "?";
}

void calib_result_free(calib_result *r)
{
    free(r->model);
    free(r->residual);
    r->model = r->residual = NULL;
}

/* ---- one evaluation: a model run per measured R_ext --------------------- */

typedef struct traj {
    double *t, *th, *w;
    size_t n, cap;
    double t_need;                /* store samples until one reaches this     */
    int failed;
} traj;

static int traj_push(double t, double th, double w, double i, void *user)
{
    (void)i;
    traj *tr = user;
    if (t == 0.0) {
        tr->n = 0; /* a run (or "auto"'s rerun, model_run) starts */
        tr->failed = 0;
    }
    if (tr->n > 0 && tr->t[tr->n - 1] >= tr->t_need)
        return MODEL_SAMPLE_COARSER; /* past the last measured time: thin out */
    if (tr->n == tr->cap) {
        size_t cap = tr->cap ? 2 * tr->cap : 1024;
        double *a;
        if (!(a = realloc(tr->t, cap * sizeof *a))) goto oom;
        tr->t = a;
        if (!(a = realloc(tr->th, cap * sizeof *a))) goto oom;
        tr->th = a;
        if (!(a = realloc(tr->w, cap * sizeof *a))) goto oom;
        tr->w = a;
        tr->cap = cap;
    }
    tr->t[tr->n] = t;
    tr->th[tr->n] = th;
    tr->w[tr->n] = w;
    tr->n++;
    return 0;
oom:
    tr->failed = 1;
    return 1;
}

/* theta(t) from the samples: the cubic Hermite interpolant of theta with
 * its derivative omega at both ends of the sample interval (error O(h^4)),
 * and after the run's end (latched, rests, timeout) the final angle. */
static double traj_theta(const traj *tr, double t)
{
    size_t n = tr->n;
    if (n == 0)
        return NAN;
    if (t >= tr->t[n - 1])
        return tr->th[n - 1];
    if (t <= tr->t[0])
        return tr->th[0];
    size_t lo = 0, hi = n - 1;     /* t[lo] <= t < t[hi] */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (tr->t[mid] <= t) lo = mid;
        else hi = mid;
    }
    double h = tr->t[hi] - tr->t[lo], s = (t - tr->t[lo]) / h;
    double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    return h00 * tr->th[lo] + h10 * h * tr->w[lo] + h01 * tr->th[hi] + h11 * h * tr->w[hi];
}

/* ---- the distinct R_ext values of a fit --------------------------------- */

int calib_rext_group(calib_rext_set *s, double r, size_t *g)
{
    size_t lo = 0, hi = s->n;     /* the first v[k] >= r */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (s->v[mid] < r) lo = mid + 1;
        else hi = mid;
    }
    if (lo < s->n && s->v[lo] == r) {
        *g = s->g[lo];
        return 0;
    }
    if (s->n == CALIB_MAX_REXT)
        return -1;
    memmove(s->v + lo + 1, s->v + lo, (s->n - lo) * sizeof *s->v);
    memmove(s->g + lo + 1, s->g + lo, (s->n - lo) * sizeof *s->g);
    s->v[lo] = r;
    *g = s->g[lo] = s->n++;
    return 0;
}

typedef struct fit {
    const calib_problem *pb;
    design *work;                 /* the design with the trial values         */
    double lo[CALIB_MAX_KEYS], hi[CALIB_MAX_KEYS], s[CALIB_MAX_KEYS];
    double *scale;                /* n_pts: residual scale                    */
    double rext[CALIB_MAX_REXT];  /* distinct R_ext values, in order of sight */
    double t_need[CALIB_MAX_REXT]; /* per R_ext: last trajectory time, or -1  */
    size_t *group;                /* n_pts: index into rext                   */
    size_t *order;                /* n_pts: the points, group by group        */
    size_t first[CALIB_MAX_REXT + 1]; /* group g: order[first[g] .. first[g+1]) */
    size_t n_groups;
    traj tr;
    size_t runs;
    double *mt, *wp, *wm, *wf;    /* n_pts each: the Jacobian's scratch       */
    unsigned no_deriv;            /* bit k: no derivative for key k at the fit */
    int cliff;                    /* a run near the fit did not latch         */
} fit;

static void set_keys(fit *f, const double *x)
{
    for (size_t k = 0; k < f->pb->n_keys; k++) {
        settings_id id = f->pb->keys[k];
        design_assign(f->work, id, x[k], "", "--calibrate");
    }
}

/* Model values of every point at key values X (SI); a quantity the run does
 * not produce (no latch) is NaN.  DS_ERR_SOLVER/NOMEM on failure. */
static ds_status evaluate(fit *f, const double *x, double *model, diag *e)
{
    set_keys(f, x);
    for (size_t g = 0; g < f->n_groups; g++) {
        model_params p;
        model_result r;
        ds_status st = model_params_from_design(f->work, f->rext[g], MODEL_AUTO, &p, e);
        if (st != DS_OK)
            return st;
        p.rtol = fmin(p.rtol, CALIB_RTOL);
        p.atol = fmin(p.atol, CALIB_ATOL);
        int sampled = f->t_need[g] >= 0;
        f->tr.n = 0;
        f->tr.failed = 0;
        f->tr.t_need = f->t_need[g];
        /* (samples only at t = 0: any grid will do) */
        double dt = sampled ? (f->t_need[g] > 0 ? f->t_need[g] / CALIB_TRACE_STEPS : 1e-3) : 0;
        st = model_run(&p, &r, dt, sampled ? traj_push : NULL, &f->tr, e);
        f->runs++;
        if (st != DS_OK)
            return st;
        for (size_t j = f->first[g]; j < f->first[g + 1]; j++) {
            size_t i = f->order[j];
            const calib_point *pt = &f->pb->pts[i];
            switch (pt->q) {
            case CALIB_DEPLOY_TIME: model[i] = r.deployed ? r.deploy_time : NAN; break;
            case CALIB_LATCH_SPEED: model[i] = r.deployed ? r.latch_speed : NAN; break;
            case CALIB_ANGLE: model[i] = traj_theta(&f->tr, pt->t); break;
            }
        }
    }
    return DS_OK;
}

/* Weighted residuals W and the cost; +inf when a model value is missing. */
static double cost_of(const fit *f, const double *model, double *w)
{
    double c = 0;
    for (size_t i = 0; i < f->pb->n_pts; i++) {
        w[i] = (model[i] - f->pb->pts[i].value) / f->scale[i];
        c += 0.5 * w[i] * w[i];
    }
    return isfinite(c) ? c : HUGE_VAL;
}

/* ---- the fit ------------------------------------------------------------- */

static double clampd(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

/* Residuals at X into W: 1 when every quantity exists there (the panel
 * latches in every run, the solver succeeds), 0 when not, -1 out of memory
 * (message in E). */
static int usable_at(fit *f, const double *x, double *w, diag *e)
{
    diag te = { "" };
    ds_status st = evaluate(f, x, f->mt, &te);
    if (st == DS_ERR_NOMEM) {
        diag_fail(e, st, "%s", te.msg);
        return -1;
    }
    return st == DS_OK && isfinite(cost_of(f, f->mt, w));
}

/* The Jacobian dW/du (m x p, row-major) at X, whose residuals W0 exist, in
 * the scaled variables.  Central differences with a step of 1e-4 of the
 * value (one-sided at a bound).  Next to a discontinuity -- the latching
 * cliff, where a slightly slower panel no longer latches -- a side whose
 * runs do not latch gives no derivative: the step is divided by 8 until
 * both sides latch, and then once more (the step is then at most 1/8 of
 * the distance to the cliff, where the central difference of a square-root
 * rise is within 0.5 %: the derivative of the smooth stretch the fit is
 * on), down to 6e-12 of the value.  If one side still fails, the
 * difference on the side that latches, at the smallest step.  A key
 * neither of whose sides latches at any step has no derivative: its column
 * is NaN and bit k of f->no_deriv is set.  f->cliff notes a side that did
 * not latch. */
static ds_status jacobian(fit *f, const double *x, const double *w0, double *J, diag *e)
{
    size_t m = f->pb->n_pts, p = f->pb->n_keys;
    f->no_deriv = 0;
    for (size_t k = 0; k < p; k++) {
        double xp[CALIB_MAX_KEYS], xm[CALIB_MAX_KEYS], h0;
        int done = 0, got = 0, shrunk = 0, have_one = 0;
        memcpy(xp, x, p * sizeof *x);
        memcpy(xm, x, p * sizeof *x);
        h0 = CALIB_FD_STEP * fmax(fabs(x[k]), f->s[k] * 1e-3);
        for (int lvl = 0; lvl < CALIB_FD_LEVELS && !done; lvl++) {
            double h = h0 / pow(CALIB_FD_SHRINK, lvl);
            xp[k] = fmin(x[k] + h, f->hi[k]);
            xm[k] = fmax(x[k] - h, f->lo[k]);
            int okp = 1, okm = 1;
            /* a side clipped to X by a bound is X itself */
            if (xp[k] > x[k])
                okp = usable_at(f, xp, f->wp, e);
            else
                memcpy(f->wp, w0, m * sizeof *w0);
            if (okp < 0)
                return DS_ERR_NOMEM;
            if (xm[k] < x[k])
                okm = usable_at(f, xm, f->wm, e);
            else
                memcpy(f->wm, w0, m * sizeof *w0);
            if (okm < 0)
                return DS_ERR_NOMEM;
            if (okp && okm && xp[k] > xm[k]) {
                double du = (xp[k] - xm[k]) / f->s[k];
                for (size_t i = 0; i < m; i++)
                    J[i * p + k] = (f->wp[i] - f->wm[i]) / du;
                done = !shrunk || got; /* next to a cliff: one level more */
                got = 1;
                continue;
            }
            f->cliff = 1;
            shrunk = 1;
            if (got)
                break; /* (the smaller step failed: the last column stands) */
            if (okp != okm) {
                /* the side that latches, kept in case no smaller step
                   latches on both */
                const double *ws = okp ? f->wp : f->wm;
                double d1 = ((okp ? xp[k] : xm[k]) - x[k]) / f->s[k];
                for (size_t i = 0; i < m; i++)
                    f->wf[i] = (ws[i] - w0[i]) / d1;
                have_one = 1;
            }
        }
        if (got)
            continue;
        if (have_one) {
            for (size_t i = 0; i < m; i++)
                J[i * p + k] = f->wf[i];
        } else {
            for (size_t i = 0; i < m; i++)
                J[i * p + k] = NAN;
            f->no_deriv |= 1u << k;
        }
    }
    return DS_OK;
}

static const char *key_name(settings_id id, char *buf, size_t len)
{
    snprintf(buf, len, "%s.%s", settings_table[id].group, settings_table[id].name);
    return buf;
}

/* The message for data the keys cannot reach: the measurement that misses
 * most, what the model gives at the best fit, and the keys at their bounds;
 * SCAN (or NULL): what the refined scan says.  STALLED: the fit stopped at
 * the iteration limit, so that nothing is shown out of reach -- a solver
 * failure (DS_ERR_SOLVER), not a verdict on the data. */
static size_t worst_point(const fit *f, const double *w);

static ds_status unreachable(const fit *f, const double *x, const double *model, const double *w,
                             const int *held, const char *scan, int stalled, diag *e)
{
    const calib_problem *pb = f->pb;
    size_t worst = worst_point(f, w);
    const calib_point *pt = &pb->pts[worst];
    char keys[256] = "", name[80];
    for (size_t k = 0; k < pb->n_keys; k++) {
        size_t n = strlen(keys);
        snprintf(keys + n, sizeof keys - n, "%s%s = %.6g%s", k ? ", " : "",
                 key_name(pb->keys[k], name, sizeof name), x[k],
                 held[k] ? (x[k] <= f->lo[k] ? " (its lower bound)" : " (its upper bound)") : "");
    }
    const char *unit = pt->q == CALIB_DEPLOY_TIME ? "s" : pt->q == CALIB_LATCH_SPEED ? "deg/s" : "deg";
    double k = pt->q == CALIB_DEPLOY_TIME ? 1.0 : 1.0 / UNITS_DEG;
    char got[64], at[48] = "";
    if (isfinite(model[worst]))
        snprintf(got, sizeof got, "%.6g %s", model[worst] * k, unit);
    else
        snprintf(got, sizeof got, "no latch");
    if (pt->q == CALIB_ANGLE)
        snprintf(at, sizeof at, " at t = %.6g s", pt->t);
    if (stalled)
        return diag_fail(e, DS_ERR_SOLVER,
                         "%s: %s = %.6g %s%s at R_ext %g ohm is not met, but the fit did not converge: "
                         "it stopped at the iteration limit (%d) at %s, which gives %s (%s)%s; the data may "
                         "still be reachable (the keys may trade off: start nearer, --set KEY=VALUE, to see "
                         "their correlation, or fit fewer keys)", pt->where,
                         calib_quantity_name(pt->q), pt->value * k, unit, at, pt->r_ext, CALIB_MAX_ITER, keys,
                         got, pt->sigma > 0 ? "more than 3 sigma off" : "more than 5 % off",
                         f->cliff ? "; it met the latching cliff, where the quantities change steeply" : "");
    /* with one key the refined scan backs the verdict; with more, the fit is
       a local one from the design's values, and the message says so */
    return diag_fail(e, DS_ERR_INPUT,
                     "%s: %s = %.6g %s%s at R_ext %g ohm cannot be reached within the keys' valid "
                     "ranges: the closest fit, %s, gives %s (%s)%s%.700s", pt->where, calib_quantity_name(pt->q),
                     pt->value * k, unit, at, pt->r_ext, keys, got,
                     pt->sigma > 0 ? "more than 3 sigma off" : "more than 5 % off; give its uncertainty, "
                     "e.g. deploy_time=10s+-0.2s, to judge by it", scan ? "; the refined scan of --solve "
                     "agrees: " : pb->n_keys > 1 ? "; with more than one key this is the closest fit the "
                     "least-squares search found from the design's values (a local search, not a scan of "
                     "every combination: start elsewhere with --set KEY=VALUE to check)" : "",
                     scan ? scan : "");
}

static ds_status setup(fit *f, const design *d, const calib_problem *pb, diag *e)
{
    size_t m = pb->n_pts;
    f->pb = pb;
    calib_rext_set rs = { .n = 0 };
    if (!(f->work = malloc(sizeof *f->work)) || !(f->scale = calloc(m, sizeof *f->scale))
        || !(f->group = calloc(m, sizeof *f->group)) || !(f->order = calloc(m, sizeof *f->order)))
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    *f->work = *d;
    double travel = fabs(design_get(d, S_DEPLOY_LATCH) - design_get(d, S_DEPLOY_START));
    for (size_t i = 0; i < m; i++) {
        const calib_point *pt = &pb->pts[i];
        size_t g;
        if (calib_rext_group(&rs, pt->r_ext, &g) != 0)
            return diag_fail(e, DS_ERR_INPUT, "%s: R_ext %g ohm: more than %d distinct R_ext values to fit "
                             "(the fit runs the model at each in every evaluation)", pt->where, pt->r_ext,
                             CALIB_MAX_REXT);
        if (g == f->n_groups) {
            f->rext[g] = pt->r_ext;
            f->t_need[g] = -1;
            f->n_groups++;
        }
        f->group[i] = g;
        if (pt->q == CALIB_ANGLE) {
            f->scale[i] = travel > 0 ? travel : 1.0;
            f->t_need[g] = fmax(f->t_need[g], pt->t);
        } else {
            f->scale[i] = pt->value != 0 ? fabs(pt->value) : 1.0;
        }
        if (pt->sigma > 0)
            f->scale[i] = pt->sigma;
    }
    /* the points group by group, each group's in their order (a counting
       sort): an evaluation visits each point once, not once a group */
    memset(f->first, 0, sizeof f->first);
    for (size_t i = 0; i < m; i++)
        f->first[f->group[i] + 1]++;
    for (size_t g = 0; g < f->n_groups; g++)
        f->first[g + 1] += f->first[g];
    size_t fill[CALIB_MAX_REXT];
    memcpy(fill, f->first, sizeof fill);
    for (size_t i = 0; i < m; i++)
        f->order[fill[f->group[i]]++] = i;
    for (size_t k = 0; k < pb->n_keys; k++) {
        const settings_info *s = &settings_table[pb->keys[k]];
        char name[80];
        if (s->type != SET_REAL)
            return diag_fail(e, DS_ERR_INPUT, "--calibrate: %s is not a number to fit",
                             key_name(pb->keys[k], name, sizeof name));
        f->lo[k] = s->min;
        f->hi[k] = s->max;
        if (s->flags & SETF_MIN_OPEN) /* (min, max]: stay just inside */
            f->lo[k] = s->min + 1e-12 * fmax(1.0, fabs(s->max - s->min));
    }
    return DS_OK;
}

/* A start value for key K when the design's is 0 or gives no usable cost:
 * the best of CALIB_SCAN log-spaced values over the key's range. */
static ds_status scan_start(fit *f, double *x, size_t k, double *model, double *w, diag *e)
{
    double lo = fmax(f->lo[k], f->hi[k] * 1e-12), hi = f->hi[k];
    double best = HUGE_VAL, bx = x[k];
    for (int j = 0; j < CALIB_SCAN; j++) {
        x[k] = lo * pow(hi / lo, (double)j / (CALIB_SCAN - 1));
        diag te = { "" };
        ds_status st = evaluate(f, x, model, &te);
        if (st == DS_ERR_NOMEM)
            return diag_fail(e, st, "%s", te.msg);
        double c = st == DS_OK ? cost_of(f, model, w) : HUGE_VAL;
        if (c < best) {
            best = c;
            bx = x[k];
        }
    }
    x[k] = bx;
    return DS_OK;
}

/* Projected Levenberg-Marquardt from X, whose MODEL, W and *COST are
 * current (and updated to the fit's):
 *   (J^T J + lambda diag(J^T J)) du = -J^T w  over the free keys.
 * A trial step whose runs do not latch (past the latching cliff) or fail is
 * halved along the same direction until they latch, so that the search
 * never steps over the cliff; one that latches but costs more raises
 * lambda.  *ITERS: the iterations; *CONVERGED: 0 at the iteration limit. */
static ds_status lm(fit *f, double *x, double *model, double *w, double *cost, double *J,
                    double *mt, double *wt, size_t *iters, int *converged_out, diag *e)
{
    size_t m = f->pb->n_pts, p = f->pb->n_keys;
    double xt[CALIB_MAX_KEYS], lambda = 1e-3;
    size_t it;
    ds_status st;
    for (it = 0; it < CALIB_MAX_ITER; it++) {
        if (f->pb->progress && f->pb->progress(f->runs, it, f->pb->progress_user))
            return diag_fail(e, DS_ERR_INTERRUPTED, "the fit stopped after %zu runs (%zu iterations from this "
                             "start)", f->runs, it);
        if ((st = jacobian(f, x, w, J, e)) != DS_OK)
            return st;
        double A[CALIB_MAX_KEYS * CALIB_MAX_KEYS], g[CALIB_MAX_KEYS];
        calib_stats_normal(m, p, J, w, A, g);
        /* the active set: at a bound with the descent direction outward;
           a key without a derivative here stays where it is */
        size_t fr[CALIB_MAX_KEYS], nf = 0;
        for (size_t k = 0; k < p; k++) {
            int held = (x[k] <= f->lo[k] && g[k] > 0) || (x[k] >= f->hi[k] && g[k] < 0);
            if (!held && !(f->no_deriv & (1u << k)))
                fr[nf++] = k;
        }
        if (nf == 0 || *cost == 0)
            break;
        int accepted = 0, converged = 0;
        double frac = 1.0;
        for (int tries = 0; tries < 80 && !accepted; tries++) {
            double Af[CALIB_MAX_KEYS * CALIB_MAX_KEYS], gf[CALIB_MAX_KEYS], du[CALIB_MAX_KEYS];
            for (size_t a = 0; a < nf; a++) {
                gf[a] = -g[fr[a]];
                for (size_t b = 0; b < nf; b++)
                    Af[a * nf + b] = A[fr[a] * p + fr[b]];
                double dg = A[fr[a] * p + fr[a]];
                Af[a * nf + a] += lambda * (dg > 0 ? dg : 1.0);
            }
            if (calib_stats_solve(nf, Af, gf, du) != 0) {
                lambda *= 10;
                continue;
            }
            double step = 0;
            memcpy(xt, x, p * sizeof *x);
            for (size_t a = 0; a < nf; a++) {
                size_t k = fr[a];
                xt[k] = clampd(x[k] + frac * du[a] * f->s[k], f->lo[k], f->hi[k]);
                step = fmax(step, fabs(xt[k] - x[k]) / fmax(fabs(x[k]), f->s[k] * 1e-3));
            }
            if (!(step >= 1e-13)) {
                converged = 1;
                break;
            }
            diag te = { "" };
            ds_status es = evaluate(f, xt, mt, &te);
            if (es == DS_ERR_NOMEM)
                return diag_fail(e, es, "%s", te.msg);
            double ct = es == DS_OK ? cost_of(f, mt, wt) : HUGE_VAL;
            if (!isfinite(ct)) {
                frac *= 0.5; /* beyond the cliff: a shorter step, same direction */
                f->cliff = 1;
                continue;
            }
            if (ct <= *cost) {
                accepted = 1;
                converged = step < 1e-11 || *cost - ct <= 1e-15 * *cost;
                memcpy(x, xt, p * sizeof *x);
                memcpy(model, mt, m * sizeof *model);
                memcpy(w, wt, m * sizeof *w);
                *cost = ct;
                lambda = fmax(lambda * 0.3, 1e-12);
            } else {
                lambda *= 10;
            }
        }
        if (converged || !accepted)
            break;
    }
    *iters = it;
    /* the loop ends on a small step, no further decrease, or the limit */
    *converged_out = it < CALIB_MAX_ITER;
    return DS_OK;
}

/* The fit's progress hook during a bracketing scan. */
typedef struct bracket_progress {
    const fit *f;
} bracket_progress;

static int bracket_progress_fn(const study_search_progress_info *p, void *user)
{
    const bracket_progress *b = user;
    return b->f->pb->progress(b->f->runs + p->runs, 0, b->f->pb->progress_user);
}

/* The refined scan of --solve (study_solve, the same scan and refinement)
 * for point I's quantity along the one key, at the point's R_ext and the
 * fit's solver tolerances, over --solve's default search of the key
 * (study_search_default) widened to hold X: the roots, or the reachable
 * range.  Only for a deployment time or a latch speed. */
static ds_status bracket(fit *f, const design *d, size_t i, double x, study_search *s,
                         study_solution *sol, diag *e)
{
    const calib_point *pt = &f->pb->pts[i];
    design *w = malloc(sizeof *w);
    if (!w)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    *w = *d;
    design_assign_number(w, S_CIRCUIT_REXT, pt->r_ext);
    design_assign_number(w, S_SIM_RTOL, fmin(design_get(d, S_SIM_RTOL), CALIB_RTOL));
    design_assign_number(w, S_SIM_ATOL, fmin(design_get(d, S_SIM_ATOL), CALIB_ATOL));
    study_search_default(w, f->pb->keys[0], s);
    if (isfinite(x)) {
        s->from = fmax(fmin(s->from, x), f->lo[0]);
        s->to = fmin(fmax(s->to, x), f->hi[0]);
    }
    study_target t = { pt->q == CALIB_DEPLOY_TIME ? RUN_Q_DEPLOY_TIME : RUN_Q_LATCH_SPEED, pt->value };
    bracket_progress bp = { f };
    if (f->pb->progress) {
        s->progress = bracket_progress_fn;
        s->progress_user = &bp;
    }
    ds_status st = study_solve(w, &t, s, sol, e);
    f->runs += sol->runs;
    free(w);
    return st;
}

/* A cache of bracket's answers: for each point bracketed, whether the scan
 * ran, and when it found no root its explanation of the reachable range. */
typedef struct brackets {
    size_t n, pt[CALIB_BRACKET_MAX];
    size_t n_defined;             /* runs of the scans that gave the quantity */
    int ran[CALIB_BRACKET_MAX];
    char why[CALIB_BRACKET_MAX][1024];
} brackets;

/* BR's explanation for point I when its scan bracketed no root, or NULL. */
static const char *bracket_why(const brackets *br, size_t i)
{
    for (size_t k = 0; k < br->n; k++)
        if (br->pt[k] == i)
            return br->why[k][0] ? br->why[k] : NULL;
    return NULL;
}

/* bracket point I into SOL and note it in BR (when there is room). */
static ds_status bracket_note(fit *f, const design *d, size_t i, double x, study_solution *sol,
                              brackets *br, diag *e)
{
    study_search s;
    diag te = { "" };
    ds_status st = bracket(f, d, i, x, &s, sol, &te);
    if (st == DS_ERR_NOMEM || st == DS_ERR_INTERRUPTED)
        return diag_fail(e, st, "%s", te.msg);
    if (br->n == CALIB_BRACKET_MAX)
        return st;
    if (st == DS_OK)
        br->n_defined += sol->n_defined;
    size_t k = br->n++;
    br->pt[k] = i;
    br->ran[k] = st == DS_OK;
    br->why[k][0] = '\0';
    if (st == DS_OK && sol->nroots == 0) {
        const calib_point *pt = &f->pb->pts[i];
        study_target t = { pt->q == CALIB_DEPLOY_TIME ? RUN_Q_DEPLOY_TIME : RUN_Q_LATCH_SPEED, pt->value };
        study_solution_explain(sol, &t, &s, br->why[k], sizeof br->why[k]);
    }
    return st;
}

/* Whether weighted residuals W miss a measurement: beyond 3 sigma, or 5 %
 * without a sigma (of the travel for an angle). */
static int misses(const fit *f, const double *w)
{
    for (size_t i = 0; i < f->pb->n_pts; i++)
        if (!(fabs(w[i]) <= (f->pb->pts[i].sigma > 0 ? CALIB_MISS_SIGMA : CALIB_MISS_REL)))
            return 1;
    return 0;
}

/* The point whose weighted residual is largest (a missing one first). */
static size_t worst_point(const fit *f, const double *w)
{
    size_t worst = 0;
    for (size_t i = 1; i < f->pb->n_pts; i++)
        if (!(fabs(w[i]) <= fabs(w[worst])))
            worst = i;
    return worst;
}

/* ---- calib_fit's steps --------------------------------------------------- */

/* The fit's working arrays and its best fit so far. */
typedef struct fit_bufs {
    double x[CALIB_MAX_KEYS];     /* the keys' current values, SI             */
    double *model, *w;            /* n_pts: model values, weighted residuals at x */
    double *mt, *wt;              /* n_pts: lm's trial step's                 */
    double *J;                    /* n_pts x n_keys: the Jacobian, row-major  */
    double xb[CALIB_MAX_KEYS];    /* the best fit so far: its keys,           */
    double *mb, *wb;              /* ... its model values and residuals,      */
    double cost_b;                /* ... its cost (HUGE_VAL: none yet),       */
    size_t it_b;                  /* ... its iterations                       */
    int conv_b;                   /* ... and whether it converged             */
    brackets *br;                 /* the bracketing scans' answers            */
} fit_bufs;

/* U's arrays, F's Jacobian scratch and RES's per-point arrays. */
static ds_status bufs_alloc(fit *f, fit_bufs *u, calib_result *res, diag *e)
{
    size_t m = f->pb->n_pts, p = f->pb->n_keys;
    u->model = calloc(m, sizeof *u->model);
    u->mt = calloc(m, sizeof *u->mt);
    u->w = calloc(m, sizeof *u->w);
    u->wt = calloc(m, sizeof *u->wt);
    u->mb = calloc(m, sizeof *u->mb);
    u->wb = calloc(m, sizeof *u->wb);
    u->J = calloc(m * p, sizeof *u->J);
    f->mt = calloc(m, sizeof *f->mt);
    f->wp = calloc(m, sizeof *f->wp);
    f->wm = calloc(m, sizeof *f->wm);
    f->wf = calloc(m, sizeof *f->wf);
    u->br = calloc(1, sizeof *u->br);
    res->model = calloc(m, sizeof *res->model);
    res->residual = calloc(m, sizeof *res->residual);
    u->cost_b = HUGE_VAL;
    if (!u->model || !u->mt || !u->w || !u->wt || !u->mb || !u->wb || !u->J || !f->mt || !f->wp || !f->wm
        || !f->wf || !u->br || !res->model || !res->residual)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    return DS_OK;
}

/* Everything bufs_alloc and setup allocated (any of it may be NULL). */
static void bufs_free(fit *f, fit_bufs *u)
{
    free(u->model);
    free(u->mt);
    free(u->w);
    free(u->wt);
    free(u->mb);
    free(u->wb);
    free(u->br);
    free(u->J);
    free(f->mt);
    free(f->wp);
    free(f->wm);
    free(f->wf);
    free(f->work);
    free(f->scale);
    free(f->group);
    free(f->order);
    free(f->tr.t);
    free(f->tr.th);
    free(f->tr.w);
}

/* U's current fit (x, model, w) of COST, ITERS and CONVERGED as the best. */
static void keep_best(const fit *f, fit_bufs *u, double cost, size_t iters, int converged)
{
    size_t m = f->pb->n_pts, p = f->pb->n_keys;
    u->cost_b = cost;
    u->it_b = iters;
    u->conv_b = converged;
    memcpy(u->xb, u->x, p * sizeof *u->x);
    memcpy(u->mb, u->model, m * sizeof *u->model);
    memcpy(u->wb, u->w, m * sizeof *u->w);
}

/* Start values into U->x: the design's, scanned over the range when that
 * is 0 or gives no cost (a measured time the start value cannot produce);
 * and the scales f->s of the keys from them. */
static ds_status start_values(fit *f, const design *d, fit_bufs *u, diag *e)
{
    size_t p = f->pb->n_keys;
    ds_status st;
    for (size_t k = 0; k < p; k++)
        u->x[k] = clampd(design_get(d, f->pb->keys[k]), f->lo[k], f->hi[k]);
    for (size_t k = 0; k < p; k++) {
        diag te = { "" };
        ds_status es = evaluate(f, u->x, u->model, &te);
        if (es == DS_ERR_NOMEM)
            return diag_fail(e, es, "%s", te.msg);
        if (!(u->x[k] > 0) || es != DS_OK || !isfinite(cost_of(f, u->model, u->w)))
            if ((st = scan_start(f, u->x, k, u->model, u->w, e)) != DS_OK)
                return st;
    }
    for (size_t k = 0; k < p; k++)
        f->s[k] = fabs(u->x[k]) > 0 ? fabs(u->x[k]) : fmax(f->hi[k] * 1e-12, 1e-300);
    return DS_OK;
}

/* The fit from the start values, kept as the best.  *START_ST and
 * START_ERR: the run at the start (a solver's failure there is no error
 * yet with one key: the bracketed starts may do better). */
static ds_status fit_from_start(fit *f, fit_bufs *u, ds_status *start_st, diag *start_err, diag *e)
{
    double cost = HUGE_VAL;
    size_t iters = 0;
    int converged = 0;
    ds_status st;
    *start_st = evaluate(f, u->x, u->model, start_err);
    if (*start_st != DS_OK && (*start_st != DS_ERR_SOLVER || f->pb->n_keys > 1))
        return diag_fail(e, *start_st, "%s", start_err->msg);
    if (*start_st == DS_OK)
        cost = cost_of(f, u->model, u->w);
    if (isfinite(cost)) {
        if ((st = lm(f, u->x, u->model, u->w, &cost, u->J, u->mt, u->wt, &iters, &converged, e)) != DS_OK)
            return st;
        keep_best(f, u, cost, iters, converged);
    } else if (f->pb->n_keys > 1) {
        int held[CALIB_MAX_KEYS] = { 0 };
        return unreachable(f, u->x, u->model, u->w, held, NULL, 0, e);
    }
    return DS_OK;
}

/* The fit from the one key's value X0, kept when it is the best so far. */
static ds_status fit_from_root(fit *f, fit_bufs *u, double x0, diag *e)
{
    size_t iters = 0;
    int converged = 0;
    double cost = HUGE_VAL;
    diag te = { "" };
    u->x[0] = x0;
    ds_status es = evaluate(f, u->x, u->model, &te);
    if (es == DS_ERR_NOMEM)
        return diag_fail(e, es, "%s", te.msg);
    if (es != DS_OK || !isfinite(cost = cost_of(f, u->model, u->w)))
        return DS_OK;
    ds_status st = lm(f, u->x, u->model, u->w, &cost, u->J, u->mt, u->wt, &iters, &converged, e);
    if (st == DS_OK && cost < u->cost_b)
        keep_best(f, u, cost, iters, converged);
    return st;
}

/* One key, and the fit from the design's value is in doubt -- there is
 * none, it stopped at the iteration limit, it misses a measurement, or
 * (more measurements than keys: a least-squares minimum, which may be a
 * local one) it met a run that does not latch: every root of each scalar
 * measurement along the key, from the refined scan --solve uses, is a
 * start too, and the fit with the smallest cost wins. */
static ds_status fit_from_roots(fit *f, const design *d, fit_bufs *u, diag *e)
{
    double tried[CALIB_BRACKET_MAX * STUDY_MAX_ROOTS];
    size_t ntried = 0;
    ds_status st = DS_OK;
    study_solution *sol = malloc(sizeof *sol);
    if (!sol)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < f->pb->n_pts && u->br->n < CALIB_BRACKET_MAX && st == DS_OK; i++) {
        if (f->pb->pts[i].q == CALIB_ANGLE)
            continue;
        ds_status bs = bracket_note(f, d, i, isfinite(u->cost_b) ? u->xb[0] : u->x[0], sol, u->br, e);
        if (bs == DS_ERR_NOMEM || bs == DS_ERR_INTERRUPTED) {
            st = bs;
            break;
        }
        for (size_t r = 0; bs == DS_OK && st == DS_OK && r < sol->nroots; r++) {
            double x0 = clampd(sol->x[r], f->lo[0], f->hi[0]);
            int seen = 0;
            for (size_t j = 0; j < ntried; j++)
                seen |= fabs(tried[j] - x0) <= 1e-12 * fmax(fabs(x0), f->s[0]);
            if (seen)
                continue;
            tried[ntried++] = x0;
            st = fit_from_root(f, u, x0, e);
        }
    }
    free(sol);
    return st;
}

/* At the fit U->x: the keys held at a bound (HELD, RES->at_bound) and
 * whether every measurement gives its sigma (*ALL_SIGMA).  Not reachable:
 * the best fit sits at a bound, or there are no more measurements than
 * keys (they should be met exactly: the quantity has a limit inside the
 * range, e.g. the longest deployment time friction can give before the
 * panel stalls), and it misses a measurement by more than 3 sigma (5 %
 * without a sigma).  Within that, a fit at a bound is a result
 * (at_bound): DS_OK. */
static ds_status check_reach(fit *f, const design *d, fit_bufs *u, int *held, int *all_sigma,
                             calib_result *res, diag *e)
{
    const calib_problem *pb = f->pb;
    size_t m = pb->n_pts, p = pb->n_keys;
    double g[CALIB_MAX_KEYS];
    ds_status st;
    calib_stats_normal(m, p, u->J, u->w, NULL, g);
    int any_held = 0, miss = 0;
    for (size_t k = 0; k < p; k++) {
        held[k] = (u->x[k] <= f->lo[k] && g[k] > 0) || (u->x[k] >= f->hi[k] && g[k] < 0);
        res->at_bound[k] = held[k];
        any_held |= held[k];
    }
    *all_sigma = 1;
    for (size_t i = 0; i < m; i++) {
        int has = pb->pts[i].sigma > 0;
        *all_sigma &= has;
        miss |= !(fabs(u->w[i]) <= (has ? CALIB_MISS_SIGMA : CALIB_MISS_REL));
    }
    if (!((any_held || m <= p) && miss))
        return DS_OK;
    /* one key: what the refined scan says the key's range can give (the
       fits from every root it brackets missed as well) */
    size_t i = worst_point(f, u->w), k = 0;
    while (k < u->br->n && u->br->pt[k] != i)
        k++;
    if (k == u->br->n && u->br->n < CALIB_BRACKET_MAX && p == 1 && pb->pts[i].q != CALIB_ANGLE) {
        study_solution *sol = malloc(sizeof *sol);
        if (!sol)
            return diag_fail(e, DS_ERR_NOMEM, "out of memory");
        st = bracket_note(f, d, i, u->x[0], sol, u->br, e);
        free(sol);
        if (st == DS_ERR_NOMEM || st == DS_ERR_INTERRUPTED)
            return st;
    }
    /* a fit stopped at the iteration limit shows nothing out of reach,
       unless the scan (one key) does */
    const char *why = bracket_why(u->br, i);
    return unreachable(f, u->x, u->model, u->w, held, why, !res->converged && !why, e);
}

/* RES's values, residuals and statistics at the fit U->x of COST
 * (calib_stats_at_fit). */
static void fill_result(const fit *f, const fit_bufs *u, const int *held, int all_sigma, double cost,
                        calib_result *res)
{
    const calib_problem *pb = f->pb;
    size_t m = pb->n_pts, p = pb->n_keys;
    char names[CALIB_MAX_KEYS][80];
    for (size_t i = 0; i < m; i++) {
        res->model[i] = u->model[i];
        res->residual[i] = u->model[i] - pb->pts[i].value;
    }
    memcpy(res->value, u->x, p * sizeof *u->x);
    calib_stats_in in = { .m = m, .p = p, .J = u->J, .cost = cost, .s = f->s, .held = held,
                          .no_deriv = f->no_deriv, .all_sigma = all_sigma, .corr_max = CALIB_CORR_MAX };
    for (size_t k = 0; k < p; k++)
        in.names[k] = key_name(pb->keys[k], names[k], sizeof names[k]);
    calib_stats s;
    calib_stats_at_fit(&in, &s);
    memcpy(res->sigma, s.sigma, p * sizeof *s.sigma);
    res->identifiable = s.identifiable;
    res->condition = s.condition;
    res->max_corr = s.max_corr;
    memcpy(res->why, s.why, sizeof res->why);
    memcpy(res->sigma_why, s.sigma_why, sizeof res->sigma_why);
}

ds_status calib_fit(const design *d, const calib_problem *pb, calib_result *res, design *out,
                    diag *e)
{
    fit f;
    fit_bufs u = { .model = NULL };
    size_t m = pb->n_pts, p = pb->n_keys;
    int held[CALIB_MAX_KEYS] = { 0 }, all_sigma = 1;
    ds_status st = DS_OK;

    memset(&f, 0, sizeof f);
    memset(res, 0, sizeof *res);
    if (p == 0 || p > CALIB_MAX_KEYS)
        return diag_fail(e, DS_ERR_INPUT, "--calibrate: give 1 to %d keys", CALIB_MAX_KEYS);
    if (m == 0)
        return diag_fail(e, DS_ERR_INPUT, "--calibrate needs measurements (--measured or "
                         "--measured-trajectory)");
    if ((st = setup(&f, d, pb, e)) != DS_OK || (st = bufs_alloc(&f, &u, res, e)) != DS_OK
        || (st = start_values(&f, d, &u, e)) != DS_OK)
        goto cleanup;
    diag start_err = { "" };      /* the solver's failure at the start value */
    ds_status start_st;
    if ((st = fit_from_start(&f, &u, &start_st, &start_err, e)) != DS_OK)
        goto cleanup;
    /* (a fit that meets the data is kept as it is) */
    if (p == 1 && (!isfinite(u.cost_b) || !u.conv_b || misses(&f, u.wb) || (f.cliff && m > p))
        && (st = fit_from_roots(&f, d, &u, e)) != DS_OK)
        goto cleanup;
    if (!isfinite(u.cost_b)) {
        /* no run gave the quantities: the solver's failure, when no run of
           the scans gave them either, else data out of reach */
        if (start_st != DS_OK && u.br->n_defined == 0)
            st = diag_fail(e, start_st, "%s", start_err.msg);
        else
            st = unreachable(&f, u.x, u.model, u.w, held, bracket_why(u.br, worst_point(&f, u.w)), 0, e);
        goto cleanup;
    }
    memcpy(u.x, u.xb, p * sizeof *u.x);
    memcpy(u.model, u.mb, m * sizeof *u.model);
    memcpy(u.w, u.wb, m * sizeof *u.w);
    res->iterations = u.it_b;
    res->converged = u.conv_b;

    /* the statistics at the fit, from derivatives on the side of any
       discontinuity where the runs latch (jacobian) */
    if ((st = evaluate(&f, u.x, u.model, e)) != DS_OK || (st = jacobian(&f, u.x, u.w, u.J, e)) != DS_OK)
        goto cleanup;
    double cost = cost_of(&f, u.model, u.w);
    res->rms = sqrt(2 * cost / (double)m);
    if ((st = check_reach(&f, d, &u, held, &all_sigma, res, e)) != DS_OK)
        goto cleanup;
    fill_result(&f, &u, held, all_sigma, cost, res);
    set_keys(&f, u.x);
    *out = *f.work;
cleanup:
    res->runs = f.runs;
    bufs_free(&f, &u);
    if (st != DS_OK)
        calib_result_free(res);
    return st;
}

/* ---- calibration to a named case (the ground test) ---------------------- */

ds_status calib_fit_case(const design *d, const char *case_name, const calib_problem *pb,
                         calib_result *res, design *out, diag *e)
{
    const design_case *c = design_find_case(d, case_name);
    if (!c)
        return diag_fail(e, DS_ERR_INPUT, "--case %s: the design has no such case (%zu case%s)", case_name,
                         d->ncases, d->ncases == 1 ? "" : "s");
    char name[80];
    for (size_t k = 0; k < pb->n_keys; k++)
        for (size_t j = 0; j < c->n; j++)
            if (c->o[j].key == pb->keys[k])
                return diag_fail(e, DS_ERR_INPUT, "--calibrate %s --case %s: the case sets %s itself (%s): "
                                 "its value would hide the fitted one; fit a key the cases share",
                                 key_name(pb->keys[k], name, sizeof name), case_name, name, c->o[j].origin);
    design *w = malloc(sizeof *w);
    if (!w)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    *w = *d;
    ds_status st = design_apply_case(w, c, e);
    if (st == DS_OK)
        st = calib_fit(w, pb, res, out, e);
    if (st == DS_OK) {
        /* the design itself, its cases and tolerances, with the fitted values */
        *w = *d;
        for (size_t k = 0; k < pb->n_keys; k++) {
            settings_id id = pb->keys[k];
            design_assign(w, id, out->num[id], "", "--calibrate");
        }
        *out = *w;
    }
    free(w);
    return st;
}
