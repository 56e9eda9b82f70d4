/* SPDX-License-Identifier: MIT */
/* test_design_edit: `w` over an existing design keeps what the user wrote
 * and changes only the values that changed, in the unit their line had:
 * flat groups and the nested ones (cases, tolerances, requirements inside
 * cases), on every shipped design. */
#include "testutil.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "design_edit.h"
#include "units.h"
#include "design_read.h"
#include "preset.h"

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        fail_msg("cannot read %s", path);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strdup(buf);
}

static void load(design *d, const char *text, const char *name)
{
    diag e = { "" };
    design_init(d);
    if (design_load_string(d, text, name, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

/* Lines of A missing from B (a newline-separated list), for messages. */
static int lines_missing(const char *a, const char *b, char *which, size_t len)
{
    int missing = 0;
    which[0] = '\0';
    const char *p = a;
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        char line[512];
        snprintf(line, sizeof line, "%.*s", (int)n, p);
        int found = 0;
        for (const char *q = b; (q = strstr(q, line)) != NULL; q++)
            if ((q == b || q[-1] == '\n') && (q[n] == '\n' || q[n] == '\0')) {
                found = 1;
                break;
            }
        if (!found) {
            missing++;
            size_t l = strlen(which);
            snprintf(which + l, len - l, "[%s] ", line);
        }
        p += n + (nl ? 1 : 0);
    }
    return missing;
}

static void all_values_equal(const design *a, const design *b)
{
    for (int i = 0; i < S_COUNT; i++) {
        settings_id id = (settings_id)i;
        if (settings_table[i].type == SET_TEXT || settings_table[i].type == SET_CHOICE) {
            assert_string_equal(a->text[i], b->text[i]);
            continue;
        }
        double x = design_get(a, id), y = design_get(b, id);
        if (!(isnan(x) && isnan(y)) && memcmp(&x, &y, sizeof x) != 0)
            fail_msg("%s.%s: %.17g != %.17g", settings_table[i].group, settings_table[i].name, x, y);
    }
}

/* Whether key I reads the same in A and B. */
static int same_bits_value(const design *a, const design *b, int i)
{
    double x = design_get(a, (settings_id)i), y = design_get(b, (settings_id)i);
    return memcmp(&x, &y, sizeof x) == 0;
}

static void an_unchanged_design_leaves_the_file_byte_for_byte(void **state)
{
    (void)state;
    char *text = slurp("configs/paper-table1.cfg"), *out = NULL;
    design d;
    diag e = { "" };
    int n = -1;
    load(&d, text, "configs/paper-table1.cfg");
    assert_int_equal(design_edit_text(&d, text, "configs/paper-table1.cfg", &out, &n, &e), DS_OK);
    assert_string_equal(out, text);
    assert_int_equal(n, 0);
    free(out);
    free(text);
}

static void a_changed_value_is_rewritten_in_its_unit_and_nothing_else_changes(void **state)
{
    (void)state;
    char *text = slurp("configs/paper-table1.cfg"), *out = NULL, which[2048];
    design d, back;
    diag e = { "" };
    int n = 0;
    load(&d, text, "configs/paper-table1.cfg");
    /* as the sheet does: typed in the row's unit */
    assert_int_equal(design_set_text(&d, S_MOTOR_L, "0.2 mH", "the sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_CIRCUIT_REXT, "47 ohm", "the sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_SPRING_PRE, "170 deg", "the sheet", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, text, "configs/paper-table1.cfg", &out, &n, &e), DS_OK);
    assert_int_equal(n, 3);
    /* in the unit each line had, shortest exact decimal, comment kept */
    assert_non_null(strstr(out, "inductance = \"0.0002 H\";               # Table I: L = 18 x 10^-5 H"));
    assert_non_null(strstr(out, "external_resistance = \"47 ohm\";       # sec. VI-B"));
    assert_non_null(strstr(out, "preload_angle = \"170 deg\";"));
    assert_null(strstr(out, "0000000"));
    /* every other line as it was: exactly three lines of the original gone */
    assert_int_equal(lines_missing(text, out, which, sizeof which), 3);
    assert_non_null(strstr(which, "inductance"));
    assert_non_null(strstr(which, "external_resistance"));
    assert_non_null(strstr(which, "preload_angle"));
    /* and it loads to the edited design */
    load(&back, out, "configs/paper-table1.cfg");
    all_values_equal(&d, &back);
    free(out);
    free(text);
}

static void a_key_the_file_lacks_is_added_in_its_group_and_a_missing_group_at_the_end(void **state)
{
    (void)state;
    const char *text =
        "# my design\n"
        "motor = {\n"
        "  terminal_resistance = \"4.09 ohm\";  # datasheet\n"
        "  back_emf_constant = \"16 mNm/A\";\n"
        "  torque_constant = \"16 mNm/A\";\n"
        "};\n"
        "gearbox = { ratio = 159; };\n"
        "panel = { inertia = \"0.18 kg m^2\"; };\n"
        "spring = { stiffness = 0.15; preload_angle = \"180 deg\"; };  // note\n";
    design d, back;
    diag e = { "" };
    char *out = NULL;
    int n = 0;
    load(&d, text, "mine.cfg");
    assert_int_equal(design_set_text(&d, S_MOTOR_L, "180 uH", "the sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_GEAR_ETA, "0.8", "the sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_CIRCUIT_REXT, "30 ohm", "the sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_SPRING_K, "0.2 N m/rad", "the sheet", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, text, "mine.cfg", &out, &n, &e), DS_OK);
    assert_int_equal(n, 4);
    /* in the motor group, before its brace, in the row's display unit */
    const char *motor = strstr(out, "motor = {"), *brace = strstr(motor, "};");
    const char *l = strstr(out, "  inductance = \"180 uH\";");
    assert_non_null(l);
    assert_true(l > motor && l < brace);
    /* a one-line group gets it before its brace too */
    const char *gear = strstr(out, "gearbox = {");
    const char *eta = strstr(out, "efficiency = ");
    assert_true(eta > gear && eta < strstr(gear, "};"));
    /* a bare SI number stays bare */
    assert_non_null(strstr(out, "stiffness = 0.2;"));
    assert_non_null(strstr(out, "// note"));
    assert_non_null(strstr(out, "# my design"));
    assert_non_null(strstr(out, "circuit = {\n"));
    load(&back, out, "mine.cfg");
    all_values_equal(&d, &back);
    free(out);
}

static void a_preset_name_is_kept_and_a_change_overrides_it_in_the_file(void **state)
{
    (void)state;
    char *text = slurp("configs/default.cfg"), *out = NULL;
    design d, back;
    diag e = { "" };
    int n = 0;
    load(&d, text, "configs/default.cfg");
    assert_int_equal(design_set_text(&d, S_MOTOR_R, "4.5 ohm", "the sheet", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, text, "configs/default.cfg", &out, &n, &e), DS_OK);
    assert_int_equal(n, 1);
    /* the preset line keeps the comment the user wrote after it */
    assert_non_null(strstr(out, "preset = \"faulhaber-2232u012sr\";     # R 4.09 ohm, k_e 1.68 mV/rpm"));
    assert_non_null(strstr(out, "terminal_resistance = \"4.5 ohm\";"));
    assert_non_null(strstr(out, "gearbox = \"faulhaber-22-7-159\";"));
    load(&back, out, "configs/default.cfg");
    all_values_equal(&d, &back);
    assert_string_equal(back.preset[0], "faulhaber-2232u012sr");
    free(out);
    free(text);
}

static void a_picked_preset_replaces_the_name(void **state)
{
    (void)state;
    char *text = slurp("configs/default.cfg"), *out = NULL;
    design d, back;
    diag e = { "" };
    int n = 0;
    load(&d, text, "configs/default.cfg");
    assert_int_equal(design_use_preset(&d, "motor", "maxon-re25-118752", "configs/default.cfg", "the picker", &e),
                     DS_OK);
    assert_int_equal(design_edit_text(&d, text, "configs/default.cfg", &out, &n, &e), DS_OK);
    assert_non_null(strstr(out, "motor = \"maxon-re25-118752\";"));
    assert_null(strstr(out, "= \"faulhaber-2232u012sr\""));
    load(&back, out, "configs/default.cfg");
    all_values_equal(&d, &back);
    free(out);
    free(text);
}

static void numbers_in_a_unit_are_the_shortest_that_read_back(void **state)
{
    (void)state;
    char b[64], err[128];
    double l;
    /* what "180 uH" reads as is 180 * 1e-6, one ulp off the literal 180e-6 */
    assert_int_equal(units_parse("180 uH", DIM_INDUCTANCE, &l, err, sizeof err), 0);
    design_edit_number_in_unit(l, DIM_INDUCTANCE, "uH", b, sizeof b);
    assert_string_equal(b, "180");
    design_edit_number_in_unit(180e-6, DIM_INDUCTANCE, "uH", b, sizeof b);
    assert_string_equal(b, "180.00000000000003");
    design_edit_number_in_unit(0.00018, DIM_INDUCTANCE, "H", b, sizeof b);
    assert_string_equal(b, "0.00018");
    design_edit_number_in_unit(1.0 / 3.0, DIM_NONE, "", b, sizeof b);
    assert_string_equal(b, "0.3333333333333333");
    design_edit_number_in_unit(90 * UNITS_DEG, DIM_ANGLE, "deg", b, sizeof b);
    assert_string_equal(b, "90");
}

/* T_K = t_C + 273.15 by the Celsius scale's definition: a temperature
 * written in C is rewritten in C (it was "a change cannot be made in
 * place"), and one in K reads "243.15", not "243.14999999999998". */
static void a_changed_temperature_is_written_in_the_unit_of_its_line(void **state)
{
    (void)state;
    const char *all =
        "motor = { terminal_resistance = \"4.09 ohm\"; inductance = \"180 uH\";\n"
        "  back_emf_constant = \"16 mNm/A\"; torque_constant = \"16 mNm/A\";\n"
        "  rotor_inertia = \"3.8 gcm^2\"; reference_temperature = \"300 K\"; };\n"
        "gearbox = { ratio = 159; efficiency = \"80 %\"; };\n"
        "panel = { inertia = \"0.18 kg m^2\"; };\n"
        "spring = { stiffness = \"0.15 N m/rad\"; preload_angle = \"180 deg\"; };\n"
        "environment = { temperature = \"-40 C\"; };  # cold soak\n";
    char *out = NULL;
    design d, back;
    diag e = { "" };
    int changed = 0;
    load(&d, all, "t.cfg");
    assert_int_equal(design_set_text(&d, S_ENV_T, "-39 C", "the sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_MOTOR_TREF, "243.15 K", "the sheet", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, all, "t.cfg", &out, &changed, &e), DS_OK);
    assert_int_equal(changed, 2);
    assert_non_null(strstr(out, "temperature = \"-39 C\"; };  # cold soak"));
    assert_non_null(strstr(out, "reference_temperature = \"243.15 K\";"));
    load(&back, out, "t.cfg");
    all_values_equal(&d, &back);
    char b[64], err[128];
    double t;
    assert_int_equal(units_parse("-40 C", DIM_TEMPERATURE, &t, err, sizeof err), 0);
    design_edit_number_in_unit(t, DIM_TEMPERATURE, "C", b, sizeof b);
    assert_string_equal(b, "-40");
    design_edit_number_in_unit(t, DIM_TEMPERATURE, "K", b, sizeof b);
    assert_string_equal(b, "233.14999999999998"); /* that double, in K */
    assert_int_equal(units_parse("85 degC", DIM_TEMPERATURE, &t, err, sizeof err), 0);
    design_edit_number_in_unit(t, DIM_TEMPERATURE, "degC", b, sizeof b);
    assert_string_equal(b, "85");
    free(out);
}

static void a_file_that_does_not_load_is_refused(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char *out = (char *)1;
    char *text = slurp("configs/paper-table1.cfg");
    load(&d, text, "x.cfg");
    assert_int_not_equal(design_edit_text(&d, "motor = { nonsense", "x.cfg", &out, NULL, &e), DS_OK);
    assert_null(out);
    free(text);
}


/* ---- nested groups: cases, tolerances, requirements inside cases ------ */

/* Fail unless A and B have the same cases and tolerances, bit for bit. */
static void cases_and_tolerances_equal(const design *a, const design *b)
{
    assert_int_equal(a->ncases, b->ncases);
    for (size_t c = 0; c < a->ncases; c++) {
        assert_string_equal(a->cases[c].name, b->cases[c].name);
        assert_int_equal(a->cases[c].n, b->cases[c].n);
        for (size_t k = 0; k < a->cases[c].n; k++) {
            assert_int_equal(a->cases[c].o[k].key, b->cases[c].o[k].key);
            assert_memory_equal(&a->cases[c].o[k].value, &b->cases[c].o[k].value, sizeof(double));
        }
    }
    assert_int_equal(a->ntol, b->ntol);
    for (size_t k = 0; k < a->ntol; k++) {
        assert_int_equal(a->tol[k].key, b->tol[k].key);
        assert_int_equal(a->tol[k].relative, b->tol[k].relative);
        assert_int_equal(a->tol[k].dist, b->tol[k].dist);
        assert_memory_equal(&a->tol[k].amount, &b->tol[k].amount, sizeof(double));
    }
}

static int nlines(const char *t)
{
    int n = 0;
    for (; *t; t++)
        n += *t == '\n';
    return n;
}

/* Line N (1-based) of T into BUF. */
static void line_of(const char *t, int n, char *buf, size_t len)
{
    for (int i = 1; i < n && t; i++) {
        t = strchr(t, '\n');
        if (t)
            t++;
    }
    if (!t) {
        buf[0] = '\0';
        return;
    }
    const char *nl = strchr(t, '\n');
    snprintf(buf, len, "%.*s", (int)(nl ? (size_t)(nl - t) : strlen(t)), t);
}

static int number_char(char c)
{
    return (c >= '0' && c <= '9') || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-' || c == ',';
}

/* Fail unless OUT is TEXT with line LINE (1-based) alone changed, and on
 * it only a number (the unit, the comment, the rest of the line kept). */
static void only_a_number_on_line_changed(const char *text, const char *out, int line, const char *what)
{
    if (nlines(text) != nlines(out))
        fail_msg("%s: %d lines became %d:\n%s", what, nlines(text), nlines(out), out);
    for (int i = 1; i <= nlines(text) + 1; i++) {
        char a[600], b[600];
        line_of(text, i, a, sizeof a);
        line_of(out, i, b, sizeof b);
        if (i != line) {
            if (strcmp(a, b) != 0)
                fail_msg("%s: line %d changed too: [%s] -> [%s]", what, i, a, b);
            continue;
        }
        if (strcmp(a, b) == 0)
            fail_msg("%s: line %d did not change: [%s]", what, i, a);
        size_t la = strlen(a), lb = strlen(b), p = 0, q = 0;
        while (p < la && p < lb && a[p] == b[p])
            p++;
        while (q < la - p && q < lb - p && a[la - 1 - q] == b[lb - 1 - q])
            q++;
        for (size_t k = p; k < la - q; k++)
            if (!number_char(a[k]))
                fail_msg("%s: line %d: more than its number changed: [%s] -> [%s]", what, i, a, b);
        for (size_t k = p; k < lb - q; k++)
            if (!number_char(b[k]))
                fail_msg("%s: line %d: more than its number changed: [%s] -> [%s]", what, i, a, b);
    }
}

/* The line of origin "NAME:LINE" when it is in file NAME, else 0. */
static int origin_line(const char *origin, const char *name)
{
    size_t l = strlen(name);
    if (strncmp(origin, name, l) != 0 || origin[l] != ':')
        return 0;
    return atoi(origin + l + 1);
}

/* A new text for the value of KEY on line LINE of TEXT: its number times
 * 0.8 (1 for 0) in the line's unit.  0 when the line has no plain number. */
static int scaled_text(const char *text, int line, const char *key, char *buf, size_t len)
{
    char l[600];
    line_of(text, line, l, sizeof l);
    char *at = strstr(l, key);
    char *eq = at ? strchr(at, '=') : NULL;
    if (!eq)
        return 0;
    char *v = eq + 1;
    while (*v == ' ')
        v++;
    int quoted = *v == '"';
    if (quoted)
        v++;
    char numtext[64];
    size_t k = 0;
    while (k + 1 < sizeof numtext && (number_char(v[k]) || v[k] == ','))
        numtext[k] = v[k] == ',' ? '.' : v[k], k++;
    numtext[k] = '\0';
    char *end = v + k;
    double x = strtod(numtext, NULL);
    if (k == 0)
        return 0;
    char unit[64] = "";
    if (quoted) {
        const char *close = strchr(end, '"');
        if (!close)
            return 0;
        snprintf(unit, sizeof unit, "%.*s", (int)(close - end), end);
    }
    snprintf(buf, len, "%.6g%s", x == 0 ? 1.0 : x * 0.8, unit);
    return 1;
}

static void edit_ok(const design *d, const char *text, const char *name, char **out)
{
    diag e = { "" };
    int n = 0;
    if (design_edit_text(d, text, name, out, &n, &e) != DS_OK)
        fail_msg("%s: %s", name, e.msg);
    assert_int_equal(n, 1);
}

static void check_reads_back(const design *d, const char *out, const char *name)
{
    design *back = malloc(sizeof *back);
    load(back, out, name);
    all_values_equal(d, back);
    cases_and_tolerances_equal(d, back);
    free(back);
}

/* Every design shipped in configs/ (presets too): a value of a flat group
 * changed, then one inside cases and one inside tolerances where the file
 * has them; each time one line changes, and on it only its number. */
static void edit_one_shipped_design(const char *name)
{
    char *text = slurp(name), *out = NULL, nt[128], why[256], txt[DESIGN_TEXT_MAX];
    design *d = malloc(sizeof *d), *base = malloc(sizeof *base);
    diag e = { "" };
    load(base, text, name);
    /* a flat group's number that this file gives */
    int done = 0;
    for (int i = 0; i < S_COUNT && !done; i++) {
        int line = origin_line(base->origin[i], name);
        if (!line || settings_table[i].type != SET_REAL || !scaled_text(text, line, settings_table[i].name, nt, sizeof nt))
            continue;
        *d = *base;
        if (design_set_text(d, (settings_id)i, nt, "the sheet", &e) != DS_OK || same_bits_value(d, base, i))
            continue;
        edit_ok(d, text, name, &out);
        only_a_number_on_line_changed(text, out, line, name);
        check_reads_back(d, out, name);
        free(out);
        done = 1;
    }
    assert_true(done);
    /* a case's own value */
    if (base->ncases > 0) {
        const design_override *o = &base->cases[0].o[0];
        int line = atoi(strrchr(o->origin, ':') + 1);
        double v;
        assert_true(scaled_text(text, line, settings_table[o->key].name, nt, sizeof nt));
        assert_int_equal(design_value_from_text(o->key, nt, &v, txt, why, sizeof why), 0);
        *d = *base;
        d->cases[0].o[0].value = v;
        edit_ok(d, text, name, &out);
        only_a_number_on_line_changed(text, out, line, name);
        check_reads_back(d, out, name);
        free(out);
    }
    /* a tolerance band */
    if (base->ntol > 0) {
        const design_tolerance *t = &base->tol[base->ntol - 1];
        int line = atoi(strrchr(t->origin, ':') + 1);
        design_tolerance nt_tol;
        assert_true(scaled_text(text, line, settings_table[t->key].name, nt, sizeof nt));
        assert_int_equal(design_cases_tolerance_parse(t->key, nt, &nt_tol, why, sizeof why), 0);
        *d = *base;
        d->tol[base->ntol - 1] = nt_tol;
        edit_ok(d, text, name, &out);
        only_a_number_on_line_changed(text, out, line, name);
        check_reads_back(d, out, name);
        free(out);
    }
    free(d);
    free(base);
    free(text);
}

static int edit_shipped_in(const char *dir)
{
    DIR *dp = opendir(dir);
    struct dirent *de;
    int n = 0;
    assert_non_null(dp);
    while ((de = readdir(dp)) != NULL) {
        char path[512];
        size_t l = strlen(de->d_name);
        if (de->d_name[0] == '.')
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, de->d_name);
        if (l > 4 && strcmp(de->d_name + l - 4, ".cfg") == 0) {
            edit_one_shipped_design(path);
            n++;
        } else if (!strchr(de->d_name, '.')) {
            n += edit_shipped_in(path);
        }
    }
    closedir(dp);
    return n;
}

static void every_shipped_design_is_edited_in_place_one_line_at_a_time(void **state)
{
    (void)state;
    /* the four designs and every preset */
    assert_true(edit_shipped_in("configs") >= 4 + 17 + 2 + 1);
}

/* The file's cases and tolerances as they were: the one flat line that
 * changed is all that changed (it was "its layout is beyond the in-place
 * editor"). */
static void a_flat_change_in_a_file_with_cases_changes_that_line_alone(void **state)
{
    (void)state;
    const char *name = "configs/cases-example.cfg";
    char *text = slurp(name), *out = NULL;
    design d;
    diag e = { "" };
    load(&d, text, name);
    assert_int_equal(design_set_text(&d, S_REQ_TIME_MAX, "2.5 s", "the sheet", &e), DS_OK);
    edit_ok(&d, text, name, &out);
    only_a_number_on_line_changed(text, out, 9, name);
    assert_non_null(strstr(out, "  deploy_time_max = \"2.5 s\";\n"));
    assert_non_null(strstr(out, "@include \"default.cfg\"\n"));
    assert_non_null(strstr(out, "# stiffer grease (example)"));
    check_reads_back(&d, out, name);
    free(out);
    free(text);
}

static const char nested_cfg[] =
    "@include \"default.cfg\"\n"
    "# cases with requirements of their own\n"
    "cases = {\n"
    "  cold = {\n"
    "    environment = { temperature = \"-40 C\"; };  # soak\n"
    "    requirements = {\n"
    "      deploy_time_max = \"3 s\";   # slower when cold\n"
    "    };\n"
    "  };\n"
    "  hot = { environment = { temperature = \"85 C\"; }; };\n"
    "};\n"
    "tolerances = {\n"
    "  spring = { stiffness = \"10 % normal\"; };\n"
    "  motor = {\n"
    "    terminal_resistance = \"0.3 ohm\";  // absolute\n"
    "  };\n"
    "};\n";

static void overrides_are_added_taken_out_and_changed_inside_nested_groups(void **state)
{
    (void)state;
    char *out = NULL, *text = NULL;
    design d, base;
    diag e = { "" };
    int n = 0;
    const char *name = "configs/nested.cfg"; /* @include resolves beside it */
    load(&base, nested_cfg, name);
    /* a requirement inside a case, in its unit, its comment kept */
    d = base;
    for (size_t k = 0; k < d.cases[0].n; k++)
        if (d.cases[0].o[k].key == S_REQ_TIME_MAX)
            d.cases[0].o[k].value = 3.5;
    edit_ok(&d, nested_cfg, name, &out);
    only_a_number_on_line_changed(nested_cfg, out, 7, name);
    assert_non_null(strstr(out, "      deploy_time_max = \"3.5 s\";   # slower when cold\n"));
    check_reads_back(&d, out, name);
    free(out);
    /* an absolute band, a normal one: unit and word kept */
    d = base;
    for (size_t k = 0; k < d.ntol; k++) {
        if (d.tol[k].key == S_MOTOR_R)
            d.tol[k].amount = 0.25;
        if (d.tol[k].key == S_SPRING_K)
            d.tol[k].amount = 12;
    }
    assert_int_equal(design_edit_text(&d, nested_cfg, name, &out, &n, &e), DS_OK);
    assert_int_equal(n, 2);
    assert_non_null(strstr(out, "  spring = { stiffness = \"12 % normal\"; };\n"));
    assert_non_null(strstr(out, "    terminal_resistance = \"0.25 ohm\";  // absolute\n"));
    check_reads_back(&d, out, name);
    free(out);
    /* --set cases.hot.panel.hinge_friction_torque, a new case, a new band,
     * one taken out: each in its place, the rest of the file as it was */
    d = base;
    assert_int_equal(design_set_assignment(&d, "cases.hot.panel.hinge_friction_torque=2 mNm", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "cases.vacuum.environment.air_density=0 kg/m^3", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "cases.vacuum.panel.hinge_friction_torque=1 mNm", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "tolerances.gearbox.efficiency=5 %", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "tolerances.spring.stiffness=0 %", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, nested_cfg, name, &out, &n, &e), DS_OK);
    assert_int_equal(n, 5);
    /* in the key's display unit (N m), one-line groups on their line */
    assert_non_null(strstr(out, "  hot = { environment = { temperature = \"85 C\"; }; panel = { "
                                "hinge_friction_torque = \"0.002 N m\"; }; };\n"));
    const char *vac = strstr(out, "  vacuum = { ");
    assert_non_null(vac);
    const char *eol = strchr(vac, '\n');
    const char *rho = strstr(vac, "environment = { air_density = \"0 kg/m^3\"; };");
    const char *tf = strstr(vac, "panel = { hinge_friction_torque = \"0.001 N m\"; };");
    assert_true(rho && tf && rho < eol && tf < eol);
    /* a band taken out takes its group with it when it was alone there */
    assert_null(strstr(out, "stiffness"));
    assert_null(strstr(out, "spring"));
    assert_non_null(strstr(out, "efficiency = \"5 %\";"));
    assert_non_null(strstr(out, "    environment = { temperature = \"-40 C\"; };  # soak\n"));
    assert_non_null(strstr(out, "@include \"default.cfg\"\n# cases with requirements of their own\n"));
    check_reads_back(&d, out, name);
    free(out);
    /* a file with no cases gets the group at its end */
    text = slurp("configs/paper-table1.cfg");
    load(&base, text, "configs/paper-table1.cfg");
    d = base;
    assert_int_equal(design_set_assignment(&d, "cases.cold.environment.temperature=-40 C", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, text, "configs/paper-table1.cfg", &out, &n, &e), DS_OK);
    assert_int_equal(n, 1);
    assert_true(strncmp(out, text, strlen(text)) == 0);
    assert_non_null(strstr(out + strlen(text), "cases = {\n  cold = { environment = { temperature = \"-40 C\"; }; };\n};\n"));
    check_reads_back(&d, out, "configs/paper-table1.cfg");
    free(out);
    free(text);
}

/* Lists and arrays do not load (a design value is one value), so the
 * editor never meets one: the loader's message says why. */
static void a_file_with_a_list_is_refused_by_the_loader(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char *out = NULL;
    load(&d, nested_cfg, "configs/nested.cfg");
    const char *list = "circuit = { external_resistance = ( \"50 ohm\", \"40 ohm\" ); };\n";
    assert_int_equal(design_edit_text(&d, list, "configs/list.cfg", &out, NULL, &e), DS_ERR_INPUT);
    assert_null(out);
    assert_non_null(strstr(e.msg, "not a group or list"));
}

/* Issue 27, item 3: a preset picked over a file that gives the motor's
 * values itself: the value the preset derives (viscous friction, from the
 * no-load figures) is taken out of the file, so that it is derived again. */
static void a_picked_preset_takes_out_a_value_it_derives(void **state)
{
    (void)state;
    const char *name = "configs/paper-table1.cfg";
    char *text = slurp(name), *out = NULL;
    design d;
    diag e = { "" };
    int n = 0;
    load(&d, text, name);
    assert_int_equal(design_use_preset(&d, "motor", "maxon-re25-118752", name, "the picker", &e), DS_OK);
    assert_int_equal(design_derivation(&d, S_MOTOR_F, NULL, 0), 1);
    if (design_edit_text(&d, text, name, &out, &n, &e) != DS_OK)
        fail_msg("%s", e.msg);
    assert_non_null(strstr(out, "motor = { preset = \"maxon-re25-118752\";"));
    assert_null(strstr(out, "viscous_friction = \"3.77e-7 N m s/rad\""));
    assert_non_null(strstr(out, "  viscous_friction = \"0 N m s/rad\";     # Table I: not reported"));
    assert_non_null(strstr(out, "terminal_resistance = \"2.32 ohm\";     # from preset maxon-re25-118752 "
                               "(was \"4.09 ohm\": Table I: R = 4.09 ohm)"));
    check_reads_back(&d, out, name);
    free(out);
    free(text);
}

/* How many times NEEDLE occurs in HAY. */
static int count_of(const char *hay, const char *needle)
{
    int n = 0;
    for (const char *p = hay; (p = strstr(p, needle)) != NULL; p += strlen(needle))
        n++;
    return n;
}

/* The line of TEXT that starts with PREFIX (after its indentation), into
 * BUF; 0: none. */
static int line_starting(const char *text, const char *prefix, char *buf, size_t len)
{
    for (const char *p = text; *p;) {
        const char *nl = strchr(p, '\n'), *q = p;
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        while (*q == ' ')
            q++;
        if (strncmp(q, prefix, strlen(prefix)) == 0) {
            snprintf(buf, len, "%.*s", (int)(p + n - q), q);
            return 1;
        }
        p += n + (nl ? 1 : 0);
    }
    return 0;
}

/* Issue 27, item 11: after a preset change no comment lies about the value
 * beside it.  A changed value's comment becomes "# from preset NAME (was
 * OLD: what it said)" ("set over preset" for a value typed after the
 * pick), in its column; the preset line's own comment names the new
 * preset's title, then what it was and said; a block of comments that
 * names the part before (the file's heading) gets a line after it saying
 * that the part is now the preset.  Unchanged lines and other groups keep
 * their comments; a second change updates the marks, never adds to them. */
static void a_preset_change_marks_the_comments_written_for_the_part_before(void **state)
{
    (void)state;
    const char *name = "configs/paper-table1.cfg";
    char *text = slurp(name), *out = NULL, *out2 = NULL, *out3 = NULL, line[400];
    design *d = malloc(sizeof *d);
    diag e = { "" };
    int n = 0;
    static const char *mark1 = "# (deploysim: the motor is now preset maxon-re25-118752, \"maxon RE 25 118752\"; "
                               "the lines above were written for the motor before it)\n";
    load(d, text, name);
    assert_int_equal(design_use_preset(d, "motor", "maxon-re25-118752", name, "the picker", &e), DS_OK);
    /* a value typed after the pick: the user's own, over the preset */
    assert_int_equal(design_set_text(d, S_MOTOR_KT, "23 mNm/A", "the sheet", &e), DS_OK);
    if (design_edit_text(d, text, name, &out, &n, &e) != DS_OK)
        fail_msg("%s", e.msg);
    check_reads_back(d, out, name);
    /* the heading names the paper's FAULHABER 2232U012SR: kept as written,
       the mark after it */
    const char *head_end = strstr(text, "design work.\n") + strlen("design work.\n");
    assert_memory_equal(out, text, (size_t)(head_end - text));
    assert_true(strncmp(out + (head_end - text), mark1, strlen(mark1)) == 0);
    assert_int_equal(count_of(out, "# (deploysim:"), 1);
    /* each changed value's comment, in its column */
    assert_true(line_starting(out, "terminal_resistance = ", line, sizeof line));
    assert_string_equal(line, "terminal_resistance = \"2.32 ohm\";     # from preset maxon-re25-118752 "
                              "(was \"4.09 ohm\": Table I: R = 4.09 ohm)");
    assert_true(line_starting(out, "inductance = ", line, sizeof line));
    assert_string_equal(line, "inductance = \"238 uH\";                # from preset maxon-re25-118752 "
                              "(was \"18e-5 H\": Table I: L = 18 x 10^-5 H)");
    assert_true(line_starting(out, "torque_constant = ", line, sizeof line));
    assert_string_equal(line, "torque_constant = \"0.023 N m/A\";      # set over preset maxon-re25-118752 "
                              "(was \"16e-3 N m/A\": Table I: k_t = 16 x 10^-3 Nm/A)");
    /* no comment of the motor's Table I values is left bare */
    assert_int_equal(count_of(out, "# Table I: R ="), 0);
    assert_int_equal(count_of(out, "# Table I: J ="), 0);
    /* an unchanged line, and the other groups, as they were */
    assert_non_null(strstr(out, "  friction_torque = \"0 N m\";            # not in the paper's model\n};"));
    const char *gear = strstr(text, "gearbox = {");
    assert_non_null(strstr(out, gear));

    /* a second change: the marks say the new preset; nothing says the one
       in between, and what the file said first stays after "was" */
    load(d, out, name);
    assert_int_equal(design_use_preset(d, "motor", "maxon-re25-339152", name, "the picker", &e), DS_OK);
    if (design_edit_text(d, out, name, &out2, &n, &e) != DS_OK)
        fail_msg("%s", e.msg);
    check_reads_back(d, out2, name);
    assert_int_equal(count_of(out2, "# (deploysim:"), 1);
    assert_non_null(strstr(out2, "# (deploysim: the motor is now preset maxon-re25-339152, \"maxon RE 25 339152\";"));
    assert_null(strstr(out2, "118752"));
    assert_non_null(strstr(out2, "# from preset maxon-re25-339152 (was \"4.09 ohm\": Table I: R = 4.09 ohm)"));
    /* nothing changed: nothing is marked again, byte for byte */
    load(d, out2, name);
    if (design_edit_text(d, out2, name, &out3, &n, &e) != DS_OK)
        fail_msg("%s", e.msg);
    assert_string_equal(out3, out2);
    free(out);
    free(out2);
    free(out3);
    free(text);

    /* a file naming presets: the preset line's comment and the heading */
    name = "configs/default.cfg";
    text = slurp(name);
    out = NULL;
    load(d, text, name);
    assert_int_equal(design_use_preset(d, "motor", "maxon-re25-118752", name, "the picker", &e), DS_OK);
    if (design_edit_text(d, text, name, &out, &n, &e) != DS_OK)
        fail_msg("%s", e.msg);
    check_reads_back(d, out, name);
    assert_true(line_starting(out, "motor = ", line, sizeof line));
    assert_string_equal(line, "motor = \"maxon-re25-118752\";        # maxon RE 25 118752 (was \"faulhaber-2232u012sr\": "
                              "R 4.09 ohm, k_e 1.68 mV/rpm, k_t 16 mNm/A, L 180 uH, J 3.8 gcm^2)");
    head_end = strstr(text, "section VI-B.\n") + strlen("section VI-B.\n");
    assert_memory_equal(out, text, (size_t)(head_end - text));
    assert_true(strncmp(out + (head_end - text), mark1, strlen(mark1)) == 0);
    assert_int_equal(count_of(out, "# (deploysim:"), 1);
    assert_non_null(strstr(out, "gearbox = \"faulhaber-22-7-159\";     # 159:1, 60 %"));
    free(out);
    free(text);
    free(d);
}

/* Issue 27, item 10: what is written is the shortest decimal that reads
 * back to the double in the line's unit -- the truth computed here by
 * trying every precision -- and a value that is noise in it
 * (0.00017999999999999998 H) goes in the unit it is clean in (180 uH). */
static int shortest_digits(double si, units_dim dim, const char *unit)
{
    for (int p = 1; p <= 17; p++) {
        char text[96], err[128];
        double back;
        double f, zero = 0;
        snprintf(text, sizeof text, "1 %s", unit);
        units_parse(text, dim, &f, err, sizeof err);
        if (dim == DIM_TEMPERATURE) {
            snprintf(text, sizeof text, "0 %s", unit);
            units_parse(text, dim, &zero, err, sizeof err);
            f -= zero;
        }
        snprintf(text, sizeof text, "%.*g %s", p, (si - zero) / f, unit);
        if (units_parse(text, dim, &back, err, sizeof err) == 0 && memcmp(&back, &si, sizeof si) == 0)
            return p;
    }
    return 99;
}

/* The significant digits of decimal NUM: "180" 2, "0.00018" 2, "180.5" 4. */
static int digits_of(const char *num)
{
    char d[64];
    int n = 0, lead = 1, point = 0;
    for (const char *p = num; *p && *p != 'e' && *p != 'E' && *p != ' ' && n < 63; p++) {
        point |= *p == '.';
        if (*p < '0' || *p > '9' || (lead && *p == '0'))
            continue;
        lead = 0;
        d[n++] = *p;
    }
    if (!point)
        while (n > 1 && d[n - 1] == '0')
            n--;
    return n ? n : 1;
}

static void written_values_are_the_shortest_that_read_back_in_the_lines_unit(void **state)
{
    (void)state;
    static const struct { settings_id id; const char *unit; double v; } c[] = {
        { S_MOTOR_L, "uH", 180 * 1e-6 },         { S_MOTOR_L, "uH", 180e-6 },
        { S_MOTOR_L, "mH", 0.238e-3 },           { S_MOTOR_R, "ohm", 0.1 + 0.2 },
        { S_MOTOR_R, "ohm", 4.09 * 1.01 },       { S_ENV_T, "C", -40 + 273.15 },
        { S_ENV_T, "C", 233.15 },                { S_ENV_T, "K", 300.0 / 7.0 + 200.0 },
        { S_PANEL_J, "kg m^2", 0.18 * 1.1 },     { S_CIRCUIT_REXT, "kohm", 51.0 },
    };
    const char *base = "configs/paper-table1.cfg", *name = "configs/unit.cfg";
    char *text = slurp(base);
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        design d;
        diag e = { "" };
        char *out = NULL, *file = NULL, line[128], err[128];
        int n = 0;
        const settings_info *in = &settings_table[c[k].id];
        /* the file: the shipped design with the key's line in the unit */
        size_t need = strlen(text) + 200;
        file = malloc(need);
        snprintf(file, need, "@include \"default.cfg\"\n%s = { %s = \"1 %s\"; };\n", in->group, in->name,
                 c[k].unit);
        load(&d, file, name);
        d.num[c[k].id] = c[k].v;
        if (design_edit_text(&d, file, name, &out, &n, &e) != DS_OK)
            fail_msg("%s in %s: %s", in->name, c[k].unit, e.msg);
        const char *l = strrchr(out, '\n');
        while (l > out && l[-1] != '\n')
            l--;
        snprintf(line, sizeof line, "%s", l);
        char *q = strchr(line, '"'), *q2 = q ? strchr(q + 1, '"') : NULL;
        assert_non_null(q2);
        *q2 = '\0';
        double back;
        assert_int_equal(units_parse(q + 1, in->dim, &back, err, sizeof err), 0);
        assert_memory_equal(&back, &c[k].v, sizeof back);
        char written_unit[32];
        const char *sp = strchr(q + 1, ' ');
        snprintf(written_unit, sizeof written_unit, "%s", sp ? sp + 1 : "");
        int truth = shortest_digits(c[k].v, in->dim, c[k].unit);
        if (truth <= 15) {
            /* clean in the line's unit: that unit, that many digits */
            assert_string_equal(written_unit, c[k].unit);
            if (digits_of(q + 1) != truth)
                fail_msg("%s = %s: %d digits, the shortest in %s has %d", in->name, q + 1, digits_of(q + 1),
                         c[k].unit, truth);
        } else if (strcmp(written_unit, c[k].unit) != 0) {
            /* noise in the line's unit: a unit it is clean in, shortest */
            int t2 = shortest_digits(c[k].v, in->dim, written_unit);
            if (!(t2 <= 15 && digits_of(q + 1) == t2))
                fail_msg("%s = %s: noise (in %s it takes %d digits)", in->name, q + 1, c[k].unit, truth);
        } else {
            /* clean in no unit (0.1 + 0.2 is not 0.3): all its digits */
            assert_int_equal(digits_of(q + 1), truth);
        }
        free(out);
        free(file);
    }
    /* the preset's 180 uH over the paper's "18e-5 H": 180 uH, not
     * 0.00017999999999999998 H */
    design d;
    diag e = { "" };
    char *out = NULL;
    int n = 0;
    load(&d, text, base);
    assert_int_equal(design_use_preset(&d, "motor", "faulhaber-2232u012sr", base, "the picker", &e), DS_OK);
    assert_int_equal(design_edit_text(&d, text, base, &out, &n, &e), DS_OK);
    assert_non_null(strstr(out, "inductance = \"180 uH\";"));
    assert_null(strstr(out, "99999"));
    check_reads_back(&d, out, base);
    free(out);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(an_unchanged_design_leaves_the_file_byte_for_byte),
        cmocka_unit_test(a_changed_temperature_is_written_in_the_unit_of_its_line),
        cmocka_unit_test(a_changed_value_is_rewritten_in_its_unit_and_nothing_else_changes),
        cmocka_unit_test(a_key_the_file_lacks_is_added_in_its_group_and_a_missing_group_at_the_end),
        cmocka_unit_test(a_preset_name_is_kept_and_a_change_overrides_it_in_the_file),
        cmocka_unit_test(a_picked_preset_replaces_the_name),
        cmocka_unit_test(numbers_in_a_unit_are_the_shortest_that_read_back),
        cmocka_unit_test(a_file_that_does_not_load_is_refused),
        cmocka_unit_test(every_shipped_design_is_edited_in_place_one_line_at_a_time),
        cmocka_unit_test(a_flat_change_in_a_file_with_cases_changes_that_line_alone),
        cmocka_unit_test(overrides_are_added_taken_out_and_changed_inside_nested_groups),
        cmocka_unit_test(a_file_with_a_list_is_refused_by_the_loader),
        cmocka_unit_test(a_picked_preset_takes_out_a_value_it_derives),
        cmocka_unit_test(a_preset_change_marks_the_comments_written_for_the_part_before),
        cmocka_unit_test(written_values_are_the_shortest_that_read_back_in_the_lines_unit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
