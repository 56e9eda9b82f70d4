/* SPDX-License-Identifier: MIT */
/* mdreport: the Markdown design report a mechanism engineer attaches to a
 * design review -- the design table with each value's source (file, preset
 * and its datasheet, derived, typed, default), the family's results, the
 * requirements with their margins, the motorisation margins (margin.h),
 * the named cases, worst case, a Monte Carlo summary and the
 * sensitivities (tolerance.h, montecarlo.h, sensitivity.h) when the design
 * has them, the hardware trade (--select, its section written by
 * selreport_markdown) when asked, every warning and note, links to the plots -- and the report's figures as
 * SVG (svg.h): theta(t) and omega(t) of the family as the paper's Fig. 5
 * and 6, and the motorisation margins over the travel. */
#ifndef DEPLOYSIM_MDREPORT_H
#define DEPLOYSIM_MDREPORT_H

#include <stdio.h>
#include "design.h"
#include "diag.h"
#include "run.h"
#include "sensitivity.h"

/* theta(t) and omega(t) of the family CASES (run, with traces), the latch
 * angle and the requirement limits as reference lines, a legend with the
 * R_ext values. */
ds_status mdreport_family_svg(FILE *out, const design *d, const run_case *cases, size_t n,
                              diag *e);

/* Both motorisation margins over the travel from the start to the latch
 * angle, the line at 0 and a requirements.motorisation_margin_min. */
ds_status mdreport_margin_svg(FILE *out, const design *d, diag *e);

/* The report's long parts (the worst case, the Monte Carlo) call this
 * now and then: PHASE ("worst case"), DONE of about TOTAL runs; != 0 stops
 * the report (DS_ERR_INTERRUPTED, nothing committed). */
typedef int (*mdreport_progress_fn)(const char *phase, size_t done, size_t total, void *user);

typedef struct mdreport_input {
    const design *d;
    const run_case *cases;      /* the family, run                        */
    size_t ncases;
    const diag_warnings *extra;   /* more warnings (calibration), or NULL   */
    const char *family_svg;       /* link to the family plot, or NULL       */
    const char *margin_svg;       /* link to the margin plot, or NULL       */
    const char *calibration;      /* the calibration's summary (text), when
                                     the design was fitted to test data    */
    mdreport_progress_fn progress; /* NULL, or see above                    */
    void *progress_user;
    const sens_result *sens;      /* the design's sensitivities to its
                                     tolerances (sens_run), or NULL        */
    const char *tornado_svg;      /* link to their tornado chart, or NULL  */
    const char *trade;            /* the "Hardware trade" section's body
                                     (Markdown, selreport_markdown), or NULL */
} mdreport_input;

/* The report's Monte Carlo summary, when the design has tolerances: a
 * fixed, modest sample count and seed (the report says them). */
#define MDREPORT_MC_SAMPLES 2000u
#define MDREPORT_MC_SEED 1u

/* Text S (a name, a path, a message) as Markdown shows it literally in a
 * table cell or a list item: control characters escaped, no inline HTML,
 * Markdown's inline characters after a backslash. */
void mdreport_cell(FILE *out, const char *s);

/* Write the report.  DS_ERR_IO on a write error. */
ds_status mdreport_write(FILE *out, const mdreport_input *in, diag *e);

#endif
