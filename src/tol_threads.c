/* SPDX-License-Identifier: MIT */
/* tol_threads: the worst-case search's threads: their count (--threads)
 * and the cases searched on threads, each case on one (see
 * include/tol_threads.h).  The count is an atomic: any thread may set or
 * read it; tol_threads_cases is called from the searching thread, starts
 * the workers and calls its progress hook from that thread only. */
#include "tol_threads.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cpus.h"
#include "model.h"

static atomic_uint tol_threads_wanted; /* 0: every CPU (cpus_threads) */

void tol_threads_set(unsigned n)
{
    atomic_store(&tol_threads_wanted, n > TOL_THREADS_MAX ? TOL_THREADS_MAX : n);
}

unsigned tol_threads_get(void)
{
    unsigned n = atomic_load(&tol_threads_wanted);
    return n ? n : cpus_threads(TOL_THREADS_MAX);
}

/* The cases on threads (include/tol_threads.h): the state the workers
 * share, and each case's slot. */
typedef struct cases_shared {
    pthread_mutex_t mu;
    pthread_cond_t cv;            /* a worker has ended                     */
    tol_threads_case_fn fn;       /* one case's search                      */
    void *fn_user;
    size_t first, last, next;     /* the cases; the next one to take (mu)  */
    unsigned running;             /* workers not ended (mu)                 */
    atomic_int stop;              /* the progress hook asked to stop        */
    model_stop model_hook;        /* the starting thread's stop hook        */
    struct case_slot *slot;
} cases_shared;

typedef struct case_slot {
    cases_shared *sh;
    atomic_size_t done, planned;  /* this case's runs and planned runs      */
    ds_status st;
    diag e;
} case_slot;

static int case_slot_progress(size_t done, size_t total, void *user)
{
    case_slot *c = user;
    atomic_store(&c->done, done);
    atomic_store(&c->planned, total);
    return atomic_load(&c->sh->stop);
}

static void *case_worker(void *arg)
{
    cases_shared *sh = arg;
    model_stop_set(sh->model_hook);
    for (;;) {
        pthread_mutex_lock(&sh->mu);
        size_t c = sh->next <= sh->last && !atomic_load(&sh->stop) ? sh->next++ : SIZE_MAX;
        pthread_mutex_unlock(&sh->mu);
        if (c == SIZE_MAX)
            break;
        case_slot *sl = &sh->slot[c - sh->first];
        sl->st = sh->fn(c, case_slot_progress, sl, sh->fn_user, &sl->e);
        if (sl->st != DS_OK)
            atomic_store(&sh->stop, 1); /* an error ends the search: the others stop too */
    }
    pthread_mutex_lock(&sh->mu);
    sh->running--;
    pthread_cond_signal(&sh->cv);
    pthread_mutex_unlock(&sh->mu);
    return NULL;
}

ds_status tol_threads_cases(size_t first, size_t last, unsigned nth, size_t est, tol_threads_case_fn fn,
                            void *fn_user, tol_threads_progress_fn progress, void *user, diag *e)
{
    size_t nc = last - first + 1;
    pthread_t th[TOL_THREADS_MAX];
    int started[TOL_THREADS_MAX] = { 0 };
    cases_shared sh;
    ds_status st = DS_OK;
    if (nth > nc)
        nth = (unsigned)nc;
    memset(&sh, 0, sizeof sh);
    sh.slot = calloc(nc, sizeof *sh.slot);
    if (!sh.slot)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    pthread_mutex_init(&sh.mu, NULL);
    pthread_cond_init(&sh.cv, NULL);
    sh.fn = fn;
    sh.fn_user = fn_user;
    sh.first = sh.next = first;
    sh.last = last;
    sh.model_hook = model_stop_get();
    atomic_init(&sh.stop, 0);
    for (size_t c = 0; c < nc; c++) {
        sh.slot[c].sh = &sh;
        sh.slot[c].st = DS_ERR_INTERRUPTED; /* not searched (a stop came first) */
        atomic_init(&sh.slot[c].done, 0);
        atomic_init(&sh.slot[c].planned, 0);
    }
    /* the hook is called before any run too, so that a stop asked already
     * is honoured (with EST, the runs planned about, until the cases say
     * theirs) */
    if (progress && progress(0, est, user))
        atomic_store(&sh.stop, 1);
    for (unsigned t = 0; t < nth; t++) {
        pthread_mutex_lock(&sh.mu);
        sh.running++;
        pthread_mutex_unlock(&sh.mu);
        started[t] = pthread_create(&th[t], NULL, case_worker, &sh) == 0;
        if (!started[t])
            case_worker(&sh);
    }
    pthread_mutex_lock(&sh.mu);
    while (sh.running > 0) {
        if (progress) {
            size_t done = 0, planned = 0, begun = 0;
            for (size_t c = 0; c < nc; c++) {
                size_t p = atomic_load(&sh.slot[c].planned);
                done += atomic_load(&sh.slot[c].done);
                planned += p;
                begun += p > 0;
            }
            if (begun) {
                /* (the hook is called once a case has planned its runs) */
                planned += planned / begun * (nc - begun);
                pthread_mutex_unlock(&sh.mu);
                int stop = progress(done, planned > done ? planned : done, user);
                pthread_mutex_lock(&sh.mu);
                if (stop)
                    atomic_store(&sh.stop, 1);
            }
        }
        if (sh.running == 0)
            break;
        struct timespec ts;
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 20 * 1000 * 1000;
        if (ts.tv_nsec >= 1000000000L) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000L;
        }
        pthread_cond_timedwait(&sh.cv, &sh.mu, &ts);
    }
    pthread_mutex_unlock(&sh.mu);
    for (unsigned t = 0; t < nth; t++)
        if (started[t])
            pthread_join(th[t], NULL);
    /* the first case (in order) that failed, as the sequential loop would
     * report it (the cases after it stopped by it); else a stop */
    size_t runs = 0, planned = 0;
    for (size_t c = 0; c < nc; c++) {
        runs += atomic_load(&sh.slot[c].done);
        planned += atomic_load(&sh.slot[c].planned);
    }
    for (size_t c = 0; c < nc && st == DS_OK; c++)
        if (sh.slot[c].st != DS_OK && sh.slot[c].st != DS_ERR_INTERRUPTED) {
            st = sh.slot[c].st;
            *e = sh.slot[c].e;
        }
    for (size_t c = 0; c < nc && st == DS_OK; c++)
        if (sh.slot[c].st != DS_OK)
            st = diag_fail(e, DS_ERR_INTERRUPTED, "the worst-case search stopped after %zu of about %zu runs", runs,
                           planned > runs ? planned : est > runs ? est : runs);
    pthread_cond_destroy(&sh.cv);
    pthread_mutex_destroy(&sh.mu);
    free(sh.slot);
    return st;
}
