/* sheet: the screen's state without drawing (see include/sheet.h). */
#include "sheet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"

static void build_rows(sheet *s)
{
    const char *group = "";
    s->nrows = 0;
    for (int i = 0; i < S_COUNT; i++) {
        if (strcmp(group, settings_table[i].group) != 0) {
            group = settings_table[i].group;
            s->rows[s->nrows++] = (sheet_row){ ROW_GROUP, 0, group };
        }
        s->rows[s->nrows++] = (sheet_row){ ROW_SETTING, i, NULL };
    }
    s->rows[s->nrows++] = (sheet_row){ ROW_GROUP, 0, "derived" };
    for (int i = 0; i < DER_COUNT; i++)
        s->rows[s->nrows++] = (sheet_row){ ROW_DERIVED, i, NULL };
    s->rows[s->nrows++] = (sheet_row){ ROW_GROUP, 0, "results" };
    for (int i = 0; i < RES_COUNT; i++)
        s->rows[s->nrows++] = (sheet_row){ ROW_RESULT, i, NULL };
}

static int same_values(const design *a, const design *b)
{
    return memcmp(a->num, b->num, sizeof a->num) == 0 &&
           memcmp(a->text, b->text, sizeof a->text) == 0;
}

static void update_modified(sheet *s)
{
    s->modified = !same_values(&s->d, s->saved);
}

ds_status sheet_init(sheet *s, const design *d, const char *path, diag *e)
{
    memset(s, 0, sizeof *s);
    s->undo = calloc(SHEET_UNDO, sizeof *s->undo);
    s->redo = calloc(SHEET_UNDO, sizeof *s->redo);
    s->saved = calloc(1, sizeof *s->saved);
    if (!s->undo || !s->redo || !s->saved) {
        sheet_free(s);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    s->d = *d;
    *s->saved = *d;
    snprintf(s->path, sizeof s->path, "%s", path ? path : "");
    build_rows(s);
    s->cursor = 1; /* the first setting, under the first heading */
    const double fam[] = { 0, 10, 20, 30, 50 }; /* the paper's Fig. 5 and 6 */
    memcpy(s->family, fam, sizeof fam);
    s->nfamily = 5;
    s->dt = 0.01;
    return DS_OK;
}

void sheet_free(sheet *s)
{
    for (size_t k = 0; k < 1 + SHEET_MAX_FAMILY; k++)
        model_trace_free(&s->cases[k].trace);
    free(s->undo);
    free(s->redo);
    free(s->saved);
    s->undo = s->redo = s->saved = NULL;
}

/* Record the present state before a change. */
static void push_undo(sheet *s)
{
    if (s->undo_len == SHEET_UNDO) {
        memmove(s->undo, s->undo + 1, (SHEET_UNDO - 1) * sizeof *s->undo);
        s->undo_len--;
    }
    s->undo[s->undo_len++] = s->d;
    s->redo_len = 0;
}

int sheet_undo(sheet *s)
{
    if (s->undo_len == 0)
        return 0;
    s->redo[s->redo_len++] = s->d;
    s->d = s->undo[--s->undo_len];
    update_modified(s);
    return 1;
}

int sheet_redo(sheet *s)
{
    if (s->redo_len == 0)
        return 0;
    s->undo[s->undo_len++] = s->d;
    s->d = s->redo[--s->redo_len];
    update_modified(s);
    return 1;
}

/* Apply a changed copy of the design if it is valid. */
static ds_status commit(sheet *s, const design *next, diag *e)
{
    ds_status st = design_validate(next, e);
    if (st != DS_OK)
        return st;
    if (same_values(next, &s->d))
        return DS_OK;
    push_undo(s);
    s->d = *next;
    update_modified(s);
    return DS_OK;
}

ds_status sheet_replace(sheet *s, const design *d, diag *e)
{
    return commit(s, d, e);
}

ds_status sheet_open(sheet *s, const design *d, const char *path, diag *e)
{
    ds_status st = design_validate(d, e);
    if (st != DS_OK)
        return st;
    s->d = *d;
    *s->saved = *d;
    snprintf(s->path, sizeof s->path, "%s", path);
    s->undo_len = s->redo_len = 0;
    s->modified = 0;
    return DS_OK;
}

void sheet_mark_saved(sheet *s, const char *path)
{
    *s->saved = s->d;
    snprintf(s->path, sizeof s->path, "%s", path);
    s->modified = 0;
}

settings_id sheet_current(const sheet *s)
{
    return (settings_id)s->rows[s->cursor].id;
}

void sheet_move(sheet *s, int delta)
{
    int step = delta > 0 ? 1 : -1;
    size_t c = s->cursor;
    for (int moved = 0; moved != delta;) {
        long next = (long)c + step;
        while (next >= 0 && next < (long)s->nrows && s->rows[next].kind != ROW_SETTING)
            next += step;
        if (next < 0 || next >= (long)s->nrows)
            break;
        c = (size_t)next;
        moved += step;
    }
    s->cursor = c;
}

/* Only digits, signs, a decimal point or comma, an exponent and spaces. */
static int bare_number(const char *t)
{
    int digits = 0;
    for (; *t; t++) {
        if (*t >= '0' && *t <= '9')
            digits = 1;
        else if (!strchr("+-.,eE ", *t))
            return 0;
    }
    return digits;
}

ds_status sheet_edit(sheet *s, settings_id id, const char *text, diag *e)
{
    design next = s->d;
    const settings_info *in = &settings_table[id];
    char with_unit[320];
    /* on the sheet a number without a unit is in the unit the row shows */
    if (in->type == SET_REAL && in->display_unit[0] && bare_number(text)) {
        snprintf(with_unit, sizeof with_unit, "%.200s %s", text, in->display_unit);
        text = with_unit;
    }
    ds_status st = design_set_text(&next, id, text, "the sheet", e);
    if (st != DS_OK)
        return st;
    return commit(s, &next, e);
}

ds_status sheet_nudge(sheet *s, settings_id id, int steps, diag *e)
{
    const settings_info *in = &settings_table[id];
    char text[96];
    if (in->type == SET_TEXT)
        return diag_fail(e, DS_ERR_INPUT, "%s.%s is text: press Enter to edit it", in->group, in->name);
    if (in->type == SET_CHOICE) {
        int n = 0, cur = 0;
        while (settings_model_choices[n]) {
            if (strcmp(settings_model_choices[n], s->d.text[id]) == 0)
                cur = n;
            n++;
        }
        int next = ((cur + (steps > 0 ? 1 : -1)) % n + n) % n;
        return sheet_edit(s, id, settings_model_choices[next], e);
    }
    double v = design_get(&s->d, id), nv;
    if (!isfinite(v))
        return diag_fail(e, DS_ERR_INPUT, "%s.%s is not given: press Enter to type a value",
                         in->group, in->name);
    if (id == S_CIRCUIT_REXT) {
        nv = v + steps * 1.0;
    } else if (in->dim == DIM_ANGLE) {
        /* in whole degrees' steps, rounded in degrees so that it cannot drift */
        double deg = round((v / UNITS_DEG + steps) * 1e9) / 1e9;
        snprintf(text, sizeof text, "%.12g deg", deg);
        return sheet_edit(s, id, text, e);
    } else if (in->type == SET_COUNT) {
        double step = fmax(1.0, round(fabs(v) * 0.01));
        nv = v + steps * step;
    } else if (v != 0.0) {
        nv = v * pow(1.01, steps);
    } else {
        double unit = 1.0;
        char u[64], err[128];
        snprintf(u, sizeof u, "1 %s", in->display_unit);
        if (in->display_unit[0] && units_parse(u, in->dim, &unit, err, sizeof err) != 0)
            unit = 1.0;
        nv = steps * 0.1 * unit;
    }
    if (in->type == SET_COUNT)
        nv = round(nv);
    /* clamp into the valid range (an open lower bound is not reachable) */
    if (nv > in->max)
        nv = in->max;
    if (nv < in->min || ((in->flags & SETF_MIN_OPEN) && nv <= in->min))
        nv = (in->flags & SETF_MIN_OPEN) ? v : in->min;
    /* SI with a unit-free marker: design_set_text, not the sheet's rule */
    snprintf(text, sizeof text, "%.17g", nv);
    design next = s->d;
    ds_status st = design_set_text(&next, id, text, "the sheet", e);
    if (st != DS_OK)
        return st;
    return commit(s, &next, e);
}

ds_status sheet_set_family(sheet *s, const char *list, diag *e)
{
    double v[SHEET_MAX_FAMILY];
    size_t n = 0;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", list);
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char err[256];
        if (n == SHEET_MAX_FAMILY)
            return diag_fail(e, DS_ERR_INPUT, "family: at most %d values", SHEET_MAX_FAMILY);
        if (units_parse(tok, DIM_RESISTANCE, &v[n], err, sizeof err) != 0)
            return diag_fail(e, DS_ERR_INPUT, "family: \"%s\": %s", tok, err);
        if (!(v[n] >= 0 && v[n] <= settings_table[S_CIRCUIT_REXT].max))
            return diag_fail(e, DS_ERR_INPUT, "family: %g ohm is out of range", v[n]);
        int dup = 0;
        for (size_t k = 0; k < n; k++)
            dup |= v[k] == v[n];
        if (!dup)
            n++;
    }
    memcpy(s->family, v, n * sizeof *v);
    s->nfamily = n;
    return DS_OK;
}

void sheet_format_family(const sheet *s, char *buf, size_t len)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < s->nfamily && used < len; k++)
        used += (size_t)snprintf(buf + used, len - used, "%s%g", k ? "," : "", s->family[k]);
}

ds_status sheet_rerun(sheet *s, diag *e)
{
    model_params p;
    double r_ext = design_get(&s->d, S_CIRCUIT_REXT);
    ds_status st = model_params_from_design(&s->d, r_ext, MODEL_AUTO, &p, e);
    if (st != DS_OK)
        return st;
    model_derive(&p, &s->derived);
    s->used = p.used;
    s->warnings.n = 0;
    design_physics_warnings(&s->d, &s->warnings);
    s->cases[0].r_ext = r_ext;
    s->ncases = 1;
    for (size_t k = 0; k < s->nfamily; k++)
        if (s->family[k] != r_ext) /* the current design is drawn already */
            s->cases[s->ncases++].r_ext = s->family[k];
    st = model_run_cases(&s->d, s->cases, s->ncases, s->dt, e);
    if (st != DS_OK)
        return st;
    /* sample finely enough for the plot's resolution next time: about
     * 2000 samples over the longest run */
    double t_max = 0;
    for (size_t k = 0; k < s->ncases; k++)
        if (s->cases[k].status == DS_OK && s->cases[k].result.final_time > t_max)
            t_max = s->cases[k].result.final_time;
    double want = t_max > 0 ? t_max / 2000.0 : 0.01;
    if (want < 1e-4) want = 1e-4;
    if (want < s->dt * 0.5 || want > s->dt * 2) {
        s->dt = want;
        return model_run_cases(&s->d, s->cases, s->ncases, s->dt, e);
    }
    return DS_OK;
}

static void fmt(char *buf, size_t len, const char *f, double v)
{
    if (buf)
        snprintf(buf, len, f, v);
}

static void put(char *buf, size_t len, const char *text)
{
    if (buf)
        snprintf(buf, len, "%s", text);
}

void sheet_row_text(const sheet *s, const sheet_row *row, char *label, size_t llen,
                    char *value, size_t vlen, char *unit, size_t ulen)
{
    put(label, llen, "");
    put(value, vlen, "");
    put(unit, ulen, "");
    switch (row->kind) {
    case ROW_GROUP:
        put(label, llen, row->title);
        return;
    case ROW_SETTING: {
        const settings_info *in = &settings_table[row->id];
        put(label, llen, in->name);
        if (value) {
            design_format_value(&s->d, (settings_id)row->id, value, vlen);
            if (in->type == SET_REAL && !isfinite(design_get(&s->d, (settings_id)row->id)))
                put(value, vlen, "-"); /* a datasheet figure not given */
        }
        if (in->type == SET_REAL)
            put(unit, ulen, in->display_unit);
        return;
    }
    case ROW_DERIVED: {
        const model_derived *d = &s->derived;
        switch (row->id) {
        case DER_RTOT: put(label, llen, "R_tot"); fmt(value, vlen, "%.6g", d->R_tot); put(unit, ulen, "ohm"); break;
        case DER_JTOT: put(label, llen, "J_tot"); fmt(value, vlen, "%.6g", d->J_tot); put(unit, ulen, "kg m^2"); break;
        case DER_FTOT: put(label, llen, "F_tot"); fmt(value, vlen, "%.6g", d->F_tot); put(unit, ulen, "N m s/rad"); break;
        case DER_CMOTOR: put(label, llen, "motor damping c"); fmt(value, vlen, "%.6g", d->c_motor); put(unit, ulen, "N m s/rad"); break;
        case DER_TAU_E: put(label, llen, "tau_e = L/R_tot"); fmt(value, vlen, "%.4g", d->tau_e * 1e6); put(unit, ulen, "us"); break;
        case DER_TAU_FAST: put(label, llen, "tau_mech fast"); fmt(value, vlen, "%.4g", d->tau_mech_fast); put(unit, ulen, "s"); break;
        case DER_TAU_SLOW: put(label, llen, "tau_mech slow"); fmt(value, vlen, "%.4g", d->tau_mech_slow); put(unit, ulen, "s"); break;
        case DER_ZETA: put(label, llen, "damping ratio"); fmt(value, vlen, "%.4g", d->zeta); break;
        case DER_MODEL: put(label, llen, "model in use"); put(value, vlen, model_kind_name(s->used)); break;
        default: break;
        }
        return;
    }
    case ROW_RESULT: {
        const model_case *c = &s->cases[0];
        const model_result *r = &c->result;
        int ok = s->ncases > 0 && c->status == DS_OK;
        switch (row->id) {
        case RES_OUTCOME:
            put(label, llen, "outcome");
            if (!ok) put(value, vlen, "solver failed");
            else if (value) model_outcome_short(r, value, vlen);
            break;
        case RES_TIME: put(label, llen, "deployment time"); if (ok && r->deployed) fmt(value, vlen, "%.5g", r->deploy_time); else put(value, vlen, "-"); put(unit, ulen, "s"); break;
        case RES_LATCH: put(label, llen, "latch speed"); if (ok && r->deployed) fmt(value, vlen, "%.5g", r->latch_speed / UNITS_DEG); else put(value, vlen, "-"); put(unit, ulen, "deg/s"); break;
        case RES_PEAK: put(label, llen, "peak speed"); if (ok) fmt(value, vlen, "%.5g", r->peak_speed / UNITS_DEG); put(unit, ulen, "deg/s"); break;
        case RES_CURRENT: put(label, llen, "peak current"); if (ok) fmt(value, vlen, "%.4g", r->peak_current); put(unit, ulen, "A"); break;
        case RES_KE: put(label, llen, "latch kinetic energy"); if (ok) fmt(value, vlen, "%.4g", r->latch_ke * 1e3); put(unit, ulen, "mJ"); break;
        case RES_EEXT: put(label, llen, "energy into R_ext"); if (ok) fmt(value, vlen, "%.4g", r->e_external); put(unit, ulen, "J"); break;
        default: break;
        }
        return;
    }
    }
}
