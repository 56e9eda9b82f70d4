/* SPDX-License-Identifier: MIT */
/* latch_golden_gen: prints tests/data/latch_golden.h, the results of the
 * program before the settle rule after contact took in gravity and the
 * harness (commit a1244c3) for the designs of latch_golden_cases.h, which
 * test_latch's "without gravity or a harness identical bit for bit"
 * compares with.  The exact solver's rows (cases 3, 4, 8, 9, 13, 14) are
 * that commit's model with today's src/lti.c (the closed form and its root
 * search, which the settle rule does not touch, move the exact results by
 * rounding), the others that commit's alone.  Not built by make: it is
 * compiled against that commit's library, e.g.
 *   git archive a1244c3 | tar -x -C /tmp/base && cp src/lti.c /tmp/base/src/ \
 *       && make -C /tmp/base build/libdeploysim.a
 *   cc -std=c11 -O2 -iquote /tmp/base/include -Itests -D_POSIX_C_SOURCE=200809L -o gen \
 *       tests/data/latch_golden_gen.c /tmp/base/build/libdeploysim.a -lconfig -lm -pthread
 *   ./gen > tests/data/latch_golden.h */
#include <stdio.h>
#include "paper.h"
#include "data/latch_golden_cases.h"

int main(void)
{
    printf("/* SPDX-License-Identifier: MIT */\n"
           "/* Printed by tests/data/latch_golden_gen.c against commit a1244c3 (see tests/test_latch.c). */\n");
    for (int i = 0; i < LG_NCASES; i++) {
        model_params p = latch_golden_case(i);
        model_result r;
        diag e = { "" };
        if (model_run(&p, &r, 0.0, NULL, NULL, &e) != DS_OK) {
            fprintf(stderr, "case %d: %s\n", i, e.msg);
            return 1;
        }
        double v[LG_NV];
        latch_golden_values(&r, v);
        printf("    {");
        for (int k = 0; k < LG_NV; k++)
            printf(" %a%s", v[k], k + 1 < LG_NV ? "," : "");
        printf(" },\n");
    }
    return 0;
}
