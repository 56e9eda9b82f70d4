/* SPDX-License-Identifier: MIT */
/* latch_golden_cases: the compliant-latch designs without gravity or a
 * harness whose results tests/data/latch_golden.h holds as the program
 * before the settle rule took them in (commit a1244c3) gave them, and the
 * fields compared, shared by test_latch and tests/data/latch_golden_gen.c.
 * Needs tests/paper.h. */
#ifndef DEPLOYSIM_TEST_LATCH_GOLDEN_CASES_H
#define DEPLOYSIM_TEST_LATCH_GOLDEN_CASES_H

#define LG_DEG (3.14159265358979323846 / 180.0)
#define LG_NCASES 15 /* 3 designs x 5 methods */
#define LG_NV 17

/* Case I: design I / 5 on method I % 5 (reduced dp45, reduced rodas4, full
 * rodas4, reduced exact, full exact). */
static inline model_params latch_golden_case(int i)
{
    static const struct { model_kind kind; model_solver solver; } m[5] = {
        { MODEL_REDUCED, SOLVER_DP45 }, { MODEL_REDUCED, SOLVER_RODAS4 }, { MODEL_FULL, SOLVER_RODAS4 },
        { MODEL_REDUCED, SOLVER_EXACT }, { MODEL_FULL, SOLVER_EXACT },
    };
    model_params p = paper(50, m[i % 5].kind, m[i % 5].solver);
    p.k_e = p.k_t = 16e-3;
    p.latch_path = 1;
    p.max_time = 30;
    if (i / 5 == 0) {           /* the lock-up page's worked example's stop */
        p.latch_k = 1e4;
        p.latch_d = 1.0;
        p.latch_free_play = 0.2 * LG_DEG;
    } else if (i / 5 == 1) {    /* friction, a lossy gear, free play, the cam */
        p.eta_f = 0.6;
        p.eta_b = 0.7;
        p.T_out = 0.002;
        p.T_r = 0.01e-3;
        p.latch_k = 1e5;
        p.latch_d = 2.0;
        p.latch_free_play = 0.5 * LG_DEG;
        p.latch_cam_T = 0.01;
        p.latch_cam_travel = 3 * LG_DEG;
    } else {                    /* no free play, a soft stop */
        p.latch_k = 1e3;
        p.latch_d = 1.0;
    }
    return p;
}

/* The fields compared. */
static inline void latch_golden_values(const model_result *r, double v[LG_NV])
{
    const double x[LG_NV] = { r->deploy_time, r->latch_speed, r->final_time, r->final_angle, r->final_speed,
                              r->final_current, r->latch_settle_time, r->latch_peak_torque, r->gear_peak_torque,
                              r->latch_rebound, r->e_latch_elastic, r->e_latch_damping, r->e_latch_cam,
                              r->energy_imbalance, (double)r->latch_impacts, (double)r->reversals,
                              (double)r->steps };
    for (int k = 0; k < LG_NV; k++)
        v[k] = x[k];
}

#endif
