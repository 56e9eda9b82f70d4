/* SPDX-License-Identifier: MIT */
/* montecarlo: tolerance samples on POSIX threads, sample files and the
 * summary (see include/montecarlo.h). */
#include "montecarlo.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "tolerance.h"
#include "units.h"
#include "fmtnum.h"

/* ---- the counter-based stream -------------------------------------------- */

/* SplitMix64's finaliser (Steele, Lea and Flood, "Fast splittable
 * pseudorandom number generators", OOPSLA 2014; the constants are those of
 * java.util.SplittableRandom): a bijection of 64-bit words that mixes every
 * input bit into every output bit. */
static uint64_t mix64(uint64_t z)
{
    z += UINT64_C(0x9E3779B97F4A7C15);
    z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
    return z ^ (z >> 31);
}

/* Draw J of key K in sample I: a uniform double in (0, 1), from the top 53
 * bits of the hash of the counter (seed, i, k, j). */
static double uniform01(uint64_t seed, uint64_t i, unsigned k, unsigned j)
{
    uint64_t h = mix64(mix64(mix64(seed) ^ i) ^ (((uint64_t)k << 32) | j));
    return ((double)(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

double mc_draw(uint64_t seed, uint64_t i, unsigned k, design_dist dist)
{
    if (dist != DESIGN_DIST_NORMAL)
        return 2.0 * uniform01(seed, i, k, 0) - 1.0;
    /* Box-Muller: z = sqrt(-2 ln u1) cos(2 pi u2) is standard normal; redrawn
     * (next pair of counters) beyond 3 sigma, so |u| = |z| / 3 <= 1. */
    for (unsigned j = 0; j < 64; j += 2) {
        double u1 = uniform01(seed, i, k, j), u2 = uniform01(seed, i, k, j + 1);
        double z = sqrt(-2.0 * log(u1)) * cos(2.0 * UNITS_PI * u2);
        if (fabs(z) <= 3.0)
            return z / 3.0;
    }
    return 0.0; /* 32 draws beyond 3 sigma: probability 0.0027^32 */
}

/* ---- running ------------------------------------------------------------- */

#define CHUNK 32

typedef struct pool {
    const design *d;
    const mc_opts *o;
    mc_record *recs;
    double *values;               /* (to - from) x ntol, or NULL           */
    pthread_mutex_t lock;
    uint64_t next, done;          /* next sample to claim, samples finished */
    atomic_int stop;              /* set on error or by the progress hook  */
    ds_status status;
    diag err;
    model_stop hook;              /* the starting thread's stop hook       */
} pool;

static void *worker(void *arg)
{
    pool *pl = arg;
    model_stop_set(pl->hook);
    const design *d = pl->d;
    size_t nt = d->ntol;
    design *w = malloc(sizeof *w);
    diag e = { "" };
    ds_status st = DS_OK;
    if (!w) {
        st = diag_fail(&e, DS_ERR_NOMEM, "out of memory");
        goto out;
    }
    *w = *d;
    for (;;) {
        uint64_t a, b;
        pthread_mutex_lock(&pl->lock);
        if (atomic_load(&pl->stop) || pl->next >= pl->o->to) {
            pthread_mutex_unlock(&pl->lock);
            break;
        }
        a = pl->next;
        b = a + CHUNK < pl->o->to ? a + CHUNK : pl->o->to;
        pl->next = b;
        pthread_mutex_unlock(&pl->lock);
        uint64_t i = a;
        for (; i < b && !atomic_load(&pl->stop); i++) {
            double u[DESIGN_TOL_MAX], v[DESIGN_TOL_MAX];
            run_result rr;
            const model_result *r = &rr.model;
            const study_reqs *q = &rr.reqs;
            for (size_t k = 0; k < nt; k++)
                u[k] = mc_draw(pl->o->seed, i, (unsigned)k, d->tol[k].dist);
            tol_values(d, u, v);
            tol_set_values(w, v);
            if ((st = tol_run(w, &rr, &e)) != DS_OK) {
                char msg[sizeof e.msg];
                snprintf(msg, sizeof msg, "%s", e.msg);
                diag_fail(&e, st, "sample %llu: %s", (unsigned long long)i, msg);
                goto out;
            }
            mc_record *rec = &pl->recs[i - pl->o->from];
            rec->index = i;
            rec->deployed = r->deployed;
            rec->pass = q->all_pass;
            rec->fails = 0;
            for (size_t k = 0; k < q->n; k++)
                if (!q->r[k].pass)
                    rec->fails |= 1u << k;
            rec->deploy_time_s = study_quantity_value(r, &rr.margins, STUDY_Q_DEPLOY_TIME);
            rec->latch_speed_deg_s = study_quantity_value(r, &rr.margins, STUDY_Q_LATCH_SPEED) / UNITS_DEG;
            rec->latch_kinetic_energy_j = study_quantity_value(r, &rr.margins, STUDY_Q_LATCH_ENERGY);
            rec->peak_current_a = study_quantity_value(r, &rr.margins, STUDY_Q_PEAK_CURRENT);
            rec->latch_peak_torque_nm = study_quantity_value(r, &rr.margins, STUDY_Q_LATCH_TORQUE);
            rec->gear_peak_torque_nm = study_quantity_value(r, &rr.margins, STUDY_Q_GEAR_TORQUE);
            if (pl->values)
                memcpy(pl->values + (i - pl->o->from) * nt, v, nt * sizeof *v);
        }
        pthread_mutex_lock(&pl->lock);
        pl->done += i - a;
        pthread_mutex_unlock(&pl->lock);
    }
out:
    if (st != DS_OK) {
        pthread_mutex_lock(&pl->lock);
        if (pl->status == DS_OK) {
            pl->status = st;
            pl->err = e;
        }
        atomic_store(&pl->stop, 1);
        pthread_mutex_unlock(&pl->lock);
    }
    free(w);
    return NULL;
}

static void reqs_of(const design *d, mc_reqs *reqs)
{
    study_reqs q;
    study_requirements_list(d, &q);
    reqs->n = q.n;
    for (size_t k = 0; k < q.n; k++)
        snprintf(reqs->name[k], sizeof reqs->name[k], "%s", q.r[k].name);
}

ds_status mc_run(const design *d, const mc_opts *o, mc_record **recs, mc_reqs *reqs, diag *e)
{
    return mc_run_values(d, o, recs, NULL, reqs, e);
}

ds_status mc_run_values(const design *d, const mc_opts *o, mc_record **recs, double **values, mc_reqs *reqs,
                        diag *e)
{
    pool pl;
    pthread_t th[MC_THREADS_MAX];
    unsigned nth = 0;
    ds_status st;
    *recs = NULL;
    if (values)
        *values = NULL;
    if (!(o->from <= o->to && o->to <= o->samples && o->samples <= MC_SAMPLES_MAX))
        return diag_fail(e, DS_ERR_INPUT, "--sample-range %llu:%llu is not within 0:%llu",
                         (unsigned long long)o->from, (unsigned long long)o->to,
                         (unsigned long long)o->samples);
    if (d->ntol == 0)
        return diag_fail(e, DS_ERR_INPUT, "the design has no tolerances (give tolerances = { ... }; or "
                         "--set tolerances.spring.stiffness=\"10 %%\")");
    if ((st = tol_check(d, e)) != DS_OK)
        return st;
    reqs_of(d, reqs);
    memset(&pl, 0, sizeof pl);
    pl.d = d;
    pl.o = o;
    size_t n = (size_t)(o->to - o->from);
    pl.recs = calloc(n ? n : 1, sizeof *pl.recs);
    if (o->samples_out || values)
        pl.values = calloc(n ? n * d->ntol : 1, sizeof *pl.values);
    if (!pl.recs || ((o->samples_out || values) && !pl.values)) {
        free(pl.recs);
        free(pl.values);
        return diag_fail(e, DS_ERR_NOMEM, "out of memory for %zu samples", n);
    }
    for (size_t i = 0; i < n; i++)
        pl.recs[i].index = UINT64_MAX; /* not run (yet) */
    pl.next = o->from;
    pl.hook = model_stop_get();
    atomic_init(&pl.stop, 0);
    /* the hook's first call before any sample: the study shows that it has
       begun however soon it ends, and a stop asked already is honoured */
    if (o->progress && o->progress(0, n, o->user)) {
        atomic_store(&pl.stop, 1);
        pl.status = DS_ERR_INTERRUPTED;
    }
    pthread_mutex_init(&pl.lock, NULL);
    unsigned want = o->threads < 1 ? 1 : o->threads > MC_THREADS_MAX ? MC_THREADS_MAX : o->threads;
    for (; nth < want; nth++)
        if (pthread_create(&th[nth], NULL, worker, &pl) != 0)
            break;
    if (nth == 0)
        worker(&pl); /* no thread could start: run here */
    /* progress from this thread while the workers run */
    while (o->progress && nth > 0) {
        pthread_mutex_lock(&pl.lock);
        uint64_t done = pl.done;
        int over = atomic_load(&pl.stop) || done >= n;
        pthread_mutex_unlock(&pl.lock);
        if (over)
            break;
        if (o->progress((size_t)done, n, o->user)) {
            pthread_mutex_lock(&pl.lock);
            atomic_store(&pl.stop, 1);
            if (pl.status == DS_OK)
                pl.status = DS_ERR_INTERRUPTED;
            pthread_mutex_unlock(&pl.lock);
            break;
        }
        struct timespec ts = { 0, 50 * 1000 * 1000 };
        nanosleep(&ts, NULL);
    }
    for (unsigned k = 0; k < nth; k++)
        pthread_join(th[k], NULL);
    pthread_mutex_destroy(&pl.lock);
    if (pl.status == DS_ERR_INTERRUPTED) {
        /* the finished samples up to the first gap: the study of that slice */
        size_t k = 0;
        while (k < n && pl.recs[k].index != UINT64_MAX)
            k++;
        if (o->done)
            *o->done = k;
        diag_fail(e, DS_ERR_INTERRUPTED, "stopped: the first %zu of %zu samples are done", k, n);
        if (o->samples_out) {
            mc_opts part = *o;
            part.to = o->from + k;
            mc_write_header(o->samples_out, d, &part, reqs);
            for (size_t i = 0; i < k; i++)
                mc_write_record(o->samples_out, &pl.recs[i], pl.values + i * d->ntol, d->ntol);
        }
        if (values)
            *values = pl.values;
        else
            free(pl.values);
        *recs = pl.recs;
        return DS_ERR_INTERRUPTED;
    }
    if (pl.status != DS_OK) {
        *e = pl.err;
        free(pl.recs);
        free(pl.values);
        return pl.status;
    }
    if (o->samples_out) {
        mc_write_header(o->samples_out, d, o, reqs);
        for (size_t i = 0; i < n; i++)
            mc_write_record(o->samples_out, &pl.recs[i], pl.values + i * d->ntol, d->ntol);
    }
    if (values)
        *values = pl.values;
    else
        free(pl.values);
    *recs = pl.recs;
    return DS_OK;
}

/* ---- sample files ---------------------------------------------------------- */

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

void mc_write_header(FILE *out, const design *d, const mc_opts *o, const mc_reqs *reqs)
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

void mc_write_record(FILE *out, const mc_record *r, const double *values, size_t nvalues)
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
 * decimal number as mc_write_record writes it (no inf, nan, hex or a value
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

/* Why row R (NREQ requirements) cannot have been written by mc_write_record,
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

ds_status mc_read_files(const char *const *paths, size_t n, mc_record **recs, uint64_t *samples,
                        uint64_t *seed, mc_reqs *reqs, diag *e)
{
    return mc_read_files_values(paths, n, recs, NULL, NULL, NULL, samples, seed, reqs, e);
}

ds_status mc_read_files_values(const char *const *paths, size_t n, mc_record **recs, double **values,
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
                if (!plain_name(tok) || reqs->n >= STUDY_REQ_MAX) {
                    st = diag_fail(e, DS_ERR_INPUT, "%s:2: %s", paths[f], reqs->n >= STUDY_REQ_MAX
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

/* ---- the summary ------------------------------------------------------------ */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Percentile P of sorted V[0..N) by linear interpolation between order
 * statistics (Hyndman and Fan's definition 7, R's and NumPy's default):
 * h = (n - 1) p, x = v[floor h] + (h - floor h) (v[floor h + 1] - v[floor h]). */
static double percentile(const double *v, size_t n, double p)
{
    double h = (double)(n - 1) * p;
    size_t lo = (size_t)floor(h);
    if (lo + 1 >= n)
        return v[n - 1];
    return v[lo] + (h - (double)lo) * (v[lo + 1] - v[lo]);
}

static void stat_of(double *v, size_t n, mc_stat *s)
{
    s->n = n;
    if (n == 0) {
        s->min = s->p01 = s->median = s->mean = s->p99 = s->max = NAN;
        return;
    }
    qsort(v, n, sizeof *v, cmp_double);
    /* the mean about the middle value, so that a sum of large values cannot
       overflow (equal values give themselves exactly) */
    double mid = v[n / 2], sum = 0.0;
    for (size_t k = 0; k < n; k++)
        sum += v[k] - mid;
    s->min = v[0];
    s->max = v[n - 1];
    s->p01 = percentile(v, n, 0.01);
    s->median = percentile(v, n, 0.5);
    s->p99 = percentile(v, n, 0.99);
    s->mean = mid + sum / (double)n;
}

ds_status mc_summarize(const mc_record *recs, size_t n, uint64_t seed, const mc_reqs *reqs,
                       mc_summary *s, diag *e)
{
    double *v = malloc((n ? n : 1) * sizeof *v);
    size_t m, deployed = 0, passed = 0, fails[STUDY_REQ_MAX] = { 0 };
    if (!v)
        return diag_fail(e, DS_ERR_NOMEM, "out of memory");
    memset(s, 0, sizeof *s);
    s->samples = n;
    s->seed = seed;
    for (size_t i = 0; i < n; i++) {
        deployed += recs[i].deployed != 0;
        passed += recs[i].pass != 0;
        for (size_t k = 0; k < reqs->n; k++)
            fails[k] += (recs[i].fails >> k) & 1u;
    }
#define COLLECT(field) \
    do { \
        m = 0; \
        for (size_t i = 0; i < n; i++) \
            if (!isnan(recs[i].field)) \
                v[m++] = recs[i].field; \
        stat_of(v, m, &s->field); \
    } while (0)
    COLLECT(deploy_time_s);
    COLLECT(latch_speed_deg_s);
    COLLECT(latch_kinetic_energy_j);
    COLLECT(peak_current_a);
    COLLECT(latch_peak_torque_nm);
    COLLECT(gear_peak_torque_nm);
#undef COLLECT
    free(v);
    s->deployed_fraction = n ? (double)deployed / (double)n : NAN;
    s->nreq = reqs->n;
    s->yield = reqs->n && n ? (double)passed / (double)n : NAN;
    s->most_failed = -1;
    for (size_t k = 0; k < reqs->n; k++) {
        s->fail_fraction[k] = n ? (double)fails[k] / (double)n : NAN;
        if (fails[k] > 0 && (s->most_failed < 0 || fails[k] > fails[s->most_failed]))
            s->most_failed = (int)k;
    }
    return DS_OK;
}

/* %.10g with '.', or null. */
static void json_num(FILE *out, double v)
{
    char t[FMTNUM_MAX];
    fmtnum_json(v, 0, t);
    fputs(t, out);
}

static void json_stat(FILE *out, const char *name, const mc_stat *st)
{
    fprintf(out, ", \"%s\": {\"min\": ", name);
    json_num(out, st->min);
    fputs(", \"p01\": ", out);
    json_num(out, st->p01);
    fputs(", \"median\": ", out);
    json_num(out, st->median);
    fputs(", \"mean\": ", out);
    json_num(out, st->mean);
    fputs(", \"p99\": ", out);
    json_num(out, st->p99);
    fputs(", \"max\": ", out);
    json_num(out, st->max);
    fputc('}', out);
}

void mc_print_json(FILE *out, const mc_summary *s, const mc_reqs *reqs)
{
    fprintf(out, "{\"monte_carlo\": {\"samples\": %llu, \"seed\": %llu, \"deployed_fraction\": ",
            (unsigned long long)s->samples, (unsigned long long)s->seed);
    json_num(out, s->deployed_fraction);
    fputs(", \"yield\": ", out);
    json_num(out, s->yield);
    json_stat(out, "deploy_time_s", &s->deploy_time_s);
    json_stat(out, "latch_speed_deg_s", &s->latch_speed_deg_s);
    json_stat(out, "latch_kinetic_energy_j", &s->latch_kinetic_energy_j);
    json_stat(out, "peak_current_a", &s->peak_current_a);
    if (s->latch_peak_torque_nm.n)
        json_stat(out, "latch_peak_torque_nm", &s->latch_peak_torque_nm);
    if (s->gear_peak_torque_nm.n)
        json_stat(out, "gear_peak_torque_nm", &s->gear_peak_torque_nm);
    if (reqs->n) {
        fputs(", \"most_failed_requirement\": ", out);
        if (s->most_failed >= 0)
            fprintf(out, "\"%s\"", reqs->name[s->most_failed]);
        else
            fputs("null", out);
        fputs(", \"requirement_fail_fraction\": {", out);
        for (size_t k = 0; k < reqs->n; k++) {
            fprintf(out, "%s\"%s\": ", k ? ", " : "", reqs->name[k]);
            json_num(out, s->fail_fraction[k]);
        }
        fputc('}', out);
    }
    fputs("}}\n", out);
}

static void text_stat(FILE *out, const char *name, const char *unit, const mc_stat *st)
{
    fprintf(out, "%-24s %-6s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g %9zu\n", name, unit, st->min, st->p01,
            st->median, st->mean, st->p99, st->max, st->n);
}

void mc_print_text(FILE *out, const mc_summary *s, const mc_reqs *reqs)
{
    fprintf(out, "monte carlo: %llu samples, seed %llu; deployed %.6g %%", (unsigned long long)s->samples,
            (unsigned long long)s->seed, 100.0 * s->deployed_fraction);
    if (reqs->n)
        fprintf(out, "; yield %.6g %% (every requirement passes)", 100.0 * s->yield);
    fprintf(out, "\n%-24s %-6s %12s %12s %12s %12s %12s %12s %9s\n", "quantity", "unit", "min", "p01", "median",
            "mean", "p99", "max", "defined");
    text_stat(out, "deploy_time", "s", &s->deploy_time_s);
    text_stat(out, "latch_speed", "deg/s", &s->latch_speed_deg_s);
    text_stat(out, "latch_kinetic_energy", "J", &s->latch_kinetic_energy_j);
    text_stat(out, "peak_current", "A", &s->peak_current_a);
    if (s->latch_peak_torque_nm.n)
        text_stat(out, "latch_peak_torque", "N m", &s->latch_peak_torque_nm);
    if (s->gear_peak_torque_nm.n)
        text_stat(out, "gear_peak_torque", "N m", &s->gear_peak_torque_nm);
    for (size_t k = 0; k < reqs->n; k++)
        fprintf(out, "requirement %-20s fails in %.6g %% of the samples%s\n", reqs->name[k],
                100.0 * s->fail_fraction[k], (int)k == s->most_failed ? " (the most)" : "");
}

/* %.10g with '.', or empty. */
static void csv_num(FILE *out, double v)
{
    char t[40];
    fputc(',', out);
    if (!isfinite(v))
        return;
    units_format_c(v, 10, t, sizeof t);
    fputs(t, out);
}

void mc_print_csv(FILE *out, const mc_summary *s, const mc_reqs *reqs)
{
    const struct { const char *name; const mc_stat *st; } q[] = {
        { "deploy_time_s", &s->deploy_time_s }, { "latch_speed_deg_s", &s->latch_speed_deg_s },
        { "latch_kinetic_energy_j", &s->latch_kinetic_energy_j }, { "peak_current_a", &s->peak_current_a },
        { "latch_peak_torque_nm", &s->latch_peak_torque_nm }, { "gear_peak_torque_nm", &s->gear_peak_torque_nm },
    };
    fputs("quantity,samples,seed,deployed_fraction,yield,most_failed_requirement,min,p01,median,mean,p99,max,"
          "defined\n", out);
    for (size_t k = 0; k < sizeof q / sizeof q[0]; k++) {
        if (k >= 4 && q[k].st->n == 0)
            continue; /* the lock-up's: only with a compliant latch */
        fprintf(out, "%s,%llu,%llu", q[k].name, (unsigned long long)s->samples, (unsigned long long)s->seed);
        csv_num(out, s->deployed_fraction);
        csv_num(out, s->yield);
        fprintf(out, ",%s", s->most_failed >= 0 ? reqs->name[s->most_failed] : "");
        csv_num(out, q[k].st->min);
        csv_num(out, q[k].st->p01);
        csv_num(out, q[k].st->median);
        csv_num(out, q[k].st->mean);
        csv_num(out, q[k].st->p99);
        csv_num(out, q[k].st->max);
        fprintf(out, ",%zu\n", q[k].st->n);
    }
}
