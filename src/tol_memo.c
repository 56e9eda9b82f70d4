/* SPDX-License-Identifier: MIT */
/* tol_memo: the memo of a worst-case search's model runs, by case and
 * point, for a second search of the same design (see include/tol_memo.h).
 * Threads: every function takes the memo's lock; the worker threads of one
 * search share one memo. */
#include "tol_memo.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* The memo: each point's model result, by case and point, under a lock
 * (a case's corners may run on several threads). */
typedef struct memo_entry {
    size_t case_index;
    double u[DESIGN_TOL_MAX];
    model_result model;
} memo_entry;

struct tol_memo {
    pthread_mutex_t lock;
    memo_entry *e;
    size_t n, cap;
    size_t hits;                  /* points judged from the memo          */
};

size_t tol_memo_hits(tol_memo *m)
{
    pthread_mutex_lock(&m->lock);
    size_t h = m->hits;
    pthread_mutex_unlock(&m->lock);
    return h;
}

tol_memo *tol_memo_new(void)
{
    tol_memo *m = calloc(1, sizeof *m);
    if (m)
        pthread_mutex_init(&m->lock, NULL);
    return m;
}

void tol_memo_free(tol_memo *m)
{
    if (!m)
        return;
    pthread_mutex_destroy(&m->lock);
    free(m->e);
    free(m);
}

int tol_memo_get(tol_memo *m, size_t c, const double *u, size_t k, model_result *out)
{
    int hit = 0;
    pthread_mutex_lock(&m->lock);
    for (size_t i = m->n; i-- > 0 && !hit;)
        if (m->e[i].case_index == c && memcmp(m->e[i].u, u, k * sizeof *u) == 0) {
            *out = m->e[i].model;
            hit = 1;
            m->hits++;
        }
    pthread_mutex_unlock(&m->lock);
    return hit;
}

void tol_memo_put(tol_memo *m, size_t c, const double *u, size_t k, const model_result *r)
{
    pthread_mutex_lock(&m->lock);
    if (m->n == m->cap) {
        size_t cap = m->cap ? 2 * m->cap : 512;
        memo_entry *n = realloc(m->e, cap * sizeof *n);
        if (!n)
            goto done; /* not kept: only run again */
        m->e = n;
        m->cap = cap;
    }
    memo_entry *x = &m->e[m->n++];
    memset(x, 0, sizeof *x);
    x->case_index = c;
    memcpy(x->u, u, k * sizeof *u);
    x->model = *r;
done:
    pthread_mutex_unlock(&m->lock);
}
