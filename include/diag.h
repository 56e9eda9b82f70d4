/* SPDX-License-Identifier: MIT */
/* diag: status codes and the one path by which the core reports a message.
 * Core functions never print and never exit: they return a ds_status and,
 * on failure, leave a one-line message in a diag that the caller shows. */
#ifndef DEPLOYSIM_DIAG_H
#define DEPLOYSIM_DIAG_H

#include <stddef.h>
#include <stdio.h>

typedef enum ds_status {
    DS_OK = 0,
    DS_ERR_SOLVER = 1, /* the solver failed (step limit, non-finite state)  */
    DS_ERR_INPUT = 2,  /* bad usage or bad input (file, key, value, unit)   */
    DS_ERR_IO = 3,     /* a file could not be read or written               */
    DS_ERR_NOMEM = 4,
    DS_ERR_PIPE = 5,   /* the reader of the results went away (EPIPE): a
                          filter stops quietly, as SIGPIPE would stop it     */
    DS_ERR_INTERRUPTED = 6 /* the user asked the work to stop (Ctrl-C, SIGTERM,
                          SIGHUP: progress.h); what was done is reported     */
} ds_status;

typedef struct diag {
    char msg[1024];    /* "file:line: key: what is wrong", or empty          */
} diag;

/* Set D's message (printf format) and return STATUS, so that a caller can
 * write  return diag_fail(e, DS_ERR_INPUT, "%s:%d: %s: ...", ...);  */
ds_status diag_fail(diag *d, ds_status status, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* The process exit status for STATUS: 0, 1 (solver) or 2 (input, I/O);
 * DS_ERR_PIPE: 128 + SIGPIPE (141), the shell's status of a SIGPIPE death,
 * which main then makes a real one; DS_ERR_INTERRUPTED: 128 + SIGINT (130),
 * which main makes 128 + the signal that asked (progress_exit_status). */
int diag_exit_code(ds_status status);

/* Writing WHAT ("the results") to FP failed with errno: DS_ERR_PIPE when
 * its reader went away (EPIPE, or FP a pipe without a reader now), else
 * DS_ERR_IO with "cannot write WHAT: why". */
ds_status diag_write_failed(diag *d, FILE *fp, const char *what);

/* For the front ends: show D's message for STATUS on ERR ("deploysim:
 * ..."), except for DS_ERR_PIPE, which stops quietly; returns
 * diag_exit_code(STATUS). */
int diag_report(FILE *err, ds_status status, const diag *d);

/* Warnings carried with a design or a result: physics checks that do not stop
 * a run but must stay visible in every summary. */
#define DIAG_MAX_WARNINGS 16
typedef struct diag_warnings {
    size_t n;
    size_t dropped;                  /* warnings beyond DIAG_MAX_WARNINGS */
    char msg[DIAG_MAX_WARNINGS][320];
} diag_warnings;

void diag_warn(diag_warnings *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

#endif
