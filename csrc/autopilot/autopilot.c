#include "auvmpc/autopilot.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "autopilot_internal.h"
#include "../solver/cgmres_internal.h"
#include "../navigation/estimator_internal.h"
#include "../guidance/guidance_internal.h"
#include "../navigation/navigation_internal.h"
#include "../schedule/schedule_internal.h"
#include "../core/core_internal.h"

#define AUTOPILOT_MAGIC 0x4155544fu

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
        /* R U at the floor, where R is turning_radius_max by the floor's definition (a value
         * of the caller's own is kept) */
        if (!(settings->schedule.turn_radius_speed > AUVMPC_R(0.0))) {
            autopilot->settings.schedule.turn_radius_speed =
                settings->turning_radius_max * autopilot->steering_speed;
        }
    }
    /* the LOS the plans' path distance assumes is the guidance's */
    if (settings->schedule.path_lookahead > AUVMPC_R(0.0)) {
        autopilot->settings.schedule.path_lookahead_far_ratio =
            settings->guidance.lookahead_far_ratio;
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

/* The NMPC update, with its start-up at the first step. Out of line (as guide()), so that
 * the solver's output record is on the stack only during the solver's own call chain. */
static AUVMPC_NOINLINE auvmpc_status run_solver(auvmpc_autopilot *ap, auvmpc_real t,
                                                const auvmpc_real x[],
                                const auvmpc_cgmres_reference *ref, auvmpc_autopilot_output *out)
{
    auvmpc_cgmres_output *so = &ap->solver_output;
    auvmpc_real *z = ap->solver_state;
    auvmpc_status status;
    auvmpc_autopilot_solver_state(ap, x, z);
    auvmpc_autopilot_rudder_weights(ap, z);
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
    auvmpc_autopilot_current_estimate(ap, out->current);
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
    auvmpc_autopilot_adapt_lookahead(ap);
    ref.surge_speed = ap->scheduler.plan.surge_speed;
    ref.thrust = ap->scheduler.plan.thrust;
    ref.heading = auvmpc_autopilot_crab_heading(ap, measurement->state, g.chi_d, g.psi_d);
    auvmpc_autopilot_solver_state(ap, measurement->state, ap->solver_state);
    auvmpc_autopilot_rudder_weights(ap, ap->solver_state);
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
    auvmpc_autopilot_adapt_lookahead(ap);
    auvmpc_autopilot_plan_extension(ap);
    auvmpc_autopilot_apply_extension(ap, out);
    out->psi_d = auvmpc_autopilot_crab_heading(ap, ap->estimate, out->chi_d, out->psi_d);
    out->schedule_updated = updated;
    out->schedule_feasible = ap->scheduler.plan.feasible;
    ref.surge_speed = ap->scheduler.plan.surge_speed;
    ref.thrust = ap->scheduler.plan.thrust;
    ref.heading = out->psi_d; /* the guidance's (fill_guidance), S-curve and crab applied */
    out->surge_speed_d = ref.surge_speed;
    out->thrust_nominal = ref.thrust;
    (void)run_solver(ap, t, ap->estimate, &ref, out);
    auvmpc_autopilot_observe_surge(ap, t, out);
    return combined_status(out);
}
