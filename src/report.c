/* report: formatting of batch results (see include/report.h). */
#include "report.h"

#include <math.h>
#include <string.h>

#include "units.h"

int report_format_parse(const char *s, report_format *f)
{
    if (strcmp(s, "text") == 0) *f = REPORT_TEXT;
    else if (strcmp(s, "json") == 0) *f = REPORT_JSON;
    else if (strcmp(s, "csv") == 0) *f = REPORT_CSV;
    else return -1;
    return 0;
}

void report_run_warnings(const model_result *r, diag_warnings *w)
{
    if (fabs(r->energy_imbalance) > 1e-2)
        diag_warn(w, "R_ext %g ohm: the energy balance is off by %.3g%% of the spring energy "
                  "(k_e and k_t disagree in SI)", r->r_ext, 100.0 * r->energy_imbalance);
    if (r->outcome != OUTCOME_LATCHED) {
        char what[200];
        model_outcome_describe(r, what, sizeof what);
        diag_warn(w, "R_ext %g ohm: the panel does not latch: %s", r->r_ext, what);
    }
}

void report_json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(out, "\\%c", *p);
        else if (*p == '\n')
            fputs("\\n", out);
        else if (*p < 0x20)
            fprintf(out, "\\u%04x", *p);
        else
            fputc(*p, out);
    }
    fputc('"', out);
}

/* A number for JSON: finite with 10 significant digits, else null. */
static void json_num(FILE *out, const char *key, double v)
{
    if (isfinite(v))
        fprintf(out, ",\"%s\":%.10g", key, v);
    else
        fprintf(out, ",\"%s\":null", key);
}

static void csv_num(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, ",%.10g", v);
    else
        fputc(',', out);
}

#define CSV_COLUMNS "r_ext_ohm,model,outcome,deployed,deploy_time_s,latch_speed_deg_s," \
                    "peak_speed_deg_s,peak_current_a,final_angle_deg,final_time_s," \
                    "latch_kinetic_energy_j,energy_spring_j,energy_external_resistor_j," \
                    "energy_winding_j,energy_viscous_j,energy_coulomb_j,energy_gear_j," \
                    "energy_imbalance,steps,rejected_steps,rhs_evals,max_angle_deg,rest_angle_deg," \
                    "rest_time_s,latch_kinetic_energy_panel_j,warnings"

void report_columns_for(report_columns *c, const design *d, const settings_id *sweep, size_t nsweep)
{
    memset(c, 0, sizeof *c);
    model_result none;
    study_reqs q;
    memset(&none, 0, sizeof none);
    study_requirements_eval(d, &none, &q);
    c->nreq = q.n;
    for (size_t k = 0; k < q.n; k++)
        c->req_key[k] = q.r[k].key;
    c->nsweep = nsweep < STUDY_MAX_AXES ? nsweep : STUDY_MAX_AXES;
    for (size_t k = 0; k < c->nsweep; k++)
        c->sweep_key[k] = sweep[k];
}

static void key_name(settings_id id, char *buf, size_t len)
{
    snprintf(buf, len, "%s.%s", settings_table[id].group, settings_table[id].name);
}

void report_begin(FILE *out, report_format f, const char *design_name)
{
    report_begin_cols(out, f, design_name, NULL);
}

void report_begin_cols(FILE *out, report_format f, const char *design_name, const report_columns *c)
{
    static const report_columns none = { 0 };
    char name[96];
    if (!c)
        c = &none;
    switch (f) {
    case REPORT_TEXT:
        fprintf(out, "deploysim: %s\n", design_name);
        fprintf(out, "%8s  %-7s  %-22s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s",
                "R_ext", "model", "outcome", "deploy", "latch", "peak", "peak I", "final",
                "latch KE", "E(R_ext)", "steps");
        for (size_t k = 0; k < c->nsweep; k++) {
            key_name(c->sweep_key[k], name, sizeof name);
            fprintf(out, "  %14.14s", name);
        }
        for (size_t k = 0; k < c->nreq; k++)
            fprintf(out, "  %16.16s", settings_table[c->req_key[k]].name);
        fputc('\n', out);
        fprintf(out, "%8s  %-7s  %-22s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s",
                "[ohm]", "", "", "[s]", "[deg/s]", "[deg/s]", "[A]", "[deg]", "[J]", "[J]", "");
        for (size_t k = 0; k < c->nsweep; k++)
            fprintf(out, "  %14s", settings_table[c->sweep_key[k]].display_unit);
        for (size_t k = 0; k < c->nreq; k++)
            fprintf(out, "  %16s", settings_table[c->req_key[k]].display_unit);
        fputc('\n', out);
        break;
    case REPORT_CSV:
        fputs(CSV_COLUMNS, out);
        for (size_t k = 0; k < c->nsweep; k++) {
            key_name(c->sweep_key[k], name, sizeof name);
            fprintf(out, ",%s", name);
        }
        for (size_t k = 0; k < c->nreq; k++) {
            const char *n = settings_table[c->req_key[k]].name;
            fprintf(out, ",%s_limit,%s_value,%s_margin,%s_margin_rel,%s_pass", n, n, n, n, n);
        }
        if (c->solved)
            fputs(",solved_key,solved_value,solved_target,solved_residual", out);
        if (c->window)
            fputs(",design_window,min_margin_rel", out);
        fputc('\n', out);
        break;
    case REPORT_JSON:
        break;
    }
}

void report_run(FILE *out, report_format f, const model_result *r,
                const diag_warnings *design_w, const diag_warnings *notes)
{
    report_run_ex(out, f, r, design_w, notes, NULL, NULL);
}

/* A requirement's SI value in its display unit (the settings table's). */
static double req_shown(settings_id key, double v)
{
    double factor;
    study_key_unit(key, &factor);
    return v / factor;
}

static void json_extras(FILE *out, const report_columns *c, const report_extra *x)
{
    char name[96];
    if (x->reqs) {
        fputs(",\"requirements\":[", out);
        for (size_t k = 0; k < x->reqs->n; k++) {
            const study_req *q = &x->reqs->r[k];
            fprintf(out, "%s{\"name\":\"%s\"", k ? "," : "", q->name);
            json_num(out, "limit", q->limit);
            json_num(out, "value", q->value);
            json_num(out, "margin", q->margin);
            json_num(out, "margin_rel", q->margin_rel);
            fprintf(out, ",\"pass\":%s}", q->pass ? "true" : "false");
        }
        fputc(']', out);
    }
    if (c->nsweep) {
        fputs(",\"sweep\":{", out);
        for (size_t k = 0; k < c->nsweep; k++) {
            key_name(c->sweep_key[k], name, sizeof name);
            fprintf(out, "%s\"%s\":%.17g", k ? "," : "", name, x->sweep_value[k]);
        }
        fputc('}', out);
    }
    if (c->solved) {
        key_name(x->solved_key, name, sizeof name);
        fprintf(out, ",\"solved\":{\"key\":\"%s\",\"value\":%.17g", name, x->solved_value);
        json_num(out, "target", x->solved_target);
        json_num(out, "residual", x->solved_residual);
        fputc('}', out);
    }
}

static void csv_extras(FILE *out, const report_columns *c, const report_extra *x)
{
    char name[96];
    for (size_t k = 0; k < c->nsweep; k++)
        fprintf(out, ",%.17g", x->sweep_value[k]);
    for (size_t k = 0; k < c->nreq; k++) {
        const study_req *q = x->reqs && k < x->reqs->n ? &x->reqs->r[k] : NULL;
        if (!q) {
            fputs(",,,,,", out);
            continue;
        }
        csv_num(out, q->limit);
        csv_num(out, q->value);
        csv_num(out, q->margin);
        csv_num(out, q->margin_rel);
        fputs(q->pass ? ",true" : ",false", out);
    }
    if (c->solved) {
        key_name(x->solved_key, name, sizeof name);
        fprintf(out, ",%s,%.17g", name, x->solved_value);
        csv_num(out, x->solved_target);
        csv_num(out, x->solved_residual);
    }
    if (c->window) {
        fputs(",\"", out);
        for (size_t j = 0; x->window && j < x->window->nwindows; j++)
            fprintf(out, "%s%.17g:%.17g", j ? ";" : "", x->window->from[j], x->window->to[j]);
        fputc('"', out);
        csv_num(out, x->window ? x->window->min_margin_rel : NAN);
    }
}

static void text_extras(FILE *out, const report_columns *c, const report_extra *x)
{
    for (size_t k = 0; k < c->nsweep; k++)
        fprintf(out, "  %14.6g", req_shown(c->sweep_key[k], x->sweep_value[k]));
    for (size_t k = 0; k < c->nreq; k++) {
        const study_req *q = x->reqs && k < x->reqs->n ? &x->reqs->r[k] : NULL;
        char cell[48];
        if (!q)
            snprintf(cell, sizeof cell, "-");
        else if (!isfinite(q->margin))
            snprintf(cell, sizeof cell, "- FAIL");
        else
            snprintf(cell, sizeof cell, "%+.4g %s", req_shown(q->key, q->margin), q->pass ? "ok" : "FAIL");
        fprintf(out, "  %16s", cell);
    }
}

void report_run_ex(FILE *out, report_format f, const model_result *r, const diag_warnings *design_w,
                   const diag_warnings *notes, const report_columns *c, const report_extra *x)
{
    static const report_columns no_cols = { 0 };
    static const report_extra no_extra = { 0 };
    if (!c) c = &no_cols;
    if (!x) x = &no_extra;
    diag_warnings rw = { 0 };
    report_run_warnings(r, &rw);
    const double deg = 1.0 / UNITS_DEG;
    switch (f) {
    case REPORT_TEXT: {
        char t[32] = "-", l[32] = "-";
        if (r->deployed) {
            snprintf(t, sizeof t, "%.6g", r->deploy_time);
            snprintf(l, sizeof l, "%.6g", r->latch_speed * deg);
        }
        fprintf(out, "%8g  %-7s  %-22s  %9s  %10s  %10.6g  %9.4g  %9.6g  %10.4g  %10.4g  %7zu",
                r->r_ext, model_kind_name(r->used), model_outcome_name(r->outcome), t, l,
                r->peak_speed * deg, r->peak_current, r->final_angle * deg, r->latch_ke,
                r->e_external, r->steps);
        text_extras(out, c, x);
        fputc('\n', out);
        break;
    }
    case REPORT_JSON:
        fprintf(out, "{\"r_ext_ohm\":%.10g,\"model\":\"%s\",\"outcome\":\"%s\",\"deployed\":%s",
                r->r_ext, model_kind_name(r->used), model_outcome_name(r->outcome),
                r->deployed ? "true" : "false");
        json_num(out, "deploy_time_s", r->deployed ? r->deploy_time : NAN);
        json_num(out, "latch_speed_deg_s", r->deployed ? r->latch_speed * deg : NAN);
        json_num(out, "peak_speed_deg_s", r->peak_speed * deg);
        json_num(out, "peak_current_a", r->peak_current);
        json_num(out, "final_angle_deg", r->final_angle * deg);
        json_num(out, "final_time_s", r->final_time);
        json_num(out, "max_angle_deg", r->max_angle * deg);
        json_num(out, "rest_angle_deg", r->rest_angle * deg);
        json_num(out, "rest_time_s", r->rest_time);
        json_num(out, "latch_kinetic_energy_j", r->latch_ke);
        json_num(out, "latch_kinetic_energy_panel_j", r->latch_ke_panel);
        json_num(out, "energy_spring_j", r->e_spring);
        json_num(out, "energy_external_resistor_j", r->e_external);
        json_num(out, "energy_winding_j", r->e_winding);
        json_num(out, "energy_viscous_j", r->e_viscous);
        json_num(out, "energy_coulomb_j", r->e_coulomb);
        json_num(out, "energy_gear_j", r->e_gear);
        json_num(out, "energy_magnetic_j", r->e_magnetic);
        json_num(out, "energy_imbalance", r->energy_imbalance);
        fprintf(out, ",\"steps\":%zu,\"rejected_steps\":%zu,\"rhs_evals\":%zu,\"gear_mode_switches\":%zu"
                ",\"reversals\":%zu,\"sticks\":%zu",
                r->steps, r->rejected, r->rhs_evals, r->mode_switches, r->reversals, r->sticks);
        fputs(",\"warnings\":[", out);
        for (size_t k = 0; k < design_w->n + rw.n; k++) {
            if (k) fputc(',', out);
            report_json_string(out, k < design_w->n ? design_w->msg[k] : rw.msg[k - design_w->n]);
        }
        fputs("],\"notes\":[", out);
        for (size_t k = 0; k < notes->n; k++) {
            if (k) fputc(',', out);
            report_json_string(out, notes->msg[k]);
        }
        fputc(']', out);
        json_extras(out, c, x);
        fputs("}\n", out);
        break;
    case REPORT_CSV:
        fprintf(out, "%.10g,%s,%s,%s", r->r_ext, model_kind_name(r->used), model_outcome_name(r->outcome),
                r->deployed ? "true" : "false");
        csv_num(out, r->deployed ? r->deploy_time : NAN);
        csv_num(out, r->deployed ? r->latch_speed * deg : NAN);
        csv_num(out, r->peak_speed * deg);
        csv_num(out, r->peak_current);
        csv_num(out, r->final_angle * deg);
        csv_num(out, r->final_time);
        csv_num(out, r->latch_ke);
        csv_num(out, r->e_spring);
        csv_num(out, r->e_external);
        csv_num(out, r->e_winding);
        csv_num(out, r->e_viscous);
        csv_num(out, r->e_coulomb);
        csv_num(out, r->e_gear);
        csv_num(out, r->energy_imbalance);
        fprintf(out, ",%zu,%zu,%zu", r->steps, r->rejected, r->rhs_evals);
        csv_num(out, r->max_angle * deg);
        csv_num(out, r->rest_angle * deg);
        csv_num(out, r->rest_time);
        csv_num(out, r->latch_ke_panel);
        fputs(",\"", out);
        for (size_t k = 0; k < design_w->n + rw.n; k++) {
            const char *m = k < design_w->n ? design_w->msg[k] : rw.msg[k - design_w->n];
            if (k) fputs("; ", out);
            for (; *m; m++) {
                if (*m == '"') fputc('"', out);
                fputc(*m, out);
            }
        }
        fputc('"', out);
        csv_extras(out, c, x);
        fputc('\n', out);
        break;
    }
}

void report_end(FILE *out, report_format f, const diag_warnings *design_w,
                const diag_warnings *runs_w, const diag_warnings *notes)
{
    if (f != REPORT_TEXT)
        return;
    for (size_t k = 0; k < notes->n; k++)
        fprintf(out, "note: %s\n", notes->msg[k]);
    for (size_t k = 0; k < design_w->n; k++)
        fprintf(out, "warning: %s\n", design_w->msg[k]);
    for (size_t k = 0; k < runs_w->n; k++)
        fprintf(out, "warning: %s\n", runs_w->msg[k]);
    if (runs_w->dropped)
        fprintf(out, "warning: ... and %zu more like these\n", runs_w->dropped);
}

void report_window(FILE *out, report_format f, const study_window *w, const study_search *s)
{
    char name[96], text[2048];
    key_name(s->key, name, sizeof name);
    switch (f) {
    case REPORT_JSON:
        fprintf(out, "{\"key\":\"%s\",\"windows\":[", name);
        for (size_t j = 0; j < w->nwindows; j++)
            fprintf(out, "%s[%.17g,%.17g]", j ? "," : "", w->from[j], w->to[j]);
        fputc(']', out);
        if (isfinite(w->recommended))
            fprintf(out, ",\"recommended\":%.17g", w->recommended);
        else
            fputs(",\"recommended\":null", out);
        json_num(out, "min_margin_rel", w->min_margin_rel);
        if (w->nwindows == 0) {
            fputs(",\"excluded\":[", out);
            for (size_t i = 0; i < w->nreq; i++) {
                fprintf(out, "%s{\"name\":\"%s\",\"fails\":[", i ? "," : "", w->excl[i].name);
                for (size_t m = 0; m < w->excl[i].nfail; m++)
                    fprintf(out, "%s[%.17g,%.17g]", m ? "," : "", w->excl[i].fail_from[m], w->excl[i].fail_to[m]);
                fputs("]}", out);
            }
            fputc(']', out);
        }
        fputs("}\n", out);
        break;
    case REPORT_TEXT:
        study_window_explain(w, s, text, sizeof text);
        fprintf(out, "design window: %s\n", text);
        break;
    case REPORT_CSV:
        break;
    }
}
