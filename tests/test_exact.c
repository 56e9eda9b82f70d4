/* SPDX-License-Identifier: MIT */
/* test_exact: the exact solver (simulation.solver = "exact") against
 * Rodas4 at rtol 1e-12 on the test designs (outcomes and counts identical,
 * every quantity within 1e-10 or within Rodas4's own convergence), the
 * energy ledger to rounding, and a stress corpus of single-mode designs
 * (critical and near-critical damping, L -> 0, large L, grazing latches,
 * microsecond contacts) against the tests' own matrix exponential with a
 * dense scan and bisection (and their peaks by a dense scan and golden
 * section). */
#include "testutil.h"
#include "paper.h"
#include "expm.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "design.h"
#include "design_read.h"
#include "model.h"
#include "run.h"
#include "settings.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The paper's hardware with k_e = k_t (a ledger that closes). */
static model_params base(double r_ext, model_kind kind)
{
    model_params p = paper(r_ext, kind, SOLVER_EXACT);
    p.k_e = p.k_t = 16e-3;
    return p;
}

static model_result run_ok(const model_params *p, const char *what)
{
    model_result r;
    diag e = { "" };
    if (model_run(p, &r, 0, NULL, NULL, &e) != DS_OK)
        fail_msg("%s: model_run: %s", what, e.msg);
    return r;
}

static model_params with(model_params p, model_solver s, double rtol)
{
    p.solver_requested = p.solver = s;
    p.rtol = rtol;
    p.atol = rtol * 1e-2;
    p.max_steps = 50000000;
    return p;
}

/* ---- the corpus ---------------------------------------------------------- */

typedef struct test_design {
    char name[48];
    model_params p;
} test_design;

static size_t corpus(test_design *c, size_t max)
{
    size_t n = 0;
#define ADD(nm, expr) do { if (n < max) { snprintf(c[n].name, sizeof c[n].name, "%s %s", nm, \
        k ? "full" : "reduced"); c[n].p = (expr); n++; } } while (0)
    for (int k = 0; k < 2; k++) {
        model_kind kind = k ? MODEL_FULL : MODEL_REDUCED;
        model_params p;
        ADD("paper 50 ohm", base(50, kind));
        ADD("paper 0 ohm", base(0, kind));
        p = base(20, kind); p.eta_b = p.eta_f = 0.7; p.th0 = 10 * DEG;
        ADD("lossy gear", p);
        /* a heavy rotor and unequal efficiencies: the gear's power turns */
        /* preload short of the latch and a heavy rotor: past the preload the
         * rotor drives the output (the forward efficiency), then it turns */
        p = base(200, kind); p.th_pre = 40 * DEG; p.J_r = 2e-5; p.eta_b = 0.7; p.eta_f = 0.5;
        ADD("gear mode switches", p);
        p.T_r = 2e-4;
        ADD("gear switches, motor friction", p);
        p = base(50, kind); p.T_out = 0.02; p.T_r = 0.08e-3;
        ADD("coulomb", p);
        p = base(50, kind); p.T_out = 0.3;
        ADD("stalls", p);
        p = base(30, kind); p.L = 3.0; p.eta_b = p.eta_f = 0.8;
        ADD("slow inductance", p);
        /* L = 0.09 H with no resistor: the current and the speed make a
         * complex pair (about -22 +- 10i) beside a slow real root, where
         * the characteristic cubic's Newton wandered (tests/test_lti.c) */
        p = base(0, kind); p.L = 0.09; p.eta_b = p.eta_f = 0.6;
        ADD("complex electrical pair", p);
        /* almost no braking, a latch beyond the preload: it swings back and forth */
        p = base(1e6, kind); p.th_latch = 200 * DEG; p.F_out = 1e-4; p.max_time = 100;
        ADD("reversals", p);
        p = base(1e6, kind); p.th_latch = 200 * DEG; p.T_out = 0.01; p.T_r = 1e-5; p.eta_b = 0.7;
        p.eta_f = 0.6; p.max_time = 200;
        ADD("stick-slip", p);
        p = base(0, kind); p.th_latch = 170 * DEG;
        ADD("overdamped rest", p);
        p = base(50, kind); p.latch_cam_T = 0.05; p.latch_cam_travel = 5 * DEG; p.latch_path = 1;
        ADD("cam", p);
        p = base(50, kind); p.k_h = 0.02; p.th_h = 0.3; p.J_out += 0.05; p.T_out += 0.005; p.T_rig = 0.005;
        ADD("harness and trolley", p);
        /* the temperature's R(T), k(T) as model_params_from_design makes them at -40 C */
        p = base(50, kind); p.R *= 1 + 3.9e-3 * (233.15 - 293.15); p.R_tot = p.R + p.R_ext;
        p.k_e = p.k_t *= 1 - 1e-3 * (233.15 - 293.15);
        ADD("cold", p);
        p = base(50, kind); p.latch_k = 1e5; p.latch_d = 5; p.latch_path = 1;
        ADD("compliant latch", p);
        p = base(50, kind); p.latch_k = 1e4; p.latch_d = 0.2; p.latch_free_play = 2 * DEG; p.latch_path = 1;
        ADD("compliant latch, free play", p);
        p = base(50, kind); p.latch_k = 1e5; p.latch_d = 0; p.latch_free_play = 1 * DEG; p.latch_path = 1;
        p.max_time = 2;
        ADD("undamped latch", p);
    }
#undef ADD
    return n;
}

/* |a - b| within TOL relative to max(|b|, SCALE) */
static void near(const char *nm, const char *what, double a, double b, double tol, double scale)
{
    if (isnan(a) && isnan(b))
        return;
    double e = fabs(a - b) / fmax(fabs(b), scale);
    if (!(e <= tol))
        fail_msg("%s: %s exact %.17g, rodas4 %.17g (rel %.3g > %.3g)", nm, what, a, b, e, tol);
}

static void exact_matches_rodas4_at_rtol_1e_12_on_the_test_designs(void **state)
{
    (void)state;
    test_design c[64];
    size_t n = corpus(c, 64);
    int switches = 0, sticks = 0, reversals = 0, impacts = 0, settled = 0;
    for (size_t k = 0; k < n; k++) {
        const char *nm = c[k].name;
        model_params pe = with(c[k].p, SOLVER_EXACT, c[k].p.rtol);
        model_result a = run_ok(&pe, nm);
        model_params p12 = with(c[k].p, SOLVER_RODAS4, 1e-12);
        model_result b = run_ok(&p12, nm);
        assert_int_equal(a.solver, SOLVER_EXACT);
        if (a.outcome != b.outcome)
            fail_msg("%s: outcome %s, rodas4 %s", nm, model_outcome_name(a.outcome), model_outcome_name(b.outcome));
        if (a.reversals != b.reversals || a.sticks != b.sticks || a.mode_switches != b.mode_switches)
            fail_msg("%s: reversals %zu/%zu sticks %zu/%zu gear switches %zu/%zu", nm, a.reversals,
                     b.reversals, a.sticks, b.sticks, a.mode_switches, b.mode_switches);
        if (c[k].p.latch_free_play > 0 && a.latch_impacts != b.latch_impacts)
            fail_msg("%s: impacts %zu, rodas4 %zu", nm, a.latch_impacts, b.latch_impacts);
        switches += a.mode_switches > 0;
        sticks += a.sticks > 0;
        reversals += a.reversals > 0;
        impacts += a.latch_impacts > 1;
        const double T = 1e-10;
        near(nm, "deploy_time", a.deploy_time, b.deploy_time, T, 0);
        near(nm, "latch_speed", a.latch_speed, b.latch_speed, T, 0);
        near(nm, "peak_speed", a.peak_speed, b.peak_speed, T, 0);
        near(nm, "peak_current", a.peak_current, b.peak_current, T, 0);
        near(nm, "max_angle", a.max_angle, b.max_angle, T, 0);
        near(nm, "rest_angle", a.rest_angle, b.rest_angle, T, 0);
        near(nm, "latch_peak_torque", a.latch_peak_torque, b.latch_peak_torque, T, 0);
        near(nm, "gear_peak_torque", a.gear_peak_torque, b.gear_peak_torque, T, 0);
        near(nm, "latch_rebound", a.latch_rebound, b.latch_rebound, T, 0);
        double es = fabs(b.e_spring);
        const double *ea = &a.e_spring, *eb = &b.e_spring;
        for (int q = 0; q < 8; q++) /* spring .. gear */
            near(nm, "an energy", ea[q], eb[q], T, es);
        near(nm, "latch damping energy", a.e_latch_damping, b.e_latch_damping, T, es);
        near(nm, "latch elastic energy", a.e_latch_elastic, b.e_latch_elastic, T, es);
        near(nm, "harness energy", a.e_harness, b.e_harness, T, es);
        /* Times at which a decaying motion enters its rest band, and the
         * state at max_time after many impacts, are ill-conditioned: Rodas4
         * itself moves them by more than 1e-10 from rtol 1e-11 to 1e-12.
         * There exact must agree with it to ten times that. */
        model_params p11 = with(c[k].p, SOLVER_RODAS4, 1e-11);
        model_result b11 = run_ok(&p11, nm);
        const double *ta[4] = { &a.rest_time, &a.latch_settle_time, &a.final_time, &a.final_angle };
        const double *tb[4] = { &b.rest_time, &b.latch_settle_time, &b.final_time, &b.final_angle };
        const double *tc[4] = { &b11.rest_time, &b11.latch_settle_time, &b11.final_time, &b11.final_angle };
        static const char *tn[4] = { "rest_time", "latch_settle_time", "final_time", "final_angle" };
        for (int q = 0; q < 4; q++) {
            double conv = isnan(*tb[q]) ? 0 : fabs(*tb[q] - *tc[q]) / fmax(fabs(*tb[q]), 1e-300);
            near(nm, tn[q], *ta[q], *tb[q], fmax(T, 10 * conv), 0);
        }
        settled += !isnan(a.latch_settle_time);
    }
    /* the corpus has what it claims */
    print_message("corpus: %zu designs; %d with gear switches, %d sticks, %d reversals, %d impacts, %d settle\n", n,
                  switches, sticks, reversals, impacts, settled);
    assert_true(switches >= 2 && sticks >= 2 && reversals >= 2 && impacts >= 2 && settled >= 2);
}

static void exact_closes_the_energy_ledger_to_rounding(void **state)
{
    (void)state;
    test_design c[64];
    size_t n = corpus(c, 64);
    for (size_t k = 0; k < n; k++) {
        model_result a = run_ok(&c[k].p, c[k].name);
        if (!(fabs(a.energy_imbalance) <= 1e-11))
            fail_msg("%s: energy imbalance %.3g", c[k].name, a.energy_imbalance);
    }
    /* the chattering latch of the lock-up studies: thousands of contacts */
    model_params p = base(50, MODEL_REDUCED);
    p.latch_k = 1e6;
    p.latch_d = 1;
    p.latch_path = 1;
    model_result r = run_ok(&p, "1e6 N m/rad");
    assert_true(r.steps > 5000);
    assert_true(fabs(r.energy_imbalance) <= 1e-11);
    assert_false(isnan(r.latch_settle_time));
}

/* ---- single-mode designs against the matrix exponential ----------------
 * Ideal gear, no Coulomb friction, a rigid latch: one linear mode until the
 * latch (or until w falls to 0).  The state matrix is written here from
 * the equations of include/model.h:
 *   J w' = k_s (th_pre - th) - (F_out + n^2 F_r) w + n k_t i,  J = J_out + n^2 J_r
 *   L i' = -R_tot i - k_e n w       (reduced: i = -k_e n w / R_tot) */
static int linear_of(const model_params *p, double *A, double *b)
{
    double n = p->n, J = p->J_out + n * n * p->J_r, F = p->F_out + n * n * p->F_r;
    if (p->used == MODEL_FULL) {
        double M[9] = { 0, 1, 0, -p->k_s / J, -F / J, n * p->k_t / J, 0, -p->k_e * n / p->L, -p->R_tot / p->L };
        memcpy(A, M, sizeof M);
        b[0] = 0;
        b[1] = p->k_s * p->th_pre / J;
        b[2] = 0;
        return 3;
    }
    double c = F + n * n * p->k_t * p->k_e / p->R_tot;
    double M[4] = { 0, 1, -p->k_s / J, -c / J };
    memcpy(A, M, sizeof M);
    b[0] = 0;
    b[1] = p->k_s * p->th_pre / J;
    return 2;
}

/* The first time in (0, T] at which x_I - V changes sign (from its sign at
 * 0), by a dense scan of N points (long double) and bisection (binary128);
 * -1 if none. */
static double truth_crossing(int n, const double *A, const double *b, const double *x0, int idx, double v,
                             double T, int N)
{
    double x[3];
    truth_state(n, A, b, x0, 0, x);
    double g0 = x[idx] - v, a = 0;
    for (int j = 1; j <= N; j++) {
        double tj = T * j / N;
        truth_state(n, A, b, x0, tj, x);
        if ((x[idx] - v) * g0 <= 0) {
            double lo = a, hi = tj;
            for (int it = 0; it < 200 && hi - lo > 1e-16 * hi; it++) {
                double mid = 0.5 * (lo + hi);
                truth_state_q(n, A, b, x0, mid, x);
                if ((x[idx] - v) * g0 > 0)
                    lo = mid;
                else
                    hi = mid;
            }
            return hi;
        }
        a = tj;
    }
    return -1;
}

/* The largest |x_I| over [0, T] (the full model's current: I = 2), by a
 * dense scan of N points and golden section about the best, in binary128
 * near it; with I = -1 the reduced model's current, -k_e n w / R_tot
 * (COEF = -k_e n / R_tot times x_1). */
static double truth_peak(int n, const double *A, const double *b, const double *x0, int idx, double coef,
                         double T, int N)
{
    double x[3], best = -1, tb = 0;
    for (int j = 0; j <= N; j++) {
        double tj = T * j / N;
        truth_state(n, A, b, x0, tj, x);
        double v = fabs(idx < 0 ? coef * x[1] : x[idx]);
        if (v > best) {
            best = v;
            tb = tj;
        }
    }
    double a = fmax(0, tb - T / N), c = fmin(T, tb + T / N);
    const double gr = 0.6180339887498949;
    for (int it = 0; it < 120; it++) {
        double u = c - gr * (c - a), w = a + gr * (c - a), xu[3], xw[3];
        truth_state_q(n, A, b, x0, u, xu);
        truth_state_q(n, A, b, x0, w, xw);
        double vu = fabs(idx < 0 ? coef * xu[1] : xu[idx]), vw = fabs(idx < 0 ? coef * xw[1] : xw[idx]);
        if (vu > vw)
            c = w;
        else
            a = u;
    }
    truth_state_q(n, A, b, x0, 0.5 * (a + c), x);
    return fmax(best, fabs(idx < 0 ? coef * x[1] : x[idx]));
}

/* R_ext for damping ratio ZETA of the reduced model. */
static double r_ext_for_zeta(const model_params *p, double zeta)
{
    double n = p->n, J = p->J_out + n * n * p->J_r, F = p->F_out + n * n * p->F_r;
    double c = 2 * zeta * sqrt(p->k_s * J);
    return n * n * p->k_t * p->k_e / (c - F) - p->R;
}

static void check_single_mode(model_params p, const char *what)
{
    double A[9], b[3], x0[3] = { p.th0, 0, 0 };
    int n = linear_of(&p, A, b);
    /* the latch, or the first stop (w back to 0), whichever is first */
    double T = fmin(p.max_time, 60.0);
    double t_latch = truth_crossing(n, A, b, x0, 0, p.th_latch, T, 4000);
    double t_stop = -1;
    {
        /* w starts at 0: look from a moment after */
        double x1[3], h = 1e-6;
        truth_state(n, A, b, x0, h, x1);
        double ts = truth_crossing(n, A, b, x1, 1, 0.0, T, 4000);
        t_stop = ts > 0 ? ts + h : -1;
    }
    model_result r = run_ok(&p, what);
    if (t_latch > 0 && (t_stop < 0 || t_latch < t_stop)) {
        if (r.outcome != OUTCOME_LATCHED)
            fail_msg("%s: %s; the matrix exponential latches at %.17g s", what, model_outcome_name(r.outcome),
                     t_latch);
        double x[3];
        truth_state_q(n, A, b, x0, t_latch, x);
        if (!(fabs(r.deploy_time - t_latch) <= 1e-11 * t_latch) || !(fabs(r.latch_speed - x[1]) <= 1e-9 * fabs(x[1])))
            fail_msg("%s: latched at %.17g s at %.17g rad/s; the matrix exponential: %.17g s, %.17g rad/s", what,
                     r.deploy_time, r.latch_speed, t_latch, x[1]);
        /* the peaks over the deployment: the speed's, and the current's
         * (the full model's state, the reduced model's -k_e n w / R_tot) */
        double pw = truth_peak(n, A, b, x0, 1, 0, t_latch, 4000);
        double pi_ = n == 3 ? truth_peak(n, A, b, x0, 2, 0, t_latch, 4000)
                            : truth_peak(n, A, b, x0, -1, -p.k_e * p.n / p.R_tot, t_latch, 4000);
        if (!(fabs(r.peak_speed - pw) <= 1e-10 * pw) || !(fabs(r.peak_current - pi_) <= 1e-10 * pi_))
            fail_msg("%s: peaks %.17g rad/s, %.17g A; the matrix exponential: %.17g rad/s, %.17g A", what,
                     r.peak_speed, r.peak_current, pw, pi_);
    } else {
        if (r.outcome == OUTCOME_LATCHED)
            fail_msg("%s: latched at %.17g s; the matrix exponential stops at %.17g s without", what,
                     r.deploy_time, t_stop);
        assert_true(r.reversals >= 1 || r.sticks >= 1 || r.outcome != OUTCOME_LATCHED);
        if (t_stop > 0) {
            double x[3];
            truth_state_q(n, A, b, x0, t_stop, x);
            assert_rel(r.max_angle, x[0], 1e-11);
        }
    }
}

static void single_mode_designs_match_the_matrix_exponential(void **state)
{
    (void)state;
    srand(5);
    char what[96];
    for (int k = 0; k < 2; k++) {
        model_kind kind = k ? MODEL_FULL : MODEL_REDUCED;
        /* critical damping and a hair either side of it */
        static const double zetas[] = { 1.0, 1.0 + 1e-9, 1.0 - 1e-9, 1.0 + 1e-6, 0.3, 3.0, 0.05 };
        for (size_t z = 0; z < sizeof zetas / sizeof zetas[0]; z++) {
            model_params p = base(0, kind);
            p.R_ext = r_ext_for_zeta(&p, zetas[z]);
            p.R_tot = p.R + p.R_ext;
            p.max_time = 200;
            snprintf(what, sizeof what, "zeta %.10g %s", zetas[z], k ? "full" : "reduced");
            check_single_mode(p, what);
        }
        /* random designs */
        for (int j = 0; j < 40; j++) {
            model_params p = base(0, kind);
            double u1 = (double)rand() / RAND_MAX, u2 = (double)rand() / RAND_MAX, u3 = (double)rand() / RAND_MAX;
            p.R_ext = pow(10, -1 + 5 * u1);
            p.R_tot = p.R + p.R_ext;
            p.k_s = 0.02 + 0.5 * u2;
            p.J_out = 0.01 + u3;
            p.th_pre = (100 + 100 * (double)rand() / RAND_MAX) * DEG;
            p.max_time = 200;
            snprintf(what, sizeof what, "random %d %s", j, k ? "full" : "reduced");
            check_single_mode(p, what);
        }
    }
    /* the full model with L -> 0 (a nanosecond pole) and a large L */
    static const double Ls[] = { 1e-9, 1e-7, 0.5, 5.0 };
    for (size_t j = 0; j < sizeof Ls / sizeof Ls[0]; j++) {
        model_params p = base(20, MODEL_FULL);
        p.L = Ls[j];
        snprintf(what, sizeof what, "L = %g H", Ls[j]);
        check_single_mode(p, what);
    }
}

/* An underdamped swing whose peak angle is just above or just below the
 * latch: the grazing crossing is found, the near miss is not latched. */
static void a_grazing_latch_is_neither_missed_nor_invented(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        model_params p = base(1e4, k ? MODEL_FULL : MODEL_REDUCED);
        double A[9], b[3], x0[3] = { p.th0, 0, 0 }, x[3];
        int n = linear_of(&p, A, b);
        double x1[3];
        truth_state_q(n, A, b, x0, 1e-6, x1);
        double t_peak = truth_crossing(n, A, b, x1, 1, 0.0, 60, 4000) + 1e-6;
        truth_state_q(n, A, b, x0, t_peak, x);
        for (int e = 4; e <= 10; e += 2) {
            double d = pow(10, -e);
            p.th_latch = x[0] - d;
            model_result r = run_ok(&p, "just below the peak");
            if (r.outcome != OUTCOME_LATCHED)
                fail_msg("latch %g rad below the peak: %s", d, model_outcome_name(r.outcome));
            p.th_latch = x[0] + d;
            r = run_ok(&p, "just above the peak");
            if (r.outcome == OUTCOME_LATCHED)
                fail_msg("latch %g rad above the peak: latched at %.17g s", d, r.deploy_time);
            assert_rel(r.max_angle, x[0], 1e-12);
        }
    }
}

/* ---- contacts of microseconds ------------------------------------------
 * An undamped stop (d = 0: one linear piece, tau = k x) of 1e8..1e12 N m/rad:
 * contact periods down to 2.7 us.  The contact ends where the test's own
 * matrix exponential of the contact mode says; each piece's end reaches the
 * sampler (dt 0). */
typedef struct ends { double t[4096]; size_t n; } ends;

static int keep_end(double t, double th, double w, double i, void *user)
{
    (void)th;
    (void)w;
    (void)i;
    ends *e = user;
    if (e->n < 4096)
        e->t[e->n++] = t;
    return 0;
}

static void microsecond_contacts_end_where_the_matrix_exponential_says(void **state)
{
    (void)state;
    static const double ks[] = { 1e8, 1e10, 1e12 };
    for (size_t j = 0; j < sizeof ks / sizeof ks[0]; j++) {
        model_params p = base(50, MODEL_REDUCED);
        p.latch_k = ks[j];
        p.latch_d = 0;
        p.latch_free_play = 10 * DEG; /* the first rebound flies free */
        p.latch_path = 1;
        p.max_time = 1.7;
        ends e = { { 0 }, 0 };
        model_result r;
        diag d = { "" };
        assert_int_equal(model_run(&p, &r, 0, keep_end, &e, &d), DS_OK);
        /* the contact mode from the first contact: J w' = k_s (th_pre - th)
         * - k (th - th_latch) - c w */
        double A[9], b[3];
        linear_of(&p, A, b);
        double J = p.J_out + p.n * p.n * p.J_r;
        A[2] -= ks[j] / J;
        b[1] += ks[j] * p.th_latch / J;
        double x0[3] = { p.th_latch, r.latch_speed, 0 };
        double period = 2 * PI * sqrt(J / ks[j]);
        double t_end = truth_crossing(2, A, b, x0, 0, p.th_latch, period, 2000);
        assert_true(t_end > 0);
        t_end += r.deploy_time;
        size_t q = 0;
        while (q < e.n && e.t[q] < t_end - 1e-9)
            q++;
        if (q == e.n || fabs(e.t[q] - t_end) > 1e-14 * t_end + 1e-3 * period * 1e-9)
            fail_msg("k %g: contact ends at %.17g s by the matrix exponential; the nearest piece end %.17g s",
                     ks[j], t_end, q < e.n ? e.t[q] : -1.0);
        /* the rounding floor of a stiff contact's elastic energy: theta
         * is known to eps theta_latch, so 1/2 k x^2 to k x eps theta_latch,
         * x = sqrt(2 E / k), at each contact */
        double E = r.e_spring, floor_e = DBL_EPSILON * p.th_latch * sqrt(2 * ks[j] * E) / E;
        if (!(fabs(r.energy_imbalance) <= fmax(1e-12, 10 * floor_e * (double)(r.latch_impacts + 1))))
            fail_msg("k %g: energy imbalance %.3g (rounding floor %.3g per impact)", ks[j], r.energy_imbalance, floor_e);
    }
}

/* An efficiency of 1e-300 (J = J_out + n^2 J_r / eta_b of 1e300): the
 * panel creeps by 1e-295 deg in the run's 600 s.  The current's terms were
 * near the subnormal range, where its value rounds to 0 or 4.9e-324 at
 * random, and the derivatives decay to exactly 0 by 55 s: the search found a
 * root every 2e-14 s, or the same root for ever, and the run never ended
 * (nor heeded SIGTERM).  The run must end, agree with Rodas4, and scale as
 * the run at 1e-30 does (the motion is proportional to eta there). */
static void a_panel_that_creeps_at_an_efficiency_of_1e_300_ends_its_run(void **state)
{
    (void)state;
    alarm(120); /* a hang guard, not a bet on the machine's speed */
    for (int k = 0; k < 2; k++) {
        model_kind kind = k ? MODEL_FULL : MODEL_REDUCED;
        model_params p = base(50, kind), q;
        p.eta_b = p.eta_f = 1e-300;
        p.max_time = 600;
        q = p;
        q.eta_b = q.eta_f = 1e-30;
        model_result r = run_ok(&p, "eta 1e-300"), r30 = run_ok(&q, "eta 1e-30");
        model_params pr = with(p, SOLVER_RODAS4, 1e-10);
        model_result rr = run_ok(&pr, "eta 1e-300, rodas4");
        const char *nm = k ? "full" : "reduced";
        assert_int_equal(r.outcome, rr.outcome);
        assert_false(r.deployed);
        if (!(r.final_angle > 0))
            fail_msg("%s: final angle %g", nm, r.final_angle);
        near(nm, "final angle", r.final_angle, rr.final_angle, 1e-6, 0);
        near(nm, "final angle / the run at 1e-30's, times 1e270", r.final_angle / r30.final_angle * 1e270, 1.0,
             1e-6, 0);
        near(nm, "peak speed", r.peak_speed, rr.peak_speed, 1e-6, 0);
    }
    alarm(0);
}

/* Run design D in a child process with a 120 s hang guard: NULL when the
 * run ended (an answer or an error), else what happened. */
static const char *run_in_child(const design *d)
{
    fflush(NULL);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        alarm(120);
        run_result r;
        diag e = { "" };
        (void)run_design(d, &r, &e);
        _exit(0);
    }
    int ws;
    assert_int_equal(waitpid(pid, &ws, 0), pid);
    if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0)
        return NULL;
    return WIFSIGNALED(ws) && WTERMSIG(ws) == SIGALRM ? "did not end in 120 s"
           : WIFSIGNALED(ws)                          ? strsignal(WTERMSIG(ws))
                                                      : "exit status not 0";
}

/* Every real key of the default design (rigid and with a compliant
 * latch, full and reduced) at its range's ends and near them (its least
 * value, 1e-12 of the default where the range starts at 0, its largest,
 * and the default times 1e6 and 1e-6, where in range): each run ends, by
 * an answer or an error, never a signal.  It found three runs that never
 * ended (gearbox.efficiency, gearbox.backdrive_efficiency and
 * spring.stiffness at 1e-300). */
static void every_real_key_at_the_ends_of_its_range_ends_its_run(void **state)
{
    (void)state;
    static const char *extra[][2] = { { NULL, NULL },
                                      { "latch.stiffness=1e6 N m/rad", "latch.damping=1 N m s/rad" },
                                      { "simulation.model=reduced", NULL } };
    char bad[2048] = "";
    int runs = 0;
    for (size_t x = 0; x < sizeof extra / sizeof extra[0]; x++) {
        static design d0, d;
        diag e = { "" };
        design_init(&d0);
        assert_int_equal(design_load(&d0, "configs/default.cfg", &e), DS_OK);
        for (int k = 0; k < 2; k++)
            if (extra[x][k])
                assert_int_equal(design_set_assignment(&d0, extra[x][k], &e), DS_OK);
        for (int id = 0; id < S_COUNT; id++) {
            const settings_info *s = &settings_table[id];
            if (s->type != SET_REAL)
                continue;
            double lo = s->min, hi = s->max, def = design_get(&d0, (settings_id)id), v[5];
            int nv = 0;
            v[nv++] = (s->flags & SETF_MIN_OPEN) ? (lo == 0 ? 1e-300 : lo * (1 + 1e-12)) : lo;
            if (lo == 0)
                v[nv++] = 1e-12 * (isfinite(def) && def != 0 ? fabs(def) : 1);
            v[nv++] = isfinite(hi) ? hi : 1e300;
            if (isfinite(def) && def != 0) {
                v[nv++] = def * 1e6;
                v[nv++] = def * 1e-6;
            }
            for (int j = 0; j < nv; j++) {
                double num;
                char why[256];
                if (!(v[j] >= lo && v[j] <= hi)
                    || design_value_from_number((settings_id)id, v[j], &num, why, sizeof why) != 0)
                    continue;
                runs++;
                d = d0;
                design_assign_number(&d, (settings_id)id, num);
                const char *what = run_in_child(&d);
                if (what) {
                    size_t l = strlen(bad);
                    snprintf(bad + l, sizeof bad - l, "\n  %s%s%s: %s.%s = %.6g: %s", extra[x][0] ? extra[x][0] : "",
                             extra[x][1] ? ", " : "", extra[x][1] ? extra[x][1] : "", s->group, s->name, num, what);
                }
            }
        }
    }
    if (bad[0])
        fail_msg("runs that did not end with an answer or an error:%s", bad);
    if (runs < 300)
        fail_msg("only %d runs: the range's ends were not reached", runs);
}

/* Combinations that a sweep of random triples of keys at their ranges'
 * ends found never ending: no spring (1e-300 N m/rad) against a viscous
 * friction of 1 N m s/rad, whose fast pair's terms went subnormal near
 * their underflow (the search then found a root every few microseconds);
 * a back-drive efficiency of 1e-300.  Each must end and agree with
 * Rodas4 on the outcome. */
static void the_combinations_a_sweep_found_end_their_runs(void **state)
{
    (void)state;
    static const char *sets[][4] = {
        { "motor.viscous_friction=1 N m s/rad", "spring.stiffness=1e-300 N m/rad", NULL, NULL },
        { "motor.viscous_friction=1 N m s/rad", "spring.stiffness=1e-300 N m/rad", "latch.stiffness=1e6 N m/rad",
          "latch.damping=1 N m s/rad" },
        { "spring.stiffness=1e-300 N m/rad", "panel.mass=10000 kg", "motor.viscous_friction=1 N m s/rad",
          "latch.stiffness=1e6 N m/rad" },
        { "gearbox.backdrive_efficiency=1e-300", "motor.viscous_friction=0.377 N m s/rad",
          "latch.stiffness=1e6 N m/rad", "latch.damping=1 N m s/rad" },
    };
    for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
        static design d;
        diag e = { "" };
        design_init(&d);
        assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
        for (int j = 0; j < 4; j++)
            if (sets[k][j] && design_set_assignment(&d, sets[k][j], &e) != DS_OK)
                fail_msg("%s: %s", sets[k][j], e.msg);
        const char *what = run_in_child(&d);
        if (what)
            fail_msg("%s, %s, ...: %s", sets[k][0], sets[k][1], what);
        run_result a, b;
        alarm(120);
        assert_int_equal(run_design(&d, &a, &e), DS_OK);
        assert_int_equal(design_set_text(&d, S_SIM_SOLVER, "rodas4", "test", &e), DS_OK);
        assert_int_equal(run_design(&d, &b, &e), DS_OK);
        alarm(0);
        if (a.model.outcome != b.model.outcome)
            fail_msg("%s, %s, ...: exact %s, rodas4 %s", sets[k][0], sets[k][1], model_outcome_name(a.model.outcome),
                     model_outcome_name(b.model.outcome));
    }
}

static void exact_refuses_nonlinear_designs_naming_the_key(void **state)
{
    (void)state;
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_SIM_SOLVER, "exact", "test", &e), DS_OK);
    model_params p;
    assert_int_equal(model_params_from_design(&d, 10, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(p.solver, SOLVER_EXACT);
    assert_int_equal(design_set_text(&d, S_ENV_RHO, "1.2 kg/m^3", "test", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_PANEL_WIDTH, "0.6 m", "test", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_PANEL_LENGTH, "0.6 m", "test", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 10, MODEL_AUTO, &p, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "environment.air_density"));
    assert_non_null(strstr(e.msg, "simulation.solver"));
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_SIM_SOLVER, "exact", "test", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_ENV_G, "9.81 m/s^2", "test", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_PANEL_MASS, "2 kg", "test", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_PANEL_CG, "0.3 m", "test", &e), DS_OK);
    assert_int_equal(design_set_text(&d, S_ENV_TILT, "90 deg", "test", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 10, MODEL_AUTO, &p, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "environment.hinge_tilt"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_matches_rodas4_at_rtol_1e_12_on_the_test_designs),
        cmocka_unit_test(exact_closes_the_energy_ledger_to_rounding),
        cmocka_unit_test(single_mode_designs_match_the_matrix_exponential),
        cmocka_unit_test(a_grazing_latch_is_neither_missed_nor_invented),
        cmocka_unit_test(microsecond_contacts_end_where_the_matrix_exponential_says),
        cmocka_unit_test(exact_refuses_nonlinear_designs_naming_the_key),
        cmocka_unit_test(a_panel_that_creeps_at_an_efficiency_of_1e_300_ends_its_run),
        cmocka_unit_test(every_real_key_at_the_ends_of_its_range_ends_its_run),
        cmocka_unit_test(the_combinations_a_sweep_found_end_their_runs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
