/* SPDX-License-Identifier: MIT */
/* batch_files: --plot and --report after a batch face's runs (see
 * include/batch_files.h). */
#include "batch_files.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "margin.h"
#include "mdreport.h"
#include "outfile.h"
#include "progress.h"
#include "run.h"
#include "sensitivity.h"
#include "study.h"
#include "tornado.h"

ds_status batch_files_rexts(const cli_options *o, const design *d, double *rexts, size_t *nr, diag *e)
{
    *nr = 0;
    if (o->n_rext == 0) {
        rexts[(*nr)++] = design_get(d, S_CIRCUIT_REXT);
        return DS_OK;
    }
    if (o->n_rext > CLI_MAX_FAMILY_REXT) /* (cli_parse refuses them) */
        return diag_fail(e, DS_ERR_INPUT, "--rext: too many values");
    for (size_t k = 0; k < o->n_rext; k++)
        rexts[(*nr)++] = study_range_value(o->rext, k);
    return DS_OK;
}

ds_status batch_files_figure_path(const char *report, const char *suffix, char *path, size_t len,
                                  const char **link, diag *e)
{
    size_t n = strlen(report);
    if (n > 3 && strcmp(report + n - 3, ".md") == 0)
        n -= 3;
    if (n + strlen(suffix) + 1 > len)
        return diag_fail(e, DS_ERR_INPUT, "--report %s: path too long", report);
    memcpy(path, report, n);
    memcpy(path + n, suffix, strlen(suffix) + 1);
    const char *slash = strrchr(path, '/');
    *link = slash ? slash + 1 : path;
    return DS_OK;
}

/* (A report's margins figure counts even where the design sets no margin
 * and it is not written.) */
ds_status batch_files_check_distinct(const cli_options *o, diag *e)
{
    char fig[2][1024], note[2][2100];
    const char *link, *suffix[2] = { "-deployment.svg", "-margins.svg" };
    outfile_name out[7] = {
        { "--export", o->export_path, NULL },      { "--trajectory", o->trajectory, NULL },
        { "--samples-out", o->samples_out, NULL }, { "--plot", o->plot_path, NULL },
        { "--report", o->report_path, NULL },      { "--report", NULL, NULL },
        { "--report", NULL, NULL },
    };
    for (int k = 0; o->report_path && k < 2; k++) {
        ds_status s = batch_files_figure_path(o->report_path, suffix[k], fig[k], sizeof fig[k], &link, e);
        if (s != DS_OK)
            return s;
        snprintf(note[k], sizeof note[k], "%s's figure %s", o->report_path, fig[k]);
        out[5 + k] = (outfile_name){ "--report", fig[k], note[k] };
    }
    return outfile_check_distinct(out, 7, e);
}

/* The report's figures' paths (FAM, MAR: 1024 bytes; "" without
 * --report), whether design D has a margins figure, and the rules between
 * the files' names. */
static ds_status family_files(const cli_options *o, const design *d, char *fam, char *mar, char *tor,
                              const char **fam_link, const char **mar_link, const char **tor_link,
                              int *margin_plot, diag *e)
{
    ds_status st;
    margin_report m;
    margin_from_design(d, &m);
    *margin_plot = isfinite(m.ecss.min) || isfinite(m.nasa.min);
    fam[0] = mar[0] = tor[0] = '\0';
    if (o->report_path) {
        if ((st = batch_files_figure_path(o->report_path, "-deployment.svg", fam, 1024, fam_link, e)) != DS_OK
            || (st = batch_files_figure_path(o->report_path, "-margins.svg", mar, 1024, mar_link, e)) != DS_OK
            || (d->ntol && (st = batch_files_figure_path(o->report_path, "-tornado.svg", tor, 1024, tor_link, e))
                != DS_OK))
            return st;
        if (strcmp(fam, o->report_path) == 0 || strcmp(mar, o->report_path) == 0)
            return diag_fail(e, DS_ERR_INPUT, "--report %s: give a name ending in .md", o->report_path);
        if (o->plot_path && (!strcmp(o->plot_path, fam) || !strcmp(o->plot_path, mar)
                             || !strcmp(o->plot_path, tor) || !strcmp(o->plot_path, o->report_path)))
            return diag_fail(e, DS_ERR_INPUT, "--plot %s: the report writes that file", o->plot_path);
    }
    const char *others[3] = { o->export_path, o->trajectory, NULL };
    for (int k = 0; others[k]; k++)
        if ((o->plot_path && !strcmp(others[k], o->plot_path))
            || (o->report_path && !strcmp(others[k], o->report_path)))
            return diag_fail(e, DS_ERR_INPUT, "%s is named by two outputs", others[k]);
    return DS_OK;
}

ds_status batch_files_check(const cli_options *o, const design *d, diag *e)
{
    char fam[1024], mar[1024], tor[1024];
    const char *fam_link = NULL, *mar_link = NULL, *tor_link = NULL;
    int margin_plot;
    ds_status st;
    if (!o->plot_path && !o->report_path)
        return DS_OK;
    if ((st = family_files(o, d, fam, mar, tor, &fam_link, &mar_link, &tor_link, &margin_plot, e)) != DS_OK)
        return st;
    const char *opt[5] = { "--plot", "--report", "--report", "--report", "--report" };
    const char *path[5] = { o->plot_path, o->report_path, o->report_path ? fam : NULL,
                            o->report_path && margin_plot ? mar : NULL, tor[0] ? tor : NULL };
    for (int k = 0; k < 5; k++) {
        if (path[k] && (st = outfile_check(path[k], o->force, e)) != DS_OK) {
            char why[sizeof e->msg];
            snprintf(why, sizeof why, "%s", e->msg);
            return diag_fail(e, st, "%s %.1000s", opt[k], why);
        }
    }
    return DS_OK;
}

/* The report's progress line, and the stop a signal asks for (progress.h;
 * the face installed the handlers). */
static int report_progress(const char *phase, size_t done, size_t total, void *user)
{
    (void)user;
    if (progress_study_due())
        progress_study("--report: %s, %zu of about %zu runs", phase, done, total > done ? total : done);
    return progress_interrupted();
}

ds_status batch_files_write_at(const cli_options *o, const design *d, const double *rexts, size_t nr,
                               const batch_files_extras *x, diag *e)
{
    outfile f_plot = { 0 }, f_md = { 0 }, f_fam = { 0 }, f_mar = { 0 }, f_tor = { 0 };
    outfile *open_files[5];
    size_t nopen = 0;
    run_case *cases = NULL;
    sens_result *sens = NULL;
    char fam[1024], mar[1024], tor[1024];
    const char *fam_link = NULL, *mar_link = NULL, *tor_link = NULL;
    ds_status st = DS_OK;
    int margin_plot;

    if (!o->plot_path && !o->report_path)
        return DS_OK;
    if ((st = family_files(o, d, fam, mar, tor, &fam_link, &mar_link, &tor_link, &margin_plot, e)) != DS_OK)
        return st;
    /* the report's sensitivities: the design's tolerances, one at a time */
    if (tor[0]) {
        if (!(sens = malloc(sizeof *sens)))
            return diag_fail(e, DS_ERR_NOMEM, "out of memory");
        if ((st = sens_run(d, 0, 0.0, NULL, NULL, sens, e)) != DS_OK) {
            free(sens);
            return st;
        }
    }
    /* the family, with traces */
    if (!(cases = calloc(nr, sizeof *cases)))
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < nr; k++)
        cases[k].r_ext = rexts[k];
    if ((st = run_family(d, NULL, cases, nr, 0.005, e)) != DS_OK)
        goto cleanup;
    size_t failed = 0;
    for (size_t k = 0; k < nr; k++)
        failed += cases[k].status == DS_ERR_SOLVER;
    if (failed == nr) {
        st = diag_fail(e, DS_ERR_SOLVER, "%s: the solver failed at every R_ext of the family; the first: %s",
                       o->plot_path ? "--plot" : "--report", cases[0].error);
        goto cleanup;
    }

    /* every file is opened before any is written, and committed together */
    if (o->plot_path) {
        if ((st = outfile_open(&f_plot, o->plot_path, o->force, e)) != DS_OK)
            goto cleanup;
        open_files[nopen++] = &f_plot;
    }
    if (o->report_path) {
        if ((st = outfile_open(&f_md, o->report_path, o->force, e)) != DS_OK)
            goto cleanup;
        open_files[nopen++] = &f_md;
        if ((st = outfile_open(&f_fam, fam, o->force, e)) != DS_OK)
            goto cleanup;
        open_files[nopen++] = &f_fam;
        if (margin_plot) {
            if ((st = outfile_open(&f_mar, mar, o->force, e)) != DS_OK)
                goto cleanup;
            open_files[nopen++] = &f_mar;
        }
        if (sens) {
            if ((st = outfile_open(&f_tor, tor, o->force, e)) != DS_OK)
                goto cleanup;
            open_files[nopen++] = &f_tor;
        }
    }
    /* a write error names the file (outfile_failed) */
    if (o->plot_path && (st = mdreport_family_svg(f_plot.fp, d, cases, nr, e)) != DS_OK) {
        st = outfile_failed(&f_plot, st, e);
        goto cleanup;
    }
    if (o->report_path) {
        mdreport_input in = { d, cases, nr, x ? x->warnings : NULL, fam_link,
                              margin_plot ? mar_link : NULL, x ? x->calibration : NULL, report_progress, NULL,
                              sens, sens ? tor_link : NULL, x ? x->trade : NULL };
        outfile *f = &f_fam;
        if ((st = mdreport_family_svg(f_fam.fp, d, cases, nr, e)) == DS_OK && margin_plot) {
            f = &f_mar;
            st = mdreport_margin_svg(f_mar.fp, d, e);
        }
        if (st == DS_OK && sens) {
            f = &f_tor;
            st = tornado_svg(f_tor.fp, d, sens, tornado_quantity(sens), NULL, e);
        }
        if (st == DS_OK) {
            f = &f_md;
            st = mdreport_write(f_md.fp, &in, e);
        }
        if (st == DS_ERR_INTERRUPTED) {
            char msg[sizeof e->msg];
            snprintf(msg, sizeof msg, "%s", e->msg);
            diag_fail(e, st, "%s: --report stopped (%s); the report and its figures are not written%s",
                      progress_signal_word(), msg, o->plot_path ? ", nor the plot" : "");
            goto cleanup;
        }
        if (st != DS_OK) {
            st = outfile_failed(f, st, e);
            goto cleanup;
        }
    }
    while (nopen > 0) {
        outfile *f = open_files[0];
        memmove(open_files, open_files + 1, --nopen * sizeof *open_files);
        if ((st = outfile_commit(f, e)) != DS_OK)
            goto cleanup;
    }
cleanup:
    for (size_t k = 0; k < nopen; k++)
        outfile_abort(open_files[k]);
    for (size_t k = 0; cases && k < nr; k++)
        run_trace_free(&cases[k].trace);
    free(cases);
    free(sens);
    return st;
}

ds_status batch_files_write(const cli_options *o, const design *d, diag *e)
{
    return batch_files_write_trade(o, d, NULL, e);
}

ds_status batch_files_write_trade(const cli_options *o, const design *d, const char *trade, diag *e)
{
    double rexts[CLI_MAX_FAMILY_REXT];
    size_t nr = 0;
    batch_files_extras x = { NULL, NULL, trade };
    if (!o->plot_path && !o->report_path)
        return DS_OK;
    ds_status s = batch_files_rexts(o, d, rexts, &nr, e);
    if (s != DS_OK)
        return s;
    return batch_files_write_at(o, d, rexts, nr, &x, e);
}
