/* SPDX-License-Identifier: MIT */
/* mdreport: the Markdown design report and its SVG figures (see
 * include/mdreport.h). */
#include "mdreport.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cpus.h"
#include "margin.h"
#include "montecarlo.h"
#include "report.h"
#include "study.h"
#include "svg.h"
#include "tolerance.h"
#include "tornado.h"
#include "units.h"
#include "utf8.h"

#define DEG (1.0 / UNITS_DEG)

/* ---- figures ------------------------------------------------------------- */

/* The lock-up in its own time window (a compliant latch): the design at
 * its own R_ext sampled at every solver step, kept from a quarter contact
 * period before the first contact to 25 periods after it (or the end);
 * theta about the stop and the contact torque against the time since the
 * first contact. */
typedef struct impact {
    double *t, *x, *tau;
    size_t n, cap;
    model_params p;
    int armed;
} impact;

static int impact_sample(double t, double th, double w, double i, void *user)
{
    impact *m = user;
    (void)i;
    if (th >= m->p.th_latch - m->p.latch_free_play)
        m->armed = 1;
    if (m->n == m->cap) {
        size_t cap = m->cap ? 2 * m->cap : 4096;
        double *a = realloc(m->t, cap * sizeof *a);
        if (!a) return 1;
        m->t = a;
        if (!(a = realloc(m->x, cap * sizeof *a))) return 1;
        m->x = a;
        if (!(a = realloc(m->tau, cap * sizeof *a))) return 1;
        m->tau = a;
        m->cap = cap;
    }
    m->t[m->n] = t;
    m->x[m->n] = (th - m->p.th_latch) * DEG;
    m->tau[m->n] = model_latch_torque(&m->p, th, w, m->armed);
    m->n++;
    return 0;
}

static void impact_free(impact *m)
{
    free(m->t);
    free(m->x);
    free(m->tau);
}

/* Run the impact; 0 when there is none to show (rigid latch, no latch, a
 * solver failure: the family figure is drawn without it). */
static int impact_run(const design *d, impact *m, double *t0, double *t1)
{
    memset(m, 0, sizeof *m);
    diag e = { "" };
    model_result r;
    if (model_params_from_design(d, design_get(d, S_CIRCUIT_REXT), MODEL_AUTO, &m->p, &e) != DS_OK
        || !(m->p.latch_k > 0) || model_run(&m->p, &r, 0, impact_sample, m, &e) != DS_OK || !r.deployed)
        return 0;
    double T = model_latch_period(&m->p);
    *t0 = r.deploy_time - 0.25 * T;
    *t1 = fmin(r.final_time, r.deploy_time + 25 * T);
    size_t k = 0;
    for (size_t j = 0; j < m->n; j++)
        if (m->t[j] >= *t0 && m->t[j] <= *t1) {
            m->t[k] = (m->t[j] - r.deploy_time) * 1e3;
            m->x[k] = m->x[j];
            m->tau[k] = m->tau[j];
            k++;
        }
    m->n = k;
    return k > 1;
}

ds_status mdreport_family_svg(FILE *out, const design *d, const run_case *cases, size_t n,
                              diag *e)
{
    svg_series *th = calloc(n ? n : 1, sizeof *th), *om = calloc(n ? n : 1, sizeof *om);
    double **deg = calloc(n ? 2 * n : 1, sizeof *deg);
    char (*label)[48] = calloc(n ? n : 1, sizeof *label);
    ds_status st = DS_OK;
    size_t ns = 0, nrx = 0, nrt = 0;
    impact imp;
    svg_series ix, itau;
    svg_ref rx[2], rt[1];
    char ilabel[48];
    memset(&imp, 0, sizeof imp);
    if (!th || !om || !deg || !label) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t k = 0; k < n; k++) {
        const run_trace *tr = &cases[k].trace;
        if (cases[k].status != DS_OK || tr->n == 0)
            continue;
        double *a = malloc(tr->n * sizeof *a), *b = malloc(tr->n * sizeof *b);
        deg[2 * ns] = a;
        deg[2 * ns + 1] = b;
        if (!a || !b) {
            st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
            ns++;
            goto cleanup;
        }
        for (size_t i = 0; i < tr->n; i++) {
            a[i] = tr->theta[i] * DEG;
            b[i] = tr->omega[i] * DEG;
        }
        snprintf(label[ns], sizeof label[ns], "R_ext = %g ohm", cases[k].r_ext);
        th[ns] = (svg_series){ tr->t, a, tr->n, label[ns] };
        om[ns] = (svg_series){ tr->t, b, tr->n, label[ns] };
        ns++;
    }
    if (ns == 0) {
        st = diag_fail(e, DS_ERR_INPUT, "no run of the family has a trajectory to plot");
        goto cleanup;
    }
    /* reference lines: the latch; requirement limits where they are set */
    svg_ref rth[4], rom[4];
    size_t nth = 0, nom = 0;
    char lt[64], lmax[64], lmin[64], lls[64], lps[64];
    snprintf(lt, sizeof lt, "latch %.6g deg", design_get(d, S_DEPLOY_LATCH) * DEG);
    rth[nth++] = (svg_ref){ 0, design_get(d, S_DEPLOY_LATCH) * DEG, lt };
    if (isfinite(d->num[S_REQ_TIME_MAX])) {
        snprintf(lmax, sizeof lmax, "deploy_time_max %.6g s", d->num[S_REQ_TIME_MAX]);
        rth[nth++] = (svg_ref){ 1, d->num[S_REQ_TIME_MAX], lmax };
    }
    if (isfinite(d->num[S_REQ_TIME_MIN])) {
        snprintf(lmin, sizeof lmin, "deploy_time_min %.6g s", d->num[S_REQ_TIME_MIN]);
        rth[nth++] = (svg_ref){ 1, d->num[S_REQ_TIME_MIN], lmin };
    }
    if (isfinite(d->num[S_REQ_LATCH_SPEED])) {
        snprintf(lls, sizeof lls, "latch_speed_max %.6g deg/s", d->num[S_REQ_LATCH_SPEED] * DEG);
        rom[nom++] = (svg_ref){ 0, d->num[S_REQ_LATCH_SPEED] * DEG, lls };
    }
    if (isfinite(d->num[S_REQ_PEAK_SPEED])) {
        snprintf(lps, sizeof lps, "peak_speed_max %.6g deg/s", d->num[S_REQ_PEAK_SPEED] * DEG);
        rom[nom++] = (svg_ref){ 0, d->num[S_REQ_PEAK_SPEED] * DEG, lps };
    }
    svg_panel panels[4] = {
        { "Panel angle (paper Fig. 5)", "time t [s]", "angle theta [deg]", th, ns, rth, nth },
        { "Panel angular speed (paper Fig. 6)", "time t [s]", "speed omega [deg/s]", om, ns, rom, nom },
    };
    char title[160];
    snprintf(title, sizeof title, "Deployment of %.140s", d->path[0] ? d->path : "the design");
    /* a compliant latch: the impact in its own window, two more panels */
    double t0, t1;
    if (impact_run(d, &imp, &t0, &t1)) {
        char lr[64], lp[64], ll[64];
        snprintf(ilabel, sizeof ilabel, "R_ext = %g ohm", design_get(d, S_CIRCUIT_REXT));
        ix = (svg_series){ imp.t, imp.x, imp.n, ilabel };
        itau = (svg_series){ imp.t, imp.tau, imp.n, ilabel };
        snprintf(lr, sizeof lr, "stop (latch %.6g deg)", design_get(d, S_DEPLOY_LATCH) * DEG);
        rx[nrx++] = (svg_ref){ 0, 0.0, lr };
        if (imp.p.latch_free_play > 0) {
            snprintf(lp, sizeof lp, "pawl (free play %.4g deg)", imp.p.latch_free_play * DEG);
            rx[nrx++] = (svg_ref){ 0, -imp.p.latch_free_play * DEG, lp };
        }
        if (isfinite(d->num[S_REQ_LATCH_TORQUE])) {
            snprintf(ll, sizeof ll, "latch_torque_max %.5g N m", d->num[S_REQ_LATCH_TORQUE]);
            rt[nrt++] = (svg_ref){ 0, d->num[S_REQ_LATCH_TORQUE], ll };
        }
        panels[2] = (svg_panel){ "Lock-up: the panel about the stop", "time after the first contact [ms]",
                                 "theta - latch angle [deg]", &ix, 1, rx, nrx };
        panels[3] = (svg_panel){ "Lock-up: contact torque (stop +, pawl -)", "time after the first contact [ms]",
                                 "contact torque [N m]", &itau, 1, rt, nrt };
        st = svg_write(out, title, panels, 4, 0, e);
    } else {
        st = svg_write(out, title, panels, 2, 1, e);
    }
cleanup:
    impact_free(&imp);
    if (deg)
        for (size_t k = 0; k < 2 * ns; k++)
            free(deg[k]);
    free(deg);
    free(th);
    free(om);
    free(label);
    return st;
}

#define MARGIN_PLOT_POINTS 181

ds_status mdreport_margin_svg(FILE *out, const design *d, diag *e)
{
    margin_inputs in;
    double a[MARGIN_PLOT_POINTS], me[MARGIN_PLOT_POINTS], mn[MARGIN_PLOT_POINTS];
    margin_inputs_from_design(d, &in);
    margin_curve(&in, MARGIN_PLOT_POINTS, a, me, mn);
    for (int k = 0; k < MARGIN_PLOT_POINTS; k++)
        a[k] *= DEG;
    if (!isfinite(me[0]) && !isfinite(mn[0]))
        return diag_fail(e, DS_ERR_INPUT, "the motorisation margins are infinite (no resistive "
                         "torque): nothing to plot");
    char le[128], ln[128], lr[64];
    snprintf(le, sizeof le, "ECSS (%s)", margin_factors_name(in.factors));
    snprintf(ln, sizeof ln, "NASA (%s)", margin_factors_name(in.factors));
    svg_series s[2] = { { a, me, MARGIN_PLOT_POINTS, le }, { a, mn, MARGIN_PLOT_POINTS, ln } };
    svg_ref r[2] = { { 0, 0.0, "margin 0" } };
    size_t nr = 1;
    if (isfinite(d->num[S_REQ_MOTOR_MARGIN]) && d->num[S_REQ_MOTOR_MARGIN] != 0) {
        snprintf(lr, sizeof lr, "motorisation_margin_min %.4g", d->num[S_REQ_MOTOR_MARGIN]);
        r[nr++] = (svg_ref){ 0, d->num[S_REQ_MOTOR_MARGIN], lr };
    }
    svg_panel p = { "ECSS-E-ST-33-01C 4.7.5.3 and NASA-STD-5017B eq. 4-1", "panel angle theta [deg]",
                    "motorisation margin [-]", s, 2, r, nr };
    return svg_write(out, "Motorisation margins over the travel", &p, 1, 0, e);
}

/* ---- the report ------------------------------------------------------------ */

/* Text from the design (a name, a source, a path) or a message, as
 * Markdown shows it literally, in a table cell or a list item: control
 * characters escaped as on a terminal (utf8_escape: no raw ESC or BEL
 * reaches a viewer), '<', '>' and '&' as HTML entities (no inline HTML),
 * and the characters Markdown gives a meaning inline ('|' ends a cell)
 * after a backslash. */
static void md_cell(FILE *out, const char *s)
{
    char shown[UTF8_ESCAPED_MAX(1024)];
    for (s = utf8_escape(s, shown, sizeof shown); *s; s++) {
        if (*s == '<')
            fputs("&lt;", out);
        else if (*s == '>')
            fputs("&gt;", out);
        else if (*s == '&')
            fputs("&amp;", out);
        else if (strchr("\\`*_[]|~", *s))
            fprintf(out, "\\%c", *s);
        else
            fputc(*s, out);
    }
}

void mdreport_cell(FILE *out, const char *s)
{
    md_cell(out, s);
}

/* Where value ID comes from, in words. */
static void source_of(const design *d, settings_id id, char *buf, size_t len)
{
    char how[256];
    const char *o = d->origin[id];
    if (!d->given[id] && design_derivation(d, id, how, sizeof how)) {
        snprintf(buf, len, "derived: %s", how);
    } else if (!d->given[id] && (settings_table[id].flags & SETF_DEFAULT_FROM)) {
        settings_id from = settings_default_from(id);
        snprintf(buf, len, "default: follows %s.%s", settings_table[from].group, settings_table[from].name);
    } else if (!d->given[id]) {
        snprintf(buf, len, "default");
    } else if (strncmp(o, "preset ", 7) == 0) {
        /* a preset's value: the datasheet the preset cites.  The origin is
         * "preset NAME (file:line)": keep "preset NAME". */
        const char *g = settings_table[id].group;
        settings_id src = strcmp(g, "gearbox") == 0 ? S_GEAR_SOURCE
                          : strcmp(g, "panel") == 0 ? S_PANEL_SOURCE : S_MOTOR_SOURCE;
        const char *paren = strstr(o, " (");
        int plen = paren ? (int)(paren - o) : (int)strlen(o);
        if (d->text[src][0] && id != src)
            snprintf(buf, len, "datasheet: %.160s (%.*s)", d->text[src], plen, o);
        else
            snprintf(buf, len, "%.*s", plen, o);
    } else if (strcmp(o, "--calibrate") == 0) {
        snprintf(buf, len, "calibrated to test data (--calibrate)");
    } else if (strncmp(o, "--", 2) == 0 || strstr(o, "sheet") || strstr(o, "screen")) {
        snprintf(buf, len, "typed (%s)", o);
    } else {
        snprintf(buf, len, "design file %s", o);
    }
}

static void section_design(FILE *out, const design *d)
{
    fputs("## Design\n\n| key | value | unit | source |\n|---|---|---|---|\n", out);
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = &settings_table[i];
        char v[160], src[480];
        design_format_value(d, (settings_id)i, v, sizeof v);
        if (!v[0])
            continue; /* a text or datasheet figure not given */
        source_of(d, (settings_id)i, src, sizeof src);
        fprintf(out, "| %s.%s | ", s->group, s->name);
        md_cell(out, v);
        fputs(" | ", out);
        md_cell(out, s->type == SET_REAL ? s->display_unit : "");
        fputs(" | ", out);
        md_cell(out, src);
        fputs(" |\n", out);
    }
    fputc('\n', out);
}

static void fmt(char *buf, size_t len, double v, const char *f)
{
    if (isfinite(v))
        snprintf(buf, len, f, v);
    else
        snprintf(buf, len, "-");
}

static void section_results(FILE *out, const mdreport_input *in)
{
    fputs("## Results for the family\n\n"
          "| R_ext [ohm] | model | outcome | deploy time [s] | latch speed [deg/s] | "
          "peak speed [deg/s] | peak current [A] | latch kinetic energy [J] | energy in R_ext [J] |\n"
          "|---|---|---|---|---|---|---|---|---|\n", out);
    for (size_t k = 0; k < in->ncases; k++) {
        const run_case *c = &in->cases[k];
        const model_result *r = &c->run.model;
        if (c->status != DS_OK) {
            fprintf(out, "| %g | - | solver failed: ", c->r_ext);
            md_cell(out, c->error);
            fputs(" | | | | | | |\n", out);
            continue;
        }
        char t[32], l[32], p[32], i[32], ke[32], ex[32];
        fmt(t, sizeof t, r->deployed ? r->deploy_time : NAN, "%.4g");
        fmt(l, sizeof l, r->deployed ? r->latch_speed * DEG : NAN, "%.4g");
        fmt(p, sizeof p, r->peak_speed * DEG, "%.4g");
        fmt(i, sizeof i, r->peak_current, "%.4g");
        fmt(ke, sizeof ke, r->latch_ke, "%.4g");
        fmt(ex, sizeof ex, r->e_external, "%.4g");
        fprintf(out, "| %g | %s | %s | %s | %s | %s | %s | %s | %s |\n", c->r_ext,
                model_kind_name(r->used), model_outcome_name(r->outcome), t, l, p, i, ke, ex);
    }
    fputc('\n', out);    /* the lock-up, with a compliant latch (latch.stiffness > 0) */
    int lock = 0;
    for (size_t k = 0; k < in->ncases; k++)
        lock |= in->cases[k].status == DS_OK && in->cases[k].run.model.latch_compliant;
    if (!lock)
        return;
    fputs("Lock-up (the latch's contact law: MSL ElastoBacklash; the impact is in the deployment figure):\n\n"
          "| R_ext [ohm] | peak latch torque [N m] | peak gear torque [N m] | rebound [deg] | impacts | "
          "settled at [s] | latch damping [J] |\n|---|---|---|---|---|---|---|\n", out);
    for (size_t k = 0; k < in->ncases; k++) {
        const model_result *r = &in->cases[k].run.model;
        if (in->cases[k].status != DS_OK || !r->latch_compliant)
            continue;
        char a[32], b[32], c[32], t[32], e[32];
        int hit = run_latch_reached(r); /* (never reached: no latch quantities) */
        char n[32] = "-";
        fmt(a, sizeof a, hit ? r->latch_peak_torque : NAN, "%.4g");
        fmt(b, sizeof b, r->gear_peak_torque, "%.4g");
        fmt(c, sizeof c, hit ? r->latch_rebound * DEG : NAN, "%.4g");
        fmt(t, sizeof t, hit ? r->latch_settle_time : NAN, "%.4g");
        fmt(e, sizeof e, r->e_latch_damping, "%.4g");
        if (hit)
            snprintf(n, sizeof n, "%zu", r->latch_impacts);
        fprintf(out, "| %g | %s | %s | %s | %s | %s | %s |\n", in->cases[k].r_ext, a, b, c, n, t, e);
    }
    fputc('\n', out);
}

static void section_requirements(FILE *out, const mdreport_input *in)
{
    fputs("## Requirements\n\n", out);
    if (run_requirements_count(in->d) == 0) {
        fputs("The design sets no requirements (the `requirements` group of the design file). "
              "The motorisation margins are still checked against 0, as the standards say "
              "(see below).\n\n", out);
        return;
    }
    fputs("Each cell: the value, the signed margin to the limit and whether it passes.\n\n"
          "| requirement | limit |", out);
    for (size_t k = 0; k < in->ncases; k++)
        fprintf(out, " R_ext %g ohm |", in->cases[k].r_ext);
    fputs("\n|---|---|", out);
    for (size_t k = 0; k < in->ncases; k++)
        fputs("---|", out);
    fputc('\n', out);
    run_reqs q0;
    run_requirements_list(in->d, &q0);
    for (size_t j = 0; j < q0.n; j++) {
        double f;
        const char *u = run_quantity_unit(q0.r[j].q, &f);
        fprintf(out, "| %s | %s %.6g %s |", q0.r[j].name, q0.r[j].is_min ? ">=" : "<=",
                q0.r[j].limit / f, u);
        for (size_t k = 0; k < in->ncases; k++) {
            const run_case *c = &in->cases[k];
            if (c->status != DS_OK) {
                fputs(" solver failed |", out);
                continue;
            }
            const run_req *r = &c->run.reqs.r[j]; /* as run_family judged it */
            if (isfinite(r->value))
                fprintf(out, " %.5g (margin %+.3g) %s |", r->value / f, r->margin / f, r->pass ? "pass" : "**FAIL**");
            else if (isinf(r->value))
                fprintf(out, " %s |", r->pass ? "inf, pass" : "**FAIL**");
            else
                fputs(" no latch **FAIL** |", out);
        }
        fputc('\n', out);
    }
    fputc('\n', out);
}

static void margin_line(FILE *out, const char *name, const char *cite, const margin_value *v,
                        const margin_report *m)
{
    if (isfinite(v->min))
        fprintf(out, "| %s | %s | %s | %.4g | %.4g | %s |\n", name, cite,
                margin_factors_name(m->factors), v->min, v->angle * DEG, v->min >= 0 ? "pass" : "**FAIL**");
    else
        fprintf(out, "| %s | %s | %s | inf | - | pass (nothing resists) |\n", name, cite,
                margin_factors_name(m->factors));
}

static void section_margins(FILE *out, const mdreport_input *in)
{
    margin_inputs mi;
    margin_report m;
    margin_inputs_from_design(in->d, &mi);
    margin_compute(&mi, &m);
    fputs("## Motorisation margins\n\n"
          "Quasi-static, at the gear output, over the travel from the start to the latch angle "
          "(ECSS-E-ST-33-01C 4.7.5.3.1f leaves kinetic effects out: the damper's braking and the "
          "viscous friction are not resistive torques here). The spring is the actuator.\n\n"
          "| standard | clause, edition | factors | smallest margin | at angle [deg] | check (>= 0) |\n"
          "|---|---|---|---|---|---|\n", out);
    margin_line(out, "ECSS", MARGIN_ECSS_CITE, &m.ecss, &m);
    margin_line(out, "NASA", MARGIN_NASA_CITE, &m.nasa, &m);
    fprintf(out, "\nResistive torques (output side): friction FR %.6g N m (hinge %.6g, gearhead %.6g, "
            "motor %.6g N m x n / eta_b = %.6g), harness HA %.6g N m. ECSS Tmin = 2 x (FR and HA "
            "factored by Table 4-2) = %.6g N m against 0.8 x the spring torque (4.7.5.3.2e); NASA's "
            "factored resistance = %.6g N m against the spring torque as it is. Spring torque at the "
            "latch: %.6g N m.\n\n",
            mi.friction, design_get(in->d, S_PANEL_TF), design_get(in->d, S_GEAR_TF),
            design_get(in->d, S_MOTOR_TF), design_get(in->d, S_GEAR_N) * design_get(in->d, S_MOTOR_TF)
                                               / design_get(in->d, S_GEAR_ETA_B),
            mi.harness, m.ecss_tmin, m.nasa_resist, mi.k_s * (mi.th_pre - mi.th_latch));
    if (in->margin_svg)
        fprintf(out, "![Motorisation margins over the travel](%s)\n\n", in->margin_svg);
    else
        fputs("(No margin plot: with no resistive torque the margins are infinite.)\n\n", out);
}

/* One cell per requirement of D: pass or **FAIL** in run Q. */
/* A row's cell for each requirement column of C: its requirement of that
 * key, "-" where the row's design does not set it. */
static void req_cells(FILE *out, const report_columns *c, const run_reqs *q)
{
    for (size_t j = 0; j < c->nreq; j++) {
        const run_req *r = NULL;
        for (size_t k = 0; k < q->n && !r; k++)
            if (q->r[k].key == c->req_key[j])
                r = &q->r[k];
        fputs(!r ? " - |" : r->pass ? " pass |" : " **FAIL** |", out);
    }
}

/* The header cells of req_cells: the requirements' names. */
static void req_heads(FILE *out, const report_columns *c, const char *sep)
{
    for (size_t j = 0; j < c->nreq; j++)
        fprintf(out, sep ? "%s" : " %s |", sep ? sep : settings_table[c->req_key[j]].name);
}

/* Gather the warnings of the design a row of the cases or the worst cases
 * ran (run.h's run_texts), with its case and goal as the context. */
static void row_texts(run_texts *acc, const design *w, const char *case_name, const char *goal)
{
    diag_warnings dw = { 0 };
    char ctx[160];
    run_design_notes(w, &dw, NULL);
    snprintf(ctx, sizeof ctx, "case %s%s%s", case_name, goal ? ", " : "", goal ? goal : "");
    run_texts_add(acc, &dw, ctx);
}

/* The named cases (and the nominal design) at the design's R_ext. */
static ds_status cases_table(FILE *out, const design *d, design *w, run_texts *acc, diag *e)
{
    report_columns cols;
    report_columns_for(&cols, d, NULL, 0);
    ds_status cs = report_columns_add_cases(&cols, d, 1, d->ncases, e);
    if (cs != DS_OK)
        return cs;
    fprintf(out, "### Cases\n\nThe nominal design and each named case of the design file, at R_ext = %g ohm "
            "(circuit.external_resistance).\n\n| case | outcome | deploy time [s] | latch speed [deg/s] | "
            "latch kinetic energy [J] | peak current [A] |", design_get(d, S_CIRCUIT_REXT));
    req_heads(out, &cols, NULL);
    fputs("\n|---|---|---|---|---|---|", out);
    req_heads(out, &cols, "---|");
    fputc('\n', out);
    for (size_t c = 0; c <= d->ncases; c++) {
        run_result rr;
        const model_result *r = &rr.model;
        ds_status st = tol_case_design(d, c, w, e);
        if (st == DS_OK)
            st = run_design(w, &rr, e);
        if (st != DS_OK) {
            char why[sizeof e->msg];
            snprintf(why, sizeof why, "%s", e->msg);
            return diag_fail(e, st, "case %s: %s", tol_case_name(d, c), why);
        }
        char t[32], l[32], ke[32], i[32];
        fmt(t, sizeof t, r->deployed ? r->deploy_time : NAN, "%.4g");
        fmt(l, sizeof l, r->deployed ? r->latch_speed * DEG : NAN, "%.4g");
        fmt(ke, sizeof ke, r->latch_ke, "%.4g");
        fmt(i, sizeof i, r->peak_current, "%.4g");
        row_texts(acc, w, tol_case_name(d, c), NULL);
        fputs("| ", out);
        md_cell(out, tol_case_name(d, c));
        fprintf(out, " | %s | %s | %s | %s | %s |", model_outcome_name(r->outcome), t, l, ke, i);
        req_cells(out, &cols, &rr.reqs);
        fputc('\n', out);
    }
    fputc('\n', out);
    return DS_OK;
}

/* The ground test and orbit side by side (configs/ground-vs-orbit.cfg): the
 * cases named "ground" and "orbit" at the design's R_ext. */
static ds_status test_orbit_table(FILE *out, const design *d, design *w, diag *e)
{
    size_t idx[2] = { 0, 0 };
    static const char *const names[2] = { "ground", "orbit" };
    for (size_t c = 0; c < d->ncases; c++)
        for (int k = 0; k < 2; k++)
            if (strcmp(d->cases[c].name, names[k]) == 0)
                idx[k] = c + 1;
    if (!idx[0] || !idx[1])
        return DS_OK;
    model_result r[2];
    for (int k = 0; k < 2; k++) {
        run_result rr;
        ds_status st = tol_case_design(d, idx[k], w, e);
        if (st == DS_OK)
            st = run_design(w, &rr, e);
        if (st != DS_OK) {
            char why[sizeof e->msg];
            snprintf(why, sizeof why, "%s", e->msg);
            return diag_fail(e, st, "case %s: %s", names[k], why);
        }
        r[k] = rr.model;
    }
    fprintf(out, "### Test and orbit\n\nThe deployment test on the ground (case `ground`: gravity, air, the "
            "offload rig) and the deployment in orbit (case `orbit`), at R_ext = %g ohm. The difference is "
            "what the test shows that orbit will not (ECSS-E-ST-33-01C 4.8.2.1 c.2: \"air pressure, "
            "gravity effects, and test rigs perturbations\").\n\n"
            "| quantity | test prediction | orbit prediction | orbit - test |\n|---|---|---|---|\n",
            design_get(d, S_CIRCUIT_REXT));
    fprintf(out, "| outcome | %s | %s | |\n", model_outcome_name(r[0].outcome), model_outcome_name(r[1].outcome));
    const struct { const char *name; double v[2]; } rows[] = {
        { "deploy time [s]", { r[0].deployed ? r[0].deploy_time : NAN, r[1].deployed ? r[1].deploy_time : NAN } },
        { "latch speed [deg/s]", { r[0].deployed ? r[0].latch_speed * DEG : NAN,
                                   r[1].deployed ? r[1].latch_speed * DEG : NAN } },
        { "latch kinetic energy [J]", { r[0].latch_ke, r[1].latch_ke } },
        { "peak current [A]", { r[0].peak_current, r[1].peak_current } },
        { "energy to air drag [J]", { r[0].e_air, r[1].e_air } },
        { "energy to gravity [J]", { r[0].e_gravity, r[1].e_gravity } },
        { "energy to the offload rig [J]", { r[0].e_rig, r[1].e_rig } },
    };
    for (size_t k = 0; k < sizeof rows / sizeof rows[0]; k++) {
        char a[32], b[32], c[32];
        fmt(a, sizeof a, rows[k].v[0], "%.5g");
        fmt(b, sizeof b, rows[k].v[1], "%.5g");
        fmt(c, sizeof c, rows[k].v[1] - rows[k].v[0], "%+.3g");
        fprintf(out, "| %s | %s | %s | %s |\n", rows[k].name, a, b, c);
    }
    fputc('\n', out);
    return DS_OK;
}

/* The report's progress hook for one phase, as the studies' hooks call it. */
typedef struct phase_progress {
    const mdreport_input *in;
    const char *phase;
} phase_progress;

static int phase_progress_fn(size_t done, size_t total, void *user)
{
    const phase_progress *p = user;
    return p->in->progress(p->phase, done, total, p->in->progress_user);
}

/* SW receives the worst case's own warnings, as --worst-case gives them:
 * each row's run's, each goal's "not monotone", a margin below 0 within
 * the tolerances. */
static ds_status worst_table(FILE *out, const mdreport_input *in, run_texts *acc, diag_warnings *sw, diag *e)
{
    const design *d = in->d;
    phase_progress pp = { in, "the worst case" };
    tol_worst *w = malloc(sizeof *w);
    design *row = malloc(sizeof *row);
    if (!w || !row) {
        free(w);
        free(row);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    tol_memo *memo = tol_memo_new(); /* the two searches' runs (NULL: none) */
    ds_status st = tol_worst_case_memo(d, 0, d->ncases, in->progress ? phase_progress_fn : NULL, &pp, memo, w, e);
    if (st != DS_OK)
        goto cleanup;
    char how[256];
    tol_worst_describe(w, how, sizeof how);
    fprintf(out, "### Worst case\n\nSearched: %s", how);
    fprintf(out, ", at R_ext = %g ohm. Each row: the run that is worst for the goal, and the toleranced "
            "values that produce it.\n\n| worst case | case | value |", design_get(d, S_CIRCUIT_REXT));
    report_columns cols;
    report_columns_for(&cols, d, NULL, 0);
    if ((st = report_columns_add_cases(&cols, d, 1, d->ncases, e)) != DS_OK)
        goto cleanup;
    int nreq = cols.nreq > 0; /* (a case may set its own) */
    if (nreq)
        fputs(" requirements |", out);
    for (size_t k = 0; k < d->ntol; k++) {
        double f;
        const char *u = study_key_unit(d->tol[k].key, &f);
        fprintf(out, " %s.%s%s%s%s |", settings_table[d->tol[k].key].group, settings_table[d->tol[k].key].name,
                u[0] ? " [" : "", u, u[0] ? "]" : "");
    }
    fputs(nreq ? "\n|---|---|---|---|" : "\n|---|---|---|", out);
    for (size_t k = 0; k < d->ntol; k++)
        fputs("---|", out);
    fputc('\n', out);
    /* each goal's worst over the cases, then the cases' own worst cases
       that fail their case's requirement where that row does not */
    for (size_t i = 0; i < tol_worst_rows(w); i++) {
        const tol_worst_one *one = tol_worst_row(w, i);
        int g = (int)one->goal;
        if (!one->found)
            continue;
        double f;
        run_quantity q = tol_goal_quantity((tol_goal)g);
        const char *u = run_quantity_unit(q, &f);
        double v = run_quantity_value(&one->run.model, &one->run.margins, q);
        if ((st = tol_worst_design(d, one, row, e)) != DS_OK)
            goto cleanup;
        row_texts(acc, row, tol_case_name(d, one->case_index), tol_goal_name((tol_goal)g));
        diag_warnings one_w = { 0 };
        char ctx[160];
        snprintf(ctx, sizeof ctx, "case %s, %s", tol_case_name(d, one->case_index), tol_goal_name((tol_goal)g));
        run_result_texts(NULL, &one->run, NULL, &one_w, NULL);
        diag_warn_append(sw, &one_w, ctx);
        fprintf(out, "| %s | ", tol_goal_name((tol_goal)g));
        md_cell(out, tol_case_name(d, one->case_index));
        if (i >= TOL_GOALS)
            fputs(" (its own requirements)", out);
        if (isfinite(v))
            fprintf(out, " | %.5g %s |", v / f, u);
        else
            fprintf(out, " | %s |", model_outcome_name(one->run.model.outcome));
        if (nreq)
            fputs(one->run.reqs.n == 0 ? " - |" : one->run.reqs.all_pass ? " pass |" : " **FAIL** |", out);
        for (size_t k = 0; k < d->ntol; k++) {
            study_key_unit(d->tol[k].key, &f);
            fprintf(out, " %.6g |", one->values[k] / f);
        }
        fputc('\n', out);
    }
    if (nreq) {
        char verdict[2048];
        int fails, judged;
        tol_worst_verdict(d, w, &fails, &judged, verdict, sizeof verdict);
        fprintf(out, "\nVerdict: %s%s", fails ? "**" : "", verdict);
        fputs(fails ? "**\n" : "\n", out);
    }
    fputc('\n', out);
    for (int g = 0; g < TOL_GOALS; g++) {
        char why[1024];
        tol_worst_warning(d, w, (tol_goal)g, why, sizeof why);
        if (why[0])
            diag_warn(sw, "%s", why);
    }
    st = tol_margin_below_zero(d, 0, d->ncases, in->progress ? phase_progress_fn : NULL, &pp, memo, w, sw, e);
cleanup:
    tol_memo_free(memo);
    free(w);
    free(row);
    return st;
}

static void stat_row(FILE *out, const char *name, const char *unit, const mc_stat *s)
{
    if (s->n == 0) {
        fprintf(out, "| %s [%s] | - | - | - | - | - | - | 0 |\n", name, unit);
        return;
    }
    fprintf(out, "| %s [%s] | %.5g | %.5g | %.5g | %.5g | %.5g | %.5g | %zu |\n", name, unit, s->min, s->p01,
            s->median, s->mean, s->p99, s->max, s->n);
}

/* The Monte Carlo's table; how many samples had each run warning into SW
 * (the Warnings section), as --monte-carlo gives them. */
static ds_status mc_table(FILE *out, const mdreport_input *in, diag_warnings *sw, diag *e)
{
    const design *d = in->d;
    phase_progress pp = { in, "the Monte Carlo" };
    mc_record *recs = NULL;
    mc_reqs reqs;
    mc_summary s;
    mc_opts mo;
    memset(&mo, 0, sizeof mo);
    mo.samples = MDREPORT_MC_SAMPLES;
    mo.to = MDREPORT_MC_SAMPLES;
    mo.seed = MDREPORT_MC_SEED;
    mo.threads = cpus_threads(MC_THREADS_MAX); /* the samples do not depend on it */
    if (in->progress) {
        mo.progress = phase_progress_fn;
        mo.user = &pp;
    }
    ds_status st = mc_run(d, &mo, &recs, &reqs, e);
    if (st == DS_OK)
        st = mc_summarize(recs, (size_t)mo.samples, mo.seed, &reqs, &s, e);
    if (st == DS_OK)
        mc_run_warnings(recs, (size_t)mo.samples, sw);
    free(recs);
    if (st != DS_OK)
        return st;
    fprintf(out, "### Monte Carlo\n\n%llu samples of the nominal design within its tolerances, seed %llu, at "
            "R_ext = %g ohm (the command line's `--monte-carlo %llu --seed %llu` gives the same "
            "numbers; `--case NAME` samples a case). Deployed: %.6g %% of the samples",
            (unsigned long long)s.samples, (unsigned long long)s.seed, design_get(d, S_CIRCUIT_REXT),
            (unsigned long long)s.samples, (unsigned long long)s.seed, 100.0 * s.deployed_fraction);
    if (reqs.n)
        fprintf(out, "; yield (every requirement passes): %.6g %%", 100.0 * s.yield);
    fputs(".\n\n| quantity | min | p01 | median | mean | p99 | max | defined |\n"
          "|---|---|---|---|---|---|---|---|\n", out);
    stat_row(out, "deploy time", "s", &s.deploy_time_s);
    stat_row(out, "latch speed", "deg/s", &s.latch_speed_deg_s);
    stat_row(out, "latch kinetic energy", "J", &s.latch_kinetic_energy_j);
    stat_row(out, "peak current", "A", &s.peak_current_a);
    /* the lock-up's, as --monte-carlo prints them: with a compliant latch */
    if (s.latch_peak_torque_nm.n)
        stat_row(out, "latch peak torque", "N m", &s.latch_peak_torque_nm);
    if (s.gear_peak_torque_nm.n)
        stat_row(out, "gear peak torque", "N m", &s.gear_peak_torque_nm);
    if (reqs.n) {
        fputs("\n| requirement | fails in [% of the samples] |\n|---|---|\n", out);
        for (size_t k = 0; k < reqs.n; k++)
            fprintf(out, "| %s | %.6g%s |\n", reqs.name[k], 100.0 * s.fail_fraction[k],
                    (int)k == s.most_failed ? " (the most)" : "");
    }
    fputc('\n', out);
    return DS_OK;
}

/* What matters most (its own section, after the cases): each toleranced
 * key at its band's ends, the others nominal (sensitivity.h): the
 * deployment time's and the latch speed's (the peak current's where the
 * nominal design does not latch) rankings, as --sensitivity prints them. */
static void sens_table(FILE *out, const sens_result *s)
{
    /* where the nominal design does not latch, the peak current for the latch speed */
    const sens_qty qs[2] = { SENS_Q_DEPLOY_TIME, tornado_quantity(s) == SENS_Q_DEPLOY_TIME ? SENS_Q_LATCH_SPEED
                                                                                          : SENS_Q_PEAK_CURRENT };
    size_t idx[SENS_KEYS_MAX];
    char name[96], why[128];
    fprintf(out, "## Sensitivities\n\nEach toleranced key at the ends of its band, the others nominal "
            "(`--sensitivity` gives every quantity; %zu runs), largest swing first; the elasticity "
            "d ln y / d ln x at the nominal design by a central difference at +-%.3g %% of the key. "
            "The tornado chart of the deployment time (the peak current where the nominal design does not latch) is under [Plots](#plots).\n\n", s->runs, 100.0 * SENS_STEP);
    for (int j = 0; j < 2; j++) {
        sens_qty q = qs[j];
        char nom[64];
        if (isfinite(s->nominal.y[q]))
            snprintf(nom, sizeof nom, "nominal %.6g %s", s->nominal.y[q], sens_qty_unit(q));
        else
            snprintf(nom, sizeof nom, "none at the nominal design: it does not latch");
        fprintf(out, "| %s (%s): key | key_low | key_high | low | high | swing | elasticity |\n"
                "|---|---|---|---|---|---|---|\n", sens_qty_name(q), nom);
        sens_order(s, q, idx);
        for (size_t i = 0; i < s->nkeys; i++) {
            const sens_key *k = &s->k[idx[i]];
            double fac;
            const char *u = study_key_unit(k->key, &fac);
            fprintf(out, "| %s | %.6g%s%s | %.6g%s%s | ", design_key_name(k->key, name), k->low.x / fac,
                    u[0] ? " " : "", u, k->high.x / fac, u[0] ? " " : "", u);
            for (int end = 0; end < 2; end++) {
                double v = end ? k->high.y[q] : k->low.y[q];
                if (isfinite(v))
                    fprintf(out, "%.6g | ", v);
                else
                    fputs("- | ", out);
            }
            if (sens_qty_at_latch(q) && sens_outcome_changes(k, why, sizeof why))
                fprintf(out, "%s | ", why);
            else if (isfinite(sens_swing(k, q)))
                fprintf(out, "%.6g | ", sens_swing(k, q));
            else
                fputs("- | ", out);
            if (isfinite(k->elasticity[q]))
                fprintf(out, "%+.4g |\n", k->elasticity[q]);
            else
                fputs("- |\n", out);
        }
        fputc('\n', out);
    }
}

/* The design file's named cases, the worst case over its tolerances and a
 * Monte Carlo summary (tolerance.h, montecarlo.h), as the design has them. */
static ds_status section_cases(FILE *out, const mdreport_input *in, run_texts *acc, diag_warnings *sw, diag *e)
{
    const design *d = in->d;
    fputs("## Cases, worst case and Monte Carlo\n\n", out);
    if (d->ncases == 0 && d->ntol == 0) {
        fputs("The design has no named cases (`cases`) and no tolerances (`tolerances`): the family above "
              "is the whole study.\n\n", out);
        return DS_OK;
    }
    if (d->ncases == 0)
        fputs("The design has no named cases (`cases`).\n\n", out);
    else {
        design *w = malloc(sizeof *w);
        ds_status st = w ? cases_table(out, d, w, acc, e) : diag_fail(e, DS_ERR_NOMEM, "out of memory");
        if (st == DS_OK)
            st = test_orbit_table(out, d, w, e);
        free(w);
        if (st != DS_OK)
            return st;
    }
    if (d->ntol == 0) {
        fputs("The design has no tolerances (`tolerances`): no worst case or Monte Carlo.\n\n", out);
        return DS_OK;
    }
    ds_status st = worst_table(out, in, acc, sw, e);
    return st == DS_OK ? mc_table(out, in, sw, e) : st;
}

static void list(FILE *out, const char *head, const diag_warnings *w, size_t *count)
{
    for (size_t k = 0; k < w->n; k++) {
        fprintf(out, "- %s", head);
        md_cell(out, w->msg[k]);
        fputc('\n', out);
        (*count)++;
    }
    if (w->dropped)
        fprintf(out, "- ... and %zu more like these\n", w->dropped);
}

/* ACC: the warnings of the designs the cases and worst cases ran (each
 * with its case), or none: the design's own. */
static void section_warnings(FILE *out, const mdreport_input *in, const run_texts *acc, const diag_warnings *sw)
{
    diag_warnings dw = { 0 }, rw = { 0 }, notes = { 0 };
    size_t count = 0;
    run_design_notes(in->d, acc->rows ? NULL : &dw, &notes);
    if (acc->rows) {
        /* the family's rows are the nominal design's: its texts first */
        run_design_notes(in->d, &dw, NULL);
        diag_warnings more = { 0 };
        run_texts_list(acc, &more);
        for (size_t k = 0; k < more.n; k++) {
            size_t j = 0;
            while (j < dw.n && strcmp(dw.msg[j], more.msg[k]) != 0)
                j++;
            if (j == dw.n)
                diag_warn_copy(&dw, &more, k, NULL);
        }
        dw.dropped += more.dropped;
    }
    for (size_t k = 0; k < in->ncases; k++) {
        if (in->cases[k].status != DS_OK)
            diag_warn(&rw, "R_ext %g ohm: %s", in->cases[k].r_ext, in->cases[k].error);
        else
            diag_warn_append(&rw, &in->cases[k].warnings, NULL);
    }
    fputs("## Warnings\n\n", out);
    list(out, "", &dw, &count);
    list(out, "", &rw, &count);
    list(out, "", sw, &count);
    if (in->extra)
        list(out, "", in->extra, &count);
    if (count == 0)
        fputs("None.\n", out);
    fputs("\n## Notes\n\n", out);
    count = 0;
    list(out, "", &notes, &count);
    if (count == 0)
        fputs("None.\n", out);
    fputc('\n', out);
}

ds_status mdreport_write(FILE *out, const mdreport_input *in, diag *e)
{
    char when[64] = "";
    time_t now = time(NULL);
    struct tm tmv;
    if (gmtime_r(&now, &tmv))
        strftime(when, sizeof when, "%Y-%m-%d %H:%M UTC", &tmv);
    fputs("# Design report: ", out);
    md_cell(out, in->d->path[0] ? in->d->path : "design");
    fprintf(out, "\n\nWritten by deploysim %s on %s. Model: the paper's panel-spring-gearhead-motor "
            "system (sections III-V) with the gearhead's efficiencies and Coulomb friction; units SI "
            "unless shown.\n\n", DEPLOYSIM_VERSION, when);
    fprintf(out, "Sections: %s[Design](#design), [Results for the family](#results-for-the-family), "
          "[Requirements](#requirements), [Motorisation margins](#motorisation-margins), "
          "[Cases, worst case and Monte Carlo](#cases-worst-case-and-monte-carlo), %s%s"
          "[Warnings](#warnings), [Plots](#plots).\n\n",
            in->calibration ? "[Calibration to test data](#calibration-to-test-data), " : "",
            in->trade ? "[Hardware trade](#hardware-trade), " : "",
            in->sens ? "[Sensitivities](#sensitivities), " : "");
    if (in->calibration) {
        fputs("## Calibration to test data\n\nThe design's values marked \"calibrated\" were fitted "
              "to these measurements (deploysim --calibrate):\n\n```\n", out);
        fputs(in->calibration, out);
        fputs("```\n\n", out);
    }
    section_design(out, in->d);
    section_results(out, in);
    section_requirements(out, in);
    section_margins(out, in);
    run_texts *acc = calloc(1, sizeof *acc);
    diag_warnings *sw = calloc(1, sizeof *sw);
    ds_status st = acc && sw ? section_cases(out, in, acc, sw, e) : diag_fail(e, DS_ERR_NOMEM, "out of memory");
    if (st == DS_OK && in->trade) {
        fputs("## Hardware trade\n\n", out);
        fputs(in->trade, out);
    }
    if (st == DS_OK && in->sens)
        sens_table(out, in->sens);
    if (st == DS_OK)
        section_warnings(out, in, acc, sw);
    free(acc);
    free(sw);
    if (st != DS_OK)
        return st;
    fputs("## Plots\n\n", out);
    if (in->family_svg)
        fprintf(out, "![Panel angle and speed of the family](%s)\n\n", in->family_svg);
    if (in->margin_svg)
        fprintf(out, "![Motorisation margins](%s)\n\n", in->margin_svg);
    if (in->tornado_svg)
        fprintf(out, "![Tornado chart: what moves %s, one toleranced key at a time](%s)\n\n",
                in->sens && tornado_quantity(in->sens) == SENS_Q_PEAK_CURRENT
                    ? "the peak current (the nominal design does not latch)" : "the deployment time",
                in->tornado_svg);
    if (ferror(out))
        return diag_fail(e, DS_ERR_IO, "cannot write the report: %s", strerror(errno ? errno : EIO));
    return DS_OK;
}
