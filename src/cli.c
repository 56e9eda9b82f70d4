/* cli: command-line parsing and design loading (see include/cli.h). */
#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "answers.h"
#include "preset.h"
#include "units.h"

void cli_usage(FILE *out)
{
    fputs("usage: deploysim [DESIGN.cfg] [--ascii] [--set KEY=VALUE]...\n"
          "       deploysim --batch [DESIGN.cfg] [--rext LIST] [--set KEY=VALUE]...\n"
          "                 [--model full|reduced|auto] [--format text|json|csv]\n"
          "                 [--trajectory FILE [--trajectory-dt S]] [--export FILE [--force]]\n"
          "                 [--plot FILE.svg] [--report FILE.md]\n"
          "       deploysim --calibrate KEY[,KEY] --measured SPEC... [--measured-trajectory CSV]\n"
          "       deploysim --list-presets [motor|gearhead|panel] [--format text|json]\n"
          "       deploysim --help | --version\n"
          "\n"
          "Size a passive speed damper (a geared DC motor shorted through R_ext) for a\n"
          "spring-deployed panel.  Without --batch, opens the interactive what-if screen.\n"
          "\n"
          "  --batch            run without the screen and print results\n"
          "  --rext LIST        external resistances in ohm, e.g. 0,10,20,30,50 (one run each)\n"
          "  --set KEY=VALUE    override a design value, with a unit as in files, e.g.\n"
          "                     --set spring.stiffness=\"0.075 N m/rad\" (repeatable)\n"
          "  --model M          auto (default), full (with L) or reduced (L -> 0)\n"
          "  --format F         text (default), json (one object per line) or csv\n"
          "  --trajectory FILE  write r_ext_ohm,t_s,theta_deg,omega_deg_s,current_a samples\n"
          "  --trajectory-dt S  sample interval of the trajectory, seconds (default 0.01)\n"
          "  --export FILE      write the effective design as a design file (atomic)\n"
          "  --force            let --export and --trajectory overwrite an existing file\n"
          "  --calibrate KEYS   fit KEY[,KEY] to --measured values and trajectories\n"
          "  --measured SPEC    e.g. 'r_ext=50ohm,deploy_time=10s' (or latch_speed=...)\n"
          "  --measured-trajectory FILE  CSV with t_s,theta_deg[,r_ext_ohm] and a header\n"
          "  --plot FILE.svg    draw theta(t) and omega(t) of the family as SVG\n"
          "  --report FILE.md   write a Markdown design report with its plots beside it\n"
          "  --ascii            draw the screen with ASCII only\n"
          "  --list-presets [K] list the vendor presets (motor, gearhead, panel) on the\n"
          "                     search path; a design names one as motor = \"NAME\";\n"
          "\n"
          "Exit status: 0 success (a panel that does not deploy is a result), 1 solver\n"
          "failure, 2 bad usage or bad input.  See deploysim(1).\n", out);
}

/* "--opt value" or "--opt=value" */
static const char *opt_value(int argc, char **argv, int *i, const char *name, diag *e, int *bad)
{
    size_t n = strlen(name);
    const char *a = argv[*i];
    if (strncmp(a, name, n) == 0 && a[n] == '=')
        return a + n + 1;
    if (strcmp(a, name) == 0) {
        if (*i + 1 >= argc) {
            *bad = 1;
            diag_fail(e, DS_ERR_INPUT, "%s needs a value (see --help)", name);
            return NULL;
        }
        return argv[++*i];
    }
    return NULL;
}

const char *cli_option_value(int argc, char **argv, int *i, const char *name, diag *e)
{
    int bad = 0;
    return opt_value(argc, argv, i, name, e, &bad);
}

static int is_opt(const char *a, const char *name)
{
    size_t n = strlen(name);
    return strncmp(a, name, n) == 0 && (a[n] == '\0' || a[n] == '=');
}

static ds_status parse_rext(const char *list, cli_options *o, diag *e)
{
    char buf[2048];
    if (strlen(list) >= sizeof buf)
        return diag_fail(e, DS_ERR_INPUT, "--rext: list too long");
    snprintf(buf, sizeof buf, "%s", list);
    o->n_rext = 0;
    /* items are separated by commas, so an empty item is a typo, and an
     * item like "09" after "4" is a decimal comma that split a value */
    size_t bl = strlen(buf);
    if (bl == 0 || buf[0] == ',' || buf[bl - 1] == ',' || strstr(buf, ",,"))
        return diag_fail(e, DS_ERR_INPUT, "--rext %s: an empty item (give e.g. 0,10,20,30,50)", list);
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char err[256];
        double v;
        const char *t = tok;
        while (*t == ' ') t++;
        if (o->n_rext > 0 && t[0] == '0' && t[1] >= '0' && t[1] <= '9')
            return diag_fail(e, DS_ERR_INPUT, "--rext %s: \"%s\": commas separate the values; for a "
                             "decimal write a point (4.09)", list, tok);
        if (o->n_rext >= CLI_MAX_REXT)
            return diag_fail(e, DS_ERR_INPUT, "--rext: at most %d values", CLI_MAX_REXT);
        if (units_parse(tok, DIM_RESISTANCE, &v, err, sizeof err) != 0)
            return diag_fail(e, DS_ERR_INPUT, "--rext: \"%s\": %s", tok, err);
        const settings_info *s = &settings_table[S_CIRCUIT_REXT];
        if (!(v >= s->min && v <= s->max))
            return diag_fail(e, DS_ERR_INPUT, "--rext: %g ohm is out of range [%g, %g]", v,
                             s->min, s->max);
        o->rext[o->n_rext++] = v + 0.0; /* -0 is 0 */
    }
    if (o->n_rext == 0)
        return diag_fail(e, DS_ERR_INPUT, "--rext: no values (give e.g. 0,10,20,30,50)");
    return DS_OK;
}

ds_status cli_parse(int argc, char **argv, cli_options *o, diag *e)
{
    memset(o, 0, sizeof *o);
    o->trajectory_dt = 0.01;
    o->list_kind = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v;
        int bad = 0;
        if (strcmp(a, "--batch") == 0) {
            o->batch = 1;
        } else if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            o->help = 1;
        } else if (strcmp(a, "--version") == 0) {
            o->version = 1;
        } else if (strcmp(a, "--list-presets") == 0) {
            preset_kind k;
            o->list_presets = 1;
            if (i + 1 < argc && preset_kind_parse(argv[i + 1], &k) == 0) {
                o->list_kind = (int)k;
                i++;
            }
        } else if (strcmp(a, "--print-man-files") == 0) {
            o->man_files = 1;
        } else if (strcmp(a, "--print-man-keys") == 0) {
            o->man_keys = 1;
        } else if (strcmp(a, "--force") == 0) {
            o->force = 1;
        } else if (strcmp(a, "--ascii") == 0) {
            o->ascii = 1;
        } else if (is_opt(a, "--rext")) {
            if (!(v = opt_value(argc, argv, &i, "--rext", e, &bad))) return DS_ERR_INPUT;
            ds_status s = parse_rext(v, o, e);
            if (s) return s;
        } else if (is_opt(a, "--set")) {
            if (!(v = opt_value(argc, argv, &i, "--set", e, &bad))) return DS_ERR_INPUT;
            if (o->n_sets >= CLI_MAX_SETS)
                return diag_fail(e, DS_ERR_INPUT, "--set: at most %d", CLI_MAX_SETS);
            o->sets[o->n_sets++] = v;
        } else if (is_opt(a, "--model")) {
            if (!(v = opt_value(argc, argv, &i, "--model", e, &bad))) return DS_ERR_INPUT;
            model_kind k;
            if (model_kind_parse(v, &k) != 0)
                return diag_fail(e, DS_ERR_INPUT, "--model: \"%s\": expected auto, full or reduced", v);
            o->model = v;
        } else if (is_opt(a, "--format")) {
            if (!(v = opt_value(argc, argv, &i, "--format", e, &bad))) return DS_ERR_INPUT;
            if (report_format_parse(v, &o->format) != 0)
                return diag_fail(e, DS_ERR_INPUT, "--format: \"%s\": expected text, json or csv", v);
        } else if (is_opt(a, "--trajectory-dt")) {
            if (!(v = opt_value(argc, argv, &i, "--trajectory-dt", e, &bad))) return DS_ERR_INPUT;
            char err[256];
            if (units_parse(v, DIM_TIME, &o->trajectory_dt, err, sizeof err) != 0)
                return diag_fail(e, DS_ERR_INPUT, "--trajectory-dt: \"%s\": %s", v, err);
            if (!(o->trajectory_dt >= 1e-6 && o->trajectory_dt <= 1e3))
                return diag_fail(e, DS_ERR_INPUT, "--trajectory-dt: %g s is out of range [1e-6, 1000]",
                                 o->trajectory_dt);
        } else if (is_opt(a, "--trajectory")) {
            if (!(v = opt_value(argc, argv, &i, "--trajectory", e, &bad))) return DS_ERR_INPUT;
            o->trajectory = v;
        } else if (is_opt(a, "--export")) {
            if (!(v = opt_value(argc, argv, &i, "--export", e, &bad))) return DS_ERR_INPUT;
            o->export_path = v;
        } else if (is_opt(a, "--calibrate") || is_opt(a, "--measured") || is_opt(a, "--plot")
                   || is_opt(a, "--measured-trajectory") || is_opt(a, "--report")) {
            ds_status s = answers_parse_option(argc, argv, &i, o, e);
            if (s) return s;
        } else if (a[0] == '-' && a[1] != '\0') {
            return diag_fail(e, DS_ERR_INPUT, "unknown option %s (see --help)", a);
        } else if (o->design_path) {
            return diag_fail(e, DS_ERR_INPUT, "one design file only (got %s and %s)",
                             o->design_path, a);
        } else {
            o->design_path = a;
        }
    }
    ds_status as = answers_check_options(o, e);
    if (as)
        return as;
    if (o->export_path && o->n_rext > 1 && !o->calibrate)
        return diag_fail(e, DS_ERR_INPUT,
                         "--export writes one design: give a single --rext value, not %zu",
                         o->n_rext);
    return DS_OK;
}

ds_status cli_default_design(char *buf, size_t len, diag *e)
{
    char dir[PATH_MAX];
    if (preset_program_configs(dir, sizeof dir) == 0) {
        snprintf(buf, len, "%s/default.cfg", dir);
        if (access(buf, R_OK) == 0)
            return DS_OK;
    }
    snprintf(buf, len, "%s/default.cfg", DEPLOYSIM_SHAREDIR);
    if (access(buf, R_OK) == 0)
        return DS_OK;
    return diag_fail(e, DS_ERR_INPUT,
                     "no design given and no default design found (looked for configs/default.cfg "
                     "next to the program and %s/default.cfg)", DEPLOYSIM_SHAREDIR);
}

ds_status cli_load_design(const cli_options *o, design *d, diag *e)
{
    char path[PATH_MAX];
    ds_status s;
    design_init(d);
    if (o->design_path) {
        snprintf(path, sizeof path, "%s", o->design_path);
    } else if ((s = cli_default_design(path, sizeof path, e)) != DS_OK) {
        return s;
    }
    if ((s = design_load(d, path, e)) != DS_OK)
        return s;
    for (size_t k = 0; k < o->n_sets; k++)
        if ((s = design_set_assignment(d, o->sets[k], e)) != DS_OK)
            return s;
    if (o->model && (s = design_set_text(d, S_SIM_MODEL, o->model, "--model", e)) != DS_OK)
        return s;
    if (o->n_rext == 1) {
        char v[64];
        snprintf(v, sizeof v, "%.17g", o->rext[0]);
        if ((s = design_set_text(d, S_CIRCUIT_REXT, v, "--rext", e)) != DS_OK)
            return s;
    }
    return design_validate(d, e);
}

int cli_list_presets(const cli_options *o, FILE *out, FILE *err)
{
    preset_info *list = NULL;
    size_t n = 0;
    diag e = { "" };
    int status = 0;
    ds_status s = preset_list(o->list_kind, o->design_path ? o->design_path : "", &list, &n, &e);
    if (s != DS_OK) {
        fprintf(err, "deploysim: %s\n", e.msg);
        return diag_exit_code(s);
    }
    if (o->format == REPORT_TEXT)
        fprintf(out, "%-26s %-9s %-32s %s\n", "name", "kind", "title", "key figures");
    for (size_t k = 0; k < n; k++) {
        const preset_info *p = &list[k];
        if (p->error[0]) {
            fprintf(err, "deploysim: %s\n", p->error);
            status = 2;
            continue;
        }
        if (o->format == REPORT_JSON) {
            fputs("{\"name\":", out);
            report_json_string(out, p->name);
            fprintf(out, ",\"kind\":\"%s\",\"path\":", preset_kind_name(p->kind));
            report_json_string(out, p->path);
            fputs(",\"title\":", out);
            report_json_string(out, p->title);
            fputs(",\"source\":", out);
            report_json_string(out, p->source);
            if (p->kind == PRESET_MOTOR)
                fprintf(out, ",\"terminal_resistance_ohm\":%.10g,\"torque_constant_n_m_a\":%.10g,"
                        "\"inductance_h\":%.10g,\"rotor_inertia_kg_m2\":%.10g}\n",
                        p->fig[0], p->fig[1], p->fig[2], p->fig[3]);
            else if (p->kind == PRESET_GEARHEAD)
                fprintf(out, ",\"ratio\":%.10g,\"efficiency\":%.10g,\"backdrive_efficiency\":%.10g}\n",
                        p->fig[0], p->fig[1], p->fig[2]);
            else
                fprintf(out, ",\"inertia_kg_m2\":%.10g,\"mass_kg\":%.10g,\"hinge_friction_n_m_s_rad\":%.10g}\n",
                        p->fig[0], p->fig[1], p->fig[2]);
            continue;
        }
        char figs[160];
        preset_figures_text(p, figs, sizeof figs);
        fprintf(out, "%-26s %-9s %-32.32s %s\n", p->name, preset_kind_name(p->kind), p->title, figs);
        if (p->source[0])
            fprintf(out, "%-26s %-9s source: %s\n", "", "", p->source);
    }
    free(list);
    return status;
}
