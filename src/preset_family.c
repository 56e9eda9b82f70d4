/* SPDX-License-Identifier: MIT */
/* preset_family: a gearhead preset's family read from its file with
 * libconfig (see include/preset_family.h).  No state: reentrant. */
#include "preset_family.h"

#include <libconfig.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "settings.h"

/* The family member M (a group of the list) of file PATH into G. */
static ds_status family_group(const config_setting_t *m, const char *path, preset_family_group *g, diag *e)
{
    unsigned line = config_setting_source_line(m);
    memset(g, 0, sizeof *g);
    if (!config_setting_is_group(m))
        return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family: each member is a group { ratios = [...]; ... }",
                         path, line);
    for (int j = 0; j < config_setting_length(m); j++) {
        const config_setting_t *s = config_setting_get_elem(m, (unsigned)j);
        const char *k = config_setting_name(s);
        unsigned kl = config_setting_source_line(s);
        if (strcmp(k, "stages") == 0) {
            if (config_setting_type(s) != CONFIG_TYPE_INT || config_setting_get_int(s) < 1 ||
                config_setting_get_int(s) > 20)
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family.stages: expected a whole number 1 .. 20",
                                 path, kl);
            g->stages = config_setting_get_int(s);
            continue;
        }
        if (strcmp(k, "ratios") == 0) {
            int n = config_setting_length(s);
            if (!config_setting_is_array(s) || n < 1 || n > PRESET_FAMILY_RATIOS_MAX)
                return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family.ratios: expected [r1, r2, ...], 1 .. %d "
                                 "numbers", path, kl, PRESET_FAMILY_RATIOS_MAX);
            for (int i = 0; i < n; i++) {
                const config_setting_t *r = config_setting_get_elem(s, (unsigned)i);
                double v = config_setting_type(r) == CONFIG_TYPE_INT ? (double)config_setting_get_int(r)
                           : config_setting_type(r) == CONFIG_TYPE_FLOAT ? config_setting_get_float(r) : NAN;
                if (!(v > 0 && v <= settings_table[S_GEAR_N].max))
                    return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family.ratios: item %d: expected a ratio in "
                                     "(0, %g]", path, kl, i + 1, settings_table[S_GEAR_N].max);
                g->ratio[g->nratios++] = v;
            }
            continue;
        }
        int id = settings_find("gearbox", k);
        if (id == SETTINGS_NONE || id == S_GEAR_N || id == S_GEAR_NAME || id == S_GEAR_SOURCE)
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family.%s: not a key a family member sets (stages, "
                             "ratios and the gearbox keys but name, source, ratio)", path, kl, k);
        if (g->nsets >= PRESET_FAMILY_MEMBER_SETS)
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family: at most %d keys a member", path, kl,
                             PRESET_FAMILY_MEMBER_SETS);
        char *out = g->set[g->nsets++];
        size_t cap = sizeof g->set[0];
        int w;
        if (config_setting_type(s) == CONFIG_TYPE_STRING)
            w = snprintf(out, cap, "gearbox.%s=%s", k, config_setting_get_string(s));
        else if (config_setting_type(s) == CONFIG_TYPE_FLOAT)
            w = snprintf(out, cap, "gearbox.%s=%.17g", k, config_setting_get_float(s));
        else if (config_setting_type(s) == CONFIG_TYPE_INT)
            w = snprintf(out, cap, "gearbox.%s=%d", k, config_setting_get_int(s));
        else
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family.%s: expected a value", path, kl, k);
        if (w < 0 || (size_t)w >= cap)
            return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family.%s: value too long", path, kl, k);
    }
    if (g->nratios == 0)
        return diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family: a member without ratios", path, line);
    return DS_OK;
}

ds_status preset_family_read(const char *path, preset_family_group *out, size_t max, size_t *n, diag *e)
{
    config_t cfg;
    ds_status st = DS_OK;
    *n = 0;
    config_init(&cfg);
    if (!config_read_file(&cfg, path)) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:%d: %s", path, config_error_line(&cfg),
                       config_error_text(&cfg) ? config_error_text(&cfg) : "cannot be read");
        goto done;
    }
    const config_setting_t *fam = config_lookup(&cfg, "gearbox.family");
    if (!fam)
        goto done;
    if (!config_setting_is_list(fam)) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:%u: gearbox.family: expected a list ( { ... }, ... )", path,
                       config_setting_source_line(fam));
        goto done;
    }
    for (int k = 0; k < config_setting_length(fam) && st == DS_OK; k++) {
        if (*n >= max) {
            st = diag_fail(e, DS_ERR_INPUT, "%s: gearbox.family: at most %zu members", path, max);
            break;
        }
        st = family_group(config_setting_get_elem(fam, (unsigned)k), path, &out[*n], e);
        if (st == DS_OK)
            ++*n;
    }
done:
    config_destroy(&cfg);
    return st;
}
