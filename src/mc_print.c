/* SPDX-License-Identifier: MIT */
/* mc_print: the Monte Carlo summary as JSON, text or CSV (see
 * include/mc_print.h). */
#include "mc_print.h"

#include <math.h>

#include "fmtnum.h"

/* %.10g with '.', or null. */
static void json_num(FILE *out, double v)
{
    char t[FMTNUM_MAX];
    fmtnum_json(v, 0, t);
    fputs(t, out);
}

static void json_stat(FILE *out, const char *name, const mc_stat *st)
{
    fprintf(out, ", \"%s\": {\"min\": ", name);
    json_num(out, st->min);
    fputs(", \"p01\": ", out);
    json_num(out, st->p01);
    fputs(", \"median\": ", out);
    json_num(out, st->median);
    fputs(", \"mean\": ", out);
    json_num(out, st->mean);
    fputs(", \"p99\": ", out);
    json_num(out, st->p99);
    fputs(", \"max\": ", out);
    json_num(out, st->max);
    fputc('}', out);
}

void mc_print_json(FILE *out, const mc_summary *s, const mc_reqs *reqs)
{
    fprintf(out, "{\"monte_carlo\": {\"samples\": %llu, \"seed\": %llu, \"deployed_fraction\": ",
            (unsigned long long)s->samples, (unsigned long long)s->seed);
    json_num(out, s->deployed_fraction);
    fputs(", \"yield\": ", out);
    json_num(out, s->yield);
    json_stat(out, "deploy_time_s", &s->deploy_time_s);
    json_stat(out, "latch_speed_deg_s", &s->latch_speed_deg_s);
    json_stat(out, "latch_kinetic_energy_j", &s->latch_kinetic_energy_j);
    json_stat(out, "peak_current_a", &s->peak_current_a);
    if (s->latch_peak_torque_nm.n)
        json_stat(out, "latch_peak_torque_nm", &s->latch_peak_torque_nm);
    if (s->gear_peak_torque_nm.n)
        json_stat(out, "gear_peak_torque_nm", &s->gear_peak_torque_nm);
    if (reqs->n) {
        fputs(", \"most_failed_requirement\": ", out);
        if (s->most_failed >= 0)
            fprintf(out, "\"%s\"", reqs->name[s->most_failed]);
        else
            fputs("null", out);
        fputs(", \"requirement_fail_fraction\": {", out);
        for (size_t k = 0; k < reqs->n; k++) {
            fprintf(out, "%s\"%s\": ", k ? ", " : "", reqs->name[k]);
            json_num(out, s->fail_fraction[k]);
        }
        fputc('}', out);
    }
    fputs("}}\n", out);
}

static void text_stat(FILE *out, const char *name, const char *unit, const mc_stat *st)
{
    fprintf(out, "%-24s %-6s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g %9zu\n", name, unit, st->min, st->p01,
            st->median, st->mean, st->p99, st->max, st->n);
}

void mc_print_text(FILE *out, const mc_summary *s, const mc_reqs *reqs)
{
    fprintf(out, "monte carlo: %llu samples, seed %llu; deployed %.6g %%", (unsigned long long)s->samples,
            (unsigned long long)s->seed, 100.0 * s->deployed_fraction);
    if (reqs->n)
        fprintf(out, "; yield %.6g %% (every requirement passes)", 100.0 * s->yield);
    fprintf(out, "\n%-24s %-6s %12s %12s %12s %12s %12s %12s %9s\n", "quantity", "unit", "min", "p01", "median",
            "mean", "p99", "max", "defined");
    text_stat(out, "deploy_time", "s", &s->deploy_time_s);
    text_stat(out, "latch_speed", "deg/s", &s->latch_speed_deg_s);
    text_stat(out, "latch_kinetic_energy", "J", &s->latch_kinetic_energy_j);
    text_stat(out, "peak_current", "A", &s->peak_current_a);
    if (s->latch_peak_torque_nm.n)
        text_stat(out, "latch_peak_torque", "N m", &s->latch_peak_torque_nm);
    if (s->gear_peak_torque_nm.n)
        text_stat(out, "gear_peak_torque", "N m", &s->gear_peak_torque_nm);
    for (size_t k = 0; k < reqs->n; k++)
        fprintf(out, "requirement %-20s fails in %.6g %% of the samples%s\n", reqs->name[k],
                100.0 * s->fail_fraction[k], (int)k == s->most_failed ? " (the most)" : "");
}

/* %.10g with '.', or empty. */
static void csv_num(FILE *out, double v)
{
    char t[40];
    fputc(',', out);
    if (!isfinite(v))
        return;
    units_format_c(v, 10, t, sizeof t);
    fputs(t, out);
}

void mc_print_csv(FILE *out, const mc_summary *s, const mc_reqs *reqs)
{
    const struct { const char *name; const mc_stat *st; } q[] = {
        { "deploy_time_s", &s->deploy_time_s }, { "latch_speed_deg_s", &s->latch_speed_deg_s },
        { "latch_kinetic_energy_j", &s->latch_kinetic_energy_j }, { "peak_current_a", &s->peak_current_a },
        { "latch_peak_torque_nm", &s->latch_peak_torque_nm }, { "gear_peak_torque_nm", &s->gear_peak_torque_nm },
    };
    fputs("quantity,samples,seed,deployed_fraction,yield,most_failed_requirement,min,p01,median,mean,p99,max,"
          "defined\n", out);
    for (size_t k = 0; k < sizeof q / sizeof q[0]; k++) {
        if (k >= 4 && q[k].st->n == 0)
            continue; /* the lock-up's: only with a compliant latch */
        fprintf(out, "%s,%llu,%llu", q[k].name, (unsigned long long)s->samples, (unsigned long long)s->seed);
        csv_num(out, s->deployed_fraction);
        csv_num(out, s->yield);
        fprintf(out, ",%s", s->most_failed >= 0 ? reqs->name[s->most_failed] : "");
        csv_num(out, q[k].st->min);
        csv_num(out, q[k].st->p01);
        csv_num(out, q[k].st->median);
        csv_num(out, q[k].st->mean);
        csv_num(out, q[k].st->p99);
        csv_num(out, q[k].st->max);
        fprintf(out, ",%zu\n", q[k].st->n);
    }
}
