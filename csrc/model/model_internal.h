/* Private to the model's sources (not installed, not part of the API):
 *   model.c           start-up: parameter validation, init (the derived gains), check
 *   model_kinetics.c  the real-time kernels: the force terms (Eqs. 2-6), the kinetics, its
 *                     vector-Jacobian product and Jacobians, the surge resistance
 *   model_plant.c     the state derivatives with and without current (Eqs. 1, 7), RK4
 *   model_surge.c     propeller speed (Eq. 11), steady straight-ahead speed and its thrust
 * and the pieces shared with the scheduler's straight-ahead simulation (schedule_plan.c): one
 * steady-speed search and one surge-force slope for the library. Unchecked: the caller has
 * checked the model. */
#ifndef AUVMPC_MODEL_INTERNAL_H
#define AUVMPC_MODEL_INTERNAL_H

#include "auvmpc/model.h"
#include "../core/core_internal.h"

/* Below this U_f^2 the sideslip angle of the rudders is taken as zero: U_f^2 atan(v/U_f) and
 * its derivatives vanish continuously there, and atan(v/U_f) itself is undefined at rest. */
#define AUVMPC_MODEL_REST_SPEED_SQ (AUVMPC_EPS * AUVMPC_R(16.0))

/* 1 if a state and an input vector are finite. */
static inline int auvmpc_model_arguments_ok(const auvmpc_real x[], const auvmpc_real inputs[])
{
    return auvmpc_all_finite(x, AUVMPC_NX) && auvmpc_all_finite(inputs, AUVMPC_NU);
}

/* Copies a computed vector to the caller only if it is finite, so overflow never escapes. */
static inline auvmpc_status auvmpc_model_publish(const auvmpc_real *value, int count,
                                                 auvmpc_real *out)
{
    int i;
    if (!auvmpc_all_finite(value, count)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (i = 0; i < count; ++i) {
        out[i] = value[i];
    }
    return AUVMPC_STATUS_OK;
}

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

/* d nu_dot / d nu (3 x 3, row-major) at a point that auvmpc_model_kinetics filled: the
 * kinetics block of auvmpc_model_controller_jacobians without its checks and the kinematic
 * rows (the navigation filter's prediction). */
void auvmpc_model_kinetics_jacobian(const auvmpc_model *model,
                                    const auvmpc_model_kinetics_point *point,
                                    auvmpc_real jacobian[9]);

#endif /* AUVMPC_MODEL_INTERNAL_H */
