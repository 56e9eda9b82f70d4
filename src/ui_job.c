/* SPDX-License-Identifier: MIT */
/* ui_job: the screen's background work (see include/ui_job.h): the
 * design's own runs, W, the solve's search, the sweep view's and the
 * tornado view's runs, each on a thread of its own, on a copy of the
 * design; the main thread takes the results.  Every run a job makes asks the job's stop flag every few
 * steps (model.h's stop hook), so that a stop ends it mid-run. */
#include "ui_job.h"

#include <pthread.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

enum { JOB_TOL, JOB_SOLVE, JOB_SWEEP, JOB_RERUN, JOB_SENS, JOB_TRADE };
enum { STOP_NO, STOP_USER, STOP_STALE }; /* why a job was asked to stop */

typedef struct ui_job {
    int kind;                   /* JOB_TOL (W), JOB_SOLVE (=), JOB_SWEEP,
                                   JOB_RERUN (the design and its family)   */
    pthread_t thread;
    atomic_int stop;            /* main -> worker: STOP_USER or STOP_STALE */
    atomic_int finished;        /* worker -> main: the results are written */
    atomic_int phase;           /* JOB_TOL: 0 corners, 1 samples            */
    atomic_size_t done, total;
    atomic_llong t_us;          /* the simulated time a run has reached, us */
    double max_time;            /* the design's simulation.max_time, s      */
    sheet_runs *runs;           /* JOB_RERUN: the runs (kept: the traces'
                                   buffers are reused)                      */
    unsigned long gen;          /* the design generation it runs for        */
    design d;                   /* its own copy of the design               */
    sheet_tol out;              /* JOB_TOL: the table                       */
    model_kind used;            /* the design's model in use                 */
    char target[128];           /* JOB_SOLVE: the target as typed            */
    double x;                   /* JOB_SOLVE: the answer                     */
    char msg[512];
    sheet_sweep sw;             /* JOB_SWEEP: the data (in: the old ones)     */
    design sw_d;                /* JOB_SWEEP: the design sw's data are of     */
    sheet_sens sens;            /* JOB_SENS: the tornado's data               */
    sheet_select trade;          /* JOB_TRADE: the table (moved to the app)    */
    atomic_size_t trade_runs;   /* JOB_TRADE: runs so far                     */
    ds_status st;
    diag e;
} ui_job;

/* [0]: W or the solve (app->job), [1]: the sweep (app->sweep_job), [2]:
 * the design's runs (app->rerun_job), [3]: the tornado's (app->sens_job);
 * large: off the stack */
static ui_job g_jobs[4];
/* The sheet's side of a rerun asked while one is still under way (its runs
 * are made when that one has ended) */
static sheet_runs g_next;
static double g_last_progress_draw;
static int g_quitting; /* ui_job_stop takes the jobs: start nothing new */

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static int progress(ui_job *j, int phase, size_t done, size_t total)
{
    atomic_store(&j->phase, phase);
    atomic_store(&j->done, done);
    atomic_store(&j->total, total);
    return atomic_load(&j->stop) != STOP_NO;
}

static int mc_progress(size_t done, size_t total, void *user)
{
    return progress(user, 1, done, total);
}

static int wc_progress(size_t done, size_t total, void *user)
{
    return progress(user, 0, done, total);
}

static int trade_progress(size_t done, size_t total, size_t runs, void *user)
{
    ui_job *j = user;
    atomic_store(&j->trade_runs, runs);
    return progress(j, 0, done, total);
}

/* The model's stop hook on a job's threads: the time reached, and the
 * stop asked. */
static int job_stop_hook(double t, void *user)
{
    ui_job *j = user;
    atomic_store(&j->t_us, (long long)(t * 1e6));
    return atomic_load(&j->stop) != STOP_NO;
}

static void *job_main(void *arg)
{
    ui_job *j = arg;
    model_stop hook = { job_stop_hook, j };
    model_stop_set(hook);
    if (j->kind == JOB_RERUN)
        j->st = sheet_runs_compute(j->runs, &j->e);
    else if (j->kind == JOB_SOLVE)
        j->st = sheet_solve_on(&j->d, j->used, j->target, &j->x, j->msg, sizeof j->msg, &j->e);
    else if (j->kind == JOB_SENS)
        j->st = sheet_sens_run(&j->sens, &j->d, wc_progress, j, &j->e);
    else if (j->kind == JOB_SWEEP)
        j->st = sheet_sweep_compute(&j->sw, &j->sw_d, &j->d, j->used, wc_progress, j, &j->e);
    else if (j->kind == JOB_TRADE)
        j->st = sheet_select_run(&j->trade, &j->d, trade_progress, j, &j->e);
    else
        j->st = sheet_tol_run(&j->out, &j->d, wc_progress, mc_progress, j, &j->e);
    atomic_store(&j->finished, 1);
    return NULL;
}

int ui_job_running(const ui_app *app)
{
    return app->job != NULL || app->sweep_job != NULL || app->rerun_job != NULL || app->sens_job != NULL;
}

/* Simulated seconds job J's present run has reached. */
static double job_t(const ui_job *j)
{
    return (double)atomic_load(&j->t_us) / 1e6;
}

void ui_job_sweep_progress(const ui_app *app, char *buf, size_t len)
{
    const ui_job *j = app->sweep_job;
    buf[0] = '\0';
    if (j && atomic_load(&j->stop) == STOP_STALE)
        snprintf(buf, len, "restarting for the change"); /* the old runs end */
    else if (j)
        snprintf(buf, len, "%zu of %zu runs", atomic_load(&j->done), atomic_load(&j->total));
}

/* Append printf FMT to BUF (of LEN, *USED taken), after "; " when not
 * the first. */
static void add(char *buf, size_t len, size_t *used, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
static void add(char *buf, size_t len, size_t *used, const char *fmt, ...)
{
    va_list ap;
    if (*used && *used < len)
        *used += (size_t)snprintf(buf + *used, len - *used, "; ");
    if (*used >= len)
        return;
    va_start(ap, fmt);
    *used += (size_t)vsnprintf(buf + *used, len - *used, fmt, ap);
    va_end(ap);
}

void ui_job_status(const ui_app *app, char *buf, size_t len)
{
    const ui_job *j = app->rerun_job;
    size_t n = 0;
    buf[0] = '\0';
    if (j && atomic_load(&j->stop) != STOP_STALE && (app->job || app->sweep_job || app->sens_job))
        add(buf, len, &n, "run: t = %.4g s of %.4g s", job_t(j), j->max_time); /* short: Esc stops the others */
    else if (j && atomic_load(&j->stop) != STOP_STALE)
        add(buf, len, &n, "running the design: t = %.4g s of at most %.4g s simulated ...%s", job_t(j),
            j->max_time, atomic_load(&j->stop) ? " stopping" : " (Esc stops)");
    else if (j)
        add(buf, len, &n, "running the design again for the change ...");
    j = app->job;
    if (j) {
        size_t done = atomic_load(&j->done), total = atomic_load(&j->total);
        int stopping = atomic_load(&j->stop) != STOP_NO;
        if (j->kind == JOB_SOLVE)
            add(buf, len, &n, "=: solving %s ...%s", j->target, stopping ? " stopping" : " (Esc drops the answer)");
        else if (j->kind == JOB_TRADE)
            add(buf, len, &n, "H: the hardware trade: %zu of %zu combinations judged, %zu runs ...%s", done,
                total, (size_t)atomic_load(&j->trade_runs), stopping ? " stopping" : " (Esc stops, keeping what is done)");
        else if (atomic_load(&j->phase) == 0 && total == 0) /* the total is known after them */
            add(buf, len, &n, "W: worst case: the nominal runs first, t = %.4g s ...%s", job_t(j),
                stopping ? " stopping" : " (Esc stops; the screen stays live)");
        else if (atomic_load(&j->phase) == 0)
            add(buf, len, &n, "W: worst case runs %zu of %zu ...%s", done, total,
                stopping ? " stopping" : " (Esc stops; the screen stays live)");
        else
            add(buf, len, &n, "W: worst case done; Monte Carlo samples %zu of %zu ...%s", done, total,
                stopping ? " stopping" : " (Esc stops, keeping what is done)");
    }
    j = app->sweep_job;
    if (j) {
        int stop = atomic_load(&j->stop);
        if (stop == STOP_STALE)
            add(buf, len, &n, "sweep: restarting for the change ...");
        else
            add(buf, len, &n, "sweep: %zu of %zu runs ...%s", atomic_load(&j->done), atomic_load(&j->total),
                stop ? " stopping" : " (Esc stops, keeping what is done)");
    }
    j = app->sens_job;
    if (j) {
        char what[64];
        ui_job_tornado_progress(app, what, sizeof what);
        add(buf, len, &n, "tornado: %s ...%s", what, atomic_load(&j->stop) == STOP_STALE ? ""
            : atomic_load(&j->stop) ? " stopping" : " (Esc stops, keeping what is done)");
    }
}

/* The answer of a solve is set on the main thread, on the design it was
 * found for only. */
static unsigned solve_done(ui_app *app, ui_job *j, int stopped)
{
    diag e = { "" };
    if (stopped) {
        ui_app_set_message(app, 0, "stopped: the solve's answer was dropped (nothing changed)");
        return UI_REDRAW;
    }
    if (j->st != DS_OK) {
        ui_app_set_message(app, 1, "%s", j->e.msg);
        return UI_REDRAW;
    }
    if (j->gen != app->sh.gen) {
        ui_app_set_message(app, 0, "the design changed while it solved: nothing set (= solves again)");
        return UI_REDRAW;
    }
    if (sheet_set_value(&app->sh, S_CIRCUIT_REXT, j->x, &e) != DS_OK) {
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_REDRAW;
    }
    ui_app_set_message(app, 0, "%s (u undoes)", j->msg);
    return UI_RERUN;
}

/* The trade's table goes to the app, stopped or whole; a failure says why. */
static unsigned trade_done(ui_app *app, ui_job *j)
{
    sheet_select *t = &j->trade;
    if (j->st != DS_OK) {
        sheet_select_free(t);
        if (app->mode == MODE_TRADE)
            app->mode = MODE_NORMAL;
        ui_app_set_message(app, 1, "H: %s", j->e.msg);
        return UI_REDRAW;
    }
    sheet_select_free(&app->trade);
    app->trade = *t;
    app->trade.gen = j->gen;
    memset(t, 0, sizeof *t); /* the rows are the app's now */
    size_t np = 0;
    for (size_t k = 0; k < app->trade.t.n; k++)
        np += app->trade.t.rows[k].verdict == SEL_PASSES;
    const char *before = j->gen != app->sh.gen ? " (of the design before your last change: H runs it again)" : "";
    if (app->trade.stopped)
        ui_app_set_message(app, 0, "stopped: the trade judged %zu of %zu combinations (%zu pass): they are in the "
                       "table, ranked among themselves%s", app->trade.t.n, app->trade.t.total, np, before);
    else
        ui_app_set_message(app, 0, "H: %zu combinations judged, %zu pass, %zu runs: Enter loads the chosen row%s",
                       app->trade.t.n, np, app->trade.t.runs, before);
    return UI_REDRAW;
}

static unsigned tol_done(ui_app *app, ui_job *j, int stopped)
{
    const sheet_tol *t = &j->out;
    if (t->valid)
        sheet_tol_adopt(&app->sh, t, j->gen);
    int stale = j->gen != app->sh.gen;
    const char *before = stale ? " (of the design before your last change: W runs it again)" : "";
    if (!t->valid) {
        if (stopped)
            ui_app_set_message(app, 0, "stopped: the worst case was stopped before it finished (nothing kept)");
        else
            ui_app_set_message(app, 1, "%s", j->e.msg);
    } else if (t->mc_done < t->mc_total) {
        /* the worst case is complete: it stays, with the samples done */
        ui_app_set_message(app, 0, "%s: the worst case over %zu runs and the Monte Carlo's first %zu samples of %zu "
                       "are in the results%s%s%s", stopped ? "stopped" : "the Monte Carlo did not finish",
                       t->worst.runs, t->mc_done, t->mc_total, stopped ? "" : " (", stopped ? "" : j->e.msg,
                       stopped ? before : ")");
    } else {
        const tol_worst *w = &t->worst;
        /* the cases' own worst cases have no rows on the screen: the
           verdict names them (as --worst-case's does) */
        char own[1024] = "";
        int fails, judged;
        if (w->nown || w->own_dropped) {
            snprintf(own, sizeof own, "; verdict: ");
            tol_worst_verdict(&j->d, w, &fails, &judged, own + strlen(own), sizeof own - strlen(own));
        }
        ui_app_set_message(app, 0, "worst case: %zu runs (%s) and %zu Monte Carlo samples of the nominal case: see "
                       "the results%s%s%s", w->runs, w->exhaustive ? "every corner" : "searched from the sensitivities",
                       t->mc_done, own, t->warnings.n ? "; the samples' run warnings are in the log (l)" : "", before);
    }
    /* the samples' run warnings, as --monte-carlo says them */
    if (t->valid)
        ui_app_log_warnings(app, &t->warnings, "warning (W)");
    if (t->valid && !stale)
        sheet_move(&app->sh, 100000); /* on the last value the table shows */
    return UI_REDRAW;
}

/* Whether the sweep job's design still is the present one, R_ext aside,
 * with the view shown. */
static int sweep_job_current(const ui_app *app, const ui_job *j)
{
    return app->sh.sweep.enabled && sheet_sweep_same_but_rext(&j->d, &app->sh.d);
}

static unsigned sweep_done(ui_app *app, ui_job *j, int why)
{
    sheet_sweep *sw = &app->sh.sweep;
    if (why == STOP_STALE || !sweep_job_current(app, j))
        return UI_NONE; /* of a design since changed: never shown */
    int enabled = sw->enabled;
    *sw = j->sw;
    sw->enabled = enabled;
    sw->by_caller = 1;
    *app->sh.sweep_d = j->sw_d;
    if (j->st != DS_OK) {
        /* the points before the error stay; no new try until a change */
        sw->stopped = 1;
        *app->sh.sweep_d = j->d;
        ui_app_set_message(app, 1, "sweep view: %s", j->e.msg);
    } else if (sw->stopped && sw->n == 0) {
        ui_app_set_message(app, 0, "stopped: the sweep view stopped before its first point, in the scan for the "
                       "feasible range (s twice runs it again)");
    } else if (sw->stopped) {
        ui_app_set_message(app, 0, "stopped: the sweep view keeps its first %zu of %d points (s twice runs it again)",
                       sw->n, SHEET_SWEEP_POINTS);
    }
    return UI_REDRAW;
}

/* Start the design's runs (sheet_rerun_prepare on the sheet, then
 * sheet_runs_compute on the worker). */
static unsigned rerun_launch(ui_app *app)
{
    ui_job *j = &g_jobs[2];
    sheet_runs *runs = j->runs;
    diag e = { "" };
    if (!runs && !(runs = calloc(1, sizeof *runs))) {
        ui_app_set_message(app, 1, "cannot run the design: out of memory");
        return UI_REDRAW;
    }
    memset(j, 0, sizeof *j);
    j->runs = runs;
    j->kind = JOB_RERUN;
    j->gen = app->sh.gen;
    j->st = DS_OK;
    j->max_time = design_get(&app->sh.d, S_SIM_MAX_TIME);
    if (sheet_rerun_prepare(&app->sh, runs, &e) != DS_OK) {
        ui_app_set_message(app, 1, "%s", e.msg);
        return UI_REDRAW;
    }
    if (pthread_create(&j->thread, NULL, job_main, j) != 0) {
        app->sh.runs_pending = 0;
        ui_app_set_message(app, 1, "cannot run the design: no thread");
        return UI_REDRAW;
    }
    app->rerun_job = j;
    return UI_REDRAW;
}

static unsigned take(ui_app *app, ui_job **slot);
static unsigned sens_done(ui_app *app, ui_job *j, int why);

unsigned ui_job_rerun_start(ui_app *app)
{
    diag e = { "" };
    if (!app->rerun_job) {
        unsigned flags = rerun_launch(app);
        /* most designs run in milliseconds: their results are drawn with
           the change, not a frame later (a long run is left to the worker) */
        for (int t = 0; t < 30 && app->rerun_job && !atomic_load(&app->rerun_job->finished); t++) {
            struct timespec ts = { 0, 1000 * 1000 };
            nanosleep(&ts, NULL);
        }
        return flags | take(app, &app->rerun_job);
    }
    /* the runs under way are of the design before: they stop, are
       dropped, and these start when they have ended */
    atomic_store(&app->rerun_job->stop, STOP_STALE);
    app->rerun_again = 1;
    if (sheet_rerun_prepare(&app->sh, &g_next, &e) != DS_OK) /* the derived rows now */
        ui_app_set_message(app, 1, "%s", e.msg);
    return UI_REDRAW;
}

static unsigned rerun_done(ui_app *app, ui_job *j, int why)
{
    diag e = { "" };
    if (app->rerun_again && !g_quitting) {
        app->rerun_again = 0;
        return rerun_launch(app);
    }
    if (why == STOP_STALE) {
        ui_app_set_message(app, 0, "stopped: the design's runs were stopped before their end (the plots and "
                       "results are of the design before; a change runs it again)");
        return UI_REDRAW;
    }
    if (j->st == DS_OK || j->st == DS_ERR_INTERRUPTED) {
        ds_status st = sheet_rerun_adopt(&app->sh, j->runs, &e);
        if (j->st == DS_ERR_INTERRUPTED)
            ui_app_set_message(app, 0, "stopped: the design's run was stopped at t = %.4g s, before its end: no "
                           "results (a change runs it again)", job_t(j));
        else if (st != DS_OK)
            ui_app_set_message(app, 1, "%s", e.msg);
        else if (app->sh.ncases > 0 && app->sh.cases[0].status != DS_OK)
            ui_app_set_message(app, 1, "%s", app->sh.cases[0].error);
    } else {
        app->sh.runs_pending = 0;
        ui_app_set_message(app, 1, "%s", j->e.msg);
    }
    ui_app_log_new_warnings(app);
    return UI_REDRAW | (g_quitting ? UI_NONE : ui_job_sweep_follow(app));
}

/* Take job J (in slot *SLOT) if it is done. */
static unsigned take(ui_app *app, ui_job **slot)
{
    ui_job *j = *slot;
    if (!j || !atomic_load(&j->finished))
        return UI_NONE;
    pthread_join(j->thread, NULL);
    *slot = NULL;
    int why = atomic_load(&j->stop);
    if (j->kind == JOB_RERUN)
        return rerun_done(app, j, why);
    if (j->kind == JOB_SOLVE)
        return solve_done(app, j, why != STOP_NO);
    if (j->kind == JOB_SWEEP)
        return sweep_done(app, j, why);
    if (j->kind == JOB_SENS)
        return sens_done(app, j, why);
    if (j->kind == JOB_TRADE)
        return trade_done(app, j);
    return tol_done(app, j, why != STOP_NO);
}

static unsigned start(ui_app *app, int kind, const char *target)
{
    ui_job *j = &g_jobs[kind == JOB_SWEEP ? 1 : kind == JOB_SENS ? 3 : 0];
    memset(j, 0, sizeof *j);
    j->kind = kind;
    j->d = app->sh.d;
    j->gen = app->sh.gen;
    j->used = app->sh.used;
    j->st = DS_OK;
    if (kind == JOB_SWEEP) {
        j->sw = app->sh.sweep;
        j->sw_d = *app->sh.sweep_d;
    }
    if (target)
        snprintf(j->target, sizeof j->target, "%s", target);
    if (pthread_create(&j->thread, NULL, job_main, j) != 0) {
        ui_app_set_message(app, 1, "cannot start %s: no thread", kind == JOB_SOLVE ? "the solve"
                       : kind == JOB_SWEEP ? "the sweep view's runs" : kind == JOB_SENS ? "the tornado's runs"
                       : kind == JOB_TRADE ? "the trade" : "the worst case");
        return UI_REDRAW;
    }
    if (kind == JOB_SWEEP)
        app->sweep_job = j;
    else if (kind == JOB_SENS)
        app->sens_job = j;
    else
        app->job = j;
    return UI_REDRAW;
}

unsigned ui_job_sweep_follow(ui_app *app)
{
    sheet *s = &app->sh;
    ui_job *j = app->sweep_job;
    s->sweep.by_caller = 1;
    if (j && !sweep_job_current(app, j)) {
        atomic_store(&j->stop, STOP_STALE); /* taken, and dropped, when it ends */
        return UI_REDRAW;
    }
    if (j || !s->sweep.enabled || sheet_sweep_fresh(s))
        return UI_NONE;
    if (s->sweep.stopped && sheet_sweep_current(s))
        return UI_NONE; /* stopped by the user: it stays so until a change */
    return start(app, JOB_SWEEP, NULL);
}

/* The tornado's runs are taken as the data of the design they were made
 * for (a stale stop drops them: the view starts again for the present
 * one). */
static unsigned sens_done(ui_app *app, ui_job *j, int why)
{
    if (why == STOP_STALE)
        return UI_REDRAW;
    app->sens = j->sens;
    app->sens.gen = j->gen;
    if (j->sens.stopped && why == STOP_USER && j->sens.r.nkeys == 0)
        ui_app_set_message(app, 0, "stopped: the tornado stopped before its first key was done (T runs it again)");
    else if (j->sens.stopped && why == STOP_USER)
        ui_app_set_message(app, 0, "stopped: the tornado keeps its first %zu of %zu keys (T runs it again)",
                       j->sens.r.nkeys, j->sens.total);
    else if (j->sens.failed)
        ui_app_set_message(app, 1, "tornado: %s", j->sens.error);
    return UI_REDRAW;
}

void ui_job_tornado_progress(const ui_app *app, char *buf, size_t len)
{
    const ui_job *j = app->sens_job;
    buf[0] = '\0';
    if (!j)
        return;
    if (atomic_load(&j->stop) == STOP_STALE)
        snprintf(buf, len, "restarting for the change");
    else if (atomic_load(&j->total) == 0)
        snprintf(buf, len, "the nominal runs first, t = %.4g s", job_t(j));
    else
        snprintf(buf, len, "%zu of %zu keys", atomic_load(&j->done), atomic_load(&j->total));
}

int ui_job_tornado_current(const ui_app *app)
{
    return app->sens.gen == app->sh.gen && (app->sens.valid || app->sens.failed || app->sens.stopped);
}

unsigned ui_job_tornado_follow(ui_app *app)
{
    ui_job *j = app->sens_job;
    int shown = app->mode == MODE_TORNADO;
    if (j && (!shown || j->gen != app->sh.gen)) {
        if (atomic_load(&j->stop) == STOP_NO)
            atomic_store(&j->stop, STOP_STALE); /* taken, and dropped, when it ends */
        return UI_REDRAW;
    }
    if (j || !shown || g_quitting || ui_job_tornado_current(app))
        return UI_NONE; /* a stopped or failed study stays so until a change or T */
    return start(app, JOB_SENS, NULL);
}

int ui_job_tornado_escape(ui_app *app)
{
    ui_job *j = app->sens_job;
    if (!j || atomic_load(&j->stop) != STOP_NO)
        return j != NULL;
    atomic_store(&j->stop, STOP_USER);
    return 1;
}

unsigned ui_job_poll(ui_app *app)
{
    unsigned flags = take(app, &app->rerun_job);
    flags |= take(app, &app->job);
    unsigned sweep = take(app, &app->sweep_job);
    flags |= sweep;
    if (sweep != UI_NONE || !app->sweep_job)
        flags |= ui_job_sweep_follow(app); /* a new design, or R_ext moved on meanwhile */
    flags |= take(app, &app->sens_job);
    flags |= ui_job_tornado_follow(app);
    if (ui_job_running(app) && now_ms() - g_last_progress_draw >= 100.0)
        flags |= UI_REDRAW; /* the progress moved */
    if (flags & UI_REDRAW)
        g_last_progress_draw = now_ms();
    return flags;
}

void ui_job_stop(ui_app *app, int wait_ms)
{
    ui_job *js[4] = { app->job, app->sweep_job, app->rerun_job, app->sens_job };
    /* a rerun already asked to give way to a newer one stays so: its runs
       are of the design before, never shown */
    app->rerun_again = 0;
    for (int k = 0; k < 4; k++)
        if (js[k] && atomic_load(&js[k]->stop) == STOP_NO)
            atomic_store(&js[k]->stop, STOP_USER);
    for (int t = 0; t < wait_ms; t += 5) {
        int left = 0;
        for (int k = 0; k < 4; k++)
            left |= js[k] && !atomic_load(&js[k]->finished);
        if (!left)
            break;
        struct timespec ts = { 0, 5 * 1000 * 1000 };
        nanosleep(&ts, NULL);
    }
    g_quitting = 1;
    take(app, &app->rerun_job);
    take(app, &app->job);
    take(app, &app->sweep_job);
    take(app, &app->sens_job);
    g_quitting = 0;
}

const char *ui_job_escape(ui_app *app)
{
    ui_job *js[2] = { app->job, app->sweep_job };
    if (!js[0] && !js[1] && !app->rerun_job && app->sens_job) {
        ui_job_tornado_escape(app);
        return "the tornado";
    }
    if (!js[0] && !js[1]) {
        if (app->rerun_job && atomic_load(&app->rerun_job->stop) == STOP_NO)
            atomic_store(&app->rerun_job->stop, STOP_USER);
        return "the design's run";
    }
    for (int k = 0; k < 2; k++)
        if (js[k] && atomic_load(&js[k]->stop) == STOP_NO)
            atomic_store(&js[k]->stop, STOP_USER);
    const char *first = js[0] ? (js[0]->kind == JOB_SOLVE ? "the solve" : js[0]->kind == JOB_TRADE ? "the trade"
                                 : "W") : NULL;
    return first && js[1] ? (js[0]->kind == JOB_SOLVE ? "the solve and the sweep" : js[0]->kind == JOB_TRADE
                             ? "the trade and the sweep" : "W and the sweep")
           : js[1] ? "the sweep" : first;
}

static int refuse_busy(ui_app *app)
{
    if (!app->job)
        return 0;
    ui_app_set_message(app, 0, "%s is running (Esc stops it)", app->job->kind == JOB_SOLVE ? "a solve"
                   : app->job->kind == JOB_TRADE ? "the trade (H)" : "W");
    return 1;
}

unsigned ui_job_tol_start(ui_app *app)
{
    if (refuse_busy(app))
        return UI_REDRAW;
    if (app->sh.d.ntol == 0) {
        ui_app_set_message(app, 1, "the design has no tolerances (tolerances = { spring = { stiffness = \"10 %%\"; "
                       "}; }; in the design file)");
        return UI_REDRAW;
    }
    return start(app, JOB_TOL, NULL);
}

unsigned ui_job_solve_start(ui_app *app, const char *target)
{
    if (refuse_busy(app))
        return UI_REDRAW;
    return start(app, JOB_SOLVE, target);
}

int ui_job_trade_running(const ui_app *app)
{
    return app->job && app->job->kind == JOB_TRADE;
}

unsigned ui_job_trade_start(ui_app *app)
{
    if (refuse_busy(app))
        return UI_REDRAW;
    if (run_requirements_count(&app->sh.d) == 0) {
        ui_app_set_message(app, 1, "H judges the hardware by the design's requirements, and it sets none "
                       "(requirements.deploy_time_max, ...: set one first)");
        return UI_REDRAW;
    }
    return start(app, JOB_TRADE, NULL);
}

void ui_job_trade_stop(ui_app *app)
{
    if (ui_job_trade_running(app) && atomic_load(&app->job->stop) == STOP_NO)
        atomic_store(&app->job->stop, STOP_USER);
}
