/* SPDX-License-Identifier: MIT */
/* sheet_row: the texts of the sheet's rows (see include/sheet_row.h): each
 * row's label, value and unit, the value fitted to a width, the info line
 * about the row under the cursor, and the search over the rows' texts. */
#include "sheet_row.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "units.h"
#include "utf8.h"

static void put(char *buf, size_t len, const char *text)
{
    if (buf)
        snprintf(buf, len, "%s", text);
}

/* The shortest decimal text of V of at most MAXP digits that reads back
 * to V exactly, else the one of MAXP digits. */
static void shortest_of(double v, int maxp, char *buf, size_t len)
{
    int p0 = fabs(v) >= 1 && fabs(v) < 1e17 ? (int)floor(log10(fabs(v))) + 1 : 1;
    if (p0 > maxp)
        p0 = maxp;
    for (int p = p0; p <= maxp; p++) {
        snprintf(buf, len, "%.*g", p, v + 0.0);
        if (strtod(buf, NULL) == v)
            break;
    }
    units_compact_exponent(buf);
}

/* The shortest decimal text of V that reads back to V exactly. */
static void shortest(double v, char *buf, size_t len)
{
    shortest_of(v, 17, buf, len);
}

/* A row's number in the unit its row shows; 0 when it has none (text, or
 * not given). */
static int row_number(const sheet *s, const sheet_row *row, double *v)
{
    const model_derived *d = &s->derived;
    const run_case *c = &s->cases[0];
    const model_result *r = &c->run.model;
    int ok = s->ncases > 0 && c->status == DS_OK;
    double per = NAN, decay = NAN;
    int under = sheet_underdamped(s, &per, &decay);
    *v = NAN;
    switch (row->kind) {
    case ROW_GROUP:
        return 0;
    case ROW_SETTING: {
        const settings_info *in = &settings_table[row->id];
        if (in->type != SET_REAL && in->type != SET_COUNT)
            return 0;
        *v = design_get(&s->d, (settings_id)row->id);
        if (in->type == SET_REAL)
            *v = sheet_display_value(s, (settings_id)row->id, *v);
        return isfinite(*v);
    }
    case ROW_DERIVED:
        switch (row->id) {
        case DER_R_T: *v = d->R; break;
        case DER_K_T: *v = d->k_t * 1e3; break;
        case DER_RTOT: *v = d->R_tot; break;
        case DER_JTOT: *v = d->J_tot; break;
        case DER_FTOT: *v = d->F_tot; break;
        case DER_CMOTOR: *v = d->c_motor; break;
        case DER_TAU_E: *v = d->tau_e * 1e6; break;
        case DER_TAU_FAST: *v = under ? per : d->tau_mech_fast; break;
        case DER_TAU_SLOW: *v = under ? decay : d->tau_mech_slow; break;
        case DER_ZETA: *v = d->zeta; break;
        default: return 0;
        }
        return isfinite(*v);
    case ROW_REQUIREMENT:
        return 0; /* a signed margin: row_value writes it */
    case ROW_TOLERANCE:
        return 0; /* text: sheet_tol_row_text */
    case ROW_RESULT:
        if (!ok)
            return 0;
        switch (row->id) {
        case RES_TIME: *v = r->deployed ? r->deploy_time : NAN; break;
        case RES_LATCH: *v = r->deployed ? r->latch_speed / UNITS_DEG : NAN; break;
        case RES_PEAK: *v = r->peak_speed / UNITS_DEG; break;
        case RES_CURRENT: *v = r->peak_current; break;
        case RES_KE: *v = r->deployed ? r->latch_ke : NAN; break;
        case RES_ESPRING: *v = r->e_spring; break;
        case RES_EEXT: *v = r->e_external; break;
        case RES_LATCH_T: *v = r->latch_compliant && r->deployed ? r->latch_peak_torque : NAN; break;
        case RES_GEAR_T: *v = r->latch_compliant ? r->gear_peak_torque : NAN; break;
        default: return 0;
        }
        return isfinite(*v);
    }
    return 0;
}

static const char *row_label(const sheet *s, const sheet_row *row, const char **unit)
{
    int under = sheet_underdamped(s, NULL, NULL);
    *unit = "";
    switch (row->kind) {
    case ROW_GROUP:
        return row->title;
    case ROW_SETTING:
        if (settings_table[row->id].type == SET_REAL)
            *unit = sheet_unit(s, (settings_id)row->id);
        return settings_table[row->id].name;
    case ROW_DERIVED:
        switch (row->id) {
        case DER_R_T: *unit = "ohm"; return "R at temperature";
        case DER_K_T: *unit = "mNm/A"; return "k_t at temperature";
        case DER_RTOT: *unit = "ohm"; return "R_tot";
        case DER_JTOT: *unit = "kg m^2"; return "J_tot";
        case DER_FTOT: *unit = "N m s/rad"; return "F_tot";
        case DER_CMOTOR: *unit = "N m s/rad"; return "motor damping c";
        case DER_TAU_E: *unit = "us"; return "tau_e = L/R_tot";
        case DER_TAU_FAST: *unit = "s"; return under ? "period (underdamped)" : "tau_mech fast";
        case DER_TAU_SLOW: *unit = "s"; return under ? "decay time 2J/c" : "tau_mech slow";
        case DER_ZETA:
            return s->derived.zeta < 1.0 ? "zeta (underdamped)" : s->derived.zeta > 1.0 ? "zeta (overdamped)"
                                                                                  : "zeta (critical)";
        case DER_MODEL: return "model in use";
        default: return "";
        }
    case ROW_REQUIREMENT:
        *unit = settings_table[row->id].display_unit;
        return settings_table[row->id].name;
    case ROW_TOLERANCE:
        return ""; /* sheet_row_text asks sheet_tol_row_text */
    case ROW_RESULT:
        switch (row->id) {
        case RES_OUTCOME: return "outcome";
        case RES_TIME: *unit = "s"; return "deployment time";
        case RES_LATCH: *unit = "deg/s"; return "latch speed";
        case RES_PEAK: *unit = "deg/s"; return "peak speed";
        case RES_CURRENT: *unit = "A"; return "peak current";
        case RES_KE: *unit = "J"; return "latch kinetic energy";
        case RES_ESPRING: *unit = "J"; return "spring energy released";
        case RES_EEXT: *unit = "J"; return "energy into R_ext";
        case RES_MARGIN: *unit = "ECSS/NASA"; return "motorisation margin";
        case RES_LATCH_T: *unit = "N m"; return "peak latch torque";
        case RES_GEAR_T: *unit = "N m"; return "peak gear torque";
        default: return "";
        }
    }
    return "";
}

/* The row's value as text (numbers with at most WIDTH cells, 0: any). */
static void row_value(const sheet *s, const sheet_row *row, int width, char *value, size_t vlen)
{
    double v;
    const run_case *c = &s->cases[0];
    const model_result *r = &c->run.model;
    if (!value)
        return;
    value[0] = '\0';
    if (row->kind == ROW_GROUP)
        return;
    if (row_number(s, row, &v)) {
        if (row->kind == ROW_SETTING && settings_table[row->id].type == SET_COUNT)
            snprintf(value, vlen, "%.0f", v);
        else
            sheet_format_number(v, width, value, vlen);
        return;
    }
    if (row->kind == ROW_TOLERANCE) {
        sheet_tol_row_text(sheet_tol_shown(s), &s->d, row->id, NULL, 0, value, vlen, NULL, 0);
        return;
    }
    if (row->kind == ROW_SETTING) {
        const settings_info *in = &settings_table[row->id];
        if (in->type == SET_TEXT || in->type == SET_CHOICE)
            snprintf(value, vlen, "%s", s->d.text[row->id]);
        else
            put(value, vlen, "-"); /* a datasheet figure not given */
        return;
    }
    if (row->kind == ROW_DERIVED) {
        if (row->id == DER_MODEL && s->ncases > 0)
            /* the run's own (auto may have fallen back), with its solver */
            snprintf(value, vlen, "%s, %s", model_kind_name(s->cases[0].run.model.used),
                     model_solver_name(s->cases[0].run.model.solver));
        else
            put(value, vlen, row->id == DER_MODEL ? model_kind_name(s->used) : "-");
        return;
    }
    if (row->kind == ROW_REQUIREMENT) {
        /* the margin of the current run, signed, in the key's unit */
        const run_req *q = sheet_requirement(s, row);
        if (!q) {
            put(value, vlen, "-");
        } else if (!isfinite(q->margin)) {
            put(value, vlen, "no latch");
        } else {
            double f;
            char num[48];
            study_key_unit((settings_id)row->id, &f);
            sheet_format_number(q->margin / f, width > 1 ? width - 1 : 0, num, sizeof num);
            snprintf(value, vlen, "%s%s", q->margin > 0 ? "+" : "", num);
        }
        return;
    }
    int ok = s->ncases > 0 && c->status == DS_OK;
    if (row->id == RES_OUTCOME) {
        if (!ok)
            put(value, vlen, "solver failed");
        else
            sheet_outcome_text(r, s->deg, value, vlen);
        return;
    }
    if (row->id == RES_MARGIN && ok && c->run.margins.valid) {
        /* the smallest over the travel of each standard (margin.h) */
        snprintf(value, vlen, "%.3g / %.3g", c->run.margins.ecss.min, c->run.margins.nasa.min);
        return;
    }
    put(value, vlen, "-");
}

void sheet_row_text(const sheet *s, const sheet_row *row, char *label, size_t llen,
                    char *value, size_t vlen, char *unit, size_t ulen)
{
    const char *u;
    if (row->kind == ROW_TOLERANCE) {
        sheet_tol_row_text(sheet_tol_shown(s), &s->d, row->id, label, llen, value, vlen, unit, ulen);
        return;
    }
    put(label, llen, row_label(s, row, &u));
    put(unit, ulen, u);
    row_value(s, row, 0, value, vlen);
}

void sheet_row_value_fit(const sheet *s, const sheet_row *row, int width, char *value, size_t vlen)
{
    double v;
    row_value(s, row, width, value, vlen);
    if (row_number(s, row, &v))
        return; /* a number is never cut: it has lost digits to fit */
    /* text from the design shows its control characters escaped (utf8.h),
     * and is cut in terminal cells, between characters: "FAULHABER 2232~" */
    char raw[512]; /* a design's text (DESIGN_TEXT_MAX), an outcome */
    snprintf(raw, sizeof raw, "%s", value);
    utf8_escape(raw, value, vlen);
    size_t len = strlen(value);
    if (width > 0 && utf8_cells(value, len) > width) {
        size_t keep = utf8_fit(value, len, width - 1, NULL);
        if (keep + 2 <= vlen) {
            value[keep] = '~';
            value[keep + 1] = '\0';
        }
    }
}

/* V as the shortest decimal of at most 15 digits that reads back, else
 * with 15: a value shown beside its exact form, without binary noise
 * ("233.15", not "233.14999999999998"). */
static void shortest_clean(double v, char *buf, size_t len)
{
    shortest_of(v, 15, buf, len);
}

static const char *derived_formula(int id)
{
    switch (id) {
    case DER_RTOT: return "R + R_ext";
    case DER_JTOT: return "J_panel + J_gear + n^2 J_rotor / eta_b";
    case DER_FTOT: return "F_hinge + F_gear + n^2 F_rotor / eta_b";
    case DER_CMOTOR: return "n^2 k_t k_e / (eta_b R_tot)";
    case DER_TAU_E: return "L / R_tot";
    case DER_TAU_FAST: return "of J_tot s^2 + c s + k_s (underdamped: 2 pi / omega_d)";
    case DER_TAU_SLOW: return "of J_tot s^2 + c s + k_s (underdamped: envelope 2 J_tot / c)";
    case DER_ZETA: return "c / (2 sqrt(k_s J_tot)), c = F_tot + motor damping";
    case DER_MODEL: return "simulation.model; auto: reduced when L = 0 or tau_e / tau_mech fast < rtol";
    default: return "";
    }
}

void sheet_row_info(const sheet *s, const sheet_row *row, char *buf, size_t len)
{
    const char *unit;
    const char *label = row_label(s, row, &unit);
    char val[64] = "", si[64] = "", vunit[64];
    double v;
    buf[0] = '\0';
    if (row->kind == ROW_GROUP)
        return;
    if (row->kind == ROW_TOLERANCE) {
        sheet_tol_row_info(sheet_tol_shown(s), &s->d, row->id, buf, len);
        return;
    }
    if (row->kind == ROW_SETTING && settings_table[row->id].type == SET_REAL && row_number(s, row, &v)) {
        /* exact, in the row's unit unless that takes binary noise */
        sheet_value_text(s, (settings_id)row->id, val, sizeof val, vunit, sizeof vunit);
        unit = vunit;
    } else if (row_number(s, row, &v)) {
        shortest(v, val, sizeof val);
    } else {
        row_value(s, row, 0, val, sizeof val);
        unit = "";
    }
    const char *sp = unit[0] ? " " : "";
    if (row->kind == ROW_SETTING) {
        settings_id id = (settings_id)row->id;
        const settings_info *in = &settings_table[id];
        char how[240], src[400];
        double x = design_get(&s->d, id);
        if (in->type == SET_REAL && isfinite(x) && strcmp(unit, units_si_name(in->dim)) != 0 &&
            (settings_display_factor(id) != 1.0 || strcmp(unit, in->display_unit))) {
            char t[48];
            shortest_clean(x, t, sizeof t);
            snprintf(si, sizeof si, " = %s %s", t, units_si_name(in->dim));
        }
        if (design_derivation(&s->d, id, how, sizeof how))
            snprintf(src, sizeof src, "derived %s", how);
        else if (!s->d.given[id])
            snprintf(src, sizeof src, (in->flags & SETF_DEFAULT_FROM) ? "default: follows %s" : "default%s",
                     (in->flags & SETF_DEFAULT_FROM) ? settings_table[settings_default_from(id)].name : "");
        else if (strcmp(s->d.origin[id], "the sheet") == 0 || strcmp(s->d.origin[id], "the picker") == 0)
            snprintf(src, sizeof src, "%s", strcmp(s->d.origin[id], "the sheet") == 0 ? "typed" : "picked");
        else if (strncmp(s->d.origin[id], "preset ", 7) == 0) {
            /* "preset NAME (file:line)": the name is what matters */
            snprintf(src, sizeof src, "%.300s", s->d.origin[id]);
            char *paren = strstr(src, " (");
            if (paren)
                *paren = '\0';
        } else
            snprintf(src, sizeof src, "from %.300s", s->d.origin[id][0] ? s->d.origin[id] : "the file");
        snprintf(buf, len, "%s.%s = %s%s%s%s  [%s]", in->group, in->name, val, sp, unit, si, src);
        return;
    }
    if (row->kind == ROW_DERIVED) {
        snprintf(buf, len, "%s = %s%s%s  [derived: %s]", label, val, sp, unit, derived_formula(row->id));
        return;
    }
    char rx[32];
    sheet_format_number(s->ncases ? s->cases[0].r_ext : NAN, 0, rx, sizeof rx);
    if (row->kind == ROW_REQUIREMENT) {
        snprintf(buf, len, "requirements.%s: margin %s%s%s  [of the run at R_ext %s ohm; + passes, - fails]",
                 label, val, sp, unit, rx);
        return;
    }
    snprintf(buf, len, "%s = %s%s%s  [result of the run at R_ext %s ohm]", label, val, sp, unit, rx);
}

static int contains_nocase(const char *hay, const char *needle)
{
    size_t n = strlen(needle);
    for (; *hay; hay++)
        if (strncasecmp(hay, needle, n) == 0)
            return 1;
    return n == 0;
}

int sheet_row_find(const sheet *s, const char *text, int dir, size_t *found)
{
    if (!text[0] || s->nrows == 0)
        return 0;
    for (size_t k = 1; k <= s->nrows; k++) {
        size_t r = dir >= 0 ? (s->cursor + k) % s->nrows : (s->cursor + s->nrows - k % s->nrows) % s->nrows;
        const sheet_row *row = &s->rows[r];
        char label[160], key[160] = "";
        sheet_row_text(s, row, label, sizeof label, NULL, 0, NULL, 0);
        if (row->kind == ROW_GROUP) {
            /* a section heading is found too: at its first row (the
             * cursor is never on a heading; the heading shows above it) */
            if (!contains_nocase(label, text))
                continue;
            for (size_t f = r + 1; f < s->nrows; f++)
                if (s->rows[f].kind != ROW_GROUP) {
                    *found = f;
                    return 1;
                }
            continue;
        }
        if (row->kind == ROW_SETTING || row->kind == ROW_REQUIREMENT)
            snprintf(key, sizeof key, "%s.%s", settings_table[row->id].group, settings_table[row->id].name);
        if (contains_nocase(label, text) || contains_nocase(key, text)) {
            *found = r;
            return 1;
        }
    }
    return 0;
}
