/* SPDX-License-Identifier: MIT */
/* preset_family: a gearhead preset's family read from its file (the
 * ratios it is sold in and each group's own values); design_read.h
 * includes it for its users.  Knows no design: a member is applied with
 * design_set_assignment (design_read.h).  Reentrant: no state. */
#ifndef DEPLOYSIM_PRESET_FAMILY_H
#define DEPLOYSIM_PRESET_FAMILY_H

#include <stddef.h>
#include "diag.h"

/* A gearhead preset's family: the ratios it is sold in, grouped as its
 * sheet groups them, each group with the values that differ from the
 * preset's own (efficiency, ratings, backlash, mass ... per stage count):
 *
 *   gearbox = { name = "..."; ratio = 246; ...;      # one member, as a design names it
 *     family = ( { stages = 4; ratios = [246.0, 295.0]; efficiency = "60 %";
 *                  rated_torque = "6 N m"; peak_torque = "7.5 N m"; }, ... ); };
 *
 * A design loading the preset takes its own keys and skips the family; a
 * member is the preset with "gearbox.ratio=R" and the group's sets applied
 * (design_set_assignment), which is what --select runs and prints. */
#define PRESET_FAMILY_MAX 16     /* groups                                  */
#define PRESET_FAMILY_RATIOS_MAX 32     /* ratios of one group                     */
#define PRESET_FAMILY_MEMBER_SETS 10    /* keys a group sets                       */

typedef struct preset_family_group {
    int stages;                          /* 0: the sheet does not say       */
    size_t nratios;
    double ratio[PRESET_FAMILY_RATIOS_MAX];
    size_t nsets;
    char set[PRESET_FAMILY_MEMBER_SETS][96];    /* "gearbox.efficiency=60 %"       */
} preset_family_group;

/* Read the family of the gearhead preset file PATH into OUT (at most MAX
 * groups): *N is 0 when it has none.  Errors name the file, line and key. */
ds_status preset_family_read(const char *path, preset_family_group *out, size_t max, size_t *n, diag *e);

#endif
