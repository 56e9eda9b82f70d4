/* SPDX-License-Identifier: MIT */
/* design_cases: a design's cases and tolerances as files and --set give
 * them (see include/design_cases.h): a case's name, its overrides kept in
 * key order, a tolerance band parsed and kept in key order, the cases =
 * and tolerances = groups read, and the one reading of a key's value from
 * a libconfig setting.  No state: reentrant. */
#include "design_cases.h"

#include <ctype.h>
#include <libconfig.h>
#include <stdio.h>
#include <string.h>

#include "units.h"

#define WHY_MAX 512

static const settings_info *info(settings_id id)
{
    return &settings_table[id];
}

int design_cases_value(settings_id id, const config_setting_t *s, double *num, char txt[DESIGN_TEXT_MAX],
                       char *why, size_t len)
{
    int rc;
    switch (config_setting_type(s)) {
    case CONFIG_TYPE_INT:
        rc = design_value_from_number(id, (double)config_setting_get_int(s), num, why, len);
        break;
    case CONFIG_TYPE_INT64:
        rc = design_value_from_number(id, (double)config_setting_get_int64(s), num, why, len);
        break;
    case CONFIG_TYPE_FLOAT:
        rc = design_value_from_number(id, config_setting_get_float(s), num, why, len);
        break;
    case CONFIG_TYPE_STRING:
        rc = design_value_from_text(id, config_setting_get_string(s), num, txt, why, len);
        break;
    case CONFIG_TYPE_BOOL:
        snprintf(why, len, "expected %s, not true/false",
                 info(id)->type == SET_TEXT ? "a quoted text" : "a number or a quoted value with its unit");
        rc = -1;
        break;
    default:
        snprintf(why, len, "expected a single value, not a group or list");
        rc = -1;
        break;
    }
    return rc;
}

/* Member I of the libconfig group or list G, with its *NAME and *LINE. */
static const config_setting_t *member(const config_setting_t *g, int i, const char **name, unsigned *line)
{
    const config_setting_t *m = config_setting_get_elem(g, (unsigned)i);
    *name = config_setting_name(m);
    *line = config_setting_source_line(m);
    return m;
}

/* A case's name: letters, digits, '_' and '-', starting with a letter (as
 * libconfig names are), shorter than DESIGN_NAME_MAX; not "nominal". */
static int valid_case_name(const char *n, char *why, size_t len)
{
    size_t l = strlen(n);
    if (l == 0 || l >= DESIGN_NAME_MAX) {
        snprintf(why, len, "a case's name has 1 to %d characters", DESIGN_NAME_MAX - 1);
        return -1;
    }
    if (!isalpha((unsigned char)n[0])) {
        snprintf(why, len, "a case's name starts with a letter");
        return -1;
    }
    for (const char *p = n; *p; p++)
        if (!isalnum((unsigned char)*p) && *p != '_' && *p != '-') {
            snprintf(why, len, "a case's name holds only letters, digits, '_' and '-'");
            return -1;
        }
    if (strcmp(n, "nominal") == 0) {
        snprintf(why, len, "\"nominal\" names the design without a case");
        return -1;
    }
    return 0;
}

/* The case CNAME, added (empty) when new; NULL + WHY when full. */
static design_case *case_add(design *d, const char *cname, char *why, size_t len)
{
    design_case *c = (design_case *)design_find_case(d, cname);
    if (!c) {
        if (d->ncases >= DESIGN_CASES_MAX) {
            snprintf(why, len, "at most %d cases", DESIGN_CASES_MAX);
            return NULL;
        }
        c = &d->cases[d->ncases++];
        memset(c, 0, sizeof *c);
        snprintf(c->name, sizeof c->name, "%s", cname);
    }
    return c;
}

/* Set override ID = V in case CNAME (created if new); overrides are kept in
 * key order, so that a written design loads back identically. */
static int case_set(design *d, const char *cname, settings_id id, double v, const char *origin,
                    char *why, size_t len)
{
    design_case *c = case_add(d, cname, why, len);
    if (!c)
        return -1;
    size_t k = 0;
    while (k < c->n && c->o[k].key < id)
        k++;
    if (k == c->n || c->o[k].key != id) {
        if (c->n >= DESIGN_CASE_KEYS_MAX) {
            snprintf(why, len, "at most %d keys in one case", DESIGN_CASE_KEYS_MAX);
            return -1;
        }
        memmove(&c->o[k + 1], &c->o[k], (c->n - k) * sizeof c->o[0]);
        c->n++;
    }
    c->o[k].key = id;
    c->o[k].value = v + 0.0;
    snprintf(c->o[k].origin, sizeof c->o[k].origin, "%s", origin);
    return 0;
}

/* Set (or, with amount 0, remove) the tolerance of T->key; key order. */
static int tol_set(design *d, const design_tolerance *t, char *why, size_t len)
{
    size_t k = 0;
    while (k < d->ntol && d->tol[k].key < t->key)
        k++;
    int found = k < d->ntol && d->tol[k].key == t->key;
    if (t->amount == 0.0) {
        if (found) {
            memmove(&d->tol[k], &d->tol[k + 1], (d->ntol - k - 1) * sizeof d->tol[0]);
            d->ntol--;
        }
        return 0;
    }
    if (!found) {
        if (d->ntol >= DESIGN_TOL_MAX) {
            snprintf(why, len, "at most %d toleranced keys", DESIGN_TOL_MAX);
            return -1;
        }
        memmove(&d->tol[k + 1], &d->tol[k], (d->ntol - k) * sizeof d->tol[0]);
        d->ntol++;
    }
    d->tol[k] = *t;
    return 0;
}

int design_cases_tolerance_parse(settings_id id, const char *text, design_tolerance *t, char *why, size_t len)
{
    char buf[128], err[256];
    if ((int)id < 0 || id >= S_COUNT || info(id)->type != SET_REAL) {
        snprintf(why, len, "only a numeric key has a tolerance");
        return -1;
    }
    if (strlen(text) >= sizeof buf) {
        snprintf(why, len, "too long a tolerance");
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", text);
    char *p = buf;
    size_t n = strlen(p);
    while (n > 0 && isspace((unsigned char)p[n - 1]))
        p[--n] = '\0';
    memset(t, 0, sizeof *t);
    t->key = id;
    t->dist = DESIGN_DIST_UNIFORM;
    static const struct { const char *w; design_dist d; } words[] = {
        { "normal", DESIGN_DIST_NORMAL }, { "gaussian", DESIGN_DIST_NORMAL }, { "uniform", DESIGN_DIST_UNIFORM },
    };
    for (size_t k = 0; k < sizeof words / sizeof words[0]; k++) {
        size_t wl = strlen(words[k].w);
        if (n > wl && strcmp(p + n - wl, words[k].w) == 0 && !isalpha((unsigned char)p[n - wl - 1])) {
            t->dist = words[k].d;
            n -= wl;
            p[n] = '\0';
            while (n > 0 && isspace((unsigned char)p[n - 1]))
                p[--n] = '\0';
            break;
        }
    }
    while (isspace((unsigned char)*p))
        p++;
    if (strncmp(p, "\xC2\xB1", 2) == 0)          /* U+00B1 plus-minus sign */
        p += 2;
    else if (strncmp(p, "+/-", 3) == 0)
        p += 3;
    else if (strncmp(p, "+-", 2) == 0)
        p += 2;
    n = strlen(p);
    double v;
    if (n > 0 && p[n - 1] == '%') {
        p[n - 1] = '\0';
        if (units_parse(p, DIM_NONE, &v, err, sizeof err) != 0) {
            snprintf(why, len, "%s (expected a band such as \"10 %%\" or \"0.05\", and optionally normal)", err);
            return -1;
        }
        if (!(v >= 0.0 && v < 100.0)) {
            snprintf(why, len, "%.6g %% is not a band in [0, 100) %%", v);
            return -1;
        }
        t->relative = 1;
    } else {
        if (units_parse_delta(p, info(id)->dim, &v, err, sizeof err) != 0) {
            snprintf(why, len, "%s (expected a band such as \"10 %%\" or one in the key's unit, and "
                     "optionally normal)", err);
            return -1;
        }
        if (!(v >= 0.0)) {
            snprintf(why, len, "a band is not negative (it is symmetric: +- the value)");
            return -1;
        }
    }
    t->amount = v + 0.0;
    return 0;
}

/* An unknown GROUP.KNAME inside a case or the tolerances, as a message. */
static void unknown_key_why(const char *gname, const char *kname, char *why, size_t len)
{
    char buf[96];
    const char *sug = design_cases_key_elsewhere(gname, kname, buf);
    if (!sug)
        sug = settings_suggest(gname, kname);
    if (sug)
        snprintf(why, len, "unknown key (did you mean %s?)", sug);
    else
        snprintf(why, len, "unknown key");
}

ds_status design_cases_read(design *d, const config_setting_t *g, const char *name, diag *e)
{
    char why[WHY_MAX], origin[DESIGN_WHERE_MAX], txt[DESIGN_TEXT_MAX];
    if (!config_setting_is_group(g))
        return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases: expected a group of cases, e.g. cases = { cold = { "
                         "environment = { temperature = \"-40 C\"; }; }; };", name, config_setting_source_line(g));
    for (int i = 0; i < config_setting_length(g); i++) {
        const char *cname;
        unsigned cl;
        const config_setting_t *c = member(g, i, &cname, &cl);
        if (valid_case_name(cname, why, sizeof why) != 0)
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s: %s", name, cl, cname, why);
        if (!config_setting_is_group(c))
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s: a case is a group of the design's groups, "
                             "e.g. %s = { environment = { temperature = \"-40 C\"; }; };", name, cl, cname, cname);
        if (!case_add(d, cname, why, sizeof why))
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s: %s", name, cl, cname, why);
        for (int j = 0; j < config_setting_length(c); j++) {
            const char *gname;
            unsigned gl;
            const config_setting_t *gr = member(c, j, &gname, &gl);
            if (!config_setting_is_group(gr))
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s.%s: expected a group such as "
                                 "gearbox = { efficiency = \"50 %%\"; };", name, gl, cname, gname);
            if (!design_cases_known_group(gname))
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s.%s: unknown group", name, gl, cname, gname);
            for (int k = 0; k < config_setting_length(gr); k++) {
                const char *kname;
                unsigned kl;
                const config_setting_t *s = member(gr, k, &kname, &kl);
                int id = settings_find(gname, kname);
                double num = 0.0;
                if (id == SETTINGS_NONE) {
                    unknown_key_why(gname, kname, why, sizeof why);
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s.%s.%s: %s", name, kl, cname, gname, kname, why);
                }
                if (info((settings_id)id)->type != SET_REAL && info((settings_id)id)->type != SET_COUNT)
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s.%s.%s: a case overrides numeric keys only",
                                     name, kl, cname, gname, kname);
                if (design_cases_value((settings_id)id, s, &num, txt, why, sizeof why) != 0)
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s.%s.%s: %s", name, kl, cname, gname, kname, why);
                snprintf(origin, sizeof origin, "%.48s:%u", name, kl);
                if (case_set(d, cname, (settings_id)id, num, origin, why, sizeof why) != 0)
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: cases.%s.%s.%s: %s", name, kl, cname, gname, kname, why);
            }
        }
    }
    return DS_OK;
}

ds_status design_cases_read_tolerances(design *d, const config_setting_t *g, const char *name, diag *e)
{
    char why[WHY_MAX];
    if (!config_setting_is_group(g))
        return diag_fail(e, DS_ERR_INPUT, "%s:%u: tolerances: expected a group, e.g. tolerances = { spring = { "
                         "stiffness = \"10 %%\"; }; };", name, config_setting_source_line(g));
    for (int j = 0; j < config_setting_length(g); j++) {
        const char *gname;
        unsigned gl;
        const config_setting_t *gr = member(g, j, &gname, &gl);
        if (!config_setting_is_group(gr) || !design_cases_known_group(gname))
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: tolerances.%s: %s", name, gl, gname,
                             config_setting_is_group(gr) ? "unknown group"
                             : "expected a group such as spring = { stiffness = \"10 %\"; };");
        for (int k = 0; k < config_setting_length(gr); k++) {
            const char *kname;
            unsigned kl;
            const config_setting_t *s = member(gr, k, &kname, &kl);
            int id = settings_find(gname, kname);
            design_tolerance t;
            int rc;
            if (id == SETTINGS_NONE) {
                unknown_key_why(gname, kname, why, sizeof why);
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: tolerances.%s.%s: %s", name, kl, gname, kname, why);
            }
            int ct = config_setting_type(s);
            if (ct == CONFIG_TYPE_STRING) {
                rc = design_cases_tolerance_parse((settings_id)id, config_setting_get_string(s), &t, why, sizeof why);
            } else if (ct == CONFIG_TYPE_INT || ct == CONFIG_TYPE_INT64 || ct == CONFIG_TYPE_FLOAT) {
                double v = ct == CONFIG_TYPE_FLOAT ? config_setting_get_float(s)
                         : (double)config_setting_get_int64(s);
                char txt[64];
                units_format_roundtrip(v, txt, sizeof txt);
                rc = design_cases_tolerance_parse((settings_id)id, txt, &t, why, sizeof why);
                if (rc == 0 && info((settings_id)id)->dim == DIM_TEMPERATURE)
                    rc = -1, snprintf(why, sizeof why, "a temperature band needs a unit: K or C");
            } else {
                snprintf(why, sizeof why, "expected a band such as \"10 %%\" or \"0.05\"");
                rc = -1;
            }
            if (rc == 0) {
                snprintf(t.origin, sizeof t.origin, "%.48s:%u", name, kl);
                rc = tol_set(d, &t, why, sizeof why);
            }
            if (rc != 0)
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: tolerances.%s.%s: %s", name, kl, gname, kname, why);
        }
    }
    return DS_OK;
}

const char *design_cases_key_elsewhere(const char *group, const char *name, char buf[96])
{
    for (int i = 0; i < S_COUNT; i++)
        if (strcmp(settings_table[i].name, name) == 0 && strcmp(settings_table[i].group, group) != 0)
            return design_key_name((settings_id)i, buf);
    return NULL;
}

int design_cases_known_group(const char *g)
{
    for (int i = 0; settings_groups[i]; i++)
        if (strcmp(settings_groups[i], g) == 0)
            return 1;
    return 0;
}


ds_status design_cases_assign(design *d, const char *key, const char *value, const char *assignment, diag *e)
{
    char why[WHY_MAX], txt[DESIGN_TEXT_MAX] = "";
    double num = 0.0;
    int is_case = key[0] == 'c';
    char cname[DESIGN_NAME_MAX * 4] = "";
    const char *dotted = key + (is_case ? 6 : 11);
    if (is_case) {
        const char *dot = strchr(dotted, '.');
        if (!dot || (size_t)(dot - dotted) >= sizeof cname)
            return diag_fail(e, DS_ERR_INPUT, "--set %s: expected cases.NAME.group.key=value", assignment);
        snprintf(cname, sizeof cname, "%.*s", (int)(dot - dotted), dotted);
        if (valid_case_name(cname, why, sizeof why) != 0)
            return diag_fail(e, DS_ERR_INPUT, "--set %s: %s", assignment, why);
        dotted = dot + 1;
    }
    int cid = settings_find_dotted(dotted);
    if (cid == SETTINGS_NONE) {
        const char *sug = settings_suggest(NULL, dotted);
        return diag_fail(e, DS_ERR_INPUT, "--set %s: unknown key %s%s%s%s", assignment, dotted,
                         sug ? " (did you mean " : "", sug ? sug : "", sug ? "?)" : "");
    }
    if (is_case) {
        if (info((settings_id)cid)->type != SET_REAL && info((settings_id)cid)->type != SET_COUNT)
            return diag_fail(e, DS_ERR_INPUT, "--set %s: a case overrides numeric keys only", assignment);
        if (design_value_from_text((settings_id)cid, value, &num, txt, why, sizeof why) != 0 ||
            case_set(d, cname, (settings_id)cid, num, "--set", why, sizeof why) != 0)
            return diag_fail(e, DS_ERR_INPUT, "--set %s: %s", assignment, why);
        return DS_OK;
    }
    design_tolerance t;
    if (design_cases_tolerance_parse((settings_id)cid, value, &t, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--set %s: %s", assignment, why);
    snprintf(t.origin, sizeof t.origin, "--set");
    if (tol_set(d, &t, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--set %s: %s", assignment, why);
    return DS_OK;
}
