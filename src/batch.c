/* batch: the non-interactive face: run the design for each R_ext and print
 * the results; optionally write the trajectories and export the design. */
#include "cli.h"

#include <math.h>
#include <string.h>

#include "outfile.h"
#include "units.h"

typedef struct traj_ctx {
    FILE *fp;
    double r_ext;
} traj_ctx;

static int write_sample(double t, double th, double w, double i, void *user)
{
    traj_ctx *c = user;
    fprintf(c->fp, "%.10g,%.10g,%.10g,%.10g,%.10g\n", c->r_ext, t, th / UNITS_DEG,
            w / UNITS_DEG, i);
    return ferror(c->fp) ? 1 : 0;
}

int batch_main(const cli_options *o, FILE *out, FILE *err)
{
    design d;
    diag e = { "" };
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    outfile traj = { 0 };
    int have_traj = 0, solver_failed = 0;
    ds_status s;
    double rexts[CLI_MAX_REXT];
    size_t nr;

    if ((s = cli_load_design(o, &d, &e)) != DS_OK)
        goto fail;
    if (o->export_path && (s = design_export(&d, o->export_path, o->force, &e)) != DS_OK)
        goto fail;
    if (o->trajectory) {
        if ((s = outfile_open(&traj, o->trajectory, o->force, &e)) != DS_OK)
            goto fail;
        have_traj = 1;
        fputs("r_ext_ohm,t_s,theta_deg,omega_deg_s,current_a\n", traj.fp);
    }
    design_physics_warnings(&d, &dw);
    design_notes(&d, &notes);
    if (o->n_rext > 0) {
        nr = o->n_rext;
        memcpy(rexts, o->rext, nr * sizeof *rexts);
    } else {
        nr = 1;
        rexts[0] = design_get(&d, S_CIRCUIT_REXT);
    }
    report_begin(out, o->format, d.path);
    for (size_t k = 0; k < nr; k++) {
        model_params p;
        model_result r;
        traj_ctx tc = { have_traj ? traj.fp : NULL, rexts[k] };
        if ((s = model_params_from_design(&d, rexts[k], MODEL_AUTO, &p, &e)) != DS_OK)
            goto fail;
        s = model_run(&p, &r, o->trajectory_dt, have_traj ? write_sample : NULL, &tc, &e);
        if (s == DS_ERR_SOLVER) {
            fprintf(err, "deploysim: %s\n", e.msg);
            solver_failed = 1;
            continue;
        }
        if (s != DS_OK)
            goto fail;
        report_run(out, o->format, &r, &dw, &notes);
        report_run_warnings(&r, &rw);
    }
    report_end(out, o->format, &dw, &rw, &notes);
    if (have_traj) {
        have_traj = 0;
        if ((s = outfile_commit(&traj, &e)) != DS_OK)
            goto fail;
    }
    fflush(out);
    return solver_failed ? diag_exit_code(DS_ERR_SOLVER) : 0;
fail:
    if (have_traj)
        outfile_abort(&traj);
    fprintf(err, "deploysim: %s\n", e.msg);
    return diag_exit_code(s);
}
