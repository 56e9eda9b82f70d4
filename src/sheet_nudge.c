/* SPDX-License-Identifier: MIT */
/* sheet_nudge: the steps of the + and - keys (see include/sheet_nudge.h):
 * how far a nudge moves a value, from 0 by a step the related values
 * size, clamped into the valid range; the text that sets the new value. */
#include "sheet_nudge.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "units.h"


/* Which side of the gearhead ID lives on: 1 motor side, 0 output side. */
static int motor_side(settings_id id)
{
    return strcmp(settings_table[id].group, "motor") == 0;
}

/* How a quantity of dimension DIM scales from the output side to the motor
 * side: inertia and viscous friction by 1/n^2, torque by 1/n. */
static double reflect(const design *d, units_dim dim, int from_motor, int to_motor)
{
    double n = design_get(d, S_GEAR_N);
    if (from_motor == to_motor || !(n > 0))
        return 1.0;
    double f = dim == DIM_INERTIA || dim == DIM_VISCOUS ? n * n : dim == DIM_TORQUE ? n : 1.0;
    return to_motor ? 1.0 / f : f;
}

/* The size of a step from 0 for ID: 0.01 of the row's display unit (the
 * last digit of "0.01 N m"), but no more than 1 % of the largest related
 * value (the same dimension elsewhere in the design, reflected through the
 * gear ratio) nor 0.1 % of the valid range; 0 when none of these sizes it. */
static double step_from_zero(const design *d, settings_id id)
{
    const settings_info *in = &settings_table[id];
    double big = 0.0, step = HUGE_VAL, unit;
    char text[64], why[128];
    if (in->dim == DIM_NONE)
        return 0.01; /* a ratio or efficiency: 0.01 */
    for (int j = 0; j < S_COUNT; j++) {
        const settings_info *o = &settings_table[j];
        if (j == (int)id || o->type != SET_REAL || o->dim != in->dim)
            continue;
        double v = fabs(design_get(d, (settings_id)j));
        if (!isfinite(v) || v == 0.0)
            continue;
        v *= reflect(d, in->dim, motor_side((settings_id)j), motor_side(id));
        if (v > big)
            big = v;
    }
    if (big > 0)
        step = 0.01 * big;
    snprintf(text, sizeof text, "0.01 %s", in->display_unit);
    if (in->display_unit[0] && units_parse(text, in->dim, &unit, why, sizeof why) == 0 && unit > 0)
        step = fmin(step, unit);
    if (isfinite(in->max - in->min) && in->max > in->min)
        step = fmin(step, 1e-3 * (in->max - in->min));
    return isfinite(step) ? step : 0.0;
}

ds_status sheet_nudge_value(const design *d, int celsius, settings_id id, int steps, double *num, char *text,
                            size_t len, int *typed, diag *e)
{
    const settings_info *in = &settings_table[id];
    *typed = 1;
    if (in->type == SET_TEXT)
        return diag_fail(e, DS_ERR_INPUT, "%s.%s is text: press Enter to edit it", in->group, in->name);
    if (in->type == SET_CHOICE) {
        const char *const *ch = settings_choices(id);
        int n = 0, cur = 0;
        while (ch[n]) {
            if (strcmp(ch[n], d->text[id]) == 0)
                cur = n;
            n++;
        }
        int next = ((cur + (steps > 0 ? 1 : -1)) % n + n) % n;
        snprintf(text, len, "%s", ch[next]);
        return DS_OK;
    }
    double v = design_get(d, id), nv;
    if (!isfinite(v))
        return diag_fail(e, DS_ERR_INPUT, "%s.%s is not given: press Enter to type a value",
                         in->group, in->name);
    if (id == S_CIRCUIT_REXT) {
        nv = v + steps * 1.0;
    } else if (in->dim == DIM_ANGLE) {
        /* in whole degrees' steps, rounded in degrees so that it cannot drift */
        double deg = round((v / UNITS_DEG + steps) * 1e9) / 1e9;
        snprintf(text, len, "%.12g deg", deg);
        return DS_OK;
    } else if (in->dim == DIM_TEMPERATURE) {
        /* by 1 K (= 1 C), rounded in the unit shown so that it cannot drift */
        double shown = celsius ? v - UNITS_CELSIUS_ZERO : v;
        double next = round((shown + steps) * 1e9) / 1e9;
        snprintf(text, len, "%.12g %s", next, celsius ? "C" : "K");
        return DS_OK;
    } else if (in->type == SET_COUNT) {
        double step = fmax(1.0, round(fabs(v) * 0.01));
        nv = v + steps * step;
    } else {
        double step0 = step_from_zero(d, id);
        if (v == 0.0) {
            if (!(step0 > 0))
                return diag_fail(e, DS_ERR_NEEDS_VALUE, "%s.%s is 0 and nothing related sizes a step: "
                                 "press Enter to type a value", in->group, in->name);
            nv = steps * step0;
        } else {
            nv = v * pow(1.01, steps);
            /* down past the step from zero: zero (where the range has it) */
            if (steps < 0 && fabs(nv) < step0 * (1 - 1e-12) && in->min <= 0.0 && !(in->flags & SETF_MIN_OPEN))
                nv = 0.0;
        }
    }
    if (in->type == SET_COUNT)
        nv = round(nv);
    /* clamp into the valid range (an open lower bound is not reachable) */
    if (nv > in->max)
        nv = in->max;
    if (nv < in->min || ((in->flags & SETF_MIN_OPEN) && nv <= in->min))
        nv = (in->flags & SETF_MIN_OPEN) ? v : in->min;
    if (nv == v) {
        char shown[64];
        design_format_value(d, id, shown, sizeof shown);
        return diag_fail(e, DS_ERR_INPUT, "%s.%s is at its %s value (%s%s%s)", in->group, in->name,
                         steps < 0 ? "lowest" : "highest", shown, in->display_unit[0] ? " " : "",
                         in->display_unit);
    }
    /* the number itself, SI: rounded to 12 digits, so that a step lands on
     * a value that reads as typed (0.707, not 0.7070000000000001), unless
     * that leaves the range or undoes the step */
    char twelve[32];
    snprintf(twelve, sizeof twelve, "%.12g", nv);
    double snapped = strtod(twelve, NULL);
    *num = snapped > in->max || snapped < in->min || snapped == v ? nv : snapped;
    *typed = 0;
    return DS_OK;
}
