/* SPDX-License-Identifier: MIT */
/* test_ground: the ground test's torques (include/ground.h) against truth
 * written here: a fixed-step RK4 of the equations of motion in long double
 * (sharing nothing with the solver), the pendulum's period from the complete
 * elliptic integral, the ledger's balance, the keys' formulas; and the
 * defaults, which take the plain path, against the ground path forced on
 * the same designs (the same answers to rounding). */
#include "testutil.h"
#include "paper.h"

#include <string.h>

#include "design.h"
#include "design_read.h"
#include "ground.h"
#include "margin.h"
#include "model.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

typedef long double ld;

/* The paper's hardware (tests/paper.h) with k_t = k_e, so that the
 * ledger closes, and tighter tolerances for the reference below. */
static model_params paper_ledger(double r_ext, model_kind kind, model_solver solver)
{
    model_params p = paper(r_ext, kind, solver);
    p.k_t = p.k_e;
    p.rtol = 1e-11;
    p.atol = 1e-13;
    return p;
}

/* ---- the reference: RK4 of the whole system while deploying (w > 0) -----
 *   (J_out + n^2 J_r) w' = k_s (th_pre - th) - k_h (th - th_h) - G sin(th - d)
 *                          - k_air w|w| - (F_out + n^2 F_r) w - (T_out + n T_r)
 *                          + n k_t i
 *   L i' = -R_tot i - k_e n w      (full)    i = -k_e n w / R_tot (reduced)
 * written from the physics, not from src/model_sys.c. */
typedef struct ref_state { ld th, w, i; } ref_state;

static void ref_deriv(const model_params *p, const ref_state *s, ref_state *d)
{
    ld n = p->n, J = p->J_out + n * n * p->J_r;
    int full = p->used == MODEL_FULL;
    ld i = full ? s->i : -(ld)p->k_e * n * s->w / p->R_tot;
    ld T = (ld)p->k_s * (p->th_pre - s->th) - (ld)p->k_h * (s->th - p->th_h)
           - (ld)p->G * sinl(s->th - p->th_down) - (ld)p->k_air * s->w * fabsl(s->w)
           - ((ld)p->F_out + n * n * p->F_r) * s->w
           - ((ld)p->T_out + n * p->T_r) + n * p->k_t * i;
    d->th = s->w;
    d->w = T / J;
    d->i = full ? (-(ld)p->R_tot * s->i - (ld)p->k_e * n * s->w) / p->L : 0;
}

static void ref_step(const model_params *p, ref_state *s, ld h)
{
    ref_state k1, k2, k3, k4, t;
    ref_deriv(p, s, &k1);
    t = (ref_state){ s->th + h / 2 * k1.th, s->w + h / 2 * k1.w, s->i + h / 2 * k1.i };
    ref_deriv(p, &t, &k2);
    t = (ref_state){ s->th + h / 2 * k2.th, s->w + h / 2 * k2.w, s->i + h / 2 * k2.i };
    ref_deriv(p, &t, &k3);
    t = (ref_state){ s->th + h * k3.th, s->w + h * k3.w, s->i + h * k3.i };
    ref_deriv(p, &t, &k4);
    s->th += h / 6 * (k1.th + 2 * k2.th + 2 * k3.th + k4.th);
    s->w += h / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
    s->i += h / 6 * (k1.i + 2 * k2.i + 2 * k3.i + k4.i);
}

/* The reference's latch time and speed: the step that crosses th_latch,
 * then the crossing of the cubic Hermite interpolant (O(h^4) like RK4). */
static void ref_latch(const model_params *p, ld h, double *t_latch, double *w_latch)
{
    ref_state s = { p->th0, 0, 0 }, s1;
    ld t = 0;
    for (long k = 0; k < 100000000L; k++) {
        s1 = s;
        ref_step(p, &s1, h);
        if (s1.th >= p->th_latch) {
            ld a = 0, b = 1;
            for (int it = 0; it < 200; it++) {
                ld u = (a + b) / 2, u2 = u * u, u3 = u2 * u;
                ld th = (2 * u3 - 3 * u2 + 1) * s.th + (u3 - 2 * u2 + u) * h * s.w
                        + (-2 * u3 + 3 * u2) * s1.th + (u3 - u2) * h * s1.w;
                if (th < p->th_latch) a = u; else b = u;
            }
            ld u = (a + b) / 2;
            *t_latch = (double)(t + u * h);
            *w_latch = (double)(s.w + u * (s1.w - s.w)); /* linear: the speed's check is looser */
            return;
        }
        s = s1;
        t += h;
    }
    fail_msg("the reference never latched");
}

static void put(design *d, settings_id id, double v)
{
    d->num[id] = v;
    d->given[id] = 1;
}

static model_result run(const model_params *p)
{
    model_result r;
    diag e = { "" };
    ds_status s = model_run(p, &r, 0.0, NULL, NULL, &e);
    if (s != DS_OK)
        fail_msg("model_run: %s", e.msg);
    return r;
}

/* Run P with each model and solver; compare with the reference and check
 * the ledger closes. */
static void against_reference(model_params p, ld h_full, ld h_reduced, double *e_air, double *e_grav,
                              double *e_rig, double *e_harness)
{
    static const model_kind kinds[2] = { MODEL_REDUCED, MODEL_FULL };
    static const model_solver solvers[2] = { SOLVER_DP45, SOLVER_RODAS4 };
    for (int k = 0; k < 2; k++) {
        p.requested = p.used = kinds[k];
        double t_ref = NAN, w_ref = NAN;
        ref_latch(&p, kinds[k] == MODEL_FULL ? h_full : h_reduced, &t_ref, &w_ref);
        for (int s = 0; s < 2; s++) {
            p.solver_requested = p.solver = solvers[s];
            model_result r = run(&p);
            assert_int_equal(r.outcome, OUTCOME_LATCHED);
            assert_rel(r.deploy_time, t_ref, 1e-7);
            assert_rel(r.latch_speed, w_ref, 1e-5);
            assert_abs(r.energy_imbalance, 0.0, 1e-8);
            if (e_air) *e_air = r.e_air;
            if (e_grav) *e_grav = r.e_gravity;
            if (e_rig) *e_rig = r.e_rig;
            if (e_harness) *e_harness = r.e_harness;
        }
    }
}

/* A large inductance keeps the full model's reference step affordable. */
#define SLOW_L 0.02

static void air_drag_alone_matches_the_reference_integration(void **state)
{
    (void)state;
    model_params p = paper_ledger(50, MODEL_REDUCED, SOLVER_DP45);
    p.L = SLOW_L;
    /* 0.6 m x 0.6 m plate in a lab: rho 1.2, C_d 1.28 */
    p.k_air = 1.2 * 1.28 * 0.6 * pow(0.6, 4) / 8.0;
    double e_air = 0;
    against_reference(p, 2e-5L, 1e-3L, &e_air, NULL, NULL, NULL);
    assert_true(e_air > 0);
    /* and it slows the panel: the same run without air latches sooner */
    model_params q = p;
    q.k_air = 0;
    model_result with = run(&p), without = run(&q);
    assert_true(with.deploy_time > without.deploy_time);
    assert_true(with.latch_speed < without.latch_speed);
}

static void air_drag_at_constant_speed_is_the_strip_integral(void **state)
{
    (void)state;
    /* the closed form of the key's formula: a 0.5 m x 0.8 m plate at 1 rad/s
     * in air feels int_0^L 1/2 rho C_d (w x)^2 b x dx = rho C_d b L^4 / 8 */
    design d;
    design_init(&d);
    put(&d, S_ENV_RHO, 1.2);
    put(&d, S_PANEL_WIDTH, 0.5);
    put(&d, S_PANEL_LENGTH, 0.8);
    ground_terms g;
    diag e;
    assert_int_equal(ground_terms_from_design(&d, &g, &e), DS_OK);
    /* midpoint sum of the strips, written out */
    ld sum = 0, L = 0.8L, dx = L / 100000;
    for (int k = 0; k < 100000; k++) {
        ld x = (k + 0.5L) * dx;
        sum += 0.5L * 1.2L * 1.28L * x * x * 0.5L * x * dx;
    }
    assert_rel(g.air, (double)sum, 1e-9);
}

/* K(m) by the arithmetic-geometric mean: K = pi / (2 AGM(1, sqrt(1 - m))). */
static ld ellip_k(ld m)
{
    ld a = 1, b = sqrtl(1 - m);
    for (int i = 0; i < 40; i++) {
        ld an = (a + b) / 2;
        b = sqrtl(a * b);
        a = an;
    }
    return (ld)PI / (2 * a);
}

typedef struct swing { double t_turn; double th_turn; int seen; } swing;

/* The first turning point of the swing: the sample where w reaches 0. */
static int on_sample(double t, double th, double w, double i, void *user)
{
    (void)i;
    swing *s = user;
    if (!s->seen && t > 0 && w <= 0) {
        s->t_turn = t;
        s->th_turn = th;
        s->seen = 1;
    }
    return 0;
}

static void gravity_alone_with_a_horizontal_axis_swings_as_a_pendulum(void **state)
{
    (void)state;
    /* no spring, no damper, no friction: J th'' = -G sin(th - d).  From rest
     * at d - a it swings to d + a in half a period, T/2 = 2 sqrt(J/G) K(sin^2(a/2)). */
    static const model_kind kinds[2] = { MODEL_REDUCED, MODEL_FULL };
    static const model_solver solvers[2] = { SOLVER_DP45, SOLVER_RODAS4 };
    for (int k = 0; k < 2; k++)
        for (int s = 0; s < 2; s++) {
            model_params p = paper_ledger(50, kinds[k], solvers[s]);
            p.k_s = 0;
            p.th_pre = 0;
            p.k_e = p.k_t = 0;
            p.F_out = p.F_r = 0;
            p.L = SLOW_L;
            p.G = 0.6 * 9.81 * 0.3;          /* m g r, horizontal axis */
            p.th_down = 30 * DEG;
            double a = 70 * DEG;
            p.th0 = p.th_down - a;
            p.th_latch = p.th_down + a + 0.1; /* out of reach */
            p.max_time = 2.0;
            swing sw = { 0, 0, 0 };
            model_result r;
            diag e = { "" };
            assert_int_equal(model_run(&p, &r, 0.0, on_sample, &sw, &e), DS_OK);
            ld J = p.J_out + p.n * p.n * p.J_r;     /* the rotor turns with it */
            ld half = 2 * sqrtl(J / p.G) * ellip_k(sinl(a / 2) * sinl(a / 2));
            assert_true(sw.seen);
            assert_rel(sw.t_turn, (double)half, 1e-7);
            assert_rel(sw.th_turn, p.th_down + a, 1e-7);
            assert_rel(r.max_angle, p.th_down + a, 1e-7);
            assert_true(r.reversals >= 1);
            /* gravity's potential takes back what the swing gives: the
             * ledger is kinetic + gravity and closes on its own (no spring) */
            assert_abs(r.e_kinetic + r.e_gravity, 0.0, 1e-9 * p.G);
        }
}

static void gravity_with_spring_and_damper_matches_the_reference_integration(void **state)
{
    (void)state;
    model_params p = paper_ledger(50, MODEL_REDUCED, SOLVER_DP45);
    p.L = SLOW_L;
    p.G = 0.05;                 /* a third of the spring's rate: no second well */
    p.th_down = 20 * DEG;
    double e_grav = 0;
    against_reference(p, 2e-5L, 1e-3L, NULL, &e_grav, NULL, NULL);
    /* from 0 to 90 deg about a low point at 20 deg: it rises in the end */
    assert_rel(e_grav, p.G * (cos(0 - p.th_down) - cos(90 * DEG - p.th_down)), 1e-12);
}

static void trolley_inertia_and_friction_match_the_reference_integration(void **state)
{
    (void)state;
    /* the keys give J_out + m r^2 and T_out + F r ... */
    design d;
    design_init(&d);
    put(&d, S_OFFL_MASS, 0.8);
    put(&d, S_OFFL_R, 0.45);
    put(&d, S_OFFL_F, 0.02);
    ground_terms g;
    diag e;
    assert_int_equal(ground_terms_from_design(&d, &g, &e), DS_OK);
    assert_rel(g.rig_inertia, 0.8 * 0.45 * 0.45, 1e-15);
    assert_rel(g.rig_friction, 0.02 * 0.45, 1e-15);
    /* ... and the panel with them moves as the reference says */
    model_params p = paper_ledger(50, MODEL_REDUCED, SOLVER_DP45);
    p.L = SLOW_L;
    p.J_out += g.rig_inertia;
    p.T_out += g.rig_friction;
    p.T_rig = g.rig_friction;
    double e_rig = 0;
    against_reference(p, 2e-5L, 1e-3L, NULL, NULL, &e_rig, NULL);
    assert_rel(e_rig, g.rig_friction * 90 * DEG, 1e-9); /* F r times the path */
}

static void every_ground_term_together_closes_the_ledger(void **state)
{
    (void)state;
    model_params p = paper_ledger(30, MODEL_REDUCED, SOLVER_DP45);
    p.L = SLOW_L;
    p.k_air = 1.2 * 1.28 * 0.6 * pow(0.6, 4) / 8.0;
    p.G = 0.03;
    p.th_down = -10 * DEG;
    p.k_h = 0.01;
    p.th_h = 30 * DEG;
    p.J_out += 0.05;
    p.T_rig = 0.004;
    p.T_out += 0.004 + 0.002;  /* rig + bearings */
    double ea = 0, eg = 0, er = 0, eh = 0;
    against_reference(p, 2e-5L, 1e-3L, &ea, &eg, &er, &eh);
    assert_true(ea > 0 && eg != 0 && er > 0 && eh != 0);
    double h0 = -30 * DEG, h1 = 60 * DEG;
    assert_rel(eh, 0.5 * 0.01 * (h1 * h1 - h0 * h0), 1e-12);
}

static void with_gravity_a_damped_panel_rests_where_the_torques_balance(void **state)
{
    (void)state;
    /* heavily damped (R_ext 0), a latch out of reach, hinge friction: the
     * run ends in the rest band about the angle where spring, gravity and
     * friction balance */
    static const model_kind kinds[2] = { MODEL_REDUCED, MODEL_FULL };
    for (int k = 0; k < 2; k++) {
        model_params p = paper_ledger(0, kinds[k], kinds[k] == MODEL_FULL ? SOLVER_RODAS4 : SOLVER_DP45);
        p.G = 0.08;
        p.th_down = 60 * DEG;
        p.T_out = 0.01;
        p.th_latch = 179 * DEG;
        p.max_time = 2000;
        model_result r = run(&p);
        assert_true(r.outcome == OUTCOME_RESTS);
        double th = r.rest_angle;
        double bal = p.k_s * (p.th_pre - th) - p.G * sin(th - p.th_down) - p.T_out;
        assert_abs(bal, 0.0, 1e-12);
        assert_abs(r.final_angle - th, 0.0, MODEL_REST_BAND);
        assert_abs(r.energy_imbalance, 0.0, 1e-8);
    }
    /* gravity 40 times the spring rate (a horizontal axis, no offloading):
     * many equilibria; it swings about the low point at 45 deg, damped, and
     * rests where spring and gravity balance next to it */
    for (int k = 0; k < 2; k++) {
        model_params p = paper_ledger(0, kinds[k], kinds[k] == MODEL_FULL ? SOLVER_RODAS4 : SOLVER_DP45);
        p.G = 2 * 9.81 * 0.3;
        p.th_down = 45 * DEG;
        p.th_latch = 179 * DEG;
        p.max_time = 600;
        model_result r = run(&p);
        assert_true(r.outcome == OUTCOME_RESTS || r.outcome == OUTCOME_TURNED_BACK_RESTS);
        double th = r.rest_angle;
        assert_true(fabs(th - 45 * DEG) < 5 * DEG);
        assert_abs(p.k_s * (p.th_pre - th) - p.G * sin(th - p.th_down), 0.0, 1e-12);
        assert_abs(r.final_angle - th, 0.0, MODEL_REST_BAND);
        assert_abs(r.energy_imbalance, 0.0, 1e-8);
    }
}

static void rodas4s_jacobian_has_every_ground_torque(void **state)
{
    (void)state;
    /* against central differences of the right-hand side, in both models,
     * both directions, a lossy gear with motor friction (its loss
     * quadrature's row) and every ground torque */
    static const model_kind kinds[2] = { MODEL_REDUCED, MODEL_FULL };
    for (int k = 0; k < 2; k++)
        for (int dir = -1; dir <= 1; dir += 2) {
            model_params p = paper_ledger(30, kinds[k], SOLVER_RODAS4);
            p.eta_f = 0.7;
            p.eta_b = 0.6;
            p.T_r = 1e-4;
            p.k_air = 0.01;
            p.G = 0.2;
            p.th_down = 25 * DEG;
            p.k_h = 0.03;
            p.th_h = 40 * DEG;
            double y[3] = { 70 * DEG, dir * 0.9, -dir * 0.05 };
            double err = model_jacobian_check(&p, y, dir);
            if (!(err < 1e-6))
                fail_msg("%s model, dir %d: Jacobian off by %.3g", model_kind_name(kinds[k]), dir, err);
        }
}

static void the_bearings_carry_the_weight_and_the_gravity_moment(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    put(&d, S_PANEL_MASS, 1.5);
    put(&d, S_PANEL_CG, 0.35);
    put(&d, S_ENV_G, 9.81);
    put(&d, S_PANEL_BEARING_MU, 0.2);
    put(&d, S_PANEL_PIN_R, 0.004);
    put(&d, S_PANEL_SPAN, 0.1);
    ground_terms g;
    diag e;
    /* vertical axis: thrust m g, couple 2 m g r / span, no gravity torque */
    assert_int_equal(ground_terms_from_design(&d, &g, &e), DS_OK);
    double W = 1.5 * 9.81;
    assert_rel(g.bearing, 0.2 * 0.004 * (W + 2 * W * 0.35 / 0.1), 1e-14);
    assert_true(g.gravity == 0.0);
    /* horizontal axis: radial weight only; gravity's torque m g r */
    put(&d, S_ENV_TILT, 90 * DEG);
    assert_int_equal(ground_terms_from_design(&d, &g, &e), DS_OK);
    assert_rel(g.bearing, 0.2 * 0.004 * W, 1e-14);
    assert_rel(g.gravity, W * 0.35, 1e-14);
    /* a moment over no span: refused, naming the key */
    d.num[S_ENV_TILT] = 0; d.num[S_PANEL_SPAN] = 0;
    assert_int_equal(ground_terms_from_design(&d, &g, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "panel.hinge_span"));
}

static void the_harness_stiffens_linearly_in_the_cold(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    put(&d, S_PANEL_HARNESS, 0.01);
    put(&d, S_PANEL_HARNESS_K, 0.02);
    put(&d, S_PANEL_HARNESS_COLD, 3);
    put(&d, S_PANEL_HARNESS_TCOLD, 233.15);
    ground_terms g;
    diag e;
    struct { double T, f; } pts[] = { { 293.15, 1 }, { 320, 1 }, { 233.15, 3 }, { 263.15, 2 }, { 203.15, 4 } };
    for (size_t k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        put(&d, S_ENV_T, pts[k].T);
        assert_int_equal(ground_terms_from_design(&d, &g, &e), DS_OK);
        assert_rel(g.harness_factor, pts[k].f, 1e-12);
        assert_rel(g.harness, 0.01 * pts[k].f, 1e-12);
        assert_rel(g.harness_k, 0.02 * pts[k].f, 1e-12);
    }
}

static void the_margins_count_the_cold_and_elastic_harness_as_ha(void **state)
{
    (void)state;
    design d;
    design_init(&d);
    put(&d, S_SPRING_K, 0.15);
    put(&d, S_SPRING_PRE, 180 * DEG);
    put(&d, S_GEAR_N, 100);
    put(&d, S_PANEL_TF, 0.01);
    put(&d, S_PANEL_HARNESS, 0.005);
    put(&d, S_PANEL_HARNESS_K, 0.02);
    put(&d, S_PANEL_HARNESS_TH, 45 * DEG);
    put(&d, S_PANEL_HARNESS_COLD, 2);
    put(&d, S_ENV_T, 263.15);  /* halfway to the cold point: factor 1.5 */
    /* and a ground test's gravity, air and rig, which the in-orbit margins
     * leave out (ECSS 4.7.5.3.1b) */
    put(&d, S_ENV_G, 9.81);
    put(&d, S_PANEL_MASS, 2);
    put(&d, S_PANEL_CG, 0.3);
    put(&d, S_OFFL_F, 1);
    put(&d, S_OFFL_R, 0.5);
    margin_report m;
    margin_from_design(&d, &m);
    /* brute force over the travel: HA = 1.5 (T_h + k_h max(0, th - 45 deg)),
     * ECSS 2 (3 FR + 3 HA) against 0.8 x spring, NASA 3 (FR + HA) */
    double ecss = HUGE_VAL, nasa = HUGE_VAL;
    for (int k = 0; k <= 90000; k++) {
        double th = 90 * DEG * k / 90000, spring = 0.15 * (180 * DEG - th);
        double ha = 1.5 * (0.005 + 0.02 * fmax(0.0, th - 45 * DEG));
        ecss = fmin(ecss, 0.8 * spring / (2 * (3 * 0.01 + 3 * ha)) - 1);
        nasa = fmin(nasa, spring / (3 * (0.01 + ha)) - 1);
    }
    assert_rel(m.ecss.min, ecss, 1e-12);
    assert_rel(m.nasa.min, nasa, 1e-12);
}

/* ---- the defaults: the plain path, and the ground path agrees -----------
 * With every ground term 0 (the defaults, in orbit) the ground code is not
 * entered (ground_on): every result is the plain model's by construction,
 * and the assertion below that each shipped design runs with the ground
 * terms 0 keeps that so.  The ground path itself, forced on those designs
 * (model_params.ground_path), must give the plain path's answers: the same
 * outcome and event counts, and every quantity within rounding (its rest
 * angle comes from a root search and its rest energy from the ground
 * potential, where the plain path has closed forms, so not bit for bit).
 * The designs: the shipped ones (each case of cases-example.cfg) and one
 * with friction everywhere that comes to rest, at three R_ext,
 * full/rodas4, reduced/rodas4 and reduced/dp45: 54 runs each way. */
static const char *const path_files[] = { "configs/default.cfg", "configs/paper-table1.cfg",
                                          "configs/cases-example.cfg", "configs/default.cfg" };

/* friction everywhere and a latch it cannot reach: it comes to rest */
static void tweak(design *d)
{
    put(d, S_PANEL_TF, 0.02);
    put(d, S_PANEL_HARNESS, 0.005);
    put(d, S_MOTOR_TF, 0.2e-3);
    put(d, S_GEAR_ETA, 0.6);
    put(d, S_GEAR_ETA_B, 0.5);
    put(d, S_DEPLOY_LATCH, 175 * DEG);
}

static void quantities(const model_result *r, const margin_report *m, double v[22])
{
    double q[22] = { r->deploy_time, r->latch_speed, r->peak_speed, r->peak_current, r->final_time,
                     r->final_angle, r->final_speed, r->final_current, r->max_angle, r->latch_ke,
                     r->e_spring, r->e_kinetic, r->e_winding, r->e_external, r->e_viscous, r->e_coulomb,
                     r->e_gear, m->ecss.min, m->nasa.min, r->rest_angle, r->rest_time,
                     r->energy_imbalance };
    memcpy(v, q, sizeof q);
}

static void the_ground_path_with_zero_terms_gives_the_plain_paths_answers(void **state)
{
    (void)state;
    static design d0, d;
    diag e;
    int checked = 0, rests = 0;
    double worst = 0.0;
    for (int f = 0; f < 4; f++) {
        design_init(&d0);
        assert_int_equal(design_load(&d0, path_files[f], &e), DS_OK);
        if (f == 3)
            tweak(&d0);
        for (int ci = -1; ci < (int)d0.ncases; ci++)
            for (int ri = 0; ri < 3; ri++)
                for (int mode = 0; mode < 3; mode++) {
                    const double r_ext = ri == 0 ? 0.0 : ri == 1 ? 10.0 : 50.0;
                    d = d0;
                    if (ci >= 0)
                        assert_int_equal(design_apply_case(&d, &d0.cases[ci], &e), DS_OK);
                    model_params p, g;
                    model_result a, b;
                    assert_int_equal(model_params_from_design(&d, r_ext, mode == 0 ? MODEL_FULL : MODEL_REDUCED,
                                                              &p, &e), DS_OK);
                    /* the defaults: no ground term, so the plain path runs */
                    assert_true(p.G == 0 && p.k_air == 0 && p.k_h == 0 && p.T_rig == 0 && !p.ground_path);
                    p.solver_requested = mode == 2 ? SOLVER_DP45 : SOLVER_RODAS4;
                    model_params_pick_solver(&p);
                    g = p;
                    g.ground_path = 1;
                    ds_status sa = model_run(&p, &a, 0.0, NULL, NULL, &e);
                    ds_status sb = model_run(&g, &b, 0.0, NULL, NULL, &e);
                    assert_int_equal(sa, sb);
                    assert_int_equal(a.outcome, b.outcome);
                    assert_int_equal(a.mode_switches, b.mode_switches);
                    assert_int_equal(a.reversals, b.reversals);
                    margin_report m;
                    margin_from_design(&d, &m);
                    double va[22], vb[22];
                    quantities(&a, &m, va);
                    quantities(&b, &m, vb);
                    for (int k = 0; k < 22; k++) {
                        if (isnan(va[k]) || isnan(vb[k]) || isinf(va[k]) || isinf(vb[k])) {
                            if (!(isnan(va[k]) && isnan(vb[k])) && va[k] != vb[k])
                                fail_msg("%s case %d R_ext %g mode %d: value %d is %a, plain %a", path_files[f],
                                         ci, r_ext, mode, k, vb[k], va[k]);
                            continue;
                        }
                        /* the energy imbalance is itself a rounding-level sum: against the energies */
                        double scale = k == 21 ? fabs(a.e_spring) : fmax(fabs(va[k]), 1e-300);
                        double rel = fabs(vb[k] - va[k]) / scale;
                        worst = fmax(worst, rel);
                        if (!(rel <= 1e-9))
                            fail_msg("%s case %d R_ext %g mode %d: value %d is %.17g, plain %.17g (%.2g relative)",
                                     path_files[f], ci, r_ext, mode, k, vb[k], va[k], rel);
                    }
                    assert_true(b.e_air == 0 && b.e_gravity == 0 && b.e_rig == 0 && b.e_harness == 0);
                    rests += a.outcome == OUTCOME_RESTS || a.outcome == OUTCOME_TURNED_BACK_RESTS;
                    checked++;
                }
    }
    assert_int_equal(checked, 54);
    assert_true(rests >= 9); /* the tweaked design comes to rest: the rest's code is compared too */
    print_message("ground path vs plain: 54 runs each, the largest relative difference %.3g\n", worst);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(air_drag_alone_matches_the_reference_integration),
        cmocka_unit_test(air_drag_at_constant_speed_is_the_strip_integral),
        cmocka_unit_test(gravity_alone_with_a_horizontal_axis_swings_as_a_pendulum),
        cmocka_unit_test(gravity_with_spring_and_damper_matches_the_reference_integration),
        cmocka_unit_test(trolley_inertia_and_friction_match_the_reference_integration),
        cmocka_unit_test(every_ground_term_together_closes_the_ledger),
        cmocka_unit_test(with_gravity_a_damped_panel_rests_where_the_torques_balance),
        cmocka_unit_test(rodas4s_jacobian_has_every_ground_torque),
        cmocka_unit_test(the_bearings_carry_the_weight_and_the_gravity_moment),
        cmocka_unit_test(the_harness_stiffens_linearly_in_the_cold),
        cmocka_unit_test(the_margins_count_the_cold_and_elastic_harness_as_ha),
        cmocka_unit_test(the_ground_path_with_zero_terms_gives_the_plain_paths_answers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
