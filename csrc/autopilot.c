#include "auvmpc/autopilot.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cgmres_internal.h"
#include "estimator_internal.h"
#include "guidance_internal.h"
#include "navigation_internal.h"
#include "schedule_internal.h"
#include "status_internal.h"

#define AUTOPILOT_MAGIC 0x4155544fu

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
     * counts the gentler approach to the path it flies (path_lookahead). */
    if (preset == AUVMPC_PRESET_DEFAULT && law == AUVMPC_GUIDANCE_LOS) {
        s.lookahead_turning_radii = AUVMPC_R(1.5);
        s.schedule.path_lookahead = s.guidance.lookahead;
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
    return auvmpc_accept(detail);
}

/* The slowest speed that still turns on turning_radius_max, or 0 (when that is 0, or when the
 * vehicle cannot turn that tightly): the scheduler's floor on u_d in place of its own. */
static auvmpc_real steering_speed(const auvmpc_model *model, const auvmpc_autopilot_settings *s)
{
    auvmpc_real speed = AUVMPC_R(0.0);
    if (s->turning_radius_max > AUVMPC_R(0.0) &&
        auvmpc_model_min_steering_speed(model, s->turning_radius_max, &speed) ==
            AUVMPC_STATUS_OK &&
        speed > AUVMPC_R(0.0) && speed <= AUVMPC_SCHEDULE_SPEED_MAX) {
        return speed;
    }
    return AUVMPC_R(0.0);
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
    /* The scheduler is called once per control period (schedule.h, step_period). */
    autopilot->settings.schedule.step_period = settings->solver.sampling_time;
    autopilot->steering_speed = steering_speed(model, settings);
    if (autopilot->steering_speed > AUVMPC_R(0.0)) {
        autopilot->settings.schedule.min_surge_speed = autopilot->steering_speed;
    }
    autopilot->manager = manager;
    autopilot->scheduler = scheduler;
    autopilot->estimator = estimator;
    /* validated with the settings above: cannot fail */
    (void)auvmpc_navigation_init(&autopilot->navigation, &settings->navigation);
    memset(autopilot->estimate, 0, sizeof autopilot->estimate);
    memset(&autopilot->solver_output, 0, sizeof autopilot->solver_output);
    autopilot->lookahead_min = settings->guidance.lookahead;
    autopilot->extension_angle = AUVMPC_R(0.0);
    autopilot->extension_side = 1;
    autopilot->last_time = AUVMPC_R(0.0);
    autopilot->steps = 0;
    autopilot->started = 0;
    autopilot->magic = AUTOPILOT_MAGIC;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_autopilot_check(const auvmpc_autopilot *autopilot)
{
    if (autopilot == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return autopilot->magic == AUTOPILOT_MAGIC ? AUVMPC_STATUS_OK
                                               : AUVMPC_STATUS_NOT_INITIALIZED;
}

static int measurement_finite(const auvmpc_autopilot_measurement *m)
{
    return auvmpc_all_finite(m->state, AUVMPC_NX);
}

/* Latest nominal thrust (zero before the first plan) with the rudders centred. Out of line:
 * one copy for the step's two uses. */
static AUVMPC_NOINLINE void safe_command(const auvmpc_autopilot *ap, int thrust_on,
                                         auvmpc_real inputs[3])
{
    const auvmpc_model_params *p = &ap->solver.model.p;
    const auvmpc_real thrust =
        thrust_on && ap->scheduler.has_plan ? ap->scheduler.plan.thrust : AUVMPC_R(0.0);
    inputs[AUVMPC_FT] = auvmpc_clamp(thrust, p->F_T_min, p->F_T_max);
    inputs[AUVMPC_D2] = auvmpc_clamp(AUVMPC_R(0.0), p->delta2_min, p->delta2_max);
    inputs[AUVMPC_D4] = auvmpc_clamp(AUVMPC_R(0.0), p->delta4_min, p->delta4_max);
}

static void clear_output(auvmpc_autopilot_output *out)
{
    memset(out, 0, sizeof *out);
    out->solver_status = (int)AUVMPC_STATUS_OK;
    out->schedule_status = (int)AUVMPC_STATUS_OK;
}

/* The DVL sample, if any; a non-finite one is skipped (the estimator rejects it). */
static void estimate_current(auvmpc_autopilot *ap, auvmpc_real t,
                             const auvmpc_autopilot_measurement *m)
{
    const auvmpc_real dt = t - ap->last_time;
    auvmpc_real ground[2];
    if (ap->settings.navigation.enabled || !m->has_water_velocity || ap->steps == 0 ||
        !(dt > AUVMPC_R(0.0))) {
        return;
    }
    ground[0] = m->state[AUVMPC_U];
    ground[1] = m->state[AUVMPC_V];
    /* The core: the estimator is the autopilot's own, initialised at init. */
    (void)auvmpc_estimator_update_core(&ap->estimator, dt, m->state[AUVMPC_PSI], ground,
                                       m->water_velocity);
}

/* The current estimate of the step: the navigation filter's when it is on, else the DVL
 * low-pass estimator's. */
static void current_estimate(const auvmpc_autopilot *ap, auvmpc_real c[2])
{
    if (ap->settings.navigation.enabled && ap->navigation.started) {
        c[0] = ap->navigation.s[AUVMPC_NAV_CN];
        c[1] = ap->navigation.s[AUVMPC_NAV_CE];
    } else {
        c[0] = ap->estimator.north;
        c[1] = ap->estimator.east;
    }
}

/* 1 if the filter is off or the measurement is within its limits (checked before the step
 * changes anything: beyond them the step is refused with OUT_OF_DOMAIN). */
static int navigation_accepts(const auvmpc_autopilot *ap, const auvmpc_autopilot_measurement *m)
{
    return !ap->settings.navigation.enabled || auvmpc_navigation_state_ok(m->state);
}

/* With the filter on, the state the step works with, into ap->estimate: the filter started at the first accepted step (or after a gap beyond
 * AUVMPC_NAVIGATION_DT_MAX), else predicted over t - last_time with the previous command and
 * corrected with the measurement, and its current copied to the estimator's fields, which the
 * scheduler reads. Out of line: the filter's frames stay off the solver's chain. The cores'
 * preconditions: the filter is ours, initialised with the validated settings; the measurement
 * passed navigation_accepts; a water track out of range is left out. */
static AUVMPC_NOINLINE void navigate(auvmpc_autopilot *ap, auvmpc_real t,
                                     const auvmpc_autopilot_measurement *m)
{
    auvmpc_navigation *f = &ap->navigation;
    const auvmpc_real dt = t - ap->last_time;
    const auvmpc_real *water;
    auvmpc_real c[2];
    water = m->has_water_velocity && auvmpc_navigation_velocity_ok(m->water_velocity)
                ? m->water_velocity : NULL;
    if (ap->steps == 0 || !f->started || !(dt <= AUVMPC_NAVIGATION_DT_MAX)) {
        auvmpc_navigation_start_core(f, m->state, water);
    } else {
        /* the command the previous step issued (the solver's output record keeps it) */
        if (dt > AUVMPC_R(0.0) && auvmpc_navigation_predict_core(f, &ap->solver.model,
                                                                 ap->solver_output.inputs,
                                                                 dt) != AUVMPC_STATUS_OK) {
            auvmpc_navigation_start_core(f, m->state, water);
        }
        auvmpc_navigation_correct_state_core(f, m->state, water);
    }
    auvmpc_navigation_estimate_core(f, ap->estimate, c);
    ap->estimator.north = c[0];
    ap->estimator.east = c[1];
    ap->estimator.samples = auvmpc_saturating_increment(ap->estimator.samples);
}

static void fill_guidance(const auvmpc_guidance_output *g, auvmpc_autopilot_output *out)
{
    out->psi_d = g->ref.psi_d;
    out->chi_d = g->ref.chi_d;
    out->cross_track = g->ref.leg.cross;
    out->along_track = g->ref.leg.along;
    out->active_waypoint = g->active;
    out->switched = g->switched;
    out->missed = g->missed;
    out->complete = g->complete;
}

/* The state the NMPC predicts from: the measured one, with the body velocities through the
 * water when the settings ask for them: nu_r = nu - R(psi)^T c (Fossen 2011, Sec. 10.3), the
 * current rotated into the body frame. */
static void solver_state(auvmpc_autopilot *ap, const auvmpc_real x[AUVMPC_NX],
                         auvmpc_real z[AUVMPC_NX])
{
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        z[i] = x[i];
    }
    if (ap->settings.water_relative) {
        auvmpc_real c[2];
        const auvmpc_real cp = AUVMPC_COS(x[AUVMPC_PSI]), sp = AUVMPC_SIN(x[AUVMPC_PSI]);
        current_estimate(ap, c);
        z[AUVMPC_U] -= c[0] * cp + c[1] * sp;
        z[AUVMPC_V] -= -c[0] * sp + c[1] * cp;
    }
}

/* The NMPC's rudder weights for the speed it flies at (rudder_weight_speed): the given ones
 * times (U / U_ref)^2. Only the weights of the objective change; the solver's scaling, a
 * change of variables fixed at init, stays valid for any positive weight. */
static void schedule_rudder_weights(auvmpc_autopilot *ap, const auvmpc_real z[AUVMPC_NX])
{
    const auvmpc_real ref = ap->settings.rudder_weight_speed;
    auvmpc_real ratio;
    if (!(ref > AUVMPC_R(0.0))) {
        return;
    }
    ratio = AUVMPC_FABS(z[AUVMPC_U]) / ref;
    ratio = auvmpc_clamp(ratio, AUVMPC_R(0.1), AUVMPC_R(10.0));
    ap->solver.settings.weights.rudder[0] = ap->settings.solver.weights.rudder[0] * ratio * ratio;
    ap->solver.settings.weights.rudder[1] = ap->settings.solver.weights.rudder[1] * ratio * ratio;
}

/* The NMPC update, with its start-up at the first step. Out of line (as guide()), so that
 * the solver's output record is on the stack only during the solver's own call chain. */
static AUVMPC_NOINLINE auvmpc_status run_solver(auvmpc_autopilot *ap, auvmpc_real t,
                                                const auvmpc_real x[],
                                const auvmpc_cgmres_reference *ref, auvmpc_autopilot_output *out)
{
    auvmpc_cgmres_output *so = &ap->solver_output;
    auvmpc_real *z = ap->solver_state;
    auvmpc_status status;
    solver_state(ap, x, z);
    schedule_rudder_weights(ap, z);
    if (!ap->started) {
        (void)auvmpc_cgmres_start(&ap->solver, t, z, ref, so);
        ap->started = 1;
    }
    /* The core: the solver is initialised (init) and started (above: auvmpc_cgmres_start
     * refuses only what auvmpc_cgmres_ocp_check_call refuses, and that holds here), t and x
     * are finite (checked by the step), the reference's values are finite (a plan is accepted
     * only finite, the heading comes from the guidance's wrap), the output is ours. */
    status = auvmpc_cgmres_update_core(&ap->solver, t, z, ref, so);
    out->inputs[0] = so->inputs[0];
    out->inputs[1] = so->inputs[1];
    out->inputs[2] = so->inputs[2];
    out->residual = so->residual_before;
    out->residual_after = so->residual_after;
    out->gmres_residual = so->gmres_residual;
    out->saturated = so->saturated;
    out->f_evaluations = so->f_evaluations;
    out->solver_status = (int)status;
    return status;
}

/* The waypoint manager and the current estimate of one step; fills the guidance part of the
 * output. Out of line: the manager's output record stays off the solver's call chain. On a
 * status other than OK and MISSION_COMPLETE nothing has changed. */
static AUVMPC_NOINLINE auvmpc_status guide(auvmpc_autopilot *ap, auvmpc_real t,
                                           const auvmpc_autopilot_measurement *measurement,
                                           auvmpc_autopilot_output *out)
{
    auvmpc_guidance_output g;
    auvmpc_status status;
    const int filtered = ap->settings.navigation.enabled;
    int i;
    /* The filter's estimate is inside its limits, which are inside the manager's domain: with
     * the filter on, the manager below cannot refuse it. With it off the measurement is the
     * state, copied only once the manager has accepted it (a refused step changes nothing). */
    if (filtered) {
        navigate(ap, t, measurement);
    }
    /* The core: the manager and the settings were validated at init, t and the state are
     * finite (auvmpc_autopilot_step checked them), g is ours. */
    status = auvmpc_guidance_manager_step_core(&ap->manager, &ap->settings.guidance, t,
                                               filtered ? ap->estimate : measurement->state,
                                               &g);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_MISSION_COMPLETE) {
        return status; /* nothing changed: the manager rejects before it writes */
    }
    if (!filtered) {
        for (i = 0; i < AUVMPC_NX; ++i) {
            ap->estimate[i] = measurement->state[i];
        }
    }
    estimate_current(ap, t, measurement);
    clear_output(out);
    fill_guidance(&g, out);
    current_estimate(ap, out->current);
    for (i = 0; i < AUVMPC_NX; ++i) {
        out->state_estimate[i] = ap->estimate[i];
    }
    ap->last_time = t;
    ++ap->steps;
    return status;
}

/* The scheduler's step by its core (schedule_internal.h): the model, the scheduler, the
 * manager and the estimator are the autopilot's own, initialised at init; t and the state are
 * finite and the position in range (checked by the caller and the guidance). The settings were
 * validated at init before step_period was set to the control period: the one rule that can
 * fail since, step_period <= period, is checked here with auvmpc_schedule_settings_validate's
 * status (OUT_OF_DOMAIN), as auvmpc_schedule_step would refuse. Out of line: one copy for
 * start and step, and its frame is off the solver's chain. */
static AUVMPC_NOINLINE auvmpc_status schedule(auvmpc_autopilot *ap, auvmpc_real t,
                                              const auvmpc_real x[], int *updated)
{
    const auvmpc_schedule_settings *s = &ap->settings.schedule;
    if (!(s->step_period <= s->period)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return auvmpc_schedule_step_core(&ap->scheduler, &ap->solver.model, s, &ap->manager, t, x,
                                     &ap->estimator, updated);
}

/* The LOS lookahead for the latest plan's speed (lookahead_turning_radii): k R(u_d) with
 * R(u) = R_max U_floor / u, never below Delta_0 nor evaluated below the floor. The scheduler's
 * path distance assumes the same lookahead. */
static void adapt_lookahead(auvmpc_autopilot *ap)
{
    const auvmpc_autopilot_settings *s = &ap->settings;
    const auvmpc_real floor = ap->steering_speed; /* its turning radius: turning_radius_max */
    auvmpc_real speed, lookahead;
    if (!(s->lookahead_turning_radii > AUVMPC_R(0.0)) || !(floor > AUVMPC_R(0.0)) ||
        !ap->scheduler.has_plan) {
        return;
    }
    speed = ap->scheduler.plan.surge_speed > floor ? ap->scheduler.plan.surge_speed : floor;
    lookahead = s->lookahead_turning_radii * s->turning_radius_max * floor / speed;
    if (lookahead < ap->lookahead_min) {
        lookahead = ap->lookahead_min;
    }
    ap->settings.guidance.lookahead = lookahead;
    if (s->schedule.path_lookahead > AUVMPC_R(0.0)) {
        ap->settings.schedule.path_lookahead = lookahead;
    }
}

/* Half-width of the S-curve, m: half the acceptance radius, so that a vehicle arriving on
 * either side of the path still enters the circle. */
static auvmpc_real extension_half_width(const auvmpc_autopilot *ap)
{
    return AUVMPC_R(0.5) * ap->settings.acceptance_radius;
}

/* The S-curve angle for the latest plan (extension_angle_max): cos(theta) = distance /
 * covered when even the floor speed covers more than the distance left, else 0; none within
 * four half-widths of the circle, so that the vehicle is back on the path when it gets there. */
static void plan_extension(auvmpc_autopilot *ap)
{
    const auvmpc_schedule_plan *plan = &ap->scheduler.plan;
    const auvmpc_real limit = ap->settings.extension_angle_max;
    auvmpc_real ratio;
    if (!(limit > AUVMPC_R(0.0)) || !ap->scheduler.has_plan ||
        plan->reason != AUVMPC_SCHEDULE_TOO_EARLY || !(plan->covered > AUVMPC_R(0.0)) ||
        plan->distance < AUVMPC_R(4.0) * extension_half_width(ap)) {
        ap->extension_angle = AUVMPC_R(0.0);
        return;
    }
    ratio = auvmpc_clamp(plan->distance / plan->covered, AUVMPC_COS(limit), AUVMPC_R(1.0));
    ap->extension_angle = AUVMPC_ATAN2(AUVMPC_SQRT(AUVMPC_R(1.0) - ratio * ratio), ratio);
}

/* The S-curve on this step's reference: the side flips once the cross-track error reaches
 * the half-width on it (positive e: starboard of the path, where a course
 * chi_d + theta leads); the course and the heading turn by the angle together. */
static void apply_extension(auvmpc_autopilot *ap, auvmpc_autopilot_output *out)
{
    const auvmpc_real half_width = extension_half_width(ap);
    const auvmpc_real theta = ap->extension_angle;
    if (!(theta > AUVMPC_R(0.0))) {
        return;
    }
    if (ap->extension_side > 0 && out->cross_track >= half_width) {
        ap->extension_side = -1;
    } else if (ap->extension_side < 0 && out->cross_track <= -half_width) {
        ap->extension_side = 1;
    }
    {
        const auvmpc_real turn = ap->extension_side > 0 ? theta : -theta;
        out->chi_d = auvmpc_wrap_pi(out->chi_d + turn);
        out->psi_d = auvmpc_wrap_pi(out->psi_d + turn);
        out->extension_angle = theta;
    }
}

/* The scheduler's feedback on the surge model: this step's command and the speed it was
 * issued at (through the water when the NMPC sees it so, over ground otherwise). */
static void observe_surge(auvmpc_autopilot *ap, auvmpc_real t, const auvmpc_autopilot_output *out)
{
    const auvmpc_real *z = ap->solver_state;
    const auvmpc_real u = auvmpc_clamp(z[AUVMPC_U], -AUVMPC_SCHEDULE_SPEED_MAX,
                                       AUVMPC_SCHEDULE_SPEED_MAX);
    /* The core: scheduler, model and settings the autopilot's own, validated at init; the
     * state finite (checked by the step), the command inside the bounds (the solver's). */
    auvmpc_schedule_observe_core(&ap->scheduler, &ap->solver.model, &ap->settings.schedule, t, u,
                                 z[AUVMPC_R], out->inputs[AUVMPC_FT]);
}

static auvmpc_status combined_status(const auvmpc_autopilot_output *out)
{
    const auvmpc_status solver = (auvmpc_status)out->solver_status;
    if (solver == AUVMPC_STATUS_RECOVERED || solver == AUVMPC_STATUS_DIVERGED) {
        return solver;
    }
    if (out->schedule_status == (int)AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        return AUVMPC_STATUS_SCHEDULE_INFEASIBLE;
    }
    return solver;
}

/* Out of line: one copy for auvmpc_autopilot_start and _step. */
static AUVMPC_NOINLINE auvmpc_status step_arguments(const auvmpc_autopilot *ap, auvmpc_real t,
                                                    const auvmpc_autopilot_measurement *m)
{
    auvmpc_status status;
    if (m == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_autopilot_check(ap);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (m->has_water_velocity != 0 && m->has_water_velocity != 1) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(t)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (ap->steps > 0 && t < ap->last_time) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_autopilot_start(auvmpc_autopilot *autopilot, auvmpc_real t,
                                     const auvmpc_autopilot_measurement *measurement)
{
    auvmpc_autopilot *ap = autopilot;
    auvmpc_guidance_ref g;
    auvmpc_cgmres_reference ref;
    auvmpc_status status = step_arguments(ap, t, measurement);
    int updated = 0;
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (ap->started || ap->manager.complete) {
        return AUVMPC_STATUS_OK; /* nothing left to do ahead of the loop */
    }
    if (!measurement_finite(measurement)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    /* The core: settings and mission validated at init, the state finite (checked above). */
    status = auvmpc_guidance_compute_core(&ap->settings.guidance,
                                          &ap->manager.waypoints[ap->manager.active - 1],
                                          &ap->manager.waypoints[ap->manager.active],
                                          measurement->state, &g);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = schedule(ap, t, measurement->state, &updated);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        return status;
    }
    adapt_lookahead(ap);
    ref.surge_speed = ap->scheduler.plan.surge_speed;
    ref.thrust = ap->scheduler.plan.thrust;
    ref.heading = g.psi_d;
    solver_state(ap, measurement->state, ap->solver_state);
    schedule_rudder_weights(ap, ap->solver_state);
    (void)auvmpc_cgmres_start(&ap->solver, t, ap->solver_state, &ref, NULL);
    ap->started = 1;
    return status;
}

auvmpc_status auvmpc_autopilot_step(auvmpc_autopilot *autopilot, auvmpc_real t,
                                    const auvmpc_autopilot_measurement *measurement,
                                    auvmpc_autopilot_output *output)
{
    /* The output is written in place once the call can no longer be rejected: a copy staged
     * on the stack would cost a microcontroller 100 bytes of its budget. */
    auvmpc_autopilot *ap = autopilot;
    auvmpc_autopilot_output *out = output;
    auvmpc_cgmres_reference ref;
    auvmpc_status status = step_arguments(ap, t, measurement);
    int updated = 0;
    if (status == AUVMPC_STATUS_OK && output == NULL) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_OK && !measurement_finite(measurement)) {
        status = AUVMPC_STATUS_NON_FINITE;
    }
    if (status == AUVMPC_STATUS_OK && !navigation_accepts(ap, measurement)) {
        status = AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* A non-finite time is refused like a non-finite measurement: with the safe command. */
    if (status == AUVMPC_STATUS_NON_FINITE && output != NULL) {
        clear_output(out);
        safe_command(ap, 1, out->inputs);
        out->active_waypoint = ap->manager.active;
        out->complete = ap->manager.complete;
        out->thrust_nominal = out->inputs[AUVMPC_FT];
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = guide(ap, t, measurement, out);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_MISSION_COMPLETE) {
        return status;
    }
    if (status == AUVMPC_STATUS_MISSION_COMPLETE) {
        safe_command(ap, 0, out->inputs);
        out->surge_speed_d = ap->scheduler.plan.surge_speed;
        return AUVMPC_STATUS_MISSION_COMPLETE;
    }
    out->schedule_status = (int)schedule(ap, t, ap->estimate, &updated);
    adapt_lookahead(ap);
    plan_extension(ap);
    apply_extension(ap, out);
    out->schedule_updated = updated;
    out->schedule_feasible = ap->scheduler.plan.feasible;
    ref.surge_speed = ap->scheduler.plan.surge_speed;
    ref.thrust = ap->scheduler.plan.thrust;
    ref.heading = out->psi_d; /* g.ref.psi_d, copied by fill_guidance */
    out->surge_speed_d = ref.surge_speed;
    out->thrust_nominal = ref.thrust;
    (void)run_solver(ap, t, ap->estimate, &ref, out);
    observe_surge(ap, t, out);
    return combined_status(out);
}
