/* SPDX-License-Identifier: MIT */
/* design_value_text: a design's value as a design file writes it, in the
 * form the file's old value had (see include/design_value_text.h).  No
 * state: reentrant. */
#include "design_value_text.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "units.h"

void design_value_text_quote(const char *s, char *buf, size_t len)
{
    size_t o = 0;
    if (len < 3) {
        buf[0] = '\0';
        return;
    }
    buf[o++] = '"';
    for (const unsigned char *p = (const unsigned char *)s; *p && o + 6 < len; p++) {
        if (*p == '"' || *p == '\\') {
            buf[o++] = '\\';
            buf[o++] = (char)*p;
        } else if (*p < 0x20 || *p == 0x7f) {
            o += (size_t)snprintf(buf + o, len - o, "\\x%02X", *p);
        } else {
            buf[o++] = (char)*p;
        }
    }
    buf[o++] = '"';
    buf[o] = '\0';
}

/* The unit part of a quoted value as typed: "4.09 ohm" -> "ohm", "30" ->
 * "" (what follows the number: sign, digits, digit groups, decimal point or
 * comma, exponent). */
static void unit_of(const char *v, size_t n, char *unit, size_t len)
{
    size_t i = 0;
    while (i < n && v[i] == ' ')
        i++;
    if (i < n && (v[i] == '-' || v[i] == '+'))
        i++;
    while (i < n && ((v[i] >= '0' && v[i] <= '9') || v[i] == '.' || v[i] == ',' ||
                     (v[i] == ' ' && i + 1 < n && v[i + 1] >= '0' && v[i + 1] <= '9')))
        i++;
    if (i < n && (v[i] == 'e' || v[i] == 'E') && i + 1 < n &&
        ((v[i + 1] >= '0' && v[i + 1] <= '9') || ((v[i + 1] == '-' || v[i + 1] == '+') && i + 2 < n))) {
        i += 2;
        while (i < n && v[i] >= '0' && v[i] <= '9')
            i++;
    }
    while (i < n && v[i] == ' ')
        i++;
    size_t e = n;
    while (e > i && v[e - 1] == ' ')
        e--;
    snprintf(unit, len, "%.*s", (int)(e - i), v + i);
}

int design_value_text_number(settings_id id, double v, const char *old, size_t oldn, char *buf, size_t len)
{
    const settings_info *in = &settings_table[id];
    char num[64], unit[64] = "";
    if (!isfinite(v))
        return -1;
    if (in->type == SET_COUNT) {
        snprintf(num, sizeof num, "%.0f", v);
        if (old && old[0] == '"')
            snprintf(buf, len, "\"%s\"", num);
        else
            snprintf(buf, len, "%s", num);
        return 0;
    }
    int quoted = old ? old[0] == '"' : in->display_unit[0] != '\0';
    if (old && quoted && oldn >= 2)
        unit_of(old + 1, oldn - 2, unit, sizeof unit);
    else if (!old)
        snprintf(unit, sizeof unit, "%s", in->display_unit);
    if (in->dim == DIM_ANGLE && !unit[0]) {
        snprintf(unit, sizeof unit, "deg"); /* angles need a unit */
        quoted = 1;
    }
    if (!quoted) {
        /* a bare number: SI, as a float literal unless it was an integer
         * that stays one; noise in SI and a clean decimal in the display
         * unit: that, quoted */
        units_format_roundtrip(v, num, sizeof num);
        units_compact_exponent(num);
        if (units_sig_digits(num) > UNITS_CLEAN_DIGITS && in->display_unit[0]) {
            char n2[64];
            units_number_in(v, in->dim, in->display_unit, 0, n2, sizeof n2);
            if (n2[0] && units_sig_digits(n2) <= UNITS_CLEAN_DIGITS) {
                snprintf(buf, len, "\"%s %s\"", n2, in->display_unit);
                return 0;
            }
        }
        int integral = !strpbrk(num, ".eEn");
        int was_int = old && !memchr(old, '.', oldn) && !memchr(old, 'e', oldn) && !memchr(old, 'E', oldn);
        if (integral && (!was_int || fabs(v) > 2147483647.0))
            snprintf(buf, len, "%s.0", num);
        else
            snprintf(buf, len, "%s", num);
        return 0;
    }
    if (units_clean_number(v, in->dim, in->display_unit, 0, unit, sizeof unit, num, sizeof num) != 0)
        return -1;
    snprintf(buf, len, "\"%s%s%s\"", num, unit[0] ? " " : "", unit);
    return 0;
}

int design_value_text_of(const design *d, settings_id id, const char *old, size_t oldn, char *buf, size_t len)
{
    const settings_info *in = &settings_table[id];
    if (in->type == SET_TEXT || in->type == SET_CHOICE) {
        design_value_text_quote(d->text[id], buf, len);
        return 0;
    }
    return design_value_text_number(id, design_get(d, id), old, oldn, buf, len);
}

int design_value_text_tolerance(const design_tolerance *t, const char *old, size_t oldn, char *buf, size_t len)
{
    const settings_info *in = &settings_table[t->key];
    char num[64], unit[64] = "", inner[128] = "";
    const char *dist = "";
    if (old && old[0] == '"' && oldn >= 2)
        snprintf(inner, sizeof inner, "%.*s", (int)(oldn - 2), old + 1);
    if (t->dist == DESIGN_DIST_NORMAL)
        dist = strstr(inner, "gaussian") ? " gaussian" : " normal";
    if (t->relative) {
        units_format_roundtrip(t->amount, num, sizeof num);
        units_compact_exponent(num);
        snprintf(buf, len, "\"%s %%%s\"", num, dist);
        return 0;
    }
    if (old && old[0] != '"' && in->dim == DIM_NONE && !dist[0]) {
        units_format_roundtrip(t->amount, num, sizeof num);
        units_compact_exponent(num);
        snprintf(buf, len, "%s%s", num, strpbrk(num, ".eEn") ? "" : ".0");
        return 0;
    }
    /* the old band's unit: what follows its number, less the word */
    char *w = strstr(inner, "normal");
    if (!w)
        w = strstr(inner, "gaussian");
    if (!w)
        w = strstr(inner, "uniform");
    if (w)
        *w = '\0';
    char *p = inner;
    if (strncmp(p, "\xC2\xB1", 2) == 0)
        p += 2;
    else if (strncmp(p, "+/-", 3) == 0)
        p += 3;
    else if (strncmp(p, "+-", 2) == 0)
        p += 2;
    if (strchr(p, '%') || !old)
        snprintf(unit, sizeof unit, "%s", in->display_unit);
    else
        unit_of(p, strlen(p), unit, sizeof unit);
    if (in->dim == DIM_TEMPERATURE && !unit[0])
        snprintf(unit, sizeof unit, "K");
    if (units_clean_number(t->amount, in->dim, in->display_unit, 1, unit, sizeof unit, num, sizeof num) != 0)
        return -1;
    snprintf(buf, len, "\"%s%s%s%s\"", num, unit[0] ? " " : "", unit, dist);
    return 0;
}
