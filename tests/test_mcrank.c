/* SPDX-License-Identifier: MIT */
/* test_mcrank: Spearman's rank correlation of a Monte Carlo's keys with its
 * quantities (mcrank.h), on records built here: a monotone relation gives
 * +-1, ties take their average rank (a failure indicator), a requirement
 * that never fails has no rho, undefined values are left out, the keys come
 * by |rho|, and the interval is Fisher's z with sqrt(1.06 / (n - 3)). */
#include "testutil.h"

#include <math.h>
#include <string.h>

#include "mcrank.h"

#define N 40

static const char KEYS[3][80] = { "spring.stiffness", "panel.inertia", "motor.terminal_resistance" };

/* Sample i: key 0 = i, key 1 = (i * 17) % N (scrambled), key 2 = -i;
 * deploy time i^3 (NaN for the first 4: no latch); requirement 0 fails
 * in the upper half, requirement 1 never. */
static void build(mc_record *r, double *v, mc_reqs *q)
{
    memset(q, 0, sizeof *q);
    q->n = 2;
    snprintf(q->name[0], sizeof q->name[0], "deploy_time_max");
    snprintf(q->name[1], sizeof q->name[1], "latch_speed_max");
    for (size_t i = 0; i < N; i++) {
        memset(&r[i], 0, sizeof r[i]);
        r[i].index = i;
        r[i].deployed = i >= 4;
        r[i].deploy_time_s = i >= 4 ? (double)(i * i * i) : NAN;
        r[i].latch_speed_deg_s = i >= 4 ? 100.0 - (double)i : NAN;
        r[i].latch_kinetic_energy_j = i >= 4 ? 1.0 : NAN; /* constant */
        r[i].peak_current_a = (double)((i * 7) % N);
        r[i].latch_peak_torque_nm = r[i].gear_peak_torque_nm = NAN;
        r[i].fails = i >= N / 2 ? 1u : 0u;
        r[i].pass = r[i].fails == 0;
        v[i * 3 + 0] = (double)i;
        v[i * 3 + 1] = (double)((i * 17) % N);
        v[i * 3 + 2] = -(double)i;
    }
}

/* Pearson's correlation, worked here the plain way. */
static double corr(const double *x, const double *y, size_t n)
{
    double mx = 0, my = 0, a = 0, b = 0, c = 0;
    for (size_t i = 0; i < n; i++)
        mx += x[i] / (double)n, my += y[i] / (double)n;
    for (size_t i = 0; i < n; i++) {
        a += (x[i] - mx) * (y[i] - my);
        b += (x[i] - mx) * (x[i] - mx);
        c += (y[i] - my) * (y[i] - my);
    }
    return a / sqrt(b * c);
}

static size_t quantity(const mcrank *r, const char *name)
{
    for (size_t q = 0; q < r->nq; q++)
        if (strcmp(r->quantity[q], name) == 0)
            return q;
    fail_msg("no quantity %s", name);
    return 0;
}

static void monotone_relations_give_plus_and_minus_one(void **state)
{
    (void)state;
    static mc_record r[N];
    static double v[N * 3];
    static mcrank out;
    mc_reqs q;
    diag e = { "" };
    build(r, v, &q);
    assert_int_equal(mcrank_compute(r, v, N, KEYS, 3, &q, &out, &e), DS_OK);
    size_t t = quantity(&out, "deploy_time_s");
    /* only the 36 samples that latch count */
    assert_int_equal(out.c[t][0].n, N - 4);
    assert_true(fabs(out.c[t][0].rho - 1.0) < 1e-15);
    assert_true(fabs(out.c[t][2].rho + 1.0) < 1e-15);
    assert_true(out.c[t][0].se == 0.0 && out.c[t][0].lo == 1.0 && out.c[t][0].hi == 1.0);
    /* the order: the two exact ones first (key order on a tie), the scrambled key last */
    assert_int_equal(out.order[t][0], 0);
    assert_int_equal(out.order[t][1], 2);
    assert_int_equal(out.order[t][2], 1);
}

static void ties_take_their_average_rank_and_the_interval_is_fishers(void **state)
{
    (void)state;
    static mc_record r[N];
    static double v[N * 3];
    static mcrank out;
    mc_reqs q;
    diag e = { "" };
    build(r, v, &q);
    assert_int_equal(mcrank_compute(r, v, N, KEYS, 3, &q, &out, &e), DS_OK);
    size_t f = quantity(&out, "deploy_time_max_fails");
    /* the indicator's ranks: 0s share (1 + N/2) / 2, 1s share (N/2 + 1 + N) / 2 */
    double x[N], y[N];
    for (size_t i = 0; i < N; i++) {
        x[i] = (double)(i + 1);
        y[i] = i < N / 2 ? (1.0 + N / 2) / 2.0 : (N / 2 + 1.0 + N) / 2.0;
    }
    double rho = corr(x, y, N), sz = sqrt(1.06 / (N - 3));
    assert_true(fabs(out.c[f][0].rho - rho) < 1e-12);
    assert_true(fabs(out.c[f][0].se - (1 - rho * rho) * sz) < 1e-12);
    assert_true(fabs(out.c[f][0].lo - tanh(atanh(rho) - 1.96 * sz)) < 1e-12);
    assert_true(fabs(out.c[f][0].hi - tanh(atanh(rho) + 1.96 * sz)) < 1e-12);
    assert_int_equal(out.c[f][0].n, N);
}

static void a_constant_column_has_no_rho_and_an_absent_one_no_row(void **state)
{
    (void)state;
    static mc_record r[N];
    static double v[N * 3];
    static mcrank out;
    mc_reqs q;
    diag e = { "" };
    build(r, v, &q);
    assert_int_equal(mcrank_compute(r, v, N, KEYS, 3, &q, &out, &e), DS_OK);
    /* a requirement that never fails, a latch energy that never changes */
    assert_true(isnan(out.c[quantity(&out, "latch_speed_max_fails")][0].rho));
    assert_true(isnan(out.c[quantity(&out, "latch_kinetic_energy_j")][1].rho));
    /* no lock-up quantities (a rigid latch): 4 quantities and 2 requirements */
    assert_int_equal(out.nq, 6);
    assert_string_equal(out.quantity[4], "deploy_time_max_fails");
    assert_string_equal(out.key[1], "panel.inertia");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(monotone_relations_give_plus_and_minus_one),
        cmocka_unit_test(ties_take_their_average_rank_and_the_interval_is_fishers),
        cmocka_unit_test(a_constant_column_has_no_rho_and_an_absent_one_no_row),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
