/* SPDX-License-Identifier: MIT */
/* design_file: a design file's text before libconfig parses it -- read
 * whole, its settings counted, too wide integers and "@include" lines
 * found (see include/design_file.h).  No state: reentrant. */
#include "design_file.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* If P starts a string or a comment, the last character of it (the NUL
 * when it is not closed), counting its newlines in *LINE; else NULL. */
static const char *skip_text(const char *p, int *line)
{
    const char *q;
    if (*p == '"') {
        for (q = p + 1; *q && *q != '"'; q++) {
            if (*q == '\\' && q[1]) q++;
            else if (*q == '\n') ++*line;
        }
        return q;
    }
    if (*p == '#' || (*p == '/' && p[1] == '/')) {
        for (q = p; q[1] && q[1] != '\n'; q++)
            ;
        return q;
    }
    if (*p == '/' && p[1] == '*') {
        for (q = p + 2; *q && !(*q == '*' && q[1] == '/'); q++)
            if (*q == '\n') ++*line;
        return *q ? q + 1 : q;
    }
    return NULL;
}

/* The first character of code at or after P: not in a string or a
 * comment, not a newline (those counted in *LINE); NULL at the end. */
static const char *next_code(const char *p, int *line)
{
    const char *end;
    for (; *p; p++) {
        if (*p == '\n')
            ++*line;
        else if ((end = skip_text(p, line)) != NULL) {
            if (!*end)
                return NULL;
            p = end;
        } else
            return p;
    }
    return NULL;
}

/* Settings and list items of TEXT (outside strings and comments): its '=',
 * ':' and ','.  *LINE receives the line where it passes MAX. */
long design_file_count_entries(const char *t, long max, int *at_line)
{
    long n = 0;
    int line = 1;
    *at_line = 0;
    for (const char *p = t; (p = next_code(p, &line)) != NULL; p++)
        if ((*p == '=' || *p == ':' || *p == ',') && ++n > max && !*at_line)
            *at_line = line;
    return n;
}

/* Read PATH whole into *TEXT (NUL-terminated).  Returns 0 or an errno. */
int design_file_read(const char *path, char **text)
{
    char *buf = NULL;
    size_t n = 0, cap = 0;
    int err = 0;
    struct stat sb;
    FILE *f = NULL;
    *text = NULL;
    /* O_NONBLOCK: opening a FIFO with no writer must not block; a FIFO, a
     * terminal or a device is refused before anything is read */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return errno;
    if (fstat(fd, &sb) != 0) {
        err = errno;
        close(fd);
        return err;
    }
    if (!S_ISREG(sb.st_mode)) {
        close(fd);
        return S_ISDIR(sb.st_mode) ? EISDIR : EINVAL;
    }
    fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    if (!(f = fdopen(fd, "rb"))) {
        err = errno;
        close(fd);
        return err;
    }
    for (;;) {
        if (cap - n < 4096) {
            size_t ncap = cap ? 2 * cap : 8192;
            if (ncap > (size_t)DESIGN_FILE_MAX + 8192) {
                err = EFBIG;
                goto cleanup;
            }
            char *nb = realloc(buf, ncap);
            if (!nb) {
                err = ENOMEM;
                goto cleanup;
            }
            buf = nb;
            cap = ncap;
        }
        /* room is kept for a final newline and the NUL */
        size_t got = fread(buf + n, 1, cap - n - 2, f);
        n += got;
        if (n > (size_t)DESIGN_FILE_MAX) {
            err = EFBIG;
            goto cleanup;
        }
        if (got == 0) {
            if (ferror(f))
                err = errno ? errno : EIO;
            break;
        }
    }
    if (!buf && !(buf = malloc(2))) {
        err = ENOMEM;
        goto cleanup;
    }
    if (memchr(buf, '\0', n)) {
        err = EILSEQ; /* a NUL byte: not a text file */
        goto cleanup;
    }
    /* libconfig 1.5 wants a newline after a final comment */
    if (n == 0 || buf[n - 1] != '\n')
        buf[n++] = '\n';
    buf[n] = '\0';
    /* a UTF-8 byte order mark is not part of the text */
    if (n >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
        memmove(buf, buf + 3, n - 2);
cleanup:
    fclose(f);
    if (err)
        free(buf);
    else
        *text = buf;
    return err;
}

/* Whether the digits [P, Q) (leading zeros skipped) exceed the decimal
 * or hexadecimal number MAX of the same base, given as digits. */
static int digits_exceed(const char *p, const char *q, const char *max)
{
    while (p < q - 1 && *p == '0')
        p++;
    size_t nd = (size_t)(q - p), nm = strlen(max);
    if (nd != nm)
        return nd > nm;
    for (size_t k = 0; k < nd; k++) {
        int a = tolower((unsigned char)p[k]), b = max[k];
        if (a != b)
            return a > b; /* '0'-'9' < 'a'-'f' in ASCII */
    }
    return 0;
}

/* libconfig 1.5 silently wraps integer literals beyond 32 bits
 * (5000000000 becomes 705032704, 0x100000005 becomes 5, 0xFFFFFFFF -1)
 * and those with an L suffix beyond 64 bits: find one outside strings and
 * comments.  (It has no octal literals: 010 is ten.)  Returns its line, or
 * 0; *HEX says whether it was written in hexadecimal. */
int design_file_wide_integer(const char *t, char *tok, size_t len, int *hex)
{
    int line = 1;
    for (const char *p = t; (p = next_code(p, &line)) != NULL; p++) {
        if (*p >= '0' && *p <= '9' && (p == t || !(isalnum((unsigned char)p[-1]) || p[-1] == '.' || p[-1] == '_'))) {
            const char *q = p, *dg = p;
            *hex = p[0] == '0' && (p[1] == 'x' || p[1] == 'X') && isxdigit((unsigned char)p[2]);
            if (*hex) {
                dg = q = p + 2;
                while (isxdigit((unsigned char)*q)) q++;
            } else {
                while (*q >= '0' && *q <= '9') q++;
            }
            int wide = *q == 'L';  /* a 64-bit literal */
            int integer = *hex || !(*q == '.' || *q == 'e' || *q == 'E');
            const char *max = *hex ? (wide ? "7fffffffffffffff" : "7fffffff")
                                   : (wide ? "9223372036854775807" : "2147483647");
            if (integer && digits_exceed(dg, q, max)) {
                size_t nd = (size_t)(q - p);
                snprintf(tok, len, "%.*s", (int)(nd < 40 ? nd : 40), p);
                return line;
            }
            p = q - 1;
        }
    }
    return 0;
}

/* Find the lines whose first non-blank text is @include "path", blank them
 * (keeping the newline so that libconfig's line numbers stay right) and
 * return them in *INCS (*N of them).  Block comments are not tracked: an
 * @include line inside one is still taken. */
ds_status design_file_includes(char *text, const char *name, design_file_include **incs, size_t *n,
                               diag *e)
{
    size_t cap = 0;
    int line = 1;
    *incs = NULL;
    *n = 0;
    for (char *ls = text; *ls; line++) {
        char *le = strchr(ls, '\n');
        if (!le)
            le = ls + strlen(ls);
        char *p = ls;
        while (p < le && (*p == ' ' || *p == '\t'))
            p++;
        if ((size_t)(le - p) >= 8 && strncmp(p, "@include", 8) == 0) {
            char *q = p + 8, *open, *close;
            while (q < le && (*q == ' ' || *q == '\t'))
                q++;
            open = q;
            close = (open < le && *open == '"') ? memchr(open + 1, '"', (size_t)(le - open - 1)) : NULL;
            if (close) {
                q = close + 1;
                while (q < le && (*q == ' ' || *q == '\t' || *q == '\r' || *q == ';'))
                    q++;
            }
            if (!close || close == open + 1 ||
                (q < le && *q != '#' && !(q + 1 < le && q[0] == '/' && q[1] == '/'))) {
                free(*incs);
                *incs = NULL;
                return diag_fail(e, DS_ERR_INPUT, "%s:%d: malformed @include (expected @include \"file.cfg\")",
                                 name, line);
            }
            size_t plen = (size_t)(close - open - 1);
            if (plen >= sizeof (*incs)[0].path) {
                free(*incs);
                *incs = NULL;
                return diag_fail(e, DS_ERR_INPUT, "%s:%d: @include path too long", name, line);
            }
            if (*n == cap) {
                size_t ncap = cap ? 2 * cap : 4;
                design_file_include *ni = realloc(*incs, ncap * sizeof *ni);
                if (!ni) {
                    free(*incs);
                    *incs = NULL;
                    return diag_fail(e, DS_ERR_NOMEM, "%s: out of memory", name);
                }
                *incs = ni;
                cap = ncap;
            }
            (*incs)[*n].line = line;
            memcpy((*incs)[*n].path, open + 1, plen);
            (*incs)[*n].path[plen] = '\0';
            (*n)++;
            memset(ls, ' ', (size_t)(le - ls));
        }
        ls = *le ? le + 1 : le;
    }
    return DS_OK;
}

/* PATH as written in an @include of FROM: relative to FROM's folder.
 * Returns 0, or -1 if it does not fit in LEN. */
int design_file_resolve_include(const char *from, const char *path, char *out, size_t len)
{
    const char *slash = strrchr(from, '/');
    int n;
    if (path[0] == '/' || !slash)
        n = snprintf(out, len, "%s", path);
    else
        n = snprintf(out, len, "%.*s/%s", (int)(slash - from), from, path);
    return n >= 0 && (size_t)n < len ? 0 : -1;
}
