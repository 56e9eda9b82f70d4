/* SPDX-License-Identifier: MIT */
/* test_calibrate: fitting keys to synthetic measurements that the model
 * itself produced (at tighter tolerances than the fit's) recovers the true
 * values; noise within its own uncertainty; trade-offs and data the model
 * cannot reach are reported. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calib_read.h"
#include "calibrate.h"
#include "model.h"
#include "design_read.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)

/* The default design's values (the paper's hardware, datasheet k_e). */
static void load(design *d)
{
    diag e = { "" };
    design_init(d);
    if (design_load_string(d,
            "motor = { terminal_resistance = 4.09; back_emf_constant = \"1.68 mV/rpm\";\n"
            "  torque_constant = \"16 mNm/A\"; inductance = \"180 uH\"; rotor_inertia = \"3.8 gcm^2\";\n"
            "  viscous_friction = 3.77e-7; };\n"
            "gearbox = { ratio = 159; efficiency = 0.6; };\n"
            "panel = { inertia = 0.18; hinge_friction = 0.001; };\n"
            "spring = { stiffness = 0.15; preload_angle = \"180 deg\"; };\n"
            "deployment = { start_angle = \"0 deg\"; latch_angle = \"90 deg\"; };\n"
            "circuit = { external_resistance = 50; };\n", "cal.cfg", &e) != DS_OK
        || design_validate(d, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

static void set(design *d, settings_id id, double v)
{
    d->num[id] = v;
    d->given[id] = 1;
}

/* A truth run at rtol 1e-12; samples of theta every DT into TH (at most N). */
typedef struct samples { double *t, *th; size_t n, cap; } samples;

static int keep(double t, double th, double w, double i, void *user)
{
    (void)w;
    (void)i;
    samples *s = user;
    if (s->n < s->cap) {
        s->t[s->n] = t;
        s->th[s->n] = th;
        s->n++;
    }
    return 0;
}

static model_result truth(const design *d, double r_ext, double dt, samples *s)
{
    model_params p;
    model_result r;
    diag e = { "" };
    assert_int_equal(model_params_from_design(d, r_ext, MODEL_REDUCED, &p, &e), DS_OK);
    p.rtol = 1e-12;
    p.atol = 1e-14;
    assert_int_equal(model_run(&p, &r, dt, s ? keep : NULL, s, &e), DS_OK);
    assert_true(r.deployed);
    return r;
}

static calib_point time_point(double r_ext, double value)
{
    calib_point pt;
    memset(&pt, 0, sizeof pt);
    pt.q = CALIB_DEPLOY_TIME;
    pt.r_ext = r_ext;
    pt.value = value;
    snprintf(pt.where, sizeof pt.where, "test");
    return pt;
}

static void fit_ok(const design *d, settings_id *keys, size_t nk, calib_point *pts, size_t n,
                   calib_result *res, design *out)
{
    calib_problem pb = { { 0 }, nk, pts, n, NULL, NULL };
    diag e = { "" };
    memcpy(pb.keys, keys, nk * sizeof *keys);
    if (calib_fit(d, &pb, res, out, &e) != DS_OK)
        fail_msg("%s", e.msg);
}

static void one_key_fitted_to_one_deploy_time_is_recovered(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_ETA_B, 0.12);
    calib_point pt = time_point(50, truth(&tr, 50, 0, NULL).deploy_time);
    settings_id k = S_GEAR_ETA_B;
    fit_ok(&d, &k, 1, &pt, 1, &res, &fitted);   /* starts from eta_b = 0.6 */
    assert_rel(res.value[0], 0.12, 1e-6);
    assert_rel(design_get(&fitted, S_GEAR_ETA_B), 0.12, 1e-6);
    assert_true(res.identifiable);
    assert_true(isnan(res.sigma[0])); /* m = p: no residual variance */
    calib_result_free(&res);
}

static void a_key_that_starts_at_zero_is_found_from_a_scan(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_F, 0.35);   /* gearbox.viscous_friction, default 0 */
    calib_point pt = time_point(50, truth(&tr, 50, 0, NULL).deploy_time);
    settings_id k = S_GEAR_F;
    fit_ok(&d, &k, 1, &pt, 1, &res, &fitted);
    assert_rel(res.value[0], 0.35, 1e-6);
    calib_result_free(&res);
}

static void two_keys_fitted_to_three_deploy_times_are_recovered(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_ETA_B, 0.2);
    set(&tr, S_PANEL_TF, 0.03);
    double r[3] = { 0, 20, 50 };
    calib_point pts[4];
    for (int k = 0; k < 3; k++)
        pts[k] = time_point(r[k], truth(&tr, r[k], 0, NULL).deploy_time);
    /* and one latch speed */
    pts[3] = pts[2];
    pts[3].q = CALIB_LATCH_SPEED;
    pts[3].value = truth(&tr, 50, 0, NULL).latch_speed;
    settings_id k[2] = { S_GEAR_ETA_B, S_PANEL_TF };
    fit_ok(&d, k, 2, pts, 4, &res, &fitted);
    assert_rel(res.value[0], 0.2, 1e-6);
    assert_rel(res.value[1], 0.03, 1e-6);
    assert_true(res.identifiable);
    for (int j = 0; j < 4; j++)
        assert_true(fabs(res.residual[j]) <= 1e-7 * fabs(pts[j].value));
    calib_result_free(&res);
}

/* Trajectory samples of the truth every DT at R_EXT, with NOISE (rad) from
 * a seeded generator (xorshift64*, Box-Muller). */
static uint64_t rng = 88172645463325252ull;

/* A seed spread over all 64 bits (splitmix64), so that small seeds give
 * well-mixed streams from the first draw. */
static void seed(uint64_t x)
{
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    rng = (x ^ (x >> 31)) | 1;
}

static double uniform01(void)
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return ((rng * 2685821657736338717ull) >> 11) * (1.0 / 9007199254740992.0);
}

static double gauss(void)
{
    double u1 = uniform01(), u2 = uniform01();
    if (u1 < 1e-300)
        u1 = 1e-300;
    return sqrt(-2 * log(u1)) * cos(2 * PI * u2);
}

static size_t trajectory(const design *tr, double r_ext, double dt, double noise, calib_point *pts,
                         size_t max)
{
    double t[4096], th[4096];
    samples s = { t, th, 0, max < 4096 ? max : 4096 };
    truth(tr, r_ext, dt, &s);
    for (size_t k = 0; k < s.n; k++) {
        memset(&pts[k], 0, sizeof pts[k]);
        pts[k].q = CALIB_ANGLE;
        pts[k].r_ext = r_ext;
        pts[k].t = t[k];
        pts[k].value = th[k] + noise * gauss();
        snprintf(pts[k].where, sizeof pts[k].where, "traj:%zu", k + 2);
    }
    return s.n;
}

static void one_key_fitted_to_a_trajectory_is_recovered(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    calib_point pts[400];
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_ETA_B, 0.3);
    size_t n = trajectory(&tr, 50, 0.1, 0.0, pts, 400);
    assert_true(n > 20);
    settings_id k = S_GEAR_ETA_B;
    fit_ok(&d, &k, 1, pts, n, &res, &fitted);
    assert_rel(res.value[0], 0.3, 1e-6);
    calib_result_free(&res);
}

static void two_keys_fitted_to_two_trajectories_are_recovered(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    calib_point pts[800];
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_ETA_B, 0.3);
    set(&tr, S_GEAR_F, 0.2);
    size_t n = trajectory(&tr, 0, 0.2, 0.0, pts, 400);
    n += trajectory(&tr, 50, 0.1, 0.0, pts + n, 400);
    settings_id k[2] = { S_GEAR_ETA_B, S_GEAR_F };
    fit_ok(&d, k, 2, pts, n, &res, &fitted);
    assert_rel(res.value[0], 0.3, 1e-6);
    assert_rel(res.value[1], 0.2, 1e-6);
    assert_true(res.identifiable);
    calib_result_free(&res);
}

static void noisy_trajectory_is_recovered_within_its_uncertainty(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    calib_point pts[400];
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_ETA_B, 0.3);
    seed(20261215);
    double noise = 0.2 * DEG; /* an encoder's or a video's scatter */
    size_t n = trajectory(&tr, 50, 0.05, noise, pts, 400);
    settings_id k = S_GEAR_ETA_B;
    fit_ok(&d, &k, 1, pts, n, &res, &fitted);
    assert_true(isfinite(res.sigma[0]) && res.sigma[0] > 0);
    /* within 4 sigma of the truth, and the noise is what the residuals say */
    assert_true(fabs(res.value[0] - 0.3) <= 4 * res.sigma[0]);
    assert_true(res.sigma[0] < 0.01 * 0.3);
    double ss = 0;
    for (size_t j = 0; j < n; j++)
        ss += res.residual[j] * res.residual[j];
    assert_rel(sqrt(ss / (double)n), noise, 0.15);
    calib_result_free(&res);
}

/* The reported sigma is the scatter the estimate really has: the spread of
 * the estimates over 16 noise draws against the mean reported sigma. */
static void reported_uncertainty_matches_the_scatter_over_noise_draws(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    calib_point pts[120];
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    design tr = d;
    set(&tr, S_GEAR_ETA_B, 0.3);
    double est[16], sig = 0, mean = 0, var = 0;
    settings_id k = S_GEAR_ETA_B;
    for (int j = 0; j < 16; j++) {
        seed((uint64_t)j + 1);
        size_t n = trajectory(&tr, 50, 0.05, 0.5 * DEG, pts, 120);
        fit_ok(&d, &k, 1, pts, n, &res, &fitted);
        est[j] = res.value[0];
        sig += res.sigma[0] / 16;
        mean += est[j] / 16;
        calib_result_free(&res);
    }
    for (int j = 0; j < 16; j++)
        var += (est[j] - mean) * (est[j] - mean) / 15;
    double sd = sqrt(var);
    /* 16 draws: the sample sd is within a factor 1.6 of the truth at ~99 % */
    assert_true(sd > sig / 1.6 && sd < sig * 1.6);
    assert_true(fabs(mean - 0.3) < 3 * sig / 4.0); /* the mean of 16: sigma / 4 */
}

static void two_keys_from_one_time_are_not_identifiable(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    calib_point pt = time_point(50, 3.0);
    settings_id k[2] = { S_GEAR_ETA_B, S_GEAR_F };
    fit_ok(&d, k, 2, &pt, 1, &res, &fitted);
    assert_false(res.identifiable);
    assert_non_null(strstr(res.why, "trade off"));
    /* the fit still meets the one measurement */
    assert_true(fabs(res.residual[0]) < 1e-6);
    calib_result_free(&res);
}

/* Fitting KEY to deploy time T at 50 ohm is refused, naming key and quantity. */
static void assert_unreachable(settings_id key, double t, const char *name)
{
    design d, fitted;
    calib_result res;
    diag e = { "" };
    load(&d);
    snprintf(d.text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    calib_point pt = time_point(50, t);
    calib_problem pb = { { key }, 1, &pt, 1, NULL, NULL };
    assert_int_equal(calib_fit(&d, &pb, &res, &fitted, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "cannot be reached"));
    assert_non_null(strstr(e.msg, name));
    assert_non_null(strstr(e.msg, "deploy_time"));
}

static void a_time_the_model_cannot_reach_is_an_input_error(void **state)
{
    (void)state;
    /* with eta_b = 1 (its upper bound) the panel still needs over 1 s */
    assert_unreachable(S_GEAR_ETA_B, 0.5, "gearbox.backdrive_efficiency");
}

/* Hinge friction lengthens the deployment only up to the friction at which
 * the panel stalls short of the latch (about 4.6 s at 50 ohm here): 10 s is
 * out of reach although the best fit is inside the key's range. */
static void a_time_beyond_the_stall_limit_is_an_input_error(void **state)
{
    (void)state;
    assert_unreachable(S_PANEL_TF, 10.0, "panel.hinge_friction_torque");
}

/* ---- next to the latching cliff --------------------------------------------
 * Hinge friction lengthens the deployment until, at the cliff, the panel
 * comes to rest short of the latch; just before it the time rises steeply
 * (the latch speed goes to 0 like a square root).  The truth here is the
 * test's own: bisection on runs at rtol 1e-12. */

/* A run of the test design with the hinge friction torque at X. */
static model_result run_tf(const design *d, double x, double rtol)
{
    design w = *d;
    model_params p;
    model_result r;
    diag e = { "" };
    set(&w, S_PANEL_TF, x);
    assert_int_equal(model_params_from_design(&w, 50, MODEL_AUTO, &p, &e), DS_OK);
    if (rtol > 0) {
        p.rtol = rtol;
        p.atol = rtol * 1e-2;
    }
    assert_int_equal(model_run(&p, &r, 0, NULL, NULL, &e), DS_OK);
    return r;
}

/* The cliff by bisection on "latches": *A latches, *B does not, B - A tiny. */
static void cliff(const design *d, double *a, double *b)
{
    *a = 0.2;
    *b = 0.3;
    assert_true(run_tf(d, *a, 1e-12).deployed);
    assert_false(run_tf(d, *b, 1e-12).deployed);
    for (int k = 0; k < 200 && *b - *a > 1e-15; k++) {
        double mid = 0.5 * (*a + *b);
        if (run_tf(d, mid, 1e-12).deployed)
            *a = mid;
        else
            *b = mid;
    }
}

/* The friction that gives deployment time T, by bisection below the cliff
 * edge A (the time rises monotonically there). */
static double bisect_time(const design *d, double t, double a)
{
    double lo = 0.0, hi = a;
    assert_true(run_tf(d, lo, 1e-12).deploy_time < t);
    assert_true(run_tf(d, hi, 1e-12).deploy_time > t);
    for (int k = 0; k < 200 && hi - lo > 1e-15; k++) {
        double mid = 0.5 * (lo + hi);
        if (run_tf(d, mid, 1e-12).deploy_time < t)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The test design as the command line has it: hinge friction torque 0. */
static void load_tf(design *d)
{
    load(d);
    snprintf(d->text[S_SIM_MODEL], DESIGN_TEXT_MAX, "reduced");
    set(d, S_PANEL_TF, 0);
}

/* Fit the hinge friction torque to deployment time T (+- SIGMA, 0: none)
 * and check it against the bisection: the fit reproduces T through a plain
 * run (the design's own tolerances) within SIGMA (1e-6 s without one), is
 * identified, and its uncertainty is SIGMA over the slope the test measures
 * itself (central differences well inside the smooth stretch). */
static void fits_time_like_bisection(double t, double sigma)
{
    design d, fitted;
    calib_result res;
    double a, b;
    load_tf(&d);
    cliff(&d, &a, &b);
    double truth_x = bisect_time(&d, t, a);
    calib_point pt = time_point(50, t);
    pt.sigma = sigma;
    settings_id k = S_PANEL_TF;
    fit_ok(&d, &k, 1, &pt, 1, &res, &fitted);
    assert_true(res.identifiable);
    assert_string_equal(res.why, "");
    assert_rel(res.value[0], truth_x, 1e-9);
    model_result plain = run_tf(&d, res.value[0], 0);
    assert_true(plain.deployed);
    assert_true(fabs(plain.deploy_time - t) <= (sigma > 0 ? sigma : 1e-6));
    if (sigma > 0) {
        double h = 1e-3 * (a - truth_x);
        double slope = (run_tf(&d, truth_x + h, 1e-12).deploy_time
                        - run_tf(&d, truth_x - h, 1e-12).deploy_time) / (2 * h);
        assert_rel(res.sigma[0], sigma / slope, 0.02);
    }
    calib_result_free(&res);
}

/* The longest deployment time the key gives: the time at the cliff's edge. */
static double cliff_time(void)
{
    design d;
    double a, b;
    load_tf(&d);
    cliff(&d, &a, &b);
    return run_tf(&d, a, 1e-12).deploy_time;
}

/* The defect found by a brute-force audit: next to the cliff (0.005 s below
 * the longest time the key can give, the root 1e-7 N m from the cliff) the
 * fit stalled short of the root and exited 2 as "cannot be reached". */
static void a_time_next_to_the_latching_cliff_is_fitted(void **state)
{
    (void)state;
    double t_c = cliff_time();
    fits_time_like_bisection(t_c - 0.005, 0.01);
    fits_time_like_bisection(t_c - 0.001, 0.0005);
}

/* ... and 0.035 s below it "identifiable: NO: does not change the measured
 * quantities" (a difference step across the cliff saw a run that does not
 * latch), while the time there rises at some 2000 s per N m. */
static void a_time_on_the_steep_rise_before_the_cliff_is_identified(void **state)
{
    (void)state;
    double t_c = cliff_time();
    fits_time_like_bisection(t_c - 0.035, 0);
    fits_time_like_bisection(t_c - 0.035, 0.01);
}

/* Far from the cliff the fit is what it always was: the bisection's value
 * and sigma over the slope. */
static void a_time_on_the_smooth_stretch_is_fitted_as_before(void **state)
{
    (void)state;
    fits_time_like_bisection(3.0, 0.01);
    fits_time_like_bisection(2.5, 0);
}

/* Just beyond the longest time the key can give -- 0.02 s past the cliff's
 * time, 20 sigma -- is out of reach, and the message gives the reachable
 * range of --solve's refined scan, whose top is the cliff's time. */
static void a_time_just_beyond_the_cliff_is_an_input_error(void **state)
{
    (void)state;
    design d, fitted;
    calib_result res;
    diag e = { "" };
    double a, b;
    load_tf(&d);
    cliff(&d, &a, &b);
    double t_c = run_tf(&d, a, 1e-12).deploy_time;
    calib_point pt = time_point(50, t_c + 0.02);
    pt.sigma = 0.001;
    calib_problem pb = { { S_PANEL_TF }, 1, &pt, 1, NULL, NULL };
    assert_int_equal(calib_fit(&d, &pb, &res, &fitted, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, "cannot be reached"));
    const char *r = strstr(e.msg, "is not reachable: over panel.hinge_friction_torque");
    assert_non_null(r);
    r = strstr(r, "ranges from ");
    assert_non_null(r);
    double lo_t, lo_x, hi_t, hi_x;
    assert_int_equal(sscanf(r, "ranges from %lf s (at %lf N m) to %lf s (at %lf N m)", &lo_t, &lo_x, &hi_t,
                            &hi_x), 4);
    assert_true(hi_t <= t_c + 1e-4 && hi_t >= t_c - 0.002);
    assert_true(hi_x <= b && hi_x >= a - 1e-6);
}

/* Two keys that both move the panel towards the cliff nearly trade off:
 * from far away the fit crawls along the valley.  Reachable data (made by
 * the model itself) are never "cannot be reached": either a fit that
 * reproduces them, or a fit that says it did not converge. */
static void two_keys_next_to_the_cliff_are_never_called_out_of_reach(void **state)
{
    (void)state;
    design d, fitted, tr;
    calib_result res;
    diag e = { "" };
    double a, b;
    load_tf(&d);
    cliff(&d, &a, &b);
    tr = d;
    set(&tr, S_PANEL_TF, bisect_time(&d, run_tf(&d, a, 1e-12).deploy_time - 0.03, a));
    model_result r = run_tf(&tr, design_get(&tr, S_PANEL_TF), 1e-12);
    calib_point pts[2] = { time_point(50, r.deploy_time), time_point(50, r.latch_speed) };
    pts[0].sigma = 0.001;
    pts[1].q = CALIB_LATCH_SPEED;
    pts[1].sigma = 0.001 * DEG;
    calib_problem pb = { { S_PANEL_TF, S_GEAR_ETA_B }, 2, pts, 2, NULL, NULL };
    ds_status st = calib_fit(&d, &pb, &res, &fitted, &e);
    assert_int_not_equal(st, DS_ERR_INPUT);
    if (st == DS_OK) {
        assert_true(fabs(res.residual[0]) <= 3 * pts[0].sigma);
        assert_true(fabs(res.residual[1]) <= 3 * pts[1].sigma);
        calib_result_free(&res);
    } else {
        assert_int_equal(st, DS_ERR_SOLVER);
        assert_non_null(strstr(e.msg, "did not converge"));
        assert_null(strstr(e.msg, "cannot be reached"));
    }
}

static void trajectory_file_reads_back_the_programs_own_output(void **state)
{
    (void)state;
    char path[] = "/tmp/deploysim-cal-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *fp = fdopen(fd, "w");
    fputs("# from a test\nr_ext_ohm,t_s,theta_deg,omega_deg_s,current_a\n50,0,0,0,0\n"
          "50,0.5,10.5,20,0\n\n20,1,30,1,0\n", fp);
    fclose(fp);
    calib_point *pts = NULL;
    size_t n = 0;
    diag e = { "" };
    assert_int_equal(calib_read_trajectory(path, 7, &pts, &n, &e), DS_OK);
    assert_int_equal(n, 3);
    assert_rel(pts[1].t, 0.5, 1e-15);
    assert_rel(pts[1].value, 10.5 * DEG, 1e-15);
    assert_rel(pts[2].r_ext, 20, 1e-15);
    fp = fopen(path, "w");
    fputs("t_s,theta_deg\n0,0\n1,abc\n", fp);
    fclose(fp);
    n = 0;
    assert_int_equal(calib_read_trajectory(path, 7, &pts, &n, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, ":3: theta_deg"));
    fp = fopen(path, "w");
    fputs("time,angle\n0,0\n", fp);
    fclose(fp);
    n = 0;
    assert_int_equal(calib_read_trajectory(path, 7, &pts, &n, &e), DS_ERR_INPUT);
    assert_non_null(strstr(e.msg, ":1: the header"));
    free(pts);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(one_key_fitted_to_one_deploy_time_is_recovered),
        cmocka_unit_test(a_key_that_starts_at_zero_is_found_from_a_scan),
        cmocka_unit_test(two_keys_fitted_to_three_deploy_times_are_recovered),
        cmocka_unit_test(one_key_fitted_to_a_trajectory_is_recovered),
        cmocka_unit_test(two_keys_fitted_to_two_trajectories_are_recovered),
        cmocka_unit_test(noisy_trajectory_is_recovered_within_its_uncertainty),
        cmocka_unit_test(reported_uncertainty_matches_the_scatter_over_noise_draws),
        cmocka_unit_test(two_keys_from_one_time_are_not_identifiable),
        cmocka_unit_test(a_time_the_model_cannot_reach_is_an_input_error),
        cmocka_unit_test(a_time_beyond_the_stall_limit_is_an_input_error),
        cmocka_unit_test(a_time_next_to_the_latching_cliff_is_fitted),
        cmocka_unit_test(a_time_on_the_steep_rise_before_the_cliff_is_identified),
        cmocka_unit_test(a_time_on_the_smooth_stretch_is_fitted_as_before),
        cmocka_unit_test(a_time_just_beyond_the_cliff_is_an_input_error),
        cmocka_unit_test(two_keys_next_to_the_cliff_are_never_called_out_of_reach),
        cmocka_unit_test(trajectory_file_reads_back_the_programs_own_output),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
