/* Harness of the autopilot (autopilot.h): init, settings changed in flight, and steps. A first
 * step (plan and Newton start-up) costs tens of ordinary ones, so the harness flies a few
 * autopilots once, on the first input, and every input continues a copy of one of them:
 * set up only (the start-up path, picked rarely); cruising on Table 2 with the navigation filter
 * (default preset); flying a mission planned too early, so that the S-curve extension is on;
 * pure pursuit without the filter (paper preset, the current estimator instead); a mission
 * just completed. Decodes: which copy; settings changed through update_settings (through init
 * for the copy set up only); then 1..3 steps, each a time and a measurement of the plant state
 * (sometimes with a fault: a component replaced, the DVL water track, a jump next to the active
 * waypoint so the mission moves on) or raw sensors. Asserts: validate and init agree, refused
 * calls change nothing (memcmp of the autopilot, ~100 KB); NON_FINITE writes the safe command
 * and changes nothing; every command is inside the model's bounds; on success the telemetry is
 * finite, wrapped and consistent with the status; the S-curve angle stays within its setting. */
#include "fuzz_decode.h"

enum { SETUP, CRUISE, SCURVE, PURSUIT, COMPLETE, FLIGHTS };

typedef struct flight {
    auvmpc_autopilot ap;
    auvmpc_real x[AUVMPC_NX]; /* the plant it flies */
    auvmpc_real t;            /* time of its next step */
} flight;

static flight flights[FLIGHTS];
static flight f;
static auvmpc_autopilot copy;
static auvmpc_model model;
static const auvmpc_model_current current = {AUVMPC_R(0.194), AUVMPC_R(-2.74)};

static void measure(const auvmpc_real x[AUVMPC_NX], auvmpc_autopilot_measurement *m)
{
    const auvmpc_real rel = current.direction - x[AUVMPC_PSI];
    memcpy(m->state, x, sizeof m->state);
    m->has_water_velocity = 1;
    m->water_velocity[0] = x[AUVMPC_U] - current.speed * AUVMPC_COS(rel);
    m->water_velocity[1] = x[AUVMPC_V] - current.speed * AUVMPC_SIN(rel);
}

static void check_output(const auvmpc_autopilot_output *o, auvmpc_status s)
{
    const unsigned solver_ok = FZ_ST(OK) | FZ_ST(SATURATED) | FZ_ST(RECOVERED) | FZ_ST(DIVERGED);
    FZ_CHECK(fz_in_bounds(&f.ap.solver.model.p, o->inputs));
    FZ_CHECK(o->active_waypoint >= 1 && o->active_waypoint < f.ap.manager.count);
    FZ_CHECK(fz_is_flag(o->complete) && fz_is_flag(o->switched) && fz_is_flag(o->missed));
    FZ_CHECK(fz_finite(o->thrust_nominal));
    if (s == AUVMPC_STATUS_NON_FINITE) {
        /* the safe command: the nominal thrust (in bounds), rudders centred */
        FZ_CHECK(!(o->inputs[1] < AUVMPC_R(0.0)) && !(o->inputs[1] > AUVMPC_R(0.0)));
        FZ_CHECK(!(o->inputs[2] < AUVMPC_R(0.0)) && !(o->inputs[2] > AUVMPC_R(0.0)));
        return;
    }
    FZ_CHECK(fz_wrapped(o->psi_d) && fz_wrapped(o->chi_d));
    FZ_CHECK(fz_finite(o->surge_speed_d) && fz_finite(o->cross_track) &&
             fz_finite(o->along_track));
    FZ_CHECK(isfinite(o->residual) && o->residual >= AUVMPC_R(0.0));
    FZ_CHECK(isfinite(o->residual_after) && isfinite(o->gmres_residual));
    FZ_CHECK(fz_all_finite(o->current, 2) && fz_all_finite(o->state_estimate, AUVMPC_NX));
    FZ_CHECK(fz_is_flag(o->schedule_updated) && fz_is_flag(o->schedule_feasible));
    FZ_CHECK(o->saturated >= 0 && o->saturated <= 7);
    FZ_CHECK(o->complete == (s == AUVMPC_STATUS_MISSION_COMPLETE));
    FZ_CHECK(o->extension_angle >= AUVMPC_R(0.0) &&
             o->extension_angle <= f.ap.settings.extension_angle_max);
    fz_expect(__FILE__, __LINE__, (auvmpc_status)o->solver_status, solver_ok);
    fz_expect(__FILE__, __LINE__, (auvmpc_status)o->schedule_status,
              FZ_ST(OK) | FZ_ST(SCHEDULE_INFEASIBLE) | FZ_REJECTS);
}

/* One step of the flight with measurement @p m; the plant flies the command over a period. */
static void step(const auvmpc_autopilot_measurement *m, const auvmpc_navigation_sensors *z,
                 auvmpc_real t)
{
    auvmpc_autopilot_output out, out_copy;
    auvmpc_status s;
    copy = f.ap;
    memset(&out, 0x5a, sizeof out);
    out_copy = out;
    s = z != NULL ? auvmpc_autopilot_step_sensors(&f.ap, t, z, &out)
                  : auvmpc_autopilot_step(&f.ap, t, m, &out);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(SATURATED) | FZ_ST(SCHEDULE_INFEASIBLE) | FZ_ST(RECOVERED) |
                     FZ_ST(DIVERGED) | FZ_ST(MISSION_COMPLETE) | FZ_REJECTS);
    if (fz_is_rejection(s)) {
        FZ_CHECK(FZ_SAME(f.ap, copy));
        if (s == AUVMPC_STATUS_NON_FINITE) {
            check_output(&out, s);
        } else {
            FZ_CHECK(FZ_SAME(out, out_copy));
        }
        return;
    }
    check_output(&out, s);
    if (auvmpc_model_plant_rk4_step(&model, f.x, out.inputs, &current,
                                    f.ap.settings.solver.sampling_time, f.x) != AUVMPC_STATUS_OK) {
        fz_initial_state(f.x); /* a plant driven out of range starts afresh */
    }
    f.t = t + f.ap.settings.solver.sampling_time;
}

/* Flies @p steps nominal steps (building the flights). */
static void fly(int steps)
{
    auvmpc_autopilot_measurement m;
    int k;
    for (k = 0; k < steps; ++k) {
        measure(f.x, &m);
        step(&m, NULL, f.t);
    }
}

static void build_flights(void)
{
    static const auvmpc_guidance_waypoint early[3] = {
        {AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.0)},
        {AUVMPC_R(150.0), AUVMPC_R(0.0), AUVMPC_R(400.0)},
        {AUVMPC_R(150.0), AUVMPC_R(120.0), AUVMPC_R(700.0)}};
    auvmpc_guidance_waypoint w[FZ_MISSION_MAX];
    auvmpc_autopilot_settings s;
    const int count = fz_table2(w);
    fz_model(&model);
    fz_autopilot_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    memset(&f, 0, sizeof f);
    FZ_MUST(auvmpc_autopilot_init(&f.ap, &model, &s, w, count));
    fz_initial_state(f.x);
    flights[SETUP] = f;
    fly(30);
    flights[CRUISE] = f;
    s.extension_angle_max = AUVMPC_R(1.0);
    FZ_MUST(auvmpc_autopilot_init(&f.ap, &model, &s, early, 3));
    fz_initial_state(f.x);
    f.t = AUVMPC_R(0.0);
    fly(30);
    FZ_CHECK(f.ap.adapted.extension_angle > AUVMPC_R(0.0)); /* the flight is what it claims */
    flights[SCURVE] = f;
    fz_autopilot_settings(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_PURE_PURSUIT, &s);
    FZ_MUST(auvmpc_autopilot_init(&f.ap, &model, &s, w, count));
    fz_initial_state(f.x);
    f.t = AUVMPC_R(0.0);
    fly(10);
    flights[PURSUIT] = f;
    /* two waypoints, the vehicle put inside the last one's circle (the filter off: it would
     * gate the jump out) */
    fz_autopilot_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    s.navigation.enabled = 0;
    FZ_MUST(auvmpc_autopilot_init(&f.ap, &model, &s, early, 2));
    fz_initial_state(f.x);
    f.t = AUVMPC_R(0.0);
    fly(3);
    f.x[AUVMPC_X] = early[1].x - AUVMPC_R(5.0);
    fly(3);
    FZ_CHECK(f.ap.manager.complete == 1);
    flights[COMPLETE] = f;
}

static void change_settings(fz_reader *r, int which)
{
    static auvmpc_autopilot trial;
    auvmpc_autopilot_settings s = f.ap.settings;
    auvmpc_status_detail detail;
    auvmpc_status v, st;
    switch (fz_pick(r, 12)) {
    case 0: case 1: fz_mutate_solver(r, &s.solver); break;
    case 2: fz_mutate_schedule(r, &s.schedule); break;
    case 3: fz_mutate_navigation(r, &s.navigation); break;
    case 4: s.guidance.law = fz_int(r, 0, 1); break;
    case 5: s.guidance.lookahead = fz_real(r, s.guidance.lookahead); break;
    case 6: s.acceptance_radius = fz_real(r, s.acceptance_radius); break;
    case 7: s.extension_angle_max = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(1.5)); break;
    case 8: s.approach_angle_max = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(1.5)); break;
    case 9: s.crab_from_current = fz_int(r, 0, 1); break;
    case 10: s.rudder_weight_speed = fz_real(r, AUVMPC_R(1.5)); break;
    default: s.estimator.time_constant = fz_real(r, s.estimator.time_constant); break;
    }
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_autopilot_settings_validate(&s, &detail);
    fz_check_detail(v, &detail);
    if (which == SETUP) {
        memset(&trial, 0x5a, sizeof trial);
        copy = trial;
        st = auvmpc_autopilot_init(&trial, &model, &s, f.ap.manager.waypoints, f.ap.manager.count);
        FZ_CHECK(v == AUVMPC_STATUS_OK || st != AUVMPC_STATUS_OK);
        FZ_EXPECT(st, FZ_ST(OK) | FZ_ST(NOT_POSITIVE_DEFINITE) | FZ_REJECTS);
        if (st != AUVMPC_STATUS_OK) {
            FZ_CHECK(FZ_SAME(trial, copy));
        } else {
            f.ap = trial;
        }
        return;
    }
    copy = f.ap;
    memset(&detail, 0x5a, sizeof detail);
    st = auvmpc_autopilot_update_settings(&f.ap, &s, &detail);
    FZ_EXPECT(st, FZ_ST(OK) | FZ_ST(NOT_POSITIVE_DEFINITE) | FZ_REJECTS);
    fz_check_detail(st, &detail);
    FZ_CHECK(v == AUVMPC_STATUS_OK || st != AUVMPC_STATUS_OK);
    if (st != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(f.ap, copy));
    }
}

/* A measurement of the plant, sometimes with a fault. */
static void decode_measurement(fz_reader *r, auvmpc_autopilot_measurement *m)
{
    const auvmpc_guidance_manager *g = &f.ap.manager;
    measure(f.x, m);
    switch (fz_pick(r, 8)) {
    case 5: {
        const int at = fz_pick(r, AUVMPC_NX);
        m->state[at] = fz_real(r, m->state[at]);
        break;
    }
    case 6:
        m->water_velocity[0] = fz_real(r, m->water_velocity[0]);
        m->water_velocity[1] = fz_real(r, m->water_velocity[1]);
        m->has_water_velocity = fz_int(r, 0, 1);
        break;
    case 7: /* next to the active waypoint: the mission moves on */
        f.x[AUVMPC_X] = g->waypoints[g->active].x + fz_range(r, AUVMPC_R(-5.0), AUVMPC_R(5.0));
        f.x[AUVMPC_Y] = g->waypoints[g->active].y;
        memcpy(m->state, f.x, sizeof m->state);
        break;
    default: break;
    }
}

static void decode_sensors(fz_reader *r, auvmpc_navigation_sensors *z)
{
    memset(z, 0, sizeof *z);
    z->position_valid = fz_int(r, 0, 1);
    z->bottom_valid = fz_int(r, 0, 1);
    z->water_valid = fz_int(r, 0, 1);
    z->position[0] = fz_real(r, f.x[AUVMPC_X]);
    z->position[1] = fz_real(r, f.x[AUVMPC_Y]);
    z->heading = fz_real(r, f.x[AUVMPC_PSI]);
    z->yaw_rate = fz_real(r, f.x[AUVMPC_R]);
    z->bottom_velocity[0] = fz_real(r, f.x[AUVMPC_U]);
    z->bottom_velocity[1] = fz_real(r, f.x[AUVMPC_V]);
    z->water_velocity[0] = fz_real(r, f.x[AUVMPC_U]);
    z->water_velocity[1] = fz_real(r, f.x[AUVMPC_V]);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int built;
    auvmpc_autopilot_measurement m;
    auvmpc_navigation_sensors z;
    fz_reader rd, *r = &rd;
    int which, steps, k;
    if (!built) {
        build_flights();
        built = 1;
    }
    fz_begin(r, data, size);
    which = fz_pick(r, 128) == 127 ? SETUP : 1 + fz_pick(r, FLIGHTS - 1);
    f = flights[which];
    if (fz_pick(r, 4) == 3) {
        change_settings(r, which);
    }
    if (which == SETUP && fz_pick(r, 2) == 0) {
        auvmpc_status s;
        measure(f.x, &m);
        copy = f.ap;
        s = auvmpc_autopilot_start(&f.ap, f.t, &m);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(SCHEDULE_INFEASIBLE) | FZ_REJECTS);
        FZ_CHECK(!fz_is_rejection(s) || FZ_SAME(f.ap, copy));
    }
    steps = 1 + fz_pick(r, 3);
    for (k = 0; k < steps; ++k) {
        const auvmpc_real t = fz_pick(r, 8) == 7 ? fz_real(r, f.t) : f.t;
        if (fz_pick(r, 8) == 7) {
            decode_sensors(r, &z);
            step(NULL, &z, t);
        } else {
            decode_measurement(r, &m);
            step(&m, NULL, t);
        }
    }
    return 0;
}
