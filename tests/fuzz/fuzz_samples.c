/* SPDX-License-Identifier: MIT */
/* fuzz_samples: a sample file for --summarize (mc_file_read).  Oracles:
 * the file is refused, or its summary equals the summary of the same rows
 * split into two shards (each with the header), read in either order; a
 * file is refused as one exactly when it is refused as its shards; an
 * accepted summary's fractions lie in [0, 1] and its statistics are
 * ordered (min <= p01 <= median <= p99 <= max). */
#include "fuzz.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mc_file.h"
#include "mc_print.h"
#include "montecarlo.h"

/* A header claiming more samples is skipped: mc_file_read allocates them
 * all before reading a row (issue 21 item 5, issue 16's to fix); with the
 * allocation as rows arrive this cap can go. */
#define FUZZ_SAMPLES_MAX 10000

static ds_status summary_of(const char *const *paths, size_t n, char **text, diag *e)
{
    mc_record *recs = NULL;
    uint64_t ns = 0, seed = 0;
    mc_reqs reqs;
    mc_summary sum;
    size_t len = 0;
    *text = NULL;
    ds_status st = mc_file_read(paths, n, &recs, &ns, &seed, &reqs, e);
    if (st == DS_OK && (st = mc_summarize(recs, (size_t)ns, seed, &reqs, &sum, e)) == DS_OK) {
        FILE *f = open_memstream(text, &len);
        if (!f)
            abort();
        mc_print_json(f, &sum, &reqs);
        fclose(f);
        if (!(sum.deployed_fraction >= 0 && sum.deployed_fraction <= 1))
            fuzz_fail("deployed fraction %g", sum.deployed_fraction);
        for (size_t k = 0; k < sum.nreq; k++)
            if (!(sum.fail_fraction[k] >= 0 && sum.fail_fraction[k] <= 1))
                fuzz_fail("requirement %zu fails in a fraction %g", k, sum.fail_fraction[k]);
        const mc_stat *q[] = { &sum.deploy_time_s, &sum.latch_speed_deg_s, &sum.latch_kinetic_energy_j,
                               &sum.peak_current_a };
        for (size_t k = 0; k < 4; k++)
            if (q[k]->n > 0 && !(q[k]->min <= q[k]->p01 && q[k]->p01 <= q[k]->median &&
                                 q[k]->median <= q[k]->p99 && q[k]->p99 <= q[k]->max))
                fuzz_fail("statistic %zu not ordered: %g %g %g %g %g\n%s", k, q[k]->min, q[k]->p01, q[k]->median,
                          q[k]->p99, q[k]->max, *text);
    }
    free(recs);
    return st;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    unsigned long long ns;
    if (size > 16384)
        return 0;
    char *s = fuzz_text(data, size);
    if (sscanf(s, "# deploysim monte-carlo samples=%llu", &ns) == 1 && ns > FUZZ_SAMPLES_MAX) {
        free(s);
        return 0;
    }
    /* the header: three lines; then the rows, split in half */
    const char *p = s;
    for (int k = 0; k < 3 && p; k++)
        if ((p = strchr(p, '\n')))
            p++;
    size_t hlen = p ? (size_t)(p - s) : strlen(s);
    const char *rows = s + hlen, *mid = rows + strlen(rows) / 2;
    while (*mid && mid > rows && mid[-1] != '\n')
        mid++;
    size_t n1 = (size_t)(mid - rows), n2 = strlen(mid);
    char *a = malloc(hlen + n1 + 1), *b = malloc(hlen + n2 + 1);
    if (!a || !b)
        abort();
    memcpy(a, s, hlen);
    memcpy(a + hlen, rows, n1);
    memcpy(b, s, hlen);
    memcpy(b + hlen, mid, n2);
    const char *one[1] = { fuzz_file(0, (const uint8_t *)s, strlen(s)) };
    const char *ab[2] = { fuzz_file(1, (const uint8_t *)a, hlen + n1), fuzz_file(2, (const uint8_t *)b, hlen + n2) };
    const char *ba[2] = { ab[1], ab[0] };
    diag e1 = { "" }, e2 = { "" }, e3 = { "" };
    char *t1, *t2, *t3;
    ds_status s1 = summary_of(one, 1, &t1, &e1), s2 = summary_of(ab, 2, &t2, &e2), s3 = summary_of(ba, 2, &t3, &e3);
    if (s1 != DS_OK && !e1.msg[0])
        fuzz_fail("a sample file refused without a message");
    if ((s1 == DS_OK) != (s2 == DS_OK) || (s2 == DS_OK) != (s3 == DS_OK))
        fuzz_fail("the file is %s, its shards %s and %s: %s | %s | %s", s1 == DS_OK ? "accepted" : "refused",
                  s2 == DS_OK ? "accepted" : "refused", s3 == DS_OK ? "accepted" : "refused", e1.msg, e2.msg,
                  e3.msg);
    if (s1 == DS_OK && (strcmp(t1, t2) != 0 || strcmp(t1, t3) != 0))
        fuzz_fail("the summary of the shards differs:\n%s\n%s\n%s", t1, t2, t3);
    free(t1);
    free(t2);
    free(t3);
    free(a);
    free(b);
    free(s);
    return 0;
}
