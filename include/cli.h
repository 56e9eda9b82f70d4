/* SPDX-License-Identifier: MIT */
/* cli: the command line: the one option parser (getopt_long: whole option
 * names, "--opt value" or "--opt=value", "--" ends the options, a value
 * option given twice is an error unless it is repeatable) with every rule
 * between options, the default design's location, and loading the design
 * the options name (file, then --set, then --model).  The faces that run
 * the options are declared in batch.h and ui.h. */
#ifndef DEPLOYSIM_CLI_H
#define DEPLOYSIM_CLI_H

#include <stdio.h>
#include "design.h"
#include "diag.h"

/* the option values of the study's types (study.h), held by cli_parse's
 * allocations (cli_free) */
struct study_range;
struct study_target;

#define CLI_MAX_SETS 64
#define CLI_MAX_MEASURED 64
/* the most --rext values of --calibrate, --plot or --report */
#define CLI_MAX_FAMILY_REXT 64
#define CLI_MAX_SWEEPS 2

typedef struct cli_options {
    int batch;                     /* --batch, or implied by --calibrate,
                                      --plot and --report                    */
    const char *design_path;       /* DESIGN.cfg, or NULL for the default    */
    struct study_range *rext;      /* --rext LIST|RANGE, ohm                 */
    size_t n_rext;                 /* rext->n, 0 without --rext              */
    struct study_range *sweep;     /* [CLI_MAX_SWEEPS]: --sweep KEY=RANGE, in order */
    settings_id sweep_key[CLI_MAX_SWEEPS];
    size_t n_sweeps;
    int solve;                     /* --solve TARGET                         */
    struct study_target *target;
    int design_window;             /* --design-window                        */
    int has_for;                   /* --for KEY (default R_ext)              */
    settings_id for_key;
    int has_within;                /* --within FROM:TO, SI                   */
    double within_from, within_to;
    int cases;                     /* --cases: nominal and every case        */
    const char *case_name;         /* --case NAME                            */
    int worst_case;                /* --worst-case                           */
    int monte_carlo;               /* --monte-carlo N                        */
    unsigned long long mc_samples;
    unsigned long long seed;       /* --seed S (default 1)                   */
    unsigned threads;              /* --threads T (default: online CPUs)     */
    const char *samples_out;       /* --samples-out FILE                     */
    int has_range;                 /* --sample-range FROM:TO                 */
    unsigned long long range_from, range_to;
    const char *summarize[CLI_MAX_SETS]; /* --summarize FILE...              */
    size_t n_summarize;
    const char *sets[CLI_MAX_SETS];/* --set KEY=VALUE, in order              */
    size_t n_sets;
    const char *model;             /* --model auto|full|reduced, or NULL     */
    const char *solver;            /* --solver auto|exact|dp45|rodas4, or NULL */
    int format;                    /* --format: a report_format (report.h)   */
    const char *trajectory;        /* --trajectory FILE                      */
    double trajectory_dt;          /* --trajectory-dt SECONDS (0.01)         */
    int has_trajectory_dt;         /* --trajectory-dt was given              */
    const char *export_path;       /* --export FILE                          */
    int force;                     /* --force                                */
    int ascii;                     /* --ascii: no UTF-8 glyphs on screen     */
    int quiet;                     /* --quiet: no notes, no progress line    */
    int help, version;
    int man_files, man_keys;       /* --print-man-files/-keys (the build) */
    int man_quantities;            /* --print-man-quantities (the build)   */
    int list_presets;              /* --list-presets [KIND]                */
    int list_kind;                 /* a preset_kind, or -1 for all         */
    int list_cases;                /* --list-cases: the design's case names */
    /* calibration (src/batch_calib.c), --plot, --report (src/batch_files.c) */
    const char *calibrate;         /* --calibrate KEY[,KEY]                */
    const char *measured[CLI_MAX_MEASURED];   /* --measured SPEC, in order */
    size_t n_measured;
    const char *measured_traj[CLI_MAX_MEASURED]; /* --measured-trajectory  */
    size_t n_measured_traj;
    int select;                    /* --select: the hardware trade         */
    const char *motors, *gearheads;/* --motors GLOB, --gearheads GLOB      */
    const char *rank;              /* --rank window|margin|gear_torque|mass */
    unsigned long long pick;       /* --pick N (1..), 0 without            */
    const char *plot_path;         /* --plot FILE.svg                      */
    const char *report_path;       /* --report FILE.md                     */
    int sensitivity;               /* --sensitivity (or --sensitivity-all)  */
    int sensitivity_all;           /* --sensitivity-all X%: every numeric key */
    double sens_fraction;          /* its X / 100                           */
} cli_options;

/* Parse ARGV.  Errors are usage errors (DS_ERR_INPUT) with a message.
 * cli_free releases the ranges and the target (also after a failed
 * parse). */
ds_status cli_parse(int argc, char **argv, cli_options *o, diag *e);
void cli_free(cli_options *o);

void cli_usage(FILE *out);

/* The man page's list of the --solve quantities (run.h's table), one a
 * line as "\fBNAME\fP (UNIT or SI_UNIT)," (man/gen.sh puts it under
 * --solve; completion/gen.sh reads the names and units from it). */
void cli_write_man_quantities(FILE *out);

/* Load the design the options name, apply --set and --model, validate. */
ds_status cli_load_design(const cli_options *o, design *d, diag *e);

#endif
