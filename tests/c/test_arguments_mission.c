/* Argument refusal, in one place with test_arguments_control.c: for every public function of
 * schedule.h, estimator.h, navigation.h, autopilot.h, sim.h and status.h, in the order of its
 * header, the NULL pointers, unknown values, non-finite and out-of-range arguments it refuses
 * with the status its header documents, and that a refused call leaves its outputs and objects
 * untouched. (Objects that their init never made, passed to every function: test_objects.c.
 * The rules of each settings struct, field by field with the detail: the module's own test
 * file.) */
#include <string.h>

#include "auvmpc/auvmpc.h"
#include "auvmpc/sim.h"
#include "check.h"
#include "fixture.h"

#define DT AUVMPC_R(0.1)
#define UNCHANGED(f, copy) CHECK(memcmp(&(f), &(copy), sizeof(f)) == 0)

/* What the last validate call refused. */
static auvmpc_status_detail detail;
/* Large (the autopilot, the samples): static. */
static auvmpc_autopilot autopilot, autopilot_copy;
static auvmpc_sim_sample samples[4];

/* ---- schedule.h ---------------------------------------------------------------------------- */

/* settings_default: unknown preset, NULL; request_build, the plan job, init and check: NULL
 * pointers and a budget out of range. */
static void schedule_setup_arguments(const auvmpc_model *model)
{
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    const auvmpc_guidance_manager m = fixture_manager(fixture_leg_mission, 3);
    const auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_schedule_request req = fixture_request(300.0, 200.0, 1.8, 0.0);
    auvmpc_schedule_job job;
    int done = 7;
    CHECK_STATUS(auvmpc_schedule_settings_default((auvmpc_preset)5, &def),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_settings_default(AUVMPC_PRESET_PAPER, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_settings_validate(NULL, &detail), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, 0, NULL, NULL, &req),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, 0, x, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_job_start(NULL, model, &def, &req),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_job_start(&job, model, &def, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_job_start(&job, model, &def, &req), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_job_step(&job, model, 1, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_job_step(&job, NULL, 1, &done), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(done == 7);
    CHECK_STATUS(auvmpc_schedule_init(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_check(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* compute: NULL pointers, an unmarked model, non-finite and out-of-range requests, refused
 * settings, the plan untouched; step, is_due and accept: a rejected call changes nothing;
 * then a good step plans. */
static void schedule_compute_step_arguments(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT), bad;
    auvmpc_schedule_request r = fixture_request(300.0, 200.0, 1.8, 0.0), rb;
    auvmpc_schedule_plan plan, before;
    auvmpc_model stray;
    auvmpc_schedule sch, sch_before;
    auvmpc_guidance_manager m;
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    volatile auvmpc_real zero = 0;
    int updated = 7, due = 7;
    memset(&plan, 0x5A, sizeof plan);
    before = plan;
    memset(&stray, 0, sizeof stray);
    CHECK_STATUS(auvmpc_schedule_compute(NULL, &s, &r, &plan), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_compute(&stray, &s, &r, &plan), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_schedule_compute(model, NULL, &r, &plan), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, NULL, &plan), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    rb = r;
    rb.distance = zero / zero;
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &rb, &plan), AUVMPC_STATUS_NON_FINITE);
    rb = r;
    rb.time_left = AUVMPC_R(-1.0) / zero;
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &rb, &plan), AUVMPC_STATUS_NON_FINITE);
    rb = r;
    rb.surge_speed = AUVMPC_R(150.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &rb, &plan), AUVMPC_STATUS_OUT_OF_DOMAIN);
    rb = r;
    rb.time_left = AUVMPC_R(2.0e7);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &rb, &plan), AUVMPC_STATUS_OUT_OF_DOMAIN);
    bad = s;
    bad.rk4_steps = 0;
    CHECK_STATUS(auvmpc_schedule_compute(model, &bad, &r, &plan), AUVMPC_STATUS_INVALID_ARGUMENT);
    bad = s;
    bad.period = 0;
    CHECK_STATUS(auvmpc_schedule_compute(model, &bad, &r, &plan), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(memcmp(&plan, &before, sizeof plan) == 0);

    /* The scheduler: a rejected step changes nothing. */
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_init(&sch), AUVMPC_STATUS_OK);
    sch_before = sch;
    x[AUVMPC_U] = zero / zero;
    CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, NULL, &updated),
                 AUVMPC_STATUS_NON_FINITE);
    x[AUVMPC_U] = AUVMPC_R(1.8);
    CHECK_STATUS(auvmpc_schedule_step(&sch, &stray, &s, &m, 0, x, NULL, &updated),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, zero / zero, x, NULL, &updated),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    {
        const auvmpc_real stray_current[2] = {zero / zero, AUVMPC_R(0.0)};
        CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, stray_current, &updated),
                     AUVMPC_STATUS_NON_FINITE);
    }
    CHECK(memcmp(&sch, &sch_before, sizeof sch) == 0);
    CHECK(updated == 7);
    memset(&sch_before, 0, sizeof sch_before);
    CHECK_STATUS(auvmpc_schedule_is_due(&sch_before, &s, &m, 0, &due),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK(due == 7);
    CHECK_STATUS(auvmpc_schedule_accept(&sch, &s, 0, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    /* A good step plans. */
    CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, NULL, &updated),
                 AUVMPC_STATUS_OK);
    CHECK(updated == 1 && sch.has_plan && sch.updates == 1u);
}

/* ---- estimator.h --------------------------------------------------------------------------- */

/* settings, init, check and update: NULL pointers and an unmarked estimator. */
static void estimator_arguments(void)
{
    auvmpc_estimator est, before;
    auvmpc_estimator_settings tau;
    const auvmpc_real g[2] = {AUVMPC_R(1.8), AUVMPC_R(0.0)};
    const auvmpc_real w[2] = {AUVMPC_R(1.7), AUVMPC_R(0.0)};
    CHECK_STATUS(auvmpc_estimator_settings_default(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_estimator_settings_default(&tau), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_settings_validate(NULL, &detail),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_estimator_settings_validate(&tau, NULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_init(NULL, &fixture_tau30), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_estimator_init(&est, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_check(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    memset(&before, 0, sizeof before);
    CHECK_STATUS(auvmpc_estimator_update(&before, AUVMPC_R(0.1), 0, g, w),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, NULL, w),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* ---- navigation.h -------------------------------------------------------------------------- */

/* settings_default, _validate and check: NULL pointers. */
static void navigation_setup_arguments(void)
{
    auvmpc_navigation_settings s;
    auvmpc_status_detail d;
    CHECK_STATUS(auvmpc_navigation_settings_default(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_settings_validate(NULL, &d), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_settings_default(&s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_init(NULL, &s), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_check(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* Not started: everything but start refused; start, predict, both corrections and estimate:
 * NULL pointers, non-finite and out-of-range values, each leaving the filter as it was. */
static void navigation_filter_arguments(const auvmpc_model *model)
{
    auvmpc_navigation f, copy;
    auvmpc_navigation_sensors m;
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(127.7), AUVMPC_R(0.0), AUVMPC_R(0.0)};
    auvmpc_real x[AUVMPC_NX] = {AUVMPC_R(10.0), AUVMPC_R(-5.0), AUVMPC_R(0.3), AUVMPC_R(1.8),
                                AUVMPC_R(0.0), AUVMPC_R(0.0)};
    auvmpc_real w[2] = {AUVMPC_R(1.7), AUVMPC_R(0.05)};
    auvmpc_real out[AUVMPC_NX], c[2];
    auvmpc_navigation_settings ns;
    auvmpc_sim_rng rng;
    CHECK_STATUS(auvmpc_navigation_settings_default(&ns), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_init(&f, &ns), AUVMPC_STATUS_OK);
    /* not started: everything but start is refused */
    copy = f;
    CHECK_STATUS(auvmpc_navigation_predict(&f, model, in, DT), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, x, w), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, out, c), AUVMPC_STATUS_INVALID_ARGUMENT);
    UNCHANGED(f, copy);
    CHECK_STATUS(auvmpc_navigation_start(&f, NULL, w), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_start(NULL, x, w), AUVMPC_STATUS_INVALID_ARGUMENT);
    x[AUVMPC_U] = AUVMPC_R(200.0);
    CHECK_STATUS(auvmpc_navigation_start(&f, x, w), AUVMPC_STATUS_OUT_OF_DOMAIN);
    x[AUVMPC_U] = AUVMPC_R(1.8);
    UNCHANGED(f, copy);
    CHECK_STATUS(auvmpc_navigation_start(&f, x, w), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, out, c), AUVMPC_STATUS_OK);
    CHECK_CLOSE(out[AUVMPC_U], 1.8, 8.0 * (double)AUVMPC_EPS);
    /* ground minus water [0.1, -0.05], rotated to NED */
    CHECK_CLOSE(c[0], 0.1 * cos(0.3) + 0.05 * sin(0.3), 64.0 * (double)AUVMPC_EPS);
    CHECK_CLOSE(c[1], 0.1 * sin(0.3) - 0.05 * cos(0.3), 64.0 * (double)AUVMPC_EPS);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, out, NULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, NULL, c), AUVMPC_STATUS_INVALID_ARGUMENT);

    /* each refused call leaves the filter as it was */
    copy = f;
    CHECK_STATUS(auvmpc_navigation_predict(&f, NULL, in, DT), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_predict(&f, model, NULL, DT), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_navigation_predict(&f, model, in, AUVMPC_R(-0.1)),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_navigation_predict(&f, model, in, AUVMPC_NAVIGATION_DT_MAX * 2),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_navigation_predict(&f, model, in, AUVMPC_BIG * 2),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_navigation_predict(&f, model, in, AUVMPC_R(0.0)), AUVMPC_STATUS_OK);
    UNCHANGED(f, copy);
    {
        auvmpc_real bad_in[AUVMPC_NU] = {AUVMPC_R(127.7), AUVMPC_R(0.0), AUVMPC_R(0.0)};
        bad_in[1] = AUVMPC_BIG * 2;
        CHECK_STATUS(auvmpc_navigation_predict(&f, model, bad_in, DT), AUVMPC_STATUS_NON_FINITE);
    }
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, NULL, w), AUVMPC_STATUS_INVALID_ARGUMENT);
    x[AUVMPC_PSI] = AUVMPC_BIG * 2; /* non-finite by the library's test */
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, x, w), AUVMPC_STATUS_NON_FINITE);
    x[AUVMPC_PSI] = AUVMPC_R(0.3);
    w[1] = -AUVMPC_BIG * 2;
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, x, w), AUVMPC_STATUS_NON_FINITE);
    w[1] = AUVMPC_R(150.0);
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, x, w), AUVMPC_STATUS_OUT_OF_DOMAIN);
    w[1] = AUVMPC_R(0.05);
    x[AUVMPC_X] = AUVMPC_NAVIGATION_POSITION_MAX * 2;
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, x, w), AUVMPC_STATUS_OUT_OF_DOMAIN);
    x[AUVMPC_X] = AUVMPC_R(10.0);
    x[AUVMPC_R] = AUVMPC_R(1000.0);
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, x, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    x[AUVMPC_R] = AUVMPC_R(0.0);
    UNCHANGED(f, copy);

    memset(&m, 0, sizeof m);
    m.heading = AUVMPC_R(0.3);
    m.position_valid = 2;
    CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, &m), AUVMPC_STATUS_INVALID_ARGUMENT);
    m.position_valid = 1;
    m.position[0] = AUVMPC_BIG * 2;
    CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, &m), AUVMPC_STATUS_NON_FINITE);
    m.position_valid = 0; /* an invalid reading's values are ignored, finite or not */
    m.yaw_rate = -AUVMPC_BIG * 2;
    CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, &m), AUVMPC_STATUS_NON_FINITE);
    m.yaw_rate = AUVMPC_R(0.0);
    m.water_valid = 1;
    m.water_velocity[0] = AUVMPC_R(101.0);
    CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, &m), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    UNCHANGED(f, copy);
    m.water_valid = 0;
    CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, &m), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, out, c), AUVMPC_STATUS_OK);
    CHECK(auvmpc_sim_rng_seed(&rng, 0ULL) == AUVMPC_STATUS_OK);
}

/* ---- autopilot.h --------------------------------------------------------------------------- */

/* settings_default: unknown preset or law, NULL; settings_validate: NULL; init: NULL
 * pointers and a count out of range, the autopilot untouched; check: NULL. */
static void autopilot_setup_arguments(const auvmpc_model *model)
{
    auvmpc_autopilot_settings s;
    CHECK_STATUS(auvmpc_autopilot_settings_default((auvmpc_preset)5, AUVMPC_GUIDANCE_LOS, &s),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT,
                                                   (auvmpc_guidance_law)7, &s),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                                   NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_settings_validate(NULL, &detail),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    memset(&autopilot, 0x5a, sizeof autopilot);
    autopilot_copy = autopilot;
    CHECK_STATUS(auvmpc_autopilot_init(NULL, model, &s, fixture_table2, FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, NULL, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, NULL, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &s, NULL, FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &s, fixture_table2, 1),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    UNCHANGED(autopilot, autopilot_copy);
    CHECK_STATUS(auvmpc_autopilot_check(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* start and step: NULL pointers, a NaN measurement and a NaN time; each refused call leaves
 * the autopilot as it was (step writes only the safe command for NON_FINITE). */
static void autopilot_step_arguments(const auvmpc_model *model)
{
    auvmpc_autopilot_settings s;
    auvmpc_autopilot_measurement m;
    auvmpc_autopilot_output out, out_copy;
    const auvmpc_model_current still = {AUVMPC_R(0.0), AUVMPC_R(0.0)};
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
    fixture_measure(x0, &still, &m);
    autopilot_copy = autopilot;
    memset(&out, 0x5a, sizeof out);
    out_copy = out;
    CHECK_STATUS(auvmpc_autopilot_start(NULL, 0, &m), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_start(&autopilot, 0, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_step(NULL, 0, &m, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_step(&autopilot, 0, NULL, &out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_step(&autopilot, 0, &m, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    UNCHANGED(out, out_copy);
    CHECK_STATUS(auvmpc_autopilot_start(&autopilot, (auvmpc_real)NAN, &m),
                 AUVMPC_STATUS_NON_FINITE);
    m.state[AUVMPC_PSI] = (auvmpc_real)NAN;
    CHECK_STATUS(auvmpc_autopilot_start(&autopilot, 0, &m), AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_autopilot_step(&autopilot, 0, &m, &out), AUVMPC_STATUS_NON_FINITE);
    UNCHANGED(autopilot, autopilot_copy);
    CHECK(fixture_in_bounds(model, out.inputs));
}

/* step_sensors: NULL pointers, a flag other than 0/1, a NaN heading (the safe command), a
 * reading beyond the filter's limits, and raw readings with the filter off; nothing changes. */
static void autopilot_sensors_arguments(const auvmpc_model *model)
{
    auvmpc_autopilot_settings s;
    auvmpc_navigation_sensors r;
    auvmpc_autopilot_output out, out_copy;
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
    memset(&r, 0, sizeof r);
    r.bottom_valid = 1;
    r.bottom_velocity[0] = AUVMPC_R(1.8);
    autopilot_copy = autopilot;
    memset(&out, 0x5a, sizeof out);
    out_copy = out;
    CHECK_STATUS(auvmpc_autopilot_step_sensors(NULL, 0, &r, &out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_step_sensors(&autopilot, 0, NULL, &out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_step_sensors(&autopilot, 0, &r, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    r.position_valid = 2;
    CHECK_STATUS(auvmpc_autopilot_step_sensors(&autopilot, 0, &r, &out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    r.position_valid = 1;
    r.position[0] = AUVMPC_NAVIGATION_POSITION_MAX * AUVMPC_R(2.0);
    CHECK_STATUS(auvmpc_autopilot_step_sensors(&autopilot, 0, &r, &out),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    UNCHANGED(out, out_copy);
    r.position[0] = AUVMPC_R(0.0);
    r.heading = (auvmpc_real)NAN;
    CHECK_STATUS(auvmpc_autopilot_step_sensors(&autopilot, 0, &r, &out),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK(fixture_in_bounds(model, out.inputs));
    UNCHANGED(autopilot, autopilot_copy);
    r.heading = AUVMPC_R(0.0);
    s.navigation.enabled = 0;
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
    autopilot_copy = autopilot;
    CHECK_STATUS(auvmpc_autopilot_step_sensors(&autopilot, 0, &r, &out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    UNCHANGED(autopilot, autopilot_copy);
}

/* update_settings of the autopilot and of the solver: NULL pointers and unmarked objects. */
static void update_settings_arguments(const auvmpc_model *model)
{
    auvmpc_autopilot_settings s;
    static auvmpc_cgmres solver, solver_copy;
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    memset(&autopilot, 0, sizeof autopilot);
    autopilot_copy = autopilot;
    CHECK_STATUS(auvmpc_autopilot_update_settings(NULL, &s, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_autopilot_update_settings(&autopilot, &s, NULL),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    UNCHANGED(autopilot, autopilot_copy);
    memset(&solver, 0, sizeof solver);
    solver_copy = solver;
    CHECK_STATUS(auvmpc_cgmres_update_settings(NULL, &s.solver, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_update_settings(&solver, &s.solver, NULL),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    UNCHANGED(solver, solver_copy);
    CHECK_STATUS(auvmpc_cgmres_init(&solver, model, &s.solver), AUVMPC_STATUS_OK);
    solver_copy = solver;
    CHECK_STATUS(auvmpc_cgmres_update_settings(&solver, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    s.solver.kmax = 0;
    CHECK_STATUS(auvmpc_cgmres_update_settings(&solver, &s.solver, NULL),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    UNCHANGED(solver, solver_copy);
}

/* ---- sim.h ---------------------------------------------------------------------------------- */

/* settings_default and _validate, steps, run and run_world: NULL pointers, a refused setting,
 * a buffer too small; the result untouched. */
static void sim_run_arguments(const auvmpc_model *model)
{
    auvmpc_autopilot_settings s;
    auvmpc_sim_settings c;
    auvmpc_sim_result result, result_copy;
    int steps = 7;
    CHECK_STATUS(auvmpc_sim_settings_default(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    fixture_table2_sim(AUVMPC_R(10.0), &c);
    CHECK_STATUS(auvmpc_sim_settings_validate(NULL, &detail), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_settings_validate(&c, NULL), AUVMPC_STATUS_OK);
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_steps(&autopilot, &c, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_steps(&autopilot, NULL, &steps), AUVMPC_STATUS_INVALID_ARGUMENT);
    c.duration = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_sim_steps(&autopilot, &c, &steps), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(steps == 7);
    c.duration = AUVMPC_R(10.0);
    memset(&result, 0x5a, sizeof result);
    result_copy = result;
    autopilot_copy = autopilot;
    CHECK_STATUS(auvmpc_sim_run(NULL, model, &c, samples, 4, &result),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_run(&autopilot, model, &c, samples, 4, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_run(&autopilot, model, &c, samples, 4, &result),
                 AUVMPC_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(auvmpc_sim_run_world(&autopilot, NULL, &c, NULL, samples, 4, &result),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    UNCHANGED(result, result_copy);
    UNCHANGED(autopilot, autopilot_copy);
}

/* The generator: NULL pointers. The world: NULL pointers, refused settings, a step of 0. */
static void sim_world_arguments(void)
{
    const auvmpc_real cmd[AUVMPC_NU] = {AUVMPC_R(100.0), AUVMPC_R(0.2), AUVMPC_R(-0.25)};
    const auvmpc_real x[AUVMPC_NX] = {AUVMPC_R(10.0), AUVMPC_R(-5.0), AUVMPC_R(0.5),
                                      AUVMPC_R(1.8), AUVMPC_R(0.1), AUVMPC_R(0.01)};
    const auvmpc_real water[2] = {AUVMPC_R(1.7), AUVMPC_R(0.05)};
    const double h = 0.05;
    auvmpc_sim_rng rng;
    auvmpc_sim_world_settings w;
    auvmpc_sim_world_state s;
    auvmpc_sim_raw raw;
    auvmpc_real in[AUVMPC_NU];
    CHECK_STATUS(auvmpc_sim_rng_seed(&rng, 0ULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_rng_seed(NULL, 1ULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_rng_next(&rng, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_rng_normal(NULL, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_rng_uniform(&rng, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_world_settings_default(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(NULL, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    (void)auvmpc_sim_world_settings_default(&w);
    w.raw_sensors = 2;
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_world_start(NULL, &s), AUVMPC_STATUS_INVALID_ARGUMENT);
    (void)auvmpc_sim_world_settings_default(&w);
    w.raw_sensors = 1;
    w.fix_period = AUVMPC_R(1.0);
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_world_actuate(&w, &s, cmd, AUVMPC_R(0.0), in),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_sim_world_actuate(&w, NULL, cmd, (auvmpc_real)h, in),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_sim_world_sense(&w, &s, x, water, AUVMPC_R(0.0), &raw),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_sim_world_measure(&w, &s, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* ---- status.h ------------------------------------------------------------------------------- */

/* Codes out of range are named "unknown" (the functions take plain values: nothing else to
 * refuse). */
static void status_arguments(void)
{
    CHECK(strcmp(auvmpc_status_name(AUVMPC_STATUS_COUNT), "unknown") == 0);
    CHECK(strcmp(auvmpc_status_name((auvmpc_status)-1), "unknown") == 0);
    CHECK(strcmp(auvmpc_status_field_name(AUVMPC_FIELD_COUNT), "unknown") == 0);
    CHECK(strcmp(auvmpc_status_field_name(-1), "unknown") == 0);
    CHECK(strcmp(auvmpc_status_rule_text(AUVMPC_RULE_COUNT), "unknown") == 0);
    CHECK(strcmp(auvmpc_status_rule_text(-1), "unknown") == 0);
}

int main(void)
{
    const auvmpc_model model = fixture_model();
    schedule_setup_arguments(&model);
    schedule_compute_step_arguments(&model);
    estimator_arguments();
    navigation_setup_arguments();
    navigation_filter_arguments(&model);
    autopilot_setup_arguments(&model);
    autopilot_step_arguments(&model);
    autopilot_sensors_arguments(&model);
    update_settings_arguments(&model);
    sim_run_arguments(&model);
    sim_world_arguments();
    status_arguments();
    return check_report("test_arguments_mission");
}
