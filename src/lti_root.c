/* SPDX-License-Identifier: MIT */
/* lti_root: the root search of lti.h's closed form (include/lti_root.h):
 * the second-derivative bound and its safe steps, the pair's break points,
 * bracketing and refinement. */
#include "lti_root.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* The bound on |f''| over [t, oo) from phi(t) (lti.h): the real
 * eigenvalue's term decays; the pair's coordinates after s are the
 * propagator e^{N s} applied to (a, b), whose entries are bounded. */
static double second_bound(const lti_mode *m, const lti_fn *f, const double all[LTI_NPHI])
{
    const double *phi = all + 3;
    double al = m->alpha, g2 = m->gam2, s2 = al * al + g2;
    if (m->eig)
        return fabs(f->k[0]) * m->mu * m->mu * fabs(phi[0]) + fabs(f->k[1]) * m->lam1 * m->lam1 * phi[1]
               + fabs(f->k[2]) * m->lam2 * m->lam2 * phi[2];
    double w1 = f->k[1] * s2 + 2.0 * al * f->k[2];
    double w2 = 2.0 * al * g2 * f->k[1] + s2 * f->k[2];
    double A = fabs(phi[1]), B = fabs(phi[2]);
    return fabs(f->k[0]) * m->mu * m->mu * fabs(phi[0]) + fabs(w1) * (m->Kc * A + m->Kg * B)
           + fabs(w2) * (m->Ks * A + m->Kc * B);
}

/* sqrt(r^2 + x) without overflow for a large |r| */
static double root_sum(double r, double x)
{
    double a = fabs(r);
    return a > 1e100 ? a * sqrt(1.0 + x / a / a) : sqrt(r * r + x);
}

/* The step s over which G + D s - M s^2 / 2 stays positive; in the ratios
 * r = D / G, q = M / G, so that a function decayed to 1e-300 steps as one
 * of size 1. */
static double safe_step(double G, double D, double M)
{
    if (!(M > 0))
        return D >= 0 ? HUGE_VAL : G / -D;
    if (!(G > 0))
        return D > 0 ? 2.0 * D / M : 0.0;
    double r = D / G, q = M / G, sq = root_sum(r, 2.0 * q);
    return r >= 0 ? (r + sq) / q : 2.0 / (sq - r);
}

/* With D < 0: the step by which G + D s + M s^2 / 2 has reached 0, where
 * the root is then certain, or HUGE_VAL when it never does (D^2 < 2 M G). */
static double sure_step(double G, double D, double M)
{
    if (!(D < 0) || !(G > 0))
        return HUGE_VAL;
    if (!(M > 0))
        return G / -D;
    double r = D / G, q = M / G;
    if (!(r * r >= 2.0 * q) && !(fabs(r) > 1e100))
        return HUGE_VAL;
    return 2.0 / (-r + root_sum(r, -2.0 * q));
}

static double time_tol(double t_abs, double t)
{
    return fmax(fmax(1e-14 * fabs(t_abs + t), 4.0 * DBL_EPSILON * fabs(t)), 1e-30);
}

/* lti_phi's values at one time. */
typedef struct basis_at {
    double phi[LTI_NPHI], dphi[3];
} basis_at;

/* The root of F in [*ta, *tb], S f(ta) > 0 >= S f(tb) (A, B: the basis at
 * the two ends): Newton from the end with the smaller |f|, kept inside the
 * bracket (bisection when it leaves it, or every sixth step), one
 * evaluation a step, until the bracket is time_tol wide (or t_floor, the
 * search's least step, where wider).  *OUT: the basis at the new *tb. */
static void refine(const lti_mode *m, const lti_fn *f, int S, double *pa, double *pb, const basis_at *A,
                   const basis_at *B, double t_abs, basis_at *out)
{
    double ta = *pa, tb = *pb;
    double ga = S * lti_fn_eval(f, A->phi), da = S * (f->k[0] * A->dphi[0] + f->k[1] * A->dphi[1] + f->k[2] * A->dphi[2]);
    double gb = S * lti_fn_eval(f, B->phi), db = S * (f->k[0] * B->dphi[0] + f->k[1] * B->dphi[1] + f->k[2] * B->dphi[2]);
    basis_at bn[2];
    const basis_at *at_b = B;
    int k = 0;
    for (int it = 0; it < 200; it++) {
        /* nor narrower than the search's least step, 1e-15 of the
         * fastest time constant: below it a root is rounding (a function
         * at zero by a residue of its terms, as the current's derivative
         * at a start from rest, crosses at ~1e-22 s) and narrowing it to
         * time_tol's 1e-30 s floor took 200 steps for nothing */
        double tol = fmax(time_tol(t_abs, tb), m->t_floor);
        if (tb - ta <= tol)
            break;
        /* Newton from the nearer end, at least half the tolerance inward:
         * a step below it would not narrow the bracket */
        double tn;
        if (-gb < ga && db != 0.0)
            tn = fmin(tb - gb / db, tb - 0.5 * tol);
        else if (da != 0.0)
            tn = fmax(ta - ga / da, ta + 0.5 * tol);
        else
            tn = 0.5 * (ta + tb);
        if (!(tn > ta && tn < tb) || (it % 6) == 5)
            tn = 0.5 * (ta + tb);
        if (!(tn > ta && tn < tb))
            break;
        /* S f and S f' at tn, into the buffer the bracket's end is not in */
        basis_at *nb = &bn[k];
        lti_phi(m, tn, nb->phi, nb->dphi);
        double dn = S * (f->k[0] * nb->dphi[0] + f->k[1] * nb->dphi[1] + f->k[2] * nb->dphi[2]);
        double gn = S * lti_fn_eval(f, nb->phi);
        if (gn > 0) {
            ta = tn;
            ga = gn;
            da = dn;
        } else {
            tb = tn;
            gb = gn;
            db = dn;
            at_b = nb;
            k ^= 1;
        }
    }
    *pa = ta;
    *pb = tb;
    *out = *at_b;
}

/* Of the functions whose sign has changed at TN (each with one root in
 * [t, tn]: none changed on [t, tn) by step_search's bound, or each is
 * monotone there by break_search's), the earliest root; -1 if none.  BT,
 * BN: the basis at t and at tn; *OUT the basis at the root.  The
 * candidates are refined in the order of their secant estimates; once one
 * root b is known, a candidate still on its side at b has its root after b
 * (its only one in [t, tn]) and is not refined, another is refined on
 * [t, b] alone.  Ties go to the lowest index. */
static int crossed_at(const lti_piece *p, const lti_fn *f, const int *sign, size_t n, double t, double tn,
                      const basis_at *bt, const basis_at *bnn, double t_abs, double *t_out, basis_at *out)
{
    int best = -1, cand[64];
    double est[64];
    size_t nc = 0;
    for (size_t j = 0; j < n; j++) {
        if (!sign[j])
            continue;
        double gb = sign[j] * lti_fn_eval(&f[j], bnn->phi);
        if (gb > 0)
            continue;
        double ga = sign[j] * lti_fn_eval(&f[j], bt->phi), e = t + (tn - t) * (ga / (ga - gb));
        if (!(e >= t && e <= tn))
            e = tn;
        /* insertion by (estimate, index) */
        size_t i = nc++;
        while (i > 0 && est[i - 1] > e) {
            est[i] = est[i - 1];
            cand[i] = cand[i - 1];
            i--;
        }
        est[i] = e;
        cand[i] = (int)j;
    }
    for (size_t c = 0; c < nc; c++) {
        int j = cand[c];
        double a = t, b = tn;
        basis_at bb;
        if (best >= 0) {
            if (sign[j] * lti_fn_eval(&f[j], out->phi) > 0)
                continue; /* its root is after the best one's */
            b = *t_out;
            basis_at at_best = *out;
            refine(p->m, &f[j], sign[j], &a, &b, bt, &at_best, t_abs, &bb);
        } else {
            refine(p->m, &f[j], sign[j], &a, &b, bt, bnn, t_abs, &bb);
        }
        if (best < 0 || b < *t_out || (b == *t_out && j < best)) {
            best = j;
            *t_out = b;
            *out = bb;
        }
    }
    return best;
}

static double break_raw(const lti_mode *m, double g1, double g2, size_t slot);
static double break_next(const lti_mode *m, double v, double t);

/* The pair part of f' (lti_fn_deriv): *G1, *G2 its coefficients of phi's
 * pair entries. */
static void pair_deriv(const lti_mode *m, const lti_fn *f, double *g1, double *g2)
{
    const double *k = f->k;
    if (m->eig) {
        *g1 = m->lam1 * k[1];
        *g2 = m->lam2 * k[2];
    } else {
        *g1 = m->alpha * k[1] + k[2];
        *g2 = m->gam2 * k[1] + m->alpha * k[2];
    }
}

/* f's part without the E term, ka + k1 p1 + k2 p2 (PHI: lti_phi's
 * values), in S's sign, less 16 units of the rounding of the terms that
 * made it (na: ka's own; lti_fn_eval's form carries no more). */
static double pair_part(const lti_fn *f, int S, const double phi[LTI_NPHI])
{
    double t1 = f->k[1] * phi[4], t2 = f->k[2] * phi[5];
    return S * (f->ka + t1 + t2) - 16.0 * DBL_EPSILON * (f->na + fabs(t1) + fabs(t2));
}

/* The interval test: from t (BT: the basis there) to T, the first break
 * point of any watched function after t (or t_hi), where every function's
 * part without the E term, P = ka + k1 p1 + k2 p2, is monotone (between
 * the zeros of its derivative, break_raw's), and the E term is at most
 * |k0| E(t) (E decays).  So S f >= min(S P(t), S P(T)) - |k0| E(t) on
 * [t, T]: where that is positive at both ends for every function, none
 * has a root there, and the search goes to T in one step, however fast
 * the E term's pole (the step bound's steps grow from its time constant).
 * Returns T with the basis there in *BN, or t when the test fails or T is
 * not beyond T_STEP, the bound's own step (then *BN may have been
 * overwritten). */
static double interval_step(const lti_mode *m, const lti_fn *f, const int *sign, size_t n, double t, double t_hi,
                            double t_step, const basis_at *bt, basis_at *bn)
{
    double T = t_hi;
    /* at t first, for every function (no break point is worth its
     * inverse tangent unless all pass) */
    for (size_t j = 0; j < n; j++)
        if (sign[j] && !(pair_part(&f[j], sign[j], bt->phi) > fabs(f[j].k[0]) * bt->phi[3]))
            return t;
    for (size_t j = 0; j < n; j++) {
        if (!sign[j])
            continue;
        double g1, g2;
        pair_deriv(m, &f[j], &g1, &g2);
        double z = break_next(m, break_raw(m, g1, g2, j), t);
        if (z < T)
            T = z;
    }
    if (!(T > t_step))
        return t;
    lti_phi(m, T, bn->phi, bn->dphi);
    for (size_t j = 0; j < n; j++)
        if (sign[j] && !(pair_part(&f[j], sign[j], bn->phi) > fabs(f[j].k[0]) * bt->phi[3]))
            return t;
    return T;
}

/* The search by steps from t_lo (BLO: the basis there) to t_hi, each step
 * one over which no function can change sign by its second-derivative
 * bound (lti.h); *OUT: the basis at *t_out. */
static lti_status step_search(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                              double t_lo, double t_hi, double t_abs, const basis_at *blo, int *which,
                              double *t_out, basis_at *out)
{
    const lti_mode *m = p->m;
    basis_at cur = *blo, nxt;
    double t = t_lo, sj[64];
    const double *phi = cur.phi, *dphi = cur.dphi;
    *which = -1;
    *t_out = t_hi;
    if (!(t_hi > t_lo)) {
        if (t_hi == t_lo)
            *out = *blo;
        else
            lti_phi(m, t_hi, out->phi, out->dphi);
        return LTI_OK;
    }
    for (long it = 0; it < 1000000; it++) {
        double s_min = HUGE_VAL, sure = HUGE_VAL;
        int j_sure = -1;
        for (size_t j = 0; j < n; j++) {
            sj[j] = HUGE_VAL;
            if (!sign[j])
                continue;
            const lti_fn *g = &f[j];
            double G = sign[j] * lti_fn_eval(g, phi);
            double D = sign[j] * (g->k[0] * dphi[0] + g->k[1] * dphi[1] + g->k[2] * dphi[2]);
            double M = second_bound(m, g, phi);
            if (G < 0)
                G = 0.0;
            sj[j] = safe_step(G, D, M);
            if (sj[j] < s_min)
                s_min = sj[j];
            {
                double su = sure_step(G, D, M);
                if (su < sure) {
                    sure = su;
                    j_sure = (int)j;
                }
            }
        }
        /* no step below a few units of rounding of t, nor below 1e-15 of
         * the fastest time constant (a function at zero within rounding) */
        double floor_s = fmax(4.0 * DBL_EPSILON * fabs(t_abs + t), m->t_floor);
        if (s_min < floor_s)
            s_min = floor_s;
        if (j_sure < 0 && t + s_min < t_hi) {
            /* the whole way to the next break point at once, where the
             * interval test allows and that is farther than the bound's
             * step */
            double tt = interval_step(m, f, sign, n, t, t_hi, t + s_min, &cur, &nxt);
            if (tt > t) {
                if (tt >= t_hi) {
                    *out = nxt;
                    return LTI_OK;
                }
                t = tt;
                cur = nxt;
                continue;
            }
        }
        if (j_sure >= 0) {
            /* A root of j_sure is certain by t + sure, and it is its only
             * one there: g' <= D + M s < 0 up to -D / M >= sure.  Bracket
             * and refine it; then the functions whose own bound does not
             * reach it are searched up to it. */
            double tp = t + sure * (1.0 + 1e-9) + floor_s;
            if (tp <= t_hi) {
                lti_phi(m, tp, nxt.phi, nxt.dphi);
                if (sign[j_sure] * lti_fn_eval(&f[j_sure], nxt.phi) <= 0) {
                    double a = t, b = tp;
                    basis_at bb;
                    refine(m, &f[j_sure], sign[j_sure], &a, &b, &cur, &nxt, t_abs, &bb);
                    int sub[64], any = 0;
                    for (size_t j = 0; j < n; j++) {
                        sub[j] = (int)j != j_sure && sj[j] < b - t ? sign[j] : 0;
                        any |= sub[j] != 0;
                    }
                    int w2 = -1;
                    double t2 = b;
                    basis_at b2;
                    if (any) {
                        lti_status st = step_search(p, f, sub, n, t, b, t_abs, &cur, &w2, &t2, &b2);
                        if (st != LTI_OK)
                            return st;
                    }
                    if (w2 >= 0 && (t2 < b || w2 < j_sure)) {
                        *which = w2;
                        *t_out = t2;
                        *out = b2;
                    } else {
                        *which = j_sure;
                        *t_out = b;
                        *out = bb;
                    }
                    return LTI_OK;
                }
            }
        }
        double tn = t + s_min < t_hi ? t + s_min : t_hi;
        if (!(tn > t))
            return LTI_NO_PROGRESS;
        /* every function keeps its sign on [t, tn) by its bound; look at tn */
        double tb = tn;
        lti_phi(m, tn, nxt.phi, nxt.dphi);
        int best = crossed_at(p, f, sign, n, t, tn, &cur, &nxt, t_abs, &tb, out);
        if (best >= 0) {
            *which = best;
            *t_out = tb;
            return LTI_OK;
        }
        if (tn >= t_hi) {
            *out = nxt;
            return LTI_OK;
        }
        t = tn;
        cur = nxt;
    }
    return LTI_NO_PROGRESS;
}

/* The zeros of the pair part of f', g1 p1(t) + g2 p2(t) (p1, p2: phi's
 * second and third entries), in closed form.  Between two such zeros the
 * pair part of f is monotone.
 *   - real roots, the eigenvector form: g1 e^{l1 t} + g2 e^{l2 t} = 0 at
 *     e^{(l1 - l2) t} = -g2 / g1 (one zero at most);
 *   - a complex pair: e^{al t} (g1 cos bt + (g2 / b) sin bt) = e^{al t} R
 *     cos(bt - th), th = atan2(g2 / b, g1), zero at bt = th + pi/2 + k pi
 *     (one every pi / b);
 *   - close real roots: e^{al t} (g1 cosh gt + g2 sinh(gt) / g) = 0 at
 *     tanh(gt) = -g g1 / g2, t = atanh(-g g1 / g2) / g (one at most; it
 *     tends to -g1 / g2 as g -> 0);
 *   - a repeated root: e^{al t} (g1 + g2 t) = 0 at t = -g1 / g2.
 * They are kept as one number (break_raw): the zero itself
 * (-HUGE_VAL: none), or for a complex pair the phase th + pi/2 of the
 * zeros (NaN: none); the first one after T from it (break_next).  The
 * value depends on g1, g2 and the mode's roots alone, so it is kept, for
 * each of the search's function slots, until they change: the searches
 * of one piece (one for each root on the way) compute each once. */
typedef struct break_memo {
    double g1, g2, r1, r2, v;
    int kind;
} break_memo;

static _Thread_local break_memo memo[64];

/* break_raw's number for the mode's KIND (1 eigenvectors, 2 a complex
 * pair, 3 close real roots, 4 a repeated root), without the memo. */
static double zero_raw(const lti_mode *m, int kind, double g1, double g2)
{
    double v = -HUGE_VAL;
    if (kind == 1) {
        double r = g1 != 0.0 ? -g2 / g1 : 0.0;
        if (r > 0)
            v = log(r) / (m->lam1 - m->lam2);
    } else if (kind == 2) {
        v = g1 == 0.0 && g2 == 0.0 ? NAN : atan2(g2 / m->gam, g1) + 0.5 * 3.14159265358979323846;
    } else if (kind == 3) {
        double x = g2 != 0.0 ? -m->gam * g1 / g2 : 2.0;
        if (fabs(x) < 1.0)
            v = atanh(x) / m->gam;
    } else if (g2 != 0.0) {
        v = -g1 / g2;
    }
    return v;
}

static int pair_kind(const lti_mode *m)
{
    return m->eig ? 1 : m->gam2 < 0 ? 2 : m->gam2 > 0 ? 3 : 4;
}

static double break_raw(const lti_mode *m, double g1, double g2, size_t slot)
{
    int kind = pair_kind(m);
    double r1 = m->eig ? m->lam1 : m->gam, r2 = m->eig ? m->lam2 : 0.0;
    break_memo *c = &memo[slot];
    if (c->kind == kind && c->g1 == g1 && c->g2 == g2 && c->r1 == r1 && c->r2 == r2)
        return c->v;
    double v = zero_raw(m, kind, g1, g2);
    c->kind = kind;
    c->g1 = g1;
    c->g2 = g2;
    c->r1 = r1;
    c->r2 = r2;
    c->v = v;
    return v;
}

static double break_next(const lti_mode *m, double v, double t)
{
    if (!m->eig && m->gam2 < 0) {
        if (isnan(v))
            return HUGE_VAL;
        const double pi = 3.14159265358979323846;
        double beta = m->gam, k = floor((beta * t - v) / pi) + 1.0, z = (v + k * pi) / beta;
        if (!(z > t))
            z = (v + (k + 1.0) * pi) / beta;
        return z;
    }
    return v > t ? v : HUGE_VAL;
}

size_t lti_root_pair_zeros(const lti_mode *m, double g1, double g2, double t_lo, double t_hi, double z[2])
{
    int kind = pair_kind(m);
    double v = zero_raw(m, kind, g1, g2);
    if (!(t_hi > t_lo))
        return 0;
    if (kind != 2) {
        if (v > t_lo && v <= t_hi) {
            z[0] = v;
            return 1;
        }
        return 0;
    }
    if (isnan(v))
        return 0;
    /* the zeros (v + k pi) / beta: the first after t_lo, k1 (break_next's),
     * and the next */
    const double pi = 3.14159265358979323846;
    double beta = m->gam, k1 = floor((beta * t_lo - v) / pi) + 1.0;
    if (!((v + k1 * pi) / beta > t_lo))
        k1 += 1.0;
    size_t nz = 0;
    for (int i = 0; i < 2; i++) {
        /* (an integer count: past 2^53, k1 + 1 may round to k1) */
        double zk = (v + (k1 + i) * pi) / beta;
        if (!(zk <= t_hi) || (nz > 0 && !(zk > z[nz - 1])))
            break;
        z[nz++] = zk;
    }
    return nz;
}

/* The search by the functions' structure from t_lo (BLO: the basis there)
 * to t_hi, where no function has an E term (none in the mode, or it has
 * underflowed to 0: the functions as evaluated are those of the pair
 * alone).  Each function f is then monotone between consecutive zeros of
 * its derivative, which break_raw and break_next give in closed form; so is every
 * function between consecutive points of the union of those zeros.  The
 * search visits those points (and t_hi) in order: a function whose sign
 * has changed at one has exactly one root since the last, which refine
 * brackets and narrows; one whose sign has not has none there.  No root is
 * sampled over: every one is found. */
static lti_status break_search(const lti_piece *p, const lti_fn *f, const int *sign, size_t n, double t_lo,
                               double t_hi, double t_abs, const basis_at *blo, int *which, double *t_out,
                               basis_at *out)
{
    const lti_mode *m = p->m;
    double g1[64], g2[64], z[64], raw[64], t = t_lo;
    double half_period = m->gam > 0 ? 3.14159265358979323846 / m->gam : HUGE_VAL;
    basis_at cur = *blo, nxt;
    *which = -1;
    *t_out = t_hi;
    for (size_t j = 0; j < n; j++) {
        z[j] = HUGE_VAL;
        if (!sign[j])
            continue;
        pair_deriv(m, &f[j], &g1[j], &g2[j]);
        raw[j] = break_raw(m, g1[j], g2[j], j);
        z[j] = break_next(m, raw[j], t);
    }
    for (long it = 0; it < 1000000; it++) {
        double tn = t_hi;
        for (size_t j = 0; j < n; j++)
            if (z[j] < tn)
                tn = z[j];
        if (!(tn > t)) {
            if (tn == t && t == t_hi) {
                *out = cur;
                return LTI_OK;
            }
            return LTI_NO_PROGRESS;
        }
        lti_phi(m, tn, nxt.phi, nxt.dphi);
        double tb = tn;
        int best = crossed_at(p, f, sign, n, t, tn, &cur, &nxt, t_abs, &tb, out);
        if (best >= 0) {
            *which = best;
            *t_out = tb;
            return LTI_OK;
        }
        if (tn >= t_hi) {
            *out = nxt;
            return LTI_OK;
        }
        /* the passed zeros' successors: a complex pair's are pi / beta
         * apart (no inverse tangent again) */
        for (size_t j = 0; j < n; j++)
            if (sign[j] && z[j] <= tn) {
                if (!m->eig && m->gam2 < 0)
                    while (z[j] <= tn)
                        z[j] += half_period;
                else
                    z[j] = break_next(m, raw[j], tn);
            }
        t = tn;
        cur = nxt;
    }
    return LTI_NO_PROGRESS;
}

/* The search from t_lo (BLO: the basis there) to t_hi; *OUT: the basis at
 * *t_out.  While a watched function's E term (the mode's separate real
 * eigenvalue) is on, by steps (step_search); from mu t = -746 on, where
 * e^{mu t} is 0 (exp_u makes it 0 below -708, where it would be
 * subnormal; e^{mu t} - 1 is then -1 exactly), or from t_lo when no
 * function has one, by the pair's structure (break_search). */
static lti_status first_root(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                             double t_lo, double t_hi, double t_abs, const basis_at *blo, int *which,
                             double *t_out, basis_at *out)
{
    const lti_mode *m = p->m;
    double t_u = t_lo;
    if (m->has_mu)
        for (size_t j = 0; j < n; j++)
            if (sign[j] && f[j].k[0] != 0.0) {
                t_u = fmax(t_lo, 746.0 / -m->mu);
                break;
            }
    if (!(t_hi > t_lo))
        return step_search(p, f, sign, n, t_lo, t_hi, t_abs, blo, which, t_out, out);
    if (t_u >= t_hi)
        return step_search(p, f, sign, n, t_lo, t_hi, t_abs, blo, which, t_out, out);
    if (t_u > t_lo) {
        basis_at bu;
        lti_status st = step_search(p, f, sign, n, t_lo, t_u, t_abs, blo, which, t_out, &bu);
        if (st != LTI_OK || *which >= 0) {
            *out = bu;
            return st;
        }
        return break_search(p, f, sign, n, t_u, t_hi, t_abs, &bu, which, t_out, out);
    }
    return break_search(p, f, sign, n, t_lo, t_hi, t_abs, blo, which, t_out, out);
}

/* Whether F is 0 at every time from the one of PHI on: its constant term
 * is 0 and each of its terms has decayed to 0 (the exponential underflowed,
 * so it stays 0: E, a real root's e^{lam t}, or both of the pair's
 * coordinates, which share e^{alpha t}).  A function decayed to its
 * equilibrium 0 (a derivative long after the motion has settled, an
 * efficiency of 1e-300 that leaves the panel creeping for minutes) was
 * found at a root there again and again without end. */
static int decayed_to_zero(const lti_mode *m, const lti_fn *f, const double phi[LTI_NPHI])
{
    if (f->ka != 0.0)
        return 0;
    if (f->k[0] != 0.0 && phi[3] != 0.0)
        return 0;
    if (m->eig)
        return (f->k[1] == 0.0 || phi[4] == 0.0) && (f->k[2] == 0.0 || phi[5] == 0.0);
    return (f->k[1] == 0.0 && f->k[2] == 0.0) || (phi[4] == 0.0 && phi[5] == 0.0);
}

/* The search proper (first_root) needs each function strictly on its side
 * at t_lo.  A function on the other side by rounding (its value within
 * the noise of the closed form's constant term) that moves to its side is
 * watched until it gets there; one that moves across crosses at t_lo. */
lti_status lti_root_first(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                          double t_lo, double t_hi, double t_abs, int *which, double *t_out)
{
    return lti_root_first_phi(p, f, sign, n, t_lo, t_hi, t_abs, NULL, NULL, which, t_out, NULL, NULL);
}

lti_status lti_root_first_phi(const lti_piece *p, const lti_fn *f, const int *sign, size_t n,
                              double t_lo, double t_hi, double t_abs, const double *phi_lo,
                              const double *dphi_lo, int *which, double *t_out, double *phi_t, double *dphi_t)
{
    int s[64], armed[64];
    basis_at at, root;
    if (n > 64)
        return LTI_BADARG;
    *which = -1;
    *t_out = t_hi;
    if (phi_lo && dphi_lo) {
        memcpy(at.phi, phi_lo, sizeof at.phi);
        memcpy(at.dphi, dphi_lo, sizeof at.dphi);
    } else {
        lti_phi(p->m, t_lo, at.phi, at.dphi);
    }
    const double *phi = at.phi, *dphi = at.dphi;
    for (size_t j = 0; j < n; j++) {
        s[j] = sign[j];
        armed[j] = 1;
        if (!sign[j])
            continue; /* not watched: F[j] may be unset */
        double G = sign[j] * lti_fn_eval(&f[j], phi);
        if (G > 0)
            continue;
        double D = sign[j] * (f[j].k[0] * dphi[0] + f[j].k[1] * dphi[1] + f[j].k[2] * dphi[2]);
        if (D > 0 && G == 0)
            continue; /* at zero, moving to its side: on it at once */
        if (G == 0 && D == 0 && decayed_to_zero(p->m, &f[j], phi)) {
            s[j] = 0; /* zero from here on: it crosses nothing */
            continue;
        }
        if (D > 0) {
            armed[j] = 0;
            s[j] = -sign[j];
        } else {
            *which = (int)j;
            *t_out = t_lo;
            root = at;
            goto found;
        }
    }
    for (;;) {
        int w;
        double t;
        lti_status st = first_root(p, f, s, n, t_lo, t_hi, t_abs, &at, &w, &t, &root);
        if (st != LTI_OK)
            return st;
        if (w < 0 || armed[w]) {
            *which = w;
            *t_out = t;
            goto found;
        }
        armed[w] = 1;
        s[w] = sign[w];
        t_lo = t;
        at = root;
    }
found:
    if (phi_t)
        memcpy(phi_t, root.phi, sizeof root.phi);
    if (dphi_t)
        memcpy(dphi_t, root.dphi, sizeof root.dphi);
    return LTI_OK;
}

int lti_root_sign_after(const lti_piece *p, const lti_fn *f, double t, int at_zero)
{
    double phi[LTI_NPHI];
    lti_phi(p->m, t, phi, NULL);
    double g = lti_fn_eval(f, phi);
    if (!at_zero && g != 0.0)
        return g > 0 ? 1 : -1;
    lti_fn d1 = lti_fn_deriv(p, f);
    double v = lti_fn_eval(&d1, phi);
    if (v == 0.0) {
        lti_fn d2 = lti_fn_deriv(p, &d1);
        v = lti_fn_eval(&d2, phi);
    }
    if (v == 0.0)
        v = g;
    return v > 0 ? 1 : v < 0 ? -1 : 0;
}
