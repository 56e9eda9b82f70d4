/* SPDX-License-Identifier: MIT */
/* design_scan: a design file's text scanned, for editing in place
 * (design_edit), into a tree of its settings -- groups within groups,
 * lists and arrays kept whole -- with the byte span of every value and
 * statement.  libconfig's syntax: comments #, //, / * * /, strings with
 * escapes and concatenation, = or :, ; or ,; "@include" lines are skipped
 * (the loader's).  No state but the scan itself: reentrant. */
#ifndef DEPLOYSIM_DESIGN_SCAN_H
#define DEPLOYSIM_DESIGN_SCAN_H

#include <stddef.h>

#define DESIGN_SCAN_NODES_MAX 8192    /* settings of one file             */
#define DESIGN_SCAN_DEPTH_MAX 16      /* groups within groups             */

typedef struct design_scan_span { size_t a, b; } design_scan_span; /* bytes [a, b) of the text */

enum { DESIGN_SCAN_SCALAR, DESIGN_SCAN_GROUP, DESIGN_SCAN_LIST };

/* One setting of the file: a scalar, a group (name = { ... }) or a list or
 * array (kept as it is); node 0 is the file itself, a group. */
typedef struct design_scan_node {
    char name[64];
    int kind;                     /* DESIGN_SCAN_*                            */
    design_scan_span value;       /* the value (a group: from '{' to after '}') */
    design_scan_span stmt;        /* from the name to after its ';' or ','    */
    size_t close;                 /* a group: offset of its '}' (the file: its end) */
    int parent, child, last, next; /* the tree: nodes' indices, -1 for none   */
} design_scan_node;

/* A scan of text T. */
typedef struct design_scan {
    const char *t;                /* the text (NUL-terminated)                */
    size_t pos;                   /* where the scan is                        */
    design_scan_node *n;          /* DESIGN_SCAN_NODES_MAX of them, the caller's */
    int nn;                       /* nodes used                               */
} design_scan;

/* Every setting of S->t into S->n; 0, or -1 when it is not libconfig's
 * syntax or holds more than DESIGN_SCAN_NODES_MAX settings or
 * DESIGN_SCAN_DEPTH_MAX levels. */
int design_scan_text(design_scan *s);

/* The member NAME of group G (-1: none, or G is none or not a group). */
int design_scan_child(const design_scan *s, int g, const char *name);

/* The file's top-level setting NAME (-1: none). */
int design_scan_entry(const design_scan *s, const char *name);

#endif
