/* SPDX-License-Identifier: MIT */
/* test_design: loading design files (includes, errors with file:line and
 * key), --set, validation, physics warnings, and write/export round trips.
 * Fixture files are written into a fresh mkdtemp() folder. */
#include "testutil.h"
#include "design.h"
#include "design_read.h"
#include "design_write.h"

#include <dirent.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define RAD_PER_S_PER_RPM (2.0 * PI / 60.0)
#define RAD_PER_DEG (PI / 180.0)
#define TOL 1e-15

static char dir[256];

/* ---- fixtures ------------------------------------------------------------ */

static const char *in_dir(const char *rel)
{
    static char buf[8][512];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, rel);
    return buf[k];
}

/* Write TEXT to DIR/REL (making one level of sub-folder) and return the path. */
static const char *put(const char *rel, const char *text)
{
    const char *path = in_dir(rel);
    const char *slash = strchr(rel, '/');
    if (slash) {
        char sub[512];
        snprintf(sub, sizeof sub, "%s/%.*s", dir, (int)(slash - rel), rel);
        mkdir(sub, 0777);
    }
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
    return path;
}

static void remove_tree(const char *path)
{
    DIR *dp = opendir(path);
    if (dp) {
        struct dirent *de;
        while ((de = readdir(dp)) != NULL) {
            if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0)
                continue;
            char sub[1024];
            snprintf(sub, sizeof sub, "%s/%s", path, de->d_name);
            remove_tree(sub);
        }
        closedir(dp);
        rmdir(path);
    } else {
        unlink(path);
    }
}

static int setup_dir(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/deploysim-test-design-XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown_dir(void **state)
{
    (void)state;
    remove_tree(dir);
    return 0;
}

/* Entries of DIR whose name starts with PREFIX. */
static int count_entries(const char *prefix)
{
    int n = 0;
    DIR *dp = opendir(dir);
    assert_non_null(dp);
    struct dirent *de;
    while ((de = readdir(dp)) != NULL)
        if (strncmp(de->d_name, prefix, strlen(prefix)) == 0)
            n++;
    closedir(dp);
    return n;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

/* The paper's motor and a small panel; every group, units as printed. */
static const char full_cfg[] =
    "# a complete design\n"                                   /*  1 */
    "motor = {\n"                                             /*  2 */
    "    name = \"FAULHABER 2342S024CR\";\n"                   /*  3 */
    "    terminal_resistance = \"4,09 \xCE\xA9\";\n"           /*  4 */
    "    inductance = \"180 \xC2\xB5H\";\n"                    /*  5 */
    "    back_emf_constant = \"1.68 mV/rpm\";\n"               /*  6 */
    "    torque_constant = \"16 mNm/A\";\n"                    /*  7 */
    "    rotor_inertia = \"3.8 gcm^2\";\n"                     /*  8 */
    "    viscous_friction = \"3.77e-7 N m s/rad\";\n"          /*  9 */
    "    friction_torque = \"0.08 mNm\";\n"                    /* 10 */
    "};\n"                                                    /* 11 */
    "gearbox = { name = \"planetary 23/1\"; ratio = 66; efficiency = \"60 %\";\n" /* 12 */
    "            inertia = 1e-6; viscous_friction = 0; friction_torque = \"2 mNm\"; };\n" /* 13 */
    "panel = { name = \"wing\"; mass = \"2 kg\"; inertia = 0.5; hinge_friction = 0.001;\n" /* 14 */
    "          hinge_friction_torque = \"10 mNm\"; };\n"      /* 15 */
    "spring = { stiffness = \"0.15 N m/rad\"; preload_angle = \"180 deg\"; };\n" /* 16 */
    "deployment = { start_angle = \"0 deg\"; latch_angle = \"90\xC2\xB0\"; };\n" /* 17 */
    "circuit = { external_resistance = \"10 ohm\"; };\n"      /* 18 */
    "simulation = { model = \"reduced\"; rtol = 1e-9; atol = 1e-11; max_time = \"10 min\";\n" /* 19 */
    "               max_steps = \"5e6\"; };\n";               /* 20 */

/* The required keys only, for small variations. */
static const char minimal_cfg[] =
    "motor = { terminal_resistance = 4.09; back_emf_constant = \"1.68 mV/rpm\";\n"
    "          torque_constant = \"16 mNm/A\"; };\n"
    "gearbox = { ratio = 66; };\n"
    "panel = { inertia = 0.5; };\n"
    "spring = { stiffness = 0.15; preload_angle = \"180 deg\"; };\n";

/* A and B hold the same values, origins and path (field by field, so
 * that struct padding does not matter). */
static void assert_same_design(const design *a, const design *b)
{
    assert_memory_equal(a->num, b->num, sizeof a->num);
    assert_memory_equal(a->text, b->text, sizeof a->text);
    assert_memory_equal(a->given, b->given, sizeof a->given);
    assert_memory_equal(a->origin, b->origin, sizeof a->origin);
    assert_string_equal(a->path, b->path);
}

static void load_ok(design *d, const char *path)
{
    diag e = { "" };
    ds_status st = design_load(d, path, &e);
    if (st != DS_OK)
        fail_msg("design_load(%s): %s", path, e.msg);
}

/* Loading TEXT (as DIR/NAME) must fail with STATUS and a message that
 * contains DIR/NAME followed by WANT. */
static void load_fails(const char *name, const char *text, ds_status status, const char *want)
{
    design d;
    diag e = { "" };
    char expect[1024];
    design_init(&d);
    const char *path = put(name, text);
    ds_status st = design_load(&d, path, &e);
    snprintf(expect, sizeof expect, "%s%s", path, want);
    if (st == DS_OK)
        fail_msg("loading %s succeeded; expected \"%s\"", name, expect);
    assert_int_equal(st, status);
    if (!strstr(e.msg, expect))
        fail_msg("message \"%s\" lacks \"%s\"", e.msg, expect);
    assert_null(strchr(e.msg, '\n'));
}

/* ---- loading ------------------------------------------------------------- */

static void design_starts_from_defaults_with_required_values_unset(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    assert_true(isnan(d.num[S_MOTOR_R]));
    assert_true(isnan(d.num[S_SPRING_PRE]));
    assert_rel(d.num[S_DEPLOY_LATCH], PI / 2.0, TOL);
    assert_rel(d.num[S_SIM_RTOL], 1e-8, TOL);
    assert_rel(d.num[S_SIM_MAX_STEPS], 5e6, TOL);
    assert_rel(design_get(&d, S_GEAR_ETA_B), 1.0, TOL);
    assert_string_equal(d.text[S_SIM_MODEL], "auto");
    assert_string_equal(d.text[S_MOTOR_NAME], "");
    for (int i = 0; i < S_COUNT; i++) {
        assert_int_equal(d.given[i], 0);
        assert_string_equal(d.origin[i], "");
    }
    assert_string_equal(d.path, "");
}

static void design_loads_a_full_file_into_si_values(void **state)
{
    (void)state;
    design d;
    char origin[600];
    design_init(&d);
    const char *path = put("full.cfg", full_cfg);
    load_ok(&d, path);

    assert_string_equal(d.text[S_MOTOR_NAME], "FAULHABER 2342S024CR");
    assert_rel(d.num[S_MOTOR_R], 4.09, TOL);
    assert_rel(d.num[S_MOTOR_L], 180e-6, TOL);
    assert_rel(d.num[S_MOTOR_KE], 1.68e-3 / RAD_PER_S_PER_RPM, TOL);
    assert_rel(d.num[S_MOTOR_KT], 16e-3, TOL);
    assert_rel(d.num[S_MOTOR_J], 3.8 * 1e-3 * 1e-2 * 1e-2, TOL);  /* g cm^2 */
    assert_rel(d.num[S_MOTOR_F], 3.77e-7, TOL);
    assert_rel(d.num[S_MOTOR_TF], 0.08e-3, TOL);
    assert_string_equal(d.text[S_GEAR_NAME], "planetary 23/1");
    assert_rel(d.num[S_GEAR_N], 66.0, TOL);
    assert_rel(d.num[S_GEAR_ETA], 0.6, TOL);
    assert_rel(design_get(&d, S_GEAR_ETA_B), 0.6, TOL);          /* follows efficiency */
    assert_rel(d.num[S_GEAR_J], 1e-6, TOL);
    assert_rel(d.num[S_GEAR_F], 0.0, TOL);
    assert_rel(d.num[S_GEAR_TF], 2e-3, TOL);
    assert_string_equal(d.text[S_PANEL_NAME], "wing");
    assert_rel(d.num[S_PANEL_MASS], 2.0, TOL);
    assert_rel(d.num[S_PANEL_J], 0.5, TOL);
    assert_rel(d.num[S_PANEL_F], 0.001, TOL);
    assert_rel(d.num[S_PANEL_TF], 10e-3, TOL);
    assert_rel(d.num[S_SPRING_K], 0.15, TOL);
    assert_rel(d.num[S_SPRING_PRE], PI, TOL);
    assert_rel(d.num[S_DEPLOY_START], 0.0, TOL);
    assert_rel(d.num[S_DEPLOY_LATCH], PI / 2.0, TOL);
    assert_rel(d.num[S_CIRCUIT_REXT], 10.0, TOL);
    assert_string_equal(d.text[S_SIM_MODEL], "reduced");
    assert_rel(d.num[S_SIM_RTOL], 1e-9, TOL);
    assert_rel(d.num[S_SIM_ATOL], 1e-11, TOL);
    assert_rel(d.num[S_SIM_MAX_TIME], 600.0, TOL);
    assert_rel(d.num[S_SIM_MAX_STEPS], 5e6, TOL);

    assert_string_equal(d.path, path);
    assert_int_equal(d.given[S_MOTOR_R], 1);
    assert_int_equal(d.given[S_GEAR_ETA_B], 0);
    snprintf(origin, sizeof origin, "%s:4", path);
    assert_string_equal(d.origin[S_MOTOR_R], origin);
    snprintf(origin, sizeof origin, "%s:17", path);
    assert_string_equal(d.origin[S_DEPLOY_LATCH], origin);

    diag e = { "" };
    assert_int_equal(design_validate(&d, &e), DS_OK);
}

static void design_keeps_keys_a_file_does_not_name(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    load_ok(&d, put("more.cfg", "motor = { terminal_resistance = \"5 ohm\"; };\n"));
    assert_rel(d.num[S_MOTOR_R], 5.0, TOL);
    assert_rel(d.num[S_MOTOR_L], 180e-6, TOL);
    assert_string_equal(d.path, in_dir("more.cfg"));
}

static void design_load_names_file_line_and_key_of_a_wrong_unit(void **state)
{
    (void)state;
    load_fails("design.cfg",
               "# line 1\n\n\n\n\n\n\n\n\n\n"
               "motor = {\n"
               "    inductance = \"3 ohm\";\n"
               "};\n",
               DS_ERR_INPUT,
               ":12: motor.inductance: \"3 ohm\" is a resistance, not an inductance (expected H, e.g. \"180 uH\")");
    load_fails("design.cfg", "motor = { back_emf_constant = \"1.68 mV/rmp\"; };\n", DS_ERR_INPUT,
               ":1: motor.back_emf_constant: unknown unit \"mV/rmp\"");
}

static void design_load_suggests_the_key_meant_by_a_misspelled_one(void **state)
{
    (void)state;
    load_fails("design.cfg", "\n\n\n\n\nmotor = {\n    terminal_resistanse = 4.09;\n};\n", DS_ERR_INPUT,
               ":7: motor.terminal_resistanse: unknown key (did you mean motor.terminal_resistance?)");
    load_fails("design.cfg", "motor = { ratio = 66; };\n", DS_ERR_INPUT,
               ":1: motor.ratio: unknown key (did you mean gearbox.ratio?)");
    load_fails("design.cfg", "motor = { zzzzzzzzzzzz = 66; };\n", DS_ERR_INPUT,
               ":1: motor.zzzzzzzzzzzz: unknown key");
}

static void design_load_rejects_an_unknown_group_and_a_top_level_value(void **state)
{
    (void)state;
    load_fails("design.cfg", "\nmotr = { terminal_resistance = 4.09; };\n", DS_ERR_INPUT,
               ":2: motr: unknown group (did you mean motor?)");
    load_fails("design.cfg", "wibblewobble = { };\n", DS_ERR_INPUT, ":1: wibblewobble: unknown group");
    load_fails("design.cfg", "\n\nratio = 66;\n", DS_ERR_INPUT,
               ":3: ratio: a key outside its group (did you mean gearbox.ratio?)");
    load_fails("design.cfg", "colour = \"red\";\n", DS_ERR_INPUT, ":1: colour: not a group");
}

static void design_load_rejects_values_out_of_range_or_not_finite(void **state)
{
    (void)state;
    load_fails("design.cfg", "\n\n\n\n\n\n\n\ngearbox = { efficiency = 1.2; };\n", DS_ERR_INPUT,
               ":9: gearbox.efficiency: 1.2 is out of range (0, 1]");
    load_fails("design.cfg", "gearbox = { efficiency = 0; };\n", DS_ERR_INPUT,
               ":1: gearbox.efficiency: 0 is out of range (0, 1]");
    load_fails("design.cfg", "gearbox = { efficiency = 1.0000001; };\n", DS_ERR_INPUT,
               ":1: gearbox.efficiency: 1.0000001");
    load_fails("design.cfg", "motor = { terminal_resistance = \"-3 ohm\"; };\n", DS_ERR_INPUT,
               ":1: motor.terminal_resistance: -3 ohm is out of range (0, 1e+06] ohm");
    load_fails("design.cfg", "motor = { inductance = 20; };\n", DS_ERR_INPUT,
               ":1: motor.inductance: 20 H is out of range [0, 10] H");
    load_fails("design.cfg", "deployment = { latch_angle = \"400 deg\"; };\n", DS_ERR_INPUT,
               ":1: deployment.latch_angle: 400 deg is out of range [-360, 360] deg");
    load_fails("design.cfg", "motor = { terminal_resistance = 1e999; };\n", DS_ERR_INPUT,
               ":1: motor.terminal_resistance: inf is not a finite number");
    load_fails("design.cfg", "motor = { terminal_resistance = \"nan ohm\"; };\n", DS_ERR_INPUT,
               ":1: motor.terminal_resistance: \"nan ohm\" is not a finite number");
    load_fails("design.cfg", "simulation = { max_steps = 2.5; };\n", DS_ERR_INPUT,
               ":1: simulation.max_steps: 2.5 is not a whole number");
    load_fails("design.cfg", "simulation = { max_steps = 0; };\n", DS_ERR_INPUT,
               ":1: simulation.max_steps: 0 is out of range [1, 1e+08]");
    load_fails("design.cfg", "simulation = { max_steps = \"2e9\"; };\n", DS_ERR_INPUT,
               ":1: simulation.max_steps: 2e+09 is out of range [1, 1e+08]");
}

static void design_load_rejects_a_bare_angle_and_values_of_the_wrong_type(void **state)
{
    (void)state;
    load_fails("design.cfg", "spring = { preload_angle = 90; };\n", DS_ERR_INPUT,
               ":1: spring.preload_angle: an angle needs a unit: deg or rad");
    load_fails("design.cfg", "simulation = { model = \"fulll\"; };\n", DS_ERR_INPUT,
               ":1: simulation.model: \"fulll\" is not one of auto, full, reduced");
    load_fails("design.cfg", "simulation = { model = 1; };\n", DS_ERR_INPUT, ":1: simulation.model: expected one of");
    load_fails("design.cfg", "motor = { name = 5; };\n", DS_ERR_INPUT, ":1: motor.name: expected a quoted text");
    load_fails("design.cfg", "motor = { terminal_resistance = true; };\n", DS_ERR_INPUT,
               ":1: motor.terminal_resistance: expected a number or a quoted value with its unit");
    load_fails("design.cfg", "motor = { terminal_resistance = [1, 2]; };\n", DS_ERR_INPUT,
               ":1: motor.terminal_resistance: expected a single value");
    char text[400];
    snprintf(text, sizeof text, "motor = { name = \"%0128d\"; };\n", 0);
    load_fails("design.cfg", text, DS_ERR_INPUT, ":1: motor.name: text longer than 127 characters");
}

static void design_load_reports_syntax_errors_with_file_and_line(void **state)
{
    (void)state;
    load_fails("design.cfg", "motor = {\n    terminal_resistance = ;\n};\n", DS_ERR_INPUT, ":2: syntax error");
    load_fails("design.cfg", "motor = { terminal_resistance = 1; terminal_resistance = 2; };\n", DS_ERR_INPUT,
               ":1: syntax error: duplicate setting name");
}

/* A syntax error at a string token: libconfig 1.5 leaks the string there
 * (hyperrealm/libconfig issue #142; the loader's LeakSanitizer suppression,
 * src/design_read.c), and the message is still the file, the line (where
 * the string ends, written here by hand) and "syntax error", nothing more;
 * under SAN=1 any other leak on these paths fails this test. */
static void design_load_reports_a_syntax_error_at_a_string_at_its_line(void **state)
{
    (void)state;
    static const struct { const char *text; int line; } v[] = {
        { "motor = { name \"abc\"; };", 1 }, /* what tests/test_hardening.sh shows */
        { "motor = { name \"\"; };", 1 },    /* an empty string: its 1-byte calloc */
        { "a = 1 \"x\";", 1 },
        { "a = [1 \"x\"];", 1 },
        { "\"x\" = 1;", 1 },
        { "a = { b = 1; } \"s\"", 1 },
        { "a = 1;\nb =\n\"m\nl\" \"z\";\nc \"q\";", 5 },
        { "a = ( \"x\", \"y\" \"z\", (\"q\") ) \"w\";", 1 },
        { "a = 1.5e3 \"x\";", 1 },
        { "a = .5 \"x\";", 1 },
        { "a = 0x1FL \"x\";", 1 },
        { "a = TRUE \"x\";", 1 },
        { "a = 3L \"x\";", 1 },
        { "a = { \"x\" }", 1 },
        { "/* \"x\"\n */ a = 1;\n\n \"y\"", 4 },
        { "a = 1 \"x\\\\\";", 1 },          /* "x\\" ends at its second quote */
        { "a = 1 \"x\\\\\\\"\";", 1 },    /* "x\\\"" */
        { "g = { a = 1; A = 2; b \"x\"; };", 1 },
        { "l = ( { a = 1; }, { a = 2; } ) \"x\";", 1 },
        { "a = (1, \"x\", 2L, true) \"y\";", 1 },
        { "motor = {\n  name = \"a\";\n  \"b\" = 1;\n};", 3 }, /* a string where a name must be */
    };
    for (size_t k = 0; k < sizeof v / sizeof v[0]; k++) {
        design d;
        diag e = { "" };
        char want[1200];
        design_init(&d);
        const char *path = put("design.cfg", v[k].text);
        assert_int_equal(design_load(&d, path, &e), DS_ERR_INPUT);
        snprintf(want, sizeof want, "%s:%d: syntax error", path, v[k].line);
        if (strcmp(e.msg, want) != 0)
            fail_msg("\"%s\": \"%s\", expected \"%s\"", v[k].text, e.msg, want);
    }
    /* the errors libconfig raises before a later string: its own words */
    load_fails("design.cfg", "m = {\n v = \"6\";\n v = \"6 V\";\n s =2 \"6 V\";\n};", DS_ERR_INPUT,
               ":3: syntax error: duplicate setting name");
    load_fails("design.cfg", "a = [1, \"x\"];\nb = 2 \"s\";", DS_ERR_INPUT,
               ":1: syntax error: mismatched element type in array");
    load_fails("design.cfg", "a = [ \"x\", ] \"w\";", DS_ERR_INPUT, ":1: syntax error");
}

static void design_load_reports_a_file_it_cannot_open(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char want[600];
    design_init(&d);
    assert_int_equal(design_load(&d, in_dir("no-such.cfg"), &e), DS_ERR_IO);
    snprintf(want, sizeof want, "%s: No such file or directory", in_dir("no-such.cfg"));
    assert_string_equal(e.msg, want);
}

static void design_load_leaves_the_design_unchanged_on_failure(void **state)
{
    (void)state;
    design d, before;
    diag e = { "" };
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    before = d;
    /* the first keys are good and would be applied before the error */
    const char *bad = put("bad.cfg", "motor = { terminal_resistance = 1; inductance = \"1 ohm\"; };\n");
    assert_int_equal(design_load(&d, bad, &e), DS_ERR_INPUT);
    assert_same_design(&d, &before);
    assert_int_equal(design_load_string(&d, "motor = { terminal_resistance = 1; x = 2; };", "s.cfg", &e),
                     DS_ERR_INPUT);
    assert_same_design(&d, &before);
}

static void design_load_string_names_the_text_in_messages(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load_string(&d, "\nmotor = { inductanse = 1; };\n", "sheet.cfg", &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "sheet.cfg:2: motor.inductanse: unknown key (did you mean motor.inductance?)");
    assert_int_equal(design_load_string(&d, "motor = { inductance = \"2 mH\"; };\n", "sheet.cfg", &e), DS_OK);
    assert_rel(d.num[S_MOTOR_L], 2e-3, TOL);
    assert_string_equal(d.origin[S_MOTOR_L], "sheet.cfg:1");
}

/* ---- includes ------------------------------------------------------------ */

static void design_includes_resolve_relative_to_the_including_file(void **state)
{
    (void)state;
    design d;
    char origin[600];
    design_init(&d);
    put("parts/gear.cfg", "gearbox = { ratio = 43; efficiency = 0.7; };\n");
    put("parts/motor.cfg", "@include \"gear.cfg\"\nmotor = { terminal_resistance = \"4.09 ohm\"; };\n");
    const char *main_cfg = put("main.cfg", "# the assembly\n  @include \"parts/motor.cfg\"  # motor + gear\n"
                                           "panel = { inertia = 0.5; };\n");
    /* loaded from a different working folder than DIR */
    load_ok(&d, main_cfg);
    assert_rel(d.num[S_GEAR_N], 43.0, TOL);
    assert_rel(d.num[S_GEAR_ETA], 0.7, TOL);
    assert_rel(d.num[S_MOTOR_R], 4.09, TOL);
    assert_rel(d.num[S_PANEL_J], 0.5, TOL);
    snprintf(origin, sizeof origin, "%s:1", in_dir("parts/gear.cfg"));
    assert_string_equal(d.origin[S_GEAR_N], origin);
    snprintf(origin, sizeof origin, "%s:2", in_dir("parts/motor.cfg"));
    assert_string_equal(d.origin[S_MOTOR_R], origin);
    assert_string_equal(d.path, main_cfg);
}

static void design_own_keys_override_included_ones_in_order(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    put("base1.cfg", "motor = { terminal_resistance = 1; inductance = \"1 mH\"; torque_constant = \"1 mNm/A\"; };\n");
    put("base2.cfg", "motor = { inductance = \"2 mH\"; torque_constant = \"2 mNm/A\"; };\n");
    /* the own key comes textually before the @include lines and still wins */
    load_ok(&d, put("top.cfg", "motor = { torque_constant = \"3 mNm/A\"; };\n"
                               "@include \"base1.cfg\"\n"
                               "@include \"base2.cfg\"\n"));
    assert_rel(d.num[S_MOTOR_R], 1.0, TOL);     /* only base1 */
    assert_rel(d.num[S_MOTOR_L], 2e-3, TOL);    /* base2 after base1 */
    assert_rel(d.num[S_MOTOR_KT], 3e-3, TOL);   /* the including file */
}

static void design_include_keeps_line_numbers_right(void **state)
{
    (void)state;
    put("ok.cfg", "panel = { inertia = 0.5; };\n");
    load_fails("lines.cfg", "@include \"ok.cfg\"\n@include \"ok.cfg\"\nmotor = { inductance = \"3 ohm\"; };\n",
               DS_ERR_INPUT, ":3: motor.inductance: \"3 ohm\" is a resistance");
}

static void design_include_loop_is_caught(void **state)
{
    (void)state;
    char want[1200];
    design d;
    diag e = { "" };
    put("b.cfg", "@include \"a.cfg\"\n");
    const char *a = put("a.cfg", "\n\n@include \"b.cfg\"\n");
    design_init(&d);
    assert_int_equal(design_load(&d, a, &e), DS_ERR_INPUT);
    snprintf(want, sizeof want, "%s:1: include loop: %s -> %s -> %s", in_dir("b.cfg"), in_dir("a.cfg"),
             in_dir("b.cfg"), in_dir("a.cfg"));
    assert_string_equal(e.msg, want);

    const char *self = put("self.cfg", "@include \"self.cfg\"\n");
    assert_int_equal(design_load(&d, self, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "include loop"));
}

static void design_include_of_a_missing_file_names_the_line(void **state)
{
    (void)state;
    load_fails("inc.cfg", "\n\n@include \"x.cfg\"\n", DS_ERR_IO, ":3: cannot open included file \"x.cfg\"");
    char want[800];
    snprintf(want, sizeof want, ":3: cannot open included file \"x.cfg\" (%s): No such file or directory",
             in_dir("x.cfg"));
    load_fails("inc.cfg", "\n\n@include \"x.cfg\"\n", DS_ERR_IO, want);
    load_fails("inc.cfg", "@include x.cfg\n", DS_ERR_INPUT, ":1: malformed @include");
    load_fails("inc.cfg", "@include \"x.cfg\" junk\n", DS_ERR_INPUT, ":1: malformed @include");
}

static void design_include_depth_is_limited_to_16(void **state)
{
    (void)state;
    char name[32], text[64];
    design d;
    diag e = { "" };
    /* deep0 includes deep1 ... includes deep17 */
    for (int i = 0; i <= 17; i++) {
        snprintf(name, sizeof name, "deep%d.cfg", i);
        if (i < 17)
            snprintf(text, sizeof text, "@include \"deep%d.cfg\"\n", i + 1);
        else
            snprintf(text, sizeof text, "panel = { inertia = 0.25; };\n");
        put(name, text);
    }
    design_init(&d);
    load_ok(&d, in_dir("deep1.cfg"));      /* 16 levels of includes below it */
    assert_rel(d.num[S_PANEL_J], 0.25, TOL);
    design_init(&d);
    assert_int_equal(design_load(&d, in_dir("deep0.cfg"), &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "nested deeper than 16"));
    assert_non_null(strstr(e.msg, "deep16.cfg:1:"));
}

/* ---- --set and set_text -------------------------------------------------- */

static void design_set_assignment_parses_group_key_value(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_set_assignment(&d, "motor.inductance=180 uH", &e), DS_OK);
    assert_rel(d.num[S_MOTOR_L], 180e-6, TOL);
    assert_int_equal(d.given[S_MOTOR_L], 1);
    assert_string_equal(d.origin[S_MOTOR_L], "--set");
    assert_int_equal(design_set_assignment(&d, "  spring.preload_angle =  \"120 deg\" ", &e), DS_OK);
    assert_rel(d.num[S_SPRING_PRE], 120.0 * RAD_PER_DEG, TOL);
    assert_int_equal(design_set_assignment(&d, "motor.name=\"2342 \\\"CR\\\"\"", &e), DS_OK);
    assert_string_equal(d.text[S_MOTOR_NAME], "2342 \"CR\"");
    assert_int_equal(design_set_assignment(&d, "simulation.model=full", &e), DS_OK);
    assert_string_equal(d.text[S_SIM_MODEL], "full");
    assert_int_equal(design_set_assignment(&d, "gearbox.backdrive_efficiency=0.5", &e), DS_OK);
    assert_rel(design_get(&d, S_GEAR_ETA_B), 0.5, TOL);
    assert_int_equal(design_set_assignment(&d, "simulation.max_steps=1e6", &e), DS_OK);
    assert_rel(d.num[S_SIM_MAX_STEPS], 1e6, TOL);
}

static void design_set_assignment_suggests_a_misspelled_key(void **state)
{
    (void)state;
    design d, before;
    diag e = { "" };
    design_init(&d);
    before = d;
    assert_int_equal(design_set_assignment(&d, "motor.inductanse=180 uH", &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "--set motor.inductanse=180 uH: unknown key (did you mean motor.inductance?)");
    assert_int_equal(design_set_assignment(&d, "motr.inductance=180 uH", &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "unknown key (did you mean motor.inductance?)"));
    assert_int_equal(design_set_assignment(&d, "motor.inductance", &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "--set motor.inductance: expected group.key=value");
    assert_int_equal(design_set_assignment(&d, "motor.inductance=3 ohm", &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "--set motor.inductance=3 ohm: \"3 ohm\" is a resistance, not an inductance "
                               "(expected H, e.g. \"180 uH\")");
    assert_int_equal(design_set_assignment(&d, "gearbox.efficiency=1.2", &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "--set gearbox.efficiency=1.2: 1.2 is out of range (0, 1]");
    assert_same_design(&d, &before);
}

static void design_set_text_takes_bare_si_but_needs_a_unit_for_angles(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_set_text(&d, S_SPRING_K, "0.075", "sheet", &e), DS_OK);
    assert_rel(d.num[S_SPRING_K], 0.075, TOL);
    assert_string_equal(d.origin[S_SPRING_K], "sheet");
    assert_int_equal(design_set_text(&d, S_SPRING_K, "0.075 N m/rad", "sheet", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_DEPLOY_LATCH, "30", "sheet", &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "sheet: deployment.latch_angle: an angle needs a unit: deg or rad "
                               "(write \"30 deg\" or \"30 rad\")");
    assert_rel(d.num[S_DEPLOY_LATCH], PI / 2.0, TOL);  /* unchanged */
    assert_int_equal(design_set_text(&d, S_DEPLOY_LATCH, "30 deg", NULL, &e), DS_OK);
    assert_rel(d.num[S_DEPLOY_LATCH], 30.0 * RAD_PER_DEG, TOL);
    assert_string_equal(d.origin[S_DEPLOY_LATCH], "--set");
    assert_int_equal(design_set_text(&d, S_MOTOR_KE, "827 rpm/V", "sheet", &e), DS_OK);
    assert_rel(d.num[S_MOTOR_KE], 1.0 / (827.0 * RAD_PER_S_PER_RPM), TOL);
}


/* ---- datasheet parameterisation ------------------------------------------ */

static const char *mech =
    "gearbox = { ratio = 100; };\npanel = { inertia = 0.2; };\n"
    "spring = { stiffness = 0.15; preload_angle = \"180 deg\"; };\n";

static void load_motor(design *d, const char *name, const char *motor)
{
    char text[2048];
    snprintf(text, sizeof text, "motor = { %s };\n%s", motor, mech);
    design_init(d);
    load_ok(d, put(name, text));
}

static void design_derives_k_e_from_k_t_alone(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char how[200];
    load_motor(&d, "kt.cfg", "terminal_resistance = \"8.77 ohm\"; torque_constant = 0.0146;");
    assert_int_equal(design_validate(&d, &e), DS_OK);
    assert_rel(design_get(&d, S_MOTOR_KE), 0.0146, TOL);
    assert_true(design_derivation(&d, S_MOTOR_KE, how, sizeof how));
    assert_non_null(strstr(how, "torque constant"));
    assert_false(design_derivation(&d, S_MOTOR_KT, how, sizeof how));
}

static void design_derives_r_and_k_from_no_load_and_stall_torque(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    /* FAULHABER 1524 T 012 SR figures, R, k_e and k_t left out */
    load_motor(&d, "sim.cfg", "nominal_voltage = \"12 V\"; no_load_speed = \"9800 rpm\";"
                              "no_load_current = \"0.007 A\"; stall_torque = \"6.92 mNm\";");
    assert_int_equal(design_validate(&d, &e), DS_OK);
    double R = design_get(&d, S_MOTOR_R), k = design_get(&d, S_MOTOR_KT);
    double U = 12, w0 = 9800 * RAD_PER_S_PER_RPM, I0 = 0.007, Ts = 6.92e-3;
    /* the two operating points the parameterisation must reproduce */
    assert_rel(R * I0 + k * w0, U, 1e-12);  /* no load */
    assert_rel(k * U / R, Ts, 1e-12);       /* stall */
    assert_rel(design_get(&d, S_MOTOR_KE), k, TOL);
    /* and the printed values it was not given: R 19.8 ohm, k 11.5 mNm/A */
    assert_rel(R, 19.8, 0.02);
    assert_rel(k, 11.5e-3, 0.02);
    /* viscous friction from the no-load current: k I0 = F w0 */
    assert_rel(design_get(&d, S_MOTOR_F) * w0, k * I0, 1e-12);
}

static void design_derives_from_stall_current_and_keeps_given_values(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    /* maxon A-max 22 110121 figures, with the friction torque given */
    load_motor(&d, "amax.cfg", "nominal_voltage = \"12 V\"; no_load_speed = \"10400 rpm\";"
                               "no_load_current = \"16.8 mA\"; stall_current = \"2.23 A\";"
                               "friction_torque = \"0.1 mNm\";");
    assert_int_equal(design_validate(&d, &e), DS_OK);
    double R = design_get(&d, S_MOTOR_R), k = design_get(&d, S_MOTOR_KE);
    double U = 12, w0 = 10400 * RAD_PER_S_PER_RPM, I0 = 16.8e-3;
    assert_rel(R, U / 2.23, 1e-14);
    assert_rel(R * I0 + k * w0, U, 1e-12);
    assert_rel(design_get(&d, S_MOTOR_F) * w0 + 0.1e-3, k * I0, 1e-12);
    /* a printed value wins over the derivation */
    load_motor(&d, "amax2.cfg", "nominal_voltage = \"12 V\"; no_load_speed = \"10400 rpm\";"
                                "stall_current = \"2.23 A\"; terminal_resistance = \"5.39 ohm\";"
                                "torque_constant = \"10.9 mNm/A\";");
    assert_rel(design_get(&d, S_MOTOR_R), 5.39, TOL);
    assert_rel(design_get(&d, S_MOTOR_KE), 10.9e-3, TOL);
}

static int has_warning(const diag_warnings *w, const char *needle)
{
    for (size_t k = 0; k < w->n; k++)
        if (strstr(w->msg[k], needle))
            return 1;
    return 0;
}

/* A lower limit above the upper one of the same quantity is a warning
 * (no design can meet both); equal limits and one-sided ones are not. */
static void contradictory_requirement_limits_are_a_warning(void **state)
{
    (void)state;
    static design d;
    diag e = { "" };
    static const char *const pairs[][2] = {
        { "requirements.deploy_time_min=2.5s", "requirements.deploy_time_max=2s" },
        { "requirements.latch_speed_min=30deg/s", "requirements.latch_speed_max=20deg/s" },
        { "requirements.latch_energy_min=5mJ", "requirements.latch_energy_max=4mJ" },
    };
    for (size_t k = 0; k < 3; k++) {
        for (int v = 0; v < 3; v++) {
            diag_warnings w = { 0 };
            design_init(&d);
            assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
            assert_int_equal(design_set_assignment(&d, pairs[k][0], &e), DS_OK);
            if (v < 2)
                assert_int_equal(design_set_assignment(&d, v == 0 ? pairs[k][1] : pairs[k][0], &e), DS_OK);
            if (v == 1) { /* the upper limit equal to the lower: no warning */
                char eq[96];
                snprintf(eq, sizeof eq, "%.*s_max=%s", (int)(strstr(pairs[k][0], "_min=") - pairs[k][0]),
                         pairs[k][0], strstr(pairs[k][0], "_min=") + 5);
                if (k == 1) /* latch_speed_max is the key's name */
                    snprintf(eq, sizeof eq, "requirements.latch_speed_max=30deg/s");
                assert_int_equal(design_set_assignment(&d, eq, &e), DS_OK);
            }
            design_physics_warnings(&d, &w);
            assert_int_equal(has_warning(&w, "no design can meet both"), v == 0);
        }
    }
}

static void design_checks_datasheet_figures_against_each_other(void **state)
{
    (void)state;
    design d;
    diag_warnings w = { 0 };
    /* maxon RE 25 118752 as printed: consistent */
    load_motor(&d, "re25.cfg", "terminal_resistance = \"2.32 ohm\"; torque_constant = \"23.4 mNm/A\";"
                               "back_emf_constant = \"408 rpm/V\"; rotor_inertia = \"10.8 gcm^2\";"
                               "nominal_voltage = \"24 V\"; stall_current = \"10.4 A\";"
                               "mechanical_time_constant = \"4.55 ms\";");
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 0);
    /* a slipped figure: the inertia ten times too large */
    load_motor(&d, "re25b.cfg", "terminal_resistance = \"2.32 ohm\"; torque_constant = \"23.4 mNm/A\";"
                                "back_emf_constant = \"408 rpm/V\"; rotor_inertia = \"108 gcm^2\";"
                                "nominal_voltage = \"24 V\"; stall_current = \"1.04 A\";"
                                "mechanical_time_constant = \"4.55 ms\";");
    w.n = 0;
    design_physics_warnings(&d, &w);
    assert_true(has_warning(&w, "mechanical_time_constant"));
    assert_true(has_warning(&w, "stall_current"));
}

/* ---- validation ---------------------------------------------------------- */

static void design_validate_names_a_missing_required_value_and_the_file(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char want[800];
    design_init(&d);
    /* k_e and k_t both missing (one alone would be derived from the other) */
    const char *path = put("partial.cfg", "motor = { terminal_resistance = 4.09; };\n"
                                          "gearbox = { ratio = 66; };\npanel = { inertia = 0.5; };\n"
                                          "spring = { stiffness = 0.15; preload_angle = \"3 rad\"; };\n");
    load_ok(&d, path);
    assert_int_equal(design_validate(&d, &e), DS_ERR_INPUT);
    snprintf(want, sizeof want, "motor.back_emf_constant: required value missing (in %s); also missing: "
             "motor.torque_constant", path);
    assert_string_equal(e.msg, want);

    design_init(&d);
    assert_int_equal(design_validate(&d, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "motor.terminal_resistance: required value missing (no design file loaded)"));
    assert_non_null(strstr(e.msg, "also missing: motor.back_emf_constant, motor.torque_constant, gearbox.ratio"));
}

static void design_validate_requires_the_latch_beyond_the_start(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    const char *path = put("min.cfg", minimal_cfg);
    load_ok(&d, path);
    assert_int_equal(design_validate(&d, &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "deployment.start_angle=90 deg", &e), DS_OK);
    assert_int_equal(design_validate(&d, &e), DS_ERR_INPUT);
    assert_string_equal(e.msg, "deployment.latch_angle (90 deg, default) must be beyond "
                               "deployment.start_angle (90 deg, --set)");
}

static void design_validate_requires_an_inductance_for_the_full_model(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    assert_int_equal(design_set_assignment(&d, "simulation.model=full", &e), DS_OK);
    assert_int_equal(design_validate(&d, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "simulation.model: \"full\" (--set) needs motor.inductance > 0"));
    assert_int_equal(design_set_assignment(&d, "motor.inductance=180 uH", &e), DS_OK);
    assert_int_equal(design_validate(&d, &e), DS_OK);
}

static void design_validate_rechecks_ranges_of_values_set_directly(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    d.num[S_MOTOR_R] = -1.0;     /* bypassing the setters */
    assert_int_equal(design_validate(&d, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "motor.terminal_resistance: -1 ohm is out of range"));
}

/* ---- physics warnings ---------------------------------------------------- */

static void design_warns_when_k_e_is_2_pi_times_k_t(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    diag_warnings w = { 0 };
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    /* the paper: k_e = 100.8e-3 (a value per rev/s) against k_t = 16e-3 */
    assert_int_equal(design_set_text(&d, S_MOTOR_KE, "100.8e-3", "--set", &e), DS_OK);
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 1);
    assert_non_null(strstr(w.msg[0], "motor.back_emf_constant (0.1008 V s/rad) is 6.3 x "
                                     "motor.torque_constant (0.016 N m/A); in SI they are equal"));
    assert_non_null(strstr(w.msg[0], "a factor of 2*pi points to a value per rev/s, not per rad/s"));

    /* per rpm taken as per rad/s: factor 60/(2 pi) */
    w.n = 0;
    d.num[S_MOTOR_KE] = 0.016 * 60.0 / (2.0 * PI);
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 1);
    assert_non_null(strstr(w.msg[0], "60/(2*pi) = 9.55"));

    w.n = 0;
    d.num[S_MOTOR_KE] = 0.016 / 1000.0;
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 1);
    assert_non_null(strstr(w.msg[0], "is 1/1000 of motor.torque_constant"));
    assert_non_null(strstr(w.msg[0], "milli prefix"));
}

static void design_does_not_warn_for_1_68_mV_per_rpm_against_16_mNm_per_A(void **state)
{
    (void)state;
    design d;
    diag_warnings w = { 0 };
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    /* 1.68e-3 / (2 pi / 60) = 0.016043, within 5 % of 0.016 */
    assert_rel(d.num[S_MOTOR_KE] / d.num[S_MOTOR_KT], 1.68e-3 / RAD_PER_S_PER_RPM / 16e-3, TOL);
    assert_true(fabs(d.num[S_MOTOR_KE] / d.num[S_MOTOR_KT] - 1.0) < 0.05);
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 0);
}

static void design_warns_when_the_spring_cannot_beat_friction_at_the_latch(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    diag_warnings w = { 0 };
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    assert_int_equal(design_set_assignment(&d, "spring.preload_angle=100 deg", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "panel.hinge_friction_torque=10 mNm", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "gearbox.friction_torque=10 mNm", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "motor.friction_torque=0.08 mNm", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "gearbox.efficiency=0.6", &e), DS_OK);
    /* spring: 0.15 N m/rad * 10 deg = 0.02618 N m;
       friction: 0.01 + 0.01 + 66 * 0.08e-3 / 0.6 = 0.0288 N m */
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 1);
    assert_string_equal(w.msg[0], "the spring torque at the latch (0.02618 N m) does not exceed the friction "
                                  "(0.0288 N m): the panel may come to rest before latching");

    /* a back-drive efficiency of its own counts: 66 * 0.08e-3 / 0.1 = 0.0528 */
    w.n = 0;
    assert_int_equal(design_set_assignment(&d, "spring.preload_angle=110 deg", &e), DS_OK);
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 0);  /* 0.15 * 20 deg = 0.05236 > 0.0288 */
    assert_int_equal(design_set_assignment(&d, "gearbox.backdrive_efficiency=0.1", &e), DS_OK);
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 1);
    assert_non_null(strstr(w.msg[0], "does not exceed the friction (0.0728 N m)"));
}

static void design_warns_when_the_preload_is_short_of_the_latch(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    diag_warnings w = { 0 };
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    assert_int_equal(design_set_assignment(&d, "spring.preload_angle=80 deg", &e), DS_OK);
    design_physics_warnings(&d, &w);
    assert_int_equal(w.n, 2);
    assert_non_null(strstr(w.msg[0], "does not exceed the friction"));
    assert_string_equal(w.msg[1], "spring.preload_angle (80 deg) is not beyond deployment.latch_angle (90 deg): "
                                  "the spring pushes back before the latch");
}

/* ---- writing ------------------------------------------------------------- */

/* Write D to DIR/NAME with design_write. */
static const char *write_to(const design *d, const char *name)
{
    diag e = { "" };
    const char *path = in_dir(name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(design_write(d, f, &e), DS_OK);
    assert_int_equal(fclose(f), 0);
    return path;
}

static char *slurp(const char *path)
{
    static char buf[16384];
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = '\0';
    fclose(f);
    return buf;
}

static void design_write_loads_back_bit_for_bit(void **state)
{
    (void)state;
    design d, back;
    diag e = { "" };
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    /* awkward values: not short decimals, angles not whole degrees */
    d.num[S_MOTOR_R] = 0.1 + 0.2;
    d.num[S_MOTOR_L] = 1e-3 / 3.0;
    d.num[S_MOTOR_J] = 3.8e-7 * (1.0 + 1e-15);
    d.num[S_GEAR_F] = -0.0 + 5e-324;            /* the smallest subnormal */
    d.num[S_PANEL_F] = 0.0;
    d.num[S_SPRING_PRE] = 1.0;                  /* 1 rad */
    d.num[S_DEPLOY_START] = -1e-300;            /* a tiny negative angle (-0 loads as 0) */
    d.num[S_DEPLOY_LATCH] = 0.7;
    d.num[S_SIM_MAX_STEPS] = 1234567.0;
    snprintf(d.text[S_MOTOR_NAME], DESIGN_TEXT_MAX, "quote \" backslash \\ tab \t newline \n end");
    snprintf(d.text[S_PANEL_NAME], DESIGN_TEXT_MAX, "\xC3\xA9t\xC3\xA9 #1 // not a comment");
    const char *path = write_to(&d, "round.cfg");

    design_init(&back);
    load_ok(&back, path);
    assert_memory_equal(back.num, d.num, sizeof d.num);
    for (int i = 0; i < S_COUNT; i++)
        assert_string_equal(back.text[i], d.text[i]);
    assert_int_equal(back.given[S_GEAR_ETA_B], 0);       /* still follows efficiency */
    assert_rel(design_get(&back, S_GEAR_ETA_B), design_get(&d, S_GEAR_ETA_B), 0.0);

    const char *text = slurp(path);
    assert_true(strncmp(text, "# deploysim design, written by deploysim\n", 41) == 0);
    assert_non_null(strstr(text, "    preload_angle = \"1 rad\";"));
    assert_non_null(strstr(text, "    latch_angle = \"0.7 rad\";"));
    assert_non_null(strstr(text, "    terminal_resistance = 0.30000000000000004;  # ohm, "));
    assert_non_null(strstr(text, "    # backdrive_efficiency = 0.6;"));

    /* an angle typed in degrees is written in degrees when that is exact */
    assert_int_equal(design_set_text(&d, S_DEPLOY_LATCH, "12.3456789 deg", "--set", &e), DS_OK);
    text = slurp(write_to(&d, "round3.cfg"));
    assert_non_null(strstr(text, "    latch_angle = \"12.3456789 deg\";"));

    /* the file's own design, untouched, writes short forms */
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    d.given[S_GEAR_ETA_B] = 1;
    d.num[S_GEAR_ETA_B] = 0.55;
    path = write_to(&d, "round2.cfg");
    text = slurp(path);
    assert_non_null(strstr(text, "    terminal_resistance = 4.09;  # ohm, terminal resistance"));
    /* 180 uH is noise in H (0.00017999999999999998): in uH, exact */
    assert_non_null(strstr(text, "    inductance = \"180 uH\";  # H (180 uH), "));
    assert_non_null(strstr(text, "    latch_angle = \"90 deg\";"));
    assert_non_null(strstr(text, "    preload_angle = \"180 deg\";"));
    assert_non_null(strstr(text, "    ratio = 66.0;"));
    assert_non_null(strstr(text, "    max_steps = 5000000;"));
    assert_non_null(strstr(text, "    backdrive_efficiency = 0.55;"));
    design_init(&back);
    load_ok(&back, path);
    assert_memory_equal(back.num, d.num, sizeof d.num);
    assert_int_equal(back.given[S_GEAR_ETA_B], 1);
    assert_int_equal(design_validate(&back, &e), DS_OK);
}

static void design_write_makes_every_default_explicit(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    load_ok(&d, put("min.cfg", minimal_cfg));
    const char *text = slurp(write_to(&d, "defaults.cfg"));
    for (int i = 0; i < S_COUNT; i++) {
        char want[128];
        int commented = i == S_GEAR_ETA_B || (settings_table[i].flags & SETF_OPTIONAL);
        snprintf(want, sizeof want, "\n    %s%s = ", commented ? "# " : "", settings_table[i].name);
        if (!strstr(text, want))
            fail_msg("no line \"%s\" in the written design", want + 1);
    }
    for (int g = 0; settings_groups[g]; g++) {
        char want[64];
        snprintf(want, sizeof want, "\n%s = {\n", settings_groups[g]);
        assert_non_null(strstr(text, want));
    }
    assert_non_null(strstr(text, "    rtol = 1e-08;"));
    assert_non_null(strstr(text, "    model = \"auto\";"));
    assert_non_null(strstr(text, "    start_angle = \"0 deg\";"));
}

static void design_export_refuses_to_overwrite_without_force(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char want[600];
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    const char *out = put("out.cfg", "precious\n");
    assert_int_equal(design_write_export(&d, out, 0, &e), DS_ERR_IO);
    snprintf(want, sizeof want, "%s: exists; use --force to overwrite", out);
    assert_string_equal(e.msg, want);
    assert_string_equal(slurp(out), "precious\n");

    assert_int_equal(design_write_export(&d, out, 1, &e), DS_OK);
    assert_true(strncmp(slurp(out), "# deploysim design", 18) == 0);
    assert_int_equal(count_entries("out.cfg."), 0);     /* no temporary file left */
    design back;
    design_init(&back);
    load_ok(&back, out);
    assert_memory_equal(back.num, d.num, sizeof d.num);
}

static void design_export_writes_a_new_file_atomically(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    const char *out = in_dir("fresh.cfg");
    unlink(out);
    assert_int_equal(design_write_export(&d, out, 0, &e), DS_OK);
    assert_true(exists(out));
    assert_int_equal(count_entries("fresh.cfg."), 0);
    struct stat sb;
    assert_int_equal(stat(out, &sb), 0);
    mode_t mask = umask(0);
    umask(mask);
    assert_int_equal(sb.st_mode & 0777, 0666 & ~mask);  /* not mkstemp's 0600 */
}

static void design_export_writes_nothing_for_an_invalid_design(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    const char *out = in_dir("invalid.cfg");
    unlink(out);
    assert_int_equal(design_write_export(&d, out, 1, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "required value missing"));
    assert_false(exists(out));
    assert_int_equal(count_entries("invalid.cfg"), 0);
}

static void design_export_reports_a_folder_it_cannot_write(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char want[600];
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    const char *out = in_dir("no-such-folder/out.cfg");
    assert_int_equal(design_write_export(&d, out, 0, &e), DS_ERR_IO);
    snprintf(want, sizeof want, "%s: No such file or directory", out);
    assert_string_equal(e.msg, want);
}

static void design_export_onto_a_folder_fails_and_leaves_no_temporary_file(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char want[600];
    design_init(&d);
    load_ok(&d, put("full.cfg", full_cfg));
    const char *out = in_dir("folder.cfg");
    assert_int_equal(mkdir(out, 0777), 0);
    /* refused before anything is written: it is not a regular file */
    assert_int_equal(design_write_export(&d, out, 1, &e), DS_ERR_IO);
    snprintf(want, sizeof want, "%s: not a regular file; not replaced", out);
    assert_string_equal(e.msg, want);
    assert_int_equal(count_entries("folder.cfg."), 0);
    rmdir(out);
}

static void design_formats_values_in_their_display_units(void **state)
{
    (void)state;
    design d;
    char buf[64];
    design_init(&d);
    design_format_value(&d, S_MOTOR_R, buf, sizeof buf);
    assert_string_equal(buf, "");                        /* required, not set */
    load_ok(&d, put("full.cfg", full_cfg));
    const struct { settings_id id; const char *want; } rows[] = {
        { S_MOTOR_NAME, "FAULHABER 2342S024CR" },
        { S_MOTOR_R, "4.09" },      /* ohm    */
        { S_MOTOR_L, "180" },       /* uH     */
        { S_MOTOR_KE, "1.68" },     /* mV/rpm */
        { S_MOTOR_KT, "16" },       /* mNm/A  */
        { S_MOTOR_J, "3.8" },       /* gcm^2  */
        { S_MOTOR_F, "3.77e-07" },  /* N m s/rad */
        { S_MOTOR_TF, "0.08" },     /* mNm    */
        { S_GEAR_ETA, "0.6" },
        { S_GEAR_ETA_B, "0.6" },    /* follows efficiency */
        { S_SPRING_PRE, "180" },    /* deg    */
        { S_DEPLOY_LATCH, "90" },   /* deg    */
        { S_SIM_MODEL, "reduced" },
        { S_SIM_SOLVER, "auto" },
        { S_SIM_MAX_STEPS, "5000000" },
        { S_SIM_MAX_TIME, "600" },
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
        design_format_value(&d, rows[i].id, buf, sizeof buf);
        if (strcmp(buf, rows[i].want) != 0)
            fail_msg("%s.%s shows \"%s\", expected \"%s\"", settings_table[rows[i].id].group,
                     settings_table[rows[i].id].name, buf, rows[i].want);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(design_starts_from_defaults_with_required_values_unset),
        cmocka_unit_test(design_loads_a_full_file_into_si_values),
        cmocka_unit_test(design_keeps_keys_a_file_does_not_name),
        cmocka_unit_test(design_load_names_file_line_and_key_of_a_wrong_unit),
        cmocka_unit_test(design_load_suggests_the_key_meant_by_a_misspelled_one),
        cmocka_unit_test(design_load_rejects_an_unknown_group_and_a_top_level_value),
        cmocka_unit_test(design_load_rejects_values_out_of_range_or_not_finite),
        cmocka_unit_test(design_load_rejects_a_bare_angle_and_values_of_the_wrong_type),
        cmocka_unit_test(design_load_reports_syntax_errors_with_file_and_line),
        cmocka_unit_test(design_load_reports_a_syntax_error_at_a_string_at_its_line),
        cmocka_unit_test(design_load_reports_a_file_it_cannot_open),
        cmocka_unit_test(design_load_leaves_the_design_unchanged_on_failure),
        cmocka_unit_test(design_load_string_names_the_text_in_messages),
        cmocka_unit_test(design_includes_resolve_relative_to_the_including_file),
        cmocka_unit_test(design_own_keys_override_included_ones_in_order),
        cmocka_unit_test(design_include_keeps_line_numbers_right),
        cmocka_unit_test(design_include_loop_is_caught),
        cmocka_unit_test(design_include_of_a_missing_file_names_the_line),
        cmocka_unit_test(design_include_depth_is_limited_to_16),
        cmocka_unit_test(design_set_assignment_parses_group_key_value),
        cmocka_unit_test(design_set_assignment_suggests_a_misspelled_key),
        cmocka_unit_test(design_set_text_takes_bare_si_but_needs_a_unit_for_angles),
        cmocka_unit_test(design_validate_names_a_missing_required_value_and_the_file),
        cmocka_unit_test(design_validate_requires_the_latch_beyond_the_start),
        cmocka_unit_test(design_validate_requires_an_inductance_for_the_full_model),
        cmocka_unit_test(design_validate_rechecks_ranges_of_values_set_directly),
        cmocka_unit_test(design_warns_when_k_e_is_2_pi_times_k_t),
        cmocka_unit_test(design_does_not_warn_for_1_68_mV_per_rpm_against_16_mNm_per_A),
        cmocka_unit_test(design_warns_when_the_spring_cannot_beat_friction_at_the_latch),
        cmocka_unit_test(design_warns_when_the_preload_is_short_of_the_latch),
        cmocka_unit_test(design_write_loads_back_bit_for_bit),
        cmocka_unit_test(design_write_makes_every_default_explicit),
        cmocka_unit_test(design_derives_k_e_from_k_t_alone),
        cmocka_unit_test(design_derives_r_and_k_from_no_load_and_stall_torque),
        cmocka_unit_test(design_derives_from_stall_current_and_keeps_given_values),
        cmocka_unit_test(design_checks_datasheet_figures_against_each_other),
        cmocka_unit_test(design_export_refuses_to_overwrite_without_force),
        cmocka_unit_test(design_export_writes_a_new_file_atomically),
        cmocka_unit_test(design_export_writes_nothing_for_an_invalid_design),
        cmocka_unit_test(design_export_reports_a_folder_it_cannot_write),
        cmocka_unit_test(design_export_onto_a_folder_fails_and_leaves_no_temporary_file),
        cmocka_unit_test(design_formats_values_in_their_display_units),
        cmocka_unit_test(contradictory_requirement_limits_are_a_warning),
    };
    return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
