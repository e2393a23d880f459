/* Unchecked core of auvmpc_estimator_update (estimator.c), which the autopilot calls on every
 * step with a DVL sample. Not installed, not part of the API. */
#ifndef AUVMPC_ESTIMATOR_INTERNAL_H
#define AUVMPC_ESTIMATOR_INTERNAL_H

#include "auvmpc/estimator.h"

#include "../core/core_internal.h"

/* auvmpc_estimator_update past its argument checks. The caller guarantees: @p estimator
 * initialised (auvmpc_estimator_init), @p nu_ground and @p nu_water non-NULL. The sample's
 * values (finite, within AUVMPC_ESTIMATOR_SPEED_MAX, dt > 0) are checked here with the public
 * function's statuses; a refused sample changes nothing. */
auvmpc_status auvmpc_estimator_update_core(auvmpc_estimator *estimator, auvmpc_real dt,
                                           auvmpc_real psi, const auvmpc_real nu_ground[2],
                                           const auvmpc_real nu_water[2]);

#endif /* AUVMPC_ESTIMATOR_INTERNAL_H */
