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

/* The reading of sample files: the rows read so far, and what every file
 * must agree on with the first. */
typedef struct reader {
    rec_at *all;                     /* the rows read, in reading order      */
    size_t have, cap;                /* ... their count and room             */
    double *vals;                    /* with values: nk a row, reading order */
    int values;                      /* the keys' values are wanted          */
    size_t nk;                       /* the toleranced keys (the first file's) */
    size_t kmap[DESIGN_TOL_MAX];     /* this file's key k is the first's kmap[k] */
    char names0[DESIGN_TOL_MAX][80]; /* the first file's keys, in its order  */
    size_t ncols;                    /* the first file's columns             */
    char reqline[8192];              /* the first file's "# requirements:"   */
    char colset[8192];               /* the first file's sorted column names */
    unsigned long long fp0;          /* the first file's design fingerprint  */
    uint64_t *samples, *seed;        /* the first file's, the caller's       */
    mc_reqs *reqs;                   /* the caller's: the requirements read  */
    char (*keys)[80];                /* NULL, or the caller's: the key names */
    size_t *nkeys;                   /* NULL, or the caller's: their count   */
} reader;

/* Line 1 of file F (PATH) in LINE: the magic with samples, seed, range and
 * the design's fingerprint, as the first file's; its bands into BANDLINE
 * (files since 0.2.0; older ones have none). */
static ds_status read_line1(reader *rd, size_t f, const char *path, const char *first, const char *line,
                            char *bandline, size_t len, diag *e)
{
    unsigned long long ns, sd, ra, rb, fp;
    if (sscanf(line, MAGIC "%llu seed=%llu range=%llu:%llu design=%llx", &ns, &sd, &ra, &rb, &fp) != 5 ||
        ns > MC_SAMPLES_MAX || ns == 0)
        return diag_fail(e, DS_ERR_INPUT, "%s:1: not a deploysim --samples-out file", path);
    const char *b = strstr(line, " bands=");
    snprintf(bandline, len, "%s", b ? b + 7 : "");
    if (f == 0) {
        /* (nothing is allocated for the count: records as rows arrive) */
        *rd->samples = ns;
        *rd->seed = sd;
        rd->fp0 = fp;
    } else if (fp != rd->fp0) {
        return diag_fail(e, DS_ERR_INPUT, "%s:1: the samples of another design than %s's (design=%016llx, "
                         "not %016llx): not one run's slices", path, first, fp, rd->fp0);
    } else if (ns != *rd->samples || sd != *rd->seed) {
        return diag_fail(e, DS_ERR_INPUT, "%s:1: samples=%llu seed=%llu, but %s has samples=%llu seed=%llu: "
                         "not one run's slices", path, ns, sd, first,
                         (unsigned long long)*rd->samples, (unsigned long long)*rd->seed);
    }
    return DS_OK;
}

/* Line 2 of file F (PATH) in LINE (changed): the requirements, read from
 * the first file and the same in every other. */
static ds_status read_requirements(reader *rd, size_t f, const char *path, const char *first, char *line,
                                   diag *e)
{
    mc_reqs *reqs = rd->reqs;
    if (strncmp(line, "# requirements:", 15) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s:2: expected the \"# requirements:\" line", path);
    if (f != 0) {
        if (strcmp(rd->reqline, line) != 0)
            return diag_fail(e, DS_ERR_INPUT, "%s:2: other requirements than %s's", path, first);
        return DS_OK;
    }
    snprintf(rd->reqline, sizeof rd->reqline, "%s", line);
    reqs->n = 0;
    for (char *tok = strtok(line + 15, ", \n"); tok; tok = strtok(NULL, ", \n")) {
        /* the names go into JSON and to the terminal: plain only */
        if (!plain_name(tok) || reqs->n >= RUN_REQ_MAX)
            return diag_fail(e, DS_ERR_INPUT, "%s:2: %s", path, reqs->n >= RUN_REQ_MAX
                             ? "more requirements than a design has"
                             : "a requirement name that is not a key's name ([a-z0-9_])");
        snprintf(reqs->name[reqs->n++], sizeof reqs->name[0], "%s", tok);
    }
    return DS_OK;
}

/* Line 3 of file F (PATH) in LINE (changed): the column names into CI,
 * with the bands of line 1 (BANDLINE, changed); the first file's keys are
 * the keys, every other file's the same, perhaps in another order (kmap). */
static ds_status read_columns(reader *rd, size_t f, const char *path, const char *first, char *line,
                              char *bandline, cols_info *ci, diag *e)
{
    if (parse_bands(bandline, ci) != 0)
        return diag_fail(e, DS_ERR_INPUT, "%s:1: malformed bands=", path);
    const char *why = parse_columns(line, ci);
    if (why)
        return diag_fail(e, DS_ERR_INPUT, "%s:3: %s", path, why);
    if (f == 0) {
        snprintf(rd->colset, sizeof rd->colset, "%s", ci->set);
        rd->ncols = ci->n;
        rd->nk = ci->nkey < DESIGN_TOL_MAX ? ci->nkey : DESIGN_TOL_MAX;
        for (size_t k = 0; k < rd->nk; k++) {
            rd->kmap[k] = k;
            snprintf(rd->names0[k], sizeof rd->names0[k], "%s", ci->kname[k]);
            if (rd->keys)
                snprintf(rd->keys[k], 80, "%s", ci->kname[k]);
        }
        if (rd->nkeys)
            *rd->nkeys = rd->nk;
    } else if (strcmp(rd->colset, ci->set) != 0) {
        return diag_fail(e, DS_ERR_INPUT, "%s:3: other toleranced keys than %s's: not one run's slices",
                         path, first);
    } else {
        /* the same keys, perhaps in another order: by name */
        for (size_t k = 0; k < rd->nk && k < ci->nkey; k++)
            for (size_t j = 0; j < rd->nk; j++)
                if (strcmp(ci->kname[k], rd->names0[j]) == 0)
                    rd->kmap[k] = j;
    }
    return DS_OK;
}

/* The fields of a sample row LINE (its line end cut off; changed) by CI's
 * columns into *R, *IDX, *DEP, *PASS, *FAILS and the keys' values KV (the
 * first file's order), or why they are not a sample's. */
static const char *parse_row(const reader *rd, char *line, const cols_info *ci, mc_record *r, uint64_t *idx,
                             uint64_t *dep, uint64_t *pass, uint64_t *fails, double *kv, char *why_nf,
                             size_t why_len)
{
    char *field[MC_COLS_MAX];
    size_t nf = 0;
    const char *why = NULL;
    for (char *c = line;; c++) {
        if (nf < MC_COLS_MAX)
            field[nf] = c;
        nf++;
        c = strchr(c, ',');
        if (!c)
            break;
        *c = '\0';
    }
    if (nf != rd->ncols) {
        snprintf(why_nf, why_len, "%zu fields, the header has %zu", nf, rd->ncols);
        return why_nf;
    }
    double *dst[] = { NULL, NULL, NULL, NULL, &r->deploy_time_s, &r->latch_speed_deg_s,
                      &r->latch_kinetic_energy_j, &r->peak_current_a, &r->latch_peak_torque_nm,
                      &r->gear_peak_torque_nm };
    r->latch_peak_torque_nm = r->gear_peak_torque_nm = NAN;
    for (size_t c = 0; !why && c < nf; c++) {
        char *q = field[c];
        int col = ci->kind[c];
        double v;
        if (col == COL_INDEX) why = field_u64(&q, idx) ? "an index that is not a count" : NULL;
        else if (col == COL_DEPLOYED) why = field_bool(&q, dep) ? "deployed is not true or false" : NULL;
        else if (col == COL_PASS) why = field_bool(&q, pass) ? "pass is not true or false" : NULL;
        else if (col == COL_FAILS) why = field_u64(&q, fails) ? "fails is not a count" : NULL;
        else if (col < COL_FIXED) why = field_double(&q, dst[col]) ? "a field that is not a finite number" : NULL;
        else if (field_double(&q, &v) || !isfinite(v))
            why = "a toleranced value that is not a finite number";
        else if (ci->has_band[c] && !(v >= ci->lo[c] - 1e-12 * fabs(ci->lo[c]) &&
                                      v <= ci->hi[c] + 1e-12 * fabs(ci->hi[c])))
            why = "a toleranced value outside its band (line 1's bands=)";
        else if ((size_t)(col - COL_FIXED) < rd->nk)
            kv[rd->kmap[col - COL_FIXED]] = v;
    }
    return why ? why : record_inconsistent(r, *dep, *pass, *fails, rd->reqs->n);
}

/* Row R (file F, line LN) and its keys' values KV kept in RD.  DS_ERR_NOMEM
 * (named by PATH:LN) when there is no room. */
static ds_status keep_row(reader *rd, const mc_record *r, const double *kv, size_t f, const char *path,
                          unsigned long ln, diag *e)
{
    if (rd->have == rd->cap) {
        size_t nc = rd->cap ? 2 * rd->cap : 1024;
        rec_at *na = realloc(rd->all, nc * sizeof *na);
        if (!na)
            return diag_fail(e, DS_ERR_NOMEM, "%s:%lu: out of memory", path, ln);
        rd->all = na;
        if (rd->values) {
            double *nv = realloc(rd->vals, (nc * rd->nk + 1) * sizeof *nv);
            if (!nv)
                return diag_fail(e, DS_ERR_NOMEM, "%s:%lu: out of memory", path, ln);
            rd->vals = nv;
        }
        rd->cap = nc;
    }
    rec_at *a = &rd->all[rd->have];
    a->r = *r;
    a->file = (unsigned)f;
    a->line = ln;
    a->row = rd->have;
    if (rd->values && rd->nk)
        memcpy(rd->vals + rd->have * rd->nk, kv, rd->nk * sizeof *kv);
    rd->have++;
    return DS_OK;
}

/* The sample rows of file F (PATH) from IN, line 4 on, into RD. */
static ds_status read_rows(reader *rd, size_t f, const char *path, FILE *in, char *line, size_t len,
                           const cols_info *ci, diag *e)
{
    ds_status st;
    for (unsigned long ln = 4; fgets(line, (int)len, in); ln++) {
        uint64_t idx = 0, dep = 0, pass = 0, fails = 0;
        double kv[DESIGN_TOL_MAX] = { 0 };
        mc_record r = { 0 }; /* warned: not in the file (the summary reads none) */
        char why_nf[80];
        char *nl = strchr(line, '\n');
        if (!nl && !feof(in))
            return diag_fail(e, DS_ERR_INPUT, "%s:%lu: a line longer than %zu characters", path, ln, len - 2);
        if (!nl) {
            /* every row ends with a line end: a row without one was cut
               (a file still being written, or truncated) */
            return diag_fail(e, DS_ERR_INPUT, "%s:%lu: the last row has no line end: the file is cut short "
                             "(still being written, or truncated)", path, ln);
        }
        if (nl > line && nl[-1] == '\r')
            nl--; /* CRLF */
        *nl = '\0';
        const char *why = parse_row(rd, line, ci, &r, &idx, &dep, &pass, &fails, kv, why_nf, sizeof why_nf);
        if (why)
            return diag_fail(e, DS_ERR_INPUT, "%s:%lu: a malformed sample row: %s", path, ln, why);
        if (idx >= *rd->samples)
            return diag_fail(e, DS_ERR_INPUT, "%s:%lu: sample %llu beyond samples=%llu", path, ln,
                             (unsigned long long)idx, (unsigned long long)*rd->samples);
        r.index = idx;
        r.deployed = dep != 0;
        r.pass = pass != 0;
        r.fails = (unsigned)fails;
        if ((st = keep_row(rd, &r, kv, f, path, ln, e)) != DS_OK)
            return st;
    }
    return DS_OK;
}

/* File F of PATHS into RD: its three header lines, then its rows. */
static ds_status read_file(reader *rd, const char *const *paths, size_t f, diag *e)
{
    const char *path = paths[f];
    char line[8192], bandline[sizeof line];
    cols_info ci;
    ds_status st;
    FILE *in = fopen(path, "r");
    if (!in)
        return diag_fail(e, DS_ERR_IO, "%s: %s", path, strerror(errno));
    memset(&ci, 0, sizeof ci);
    if (!next_line(line, sizeof line, in)) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:1: not a deploysim --samples-out file", path);
        goto cleanup;
    }
    if ((st = read_line1(rd, f, path, paths[0], line, bandline, sizeof bandline, e)) != DS_OK)
        goto cleanup;
    if (!next_line(line, sizeof line, in)) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:2: expected the \"# requirements:\" line", path);
        goto cleanup;
    }
    if ((st = read_requirements(rd, f, path, paths[0], line, e)) != DS_OK)
        goto cleanup;
    if (!next_line(line, sizeof line, in)) {
        st = diag_fail(e, DS_ERR_INPUT, "%s:3: expected the column names", path);
        goto cleanup;
    }
    if ((st = read_columns(rd, f, path, paths[0], line, bandline, &ci, e)) != DS_OK
        || (st = read_rows(rd, f, path, in, line, sizeof line, &ci, e)) != DS_OK)
        goto cleanup;
    if (ferror(in))
        st = diag_fail(e, DS_ERR_IO, "%s: %s", path, strerror(errno ? errno : EIO));
cleanup:
    fclose(in);
    return st;
}

/* RD's rows in index order: each index once, none missing. */
static ds_status in_index_order(reader *rd, const char *const *paths, size_t n, diag *e)
{
    rec_at *all = rd->all;
    size_t have = rd->have;
    if (have > 1)
        qsort(all, have, sizeof *all, cmp_rec);
    for (size_t k = 1; k < have; k++)
        if (all[k].r.index == all[k - 1].r.index)
            return diag_fail(e, DS_ERR_INPUT, "%s:%lu: sample %llu appears twice (overlapping ranges?)",
                             paths[all[k].file], all[k].line, (unsigned long long)all[k].r.index);
    if (n == 0 || have != *rd->samples) {
        uint64_t first = 0;
        while (first < have && all[first].r.index == first)
            first++;
        return diag_fail(e, DS_ERR_INPUT, "the files hold %llu of %llu samples (sample %llu is missing)",
                         (unsigned long long)have, (unsigned long long)(n ? *rd->samples : 0),
                         (unsigned long long)first);
    }
    return DS_OK;
}

ds_status mc_file_read_values(const char *const *paths, size_t n, mc_record **recs, double **values,
                               char (*keys)[80], size_t *nkeys, uint64_t *samples, uint64_t *seed,
                               mc_reqs *reqs, diag *e)
{
    reader *rd = calloc(1, sizeof *rd);
    mc_record *out = NULL;
    double *ov = NULL;
    ds_status st = DS_OK;
    *recs = NULL;
    if (values)
        *values = NULL;
    if (!rd)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    rd->values = values != NULL;
    rd->samples = samples;
    rd->seed = seed;
    rd->reqs = reqs;
    rd->keys = keys;
    rd->nkeys = nkeys;
    for (size_t f = 0; f < n && st == DS_OK; f++)
        st = read_file(rd, paths, f, e);
    if (st != DS_OK || (st = in_index_order(rd, paths, n, e)) != DS_OK)
        goto cleanup;
    size_t have = rd->have, nk = rd->nk;
    out = malloc(have * sizeof *out);
    ov = values ? malloc((have * nk + 1) * sizeof *ov) : NULL;
    if (!out || (values && !ov)) {
        st = diag_fail(e, DS_ERR_NOMEM, "out of memory");
        goto cleanup;
    }
    for (size_t k = 0; k < have; k++) {
        out[k] = rd->all[k].r;
        if (ov && nk)
            memcpy(ov + k * nk, rd->vals + rd->all[k].row * nk, nk * sizeof *ov);
    }
    if (values)
        *values = ov;
    *recs = out;
    out = NULL;
    ov = NULL;
cleanup:
    free(out);
    free(ov);
    free(rd->all);
    free(rd->vals);
    free(rd);
    return st;
}
