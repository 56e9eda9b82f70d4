/* SPDX-License-Identifier: MIT */
/* settings: the typed table of design values (see include/settings.h). */
#include "settings.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

const settings_info settings_table[S_COUNT] = {
#define SETTINGS_ROW(id, g, n, t, d, def, lo, hi, f, u, h) \
    [S_##id] = { g, n, t, d, def, lo, hi, f, u, h },
    SETTINGS_TABLE(SETTINGS_ROW)
#undef SETTINGS_ROW
};

const char *const settings_groups[] = {
#define SETTINGS_GROUP_NAME(g) #g,
    SETTINGS_GROUPS(SETTINGS_GROUP_NAME)
#undef SETTINGS_GROUP_NAME
    NULL
};

/* margins.factors: the two columns of ECSS-E-ST-33-01C Table 4-2 (see margin.h) */
#define SETTINGS_CHOICE_WORDS(id, ...) static const char *const choices_##id[] = { __VA_ARGS__, NULL };
SETTINGS_CHOICES(SETTINGS_CHOICE_WORDS)
#undef SETTINGS_CHOICE_WORDS

const char *const *settings_choices(int id)
{
    switch (id) {
#define SETTINGS_CHOICE_CASE(id, ...) case S_##id: return choices_##id;
    SETTINGS_CHOICES(SETTINGS_CHOICE_CASE)
#undef SETTINGS_CHOICE_CASE
    default: return NULL;
    }
}

int settings_choice_index(int id, const char *word)
{
    const char *const *ch = settings_choices(id);
    for (int i = 0; ch && word && ch[i]; i++)
        if (strcmp(ch[i], word) == 0)
            return i;
    return -1;
}

int settings_find(const char *group, const char *name)
{
    for (int i = 0; i < S_COUNT; i++)
        if (strcmp(settings_table[i].group, group) == 0 && strcmp(settings_table[i].name, name) == 0)
            return i;
    return SETTINGS_NONE;
}

int settings_find_dotted(const char *dotted)
{
    const char *dot = strchr(dotted, '.');
    if (!dot || (size_t)(dot - dotted) >= 32)
        return SETTINGS_NONE;
    char group[32];
    memcpy(group, dotted, (size_t)(dot - dotted));
    group[dot - dotted] = '\0';
    return settings_find(group, dot + 1);
}

settings_id settings_default_from(settings_id id)
{
    switch (id) {
#define SETTINGS_FROM_CASE(id, from) case S_##id: return S_##from;
    SETTINGS_DEFAULT_FROM(SETTINGS_FROM_CASE)
#undef SETTINGS_FROM_CASE
    default: return id;
    }
}

/* SI per display unit of every key, computed once from "1 <unit>". */
static double g_factor[S_COUNT];
static pthread_once_t g_factor_once = PTHREAD_ONCE_INIT;

static void factors_init(void)
{
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = &settings_table[i];
        char one[64], err[256];
        double f = 1.0;
        g_factor[i] = 1.0;
        if (!s->display_unit[0])
            continue;
        snprintf(one, sizeof one, "1 %s", s->display_unit);
        if (units_parse(one, s->dim, &f, err, sizeof err) == 0)
            g_factor[i] = f;
    }
}

double settings_display_factor(settings_id id)
{
    if ((int)id < 0 || id >= S_COUNT)
        return 1.0;
    pthread_once(&g_factor_once, factors_init);
    return g_factor[id];
}

/* Levenshtein distance, capped at 64 characters of each string. */
static size_t edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 64) la = 64;
    if (lb > 64) lb = 64;
    size_t row[65];
    for (size_t j = 0; j <= lb; j++)
        row[j] = j;
    for (size_t i = 1; i <= la; i++) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= lb; j++) {
            size_t up = row[j];
            size_t cost = (a[i - 1] == b[j - 1]) ? 0 : 1;
            size_t best = diag + cost;
            if (row[j] + 1 < best) best = row[j] + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            diag = up;
        }
    }
    return row[lb];
}

const char *settings_suggest(const char *group, const char *name)
{
    static _Thread_local char buf[96]; /* the answer, per thread */
    size_t best = (size_t)-1;
    const char *bg = NULL, *bn = NULL;
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = &settings_table[i];
        size_t d;
        if (group) {
            if (strcmp(s->group, group) != 0)
                continue;
            d = edit_distance(name, s->name);
        } else {
            char dotted[96];
            snprintf(dotted, sizeof dotted, "%s.%s", s->group, s->name);
            d = edit_distance(name, dotted);
        }
        if (d < best) {
            best = d;
            bg = s->group;
            bn = s->name;
        }
    }
    if (!group) {
        for (int g = 0; settings_groups[g]; g++) {
            size_t d = edit_distance(name, settings_groups[g]);
            if (d < best) {
                best = d;
                bg = settings_groups[g];
                bn = NULL;
            }
        }
    }
    /* Close enough: at most a third of the name's length, and at most 4. */
    size_t len = strlen(name);
    if (!bg || best > 4 || best * 3 > len + 2)
        return NULL;
    if (bn)
        snprintf(buf, sizeof buf, "%s.%s", bg, bn);
    else
        snprintf(buf, sizeof buf, "%s", bg);
    return buf;
}

static void man_escape(FILE *out, const char *s)
{
    for (; *s; s++) {
        if (*s == '\\')
            fputs("\\e", out);
        else if (*s == '-')
            fputs("\\-", out);
        else
            fputc(*s, out);
    }
}

void settings_write_man(FILE *out)
{
    const char *group = "";
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = &settings_table[i];
        if (strcmp(group, s->group) != 0) {
            group = s->group;
            fprintf(out, ".SS %s\n", group);
        }
        fprintf(out, ".TP\n.B %s.%s\n", s->group, s->name);
        man_escape(out, s->help);
        fputs(".\n", out);
        switch (s->type) {
        case SET_TEXT:
            fputs("Text.\n", out);
            break;
        case SET_CHOICE: {
            const char *const *ch = settings_choices(i);
            fputs("One of:", out);
            for (int c = 0; ch && ch[c]; c++)
                fprintf(out, "%s %s%s", c ? "," : "", ch[c], c ? "" : " (default)");
            fputs(".\n", out);
            break;
        }
        case SET_COUNT:
            fprintf(out, "Whole number from %.0f to %.0f; default %.0f.\n", s->min, s->max, s->def);
            break;
        case SET_REAL: {
            const char *unit = units_si_name(s->dim);
            fprintf(out, "%s%s%s", s->dim == DIM_NONE ? "Dimensionless" : "In ",
                    s->dim == DIM_NONE ? "" : unit, s->dim == DIM_ANGLE ? " (a unit is required)" : "");
            fprintf(out, "; range %s%.6g, %.6g]", (s->flags & SETF_MIN_OPEN) ? "(" : "[", s->min, s->max);
            if ((s->flags & SETF_REQUIRED) && (s->flags & SETF_DERIVABLE))
                fputs("; required, unless derived from the datasheet figures", out);
            else if (s->flags & SETF_REQUIRED)
                fputs("; required", out);
            else if (s->flags & SETF_OPTIONAL)
                fputs("; optional", out);
            else if (s->flags & SETF_DERIVABLE)
                fprintf(out, "; default %.6g, or derived from the no-load current", s->def);
            else if (s->flags & SETF_DEFAULT_FROM)
                fprintf(out, "; default: %s.%s", settings_table[settings_default_from((settings_id)i)].group,
                        settings_table[settings_default_from((settings_id)i)].name);
            else
                fprintf(out, "; default %.6g", s->def);
            if (s->display_unit[0] && strcmp(s->display_unit, unit) != 0) {
                fputs("; shown in ", out);
                man_escape(out, s->display_unit);
            }
            fputs(".\n", out);
            break;
        }
        }
    }
}
