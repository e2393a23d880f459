/* The simulated world around the controller (include/auvmpc/sim.h, "The world around the
 * controller"): a seeded generator, actuator dynamics, thrust gain, state noise and raw sensors.
 * Host side, like sim.c. The Gaussian samples are computed in double from the integer stream
 * whatever auvmpc_real is, then rounded: the draws are the same numbers in both builds. */
#include "auvmpc/sim.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "../core/core_internal.h"

#define RNG_MASK 0xFFFFFFFFFFFFFFFFULL
#define TWO_PI_D 6.283185307179586476925286766559

/* splitmix64: the state advances by the golden gamma, the output is a mixed copy of it. */
static unsigned long long rng_next(auvmpc_sim_rng *rng)
{
    unsigned long long z;
    rng->state = (rng->state + 0x9E3779B97F4A7C15ULL) & RNG_MASK;
    z = rng->state;
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL) & RNG_MASK;
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EBULL) & RNG_MASK;
    return z ^ (z >> 31);
}

/* Uniform in (0, 1) in double: 52 random bits and a half, so neither end is reached. */
static double rng_uniform_d(auvmpc_sim_rng *rng)
{
    const double scale = 1.0 / 4503599627370496.0; /* 2^-52 */
    return ((double)(rng_next(rng) >> 12) + 0.5) * scale;
}

static double rng_normal_d(auvmpc_sim_rng *rng)
{
    const double u1 = rng_uniform_d(rng);
    const double u2 = rng_uniform_d(rng);
    return sqrt(-2.0 * log(u1)) * cos(TWO_PI_D * u2);
}

auvmpc_status auvmpc_sim_rng_seed(auvmpc_sim_rng *rng, unsigned long long seed)
{
    if (rng == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    rng->state = seed & RNG_MASK;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_rng_next(auvmpc_sim_rng *rng, unsigned long long *value)
{
    if (rng == NULL || value == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    *value = rng_next(rng);
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_rng_uniform(auvmpc_sim_rng *rng, auvmpc_real *value)
{
    auvmpc_real u;
    if (rng == NULL || value == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    u = (auvmpc_real)rng_uniform_d(rng);
    if (u >= AUVMPC_R(1.0)) { /* float rounding only */
        u = AUVMPC_R(1.0) - AUVMPC_EPS * AUVMPC_R(0.5);
    }
    if (u <= AUVMPC_R(0.0)) {
        u = AUVMPC_EPS * AUVMPC_EPS;
    }
    *value = u;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_rng_normal(auvmpc_sim_rng *rng, auvmpc_real *value)
{
    if (rng == NULL || value == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    *value = (auvmpc_real)rng_normal_d(rng);
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_world_settings_default(auvmpc_sim_world_settings *settings)
{
    auvmpc_sim_world_settings w;
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&w, 0, sizeof w);
    w.thrust_gain = AUVMPC_R(1.0);
    w.raw_sensors = 0;
    w.seed = 0ULL;
    *settings = w;
    return AUVMPC_STATUS_OK;
}

static int has_state_noise(const auvmpc_sim_world_settings *w)
{
    return w->noise_position > AUVMPC_R(0.0) || w->noise_heading > AUVMPC_R(0.0) ||
           w->noise_velocity > AUVMPC_R(0.0) || w->noise_yaw_rate > AUVMPC_R(0.0);
}

#define WORLD_AT(member) ((unsigned short)offsetof(auvmpc_sim_world_settings, member))

/* The fields from thrust_gain to fix_period, in declaration order. */
static const auvmpc_field_check actuator_and_noise_checks[] = {
    {WORLD_AT(thrust_gain), AUVMPC_FIELD_SIM_WORLD_THRUST_GAIN, AUVMPC_RULE_POSITIVE, 0, 0},
    {WORLD_AT(rudder_rate), AUVMPC_FIELD_SIM_WORLD_RUDDER_RATE, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {WORLD_AT(rudder_tau), AUVMPC_FIELD_SIM_WORLD_RUDDER_TAU, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {WORLD_AT(thrust_tau), AUVMPC_FIELD_SIM_WORLD_THRUST_TAU, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {WORLD_AT(noise_position), AUVMPC_FIELD_SIM_WORLD_NOISE_POSITION, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    {WORLD_AT(noise_heading), AUVMPC_FIELD_SIM_WORLD_NOISE_HEADING, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    {WORLD_AT(noise_velocity), AUVMPC_FIELD_SIM_WORLD_NOISE_VELOCITY, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    {WORLD_AT(noise_yaw_rate), AUVMPC_FIELD_SIM_WORLD_NOISE_YAW_RATE, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    {WORLD_AT(fix_sigma), AUVMPC_FIELD_SIM_WORLD_FIX_SIGMA, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {WORLD_AT(fix_period), AUVMPC_FIELD_SIM_WORLD_FIX_PERIOD, AUVMPC_RULE_NON_NEGATIVE, 0, 0}};

/* The fields after fix_dropout. */
static const auvmpc_field_check sensor_checks[] = {
    {WORLD_AT(heading_sigma), AUVMPC_FIELD_SIM_WORLD_HEADING_SIGMA, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    {WORLD_AT(heading_bias), AUVMPC_FIELD_SIM_WORLD_HEADING_BIAS, AUVMPC_RULE_FINITE, 0, 0},
    {WORLD_AT(gyro_sigma), AUVMPC_FIELD_SIM_WORLD_GYRO_SIGMA, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {WORLD_AT(dvl_sigma), AUVMPC_FIELD_SIM_WORLD_DVL_SIGMA, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {WORLD_AT(raw_sensors), AUVMPC_FIELD_SIM_WORLD_RAW_SENSORS, AUVMPC_CHECK_FLAG, 0, 0}};

/* Raw sensors are the other way to model measurement error: never both, and they need a
 * fix period. */
static auvmpc_status check_raw_sensors(const auvmpc_sim_world_settings *w,
                                       auvmpc_status_detail *detail)
{
    if (w->raw_sensors != 1) {
        return AUVMPC_STATUS_OK;
    }
    if (has_state_noise(w)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                             AUVMPC_FIELD_SIM_WORLD_RAW_SENSORS, AUVMPC_RULE_NOT_WITH_STATE_NOISE,
                             -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    return auvmpc_check_real(detail, AUVMPC_FIELD_SIM_WORLD_FIX_PERIOD, -1, w->fix_period,
                             AUVMPC_RULE_POSITIVE, AUVMPC_R(0.0), AUVMPC_R(0.0));
}

auvmpc_status auvmpc_sim_world_settings_validate(const auvmpc_sim_world_settings *settings,
                                                 auvmpc_status_detail *detail)
{
    auvmpc_status status;
    if (settings == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_fields(detail, settings, actuator_and_noise_checks,
                                 AUVMPC_CHECKS(actuator_and_noise_checks));
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_real(detail, AUVMPC_FIELD_SIM_WORLD_FIX_DROPOUT, -1,
                                   settings->fix_dropout, AUVMPC_RULE_CLOSED_RANGE, AUVMPC_R(0.0),
                                   AUVMPC_R(1.0));
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_fields(detail, settings, sensor_checks, AUVMPC_CHECKS(sensor_checks));
    }
    if (status == AUVMPC_STATUS_OK) {
        status = check_raw_sensors(settings, detail);
    }
    return status == AUVMPC_STATUS_OK ? auvmpc_accept(detail) : status;
}

auvmpc_status auvmpc_sim_world_start(const auvmpc_sim_world_settings *settings,
                                     auvmpc_sim_world_state *state)
{
    auvmpc_sim_world_state s;
    auvmpc_status status;
    if (settings == NULL || state == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_sim_world_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    memset(&s, 0, sizeof s);
    (void)auvmpc_sim_rng_seed(&s.rng, settings->seed);
    s.fix_timer = AUVMPC_R(0.0);
    s.started = 0;
    *state = s;
    return AUVMPC_STATUS_OK;
}

/* One actuator over h: the exact lag toward u, then the rate limit on the change. */
static auvmpc_real actuator_step(auvmpc_real y, auvmpc_real u, auvmpc_real tau, auvmpc_real rate,
                                 auvmpc_real h)
{
    auvmpc_real dy = u - y;
    if (tau > AUVMPC_R(0.0)) {
        dy *= AUVMPC_R(1.0) - AUVMPC_EXP(-h / tau);
    }
    if (rate > AUVMPC_R(0.0)) {
        const auvmpc_real limit = rate * h;
        if (dy > limit) {
            dy = limit;
        } else if (dy < -limit) {
            dy = -limit;
        }
    }
    /* no lag and no limit: exactly the command, whatever the rounding of y + (u - y) */
    return (tau > AUVMPC_R(0.0) || rate > AUVMPC_R(0.0)) ? y + dy : u;
}

auvmpc_status auvmpc_sim_world_actuate(const auvmpc_sim_world_settings *settings,
                                       auvmpc_sim_world_state *state,
                                       const auvmpc_real command[AUVMPC_NU], auvmpc_real h,
                                       auvmpc_real plant_inputs[AUVMPC_NU])
{
    auvmpc_sim_world_state *s = state;
    int i;
    if (settings == NULL || state == NULL || command == NULL || plant_inputs == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(h) || !AUVMPC_ISFINITE(command[0]) || !AUVMPC_ISFINITE(command[1]) ||
        !AUVMPC_ISFINITE(command[2])) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(h > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    if (!s->started) {
        for (i = 0; i < AUVMPC_NU; ++i) {
            s->actuators[i] = command[i];
        }
        s->started = 1;
    } else {
        s->actuators[AUVMPC_FT] = actuator_step(s->actuators[AUVMPC_FT], command[AUVMPC_FT],
                                                settings->thrust_tau, AUVMPC_R(0.0), h);
        for (i = AUVMPC_D2; i <= AUVMPC_D4; ++i) {
            s->actuators[i] = actuator_step(s->actuators[i], command[i], settings->rudder_tau,
                                            settings->rudder_rate, h);
        }
    }
    plant_inputs[AUVMPC_FT] = settings->thrust_gain * s->actuators[AUVMPC_FT]; /* 1 x: exact */
    plant_inputs[AUVMPC_D2] = s->actuators[AUVMPC_D2];
    plant_inputs[AUVMPC_D4] = s->actuators[AUVMPC_D4];
    return AUVMPC_STATUS_OK;
}

static auvmpc_real normal(auvmpc_sim_world_state *s, auvmpc_real sigma)
{
    return sigma * (auvmpc_real)rng_normal_d(&s->rng);
}

auvmpc_status auvmpc_sim_world_measure(const auvmpc_sim_world_settings *settings,
                                       auvmpc_sim_world_state *state,
                                       auvmpc_autopilot_measurement *measurement)
{
    const auvmpc_sim_world_settings *w = settings;
    auvmpc_real *x;
    if (settings == NULL || state == NULL || measurement == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!has_state_noise(w)) {
        return AUVMPC_STATUS_OK;
    }
    x = measurement->state;
    x[AUVMPC_X] += normal(state, w->noise_position);
    x[AUVMPC_Y] += normal(state, w->noise_position);
    x[AUVMPC_PSI] += normal(state, w->noise_heading);
    x[AUVMPC_U] += normal(state, w->noise_velocity);
    x[AUVMPC_V] += normal(state, w->noise_velocity);
    x[AUVMPC_R] += normal(state, w->noise_yaw_rate);
    if (measurement->has_water_velocity) {
        measurement->water_velocity[0] += normal(state, w->noise_velocity);
        measurement->water_velocity[1] += normal(state, w->noise_velocity);
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_world_sense(const auvmpc_sim_world_settings *settings,
                                     auvmpc_sim_world_state *state, const auvmpc_real x[AUVMPC_NX],
                                     const auvmpc_real water_velocity[2], auvmpc_real dt,
                                     auvmpc_sim_raw *raw)
{
    const auvmpc_sim_world_settings *w = settings;
    auvmpc_sim_world_state *s = state;
    auvmpc_sim_raw r;
    int i;
    if (w == NULL || s == NULL || x == NULL || water_velocity == NULL || raw == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    for (i = 0; i < AUVMPC_NX; ++i) {
        if (!AUVMPC_ISFINITE(x[i])) {
            return AUVMPC_STATUS_NON_FINITE;
        }
    }
    if (!AUVMPC_ISFINITE(water_velocity[0]) || !AUVMPC_ISFINITE(water_velocity[1]) ||
        !AUVMPC_ISFINITE(dt)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(dt > AUVMPC_R(0.0)) || !(w->fix_period > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    memset(&r, 0, sizeof r);
    if (s->fix_timer <= AUVMPC_R(0.0)) {
        const auvmpc_real keep = (auvmpc_real)rng_uniform_d(&s->rng);
        r.position_due = 1;
        ++s->fixes;
        s->fix_timer += w->fix_period;
        if (keep < w->fix_dropout) {
            ++s->dropouts;
        } else {
            r.position[0] = x[AUVMPC_X] + normal(s, w->fix_sigma);
            r.position[1] = x[AUVMPC_Y] + normal(s, w->fix_sigma);
            r.position_valid = 1;
        }
    }
    s->fix_timer -= dt;
    r.heading = x[AUVMPC_PSI] + w->heading_bias + normal(s, w->heading_sigma);
    r.yaw_rate = x[AUVMPC_R] + normal(s, w->gyro_sigma);
    r.bottom_velocity[0] = x[AUVMPC_U] + normal(s, w->dvl_sigma);
    r.bottom_velocity[1] = x[AUVMPC_V] + normal(s, w->dvl_sigma);
    r.water_velocity[0] = water_velocity[0] + normal(s, w->dvl_sigma);
    r.water_velocity[1] = water_velocity[1] + normal(s, w->dvl_sigma);
    *raw = r;
    return AUVMPC_STATUS_OK;
}
