/* The scheduler's lifecycle: the presets and their validation, init and check. */
#include "auvmpc/schedule.h"

#include <stddef.h>
#include <string.h>

#include "schedule_internal.h"
#include "../core/core_internal.h"

/* The settings the presets set differently (docs/PRESETS.md, "Scheduler": each value's
 * reason and measurement); auvmpc_schedule_settings_default() sets the others alike for both.
 * The paper preset is Sec. 2.2 as written: "updated every 20 s by using straight-ahead
 * simulation". */
static const struct {
    int distance[AUVMPC_PRESET_COUNT]; /* auvmpc_schedule_distance */
    int use_current[AUVMPC_PRESET_COUNT];
    int replan_at_switch[AUVMPC_PRESET_COUNT];
    int simulations_per_step[AUVMPC_PRESET_COUNT];
    auvmpc_real feedback_period[AUVMPC_PRESET_COUNT]; /* s */
    auvmpc_real feedback_gain[AUVMPC_PRESET_COUNT];
    int wait_for_lead[AUVMPC_PRESET_COUNT];
} presets = {
    /*                                          paper          default */
    /* distance */             AUVMPC_BY_PRESET(AUVMPC_SCHEDULE_DISTANCE_STRAIGHT,
                                                AUVMPC_SCHEDULE_DISTANCE_PATH),
    /* use_current */          AUVMPC_BY_PRESET(0, 1),
    /* replan_at_switch */     AUVMPC_BY_PRESET(0, 1),
    /* simulations_per_step */ AUVMPC_BY_PRESET(3, 1),
    /* feedback_period */      AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_SCHEDULE_PERIOD_DEFAULT),
    /* feedback_gain */        AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_R(0.5)),
    /* wait_for_lead */        AUVMPC_BY_PRESET(0, 1)};

auvmpc_status auvmpc_schedule_settings_default(auvmpc_preset preset,
                                              auvmpc_schedule_settings *settings)
{
    auvmpc_schedule_settings s;
    if (settings == NULL || (preset != AUVMPC_PRESET_DEFAULT && preset != AUVMPC_PRESET_PAPER)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* defined padding (see auvmpc_model_init) */
    s.period = AUVMPC_SCHEDULE_PERIOD_DEFAULT;
    s.distance = presets.distance[preset];
    s.use_current = presets.use_current[preset];
    s.replan_at_switch = presets.replan_at_switch[preset];
    s.min_surge_speed = AUVMPC_SCHEDULE_MIN_SPEED_DEFAULT;
    /* 32 RK4 steps and 24 bisections (docs/PRESETS.md), within the compile-time maxima. */
    s.rk4_steps = AUVMPC_SCHEDULE_RK4_STEPS_MAX < 32 ? AUVMPC_SCHEDULE_RK4_STEPS_MAX : 32;
    s.bisection_iterations =
        AUVMPC_SCHEDULE_BISECTIONS_MAX < 24 ? AUVMPC_SCHEDULE_BISECTIONS_MAX : 24;
    s.simulations_per_step = presets.simulations_per_step[preset];
    s.step_period = AUVMPC_R(0.0);
    s.feedback_period = presets.feedback_period[preset];
    s.feedback_gain = presets.feedback_gain[preset];
    s.path_lookahead = AUVMPC_R(0.0);
    s.path_lookahead_far_ratio = AUVMPC_R(1.0);
    /* 0 in both: the vehicle's turn is the model's, which these settings do not know; the
     * autopilot derives it (auvmpc_autopilot_settings.turning_radius_max). */
    s.turn_radius_speed = AUVMPC_R(0.0);
    s.turn_speed_loss = AUVMPC_R(0.0);
    s.wait_for_lead = presets.wait_for_lead[preset];
    *settings = s;
    return AUVMPC_STATUS_OK;
}

#define SCHEDULE_AT(name) (unsigned short)offsetof(auvmpc_schedule_settings, name)

/* The fields after the period. */
static const auvmpc_field_check mode_checks[] = {
    {SCHEDULE_AT(distance), AUVMPC_FIELD_SCHEDULE_DISTANCE, AUVMPC_CHECK_KNOWN, 0,
     AUVMPC_SCHEDULE_DISTANCE_COUNT},
    {SCHEDULE_AT(use_current), AUVMPC_FIELD_SCHEDULE_USE_CURRENT, AUVMPC_CHECK_FLAG, 0, 0},
    {SCHEDULE_AT(replan_at_switch), AUVMPC_FIELD_SCHEDULE_REPLAN_AT_SWITCH, AUVMPC_CHECK_FLAG, 0,
     0}};

/* The counts after the floor speed. */
static const auvmpc_field_check count_checks[] = {
    {SCHEDULE_AT(rk4_steps), AUVMPC_FIELD_SCHEDULE_RK4_STEPS, AUVMPC_CHECK_COUNT_INVALID, 1,
     AUVMPC_SCHEDULE_RK4_STEPS_MAX},
    {SCHEDULE_AT(bisection_iterations), AUVMPC_FIELD_SCHEDULE_BISECTION_ITERATIONS,
     AUVMPC_CHECK_COUNT_INVALID, 1, AUVMPC_SCHEDULE_BISECTIONS_MAX},
    {SCHEDULE_AT(simulations_per_step), AUVMPC_FIELD_SCHEDULE_SIMULATIONS_PER_STEP,
     AUVMPC_CHECK_COUNT_INVALID, 0, PLAN_SIMULATIONS_MAX}};

/* Field by field in declaration order; the first refused field goes into the detail. */
auvmpc_status auvmpc_schedule_settings_validate(const auvmpc_schedule_settings *s,
                                               auvmpc_status_detail *detail)
{
    auvmpc_status status;
    if (s == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_PERIOD, -1, s->period,
                               AUVMPC_RULE_LEFT_OPEN_RANGE, AUVMPC_R(0.0),
                               AUVMPC_SCHEDULE_SPAN_MAX);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_fields(detail, s, mode_checks, AUVMPC_CHECKS(mode_checks));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_MIN_SURGE_SPEED, -1,
                               s->min_surge_speed, AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0),
                               AUVMPC_SCHEDULE_SPEED_MAX);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_fields(detail, s, count_checks, AUVMPC_CHECKS(count_checks));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* At most one plan per call: the step period cannot exceed the plan period. */
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_STEP_PERIOD, -1, s->step_period,
                               AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0), s->period);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_FEEDBACK_PERIOD, -1,
                               s->feedback_period, AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0),
                               AUVMPC_SCHEDULE_SPAN_MAX);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_FEEDBACK_GAIN, -1, s->feedback_gain,
                               AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0), AUVMPC_R(1.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_PATH_LOOKAHEAD, -1,
                               s->path_lookahead, AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0),
                               AUVMPC_SCHEDULE_SPAN_MAX);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_PATH_LOOKAHEAD_FAR_RATIO, -1,
                               s->path_lookahead_far_ratio, AUVMPC_RULE_LEFT_OPEN_RANGE,
                               AUVMPC_R(0.0), AUVMPC_R(1.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_TURN_RADIUS_SPEED, -1,
                               s->turn_radius_speed, AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0),
                               AUVMPC_SCHEDULE_SPAN_MAX);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SCHEDULE_TURN_SPEED_LOSS, -1,
                               s->turn_speed_loss, AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0),
                               AUVMPC_R(1.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_flag(detail, AUVMPC_FIELD_SCHEDULE_WAIT_FOR_LEAD, s->wait_for_lead);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_accept(detail);
}

/* ---- the scheduler object ----------------------------------------------------------------- */

auvmpc_status auvmpc_schedule_init(auvmpc_schedule *scheduler)
{
    auvmpc_schedule s;
    if (scheduler == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* the job is unused until a plan starts: defined all the same */
    s.plan.thrust = AUVMPC_R(0.0);
    s.plan.surge_speed = AUVMPC_R(0.0);
    s.plan.covered = AUVMPC_R(0.0);
    s.plan.distance = AUVMPC_R(0.0);
    s.plan.time_left = AUVMPC_R(0.0);
    s.plan.reason = AUVMPC_SCHEDULE_ON_TIME;
    s.plan.feasible = 0;
    s.plan.simulations = 0;
    s.plan.target = -1;
    s.anchor = AUVMPC_R(0.0);
    s.next_time = AUVMPC_R(0.0);
    s.has_plan = 0;
    s.job_active = 0;
    s.job.magic = 0u;
    s.updates = 0u;
    s.infeasible = 0u;
    s.thrust_factor = AUVMPC_R(1.0);
    s.block_active = 0;
    s.blocks = 0u;
    s.magic = SCHEDULER_MAGIC;
    *scheduler = s;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_check(const auvmpc_schedule *scheduler)
{
    if (scheduler == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return scheduler->magic == SCHEDULER_MAGIC ? AUVMPC_STATUS_OK
                                               : AUVMPC_STATUS_NOT_INITIALIZED;
}
