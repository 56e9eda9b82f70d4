/* SPDX-License-Identifier: MIT */
/* outfile: write a file atomically.  Output goes to a temporary file in the
 * target's folder, which is flushed, synced and moved into place on commit,
 * or removed on abort: a reader never sees half a file, and a failed export
 * leaves nothing behind.  A target that did not exist when it was opened is
 * committed without replacing anything (link(), so of several writers racing
 * for one new name exactly one wins); one that existed is replaced only with
 * FORCE, and only if it is still the file that was checked.
 *
 * The one temp-file guard: while a temporary file is open, SIGINT, SIGTERM,
 * SIGHUP and SIGQUIT remove it before they end the program.  The guard takes
 * only signals whose action is the default (it would kill the program with
 * the file left behind): an ignored signal (nohup) stays ignored, and a
 * handler the program installed (Ctrl-C in progress.c, the screen's) is kept,
 * as that code ends through the normal path, which commits or aborts. */
#ifndef DEPLOYSIM_OUTFILE_H
#define DEPLOYSIM_OUTFILE_H

#include <stdio.h>
#include <sys/types.h>
#include "diag.h"

typedef struct outfile {
    FILE *fp;            /* write here between open and commit/abort      */
    char path[1024];     /* the target                                    */
    char tmp[1040];      /* the temporary file beside it                  */
    int replace;         /* 1: the target existed (FORCE): rename over it */
    dev_t dev;           /* the existing target's device and inode, to   */
    ino_t ino;           /* see at commit that it is still the same file */
    int guard;           /* 1 + the guard's slot holding tmp, or 0        */
} outfile;

/* Open a temporary file for PATH.  Unless FORCE, an existing PATH is an
 * error ("exists; use --force to overwrite"); a symbolic link counts as
 * existing even when it is dangling or a loop.  A target that is this
 * process's own standard output or error is refused even with FORCE. */
ds_status outfile_open(outfile *o, const char *path, int force, diag *e);

/* What outfile_open would refuse at PATH now (an existing file without
 * FORCE, a name too long, ...), with its message, making nothing: for a
 * command to refuse a file before its work, long before it opens it. */
ds_status outfile_check(const char *path, int force, diag *e);

/* Flush, fsync, close and move into place.  On failure (a write error, or a
 * new target that appeared meanwhile, or an existing one replaced by another
 * file) the temporary file is removed and the target is untouched. */
ds_status outfile_commit(outfile *o, diag *e);

/* Close and remove the temporary file. */
void outfile_abort(outfile *o);

/* Whether paths A and B name one file: the same device and inode when it
 * exists, else the same name in the same folder (after following symbolic
 * links, dangling ones included). */
int outfile_same_target(const char *a, const char *b);

/* A fingerprint of the bytes file PATH holds now (64-bit FNV-1a of its
 * contents, its length mixed in) into *FP: whether it changed since it was
 * read, by its contents rather than its time.  0, or -1 when it cannot be
 * read. */
int outfile_fingerprint(const char *path, unsigned long long *fp);

/* One output of a command: the option that names it ("--report") and its
 * path; NOTE, when not NULL, names it in messages instead of the path
 * ("r.md's figure r-deployment.svg"). */
typedef struct outfile_name {
    const char *option;
    const char *path;
    const char *note;
} outfile_name;

/* Refuse (DS_ERR_INPUT) when two of the N outputs are one file (as
 * outfile_same_target decides), naming both options: for a command to call
 * before it writes anything.  Entries with a NULL path are skipped. */
ds_status outfile_check_distinct(const outfile_name *names, size_t n, diag *e);

/* The message of a writer that failed on O's stream with DS_ERR_IO (E
 * holds "cannot write the SVG: ..."), as "PATH: cannot write the SVG: ...";
 * other failures are left as they are.  Returns ST. */
ds_status outfile_failed(const outfile *o, ds_status st, diag *e);

#endif
