/* SPDX-License-Identifier: MIT */
/* tornado: the tornado chart as SVG (see include/tornado.h). */
#include "tornado.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#include "plot.h"
#include "study.h"
#include "svg.h"

#define T_WIDTH 820
#define T_LEFT 300          /* the keys' names and ranges                   */
#define T_RIGHT 70          /* room for the high end's value                 */
#define T_PAD 70            /* room for the low end's value, left of the plot */
#define T_TOP 96
#define T_ROW 36
#define T_AXIS 48

static double px(double v, double lo, double hi, double x0, double w)
{
    return x0 + (v - lo) / (hi - lo) * w;
}

sens_qty tornado_quantity(const sens_result *s)
{
    return isfinite(s->nominal.y[SENS_Q_DEPLOY_TIME]) ? SENS_Q_DEPLOY_TIME : SENS_Q_PEAK_CURRENT;
}

ds_status tornado_svg(FILE *out, const design *d, const sens_result *s, sens_qty q, const char *case_name,
                      diag *e)
{
    size_t idx[SENS_KEYS_MAX];
    char buf[512], name[96];
    if (!s->reported[q] || s->nkeys == 0)
        return diag_fail(e, DS_ERR_INPUT, "tornado: no %s to draw", sens_qty_name(q));
    sens_order(s, q, idx);
    double y0 = s->nominal.y[q], lo = y0, hi = y0;
    for (size_t k = 0; k < s->nkeys; k++)
        for (int end = 0; end < 2; end++) {
            double v = end ? s->k[k].high.y[q] : s->k[k].low.y[q];
            if (isfinite(v)) {
                lo = fmin(lo, v);
                hi = fmax(hi, v);
            }
        }
    if (!isfinite(lo) || !isfinite(hi))
        return diag_fail(e, DS_ERR_INPUT, "tornado: %s is undefined at the nominal design", sens_qty_name(q));
    double ticks[12], step;
    int nt;
    if (plot_nice_ticks(lo, hi, 7, ticks, &nt, &step) != 0 || nt < 2)
        return diag_fail(e, DS_ERR_INPUT, "tornado: no axis for %s", sens_qty_name(q));
    double alo = ticks[0], ahi = ticks[nt - 1];
    double x0 = T_LEFT + T_PAD, w = T_WIDTH - x0 - T_RIGHT;
    int height = T_TOP + (int)s->nkeys * T_ROW + T_AXIS + 10;
    const char *unit = sens_qty_unit(q);
    fprintf(out, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
            "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%d\" height=\"%d\" "
            "viewBox=\"0 0 %d %d\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\" "
            "font-size=\"12\">\n", T_WIDTH, height, T_WIDTH, height);
    snprintf(buf, sizeof buf, "What moves %s: one key at a time (%s%s)", sens_qty_name(q),
             case_name ? "case " : "the nominal design", case_name ? case_name : "");
    fputs("<title>", out);
    svg_xml_text(out, buf);
    fputs("</title>\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
          "<defs><pattern id=\"hatch\" patternUnits=\"userSpaceOnUse\" width=\"6\" height=\"6\" "
          "patternTransform=\"rotate(45)\"><rect width=\"6\" height=\"6\" fill=\"white\"/>"
          "<line x1=\"0\" y1=\"0\" x2=\"0\" y2=\"6\" stroke=\"black\" stroke-width=\"1.6\"/></pattern></defs>\n",
          out);
    fprintf(out, "<text x=\"%d\" y=\"20\" text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\">",
            T_WIDTH / 2);
    svg_xml_text(out, buf);
    fputs("</text>\n", out);
    /* the legend: the two patterns in words */
    fprintf(out, "<g class=\"legend\"><rect x=\"%d\" y=\"48\" width=\"22\" height=\"12\" fill=\"url(#hatch)\" "
            "stroke=\"black\"/><text x=\"%d\" y=\"58\">key at its low end (key_low)</text>"
            "<rect x=\"%d\" y=\"48\" width=\"22\" height=\"12\" fill=\"#999999\" stroke=\"black\"/>"
            "<text x=\"%d\" y=\"58\">key at its high end (key_high)</text></g>\n",
            T_LEFT, T_LEFT + 28, T_LEFT + 240, T_LEFT + 268);
    fprintf(out, "<text x=\"%d\" y=\"38\" text-anchor=\"middle\" font-size=\"11\">", T_WIDTH / 2);
    snprintf(buf, sizeof buf, "%.200s: %s keys, the others nominal", d->path[0] ? d->path : "the design",
             s->all ? "numeric" : "toleranced");
    svg_xml_text(out, buf);
    fputs("</text>\n", out);
    double top = T_TOP, bottom = T_TOP + (double)s->nkeys * T_ROW;
    /* the axis and its grid */
    fprintf(out, "<g class=\"axis\" data-x-min=\"%.17g\" data-x-max=\"%.17g\" data-px-left=\"%.2f\" "
            "data-px-width=\"%.2f\">\n", alo, ahi, x0, w);
    fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\"/>\n", x0, bottom,
            x0 + w, bottom);
    for (int t = 0; t < nt; t++) {
        char tl[40];
        double x = px(ticks[t], alo, ahi, x0, w);
        plot_format_tick(ticks[t], step, tl, sizeof tl);
        fprintf(out, "<line x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"#dddddd\"/>"
                "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s</text>\n", x, top - 4, x, bottom + 4, x,
                bottom + 18, tl);
    }
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\">%s%s%s%s</text>\n</g>\n", x0 + w / 2,
            bottom + 38, sens_qty_name(q), unit[0] ? " [" : "", unit, unit[0] ? "]" : "");
    /* the bars, largest swing on top */
    double xn = px(y0, alo, ahi, x0, w);
    for (size_t j = 0; j < s->nkeys; j++) {
        const sens_key *k = &s->k[idx[j]];
        double yl = k->low.y[q], yh = k->high.y[q], ty = top + (double)j * T_ROW;
        double fac;
        const char *ku = study_key_unit(k->key, &fac);
        design_key_name(k->key, name);
        fprintf(out, "<g class=\"bar\" data-key=\"%s\" data-low=\"%.17g\" data-high=\"%.17g\">\n", name, yl, yh);
        fprintf(out, "<text x=\"10\" y=\"%.2f\">", ty + 15);
        svg_xml_text(out, name);
        snprintf(buf, sizeof buf, "%.4g .. %.4g%s%s", k->low.x / fac, k->high.x / fac, ku[0] ? " " : "", ku);
        fprintf(out, "</text><text x=\"10\" y=\"%.2f\" font-size=\"10\">", ty + 28);
        svg_xml_text(out, buf);
        fputs("</text>\n", out);
        char why[128];
        if (sens_qty_at_latch(q) && sens_outcome_changes(k, why, sizeof why)) {
            fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" font-style=\"italic\">outcome changes: ", x0, ty + 21);
            svg_xml_text(out, why);
            fputs("</text>\n</g>\n", out);
            continue;
        }
        for (int end = 0; end < 2; end++) {
            double v = end ? yh : yl;
            if (!isfinite(v)) {
                fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" font-style=\"italic\">undefined at %s</text>\n",
                        end ? xn + 6 : x0, ty + (end ? 30 : 14), end ? "key_high" : "key_low");
                continue;
            }
            double xv = px(v, alo, ahi, x0, w), a = fmin(xn, xv), b = fmax(xn, xv);
            fprintf(out, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%d\" fill=\"%s\" stroke=\"black\"/>\n",
                    a, ty + 6, b - a, T_ROW - 12, end ? "#999999" : "url(#hatch)");
            /* the value at the bar's end, outside it; the two ends on
               one side (both moves the same way) one above the other */
            double other = end ? yl : yh;
            int left = v < y0 || (v == y0 && isfinite(other) && other > y0);
            double ylab = ty + 22;
            if (isfinite(other) && ((v - y0) * (other - y0) > 0 || v == other))
                ylab = ty + (end ? 31 : 13);
            fprintf(out, "<text class=\"end\" x=\"%.2f\" y=\"%.2f\" text-anchor=\"%s\" font-size=\"11\">%.5g</text>\n",
                    left ? a - 4 : b + 4, ylab, left ? "end" : "start", v);
        }
        fputs("</g>\n", out);
    }
    /* the nominal line, on top of the bars */
    fprintf(out, "<line class=\"nominal\" x1=\"%.2f\" y1=\"%.2f\" x2=\"%.2f\" y2=\"%.2f\" stroke=\"black\" "
            "stroke-width=\"2\" stroke-dasharray=\"6 3\"/>\n", xn, top - 10, xn, bottom);
    fprintf(out, "<text x=\"%.2f\" y=\"%.2f\" text-anchor=\"middle\" font-size=\"11\">nominal %.5g%s%s</text>\n",
            xn, top - 14, y0, unit[0] ? " " : "", unit);
    fputs("</svg>\n", out);
    if (ferror(out))
        return diag_fail(e, DS_ERR_IO, "cannot write the SVG: %s", strerror(errno ? errno : EIO));
    return DS_OK;
}
