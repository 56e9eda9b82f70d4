/* SPDX-License-Identifier: MIT */
/* fuzz_trajectory: a measured trajectory for --calibrate
 * --measured-trajectory (calib_read_trajectory), bytes as they are.
 * Oracles: a refused file has a message naming it; a file with a NUL byte
 * is refused; an accepted one gives samples with finite times from 0,
 * finite angles and an R_ext in its valid range, each naming its file and
 * line; written back as CSV (r_ext_ohm,t_s,theta_deg at round-trip
 * precision) they read back to the same samples. */
#include "fuzz.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "calib_read.h"
#include "calibrate.h"
#include "units.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536)
        return 0;
    const char *path = fuzz_file(0, data, size);
    calib_point *pts = NULL, *back = NULL;
    size_t n = 0, nb = 0;
    diag e = { "" };
    const double r_default = 50.0;
    const settings_info *rx = &settings_table[S_CIRCUIT_REXT];
    if (calib_read_trajectory(path, r_default, &pts, &n, &e) != DS_OK) {
        if (!strstr(e.msg, path))
            fuzz_fail("refused without naming the file: %s", e.msg);
        goto done;
    }
    if (memchr(data, '\0', size))
        fuzz_fail("a file with a NUL byte is accepted (%zu samples)", n);
    if (n == 0)
        fuzz_fail("%zu samples accepted", n);
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f)
        abort();
    fputs("r_ext_ohm,t_s,theta_deg\n", f);
    for (size_t k = 0; k < n; k++) {
        const calib_point *p = &pts[k];
        if (p->q != CALIB_ANGLE || !(p->t >= 0) || !isfinite(p->t) || !isfinite(p->value) ||
            !(p->r_ext >= rx->min && p->r_ext <= rx->max) || !strstr(p->where, ":"))
            fuzz_fail("sample %zu: q %d, t %g, theta %g, R_ext %g, at \"%s\"", k, (int)p->q, p->t, p->value,
                      p->r_ext, p->where);
        fprintf(f, "%.17g,%.17g,%.17g\n", p->r_ext, p->t, p->value / UNITS_DEG);
    }
    fclose(f);
    const char *again = fuzz_file(1, (const uint8_t *)text, len);
    if (calib_read_trajectory(again, r_default, &back, &nb, &e) != DS_OK)
        fuzz_fail("the samples written back are refused: %s\n%s", e.msg, text);
    if (nb != n)
        fuzz_fail("%zu samples read back as %zu", n, nb);
    for (size_t k = 0; k < n; k++)
        if (back[k].t != pts[k].t || back[k].r_ext != pts[k].r_ext ||
            fabs(back[k].value - pts[k].value) > 4e-16 * fabs(pts[k].value))
            fuzz_fail("sample %zu: (%.17g, %.17g, %.17g) reads back as (%.17g, %.17g, %.17g)", k, pts[k].r_ext,
                      pts[k].t, pts[k].value, back[k].r_ext, back[k].t, back[k].value);
    free(text);
done:
    free(pts);
    free(back);
    return 0;
}
