/* ode: Dormand-Prince 5(4) with FSAL, dense output, PI step control and an
 * event-locating driver (see include/ode.h for the layers). */
#include "ode.h"

#include <float.h>
#include <math.h>
#include <string.h>

const char *ode_status_text(ode_status s)
{
    switch (s) {
    case ODE_OK: return "reached the end time";
    case ODE_STOPPED: return "stopped by an event";
    case ODE_ERR_MAX_STEPS: return "step limit reached";
    case ODE_ERR_STEP_SIZE: return "step size too small";
    case ODE_ERR_NONFINITE: return "non-finite state";
    case ODE_ERR_CALLBACK: return "a callback failed";
    case ODE_ERR_BADARG: return "invalid arguments";
    }
    return "unknown status";
}

/* ---- stepper ------------------------------------------------------------
 * Dormand, J. R. and Prince, P. J., "A family of embedded Runge-Kutta
 * formulae", J. Comput. Appl. Math. 6(1):19-26, 1980, Table 2 (RK5(4)7M).
 * Butcher tableau as exact fractions; b (5th order) equals the last row of a
 * (FSAL), e = b - b_hat (b_hat the 4th-order weights) gives the error. */
static const double C2 = 1.0 / 5, C3 = 3.0 / 10, C4 = 4.0 / 5, C5 = 8.0 / 9;
static const double A21 = 1.0 / 5;
static const double A31 = 3.0 / 40, A32 = 9.0 / 40;
static const double A41 = 44.0 / 45, A42 = -56.0 / 15, A43 = 32.0 / 9;
static const double A51 = 19372.0 / 6561, A52 = -25360.0 / 2187, A53 = 64448.0 / 6561,
                    A54 = -212.0 / 729;
static const double A61 = 9017.0 / 3168, A62 = -355.0 / 33, A63 = 46732.0 / 5247,
                    A64 = 49.0 / 176, A65 = -5103.0 / 18656;
static const double B1 = 35.0 / 384, B3 = 500.0 / 1113, B4 = 125.0 / 192,
                    B5 = -2187.0 / 6784, B6 = 11.0 / 84;
static const double E1 = 71.0 / 57600, E3 = -71.0 / 16695, E4 = 71.0 / 1920,
                    E5 = -17253.0 / 339200, E6 = 22.0 / 525, E7 = -1.0 / 40;
/* Dense output (Hairer, Norsett, Wanner, "Solving ODEs I", 2nd ed., sec.
 * II.6, and the DOPRI5 code's contd5): the continuous extension of order 4
 *   y(t0 + s h) = r1 + s (r2 + (1-s) (r3 + s (r4 + (1-s) r5)))
 * with r1 = y0, r2 = y1 - y0, r3 = h k1 - r2, r4 = r2 - h k7 - r3,
 * r5 = h (d1 k1 + d3 k3 + d4 k4 + d5 k5 + d6 k6 + d7 k7). */
static const double D1 = -12715105075.0 / 11282082432.0, D3 = 87487479700.0 / 32700410799.0,
                    D4 = -10690763975.0 / 1880347072.0, D5 = 701980252875.0 / 199316789632.0,
                    D6 = -1453857185.0 / 822651844.0, D7 = 69997945.0 / 29380423.0;

int ode_dp45_step(const ode_system *sys, double t, const double *y, double h,
                  double k[7][ODE_MAX_DIM], double *y_new, double *y_err)
{
    const size_t n = sys->dim;
    double yt[ODE_MAX_DIM] = { 0 };
    int rc;
    size_t i;

    for (i = 0; i < n; i++)
        yt[i] = y[i] + h * A21 * k[0][i];
    if ((rc = sys->rhs(t + C2 * h, yt, k[1], sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        yt[i] = y[i] + h * (A31 * k[0][i] + A32 * k[1][i]);
    if ((rc = sys->rhs(t + C3 * h, yt, k[2], sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        yt[i] = y[i] + h * (A41 * k[0][i] + A42 * k[1][i] + A43 * k[2][i]);
    if ((rc = sys->rhs(t + C4 * h, yt, k[3], sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        yt[i] = y[i] + h * (A51 * k[0][i] + A52 * k[1][i] + A53 * k[2][i] + A54 * k[3][i]);
    if ((rc = sys->rhs(t + C5 * h, yt, k[4], sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        yt[i] = y[i] + h * (A61 * k[0][i] + A62 * k[1][i] + A63 * k[2][i] + A64 * k[3][i]
                            + A65 * k[4][i]);
    if ((rc = sys->rhs(t + h, yt, k[5], sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        y_new[i] = y[i] + h * (B1 * k[0][i] + B3 * k[2][i] + B4 * k[3][i] + B5 * k[4][i]
                               + B6 * k[5][i]);
    if ((rc = sys->rhs(t + h, y_new, k[6], sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        y_err[i] = h * (E1 * k[0][i] + E3 * k[2][i] + E4 * k[3][i] + E5 * k[4][i]
                        + E6 * k[5][i] + E7 * k[6][i]);
    return 0;
}

void ode_dense_build(ode_dense *d, size_t dim, double t0, double h,
                     const double *y0, const double *y1, double k[7][ODE_MAX_DIM])
{
    d->dim = dim;
    d->t0 = t0;
    d->h = h;
    d->t1 = t0 + h;
    for (size_t i = 0; i < dim; i++) {
        double dy = y1[i] - y0[i];
        double bspl = h * k[0][i] - dy;
        d->r[0][i] = y0[i];
        d->r[1][i] = dy;
        d->r[2][i] = bspl;
        d->r[3][i] = dy - h * k[6][i] - bspl;
        d->r[4][i] = h * (D1 * k[0][i] + D3 * k[2][i] + D4 * k[3][i] + D5 * k[4][i]
                          + D6 * k[5][i] + D7 * k[6][i]);
    }
}

double ode_dense_eval1(const ode_dense *d, size_t i, double t)
{
    double s = (t - d->t0) / d->h, s1 = 1.0 - s;
    return d->r[0][i] + s * (d->r[1][i] + s1 * (d->r[2][i] + s * (d->r[3][i] + s1 * d->r[4][i])));
}

void ode_dense_eval(const ode_dense *d, double t, double *y)
{
    for (size_t i = 0; i < d->dim; i++)
        y[i] = ode_dense_eval1(d, i, t);
}

double ode_dense_deriv1(const ode_dense *d, size_t i, double t)
{
    double s = (t - d->t0) / d->h, s1 = 1.0 - s;
    /* y = r1 + s C, C = r2 + (1-s) B, B = r3 + s A, A = r4 + (1-s) r5 */
    double A = d->r[3][i] + s1 * d->r[4][i], dA = -d->r[4][i];
    double B = d->r[2][i] + s * A, dB = A + s * dA;
    double C = d->r[1][i] + s1 * B, dC = -B + s1 * dB;
    return (C + s * dC) / d->h;
}

void ode_dense_deriv(const ode_dense *d, double t, double *dy)
{
    for (size_t i = 0; i < d->dim; i++)
        dy[i] = ode_dense_deriv1(d, i, t);
}

/* ---- control ------------------------------------------------------------ */

void ode_control_init(ode_control *c, double rtol, double atol)
{
    c->rtol = rtol;
    c->atol = atol;
    c->safety = 0.9;
    c->fac_min = 0.2;
    c->fac_max = 10.0;
    c->beta = 0.04;
    c->err_old = 1e-4;
    c->log_err_old = log(1e-4);
}

double ode_error_norm(const ode_control *c, size_t n, const double *y,
                      const double *y_new, const double *y_err)
{
    double sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        double sc = c->atol + c->rtol * fmax(fabs(y[i]), fabs(y_new[i]));
        double q = y_err[i] / sc;
        sum += q * q;
    }
    return sqrt(sum / (double)n);
}

double ode_control_factor(ode_control *c, double err, int accepted)
{
    /* PI control (Gustafsson; Hairer & Wanner's DOPRI5): the integral part
     * err^-alpha with alpha = 1/5 - 0.75 beta, the proportional memory
     * err_old^beta damps oscillation of the step size. */
    const double alpha = 0.2 - 0.75 * c->beta;
    double fac, log_err = err > 0.0 ? log(err) : 0.0;
    if (err <= 0.0) {
        fac = c->fac_max;
    } else if (accepted) {
        /* err^-alpha * err_old^beta, with one exp and the stored log */
        fac = c->safety * exp(-alpha * log_err + c->beta * c->log_err_old);
    } else {
        fac = c->safety * exp(-alpha * log_err);
        if (fac > 1.0) fac = 1.0;
    }
    if (fac < c->fac_min) fac = c->fac_min;
    if (fac > c->fac_max) fac = c->fac_max;
    if (accepted) {
        c->err_old = fmax(err, 1e-4);
        c->log_err_old = err > 1e-4 ? log_err : log(1e-4);
    }
    return fac;
}

/* ---- driver ------------------------------------------------------------- */

void ode_options_default(ode_options *o)
{
    o->rtol = 1e-6;
    o->atol = 1e-9;
    o->h0 = 0.0;
    o->hmax = 0.0;
    o->max_steps = 1000000;
    o->event_tol = 1e-12;
}

static int all_finite(size_t n, const double *v)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(v[i]))
            return 0;
    return 1;
}

/* Initial step (Hairer, Norsett, Wanner, sec. II.4, "Starting step size"):
 * h0 = 0.01 |y0|/|f0|, an explicit Euler trial for the second derivative,
 * then h1 = (0.01 / max(|f0|, |f'|))^(1/5), h = min(100 h0, h1). */
static double initial_step(const ode_system *sys, const ode_control *c, double t0,
                           const double *y0, const double *f0, double span, double hmax,
                           size_t *evals)
{
    size_t n = sys->err_dim;
    double d0 = 0, d1 = 0, y1[ODE_MAX_DIM], f1[ODE_MAX_DIM];
    for (size_t i = 0; i < n; i++) {
        double sc = c->atol + c->rtol * fabs(y0[i]);
        d0 += (y0[i] / sc) * (y0[i] / sc);
        d1 += (f0[i] / sc) * (f0[i] / sc);
    }
    d0 = sqrt(d0 / (double)n);
    d1 = sqrt(d1 / (double)n);
    double h = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h = fmin(h, span);
    if (hmax > 0) h = fmin(h, hmax);
    for (size_t i = 0; i < sys->dim; i++)
        y1[i] = y0[i] + h * f0[i];
    if (sys->rhs(t0 + h, y1, f1, sys->params) != 0)
        return h;
    (*evals)++;
    double d2 = 0;
    for (size_t i = 0; i < n; i++) {
        double sc = c->atol + c->rtol * fabs(y0[i]);
        double q = (f1[i] - f0[i]) / sc;
        d2 += q * q;
    }
    d2 = sqrt(d2 / (double)n) / h;
    double dm = fmax(d1, d2);
    double h1 = (dm <= 1e-15) ? fmax(1e-6, h * 1e-3) : pow(0.01 / dm, 0.2);
    h = fmin(100 * h, h1);
    h = fmin(h, span);
    if (hmax > 0) h = fmin(h, hmax);
    return h;
}

/* Does g cross zero in the event's direction between g0 (strictly signed)
 * and g1? */
static int crosses(int direction, double g0, double g1)
{
    if (g0 < 0 && g1 >= 0) return direction >= 0;
    if (g0 > 0 && g1 <= 0) return direction <= 0;
    return 0;
}

/* Locate the root of g(t, y_dense(t)) in [a, b] (g(a) = ga, g(b) = gb of
 * opposite sign, gb possibly 0) by the Illinois variant of regula falsi,
 * to |b - a| <= tol.  Returns the right end of the final bracket, so that
 * the event has (just) happened at the returned time. */
static double locate(const ode_event *ev, const ode_dense *d, void *params,
                     double a, double ga, double b, double gb, double tol)
{
    double y[ODE_MAX_DIM];
    int side = 0;
    for (int it = 0; it < 200 && (b - a) > tol; it++) {
        double t = (gb != ga) ? b - gb * (b - a) / (gb - ga) : 0.5 * (a + b);
        /* keep the iterate strictly inside; fall back to bisection */
        if (!(t > a && t < b) || it % 8 == 7)
            t = 0.5 * (a + b);
        ode_dense_eval(d, t, y);
        double g = ev->g(t, y, params);
        if (g == 0.0 || (g > 0) != (ga > 0)) {
            /* the "after" side: the root is in [a, t] */
            b = t;
            gb = g;
            if (side == -1) ga *= 0.5;
            side = -1;
            if (g == 0.0) break;
        } else {
            a = t;
            ga = g;
            if (side == 1) gb *= 0.5;
            side = 1;
        }
    }
    return b;
}

ode_status ode_solve(const ode_system *sys, double t0, double *y, double t_end,
                     const ode_options *opt, const ode_event *events, size_t nevents,
                     ode_event_handler handler, ode_step_callback step_cb, void *user,
                     ode_stats *stats)
{
    double k[7][ODE_MAX_DIM], y_new[ODE_MAX_DIM], y_err[ODE_MAX_DIM];
    double g_prev[ODE_MAX_DIM], g_new[ODE_MAX_DIM];
    ode_control ctl;
    ode_dense dense;
    ode_status status = ODE_OK;
    size_t n = sys ? sys->dim : 0;
    size_t en;
    double t = t0, h;
    int last = 0;

    memset(stats, 0, sizeof *stats);
    stats->t = t0;
    stats->stop_event = -1;
    if (!sys || !sys->rhs || n == 0 || n > ODE_MAX_DIM || !(t_end > t0) ||
        !(opt->rtol > 0) || !(opt->atol > 0) || nevents > ODE_MAX_DIM || opt->max_steps == 0)
        return ODE_ERR_BADARG;
    en = (sys->err_dim == 0 || sys->err_dim > n) ? n : sys->err_dim;
    ode_system s = *sys;
    s.err_dim = en;
    ode_control_init(&ctl, opt->rtol, opt->atol);

    if (s.rhs(t, y, k[0], s.params) != 0) return ODE_ERR_CALLBACK;
    stats->rhs_evals++;
    if (!all_finite(n, y) || !all_finite(n, k[0])) return ODE_ERR_NONFINITE;
    for (size_t j = 0; j < nevents; j++)
        g_prev[j] = events[j].g(t, y, s.params);

    h = opt->h0 > 0 ? opt->h0
                    : initial_step(&s, &ctl, t, y, k[0], t_end - t0, opt->hmax, &stats->rhs_evals);
    if (opt->hmax > 0 && h > opt->hmax) h = opt->hmax;

    for (;;) {
        if (stats->steps + stats->rejected >= opt->max_steps) {
            status = ODE_ERR_MAX_STEPS;
            break;
        }
        last = 0;
        if (t + h >= t_end || t + 1.01 * h >= t_end) {
            h = t_end - t;
            last = 1;
        }
        if (h <= 16.0 * DBL_EPSILON * fmax(fabs(t), 1e-300)) {
            status = ODE_ERR_STEP_SIZE;
            break;
        }
        int rc = ode_dp45_step(&s, t, y, h, k, y_new, y_err);
        stats->rhs_evals += 6;
        if (rc != 0) {
            status = ODE_ERR_CALLBACK;
            break;
        }
        double err = all_finite(n, y_new) && all_finite(n, k[6]) && all_finite(en, y_err)
                         ? ode_error_norm(&ctl, en, y, y_new, y_err)
                         : HUGE_VAL;
        if (!(err <= 1.0)) {
            /* rejected: y and k[0] are untouched; shrink and retry */
            stats->rejected++;
            h *= isfinite(err) ? ode_control_factor(&ctl, err, 0) : ctl.fac_min;
            continue;
        }

        /* accepted */
        ode_dense_build(&dense, n, t, h, y, y_new, k);
        double t_step_end = last ? t_end : t + h;

        /* events: the earliest crossing that stops or restarts ends the step */
        int fired = -1;
        double t_fire = t_step_end;
        for (size_t j = 0; j < nevents; j++)
            g_new[j] = events[j].g(t_step_end, y_new, s.params);
        for (;;) {
            int best = -1;
            double tb = t_fire;
            for (size_t j = 0; j < nevents; j++) {
                if (!crosses(events[j].direction, g_prev[j], g_new[j]))
                    continue;
                double te = locate(&events[j], &dense, s.params, t, g_prev[j], t_step_end,
                                   g_new[j], opt->event_tol);
                if (te <= tb && (best < 0 || te < tb)) {
                    best = (int)j;
                    tb = te;
                }
            }
            if (best < 0)
                break;
            /* An event that crossed and crossed back inside the step shows
             * at neither end: look again at each event's sign at tb (the
             * panel that passes the latch, turns and stalls in one step),
             * until none is earlier. */
            for (size_t pass = 0; pass < nevents; pass++) {
                double yb[ODE_MAX_DIM];
                int earlier = -1;
                double te_min = tb;
                ode_dense_eval(&dense, tb, yb);
                for (size_t j = 0; j < nevents; j++) {
                    if ((int)j == best)
                        continue;
                    double gb = events[j].g(tb, yb, s.params);
                    if (!crosses(events[j].direction, g_prev[j], gb))
                        continue;
                    double te = locate(&events[j], &dense, s.params, t, g_prev[j], tb, gb,
                                       opt->event_tol);
                    if (te < te_min) {
                        earlier = (int)j;
                        te_min = te;
                    }
                }
                if (earlier < 0)
                    break;
                best = earlier;
                tb = te_min;
            }
            /* Process the earliest one.  Events before it that the handler
             * lets continue are marked done by moving g_prev past them. */
            double ye[ODE_MAX_DIM];
            ode_dense_eval(&dense, tb, ye);
            stats->events++;
            int act = handler ? handler(best, tb, ye, user) : ODE_EVENT_STOP;
            if (act < 0) {
                status = ODE_ERR_CALLBACK;
                goto done;
            }
            if (act == ODE_EVENT_CONTINUE) {
                g_prev[best] = 0.0; /* already reported in this step */
                continue;
            }
            fired = best;
            t_fire = tb;
            memcpy(y_new, ye, n * sizeof *ye);
            if (act == ODE_EVENT_STOP) {
                stats->stop_event = best;
                status = ODE_STOPPED;
            } else {
                status = ODE_OK; /* restart */
            }
            break;
        }

        dense.t1 = t_fire;
        stats->steps++;
        if (step_cb && step_cb(&dense, user) != 0) {
            status = ODE_ERR_CALLBACK;
            break;
        }
        double fac = ode_control_factor(&ctl, err, 1);
        t = t_fire;
        memcpy(y, y_new, n * sizeof *y);
        stats->t = t;

        if (fired >= 0 && status == ODE_STOPPED)
            break;
        if (fired >= 0) {
            /* restart: the handler changed the system; new first stage,
             * fresh error memory, event signs taken anew at this point */
            if (s.rhs(t, y, k[0], s.params) != 0) {
                status = ODE_ERR_CALLBACK;
                break;
            }
            stats->rhs_evals++;
            if (!all_finite(n, k[0])) {
                status = ODE_ERR_NONFINITE;
                break;
            }
            for (size_t j = 0; j < nevents; j++)
                g_prev[j] = ((int)j == fired) ? 0.0 : events[j].g(t, y, s.params);
            ctl.err_old = 1e-4;
            ctl.log_err_old = log(1e-4);
            if (t >= t_end) {
                status = ODE_OK;
                break;
            }
            continue;
        }
        memcpy(k[0], k[6], n * sizeof k[0][0]); /* FSAL */
        for (size_t j = 0; j < nevents; j++)
            if (g_new[j] != 0.0 || g_prev[j] != 0.0)
                g_prev[j] = g_new[j];
        if (last) {
            status = ODE_OK;
            break;
        }
        h *= fac;
        if (opt->hmax > 0 && h > opt->hmax) h = opt->hmax;
    }
done:
    stats->t = t;
    return status;
}
