/* SPDX-License-Identifier: MIT */
/* test_latch: the lock-up (latch.*, include/model.h) against truth written
 * here: the undamped impact's energy balance in closed form, the linear
 * oscillator's restitution and a brute-force integration of the
 * ElastoBacklash law, the energy ledger through the impacts, the settle
 * time and angle with gravity and a harness against an RK4 of the model
 * and the rule written here (and without them the same bits as before),
 * the cam's stopping angle, and a rigid latch changing nothing. */
#include "testutil.h"
#include "paper.h"

#include <stdlib.h>
#include <string.h>

#include "design.h"
#include "design_read.h"
#include "model.h"
#include "data/latch_golden_cases.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The paper's hardware (tests/paper.h) with k_e = k_t = 16 mN m/A, so
 * that the energy ledger closes. */
static model_params paper_ledger(double r_ext, model_kind kind, model_solver solver)
{
    model_params p = paper(r_ext, kind, solver);
    p.k_e = p.k_t = 16e-3;
    return p;
}

/* No braking (R_ext 1e12 ohm), no friction, an ideal gear. */
static model_params free_panel(model_kind kind, model_solver solver)
{
    model_params p = paper_ledger(1e12, kind, solver);
    p.F_out = p.F_r = 0.0;
    return p;
}

static void compliant(model_params *p, double k, double d, double free_play)
{
    p->latch_k = k;
    p->latch_d = d;
    p->latch_free_play = free_play;
    p->latch_path = 1;
}

static model_result run_ok(const model_params *p)
{
    model_result r;
    diag e = { "" };
    if (model_run(p, &r, 0, NULL, NULL, &e) != DS_OK)
        fail_msg("model_run: %s", e.msg);
    return r;
}

static const struct { model_kind kind; model_solver solver; } METHODS[] = {
    { MODEL_REDUCED, SOLVER_DP45 },
    { MODEL_REDUCED, SOLVER_RODAS4 },
    { MODEL_FULL, SOLVER_RODAS4 },
};
#define NMETHODS (sizeof METHODS / sizeof METHODS[0])

/* ---- the undamped impact ------------------------------------------------
 * The panel reaches the stop with E = the spring energy released (nothing
 * dissipates) and the spring's torque T_s = k_s (th_pre - th_latch).  At
 * the deepest point x: 1/2 (k + k_s) x^2 - T_s x - E = 0, so the peak
 * torque is k x = k (T_s + sqrt(T_s^2 + 2 (k + k_s) E)) / (k + k_s), which
 * is the T_s + sqrt(T_s^2 + 2 k E) to O(k_s / k).  Undamped, the
 * stop returns all of E: the panel flies back to the pawl (free play f)
 * with E_p = E - [U(th_p) - U(th_latch)], U = 1/2 k_s (th_pre - th)^2, and
 * goes into it by x_p: 1/2 (k + k_s) x_p^2 + T_p x_p - E_p = 0, T_p =
 * k_s (th_pre - th_p); the rebound is f + x_p. */
static void undamped_impact_peak_and_rebound_follow_the_energy_balance(void **state)
{
    (void)state;
    for (size_t m = 0; m < NMETHODS; m++) {
        for (int kk = 0; kk < 2; kk++) {
            double k = kk ? 1e6 : 1e4, fp = 20 * DEG;
            model_params p = free_panel(METHODS[m].kind, METHODS[m].solver);
            compliant(&p, k, 0.0, fp);
            p.max_time = 4.0; /* several impacts on the stop and the pawl */
            model_result r = run_ok(&p);
            double a0 = p.th_pre - p.th0, a1 = p.th_pre - p.th_latch;
            double E = 0.5 * p.k_s * (a0 * a0 - a1 * a1), Ts = p.k_s * a1, ks = p.k_s;
            double peak = k * (Ts + sqrt(Ts * Ts + 2 * (k + ks) * E)) / (k + ks);
            assert_int_equal(r.outcome, OUTCOME_LATCHED);
            assert_true(r.latch_compliant);
            assert_rel(r.latch_ke, E, 1e-8);
            assert_rel(r.latch_peak_torque, peak, 1e-6);
            assert_rel(r.latch_peak_torque, Ts + sqrt(Ts * Ts + 2 * k * E), 2 * ks / k);
            double thp = p.th_latch - fp, ap = p.th_pre - thp;
            double Ep = E - 0.5 * ks * (ap * ap - a1 * a1), Tp = ks * ap;
            double xp = (-Tp + sqrt(Tp * Tp + 2 * (k + ks) * Ep)) / (k + ks);
            assert_rel(r.latch_rebound, fp + xp, 1e-7);
            assert_true(r.latch_impacts >= 3);
            assert_true(isnan(r.latch_settle_time)); /* undamped: never settles */
            assert_abs(r.e_latch_damping, 0.0, 1e-9 * E);
            assert_abs(r.energy_imbalance, 0.0, 1e-7); /* 4 s of undamped impacts */
        }
    }
}

/* ---- restitution with light damping -------------------------------------
 * th_pre = th_latch: the panel meets the stop with no spring torque there,
 * and in contact the system is J x'' = -tau(x, x') - k_s x with tau the
 * ElastoBacklash law.  A linear spring-damper (tau = k x + d x') has the
 * restitution exp(-pi zeta / sqrt(1 - zeta^2)), zeta = d / (2 sqrt(k J))
 * (k_s / k = 1.5e-5 aside).  The law differs twice, both keeping energy:
 * while d x' > k x at the start it takes 2 k x (about 2 zeta^2 of
 * restitution), and it lets go when k x + d x' falls to 0 instead of
 * pulling (about 2 zeta^2 more), so  0 < e - e_lin <= 4 zeta^2  for small
 * zeta.  The brute force below (RK4, 2e5 fixed steps per period, written
 * here) integrates the law itself; the run must match it. */
static double eb_torque(double k, double d, double x, double v)
{
    if (!(x > 0))
        return 0.0;
    double tc = k * x, td = d * v;
    return tc + td <= 0 ? 0.0 : tc + fmin(tc, td);
}

/* One classical RK4 step of x'' = ACC(x, x') from (*X, *V). */
typedef double (*accel_fn)(const void *ctx, double x, double v);

static void rk4_step(accel_fn acc, const void *ctx, double h, double *x, double *v)
{
    double x0 = *x, v0 = *v;
    double k1x = v0, k1v = acc(ctx, x0, v0);
    double k2x = v0 + 0.5 * h * k1v, k2v = acc(ctx, x0 + 0.5 * h * k1x, v0 + 0.5 * h * k1v);
    double k3x = v0 + 0.5 * h * k2v, k3v = acc(ctx, x0 + 0.5 * h * k2x, v0 + 0.5 * h * k2v);
    double k4x = v0 + h * k3v, k4v = acc(ctx, x0 + h * k3x, v0 + h * k3v);
    *x = x0 + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    *v = v0 + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

typedef struct { double J, k, d, ks; } face_law;

static double face_acc(const void *ctx, double x, double v)
{
    const face_law *f = ctx;
    return -(eb_torque(f->k, f->d, x, v) + f->ks * x) / f->J;
}

static double brute_restitution(double J, double k, double d, double ks, double v0)
{
    face_law f = { J, k, d, ks };
    double x = 0, v = v0, h = 2 * PI * sqrt(J / k) / 2e5;
    for (long it = 0; it < 10000000; it++) {
        double xn = x, vn = v;
        rk4_step(face_acc, &f, h, &xn, &vn);
        if (it > 0 && xn < 0) /* back at the face: v there, linearly */
            return -(v + (vn - v) * (x / (x - xn))) / v0;
        x = xn;
        v = vn;
    }
    return NAN;
}

typedef struct { double th_latch, w_in, w_out; int in, done; } crossing;

/* Every accepted step's end: the first time the panel is back at the face
 * (the contact's end is an event, so a step ends there). */
static int watch_face(double t, double th, double w, double i, void *user)
{
    crossing *c = user;
    (void)t;
    (void)i;
    if (!c->in && th >= c->th_latch - 1e-12 && w > 0) {
        c->in = 1;
        c->w_in = w;
    } else if (c->in && !c->done && w < 0 && th <= c->th_latch + 1e-12) {
        c->done = 1;
        c->w_out = -w;
    }
    return 0;
}

static void light_damping_restitution_is_the_oscillators_within_the_laws_difference(void **state)
{
    (void)state;
    const double zetas[] = { 0.01, 0.03 };
    for (size_t m = 0; m < NMETHODS; m++) {
        for (size_t z = 0; z < 2; z++) {
            model_params p = free_panel(METHODS[m].kind, METHODS[m].solver);
            p.th_pre = p.th_latch;
            double J = p.J_out + p.n * p.n * p.J_r, k = 1e4, zeta = zetas[z];
            compliant(&p, k, zeta * 2 * sqrt(k * J), 20 * DEG);
            p.max_time = 2.5;
            crossing c = { p.th_latch, 0, 0, 0, 0 };
            model_result r;
            diag e = { "" };
            assert_int_equal(model_run(&p, &r, 0, watch_face, &c, &e), DS_OK);
            assert_true(c.done);
            assert_rel(c.w_in, r.latch_speed, 1e-12);
            double e_run = c.w_out / c.w_in;
            double e_lin = exp(-PI * zeta / sqrt(1 - zeta * zeta));
            double e_bf = brute_restitution(J, k, p.latch_d, p.k_s, c.w_in);
            assert_rel(e_run, e_bf, 1e-6);
            if (!(e_run > e_lin && e_run - e_lin <= 4 * zeta * zeta))
                fail_msg("zeta %g: e %.9g, linear oscillator %.9g: differ by %.3g zeta^2", zeta, e_run,
                         e_lin, (e_run - e_lin) / (zeta * zeta));
        }
    }
}

/* ---- the energy ledger through the impacts ------------------------------ */
static void energy_ledger_closes_through_the_impacts(void **state)
{
    (void)state;
    for (size_t m = 0; m < NMETHODS; m++) {
        /* braking, hinge and motor friction, a lossy gear with unequal
         * efficiencies, a damped stop, free play and the cam */
        model_params p = paper_ledger(50, METHODS[m].kind, METHODS[m].solver);
        p.eta_f = 0.6;
        p.eta_b = 0.7;
        p.T_out = 0.002;
        p.T_r = 0.01e-3;
        compliant(&p, 1e5, 2.0, 0.5 * DEG);
        p.latch_cam_T = 0.01;
        p.latch_cam_travel = 3 * DEG;
        model_result r = run_ok(&p);
        assert_int_equal(r.outcome, OUTCOME_LATCHED);
        assert_true(r.latch_impacts >= 2);
        assert_true(r.e_latch_damping > 0 && r.e_latch_cam > 0 && r.e_gear > 0 && r.e_coulomb > 0);
        assert_rel(r.e_latch_cam, p.latch_cam_T * p.latch_cam_travel, 1e-8);
        assert_true(isfinite(r.latch_settle_time));
        if (!(fabs(r.energy_imbalance) <= 1e-8))
            fail_msg("%s/%s: energy imbalance %.3g of %.9g J", model_kind_name(p.used),
                     model_solver_name(p.solver), r.energy_imbalance, r.e_spring);
        /* what the impacts took: without them the ledger would not close */
        assert_true(r.e_latch_damping > 1e3 * fabs(r.energy_imbalance) * r.e_spring);
    }
}

/* ---- settling ----------------------------------------------------------- */
static void a_damped_latch_settles_within_a_hundredth_of_a_degree_of_its_rest(void **state)
{
    (void)state;
    /* the stiff solver and the explicit one over the 1e3 .. 1e7 N m/rad */
    const double ks[] = { 1e3, 1e4, 1e7 };
    for (size_t m = 0; m < NMETHODS * 3; m++) {
        model_params p = paper_ledger(50, METHODS[m % NMETHODS].kind, METHODS[m % NMETHODS].solver);
        double k = ks[m / NMETHODS];
        compliant(&p, k, 1.0, 0.0);
        model_result r = run_ok(&p);
        /* 1e-8 of the spring energy; at 1e7 N m/rad (2e4 steps at rtol 1e-10)
         * 1e-7 (1e-12 gives 4e-9: the error is the tolerance's) */
        assert_abs(r.energy_imbalance, 0.0, k > 1e6 ? 1e-7 : 1e-8);
        /* no Coulomb friction: the rest is where the spring and the stop
         * balance, k_s (th_pre - th) = k (th - th_latch) */
        double th_rest = (p.k_s * p.th_pre + k * p.th_latch) / (p.k_s + k);
        assert_int_equal(r.outcome, OUTCOME_LATCHED);
        assert_true(isfinite(r.latch_settle_time) && r.latch_settle_time > r.deploy_time);
        assert_abs(r.final_time, r.latch_settle_time, 0);
        assert_true(fabs(r.final_angle - th_rest) < MODEL_LATCH_BAND);
        assert_rel(r.e_latch_elastic, 0.5 * k * (r.final_angle - p.th_latch) * (r.final_angle - p.th_latch),
                   1e-12);
        assert_true(r.gear_peak_torque > 0 && r.latch_peak_torque > r.gear_peak_torque);
    }
}

/* ---- settling with gravity and a harness ---------------------------------
 * The reference, written here from the physics: the reduced model with an
 * ideal gear and no Coulomb friction,
 *   J w' = k_s (th_pre - th) - k_h (th - th_h) - G sin(th - d) - c w
 *          - tau(th - th_latch, w) + [armed] tau(th_pawl - th, -w),
 * J = J_out + n^2 J_r, c = F_out + n^2 (F_r + k_t k_e / R_tot), tau the
 * law (eb_torque above), the pawl at th_pawl = th_latch - free_play armed
 * once the panel has passed it.  Its potential, contact included,
 *   U = 1/2 k_s (th_pre - th)^2 + 1/2 k_h (th - th_h)^2 - G cos(th - d)
 *       + 1/2 k (th - th_latch)+^2 + [armed] 1/2 k (th_pawl - th)+^2,
 * has its rest th_eq (U' = 0, bisected here) near the stop, and the rule of
 * include/model.h: after the first contact the run has settled once
 *   V = 1/2 J w^2 + U(th) - U(th_eq) < 1/2 k_b band^2  and  |th - th_eq| < band,
 * k_b = k_s + k_h + G cos(th_eq - d) - |G| band (the least curvature of the
 * springs' and gravity's potential within the band), + k where that is <= 0
 * and the stop holds the panel across the band.  RK4 at a fixed step
 * to the first step where both hold; the time between the steps linearly
 * in max(V - 1/2 k_b band^2, |th - th_eq| - band). */
typedef struct settle_ref { double t_settle, th_settle, w_settle, th_eq, t_contact; } settle_ref;

/* The springs' and gravity's torque on the panel. */
static double ref_free_torque(const model_params *p, double th)
{
    return p->k_s * (p->th_pre - th) - p->k_h * (th - p->th_h) - p->G * sin(th - p->th_down);
}

/* U'(th), the stop's and (armed) the pawl's elastic parts included. */
static double ref_dU(const model_params *p, double th, int armed)
{
    double th_pawl = p->th_latch - p->latch_free_play, u = -ref_free_torque(p, th);
    if (th > p->th_latch)
        u += p->latch_k * (th - p->th_latch);
    if (armed && th < th_pawl)
        u -= p->latch_k * (th_pawl - th);
    return u;
}

static double ref_U(const model_params *p, double th, int armed)
{
    double th_pawl = p->th_latch - p->latch_free_play, xs = th - p->th_latch, xp = th_pawl - th;
    double u = 0.5 * p->k_s * (p->th_pre - th) * (p->th_pre - th) + 0.5 * p->k_h * (th - p->th_h) * (th - p->th_h)
               - p->G * cos(th - p->th_down);
    if (xs > 0)
        u += 0.5 * p->latch_k * xs * xs;
    if (armed && xp > 0)
        u += 0.5 * p->latch_k * xp * xp;
    return u;
}

typedef struct { const model_params *p; int armed; } ref_ctx;

static double ref_acc(const void *ctx, double th, double w)
{
    const ref_ctx *rc = ctx;
    const model_params *p = rc->p;
    double n = p->n, J = p->J_out + n * n * p->J_r;
    double c = p->F_out + n * n * (p->F_r + p->k_t * p->k_e / p->R_tot);
    double T = ref_free_torque(p, th) - c * w - eb_torque(p->latch_k, p->latch_d, th - p->th_latch, w);
    if (rc->armed)
        T += eb_torque(p->latch_k, p->latch_d, p->th_latch - p->latch_free_play - th, -w);
    return T / J;
}

static settle_ref reference_settle(const model_params *p, double h)
{
    settle_ref s = { NAN, NAN, NAN, NAN, NAN };
    double th_pawl = p->th_latch - p->latch_free_play, J = p->J_out + p->n * p->n * p->J_r;
    /* the rest against the stop or the pawl (the pawl armed) */
    double a = th_pawl - 0.2, b = p->th_latch + 0.2;
    assert_true(ref_dU(p, a, 1) < 0 && ref_dU(p, b, 1) > 0);
    for (int it = 0; it < 200; it++) {
        double m = 0.5 * (a + b);
        if (ref_dU(p, m, 1) < 0)
            a = m;
        else
            b = m;
    }
    double e = s.th_eq = 0.5 * (a + b), band = MODEL_LATCH_BAND;
    double kb = p->k_s + p->k_h + p->G * cos(e - p->th_down) - fabs(p->G) * band;
    if (!(kb > 0) && e - band > p->th_latch)
        kb += p->latch_k; /* gravity tips it over, the stop holds it across the band */
    double thr = 0.5 * kb * band * band, Ue = ref_U(p, e, 1);
    double th = p->th0, w = 0, t = 0, g_prev = HUGE_VAL;
    int armed = 0, contacted = 0;
    ref_ctx rc = { p, 0 };
    for (long k = 0; t < p->max_time; k++) {
        double thn = th, wn = w;
        rk4_step(ref_acc, &rc, h, &thn, &wn);
        double tn = (double)(k + 1) * h;
        if (thn >= th_pawl)
            rc.armed = armed = 1;
        if (!contacted && thn >= p->th_latch) {
            contacted = 1;
            s.t_contact = t + h * (p->th_latch - th) / (thn - th);
        }
        if (contacted) {
            double V = 0.5 * J * wn * wn + (ref_U(p, thn, armed) - Ue);
            double g = fmax(V - thr, fabs(thn - e) - band);
            if (g <= 0) {
                double f = isfinite(g_prev) && g_prev > 0 ? g_prev / (g_prev - g) : 1.0;
                s.t_settle = t + f * h;
                s.th_settle = th + f * (thn - th);
                s.w_settle = w + f * (wn - w);
                return s;
            }
            g_prev = g;
        }
        th = thn;
        w = wn;
        t = tn;
    }
    return s;
}

/* The paper's panel at 50 ohm on a 1e4 N m/rad stop (1 N m s/rad, 0.2 deg
 * of free play) with gravity G on a tilted hinge (down at D) and a harness
 * k_h about th_h. */
static model_params ground_latch(model_kind kind, model_solver solver, double G, double d, double kh, double thh)
{
    model_params p = paper_ledger(50, kind, solver);
    compliant(&p, 1e4, 1.0, 0.2 * DEG);
    p.G = G;
    p.th_down = d;
    p.k_h = kh;
    p.th_h = thh;
    p.max_time = 30;
    return p;
}

/* The run settles when the reference does (1e-5 of the time: the reference
 * and the solvers agree to about 2e-7 of it), where it does, within the
 * band of the true rest. */
static void settle_case(const char *what, model_params p)
{
    settle_ref ref = reference_settle(&p, 1e-5);
    model_result r = run_ok(&p);
    assert_true(isfinite(ref.t_settle));
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    assert_rel(r.deploy_time, ref.t_contact, 1e-6);
    if (!(fabs(r.latch_settle_time - ref.t_settle) <= 1e-5 * ref.t_settle))
        fail_msg("%s, %s/%s: settles at %.9g s, the reference at %.9g s", what, model_kind_name(p.used),
                 model_solver_name(p.solver), r.latch_settle_time, ref.t_settle);
    assert_abs(r.final_time, r.latch_settle_time, 0);
    /* the angle there: to 1e-9 rad and what the speed makes of the times' difference */
    double dt = fabs(r.latch_settle_time - ref.t_settle);
    if (!(fabs(r.final_angle - ref.th_settle) <= 1e-9 + 2 * fabs(ref.w_settle) * dt))
        fail_msg("%s, %s/%s: settles at %.12g rad, the reference at %.12g rad (%.3g s apart at %.3g rad/s)", what,
                 model_kind_name(p.used), model_solver_name(p.solver), r.final_angle, ref.th_settle, dt,
                 ref.w_settle);
    assert_true(fabs(r.final_angle - ref.th_eq) < MODEL_LATCH_BAND);
}

static void with_gravity_or_a_harness_a_latch_settles_when_the_reference_does(void **state)
{
    (void)state;
    const model_solver solvers[] = { SOLVER_DP45, SOLVER_RODAS4, SOLVER_EXACT };
    model_params tipped;
    for (size_t m = 0; m < 3; m++) {
        model_solver sv = solvers[m];
        if (sv != SOLVER_EXACT) { /* gravity is not linear: no exact solver */
            /* into the stop, about 9 % early before; weakly; pulling back from it */
            settle_case("gravity into the stop", ground_latch(MODEL_REDUCED, sv, 0.1, 120 * DEG, 0, 0));
            settle_case("weak gravity", ground_latch(MODEL_REDUCED, sv, 0.005, 120 * DEG, 0, 0));
            settle_case("gravity pulling back", ground_latch(MODEL_REDUCED, sv, 0.1, 30 * DEG, 0, 0));
            settle_case("gravity and a harness", ground_latch(MODEL_REDUCED, sv, 0.1, 120 * DEG, 0.05, 0));
            /* gravity 24 times the spring's stiffness tipping it over into
             * the stop, which holds it (it never settled before) */
            tipped = ground_latch(MODEL_REDUCED, sv, 5.1, 225 * DEG, 0, 0);
            tipped.th0 = 60 * DEG;
            settle_case("gravity tipping it into the stop", tipped);
        }
        settle_case("a harness", ground_latch(MODEL_REDUCED, sv, 0, 0, 0.05, 0));
        settle_case("a weak harness", ground_latch(MODEL_REDUCED, sv, 0, 0, 0.002, 45 * DEG));
        /* neither: the reference holds for the rule as it was */
        settle_case("neither", ground_latch(MODEL_REDUCED, sv, 0, 0, 0, 0));
    }
}

/* Without gravity or a harness the settle rule is the one it was: every
 * design of tests/data/latch_golden_cases.h (a damped stop, friction with a
 * lossy gear and the cam, no free play; dp45, rodas4 and exact, both
 * models) gives the same bits as the program before gravity and the
 * harness entered it (commit a1244c3, tests/data/latch_golden_gen.c; the
 * exact rows with the src/lti.c of c625064, whose root search moves them
 * by rounding: those to rounding, below, and with the same counts). */
/* latch_golden_values's places: the final speed and current, the stop's
 * stored energy, the energy imbalance, and the counts from LG_NCOUNT0 on */
enum { LG_FINAL_SPEED = 4, LG_FINAL_CURRENT = 5, LG_ELASTIC = 10, LG_IMBALANCE = 13, LG_NCOUNT0 = 14 };

static const double latch_golden[LG_NCASES][LG_NV] = {
#include "data/latch_golden.h"
};

static void without_gravity_or_a_harness_the_settle_is_identical_bit_for_bit(void **state)
{
    (void)state;
    for (int i = 0; i < LG_NCASES; i++) {
        model_params p = latch_golden_case(i);
        assert_true(p.G == 0 && p.k_h == 0);
        model_result r = run_ok(&p);
        assert_true(isfinite(r.latch_settle_time));
        double v[LG_NV];
        latch_golden_values(&r, v);
        for (int k = 0; k < LG_NV; k++) {
            double g = latch_golden[i][k];
            if (v[k] == g || (isnan(v[k]) && isnan(g)))
                continue;
            /* the exact solver's rows: its root search moves its times by
             * rounding (each root to 1e-14 relative, by Newton from the
             * bracket's ends; a settle found where the rest energy, nearly
             * flat, crosses its band, to ~1e-12): so within 1e-11 of the
             * value; the imbalance (a fraction of the spring's energy)
             * within 1e-12; the state at the end (the final speed and
             * current, the stop's stored energy: a tail still decaying or
             * ringing, whose value moves with the end's rounding) within
             * 1e-8 and 1e-15 rad/s or A; every count (impacts, reversals,
             * pieces) the same */
            if (p.solver == SOLVER_EXACT && k < LG_NCOUNT0) {
                int tail = k == LG_FINAL_SPEED || k == LG_FINAL_CURRENT || k == LG_ELASTIC;
                double scale = k == LG_IMBALANCE ? 1.0 : fabs(g);
                double tol = k == LG_IMBALANCE ? 1e-12 : tail ? 1e-8 : 1e-11;
                double floor_abs = tail ? 1e-15 : 0.0;
                if (fabs(v[k] - g) <= tol * scale + floor_abs)
                    continue;
            }
            fail_msg("case %d (%s/%s): value %d is %a, before %a", i, model_kind_name(p.used),
                     model_solver_name(p.solver), k, v[k], g);
        }
    }
}

/* ---- the cam ------------------------------------------------------------
 * No braking, no friction: the panel enters the cam's travel at th_c with
 * the spring energy released so far and stops where the cam's work T_e s
 * equals all the spring energy released: 1/2 k_s [(th_pre - th0)^2 -
 * (th_pre - th_c - s)^2] = T_e s, a quadratic in s.  Then it rests there
 * (the cam holds it like friction). */
static void a_cam_too_strong_stops_the_panel_short_where_its_work_equals_the_spring_energy(void **state)
{
    (void)state;
    for (size_t m = 0; m < NMETHODS; m++) {
        for (int stiff = 0; stiff < 2; stiff++) {
            model_params p = free_panel(METHODS[m].kind, METHODS[m].solver);
            if (stiff)
                compliant(&p, 1e4, 1.0, 0.0);
            p.latch_path = 1;
            p.latch_cam_T = 5.0; /* takes the 0.51 J of the swing in about 6 deg */
            p.latch_cam_travel = 10 * DEG;
            double thc = p.th_latch - p.latch_cam_travel, a0 = p.th_pre - p.th0, b = p.th_pre - thc;
            /* 1/2 k_s (a0^2 - (b - s)^2) = T s  <=>  s^2 - 2 B s + C = 0, B = b - T/k_s,
             * C = b^2 - a0^2 < 0: the positive root C / (B - sqrt(B^2 - C)) */
            double B = b - p.latch_cam_T / p.k_s, C = b * b - a0 * a0, s = C / (B - sqrt(B * B - C));
            model_result r = run_ok(&p);
            assert_int_equal(r.outcome, OUTCOME_RESTS);
            assert_rel(r.rest_angle, thc + s, 1e-8);
            assert_rel(r.e_latch_cam, p.latch_cam_T * s, 1e-7);
            assert_true(r.rest_angle < p.th_latch);
            assert_abs(r.energy_imbalance, 0.0, 1e-8);
        }
    }
}

/* ---- a rigid latch changes nothing -------------------------------------- */

typedef struct { size_t n, cap; double *v; } trace;

static int keep(double t, double th, double w, double i, void *user)
{
    trace *tr = user;
    if (tr->n + 4 > tr->cap) {
        size_t cap = tr->cap ? 2 * tr->cap : 4096;
        double *v = realloc(tr->v, cap * sizeof *v);
        if (!v)
            return 1;
        tr->v = v;
        tr->cap = cap;
    }
    tr->v[tr->n++] = t;
    tr->v[tr->n++] = th;
    tr->v[tr->n++] = w;
    tr->v[tr->n++] = i;
    return 0;
}

/* Run P with the latch code off (as every design with latch.* at its
 * defaults) and with it forced on around a rigid stop and no cam: every
 * result field and every sample must be the same bits. */
static void same_bits(model_params p, const char *what)
{
    model_result a, b;
    trace ta = { 0, 0, NULL }, tb = { 0, 0, NULL };
    diag e = { "" };
    p.latch_path = 0;
    assert_int_equal(model_run(&p, &a, 0.01, keep, &ta, &e), DS_OK);
    p.latch_path = 1;
    assert_int_equal(model_run(&p, &b, 0.01, keep, &tb, &e), DS_OK);
    assert_false(a.latch_compliant || b.latch_compliant);
    if (memcmp(&a, &b, sizeof a) != 0)
        fail_msg("%s: the results differ with the latch code on a rigid latch", what);
    assert_int_equal(ta.n, tb.n);
    if (memcmp(ta.v, tb.v, ta.n * sizeof *ta.v) != 0)
        fail_msg("%s: the trajectories differ", what);
    free(ta.v);
    free(tb.v);
}

static void a_rigid_latch_leaves_every_result_identical(void **state)
{
    (void)state;
    for (size_t m = 0; m < NMETHODS; m++) {
        model_kind kd = METHODS[m].kind;
        model_solver sv = METHODS[m].solver;
        same_bits(paper_ledger(50, kd, sv), "latches");
        model_params p = paper_ledger(200, kd, sv);
        p.L = 0.5;
        p.th_pre = 40 * DEG;
        p.J_r = 2e-5;
        p.T_out = 0.002;
        p.T_r = 0.01e-3;
        p.eta_b = 0.7;
        p.eta_f = 0.5;
        same_bits(p, "turns back, sticks"); /* reversals, gear switches, sticks */
        p = paper_ledger(1e4, kd, sv);
        p.th_pre = 60 * DEG;
        same_bits(p, "rests"); /* the rest band */
    }
}

/* Contact starts counted by the test from a dense sample of the run's
 * trajectory: crossings of a face (the stop's at th_latch upward, the
 * pawl's at th_latch - free_play downward once past it) at a speed of at
 * least FRAC of the first contact's, the speed at the crossing taken
 * from the samples on its two sides (linear in t between them). */
typedef struct crossing_count {
    double th_stop, th_pawl, frac, v0, t_prev, th_prev, w_prev;
    int armed, have_prev;
    size_t n;
} crossing_count;

static int count_crossings(double t, double theta, double omega, double current, void *user)
{
    (void)current;
    crossing_count *c = user;
    if (c->have_prev) {
        double faces[2] = { c->th_stop, c->th_pawl };
        for (int f = 0; f < 2; f++) {
            double a = c->th_prev - faces[f], b = theta - faces[f];
            int up = a < 0 && b >= 0, down = a > 0 && b <= 0;
            if (!(f == 0 ? up : (down && c->armed)))
                continue;
            double s = a / (a - b), v = fabs(c->w_prev + s * (omega - c->w_prev));
            if (c->v0 == 0.0) {
                c->v0 = v;
                c->n++;
            } else if (v >= c->frac * c->v0) {
                c->n++;
            }
        }
        if (c->th_prev < c->th_pawl && theta >= c->th_pawl)
            c->armed = 1;
    }
    c->t_prev = t;
    c->th_prev = theta;
    c->w_prev = omega;
    c->have_prev = 1;
    return 0;
}

/* latch_impacts counts the contacts begun at a closing speed of at least
 * latch.impact_threshold of the latch speed.  Without free play the panel
 * chatters between the stop and the pawl (one face): the count is the
 * same for every solver and tolerance, and equals the crossings a dense
 * sample of the trajectory shows; a threshold of 0 counts every contact. */
static void impact_counts_agree_between_solvers_and_tolerances_and_with_the_trajectory(void **state)
{
    (void)state;
    static const double frac[] = { 0.0, 0.01 };
    static const double free_play[] = { 0.0, 0.5 * DEG };
    static const model_solver solvers[] = { SOLVER_EXACT, SOLVER_RODAS4, SOLVER_DP45 };
    static const double rtol[] = { 1e-6, 1e-9 };
    for (size_t fp = 0; fp < 2; fp++)
        for (size_t k = 0; k < sizeof frac / sizeof frac[0]; k++) {
            model_params p = paper_ledger(50, MODEL_REDUCED, SOLVER_EXACT);
            compliant(&p, 1e6, 1.0, free_play[fp]);
            p.latch_impact_frac = frac[k];
            crossing_count cc = { p.th_latch, p.th_latch - p.latch_free_play, frac[k], 0, 0, 0, 0, 0, 0, 0 };
            model_result r;
            diag e = { "" };
            if (model_run(&p, &r, 1e-5, count_crossings, &cc, &e) != DS_OK)
                fail_msg("model_run: %s", e.msg);
            size_t want = r.latch_impacts;
            /* the sampled count: within one of the events' (a contact at
             * the threshold's edge, its speed between two samples) */
            if (cc.n + 1 < want || cc.n > want + 1)
                fail_msg("free play %g deg, threshold %g: %zu impacts, %zu crossings sampled",
                         free_play[fp] / DEG, frac[k], want, cc.n);
            for (size_t s = 0; s < 3; s++)
                for (size_t t = 0; t < 2; t++) {
                    model_params q = p;
                    q.solver_requested = q.solver = solvers[s];
                    q.rtol = rtol[t];
                    model_result rq = run_ok(&q);
                    if (rq.latch_impacts != want)
                        fail_msg("free play %g deg, threshold %g: solver %d rtol %g counts %zu, exact %zu",
                                 free_play[fp] / DEG, frac[k], (int)solvers[s], rtol[t], rq.latch_impacts, want);
                }
            if (fp == 0 && k == 1)
                assert_true(want > 10);
        }
}

/* P's run on SOLVER at rtol 1e-10, atol 1e-13: the reference for exact. */
static model_result tight_run(model_params p, model_solver solver)
{
    p.solver_requested = p.solver = solver;
    p.rtol = 1e-10;
    p.atol = 1e-13;
    p.max_steps = 50000000;
    return run_ok(&p);
}

/* Without free play the stop's face is the pawl's: one crossing is two
 * events' roots of the same function, which exact may locate 2e-14 s
 * apart (their rounding); that was counted as two contacts, and the count
 * came and went with a 1e-9 change of R_ext (found by a random comparison
 * with rodas4: 32 impacts against rodas4's and dp45's 31 at every
 * tolerance).  The design, and R_ext about it: exact's count is rodas4's
 * and dp45's at rtol 1e-10, and the trajectory's sampled crossings. */
static void a_face_crossed_once_is_one_contact_whatever_the_rounding_of_its_two_events(void **state)
{
    (void)state;
    static const char *const sets[] = {
        "deployment.start_angle=-12.7041 deg", "motor.friction_torque=0.496694 mNm",
        "gearbox.backdrive_efficiency=0.587706", "motor.rotor_inertia=5.60454 gcm^2",
        "motor.magnet_tempco=-0.000763937 1/K", "latch.stiffness=2248.72 N m/rad",
    };
    static const double r_ext[] = { 47.7309575, 47.73095751, 47.7309574 };
    static design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    for (size_t j = 0; j < sizeof sets / sizeof sets[0]; j++)
        if (design_set_assignment(&d, sets[j], &e) != DS_OK)
            fail_msg("%s: %s", sets[j], e.msg);
    for (size_t k = 0; k < sizeof r_ext / sizeof r_ext[0]; k++) {
        model_params p;
        assert_int_equal(model_params_from_design(&d, r_ext[k], MODEL_REDUCED, &p, &e), DS_OK);
        p.solver_requested = p.solver = SOLVER_EXACT;
        assert_true(p.latch_free_play == 0.0);
        crossing_count cc = { p.th_latch, p.th_latch, p.latch_impact_frac, 0, 0, 0, 0, 0, 0, 0 };
        model_result r;
        if (model_run(&p, &r, 1e-5, count_crossings, &cc, &e) != DS_OK)
            fail_msg("model_run: %s", e.msg);
        if (cc.n + 1 < r.latch_impacts || cc.n > r.latch_impacts + 1)
            fail_msg("R_ext %.10g: %zu impacts, %zu crossings sampled", r_ext[k], r.latch_impacts, cc.n);
        for (int s = 0; s < 2; s++) {
            model_result rq = tight_run(p, s ? SOLVER_DP45 : SOLVER_RODAS4);
            if (rq.latch_impacts != r.latch_impacts)
                fail_msg("R_ext %.10g: exact counts %zu impacts, %s %zu", r_ext[k], r.latch_impacts,
                         s ? "dp45" : "rodas4", rq.latch_impacts);
        }
    }
}

/* A light damper (k 1e7 N m/rad, d 0.003 N m s/rad): at the end the panel
 * chatters against the stop and the pawl at speeds of 1e-4 rad/s, and each
 * contact begun at the face (x = 0) is 2 k x for d / k = 3e-10 s, then
 * k x + d xd.  exact took that switch's side from its derivative (its value,
 * -d xd, is below the noise of k th_latch), missed it, and ran whole
 * contacts on 2 k x: 326 reversals against 334, the damping's energy 8e-5
 * too high, a settle 3.4 ms early (found by a random comparison with
 * rodas4).  Against rodas4 and dp45 at rtol 1e-10: the counts identical,
 * the damping's energy to 1e-7, the settle time to 1e-6 (the default
 * design, R_ext 50 ohm, the reduced model). */
static void a_contact_begun_at_the_face_switches_to_k_x_plus_d_xd_when_the_damping_exceeds_the_spring(void **state)
{
    (void)state;
    static design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "latch.stiffness=1e7 N m/rad", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "latch.damping=0.003 N m s/rad", &e), DS_OK);
    model_params p;
    assert_int_equal(model_params_from_design(&d, 50, MODEL_REDUCED, &p, &e), DS_OK);
    p.solver_requested = p.solver = SOLVER_EXACT;
    model_result r = run_ok(&p);
    assert_true(r.reversals > 100);
    for (int s = 0; s < 2; s++) {
        model_result rq = tight_run(p, s ? SOLVER_DP45 : SOLVER_RODAS4);
        const char *nm = s ? "dp45" : "rodas4";
        if (rq.reversals != r.reversals || rq.latch_impacts != r.latch_impacts)
            fail_msg("exact: %zu reversals, %zu impacts; %s %zu, %zu", r.reversals, r.latch_impacts, nm, rq.reversals,
                     rq.latch_impacts);
        if (!(fabs(r.e_latch_damping - rq.e_latch_damping) <= 1e-7 * rq.e_latch_damping))
            fail_msg("the latch's damping: exact %.10g J, %s %.10g J", r.e_latch_damping, nm,
                     rq.e_latch_damping);
        if (!(fabs(r.latch_settle_time - rq.latch_settle_time) <= 1e-6 * rq.latch_settle_time))
            fail_msg("settled: exact at %.10g s, %s at %.10g s", r.latch_settle_time, nm, rq.latch_settle_time);
    }
}

/* The design's defaults: a rigid latch, the latch code off. */
static void the_defaults_keep_the_latch_code_off(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load_string(&d,
                                        "motor = { terminal_resistance = \"4 ohm\"; back_emf_constant = \"16 mV s/rad\";"
                                        " torque_constant = \"16 mNm/A\"; };\n"
                                        "gearbox = { ratio = 100; };\npanel = { inertia = \"0.2 kg m^2\"; };\n"
                                        "spring = { stiffness = \"0.1 N m/rad\"; preload_angle = \"180 deg\"; };\n",
                                        "t.cfg", &e),
                     DS_OK);
    model_params p;
    assert_int_equal(model_params_from_design(&d, 10, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(p.latch_path, 0);
    assert_true(p.latch_k == 0 && p.latch_d == 0 && p.latch_free_play == 0 && p.latch_cam_T == 0);
    assert_true(isnan(p.gear_rated_T) && isnan(p.gear_peak_T));
    model_result r = run_ok(&p);
    assert_false(r.latch_compliant);
    assert_true(isnan(r.latch_peak_torque) && isnan(r.gear_peak_torque) && isnan(r.latch_rebound));
    assert_int_equal(r.latch_impacts, 0);
    /* with a stiffness the code runs */
    assert_int_equal(design_set_assignment(&d, "latch.stiffness=1e4 N m/rad", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 10, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(p.latch_path, 1);
    assert_rel(p.latch_k, 1e4, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(undamped_impact_peak_and_rebound_follow_the_energy_balance),
        cmocka_unit_test(light_damping_restitution_is_the_oscillators_within_the_laws_difference),
        cmocka_unit_test(energy_ledger_closes_through_the_impacts),
        cmocka_unit_test(a_damped_latch_settles_within_a_hundredth_of_a_degree_of_its_rest),
        cmocka_unit_test(with_gravity_or_a_harness_a_latch_settles_when_the_reference_does),
        cmocka_unit_test(without_gravity_or_a_harness_the_settle_is_identical_bit_for_bit),
        cmocka_unit_test(a_cam_too_strong_stops_the_panel_short_where_its_work_equals_the_spring_energy),
        cmocka_unit_test(a_rigid_latch_leaves_every_result_identical),
        cmocka_unit_test(impact_counts_agree_between_solvers_and_tolerances_and_with_the_trajectory),
        cmocka_unit_test(a_face_crossed_once_is_one_contact_whatever_the_rounding_of_its_two_events),
        cmocka_unit_test(a_contact_begun_at_the_face_switches_to_k_x_plus_d_xd_when_the_damping_exceeds_the_spring),
        cmocka_unit_test(the_defaults_keep_the_latch_code_off),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
