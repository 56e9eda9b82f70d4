/* SPDX-License-Identifier: MIT */
/* test_sheet_study: the screen's design answers without a screen: the
 * requirements rows judge the current run, the solve key sets R_ext to a
 * value that meets the target as one undo step (or changes nothing and says
 * why), and the sweep view's data follow the design. */
#include "testutil.h"

#include <stdlib.h>
#include <math.h>
#include <string.h>

#include "plot.h"
#include "sheet.h"
#include "sheet_row.h"
#include "ui_keys.h"
#include "ui_sweep.h"
#include "units.h"
#include "design_read.h"

static const char *DESIGN =
    "motor = { terminal_resistance = \"4.09 ohm\"; inductance = \"180 uH\";\n"
    "  back_emf_constant = \"16 mNm/A\"; torque_constant = \"16 mNm/A\";\n"
    "  rotor_inertia = \"3.8 gcm^2\"; viscous_friction = 3.77e-7; };\n"
    "gearbox = { ratio = 159; efficiency = \"80 %\"; };\n"
    "panel = { inertia = \"0.18 kg m^2\"; hinge_friction = 0.001; };\n"
    "spring = { stiffness = \"0.15 N m/rad\"; preload_angle = \"180 deg\"; };\n"
    "circuit = { external_resistance = \"50 ohm\"; };\n"
    "requirements = { deploy_time_max = \"6 s\"; latch_speed_max = \"15 deg/s\"; };\n";

static sheet *make(void)
{
    static sheet s;
    design d;
    diag e = { "" };
    design_init(&d);
    if (design_load_string(&d, DESIGN, "test.cfg", &e) != DS_OK)
        fail_msg("%s", e.msg);
    assert_int_equal(sheet_init(&s, &d, "test.cfg", &e), DS_OK);
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    return &s;
}

static const sheet_row *req_row(const sheet *s, settings_id id)
{
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == ROW_REQUIREMENT && s->rows[r].id == (int)id)
            return &s->rows[r];
    fail_msg("no requirement row for %s", settings_table[id].name);
    return NULL;
}

static void requirement_rows_show_the_margin_of_the_current_run(void **state)
{
    (void)state;
    sheet *s = make();
    const run_req *t = sheet_requirement(s, req_row(s, S_REQ_TIME_MAX));
    const run_req *v = sheet_requirement(s, req_row(s, S_REQ_LATCH_SPEED));
    assert_non_null(t);
    assert_non_null(v);
    const model_result *r = &s->cases[0].run.model;
    assert_rel(t->margin, 6.0 - r->deploy_time, 1e-15);
    assert_true(t->pass);
    assert_rel(v->margin, 15 * UNITS_DEG - r->latch_speed, 1e-12);
    assert_false(v->pass); /* 50 ohm is fast */
    /* a requirement not set has a row but no judgement */
    assert_null(sheet_requirement(s, req_row(s, S_REQ_PEAK_CURRENT)));
    char label[64], value[64], unit[32];
    sheet_row_text(s, req_row(s, S_REQ_LATCH_SPEED), label, sizeof label, value, sizeof value, unit, sizeof unit);
    assert_string_equal(label, "latch_speed_max");
    assert_string_equal(unit, "deg/s");
    assert_rel(strtod(value, NULL), v->margin / UNITS_DEG, 1e-3);
    assert_true(value[0] == '-');
    sheet_free(s);
}

static void a_requirement_is_cleared_by_an_empty_entry(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_edit(s, S_REQ_LATCH_SPEED, "-", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_null(sheet_requirement(s, req_row(s, S_REQ_LATCH_SPEED)));
    assert_int_equal(s->reqs.n, 1);
    assert_int_equal(sheet_edit(s, S_REQ_LATCH_SPEED, "", &e), DS_OK); /* already clear: no step */
    assert_true(sheet_undo(s));
    assert_rel(design_get(&s->d, S_REQ_LATCH_SPEED), 15 * UNITS_DEG, 1e-15);
    /* a required key is not cleared */
    assert_int_equal(sheet_edit(s, S_SPRING_K, "", &e), DS_ERR_INPUT);
    sheet_free(s);
}

static void the_solve_key_sets_rext_as_one_undo_step(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char msg[256];
    assert_int_equal(sheet_solve(s, "deploy_time=5s", msg, sizeof msg, &e), DS_OK);
    assert_non_null(strstr(msg, "deploy_time = 5 s"));
    double x = design_get(&s->d, S_CIRCUIT_REXT);
    assert_true(x > 0 && x < 50);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    /* auto runs the full model on rodas4, and the search used it too */
    assert_int_equal(s->cases[0].run.model.used, MODEL_FULL);
    assert_null(strstr(msg, "reduced"));
    assert_rel(s->cases[0].run.model.deploy_time, 5.0, 1e-6);
    assert_true(sheet_undo(s));
    assert_true(design_get(&s->d, S_CIRCUIT_REXT) == 50.0);
    assert_false(sheet_undo(s));
    sheet_free(s);
}

static void a_full_model_design_on_dp45_is_solved_on_the_reduced_model(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char msg[256];
    assert_int_equal(sheet_edit(s, S_SIM_MODEL, "full", &e), DS_OK);
    /* DP45 forced: the full model is too slow for a 200-run search */
    assert_int_equal(sheet_edit(s, S_SIM_SOLVER, "dp45", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(s->used, MODEL_FULL);
    assert_int_equal(sheet_solve(s, "deploy_time=5s", msg, sizeof msg, &e), DS_OK);
    assert_non_null(strstr(msg, "reduced model"));
    assert_string_equal(s->d.text[S_SIM_MODEL], "full"); /* the design keeps its model */
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    /* L/R_tot is microseconds against seconds: the models agree closely */
    assert_rel(s->cases[0].run.model.deploy_time, 5.0, 1e-3);
    sheet_free(s);
}

static void an_unreachable_target_changes_nothing_and_says_why(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char msg[256];
    assert_int_equal(sheet_solve(s, "deploy_time=100s", msg, sizeof msg, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not reachable"));
    assert_true(design_get(&s->d, S_CIRCUIT_REXT) == 50.0);
    assert_false(sheet_undo(s));
    assert_int_equal(sheet_solve(s, "deploy_time=5 A", msg, sizeof msg, &e), DS_ERR_INPUT);
    sheet_free(s);
}

static void the_sweep_view_data_follow_the_design(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    s->sweep.enabled = 1;
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    const sheet_sweep *sw = &s->sweep;
    assert_int_equal(sw->n, SHEET_SWEEP_POINTS);
    /* 0 to twice the window's far edge, and past the current 50 ohm */
    assert_true(sw->r_ext[0] == 0.0 && sw->to >= 55.0 - 1e-9);
    /* without Coulomb friction, more resistance deploys faster */
    for (size_t k = 1; k < sw->n; k++)
        assert_true(sw->deploy_time[k] < sw->deploy_time[k - 1]);
    /* the feasible points are exactly those meeting both limits */
    size_t npass = 0;
    for (size_t k = 0; k < sw->n; k++) {
        int want = sw->deploy_time[k] <= 6.0 && sw->latch_speed[k] <= 15 * UNITS_DEG;
        assert_int_equal(sw->pass[k], want);
        npass += want;
    }
    assert_true(npass > 0);
    /* a change of the design moves the curve: a stiffer spring is faster at
       R_ext = 0 (the first point, whatever the range) */
    double t0 = sw->deploy_time[0];
    assert_int_equal(sheet_edit(s, S_SPRING_K, "0.3", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_true(s->sweep.r_ext[0] == 0.0);
    assert_true(s->sweep.deploy_time[0] < t0);
    sheet_free(s);
}

static void the_sweep_view_draws_limits_feasible_band_and_current_design(void **state)
{
    (void)state;
    static ui_app app;
    sheet *s = make();
    diag e = { "" };
    s->sweep.enabled = 1;
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    memset(&app, 0, sizeof app);
    app.sh = *s; /* a shallow copy: freed once, through s */
    plot_grid g = { 0, 0, NULL };
    assert_int_equal(plot_grid_init(&g, 90, 30), PLOT_OK);
    assert_int_equal(ui_sweep_render(&app.sh, app.utf8, app.utf8, NULL, &g), PLOT_OK);
    static char text[90 * 31 * 5];
    plot_grid_to_text(&g, text, sizeof text);
    assert_non_null(strstr(text, "deploy time [s]"));
    assert_non_null(strstr(text, "latch speed [deg/s]"));
    assert_non_null(strstr(text, "feasible"));
    assert_non_null(strstr(text, "max 6 s"));
    assert_non_null(strstr(text, "max 15 deg/s"));
    assert_non_null(strstr(text, "R_ext 50 ohm"));
    assert_non_null(strstr(text, "R_ext [ohm]"));
    plot_grid_free(&g);
    sheet_free(s);
}

/* S on the shipped configs/cases-example.cfg, run. */
static void load_cases_example(sheet *s)
{
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/cases-example.cfg", &e), DS_OK);
    assert_int_equal(sheet_init(s, &d, "configs/cases-example.cfg", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
}

/* The worst-case table judges each worst case as batch --worst-case does:
 * the row fails exactly when its run breaks a limit (the limits are read
 * back from the design here, the comparison is the test's own), and the
 * table outlives a rerun that does not change the design (s, C). */
static void worst_case_rows_carry_a_verdict_per_requirement_and_survive_the_views(void **state)
{
    (void)state;
    static sheet s;
    diag e = { "" };
    load_cases_example(&s);
    assert_int_equal(sheet_tol_run(&s.tol, &s.d, NULL, NULL, NULL, &e), DS_OK);
    sheet_tol_adopt(&s, &s.tol, s.gen);
    double tmax = design_get(&s.d, S_REQ_TIME_MAX), vmax = design_get(&s.d, S_REQ_LATCH_SPEED);
    assert_true(isfinite(tmax) && isfinite(vmax));
    int fails = 0;
    for (int id = 0; id <= SHEET_TOL_ROW_CURRENT; id++) {
        const tol_worst_one *w = &s.tol.worst.w[id];
        assert_true(w->found);
        int breaks_t = !w->run.model.deployed || w->run.model.deploy_time > tmax;
        int breaks_v = !w->run.model.deployed || w->run.model.latch_speed > vmax;
        int breaks = breaks_t || breaks_v;
        /* a cross where the row's own quantity breaks its limit; the run
           breaking only the other one: VERDICT_ELSEWHERE (issue 27, item 9) */
        tol_goal g = (tol_goal)id;
        int own = tol_goal_quantity(g) == RUN_Q_DEPLOY_TIME ? breaks_t
                : tol_goal_quantity(g) == RUN_Q_LATCH_SPEED ? breaks_v : 0;
        assert_int_equal(sheet_tol_row_verdict(sheet_tol_shown(&s), id),
                         !breaks ? VERDICT_PASS : own ? VERDICT_FAIL : VERDICT_ELSEWHERE);
        fails += breaks;
        char info[1024];
        sheet_tol_row_info(sheet_tol_shown(&s), &s.d, id, info, sizeof info);
        assert_non_null(strstr(info, breaks ? "FAIL" : "ok"));
    }
    assert_true(fails > 0); /* hot at 50 ohm latches faster than 85 deg/s */
    char label[128], value[64];
    sheet_tol_row_text(sheet_tol_shown(&s), &s.d, SHEET_TOL_ROW_MC_YIELD, label, sizeof label, value, sizeof value,
                       NULL, 0);
    assert_non_null(strstr(label, "nominal"));
    assert_non_null(strstr(s.tol_heading, "FAIL"));
    /* the views rerun without changing the design: the table stays */
    s.sweep.enabled = 1;
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    s.family_cases = 1;
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    assert_true(sheet_tol_current(&s));
    /* a change makes it stale: no verdict, no value */
    assert_int_equal(sheet_nudge(&s, S_CIRCUIT_REXT, +1, &e), DS_OK);
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    assert_false(sheet_tol_current(&s));
    assert_int_equal(sheet_tol_row_verdict(sheet_tol_shown(&s), SHEET_TOL_ROW_SPEED), VERDICT_NONE);
    sheet_free(&s);
}

/* The summary's verdict: FAIL when it does not latch or a limit breaks. */
static void the_summary_verdict_follows_outcome_and_requirements(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_edit(s, S_REQ_TIME_MAX, "", &e), DS_OK);
    assert_int_equal(sheet_edit(s, S_REQ_LATCH_SPEED, "", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_true(s->cases[0].run.model.deployed);
    assert_int_equal(sheet_verdict(s), VERDICT_NONE);
    double t = s->cases[0].run.model.deploy_time;
    char lim[64];
    snprintf(lim, sizeof lim, "%.17g s", t * 0.9);
    assert_int_equal(sheet_edit(s, S_REQ_TIME_MAX, lim, &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(sheet_verdict(s), VERDICT_FAIL);
    snprintf(lim, sizeof lim, "%.17g s", t * 1.1);
    assert_int_equal(sheet_edit(s, S_REQ_TIME_MAX, lim, &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(sheet_verdict(s), VERDICT_PASS);
    /* a spring too weak to reach the latch: it rests short, a failure */
    assert_int_equal(sheet_edit(s, S_REQ_TIME_MAX, "", &e), DS_OK);
    assert_int_equal(sheet_edit(s, S_SPRING_PRE, "10 deg", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    if (!s->cases[0].run.model.deployed)
        assert_int_equal(sheet_verdict(s), VERDICT_FAIL);
    sheet_free(s);
}

/* The sweep's points do not depend on the present R_ext: a nudge that
 * leaves the range in place reuses them, and they equal a fresh sweep of
 * the nudged design point for point; any other change runs them again. */
static void the_sweep_view_reuses_its_points_when_only_rext_moves(void **state)
{
    (void)state;
    static sheet fresh;
    sheet *s = make();
    diag e = { "" };
    s->sweep.enabled = 1;
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    size_t scans = s->sweep.scans;
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, +1, &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(s->sweep.scans, scans); /* reused */
    assert_true(s->sweep.reuses > 0);
    /* the same as a sweep computed from nothing for the nudged design */
    assert_int_equal(sheet_init(&fresh, &s->d, "test.cfg", &e), DS_OK);
    fresh.sweep.enabled = 1;
    assert_int_equal(sheet_rerun(&fresh, &e), DS_OK);
    assert_int_equal(fresh.sweep.n, s->sweep.n);
    assert_memory_equal(fresh.sweep.deploy_time, s->sweep.deploy_time, sizeof s->sweep.deploy_time);
    assert_memory_equal(fresh.sweep.pass, s->sweep.pass, sizeof s->sweep.pass);
    assert_true(fresh.sweep.to == s->sweep.to);
    sheet_free(&fresh);
    /* another value changes the runs: computed again */
    assert_int_equal(sheet_nudge(s, S_SPRING_K, +1, &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(s->sweep.scans, scans + 1);
    sheet_free(s);
}

/* The solve's search runs on a copy (the screen's worker thread): it finds
 * the answer sheet_solve sets and changes nothing itself; the answer meets
 * the target when run. */
static void the_solve_search_on_a_copy_changes_nothing_and_finds_the_answer(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    static design before;
    char msg[512];
    double x = NAN;
    before = s->d;
    assert_int_equal(sheet_solve_on(&s->d, s->used, "deploy_time=5s", &x, msg, sizeof msg, &e), DS_OK);
    assert_memory_equal(&before, &s->d, sizeof before);
    assert_int_equal(sheet_solve(s, "deploy_time=5s", msg, sizeof msg, &e), DS_OK);
    assert_true(design_get(&s->d, S_CIRCUIT_REXT) == x);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_rel(s->cases[0].run.model.deploy_time, 5.0, 1e-3);
    sheet_free(s);
}

/* Stops the sweep after STOP_AT runs, counting the calls. */
typedef struct stopper {
    size_t stop_at, calls, total;
} stopper;

static int stop_after(size_t done, size_t total, void *user)
{
    stopper *st = user;
    st->calls++;
    st->total = total;
    return done >= st->stop_at;
}

/* The sweep on copies (the screen's worker thread): stopped after the
 * coarse scan's 40 runs and 25 points, it keeps exactly those points, equal
 * to a full sweep's first 25, and touches no sheet; its data are of the
 * design it ran, so a change of any value but R_ext makes them not current
 * (never drawn as the new design's), and a change of R_ext keeps them. */
static void a_stopped_sweep_keeps_its_first_points_and_stale_data_are_not_current(void **state)
{
    (void)state;
    static sheet_sweep sw;
    static design of, copy;
    sheet *s = make();
    diag e = { "" };
    s->sweep.enabled = 1;
    assert_int_equal(sheet_rerun(s, &e), DS_OK); /* the full sweep, synchronously */
    assert_true(sheet_sweep_current(s) && sheet_sweep_fresh(s));
    memset(&sw, 0, sizeof sw);
    memset(&of, 0, sizeof of);
    copy = s->d;
    design_set_value(&copy, S_CIRCUIT_REXT, 10.0, "test", &e); /* the range stays 0 .. hi */
    stopper st = { 40 + 25, 0, 0 };
    assert_int_equal(sheet_sweep_compute(&sw, &of, &s->d, s->used, stop_after, &st, &e), DS_OK);
    assert_true(sw.stopped);
    assert_int_equal(st.total, 40 + SHEET_SWEEP_POINTS);
    assert_int_equal(sw.n, 25);
    assert_true(sw.to == s->sweep.to);
    assert_memory_equal(sw.deploy_time, s->sweep.deploy_time, 25 * sizeof sw.deploy_time[0]);
    assert_memory_equal(sw.pass, s->sweep.pass, 25);
    assert_true(sheet_sweep_same_but_rext(&of, &s->d));
    /* not stopped: complete, and the same as the sheet's own */
    memset(&sw, 0, sizeof sw);
    assert_int_equal(sheet_sweep_compute(&sw, &of, &s->d, s->used, NULL, NULL, &e), DS_OK);
    assert_false(sw.stopped);
    assert_int_equal(sw.n, SHEET_SWEEP_POINTS);
    assert_memory_equal(sw.latch_speed, s->sweep.latch_speed, sizeof sw.latch_speed);
    /* the screen reruns without the sweep (its worker computes it) */
    s->sweep.by_caller = 1;
    size_t scans = s->sweep.scans;
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, +1, &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_true(sheet_sweep_current(s) && sheet_sweep_fresh(s));
    assert_int_equal(sheet_nudge(s, S_SPRING_K, +1, &e), DS_OK);
    /* no limit lines either: nothing but the axes is left to draw */
    assert_int_equal(sheet_edit(s, S_REQ_TIME_MAX, "", &e), DS_OK);
    assert_int_equal(sheet_edit(s, S_REQ_LATCH_SPEED, "", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(s->sweep.scans, scans); /* left to the caller */
    assert_false(sheet_sweep_current(s));
    assert_false(sheet_sweep_fresh(s));
    /* drawn: no curve (braille) and a title that says it is being computed */
    plot_grid g = { 0, 0, NULL };
    static char text[90 * 31 * 5];
    assert_int_equal(plot_grid_init(&g, 90, 30), PLOT_OK);
    assert_int_equal(ui_sweep_render(s, 1, 1, "3 of 190 runs", &g), PLOT_OK);
    plot_grid_to_text(&g, text, sizeof text);
    assert_non_null(strstr(text, "sweep: computing 3 of 190 runs"));
    for (const char *p = text; *p; p++)
        assert_false((unsigned char)p[0] == 0xe2 && ((unsigned char)p[1] & 0xfc) == 0xa0); /* U+2800.. */
    /* the new design's data, adopted: drawn again */
    assert_int_equal(sheet_sweep_update(s, &e), DS_OK);
    assert_true(sheet_sweep_current(s));
    plot_grid_clear(&g);
    assert_int_equal(ui_sweep_render(s, 1, 1, NULL, &g), PLOT_OK);
    plot_grid_to_text(&g, text, sizeof text);
    int braille = 0;
    for (const char *p = text; *p; p++)
        braille += (unsigned char)p[0] == 0xe2 && ((unsigned char)p[1] & 0xfc) == 0xa0;
    assert_true(braille > 0);
    plot_grid_free(&g);
    sheet_free(s);
}

/* Stops the Monte Carlo once DONE reaches STOP_AT (the worst case runs on). */
static int mc_stop_after(size_t done, size_t total, void *user)
{
    (void)total;
    return done >= *(const size_t *)user;
}

/* A Monte Carlo stopped part way keeps the samples done: they are the
 * first k of the sequence, so the rows equal a Monte Carlo of exactly k
 * samples run directly (mc_run of [0, k), the test's own), the verdicts are
 * judged on them, and the rows say "stopped at k of 2000" -- nothing says
 * 2000 samples were run. */
static void a_stopped_monte_carlo_keeps_and_judges_the_samples_done(void **state)
{
    (void)state;
    static sheet s;
    static sheet_tol t;
    diag e = { "" };
    load_cases_example(&s);
    size_t stop_at = 100;
    assert_int_equal(sheet_tol_run(&t, &s.d, NULL, mc_stop_after, &stop_at, &e), DS_OK);
    assert_true(t.valid);
    size_t k = t.mc_done;
    assert_true(k >= stop_at && k < SHEET_TOL_SAMPLES);
    assert_true(k < stop_at + 256 + 32); /* MC_AHEAD + a slice, whatever the load */
    assert_int_equal(t.mc_total, SHEET_TOL_SAMPLES);
    /* the independent truth: a Monte Carlo of k samples */
    mc_record *recs = NULL;
    mc_reqs reqs;
    mc_summary want;
    mc_opts o = { k, 0, k, 1, 1, NULL, NULL, NULL };
    assert_int_equal(mc_run(&s.d, &o, &recs, &reqs, &e), DS_OK);
    assert_int_equal(mc_summarize(recs, k, 1, &reqs, &want, &e), DS_OK);
    free(recs);
    assert_true(t.mc.samples == k);
    assert_true(t.mc.deployed_fraction == want.deployed_fraction);
    assert_true(t.mc.deploy_time_s.p01 == want.deploy_time_s.p01);
    assert_true(t.mc.deploy_time_s.p99 == want.deploy_time_s.p99);
    assert_true(t.mc.yield == want.yield || (isnan(t.mc.yield) && isnan(want.yield)));
    sheet_tol_adopt(&s, &t, s.gen);
    const sheet_tol *sh = sheet_tol_shown(&s);
    assert_int_equal(sheet_tol_row_verdict(sh, SHEET_TOL_ROW_MC_DEPLOYED),
                     want.deployed_fraction >= 1.0 ? VERDICT_PASS : VERDICT_FAIL);
    char label[128], value[64], info[1024], expect[64];
    sheet_tol_row_text(sh, &s.d, SHEET_TOL_ROW_MC_SAMPLES, label, sizeof label, value, sizeof value, NULL, 0);
    snprintf(expect, sizeof expect, "stopped at %zu of %d", k, SHEET_TOL_SAMPLES);
    assert_non_null(strstr(label, expect));
    assert_int_equal(strtoul(value, NULL, 10), k);
    snprintf(expect, sizeof expect, "%d samples", SHEET_TOL_SAMPLES);
    for (int id = SHEET_TOL_ROW_MC_SAMPLES; id < SHEET_TOL_ROW_COUNT; id++) {
        sheet_tol_row_text(sh, &s.d, id, label, sizeof label, value, sizeof value, NULL, 0);
        sheet_tol_row_info(sh, &s.d, id, info, sizeof info);
        assert_null(strstr(label, expect));
        assert_null(strstr(info, expect));
        assert_null(strstr(s.tol_heading, expect));
        if (id != SHEET_TOL_ROW_MC_SAMPLES)
            assert_string_not_equal(value, "stopped");
    }
    sheet_tol_row_info(sh, &s.d, SHEET_TOL_ROW_MC_YIELD, info, sizeof info);
    snprintf(expect, sizeof expect, "first %zu samples of %d", k, SHEET_TOL_SAMPLES);
    assert_non_null(strstr(info, expect));
    /* run to the end in slices: the same as one Monte Carlo of 2000 */
    assert_int_equal(sheet_tol_run(&t, &s.d, NULL, NULL, NULL, &e), DS_OK);
    assert_int_equal(t.mc_done, SHEET_TOL_SAMPLES);
    o = (mc_opts){ SHEET_TOL_SAMPLES, 0, SHEET_TOL_SAMPLES, 1, 1, NULL, NULL, NULL };
    assert_int_equal(mc_run(&s.d, &o, &recs, &reqs, &e), DS_OK);
    assert_int_equal(mc_summarize(recs, SHEET_TOL_SAMPLES, 1, &reqs, &want, &e), DS_OK);
    free(recs);
    assert_true(t.mc.deploy_time_s.p99 == want.deploy_time_s.p99);
    assert_true(t.mc.latch_speed_deg_s.p99 == want.latch_speed_deg_s.p99);
    assert_true(t.mc.yield == want.yield || (isnan(t.mc.yield) && isnan(want.yield)));
    sheet_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(requirement_rows_show_the_margin_of_the_current_run),
        cmocka_unit_test(a_requirement_is_cleared_by_an_empty_entry),
        cmocka_unit_test(the_solve_key_sets_rext_as_one_undo_step),
        cmocka_unit_test(a_full_model_design_on_dp45_is_solved_on_the_reduced_model),
        cmocka_unit_test(an_unreachable_target_changes_nothing_and_says_why),
        cmocka_unit_test(the_sweep_view_data_follow_the_design),
        cmocka_unit_test(the_sweep_view_draws_limits_feasible_band_and_current_design),
        cmocka_unit_test(worst_case_rows_carry_a_verdict_per_requirement_and_survive_the_views),
        cmocka_unit_test(the_summary_verdict_follows_outcome_and_requirements),
        cmocka_unit_test(the_sweep_view_reuses_its_points_when_only_rext_moves),
        cmocka_unit_test(the_solve_search_on_a_copy_changes_nothing_and_finds_the_answer),
        cmocka_unit_test(a_stopped_sweep_keeps_its_first_points_and_stale_data_are_not_current),
        cmocka_unit_test(a_stopped_monte_carlo_keeps_and_judges_the_samples_done),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
