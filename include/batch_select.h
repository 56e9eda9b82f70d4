/* SPDX-License-Identifier: MIT */
/* batch_select: the batch face of the hardware trade (--select, the study
 * in include/select.h, its table in include/selreport.h): the table on OUT,
 * its notes and warnings on ERR through report_end, --pick N --export FILE. */
#ifndef DEPLOYSIM_BATCH_SELECT_H
#define DEPLOYSIM_BATCH_SELECT_H

#include <stdio.h>
#include "cli.h"

/* --select: the process exit status (2: bad input, naming it). */
int batch_select_main(const cli_options *o, FILE *out, FILE *err);

#endif
