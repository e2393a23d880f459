/* The scheduler's arrival-time plan (auvmpc_schedule_compute): the presets, the plan covers its
 * distance (checked against the model's own plant), monotonicity in the deadline, infeasible
 * schedules, a sweep of the domain, the cost, the crab angle in a cross current, how the
 * presets plan, and the settings validate refuses. (Argument refusals of compute and the
 * scheduler: test_arguments_mission.c.) */
#include <string.h>
#include <time.h>

#include "auvmpc/model.h"
#include "auvmpc/schedule.h"
#include "check.h"
#include "fixture.h"

/* Covered distance of the plan against its target: 24 bisections bracket the thrust to
 * 190 N / 2^24 = 1.1e-5 N and the distance moves by at most ~5 m per N (700 s horizon), so
 * double agrees to ~6e-5 m; float adds the rounding of summing 32 steps of a distance of up to
 * 1.2 km at 6e-8 relative (~1e-4 m each). */
#define PLAN_TOL (AUVMPC_USE_FLOAT ? 2e-3 : 2e-4)
/* The plan's 32-step RK4 (steps up to one surge time constant, then extrapolation at the
 * settled speed) against the plant at 0.05 s: the truncation error of the transient, measured
 * at 3.4 mm in double; float's plant steps add ~1e-7 relative per step over up to 14 000 steps. */
#define SIM_TOL (AUVMPC_USE_FLOAT ? 0.05 : 0.02)

/* What the last validate call refused. */
static auvmpc_status_detail detail;

static void test_presets(void)
{
    auvmpc_schedule_settings paper = fixture_schedule_preset(AUVMPC_PRESET_PAPER);
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    CHECK_CLOSE(paper.period, 20.0, 0.0);
    CHECK_CLOSE(def.period, 20.0, 0.0);
    CHECK(paper.distance == AUVMPC_SCHEDULE_DISTANCE_STRAIGHT && paper.use_current == 0 &&
          paper.replan_at_switch == 0);
    CHECK(def.distance == AUVMPC_SCHEDULE_DISTANCE_PATH && def.use_current == 1 &&
          def.replan_at_switch == 1);
    CHECK_CLOSE(def.min_surge_speed, 1.2, 1e-6);
    CHECK(def.rk4_steps >= 1 && def.rk4_steps <= AUVMPC_SCHEDULE_RK4_STEPS_MAX);
    CHECK(def.bisection_iterations >= 1 &&
          def.bisection_iterations <= AUVMPC_SCHEDULE_BISECTIONS_MAX);
}

/* Distance covered by the model's plant (RK4 at 0.05 s, zero rudders, current along the
 * heading) in time T at constant thrust, from water-relative surge u0. */
static double plant_distance(const auvmpc_model *model, double thrust, double T, double u0,
                             double c)
{
    auvmpc_model_current current;
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, 0, 0, 0};
    auvmpc_real in[AUVMPC_NU] = {0, 0, 0};
    auvmpc_model_current *cp = NULL;
    const double dt = 0.05;
    double t = 0.0, travelled = 0.0;
    int k;
    /* The current flows north (along the heading) when c > 0, south when c < 0. */
    current.speed = (auvmpc_real)fabs(c);
    current.direction = c < 0.0 ? AUVMPC_PI : AUVMPC_R(0.0);
    if (fabs(c) > 0.0) {
        cp = &current;
    }
    x[AUVMPC_U] = (auvmpc_real)(u0 + c);
    in[AUVMPC_FT] = (auvmpc_real)thrust;
    for (k = 0; k < 200000 && t < T - 1e-9; ++k) {
        const double h = T - t < dt ? T - t : dt;
        CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, cp, (auvmpc_real)h, x),
                     AUVMPC_STATUS_OK);
        /* Sum the position in double, so that float's rounding of a growing x is not mistaken
         * for an error of the plan. */
        travelled += (double)x[AUVMPC_X];
        x[AUVMPC_X] = 0;
        t += h;
    }
    return travelled;
}

static void test_plan_covers_distance(const auvmpc_model *model)
{
    /* distance, time left, start surge, along-track current */
    static const double cases[][4] = {
        {311.6, 187.0, 1.8, 0.0},   {311.6, 187.0, 0.0, 0.0},  {430.0, 257.0, 1.8, -0.18},
        {65.0, 50.0, 1.8, 0.0},     {65.0, 30.0, 2.5, 0.1},    {465.0, 272.3, 1.2, 0.18},
        {1200.0, 700.0, 1.8, -0.1}, {2.0, 1.5, 1.2, 0.0},      {500.0, 200.0, 2.4, 0.0}};
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    double worst_plan = 0.0, worst_sim = 0.0;
    int i;
    for (i = 0; i < (int)(sizeof cases / sizeof cases[0]); ++i) {
        auvmpc_schedule_request r =
            fixture_request(cases[i][0], cases[i][1], cases[i][2], cases[i][3]);
        auvmpc_schedule_plan plan;
        double d;
        CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan), AUVMPC_STATUS_OK);
        CHECK(plan.feasible && plan.reason == AUVMPC_SCHEDULE_ON_TIME);
        CHECK_CLOSE(plan.covered, cases[i][0], PLAN_TOL * (1.0 + cases[i][0] / 1000.0));
        CHECK(plan.thrust >= model->p.F_T_min && plan.thrust <= model->p.F_T_max);
        CHECK(plan.surge_speed >= s.min_surge_speed);
        CHECK(plan.simulations == 3 + s.bisection_iterations);
        d = plant_distance(model, (double)plan.thrust, cases[i][1], cases[i][2], cases[i][3]);
        CHECK_CLOSE(d, cases[i][0], SIM_TOL);
        if (fabs((double)plan.covered - cases[i][0]) > worst_plan) {
            worst_plan = fabs((double)plan.covered - cases[i][0]);
        }
        if (fabs(d - cases[i][0]) > worst_sim) {
            worst_sim = fabs(d - cases[i][0]);
        }
        /* u_d is the steady speed of F_Tn. */
        {
            auvmpc_real f;
            CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, plan.surge_speed, &f),
                         AUVMPC_STATUS_OK);
            CHECK_CLOSE(f, plan.thrust, AUVMPC_USE_FLOAT ? 1e-3 : 1e-9);
        }
    }
    printf("plan vs target: max %.2e m; plant at 0.05 s vs target: max %.2e m\n", worst_plan,
           worst_sim);
}

/* A later deadline never asks for more speed; more distance never for less. */
static void test_monotone(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_schedule_plan prev, plan;
    int k, strict = 0, violations = 0, feasible = 0;
    memset(&prev, 0, sizeof prev);
    memset(&plan, 0, sizeof plan);
    for (k = 0; k <= 1200; ++k) {
        const double T = 100.0 + 0.5 * k; /* 100 .. 700 s for 400 m: late, on time, early */
        auvmpc_schedule_request r = fixture_request(400.0, T, 1.8, -0.1);
        auvmpc_status st = auvmpc_schedule_compute(model, &s, &r, &plan);
        CHECK(st == AUVMPC_STATUS_OK || st == AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
        feasible += plan.feasible;
        if (k > 0) {
            violations += plan.surge_speed > prev.surge_speed || plan.thrust > prev.thrust;
            strict += plan.feasible && prev.feasible && plan.thrust < prev.thrust;
        }
        prev = plan;
    }
    CHECK(violations == 0);
    CHECK(feasible > 100);
    CHECK(strict == feasible - 1); /* strictly decreasing wherever the schedule can be met */
    violations = 0;
    for (k = 0; k <= 400; ++k) {
        auvmpc_schedule_request r = fixture_request(100.0 + 1.0 * k, 200.0, 1.5, 0.05);
        (void)auvmpc_schedule_compute(model, &s, &r, &plan);
        if (k > 0) {
            violations += plan.surge_speed < prev.surge_speed;
        }
        prev = plan;
    }
    CHECK(violations == 0);
}

static void test_infeasible(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_schedule_request r;
    auvmpc_schedule_plan plan;
    auvmpc_real u_max, f_floor;
    CHECK_STATUS(auvmpc_model_steady_surge_speed(model, model->p.F_T_max, &u_max),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, s.min_surge_speed, &f_floor),
                 AUVMPC_STATUS_OK);
    /* Too late: 1000 m in 100 s needs 10 m/s. Full thrust, flagged. */
    r = fixture_request(1000.0, 100.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan),
                 AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
    CHECK(!plan.feasible && plan.reason == AUVMPC_SCHEDULE_TOO_LATE);
    CHECK_CLOSE(plan.thrust, model->p.F_T_max, 0.0);
    CHECK_CLOSE(plan.surge_speed, u_max, 1e-4);
    CHECK(plan.covered < AUVMPC_R(300.0) && plan.simulations == 1);
    /* Past due. */
    r = fixture_request(100.0, -5.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan),
                 AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
    CHECK(plan.reason == AUVMPC_SCHEDULE_PAST_DUE && plan.simulations == 0);
    CHECK_CLOSE(plan.thrust, model->p.F_T_max, 0.0);
    r = fixture_request(100.0, 0.0, 1.8, 0.0); /* exactly due is past due too */
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan),
                 AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
    CHECK(plan.reason == AUVMPC_SCHEDULE_PAST_DUE);
    /* Too early: 50 m in 300 s would need 0.17 m/s; the floor holds 1.2 m/s. */
    r = fixture_request(50.0, 300.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan),
                 AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
    CHECK(plan.reason == AUVMPC_SCHEDULE_TOO_EARLY && plan.simulations == 2);
    CHECK_CLOSE(plan.surge_speed, s.min_surge_speed, 1e-6);
    CHECK_CLOSE(plan.thrust, f_floor, 1e-3);
    /* Already at the circle (negative distance) with time to spare: early. */
    r = fixture_request(-3.0, 10.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan),
                 AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
    CHECK(plan.reason == AUVMPC_SCHEDULE_TOO_EARLY);
    /* Without a floor the same slow schedule is feasible at a low speed. */
    s.min_surge_speed = 0;
    r = fixture_request(50.0, 300.0, 0.2, 0.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan), AUVMPC_STATUS_OK);
    CHECK(plan.surge_speed < AUVMPC_R(0.3));
    /* A floor above the top speed: everything at full thrust, nothing non-finite. */
    s.min_surge_speed = AUVMPC_R(5.0);
    r = fixture_request(300.0, 200.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan),
                 AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
    CHECK(plan.reason == AUVMPC_SCHEDULE_TOO_EARLY);
    CHECK_CLOSE(plan.thrust, model->p.F_T_max, 0.0);
    CHECK_CLOSE(plan.surge_speed, u_max, 1e-4);
}

/* Any request inside the documented domain gives a finite plan within the bounds. */
static void test_domain_sweep(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_real u_max;
    unsigned long seed = 987654321u;
    int k, bad = 0;
    CHECK_STATUS(auvmpc_model_steady_surge_speed(model, model->p.F_T_max, &u_max),
                 AUVMPC_STATUS_OK);
    for (k = 0; k < 2000; ++k) {
        double r[4];
        auvmpc_schedule_request req;
        auvmpc_schedule_plan plan;
        auvmpc_status st;
        int i;
        for (i = 0; i < 4; ++i) { /* uniform in [-1, 1), then cubed to favour small values */
            seed = seed * 1103515245u + 12345u;
            r[i] = (double)((seed >> 8) & 0xFFFFu) / 32768.0 - 1.0;
            r[i] = r[i] * r[i] * r[i];
        }
        req = fixture_request(1e7 * r[0], 1e7 * r[1], 100.0 * r[2], 100.0 * r[3]);
        st = auvmpc_schedule_compute(model, &s, &req, &plan);
        bad += !(st == AUVMPC_STATUS_OK || st == AUVMPC_STATUS_SCHEDULE_INFEASIBLE);
        bad += !(AUVMPC_ISFINITE(plan.thrust) && AUVMPC_ISFINITE(plan.surge_speed) &&
                 AUVMPC_ISFINITE(plan.covered));
        bad += plan.thrust < model->p.F_T_min || plan.thrust > model->p.F_T_max;
        /* The model's own steady-speed search stops at AUVMPC_TOL relative; the plan's uses a
         * fixed-count bisection, so the two top speeds agree to that tolerance. */
        bad += plan.surge_speed < s.min_surge_speed ||
               plan.surge_speed > u_max * (AUVMPC_R(1.0) + AUVMPC_R(10.0) * AUVMPC_TOL);
        bad += plan.simulations > 3 + s.bisection_iterations;
    }
    CHECK(bad == 0);
}

/* Worst-case cost: the largest settings, on a long horizon. */
static void test_cost(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_schedule_request r = fixture_request(1500.0, 900.0, 1.0, 0.1);
    auvmpc_schedule_plan plan;
    clock_t c0;
    double us_default, us_max;
    int k;
    const int reps = 200;
    c0 = clock();
    for (k = 0; k < reps; ++k) {
        r.time_left = (auvmpc_real)(900.0 + 0.01 * k);
        CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan), AUVMPC_STATUS_OK);
    }
    us_default = 1e6 * (double)(clock() - c0) / CLOCKS_PER_SEC / reps;
    CHECK(plan.simulations == 3 + s.bisection_iterations);
    s.rk4_steps = AUVMPC_SCHEDULE_RK4_STEPS_MAX;
    s.bisection_iterations = AUVMPC_SCHEDULE_BISECTIONS_MAX;
    c0 = clock();
    for (k = 0; k < reps; ++k) {
        r.time_left = (auvmpc_real)(900.0 + 0.01 * k);
        CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan), AUVMPC_STATUS_OK);
    }
    us_max = 1e6 * (double)(clock() - c0) / CLOCKS_PER_SEC / reps;
    CHECK(plan.simulations == 3 + AUVMPC_SCHEDULE_BISECTIONS_MAX);
    printf("plan cost: default %d simulations x %d RK4 steps, %.1f us; maxima %d x %d, %.1f us\n",
           3 + fixture_schedule_preset(AUVMPC_PRESET_DEFAULT).bisection_iterations,
           fixture_schedule_preset(AUVMPC_PRESET_DEFAULT).rk4_steps, us_default,
           plan.simulations, s.rk4_steps, us_max);
    /* Fewer steps still plan, less accurately. */
    s.rk4_steps = 4;
    s.bisection_iterations = 8;
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &r, &plan), AUVMPC_STATUS_OK);
    CHECK(plan.simulations == 11);
}

/* A cross current takes the crab angle off the speed along the track: to make good 1.8 m/s
 * along a leg across a 0.5 m/s current the vehicle needs sqrt(1.8^2 + 0.5^2) = 1.868 m/s
 * through the water; started at that speed, the plan holds it (no transient to speak of). */
static void test_cross_current(const auvmpc_model *model)
{
    const auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    const double need = sqrt(1.8 * 1.8 + 0.25);
    auvmpc_schedule_request r = fixture_request(360.0, 200.0, need, 0.0);
    auvmpc_schedule_plan plain, crabbed;
    CHECK_STATUS(auvmpc_schedule_compute(model, &def, &r, &plain), AUVMPC_STATUS_OK);
    r.current_cross = AUVMPC_R(-0.5); /* either side: the same */
    CHECK_STATUS(auvmpc_schedule_compute(model, &def, &r, &crabbed), AUVMPC_STATUS_OK);
    CHECK_CLOSE(plain.surge_speed, 1.8, 2e-3);
    CHECK_CLOSE(crabbed.surge_speed, need, 2e-3);
    CHECK(crabbed.thrust > plain.thrust);
    r.current_cross = AUVMPC_R(2.0) * AUVMPC_SCHEDULE_SPEED_MAX;
    CHECK_STATUS(auvmpc_schedule_compute(model, &def, &r, &crabbed), AUVMPC_STATUS_OUT_OF_DOMAIN);
}

/* Presets differ in their plans as described: on the path both distances agree, but against a
 * head current only the default preset asks for the extra water speed. (The distance modes
 * and the replanning at switches are checked in test_request_build and test_period_clock.) */
static void test_presets_plan_differently(const auvmpc_model *model)
{
    auvmpc_schedule_settings paper = fixture_schedule_preset(AUVMPC_PRESET_PAPER);
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_estimator est;
    auvmpc_schedule_request rp, rd;
    auvmpc_schedule_plan pp, pd;
    auvmpc_real x[AUVMPC_NX];
    const auvmpc_real ground[2] = {AUVMPC_R(1.6), 0};
    const auvmpc_real water[2] = {AUVMPC_R(1.8), 0};
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, ground, water),
                 AUVMPC_STATUS_OK);
    fixture_set_state(x, 0.0, 0.0, 0.0, 1.6, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&paper, &m, 0, x, CURRENT_OF(&est), &rp),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, 0, x, CURRENT_OF(&est), &rd),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(rp.distance, rd.distance, 1e-3); /* on the path both distances agree */
    CHECK_STATUS(auvmpc_schedule_compute(model, &paper, &rp, &pp), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_compute(model, &def, &rd, &pd), AUVMPC_STATUS_OK);
    /* Against a 0.2 m/s head current the default plan needs about 0.2 m/s more water speed. */
    CHECK(pd.surge_speed > pp.surge_speed + AUVMPC_R(0.15));
    CHECK(pd.thrust > pp.thrust);
}

/* Schedule settings refused by validate, with the field, the rule and the bounds. */
static void test_settings_refused(void)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT), bad;
    volatile auvmpc_real zero = 0;
    bad = s;
    bad.rk4_steps = AUVMPC_SCHEDULE_RK4_STEPS_MAX + 1;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_RK4_STEPS &&
          detail.rule == AUVMPC_RULE_CLOSED_RANGE);
    CHECK_CLOSE(detail.low, 1.0, 0.0);
    CHECK_CLOSE(detail.high, (double)AUVMPC_SCHEDULE_RK4_STEPS_MAX, 0.0);
    bad = s;
    bad.bisection_iterations = AUVMPC_SCHEDULE_BISECTIONS_MAX + 1;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_INVALID_ARGUMENT);
    bad = s;
    bad.min_surge_speed = AUVMPC_R(-0.1);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    bad = s;
    bad.min_surge_speed = zero / zero;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_NON_FINITE);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_MIN_SURGE_SPEED &&
          detail.rule == AUVMPC_RULE_FINITE && detail.index == -1);
    bad = s;
    bad.use_current = 2;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_INVALID_ARGUMENT);
    bad = s;
    bad.distance = 9;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_DISTANCE &&
          detail.rule == AUVMPC_RULE_KNOWN_VALUE);
    bad = s;
    bad.step_period = bad.period * AUVMPC_R(2.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&bad, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_STEP_PERIOD &&
          detail.rule == AUVMPC_RULE_CLOSED_RANGE);
    CHECK_CLOSE(detail.high, bad.period, 0.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&s, &detail), AUVMPC_STATUS_OK);
    CHECK(detail.field == AUVMPC_FIELD_NONE && detail.rule == AUVMPC_RULE_NONE);
}

int main(void)
{
    auvmpc_model model = fixture_model();
    test_presets();
    test_plan_covers_distance(&model);
    test_monotone(&model);
    test_infeasible(&model);
    test_domain_sweep(&model);
    test_cost(&model);
    test_cross_current(&model);
    test_presets_plan_differently(&model);
    test_settings_refused();
    return check_report("test_schedule_plan");
}
