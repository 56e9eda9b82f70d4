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
    DS_ERR_INTERRUPTED = 6, /* the user asked the work to stop (Ctrl-C, SIGTERM,
                          SIGHUP: progress.h); what was done is reported     */
    DS_ERR_NEEDS_VALUE = 7 /* a value must be typed: nothing can propose one
                          (a nudge of a 0 that nothing related sizes a step
                          for); an input error (exit 2) that the screen
                          answers by asking for the value                  */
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
 * a run but must stay visible in every summary.  Each carries, beside its
 * text, what it is (its code) and the settings it concerns (settings_id
 * values, settings.h), filled where the warning is made: the screen marks
 * those rows from them and no code reads the text back. */
typedef enum diag_warning_code {
    DIAG_W_OTHER = 0,           /* a face's own (calibration, the trade, ...) */
    DIAG_W_LIMITS_CONTRADICT,   /* a lower requirement above its upper one   */
    DIAG_W_KE_KT,               /* k_e and k_t disagree in SI                */
    DIAG_W_R_DATASHEET,         /* R against nominal_voltage / stall_current */
    DIAG_W_TAU_M,               /* the mechanical time constant against
                                   R J / (k_e k_t)                           */
    DIAG_W_SPRING_FRICTION,     /* the spring at the latch below the friction */
    DIAG_W_PRELOAD_LATCH,       /* the preload angle not beyond the latch    */
    DIAG_W_MARGIN_ECSS,         /* the ECSS motorisation margin below its
                                   requirement (0 without one)               */
    DIAG_W_MARGIN_NASA,         /* the NASA torque margin below it           */
    /* a run's own (run_warnings): DIAG_W_RUN_FIRST .. DIAG_W_RUN_LAST */
    DIAG_W_RUN_FELL_BACK,       /* "auto" gave the reduced model's result    */
    DIAG_W_RUN_ENERGY,          /* the energy balance does not close         */
    DIAG_W_RUN_GEAR_PEAK,       /* the gearhead's torque above its peak rating */
    DIAG_W_RUN_GEAR_RATED,      /* above its rated torque                    */
    DIAG_W_RUN_NO_LATCH,        /* the panel does not latch                  */
    DIAG_W_COUNT
} diag_warning_code;
#define DIAG_W_RUN_FIRST DIAG_W_RUN_FELL_BACK
#define DIAG_W_RUN_LAST DIAG_W_RUN_NO_LATCH

#define DIAG_MAX_WARNINGS 16
#define DIAG_WARN_KEYS 4     /* settings one warning concerns, at most       */
typedef struct diag_warnings {
    size_t n;
    size_t dropped;                  /* warnings beyond DIAG_MAX_WARNINGS */
    char msg[DIAG_MAX_WARNINGS][320];
    diag_warning_code code[DIAG_MAX_WARNINGS]; /* each warning's code    */
    size_t nkeys[DIAG_MAX_WARNINGS];           /* how many keys it has   */
    int keys[DIAG_MAX_WARNINGS][DIAG_WARN_KEYS]; /* the settings_id values
                                        it concerns, in the order named  */
} diag_warnings;

/* Threads: diag_warn, diag_warn_about, diag_warn_copy, diag_warn_append and
 * diag_warn_concerns are reentrant, each on a diag_warnings of its own (the
 * Monte Carlo's, the worst case's and run_family's workers call them). */

/* A warning of code DIAG_W_OTHER that concerns no setting. */
void diag_warn(diag_warnings *w, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A warning of code CODE concerning the settings KEYS (settings_id values
 * ended by -1: DIAG_KEYS(...) writes the list; NULL: none); the keys
 * beyond DIAG_WARN_KEYS are left out. */
void diag_warn_about(diag_warnings *w, diag_warning_code code, const int *keys, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
#define DIAG_KEYS(...) ((const int[]){ __VA_ARGS__, -1 })

/* Warning K of SRC appended to W with its code and keys, its text after
 * "CTX: " (CTX NULL or empty: as it is). */
void diag_warn_copy(diag_warnings *w, const diag_warnings *src, size_t k, const char *ctx);

/* Every warning of SRC appended to W as diag_warn_copy does (W's own
 * dropped count grows by SRC's). */
void diag_warn_append(diag_warnings *w, const diag_warnings *src, const char *ctx);

/* Whether warning K of W concerns setting KEY. */
int diag_warn_concerns(const diag_warnings *w, size_t k, int key);

#endif
