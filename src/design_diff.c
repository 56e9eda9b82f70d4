/* SPDX-License-Identifier: MIT */
/* design_diff: two designs compared bit for bit (see include/design_diff.h).
 * No state: reentrant. */
#include "design_diff.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int design_diff_same_bits(double x, double y)
{
    return (isnan(x) && isnan(y)) || memcmp(&x, &y, sizeof x) == 0;
}

int design_diff_same_value(const design *a, const design *b, settings_id id)
{
    const settings_info *in = &settings_table[id];
    if (in->type == SET_TEXT || in->type == SET_CHOICE)
        return strcmp(a->text[id], b->text[id]) == 0;
    return design_diff_same_bits(design_get(a, id), design_get(b, id));
}

const design_override *design_diff_override(const design_case *c, settings_id key)
{
    for (size_t k = 0; c && k < c->n; k++)
        if (c->o[k].key == key)
            return &c->o[k];
    return NULL;
}

const design_tolerance *design_diff_tolerance(const design *d, settings_id key)
{
    for (size_t k = 0; k < d->ntol; k++)
        if (d->tol[k].key == key)
            return &d->tol[k];
    return NULL;
}

int design_diff_same_tolerance(const design_tolerance *a, const design_tolerance *b)
{
    return a && b && a->relative == b->relative && design_diff_same_bits(a->amount, b->amount)
           && a->dist == b->dist;
}

const char *design_diff_first(const design *a, const design *b, char *buf, size_t len)
{
    char key[96];
    for (int i = 0; i < S_COUNT; i++)
        if (!design_diff_same_value(a, b, (settings_id)i)) {
            snprintf(buf, len, "%s", design_key_name((settings_id)i, key));
            return buf;
        }
    for (size_t c = 0; c < a->ncases || c < b->ncases; c++) {
        const design_case *ca = c < a->ncases ? &a->cases[c] : NULL;
        const design_case *cb = ca ? design_find_case(b, ca->name) : &b->cases[c];
        if (!ca || !cb || ca->n != cb->n) {
            snprintf(buf, len, "case %s", ca ? ca->name : cb->name);
            return buf;
        }
        for (size_t k = 0; k < ca->n; k++)
            if (ca->o[k].key != cb->o[k].key || !design_diff_same_bits(ca->o[k].value, cb->o[k].value)) {
                snprintf(buf, len, "cases.%s.%s", ca->name, design_key_name(ca->o[k].key, key));
                return buf;
            }
    }
    if (a->ncases != b->ncases) {
        snprintf(buf, len, "the cases");
        return buf;
    }
    for (size_t k = 0; k < a->ntol || k < b->ntol; k++)
        if (k >= a->ntol || k >= b->ntol || a->tol[k].key != b->tol[k].key || !design_diff_same_tolerance(&a->tol[k], &b->tol[k])) {
            snprintf(buf, len, "tolerances.%s",
                     design_key_name(k < a->ntol ? a->tol[k].key : b->tol[k].key, key));
            return buf;
        }
    return NULL;
}
