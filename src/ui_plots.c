/* SPDX-License-Identifier: MIT */
/* ui_plots: the plots beside the sheet (see include/ui_plots.h). */
#include "ui_plots.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "margin.h"
#include "ui_job.h"
#include "ui_paint.h"
#include "ui_sweep.h"
#include "units.h"

typedef enum { PLOT_THETA, PLOT_OMEGA, PLOT_CURRENT } plot_kind;

/* The time axis the plots show: 0 .. shortly after the last run ends (the
 * current design's only when zoomed). */
static double plot_t_end(const ui_app *app)
{
    return sheet_time_axis_end(&app->sh, app->zoom ? 1 : app->sh.ncases);
}

/* Zoomed on a design with a compliant latch (issue 18): the impact's own
 * window, a quarter contact period before the first contact to 25 periods
 * after it (or the run's end); 0 otherwise. */
static int impact_window(const ui_app *app, double *t0, double *t1)
{
    const sheet *s = &app->sh;
    if (!app->zoom || s->ncases == 0 || s->cases[0].status != DS_OK || !s->cases[0].run.model.latch_compliant
        || !s->cases[0].run.model.deployed)
        return 0;
    const model_result *r = &s->cases[0].run.model;
    /* the design's parameters as the rerun derived them (the contact's
     * period does not depend on R_ext) */
    double T = model_latch_period(&s->params);
    *t0 = r->deploy_time - 0.25 * T;
    *t1 = fmin(r->final_time, r->deploy_time + 25 * T);
    return *t1 > *t0;
}

/* The current design's state at time T, interpolated in its trace. */
int ui_plots_trace_at(const run_trace *tr, double t, double *th, double *om, double *cur)
{
    if (tr->n == 0)
        return 0;
    size_t i = 0;
    while (i + 1 < tr->n && tr->t[i + 1] < t)
        i++;
    if (i + 1 >= tr->n || t <= tr->t[0]) {
        size_t j = t <= tr->t[0] ? 0 : tr->n - 1;
        *th = tr->theta[j], *om = tr->omega[j], *cur = tr->current[j];
        return t <= tr->t[tr->n - 1] + 1e-12;
    }
    double f = (t - tr->t[i]) / (tr->t[i + 1] - tr->t[i]);
    *th = tr->theta[i] + f * (tr->theta[i + 1] - tr->theta[i]);
    *om = tr->omega[i] + f * (tr->omega[i + 1] - tr->omega[i]);
    *cur = tr->current[i] + f * (tr->current[i + 1] - tr->current[i]);
    return 1;
}

void ui_plots_draw(ui_app *app, int y0, int x0, int h, int w)
{
    sheet *s = &app->sh;
    if (s->sweep.enabled) {
        plot_grid sg = { 0, 0, NULL };
        char busy[64];
        ui_job_sweep_progress(app, busy, sizeof busy);
        if (plot_grid_init(&sg, w, h) == PLOT_OK &&
            ui_sweep_render(&app->sh, app->utf8, app->braille, busy, &sg) == PLOT_OK)
            ui_paint_grid(&sg, y0, x0, 0);
        plot_grid_free(&sg);
        return;
    }
    size_t n = s->ncases;
    int nplots = app->show_current ? 3 : 2;
    plot_grid g = { 0, 0, NULL };
    plot_series series[3][1 + SHEET_MAX_FAMILY];
    double *ybuf[3][1 + SHEET_MAX_FAMILY] = { { 0 } };
    char labels[1 + SHEET_MAX_FAMILY][48];
    int slots[1 + SHEET_MAX_FAMILY];
    double marks[1 + SHEET_MAX_FAMILY];
    double t_end = plot_t_end(app), t_start = 0.0;
    int impact = impact_window(app, &t_start, &t_end);
    if (w < PLOT_MIN_W || h < PLOT_MIN_H * nplots)
        nplots = 2;
    if (plot_grid_init(&g, w, h) != PLOT_OK)
        return;
    /* each plot's series, in display units, once for both passes; up to
     * the end of the time axis (so that the y range fits what is shown) */
    for (size_t k = 0; k < n; k++) {
        char r[32];
        sheet_format_number(s->cases[k].r_ext, 0, r, sizeof r);
        if (s->family_cases)
            snprintf(labels[k], sizeof labels[k], "%s", s->case_label[k]);
        else
            snprintf(labels[k], sizeof labels[k], "%s %s", r, ui_paint_glyphs(app)->ohm);
        slots[k] = s->case_slot[k];
        const run_case *c = &s->cases[k];
        marks[k] = c->status == DS_OK && c->run.model.deployed ? c->run.model.deploy_time : NAN;
    }
    for (int pk = 0; pk < nplots; pk++) {
        for (size_t k = 0; k < n; k++) {
            const run_case *c = &s->cases[k];
            size_t m = c->status == DS_OK ? c->trace.n : 0;
            size_t shown = 0, first = 0;
            while (impact && first + 1 < m && c->trace.t[first + 1] < t_start)
                first++; /* the impact's window: from its start */
            while (shown < m && c->trace.t[shown] <= t_end)
                shown++;
            if (shown < m)
                shown++; /* one more: the line runs to the edge */
            m = shown > first ? shown - first : 0;
            const double *src = pk == PLOT_THETA ? c->trace.theta
                              : pk == PLOT_OMEGA ? c->trace.omega : c->trace.current;
            double scale = pk == PLOT_CURRENT ? 1.0 : 1.0 / UNITS_DEG;
            if (m > 0 && (ybuf[pk][k] = malloc(m * sizeof(double))) == NULL)
                m = 0;
            for (size_t i = 0; i < m; i++)
                ybuf[pk][k][i] = src[first + i] * scale;
            series[pk][k] = (plot_series){ m ? c->trace.t + first : NULL, ybuf[pk][k], m, labels[k], k == 0 };
        }
    }
    const model_result *r0 = &s->cases[0].run.model;
    int latched = n > 0 && s->cases[0].status == DS_OK && r0->deployed;
    /* render twice: the second pass aligns the stacked plots' data areas */
    int label_w = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int pk = 0; pk < nplots; pk++) {
            int py = pk * h / nplots, ph = (pk + 1) * h / nplots - py;
            plot_spec sp = plot_spec_default();
            char yt[96], ref[48];
            if (pk == PLOT_THETA) {
                snprintf(yt, sizeof yt, "theta [%s]%s%s", ui_paint_glyphs(app)->deg,
                         impact ? "  (the impact: z)" : app->zoom ? "  (zoom: z)" : "",
                         ui_paint_stale(app) ? "  (" UI_PAINT_STALE_TAG ")" : "");
                sp.has_ref = 1;
                sp.ref_y = design_get(&s->d, S_DEPLOY_LATCH) / UNITS_DEG;
                char lv[32];
                ui_paint_num(lv, sizeof lv, sp.ref_y);
                snprintf(ref, sizeof ref, "latch %s%s", lv, ui_paint_glyphs(app)->deg);
                sp.ref_label = ref;
                sp.legend = 1;
            } else if (pk == PLOT_OMEGA) {
                snprintf(yt, sizeof yt, "omega [%s]", ui_paint_glyphs(app)->deg_s);
                sp.legend = 0;
            } else {
                snprintf(yt, sizeof yt, "current [A]");
                sp.legend = 0;
            }
            sp.auto_x = 0;
            sp.x_min = t_start;
            sp.x_max = t_end;
            sp.slots = slots;
            sp.has_mark = latched;
            sp.mark_x = latched ? r0->deploy_time : 0.0;
            sp.axis_marks = marks;
            sp.y_from_current = app->zoom; /* zoomed: the current design fills the plot */
            sp.has_cursor = app->cursor_on;
            sp.cursor_x = app->cursor_t;
            sp.y_title = yt;
            sp.show_x_labels = (pk == nplots - 1);
            sp.x_title = (pk == nplots - 1) ? "t [s]" : NULL;
            sp.y_label_width = label_w;
            plot_layout lay;
            int rc = plot_render(&g, 0, py, w, ph, &sp, series[pk], n,
                                 app->braille ? PLOT_GLYPHS_BRAILLE : PLOT_GLYPHS_ASCII, &lay);
            if (rc == PLOT_OK && lay.label_w > label_w)
                label_w = lay.label_w;
        }
    }
    ui_paint_grid(&g, y0, x0, ui_paint_stale(app));
    for (int pk = 0; pk < 3; pk++)
        for (size_t k = 0; k < n; k++)
            free(ybuf[pk][k]);
    plot_grid_free(&g);
}

/* The motorisation margins (margin.h) over the travel, both standards, with
 * the line at 0: what the M key shows in place of theta(t) and omega(t). */
#define MARGIN_SAMPLES 91

void ui_plots_margins(ui_app *app, int y0, int x0, int h, int w)
{
    const sheet *s = &app->sh;
    margin_inputs in;
    double th[MARGIN_SAMPLES], me[MARGIN_SAMPLES], mn[MARGIN_SAMPLES];
    plot_grid g = { 0, 0, NULL };
    margin_inputs_from_design(&s->d, &in);
    int finite = 1;
    margin_curve(&in, MARGIN_SAMPLES, th, me, mn);
    for (int k = 0; k < MARGIN_SAMPLES; k++) {
        th[k] /= UNITS_DEG;
        finite &= isfinite(me[k]) && isfinite(mn[k]);
    }
    if (!finite) {
        attrset(ui_paint_attr(UI_PAINT_RESULT));
        ui_paint_clipped(y0 + 1, x0, w, " motorisation margins: infinite (no resistive torque)");
        ui_paint_clipped(y0 + 2, x0, w, " M: back to the plots of theta(t) and omega(t)");
        attrset(A_NORMAL);
        return;
    }
    if (plot_grid_init(&g, w, h) != PLOT_OK)
        return;
    plot_series ser[2] = { { th, me, MARGIN_SAMPLES, "ECSS-E-ST-33-01C", 1 },
                           { th, mn, MARGIN_SAMPLES, "NASA-STD-5017B", 0 } };
    plot_spec sp = plot_spec_default();
    char title[96], xt[32];
    snprintf(title, sizeof title, "motorisation margin, %s factors", margin_factors_name(in.factors));
    snprintf(xt, sizeof xt, "theta [%s]", ui_paint_glyphs(app)->deg);
    sp.title = title;
    sp.y_title = "margin [-]";
    sp.x_title = xt;
    sp.has_ref = 1;
    sp.ref_y = 0.0;
    sp.ref_label = "0";
    sp.legend = 1;
    plot_layout lay;
    plot_render(&g, 0, 0, w, h, &sp, ser, 2, app->braille ? PLOT_GLYPHS_BRAILLE : PLOT_GLYPHS_ASCII, &lay);
    ui_paint_grid(&g, y0, x0, 0); /* of the design itself: never stale */
    plot_grid_free(&g);
}
