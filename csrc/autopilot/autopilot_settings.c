/* The autopilot's settings: the presets and their validation (start-up). */
#include "auvmpc/autopilot.h"

#include <stddef.h>
#include <string.h>

#include "../core/core_internal.h"

/* The autopilot's own settings the presets set differently, by preset and, where the law
 * matters, by guidance law (docs/PRESETS.md, "Autopilot": each value's reason and
 * measurement). */
static const struct {
    int navigation_enabled[AUVMPC_PRESET_COUNT];
    int water_relative[AUVMPC_PRESET_COUNT];
    auvmpc_real turning_radius_max[AUVMPC_PRESET_COUNT];  /* m */
    auvmpc_real rudder_weight_speed[AUVMPC_PRESET_COUNT]; /* m/s */
    auvmpc_real extension_angle_max[AUVMPC_PRESET_COUNT]; /* rad */
    int crab_from_current[AUVMPC_PRESET_COUNT];
    auvmpc_real approach_angle_max[AUVMPC_PRESET_COUNT]; /* rad */
    auvmpc_real lookahead_turning_radii[AUVMPC_GUIDANCE_LAW_COUNT][AUVMPC_PRESET_COUNT];
} presets = {
    /*                                               paper          default */
    /* navigation.enabled */        AUVMPC_BY_PRESET(0, 1),
    /* water_relative */            AUVMPC_BY_PRESET(0, 1),
    /* turning_radius_max */        AUVMPC_BY_PRESET(AUVMPC_R(0.0),
                                                     AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT),
    /* rudder_weight_speed */       AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_R(1.8)),
    /* extension_angle_max */       AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_PI / AUVMPC_R(3.0)),
    /* crab_from_current */         AUVMPC_BY_PRESET(0, 1),
    /* approach_angle_max */        AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_PI / AUVMPC_R(45.0)),
    /* lookahead_turning_radii */  {[AUVMPC_GUIDANCE_LOS] =
                                        AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_R(1.5)),
                                    [AUVMPC_GUIDANCE_PURE_PURSUIT] =
                                        AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_R(0.0))}};

/* What the default preset changes in its parts' presets (docs/PRESETS.md); the paper preset
 * keeps the parts' paper presets as they are. */
static const struct {
    auvmpc_real heading_weight;     /* S_f and Q on psi - psi_d, both laws */
    int pure_pursuit_distance;      /* schedule.distance for pure pursuit (LOS: the path) */
    auvmpc_real los_far_ratio;      /* guidance.lookahead_far_ratio for LOS (PP: constant) */
} default_changes = {AUVMPC_R(80.0), AUVMPC_SCHEDULE_DISTANCE_STRAIGHT, AUVMPC_R(0.5)};

auvmpc_status auvmpc_autopilot_settings_default(auvmpc_preset preset, auvmpc_guidance_law law,
                                               auvmpc_autopilot_settings *settings)
{
    auvmpc_autopilot_settings s;
    if (settings == NULL ||
        (law != AUVMPC_GUIDANCE_LOS && law != AUVMPC_GUIDANCE_PURE_PURSUIT)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* defined padding (see auvmpc_model_init) */
    /* The parts' presets (the solver's refuses an unknown preset). */
    if (auvmpc_cgmres_settings_default(preset, &s.solver) != AUVMPC_STATUS_OK ||
        auvmpc_schedule_settings_default(preset, &s.schedule) != AUVMPC_STATUS_OK ||
        auvmpc_guidance_settings_default(&s.guidance) != AUVMPC_STATUS_OK ||
        auvmpc_estimator_settings_default(&s.estimator) != AUVMPC_STATUS_OK ||
        auvmpc_navigation_settings_default(&s.navigation) != AUVMPC_STATUS_OK) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    s.guidance.law = (int)law;
    if (preset == AUVMPC_PRESET_DEFAULT) {
        s.solver.weights.stage[2] = default_changes.heading_weight;
        s.solver.weights.terminal[2] = default_changes.heading_weight;
        if (law == AUVMPC_GUIDANCE_PURE_PURSUIT) {
            s.schedule.distance = default_changes.pure_pursuit_distance;
        } else {
            /* The scheduler's path distance counts the approach of the LOS it flies. */
            s.guidance.lookahead_far_ratio = default_changes.los_far_ratio;
            s.schedule.path_lookahead = s.guidance.lookahead;
            s.schedule.path_lookahead_far_ratio = s.guidance.lookahead_far_ratio;
        }
    }
    s.lookahead_turning_radii = presets.lookahead_turning_radii[law][preset];
    s.navigation.enabled = presets.navigation_enabled[preset];
    s.acceptance_radius = AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT;
    s.water_relative = presets.water_relative[preset];
    s.turning_radius_max = presets.turning_radius_max[preset];
    s.rudder_weight_speed = presets.rudder_weight_speed[preset];
    s.extension_angle_max = presets.extension_angle_max[preset];
    s.crab_from_current = presets.crab_from_current[preset];
    s.approach_angle_max = presets.approach_angle_max[preset];
    *settings = s;
    return AUVMPC_STATUS_OK;
}

/* The default preset's weights on the thrust in normalised form (docs/PRESETS.md, "Derived
 * from the vehicle"): with h the thrust's half range, R_FT h^2 and r_FT h are what a thrust
 * error of the whole half range costs against the heading's and the speed's terms, whatever
 * the vehicle's size: the preset's R_FT and r scale with (h_paper / h)^2 and h_paper / h from
 * the vehicle they were tuned for (the seed paper's, h_paper = 249.8 N), which keeps them
 * bit for bit there (a ratio of exactly 1). */
#define VEHICLE_THRUST_HALF_RANGE_PAPER AUVMPC_R(249.8)

/* What the default preset derives from the vehicle @p model (the paper preset's settings are
 * the paper's for any vehicle). */
static void derive_for_vehicle(const auvmpc_model *model, auvmpc_autopilot_settings *s)
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real half = AUVMPC_R(0.5) * (p->F_T_max - p->F_T_min);
    const auvmpc_real ratio = VEHICLE_THRUST_HALF_RANGE_PAPER / half;
    s->solver.weights.thrust *= ratio * ratio;
    s->solver.weights.dummy[0] *= ratio;
}

auvmpc_status auvmpc_autopilot_settings_for_vehicle(auvmpc_preset preset,
                                                   auvmpc_guidance_law law,
                                                   const auvmpc_model *model,
                                                   auvmpc_autopilot_settings *settings)
{
    auvmpc_autopilot_settings s;
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_autopilot_settings_default(preset, law, &s);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (preset == AUVMPC_PRESET_DEFAULT) {
        derive_for_vehicle(model, &s);
    }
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
    status = auvmpc_check_real(detail, AUVMPC_FIELD_AUTOPILOT_APPROACH_ANGLE_MAX, -1,
                               settings->approach_angle_max, AUVMPC_RULE_CLOSED_RANGE,
                               AUVMPC_R(0.0), AUVMPC_AUTOPILOT_APPROACH_ANGLE_LIMIT);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_accept(detail);
}
