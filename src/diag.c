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

void diag_warn(diag_warnings *w, const char *fmt, ...)
{
    if (!w)
        return;
    if (w->n >= DIAG_MAX_WARNINGS) {
        w->dropped++;
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(w->msg[w->n], sizeof w->msg[w->n], fmt, ap);
    va_end(ap);
    w->n++;
}
