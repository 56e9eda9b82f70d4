/* batch: the non-interactive face: run the design for each R_ext and print
 * the results; optionally write the trajectories and export the design. */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <string.h>
#include <unistd.h>

#include "answers.h"
#include "outfile.h"
#include "units.h"

/* The most trajectory rows batch mode writes (about 0.6 GB of CSV). */
#define TRAJECTORY_ROWS_MAX 1e7

typedef struct traj_ctx {
    FILE *fp;
    double r_ext;
    size_t *rows;   /* rows written over all runs */
} traj_ctx;

static int write_sample(double t, double th, double w, double i, void *user)
{
    traj_ctx *c = user;
    if (++*c->rows > (size_t)TRAJECTORY_ROWS_MAX)
        return 1;
    fprintf(c->fp, "%.10g,%.10g,%.10g,%.10g,%.10g\n", c->r_ext, t, th / UNITS_DEG,
            w / UNITS_DEG, i);
    return ferror(c->fp) ? 1 : 0;
}

/* The temporary file of the trajectory while it is written: removed if the
 * run is killed, so that nothing half-written is left behind. */
static char g_tmp[1040];

static void on_kill(int sig)
{
    if (g_tmp[0])
        unlink(g_tmp);
    signal(sig, SIG_DFL);
    raise(sig);
}

static void guard_temp(const char *tmp)
{
    snprintf(g_tmp, sizeof g_tmp, "%s", tmp ? tmp : "");
    if (tmp) {
        signal(SIGINT, on_kill);
        signal(SIGTERM, on_kill);
        signal(SIGHUP, on_kill);
    }
}

int batch_main(const cli_options *o, FILE *out, FILE *err)
{
    design d;
    diag e = { "" };
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    outfile traj = { 0 };
    int have_traj = 0, solver_failed = 0;
    size_t rows = 0;
    ds_status s;
    double rexts[CLI_MAX_REXT];
    size_t nr;

    if (o->calibrate)
        return answers_calibrate_main(o, out, err);
    if ((s = cli_load_design(o, &d, &e)) != DS_OK)
        goto fail;
    if (o->n_rext > 0) {
        nr = o->n_rext;
        memcpy(rexts, o->rext, nr * sizeof *rexts);
    } else {
        nr = 1;
        rexts[0] = design_get(&d, S_CIRCUIT_REXT);
    }
    if (o->trajectory) {
        if (o->export_path && strcmp(o->export_path, o->trajectory) == 0) {
            s = diag_fail(&e, DS_ERR_INPUT, "--export and --trajectory name the same file (%s)",
                          o->trajectory);
            goto fail;
        }
        /* every output is opened before anything is written */
        if ((s = outfile_open(&traj, o->trajectory, o->force, &e)) != DS_OK)
            goto fail;
        have_traj = 1;
        guard_temp(traj.tmp);
        fputs("r_ext_ohm,t_s,theta_deg,omega_deg_s,current_a\n", traj.fp);
    }
    if (o->export_path && (s = design_export(&d, o->export_path, o->force, &e)) != DS_OK)
        goto fail;
    design_physics_warnings(&d, &dw);
    design_notes(&d, &notes);
    margin_design_notes(&d, &notes);
    report_begin(out, o->format, d.path);
    for (size_t k = 0; k < nr; k++) {
        model_params p;
        model_result r;
        traj_ctx tc = { have_traj ? traj.fp : NULL, rexts[k], &rows };
        if ((s = model_params_from_design(&d, rexts[k], MODEL_AUTO, &p, &e)) != DS_OK)
            goto fail;
        s = model_run(&p, &r, o->trajectory_dt, have_traj ? write_sample : NULL, &tc, &e);
        if (s == DS_ERR_SOLVER) {
            fprintf(err, "deploysim: %s\n", e.msg);
            solver_failed = 1;
            continue;
        }
        if (s != DS_OK) {
            if (have_traj && rows > (size_t)TRAJECTORY_ROWS_MAX)
                s = diag_fail(&e, DS_ERR_INPUT, "%s: more than %.0e rows; give a larger --trajectory-dt "
                              "(now %g s)", o->trajectory, TRAJECTORY_ROWS_MAX, o->trajectory_dt);
            else if (have_traj && ferror(traj.fp))
                s = diag_fail(&e, DS_ERR_IO, "%s: %s", o->trajectory, strerror(errno ? errno : EIO));
            goto fail;
        }
        margin_from_design(&d, &r.margins);
        report_run(out, o->format, &r, &dw, &notes);
        report_run_warnings(&r, &rw);
    }
    report_end(out, o->format, &dw, &rw, &notes);
    if ((s = answers_write_files(o, &d, rexts, nr, &e)) != DS_OK)
        goto fail;
    if (have_traj) {
        have_traj = 0;
        s = outfile_commit(&traj, &e);
        guard_temp(NULL);
        if (s != DS_OK)
            goto fail;
    }
    if (fflush(out) != 0 || ferror(out)) {
        s = diag_fail(&e, DS_ERR_IO, "cannot write the results: %s", strerror(errno ? errno : EIO));
        goto fail;
    }
    return solver_failed ? diag_exit_code(DS_ERR_SOLVER) : 0;
fail:
    if (have_traj) {
        outfile_abort(&traj);
        guard_temp(NULL);
    }
    fprintf(err, "deploysim: %s\n", e.msg);
    return diag_exit_code(s);
}
