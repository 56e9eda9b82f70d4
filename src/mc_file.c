/* SPDX-License-Identifier: MIT */
/* mc_file: the Monte Carlo samples file, written and read back (see
 * include/mc_file.h). */
#include "mc_file.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fmtnum.h"
#include "settings.h"
#include "tolerance.h"
#include "units.h"

#define MAGIC "# deploysim monte-carlo samples="

/* FNV-1a (64 bit) over N bytes at P, from H. */
static uint64_t fnv1a(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t k = 0; k < n; k++)
        h = (h ^ b[k]) * UINT64_C(0x100000001B3);
    return h;
}

/* A fingerprint of what the samples depend on: every effective value, the
 * model choice and the tolerances (slices of other designs do not mix). */
static uint64_t design_fingerprint(const design *d)
{
    uint64_t h = UINT64_C(0xCBF29CE484222325);
    for (int i = 0; i < S_COUNT; i++) {
        if (settings_table[i].type == SET_REAL || settings_table[i].type == SET_COUNT) {
            double v = design_get(d, (settings_id)i) + 0.0;
            h = fnv1a(h, &v, sizeof v);
        } else if (settings_table[i].type == SET_CHOICE) {
            h = fnv1a(h, d->text[i], strlen(d->text[i]));
        }
    }
    for (size_t k = 0; k < d->ntol; k++) {
        int key = (int)d->tol[k].key, rel = d->tol[k].relative, dist = (int)d->tol[k].dist;
        h = fnv1a(h, &key, sizeof key);
        h = fnv1a(h, &rel, sizeof rel);
        h = fnv1a(h, &d->tol[k].amount, sizeof d->tol[k].amount);
        h = fnv1a(h, &dist, sizeof dist);
    }
    return h;
}

void mc_file_write_header(FILE *out, const design *d, const mc_opts *o, const mc_reqs *reqs)
{
    /* line 1 ends with each toleranced key's band (SI, round-trip), so that
       a reader checks every sample's value against it (older readers stop
       reading line 1 at the fingerprint) */
    double lo[DESIGN_TOL_MAX], hi[DESIGN_TOL_MAX], u[DESIGN_TOL_MAX];
    for (size_t k = 0; k < d->ntol; k++)
        u[k] = -1.0;
    tol_values(d, u, lo);
    for (size_t k = 0; k < d->ntol; k++)
        u[k] = 1.0;
    tol_values(d, u, hi);
    fprintf(out, MAGIC "%llu seed=%llu range=%llu:%llu design=%016llx bands=",
            (unsigned long long)o->samples, (unsigned long long)o->seed, (unsigned long long)o->from,
            (unsigned long long)o->to, (unsigned long long)design_fingerprint(d));
    for (size_t k = 0; k < d->ntol; k++) {
        char a[40], b[40];
        units_format_roundtrip(fmin(lo[k], hi[k]), a, sizeof a);
        units_format_roundtrip(fmax(lo[k], hi[k]), b, sizeof b);
        fprintf(out, "%s%s.%s=%s:%s", k ? "," : "", settings_table[d->tol[k].key].group,
                settings_table[d->tol[k].key].name, a, b);
    }
    fputs("\n# requirements:", out);
    for (size_t k = 0; k < reqs->n; k++)
        fprintf(out, "%s%s", k ? "," : " ", reqs->name[k]);
    fputs("\nindex,deployed,pass,fails,deploy_time_s,latch_speed_deg_s,latch_kinetic_energy_j,peak_current_a,"
          "latch_peak_torque_nm,gear_peak_torque_nm", out);
    for (size_t k = 0; k < d->ntol; k++)
        fprintf(out, ",%s.%s", settings_table[d->tol[k].key].group, settings_table[d->tol[k].key].name);
    fputc('\n', out);
}

/* V with round-trip precision, '.' whatever the locale; empty for NaN. */
static void put_exact(FILE *out, double v)
{
    char t[40];
    fputc(',', out);
    if (isnan(v))
        return;
    units_format_c(v, 17, t, sizeof t);
    fputs(t, out);
}

void mc_file_write_record(FILE *out, const mc_record *r, const double *values, size_t nvalues)
{
    fprintf(out, "%llu,%s,%s,%u", (unsigned long long)r->index, r->deployed ? "true" : "false",
            r->pass ? "true" : "false", r->fails);
    put_exact(out, r->deploy_time_s);
    put_exact(out, r->latch_speed_deg_s);
    put_exact(out, r->latch_kinetic_energy_j);
    put_exact(out, r->peak_current_a);
    put_exact(out, r->latch_peak_torque_nm);
    put_exact(out, r->gear_peak_torque_nm);
    for (size_t k = 0; k < nvalues; k++)
        put_exact(out, values[k]);
    fputc('\n', out);
}

/* The next comma-separated field of *P as a double (empty: NaN): a plain
 * decimal number as mc_file_write_record writes it (no inf, nan, hex or a value
 * beyond the double range). */
static int field_double(char **p, double *v)
{
    char *s = *p, *end;
    if (*s == ',' || *s == '\n' || *s == '\0') {
        *v = NAN;
    } else {
        size_t n = strspn(s, "0123456789+-.eE");
        if (n == 0 || (s[n] != ',' && s[n] != '\n' && s[n] != '\0'))
            return -1;
        errno = 0;
        *v = strtod(s, &end);
        if (end != s + n || !isfinite(*v))
            return -1;
        s = end;
    }
    if (*s == ',')
        s++;
    else if (*s != '\n' && *s != '\0')
        return -1;
    *p = s;
    return 0;
}

/* true/false as in run rows; 1/0 as files before 0.2.0 wrote them */
static int field_bool(char **p, uint64_t *v)
{
    static const char *const words[] = { "false", "true", "0", "1" };
    for (int k = 0; k < 4; k++) {
        size_t n = strlen(words[k]);
        char end = (*p)[n];
        if (strncmp(*p, words[k], n) == 0 && (end == ',' || end == '\n' || end == '\0')) {
            *v = (uint64_t)(k % 2);
            *p += n + (end == ',');
            return 0;
        }
    }
    return -1;
}

static int field_u64(char **p, uint64_t *v)
{
    char *s = *p, *end;
    if (*s < '0' || *s > '9')
        return -1;
    errno = 0;
    unsigned long long x = strtoull(s, &end, 10);
    if (errno || end == s)
        return -1;
    *v = x;
    s = end;
    if (*s == ',')
        s++;
    else if (*s != '\n' && *s != '\0')
        return -1;
    *p = s;
    return 0;
}

/* Why row R (NREQ requirements) cannot have been written by mc_file_write_record,
 * or NULL. */
static const char *record_inconsistent(const mc_record *r, uint64_t dep, uint64_t pass, uint64_t fails,
                                       size_t nreq)
{
    if (dep > 1)
        return "deployed is not 0 or 1";
    if (pass > 1)
        return "pass is not 0 or 1";
    if (nreq < 32 && fails >> nreq)
        return "fails names a requirement the file does not have";
    if ((pass == 1) != (fails == 0))
        return "pass and fails disagree";
    if (dep == 1 && !(isfinite(r->deploy_time_s) && r->deploy_time_s > 0 && isfinite(r->latch_speed_deg_s) &&
                      isfinite(r->latch_kinetic_energy_j)))
        return "deployed, but no deployment time, latch speed or latch energy";
    if (dep == 0 && (!isnan(r->deploy_time_s) || !isnan(r->latch_speed_deg_s)))
        return "not deployed, but with a deployment time or latch speed";
    if (r->latch_kinetic_energy_j < 0 || !(r->peak_current_a >= 0))
        return "a negative latch energy or peak current";
    if (r->latch_speed_deg_s < 0)
        return "a negative latch speed (the panel reaches the latch moving towards it)";
    return NULL;
}

/* A requirement's name as a settings key writes it: [a-z0-9_], 1..31. */
static int plain_name(const char *s)
{
    size_t n = strspn(s, "abcdefghijklmnopqrstuvwxyz0123456789_");
    return n > 0 && n < 32 && s[n] == '\0';
}

typedef struct rec_at {
    mc_record r;
    unsigned file;
    unsigned long line;
    size_t row;                      /* its keys' values: row of the values read */
} rec_at;

static int cmp_rec(const void *a, const void *b)
{
    const rec_at *x = a, *y = b;
    return (x->r.index > y->r.index) - (x->r.index < y->r.index);
}

/* The columns of a sample file, read by name: the fixed ones (any order)
 * and the toleranced keys' (group.name), with their bands when the file
 * gives them. */
enum { COL_INDEX, COL_DEPLOYED, COL_PASS, COL_FAILS, COL_T, COL_V, COL_E, COL_I, COL_LT, COL_GT, COL_FIXED };
static const char *const col_names[COL_FIXED] = {
    "index", "deployed", "pass", "fails", "deploy_time_s", "latch_speed_deg_s", "latch_kinetic_energy_j",
    "peak_current_a", "latch_peak_torque_nm", "gear_peak_torque_nm",
};
#define MC_COLS_MAX (COL_FIXED + DESIGN_TOL_MAX)

typedef struct cols_info {
    size_t n;                        /* columns                              */
    int kind[MC_COLS_MAX];           /* COL_*, or COL_FIXED + k: toleranced  */
    int has_band[MC_COLS_MAX];
    double lo[MC_COLS_MAX], hi[MC_COLS_MAX];
    /* the bands as the "# bands:" line gives them, by key */
    size_t nb;
    char bname[DESIGN_TOL_MAX][80];
    double blo[DESIGN_TOL_MAX], bhi[DESIGN_TOL_MAX];
    char set[4096];                  /* the names, sorted, ','-joined: the
                                        files must agree on it            */
    size_t nkey;                     /* the toleranced keys' columns, in order */
    char kname[DESIGN_TOL_MAX][80];
} cols_info;

/* fgets, with a CRLF line end read as LF (a file that went through an
 * editor or a Windows share). */
static char *next_line(char *buf, size_t len, FILE *in)
{
    if (!fgets(buf, (int)len, in))
        return NULL;
    size_t n = strlen(buf);
    if (n >= 2 && buf[n - 2] == '\r' && buf[n - 1] == '\n') {
        buf[n - 2] = '\n';
        buf[n - 1] = '\0';
    }
    return buf;
}

/* "spring.stiffness=0.135:0.165,panel.inertia=..." into CI's bands (S is
 * changed). */
static int parse_bands(char *s, cols_info *ci)
{
    for (char *tok = strtok(s, ", \n"); tok; tok = strtok(NULL, ", \n")) {
        char *eq = strchr(tok, '='), *colon = eq ? strchr(eq, ':') : NULL, *end;
        if (!eq || !colon || ci->nb >= DESIGN_TOL_MAX || (size_t)(eq - tok) >= sizeof ci->bname[0])
            return -1;
        memcpy(ci->bname[ci->nb], tok, (size_t)(eq - tok));
        ci->bname[ci->nb][eq - tok] = '\0';
        *colon = '\0';
        ci->blo[ci->nb] = strtod(eq + 1, &end);
        if (*end || !isfinite(ci->blo[ci->nb]))
            return -1;
        ci->bhi[ci->nb] = strtod(colon + 1, &end);
        if (*end || !isfinite(ci->bhi[ci->nb]) || ci->bhi[ci->nb] < ci->blo[ci->nb])
            return -1;
        ci->nb++;
    }
    return 0;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The column names LINE into CI (NULL), or why they are not a sample
 * file's. */
static const char *parse_columns(char *line, cols_info *ci)
{
    char *name[MC_COLS_MAX];
    int seen[COL_FIXED] = { 0 };
    size_t ntol = 0;
    line[strcspn(line, "\n")] = '\0';
    for (char *tok = strtok(line, ","); tok; tok = strtok(NULL, ",")) {
        if (ci->n >= MC_COLS_MAX)
            return "more columns than a sample file has";
        size_t c = ci->n++;
        name[c] = tok;
        int kind = -1;
        for (int k = 0; k < COL_FIXED; k++)
            if (strcmp(tok, col_names[k]) == 0)
                kind = k;
        if (kind >= 0) {
            if (seen[kind]++)
                return "a column named twice";
            ci->kind[c] = kind;
            continue;
        }
        if (!strchr(tok, '.'))
            return "a column that is neither a quantity nor a toleranced key (group.name)";
        if (ntol < DESIGN_TOL_MAX)
            snprintf(ci->kname[ntol], sizeof ci->kname[0], "%.79s", tok);
        ci->kind[c] = COL_FIXED + (int)ntol++;
        ci->nkey = ntol;
        for (size_t b = 0; b < ci->nb; b++)
            if (strcmp(ci->bname[b], tok) == 0) {
                ci->has_band[c] = 1;
                ci->lo[c] = ci->blo[b];
                ci->hi[c] = ci->bhi[b];
            }
        if (ci->nb && !ci->has_band[c])
            return "a toleranced key line 1's bands= does not give";
    }
    for (int k = 0; k < COL_FIXED; k++)
        if (!seen[k])
            return "expected the column names (index, deployed, pass, fails, the quantities, the keys)";
    qsort(name, ci->n, sizeof *name, cmp_str);
    size_t used = 0;
    for (size_t c = 0; c < ci->n && used < sizeof ci->set; c++)
        used += (size_t)snprintf(ci->set + used, sizeof ci->set - used, "%s%s", c ? "," : "", name[c]);
    return NULL;
}

ds_status mc_file_read(const char *const *paths, size_t n, mc_record **recs, uint64_t *samples,
                        uint64_t *seed, mc_reqs *reqs, diag *e)
{
    return mc_file_read_values(paths, n, recs, NULL, NULL, NULL, samples, seed, reqs, e);
}

ds_status mc_file_read_values(const char *const *paths, size_t n, mc_record **recs, double **values,
                               char (*keys)[80], size_t *nkeys, uint64_t *samples, uint64_t *seed,
                               mc_reqs *reqs, diag *e)
{
    rec_at *all = NULL;
    double *vals = NULL;             /* with VALUES: nk a row, in reading order */
    size_t nk = 0, kmap[DESIGN_TOL_MAX];
    char names0[DESIGN_TOL_MAX][80];  /* the first file's keys, in its order */
    size_t have = 0, cap = 0, ncols = 0;
    char line[8192], reqline[sizeof line] = "", bandline[sizeof line], colset[sizeof line] = "";
    ds_status st = DS_OK;
    unsigned long long fp0 = 0;
    *recs = NULL;
    if (values)
        *values = NULL;
    for (size_t f = 0; f < n; f++) {
        FILE *in = fopen(paths[f], "r");
        unsigned long long ns, sd, ra, rb, fp;
        if (!in)
            return free(all), free(vals), diag_fail(e, DS_ERR_IO, "%s: %s", paths[f], strerror(errno));
        if (!next_line(line, sizeof line, in) ||
            sscanf(line, MAGIC "%llu seed=%llu range=%llu:%llu design=%llx", &ns, &sd, &ra, &rb, &fp) != 5 ||
            ns > MC_SAMPLES_MAX || ns == 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:1: not a deploysim --samples-out file", paths[f]);
            goto next;
        }
        /* the bands, at line 1's end (files since 0.2.0; older ones have none) */
        cols_info ci;
        memset(&ci, 0, sizeof ci);
        {
            const char *b = strstr(line, " bands=");
            snprintf(bandline, sizeof bandline, "%s", b ? b + 7 : "");
        }
        if (f == 0) {
            /* (nothing is allocated for the count: records as rows arrive) */
            *samples = ns;
            *seed = sd;
            fp0 = fp;
        } else if (fp != fp0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:1: the samples of another design than %s's (design=%016llx, "
                           "not %016llx): not one run's slices", paths[f], paths[0], fp, fp0);
            goto next;
        } else if (ns != *samples || sd != *seed) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:1: samples=%llu seed=%llu, but %s has samples=%llu seed=%llu: "
                           "not one run's slices", paths[f], ns, sd, paths[0],
                           (unsigned long long)*samples, (unsigned long long)*seed);
            goto next;
        }
        if (!next_line(line, sizeof line, in) || strncmp(line, "# requirements:", 15) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:2: expected the \"# requirements:\" line", paths[f]);
            goto next;
        }
        if (f == 0) {
            snprintf(reqline, sizeof reqline, "%s", line);
            reqs->n = 0;
            for (char *tok = strtok(line + 15, ", \n"); tok; tok = strtok(NULL, ", \n")) {
                /* the names go into JSON and to the terminal: plain only */
                if (!plain_name(tok) || reqs->n >= RUN_REQ_MAX) {
                    st = diag_fail(e, DS_ERR_INPUT, "%s:2: %s", paths[f], reqs->n >= RUN_REQ_MAX
                                   ? "more requirements than a design has"
                                   : "a requirement name that is not a key's name ([a-z0-9_])");
                    goto next;
                }
                snprintf(reqs->name[reqs->n++], sizeof reqs->name[0], "%s", tok);
            }
        } else if (strcmp(reqline, line) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:2: other requirements than %s's", paths[f], paths[0]);
            goto next;
        }
        /* the column names */
        unsigned long ln = 3;
        if (!next_line(line, sizeof line, in)) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:3: expected the column names", paths[f]);
            goto next;
        }
        if (parse_bands(bandline, &ci) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:1: malformed bands=", paths[f]);
            goto next;
        }
        {
            const char *why = parse_columns(line, &ci);
            if (why) {
                st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: %s", paths[f], ln, why);
                goto next;
            }
        }
        if (f == 0) {
            snprintf(colset, sizeof colset, "%s", ci.set);
            ncols = ci.n;
            nk = ci.nkey < DESIGN_TOL_MAX ? ci.nkey : DESIGN_TOL_MAX;
            for (size_t k = 0; k < nk; k++) {
                kmap[k] = k;
                snprintf(names0[k], sizeof names0[k], "%s", ci.kname[k]);
                if (keys)
                    snprintf(keys[k], 80, "%s", ci.kname[k]);
            }
            if (nkeys)
                *nkeys = nk;
        } else if (strcmp(colset, ci.set) != 0) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: other toleranced keys than %s's: not one run's slices",
                           paths[f], ln, paths[0]);
            goto next;
        } else {
            /* the same keys, perhaps in another order: by name */
            for (size_t k = 0; k < nk && k < ci.nkey; k++)
                for (size_t j = 0; j < nk; j++)
                    if (strcmp(ci.kname[k], names0[j]) == 0)
                        kmap[k] = j;
        }
        for (ln++; fgets(line, sizeof line, in); ln++) {
            uint64_t idx = 0, dep = 0, pass = 0, fails = 0;
            double kv[DESIGN_TOL_MAX] = { 0 };
            mc_record r;
            const char *why = NULL;
            char *nl = strchr(line, '\n');
            if (!nl && !feof(in)) {
                st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: a line longer than %zu characters", paths[f], ln,
                               sizeof line - 2);
                goto next;
            }
            if (!nl) {
                /* every row ends with a line end: a row without one was cut
                   (a file still being written, or truncated) */
                st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: the last row has no line end: the file is cut short "
                               "(still being written, or truncated)", paths[f], ln);
                goto next;
            }
            if (nl > line && nl[-1] == '\r')
                nl--; /* CRLF */
            *nl = '\0';
            char *field[MC_COLS_MAX];
            size_t nf = 0;
            for (char *c = line;; c++) {
                if (nf < MC_COLS_MAX)
                    field[nf] = c;
                nf++;
                c = strchr(c, ',');
                if (!c)
                    break;
                *c = '\0';
            }
            if (nf != ncols) {
                st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: a malformed sample row: %zu fields, the header has %zu",
                               paths[f], ln, nf, ncols);
                goto next;
            }
            double *dst[] = { NULL, NULL, NULL, NULL, &r.deploy_time_s, &r.latch_speed_deg_s,
                              &r.latch_kinetic_energy_j, &r.peak_current_a, &r.latch_peak_torque_nm,
                              &r.gear_peak_torque_nm };
            r.latch_peak_torque_nm = r.gear_peak_torque_nm = NAN;
            for (size_t c = 0; !why && c < nf; c++) {
                char *q = field[c];
                int col = ci.kind[c];
                double v;
                if (col == COL_INDEX) why = field_u64(&q, &idx) ? "an index that is not a count" : NULL;
                else if (col == COL_DEPLOYED) why = field_bool(&q, &dep) ? "deployed is not true or false" : NULL;
                else if (col == COL_PASS) why = field_bool(&q, &pass) ? "pass is not true or false" : NULL;
                else if (col == COL_FAILS) why = field_u64(&q, &fails) ? "fails is not a count" : NULL;
                else if (col < COL_FIXED) why = field_double(&q, dst[col]) ? "a field that is not a finite number" : NULL;
                else if (field_double(&q, &v) || !isfinite(v))
                    why = "a toleranced value that is not a finite number";
                else if (ci.has_band[c] && !(v >= ci.lo[c] - 1e-12 * fabs(ci.lo[c]) &&
                                             v <= ci.hi[c] + 1e-12 * fabs(ci.hi[c])))
                    why = "a toleranced value outside its band (line 1's bands=)";
                else if ((size_t)(col - COL_FIXED) < nk)
                    kv[kmap[col - COL_FIXED]] = v;
            }
            if (!why)
                why = record_inconsistent(&r, dep, pass, fails, reqs->n);
            if (why) {
                st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: a malformed sample row: %s", paths[f], ln, why);
                goto next;
            }
            if (idx >= *samples) {
                st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: sample %llu beyond samples=%llu", paths[f], ln,
                               (unsigned long long)idx, (unsigned long long)*samples);
                goto next;
            }
            if (have == cap) {
                size_t nc = cap ? 2 * cap : 1024;
                rec_at *na = realloc(all, nc * sizeof *na);
                if (!na) {
                    st = diag_fail(e, DS_ERR_NOMEM, "%s:%lu: out of memory", paths[f], ln);
                    goto next;
                }
                all = na;
                if (values) {
                    double *nv = realloc(vals, (nc * nk + 1) * sizeof *nv);
                    if (!nv) {
                        st = diag_fail(e, DS_ERR_NOMEM, "%s:%lu: out of memory", paths[f], ln);
                        goto next;
                    }
                    vals = nv;
                }
                cap = nc;
            }
            r.index = idx;
            r.deployed = dep != 0;
            r.pass = pass != 0;
            r.fails = (unsigned)fails;
            all[have].r = r;
            all[have].file = (unsigned)f;
            all[have].line = ln;
            all[have].row = have;
            if (values && nk)
                memcpy(vals + have * nk, kv, nk * sizeof *kv);
            have++;
        }
        if (ferror(in))
            st = diag_fail(e, DS_ERR_IO, "%s: %s", paths[f], strerror(errno ? errno : EIO));
    next:
        fclose(in);
        if (st != DS_OK) {
            free(all);
            free(vals);
            return st;
        }
    }
    /* in index order: each index once, none missing */
    if (have > 1)
        qsort(all, have, sizeof *all, cmp_rec);
    for (size_t k = 1; k < have; k++)
        if (all[k].r.index == all[k - 1].r.index) {
            st = diag_fail(e, DS_ERR_INPUT, "%s:%lu: sample %llu appears twice (overlapping ranges?)",
                           paths[all[k].file], all[k].line, (unsigned long long)all[k].r.index);
            free(all);
            free(vals);
            return st;
        }
    if (n == 0 || have != *samples) {
        uint64_t first = 0;
        while (first < have && all[first].r.index == first)
            first++;
        st = diag_fail(e, DS_ERR_INPUT, "the files hold %llu of %llu samples (sample %llu is missing)",
                       (unsigned long long)have, (unsigned long long)(n ? *samples : 0),
                       (unsigned long long)first);
        free(all);
        free(vals);
        return st;
    }
    mc_record *out = malloc(have * sizeof *out);
    double *ov = values ? malloc((have * nk + 1) * sizeof *ov) : NULL;
    if (!out || (values && !ov)) {
        free(all);
        free(vals);
        free(out);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    }
    for (size_t k = 0; k < have; k++) {
        out[k] = all[k].r;
        if (ov && nk)
            memcpy(ov + k * nk, vals + all[k].row * nk, nk * sizeof *ov);
    }
    free(all);
    free(vals);
    if (values)
        *values = ov;
    *recs = out;
    return DS_OK;
}

