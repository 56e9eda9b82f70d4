/* SPDX-License-Identifier: MIT */
/* main: parses the options (cli), loads the design and hands it to a face:
 * --help/--version and the man page's tables, the listings, the batch faces
 * (batch, batch_tol, batch_calib, batch_select) and the screen (ui). */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "batch.h"
#include "batch_calib.h"
#include "batch_files.h"
#include "batch_select.h"
#include "batch_tol.h"
#include "cli.h"
#include "preset.h"
#include "progress.h"
#include "settings.h"
#include "tolerance.h"
#include "ui.h"
#include "ui_keys.h"

static int dispatch(const cli_options *po);
static int run_batch(const cli_options *o);
static int run_screen(const cli_options *o);
static void die_of_sigpipe(void);

int main(int argc, char **argv)
{
    cli_options o;
    diag e = { "" };
    /* a closed pipe or the file size limit is a write error (EPIPE, EFBIG)
     * that the normal error path handles, removing temporary files; not a
     * signal that kills the program with them left behind.  A closed pipe
     * then ends the program by SIGPIPE after all (die_of_sigpipe) */
    signal(SIGPIPE, SIG_IGN);
    signal(SIGXFSZ, SIG_IGN);
    ds_status s = cli_parse(argc, argv, &o, &e);
    if (s != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        cli_free(&o);
        return diag_exit_code(s);
    }
    errno = 0;
    int rc = dispatch(&o);
    /* a write that failed during the output (a long --help) left its errno:
       kept, so that the same error reads the same whatever the length */
    int early = ferror(stdout) ? errno : 0;
    cli_free(&o);
    /* --help, --version, the man page's sections: a write error on stdout
     * (a full disk, a closed pipe) is an error, as in GNU programs; the
     * modes that write results check and report their own */
    errno = 0;
    if (rc == 0 && (fflush(stdout) != 0 || ferror(stdout))) {
        if (early)
            errno = early;
        rc = diag_report(stderr, diag_write_failed(&e, stdout, "to standard output"), &e);
    }
    if (rc == diag_exit_code(DS_ERR_PIPE))
        die_of_sigpipe();
    /* work stopped by SIGINT, SIGTERM or SIGHUP: 128 + that signal; one
     * that came as the last run ended stops nothing, but is not lost */
    if (rc == 0 && progress_signal()) {
        fprintf(stderr, "deploysim: %s after the last run: the results are complete\n", progress_signal_word());
        rc = progress_exit_status();
    } else if (rc == diag_exit_code(DS_ERR_INTERRUPTED) && progress_signal()) {
        rc = progress_exit_status();
    }
    return rc;
}

/* The reader of the results went away, and the writer stopped quietly
 * with its temporary files removed: end as a filter that does not ignore
 * SIGPIPE ends, killed by it (the shell's status 141; a parent's waitpid
 * sees WIFSIGNALED and SIGPIPE, as for any Unix tool in a pipeline). */
static void die_of_sigpipe(void)
{
    sigset_t set;
    signal(SIGPIPE, SIG_DFL);
    sigemptyset(&set);
    sigaddset(&set, SIGPIPE);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    raise(SIGPIPE);
    /* not reached; if it were, main returns 141 */
}

static int dispatch(const cli_options *po)
{
    const cli_options o = *po;
    if (o.help) {
        cli_usage(stdout);
        return 0;
    }
    if (o.version) {
        /* the GNU form: name and version, copyright, licence, warranty */
        printf("deploysim %s\n"
               "Copyright (C) 2026 the deploysim developers\n"
               "License MIT: <https://opensource.org/license/mit>\n"
               "This is free software: you are free to change and redistribute it.\n"
               "There is NO WARRANTY, to the extent permitted by law.\n", DEPLOYSIM_VERSION);
        return 0;
    }
    /* the man page's FILES and KEYS sections come from the tables */
    if (o.man_files) {
        settings_write_man(stdout);
        return 0;
    }
    if (o.man_keys) {
        ui_keys_write_man(stdout);
        return 0;
    }
    if (o.man_quantities) {
        cli_write_man_quantities(stdout);
        return 0;
    }
    if (o.list_presets)
        return batch_list_presets(&o, stdout, stderr);
    if (o.list_cases)
        return batch_list_cases(&o, stdout, stderr);
    if (o.batch)
        return run_batch(&o);
    return run_screen(&o);
}

/* The batch faces, each after the one check of every output's name. */
static int run_batch(const cli_options *o)
{
    diag e = { "" };
    ds_status s = batch_files_check_distinct(o, &e);
    if (s != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    if (o->calibrate)
        return batch_calib_main(o, stdout, stderr);
    if (o->select)
        return batch_select_main(o, stdout, stderr);
    if (o->worst_case || o->monte_carlo || o->n_summarize || o->sensitivity)
        return batch_tolerance_main(o, stdout, stderr);
    return batch_main(o, stdout, stderr);
}

/* The screen runs on a design loaded here, as batch mode's is. */
static int run_screen(const cli_options *o)
{
    static design d; /* large: keep it off the stack */
    char default_path[1024];
    diag e = { "" };
    /* the design and the case first: bad input is said as such, terminal
       or not (ui_main asks for the terminal) */
    ds_status s = cli_load_design(o, &d, &e);
    if (s != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    if (preset_default_design(default_path, sizeof default_path, &e) != DS_OK)
        default_path[0] = '\0';
    if (!o->case_name)
        return ui_main(&d, default_path, o->ascii, NULL);
    /* --case NAME: the case as a design of its own, without the file's
       path, so that w asks where to write it and never writes the case's
       values over the nominal ones (the file stays as it is) */
    static design dc;
    char origin[1200];
    const design_case *c = design_find_case(&d, o->case_name);
    if (!c) {
        fprintf(stderr, "deploysim: --case %s: %s has no such case (its cases: ", o->case_name, d.path);
        for (size_t k = 0; k < d.ncases; k++)
            fprintf(stderr, "%s%s", k ? ", " : "", d.cases[k].name);
        fprintf(stderr, "%s)\n", d.ncases ? "" : "none");
        return 2;
    }
    if ((s = tol_case_design(&d, (size_t)(c - d.cases) + 1, &dc, &e)) != DS_OK) {
        fprintf(stderr, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    snprintf(origin, sizeof origin, "case %s of %s", o->case_name, d.path);
    dc.path[0] = '\0';
    return ui_main(&dc, default_path, o->ascii, origin);
}
