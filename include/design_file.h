/* SPDX-License-Identifier: MIT */
/* design_file: a design file's text before libconfig parses it: the file
 * read whole (a regular text file of at most DESIGN_FILE_MAX bytes, no NUL,
 * a final newline, no byte order mark), its settings counted, an integer
 * too wide for libconfig 1.5 found, its "@include" lines found and blanked,
 * and an include's path resolved.  design_read loads what it gives.  No
 * state: every function is reentrant. */
#ifndef DEPLOYSIM_DESIGN_FILE_H
#define DEPLOYSIM_DESIGN_FILE_H

#include <stddef.h>
#include "diag.h"

#define DESIGN_FILE_MAX (1L << 20)    /* bytes of one file; a design is a
                                         few kB                            */
#define DESIGN_FILE_PATH_MAX 1024     /* = sizeof ((design *)0)->path      */

/* Read PATH whole into *TEXT (malloc'd, NUL-terminated, ending in a
 * newline, without a UTF-8 byte order mark).  Returns 0 or an errno:
 * EINVAL not a regular file, EISDIR a folder, EFBIG larger than
 * DESIGN_FILE_MAX, EILSEQ a NUL byte (not a text file). */
int design_file_read(const char *path, char **text);

/* Settings and list items of TEXT (outside strings and comments): its '=',
 * ':' and ','.  *AT_LINE receives the line where the count passes MAX, or 0. */
long design_file_count_entries(const char *t, long max, int *at_line);

/* An integer literal of T (outside strings and comments) that libconfig
 * 1.5 would silently wrap: beyond 32 bits, or 64 with an L suffix.  Its
 * line (its text into TOK, *HEX whether it is hexadecimal), or 0. */
int design_file_wide_integer(const char *t, char *tok, size_t len, int *hex);

/* One "@include" line of a file. */
typedef struct design_file_include {
    int line;                         /* its line in the file               */
    char path[DESIGN_FILE_PATH_MAX];  /* the path as written                */
} design_file_include;

/* The "@include" lines of TEXT (file NAME, for messages), blanked in TEXT,
 * into *INCS (malloc'd, *N of them).  DS_ERR_INPUT for a malformed one. */
ds_status design_file_includes(char *text, const char *name, design_file_include **incs, size_t *n,
                               diag *e);

/* PATH as written in an @include of FROM: relative to FROM's folder, into
 * OUT.  Returns 0, or -1 if it does not fit in LEN. */
int design_file_resolve_include(const char *from, const char *path, char *out, size_t len);

#endif
