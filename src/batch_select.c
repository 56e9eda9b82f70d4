/* SPDX-License-Identifier: MIT */
/* batch_select: --select in batch mode (include/batch_select.h). */
#include "batch_select.h"

#include <math.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

#include "batch_files.h"
#include "cpus.h"
#include "design_edit.h"
#include "design_write.h"
#include "model.h"
#include "outfile.h"
#include "progress.h"
#include "report.h"
#include "run.h"
#include "select.h"
#include "selreport.h"

/* The progress line (a terminal only, not with --quiet) and the stop a
 * signal asks for: after each row, and inside a run (the model's stop hook,
 * handed to the trade's workers). */
static int sel_progress(size_t done, size_t total, size_t runs, void *user)
{
    (void)user;
    if (progress_study_due())
        progress_study("--select: %zu of %zu combinations judged, %zu runs", done, total, runs);
    return progress_interrupted();
}

static int sel_stop(double t, void *user)
{
    (void)t;
    (void)user;
    return progress_interrupted();
}

/* --pick N --export FILE: row ROW's design written as an edit of the
 * user's design file (only the changed lines rewritten, comments, units
 * and @include lines kept, as the screen's w keeps them), or in the
 * generated form when there is no file or it cannot be edited into the
 * row's design at FILE (a warning says why). */
static ds_status export_row(const design *d, const sel_row *row, const cli_options *o, outfile *exp,
                            diag_warnings *notes, diag_warnings *dw, diag *e)
{
    static design w; /* large: off the stack */
    ds_status s;
    int nch = 0;
    diag ee = { "" };
    if ((s = sel_row_design(d, row, &w, e)) != DS_OK)
        return s;
    if (d->path[0]) {
        s = design_edit_copy(&w, d->path, o->export_path, exp->fp, &nch, &ee);
        if (s == DS_OK) {
            diag_warn(notes, "--export %s: row %llu's design (%s + %s, %g:1, R_ext %.6g ohm) as an edit of %s: "
                      "%d value%s changed, its comments, units and @include lines kept", o->export_path, o->pick,
                      row->motor, row->gearhead, row->ratio, row->r_ext, d->path, nch, nch == 1 ? "" : "s");
            return DS_OK;
        }
        if (s != DS_ERR_INPUT && s != DS_ERR_IO)
            return diag_fail(e, s, "%s", ee.msg);
        diag_warn(dw, "--export %s: written in the generated form, %s's comments not kept: %s", o->export_path,
                  d->path, ee.msg);
    }
    return design_write(&w, exp->fp, e);
}

/* The user's own words (WORDS: 2 CLI_MAX_SETS + 8), for the rows'
 * commands: the design file, --set, --model, --solver.  Returns their
 * count. */
static size_t user_words(const cli_options *o, const char **words)
{
    size_t nw = 0;
    if (o->design_path)
        words[nw++] = o->design_path;
    for (size_t k = 0; k < o->n_sets; k++) {
        words[nw++] = "--set";
        words[nw++] = o->sets[k];
    }
    if (o->model) {
        words[nw++] = "--model";
        words[nw++] = o->model;
    }
    if (o->solver) {
        words[nw++] = "--solver";
        words[nw++] = o->solver;
    }
    return nw;
}

/* The trade's NOTES (and DW, or ERR outside the text format): what was not
 * judged, what a rigid latch cannot say. */
static void trade_notes(const cli_options *o, const sel_table *t, diag_warnings *notes, diag_warnings *dw,
                        FILE *err)
{
    size_t np = 0, nf = 0, nu = 0;
    for (size_t k = 0; k < t->n; k++) {
        np += t->rows[k].verdict == SEL_PASSES;
        nf += t->rows[k].verdict == SEL_FAILS;
        nu += t->rows[k].verdict == SEL_UNREACHABLE;
    }
    diag_warn(notes, "--select: %zu combination%s: %zu pass%s, %zu fail, %zu unreachable at R_ext = 0 (%zu runs)",
              t->n, t->n == 1 ? "" : "s", np, np == 1 ? "es" : "", nf, nu, t->runs);
    if (isfinite(t->need_from))
        diag_warn(notes, "--select: the requirements need a damping of %.4g .. %.4g N m s/rad at the gear output "
                  "(the design window over gearbox.viscous_friction with the motor open-circuited): a combination "
                  "whose c0 is well below %.4g cannot reach them", t->need_from, t->need_to, t->need_from);
    else
        diag_warn(notes, "--select: no damping at the gear output alone meets the requirements (%.300s)", t->need_why);
    if (t->n > 0 && t->rows[0].rigid)
        diag_warn(notes, "--select: the latch is rigid (latch.stiffness = 0): a rigid latch has no lock-up figure, "
                  "so no row is judged against the gearhead's rated_torque or peak_torque");
    /* a gearhead (member) without an efficiency is judged lossless */
    {
        char names[256] = "";
        size_t nl = 0;
        for (size_t k = 0; k < t->n; k++) {
            const sel_row *r = &t->rows[k];
            if (r->eta_given || strstr(names, r->gearhead))
                continue;
            size_t len = strlen(names);
            snprintf(names + len, sizeof names - len, "%s%s", nl++ ? ", " : "", r->gearhead);
        }
        if (nl)
            diag_warn(notes, "--select: %s give%s no efficiency for some or all of %s ratios: those rows "
                      "are judged lossless (gearbox.efficiency 1), the most damping the gear could give",
                      names, nl == 1 ? "s" : "", nl == 1 ? "its" : "their");
    }
    /* a preset left out is said in every format: JSON and CSV rows cannot carry it */
    for (size_t k = 0; k < t->nskip; k++) {
        if (o->format == REPORT_TEXT)
            diag_warn(dw, "--select: preset %s is not judged: %s", t->skip[k].name, t->skip[k].why);
        else
            fprintf(err, "deploysim: warning: --select: preset %s is not judged: %s\n", t->skip[k].name,
                    t->skip[k].why);
    }
}

/* --report with --select: the report with the trade's section (Markdown,
 * selreport_markdown) carrying the notes and the presets left out (ALL). */
static ds_status write_report(const cli_options *o, const design *d, const sel_table *t, const sel_opts *so,
                              const char **words, size_t nw, const diag_warnings *all, diag *e)
{
    const char *cases[DESIGN_CASES_MAX];
    for (size_t k = 0; k < d->ncases; k++)
        cases[k] = d->cases[k].name;
    char *md = NULL;
    size_t mdlen = 0;
    FILE *mem = open_memstream(&md, &mdlen);
    if (!mem)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    selreport_markdown(mem, t, so, words, nw, cases, d->ncases, all);
    if (fclose(mem) != 0) {
        free(md);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    ds_status s = batch_files_write_trade(o, d, md, e);
    free(md);
    return s;
}

int batch_select_main(const cli_options *o, FILE *out, FILE *err)
{
    static design d; /* large: off the stack */
    diag e = { "" };
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    sel_table t = { 0 };
    outfile exp = { 0 };
    int have_exp = 0, stopped = 0;
    char stop_msg[sizeof e.msg];
    ds_status s;
    const char *words[2 * CLI_MAX_SETS + 8];
    size_t nw = 0;

    if ((s = cli_load_design(o, &d, &e)) != DS_OK)
        goto fail;
    sel_opts so = { o->motors, o->gearheads, SEL_RANK_WINDOW, o->threads ? o->threads : cpus_threads(64),
                    sel_progress, NULL };
    if (o->rank && sel_rank_parse(o->rank, &so.rank) != 0) {
        s = diag_fail(&e, DS_ERR_INPUT, "--rank %s: expected window, margin, gear_torque or mass", o->rank);
        goto fail;
    }
    /* --report's files are refused before the trade's runs, not after them */
    if ((s = batch_files_check(o, &d, &e)) != DS_OK)
        goto fail;
    if (o->export_path) {
        if ((s = outfile_open(&exp, o->export_path, o->force, &e)) != DS_OK)
            goto fail;
        have_exp = 1;
    }
    progress_begin(!o->quiet && isatty(fileno(err)) ? err : NULL, 0);
    model_stop_set((model_stop){ sel_stop, NULL });
    s = sel_run(&d, &so, &t, &e);
    model_stop_set((model_stop){ NULL, NULL });
    progress_run_end(); /* what follows goes where the line was */
    if (s == DS_ERR_INTERRUPTED) {
        stopped = 1;
        snprintf(stop_msg, sizeof stop_msg, "%s", e.msg);
    } else if (s != DS_OK) {
        goto fail;
    }
    if (!stopped && o->pick && o->pick > t.n) {
        s = diag_fail(&e, DS_ERR_INPUT, "--pick %llu: the table has %zu row%s", o->pick, t.n, t.n == 1 ? "" : "s");
        goto fail;
    }
    /* the user's own words, for the rows' commands */
    nw = user_words(o, words);
    const char *cases[DESIGN_CASES_MAX];
    for (size_t k = 0; k < d.ncases; k++)
        cases[k] = d.cases[k].name;
    selreport_table(out, o->format, &t, words, nw, cases, d.ncases);

    if (stopped) {
        /* the rows judged are printed; nothing is written beside them */
        fflush(out);
        s = diag_fail(&e, DS_ERR_INTERRUPTED, "%s: %s; %s%s%s", progress_signal_word(), stop_msg,
                      t.n ? "the table above holds those, ranked among themselves" : "no row was judged",
                      o->export_path ? "; the export is not written" : "",
                      o->report_path ? "; the report is not written" : "");
        goto fail;
    }
    trade_notes(o, &t, &notes, &dw, err);
    if (o->pick && (s = export_row(&d, &t.rows[o->pick - 1], o, &exp, &notes, &dw, &e)) != DS_OK)
        goto fail;
    /* the report's section carries the notes and the presets left out */
    static diag_warnings all;
    all = notes;
    for (size_t k = 0; k < t.nskip; k++)
        diag_warn(&all, "--select: preset %s is not judged: %s", t.skip[k].name, t.skip[k].why);
    report_end(out, err, o->format, o->quiet, &dw, &rw, &notes);
    if (fflush(out) != 0 || ferror(out)) {
        s = diag_write_failed(&e, out, "the results");
        goto fail;
    }
    if (o->report_path && (s = write_report(o, &d, &t, &so, words, nw, &all, &e)) != DS_OK)
        goto fail;
    if (have_exp) {
        have_exp = 0;
        if ((s = outfile_commit(&exp, &e)) != DS_OK)
            goto fail;
    }
    sel_free(&t);
    progress_end();
    return 0;
fail:
    if (have_exp)
        outfile_abort(&exp);
    sel_free(&t);
    progress_end();
    return diag_report(err, s, &e);
}
