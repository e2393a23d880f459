/* The autopilot's settings: the presets and their validation (start-up). */
#include "auvmpc/autopilot.h"

#include <stddef.h>
#include <string.h>

#include "../core/core_internal.h"

auvmpc_status auvmpc_autopilot_settings_default(auvmpc_preset preset, auvmpc_guidance_law law,
                                               auvmpc_autopilot_settings *settings)
{
    auvmpc_autopilot_settings s;
    if (settings == NULL ||
        (law != AUVMPC_GUIDANCE_LOS && law != AUVMPC_GUIDANCE_PURE_PURSUIT)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* defined padding (see auvmpc_model_init) */
    if (auvmpc_cgmres_settings_default(preset, &s.solver) != AUVMPC_STATUS_OK ||
        auvmpc_schedule_settings_default(preset, &s.schedule) != AUVMPC_STATUS_OK ||
        auvmpc_guidance_settings_default(&s.guidance) != AUVMPC_STATUS_OK ||
        auvmpc_estimator_settings_default(&s.estimator) != AUVMPC_STATUS_OK ||
        auvmpc_navigation_settings_default(&s.navigation) != AUVMPC_STATUS_OK) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    s.guidance.law = (int)law;
    /* Measured on Table 2 (README): LOS flies the leg, so the path distance suits it; pure
     * pursuit flies straight at the waypoint, cutting the corner the path distance assumes,
     * so the straight-line distance suits it (max lags 6.0 s for LOS and 4.4 s for PP with
     * the distances swapped). */
    if (preset == AUVMPC_PRESET_DEFAULT && law == AUVMPC_GUIDANCE_PURE_PURSUIT) {
        s.schedule.distance = AUVMPC_SCHEDULE_DISTANCE_STRAIGHT;
    }
    /* LOS with the paper's 5 m lookahead (1.3 vehicle lengths) is a fast outer loop: with the
     * heading weight 10 the vehicle weaved about every leg after a switch (rudder still
     * +-1 deg 120 s later). A heading weight of 80 damps it (0.0 deg after 120 s) and brings
     * the Table 2 lags to 0.9 s max, 0.23 s rms; 70 to 100 behave alike. Pure pursuit needs
     * it too once the scheduler may slow below 1.2 m/s (turning_radius_max): the rudder moment
     * falls with U^2, and with the weight 10 the NMPC turned a 68 deg heading error with
     * 1.4 deg of rudder at 0.9 m/s (Table 2, WP 17: 3.7 s late; 0.8 s with 80). */
    if (preset == AUVMPC_PRESET_DEFAULT) {
        s.solver.weights.stage[2] = AUVMPC_R(80.0);
        s.solver.weights.terminal[2] = AUVMPC_R(80.0);
    }
    /* LOS demands a course rate of about U / Delta near the path; with the paper's 5 m that
     * is 20 deg/s at 1.8 m/s, twice what the C-AUV#4 turns at full rudder (10.5 deg/s: a
     * turning radius of 8 m), and it overshot the heading by 13-21 deg after each turn of 60
     * deg or more. 1.5 turning radii at the planned speed brings it to 0-4 deg; the scheduler
     * counts the gentler approach to the path it flies (path_lookahead). That lookahead closes
     * an offset at U / Delta only: 23 m off the next leg after a switch, the vehicle was still
     * closing it at the next switch of a 38 s leg (heading 5.4 deg past the leg's mean
     * reference); halving the lookahead beyond |e| = Delta / 2 makes for the leg more
     * directly and keeps Delta on it (README, "Presets"). */
    if (preset == AUVMPC_PRESET_DEFAULT && law == AUVMPC_GUIDANCE_LOS) {
        s.lookahead_turning_radii = AUVMPC_R(1.5);
        s.schedule.path_lookahead = s.guidance.lookahead;
        s.guidance.lookahead_far_ratio = AUVMPC_R(0.5);
        s.schedule.path_lookahead_far_ratio = s.guidance.lookahead_far_ratio;
    }
    /* The paper's controller sees the measured state (its Table 2 results stay bit-identical);
     * the default filters it (README, "The navigation filter"). */
    s.navigation.enabled = preset == AUVMPC_PRESET_DEFAULT ? 1 : 0;
    s.acceptance_radius = AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT;
    s.water_relative = preset == AUVMPC_PRESET_DEFAULT;
    s.turning_radius_max = preset == AUVMPC_PRESET_DEFAULT ? s.acceptance_radius : AUVMPC_R(0.0);
    s.rudder_weight_speed = preset == AUVMPC_PRESET_DEFAULT ? AUVMPC_R(1.8) : AUVMPC_R(0.0);
    s.extension_angle_max =
        preset == AUVMPC_PRESET_DEFAULT ? AUVMPC_PI / AUVMPC_R(3.0) : AUVMPC_R(0.0);
    s.crab_from_current = preset == AUVMPC_PRESET_DEFAULT;
    *settings = s;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_autopilot_settings_validate(const auvmpc_autopilot_settings *settings,
                                                auvmpc_status_detail *detail)
{
    auvmpc_status status;
    if (settings == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    (void)auvmpc_accept(detail); /* a part that refuses without a detail leaves field NONE */
    status = auvmpc_cgmres_settings_validate(&settings->solver, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_guidance_settings_validate(&settings->guidance, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_schedule_settings_validate(&settings->schedule, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_GUIDANCE_ACCEPTANCE_RADIUS, -1,
                               settings->acceptance_radius, AUVMPC_RULE_POSITIVE, AUVMPC_R(0.0),
                               AUVMPC_R(0.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_estimator_settings_validate(&settings->estimator, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_flag(detail, AUVMPC_FIELD_AUTOPILOT_WATER_RELATIVE,
                               settings->water_relative);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_AUTOPILOT_TURNING_RADIUS_MAX, -1,
                               settings->turning_radius_max, AUVMPC_RULE_NON_NEGATIVE,
                               AUVMPC_R(0.0), AUVMPC_R(0.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_AUTOPILOT_LOOKAHEAD_TURNING_RADII, -1,
                               settings->lookahead_turning_radii, AUVMPC_RULE_NON_NEGATIVE,
                               AUVMPC_R(0.0), AUVMPC_R(0.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_AUTOPILOT_RUDDER_WEIGHT_SPEED, -1,
                               settings->rudder_weight_speed, AUVMPC_RULE_CLOSED_RANGE,
                               AUVMPC_R(0.0), AUVMPC_SCHEDULE_SPEED_MAX);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_AUTOPILOT_EXTENSION_ANGLE_MAX, -1,
                               settings->extension_angle_max, AUVMPC_RULE_CLOSED_RANGE,
                               AUVMPC_R(0.0), AUVMPC_AUTOPILOT_EXTENSION_ANGLE_LIMIT);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_navigation_settings_validate(&settings->navigation, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_flag(detail, AUVMPC_FIELD_AUTOPILOT_CRAB_FROM_CURRENT,
                               settings->crab_from_current);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_accept(detail);
}
