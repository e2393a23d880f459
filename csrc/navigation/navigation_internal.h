/* Private to the navigation filter's sources and to the autopilot, which calls the unchecked
 * cores on every step (not installed, not part of the API):
 *   navigation.c          start-up: settings, validation, init, check, start; the public entry
 *                         points (their checks, then the cores)
 *   navigation_update.c   real time: prediction, scalar corrections, estimate */
#ifndef AUVMPC_NAVIGATION_INTERNAL_H
#define AUVMPC_NAVIGATION_INTERNAL_H

#include "auvmpc/navigation.h"

#include "../core/core_internal.h"

/* 1 if a navigation state is finite and within the AUVMPC_NAVIGATION_*_MAX limits
 * (navigation.c). */
int auvmpc_navigation_state_ok(const auvmpc_real x[AUVMPC_NX]);

/* 1 if a velocity pair is finite and within AUVMPC_NAVIGATION_SPEED_MAX (navigation.c). */
int auvmpc_navigation_velocity_ok(const auvmpc_real v[2]);

/* The readings' flags (0 or 1: INVALID_ARGUMENT), the finiteness of the heading, the yaw rate
 * and each valid reading (NON_FINITE), and their limits (OUT_OF_DOMAIN), as
 * auvmpc_navigation_correct_sensors checks them. */
auvmpc_status auvmpc_navigation_sensors_status(const auvmpc_navigation_sensors *sensors);

/* auvmpc_navigation_start past its checks: @p filter initialised, @p x0 passes
 * auvmpc_navigation_state_ok, @p water_velocity NULL or passes auvmpc_navigation_velocity_ok. */
void auvmpc_navigation_start_core(auvmpc_navigation *filter, const auvmpc_real x0[AUVMPC_NX],
                                  const auvmpc_real water_velocity[2]);

/* auvmpc_navigation_predict past its checks: @p filter initialised and started, @p model
 * initialised, @p inputs finite, 0 < dt <= AUVMPC_NAVIGATION_DT_MAX. NON_FINITE if the model
 * gives a non-finite derivative (nothing changed then). */
auvmpc_status auvmpc_navigation_predict_core(auvmpc_navigation *filter,
                                             const auvmpc_model *model,
                                             const auvmpc_real inputs[AUVMPC_NU],
                                             auvmpc_real dt);

/* auvmpc_navigation_correct_state past its checks: @p filter initialised and started, @p x
 * passes auvmpc_navigation_state_ok, @p water_velocity NULL or passes
 * auvmpc_navigation_velocity_ok. */
void auvmpc_navigation_correct_state_core(auvmpc_navigation *filter,
                                          const auvmpc_real x[AUVMPC_NX],
                                          const auvmpc_real water_velocity[2]);

/* auvmpc_navigation_correct_sensors past its checks (every valid reading finite and in range,
 * flags 0 or 1). */
void auvmpc_navigation_correct_sensors_core(auvmpc_navigation *filter,
                                            const auvmpc_navigation_sensors *sensors);

/* auvmpc_navigation_estimate past its checks (filter started). @p current may be NULL. */
void auvmpc_navigation_estimate_core(const auvmpc_navigation *filter,
                                     auvmpc_real state[AUVMPC_NX], auvmpc_real current[2]);

#endif /* AUVMPC_NAVIGATION_INTERNAL_H */
