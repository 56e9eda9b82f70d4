/* SPDX-License-Identifier: MIT */
/* test_run: one judged run of a design (src/run.c), and the same design
 * warnings on every face: the screen (sheet_init + sheet_rerun), --batch,
 * --worst-case, --cases and the report. */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"
#include "sheet.h"
#include "units.h"
#include "design_read.h"
#include "tolerance.h"

#define HARNESS "panel.harness_torque=0.05 N m"

static void load(design *d)
{
    diag e = { "" };
    design_init(d);
    assert_int_equal(design_load(d, "configs/default.cfg", &e), DS_OK);
    assert_int_equal(design_set_assignment(d, HARNESS, &e), DS_OK);
}

static int has(const diag_warnings *w, const char *needle)
{
    for (size_t k = 0; k < w->n; k++)
        if (strstr(w->msg[k], needle))
            return 1;
    return 0;
}

static void the_design_warnings_carry_the_margin_of_the_closed_form(void **state)
{
    (void)state;
    static design d;
    load(&d);
    /* ECSS-E-ST-33-01C 4.7.5.3 with the theoretical factors, no resistive
     * friction at the gear output (the design has none: FR 0): the spring
     * at the latch, counted at 0.8, against twice three times the harness
     * torque */
    assert_true(design_get(&d, S_PANEL_TF) == 0.0);
    double k_s = design_get(&d, S_SPRING_K);
    double th = design_get(&d, S_SPRING_PRE) - design_get(&d, S_DEPLOY_LATCH);
    double ecss = 0.8 * k_s * th / (2.0 * 3.0 * 0.05) - 1.0;
    assert_true(ecss < 0);
    char want[64];
    snprintf(want, sizeof want, "motorisation margin %.3f", ecss);
    diag_warnings w = { 0 }, n = { 0 };
    run_design_notes(&d, &w, &n);
    assert_true(has(&w, want));
    assert_true(has(&n, "margins (quasi-static"));
    /* and the judged run carries the same margin */
    run_result r;
    diag e = { "" };
    assert_int_equal(run_design(&d, &r, &e), DS_OK);
    assert_true(r.margins.valid);
    assert_abs(r.margins.ecss.min, ecss, 1e-9);
}

/* The screen: its list starts with the design's warnings. */
static void the_screen_shows_the_design_warnings_batch_mode_prints(void **state)
{
    (void)state;
    static design d;
    static sheet s;
    diag e = { "" };
    load(&d);
    assert_int_equal(sheet_init(&s, &d, d.path, &e), DS_OK);
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    diag_warnings w = { 0 };
    run_design_notes(&d, &w, NULL);
    assert_true(w.n > 0);
    assert_int_equal(s.n_design_warnings, w.n);
    for (size_t k = 0; k < w.n; k++)
        assert_string_equal(s.warnings.msg[k], w.msg[k]);
    sheet_free(&s);
}

static char *slurp_cmd(const char *cmd)
{
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    assert_non_null(buf);
    size_t got;
    while ((got = fread(buf + n, 1, cap - n - 1, p)) > 0) {
        n += got;
        if (n + 1 == cap) {
            cap *= 2;
            buf = realloc(buf, cap);
            assert_non_null(buf);
        }
    }
    buf[n] = '\0';
    pclose(p);
    return buf;
}

static char *slurp_file(const char *path)
{
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "cat '%s'", path);
    return slurp_cmd(cmd);
}

/* The screen with the named cases overlaid (C): each case's own design
 * warnings -- the ones its design gives (tol_case_design, run_design_notes)
 * and the nominal design does not -- are in the family list after the
 * case's name, as --cases names them; the nominal's stay in the list. */
static void the_cases_overlay_lists_each_cases_own_design_warnings(void **state)
{
    (void)state;
    static design d, cold;
    static sheet s;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/cases-example.cfg", &e), DS_OK);
    /* a cold case whose hinge friction leaves the margin below 0 */
    assert_int_equal(design_set_assignment(&d, "cases.cold.panel.hinge_friction_torque=0.05 N m", &e), DS_OK);
    assert_string_equal(tol_case_name(&d, 1), "cold");
    assert_int_equal(tol_case_design(&d, 1, &cold, &e), DS_OK);
    diag_warnings nominal = { 0 }, own = { 0 };
    run_design_notes(&d, &nominal, NULL);
    run_design_notes(&cold, &own, NULL);
    assert_false(has(&nominal, "motorisation margin"));
    assert_true(has(&own, "motorisation margin"));
    assert_int_equal(sheet_init(&s, &d, d.path, &e), DS_OK);
    s.family_cases = 1;
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    size_t n_own = 0;
    for (size_t k = 0; k < own.n; k++) {
        if (has(&nominal, own.msg[k]))
            continue;
        char want[400];
        snprintf(want, sizeof want, "case cold: %s", own.msg[k]);
        if (!has(&s.family_warnings, want))
            fail_msg("the overlay's list lacks \"%s\"", want);
        n_own++;
    }
    assert_true(n_own > 0);
    /* the nominal's are the current design's, not repeated as a case's */
    assert_int_equal(s.n_design_warnings, nominal.n);
    assert_false(has(&s.family_warnings, "case nominal"));
    /* --cases prints the same text */
    const char *prog = getenv("DEPLOYSIM") ? getenv("DEPLOYSIM") : "./deploysim";
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "%s --batch configs/cases-example.cfg --set "
             "'cases.cold.panel.hinge_friction_torque=0.05 N m' --cases --rext 50 2>&1", prog);
    char *out = slurp_cmd(cmd);
    for (size_t k = 0; k < s.case_design_warnings.n; k++) {
        char line[400];
        snprintf(line, sizeof line, "warning: %s\n", s.case_design_warnings.msg[k]);
        if (!strstr(out, line))
            fail_msg("--cases does not print \"%s\":\n%s", s.case_design_warnings.msg[k], out);
    }
    free(out);
    /* and back to the R_ext family: no case's warnings */
    s.family_cases = 0;
    assert_int_equal(sheet_rerun(&s, &e), DS_OK);
    assert_false(has(&s.family_warnings, "case cold"));
    sheet_free(&s);
}

/* Every batch face prints each design warning of the same design as
 * "warning: <text>" (the report lists it as "- <text>"). */
static void every_batch_face_carries_the_same_design_warnings(void **state)
{
    (void)state;
    static design d;
    load(&d);
    diag_warnings w = { 0 };
    run_design_notes(&d, &w, NULL);
    assert_true(w.n > 0);
    const char *prog = getenv("DEPLOYSIM") ? getenv("DEPLOYSIM") : "./deploysim";
    char dir[] = "/tmp/test_run_XXXXXX";
    assert_non_null(mkdtemp(dir));
    const char *faces[] = {
        "",
        /* a band that leaves the margins as they are (each worst case's own
         * design warnings are tests/test_row_texts.sh's) */
        " --set tolerances.motor.terminal_resistance='5 %' --worst-case",
        " --cases",
        /* the Monte Carlo prints them after its summary (issue 26, item 4) */
        " --set tolerances.motor.terminal_resistance='5 %' --monte-carlo 20", /* (on stderr: "deploysim: ") */
    };
    char cmd[2048];
    for (size_t f = 0; f < sizeof faces / sizeof faces[0]; f++) {
        snprintf(cmd, sizeof cmd, "%s --batch configs/default.cfg --set '" HARNESS "'%s 2>&1", prog,
                 faces[f]);
        char *out = slurp_cmd(cmd);
        for (size_t k = 0; k < w.n; k++) {
            char line[400];
            snprintf(line, sizeof line, "warning: %s\n", w.msg[k]);
            if (!strstr(out, line))
                fail_msg("%s: no \"%s\" in:\n%s", cmd, w.msg[k], out);
            if (strstr(faces[f], "--monte-carlo")) {
                snprintf(line, sizeof line, "deploysim: warning: %s\n", w.msg[k]);
                if (!strstr(out, line))
                    fail_msg("%s: no \"%s\" on stderr:\n%s", cmd, w.msg[k], out);
            }
        }
        free(out);
    }
    char md[1100];
    snprintf(md, sizeof md, "%s/r.md", dir);
    snprintf(cmd, sizeof cmd, "%s --batch configs/default.cfg --set '" HARNESS "' --report %s >/dev/null 2>&1",
             prog, md);
    assert_int_equal(system(cmd), 0);
    char *rep = slurp_file(md);
    char *sec = strstr(rep, "## Warnings");
    assert_non_null(sec);
    for (size_t k = 0; k < w.n; k++) {
        char line[400];
        snprintf(line, sizeof line, "- %s\n", w.msg[k]);
        if (!strstr(sec, line))
            fail_msg("the report has no \"%s\"", w.msg[k]);
    }
    free(rep);
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* The family on threads gives, case by case, what one case at a time
 * gives: the result, the margins and every sample of the trace, bit for
 * bit (with a compliant latch too, whose runs are the longest). */
static int always_stop(double t, void *user)
{
    (void)t;
    (void)user;
    return 1;
}

static void the_family_on_threads_gives_each_case_the_one_case_answer(void **state)
{
    (void)state;
    static design d;
    diag e = { "" };
    load(&d);
    for (int latch = 0; latch < 2; latch++) {
        if (latch) {
            assert_int_equal(design_set_assignment(&d, "latch.stiffness=1e6 N m/rad", &e), DS_OK);
            assert_int_equal(design_set_assignment(&d, "latch.damping=1 N m s/rad", &e), DS_OK);
        }
        enum { N = 5 };
        static run_case fam[N], one[N];
        const double r[N] = { 10, 30, 50, 70, 200 };
        for (int k = 0; k < N; k++) {
            fam[k].r_ext = one[k].r_ext = r[k];
            fam[k].trace.n = one[k].trace.n = 0;
        }
        /* the family from the design's parameters at 50 ohm (the screen's),
         * each case alone from the design itself */
        model_params base;
        assert_int_equal(model_params_from_design(&d, 50.0, MODEL_AUTO, &base, &e), DS_OK);
        assert_int_equal(run_family(&d, &base, fam, N, 0.005, &e), DS_OK);
        for (int k = 0; k < N; k++)
            assert_int_equal(run_family(&d, NULL, &one[k], 1, 0.005, &e), DS_OK);
        for (int k = 0; k < N; k++) {
            assert_int_equal(fam[k].status, DS_OK);
            assert_int_equal(one[k].status, DS_OK);
            assert_memory_equal(&fam[k].run.model, &one[k].run.model, sizeof fam[k].run.model);
            assert_memory_equal(&fam[k].run.margins, &one[k].run.margins, sizeof fam[k].run.margins);
            assert_int_equal(fam[k].trace.n, one[k].trace.n);
            assert_true(fam[k].trace.n > 10);
            assert_memory_equal(fam[k].trace.t, one[k].trace.t, fam[k].trace.n * sizeof(double));
            assert_memory_equal(fam[k].trace.theta, one[k].trace.theta, fam[k].trace.n * sizeof(double));
            assert_memory_equal(fam[k].trace.omega, one[k].trace.omega, fam[k].trace.n * sizeof(double));
            assert_memory_equal(fam[k].trace.current, one[k].trace.current, fam[k].trace.n * sizeof(double));
        }
        if (latch)
            assert_true(fam[0].run.model.latch_impacts > 10);
        /* a stop hook that stops every run (it is asked every 16 pieces:
           the compliant latch's runs have hundreds): the first case is
           stopped, every case after it reads "not run", as one thread
           leaves them */
        if (latch) {
            model_stop keep = model_stop_get(), stop = { always_stop, NULL };
            model_stop_set(stop);
            e.msg[0] = '\0';
            assert_int_equal(run_family(&d, NULL, fam, N, 0.005, &e), DS_ERR_INTERRUPTED);
            model_stop_set(keep);
            assert_int_equal(fam[0].status, DS_ERR_INTERRUPTED);
            assert_null(strstr(fam[0].error, "not run"));
            for (int k = 1; k < N; k++) {
                assert_int_equal(fam[k].status, DS_ERR_INTERRUPTED);
                assert_non_null(strstr(fam[k].error, "not run: "));
            }
        }
        for (int k = 0; k < N; k++) {
            run_trace_free(&fam[k].trace);
            run_trace_free(&one[k].trace);
        }
    }
}

/* One record's texts: the design's warnings and notes made once, the run's
 * from its codes; the same lists, in the same order, as the design's
 * run_design_notes and the run's run_warnings. */
static void a_judged_runs_texts_are_its_designs_and_its_runs(void **state)
{
    (void)state;
    static design d;
    static run_design_info info;
    static diag_warnings w, n, rw, iw, in, irw;
    diag e = { "" };
    load(&d);
    run_design_info_make(&d, NULL, &info);
    run_result r;
    assert_int_equal(run_design(&d, &r, &e), DS_OK);
    assert_int_equal(info.margins.valid, r.margins.valid);
    assert_true(info.margins.ecss.min == r.margins.ecss.min && info.margins.nasa.min == r.margins.nasa.min);
    /* the margins a run of the design judged are the ones it would compute */
    static run_design_info given;
    run_design_info_make(&d, &r.margins, &given);
    assert_true(given.margins.ecss.min == info.margins.ecss.min && given.margins.nasa.min == info.margins.nasa.min);
    assert_int_equal(given.warnings.n, info.warnings.n);
    assert_int_equal(given.notes.n, info.notes.n);
    run_design_notes(&d, &w, &n);
    run_warnings(&r.model, &rw);
    run_result_texts(&info, &r, &iw, &irw, &in);
    assert_true(w.n > 0 && n.n > 0);
    assert_int_equal(iw.n, w.n);
    assert_int_equal(in.n, n.n);
    assert_int_equal(irw.n, rw.n);
    for (size_t k = 0; k < w.n; k++) {
        assert_string_equal(iw.msg[k], w.msg[k]);
        assert_int_equal(iw.code[k], w.code[k]);
    }
    for (size_t k = 0; k < n.n; k++)
        assert_string_equal(in.msg[k], n.msg[k]);
    for (size_t k = 0; k < rw.n; k++)
        assert_string_equal(irw.msg[k], rw.msg[k]);
    /* a run that does not latch: its warning from the record alone */
    r.model.outcome = OUTCOME_RESTS;
    r.warned = run_warning_codes(&r.model);
    diag_warnings *only = calloc(1, sizeof *only);
    assert_non_null(only);
    run_result_texts(NULL, &r, NULL, only, NULL);
    assert_true(only->n > 0);
    assert_int_equal(only->code[only->n - 1], DIAG_W_RUN_NO_LATCH);
    free(only);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_design_warnings_carry_the_margin_of_the_closed_form),
        cmocka_unit_test(the_screen_shows_the_design_warnings_batch_mode_prints),
        cmocka_unit_test(every_batch_face_carries_the_same_design_warnings),
        cmocka_unit_test(the_cases_overlay_lists_each_cases_own_design_warnings),
        cmocka_unit_test(the_family_on_threads_gives_each_case_the_one_case_answer),
        cmocka_unit_test(a_judged_runs_texts_are_its_designs_and_its_runs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
