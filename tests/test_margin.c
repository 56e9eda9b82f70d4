/* SPDX-License-Identifier: MIT */
/* test_margin: motorisation margins against the closed forms the standards'
 * equations give for constant resistive torques (ECSS-E-ST-33-01C 4.7.5.3
 * with Table 4-2, NASA-STD-5017B eq. 4-1 with Table 1), written out here. */
#include "testutil.h"

#include <string.h>

#include "margin.h"
#include "model.h"
#include "study.h"
#include "design_read.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The paper's mechanism: k_s 0.15 N m/rad, preload 180 deg, latch 90 deg,
 * n = 159, eta 0.6; EXTRA overrides keys (friction, harness, factors). */
static void load(design *d, const char *extra)
{
    char text[2048];
    diag e = { "" };
    snprintf(text, sizeof text,
             "motor = { terminal_resistance = 4.09; back_emf_constant = 0.016; torque_constant = 0.016; };\n"
             "gearbox = { ratio = 159; efficiency = 0.6; };\n"
             "panel = { inertia = 0.18; hinge_friction = 0.001; };\n"
             "spring = { stiffness = 0.15; preload_angle = \"180 deg\"; };\n"
             "deployment = { start_angle = \"0 deg\"; latch_angle = \"90 deg\"; };\n");
    design_init(d);
    if (design_load_string(d, text, "margin.cfg", &e) != DS_OK)
        fail_msg("%s", e.msg);
    /* EXTRA: "key=value" assignments as --set takes them, separated by '|' */
    char buf[1024], *save = NULL;
    snprintf(buf, sizeof buf, "%s", extra);
    for (char *a = strtok_r(buf, "|", &save); a; a = strtok_r(NULL, "|", &save))
        if (design_set_assignment(d, a, &e) != DS_OK)
            fail_msg("%s", e.msg);
    if (design_validate(d, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

static void nasa_margin_with_hinge_friction_is_the_closed_form(void **state)
{
    (void)state;
    design d;
    margin_report m;
    double tf = 0.012;
    load(&d, "panel.hinge_friction_torque=0.012");
    margin_from_design(&d, &m);
    /* k_s (th_pre - th_latch) / (3 T_f) - 1, at the latch */
    assert_rel(m.nasa.min, 0.15 * (PI / 2) / (3.0 * tf) - 1.0, 1e-14);
    assert_rel(m.nasa.angle, PI / 2, 1e-14);
    /* ECSS: 0.8 k_s (th_pre - th_latch) / (2 x 3 T_f) - 1 */
    assert_rel(m.ecss.min, 0.8 * 0.15 * (PI / 2) / (2.0 * 3.0 * tf) - 1.0, 1e-14);
    assert_rel(m.ecss.angle, PI / 2, 1e-14);
    assert_int_equal(m.factors, MARGIN_THEORETICAL);
}

static void measured_factors_are_table_values(void **state)
{
    (void)state;
    design d;
    margin_report m;
    double tf = 0.012;
    load(&d, "panel.hinge_friction_torque=0.012|margins.factors=measured");
    margin_from_design(&d, &m);
    assert_int_equal(m.factors, MARGIN_MEASURED);
    assert_rel(m.nasa.min, 0.15 * (PI / 2) / (2.5 * tf) - 1.0, 1e-14);        /* FSv 2.50 */
    assert_rel(m.ecss.min, 0.8 * 0.15 * (PI / 2) / (2.0 * 1.5 * tf) - 1.0, 1e-14); /* FR 1.5 */
}

static void motor_friction_is_referred_through_the_gear_and_harness_adds(void **state)
{
    (void)state;
    design d;
    margin_report m;
    /* gear 1 mN m, motor 0.02 mN m (x 159 / 0.6 at the output), harness 5 mN m */
    load(&d, "gearbox.friction_torque=0.001|motor.friction_torque=2e-5|panel.harness_torque=0.005");
    margin_from_design(&d, &m);
    double r = 0.001 + 159.0 * 2e-5 / 0.6 + 0.005;
    assert_rel(m.nasa.min, 0.15 * (PI / 2) / (3.0 * r) - 1.0, 1e-13);
    assert_rel(m.ecss.min, 0.8 * 0.15 * (PI / 2) / (6.0 * r) - 1.0, 1e-13);
}

static void minimum_moves_to_the_start_when_the_spring_is_past_its_preload(void **state)
{
    (void)state;
    design d;
    margin_report m;
    /* preload 80 deg, latch 90 deg: the spring pushes back at the latch and
     * the margin is smallest (negative) there */
    load(&d, "spring.preload_angle=80 deg|panel.hinge_friction_torque=0.01");
    margin_from_design(&d, &m);
    assert_rel(m.nasa.min, 0.15 * (-10 * DEG) / 0.03 - 1.0, 1e-13);
    assert_rel(m.nasa.angle, PI / 2, 1e-14);
    /* a negative stiffness cannot be set, so check the other end with the
     * margin curve: it is affine, highest at the start */
    double e0, n0, e1, n1, eh, nh;
    margin_inputs in;
    margin_inputs_from_design(&d, &in);
    margin_at(&in, 0.0, &e0, &n0);
    margin_at(&in, PI / 2, &e1, &n1);
    margin_at(&in, PI / 4, &eh, &nh);
    assert_rel(n0, 0.15 * (80 * DEG) / 0.03 - 1.0, 1e-13);
    assert_rel(nh, 0.5 * (n0 + n1), 1e-12);
    assert_rel(eh, 0.5 * (e0 + e1), 1e-12);
}

static void nothing_resisting_gives_an_infinite_margin(void **state)
{
    (void)state;
    design d;
    margin_report m;
    diag_warnings w = { 0 };
    load(&d, "");
    margin_from_design(&d, &m);
    assert_true(isinf(m.nasa.min) && m.nasa.min > 0);
    assert_true(isinf(m.ecss.min) && m.ecss.min > 0);
    margin_warnings(&m, 0.0, &w);
    assert_int_equal(w.n, 0);
}

static void a_negative_margin_is_warned_with_the_standard(void **state)
{
    (void)state;
    design d;
    margin_report m;
    diag_warnings w = { 0 };
    /* spring 0.2356 N m at the latch: ECSS fails (0.8 x 0.2356 < 2 x 3 x 0.04)
     * while NASA passes (0.2356 > 3 x 0.04) */
    load(&d, "panel.hinge_friction_torque=0.04");
    margin_from_design(&d, &m);
    assert_true(m.ecss.min < 0);
    assert_true(m.nasa.min > 0);
    margin_warnings(&m, 0.0, &w);
    assert_int_equal(w.n, 1);
    assert_non_null(strstr(w.msg[0], "ECSS-E-ST-33-01C"));
    assert_non_null(strstr(w.msg[0], "theoretical"));
}

static void harness_torque_resists_in_the_dynamics(void **state)
{
    (void)state;
    design d;
    model_params p;
    model_result r;
    diag e = { "" };
    load(&d, "panel.harness_torque=0.02");
    assert_int_equal(model_params_from_design(&d, 50.0, MODEL_AUTO, &p, &e), DS_OK);
    assert_rel(p.T_out, 0.02, 1e-15);
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    assert_true(r.deployed);
    /* the Coulomb work is the harness torque times the travel */
    assert_rel(r.e_coulomb, 0.02 * PI / 2, 1e-12);
}

static void motorisation_margin_is_judged_as_a_requirement(void **state)
{
    (void)state;
    design d;
    model_result r;
    margin_report m;
    run_reqs q;
    /* NASA 0.2356 / 0.09 - 1 = 1.618, ECSS 0.8 x 0.2356 / 0.18 - 1 = 0.0472:
     * the smaller is judged */
    load(&d, "panel.hinge_friction_torque=0.03|requirements.motorisation_margin_min=0.5");
    memset(&r, 0, sizeof r);
    margin_from_design(&d, &m);
    run_requirements_eval(&d, &r, &m, &q);
    assert_int_equal(q.n, 1);
    assert_string_equal(q.r[0].name, "motorisation_margin_min");
    assert_rel(q.r[0].value, 0.8 * 0.15 * (PI / 2) / 0.18 - 1.0, 1e-13);
    assert_false(q.r[0].pass);
    /* passes below the margin; without the margins it fails (no value) */
    load(&d, "panel.hinge_friction_torque=0.03|requirements.motorisation_margin_min=0.04");
    memset(&r, 0, sizeof r);
    margin_from_design(&d, &m);
    run_requirements_eval(&d, &r, &m, &q);
    assert_true(q.r[0].pass);
    run_requirements_eval(&d, &r, NULL, &q);
    assert_false(q.r[0].pass);
    assert_true(isnan(q.r[0].value));
    /* nothing resists: +inf passes */
    load(&d, "requirements.motorisation_margin_min=0");
    margin_from_design(&d, &m);
    run_requirements_eval(&d, &r, &m, &q);
    assert_true(isinf(q.r[0].value));
    assert_true(q.r[0].pass);
}

static void an_unset_margin_requirement_warns_below_zero(void **state)
{
    (void)state;
    design d;
    diag_warnings w = { 0 };
    load(&d, "panel.hinge_friction_torque=0.2");
    margin_design_warnings(&d, &w);
    assert_int_equal(w.n, 2);
    w.n = 0;
    load(&d, "panel.hinge_friction_torque=0.2|requirements.motorisation_margin_min=-1");
    margin_design_warnings(&d, &w);
    assert_int_equal(w.n, 0); /* a given requirement is judged as one, not warned twice */
}

/* The scan margin_compute's minimum is defined by: margin_curve's 361
 * points and the harness's kink inside the travel, the first least value
 * of each margin kept (+inf kept by none). */
static void grid_scan(const margin_inputs *in, margin_report *out)
{
    enum { N = 361 };
    double th[N + 1], me[N + 1], mn[N + 1];
    size_t n = N;
    memset(out, 0, sizeof *out);
    out->ecss.min = out->nasa.min = HUGE_VAL;
    out->ecss.angle = out->nasa.angle = in->th0;
    margin_curve(in, N, th, me, mn);
    double lo = fmin(in->th0, in->th_latch), hi = fmax(in->th0, in->th_latch);
    if (in->harness_k > 0 && in->harness_th > lo && in->harness_th < hi) {
        th[n] = in->harness_th;
        margin_at(in, th[n], &me[n], &mn[n]);
        n++;
    }
    for (size_t k = 0; k < n; k++) {
        if (me[k] < out->ecss.min) {
            out->ecss.min = me[k];
            out->ecss.angle = th[k];
        }
        if (mn[k] < out->nasa.min) {
            out->nasa.min = mn[k];
            out->nasa.angle = th[k];
        }
    }
}

/* margin_compute takes the minimum without the scan where the resistive
 * torque is constant over the travel: the same minimum and angle, to the
 * bit, as the scan, over spring slopes (0 too), travels either way (and
 * none), preloads inside and outside the travel, no resistance, and a
 * harness whose elastic part starts inside, at or beyond the travel. */
static void the_minimum_is_the_scans_to_the_bit(void **state)
{
    (void)state;
    const double ks[] = { 0.15, 0.0, 1e-300, 3.0 };
    const double pre[] = { PI, 90 * DEG, 45 * DEG, 0.0, -10 * DEG, 90 * DEG + 1e-15 };
    const double ends[][2] = { { 0.0, 90 * DEG }, { 90 * DEG, 0.0 }, { 10 * DEG, 10 * DEG },
                               { -0.0, 1e-9 }, { 0.3, 0.3 + 1e-13 } };
    const double fr[] = { 0.0, 0.012, 1e-30 };
    const double hk[][2] = { { 0.0, 0.0 }, { 0.05, 45 * DEG }, { 0.05, 90 * DEG }, { 0.05, 200 * DEG },
                             { 0.05, -1.0 } };
    size_t cases = 0;
    for (size_t a = 0; a < sizeof ks / sizeof ks[0]; a++)
        for (size_t b = 0; b < sizeof pre / sizeof pre[0]; b++)
            for (size_t c = 0; c < sizeof ends / sizeof ends[0]; c++)
                for (size_t f = 0; f < sizeof fr / sizeof fr[0]; f++)
                    for (size_t h = 0; h < sizeof hk / sizeof hk[0]; h++)
                        for (int m = 0; m < 2; m++) {
                            margin_inputs in = { ks[a], pre[b], ends[c][0], ends[c][1], fr[f],
                                                 h ? 0.002 : 0.0, hk[h][0], hk[h][1],
                                                 m ? MARGIN_MEASURED : MARGIN_THEORETICAL };
                            margin_report got, want;
                            margin_compute(&in, &got);
                            grid_scan(&in, &want);
                            if (memcmp(&got.ecss, &want.ecss, sizeof got.ecss) != 0
                                || memcmp(&got.nasa, &want.nasa, sizeof got.nasa) != 0)
                                fail_msg("k_s %g, th_pre %.17g, travel %.17g..%.17g, friction %g, harness %g "
                                         "from %g: ECSS %.17g at %.17g (scan %.17g at %.17g), NASA %.17g at "
                                         "%.17g (scan %.17g at %.17g)",
                                         in.k_s, in.th_pre, in.th0, in.th_latch, in.friction, in.harness_k,
                                         in.harness_th, got.ecss.min, got.ecss.angle, want.ecss.min,
                                         want.ecss.angle, got.nasa.min, got.nasa.angle, want.nasa.min,
                                         want.nasa.angle);
                            cases++;
                        }
    assert_true(cases > 1000);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(nasa_margin_with_hinge_friction_is_the_closed_form),
        cmocka_unit_test(measured_factors_are_table_values),
        cmocka_unit_test(motor_friction_is_referred_through_the_gear_and_harness_adds),
        cmocka_unit_test(minimum_moves_to_the_start_when_the_spring_is_past_its_preload),
        cmocka_unit_test(nothing_resisting_gives_an_infinite_margin),
        cmocka_unit_test(a_negative_margin_is_warned_with_the_standard),
        cmocka_unit_test(harness_torque_resists_in_the_dynamics),
        cmocka_unit_test(motorisation_margin_is_judged_as_a_requirement),
        cmocka_unit_test(an_unset_margin_requirement_warns_below_zero),
        cmocka_unit_test(the_minimum_is_the_scans_to_the_bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
