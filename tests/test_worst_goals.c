/* SPDX-License-Identifier: MIT */
/* test_worst_goals: --worst-case looks for the failure of every requirement
 * a design sets, against a brute force written here: every corner of the
 * tolerance box and a grid inside it, run through run_design with the
 * toleranced values set by hand (nominal + u * band), in every case.  The
 * worst case must report, for each requirement, a run at least as bad as
 * the brute force's worst, and FAIL where the brute force fails. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "design_read.h"
#include "run.h"
#include "sheet.h"
#include "tolerance.h"

#define GRID 5 /* u in {-1, -0.5, 0, 0.5, 1} per key */

static design *load(const char *file, const char *const *sets)
{
    design *d = malloc(sizeof *d);
    diag e = { "" };
    char text[256];
    if (!d)
        fail_msg("out of memory");
    design_init(d);
    snprintf(text, sizeof text, "@include \"%s\"\n", file);
    if (design_load_string(d, text, "t.cfg", &e) != DS_OK)
        fail_msg("%s", e.msg);
    for (size_t k = 0; sets && sets[k]; k++)
        if (design_set_assignment(d, sets[k], &e) != DS_OK)
            fail_msg("%s: %s", sets[k], e.msg);
    if (design_validate(d, &e) != DS_OK)
        fail_msg("%s", e.msg);
    return d;
}

/* The requirement KEY's margin (SI) in run judgement Q; -inf when it fails
 * without a value (no latch); +inf when the design does not set it. */
static double margin_of(const run_reqs *q, settings_id key)
{
    for (size_t k = 0; k < q->n; k++)
        if (q->r[k].key == key)
            return isnan(q->r[k].margin) ? -HUGE_VAL : q->r[k].margin;
    return HUGE_VAL;
}

/* The points of the GRID^k grid over D's k toleranced keys. */
static size_t grid_points(const design *d, size_t grid)
{
    size_t n = 1;
    for (size_t j = 0; j < d->ntol; j++)
        n *= grid;
    return n;
}

/* Case CI of D (0: nominal) into C, applied by hand and validated. */
static void case_of(const design *d, size_t ci, design *c)
{
    diag e = { "" };
    *c = *d;
    if (ci > 0 && (design_apply_case(c, &d->cases[ci - 1], &e) != DS_OK || design_validate(c, &e) != DS_OK))
        fail_msg("%s", e.msg);
}

/* Point M of the GRID^k grid over case design C's tolerance box (key j at
 * u = -1 + 2 (digit j of M in base GRID) / (GRID - 1)), run into *RR; W is
 * scratch. */
static void grid_run(const design *c, design *w, size_t m, size_t grid, run_result *rr)
{
    diag e = { "" };
    *w = *c;
    for (size_t j = 0, r = m; j < c->ntol; j++, r /= grid) {
        const design_tolerance *t = &c->tol[j];
        double x = design_get(c, t->key), band = t->relative ? fabs(x) * t->amount / 100.0 : t->amount;
        double u = -1.0 + 2.0 * (double)(r % grid) / (double)(grid - 1);
        w->num[t->key] = x + u * band;
        w->given[t->key] = 1;
    }
    if (run_design(w, rr, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

/* The brute force for case CI of D (0: nominal): over every point of the
 * GRID^k grid (its corners among them), the smallest margin of each
 * requirement the case sets into BYKEY[its settings key] (+inf for the
 * others); GRID points per key. */
static void brute_case(const design *d, size_t ci, size_t grid, double bykey[S_COUNT])
{
    design *c = malloc(sizeof *c), *w = malloc(sizeof *w);
    size_t n = grid_points(d, grid);
    assert_non_null(c);
    assert_non_null(w);
    for (int k = 0; k < S_COUNT; k++)
        bykey[k] = HUGE_VAL;
    case_of(d, ci, c);
    for (size_t m = 0; m < n; m++) {
        run_result rr;
        grid_run(c, w, m, grid, &rr);
        for (size_t j = 0; j < rr.reqs.n; j++) {
            settings_id key = rr.reqs.r[j].key;
            double mg = margin_of(&rr.reqs, key);
            if (mg < bykey[key])
                bykey[key] = mg;
        }
    }
    free(c);
    free(w);
}

/* The brute force over every case: the smallest margin of each requirement
 * of D (in the order run_requirements_eval gives them) into WORST[]. */
static void brute_min_margins(const design *d, size_t grid, double worst[RUN_REQ_MAX])
{
    double bykey[S_COUNT];
    model_result none;
    run_reqs q;
    memset(&none, 0, sizeof none);
    run_requirements_eval(d, &none, NULL, &q);
    for (size_t j = 0; j < RUN_REQ_MAX; j++)
        worst[j] = HUGE_VAL;
    for (size_t ci = 0; ci <= d->ncases; ci++) {
        brute_case(d, ci, grid, bykey);
        for (size_t j = 0; j < q.n; j++)
            if (bykey[q.r[j].key] < worst[j])
                worst[j] = bykey[q.r[j].key];
    }
}

/* The brute force's smallest margin of requirement KEY of D. */
static double brute_min_margin(const design *d, settings_id key, size_t grid)
{
    double worst[RUN_REQ_MAX];
    model_result none;
    run_reqs q;
    memset(&none, 0, sizeof none);
    run_requirements_eval(d, &none, NULL, &q);
    brute_min_margins(d, grid, worst);
    for (size_t j = 0; j < q.n; j++)
        if (q.r[j].key == key)
            return worst[j];
    fail_msg("the design does not set the requirement");
    return NAN;
}

/* The worst case's row for requirement KEY: the goal of its failing
 * direction, searched, asked for by KEY, no better than the brute force. */
static void check_requirement(const design *d, const tol_worst *w, settings_id key, double brute)
{
    model_result none;
    run_reqs q;
    memset(&none, 0, sizeof none);
    run_requirements_eval(d, &none, NULL, &q);
    const run_req *req = NULL;
    for (size_t k = 0; k < q.n; k++)
        if (q.r[k].key == key)
            req = &q.r[k];
    assert_non_null(req);
    tol_goal g = tol_goal_for(req->q, req->is_min);
    if (g == TOL_GOALS)
        fail_msg("requirements.%s has no worst-case goal", req->name);
    assert_int_equal(tol_goal_quantity(g), req->q);
    assert_int_equal(tol_goal_lowest(g), req->is_min);
    const tol_worst_one *o = &w->w[g];
    assert_true(o->searched);
    assert_non_null(o->requirement);
    assert_string_equal(o->requirement, req->name);
    if (!isfinite(brute) && brute < 0) {
        /* it fails without a value somewhere (no lock-up on a rigid latch,
           no latch): some reported row fails it */
        int failed = 0;
        for (int h = 0; h < TOL_GOALS; h++)
            failed |= w->w[h].found && margin_of(&w->w[h].run.reqs, key) < 0;
        if (!failed)
            fail_msg("%s fails without a value in the brute force, and no worst case fails it", req->name);
        return;
    }
    assert_true(o->found);
    double got = margin_of(&o->run.reqs, key), slack = 1e-7 * fmax(fabs(req->limit), fabs(brute));
    if (!(got <= brute + slack))
        fail_msg("%s: %s reports margin %.10g, the brute force finds %.10g", req->name, tol_goal_name(g), got,
                 brute);
    if (brute < 0)
        assert_false(o->run.reqs.all_pass);
}

static void every_requirement_of_the_settings_table_has_a_goal_of_its_failing_direction(void **state)
{
    (void)state;
    /* both latch kinds: the lock-up's quantities exist only on a compliant one */
    static const char *const rigid[] = { "tolerances.spring.stiffness=10 %", "tolerances.panel.inertia=10 %",
                                         "panel.harness_torque=0.002 N m", NULL };
    static const char *const compliant[] = { "tolerances.spring.stiffness=10 %", "panel.harness_torque=0.002 N m",
                                             "latch.stiffness=1e3 N m/rad", NULL }; /* ~30 ms a run */
    const char *const *sets[2] = { rigid, compliant };
    for (int kind = 0; kind < 2; kind++) {
        design *d = load("configs/default.cfg", sets[kind]);
        diag e = { "" };
        size_t nkeys = 0;
        double brute[RUN_REQ_MAX];
        /* every requirement the settings table has, set at once */
        for (int s = 0; s < S_COUNT; s++)
            if (strcmp(settings_table[s].group, "requirements") == 0) {
                assert_int_equal(design_set_value(d, (settings_id)s, 1.0, "test", &e), DS_OK);
                nkeys++;
            }
        assert_true(nkeys >= 12);
        model_result none;
        run_reqs q;
        memset(&none, 0, sizeof none);
        run_requirements_eval(d, &none, NULL, &q);
        assert_int_equal(q.n, nkeys); /* each is judged */
        tol_worst *w = malloc(sizeof *w);
        assert_non_null(w);
        assert_int_equal(tol_worst_case(d, 0, d->ncases, w, &e), DS_OK);
        brute_min_margins(d, GRID, brute);
        for (size_t k = 0; k < q.n; k++)
            check_requirement(d, w, q.r[k].key, brute[k]);
        free(w);
        free(d);
    }
}

/* The audit's first design: the hot case's harness torque makes the
 * motorisation margin fail at a corner; no fixed goal looks there. */
static void the_lowest_motorisation_margin_at_a_hot_corner_fails(void **state)
{
    (void)state;
    static const char *const sets[] = { "requirements.motorisation_margin_min=0.5",
                                        "panel.harness_torque=0.001", "cases.hot.panel.harness_torque=0.02",
                                        NULL };
    design *d = load("configs/cases-example.cfg", sets);
    tol_worst w;
    diag e = { "" };
    double brute = brute_min_margin(d, S_REQ_MOTOR_MARGIN, GRID);
    assert_true(brute < 0); /* the corner fails: -0.086 */
    assert_int_equal(tol_worst_case(d, 0, d->ncases, &w, &e), DS_OK);
    check_requirement(d, &w, S_REQ_MOTOR_MARGIN, brute);
    const tol_worst_one *o = &w.w[TOL_MIN_MOTOR_MARGIN];
    assert_string_equal(tol_case_name(d, o->case_index), "hot");
    int fails, judged;
    char buf[1024];
    tol_worst_verdict(d, &w, &fails, &judged, buf, sizeof buf);
    assert_true(fails >= 1 && judged >= fails);
    assert_non_null(strstr(buf, "lowest_motorisation_margin (hot) fails motorisation_margin_min"));
    free(d);
}

/* The audit's second design: a 20 % panel inertia band; a light panel in
 * the cold case latches below latch_speed_min. */
static void the_lowest_latch_speed_at_a_cold_corner_fails(void **state)
{
    (void)state;
    static const char *const sets[] = { "tolerances.panel.inertia=20%", "requirements.latch_speed_min=51.2deg/s",
                                        NULL };
    design *d = load("configs/cases-example.cfg", sets);
    tol_worst w;
    diag e = { "" };
    double brute = brute_min_margin(d, S_REQ_LATCH_SPEED_MIN, GRID);
    assert_true(brute < 0); /* 51.08 deg/s at the cold, light, soft corner */
    assert_int_equal(tol_worst_case(d, 0, d->ncases, &w, &e), DS_OK);
    check_requirement(d, &w, S_REQ_LATCH_SPEED_MIN, brute);
    assert_string_equal(tol_case_name(d, w.w[TOL_MIN_LATCH_SPEED].case_index), "cold");
    int fails, judged;
    tol_worst_verdict(d, &w, &fails, &judged, NULL, 0);
    assert_true(fails >= 1);
    free(d);
}

/* Not monotone: with a 10 H inductance the latch speed dips near R_ext
 * 1.85 ohm, so both ends of R_ext 2.2 +- 0.8 ohm pass latch_speed_min and
 * the inside fails; the search inside finds it and warns. */
static void a_lowest_latch_speed_inside_the_band_is_found_and_named(void **state)
{
    (void)state;
    static const char *const sets[] = { "motor.inductance=10 H", "circuit.external_resistance=2.2",
                                        "tolerances.circuit.external_resistance=0.8",
                                        "requirements.latch_speed_min=5 deg/s", NULL };
    design *d = load("configs/default.cfg", sets);
    tol_worst w;
    diag e = { "" };
    double corners = brute_min_margin(d, S_REQ_LATCH_SPEED_MIN, 2);
    double inside = brute_min_margin(d, S_REQ_LATCH_SPEED_MIN, 161); /* every 0.01 ohm */
    assert_true(corners > 0 && inside < 0); /* the corners pass, a point inside fails */
    assert_int_equal(tol_worst_case(d, 0, 0, &w, &e), DS_OK);
    check_requirement(d, &w, S_REQ_LATCH_SPEED_MIN, inside);
    assert_string_equal(w.w[TOL_MIN_LATCH_SPEED].method, "corners+interior");
    char why[1024];
    tol_worst_warning(d, &w, TOL_MIN_LATCH_SPEED, why, sizeof why);
    assert_non_null(strstr(why, "lowest_latch_speed is not monotone in circuit.external_resistance"));
    free(d);
}

/* A design without the new requirements searches the goals it searched
 * before, and no others. */
static void without_those_requirements_only_the_fixed_goals_are_searched(void **state)
{
    (void)state;
    design *d = load("configs/cases-example.cfg", NULL);
    tol_worst w;
    diag e = { "" };
    assert_int_equal(tol_worst_case(d, 0, d->ncases, &w, &e), DS_OK);
    for (int g = 0; g < TOL_GOALS; g++) {
        assert_int_equal(w.w[g].searched, g <= TOL_MIN_LATCH_ENERGY);
        assert_int_equal(w.w[g].found, g <= TOL_MAX_PEAK_CURRENT); /* a rigid latch */
    }
    /* its requirements name the goals that look for them */
    assert_string_equal(w.w[TOL_LONGEST_TIME].requirement, "deploy_time_max");
    assert_string_equal(w.w[TOL_MAX_LATCH_SPEED].requirement, "latch_speed_max");
    assert_null(w.w[TOL_SHORTEST_TIME].requirement);
    free(d);
}

/* The brute force for one case CI of D: the smallest margin of requirement
 * KEY over the grid (+inf when the case does not set it); *OTHERS: the
 * smallest margin of every other requirement the case sets. */
static double brute_case_margin(const design *d, size_t ci, settings_id key, size_t grid, double *others)
{
    double bykey[S_COUNT];
    brute_case(d, ci, grid, bykey);
    *others = HUGE_VAL;
    for (int k = 0; k < S_COUNT; k++)
        if (k != (int)key && bykey[k] < *others)
            *others = bykey[k];
    return bykey[key];
}

/* A requirement only the cold case sets (deploy_time_min): the shortest
 * deployment over all the cases is the hot case's, which sets none, so the
 * rows pass; the cold case's own shortest fails.  The brute force finds
 * the failure; the verdict must too, with a row of its own, no better. */
static void a_requirement_only_one_case_sets_is_judged_on_that_cases_own_worst(void **state)
{
    (void)state;
    static const char *const fails_sets[] = { "cases.cold.requirements.deploy_time_min=1.6 s",
                                              "requirements.latch_speed_max=100 deg/s", NULL };
    static const char *const passes_sets[] = { "cases.cold.requirements.deploy_time_min=1.3 s",
                                               "requirements.latch_speed_max=100 deg/s", NULL };
    for (int v = 0; v < 2; v++) {
        design *d = load("configs/cases-example.cfg", v == 0 ? fails_sets : passes_sets);
        assert_string_equal(tol_case_name(d, 1), "cold");
        double others, brute = brute_case_margin(d, 1, S_REQ_TIME_MIN, GRID, &others);
        assert_true(others >= 0); /* the cold case's other requirements pass everywhere */
        for (size_t c = 0; c <= d->ncases; c++) {
            double o2;
            if (c != 1) {
                assert_true(brute_case_margin(d, c, S_REQ_TIME_MIN, 2, &o2) == HUGE_VAL);
                assert_true(o2 >= 0); /* and every other case passes everything */
            }
        }
        tol_worst *w = malloc(sizeof *w);
        diag e = { "" };
        assert_non_null(w);
        assert_int_equal(tol_worst_case(d, 0, d->ncases, w, &e), DS_OK);
        assert_true(w->own_searched);
        int fails, judged;
        char buf[2048];
        tol_worst_verdict(d, w, &fails, &judged, buf, sizeof buf);
        const tol_worst_one *own = NULL;
        for (size_t i = 0; i < w->nown; i++)
            if (w->own[i].goal == TOL_SHORTEST_TIME)
                own = &w->own[i];
        if (v == 0) {
            assert_true(brute < 0); /* 1.517 s at a corner of the cold case */
            assert_true(fails >= 1);
            assert_non_null(strstr(buf, "shortest_deploy_time (cold, its own requirements) fails deploy_time_min"));
            assert_non_null(own);
            assert_int_equal(w->nown, 1); /* only the goal of the failing requirement */
            assert_string_equal(tol_case_name(d, own->case_index), "cold");
            assert_true(margin_of(&own->run.reqs, S_REQ_TIME_MIN) <= brute + 1e-9);
            /* the row over all the cases is another case's, and passes */
            assert_true(w->w[TOL_SHORTEST_TIME].case_index != own->case_index);
            assert_true(w->w[TOL_SHORTEST_TIME].run.reqs.all_pass);
        } else {
            assert_true(brute > 0);
            assert_int_equal(fails, 0);
            assert_int_equal(w->nown, 0);
        }
        free(w);
        free(d);
    }
    /* the same requirement in every case: one search, as before */
    static const char *const same[] = { "requirements.deploy_time_min=1.3 s", NULL };
    design *d = load("configs/cases-example.cfg", same);
    tol_worst *w = malloc(sizeof *w);
    diag e = { "" };
    assert_non_null(w);
    assert_int_equal(tol_worst_case(d, 0, d->ncases, w, &e), DS_OK);
    assert_false(w->own_searched);
    free(w);
    free(d);
}

/* Each case is searched inside its own box from its own worst corners: a
 * case with a 10 H inductance peaks inside the R_ext band (25.44 deg/s)
 * while the worst corner of all is the nominal case's (25.04 deg/s); the
 * search from that corner only, in the nominal case, said "all pass". */
static void each_case_is_searched_inside_from_its_own_worst_corner(void **state)
{
    (void)state;
    static const char *const sets[] = { "circuit.external_resistance=7.7769",
                                        "tolerances.circuit.external_resistance=3.9646",
                                        "tolerances.spring.stiffness=20%", "requirements.latch_speed_max=25.2deg/s",
                                        "cases.ind.motor.inductance=10 H", NULL };
    design *d = load("configs/default.cfg", sets);
    assert_string_equal(tol_case_name(d, 1), "ind");
    double others, brute = brute_case_margin(d, 1, S_REQ_LATCH_SPEED, 81, &others); /* every 0.1 ohm, 0.5 % k */
    assert_true(brute < 0);
    double corners = brute_case_margin(d, 1, S_REQ_LATCH_SPEED, 2, &others);
    assert_true(corners > 0); /* the case's corners pass: the failure is inside */
    tol_worst *w = malloc(sizeof *w);
    diag e = { "" };
    assert_non_null(w);
    assert_int_equal(tol_worst_case(d, 0, d->ncases, w, &e), DS_OK);
    const tol_worst_one *o = &w->w[TOL_MAX_LATCH_SPEED];
    assert_string_equal(tol_case_name(d, o->case_index), "ind");
    assert_true(margin_of(&o->run.reqs, S_REQ_LATCH_SPEED) <= brute + 1e-9);
    int fails, judged;
    char buf[1024];
    tol_worst_verdict(d, w, &fails, &judged, buf, sizeof buf);
    assert_non_null(strstr(buf, "highest_latch_speed (ind) fails latch_speed_max"));
    free(w);
    free(d);
}

/* A peak just inside a corner: with a 10 H inductance the latch speed
 * peaks at R_ext 10.5 ohm, 0.11 ohm inside the band's low end (10.386 ohm)
 * and nearer to it than the compass's smallest move (1/8 of the band, 0.39
 * ohm); the golden section inward from the edge finds it. */
static void a_peak_just_inside_a_corner_is_found(void **state)
{
    (void)state;
    static const char *const sets[] = { "motor.inductance=10 H", "circuit.external_resistance=13.4865",
                                        "tolerances.circuit.external_resistance=3.1005",
                                        "requirements.latch_speed_max=21.703 deg/s", NULL };
    design *d = load("configs/default.cfg", sets);
    double others, corners = brute_case_margin(d, 0, S_REQ_LATCH_SPEED, 2, &others);
    double inside = brute_case_margin(d, 0, S_REQ_LATCH_SPEED, 601, &others); /* every 0.01 ohm */
    assert_true(corners > 0 && inside < 0);
    tol_worst *w = malloc(sizeof *w);
    diag e = { "" };
    assert_non_null(w);
    assert_int_equal(tol_worst_case(d, 0, 0, w, &e), DS_OK);
    assert_true(margin_of(&w->w[TOL_MAX_LATCH_SPEED].run.reqs, S_REQ_LATCH_SPEED) <= inside + 1e-9);
    int fails, judged;
    tol_worst_verdict(d, w, &fails, &judged, NULL, 0);
    assert_true(fails >= 1);
    free(w);
    free(d);
}

/* The screen's W: a row per goal, the new one among them, judged as
 * --worst-case judges it, and the heading's count is the verdict's. */
static void the_screen_shows_the_new_goals_rows_and_the_same_verdict(void **state)
{
    (void)state;
    static const char *const sets[] = { "requirements.motorisation_margin_min=0.5",
                                        "cases.hot.panel.harness_torque=0.02", NULL };
    design *d = load("configs/cases-example.cfg", sets);
    sheet *s = calloc(1, sizeof *s);
    diag e = { "" };
    assert_non_null(s);
    assert_int_equal(sheet_init(s, d, "configs/cases-example.cfg", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(sheet_tol_run(&s->tol, &s->d, NULL, NULL, NULL, &e), DS_OK);
    sheet_tol_adopt(s, &s->tol, s->gen);
    int shown = 0;
    for (size_t i = 0; i < s->nrows; i++)
        if (s->rows[i].kind == ROW_TOLERANCE && s->rows[i].id == SHEET_TOL_ROW_GOAL(TOL_MIN_MOTOR_MARGIN)) {
            char label[128], value[64], info[1024];
            sheet_tol_row_text(sheet_tol_shown(s), &s->d, s->rows[i].id, label, sizeof label, value, sizeof value,
                               NULL, 0);
            assert_string_equal(label, "lowest motorisation margin (hot)");
            assert_true(strtod(value, NULL) < 0.5);
            assert_int_equal(sheet_tol_row_verdict(sheet_tol_shown(s), s->rows[i].id), VERDICT_FAIL);
            sheet_tol_row_info(sheet_tol_shown(s), &s->d, s->rows[i].id, info, sizeof info);
            assert_non_null(strstr(info, "motorisation_margin_min"));
            shown++;
        }
    assert_int_equal(shown, 1);
    int fails, judged;
    char want[128];
    tol_worst_verdict(&s->d, &s->tol.worst, &fails, &judged, NULL, 0);
    snprintf(want, sizeof want, "%d of %d worst cases FAIL", fails, judged);
    assert_non_null(strstr(s->tol_heading, want));
    sheet_free(s);
    free(s);
    free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_requirement_of_the_settings_table_has_a_goal_of_its_failing_direction),
        cmocka_unit_test(the_lowest_motorisation_margin_at_a_hot_corner_fails),
        cmocka_unit_test(the_lowest_latch_speed_at_a_cold_corner_fails),
        cmocka_unit_test(a_lowest_latch_speed_inside_the_band_is_found_and_named),
        cmocka_unit_test(without_those_requirements_only_the_fixed_goals_are_searched),
        cmocka_unit_test(the_screen_shows_the_new_goals_rows_and_the_same_verdict),
        cmocka_unit_test(a_requirement_only_one_case_sets_is_judged_on_that_cases_own_worst),
        cmocka_unit_test(each_case_is_searched_inside_from_its_own_worst_corner),
        cmocka_unit_test(a_peak_just_inside_a_corner_is_found),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
