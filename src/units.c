/* SPDX-License-Identifier: MIT */
/* units: "<number> [unit]" as datasheets print it, parsed into SI for one
 * dimension (see include/units.h).  Owns the number syntax (decimal comma,
 * digit-group spaces), the unit grammar (atoms, prefixes, exponents, '/'),
 * the dimension check and the one-line error texts.
 */
#include "units.h"

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- dimensions ---------------------------------------------------------- */

/* Exponents over the base quantities; the radian is kept as its own base so
 * that angles and per-angle values are told apart. */
enum { B_KG, B_M, B_S, B_A, B_RAD, B_K, B_COUNT };

typedef struct dimv {
    int e[B_COUNT];
} dimv;

#define DV(kg, m, s, a, rad) { { kg, m, s, a, rad, 0 } }
#define DVK(k) { { 0, 0, 0, 0, 0, k } }  /* kelvin^k: temperature steps  */

static const dimv DV_ONE = DV(0, 0, 0, 0, 0);

static int dimv_eq(dimv a, dimv b)
{
    return memcmp(a.e, b.e, sizeof a.e) == 0;
}

/* A and B equal in every base but the radian. */
static int dimv_eq_but_rad(dimv a, dimv b)
{
    for (int i = 0; i < B_RAD; i++)
        if (a.e[i] != b.e[i])
            return 0;
    return 1;
}

static dimv dimv_neg(dimv a)
{
    for (int i = 0; i < B_COUNT; i++)
        a.e[i] = -a.e[i];
    return a;
}

/* What each units_dim is, with the names, SI units and examples the
 * messages use.  rad_alt: another accepted radian exponent (SI takes rad as
 * 1, so "V s" is a fine back-EMF constant); 99 means none. */
typedef struct dim_info {
    dimv d;
    int rad_alt;
    int reciprocal_ok;     /* the exact reciprocal is accepted and inverted */
    const char *name;      /* "resistance"                                   */
    const char *si;        /* "ohm"                                          */
    const char *expected;  /* "ohm, e.g. \"4.09 ohm\""                       */
} dim_info;

static const dim_info dims[DIM_COUNT] = {
    [DIM_NONE]         = { DV(0, 0, 0, 0, 0), 99, 0, "plain number", "",
                           "a plain number or %, e.g. \"0.85\" or \"85 %\"" },
    [DIM_RESISTANCE]   = { DV(1, 2, -3, -2, 0), 99, 0, "resistance", "ohm",
                           "ohm, e.g. \"4.09 ohm\"" },
    [DIM_INDUCTANCE]   = { DV(1, 2, -2, -2, 0), 99, 0, "inductance", "H",
                           "H, e.g. \"180 uH\"" },
    [DIM_BACK_EMF]     = { DV(1, 2, -2, -1, -1), 0, 1, "back-EMF constant", "V s/rad",
                           "V s/rad, e.g. \"1.68 mV/rpm\" or \"827 rpm/V\"" },
    [DIM_TORQUE_CONST] = { DV(1, 2, -2, -1, 0), -1, 1, "torque constant", "N m/A",
                           "N m/A, e.g. \"16 mNm/A\" or \"0.087 A/mNm\"" },
    [DIM_INERTIA]      = { DV(1, 2, 0, 0, 0), 99, 0, "inertia", "kg m^2",
                           "kg m^2, e.g. \"3.8 gcm^2\"" },
    [DIM_VISCOUS]      = { DV(1, 2, -1, 0, -1), 0, 0, "viscous friction", "N m s/rad",
                           "N m s/rad, e.g. \"3.77e-7 N m s/rad\" or \"0.001 mNm/rpm\"" },
    [DIM_TORQUE]       = { DV(1, 2, -2, 0, 0), 99, 0, "torque", "N m",
                           "N m, e.g. \"0.08 mNm\"" },
    [DIM_STIFFNESS]    = { DV(1, 2, -2, 0, -1), 0, 0, "stiffness", "N m/rad",
                           "N m/rad, e.g. \"0.15 N m/rad\"" },
    [DIM_ANGLE]        = { DV(0, 0, 0, 0, 1), 99, 0, "angle", "rad",
                           "deg or rad, e.g. \"90 deg\"" },
    [DIM_TIME]         = { DV(0, 0, 1, 0, 0), 99, 0, "time", "s",
                           "s, e.g. \"600 s\"" },
    [DIM_MASS]         = { DV(1, 0, 0, 0, 0), 99, 0, "mass", "kg",
                           "kg, e.g. \"18 g\"" },
    [DIM_SPEED]        = { DV(0, 0, -1, 0, 1), 99, 0, "speed", "rad/s", /* 1/s: rad or rev? refused */
                           "rad/s, e.g. \"1000 rpm\"" },
    [DIM_CURRENT]      = { DV(0, 0, 0, 1, 0), 99, 0, "current", "A",
                           "A, e.g. \"100 mA\"" },
    [DIM_VOLTAGE]      = { DV(1, 2, -3, -1, 0), 99, 0, "voltage", "V",
                           "V, e.g. \"12 V\"" },
    [DIM_ENERGY]       = { DV(1, 2, -2, 0, 0), 99, 0, "energy", "J",
                           "J, e.g. \"5 mJ\"" },
    /* the absolute temperature is parsed apart (parse_temperature: the
       Celsius scale has an offset); as a product it is a kelvin step */
    [DIM_TEMPERATURE]  = { DVK(1), 99, 0, "temperature", "K",
                           "C or K, e.g. \"-40 C\" or \"233.15 K\"" },
    [DIM_TEMPCO]       = { DVK(-1), 99, 0, "temperature coefficient", "1/K",
                           "1/K, e.g. \"0.00393 /K\" or \"50 ppm/K\"" },
    [DIM_LENGTH]       = { DV(0, 1, 0, 0, 0), 99, 0, "length", "m",
                           "m, e.g. \"0.6 m\" or \"4 mm\"" },
    [DIM_ACCELERATION] = { DV(0, 1, -2, 0, 0), 99, 0, "acceleration", "m/s^2",
                           "m/s^2, e.g. \"9.81 m/s^2\"" },
    [DIM_DENSITY]      = { DV(1, -3, 0, 0, 0), 99, 0, "density", "kg/m^3",
                           "kg/m^3, e.g. \"1.2 kg/m^3\"" },
    [DIM_FORCE]        = { DV(1, 1, -2, 0, 0), 99, 0, "force", "N",
                           "N, e.g. \"0.5 N\"" },
};

/* Names of dimensions that are no setting's but that a mistyped value may
 * have, so that the message can say what the user wrote. */
static const struct { dimv d; const char *name; } other_dims[] = {
    { DV(-1, -2, 2, 1, 1), "speed constant" },
    { DV(-1, -2, 2, 1, 0), "current constant" },
    { DV(1, 2, -1, 0, 0), "viscous friction" },
    { DV(0, 0, -1, 0, 0), "frequency" },
    { DV(1, 2, -3, 0, 0), "power" },
    { DV(0, 2, 0, 0, 0), "area" },
};

const char *units_si_name(units_dim dim)
{
    return (dim >= 0 && dim < DIM_COUNT) ? dims[dim].si : "?";
}

const char *units_dim_name(units_dim dim)
{
    return (dim >= 0 && dim < DIM_COUNT) ? dims[dim].name : "?";
}

static const char *article(const char *noun)
{
    return strchr("aeiou", noun[0]) ? "an" : "a";
}

/* Describe dimension D as "a resistance" or "of dimension kg s^-1". */
static void describe(dimv d, char *buf, size_t len)
{
    for (int i = 0; i < DIM_COUNT; i++)
        if (dimv_eq(d, dims[i].d)) {
            snprintf(buf, len, "%s %s", article(dims[i].name), dims[i].name);
            return;
        }
    for (size_t i = 0; i < sizeof other_dims / sizeof other_dims[0]; i++)
        if (dimv_eq(d, other_dims[i].d)) {
            snprintf(buf, len, "%s %s", article(other_dims[i].name), other_dims[i].name);
            return;
        }
    static const char *const base[B_COUNT] = { "kg", "m", "s", "A", "rad", "K" };
    size_t n = (size_t)snprintf(buf, len, "of dimension");
    for (int i = 0; i < B_COUNT && n < len; i++) {
        if (d.e[i] == 0)
            continue;
        if (d.e[i] == 1)
            n += (size_t)snprintf(buf + n, len - n, " %s", base[i]);
        else
            n += (size_t)snprintf(buf + n, len - n, " %s^%d", base[i], d.e[i]);
    }
}

/* ---- atoms --------------------------------------------------------------- */

/* An atom is the letters between separators: a base unit with an optional
 * SI prefix, or a datasheet compound.  A compound such as "gcm" = g * cm has
 * a part the exponent does not raise (pre: "g") and one it does (base: "cm"),
 * since "gcm^2" means g cm^2; a prefix goes on the pre part ("mNm" = mN m). */
typedef struct atom {
    const char *name;
    double pre_f;
    dimv pre_d;
    double f;
    dimv d;
    int prefixable;
} atom;

#define OZF 0.27801385095378125 /* N: one ounce-force                         */
#define INCH 0.0254             /* m                                           */

#define D_OHM DV(1, 2, -3, -2, 0)
#define D_V DV(1, 2, -3, -1, 0)
#define D_H DV(1, 2, -2, -2, 0)
#define D_N DV(1, 1, -2, 0, 0)
#define D_J DV(1, 2, -2, 0, 0)
#define D_W DV(1, 2, -3, 0, 0)
#define D_KG DV(1, 0, 0, 0, 0)
#define D_M DV(0, 1, 0, 0, 0)
#define D_S DV(0, 0, 1, 0, 0)
#define D_A DV(0, 0, 0, 1, 0)
#define D_RAD DV(0, 0, 0, 0, 1)
#define D_RADPS DV(0, 0, -1, 0, 1)
#define D_0 DV(0, 0, 0, 0, 0)
#define D_K DVK(1)

#define SIMPLE(n, f, d, p) { n, 1.0, D_0, f, d, p }

static const atom atoms[] = {
    SIMPLE("ohm", 1.0, D_OHM, 1),
    SIMPLE("ohms", 1.0, D_OHM, 1),
    SIMPLE("Ohm", 1.0, D_OHM, 1),
    SIMPLE("Ohms", 1.0, D_OHM, 1),
    SIMPLE("\xCE\xA9", 1.0, D_OHM, 1),      /* U+03A9 Greek capital omega */
    SIMPLE("\xE2\x84\xA6", 1.0, D_OHM, 1),  /* U+2126 ohm sign            */
    SIMPLE("V", 1.0, D_V, 1),
    SIMPLE("A", 1.0, D_A, 1),
    SIMPLE("H", 1.0, D_H, 1),
    SIMPLE("N", 1.0, D_N, 1),
    SIMPLE("W", 1.0, D_W, 1),
    SIMPLE("J", 1.0, D_J, 1),
    SIMPLE("m", 1.0, D_M, 1),
    SIMPLE("g", 1e-3, D_KG, 1),
    SIMPLE("kg", 1.0, D_KG, 0),
    SIMPLE("s", 1.0, D_S, 1),
    SIMPLE("min", 60.0, D_S, 0),
    SIMPLE("rad", 1.0, D_RAD, 1),
    SIMPLE("deg", UNITS_DEG, D_RAD, 0),
    SIMPLE("\xC2\xB0", UNITS_DEG, D_RAD, 0), /* U+00B0 degree sign */
    SIMPLE("rev", 2.0 * UNITS_PI, D_RAD, 0),
    SIMPLE("rpm", UNITS_RPM, D_RADPS, 1),    /* krpm */
    SIMPLE("%", 0.01, D_0, 0),
    SIMPLE("ppm", 1e-6, D_0, 0),
    /* kelvin steps (a temperature coefficient's "/K"; "C" and "degC" as
       steps are the same size); an absolute Celsius temperature is not a
       product and is parsed by parse_temperature */
    SIMPLE("K", 1.0, D_K, 0),
    SIMPLE("C", 1.0, D_K, 0),
    SIMPLE("degC", 1.0, D_K, 0),
    SIMPLE("\xE2\x84\x83", 1.0, D_K, 0),  /* U+2103 degree Celsius sign */
    SIMPLE("\xC2\xB0" "C", 1.0, D_K, 0),   /* U+00B0 and C               */
    SIMPLE("in", INCH, D_M, 0),
    SIMPLE("oz", OZF, D_N, 0),               /* ounce-force: "oz-in" = oz * in */
    SIMPLE("ozf", OZF, D_N, 0),
    { "ozin", OZF, D_N, INCH, D_M, 0 },
    { "Nm", 1.0, D_N, 1.0, D_M, 1 },
    { "Nms", 1.0, D_J, 1.0, D_S, 1 },
    { "gcm", 1e-3, D_KG, 1e-2, D_M, 0 },
    { "kgm", 1.0, D_KG, 1.0, D_M, 0 },
};

/* "min" with exponent -1 ("min-1", "min^-1", "min⁻¹") is how FAULHABER and
 * DIN write revolutions per minute; SI would read it as 1/(60 s), which is
 * 2*pi off for a speed.  It is taken as rpm. */
static const atom atom_rpm = SIMPLE("rpm", UNITS_RPM, D_RADPS, 0);

static const struct { const char *s; double f; } prefixes[] = {
    { "p", 1e-12 }, { "n", 1e-9 }, { "u", 1e-6 },
    { "\xC2\xB5", 1e-6 },   /* U+00B5 micro sign */
    { "\xCE\xBC", 1e-6 },   /* U+03BC Greek mu   */
    { "m", 1e-3 }, { "c", 1e-2 }, { "k", 1e3 }, { "M", 1e6 },
};

static const atom *atom_exact(const char *s, size_t n)
{
    for (size_t i = 0; i < sizeof atoms / sizeof atoms[0]; i++)
        if (strlen(atoms[i].name) == n && memcmp(atoms[i].name, s, n) == 0)
            return &atoms[i];
    return NULL;
}

/* Look up S[0..N) as an atom, possibly with a prefix (*PF, 1 if none). */
static const atom *atom_find(const char *s, size_t n, double *pf)
{
    const atom *a = atom_exact(s, n);
    *pf = 1.0;
    if (a)
        return a;
    for (size_t i = 0; i < sizeof prefixes / sizeof prefixes[0]; i++) {
        size_t pl = strlen(prefixes[i].s);
        if (pl < n && memcmp(s, prefixes[i].s, pl) == 0) {
            a = atom_exact(s + pl, n - pl);
            if (a && a->prefixable) {
                *pf = prefixes[i].f;
                return a;
            }
        }
    }
    return NULL;
}

/* ---- lexing helpers ------------------------------------------------------ */

/* Length of a space at S (ASCII blank, no-break, thin or narrow no-break
 * space), or 0. */
static size_t space_len(const char *s)
{
    if (*s == ' ' || *s == '\t')
        return 1;
    if (strncmp(s, "\xC2\xA0", 2) == 0)                 /* U+00A0 */
        return 2;
    if (strncmp(s, "\xE2\x80\x89", 3) == 0 ||           /* U+2009 thin space */
        strncmp(s, "\xE2\x80\xAF", 3) == 0)             /* U+202F */
        return 3;
    return 0;
}

static const char *skip_spaces(const char *s)
{
    size_t n;
    while ((n = space_len(s)) > 0)
        s += n;
    return s;
}

/* Length of a minus sign at S ('-' or U+2212), or 0. */
static size_t minus_len(const char *s)
{
    if (*s == '-')
        return 1;
    if (strncmp(s, "\xE2\x88\x92", 3) == 0)
        return 3;
    return 0;
}

/* A superscript digit at S: its value, and its length in *LEN; -1 if none. */
static int superscript_digit(const char *s, size_t *len)
{
    const unsigned char *u = (const unsigned char *)s;
    if (u[0] == 0xC2 && (u[1] == 0xB2 || u[1] == 0xB3 || u[1] == 0xB9)) {
        *len = 2;
        return u[1] == 0xB2 ? 2 : u[1] == 0xB3 ? 3 : 1;
    }
    if (u[0] == 0xE2 && u[1] == 0x81 && (u[2] == 0xB0 || (u[2] >= 0xB4 && u[2] <= 0xB9))) {
        *len = 3;
        return u[2] == 0xB0 ? 0 : u[2] - 0xB0;
    }
    return -1;
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int is_letter(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}

/* Length of a letter-like character at S (ASCII letter, micro, mu, omega,
 * ohm sign), or 0.  These make up an atom's name. */
static size_t letter_len(const char *s)
{
    if (is_letter(*s))
        return 1;
    if (strncmp(s, "\xC2\xB5", 2) == 0 || strncmp(s, "\xCE\xBC", 2) == 0 ||
        strncmp(s, "\xCE\xA9", 2) == 0)
        return 2;
    if (strncmp(s, "\xE2\x84\xA6", 3) == 0)
        return 3;
    return 0;
}

/* Length of a product separator at S other than a space ('*', '.', '-',
 * U+00B7 middle dot, U+22C5 dot operator), or 0. */
static size_t product_sep_len(const char *s)
{
    if (*s == '*' || *s == '.' || *s == '-')
        return 1;
    if (strncmp(s, "\xC2\xB7", 2) == 0)
        return 2;
    if (strncmp(s, "\xE2\x8B\x85", 3) == 0)
        return 3;
    return 0;
}

/* Digits at *PP, ASCII or superscript (not mixed): value into *V.  Returns
 * the number of digits read (0: none); *PP advances. */
static int read_digits(const char **pp, int *v)
{
    const char *p = *pp;
    size_t n;
    int count = 0, d;
    *v = 0;
    if (is_digit(*p)) {
        while (is_digit(*p) && count < 3) {
            *v = *v * 10 + (*p++ - '0');
            count++;
        }
    } else {
        while ((d = superscript_digit(p, &n)) >= 0 && count < 3) {
            *v = *v * 10 + d;
            p += n;
            count++;
        }
    }
    *pp = p;
    return count;
}

/* An integer exponent after an atom: "^2", "^-1", "2", "-1" (a '-' directly
 * followed by a digit, as in "min-1"), "²", "⁻¹", "-¹".  Returns 1 and
 * advances *PP when there is one, 0 when there is none, -1 when it is
 * malformed or absurdly large. */
static int parse_exponent(const char **pp, int *exp)
{
    const char *p = *pp;
    int neg = 0, v = 0;
    size_t n, sn;
    if (*p == '^') {
        p++;
        if ((n = minus_len(p)) > 0) {
            neg = 1;
            p += n;
        } else if (*p == '+') {
            p++;
        }
    } else if ((n = minus_len(p)) > 0 && (is_digit(p[n]) || superscript_digit(p + n, &sn) >= 0)) {
        neg = 1;
        p += n;
    } else if (strncmp(p, "\xE2\x81\xBB", 3) == 0) { /* U+207B superscript minus */
        neg = 1;
        p += 3;
    } else if (!is_digit(*p) && superscript_digit(p, &sn) < 0) {
        return 0;
    }
    int count = read_digits(&p, &v);
    if (count == 0 || count > 2 || is_digit(*p) || superscript_digit(p, &sn) >= 0)
        return -1;
    *exp = neg ? -v : v;
    *pp = p;
    return 1;
}

/* ---- unit expressions ---------------------------------------------------- */

typedef struct qty {
    double f;   /* SI value of one of this unit */
    dimv d;
} qty;

/* F * X^E for an integer E, by repeated multiplication (exact for the
 * small exponents units have, and the same operations every time). */
static double mul_pow(double f, double x, int e)
{
    for (; e > 0; e--)
        f *= x;
    for (; e < 0; e++)
        f /= x;
    return f;
}

/* Why a unit expression failed. */
typedef enum unit_error { UE_UNKNOWN, UE_EXPONENT, UE_PAREN, UE_DANGLING } unit_error;

/* Parse a product/quotient of atoms up to the end of the string or, at
 * DEPTH > 0, a ')'.  Everything after a '/' (at this level) is in the
 * denominator.  On error *BAD points at the offending text, *WHY says why. */
static int parse_product(const char **pp, int depth, qty *out, const char **bad, unit_error *why)
{
    const char *p = skip_spaces(*pp);
    qty q = { 1.0, DV_ONE };
    int sign = 1, need_term = 1;

    for (;;) {
        size_t n;
        if (need_term) {
            if (*p == '(') {
                const char *open = p;
                qty sub;
                p++;
                if (depth >= 4) {
                    *bad = open;
                    *why = UE_PAREN;
                    return -1;
                }
                if (parse_product(&p, depth + 1, &sub, bad, why) != 0)
                    return -1;
                if (*p != ')') {
                    *bad = open;
                    *why = UE_PAREN;
                    return -1;
                }
                p++;
                q.f = sign > 0 ? q.f * sub.f : q.f / sub.f;
                for (int i = 0; i < B_COUNT; i++)
                    q.d.e[i] += sign * sub.d.e[i];
            } else {
                const char *start = p;
                const atom *a;
                double pf;
                int exp = 1;
                if (*p == '%') {
                    p++;
                } else if (strncmp(p, "\xC2\xB0" "C", 3) == 0) {
                    p += 3;                          /* "°C": a kelvin step */
                } else if (strncmp(p, "\xC2\xB0", 2) == 0) {
                    p += 2;
                } else if (strncmp(p, "\xE2\x84\x83", 3) == 0) {
                    p += 3;
                } else {
                    while ((n = letter_len(p)) > 0)
                        p += n;
                }
                if (p == start) {
                    *bad = start;
                    *why = *p == ')' ? UE_PAREN : UE_UNKNOWN;
                    return -1;
                }
                a = atom_find(start, (size_t)(p - start), &pf);
                if (!a) {
                    *bad = start;
                    *why = UE_UNKNOWN;
                    return -1;
                }
                if (parse_exponent(&p, &exp) < 0) {
                    *bad = start;
                    *why = UE_EXPONENT;
                    return -1;
                }
                if (a == atom_exact("min", 3) && exp == -1) {
                    a = &atom_rpm;
                    exp = 1;
                }
                double pre = a->pre_f, base = a->f;
                int compound = !dimv_eq(a->pre_d, DV_ONE);
                if (compound)
                    pre *= pf;
                else
                    base *= pf;
                q.f = mul_pow(q.f, pre, sign);
                q.f = mul_pow(q.f, base, sign * exp);
                for (int i = 0; i < B_COUNT; i++)
                    q.d.e[i] += sign * (a->pre_d.e[i] + exp * a->d.e[i]);
            }
            need_term = 0;
            continue;
        }
        /* After a term: separators, '/', ')' or the end. */
        const char *sep = p;
        p = skip_spaces(p);
        if (*p == '\0' || *p == ')') {
            if (*p == ')' && depth == 0) {
                *bad = p;
                *why = UE_PAREN;
                return -1;
            }
            break;
        }
        if (*p == '/') {
            sign = -1;
            p = skip_spaces(p + 1);
        } else if ((n = product_sep_len(p)) > 0) {
            p = skip_spaces(p + n);
        } else if (p == sep) {
            /* two terms with nothing between them ("V(", "m^2^2") */
            *bad = p;
            *why = *p == '(' ? UE_PAREN : *p == '^' ? UE_EXPONENT : UE_UNKNOWN;
            return -1;
        }
        need_term = 1;
        if (*p == '\0' || *p == ')') {
            *bad = sep;
            *why = UE_DANGLING;
            return -1;
        }
    }
    *pp = p;
    *out = q;
    return 0;
}

/* ---- numbers ------------------------------------------------------------- */

/* strtod of S, which uses '.', whatever LC_NUMERIC says (the curses front
 * end may have set a locale with a decimal comma). */
static double strtod_c(const char *s)
{
    const char *dp = localeconv()->decimal_point;
    if (dp[0] == '.' && dp[1] == '\0')
        return strtod(s, NULL);
    char buf[96];
    size_t o = 0, dl = strlen(dp);
    for (; *s && o + dl + 1 < sizeof buf; s++) {
        if (*s == '.') {
            memcpy(buf + o, dp, dl);
            o += dl;
        } else {
            buf[o++] = *s;
        }
    }
    buf[o] = '\0';
    return strtod(buf, NULL);
}

void units_format_c(double v, int prec, char *buf, size_t len)
{
    snprintf(buf, len, "%.*g", prec, v);
    const char *dp = localeconv()->decimal_point;
    if (dp[0] == '.' && dp[1] == '\0')
        return;
    char *at = strstr(buf, dp);
    if (at) {
        size_t dl = strlen(dp);
        *at = '.';
        memmove(at + 1, at + dl, strlen(at + dl) + 1);
    }
}

void units_format_roundtrip(double v, char *buf, size_t len)
{
    char tmp[64];
    /* the fewest significant digits that read back (17 always do), but
     * never so few that %g turns a whole number below 1e15 into an
     * exponent ("20", not "2e+01") */
    int lead = isfinite(v) && fabs(v) >= 1.0 && fabs(v) < 1e15 ? (int)floor(log10(fabs(v))) + 1 : 1;
    for (int p = 1; p <= 17; p++) {
        units_format_c(v, p > lead ? p : lead, tmp, sizeof tmp);
        double back = strtod_c(tmp);
        if (!isfinite(v) || memcmp(&back, &v, sizeof v) == 0)
            break;
    }
    snprintf(buf, len, "%s", tmp);
}

/* Read the number at the start of TEXT into *V; *REST is what follows.
 * Accepts a sign, digit groups separated by single spaces ("10 600"), a
 * decimal point or comma and an exponent.  Returns 0, or -1 + message. */
static int parse_number(const char *text, double *v, const char **rest, char *err, size_t errlen)
{
    const char *p = skip_spaces(text);
    char buf[72];
    size_t o = 0, n;
    int digits = 0;

#define PUT(c) do { if (o + 1 >= sizeof buf) goto too_long; buf[o++] = (c); } while (0)
    if ((n = minus_len(p)) > 0) {
        PUT('-');
        p += n;
    } else if (*p == '+') {
        p++;
    }
    {
        const char *w = skip_spaces(p);
        if ((strncmp(w, "nan", 3) == 0 || strncmp(w, "NaN", 3) == 0 || strncmp(w, "NAN", 3) == 0 ||
             strncmp(w, "inf", 3) == 0 || strncmp(w, "Inf", 3) == 0 || strncmp(w, "INF", 3) == 0)) {
            snprintf(err, errlen, "\"%.40s\" is not a finite number", skip_spaces(text));
            return -1;
        }
    }
    while (is_digit(*p)) {
        PUT(*p++);
        digits++;
        /* A digit-group space: one space and then exactly three digits. */
        if ((n = space_len(p)) > 0 && is_digit(p[n]) && is_digit(p[n + 1]) && is_digit(p[n + 2]) &&
            !is_digit(p[n + 3]))
            p += n;
    }
    if (*p == '.' || *p == ',') {
        PUT('.');
        p++;
        while (is_digit(*p)) {
            PUT(*p++);
            digits++;
        }
    }
    if (digits == 0) {
        if (*skip_spaces(text) == '\0')
            snprintf(err, errlen, "empty value");
        else
            snprintf(err, errlen, "\"%.40s\" is not a number", skip_spaces(text));
        return -1;
    }
    if ((*p == 'e' || *p == 'E')) {
        const char *q = p + 1;
        int neg = 0;
        if ((n = minus_len(q)) > 0) {
            neg = 1;
            q += n;
        } else if (*q == '+') {
            q++;
        }
        if (is_digit(*q)) {
            PUT('e');
            if (neg)
                PUT('-');
            while (is_digit(*q))
                PUT(*q++);
            p = q;
        }
    }
#undef PUT
    buf[o] = '\0';
    /* "1.2.3", "1,2,3": a number directly followed by more number text */
    if (is_digit(*p) || ((*p == '.' || *p == ',') && is_digit(p[1]))) {
        snprintf(err, errlen, "\"%.40s\" is not a number", skip_spaces(text));
        return -1;
    }
    *v = strtod_c(buf);
    if (!isfinite(*v)) {
        snprintf(err, errlen, "\"%.40s\" is not a finite number", skip_spaces(text));
        return -1;
    }
    *rest = p;
    return 0;
too_long:
    snprintf(err, errlen, "\"%.40s...\" is too long a number", skip_spaces(text));
    return -1;
}

/* ---- the dimension check ------------------------------------------------- */

/* 1: D is what DIM accepts; -1: D is its accepted reciprocal; 0: neither. */
static int dim_match(units_dim dim, dimv d)
{
    const dim_info *di = &dims[dim];
    dimv want = di->d;
    if (dimv_eq(d, want))
        return 1;
    if (di->rad_alt != 99 && dimv_eq_but_rad(d, want) && d.e[B_RAD] == di->rad_alt)
        return 1;
    if (di->reciprocal_ok) {
        dimv r = dimv_neg(d);
        if (dimv_eq(r, want) || (dimv_eq_but_rad(r, want) && r.e[B_RAD] == di->rad_alt))
            return -1;
    }
    return 0;
}

static void trim_copy(const char *s, char *buf, size_t len)
{
    s = skip_spaces(s);
    size_t n = strlen(s);
    while (n > 0 && (s[n - 1] == ' ' || s[n - 1] == '\t'))
        n--;
    if (n >= len)
        n = len - 1;
    memcpy(buf, s, n);
    buf[n] = '\0';
}

/* The scale of an absolute temperature's unit U (trimmed): 1 for kelvin,
 * 2 for Celsius ("C", "degC", "deg C", "°C", "° C", "℃"), 0 for neither. */
static int temperature_scale(const char *u)
{
    static const char *const celsius[] = { "C", "degC", "deg C", "\xC2\xB0" "C", "\xC2\xB0 C",
                                           "\xE2\x84\x83", "celsius", "Celsius", NULL };
    if (strcmp(u, "K") == 0 || strcmp(u, "kelvin") == 0)
        return 1;
    for (int i = 0; celsius[i]; i++)
        if (strcmp(u, celsius[i]) == 0)
            return 2;
    return 0;
}

/* TEXT as a temperature: in kelvin into *SI, or, with DELTA, as a step
 * (no Celsius offset).  T_K = t_C + 273.15 (the Celsius scale's definition). */
static int parse_temperature(const char *text, int delta, double *si, char *err, size_t errlen)
{
    char shown[64], unit[64];
    const char *rest;
    double v;
    trim_copy(text ? text : "", shown, sizeof shown);
    if (parse_number(text ? text : "", &v, &rest, err, errlen) != 0)
        return -1;
    trim_copy(rest, unit, sizeof unit);
    if (!unit[0]) {
        snprintf(err, errlen, "\"%s\" is a plain number: a temperature needs a unit: C or K "
                 "(write \"%.6g C\" or \"%.6g K\")", shown, v, v);
        return -1;
    }
    int scale = temperature_scale(unit);
    if (!scale) {
        snprintf(err, errlen, "\"%s\" is not a temperature (expected %s)", shown, dims[DIM_TEMPERATURE].expected);
        return -1;
    }
    double x = (scale == 2 && !delta) ? v + UNITS_CELSIUS_ZERO : v;
    if (!delta && !(x >= 0.0)) {
        snprintf(err, errlen, "\"%s\" is below absolute zero", shown);
        return -1;
    }
    *si = x + 0.0;
    return 0;
}

int units_parse_delta(const char *text, units_dim dim, double *si, char *err, size_t errlen)
{
    if (dim == DIM_TEMPERATURE)
        return parse_temperature(text, 1, si, err, errlen);
    return units_parse(text, dim, si, err, errlen);
}

int units_parse(const char *text, units_dim dim, double *si, char *err, size_t errlen)
{
    char shown[64], unit[64];
    const char *rest, *p, *bad = NULL;
    unit_error why = UE_UNKNOWN;
    double v;
    qty q;

    if (dim < 0 || dim >= DIM_COUNT) {
        snprintf(err, errlen, "internal error: unknown dimension");
        return -1;
    }
    if (!text)
        text = "";
    if (dim == DIM_TEMPERATURE)
        return parse_temperature(text, 0, si, err, errlen);
    trim_copy(text, shown, sizeof shown);
    if (parse_number(text, &v, &rest, err, errlen) != 0)
        return -1;
    p = skip_spaces(rest);
    if (*p == '\0')
        return units_accept_bare(v, dim, si, err, errlen);
    /* "/K" and "1/K": a unit that is all denominator */
    int per = 0;
    if (*p == '/') {
        per = 1;
        p++;
    } else if (p[0] == '1' && skip_spaces(p + 1)[0] == '/') {
        per = 1;
        p = skip_spaces(p + 1) + 1;
    }

    trim_copy(p, unit, sizeof unit);
    if (parse_product(&p, 0, &q, &bad, &why) != 0) {
        const char *u = skip_spaces(rest);
        char tail[40];
        trim_copy(bad, tail, sizeof tail);
        switch (why) {
        case UE_UNKNOWN:
            if (bad == u)
                snprintf(err, errlen, "unknown unit \"%s\"", unit);
            else
                snprintf(err, errlen, "unknown unit \"%s\" (at \"%s\")", unit, tail);
            break;
        case UE_EXPONENT:
            snprintf(err, errlen, "bad exponent in unit \"%s\" (at \"%s\"; write e.g. \"m^2\" or \"min^-1\")",
                     unit, tail);
            break;
        case UE_PAREN:
            snprintf(err, errlen, "unbalanced parentheses in unit \"%s\"", unit);
            break;
        case UE_DANGLING:
            snprintf(err, errlen, "unit \"%s\" ends in an operator", unit);
            break;
        }
        return -1;
    }
    if (per) {
        q.f = 1.0 / q.f;
        q.d = dimv_neg(q.d);
    }

    int m = dim_match(dim, q.d);
    if (m == 0) {
        char what[64];
        describe(q.d, what, sizeof what);
        if (dim == DIM_ANGLE && dimv_eq(q.d, DV_ONE))
            snprintf(err, errlen, "\"%s\" is a plain number: an angle needs a unit: deg or rad", shown);
        else
            snprintf(err, errlen, "\"%s\" is %s, not %s %s (expected %s)", shown, what,
                     article(dims[dim].name), dims[dim].name, dims[dim].expected);
        return -1;
    }
    double x = v * q.f;
    if (m < 0) {
        /* A speed constant (rpm/V) or current constant (A/mNm): k = 1/x. */
        if (x == 0.0) {
            snprintf(err, errlen, "\"%s\": a %s of 0 cannot be inverted into %s %s", shown,
                     dim == DIM_BACK_EMF ? "speed constant" : "current constant",
                     article(dims[dim].name), dims[dim].name);
            return -1;
        }
        x = 1.0 / x;
    }
    if (!isfinite(x)) {
        snprintf(err, errlen, "\"%s\" is not a finite number in SI", shown);
        return -1;
    }
    *si = x;
    return 0;
}

int units_accept_bare(double value, units_dim dim, double *si, char *err, size_t errlen)
{
    if (dim < 0 || dim >= DIM_COUNT) {
        snprintf(err, errlen, "internal error: unknown dimension");
        return -1;
    }
    if (!isfinite(value)) {
        snprintf(err, errlen, "%g is not a finite number", value);
        return -1;
    }
    if (dim == DIM_TEMPERATURE) {
        snprintf(err, errlen, "a temperature needs a unit: C or K (write \"%.6g C\" or \"%.6g K\")",
                 value, value);
        return -1;
    }
    if (dim == DIM_ANGLE) {
        snprintf(err, errlen, "an angle needs a unit: deg or rad (write \"%.6g deg\" or \"%.6g rad\")",
                 value, value);
        return -1;
    }
    *si = value;
    return 0;
}

void units_compact_exponent(char *t)
{
    char *x = strchr(t, 'e');
    if (!x)
        return;
    char *p = x + 1, *q = x + 1;
    if (*p == '+')
        p++;
    else if (*p == '-')
        *q++ = *p++;
    while (*p == '0' && p[1])
        p++;
    memmove(q, p, strlen(p) + 1);
}

/* ---- the shortest decimal in a unit ------------------------------------- */

int units_sig_digits(const char *num)
{
    int n = 0, lead = 1;
    for (const char *p = num; *p && *p != 'e' && *p != 'E'; p++) {
        if (*p < '0' || *p > '9')
            continue;
        if (lead && *p == '0')
            continue;
        lead = 0;
        n++;
    }
    return n ? n : 1;
}

void units_number_in(double si, units_dim dim, const char *unit, int delta, char *buf, size_t len)
{
    char text[160], err[256], num[64];
    double back;
    buf[0] = '\0';
    double f = 1.0, zero = 0.0;
    if (unit[0]) {
        snprintf(text, sizeof text, "1 %s", unit);
        if (units_parse_delta(text, dim, &f, err, sizeof err) != 0 || !(f != 0))
            return;
        /* an absolute temperature's unit has a zero too: "-40 C" */
        if (dim == DIM_TEMPERATURE && !delta) {
            snprintf(text, sizeof text, "0 %s", unit);
            if (units_parse(text, dim, &zero, err, sizeof err) != 0)
                return;
            snprintf(text, sizeof text, "1 %s", unit);
            if (units_parse(text, dim, &f, err, sizeof err) != 0)
                return;
            f -= zero;
        }
    }
    double x = (si - zero) / f;
    /* from as many digits as the integer part has: "180", not "1.8e+02" */
    int p0 = fabs(x) >= 1 && fabs(x) < 1e17 ? (int)floor(log10(fabs(x))) + 1 : 1;
    for (int p = p0; p <= 17; p++) {
        units_format_c(x, p, num, sizeof num);
        if (unit[0])
            snprintf(text, sizeof text, "%s %s", num, unit);
        else
            snprintf(text, sizeof text, "%s", num);
        int rc = delta ? units_parse_delta(text, dim, &back, err, sizeof err)
                       : units_parse(text, dim, &back, err, sizeof err);
        if (rc == 0 && memcmp(&back, &si, sizeof si) == 0) {
            units_compact_exponent(num);
            snprintf(buf, len, "%s", num);
            return;
        }
    }
}

int units_clean_number(double si, units_dim dim, const char *display, int delta, char *unit, size_t ulen,
                        char *num, size_t nlen)
{
    units_number_in(si, dim, unit, delta, num, nlen);
    if (num[0] && units_sig_digits(num) <= UNITS_CLEAN_DIGITS)
        return 0;
    const char *alt[] = { display, units_si_name(dim), dim == DIM_ANGLE ? "deg" : dim == DIM_TEMPERATURE ? "C" : "",
                          dim == DIM_ANGLE ? "rad" : dim == DIM_TEMPERATURE ? "K" : "" };
    for (size_t k = 0; k < sizeof alt / sizeof alt[0]; k++) {
        char n2[64];
        if (!alt[k][0] || strcmp(alt[k], unit) == 0)
            continue;
        units_number_in(si, dim, alt[k], delta, n2, sizeof n2);
        if (n2[0] && units_sig_digits(n2) <= UNITS_CLEAN_DIGITS) {
            snprintf(unit, ulen, "%s", alt[k]);
            snprintf(num, nlen, "%s", n2);
            return 0;
        }
    }
    if (num[0])
        return 0;
    for (size_t k = 0; k < sizeof alt / sizeof alt[0]; k++) {
        if (!alt[k][0])
            continue;
        units_number_in(si, dim, alt[k], delta, num, nlen);
        if (num[0]) {
            snprintf(unit, ulen, "%s", alt[k]);
            return 0;
        }
    }
    return -1;
}
