/* SPDX-License-Identifier: MIT */
/* tol_goal: the goals of the worst-case search (tolerance.h includes this
 * header): what each looks for, in which direction, which requirement asks
 * for it, and a run's objective for it.
 *
 * Threads: a constant table and pure functions; any thread may call them.
 */
#ifndef DEPLOYSIM_TOL_GOAL_H
#define DEPLOYSIM_TOL_GOAL_H

#include "run.h"

typedef enum tol_goal {
    TOL_LONGEST_TIME = 0,   /* "longest_deploy_time"                        */
    TOL_SHORTEST_TIME,      /* "shortest_deploy_time"                       */
    TOL_MAX_LATCH_SPEED,    /* "highest_latch_speed"                        */
    TOL_MAX_LATCH_ENERGY,   /* "highest_latch_energy"                       */
    TOL_MAX_PEAK_CURRENT,   /* "largest_peak_current"                       */
    /* the lock-up: only runs with a compliant latch count (a rigid latch
       leaves the search and its output as they were) */
    TOL_MAX_LATCH_TORQUE,   /* "highest_latch_torque"                       */
    TOL_MAX_GEAR_TORQUE,    /* "highest_gear_torque"                        */
    TOL_MIN_LATCH_ENERGY,   /* "lowest_latch_energy": the capture side; a
                               panel that does not latch is the worst (with
                               latch_energy_min set, a rigid latch too)     */
    /* searched only when a requirement asks for them (a design without the
       requirement prints what it printed before) */
    TOL_MIN_LATCH_SPEED,    /* "lowest_latch_speed": latch_speed_min; a panel
                               that does not latch is the worst             */
    TOL_MAX_PEAK_SPEED,     /* "highest_peak_speed": peak_speed_max          */
    TOL_MIN_MOTOR_MARGIN,   /* "lowest_motorisation_margin":
                               motorisation_margin_min                      */
    TOL_MAX_LATCH_REBOUND,  /* "largest_latch_rebound": latch_rebound_max    */
    TOL_GOALS
} tol_goal;

const char *tol_goal_name(tol_goal g);

/* The quantity goal G is about, and whether its worst is the lowest value
 * (1) or the highest (0). */
run_quantity tol_goal_quantity(tol_goal g);
int tol_goal_lowest(tol_goal g);

/* Whether goal G is searched without a requirement asking for it (the
 * fixed goals). */
int tol_goal_always(tol_goal g);

/* The goal that looks for the failure of a requirement on quantity Q (a
 * minimum when IS_MIN: the lowest value; a maximum: the highest), or
 * TOL_GOALS when there is none (tests/test_worst_goals.c checks that every
 * requirement of the settings table has one). */
tol_goal tol_goal_for(run_quantity q, int is_min);

/* The goal's objective of run R, larger is worse; -inf when R does not
 * count for the goal (see tolerance.h).  ASKED: a requirement asks for the goal
 * (then a rigid latch counts for lowest_latch_energy). */
double tol_goal_value(tol_goal g, const run_result *r);
double tol_goal_value_asked(tol_goal g, const run_result *r, int asked);

#endif
