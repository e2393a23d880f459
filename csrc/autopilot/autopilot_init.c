/* The autopilot object's lifecycle: init and update_settings, and what the autopilot
 * derives from its settings (auvmpc_autopilot_adapted). */
#include "auvmpc/autopilot.h"

#include <stddef.h>
#include <string.h>

#include "autopilot_internal.h"

/* The least speed the default preset plans, as a fraction of the steady speed of full thrust:
 * the rudders' force falls with U^2, so there they hold 1/16 of their authority at the top
 * speed over what does not fall with the speed (sensor noise, the servo's resolution, shear).
 * Where the turning radius grows like 1 / U (linear damping holds the turn: the C-AUV#4, whose
 * floor for a 25 m circle is 0.26 of its top speed) turning_radius_max sets a higher floor; a
 * vehicle whose turn is held by cross-flow drag or lift turns on about the same circle at any
 * speed, and this is its floor. */
#define STEERING_SPEED_TOP_FRACTION AUVMPC_R(0.25)

/* The scheduler's floor on u_d in place of its own: the slowest speed that still turns on
 * turning_radius_max, at least STEERING_SPEED_TOP_FRACTION of the top speed; 0 when
 * turning_radius_max is 0 or the vehicle cannot turn that tightly. */
static auvmpc_real steering_speed(const auvmpc_model *model, const auvmpc_autopilot_settings *s)
{
    auvmpc_real speed = AUVMPC_R(0.0), top;
    if (!(s->turning_radius_max > AUVMPC_R(0.0)) ||
        auvmpc_model_min_steering_speed(model, s->turning_radius_max, &speed) !=
            AUVMPC_STATUS_OK ||
        !(speed >= AUVMPC_R(0.0)) || speed > AUVMPC_SCHEDULE_SPEED_MAX) {
        return AUVMPC_R(0.0);
    }
    if (auvmpc_model_steady_surge_speed(model, model->p.F_T_max, &top) == AUVMPC_STATUS_OK &&
        speed < STEERING_SPEED_TOP_FRACTION * top) {
        speed = STEERING_SPEED_TOP_FRACTION * top;
    }
    return speed > AUVMPC_R(0.0) && speed <= AUVMPC_SCHEDULE_SPEED_MAX ? speed : AUVMPC_R(0.0);
}

/* R U at the floor @p floor for the scheduler's turns (turn_radius_speed): turning_radius_max
 * U where the radius sets the floor (by the floor's definition), the model's own radius there
 * where the top speed's fraction does (the vehicle turns tighter than turning_radius_max). */
static auvmpc_real radius_speed_at_floor(const auvmpc_model *model,
                                         const auvmpc_autopilot_settings *s, auvmpc_real floor)
{
    auvmpc_real radius;
    if (auvmpc_model_turning_radius(model, floor, &radius) == AUVMPC_STATUS_OK &&
        radius < s->turning_radius_max) {
        return radius * floor;
    }
    return s->turning_radius_max * floor;
}

/* The scheduler's turn_speed_loss k from the model's steady full-rudder turn: 1 - ratio = k U^2
 * at U the geometric mean of the floor @p floor and the steady speed of full thrust (the range
 * the plans fly in); @p given (the caller's value) when the caller set one or the model's turn
 * does not settle there. */
static auvmpc_real turn_speed_loss(const auvmpc_model *model, auvmpc_real floor, auvmpc_real given)
{
    auvmpc_real top, speed, radius, ratio;
    if (given > AUVMPC_R(0.0) ||
        auvmpc_model_steady_surge_speed(model, model->p.F_T_max, &top) != AUVMPC_STATUS_OK) {
        return given;
    }
    speed = AUVMPC_SQRT(floor * top);
    if (!(speed > AUVMPC_R(0.0)) || speed > AUVMPC_MODEL_TURN_SPEED_MAX ||
        auvmpc_model_turning_circle(model, speed, &radius, &ratio) != AUVMPC_STATUS_OK ||
        !(ratio > AUVMPC_R(0.0)) || !(ratio < AUVMPC_R(1.0))) {
        return given;
    }
    return auvmpc_clamp((AUVMPC_R(1.0) - ratio) / (speed * speed), AUVMPC_R(0.0), AUVMPC_R(1.0));
}

/* The model's turning radius at AUVMPC_AUTOPILOT_RADIUS_SPEEDS speeds from the floor @p floor
 * to the steady speed of full thrust (auvmpc_autopilot_adapted.radius): where the model's
 * turn does not settle at a speed, R_max floor / U stands in (the 1 / U law that defines the
 * floor). Left 0 (not derived) when the top speed is not above the floor. */
static void radius_table(const auvmpc_model *model, const auvmpc_autopilot_settings *s,
                         auvmpc_real floor, auvmpc_autopilot_adapted *a)
{
    auvmpc_real top, ratio, speed, radius;
    int k;
    if (auvmpc_model_steady_surge_speed(model, model->p.F_T_max, &top) != AUVMPC_STATUS_OK ||
        top > AUVMPC_MODEL_TURN_SPEED_MAX || !(top > floor)) {
        return;
    }
    ratio = AUVMPC_EXP(AUVMPC_LOG(top / floor) /
                       ((auvmpc_real)AUVMPC_AUTOPILOT_RADIUS_SPEEDS - AUVMPC_R(1.0)));
    speed = floor;
    for (k = 0; k < AUVMPC_AUTOPILOT_RADIUS_SPEEDS; ++k) {
        if (k == AUVMPC_AUTOPILOT_RADIUS_SPEEDS - 1) {
            speed = top;
        }
        if (auvmpc_model_turning_radius(model, speed, &radius) != AUVMPC_STATUS_OK) {
            radius = s->turning_radius_max * floor / speed;
        }
        a->radius_speed[k] = speed;
        a->radius[k] = radius;
        speed *= ratio;
    }
}

/* The guidance's and the scheduler's settings in use, from the caller's (auvmpc_autopilot_adapted);
 * the lookahead for the latest plan's speed and the S-curve angle for its surplus time follow (a
 * plan may already exist: update_settings, whose new extension_angle_max must bound the angle
 * flown from now on, not from the next plan on). */
static void derive(auvmpc_autopilot *ap, const auvmpc_model *model)
{
    const auvmpc_autopilot_settings *s = &ap->settings;
    auvmpc_autopilot_adapted *a = &ap->adapted;
    a->guidance = s->guidance;
    a->schedule = s->schedule;
    /* The scheduler is called once per control period (schedule.h, step_period). */
    a->schedule.step_period = s->solver.sampling_time;
    a->steering_speed = steering_speed(model, s);
    if (a->steering_speed > AUVMPC_R(0.0)) {
        a->schedule.min_surge_speed = a->steering_speed;
        if (s->lookahead_turning_radii > AUVMPC_R(0.0)) {
            radius_table(model, s, a->steering_speed, a);
        }
        /* R U at the floor (a value of the caller's own is kept) */
        if (!(s->schedule.turn_radius_speed > AUVMPC_R(0.0))) {
            a->schedule.turn_radius_speed = radius_speed_at_floor(model, s, a->steering_speed);
            a->schedule.turn_speed_loss = turn_speed_loss(model, a->steering_speed,
                                                          s->schedule.turn_speed_loss);
        }
    }
    /* the LOS the plans' path distance assumes is the guidance's */
    if (s->schedule.path_lookahead > AUVMPC_R(0.0)) {
        a->schedule.path_lookahead_far_ratio = s->guidance.lookahead_far_ratio;
    }
    auvmpc_autopilot_adapt_lookahead(ap);
    auvmpc_autopilot_plan_extension(ap);
}

auvmpc_status auvmpc_autopilot_init(auvmpc_autopilot *autopilot, const auvmpc_model *model,
                                    const auvmpc_autopilot_settings *settings,
                                    const auvmpc_guidance_waypoint waypoints[], int count)
{
    /* Built in the caller's object only once everything validated: a failed init must leave
     * it untouched, and the struct is too large to stage on a microcontroller's stack. */
    auvmpc_guidance_manager manager;
    auvmpc_schedule scheduler;
    auvmpc_estimator estimator;
    auvmpc_status status;
    if (autopilot == NULL || settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    /* A model that auvmpc_model_init never made (e.g. parameters copied into a zeroed struct)
     * is refused before anything else. */
    status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* defined padding (see auvmpc_model_init) */
    memset(&manager, 0, sizeof manager);
    memset(&scheduler, 0, sizeof scheduler);
    memset(&estimator, 0, sizeof estimator);
    status = auvmpc_autopilot_settings_validate(settings, NULL);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_model_params_validate(&model->p, NULL);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_guidance_manager_init(&manager, waypoints, count,
                                              settings->acceptance_radius);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_estimator_init(&estimator, &settings->estimator);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_init(&scheduler);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_cgmres_init(&autopilot->solver, model, &settings->solver);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* the model: auvmpc_cgmres_init copied it into autopilot->solver.model */
    autopilot->settings = *settings;
    autopilot->manager = manager;
    autopilot->scheduler = scheduler;
    autopilot->estimator = estimator;
    /* validated with the settings above: cannot fail */
    (void)auvmpc_navigation_init(&autopilot->navigation, &settings->navigation);
    memset(&autopilot->adapted, 0, sizeof autopilot->adapted);
    autopilot->adapted.extension_side = 1;
    derive(autopilot, model);
    memset(&autopilot->step, 0, sizeof autopilot->step);
    memset(&autopilot->solver_output, 0, sizeof autopilot->solver_output);
    memset(autopilot->estimate, 0, sizeof autopilot->estimate);
    autopilot->last_time = AUVMPC_R(0.0);
    autopilot->steps = 0;
    autopilot->started = 0;
    autopilot->magic = AUTOPILOT_MAGIC;
    return AUVMPC_STATUS_OK;
}

/* The first autopilot-level field that cannot change in flight and that @p next changes. */
static int fixed_field_changed(const auvmpc_autopilot_settings *now,
                               const auvmpc_autopilot_settings *next)
{
    if (!(next->acceptance_radius <= now->acceptance_radius &&
          next->acceptance_radius >= now->acceptance_radius)) {
        return AUVMPC_FIELD_GUIDANCE_ACCEPTANCE_RADIUS;
    }
    if (next->navigation.enabled != now->navigation.enabled) {
        return AUVMPC_FIELD_NAVIGATION_ENABLED;
    }
    return AUVMPC_FIELD_NONE;
}

auvmpc_status auvmpc_autopilot_update_settings(auvmpc_autopilot *autopilot,
                                               const auvmpc_autopilot_settings *settings,
                                               auvmpc_status_detail *detail)
{
    auvmpc_status status = auvmpc_autopilot_check(autopilot);
    int fixed;
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_autopilot_settings_validate(settings, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    fixed = fixed_field_changed(&autopilot->settings, settings);
    if (fixed != AUVMPC_FIELD_NONE) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN, fixed,
                             AUVMPC_RULE_FIXED_AFTER_INIT, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    /* the last check that can refuse (the solver's time grid); nothing changed before it */
    status = auvmpc_cgmres_update_settings(&autopilot->solver, &settings->solver, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    autopilot->settings = *settings;
    autopilot->navigation.settings = settings->navigation;
    autopilot->estimator.time_constant = settings->estimator.time_constant;
    derive(autopilot, &autopilot->solver.model);
    return auvmpc_accept(detail);
}
