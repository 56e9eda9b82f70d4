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

void report_begin(FILE *out, report_format f, const char *design_name)
{
    switch (f) {
    case REPORT_TEXT:
        fprintf(out, "deploysim: %s\n", design_name);
        fprintf(out, "%8s  %-7s  %-22s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s\n",
                "R_ext", "model", "outcome", "deploy", "latch", "peak", "peak I", "final",
                "latch KE", "E(R_ext)", "steps");
        fprintf(out, "%8s  %-7s  %-22s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s\n",
                "[ohm]", "", "", "[s]", "[deg/s]", "[deg/s]", "[A]", "[deg]", "[J]", "[J]", "");
        break;
    case REPORT_CSV:
        fputs(CSV_COLUMNS "\n", out);
        break;
    case REPORT_JSON:
        break;
    }
}

void report_run(FILE *out, report_format f, const model_result *r,
                const diag_warnings *design_w, const diag_warnings *notes)
{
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
        fprintf(out, "%8g  %-7s  %-22s  %9s  %10s  %10.6g  %9.4g  %9.6g  %10.4g  %10.4g  %7zu\n",
                r->r_ext, model_kind_name(r->used), model_outcome_name(r->outcome), t, l,
                r->peak_speed * deg, r->peak_current, r->final_angle * deg, r->latch_ke,
                r->e_external, r->steps);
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
        fputs("]}\n", out);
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
        fputs("\"\n", out);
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
