/* SPDX-License-Identifier: MIT */
/* test_sheet: the screen's state without a screen: editing with units, bad
 * entries, nudging, undo/redo, derived rows, the family rerun. */
#include "testutil.h"

#include <locale.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sheet.h"
#include "sheet_row.h"
#include "units.h"
#include "utf8.h"
#include "design_read.h"

static const char *DESIGN =
    "motor = { terminal_resistance = \"4.09 ohm\"; inductance = \"180 uH\";\n"
    "  back_emf_constant = \"16 mNm/A\"; torque_constant = \"16 mNm/A\";\n"
    "  rotor_inertia = \"3.8 gcm^2\"; viscous_friction = 3.77e-7; };\n"
    "gearbox = { ratio = 159; efficiency = \"80 %\"; };\n"
    "panel = { inertia = \"0.18 kg m^2\"; hinge_friction = 0.001; };\n"
    "spring = { stiffness = \"0.15 N m/rad\"; preload_angle = \"180 deg\"; };\n"
    "circuit = { external_resistance = \"50 ohm\"; };\n";

static sheet *make(void)
{
    static sheet s;
    design d;
    diag e = { "" };
    design_init(&d);
    if (design_load_string(&d, DESIGN, "test.cfg", &e) != DS_OK)
        fail_msg("%s", e.msg);
    assert_int_equal(sheet_init(&s, &d, "test.cfg", &e), DS_OK);
    return &s;
}

static void edit_with_a_unit_converts_to_si(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "0.5 mH", &e), DS_OK);
    assert_rel(design_get(&s->d, S_MOTOR_L), 0.5e-3, 1e-15);
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "0.2 H", &e), DS_OK);
    assert_rel(design_get(&s->d, S_MOTOR_L), 0.2, 1e-15);
    /* a number without a unit is in the unit the row shows (uH here) */
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "250", &e), DS_OK);
    assert_rel(design_get(&s->d, S_MOTOR_L), 250e-6, 1e-15);
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "1,5e2", &e), DS_OK); /* a decimal comma */
    assert_rel(design_get(&s->d, S_MOTOR_L), 150e-6, 1e-15);
    assert_int_equal(sheet_edit(s, S_SPRING_PRE, "170", &e), DS_OK); /* deg, as shown */
    assert_rel(design_get(&s->d, S_SPRING_PRE), 170 * UNITS_PI / 180, 1e-15);
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "5 \xc2\xb5H", &e), DS_OK); /* UTF-8 micro sign */
    assert_rel(design_get(&s->d, S_MOTOR_L), 5e-6, 1e-15);
    assert_true(s->modified);
    sheet_free(s);
}

static void a_bad_entry_keeps_the_old_value_and_says_why(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    double before = design_get(&s->d, S_MOTOR_L);
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "3 ohm", &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "inductance"));
    assert_int_equal(sheet_edit(s, S_SPRING_PRE, "90 ohm", &e), DS_ERR_INPUT);
    assert_int_equal(sheet_edit(s, S_MOTOR_L, "2e7", &e), DS_ERR_INPUT); /* 20 H: out of range */
    assert_int_equal(sheet_edit(s, S_GEAR_ETA, "1.5", &e), DS_ERR_INPUT);
    assert_true(design_get(&s->d, S_MOTOR_L) == before);
    assert_false(s->modified);
    assert_int_equal(s->undo_len, 0);
    sheet_free(s);
}

static void nudging_steps_r_ext_by_an_ohm_and_values_by_a_percent(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, +1, &e), DS_OK);
    assert_abs(design_get(&s->d, S_CIRCUIT_REXT), 51.0, 1e-12);
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, -10, &e), DS_OK);
    assert_abs(design_get(&s->d, S_CIRCUIT_REXT), 41.0, 1e-12);
    assert_int_equal(sheet_nudge(s, S_SPRING_K, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_SPRING_K), 0.15 * 1.01, 1e-14);
    assert_int_equal(sheet_nudge(s, S_SPRING_PRE, -1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_SPRING_PRE), 179 * UNITS_PI / 180, 1e-14);
    /* clamped: R_ext never below 0, efficiency never above 1 */
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, -1000, &e), DS_OK);
    assert_abs(design_get(&s->d, S_CIRCUIT_REXT), 0.0, 0);
    assert_int_equal(sheet_nudge(s, S_GEAR_ETA, +100, &e), DS_OK);
    assert_abs(design_get(&s->d, S_GEAR_ETA), 1.0, 0);
    /* at its bound: it says so instead of doing nothing */
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, -1, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "lowest"));
    /* from zero, with nothing related to size a step on: 0.01 of its unit
       (0.01 mNm) */
    assert_int_equal(sheet_nudge(s, S_MOTOR_TF, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_MOTOR_TF), 1e-5, 1e-12);
    assert_int_equal(sheet_nudge(s, S_MOTOR_TF, -1, &e), DS_OK);
    /* a count moves by at least 1; a figure not given says so */
    sheet_edit(s, S_SIM_MAX_STEPS, "10", &e);
    assert_int_equal(sheet_nudge(s, S_SIM_MAX_STEPS, +1, &e), DS_OK);
    assert_abs(design_get(&s->d, S_SIM_MAX_STEPS), 11, 0);
    assert_int_equal(sheet_nudge(s, S_MOTOR_VN, +1, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "not given"));
    /* angles step in degrees without drift */
    for (int k = 0; k < 90; k++)
        sheet_nudge(s, S_DEPLOY_LATCH, -1, &e);
    assert_int_equal(sheet_nudge(s, S_DEPLOY_START, -1, &e), DS_OK);
    assert_abs(design_get(&s->d, S_DEPLOY_START) / (UNITS_PI / 180), -1.0, 1e-12);
    /* the model choice cycles */
    assert_int_equal(sheet_nudge(s, S_SIM_MODEL, +1, &e), DS_OK);
    assert_string_equal(s->d.text[S_SIM_MODEL], "full");
    /* and the solver choice, through its own list, both ways */
    assert_string_equal(s->d.text[S_SIM_SOLVER], "auto");
    assert_int_equal(sheet_nudge(s, S_SIM_SOLVER, +1, &e), DS_OK);
    assert_string_equal(s->d.text[S_SIM_SOLVER], "dp45");
    assert_int_equal(sheet_nudge(s, S_SIM_SOLVER, -1, &e), DS_OK);
    assert_int_equal(sheet_nudge(s, S_SIM_SOLVER, -1, &e), DS_OK);
    assert_string_equal(s->d.text[S_SIM_SOLVER], "exact");
    assert_int_equal(sheet_nudge(s, S_SIM_SOLVER, -1, &e), DS_OK);
    assert_string_equal(s->d.text[S_SIM_SOLVER], "rodas4");
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(s->cases[0].run.model.solver, SOLVER_RODAS4);
    sheet_free(s);
}

/* A file that writes a temperature in C gets its temperatures shown,
 * edited and nudged in C (T_K = t_C + 273.15); nudges land on values whose
 * shortest text is the one a user would type (0.707, not
 * 0.7070000000000001). */
static void temperatures_follow_the_files_unit_and_nudges_read_as_typed(void **state)
{
    (void)state;
    static sheet s;
    design d;
    diag e = { "" };
    char path[] = "/tmp/deploysim-sheet-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "%senvironment = { temperature = \"-40 C\"; };\n", DESIGN);
    fclose(f);
    design_init(&d);
    assert_int_equal(design_load(&d, path, &e), DS_OK);
    assert_int_equal(sheet_init(&s, &d, path, &e), DS_OK);
    remove(path);
    assert_string_equal(sheet_unit(&s, S_ENV_T), "C");
    assert_string_equal(sheet_unit(&s, S_MOTOR_TREF), "C");
    char b[64];
    sheet_value_number(&s, S_ENV_T, b, sizeof b);
    assert_string_equal(b, "-40");
    assert_int_equal(sheet_nudge(&s, S_ENV_T, +1, &e), DS_OK);
    sheet_value_number(&s, S_ENV_T, b, sizeof b);
    assert_string_equal(b, "-39");
    assert_abs(design_get(&s.d, S_ENV_T), 273.15 - 39, 1e-12);
    /* a bare number typed on the row is in C */
    assert_int_equal(sheet_edit(&s, S_ENV_T, "85", &e), DS_OK);
    assert_abs(design_get(&s.d, S_ENV_T), 273.15 + 85, 1e-12);
    /* 1 % steps: 0.7 -> 0.707 reads as 0.707; 2.4 mNm/A -> 2.424 */
    assert_int_equal(sheet_edit(&s, S_GEAR_ETA, "0.7", &e), DS_OK);
    assert_int_equal(sheet_nudge(&s, S_GEAR_ETA, +1, &e), DS_OK);
    sheet_value_number(&s, S_GEAR_ETA, b, sizeof b);
    assert_string_equal(b, "0.707");
    assert_int_equal(sheet_nudge(&s, S_GEAR_ETA, -1, &e), DS_OK);
    sheet_value_number(&s, S_GEAR_ETA, b, sizeof b);
    assert_string_equal(b, "0.7"); /* 0.707 / 1.01 */
    sheet_free(&s);
    /* a file in K (or none) stays in K */
    sheet *k = make();
    assert_string_equal(sheet_unit(k, S_ENV_T), "K");
    sheet_free(k);
}

/* / finds rows by key or label, in any case, wrapping round; n goes on. */
static void search_finds_rows_by_key_or_label_and_wraps(void **state)
{
    (void)state;
    sheet *s = make();
    size_t r;
    assert_int_equal(sheet_row_find(s, "INDUCT", 1, &r), 1);
    assert_int_equal(s->rows[r].kind, ROW_SETTING);
    assert_int_equal(s->rows[r].id, S_MOTOR_L);
    /* by key: "gearbox.ratio" */
    assert_int_equal(sheet_row_find(s, "gearbox.ratio", 1, &r), 1);
    assert_int_equal(s->rows[r].id, S_GEAR_N);
    /* by a result's label, and from the last row it wraps to the first match */
    assert_int_equal(sheet_row_find(s, "latch speed", 1, &r), 1);
    assert_int_equal(s->rows[r].kind, ROW_RESULT);
    s->cursor = s->nrows - 1;
    assert_int_equal(sheet_row_find(s, "terminal_res", 1, &r), 1);
    assert_int_equal(s->rows[r].id, S_MOTOR_R);
    /* backwards from the first setting wraps to the last match */
    s->cursor = 1;
    size_t first;
    assert_int_equal(sheet_row_find(s, "temperature", 1, &first), 1);
    assert_int_equal(sheet_row_find(s, "temperature", -1, &r), 1);
    assert_true(r > first);
    assert_int_equal(sheet_row_find(s, "no such row", 1, &r), 0);
    sheet_free(s);
}

/* Undo and redo say what they changed, value and unit. */
static void undo_says_what_it_changed(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    static design before;
    double fam[SHEET_MAX_FAMILY];
    char what[400];
    assert_int_equal(sheet_nudge(s, S_CIRCUIT_REXT, +1, &e), DS_OK);
    before = s->d;
    memcpy(fam, s->family, sizeof fam);
    size_t nf = s->nfamily;
    assert_int_equal(sheet_undo(s), 1);
    sheet_describe_change(s, &before, fam, nf, what, sizeof what);
    assert_string_equal(what, "circuit.external_resistance 51 -> 50 ohm");
    /* the family, and a range as --rext takes it */
    before = s->d;
    memcpy(fam, s->family, sizeof fam);
    nf = s->nfamily;
    assert_int_equal(sheet_set_family(s, "0:50:10", &e), DS_OK);
    assert_int_equal(s->nfamily, 6);
    assert_abs(s->family[5], 50.0, 0);
    sheet_describe_change(s, &before, fam, nf, what, sizeof what);
    assert_string_equal(what, "the R_ext family");
    /* a range of more values than the family holds is refused, saying so */
    assert_int_equal(sheet_set_family(s, "0:100:1", &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "101 values"));
    assert_int_equal(s->nfamily, 6);
    assert_int_equal(sheet_set_family(s, "1:1000*4 ohm", &e), DS_OK);
    assert_int_equal(s->nfamily, 4);
    assert_rel(s->family[3], 1000.0, 1e-12);
    sheet_free(s);
}

/* Gearbox inertia 0 -> 0.1 kg m^2 (half the panel's) was the old step, and
 * nudging down never returned to 0. */
static void nudging_from_zero_steps_by_a_related_size_and_down_reaches_zero(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    /* related inertias: the panel's 0.18 kg m^2 and the rotor's 3.8e-7
     * reflected to the output side (x n^2 = 159^2): the larger is 0.18 */
    assert_int_equal(design_get(&s->d, S_GEAR_J), 0.0);
    assert_int_equal(sheet_nudge(s, S_GEAR_J, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_GEAR_J), 0.01 * 0.18, 1e-12);
    assert_int_equal(sheet_nudge(s, S_GEAR_J, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_GEAR_J), 0.01 * 0.18 * 1.01, 1e-12);
    assert_int_equal(sheet_nudge(s, S_GEAR_J, -1, &e), DS_OK);
    assert_int_equal(sheet_nudge(s, S_GEAR_J, -1, &e), DS_OK);
    assert_abs(design_get(&s->d, S_GEAR_J), 0.0, 0);
    /* motor side: the output side's 0.18 reflected down by n^2 is 7.1e-8
       kg m^2, more than the row's 0.01 gcm^2 (1e-9 kg m^2): that one */
    assert_int_equal(sheet_edit(s, S_MOTOR_J, "0", &e), DS_OK);
    assert_int_equal(sheet_nudge(s, S_MOTOR_J, +1, &e), DS_OK);
    assert_true(0.01 * 0.18 / (159.0 * 159.0) > 1e-9);
    assert_rel(design_get(&s->d, S_MOTOR_J), 1e-9, 1e-12);
    sheet_free(s);
}

/* panel.harness_torque jumped from 0 to 0.104 N m (1 % of the largest
 * torque in the design): it steps by 0.01 N m, the last digit of its unit,
 * and returns to 0; a row whose related value is smaller keeps that step. */
static void nudging_a_zero_row_steps_by_a_hundredth_of_its_unit(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(design_get(&s->d, S_PANEL_HARNESS), 0.0);
    assert_string_equal(settings_table[S_PANEL_HARNESS].display_unit, "N m");
    assert_int_equal(sheet_nudge(s, S_PANEL_HARNESS, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_PANEL_HARNESS), 0.01, 1e-12);
    char v[64];
    sheet_value_number(s, S_PANEL_HARNESS, v, sizeof v);
    assert_string_equal(v, "0.01");
    assert_int_equal(sheet_nudge(s, S_PANEL_HARNESS, -1, &e), DS_OK);
    assert_abs(design_get(&s->d, S_PANEL_HARNESS), 0.0, 0);
    /* the gearbox's friction torque (N m, 0 here): the same 0.01 N m */
    assert_int_equal(sheet_nudge(s, S_GEAR_TF, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_GEAR_TF), 0.01, 1e-12);
    /* the motor's (mNm) would step by 0.01 mNm, but the gearbox's 0.01 N m
       reflected to the motor (/159) is smaller: 1 % of that */
    assert_int_equal(sheet_edit(s, S_MOTOR_TF, "0", &e), DS_OK);
    assert_int_equal(sheet_nudge(s, S_MOTOR_TF, +1, &e), DS_OK);
    assert_rel(design_get(&s->d, S_MOTOR_TF), 0.01 * 0.01 / 159.0, 1e-12);
    sheet_free(s);
}

static void family_accepts_blanks_and_units_and_is_undoable(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_set_family(s, "0 10 20", &e), DS_OK);
    assert_int_equal(s->nfamily, 3);
    assert_abs(s->family[2], 20, 0);
    assert_int_equal(sheet_set_family(s, "5 ohm, 1 kohm 7", &e), DS_OK);
    assert_int_equal(s->nfamily, 3);
    assert_abs(s->family[1], 1000, 0);
    assert_abs(s->family[2], 7, 0);
    assert_true(sheet_undo(s));
    assert_int_equal(s->nfamily, 3);
    assert_abs(s->family[2], 20, 0);
    assert_true(sheet_redo(s));
    assert_abs(s->family[1], 1000, 0);
    sheet_free(s);
}

static void numbers_keep_their_exponent_and_one_precision(void **state)
{
    (void)state;
    char b[32];
    sheet_format_number(8.62493e-5, 0, b, sizeof b);
    assert_string_equal(b, "8.6249e-5");
    sheet_format_number(8.62493e-5, 7, b, sizeof b);
    assert_string_equal(b, "8.62e-5");
    sheet_format_number(1.57749, 0, b, sizeof b);
    assert_string_equal(b, "1.5775");
    sheet_format_number(74.4694, 0, b, sizeof b);
    assert_string_equal(b, "74.469");
    sheet_format_number(NAN, 0, b, sizeof b);
    assert_string_equal(b, "-");
    sheet_format_number(2e6, 0, b, sizeof b);
    assert_string_equal(b, "2e6");
}

static void a_panel_that_stalls_shows_no_latch_energy_and_a_short_time_axis(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char label[64], value[64], unit[16];
    assert_int_equal(sheet_edit(s, S_PANEL_TF, "0.3 N m", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    const model_result *r = &s->cases[0].run.model;
    assert_false(r->deployed);
    for (size_t k = 0; k < s->nrows; k++)
        if (s->rows[k].kind == ROW_RESULT && s->rows[k].id == RES_KE) {
            sheet_row_text(s, &s->rows[k], label, sizeof label, value, sizeof value, unit, sizeof unit);
            assert_string_equal(value, "-");
            assert_string_equal(unit, "J"); /* the same unit as the other energy */
        }
    /* the axis ends shortly after the last run comes to rest, far short of
     * max_time */
    double t_end = sheet_time_axis_end(s, s->ncases);
    double last = 0;
    for (size_t k = 0; k < s->ncases; k++)
        if (s->cases[k].run.model.final_time > last)
            last = s->cases[k].run.model.final_time;
    assert_true(t_end <= 1.06 * last);
    assert_true(t_end < design_get(&s->d, S_SIM_MAX_TIME) / 2);
    sheet_free(s);
}

static void an_underdamped_design_shows_its_period_and_decay_time(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_edit(s, S_CIRCUIT_REXT, "1e6", &e), DS_OK); /* no motor damping */
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    double per, decay;
    assert_true(s->derived.zeta < 1);
    assert_true(sheet_underdamped(s, &per, &decay));
    /* independent: J s^2 + c s + k_s with the derived J_tot and c_tot */
    double J = s->derived.J_tot, c = s->derived.c_tot, k = 0.15;
    double wd = sqrt(k / J - c * c / (4 * J * J));
    assert_rel(per, 2 * UNITS_PI / wd, 1e-12);
    assert_rel(decay, 2 * J / c, 1e-12);
    char label[64], value[64];
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == ROW_DERIVED && s->rows[r].id == DER_TAU_FAST) {
            sheet_row_text(s, &s->rows[r], label, sizeof label, value, sizeof value, NULL, 0);
            assert_non_null(strstr(label, "underdamped"));
        }
    sheet_free(s);
}

static void warnings_include_the_run_and_mark_their_rows(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    /* k_e 2 pi too large: the design warning and the run's energy balance */
    assert_int_equal(sheet_edit(s, S_MOTOR_KE, "100.53 mNm/A", &e), DS_OK);
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    int design_w = 0, energy_w = 0;
    for (size_t k = 0; k < s->warnings.n; k++) {
        design_w |= strstr(s->warnings.msg[k], "back_emf_constant") != NULL;
        energy_w |= strstr(s->warnings.msg[k], "energy balance") != NULL;
    }
    assert_true(design_w);
    assert_true(energy_w);
    for (size_t r = 0; r < s->nrows; r++) {
        const sheet_row *row = &s->rows[r];
        int about = (row->kind == ROW_SETTING && (row->id == S_MOTOR_KE || row->id == S_MOTOR_KT)) ||
                    (row->kind == ROW_RESULT && row->id == RES_EEXT);
        if (about)
            assert_true(s->warned[r]);
        if (row->kind == ROW_SETTING && row->id == S_PANEL_J)
            assert_false(s->warned[r]);
    }
    sheet_free(s);
}

static void row_info_gives_the_full_value_and_its_source(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char buf[512];
    sheet_rerun(s, &e);
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == ROW_SETTING && s->rows[r].id == S_MOTOR_L) {
            sheet_row_info(s, &s->rows[r], buf, sizeof buf);
            assert_non_null(strstr(buf, "= 180 uH"));
            assert_non_null(strstr(buf, " H  ["));  /* and in SI, exactly as stored */
            assert_non_null(strstr(buf, "test.cfg:1"));
            sheet_edit(s, S_MOTOR_L, "181", &e);
            sheet_row_info(s, &s->rows[r], buf, sizeof buf);
            assert_non_null(strstr(buf, "typed"));
        }
    sheet_free(s);
}

/* Hiding the family member equal to R_ext reassigned the others' glyphs. */
static void family_members_keep_their_slots_when_one_equals_r_ext(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_edit(s, S_CIRCUIT_REXT, "10", &e), DS_OK); /* family 0,10,20,30,50 */
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    assert_int_equal(s->ncases, 5);
    assert_int_equal(s->case_slot[0], -1);
    for (size_t k = 1; k < s->ncases; k++)
        assert_abs(s->family[s->case_slot[k]], s->cases[k].r_ext, 0);
    assert_int_equal(s->case_slot[2], 2); /* 20 ohm stays the third member */
    sheet_free(s);
}

static void undo_and_redo_walk_the_history(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    sheet_edit(s, S_CIRCUIT_REXT, "10", &e);
    sheet_edit(s, S_CIRCUIT_REXT, "20", &e);
    sheet_edit(s, S_SPRING_K, "0.3", &e);
    assert_true(sheet_undo(s));
    assert_rel(design_get(&s->d, S_SPRING_K), 0.15, 1e-15);
    assert_true(sheet_undo(s));
    assert_rel(design_get(&s->d, S_CIRCUIT_REXT), 10, 1e-15);
    assert_true(sheet_redo(s));
    assert_rel(design_get(&s->d, S_CIRCUIT_REXT), 20, 1e-15);
    assert_true(sheet_undo(s));
    assert_true(sheet_undo(s));
    assert_false(sheet_undo(s));
    assert_rel(design_get(&s->d, S_CIRCUIT_REXT), 50, 1e-15);
    assert_false(s->modified); /* back where the file was */
    /* a new edit drops the redo history */
    sheet_edit(s, S_CIRCUIT_REXT, "5", &e);
    assert_false(sheet_redo(s));
    sheet_free(s);
}

static void undo_history_is_bounded(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char v[32];
    for (int k = 1; k <= SHEET_UNDO + 20; k++) {
        snprintf(v, sizeof v, "%d", k);
        assert_int_equal(sheet_edit(s, S_CIRCUIT_REXT, v, &e), DS_OK);
    }
    int undone = 0;
    while (sheet_undo(s))
        undone++;
    assert_int_equal(undone, SHEET_UNDO);
    assert_rel(design_get(&s->d, S_CIRCUIT_REXT), 20, 1e-15);
    sheet_free(s);
}

/* The cursor stopped at max_steps: the last rows could not be reached. */
static void cursor_skips_headings_and_reaches_the_last_rows(void **state)
{
    (void)state;
    sheet *s = make();
    assert_int_equal(sheet_current(s), S_MOTOR_NAME);
    sheet_move(s, -5);
    assert_int_equal(sheet_current(s), S_MOTOR_NAME);
    sheet_move(s, S_GEAR_NAME - S_MOTOR_NAME); /* past the motor's rows and the gearbox heading */
    assert_int_equal(sheet_current(s), S_GEAR_NAME);
    assert_true(sheet_on_setting(s));
    sheet_move(s, 1000);
    assert_int_equal(s->cursor, s->nrows - 1);
    assert_true(s->rows[s->cursor].kind != ROW_SETTING && s->rows[s->cursor].kind != ROW_GROUP);
    assert_false(sheet_on_setting(s));
    /* on the way: the derived and result rows */
    int derived = 0, results = 0;
    sheet_move(s, -1000);
    for (int k = 0; k < 200; k++) {
        derived |= s->rows[s->cursor].kind == ROW_DERIVED;
        results |= s->rows[s->cursor].kind == ROW_RESULT;
        sheet_move(s, 1);
    }
    assert_true(derived && results);
    sheet_free(s);
}

static void derived_rows_follow_the_formulas(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    double n = 159, eta = 0.8, R = 4.09 + 50, k = 16e-3;
    assert_rel(s->derived.R_tot, R, 1e-15);
    assert_rel(s->derived.J_tot, 0.18 + n * n * 3.8e-7 / eta, 1e-14);
    assert_rel(s->derived.F_tot, 0.001 + n * n * 3.77e-7 / eta, 1e-14);
    assert_rel(s->derived.c_motor, n * n * k * k / (eta * R), 1e-14);
    assert_rel(s->derived.tau_e, 180e-6 / R, 1e-14);
    char label[64], value[64], unit[32];
    for (size_t r = 0; r < s->nrows; r++) {
        if (s->rows[r].kind == ROW_DERIVED && s->rows[r].id == DER_RTOT) {
            sheet_row_text(s, &s->rows[r], label, sizeof label, value, sizeof value, unit, sizeof unit);
            assert_string_equal(value, "54.09");
            assert_string_equal(unit, "ohm");
        }
    }
    /* an edit changes them on the next rerun, like a spreadsheet */
    sheet_edit(s, S_CIRCUIT_REXT, "0", &e);
    sheet_rerun(s, &e);
    assert_rel(s->derived.R_tot, 4.09, 1e-15);
    sheet_free(s);
}

static void rerun_runs_the_design_and_its_family_without_duplicates(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    /* 50 ohm is the design itself: the family adds 0, 10, 20, 30 */
    assert_int_equal(s->ncases, 5);
    assert_abs(s->cases[0].r_ext, 50, 0);
    for (size_t k = 0; k < s->ncases; k++) {
        assert_int_equal(s->cases[k].status, DS_OK);
        assert_true(s->cases[k].run.model.deployed);
        assert_true(s->cases[k].trace.n > 10);
        /* the trace ends at the latch */
        assert_rel(s->cases[k].trace.theta[s->cases[k].trace.n - 1], UNITS_PI / 2, 1e-9);
    }
    /* lower resistance, slower deployment */
    for (size_t k = 2; k < s->ncases; k++)
        assert_true(s->cases[k].run.model.deploy_time < s->cases[k - 1].run.model.deploy_time);
    assert_int_equal(sheet_set_family(s, "0, 5 ohm,1e3", &e), DS_OK);
    assert_int_equal(s->nfamily, 3);
    assert_int_equal(sheet_set_family(s, "0,-4", &e), DS_ERR_INPUT);
    assert_int_equal(sheet_set_family(s, "0,3 H", &e), DS_ERR_INPUT);
    assert_int_equal(s->nfamily, 3);
    sheet_free(s);
}

static void results_rows_say_latched_or_where_it_rests(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char label[64], value[64];
    sheet_rerun(s, &e);
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == ROW_RESULT && s->rows[r].id == RES_OUTCOME) {
            sheet_row_text(s, &s->rows[r], label, sizeof label, value, sizeof value, NULL, 0);
            assert_string_equal(value, model_outcome_name(OUTCOME_LATCHED));
            assert_int_equal(sheet_edit(s, S_PANEL_TF, "0.3 N m", &e), DS_OK);
            sheet_rerun(s, &e);
            sheet_row_text(s, &s->rows[r], label, sizeof label, value, sizeof value, NULL, 0);
            /* overshoots th_eq = 65.41 deg, sticks: in the screen's 5
             * digits and its degree text (batch mode's is apart) */
            assert_string_equal(value, "rests at 77.205 deg");
            s->deg = "\xc2\xb0";
            sheet_row_text(s, &s->rows[r], label, sizeof label, value, sizeof value, NULL, 0);
            assert_string_equal(value, "rests at 77.205 \xc2\xb0");
            s->deg = NULL;
        }
    sheet_free(s);
}

static void margin_row_shows_both_standards_closed_forms(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    char label[64], value[64], unit[32], want[64];
    int seen = 0;
    assert_int_equal(sheet_edit(s, S_PANEL_TF, "0.02 N m", &e), DS_OK);
    sheet_rerun(s, &e);
    /* spring torque at the latch 0.15 x pi/2; ECSS 0.8 x that / (2 x 3 T_f),
     * NASA that / (3 T_f), each minus 1 */
    double sp = 0.15 * UNITS_PI / 2;
    snprintf(want, sizeof want, "%.3g / %.3g", 0.8 * sp / 0.12 - 1, sp / 0.06 - 1);
    for (size_t r = 0; r < s->nrows; r++)
        if (s->rows[r].kind == ROW_RESULT && s->rows[r].id == RES_MARGIN) {
            sheet_row_text(s, &s->rows[r], label, sizeof label, value, sizeof value, unit, sizeof unit);
            assert_string_equal(label, "motorisation margin");
            assert_string_equal(value, want);
            assert_string_equal(unit, "ECSS/NASA");
            seen = 1;
        }
    assert_true(seen);
    sheet_free(s);
}

static void traces_stay_bounded_for_long_runs(void **state)
{
    (void)state;
    sheet *s = make();
    diag e = { "" };
    /* a panel that creeps for days, sampled on a grid far too fine */
    assert_int_equal(sheet_edit(s, S_GEAR_N, "1000", &e), DS_OK);
    assert_int_equal(sheet_edit(s, S_SIM_MAX_TIME, "1e6 s", &e), DS_OK);
    s->dt = 1e-4;
    assert_int_equal(sheet_rerun(s, &e), DS_OK);
    for (size_t k = 0; k < s->ncases; k++) {
        const run_trace *tr = &s->cases[k].trace;
        assert_int_equal(s->cases[k].status, DS_OK);
        assert_true(tr->n >= 2 && tr->n <= RUN_TRACE_MAX + 1);
        assert_true(tr->cap <= RUN_TRACE_MAX + 1);
        for (size_t j = 1; j < tr->n; j++)
            assert_true(tr->t[j] > tr->t[j - 1]);
        assert_abs(tr->t[tr->n - 1], s->cases[k].run.model.final_time, 0);
    }
    sheet_free(s);
}

/* A name the user typed in CJK (2 cells a character) is fitted in
 * terminal cells: cut between characters with a final '~', never inside a
 * character (valid UTF-8), never wider than the column. */
static void a_wide_character_text_value_is_cut_in_cells(void **state)
{
    (void)state;
    if (!setlocale(LC_CTYPE, "C.UTF-8") && !setlocale(LC_CTYPE, "en_US.UTF-8"))
        fail_msg("no UTF-8 locale to test wcwidth in");
    sheet *s = make();
    diag e = { "" };
    /* U+592A U+967D U+30D1 U+30CD U+30EB: 5 wide characters, 10 cells, 15 bytes */
    const char *name = "\xE5\xA4\xAA\xE9\x99\xBD\xE3\x83\x91\xE3\x83\x8D\xE3\x83\xAB";
    assert_int_equal(sheet_edit(s, S_MOTOR_NAME, name, &e), DS_OK);
    size_t r = 0;
    while (r < s->nrows && !(s->rows[r].kind == ROW_SETTING && s->rows[r].id == S_MOTOR_NAME))
        r++;
    assert_true(r < s->nrows);
    char v[128];
    for (int w = 2; w <= 12; w++) {
        sheet_row_value_fit(s, &s->rows[r], w, v, sizeof v);
        assert_int_equal(utf8_valid_prefix(v), strlen(v));
        assert_true(utf8_cells(v, strlen(v)) <= w);
        if (w >= 10) {
            assert_string_equal(v, name); /* it fits whole */
        } else {
            /* as many whole characters as leave a cell for the '~' */
            size_t chars = (size_t)(w - 1) / 2;
            assert_int_equal(strlen(v), chars * 3 + 1);
            assert_memory_equal(v, name, chars * 3);
            assert_int_equal(v[chars * 3], '~');
        }
    }
    setlocale(LC_CTYPE, "C");
    sheet_free(s);
}

/* Issue 27, item 4: a file another writer changed is told by its bytes,
 * and reading it again is one undo step that takes its cases too. */
static void a_file_changed_on_disk_is_told_and_reloaded_as_one_undo_step(void **state)
{
    (void)state;
    static sheet s;
    design d, d2;
    diag e = { "" };
    char path[] = "/tmp/deploysim-test-sheet-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(DESIGN, f);
    fclose(f);
    design_init(&d);
    assert_int_equal(design_load(&d, path, &e), DS_OK);
    assert_int_equal(sheet_init(&s, &d, path, &e), DS_OK);
    assert_int_equal(sheet_file_changed(&s), 0);
    /* another writer: 50 -> 53 ohm, and a case */
    f = fopen(path, "w");
    char *text = strdup(DESIGN), *at = strstr(text, "\"50 ohm\"");
    at[2] = '3';
    fputs(text, f);
    fputs("cases = { cold = { environment = { temperature = \"-40 C\"; }; }; };\n", f);
    fclose(f);
    free(text);
    assert_int_equal(sheet_file_changed(&s), 1);
    design_init(&d2);
    assert_int_equal(design_load(&d2, path, &e), DS_OK);
    assert_int_equal(sheet_reload(&s, &d2, &e), DS_OK);
    assert_int_equal(sheet_file_changed(&s), 0);
    assert_int_equal(s.modified, 0);
    assert_rel(design_get(&s.d, S_CIRCUIT_REXT), 53.0, 0);
    assert_int_equal(s.d.ncases, 1);
    assert_int_equal(sheet_undo(&s), 1);
    assert_rel(design_get(&s.d, S_CIRCUIT_REXT), 50.0, 0);
    assert_int_equal(s.d.ncases, 0);
    sheet_free(&s);
    remove(path);
}


/* A nudge sets the number itself (issue 32, item 6): every numeric key of
 * the design that steps by 1 % lands within rounding of v * 1.01^steps, on
 * a value that reads as typed (12 digits give it back) or on the bound or
 * the exact step where that could not be, given by "the sheet", and the
 * rest of the design is untouched. */
static void every_percent_nudge_sets_the_stepped_number_as_given(void **state)
{
    (void)state;
    int tried = 0;
    for (int id = 0; id < S_COUNT; id++) {
        const settings_info *in = &settings_table[id];
        if ((in->type != SET_REAL) || in->dim == DIM_ANGLE || in->dim == DIM_TEMPERATURE || id == S_CIRCUIT_REXT)
            continue;
        for (int steps = -1; steps <= 10; steps += 11) {
            sheet *s = make();
            design before = s->d;
            double v = design_get(&s->d, (settings_id)id);
            diag e = { "" };
            if (!isfinite(v) || v == 0.0 || sheet_nudge(s, (settings_id)id, steps, &e) != DS_OK) {
                sheet_free(s);
                continue;
            }
            double w = design_get(&s->d, (settings_id)id), want = v * pow(1.01, steps);
            char twelve[32];
            snprintf(twelve, sizeof twelve, "%.12g", w);
            int typed_back = strtod(twelve, NULL) == w;
            int bound = w == in->max || w == in->min || w == want;
            if (!(typed_back || bound) || !(w == in->max || w == in->min || fabs(w / want - 1.0) < 1e-11))
                fail_msg("%s.%s: %.17g stepped %d to %.17g (want %.17g)", in->group, in->name, v, steps, w, want);
            assert_true(s->d.given[id]);
            assert_string_equal(s->d.origin[id], "the sheet");
            for (int k = 0; k < S_COUNT; k++)
                if (k != id && !(before.num[k] == s->d.num[k] || (isnan(before.num[k]) && isnan(s->d.num[k]))))
                    fail_msg("nudging %s.%s changed key %d", in->group, in->name, k);
            tried++;
            sheet_free(s);
        }
    }
    assert_true(tried >= 20);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(edit_with_a_unit_converts_to_si),
        cmocka_unit_test(every_percent_nudge_sets_the_stepped_number_as_given),
        cmocka_unit_test(temperatures_follow_the_files_unit_and_nudges_read_as_typed),
        cmocka_unit_test(search_finds_rows_by_key_or_label_and_wraps),
        cmocka_unit_test(undo_says_what_it_changed),
        cmocka_unit_test(a_bad_entry_keeps_the_old_value_and_says_why),
        cmocka_unit_test(nudging_steps_r_ext_by_an_ohm_and_values_by_a_percent),
        cmocka_unit_test(undo_and_redo_walk_the_history),
        cmocka_unit_test(undo_history_is_bounded),
        cmocka_unit_test(cursor_skips_headings_and_reaches_the_last_rows),
        cmocka_unit_test(nudging_from_zero_steps_by_a_related_size_and_down_reaches_zero),
        cmocka_unit_test(nudging_a_zero_row_steps_by_a_hundredth_of_its_unit),
        cmocka_unit_test(a_wide_character_text_value_is_cut_in_cells),
        cmocka_unit_test(family_accepts_blanks_and_units_and_is_undoable),
        cmocka_unit_test(numbers_keep_their_exponent_and_one_precision),
        cmocka_unit_test(a_panel_that_stalls_shows_no_latch_energy_and_a_short_time_axis),
        cmocka_unit_test(an_underdamped_design_shows_its_period_and_decay_time),
        cmocka_unit_test(warnings_include_the_run_and_mark_their_rows),
        cmocka_unit_test(row_info_gives_the_full_value_and_its_source),
        cmocka_unit_test(family_members_keep_their_slots_when_one_equals_r_ext),
        cmocka_unit_test(derived_rows_follow_the_formulas),
        cmocka_unit_test(rerun_runs_the_design_and_its_family_without_duplicates),
        cmocka_unit_test(results_rows_say_latched_or_where_it_rests),
        cmocka_unit_test(traces_stay_bounded_for_long_runs),
        cmocka_unit_test(margin_row_shows_both_standards_closed_forms),
        cmocka_unit_test(a_file_changed_on_disk_is_told_and_reloaded_as_one_undo_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
