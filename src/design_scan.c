/* SPDX-License-Identifier: MIT */
/* design_scan: a design file's text scanned into a tree of its settings
 * with their byte spans (see include/design_scan.h).  Reentrant. */
#include "design_scan.h"

#include <string.h>

typedef design_scan_span span;
typedef design_scan_node node;
typedef design_scan scan;

/* Past blanks, comments and @include lines. */
static void skip_blank(scan *s)
{
    const char *t = s->t;
    for (;;) {
        char c = t[s->pos];
        if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v') {
            s->pos++;
        } else if (c == '#' || (c == '/' && t[s->pos + 1] == '/') || c == '@') {
            while (t[s->pos] && t[s->pos] != '\n')
                s->pos++; /* comments; @include lines are the loader's */
        } else if (c == '/' && t[s->pos + 1] == '*') {
            const char *end = strstr(t + s->pos + 2, "*/");
            s->pos = end ? (size_t)(end - t) + 2 : strlen(t);
        } else {
            return;
        }
    }
}

/* Whether C may be in a setting's name (FIRST: begin it). */
static int name_char(char c, int first)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '*' ||
           (!first && ((c >= '0' && c <= '9') || c == '_' || c == '-'));
}

/* A setting's name into BUF: 0, or -1 (none, or too long). */
static int read_name(scan *s, char *buf, size_t len)
{
    size_t start = s->pos;
    if (!name_char(s->t[s->pos], 1))
        return -1;
    while (name_char(s->t[s->pos], 0))
        s->pos++;
    size_t n = s->pos - start;
    if (n >= len)
        return -1;
    memcpy(buf, s->t + start, n);
    buf[n] = '\0';
    return 0;
}

/* A scalar value: strings (adjacent ones concatenate) or a bare token. */
static int read_scalar(scan *s, span *v)
{
    const char *t = s->t;
    v->a = s->pos;
    if (t[s->pos] == '"') {
        for (;;) {
            s->pos++;
            while (t[s->pos] && t[s->pos] != '"') {
                if (t[s->pos] == '\\' && t[s->pos + 1])
                    s->pos++;
                s->pos++;
            }
            if (t[s->pos] != '"')
                return -1;
            s->pos++;
            v->b = s->pos;
            size_t save = s->pos;
            skip_blank(s);
            if (t[s->pos] != '"') {
                s->pos = save;
                return 0;
            }
        }
    }
    while (t[s->pos] && !strchr(" \t\r\n;,}{#/()[]\"", t[s->pos]))
        s->pos++;
    v->b = s->pos;
    return v->b > v->a ? 0 : -1;
}

/* A list ( ... ) or array [ ... ], whatever it holds, as one span. */
static int read_list(scan *s, span *v)
{
    const char *t = s->t;
    int depth = 0;
    v->a = s->pos;
    for (;;) {
        skip_blank(s);
        char c = t[s->pos];
        if (!c)
            return -1;
        if (c == '"') {
            span str;
            if (read_scalar(s, &str) != 0)
                return -1;
            continue;
        }
        if (c == '(' || c == '[' || c == '{') {
            if (++depth > DESIGN_SCAN_DEPTH_MAX)
                return -1;
        } else if (c == ')' || c == ']' || c == '}') {
            if (--depth == 0) {
                s->pos++;
                v->b = s->pos;
                return 0;
            }
        }
        s->pos++;
    }
}

/* Past the statement's ';' or ',', if it has one. */
static void end_statement(scan *s)
{
    size_t save = s->pos;
    skip_blank(s);
    if (s->t[s->pos] == ';' || s->t[s->pos] == ',')
        s->pos++;
    else
        s->pos = save;
}

/* A new node, the last member of PARENT (-1: the root); -1 when full. */
static int new_node(scan *s, int parent)
{
    if (s->nn == DESIGN_SCAN_NODES_MAX)
        return -1;
    int k = s->nn++;
    memset(&s->n[k], 0, sizeof s->n[k]);
    s->n[k].child = s->n[k].last = s->n[k].next = -1;
    s->n[k].parent = parent;
    if (parent >= 0) {
        if (s->n[parent].last >= 0)
            s->n[s->n[parent].last].next = k;
        else
            s->n[parent].child = k;
        s->n[parent].last = k;
    }
    return k;
}

/* The members of group G, up to its '}' (the file: to its end). */
static int scan_members(scan *s, int g, int depth)
{
    const char *t = s->t;
    if (depth > DESIGN_SCAN_DEPTH_MAX)
        return -1;
    for (;;) {
        skip_blank(s);
        if (g == 0 ? !t[s->pos] : t[s->pos] == '}') {
            s->n[g].close = s->pos;
            return 0;
        }
        if (!t[s->pos])
            return -1;
        int k = new_node(s, g);
        if (k < 0)
            return -1;
        node *m = &s->n[k];
        m->stmt.a = s->pos;
        if (read_name(s, m->name, sizeof m->name) != 0)
            return -1;
        skip_blank(s);
        if (t[s->pos] != '=' && t[s->pos] != ':')
            return -1;
        s->pos++;
        skip_blank(s);
        if (t[s->pos] == '{') {
            s->n[k].kind = DESIGN_SCAN_GROUP;
            s->n[k].value.a = s->pos++;
            if (scan_members(s, k, depth + 1) != 0)
                return -1;
            s->n[k].value.b = ++s->pos;
        } else if (t[s->pos] == '(' || t[s->pos] == '[') {
            s->n[k].kind = DESIGN_SCAN_LIST;
            if (read_list(s, &s->n[k].value) != 0)
                return -1;
        } else if (read_scalar(s, &s->n[k].value) != 0) {
            return -1;
        }
        end_statement(s);
        s->n[k].stmt.b = s->pos;
    }
}

int design_scan_text(scan *s)
{
    s->nn = 0;
    s->pos = 0;
    int root = new_node(s, -1);
    s->n[root].kind = DESIGN_SCAN_GROUP;
    return scan_members(s, root, 0);
}

int design_scan_child(const scan *s, int g, const char *name)
{
    if (g < 0 || s->n[g].kind != DESIGN_SCAN_GROUP)
        return -1;
    for (int k = s->n[g].child; k >= 0; k = s->n[k].next)
        if (strcmp(s->n[k].name, name) == 0)
            return k;
    return -1;
}

int design_scan_entry(const scan *s, const char *name)
{
    return design_scan_child(s, 0, name);
}
