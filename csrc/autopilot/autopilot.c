/* The autopilot's step as its phases (estimate -> guide -> plan -> shape the reference ->
 * solve -> report), each a function over the autopilot and its step context (ap->step), and
 * start, the first step's start-up ahead of the loop. The measurement is checked once, at the
 * door; past it no phase can refuse the step. */
#include "auvmpc/autopilot.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "autopilot_internal.h"
#include "../core/core_internal.h"
#include "../guidance/guidance_internal.h"
#include "../navigation/estimator_internal.h"
#include "../navigation/navigation_internal.h"
#include "../schedule/schedule_internal.h"
#include "../solver/cgmres_internal.h"

/* Every call of the step and of update_settings starts here. */
auvmpc_status auvmpc_autopilot_check(const auvmpc_autopilot *autopilot)
{
    if (autopilot == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return autopilot->magic == AUTOPILOT_MAGIC ? AUVMPC_STATUS_OK
                                               : AUVMPC_STATUS_NOT_INITIALIZED;
}

/* ---- the door: the measurement, checked once --------------------------------------------- */

/* The time of a step, on a checked autopilot: NON_FINITE (not finite), OUT_OF_DOMAIN (going
 * back). */
static auvmpc_status door_time(const auvmpc_autopilot *ap, auvmpc_real t)
{
    if (!AUVMPC_ISFINITE(t)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    return ap->steps > 0 && t < ap->last_time ? AUVMPC_STATUS_OUT_OF_DOMAIN : AUVMPC_STATUS_OK;
}

/* The arguments of start and step and the measurement: INVALID_ARGUMENT, NOT_INITIALIZED,
 * NON_FINITE (time or state), OUT_OF_DOMAIN (time going back; a state beyond the navigation
 * filter's limits with the filter on, beyond the guidance's domain with it off). Past it the
 * step cannot be refused: the filter's estimate stays inside its limits, which lie inside the
 * guidance's domain. Out of line: one copy for start and step. */
static AUVMPC_NOINLINE auvmpc_status door(const auvmpc_autopilot *ap, auvmpc_real t,
                                          const auvmpc_autopilot_measurement *m)
{
    auvmpc_status status = m == NULL ? AUVMPC_STATUS_INVALID_ARGUMENT : auvmpc_autopilot_check(ap);
    if (status == AUVMPC_STATUS_OK && m->has_water_velocity != 0 && m->has_water_velocity != 1) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_OK) {
        status = door_time(ap, t);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (!auvmpc_all_finite(m->state, AUVMPC_NX)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (ap->settings.navigation.enabled ? !auvmpc_navigation_state_ok(m->state)
                                        : !auvmpc_guidance_state_in_domain(m->state)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

/* The door of raw readings (auvmpc_autopilot_step_sensors): the filter must be on, and the
 * readings pass the checks of auvmpc_navigation_correct_sensors. */
static auvmpc_status door_sensors(const auvmpc_autopilot *ap, auvmpc_real t,
                                  const auvmpc_navigation_sensors *sensors)
{
    auvmpc_status status = sensors == NULL ? AUVMPC_STATUS_INVALID_ARGUMENT
                                           : auvmpc_autopilot_check(ap);
    if (status == AUVMPC_STATUS_OK && !ap->settings.navigation.enabled) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_OK) {
        status = door_time(ap, t);
    }
    return status == AUVMPC_STATUS_OK ? auvmpc_navigation_sensors_status(sensors) : status;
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

/* ---- phase 1: estimate --------------------------------------------------------------------- */

/* The navigation filter, into ap->estimate: started at the first step (or after a gap beyond
 * AUVMPC_NAVIGATION_DT_MAX), else predicted over t - last_time with the previous command and
 * corrected with the measurement. Out of line: the filter's frames stay off the solver's
 * chain. The cores' preconditions: the filter is ours, initialised with the validated
 * settings; the measurement passed the door; a water track out of range is left out. */
static AUVMPC_NOINLINE void navigate(auvmpc_autopilot *ap, auvmpc_real t,
                                     const auvmpc_autopilot_measurement *m)
{
    auvmpc_navigation *f = &ap->navigation;
    const auvmpc_real dt = t - ap->last_time;
    const auvmpc_real *water;
    water = m->has_water_velocity && auvmpc_navigation_velocity_ok(m->water_velocity)
                ? m->water_velocity : NULL;
    if (ap->steps == 0 || !f->started || !(dt <= AUVMPC_NAVIGATION_DT_MAX)) {
        auvmpc_navigation_start_core(f, m->state, water);
    } else {
        /* the command the previous step issued (the solver's report keeps it) */
        if (dt > AUVMPC_R(0.0) && auvmpc_navigation_predict_core(f, &ap->solver.model,
                                                                 ap->solver_output.inputs,
                                                                 dt) != AUVMPC_STATUS_OK) {
            auvmpc_navigation_start_core(f, m->state, water);
        }
        auvmpc_navigation_correct_state_core(f, m->state, water);
    }
    auvmpc_navigation_estimate_core(f, ap->estimate, ap->step.current);
    ap->step.has_current = 1;
}

/* The filter's state at a start from raw readings: the fix, else the position the filter
 * holds, else (the first step) the mission's first waypoint, the launch point, within the
 * filter's limits; the compass, the bottom track (else at rest), the gyro. */
static void sensors_start_state(const auvmpc_autopilot *ap, const auvmpc_navigation_sensors *s,
                                auvmpc_real x0[AUVMPC_NX])
{
    const auvmpc_real limit = AUVMPC_NAVIGATION_POSITION_MAX;
    const auvmpc_guidance_waypoint *launch = &ap->manager.waypoints[0];
    if (s->position_valid) {
        x0[AUVMPC_X] = s->position[0];
        x0[AUVMPC_Y] = s->position[1];
    } else if (ap->navigation.started) {
        x0[AUVMPC_X] = ap->navigation.s[AUVMPC_NAV_X];
        x0[AUVMPC_Y] = ap->navigation.s[AUVMPC_NAV_Y];
    } else {
        x0[AUVMPC_X] = auvmpc_clamp(launch->x, -limit, limit);
        x0[AUVMPC_Y] = auvmpc_clamp(launch->y, -limit, limit);
    }
    x0[AUVMPC_PSI] = s->heading;
    x0[AUVMPC_U] = s->bottom_valid ? s->bottom_velocity[0] : AUVMPC_R(0.0);
    x0[AUVMPC_V] = s->bottom_valid ? s->bottom_velocity[1] : AUVMPC_R(0.0);
    x0[AUVMPC_R] = s->yaw_rate;
}

/* The navigation filter on raw readings, into ap->estimate: started from them at the first
 * step (or after a gap), else predicted with the previous command and corrected with every
 * valid reading. Preconditions as navigate(); the readings passed the door. */
static AUVMPC_NOINLINE void navigate_sensors(auvmpc_autopilot *ap, auvmpc_real t,
                                             const auvmpc_navigation_sensors *s)
{
    auvmpc_navigation *f = &ap->navigation;
    const auvmpc_real dt = t - ap->last_time;
    const auvmpc_real *water = s->water_valid ? s->water_velocity : NULL;
    int start = ap->steps == 0 || !f->started || !(dt <= AUVMPC_NAVIGATION_DT_MAX);
    if (!start && dt > AUVMPC_R(0.0)) {
        start = auvmpc_navigation_predict_core(f, &ap->solver.model, ap->solver_output.inputs,
                                               dt) != AUVMPC_STATUS_OK;
    }
    if (start) {
        auvmpc_real x0[AUVMPC_NX];
        sensors_start_state(ap, s, x0);
        auvmpc_navigation_start_core(f, x0, water);
    } else {
        auvmpc_navigation_correct_sensors_core(f, s);
    }
    auvmpc_navigation_estimate_core(f, ap->estimate, ap->step.current);
    ap->step.has_current = 1;
}

/* Without the filter: the measurement is the state, and the DVL's water track (if any; a
 * non-finite one is skipped by the estimator) feeds the current's low-pass. */
static void measure(auvmpc_autopilot *ap, auvmpc_real t, const auvmpc_autopilot_measurement *m)
{
    const auvmpc_real dt = t - ap->last_time;
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        ap->estimate[i] = m->state[i];
    }
    if (m->has_water_velocity && ap->steps > 0 && dt > AUVMPC_R(0.0)) {
        auvmpc_real ground[2];
        ground[0] = m->state[AUVMPC_U];
        ground[1] = m->state[AUVMPC_V];
        /* The core: the estimator is the autopilot's own, initialised at init. */
        (void)auvmpc_estimator_update_core(&ap->estimator, dt, m->state[AUVMPC_PSI], ground,
                                           m->water_velocity);
    }
    ap->step.current[0] = ap->estimator.north;
    ap->step.current[1] = ap->estimator.east;
    ap->step.has_current = ap->estimator.samples > 0u;
}

/* The state the step works with (ap->estimate) and the current (ap->step), from the
 * measurement (raw readings: navigate_sensors). */
static void estimate(auvmpc_autopilot *ap, auvmpc_real t, const auvmpc_autopilot_measurement *m)
{
    if (ap->settings.navigation.enabled) {
        navigate(ap, t, m);
    } else {
        measure(ap, t, m);
    }
}

/* ---- phase 2: guide ------------------------------------------------------------------------ */

/* The waypoint manager: switches waypoints, gives the course and heading to the step context
 * and the guidance telemetry to the output. Out of line: the manager's output record stays off
 * the solver's call chain. OK or MISSION_COMPLETE (past the door nothing else). */
static AUVMPC_NOINLINE auvmpc_status guide(auvmpc_autopilot *ap, auvmpc_real t,
                                           auvmpc_autopilot_output *out)
{
    auvmpc_guidance_output g;
    int i;
    /* The core: the manager and the settings were validated at init, t and the state are
     * finite and in the domain (the door, or the filter's limits), g is ours. */
    const auvmpc_status status =
        auvmpc_guidance_manager_step_core(&ap->manager, &ap->adapted.guidance, t, ap->estimate, &g);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_MISSION_COMPLETE) {
        return status; /* not reached past the door; the manager rejects before it writes */
    }
    clear_output(out);
    ap->step.chi_d = g.ref.chi_d;
    ap->step.psi_d = g.ref.psi_d;
    ap->step.cross_track = g.ref.leg.cross;
    auvmpc_autopilot_limit_approach(ap, &g.ref.leg, g.switched);
    out->cross_track = g.ref.leg.cross;
    out->along_track = g.ref.leg.along;
    out->active_waypoint = g.active;
    out->switched = g.switched;
    out->missed = g.missed;
    out->complete = g.complete;
    out->current[0] = ap->step.current[0];
    out->current[1] = ap->step.current[1];
    for (i = 0; i < AUVMPC_NX; ++i) {
        out->state_estimate[i] = ap->estimate[i];
    }
    ap->last_time = t;
    ++ap->steps;
    return status;
}

/* ---- phase 3: plan ------------------------------------------------------------------------- */

/* The scheduler's step by its core (schedule_internal.h): the model, the scheduler, the
 * manager are the autopilot's own, initialised at init; t and the state are finite and the
 * position in range. The derived settings were validated at init but for step_period, the
 * control period: the one rule that can fail, step_period <= period, is checked here with
 * auvmpc_schedule_settings_validate's status (OUT_OF_DOMAIN), as auvmpc_schedule_step would
 * refuse. Out of line: one copy for start and step, and its frame is off the solver's chain. */
static AUVMPC_NOINLINE auvmpc_status schedule(auvmpc_autopilot *ap, auvmpc_real t,
                                              const auvmpc_real x[], int *updated)
{
    const auvmpc_schedule_settings *s = &ap->adapted.schedule;
    if (!(s->step_period <= s->period)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return auvmpc_schedule_step_core(&ap->scheduler, &ap->solver.model, s, &ap->manager, t, x,
                                     ap->step.has_current ? ap->step.current : NULL, updated);
}

/* u_d and F_Tn when due, and what follows from the plan: the LOS lookahead for its speed and
 * the S-curve angle for its surplus time. */
static void plan(auvmpc_autopilot *ap, auvmpc_real t)
{
    ap->step.schedule_updated = 0;
    ap->step.schedule_status = (int)schedule(ap, t, ap->estimate, &ap->step.schedule_updated);
    auvmpc_autopilot_adapt_lookahead(ap);
    auvmpc_autopilot_plan_extension(ap);
}

/* ---- phase 4: shape the reference ---------------------------------------------------------- */

/* What the NMPC tracks: the plan's u_d and F_Tn, and the heading for the course after the
 * S-curve, with the current's crab (crab_from_current) or the guidance's sideslip. */
static void shape_reference(auvmpc_autopilot *ap, const auvmpc_real x[AUVMPC_NX])
{
    auvmpc_autopilot_step_context *c = &ap->step;
    auvmpc_autopilot_apply_extension(ap);
    c->reference.surge_speed = ap->scheduler.plan.surge_speed;
    c->reference.thrust = ap->scheduler.plan.thrust;
    c->reference.heading = auvmpc_autopilot_crab_heading(ap, x, c->chi_d, c->psi_d);
}

/* ---- phase 5: solve ------------------------------------------------------------------------ */

/* The state the NMPC predicts from and its rudder weights for that state's speed. */
static void prepare_solver(auvmpc_autopilot *ap, const auvmpc_real x[AUVMPC_NX])
{
    auvmpc_autopilot_solver_state(ap, x, ap->step.solver_state);
    auvmpc_autopilot_rudder_weights(ap, ap->step.solver_state);
}

/* The NMPC update, with its start-up at the first step. Inlined: a frame of its own would sit
 * on the step's deepest chain, the solver's. */
static AUVMPC_INLINE_ALWAYS auvmpc_status solve(auvmpc_autopilot *ap, auvmpc_real t)
{
    auvmpc_autopilot_step_context *c = &ap->step;
    prepare_solver(ap, ap->estimate);
    if (!ap->started) {
        (void)auvmpc_cgmres_start(&ap->solver, t, c->solver_state, &c->reference,
                                  &ap->solver_output);
        ap->started = 1;
    }
    /* The core: the solver is initialised (init) and started (above: auvmpc_cgmres_start
     * refuses only what auvmpc_cgmres_ocp_check_call refuses, and that holds here), t and x
     * are finite (the door), the reference's values are finite (a plan is accepted only
     * finite, the heading comes from the guidance's wrap), the output is ours. */
    return auvmpc_cgmres_update_core(&ap->solver, t, c->solver_state, &c->reference,
                                     &ap->solver_output);
}

/* ---- phase 6: report ----------------------------------------------------------------------- */

static auvmpc_status combined_status(auvmpc_status solver, int schedule_status)
{
    if (solver == AUVMPC_STATUS_RECOVERED || solver == AUVMPC_STATUS_DIVERGED) {
        return solver;
    }
    if (schedule_status == (int)AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        return AUVMPC_STATUS_SCHEDULE_INFEASIBLE;
    }
    return solver;
}

/* The command and the telemetry of the step, and the scheduler's observation of the command. */
static auvmpc_status report(auvmpc_autopilot *ap, auvmpc_real t, auvmpc_status solver,
                            auvmpc_autopilot_output *out)
{
    const auvmpc_autopilot_step_context *c = &ap->step;
    const auvmpc_cgmres_output *so = &ap->solver_output;
    out->inputs[0] = so->inputs[0];
    out->inputs[1] = so->inputs[1];
    out->inputs[2] = so->inputs[2];
    out->psi_d = c->reference.heading;
    out->chi_d = c->chi_d;
    out->surge_speed_d = c->reference.surge_speed;
    out->thrust_nominal = c->reference.thrust;
    out->extension_angle = ap->adapted.extension_angle;
    out->schedule_updated = c->schedule_updated;
    out->schedule_feasible = ap->scheduler.plan.feasible;
    out->schedule_status = c->schedule_status;
    out->residual = so->residual_before;
    out->residual_after = so->residual_after;
    out->gmres_residual = so->gmres_residual;
    out->saturated = so->saturated;
    out->f_evaluations = so->f_evaluations;
    out->solver_status = (int)solver;
    auvmpc_autopilot_observe_surge(ap, t);
    return combined_status(solver, c->schedule_status);
}

/* ---- start and step ------------------------------------------------------------------------ */

auvmpc_status auvmpc_autopilot_start(auvmpc_autopilot *autopilot, auvmpc_real t,
                                     const auvmpc_autopilot_measurement *measurement)
{
    auvmpc_autopilot *ap = autopilot;
    auvmpc_guidance_ref g;
    const auvmpc_real *x;
    auvmpc_status status = door(ap, t, measurement);
    int updated = 0;
    if (status != AUVMPC_STATUS_OK || ap->started || ap->manager.complete) {
        return status; /* refused, or nothing left to do ahead of the loop */
    }
    x = measurement->state;
    /* No estimate yet: the measurement is the state, and no current is known. */
    ap->step.current[0] = AUVMPC_R(0.0);
    ap->step.current[1] = AUVMPC_R(0.0);
    ap->step.has_current = 0;
    /* The core: settings and mission validated at init, the state checked by the door. */
    status = auvmpc_guidance_compute_core(&ap->adapted.guidance,
                                          &ap->manager.waypoints[ap->manager.active - 1],
                                          &ap->manager.waypoints[ap->manager.active],
                                          x, &g);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = schedule(ap, t, x, &updated);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        return status;
    }
    auvmpc_autopilot_adapt_lookahead(ap);
    /* the reference as a step shapes it (no S-curve yet: its angle comes with the step's plan) */
    ap->step.chi_d = g.chi_d;
    ap->step.psi_d = g.psi_d;
    ap->step.cross_track = g.leg.cross;
    shape_reference(ap, x);
    prepare_solver(ap, x);
    (void)auvmpc_cgmres_start(&ap->solver, t, ap->step.solver_state, &ap->step.reference, NULL);
    ap->started = 1;
    return status;
}

/* The door's status as the step returns it: a refusal as it is, a missing output
 * INVALID_ARGUMENT, and for NON_FINITE the safe command (no state changes); OK when the step
 * goes on. Out of line: one copy for both steps. */
static AUVMPC_NOINLINE auvmpc_status admit(const auvmpc_autopilot *ap, auvmpc_status status,
                                           auvmpc_autopilot_output *out)
{
    if (status == AUVMPC_STATUS_OK && out == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_NON_FINITE && out != NULL) {
        clear_output(out);
        safe_command(ap, 1, out->inputs);
        out->active_waypoint = ap->manager.active;
        out->complete = ap->manager.complete;
        out->thrust_nominal = out->inputs[AUVMPC_FT];
    }
    return status;
}

/* The phases past the estimate. Inlined into each entry: a firmware that calls one of them
 * links one copy, and the step's chain carries no frame of its own for it. */
static AUVMPC_INLINE_ALWAYS auvmpc_status run_phases(auvmpc_autopilot *ap, auvmpc_real t,
                                                     auvmpc_autopilot_output *out)
{
    auvmpc_status status = guide(ap, t, out);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_MISSION_COMPLETE) {
        return status;
    }
    if (status == AUVMPC_STATUS_MISSION_COMPLETE) {
        safe_command(ap, 0, out->inputs);
        out->psi_d = ap->step.psi_d;
        out->chi_d = ap->step.chi_d;
        out->surge_speed_d = ap->scheduler.plan.surge_speed;
        return AUVMPC_STATUS_MISSION_COMPLETE;
    }
    plan(ap, t);
    shape_reference(ap, ap->estimate);
    status = solve(ap, t);
    return report(ap, t, status, out);
}

/* The output is written in place once the call can no longer be refused: a copy staged on the
 * stack would cost a microcontroller 100 bytes of its budget. */
auvmpc_status auvmpc_autopilot_step(auvmpc_autopilot *autopilot, auvmpc_real t,
                                    const auvmpc_autopilot_measurement *measurement,
                                    auvmpc_autopilot_output *output)
{
    const auvmpc_status status = admit(autopilot, door(autopilot, t, measurement), output);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    estimate(autopilot, t, measurement);
    return run_phases(autopilot, t, output);
}

/* Its own entry, so that a firmware that never calls it links none of the raw-sensor path. */
auvmpc_status auvmpc_autopilot_step_sensors(auvmpc_autopilot *autopilot, auvmpc_real t,
                                            const auvmpc_navigation_sensors *sensors,
                                            auvmpc_autopilot_output *output)
{
    const auvmpc_status status =
        admit(autopilot, door_sensors(autopilot, t, sensors), output);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    navigate_sensors(autopilot, t, sensors);
    return run_phases(autopilot, t, output);
}
