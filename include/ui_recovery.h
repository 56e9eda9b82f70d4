/* SPDX-License-Identifier: MIT */
/* ui_recovery: the screen's recovery file, without curses.  When the screen
 * is hung up or killed with unsaved changes, the design goes to a file of
 * its own session -- $XDG_STATE_HOME/deploysim (else ~/.local/state/
 * deploysim, made 0700) /recovery-<design name>-<start time>-<pid>.cfg --
 * whose first lines name the design file and the time; it is written like
 * every output (src/outfile.c: a new file only, never through a symbolic
 * link, temporary file + rename).  Every later screen on the same design
 * lists every such file (newest first) until it is written back: opening
 * one puts its changes on the sheet of the design it names, and writing
 * them into that design removes the file. */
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

/* Every recovery file of other sessions of the same design, newest first,
 * at most MAX (and UI_RECOVERY_LIST_MAX) of them into NAMES: how many. */
#define UI_RECOVERY_LIST_MAX 16
typedef struct ui_recovery_name {
    char path[1024];
} ui_recovery_name;
size_t ui_recovery_list(const ui_recovery *r, ui_recovery_name *names, size_t max);

/* Whether the file at PATH is a recovery file: 1 with the design it is of
 * (its header's absolute path, or "(a new design)") in BUF, else 0. */
int ui_recovery_design_of(const char *path, char *buf, size_t len);

/* Remove the recovery file at PATH (its changes were written back): 0, or
 * -1 when it is not one or cannot be removed. */
int ui_recovery_remove(const char *path);

#endif
