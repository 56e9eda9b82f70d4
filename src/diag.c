/* SPDX-License-Identifier: MIT */
/* diag: status codes and messages (see include/diag.h). */
#include "diag.h"
#include "utf8.h"

#include <stdarg.h>
#include <stdio.h>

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
    default: return 2;
    }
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
