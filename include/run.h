/* SPDX-License-Identifier: MIT */
/* run: one judged run of a design, the one road from every face (batch
 * rows, --cases, --worst-case, --monte-carlo, calibration, the report, the
 * screen) to the model:
 *
 *   - the quantities of a run (deployment time, latch speed, ...), in SI;
 *   - the design's requirements (the settings table's "requirements" group)
 *     judged on a run: limit, value, signed margin, relative margin, pass;
 *   - run_design: the model's run ("auto" falls back inside model_run),
 *     the design's motorisation margins (margin.h) and its requirements;
 *   - the warnings of a run and the design's warnings and notes, assembled
 *     once (run_design_notes; with the margins, once per design:
 *     run_design_info) and listed for a judged run by one function
 *     (run_result_texts), so that every face shows the same ones;
 *   - the family with traces for the screen (run_family).
 *
 * Above the model and the design, below the study (sweeps, solve, window)
 * and the faces.  It knows nothing about output formats.
 *
 * Threads: run_design, run_judge, run_warnings, run_warning_codes, run_warning_what,
 * run_design_notes, run_design_info_make and run_result_texts are reentrant:
 * the Monte Carlo's and the worst case's workers and the screen's jobs call
 * them at once, each on a design of its own.  run_family runs its cases on
 * threads of its own (up to 4, one of them the caller's, each with the
 * caller's stop hook); its answer is the one-thread loop's.
 */
#ifndef DEPLOYSIM_RUN_H
#define DEPLOYSIM_RUN_H

#include <stddef.h>
#include "design.h"
#include "diag.h"
#include "margin.h"
#include "model.h"
#include "units.h"

/* ---- quantities of a run ------------------------------------------------- */

typedef enum run_quantity {
    RUN_Q_DEPLOY_TIME,   /* s, deploy_time_s                                */
    RUN_Q_LATCH_SPEED,   /* rad/s, latch_speed_deg_s                        */
    RUN_Q_LATCH_ENERGY,  /* J, latch_kinetic_energy_j                       */
    RUN_Q_PEAK_CURRENT,  /* A, peak_current_a                               */
    RUN_Q_PEAK_SPEED,    /* rad/s, peak_speed_deg_s                         */
    RUN_Q_MOTOR_MARGIN,  /* 1, the smaller of the two motorisation margins
                              (margin.h: ECSS-E-ST-33-01C, NASA-STD-5017B)  */
    RUN_Q_LATCH_TORQUE,  /* N m, latch_peak_torque_nm (compliant latch)     */
    RUN_Q_GEAR_TORQUE,   /* N m, gear_peak_torque_nm (compliant latch)      */
    RUN_Q_LATCH_REBOUND, /* rad, latch_rebound_deg (compliant latch)        */
    RUN_Q_COUNT
} run_quantity;

/* "deploy_time", "latch_speed", "latch_energy", "peak_current", "peak_speed",
 * "motorisation_margin", "latch_torque", "gear_torque", "latch_rebound":
 * what --solve takes (the man page and the completion list them from here). */
const char *run_quantity_name(run_quantity q);
int run_quantity_parse(const char *name, run_quantity *q);
units_dim run_quantity_dim(run_quantity q);
/* The unit people read it in ("s", "deg/s", "mJ", "A") and its SI factor. */
const char *run_quantity_unit(run_quantity q, double *si_per_unit);

/* The quantity's SI value in run R of a design whose motorisation margins
 * are M (margin_from_design; they are the design's, not the run's: NULL
 * makes RUN_Q_MOTOR_MARGIN NaN); NaN where it is undefined (see above). */
/* Whether R's compliant latch was reached: a contact with the stop or the
 * pawl (its peak torque above 0).  A compliant latch never reached (the
 * panel rests first) has no peak torque, rebound, impacts or settle time:
 * the outputs give null, not 0. */
int run_latch_reached(const model_result *r);

double run_quantity_value(const model_result *r, const margin_report *m, run_quantity q);

/* ---- requirements --------------------------------------------------------- */

/* One requirement of the design, judged on one run.  margin is signed, in
 * the limit's (SI) unit: limit - value for a maximum, value - limit for a
 * minimum; margin_rel = margin / |limit| (margin itself when the limit is
 * 0).  pass: margin >= 0.  A value that is undefined (no latch) gives NaN
 * margins and a fail. */
typedef struct run_req {
    const char *name;       /* "deploy_time_max" (the settings key's name)  */
    settings_id key;        /* S_REQ_TIME_MAX                               */
    run_quantity q;
    int is_min;             /* 1: a lower bound (deploy_time_min)            */
    double limit, value, margin, margin_rel;
    int pass;
} run_req;

#define RUN_REQ_MAX 12

typedef struct run_reqs {
    size_t n;                    /* requirements set in the design          */
    run_req r[RUN_REQ_MAX];
    int all_pass;                /* 1 when n == 0                            */
    double min_margin;           /* smallest margin_rel, a failure without a
                                    margin counting as -1; +inf when n == 0  */
} run_reqs;

/* How many requirements D sets. */
size_t run_requirements_count(const design *d);

/* The place of requirement KEY in the order run_requirements_eval judges
 * them (the settings table's), or -1 when KEY is no requirement. */
int run_requirement_rank(settings_id key);

/* The quantity requirement KEY bounds (deploy_time_max: RUN_Q_DEPLOY_TIME),
 * or RUN_Q_COUNT when KEY is no requirement. */
run_quantity run_requirement_quantity(settings_id key);

/* The requirements D sets, in judging order (name, key, limit), judged on
 * no run: their values are NaN and they fail. */
void run_requirements_list(const design *d, run_reqs *out);

/* Judge run R of design D, whose motorisation margins are M (NULL: none,
 * and a motorisation_margin_min fails), against D's requirements. */
void run_requirements_eval(const design *d, const model_result *r, const margin_report *m, run_reqs *out);

/* ---- one judged run ---------------------------------------------------------- */

/* The model's result with what the design says of it: its motorisation
 * margins (they do not depend on R_ext) and its requirements judged. */
typedef struct run_result {
    model_result model;
    margin_report margins;
    run_reqs reqs;
    unsigned warned;             /* its run warnings' codes, as
                                    run_warning_codes gives them           */
} run_result;

/* Run design D at R_EXT with model KIND (MODEL_AUTO: simulation.model),
 * sampling every DT into SAMPLE (NULL: none; see model_run), and judge it.
 * DS_OK, DS_ERR_SOLVER with the solver's message, or the error of a design
 * that cannot run (DS_ERR_INPUT) or of SAMPLE (DS_ERR_NOMEM). */
ds_status run_design_at(const design *d, double r_ext, model_kind kind, double dt,
                        model_sample_fn sample, void *user, run_result *out, diag *e);

/* The same, with D's motorisation margins given (MARGINS: margin_from_design
 * of D, or NULL to compute them): they do not depend on R_ext, so a caller
 * that runs one design at many R_ext computes them once. */
ds_status run_design_at_margins(const design *d, double r_ext, model_kind kind, double dt, model_sample_fn sample,
                                void *user, const margin_report *margins, run_result *out, diag *e);

/* Run design D as it is: its own R_ext and model, no trajectory. */
ds_status run_design(const design *d, run_result *out, diag *e);

/* Judge OUT->model, a run of design D: its motorisation margins (MARGINS,
 * D's margin_from_design, or NULL to compute them), its requirements and
 * its warning codes.  The one place a run is judged: run_design's runs,
 * run_family's and a run the worst case's memo gives back. */
void run_judge(const design *d, const margin_report *margins, run_result *out);

/* ---- warnings and notes ------------------------------------------------------- */

/* Warnings that belong to one run (besides the design's): a run the full
 * model could not finish (the reduced model's result), an energy balance
 * that does not close, a run that did not deploy. */
void run_warnings(const model_result *r, diag_warnings *w);

/* The codes of the warnings run_warnings gives R, without their texts:
 * bit (code - DIAG_W_RUN_FIRST) for each code of DIAG_W_RUN_FIRST ..
 * DIAG_W_RUN_LAST (the Monte Carlo counts them per sample and writes no
 * text a run will not print). */
unsigned run_warning_codes(const model_result *r);

/* What a run warning of CODE says of any run ("the panel does not latch"),
 * for a count of runs that have it. */
const char *run_warning_what(diag_warning_code code);

/* The design's own warnings (the physics checks, then the motorisation
 * margins below their requirement) into WARNINGS and its notes (presets,
 * derived values, then the margins) into NOTES, appended; either may be
 * NULL.  Every face takes a design's warnings and notes from here. */
void run_design_notes(const design *d, diag_warnings *warnings, diag_warnings *notes);

/* ---- what a design says of itself, once per design --------------------------- */

/* The part of a judged run that is its design's, not its run's: the
 * motorisation margins (they do not depend on R_ext) and the design's
 * warnings and notes (run_design_notes').  Made once per design by
 * run_design_info_make, never in a hot loop (it assembles text): a face
 * that prints a design's runs makes it once and lists each run with
 * run_result_texts.  About 11 KiB: not for a worker's stack in a loop. */
typedef struct run_design_info {
    margin_report margins;       /* margin_from_design                       */
    diag_warnings warnings;      /* the design's warnings                    */
    diag_warnings notes;         /* the design's notes                       */
} run_design_info;

/* INFO of design D (reentrant: a worker may make one for its own design);
 * MARGINS: D's margin_from_design when the caller has them (a run of D
 * judged them), or NULL to compute them. */
void run_design_info_make(const design *d, const margin_report *margins, run_design_info *info);

/* The one list of a judged run's texts, appended: the design's warnings
 * (INFO's) into DESIGN_W, the run's (run_warnings of RR's model, only
 * those its warned codes name) into RUN_W, the design's notes into NOTES.
 * INFO or RR NULL: their parts are left out; any list NULL: not filled.
 * Every face lists a run's warnings and notes here. */
void run_result_texts(const run_design_info *info, const run_result *rr, diag_warnings *design_w,
                      diag_warnings *run_w, diag_warnings *notes);

/* ---- the warnings and notes of many rows ------------------------------------- */

/* A face whose rows run different designs (a sweep of a key other than
 * R_ext, --solve or --design-window on such a key, --cases, the worst
 * cases) judges each row on its own design (run_design_notes of the row's
 * design) and, where it prints the texts once at the end (the text
 * format), gathers them here: each distinct text once, with the number of
 * rows that have it and the context of the first ("case cold",
 * "panel.harness_torque = 0.05 N m"). */
#define RUN_TEXTS_MAX 64
typedef struct run_text {
    char msg[320];
    char ctx[160];      /* the first row's context                        */
    size_t rows;        /* how many rows have it                          */
    diag_warning_code code;   /* the first row's warning's code          */
    int keys[DIAG_WARN_KEYS + 1]; /* and its settings, ended by -1        */
} run_text;

typedef struct run_texts {
    size_t n, rows;     /* distinct texts; rows added                     */
    size_t dropped;     /* distinct texts beyond RUN_TEXTS_MAX            */
    run_text t[RUN_TEXTS_MAX];
} run_texts;

/* Add one row's texts W, its context CTX. */
void run_texts_add(run_texts *acc, const diag_warnings *w, const char *ctx);

/* The gathered texts into OUT (appended): a text every row has as it is,
 * any other after its first row's context, with "(and N more rows)". */
void run_texts_list(const run_texts *acc, diag_warnings *out);

/* ---- the family with traces (the screen's rerun) ------------------------------- */

/* A sampled trajectory, SI units, n samples; run_family keeps at most
 * RUN_TRACE_MAX of them, thinning the grid as a run grows longer. */
#define RUN_TRACE_MAX 4096
typedef struct run_trace {
    double *t, *theta, *omega, *current;
    size_t n, cap;
} run_trace;

void run_trace_free(run_trace *tr);

/* One run of a family: the design at one R_ext. */
typedef struct run_case {
    double r_ext;                 /* in: ohm                                  */
    ds_status status;             /* out: DS_OK or DS_ERR_SOLVER              */
    char error[256];              /* out: the solver's message when failed    */
    /* out: the judged run (DS_OK; on a failure its model is what the
     * solver left, its margins the design's): the model's result, the
     * design's motorisation margins (computed once for the family), its
     * requirements and warning codes (run_judge's) */
    run_result run;
    diag_warnings warnings;       /* out: the run's warnings, run_warnings'
                                     (DS_OK only)                            */
    run_trace trace;            /* out: samples every dt (reused buffers)   */
} run_case;

/* Run design D once per case (the interactive screen's rerun: the current
 * design and its family in one call), each judged as run_design judges a
 * run: the design's motorisation margins (computed once), its requirements
 * and the run's warnings, so that the screen judges nothing itself.
 * A solver failure is recorded in the case, not returned; the return is
 * DS_ERR_INPUT/NOMEM for a design that cannot run at all, and
 * DS_ERR_INTERRUPTED for a run the thread's stop hook stopped
 * (model_stop_set): the cases after it are not run.  The cases run on
 * threads (at most 4, the CPUs'), each case's result the same as on one.
 * BASE: D's parameters (model_params_from_design at any R_ext, MODEL_AUTO),
 * from which each case's are derived (model_params_at_rext), so that the
 * design is read once for the family; NULL: read here, once. */
ds_status run_family(const design *d, const model_params *base, run_case *cases, size_t n, double dt,
                     diag *e);

#endif
