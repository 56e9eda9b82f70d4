/* SPDX-License-Identifier: MIT */
/* montecarlo: samples of a design within its tolerances, on POSIX threads,
 * and their summary; above the model (via tolerance.h), below batch mode
 * and the screen.  It writes to no stream: the samples file is mc_file.h's,
 * the summary's printers mc_print.h's.
 *
 * Sample i draws key k's deviation from its own counter-based stream:
 * u = hash(seed, i, k, j) (SplitMix64's finaliser applied to the counter,
 * j numbering the draws a key needs), so a sample's values depend only on
 * (seed, i), never on the thread that runs it or on the other samples: any
 * thread count and any split of 0..N-1 into ranges give the same samples.
 * Uniform keys take u uniform on [-1, 1]; normal keys a standard normal
 * (Box-Muller) divided by 3, redrawn beyond +-3 sigma (the band's ends).
 *
 * The summary is computed from the records of all N samples in index order
 * (sorted copies for the percentiles, sums in sorted order), so one run and
 * the union of split runs' sample files give byte-identical summaries.
 *
 * Threads: mc_run starts its own workers; they share the pool (the next
 * sample, the records) under its lock only, and the progress hook is
 * called from the thread that called mc_run.  The summaries are plain
 * functions of their input.
 */
#ifndef DEPLOYSIM_MONTECARLO_H
#define DEPLOYSIM_MONTECARLO_H

#include <stddef.h>
#include <stdint.h>
#include "design.h"
#include "diag.h"
#include "study.h"

#define MC_SAMPLES_MAX 100000000u   /* most samples one study may hold      */
#define MC_THREADS_MAX 64

/* The deviation u in [-1, 1] of tolerance K (distribution DIST) in sample I. */
double mc_draw(uint64_t seed, uint64_t i, unsigned k, design_dist dist);

/* What the summary needs of one sample (SI, deg/s for the latch speed as
 * the summary reports it; NaN where undefined). */
typedef struct mc_record {
    uint64_t index;
    int deployed;
    int pass;                     /* every requirement passes (1 with none) */
    unsigned fails;               /* bit r: requirement r fails             */
    double deploy_time_s, latch_speed_deg_s, latch_kinetic_energy_j, peak_current_a;
    double latch_peak_torque_nm, gear_peak_torque_nm; /* the lock-up (NaN: rigid latch) */
    unsigned warned;              /* the run's warnings (run_warning_codes),
                                     set by mc_run; a record read from a
                                     samples file does not carry them        */
} mc_record;

typedef int (*mc_progress_fn)(size_t done, size_t total, void *user); /* != 0: stop */

typedef struct mc_opts {
    uint64_t samples;             /* N: the sequence is 0 .. N-1            */
    uint64_t from, to;            /* the slice run: [from, to), to <= N     */
    uint64_t seed;
    unsigned threads;             /* 1 .. MC_THREADS_MAX                    */
    mc_progress_fn progress;      /* NULL, or called now and then (main thread);
                                     != 0 stops: see mc_run                 */
    void *user;
    uint64_t *done;               /* NULL, or receives the samples kept      */
} mc_opts;

/* The requirements the records' bits refer to (the design's, in order). */
typedef struct mc_reqs {
    size_t n;
    char name[RUN_REQ_MAX][32];
} mc_reqs;

/* Run samples [from, to) of design D (a case's design, at its own R_ext)
 * into *RECS (malloc'd, to - from of them, index order).  The error of a
 * sample the solver fails on names the sample and its values.  When the
 * progress hook stops it: DS_ERR_INTERRUPTED, and *RECS holds the longest
 * run of finished samples from FROM on, [from, from + k) with k in *o->done
 * (the threads finish samples out of order: the ones past the first gap are
 * dropped), so that it is exactly the study of that slice (the samples file,
 * mc_file.h, is then of that slice: range=from:from+k). */
ds_status mc_run(const design *d, const mc_opts *o, mc_record **recs, mc_reqs *reqs, diag *e);

/* The same, with the toleranced keys' SI values of every sample kept in
 * *VALUES (malloc'd, (to - from) x d->ntol, sample i's row at i - from; as
 * the samples file writes them): for the ranking (mcrank.h). */
ds_status mc_run_values(const design *d, const mc_opts *o, mc_record **recs, double **values, mc_reqs *reqs,
                        diag *e);

typedef struct mc_stat {
    size_t n;                     /* defined values                          */
    double min, p01, median, mean, p99, max;
} mc_stat;

typedef struct mc_summary {
    uint64_t samples, seed;
    double deployed_fraction;
    double yield;                 /* NaN without requirements                */
    mc_stat deploy_time_s, latch_speed_deg_s, latch_kinetic_energy_j, peak_current_a;
    mc_stat latch_peak_torque_nm, gear_peak_torque_nm; /* printed when defined (a
                                     compliant latch): the highest is the max */
    size_t nreq;
    double fail_fraction[RUN_REQ_MAX];
    int most_failed;              /* index of the requirement failing most, -1 none */
} mc_summary;

/* The run warnings of the N records RECS that mc_run gave (the design's own
 * are run_design_notes'): one warning a code that any sample has, appended
 * to W: "monte carlo: 12 of 3000 samples (0.4 %): the panel does not latch
 * (the first: sample 17)". */
void mc_run_warnings(const mc_record *recs, size_t n, diag_warnings *w);

/* The summary of N records (all samples, index order). */
ds_status mc_summarize(const mc_record *recs, size_t n, uint64_t seed, const mc_reqs *reqs,
                       mc_summary *s, diag *e);

#endif
