/* SPDX-License-Identifier: MIT */
/* sensitivity: what matters most, one key at a time (--sensitivity, the
 * report's and --plot's tornado chart), above the run layer and beside the
 * tolerance studies:
 *
 *   - the keys: each toleranced key over its band (tolerance.h), or every
 *     numeric key of the design moved by +-X % of its SI value (all: the
 *     design's own values, not its requirements or the simulation's
 *     settings; a key at 0 cannot be moved by a fraction of itself);
 *   - each key at its low and at its high end, every other key nominal: the
 *     reported quantities there (deploy time, latch speed, peak current,
 *     latch energy, with a compliant latch the latch's and the gear's peak
 *     torque, and both motorisation margins where they are finite);
 *   - the elasticity d ln y / d ln x at the nominal design by a central
 *     difference at x (1 +- SENS_STEP) (one-sided where one side leaves the
 *     key's range or the design's rules: then O(SENS_STEP), not O(step^2));
 *   - a key whose ends give different outcomes (latched at one end, not at
 *     the other) has no swing for the quantities taken at the latch: the
 *     outcomes say so (sens_outcome_changes).
 *
 * Quantities are in the unit their JSON name says (deploy_time_s in s,
 * latch_speed_deg_s in deg/s, ...); keys in SI.  It never prints.
 */
#ifndef DEPLOYSIM_SENSITIVITY_H
#define DEPLOYSIM_SENSITIVITY_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "model.h"
#include "run.h"

typedef enum sens_qty {
    SENS_Q_DEPLOY_TIME = 0,     /* deploy_time_s                             */
    SENS_Q_LATCH_SPEED,         /* latch_speed_deg_s                         */
    SENS_Q_PEAK_CURRENT,        /* peak_current_a                            */
    SENS_Q_LATCH_ENERGY,        /* latch_kinetic_energy_j                    */
    SENS_Q_LATCH_TORQUE,        /* latch_peak_torque_nm (compliant latch)    */
    SENS_Q_GEAR_TORQUE,         /* gear_peak_torque_nm (compliant latch)     */
    SENS_Q_MARGIN_ECSS,         /* margin_ecss_min (ECSS-E-ST-33-01C)        */
    SENS_Q_MARGIN_NASA,         /* margin_nasa_min (NASA-STD-5017B)          */
    SENS_Q_COUNT
} sens_qty;

/* The quantity's JSON name ("deploy_time_s") and its unit ("s", "deg/s",
 * "A", "J", "N m", ""). */
const char *sens_qty_name(sens_qty q);
const char *sens_qty_unit(sens_qty q);

/* Whether Q is taken at the first arrival at the latch (undefined when the
 * panel does not latch): deploy time, latch speed, latch energy. */
int sens_qty_at_latch(sens_qty q);

/* Quantity Q of run R in its unit; NaN where it is undefined. */
double sens_qty_value(const run_result *r, sens_qty q);

/* The relative step of the central difference. */
#define SENS_STEP 1e-3

#define SENS_KEYS_MAX 96

/* One end of a key: its value and the run there. */
typedef struct sens_end {
    double x;                       /* SI                                     */
    model_outcome outcome;
    int deployed;
    double y[SENS_Q_COUNT];         /* NaN: undefined there                   */
} sens_end;

typedef struct sens_key {
    settings_id key;
    double nominal;                 /* the key's SI value in the design       */
    sens_end low, high;
    int clipped;                    /* --sensitivity-all: an end held at the
                                       key's valid range                      */
    int one_sided;                  /* the elasticity's difference is one-sided */
    double elasticity[SENS_Q_COUNT];/* NaN: none (a key at 0, a quantity at 0
                                       or undefined near the nominal)         */
} sens_key;

typedef struct sens_result {
    int all;                        /* 1: every numeric key at +-fraction     */
    double fraction;                /* all: the relative move (0.1 = 10 %)    */
    sens_end nominal;               /* the nominal design's run (x unused)     */
    int reported[SENS_Q_COUNT];     /* the quantities this design reports      */
    size_t nkeys;
    sens_key k[SENS_KEYS_MAX];
    size_t nzero;                   /* all: keys at 0, not moved               */
    size_t nskipped;                /* all: keys whose moved design is invalid */
    settings_id skipped[SENS_KEYS_MAX];
    char skipped_why[SENS_KEYS_MAX][160];
    size_t runs;
} sens_result;

typedef int (*sens_progress_fn)(size_t done, size_t total, void *user); /* != 0: stop */

/* The sensitivities of design D (a case's design, at its own R_ext): its
 * toleranced keys (ALL 0; DS_ERR_INPUT when it has none), or every numeric
 * key moved by +-FRACTION (ALL 1, 0 < FRACTION < 1).  A solver failure at an
 * end is an error naming the key (DS_ERR_SOLVER); PROGRESS (NULL: none)
 * after every key, a nonzero return stops (DS_ERR_INTERRUPTED). */
ds_status sens_run(const design *d, int all, double fraction, sens_progress_fn progress, void *user,
                   sens_result *out, diag *e);

/* Whether key K's ends give different outcomes (one latches, the other
 * not, or other words); then WHY (may be NULL) gets "latched at key_low but
 * rests at key_high". */
int sens_outcome_changes(const sens_key *k, char *why, size_t len);

/* The swing of quantity Q over key K: |high - low|; NaN when undefined at
 * an end (an outcome that changes: sens_outcome_changes says why). */
double sens_swing(const sens_key *k, sens_qty q);

/* The keys of S in order of quantity Q's swing, largest first (a key whose
 * outcome changes first of all, an undefined swing last; ties by the
 * keys' order) into IDX (S->nkeys entries). */
void sens_order(const sens_result *s, sens_qty q, size_t *idx);

#endif
