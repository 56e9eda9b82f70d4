/* SPDX-License-Identifier: MIT */
/* model_ode: the step-by-step path's step hook (dp45, rodas4): samples
 * from the dense output, the speed and current peaks and the latch's
 * contact and gear torque peaks on each step's interpolant.  Internal to
 * the model's rooms; reentrant. */
#ifndef DEPLOYSIM_MODEL_ODE_H
#define DEPLOYSIM_MODEL_ODE_H

#include "model_event.h"
#include "ode.h"

int model_ode_on_step(const ode_dense *d, void *user);

#endif
