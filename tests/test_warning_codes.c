/* SPDX-License-Identifier: MIT */
/* test_warning_codes: a warning carries its code and the settings it
 * concerns, filled where it is made (design.c, margin.c, run.c), kept
 * through a copy with a context, and the screen marks its rows from them
 * (issue 32, item 2). */
#include "testutil.h"

#include <string.h>

#include "design_read.h"
#include "diag.h"
#include "run.h"
#include "sheet.h"

static void load(design *d, const char *set1, const char *set2)
{
    diag e = { "" };
    design_init(d);
    assert_int_equal(design_load(d, "configs/default.cfg", &e), DS_OK);
    if (set1 && design_set_assignment(d, set1, &e) != DS_OK)
        fail_msg("%s", e.msg);
    if (set2 && design_set_assignment(d, set2, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

/* Fail unless warning K of W concerns exactly the settings A and B. */
static void assert_two_keys(const diag_warnings *w, int k, int a, int b)
{
    assert_true(k >= 0);
    assert_int_equal(w->nkeys[k], 2);
    assert_int_equal(w->keys[k][0], a);
    assert_int_equal(w->keys[k][1], b);
}

/* The index of the first warning of W with CODE, or -1. */
static int find(const diag_warnings *w, diag_warning_code code)
{
    for (size_t k = 0; k < w->n; k++)
        if (w->code[k] == code)
            return (int)k;
    return -1;
}

static void a_physics_warning_names_its_code_and_settings(void **state)
{
    (void)state;
    static design d;
    /* k_e per rpm taken as per rad/s: 9.55 x k_t */
    load(&d, "motor.back_emf_constant=0.1528 V s/rad", NULL);
    diag_warnings w = { 0 };
    design_physics_warnings(&d, &w);
    int k = find(&w, DIAG_W_KE_KT);
    assert_two_keys(&w, k, S_MOTOR_KE, S_MOTOR_KT);
    assert_true(diag_warn_concerns(&w, (size_t)k, S_MOTOR_KT));
    assert_false(diag_warn_concerns(&w, (size_t)k, S_SPRING_K));
    assert_non_null(strstr(w.msg[k], "motor.back_emf_constant"));

    /* a preload short of the latch: the two angles, and the spring */
    static design d2;
    load(&d2, "spring.preload_angle=80 deg", NULL);
    diag_warnings w2 = { 0 };
    run_design_notes(&d2, &w2, NULL);
    assert_two_keys(&w2, find(&w2, DIAG_W_PRELOAD_LATCH), S_SPRING_PRE, S_DEPLOY_LATCH);
    k = find(&w2, DIAG_W_SPRING_FRICTION);
    assert_true(k >= 0);
    assert_int_equal(w2.nkeys[k], 1);
    assert_int_equal(w2.keys[k][0], S_SPRING_K);
}

static void contradictory_limits_name_both_requirements(void **state)
{
    (void)state;
    static design d;
    load(&d, "requirements.deploy_time_min=5 s", "requirements.deploy_time_max=2 s");
    diag_warnings w = { 0 };
    design_physics_warnings(&d, &w);
    assert_two_keys(&w, find(&w, DIAG_W_LIMITS_CONTRADICT), S_REQ_TIME_MIN, S_REQ_TIME_MAX);
}

static void a_margin_and_a_run_warning_have_their_codes(void **state)
{
    (void)state;
    static design d;
    /* a harness the spring barely beats: the ECSS margin below 0 */
    load(&d, "panel.harness_torque=0.05 N m", NULL);
    diag_warnings w = { 0 };
    run_design_notes(&d, &w, NULL);
    int ecss = find(&w, DIAG_W_MARGIN_ECSS);
    assert_true(ecss >= 0);
    assert_non_null(strstr(w.msg[ecss], "motorisation margin"));
    assert_int_equal(w.nkeys[ecss], 0);

    /* k_e 1000 x k_t: the energy balance does not close (a run's warning) */
    static design d2;
    load(&d2, "motor.back_emf_constant=16 V s/rad", NULL);
    run_result r;
    diag e = { "" };
    assert_int_equal(run_design(&d2, &r, &e), DS_OK);
    diag_warnings rw = { 0 };
    run_warnings(&r.model, &rw);
    int k = find(&rw, DIAG_W_RUN_ENERGY);
    assert_true(k >= 0);
    assert_true(rw.code[k] >= DIAG_W_RUN_FIRST && rw.code[k] <= DIAG_W_RUN_LAST);
    assert_true(diag_warn_concerns(&rw, (size_t)k, S_MOTOR_KE));
}

static void a_copy_keeps_the_code_and_the_settings(void **state)
{
    (void)state;
    diag_warnings a = { 0 }, b = { 0 };
    diag_warn_about(&a, DIAG_W_TAU_M, DIAG_KEYS(S_MOTOR_TAU_M), "x %d", 1);
    diag_warn(&a, "plain");
    diag_warn_append(&b, &a, "case cold");
    assert_int_equal(b.n, 2);
    assert_string_equal(b.msg[0], "case cold: x 1");
    assert_int_equal(b.code[0], DIAG_W_TAU_M);
    assert_int_equal(b.nkeys[0], 1);
    assert_int_equal(b.keys[0][0], S_MOTOR_TAU_M);
    assert_int_equal(b.code[1], DIAG_W_OTHER);
    assert_int_equal(b.nkeys[1], 0);
    diag_warn_copy(&b, &a, 0, NULL);
    assert_string_equal(b.msg[2], "x 1");
    /* more keys than a warning holds: the first DIAG_WARN_KEYS */
    diag_warn_about(&b, DIAG_W_OTHER, DIAG_KEYS(1, 2, 3, 4, 5, 6), "many");
    assert_int_equal(b.nkeys[3], DIAG_WARN_KEYS);
    /* beyond DIAG_MAX_WARNINGS: counted as dropped */
    for (int k = 0; k < DIAG_MAX_WARNINGS; k++)
        diag_warn_copy(&b, &a, 0, "again");
    assert_int_equal(b.n, DIAG_MAX_WARNINGS);
    assert_int_equal(b.dropped, 4);
}

/* The texts of many rows, gathered once each, keep their code and keys. */
static void the_rows_texts_keep_their_codes(void **state)
{
    (void)state;
    static run_texts acc;
    diag_warnings a = { 0 }, b = { 0 }, out = { 0 };
    diag_warn_about(&a, DIAG_W_PRELOAD_LATCH, DIAG_KEYS(S_SPRING_PRE, S_DEPLOY_LATCH), "preload");
    diag_warn_about(&a, DIAG_W_TAU_M, DIAG_KEYS(S_MOTOR_TAU_M), "tau");
    diag_warn_about(&b, DIAG_W_PRELOAD_LATCH, DIAG_KEYS(S_SPRING_PRE, S_DEPLOY_LATCH), "preload");
    run_texts_add(&acc, &a, "case cold");
    run_texts_add(&acc, &b, "case hot");
    run_texts_list(&acc, &out);
    assert_int_equal(out.n, 2);
    assert_string_equal(out.msg[0], "preload");
    assert_two_keys(&out, 0, S_SPRING_PRE, S_DEPLOY_LATCH);
    assert_int_equal(out.code[0], DIAG_W_PRELOAD_LATCH);
    assert_string_equal(out.msg[1], "case cold: tau");
    assert_int_equal(out.code[1], DIAG_W_TAU_M);
    assert_true(diag_warn_concerns(&out, 1, S_MOTOR_TAU_M));
}

/* The screen marks the rows a warning concerns from its keys: k_e and k_t
 * for their warning, and for the run's energy balance its result rows. */
static void the_screen_marks_the_rows_a_warning_concerns(void **state)
{
    (void)state;
    static design d;
    static sheet s;
    diag e = { "" };
    load(&d, "motor.back_emf_constant=16 V s/rad", NULL);
    assert_int_equal(sheet_init(&s, &d, "configs/default.cfg", &e), DS_OK);
    s.nfamily = 0; /* the design's own run is enough */
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    int ke = 0, kt = 0, spring = 0;
    for (size_t r = 0; r < s.nrows; r++) {
        if (s.rows[r].kind != ROW_SETTING)
            continue;
        if (s.rows[r].id == S_MOTOR_KE)
            ke = s.warned[r];
        else if (s.rows[r].id == S_MOTOR_KT)
            kt = s.warned[r];
        else if (s.rows[r].id == S_SPRING_K)
            spring = s.warned[r];
    }
    assert_true(ke && kt);
    assert_false(spring);
    assert_true(find(&s.warnings, DIAG_W_RUN_ENERGY) >= 0);
    /* the same warnings, in the same words, as batch mode's run of it */
    diag_warnings want = { 0 };
    run_result r;
    run_design_notes(&d, &want, NULL);
    assert_int_equal(run_design(&d, &r, &e), DS_OK);
    run_warnings(&r.model, &want);
    assert_int_equal(s.warnings.n, want.n);
    for (size_t k = 0; k < want.n; k++)
        assert_string_equal(s.warnings.msg[k], want.msg[k]);
    sheet_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(a_physics_warning_names_its_code_and_settings),
        cmocka_unit_test(contradictory_limits_name_both_requirements),
        cmocka_unit_test(a_margin_and_a_run_warning_have_their_codes),
        cmocka_unit_test(a_copy_keeps_the_code_and_the_settings),
        cmocka_unit_test(the_rows_texts_keep_their_codes),
        cmocka_unit_test(the_screen_marks_the_rows_a_warning_concerns),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
