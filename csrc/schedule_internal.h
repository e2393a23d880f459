/* Private to the scheduler's sources (schedule_settings.c, schedule_plan.c, schedule_step.c):
 * not installed, not part of the API. */
#ifndef AUVMPC_SCHEDULE_INTERNAL_H
#define AUVMPC_SCHEDULE_INTERNAL_H

#include "auvmpc/schedule.h"

#include "internal.h"

/* Marks an initialised scheduler and a started plan; a zeroed or garbage struct is refused. */
#define SCHEDULER_MAGIC 0x53434844u
#define JOB_MAGIC 0x4a4f4253u

/* Slack of the period clock, as a fraction of the period: absorbs the rounding of a time that
 * a caller accumulates step by step, so that a plan due at 20 s is not taken at 20.1 s. */
#define PERIOD_SLACK AUVMPC_R(1.0e-4)

/* Simulations a whole plan needs at most: full thrust, floor thrust, the bisection, the final
 * check. */
#define PLAN_SIMULATIONS_MAX (AUVMPC_SCHEDULE_BISECTIONS_MAX + 3)

#endif /* AUVMPC_SCHEDULE_INTERNAL_H */
