#include "auvmpc/estimator.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "estimator_internal.h"
#include "../core/core_internal.h"

/* Marks an initialised estimator; a zeroed or garbage struct is refused. */
#define ESTIMATOR_MAGIC 0x43555245u

auvmpc_status auvmpc_estimator_settings_default(auvmpc_estimator_settings *settings)
{
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(settings, 0, sizeof *settings);
    settings->time_constant = AUVMPC_ESTIMATOR_TIME_CONSTANT_DEFAULT;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_estimator_settings_validate(const auvmpc_estimator_settings *settings,
                                                 auvmpc_status_detail *detail)
{
    auvmpc_status status;
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    /* NON_FINITE (rule FINITE) or OUT_OF_DOMAIN (rule POSITIVE), index -1, bounds 0 */
    status = auvmpc_check_real(detail, AUVMPC_FIELD_ESTIMATOR_TIME_CONSTANT, -1,
                               settings->time_constant, AUVMPC_RULE_POSITIVE, AUVMPC_R(0.0),
                               AUVMPC_R(0.0));
    return status != AUVMPC_STATUS_OK ? status : auvmpc_accept(detail);
}

auvmpc_status auvmpc_estimator_init(auvmpc_estimator *estimator,
                                    const auvmpc_estimator_settings *settings)
{
    auvmpc_status status;
    if (estimator == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_estimator_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    memset(estimator, 0, sizeof *estimator); /* defined padding (see auvmpc_model_init) */
    estimator->north = AUVMPC_R(0.0);
    estimator->east = AUVMPC_R(0.0);
    estimator->time_constant = settings->time_constant;
    estimator->samples = 0u;
    estimator->magic = ESTIMATOR_MAGIC;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_estimator_check(const auvmpc_estimator *estimator)
{
    if (estimator == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return estimator->magic == ESTIMATOR_MAGIC ? AUVMPC_STATUS_OK
                                               : AUVMPC_STATUS_NOT_INITIALIZED;
}

static auvmpc_status check_sample(auvmpc_real dt, auvmpc_real psi, const auvmpc_real g[2],
                                  const auvmpc_real w[2])
{
    int i;
    if (!AUVMPC_ISFINITE(dt) || !AUVMPC_ISFINITE(psi)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (i = 0; i < 2; ++i) {
        if (!AUVMPC_ISFINITE(g[i]) || !AUVMPC_ISFINITE(w[i])) {
            return AUVMPC_STATUS_NON_FINITE;
        }
        /* A DVL outlier, not a velocity: reject it rather than let it into the estimate. */
        if (AUVMPC_FABS(g[i]) > AUVMPC_ESTIMATOR_SPEED_MAX ||
            AUVMPC_FABS(w[i]) > AUVMPC_ESTIMATOR_SPEED_MAX) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    return dt > AUVMPC_R(0.0) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_OUT_OF_DOMAIN;
}

/* Low-pass gain 1 - exp(-dt / tau); beyond 50 time constants exp underflows to nothing. */
static auvmpc_real filter_gain(auvmpc_real dt, auvmpc_real tau)
{
    if (dt > AUVMPC_R(50.0) * tau) {
        return AUVMPC_R(1.0);
    }
    return AUVMPC_R(1.0) - AUVMPC_EXP(-dt / tau);
}

auvmpc_status auvmpc_estimator_update(auvmpc_estimator *estimator, auvmpc_real dt,
                                      auvmpc_real psi, const auvmpc_real nu_ground[2],
                                      const auvmpc_real nu_water[2])
{
    auvmpc_status status;
    if (nu_ground == NULL || nu_water == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_estimator_check(estimator);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_estimator_update_core(estimator, dt, psi, nu_ground, nu_water);
}

/* Preconditions: estimator_internal.h. The sample is checked here, the public function's last
 * check. */
auvmpc_status auvmpc_estimator_update_core(auvmpc_estimator *estimator, auvmpc_real dt,
                                           auvmpc_real psi, const auvmpc_real nu_ground[2],
                                           const auvmpc_real nu_water[2])
{
    auvmpc_real du, dv, c, s, north, east, gain;
    const auvmpc_status status = check_sample(dt, psi, nu_ground, nu_water);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    du = nu_ground[0] - nu_water[0];
    dv = nu_ground[1] - nu_water[1];
    c = AUVMPC_COS(psi);
    s = AUVMPC_SIN(psi);
    north = c * du - s * dv;
    east = s * du + c * dv;
    /* The first sample is the best estimate there is; filtering it from zero would only add
     * a start-up lag of a few time constants. */
    gain = estimator->samples == 0u ? AUVMPC_R(1.0)
                                    : filter_gain(dt, estimator->time_constant);
    estimator->north += gain * (north - estimator->north);
    estimator->east += gain * (east - estimator->east);
    estimator->samples = auvmpc_saturating_increment(estimator->samples);
    return AUVMPC_STATUS_OK;
}
