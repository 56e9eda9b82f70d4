/* SPDX-License-Identifier: MIT */
/* sensreport: the rankings of what matters most as text, JSON lines or CSV:
 * the one-at-a-time sensitivities (sensitivity.h, --sensitivity) and the
 * Monte Carlo's rank correlations (mcrank.h, --monte-carlo and --summarize
 * with --sensitivity). */
#ifndef DEPLOYSIM_SENSREPORT_H
#define DEPLOYSIM_SENSREPORT_H

#include <stdio.h>
#include "mcrank.h"
#include "report.h"
#include "sensitivity.h"

/* S of design D (its path names it), case CASE_NAME ("nominal" or a
 * case's): per reported quantity, its keys by swing.  Text: a title line
 * that says the keys' ends and the elasticity's step, then the table (keys
 * in their display units); JSON: one object per key and quantity with
 * exactly "key", "quantity", "nominal" (the quantity at the nominal
 * design), "key_low", "key_high" (SI), "low", "high" (the quantity there),
 * "swing" (|high - low|, or the outcomes' words where they differ),
 * "elasticity" (null where there is none); CSV: those columns. */
void sensreport_print(FILE *out, report_format f, const design *d, const char *case_name, const sens_result *s);

/* R: per quantity its keys by |rho|.  Text: a title and a table of rho,
 * its standard error, the 95 % interval and the samples; JSON: one object
 * per key and quantity {"key", "quantity", "spearman", "se", "ci95_low",
 * "ci95_high", "samples"}; CSV: those columns. */
void sensreport_rank_print(FILE *out, report_format f, const mcrank *r);

#endif
