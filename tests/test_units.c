/* SPDX-License-Identifier: MIT */
/* test_units: units_parse against conversion factors worked out here from
 * their definitions (never against numbers the code printed). */
#include "testutil.h"
#include "units.h"

#include <stdlib.h>
#include <string.h>

/* Definitions the expected values are built from. */
#define PI 3.14159265358979323846
#define RAD_PER_REV (2.0 * PI)
#define RAD_PER_S_PER_RPM (RAD_PER_REV / 60.0)  /* one rev per 60 s         */
#define RAD_PER_DEG (PI / 180.0)
#define OUNCE_KG 0.028349523125                 /* avoirdupois ounce, exact */
#define G_N 9.80665                             /* standard gravity, exact  */
#define OZF_N (OUNCE_KG * G_N)                  /* ounce-force              */
#define INCH_M 0.0254                           /* exact                    */
#define TOL 1e-15

static double parse_ok(const char *text, units_dim dim)
{
    double v = NAN;
    char err[256] = "";
    if (units_parse(text, dim, &v, err, sizeof err) != 0)
        fail_msg("units_parse(\"%s\", %s) failed: %s", text, units_dim_name(dim), err);
    return v;
}

/* TEXT must fail for DIM with a message containing WANT, leaving *si alone. */
static void parse_fails(const char *text, units_dim dim, const char *want)
{
    double v = 12345.0;
    char err[256] = "";
    int rc = units_parse(text, dim, &v, err, sizeof err);
    if (rc == 0)
        fail_msg("units_parse(\"%s\", %s) succeeded with %.17g; expected \"%s\"", text,
                 units_dim_name(dim), v, want);
    if (!strstr(err, want))
        fail_msg("units_parse(\"%s\"): message \"%s\" lacks \"%s\"", text, err, want);
    assert_true(v == 12345.0);
    assert_null(strchr(err, '\n'));
}

static void units_reads_a_resistance_with_a_decimal_comma_and_an_omega(void **state)
{
    (void)state;
    assert_rel(parse_ok("4,09 \xCE\xA9", DIM_RESISTANCE), 4.09, TOL);       /* Greek omega */
    assert_rel(parse_ok("4,09\xE2\x84\xA6", DIM_RESISTANCE), 4.09, TOL);    /* ohm sign    */
    assert_rel(parse_ok("4.09 ohm", DIM_RESISTANCE), 4.09, TOL);
    assert_rel(parse_ok("4.09 Ohm", DIM_RESISTANCE), 4.09, TOL);
    assert_rel(parse_ok("4.09 Ohms", DIM_RESISTANCE), 4.09, TOL);
    assert_rel(parse_ok("  4.09   ohm  ", DIM_RESISTANCE), 4.09, TOL);
    assert_rel(parse_ok("2.2 k\xCE\xA9", DIM_RESISTANCE), 2200.0, TOL);
    assert_rel(parse_ok("1,5 M\xCE\xA9", DIM_RESISTANCE), 1.5e6, TOL);
    assert_rel(parse_ok("350 mOhm", DIM_RESISTANCE), 0.35, TOL);
    assert_rel(parse_ok("1 V/A", DIM_RESISTANCE), 1.0, TOL);
}

static void units_reads_an_inductance_in_micro_or_milli_henry(void **state)
{
    (void)state;
    assert_rel(parse_ok("180 \xC2\xB5H", DIM_INDUCTANCE), 180e-6, TOL);    /* micro sign */
    assert_rel(parse_ok("180 \xCE\xBCH", DIM_INDUCTANCE), 180e-6, TOL);    /* Greek mu   */
    assert_rel(parse_ok("180 uH", DIM_INDUCTANCE), 180e-6, TOL);
    assert_rel(parse_ok("180uH", DIM_INDUCTANCE), 180e-6, TOL);
    assert_rel(parse_ok("0.18 mH", DIM_INDUCTANCE), 180e-6, TOL);
    assert_rel(parse_ok("0.2 H", DIM_INDUCTANCE), 0.2, TOL);
}

static void units_reads_a_back_emf_constant_per_rpm_or_per_radian(void **state)
{
    (void)state;
    const double per_rpm = 1e-3 / RAD_PER_S_PER_RPM; /* 1 mV/rpm in V s/rad */
    assert_rel(parse_ok("1.68 mV/rpm", DIM_BACK_EMF), 1.68 * per_rpm, TOL);
    /* FAULHABER: mV/min-1 is mV per rpm */
    assert_rel(parse_ok("1,21 mV/min-1", DIM_BACK_EMF), 1.21 * per_rpm, TOL);
    assert_rel(parse_ok("1.21 mV/min^-1", DIM_BACK_EMF), 1.21 * per_rpm, TOL);
    assert_rel(parse_ok("1,21 mV/min\xE2\x81\xBB\xC2\xB9", DIM_BACK_EMF), 1.21 * per_rpm, TOL); /* min⁻¹ */
    assert_rel(parse_ok("1,21 mV/min-\xC2\xB9", DIM_BACK_EMF), 1.21 * per_rpm, TOL);             /* min-¹ */
    assert_rel(parse_ok("1.68 V/krpm", DIM_BACK_EMF), 1.68 / (1000.0 * RAD_PER_S_PER_RPM), TOL);
    assert_rel(parse_ok("0.016 V/(rad/s)", DIM_BACK_EMF), 0.016, TOL);
    assert_rel(parse_ok("0.016 V s/rad", DIM_BACK_EMF), 0.016, TOL);
    assert_rel(parse_ok("0.016 V s", DIM_BACK_EMF), 0.016, TOL);       /* SI: rad = 1 */
    assert_rel(parse_ok("0.016 V\xC2\xB7s", DIM_BACK_EMF), 0.016, TOL); /* middle dot */
    assert_rel(parse_ok("16 mNm/A", DIM_BACK_EMF), 0.016, TOL);        /* k_e = k_t in SI */
}

static void units_inverts_a_speed_constant_into_a_back_emf_constant(void **state)
{
    (void)state;
    assert_rel(parse_ok("827 min-1/V", DIM_BACK_EMF), 1.0 / (827.0 * RAD_PER_S_PER_RPM), TOL);
    assert_rel(parse_ok("875 rpm/V", DIM_BACK_EMF), 1.0 / (875.0 * RAD_PER_S_PER_RPM), TOL);
    assert_rel(parse_ok("62.5 rad/(V s)", DIM_BACK_EMF), 1.0 / 62.5, TOL);
    parse_fails("0 rpm/V", DIM_BACK_EMF, "cannot be inverted");
}

static void units_reads_a_torque_constant_and_inverts_a_current_constant(void **state)
{
    (void)state;
    assert_rel(parse_ok("16 mNm/A", DIM_TORQUE_CONST), 16e-3, TOL);
    assert_rel(parse_ok("16 mN m/A", DIM_TORQUE_CONST), 16e-3, TOL);
    assert_rel(parse_ok("0.016 N m/A", DIM_TORQUE_CONST), 0.016, TOL);
    assert_rel(parse_ok("0.016 N m/(A rad)", DIM_TORQUE_CONST), 0.016, TOL);
    assert_rel(parse_ok("0,087 A/mNm", DIM_TORQUE_CONST), 1.0 / (0.087 / 1e-3), TOL);
    assert_rel(parse_ok("1.68 mV/rpm", DIM_TORQUE_CONST), 1.68e-3 / RAD_PER_S_PER_RPM, TOL);
    parse_fails("0 A/mNm", DIM_TORQUE_CONST, "current constant of 0 cannot be inverted");
}

static void units_reads_an_inertia_in_datasheet_units(void **state)
{
    (void)state;
    const double gcm2 = 1e-3 * 1e-2 * 1e-2; /* g * cm^2 in kg m^2 */
    assert_rel(parse_ok("3.8 gcm^2", DIM_INERTIA), 3.8 * gcm2, TOL);
    assert_rel(parse_ok("3,8 gcm\xC2\xB2", DIM_INERTIA), 3.8 * gcm2, TOL);   /* gcm² */
    assert_rel(parse_ok("3.8 g cm\xC2\xB2", DIM_INERTIA), 3.8 * gcm2, TOL);
    assert_rel(parse_ok("3.8 gcm2", DIM_INERTIA), 3.8 * gcm2, TOL);
    assert_rel(parse_ok("3.8 g*cm^2", DIM_INERTIA), 3.8 * gcm2, TOL);
    assert_rel(parse_ok("0.5 kgm^2", DIM_INERTIA), 0.5, TOL);
    assert_rel(parse_ok("0.5 kg m2", DIM_INERTIA), 0.5, TOL);
    assert_rel(parse_ok("0.5 kg m^2", DIM_INERTIA), 0.5, TOL);
    assert_rel(parse_ok("2 mm^2 kg", DIM_INERTIA), 2e-6, TOL);
    /* oz-in-s^2 = ozf * in * s^2 = (kg m/s^2) m s^2 */
    assert_rel(parse_ok("1 oz-in-s^2", DIM_INERTIA), OZF_N * INCH_M, TOL);
    assert_rel(parse_ok("1 oz-in-s2", DIM_INERTIA), OZF_N * INCH_M, TOL);
    assert_rel(parse_ok("2.5 N m s^2", DIM_INERTIA), 2.5, TOL);
}

static void units_reads_a_torque_in_mNm_oz_in_and_N_m(void **state)
{
    (void)state;
    assert_rel(parse_ok("0.08 mNm", DIM_TORQUE), 0.08e-3, TOL);
    assert_rel(parse_ok("0,08 mN m", DIM_TORQUE), 0.08e-3, TOL);
    assert_rel(parse_ok("5 uNm", DIM_TORQUE), 5e-6, TOL);
    assert_rel(parse_ok("5 \xC2\xB5Nm", DIM_TORQUE), 5e-6, TOL);
    assert_rel(parse_ok("2 N m", DIM_TORQUE), 2.0, TOL);
    assert_rel(parse_ok("2 Nm", DIM_TORQUE), 2.0, TOL);
    assert_rel(parse_ok("2 N*m", DIM_TORQUE), 2.0, TOL);
    assert_rel(parse_ok("2 N.m", DIM_TORQUE), 2.0, TOL);
    assert_rel(parse_ok("2 N-m", DIM_TORQUE), 2.0, TOL);
    assert_rel(parse_ok("2 N\xC2\xB7m", DIM_TORQUE), 2.0, TOL);
    assert_rel(parse_ok("1 oz-in", DIM_TORQUE), OZF_N * INCH_M, TOL);
    assert_rel(parse_ok("1 ozin", DIM_TORQUE), OZF_N * INCH_M, TOL);
    /* the factor the datasheets quote, 7.0615518 mN m per oz-in */
    assert_rel(parse_ok("1 oz-in", DIM_TORQUE), 7.0615518e-3, 1e-8);
}

static void units_reads_viscous_friction_per_radian_or_per_rpm(void **state)
{
    (void)state;
    assert_rel(parse_ok("3.77e-7 N m s/rad", DIM_VISCOUS), 3.77e-7, TOL);
    assert_rel(parse_ok("3.77E-7 Nms/rad", DIM_VISCOUS), 3.77e-7, TOL);
    assert_rel(parse_ok("1 mNm/rpm", DIM_VISCOUS), 1e-3 / RAD_PER_S_PER_RPM, TOL);
    assert_rel(parse_ok("1 oz-in/krpm", DIM_VISCOUS), OZF_N * INCH_M / (1000.0 * RAD_PER_S_PER_RPM), TOL);
    assert_rel(parse_ok("2 mNm s", DIM_VISCOUS), 2e-3, TOL);
    assert_rel(parse_ok("2 N m s", DIM_VISCOUS), 2.0, TOL);
}

static void units_reads_a_stiffness_per_radian_or_per_degree(void **state)
{
    (void)state;
    assert_rel(parse_ok("0.15 N m/rad", DIM_STIFFNESS), 0.15, TOL);
    assert_rel(parse_ok("0.15 Nm/rad", DIM_STIFFNESS), 0.15, TOL);
    assert_rel(parse_ok("1 mNm/deg", DIM_STIFFNESS), 1e-3 / RAD_PER_DEG, TOL);
    assert_rel(parse_ok("0.15 N m", DIM_STIFFNESS), 0.15, TOL);
}

static void units_reads_angles_in_degrees_radians_and_revolutions(void **state)
{
    (void)state;
    assert_rel(parse_ok("180 deg", DIM_ANGLE), PI, TOL);
    assert_rel(parse_ok("90\xC2\xB0", DIM_ANGLE), PI / 2.0, TOL);
    assert_rel(parse_ok("90 \xC2\xB0", DIM_ANGLE), PI / 2.0, TOL);
    assert_rel(parse_ok("1.5707963 rad", DIM_ANGLE), 1.5707963, TOL);
    assert_rel(parse_ok("-30 deg", DIM_ANGLE), -30.0 * RAD_PER_DEG, TOL);
    assert_rel(parse_ok("0.25 rev", DIM_ANGLE), 0.25 * RAD_PER_REV, TOL);
    assert_rel(parse_ok("100 mrad", DIM_ANGLE), 0.1, TOL);
}

static void units_rejects_a_bare_angle(void **state)
{
    (void)state;
    double v = 7.0;
    char err[256];
    parse_fails("90", DIM_ANGLE, "an angle needs a unit: deg or rad");
    parse_fails("1.5", DIM_ANGLE, "an angle needs a unit: deg or rad");
    parse_fails("60 %", DIM_ANGLE, "an angle needs a unit: deg or rad");
    assert_int_equal(units_accept_bare(90.0, DIM_ANGLE, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "an angle needs a unit: deg or rad"));
    assert_true(v == 7.0);
}

static void units_reads_mass_time_speed_current_and_voltage(void **state)
{
    (void)state;
    assert_rel(parse_ok("2 kg", DIM_MASS), 2.0, TOL);
    assert_rel(parse_ok("18 g", DIM_MASS), 0.018, TOL);
    assert_rel(parse_ok("600 s", DIM_TIME), 600.0, TOL);
    assert_rel(parse_ok("5 ms", DIM_TIME), 5e-3, TOL);
    assert_rel(parse_ok("2 min", DIM_TIME), 120.0, TOL);
    assert_rel(parse_ok("10 600 rpm", DIM_SPEED), 10600.0 * RAD_PER_S_PER_RPM, TOL);
    assert_rel(parse_ok("1000 min-1", DIM_SPEED), 1000.0 * RAD_PER_S_PER_RPM, TOL);
    assert_rel(parse_ok("90 deg/s", DIM_SPEED), 90.0 * RAD_PER_DEG, TOL);
    assert_rel(parse_ok("3 rad/s", DIM_SPEED), 3.0, TOL);
    assert_rel(parse_ok("20 mA", DIM_CURRENT), 0.02, TOL);
    assert_rel(parse_ok("5 mV", DIM_VOLTAGE), 5e-3, TOL);
    assert_rel(parse_ok("12 V", DIM_VOLTAGE), 12.0, TOL);
}

static void units_reads_a_percentage_as_a_fraction(void **state)
{
    (void)state;
    assert_rel(parse_ok("60 %", DIM_NONE), 0.6, TOL);
    assert_rel(parse_ok("60%", DIM_NONE), 0.6, TOL);
    assert_rel(parse_ok("0.6", DIM_NONE), 0.6, TOL);
    assert_rel(parse_ok("1 rad/rad", DIM_NONE), 1.0, TOL);
}

static void units_takes_a_bare_number_as_si(void **state)
{
    (void)state;
    for (int d = 0; d < DIM_COUNT; d++) {
        if (d == DIM_ANGLE || d == DIM_TEMPERATURE)
            continue;
        double v = 0.0;
        char err[256];
        assert_rel(parse_ok("4.09", (units_dim)d), 4.09, TOL);
        assert_int_equal(units_accept_bare(2.5, (units_dim)d, &v, err, sizeof err), 0);
        assert_true(v == 2.5);
    }
    double v = 3.0;
    char err[256];
    assert_int_equal(units_accept_bare(INFINITY, DIM_TORQUE, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a finite number"));
    assert_true(v == 3.0);
}

static void units_reads_temperatures_in_celsius_and_kelvin(void **state)
{
    (void)state;
    /* T_K = t_C + 273.15 by the Celsius scale's definition */
    assert_true(parse_ok("-40 C", DIM_TEMPERATURE) == -40.0 + 273.15);
    assert_true(parse_ok("233.15 K", DIM_TEMPERATURE) == 233.15);
    assert_true(parse_ok("-40 degC", DIM_TEMPERATURE) == -40.0 + 273.15);
    assert_true(parse_ok("-40 \xC2\xB0" "C", DIM_TEMPERATURE) == -40.0 + 273.15);
    assert_true(parse_ok("-40\xC2\xB0" "C", DIM_TEMPERATURE) == -40.0 + 273.15);
    assert_true(parse_ok("+85 C", DIM_TEMPERATURE) == 85.0 + 273.15);
    assert_true(parse_ok("\xE2\x88\x92" "40 \xE2\x84\x83", DIM_TEMPERATURE) == -40.0 + 273.15);
    assert_true(parse_ok("22,5 C", DIM_TEMPERATURE) == 22.5 + 273.15);
    double v = 1.0;
    char err[256];
    /* a bare number is ambiguous (20 K or 20 C?), below 0 K is no temperature */
    assert_int_equal(units_parse("20", DIM_TEMPERATURE, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "needs a unit"));
    assert_int_equal(units_accept_bare(20.0, DIM_TEMPERATURE, &v, err, sizeof err), -1);
    assert_int_equal(units_parse("-300 C", DIM_TEMPERATURE, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "absolute zero"));
    assert_int_equal(units_parse("20 ohm", DIM_TEMPERATURE, &v, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a temperature"));
    assert_true(v == 1.0);
    /* a band or difference has no offset */
    assert_int_equal(units_parse_delta("5 C", DIM_TEMPERATURE, &v, err, sizeof err), 0);
    assert_true(v == 5.0);
    assert_int_equal(units_parse_delta("5 K", DIM_TEMPERATURE, &v, err, sizeof err), 0);
    assert_true(v == 5.0);
}

static void units_reads_temperature_coefficients(void **state)
{
    (void)state;
    assert_rel(parse_ok("0.00393 /K", DIM_TEMPCO), 0.00393, TOL);
    assert_rel(parse_ok("0.00393 1/K", DIM_TEMPCO), 0.00393, TOL);
    assert_rel(parse_ok("0.00393 K^-1", DIM_TEMPCO), 0.00393, TOL);
    assert_rel(parse_ok("0.00393 /\xC2\xB0" "C", DIM_TEMPCO), 0.00393, TOL);
    assert_rel(parse_ok("50 ppm/K", DIM_TEMPCO), 50e-6, TOL);
    assert_rel(parse_ok("-0.2 %/K", DIM_TEMPCO), -0.002, TOL);
    assert_rel(parse_ok("0.004", DIM_TEMPCO), 0.004, TOL);
    double v;
    char err[256];
    assert_int_equal(units_parse("50 ppm", DIM_TEMPCO, &v, err, sizeof err), -1);
    assert_int_equal(units_parse("50 K", DIM_TEMPCO, &v, err, sizeof err), -1);
    assert_int_equal(units_parse("2 ohm/K", DIM_TEMPCO, &v, err, sizeof err), -1);
}

static void units_reads_digit_groups_signs_and_exponents(void **state)
{
    (void)state;
    assert_rel(parse_ok("1 000 000", DIM_NONE), 1e6, TOL);
    assert_rel(parse_ok("10\xE2\x80\x89" "600", DIM_NONE), 10600.0, TOL); /* thin space */
    assert_rel(parse_ok("-5", DIM_NONE), -5.0, TOL);
    assert_rel(parse_ok("\xE2\x88\x92" "5", DIM_NONE), -5.0, TOL);         /* U+2212 minus */
    assert_rel(parse_ok("+5", DIM_NONE), 5.0, TOL);
    assert_rel(parse_ok(".5", DIM_NONE), 0.5, TOL);
    assert_rel(parse_ok("5.", DIM_NONE), 5.0, TOL);
    assert_rel(parse_ok("1e-3", DIM_NONE), 1e-3, TOL);
    assert_rel(parse_ok("1,5E+3", DIM_NONE), 1500.0, TOL);
    assert_rel(parse_ok("5e6", DIM_NONE), 5e6, TOL);
}

static void units_rejects_what_is_not_a_finite_number(void **state)
{
    (void)state;
    parse_fails("", DIM_RESISTANCE, "empty value");
    parse_fails("   ", DIM_RESISTANCE, "empty value");
    parse_fails("abc", DIM_RESISTANCE, "\"abc\" is not a number");
    parse_fails("ohm", DIM_RESISTANCE, "is not a number");
    parse_fails("- 5", DIM_NONE, "is not a number");
    parse_fails("1.2.3", DIM_NONE, "\"1.2.3\" is not a number");
    parse_fails("1,2,3 ohm", DIM_RESISTANCE, "is not a number");
    parse_fails("nan", DIM_NONE, "\"nan\" is not a finite number");
    parse_fails("NaN ohm", DIM_RESISTANCE, "not a finite number");
    parse_fails("inf", DIM_NONE, "\"inf\" is not a finite number");
    parse_fails("-inf", DIM_NONE, "not a finite number");
    parse_fails("1e999", DIM_NONE, "\"1e999\" is not a finite number");
    parse_fails("1e999 ohm", DIM_RESISTANCE, "not a finite number");
}

static void units_rejects_unknown_units_and_trailing_junk(void **state)
{
    (void)state;
    parse_fails("1.68 mV/rmp", DIM_BACK_EMF, "unknown unit \"mV/rmp\"");
    parse_fails("1.68 mV/rmp", DIM_BACK_EMF, "(at \"rmp\")");
    parse_fails("4.09 ohm x", DIM_RESISTANCE, "unknown unit \"ohm x\"");
    parse_fails("4.09 ohm;", DIM_RESISTANCE, "unknown unit \"ohm;\"");
    parse_fails("4.09 x", DIM_RESISTANCE, "unknown unit \"x\"");
    parse_fails("3 h", DIM_TIME, "unknown unit \"h\"");
    parse_fails("3 Hz", DIM_SPEED, "unknown unit \"Hz\"");
    parse_fails("3 * ohm", DIM_RESISTANCE, "unknown unit");
    parse_fails("0x10", DIM_NONE, "unknown unit");
}

static void units_rejects_malformed_unit_expressions(void **state)
{
    (void)state;
    parse_fails("1 ohm/", DIM_RESISTANCE, "unit \"ohm/\" ends in an operator");
    parse_fails("1 ohm*", DIM_RESISTANCE, "ends in an operator");
    parse_fails("1 V/(rad/s", DIM_BACK_EMF, "unbalanced parentheses in unit \"V/(rad/s\"");
    parse_fails("1 ohm)", DIM_RESISTANCE, "unbalanced parentheses");
    parse_fails("1 m^^2", DIM_NONE, "bad exponent in unit \"m^^2\"");
    parse_fails("1 m^999", DIM_NONE, "bad exponent");
    parse_fails("1 gcm^2^2", DIM_INERTIA, "bad exponent");
}

static void units_rejects_a_unit_of_the_wrong_dimension(void **state)
{
    (void)state;
    parse_fails("3 ohm", DIM_INDUCTANCE,
                "\"3 ohm\" is a resistance, not an inductance (expected H, e.g. \"180 uH\")");
    parse_fails("180 uH", DIM_RESISTANCE, "is an inductance, not a resistance (expected ohm");
    parse_fails("0.15 N m/rad", DIM_TORQUE, "is a stiffness, not a torque");
    parse_fails("1 mNm/deg", DIM_TORQUE, "is a stiffness, not a torque");
    parse_fails("3.8 gcm^2", DIM_TORQUE, "is an inertia, not a torque");
    parse_fails("827 min-1/V", DIM_RESISTANCE, "is a speed constant, not a resistance");
    parse_fails("16 mNm/A", DIM_TORQUE, "is a torque constant, not a torque");
    parse_fails("3 rad", DIM_NONE, "is an angle, not a plain number");
    parse_fails("1000 rpm", DIM_TIME, "is a speed, not a time");
    parse_fails("2 kg", DIM_INERTIA, "is a mass, not an inertia");
    parse_fails("1 V s/rad^2", DIM_BACK_EMF, "of dimension kg m^2 s^-2 A^-1 rad^-2");
    parse_fails("1 V s rad", DIM_BACK_EMF, "not a back-EMF constant (expected V s/rad");
    parse_fails("0.15 N m s", DIM_STIFFNESS, "not a stiffness");
    parse_fails("90 deg", DIM_VISCOUS, "is an angle, not a viscous friction");
    parse_fails("18 g", DIM_CURRENT, "not a current (expected A");
}

static void units_names_dimensions_and_their_si_units(void **state)
{
    (void)state;
    assert_string_equal(units_si_name(DIM_NONE), "");
    assert_string_equal(units_si_name(DIM_RESISTANCE), "ohm");
    assert_string_equal(units_si_name(DIM_INDUCTANCE), "H");
    assert_string_equal(units_si_name(DIM_BACK_EMF), "V s/rad");
    assert_string_equal(units_si_name(DIM_TORQUE_CONST), "N m/A");
    assert_string_equal(units_si_name(DIM_INERTIA), "kg m^2");
    assert_string_equal(units_si_name(DIM_VISCOUS), "N m s/rad");
    assert_string_equal(units_si_name(DIM_TORQUE), "N m");
    assert_string_equal(units_si_name(DIM_STIFFNESS), "N m/rad");
    assert_string_equal(units_si_name(DIM_ANGLE), "rad");
    assert_string_equal(units_si_name(DIM_SPEED), "rad/s");
    assert_string_equal(units_dim_name(DIM_RESISTANCE), "resistance");
    assert_string_equal(units_dim_name(DIM_BACK_EMF), "back-EMF constant");
    /* every SI name reads back as 1 of its own dimension */
    for (int d = 1; d < DIM_COUNT; d++) {
        char text[64];
        snprintf(text, sizeof text, "1 %s", units_si_name((units_dim)d));
        assert_rel(parse_ok(text, (units_dim)d), 1.0, TOL);
    }
}

static void units_formats_values_that_read_back_bit_for_bit(void **state)
{
    (void)state;
    const double vals[] = { 4.09, 0.1 + 0.2, 1.0 / 3.0, 180e-6, -0.0, 1e-300, 5e6, 1.68e-3 / (2 * PI / 60) };
    char buf[64];
    for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
        units_format_roundtrip(vals[i], buf, sizeof buf);
        double back = strtod(buf, NULL);
        assert_memory_equal(&back, &vals[i], sizeof back);
    }
    units_format_roundtrip(4.09, buf, sizeof buf);
    assert_string_equal(buf, "4.09");       /* the short form when it is exact */
    units_format_roundtrip(0.1 + 0.2, buf, sizeof buf);
    assert_string_equal(buf, "0.30000000000000004");
}

/* Issue 27, item 10: a value is written in the unit it is clean in, never
 * as binary noise, and always reads back bit for bit. */
static void units_clean_number_avoids_binary_noise(void **state)
{
    (void)state;
    char unit[32], num[64], err[128], text[128];
    double l, back;
    assert_int_equal(units_parse("180 uH", DIM_INDUCTANCE, &l, err, sizeof err), 0);
    /* 180 * 1e-6 in H is 0.00017999999999999998: in uH it is 180 */
    snprintf(unit, sizeof unit, "H");
    assert_int_equal(units_clean_number(l, DIM_INDUCTANCE, "uH", 0, unit, sizeof unit, num, sizeof num), 0);
    assert_string_equal(unit, "uH");
    assert_string_equal(num, "180");
    /* the literal 1.8e-4 is 180.00000000000003 uH: in H it is 0.00018 */
    snprintf(unit, sizeof unit, "uH");
    assert_int_equal(units_clean_number(18e-5, DIM_INDUCTANCE, "uH", 0, unit, sizeof unit, num, sizeof num), 0);
    assert_string_equal(unit, "H");
    assert_string_equal(num, "0.00018");
    /* -40 C is 233.14999999999998 K: in C it is -40 */
    double t;
    assert_int_equal(units_parse("-40 C", DIM_TEMPERATURE, &t, err, sizeof err), 0);
    snprintf(unit, sizeof unit, "K");
    assert_int_equal(units_clean_number(t, DIM_TEMPERATURE, "K", 0, unit, sizeof unit, num, sizeof num), 0);
    assert_string_equal(unit, "C");
    assert_string_equal(num, "-40");
    /* clean already: the unit asked for stays */
    snprintf(unit, sizeof unit, "mH");
    assert_int_equal(units_clean_number(l, DIM_INDUCTANCE, "uH", 0, unit, sizeof unit, num, sizeof num), 0);
    assert_string_equal(unit, "mH");
    snprintf(text, sizeof text, "%s %s", num, unit);
    assert_int_equal(units_parse(text, DIM_INDUCTANCE, &back, err, sizeof err), 0);
    assert_memory_equal(&back, &l, sizeof back);
    /* noise in every unit (0.1 + 0.2): all its digits, in the unit asked */
    snprintf(unit, sizeof unit, "ohm");
    assert_int_equal(units_clean_number(0.1 + 0.2, DIM_RESISTANCE, "ohm", 0, unit, sizeof unit, num, sizeof num), 0);
    assert_string_equal(unit, "ohm");
    assert_string_equal(num, "0.30000000000000004");
    assert_int_equal(units_sig_digits("0.00017999999999999998"), 17);
    assert_int_equal(units_sig_digits("180"), 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(units_reads_a_resistance_with_a_decimal_comma_and_an_omega),
        cmocka_unit_test(units_reads_an_inductance_in_micro_or_milli_henry),
        cmocka_unit_test(units_reads_a_back_emf_constant_per_rpm_or_per_radian),
        cmocka_unit_test(units_inverts_a_speed_constant_into_a_back_emf_constant),
        cmocka_unit_test(units_reads_a_torque_constant_and_inverts_a_current_constant),
        cmocka_unit_test(units_reads_an_inertia_in_datasheet_units),
        cmocka_unit_test(units_reads_a_torque_in_mNm_oz_in_and_N_m),
        cmocka_unit_test(units_reads_viscous_friction_per_radian_or_per_rpm),
        cmocka_unit_test(units_reads_a_stiffness_per_radian_or_per_degree),
        cmocka_unit_test(units_reads_angles_in_degrees_radians_and_revolutions),
        cmocka_unit_test(units_rejects_a_bare_angle),
        cmocka_unit_test(units_reads_mass_time_speed_current_and_voltage),
        cmocka_unit_test(units_reads_a_percentage_as_a_fraction),
        cmocka_unit_test(units_takes_a_bare_number_as_si),
        cmocka_unit_test(units_reads_temperatures_in_celsius_and_kelvin),
        cmocka_unit_test(units_reads_temperature_coefficients),
        cmocka_unit_test(units_reads_digit_groups_signs_and_exponents),
        cmocka_unit_test(units_rejects_what_is_not_a_finite_number),
        cmocka_unit_test(units_rejects_unknown_units_and_trailing_junk),
        cmocka_unit_test(units_rejects_malformed_unit_expressions),
        cmocka_unit_test(units_rejects_a_unit_of_the_wrong_dimension),
        cmocka_unit_test(units_names_dimensions_and_their_si_units),
        cmocka_unit_test(units_formats_values_that_read_back_bit_for_bit),
        cmocka_unit_test(units_clean_number_avoids_binary_noise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
