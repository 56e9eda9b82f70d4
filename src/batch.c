/* SPDX-License-Identifier: MIT */
/* batch: the non-interactive face: run the design for each R_ext and print
 * the results; optionally write the trajectories and export the design. */
#include "batch.h"

#include <errno.h>
#include <float.h>
#include <stdlib.h>
#include <math.h>
#include <string.h>
#include <unistd.h>

#include "batch_files.h"
#include "outfile.h"
#include "preset.h"
#include "progress.h"
#include "report.h"
#include "study.h"
#include "tolerance.h"
#include "units.h"
#include "utf8.h"
#include "design_read.h"
#include "design_write.h"

/* The most trajectory rows batch mode writes (about 0.6 GB of CSV). */
#define TRAJECTORY_ROWS_MAX 1e7

typedef struct traj_ctx {
    FILE *fp;
    double r_ext;
    size_t *rows;   /* rows written over all runs */
    size_t nswept;  /* --sweep keys: their values end each row */
    double swept[STUDY_MAX_AXES];
    long run_at;    /* file offset where this point's run began, or -1 */
    size_t rows_at; /* *rows there */
} traj_ctx;

static int write_sample(double t, double th, double w, double i, void *user)
{
    traj_ctx *c = user;
    if (progress_tick(t))
        return 1; /* Ctrl-C */
    if (!c->fp)
        return 0;
    if (t == 0.0) {
        /* Every run samples t = 0 first.  A second start within one point
         * is "auto" rerunning the reduced model after the full one failed
         * (model_params_fall_back): drop the failed run's rows. */
        if (c->run_at < 0) {
            c->run_at = ftell(c->fp);
            c->rows_at = *c->rows;
        } else if (fflush(c->fp) != 0 || ftruncate(fileno(c->fp), c->run_at) != 0 ||
                   fseek(c->fp, c->run_at, SEEK_SET) != 0) {
            return 1;
        } else {
            *c->rows = c->rows_at;
        }
    }
    if (++*c->rows > (size_t)TRAJECTORY_ROWS_MAX)
        return 1;
    fprintf(c->fp, "%.10g,%.10g,%.10g,%.10g,%.10g", c->r_ext, t, th / UNITS_DEG,
            w / UNITS_DEG, i);
    for (size_t k = 0; k < c->nswept; k++) {
        char v[40];
        units_format_roundtrip(c->swept[k], v, sizeof v);
        fprintf(c->fp, ",%s", v);
    }
    fputc('\n', c->fp);
    return ferror(c->fp) ? 1 : 0;
}

/* What every output row needs: the table's columns and where rows go. */
typedef struct row_ctx {
    FILE *out, *err;
    report_format format;
    const diag_warnings *dw, *notes;
    diag_warnings *rw;
    report_columns cols;
    traj_ctx *tc;
    int solver_failed;
    /* solve: the target the rows answer; window: the window they show */
    const study_target *target;
    settings_id solved_key;
    study_search_res solved_res;
    const study_window *window;
    double worst_residual_rel;
    size_t runs, done;          /* for the progress line and Ctrl-C */
    double max_time;
    const char *case_name;      /* the case the rows run (--cases, --case) */
    int cases;                  /* --cases: the run warnings name the case */
    /* rows that run other designs than the base (--cases, a swept key
     * other than R_ext): each row's own warnings and notes, gathered for
     * the text format's end */
    int per_row;
    run_design_info row_info;   /* the row's design's, made per row */
    run_texts *acc_dw, *acc_notes;
} row_ctx;

/* A search's progress (--solve, --design-window): a line on the terminal,
 * and once, wherever stderr goes, a note when the runs are so slow that
 * the search will take minutes, with why (the solver, the model, the
 * steps a run takes). */
typedef struct search_progress {
    const char *what;           /* "--solve"                                 */
    FILE *err;
    int noted;                  /* the note on a long search is out          */
} search_progress;

#define SEARCH_NOTE_AFTER_S 60.0 /* a base grid longer than this is said     */

static int search_progress_fn(const study_search_progress_info *p, void *user)
{
    search_progress *sp = user;
    double t = progress_elapsed();
    if (!sp->noted && p->runs >= 2 && p->last && t >= 1.0 && p->grid_done < p->grid) {
        double per = t / (double)p->runs, left = per * (double)(p->grid - p->grid_done);
        sp->noted = 1;
        if (left > SEARCH_NOTE_AFTER_S) {
            const model_result *r = &p->last->model;
            int stiff = r->solver == SOLVER_DP45 && r->used == MODEL_FULL;
            progress_note(sp->err, "%s: a run takes %.3g s here (%s, the %s model, %zu steps): its base grid "
                          "of %zu runs takes about %.0f min more, and the refinement after it up to twice "
                          "that%s; Ctrl-C stops it", sp->what, per, model_solver_name(r->solver),
                          model_kind_name(r->used), r->steps, p->grid, left / 60.0,
                          stiff ? ". The full model is stiff (its electrical time constant is microseconds): "
                                  "dp45 needs tiny steps, the exact and rodas4 solvers do not" : "");
        }
    }
    if (progress_study_due()) {
        if (p->grid_done < p->grid && p->grid_done > 0)
            progress_study("%s: %zu runs, the base grid %zu of %zu, about %.0f s left for it", sp->what, p->runs,
                           p->grid_done, p->grid, t / (double)p->runs * (double)(p->grid - p->grid_done));
        else
            progress_study("%s: %zu runs, refining the base grid of %zu", sp->what, p->runs, p->grid);
    }
    return progress_interrupted();
}

static int before_row(const study_point *pt, void *user)
{
    row_ctx *c = user;
    c->tc->r_ext = pt->r_ext;
    c->tc->run_at = -1;
    for (size_t k = 0; k < c->tc->nswept && k < pt->naxes; k++)
        c->tc->swept[k] = pt->values[k];
    if (progress_interrupted())
        return 1;
    progress_run(pt->index, pt->r_ext, c->max_time);
    return 0;
}

/* What tells row PT apart from the others: its case under --cases and the
 * values of the swept keys other than R_ext ("case cold, panel.x = 2 N m"). */
static void row_context(const row_ctx *c, const study_point *pt, char *ctx, size_t len)
{
    size_t n = 0;
    ctx[0] = '\0';
    if (c->cases && c->case_name)
        n += (size_t)snprintf(ctx, len, "case %s", c->case_name);
    for (size_t k = 0; k < pt->naxes && n < len; k++) {
        settings_id key = pt->axes[k].key;
        if (key == S_CIRCUIT_REXT)
            continue;
        double f;
        const char *u = study_key_unit(key, &f);
        n += (size_t)snprintf(ctx + n, len - n, "%s%s.%s = %.6g%s%s", n ? ", " : "", settings_table[key].group,
                              settings_table[key].name, pt->values[k] / f, u[0] ? " " : "", u);
    }
}

static int emit_row(const study_point *pt, void *user)
{
    row_ctx *c = user;
    progress_run_end();
    c->done++;
    if (pt->status == DS_ERR_SOLVER) {
        fprintf(c->err, "deploysim: %s\n", pt->error);
        c->solver_failed = 1;
        return 0;
    }
    report_extra x;
    memset(&x, 0, sizeof x);
    x.reqs = c->cols.nreq ? &pt->run->reqs : NULL;
    for (size_t k = 0; k < c->cols.nsweep && k < pt->naxes; k++)
        x.sweep_value[k] = pt->values[k];
    if (c->target) {
        x.solved_key = c->solved_key;
        x.solved_value = pt->values[0];
        x.solved_target = c->target->value;
        x.solved_res = c->solved_res;
        x.solved_residual = run_quantity_value(&pt->run->model, &pt->run->margins, c->target->q) - c->target->value;
        double rel = fabs(x.solved_residual) / fmax(fabs(c->target->value), DBL_MIN);
        if (!(rel <= c->worst_residual_rel))
            c->worst_residual_rel = rel;
    }
    x.window = c->window;
    x.case_name = c->case_name;
    const diag_warnings *dw = c->dw, *notes = c->notes;
    if (c->per_row && pt->design) {
        char ctx[160];
        row_context(c, pt, ctx, sizeof ctx);
        run_design_info_make(pt->design, &pt->run->margins, &c->row_info);
        dw = &c->row_info.warnings;
        notes = &c->row_info.notes;
        run_texts_add(c->acc_dw, dw, ctx);
        run_texts_add(c->acc_notes, notes, ctx);
    }
    report_run_ex(c->out, c->format, pt->run, dw, notes, &c->cols, &x);
    if (c->cases) {
        diag_warnings one = { 0 };
        run_result_texts(NULL, pt->run, NULL, &one, NULL);
        for (size_t k = 0; k < one.n; k++)
            diag_warn(c->rw, "case %s: %s", c->case_name, one.msg[k]);
    } else {
        run_result_texts(NULL, pt->run, NULL, c->rw, NULL);
    }
    return ferror(c->out) ? 1 : 0;
}

/* The text format's closing warnings and notes: where the rows ran
 * designs of their own, what they had (else the base design's, as they
 * are). */
static void rows_texts(const row_ctx *c, diag_warnings *dw, diag_warnings *notes)
{
    if (!c->per_row || !c->acc_dw || c->acc_dw->rows == 0)
        return;
    dw->n = dw->dropped = notes->n = notes->dropped = 0;
    run_texts_list(c->acc_dw, dw);
    run_texts_list(c->acc_notes, notes);
}

/* --solve --export: the design with the one root found, or a refusal
 * that lists the roots. */
static ds_status export_solved(const design *d, const cli_options *o, const study_solution *sol, FILE *fp,
                               diag *e)
{
    if (sol->nfound != 1) {
        char list[1024];
        size_t n = 0;
        double f;
        const char *u = study_key_unit(o->for_key, &f);
        list[0] = '\0';
        for (size_t k = 0; k < sol->nroots && n < sizeof list; k++)
            n += (size_t)snprintf(list + n, sizeof list - n, "%s%.10g%s%s", k ? ", " : "", sol->x[k] / f,
                                  u[0] ? " " : "", u);
        return diag_fail(e, DS_ERR_INPUT, "--export writes one design, and %zu values of %s.%s give the "
                         "target: %s%s; narrow the search with --within FROM:TO", sol->nfound,
                         settings_table[o->for_key].group, settings_table[o->for_key].name, list,
                         sol->nfound > sol->nroots ? ", ..." : "");
    }
    design *w = malloc(sizeof *w);
    if (!w)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    *w = *d;
    ds_status st = design_set_value(w, o->for_key, sol->x[0], "--solve", e);
    if (st == DS_OK)
        st = design_validate(w, e);
    if (st == DS_OK)
        st = design_write(w, fp, e);
    free(w);
    return st;
}

/* --solve or --design-window (WHAT) when the solver failed at every value
 * of the scan: a solver failure (exit 1), with the first value's message. */
static ds_status all_failed(const design *d, const study_search *search, const char *what, diag *e)
{
    run_result r;
    diag ce = { "" };
    double kf;
    const char *ku = study_key_unit(search->key, &kf);
    const settings_info *in = &settings_table[search->key];
    ds_status st = study_run_at(d, search->key, study_search_point(search, 0), &r, &ce);
    return diag_fail(e, DS_ERR_SOLVER, "%s: the solver failed at every scanned value of %s.%s (%.6g .. %.6g%s%s)%s%s",
                     what, in->group, in->name, search->from / kf, search->to / kf, ku[0] ? " " : "", ku,
                     st == DS_ERR_SOLVER ? "; the first: " : "", st == DS_ERR_SOLVER ? ce.msg : "");
}

/* One batch command's state: the design, its outputs, the grid and the
 * rows (batch_main's steps below share it). */
typedef struct batch_job {
    const cli_options *o;
    FILE *out, *err;
    design d;
    diag e;
    run_design_info info;       /* what the design says of itself, once     */
    /* the texts printed: the design's (rows of designs of their own: the
     * rows'), the runs', the notes */
    diag_warnings dw, rw, notes;
    outfile traj, exp;
    int have_traj, have_exp;
    size_t rows;
    study_axis axes[STUDY_MAX_AXES];
    settings_id swept[STUDY_MAX_AXES];
    size_t naxes, nswept;
    size_t case_last;           /* --cases: the last case's index, else 0  */
    study_range answers;        /* --solve's roots, --design-window's value */
    study_solution *sol;
    study_window *win;
    study_search search;
    search_progress sprog;
    row_ctx rc;
    traj_ctx tc;
} batch_job;

/* The design the options name; with --case NAME, the case is the design
 * (--cases: each in turn, in run_rows). */
static ds_status load_design(batch_job *j)
{
    const cli_options *o = j->o;
    ds_status s;
    if ((s = cli_load_design(o, &j->d, &j->e)) != DS_OK)
        return s;
    j->case_last = o->cases ? j->d.ncases : 0;
    if (o->case_name) {
        const design_case *dc = design_find_case(&j->d, o->case_name);
        if (!dc)
            return diag_fail(&j->e, DS_ERR_INPUT, "--case %s: the design has no such case (%zu case%s%s)",
                             o->case_name, j->d.ncases, j->d.ncases == 1 ? "" : "s",
                             j->d.ncases ? ": see --cases" : "");
        size_t ci = (size_t)(dc - j->d.cases) + 1;
        design base = j->d;
        if ((s = tol_case_design(&base, ci, &j->d, &j->e)) != DS_OK)
            return s;
        j->rc.case_name = o->case_name;
    }
    return DS_OK;
}

/* The grid: each --sweep in order, then --rext (the fastest). */
static ds_status grid_axes(batch_job *j)
{
    const cli_options *o = j->o;
    for (size_t k = 0; k < o->n_sweeps; k++) {
        j->axes[j->naxes++] = (study_axis){ o->sweep_key[k], &o->sweep[k] };
        j->swept[j->nswept++] = o->sweep_key[k];
    }
    if (o->n_rext > 1 || (o->n_rext == 1 && o->n_sweeps > 0)) {
        j->axes[j->naxes++] = (study_axis){ S_CIRCUIT_REXT, o->rext };
        if (o->n_sweeps > 0)
            j->swept[j->nswept++] = S_CIRCUIT_REXT;
    }
    return study_sweep_check(&j->d, j->axes, j->naxes, &j->e);
}

/* --trajectory and --export: every output is opened before anything is
 * written. */
static ds_status open_outputs(batch_job *j)
{
    const cli_options *o = j->o;
    ds_status s;
    if (o->trajectory) {
        if ((s = outfile_open(&j->traj, o->trajectory, o->force, &j->e)) != DS_OK)
            return s;
        j->have_traj = 1;
        j->tc.fp = j->traj.fp;
        /* with --sweep, the swept keys' values (SI) tell the runs apart */
        fputs("r_ext_ohm,t_s,theta_deg,omega_deg_s,current_a", j->traj.fp);
        for (size_t k = 0; k < o->n_sweeps; k++)
            fprintf(j->traj.fp, ",%s.%s", settings_table[o->sweep_key[k]].group,
                    settings_table[o->sweep_key[k]].name);
        fputc('\n', j->traj.fp);
        j->tc.nswept = o->n_sweeps;
    }
    /* the export is written now and committed with the trajectory, after
     * the results: no file is committed beside results that could not be
     * written */
    if (o->export_path) {
        if ((s = design_validate(&j->d, &j->e)) != DS_OK
            || (s = outfile_open(&j->exp, o->export_path, o->force, &j->e)) != DS_OK)
            return s;
        j->have_exp = 1;
        /* (with --solve, the solved design is written below) */
        if (!o->solve && (s = design_write(&j->d, j->exp.fp, &j->e)) != DS_OK)
            return s;
    }
    return DS_OK;
}

/* A search that failed (S): stopped part way, it has no answer: a root or
 * a window is only said once the whole range has been scanned. */
static ds_status search_stopped(batch_job *j, ds_status s)
{
    if (s == DS_ERR_INTERRUPTED) {
        char msg[sizeof j->e.msg];
        snprintf(msg, sizeof msg, "%s", j->e.msg);
        diag_fail(&j->e, s, "%s: %s %s; no answer (%s is only given from the whole scan)%s", progress_signal_word(),
                  j->sprog.what, msg,
                  j->o->solve ? "a root" : "a window", j->have_exp ? "; the export is not written" : "");
    }
    return s;
}

/* --solve: the roots are the rows (an axis along --for). */
static ds_status solve_first(batch_job *j)
{
    const cli_options *o = j->o;
    study_solution *sol;
    char why[2048];
    ds_status s;
    if (!(sol = j->sol = malloc(sizeof *j->sol)))
        return diag_fail(&j->e, DS_ERR_NOMEM, "out of memory");
    if ((s = study_solve(&j->d, o->target, &j->search, sol, &j->e)) != DS_OK)
        return search_stopped(j, s);
    if (sol->nroots == 0 && sol->n_defined == 0 && (size_t)sol->solver_failures >= sol->n_undefined)
        return all_failed(&j->d, &j->search, "--solve", &j->e);
    if (sol->nroots == 0) {
        study_solution_explain(sol, o->target, &j->search, why, sizeof why);
        return diag_fail(&j->e, DS_ERR_INPUT, "%s", why);
    }
    for (size_t k = 0; k < sol->nroots; k++)
        j->answers.list[j->answers.n++] = sol->x[k];
    if (o->export_path && (s = export_solved(&j->d, o, sol, j->exp.fp, &j->e)) != DS_OK)
        return s;
    j->axes[j->naxes++] = (study_axis){ o->for_key, &j->answers };
    j->rc.target = o->target;
    j->rc.solved_key = o->for_key;
    j->rc.solved_res = sol->res;
    j->rc.cols.solved = 1;
    return DS_OK;
}

/* --design-window: the recommended value is the row (none without a
 * window, said why). */
static ds_status window_first(batch_job *j)
{
    study_window *win;
    ds_status s;
    if (!(win = j->win = malloc(sizeof *j->win)))
        return diag_fail(&j->e, DS_ERR_NOMEM, "out of memory");
    if ((s = study_design_window(&j->d, &j->search, win, &j->e)) != DS_OK)
        return search_stopped(j, s);
    if (win->nwindows == 0 && win->solver_failures >= (j->search.scan < 2 ? 2 : j->search.scan))
        return all_failed(&j->d, &j->search, "--design-window", &j->e);
    if (win->nwindows == 0) {
        char why[2048];
        study_window_explain(win, &j->search, why, sizeof why);
        fprintf(j->err, "deploysim: %s\n", why);
    } else {
        j->answers.list[j->answers.n++] = win->recommended;
    }
    j->axes[j->naxes++] = (study_axis){ j->o->for_key, &j->answers };
    j->rc.window = win;
    return DS_OK;
}

/* --solve and --design-window search first; their answers are the rows. */
static ds_status search_first(batch_job *j)
{
    const cli_options *o = j->o;
    j->sprog = (search_progress){ o->solve ? "--solve" : "--design-window", o->quiet ? NULL : j->err, 0 };
    if (!o->solve && !o->design_window)
        return DS_OK;
    study_search_default(&j->d, o->for_key, &j->search);
    j->search.progress = search_progress_fn;
    j->search.progress_user = &j->sprog;
    if (o->has_within) {
        j->search.from = o->within_from;
        j->search.to = o->within_to;
    }
    j->answers.kind = STUDY_RANGE_LIST;
    j->answers.list = malloc(STUDY_MAX_ROOTS * sizeof *j->answers.list);
    if (!j->answers.list)
        return diag_fail(&j->e, DS_ERR_NOMEM, "out of memory");
    return o->solve ? solve_first(j) : window_first(j);
}

/* The rows' context (where they go, their columns, the texts of rows that
 * run designs of their own) and the table's head. */
static ds_status rows_begin(batch_job *j)
{
    const cli_options *o = j->o;
    row_ctx *rc = &j->rc;
    ds_status s;
    rc->out = j->out;
    rc->err = j->err;
    rc->format = o->format;
    rc->cases = o->cases;
    rc->per_row = o->cases;
    for (size_t k = 0; k < j->naxes; k++)
        rc->per_row |= j->axes[k].key != S_CIRCUIT_REXT;
    if (rc->per_row) {
        rc->acc_dw = calloc(1, sizeof *rc->acc_dw);
        rc->acc_notes = calloc(1, sizeof *rc->acc_notes);
        if (!rc->acc_dw || !rc->acc_notes)
            return diag_fail(&j->e, DS_ERR_NOMEM, "out of memory");
    }
    rc->dw = &j->dw;
    rc->notes = &j->notes;
    rc->rw = &j->rw;
    rc->tc = &j->tc;
    int solved = rc->cols.solved, window = rc->window != NULL;
    report_columns_for(&rc->cols, &j->d, j->swept, j->nswept);
    if (o->cases && (s = report_columns_add_cases(&rc->cols, &j->d, 0, j->case_last, &j->e)) != DS_OK)
        return s;
    rc->cols.solved = solved;
    rc->cols.window = window;
    rc->cols.cased = o->cases || o->case_name;
    if (j->win && o->format == REPORT_JSON)
        report_window(j->out, o->format, j->win, &j->search, &j->d, o->case_name);
    report_begin_cols(j->out, o->format, j->d.path, &rc->cols);
    return DS_OK;
}

/* Ctrl-C during the rows: the runs done are printed; a partial trajectory
 * is not kept.  Returns the exit status. */
static int rows_stopped(batch_job *j)
{
    const cli_options *o = j->o;
    rows_texts(&j->rc, &j->dw, &j->notes);
    report_end(j->out, j->err, o->format, o->quiet, &j->dw, &j->rw, &j->notes);
    fflush(j->out);
    diag_fail(&j->e, DS_ERR_INPUT, "%s: %zu of %zu runs done%s", progress_signal_word(), j->rc.done, j->rc.runs,
              j->have_traj ? "; the trajectory is not written" : j->have_exp ? "; the export is not written" : "");
    if (j->have_traj) {
        j->have_traj = 0;
        outfile_abort(&j->traj);
    }
    if (j->have_exp) {
        j->have_exp = 0;
        outfile_abort(&j->exp);
    }
    fprintf(j->err, "deploysim: %s\n", j->e.msg);
    return progress_exit_status();
}

/* The rows: the grid, with --cases the nominal design's, then each
 * case's.  *STOPPED: a signal stopped them (said: rows_stopped). */
static ds_status run_rows(batch_job *j, int *stopped)
{
    const cli_options *o = j->o;
    row_ctx *rc = &j->rc;
    ds_status s;
    *stopped = 0;
    if (j->win && j->win->nwindows == 0)
        return DS_OK;
    /* without a trajectory, a sample at each accepted step only for the
     * progress line and Ctrl-C: a fine time grid cost 8x the solve per
     * row (bench/bench_sweep) */
    rc->max_time = design_get(&j->d, S_SIM_MAX_TIME);
    rc->runs = 1;
    for (size_t k = 0; k < j->naxes; k++)
        rc->runs *= j->axes[k].range->n;
    rc->runs *= o->cases ? j->case_last + 1 : 1;
    double dt = j->have_traj ? o->trajectory_dt : 0.0;
    study_sweep_opts so = { dt, write_sample, &j->tc, before_row, MODEL_AUTO };
    progress_runs(rc->runs);
    if (!o->cases) {
        s = study_sweep(&j->d, j->axes, j->naxes, &so, emit_row, rc, &j->e);
    } else {
        /* --cases: the nominal design, then each case, each over the R_ext */
        design *dc = malloc(sizeof *dc);
        s = dc ? DS_OK : diag_fail(&j->e, DS_ERR_NOMEM, "out of memory");
        for (size_t ci = 0; ci <= j->case_last && s == DS_OK && !progress_interrupted(); ci++) {
            if ((s = tol_case_design(&j->d, ci, dc, &j->e)) != DS_OK)
                break;
            rc->case_name = tol_case_name(&j->d, ci);
            s = study_sweep(dc, j->axes, j->naxes, &so, emit_row, rc, &j->e);
        }
        free(dc);
    }
    progress_run_end();
    if (progress_interrupted()) {
        *stopped = 1;
        return DS_OK;
    }
    if (s != DS_OK) {
        if (j->have_traj && j->rows > (size_t)TRAJECTORY_ROWS_MAX)
            s = diag_fail(&j->e, DS_ERR_INPUT, "%s: more than %.0e rows; give a larger --trajectory-dt "
                          "(now %g s)", o->trajectory, TRAJECTORY_ROWS_MAX, o->trajectory_dt);
        else if (j->have_traj && ferror(j->traj.fp))
            s = diag_fail(&j->e, DS_ERR_IO, "%s: %s", o->trajectory, strerror(errno ? errno : EIO));
        else if (ferror(j->out))
            s = diag_write_failed(&j->e, j->out, "the results");
    }
    return s;
}

/* --solve's text: each root and what it gives. */
static void print_solved(FILE *out, const cli_options *o, const study_solution *sol)
{
    double kf, qf;
    const char *ku = study_key_unit(o->for_key, &kf);
    const char *qu = run_quantity_unit(o->target->q, &qf);
    for (size_t k = 0; k < sol->nroots; k++)
        fprintf(out, "solved: %s.%s = %.10g%s%s gives %s = %.10g%s%s (residual %.3g%s%s)\n",
                settings_table[o->for_key].group, settings_table[o->for_key].name, sol->x[k] / kf,
                ku[0] ? " " : "", ku, run_quantity_name(o->target->q), o->target->value / qf,
                qu[0] ? " " : "", qu, sol->residual[k] / qf, qu[0] ? " " : "", qu);
}

/* After the rows: the window's and the solve's text, the closing notes
 * and warnings; then the files (plot, report, export, trajectory), none
 * committed beside results that could not be written. */
static ds_status rows_end(batch_job *j)
{
    const cli_options *o = j->o;
    FILE *out = j->out, *err = j->err;
    ds_status s;
    if (j->win && o->format == REPORT_TEXT)
        report_window(out, o->format, j->win, &j->search, &j->d, o->case_name);
    if (j->sol && o->format == REPORT_TEXT)
        print_solved(out, o, j->sol);
    rows_texts(&j->rc, &j->dw, &j->notes);
    progress_run_end(); /* the diagnostics below go where the line was */
    report_end(out, err, o->format, o->quiet, &j->dw, &j->rw, &j->notes);
    if (j->rc.target && j->rc.worst_residual_rel > 1e-6)
        fprintf(err, "deploysim: warning: the solved value misses the target by %.3g of it; "
                "tighten simulation.rtol (now %g)\n", j->rc.worst_residual_rel, design_get(&j->d, S_SIM_RTOL));
    if (fflush(out) != 0 || ferror(out))
        return diag_write_failed(&j->e, out, "the results");
    if ((s = batch_files_write(o, &j->d, &j->e)) != DS_OK)
        return s;
    if (j->have_exp) {
        j->have_exp = 0;
        if ((s = outfile_commit(&j->exp, &j->e)) != DS_OK)
            return s;
    }
    if (j->have_traj) {
        j->have_traj = 0;
        if ((s = outfile_commit(&j->traj, &j->e)) != DS_OK)
            return s;
    }
    return DS_OK;
}

int batch_main(const cli_options *o, FILE *out, FILE *err)
{
    batch_job *j = calloc(1, sizeof *j);
    int status = 0, stopped = 0;
    ds_status s;
    if (!j) {
        fprintf(err, "deploysim: out of memory\n");
        return diag_exit_code(DS_ERR_NOMEM);
    }
    j->o = o;
    j->out = out;
    j->err = err;
    j->tc = (traj_ctx){ NULL, 0.0, &j->rows, 0, { 0 }, -1, 0 };
    if ((s = load_design(j)) != DS_OK)
        goto fail;
    /* --plot's and --report's files are refused now, not after the runs */
    if ((s = batch_files_check(o, &j->d, &j->e)) != DS_OK || (s = grid_axes(j)) != DS_OK
        || (s = open_outputs(j)) != DS_OK)
        goto fail;
    run_design_info_make(&j->d, NULL, &j->info);
    run_result_texts(&j->info, NULL, &j->dw, NULL, &j->notes);

    /* the signals that stop work, and the progress line, from here on */
    progress_begin(!o->quiet && isatty(fileno(err)) ? err : NULL, 0);
    if ((s = search_first(j)) != DS_OK || (s = rows_begin(j)) != DS_OK || (s = run_rows(j, &stopped)) != DS_OK)
        goto fail;
    if (stopped) {
        status = rows_stopped(j);
        goto cleanup;
    }
    if ((s = rows_end(j)) != DS_OK)
        goto fail;
    status = j->rc.solver_failed ? diag_exit_code(DS_ERR_SOLVER) : 0;
    goto cleanup;
fail:
    if (j->have_traj)
        outfile_abort(&j->traj);
    if (j->have_exp)
        outfile_abort(&j->exp);
    status = diag_report(err, s, &j->e);
cleanup:
    progress_end();
    free(j->rc.acc_dw);
    free(j->rc.acc_notes);
    study_range_free(&j->answers);
    free(j->sol);
    free(j->win);
    free(j);
    return status;
}

/* ---- --list-presets ---------------------------------------------------------- */

int batch_list_presets(const cli_options *o, FILE *out, FILE *err)
{
    preset_info *list = NULL;
    size_t n = 0;
    diag e = { "" };
    int status = 0;
    ds_status s = preset_list(o->list_kind, o->design_path ? o->design_path : "", &list, &n, &e);
    if (s != DS_OK) {
        fprintf(err, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    if (o->format == REPORT_TEXT)
        fprintf(out, "%-26s %-9s %-32s %s\n", "name", "kind", "title", "key figures");
    for (size_t k = 0; k < n; k++) {
        const preset_info *p = &list[k];
        if (p->error[0]) {
            fprintf(err, "deploysim: %s preset %s: %s\n", preset_kind_name(p->kind), p->name, p->error);
            status = 2;
            continue;
        }
        if (o->format == REPORT_JSON) {
            fputs("{\"name\":", out);
            report_json_string(out, p->name);
            fprintf(out, ",\"kind\":\"%s\",\"path\":", preset_kind_name(p->kind));
            report_json_string(out, p->path);
            fputs(",\"title\":", out);
            report_json_string(out, p->title);
            fputs(",\"source\":", out);
            report_json_string(out, p->source);
            /* the key figures; one the preset does not give is null (JSON
             * has no NaN) */
            static const char *const figs[][4] = {
                [PRESET_MOTOR] = { "terminal_resistance_ohm", "torque_constant_n_m_a", "inductance_h",
                                   "rotor_inertia_kg_m2" },
                [PRESET_GEARHEAD] = { "ratio", "efficiency", "backdrive_efficiency", NULL },
                [PRESET_PANEL] = { "inertia_kg_m2", "mass_kg", "hinge_friction_n_m_s_rad", NULL },
            };
            for (int j = 0; j < 4 && figs[p->kind][j]; j++) {
                fprintf(out, ",\"%s\":", figs[p->kind][j]);
                if (isfinite(p->fig[j]))
                    fprintf(out, "%.10g", p->fig[j]);
                else
                    fputs("null", out);
            }
            fputs("}\n", out);
            continue;
        }
        /* the title and source as a terminal shows them (utf8.h): the title
         * cut at 32 bytes between characters and escapes */
        char figs[160], title[33], source[UTF8_ESCAPED_MAX(sizeof p->source)];
        preset_figures_text(p, figs, sizeof figs);
        fprintf(out, "%-26s %-9s %-32s %s\n", p->name, preset_kind_name(p->kind),
                utf8_escape(p->title, title, sizeof title), figs);
        if (p->source[0])
            fprintf(out, "%-26s %-9s source: %s\n", "", "", utf8_escape(p->source, source, sizeof source));
    }
    free(list);
    /* a closed pipe or a full disk is an error, not a listing */
    if (fflush(out) != 0 || ferror(out))
        return diag_report(err, diag_write_failed(&e, out, "the listing"), &e);
    return status;
}

/* ---- --list-cases ------------------------------------------------------------ */

int batch_list_cases(const cli_options *o, FILE *out, FILE *err)
{
    static design d; /* large: keep it off the stack */
    diag e = { "" };
    ds_status s = cli_load_design(o, &d, &e);
    if (s != DS_OK)
        return diag_report(err, s, &e);
    for (size_t k = 0; k < d.ncases; k++) {
        const design_case *c = &d.cases[k];
        if (o->format != REPORT_JSON) {
            fprintf(out, "%s\n", c->name);
            continue;
        }
        fputs("{\"case\":", out);
        report_json_string(out, c->name);
        fputs(",\"sets\":{", out);
        for (size_t j = 0; j < c->n; j++) {
            char key[96];
            fprintf(out, "%s\"%s\":%.10g", j ? "," : "", design_key_name(c->o[j].key, key), c->o[j].value);
        }
        fputs("}}\n", out);
    }
    if (fflush(out) != 0 || ferror(out))
        return diag_report(err, diag_write_failed(&e, out, "the listing"), &e);
    return 0;
}
