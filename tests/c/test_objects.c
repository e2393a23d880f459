/* Objects that their init never made are refused by every function that takes them.
 *
 * For each kind of object (model, guidance manager, scheduler, plan job, current estimator,
 * navigation filter,
 * C/GMRES solver, autopilot) two impostors: a zeroed struct, and a half-filled one (its
 * parameters or settings copied in by hand, init never called). Each is passed to every
 * function that takes that kind of object; the call must return NOT_INITIALIZED and leave the
 * impostor, the other objects and every output byte-for-byte untouched. */
#include <string.h>

#include "auvmpc/auvmpc.h"
#include "auvmpc/sim.h"
#include "check.h"
#include "fixture.h"

/* A short mission consistent with the vehicle (about 1.8 m/s). */
static const auvmpc_guidance_waypoint mission[3] = {
    {AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.0)},
    {AUVMPC_R(120.0), AUVMPC_R(0.0), AUVMPC_R(70.0)},
    {AUVMPC_R(120.0), AUVMPC_R(90.0), AUVMPC_R(125.0)}};
static const auvmpc_real state[AUVMPC_NX] = {AUVMPC_R(1.0), AUVMPC_R(2.0), AUVMPC_R(0.1),
                                             AUVMPC_R(1.5), AUVMPC_R(0.0), AUVMPC_R(0.0)};
static const auvmpc_real inputs[AUVMPC_NU] = {AUVMPC_R(100.0), AUVMPC_R(0.05),
                                              AUVMPC_R(-0.05)};
#define T AUVMPC_R(1.0)

/* The genuine objects (static: the autopilot is tens of kilobytes). */
static auvmpc_model model;
static auvmpc_autopilot_settings settings;
static auvmpc_guidance_manager manager;
static auvmpc_schedule scheduler;
static auvmpc_estimator estimator;
static auvmpc_schedule_job job;
static auvmpc_schedule_request request;
static auvmpc_autopilot autopilot;
static auvmpc_sim_settings sim_settings;

/* Impostors and their snapshots; scratch objects a call may not change. */
static auvmpc_model bad_model, bad_model_copy;
static auvmpc_guidance_manager bad_manager, bad_manager_copy;
static auvmpc_schedule bad_scheduler, bad_scheduler_copy, scheduler_copy;
static auvmpc_schedule_job bad_job, bad_job_copy, job_copy;
static auvmpc_estimator bad_estimator, bad_estimator_copy;
static auvmpc_navigation navigation, bad_navigation, bad_navigation_copy;
static auvmpc_model zero_model; /* zeroed: never initialised */
static auvmpc_cgmres bad_solver, bad_solver_copy;
static auvmpc_autopilot bad_autopilot, bad_autopilot_copy, autopilot_copy;
static auvmpc_sim_sample samples[16], samples_copy[16];

#define SAME(a, b) (memcmp(&(a), &(b), sizeof(a)) == 0)
#define POISON(a) memset(&(a), 0x5a, sizeof(a))
#define NOT_INIT AUVMPC_STATUS_NOT_INITIALIZED

static void make_genuine_objects(void)
{
    model = fixture_model();
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                                   &settings),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_manager_init(&manager, mission, 3, settings.acceptance_radius),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_init(&scheduler), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_init(&estimator, &settings.estimator), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_init(&navigation, &settings.navigation), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_start(&navigation, state, NULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&settings.schedule, &manager, T, state,
                                               CURRENT_OF(&estimator), &request),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_job_start(&job, &model, &settings.schedule, &request),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, &model, &settings, mission, 3),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_settings_default(&sim_settings), AUVMPC_STATUS_OK);
    sim_settings.duration = AUVMPC_R(1.0);
}

/* ---- model ------------------------------------------------------------------------------- */

static void refuse_model(const auvmpc_model *bad)
{
    auvmpc_real out[AUVMPC_NX], out_copy[AUVMPC_NX];
    auvmpc_real jx[AUVMPC_NX * AUVMPC_NX], jx_copy[AUVMPC_NX * AUVMPC_NX];
    auvmpc_real ju[AUVMPC_NX * AUVMPC_NU], ju_copy[AUVMPC_NX * AUVMPC_NU];
    auvmpc_real value, value_copy;
    auvmpc_schedule_plan plan, plan_copy;
    auvmpc_sim_result result, result_copy;
    int done = 7, updated = 7;
    bad_model_copy = *bad;
    POISON(out);
    POISON(jx);
    POISON(ju);
    POISON(value);
    POISON(plan);
    POISON(result);
    memcpy(out_copy, out, sizeof out);
    memcpy(jx_copy, jx, sizeof jx);
    memcpy(ju_copy, ju, sizeof ju);
    value_copy = value;
    plan_copy = plan;
    result_copy = result;

    CHECK_STATUS(auvmpc_model_check(bad), NOT_INIT);
    CHECK_STATUS(auvmpc_model_plant_derivative(bad, state, inputs, NULL, out), NOT_INIT);
    CHECK_STATUS(auvmpc_model_plant_rk4_step(bad, state, inputs, NULL, AUVMPC_R(0.1), out),
                 NOT_INIT);
    CHECK_STATUS(auvmpc_model_controller_derivative(bad, state, inputs, out), NOT_INIT);
    CHECK(memcmp(out, out_copy, sizeof out) == 0);
    CHECK_STATUS(auvmpc_model_controller_jacobians(bad, state, inputs, jx, ju), NOT_INIT);
    CHECK(memcmp(jx, jx_copy, sizeof jx) == 0 && memcmp(ju, ju_copy, sizeof ju) == 0);
    CHECK_STATUS(auvmpc_model_propeller_speed(bad, AUVMPC_R(100.0), &value), NOT_INIT);
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(bad, AUVMPC_R(1.5), &value), NOT_INIT);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(bad, AUVMPC_R(100.0), &value), NOT_INIT);
    CHECK_STATUS(auvmpc_model_turning_radius(bad, AUVMPC_R(1.5), &value), NOT_INIT);
    CHECK_STATUS(auvmpc_model_min_steering_speed(bad, AUVMPC_R(25.0), &value), NOT_INIT);
    CHECK(SAME(value, value_copy));
    scheduler_copy = scheduler;
    CHECK_STATUS(auvmpc_schedule_observe(&scheduler, bad, &settings.schedule, T, AUVMPC_R(1.5),
                                         0, AUVMPC_R(100.0)),
                 NOT_INIT);
    CHECK(SAME(scheduler, scheduler_copy));

    CHECK_STATUS(auvmpc_schedule_compute(bad, &settings.schedule, &request, &plan), NOT_INIT);
    CHECK(SAME(plan, plan_copy));
    POISON(bad_job);
    bad_job_copy = bad_job;
    CHECK_STATUS(auvmpc_schedule_job_start(&bad_job, bad, &settings.schedule, &request),
                 NOT_INIT);
    CHECK(SAME(bad_job, bad_job_copy));
    job_copy = job;
    CHECK_STATUS(auvmpc_schedule_job_step(&job, bad, 1, &done), NOT_INIT);
    CHECK(SAME(job, job_copy) && done == 7);
    scheduler_copy = scheduler;
    CHECK_STATUS(auvmpc_schedule_step(&scheduler, bad, &settings.schedule, &manager, T, state,
                                      CURRENT_OF(&estimator), &updated),
                 NOT_INIT);
    CHECK(SAME(scheduler, scheduler_copy) && updated == 7);

    /* The autopilot refuses to fly a model its init never made. */
    POISON(bad_autopilot);
    bad_autopilot_copy = bad_autopilot;
    CHECK_STATUS(auvmpc_autopilot_init(&bad_autopilot, bad, &settings, mission, 3), NOT_INIT);
    CHECK(SAME(bad_autopilot, bad_autopilot_copy));
    autopilot_copy = autopilot;
    POISON(samples);
    memcpy(samples_copy, samples, sizeof samples);
    CHECK_STATUS(auvmpc_sim_run(&autopilot, bad, &sim_settings, samples, 16, &result), NOT_INIT);
    CHECK(SAME(autopilot, autopilot_copy) && SAME(result, result_copy));
    CHECK(memcmp(samples, samples_copy, sizeof samples) == 0);
    CHECK(SAME(*bad, bad_model_copy));
}

static void test_models(void)
{
    memset(&bad_model, 0, sizeof bad_model);
    refuse_model(&bad_model);
    bad_model.p = model.p; /* the parameters, copied in by hand */
    refuse_model(&bad_model);
    /* everything but the mark of auvmpc_model_init */
    bad_model = model;
    bad_model.magic = 0u;
    refuse_model(&bad_model);
}

/* ---- guidance manager -------------------------------------------------------------------- */

static void refuse_manager(auvmpc_guidance_manager *bad)
{
    auvmpc_guidance_leg leg, leg_copy;
    auvmpc_guidance_output out, out_copy;
    auvmpc_schedule_request req, req_copy;
    auvmpc_real when = AUVMPC_R(7.0);
    int reached = 7, missed = 7, due = 7, updated = 7;
    bad_manager_copy = *bad;
    POISON(leg);
    POISON(out);
    POISON(req);
    leg_copy = leg;
    out_copy = out;
    req_copy = req;
    CHECK_STATUS(auvmpc_guidance_manager_check(bad), NOT_INIT);
    CHECK_STATUS(auvmpc_guidance_manager_active_leg(bad, state[0], state[1], &leg), NOT_INIT);
    CHECK(SAME(leg, leg_copy));
    CHECK_STATUS(auvmpc_guidance_manager_arrival(bad, 0, &reached, &when, &missed), NOT_INIT);
    CHECK(reached == 7 && missed == 7 && when > AUVMPC_R(6.0) && when < AUVMPC_R(8.0));
    CHECK_STATUS(auvmpc_guidance_manager_step(bad, &settings.guidance, T, state, &out), NOT_INIT);
    CHECK(SAME(out, out_copy));
    CHECK_STATUS(auvmpc_schedule_request_build(&settings.schedule, bad, T, state,
                                               CURRENT_OF(&estimator),
                                               &req),
                 NOT_INIT);
    CHECK(SAME(req, req_copy));
    scheduler_copy = scheduler;
    CHECK_STATUS(auvmpc_schedule_is_due(&scheduler, &settings.schedule, bad, T, &due), NOT_INIT);
    CHECK_STATUS(auvmpc_schedule_step(&scheduler, &model, &settings.schedule, bad, T, state,
                                      CURRENT_OF(&estimator), &updated),
                 NOT_INIT);
    CHECK(SAME(scheduler, scheduler_copy) && due == 7 && updated == 7);
    CHECK(SAME(*bad, bad_manager_copy));
}

static void test_managers(void)
{
    int i;
    memset(&bad_manager, 0, sizeof bad_manager);
    refuse_manager(&bad_manager);
    for (i = 0; i < 3; ++i) {
        bad_manager.waypoints[i] = mission[i];
    }
    bad_manager.count = 3;
    bad_manager.active = 1;
    bad_manager.acceptance_radius = settings.acceptance_radius;
    refuse_manager(&bad_manager);
    bad_manager = manager;
    bad_manager.magic = 0u;
    refuse_manager(&bad_manager);
}

/* ---- scheduler and plan job -------------------------------------------------------------- */

static void refuse_scheduler(auvmpc_schedule *bad)
{
    auvmpc_schedule_plan plan;
    int due = 7, updated = 7;
    bad_scheduler_copy = *bad;
    memset(&plan, 0, sizeof plan);
    plan.target = 1;
    CHECK_STATUS(auvmpc_schedule_check(bad), NOT_INIT);
    CHECK_STATUS(auvmpc_schedule_is_due(bad, &settings.schedule, &manager, T, &due), NOT_INIT);
    CHECK_STATUS(auvmpc_schedule_accept(bad, &settings.schedule, T, &plan), NOT_INIT);
    CHECK_STATUS(auvmpc_schedule_step(bad, &model, &settings.schedule, &manager, T, state,
                                      CURRENT_OF(&estimator), &updated),
                 NOT_INIT);
    CHECK_STATUS(auvmpc_schedule_observe(bad, &model, &settings.schedule, T, AUVMPC_R(1.5), 0,
                                         AUVMPC_R(100.0)),
                 NOT_INIT);
    CHECK(due == 7 && updated == 7);
    CHECK(SAME(*bad, bad_scheduler_copy));
}

static void refuse_job(auvmpc_schedule_job *bad)
{
    int done = 7;
    bad_job_copy = *bad;
    CHECK_STATUS(auvmpc_schedule_job_step(bad, &model, 1, &done), NOT_INIT);
    CHECK(done == 7 && SAME(*bad, bad_job_copy));
}

static void test_schedulers(void)
{
    memset(&bad_scheduler, 0, sizeof bad_scheduler);
    refuse_scheduler(&bad_scheduler);
    bad_scheduler.plan.target = -1; /* what init sets, by hand */
    bad_scheduler.next_time = AUVMPC_R(20.0);
    refuse_scheduler(&bad_scheduler);
    bad_scheduler = scheduler;
    bad_scheduler.magic = 0u;
    refuse_scheduler(&bad_scheduler);

    memset(&bad_job, 0, sizeof bad_job);
    refuse_job(&bad_job);
    bad_job.request = request;
    bad_job.iterations = settings.schedule.bisection_iterations;
    bad_job.stage = 1;
    refuse_job(&bad_job);
    bad_job = job;
    bad_job.magic = 0u;
    refuse_job(&bad_job);
}

/* ---- navigation filter ------------------------------------------------------------------- */

static void refuse_navigation(auvmpc_navigation *bad)
{
    const auvmpc_real water[2] = {AUVMPC_R(1.4), AUVMPC_R(0.0)};
    auvmpc_navigation_sensors sensors;
    auvmpc_real out[AUVMPC_NX], out_copy[AUVMPC_NX], c[2], c_copy[2];
    memset(&sensors, 0, sizeof sensors);
    POISON(out);
    POISON(c);
    memcpy(out_copy, out, sizeof out);
    memcpy(c_copy, c, sizeof c);
    bad_navigation_copy = *bad;
    CHECK_STATUS(auvmpc_navigation_check(bad), NOT_INIT);
    CHECK_STATUS(auvmpc_navigation_start(bad, state, water), NOT_INIT);
    CHECK_STATUS(auvmpc_navigation_predict(bad, &model, inputs, AUVMPC_R(0.1)), NOT_INIT);
    CHECK_STATUS(auvmpc_navigation_correct_state(bad, state, water), NOT_INIT);
    CHECK_STATUS(auvmpc_navigation_correct_sensors(bad, &sensors), NOT_INIT);
    CHECK_STATUS(auvmpc_navigation_estimate(bad, out, c), NOT_INIT);
    /* a genuine filter with an impostor model */
    CHECK_STATUS(auvmpc_navigation_predict(&navigation, &zero_model, inputs, AUVMPC_R(0.1)),
                 NOT_INIT);
    CHECK(SAME(*bad, bad_navigation_copy));
    CHECK(memcmp(out, out_copy, sizeof out) == 0 && memcmp(c, c_copy, sizeof c) == 0);
}

static void test_navigation_filters(void)
{
    const auvmpc_navigation before = navigation;
    memset(&bad_navigation, 0, sizeof bad_navigation);
    refuse_navigation(&bad_navigation);
    bad_navigation.settings = settings.navigation;
    bad_navigation.started = 1;
    refuse_navigation(&bad_navigation);
    bad_navigation = navigation;
    bad_navigation.magic = 0u;
    refuse_navigation(&bad_navigation);
    CHECK(SAME(navigation, before));
}

/* ---- current estimator ------------------------------------------------------------------- */

static void refuse_estimator(auvmpc_estimator *bad)
{
    static const auvmpc_real ground[2] = {AUVMPC_R(1.6), AUVMPC_R(0.1)};
    static const auvmpc_real water[2] = {AUVMPC_R(1.5), AUVMPC_R(0.0)};
    auvmpc_schedule_request req, req_copy;
    int updated = 7;
    bad_estimator_copy = *bad;
    POISON(req);
    req_copy = req;
    CHECK_STATUS(auvmpc_estimator_check(bad), NOT_INIT);
    CHECK_STATUS(auvmpc_estimator_update(bad, AUVMPC_R(0.1), AUVMPC_R(0.0), ground, water),
                 NOT_INIT);
    CHECK(SAME(*bad, bad_estimator_copy));
    /* the scheduler takes the current itself: a non-finite one is refused, nothing written */
    {
        const auvmpc_real bad_current[2] = {AUVMPC_R(0.1), (auvmpc_real)NAN};
        CHECK_STATUS(auvmpc_schedule_request_build(&settings.schedule, &manager, T, state,
                                                   bad_current, &req),
                     AUVMPC_STATUS_NON_FINITE);
        CHECK(SAME(req, req_copy));
        scheduler_copy = scheduler;
        CHECK_STATUS(auvmpc_schedule_step(&scheduler, &model, &settings.schedule, &manager, T,
                                          state, bad_current, &updated),
                     AUVMPC_STATUS_NON_FINITE);
        CHECK(SAME(scheduler, scheduler_copy) && updated == 7);
    }
}

static void test_estimators(void)
{
    memset(&bad_estimator, 0, sizeof bad_estimator);
    refuse_estimator(&bad_estimator);
    bad_estimator.time_constant = settings.estimator.time_constant;
    bad_estimator.samples = 3u;
    refuse_estimator(&bad_estimator);
    bad_estimator = estimator;
    bad_estimator.magic = 0u;
    refuse_estimator(&bad_estimator);
}

/* ---- C/GMRES solver ---------------------------------------------------------------------- */

static void refuse_solver(auvmpc_cgmres *bad)
{
    auvmpc_cgmres_reference ref;
    auvmpc_cgmres_output out, out_copy;
    ref.surge_speed = AUVMPC_R(1.5);
    ref.heading = AUVMPC_R(0.2);
    ref.thrust = AUVMPC_R(100.0);
    bad_solver_copy = *bad;
    POISON(out);
    out_copy = out;
    CHECK_STATUS(auvmpc_cgmres_start(bad, T, state, &ref, &out), NOT_INIT);
    CHECK_STATUS(auvmpc_cgmres_update(bad, T, state, &ref, &out), NOT_INIT);
    CHECK(SAME(out, out_copy));
    CHECK(SAME(*bad, bad_solver_copy));
}

static void test_solvers(void)
{
    memset(&bad_solver, 0, sizeof bad_solver);
    refuse_solver(&bad_solver);
    bad_solver.model = model;
    bad_solver.settings = settings.solver;
    refuse_solver(&bad_solver);
    bad_solver = autopilot.solver;
    bad_solver.magic = 0u;
    refuse_solver(&bad_solver);
}

/* ---- autopilot --------------------------------------------------------------------------- */

static void refuse_autopilot(auvmpc_autopilot *bad)
{
    auvmpc_autopilot_measurement m;
    auvmpc_autopilot_output out, out_copy;
    auvmpc_sim_result result, result_copy;
    int steps = 7;
    memset(&m, 0, sizeof m);
    memcpy(m.state, state, sizeof state);
    bad_autopilot_copy = *bad;
    POISON(out);
    POISON(result);
    POISON(samples);
    out_copy = out;
    result_copy = result;
    memcpy(samples_copy, samples, sizeof samples);
    CHECK_STATUS(auvmpc_autopilot_check(bad), NOT_INIT);
    CHECK_STATUS(auvmpc_autopilot_start(bad, T, &m), NOT_INIT);
    CHECK_STATUS(auvmpc_autopilot_step(bad, T, &m, &out), NOT_INIT);
    CHECK(SAME(out, out_copy));
    CHECK_STATUS(auvmpc_sim_steps(bad, &sim_settings, &steps), NOT_INIT);
    CHECK(steps == 7);
    CHECK_STATUS(auvmpc_sim_run(bad, &model, &sim_settings, samples, 16, &result), NOT_INIT);
    CHECK(SAME(result, result_copy) && memcmp(samples, samples_copy, sizeof samples) == 0);
    CHECK(memcmp(bad, &bad_autopilot_copy, sizeof *bad) == 0);
}

static void test_autopilots(void)
{
    memset(&bad_autopilot, 0, sizeof bad_autopilot);
    refuse_autopilot(&bad_autopilot);
    bad_autopilot.solver.model = model;
    bad_autopilot.settings = settings;
    bad_autopilot.manager = manager;
    bad_autopilot.scheduler = scheduler;
    bad_autopilot.estimator = estimator;
    refuse_autopilot(&bad_autopilot);
    bad_autopilot = autopilot;
    bad_autopilot.magic = 0u;
    refuse_autopilot(&bad_autopilot);
}

int main(void)
{
    make_genuine_objects();
    test_models();
    test_managers();
    test_schedulers();
    test_estimators();
    test_navigation_filters();
    test_solvers();
    test_autopilots();
    /* The genuine objects were only read. */
    CHECK_STATUS(auvmpc_model_check(&model), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_manager_check(&manager), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_check(&scheduler), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_check(&estimator), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_check(&navigation), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_check(&autopilot), AUVMPC_STATUS_OK);
    return check_report("test_objects");
}
