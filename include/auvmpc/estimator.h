/**
 * @file estimator.h
 * @brief Ocean-current estimator from DVL velocities (the scheduler's along-track current).
 *
 * A DVL with bottom and water track gives the body velocity over ground and through the
 * water; their difference, rotated to NED, is the current. The estimate is that difference
 * low-pass filtered with a first-order filter of time constant tau (30 s by default).
 *
 * Lifecycle: auvmpc_estimator_settings_default() -> auvmpc_estimator_settings_validate() ->
 * auvmpc_estimator_init() -> auvmpc_estimator_update() once per sample.
 */
#ifndef AUVMPC_ESTIMATOR_H
#define AUVMPC_ESTIMATOR_H

#include "auvmpc/config.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default time constant of the current estimator, s. */
#define AUVMPC_ESTIMATOR_TIME_CONSTANT_DEFAULT AUVMPC_R(30.0)
/** Largest velocity component of a sample the estimator accepts, m/s (a DVL outlier beyond). */
#define AUVMPC_ESTIMATOR_SPEED_MAX AUVMPC_R(100.0)

/** Estimator settings. Fill with auvmpc_estimator_settings_default() and adjust. */
typedef struct auvmpc_estimator_settings {
    auvmpc_real time_constant; /**< low-pass time constant, s (finite, > 0) */
} auvmpc_estimator_settings;

/** First-order low-pass estimate of the ocean current from DVL velocities. */
typedef struct auvmpc_estimator {
    auvmpc_real north;         /**< estimated current, NED north component, m/s */
    auvmpc_real east;          /**< estimated current, NED east component, m/s */
    auvmpc_real time_constant; /**< filter time constant, s (> 0) */
    unsigned int samples;      /**< accepted samples (saturates) */
    unsigned int magic;        /**< set by auvmpc_estimator_init */
} auvmpc_estimator;

/** Default settings: time constant AUVMPC_ESTIMATOR_TIME_CONSTANT_DEFAULT.
 * @param[out] settings filled on success */
auvmpc_status auvmpc_estimator_settings_default(auvmpc_estimator_settings *settings);

/** Checks settings: a finite, positive time constant.
 * @param[in]  settings settings to check
 * @param[out] detail   the refused field and rule, or NULL
 * @return OK, INVALID_ARGUMENT (NULL), NON_FINITE or OUT_OF_DOMAIN */
auvmpc_status auvmpc_estimator_settings_validate(const auvmpc_estimator_settings *settings,
                                                 auvmpc_status_detail *detail);

/** Starts a current estimator with a zero estimate.
 * @param[out] estimator filled on success, untouched on error
 * @param[in]  settings  validated like auvmpc_estimator_settings_validate() */
auvmpc_status auvmpc_estimator_init(auvmpc_estimator *estimator,
                                    const auvmpc_estimator_settings *settings);

/** Checks that @p estimator was made by auvmpc_estimator_init.
 * @return OK, INVALID_ARGUMENT (NULL) or NOT_INITIALIZED */
auvmpc_status auvmpc_estimator_check(const auvmpc_estimator *estimator);

/** Feeds one DVL sample: current in NED = R(psi) (nu_ground - nu_water), low-pass filtered
 *  with gain 1 - exp(-dt / tau) (exact for a sample held over dt); the first sample is taken
 *  as it is. A rejected sample (non-finite, or a speed above AUVMPC_ESTIMATOR_SPEED_MAX)
 *  leaves the estimator untouched.
 * @param[in,out] estimator initialised estimator
 * @param[in]     dt        time since the previous sample, s (> 0)
 * @param[in]     psi       heading, rad
 * @param[in]     nu_ground body velocity over ground [u, v], m/s
 * @param[in]     nu_water  body velocity through the water [u_r, v_r], m/s */
auvmpc_status auvmpc_estimator_update(auvmpc_estimator *estimator, auvmpc_real dt,
                                      auvmpc_real psi, const auvmpc_real nu_ground[2],
                                      const auvmpc_real nu_water[2]);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_ESTIMATOR_H */
