/* Private to the scheduler's sources (schedule_settings.c, schedule_plan.c, schedule_request.c,
 * schedule_step.c, schedule_feedback.c):
 * not installed, not part of the API. */
#ifndef AUVMPC_SCHEDULE_INTERNAL_H
#define AUVMPC_SCHEDULE_INTERNAL_H

#include "auvmpc/schedule.h"

#include "../core/core_internal.h"

/* Marks an initialised scheduler and a started plan; a zeroed or garbage struct is refused. */
#define SCHEDULER_MAGIC 0x53434844u
#define JOB_MAGIC 0x4a4f4253u

/* Slack of the period clock, as a fraction of the period: absorbs the rounding of a time that
 * a caller accumulates step by step, so that a plan due at 20 s is not taken at 20.1 s. */
#define PERIOD_SLACK AUVMPC_R(1.0e-4)

/* Simulations a whole plan needs at most: full thrust, floor thrust, the bisection, the final
 * check. */
#define PLAN_SIMULATIONS_MAX (AUVMPC_SCHEDULE_BISECTIONS_MAX + 3)

/* ---- unchecked cores -----------------------------------------------------------------------
 * The public functions of the scheduler are their argument checks followed by these cores; the
 * autopilot calls auvmpc_schedule_step_core directly (its checks at init and on every step
 * guarantee the preconditions). Each core still checks what depends on the values it is given
 * (the request's domain, the plan's finiteness), with the public function's status. */

/* auvmpc_schedule_job_start past check_compute_args' argument checks. The caller guarantees:
 * @p job, @p request non-NULL, @p model initialised (auvmpc_model_check), @p settings valid
 * (auvmpc_schedule_settings_validate). The request itself is checked here (check_request). */
auvmpc_status auvmpc_schedule_job_start_core(auvmpc_schedule_job *job, const auvmpc_model *model,
                                             const auvmpc_schedule_settings *settings,
                                             const auvmpc_schedule_request *request);

/* auvmpc_schedule_job_start_core with the plan's thrust factor @p factor (in the range of
 * AUVMPC_SCHEDULE_THRUST_FACTOR_MIN.._MAX): the water takes factor times the commanded thrust.
 * The scheduler's own plans use its feedback factor; the public functions plan with 1. */
auvmpc_status auvmpc_schedule_job_start_factor(auvmpc_schedule_job *job,
                                               const auvmpc_model *model,
                                               const auvmpc_schedule_settings *settings,
                                               const auvmpc_schedule_request *request,
                                               auvmpc_real factor);

/* auvmpc_schedule_observe past its argument checks. The caller guarantees: @p scheduler
 * initialised, @p model initialised, @p settings valid, every value finite and |surge_speed|
 * at most AUVMPC_SCHEDULE_SPEED_MAX, |thrust| within the model's bounds. */
void auvmpc_schedule_observe_core(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                  const auvmpc_schedule_settings *settings, auvmpc_real t,
                                  auvmpc_real surge_speed, auvmpc_real yaw_rate,
                                  auvmpc_real thrust);

/* auvmpc_schedule_job_step past its argument checks. The caller guarantees: @p job and @p done
 * non-NULL, @p max_simulations >= 1, @p model initialised. The job's magic is checked here. */
auvmpc_status auvmpc_schedule_job_step_core(auvmpc_schedule_job *job, const auvmpc_model *model,
                                            int max_simulations, int *done);

/* auvmpc_schedule_request_build past its argument checks: @p settings valid, @p manager
 * initialised, @p t and @p x finite, @p x's position in range, @p current NULL or finite,
 * @p request non-NULL. @p with_turn 0 leaves the turn allowance out: the step
 * builds a request on every call to check it, but plans (and so needs the allowance) only when
 * one is due. MISSION_COMPLETE after the last waypoint, OUT_OF_DOMAIN for a time left that is
 * not finite; nothing written then. */
auvmpc_status auvmpc_schedule_request_core(const auvmpc_schedule_settings *settings,
                                           const auvmpc_guidance_manager *manager, auvmpc_real t,
                                           const auvmpc_real x[], const auvmpc_real *current,
                                           int with_turn, auvmpc_schedule_request *request);

/* auvmpc_schedule_step past its argument checks. The caller guarantees: @p updated non-NULL,
 * @p model initialised, @p scheduler initialised (auvmpc_schedule_init), @p settings valid,
 * @p manager initialised (auvmpc_guidance_manager_init), @p t and @p x finite, @p x's
 * position in range (the guidance step refuses it otherwise), @p current NULL or finite. */
auvmpc_status auvmpc_schedule_step_core(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_guidance_manager *manager, auvmpc_real t,
                                        const auvmpc_real x[AUVMPC_NX],
                                        const auvmpc_real *current, int *updated);

/* The length the turn @p turn adds to the leg left at the water speed @p speed (the radius
 * turn->radius_speed / speed): what auvmpc_schedule_request_core counted as turn->counted at
 * the present speed. 0 for mode 0. */
auvmpc_real auvmpc_schedule_turn_length(const auvmpc_schedule_turn *turn, auvmpc_real speed);

#endif /* AUVMPC_SCHEDULE_INTERNAL_H */
