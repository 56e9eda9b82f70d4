/* SPDX-License-Identifier: MIT */
/* lti_quad: the integrals of lti.h's closed form over a piece
 * (include/lti_quad.h): the Gramian of phi by expm1, the Lyapunov equation
 * or complex exponentials, and the quadratic integrands from its moments. */
#include "lti_quad.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* (e^z - 1) / z for complex z = x + i y, as (re, im). */
static void cphi1(double x, double y, double h, double *re, double *im)
{
    /* e^{z h} - 1 = expm1(x h) cos(y h) - 2 sin^2(y h / 2) + i e^{x h} sin(y h) */
    double sh = sin(0.5 * y * h);
    double nr = expm1(x * h) * cos(y * h) - 2.0 * sh * sh, ni = exp(x * h) * sin(y * h);
    double d = x * x + y * y;
    *re = (nr * x + ni * y) / d;
    *im = (ni * x - nr * y) / d;
}

/* Gauss-Legendre on [-1, 1], 3, 5 and 8 points (nodes +-x, weights w;
 * Abramowitz and Stegun, Table 25.4).  The error of n points on a piece
 * over which the basis changes by rho h (rho its fastest rate) is about
 * (rho h)^2n / (2n)!: below 1e-16 relative for 3 points at rho h <= 0.01,
 * 5 at <= 0.1 and 8 at <= 0.5, where the closed forms below would cancel
 * (a short piece: a - 1 ~ h). */
static const double GL3_X[2] = { 0.0, 0.77459666924148337704 };
static const double GL3_W[2] = { 0.88888888888888888889, 0.55555555555555555556 };
static const double GL5_X[3] = { 0.0, 0.53846931010568309104, 0.90617984593866399280 };
static const double GL5_W[3] = { 0.56888888888888888889, 0.47862867049936646804, 0.23692688505618908751 };
static const double GL8_X[4] = { 0.18343464249564980494, 0.52553240991632898582, 0.79666647741362673959,
                                 0.96028985649753623168 };
static const double GL8_W[4] = { 0.36268378337836198297, 0.31370664587788728734, 0.22238103445337447054,
                                 0.10122853629037625915 };

static void gl_add(const lti_mode *m, double h, double x, double w, double G[3][3], double I[3])
{
    double phi[3];
    lti_basis(m, 0.5 * h * (1.0 + x), phi);
    w *= 0.5 * h;
    for (int i = 0; i < 3; i++) {
        I[i] += w * phi[i];
        for (int j = 0; j < 3; j++)
            G[i][j] += w * phi[i] * phi[j];
    }
}

/* int phi phi^T and int phi over [0, h] by Gauss-Legendre, RH = rho h */
static void gram_gl(const lti_mode *m, double h, double rh, double G[3][3], double I[3])
{
    memset(G, 0, 9 * sizeof G[0][0]);
    memset(I, 0, 3 * sizeof I[0]);
    const double *X = rh <= 0.01 ? GL3_X : rh <= 0.1 ? GL5_X : GL8_X;
    const double *W = rh <= 0.01 ? GL3_W : rh <= 0.1 ? GL5_W : GL8_W;
    int k = rh <= 0.01 ? 2 : rh <= 0.1 ? 3 : 4;
    for (int q = 0; q < k; q++) {
        if (X[q] == 0.0) {
            gl_add(m, h, 0.0, W[q], G, I);
        } else {
            gl_add(m, h, -X[q], W[q], G, I);
            gl_add(m, h, X[q], W[q], G, I);
        }
    }
}

void lti_quad_gram(const lti_mode *m, double h, lti_quad_ints *g)
{
    lti_quad_gram_phi(m, h, NULL, g);
}

void lti_quad_gram_phi(const lti_mode *m, double h, const double phi_h[LTI_NPHI], lti_quad_ints *g)
{
    double inc[LTI_NPHI], (*G)[3] = g->G, *I = g->I;
    memset(g, 0, sizeof *g);
    if (m->eig) {
        /* int e^{(l_i + l_j) t} = expm1((l_i + l_j) h) / (l_i + l_j) */
        double l[3] = { m->mu, m->lam1, m->lam2 };
        int k0 = m->has_mu ? 0 : 1;
        for (int i = k0; i < 3; i++) {
            I[i] = expm1(l[i] * h) / l[i];
            for (int j = k0; j < 3; j++)
                G[i][j] = expm1((l[i] + l[j]) * h) / (l[i] + l[j]);
        }
        return;
    }
    double al = m->alpha, g2 = m->gam2, de = m->delta;
    double rp = (fabs(al) + sqrt(fabs(g2))) * h, rm = m->has_mu ? fabs(m->mu) * h : 0.0;
    int gl_pair = rp <= 0.5, gl_mu = rm <= 0.5;
    if (gl_pair && gl_mu) {
        gram_gl(m, h, fmax(rp, rm), G, I);
        if (!m->has_mu) {
            I[0] = G[0][0] = G[0][1] = G[0][2] = G[1][0] = G[2][0] = 0.0;
        }
        return;
    }
    if (phi_h)
        memcpy(inc, phi_h, sizeof inc);
    else
        lti_phi(m, h, inc, NULL);
    double ah1 = inc[1], ah = 1.0 + ah1, bh = inc[2];
    if (gl_pair) {
        double Gq[3][3], Iq[3];
        gram_gl(m, h, rp, Gq, Iq);
        for (int i = 1; i < 3; i++) {
            I[i] = Iq[i];
            for (int j = 1; j < 3; j++)
                G[i][j] = Gq[i][j];
        }
    } else {
        /* int (a, b) = N^-1 (z(h) - z(0)), N^-1 = [[al, -g2], [-1, al]] / delta */
        I[1] = (al * ah1 - g2 * bh) / de;
        I[2] = (-ah1 + al * bh) / de;
        if (m->gam2 < 0 && m->gam > fabs(al)) {
            /* a lightly damped pair: a^2 = e^{2 al t} (1 + cos 2 beta t) / 2 and so on */
            double beta = m->gam, I0 = expm1(2.0 * al * h) / (2.0 * al), cr, ci;
            cphi1(2.0 * al, 2.0 * beta, h, &cr, &ci);
            G[1][1] = 0.5 * (I0 + cr);
            G[1][2] = ci / (2.0 * beta);
            G[2][2] = (I0 - cr) / (2.0 * beta * beta);
        } else {
            /* the Lyapunov equation N G + G N^T = z z^T |_0^h */
            double r1 = 0.5 * ah1 * (ah + 1.0), r2 = ah * bh, r3 = 0.5 * bh * bh;
            double g12 = (al * r2 - r1 - g2 * r3) / (2.0 * de);
            G[1][2] = g12;
            G[1][1] = (r1 - g2 * g12) / al;
            G[2][2] = (r3 - g12) / al;
        }
        G[2][1] = G[1][2];
    }
    if (m->has_mu) {
        double mu = m->mu, E = 1.0 + inc[0];
        I[0] = expm1(mu * h) / mu;
        G[0][0] = expm1(2.0 * mu * h) / (2.0 * mu);
        /* int E (a, b) = (N + mu I)^-1 (E z)|_0^h */
        double s = al + mu, dt = s * s - g2, ra = inc[0] + E * ah1, rb = E * bh;
        G[0][1] = G[1][0] = (s * ra - g2 * rb) / dt;
        G[0][2] = G[2][0] = (-ra + s * rb) / dt;
    }
}

void lti_quad_prepare(const lti_mode *m, const double *Q, const double *l, double c0, double *L, double *ceq)
{
    int n = m->n;
    double c = c0;
    for (int i = 0; i < n; i++) {
        double s = 0.0;
        for (int j = 0; j < n; j++)
            s += Q[i * n + j] * m->x_eq[j];
        c += m->x_eq[i] * (s + l[i]);
        L[i] = 2.0 * s + l[i];
    }
    *ceq = c;
}

void lti_quad_moments_of(const lti_piece *p, const lti_quad_ints *g, lti_quad_moments *mo)
{
    const lti_mode *m = p->m;
    int n = m->n, k0 = m->has_mu ? 0 : 1;
    double GW[3][LTI_MAX];
    for (int k = k0; k < 3; k++)
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int l = k0; l < 3; l++)
                s += g->G[k][l] * p->w[l][j];
            GW[k][j] = s;
        }
    for (int i = 0; i < n; i++) {
        double s1 = 0.0;
        for (int k = k0; k < 3; k++)
            s1 += p->w[k][i] * g->I[k];
        mo->m1[i] = s1;
        for (int j = 0; j < n; j++) {
            double s = 0.0;
            for (int k = k0; k < 3; k++)
                s += p->w[k][i] * GW[k][j];
            mo->m2[i][j] = s;
        }
    }
}

double lti_quad_from_moments(int n, const lti_quad_moments *mo, const double *Q, const double *L, double ceq, double h)
{
    double tot = ceq * h;
    for (int i = 0; i < n; i++) {
        double s = L[i] * mo->m1[i];
        for (int j = 0; j < n; j++)
            s += Q[i * n + j] * mo->m2[i][j];
        tot += s;
    }
    return tot;
}

double lti_quad_integral(const lti_piece *p, const double *Q, const double *l, double c0, double h,
                         const lti_quad_ints *g)
{
    double L[LTI_MAX], ceq;
    lti_quad_moments mo;
    lti_quad_prepare(p->m, Q, l, c0, L, &ceq);
    lti_quad_moments_of(p, g, &mo);
    return lti_quad_from_moments(p->m->n, &mo, Q, L, ceq, h);
}
