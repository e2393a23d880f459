/* The host-side closed loop. POSIX clock_gettime times each step; sim.c is not part of the
 * firmware library. */
#define _POSIX_C_SOURCE 199309L
#include "auvmpc/sim.h"

#include <math.h>
#include <stddef.h>
#include <string.h>
#include <time.h>

#include "../core/core_internal.h"

/* Longest run, in control steps: bounds the loop and keeps int counters safe. */
#define SIM_STEPS_MAX 100000000

static double wall_time_us(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        return 0.0;
    }
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec * 1e-3;
}

auvmpc_status auvmpc_sim_settings_default(auvmpc_sim_settings *settings)
{
    auvmpc_sim_settings c;
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&c, 0, sizeof c);
    c.plant_substeps = 1;
    c.water_velocity = 1;
    c.stop_at_completion = 1;
    *settings = c;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_settings_validate(const auvmpc_sim_settings *settings,
                                           auvmpc_status_detail *detail)
{
    const auvmpc_sim_settings *c = settings;
    auvmpc_status status;
    int i;
    if (c == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_SIM_CURRENT_SPEED, -1, c->current.speed,
                               AUVMPC_RULE_NON_NEGATIVE, AUVMPC_R(0.0), AUVMPC_R(0.0));
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_real(detail, AUVMPC_FIELD_SIM_CURRENT_DIRECTION, -1,
                                   c->current.direction, AUVMPC_RULE_FINITE, AUVMPC_R(0.0),
                                   AUVMPC_R(0.0));
    }
    for (i = 0; i < AUVMPC_NX && status == AUVMPC_STATUS_OK; ++i) {
        status = auvmpc_check_real(detail, AUVMPC_FIELD_SIM_INITIAL_STATE, i,
                                   c->initial_state[i], AUVMPC_RULE_FINITE, AUVMPC_R(0.0),
                                   AUVMPC_R(0.0));
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_real(detail, AUVMPC_FIELD_SIM_START_TIME, -1, c->start_time,
                                   AUVMPC_RULE_FINITE, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_real(detail, AUVMPC_FIELD_SIM_DURATION, -1, c->duration,
                                   AUVMPC_RULE_POSITIVE, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_count(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                                    AUVMPC_FIELD_SIM_PLANT_SUBSTEPS, c->plant_substeps, 1,
                                    AUVMPC_SIM_SUBSTEPS_MAX);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_flag(detail, AUVMPC_FIELD_SIM_WATER_VELOCITY, c->water_velocity);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_flag(detail, AUVMPC_FIELD_SIM_STOP_AT_COMPLETION,
                                   c->stop_at_completion);
    }
    return status == AUVMPC_STATUS_OK ? auvmpc_accept(detail) : status;
}

auvmpc_status auvmpc_sim_steps(const auvmpc_autopilot *autopilot,
                               const auvmpc_sim_settings *settings,
                               int *steps)
{
    auvmpc_real dt, count;
    auvmpc_status status;
    if (autopilot == NULL || settings == NULL || steps == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_autopilot_check(autopilot);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Every refused setting is OUT_OF_DOMAIN here (the detail says which). */
    if (auvmpc_sim_settings_validate(settings, NULL) != AUVMPC_STATUS_OK) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    dt = autopilot->settings.solver.sampling_time;
    count = settings->duration / dt;
    if (!(count < (auvmpc_real)SIM_STEPS_MAX)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* A step starts at every k dt < duration (a relative slack absorbs rounding of the ratio). */
    *steps = (int)(count - count * AUVMPC_EPS * AUVMPC_R(8.0)) + 1;
    return AUVMPC_STATUS_OK;
}

/* What the navigation system reports: the plant's state, and the DVL water track
 * nu - nu_c(body) when configured. */
static void measure(const auvmpc_sim_settings *c, const auvmpc_real x[AUVMPC_NX],
                    auvmpc_autopilot_measurement *m)
{
    const auvmpc_real rel = c->current.direction - x[AUVMPC_PSI];
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        m->state[i] = x[i];
    }
    m->has_water_velocity = c->water_velocity;
    m->water_velocity[0] = x[AUVMPC_U] - c->current.speed * AUVMPC_COS(rel);
    m->water_velocity[1] = x[AUVMPC_V] - c->current.speed * AUVMPC_SIN(rel);
}

static void record(const auvmpc_real x[AUVMPC_NX], auvmpc_real t,
                   const auvmpc_autopilot_output *o, auvmpc_status status, double micros,
                   auvmpc_sim_sample *s)
{
    int i;
    s->t = t;
    for (i = 0; i < AUVMPC_NX; ++i) {
        s->state[i] = x[i];
    }
    for (i = 0; i < AUVMPC_NU; ++i) {
        s->inputs[i] = o->inputs[i];
    }
    s->psi_d = o->psi_d;
    s->chi_d = o->chi_d;
    s->surge_speed_d = o->surge_speed_d;
    s->thrust_nominal = o->thrust_nominal;
    s->cross_track = o->cross_track;
    s->residual = o->residual;
    s->gmres_residual = o->gmres_residual;
    s->current[0] = o->current[0];
    s->current[1] = o->current[1];
    for (i = 0; i < AUVMPC_NX; ++i) {
        s->state_estimate[i] = o->state_estimate[i];
    }
    s->step_time_us = (auvmpc_real)micros;
    s->extension_angle = o->extension_angle;
    s->active_waypoint = o->active_waypoint;
    s->switched = o->switched;
    s->missed = o->missed;
    s->schedule_updated = o->schedule_updated;
    s->schedule_feasible = o->schedule_feasible;
    s->saturated = o->saturated;
    s->f_evaluations = o->f_evaluations;
    s->status = (int)status;
    s->solver_status = o->solver_status;
}

static int command_in_bounds(const auvmpc_model *m, const auvmpc_real in[AUVMPC_NU])
{
    return in[0] >= m->p.F_T_min && in[0] <= m->p.F_T_max && in[1] >= m->p.delta2_min &&
           in[1] <= m->p.delta2_max && in[2] >= m->p.delta4_min && in[2] <= m->p.delta4_max;
}

/* Advances the plant over one control period with the command held, or, in a world, with
 * what the actuators deliver in each sub-step (sim_world.c). */
static auvmpc_status advance_plant(const auvmpc_model *model, const auvmpc_sim_settings *c,
                                   const auvmpc_sim_world_settings *world,
                                   auvmpc_sim_world_state *world_state,
                                   const auvmpc_real in[AUVMPC_NU], auvmpc_real dt,
                                   auvmpc_real x[AUVMPC_NX])
{
    const auvmpc_real h = dt / (auvmpc_real)c->plant_substeps;
    int k;
    for (k = 0; k < c->plant_substeps; ++k) {
        auvmpc_real delivered[AUVMPC_NU];
        const auvmpc_real *applied = in;
        auvmpc_status s;
        if (world != NULL) {
            s = auvmpc_sim_world_actuate(world, world_state, in, h, delivered);
            if (s != AUVMPC_STATUS_OK) {
                return s;
            }
            applied = delivered;
        }
        s = auvmpc_model_plant_rk4_step(model, x, applied, &c->current, h, x);
        if (s != AUVMPC_STATUS_OK) {
            return s;
        }
    }
    return AUVMPC_STATUS_OK;
}

/* The raw sensors of a period as the autopilot's readings (docs/WORLD_AND_CAMPAIGN.md,
 * navigation.filter "builtin"), for its own navigation filter: the DVL's bottom track always,
 * its water track when the run measures it. */
static auvmpc_status sense_raw(const auvmpc_sim_settings *c,
                               const auvmpc_sim_world_settings *world,
                               auvmpc_sim_world_state *world_state, auvmpc_real dt,
                               const auvmpc_real x[AUVMPC_NX],
                               const auvmpc_autopilot_measurement *m,
                               auvmpc_navigation_sensors *r)
{
    auvmpc_sim_raw raw;
    const auvmpc_status status = auvmpc_sim_world_sense(world, world_state, x,
                                                        m->water_velocity, dt, &raw);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    memset(r, 0, sizeof *r);
    r->position[0] = raw.position[0];
    r->position[1] = raw.position[1];
    r->heading = raw.heading;
    r->yaw_rate = raw.yaw_rate;
    r->bottom_velocity[0] = raw.bottom_velocity[0];
    r->bottom_velocity[1] = raw.bottom_velocity[1];
    r->water_velocity[0] = raw.water_velocity[0];
    r->water_velocity[1] = raw.water_velocity[1];
    r->position_valid = raw.position_valid;
    r->bottom_valid = 1;
    r->water_valid = c->water_velocity;
    return AUVMPC_STATUS_OK;
}

/* The closed loop; @p world NULL: the ideal world. */
static auvmpc_status run(auvmpc_autopilot *autopilot, const auvmpc_model *model,
                         const auvmpc_sim_settings *settings,
                         const auvmpc_sim_world_settings *world, auvmpc_sim_sample *samples,
                         int capacity, auvmpc_sim_result *result)
{
    auvmpc_sim_result res;
    auvmpc_sim_world_state world_state;
    auvmpc_real x[AUVMPC_NX];
    auvmpc_real dt;
    auvmpc_status status;
    int steps, k, i;
    if (model == NULL || result == NULL || (samples == NULL && capacity != 0) || capacity < 0) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_sim_steps(autopilot, settings, &steps);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    memset(&world_state, 0, sizeof world_state);
    if (world != NULL) {
        status = auvmpc_sim_world_start(world, &world_state);
        if (status != AUVMPC_STATUS_OK) {
            return status;
        }
        /* Raw sensors are fused by the autopilot's own navigation filter. */
        if (world->raw_sensors && !autopilot->settings.navigation.enabled) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    if (samples != NULL && capacity < steps) {
        return AUVMPC_STATUS_BUFFER_TOO_SMALL;
    }
    memset(&res, 0, sizeof res);
    dt = autopilot->settings.solver.sampling_time;
    for (i = 0; i < AUVMPC_NX; ++i) {
        x[i] = settings->initial_state[i];
    }
    res.plant_status = (int)AUVMPC_STATUS_OK;
    for (k = 0; k < steps; ++k) {
        const auvmpc_real t = settings->start_time + (auvmpc_real)k * dt;
        const int raw = world != NULL && world->raw_sensors;
        auvmpc_autopilot_measurement m;
        auvmpc_navigation_sensors readings;
        auvmpc_autopilot_output out;
        double t0, t1;
        int code;
        measure(settings, x, &m);
        if (raw) {
            status = sense_raw(settings, world, &world_state, dt, x, &m, &readings);
            if (status != AUVMPC_STATUS_OK) {
                return status;
            }
        } else if (world != NULL) {
            (void)auvmpc_sim_world_measure(world, &world_state, &m);
        }
        t0 = wall_time_us();
        status = raw ? auvmpc_autopilot_step_sensors(autopilot, t, &readings, &out)
                     : auvmpc_autopilot_step(autopilot, t, &m, &out);
        t1 = wall_time_us();
        code = (int)status;
        if (code < 0 || code >= (int)AUVMPC_STATUS_COUNT ||
            status == AUVMPC_STATUS_INVALID_ARGUMENT || status == AUVMPC_STATUS_OUT_OF_DOMAIN ||
            status == AUVMPC_STATUS_NOT_INITIALIZED) {
            return status; /* the autopilot refused the run itself */
        }
        ++res.status_counts[status];
        res.steps = k + 1;
        if (!command_in_bounds(model, out.inputs)) {
            ++res.out_of_bounds;
        }
        if (samples != NULL) {
            record(x, t, &out, status, t1 - t0, &samples[k]);
            res.samples = k + 1;
        }
        res.plant_status = (int)advance_plant(model, settings, world, &world_state, out.inputs,
                                              dt, x);
        res.end_time = t + dt;
        if (res.plant_status != (int)AUVMPC_STATUS_OK) {
            ++res.non_finite;
            break;
        }
        if (out.complete) {
            res.completed = 1;
            if (settings->stop_at_completion) {
                break;
            }
        }
    }
    *result = res;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_sim_run(auvmpc_autopilot *autopilot, const auvmpc_model *model,
                             const auvmpc_sim_settings *settings, auvmpc_sim_sample *samples,
                             int capacity, auvmpc_sim_result *result)
{
    return run(autopilot, model, settings, NULL, samples, capacity, result);
}

auvmpc_status auvmpc_sim_run_world(auvmpc_autopilot *autopilot, const auvmpc_model *plant,
                                   const auvmpc_sim_settings *settings,
                                   const auvmpc_sim_world_settings *world,
                                   auvmpc_sim_sample *samples, int capacity,
                                   auvmpc_sim_result *result)
{
    return run(autopilot, plant, settings, world, samples, capacity, result);
}
