/* SPDX-License-Identifier: MIT */
/* fuzz_measured: a --measured spec ('r_ext=50ohm,deploy_time=10s,
 * latch_speed=40 deg/s'; batch_calib_parse_measured).  Oracles: a refused spec
 * has a message quoting it; an accepted one gives one or two points, a
 * deploy time and/or a latch speed, each finite and above 0, at an R_ext in
 * its valid range; written back with bare SI numbers they parse to the
 * same points, bit for bit. */
#include "fuzz.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "batch_calib.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 1024)
        return 0;
    char *s = fuzz_text(data, size);
    calib_point pts[2], back[2];
    size_t n = 0, nb = 0;
    diag e = { "" };
    const settings_info *rx = &settings_table[S_CIRCUIT_REXT];
    memset(pts, 0, sizeof pts);
    if (batch_calib_parse_measured(s, 0, 50.0, pts, &n, &e) != DS_OK) {
        if (strncmp(e.msg, "--measured", 10) != 0)
            fuzz_fail("\"%s\" refused without naming --measured: %s", s, e.msg);
        goto done;
    }
    if (n < 1 || n > 2 || (n == 2 && pts[0].q == pts[1].q))
        fuzz_fail("\"%s\": %zu points", s, n);
    char spec[256];
    int w = snprintf(spec, sizeof spec, "r_ext=%.17g", pts[0].r_ext);
    for (size_t k = 0; k < n; k++) {
        const calib_point *p = &pts[k];
        if ((p->q != CALIB_DEPLOY_TIME && p->q != CALIB_LATCH_SPEED) || !isfinite(p->value) || !(p->value > 0) ||
            !(p->r_ext >= rx->min && p->r_ext <= rx->max) || p->r_ext != pts[0].r_ext)
            fuzz_fail("\"%s\": point %zu: q %d, value %g, R_ext %g", s, k, (int)p->q, p->value, p->r_ext);
        w += snprintf(spec + w, sizeof spec - (size_t)w, ",%s=%.17g",
                      p->q == CALIB_DEPLOY_TIME ? "deploy_time" : "latch_speed", p->value);
    }
    if (batch_calib_parse_measured(spec, 0, 50.0, back, &nb, &e) != DS_OK)
        fuzz_fail("\"%s\" parsed; written back as \"%s\" it is refused: %s", s, spec, e.msg);
    if (nb != n)
        fuzz_fail("\"%s\": %zu points, \"%s\" %zu", s, n, spec, nb);
    for (size_t k = 0; k < n; k++)
        if (back[k].q != pts[k].q || memcmp(&back[k].value, &pts[k].value, sizeof(double)) != 0 ||
            memcmp(&back[k].r_ext, &pts[k].r_ext, sizeof(double)) != 0)
            fuzz_fail("\"%s\": point %zu reads back from \"%s\" as %.17g at %.17g ohm, not %.17g at %.17g", s, k,
                      spec, back[k].value, back[k].r_ext, pts[k].value, pts[k].r_ext);
done:
    free(s);
    return 0;
}
