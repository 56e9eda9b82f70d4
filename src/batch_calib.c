/* SPDX-License-Identifier: MIT */
/* batch_calib: the batch face of calibration (see include/batch_calib.h). */
#include "batch_calib.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "batch_files.h"
#include "calib_read.h"
#include "calibrate.h"
#include "outfile.h"
#include "progress.h"
#include "report.h"
#include "study.h"
#include "units.h"
#include "design_write.h"
#include "fmtnum.h"

/* ---- --calibrate ----------------------------------------------------------- */

/* "gearbox.backdrive_efficiency,panel.hinge_friction_torque" */
static ds_status parse_keys(const char *list, calib_problem *pb, diag *e)
{
    char buf[512];
    if (strlen(list) >= sizeof buf)
        return diag_fail(e, DS_ERR_INPUT, "--calibrate: list too long");
    snprintf(buf, sizeof buf, "%s", list);
    pb->n_keys = 0;
    char *save = NULL;
    for (char *k = strtok_r(buf, ",", &save); k; k = strtok_r(NULL, ",", &save)) {
        while (*k == ' ')
            k++;
        int id = settings_find_dotted(k);
        if (id == SETTINGS_NONE) {
            const char *sug = settings_suggest(NULL, k);
            return diag_fail(e, DS_ERR_INPUT, "--calibrate: unknown key \"%s\"%s%s%s", k,
                             sug ? " (did you mean " : "", sug ? sug : "", sug ? "?)" : "");
        }
        if (settings_table[id].type != SET_REAL)
            return diag_fail(e, DS_ERR_INPUT, "--calibrate: %s is not a number to fit", k);
        if (id == S_CIRCUIT_REXT)
            return diag_fail(e, DS_ERR_INPUT, "--calibrate: circuit.external_resistance is the test condition "
                             "of each measurement (r_ext=50ohm in --measured, the r_ext_ohm column of a "
                             "trajectory), not an unknown of the design: fit the motor, gearbox or panel keys");
        for (size_t j = 0; j < pb->n_keys; j++)
            if (pb->keys[j] == (settings_id)id)
                return diag_fail(e, DS_ERR_INPUT, "--calibrate: %s named twice", k);
        if (pb->n_keys >= CALIB_MAX_KEYS)
            return diag_fail(e, DS_ERR_INPUT, "--calibrate: at most %d keys", CALIB_MAX_KEYS);
        pb->keys[pb->n_keys++] = (settings_id)id;
    }
    if (pb->n_keys == 0)
        return diag_fail(e, DS_ERR_INPUT, "--calibrate: no key (e.g. gearbox.backdrive_efficiency)");
    return DS_OK;
}

ds_status batch_calib_parse_measured(const char *spec, size_t index, double r_default, calib_point *pts,
                                     size_t *n, diag *e)
{
    char buf[512];
    char *item[16];
    size_t ni = 0;
    if (strlen(spec) >= sizeof buf)
        return diag_fail(e, DS_ERR_INPUT, "--measured: too long");
    snprintf(buf, sizeof buf, "%s", spec);
    char *p = buf;
    item[ni++] = p;
    for (char *c = strchr(p, ','); c; c = strchr(c + 1, ',')) {
        const char *q = c + 1;
        while (*q == ' ')
            q++;
        const char *eq = strchr(q, '='), *comma = strchr(q, ',');
        if (eq && (!comma || eq < comma) && eq > q) {
            if (ni >= 16)
                return diag_fail(e, DS_ERR_INPUT, "--measured %s: too many items", spec);
            *c = '\0';
            item[ni++] = c + 1;
        }
    }
    double r = r_default, val[2] = { NAN, NAN }, sig[2] = { 0, 0 };
    int seen_r = 0;
    for (size_t k = 0; k < ni; k++) {
        char *it = item[k];
        while (*it == ' ')
            it++;
        char *eq = strchr(it, '=');
        if (!eq)
            return diag_fail(e, DS_ERR_INPUT, "--measured %s: \"%s\": expected NAME=VALUE", spec, it);
        *eq = '\0';
        char *name = it, *value = eq + 1;
        for (char *t = eq; t > name && t[-1] == ' '; t--)
            t[-1] = '\0';
        units_dim dim;
        double *dst;
        if (strcmp(name, "r_ext") == 0) { dim = DIM_RESISTANCE; dst = &r; }
        else if (strcmp(name, "deploy_time") == 0) { dim = DIM_TIME; dst = &val[0]; }
        else if (strcmp(name, "latch_speed") == 0) { dim = DIM_SPEED; dst = &val[1]; }
        else
            return diag_fail(e, DS_ERR_INPUT, "--measured %s: unknown quantity \"%s\" (expected "
                             "r_ext, deploy_time or latch_speed)", spec, name);
        if ((dst == &r && seen_r++) || (dst != &r && isfinite(*dst)))
            return diag_fail(e, DS_ERR_INPUT, "--measured %s: %s given twice (one value per quantity; "
                             "give another --measured for another run)", spec, name);
        /* VALUE+-SIGMA or VALUE±SIGMA: the measurement's one-sigma uncertainty */
        char *pm = strstr(value, "+-"), *sgm = NULL;
        size_t pml = 2;
        if (!pm && (pm = strstr(value, "\xc2\xb1")) != NULL)
            pml = 2;
        if (pm) {
            if (dst == &r)
                return diag_fail(e, DS_ERR_INPUT, "--measured %s: r_ext is the test condition: no +- on it", spec);
            *pm = '\0';
            sgm = pm + pml;
        }
        char err[256];
        if (units_parse(value, dim, dst, err, sizeof err) != 0)
            return diag_fail(e, DS_ERR_INPUT, "--measured %s: %s: %s", spec, name, err);
        if (sgm) {
            double sv;
            char sbuf[128];
            char *end;
            strtod(sgm, &end);
            while (*end == ' ')
                end++;
            /* a bare number takes the value's unit: "10s+-0.2" */
            const char *vu = value;
            strtod(value, (char **)&vu);
            if (*end == '\0' && end != sgm)
                snprintf(sbuf, sizeof sbuf, "%s%s", sgm, vu);
            else
                snprintf(sbuf, sizeof sbuf, "%s", sgm);
            if (units_parse_delta(sbuf, dim, &sv, err, sizeof err) != 0)
                return diag_fail(e, DS_ERR_INPUT, "--measured %s: %s's uncertainty: %s", spec, name, err);
            if (!(sv > 0) || !isfinite(sv))
                return diag_fail(e, DS_ERR_INPUT, "--measured %s: %s's uncertainty must be above 0", spec, name);
            sig[dst == &val[0] ? 0 : 1] = sv;
        }
    }
    const settings_info *si = &settings_table[S_CIRCUIT_REXT];
    if (!(r >= si->min && r <= si->max))
        return diag_fail(e, DS_ERR_INPUT, "--measured %s: r_ext %g ohm is out of range [%g, %g]", spec,
                         r, si->min, si->max);
    if (!isfinite(val[0]) && !isfinite(val[1]))
        return diag_fail(e, DS_ERR_INPUT, "--measured %s: give deploy_time=... or latch_speed=...", spec);
    if (isfinite(val[0]) && !(val[0] > 0))
        return diag_fail(e, DS_ERR_INPUT, "--measured %s: deploy_time must be > 0", spec);
    if (isfinite(val[1]) && !(val[1] > 0))
        return diag_fail(e, DS_ERR_INPUT, "--measured %s: latch_speed must be > 0 (the panel moves "
                         "towards the latch)", spec);
    for (int q = 0; q < 2; q++) {
        if (!isfinite(val[q]))
            continue;
        calib_point *pt = &pts[(*n)++];
        memset(pt, 0, sizeof *pt);
        pt->q = q == 0 ? CALIB_DEPLOY_TIME : CALIB_LATCH_SPEED;
        pt->r_ext = r + 0.0;
        pt->value = val[q];
        pt->sigma = sig[q];
        snprintf(pt->where, sizeof pt->where, "--measured #%zu", index + 1);
    }
    return DS_OK;
}

static const char *si_unit(calib_quantity q)
{
    return q == CALIB_DEPLOY_TIME ? "s" : q == CALIB_LATCH_SPEED ? "rad/s" : "rad";
}

static void json_num_or_null(FILE *out, double v)
{
    char t[FMTNUM_MAX];
    fmtnum_json(v, 0, t);
    fputs(t, out);
}

static void json_g6_or_null(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, "%.6g", v);
    else
        fputs("null", out);
}

static void print_calibration(FILE *out, report_format f, const calib_problem *pb,
                              const calib_result *r, const design *fitted)
{
    char key[96];
    switch (f) {
    case REPORT_JSON:
        fputs("{\"calibrated\":{", out);
        for (size_t k = 0; k < pb->n_keys; k++) {
            snprintf(key, sizeof key, "%s.%s", settings_table[pb->keys[k]].group,
                     settings_table[pb->keys[k]].name);
            fprintf(out, "%s\"%s\":", k ? "," : "", key);
            json_num_or_null(out, r->value[k]);
        }
        fputs("},\"uncertainty\":{", out);
        for (size_t k = 0; k < pb->n_keys; k++) {
            snprintf(key, sizeof key, "%s.%s", settings_table[pb->keys[k]].group,
                     settings_table[pb->keys[k]].name);
            fprintf(out, "%s\"%s\":", k ? "," : "", key);
            json_num_or_null(out, r->sigma[k]);
        }
        fputs("},\"at_bound\":{", out);
        for (size_t k = 0; k < pb->n_keys; k++)
            fprintf(out, "%s\"%s.%s\":%s", k ? "," : "", settings_table[pb->keys[k]].group,
                    settings_table[pb->keys[k]].name, r->at_bound[k] ? "true" : "false");
        fputs("},\"uncertainty_why\":", out);
        report_json_string(out, r->sigma_why);
        fputs(",\"residuals\":[", out);
        for (size_t i = 0; i < pb->n_pts; i++) {
            const calib_point *pt = &pb->pts[i];
            fprintf(out, "%s{\"quantity\":\"%s\",\"r_ext_ohm\":", i ? "," : "", calib_quantity_name(pt->q));
            json_num_or_null(out, pt->r_ext);
            if (pt->q == CALIB_ANGLE) {
                fputs(",\"t_s\":", out);
                json_num_or_null(out, pt->t);
            }
            fprintf(out, ",\"unit\":\"%s\",\"measured\":", si_unit(pt->q));
            json_num_or_null(out, pt->value);
            fputs(",\"sigma\":", out);
            json_num_or_null(out, pt->sigma > 0 ? pt->sigma : NAN);
            fputs(",\"model\":", out);
            json_num_or_null(out, r->model[i]);
            fputs(",\"residual\":", out);
            json_num_or_null(out, r->residual[i]);
            fputs(",\"source\":", out);
            report_json_string(out, pt->where);
            fputc('}', out);
        }
        fprintf(out, "],\"identifiable\":%s,\"converged\":%s,\"why\":", r->identifiable ? "true" : "false",
                r->converged ? "true" : "false");
        report_json_string(out, r->why);
        fputs(",\"condition_number\":", out);
        json_num_or_null(out, r->condition);
        /* (%.6g as before; a value that is not finite is null, never nan) */
        fputs(",\"max_correlation\":", out);
        json_g6_or_null(out, r->max_corr);
        fputs(",\"rms_relative\":", out);
        json_g6_or_null(out, r->rms);
        fprintf(out, ",\"iterations\":%zu,\"runs\":%zu}\n", r->iterations, r->runs);
        break;
    case REPORT_CSV:
        /* one table: the fit goes on every run row (the runs' columns
           KEY, KEY_uncertainty, KEY_at_bound, identifiable, fit_rms) */
        break;
    case REPORT_TEXT: {
        fprintf(out, "calibration: %zu key%s to %zu measurement%s (%zu iterations, %zu runs)\n",
                pb->n_keys, pb->n_keys == 1 ? "" : "s", pb->n_pts, pb->n_pts == 1 ? "" : "s",
                r->iterations, r->runs);
        for (size_t k = 0; k < pb->n_keys; k++) {
            const settings_info *s = &settings_table[pb->keys[k]];
            char v[64], sg[400];
            snprintf(sg, sizeof sg, " (no uncertainty: %s)", r->sigma_why[0] ? r->sigma_why : "see identifiable");
            design_format_value(fitted, pb->keys[k], v, sizeof v);
            if (isfinite(r->sigma[k]))
                snprintf(sg, sizeof sg, " +/- %.3g %s (1 sigma)", r->sigma[k] / settings_display_factor(pb->keys[k]),
                         s->display_unit);
            else if (r->at_bound[k])
                snprintf(sg, sizeof sg, " (held at a bound of its valid range)");
            fprintf(out, "  %s.%s = %s %s%s\n", s->group, s->name, v, s->display_unit, sg);
        }
        /* scalar measurements one by one, trajectory samples per source file */
        for (size_t i = 0; i < pb->n_pts; i++) {
            const calib_point *pt = &pb->pts[i];
            if (pt->q == CALIB_ANGLE)
                continue;
            double k = pt->q == CALIB_DEPLOY_TIME ? 1.0 : 1.0 / UNITS_DEG;
            const char *u = pt->q == CALIB_DEPLOY_TIME ? "s" : "deg/s";
            fprintf(out, "  %s %s at R_ext %g ohm: measured %.6g %s, model %.6g %s, residual %.3g %s\n",
                    pt->where, calib_quantity_name(pt->q), pt->r_ext, pt->value * k, u,
                    r->model[i] * k, u, r->residual[i] * k, u);
        }
        for (size_t i = 0; i < pb->n_pts; i++) {
            const calib_point *pt = &pb->pts[i];
            const char *colon = strrchr(pt->where, ':');
            size_t flen = colon ? (size_t)(colon - pt->where) : strlen(pt->where);
            if (pt->q != CALIB_ANGLE || (i > 0 && pb->pts[i - 1].q == CALIB_ANGLE
                                         && strncmp(pb->pts[i - 1].where, pt->where, flen) == 0
                                         && pb->pts[i - 1].r_ext == pt->r_ext))
                continue;
            double ss = 0, mx = 0;
            size_t n = 0;
            for (size_t j = i; j < pb->n_pts && pb->pts[j].q == CALIB_ANGLE
                               && strncmp(pb->pts[j].where, pt->where, flen) == 0
                               && pb->pts[j].r_ext == pt->r_ext; j++, n++) {
                ss += r->residual[j] * r->residual[j];
                mx = fmax(mx, fabs(r->residual[j]));
            }
            fprintf(out, "  %.*s theta at R_ext %g ohm: %zu samples, residual rms %.3g deg, max %.3g deg\n",
                    (int)flen, pt->where, pt->r_ext, n, sqrt(ss / (double)n) / UNITS_DEG, mx / UNITS_DEG);
        }
        if (pb->n_keys > 1)
            fprintf(out, "  identifiable: %s (condition number %.3g, largest correlation %.4f)%s%s\n",
                    r->identifiable ? "yes" : "NO", r->condition, r->max_corr,
                    r->why[0] ? ": " : "", r->why);
        else
            fprintf(out, "  identifiable: %s%s%s\n", r->identifiable ? "yes" : "NO",
                    r->why[0] ? ": " : "", r->why);
        fputc('\n', out);
        break;
    }
    }
}

/* The fit's progress line, and the stop a signal asks for. */
static int calib_progress(size_t runs, size_t iterations, void *user)
{
    (void)user;
    if (progress_study_due())
        progress_study("--calibrate: %zu runs%s", runs, iterations ? ", iterating" : "");
    return progress_interrupted();
}

/* The measurements: --measured, then --measured-trajectory (PTS: owned by
 * the caller, also on failure; at R_ext D's value where one gives none). */
static ds_status read_measurements(const cli_options *o, const design *d, calib_point **pts, size_t *n, diag *e)
{
    ds_status s;
    double r_default = design_get(d, S_CIRCUIT_REXT);
    if (o->n_measured && !(*pts = calloc(2 * o->n_measured, sizeof **pts)))
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < o->n_measured; k++)
        if ((s = batch_calib_parse_measured(o->measured[k], k, r_default, *pts, n, e)) != DS_OK)
            return s;
    for (size_t k = 0; k < o->n_measured_traj; k++)
        if ((s = calib_read_trajectory(o->measured_traj[k], r_default, pts, n, e)) != DS_OK)
            return s;
    return DS_OK;
}

/* A key that no measurement can depend on is said at once, as --solve
 * says it (study_quantity_independent), not after a fit's runs. */
static ds_status check_dependence(const design *d, const calib_problem *pb, diag *e)
{
    const calib_point *pts = pb->pts;
    size_t n = pb->n_pts;
    for (size_t k = 0; k < pb->n_keys; k++) {
        const char *why = NULL;
        size_t j = 0;
        for (; j < n; j++) {
            if (pts[j].q == CALIB_ANGLE)
                break;
            why = study_quantity_independent(d, pts[j].q == CALIB_DEPLOY_TIME ? RUN_Q_DEPLOY_TIME
                                                                               : RUN_Q_LATCH_SPEED, pb->keys[k]);
            if (!why)
                break;
        }
        if (n > 0 && j == n)
            return diag_fail(e, DS_ERR_INPUT, "--calibrate %s.%s: no measurement depends on it (%s): fit another key",
                             settings_table[pb->keys[k]].group, settings_table[pb->keys[k]].name, why);
    }
    return DS_OK;
}

/* The runs of the fitted design FITTED: at --rext when given, else at each
 * measured R_ext once (REXTS: CLI_MAX_FAMILY_REXT). */
static ds_status fitted_rexts(const cli_options *o, const design *fitted, const calib_problem *pb, double *rexts,
                              size_t *nr, diag *e)
{
    *nr = 0;
    if (o->n_rext > 0)
        return batch_files_rexts(o, fitted, rexts, nr, e);
    for (size_t i = 0; i < pb->n_pts && *nr < CLI_MAX_FAMILY_REXT; i++) {
        size_t j = 0;
        while (j < *nr && rexts[j] != pb->pts[i].r_ext)
            j++;
        if (j == *nr)
            rexts[(*nr)++] = pb->pts[i].r_ext;
    }
    return DS_OK;
}

/* The fit's own warnings (CW). */
static void fit_warnings(const calib_problem *pb, const calib_result *res, diag_warnings *cw)
{
    if (!res->converged)
        diag_warn(cw, "calibration: the fit stopped after %zu iterations without converging: the keys "
                  "may trade off along a valley (see identifiable)", res->iterations);
    if (!res->identifiable)
        diag_warn(cw, "calibration: the data do not identify the keys: %s", res->why);
    if (res->sigma_why[0])
        diag_warn(cw, "calibration: no uncertainty: %s", res->sigma_why);
    for (size_t k = 0; k < pb->n_keys; k++)
        if (res->at_bound[k])
            diag_warn(cw, "calibration: %s.%s is held at a bound of its valid range (%.6g): the data would "
                      "take it beyond; the fit there is within 3 sigma (5 %% without one) of every measurement",
                      settings_table[pb->keys[k]].group, settings_table[pb->keys[k]].name, res->value[k]);
}

/* A calibration's results: the fit, its fitted design and warnings, the
 * R_ext of its runs. */
typedef struct calib_answer {
    calib_problem pb;
    calib_result res;
    design fitted, cased;       /* cased: the fitted design in --case's case */
    diag_warnings cw;           /* the fit's own warnings                   */
    double rexts[CLI_MAX_FAMILY_REXT];
    size_t nr;
} calib_answer;

/* The runs' rows as batch's: with the design's requirements judged; with
 * --case, in that case (the test the data come from).  *SOLVER_FAILED:
 * a run's solver failed (said on ERR). */
static ds_status print_runs(const cli_options *o, FILE *out, FILE *err, calib_answer *a, int *solver_failed,
                            diag *e)
{
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    const calib_result *res = &a->res;
    ds_status s;
    run_design_info *info = malloc(sizeof *info); /* the fitted design's, once */
    if (!info)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    run_design_info_make(&a->fitted, NULL, info);
    run_result_texts(info, NULL, &dw, NULL, &notes);
    free(info);
    for (size_t k = 0; k < a->cw.n; k++)
        diag_warn(&dw, "%s", a->cw.msg[k]);
    print_calibration(out, o->format, &a->pb, res, &a->fitted);
    const design *rd = &a->fitted;
    if (o->case_name) {
        a->cased = a->fitted;
        if ((s = design_apply_case(&a->cased, design_find_case(&a->fitted, o->case_name), e)) != DS_OK)
            return s;
        rd = &a->cased;
    }
    report_columns cols;
    report_columns_for(&cols, rd, NULL, 0);
    if (o->format == REPORT_CSV) {
        cols.ncal = a->pb.n_keys < REPORT_CAL_MAX ? a->pb.n_keys : REPORT_CAL_MAX;
        memcpy(cols.cal_key, a->pb.keys, cols.ncal * sizeof *cols.cal_key);
    }
    report_begin_cols(out, o->format, a->fitted.path, &cols);
    for (size_t k = 0; k < a->nr; k++) {
        run_result rr;
        s = run_design_at(rd, a->rexts[k], MODEL_AUTO, 0.0, NULL, NULL, &rr, e);
        if (s == DS_ERR_SOLVER) {
            fprintf(err, "deploysim: %s\n", e->msg);
            *solver_failed = 1;
            continue;
        }
        if (s != DS_OK)
            return s;
        report_extra x;
        memset(&x, 0, sizeof x);
        x.reqs = cols.nreq ? &rr.reqs : NULL;
        for (size_t j = 0; j < cols.ncal; j++) {
            x.cal_value[j] = res->value[j];
            x.cal_sigma[j] = res->sigma[j];
            x.cal_at_bound[j] = res->at_bound[j];
        }
        x.cal_identifiable = res->identifiable;
        x.cal_rms = res->rms;
        report_run_ex(out, o->format, &rr, &dw, &notes, &cols, &x);
        run_result_texts(NULL, &rr, NULL, &rw, NULL);
    }
    progress_run_end(); /* the diagnostics below go where the line was */
    report_end(out, err, o->format, o->quiet, &dw, &rw, &notes);
    return DS_OK;
}

/* --plot and --report of the fitted design (the report carries the
 * calibration's text summary), then --export. */
static ds_status write_files(const cli_options *o, const calib_answer *a, diag *e)
{
    ds_status s;
    if (o->report_path) {
        char *text = NULL;
        size_t tlen = 0;
        FILE *mem = open_memstream(&text, &tlen);
        if (!mem)
            return diag_fail(e, DS_ERR_NOMEM, "out of memory");
        print_calibration(mem, REPORT_TEXT, &a->pb, &a->res, &a->fitted);
        fclose(mem);
        batch_files_extras x = { text, &a->cw, NULL };
        s = batch_files_write_at(o, &a->fitted, a->rexts, a->nr, &x, e);
        free(text);
    } else {
        s = batch_files_write_at(o, &a->fitted, a->rexts, a->nr, NULL, e);
    }
    if (s != DS_OK)
        return s;
    if (o->export_path && (s = design_write_export(&a->fitted, o->export_path, o->force, e)) != DS_OK)
        return s;
    return DS_OK;
}

int batch_calib_main(const cli_options *o, FILE *out, FILE *err)
{
    design d;
    diag e = { "" };
    calib_answer *a = calloc(1, sizeof *a);
    calib_point *pts = NULL;
    size_t n = 0;
    int solver_failed = 0;
    ds_status s;

    if (!a) {
        fprintf(err, "deploysim: out of memory\n");
        return diag_exit_code(DS_ERR_NOMEM);
    }
    calib_problem *pb = &a->pb;
    if ((s = cli_load_design(o, &d, &e)) != DS_OK)
        goto cleanup;
    /* every file refused now, not after the fit and its runs */
    if ((s = parse_keys(o->calibrate, pb, &e)) != DS_OK || (s = batch_files_check(o, &d, &e)) != DS_OK
        || (o->export_path && (s = outfile_check(o->export_path, o->force, &e)) != DS_OK))
        goto cleanup;
    s = read_measurements(o, &d, &pts, &n, &e);
    pb->pts = pts;
    pb->n_pts = n;
    if (s != DS_OK || (s = check_dependence(&d, pb, &e)) != DS_OK)
        goto cleanup;
    pb->progress = calib_progress;
    /* the signals that stop the fit, and its progress line */
    progress_begin(!o->quiet && isatty(fileno(err)) ? err : NULL, 0);
    s = o->case_name ? calib_fit_case(&d, o->case_name, pb, &a->res, &a->fitted, &e)
                     : calib_fit(&d, pb, &a->res, &a->fitted, &e);
    if (s == DS_ERR_INTERRUPTED) {
        char msg[sizeof e.msg];
        snprintf(msg, sizeof msg, "%s", e.msg);
        diag_fail(&e, s, "%s: --calibrate: %s; no fit%s", progress_signal_word(), msg,
                  o->export_path ? ", nothing exported" : "");
    }
    if (s != DS_OK || (s = fitted_rexts(o, &a->fitted, pb, a->rexts, &a->nr, &e)) != DS_OK)
        goto cleanup;
    fit_warnings(pb, &a->res, &a->cw);
    if ((s = print_runs(o, out, err, a, &solver_failed, &e)) != DS_OK)
        goto cleanup;
    /* the results first: no file is committed beside results that could
     * not be written */
    if (fflush(out) != 0 || ferror(out))
        s = diag_write_failed(&e, out, "the results");
    else
        s = write_files(o, a, &e);
cleanup:
    calib_result_free(&a->res);
    free(pts);
    free(a);
    progress_end();
    if (s != DS_OK)
        return diag_report(err, s, &e);
    return solver_failed ? diag_exit_code(DS_ERR_SOLVER) : 0;
}
