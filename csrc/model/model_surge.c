/* Propulsion and the straight-ahead surge: the propeller speed of a thrust (Eq. 11), the
 * steady water-relative surge speed of a thrust and its inverse (one bracket and one bisection,
 * shared with the scheduler through model_internal.h). */
#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>

#include "model_internal.h"

/* Iterations of the steady-speed search: enough to halve a bracket of 1e6 m/s below the
 * double epsilon; float converges earlier and stops on its tolerance. */
#define SURGE_BISECTION_ITERATIONS 96
/* Doublings of 1 m/s that search the top of its bracket (up to 1.8e19 m/s). */
#define SURGE_DOUBLINGS 64

/* ---- propulsion ----------------------------------------------------------------------------- */

/* The checks of a function of one real argument with one real result, in the order every
 * checked call makes them: the model, the output pointer, the argument's finiteness. */
static auvmpc_status scalar_arguments(const auvmpc_model *model, const auvmpc_real *out,
                                      auvmpc_real value)
{
    const auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (out == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return AUVMPC_ISFINITE(value) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_NON_FINITE;
}

auvmpc_status auvmpc_model_propeller_speed(const auvmpc_model *model, auvmpc_real thrust,
                                           auvmpc_real *rev_per_s)
{
    auvmpc_real n;
    const auvmpc_status status = scalar_arguments(model, rev_per_s, thrust);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    n = AUVMPC_SQRT(AUVMPC_FABS(thrust) / model->prop_gain);
    if (!AUVMPC_ISFINITE(n)) {
        return AUVMPC_STATUS_NON_FINITE; /* a huge thrust over a tiny gain */
    }
    *rev_per_s = thrust < AUVMPC_R(0.0) ? -n : n;
    return AUVMPC_STATUS_OK;
}

auvmpc_real auvmpc_model_surge_speed_bracket(const auvmpc_model *model, auvmpc_real force,
                                             int doublings)
{
    auvmpc_real top = AUVMPC_R(1.0);
    int i;
    for (i = 0; i < doublings && auvmpc_model_surge_resistance(model, top) < force; ++i) {
        top *= AUVMPC_R(2.0);
    }
    return auvmpc_model_surge_resistance(model, top) < force ? AUVMPC_R(0.0) : top;
}

auvmpc_real auvmpc_model_surge_speed_bisect(const auvmpc_model *model, auvmpc_real force,
                                            auvmpc_real top, int iterations,
                                            int stop_at_tolerance)
{
    auvmpc_real lo = AUVMPC_R(0.0), hi = top;
    int i;
    for (i = 0; i < iterations; ++i) {
        const auvmpc_real mid = AUVMPC_R(0.5) * (lo + hi);
        if (auvmpc_model_surge_resistance(model, mid) < force) {
            lo = mid;
        } else {
            hi = mid;
        }
        if (stop_at_tolerance && hi - lo <= AUVMPC_TOL * hi) {
            break;
        }
    }
    return AUVMPC_R(0.5) * (lo + hi);
}

auvmpc_status auvmpc_model_thrust_for_surge_speed(const auvmpc_model *model,
                                                  auvmpc_real surge_speed, auvmpc_real *thrust)
{
    auvmpc_real f;
    const auvmpc_status status = scalar_arguments(model, thrust, surge_speed);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    f = auvmpc_model_surge_resistance(model, surge_speed);
    if (!AUVMPC_ISFINITE(f)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    *thrust = f;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_steady_surge_speed(const auvmpc_model *model, auvmpc_real thrust,
                                              auvmpc_real *surge_speed)
{
    auvmpc_real hi, mid;
    const auvmpc_status status = scalar_arguments(model, surge_speed, thrust);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (!(AUVMPC_FABS(thrust) > AUVMPC_R(0.0))) {
        *surge_speed = AUVMPC_R(0.0);
        return AUVMPC_STATUS_OK;
    }
    /* The resistance is odd in u and monotone (X_u <= 0 and D_quad >= 0 are validated).
     * Bracket by doubling, then bisect: both loops have fixed bounds. */
    hi = auvmpc_model_surge_speed_bracket(model, AUVMPC_FABS(thrust), SURGE_DOUBLINGS);
    if (!(hi > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_NO_SOLUTION;
    }
    mid = auvmpc_model_surge_speed_bisect(model, AUVMPC_FABS(thrust), hi,
                                          SURGE_BISECTION_ITERATIONS, 1);
    *surge_speed = thrust < AUVMPC_R(0.0) ? -mid : mid;
    return AUVMPC_STATUS_OK;
}
