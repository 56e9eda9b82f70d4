/* SPDX-License-Identifier: MIT */
/* study_range: value ranges as users type them ("0:100:0.5", "1:1000*40",
 * "0,10,20", each with an optional unit): parsing them, their values (in
 * the decimals written) and the check of every value against a key's valid
 * range (see include/study_range.h).  No runs, no global state: any thread
 * may call any of it. */
#include "study_range.h"

#include "design.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void fail(char *err, size_t len, const char *fmt, const char *a, const char *b)
{
    snprintf(err, len, fmt, a, b);
}

/* Length of the number at the start of S (sign, digits, point, exponent),
 * 0 if there is none. */
static size_t number_len(const char *s)
{
    size_t i = 0, digits = 0;
    if (s[i] == '+' || s[i] == '-')
        i++;
    while (s[i] >= '0' && s[i] <= '9')
        i++, digits++;
    if (s[i] == '.') {
        i++;
        while (s[i] >= '0' && s[i] <= '9')
            i++, digits++;
    }
    if (!digits)
        return 0;
    if ((s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1;
        if (s[j] == '+' || s[j] == '-')
            j++;
        if (s[j] >= '0' && s[j] <= '9') {
            while (s[j] >= '0' && s[j] <= '9')
                j++;
            i = j;
        }
    }
    return i;
}

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        s[--n] = '\0';
    return s;
}

/* Parse ITEM as a value of DIM; a bare number takes UNIT (may be ""). */
static int parse_item(const char *item, const char *unit, units_dim dim, double *v,
                      const char *whole, char *err, size_t len)
{
    char buf[256], why[256];
    size_t nl = number_len(item);
    if (nl == 0) {
        snprintf(err, len, "\"%s\": \"%s\" is not a number", whole, item);
        return -1;
    }
    if (item[nl] == '\0' && unit[0])
        snprintf(buf, sizeof buf, "%s %s", item, unit);
    else
        snprintf(buf, sizeof buf, "%s", item);
    if (units_parse(buf, dim, v, why, sizeof why) != 0) {
        snprintf(err, len, "\"%s\": %s", whole, why);
        return -1;
    }
    *v += 0.0; /* -0 is 0 */
    return 0;
}

/* ---- from:to:step in the decimals written ---------------------------------- */

#define DEC_MAX 22                 /* 10^22: the largest power of ten a double holds */
#define DEC_INT_MAX 9007199254740992LL /* 2^53: integers a double holds exactly */

static const double pow10_exact[DEC_MAX + 1] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

/* The number of NL characters at S (as number_len reads it) as M * 10^*EXP
 * with an integer M below 2^53.  Returns 0, or -1 when it has more digits. */
static int decimal_read(const char *s, size_t nl, long long *m, int *exp)
{
    size_t i = 0;
    int neg = 0, frac = 0, seen_point = 0;
    long long v = 0;
    if (s[i] == '+' || s[i] == '-')
        neg = s[i++] == '-';
    for (; i < nl && ((s[i] >= '0' && s[i] <= '9') || s[i] == '.'); i++) {
        if (s[i] == '.') {
            seen_point = 1;
            continue;
        }
        if (v > (DEC_INT_MAX - 9) / 10)
            return -1;
        v = v * 10 + (s[i] - '0');
        frac += seen_point;
    }
    long e = 0;
    if (i < nl && (s[i] == 'e' || s[i] == 'E')) {
        char *end;
        e = strtol(s + i + 1, &end, 10);
        if (e > 400 || e < -400)
            return -1;
    }
    *m = neg ? -v : v;
    *exp = (int)e - frac;
    return 0;
}

/* M * 10^P (P >= 0) into *N, below 2^53 in magnitude: 0, or -1. */
static int decimal_scale(long long m, int p, long long *n)
{
    for (; p > 0; p--) {
        if (m > DEC_INT_MAX / 10 || m < -DEC_INT_MAX / 10)
            return -1;
        m *= 10;
    }
    *n = m;
    return 0;
}

/* The unit part P written in (its own, or the one after the last number),
 * trimmed into BUF. */
static void part_unit(const char *p, const char *unit, char *buf, size_t len)
{
    size_t nl = number_len(p);
    snprintf(buf, len, "%s", p[nl] ? p + nl : unit);
    char *t = trim(buf);
    if (t != buf)
        memmove(buf, t, strlen(t) + 1);
}

static double decimal_value(const study_range *r, long long n)
{
    double u = (double)n / pow10_exact[r->dec];
    return r->unit_offset != 0 ? u + r->unit_offset : u * r->unit_factor;
}

/* R, from:to:step from the texts FROM and STEP (UNIT after the last
 * number), in the decimals written when it can be: the values are then the
 * decimals (from + k step, rounded to the decimals of FROM and STEP) as
 * units_parse reads them in the unit written. */
static void decimal_steps(study_range *r, const char *from, const char *step, const char *unit, units_dim dim)
{
    char uf[128], us[128], t[160], why[256];
    long long mf, ms, nf, ns;
    int ef, es;
    double f0, f1;
    r->dec_on = 0;
    part_unit(from, unit, uf, sizeof uf);
    part_unit(step, unit, us, sizeof us);
    if (strcmp(uf, us) != 0 || decimal_read(from, number_len(from), &mf, &ef) != 0 ||
        decimal_read(step, number_len(step), &ms, &es) != 0)
        return;
    int dec = ef < es ? -ef : -es;
    if (dec < 0)
        dec = 0;
    if (dec > DEC_MAX || decimal_scale(mf, ef + dec, &nf) != 0 || decimal_scale(ms, es + dec, &ns) != 0 || ns == 0)
        return;
    /* every value's integer below 2^53: the two ends bound them */
    long long k = (long long)r->n - 1;
    long long room = DEC_INT_MAX - (nf < 0 ? -nf : nf);
    if (k > 0 && (ns < 0 ? -ns : ns) > room / k)
        return;
    /* the unit's conversion, as units_parse does it: u * factor, or for
     * Celsius u + 273.15 */
    snprintf(t, sizeof t, "0 %s", uf);
    if (units_parse(t, dim, &f0, why, sizeof why) != 0)
        return;
    snprintf(t, sizeof t, "1 %s", uf);
    if (units_parse(t, dim, &f1, why, sizeof why) != 0)
        return;
    if (f0 != 0 && !(dim == DIM_TEMPERATURE && f1 == f0 + 1))
        return;
    r->dec = dec;
    r->dec_from = nf;
    r->dec_step = ns;
    r->unit_factor = f0 != 0 ? 1.0 : f1;
    r->unit_offset = f0;
    /* the first value read back as FROM was: the replica of units_parse holds */
    if (decimal_value(r, nf) + 0.0 == r->from)
        r->dec_on = 1;
}

static int parse_range(char *buf, const char *text, units_dim dim, study_range *r, char *err, size_t len);

int study_range_parse(const char *text, units_dim dim, study_range *r, char *err, size_t len)
{
    memset(r, 0, sizeof *r);
    char *buf = malloc(strlen(text) + 1);
    if (!buf) {
        snprintf(err, len, "out of memory");
        return -1;
    }
    strcpy(buf, text);
    int rc = parse_range(buf, text, dim, r, err, len);
    free(buf);
    return rc;
}

/* The unit after the last number of S (a list, or from:to:step or
 * from:to*count when HAS_COLON) into UNIT, trimmed, cut off S, and the
 * count of from:to*count into *LOG_COUNT (-1: none).  0, or -1 + ERR. */
static int range_unit(char *s, int has_colon, const char *text, char *unit, size_t ulen, int *log_count,
                      char *err, size_t len)
{
    /* the unit after the last number applies to every bare number */
    char *last = strrchr(s, has_colon ? ':' : ',');
    last = last ? last + 1 : s;
    while (*last == ' ')
        last++;
    size_t nl = number_len(last);
    *log_count = -1;
    unit[0] = '\0';
    char *star = has_colon ? strchr(last, '*') : NULL;
    while (star && !(star[1] >= '0' && star[1] <= '9'))
        star = strchr(star + 1, '*');
    if (has_colon && nl > 0 && star) {
        /* from:to*count: the count, then the unit */
        char *c = star + 1;
        size_t cl = 0;
        while (c[cl] >= '0' && c[cl] <= '9')
            cl++;
        if (cl == 0 || cl > 9) {
            fail(err, len, "\"%s\": after '*' give the number of values (1:1000*40)%s", text, "");
            return -1;
        }
        char cnt[16];
        snprintf(cnt, sizeof cnt, "%.*s", (int)cl, c);
        *log_count = atoi(cnt);
        snprintf(unit, ulen, "%s", c + cl);
        *star = '\0';
    } else if (nl > 0) {
        snprintf(unit, ulen, "%s", last + nl);
        last[nl] = '\0';
    }
    char *u = trim(unit);
    if (u != unit)
        memmove(unit, u, strlen(u) + 1);
    return 0;
}

/* from:to:step (LOG_COUNT < 0) or from:to*count of S into R. */
static int parse_steps(char *s, const char *text, const char *unit, int log_count, units_dim dim, study_range *r,
                       char *err, size_t len)
{
    char *parts[3];
    int np = 0;
    char *save = NULL;
    /* strtok would merge "1::2"; count the colons first */
    int colons = 0;
    for (const char *p = s; *p; p++)
        colons += *p == ':';
    if (colons > 2 || (colons == 2 && log_count >= 0) || (colons == 1 && log_count < 0)) {
        fail(err, len, "\"%s\": write from:to:step (0:100:0.5) or from:to*count (1:1000*40)%s", text, "");
        return -1;
    }
    for (char *tok = strtok_r(s, ":", &save); tok && np < 3; tok = strtok_r(NULL, ":", &save))
        parts[np++] = trim(tok);
    if (np != colons + 1) {
        fail(err, len, "\"%s\": an empty part (write e.g. 0:100:0.5)%s", text, "");
        return -1;
    }
    double v[3];
    for (int k = 0; k < np; k++)
        if (parse_item(parts[k], unit, dim, &v[k], text, err, len) != 0)
            return -1;
    if (np == 3 && dim == DIM_TEMPERATURE) {
        /* a temperature step is a difference: no Celsius offset */
        char b[256], why[256];
        if (parts[2][number_len(parts[2])] == '\0' && unit[0])
            snprintf(b, sizeof b, "%s %s", parts[2], unit);
        else
            snprintf(b, sizeof b, "%s", parts[2]);
        if (units_parse_delta(b, dim, &v[2], why, sizeof why) != 0) {
            fail(err, len, "\"%s\": %s", text, why);
            return -1;
        }
    }
    r->from = v[0];
    r->to = v[1];
    if (log_count >= 0) {
        r->kind = STUDY_RANGE_LOG;
        if (!(v[0] > 0 && v[1] > 0)) {
            fail(err, len, "\"%s\": a log-spaced range needs from and to above 0%s", text, "");
            return -1;
        }
        if (log_count < 1 || (log_count == 1 && v[0] != v[1])) {
            fail(err, len, "\"%s\": a log-spaced range needs at least 2 values%s", text, "");
            return -1;
        }
        if ((unsigned)log_count > STUDY_RANGE_MAX) {
            fail(err, len, "\"%s\": more values than a range may hold%s", text, "");
            return -1;
        }
        r->n = (size_t)log_count;
        return 0;
    }
    r->kind = STUDY_RANGE_STEP;
    r->step = v[2];
    if (v[0] == v[1]) {
        r->n = 1;
        return 0;
    }
    if (!(r->step != 0) || (r->step > 0) != (v[1] > v[0])) {
        fail(err, len, "\"%s\": the step must be non-zero and lead from 'from' to 'to'%s", text, "");
        return -1;
    }
    /* inclusive of 'to' within rounding: a billionth of a step */
    double count = floor((v[1] - v[0]) / r->step + 1e-9) + 1.0;
    if (!(count >= 1 && count <= (double)STUDY_RANGE_MAX)) {
        snprintf(err, len, "\"%s\": %.3g values; a range holds at most %u", text, count,
                 STUDY_RANGE_MAX);
        return -1;
    }
    r->n = (size_t)count;
    decimal_steps(r, parts[0], parts[2], unit, dim);
    return 0;
}

/* The list S ("0,10,20", its unit cut off into UNIT) into R; an item like
 * "09" after the first is a decimal comma that split a value ("4,09"). */
static int parse_list(char *s, const char *text, const char *unit, units_dim dim, study_range *r, char *err,
                      size_t len)
{
    r->kind = STUDY_RANGE_LIST;
    size_t sl = strlen(s);
    if (s[0] == ',' || s[sl - 1] == ',' || strstr(s, ",,")) {
        fail(err, len, "\"%s\": an empty item (give e.g. 0,10,20,30,50)%s", text, "");
        return -1;
    }
    size_t n = 1;
    for (const char *p = s; *p; p++)
        n += *p == ',';
    r->list = malloc(n * sizeof *r->list);
    if (!r->list) {
        snprintf(err, len, "out of memory");
        return -1;
    }
    char *save = NULL;
    for (char *tok = strtok_r(s, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *t = trim(tok);
        if (r->n > 0 && t[0] == '0' && t[1] >= '0' && t[1] <= '9') {
            snprintf(err, len, "\"%s\": \"%s\": commas separate the values; for a decimal write a "
                     "point (4.09)", text, t);
            study_range_free(r);
            return -1;
        }
        if (parse_item(t, unit, dim, &r->list[r->n], text, err, len) != 0) {
            study_range_free(r);
            return -1;
        }
        r->n++;
    }
    r->from = r->list[0];
    r->to = r->list[r->n - 1];
    return 0;
}

/* study_range_parse on BUF, a copy of TEXT that it may cut up. */
static int parse_range(char *buf, const char *text, units_dim dim, study_range *r, char *err, size_t len)
{
    char *s = trim(buf);
    if (!s[0]) {
        snprintf(err, len, "an empty range (give e.g. 0,10,20 or 0:100:0.5 or 1:1000*40)");
        return -1;
    }
    int has_colon = strchr(s, ':') != NULL, has_comma = strchr(s, ',') != NULL;
    if (has_colon && has_comma) {
        fail(err, len, "\"%s\": a range is a list (0,10,20) or from:to:step or from:to*count, not both%s",
             text, "");
        return -1;
    }
    char unit[128];
    int log_count;
    if (range_unit(s, has_colon, text, unit, sizeof unit, &log_count, err, len) != 0)
        return -1;
    if (has_colon)
        return parse_steps(s, text, unit, log_count, dim, r, err, len);
    return parse_list(s, text, unit, dim, r, err, len);
}

double study_range_value(const study_range *r, size_t k)
{
    switch (r->kind) {
    case STUDY_RANGE_LIST:
        return r->list[k];
    case STUDY_RANGE_STEP: {
        if (r->n == 1)
            return r->from;
        double v = r->dec_on ? decimal_value(r, r->dec_from + (long long)k * r->dec_step)
                             : r->from + (double)k * r->step;
        if (k + 1 == r->n && fabs(v - r->to) <= 1e-9 * fabs(r->step))
            v = r->to;
        return v + 0.0;
    }
    case STUDY_RANGE_LOG:
        if (k == 0)
            return r->from;
        if (k + 1 == r->n)
            return r->to;
    {
        double t = (double)k / (double)(r->n - 1), ratio = r->to / r->from;
        if (isfinite(ratio) && ratio > 0)
            return r->from * exp(log(ratio) * t);
        /* ends whose ratio overflows (1e-310:1): in logs, never inf */
        return exp(log(r->from) + (log(r->to) - log(r->from)) * t);
    }
    }
    return NAN;
}

int study_range_check(const study_range *r, settings_id id, char *err, size_t len)
{
    char why[512];
    /* every value as the runs will take it, before the first run: finite,
     * valid, and (from:to:step, from:to*count) ordered from FROM to TO */
    double prev = NAN, dir = r->kind == STUDY_RANGE_LIST ? 0.0 : r->to >= r->from ? 1.0 : -1.0;
    for (size_t k = 0; k < r->n; k++) {
        double v = study_range_value(r, k);
        if (design_check_value(id, v, why, sizeof why) != 0) {
            snprintf(err, len, "%s.%s: value %zu of %zu: %s", settings_table[id].group, settings_table[id].name,
                     k + 1, r->n, why);
            return -1;
        }
        if (k > 0 && dir * (v - prev) < 0) {
            snprintf(err, len, "%s.%s: value %zu of %zu (%.17g) is out of order", settings_table[id].group,
                     settings_table[id].name, k + 1, r->n, v);
            return -1;
        }
        prev = v;
    }
    return 0;
}

void study_range_free(study_range *r)
{
    free(r->list);
    r->list = NULL;
}
