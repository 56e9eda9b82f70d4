/* SPDX-License-Identifier: MIT */
/* study_range: value ranges as users type them, for sweeps and the
 * searches' ranges: "0:100:0.5", "1:1000*40", "0,10,20", each with an
 * optional unit for the whole range (study.h includes this header).
 *
 * Threads: no global state; any thread may call any of it.
 */
#ifndef DEPLOYSIM_STUDY_RANGE_H
#define DEPLOYSIM_STUDY_RANGE_H

#include <stddef.h>
#include "settings.h"
#include "units.h"

typedef enum study_range_kind {
    STUDY_RANGE_LIST,   /* "0,10,20,30" [unit]                              */
    STUDY_RANGE_STEP,   /* "from:to:step" [unit]: from, from + step, ... up
                           to to, inclusive within rounding                   */
    STUDY_RANGE_LOG     /* "from:to*count" [unit]: count values spaced
                           evenly in log, both ends included (from, to > 0) */
} study_range_kind;

#define STUDY_RANGE_MAX 100000000u  /* most values one range may hold       */

typedef struct study_range {
    study_range_kind kind;
    size_t n;                /* number of values                            */
    double from, to, step;   /* SI                                          */
    double *list;            /* LIST: the n values (owned; study_range_free)*/
    /* STEP in the decimals the user wrote (dec_on): value k is the decimal
     * (dec_from + k dec_step) / 10^dec in the unit written, read into SI as
     * units_parse reads it (u * unit_factor, or u + unit_offset for Celsius);
     * without (dec_on 0: too many digits, mixed units): from + k step */
    int dec_on, dec;
    long long dec_from, dec_step;
    double unit_factor, unit_offset;
} study_range;

/* Parse TEXT as a range of DIM.  A unit after the last number applies to
 * every number without its own ("0.05:0.3:0.01 N*m/rad", "0,10,20 ohm");
 * each number may also carry one ("1 ohm:1 kohm*40"); a bare number is SI
 * (angles need a unit).  Returns 0, or -1 with a one-line reason in ERR. */
int study_range_parse(const char *text, units_dim dim, study_range *r, char *err, size_t len);

/* Value K (0 <= K < r->n), computed from the ends (no accumulated error);
 * of from:to:step, the decimal the user means (0.05:0.1:0.01 gives 0.06,
 * the double nearest to it, as seq prints it, not 0.05 + 0.01). */
double study_range_value(const study_range *r, size_t k);

/* Check every value against setting ID's valid range: 0, or -1 + ERR. */
int study_range_check(const study_range *r, settings_id id, char *err, size_t len);

void study_range_free(study_range *r);

#endif
