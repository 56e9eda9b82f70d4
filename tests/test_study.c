/* SPDX-License-Identifier: MIT */
/* test_study: the study layer against independent truth: the range grammar
 * value by value; requirement margins by hand; solves, design-window edges
 * and sweeps of the linear model (no Coulomb friction, lossless gear,
 * reduced model) against its closed-form solution written here (complex
 * eigenvalues of J s^2 + c s + k, long double), sharing nothing with the
 * solver. */
#include "testutil.h"

#include <complex.h>
#include <string.h>

#include "study.h"
#include "design_read.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* ---- the linear design and its closed form ------------------------------ */

static const char *LINEAR_CFG =
    "motor = { terminal_resistance = 4.09; back_emf_constant = \"1.68 mV/rpm\";\n"
    "          torque_constant = \"16 mNm/A\"; rotor_inertia = \"3.8 gcm^2\";\n"
    "          viscous_friction = 3.77e-7; inductance = 0.0; };\n"
    "gearbox = { ratio = 159.0; efficiency = 1.0; };\n"
    "panel = { inertia = 0.18; hinge_friction = 0.001; };\n"
    "spring = { stiffness = 0.15; preload_angle = \"180 deg\"; };\n"
    "deployment = { start_angle = \"0 deg\"; latch_angle = \"90 deg\"; };\n"
    "circuit = { external_resistance = 50.0; };\n"
    "simulation = { rtol = 1e-10; atol = 1e-12; };\n";

static design load_linear(const char *extra)
{
    design d;
    diag e = { "" };
    char text[4096];
    snprintf(text, sizeof text, "%s%s", LINEAR_CFG, extra ? extra : "");
    design_init(&d);
    if (design_load_string(&d, text, "linear.cfg", &e) != DS_OK || design_validate(&d, &e) != DS_OK)
        fail_msg("%s", e.msg);
    return d;
}

typedef long double ld;
typedef long double complex ldc;

/* theta(t) and omega(t) of J th'' + c th' + k (th - th_pre) = 0 from rest at
 * 0: th = th_pre (1 - (l2 e^{l1 t} - l1 e^{l2 t}) / (l2 - l1)). */
typedef struct closed {
    ldc l1, l2;
    ld th_pre;
} closed;

static closed closed_at(double r_ext)
{
    const ld n = 159, ke = 1.68e-3L * 60 / (2 * PI), kt = 16e-3L, R = 4.09L;
    const ld J = 0.18L + n * n * 3.8e-7L, c = 0.001L + n * n * 3.77e-7L + n * n * kt * ke / (R + r_ext);
    const ld k = 0.15L;
    ldc disc = csqrtl((ldc)(c * c - 4 * J * k));
    closed z = { (-c + disc) / (2 * J), (-c - disc) / (2 * J), 180 * (ld)DEG };
    return z;
}

static ld closed_theta(const closed *z, ld t)
{
    return z->th_pre * (1 - creall((z->l2 * cexpl(z->l1 * t) - z->l1 * cexpl(z->l2 * t)) / (z->l2 - z->l1)));
}

static ld closed_omega(const closed *z, ld t)
{
    return z->th_pre * -creall(z->l1 * z->l2 * (cexpl(z->l1 * t) - cexpl(z->l2 * t)) / (z->l2 - z->l1));
}

/* The first time theta reaches 90 deg (theta rises monotonically until
 * then: omega > 0 from the start). */
static ld closed_deploy_time(double r_ext)
{
    closed z = closed_at(r_ext);
    ld lo = 0, hi = 0.01L, target = 90 * (ld)DEG;
    while (closed_theta(&z, hi) < target)
        lo = hi, hi *= 1.5L;
    for (int i = 0; i < 200; i++) {
        ld m = 0.5L * (lo + hi);
        if (closed_theta(&z, m) < target) lo = m; else hi = m;
    }
    return 0.5L * (lo + hi);
}

static ld closed_latch_speed(double r_ext)
{
    closed z = closed_at(r_ext);
    return closed_omega(&z, closed_deploy_time(r_ext));
}

/* ---- ranges --------------------------------------------------------------- */

static study_range parse_ok(const char *text, units_dim dim)
{
    study_range r;
    char err[512];
    if (study_range_parse(text, dim, &r, err, sizeof err) != 0)
        fail_msg("\"%s\": %s", text, err);
    return r;
}

static void parse_bad(const char *text, units_dim dim, const char *want)
{
    study_range r;
    char err[512] = "";
    if (study_range_parse(text, dim, &r, err, sizeof err) == 0) {
        study_range_free(&r);
        fail_msg("\"%s\" was accepted", text);
    }
    if (want && !strstr(err, want))
        fail_msg("\"%s\": message \"%s\" lacks \"%s\"", text, err, want);
}

static void step_range_includes_its_end_within_rounding(void **state)
{
    (void)state;
    study_range r = parse_ok("0:100:0.5", DIM_RESISTANCE);
    assert_int_equal(r.n, 201);
    assert_true(study_range_value(&r, 0) == 0.0);
    assert_true(study_range_value(&r, 1) == 0.5);
    assert_true(study_range_value(&r, 200) == 100.0);
    /* 1 / 0.1 is 9.999999999999998 in binary: the end is still included */
    r = parse_ok("0:1:0.1", DIM_NONE);
    assert_int_equal(r.n, 11);
    assert_true(study_range_value(&r, 10) == 1.0);
    assert_true(study_range_value(&r, 3) == 0.3); /* the decimal, not 3 * 0.1 */
    /* a step that does not divide the span stops before the end */
    r = parse_ok("0:1:0.3", DIM_NONE);
    assert_int_equal(r.n, 4);
    assert_rel(study_range_value(&r, 3), 0.9, 1e-15);
    /* downwards */
    r = parse_ok("10:0:-2.5", DIM_RESISTANCE);
    assert_int_equal(r.n, 5);
    assert_true(study_range_value(&r, 4) == 0.0);
}

/* V is what units_parse reads from the decimal TEXT in DIM. */
static void value_is(const study_range *r, size_t k, const char *text, units_dim dim)
{
    double want, got = study_range_value(r, k);
    char err[256];
    if (units_parse(text, dim, &want, err, sizeof err) != 0)
        fail_msg("\"%s\": %s", text, err);
    if (got != want)
        fail_msg("value %zu is %.17g, not %.17g (\"%s\")", k, got, want, text);
}

static void step_range_gives_the_decimals_written(void **state)
{
    (void)state;
    char t[64];
    /* every value of --rext 0:100:0.01 is the double nearest its decimal */
    study_range r = parse_ok("0:100:0.01", DIM_RESISTANCE);
    assert_int_equal(r.n, 10001);
    for (size_t k = 0; k < r.n; k++) {
        snprintf(t, sizeof t, "%zu.%02zu", k / 100, k % 100);
        value_is(&r, k, t, DIM_RESISTANCE);
    }
    r = parse_ok("0.05:0.1:0.01", DIM_INERTIA);
    assert_int_equal(r.n, 6);
    assert_true(study_range_value(&r, 1) == 0.06);
    assert_true(study_range_value(&r, 5) == 0.1);
    /* in the unit written, then as units_parse converts it */
    r = parse_ok("10ohm:20ohm:0.1ohm", DIM_RESISTANCE);
    assert_int_equal(r.n, 101);
    assert_true(study_range_value(&r, 3) == 10.3 && study_range_value(&r, 7) == 10.7);
    r = parse_ok("50:100:10 g*m^2", DIM_INERTIA);
    value_is(&r, 1, "60 g*m^2", DIM_INERTIA);
    assert_true(study_range_value(&r, 1) == 0.06);
    r = parse_ok("10:11:0.1 deg", DIM_ANGLE);
    assert_int_equal(r.n, 11);
    for (size_t k = 0; k < r.n; k++) {
        snprintf(t, sizeof t, "%zu.%zu deg", 10 + k / 10, k % 10);
        value_is(&r, k, t, DIM_ANGLE);
    }
    r = parse_ok("20:21:0.1 C", DIM_TEMPERATURE);
    assert_int_equal(r.n, 11);
    value_is(&r, 3, "20.3 C", DIM_TEMPERATURE);
    r = parse_ok("1e-3:2e-3:1e-4", DIM_TIME);
    assert_int_equal(r.n, 11);
    assert_true(study_range_value(&r, 3) == 1.3e-3);
    r = parse_ok("-0.3:0.3:0.1", DIM_NONE);
    assert_int_equal(r.n, 7);
    assert_true(study_range_value(&r, 1) == -0.2 && study_range_value(&r, 3) == 0.0);
    /* from and step in two units: from + k step, as before */
    r = parse_ok("0.5 kohm:1000 ohm:100 ohm", DIM_RESISTANCE);
    assert_int_equal(r.n, 6);
    assert_rel(study_range_value(&r, 2), 700.0, 1e-15);
}

static void log_range_spaces_evenly_in_log_with_exact_ends(void **state)
{
    (void)state;
    study_range r = parse_ok("1:1000*40", DIM_RESISTANCE);
    assert_int_equal(r.n, 40);
    assert_true(study_range_value(&r, 0) == 1.0);
    assert_true(study_range_value(&r, 39) == 1000.0);
    double ratio = pow(1000.0, 1.0 / 39.0);
    for (size_t k = 1; k < 40; k++)
        assert_rel(study_range_value(&r, k) / study_range_value(&r, k - 1), ratio, 1e-12);
    r = parse_ok("1 ohm:1 kohm*4", DIM_RESISTANCE);
    assert_rel(study_range_value(&r, 1), 10.0, 1e-14);
    assert_true(study_range_value(&r, 3) == 1000.0);
}

static void a_unit_after_the_range_applies_to_every_bare_number(void **state)
{
    (void)state;
    study_range r = parse_ok("0.05:0.3:0.01N*m/rad", DIM_STIFFNESS);
    assert_int_equal(r.n, 26);
    assert_rel(study_range_value(&r, 25), 0.3, 1e-15);
    r = parse_ok("0.05,0.1,0.15 N m/rad", DIM_STIFFNESS);
    assert_int_equal(r.n, 3);
    assert_true(r.list[1] == 0.1);
    study_range_free(&r);
    r = parse_ok("0,10,20 kohm", DIM_RESISTANCE);
    assert_true(r.list[2] == 20000.0);
    study_range_free(&r);
    r = parse_ok("10:80:10 deg", DIM_ANGLE);
    assert_int_equal(r.n, 8);
    assert_rel(study_range_value(&r, 7), 80 * DEG, 1e-15);
    /* a number with its own unit keeps it */
    r = parse_ok("100 mA,0.2", DIM_CURRENT);
    assert_true(r.list[0] == 0.1 && r.list[1] == 0.2);
    study_range_free(&r);
}

static void bad_ranges_are_refused_with_a_reason(void **state)
{
    (void)state;
    parse_bad("0:10", DIM_RESISTANCE, "from:to:step");
    parse_bad("0:10:0", DIM_RESISTANCE, "step");
    parse_bad("10:0:1", DIM_RESISTANCE, "step");
    parse_bad("0:10:1:2", DIM_RESISTANCE, NULL);
    parse_bad("0:1000*40", DIM_RESISTANCE, "above 0");
    parse_bad("1:1000*", DIM_RESISTANCE, "from:to*count");
    parse_bad("1,,2", DIM_RESISTANCE, "empty");
    parse_bad("4,09 ohm", DIM_RESISTANCE, "decimal");
    parse_bad("0,10:20", DIM_RESISTANCE, "not both");
    parse_bad("abc", DIM_RESISTANCE, "not a number");
    parse_bad("0:90:10", DIM_ANGLE, NULL);           /* angles need a unit */
    parse_bad("0:10:1 H", DIM_RESISTANCE, NULL);     /* wrong dimension */
    parse_bad("0:1e9:0.001", DIM_RESISTANCE, "at most");
    parse_bad("", DIM_RESISTANCE, "empty");
}

static void ranges_are_checked_against_the_key(void **state)
{
    (void)state;
    char err[512];
    study_range r = parse_ok("0.5:1.5:0.5", DIM_NONE);
    assert_int_equal(study_range_check(&r, S_GEAR_ETA, err, sizeof err), -1);
    assert_non_null(strstr(err, "gearbox.efficiency"));
    r = parse_ok("0.5:1:0.25", DIM_NONE);
    assert_int_equal(study_range_check(&r, S_GEAR_ETA, err, sizeof err), 0);
}

/* ---- requirements ---------------------------------------------------------- */

static void requirement_margins_are_signed_in_the_limits_unit(void **state)
{
    (void)state;
    design d = load_linear("requirements = { deploy_time_max = \"20 s\"; deploy_time_min = \"15 s\";\n"
                           "  latch_speed_max = \"10 deg/s\"; peak_current_max = \"0.2 A\"; };\n");
    model_result r;
    memset(&r, 0, sizeof r);
    r.deployed = 1;
    r.outcome = OUTCOME_LATCHED;
    r.deploy_time = 12.3;
    r.latch_speed = 12 * DEG;
    r.peak_current = 0.1;
    run_reqs q;
    run_requirements_eval(&d, &r, NULL, &q);
    assert_int_equal(q.n, 4);
    assert_int_equal(run_requirements_count(&d), 4);
    /* table order: deploy_time_min, deploy_time_max, latch_speed_max, peak_current_max */
    assert_string_equal(q.r[0].name, "deploy_time_min");
    assert_rel(q.r[0].margin, 12.3 - 15, 1e-15);
    assert_false(q.r[0].pass);
    assert_string_equal(q.r[1].name, "deploy_time_max");
    assert_rel(q.r[1].margin, 7.7, 1e-14);
    assert_rel(q.r[1].margin_rel, 0.385, 1e-14);
    assert_true(q.r[1].pass);
    assert_rel(q.r[2].margin, -2 * DEG, 1e-14);
    assert_false(q.r[2].pass);
    assert_rel(q.r[3].margin_rel, 0.5, 1e-15);
    assert_true(q.r[3].pass);
    assert_false(q.all_pass);
    assert_rel(q.min_margin, -0.2, 1e-14); /* the latch speed's -2/10 */
}

static void a_panel_that_does_not_latch_fails_time_and_speed_requirements(void **state)
{
    (void)state;
    design d = load_linear("requirements = { deploy_time_max = \"20 s\"; peak_speed_max = \"100 deg/s\";\n"
                           "  peak_current_max = \"0.2 A\"; };\n");
    model_result r;
    memset(&r, 0, sizeof r);
    r.outcome = OUTCOME_RESTS;
    r.deploy_time = r.latch_speed = NAN;
    r.peak_speed = 5 * DEG;
    r.peak_current = 0.1;
    run_reqs q;
    run_requirements_eval(&d, &r, NULL, &q);
    assert_int_equal(q.n, 3);
    assert_false(q.r[0].pass);
    assert_true(isnan(q.r[0].margin));
    assert_string_equal(q.r[1].name, "peak_current_max");
    assert_true(q.r[1].pass);  /* the current is judged all the same */
    assert_string_equal(q.r[2].name, "peak_speed_max");
    assert_false(q.r[2].pass); /* peak speed: a speed requirement */
    assert_rel(q.min_margin, -1.0, 0);
}

/* ---- solve, window, sweep on the linear model ------------------------------ */

static void solved_rext_meets_the_closed_form_target(void **state)
{
    (void)state;
    design d = load_linear(NULL);
    study_search s;
    study_search_default(&d, S_CIRCUIT_REXT, &s);
    study_target t;
    char err[256];
    assert_int_equal(study_target_parse("deploy_time=6s", &t, err, sizeof err), 0);
    study_solution sol;
    diag e = { "" };
    assert_int_equal(study_solve(&d, &t, &s, &sol, &e), DS_OK);
    assert_int_equal(sol.nroots, 1);
    assert_rel((double)closed_deploy_time(sol.x[0]), 6.0, 1e-6);
    assert_true(fabs(sol.residual[0]) <= 1e-6 * 6.0);
    /* the rerun at the value gives the same run */
    run_result r;
    assert_int_equal(study_run_at(&d, S_CIRCUIT_REXT, sol.x[0], &r, &e), DS_OK);
    assert_rel(r.model.deploy_time, 6.0, 1e-6);
    /* a latch speed target, in its unit */
    assert_int_equal(study_target_parse("latch_speed=20 deg/s", &t, err, sizeof err), 0);
    assert_int_equal(study_solve(&d, &t, &s, &sol, &e), DS_OK);
    assert_int_equal(sol.nroots, 1);
    assert_rel((double)closed_latch_speed(sol.x[0]), 20 * DEG, 1e-6);
}

static void an_unreachable_target_names_the_reachable_range(void **state)
{
    (void)state;
    design d = load_linear(NULL);
    study_search s;
    study_search_default(&d, S_CIRCUIT_REXT, &s);
    study_target t = { RUN_Q_DEPLOY_TIME, 100.0 };
    study_solution sol;
    diag e = { "" };
    char msg[1024];
    assert_int_equal(study_solve(&d, &t, &s, &sol, &e), DS_OK);
    assert_int_equal(sol.nroots, 0);
    /* slowest at R_ext = 0, fastest at the top of the range */
    assert_rel(sol.q_max, (double)closed_deploy_time(0.0), 1e-7);
    assert_true(sol.x_at_max == 0.0 && sol.x_at_min == 1e4);
    study_solution_explain(&sol, &t, &s, msg, sizeof msg);
    assert_non_null(strstr(msg, "not reachable"));
    assert_non_null(strstr(msg, "at 0 ohm"));
    assert_non_null(strstr(msg, "at 10000 ohm"));
}

static void solving_for_another_key_uses_its_range(void **state)
{
    (void)state;
    design d = load_linear(NULL);
    study_search s;
    study_search_default(&d, S_SPRING_K, &s);
    assert_rel(s.from, 0.15e-3, 1e-12);
    assert_rel(s.to, 150, 1e-12);
    study_target t = { RUN_Q_DEPLOY_TIME, 3.0 };
    study_solution sol;
    diag e = { "" };
    assert_int_equal(study_solve(&d, &t, &s, &sol, &e), DS_OK);
    assert_int_equal(sol.nroots, 1);
    run_result r;
    assert_int_equal(study_run_at(&d, S_SPRING_K, sol.x[0], &r, &e), DS_OK);
    assert_rel(r.model.deploy_time, 3.0, 1e-6);
}

static void design_window_edges_are_where_a_margin_crosses_zero(void **state)
{
    (void)state;
    design d = load_linear("requirements = { deploy_time_max = \"6 s\"; latch_speed_max = \"15 deg/s\"; };\n");
    study_search s;
    study_search_default(&d, S_CIRCUIT_REXT, &s);
    study_window w;
    diag e = { "" };
    assert_int_equal(study_design_window(&d, &s, &w, &e), DS_OK);
    assert_int_equal(w.nwindows, 1);
    /* lower edge: the deployment takes 6 s; upper: the latch speed is 15 deg/s */
    assert_rel((double)closed_deploy_time(w.from[0]), 6.0, 1e-6);
    assert_rel((double)closed_latch_speed(w.to[0]), 15 * DEG, 1e-6);
    assert_true(w.recommended > w.from[0] && w.recommended < w.to[0]);
    /* the recommended value balances the two relative margins */
    double m1 = (6.0 - (double)closed_deploy_time(w.recommended)) / 6.0;
    double m2 = (15 * DEG - (double)closed_latch_speed(w.recommended)) / (15 * DEG);
    assert_rel(m1, m2, 1e-4);
    assert_rel(w.min_margin_rel, m1, 1e-5);
}

static void an_empty_design_window_says_what_excludes_what(void **state)
{
    (void)state;
    design d = load_linear("requirements = { deploy_time_max = \"4 s\"; latch_speed_max = \"10 deg/s\"; };\n");
    study_search s;
    study_search_default(&d, S_CIRCUIT_REXT, &s);
    study_window w;
    diag e = { "" };
    char msg[2048];
    assert_int_equal(study_design_window(&d, &s, &w, &e), DS_OK);
    assert_int_equal(w.nwindows, 0);
    assert_true(isnan(w.recommended));
    assert_int_equal(w.nreq, 2);
    assert_int_equal(w.excl[0].nfail, 1);
    assert_true(w.excl[0].fail_from[0] == 0.0);
    assert_rel((double)closed_deploy_time(w.excl[0].fail_to[0]), 4.0, 1e-6);
    assert_rel((double)closed_latch_speed(w.excl[1].fail_from[0]), 10 * DEG, 1e-6);
    study_window_explain(&w, &s, msg, sizeof msg);
    assert_non_null(strstr(msg, "deploy_time_max fails on 0 ohm .."));
    assert_non_null(strstr(msg, "latch_speed_max fails on"));
    /* no requirement at all is an input error */
    design none = load_linear(NULL);
    assert_int_equal(study_design_window(&none, &s, &w, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "requirement"));
}

typedef struct collect {
    size_t n;
    double last_t, last_x;
    int monotone;
    double max_err;
} collect;

static int collect_point(const study_point *pt, void *user)
{
    collect *c = user;
    assert_int_equal(pt->status, DS_OK);
    assert_int_equal(pt->index, c->n);
    double t = pt->run->model.deploy_time;
    if (c->n > 0 && !(t < c->last_t && pt->values[0] > c->last_x))
        c->monotone = 0;
    double err = fabs(t / (double)closed_deploy_time(pt->r_ext) - 1.0);
    if (err > c->max_err)
        c->max_err = err;
    c->last_t = t;
    c->last_x = pt->values[0];
    c->n++;
    return 0;
}

static void rext_sweep_is_monotone_without_coulomb_friction(void **state)
{
    (void)state;
    design d = load_linear(NULL);
    study_range r = parse_ok("0:2000:25", DIM_RESISTANCE);
    study_axis ax = { S_CIRCUIT_REXT, &r };
    collect c = { 0, 0, 0, 1, 0 };
    diag e = { "" };
    assert_int_equal(study_sweep(&d, &ax, 1, NULL, collect_point, &c, &e), DS_OK);
    assert_int_equal(c.n, 81);
    assert_true(c.monotone);
    assert_true(c.max_err < 1e-7);
}

static int count_grid(const study_point *pt, void *user)
{
    size_t *n = user;
    /* the last axis runs fastest */
    static const double k_of[] = { 0.1, 0.1, 0.2, 0.2 }, r_of[] = { 0, 50, 0, 50 };
    assert_true(pt->values[0] == k_of[*n] && pt->values[1] == r_of[*n]);
    (*n)++;
    return 0;
}

/* A point carries its judged run as one record: none before the run, then
 * the run, judged: its margins the point's design's, its warning codes
 * its model result's. */
static int no_run_before(const study_point *pt, void *user)
{
    (void)user;
    assert_null(pt->run);
    return 0;
}

static int one_record_after(const study_point *pt, void *user)
{
    size_t *n = user;
    assert_int_equal(pt->status, DS_OK);
    assert_non_null(pt->run);
    margin_report m;
    margin_from_design(pt->design, &m);
    assert_true(pt->run->margins.ecss.min == m.ecss.min && pt->run->margins.nasa.min == m.nasa.min);
    assert_true(pt->run->model.r_ext == pt->r_ext);
    assert_int_equal(pt->run->warned, run_warning_codes(&pt->run->model));
    (*n)++;
    return 0;
}

static void a_sweep_point_carries_its_judged_run_as_one_record(void **state)
{
    (void)state;
    design d = load_linear(NULL);
    study_range r = parse_ok("0:100:50", DIM_RESISTANCE);
    study_axis ax = { S_CIRCUIT_REXT, &r };
    study_sweep_opts o;
    memset(&o, 0, sizeof o);
    o.before = no_run_before;
    size_t n = 0;
    diag e = { "" };
    assert_int_equal(study_sweep(&d, &ax, 1, &o, one_record_after, &n, &e), DS_OK);
    assert_int_equal(n, 3);
}

static void two_axes_make_a_grid_with_the_last_fastest(void **state)
{
    (void)state;
    design d = load_linear(NULL);
    study_range k = parse_ok("0.1,0.2", DIM_STIFFNESS), r = parse_ok("0,50", DIM_RESISTANCE);
    study_axis ax[2] = { { S_SPRING_K, &k }, { S_CIRCUIT_REXT, &r } };
    size_t n = 0;
    diag e = { "" };
    assert_int_equal(study_sweep(&d, ax, 2, NULL, count_grid, &n, &e), DS_OK);
    assert_int_equal(n, 4);
    study_range_free(&k);
    study_range_free(&r);
}

static void target_parsing_takes_units_and_names_the_quantities(void **state)
{
    (void)state;
    study_target t;
    char err[256];
    assert_int_equal(study_target_parse("latch_energy=2mJ", &t, err, sizeof err), 0);
    assert_true(t.q == RUN_Q_LATCH_ENERGY && fabs(t.value - 2e-3) < 1e-18);
    assert_int_equal(study_target_parse("peak_current=0.1A", &t, err, sizeof err), 0);
    assert_int_equal(study_target_parse("deploy_time=8", &t, err, sizeof err), 0);
    assert_true(t.value == 8.0);
    assert_int_equal(study_target_parse("deploy_tim=8s", &t, err, sizeof err), -1);
    assert_non_null(strstr(err, "deploy_time"));
    assert_int_equal(study_target_parse("deploy_time=8 A", &t, err, sizeof err), -1);
    assert_int_equal(study_target_parse("8s", &t, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(step_range_includes_its_end_within_rounding),
        cmocka_unit_test(step_range_gives_the_decimals_written),
        cmocka_unit_test(log_range_spaces_evenly_in_log_with_exact_ends),
        cmocka_unit_test(a_unit_after_the_range_applies_to_every_bare_number),
        cmocka_unit_test(bad_ranges_are_refused_with_a_reason),
        cmocka_unit_test(ranges_are_checked_against_the_key),
        cmocka_unit_test(requirement_margins_are_signed_in_the_limits_unit),
        cmocka_unit_test(a_panel_that_does_not_latch_fails_time_and_speed_requirements),
        cmocka_unit_test(solved_rext_meets_the_closed_form_target),
        cmocka_unit_test(an_unreachable_target_names_the_reachable_range),
        cmocka_unit_test(solving_for_another_key_uses_its_range),
        cmocka_unit_test(design_window_edges_are_where_a_margin_crosses_zero),
        cmocka_unit_test(an_empty_design_window_says_what_excludes_what),
        cmocka_unit_test(rext_sweep_is_monotone_without_coulomb_friction),
        cmocka_unit_test(two_axes_make_a_grid_with_the_last_fastest),
        cmocka_unit_test(a_sweep_point_carries_its_judged_run_as_one_record),
        cmocka_unit_test(target_parsing_takes_units_and_names_the_quantities),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
