/* The navigation filter's start-up and public entry points (navigation.h): settings, validation,
 * init, check, start, and the argument checks of predict, correct and estimate before their
 * cores (navigation_update.c). */
#include "auvmpc/navigation.h"

#include <stddef.h>
#include <string.h>

#include "navigation_internal.h"
#include "../core/core_internal.h"

/* Marks an initialised filter; a zeroed or garbage struct is refused. */
#define NAVIGATION_MAGIC 0x4e415646u

/* Default tuning: the sigmas of the sensor class the filter is for (DVL, compass, gyro, 1-3 m
 * position fixes), the process noise from the accelerations that +-20 % coefficient errors,
 * +-15 % thrust and the actuator lags leave unmodelled; the derivation and the measurements
 * behind it are in docs/PRESETS.md ("Shared by both presets"). */
auvmpc_status auvmpc_navigation_settings_default(auvmpc_navigation_settings *settings)
{
    auvmpc_navigation_settings s;
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s);
    s.enabled = 1;
    s.sigma_position = AUVMPC_R(2.0);
    s.sigma_heading = AUVMPC_DEG2RAD(AUVMPC_R(0.5));
    s.sigma_velocity = AUVMPC_R(0.02);
    s.sigma_yaw_rate = AUVMPC_DEG2RAD(AUVMPC_R(0.2));
    s.accel_surge = AUVMPC_R(0.05);
    s.accel_sway = AUVMPC_R(0.05);
    s.accel_yaw = AUVMPC_R(0.02);
    s.position_walk = AUVMPC_R(0.02);
    s.heading_walk = AUVMPC_DEG2RAD(AUVMPC_R(0.05));
    s.current_walk = AUVMPC_R(0.002);
    s.current_initial = AUVMPC_R(0.5);
    s.gate = AUVMPC_R(5.0);
    s.gate_reset = 20;
    *settings = s;
    return AUVMPC_STATUS_OK;
}

#define NAV_AT(member) ((unsigned short)offsetof(auvmpc_navigation_settings, member))

/* The real fields, in declaration order, each with its field code. */
static const struct {
    unsigned short offset;
    unsigned char field;
} navigation_reals[] = {
    {NAV_AT(sigma_position), AUVMPC_FIELD_NAVIGATION_SIGMA_POSITION},
    {NAV_AT(sigma_heading), AUVMPC_FIELD_NAVIGATION_SIGMA_HEADING},
    {NAV_AT(sigma_velocity), AUVMPC_FIELD_NAVIGATION_SIGMA_VELOCITY},
    {NAV_AT(sigma_yaw_rate), AUVMPC_FIELD_NAVIGATION_SIGMA_YAW_RATE},
    {NAV_AT(accel_surge), AUVMPC_FIELD_NAVIGATION_ACCEL_SURGE},
    {NAV_AT(accel_sway), AUVMPC_FIELD_NAVIGATION_ACCEL_SWAY},
    {NAV_AT(accel_yaw), AUVMPC_FIELD_NAVIGATION_ACCEL_YAW},
    {NAV_AT(position_walk), AUVMPC_FIELD_NAVIGATION_POSITION_WALK},
    {NAV_AT(heading_walk), AUVMPC_FIELD_NAVIGATION_HEADING_WALK},
    {NAV_AT(current_walk), AUVMPC_FIELD_NAVIGATION_CURRENT_WALK},
    {NAV_AT(current_initial), AUVMPC_FIELD_NAVIGATION_CURRENT_INITIAL},
    {NAV_AT(gate), AUVMPC_FIELD_NAVIGATION_GATE}};

/* The largest value a sigma (or the gate) may take: its square, and the square over a
 * prediction, must stay finite in auvmpc_real. */
#define NAVIGATION_SIGMA_MAX (AUVMPC_USE_FLOAT ? AUVMPC_R(1.0e6) : AUVMPC_R(1.0e12))

auvmpc_status auvmpc_navigation_settings_validate(const auvmpc_navigation_settings *settings,
                                                  auvmpc_status_detail *detail)
{
    auvmpc_status status;
    int i;
    if (settings == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_flag(detail, AUVMPC_FIELD_NAVIGATION_ENABLED, settings->enabled);
    /* every real field in (0, NAVIGATION_SIGMA_MAX] */
    for (i = 0; status == AUVMPC_STATUS_OK && i < (int)(sizeof navigation_reals /
                                                       sizeof navigation_reals[0]); ++i) {
        const auvmpc_real value = *(const auvmpc_real *)(const void *)(
            (const char *)settings + navigation_reals[i].offset);
        status = auvmpc_check_real(detail, navigation_reals[i].field, -1, value,
                                   AUVMPC_RULE_LEFT_OPEN_RANGE, AUVMPC_R(0.0),
                                   NAVIGATION_SIGMA_MAX);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_count(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                                    AUVMPC_FIELD_NAVIGATION_GATE_RESET, settings->gate_reset, 1,
                                    AUVMPC_NAVIGATION_GATE_RESET_MAX);
    }
    return status == AUVMPC_STATUS_OK ? auvmpc_accept(detail) : status;
}

auvmpc_status auvmpc_navigation_init(auvmpc_navigation *filter,
                                     const auvmpc_navigation_settings *settings)
{
    auvmpc_status status;
    if (filter == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_navigation_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    memset(filter, 0, sizeof *filter); /* defined padding (see auvmpc_model_init) */
    filter->settings = *settings;
    filter->started = 0;
    filter->magic = NAVIGATION_MAGIC;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_navigation_check(const auvmpc_navigation *filter)
{
    if (filter == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return filter->magic == NAVIGATION_MAGIC ? AUVMPC_STATUS_OK : AUVMPC_STATUS_NOT_INITIALIZED;
}

int auvmpc_navigation_velocity_ok(const auvmpc_real v[2])
{
    return auvmpc_all_finite(v, 2) && AUVMPC_FABS(v[0]) <= AUVMPC_NAVIGATION_SPEED_MAX &&
           AUVMPC_FABS(v[1]) <= AUVMPC_NAVIGATION_SPEED_MAX;
}

static int position_ok(const auvmpc_real p[2])
{
    return auvmpc_all_finite(p, 2) && AUVMPC_FABS(p[0]) <= AUVMPC_NAVIGATION_POSITION_MAX &&
           AUVMPC_FABS(p[1]) <= AUVMPC_NAVIGATION_POSITION_MAX;
}

/* Heading: finite and within the position limit (any branch of the angle is accepted). */
static int angle_ok(auvmpc_real a)
{
    return AUVMPC_ISFINITE(a) && AUVMPC_FABS(a) <= AUVMPC_NAVIGATION_POSITION_MAX;
}

static int rate_ok(auvmpc_real r)
{
    return AUVMPC_ISFINITE(r) && AUVMPC_FABS(r) <= AUVMPC_NAVIGATION_YAW_RATE_MAX;
}

int auvmpc_navigation_state_ok(const auvmpc_real x[AUVMPC_NX])
{
    return position_ok(&x[AUVMPC_X]) && angle_ok(x[AUVMPC_PSI]) &&
           auvmpc_navigation_velocity_ok(&x[AUVMPC_U]) && rate_ok(x[AUVMPC_R]);
}

/* NON_FINITE for a non-finite value, OUT_OF_DOMAIN for a finite one beyond the limits. */
static auvmpc_status state_status(const auvmpc_real x[AUVMPC_NX], const auvmpc_real w[2])
{
    if (!auvmpc_all_finite(x, AUVMPC_NX) || (w != NULL && !auvmpc_all_finite(w, 2))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!auvmpc_navigation_state_ok(x) || (w != NULL && !auvmpc_navigation_velocity_ok(w))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

/* The filter is initialised and, if @p need_started, started. */
static auvmpc_status filter_status(const auvmpc_navigation *filter, int need_started)
{
    const auvmpc_status status = auvmpc_navigation_check(filter);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return need_started && !filter->started ? AUVMPC_STATUS_INVALID_ARGUMENT : AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_navigation_start(auvmpc_navigation *filter,
                                      const auvmpc_real x0[AUVMPC_NX],
                                      const auvmpc_real water_velocity[2])
{
    auvmpc_status status;
    if (x0 == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = filter_status(filter, 0);
    if (status == AUVMPC_STATUS_OK) {
        status = state_status(x0, water_velocity);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    auvmpc_navigation_start_core(filter, x0, water_velocity);
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_navigation_predict(auvmpc_navigation *filter, const auvmpc_model *model,
                                        const auvmpc_real inputs[AUVMPC_NU], auvmpc_real dt)
{
    auvmpc_status status;
    if (inputs == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = filter_status(filter, 1);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_model_check(model);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (!auvmpc_all_finite(inputs, AUVMPC_NU) || !AUVMPC_ISFINITE(dt)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(dt >= AUVMPC_R(0.0)) || dt > AUVMPC_NAVIGATION_DT_MAX) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    if (!(dt > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OK; /* dt = 0: nothing to predict */
    }
    return auvmpc_navigation_predict_core(filter, model, inputs, dt);
}

auvmpc_status auvmpc_navigation_correct_state(auvmpc_navigation *filter,
                                              const auvmpc_real x[AUVMPC_NX],
                                              const auvmpc_real water_velocity[2])
{
    auvmpc_status status;
    if (x == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = filter_status(filter, 1);
    if (status == AUVMPC_STATUS_OK) {
        status = state_status(x, water_velocity);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    auvmpc_navigation_correct_state_core(filter, x, water_velocity);
    return AUVMPC_STATUS_OK;
}

/* Flags 0/1, then each valid reading finite, then within the limits. */
auvmpc_status auvmpc_navigation_sensors_status(const auvmpc_navigation_sensors *m)
{
    int finite, in_range;
    if ((m->position_valid != 0 && m->position_valid != 1) ||
        (m->bottom_valid != 0 && m->bottom_valid != 1) ||
        (m->water_valid != 0 && m->water_valid != 1)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    finite = AUVMPC_ISFINITE(m->heading) && AUVMPC_ISFINITE(m->yaw_rate) &&
             (!m->position_valid || auvmpc_all_finite(m->position, 2)) &&
             (!m->bottom_valid || auvmpc_all_finite(m->bottom_velocity, 2)) &&
             (!m->water_valid || auvmpc_all_finite(m->water_velocity, 2));
    if (!finite) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    in_range = angle_ok(m->heading) && rate_ok(m->yaw_rate) &&
               (!m->position_valid || position_ok(m->position)) &&
               (!m->bottom_valid || auvmpc_navigation_velocity_ok(m->bottom_velocity)) &&
               (!m->water_valid || auvmpc_navigation_velocity_ok(m->water_velocity));
    return in_range ? AUVMPC_STATUS_OK : AUVMPC_STATUS_OUT_OF_DOMAIN;
}

auvmpc_status auvmpc_navigation_correct_sensors(auvmpc_navigation *filter,
                                                const auvmpc_navigation_sensors *sensors)
{
    auvmpc_status status;
    if (sensors == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = filter_status(filter, 1);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_navigation_sensors_status(sensors);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    auvmpc_navigation_correct_sensors_core(filter, sensors);
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_navigation_estimate(const auvmpc_navigation *filter,
                                         auvmpc_real state[AUVMPC_NX], auvmpc_real current[2])
{
    auvmpc_status status;
    if (state == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = filter_status(filter, 1);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    auvmpc_navigation_estimate_core(filter, state, current);
    return AUVMPC_STATUS_OK;
}
