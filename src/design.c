/* SPDX-License-Identifier: MIT */
/* design: one mechanism design's values as the settings table describes
 * them (see include/design.h): setting and checking values, derivation from
 * datasheet figures, cases applied, validation, the physics warnings and
 * formatting.  The reader (design_read.c) and the writer (design_write.c)
 * sit beside it.
 */
#include "design.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "preset.h"
#include "units.h"
#include "utf8.h"

#define WHY_MAX 512

/* ---- small helpers ------------------------------------------------------- */

static const settings_info *info(settings_id id)
{
    return &settings_table[id];
}

static int valid_id(settings_id id)
{
    return (int)id >= 0 && id < S_COUNT;
}

int design_choice(const design *d, settings_id id)
{
    int k = settings_choice_index(id, d->text[id]);
    return k < 0 ? 0 : k;
}

const char *design_key_name(settings_id id, char buf[96])
{
    snprintf(buf, 96, "%s.%s", info(id)->group, info(id)->name);
    return buf;
}

/* Where ID's value came from, for messages: "design.cfg:12", "--set" or
 * "default". */
static const char *where(const design *d, settings_id id)
{
    return d->given[id] && d->origin[id][0] ? d->origin[id] : "default";
}


/* Check V (SI) against ID's range (and wholeness for a count).  Returns 0,
 * or -1 with WHY: "1.2 is out of range (0, 1]", "20 H is out of range
 * [0, 10] H"; angles are shown in degrees. */
static int check_value(settings_id id, double v, char *why, size_t len)
{
    const settings_info *s = info(id);
    int angle = s->dim == DIM_ANGLE;
    double scale = angle ? UNITS_DEG : 1.0;
    const char *unit = angle ? "deg" : s->type == SET_COUNT ? "" : units_si_name(s->dim);
    const char *sp = unit[0] ? " " : "";
    char num[64], lo[64], hi[64];

    if (!isfinite(v)) {
        snprintf(why, len, "the value is not a finite number");
        return -1;
    }
    if (s->type == SET_COUNT && floor(v) != v) {
        snprintf(why, len, "%.15g is not a whole number", v);
        return -1;
    }
    int low_ok = (s->flags & SETF_MIN_OPEN) ? v > s->min : v >= s->min;
    /* an open bound at 0 takes no subnormal number: 1e-310 passes v > 0
     * and then makes the state non-finite (1/eta) */
    int subnormal = (s->flags & SETF_MIN_OPEN) && v > 0.0 && v < DBL_MIN;
    if (low_ok && !subnormal && v <= s->max)
        return 0;
    snprintf(lo, sizeof lo, "%.6g", s->min / scale);
    snprintf(hi, sizeof hi, "%.6g", s->max / scale);
    snprintf(num, sizeof num, "%.6g", v / scale);
    /* Never say "1 is out of range (0, 1]": show enough digits to differ,
     * or, at an open bound itself, say so. */
    int at_open_bound = (s->flags & SETF_MIN_OPEN) && v == s->min;
    if (!at_open_bound && (strcmp(num, lo) == 0 || strcmp(num, hi) == 0))
        snprintf(num, sizeof num, "%.17g", v / scale);
    snprintf(why, len, "%s%s%s is out of range %c%s, %s]%s%s%s", num, sp, unit,
             (s->flags & SETF_MIN_OPEN) ? '(' : '[', lo, hi, sp, unit,
             at_open_bound ? ": it must be above the bound"
             : subnormal ? ": a subnormal number, below the smallest normal one (2.2e-308)" : "");
    return -1;
}

/* The value ID takes from TEXT (a file's string or what a user typed).
 * Numbers go to *NUM, text to TXT.  Returns 0, or -1 with WHY. */
int design_value_from_text(settings_id id, const char *text, double *num, char txt[DESIGN_TEXT_MAX],
                           char *why, size_t len)
{
    const settings_info *s = info(id);
    switch (s->type) {
    case SET_TEXT: {
        size_t tl = strlen(text), good = utf8_valid_prefix(text);
        if (tl >= DESIGN_TEXT_MAX) {
            snprintf(why, len, "text longer than %d characters", DESIGN_TEXT_MAX - 1);
            return -1;
        }
        /* refused rather than repaired: the text goes into JSON, and a
         * Latin-1 file would be shown wrong wherever it went */
        if (good < tl) {
            snprintf(why, len, "not valid UTF-8 text (byte 0x%02X after \"%.*s\"); save the file as UTF-8",
                     (unsigned char)text[good], (int)(good < 40 ? good : 40), text);
            return -1;
        }
        snprintf(txt, DESIGN_TEXT_MAX, "%s", text);
        return 0;
    }
    case SET_CHOICE: {
        const char *const *ch = settings_choices(id);
        for (int i = 0; ch[i]; i++)
            if (strcmp(text, ch[i]) == 0) {
                snprintf(txt, DESIGN_TEXT_MAX, "%s", text);
                return 0;
            }
        snprintf(why, len, "\"%.40s\" is not one of", text);
        for (int i = 0; ch[i]; i++) {
            size_t n = strlen(why);
            snprintf(why + n, len - n, "%s %s", i ? "," : "", ch[i]);
        }
        return -1;
    }
    case SET_COUNT:
    case SET_REAL: {
        double v;
        char err[256];
        /* a count is a plain number: "100 %" would be taken as 1 */
        if (s->type == SET_COUNT && text[strspn(text, "0123456789 \t.,eE+-")]) {
            snprintf(why, len, "\"%.40s\": a count takes a plain whole number, without a unit", text);
            return -1;
        }
        if (units_parse(text, s->type == SET_COUNT ? DIM_NONE : s->dim, &v, err, sizeof err) != 0) {
            snprintf(why, len, "%s", err);
            return -1;
        }
        if (check_value(id, v, why, len) != 0)
            return -1;
        *num = v;
        return 0;
    }
    }
    snprintf(why, len, "internal error: unknown setting type");
    return -1;
}

/* The value ID takes from a bare libconfig number V. */
int design_value_from_number(settings_id id, double v, double *num, char *why, size_t len)
{
    const settings_info *s = info(id);
    char err[256];
    if (s->type == SET_TEXT) {
        snprintf(why, len, "expected a quoted text (\"...\"), not a number");
        return -1;
    }
    if (s->type == SET_CHOICE) {
        const char *const *ch = settings_choices(id);
        snprintf(why, len, "expected one of");
        for (int i = 0; ch[i]; i++) {
            size_t n = strlen(why);
            snprintf(why + n, len - n, "%s \"%s\"", i ? "," : "", ch[i]);
        }
        size_t n = strlen(why);
        snprintf(why + n, len - n, ", not a number");
        return -1;
    }
    if (units_accept_bare(v, s->type == SET_COUNT ? DIM_NONE : s->dim, &v, err, sizeof err) != 0) {
        snprintf(why, len, "%s", err);
        return -1;
    }
    if (check_value(id, v, why, len) != 0)
        return -1;
    *num = v;
    return 0;
}

void design_assign(design *d, settings_id id, double num, const char *txt, const char *origin)
{
    if (info(id)->type == SET_TEXT || info(id)->type == SET_CHOICE)
        snprintf(d->text[id], DESIGN_TEXT_MAX, "%s", txt);
    else
        d->num[id] = num + 0.0; /* -0 becomes 0 */
    d->given[id] = 1;
    snprintf(d->origin[id], DESIGN_ORIGIN_MAX, "%s", origin);
}

void design_assign_number(design *d, settings_id id, double num)
{
    d->num[id] = num + 0.0; /* -0 becomes 0 */
    d->given[id] = 1;
}

void design_clear(design *d, settings_id id)
{
    d->num[id] = NAN;
    d->given[id] = 0;
    d->origin[id][0] = '\0';
}

/* ---- init, get ----------------------------------------------------------- */

void design_init(design *d)
{
    memset(d, 0, sizeof *d);
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = info((settings_id)i);
        switch (s->type) {
        case SET_REAL:
        case SET_COUNT:
            /* NaN: a required value not yet given, or a default that follows
             * another key (read it with design_get). */
            d->num[i] = (s->flags & (SETF_REQUIRED | SETF_DEFAULT_FROM | SETF_OPTIONAL)) ? NAN : s->def;
            break;
        case SET_CHOICE:
            snprintf(d->text[i], DESIGN_TEXT_MAX, "%s", settings_choices(i)[0]);
            break;
        case SET_TEXT:
            break;
        }
    }
}

/* ---- derivation from datasheet figures ----------------------------------
 * As Simscape's DC Motor block does when the circuit values are not given:
 *   at no load   U_N = R I_0 + k w_0          (k = k_e = k_t in SI)
 *   at stall     I_s = U_N / R,  M_H = k I_s  (friction neglected at stall)
 * so from U_N, w_0, I_0 and I_s:  R = U_N / I_s, k = (U_N - R I_0) / w_0;
 * from U_N, w_0, I_0 and M_H:     k = U_N / (U_N I_0 / M_H + w_0), R = k U_N / M_H;
 * and the no-load losses k I_0 = M_R + F w_0 give the viscous friction
 * F = (k I_0 - M_R) / w_0 when it is not printed. */

static int has(const design *d, settings_id id)
{
    return d->given[id] && isfinite(d->num[id]);
}

/* k and R from the datasheet figures; HOW names the parameterisation. */
static int datasheet_k_r(const design *d, double *k, double *R, const char **how)
{
    double U = d->num[S_MOTOR_VN], w0 = d->num[S_MOTOR_N0];
    double I0 = has(d, S_MOTOR_I0) ? d->num[S_MOTOR_I0] : 0.0;
    if (!has(d, S_MOTOR_VN) || !has(d, S_MOTOR_N0))
        return 0;
    if (has(d, S_MOTOR_IS)) {
        *R = has(d, S_MOTOR_R) ? d->num[S_MOTOR_R] : U / d->num[S_MOTOR_IS];
        *k = (U - *R * I0) / w0;
        *how = "nominal voltage, no-load speed and current, stall current";
    } else if (has(d, S_MOTOR_TS)) {
        double Ts = d->num[S_MOTOR_TS];
        if (has(d, S_MOTOR_R)) {
            *R = d->num[S_MOTOR_R];
            *k = Ts * *R / U;
        } else {
            *k = U / (U * I0 / Ts + w0);
            *R = *k * U / Ts;
        }
        *how = "nominal voltage, no-load speed and current, stall torque";
    } else {
        return 0;
    }
    return *k > 0 && *R > 0 && isfinite(*k) && isfinite(*R);
}

/* The motor constant in SI: given k_e or k_t, else from the datasheet. */
static int motor_k(const design *d, double *k)
{
    double R;
    const char *how;
    if (has(d, S_MOTOR_KT)) { *k = d->num[S_MOTOR_KT]; return 1; }
    if (has(d, S_MOTOR_KE)) { *k = d->num[S_MOTOR_KE]; return 1; }
    return datasheet_k_r(d, k, &R, &how);
}

static int derive(const design *d, settings_id id, double *v, char *how, size_t len)
{
    double k, R;
    const char *sheet;
    char dummy[8];
    if (!how) { how = dummy; len = sizeof dummy; }
    if (d->given[id] || !(info(id)->flags & SETF_DERIVABLE))
        return 0;
    switch (id) {
    case S_MOTOR_KE:
    case S_MOTOR_KT: {
        settings_id other = id == S_MOTOR_KE ? S_MOTOR_KT : S_MOTOR_KE;
        if (has(d, other)) {
            *v = d->num[other];
            snprintf(how, len, "from the %s (k_e = k_t in SI)",
                     id == S_MOTOR_KE ? "torque constant" : "back-EMF constant");
            return 1;
        }
        if (datasheet_k_r(d, &k, &R, &sheet)) {
            *v = k;
            snprintf(how, len, "from the %s", sheet);
            return 1;
        }
        return 0;
    }
    case S_MOTOR_R:
        if (has(d, S_MOTOR_VN) && has(d, S_MOTOR_IS)) {
            *v = d->num[S_MOTOR_VN] / d->num[S_MOTOR_IS];
            snprintf(how, len, "nominal voltage / stall current");
            return 1;
        }
        if (has(d, S_MOTOR_VN) && has(d, S_MOTOR_TS) && motor_k(d, &k)) {
            *v = k * d->num[S_MOTOR_VN] / d->num[S_MOTOR_TS];
            snprintf(how, len, "k x nominal voltage / stall torque");
            return 1;
        }
        if (datasheet_k_r(d, &k, &R, &sheet)) {
            *v = R;
            snprintf(how, len, "from the %s", sheet);
            return 1;
        }
        return 0;
    case S_MOTOR_F:
        if (has(d, S_MOTOR_I0) && has(d, S_MOTOR_N0) && motor_k(d, &k)) {
            double mr = has(d, S_MOTOR_TF) ? d->num[S_MOTOR_TF] : 0.0;
            *v = fmax(0.0, (k * d->num[S_MOTOR_I0] - mr) / d->num[S_MOTOR_N0]);
            snprintf(how, len, "from the no-load current: (k I_0 - M_R) / n_0");
            return 1;
        }
        return 0;
    default:
        return 0;
    }
}

int design_derivation(const design *d, settings_id id, char *how, size_t len)
{
    double v;
    return valid_id(id) && derive(d, id, &v, how, len);
}

/* design_get's value of a key not given: its default's source key, or
 * derived from others, or its default (kept out of design_get, whose
 * common case then needs no stack frame). */
static double get_not_given(const design *d, settings_id id, unsigned flags)
{
    double v;
    if (flags & SETF_DEFAULT_FROM) {
        settings_id from = settings_default_from(id);
        if (from != id)
            return design_get(d, from);
        return info(id)->def;
    }
    if (derive(d, id, &v, NULL, 0))
        return v;
    return d->num[id];
}

double design_get(const design *d, settings_id id)
{
    if (!valid_id(id))
        return NAN;
    /* a value given (the file, a preset, --set) is the value: the common
     * case, taken first (a Monte Carlo sample reads ~75 of them) */
    if (d->given[id])
        return d->num[id];
    unsigned flags = info(id)->flags;
    if (!(flags & (SETF_DEFAULT_FROM | SETF_DERIVABLE)))
        return d->num[id];
    return get_not_given(d, id, flags);
}

/* ---- --set and the sheet ------------------------------------------------- */

ds_status design_set_text(design *d, settings_id id, const char *value, const char *origin, diag *e)
{
    char why[WHY_MAX], key[96], txt[DESIGN_TEXT_MAX] = "";
    double num = 0.0;
    if (!origin)
        origin = "--set";
    if (!valid_id(id))
        return diag_fail(e, DS_ERR_INPUT, "%s: no such setting", origin);
    if (design_value_from_text(id, value ? value : "", &num, txt, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s: %s: %s", origin, design_key_name(id, key), why);
    design_assign(d, id, num, txt, origin);
    return DS_OK;
}

ds_status design_set_value(design *d, settings_id id, double si, const char *origin, diag *e)
{
    char why[WHY_MAX], key[96];
    if (!origin)
        origin = "--set";
    if (!valid_id(id) || (info(id)->type != SET_REAL && info(id)->type != SET_COUNT))
        return diag_fail(e, DS_ERR_INPUT, "%s: not a numeric setting", origin);
    if (check_value(id, si, why, sizeof why) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s: %s: %s", origin, design_key_name(id, key), why);
    design_assign(d, id, si, "", origin);
    return DS_OK;
}

int design_check_value(settings_id id, double si, char *why, size_t len)
{
    if (!valid_id(id))
        return -1;
    return check_value(id, si, why, len);
}

/* ---- cases applied ------------------------------------------------------ */

const design_case *design_find_case(const design *d, const char *name)
{
    for (size_t k = 0; k < d->ncases; k++)
        if (strcmp(d->cases[k].name, name) == 0)
            return &d->cases[k];
    return NULL;
}

ds_status design_apply_case(design *d, const design_case *c, diag *e)
{
    char why[WHY_MAX], key[96], origin[DESIGN_ORIGIN_MAX];
    for (size_t k = 0; k < c->n; k++)
        if (check_value(c->o[k].key, c->o[k].value, why, sizeof why) != 0)
            return diag_fail(e, DS_ERR_INPUT, "%s: cases.%s.%s: %s", c->o[k].origin[0] ? c->o[k].origin : "--set",
                             c->name, design_key_name(c->o[k].key, key), why);
    for (size_t k = 0; k < c->n; k++) {
        snprintf(origin, sizeof origin, "case %s (%s)", c->name, c->o[k].origin);
        design_assign(d, c->o[k].key, c->o[k].value, "", origin);
    }
    return DS_OK;
}

size_t design_drop_case_values(design *d, settings_id key, char *names, size_t len)
{
    size_t dropped = 0, used = 0;
    if (len)
        names[0] = '\0';
    for (size_t c = 0; c < d->ncases; c++) {
        design_case *dc = &d->cases[c];
        for (size_t k = 0; k < dc->n; k++) {
            if (dc->o[k].key != key)
                continue;
            if (used < len)
                used += (size_t)snprintf(names + used, len - used, "%s%s (%.6g%s%s)", dropped ? ", " : "", dc->name,
                                         dc->o[k].value / settings_display_factor(key),
                                         info(key)->display_unit[0] ? " " : "", info(key)->display_unit);
            memmove(&dc->o[k], &dc->o[k + 1], (dc->n - k - 1) * sizeof dc->o[0]);
            dc->n--;
            dropped++;
            break;
        }
    }
    return dropped;
}

void design_add_note(design *d, const char *text)
{
    if (d->nnotes < DESIGN_NOTES_MAX)
        snprintf(d->notes[d->nnotes++], sizeof d->notes[0], "%s", text);
}

void design_notes(const design *d, diag_warnings *n)
{
    static const settings_id sources[PRESET_KINDS] = { S_MOTOR_SOURCE, S_GEAR_SOURCE, S_PANEL_SOURCE };
    for (int k = 0; k < PRESET_KINDS; k++) {
        if (!d->preset[k][0])
            continue;
        const char *src = d->text[sources[k]];
        diag_warn(n, "%s: preset %s%s%s", preset_kind_group((preset_kind)k), d->preset[k],
                  src[0] ? "; source: " : "", src);
    }
    for (int i = 0; i < S_COUNT; i++) {
        char how[200], val[64], key[96];
        if (!design_derivation(d, (settings_id)i, how, sizeof how))
            continue;
        design_format_value(d, (settings_id)i, val, sizeof val);
        diag_warn(n, "%s = %s %s, derived %s", design_key_name((settings_id)i, key), val,
                  info((settings_id)i)->display_unit, how);
    }
    for (size_t k = 0; k < d->nnotes; k++)
        diag_warn(n, "%s", d->notes[k]);
}

/* ---- validation and warnings --------------------------------------------- */

ds_status design_validate(const design *d, diag *e)
{
    char key[96], why[WHY_MAX];
    int first = -1, more = 0;
    char also[512] = "";

    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = info((settings_id)i);
        if (!(s->flags & SETF_REQUIRED) || isfinite(design_get(d, (settings_id)i)))
            continue;
        if (first < 0) {
            first = i;
        } else {
            size_t n = strlen(also);
            snprintf(also + n, sizeof also - n, "%s%s", more ? ", " : "", design_key_name((settings_id)i, key));
            more++;
        }
    }
    if (first >= 0) {
        char in[1100];
        if (d->path[0])
            snprintf(in, sizeof in, "in %s", d->path);
        else
            snprintf(in, sizeof in, "no design file loaded");
        return diag_fail(e, DS_ERR_INPUT, "%s: required value missing (%s)%s%s", design_key_name((settings_id)first, key),
                         in, more ? "; also missing: " : "", also);
    }
    for (int i = 0; i < S_COUNT; i++) {
        const settings_info *s = info((settings_id)i);
        double v = design_get(d, (settings_id)i);
        if ((s->flags & SETF_OPTIONAL) && !isfinite(v))
            continue; /* a datasheet figure not given */
        if ((s->type == SET_REAL || s->type == SET_COUNT) && check_value((settings_id)i, v, why, sizeof why) != 0)
            return diag_fail(e, DS_ERR_INPUT, "%s: %s (%s)", design_key_name((settings_id)i, key), why,
                             where(d, (settings_id)i));
        if (s->type == SET_CHOICE) {
            double dummy;
            char txt[DESIGN_TEXT_MAX];
            if (design_value_from_text((settings_id)i, d->text[i], &dummy, txt, why, sizeof why) != 0)
                return diag_fail(e, DS_ERR_INPUT, "%s: %s (%s)", design_key_name((settings_id)i, key), why,
                                 where(d, (settings_id)i));
        }
    }

    double start = d->num[S_DEPLOY_START], latch = d->num[S_DEPLOY_LATCH];
    if (!(latch > start))
        return diag_fail(e, DS_ERR_INPUT,
                         "deployment.latch_angle (%.6g deg, %s) must be beyond deployment.start_angle "
                         "(%.6g deg, %s)", latch / UNITS_DEG, where(d, S_DEPLOY_LATCH), start / UNITS_DEG,
                         where(d, S_DEPLOY_START));
    if (strcmp(d->text[S_SIM_MODEL], "full") == 0 && !(d->num[S_MOTOR_L] > 0.0))
        return diag_fail(e, DS_ERR_INPUT,
                         "simulation.model: \"full\" (%s) needs motor.inductance > 0 (it is %.6g H, %s)",
                         where(d, S_SIM_MODEL), d->num[S_MOTOR_L], where(d, S_MOTOR_L));
    if (!(design_get(d, S_MOTOR_R) + d->num[S_CIRCUIT_REXT] > 0.0))
        return diag_fail(e, DS_ERR_INPUT, "circuit.external_resistance: R + R_ext must be above 0 ohm (%s)",
                         where(d, S_CIRCUIT_REXT));
    return DS_OK;
}

/* Within 5 % of X. */
static int near(double f, double x)
{
    return fabs(f / x - 1.0) <= 0.05;
}

/* A lower limit above the upper limit of the same quantity: no design can
 * pass them both, which is rarely what was meant. */
static void contradictory_limits(const design *d, diag_warnings *w)
{
    static const settings_id pairs[][2] = { { S_REQ_TIME_MIN, S_REQ_TIME_MAX },
                                            { S_REQ_LATCH_SPEED_MIN, S_REQ_LATCH_SPEED },
                                            { S_REQ_LATCH_ENERGY_MIN, S_REQ_LATCH_ENERGY } };
    for (size_t k = 0; k < sizeof pairs / sizeof pairs[0]; k++) {
        double lo = design_get(d, pairs[k][0]), hi = design_get(d, pairs[k][1]);
        if (!(isfinite(lo) && isfinite(hi) && lo > hi))
            continue;
        char a[96], b[96];
        double f = settings_display_factor(pairs[k][0]);
        diag_warn_about(w, DIAG_W_LIMITS_CONTRADICT, DIAG_KEYS(pairs[k][0], pairs[k][1]),
                        "%s = %.6g %s is above %s = %.6g %s: no design can meet both",
                        design_key_name(pairs[k][0], a), lo / f, info(pairs[k][0])->display_unit,
                        design_key_name(pairs[k][1], b), hi / f, info(pairs[k][1])->display_unit);
    }
}

void design_physics_warnings(const design *d, diag_warnings *w)
{
    contradictory_limits(d, w);
    double ke = design_get(d, S_MOTOR_KE), kt = design_get(d, S_MOTOR_KT);
    if (isfinite(ke) && isfinite(kt) && ke > 0.0 && kt > 0.0 && !near(ke / kt, 1.0)) {
        double r = ke / kt, f = r > 1.0 ? r : 1.0 / r;
        const char *hint;
        if (near(f, 2.0 * UNITS_PI))
            hint = "a factor of 2*pi points to a value per rev/s, not per rad/s";
        else if (near(f, 60.0 / (2.0 * UNITS_PI)))
            hint = "a factor of 60/(2*pi) = 9.55 points to a value per rpm taken as per rad/s";
        else if (near(f, 60.0))
            hint = "a factor of 60 points to a value per minute taken as per second";
        else if (near(f, 1000.0))
            hint = "a factor of 1000 points to a slipped milli prefix (mV, mNm)";
        else
            hint = "check both against the datasheet";
        /* whole numbers from 100 on, and beyond 1e9 %g's: never a number cut */
        char num[32], rel[48];
        snprintf(num, sizeof num, f < 100.0 || f >= 1e9 ? "%.3g" : "%.0f", f);
        snprintf(rel, sizeof rel, r > 1.0 ? "%s x" : "1/%s of", num);
        diag_warn_about(w, DIAG_W_KE_KT, DIAG_KEYS(S_MOTOR_KE, S_MOTOR_KT),
                        "motor.back_emf_constant (%.4g V s/rad) is %s motor.torque_constant (%.4g N m/A); "
                        "in SI they are equal: %s", ke, rel, kt, hint);
    }

    /* the datasheet's own figures against each other */
    double R = design_get(d, S_MOTOR_R), J = design_get(d, S_MOTOR_J);
    if (has(d, S_MOTOR_R) && has(d, S_MOTOR_VN) && has(d, S_MOTOR_IS)) {
        double r2 = d->num[S_MOTOR_VN] / d->num[S_MOTOR_IS];
        if (!near(R / r2, 1.0))
            diag_warn_about(w, DIAG_W_R_DATASHEET, DIAG_KEYS(S_MOTOR_R),
                            "motor.terminal_resistance (%.4g ohm) differs from nominal_voltage / stall_current "
                            "(%.4g ohm) by %.0f %%: check the datasheet", R, r2, 100.0 * fabs(R / r2 - 1.0));
    }
    if (has(d, S_MOTOR_TAU_M) && isfinite(R) && J > 0 && isfinite(ke) && isfinite(kt)) {
        double tau = R * J / (ke * kt), tm = d->num[S_MOTOR_TAU_M];
        if (fabs(tau / tm - 1.0) > 0.1)
            diag_warn_about(w, DIAG_W_TAU_M, DIAG_KEYS(S_MOTOR_TAU_M),
                            "motor.mechanical_time_constant (%.4g ms) differs from R J / (k_e k_t) = %.4g ms "
                            "by %.0f %%: check R, J, k_e and k_t", tm * 1e3, tau * 1e3, 100.0 * fabs(tau / tm - 1.0));
    }

    double ks = d->num[S_SPRING_K], pre = d->num[S_SPRING_PRE], latch = d->num[S_DEPLOY_LATCH];
    double n = d->num[S_GEAR_N], eta_b = design_get(d, S_GEAR_ETA_B);
    double friction = d->num[S_PANEL_TF] + d->num[S_PANEL_HARNESS] + d->num[S_GEAR_TF]
                      + n * design_get(d, S_MOTOR_TF) / eta_b;
    double spring = ks * (pre - latch);
    if (isfinite(spring) && isfinite(friction) && spring <= friction)
        diag_warn_about(w, DIAG_W_SPRING_FRICTION, DIAG_KEYS(S_SPRING_K),
                        "the spring torque at the latch (%.4g N m) does not exceed the friction (%.4g N m): "
                        "the panel may come to rest before latching", spring, friction);
    if (isfinite(pre) && isfinite(latch) && pre <= latch)
        diag_warn_about(w, DIAG_W_PRELOAD_LATCH, DIAG_KEYS(S_SPRING_PRE, S_DEPLOY_LATCH),
                        "spring.preload_angle (%.6g deg) is not beyond deployment.latch_angle (%.6g deg): "
                        "the spring pushes back before the latch", pre / UNITS_DEG, latch / UNITS_DEG);
}

void design_format_value(const design *d, settings_id id, char *buf, size_t len)
{
    if (!len)
        return;
    buf[0] = '\0';
    if (!valid_id(id))
        return;
    const settings_info *s = info(id);
    double v = design_get(d, id);
    switch (s->type) {
    case SET_TEXT:
    case SET_CHOICE:
        snprintf(buf, len, "%s", d->text[id]);
        return;
    case SET_COUNT:
        if (isfinite(v))
            snprintf(buf, len, "%.0f", v);
        return;
    case SET_REAL:
        break;
    }
    if (!isfinite(v))
        return;
    snprintf(buf, len, "%.6g", v / settings_display_factor(id));
}
