/* SPDX-License-Identifier: MIT */
/* selreport: the hardware trade's table (--select, include/select.h) as
 * text, JSON (one object per combination) or CSV, each row with the plain
 * command that checks it.  An output room: it writes to the stream it is
 * given, nothing else.
 */
#ifndef DEPLOYSIM_SELREPORT_H
#define DEPLOYSIM_SELREPORT_H

#include <stdio.h>
#include "diag.h"
#include "report.h"
#include "select.h"

/* The command that reruns ROW's window (WORST: its worst case at the row's
 * R_ext) as a user types it: "deploysim --batch WORDS... --set motor=...
 * --set gearbox=... --design-window", WORDS (N) the user's own (the design
 * file, --set, --model, --solver); words are quoted for a POSIX shell where
 * they need it. */
void selreport_command(const sel_row *row, const char *const *words, size_t n, int worst, char *buf, size_t len);

/* The text table's heading LINE (0: the names, 1: the units) and ROW's
 * line (its RANK from 1), without a newline: the screen's H view shows the
 * same. */
void selreport_text_head(int line, char *buf, size_t len);
void selreport_text_row(const sel_row *row, size_t rank, char *buf, size_t len);

/* The table T in format F; WORDS as for selreport_command.  A design with
 * cases (CASES, N: their names) gets a window command per case too
 * ("--case NAME --design-window"; JSON "case_commands"): the row's window
 * is the cases' windows intersected. */
void selreport_table(FILE *out, report_format f, const sel_table *t, const char *const *words, size_t nwords,
                     const char *const *cases, size_t ncases);

/* The design report's "Hardware trade" section body (Markdown, for
 * mdreport_input.trade): what was judged (O: the globs and the rank), the
 * ranked table with each row's verdict, c0, window, recommended R_ext,
 * lock-up gear torque against the gearhead's ratings, margin and mass; what
 * fails and why; NOTES (the trade's notes and warnings, NULL: none); and
 * the command that checks each row (WORDS, CASES as for selreport_table). */
void selreport_markdown(FILE *out, const sel_table *t, const sel_opts *o, const char *const *words,
                        size_t nwords, const char *const *cases, size_t ncases, const diag_warnings *notes);

#endif
