/* SPDX-License-Identifier: MIT */
/* fuzz_design: the design loader on any file text (its includes and the
 * presets it names are looked up as for a file in the current folder).
 * Oracles: a failure always has a message; a design that loads writes out
 * (design_write, as --export does) a file that loads back to identical
 * values; validation and the warnings never crash.  Under LeakSanitizer,
 * no leak but libconfig 1.5's at a syntax error at a string, which the
 * loader's built-in suppression names (src/design_read.c). */
#include "fuzz.h"
#include "design_read.h"

#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size > 65536)
        return 0;
    char *s = fuzz_text(data, size);
    design *d = malloc(sizeof *d);
    diag e = { "" };
    diag_warnings w = { 0 };
    if (!d)
        abort();
    design_init(d);
    if (design_load_string(d, s, "fuzz.cfg", &e) != DS_OK) {
        if (!e.msg[0])
            fuzz_fail("the load failed without a message");
        goto done;
    }
    (void)design_validate(d, &e);
    design_physics_warnings(d, &w);
    design_notes(d, &w);
    fuzz_check_roundtrip(d);
done:
    free(d);
    free(s);
    return 0;
}
