/* SPDX-License-Identifier: MIT */
/* ui_cases: the screen's keys for cases and tolerances: C switches the
 * family overlay between the R_ext values and the design's named cases
 * (the same glyphs and legend), W runs the worst case and a quick Monte
 * Carlo of the current design into the results section's table on a
 * thread of its own (ui_job.h), with progress on the status line while the
 * screen stays live; Esc stops it, keeping what is done. */
#include "ui_cases.h"

#include "ui_job.h"

unsigned ui_cases_key_overlay(ui_app *app, int key)
{
    (void)key;
    if (!app->sh.family_cases && app->sh.d.ncases == 0) {
        ui_app_set_message(app, 1, "the design has no named cases (cases = { cold = { ... }; }; in the file)");
        return UI_REDRAW;
    }
    app->sh.family_cases = !app->sh.family_cases;
    ui_app_set_message(app, 0, app->sh.family_cases ? "overlay: nominal and the named cases at the present R_ext"
                                                 : "overlay: the R_ext family");
    return UI_RERUN;
}

unsigned ui_cases_key_tolerance(ui_app *app, int key)
{
    (void)key;
    return ui_job_tol_start(app); /* on the worker thread (ui_job.h) */
}
