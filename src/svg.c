/* SPDX-License-Identifier: MIT */
/* svg: line plots as self-contained SVG (see include/svg.h). */
#include "svg.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "plot.h"
#include "utf8.h"

/* Layout, px */
#define M_LEFT 78
#define M_RIGHT 190               /* the legend column                      */
#define M_TOP 34
#define M_BOTTOM 52
#define MAX_TICKS 8
#define MAX_POINTS 2000           /* a polyline's points (thinned evenly)   */

/* Okabe & Ito's colour-blind safe palette, and dashes so that the curves
 * stay apart in grey. */
static const char *const COLOURS[] = { "#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                       "#E69F00", "#56B4E9", "#000000", "#F0E442" };
static const char *const DASHES[] = { "", "8 4", "2 3", "10 3 2 3", "5 5", "1 2", "12 4 4 4", "3 6" };
#define NSTYLE 8

/* S as XML character data (or an attribute's value): '&', '<', '>', '"' as
 * entities; control characters and bytes that are not UTF-8, which XML
 * does not allow, escaped as a terminal shows them (utf8_escape). */
static void xml_text(FILE *out, const char *s)
{
    char shown[UTF8_ESCAPED_MAX(1024)];
    for (s = s ? utf8_escape(s, shown, sizeof shown) : ""; *s; s++) {
        switch (*s) {
        case '&': fputs("&amp;", out); break;
        case '<': fputs("&lt;", out); break;
        case '>': fputs("&gt;", out); break;
        case '"': fputs("&quot;", out); break;
        default: fputc(*s, out);
        }
    }
}

void svg_xml_text(FILE *out, const char *s)
{
    xml_text(out, s);
}

typedef struct axis {
    double lo, hi;                /* the drawn range (outer nice ticks)     */
    double ticks[MAX_TICKS + 2];
    int nticks;
    double step;
} axis;

/* The data range LO..HI widened to nice ticks; a flat or empty range is
 * widened as the screen's plots do (plot_nice_ticks). */
static int make_axis(axis *a, double lo, double hi)
{
    if (!(lo <= hi))
        return -1;
    if (plot_nice_ticks(lo, hi, MAX_TICKS, a->ticks, &a->nticks, &a->step) != 0)
        return -1;
    a->lo = fmin(lo, a->ticks[0]);
    a->hi = fmax(hi, a->ticks[a->nticks - 1]);
    if (!(a->hi > a->lo))
        return -1;
    return 0;
}

static void range_of(const double *v, size_t n, double *lo, double *hi)
{
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i])) {
            *lo = fmin(*lo, v[i]);
            *hi = fmax(*hi, v[i]);
        }
}

typedef struct frame {
    double x0, y0, w, h;          /* the plot area, px                      */
    const axis *ax, *ay;
} frame;

static double px(const frame *f, double x)
{
    return f->x0 + (x - f->ax->lo) / (f->ax->hi - f->ax->lo) * f->w;
}

static double py(const frame *f, double y)
{
    return f->y0 + f->h - (y - f->ay->lo) / (f->ay->hi - f->ay->lo) * f->h;
}

static void draw_axes(FILE *out, const frame *f, const svg_panel *p, int show_x_labels)
{
    char buf[64];
    fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"none\" "
            "stroke=\"#444\" stroke-width=\"1\"/>\n", f->x0, f->y0, f->w, f->h);
    for (int k = 0; k < f->ax->nticks; k++) {
        double x = px(f, f->ax->ticks[k]);
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#ddd\"/>\n", x,
                f->y0, x, f->y0 + f->h);
        if (show_x_labels) {
            plot_format_tick(f->ax->ticks[k], f->ax->step, buf, sizeof buf);
            fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s</text>\n", x,
                    f->y0 + f->h + 17, buf);
        }
    }
    for (int k = 0; k < f->ay->nticks; k++) {
        double y = py(f, f->ay->ticks[k]);
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#ddd\"/>\n", f->x0,
                y, f->x0 + f->w, y);
        plot_format_tick(f->ay->ticks[k], f->ay->step, buf, sizeof buf);
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"end\">%s</text>\n", f->x0 - 6, y + 4,
                buf);
    }
    if (p->x_label && show_x_labels) {
        fprintf(out, "<text class=\"x-label\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">",
                f->x0 + f->w / 2, f->y0 + f->h + 38);
        xml_text(out, p->x_label);
        fputs("</text>\n", out);
    }
    if (p->y_label) {
        double cx = f->x0 - 56, cy = f->y0 + f->h / 2;
        fprintf(out, "<text class=\"y-label\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" "
                "transform=\"rotate(-90 %.2f %.2f)\">", cx, cy, cx, cy);
        xml_text(out, p->y_label);
        fputs("</text>\n", out);
    }
    if (p->title) {
        fprintf(out, "<text class=\"panel-title\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" "
                "font-weight=\"bold\">", f->x0 + f->w / 2, f->y0 - 8);
        xml_text(out, p->title);
        fputs("</text>\n", out);
    }
}

/* A series as a polyline clipped to the plot area by the SVG clip path;
 * non-finite points break the line. */
static void draw_series(FILE *out, const frame *f, const svg_series *s, size_t k, int clip_id)
{
    size_t stride = s->n > MAX_POINTS ? (s->n + MAX_POINTS - 1) / MAX_POINTS : 1;
    int open = 0;
    for (size_t i = 0; i < s->n; i++) {
        /* every stride-th point, and always the last */
        if (i % stride != 0 && i != s->n - 1)
            continue;
        int ok = isfinite(s->x[i]) && isfinite(s->y[i]);
        if (ok && !open) {
            fprintf(out, "<polyline class=\"series\" data-series=\"%zu\" fill=\"none\" stroke=\"%s\" "
                    "stroke-width=\"1.8\"%s%s%s clip-path=\"url(#c%d)\" points=\"", k,
                    COLOURS[k % NSTYLE], DASHES[k % NSTYLE][0] ? " stroke-dasharray=\"" : "",
                    DASHES[k % NSTYLE], DASHES[k % NSTYLE][0] ? "\"" : "", clip_id);
            open = 1;
        } else if (!ok && open) {
            fputs("\"/>\n", out);
            open = 0;
        }
        if (ok)
            fprintf(out, "%.2f,%.2f ", px(f, s->x[i]), py(f, s->y[i]));
    }
    if (open)
        fputs("\"/>\n", out);
}

/* A reference label's box, px: the text at (x, y) (baseline, start), of
 * LEN characters at most LABEL_CHAR_W wide and LABEL_H tall (12 px
 * DejaVu Sans: about 0.6 em a character; the box errs wide). */
#define LABEL_CHAR_W 7.5
#define LABEL_H 13.0

typedef struct box {
    double x0, y0, x1, y1;
} box;

/* Whether segment A-B meets box R (plot.h's Liang-Barsky clip). */
static int seg_hits_box(double ax, double ay, double bx, double by, const box *r)
{
    return plot_clip_segment(&ax, &ay, &bx, &by, r->x0, r->x1, r->y0, r->y1);
}

/* How many drawn segments of the panel's series (thinned as draw_series
 * draws them) meet box R. */
static size_t hits(const frame *f, const svg_panel *pn, const box *r)
{
    size_t n = 0;
    for (size_t k = 0; k < pn->nseries; k++) {
        const svg_series *s = &pn->series[k];
        size_t stride = s->n > MAX_POINTS ? (s->n + MAX_POINTS - 1) / MAX_POINTS : 1;
        int have = 0;
        double lx = 0.0, ly = 0.0;
        for (size_t i = 0; i < s->n; i++) {
            if (i % stride != 0 && i != s->n - 1)
                continue;
            if (!(isfinite(s->x[i]) && isfinite(s->y[i]))) {
                have = 0;
                continue;
            }
            double x = px(f, s->x[i]), y = py(f, s->y[i]);
            if (have && seg_hits_box(lx, ly, x, y, r))
                n++;
            lx = x;
            ly = y;
            have = 1;
        }
    }
    return n;
}

static void draw_ref(FILE *out, const frame *f, const svg_panel *pn, const svg_ref *r)
{
    double x1, y1, x2, y2;
    if (r->vertical) {
        if (!(r->value >= f->ax->lo && r->value <= f->ax->hi))
            return;
        x1 = x2 = px(f, r->value);
        y1 = f->y0;
        y2 = f->y0 + f->h;
    } else {
        if (!(r->value >= f->ay->lo && r->value <= f->ay->hi))
            return;
        y1 = y2 = py(f, r->value);
        x1 = f->x0;
        x2 = f->x0 + f->w;
    }
    fprintf(out, "<line class=\"ref\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#888\" "
            "stroke-width=\"1.2\" stroke-dasharray=\"6 4\"/>\n", x1, y1, x2, y2);
    if (r->label) {
        /* where no curve passes: beside the line at either end, above or
           below it (a vertical line: right or left of it, at the top or the
           bottom), the first place that meets no drawn segment, else the
           one that meets the fewest; inside the plot area */
        double w = LABEL_CHAR_W * (double)strlen(r->label), bx = x1 + 4, by = y1 - 4, best = HUGE_VAL;
        double cx[4], cy[4];
        if (r->vertical) {
            double top = f->y0 + 14, bot = f->y0 + f->h - 4;
            double cand[4][2] = { { x1 + 4, top }, { x1 - 4 - w, top }, { x1 + 4, bot }, { x1 - 4 - w, bot } };
            for (int k = 0; k < 4; k++) cx[k] = cand[k][0], cy[k] = cand[k][1];
        } else {
            double left = f->x0 + 4, right = f->x0 + f->w - 4 - w;
            double cand[4][2] = { { left, y1 - 4 }, { right, y1 - 4 }, { left, y1 + 4 + LABEL_H - 3 },
                                  { right, y1 + 4 + LABEL_H - 3 } };
            for (int k = 0; k < 4; k++) cx[k] = cand[k][0], cy[k] = cand[k][1];
        }
        for (int k = 0; k < 4; k++) {
            box b = { cx[k], cy[k] - LABEL_H + 3, cx[k] + w, cy[k] + 3 };
            if (b.x0 < f->x0 || b.x1 > f->x0 + f->w || b.y0 < f->y0 || b.y1 > f->y0 + f->h)
                continue; /* (out of the plot area) */
            double n = (double)hits(f, pn, &b);
            if (n < best) {
                best = n;
                bx = cx[k];
                by = cy[k];
            }
            if (n == 0)
                break;
        }
        fprintf(out, "<text class=\"ref-label\" x=\"%.2f\" y=\"%.2f\" fill=\"#555\" "
                "data-box-width=\"%.2f\" data-box-height=\"%.2f\">", bx, by, w, LABEL_H);
        xml_text(out, r->label);
        fputs("</text>\n", out);
    }
}

ds_status svg_write(FILE *out, const char *title, const svg_panel *panels, size_t npanels,
                    int share_x, diag *e)
{
    axis ax[8], ay[8];
    double sx_lo = HUGE_VAL, sx_hi = -HUGE_VAL;
    if (npanels == 0 || npanels > 8)
        return diag_fail(e, DS_ERR_INPUT, "svg: 1 to 8 panels");
    for (size_t p = 0; p < npanels; p++) {
        double xl = HUGE_VAL, xh = -HUGE_VAL, yl = HUGE_VAL, yh = -HUGE_VAL;
        for (size_t s = 0; s < panels[p].nseries; s++) {
            range_of(panels[p].series[s].x, panels[p].series[s].n, &xl, &xh);
            range_of(panels[p].series[s].y, panels[p].series[s].n, &yl, &yh);
        }
        if (!(xl <= xh) || !(yl <= yh))
            return diag_fail(e, DS_ERR_INPUT, "svg: panel \"%s\" has no finite data",
                             panels[p].title ? panels[p].title : "");
        /* reference lines stay in view */
        for (size_t r = 0; r < panels[p].nrefs; r++) {
            double v = panels[p].refs[r].value;
            if (!isfinite(v))
                continue;
            if (panels[p].refs[r].vertical) {
                xl = fmin(xl, v);
                xh = fmax(xh, v);
            } else {
                yl = fmin(yl, v);
                yh = fmax(yh, v);
            }
        }
        if (make_axis(&ax[p], xl, xh) != 0 || make_axis(&ay[p], yl, yh) != 0)
            return diag_fail(e, DS_ERR_INPUT, "svg: panel \"%s\": no axis for this data range",
                             panels[p].title ? panels[p].title : "");
        sx_lo = fmin(sx_lo, xl);
        sx_hi = fmax(sx_hi, xh);
    }
    if (share_x)
        for (size_t p = 0; p < npanels; p++)
            if (make_axis(&ax[p], sx_lo, sx_hi) != 0)
                return diag_fail(e, DS_ERR_INPUT, "svg: no shared x axis");

    int height = M_TOP + (int)npanels * SVG_PANEL_HEIGHT;
    fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" height=\"%d\" "
            "viewBox=\"0 0 %d %d\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" "
            "font-size=\"12\">\n", SVG_WIDTH, height, SVG_WIDTH, height);
    fputs("<title>", out);
    xml_text(out, title);
    fputs("</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n", out);
    fprintf(out, "<text x=\"%d\" y=\"20\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">",
            (M_LEFT + SVG_WIDTH - M_RIGHT) / 2);
    xml_text(out, title);
    fputs("</text>\n", out);
    for (size_t p = 0; p < npanels; p++) {
        frame f = { M_LEFT, M_TOP + 18 + (double)p * SVG_PANEL_HEIGHT, SVG_WIDTH - M_LEFT - M_RIGHT,
                    SVG_PANEL_HEIGHT - M_BOTTOM - 18, &ax[p], &ay[p] };
        fprintf(out, "<defs><clipPath id=\"c%zu\"><rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" "
                "height=\"%.2f\"/></clipPath></defs>\n", p, f.x0, f.y0, f.w, f.h);
        fprintf(out, "<g class=\"panel\" data-x-min=\"%.17g\" data-x-max=\"%.17g\" data-y-min=\"%.17g\" "
                "data-y-max=\"%.17g\" data-px-left=\"%.2f\" data-px-top=\"%.2f\" data-px-width=\"%.2f\" "
                "data-px-height=\"%.2f\">\n", ax[p].lo, ax[p].hi, ay[p].lo, ay[p].hi, f.x0, f.y0, f.w, f.h);
        draw_axes(out, &f, &panels[p], 1);
        for (size_t r = 0; r < panels[p].nrefs; r++)
            draw_ref(out, &f, &panels[p], &panels[p].refs[r]);
        for (size_t s = 0; s < panels[p].nseries; s++)
            draw_series(out, &f, &panels[p].series[s], s, (int)p);
        fputs("</g>\n", out);
    }
    /* the legend: the first panel's labels, one swatch each */
    const svg_panel *lp = &panels[0];
    double lx = SVG_WIDTH - M_RIGHT + 16, ly = M_TOP + 30;
    fputs("<g class=\"legend\">\n", out);
    for (size_t s = 0; s < lp->nseries && s < 40; s++) {
        double y = ly + 18.0 * (double)s;
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"%s\" "
                "stroke-width=\"2.5\"%s%s%s/>\n", lx, y, lx + 28, y, COLOURS[s % NSTYLE],
                DASHES[s % NSTYLE][0] ? " stroke-dasharray=\"" : "", DASHES[s % NSTYLE],
                DASHES[s % NSTYLE][0] ? "\"" : "");
        fprintf(out, "<text x=\"%.2f\" y=\"%.2f\">", lx + 34, y + 4);
        xml_text(out, lp->series[s].label);
        fputs("</text>\n", out);
    }
    fputs("</g>\n</svg>\n", out);
    if (ferror(out))
        return diag_fail(e, DS_ERR_IO, "cannot write the SVG: %s", strerror(errno ? errno : EIO));
    return DS_OK;
}
