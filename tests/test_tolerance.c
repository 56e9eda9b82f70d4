/* SPDX-License-Identifier: MIT */
/* test_tolerance: temperature physics against the formula written here,
 * cases and tolerances in design files (errors, export round trip), the
 * worst-case corners against Monte Carlo samples of the same tolerances,
 * and the counter-based streams (thread count, split ranges). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "montecarlo.h"
#include "sheet.h"
#include "sheet_row.h"
#include "tolerance.h"
#include "design_read.h"
#include "design_write.h"

static design load_default(const char *extra)
{
    design d;
    diag e = { "" };
    char text[4096];
    design_init(&d);
    snprintf(text, sizeof text, "@include \"configs/default.cfg\"\n%s", extra ? extra : "");
    if (design_load_string(&d, text, "t.cfg", &e) != DS_OK || design_validate(&d, &e) != DS_OK)
        fail_msg("%s", e.msg);
    return d;
}

static model_params params_at(const design *d, const char *temperature)
{
    design w = *d;
    diag e = { "" };
    model_params p;
    if (design_set_text(&w, S_ENV_T, temperature, "test", &e) != DS_OK ||
        model_params_from_design(&w, 50.0, MODEL_AUTO, &p, &e) != DS_OK)
        fail_msg("%s", e.msg);
    return p;
}

static void winding_resistance_at_minus_40_and_plus_85_matches_the_formula(void **state)
{
    (void)state;
    design d = load_default("motor = { magnet_tempco = \"-0.2 %/K\"; };\n");
    /* the FAULHABER preset gives R = 4.09 ohm, k = 16 mNm/A at 22 C, copper */
    const double R = 4.09, k = 0.016, a = 0.00393, b = -0.002, Tref = 22.0;
    const double T[2] = { -40.0, 85.0 };
    const char *text[2] = { "-40 C", "+85 C" };
    for (int i = 0; i < 2; i++) {
        model_params p = params_at(&d, text[i]);
        assert_rel(p.R, R * (1.0 + a * (T[i] - Tref)), 1e-14);
        assert_rel(p.k_t, k * (1.0 + b * (T[i] - Tref)), 1e-14);
        assert_rel(p.k_e, 1.68e-3 / (2.0 * 3.14159265358979323846 / 60.0) * (1.0 + b * (T[i] - Tref)), 1e-14);
        assert_rel(p.R_tot, p.R + 50.0, 1e-15);
    }
    /* at the reference temperature nothing changes */
    model_params p = params_at(&d, "295.15 K");
    assert_rel(p.R, R, 1e-15);
    /* a resistor tempco moves R_ext about its own reference, not the label */
    design w = d;
    diag e = { "" };
    assert_int_equal(design_set_assignment(&w, "circuit.resistor_tempco=50 ppm/K", &e), DS_OK);
    p = params_at(&w, "+85 C");
    assert_rel(p.R_ext, 50.0 * (1.0 + 50e-6 * (85.0 - 20.0)), 1e-14);
    assert_true(p.R_ext_label == 50.0);
}

static model_result run_as_given(const design *d)
{
    run_result r;
    diag e = { "" };
    if (run_design(d, &r, &e) != DS_OK)
        fail_msg("%s", e.msg);
    return r.model;
}

static void a_cold_case_deploys_slower_than_nominal(void **state)
{
    (void)state;
    design d = load_default("cases = { cold = { environment = { temperature = \"-40 C\"; }; };\n"
                            "          hot = { environment = { temperature = \"+85 C\"; }; }; };\n");
    design c;
    diag e = { "" };
    assert_int_equal(d.ncases, 2);
    assert_string_equal(tol_case_name(&d, 0), "nominal");
    assert_string_equal(tol_case_name(&d, 1), "cold");
    model_result nom = run_as_given(&d);
    assert_int_equal(tol_case_design(&d, 1, &c, &e), DS_OK);
    assert_true(design_get(&c, S_ENV_T) == -40.0 + 273.15);
    model_result cold = run_as_given(&c);
    assert_int_equal(tol_case_design(&d, 2, &c, &e), DS_OK);
    model_result hot = run_as_given(&c);
    /* lower R, more current for the same speed, more damping: slower */
    assert_true(cold.deployed && nom.deployed && hot.deployed);
    assert_true(cold.deploy_time > nom.deploy_time);
    assert_true(hot.deploy_time < nom.deploy_time);
    assert_true(cold.latch_speed < nom.latch_speed);
}

static void case_and_tolerance_errors_name_the_case_key_file_and_line(void **state)
{
    (void)state;
    struct { const char *text, *want[4]; } bad[] = {
        { "cases = {\n cold = {\n  gearbox = {\n   efficency = \"50 %\"; }; }; };\n",
          { "t.cfg:4", "cases.cold.gearbox.efficency", "did you mean gearbox.efficiency", NULL } },
        { "cases = {\n hot = { environment = {\n temperature = \"85\"; }; }; };\n",
          { "t.cfg:3", "cases.hot.environment.temperature", "needs a unit", NULL } },
        { "cases = { cold = { gearbox = { efficiency = \"150 %\"; }; }; };\n",
          { "t.cfg:1", "cases.cold.gearbox.efficiency", "out of range", NULL } },
        { "cases = { cold = { motor = { name = \"x\"; }; }; };\n",
          { "t.cfg:1", "cases.cold.motor.name", "numeric keys only", NULL } },
        { "cases = { nominal = { spring = { stiffness = 0.1; }; }; };\n",
          { "t.cfg:1", "cases.nominal", NULL } },
        { "tolerances = {\n spring = {\n  stiffness = \"ten %\"; }; };\n",
          { "t.cfg:3", "tolerances.spring.stiffness", "not a number", NULL } },
        { "tolerances = { spring = { stifness = \"10 %\"; }; };\n",
          { "t.cfg:1", "tolerances.spring.stifness", "did you mean spring.stiffness", NULL } },
        { "tolerances = { panel = { inertia = \"5 ohm\"; }; };\n",
          { "tolerances.panel.inertia", "not an inertia", NULL } },
        { "tolerances = { environment = { temperature = 5; }; };\n",
          { "tolerances.environment.temperature", "needs a unit", NULL } },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        design d;
        diag e = { "" };
        design_init(&d);
        assert_int_equal(design_load_string(&d, bad[i].text, "t.cfg", &e), DS_ERR_INPUT);
        for (int k = 0; k < 4 && bad[i].want[k]; k++)
            if (!strstr(e.msg, bad[i].want[k]))
                fail_msg("case %zu: \"%s\" lacks \"%s\"", i, e.msg, bad[i].want[k]);
        assert_int_equal(d.ncases, 0);
        assert_int_equal(d.ntol, 0);
    }
    /* a band that leaves the key's range is an error naming the tolerance */
    design d = load_default("tolerances = { gearbox = { efficiency = \"0.5\"; }; };\n");
    diag e = { "" };
    assert_int_equal(tol_check(&d, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "tolerances.gearbox.efficiency (t.cfg:2)"));
}

static void cases_and_tolerances_export_and_load_back_identically(void **state)
{
    (void)state;
    design d = load_default("cases = { cold = { environment = { temperature = \"-40 C\"; };\n"
                            "  gearbox = { efficiency = \"50 %\"; }; panel = { hinge_friction_torque = \"3 mNm\"; }; };\n"
                            "  hot = { environment = { temperature = \"+85.3 C\"; }; }; };\n"
                            "tolerances = { spring = { stiffness = \"10 %\"; }; panel = { inertia = \"5 % normal\"; };\n"
                            "  motor = { terminal_resistance = \"8.3 %\"; }; gearbox = { backdrive_efficiency = 0.05; };\n"
                            "  deployment = { latch_angle = \"0.7 deg\"; }; environment = { temperature = \"5 K\"; }; };\n");
    diag e = { "" };
    assert_int_equal(design_set_assignment(&d, "cases.windy.spring.stiffness=0.2 N m/rad", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "tolerances.motor.torque_constant=+-2 % uniform", &e), DS_OK);
    char path[] = "/tmp/deploysim-tol-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    assert_int_equal(design_write(&d, f, &e), DS_OK);
    fclose(f);
    design b;
    design_init(&b);
    ds_status st = design_load(&b, path, &e);
    unlink(path);
    if (st != DS_OK)
        fail_msg("%s", e.msg);
    assert_int_equal(b.ncases, 3);
    assert_int_equal(b.ntol, d.ntol);
    for (size_t c = 0; c < d.ncases; c++) {
        assert_string_equal(b.cases[c].name, d.cases[c].name);
        assert_int_equal(b.cases[c].n, d.cases[c].n);
        for (size_t k = 0; k < d.cases[c].n; k++) {
            assert_int_equal(b.cases[c].o[k].key, d.cases[c].o[k].key);
            assert_memory_equal(&b.cases[c].o[k].value, &d.cases[c].o[k].value, sizeof(double));
        }
    }
    for (size_t k = 0; k < d.ntol; k++) {
        assert_int_equal(b.tol[k].key, d.tol[k].key);
        assert_int_equal(b.tol[k].relative, d.tol[k].relative);
        assert_int_equal(b.tol[k].dist, d.tol[k].dist);
        assert_memory_equal(&b.tol[k].amount, &d.tol[k].amount, sizeof(double));
    }
    assert_int_equal(d.tol[0].key, S_MOTOR_R); /* kept in key order */
}

static const char *TOLS =
    "tolerances = { spring = { stiffness = \"10 %\"; }; panel = { inertia = \"5 %\"; };\n"
    "  motor = { terminal_resistance = \"8 %\"; }; gearbox = { backdrive_efficiency = \"0.05\"; }; };\n";

static void worst_case_corners_bound_every_monte_carlo_sample(void **state)
{
    (void)state;
    design d = load_default(TOLS);
    tol_worst w;
    diag e = { "" };
    assert_int_equal(tol_worst_case(&d, 0, 0, &w, &e), DS_OK);
    assert_true(w.exhaustive);
    assert_true(w.runs > 16); /* the 16 corners, the nominal, the search inside */
    for (int g = 0; g < TOL_GOALS; g++) {
        /* the lock-up's goals need a compliant latch */
        assert_int_equal(w.w[g].found, g < TOL_MAX_LATCH_TORQUE);
        if (w.w[g].found)
            assert_string_equal(w.w[g].method, "corners"); /* monotone here: a corner is worst */
    }
    double tmax = w.w[TOL_LONGEST_TIME].run.model.deploy_time, tmin = w.w[TOL_SHORTEST_TIME].run.model.deploy_time;
    double vmax = w.w[TOL_MAX_LATCH_SPEED].run.model.latch_speed / UNITS_DEG;
    double emax = w.w[TOL_MAX_LATCH_ENERGY].run.model.latch_ke, imax = w.w[TOL_MAX_PEAK_CURRENT].run.model.peak_current;
    /* the corners: a stiffer spring, a lighter panel deploy faster */
    assert_true(w.w[TOL_SHORTEST_TIME].u[3] == 1.0 && w.w[TOL_SHORTEST_TIME].u[2] == -1.0);
    assert_true(tmax > tmin);
    mc_opts o = { 600, 0, 600, 7, 2, NULL, NULL, NULL };
    mc_record *r;
    mc_reqs q;
    assert_int_equal(mc_run(&d, &o, &r, &q, &e), DS_OK);
    const double slack = 1e-7; /* the solver's tolerance on each run */
    for (size_t i = 0; i < 600; i++) {
        assert_true(r[i].deployed);
        assert_true(r[i].deploy_time_s <= tmax * (1 + slack) && r[i].deploy_time_s >= tmin * (1 - slack));
        assert_true(r[i].latch_speed_deg_s <= vmax * (1 + slack));
        assert_true(r[i].latch_kinetic_energy_j <= emax * (1 + slack));
        assert_true(r[i].peak_current_a <= imax * (1 + slack));
    }
    free(r);
}

static int stop_at_once(size_t done, size_t total, void *user)
{
    (void)total;
    ++*(size_t *)user;
    return done >= 64;
}

static int never_stop(size_t done, size_t total, void *user)
{
    (void)done;
    (void)total;
    (void)user;
    return 0;
}

static void the_threaded_corner_search_gives_the_sequential_answer(void **state)
{
    (void)state;
    design d = load_default("cases = { hot = { environment = { temperature = \"+85 C\"; }; }; };\n"
                            "tolerances = { spring = { stiffness = \"10 %\"; preload_angle = \"2 deg\"; };\n"
                            "  panel = { inertia = \"5 %\"; }; motor = { terminal_resistance = \"8 %\"; };\n"
                            "  gearbox = { backdrive_efficiency = \"0.05\"; ratio = \"1 %\"; };\n"
                            "  environment = { temperature = \"5 K\"; }; };\n"
                            /* the goals requirements ask for take both roads too */
                            "requirements = { latch_speed_min = \"50 deg/s\"; peak_speed_max = \"80 deg/s\";\n"
                            "  motorisation_margin_min = 0.5; };\n");
    tol_worst *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    diag e = { "" };
    assert_true(a && b);
    assert_int_equal(tol_worst_case(&d, 0, 1, a, &e), DS_OK);                           /* threaded */
    assert_int_equal(tol_worst_case_ex(&d, 0, 1, never_stop, NULL, b, &e), DS_OK);       /* one thread */
    assert_true(a->runs > 2 * 128);
    assert_int_equal(b->runs, a->runs);
    assert_true(a->w[TOL_MIN_LATCH_SPEED].found && a->w[TOL_MAX_PEAK_SPEED].found && a->w[TOL_MIN_MOTOR_MARGIN].found);
    for (int g = 0; g < TOL_GOALS; g++) {
        assert_int_equal(a->w[g].found, b->w[g].found);
        assert_int_equal(a->w[g].case_index, b->w[g].case_index);
        assert_memory_equal(a->w[g].u, b->w[g].u, d.ntol * sizeof(double));
        assert_memory_equal(&a->w[g].objective, &b->w[g].objective, sizeof(double));
    }
    free(a);
    free(b);
}

static int always_stop(size_t done, size_t total, void *user)
{
    (void)done;
    (void)total;
    (void)user;
    return 1;
}

static void assert_same_worst(const tol_worst *a, const tol_worst *b, size_t ntol)
{
    assert_int_equal(b->runs, a->runs);
    assert_int_equal(b->ncases, a->ncases);
    assert_int_equal(b->nown, a->nown);
    for (int g = 0; g < TOL_GOALS; g++) {
        assert_int_equal(a->w[g].found, b->w[g].found);
        assert_int_equal(a->w[g].case_index, b->w[g].case_index);
        assert_memory_equal(a->w[g].u, b->w[g].u, ntol * sizeof(double));
        assert_memory_equal(&a->w[g].objective, &b->w[g].objective, sizeof(double));
        assert_memory_equal(&a->w[g].run.model.deploy_time, &b->w[g].run.model.deploy_time, sizeof(double));
        assert_int_equal(a->w[g].run.reqs.n, b->w[g].run.reqs.n);
        for (size_t k = 0; k < a->w[g].run.reqs.n; k++)
            assert_int_equal(a->w[g].run.reqs.r[k].pass, b->w[g].run.reqs.r[k].pass);
    }
}

/* Three cases searched each on a thread of its own give the answer of one
 * thread searching them in turn: every goal's point, value, case and the
 * run count; and a stop asked before any run is a stop, on both. */
static void cases_on_threads_give_the_one_thread_answer(void **state)
{
    (void)state;
    design d = load_default("cases = { hot = { environment = { temperature = \"+85 C\"; }; };\n"
                            "  cold = { environment = { temperature = \"-40 C\"; }; gearbox = { efficiency = \"50 %\"; }; }; };\n"
                            "tolerances = { spring = { stiffness = \"10 %\"; }; panel = { inertia = \"5 %\"; };\n"
                            "  motor = { terminal_resistance = \"8 %\"; }; gearbox = { backdrive_efficiency = \"0.05\"; }; };\n"
                            "requirements = { deploy_time_max = \"2 s\"; latch_speed_max = \"85 deg/s\"; };\n");
    tol_worst *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    diag e = { "" };
    assert_true(a && b);
    tol_threads_set(1);
    assert_int_equal(tol_threads_get(), 1);
    assert_int_equal(tol_worst_case_ex(&d, 0, d.ncases, never_stop, NULL, a, &e), DS_OK);
    tol_threads_set(3);
    assert_int_equal(tol_threads_get(), 3);
    assert_int_equal(tol_worst_case_ex(&d, 0, d.ncases, never_stop, NULL, b, &e), DS_OK);
    assert_int_equal(a->ncases, 3);
    assert_true(a->runs > 3 * 100);
    assert_same_worst(a, b, d.ntol);
    /* (and without a progress hook) */
    assert_int_equal(tol_worst_case(&d, 0, d.ncases, b, &e), DS_OK);
    assert_same_worst(a, b, d.ntol);
    /* a hook that asks to stop stops it, on one thread and on three */
    for (unsigned t = 1; t <= 3; t += 2) {
        tol_threads_set(t);
        e.msg[0] = '\0';
        assert_int_equal(tol_worst_case_ex(&d, 0, d.ncases, always_stop, NULL, b, &e), DS_ERR_INTERRUPTED);
        assert_non_null(strstr(e.msg, "stopped after"));
    }
    tol_threads_set(0);
    free(a);
    free(b);
}

/* The margin's search reuses the worst case's runs (tol_memo): the same
 * warning and the same answer as without the memo, with a harness that
 * makes the margin negative at a corner. */
static void the_margin_search_on_the_memo_gives_the_answer_without_it(void **state)
{
    (void)state;
    design d = load_default("panel = { harness_torque = \"0.04 N m\"; };\n"
                            "cases = { hot = { environment = { temperature = \"+85 C\"; }; }; };\n"
                            "tolerances = { spring = { stiffness = \"10 %\"; }; panel = { inertia = \"5 %\"; }; };\n");
    tol_worst *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    diag_warnings wa = { 0 }, wb = { 0 };
    diag e = { "" };
    assert_true(a && b);
    tol_memo *m = tol_memo_new();
    assert_non_null(m);
    assert_int_equal(tol_worst_case_memo(&d, 0, d.ncases, NULL, NULL, m, a, &e), DS_OK);
    size_t runs = a->runs, h0 = tol_memo_hits(m); /* (the search's own returns to a point) */
    assert_int_equal(tol_margin_below_zero(&d, 0, d.ncases, NULL, NULL, m, a, &wa, &e), DS_OK);
    /* the corners and the grid of the first search, at least, were judged from it */
    assert_true(tol_memo_hits(m) - h0 >= runs / 2);
    assert_int_equal(tol_margin_below_zero(&d, 0, d.ncases, NULL, NULL, NULL, b, &wb, &e), DS_OK);
    tol_memo_free(m);
    assert_same_worst(a, b, d.ntol);
    assert_int_equal(wa.n, 1);
    assert_int_equal(wb.n, 1);
    assert_string_equal(wa.msg[0], wb.msg[0]);
    assert_non_null(strstr(wa.msg[0], "falls to -"));
    free(a);
    free(b);
}

static void beyond_12_keys_the_sensitivity_search_finds_the_corners_a_full_enumeration_finds(void **state)
{
    (void)state;
    design d = load_default("tolerances = { motor = { terminal_resistance = \"8 %\"; torque_constant = \"3 %\";\n"
                            "  rotor_inertia = \"10 %\"; viscous_friction = \"20 %\"; };\n"
                            "  gearbox = { ratio = \"0.5 %\"; efficiency = \"0.05\"; };\n"
                            "  panel = { inertia = \"5 %\"; hinge_friction = \"20 %\"; };\n"
                            "  spring = { stiffness = \"10 %\"; preload_angle = \"2 deg\"; };\n"
                            "  deployment = { latch_angle = \"0.5 deg\"; };\n"
                            "  circuit = { external_resistance = \"1 %\"; }; environment = { temperature = \"10 K\"; }; };\n");
    tol_worst *w = malloc(sizeof *w);
    diag e = { "" };
    assert_non_null(w);
    assert_int_equal(d.ntol, 13);
    assert_int_equal(tol_worst_case(&d, 0, 0, w, &e), DS_OK);
    assert_false(w->exhaustive);
    assert_true(w->runs < 2000); /* fewer than a quarter of the 8192 corners */
    /* every corner, by hand */
    double best[TOL_GOALS], u[DESIGN_TOL_MAX], v[DESIGN_TOL_MAX];
    for (int g = 0; g < TOL_GOALS; g++)
        best[g] = -HUGE_VAL;
    design x = d;
    for (unsigned m = 0; m < (1u << 13); m++) {
        run_result r;
        for (unsigned j = 0; j < 13; j++)
            u[j] = (m >> j) & 1 ? 1.0 : -1.0;
        tol_values(&d, u, v);
        tol_set_values(&x, v);
        if (run_design(&x, &r, &e) != DS_OK)
            fail_msg("%s", e.msg);
        for (int g = 0; g < TOL_GOALS; g++)
            if (tol_goal_value((tol_goal)g, &r) > best[g])
                best[g] = tol_goal_value((tol_goal)g, &r);
    }
    for (int g = 0; g < TOL_GOALS; g++) {
        assert_int_equal(w->w[g].found, g < TOL_MAX_LATCH_TORQUE); /* rigid: no lock-up */
        if (!w->w[g].found)
            continue;
        assert_string_equal(w->w[g].method, "search");
        /* the worst corner, or worse inside the box (by more than noise) */
        assert_true(w->w[g].objective >= best[g] - 1e-9 * fabs(best[g]));
    }
    /* a progress hook sees the runs and can stop the search */
    size_t calls = 0;
    assert_int_equal(tol_worst_case_ex(&d, 0, 0, stop_at_once, &calls, w, &e), DS_ERR_INTERRUPTED);
    assert_int_equal(calls, 64); /* after every run, and it stops at once */
    assert_int_equal(w->runs, 64);
    assert_non_null(strstr(e.msg, "stopped after 64 of about"));
    free(w);
}

static void same_seed_gives_the_same_samples_for_any_thread_count_and_split(void **state)
{
    (void)state;
    design d = load_default(TOLS);
    diag e = { "" };
    mc_record *one, *two, *part;
    mc_reqs q;
    mc_opts o = { 300, 0, 300, 42, 1, NULL, NULL, NULL };
    assert_int_equal(mc_run(&d, &o, &one, &q, &e), DS_OK);
    o.threads = 2;
    assert_int_equal(mc_run(&d, &o, &two, &q, &e), DS_OK);
    assert_memory_equal(one, two, 300 * sizeof *one);
    o.from = 123;
    o.to = 200;
    assert_int_equal(mc_run(&d, &o, &part, &q, &e), DS_OK);
    assert_memory_equal(part, one + 123, 77 * sizeof *one);
    o.seed = 43;
    free(part);
    assert_int_equal(mc_run(&d, &o, &part, &q, &e), DS_OK);
    assert_true(memcmp(part, one + 123, 77 * sizeof *one) != 0);
    free(one);
    free(two);
    free(part);
}

static void draws_are_uniform_or_truncated_normal_within_the_band(void **state)
{
    (void)state;
    const size_t n = 200000;
    double su = 0, su2 = 0, sn = 0, sn2 = 0;
    for (size_t i = 0; i < n; i++) {
        double u = mc_draw(1, i, 3, DESIGN_DIST_UNIFORM), z = mc_draw(1, i, 3, DESIGN_DIST_NORMAL);
        assert_true(u > -1.0 && u < 1.0 && z >= -1.0 && z <= 1.0);
        su += u, su2 += u * u, sn += z, sn2 += z * z;
    }
    /* uniform on [-1, 1]: mean 0, variance 1/3; normal / 3: variance
     * (1 - 6 phi(3) / (2 Phi(3) - 1)) / 9 = 0.973336 / 9 (truncated at 3) */
    assert_abs(su / n, 0.0, 0.006);
    assert_abs(su2 / n, 1.0 / 3.0, 0.004);
    assert_abs(sn / n, 0.0, 0.002);
    assert_abs(sn2 / n, 0.97333 / 9.0, 0.0015);
    /* the streams of two keys and two samples differ */
    assert_true(mc_draw(1, 0, 0, DESIGN_DIST_UNIFORM) != mc_draw(1, 0, 1, DESIGN_DIST_UNIFORM));
    assert_true(mc_draw(1, 0, 0, DESIGN_DIST_UNIFORM) != mc_draw(1, 1, 0, DESIGN_DIST_UNIFORM));
}

static void summary_percentiles_follow_linear_interpolation(void **state)
{
    (void)state;
    mc_record r[5];
    mc_reqs q = { 1, { "deploy_time_max" } };
    mc_summary s;
    diag e = { "" };
    const double t[5] = { 5, 1, 4, 2, 3 };
    memset(r, 0, sizeof r);
    for (int i = 0; i < 5; i++) {
        r[i].index = (uint64_t)i;
        r[i].deployed = i != 4;
        r[i].deploy_time_s = i != 4 ? t[i] : NAN;
        r[i].latch_speed_deg_s = r[i].latch_kinetic_energy_j = NAN;
        r[i].peak_current_a = t[i];
        r[i].pass = i < 2;
        r[i].fails = i < 2 ? 0 : 1;
    }
    assert_int_equal(mc_summarize(r, 5, 9, &q, &s, &e), DS_OK);
    /* deploy times 1, 2, 4, 5 (one did not latch): h = 3 p */
    assert_int_equal(s.deploy_time_s.n, 4);
    assert_true(s.deploy_time_s.min == 1 && s.deploy_time_s.max == 5);
    assert_rel(s.deploy_time_s.median, 3.0, 1e-15);
    assert_rel(s.deploy_time_s.p01, 1.0 + 0.03, 1e-14);
    assert_rel(s.deploy_time_s.p99, 4.0 + 0.97, 1e-14);
    assert_rel(s.deploy_time_s.mean, 3.0, 1e-15);
    assert_rel(s.peak_current_a.median, 3.0, 1e-15);
    assert_rel(s.deployed_fraction, 0.8, 1e-15);
    assert_rel(s.yield, 0.4, 1e-15);
    assert_int_equal(s.most_failed, 0);
    assert_true(isnan(s.latch_speed_deg_s.mean));
}

static void the_sheet_shows_r_and_k_at_the_temperature_and_the_tolerance_table(void **state)
{
    (void)state;
    design d = load_default("environment = { temperature = \"-40 C\"; };\n"
                            "motor = { magnet_tempco = \"-0.1 %/K\"; };\n"
                            "cases = { hot = { environment = { temperature = \"+85 C\"; }; }; };\n");
    static sheet s;
    diag e = { "" };
    char label[128], value[64], unit[32];
    assert_int_equal(sheet_init(&s, &d, "t.cfg", &e), DS_OK);
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    sheet_row r = { ROW_DERIVED, DER_R_T, NULL };
    sheet_row_text(&s, &r, label, sizeof label, value, sizeof value, unit, sizeof unit);
    assert_rel(strtod(value, NULL), 4.09 * (1 + 0.00393 * (-40.0 - 22.0)), 1e-5);
    r.id = DER_K_T;
    sheet_row_text(&s, &r, label, sizeof label, value, sizeof value, unit, sizeof unit);
    assert_rel(strtod(value, NULL), 16.0 * (1 - 0.001 * (-40.0 - 22.0)), 1e-5);
    assert_string_equal(unit, "mNm/A");
    /* a temperature nudges by 1 K */
    double t0 = design_get(&s.d, S_ENV_T);
    assert_int_equal(sheet_nudge(&s, S_ENV_T, 10, &e), DS_OK);
    assert_rel(design_get(&s.d, S_ENV_T), t0 + 10.0, 1e-15);
    assert_int_equal(sheet_nudge(&s, S_ENV_T, -10, &e), DS_OK);
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    /* the cases overlay: nominal and hot at the present R_ext */
    s.family_cases = 1;
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    assert_int_equal(s.ncases, 2);
    assert_string_equal(s.case_label[1], "hot");
    assert_true(s.cases[1].run.model.deploy_time < s.cases[0].run.model.deploy_time);
    /* W without tolerances says so; with them the table fills */
    assert_int_equal(sheet_tol_run(&s.tol, &s.d, NULL, NULL, NULL, &e), DS_ERR_INPUT);
    assert_int_equal(design_set_assignment(&s.d, "tolerances.spring.stiffness=10 %", &e), DS_OK);
    assert_int_equal(sheet_tol_run(&s.tol, &s.d, NULL, NULL, NULL, &e), DS_OK);
    sheet_tol_adopt(&s, &s.tol, s.gen); /* the table of the present design */
    r = (sheet_row){ ROW_TOLERANCE, SHEET_TOL_ROW_LONGEST, NULL };
    sheet_row_text(&s, &r, label, sizeof label, value, sizeof value, unit, sizeof unit);
    assert_string_equal(label, "longest deployment (nominal)"); /* -40 C is the nominal here */
    assert_rel(strtod(value, NULL), s.tol.worst.w[TOL_LONGEST_TIME].run.model.deploy_time, 1e-4);
    sheet_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(winding_resistance_at_minus_40_and_plus_85_matches_the_formula),
        cmocka_unit_test(a_cold_case_deploys_slower_than_nominal),
        cmocka_unit_test(case_and_tolerance_errors_name_the_case_key_file_and_line),
        cmocka_unit_test(cases_and_tolerances_export_and_load_back_identically),
        cmocka_unit_test(worst_case_corners_bound_every_monte_carlo_sample),
        cmocka_unit_test(the_threaded_corner_search_gives_the_sequential_answer),
        cmocka_unit_test(cases_on_threads_give_the_one_thread_answer),
        cmocka_unit_test(the_margin_search_on_the_memo_gives_the_answer_without_it),
        cmocka_unit_test(beyond_12_keys_the_sensitivity_search_finds_the_corners_a_full_enumeration_finds),
        cmocka_unit_test(same_seed_gives_the_same_samples_for_any_thread_count_and_split),
        cmocka_unit_test(draws_are_uniform_or_truncated_normal_within_the_band),
        cmocka_unit_test(summary_percentiles_follow_linear_interpolation),
        cmocka_unit_test(the_sheet_shows_r_and_k_at_the_temperature_and_the_tolerance_table),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
