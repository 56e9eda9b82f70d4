/* SPDX-License-Identifier: MIT */
/* mc_file: the Monte Carlo samples file (--samples-out, --summarize): the
 * face writes the records mc_run returns, and reads the files of split runs
 * back into the records mc_summarize takes.  An output room: montecarlo
 * itself writes to no stream. */
#ifndef DEPLOYSIM_MC_FILE_H
#define DEPLOYSIM_MC_FILE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "design.h"
#include "diag.h"
#include "montecarlo.h"

/* The per-sample file: a header ("# deploysim monte-carlo samples=N
 * seed=S", the requirements and the keys; O's samples, seed and slice
 * [from, to)), then one CSV row per sample with the values at round-trip
 * precision (VALUES: the sample's toleranced keys' SI values, as
 * mc_run_values keeps them). */
void mc_file_write_header(FILE *out, const design *d, const mc_opts *o, const mc_reqs *reqs);
void mc_file_write_record(FILE *out, const mc_record *r, const double *values, size_t nvalues);

/* Read sample files PATHS (N of them) back: every file must name the same
 * samples count, seed and requirements, and together they must hold every
 * index 0 .. samples-1 exactly once.  *RECS (malloc'd) in index order. */
ds_status mc_file_read(const char *const *paths, size_t n, mc_record **recs, uint64_t *samples,
                        uint64_t *seed, mc_reqs *reqs, diag *e);

/* The same, with the toleranced keys' values too: their names (the first
 * file's column order) into KEYS[0..*NKEYS) and their SI values into
 * *VALUES (malloc'd, samples x *NKEYS, in index order). */
ds_status mc_file_read_values(const char *const *paths, size_t n, mc_record **recs, double **values,
                               char (*keys)[80], size_t *nkeys, uint64_t *samples, uint64_t *seed,
                               mc_reqs *reqs, diag *e);

#endif
