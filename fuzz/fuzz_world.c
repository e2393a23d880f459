/* Harness of the simulated world (sim.h: sim_world.c, sim.c): the random generator, world
 * settings, the actuators, state noise and raw sensors, and a short closed-loop run in a world.
 * Decodes: a seed; up to 3 world settings changed (lags, rate limit, gain, sigmas, fix period
 * and dropout, raw sensors); then up to 8 control periods, each with sub-steps of the
 * actuators toward a command (in bounds mostly), a noisy measurement and a sensing of a plant
 * state; sometimes a run of 1..3 periods of an autopilot (started once, on the first input) in
 * that world, with a plant current and initial state. Asserts: uniform draws in (0, 1), normal
 * draws finite; validate and start agree; a refused call changes neither the world state nor
 * its outputs; an actuator moves from where it was toward its command, never past it, and a
 * rudder by at most rate * h; the plant gets thrust_gain times the thrust; a world without
 * noise measures exactly; a fix is valid only when due; a run's samples are in bounds and
 * its counters consistent. */
#include "fuzz_decode.h"

#include "auvmpc/sim.h"

static auvmpc_model model;
static auvmpc_autopilot started, ap, ap_copy;
#define FZ_WORLD_SAMPLES 4
static auvmpc_sim_sample samples[FZ_WORLD_SAMPLES];

static void check_rng(fz_reader *r)
{
    auvmpc_sim_rng rng;
    auvmpc_real u, n;
    unsigned long long seed = 0, v;
    int i;
    for (i = 0; i < 8; ++i) {
        seed = (seed << 8) | fz_byte(r);
    }
    FZ_MUST(auvmpc_sim_rng_seed(&rng, seed));
    FZ_MUST(auvmpc_sim_rng_next(&rng, &v));
    FZ_MUST(auvmpc_sim_rng_uniform(&rng, &u));
    FZ_MUST(auvmpc_sim_rng_normal(&rng, &n));
    FZ_CHECK(u > AUVMPC_R(0.0) && u < AUVMPC_R(1.0) && fz_finite(n));
}

static void decode_world(fz_reader *r, auvmpc_sim_world_settings *w)
{
    const int changes = fz_pick(r, 4);
    int i;
    FZ_MUST(auvmpc_sim_world_settings_default(w));
    w->seed = fz_byte(r);
    for (i = 0; i < changes; ++i) {
        switch (fz_pick(r, 12)) {
        case 0: w->thrust_gain = fz_real(r, AUVMPC_R(1.0)); break;
        case 1: w->rudder_rate = fz_real(r, AUVMPC_R(0.3)); break;
        case 2: w->rudder_tau = fz_real(r, AUVMPC_R(0.2)); break;
        case 3: w->thrust_tau = fz_real(r, AUVMPC_R(1.0)); break;
        case 4: w->noise_position = fz_real(r, AUVMPC_R(1.0)); break;
        case 5: w->noise_heading = fz_real(r, AUVMPC_R(0.01)); break;
        case 6: w->noise_velocity = fz_real(r, AUVMPC_R(0.02)); break;
        case 7: w->noise_yaw_rate = fz_real(r, AUVMPC_R(0.003)); break;
        case 8: /* raw sensors, which exclude state noise */
            w->raw_sensors = fz_int(r, 0, 1);
            w->fix_sigma = fz_real(r, AUVMPC_R(2.0));
            w->fix_period = fz_real(r, AUVMPC_R(1.0));
            break;
        case 9: w->fix_dropout = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(1.0)); break;
        case 10: w->heading_sigma = fz_real(r, AUVMPC_R(0.01)); break;
        default: w->dvl_sigma = fz_real(r, AUVMPC_R(0.02)); break;
        }
    }
}

/* y moved toward u from y0: between them (both included), up to the rounding of y0 + dy. */
static int toward(auvmpc_real y0, auvmpc_real y, auvmpc_real u)
{
    const auvmpc_real slack =
        AUVMPC_R(4.0) * AUVMPC_EPS * (AUVMPC_FABS(y0) > AUVMPC_FABS(u) ? AUVMPC_FABS(y0)
                                                                        : AUVMPC_FABS(u));
    return y0 <= u ? (y >= y0 - slack && y <= u + slack) : (y <= y0 + slack && y >= u - slack);
}

static void actuate(fz_reader *r, const auvmpc_sim_world_settings *w, auvmpc_sim_world_state *st)
{
    auvmpc_sim_world_state copy;
    auvmpc_real command[AUVMPC_NU], plant[AUVMPC_NU], plant_copy[AUVMPC_NU], h;
    auvmpc_status s;
    int i;
    fz_inputs(r, &model.p, command);
    h = fz_pick(r, 8) == 7 ? fz_real(r, AUVMPC_R(0.05)) : AUVMPC_R(0.05);
    copy = *st;
    memset(plant, 0x5a, sizeof plant);
    memcpy(plant_copy, plant, sizeof plant);
    s = auvmpc_sim_world_actuate(w, st, command, h, plant);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(*st, copy) && memcmp(plant, plant_copy, sizeof plant) == 0);
        return;
    }
    FZ_CHECK(st->started == 1 && fz_all_finite(st->actuators, AUVMPC_NU));
    for (i = 0; i < AUVMPC_NU; ++i) {
        FZ_CHECK(copy.started ? toward(copy.actuators[i], st->actuators[i], command[i])
                              : FZ_SAME(st->actuators[i], command[i]));
    }
    for (i = AUVMPC_D2; copy.started && w->rudder_rate > AUVMPC_R(0.0) && i <= AUVMPC_D4; ++i) {
        /* up to the rounding of y + dy, which is relative to y, not to the step */
        const auvmpc_real moved = AUVMPC_FABS(st->actuators[i] - copy.actuators[i]);
        const auvmpc_real slack = AUVMPC_R(4.0) * AUVMPC_EPS * AUVMPC_FABS(copy.actuators[i]);
        FZ_CHECK(moved <= w->rudder_rate * h * (AUVMPC_R(1.0) + AUVMPC_R(16.0) * AUVMPC_EPS) +
                              slack);
    }
    FZ_CHECK(FZ_SAME(plant[AUVMPC_D2], st->actuators[AUVMPC_D2]));
    {
        const auvmpc_real thrust = w->thrust_gain * st->actuators[AUVMPC_FT];
        FZ_CHECK(FZ_SAME(plant[AUVMPC_FT], thrust));
    }
}

static void sense(fz_reader *r, const auvmpc_sim_world_settings *w, auvmpc_sim_world_state *st,
                  const auvmpc_real x[AUVMPC_NX])
{
    auvmpc_sim_world_state copy;
    auvmpc_autopilot_measurement m, m_copy;
    auvmpc_sim_raw raw, raw_copy;
    auvmpc_real water[2];
    const int fixes = st->fixes;
    auvmpc_status s;
    memcpy(m.state, x, sizeof m.state);
    m.water_velocity[0] = x[AUVMPC_U];
    m.water_velocity[1] = x[AUVMPC_V];
    m.has_water_velocity = fz_int(r, 0, 1);
    m_copy = m;
    copy = *st;
    s = auvmpc_sim_world_measure(w, st, &m);
    FZ_MUST(s);
    if (!(w->noise_position > AUVMPC_R(0.0)) && !(w->noise_heading > AUVMPC_R(0.0)) &&
        !(w->noise_velocity > AUVMPC_R(0.0)) && !(w->noise_yaw_rate > AUVMPC_R(0.0))) {
        FZ_CHECK(FZ_SAME(m, m_copy) && FZ_SAME(*st, copy));
    }
    water[0] = fz_real(r, x[AUVMPC_U]);
    water[1] = fz_real(r, x[AUVMPC_V]);
    copy = *st;
    memset(&raw, 0x5a, sizeof raw);
    raw_copy = raw;
    s = auvmpc_sim_world_sense(w, st, x, water, fz_real(r, AUVMPC_R(0.1)), &raw);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(*st, copy) && FZ_SAME(raw, raw_copy));
        return;
    }
    FZ_CHECK(fz_is_flag(raw.position_valid) && fz_is_flag(raw.position_due));
    FZ_CHECK(!raw.position_valid || raw.position_due);
    FZ_CHECK(st->fixes == fixes + raw.position_due && st->dropouts <= st->fixes);
}

/* A short closed loop in the world: 1..3 periods of the started autopilot. */
static void run(fz_reader *r, const auvmpc_sim_world_settings *w, int world_ok)
{
    auvmpc_sim_settings c;
    auvmpc_sim_result result, result_copy;
    int steps = 0, k, sum;
    auvmpc_status s;
    FZ_MUST(auvmpc_sim_settings_default(&c));
    fz_initial_state(c.initial_state);
    c.initial_state[AUVMPC_X] = fz_real(r, AUVMPC_R(0.0));
    c.initial_state[AUVMPC_PSI] = fz_real(r, AUVMPC_R(0.1));
    c.current.speed = fz_real(r, AUVMPC_R(0.19));
    c.current.direction = fz_real(r, AUVMPC_R(-2.7));
    c.plant_substeps = fz_int(r, 1, 4);
    c.start_time = started.last_time + started.settings.solver.sampling_time;
    c.duration = (auvmpc_real)(1 + fz_pick(r, 3)) * started.settings.solver.sampling_time;
    if (auvmpc_sim_steps(&started, &c, &steps) != AUVMPC_STATUS_OK || steps > 4) {
        return; /* a refused or long run: sim_steps' own refusal is the finding, not run's */
    }
    ap = started;
    ap_copy = ap;
    memset(&result, 0x5a, sizeof result);
    result_copy = result;
    s = auvmpc_sim_run_world(&ap, &model, &c, w, samples, FZ_WORLD_SAMPLES, &result);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(result, result_copy));
        FZ_CHECK(world_ok || FZ_SAME(ap, ap_copy)); /* a refused world: refused before a step */
        return;
    }
    FZ_CHECK(world_ok);
    FZ_CHECK(result.steps >= 0 && result.steps <= steps && result.out_of_bounds == 0);
    FZ_CHECK((result.plant_status == AUVMPC_STATUS_OK) == (result.non_finite == 0));
    for (k = 0, sum = 0; k < (int)AUVMPC_STATUS_COUNT; ++k) {
        FZ_CHECK(result.status_counts[k] >= 0);
        sum += result.status_counts[k];
    }
    FZ_CHECK(sum == result.steps && result.samples == result.steps);
    FZ_CHECK(result.samples <= FZ_WORLD_SAMPLES);
    for (k = 0; k < result.samples && k < FZ_WORLD_SAMPLES; ++k) {
        FZ_CHECK(fz_in_bounds(&model.p, samples[k].inputs) && fz_finite(samples[k].t));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int built;
    auvmpc_sim_world_settings w;
    auvmpc_sim_world_state st, st_copy;
    auvmpc_status_detail detail;
    auvmpc_real x[AUVMPC_NX], x0[AUVMPC_NX];
    fz_reader rd, *r = &rd;
    int periods, k, j;
    auvmpc_status v, s;
    if (!built) {
        /* the autopilot the runs continue: its costly first step done once */
        auvmpc_guidance_waypoint wp[FZ_MISSION_MAX];
        auvmpc_autopilot_settings as;
        auvmpc_autopilot_measurement m;
        fz_model(&model);
        fz_autopilot_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &as);
        FZ_MUST(auvmpc_autopilot_init(&started, &model, &as, wp, fz_table2(wp)));
        memset(&m, 0, sizeof m);
        fz_initial_state(m.state);
        FZ_EXPECT(auvmpc_autopilot_start(&started, AUVMPC_R(0.0), &m),
                  FZ_ST(OK) | FZ_ST(SCHEDULE_INFEASIBLE));
        built = 1;
    }
    fz_begin(r, data, size);
    check_rng(r);
    decode_world(r, &w);
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_sim_world_settings_validate(&w, &detail);
    fz_check_detail(v, &detail);
    memset(&st, 0x5a, sizeof st);
    st_copy = st;
    s = auvmpc_sim_world_start(&w, &st);
    FZ_CHECK(s == v);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(st, st_copy));
    } else {
        fz_initial_state(x0);
        periods = 1 + fz_pick(r, 8);
        for (k = 0; k < periods; ++k) {
            const int substeps = 1 + fz_pick(r, 3);
            for (j = 0; j < substeps; ++j) {
                actuate(r, &w, &st);
            }
            fz_state(r, x0, x);
            sense(r, &w, &st, x);
        }
    }
    if (fz_pick(r, 4) == 3) {
        run(r, &w, v == AUVMPC_STATUS_OK);
    }
    return 0;
}
