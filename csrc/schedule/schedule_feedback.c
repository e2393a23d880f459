/* Feedback on the surge model: the scheduler measures, over blocks of straight running, what
 * thrust the water actually takes per newton commanded, and plans with it.
 *
 * Over a block [t0, t1] the surge equation (m - X_udot) du_r/dt = kappa F_T - R(u_r) integrates
 * to kappa = ((m - X_udot)(u_r(t1) - u_r(t0)) + int R(u_r) dt) / int F_T dt: no differentiated
 * speed, so a noisy speed enters only at the two ends (0.02 m/s of noise over a 20 s block of
 * ~100 N moves kappa by about 0.5 %). kappa lumps a thrust-coefficient error and a surge-drag
 * error into one factor, exact for the first and for the drag at the speed flown. */
#include "auvmpc/schedule.h"

#include <math.h>
#include <stddef.h>

#include "schedule_internal.h"

/* Smallest mean commanded thrust a block learns from, as a fraction of the largest thrust:
 * below it the ratio is mostly noise. */
#define FEEDBACK_THRUST_FRACTION AUVMPC_R(0.05)

static void start_block(auvmpc_schedule *s, auvmpc_real t, auvmpc_real u, auvmpc_real resistance)
{
    s->block_active = 1;
    s->block_start = t;
    s->block_speed = u;
    s->block_impulse = AUVMPC_R(0.0);
    s->block_resistance = AUVMPC_R(0.0);
    s->last_resistance = resistance;
}

/* The block's factor into the filtered one, if it is plausible. */
static void close_block(auvmpc_schedule *s, const auvmpc_model *model,
                        const auvmpc_schedule_settings *settings, auvmpc_real u,
                        auvmpc_real duration)
{
    const auvmpc_real floor =
        FEEDBACK_THRUST_FRACTION * model->p.F_T_max * duration;
    if (s->block_impulse > floor) {
        const auvmpc_real kappa =
            (model->M[0] * (u - s->block_speed) + s->block_resistance) / s->block_impulse;
        if (kappa >= AUVMPC_SCHEDULE_THRUST_FACTOR_MIN &&
            kappa <= AUVMPC_SCHEDULE_THRUST_FACTOR_MAX) {
            s->thrust_factor += settings->feedback_gain * (kappa - s->thrust_factor);
            s->blocks = auvmpc_saturating_increment(s->blocks);
        }
    }
}

void auvmpc_schedule_observe_core(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                  const auvmpc_schedule_settings *settings, auvmpc_real t,
                                  auvmpc_real surge_speed, auvmpc_real yaw_rate,
                                  auvmpc_real thrust)
{
    auvmpc_schedule *s = scheduler;
    const auvmpc_real resistance = auvmpc_model_surge_resistance(model, surge_speed);
    if (!(settings->feedback_period > AUVMPC_R(0.0))) {
        return;
    }
    if (!s->block_active || t < s->last_time ||
        AUVMPC_FABS(yaw_rate) > AUVMPC_SCHEDULE_FEEDBACK_YAW_RATE) {
        start_block(s, t, surge_speed, resistance);
    } else {
        /* the thrust commanded at the last observation acted until now; R by trapezoid */
        const auvmpc_real dt = t - s->last_time;
        s->block_impulse += s->last_thrust * dt;
        s->block_resistance += AUVMPC_R(0.5) * (s->last_resistance + resistance) * dt;
        s->last_resistance = resistance;
        if (t - s->block_start >= settings->feedback_period) {
            close_block(s, model, settings, surge_speed, t - s->block_start);
            start_block(s, t, surge_speed, resistance);
        }
    }
    s->last_time = t;
    s->last_thrust = thrust;
}

auvmpc_status auvmpc_schedule_observe(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                      const auvmpc_schedule_settings *settings, auvmpc_real t,
                                      auvmpc_real surge_speed, auvmpc_real yaw_rate,
                                      auvmpc_real thrust)
{
    auvmpc_status status = auvmpc_schedule_check(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_model_check(model);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings, NULL);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (!AUVMPC_ISFINITE(t) || !AUVMPC_ISFINITE(surge_speed) || !AUVMPC_ISFINITE(yaw_rate) ||
        !AUVMPC_ISFINITE(thrust)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (AUVMPC_FABS(surge_speed) > AUVMPC_SCHEDULE_SPEED_MAX ||
        thrust < model->p.F_T_min || thrust > model->p.F_T_max) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    auvmpc_schedule_observe_core(scheduler, model, settings, t, surge_speed, yaw_rate, thrust);
    return AUVMPC_STATUS_OK;
}
