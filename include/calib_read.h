/* SPDX-License-Identifier: MIT */
/* calib_read: the reader of a measured trajectory (--measured-trajectory)
 * into the points calib_fit takes; a file room beside the study, which
 * itself reads and writes no stream. */
#ifndef DEPLOYSIM_CALIB_READ_H
#define DEPLOYSIM_CALIB_READ_H

#include <stddef.h>
#include "calibrate.h"
#include "diag.h"

/* Append the samples of a measured trajectory PATH to *PTS (realloc'd, *N
 * points): CSV with a header naming t_s and theta_deg and optionally
 * r_ext_ohm (other columns are ignored, so deploysim's own --trajectory
 * output reads back); '#' lines are comments.  Without r_ext_ohm the
 * samples belong to R_EXT_DEFAULT.  Errors name the file and line; so does
 * the sample that brings a 65th distinct R_ext (with the points already in
 * *PTS: a fit runs each R_ext at every evaluation). */
ds_status calib_read_trajectory(const char *path, double r_ext_default, calib_point **pts,
                                size_t *n, diag *e);

#endif
