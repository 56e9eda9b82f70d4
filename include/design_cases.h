/* SPDX-License-Identifier: MIT */
/* design_cases: a design's cases and tolerances as files and --set give
 * them: the cases = { NAME = { GROUP = { KEY = VALUE; }; }; } and
 * tolerances = { GROUP = { KEY = "10 %"; }; } groups of a file,
 * "--set cases.NAME.group.key=VALUE" and "--set tolerances.group.key=BAND",
 * a tolerance band parsed; and what design_read shares with them: a key's
 * value read from a libconfig setting, the groups' names and a key in
 * another group.  design_read.h includes it for its users.  No state:
 * every function is reentrant. */
#ifndef DEPLOYSIM_DESIGN_CASES_H
#define DEPLOYSIM_DESIGN_CASES_H

#include <stddef.h>
#include "design.h"

struct config_setting_t;          /* libconfig's */

/* The value of key ID that the libconfig setting S holds into *NUM (and
 * TXT for a text key): 0, or -1 with WHY. */
int design_cases_value(settings_id id, const struct config_setting_t *s, double *num,
                       char txt[DESIGN_TEXT_MAX], char *why, size_t len);

/* The cases group G of file NAME onto D: each case's overrides (numeric
 * keys only), kept in key order, with their origins "NAME:LINE". */
ds_status design_cases_read(design *d, const struct config_setting_t *g, const char *name, diag *e);

/* The tolerances group G of file NAME onto D (a band of 0 removes one). */
ds_status design_cases_read_tolerances(design *d, const struct config_setting_t *g, const char *name,
                                       diag *e);

/* --set KEY=VALUE for a KEY that starts with "cases." or "tolerances."
 * (ASSIGNMENT, the whole, for messages): the override or band, origin
 * "--set". */
ds_status design_cases_assign(design *d, const char *key, const char *value, const char *assignment,
                              diag *e);

/* Parse a tolerance as files and --set give it: "10 %", "+-10 %",
 * "0.05", "5 mNm", "10 % normal", "2 K uniform" for key ID.  Fills T
 * (not its origin).  0, or -1 with WHY. */
int design_cases_tolerance_parse(settings_id id, const char *text, design_tolerance *t, char *why, size_t len);

/* Whether G names one of the design's groups (settings_groups). */
int design_cases_known_group(const char *g);

/* The first key named NAME in a group other than GROUP ("group.name",
 * into BUF), or NULL: the key a misplaced setting meant. */
const char *design_cases_key_elsewhere(const char *group, const char *name, char buf[96]);

#endif
