/* SPDX-License-Identifier: MIT */
/* ui_app: the screen's state, its status line message and log (see
 * include/ui_app.h). */
#include "ui_app.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

static void log_add(ui_app *app, const char *text)
{
    size_t slot = app->log_total % UI_APP_LOG_MAX;
    snprintf(app->log[slot], sizeof app->log[slot], "%s", text);
    app->log_total++;
    if (app->log_n < UI_APP_LOG_MAX)
        app->log_n++;
}

const char *ui_app_log_entry(const ui_app *app, size_t i)
{
    size_t first = app->log_total - app->log_n;
    return app->log[(first + i) % UI_APP_LOG_MAX];
}

void ui_app_set_message(ui_app *app, int is_error, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(app->message, sizeof app->message, fmt, ap);
    va_end(ap);
    app->message_is_error = is_error;
    char entry[UI_APP_LOG_LEN];
    snprintf(entry, sizeof entry, "%s%s", is_error ? "error: " : "", app->message);
    log_add(app, entry);
}

static void log_new(ui_app *app, const diag_warnings *w, const diag_warnings *before, const char *what)
{
    for (size_t k = 0; k < w->n; k++) {
        int seen = 0;
        for (size_t j = 0; j < before->n && !seen; j++)
            seen = strcmp(before->msg[j], w->msg[k]) == 0;
        if (!seen) {
            char entry[UI_APP_LOG_LEN];
            snprintf(entry, sizeof entry, "%s: %s", what, w->msg[k]);
            log_add(app, entry);
        }
    }
}

void ui_app_log_new_warnings(ui_app *app)
{
    log_new(app, &app->sh.warnings, &app->logged, "warning");
    log_new(app, &app->sh.family_warnings, &app->logged_family, "warning (family)");
    app->logged = app->sh.warnings;
    app->logged_family = app->sh.family_warnings;
}

void ui_app_log_warnings(ui_app *app, const diag_warnings *w, const char *what)
{
    static const diag_warnings none;
    log_new(app, w, &none, what);
}
