/* Pieces of the model shared with the scheduler's straight-ahead simulation (schedule_plan.c):
 * one steady-speed search and one surge-force slope for the library. Not installed, not part of
 * the API; unchecked (the caller has checked the model). */
#ifndef AUVMPC_MODEL_INTERNAL_H
#define AUVMPC_MODEL_INTERNAL_H

#include "auvmpc/model.h"

/* Smallest speed 2^k m/s (k <= doublings) whose surge resistance reaches @p force (>= 0), or 0
 * if none does: the top of the steady-speed bracket. */
auvmpc_real auvmpc_model_surge_speed_bracket(const auvmpc_model *model, auvmpc_real force,
                                             int doublings);

/* The surge speed in [0, top] whose resistance is @p force (>= 0): @p iterations halvings of
 * the bracket, stopping early once it is within AUVMPC_TOL (relative) if
 * @p stop_at_tolerance; the midpoint of the last bracket. */
auvmpc_real auvmpc_model_surge_speed_bisect(const auvmpc_model *model, auvmpc_real force,
                                            auvmpc_real top, int iterations,
                                            int stop_at_tolerance);

/* d/du of the surge force X_u u - D_quad tanh(10 u) u^2 (minus the resistance's slope), given
 * @p th = tanh(10 u). */
auvmpc_real auvmpc_model_surge_force_slope(const auvmpc_model *model, auvmpc_real u,
                                           auvmpc_real th);

#endif /* AUVMPC_MODEL_INTERNAL_H */
