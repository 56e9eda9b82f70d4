/* SPDX-License-Identifier: MIT */
/* test_ui_log: the screen's message log keeps every message of the session
 * (the newest UI_APP_LOG_MAX), in order, and logs each warning once. */
#include "testutil.h"

#include <string.h>

#include "ui_keys.h"

static ui_app app; /* large: off the stack */

static void the_log_keeps_messages_in_order_and_drops_the_oldest(void **state)
{
    (void)state;
    memset(&app, 0, sizeof app);
    ui_app_set_message(&app, 0, "first");
    ui_app_set_message(&app, 1, "second");
    assert_int_equal(app.log_n, 2);
    assert_string_equal(ui_app_log_entry(&app, 0), "first");
    assert_string_equal(ui_app_log_entry(&app, 1), "error: second");
    for (int k = 0; k < UI_APP_LOG_MAX + 5; k++)
        ui_app_set_message(&app, 0, "m%d", k);
    assert_int_equal(app.log_n, UI_APP_LOG_MAX);
    assert_int_equal(app.log_total, UI_APP_LOG_MAX + 7);
    char want[32];
    snprintf(want, sizeof want, "m%d", 5);
    assert_string_equal(ui_app_log_entry(&app, 0), want);
    snprintf(want, sizeof want, "m%d", UI_APP_LOG_MAX + 4);
    assert_string_equal(ui_app_log_entry(&app, UI_APP_LOG_MAX - 1), want);
    /* a long message is kept whole */
    char longm[900];
    memset(longm, 'x', sizeof longm - 1);
    longm[sizeof longm - 1] = '\0';
    ui_app_set_message(&app, 0, "%s", longm);
    assert_true(strlen(ui_app_log_entry(&app, UI_APP_LOG_MAX - 1)) >= 500);
}

static void each_warning_is_logged_once(void **state)
{
    (void)state;
    memset(&app, 0, sizeof app);
    diag_warn(&app.sh.warnings, "k_e is not k_t");
    ui_app_log_new_warnings(&app);
    ui_app_log_new_warnings(&app); /* the same batch again: nothing new */
    assert_int_equal(app.log_n, 1);
    assert_string_equal(ui_app_log_entry(&app, 0), "warning: k_e is not k_t");
    diag_warn(&app.sh.warnings, "the energy balance is off");
    ui_app_log_new_warnings(&app);
    assert_int_equal(app.log_n, 2);
    assert_string_equal(ui_app_log_entry(&app, 1), "warning: the energy balance is off");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(the_log_keeps_messages_in_order_and_drops_the_oldest),
        cmocka_unit_test(each_warning_is_logged_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
