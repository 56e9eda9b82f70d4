/* SPDX-License-Identifier: MIT */
/* calib_read: a measured trajectory read into calibration points (see
 * include/calib_read.h). */
#include "calib_read.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CALIB_TRAJ_ROWS_MAX 1000000

/* Split LINE at commas in place into at most MAX fields; returns the count. */
static size_t split_csv(char *line, char **field, size_t max)
{
    size_t n = 0;
    char *p = line;
    while (n < max) {
        while (*p == ' ' || *p == '\t')
            p++;
        field[n++] = p;
        char *c = strchr(p, ',');
        char *end = c ? c : p + strlen(p);
        while (end > p && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n'))
            end--;
        if (!c) {
            *end = '\0';
            break;
        }
        *end = '\0';
        p = c + 1;
    }
    return n;
}

static int parse_number(const char *s, double *v)
{
    char *end;
    if (!*s)
        return -1;
    *v = strtod(s, &end);
    while (*end == ' ')
        end++;
    return *end == '\0' && isfinite(*v) ? 0 : -1;
}

/* The next line of FP into BUF (LEN - 2 characters at most, then the
 * newline): 1, or 0 at the end of the file, -1 for a longer line, -2 for a
 * line holding a NUL byte (which fgets would cut it at). */
static int read_line(FILE *fp, char *buf, size_t len)
{
    size_t k = 0;
    int c = EOF, nul = 0;
    while ((c = getc(fp)) != EOF) {
        if (c != '\n' && k + 2 >= len)
            return -1;
        nul |= c == '\0';
        buf[k++] = (char)c;
        if (c == '\n')
            break;
    }
    buf[k] = '\0';
    return nul ? -2 : k > 0 || c != EOF;
}

ds_status calib_read_trajectory(const char *path, double r_ext_default, calib_point **pts,
                                size_t *n, diag *e)
{
    FILE *fp = fopen(path, "r");
    char line[4096];
    char *field[64];
    int c_t = -1, c_th = -1, c_r = -1;
    size_t lineno = 0, ncols = 0, start = *n, cap = *n, g;
    ds_status st = DS_OK;
    calib_rext_set rs = { .n = 0 };     /* the R_ext values so far, this file's too */
    if (!fp)
        return diag_fail(e, DS_ERR_IO, "%s: cannot open the measured trajectory: %s", path,
                         strerror(errno));
    for (size_t i = 0; i < start; i++)
        (void)calib_rext_group(&rs, (*pts)[i].r_ext, &g); /* (beyond the limit: calib_fit says so) */
    for (int got; (got = read_line(fp, line, sizeof line)) != 0;) {
        lineno++;
        if (got == -2) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: a NUL byte: not a text file (UTF-16, or binary?); "
                           "expected CSV text t_s,theta_deg", path, lineno);
            goto cleanup;
        }
        if (got < 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: line longer than %zu characters", path, lineno,
                           sizeof line - 2);
            goto cleanup;
        }
        char *q = line;
        while (*q == ' ' || *q == '\t')
            q++;
        if (*q == '\0' || *q == '\n' || *q == '\r' || *q == '#')
            continue;
        size_t nf = split_csv(q, field, 64);
        if (c_t < 0) { /* the header */
            for (size_t k = 0; k < nf; k++) {
                if (strcmp(field[k], "t_s") == 0) c_t = (int)k;
                else if (strcmp(field[k], "theta_deg") == 0) c_th = (int)k;
                else if (strcmp(field[k], "r_ext_ohm") == 0) c_r = (int)k;
            }
            if (c_t < 0 || c_th < 0) {
                st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: the header must name the columns t_s and "
                               "theta_deg (and optionally r_ext_ohm), e.g. \"t_s,theta_deg\"", path,
                               lineno);
                goto cleanup;
            }
            ncols = nf;
            continue;
        }
        if (nf < ncols) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: %zu columns, the header has %zu", path, lineno,
                           nf, ncols);
            goto cleanup;
        }
        double t, th, r = r_ext_default;
        const char *bad = NULL;
        if (parse_number(field[c_t], &t) != 0) bad = "t_s";
        else if (parse_number(field[c_th], &th) != 0) bad = "theta_deg";
        else if (c_r >= 0 && parse_number(field[c_r], &r) != 0) bad = "r_ext_ohm";
        if (bad) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: %s: \"%.40s\" is not a number", path, lineno, bad,
                           field[!strcmp(bad, "t_s") ? c_t : !strcmp(bad, "theta_deg") ? c_th : c_r]);
            goto cleanup;
        }
        if (t < 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: t_s %g: times start at the release, t = 0", path,
                           lineno, t);
            goto cleanup;
        }
        const settings_info *si = &settings_table[S_CIRCUIT_REXT];
        if (!(r >= si->min && r <= si->max)) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: r_ext_ohm %g is out of range [%g, %g]", path,
                           lineno, r, si->min, si->max);
            goto cleanup;
        }
        if (calib_rext_group(&rs, r + 0.0, &g) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: %s %g: more than %d distinct R_ext values%s: "
                           "the fit runs the model at each in every evaluation, so its time grows with "
                           "them: give at most %d", path, lineno,
                           c_r >= 0 ? "r_ext_ohm" : "R_ext (the design's: no r_ext_ohm column)", r, CALIB_MAX_REXT,
                           start > 0 ? " (with the measurements before this file)" : "", CALIB_MAX_REXT);
            goto cleanup;
        }
        if (*n - start >= CALIB_TRAJ_ROWS_MAX) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%zu: more than %d samples", path, lineno,
                           CALIB_TRAJ_ROWS_MAX);
            goto cleanup;
        }
        if (*n == cap) {
            size_t nc = cap ? 2 * cap : 256;
            calib_point *np = realloc(*pts, nc * sizeof *np);
            if (!np) {
                st = diag_fail(e, DS_ERR_NOMEM, "%s: out of memory", path);
                goto cleanup;
            }
            *pts = np;
            cap = nc;
        }
        calib_point *pt = &(*pts)[(*n)++];
        memset(pt, 0, sizeof *pt);
        pt->q = CALIB_ANGLE;
        pt->r_ext = r + 0.0;
        pt->t = t;
        pt->value = th * UNITS_DEG;
        snprintf(pt->where, sizeof pt->where, "%.80s:%zu", path, lineno);
    }
    if (ferror(fp)) {
        st = diag_fail(e, DS_ERR_IO, "%s: read error", path);
        goto cleanup;
    }
    if (c_t < 0)
        st = diag_fail(e, DS_ERR_INPUT, "%s: empty: expected a header t_s,theta_deg and samples", path);
    else if (*n == start)
        st = diag_fail(e, DS_ERR_INPUT, "%s: a header but no samples", path);
cleanup:
    fclose(fp);
    return st;
}

