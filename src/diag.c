/* SPDX-License-Identifier: MIT */
/* diag: status codes and messages (see include/diag.h). */
#include "diag.h"
#include "utf8.h"

#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

ds_status diag_fail(diag *d, ds_status status, const char *fmt, ...)
{
    if (d) {
        /* a message is one line that a terminal shows as it is: a control
         * character quoted from a file or an argument is escaped (utf8.h) */
        char raw[sizeof d->msg];
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(raw, sizeof raw, fmt, ap);
        va_end(ap);
        utf8_escape(raw, d->msg, sizeof d->msg);
    }
    return status;
}

int diag_exit_code(ds_status status)
{
    switch (status) {
    case DS_OK: return 0;
    case DS_ERR_SOLVER: return 1;
    case DS_ERR_PIPE: return 128 + SIGPIPE;
    case DS_ERR_INTERRUPTED: return 128 + SIGINT;
    default: return 2;
    }
}

/* Whether FD is a pipe or socket whose reader is gone (an EPIPE that errno
 * no longer holds: stdio keeps only the error flag). */
static int reader_gone(int fd)
{
    struct stat st;
    struct pollfd p = { fd, POLLOUT, 0 };
    if (fd < 0 || fstat(fd, &st) != 0 || !(S_ISFIFO(st.st_mode) || S_ISSOCK(st.st_mode)))
        return 0;
    return poll(&p, 1, 0) == 1 && (p.revents & POLLERR);
}

ds_status diag_write_failed(diag *d, FILE *fp, const char *what)
{
    int err = errno ? errno : EIO;
    if (err == EPIPE || (fp && reader_gone(fileno(fp))))
        return diag_fail(d, DS_ERR_PIPE, "the reader of %s went away", what);
    return diag_fail(d, DS_ERR_IO, "cannot write %s: %s", what, strerror(err));
}

int diag_report(FILE *err, ds_status status, const diag *d)
{
    if (status != DS_OK && status != DS_ERR_PIPE)
        fprintf(err, "deploysim: %s\n", d->msg);
    return diag_exit_code(status);
}

/* The next free warning of W with CODE and KEYS, or NULL (dropped). */
static char *warn_slot(diag_warnings *w, diag_warning_code code, const int *keys)
{
    if (!w)
        return NULL;
    if (w->n >= DIAG_MAX_WARNINGS) {
        w->dropped++;
        return NULL;
    }
    size_t k = w->n++;
    w->code[k] = code;
    w->nkeys[k] = 0;
    for (size_t j = 0; keys && keys[j] >= 0 && w->nkeys[k] < DIAG_WARN_KEYS; j++)
        w->keys[k][w->nkeys[k]++] = keys[j];
    return w->msg[k];
}

static void vwarn(diag_warnings *w, diag_warning_code code, const int *keys, const char *fmt, va_list ap)
{
    char *m = warn_slot(w, code, keys);
    if (m)
        vsnprintf(m, sizeof w->msg[0], fmt, ap);
}

void diag_warn(diag_warnings *w, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vwarn(w, DIAG_W_OTHER, NULL, fmt, ap);
    va_end(ap);
}

void diag_warn_about(diag_warnings *w, diag_warning_code code, const int *keys, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vwarn(w, code, keys, fmt, ap);
    va_end(ap);
}

void diag_warn_copy(diag_warnings *w, const diag_warnings *src, size_t k, const char *ctx)
{
    int keys[DIAG_WARN_KEYS + 1];
    size_t nk = src->nkeys[k] < DIAG_WARN_KEYS ? src->nkeys[k] : DIAG_WARN_KEYS;
    memcpy(keys, src->keys[k], nk * sizeof keys[0]);
    keys[nk] = -1;
    char *m = warn_slot(w, src->code[k], keys);
    if (!m)
        return;
    size_t len = sizeof w->msg[0], at = 0;
    if (ctx && ctx[0]) {
        int n = snprintf(m, len, "%s: ", ctx);
        at = n < 0 ? 0 : (size_t)n < len ? (size_t)n : len - 1;
    }
    snprintf(m + at, len - at, "%s", src->msg[k]);
}

void diag_warn_append(diag_warnings *w, const diag_warnings *src, const char *ctx)
{
    if (!w)
        return;
    for (size_t k = 0; k < src->n; k++)
        diag_warn_copy(w, src, k, ctx);
    w->dropped += src->dropped;
}

int diag_warn_concerns(const diag_warnings *w, size_t k, int key)
{
    for (size_t j = 0; k < w->n && j < w->nkeys[k]; j++)
        if (w->keys[k][j] == key)
            return 1;
    return 0;
}
