/* SPDX-License-Identifier: MIT */
/* ui_recovery: the screen's recovery file, without curses.  When the screen
 * is hung up or killed with unsaved changes, the design goes to a file of
 * its own session -- $XDG_STATE_HOME/deploysim (else ~/.local/state/
 * deploysim, made 0700) /recovery-<design name>-<start time>-<pid>.cfg --
 * whose first lines name the design file and the time; it is written like
 * every output (src/outfile.c: a new file only, never through a symbolic
 * link, temporary file + rename).  The next screen on the same design
 * offers the newest such file once (it is renamed *.seen.cfg then). */
#ifndef DEPLOYSIM_UI_RECOVERY_H
#define DEPLOYSIM_UI_RECOVERY_H

#include <stddef.h>
#include <time.h>

#include "design.h"
#include "diag.h"

#define UI_RECOVERY_HEADER "# deploysim recovery file of: "

typedef struct ui_recovery {
    char dir[900];        /* the state folder ("" when HOME is not set)   */
    char path[1024];      /* this session's file                          */
    char design[1024];    /* the design file, absolute ("" for none)      */
    char why[160];        /* why there is no path, when init gave -2      */
} ui_recovery;

/* Name this session's file for the design at DESIGN_PATH (NULL or "":
 * none), started at START by process PID.  -1 when there is no state
 * folder to name (neither XDG_STATE_HOME nor HOME), -2 when the one named
 * is too long for it (R->why says which; never a cut name, another
 * folder): R->path is "" then. */
int ui_recovery_init(ui_recovery *r, const char *design_path, time_t start, long pid);

/* Write D to this session's file (the folder made 0700 if missing; one that
 * is a symbolic link or not the user's is refused), with a header naming
 * the design file and the time.  On failure nothing is left behind and E
 * says why, naming the file. */
ds_status ui_recovery_write(const ui_recovery *r, const design *d, diag *e);

/* The newest recovery file of another session of the same design, not yet
 * offered: 1 with its path in BUF, else 0. */
int ui_recovery_find(const ui_recovery *r, char *buf, size_t len);

/* Mark the file at PATH offered (renamed *.seen.cfg); its new name goes to
 * BUF (PATH itself when it cannot be renamed). */
void ui_recovery_mark_seen(const char *path, char *buf, size_t len);

#endif
