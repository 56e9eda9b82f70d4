/* SPDX-License-Identifier: MIT */
/* design_write: writing a design back out so that it loads bit for bit
 * (see include/design_write.h), beside design_edit.c (which writes over a
 * design file, keeping what the user wrote). */
#include "design_write.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "outfile.h"
#include "preset.h"
#include "units.h"
#include "utf8.h"

static const settings_info *info(settings_id id)
{
    return &settings_table[id];
}

/* ---- writing ------------------------------------------------------------- */

/* S as a libconfig string literal. */
static void write_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        switch (*p) {
        case '"': fputs("\\\"", out); break;
        case '\\': fputs("\\\\", out); break;
        case '\n': fputs("\\n", out); break;
        case '\t': fputs("\\t", out); break;
        case '\r': fputs("\\r", out); break;
        case '\f': fputs("\\f", out); break;
        default:
            if (*p < 0x20 || *p == 0x7f)
                fprintf(out, "\\x%02X", *p);
            else
                fputc(*p, out);
        }
    }
    fputc('"', out);
}

/* V of ID as the text of a libconfig value that loads back to V exactly. */
static void exact_value(settings_id id, double v, char *buf, size_t len)
{
    const settings_info *s = info(id);
    char num[64], err[256];
    double back;
    if (s->type == SET_COUNT) {
        snprintf(buf, len, "%.0f", v);
        return;
    }
    if (s->dim == DIM_ANGLE) {
        /* "90 deg" when it reads back exactly, else radians */
        units_format_c(v / UNITS_DEG, 15, num, sizeof num);
        snprintf(buf, len, "\"%s deg\"", num);
        char text[80];
        snprintf(text, sizeof text, "%s deg", num);
        if (units_parse(text, DIM_ANGLE, &back, err, sizeof err) == 0 && memcmp(&back, &v, sizeof v) == 0)
            return;
        units_format_roundtrip(v, num, sizeof num);
        snprintf(text, sizeof text, "%s rad", num);
        if (!(units_parse(text, DIM_ANGLE, &back, err, sizeof err) == 0 && memcmp(&back, &v, sizeof v) == 0))
            units_format_c(v, 17, num, sizeof num);
        snprintf(buf, len, "\"%s rad\"", num);
        return;
    }
    if (s->dim == DIM_TEMPERATURE) {
        /* "-40 C" when it reads back exactly, else kelvin */
        char text[80];
        units_format_c(v - UNITS_CELSIUS_ZERO, 15, num, sizeof num);
        snprintf(text, sizeof text, "%s C", num);
        if (units_parse(text, DIM_TEMPERATURE, &back, err, sizeof err) == 0 && memcmp(&back, &v, sizeof v) == 0) {
            snprintf(buf, len, "\"%s\"", text);
            return;
        }
        units_format_roundtrip(v, num, sizeof num);
        snprintf(buf, len, "\"%s K\"", num);
        return;
    }
    /* A bare number; always a float literal for libconfig ("3.0", not "3",
     * so that -0.0 and large values keep their type and sign).  Binary
     * noise in SI (0.00017999999999999998) and a clean decimal in the
     * display unit: that, quoted ("180 uH"). */
    units_format_roundtrip(v, num, sizeof num);
    if (units_sig_digits(num) > UNITS_CLEAN_DIGITS && s->display_unit[0] && s->dim != DIM_NONE) {
        char unit[32], clean[40];
        snprintf(unit, sizeof unit, "%s", s->display_unit);
        if (units_clean_number(v, s->dim, s->display_unit, 0, unit, sizeof unit, clean, sizeof clean) == 0 &&
            units_sig_digits(clean) <= UNITS_CLEAN_DIGITS &&
            snprintf(buf, len, "\"%s %s\"", clean, unit) < (int)len)
            return;
    }
    if (!strpbrk(num, ".eEn"))
        snprintf(buf, len, "%s.0", num);
    else
        snprintf(buf, len, "%s", num);
}

static void write_setting(const design *d, settings_id id, FILE *out)
{
    const settings_info *s = info(id);
    char val[128], shown[64];
    double v = design_get(d, id);

    switch (s->type) {
    case SET_TEXT:
    case SET_CHOICE:
        fprintf(out, "    %s = ", s->name);
        write_string(out, d->text[id]);
        fprintf(out, ";  # %s\n", s->help);
        return;
    case SET_COUNT:
    case SET_REAL:
        break;
    }
    /* the unit comment: SI unit, and the value in the display unit */
    char unit[128] = "";
    if (s->dim != DIM_NONE && s->dim != DIM_ANGLE && s->type == SET_REAL) {
        if (s->display_unit[0] && strcmp(s->display_unit, units_si_name(s->dim)) != 0 && isfinite(v)) {
            design_format_value(d, id, shown, sizeof shown);
            snprintf(unit, sizeof unit, "%s (%s %s), ", units_si_name(s->dim), shown, s->display_unit);
        } else {
            snprintf(unit, sizeof unit, "%s, ", units_si_name(s->dim));
        }
    }
    if (!isfinite(v)) {
        fprintf(out, "    # %s = ...;  # %s: %s%s\n", s->name,
                (s->flags & SETF_OPTIONAL) ? "not given" : "required, not set", unit, s->help);
        return;
    }
    exact_value(id, v, val, sizeof val);
    char how[200];
    if (design_derivation(d, id, how, sizeof how)) {
        /* left out, so that it is derived again from the figures written */
        fprintf(out, "    # %s = %s;  # derived %s; %s%s\n", s->name, val, how, unit, s->help);
        return;
    }
    if ((s->flags & SETF_DEFAULT_FROM) && !d->given[id]) {
        /* left out, so that it keeps following its default */
        fprintf(out, "    # %s = %s;  # %s%s\n", s->name, val, unit, s->help);
        return;
    }
    fprintf(out, "    %s = %s;  # %s%s\n", s->name, val, unit, s->help);
}

/* The text of tolerance T that design_cases_tolerance_parse reads back to T. */
static void tolerance_text(const design_tolerance *t, char *buf, size_t len)
{
    char num[64];
    units_dim dim = info(t->key)->dim;
    const char *dist = t->dist == DESIGN_DIST_NORMAL ? " normal" : "";
    units_format_roundtrip(t->amount, num, sizeof num);
    if (t->relative)
        snprintf(buf, len, "%s %%%s", num, dist);
    else if (dim == DIM_NONE)
        snprintf(buf, len, "%s%s", num, dist);
    else
        snprintf(buf, len, "%s %s%s", num, units_si_name(dim), dist);
}

/* The cases and tolerances groups (overrides and keys are in key order, so
 * each design group is one block). */
static void write_cases_and_tolerances(const design *d, FILE *out)
{
    char val[128];
    if (d->ncases > 0) {
        fputs("\n# Named cases: overrides of the design above (--cases runs each).\ncases = {\n", out);
        for (size_t c = 0; c < d->ncases; c++) {
            const design_case *dc = &d->cases[c];
            const char *open = NULL;
            fprintf(out, "    %s = {\n", dc->name);
            for (size_t k = 0; k < dc->n; k++) {
                const settings_info *s = info(dc->o[k].key);
                if (!open || strcmp(open, s->group) != 0) {
                    if (open)
                        fputs("        };\n", out);
                    open = s->group;
                    fprintf(out, "        %s = {\n", open);
                }
                exact_value(dc->o[k].key, dc->o[k].value, val, sizeof val);
                fprintf(out, "            %s = %s;\n", s->name, val);
            }
            if (open)
                fputs("        };\n", out);
            fputs("    };\n", out);
        }
        fputs("};\n", out);
    }
    if (d->ntol > 0) {
        const char *open = NULL;
        fputs("\n# Tolerances: symmetric bands about the nominal values (--worst-case,\n"
              "# --monte-carlo); \"10 %\" is relative, a value in the key's unit absolute.\n"
              "tolerances = {\n", out);
        for (size_t k = 0; k < d->ntol; k++) {
            const settings_info *s = info(d->tol[k].key);
            if (!open || strcmp(open, s->group) != 0) {
                if (open)
                    fputs("    };\n", out);
                open = s->group;
                fprintf(out, "    %s = {\n", open);
            }
            tolerance_text(&d->tol[k], val, sizeof val);
            fprintf(out, "        %s = ", s->name);
            write_string(out, val);
            fputs(";\n", out);
        }
        fputs("    };\n};\n", out);
    }
}

ds_status design_write(const design *d, FILE *out, diag *e)
{
    fputs("# deploysim design, written by deploysim\n"
          "# Bare numbers are in SI units (the comment names the unit); a quoted\n"
          "# value carries its own unit (\"4.09 ohm\", \"1.68 mV/rpm\", \"90 deg\").\n", out);
    for (int g = 0; settings_groups[g]; g++) {
        fprintf(out, "\n%s = {\n", settings_groups[g]);
        int pk = preset_kind_of_group(settings_groups[g]);
        if (pk >= 0 && d->preset[pk][0])
            fprintf(out, "    # from preset \"%s\" (written out in full, so this file stands alone)\n",
                    d->preset[pk]);
        for (int i = 0; i < S_COUNT; i++)
            if (strcmp(settings_table[i].group, settings_groups[g]) == 0)
                write_setting(d, (settings_id)i, out);
        fputs("};\n", out);
    }
    write_cases_and_tolerances(d, out);
    if (ferror(out))
        return diag_fail(e, DS_ERR_IO, "cannot write the design: %s", strerror(errno ? errno : EIO));
    return DS_OK;
}

ds_status design_write_export(const design *d, const char *path, int force, diag *e)
{
    outfile o;
    ds_status st = design_validate(d, e);
    if (st != DS_OK)
        return st;
    if ((st = outfile_open(&o, path, force, e)) != DS_OK)
        return st;
    if ((st = design_write(d, o.fp, e)) != DS_OK) {
        outfile_abort(&o);
        return st;
    }
    return outfile_commit(&o, e);
}
