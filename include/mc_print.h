/* SPDX-License-Identifier: MIT */
/* mc_print: the printers of a Monte Carlo summary (mc_summarize's), one per
 * format; an output room. */
#ifndef DEPLOYSIM_MC_PRINT_H
#define DEPLOYSIM_MC_PRINT_H

#include <stdio.h>
#include "montecarlo.h"

/* {"monte_carlo": {...}} on one line, a text table, or CSV (one row per
 * quantity, the scalars repeated). */
void mc_print_json(FILE *out, const mc_summary *s, const mc_reqs *reqs);
void mc_print_csv(FILE *out, const mc_summary *s, const mc_reqs *reqs);
void mc_print_text(FILE *out, const mc_summary *s, const mc_reqs *reqs);

#endif
