/* SPDX-License-Identifier: MIT */
/* test_model: deployments against independent truth: the closed-form
 * solution of the linear model (a matrix exponential written here, in long
 * double, sharing nothing with the solver), the energy balance, limits. */
#include "testutil.h"
#include "paper.h"

#include <string.h>

#include "model.h"
#include "design_read.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The paper's hardware (tests/paper.h), its solver chosen by the model. */
static model_params paper_auto(double r_ext, model_kind kind)
{
    return paper(r_ext, kind, SOLVER_AUTO);
}

/* ---- closed form: x' = A x + b, x(0) = x0, by exp of the augmented
 * matrix [[A, b], [0, 0]] (scaling and squaring, Taylor, long double) ---- */
typedef long double ld;
#define MX 4

static void mat_mul(int n, ld a[MX][MX], ld b[MX][MX], ld out[MX][MX])
{
    ld t[MX][MX];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            ld s = 0;
            for (int k = 0; k < n; k++)
                s += a[i][k] * b[k][j];
            t[i][j] = s;
        }
    memcpy(out, t, sizeof t);
}

static void expm(int n, ld a[MX][MX], ld t, ld out[MX][MX])
{
    ld m[MX][MX], term[MX][MX], sum[MX][MX];
    ld norm = 0;
    for (int i = 0; i < n; i++) {
        ld row = 0;
        for (int j = 0; j < n; j++)
            row += fabsl(a[i][j] * t);
        if (row > norm) norm = row;
    }
    int s = 0;
    while (norm > 0.25L) {
        norm /= 2;
        s++;
    }
    ld scale = ldexpl(t, -s);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            m[i][j] = a[i][j] * scale;
            term[i][j] = sum[i][j] = (i == j);
        }
    for (int k = 1; k <= 24; k++) {
        mat_mul(n, term, m, term);
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) {
                term[i][j] /= k;
                sum[i][j] += term[i][j];
            }
    }
    for (int q = 0; q < s; q++)
        mat_mul(n, sum, sum, sum);
    memcpy(out, sum, sizeof sum);
}

typedef struct linear {
    int n;              /* states: theta, omega[, i], plus the constant 1 */
    ld a[MX][MX];
    ld x0[MX];
} linear;

/* The linear system of P while back-driving with constant Coulomb torques. */
static linear linear_of(const model_params *p)
{
    linear L;
    memset(&L, 0, sizeof L);
    ld n = p->n, f = 1.0L / p->eta_b;
    ld J = p->J_out + f * n * n * p->J_r;
    ld F = p->F_out + f * n * n * p->F_r;
    ld T = p->T_out + f * n * p->T_r;
    int full = p->used == MODEL_FULL;
    L.n = full ? 4 : 3;
    int one = L.n - 1;
    L.a[0][1] = 1;
    L.a[1][0] = -p->k_s / J;
    L.a[1][one] = (p->k_s * (ld)p->th_pre - T) / J;
    if (full) {
        L.a[1][1] = -F / J;
        L.a[1][2] = f * n * p->k_t / J;
        L.a[2][1] = -p->k_e * n / p->L;
        L.a[2][2] = -p->R_tot / p->L;
    } else {
        L.a[1][1] = -(F + f * n * n * p->k_t * p->k_e / p->R_tot) / J;
    }
    L.x0[0] = p->th0;
    L.x0[one] = 1;
    return L;
}

static void linear_at(const linear *L, ld t, ld x[MX])
{
    ld e[MX][MX];
    expm(L->n, (ld(*)[MX])L->a, t, e);
    for (int i = 0; i < L->n; i++) {
        x[i] = 0;
        for (int j = 0; j < L->n; j++)
            x[i] += e[i][j] * L->x0[j];
    }
}

/* First t where component IDX of the exact solution crosses LEVEL going in
 * DIR (+1 up, -1 down): scan, then bisect to 1e-14 s. */
static ld linear_first_crossing(const linear *L, int idx, ld level, int dir, ld t_max)
{
    ld x[MX], dt = 1e-3L, a = 0, b = 0;
    ld ga = 0;
    int found = 0;
    for (ld t = dt; t <= t_max; t += dt) {
        linear_at(L, t, x);
        ld g = dir * (x[idx] - level);
        if (g >= 0 && t > dt) {
            b = t;
            found = 1;
            break;
        }
        a = t;
        ga = g;
    }
    (void)ga;
    if (!found) return -1;
    for (int it = 0; it < 200 && b - a > 1e-14L; it++) {
        ld m = 0.5L * (a + b);
        linear_at(L, m, x);
        if (dir * (x[idx] - level) >= 0) b = m;
        else a = m;
    }
    return 0.5L * (a + b);
}

/* x(s) = expm(A s) x0 */
static void propagate(const linear *L, ld s, const ld x0[MX], ld out[MX])
{
    ld e[MX][MX];
    expm(L->n, (ld(*)[MX])L->a, s, e);
    for (int i = 0; i < L->n; i++) {
        out[i] = 0;
        for (int j = 0; j < L->n; j++)
            out[i] += e[i][j] * x0[j];
    }
}

typedef ld (*state_fn)(const linear *L, const ld *x, const void *u);

/* First t in (0, t_max] where G turns >= 0 along the exact solution from X0
 * at t = 0: march with the exact one-step map expm(A dt), then bisect to
 * 1e-13 s.  XT gets the state there; -1 if there is none. */
static ld first_root(const linear *L, const ld x0[MX], state_fn g, const void *u, ld dt,
                     ld t_max, ld xt[MX])
{
    ld e[MX][MX], x[MX], xn[MX];
    expm(L->n, (ld(*)[MX])L->a, dt, e);
    memcpy(x, x0, sizeof x);
    for (ld t = 0; t < t_max; t += dt) {
        for (int i = 0; i < L->n; i++) {
            xn[i] = 0;
            for (int j = 0; j < L->n; j++)
                xn[i] += e[i][j] * x[j];
        }
        if (g(L, xn, u) >= 0) {
            ld lo = 0, hi = dt, xm[MX];
            for (int it = 0; it < 200 && hi - lo > 1e-13L; it++) {
                ld m = 0.5L * (lo + hi);
                propagate(L, m, x, xm);
                if (g(L, xm, u) >= 0) hi = m;
                else lo = m;
            }
            propagate(L, hi, x, xt);
            return t + hi;
        }
        memcpy(x, xn, sizeof x);
    }
    return -1;
}

static ld g_omega_falls(const linear *L, const ld *x, const void *u)
{
    (void)L;
    (void)u;
    return -x[1];
}

static ld g_latch(const linear *L, const ld *x, const void *u)
{
    (void)L;
    return x[0] - ((const model_params *)u)->th_latch;
}

/* The rest criterion of include/model.h on the exact solution, forward
 * motion back-driving the gear: V = 1/2 J w^2 + 1/2 k (th - th_eq)^2
 * (+ 1/2 f (k_t/k_e) L i^2) has fallen to 1/2 k band^2; J = J_out + f n^2
 * J_r, or without motor Coulomb friction J_out + n^2 J_r and f = 1. */
static ld g_rested(const linear *L, const ld *x, const void *u)
{
    const model_params *p = u;
    ld f = 1.0L / p->eta_b;
    ld th_eq = p->th_pre - (p->T_out + f * p->n * p->T_r) / p->k_s;
    if (p->T_r == 0)
        f = 1;
    ld J = p->J_out + f * p->n * p->n * p->J_r;
    ld d = x[0] - th_eq;
    ld V = 0.5L * J * x[1] * x[1] + 0.5L * p->k_s * d * d;
    if (L->n == 4)
        V += 0.5L * f * p->k_t / p->k_e * p->L * x[2] * x[2];
    return 0.5L * p->k_s * (ld)MODEL_REST_BAND * MODEL_REST_BAND - V;
}

static void check_against_closed_form(model_params p)
{
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    assert_int_equal(r.mode_switches, 0);
    linear L = linear_of(&p);
    ld t_exact = linear_first_crossing(&L, 0, p.th_latch, +1, 200);
    ld x[MX];
    linear_at(&L, t_exact, x);
    assert_rel(r.deploy_time, (double)t_exact, 1e-7);
    assert_rel(r.latch_speed, (double)x[1], 1e-7);
}

static void reduced_model_matches_closed_form_at_50_ohm(void **state)
{
    (void)state;
    check_against_closed_form(paper_auto(50, MODEL_REDUCED));
}

static void reduced_model_matches_closed_form_with_r_ext_zero(void **state)
{
    (void)state;
    check_against_closed_form(paper_auto(0, MODEL_REDUCED));
}

static model_result check_balance(model_params p, double tol);
static model_params lossy_case(void);
static model_params slow_inductance_case(void);
static model_params coulomb_case(void);

static void lossy_backdrive_and_start_angle_match_closed_form(void **state)
{
    (void)state;
    check_against_closed_form(lossy_case());
}

static void stiff_full_model_matches_closed_form(void **state)
{
    (void)state;
    check_against_closed_form(paper_auto(10, MODEL_FULL));
}

static void slow_inductance_full_model_matches_closed_form(void **state)
{
    (void)state;
    check_against_closed_form(slow_inductance_case());
}

static void coulomb_friction_shifts_the_closed_form(void **state)
{
    (void)state;
    check_against_closed_form(coulomb_case());
}

static void check_stall_against_closed_form(model_params p)
{
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_RESTS);
    assert_int_equal(r.sticks, 1);
    assert_false(r.deployed);
    assert_true(isnan(r.deploy_time));
    linear L = linear_of(&p);
    /* omega rises from 0, so look for its first downward crossing after
     * it has become positive */
    ld t_stop = linear_first_crossing(&L, 1, 0, -1, 200);
    ld x[MX];
    linear_at(&L, t_stop, x);
    assert_rel(r.final_time, (double)t_stop, 1e-7);
    assert_rel(r.final_angle, (double)x[0], 1e-7);
    assert_true(r.final_angle < p.th_latch);
    /* it sticks for good where it stops: within the friction band */
    assert_rel(r.rest_time, (double)t_stop, 1e-7);
    assert_rel(r.rest_angle, (double)x[0], 1e-7);
    assert_rel(r.max_angle, (double)x[0], 1e-7);
}

/* Friction larger than the spring torque at the latch: the panel starts,
 * slows and sticks where omega first returns to zero. */
static model_params stall_case(void)
{
    model_params p = paper_auto(50, MODEL_REDUCED);
    p.T_out = 0.3; /* between k_s (pi - pi/2) = 0.236 and k_s pi = 0.471 */
    return p;
}

static void stall_angle_matches_closed_form(void **state)
{
    (void)state;
    check_stall_against_closed_form(stall_case());
}

/* The same design with the full model and the given solver. */
static model_params as_full(model_params p, model_solver solver)
{
    p.requested = p.used = MODEL_FULL;
    p.solver = solver;
    return p;
}

static model_params lossy_case(void)
{
    model_params p = paper_auto(20, MODEL_REDUCED);
    p.eta_b = p.eta_f = 0.7;
    p.th0 = 10 * DEG;
    return p;
}

static model_params slow_inductance_case(void)
{
    /* L/R of a tenth of a second: the current visibly lags the speed */
    model_params p = paper_auto(30, MODEL_FULL);
    p.L = 3.0;
    p.eta_b = p.eta_f = 0.8;
    return p;
}

static model_params coulomb_case(void)
{
    model_params p = paper_auto(50, MODEL_REDUCED);
    p.T_out = 0.02;
    p.T_r = 0.08e-3;
    return p;
}

static void every_closed_form_case_holds_for_the_full_model_with_rodas4(void **state)
{
    (void)state;
    const model_params cases[] = { paper_auto(50, MODEL_REDUCED), paper_auto(0, MODEL_REDUCED),
                                   lossy_case(), paper_auto(10, MODEL_FULL),
                                   slow_inductance_case(), coulomb_case() };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++)
        check_against_closed_form(as_full(cases[k], SOLVER_RODAS4));
    check_stall_against_closed_form(as_full(stall_case(), SOLVER_RODAS4));
}

static void the_full_model_matches_closed_form_with_dp45_too(void **state)
{
    (void)state;
    check_against_closed_form(as_full(paper_auto(10, MODEL_FULL), SOLVER_DP45));
    check_against_closed_form(as_full(slow_inductance_case(), SOLVER_DP45));
}

static void the_reduced_model_matches_closed_form_with_rodas4(void **state)
{
    (void)state;
    /* --solver rodas4 on the reduced model: its Jacobian folds i = c_i w
     * into the omega column */
    model_params p = paper_auto(0, MODEL_REDUCED);
    p.solver = SOLVER_RODAS4;
    check_against_closed_form(p);
    p = lossy_case();
    p.solver = SOLVER_RODAS4;
    check_against_closed_form(p);
    p = coulomb_case();
    p.solver = SOLVER_RODAS4;
    check_balance(p, 1e-6);
}

static void a_panel_that_just_passes_the_latch_latches(void **state)
{
    (void)state;
    /* Preload short of the latch, so that the panel's overshoot peaks just
     * past it (by 1e-6 relative), then would swing back: it must latch, not
     * be reported stalled past the latch.  Underdamped closed form:
     * theta_max = th_pre (1 + exp(-zeta pi / sqrt(1 - zeta^2))). */
    model_params p = paper_auto(50, MODEL_REDUCED);
    p.rtol = 1e-6;
    p.atol = 1e-9;
    double n2 = p.n * p.n;
    double J = p.J_out + n2 * p.J_r, c = p.F_out + n2 * p.F_r + n2 * p.k_t * p.k_e / p.R_tot;
    double zeta = c / (2 * sqrt(p.k_s * J));
    double os = exp(-zeta * PI / sqrt(1 - zeta * zeta));
    p.th_pre = p.th_latch * (1 + 1e-6) / (1 + os);
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    double t_peak = PI / (sqrt(p.k_s / J) * sqrt(1 - zeta * zeta));
    assert_true(r.deploy_time < t_peak);
    assert_rel(r.final_angle, p.th_latch, 1e-12);
    /* and just short of it, it turns back short of the latch at the
     * closed form's peak, swings about the preload angle and rests there */
    p.th_pre = p.th_latch * (1 - 1e-4) / (1 + os);
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_RESTS);
    assert_true(r.turned_back);
    assert_true(r.max_angle < p.th_latch);
    assert_rel(r.max_angle, p.th_pre * (1 + os), 1e-7);
    assert_rel(r.rest_angle, p.th_pre, 1e-15);
    assert_true(fabs(r.final_angle - p.th_pre) <= MODEL_REST_BAND);
}

static void panel_that_cannot_beat_friction_does_not_start(void **state)
{
    (void)state;
    model_params p = paper_auto(50, MODEL_REDUCED);
    p.T_out = 0.15 * PI + 1e-9; /* more than k_s (pi - 0) */
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_NOT_STARTED);
    assert_abs(r.final_angle, 0, 0);
}

static void timeout_is_a_result_not_an_error(void **state)
{
    (void)state;
    model_params p = paper_auto(0, MODEL_REDUCED);
    p.max_time = 1.0;
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_TIMEOUT);
    assert_abs(r.final_time, 1.0, 1e-12);
}

static void step_limit_is_a_solver_error_with_a_message(void **state)
{
    (void)state;
    model_params p = paper_auto(0, MODEL_FULL);
    p.solver = SOLVER_RODAS4;
    p.max_steps = 100;
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_ERR_SOLVER);
    assert_non_null(strstr(e.msg, "step limit"));
    assert_non_null(strstr(e.msg, "max_steps"));
    /* the exact solver counts its pieces against the same limit: a
     * compliant latch's contacts need hundreds */
    p = paper_auto(50, MODEL_REDUCED);
    p.latch_k = 1e6;
    p.latch_d = 1;
    p.latch_path = 1;
    p.max_steps = 10;
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_ERR_SOLVER);
    assert_non_null(strstr(e.msg, "exact"));
    assert_non_null(strstr(e.msg, "max_steps"));
    /* DP45 forced on the stiff full model: the message points to rodas4 */
    p = paper_auto(0, MODEL_FULL);
    p.solver = SOLVER_DP45;
    p.max_steps = 1000;
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_ERR_SOLVER);
    assert_non_null(strstr(e.msg, "dp45"));
    assert_non_null(strstr(e.msg, "--solver rodas4"));
}

static model_result check_balance(model_params p, double tol)
{
    model_result r;
    p.k_e = p.k_t; /* the balance holds only when they are equal in SI */
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_true(r.e_spring > 0);
    if (!(fabs(r.energy_imbalance) <= tol))
        fail_msg("energy imbalance %.3g (spring %.9g J)", r.energy_imbalance, r.e_spring);
    return r;
}

static void energy_balances_for_the_reduced_model(void **state)
{
    (void)state;
    model_params p = paper_auto(20, MODEL_REDUCED);
    p.eta_b = 0.6;
    p.eta_f = 0.6;
    p.T_out = 0.01;
    p.T_r = 0.05e-3;
    check_balance(p, 1e-6);
}

static void energy_balances_for_the_full_model(void **state)
{
    (void)state;
    model_params p = paper_auto(5, MODEL_FULL);
    p.L = 0.5;
    p.eta_b = 0.75;
    p.eta_f = 0.9;
    p.T_out = 0.01;
    check_balance(as_full(p, SOLVER_RODAS4), 1e-6);
    check_balance(as_full(p, SOLVER_DP45), 1e-6);
    /* and with the paper's stiff 180 uH, where the quadratures see the
     * microsecond transient */
    check_balance(as_full(paper_auto(20, MODEL_FULL), SOLVER_RODAS4), 1e-6);
}

static void energy_balances_through_gear_mode_switches_with_rodas4(void **state)
{
    (void)state;
    model_params p = paper_auto(200, MODEL_FULL);
    p.th_pre = 40 * DEG;
    p.J_r = 2e-5;
    p.k_e = p.k_t;
    p.eta_b = 0.7;
    p.eta_f = 0.5;
    p.solver = SOLVER_RODAS4;
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.solver, SOLVER_RODAS4);
    assert_true(r.mode_switches >= 1);
    if (!(fabs(r.energy_imbalance) <= 1e-6))
        fail_msg("energy imbalance %.3g with %zu switches", r.energy_imbalance, r.mode_switches);
    assert_true(r.e_gear > 0);
}

static void energy_balances_through_gear_mode_switches(void **state)
{
    (void)state;
    /* Preload short of the latch and a heavy rotor: past the preload the
     * panel decelerates and the rotor's inertia drives the output (the
     * forward efficiency applies), then the spring stops it. */
    model_params p = paper_auto(200, MODEL_REDUCED);
    p.th_pre = 40 * DEG;
    p.J_r = 2e-5;
    p.k_e = p.k_t;
    p.eta_b = 0.7;
    p.eta_f = 0.5;
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_true(r.mode_switches >= 1);
    assert_true(r.reversals >= 1);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_RESTS);
    if (!(fabs(r.energy_imbalance) <= 1e-6))
        fail_msg("energy imbalance %.3g with %zu switches", r.energy_imbalance, r.mode_switches);
    assert_true(r.e_gear > 0);
}

static void paper_printed_back_emf_constant_breaks_the_energy_balance(void **state)
{
    (void)state;
    /* k_e = 100.8e-3 "V s" (per rev/s) is 2 pi too large: the circuit
     * dissipates more than the motor's torque absorbs */
    model_params p = paper_auto(50, MODEL_REDUCED);
    p.k_e = 100.8e-3;
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_true(r.energy_imbalance < -0.1);
}

static void full_and_reduced_agree_on_the_paper_case(void **state)
{
    (void)state;
    const double rexts[] = { 0, 10, 20, 30, 50 };
    for (size_t k = 0; k < 5; k++) {
        model_params pf = paper_auto(rexts[k], MODEL_FULL), pr = paper_auto(rexts[k], MODEL_REDUCED);
        pf.rtol = pr.rtol = 1e-8;
        model_result rf, rr;
        diag e = { "" };
        assert_int_equal(model_run(&pf, &rf, 0, NULL, NULL, &e), DS_OK);
        assert_int_equal(model_run(&pr, &rr, 0, NULL, NULL, &e), DS_OK);
        assert_rel(rr.deploy_time, rf.deploy_time, 1e-4);
        assert_rel(rr.latch_speed, rf.latch_speed, 1e-4);
        assert_rel(rr.peak_current, rf.peak_current, 1e-3);
        /* the full model is stiff: DP45 is held at its stability limit,
         * Rodas4 is not, and exact (what auto uses) is one piece */
        model_params pd = as_full(pf, SOLVER_DP45);
        model_result rd;
        assert_int_equal(model_run(&pd, &rd, 0, NULL, NULL, &e), DS_OK);
        assert_int_equal(rf.solver, SOLVER_EXACT);
        assert_int_equal(rf.steps, 1);
        assert_rel(rd.deploy_time, rf.deploy_time, 1e-7);
        assert_true(rd.steps > 10 * rr.steps);
        assert_true(rd.steps > 100 * rf.steps);
    }
}

static void auto_rule_weighs_the_electrical_time_constant_against_rtol(void **state)
{
    (void)state;
    /* eps = (L/R_tot) / tau_mech_fast: reduced only when eps < rtol */
    design d;
    diag e = { "" };
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    model_params p;
    model_derived dv;
    assert_int_equal(model_params_from_design(&d, 50, MODEL_AUTO, &p, &e), DS_OK);
    model_derive(&p, &dv);
    double eps = dv.tau_e / dv.tau_mech_fast;
    assert_true(eps > p.rtol);
    assert_int_equal(p.used, MODEL_FULL);
    assert_int_equal(p.solver, SOLVER_EXACT); /* linear between events */
    /* loosen rtol past eps: the reduced model is as accurate */
    char v[64];
    snprintf(v, sizeof v, "simulation.rtol=%.17g", 2 * eps);
    assert_int_equal(design_set_assignment(&d, v, &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 50, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(p.used, MODEL_REDUCED);
    assert_int_equal(p.solver, SOLVER_EXACT);
    /* with air drag (not linear) auto's solver follows the model: DP45 on
     * the reduced one, Rodas4 on the full */
    model_params q = p;
    q.k_air = 1e-3;
    model_params_pick_solver(&q);
    assert_int_equal(q.solver, SOLVER_DP45);
    q.used = MODEL_FULL;
    model_params_pick_solver(&q);
    assert_int_equal(q.solver, SOLVER_RODAS4);
    /* a forced solver is kept; the fall-back applies only under auto */
    assert_int_equal(design_set_assignment(&d, "simulation.solver=rodas4", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 50, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(p.solver, SOLVER_RODAS4);
    assert_int_equal(model_params_fall_back(&p), 0);
    assert_int_equal(design_set_assignment(&d, "simulation.rtol=1e-8", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "simulation.solver=auto", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 50, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(model_params_fall_back(&p), 1);
    assert_int_equal(p.used, MODEL_REDUCED);
    assert_int_equal(p.solver, SOLVER_EXACT);
    assert_int_equal(model_params_from_design(&d, 50, MODEL_FULL, &p, &e), DS_OK);
    assert_int_equal(model_params_fall_back(&p), 0);
}

typedef struct { size_t starts, n; double t_last; } restart_count;

static int count_starts(double t, double th, double w, double i, void *user)
{
    restart_count *c = user;
    (void)th;
    (void)w;
    (void)i;
    if (t == 0.0) {
        c->starts++;
        c->n = 0;
    }
    c->n++;
    c->t_last = t;
    return 0;
}

static void model_run_applies_the_auto_fall_back_itself(void **state)
{
    (void)state;
    /* DP45 on the stiff full model hits the step limit (see
     * step_limit_is_a_solver_error_with_a_message); under "auto" model_run
     * reruns the reduced model itself, and its result is exactly the
     * reduced model's own run */
    model_params p = paper_auto(0, MODEL_AUTO);
    p.used = MODEL_FULL;
    p.solver_requested = p.solver = SOLVER_DP45;
    p.max_steps = 1000;
    model_result r, rr;
    diag e = { "" };
    restart_count c = { 0, 0, 0 };
    assert_int_equal(model_run(&p, &r, 0.01, count_starts, &c, &e), DS_OK);
    assert_string_equal(e.msg, "");
    assert_true(r.fell_back);
    assert_int_equal(r.used, MODEL_REDUCED);
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    /* the caller's parameters are not changed */
    assert_int_equal(p.used, MODEL_FULL);
    /* the sampler saw the rerun start again at t = 0, and the rerun's
     * samples alone cover the deployment on the grid */
    assert_int_equal(c.starts, 2);
    assert_int_equal(c.n, (size_t)floor(r.deploy_time / 0.01) + 2);
    model_params q = paper_auto(0, MODEL_REDUCED);
    q.solver_requested = q.solver = SOLVER_DP45;
    q.max_steps = 1000;
    assert_int_equal(model_run(&q, &rr, 0, NULL, NULL, &e), DS_OK);
    assert_false(rr.fell_back);
    assert_true(r.deploy_time == rr.deploy_time);
    assert_true(r.latch_speed == rr.latch_speed);
    assert_int_equal(r.steps, rr.steps);
    /* a model asked for by name does not fall back */
    p.requested = MODEL_FULL;
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_ERR_SOLVER);
}

static void heavy_damping_and_a_tiny_winding_finish_under_auto(void **state)
{
    (void)state;
    /* issue 12.5: both failed after 5 million DP45 steps on the full model */
    design d;
    diag e = { "" };
    model_params p;
    model_result r;
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/default.cfg", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "motor.back_emf_constant=7.9", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 50, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(p.used, MODEL_FULL);
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    assert_false(r.fell_back);
    assert_true(r.steps < 10000);
    design_init(&d);
    assert_int_equal(design_load(&d, "configs/paper-table1.cfg", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "motor.terminal_resistance=0.0885", &e), DS_OK);
    assert_int_equal(design_set_assignment(&d, "motor.inductance=2.33 uH", &e), DS_OK);
    assert_int_equal(model_params_from_design(&d, 0, MODEL_AUTO, &p, &e), DS_OK);
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_false(r.fell_back);
    assert_true(r.steps < 10000);
}

static void auto_picks_reduced_for_microsecond_electrical_time_constant(void **state)
{
    (void)state;
    model_params p = paper_auto(50, MODEL_AUTO);
    model_derived d;
    model_derive(&p, &d);
    assert_true(d.tau_e < 1e-3 * d.tau_mech_fast);
    /* the rule as documented: L/R_tot against 1e-3 of the fastest
     * mechanical time constant 1/max|lambda| of J s^2 + c s + k */
    double J = p.J_out + p.n * p.n * p.J_r, c = p.F_out + p.n * p.n * p.F_r
                                                + p.n * p.n * p.k_t * p.k_e / p.R_tot;
    double disc = c * c - 4 * J * p.k_s;
    double lmax = disc >= 0 ? (c + sqrt(disc)) / (2 * J) : sqrt(p.k_s / J);
    assert_rel(d.tau_mech_fast, 1.0 / lmax, 1e-12);
    assert_rel(d.c_motor, p.n * p.n * p.k_t * p.k_e / p.R_tot, 1e-14);
}

static void peak_speed_is_the_interior_maximum(void **state)
{
    (void)state;
    /* at R_ext = 0 the panel creeps: speed peaks early, then decays */
    model_params p = paper_auto(0, MODEL_REDUCED);
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    linear L = linear_of(&p);
    /* omega' = 0: bisection on the exact omega' = a[1] . x */
    ld lo = 1e-6, hi = r.deploy_time, x[MX];
    for (int it = 0; it < 200; it++) {
        ld m = 0.5L * (lo + hi), d = 0;
        linear_at(&L, m, x);
        for (int j = 0; j < L.n; j++) d += L.a[1][j] * x[j];
        if (d > 0) lo = m;
        else hi = m;
    }
    linear_at(&L, lo, x);
    assert_true(r.peak_speed > r.latch_speed);
    assert_rel(r.peak_speed, (double)x[1], 1e-8);
    assert_rel(r.peak_current, p.k_e * p.n * (double)x[1] / p.R_tot, 1e-8);
}

/* ---- motion in both directions, sticking, honest outcomes ------------- */

/* The default design (configs/default.cfg: the paper's hardware with the
 * gearhead's 60 %). */
static model_params default_design(double r_ext, model_kind kind)
{
    model_params p = paper_auto(r_ext, kind);
    p.eta_f = p.eta_b = 0.6;
    return p;
}

/* Run P; the run itself must succeed. */
static model_result run_ok(const model_params *p)
{
    model_result r;
    diag e = { "" };
    if (model_run(p, &r, 0, NULL, NULL, &e) != DS_OK)
        fail_msg("model_run: %s", e.msg);
    return r;
}

static void full_model_holds_in_the_gear_while_the_current_decays_then_latches(void **state)
{
    (void)state;
    /* --rext 0 --model full --set motor.inductance="3 H": at w = 0 the
     * braking current still flows and the lossy gear holds the panel until
     * it has decayed enough; then the panel deploys. */
    model_params p = default_design(0, MODEL_FULL);
    p.L = 3.0;
    model_result r = run_ok(&p);
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    assert_int_equal(r.sticks, 1);
    assert_int_equal(r.reversals, 0);
    assert_int_equal(r.mode_switches, 0);
    /* the closed form, piecewise: moving until w = 0 at th_s with i_s < 0;
     * held while i = i_s exp(-R t / L) (the spring torque lies between
     * eta_f n (-k_t i) and n (-k_t i) / eta_b); off again from rest when
     * k_s (th_pre - th_s) = n (-k_t i) / eta_b */
    linear L = linear_of(&p);
    ld xs[MX], xl[MX];
    ld t_s = first_root(&L, L.x0, g_omega_falls, NULL, 1e-3L, 100, xs);
    assert_true(t_s > 0);
    ld A = p.k_s * (p.th_pre - xs[0]), tau_m = -p.k_t * xs[2];
    assert_true(A < p.n * tau_m / p.eta_b && A > p.eta_f * p.n * tau_m);
    ld i_b = -A * p.eta_b / (p.n * p.k_t);
    ld t_b = t_s + p.L / p.R_tot * logl(xs[2] / i_b);
    ld x3[MX] = { xs[0], 0, i_b, 1 };
    ld t_l = first_root(&L, x3, g_latch, &p, 1e-3L, 100, xl);
    assert_true(t_l > 0);
    assert_rel(r.deploy_time, (double)(t_b + t_l), 1e-8);
    assert_rel(r.latch_speed, (double)xl[1], 1e-7);
    /* the reference values */
    assert_rel(r.deploy_time, 12.0233385, 1e-6);
    assert_abs(r.latch_speed / DEG, 4.8948, 0.5e-4);
    /* the ledger balances through the stick */
    model_result rb = check_balance(p, 1e-6);
    assert_int_equal(rb.sticks, 1);
}

/* A realistic design whose full model reverses twice in the first
 * milliseconds (the current lags the speed by L/R), then creeps to the
 * latch: no Coulomb friction and a lossless gear, so the whole run is one
 * linear system whatever the direction. */
static model_params reversing(model_kind kind)
{
    model_params p;
    memset(&p, 0, sizeof p);
    p.n = 300;
    p.eta_f = p.eta_b = 1.0;
    p.R = 0.5;
    p.R_ext = 0;
    p.R_tot = 0.5;
    p.L = 1e-3;
    p.k_e = p.k_t = 0.03;
    p.J_out = 0.02;
    p.J_r = 1e-8;
    p.F_out = 0.001;
    p.k_s = 1;
    p.th_pre = 180 * DEG;
    p.th_latch = 90 * DEG;
    p.rtol = 1e-8;
    p.atol = 1e-10;
    p.max_time = 600;
    p.max_steps = 5000000;
    p.requested = p.used = kind;
    return p;
}

static void a_design_that_reverses_twice_still_latches(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        model_params p = reversing(k ? MODEL_REDUCED : MODEL_FULL);
        model_result r = run_ok(&p);
        assert_int_equal(r.outcome, OUTCOME_LATCHED);
        linear L = linear_of(&p);
        ld xl[MX], xr[MX];
        ld t_l = first_root(&L, L.x0, g_latch, &p, 1e-2L, 200, xl);
        assert_rel(r.deploy_time, (double)t_l, 1e-7);
        assert_rel(r.latch_speed, (double)xl[1], 1e-6);
        /* the 112.2900 s: the full model to 1e-6; the reduced
         * model (L -> 0) latches 0.6 ms later, 112.2906 s */
        assert_rel(r.deploy_time, 112.2900, p.used == MODEL_FULL ? 1e-6 : 1e-5);
        if (p.used == MODEL_FULL) {
            assert_int_equal(r.reversals, 2);
            assert_true(r.turned_back);
            /* the exact solution does turn back within the first 10 ms,
             * and its speed changes sign exactly twice in the first 50 */
            assert_true(first_root(&L, L.x0, g_omega_falls, NULL, 1e-6L, 1e-2L, xr) > 0);
            ld e1[MX][MX], x[MX], xn[MX];
            expm(L.n, L.a, 1e-6L, e1);
            memcpy(x, L.x0, sizeof x);
            int changes = 0;
            for (int s = 0; s < 50000; s++) {
                for (int i = 0; i < L.n; i++) {
                    xn[i] = 0;
                    for (int j = 0; j < L.n; j++)
                        xn[i] += e1[i][j] * x[j];
                }
                if (s > 0 && (xn[1] < 0) != (x[1] < 0))
                    changes++;
                memcpy(x, xn, sizeof x);
            }
            assert_int_equal(changes, 2);
        } else {
            assert_int_equal(r.reversals, 0);
        }
        assert_true(fabs(r.energy_imbalance) <= 1e-6);
    }
}

static void a_latch_beyond_the_preload_turns_back_at_the_largest_angle(void **state)
{
    (void)state;
    /* --set deployment.latch_angle="200 deg": the panel turns back at
     * 193.9 deg and swings about the preload angle until it rests there */
    model_params p = default_design(50, MODEL_REDUCED);
    p.th_latch = 200 * DEG;
    model_result r = run_ok(&p);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_RESTS);
    assert_true(r.turned_back);
    assert_abs(r.max_angle / DEG, 193.9, 0.05);
    assert_rel(r.rest_angle, p.th_pre, 1e-15);
    assert_true(fabs(r.final_angle - p.th_pre) <= MODEL_REST_BAND);
    assert_true(r.rest_time > 0 && r.rest_time == r.final_time);
    /* lossless, the largest angle is the closed form's first turning point */
    p = paper_auto(25, MODEL_REDUCED);
    p.th_latch = 200 * DEG;
    r = run_ok(&p);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_RESTS);
    linear L = linear_of(&p);
    ld xt[MX];
    assert_true(first_root(&L, L.x0, g_omega_falls, NULL, 1e-3L, 100, xt) > 0);
    assert_rel(r.max_angle, (double)xt[0], 1e-8);
}

static void an_overdamped_approach_rests_at_a_tolerance_independent_time(void **state)
{
    (void)state;
    /* --rext 0 --set panel.hinge_friction_torque="0.3 N m": the panel
     * creeps towards th_eq = th_pre - T / k_s and never reaches w = 0 */
    const double rtols[] = { 1e-6, 1e-8, 1e-10 };
    model_params p = default_design(0, MODEL_REDUCED);
    p.T_out = 0.3;
    linear L = linear_of(&p);
    ld xt[MX];
    ld t_rest = first_root(&L, L.x0, g_rested, &p, 1e-2L, 1000, xt);
    assert_true(t_rest > 0);
    for (size_t k = 0; k < 3; k++) {
        p.rtol = rtols[k];
        p.atol = 1e-10;
        model_result r = run_ok(&p);
        assert_int_equal(r.outcome, OUTCOME_RESTS);
        assert_int_equal(r.sticks, 0);
        assert_rel(r.rest_angle / DEG, 65.40844, 1e-6);
        assert_rel(r.rest_angle, p.th_pre - p.T_out / p.k_s, 1e-15);
        assert_rel(r.rest_time, (double)t_rest, 1e-6);
        assert_true(fabs(r.final_angle - r.rest_angle) <= MODEL_REST_BAND);
    }
    /* nearby R_ext: the same outcome and angle, no flip to a timeout */
    const double rexts[] = { 0.01, 0.1, 0.5, 1, 2 };
    for (size_t k = 0; k < 5; k++) {
        model_params q = default_design(rexts[k], MODEL_REDUCED);
        q.T_out = 0.3;
        model_result r = run_ok(&q);
        assert_int_equal(r.outcome, OUTCOME_RESTS);
        assert_rel(r.rest_angle, p.th_pre - p.T_out / p.k_s, 1e-15);
        assert_true(r.rest_time < q.max_time);
    }
}

static void the_full_model_rests_by_the_same_criterion(void **state)
{
    (void)state;
    model_params p = default_design(0, MODEL_FULL);
    p.T_out = 0.3;
    p.L = 0.05;
    model_result r = run_ok(&p);
    assert_int_equal(r.outcome, OUTCOME_RESTS);
    linear L = linear_of(&p);
    ld xt[MX];
    ld t_rest = first_root(&L, L.x0, g_rested, &p, 1e-2L, 1000, xt);
    assert_rel(r.rest_time, (double)t_rest, 1e-6);
}

static void the_mirror_image_run_breaks_away_backward_at_the_same_times(void **state)
{
    (void)state;
    /* th -> 2 th_pre - th, w -> -w, i -> -i maps the equations onto
     * themselves (friction opposes the motion either way): a panel started
     * as far beyond the preload as the stowed one is short of it moves
     * backward, is held by the gear while the current decays, breaks away
     * backward and rests at the mirror image */
    model_params p = default_design(0, MODEL_FULL);
    p.L = 3.0;
    p.T_out = 0.02;
    p.th_latch = 3 * PI; /* out of reach */
    model_result fwd = run_ok(&p);
    assert_int_equal(fwd.outcome, OUTCOME_RESTS);
    assert_int_equal(fwd.sticks, 1);
    p.th0 = 2 * p.th_pre - p.th0;
    model_result bwd = run_ok(&p);
    assert_int_equal(bwd.outcome, OUTCOME_TURNED_BACK_RESTS);
    assert_int_equal(bwd.sticks, 1);
    assert_int_equal(bwd.reversals, 0);
    assert_rel(bwd.max_angle, p.th0, 0);
    assert_rel(bwd.rest_time, fwd.rest_time, 1e-7);
    assert_rel(bwd.rest_angle, 2 * p.th_pre - fwd.rest_angle, 1e-12);
    assert_rel(bwd.peak_speed, fwd.peak_speed, 1e-7);
    assert_rel(bwd.peak_current, fwd.peak_current, 1e-7);
    assert_rel(bwd.e_coulomb, fwd.e_coulomb, 1e-7);
}

static void energy_balances_through_sticks_and_reversals(void **state)
{
    (void)state;
    /* Coulomb friction on both sides, a lossy gear with unequal
     * efficiencies and a heavy rotor, the full model: it passes the
     * preload, turns back three times, switching the gear's mode, and
     * sticks inside the friction band */
    model_params p = paper_auto(200, MODEL_FULL);
    p.L = 0.5;
    p.th_pre = 40 * DEG;
    p.J_r = 2e-5;
    p.T_out = 0.002;
    p.T_r = 0.01e-3;
    p.eta_b = 0.7;
    p.eta_f = 0.5;
    model_result r = check_balance(p, 1e-6);
    assert_true(r.reversals >= 2);
    assert_true(r.mode_switches >= 1);
    assert_true(r.sticks >= 1);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_RESTS);
    assert_true(r.e_coulomb > (p.T_out + p.n * p.T_r) * (r.max_angle - p.th0));
    /* the same in the reduced model */
    p.used = p.requested = MODEL_REDUCED;
    r = check_balance(p, 1e-6);
    assert_true(r.reversals >= 2);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_RESTS);
}

static void a_panel_still_swinging_at_max_time_oscillates(void **state)
{
    (void)state;
    model_params p = paper_auto(1e6, MODEL_REDUCED);
    p.th_latch = 370 * DEG; /* beyond the undamped swing, 2 th_pre */
    p.max_time = 30;
    model_result r = run_ok(&p);
    assert_int_equal(r.outcome, OUTCOME_TURNED_BACK_OSCILLATES);
    assert_true(r.reversals >= 2);
    assert_true(isnan(r.rest_time) && isnan(r.rest_angle));
    assert_abs(r.final_time, 30, 1e-12);
}

static void outcome_words_are_the_documented_ones(void **state)
{
    (void)state;
    assert_string_equal(model_outcome_name(OUTCOME_LATCHED), "latched");
    assert_string_equal(model_outcome_name(OUTCOME_NOT_STARTED), "not_started");
    assert_string_equal(model_outcome_name(OUTCOME_TIMEOUT), "timeout");
    assert_string_equal(model_outcome_name(OUTCOME_RESTS), "rests");
    assert_string_equal(model_outcome_name(OUTCOME_TURNED_BACK_RESTS), "turned_back_rests");
    assert_string_equal(model_outcome_name(OUTCOME_TURNED_BACK_OSCILLATES),
                        "turned_back_oscillates");
}

static void latch_kinetic_energy_of_the_panel_side_leaves_out_the_rotor(void **state)
{
    (void)state;
    model_params p = default_design(50, MODEL_REDUCED);
    model_result r = run_ok(&p);
    assert_int_equal(r.outcome, OUTCOME_LATCHED);
    double w = r.latch_speed;
    assert_rel(r.latch_ke, 0.5 * (p.J_out + p.n * p.n * p.J_r) * w * w, 1e-14);
    assert_rel(r.latch_ke_panel, 0.5 * p.J_out * w * w, 1e-14);
    assert_true(r.latch_ke_panel < r.latch_ke);
}

typedef struct { size_t n; double t_last; int bad; } samples;

static int count_sample(double t, double th, double w, double i, void *user)
{
    samples *s = user;
    (void)th;
    (void)w;
    (void)i;
    if (s->n > 0 && !(t > s->t_last)) s->bad++;
    s->t_last = t;
    s->n++;
    return 0;
}

static void samples_cover_the_run_on_a_uniform_grid(void **state)
{
    (void)state;
    model_params p = paper_auto(50, MODEL_REDUCED);
    model_result r;
    diag e = { "" };
    samples s = { 0, 0, 0 };
    assert_int_equal(model_run(&p, &r, 0.01, count_sample, &s, &e), DS_OK);
    assert_int_equal(s.bad, 0);
    assert_abs(s.t_last, r.deploy_time, 0);
    assert_int_equal(s.n, (size_t)floor(r.deploy_time / 0.01) + 2);
}

typedef struct { const linear *L; double worst; size_t n; } dense_check;

static int check_sample(double t, double th, double w, double i, void *user)
{
    dense_check *c = user;
    ld x[MX];
    linear_at(c->L, t, x);
    double d = fmax(fabs(th - (double)x[0]), fmax(fabs(w - (double)x[1]), fabs(i - (double)x[2])));
    if (d > c->worst) c->worst = d;
    c->n++;
    return 0;
}

static void rodas4_samples_follow_the_closed_form_between_steps(void **state)
{
    (void)state;
    /* the trajectory comes from Rodas4's dense output between its steps
     * (about 60 ms apart here): angle, speed and current on a 1 ms grid */
    model_params p = as_full(paper_auto(20, MODEL_FULL), SOLVER_RODAS4);
    p.rtol = 1e-8; /* the design default */
    p.atol = 1e-10;
    linear L = linear_of(&p);
    dense_check c = { &L, 0, 0 };
    model_result r;
    diag e = { "" };
    assert_int_equal(model_run(&p, &r, 1e-3, check_sample, &c, &e), DS_OK);
    assert_true(c.n > 1000);
    if (!(r.steps < c.n / 10))
        fail_msg("%zu steps for %zu samples", r.steps, c.n);
    if (!(c.worst < 2e-8)) /* 3e-9 measured at rtol 1e-8 */
        fail_msg("dense output off the closed form by %.3g (%zu steps)", c.worst, r.steps);
}


/* The parameters at another R_ext from those at one (model_params_at_rext)
 * are the design's own there, byte for byte (model_params_from_design):
 * on every shipped design, at R_ext from 0 to 1e9 ohm, where "auto"
 * changes the model too (a larger R_tot shortens L / R_tot), and a low
 * temperature that moves R_ext(T); an R_ext refused is refused in the
 * same words. */
static void params_at_an_r_ext_are_the_designs_own_there(void **state)
{
    (void)state;
    const char *files[] = { "configs/default.cfg", "configs/paper-table1.cfg", "configs/cases-example.cfg",
                            "configs/ground-vs-orbit.cfg" };
    const double rs[] = { 0.0, 1e-3, 1.0, 10.0, 50.0, 333.3, 1e4, 1e6, 1e9 };
    int models_seen[3] = { 0, 0, 0 };
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++)
        for (int variant = 0; variant < 3; variant++) {
            static design d;
            diag e = { "" };
            design_init(&d);
            assert_int_equal(design_load(&d, files[f], &e), DS_OK);
            if (variant == 1)
                assert_int_equal(design_set_text(&d, S_ENV_T, "-40 C", "test", &e), DS_OK);
            if (variant == 2)
                assert_int_equal(design_set_text(&d, S_MOTOR_L, "20 mH", "test", &e), DS_OK);
            model_params base, want, got;
            assert_int_equal(model_params_from_design(&d, 50.0, MODEL_AUTO, &base, &e), DS_OK);
            for (size_t k = 0; k < sizeof rs / sizeof rs[0]; k++) {
                assert_int_equal(model_params_from_design(&d, rs[k], MODEL_AUTO, &want, &e), DS_OK);
                memset(&got, 0, sizeof got);
                assert_int_equal(model_params_at_rext(&base, rs[k], &got, &e), DS_OK);
                if (memcmp(&want, &got, sizeof want) != 0)
                    fail_msg("%s (variant %d) at %g ohm: the parameters differ", files[f], variant, rs[k]);
                models_seen[want.used]++;
            }
            diag e1 = { "" }, e2 = { "" };
            assert_int_equal(model_params_from_design(&d, -1.0, MODEL_AUTO, &want, &e1), DS_ERR_INPUT);
            assert_int_equal(model_params_at_rext(&base, -1.0, &got, &e2), DS_ERR_INPUT);
            assert_string_equal(e1.msg, e2.msg);
            assert_int_equal(model_params_at_rext(&base, NAN, &got, &e2), DS_ERR_INPUT);
        }
    /* both models were picked somewhere: the "auto" rule was exercised */
    assert_true(models_seen[MODEL_FULL] > 0 && models_seen[MODEL_REDUCED] > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(params_at_an_r_ext_are_the_designs_own_there),
        cmocka_unit_test(reduced_model_matches_closed_form_at_50_ohm),
        cmocka_unit_test(reduced_model_matches_closed_form_with_r_ext_zero),
        cmocka_unit_test(lossy_backdrive_and_start_angle_match_closed_form),
        cmocka_unit_test(stiff_full_model_matches_closed_form),
        cmocka_unit_test(slow_inductance_full_model_matches_closed_form),
        cmocka_unit_test(coulomb_friction_shifts_the_closed_form),
        cmocka_unit_test(stall_angle_matches_closed_form),
        cmocka_unit_test(every_closed_form_case_holds_for_the_full_model_with_rodas4),
        cmocka_unit_test(the_full_model_matches_closed_form_with_dp45_too),
        cmocka_unit_test(the_reduced_model_matches_closed_form_with_rodas4),
        cmocka_unit_test(rodas4_samples_follow_the_closed_form_between_steps),
        cmocka_unit_test(a_panel_that_just_passes_the_latch_latches),
        cmocka_unit_test(panel_that_cannot_beat_friction_does_not_start),
        cmocka_unit_test(timeout_is_a_result_not_an_error),
        cmocka_unit_test(step_limit_is_a_solver_error_with_a_message),
        cmocka_unit_test(energy_balances_for_the_reduced_model),
        cmocka_unit_test(energy_balances_for_the_full_model),
        cmocka_unit_test(energy_balances_through_gear_mode_switches),
        cmocka_unit_test(energy_balances_through_gear_mode_switches_with_rodas4),
        cmocka_unit_test(paper_printed_back_emf_constant_breaks_the_energy_balance),
        cmocka_unit_test(full_and_reduced_agree_on_the_paper_case),
        cmocka_unit_test(auto_picks_reduced_for_microsecond_electrical_time_constant),
        cmocka_unit_test(auto_rule_weighs_the_electrical_time_constant_against_rtol),
        cmocka_unit_test(model_run_applies_the_auto_fall_back_itself),
        cmocka_unit_test(heavy_damping_and_a_tiny_winding_finish_under_auto),
        cmocka_unit_test(peak_speed_is_the_interior_maximum),
        cmocka_unit_test(samples_cover_the_run_on_a_uniform_grid),
        cmocka_unit_test(full_model_holds_in_the_gear_while_the_current_decays_then_latches),
        cmocka_unit_test(a_design_that_reverses_twice_still_latches),
        cmocka_unit_test(a_latch_beyond_the_preload_turns_back_at_the_largest_angle),
        cmocka_unit_test(an_overdamped_approach_rests_at_a_tolerance_independent_time),
        cmocka_unit_test(the_full_model_rests_by_the_same_criterion),
        cmocka_unit_test(the_mirror_image_run_breaks_away_backward_at_the_same_times),
        cmocka_unit_test(energy_balances_through_sticks_and_reversals),
        cmocka_unit_test(a_panel_still_swinging_at_max_time_oscillates),
        cmocka_unit_test(outcome_words_are_the_documented_ones),
        cmocka_unit_test(latch_kinetic_energy_of_the_panel_side_leaves_out_the_rotor),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
