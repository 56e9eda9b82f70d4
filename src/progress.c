/* SPDX-License-Identifier: MIT */
/* progress: progress lines for long work and SIGINT/SIGTERM/SIGHUP as a
 * request to stop (see include/progress.h). */
#include "progress.h"

#include <signal.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static const int g_signals[] = { SIGINT, SIGTERM, SIGHUP };
#define NSIG_STOP (sizeof g_signals / sizeof g_signals[0])

/* The first signal, or 0: written by the handler, read by any thread (a
 * study's workers ask progress_interrupted), so a lock-free atomic, which
 * C11 lets a signal handler use. */
#if ATOMIC_INT_LOCK_FREE != 2
#error "progress.c needs a lock-free atomic int for its signal flag"
#endif
static atomic_int g_caught;
static struct sigaction g_old[NSIG_STOP];    /* the handlers before ours   */
static int g_installed[NSIG_STOP];

static struct {
    FILE *tty;
    size_t runs, k;
    double r_ext, max_time;
    double begin;                        /* monotonic seconds              */
    double run_start, last_draw;
    double after;                        /* PROGRESS_AFTER_S or the env's  */
    int drawn;                           /* a line is on the terminal      */
} g;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void on_signal(int sig)
{
    if (!g_caught) {
        g_caught = sig;
        return;
    }
    /* asked again: what would have happened without us */
    for (size_t k = 0; k < NSIG_STOP; k++)
        if (g_signals[k] == sig)
            sigaction(sig, &g_old[k], NULL);
    raise(sig);
}

void progress_begin(FILE *tty, size_t runs)
{
    memset(&g, 0, sizeof g);
    g.tty = tty;
    g.runs = runs;
    g.after = PROGRESS_AFTER_S;
    g.begin = g.run_start = now();
    const char *env = getenv("DEPLOYSIM_PROGRESS_AFTER");
    char *end;
    double v = env ? strtod(env, &end) : -1.0;
    if (env && end != env && !*end && v >= 0.0 && v <= 1e6)
        g.after = v;
    g_caught = 0;
    for (size_t k = 0; k < NSIG_STOP; k++) {
        struct sigaction sa;
        g_installed[k] = 0;
        if (sigaction(g_signals[k], NULL, &g_old[k]) != 0 || g_old[k].sa_handler == SIG_IGN)
            continue;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        for (size_t j = 0; j < NSIG_STOP; j++)
            sigaddset(&sa.sa_mask, g_signals[j]);
        g_installed[k] = sigaction(g_signals[k], &sa, NULL) == 0;
    }
}

void progress_runs(size_t runs)
{
    g.runs = runs;
}

void progress_run(size_t k, double r_ext, double max_time)
{
    g.k = k;
    g.r_ext = r_ext;
    g.max_time = max_time;
    g.run_start = now();
    g.last_draw = 0.0;
}

int progress_tick(double t)
{
    if (g_caught)
        return 1;
    if (!g.tty)
        return 0;
    double tn = now();
    if (tn - g.run_start < g.after || tn - g.last_draw < PROGRESS_EVERY_S)
        return 0;
    g.last_draw = tn;
    fprintf(g.tty, "\rdeploysim: run %zu of %zu (R_ext %g ohm): t = %.4g s of at most %g s, %.0f s so far; "
            "Ctrl-C stops\033[K", g.k + 1, g.runs, g.r_ext, t, g.max_time, tn - g.run_start);
    fflush(g.tty);
    g.drawn = 1;
    return 0;
}

void progress_run_end(void)
{
    if (g.drawn && g.tty) {
        fputs("\r\033[K", g.tty);
        fflush(g.tty);
    }
    g.drawn = 0;
    g.last_draw = 0.0; /* the next line, a study's, is drawn when due */
}

int progress_study_due(void)
{
    if (!g.tty)
        return 0;
    double tn = now();
    return tn - g.begin >= g.after && tn - g.last_draw >= PROGRESS_EVERY_S;
}

int progress_study(const char *fmt, ...)
{
    if (progress_study_due()) {
        va_list ap;
        double tn = now();
        g.last_draw = tn;
        fputs("\rdeploysim: ", g.tty);
        va_start(ap, fmt);
        vfprintf(g.tty, fmt, ap);
        va_end(ap);
        fprintf(g.tty, ", %.0f s so far; Ctrl-C stops\033[K", tn - g.begin);
        fflush(g.tty);
        g.drawn = 1;
    }
    return g_caught != 0;
}

void progress_note(FILE *err, const char *fmt, ...)
{
    va_list ap;
    if (!err)
        return; /* --quiet */
    if (g.drawn && g.tty == err)
        progress_run_end();
    fputs("deploysim: note: ", err);
    va_start(ap, fmt);
    vfprintf(err, fmt, ap);
    va_end(ap);
    fputc('\n', err);
    fflush(err);
}

double progress_elapsed(void)
{
    return now() - g.begin;
}

int progress_interrupted(void)
{
    return g_caught != 0;
}

int progress_signal(void)
{
    return (int)g_caught;
}

const char *progress_signal_word(void)
{
    return g_caught == SIGTERM ? "terminated" : g_caught == SIGHUP ? "hung up" : "interrupted";
}

void progress_end(void)
{
    progress_run_end();
    for (size_t k = 0; k < NSIG_STOP; k++)
        if (g_installed[k])
            sigaction(g_signals[k], &g_old[k], NULL);
    memset(g_installed, 0, sizeof g_installed);
}

int progress_exit_status(void)
{
    return g_caught ? 128 + (int)g_caught : PROGRESS_EXIT_INTERRUPTED;
}
