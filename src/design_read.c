/* SPDX-License-Identifier: MIT */
/* design_read: reading designs (see include/design_read.h): the libconfig
 * files with "@include" (their text is design_file's), the load budget,
 * the design's groups (the cases and tolerances are design_cases's), --set
 * assignments, presets and their listing (a gearhead's family is
 * preset_family's).
 */
#ifndef _XOPEN_SOURCE
#define _XOPEN_SOURCE 700 /* realpath(); the ncursesw flags may already set it */
#endif

#include "design_read.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <libconfig.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_cases.h"
#include "design_file.h"
#include "preset.h"
#include "units.h"
#include "utf8.h"

/* libconfig before 1.7.3 drops a string token that is the lookahead at a
 * syntax error (motor = { name "abc"; };) without freeing it: its grammar
 * has no %destructor for TOK_STRING.  Upstream: hyperrealm/libconfig issue
 * #142, fixed by pull request #155 in 1.7.3; Debian 12 ships 1.5.  The
 * load fails (exit 2) and loses some 64 bytes, once, so a sanitizer build
 * suppresses exactly that leak: an allocation made in the
 * scanner (libconfig_yylex: an empty string's byte) or in its string
 * buffer (strbuf_append).  The scanner's tokens are the grammar's to free;
 * every other leak through libconfig (a missing config_destroy: settings
 * allocated by the grammar's actions) is still reported.  Built into
 * every sanitizer binary that links the loader (deploysim-san, the tests,
 * the fuzz targets), so no LSAN_OPTIONS are needed; print_suppressions=0
 * keeps the error message the only output (LSAN_OPTIONS may set it back). */
#if defined(__SANITIZE_ADDRESS__)
#define DS_LSAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DS_LSAN 1
#endif
#endif
#ifdef DS_LSAN
const char *__lsan_default_suppressions(void);
const char *__lsan_default_options(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libconfig_yylex\n"
           "leak:strbuf_append\n";
}
const char *__lsan_default_options(void)
{
    return "print_suppressions=0";
}
#endif

#define INCLUDE_DEPTH_MAX 16          /* nested @include levels            */
#define DESIGN_ENTRIES_MAX 4096       /* settings and list items of one
                                         file; a design has about 60.
                                         libconfig 1.5's duplicate check is
                                         quadratic in a group's size       */
#define WHY_MAX 512

/* What one preset listing may read in all (see load_budget). */
#define PRESET_LIST_FILES_MAX 4096
#define PRESET_LIST_BYTES_MAX (16L << 20)
#define PRESET_LIST_ENTRIES_MAX 65536L

static const settings_info *info(settings_id id)
{
    return &settings_table[id];
}

/* ---- loading ------------------------------------------------------------- */

/* The chain of files being loaded, outermost first, to catch include loops:
 * REAL is the realpath(), SHOWN the name messages use. */
typedef struct inc_frame {
    char *real;
    char shown[DESIGN_FILE_PATH_MAX];
} inc_frame;

struct load_budget;

typedef struct load_ctx {
    inc_frame st[INCLUDE_DEPTH_MAX + 1];
    int n;
    struct load_budget *budget;      /* what the whole load may read        */
} load_ctx;

/* What one load may read in all: every file it reads, included ones and
 * presets (and theirs) too, counts against one budget, so that include
 * "diamonds" and presets that include each other cannot multiply the work.
 * A budget is a value passed down: a load makes its own and hands it to
 * what it reads.  A task that loads many designs (the preset listing) makes
 * one as the OUTER of each load's: a bad preset fails alone, and the
 * listing stops only when its own budget is spent. */
typedef struct load_budget {
    const char *what;                /* "one design", "the preset listing"  */
    long files, bytes, entries;      /* read so far                         */
    long files_max, bytes_max, entries_max;
    int exhausted;                   /* this budget ran out                 */
    int preset_depth;                /* presets naming presets: a loop stop */
    struct load_budget *outer;       /* the task's, or NULL                 */
} load_budget;

static void budget_init(load_budget *b, const char *what, long files, long bytes, long entries,
                        load_budget *outer)
{
    memset(b, 0, sizeof *b);
    b->what = what;
    b->files_max = files;
    b->bytes_max = bytes;
    b->entries_max = entries;
    b->outer = outer;
}

/* A load's own budget (design_load, design_load_string), within OUTER. */
static void budget_default(load_budget *b, load_budget *outer)
{
    budget_init(b, "one design", DESIGN_LOAD_FILES_MAX, DESIGN_LOAD_BYTES_MAX, DESIGN_LOAD_ENTRIES_MAX, outer);
}

/* Count FILES, BYTES and ENTRIES read against B and every budget it is in
 * (the outermost first); AT names where, for the message. */
static ds_status budget_charge(load_budget *b, long files, long bytes, long entries, const char *at, diag *e)
{
    if (!b)
        return DS_OK;
    ds_status st = budget_charge(b->outer, files, bytes, entries, at, e);
    if (st != DS_OK)
        return st;
    const char *over = NULL;
    long limit = 0;
    b->files += files;
    b->bytes += bytes;
    b->entries += entries;
    if (b->files > b->files_max)
        over = "files", limit = b->files_max;
    else if (b->bytes > b->bytes_max)
        over = "MB", limit = b->bytes_max >> 20;
    else if (b->entries > b->entries_max)
        over = "settings", limit = b->entries_max;
    if (over) {
        b->exhausted = 1;
        return diag_fail(e, DS_ERR_INPUT, "%s: more than %ld %s read for %s (includes and presets in all)",
                         at, limit, over, b->what);
    }
    return DS_OK;
}

static ds_status load_file(design *d, const char *path, const char *from, int from_line,
                           const char *written, load_ctx *c, diag *e);

/* Apply one setting S of group member ID, found in file NAME. */
static ds_status apply_setting(design *d, settings_id id, const config_setting_t *s, const char *name,
                               diag *e)
{
    char why[WHY_MAX], key[96], origin[DESIGN_ORIGIN_MAX], txt[DESIGN_TEXT_MAX] = "";
    double num = 0.0;
    int rc;
    unsigned line = config_setting_source_line(s);

    design_key_name(id, key);
    rc = design_cases_value(id, s, &num, txt, why, sizeof why);
    if (rc != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s: %s", name, line, key, why);
    snprintf(origin, sizeof origin, "%s:%u", name, line);
    design_assign(d, id, num, txt, origin);
    return DS_OK;
}

/* Apply every group of a parsed file NAME. */
static ds_status use_preset(design *d, const char *group, const char *name, const char *near_file,
                            const char *origin, load_budget *b, diag *e);

static ds_status apply_root(design *d, const config_setting_t *root, const char *name, load_budget *b,
                            diag *e)
{
    char buf[96];
    for (int i = 0; i < config_setting_length(root); i++) {
        const config_setting_t *g = config_setting_get_elem(root, (unsigned)i);
        const char *gname = config_setting_name(g);
        unsigned line = config_setting_source_line(g);
        int pk = preset_kind_of_group(gname);
        if (pk >= 0 && config_setting_type(g) == CONFIG_TYPE_STRING) {
            /* motor = "faulhaber-2232u012sr"; */
            char origin[DESIGN_ORIGIN_MAX];
            snprintf(origin, sizeof origin, "%s:%u", name, line);
            ds_status st = use_preset(d, gname, config_setting_get_string(g), name, origin, b, e);
            if (st != DS_OK)
                return st;
            continue;
        }
        if (strcmp(gname, "cases") == 0) {
            ds_status st = design_cases_read(d, g, name, e);
            if (st != DS_OK)
                return st;
            continue;
        }
        if (strcmp(gname, "tolerances") == 0) {
            ds_status st = design_cases_read_tolerances(d, g, name, e);
            if (st != DS_OK)
                return st;
            continue;
        }
        if (!config_setting_is_group(g)) {
            const char *home = design_cases_key_elsewhere("", gname, buf);
            if (home)
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s: a key outside its group (did you mean %s?)", name,
                                 line, gname, home);
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s: not a group; the top level holds only groups "
                             "such as motor = { ... };", name, line, gname);
        }
        if (!design_cases_known_group(gname)) {
            const char *sug = settings_suggest(NULL, gname);
            if (sug)
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s: unknown group (did you mean %s?)", name, line,
                                 gname, sug);
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s: unknown group (the groups are motor, gearbox, panel, "
                             "spring, deployment, circuit, environment, requirements, simulation, "
                             "cases, tolerances)", name, line, gname);
        }
        const config_setting_t *ps = pk >= 0 ? config_setting_get_member(g, "preset") : NULL;
        if (ps) {
            /* motor = { preset = "..."; terminal_resistance = "4.3 ohm"; }: the
             * preset first, the group's own keys override it */
            unsigned pl = config_setting_source_line(ps);
            char origin[DESIGN_ORIGIN_MAX];
            if (config_setting_type(ps) != CONFIG_TYPE_STRING)
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s.preset: expected a preset name in quotes", name,
                                 pl, gname);
            snprintf(origin, sizeof origin, "%s:%u", name, pl);
            ds_status st = use_preset(d, gname, config_setting_get_string(ps), name, origin, b, e);
            if (st != DS_OK)
                return st;
        }
        for (int j = 0; j < config_setting_length(g); j++) {
            const config_setting_t *s = config_setting_get_elem(g, (unsigned)j);
            const char *kname = config_setting_name(s);
            if (ps && strcmp(kname, "preset") == 0)
                continue;
            /* a gearhead preset's family (design_read.h: preset_family_read) */
            if (pk == PRESET_GEARHEAD && strcmp(kname, "family") == 0) {
                if (!config_setting_is_list(s))
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family: expected a list ( { ... }, ... )",
                                     name, config_setting_source_line(s));
                continue;
            }
            int id = settings_find(gname, kname);
            if (id == SETTINGS_NONE) {
                const char *sug = design_cases_key_elsewhere(gname, kname, buf);
                if (!sug)
                    sug = settings_suggest(gname, kname);
                unsigned kl = config_setting_source_line(s);
                if (sug)
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s.%s: unknown key (did you mean %s?)", name, kl,
                                     gname, kname, sug);
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: %s.%s: unknown key", name, kl, gname, kname);
            }
            ds_status st = apply_setting(d, (settings_id)id, s, name, e);
            if (st != DS_OK)
                return st;
        }
    }
    return DS_OK;
}

/* Load TEXT (modified: @include lines are blanked) of file NAME onto D:
 * its includes first, in order, then its own keys. */
static ds_status load_text(design *d, char *text, const char *name, load_ctx *c, diag *e)
{
    design_file_include *incs = NULL;
    size_t n = 0;
    config_t cfg;
    ds_status st;

    config_init(&cfg);
    st = design_file_includes(text, name, &incs, &n, e);
    if (st != DS_OK)
        goto cleanup;
    for (size_t i = 0; i < n; i++) {
        char resolved[DESIGN_FILE_PATH_MAX];
        if (design_file_resolve_include(name, incs[i].path, resolved, sizeof resolved) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%d: @include path too long", name, incs[i].line);
            goto cleanup;
        }
        st = load_file(d, resolved, name, incs[i].line, incs[i].path, c, e);
        if (st != DS_OK)
            goto cleanup;
    }
    char wide[48];
    int hex = 0;
    int wl = design_file_wide_integer(text, wide, sizeof wide, &hex);
    if (wl && hex) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:%d: %s: too large for a whole number in this file format "
                       "(it would wrap); write it in decimal with a point or an exponent (%.17g)", name, wl,
                       wide, strtod(wide, NULL));
        goto cleanup;
    }
    if (wl) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:%d: %s: too large for a whole number in this file format; "
                       "write it as %s.0 or with an exponent (%.3g)", name, wl, wide, wide, strtod(wide, NULL));
        goto cleanup;
    }
    int el;
    long ne = design_file_count_entries(text, DESIGN_ENTRIES_MAX, &el);
    if (el) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:%d: more than %d settings and list items in one file; a "
                       "design has about 60", name, el, DESIGN_ENTRIES_MAX);
        goto cleanup;
    }
    if ((st = budget_charge(c->budget, 0, 0, ne, name, e)) != DS_OK)
        goto cleanup;
    /* (a syntax error at a string leaks the string in libconfig < 1.7.3:
     * see the LeakSanitizer suppression at the top of this file) */
    if (!config_read_string(&cfg, text)) {
        /* libconfig 1.5 mostly says just "syntax error" */
        const char *t = config_error_text(&cfg) ? config_error_text(&cfg) : "";
        if (strcmp(t, "syntax error") == 0 || !t[0])
            st = diag_fail(e, DS_ERR_INPUT, "%s:%d: syntax error", name, config_error_line(&cfg));
        else
            st = diag_fail(e, DS_ERR_INPUT, "%s:%d: syntax error: %s", name, config_error_line(&cfg), t);
        goto cleanup;
    }
    st = apply_root(d, config_root_setting(&cfg), name, c->budget, e);
cleanup:
    config_destroy(&cfg);
    free(incs);
    return st;
}

/* Load file PATH onto D.  FROM/FROM_LINE/WRITTEN: the @include that names
 * it (FROM NULL for the top-level file). */
static ds_status load_file(design *d, const char *path, const char *from, int from_line,
                           const char *written, load_ctx *c, diag *e)
{
    char *real = NULL, *text = NULL;
    ds_status st = DS_OK;
    int err;

    real = realpath(path, NULL);
    if (!real) {
        err = errno;
        goto open_failed;
    }
    for (int k = 0; k < c->n; k++) {
        if (strcmp(c->st[k].real, real) != 0)
            continue;
        char chain[sizeof e->msg];
        size_t len = 0;
        for (int j = k; j < c->n && len < sizeof chain; j++)
            len += (size_t)snprintf(chain + len, sizeof chain - len, "%s -> ", c->st[j].shown);
        if (len < sizeof chain)
            snprintf(chain + len, sizeof chain - len, "%s", path);
        st = diag_fail(e, DS_ERR_INPUT, "%s:%d: include loop: %s", from, from_line, chain);
        goto cleanup;
    }
    char at[DESIGN_FILE_PATH_MAX + 16];
    if (from)
        snprintf(at, sizeof at, "%s:%d", from, from_line);
    else
        snprintf(at, sizeof at, "%s", path);
    if ((st = budget_charge(c->budget, 1, 0, 0, at, e)) != DS_OK)
        goto cleanup;
    if (c->n > INCLUDE_DEPTH_MAX) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:%d: includes nested deeper than %d levels", from, from_line,
                       INCLUDE_DEPTH_MAX);
        goto cleanup;
    }
    err = design_file_read(path, &text);
    if (err)
        goto open_failed;
    if ((st = budget_charge(c->budget, 0, (long)strlen(text), 0, at, e)) != DS_OK)
        goto cleanup;

    c->st[c->n].real = real;
    snprintf(c->st[c->n].shown, sizeof c->st[c->n].shown, "%s", path);
    c->n++;
    st = load_text(d, text, path, c, e);
    c->n--;
    goto cleanup;

open_failed:
    ;
    const char *why = err == EILSEQ ? "not a text file (it holds a NUL byte)"
                    : err == EINVAL ? "not a regular file"
                    : err == EFBIG ? "larger than a design file can be (more than 1 MB)"
                    : strerror(err);
    if (!from)
        st = diag_fail(e, DS_ERR_IO, "%s: %s", path, why);
    else if (strcmp(written, path) != 0)
        st = diag_fail(e, DS_ERR_IO, "%s:%d: cannot open included file \"%s\" (%s): %s", from, from_line,
                       written, path, why);
    else
        st = diag_fail(e, DS_ERR_IO, "%s:%d: cannot open included file \"%s\": %s", from, from_line, written,
                       why);
cleanup:
    free(real);
    free(text);
    return st;
}

/* design_load within budget B (a preset a load names shares the load's). */
static ds_status load_path(design *d, const char *path, load_budget *b, diag *e)
{
    design *tmp = malloc(sizeof *tmp);
    load_ctx *c = calloc(1, sizeof *c);
    ds_status st;
    if (!tmp || !c) {
        st = diag_fail(e, DS_ERR_NOMEM, "%s: out of memory", path);
        goto cleanup;
    }
    *tmp = *d;
    c->budget = b;
    st = load_file(tmp, path, NULL, 0, NULL, c, e);
    if (st == DS_OK) {
        snprintf(tmp->path, sizeof tmp->path, "%s", path);
        *d = *tmp;
    }
cleanup:
    free(tmp);
    free(c);
    return st;
}

ds_status design_load(design *d, const char *path, diag *e)
{
    load_budget b;
    budget_default(&b, NULL);
    return load_path(d, path, &b, e);
}

ds_status design_load_string(design *d, const char *text, const char *name, diag *e)
{
    design *tmp = malloc(sizeof *tmp);
    load_ctx *c = calloc(1, sizeof *c);
    size_t len = strlen(text);
    char *copy = malloc(len + 1);
    ds_status st;
    if (!tmp || !c || !copy) {
        st = diag_fail(e, DS_ERR_NOMEM, "%s: out of memory", name);
        goto cleanup;
    }
    memcpy(copy, text, len + 1);
    *tmp = *d;
    /* NAME need not exist; if it does, a file including it is a loop. */
    c->st[0].real = realpath(name, NULL);
    if (!c->st[0].real)
        c->st[0].real = strdup(name);
    if (!c->st[0].real) {
        st = diag_fail(e, DS_ERR_NOMEM, "%s: out of memory", name);
        goto cleanup;
    }
    snprintf(c->st[0].shown, sizeof c->st[0].shown, "%s", name);
    c->n = 1;
    load_budget b;
    budget_default(&b, NULL);
    c->budget = &b;
    if (len > (size_t)DESIGN_FILE_MAX)
        st = diag_fail(e, DS_ERR_INPUT, "%s: larger than a design file can be (more than 1 MB)", name);
    else if ((st = budget_charge(&b, 0, (long)len, 0, name, e)) == DS_OK)
        st = load_text(tmp, copy, name, c, e);
    if (st == DS_OK) {
        snprintf(tmp->path, sizeof tmp->path, "%s", name);
        *d = *tmp;
    }
cleanup:
    if (c)
        free(c->st[0].real);
    free(tmp);
    free(c);
    free(copy);
    return st;
}

/* Trim blanks at both ends of S in place. */
static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t' || s[n - 1] == '\n' || s[n - 1] == '\r'))
        s[--n] = '\0';
    return s;
}

int design_assignment_key(const char *assignment)
{
    char buf[1024];
    if (strlen(assignment) >= sizeof buf)
        return SETTINGS_NONE;
    snprintf(buf, sizeof buf, "%s", assignment);
    char *eq = strchr(buf, '=');
    if (!eq)
        return SETTINGS_NONE;
    *eq = '\0';
    const char *key = trim(buf);
    if (strncmp(key, "cases.", 6) == 0 || strncmp(key, "tolerances.", 11) == 0)
        return SETTINGS_NONE;
    return settings_find_dotted(key);
}

ds_status design_set_assignment(design *d, const char *assignment, diag *e)
{
    char buf[1024], why[WHY_MAX], txt[DESIGN_TEXT_MAX] = "";
    double num = 0.0;
    if (strlen(assignment) >= sizeof buf)
        return diag_fail(e, DS_ERR_INPUT, "--set %.60s...: too long", assignment);
    snprintf(buf, sizeof buf, "%s", assignment);
    char *eq = strchr(buf, '=');
    if (!eq)
        return diag_fail(e, DS_ERR_INPUT, "--set %s: expected group.key=value", assignment);
    *eq = '\0';
    char *key = trim(buf), *value = trim(eq + 1);
    size_t vl = strlen(value);
    if (vl >= 2 && value[0] == '"' && value[vl - 1] == '"') {
        /* a quoted value: drop the quotes, undo \" and \\ */
        char *o = value;
        value[vl - 1] = '\0';
        for (const char *p = value + 1; *p; p++) {
            if (*p == '\\' && (p[1] == '"' || p[1] == '\\'))
                p++;
            *o++ = *p;
        }
        *o = '\0';
    }
    /* --set cases.cold.environment.temperature="-40 C",
     * --set tolerances.spring.stiffness="10 %" */
    if (strncmp(key, "cases.", 6) == 0 || strncmp(key, "tolerances.", 11) == 0)
        return design_cases_assign(d, key, value, assignment, e);
    /* --set motor=NAME or --set motor.preset=NAME selects a preset */
    char grp[32];
    size_t kl = strlen(key);
    if (kl > 7 && strcmp(key + kl - 7, ".preset") == 0 && kl - 7 < sizeof grp) {
        snprintf(grp, sizeof grp, "%.*s", (int)(kl - 7), key);
        if (preset_kind_of_group(grp) >= 0)
            key = grp;
    }
    if (preset_kind_of_group(key) >= 0) {
        char origin[sizeof buf + 8];
        snprintf(origin, sizeof origin, "--set %s", assignment);
        return design_use_preset(d, key, value, d->path, origin, e);
    }
    int id = settings_find_dotted(key);
    if (id == SETTINGS_NONE) {
        const char *dot = strchr(key, '.'), *sug = NULL;
        char group[32], other[96];
        if (dot && (size_t)(dot - key) < sizeof group) {
            memcpy(group, key, (size_t)(dot - key));
            group[dot - key] = '\0';
            if (design_cases_known_group(group)) {
                sug = design_cases_key_elsewhere(group, dot + 1, other);
                if (!sug)
                    sug = settings_suggest(group, dot + 1);
            }
        }
        if (!sug)
            sug = settings_suggest(NULL, key);
        if (sug && strchr(sug, '.'))
            return diag_fail(e, DS_ERR_INPUT, "--set %s: unknown key (did you mean %s?)", assignment, sug);
        return diag_fail(e, DS_ERR_INPUT, "--set %s: unknown key (keys are group.key, e.g. motor.inductance)",
                         assignment);
    }
    if (design_value_from_text((settings_id)id, value, &num, txt, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--set %s: %s", assignment, why);
    design_assign(d, (settings_id)id, num, txt, "--set");
    return DS_OK;
}

/* ---- presets -------------------------------------------------------------- */

/* design_load_preset_file within budget B. */
static ds_status load_preset_file(design *d, const char *group, const char *path, const char *name,
                                  const char *origin, load_budget *b, diag *e)
{
    int kind = preset_kind_of_group(group);
    design *p = NULL, *next = NULL;
    ds_status st = DS_OK;
    char key[96];
    if (kind < 0)
        return diag_fail(e, DS_ERR_INPUT, "%s: %s: no presets for this group", origin, group);
    if (b->preset_depth >= 4)
        return diag_fail(e, DS_ERR_INPUT, "%s: presets name each other too deeply (at %s)", origin, path);
    p = malloc(sizeof *p);
    next = malloc(sizeof *next);
    if (!p || !next) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    design_init(p);
    b->preset_depth++;
    st = load_path(p, path, b, e);
    b->preset_depth--;
    if (st != DS_OK)
        goto cleanup;
    for (int i = 0; i < S_COUNT; i++)
        if (p->given[i] && strcmp(info((settings_id)i)->group, group) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s: %s: a %s preset holds only %s = { ... }", p->origin[i],
                           design_key_name((settings_id)i, key), preset_kind_name((preset_kind)kind), group);
            goto cleanup;
        }
    /* the group starts over from its defaults, then takes the preset's keys
     * (p was loaded onto defaults, so its not-given keys are the defaults) */
    *next = *d;
    for (int i = 0; i < S_COUNT; i++) {
        if (strcmp(info((settings_id)i)->group, group) != 0)
            continue;
        next->num[i] = p->num[i];
        memcpy(next->text[i], p->text[i], DESIGN_TEXT_MAX);
        next->given[i] = p->given[i];
        if (p->given[i])
            snprintf(next->origin[i], DESIGN_ORIGIN_MAX, "preset %s (%.280s)", name, p->origin[i]);
        else
            next->origin[i][0] = '\0';
    }
    snprintf(next->preset[kind], sizeof next->preset[kind], "%s", name);
    *d = *next;
cleanup:
    free(p);
    free(next);
    return st;
}

ds_status design_load_preset_file(design *d, const char *group, const char *path,
                                  const char *name, const char *origin, diag *e)
{
    load_budget b;
    budget_default(&b, NULL);
    return load_preset_file(d, group, path, name, origin, &b, e);
}

static ds_status use_preset(design *d, const char *group, const char *name, const char *near_file,
                            const char *origin, load_budget *b, diag *e)
{
    char path[PRESET_PATH_MAX];
    int kind = preset_kind_of_group(group);
    if (kind < 0)
        return diag_fail(e, DS_ERR_INPUT, "%s: %s: no presets for this group", origin, group);
    diag fe = { "" };
    if (preset_find((preset_kind)kind, name, near_file, path, sizeof path, &fe) != DS_OK)
        return diag_fail(e, DS_ERR_INPUT, "%s: %s: %s", origin, group, fe.msg);
    return load_preset_file(d, group, path, name, origin, b, e);
}

ds_status design_use_preset(design *d, const char *group, const char *name,
                            const char *near_file, const char *origin, diag *e)
{
    load_budget b;
    budget_default(&b, NULL);
    return use_preset(d, group, name, near_file, origin, &b, e);
}

/* ---- the preset listing ------------------------------------------------------ */

static int by_kind_then_name(const void *a, const void *b)
{
    const preset_info *x = a, *y = b;
    if (x->kind != y->kind)
        return (int)x->kind - (int)y->kind;
    return strcmp(x->name, y->name);
}

/* Fill INFO from the loaded preset design D. */
static void figures(preset_info *info, const design *d)
{
    switch (info->kind) {
    case PRESET_MOTOR:
        snprintf(info->title, sizeof info->title, "%s", d->text[S_MOTOR_NAME]);
        snprintf(info->source, sizeof info->source, "%s", d->text[S_MOTOR_SOURCE]);
        info->fig[0] = design_get(d, S_MOTOR_R);
        info->fig[1] = design_get(d, S_MOTOR_KT);
        info->fig[2] = design_get(d, S_MOTOR_L);
        info->fig[3] = design_get(d, S_MOTOR_J);
        break;
    case PRESET_GEARHEAD:
        snprintf(info->title, sizeof info->title, "%s", d->text[S_GEAR_NAME]);
        snprintf(info->source, sizeof info->source, "%s", d->text[S_GEAR_SOURCE]);
        info->fig[0] = design_get(d, S_GEAR_N);
        info->fig[1] = design_get(d, S_GEAR_ETA);
        info->fig[2] = design_get(d, S_GEAR_ETA_B);
        break;
    default:
        snprintf(info->title, sizeof info->title, "%s", d->text[S_PANEL_NAME]);
        snprintf(info->source, sizeof info->source, "%s", d->text[S_PANEL_SOURCE]);
        info->fig[0] = design_get(d, S_PANEL_J);
        info->fig[1] = design_get(d, S_PANEL_MASS);
        info->fig[2] = design_get(d, S_PANEL_F);
        break;
    }
}

void preset_figures_text(const preset_info *p, char *buf, size_t len)
{
    if (p->kind == PRESET_MOTOR)
        snprintf(buf, len, "R %.4g ohm, k_t %.4g mNm/A, L %.4g uH, J %.4g gcm^2", p->fig[0],
                 p->fig[1] * 1e3, p->fig[2] * 1e6, p->fig[3] * 1e7);
    else if (p->kind == PRESET_GEARHEAD)
        snprintf(buf, len, "ratio %.6g, efficiency %.3g, back-drive %.3g", p->fig[0], p->fig[1], p->fig[2]);
    else
        snprintf(buf, len, "J %.4g kg m^2, mass %.4g kg", p->fig[0], p->fig[1]);
}

ds_status preset_list(int kind, const char *near_file, preset_info **out, size_t *n, diag *e)
{
    char roots[PRESET_MAX_ROOTS][PRESET_PATH_MAX];
    size_t nroots = preset_roots(near_file, roots, PRESET_MAX_ROOTS), cap = 0;
    preset_info *list = NULL;
    design *d = malloc(sizeof *d);
    *out = NULL;
    *n = 0;
    if (!d)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    /* one budget for the whole listing, not one per preset */
    load_budget task;
    budget_init(&task, "the preset listing", PRESET_LIST_FILES_MAX, PRESET_LIST_BYTES_MAX,
                PRESET_LIST_ENTRIES_MAX, NULL);
    for (int k = 0; k < PRESET_KINDS; k++) {
        if (kind >= 0 && k != kind)
            continue;
        for (size_t r = 0; r < nroots; r++) {
            char dir[PRESET_PATH_MAX + 16];
            snprintf(dir, sizeof dir, "%s/%s", roots[r], preset_kind_dir((preset_kind)k));
            DIR *dh = opendir(dir);
            if (!dh)
                continue;
            struct dirent *de;
            while ((de = readdir(dh)) != NULL) {
                size_t len = strlen(de->d_name);
                if (len < 5 || strcmp(de->d_name + len - 4, ".cfg") != 0 || de->d_name[0] == '.')
                    continue;
                char name[64];
                if (len - 4 >= sizeof name)
                    continue;
                snprintf(name, sizeof name, "%.*s", (int)(len - 4), de->d_name);
                int seen = 0;
                for (size_t i = 0; i < *n; i++)
                    if (list[i].kind == (preset_kind)k && strcmp(list[i].name, name) == 0)
                        seen = 1;
                if (seen || !preset_name_valid(name))
                    continue;
                if (*n == cap) {
                    size_t nc = cap ? 2 * cap : 16;
                    preset_info *nl = realloc(list, nc * sizeof *nl);
                    if (!nl) {
                        closedir(dh);
                        free(list);
                        free(d);
                        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
                    }
                    list = nl;
                    cap = nc;
                }
                preset_info *info = &list[(*n)++];
                memset(info, 0, sizeof *info);
                info->kind = (preset_kind)k;
                snprintf(info->name, sizeof info->name, "%s", name);
                snprintf(info->path, sizeof info->path, "%.900s/%.100s", dir, de->d_name);
                diag pe = { "" };
                load_budget one;
                budget_default(&one, &task);
                design_init(d);
                if (load_preset_file(d, preset_kind_group((preset_kind)k), info->path, name, "--list-presets",
                                     &one, &pe) != DS_OK) {
                    snprintf(info->error, sizeof info->error, "%.399s", pe.msg);
                    if (task.exhausted) { /* stop at once, not once per preset */
                        closedir(dh);
                        free(list);
                        free(d);
                        *n = 0;
                        return diag_fail(e, DS_ERR_INPUT, "%s", pe.msg);
                    }
                } else
                    figures(info, d);
            }
            closedir(dh);
        }
    }
    free(d);
    if (*n > 1)
        qsort(list, *n, sizeof *list, by_kind_then_name);
    *out = list;
    return DS_OK;
}
