/* SPDX-License-Identifier: MIT */
/* sensreport: the rankings as text, JSON lines or CSV (see
 * include/sensreport.h). */
#include "sensreport.h"

#include <math.h>
#include <string.h>

#include "fmtnum.h"
#include "study.h"
#include "units.h"

static void json_num(FILE *out, double v, int exact)
{
    char t[FMTNUM_MAX];
    fmtnum_json(v, exact, t);
    fputs(t, out);
}

/* ",V" with 10 digits (EXACT: round-trip), empty for NaN. */
static void csv_num(FILE *out, double v, int exact)
{
    char t[FMTNUM_MAX];
    fputc(',', out);
    if (!isfinite(v))
        return;
    fmtnum_json(v, exact, t);
    fputs(t, out);
}

/* "%.6g" or "-" for NaN. */
static const char *cell(double v, char *buf, size_t len)
{
    if (isnan(v))
        snprintf(buf, len, "-");
    else
        snprintf(buf, len, "%.6g", v);
    return buf;
}

static void title(FILE *out, const design *d, const char *case_name, const sens_result *s)
{
    fprintf(out, "sensitivity of %s (case %s): ", d->path[0] ? d->path : "the design", case_name);
    if (s->all)
        fprintf(out, "%zu numeric keys, each at %+.6g %% and %+.6g %% of its value", s->nkeys, -100.0 * s->fraction,
                100.0 * s->fraction);
    else
        fprintf(out, "%zu toleranced keys, each at the ends of its band", s->nkeys);
    fprintf(out, ", the others nominal; elasticity d ln y / d ln x by a central difference at +-%.3g %% "
            "of the key (%zu runs)\n", 100.0 * SENS_STEP, s->runs);
}

void sensreport_print(FILE *out, report_format f, const design *d, const char *case_name, const sens_result *s)
{
    size_t idx[SENS_KEYS_MAX];
    char why[128], name[96];
    if (f == REPORT_TEXT) {
        title(out, d, case_name, s);
        fprintf(out, "%-24s %-12s %-36s %12s %12s %-7s %12s %12s %12s %10s\n", "quantity", "nominal", "key",
                "key_low", "key_high", "unit", "low", "high", "swing", "elasticity");
    } else if (f == REPORT_CSV) {
        fputs("key,quantity,nominal,key_low,key_high,low,high,swing,elasticity\n", out);
    }
    for (int qi = 0; qi < SENS_Q_COUNT; qi++) {
        sens_qty q = (sens_qty)qi;
        if (!s->reported[q])
            continue;
        sens_order(s, q, idx);
        for (size_t j = 0; j < s->nkeys; j++) {
            const sens_key *k = &s->k[idx[j]];
            int changes = sens_qty_at_latch(q) && sens_outcome_changes(k, why, sizeof why);
            double sw = sens_swing(k, q), el = k->elasticity[q], y0 = s->nominal.y[q];
            design_key_name(k->key, name);
            if (f == REPORT_JSON) {
                fputs("{\"key\": ", out);
                report_json_string(out, name);
                fprintf(out, ", \"quantity\": \"%s\", \"nominal\": ", sens_qty_name(q));
                json_num(out, y0, 0);
                fputs(", \"key_low\": ", out);
                json_num(out, k->low.x, 1);
                fputs(", \"key_high\": ", out);
                json_num(out, k->high.x, 1);
                fputs(", \"low\": ", out);
                json_num(out, k->low.y[q], 0);
                fputs(", \"high\": ", out);
                json_num(out, k->high.y[q], 0);
                fputs(", \"swing\": ", out);
                if (changes)
                    report_json_string(out, why);
                else
                    json_num(out, sw, 0);
                fputs(", \"elasticity\": ", out);
                json_num(out, el, 0);
                fputs("}\n", out);
            } else if (f == REPORT_CSV) {
                fprintf(out, "%s,%s", name, sens_qty_name(q));
                csv_num(out, y0, 0);
                csv_num(out, k->low.x, 1);
                csv_num(out, k->high.x, 1);
                csv_num(out, k->low.y[q], 0);
                csv_num(out, k->high.y[q], 0);
                if (changes)
                    fprintf(out, ",%s", why);
                else
                    csv_num(out, sw, 0);
                csv_num(out, el, 0);
                fputc('\n', out);
            } else {
                double fac;
                const char *u = study_key_unit(k->key, &fac);
                char c[6][40];
                fprintf(out, "%-24s %-12s %-36s %12s %12s %-7s %12s %12s ", j ? "" : sens_qty_name(q),
                        j ? "" : cell(y0, c[0], sizeof c[0]), name, cell(k->low.x / fac, c[1], sizeof c[1]),
                        cell(k->high.x / fac, c[2], sizeof c[2]), u, cell(k->low.y[q], c[3], sizeof c[3]),
                        cell(k->high.y[q], c[4], sizeof c[4]));
                if (changes && isnan(el))
                    fprintf(out, "%12s %10s  %s", "-", "-", why);
                else if (changes)
                    fprintf(out, "%12s %+10.4g  %s", "-", el, why);
                else if (isnan(el))
                    fprintf(out, "%12s %10s", cell(sw, c[5], sizeof c[5]), "-");
                else
                    fprintf(out, "%12s %+10.4g", cell(sw, c[5], sizeof c[5]), el);
                fputc('\n', out);
            }
        }
    }
}

void sensreport_rank_print(FILE *out, report_format f, const mcrank *r)
{
    if (f == REPORT_TEXT) {
        fprintf(out, "ranking: Spearman's rank correlation of each toleranced key with each quantity and "
                "requirement failure (95 %% interval by Fisher's z)\n");
        fprintf(out, "%-32s %-36s %9s %9s %9s %9s %9s\n", "quantity", "key", "spearman", "se", "ci95_low",
                "ci95_high", "samples");
    } else if (f == REPORT_CSV) {
        fputs("key,quantity,spearman,se,ci95_low,ci95_high,samples\n", out);
    }
    for (size_t q = 0; q < r->nq; q++)
        for (size_t j = 0; j < r->nkeys; j++) {
            size_t k = r->order[q][j];
            const mcrank_cell *c = &r->c[q][k];
            if (f == REPORT_JSON) {
                fputs("{\"key\": ", out);
                report_json_string(out, r->key[k]);
                fputs(", \"quantity\": ", out);
                report_json_string(out, r->quantity[q]);
                fputs(", \"spearman\": ", out);
                json_num(out, c->rho, 0);
                fputs(", \"se\": ", out);
                json_num(out, c->se, 0);
                fputs(", \"ci95_low\": ", out);
                json_num(out, c->lo, 0);
                fputs(", \"ci95_high\": ", out);
                json_num(out, c->hi, 0);
                fprintf(out, ", \"samples\": %zu}\n", c->n);
            } else if (f == REPORT_CSV) {
                fprintf(out, "%s,%s", r->key[k], r->quantity[q]);
                csv_num(out, c->rho, 0);
                csv_num(out, c->se, 0);
                csv_num(out, c->lo, 0);
                csv_num(out, c->hi, 0);
                fprintf(out, ",%zu\n", c->n);
            } else if (isnan(c->rho)) {
                fprintf(out, "%-32s %-36s %9s %9s %9s %9s %9zu\n", j ? "" : r->quantity[q], r->key[k], "-", "-",
                        "-", "-", c->n);
            } else {
                fprintf(out, "%-32s %-36s %+9.4f %9.4f %+9.4f %+9.4f %9zu\n", j ? "" : r->quantity[q], r->key[k],
                        c->rho, c->se, c->lo, c->hi, c->n);
            }
        }
}
