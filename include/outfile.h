/* outfile: write a file atomically.  Output goes to a temporary file in the
 * target's folder, which is flushed, synced and renamed over the target on
 * commit, or removed on abort: a reader never sees half a file, and a
 * failed export leaves nothing behind. */
#ifndef DEPLOYSIM_OUTFILE_H
#define DEPLOYSIM_OUTFILE_H

#include <stdio.h>
#include "diag.h"

typedef struct outfile {
    FILE *fp;            /* write here between open and commit/abort      */
    char path[1024];     /* the target                                    */
    char tmp[1040];      /* the temporary file beside it                  */
} outfile;

/* Open a temporary file for PATH.  Unless FORCE, an existing PATH is an
 * error ("exists; use --force to overwrite"). */
ds_status outfile_open(outfile *o, const char *path, int force, diag *e);

/* Flush, fsync, close and rename into place.  On failure the temporary file
 * is removed and the target is untouched. */
ds_status outfile_commit(outfile *o, diag *e);

/* Close and remove the temporary file. */
void outfile_abort(outfile *o);

#endif
