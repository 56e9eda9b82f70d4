/* SPDX-License-Identifier: MIT */
/* test_ui_tornado: the screen's tornado view without a terminal: its data
 * (sheet_sens: batch mode's sens_run on the nominal case, every numeric key
 * at +-10 % without tolerances, a stop keeping the keys done, the
 * quantities cycled) and its grid (ui_tornado: the keys by swing, each
 * bar's glyphs on the side of its end, the end values beside them, the
 * outcome-change words, ASCII, narrow and too small grids). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "design_read.h"
#include "plot.h"
#include "sheet.h"
#include "sheet_sens.h"
#include "tolerance.h"
#include "ui_tornado.h"

static design g_d;
static sheet_sens g_t;

static void load(const char *path)
{
    diag e = { "" };
    design_init(&g_d);
    if (design_load(&g_d, path, &e) != DS_OK)
        fail_msg("%s: %s", path, e.msg);
}

/* Row Y of grid G as text. */
static void row_text(const plot_grid *g, int y, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = '\0';
    for (int x = 0; x < g->width; x++) {
        const char *c = plot_grid_cell(g, x, y)->glyph;
        if (n + strlen(c) + 1 >= len)
            break;
        strcpy(buf + n, c);
        n += strlen(c);
    }
}

/* The grid's row that starts with NAME, or -1. */
static int row_of(const plot_grid *g, const char *name)
{
    char row[2048];
    for (int y = 0; y < g->height; y++) {
        row_text(g, y, row, sizeof row);
        if (strncmp(row, name, strlen(name)) == 0 && row[strlen(name)] == ' ')
            return y;
    }
    return -1;
}

static int contains(const plot_grid *g, int y, const char *what)
{
    char row[2048];
    row_text(g, y, row, sizeof row);
    return strstr(row, what) != NULL;
}

static void the_data_are_batch_modes_numbers(void **state)
{
    (void)state;
    diag e = { "" };
    static design dc;
    static sens_result want;
    load("configs/cases-example.cfg");
    assert_int_equal(sheet_sens_run(&g_t, &g_d, NULL, NULL, &e), DS_OK);
    assert_true(g_t.valid);
    assert_false(g_t.stopped || g_t.failed || g_t.r.all);
    assert_int_equal(g_t.r.nkeys, 4);
    assert_int_equal(g_t.total, 4);
    /* --batch --sensitivity's computation: the nominal case, sens_run */
    assert_int_equal(tol_case_design(&g_d, 0, &dc, &e), DS_OK);
    assert_int_equal(sens_run(&dc, 0, 0.0, NULL, NULL, &want, &e), DS_OK);
    for (size_t k = 0; k < want.nkeys; k++)
        for (int q = 0; q < SENS_Q_COUNT; q++) {
            assert_memory_equal(&g_t.r.k[k].low.y[q], &want.k[k].low.y[q], sizeof(double));
            assert_memory_equal(&g_t.r.k[k].high.y[q], &want.k[k].high.y[q], sizeof(double));
        }
    char what[300];
    sheet_sens_describe(&g_t, what, sizeof what);
    assert_string_equal(what, "4 toleranced keys, each at the ends of its band, the others nominal");
}

static void the_quantity_cycles_over_the_reported_ones(void **state)
{
    (void)state;
    const sens_result *r = &g_t.r; /* a rigid latch, no margins */
    assert_false(r->reported[SENS_Q_LATCH_TORQUE]);
    assert_int_equal(sheet_sens_next_quantity(r, SENS_Q_DEPLOY_TIME, +1), SENS_Q_LATCH_SPEED);
    assert_int_equal(sheet_sens_next_quantity(r, SENS_Q_DEPLOY_TIME, -1), SENS_Q_LATCH_ENERGY);
    assert_int_equal(sheet_sens_next_quantity(r, SENS_Q_LATCH_ENERGY, +1), SENS_Q_DEPLOY_TIME);
    assert_int_equal(sheet_sens_quantity(r, SENS_Q_LATCH_TORQUE), SENS_Q_DEPLOY_TIME);
    assert_int_equal(sheet_sens_quantity(r, SENS_Q_PEAK_CURRENT), SENS_Q_PEAK_CURRENT);
    assert_string_equal(sheet_sens_quantity_words(SENS_Q_MARGIN_ECSS), "ECSS margin");
}

static void the_bars_are_sorted_with_their_end_values_beside_them(void **state)
{
    (void)state;
    plot_grid g = { 0, 0, NULL };
    ui_tornado_state st = { 1, NULL, 1, 0 };
    assert_int_equal(plot_grid_init(&g, 110, 30), PLOT_OK);
    assert_int_equal(ui_tornado_render(&g_t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_OK);
    assert_true(contains(&g, 0, "tornado of deploy time [s]: nominal 1.5777 s at R_ext 50"));
    assert_true(contains(&g, 2, "[deploy time]"));
    /* largest swing first, as --sensitivity sorts them */
    const char *order[4] = { "spring.stiffness", "gearbox.backdrive_efficiency", "panel.inertia",
                             "motor.terminal_resistance" };
    for (int k = 0; k < 4; k++)
        assert_int_equal(row_of(&g, order[k]), 5 + k);
    /* spring.stiffness: 1.6919 s at its low end (right of the nominal,
       the low end's glyph), 1.4825 s at its high end (left, solid) */
    int y = 5;
    assert_true(contains(&g, y, "1.4825 \xe2\x96\x88"));
    assert_true(contains(&g, y, "\xe2\x94\x82\xe2\x96\x91"));
    assert_true(contains(&g, y, "\xe2\x96\x91 1.6919"));
    assert_true(contains(&g, y, "0.20946"));
    assert_true(contains(&g, y, "-0.65798"));
    /* the legend says which glyph is which end */
    assert_true(contains(&g, 28, "\xe2\x96\x91 the key at its low end  \xe2\x96\x88 at its high end"));
    /* latch speed: 68.029 at the low end, left of the nominal */
    assert_int_equal(ui_tornado_render(&g_t, SENS_Q_LATCH_SPEED, &st, &g), PLOT_OK);
    assert_true(contains(&g, 0, "latch speed [\xc2\xb0/s]"));
    assert_true(contains(&g, 5, "68.029 \xe2\x96\x91"));
    assert_true(contains(&g, 5, "\xe2\x96\x88 80.602"));
    plot_grid_free(&g);
}

static void an_outcome_change_is_said_in_words_and_sorted_first(void **state)
{
    (void)state;
    static sheet_sens t;
    plot_grid g = { 0, 0, NULL };
    ui_tornado_state st = { 1, NULL, 0, 0 };
    t = g_t;
    sens_key *k = NULL;
    for (size_t j = 0; j < t.r.nkeys; j++) {
        char name[96];
        if (!strcmp(design_key_name(t.r.k[j].key, name), "motor.terminal_resistance"))
            k = &t.r.k[j];
    }
    assert_non_null(k);
    k->high.outcome = OUTCOME_RESTS;
    k->high.deployed = 0;
    k->high.y[SENS_Q_DEPLOY_TIME] = NAN;
    assert_int_equal(plot_grid_init(&g, 110, 30), PLOT_OK);
    assert_int_equal(ui_tornado_render(&t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_OK);
    assert_int_equal(row_of(&g, "motor.terminal_resistance"), 5);
    assert_true(contains(&g, 5, "the outcome changes: latched at key_low but rests at key_high"));
    /* ASCII: no byte above 0x7f anywhere */
    char row[2048];
    for (int y = 0; y < g.height; y++) {
        row_text(&g, y, row, sizeof row);
        for (const char *c = row; *c; c++)
            assert_true((unsigned char)*c < 0x80);
    }
    assert_true(contains(&g, 6, "1.4825 ####"));
    plot_grid_free(&g);
}

static void states_narrow_and_small_grids(void **state)
{
    (void)state;
    plot_grid g = { 0, 0, NULL };
    ui_tornado_state st = { 0, "2 of 4 keys", 1, 0 };
    assert_int_equal(plot_grid_init(&g, 60, 14), PLOT_OK);
    assert_int_equal(ui_tornado_render(&g_t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_OK);
    assert_true(contains(&g, 3, "recomputing for the change (2 of 4 keys)"));
    assert_false(contains(&g, 4, "elasticity"));
    /* 7 rows of keys: all 4 shown, nothing below */
    assert_int_equal(ui_tornado_rows(&g), 7);
    assert_int_equal(row_of(&g, "motor.terminal_resi~") >= 0 || row_of(&g, "motor.terminal_resistance") >= 0, 1);
    plot_grid_free(&g);
    /* too few rows for every key: the rest is said, and scrolls */
    assert_int_equal(plot_grid_init(&g, 80, 9), PLOT_OK);
    st.current = 1;
    st.busy = NULL;
    assert_int_equal(ui_tornado_render(&g_t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_OK);
    assert_true(contains(&g, 8, "2 more keys below"));
    st.top = 2;
    assert_int_equal(ui_tornado_render(&g_t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_OK);
    assert_int_equal(row_of(&g, "panel.inertia"), 5);
    assert_true(contains(&g, 8, "2 larger swings above"));
    plot_grid_free(&g);
    assert_int_equal(plot_grid_init(&g, 30, 5), PLOT_OK);
    assert_int_equal(ui_tornado_render(&g_t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_ERR_TOO_SMALL);
    plot_grid_free(&g);
}

static int stop_after_two(size_t done, size_t total, void *user)
{
    (void)total;
    (void)user;
    return done >= 2;
}

static void a_stop_keeps_the_keys_done(void **state)
{
    (void)state;
    static sheet_sens t;
    diag e = { "" };
    plot_grid g = { 0, 0, NULL };
    ui_tornado_state st = { 1, NULL, 1, 0 };
    assert_int_equal(sheet_sens_run(&t, &g_d, stop_after_two, NULL, &e), DS_ERR_INTERRUPTED);
    assert_true(t.valid && t.stopped && !t.failed);
    assert_int_equal(t.r.nkeys, 2);
    assert_int_equal(t.total, 4);
    assert_int_equal(plot_grid_init(&g, 110, 30), PLOT_OK);
    assert_int_equal(ui_tornado_render(&t, SENS_Q_DEPLOY_TIME, &st, &g), PLOT_OK);
    assert_true(contains(&g, 3, "stopped after 2 of 4 keys"));
    plot_grid_free(&g);
}

static void without_tolerances_every_numeric_key_at_10_percent(void **state)
{
    (void)state;
    static sheet_sens t;
    static sens_result want;
    diag e = { "" };
    char what[300];
    load("configs/default.cfg");
    assert_int_equal(g_d.ntol, 0);
    assert_int_equal(sheet_sens_run(&t, &g_d, NULL, NULL, &e), DS_OK);
    assert_true(t.r.all);
    assert_true(t.r.fraction == 0.10);
    assert_int_equal(sens_run(&g_d, 1, 0.10, NULL, NULL, &want, &e), DS_OK);
    assert_int_equal(t.r.nkeys, want.nkeys);
    assert_true(t.r.nkeys > 10);
    sheet_sens_describe(&t, what, sizeof what);
    assert_non_null(strstr(what, "no tolerances in the design"));
    assert_non_null(strstr(what, "-10 % and +10 %"));
    assert_non_null(strstr(what, "(as --sensitivity-all 10%)"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_data_are_batch_modes_numbers),
        cmocka_unit_test(the_quantity_cycles_over_the_reported_ones),
        cmocka_unit_test(the_bars_are_sorted_with_their_end_values_beside_them),
        cmocka_unit_test(an_outcome_change_is_said_in_words_and_sorted_first),
        cmocka_unit_test(states_narrow_and_small_grids),
        cmocka_unit_test(a_stop_keeps_the_keys_done),
        cmocka_unit_test(without_tolerances_every_numeric_key_at_10_percent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
