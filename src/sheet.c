/* SPDX-License-Identifier: MIT */
/* sheet: the screen's state without drawing (see include/sheet.h): the
 * design as edited and its file, the rows and the cursor, edits and undo,
 * the R_ext family and the rerun, the verdict, the solve key.  The rows'
 * texts are sheet_row.c's, the nudges' steps sheet_nudge.c's, the sweep
 * view's data sheet_sweep.c's. */
#include "sheet.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "outfile.h"
#include "sheet_nudge.h"
#include "units.h"

static void append_requirement_rows(sheet *s);
static void value_number(const design *d, int celsius, settings_id id, char *buf, size_t len);

/* Whether the design file at PATH writes a temperature in Celsius: a line
 * naming a *temperature key whose quoted value's unit reads "0 unit" as
 * 273.15 K.  The screen then shows and edits temperatures in C. */
static int file_uses_celsius(const char *path)
{
    FILE *f = path && path[0] ? fopen(path, "r") : NULL;
    char line[1024];
    int found = 0;
    if (!f)
        return 0;
    while (!found && fgets(line, sizeof line, f)) {
        char *k = strstr(line, "temperature");
        char *q = k ? strchr(k, '"') : NULL;
        char *end = q ? strchr(q + 1, '"') : NULL;
        if (!end)
            continue;
        /* the unit: what follows the number */
        char *u = q + 1;
        while (u < end && (isdigit((unsigned char)*u) || strchr("+-., eE", *u)))
            u++;
        char text[96], err[256];
        double zero;
        snprintf(text, sizeof text, "0 %.*s", (int)(end - u), u);
        if (u < end && units_parse(text, DIM_TEMPERATURE, &zero, err, sizeof err) == 0 && zero > 273.0)
            found = 1;
    }
    fclose(f);
    return found;
}

void sheet_detect_units(sheet *s)
{
    s->temp_celsius = file_uses_celsius(s->path);
}

const char *sheet_unit(const sheet *s, settings_id id)
{
    const settings_info *in = &settings_table[id];
    if (in->dim == DIM_TEMPERATURE && s->temp_celsius)
        return "C";
    return in->display_unit;
}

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
    sheet_tol_append_rows(s);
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

/* Note what the file at s->path holds now (sheet_file_changed). */
static void note_disk(sheet *s)
{
    s->disk_known = s->path[0] && outfile_fingerprint(s->path, &s->disk_print) == 0;
}

int sheet_file_changed(const sheet *s)
{
    unsigned long long now;
    return s->disk_known && outfile_fingerprint(s->path, &now) == 0 && now != s->disk_print;
}

ds_status sheet_init(sheet *s, const design *d, const char *path, diag *e)
{
    memset(s, 0, sizeof *s);
    s->undo = calloc(SHEET_UNDO, sizeof *s->undo);
    s->redo = calloc(SHEET_UNDO, sizeof *s->redo);
    s->saved = calloc(1, sizeof *s->saved);
    s->sweep_d = calloc(1, sizeof *s->sweep_d);
    if (!s->undo || !s->redo || !s->saved || !s->sweep_d) {
        sheet_free(s);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    s->d = *d;
    *s->saved = *d;
    snprintf(s->path, sizeof s->path, "%s", path ? path : "");
    note_disk(s);
    sheet_detect_units(s);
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
        run_trace_free(&s->cases[k].trace);
    free(s->undo);
    free(s->redo);
    free(s->saved);
    free(s->sweep_d);
    s->undo = s->redo = NULL;
    s->saved = NULL;
    s->sweep_d = NULL;
}

static sheet_state state_of(const sheet *s)
{
    sheet_state st;
    st.d = s->d;
    memcpy(st.family, s->family, sizeof st.family);
    st.nfamily = s->nfamily;
    return st;
}

static void restore(sheet *s, const sheet_state *st)
{
    s->d = st->d;
    memcpy(s->family, st->family, sizeof s->family);
    s->nfamily = st->nfamily;
    s->gen++;
    update_modified(s);
}

/* Record the present state before a change. */
static void push_undo(sheet *s)
{
    if (s->undo_len == SHEET_UNDO) {
        memmove(s->undo, s->undo + 1, (SHEET_UNDO - 1) * sizeof *s->undo);
        s->undo_len--;
    }
    s->undo[s->undo_len++] = state_of(s);
    s->redo_len = 0;
}

void sheet_describe_change(const sheet *s, const design *before, const double *family_before,
                           size_t nfamily_before, char *buf, size_t len)
{
    int n = 0, first = -1;
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *in = &settings_table[i];
        int differs = (in->type == SET_TEXT || in->type == SET_CHOICE)
                          ? strcmp(before->text[i], s->d.text[i]) != 0
                          : memcmp(&before->num[i], &s->d.num[i], sizeof(double)) != 0;
        if (differs && n++ == 0)
            first = i;
    }
    int fam = nfamily_before != s->nfamily || memcmp(family_before, s->family, s->nfamily * sizeof(double)) != 0;
    buf[0] = '\0';
    if (first >= 0) {
        const settings_info *in = &settings_table[first];
        char a[96], b[96];
        if (in->type == SET_REAL) {
            value_number(before, s->temp_celsius, (settings_id)first, a, sizeof a);
            value_number(&s->d, s->temp_celsius, (settings_id)first, b, sizeof b);
        } else {
            design_format_value(before, (settings_id)first, a, sizeof a);
            design_format_value(&s->d, (settings_id)first, b, sizeof b);
        }
        const char *u = in->type == SET_REAL ? sheet_unit(s, (settings_id)first) : "";
        snprintf(buf, len, "%s.%s %s -> %s%s%s", in->group, in->name, a[0] ? a : "-", b[0] ? b : "-",
                 u[0] ? " " : "", u);
        if (n > 1) {
            size_t l = strlen(buf);
            snprintf(buf + l, len - l, " and %d more value%s", n - 1, n - 1 == 1 ? "" : "s");
        }
    }
    if (fam) {
        size_t l = strlen(buf);
        snprintf(buf + l, len - l, "%sthe R_ext family", l ? "; " : "");
    }
    if (!buf[0])
        snprintf(buf, len, "nothing visible");
}

int sheet_undo(sheet *s)
{
    if (s->undo_len == 0)
        return 0;
    s->redo[s->redo_len++] = state_of(s);
    restore(s, &s->undo[--s->undo_len]);
    return 1;
}

int sheet_redo(sheet *s)
{
    if (s->redo_len == 0)
        return 0;
    s->undo[s->undo_len++] = state_of(s);
    restore(s, &s->redo[--s->redo_len]);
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
    s->gen++;
    update_modified(s);
    return DS_OK;
}

ds_status sheet_replace(sheet *s, const design *d, diag *e)
{
    return commit(s, d, e);
}

ds_status sheet_reload(sheet *s, const design *d, diag *e)
{
    ds_status st = design_validate(d, e);
    if (st != DS_OK)
        return st;
    push_undo(s); /* even when the values are the same: cases may differ */
    s->d = *d;
    *s->saved = *d;
    s->gen++;
    s->modified = 0;
    note_disk(s);
    sheet_detect_units(s);
    return DS_OK;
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
    s->gen++;
    note_disk(s);
    sheet_detect_units(s);
    return DS_OK;
}

void sheet_mark_saved(sheet *s, const char *path)
{
    *s->saved = s->d;
    snprintf(s->path, sizeof s->path, "%s", path);
    s->modified = 0;
    note_disk(s);
}

settings_id sheet_current(const sheet *s)
{
    return (settings_id)s->rows[s->cursor].id;
}

int sheet_on_setting(const sheet *s)
{
    return s->rows[s->cursor].kind == ROW_SETTING;
}

void sheet_move(sheet *s, int delta)
{
    int step = delta > 0 ? 1 : -1;
    size_t c = s->cursor;
    for (int moved = 0; moved != delta;) {
        long next = (long)c + step;
        while (next >= 0 && next < (long)s->nrows && s->rows[next].kind == ROW_GROUP)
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
        design_clear(&next, id);
        return commit(s, &next, e);
    }
    char with_unit[320];
    /* on the sheet a number without a unit is in the unit the row shows */
    if (in->type == SET_REAL && sheet_unit(s, id)[0] && bare_number(text)) {
        snprintf(with_unit, sizeof with_unit, "%.200s %s", text, sheet_unit(s, id));
        text = with_unit;
    }
    ds_status st = design_set_text(&next, id, text, "the sheet", e);
    if (st != DS_OK)
        return st;
    return commit(s, &next, e);
}

ds_status sheet_nudge(sheet *s, settings_id id, int steps, diag *e)
{
    char text[96], why[256], key[96];
    int typed;
    double num = 0.0, v;
    ds_status st = sheet_nudge_value(&s->d, s->temp_celsius, id, steps, &num, text, sizeof text, &typed, e);
    if (st != DS_OK)
        return st;
    if (typed)
        return sheet_edit(s, id, text, e);
    /* a number, set as one: checked against the key's range as a file's
     * bare number is, no text formatted and parsed back */
    if (design_value_from_number(id, num, &v, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "the sheet: %s: %s", design_key_name(id, key), why);
    design next = s->d;
    design_assign(&next, id, v, "", "the sheet");
    return commit(s, &next, e);
}

/* A token of a family list that is a unit, not a number: "ohm", "kohm". */
static int is_unit_word(const char *t)
{
    return !(isdigit((unsigned char)t[0]) || ((t[0] == '-' || t[0] == '+' || t[0] == '.') &&
                                               (isdigit((unsigned char)t[1]) || t[1] == '.')));
}

ds_status sheet_set_family(sheet *s, const char *list, diag *e)
{
    double v[SHEET_MAX_FAMILY];
    size_t n = 0;
    char buf[512], items[SHEET_MAX_FAMILY + 1][128];
    size_t nitems = 0;
    snprintf(buf, sizeof buf, "%s", list);
    /* split at commas and blanks; a unit word joins the number before it */
    char *save = NULL;
    for (char *tok = strtok_r(buf, ", \t", &save); tok; tok = strtok_r(NULL, ", \t", &save)) {
        if (is_unit_word(tok) && nitems > 0) {
            size_t l = strlen(items[nitems - 1]);
            snprintf(items[nitems - 1] + l, sizeof items[0] - l, " %.60s", tok);
            continue;
        }
        if (nitems == SHEET_MAX_FAMILY + 1)
            return diag_fail(e, DS_ERR_INPUT, "family: at most %d values", SHEET_MAX_FAMILY);
        snprintf(items[nitems++], sizeof items[0], "%.100s", tok);
    }
    if (nitems == 1 && strchr(items[0], ':')) {
        /* a range, as --rext takes it: "0:50:10", "1:1000*6" (with a unit) */
        study_range r;
        char err[256];
        if (study_range_parse(items[0], DIM_RESISTANCE, &r, err, sizeof err) != 0)
            return diag_fail(e, DS_ERR_INPUT, "family: \"%s\": %s", items[0], err);
        if (r.n > SHEET_MAX_FAMILY) {
            study_range_free(&r);
            return diag_fail(e, DS_ERR_INPUT, "family: \"%s\" gives %zu values; the family holds at most %d "
                             "(a coarser step, or from:to*%d)", items[0], r.n, SHEET_MAX_FAMILY, SHEET_MAX_FAMILY);
        }
        nitems = 0;
        for (size_t k = 0; k < r.n; k++)
            units_format_roundtrip(study_range_value(&r, k), items[nitems++], sizeof items[0]);
        study_range_free(&r);
    }
    for (size_t i = 0; i < nitems; i++) {
        char err[256];
        const char *tok = items[i];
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
    if (n == s->nfamily && memcmp(v, s->family, n * sizeof *v) == 0)
        return DS_OK;
    push_undo(s);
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

static void mark_setting(sheet *s, settings_id id)
{
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == ROW_SETTING && s->rows[r].id == (int)id)
            s->warned[r] = 1;
}

static void mark_result(sheet *s, sheet_row_kind kind, int id)
{
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == kind && s->rows[r].id == id)
            s->warned[r] = 1;
}

/* After the runs: the current run's warnings (as batch mode prints them)
 * after the design's, and the rows they are about. */
static ds_status rerun_finish(sheet *s, diag *e)
{
    (void)e;
    s->warnings.n = s->n_design_warnings;
    if (s->ncases > 0 && s->cases[0].status == DS_OK)
        diag_warn_append(&s->warnings, &s->cases[0].warnings, NULL);
    s->family_warnings.n = s->family_warnings.dropped = 0;
    if (s->family_cases) {
        s->family_warnings = s->case_design_warnings;
        for (size_t k = 1; k < s->ncases; k++) {
            char ctx[sizeof s->case_label[k] + 8];
            snprintf(ctx, sizeof ctx, "case %s", s->case_label[k]);
            if (s->cases[k].status == DS_OK)
                for (size_t j = 0; j < s->cases[k].warnings.n; j++)
                    diag_warn_copy(&s->family_warnings, &s->cases[k].warnings, j, ctx);
        }
    } else {
        for (size_t k = 1; k < s->ncases; k++)
            if (s->cases[k].status == DS_OK)
                diag_warn_append(&s->family_warnings, &s->cases[k].warnings, NULL);
        /* each R_ext's requirements, for the table (r), as run_family judged them */
        for (size_t k = 0; k < s->ncases; k++) {
            s->case_reqs[k].n = 0;
            if (s->cases[k].status == DS_OK)
                s->case_reqs[k] = s->cases[k].run.reqs;
        }
    }
    memset(s->warned, 0, sizeof s->warned);
    for (size_t k = 0; k < s->warnings.n; k++) {
        /* the settings each warning concerns; a run's: its result rows */
        diag_warning_code code = s->warnings.code[k];
        for (size_t j = 0; j < s->warnings.nkeys[k]; j++)
            mark_setting(s, (settings_id)s->warnings.keys[k][j]);
        if (code == DIAG_W_RUN_ENERGY) {
            mark_result(s, ROW_RESULT, RES_EEXT);
            mark_result(s, ROW_RESULT, RES_ESPRING);
        } else if (code >= DIAG_W_RUN_FIRST && code <= DIAG_W_RUN_LAST) {
            mark_result(s, ROW_RESULT, RES_OUTCOME);
        }
    }
    return DS_OK;
}

ds_status sheet_rerun_prepare(sheet *s, sheet_runs *r, diag *e)
{
    /* stale after a change: its verdict goes */
    sheet_tol_heading(sheet_tol_shown(s), s->tol_heading, sizeof s->tol_heading);
    model_params p;
    double r_ext = design_get(&s->d, S_CIRCUIT_REXT);
    ds_status st = model_params_from_design(&s->d, r_ext, MODEL_AUTO, &p, e);
    if (st != DS_OK)
        return st;
    model_derive(&p, &s->derived);
    s->params = p;
    s->used = p.used;
    s->warnings.n = 0;
    s->warnings.dropped = 0;
    run_design_notes(&s->d, &s->warnings, NULL);
    s->n_design_warnings = s->warnings.n;
    r->d = s->d;
    r->base = p;
    r->dt = s->dt;
    r->family_cases = s->family_cases;
    r->notes = s->warnings;
    r->case_design_warnings.n = r->case_design_warnings.dropped = 0;
    if (s->family_cases) {
        /* the named cases overlaid instead of the R_ext family */
        r->ncases = 1 + (s->d.ncases < SHEET_MAX_FAMILY ? s->d.ncases : SHEET_MAX_FAMILY);
        for (size_t k = 0; k < r->ncases; k++) {
            snprintf(r->case_label[k], sizeof r->case_label[k], "%s", tol_case_name(&s->d, k));
            r->cases[k].r_ext = r_ext;
            r->case_slot[k] = (int)k - 1;
        }
    } else {
        r->cases[0].r_ext = r_ext;
        r->case_slot[0] = -1;
        r->case_label[0][0] = '\0';
        r->ncases = 1;
        for (size_t k = 0; k < s->nfamily; k++)
            if (s->family[k] != r_ext) { /* the current design is drawn already */
                r->case_slot[r->ncases] = (int)k;
                r->case_label[r->ncases][0] = '\0';
                r->cases[r->ncases++].r_ext = s->family[k];
            }
    }
    s->runs_pending = 1;
    return DS_OK;
}

/* The named cases' runs (R->family_cases), each on its own design. */
static ds_status runs_of_cases(sheet_runs *r, diag *e)
{
    design *dc = malloc(sizeof *dc);
    ds_status st = DS_OK;
    if (!dc)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    size_t k = 0;
    for (; k < r->ncases && st == DS_OK; k++) {
        if ((st = tol_case_design(&r->d, k, dc, e)) != DS_OK)
            break;
        if ((st = run_family(dc, NULL, &r->cases[k], 1, r->dt, e)) != DS_OK)
            break;
        r->case_reqs[k].n = 0;
        if (r->cases[k].status == DS_OK) /* judged by its own design's limits */
            r->case_reqs[k] = r->cases[k].run.reqs;
        if (k == 0)
            continue;
        /* the case's own design warnings (a cold harness, a margin below 0
           in one case only), after its name, as --cases gives them */
        diag_warnings cw = { 0 };
        char ctx[sizeof r->case_label[k] + 8];
        snprintf(ctx, sizeof ctx, "case %s", r->case_label[k]);
        run_design_notes(dc, &cw, NULL);
        for (size_t j = 0; j < cw.n; j++) {
            int nominal = 0;
            for (size_t i = 0; i < r->notes.n && !nominal; i++)
                nominal = strcmp(r->notes.msg[i], cw.msg[j]) == 0;
            if (!nominal)
                diag_warn_copy(&r->case_design_warnings, &cw, j, ctx);
        }
    }
    for (k++; st == DS_ERR_INTERRUPTED && k < r->ncases; k++) {
        r->cases[k].status = st; /* stopped before it: not run */
        r->cases[k].trace.n = 0;
        snprintf(r->cases[k].error, sizeof r->cases[k].error, "not run: %.240s", e->msg);
    }
    free(dc);
    return st;
}

ds_status sheet_runs_compute(sheet_runs *r, diag *e)
{
    if (r->family_cases)
        return runs_of_cases(r, e);
    ds_status st = run_family(&r->d, &r->base, r->cases, r->ncases, r->dt, e);
    if (st != DS_OK)
        return st;
    /* sample finely enough for the plot's resolution next time: about
     * 2000 samples over the longest run */
    double t_max = 0;
    for (size_t k = 0; k < r->ncases; k++)
        if (r->cases[k].status == DS_OK && r->cases[k].run.model.final_time > t_max)
            t_max = r->cases[k].run.model.final_time;
    double want = t_max > 0 ? t_max / 2000.0 : 0.01;
    if (want < 1e-4) want = 1e-4;
    if (want < r->dt * 0.5 || want > r->dt * 2) {
        r->dt = want;
        st = run_family(&r->d, &r->base, r->cases, r->ncases, r->dt, e);
    }
    return st;
}

ds_status sheet_rerun_adopt(sheet *s, sheet_runs *r, diag *e)
{
    /* the cases swap, each keeping its trace's buffers */
    for (size_t k = 0; k < 1 + SHEET_MAX_FAMILY; k++) {
        run_case c = s->cases[k];
        s->cases[k] = r->cases[k];
        r->cases[k] = c;
    }
    s->ncases = r->ncases;
    memcpy(s->case_slot, r->case_slot, sizeof s->case_slot);
    memcpy(s->case_label, r->case_label, sizeof s->case_label);
    s->case_design_warnings = r->case_design_warnings;
    if (r->family_cases)
        memcpy(s->case_reqs, r->case_reqs, sizeof s->case_reqs);
    s->dt = r->dt;
    s->runs_pending = 0;
    ds_status st = rerun_finish(s, e);
    return st == DS_OK ? sheet_after_rerun(s, e) : st;
}

void sheet_runs_free(sheet_runs *r)
{
    for (size_t k = 0; k < 1 + SHEET_MAX_FAMILY; k++)
        run_trace_free(&r->cases[k].trace);
}

ds_status sheet_rerun(sheet *s, diag *e)
{
    sheet_runs *r = calloc(1, sizeof *r);
    if (!r)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    ds_status st = sheet_rerun_prepare(s, r, e);
    if (st == DS_OK)
        st = sheet_runs_compute(r, e);
    if (st == DS_OK)
        st = sheet_rerun_adopt(s, r, e);
    sheet_runs_free(r);
    free(r);
    return st;
}


void sheet_format_number(double v, int width, char *buf, size_t len)
{
    if (!buf || !len)
        return;
    if (!isfinite(v)) {
        snprintf(buf, len, "-");
        return;
    }
    for (int digits = SHEET_DIGITS; digits >= 1; digits--) {
        snprintf(buf, len, "%.*g", digits, v + 0.0);
        units_compact_exponent(buf);
        if (width <= 0 || (int)strlen(buf) <= width)
            return;
    }
}

void sheet_outcome_text(const model_result *r, const char *deg, char *buf, size_t len)
{
    /* the outcome's word and where it ended, as model_outcome_short says
     * it, but in the screen's number format and degree text */
    const char *w = model_outcome_name(r->outcome);
    char a[32];
    if (!deg)
        deg = "deg";
    switch (r->outcome) {
    case OUTCOME_RESTS:
    case OUTCOME_TURNED_BACK_RESTS:
        sheet_format_number(r->rest_angle / UNITS_DEG, 0, a, sizeof a);
        snprintf(buf, len, "%s at %s %s", w, a, deg);
        break;
    case OUTCOME_TURNED_BACK_OSCILLATES:
        sheet_format_number(r->max_angle / UNITS_DEG, 0, a, sizeof a);
        snprintf(buf, len, "%s (max %s %s)", w, a, deg);
        break;
    case OUTCOME_TIMEOUT:
        sheet_format_number(r->final_angle / UNITS_DEG, 0, a, sizeof a);
        snprintf(buf, len, "%s at %s %s", w, a, deg);
        break;
    default:
        model_outcome_short(r, buf, len);
        break;
    }
}

/* SI value X of setting ID in the unit the sheet shows it in. */
static double display_value(int celsius, settings_id id, double x)
{
    if (settings_table[id].dim == DIM_TEMPERATURE && celsius)
        return x - UNITS_CELSIUS_ZERO;
    return x / settings_display_factor(id);
}

double sheet_display_value(const sheet *s, settings_id id, double x)
{
    return display_value(s->temp_celsius, id, x);
}

static void value_number(const design *d, int celsius, settings_id id, char *buf, size_t len)
{
    /* the shortest text that, typed with its unit, gives the value */
    double x = design_get(d, id), back;
    double v = display_value(celsius, id, x);
    const char *unit = settings_table[id].dim == DIM_TEMPERATURE && celsius ? "C" : settings_table[id].display_unit;
    char t[96], err[256];
    buf[0] = '\0';
    if (!isfinite(x))
        return;
    int p0 = fabs(v) >= 1 && fabs(v) < 1e17 ? (int)floor(log10(fabs(v))) + 1 : 1; /* no "1.8e+02" */
    for (int p = p0; p <= 17; p++) {
        snprintf(buf, len, "%.*g", p, v);
        snprintf(t, sizeof t, "%s %s", buf, unit);
        if (units_parse(t, settings_table[id].dim, &back, err, sizeof err) == 0 && back == x)
            break;
    }
    units_compact_exponent(buf);
}

int sheet_underdamped(const sheet *s, double *period, double *decay_time)
{
    const model_derived *d = &s->derived;
    double k = design_get(&s->d, S_SPRING_K);
    if (!(d->zeta < 1.0) || !(d->J_tot > 0) || !(k > 0))
        return 0;
    double wn = sqrt(k / d->J_tot);
    double wd = wn * sqrt(1.0 - d->zeta * d->zeta);
    if (period)
        *period = 2.0 * UNITS_PI / wd;
    if (decay_time) /* the envelope exp(-t / tau), tau = 2 J / c */
        *decay_time = d->c_tot > 0 ? 2.0 * d->J_tot / d->c_tot : INFINITY;
    return 1;
}

void sheet_value_number(const sheet *s, settings_id id, char *buf, size_t len)
{
    value_number(&s->d, s->temp_celsius, id, buf, len);
}

void sheet_value_text(const sheet *s, settings_id id, char *num, size_t nlen, char *unit, size_t ulen)
{
    const settings_info *in = &settings_table[id];
    double x = design_get(&s->d, id);
    snprintf(unit, ulen, "%s", sheet_unit(s, id));
    num[0] = '\0';
    if (!isfinite(x))
        return;
    if (units_clean_number(x, in->dim, sheet_unit(s, id), 0, unit, ulen, num, nlen) != 0)
        sheet_value_number(s, id, num, nlen);
}

double sheet_time_axis_end(const sheet *s, size_t ncases)
{
    double t_end = 0.0;
    if (ncases > s->ncases)
        ncases = s->ncases;
    for (size_t k = 0; k < ncases; k++) {
        const run_case *c = &s->cases[k];
        const run_trace *tr = &c->trace;
        if (c->status != DS_OK || tr->n == 0)
            continue;
        double t = c->run.model.final_time;
        if (!c->run.model.deployed) {
            /* at rest from the last sample that still moves */
            double still = 1e-3 * fmax(c->run.model.peak_speed, 1e-12);
            size_t i = tr->n - 1;
            while (i > 0 && fabs(tr->omega[i]) <= still)
                i--;
            t = tr->t[i + 1 < tr->n ? i + 1 : i];
        }
        if (t > t_end)
            t_end = t;
    }
    return t_end > 0 ? t_end * 1.05 : 1.0;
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

const run_req *sheet_requirement(const sheet *s, const sheet_row *row)
{
    if (row->kind != ROW_REQUIREMENT || s->ncases == 0 || s->cases[0].status != DS_OK)
        return NULL;
    for (size_t k = 0; k < s->reqs.n; k++)
        if ((int)s->reqs.r[k].key == row->id)
            return &s->reqs.r[k];
    return NULL;
}

int sheet_verdict_study(const sheet *s, char *buf, size_t len)
{
    const sheet_tol *t = sheet_tol_shown(s);
    int fails = 0, judged = 0;
    if (buf && len)
        buf[0] = '\0';
    if (!t->valid)
        return 0;
    tol_worst_verdict(NULL, &t->worst, &fails, &judged, NULL, 0);
    if (fails > 0) {
        if (buf)
            snprintf(buf, len, "%d of %d worst cases FAIL", fails, judged);
        return 1;
    }
    /* the Monte Carlo's rows marked failing (its deployed or yield row) */
    if (sheet_tol_row_verdict(t, SHEET_TOL_ROW_MC_DEPLOYED) == VERDICT_FAIL ||
        sheet_tol_row_verdict(t, SHEET_TOL_ROW_MC_YIELD) == VERDICT_FAIL) {
        if (buf)
            snprintf(buf, len, "Monte Carlo: %s below 100 %%",
                     sheet_tol_row_verdict(t, SHEET_TOL_ROW_MC_DEPLOYED) == VERDICT_FAIL ? "deployed" : "yield");
        return 1;
    }
    return 0;
}

enum sheet_verdict sheet_verdict(const sheet *s)
{
    if (s->runs_pending || (s->ncases > 0 && s->cases[0].status == DS_ERR_INTERRUPTED))
        return VERDICT_NONE; /* the results shown are of the design before, or none (stopped) */
    if (s->ncases == 0 || s->cases[0].status != DS_OK || !s->cases[0].run.model.deployed)
        return VERDICT_FAIL;
    if (sheet_verdict_study(s, NULL, 0))
        return VERDICT_FAIL; /* a shown study that fails: never a pass */
    if (s->reqs.n == 0)
        return VERDICT_NONE;
    return s->reqs.all_pass ? VERDICT_PASS : VERDICT_FAIL;
}

static ds_status sheet_after_rerun(sheet *s, diag *e)
{
    if (s->ncases > 0 && s->cases[0].status == DS_OK)
        s->reqs = s->cases[0].run.reqs; /* as run_family judged it */
    else
        s->reqs.n = 0;
    /* the screen computes the sweep on its worker thread instead */
    return s->sweep.enabled && !s->sweep.by_caller ? sheet_sweep_update(s, e) : DS_OK;
}

ds_status sheet_set_value(sheet *s, settings_id id, double si, diag *e)
{
    design next = s->d;
    ds_status st = design_set_value(&next, id, si, "the sheet", e);
    if (st != DS_OK)
        return st;
    return commit(s, &next, e);
}

ds_status sheet_solve_on(const design *d, model_kind used, const char *target, double *x, char *msg,
                         size_t len, diag *e)
{
    study_target t;
    study_search srch;
    char err[1024];
    if (study_target_parse(target, &t, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s", err);
    study_solution *sol = malloc(sizeof *sol);
    if (!sol)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    study_search_default(d, S_CIRCUIT_REXT, &srch);
    /* the full model is stiff: 200 runs of it on DP45 would take seconds,
       so with simulation.solver = dp45 the search runs the reduced model
       (L -> 0) and says so; on exact (auto) or rodas4 a full-model run costs
       microseconds and the search uses it */
    model_solver sv = (model_solver)design_choice(d, S_SIM_SOLVER);
    int reduced = used == MODEL_FULL && sv == SOLVER_DP45;
    const design *dd = d;
    design *copy = NULL;
    if (reduced) {
        copy = malloc(sizeof *copy);
        if (!copy) {
            free(sol);
            return diag_fail(e, DS_ERR_NOMEM, "out of memory");
        }
        *copy = *d;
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
    double now = design_get(d, S_CIRCUIT_REXT);
    size_t best = 0;
    for (size_t k = 1; k < sol->nroots; k++)
        if (fabs(sol->x[k] - now) < fabs(sol->x[best] - now))
            best = k;
    double f;
    const char *u = run_quantity_unit(t.q, &f);
    size_t nroots = sol->nroots;
    *x = sol->x[best];
    free(sol);
    snprintf(msg, len, "R_ext %.6g ohm gives %s = %.6g %s%s%s", *x, run_quantity_name(t.q), t.value / f, u,
             reduced ? " in the reduced model" : "",
             nroots > 1 ? " (the root nearest the old R_ext; there are others)" : "");
    return DS_OK;
}

ds_status sheet_solve(sheet *s, const char *target, char *msg, size_t len, diag *e)
{
    double x;
    ds_status st = sheet_solve_on(&s->d, s->used, target, &x, msg, len, e);
    if (st != DS_OK)
        return st;
    return sheet_set_value(s, S_CIRCUIT_REXT, x, e);
}

int sheet_sweep_fresh(const sheet *s)
{
    return sheet_sweep_reusable(&s->sweep, s->sweep_d, &s->d, s->used);
}

int sheet_sweep_current(const sheet *s)
{
    const sheet_sweep *sw = &s->sweep;
    return (sw->cached || sw->stopped) && s->sweep_d && sheet_sweep_same_but_rext(s->sweep_d, &s->d);
}

ds_status sheet_sweep_update(sheet *s, diag *e)
{
    return sheet_sweep_compute(&s->sweep, s->sweep_d, &s->d, s->used, NULL, NULL, e);
}

/* ---- the named cases and the W table's rows ---------------------------- */

void sheet_tol_append_rows(sheet *s)
{
    if (s->nrows + 1 + SHEET_TOL_ROW_COUNT + TOL_GOALS > SHEET_MAX_ROWS)
        return;
    sheet_tol_heading(sheet_tol_shown(s), s->tol_heading, sizeof s->tol_heading);
    s->rows[s->nrows++] = (sheet_row){ ROW_GROUP, 0, s->tol_heading };
    for (int i = 0; i < SHEET_TOL_ROW_COUNT; i++) {
        s->rows[s->nrows++] = (sheet_row){ ROW_TOLERANCE, i, NULL };
        for (int g = TOL_MAX_PEAK_CURRENT + 1; i == SHEET_TOL_ROW_CURRENT && g < TOL_GOALS; g++)
            s->rows[s->nrows++] = (sheet_row){ ROW_TOLERANCE, SHEET_TOL_ROW_GOAL(g), NULL };
    }
}

int sheet_tol_current(const sheet *s)
{
    return s->tol.valid && s->tol.gen == s->gen;
}

const sheet_tol *sheet_tol_shown(const sheet *s)
{
    static const sheet_tol none; /* valid = 0: every row "-" */
    return sheet_tol_current(s) ? &s->tol : &none;
}

void sheet_tol_adopt(sheet *s, const sheet_tol *t, unsigned long gen)
{
    if (t != &s->tol)
        s->tol = *t;
    s->tol.gen = gen;
    sheet_tol_heading(sheet_tol_shown(s), s->tol_heading, sizeof s->tol_heading);
}
