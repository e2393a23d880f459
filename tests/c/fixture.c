/* The shared fixture of the C tests (fixture.h). */
#include "fixture.h"

#include <string.h>

#include "check.h"

int fixture_failures(void)
{
    return check_failures;
}

auvmpc_model fixture_model(void)
{
    const auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model model;
    memset(&model, 0, sizeof model);
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    return model;
}

const auvmpc_guidance_waypoint fixture_table2[FIXTURE_TABLE2_COUNT] =
    AUVMPC_C_AUV4_TABLE2_WAYPOINTS;

void fixture_table2_settings(auvmpc_preset preset, auvmpc_guidance_law law,
                             auvmpc_autopilot_settings *settings)
{
    CHECK_STATUS(auvmpc_autopilot_settings_default(preset, law, settings), AUVMPC_STATUS_OK);
    settings->acceptance_radius = AUVMPC_C_AUV4_TABLE2_ACCEPTANCE_RADIUS;
}

void fixture_table2_sim(auvmpc_real duration, auvmpc_sim_settings *config)
{
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    CHECK_STATUS(auvmpc_sim_settings_default(config), AUVMPC_STATUS_OK);
    config->current.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    config->current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    memcpy(config->initial_state, x0, sizeof x0);
    config->duration = duration;
}

void fixture_set_state(auvmpc_real x[AUVMPC_NX], double px, double py, double psi, double u,
                       double v)
{
    x[AUVMPC_X] = (auvmpc_real)px;
    x[AUVMPC_Y] = (auvmpc_real)py;
    x[AUVMPC_PSI] = (auvmpc_real)psi;
    x[AUVMPC_U] = (auvmpc_real)u;
    x[AUVMPC_V] = (auvmpc_real)v;
    x[AUVMPC_R] = 0;
}

double fixture_wrap(double angle)
{
    auvmpc_real w = 0;
    CHECK_STATUS(auvmpc_guidance_wrap_angle((auvmpc_real)angle, &w), AUVMPC_STATUS_OK);
    return (double)w;
}

void fixture_measure(const auvmpc_real x[AUVMPC_NX], const auvmpc_model_current *current,
                     auvmpc_autopilot_measurement *m)
{
    /* the current in body axes: the water moves at current->speed toward its direction */
    const auvmpc_real rel = current->direction - x[AUVMPC_PSI];
    memcpy(m->state, x, sizeof m->state);
    m->has_water_velocity = 1;
    m->water_velocity[0] = x[AUVMPC_U] - current->speed * AUVMPC_COS(rel);
    m->water_velocity[1] = x[AUVMPC_V] - current->speed * AUVMPC_SIN(rel);
}

int fixture_in_bounds(const auvmpc_model *m, const auvmpc_real in[AUVMPC_NU])
{
    return in[0] >= m->p.F_T_min && in[0] <= m->p.F_T_max && in[1] >= m->p.delta2_min &&
           in[1] <= m->p.delta2_max && in[2] >= m->p.delta4_min && in[2] <= m->p.delta4_max;
}

double fixture_pd_rudder(double heading_error, double yaw_rate)
{
    const double d = 1.0 * heading_error - 1.5 * yaw_rate;
    return d > 0.2618 ? 0.2618 : (d < -0.2618 ? -0.2618 : d);
}

int fixture_same_samples(const auvmpc_sim_sample *a, const auvmpc_sim_sample *b, int n)
{
    int k;
    for (k = 0; k < n; ++k) {
        auvmpc_sim_sample x = a[k], y = b[k];
        x.step_time_us = y.step_time_us = AUVMPC_R(0.0);
        if (memcmp(&x, &y, sizeof x) != 0) {
            return 0;
        }
    }
    return 1;
}

const auvmpc_guidance_waypoint fixture_square[4] = {
    {0, 0, 0},
    {AUVMPC_R(200.0), 0, AUVMPC_R(100.0)},
    {AUVMPC_R(200.0), AUVMPC_R(200.0), AUVMPC_R(200.0)},
    {0, AUVMPC_R(200.0), AUVMPC_R(300.0)}};

auvmpc_guidance_manager fixture_manager(const auvmpc_guidance_waypoint *w, int count)
{
    auvmpc_guidance_manager m;
    memset(&m, 0, sizeof m);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, count, AUVMPC_R(25.0)), AUVMPC_STATUS_OK);
    return m;
}

/* ---- the scheduler's tests -------------------------------------------------------------- */

const auvmpc_estimator_settings fixture_tau30 = {AUVMPC_R(30.0)};

const auvmpc_guidance_waypoint fixture_leg_mission[3] = {
    {0, 0, 0},
    {AUVMPC_R(400.0), 0, AUVMPC_R(250.0)},
    {AUVMPC_R(400.0), AUVMPC_R(300.0), AUVMPC_R(435.0)}};

auvmpc_schedule_settings fixture_schedule_preset(auvmpc_preset which)
{
    auvmpc_schedule_settings s;
    auvmpc_status_detail detail;
    CHECK_STATUS(auvmpc_schedule_settings_default(which, &s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&s, &detail), AUVMPC_STATUS_OK);
    return s;
}

auvmpc_schedule_request fixture_request(double distance, double time_left, double u0, double c)
{
    auvmpc_schedule_request r;
    memset(&r, 0, sizeof r); /* no turn (turn.mode 0) */
    r.distance = (auvmpc_real)distance;
    r.time_left = (auvmpc_real)time_left;
    r.surge_speed = (auvmpc_real)u0;
    r.current_along = (auvmpc_real)c;
    r.current_cross = AUVMPC_R(0.0);
    r.target = 1;
    return r;
}
