/* SPDX-License-Identifier: MIT */
/* batch_tol: the batch faces of the tolerance studies: --worst-case (one
 * row per worst case, in the usual row schema with "worst_case" and
 * "values"), --monte-carlo (a summary, optionally per-sample rows) and
 * --summarize (the summary of sample files). */
#include "batch_tol.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cpus.h"
#include "mcrank.h"
#include "mc_file.h"
#include "mc_print.h"
#include "montecarlo.h"
#include "outfile.h"
#include "progress.h"
#include "sensitivity.h"
#include "sensreport.h"
#include "tolerance.h"
#include "tornado.h"
#include "utf8.h"

/* The case range the options ask for: every case, or the one --case names. */
static ds_status case_range(const cli_options *o, const design *d, size_t *first, size_t *last, diag *e)
{
    *first = 0;
    *last = d->ncases;
    if (!o->case_name)
        return DS_OK;
    const design_case *c = design_find_case(d, o->case_name);
    if (!c)
        return diag_fail(e, DS_ERR_INPUT, "--case %s: the design has no such case", o->case_name);
    *first = *last = (size_t)(c - d->cases) + 1;
    return DS_OK;
}

/* What the design of worst case ONE of design AT says of itself (its
 * warnings and notes), in INFO; ROW is scratch. */
static ds_status worst_row_info(const design *at, const tol_worst_one *one, design *row, run_design_info *info,
                                diag *e)
{
    ds_status st = tol_worst_design(at, one, row, e);
    if (st == DS_OK)
        run_design_info_make(row, &one->run.margins, info);
    return st;
}

/* The worst-case search's progress line ("--worst-case: R_ext 2 of 5:
 * 812 of about 4100 runs") and the stop a signal asks for. */
typedef struct wc_progress_ctx {
    const char *what;           /* "--worst-case", "the motorisation margin's worst case" */
    size_t j, nr;               /* the --rext value being searched, of how many */
} wc_progress_ctx;

static int wc_progress(size_t done, size_t total, void *user)
{
    const wc_progress_ctx *c = user;
    if (progress_study_due()) {
        char at[64] = "";
        if (c->nr > 1)
            snprintf(at, sizeof at, " R_ext %zu of %zu:", c->j + 1, c->nr);
        progress_study("%s:%s %zu of about %zu runs", c->what, at, done, total > done ? total : done);
    }
    return progress_interrupted();
}

static ds_status worst_case(const cli_options *o, const design *d, FILE *out, diag *e)
{
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    report_columns cols;
    size_t first, last;
    ds_status st = case_range(o, d, &first, &last, e);
    tol_worst *w = malloc(sizeof *w);
    design *at = malloc(sizeof *at), *row = malloc(sizeof *row);
    run_design_info *info = malloc(sizeof *info); /* the design's, then each row's */
    tol_memo *memo = tol_memo_new(); /* NULL: none, every run again */
    tol_threads_set(o->threads); /* 0: every CPU */
    run_texts *acc_dw = calloc(1, sizeof *acc_dw), *acc_notes = calloc(1, sizeof *acc_notes);
    if (!w || !at || !row || !info || !acc_dw || !acc_notes) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    if (st != DS_OK)
        goto cleanup;
    if (d->ntol == 0) {
        st = diag_fail(e, DS_ERR_INPUT, "--worst-case: the design has no tolerances (give tolerances = { ... }; "
                       "or --set tolerances.spring.stiffness=\"10 %%\")");
        goto cleanup;
    }
    run_design_info_make(d, NULL, info);
    run_result_texts(info, NULL, &dw, NULL, &notes);
    report_columns_for(&cols, d, NULL, 0);
    if ((st = report_columns_add_cases(&cols, d, first, last, e)) != DS_OK)
        goto cleanup;
    cols.cased = 1;
    cols.worst = 1;
    cols.nvalues = d->ntol;
    for (size_t k = 0; k < d->ntol; k++)
        cols.value_key[k] = d->tol[k].key;
    size_t nr = o->n_rext > 1 ? o->n_rext : 1;
    for (size_t j = 0; j < nr; j++) {
        *at = *d;
        if (o->n_rext > 1 && (st = design_set_value(at, S_CIRCUIT_REXT, study_range_value(o->rext, j), "--rext",
                                                    e)) != DS_OK)
            goto cleanup;
        wc_progress_ctx pc = { "--worst-case", j, nr };
        if ((st = tol_worst_case_memo(at, first, last, wc_progress, &pc, nr == 1 ? memo : NULL, w, e)) != DS_OK) {
            if (st == DS_ERR_INTERRUPTED) {
                /* the R_ext values searched are printed; this one has no answer */
                char msg[sizeof e->msg];
                snprintf(msg, sizeof msg, "%s", e->msg);
                if (j > 0) {
                    progress_run_end();
                    report_end(out, stderr, o->format, o->quiet, &dw, &rw, &notes);
                }
                diag_fail(e, st, "%s: %s; no worst case for %s (a worst case needs every corner and the "
                          "search inside the box)%s", progress_signal_word(), msg,
                          nr > 1 ? "this R_ext" : "the design", j > 0 ? "; the rows above are the R_ext "
                          "values done" : "");
            }
            goto cleanup;
        }
        /* the header after the first search: a band that leaves its key's
         * range (exit 2) prints nothing */
        if (j == 0)
            report_begin_cols(out, o->format, d->path, &cols);
        /* each goal's worst over the cases, then (cases with requirements of
           their own) the cases' own worst cases that fail where those pass */
        for (size_t i = 0; i < tol_worst_rows(w); i++) {
            const tol_worst_one *one = tol_worst_row(w, i);
            int g = (int)one->goal;
            report_extra x;
            if (!one->found)
                continue;
            memset(&x, 0, sizeof x);
            x.reqs = cols.nreq ? &one->run.reqs : NULL;
            x.case_name = tol_case_name(d, one->case_index);
            x.worst_case = tol_goal_name((tol_goal)g);
            x.worst_method = one->method;
            memcpy(x.values, one->values, d->ntol * sizeof *x.values);
            /* the row's own design (its case, its corner): its warnings and notes */
            char ctx[160];
            snprintf(ctx, sizeof ctx, "case %s, %s", x.case_name, x.worst_case);
            if ((st = worst_row_info(at, one, row, info, e)) != DS_OK)
                goto cleanup;
            run_texts_add(acc_dw, &info->warnings, ctx);
            run_texts_add(acc_notes, &info->notes, ctx);
            report_run_ex(out, o->format, &one->run, &info->warnings, &info->notes, &cols, &x);
            diag_warnings one_w = { 0 };
            run_result_texts(NULL, &one->run, NULL, &one_w, NULL);
            diag_warn_append(&rw, &one_w, ctx);
        }
        if (o->format == REPORT_TEXT) {
            for (size_t i = 0; i < tol_worst_rows(w); i++) {
                const tol_worst_one *one = tol_worst_row(w, i);
                int g = (int)one->goal;
                if (!one->found)
                    continue;
                fprintf(out, "%s (%s):", tol_goal_name((tol_goal)g), tol_case_name(d, one->case_index));
                for (size_t k = 0; k < d->ntol; k++) {
                    double f;
                    const char *u = study_key_unit(d->tol[k].key, &f);
                    fprintf(out, "%s %s.%s = %.6g%s%s", k ? "," : "", settings_table[d->tol[k].key].group,
                            settings_table[d->tol[k].key].name, one->values[k] / f, u[0] ? " " : "", u);
                }
                fputc('\n', out);
            }
            char how[512];
            tol_worst_describe(w, how, sizeof how);
            fprintf(out, "worst case: %s\n", how);
            int fails, judged;
            tol_worst_verdict(at, w, &fails, &judged, how, sizeof how);
            fprintf(out, "verdict: %s\n", how);
        }
        for (int g = 0; g < TOL_GOALS; g++) {
            char why[1024];
            tol_worst_warning(at, w, (tol_goal)g, why, sizeof why);
            if (why[0])
                diag_warn(&rw, "%s", why);
        }
    }
    wc_progress_ctx mpc = { "--worst-case: the motorisation margin's", 0, 1 };
    /* (the memo holds the runs of the search above when it was of D itself:
       one R_ext, the design's) */
    if ((st = tol_margin_below_zero(d, first, last, wc_progress, &mpc, memo, w, &rw, e)) != DS_OK) {
        if (st == DS_ERR_INTERRUPTED) {
            char msg[sizeof e->msg];
            snprintf(msg, sizeof msg, "%s", e->msg);
            progress_run_end(); /* the diagnostics below go where the line was */
            report_end(out, stderr, o->format, o->quiet, &dw, &rw, &notes);
            diag_fail(e, st, "%s: %s, the search for a motorisation margin below 0; the worst cases above are "
                      "complete", progress_signal_word(), msg);
        }
        goto cleanup;
    }
    if (!w->exhaustive && !o->quiet)
        fprintf(stderr, "deploysim: note: %zu toleranced keys (more than %d): the worst cases were searched from "
                "the sensitivities' signs, not from every corner\n", w->ntol, TOL_EXHAUSTIVE_MAX);
    if (acc_dw->rows) { /* the rows' own texts, else the design's */
        dw.n = dw.dropped = notes.n = notes.dropped = 0;
        run_texts_list(acc_dw, &dw);
        run_texts_list(acc_notes, &notes);
    }
    progress_run_end(); /* the diagnostics below go where the line was */
    report_end(out, stderr, o->format, o->quiet, &dw, &rw, &notes);
cleanup:
    tol_memo_free(memo);
    free(w);
    free(at);
    free(row);
    free(info);
    free(acc_dw);
    free(acc_notes);
    return st;
}

/* Warnings W on stderr, one "deploysim: warning: ..." line each (the
 * formats whose output must stay one table or one summary). */
static void warnings_to_stderr(const diag_warnings *w)
{
    for (size_t k = 0; k < w->n; k++) {
        char t[UTF8_ESCAPED_MAX(sizeof w->msg[0])];
        fprintf(stderr, "deploysim: warning: %s\n", utf8_escape(w->msg[k], t, sizeof t));
    }
}

/* The summary, then the design's warnings and how many of the N samples
 * RECS had each run warning (D: NULL for --summarize, which has no design
 * and whose samples carry no warnings), as every face gives them: on stderr,
 * so that the summary stays byte for byte what --summarize gives of the
 * same samples (the scale-out's check) and a CSV stays one table. */
static void print_summary(const cli_options *o, FILE *out, const mc_summary *s, const mc_reqs *reqs,
                          const mcrank *rank, const design *d, const mc_record *recs, size_t n)
{
    diag_warnings dw = { 0 };
    /* with --sensitivity the ranking follows (CSV: it is the table) */
    if (o->format == REPORT_JSON)
        mc_print_json(out, s, reqs);
    else if (o->format == REPORT_CSV && !rank)
        mc_print_csv(out, s, reqs);
    else if (o->format == REPORT_TEXT)
        mc_print_text(out, s, reqs);
    if (rank)
        sensreport_rank_print(out, o->format, rank);
    if (!d)
        return;
    run_design_notes(d, &dw, NULL); /* its notes are not printed: none assembled */
    mc_run_warnings(recs, n, &dw);
    warnings_to_stderr(&dw);
}

/* Progress on stderr when it is a terminal, and the stop a signal asks for. */
static int mc_progress(size_t done, size_t total, void *user)
{
    (void)user;
    if (progress_study_due()) {
        double t = progress_elapsed();
        if (done > 0 && done < total)
            progress_study("--monte-carlo: %zu of %zu samples, about %.0f s left", done, total,
                           t * (double)(total - done) / (double)done);
        else
            progress_study("--monte-carlo: %zu of %zu samples", done, total);
    }
    return progress_interrupted();
}

static ds_status monte_carlo(const cli_options *o, const design *d, FILE *out, diag *e)
{
    design *dc = malloc(sizeof *dc);
    mc_record *recs = NULL;
    double *values = NULL;
    mcrank *rank = NULL;
    mc_reqs reqs;
    mc_summary sum;
    outfile so = { 0 };
    int have_so = 0;
    size_t first, last;
    ds_status st = dc ? case_range(o, d, &first, &last, e) : diag_fail(e, DS_ERR_NOMEM, "out of memory");
    if (st != DS_OK)
        goto cleanup;
    if ((st = tol_case_design(d, o->case_name ? first : 0, dc, e)) != DS_OK)
        goto cleanup;
    mc_opts mo;
    memset(&mo, 0, sizeof mo);
    mo.samples = o->mc_samples;
    mo.from = o->has_range ? o->range_from : 0;
    mo.to = o->has_range ? o->range_to : o->mc_samples;
    mo.seed = o->seed;
    if (o->threads) {
        mo.threads = o->threads;
    } else {
        mo.threads = cpus_threads(MC_THREADS_MAX);
    }
    if (o->samples_out) {
        if ((st = outfile_open(&so, o->samples_out, o->force, e)) != DS_OK)
            goto cleanup;
        have_so = 1;
    }
    uint64_t kept = 0;
    mo.progress = mc_progress;
    mo.done = &kept;
    st = mc_run_values(dc, &mo, &recs, o->sensitivity || have_so ? &values : NULL, &reqs, e);
    size_t n = (size_t)(mo.to - mo.from);
    int stopped = st == DS_ERR_INTERRUPTED;
    if (stopped) {
        /* the samples done in order are the Monte Carlo of that many (or of
           that slice): summarised, and the samples file holds them */
        n = (size_t)kept;
        if (n == 0) {
            diag_fail(e, st, "%s before the first sample was done: no summary%s", progress_signal_word(),
                      have_so ? "; the samples file is not written" : "");
            goto cleanup;
        }
    } else if (st != DS_OK) {
        goto cleanup;
    }
    if (have_so) {
        /* the samples file: of the samples done (a stop: that slice) */
        mc_opts part = mo;
        part.to = mo.from + n;
        mc_file_write_header(so.fp, dc, &part, &reqs);
        for (size_t i = 0; i < n; i++)
            mc_file_write_record(so.fp, &recs[i], values + i * dc->ntol, dc->ntol);
    }
    if ((st = mc_summarize(recs, n, mo.seed, &reqs, &sum, e)) != DS_OK)
        goto cleanup;
    if (o->sensitivity) {
        char keys[DESIGN_TOL_MAX][80], name[96];
        for (size_t k = 0; k < dc->ntol; k++)
            snprintf(keys[k], sizeof keys[k], "%s", design_key_name(dc->tol[k].key, name));
        if (!(rank = malloc(sizeof *rank))) {
            st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
            goto cleanup;
        }
        if ((st = mcrank_compute(recs, values, n, (const char (*)[80])keys, dc->ntol, &reqs, rank, e)) != DS_OK)
            goto cleanup;
    }
    /* the summary first: the samples are not committed beside a summary
     * that could not be written */
    print_summary(o, out, &sum, &reqs, rank, dc, recs, n);
    if (fflush(out) != 0 || ferror(out)) {
        st = diag_write_failed(e, out, "the results");
        goto cleanup;
    }
    if (have_so) {
        have_so = 0;
        if ((st = outfile_commit(&so, e)) != DS_OK)
            goto cleanup;
    }
    if (stopped) {
        char again[160] = "";
        if (o->samples_out && mo.from + n < mo.to)
            snprintf(again, sizeof again, "; %s holds them: --sample-range %llu:%llu runs the rest, --summarize "
                     "joins the files", o->samples_out, (unsigned long long)(mo.from + n),
                     (unsigned long long)mo.to);
        st = diag_fail(e, DS_ERR_INTERRUPTED, "%s: %zu of %llu samples done; the summary is of samples "
                       "%llu..%llu, exactly %s%s", progress_signal_word(), n,
                       (unsigned long long)(mo.to - mo.from), (unsigned long long)mo.from,
                       (unsigned long long)(mo.from + n - 1),
                       mo.from == 0 ? "the Monte Carlo of that many samples with this seed"
                                    : "that slice of this Monte Carlo", again);
    }
cleanup:
    if (have_so)
        outfile_abort(&so);
    free(recs);
    free(values);
    free(rank);
    free(dc);
    return st;
}

static ds_status summarize(const cli_options *o, FILE *out, diag *e)
{
    mc_record *recs = NULL;
    double *values = NULL;
    mcrank *rank = NULL;
    char keys[DESIGN_TOL_MAX][80];
    size_t nkeys = 0;
    uint64_t n = 0, seed = 0;
    mc_reqs reqs;
    mc_summary sum;
    ds_status st = mc_file_read_values(o->summarize, o->n_summarize, &recs, o->sensitivity ? &values : NULL, keys,
                                        &nkeys, &n, &seed, &reqs, e);
    if (st == DS_OK && o->sensitivity) {
        if (!(rank = malloc(sizeof *rank)))
            st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        else
            st = mcrank_compute(recs, values, (size_t)n, (const char (*)[80])keys, nkeys, &reqs, rank, e);
    }
    if (st == DS_OK && (st = mc_summarize(recs, (size_t)n, seed, &reqs, &sum, e)) == DS_OK)
        print_summary(o, out, &sum, &reqs, rank, NULL, recs, (size_t)n);
    free(recs);
    free(values);
    free(rank);
    return st;
}

/* --sensitivity's progress line and the stop a signal asks for. */
static int sens_progress(size_t done, size_t total, void *user)
{
    (void)user;
    if (progress_study_due())
        progress_study("--sensitivity: %zu of %zu keys", done, total);
    return progress_interrupted();
}

/* --sensitivity, --sensitivity-all: the table, the tornado chart with
 * --plot, the design's warnings and the study's notes. */
static ds_status sensitivity(const cli_options *o, const design *d, FILE *out, diag *e)
{
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    design *dc = malloc(sizeof *dc);
    sens_result *s = malloc(sizeof *s);
    outfile pf = { 0 };
    int have_pf = 0;
    size_t first, last;
    ds_status st = dc && s ? case_range(o, d, &first, &last, e) : diag_fail(e, DS_ERR_NOMEM, "out of memory");
    if (st != DS_OK)
        goto cleanup;
    if ((st = tol_case_design(d, o->case_name ? first : 0, dc, e)) != DS_OK)
        goto cleanup;
    if (o->plot_path) {
        if ((st = outfile_open(&pf, o->plot_path, o->force, e)) != DS_OK)
            goto cleanup;
        have_pf = 1;
    }
    if ((st = sens_run(dc, o->sensitivity_all, o->sens_fraction, sens_progress, NULL, s, e)) != DS_OK) {
        if (st == DS_ERR_INTERRUPTED) {
            char msg[sizeof e->msg];
            snprintf(msg, sizeof msg, "%s", e->msg);
            diag_fail(e, st, "%s: %s; no table (every key's ends are needed to sort them)",
                      progress_signal_word(), msg);
        }
        goto cleanup;
    }
    progress_run_end();
    sensreport_print(out, o->format, dc, o->case_name ? o->case_name : "nominal", s);
    if (have_pf) {
        if ((st = tornado_svg(pf.fp, dc, s, tornado_quantity(s), o->case_name, e)) != DS_OK)
            goto cleanup;
        have_pf = 0;
        if ((st = outfile_commit(&pf, e)) != DS_OK)
            goto cleanup;
    }
    run_design_notes(dc, &dw, &notes);
    for (size_t k = 0; k < s->nkeys; k++) {
        char name[96];
        if (s->k[k].clipped)
            diag_warn(&notes, "--sensitivity-all: %s is held at the end of its valid range (its key_low "
                      "and key_high say where)", design_key_name(s->k[k].key, name));
        if (s->k[k].one_sided)
            diag_warn(&notes, "--sensitivity: %s's elasticity is a one-sided difference (the other side "
                      "leaves the key's range or the design's rules)", design_key_name(s->k[k].key, name));
    }
    if (s->nzero)
        diag_warn(&notes, "--sensitivity-all: %zu numeric keys at 0 are not moved (a fraction of 0 is 0; "
                  "give them a tolerance in SI to vary them)", s->nzero);
    for (size_t k = 0; k < s->nskipped; k++) {
        char name[96];
        diag_warn(&rw, "--sensitivity-all: %s is left out: %s", design_key_name(s->skipped[k], name),
                  s->skipped_why[k]);
    }
    if (o->format == REPORT_TEXT) {
        report_end(out, stderr, o->format, o->quiet, &dw, &rw, &notes);
    } else {
        warnings_to_stderr(&dw);
        warnings_to_stderr(&rw);
    }
cleanup:
    if (have_pf)
        outfile_abort(&pf);
    free(dc);
    free(s);
    return st;
}

int batch_tolerance_main(const cli_options *o, FILE *out, FILE *err)
{
    diag e = { "" };
    ds_status st;
    design *d = NULL;
    if (o->n_summarize) {
        st = summarize(o, out, &e);
        goto done;
    }
    if (!(d = malloc(sizeof *d))) {
        st = diag_fail(&e, DS_ERR_NOMEM, "out of memory");
        goto done;
    }
    if ((st = cli_load_design(o, d, &e)) != DS_OK)
        goto done;
    progress_begin(!o->quiet && isatty(fileno(err)) ? err : NULL, 0);
    st = o->worst_case ? worst_case(o, d, out, &e)
         : o->monte_carlo ? monte_carlo(o, d, out, &e) : sensitivity(o, d, out, &e);
    progress_end();
done:
    free(d);
    if (st == DS_OK && (fflush(out) != 0 || ferror(out)))
        st = diag_write_failed(&e, out, "the results");
    return diag_report(err, st, &e);
}
