/* SPDX-License-Identifier: MIT */
/* test_presets: every shipped preset loads and deploys; designs name
 * presets by string or by a preset key with overrides; the search path;
 * errors for unknown presets and for preset files that hold other groups. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "design.h"
#include "model.h"
#include "preset.h"
#include "units.h"
#include "design_read.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/deploysim-presets-XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *put(const char *rel, const char *text)
{
    static char path[512];
    char dir[512];
    snprintf(path, sizeof path, "%s/%s", tmpdir, rel);
    snprintf(dir, sizeof dir, "%s", path);
    for (char *p = dir + strlen(tmpdir) + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            mkdir(dir, 0700);
            *p = '/';
        }
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static const char *mech =
    "spring = { stiffness = \"0.15 N m/rad\"; preload_angle = \"180 deg\"; };\n"
    "circuit = { external_resistance = \"20 ohm\"; };\n";

static void every_shipped_preset_loads_and_deploys(void **state)
{
    (void)state;
    preset_info *list = NULL;
    size_t n = 0;
    diag e = { "" };
    assert_int_equal(preset_list(-1, "configs/default.cfg", &list, &n, &e), DS_OK);
    size_t kinds[PRESET_KINDS] = { 0 };
    for (size_t k = 0; k < n; k++) {
        const preset_info *p = &list[k];
        if (p->error[0])
            fail_msg("preset %s: %s", p->name, p->error);
        if (!p->source[0])
            fail_msg("preset %s names no source", p->name);
        kinds[p->kind]++;
        /* the default design with this part swapped in */
        design d;
        design_init(&d);
        if (design_load(&d, "configs/default.cfg", &e) != DS_OK)
            fail_msg("%s", e.msg);
        if (design_use_preset(&d, preset_kind_group(p->kind), p->name, "configs/default.cfg", "test", &e) != DS_OK)
            fail_msg("preset %s: %s", p->name, e.msg);
        if (design_validate(&d, &e) != DS_OK)
            fail_msg("preset %s: %s", p->name, e.msg);
        diag_warnings w = { 0 };
        design_physics_warnings(&d, &w);
        if (w.n > 0)
            fail_msg("preset %s: %s", p->name, w.msg[0]); /* shipped data is consistent */
        model_params mp;
        model_result r;
        if (model_params_from_design(&d, design_get(&d, S_CIRCUIT_REXT), MODEL_AUTO, &mp, &e) != DS_OK ||
            model_run(&mp, &r, 0, NULL, NULL, &e) != DS_OK)
            fail_msg("preset %s: %s", p->name, e.msg);
        if (!(fabs(r.energy_imbalance) < 1e-2))
            fail_msg("preset %s: energy imbalance %g", p->name, r.energy_imbalance);
    }
    assert_true(kinds[PRESET_MOTOR] >= 5);
    assert_true(kinds[PRESET_GEARHEAD] >= 1);
    assert_true(kinds[PRESET_PANEL] >= 1);
    /* sorted by kind, then name, each once */
    for (size_t k = 1; k < n; k++)
        assert_true(list[k - 1].kind < list[k].kind ||
                    (list[k - 1].kind == list[k].kind && strcmp(list[k - 1].name, list[k].name) < 0));
    free(list);
}

static void a_design_names_its_motor_by_string(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char text[1024];
    snprintf(text, sizeof text, "motor = \"faulhaber-2232u012sr\";\ngearbox = \"faulhaber-22-7-159\";\n"
                                "panel = \"paper-honeycomb-60x60\";\n%s", mech);
    design_init(&d);
    assert_int_equal(design_load_string(&d, text, "configs/named.cfg", &e), DS_OK);
    assert_int_equal(design_validate(&d, &e), DS_OK);
    /* the paper's Table I, in SI */
    assert_rel(design_get(&d, S_MOTOR_R), 4.09, 1e-15);
    assert_rel(design_get(&d, S_MOTOR_KT), 16e-3, 1e-15);
    assert_rel(design_get(&d, S_MOTOR_KE), 1.68e-3 / (2 * UNITS_PI / 60), 1e-14);
    assert_rel(design_get(&d, S_MOTOR_J), 3.8e-7, 1e-14);
    assert_rel(design_get(&d, S_GEAR_N), 159, 0);
    assert_rel(design_get(&d, S_GEAR_ETA_B), 0.6, 1e-15);
    assert_string_equal(d.preset[PRESET_MOTOR], "faulhaber-2232u012sr");
    assert_non_null(strstr(d.origin[S_MOTOR_R], "preset faulhaber-2232u012sr"));
    diag_warnings notes = { 0 };
    design_notes(&d, &notes);
    assert_true(notes.n >= 3);
    assert_non_null(strstr(notes.msg[0], "motor: preset faulhaber-2232u012sr; source: paper Table I"));
}

static void a_preset_key_with_overrides_keeps_the_overrides(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char text[1024];
    snprintf(text, sizeof text, "gearbox = { ratio = 100; };\npanel = { inertia = 0.2; };\n"
                                "motor = { terminal_resistance = \"4.3 ohm\"; preset = \"faulhaber-2232u012sr\"; };\n%s",
             mech);
    design_init(&d);
    assert_int_equal(design_load_string(&d, text, "configs/override.cfg", &e), DS_OK);
    assert_rel(design_get(&d, S_MOTOR_R), 4.3, 1e-15); /* the override, though written first */
    assert_rel(design_get(&d, S_MOTOR_KT), 16e-3, 1e-15);
    assert_non_null(strstr(d.origin[S_MOTOR_R], "override.cfg:3"));
}

static void selecting_a_preset_replaces_the_whole_group(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "motor.friction_torque=1 mNm", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "motor=maxon-re25-118752", &e), DS_OK);
    assert_rel(design_get(&d, S_MOTOR_R), 2.32, 1e-15);
    assert_rel(design_get(&d, S_MOTOR_TF), 0.0, 0); /* not carried over from the old motor */
    assert_rel(design_get(&d, S_MOTOR_KE), 1.0 / (408 * 2 * UNITS_PI / 60), 1e-14); /* speed constant */
    assert_string_equal(d.preset[PRESET_MOTOR], "maxon-re25-118752");
    assert_rel(design_get(&d, S_GEAR_N), 159, 0); /* other groups untouched */
    assert_int_equal(design_set_assignment(&d, "gearbox.preset=faulhaber-16-7-43", &e), DS_OK);
    assert_rel(design_get(&d, S_GEAR_N), 43, 0);
}

static void an_unknown_preset_names_the_search_path(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load_string(&d, "motor = \"no-such-motor\";\n", "configs/x.cfg", &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "configs/x.cfg:1: motor: no motor preset \"no-such-motor\""));
    assert_non_null(strstr(e.msg, "configs/motors"));
    assert_int_equal(design_set_assignment(&d, "motor=../../etc/passwd", &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not a preset name"));
}

static void a_preset_file_holds_only_its_group(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    put("motors/bad.cfg", "motor = { terminal_resistance = 1.0; };\ngearbox = { ratio = 3; };\n");
    const char *design_path = put("d.cfg", "motor = \"bad\";\n");
    design_init(&d);
    assert_int_equal(design_load(&d, design_path, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "bad.cfg:2: gearbox.ratio: a motor preset holds only motor"));
}

static void a_preset_may_name_another_beside_it(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    put("nest/motors/base.cfg", "motor = { source = \"test\"; terminal_resistance = 6.0; torque_constant = 0.02; };\n");
    put("nest/motors/variant.cfg", "motor = { preset = \"base\"; terminal_resistance = 7.0; };\n");
    const char *path = put("nest/d.cfg", "motor = \"variant\";\n");
    design_init(&d);
    if (design_load(&d, path, &e) != DS_OK)
        fail_msg("%s", e.msg);
    assert_rel(design_get(&d, S_MOTOR_R), 7.0, 0);
    assert_rel(design_get(&d, S_MOTOR_KT), 0.02, 0);
}

static void the_design_folder_comes_first_then_xdg_config_home(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    char xdg[400], path[1100];
    snprintf(xdg, sizeof xdg, "%s/xdg", tmpdir);
    put("xdg/deploysim/motors/mine.cfg", "motor = { source = \"bench\"; terminal_resistance = 7.0; torque_constant = 0.01; };\n");
    put("xdg/deploysim/motors/faulhaber-2232u012sr.cfg", "motor = { source = \"shadow\"; terminal_resistance = 99.0; torque_constant = 0.01; };\n");
    setenv("XDG_CONFIG_HOME", xdg, 1);
    assert_int_equal(preset_find(PRESET_MOTOR, "mine", "configs/default.cfg", path, sizeof path, &e), DS_OK);
    assert_non_null(strstr(path, "xdg/deploysim/motors/mine.cfg"));
    /* a shipped name in the design's folder wins over the user's copy */
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    assert_rel(design_get(&d, S_MOTOR_R), 4.09, 1e-15);
    unsetenv("XDG_CONFIG_HOME");
}

static void derived_values_are_noted_with_how(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    /* every shipped motor now gives k_e (or k_n): a motor group without it */
    assert_int_equal(design_load_string(&d, "motor = { name = \"2224 without k_e\"; terminal_resistance = "
                                        "\"8.77 ohm\"; torque_constant = \"0.0146 N m/A\"; };\n",
                                        "configs/no-ke.cfg", &e), DS_OK);
    diag_warnings notes = { 0 };
    design_notes(&d, &notes);
    int found = 0;
    for (size_t k = 0; k < notes.n; k++)
        if (strstr(notes.msg[k], "motor.back_emf_constant") && strstr(notes.msg[k], "torque constant"))
            found = 1;
    assert_true(found);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_shipped_preset_loads_and_deploys),
        cmocka_unit_test(a_design_names_its_motor_by_string),
        cmocka_unit_test(a_preset_key_with_overrides_keeps_the_overrides),
        cmocka_unit_test(selecting_a_preset_replaces_the_whole_group),
        cmocka_unit_test(an_unknown_preset_names_the_search_path),
        cmocka_unit_test(a_preset_file_holds_only_its_group),
        cmocka_unit_test(a_preset_may_name_another_beside_it),
        cmocka_unit_test(the_design_folder_comes_first_then_xdg_config_home),
        cmocka_unit_test(derived_values_are_noted_with_how),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
