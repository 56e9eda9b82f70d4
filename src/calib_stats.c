/* SPDX-License-Identifier: MIT */
/* calib_stats: the calibration fit's small dense linear algebra and its
 * statistics at the fit (condition, covariance, sigmas, correlations,
 * identifiability); see include/calib_stats.h.  No state: reentrant. */
#include "calib_stats.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- small dense linear algebra (n <= CALIB_STATS_MAX) ------------------ */

int calib_stats_solve(size_t n, const double *A_in, const double *b_in, double *x)
{
    double A[CALIB_STATS_MAX][CALIB_STATS_MAX + 1];
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < n; j++)
            A[i][j] = A_in[i * n + j];
        A[i][n] = b_in[i];
    }
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(A[r][c]) > fabs(A[piv][c]))
                piv = r;
        if (!(fabs(A[piv][c]) > 0))
            return -1;
        if (piv != c)
            for (size_t j = 0; j <= n; j++) {
                double t = A[c][j];
                A[c][j] = A[piv][j];
                A[piv][j] = t;
            }
        for (size_t r = c + 1; r < n; r++) {
            double m = A[r][c] / A[c][c];
            for (size_t j = c; j <= n; j++)
                A[r][j] -= m * A[c][j];
        }
    }
    for (size_t i = n; i-- > 0;) {
        double s = A[i][n];
        for (size_t j = i + 1; j < n; j++)
            s -= A[i][j] * x[j];
        x[i] = s / A[i][i];
    }
    return 0;
}

/* Eigenvalues of the symmetric n x n matrix S by cyclic Jacobi rotations. */
static void sym_eigen(size_t n, const double *S, double *ev)
{
    double a[CALIB_STATS_MAX][CALIB_STATS_MAX];
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < n; j++)
            a[i][j] = S[i * n + j];
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0;
        for (size_t i = 0; i < n; i++)
            for (size_t j = i + 1; j < n; j++)
                off += a[i][j] * a[i][j];
        if (off < 1e-300)
            break;
        for (size_t pi = 0; pi < n; pi++)
            for (size_t q = pi + 1; q < n; q++) {
                if (a[pi][q] == 0)
                    continue;
                /* the rotation that zeroes a[pi][q] (Golub & Van Loan 8.4) */
                double th = (a[q][q] - a[pi][pi]) / (2 * a[pi][q]);
                double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (size_t k = 0; k < n; k++) {
                    double akp = a[k][pi], akq = a[k][q];
                    a[k][pi] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (size_t k = 0; k < n; k++) {
                    double apk = a[pi][k], aqk = a[q][k];
                    a[pi][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
    }
    for (size_t i = 0; i < n; i++)
        ev[i] = a[i][i];
}

void calib_stats_normal(size_t m, size_t p, const double *J, const double *w, double *A, double *g)
{
    for (size_t a = 0; a < p; a++) {
        if (g) {
            g[a] = 0;
            for (size_t i = 0; i < m; i++)
                g[a] += J[i * p + a] * w[i];
        }
        for (size_t b = 0; A && b < p; b++) {
            double s = 0;
            for (size_t i = 0; i < m; i++)
                s += J[i * p + a] * J[i * p + b];
            A[a * p + b] = s;
        }
    }
}

/* ---- the statistics at the fit ------------------------------------------ */

/* The condition number of the column-normalised J from A = J^T J:
 *   N_ab = A_ab / (|J_a| |J_b|),  |J_k| = sqrt(A_kk),  cond = sqrt(ev_max / ev_min)
 * (the eigenvalues of N are the squared singular values of the normalised
 * J).  A key without a derivative, or one that moves no residual, is not
 * identified (OUT->why says which); its column counts as zero. */
static void condition_of(const calib_stats_in *in, const double *A, calib_stats *out)
{
    size_t p = in->p;
    double N[CALIB_STATS_MAX * CALIB_STATS_MAX], norm[CALIB_STATS_MAX];
    for (size_t k = 0; k < p; k++) {
        norm[k] = sqrt(A[k * p + k]);
        out->sigma[k] = NAN;
        if (in->no_deriv & (1u << k)) {
            out->identifiable = 0;
            snprintf(out->why, sizeof out->why, "no derivative in %s at the fit: the runs on both sides "
                     "of it do not latch (or the solver fails there)", in->names[k]);
            norm[k] = 0;
        } else if (!(norm[k] > 1e-9)) {
            out->identifiable = 0;
            snprintf(out->why, sizeof out->why, "%s does not change the measured quantities", in->names[k]);
        }
    }
    for (size_t a = 0; a < p; a++)
        for (size_t b = 0; b < p; b++)
            N[a * p + b] = norm[a] > 0 && norm[b] > 0 ? A[a * p + b] / (norm[a] * norm[b]) : 0;
    double ev[CALIB_STATS_MAX], emin = HUGE_VAL, emax = 0;
    sym_eigen(p, N, ev);
    for (size_t k = 0; k < p; k++) {
        emin = fmin(emin, ev[k]);
        emax = fmax(emax, ev[k]);
    }
    out->condition = emin > 0 ? sqrt(emax / emin) : HUGE_VAL;
}

/* From the covariance COV = (J^T J)^-1: the correlations rho_ab =
 * Cov_ab / sqrt(Cov_aa Cov_bb) (above corr_max the keys are not
 * identified) and the sigmas, s_k sqrt(Cov_kk) with known sigmas, else
 * scaled by the residuals, s_k sqrt(2 cost / (m - p) Cov_kk). */
static void sigmas_of(const calib_stats_in *in, const double *cov, calib_stats *out)
{
    size_t m = in->m, p = in->p;
    for (size_t a = 0; a < p; a++)
        for (size_t b = a + 1; b < p; b++) {
            double rho = cov[a * p + b] / sqrt(cov[a * p + a] * cov[b * p + b]);
            if (fabs(rho) > out->max_corr)
                out->max_corr = fabs(rho);
            if (fabs(rho) > in->corr_max && out->identifiable) {
                out->identifiable = 0;
                snprintf(out->why, sizeof out->why, "%s and %s trade off (correlation %.6f): "
                         "measure at more R_ext values", in->names[a], in->names[b], rho);
            }
        }
    /* known sigmas: the covariance itself; else scaled by the residuals */
    if (in->all_sigma || m > p)
        for (size_t k = 0; k < p; k++)
            if (!in->held[k] && cov[k * p + k] >= 0 && isfinite(out->condition))
                out->sigma[k] = in->s[k] * sqrt((in->all_sigma ? 1.0 : 2 * in->cost / (double)(m - p)) *
                                                cov[k * p + k]);
}

void calib_stats_at_fit(const calib_stats_in *in, calib_stats *out)
{
    size_t m = in->m, p = in->p;
    double A[CALIB_STATS_MAX * CALIB_STATS_MAX], cov[CALIB_STATS_MAX * CALIB_STATS_MAX];
    memset(out, 0, sizeof *out);
    calib_stats_normal(m, p, in->J, NULL, A, NULL);
    out->identifiable = 1;
    condition_of(in, A, out);
    /* (J^T J)^-1, column by column */
    int inv_ok = 1;
    for (size_t c = 0; c < p && inv_ok; c++) {
        double ecol[CALIB_STATS_MAX] = { 0 }, col[CALIB_STATS_MAX];
        ecol[c] = 1;
        if (calib_stats_solve(p, A, ecol, col) != 0)
            inv_ok = 0;
        for (size_t r = 0; r < p && inv_ok; r++)
            cov[r * p + c] = col[r];
    }
    if (m < p) {
        out->identifiable = 0;
        snprintf(out->why, sizeof out->why, "%zu measurement%s for %zu keys: the keys trade off",
                 m, m == 1 ? "" : "s", p);
    } else if (!inv_ok || !isfinite(out->condition)) {
        out->identifiable = 0;
        if (!out->why[0])
            snprintf(out->why, sizeof out->why, "the Jacobian is singular: the keys trade off");
    }
    if (!inv_ok || !isfinite(out->condition))
        snprintf(out->sigma_why, sizeof out->sigma_why, "J^T J is singular: %.300s", out->why);
    else if (m <= p && !in->all_sigma)
        snprintf(out->sigma_why, sizeof out->sigma_why, "%zu measurement%s for %zu key%s, and not every "
                 "measurement gives its uncertainty (write e.g. deploy_time=10s+-0.2s)", m, m == 1 ? "" : "s",
                 p, p == 1 ? "" : "s");
    if (inv_ok)
        sigmas_of(in, cov, out);
    /* keys the data do not identify have no uncertainty worth printing: with
       a correlation above corr_max, (J^T J)^-1's diagonal measures the
       conditioning, not the data (a "+/- 0.1" beside "identifiable: NO") */
    if (!out->identifiable) {
        for (size_t k = 0; k < p; k++)
            out->sigma[k] = NAN;
        if (!out->sigma_why[0])
            snprintf(out->sigma_why, sizeof out->sigma_why, "the data do not identify the keys (see identifiable)");
    }
}
