/* SPDX-License-Identifier: MIT */
/* cli: command-line parsing and design loading (see include/cli.h). */
#include "cli.h"

#include <errno.h>
#include <getopt.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model.h"
#include "preset.h"
#include "report.h"
#include "study.h"
#include "units.h"
#include "design_read.h"
#include "select.h"

#ifndef DEPLOYSIM_BUG_REPORT
#define DEPLOYSIM_BUG_REPORT "the deploysim issue tracker"
#endif

void cli_usage(FILE *out)
{
    fputs("usage: deploysim [DESIGN.cfg] [--ascii] [--set KEY=VALUE]...\n"
          "       deploysim --batch [DESIGN.cfg] [--rext RANGE] [--sweep KEY=RANGE]...\n"
          "                 [--solve Q=VALUE | --design-window] [--for KEY] [--within FROM:TO]\n"
          "                 [--set KEY=VALUE]...\n"
          "                 [--model full|reduced|auto] [--solver auto|exact|dp45|rodas4]\n"
          "                 [--format text|json|csv] [--quiet]\n"
          "                 [--trajectory FILE [--trajectory-dt S]] [--export FILE [--force]]\n"
          "                 [--plot FILE.svg] [--report FILE.md]\n"
          "                 [--cases | --case NAME]\n"
          "       deploysim --batch [DESIGN.cfg] --worst-case [--case NAME] [--rext R] [--threads T]\n"
          "       deploysim --batch [DESIGN.cfg] --monte-carlo N [--seed S] [--threads T]\n"
          "                 [--sample-range FROM:TO] [--samples-out FILE] [--case NAME]\n"
          "       deploysim --batch --summarize FILE... [--format text|json|csv]\n"
          "       deploysim --batch [DESIGN.cfg] --sensitivity | --sensitivity-all X%% [--case NAME]\n"
          "                 [--plot FILE.svg]\n"
          "       deploysim --batch [DESIGN.cfg] --select [--motors GLOB] [--gearheads GLOB]\n"
          "                 [--rank window|margin|gear_torque|mass] [--pick N --export FILE]\n"
          "       deploysim --calibrate KEY[,KEY] --measured SPEC... [--measured-trajectory CSV]\n"
          "                 [--case NAME]\n"
          "       deploysim --list-presets [motor|gearhead|panel] [--format text|json]\n"
          "       deploysim --list-cases [DESIGN.cfg] [--set KEY=VALUE]... [--format text|json]\n"
          "       deploysim --help | --version\n"
          "\n"
          "Size a passive speed damper (a geared DC motor shorted through R_ext) for a\n"
          "spring-deployed panel.  Without --batch, opens the interactive what-if screen.\n"
          "\n"
          "  --batch            run without the screen and print results\n"
          "  --rext RANGE       external resistances in ohm, one run each: a list 0,10,20,30,50,\n"
          "                     from:to:step 0:100:0.5, or from:to*count 1:1000*40 (log-spaced)\n"
          "  --sweep KEY=RANGE  run over the values of any numeric key, a RANGE as for --rext with\n"
          "                     a unit after it: spring.stiffness=0.05:0.3:0.01N*m/rad (repeatable:\n"
          "                     a grid, with --rext too)\n"
          "  --solve Q=VALUE    the R_ext (or --for KEY) where a quantity reaches a target:\n"
          "                     deploy_time=8s, latch_speed=5deg/s, latch_energy=2mJ, peak_current=0.1A,\n"
          "                     peak_speed=40deg/s, motorisation_margin=1 (not over R_ext);\n"
          "                     with a compliant latch latch_torque=20Nm, gear_torque=2Nm,\n"
          "                     latch_rebound=0.5deg\n"
          "  --design-window    where along R_ext (or --for KEY) every requirement passes\n"
          "  --for KEY          the key --solve and --design-window vary (default R_ext)\n"
          "  --within FROM:TO   the range they search (default 0:10000 ohm for R_ext)\n"
          "                     Both print their \"resolution\": a feature (a failing band, a\n"
          "                     window, a root pair) narrower than it can be missed, nothing wider\n"
          , out);
    fputs("  --select           the hardware trade: every motor preset x gearhead preset (x ratio\n"
          "                     of its family) judged for the design's requirements: c0 = n^2 k_t\n"
          "                     k_e / R, unreachable at R_ext = 0, or the window over R_ext in\n"
          "                     every case, R_ext, worst case, lock-up gear torque, a verdict;\n"
          "                     with --report FILE.md the report gets a Hardware trade section\n"
          "  --motors GLOB      only the motor presets whose names match (--select)\n"
          "  --gearheads GLOB   only the gearhead presets whose names match (--select)\n"
          "  --rank window|margin|gear_torque|mass\n"
          "                     order of --select's rows after the verdict (default window)\n"
          "  --pick N           with --select --export FILE: write row N's design\n"
          , out);
    fputs("  --cases            run the nominal design and every named case (rows carry \"case\")\n"
          "  --case NAME        run the named case only\n"
          "  --worst-case       the tolerance corners (and cases) giving the longest and shortest\n"
          "                     deployment, highest latch speed and energy, largest peak current,\n"
          "                     and the worst for each requirement set (lowest_latch_speed, ...),\n"
          "                     checked inside the box (\"method\": corners, corners+interior, search)\n"
          "  --monte-carlo N    N samples within the tolerances: summary, deployed fraction, yield\n"
          "  --seed S           the samples' seed (default 1); --threads T (default: all CPUs)\n"
          "  --sample-range A:B run samples A..B-1 of the N only (split the work)\n"
          "  --samples-out FILE write one row per sample (for --summarize)\n"
          "  --summarize FILE.. the summary of the samples in the files of one N, seed\n"
          "  --sensitivity      what matters most: each toleranced key at the ends of its band,\n"
          "                     the others nominal: each quantity's low, high, swing and the\n"
          "                     elasticity d ln y/d ln x, sorted by swing; with --monte-carlo or\n"
          "                     --summarize: Spearman's rank correlations from the samples\n"
          "  --sensitivity-all X%%  the same for every numeric key of the design at +-X %%\n"
          "  --set KEY=VALUE    override a design value, with a unit as in files, e.g.\n"
          "                     --set spring.stiffness=\"0.075 N m/rad\" (repeatable)\n"
          "  --model M          auto (default), full (with L) or reduced (L -> 0)\n"
          "  --solver S         auto (default: exact; with air drag or gravity on a tilted\n"
          "                     hinge rodas4 for the full model, dp45 for the reduced),\n"
          "                     exact (closed form between events), dp45 (explicit RK45)\n"
          "                     or rodas4 (stiff)\n"
          "  --format F         text (default), json (one object per line) or csv; in text\n"
          "                     the table goes to stdout, notes and warnings to stderr\n"
          "                     (JSON and CSV rows carry them)\n"
          "  --quiet            no notes and no progress line on stderr (warnings stay)\n"
          "  --trajectory FILE  write r_ext_ohm,t_s,theta_deg,omega_deg_s,current_a samples\n"
          "  --trajectory-dt S  sample interval of the trajectory, seconds (default 0.01)\n"
          "  --export FILE      write the effective design as a design file (atomic)\n"
          "  --force            let --export and --trajectory overwrite an existing file\n"
          "  --calibrate KEYS   fit KEY[,KEY] to --measured values and trajectories\n"
          "  --measured SPEC    e.g. 'r_ext=50ohm,deploy_time=10s+-0.2s' (or latch_speed=...;\n"
          "                     +-SIGMA or ±SIGMA: the measurement's uncertainty, optional)\n"
          "  --measured-trajectory FILE  CSV with t_s,theta_deg[,r_ext_ohm] and a header\n"
          "  --plot FILE.svg    draw theta(t) and omega(t) of the family as SVG (with\n"
          "                     --sensitivity: the tornado chart of the deployment time)\n"
          "  --report FILE.md   write a Markdown design report with its plots beside it\n"
          "  --ascii            draw the screen with ASCII only\n"
          "  --list-presets [K] list the vendor presets (motor, gearhead, panel) on the\n"
          "                     search path; a design names one as motor = \"NAME\";\n"
          "  --list-cases       the design's case names, one a line (json: with what each sets)\n"
          "\n"
          "Exit status: 0 success (a panel that does not deploy is a result), 1 solver\n"
          "failure, 2 bad usage or bad input, 130 stopped by Ctrl-C.  See deploysim(1).\n"
          "\n"
          "Report bugs to: " DEPLOYSIM_BUG_REPORT "\n", out);
}

void cli_write_man_quantities(FILE *out)
{
    for (int q = 0; q < RUN_Q_COUNT; q++) {
        const char *unit = run_quantity_unit((run_quantity)q, NULL);
        const char *si = units_si_name(run_quantity_dim((run_quantity)q));
        fprintf(out, "\\fB%s\\fP (", run_quantity_name((run_quantity)q));
        if (!unit[0])
            fputs("no unit", out);
        else if (strcmp(unit, si) == 0)
            fprintf(out, "in %s", unit);
        else
            fprintf(out, "in %s or %s", unit, si);
        fprintf(out, ")%s\n", q + 1 < RUN_Q_COUNT ? "," : ".");
    }
}

static ds_status parse_rext(const char *list, cli_options *o, diag *e)
{
    char err[1024];
    study_range_free(o->rext);
    o->n_rext = 0;
    if (study_range_parse(list, DIM_RESISTANCE, o->rext, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--rext %s", err);
    if (study_range_check(o->rext, S_CIRCUIT_REXT, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--rext %s: %s", list, err);
    o->n_rext = o->rext->n;
    return DS_OK;
}

/* --list-presets [KIND] [DESIGN] takes a kind and a design file (whose
 * folder is searched first) and prints text or JSON: anything else is
 * refused before anything is listed. */
static ds_status check_list_presets(const cli_options *o, diag *e)
{
    if (!o->list_presets)
        return DS_OK;
    if (o->design_path && access(o->design_path, F_OK) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--list-presets: \"%s\": not a kind (motor, gearhead, panel) "
                         "nor a design file", o->design_path);
    if (o->format == REPORT_CSV)
        return diag_fail(e, DS_ERR_INPUT, "--list-presets: --format csv is not supported (text or json)");
    return DS_OK;
}

/* --list-cases [DESIGN] prints text or JSON, and is no run: one listing
 * at a time. */
static ds_status check_list_cases(const cli_options *o, diag *e)
{
    if (!o->list_cases)
        return DS_OK;
    if (o->list_presets)
        return diag_fail(e, DS_ERR_INPUT, "--list-cases and --list-presets: one at a time");
    if (o->format == REPORT_CSV)
        return diag_fail(e, DS_ERR_INPUT, "--list-cases: --format csv is not supported (text or json)");
    return DS_OK;
}

/* A numeric key for --sweep and --for. */
static ds_status numeric_key(const char *opt, const char *key, settings_id *id, diag *e)
{
    int k = settings_find_dotted(key);
    if (k == SETTINGS_NONE) {
        const char *sug = settings_suggest(NULL, key);
        if (sug && strchr(sug, '.'))
            return diag_fail(e, DS_ERR_INPUT, "%s %s: unknown key (did you mean %s?)", opt, key, sug);
        return diag_fail(e, DS_ERR_INPUT, "%s %s: unknown key (keys are group.key, e.g. spring.stiffness)",
                         opt, key);
    }
    if (settings_table[k].type != SET_REAL)
        return diag_fail(e, DS_ERR_INPUT, "%s %s: not a numeric key", opt, key);
    *id = (settings_id)k;
    return DS_OK;
}

static ds_status parse_sweep(const char *arg, cli_options *o, diag *e)
{
    char key[128], err[1024];
    const char *eq = strchr(arg, '=');
    if (!eq || (size_t)(eq - arg) >= sizeof key)
        return diag_fail(e, DS_ERR_INPUT, "--sweep %s: expected KEY=RANGE, e.g. "
                         "--sweep spring.stiffness=0.05:0.3:0.01N*m/rad", arg);
    if (o->n_sweeps >= CLI_MAX_SWEEPS)
        return diag_fail(e, DS_ERR_INPUT, "--sweep: at most %d (with --rext, a grid of three keys)",
                         CLI_MAX_SWEEPS);
    snprintf(key, sizeof key, "%.*s", (int)(eq - arg), arg);
    settings_id id;
    ds_status s = numeric_key("--sweep", key, &id, e);
    if (s != DS_OK)
        return s;
    for (size_t k = 0; k < o->n_sweeps; k++)
        if (o->sweep_key[k] == id)
            return diag_fail(e, DS_ERR_INPUT, "--sweep %s: the key is swept twice", key);
    study_range *r = &o->sweep[o->n_sweeps];
    if (study_range_parse(eq + 1, settings_table[id].dim, r, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--sweep %s: %s", key, err);
    o->sweep_key[o->n_sweeps++] = id;
    if (study_range_check(r, id, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--sweep %s: %s", arg, err);
    return DS_OK;
}

/* --within FROM:TO in the unit of KEY (a unit after TO applies to both). */
static ds_status parse_within(const char *text, settings_id key, cli_options *o, diag *e)
{
    char buf[512], err[1024];
    study_range r;
    /* as a two-value list: "FROM:TO [unit]" -> "FROM,TO [unit]" */
    if (strlen(text) >= sizeof buf || !strchr(text, ':') || strchr(text, ','))
        return diag_fail(e, DS_ERR_INPUT, "--within %s: expected FROM:TO, e.g. --within 0:200", text);
    snprintf(buf, sizeof buf, "%s", text);
    *strchr(buf, ':') = ',';
    if (strchr(buf, ':'))
        return diag_fail(e, DS_ERR_INPUT, "--within %s: expected FROM:TO, e.g. --within 0:200", text);
    if (study_range_parse(buf, settings_table[key].dim, &r, err, sizeof err) != 0) {
        /* the reason without the rewritten text it quotes first */
        const char *why = strstr(err, "\": ");
        return diag_fail(e, DS_ERR_INPUT, "--within %s: %s", text, why ? why + 3 : err);
    }
    o->within_from = r.list[0];
    o->within_to = r.list[1];
    ds_status s = DS_OK;
    if (!(o->within_from < o->within_to))
        s = diag_fail(e, DS_ERR_INPUT, "--within %s: FROM must be below TO", text);
    else if (study_range_check(&r, key, err, sizeof err) != 0)
        s = diag_fail(e, DS_ERR_INPUT, "--within %s: %s", text, err);
    study_range_free(&r);
    o->has_within = 1;
    return s;
}

/* A whole number in [LO, HI] for option OPT. */
static ds_status parse_count(const char *opt, const char *v, unsigned long long lo, unsigned long long hi,
                             unsigned long long *out, diag *e)
{
    char *end;
    errno = 0;
    if (!(*v >= '0' && *v <= '9'))
        return diag_fail(e, DS_ERR_INPUT, "%s %s: expected a whole number", opt, v);
    unsigned long long x = strtoull(v, &end, 10);
    if (errno || *end != '\0')
        return diag_fail(e, DS_ERR_INPUT, "%s %s: expected a whole number", opt, v);
    if (x < lo || x > hi)
        return diag_fail(e, DS_ERR_INPUT, "%s %s: out of range [%llu, %llu]", opt, v, lo, hi);
    *out = x;
    return DS_OK;
}

void cli_free(cli_options *o)
{
    if (o->rext)
        study_range_free(o->rext);
    for (size_t k = 0; o->sweep && k < CLI_MAX_SWEEPS; k++)
        study_range_free(&o->sweep[k]);
    free(o->rext);
    free(o->sweep);
    free(o->target);
    o->rext = o->sweep = NULL;
    o->target = NULL;
}

/* The options, for getopt_long.  Each takes its whole name (no
 * abbreviations) and a value as "--opt value" or "--opt=value"; "--" ends
 * the options.  The ones marked ONCE take one value: a second is an error,
 * not a silent replacement. */
enum {
    OPT_BATCH = 256, OPT_VERSION, OPT_LIST_PRESETS, OPT_LIST_CASES, OPT_MAN_FILES, OPT_MAN_KEYS,
    OPT_MAN_QUANTITIES, OPT_FORCE, OPT_ASCII, OPT_QUIET,
    OPT_REXT, OPT_SWEEP, OPT_SOLVE, OPT_DESIGN_WINDOW, OPT_FOR, OPT_WITHIN, OPT_CASES, OPT_CASE,
    OPT_WORST_CASE, OPT_MONTE_CARLO, OPT_SEED, OPT_THREADS, OPT_SAMPLES_OUT, OPT_SAMPLE_RANGE,
    OPT_SUMMARIZE, OPT_SET, OPT_MODEL, OPT_SOLVER, OPT_FORMAT, OPT_TRAJECTORY_DT, OPT_TRAJECTORY,
    OPT_EXPORT, OPT_CALIBRATE, OPT_MEASURED, OPT_MEASURED_TRAJ, OPT_PLOT, OPT_REPORT, OPT_SENSITIVITY,
    OPT_SENSITIVITY_ALL, OPT_SELECT, OPT_MOTORS, OPT_GEARHEADS, OPT_RANK, OPT_PICK, OPT_END
};

static const struct option long_options[] = {
    { "batch", no_argument, NULL, OPT_BATCH },
    { "help", no_argument, NULL, 'h' },
    { "version", no_argument, NULL, OPT_VERSION },
    { "list-presets", no_argument, NULL, OPT_LIST_PRESETS },
    { "print-man-files", no_argument, NULL, OPT_MAN_FILES },
    { "print-man-keys", no_argument, NULL, OPT_MAN_KEYS },
    { "print-man-quantities", no_argument, NULL, OPT_MAN_QUANTITIES },
    { "list-cases", no_argument, NULL, OPT_LIST_CASES },
    { "force", no_argument, NULL, OPT_FORCE },
    { "ascii", no_argument, NULL, OPT_ASCII },
    { "quiet", no_argument, NULL, OPT_QUIET },
    { "rext", required_argument, NULL, OPT_REXT },
    { "sweep", required_argument, NULL, OPT_SWEEP },
    { "solve", required_argument, NULL, OPT_SOLVE },
    { "design-window", no_argument, NULL, OPT_DESIGN_WINDOW },
    { "for", required_argument, NULL, OPT_FOR },
    { "within", required_argument, NULL, OPT_WITHIN },
    { "cases", no_argument, NULL, OPT_CASES },
    { "case", required_argument, NULL, OPT_CASE },
    { "worst-case", no_argument, NULL, OPT_WORST_CASE },
    { "monte-carlo", required_argument, NULL, OPT_MONTE_CARLO },
    { "seed", required_argument, NULL, OPT_SEED },
    { "threads", required_argument, NULL, OPT_THREADS },
    { "samples-out", required_argument, NULL, OPT_SAMPLES_OUT },
    { "sample-range", required_argument, NULL, OPT_SAMPLE_RANGE },
    { "summarize", no_argument, NULL, OPT_SUMMARIZE },
    { "set", required_argument, NULL, OPT_SET },
    { "model", required_argument, NULL, OPT_MODEL },
    { "solver", required_argument, NULL, OPT_SOLVER },
    { "format", required_argument, NULL, OPT_FORMAT },
    { "trajectory-dt", required_argument, NULL, OPT_TRAJECTORY_DT },
    { "trajectory", required_argument, NULL, OPT_TRAJECTORY },
    { "export", required_argument, NULL, OPT_EXPORT },
    { "calibrate", required_argument, NULL, OPT_CALIBRATE },
    { "measured", required_argument, NULL, OPT_MEASURED },
    { "measured-trajectory", required_argument, NULL, OPT_MEASURED_TRAJ },
    { "plot", required_argument, NULL, OPT_PLOT },
    { "report", required_argument, NULL, OPT_REPORT },
    { "sensitivity", no_argument, NULL, OPT_SENSITIVITY },
    { "sensitivity-all", required_argument, NULL, OPT_SENSITIVITY_ALL },
    { "select", no_argument, NULL, OPT_SELECT },
    { "motors", required_argument, NULL, OPT_MOTORS },
    { "gearheads", required_argument, NULL, OPT_GEARHEADS },
    { "rank", required_argument, NULL, OPT_RANK },
    { "pick", required_argument, NULL, OPT_PICK },
    { NULL, 0, NULL, 0 }
};

/* Options with a value that may be given more than once (in order). */
static int repeatable(int id)
{
    return id == OPT_SWEEP || id == OPT_SET || id == OPT_MEASURED || id == OPT_MEASURED_TRAJ;
}

static const char *option_name(int id)
{
    for (size_t k = 0; long_options[k].name; k++)
        if (long_options[k].val == id)
            return long_options[k].name;
    return "?";
}

/* The whole name, "--NAME" or "--NAME=...": getopt_long would also take
 * an unambiguous abbreviation, which the program never documented. */
static int whole_name(const char *arg, const char *name)
{
    size_t n = strlen(name);
    return arg[0] == '-' && arg[1] == '-' && strncmp(arg + 2, name, n) == 0 &&
           (arg[2 + n] == '\0' || arg[2 + n] == '=');
}

static ds_status positional(const char *a, cli_options *o, diag *e)
{
    if (o->design_path)
        return diag_fail(e, DS_ERR_INPUT, "one design file only (got %s and %s)", o->design_path, a);
    o->design_path = a;
    return DS_OK;
}

/* The options the screen cannot honour (it runs one design at one R_ext:
 * the studies are its keys, s = W C, and it writes no stream): given
 * without --batch they are refused, never ignored.  What the screen has
 * instead, or NULL. */
static const char *batch_only(int id)
{
    switch (id) {
    case OPT_SWEEP: return "s draws a sweep of R_ext";
    case OPT_SOLVE: return "= solves for a target";
    case OPT_DESIGN_WINDOW: case OPT_FOR: case OPT_WITHIN: return "s draws where every requirement passes";
    case OPT_CASES: return "C overlays the cases";
    case OPT_WORST_CASE: case OPT_MONTE_CARLO: case OPT_SEED: case OPT_THREADS: case OPT_SAMPLES_OUT:
    case OPT_SAMPLE_RANGE: return "W runs the worst case and a Monte Carlo";
    case OPT_SUMMARIZE: case OPT_FORMAT: case OPT_QUIET: case OPT_TRAJECTORY: case OPT_TRAJECTORY_DT:
    case OPT_FORCE: return "";
    case OPT_EXPORT: return "w writes the design";
    case OPT_SENSITIVITY: case OPT_SENSITIVITY_ALL: return "";
    case OPT_SELECT: case OPT_MOTORS: case OPT_GEARHEADS: case OPT_RANK: case OPT_PICK: return "";
    default: return NULL;
    }
}

/* --rank, --model, --solver, --format (option ID): one word of a list;
 * the format is kept parsed, the others as the words (the faces and the
 * design read them). */
static ds_status parse_choice(int id, const char *v, cli_options *o, diag *e)
{
    sel_rank r;
    model_kind k;
    model_solver sv;
    report_format f;
    if (id == OPT_FORMAT) {
        if (report_format_parse(v, &f) != 0)
            return diag_fail(e, DS_ERR_INPUT, "--format: \"%s\": expected text, json or csv", v);
        o->format = f;
        return DS_OK;
    }
    int bad = id == OPT_RANK ? sel_rank_parse(v, &r) : id == OPT_MODEL ? model_kind_parse(v, &k)
                                                                       : model_solver_parse(v, &sv);
    if (bad != 0)
        return diag_fail(e, DS_ERR_INPUT,
                         id == OPT_RANK ? "--rank %s: expected window, margin, gear_torque or mass"
                         : id == OPT_MODEL ? "--model: \"%s\": expected auto, full or reduced"
                                           : "--solver: \"%s\": expected auto, exact, dp45 or rodas4", v);
    *(id == OPT_RANK ? &o->rank : id == OPT_MODEL ? &o->model : &o->solver) = v;
    return DS_OK;
}

/* --sample-range FROM:TO */
static ds_status parse_sample_range(const char *v, cli_options *o, diag *e)
{
    char buf[64];
    const char *colon = strchr(v, ':');
    if (!colon || (size_t)(colon - v) >= sizeof buf)
        return diag_fail(e, DS_ERR_INPUT, "--sample-range %s: expected FROM:TO, e.g. 0:1000", v);
    snprintf(buf, sizeof buf, "%.*s", (int)(colon - v), v);
    if (parse_count("--sample-range", buf, 0, 100000000ull, &o->range_from, e) != DS_OK ||
        parse_count("--sample-range", colon + 1, 0, 100000000ull, &o->range_to, e) != DS_OK)
        return DS_ERR_INPUT;
    if (!(o->range_from < o->range_to))
        return diag_fail(e, DS_ERR_INPUT, "--sample-range %s: FROM must be below TO", v);
    o->has_range = 1;
    return DS_OK;
}

/* --trajectory-dt SECONDS */
static ds_status parse_trajectory_dt(const char *v, cli_options *o, diag *e)
{
    char err[256];
    if (units_parse(v, DIM_TIME, &o->trajectory_dt, err, sizeof err) != 0)
        return diag_fail(e, DS_ERR_INPUT, "--trajectory-dt: \"%s\": %s", v, err);
    if (!(o->trajectory_dt >= 1e-6 && o->trajectory_dt <= 1e3))
        return diag_fail(e, DS_ERR_INPUT, "--trajectory-dt: %g s is out of range [1e-6, 1000]",
                         o->trajectory_dt);
    o->has_trajectory_dt = 1;
    return DS_OK;
}

/* --sensitivity-all X%: "10%", "10 %", "2.5%": a percentage, the % sign
 * required. */
static ds_status parse_sensitivity_all(const char *v, cli_options *o, diag *e)
{
    char *end;
    double pct = strtod(v, &end);
    while (*end == ' ')
        end++;
    if (end == v || strcmp(end, "%") != 0 || !isfinite(pct))
        return diag_fail(e, DS_ERR_INPUT, "--sensitivity-all %s: expected a percentage, e.g. 10%%", v);
    if (!(pct > 0 && pct < 100))
        return diag_fail(e, DS_ERR_INPUT, "--sensitivity-all %s: the move must be above 0 and below 100 %%", v);
    o->sensitivity = o->sensitivity_all = 1;
    o->sens_fraction = pct / 100.0;
    return DS_OK;
}

/* One option ID with value V (NULL for a flag); ARGV and NEXT for the ones
 * that take the words after them (--list-presets KIND, --summarize). */
static ds_status one_option(int id, const char *v, int argc, char **argv, int *next, cli_options *o,
                            const char **within, diag *e)
{
    ds_status s = DS_OK;
    switch (id) {
    case OPT_BATCH: o->batch = 1; break;
    case 'h': o->help = 1; break;
    case OPT_VERSION: o->version = 1; break;
    case OPT_LIST_PRESETS: {
        preset_kind k;
        o->list_presets = 1;
        if (*next < argc && preset_kind_parse(argv[*next], &k) == 0) {
            o->list_kind = (int)k;
            ++*next;
        }
        break;
    }
    case OPT_MAN_FILES: o->man_files = 1; break;
    case OPT_MAN_KEYS: o->man_keys = 1; break;
    case OPT_MAN_QUANTITIES: o->man_quantities = 1; break;
    case OPT_LIST_CASES: o->list_cases = 1; break;
    case OPT_FORCE: o->force = 1; break;
    case OPT_ASCII: o->ascii = 1; break;
    case OPT_QUIET: o->quiet = 1; break;
    case OPT_REXT: s = parse_rext(v, o, e); break;
    case OPT_SWEEP: s = parse_sweep(v, o, e); break;
    case OPT_SOLVE: {
        char err[512];
        if (study_target_parse(v, o->target, err, sizeof err) != 0)
            return diag_fail(e, DS_ERR_INPUT, "--solve %s", err);
        o->solve = 1;
        break;
    }
    case OPT_DESIGN_WINDOW: o->design_window = 1; break;
    case OPT_SELECT: o->select = 1; break;
    case OPT_MOTORS: o->motors = v; break;
    case OPT_GEARHEADS: o->gearheads = v; break;
    case OPT_RANK: s = parse_choice(id, v, o, e); break;
    case OPT_PICK:
        if (parse_count("--pick", v, 1, 1000000ull, &o->pick, e) != DS_OK)
            return DS_ERR_INPUT;
        break;
    case OPT_FOR:
        if ((s = numeric_key("--for", v, &o->for_key, e)) == DS_OK)
            o->has_for = 1;
        break;
    case OPT_WITHIN: *within = v; break;
    case OPT_CASES: o->cases = 1; break;
    case OPT_CASE: o->case_name = v; break;
    case OPT_WORST_CASE: o->worst_case = 1; break;
    case OPT_MONTE_CARLO:
        if (parse_count("--monte-carlo", v, 1, 100000000ull, &o->mc_samples, e) != DS_OK)
            return DS_ERR_INPUT;
        o->monte_carlo = 1;
        break;
    case OPT_SEED:
        if (parse_count("--seed", v, 0, ~0ull, &o->seed, e) != DS_OK)
            return DS_ERR_INPUT;
        break;
    case OPT_THREADS: {
        unsigned long long t;
        if (parse_count("--threads", v, 1, 64, &t, e) != DS_OK)
            return DS_ERR_INPUT;
        o->threads = (unsigned)t;
        break;
    }
    case OPT_SAMPLES_OUT: o->samples_out = v; break;
    case OPT_SAMPLE_RANGE: s = parse_sample_range(v, o, e); break;
    case OPT_SUMMARIZE:
        while (*next < argc && argv[*next][0] != '-') {
            if (o->n_summarize >= CLI_MAX_SETS)
                return diag_fail(e, DS_ERR_INPUT, "--summarize: at most %d files", CLI_MAX_SETS);
            o->summarize[o->n_summarize++] = argv[(*next)++];
        }
        if (o->n_summarize == 0)
            return diag_fail(e, DS_ERR_INPUT, "--summarize needs one or more sample files");
        break;
    case OPT_SET:
        if (o->n_sets >= CLI_MAX_SETS)
            return diag_fail(e, DS_ERR_INPUT, "--set: at most %d", CLI_MAX_SETS);
        o->sets[o->n_sets++] = v;
        break;
    case OPT_MODEL: case OPT_SOLVER: case OPT_FORMAT: s = parse_choice(id, v, o, e); break;
    case OPT_TRAJECTORY_DT: s = parse_trajectory_dt(v, o, e); break;
    case OPT_TRAJECTORY: o->trajectory = v; break;
    case OPT_EXPORT: o->export_path = v; break;
    case OPT_CALIBRATE: o->calibrate = v; break;
    case OPT_MEASURED:
        if (o->n_measured >= CLI_MAX_MEASURED)
            return diag_fail(e, DS_ERR_INPUT, "--measured: at most %d", CLI_MAX_MEASURED);
        o->measured[o->n_measured++] = v;
        break;
    case OPT_MEASURED_TRAJ:
        if (o->n_measured_traj >= CLI_MAX_MEASURED)
            return diag_fail(e, DS_ERR_INPUT, "--measured-trajectory: at most %d", CLI_MAX_MEASURED);
        o->measured_traj[o->n_measured_traj++] = v;
        break;
    case OPT_PLOT: o->plot_path = v; break;
    case OPT_REPORT: o->report_path = v; break;
    case OPT_SENSITIVITY: o->sensitivity = 1; break;
    case OPT_SENSITIVITY_ALL: s = parse_sensitivity_all(v, o, e); break;
    default: break;
    }
    return s;
}

/* Rules between the modes of a run, once every option is read. */
static ds_status check_modes(const cli_options *o, diag *e)
{
    int modes = o->cases + o->worst_case + o->monte_carlo + (o->n_summarize > 0) + o->solve +
                o->design_window + (o->n_sweeps > 0);
    if (modes > 1)
        return diag_fail(e, DS_ERR_INPUT, "--cases, --worst-case, --monte-carlo, --summarize, --solve, "
                         "--design-window and --sweep: one at a time");
    if (o->sensitivity) {
        if (o->cases || o->worst_case || o->solve || o->design_window || o->n_sweeps > 0)
            return diag_fail(e, DS_ERR_INPUT, "--sensitivity: not with --cases, --worst-case, --solve, "
                             "--design-window or --sweep (one study at a time; --case NAME runs one case)");
        if (o->sensitivity_all && (o->monte_carlo || o->n_summarize))
            return diag_fail(e, DS_ERR_INPUT, "--sensitivity-all moves every key one at a time: not with "
                             "--monte-carlo or --summarize (their ranking is --sensitivity's, of the "
                             "toleranced keys)");
        if (o->n_rext > 1)
            return diag_fail(e, DS_ERR_INPUT, "--sensitivity runs one R_ext: give a single --rext value");
        if (o->export_path || o->trajectory || o->report_path || o->calibrate)
            return diag_fail(e, DS_ERR_INPUT, "--sensitivity: not with --export, --trajectory, --report or "
                             "--calibrate (--report draws the tornado chart itself when the design has "
                             "tolerances)");
        if (o->plot_path && (o->monte_carlo || o->n_summarize))
            return diag_fail(e, DS_ERR_INPUT, "--plot with --sensitivity draws the one-at-a-time tornado "
                             "chart: not with --monte-carlo or --summarize");
    }
    if (o->cases && o->case_name)
        return diag_fail(e, DS_ERR_INPUT, "--cases runs every case; --case NAME one: not both");
    if ((o->has_range || o->samples_out) && !o->monte_carlo)
        return diag_fail(e, DS_ERR_INPUT, "--sample-range and --samples-out go with --monte-carlo");
    if (o->threads && !o->monte_carlo && !o->select && !o->worst_case)
        return diag_fail(e, DS_ERR_INPUT, "--threads goes with --monte-carlo, --worst-case or --select");
    if (o->has_range && o->range_to > o->mc_samples)
        return diag_fail(e, DS_ERR_INPUT, "--sample-range %llu:%llu is beyond the %llu samples",
                         o->range_from, o->range_to, o->mc_samples);
    if ((o->monte_carlo || o->n_summarize) && o->n_rext > 1)
        return diag_fail(e, DS_ERR_INPUT, "--monte-carlo runs one R_ext: give a single --rext value");
    if (o->has_trajectory_dt && !o->trajectory)
        return diag_fail(e, DS_ERR_INPUT, "--trajectory-dt goes with --trajectory FILE (the samples' "
                         "spacing there): give both, or neither");
    if ((o->worst_case || o->monte_carlo || o->n_summarize || o->cases) && (o->export_path || o->trajectory))
        return diag_fail(e, DS_ERR_INPUT, "--export and --trajectory go with plain runs, not with "
                         "--cases, --worst-case, --monte-carlo or --summarize");
    return DS_OK;
}

/* The design answers' rules: calibration, --plot, --report. */
static ds_status check_answers(const cli_options *o, diag *e)
{
    if ((o->n_measured || o->n_measured_traj) && !o->calibrate)
        return diag_fail(e, DS_ERR_INPUT, "--measured and --measured-trajectory need --calibrate KEY");
    if (o->calibrate && !o->n_measured && !o->n_measured_traj)
        return diag_fail(e, DS_ERR_INPUT, "--calibrate %s: give the test data with --measured "
                         "'r_ext=50ohm,deploy_time=10s' or --measured-trajectory FILE.csv", o->calibrate);
    if (o->calibrate && o->trajectory)
        return diag_fail(e, DS_ERR_INPUT, "--trajectory is not written with --calibrate: run the "
                         "exported design (--export) with --trajectory");
    /* they run the design's own --rext family: refuse what they would ignore */
    if ((o->calibrate || o->plot_path || o->report_path) && (o->n_sweeps > 0 || o->solve || o->design_window))
        return diag_fail(e, DS_ERR_INPUT, "%s runs the design's own --rext family: not with --sweep, "
                         "--solve or --design-window",
                         o->calibrate ? "--calibrate" : o->plot_path ? "--plot" : "--report");
    if ((o->calibrate || o->plot_path || o->report_path) && o->n_rext > CLI_MAX_FAMILY_REXT)
        return diag_fail(e, DS_ERR_INPUT, "--rext: at most %d values with --calibrate, --plot or "
                         "--report (got %zu)", CLI_MAX_FAMILY_REXT, o->n_rext);
    /* --case NAME: the data come from that case's test (calib_fit_case) */
    if (o->calibrate && (o->cases || o->worst_case || o->monte_carlo || o->n_summarize))
        return diag_fail(e, DS_ERR_INPUT, "--calibrate fits the design itself and runs it at its --rext "
                         "family: not with %s (run the exported design, --export, with it)",
                         o->cases ? "--cases" : o->worst_case ? "--worst-case"
                         : o->monte_carlo ? "--monte-carlo" : "--summarize");
    if ((o->plot_path || o->report_path) && (o->worst_case || o->monte_carlo || o->n_summarize))
        return diag_fail(e, DS_ERR_INPUT, "%s draws the design's --rext family: not with %s",
                         o->plot_path ? "--plot" : "--report",
                         o->worst_case ? "--worst-case" : o->monte_carlo ? "--monte-carlo" : "--summarize");
    return DS_OK;
}

ds_status cli_parse(int argc, char **argv, cli_options *o, diag *e)
{
    const char *within = NULL;
    unsigned char seen[OPT_END - OPT_BATCH] = { 0 };
    int first_batch_only = 0; /* the first option only batch mode takes */
    memset(o, 0, sizeof *o);
    o->rext = calloc(1, sizeof *o->rext);
    o->sweep = calloc(CLI_MAX_SWEEPS, sizeof *o->sweep);
    o->target = calloc(1, sizeof *o->target);
    if (!o->rext || !o->sweep || !o->target)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    o->trajectory_dt = 0.01;
    o->list_kind = -1;
    o->seed = 1;
    /* "-": the words that are not options come back in order (as 1), and
     * ":": a missing value is ':', not a message of getopt's own */
    opterr = 0;
    optind = 0; /* start afresh (cli_parse may run more than once) */
    for (;;) {
        int at = optind ? optind : 1, idx = -1;
        int c = getopt_long(argc, argv, "-:h", long_options, &idx);
        if (c == -1)
            break;
        const char *a = at < argc ? argv[at] : "";
        if (c == 1) {
            ds_status s = positional(optarg, o, e);
            if (s) return s;
            continue;
        }
        if (c == ':')
            return diag_fail(e, DS_ERR_INPUT, "--%s needs a value (see --help)", option_name(optopt));
        if (c == '?' || (idx >= 0 && !whole_name(a, long_options[idx].name)) || (c == 'h' && idx < 0 && strcmp(a, "-h") != 0))
            return diag_fail(e, DS_ERR_INPUT, "unknown option %s (see --help)", a);
        const char *v = optarg;
        /* --trajectory= would run everything and then fail to open "" */
        if (v && !v[0])
            return diag_fail(e, DS_ERR_INPUT, "--%s: an empty value (see --help)", option_name(c));
        if (v && c >= OPT_BATCH && !repeatable(c)) {
            if (seen[c - OPT_BATCH])
                return diag_fail(e, DS_ERR_INPUT, "--%s given twice: it takes one value", option_name(c));
            seen[c - OPT_BATCH] = 1;
        }
        if (!first_batch_only && batch_only(c))
            first_batch_only = c;
        int next = optind;
        ds_status s = one_option(c, v, argc, argv, &next, o, &within, e);
        if (s) return s;
        optind = next;
    }
    for (; optind < argc; optind++) { /* after "--": design files only */
        ds_status s = positional(argv[optind], o, e);
        if (s) return s;
    }
    if (!o->has_for)
        o->for_key = S_CIRCUIT_REXT;
    ds_status ms = check_modes(o, e);
    if (ms)
        return ms;
    if (within) {
        ds_status s = parse_within(within, o->for_key, o, e);
        if (s) return s;
    }
    if ((o->motors || o->gearheads || o->rank || o->pick) && !o->select)
        return diag_fail(e, DS_ERR_INPUT, "--%s goes with --select",
                         o->motors ? "motors" : o->gearheads ? "gearheads" : o->rank ? "rank" : "pick");
    if (o->select) {
        const char *other = o->solve ? "--solve" : o->design_window ? "--design-window" : o->n_sweeps ? "--sweep"
                            : o->n_rext ? "--rext" : o->cases ? "--cases" : o->case_name ? "--case"
                            : o->worst_case ? "--worst-case" : o->monte_carlo ? "--monte-carlo"
                            : o->n_summarize ? "--summarize" : o->calibrate ? "--calibrate"
                            : o->plot_path ? "--plot"
                            : o->trajectory ? "--trajectory" : o->list_presets ? "--list-presets"
                            : o->list_cases ? "--list-cases" : o->has_for ? "--for" : o->has_within ? "--within" : NULL;
        if (other)
            return diag_fail(e, DS_ERR_INPUT, "--select runs its own window, cases and worst case over every "
                             "combination: not with %s (rerun a row's printed command for that)", other);
        if (o->export_path && !o->pick)
            return diag_fail(e, DS_ERR_INPUT, "--select --export writes one row's design: give --pick N");
        if (o->pick && !o->export_path)
            return diag_fail(e, DS_ERR_INPUT, "--pick N goes with --export FILE (row N's design is written)");
    }
    if ((o->has_for || o->has_within) && !o->solve && !o->design_window)
        return diag_fail(e, DS_ERR_INPUT, "--for and --within go with --solve or --design-window");
    if (o->solve && o->design_window)
        return diag_fail(e, DS_ERR_INPUT, "--solve and --design-window: one at a time");
    if ((o->solve || o->design_window) && (o->n_sweeps > 0 || o->n_rext > 1))
        return diag_fail(e, DS_ERR_INPUT, "%s searches %s itself: drop --sweep and the --rext list",
                         o->solve ? "--solve" : "--design-window",
                         o->has_for ? "its key" : "R_ext");
    if (o->export_path && !o->select && (o->n_sweeps > 0 || o->design_window))
        return diag_fail(e, DS_ERR_INPUT, "--export writes one design: not with --sweep or --design-window "
                         "(with --solve it writes the solved design)");
    for (size_t k = 0; k < o->n_sweeps; k++)
        if (o->sweep_key[k] == S_CIRCUIT_REXT && o->n_rext > 0)
            return diag_fail(e, DS_ERR_INPUT, "--sweep circuit.external_resistance and --rext: give R_ext once");
    if (check_list_presets(o, e) != DS_OK || check_list_cases(o, e) != DS_OK)
        return DS_ERR_INPUT;
    ds_status as = check_answers(o, e);
    if (as)
        return as;
    /* the design answers are batch runs */
    if (o->calibrate || o->plot_path || o->report_path)
        o->batch = 1;
    /* the screen: what it would ignore is refused (issue 27, item 7) */
    if (!o->batch && !o->help && !o->version && !o->list_presets && !o->list_cases && !o->man_files &&
        !o->man_keys && !o->man_quantities) {
        if (first_batch_only) {
            const char *has = batch_only(first_batch_only);
            return diag_fail(e, DS_ERR_INPUT, "--%s goes with --batch: the screen does not take it%s%s",
                             option_name(first_batch_only), has[0] ? "; on the screen " : "", has);
        }
        if (o->n_rext > 1)
            return diag_fail(e, DS_ERR_INPUT, "--rext: the screen opens on one R_ext (got %zu values; it draws "
                             "the family of the design's own); give one, or --batch", o->n_rext);
    }
    if (o->export_path && o->n_rext > 1 && !o->calibrate)
        return diag_fail(e, DS_ERR_INPUT,
                         "--export writes one design: give a single --rext value, not %zu",
                         o->n_rext);
    return DS_OK;
}

/* The command line has the last word: WHAT (a --set, --rext, a swept or
 * searched key) replaces the value of KEY that any case sets itself, and a
 * note says so (else a case's own value would silently win over it). */
static void last_word(design *d, settings_id key, const char *what)
{
    char names[256], note[768];
    if (design_drop_case_values(d, key, names, sizeof names) == 0)
        return;
    snprintf(note, sizeof note, "%.100s replaces the value %s.%s of case %.120s (the command line has the last "
             "word; --set cases.NAME.%s.%s=VALUE sets one case's)", what, settings_table[key].group,
             settings_table[key].name, names, settings_table[key].group, settings_table[key].name);
    design_add_note(d, note);
}

ds_status cli_load_design(const cli_options *o, design *d, diag *e)
{
    char path[PATH_MAX];
    ds_status s;
    design_init(d);
    if (o->design_path) {
        snprintf(path, sizeof path, "%s", o->design_path);
    } else if ((s = preset_default_design(path, sizeof path, e)) != DS_OK) {
        return s;
    }
    if ((s = design_load(d, path, e)) != DS_OK)
        return s;
    for (size_t k = 0; k < o->n_sets; k++) {
        if ((s = design_set_assignment(d, o->sets[k], e)) != DS_OK)
            return s;
        int key = design_assignment_key(o->sets[k]);
        if (key != SETTINGS_NONE) {
            char what[160];
            snprintf(what, sizeof what, "--set %.140s", o->sets[k]);
            last_word(d, (settings_id)key, what);
        }
    }
    if (o->model && (s = design_set_text(d, S_SIM_MODEL, o->model, "--model", e)) != DS_OK)
        return s;
    if (o->solver && (s = design_set_text(d, S_SIM_SOLVER, o->solver, "--solver", e)) != DS_OK)
        return s;
    if (o->n_rext == 1) {
        char v[64];
        snprintf(v, sizeof v, "%.17g", study_range_value(o->rext, 0));
        if ((s = design_set_text(d, S_CIRCUIT_REXT, v, "--rext", e)) != DS_OK)
            return s;
    }
    /* R_ext, the swept and the searched keys run at the command line's
       values in every case too */
    if (o->n_rext >= 1)
        last_word(d, S_CIRCUIT_REXT, "--rext");
    for (size_t k = 0; k < o->n_sweeps; k++)
        last_word(d, o->sweep_key[k], "--sweep");
    /* (with --case NAME the case is the design: its value of the key is
       where the default search range starts, and the search sets the key
       in it anyway) */
    if ((o->solve || o->design_window) && !o->case_name)
        last_word(d, o->for_key, "--for");
    return design_validate(d, e);
}
