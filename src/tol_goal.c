/* SPDX-License-Identifier: MIT */
/* tol_goal: the worst-case search's goals: each one's name, the quantity
 * it is about and its direction, the goal of a requirement, and a run's
 * objective for a goal (see include/tol_goal.h).  A constant table and
 * pure functions: any thread may call them. */
#include "tol_goal.h"

#include <float.h>
#include <math.h>

/* Each goal: its name, the quantity it is about, whether its worst is the
 * lowest value, and whether it is searched without a requirement asking. */
static const struct {
    const char *name;
    run_quantity q;
    int lowest;
    int always;
} GOALS[TOL_GOALS] = {
    [TOL_LONGEST_TIME] = { "longest_deploy_time", RUN_Q_DEPLOY_TIME, 0, 1 },
    [TOL_SHORTEST_TIME] = { "shortest_deploy_time", RUN_Q_DEPLOY_TIME, 1, 1 },
    [TOL_MAX_LATCH_SPEED] = { "highest_latch_speed", RUN_Q_LATCH_SPEED, 0, 1 },
    [TOL_MAX_LATCH_ENERGY] = { "highest_latch_energy", RUN_Q_LATCH_ENERGY, 0, 1 },
    [TOL_MAX_PEAK_CURRENT] = { "largest_peak_current", RUN_Q_PEAK_CURRENT, 0, 1 },
    [TOL_MAX_LATCH_TORQUE] = { "highest_latch_torque", RUN_Q_LATCH_TORQUE, 0, 1 },
    [TOL_MAX_GEAR_TORQUE] = { "highest_gear_torque", RUN_Q_GEAR_TORQUE, 0, 1 },
    [TOL_MIN_LATCH_ENERGY] = { "lowest_latch_energy", RUN_Q_LATCH_ENERGY, 1, 1 },
    [TOL_MIN_LATCH_SPEED] = { "lowest_latch_speed", RUN_Q_LATCH_SPEED, 1, 0 },
    [TOL_MAX_PEAK_SPEED] = { "highest_peak_speed", RUN_Q_PEAK_SPEED, 0, 0 },
    [TOL_MIN_MOTOR_MARGIN] = { "lowest_motorisation_margin", RUN_Q_MOTOR_MARGIN, 1, 0 },
    [TOL_MAX_LATCH_REBOUND] = { "largest_latch_rebound", RUN_Q_LATCH_REBOUND, 0, 0 },
};

const char *tol_goal_name(tol_goal g)
{
    return (unsigned)g < TOL_GOALS ? GOALS[g].name : "?";
}

run_quantity tol_goal_quantity(tol_goal g)
{
    return (unsigned)g < TOL_GOALS ? GOALS[g].q : RUN_Q_COUNT;
}

int tol_goal_lowest(tol_goal g)
{
    return (unsigned)g < TOL_GOALS && GOALS[g].lowest;
}

int tol_goal_always(tol_goal g)
{
    return (unsigned)g < TOL_GOALS && GOALS[g].always;
}

tol_goal tol_goal_for(run_quantity q, int is_min)
{
    for (int g = 0; g < TOL_GOALS; g++)
        if (GOALS[g].q == q && GOALS[g].lowest == (is_min != 0))
            return (tol_goal)g;
    return TOL_GOALS;
}

double tol_goal_value(tol_goal g, const run_result *r)
{
    return tol_goal_value_asked(g, r, 0);
}

double tol_goal_value_asked(tol_goal g, const run_result *rr, int asked)
{
    const model_result *r = &rr->model;
    double v;
    switch (g) {
    case TOL_LONGEST_TIME: return r->deployed ? r->deploy_time : HUGE_VAL;
    case TOL_SHORTEST_TIME: return r->deployed ? -r->deploy_time : -HUGE_VAL;
    case TOL_MAX_LATCH_SPEED: return r->deployed ? fabs(r->latch_speed) : -HUGE_VAL;
    case TOL_MAX_LATCH_ENERGY: return r->deployed ? r->latch_ke : -HUGE_VAL;
    case TOL_MAX_PEAK_CURRENT: return r->peak_current;
    case TOL_MAX_LATCH_TORQUE: return r->latch_compliant && r->deployed ? r->latch_peak_torque : -HUGE_VAL;
    case TOL_MAX_GEAR_TORQUE: return r->latch_compliant ? r->gear_peak_torque : -HUGE_VAL;
    case TOL_MIN_LATCH_ENERGY:
        return !r->latch_compliant && !asked ? -HUGE_VAL : r->deployed ? -r->latch_ke : HUGE_VAL;
    case TOL_MIN_LATCH_SPEED: return r->deployed ? -fabs(r->latch_speed) : HUGE_VAL;
    case TOL_MAX_PEAK_SPEED: return r->peak_speed;
    case TOL_MIN_MOTOR_MARGIN:
        /* +inf (nothing resists) is the best there is, but it counts; a
           margin that cannot be computed is the worst */
        v = run_quantity_value(r, &rr->margins, RUN_Q_MOTOR_MARGIN);
        return isnan(v) ? HUGE_VAL : v == HUGE_VAL ? -DBL_MAX : -v;
    case TOL_MAX_LATCH_REBOUND:
        v = run_quantity_value(r, &rr->margins, RUN_Q_LATCH_REBOUND);
        return isnan(v) ? -HUGE_VAL : v;
    case TOL_GOALS: break;
    }
    return -HUGE_VAL;
}
