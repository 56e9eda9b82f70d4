/* sheet: the screen's state without drawing (see include/sheet.h). */
#include "sheet.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"

static void append_requirement_rows(sheet *s);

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
    append_requirement_rows(s);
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
    /* an optional figure (a datasheet value, a requirement) is cleared by
       an empty entry or "-" */
    if ((in->flags & SETF_OPTIONAL) && (text[0] == '\0' || strcmp(text, "-") == 0)) {
        next.num[id] = NAN;
        next.given[id] = 0;
        next.origin[id][0] = '\0';
        return commit(s, &next, e);
    }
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
        const char *const *ch = settings_choices(id);
        int n = 0, cur = 0;
        while (ch[n]) {
            if (strcmp(ch[n], s->d.text[id]) == 0)
                cur = n;
            n++;
        }
        int next = ((cur + (steps > 0 ? 1 : -1)) % n + n) % n;
        return sheet_edit(s, id, ch[next], e);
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

static ds_status sheet_after_rerun(sheet *s, diag *e);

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
        if ((st = model_run_cases(&s->d, s->cases, s->ncases, s->dt, e)) != DS_OK)
            return st;
    }
    return sheet_after_rerun(s, e);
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
        case DER_MODEL:
            /* the run's own (auto may have fallen back), with its solver */
            put(label, llen, "model in use");
            if (s->ncases > 0 && value)
                snprintf(value, vlen, "%s, %s", model_kind_name(s->cases[0].result.used),
                         model_solver_name(s->cases[0].result.solver));
            else
                put(value, vlen, model_kind_name(s->used));
            break;
        default: break;
        }
        return;
    }
    case ROW_REQUIREMENT: {
        const settings_info *in = &settings_table[row->id];
        const study_req *q = sheet_requirement(s, row);
        put(label, llen, in->name);
        put(unit, ulen, in->display_unit);
        if (!q) {
            put(value, vlen, "-");
        } else if (!isfinite(q->margin)) {
            put(value, vlen, "no latch");
        } else if (value) {
            double f;
            study_key_unit((settings_id)row->id, &f);
            snprintf(value, vlen, "%+.4g", q->margin / f);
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
            else if (r->deployed) put(value, vlen, "deployed");
            else if (value) snprintf(value, vlen, "%s at %.4g deg", model_outcome_name(r->outcome), r->final_angle / UNITS_DEG);
            break;
        case RES_TIME: put(label, llen, "deployment time"); if (ok && r->deployed) fmt(value, vlen, "%.5g", r->deploy_time); else put(value, vlen, "-"); put(unit, ulen, "s"); break;
        case RES_LATCH: put(label, llen, "latch speed"); if (ok && r->deployed) fmt(value, vlen, "%.5g", r->latch_speed / UNITS_DEG); else put(value, vlen, "-"); put(unit, ulen, "deg/s"); break;
        case RES_PEAK: put(label, llen, "peak speed"); if (ok) fmt(value, vlen, "%.5g", r->peak_speed / UNITS_DEG); put(unit, ulen, "deg/s"); break;
        case RES_CURRENT: put(label, llen, "peak current"); if (ok) fmt(value, vlen, "%.4g", r->peak_current); put(unit, ulen, "A"); break;
        case RES_KE: put(label, llen, "latch kinetic energy"); if (ok) fmt(value, vlen, "%.4g", r->latch_ke * 1e3); put(unit, ulen, "mJ"); break;
        case RES_EEXT: put(label, llen, "energy into R_ext"); if (ok) fmt(value, vlen, "%.4g", r->e_external); put(unit, ulen, "J"); break;
        case RES_MARGIN:
            /* the smallest over the travel of each standard (margin.h) */
            put(label, llen, "motorisation margin");
            if (ok && r->margins.valid && value)
                snprintf(value, vlen, "%.3g / %.3g", r->margins.ecss.min, r->margins.nasa.min);
            put(unit, ulen, "ECSS/NASA");
            break;
        default: break;
        }
        return;
    }
    }
}

/* ---- requirements, solve, sweep view (issue 7) ------------------------- */

/* The "requirements" check section: one row per requirement key, after the
 * results; the rows show the margin of the current run. */
static void append_requirement_rows(sheet *s)
{
    s->rows[s->nrows++] = (sheet_row){ ROW_GROUP, 0, "requirements check" };
    for (int i = 0; i < S_COUNT; i++)
        if (strcmp(settings_table[i].group, "requirements") == 0 && s->nrows < SHEET_MAX_ROWS)
            s->rows[s->nrows++] = (sheet_row){ ROW_REQUIREMENT, i, NULL };
}

const study_req *sheet_requirement(const sheet *s, const sheet_row *row)
{
    if (row->kind != ROW_REQUIREMENT || s->ncases == 0 || s->cases[0].status != DS_OK)
        return NULL;
    for (size_t k = 0; k < s->reqs.n; k++)
        if ((int)s->reqs.r[k].key == row->id)
            return &s->reqs.r[k];
    return NULL;
}

static ds_status sheet_after_rerun(sheet *s, diag *e)
{
    if (s->ncases > 0 && s->cases[0].status == DS_OK)
        study_requirements_eval(&s->d, &s->cases[0].result, &s->reqs);
    else
        s->reqs.n = 0;
    return s->sweep.enabled ? sheet_sweep_update(s, e) : DS_OK;
}

ds_status sheet_set_value(sheet *s, settings_id id, double si, diag *e)
{
    design next = s->d;
    ds_status st = design_set_value(&next, id, si, "the sheet", e);
    if (st != DS_OK)
        return st;
    return commit(s, &next, e);
}

ds_status sheet_solve(sheet *s, const char *target, char *msg, size_t len, diag *e)
{
    study_target t;
    study_search srch;
    char err[1024];
    if (study_target_parse(target, &t, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s", err);
    study_solution *sol = malloc(sizeof *sol);
    if (!sol)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    study_search_default(&s->d, S_CIRCUIT_REXT, &srch);
    /* the full model is stiff: 200 runs of it on DP45 would freeze the
       screen for seconds, so with simulation.solver = dp45 the search runs
       the reduced model (L -> 0) and says so; on rodas4 (auto) a full-model
       run costs tens of microseconds and the search uses it */
    model_solver sv = SOLVER_AUTO;
    if (model_solver_parse(s->d.text[S_SIM_SOLVER], &sv) != 0)
        sv = SOLVER_AUTO;
    int reduced = s->used == MODEL_FULL && sv == SOLVER_DP45;
    design *dd = &s->d, *copy = NULL;
    if (reduced) {
        copy = malloc(sizeof *copy);
        if (!copy) {
            free(sol);
            return diag_fail(e, DS_ERR_NOMEM, "out of memory");
        }
        *copy = s->d;
        snprintf(copy->text[S_SIM_MODEL], sizeof copy->text[S_SIM_MODEL], "reduced");
        dd = copy;
    }
    ds_status st = study_solve(dd, &t, &srch, sol, e);
    free(copy);
    if (st == DS_OK && sol->nroots == 0) {
        study_solution_explain(sol, &t, &srch, err, sizeof err);
        st = diag_fail(e, DS_ERR_INPUT, "%s", err);
    }
    if (st != DS_OK) {
        free(sol);
        return st;
    }
    double now = design_get(&s->d, S_CIRCUIT_REXT);
    size_t best = 0;
    for (size_t k = 1; k < sol->nroots; k++)
        if (fabs(sol->x[k] - now) < fabs(sol->x[best] - now))
            best = k;
    double x = sol->x[best], f;
    const char *u = study_quantity_unit(t.q, &f);
    size_t nroots = sol->nroots;
    free(sol);
    if ((st = sheet_set_value(s, S_CIRCUIT_REXT, x, e)) != DS_OK)
        return st;
    snprintf(msg, len, "R_ext %.6g ohm gives %s = %.6g %s%s%s", x, study_quantity_name(t.q), t.value / f, u,
             reduced ? " in the reduced model" : "",
             nroots > 1 ? " (the root nearest the old R_ext; there are others)" : "");
    return DS_OK;
}

static int sweep_point(const study_point *pt, void *user)
{
    sheet_sweep *sw = user;
    size_t k = pt->index;
    if (k >= SHEET_SWEEP_POINTS)
        return 1;
    sw->r_ext[k] = pt->values[0];
    if (pt->status != DS_OK) {
        sw->deploy_time[k] = sw->latch_speed[k] = NAN;
        sw->pass[k] = 0;
        sw->failed++;
    } else {
        sw->deploy_time[k] = study_quantity_value(pt->result, STUDY_Q_DEPLOY_TIME);
        sw->latch_speed[k] = study_quantity_value(pt->result, STUDY_Q_LATCH_SPEED);
        sw->pass[k] = (unsigned char)pt->reqs->all_pass;
    }
    sw->n = k + 1;
    return 0;
}

typedef struct window_end {
    const double *xs;
    size_t n;
    long last;              /* the last scan point where all pass, or -1 */
} window_end;

static int last_feasible(const study_point *pt, void *user)
{
    window_end *w = user;
    if (pt->status == DS_OK && pt->reqs->all_pass)
        w->last = (long)pt->index;
    return 0;
}

ds_status sheet_sweep_update(sheet *s, diag *e)
{
    sheet_sweep *sw = &s->sweep;
    double now = design_get(&s->d, S_CIRCUIT_REXT);
    /* 0 to 4 x R_ext (at least 10 ohm); with a design window within
       10 kohm, 0 to twice its far edge (and the current design) instead */
    double hi = fmax(4.0 * now, 10.0);
    sw->n = 0;
    sw->failed = 0;
    sw->nreq = study_requirements_count(&s->d);
    if (sw->nreq > 0) {
        /* where the feasible values end: a coarse scan of 0 .. 10 kohm (40
           runs, no refinement: the view needs a range, not an edge) */
        study_search srch;
        study_search_default(&s->d, S_CIRCUIT_REXT, &srch);
        srch.scan = 40;
        double xs[40];
        for (size_t k = 0; k < srch.scan; k++)
            xs[k] = study_search_point(&srch, k);
        study_range r = { STUDY_RANGE_LIST, srch.scan, xs[0], xs[srch.scan - 1], 0.0, xs };
        study_axis ax = { S_CIRCUIT_REXT, &r };
        study_sweep_opts so = { 0.0, NULL, NULL, NULL, s->used == MODEL_FULL ? MODEL_REDUCED : s->used };
        window_end we = { xs, srch.scan, -1 };
        diag ce = { "" };
        if (study_sweep(&s->d, &ax, 1, &so, last_feasible, &we, &ce) == DS_OK && we.last >= 0 &&
            (size_t)we.last + 1 < srch.scan)
            hi = fmax(2.0 * xs[we.last + 1], 1.1 * now);
    }
    if (hi > settings_table[S_CIRCUIT_REXT].max)
        hi = settings_table[S_CIRCUIT_REXT].max;
    study_range r = { STUDY_RANGE_STEP, SHEET_SWEEP_POINTS, 0.0, hi, hi / (SHEET_SWEEP_POINTS - 1), NULL };
    study_axis ax = { S_CIRCUIT_REXT, &r };
    /* the full model is stiff: the view follows the reduced one (L -> 0) */
    sw->kind = s->used == MODEL_FULL ? MODEL_REDUCED : s->used;
    study_sweep_opts so = { 0.0, NULL, NULL, NULL, sw->kind };
    sw->from = 0.0;
    sw->to = hi;
    return study_sweep(&s->d, &ax, 1, &so, sweep_point, sw, e);
}
