/* SPDX-License-Identifier: MIT */
/* progress: signs of life during long batch work, and a clean stop on
 * Ctrl-C, SIGTERM or SIGHUP.
 *
 * Plain runs: while a run has taken more than PROGRESS_AFTER_S seconds, a
 * line on the terminal (stderr, only when it is one) says which run it is
 * and how far its simulated time has come; the line is cleared when the run
 * ends.  Studies (solve, design window, worst case, Monte Carlo, report,
 * calibration): progress_study draws a line of the caller's text (runs so
 * far, of how many, time left) once the study has taken that long.
 *
 * The first of SIGINT, SIGTERM and SIGHUP only sets a flag that
 * progress_tick and progress_interrupted report, so the caller stops at
 * the next run and finishes cleanly (what is done printed, temporary files
 * removed, exit status 128 + the signal: progress_exit_status); a second one
 * does what the handler before did (usually: remove the temporary file and
 * die).  A signal that was ignored when the program started (a background
 * job, nohup) stays ignored. */
#ifndef DEPLOYSIM_PROGRESS_H
#define DEPLOYSIM_PROGRESS_H

#include <stddef.h>
#include <stdio.h>

#define PROGRESS_AFTER_S 1.0     /* work this long gets a progress line
                                    ($DEPLOYSIM_PROGRESS_AFTER overrides)  */
#define PROGRESS_EVERY_S 0.25    /* redraw interval                        */

/* Start: RUNS runs to come (0 for a study); TTY the terminal to draw on, or
 * NULL for none.  Installs the signal handlers. */
void progress_begin(FILE *tty, size_t runs);

/* The batch has RUNS runs (known after a search that comes first). */
void progress_runs(size_t runs);

/* Run K (0-based) of the batch starts: R_EXT ohm, up to MAX_TIME s. */
void progress_run(size_t k, double r_ext, double max_time);

/* The run has reached simulated time T (call it from the model's sample
 * callback, as often as it likes: it is cheap).  Returns 1 once a stop
 * was asked: stop the run. */
int progress_tick(double t);

/* The run ended: clear the progress line if one was drawn. */
void progress_run_end(void);

/* A study's line: TEXT (printf FMT) after "deploysim: ", with the seconds
 * since progress_begin and "Ctrl-C stops" appended; drawn only on the
 * terminal, once the study has taken PROGRESS_AFTER_S, at most every
 * PROGRESS_EVERY_S (progress_study_due says whether it would be drawn, so
 * that a caller formats only then).  Returns progress_interrupted(). */
int progress_study_due(void);
int progress_study(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* A line said once, whether or not stderr is a terminal ("deploysim: note:
 * the search takes about ..."): the progress line cleared first.  ERR NULL:
 * nothing (--quiet). */
void progress_note(FILE *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Seconds since progress_begin. */
double progress_elapsed(void);

/* Whether a stop was asked since progress_begin. */
int progress_interrupted(void);

/* The signal that asked (SIGINT, SIGTERM, SIGHUP), or 0. */
int progress_signal(void);

/* "interrupted" for SIGINT, "terminated" (SIGTERM), "hung up" (SIGHUP). */
const char *progress_signal_word(void);

/* Clear the line and restore the handlers that were there before. */
void progress_end(void);

/* The exit status of work stopped by a signal: 128 + the signal, as shells
 * report a process killed by it (130 for Ctrl-C, 143 SIGTERM, 129 SIGHUP);
 * 130 when none was caught. */
int progress_exit_status(void);
#define PROGRESS_EXIT_INTERRUPTED 130

#endif
