/* SPDX-License-Identifier: MIT */
/* design_edit: edit a design file in place, keeping what the user wrote
 * (see include/design_edit.h).
 *
 * The file is scanned (design_scan) into a tree of its settings, groups
 * within groups (lists and arrays kept whole), with the byte span of every
 * value and statement.  The changes are then found by comparing D with
 * what the file itself loads to (design_diff), each value written in the
 * form the file's had (design_value_text); each is a replacement of
 * one value span, a statement taken out, or an insertion before a group's
 * closing brace, applied back to front.  Pass after pass (a group made in
 * one pass takes the rest of its keys in the next) until nothing is left
 * to change; the edited text must then load to D's values, cases and
 * tolerances exactly, or nothing is returned.  This file plans the edits
 * (values, presets and the comments they leave, cases, tolerances) and
 * applies them. */
#include "design_edit.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "outfile.h"
#include "preset.h"
#include "units.h"
#include "design_read.h"
#include "design_diff.h"
#include "design_scan.h"
#include "design_value_text.h"

#define EDIT_FILE_MAX (16L << 20)
/* every value, override and band changed at once, with room for the
 * groups made around them */
#define MAX_EDITS (S_COUNT + DESIGN_CASES_MAX * DESIGN_CASE_KEYS_MAX + 2 * DESIGN_TOL_MAX + 16)
#define MAX_PASSES 12

/* the scanned file (design_scan.h) */
typedef design_scan_span span;
typedef design_scan_node node;
typedef design_scan scan;

typedef struct edit {
    size_t a, b;         /* replace [a, b) ...                              */
    char *text;          /* ... by this (malloc'd)                          */
    int seq;             /* planned order (edits at one offset keep it)     */
} edit;

/* ---- values as text (design_value_text's, and these) ------------------ */

static char *dup_printf(const char *fmt, const char *a, const char *b)
{
    size_t n = strlen(fmt) + strlen(a) + strlen(b) + 1;
    char *p = malloc(n);
    if (p)
        snprintf(p, n, fmt, a, b);
    return p;
}

void design_edit_number_in_unit(double si, units_dim dim, const char *unit, char *buf, size_t len)
{
    units_number_in(si, dim, unit, 0, buf, len);
}

/* ---- editing ---------------------------------------------------------- */

typedef struct planner {
    const design *d, *old;
    const design *orig;      /* the file as it was (before this write)  */
    const scan *sc;
    edit ed[MAX_EDITS];
    int ned;
    int changed;             /* values rewritten, added or taken out     */
    char made[16][160];      /* containers made this pass ("cases.cold"):
                                what goes in them waits for the next     */
    int nmade;
} planner;

static int add_edit(planner *pl, size_t a, size_t b, char *text)
{
    if (!text || pl->ned == MAX_EDITS) {
        free(text);
        return -1;
    }
    pl->ed[pl->ned].a = a;
    pl->ed[pl->ned].b = b;
    pl->ed[pl->ned].text = text;
    pl->ed[pl->ned].seq = pl->ned;
    pl->ned++;
    return 0;
}

static int cmp_edit(const void *x, const void *y)
{
    const edit *a = x, *b = y;
    if (a->a != b->a)
        return a->a < b->a ? 1 : -1; /* back to front */
    return a->seq < b->seq ? 1 : a->seq > b->seq ? -1 : 0;
}

static char *apply_edits(const char *t, edit *ed, int n)
{
    qsort(ed, (size_t)n, sizeof *ed, cmp_edit);
    char *cur = strdup(t);
    for (int i = 0; cur && i < n; i++) {
        size_t len = strlen(cur), tl = strlen(ed[i].text);
        char *next = malloc(len - (ed[i].b - ed[i].a) + tl + 1);
        if (next) {
            memcpy(next, cur, ed[i].a);
            memcpy(next + ed[i].a, ed[i].text, tl);
            memcpy(next + ed[i].a + tl, cur + ed[i].b, len - ed[i].b + 1);
        }
        free(cur);
        cur = next;
    }
    return cur;
}

/* The indentation of the line holding offset POS of T. */
static void indent_at(const char *t, size_t pos, char *buf, size_t len)
{
    size_t b = pos;
    while (b > 0 && t[b - 1] != '\n')
        b--;
    size_t e = b;
    while (t[e] == ' ' || t[e] == '\t')
        e++;
    snprintf(buf, len, "%.*s", (int)(e - b), t + b);
}

/* Whether container PATH (or one holding it) was made this pass, or too
 * many were (what goes in it then waits for the next pass); else note that
 * it is being made now. */
static int made_now(planner *pl, const char *path)
{
    for (int k = 0; k < pl->nmade; k++) {
        size_t l = strlen(pl->made[k]);
        if (strncmp(path, pl->made[k], l) == 0 && (path[l] == '\0' || path[l] == '.'))
            return 1;
    }
    if (pl->nmade == 16)
        return 1;
    snprintf(pl->made[pl->nmade++], sizeof pl->made[0], "%s", path);
    return 0;
}

/* Take out the setting K (and the group holding it when it holds nothing
 * else, short of the file's top level): its whole line (with its comment)
 * when it has the line to itself, else the setting alone. */
static int delete_node(planner *pl, int k)
{
    const char *t = pl->sc->t;
    const node *N = pl->sc->n;
    while (N[k].parent > 0 && N[N[k].parent].child == k && N[k].next < 0)
        k = N[k].parent;
    const node *m = &N[k];
    size_t a = m->stmt.a, b = m->stmt.b;
    size_t ls = a;
    while (ls > 0 && (t[ls - 1] == ' ' || t[ls - 1] == '\t'))
        ls--;
    size_t p = b;
    while (t[p] == ' ' || t[p] == '\t')
        p++;
    size_t eol = p;
    if (t[p] == '#' || (t[p] == '/' && t[p + 1] == '/'))
        while (t[eol] && t[eol] != '\n')
            eol++;
    if ((ls == 0 || t[ls - 1] == '\n') && (t[eol] == '\n' || !t[eol])) {
        a = ls;
        b = t[eol] ? eol + 1 : eol;
    } else {
        b = p;
    }
    pl->changed++;
    return add_edit(pl, a, b, strdup(""));
}

/* Add MEMBER ("key = value;") to group G, with COMMENT (may be NULL) when
 * it gets a line of its own: before the closing brace, on a line of its
 * own when the brace has one, inside a one-line group on that line. */
static int insert_member(planner *pl, int g, const char *member, const char *comment)
{
    const char *t = pl->sc->t;
    const node *G = &pl->sc->n[g];
    char ind[64] = "    ", cm[300] = "";
    size_t need = strlen(member) + sizeof cm + sizeof ind + 8;
    char *txt = malloc(need);
    if (!txt)
        return -1;
    if (comment)
        snprintf(cm, sizeof cm, "  # %s", comment);
    if (g == 0) {
        size_t end = strlen(t);
        snprintf(txt, need, "%s%s\n", end && t[end - 1] != '\n' ? "\n" : "", member);
        return add_edit(pl, end, end, txt);
    }
    size_t at = G->close, ls = at;
    while (ls > 0 && (t[ls - 1] == ' ' || t[ls - 1] == '\t'))
        ls--;
    int own_line = ls == 0 || t[ls - 1] == '\n';
    int one_line = !memchr(t + G->value.a, '\n', at - G->value.a);
    if (G->child >= 0 && !one_line) {
        indent_at(t, pl->sc->n[G->child].stmt.a, ind, sizeof ind);
    } else {
        indent_at(t, G->value.a, ind, sizeof ind - 4);
        strcat(ind, "  ");
    }
    if (own_line) {
        snprintf(txt, need, "%s%s%s\n", ind, member, cm);
        return add_edit(pl, ls, ls, txt);
    }
    if (one_line) {
        snprintf(txt, need, "%s%s ", at > 0 && (t[at - 1] == ' ' || t[at - 1] == '\t') ? "" : " ", member);
        return add_edit(pl, at, at, txt);
    }
    snprintf(txt, need, "\n%s%s%s\n", ind, member, cm);
    return add_edit(pl, at, at, txt);
}

/* Add MEMBER to the group at path NAMES[0..N) (cases, cold, environment),
 * making the groups missing: on the next pass when one of them was made in
 * this one. */
static int insert_path(planner *pl, const char *const *names, int n, const char *member)
{
    int g = 0, i = 0;
    char path[160] = "";
    for (; i < n; i++) {
        int k = design_scan_child(pl->sc, g, names[i]);
        if (k < 0)
            break;
        if (pl->sc->n[k].kind != DESIGN_SCAN_GROUP)
            return -1;
        g = k;
        size_t l = strlen(path);
        snprintf(path + l, sizeof path - l, "%s%s", l ? "." : "", names[i]);
    }
    if (i == n) {
        pl->changed++;
        return insert_member(pl, g, member, NULL);
    }
    size_t l = strlen(path);
    snprintf(path + l, sizeof path - l, "%s%s", l ? "." : "", names[i]);
    if (made_now(pl, path))
        return 0;
    /* names[i] = { names[i+1] = { ... member ... }; }; */
    char inner[800], next[800];
    if (snprintf(inner, sizeof inner, "%s", member) >= (int)sizeof inner)
        return -1;
    for (int j = n - 1; j > i; j--) {
        if (snprintf(next, sizeof next, "%s = { %s };", names[j], inner) >= (int)sizeof next)
            return -1;
        memcpy(inner, next, sizeof inner);
    }
    int w = g == 0 ? snprintf(next, sizeof next, "\n%s = {\n  %s\n};", names[i], inner)
                   : snprintf(next, sizeof next, "%s = { %s };", names[i], inner);
    if (w >= (int)sizeof next)
        return -1;
    pl->changed++;
    return insert_member(pl, g, next, NULL);
}

/* ---- comments written for the part a preset replaced ------------------ */

/* The comment on the line after offset FROM (a statement's end): its span,
 * '#' or '//' to the end of the line less trailing blanks; 0: none. */
static int line_comment(const char *t, size_t from, span *c)
{
    size_t p = from;
    while (t[p] == ' ' || t[p] == '\t')
        p++;
    if (!(t[p] == '#' || (t[p] == '/' && t[p + 1] == '/')))
        return 0;
    c->a = p;
    while (t[p] && t[p] != '\n')
        p++;
    while (p > c->a && (t[p - 1] == ' ' || t[p - 1] == '\t' || t[p - 1] == '\r'))
        p--;
    c->b = p;
    return 1;
}

/* The new text of comment C of T, on a line whose value OLDV (N bytes) a
 * preset change changed: "# HEAD (was OLDV: what it said)".  One made so
 * before (it begins with KEEP or KEEP2 and holds " (was ") keeps what it
 * says from there: what the file said before any preset.  NULL: an empty
 * comment (it says nothing), or out of memory. */
static char *was_comment(const char *t, span c, const char *head, const char *keep, const char *keep2,
                         const char *oldv, size_t n)
{
    const char *mark = t[c.a] == '#' ? "#" : "//";
    size_t b = c.a + strlen(mark);
    while (b < c.b && (t[b] == ' ' || t[b] == '\t' || t[b] == '#' || t[b] == '/'))
        b++;
    if (b >= c.b)
        return NULL;
    char *said = malloc(c.b - b + 1);
    if (!said)
        return NULL;
    memcpy(said, t + b, c.b - b);
    said[c.b - b] = '\0';
    int ours = (keep[0] && strncmp(said, keep, strlen(keep)) == 0) ||
               (keep2[0] && strncmp(said, keep2, strlen(keep2)) == 0);
    const char *rest = ours ? strstr(said, " (was ") : NULL;
    size_t need = strlen(head) + strlen(said) + n + 32;
    char *txt = malloc(need);
    if (txt && rest && said[strlen(said) - 1] == ')')
        snprintf(txt, need, "%s %s%s", mark, head, rest);
    else if (txt)
        snprintf(txt, need, "%s %s (was %.*s: %s)", mark, head, (int)n, oldv, said);
    free(said);
    return txt;
}

/* S (N bytes) lower-cased, its letters and digits only, into a new string:
 * "FAULHABER 2232U012SR" and "faulhaber-2232u012sr" alike. */
static char *squeeze(const char *s, size_t n)
{
    char *q = malloc(n + 1), *o = q;
    for (size_t i = 0; q && i < n && s[i]; i++) {
        char c = s[i];
        if (c >= 'A' && c <= 'Z')
            *o++ = (char)(c - 'A' + 'a');
        else if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))
            *o++ = c;
    }
    if (q)
        *o = '\0';
    return q;
}

/* The next comment of T from *POS on (strings and @include lines skipped):
 * '#' or '//' to the end of its line, or a block comment; 0: no more. */
static int next_comment(const char *t, size_t *pos, span *c)
{
    size_t p = *pos;
    while (t[p]) {
        if (t[p] == '"') {
            for (p++; t[p] && t[p] != '"'; p++)
                if (t[p] == '\\' && t[p + 1])
                    p++;
            if (t[p])
                p++;
            continue;
        }
        if (t[p] == '@') {
            while (t[p] && t[p] != '\n')
                p++;
            continue;
        }
        if (t[p] == '#' || (t[p] == '/' && t[p + 1] == '/')) {
            c->a = p;
            while (t[p] && t[p] != '\n')
                p++;
            c->b = *pos = p;
            return 1;
        }
        if (t[p] == '/' && t[p + 1] == '*') {
            const char *e = strstr(t + p + 2, "*/");
            c->a = p;
            p = e ? (size_t)(e - t) + 2 : strlen(t);
            c->b = *pos = p;
            return 1;
        }
        p++;
    }
    *pos = p;
    return 0;
}

/* Whether the comment at A follows something else on its line. */
static int trailing(const char *t, size_t a)
{
    while (a > 0 && t[a - 1] != '\n') {
        a--;
        if (t[a] != ' ' && t[a] != '\t')
            return 1;
    }
    return 0;
}

/* Whether only blanks and at most one line break lie in [A, B) of T. */
static int adjoining(const char *t, size_t a, size_t b)
{
    int lines = 0;
    for (size_t p = a; p < b; p++) {
        if (t[p] == '\n')
            lines++;
        else if (t[p] != ' ' && t[p] != '\t' && t[p] != '\r')
            return 0;
    }
    return lines <= 1;
}

typedef struct mark_block {
    span last;       /* its last comment                                  */
    int hit;         /* it names the part before                          */
    int marked;      /* it has a mark already (rewritten for the new part)  */
} mark_block;

/* After block B's last line: MARK, indented as that line. */
static int put_mark(planner *pl, const mark_block *b, const char *mark)
{
    const char *t = pl->sc->t;
    char ind[64];
    size_t p = b->last.b;
    if (!b->hit || b->marked)
        return 0;
    while (t[p] && t[p] != '\n')
        p++;
    indent_at(t, b->last.a, ind, sizeof ind);
    size_t need = strlen(ind) + strlen(mark) + 4;
    char *txt = malloc(need);
    if (txt)
        snprintf(txt, need, "%s%s%s%s", t[p] ? "" : "\n", ind, mark, t[p] ? "\n" : "");
    return add_edit(pl, t[p] ? p + 1 : p, t[p] ? p + 1 : p, txt);
}

/* A preset changed the part of kind K: every block of comments (lines of
 * comments one after another, or one after a statement) that names the
 * part before -- its preset's name, its own name, that name less a
 * "(...)" -- gets a line after it saying so, "# (deploysim: the motor is
 * now preset NAME, "TITLE"; the lines above were written for the motor
 * before it)"; such a line written before says the new part.
 * The lines of the part's own group (from ZONE.a to ZONE.b) are left to the
 * values: each comment there on a line a preset changes is rewritten. */
static int plan_marks(planner *pl, int k, span zone)
{
    const char *t = pl->sc->t, *grp = preset_kind_group((preset_kind)k);
    int nid = settings_find(grp, "name");
    const char *title = nid >= 0 && pl->d->text[nid][0] ? pl->d->text[nid] : pl->d->preset[k];
    const char *oldname = nid >= 0 ? pl->old->text[nid] : "";
    char mark[400], head[96], *ids[3] = { NULL, NULL, NULL };
    int rc = 0;
    snprintf(head, sizeof head, "# (deploysim: the %s is now preset ", grp);
    snprintf(mark, sizeof mark, "%s%s, \"%.120s\"; the lines above were written for the %s before it)",
             head, pl->d->preset[k], title, grp);
    const char *paren = strstr(oldname, " (");
    ids[0] = squeeze(pl->old->preset[k], strlen(pl->old->preset[k]));
    ids[1] = squeeze(oldname, strlen(oldname));
    ids[2] = squeeze(oldname, paren ? (size_t)(paren - oldname) : 0);
    mark_block b = { { 0, 0 }, 0, 0 };
    int open = 0;
    size_t pos = 0;
    span c;
    while (rc == 0 && next_comment(t, &pos, &c)) {
        int tr = trailing(t, c.a);
        if (tr && c.a >= zone.a && c.a < zone.b)
            continue;
        if (!open || tr || !adjoining(t, b.last.b, c.a)) {
            if (open)
                rc = put_mark(pl, &b, mark);
            memset(&b, 0, sizeof b);
            open = 1;
        }
        b.last = c;
        if (c.b - c.a >= strlen(head) && strncmp(t + c.a, head, strlen(head)) == 0) {
            b.marked = 1; /* the mark of the part before: of this one now */
            rc = add_edit(pl, c.a, c.b, strdup(mark));
            continue;
        }
        if (strncmp(t + c.a, "# (deploysim: ", 14) == 0)
            continue; /* another part's mark */
        char *said = squeeze(t + c.a, c.b - c.a);
        for (int i = 0; said && i < 3; i++)
            if (ids[i] && strlen(ids[i]) >= 6 && strstr(said, ids[i]))
                b.hit = 1;
        rc = said ? rc : -1;
        free(said);
    }
    if (rc == 0 && open)
        rc = put_mark(pl, &b, mark);
    for (int i = 0; i < 3; i++) {
        if (!ids[i])
            rc = -1;
        free(ids[i]);
    }
    return rc;
}

/* Comment C after statement M, whose value's new text is NEWN bytes long,
 * replaced by TXT (malloc'd; taken): in the column it had, where the new
 * value leaves room for it. */
static int put_comment(planner *pl, const node *M, span c, char *txt, size_t newn)
{
    const char *t = pl->sc->t;
    size_t gap = c.a - M->stmt.b, oldn = M->value.b - M->value.a;
    size_t pad = gap + oldn > newn + 1 ? gap + oldn - newn : 1;
    if (t[M->stmt.b] != ' ' || pad > 200)
        return add_edit(pl, c.a, c.b, txt); /* tabs, or far off: as it was */
    size_t need = pad + strlen(txt) + 1;
    char *padded = malloc(need);
    if (padded)
        snprintf(padded, need, "%*s%s", (int)pad, "", txt);
    free(txt);
    return add_edit(pl, M->stmt.b, c.b, padded);
}

/* The end of the line that holds offset P of T. */
static size_t line_end(const char *t, size_t p)
{
    while (t[p] && t[p] != '\n')
        p++;
    return p;
}

/* A preset's name changed to Q (its text) in the statement of node K: the
 * comment after it described the preset before; it says the new one's
 * title now, and what the line was and said. */
static int plan_preset_comment(planner *pl, int k, int kind, const char *q)
{
    const char *t = pl->sc->t, *grp = preset_kind_group((preset_kind)kind);
    const node *N = &pl->sc->n[k];
    int nid = settings_find(grp, "name");
    const char *title = nid >= 0 && pl->d->text[nid][0] ? pl->d->text[nid] : pl->d->preset[kind];
    const char *before = nid >= 0 && pl->old->text[nid][0] ? pl->old->text[nid] : pl->old->preset[kind];
    span c;
    if (!line_comment(t, N->stmt.b, &c))
        return 0;
    char *txt = was_comment(t, c, title, before, "", t + N->value.a, N->value.b - N->value.a);
    return txt ? put_comment(pl, N, c, txt, strlen(q)) : 0;
}

/* The preset names: replaced, or added first in their group.  Appends to
 * the plan; a preset changes many values, so the values wait for the next
 * pass. */
static int plan_presets(planner *pl)
{
    const char *t = pl->sc->t;
    for (int k = 0; k < 3; k++) {
        const char *grp = preset_kind_group((preset_kind)k);
        char q[200];
        if (!pl->d->preset[k][0] || strcmp(pl->d->preset[k], pl->old->preset[k]) == 0)
            continue;
        design_value_text_quote(pl->d->preset[k], q, sizeof q);
        int en = design_scan_entry(pl->sc, grp);
        int pm = design_scan_child(pl->sc, en, "preset");
        int rc;
        span zone = { 0, 0 }; /* the part's own statement, to its line's end */
        if (en >= 0)
            zone = (span){ pl->sc->n[en].stmt.a, line_end(t, pl->sc->n[en].stmt.b) };
        if (plan_marks(pl, k, zone) != 0)
            return -1;
        if (en >= 0 && pl->sc->n[en].kind == DESIGN_SCAN_SCALAR)
            rc = plan_preset_comment(pl, en, k, q) != 0 ? -1
               : add_edit(pl, pl->sc->n[en].value.a, pl->sc->n[en].value.b, strdup(q));
        else if (pm >= 0)
            rc = plan_preset_comment(pl, pm, k, q) != 0 ? -1
               : add_edit(pl, pl->sc->n[pm].value.a, pl->sc->n[pm].value.b, strdup(q));
        else if (en >= 0 && pl->sc->n[en].kind == DESIGN_SCAN_GROUP)
            rc = add_edit(pl, pl->sc->n[en].value.a + 1, pl->sc->n[en].value.a + 1,
                          dup_printf(" preset = %s;%s", q, ""));
        else if (en >= 0)
            return -1;
        else {
            size_t end = strlen(t);
            char *full = malloc(strlen(grp) + strlen(q) + 8);
            if (full)
                sprintf(full, "%s%s = %s;\n", end && t[end - 1] != '\n' ? "\n" : "", grp, q);
            rc = add_edit(pl, end, end, full);
        }
        if (rc != 0)
            return -1;
        pl->changed++;
    }
    return 0;
}

/* motor = "preset";  # note  ->  motor = {
 *     preset = "preset";  # note
 *     MEMBER  # COMMENT
 * };                     (the line's comment stays with the name) */
static int group_from_preset(planner *pl, int en, const char *member, const char *comment)
{
    const char *t = pl->sc->t;
    const node *E = &pl->sc->n[en];
    size_t p = E->value.b, eol;
    while (t[p] == ' ' || t[p] == '\t')
        p++;
    if (t[p] == ';' || t[p] == ',')
        p++;
    size_t after = p;
    while (t[p] == ' ' || t[p] == '\t')
        p++;
    int cmt = t[p] == '#' || (t[p] == '/' && t[p + 1] == '/');
    eol = after;
    if (cmt)
        while (t[eol] && t[eol] != '\n')
            eol++;
    size_t pl_ = E->value.b - E->value.a, cl = eol - after;
    size_t need = pl_ + cl + strlen(member) + strlen(comment) + 40;
    char *txt = malloc(need);
    if (!txt)
        return -1;
    snprintf(txt, need, "{\n    preset = %.*s;%.*s\n    %s  # %s\n};", (int)pl_, t + E->value.a, (int)cl,
             t + after, member, comment);
    pl->changed++;
    return add_edit(pl, E->value.a, eol, txt);
}

/* Value ID of line M (its new text NEWV) changed in a group whose preset
 * is new in this write: the comment after it was written for the part
 * before; "# from preset NAME (was VALUE: what it said)" now, or "# set over
 * preset NAME (...)" for a value typed after picking it, in the column it
 * had where the new value leaves room. */
static int plan_value_comment(planner *pl, settings_id id, const node *M, const char *newv)
{
    const char *t = pl->sc->t;
    int k = preset_kind_of_group(settings_table[id].group);
    char head[96];
    span c;
    if (k < 0 || strcmp(pl->orig->preset[k], pl->d->preset[k]) == 0 || !pl->d->preset[k][0] ||
        !line_comment(t, M->stmt.b, &c))
        return 0;
    snprintf(head, sizeof head, "preset %s (", pl->d->preset[k]);
    int from = strncmp(pl->d->origin[id], head, strlen(head)) == 0;
    snprintf(head, sizeof head, "%s preset %s", from ? "from" : "set over", pl->d->preset[k]);
    char *txt = was_comment(t, c, head, "from preset ", "set over preset ", t + M->value.a,
                            M->value.b - M->value.a);
    return txt ? put_comment(pl, M, c, txt, strlen(newv)) : 0;
}

/* The design's own values. */
static int plan_values(planner *pl)
{
    const char *t = pl->sc->t;
    const design *d = pl->d, *old = pl->old;
    for (int i = 0; i < S_COUNT; i++) {
        settings_id id = (settings_id)i;
        const settings_info *in = &settings_table[i];
        if (design_diff_same_value(d, old, id))
            continue;
        int en = design_scan_entry(pl->sc, in->group);
        int m = design_scan_child(pl->sc, en, in->name);
        if (m >= 0 && pl->sc->n[m].kind != DESIGN_SCAN_SCALAR)
            return -1;
        if (!d->given[id]) {
            /* a value that follows another key, or is derived from the
             * datasheet figures, follows them in the file too: taken out
             * of it where the file gives it */
            if (!old->given[id])
                continue;
            if (m >= 0) {
                if (delete_node(pl, m) != 0)
                    return -1;
                continue;
            }
            /* given by an @include or a preset: written out */
        }
        char val[400], member[600];
        if (!isfinite(design_get(d, id)) && in->type != SET_TEXT && in->type != SET_CHOICE)
            return -1; /* a value an included file gives, taken away: not by editing */
        if (m >= 0) {
            const node *M = &pl->sc->n[m];
            if (design_value_text_of(d, id, t + M->value.a, M->value.b - M->value.a, val, sizeof val) != 0)
                return -1;
            if (add_edit(pl, M->value.a, M->value.b, strdup(val)) != 0)
                return -1;
            pl->changed++;
            if (plan_value_comment(pl, id, M, val) != 0)
                return -1;
            continue;
        }
        if (design_value_text_of(d, id, NULL, 0, val, sizeof val) != 0)
            return -1;
        snprintf(member, sizeof member, "%s = %s;", in->name, val);
        if (en >= 0 && pl->sc->n[en].kind == DESIGN_SCAN_GROUP) {
            pl->changed++;
            if (insert_member(pl, en, member, in->help) != 0)
                return -1;
        } else if (en >= 0) {
            if (!made_now(pl, in->group) && group_from_preset(pl, en, member, in->help) != 0)
                return -1;
        } else if (!made_now(pl, in->group)) {
            size_t end = strlen(t);
            size_t need = strlen(member) + strlen(in->help) + strlen(in->group) + 32;
            char *txt = malloc(need);
            if (!txt)
                return -1;
            snprintf(txt, need, "%s\n%s = {\n    %s  # %s\n};\n", end && t[end - 1] != '\n' ? "\n" : "",
                     in->group, member, in->help);
            pl->changed++;
            if (add_edit(pl, end, end, txt) != 0)
                return -1;
        }
    }
    return 0;
}

/* The node at cases.CASE.GROUP.KEY or tolerances.GROUP.KEY (-1: none). */
static int node_at(const scan *sc, const char *const *names, int n)
{
    int g = 0;
    for (int i = 0; i < n && g >= 0; i++)
        g = design_scan_child(sc, g, names[i]);
    return g;
}

/* The named cases: each override rewritten, added or taken out. */
static int plan_cases(planner *pl)
{
    const char *t = pl->sc->t;
    const design *d = pl->d, *old = pl->old;
    char val[400], member[600];
    for (size_t c = 0; c < d->ncases; c++) {
        const design_case *dc = &d->cases[c], *oc = design_find_case(old, dc->name);
        for (size_t k = 0; k < dc->n; k++) {
            const design_override *o = &dc->o[k], *oo = design_diff_override(oc, o->key);
            const settings_info *in = &settings_table[o->key];
            if (oo && design_diff_same_bits(oo->value, o->value))
                continue;
            const char *path[4] = { "cases", dc->name, in->group, in->name };
            int m = node_at(pl->sc, path, 4);
            if (m >= 0) {
                const node *M = &pl->sc->n[m];
                if (M->kind != DESIGN_SCAN_SCALAR ||
                    design_value_text_number(o->key, o->value, t + M->value.a, M->value.b - M->value.a, val, sizeof val) != 0 ||
                    add_edit(pl, M->value.a, M->value.b, strdup(val)) != 0)
                    return -1;
                pl->changed++;
                continue;
            }
            if (design_value_text_number(o->key, o->value, NULL, 0, val, sizeof val) != 0)
                return -1;
            snprintf(member, sizeof member, "%s = %s;", in->name, val);
            if (insert_path(pl, path, 3, member) != 0)
                return -1;
        }
        for (size_t k = 0; oc && k < oc->n; k++) {
            if (design_diff_override(dc, oc->o[k].key))
                continue;
            const settings_info *in = &settings_table[oc->o[k].key];
            const char *path[4] = { "cases", dc->name, in->group, in->name };
            int m = node_at(pl->sc, path, 4);
            if (m < 0 || delete_node(pl, m) != 0)
                return -1; /* an included file's: not by editing this one */
        }
    }
    for (size_t c = 0; c < old->ncases; c++) {
        if (design_find_case(d, old->cases[c].name))
            continue;
        const char *path[2] = { "cases", old->cases[c].name };
        int m = node_at(pl->sc, path, 2);
        if (m < 0 || delete_node(pl, m) != 0)
            return -1;
    }
    return 0;
}

/* The tolerances: each band rewritten, added or taken out. */
static int plan_tolerances(planner *pl)
{
    const char *t = pl->sc->t;
    const design *d = pl->d, *old = pl->old;
    char val[400], member[600];
    for (size_t k = 0; k < d->ntol; k++) {
        const design_tolerance *dt = &d->tol[k], *ot = design_diff_tolerance(old, dt->key);
        const settings_info *in = &settings_table[dt->key];
        if (design_diff_same_tolerance(dt, ot))
            continue;
        const char *path[3] = { "tolerances", in->group, in->name };
        int m = node_at(pl->sc, path, 3);
        if (m >= 0) {
            const node *M = &pl->sc->n[m];
            if (M->kind != DESIGN_SCAN_SCALAR ||
                design_value_text_tolerance(dt, t + M->value.a, M->value.b - M->value.a, val, sizeof val) != 0 ||
                add_edit(pl, M->value.a, M->value.b, strdup(val)) != 0)
                return -1;
            pl->changed++;
            continue;
        }
        if (design_value_text_tolerance(dt, NULL, 0, val, sizeof val) != 0)
            return -1;
        snprintf(member, sizeof member, "%s = %s;", in->name, val);
        if (insert_path(pl, path, 2, member) != 0)
            return -1;
    }
    for (size_t k = 0; k < old->ntol; k++) {
        if (design_diff_tolerance(d, old->tol[k].key))
            continue;
        const settings_info *in = &settings_table[old->tol[k].key];
        const char *path[3] = { "tolerances", in->group, in->name };
        int m = node_at(pl->sc, path, 3);
        if (m >= 0) {
            if (delete_node(pl, m) != 0)
                return -1;
            continue;
        }
        /* an included file's band: a band of 0 takes it away */
        snprintf(member, sizeof member, "%s = \"0 %%\";", in->name);
        if (insert_path(pl, path, 2, member) != 0)
            return -1;
    }
    return 0;
}

/* One pass: the presets first (alone: they change many values), then the
 * values, the cases and the tolerances. */
static int plan(planner *pl)
{
    if (plan_presets(pl) != 0)
        return -1;
    if (pl->ned > 0)
        return 0;
    if (plan_values(pl) != 0 || plan_cases(pl) != 0 || plan_tolerances(pl) != 0)
        return -1;
    return 0;
}

ds_status design_edit_text(const design *d, const char *text, const char *name, char **out,
                           int *nchanged, diag *e)
{
    ds_status st = DS_OK;
    design *old = malloc(sizeof *old), *orig = malloc(sizeof *orig);
    planner *pl = malloc(sizeof *pl);
    scan sc = { NULL, 0, malloc(DESIGN_SCAN_NODES_MAX * sizeof(node)), 0 };
    int changed = 0;
    char *cur = strdup(text), why[200];
    *out = NULL;
    if (!old || !orig || !pl || !sc.n || !cur) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    /* pass after pass (a group made in one takes its other keys in the
     * next) until nothing is left to change; then the check */
    for (int pass = 0;; pass++) {
        design_init(old);
        if (design_load_string(old, cur, name, e) != DS_OK) {
            st = pass == 0 ? DS_ERR_INPUT
                           : diag_fail(e, DS_ERR_INPUT, "%s: editing it in place would break it; "
                                       "write to a new file", name);
            goto cleanup;
        }
        if (pass == MAX_PASSES)
            break;
        if (pass == 0)
            *orig = *old;
        sc.t = cur;
        if (design_scan_text(&sc) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s: its layout is beyond the in-place editor (more than %d "
                           "settings or %d levels); write to a new file", name, DESIGN_SCAN_NODES_MAX, DESIGN_SCAN_DEPTH_MAX);
            goto cleanup;
        }
        memset(pl, 0, sizeof *pl);
        pl->d = d;
        pl->old = old;
        pl->orig = orig;
        pl->sc = &sc;
        int rc = plan(pl);
        if (rc != 0) {
            for (int i = 0; i < pl->ned; i++)
                free(pl->ed[i].text);
            st = diag_fail(e, DS_ERR_INPUT, "%s: a change cannot be made in place; write to a new file", name);
            goto cleanup;
        }
        if (pl->ned == 0)
            break;
        changed += pl->changed;
        char *next = apply_edits(cur, pl->ed, pl->ned);
        for (int i = 0; i < pl->ned; i++)
            free(pl->ed[i].text);
        if (!next) {
            st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
            goto cleanup;
        }
        free(cur);
        cur = next;
    }
    if (design_diff_first(d, old, why, sizeof why)) {
        st = diag_fail(e, DS_ERR_INPUT, "%s: %s would not read back the same after editing in place; write to a "
                       "new file", name, why);
        goto cleanup;
    }
    *out = cur;
    cur = NULL;
    if (nchanged)
        *nchanged = changed;
cleanup:
    free(cur);
    free(old);
    free(orig);
    free(pl);
    free(sc.n);
    return st;
}

static ds_status read_text(const char *path, char **text, diag *e)
{
    struct stat sb;
    FILE *f = NULL;
    *text = NULL;
    if (stat(path, &sb) != 0)
        return diag_fail(e, DS_ERR_IO, "cannot read %s: %s", path, strerror(errno));
    if (!S_ISREG(sb.st_mode))
        return diag_fail(e, DS_ERR_IO, "%s: not a regular file", path);
    if (sb.st_size > EDIT_FILE_MAX)
        return diag_fail(e, DS_ERR_INPUT, "%s: too large for a design file", path);
    if (!(f = fopen(path, "rb")))
        return diag_fail(e, DS_ERR_IO, "cannot read %s: %s", path, strerror(errno));
    char *buf = malloc((size_t)sb.st_size + 1);
    size_t n = buf ? fread(buf, 1, (size_t)sb.st_size, f) : 0;
    int bad = !buf || ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return diag_fail(e, DS_ERR_IO, "cannot read %s", path);
    }
    buf[n] = '\0';
    if (strlen(buf) != n) {
        free(buf);
        return diag_fail(e, DS_ERR_INPUT, "%s: holds a NUL byte: not a design file", path);
    }
    *text = buf;
    return DS_OK;
}

ds_status design_edit_write(const design *d, const char *path, int *nchanged, diag *e)
{
    outfile o;
    ds_status st = design_validate(d, e);
    if (st != DS_OK)
        return st;
    if ((st = outfile_open(&o, path, 1, e)) != DS_OK)
        return st;
    if ((st = design_edit_copy(d, path, path, o.fp, nchanged, e)) != DS_OK) {
        outfile_abort(&o);
        return st;
    }
    return outfile_commit(&o, e);
}

ds_status design_edit_copy(const design *d, const char *from, const char *to, FILE *fp, int *nchanged, diag *e)
{
    char *text = NULL, *edited = NULL;
    ds_status st = design_validate(d, e);
    if (st != DS_OK)
        return st;
    if ((st = read_text(from, &text, e)) != DS_OK)
        return st;
    st = design_edit_text(d, text, to, &edited, nchanged, e);
    free(text);
    if (st != DS_OK)
        return st;
    fputs(edited, fp);
    free(edited);
    return DS_OK;
}
