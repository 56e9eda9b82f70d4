/* SPDX-License-Identifier: MIT */
/* plot_tick: an axis's numbers: a flat range widened, nice tick values
 * (1, 2, 2.5 or 5 x 10^k) and their compact labels (see
 * include/plot_tick.h).  No state: reentrant. */
#include "plot_tick.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* 10^n for n >= 0 by repeated products (exact up to 10^22; n capped at 400). */
static double pow10i(int n)
{
    double p = 1.0;
    for (int i = 0; i < n && i < 400; i++)
        p *= 10.0;
    return p;
}

void plot_tick_widen(double *lo, double *hi)
{
    if (*lo != *hi)
        return;
    if (*lo == 0.0) {
        *lo = -1.0;
        *hi = 1.0;
    } else {
        double d = fabs(*lo) * 0.1;
        *lo -= d;
        *hi += d;
    }
}

int plot_tick_nice(double lo, double hi, int max_ticks, double *ticks, int *nticks, double *step)
{
    static const int mant10[4] = { 10, 20, 25, 50 }; /* 1, 2, 2.5, 5 x 10 */
    if (!ticks || !nticks || max_ticks < 2 || !isfinite(lo) || !isfinite(hi) || lo > hi)
        return -1;
    plot_tick_widen(&lo, &hi);
    double span = hi - lo;
    if (!isfinite(span) || !(span > 0.0))
        return -1;
    double raw = span / (max_ticks - 1);
    int e = (int)floor(log10(raw));
    /* step = mant10[k] x 10^(p - 1); 10^(e-1) is always too fine, 50 x
     * 10^(e+2) always coarse enough. */
    for (int p = e - 1; p <= e + 3; p++) {
        for (int k = 0; k < 4; k++) {
            int q = p - 1;
            double scale = q >= 0 ? pow10i(q) : pow10i(-q);
            double d = q >= 0 ? mant10[k] * scale : mant10[k] / scale;
            if (!(d > 0.0) || !isfinite(d) || !isfinite(scale))
                continue;
            if (fabs(lo) / d > 1e14 || fabs(hi) / d > 1e14)
                continue; /* too fine for the magnitude of lo, hi */
            double a = floor(lo / d + 1e-9), b = ceil(hi / d - 1e-9);
            if (b < a + 1.0)
                b = a + 1.0;
            if (b - a + 1.0 > (double)max_ticks)
                continue;
            int n = (int)(b - a) + 1;
            for (int i = 0; i < n; i++) {
                double m = (a + i) * mant10[k]; /* exact integer */
                ticks[i] = q >= 0 ? m * scale : m / scale;
                if (ticks[i] == 0.0)
                    ticks[i] = 0.0; /* no -0 */
            }
            *nticks = n;
            if (step)
                *step = d;
            return 0;
        }
    }
    return -1;
}

/* Exponent of STEP's last significant decimal digit: 0.25 -> -2, 20 -> 1. */
static int last_digit_exponent(double step)
{
    int e = (int)floor(log10(step)) + 1;
    for (int k = e; k > e - 18; k--) {
        double r = k >= 0 ? step / pow10i(k) : step * pow10i(-k);
        double rr = round(r);
        if (rr >= 1.0 && fabs(r - rr) <= 1e-9 * r)
            return k;
    }
    return e - 18;
}

/* Trailing zeros of a decimal fraction dropped ("2.50" -> "2.5", "3.0" -> "3"). */
static void strip_zeros(char *s)
{
    if (!strchr(s, '.'))
        return;
    size_t n = strlen(s);
    while (n > 0 && s[n - 1] == '0')
        s[--n] = '\0';
    if (n > 0 && s[n - 1] == '.')
        s[--n] = '\0';
}

int plot_tick_format(double v, double step, char *buf, size_t len)
{
    char tmp[64];
    if (!buf || len == 0)
        return 0;
    if (!isfinite(v) || !isfinite(step) || !(step > 0.0)) {
        snprintf(tmp, sizeof tmp, "%g", v);
    } else {
        if (fabs(v) < step * 1e-6)
            v = 0.0;
        int es = last_digit_exponent(step);
        int exp_form = step < 1e-3 * (1 - 1e-9) || step >= 1e6 * (1 - 1e-9);
        if (v == 0.0) {
            strcpy(tmp, "0");
        } else if (!exp_form) {
            int dec = es < 0 ? -es : 0;
            if (dec > 17)
                dec = 17;
            snprintf(tmp, sizeof tmp, "%.*f", dec, v);
            strip_zeros(tmp);
        } else {
            int ev = (int)floor(log10(fabs(v)));
            int prec = ev - es;
            if (prec < 0)
                prec = 0;
            if (prec > 17)
                prec = 17;
            char m[48];
            snprintf(m, sizeof m, "%.*e", prec, v);
            char *ep = strchr(m, 'e');
            long ex = 0;
            if (ep) {
                ex = strtol(ep + 1, NULL, 10);
                *ep = '\0';
            }
            strip_zeros(m);
            snprintf(tmp, sizeof tmp, "%se%ld", m, ex);
        }
        if (strcmp(tmp, "-0") == 0)
            strcpy(tmp, "0");
    }
    size_t n = strlen(tmp);
    if (n > len - 1)
        n = len - 1;
    memcpy(buf, tmp, n);
    buf[n] = '\0';
    return (int)n;
}

