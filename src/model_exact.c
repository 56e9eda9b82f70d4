/* SPDX-License-Identifier: MIT */
/* model_exact: the run by the closed form between events
 * (include/model_exact.h, lti.h). */
#include "model_exact.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lti.h"
#include "lti_quad.h"
#include "lti_root.h"

/* ---- the exact solver (simulation.solver = "exact") ----------------------
 * Within a mode (direction, gear mode, the latch's pieces, the Coulomb
 * torques) the system is x' = A x + b, solved in closed form by lti (see
 * include/lti.h): A is the analytic Jacobian's state block and b = rhs(0);
 * every event function but the rest energy is affine in the state, c . x
 * + d with d its value at 0 and c_j its value at the unit vector e_j less
 * d; every quadrature's integrand is quadratic, x^T Q x + l . x + c0 from
 * its values at 0, +-e_j and e_i + e_j.  So the physics is the same
 * right-hand side and the same event functions as the step-by-step
 * solvers', read off as matrices.  Each piece runs to the first event (the
 * lti root search cannot step over one), and the handlers of the step-by-
 * step path (model_event_handle) decide the next mode.  The rest energy V is
 * non-increasing within a mode (model_sys_rest_gap): it can have fallen below its
 * band within a piece only if it is below at the piece's end, where it is
 * looked at, then located by bisection.  Peaks are the closed form's
 * stationary points (roots of the derivative), the ledger's integrals are
 * lti's closed-form integrals, samples the closed form at their times. */

#define EXACT_NQ 8 /* quadratures: w^2, path, i^2, gear, air, latch, cam */
#define EXACT_CACHE 32 /* modes kept: direction, gear mode and the latch's pieces */

typedef struct exact_piece {
    lti_piece pc;
    int n;                      /* states: 2 (reduced) or 3 (full)          */
    double t0;                  /* the piece's start, absolute time          */
    double x0[ODE_MAX_DIM];     /* the whole state there, quadratures too    */
    model_result *r;            /* the run's result (its peaks so far)       */
} exact_piece;

/* The piece's state at absolute time T (quadratures: as at the start). */
static void exact_at(const void *src, double t, double *y)
{
    const exact_piece *e = src;
    memcpy(y, e->x0, sizeof e->x0);
    lti_state(&e->pc, t - e->t0, y, NULL);
}

/* The functions whose peaks a run reports, each affine within a piece:
 * the speed, the current (full model), the latch's contact torques and the
 * gear's signed output torque (compliant latch). */
enum { W_SPEED, W_CURRENT, W_TAU_STOP, W_TAU_PAWL, W_TAU_GEAR, W_COUNT };

static double ev_tau_stop(double t, const double *y, void *params)
{
    (void)t;
    model_sys_latch_eval L;
    model_sys_latch_contact(params, y[0], y[1], &L);
    return L.tau_stop;
}

static double ev_tau_pawl(double t, const double *y, void *params)
{
    (void)t;
    model_sys_latch_eval L;
    model_sys_latch_contact(params, y[0], y[1], &L);
    return L.tau_pawl;
}

static double ev_tau_gear(double t, const double *y, void *params)
{
    (void)t;
    const model_sys_ctx *c = params;
    double S, q;
    model_sys_torques(c, y, model_sys_current(c, y), &S, &q);
    double wdot = (S - c->fn * q) * c->inv_j;
    return c->fn * (c->p->J_r * c->p->n * wdot + q);
}

static double ev_speed(double t, const double *y, void *params)
{
    (void)t;
    (void)params;
    return y[1];
}

static double ev_current(double t, const double *y, void *params)
{
    (void)t;
    return model_sys_current(params, y);
}

static const ode_event_fn watch_fn[W_COUNT] = { ev_speed, ev_current, ev_tau_stop, ev_tau_pawl, ev_tau_gear };

/* The result watched function K's peak goes to. */
static double *peak_of(model_result *r, int k)
{
    return k == W_SPEED ? &r->peak_speed
           : k == W_CURRENT ? &r->peak_current
           : k == W_TAU_GEAR ? &r->gear_peak_torque
                             : &r->latch_peak_torque;
}

/* Whether the run reports watched function K's peak: the current only in
 * the full model, the torques only with a compliant latch. */
static int watched(const model_sys_ctx *c, int k)
{
    return !((k == W_CURRENT && !c->full) || (k >= W_TAU_STOP && !c->compliant));
}

/* One mode as the closed form needs it, read off the right-hand side and
 * the event functions once (they are affine, the integrands quadratic, in
 * the state) and kept for the mode's next pieces. */
/* What rhs and the event functions depend on beyond P: a mode. */
typedef struct exact_key {
    int dir, backdrive, reg_stop, reg_pawl, armed, contacted, in_cam;
    double T_out_now;
} exact_key;

static exact_key key_of(const model_sys_ctx *c)
{
    exact_key k = { c->dir, c->backdrive, c->reg_stop, c->reg_pawl, c->armed, c->contacted, c->in_cam,
                    c->T_out_now };
    return k;
}

static int key_eq(const exact_key *a, const exact_key *b)
{
    return a->dir == b->dir && a->backdrive == b->backdrive && a->reg_stop == b->reg_stop
           && a->reg_pawl == b->reg_pawl && a->armed == b->armed && a->contacted == b->contacted
           && a->in_cam == b->in_cam && a->T_out_now == b->T_out_now;
}

typedef struct exact_mode {
    int used;
    unsigned long stamp;          /* last use, for replacement              */
    exact_key key;
    lti_status st;                /* LTI_OK, or why the closed form cannot  */
    lti_mode m;
    double ev_c[EV_ALL][3], ev_d[EV_ALL];   /* event j: ev_c . x + ev_d    */
    double ev_ka[EV_ALL], ev_na[EV_ALL];    /* and its mode part (lti_fn_eq) */
    double w_c[W_COUNT][3], w_d[W_COUNT];   /* the peaks' functions        */
    double w_ka[W_COUNT], w_na[W_COUNT];
    double Q[EXACT_NQ][9], l[EXACT_NQ][3], c0[EXACT_NQ]; /* quadrature k's
                                     integrand x^T Q x + l . x + c0       */
    double L[EXACT_NQ][3], ceq[EXACT_NQ]; /* and lti_quad_prepare's terms  */
} exact_mode;

typedef struct exact_cache {
    exact_mode mode[EXACT_CACHE];
    unsigned long clock;
} exact_cache;

/* c . x + d of the affine function EV: d its value at 0, c_j at e_j less d. */
static void affine_of(ode_event_fn ev, model_sys_ctx *c, int n, double *cv, double *d)
{
    double y[ODE_MAX_DIM] = { 0 };
    *d = ev(0.0, y, c);
    cv[0] = cv[1] = cv[2] = 0.0;
    for (int j = 0; j < n; j++) {
        y[j] = 1.0;
        cv[j] = ev(0.0, y, c) - *d;
        y[j] = 0.0;
    }
}

/* The quadratures' integrands (rhs's entries from N on) at a state with
 * only y[i] (and y[j]) set. */
static void quad_at(model_sys_ctx *c, int n, int i, double vi, int j, double vj, double *out)
{
    double y[ODE_MAX_DIM] = { 0 }, dy[ODE_MAX_DIM];
    if (i >= 0)
        y[i] += vi;
    if (j >= 0)
        y[j] += vj;
    model_sys_rhs(0.0, y, dy, c);
    for (size_t k = (size_t)n; k < c->dim; k++)
        out[k - (size_t)n] = dy[k];
}

/* Fill M for the current mode of C. */
static void exact_mode_fill(exact_mode *M, model_sys_ctx *c, const ode_event *events, size_t nev)
{
    int n = c->full ? 3 : 2;
    double J[ODE_MAX_DIM * ODE_MAX_DIM], dfdt[ODE_MAX_DIM], dy[ODE_MAX_DIM], z[ODE_MAX_DIM] = { 0 };
    double A[9], b[3];
    model_sys_jacobian(0.0, z, J, dfdt, c);
    model_sys_rhs(0.0, z, dy, c);
    for (int i = 0; i < n; i++) {
        b[i] = dy[i];
        for (int j = 0; j < n; j++)
            A[i * n + j] = J[(size_t)i * c->dim + (size_t)j];
    }
    M->st = lti_mode_init(&M->m, n, A, b);
    for (size_t j = 0; j < nev; j++)
        if (j != EV_REST)
            affine_of(events[j].g, c, n, M->ev_c[j], &M->ev_d[j]);
    for (int k = 0; k < W_COUNT; k++)
        if (watched(c, k))
            affine_of(watch_fn[k], c, n, M->w_c[k], &M->w_d[k]);
    /* x^T Q x + l . x + c0 from the values at 0, +-e_i and e_i + e_j */
    size_t nq = c->dim - (size_t)n;
    double f0[EXACT_NQ], fp[3][EXACT_NQ], fm[3][EXACT_NQ], fij[EXACT_NQ];
    if (nq > EXACT_NQ)
        nq = EXACT_NQ;
    quad_at(c, n, -1, 0, -1, 0, f0);
    for (int i = 0; i < n; i++) {
        quad_at(c, n, i, 1.0, -1, 0, fp[i]);
        quad_at(c, n, i, -1.0, -1, 0, fm[i]);
    }
    for (size_t q = 0; q < nq; q++) {
        M->c0[q] = f0[q];
        for (int i = 0; i < n; i++) {
            M->l[q][i] = 0.5 * (fp[i][q] - fm[i][q]);
            M->Q[q][i * n + i] = 0.5 * (fp[i][q] + fm[i][q]) - f0[q];
        }
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            quad_at(c, n, i, 1.0, j, 1.0, fij);
            for (size_t q = 0; q < nq; q++)
                M->Q[q][i * n + j] = M->Q[q][j * n + i] = 0.5 * (fij[q] - fp[i][q] - fp[j][q] + f0[q]);
        }
    if (M->st != LTI_OK)
        return;
    for (size_t q = 0; q < nq; q++)
        lti_quad_prepare(&M->m, M->Q[q], M->l[q], M->c0[q], M->L[q], &M->ceq[q]);
    for (size_t j = 0; j < nev; j++)
        if (j != EV_REST)
            lti_fn_eq(&M->m, M->ev_c[j], M->ev_d[j], &M->ev_ka[j], &M->ev_na[j]);
    for (int k = 0; k < W_COUNT; k++)
        if (watched(c, k))
            lti_fn_eq(&M->m, M->w_c[k], M->w_d[k], &M->w_ka[k], &M->w_na[k]);
}

/* The mode of C from the cache, filled on first use. */
static const exact_mode *exact_mode_of(exact_cache *X, model_sys_ctx *c, const ode_event *events, size_t nev,
                                       size_t *evals)
{
    exact_mode *M = NULL, *old = &X->mode[0];
    exact_key key = key_of(c);
    for (int k = 0; k < EXACT_CACHE; k++) {
        exact_mode *q = &X->mode[k];
        if (q->used && key_eq(&q->key, &key)) {
            M = q;
            break;
        }
        if (!q->used) {
            old = q; /* the slots fill in order: none used after it */
            break;
        }
        if (q->stamp < old->stamp)
            old = q;
    }
    if (!M) {
        M = old;
        M->used = 1;
        M->key = key;
        exact_mode_fill(M, c, events, nev);
        *evals += c->full ? 12u : 8u;
    }
    M->stamp = ++X->clock;
    return M;
}

/* The ledger's integrals over the piece [0, H], added to Y's quadratures
 * (PHI_H: lti_phi's values at H). */
static void exact_quadratures(const model_sys_ctx *c, const exact_mode *M, const exact_piece *e, double h,
                              const double *phi_h, double *y)
{
    int n = e->n;
    lti_quad_ints G;
    lti_quad_moments mo;
    lti_quad_gram_phi(&M->m, h, phi_h, &G);
    lti_quad_moments_of(&e->pc, &G, &mo);
    for (size_t k = (size_t)n; k < c->dim && k - (size_t)n < EXACT_NQ; k++) {
        size_t q = k - (size_t)n;
        y[k] += lti_quad_from_moments(n, &mo, M->Q[q], M->L[q], M->ceq[q], h);
    }
}

/* Stuck in the full model: theta and w = 0 held, i = i0 e^{-t / tau_e}.
 * The break-away functions are monotone in i, so in t: each crosses at
 * most once, bracketed by its value at t_hi.  Returns the event (-1: none)
 * and its time after T in *TE. */
static int exact_stuck(model_event_run *rc, double t, double *y, double t_hi, double *te)
{
    model_sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    double tau = p->L / p->R_tot, i0 = y[2], h = t_hi - t;
    int best = -1;
    double tb = h;
    for (int ev = EV_BREAK_FWD; ev <= EV_BREAK_BWD; ev++) {
        double (*g)(const model_sys_ctx *, double, double) = ev == EV_BREAK_FWD ? model_sys_break_fwd : model_sys_break_bwd;
        if (g(c, y[0], i0) > 0 || !(g(c, y[0], i0 * exp(-h / tau)) > 0))
            continue;
        double a = 0.0, b = h;
        for (int it = 0; it < 200 && b - a > 1e-14 * (t + b); it++) {
            double m = 0.5 * (a + b);
            if (!(m > a && m < b))
                break;
            if (g(c, y[0], i0 * exp(-m / tau)) > 0)
                b = m;
            else
                a = m;
        }
        if (best < 0 || b < tb) {
            best = ev;
            tb = b;
        }
    }
    *te = tb;
    if (c->q_i2 >= 0)
        y[c->q_i2] += i0 * i0 * 0.5 * tau * -expm1(-2.0 * tb / tau);
    return best;
}

static void stuck_at(const void *src, double t, double *y)
{
    const double *s = src; /* t0, tau, then the state */
    memcpy(y, s + 2, ODE_MAX_DIM * sizeof *y);
    y[2] = s[4] * exp(-(t - s[0]) / s[1]);
}

/* The peaks over [0, H] of the watched functions BASE (derivatives D,
 * signs just after 0 SD, 0: not looked for): the ends and the roots of the
 * derivatives, into PK (PK[k] >= |base|).  While a derivative's E term is
 * on (up to mu t = -746, lti_root's hand-over), its roots by the root
 * search; from there on each function's own stationary points in closed
 * form (lti_root_pair_zeros: two at most to look at, whatever the number
 * of its oscillations), with no search and no other function's points. */
static lti_status exact_peaks(const exact_piece *e, const lti_fn *base, const lti_fn *d, int *sd, size_t nw,
                              double h, double *pk)
{
    const lti_mode *m = e->pc.m;
    double phi[LTI_NPHI], dphi[3], t = 0.0, t_u = 0.0;
    lti_phi(m, 0.0, phi, dphi);
    for (size_t k = 0; k < nw; k++) {
        pk[k] = fmax(pk[k], fabs(lti_fn_eval(&base[k], phi)));
        if (m->has_mu && sd[k] && d[k].k[0] != 0.0)
            t_u = fmin(h, 746.0 / -m->mu);
    }
    for (size_t still = 0; t_u > 0.0;) {
        int w;
        double t_was = t;
        lti_status s = lti_root_first_phi(&e->pc, d, sd, nw, t, t_u, e->t0, phi, dphi, &w, &t, phi, dphi);
        if (s != LTI_OK)
            return s;
        if (w < 0) {
            /* at t_u, where the closed form's part takes over */
            for (size_t k = 0; k < nw; k++)
                pk[k] = fmax(pk[k], fabs(lti_fn_eval(&base[k], phi)));
            break;
        }
        /* roots at one instant: each function's, twice at most (see
         * piece_first_event) */
        still = t == t_was ? still + 1 : 0;
        if (still > 2 * nw + 2)
            return LTI_NO_PROGRESS;
        pk[w] = fmax(pk[w], fabs(lti_fn_eval(&base[w], phi)));
        sd[w] = -sd[w];
    }
    if (!(t_u < h))
        return LTI_OK;
    for (size_t k = 0; k < nw; k++) {
        double z[2];
        if (!sd[k])
            continue;
        size_t nz = lti_root_pair_zeros(m, d[k].k[1], d[k].k[2], t_u, h, z);
        for (size_t i = 0; i < nz; i++) {
            lti_phi(m, z[i], phi, NULL);
            pk[k] = fmax(pk[k], fabs(lti_fn_eval(&base[k], phi)));
        }
    }
    return LTI_OK;
}

/* A piece's watched functions: the events' (fn[0..nev)) and the peaks'
 * derivatives (fn[nev..nev+nw)), their signs just after the piece's start,
 * the peaks' functions themselves (base), which peak each is (wk), their
 * values so far on the piece (pk) and their derivatives' signs at the
 * start (swd, for a second search up to a rest). */
typedef struct exact_fns {
    lti_fn fn[EV_ALL + W_COUNT], base[W_COUNT];
    int sign[EV_ALL + W_COUNT], wk[W_COUNT], swd[W_COUNT];
    size_t nw;
    double pk[W_COUNT];
} exact_fns;

/* Each event's function (c, d) and its sign at the last piece's end: a
 * function the new mode leaves as it was keeps its sign (the fired one's
 * flipped), so that rounding in the new piece's closed form at its start
 * cannot make an event fire twice. */
typedef struct exact_prev {
    double c[EV_ALL][3], d[EV_ALL];
    int sign[EV_ALL], have;
} exact_prev;

/* The events' functions of piece E of mode M at (T, Y) and their signs just
 * after T (FIRED: the event that ended the last piece, -1 none). */
/* The side of a contact law's switch function in the law's piece (set a
 * moment after the event that began it, model_sys_latch_pieces_after):
 * S1 and P1 are tau_c - tau_d, below 0 in LR_2K; S2 and P2 tau_c + tau_d,
 * below 0 when parted. */
static int law_side(int j, const model_sys_ctx *c)
{
    int reg = j == EV_L_S1 || j == EV_L_S2 ? c->reg_stop : c->reg_pawl;
    if (j == EV_L_S1 || j == EV_L_P1)
        return reg == LR_2K ? -1 : 1;
    return reg == LR_PARTED ? -1 : 1;
}

static void piece_events(model_sys_ctx *c, const exact_mode *M, const exact_piece *e, const ode_event *events,
                         size_t nev, double t, const double *y, int fired, exact_prev *pv, exact_fns *F)
{
    int n = e->n;
    for (size_t j = 0; j < nev; j++) {
        const double *cv = M->ev_c[j];
        double d = M->ev_d[j];
        F->sign[j] = 0;
        /* a contact law's switches matter only in that contact (its
         * start is the face's event, which sets the law's piece) */
        if (j == EV_REST || ((j == EV_L_S1 || j == EV_L_S2) && c->reg_stop == LR_APART)
            || ((j == EV_L_P1 || j == EV_L_P2) && c->reg_pawl == LR_APART))
            continue;
        int same = pv->have && pv->sign[j] != 0 && d == pv->d[j] && cv[0] == pv->c[j][0] && cv[1] == pv->c[j][1]
                   && cv[2] == pv->c[j][2];
        memcpy(pv->c[j], cv, sizeof pv->c[j]);
        pv->d[j] = d;
        if (cv[0] == 0.0 && cv[1] == 0.0 && cv[2] == 0.0)
            continue; /* constant in this mode: cannot cross */
        double g0 = events[j].g(t, y, c);
        F->fn[j] = lti_fn_affine_eq(&e->pc, cv, M->ev_ka[j], M->ev_na[j], g0);
        lti_fn_normalize(&F->fn[j]); /* searched only: its scale does not matter */
        double noise = 64.0 * DBL_EPSILON * (fabs(d) + fabs(cv[0] * y[0]) + fabs(cv[1] * y[1])
                                             + (n > 2 ? fabs(cv[2] * y[2]) : 0.0));
        if (same)
            F->sign[j] = pv->sign[j];
        else if (((int)j == fired || fabs(g0) <= noise) && j >= EV_L_S1)
            /* a switch at zero within the noise of its terms (a contact
             * begun at the face, x = 0 exactly: P1 = -d xd is below the
             * noise of k th_pawl) takes its side from the law's piece, not
             * from its derivative: that put it on the other side, and the
             * switch from 2 k x to k x + d xd 3e-10 s later was taken for
             * its arrival there and missed for the whole contact (the
             * damping's energy booked too high, found by a random
             * comparison with rodas4) */
            F->sign[j] = law_side((int)j, c);
        else if ((int)j == fired || fabs(g0) <= noise)
            F->sign[j] = lti_root_sign_after(&e->pc, &F->fn[j], 0.0, 1);
        else
            F->sign[j] = g0 > 0 ? 1 : -1;
    }
}

/* The peaks' functions of piece E and their derivatives (after the NEV
 * events' functions), each with its value at the start. */
static void piece_peaks(model_sys_ctx *c, const exact_mode *M, const exact_piece *e, size_t nev, double t,
                        const double *y, exact_fns *F)
{
    int n = e->n;
    F->nw = 0;
    for (int k = 0; k < W_COUNT; k++) {
        if (!watched(c, k))
            continue;
        const double *cv = M->w_c[k];
        double d = M->w_d[k];
        if (cv[0] == 0.0 && cv[1] == 0.0 && cv[2] == 0.0 && d == 0.0)
            continue;
        size_t nw = F->nw;
        F->base[nw] = lti_fn_affine_eq(&e->pc, cv, M->w_ka[k], M->w_na[k], watch_fn[k](t, y, c));
        /* a piece on which |f| cannot reach the run's peak so far (its
         * bound over the whole future, with room for the rounding of f's
         * evaluations) leaves the peak as it is: its stationary points are
         * not looked for */
        double bound = lti_fn_bound(&e->pc, &F->base[nw]);
        double slack = 1e-12 * (bound + F->base[nw].na + F->base[nw].n0)
                       + 64.0 * DBL_EPSILON * (fabs(d) + fabs(cv[0] * y[0]) + fabs(cv[1] * y[1])
                                               + (n > 2 ? fabs(cv[2] * y[2]) : 0.0));
        if (bound + slack < *peak_of(e->r, k))
            continue;
        F->fn[nev + nw] = lti_fn_deriv(&e->pc, &F->base[nw]);
        lti_fn_normalize(&F->fn[nev + nw]);
        F->sign[nev + nw] = lti_root_sign_after(&e->pc, &F->fn[nev + nw], 0.0, 0);
        F->wk[F->nw++] = k;
    }
    for (size_t k = 0; k < F->nw; k++) {
        F->pk[k] = fabs(watch_fn[F->wk[k]](t, y, c));
        F->swd[k] = F->sign[nev + k];
    }
}

/* The first event of piece E within HMAX (its index in *WHICH, -1 none;
 * its time in *H), lti_phi's values at *H in PHI_H, DPHI_H.  The events'
 * functions alone: the peaks are taken once the piece's end is known
 * (exact_peaks).  -1: the root search could not go on. */
static int piece_first_event(const exact_mode *M, const exact_piece *e, const ode_event *events, size_t nev,
                             double hmax, exact_fns *F, int *which, double *h, double *phi_h, double *dphi_h)
{
    double tau = 0.0;
    *h = hmax;
    lti_phi(&M->m, tau, phi_h, dphi_h);
    for (size_t still = 0;;) {
        int w;
        double tr;
        if (lti_root_first_phi(&e->pc, F->fn, F->sign, nev, tau, hmax, e->t0, phi_h, dphi_h, &w, &tr, phi_h,
                               dphi_h) != LTI_OK)
            return -1;
        if (w < 0)
            return 0;
        /* Several functions may have a root at one instant, each flipped
         * once, or twice for a function that touches 0 there; more roots
         * than that at one instant is a search that goes nowhere (a
         * function at 0 by rounding, crossing back and forth): the piece
         * goes to Rodas4 instead of hanging. */
        still = tr == tau ? still + 1 : 0;
        if (still > 2 * nev + 2)
            return -1;
        int dir = events[w].direction;
        if (dir == 0 || (dir > 0) == (F->sign[w] < 0)) {
            *which = w;
            *h = tr;
            return 0;
        }
        F->sign[w] = -F->sign[w]; /* crossed the other way: watch on */
        tau = tr;
    }
}

/* The rest energy V is non-increasing within the mode: below its band by
 * the piece's end H, it fell there once (bisection); the piece then ends
 * at the rest (*WHICH EV_REST, *H). */
static int piece_rest(model_sys_ctx *c, const exact_mode *M, const exact_piece *e, int *which, double *h,
                      double *phi_h, double *dphi_h)
{
    double t = e->t0, a = 0.0, bb = *h, ye[ODE_MAX_DIM];
    /* at the piece's end: the end state, from phi_h */
    memcpy(ye, e->x0, sizeof e->x0);
    lti_state_phi(&e->pc, phi_h, NULL, ye, NULL);
    if (model_sys_rest_gap(c, ye) > 0)
        return 0;
    for (int it = 0; it < 200 && bb - a > 1e-14 * (t + bb); it++) {
        double mid = 0.5 * (a + bb);
        if (!(mid > a && mid < bb))
            break;
        exact_at(e, t + mid, ye);
        if (model_sys_rest_gap(c, ye) <= 0)
            bb = mid;
        else
            a = mid;
    }
    if (*which < 0 || bb < *h) {
        *which = EV_REST;
        *h = bb;
        lti_phi(&M->m, *h, phi_h, dphi_h);
    }
    return 0;
}

/* Stuck in the full model from (T, Y): the current's decay to its first
 * break-away (*WHICH, -1 none) within T_END, in *H; the sampler's calls on
 * the way.  -1: the sampler failed. */
static int stuck_piece(model_event_run *rc, double t, double *y, double t_end, int *which, double *h)
{
    const model_params *p = rc->sys.p;
    double s[2 + ODE_MAX_DIM];
    s[0] = t;
    s[1] = p->L / p->R_tot;
    memcpy(s + 2, y, ODE_MAX_DIM * sizeof *y);
    *which = exact_stuck(rc, t, y, t_end, h);
    if (rc->sample && model_event_sample_until(rc, t + *h, stuck_at, s))
        return -1;
    y[2] = s[4] * exp(-*h / s[1]);
    return 0;
}

/* A moving piece of mode M from (T, Y) to its first event (*WHICH, -1
 * none) or T_END, at *H: its peaks, integrals, samples and end state.
 * Returns 0, 1 for a mode the closed form does not take, -1 when the
 * sampler failed. */
static int moving_piece(model_event_run *rc, const exact_mode *M, const ode_event *events, size_t nev, double t,
                        double *y, double t_end, int fired, exact_prev *pv, int *which, double *h)
{
    model_sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    model_result *r = rc->r;
    exact_piece e;
    exact_fns F;
    e.n = c->full ? 3 : 2;
    e.t0 = t;
    e.r = r;
    memcpy(e.x0, y, sizeof e.x0);
    lti_piece_init(&e.pc, &M->m, y);
    /* the events' functions and their signs just after t, then the peaks'
     * derivatives: one search for all */
    piece_events(c, M, &e, events, nev, t, y, fired, pv, &F);
    piece_peaks(c, M, &e, nev, t, y, &F);
    /* lti_phi's values where each search ends (its root, or hmax), from
     * which the next one starts: at the piece's end, those at h */
    double phi_h[LTI_NPHI], dphi_h[3];
    if (piece_first_event(M, &e, events, nev, t_end - t, &F, which, h, phi_h, dphi_h) != 0)
        return 1;
    /* the signs at the piece's end, the event's flipped */
    for (size_t j = 0; j < nev; j++)
        pv->sign[j] = (int)j == *which ? -F.sign[j] : F.sign[j];
    pv->have = 1;
    if (c->eq_valid && piece_rest(c, M, &e, which, h, phi_h, dphi_h) != 0)
        return 1;
    /* the peaks over the piece as it ends */
    if (F.nw && exact_peaks(&e, F.base, F.fn + nev, F.swd, F.nw, *h, F.pk) != LTI_OK)
        return 1;
    for (size_t k = 0; k < F.nw; k++) {
        double v = fmax(F.pk[k], fabs(lti_fn_eval(&F.base[k], phi_h)));
        double *dst = peak_of(r, F.wk[k]);
        if (v > *dst)
            *dst = v;
    }
    /* an event at the piece's start (a second face or switch at the
     * instant of the last event) leaves the state and the ledger as they
     * are: nothing to integrate or move */
    if (*h > 0.0)
        exact_quadratures(c, M, &e, *h, phi_h, y);
    if (rc->sample && model_event_sample_until(rc, t + *h, exact_at, &e))
        return -1;
    if (*h > 0.0)
        lti_state_phi(&e.pc, phi_h, NULL, y, NULL);
    /* theta is monotone within a piece (w keeps its sign) */
    if (y[0] > r->max_angle)
        r->max_angle = y[0];
    if (c->compliant && c->contacted && p->th_latch - y[0] > r->latch_rebound)
        r->latch_rebound = p->th_latch - y[0];
    return 0;
}

/* The run from (0, Y) to T_END by the closed form.  *UNSUPPORTED: a mode
 * that lti does not take (close roots, no progress): the caller runs again
 * with Rodas4. */
ode_status model_exact_solve(model_event_run *rc, double *y, double t_end, const ode_event *events, size_t nev,
                             ode_stats *st, int *unsupported)
{
    model_sys_ctx *c = &rc->sys;
    const model_params *p = c->p;
    /* one cache per thread, reused run after run (no allocation a run) */
    static _Thread_local exact_cache cache;
    exact_cache *X = &cache;
    double t = 0.0;
    int fired = -1;
    const int n = c->full ? 3 : 2;
    exact_prev pv;
    pv.have = 0;
    ode_status status = ODE_OK;
    *unsupported = 0;
    if (c->dim - (size_t)n > EXACT_NQ)
        goto unsupported;
    X->clock = 0;
    for (int k = 0; k < EXACT_CACHE; k++)
        X->mode[k].used = 0;
    for (;;) {
        if (st->steps >= p->max_steps) {
            status = ODE_ERR_MAX_STEPS;
            goto done;
        }
        if (model_event_stop_asked(rc, t)) {
            status = ODE_ERR_CALLBACK;
            goto done;
        }
        st->t = t;
        if (!(t < t_end))
            goto done;
        int which = -1;
        double h;
        if (c->dir == 0) {
            if (!c->full) {
                /* nothing can change: held to the end */
                st->t = t_end;
                goto done;
            }
            pv.have = 0;
            if (stuck_piece(rc, t, y, t_end, &which, &h) != 0) {
                status = ODE_ERR_CALLBACK;
                goto done;
            }
        } else {
            const exact_mode *M = exact_mode_of(X, c, events, nev, &st->rhs_evals);
            if (M->st != LTI_OK)
                goto unsupported;
            int got = moving_piece(rc, M, events, nev, t, y, t_end, fired, &pv, &which, &h);
            if (got > 0)
                goto unsupported;
            if (got < 0) {
                status = ODE_ERR_CALLBACK;
                goto done;
            }
        }
        st->steps++;
        t += h;
        st->t = t;
        if (which < 0) {
            st->t = t_end;
            goto done;
        }
        st->events++;
        int act = model_event_handle(which, t, y, rc);
        if (act < 0) {
            status = ODE_ERR_CALLBACK;
            goto done;
        }
        if (act == ODE_EVENT_STOP) {
            st->stop_event = which;
            status = ODE_STOPPED;
            goto done;
        }
        fired = which;
    }
unsupported:
    *unsupported = 1;
    status = ODE_ERR_BADARG;
done:
    return status;
}
