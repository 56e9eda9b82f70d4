/* SPDX-License-Identifier: MIT */
/* units: parse a value as datasheets print it ("4.09 ohm", "1.68 mV/rpm",
 * "3.8 gcm^2", "827 rpm/V") into SI for a given physical dimension.
 *
 * A unit expression is a product/quotient of atoms (prefix + base unit, or a
 * datasheet compound such as "mNm", "gcm", "oz-in"), each with an optional
 * integer exponent ("^2", "²", "^-1", "-1" after "min").  Its dimension is a
 * vector of exponents over kg, m, s, A and rad; it must match the key's
 * dimension.  The radian is kept as a dimension so that a bare angle or an
 * angle in the wrong place is caught, but a per-radian unit may also be given
 * without "/rad" (SI treats rad as 1): "V s" is accepted for V s/rad.
 */
#ifndef DEPLOYSIM_UNITS_H
#define DEPLOYSIM_UNITS_H

#include <stddef.h>

/* The physical dimension a setting is measured in; SI unit in the comment. */
typedef enum units_dim {
    DIM_NONE = 0,       /* dimensionless number; "%" allowed (60 % = 0.6)   */
    DIM_RESISTANCE,     /* ohm                                             */
    DIM_INDUCTANCE,     /* H                                               */
    DIM_BACK_EMF,       /* V s/rad; a speed constant (rpm/V) is inverted   */
    DIM_TORQUE_CONST,   /* N m/A; a current constant (A/mNm) is inverted   */
    DIM_INERTIA,        /* kg m^2                                          */
    DIM_VISCOUS,        /* N m s/rad                                       */
    DIM_TORQUE,         /* N m                                             */
    DIM_STIFFNESS,      /* N m/rad                                         */
    DIM_ANGLE,          /* rad; a unit is mandatory                        */
    DIM_TIME,           /* s                                               */
    DIM_MASS,           /* kg                                              */
    DIM_SPEED,          /* rad/s (rpm, deg/s)                              */
    DIM_CURRENT,        /* A                                               */
    DIM_VOLTAGE,        /* V                                               */
    DIM_ENERGY,         /* J (the dimension of a torque, named as energy)  */
    DIM_TEMPERATURE,    /* K, absolute; "-40 C", "233.15 K", "-40 degC",
                           "-40 °C"; a unit is mandatory (C or K)           */
    DIM_TEMPCO,         /* 1/K: "0.00393 /K", "50 ppm/K", "0.4 %/K"; a bare
                           number is per kelvin                             */
    DIM_LENGTH,         /* m                                               */
    DIM_ACCELERATION,   /* m/s^2                                           */
    DIM_DENSITY,        /* kg/m^3                                          */
    DIM_FORCE,          /* N                                               */
    DIM_COUNT
} units_dim;

/* Parse TEXT ("<number> [unit]") as a value of dimension DIM and store it in
 * SI in *SI.  The number may use a decimal comma ("1,68") as FAULHABER sheets
 * print, and thin/thousands spaces inside digits ("10 600") are accepted.
 * A bare number is taken as SI, except for DIM_ANGLE, which needs a unit.
 * Returns 0 on success; on failure returns -1 and writes a one-line reason
 * (no file or key: the caller adds those) into ERR. */
int units_parse(const char *text, units_dim dim, double *si, char *err, size_t errlen);

/* A temperature difference or band ("5 K", "5 C", "5 degC"; no offset:
 * a kelvin and a degree Celsius are the same step) for DIM_TEMPERATURE; any
 * other DIM is parsed as units_parse does.  0, or -1 + ERR. */
int units_parse_delta(const char *text, units_dim dim, double *si, char *err, size_t errlen);

/* Same, for a bare number already read by the config parser: only checks
 * that DIM accepts a bare number (angles do not).  Returns 0 or -1 + ERR. */
int units_accept_bare(double value, units_dim dim, double *si, char *err, size_t errlen);

/* printf("%.*g", PREC, V) with '.' as the decimal point whatever the
 * locale says (design files are read back with '.'). */
void units_format_c(double v, int prec, char *buf, size_t len);

/* The SI unit printed for DIM ("ohm", "V s/rad", ...; "" for DIM_NONE). */
const char *units_si_name(units_dim dim);

/* A short human name of the dimension ("resistance", "back-EMF constant"). */
const char *units_dim_name(units_dim dim);

/* Format V as the shortest "%.Ng" (N <= 17) that reads back (strtod) to the
 * identical double: 0.06, not 0.059999999999999998 (with at least the
 * integer part's digits below 1e15: "20", not "2e+01"); always with '.' as the
 * decimal point, whatever the locale.  For writing values that must load
 * back bit for bit. */
void units_format_roundtrip(double v, char *buf, size_t len);

/* Drop the padding of a printf exponent in place: "1e-09" -> "1e-9",
 * "2e+06" -> "2e6" (the same value, read back by strtod). */
void units_compact_exponent(char *t);

/* Significant digits beyond which a decimal is binary noise
 * (0.00017999999999999998): every decimal of 15 digits reads back. */
#define UNITS_CLEAN_DIGITS 15

/* The significant digits of decimal NUM ("0.00018" 2, "180" 3). */
int units_sig_digits(const char *num);

/* The shortest decimal text X (at most 17 digits, "180" rather than
 * "1.8e+02") such that "X UNIT" reads (units_parse; with DELTA, a
 * difference such as a tolerance band: units_parse_delta) as exactly SI in
 * dimension DIM; "" when none does.  UNIT "" means a bare SI number. */
void units_number_in(double si, units_dim dim, const char *unit, int delta, char *buf, size_t len);

/* SI as units_number_in gives it in UNIT, or, when that takes binary noise
 * (more than UNITS_CLEAN_DIGITS digits: 0.00017999999999999998 H) and
 * another unit of DIM gives a clean decimal (DISPLAY, the SI unit, deg or
 * rad, C or K: 180 uH), in that unit; UNIT (ULEN bytes) says which.  0, or
 * -1 when no decimal reads back in any of them. */
int units_clean_number(double si, units_dim dim, const char *display, int delta, char *unit, size_t ulen,
                       char *num, size_t nlen);

/* Conversions used by the display and export paths. */
#define UNITS_PI 3.14159265358979323846
#define UNITS_DEG (UNITS_PI / 180.0)          /* rad per degree        */
#define UNITS_RPM (2.0 * UNITS_PI / 60.0)     /* rad/s per rev/min     */
#define UNITS_CELSIUS_ZERO 273.15             /* K at 0 C (the Celsius scale) */

#endif
