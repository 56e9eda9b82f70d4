/* SPDX-License-Identifier: MIT */
/* ode: Dormand-Prince 5(4) with FSAL and Rodas4 (Rosenbrock-Wanner), each
 * with its dense output; PI and predictive step control; one event-locating
 * driver for both (see include/ode.h for the layers). */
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

const char *ode_method_name(ode_method m)
{
    return m == ODE_RODAS4 ? "rodas4" : "dp45";
}

int ode_method_parse(const char *s, ode_method *m)
{
    if (strcmp(s, "dp45") == 0) *m = ODE_DP45;
    else if (strcmp(s, "rodas4") == 0) *m = ODE_RODAS4;
    else return -1;
    return 0;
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
    d->method = ODE_DP45;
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
    if (d->method == ODE_RODAS4)
        return s1 * d->r[0][i] + s * (d->r[1][i] + s1 * (d->r[2][i] + s * d->r[3][i]));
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
    if (d->method == ODE_RODAS4) {
        /* y = (1-s) y0 + s B, B = y1 + (1-s) C, C = r3 + s r4 */
        double C = d->r[2][i] + s * d->r[3][i];
        double B = d->r[1][i] + s1 * C, dB = -C + s1 * d->r[3][i];
        return (-d->r[0][i] + B + s * dB) / d->h;
    }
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

/* ---- stepper: Rodas4 ------------------------------------------------------
 * Hairer, E. and Wanner, G., "Solving Ordinary Differential Equations II:
 * Stiff and Differential-Algebraic Problems", 2nd ed., Springer 1996, sec.
 * VI.4 (the method RODAS), with the coefficients exactly as in their RODAS
 * code (rodas.f, ROCOE, METH = 1); they are given there as 16-digit
 * decimals, not as fractions.  The method in the form without matrix-vector
 * products: with W = I/(h gamma) - J,
 *   W u_i = f(t + c_i h, y + sum_j<i a_ij u_j) + sum_j<i (c_ij / h) u_j
 *           + h d_i df/dt,                                   i = 1..6
 * (c_5 = c_6 = 1, d_5 = d_6 = 0).  It is stiffly accurate: the stage-6
 * argument y + sum a_6j u_j = y_hat (3rd order, a_6j = a_5j, a_65 = 1) and
 * y_new = y_hat + u6 (4th order), so the error estimate is u6.  Dense output
 * (RODAS's CONTRO, 3rd order):
 *   y(t0 + s h) = (1-s) y0 + s (y1 + (1-s) (r3 + s r4)),
 *   r3 = sum_j d2j u_j, r4 = sum_j d3j u_j (j = 1..5). */
static const double RG = 0.25; /* gamma */
static const double RC2 = 0.386, RC3 = 0.21, RC4 = 0.63;
static const double RD1 = 0.25, RD2 = -0.1043, RD3 = 0.1035, RD4 = -0.3620000000000023e-01;
static const double RA21 = 1.544;
static const double RA31 = 0.9466785280815826, RA32 = 0.2557011698983284;
static const double RA41 = 3.314825187068521, RA42 = 2.896124015972201,
                    RA43 = 0.9986419139977817;
static const double RA51 = 1.221224509226641, RA52 = 6.019134481288629,
                    RA53 = 12.53708332932087, RA54 = -0.6878860361058950;
static const double RC21 = -5.6688;
static const double RC31 = -2.430093356833875, RC32 = -0.2063599157091915;
static const double RC41 = -0.1073529058151375, RC42 = -9.594562251023355,
                    RC43 = -20.47028614809616;
static const double RC51 = 7.496443313967647, RC52 = -10.24680431464352,
                    RC53 = -33.99990352819905, RC54 = 11.70890893206160;
static const double RC61 = 8.083246795921522, RC62 = -7.981132988064893,
                    RC63 = -31.52159432874371, RC64 = 16.31930543123136,
                    RC65 = -6.058818238834054;
static const double RD21 = 10.12623508344586, RD22 = -7.487995877610167,
                    RD23 = -34.80091861555747, RD24 = -7.992771707568823,
                    RD25 = 1.025137723295662;
static const double RD31 = -0.6762803392801253, RD32 = 6.087714651680015,
                    RD33 = 16.43084320892478, RD34 = 24.76722511418386,
                    RD35 = -6.594389125716872;

/* LU with partial pivoting of the n x n row-major A, in place, U's
 * diagonal stored as its reciprocals (the solves multiply).  0, or -1 if
 * singular. */
static int lu_factor(size_t n, double *a, int *piv)
{
    for (size_t k = 0; k < n; k++) {
        size_t p = k;
        double big = fabs(a[k * n + k]);
        for (size_t i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > big) {
                big = fabs(a[i * n + k]);
                p = i;
            }
        piv[k] = (int)p;
        if (!(big > 0.0) || !isfinite(big))
            return -1;
        if (p != k)
            for (size_t j = 0; j < n; j++) {
                double tmp = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = tmp;
            }
        double inv = 1.0 / a[k * n + k];
        a[k * n + k] = inv;
        for (size_t i = k + 1; i < n; i++) {
            double m = (a[i * n + k] *= inv);
            if (m != 0.0)
                for (size_t j = k + 1; j < n; j++)
                    a[i * n + j] -= m * a[k * n + j];
        }
    }
    return 0;
}

static void lu_solve(size_t n, const double *lu, const int *piv, double *b)
{
    /* the row swaps (whole rows were swapped: L is in its final order),
     * then L z = P b and U x = z */
    for (size_t k = 0; k < n; k++) {
        size_t p = (size_t)piv[k];
        if (p != k) {
            double tmp = b[k];
            b[k] = b[p];
            b[p] = tmp;
        }
    }
    for (size_t k = 0; k < n; k++)
        for (size_t i = k + 1; i < n; i++)
            b[i] -= lu[i * n + k] * b[k];
    for (size_t k = n; k-- > 0;) {
        double s = b[k];
        for (size_t j = k + 1; j < n; j++)
            s -= lu[k * n + j] * b[j];
        b[k] = s * lu[k * n + k];
    }
}

int ode_rodas4_prepare(const ode_system *sys, double t, const double *y, const double *f0,
                       ode_rodas4_work *w)
{
    int rc;
    if (f0)
        memcpy(w->f0, f0, sys->dim * sizeof *f0);
    else if ((rc = sys->rhs(t, y, w->f0, sys->params)) != 0)
        return rc;
    return sys->jac(t, y, w->jac, w->dfdt, sys->params);
}

/* Solve W u = b for one stage, W = I/(h gamma) - J.  The err_dim block by
 * its LU (one factorisation per step, U's reciprocal pivots: no division in
 * the six solves).  A quadrature row q (state past err_dim, zero column)
 * then reads
 *   u_q / (h gamma) - sum_j<ne J_qj u_j = b_q,
 * so it is integrated by the same stages with its exact Jacobian row, and
 * keeps the method's order and stiff accuracy at no extra factorisation. */
static void stage_solve(const ode_system *sys, size_t ne, double hg, const ode_rodas4_work *w,
                        double *b)
{
    size_t n = sys->dim;
    lu_solve(ne, w->lu, w->piv, b);
    for (size_t q = ne; q < n; q++) {
        double s = b[q];
        for (size_t j = 0; j < ne; j++)
            s += w->jac[q * n + j] * b[j];
        b[q] = hg * s;
    }
}

int ode_rodas4_step(const ode_system *sys, double t, const double *y, double h,
                    ode_rodas4_work *w, double *y_new, double *y_err)
{
    const size_t n = sys->dim;
    const size_t ne = (sys->err_dim == 0 || sys->err_dim > n) ? n : sys->err_dim;
    const double hg = h * RG, ih = 1.0 / h;
    double yt[ODE_MAX_DIM], ft[ODE_MAX_DIM];
    double (*u)[ODE_MAX_DIM] = w->u;
    size_t i;
    int rc;

    for (i = 0; i < ne; i++) {
        for (size_t j = 0; j < ne; j++)
            w->lu[i * ne + j] = -w->jac[i * n + j];
        w->lu[i * ne + i] += 1.0 / hg;
    }
    if (lu_factor(ne, w->lu, w->piv) != 0) {
        for (i = 0; i < n; i++)
            y_new[i] = y[i], y_err[i] = HUGE_VAL;
        return 0;
    }

    for (i = 0; i < n; i++)
        u[0][i] = w->f0[i] + h * RD1 * w->dfdt[i];
    stage_solve(sys, ne, hg, w, u[0]);

    for (i = 0; i < n; i++)
        yt[i] = y[i] + RA21 * u[0][i];
    if ((rc = sys->rhs(t + RC2 * h, yt, ft, sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        u[1][i] = ft[i] + h * RD2 * w->dfdt[i] + ih * RC21 * u[0][i];
    stage_solve(sys, ne, hg, w, u[1]);

    for (i = 0; i < n; i++)
        yt[i] = y[i] + RA31 * u[0][i] + RA32 * u[1][i];
    if ((rc = sys->rhs(t + RC3 * h, yt, ft, sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        u[2][i] = ft[i] + h * RD3 * w->dfdt[i] + ih * (RC31 * u[0][i] + RC32 * u[1][i]);
    stage_solve(sys, ne, hg, w, u[2]);

    for (i = 0; i < n; i++)
        yt[i] = y[i] + RA41 * u[0][i] + RA42 * u[1][i] + RA43 * u[2][i];
    if ((rc = sys->rhs(t + RC4 * h, yt, ft, sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        u[3][i] = ft[i] + h * RD4 * w->dfdt[i]
                  + ih * (RC41 * u[0][i] + RC42 * u[1][i] + RC43 * u[2][i]);
    stage_solve(sys, ne, hg, w, u[3]);

    for (i = 0; i < n; i++)
        yt[i] = y[i] + RA51 * u[0][i] + RA52 * u[1][i] + RA53 * u[2][i] + RA54 * u[3][i];
    if ((rc = sys->rhs(t + h, yt, ft, sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        u[4][i] = ft[i] + ih * (RC51 * u[0][i] + RC52 * u[1][i] + RC53 * u[2][i]
                                + RC54 * u[3][i]);
    stage_solve(sys, ne, hg, w, u[4]);

    for (i = 0; i < n; i++)
        yt[i] += u[4][i]; /* the embedded (3rd-order) solution */
    if ((rc = sys->rhs(t + h, yt, ft, sys->params)) != 0) return rc;
    for (i = 0; i < n; i++)
        u[5][i] = ft[i] + ih * (RC61 * u[0][i] + RC62 * u[1][i] + RC63 * u[2][i]
                                + RC64 * u[3][i] + RC65 * u[4][i]);
    stage_solve(sys, ne, hg, w, u[5]);

    for (i = 0; i < n; i++) {
        y_new[i] = yt[i] + u[5][i];
        y_err[i] = u[5][i];
    }
    return 0;
}

void ode_rodas4_dense_build(ode_dense *d, size_t dim, double t0, double h, const double *y0,
                            const double *y1, const ode_rodas4_work *w)
{
    const double (*u)[ODE_MAX_DIM] = w->u;
    d->method = ODE_RODAS4;
    d->dim = dim;
    d->t0 = t0;
    d->h = h;
    d->t1 = t0 + h;
    for (size_t i = 0; i < dim; i++) {
        d->r[0][i] = y0[i];
        d->r[1][i] = y1[i];
        d->r[2][i] = RD21 * u[0][i] + RD22 * u[1][i] + RD23 * u[2][i] + RD24 * u[3][i]
                     + RD25 * u[4][i];
        d->r[3][i] = RD31 * u[0][i] + RD32 * u[1][i] + RD33 * u[2][i] + RD34 * u[3][i]
                     + RD35 * u[4][i];
        d->r[4][i] = 0.0;
    }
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
    ode_control_reset(c);
}

void ode_control_reset(ode_control *c)
{
    c->err_old = 1e-4;
    c->log_err_old = log(1e-4);
    c->h_acc = 0.0;
    c->err_acc = 1e-2;
    c->rejected = 0;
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

double ode_control_factor_pred(ode_control *c, double err, double h, int accepted)
{
    /* Gustafsson's predictive controller, RODAS's form: see ode.h */
    /* q = 4: x^(1/q) = sqrt(sqrt(x)), cheaper than pow */
    double fac = err > 0.0 ? sqrt(sqrt(err)) / c->safety : 1.0 / c->fac_max;
    if (accepted) {
        if (c->h_acc > 0.0 && err > 0.0) {
            double pred = (c->h_acc / h) * sqrt(sqrt(err * err / c->err_acc)) / c->safety;
            if (pred > fac) fac = pred;
        }
        c->h_acc = h;
        c->err_acc = fmax(1e-2, err);
    }
    double r = 1.0 / fac;
    if (r < c->fac_min) r = c->fac_min;
    if (r > c->fac_max) r = c->fac_max;
    if (accepted && c->rejected && r > 1.0) r = 1.0;
    if (!accepted && r > 1.0) r = 1.0;
    c->rejected = !accepted;
    return r;
}

/* ---- driver ------------------------------------------------------------- */
/* The initial step, the events' location, and the driver itself: a trial
 * step (trial_step), the events of an accepted step (step_events,
 * earliest_event), a restart after one (restart), and the step loop
 * around them (ode_solve). */

void ode_options_default(ode_options *o)
{
    o->rtol = 1e-6;
    o->atol = 1e-9;
    o->h0 = 0.0;
    o->hmax = 0.0;
    o->hmax_fn = NULL;
    o->event_restep = 0;
    o->max_steps = 1000000;
    o->event_tol = 1e-12;
    o->method = ODE_DP45;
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
 * then h1 = (0.01 / max(|f0|, |f'|))^(1/p) for a method of order p,
 * h = min(100 h0, h1). */
static double initial_step(const ode_system *sys, const ode_control *c, double t0,
                           const double *y0, const double *f0, double span, double hmax,
                           double order, size_t *evals)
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
    double h1 = (dm <= 1e-15) ? fmax(1e-6, h * 1e-3) : pow(0.01 / dm, 1.0 / order);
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

static int crosses(int direction, double g0, double g1);

/* The state at an event EV at t + h taken by a step of its own from (t, y)
 * (event_restep) instead of the step's interpolant: kept when the step is
 * accurate and has crossed EV (from G0) as the interpolant has.  K[0] holds
 * f(t, y) (DP45), RW is prepared at (t, y) (Rodas4); k[6], the next step's
 * first stage, is kept as it was. */
static void restep(const ode_system *s, int rodas, double t, const double *y, double h,
                   double k[7][ODE_MAX_DIM], ode_rodas4_work *rw, ode_control *ctl, size_t en,
                   const ode_event *ev, double g0, double *ye, ode_stats *st)
{
    double yn[ODE_MAX_DIM], err[ODE_MAX_DIM], k6[ODE_MAX_DIM];
    size_t n = s->dim;
    memcpy(k6, k[6], n * sizeof *k6);
    int rc = rodas ? ode_rodas4_step(s, t, y, h, rw, yn, err) : ode_dp45_step(s, t, y, h, k, yn, err);
    st->rhs_evals += rodas ? 5 : 6;
    if (rc == 0 && all_finite(n, yn) && all_finite(en, err) && ode_error_norm(ctl, en, y, yn, err) <= 1.0
        && crosses(ev->direction, g0, ev->g(t + h, yn, s->params)))
        memcpy(ye, yn, n * sizeof *yn);
    memcpy(k[6], k6, n * sizeof *k6);
}

/* The driver's state through one ode_solve: the system, the events, the
 * stages of the step in hand and the step control. */
typedef struct drive {
    ode_system s;                 /* the caller's, err_dim resolved to en     */
    const ode_options *opt;
    const ode_event *events;
    size_t nevents;
    ode_event_handler handler;    /* NULL: every event stops                  */
    void *user;                   /* the handler's and step callback's        */
    ode_stats *stats;
    size_t n, en;                 /* states; error-controlled states          */
    int rodas;                    /* Rodas4 (else DP45)                       */
    int fresh;                    /* Rodas4: 1 take f and the Jacobian at
                                     (t, y); 2 the same, with f(t, y) already
                                     in k[0]; 0 both are current              */
    double k[7][ODE_MAX_DIM];     /* DP45's stages: k[0] = f(t, y), k[6] FSAL */
    double y_new[ODE_MAX_DIM];    /* the step's end state ...                 */
    double y_err[ODE_MAX_DIM];    /* ... and its error estimate               */
    double g_prev[ODE_MAX_DIM];   /* the event functions at the step's start  */
    double g_new[ODE_MAX_DIM];    /* ... and at its end                       */
    ode_rodas4_work rw;           /* Rodas4 only                              */
    ode_control ctl;
    ode_dense dense;              /* the accepted step's interpolant          */
} drive;

/* One trial step of H from (T, Y) into y_new and y_err (Rodas4 first takes
 * f and the Jacobian when they are not current); *ERR its error norm,
 * HUGE_VAL when the result is not finite.  ODE_OK, or the failure that
 * ends the solve. */
static ode_status trial_step(drive *d, double t, const double *y, double h, double *err)
{
    size_t n = d->n;
    int rc;
    if (d->rodas) {
        if (d->fresh) {
            /* f(t, y) is k[0] (the first step, or after a restart) or
             * is evaluated here */
            rc = ode_rodas4_prepare(&d->s, t, y, d->fresh == 2 ? d->k[0] : NULL, &d->rw);
            d->stats->rhs_evals += d->fresh == 2 ? 0 : 1;
            d->stats->jac_evals++;
            if (rc != 0)
                return ODE_ERR_CALLBACK;
            if (!all_finite(n, d->rw.f0) || !all_finite(n * n, d->rw.jac) || !all_finite(n, d->rw.dfdt))
                return ODE_ERR_NONFINITE;
            d->fresh = 0;
        }
        rc = ode_rodas4_step(&d->s, t, y, h, &d->rw, d->y_new, d->y_err);
        d->stats->rhs_evals += 5;
    } else {
        rc = ode_dp45_step(&d->s, t, y, h, d->k, d->y_new, d->y_err);
        d->stats->rhs_evals += 6;
    }
    if (rc != 0)
        return ODE_ERR_CALLBACK;
    *err = all_finite(n, d->y_new) && (d->rodas || all_finite(n, d->k[6])) && all_finite(d->en, d->y_err)
               ? ode_error_norm(&d->ctl, d->en, y, d->y_new, d->y_err)
               : HUGE_VAL;
    return ODE_OK;
}

/* The earliest event that crosses in the accepted step from T (signs
 * g_prev) to T_STEP_END (g_new) no later than T_FIRE, or -1; *TB_OUT its
 * time. */
static int earliest_event(const drive *d, double t, double t_step_end, double t_fire, double *tb_out)
{
    const ode_event *events = d->events;
    int best = -1;
    double tb = t_fire;
    for (size_t j = 0; j < d->nevents; j++) {
        if (!crosses(events[j].direction, d->g_prev[j], d->g_new[j]))
            continue;
        double te = locate(&events[j], &d->dense, d->s.params, t, d->g_prev[j], t_step_end, d->g_new[j],
                           d->opt->event_tol);
        if (te <= tb && (best < 0 || te < tb)) {
            best = (int)j;
            tb = te;
        }
    }
    if (best < 0)
        return -1;
    /* An event that crossed and crossed back inside the step shows at
     * neither end: look again at each event's sign at tb (the panel that
     * passes the latch, turns and stalls in one step), until none is
     * earlier. */
    for (size_t pass = 0; pass < d->nevents; pass++) {
        double yb[ODE_MAX_DIM];
        int earlier = -1;
        double te_min = tb;
        ode_dense_eval(&d->dense, tb, yb);
        for (size_t j = 0; j < d->nevents; j++) {
            if ((int)j == best)
                continue;
            double gb = events[j].g(tb, yb, d->s.params);
            if (!crosses(events[j].direction, d->g_prev[j], gb))
                continue;
            double te = locate(&events[j], &d->dense, d->s.params, t, d->g_prev[j], tb, gb, d->opt->event_tol);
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
    *tb_out = tb;
    return best;
}

/* The events of the step accepted from (T, Y) to T_STEP_END, earliest
 * first, each to the handler: the first that stops or restarts ends the
 * step at its time *T_FIRE, with y_new the state there and *STATUS
 * ODE_STOPPED or ODE_OK (a restart).  Events before it that the handler
 * lets continue are marked done by moving g_prev past them.  Returns the
 * event that ended the step, -1 for none, -2 when the handler failed
 * (*STATUS ODE_ERR_CALLBACK). */
static int step_events(drive *d, double t, const double *y, double t_step_end, double *t_fire,
                       ode_status *status)
{
    size_t n = d->n;
    *t_fire = t_step_end;
    for (size_t j = 0; j < d->nevents; j++)
        d->g_new[j] = d->events[j].g(t_step_end, d->y_new, d->s.params);
    for (;;) {
        double tb, ye[ODE_MAX_DIM];
        int best = earliest_event(d, t, t_step_end, *t_fire, &tb);
        if (best < 0)
            return -1;
        /* process the earliest one */
        ode_dense_eval(&d->dense, tb, ye);
        if (d->opt->event_restep && tb > t && tb < t_step_end)
            restep(&d->s, d->rodas, t, y, tb - t, d->k, &d->rw, &d->ctl, d->en, &d->events[best],
                   d->g_prev[best], ye, d->stats);
        d->stats->events++;
        int act = d->handler ? d->handler(best, tb, ye, d->user) : ODE_EVENT_STOP;
        if (act < 0) {
            *status = ODE_ERR_CALLBACK;
            return -2;
        }
        if (act == ODE_EVENT_CONTINUE) {
            d->g_prev[best] = 0.0; /* already reported in this step */
            continue;
        }
        *t_fire = tb;
        memcpy(d->y_new, ye, n * sizeof *ye);
        if (act == ODE_EVENT_STOP) {
            d->stats->stop_event = best;
            *status = ODE_STOPPED;
        } else {
            *status = ODE_OK; /* restart */
        }
        return best;
    }
}

/* After event FIRED restarted at (T, Y) -- the handler changed the system:
 * a new first stage, fresh error memory, the event signs taken anew at this
 * point (FIRED's as 0: it has happened) and, for Rodas4, a new Jacobian.
 * ODE_OK, or the failure that ends the solve. */
static ode_status restart(drive *d, double t, const double *y, int fired)
{
    if (d->s.rhs(t, y, d->k[0], d->s.params) != 0)
        return ODE_ERR_CALLBACK;
    d->stats->rhs_evals++;
    if (!all_finite(d->n, d->k[0]))
        return ODE_ERR_NONFINITE;
    for (size_t j = 0; j < d->nevents; j++)
        d->g_prev[j] = ((int)j == fired) ? 0.0 : d->events[j].g(t, y, d->s.params);
    ode_control_reset(&d->ctl);
    d->fresh = 2; /* Rodas4: f(t, y) is k[0]; a new Jacobian */
    return ODE_OK;
}

ode_status ode_solve(const ode_system *sys, double t0, double *y, double t_end,
                     const ode_options *opt, const ode_event *events, size_t nevents,
                     ode_event_handler handler, ode_step_callback step_cb, void *user,
                     ode_stats *stats)
{
    drive d;
    ode_status status = ODE_OK;
    size_t n = sys ? sys->dim : 0;
    double t = t0, h;
    int last = 0;
    const int rodas = opt->method == ODE_RODAS4;

    memset(stats, 0, sizeof *stats);
    stats->t = t0;
    stats->stop_event = -1;
    if (!sys || !sys->rhs || n == 0 || n > ODE_MAX_DIM || !(t_end > t0) ||
        !(opt->rtol > 0) || !(opt->atol > 0) || nevents > ODE_MAX_DIM || opt->max_steps == 0 ||
        (opt->method != ODE_DP45 && opt->method != ODE_RODAS4) || (rodas && !sys->jac))
        return ODE_ERR_BADARG;
    d.n = n;
    d.en = (sys->err_dim == 0 || sys->err_dim > n) ? n : sys->err_dim;
    d.s = *sys;
    d.s.err_dim = d.en;
    d.opt = opt;
    d.events = events;
    d.nevents = nevents;
    d.handler = handler;
    d.user = user;
    d.stats = stats;
    d.rodas = rodas;
    d.fresh = 2;
    ode_control_init(&d.ctl, opt->rtol, opt->atol);
    if (rodas)
        d.ctl.fac_max = 6.0; /* RODAS's bounds: 0.2 <= h_new / h <= 6 */

    if (d.s.rhs(t, y, d.k[0], d.s.params) != 0) return ODE_ERR_CALLBACK;
    stats->rhs_evals++;
    if (!all_finite(n, y) || !all_finite(n, d.k[0])) return ODE_ERR_NONFINITE;
    for (size_t j = 0; j < nevents; j++)
        d.g_prev[j] = events[j].g(t, y, d.s.params);

    h = opt->h0 > 0 ? opt->h0
                    : initial_step(&d.s, &d.ctl, t, y, d.k[0], t_end - t0, opt->hmax,
                                   rodas ? 4.0 : 5.0, &stats->rhs_evals);
    if (opt->hmax > 0 && h > opt->hmax) h = opt->hmax;

    for (;;) {
        if (stats->steps + stats->rejected >= opt->max_steps) {
            status = ODE_ERR_MAX_STEPS;
            break;
        }
        if (opt->hmax_fn) {
            double hm = opt->hmax_fn(t, y, d.s.params);
            if (hm > 0 && h > hm)
                h = hm;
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
        double err;
        if ((status = trial_step(&d, t, y, h, &err)) != ODE_OK)
            break;
        if (!(err <= 1.0)) {
            /* rejected: y, k[0] and the Jacobian are untouched; shrink and
             * retry */
            stats->rejected++;
            if (!isfinite(err))
                h *= d.ctl.fac_min;
            else
                h *= rodas ? ode_control_factor_pred(&d.ctl, err, h, 0) : ode_control_factor(&d.ctl, err, 0);
            continue;
        }

        /* accepted */
        if (rodas)
            ode_rodas4_dense_build(&d.dense, n, t, h, y, d.y_new, &d.rw);
        else
            ode_dense_build(&d.dense, n, t, h, y, d.y_new, d.k);
        double t_step_end = last ? t_end : t + h, t_fire;

        /* events: the earliest crossing that stops or restarts ends the step */
        int fired = step_events(&d, t, y, t_step_end, &t_fire, &status);
        if (fired == -2)
            goto done;

        d.dense.t1 = t_fire;
        stats->steps++;
        if (step_cb && step_cb(&d.dense, user) != 0) {
            status = ODE_ERR_CALLBACK;
            break;
        }
        double fac = rodas ? ode_control_factor_pred(&d.ctl, err, h, 1) : ode_control_factor(&d.ctl, err, 1);
        t = t_fire;
        memcpy(y, d.y_new, n * sizeof *y);
        stats->t = t;

        if (fired >= 0 && status == ODE_STOPPED)
            break;
        if (fired >= 0) {
            if ((status = restart(&d, t, y, fired)) != ODE_OK)
                break;
            if (t >= t_end) {
                status = ODE_OK;
                break;
            }
            continue;
        }
        if (rodas)
            d.fresh = 1;
        else
            memcpy(d.k[0], d.k[6], n * sizeof d.k[0][0]); /* FSAL */
        for (size_t j = 0; j < nevents; j++)
            if (d.g_new[j] != 0.0 || d.g_prev[j] != 0.0)
                d.g_prev[j] = d.g_new[j];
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
