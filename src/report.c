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
    if (r->outcome == OUTCOME_STALLED)
        diag_warn(w, "R_ext %g ohm: the panel stalls at %.4g deg after %.4g s and does not latch",
                  r->r_ext, r->final_angle / UNITS_DEG, r->final_time);
    else if (r->outcome == OUTCOME_NOT_STARTED)
        diag_warn(w, "R_ext %g ohm: the spring torque does not overcome the friction at the "
                  "start angle: the panel does not move", r->r_ext);
    else if (r->outcome == OUTCOME_TIMEOUT)
        diag_warn(w, "R_ext %g ohm: not latched within simulation.max_time (%.4g s), at %.4g deg",
                  r->r_ext, r->final_time, r->final_angle / UNITS_DEG);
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
                    "energy_imbalance,steps,rejected_steps,rhs_evals," MARGIN_CSV_COLUMNS "warnings"
/* the motorisation margins (margin.h); an empty cell: nothing resists */
#define MARGIN_CSV_COLUMNS "margin_ecss_min,margin_ecss_angle_deg,margin_nasa_min," \
                           "margin_nasa_angle_deg,margin_factors,"

/* The "margins" object of a JSON row (margin.h): edition, clause and factor
 * set with each standard's minimum over the travel and where it occurs. */
static void json_margins(FILE *out, const margin_report *m)
{
    const struct { const char *key, *cite; const margin_value *v; } std[2] = {
        { MARGIN_ECSS_KEY, MARGIN_ECSS_CITE, &m->ecss },
        { MARGIN_NASA_KEY, MARGIN_NASA_CITE, &m->nasa },
    };
    fputs(",\"margins\":{", out);
    for (int k = 0; k < 2; k++) {
        fprintf(out, "%s\"%s\":{\"min\":", k ? "," : "", std[k].key);
        if (isfinite(std[k].v->min))
            fprintf(out, "%.10g,\"angle_deg\":%.10g", std[k].v->min, std[k].v->angle / UNITS_DEG);
        else
            fputs("null,\"angle_deg\":null", out);
        fprintf(out, ",\"factors\":\"%s\",\"standard\":\"%s\"}", margin_factors_name(m->factors),
                std[k].cite);
    }
    fputc('}', out);
}

static void csv_margins(FILE *out, const margin_report *m)
{
    const margin_value *v[2] = { &m->ecss, &m->nasa };
    for (int k = 0; k < 2; k++) {
        csv_num(out, v[k]->min);
        csv_num(out, isfinite(v[k]->min) ? v[k]->angle / UNITS_DEG : NAN);
    }
    fprintf(out, ",%s", margin_factors_name(m->factors));
}

/* A margin for the text table: "inf" when nothing resists. */
static void text_margin(char *buf, size_t len, const margin_report *m, const margin_value *v)
{
    if (!m->valid)
        snprintf(buf, len, "-");
    else if (isfinite(v->min))
        snprintf(buf, len, "%.4g", v->min);
    else
        snprintf(buf, len, "inf");
}

void report_begin(FILE *out, report_format f, const char *design_name)
{
    switch (f) {
    case REPORT_TEXT:
        fprintf(out, "deploysim: %s\n", design_name);
        fprintf(out, "%8s  %-7s  %-10s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s  %8s  %8s\n",
                "R_ext", "model", "outcome", "deploy", "latch", "peak", "peak I", "final",
                "latch KE", "E(R_ext)", "steps", "m ECSS", "m NASA");
        fprintf(out, "%8s  %-7s  %-10s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s  %8s  %8s\n",
                "[ohm]", "", "", "[s]", "[deg/s]", "[deg/s]", "[A]", "[deg]", "[J]", "[J]", "", "", "");
        break;
    case REPORT_CSV:
        fputs(CSV_COLUMNS "\n", out);
        break;
    case REPORT_JSON:
        break;
    }
}

static const char *outcome_word(model_outcome o)
{
    switch (o) {
    case OUTCOME_LATCHED: return "latched";
    case OUTCOME_STALLED: return "stalled";
    case OUTCOME_NOT_STARTED: return "not_started";
    case OUTCOME_TIMEOUT: return "timeout";
    }
    return "?";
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
        char me[32], mn[32];
        text_margin(me, sizeof me, &r->margins, &r->margins.ecss);
        text_margin(mn, sizeof mn, &r->margins, &r->margins.nasa);
        fprintf(out, "%8g  %-7s  %-10s  %9s  %10s  %10.6g  %9.4g  %9.6g  %10.4g  %10.4g  %7zu  %8s  %8s\n",
                r->r_ext, model_kind_name(r->used), outcome_word(r->outcome), t, l,
                r->peak_speed * deg, r->peak_current, r->final_angle * deg, r->latch_ke,
                r->e_external, r->steps, me, mn);
        break;
    }
    case REPORT_JSON:
        fprintf(out, "{\"r_ext_ohm\":%.10g,\"model\":\"%s\",\"outcome\":\"%s\",\"deployed\":%s",
                r->r_ext, model_kind_name(r->used), outcome_word(r->outcome),
                r->deployed ? "true" : "false");
        json_num(out, "deploy_time_s", r->deployed ? r->deploy_time : NAN);
        json_num(out, "latch_speed_deg_s", r->deployed ? r->latch_speed * deg : NAN);
        json_num(out, "peak_speed_deg_s", r->peak_speed * deg);
        json_num(out, "peak_current_a", r->peak_current);
        json_num(out, "final_angle_deg", r->final_angle * deg);
        json_num(out, "final_time_s", r->final_time);
        json_num(out, "latch_kinetic_energy_j", r->latch_ke);
        json_num(out, "energy_spring_j", r->e_spring);
        json_num(out, "energy_external_resistor_j", r->e_external);
        json_num(out, "energy_winding_j", r->e_winding);
        json_num(out, "energy_viscous_j", r->e_viscous);
        json_num(out, "energy_coulomb_j", r->e_coulomb);
        json_num(out, "energy_gear_j", r->e_gear);
        json_num(out, "energy_magnetic_j", r->e_magnetic);
        json_num(out, "energy_imbalance", r->energy_imbalance);
        fprintf(out, ",\"steps\":%zu,\"rejected_steps\":%zu,\"rhs_evals\":%zu,\"gear_mode_switches\":%zu",
                r->steps, r->rejected, r->rhs_evals, r->mode_switches);
        if (r->margins.valid)
            json_margins(out, &r->margins);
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
        fprintf(out, "%.10g,%s,%s,%s", r->r_ext, model_kind_name(r->used), outcome_word(r->outcome),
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
        if (r->margins.valid)
            csv_margins(out, &r->margins);
        else
            fputs(",,,,,", out);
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
