/* SPDX-License-Identifier: MIT */
/* report: formatting of batch results (see include/report.h). */
#include "report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmtnum.h"
#include "tolerance.h"
#include "units.h"
#include "utf8.h"

int report_format_parse(const char *s, report_format *f)
{
    if (strcmp(s, "text") == 0) *f = REPORT_TEXT;
    else if (strcmp(s, "json") == 0) *f = REPORT_JSON;
    else if (strcmp(s, "csv") == 0) *f = REPORT_CSV;
    else return -1;
    return 0;
}

void report_json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        size_t seq = utf8_sequence((const char *)p);
        if (seq == 0) {
            fputs("\\ufffd", out); /* JSON is UTF-8: a stray byte becomes U+FFFD */
        } else if (seq > 1) {
            fwrite(p, 1, seq, out);
            p += seq - 1;
        } else if (*p == '"' || *p == '\\')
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

/* "HEAD: TEXT\n" on a terminal or in a text file: TEXT's control characters
 * escaped (a design file's source in a note, a path of up to
 * 1024 bytes: utf8_escape). */
static void text_line(FILE *out, const char *head, const char *text)
{
    char shown[UTF8_ESCAPED_MAX(1024)];
    fprintf(out, "%s: %s\n", head, utf8_escape(text, shown, sizeof shown));
}

/* A row is built in a buffer and written with one fwrite: a sweep prints
 * some twenty numbers per run, and stdio's per-call locking and printf's
 * format parsing cost more than the run (numbers: src/fmtnum.c). */
typedef struct rowbuf {
    FILE *out;
    size_t n;
    char b[8192];
} rowbuf;

static void rb_flush(rowbuf *r)
{
    if (r->n)
        fwrite(r->b, 1, r->n, r->out);
    r->n = 0;
}

static void rb_mem(rowbuf *r, const char *s, size_t len)
{
    if (r->n + len > sizeof r->b) {
        rb_flush(r);
        if (len > sizeof r->b) {
            fwrite(s, 1, len, r->out);
            return;
        }
    }
    memcpy(r->b + r->n, s, len);
    r->n += len;
}

static void rb_str(rowbuf *r, const char *s)
{
    rb_mem(r, s, strlen(s));
}

static void rb_chr(rowbuf *r, char c)
{
    rb_mem(r, &c, 1);
}

static void rb_num(rowbuf *r, double v)
{
    char t[FMTNUM_MAX];
    rb_mem(r, t, fmtnum_g10(v, t));
}

/* values that must read back exactly (swept and solved values): the
 * shorter of %.15g and %.17g that does */
static void rb_exact(rowbuf *r, double v)
{
    char t[40];
    units_format_roundtrip(v, t, sizeof t);
    rb_str(r, t);
}

static void rb_size(rowbuf *r, size_t v)
{
    char t[24];
    int i = (int)sizeof t;
    do {
        t[--i] = (char)('0' + v % 10);
        v /= 10;
    } while (v);
    rb_mem(r, t + i, sizeof t - (size_t)i);
}

/* S as a JSON string literal (with quotes), plain runs copied at once */
static void rb_json_string(rowbuf *r, const char *s)
{
    rb_chr(r, '"');
    const unsigned char *p = (const unsigned char *)s, *run = p;
    for (; *p; p++) {
        if (*p != '"' && *p != '\\' && *p >= 0x20)
            continue;
        rb_mem(r, (const char *)run, (size_t)(p - run));
        char esc[8];
        if (*p == '"' || *p == '\\')
            snprintf(esc, sizeof esc, "\\%c", *p);
        else if (*p == '\n')
            snprintf(esc, sizeof esc, "\\n");
        else
            snprintf(esc, sizeof esc, "\\u%04x", *p);
        rb_str(r, esc);
        run = p + 1;
    }
    rb_mem(r, (const char *)run, (size_t)(p - run));
    rb_chr(r, '"');
}

static void rb_json_list(rowbuf *rb, const diag_warnings *w)
{
    for (size_t k = 0; k < w->n; k++) {
        if (k)
            rb_chr(rb, ',');
        rb_json_string(rb, w->msg[k]);
    }
}

/* A JSON row's notes, escaped once for a run of rows with the same notes
 * (every row of a plain --rext list has the design's: some 600 bytes of
 * text that cost a tenth of the row to escape again each time). */
static void rb_json_notes(rowbuf *rb, const diag_warnings *notes)
{
    /* per thread: rows may be written from more than one */
    static _Thread_local diag_warnings last; /* the notes BYTES hold */
    static _Thread_local char *bytes;
    static _Thread_local size_t len;
    static _Thread_local rowbuf tmp;
    int same = bytes && last.n == notes->n;
    for (size_t k = 0; same && k < notes->n; k++)
        same = strcmp(last.msg[k], notes->msg[k]) == 0;
    if (!same) {
        free(bytes);
        bytes = NULL;
        FILE *m = open_memstream(&bytes, &len);
        if (m) {
            tmp.out = m;
            tmp.n = 0;
            rb_json_list(&tmp, notes);
            rb_flush(&tmp);
        }
        if (!m || fclose(m) != 0 || !bytes) {
            free(bytes);
            bytes = NULL;
            rb_json_list(rb, notes); /* no memory: escape them in place */
            return;
        }
        last.n = notes->n;
        for (size_t k = 0; k < notes->n; k++)
            memcpy(last.msg[k], notes->msg[k], sizeof last.msg[k]);
    }
    rb_mem(rb, bytes, len);
}

/* A number for JSON: finite with 10 significant digits, else null. */
static void json_num(rowbuf *r, const char *key, double v)
{
    rb_str(r, ",\"");
    rb_str(r, key);
    rb_str(r, "\":");
    char t[FMTNUM_MAX];
    rb_mem(r, t, fmtnum_json(v, 0, t));
}

static void csv_num(rowbuf *r, double v)
{
    rb_chr(r, ',');
    if (isfinite(v))
        rb_num(r, v);
}

#define CSV_COLUMNS "r_ext_ohm,model,outcome,deployed,deploy_time_s,latch_speed_deg_s," \
                    "peak_speed_deg_s,peak_current_a,final_angle_deg,final_time_s," \
                    "latch_kinetic_energy_j,energy_spring_j,energy_external_resistor_j," \
                    "energy_winding_j,energy_viscous_j,energy_coulomb_j,energy_gear_j," \
                    "energy_imbalance,steps,rejected_steps,rhs_evals,max_angle_deg,rest_angle_deg," \
                    "rest_time_s,latch_kinetic_energy_panel_j,warnings,solver," MARGIN_CSV_COLUMNS \
                    "," LATCH_CSV_COLUMNS "," GROUND_CSV_COLUMNS
/* the lock-up (model.h), after every older column; empty cells with a rigid latch */
#define LATCH_CSV_COLUMNS "latch_peak_torque_nm,gear_peak_torque_nm,latch_rebound_deg,latch_impacts," \
                          "latch_settle_time_s,energy_latch_elastic_j,energy_latch_damping_j," \
                          "energy_latch_cam_j"
/* the ground test's ledger entries (model.h; 0 in orbit), after the lock-up's */
#define GROUND_CSV_COLUMNS "energy_air_drag_j,energy_gravity_j,energy_offload_rig_j,energy_harness_j"
/* the motorisation margins (margin.h); an empty cell: nothing resists */
#define MARGIN_CSV_COLUMNS "margin_ecss_min,margin_ecss_angle_deg,margin_nasa_min," \
                           "margin_nasa_angle_deg,margin_factors"

/* A requirement's limit, value and margin in CSV are in the unit of its
 * quantity's own column above (latch_speed_max in deg/s as
 * latch_speed_deg_s, latch_energy_max in J as latch_kinetic_energy_j): the
 * column names end in that column's unit.  JSON keeps SI (run_req, run.h). */
static const struct {
    const char *suffix; /* of the quantity's column: "_deg_s"         */
    double si;          /* SI per that unit                            */
} CSV_QUNIT[RUN_Q_COUNT] = {
    [RUN_Q_DEPLOY_TIME] = { "_s", 1.0 },           /* deploy_time_s          */
    [RUN_Q_LATCH_SPEED] = { "_deg_s", UNITS_DEG },  /* latch_speed_deg_s      */
    [RUN_Q_LATCH_ENERGY] = { "_j", 1.0 },          /* latch_kinetic_energy_j */
    [RUN_Q_PEAK_CURRENT] = { "_a", 1.0 },          /* peak_current_a         */
    [RUN_Q_PEAK_SPEED] = { "_deg_s", UNITS_DEG },   /* peak_speed_deg_s       */
    [RUN_Q_MOTOR_MARGIN] = { "", 1.0 },            /* margin_ecss_min        */
    [RUN_Q_LATCH_TORQUE] = { "_nm", 1.0 },         /* latch_peak_torque_nm   */
    [RUN_Q_GEAR_TORQUE] = { "_nm", 1.0 },          /* gear_peak_torque_nm    */
    [RUN_Q_LATCH_REBOUND] = { "_deg", UNITS_DEG },  /* latch_rebound_deg      */
};

/* Requirement KEY's CSV unit: the column suffix and SI per unit. */
static const char *csv_req_unit(settings_id key, double *si)
{
    run_quantity q = run_requirement_quantity(key);
    *si = q < RUN_Q_COUNT ? CSV_QUNIT[q].si : 1.0;
    return q < RUN_Q_COUNT ? CSV_QUNIT[q].suffix : "";
}

/* The "margins" object of a JSON row (margin.h): edition, clause and factor
 * set with each standard's minimum over the travel and where it occurs. */
static void json_margins(rowbuf *rb, const margin_report *m)
{
    const struct { const char *key, *cite; const margin_value *v; } std[2] = {
        { MARGIN_ECSS_KEY, MARGIN_ECSS_CITE, &m->ecss },
        { MARGIN_NASA_KEY, MARGIN_NASA_CITE, &m->nasa },
    };
    rb_str(rb, ",\"margins\":{");
    for (int k = 0; k < 2; k++) {
        if (k)
            rb_chr(rb, ',');
        rb_chr(rb, '"');
        rb_str(rb, std[k].key);
        rb_str(rb, "\":{\"min\":");
        if (isfinite(std[k].v->min)) {
            rb_num(rb, std[k].v->min);
            rb_str(rb, ",\"angle_deg\":");
            rb_num(rb, std[k].v->angle / UNITS_DEG);
        } else {
            rb_str(rb, "null,\"angle_deg\":null");
        }
        rb_str(rb, ",\"factors\":\"");
        rb_str(rb, margin_factors_name(m->factors));
        rb_str(rb, "\",\"standard\":");
        rb_json_string(rb, std[k].cite);
        rb_chr(rb, '}');
    }
    rb_chr(rb, '}');
}

/* The lock-up's fields (null with a rigid latch) and the latch's ledger. */
/* (the latch's own quantities only when it was reached: run_latch_reached;
   the gear's torque is over the whole run) */
static void json_latch(rowbuf *rb, const model_result *r)
{
    int on = r->latch_compliant, hit = run_latch_reached(r);
    json_num(rb, "latch_peak_torque_nm", hit ? r->latch_peak_torque : NAN);
    json_num(rb, "gear_peak_torque_nm", on ? r->gear_peak_torque : NAN);
    json_num(rb, "latch_rebound_deg", hit ? r->latch_rebound / UNITS_DEG : NAN);
    rb_str(rb, ",\"latch_impacts\":");
    if (hit)
        rb_size(rb, r->latch_impacts);
    else
        rb_str(rb, "null");
    json_num(rb, "latch_settle_time_s", hit ? r->latch_settle_time : NAN);
    json_num(rb, "energy_latch_elastic_j", r->e_latch_elastic);
    json_num(rb, "energy_latch_damping_j", r->e_latch_damping);
    json_num(rb, "energy_latch_cam_j", r->e_latch_cam);
}

static void csv_latch(rowbuf *rb, const model_result *r)
{
    int on = r->latch_compliant, hit = run_latch_reached(r);
    csv_num(rb, hit ? r->latch_peak_torque : NAN);
    csv_num(rb, on ? r->gear_peak_torque : NAN);
    csv_num(rb, hit ? r->latch_rebound / UNITS_DEG : NAN);
    rb_chr(rb, ',');
    if (hit)
        rb_size(rb, r->latch_impacts);
    csv_num(rb, hit ? r->latch_settle_time : NAN);
    csv_num(rb, r->e_latch_elastic);
    csv_num(rb, r->e_latch_damping);
    csv_num(rb, r->e_latch_cam);
}

static void csv_margins(rowbuf *rb, const margin_report *m)
{
    const margin_value *v[2] = { &m->ecss, &m->nasa };
    for (int k = 0; k < 2; k++) {
        csv_num(rb, v[k]->min);
        csv_num(rb, isfinite(v[k]->min) ? v[k]->angle / UNITS_DEG : NAN);
    }
    rb_chr(rb, ',');
    rb_str(rb, margin_factors_name(m->factors));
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

void report_columns_for(report_columns *c, const design *d, const settings_id *sweep, size_t nsweep)
{
    memset(c, 0, sizeof *c);
    run_reqs q;
    run_requirements_list(d, &q);
    c->nreq = q.n;
    for (size_t k = 0; k < q.n; k++)
        c->req_key[k] = q.r[k].key;
    c->nsweep = nsweep < STUDY_MAX_AXES ? nsweep : STUDY_MAX_AXES;
    for (size_t k = 0; k < c->nsweep; k++)
        c->sweep_key[k] = sweep[k];
}

void report_columns_add_reqs(report_columns *c, const design *d)
{
    run_reqs q;
    run_requirements_list(d, &q);
    for (size_t k = 0; k < q.n && c->nreq < RUN_REQ_MAX; k++) {
        size_t at = 0;
        int rank = run_requirement_rank(q.r[k].key), have = 0;
        for (size_t j = 0; j < c->nreq; j++) {
            have |= c->req_key[j] == q.r[k].key;
            if (run_requirement_rank(c->req_key[j]) < rank)
                at = j + 1;
        }
        if (have)
            continue;
        memmove(&c->req_key[at + 1], &c->req_key[at], (c->nreq - at) * sizeof c->req_key[0]);
        c->req_key[at] = q.r[k].key;
        c->nreq++;
    }
}

/* A requirement column's width in the text table: 16, or its name's
 * (motorisation_margin_min, latch_rebound_max) when longer. */
static int req_width(settings_id key)
{
    size_t n = strlen(settings_table[key].name);
    return n > 16 ? (int)n : 16;
}

ds_status report_columns_add_cases(report_columns *c, const design *d, size_t first, size_t last, diag *e)
{
    design *w = malloc(sizeof *w);
    if (!w)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    ds_status st = DS_OK;
    for (size_t k = first; k <= last && st == DS_OK; k++)
        if ((st = tol_case_design(d, k, w, e)) == DS_OK)
            report_columns_add_reqs(c, w);
    free(w);
    return st;
}

/* Row X's requirement of KEY, or NULL when its design does not set it. */
static const run_req *row_req(const report_extra *x, settings_id key)
{
    for (size_t k = 0; x->reqs && k < x->reqs->n; k++)
        if (x->reqs->r[k].key == key)
            return &x->reqs->r[k];
    return NULL;
}

static void key_name(settings_id id, char *buf, size_t len)
{
    snprintf(buf, len, "%s.%s", settings_table[id].group, settings_table[id].name);
}

void report_begin_cols(FILE *out, report_format f, const char *design_name, const report_columns *c)
{
    static const report_columns none = { 0 };
    char name[96];
    if (!c)
        c = &none;
    switch (f) {
    case REPORT_TEXT:
        text_line(out, "deploysim", design_name);
        fprintf(out, "%8s  %-7s  %-6s  %-22s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s  %8s  %8s  %9s  %9s",
                "R_ext", "model", "solver", "outcome", "deploy", "latch", "peak", "peak I", "final",
                "latch KE", "E(R_ext)", "steps", "m ECSS", "m NASA", "latch T", "gear T");
        for (size_t k = 0; k < c->nsweep; k++) {
            key_name(c->sweep_key[k], name, sizeof name);
            fprintf(out, "  %14.14s", name);
        }
        for (size_t k = 0; k < c->nreq; k++)
            fprintf(out, "  %*s", req_width(c->req_key[k]), settings_table[c->req_key[k]].name);
        if (c->cased)
            fprintf(out, "  %-12s", "case");
        if (c->worst)
            fprintf(out, "  %-26s", "worst case");
        fputc('\n', out);
        fprintf(out, "%8s  %-7s  %-6s  %-22s  %9s  %10s  %10s  %9s  %9s  %10s  %10s  %7s  %8s  %8s  %9s  %9s",
                "[ohm]", "", "", "", "[s]", "[deg/s]", "[deg/s]", "[A]", "[deg]", "[J]", "[J]", "", "", "",
                "[N m]", "[N m]");
        for (size_t k = 0; k < c->nsweep; k++)
            fprintf(out, "  %14s", settings_table[c->sweep_key[k]].display_unit);
        for (size_t k = 0; k < c->nreq; k++)
            fprintf(out, "  %*s", req_width(c->req_key[k]), settings_table[c->req_key[k]].display_unit);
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
            double si;
            const char *u = csv_req_unit(c->req_key[k], &si);
            fprintf(out, ",%s_limit%s,%s_value%s,%s_margin%s,%s_margin_rel,%s_pass", n, u, n, u, n, u, n, n);
        }
        if (c->solved)
            fputs(",solved_key,solved_value,solved_target,solved_residual", out);
        if (c->window)
            fputs(",design_window,min_margin_rel", out);
        if (c->cased)
            fputs(",case", out);
        if (c->worst) {
            fputs(",worst_case", out);
            for (size_t k = 0; k < c->nvalues; k++) {
                key_name(c->value_key[k], name, sizeof name);
                fprintf(out, ",%s", name);
            }
        }
        for (size_t k = 0; k < c->ncal; k++) {
            key_name(c->cal_key[k], name, sizeof name);
            fprintf(out, ",%s,%s_uncertainty,%s_at_bound", name, name, name);
        }
        if (c->ncal)
            fputs(",identifiable,fit_rms", out);
        fputc('\n', out);
        break;
    case REPORT_JSON:
        break;
    }
}

/* A requirement's SI value in its display unit (the settings table's). */
static double req_shown(settings_id key, double v)
{
    double factor;
    study_key_unit(key, &factor);
    return v / factor;
}

static void json_extras(rowbuf *out, const report_columns *c, const report_extra *x)
{
    char name[96];
    if (x->reqs) {
        rb_str(out, ",\"requirements\":[");
        for (size_t k = 0; k < x->reqs->n; k++) {
            const run_req *q = &x->reqs->r[k];
            rb_str(out, k ? ",{\"name\":\"" : "{\"name\":\"");
            rb_str(out, q->name);
            rb_chr(out, '"');
            json_num(out, "limit", q->limit);
            json_num(out, "value", q->value);
            json_num(out, "margin", q->margin);
            json_num(out, "margin_rel", q->margin_rel);
            rb_str(out, q->pass ? ",\"pass\":true}" : ",\"pass\":false}");
        }
        rb_chr(out, ']');
    }
    if (c->nsweep) {
        rb_str(out, ",\"sweep\":{");
        for (size_t k = 0; k < c->nsweep; k++) {
            key_name(c->sweep_key[k], name, sizeof name);
            rb_str(out, k ? ",\"" : "\"");
            rb_str(out, name);
            rb_str(out, "\":");
            rb_exact(out, x->sweep_value[k]);
        }
        rb_chr(out, '}');
    }
    if (c->solved) {
        key_name(x->solved_key, name, sizeof name);
        rb_str(out, ",\"solved\":{\"key\":\"");
        rb_str(out, name);
        rb_str(out, "\",\"value\":");
        rb_exact(out, x->solved_value);
        json_num(out, "target", x->solved_target);
        json_num(out, "residual", x->solved_residual);
        rb_str(out, ",\"resolution\":{\"absolute\":");
        rb_num(out, x->solved_res.absolute);
        rb_str(out, ",\"relative\":");
        rb_num(out, x->solved_res.relative);
        if (x->solved_res.fine_to > x->solved_res.fine_from) {
            /* the latching stretch's own grid (study.h) */
            rb_str(out, ",\"latching\":{\"from\":");
            rb_num(out, x->solved_res.fine_from);
            rb_str(out, ",\"to\":");
            rb_num(out, x->solved_res.fine_to);
            rb_str(out, ",\"absolute\":");
            rb_num(out, x->solved_res.fine_absolute);
            rb_str(out, ",\"relative\":");
            rb_num(out, x->solved_res.fine_relative);
            rb_str(out, "}");
        }
        rb_str(out, "}}");
    }
    if (c->cased) {
        rb_str(out, ",\"case\":");
        rb_json_string(out, x->case_name ? x->case_name : "nominal");
    }
    if (c->worst) {
        rb_str(out, ",\"worst_case\":");
        rb_json_string(out, x->worst_case ? x->worst_case : "");
        if (x->worst_method) {
            rb_str(out, ",\"method\":");
            rb_json_string(out, x->worst_method);
        }
        rb_str(out, ",\"values\":{");
        for (size_t k = 0; k < c->nvalues; k++) {
            key_name(c->value_key[k], name, sizeof name);
            rb_str(out, k ? ",\"" : "\"");
            rb_str(out, name);
            rb_str(out, "\":");
            rb_exact(out, x->values[k]);
        }
        rb_chr(out, '}');
    }
}

static void csv_extras(rowbuf *out, const report_columns *c, const report_extra *x)
{
    char name[96];
    for (size_t k = 0; k < c->nsweep; k++) {
        rb_chr(out, ',');
        rb_exact(out, x->sweep_value[k]);
    }
    for (size_t k = 0; k < c->nreq; k++) {
        const run_req *q = row_req(x, c->req_key[k]);
        if (!q) {
            rb_str(out, ",,,,,");
            continue;
        }
        double si;
        csv_req_unit(q->key, &si);
        csv_num(out, q->limit / si);
        csv_num(out, q->value / si);
        csv_num(out, q->margin / si);
        csv_num(out, q->margin_rel);
        rb_str(out, q->pass ? ",true" : ",false");
    }
    if (c->solved) {
        key_name(x->solved_key, name, sizeof name);
        rb_chr(out, ',');
        rb_str(out, name);
        rb_chr(out, ',');
        rb_exact(out, x->solved_value);
        csv_num(out, x->solved_target);
        csv_num(out, x->solved_residual);
    }
    if (c->window) {
        rb_str(out, ",\"");
        for (size_t j = 0; x->window && j < x->window->nwindows; j++) {
            if (j)
                rb_chr(out, ';');
            rb_exact(out, x->window->from[j]);
            rb_chr(out, ':');
            rb_exact(out, x->window->to[j]);
        }
        rb_chr(out, '"');
        csv_num(out, x->window ? x->window->min_margin_rel : NAN);
    }
    if (c->cased) {
        rb_chr(out, ',');
        rb_str(out, x->case_name ? x->case_name : "nominal");
    }
    if (c->worst) {
        rb_chr(out, ',');
        rb_str(out, x->worst_case ? x->worst_case : "");
        for (size_t k = 0; k < c->nvalues; k++) {
            rb_chr(out, ',');
            rb_exact(out, x->values[k]);
        }
    }
    for (size_t k = 0; k < c->ncal; k++) {
        rb_chr(out, ',');
        rb_exact(out, x->cal_value[k]);
        rb_chr(out, ',');
        if (isfinite(x->cal_sigma[k]))
            rb_exact(out, x->cal_sigma[k]);
        rb_str(out, x->cal_at_bound[k] ? ",true" : ",false");
    }
    if (c->ncal) {
        rb_str(out, x->cal_identifiable ? ",true," : ",false,");
        rb_exact(out, x->cal_rms);
    }
}

static void text_extras(FILE *out, const report_columns *c, const report_extra *x)
{
    for (size_t k = 0; k < c->nsweep; k++)
        fprintf(out, "  %14.6g", req_shown(c->sweep_key[k], x->sweep_value[k]));
    for (size_t k = 0; k < c->nreq; k++) {
        const run_req *q = row_req(x, c->req_key[k]);
        char cell[48];
        if (!q)
            snprintf(cell, sizeof cell, "-");
        else if (isnan(q->margin)) /* no value (no latch) */
            snprintf(cell, sizeof cell, "- %s", q->pass ? "ok" : "FAIL");
        else if (!isfinite(q->margin)) /* e.g. no motorisation margin to fall short of */
            snprintf(cell, sizeof cell, "%sinf %s", q->margin < 0 ? "-" : "+", q->pass ? "ok" : "FAIL");
        else
            snprintf(cell, sizeof cell, "%+.4g %s", req_shown(q->key, q->margin), q->pass ? "ok" : "FAIL");
        fprintf(out, "  %*s", req_width(c->req_key[k]), cell);
    }
    if (c->cased)
        fprintf(out, "  %-12s", x->case_name ? x->case_name : "nominal");
    if (c->worst)
        fprintf(out, "  %-26s", x->worst_case ? x->worst_case : ""); /* lowest_motorisation_margin */
}

/* One row as text: the fixed columns, then the extras. */
static void row_text(FILE *out, const model_result *r, const margin_report *m, const report_columns *c,
                     const report_extra *x)
{
    const double deg = 1.0 / UNITS_DEG;
    char t[32] = "-", l[32] = "-";
    if (r->deployed) {
        snprintf(t, sizeof t, "%.6g", r->deploy_time);
        snprintf(l, sizeof l, "%.6g", r->latch_speed * deg);
    }
    char me[32], mn[32];
    text_margin(me, sizeof me, m, &m->ecss);
    text_margin(mn, sizeof mn, m, &m->nasa);
    char lt[32] = "-", gt[32] = "-";
    if (run_latch_reached(r))
        snprintf(lt, sizeof lt, "%.5g", r->latch_peak_torque);
    if (r->latch_compliant)
        snprintf(gt, sizeof gt, "%.5g", r->gear_peak_torque);
    fprintf(out, "%8g  %-7s  %-6s  %-22s  %9s  %10s  %10.6g  %9.4g  %9.6g  %10.4g  %10.4g  %7zu  %8s  %8s  %9s  %9s",
            r->r_ext, model_kind_name(r->used), model_solver_name(r->solver),
            model_outcome_name(r->outcome), t, l,
            r->peak_speed * deg, r->peak_current, r->final_angle * deg, r->latch_ke,
            r->e_external, r->steps, me, mn, lt, gt);
    text_extras(out, c, x);
    fputc('\n', out);
}

/* One row as a JSON object; its warnings are the design's DESIGN_W, then the run's RW. */
static void row_json(FILE *out, const model_result *r, const margin_report *m, const diag_warnings *design_w,
                     const diag_warnings *rw, const diag_warnings *notes, const report_columns *c,
                     const report_extra *x)
{
    const double deg = 1.0 / UNITS_DEG;
    static _Thread_local rowbuf rb; /* 8 KiB: not on the stack of every row; per thread */
    rb.out = out;
    rb.n = 0;
    rb_str(&rb, "{\"r_ext_ohm\":");
    rb_num(&rb, r->r_ext);
    rb_str(&rb, ",\"model\":\"");
    rb_str(&rb, model_kind_name(r->used));
    rb_str(&rb, "\",\"solver\":\"");
    rb_str(&rb, model_solver_name(r->solver));
    rb_str(&rb, "\",\"outcome\":\"");
    rb_str(&rb, model_outcome_name(r->outcome));
    rb_str(&rb, r->deployed ? "\",\"deployed\":true" : "\",\"deployed\":false");
    json_num(&rb, "deploy_time_s", r->deployed ? r->deploy_time : NAN);
    json_num(&rb, "latch_speed_deg_s", r->deployed ? r->latch_speed * deg : NAN);
    json_num(&rb, "peak_speed_deg_s", r->peak_speed * deg);
    json_num(&rb, "peak_current_a", r->peak_current);
    json_num(&rb, "final_angle_deg", r->final_angle * deg);
    json_num(&rb, "final_time_s", r->final_time);
    json_num(&rb, "max_angle_deg", r->max_angle * deg);
    json_num(&rb, "rest_angle_deg", r->rest_angle * deg);
    json_num(&rb, "rest_time_s", r->rest_time);
    /* no latch, no latch energy: null (as the deployment time) */
    json_num(&rb, "latch_kinetic_energy_j", r->deployed ? r->latch_ke : NAN);
    json_num(&rb, "latch_kinetic_energy_panel_j", r->deployed ? r->latch_ke_panel : NAN);
    json_num(&rb, "energy_spring_j", r->e_spring);
    json_num(&rb, "energy_external_resistor_j", r->e_external);
    json_num(&rb, "energy_winding_j", r->e_winding);
    json_num(&rb, "energy_viscous_j", r->e_viscous);
    json_num(&rb, "energy_coulomb_j", r->e_coulomb);
    json_num(&rb, "energy_gear_j", r->e_gear);
    json_num(&rb, "energy_air_drag_j", r->e_air);
    json_num(&rb, "energy_gravity_j", r->e_gravity);
    json_num(&rb, "energy_offload_rig_j", r->e_rig);
    json_num(&rb, "energy_harness_j", r->e_harness);
    json_num(&rb, "energy_magnetic_j", r->e_magnetic);
    json_num(&rb, "energy_imbalance", r->energy_imbalance);
    json_latch(&rb, r);
    rb_str(&rb, ",\"steps\":");
    rb_size(&rb, r->steps);
    rb_str(&rb, ",\"rejected_steps\":");
    rb_size(&rb, r->rejected);
    rb_str(&rb, ",\"rhs_evals\":");
    rb_size(&rb, r->rhs_evals);
    rb_str(&rb, ",\"gear_mode_switches\":");
    rb_size(&rb, r->mode_switches);
    rb_str(&rb, ",\"reversals\":");
    rb_size(&rb, r->reversals);
    rb_str(&rb, ",\"sticks\":");
    rb_size(&rb, r->sticks);
    if (m->valid)
        json_margins(&rb, m);
    rb_str(&rb, ",\"warnings\":[");
    for (size_t k = 0; k < design_w->n + rw->n; k++) {
        if (k) rb_chr(&rb, ',');
        rb_json_string(&rb, k < design_w->n ? design_w->msg[k] : rw->msg[k - design_w->n]);
    }
    rb_str(&rb, "],\"notes\":[");
    rb_json_notes(&rb, notes);
    rb_chr(&rb, ']');
    json_extras(&rb, c, x);
    rb_str(&rb, "}\n");
    rb_flush(&rb);
}

/* One row as CSV; its warnings are the design's DESIGN_W, then the run's RW. */
static void row_csv(FILE *out, const model_result *r, const margin_report *m, const diag_warnings *design_w,
                    const diag_warnings *rw, const report_columns *c, const report_extra *x)
{
    const double deg = 1.0 / UNITS_DEG;
    static _Thread_local rowbuf rb;
    rb.out = out;
    rb.n = 0;
    rb_num(&rb, r->r_ext);
    rb_chr(&rb, ',');
    rb_str(&rb, model_kind_name(r->used));
    rb_chr(&rb, ',');
    rb_str(&rb, model_outcome_name(r->outcome));
    rb_str(&rb, r->deployed ? ",true" : ",false");
    csv_num(&rb, r->deployed ? r->deploy_time : NAN);
    csv_num(&rb, r->deployed ? r->latch_speed * deg : NAN);
    csv_num(&rb, r->peak_speed * deg);
    csv_num(&rb, r->peak_current);
    csv_num(&rb, r->final_angle * deg);
    csv_num(&rb, r->final_time);
    csv_num(&rb, r->deployed ? r->latch_ke : NAN);
    csv_num(&rb, r->e_spring);
    csv_num(&rb, r->e_external);
    csv_num(&rb, r->e_winding);
    csv_num(&rb, r->e_viscous);
    csv_num(&rb, r->e_coulomb);
    csv_num(&rb, r->e_gear);
    csv_num(&rb, r->energy_imbalance);
    rb_chr(&rb, ',');
    rb_size(&rb, r->steps);
    rb_chr(&rb, ',');
    rb_size(&rb, r->rejected);
    rb_chr(&rb, ',');
    rb_size(&rb, r->rhs_evals);
    csv_num(&rb, r->max_angle * deg);
    csv_num(&rb, r->rest_angle * deg);
    csv_num(&rb, r->rest_time);
    csv_num(&rb, r->deployed ? r->latch_ke_panel : NAN);
    rb_str(&rb, ",\"");
    for (size_t k = 0; k < design_w->n + rw->n; k++) {
        const char *t = k < design_w->n ? design_w->msg[k] : rw->msg[k - design_w->n];
        char shown[UTF8_ESCAPED_MAX(sizeof design_w->msg[0])];
        if (k) rb_str(&rb, "; ");
        for (t = utf8_escape(t, shown, sizeof shown); *t; t++) {
            if (*t == '"') rb_chr(&rb, '"');
            rb_chr(&rb, *t);
        }
    }
    /* the solver and the margins after the fixed columns, so that those keep
     * their places */
    rb_str(&rb, "\",");
    rb_str(&rb, model_solver_name(r->solver));
    if (m->valid)
        csv_margins(&rb, m);
    else
        rb_str(&rb, ",,,,,");
    csv_latch(&rb, r);
    csv_num(&rb, r->e_air);
    csv_num(&rb, r->e_gravity);
    csv_num(&rb, r->e_rig);
    csv_num(&rb, r->e_harness);
    csv_extras(&rb, c, x);
    rb_chr(&rb, '\n');
    rb_flush(&rb);
}

void report_run_ex(FILE *out, report_format f, const run_result *rr, const diag_warnings *design_w,
                   const diag_warnings *notes, const report_columns *c, const report_extra *x)
{
    static const report_columns no_cols = { 0 };
    static const report_extra no_extra = { 0 };
    if (!c) c = &no_cols;
    if (!x) x = &no_extra;
    const model_result *r = &rr->model;
    const margin_report *m = &rr->margins;
    if (f == REPORT_TEXT) { /* its rows carry no warnings: none assembled */
        row_text(out, r, m, c, x);
        return;
    }
    diag_warnings rw; /* 5 KiB: counts set, texts filled as needed */
    rw.n = rw.dropped = 0;
    run_result_texts(NULL, rr, NULL, &rw, NULL);
    if (f == REPORT_JSON)
        row_json(out, r, m, design_w, &rw, notes, c, x);
    else
        row_csv(out, r, m, design_w, &rw, c, x);
}

void report_end(FILE *out, FILE *err, report_format f, int quiet, const diag_warnings *design_w,
                const diag_warnings *runs_w, const diag_warnings *notes)
{
    if (f != REPORT_TEXT)
        return; /* JSON and CSV rows carry them */
    /* the table first, then the diagnostics: on one terminal they read in
       that order, and a redirected stdout holds the table alone */
    fflush(out);
    for (size_t k = 0; k < notes->n && !quiet; k++)
        text_line(err, "deploysim: note", notes->msg[k]);
    if (notes->dropped && !quiet)
        fprintf(err, "deploysim: note: ... and %zu more (--format json has each row's)\n", notes->dropped);
    for (size_t k = 0; k < design_w->n; k++)
        text_line(err, "deploysim: warning", design_w->msg[k]);
    if (design_w->dropped)
        fprintf(err, "deploysim: warning: ... and %zu more (--format json has each row's)\n", design_w->dropped);
    for (size_t k = 0; k < runs_w->n; k++)
        text_line(err, "deploysim: warning", runs_w->msg[k]);
    if (runs_w->dropped)
        fprintf(err, "deploysim: warning: ... and %zu more like these\n", runs_w->dropped);
}

/* The named cases of D other than CASE_NAME, ", "-separated, quoted for
 * JSON when QUOTE; how many. */
static size_t other_cases(const design *d, const char *case_name, int quote, char *buf, size_t len)
{
    size_t n = 0, used = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < d->ncases; k++) {
        if (case_name && strcmp(d->cases[k].name, case_name) == 0)
            continue;
        if (used < len)
            used += (size_t)snprintf(buf + used, len - used, "%s%s%s%s", n ? (quote ? "," : ", ") : "",
                                     quote ? "\"" : "", d->cases[k].name, quote ? "\"" : "");
        n++;
    }
    return n;
}

void report_window(FILE *out, report_format f, const study_window *w, const study_search *s, const design *d,
                   const char *case_name)
{
    char name[96], text[2048], others[1024];
    key_name(s->key, name, sizeof name);
    switch (f) {
    case REPORT_JSON:
        fprintf(out, "{\"key\":\"%s\",\"windows\":[", name);
        char a[FMTNUM_MAX], b[FMTNUM_MAX];
        for (size_t j = 0; j < w->nwindows; j++) {
            fmtnum_json(w->from[j], 1, a);
            fmtnum_json(w->to[j], 1, b);
            fprintf(out, "%s[%s,%s]", j ? "," : "", a, b);
        }
        fputc(']', out);
        fmtnum_json(w->recommended, 1, a);
        fprintf(out, ",\"recommended\":%s", a);
        fmtnum_json(w->min_margin_rel, 0, a);
        fprintf(out, ",\"min_margin_rel\":%s", a);
        /* the latching cliff the recommendation keeps STUDY_CLIFF_GUARD from */
        fmtnum_json(w->cliff, 1, a);
        fprintf(out, ",\"recommended_cliff\":%s", a);
        fprintf(out, ",\"resolution\":{\"absolute\":%.10g,\"relative\":%.10g", w->res.absolute, w->res.relative);
        if (w->res.fine_to > w->res.fine_from) /* the latching stretch's own grid (study.h) */
            fprintf(out, ",\"latching\":{\"from\":%.10g,\"to\":%.10g,\"absolute\":%.10g,\"relative\":%.10g}",
                    w->res.fine_from, w->res.fine_to, w->res.fine_absolute, w->res.fine_relative);
        fprintf(out, "},\"runs\":%zu", w->runs);
        if (w->nwindows == 0) {
            fputs(",\"excluded\":[", out);
            for (size_t i = 0; i < w->nreq; i++) {
                fprintf(out, "%s{\"name\":\"%s\",\"fails\":[", i ? "," : "", w->excl[i].name);
                for (size_t m = 0; m < w->excl[i].nfail; m++) {
                    fmtnum_json(w->excl[i].fail_from[m], 1, a);
                    fmtnum_json(w->excl[i].fail_to[m], 1, b);
                    fprintf(out, "%s[%s,%s]", m ? "," : "", a, b);
                }
                fputs("]}", out);
            }
            fputc(']', out);
        }
        other_cases(d, case_name, 1, others, sizeof others);
        fputs(",\"case\":", out);
        report_json_string(out, case_name ? case_name : "nominal");
        fprintf(out, ",\"cases_not_covered\":[%s],\"tolerances_not_covered\":%zu,\"solver_failures\":%zu}\n",
                others, d->ntol, w->solver_failures);
        break;
    case REPORT_TEXT: {
        study_window_explain(w, s, text, sizeof text);
        fprintf(out, "design window: %s\n", text);
        size_t nc = other_cases(d, case_name, 0, others, sizeof others);
        if (nc || d->ntol) {
            fprintf(out, "design window: for %s%s only; not covered:", case_name ? "the case " : "the nominal design",
                    case_name ? case_name : "");
            if (nc)
                fprintf(out, " the case%s %s (--case NAME searches one; --cases runs the recommended value in "
                        "each)%s", nc == 1 ? "" : "s", others, d->ntol ? ";" : "");
            if (d->ntol)
                fprintf(out, " the %zu tolerance%s (check the chosen value with --worst-case)", d->ntol,
                        d->ntol == 1 ? "" : "s");
            fputc('\n', out);
        }
        break;
    }
    case REPORT_CSV:
        break;
    }
}
