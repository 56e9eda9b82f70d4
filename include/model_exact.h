/* SPDX-License-Identifier: MIT */
/* model_exact: the run by the closed form between events (simulation.solver
 * = "exact"; lti.h): each mode's A, b, event functions and integrands read
 * off the right-hand side, each piece to its first event, the peaks as the
 * closed form's stationary points, the ledger's integrals in closed form.
 * Internal to the model's rooms; reentrant (its cache of modes is per
 * thread). */
#ifndef DEPLOYSIM_MODEL_EXACT_H
#define DEPLOYSIM_MODEL_EXACT_H

#include <stddef.h>
#include "model_event.h"
#include "ode.h"

/* The run from (0, Y) to T_END by the closed form.  *UNSUPPORTED: a mode
 * that lti does not take (close roots, no progress): the caller runs again
 * with Rodas4. */
ode_status model_exact_solve(model_event_run *rc, double *y, double t_end, const ode_event *events, size_t nev,
                              ode_stats *st, int *unsupported);

#endif
