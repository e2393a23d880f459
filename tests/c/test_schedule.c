/* Unit tests of the arrival-time scheduler and the current estimator: presets, the plan covers
 * its distance (checked against the model's own plant), monotonicity in the deadline,
 * infeasible schedules, requests from the mission state, the period clock, the estimator,
 * argument validation, and a closed-loop straight-and-turn mission arriving on time. */
#include <string.h>
#include <time.h>

#include "auvmpc/guidance.h"
#include "auvmpc/model.h"
#include "auvmpc/schedule.h"
#include "check.h"
#include "fixture.h"

/* What the last validate call refused. */
static auvmpc_status_detail detail;

/* Covered distance of the plan against its target: 24 bisections bracket the thrust to
 * 190 N / 2^24 = 1.1e-5 N and the distance moves by at most ~5 m per N (700 s horizon), so
 * double agrees to ~6e-5 m; float adds the rounding of summing 32 steps of a distance of up to
 * 1.2 km at 6e-8 relative (~1e-4 m each). */
#define PLAN_TOL (AUVMPC_USE_FLOAT ? 2e-3 : 2e-4)
/* The plan's 32-step RK4 (steps up to one surge time constant, then extrapolation at the
 * settled speed) against the plant at 0.05 s: the truncation error of the transient, measured
 * at 3.4 mm in double; float's plant steps add ~1e-7 relative per step over up to 14 000 steps. */
#define SIM_TOL (AUVMPC_USE_FLOAT ? 0.05 : 0.02)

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
    CHECK_STATUS(auvmpc_schedule_settings_default((auvmpc_preset)5, &def),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_schedule_settings_default(AUVMPC_PRESET_PAPER, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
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

static void test_request_build(void)
{
    auvmpc_schedule_settings paper = fixture_schedule_preset(AUVMPC_PRESET_PAPER);
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_estimator est;
    auvmpc_schedule_request r;
    auvmpc_real x[AUVMPC_NX];
    const auvmpc_real ground[2] = {AUVMPC_R(1.8), AUVMPC_R(0.1)};
    const auvmpc_real water[2] = {AUVMPC_R(2.0), AUVMPC_R(0.1)};
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
    /* Heading north: ground - water = -0.2 m/s surge, a 0.2 m/s current toward the south. */
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, ground, water),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(est.north, -0.2, FIXTURE_EST_TOL);
    CHECK_CLOSE(est.east, 0.0, FIXTURE_EST_TOL);
    /* 100 m along the first leg, 30 m to starboard, heading 30 deg. */
    fixture_set_state(x, 100.0, 30.0, 0.5235988, 1.8, 0.1);
    CHECK_STATUS(auvmpc_schedule_request_build(&paper, &m, AUVMPC_R(50.0), x, &est, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, sqrt(300.0 * 300.0 + 900.0) - 25.0, 1e-3);
    CHECK_CLOSE(r.time_left, 200.0, 1e-4);
    CHECK_CLOSE(r.surge_speed, 1.8, 1e-6);  /* paper: no current */
    CHECK_CLOSE(r.current_along, 0.0, 0.0);
    CHECK(r.target == 1);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, &est, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 400.0 - 25.0 - 100.0 + 30.0, 1e-3);
    /* the current along the displacement to the circle's crossing of the leg (275 m north,
     * 30 m west), over the distance flown: -0.2 m/s x 275 m / 305 m */
    CHECK_CLOSE(r.current_along, -0.2 * 275.0 / 305.0, FIXTURE_EST_TOL);
    CHECK_CLOSE(r.current_cross, 0.0, FIXTURE_EST_TOL);
    CHECK_CLOSE(r.surge_speed, 1.8 + 0.2 * cos(0.5235988), 1e-5); /* u_r = u - u_c */
    /* A current across the leg (0.3 m/s east, the vehicle 30 m east of it): it works against
     * the approach, -0.3 x 30 m over 305 m; to the waypoint (PP) its component along the
     * 275.5 m of the line to the circle, (300, -30) / 301.5 m. */
    {
        auvmpc_estimator cross_est;
        const auvmpc_real g2[2] = {AUVMPC_R(2.0), AUVMPC_R(0.4)};
        auvmpc_schedule_settings pp = def;
        const double line = sqrt(300.0 * 300.0 + 900.0);
        pp.distance = AUVMPC_SCHEDULE_DISTANCE_STRAIGHT;
        CHECK_STATUS(auvmpc_estimator_init(&cross_est, &fixture_tau30), AUVMPC_STATUS_OK);
        fixture_set_state(x, 0.0, 0.0, 0.0, 1.8, 0.1);
        CHECK_STATUS(auvmpc_estimator_update(&cross_est, AUVMPC_R(0.1), 0, g2, water),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(cross_est.east, 0.3, FIXTURE_EST_TOL);
        fixture_set_state(x, 100.0, 30.0, 0.5235988, 1.8, 0.1);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, &cross_est, &r),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(r.current_cross, 0.3, FIXTURE_EST_TOL);
        CHECK_CLOSE(r.current_along, -0.3 * 30.0 / 305.0, FIXTURE_EST_TOL);
        CHECK_STATUS(auvmpc_schedule_request_build(&pp, &m, AUVMPC_R(50.0), x, &cross_est, &r),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(r.distance, line - 25.0, 1e-3);
        CHECK_CLOSE(r.current_along, 0.3 * -30.0 / line, FIXTURE_EST_TOL);
        /* 5 m before the circle's crossing, 24 m off with a 20 m lookahead: the approach
         * length (6.3 m) is shorter than the displacement across (24 m), whose current
         * component would be 0.64 m/s of a 0.3 m/s current; held at the current's speed */
        {
            auvmpc_schedule_settings los = def;
            los.path_lookahead = AUVMPC_R(20.0);
            fixture_set_state(x, 370.0, 24.0, 0.0, 1.8, 0.1);
            CHECK_STATUS(auvmpc_schedule_request_build(&los, &m, AUVMPC_R(50.0), x, &cross_est,
                                                       &r),
                         AUVMPC_STATUS_OK);
            CHECK(r.distance < AUVMPC_R(12.0));
            CHECK_CLOSE(r.current_along, -0.3, FIXTURE_EST_TOL);
        }
    }
    /* No estimator, or one without samples: no current. */
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.current_along, 0.0, 0.0);
    /* Past the circle's crossing of the leg, the path distance is the cross-track part. */
    fixture_set_state(x, 390.0, 30.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 30.0, 1e-4);
}

/* The excess of the kinematic LOS approach from |e| over its along-track part with the
 * lookahead Delta(e) of far ratio f (guidance.h): the integral of (sqrt(e^2 + D^2) - D) / e,
 * by composite Simpson on 20,000 intervals (the reference of the scheduler's quadrature). */
static double approach_reference(double cross, double delta, double f)
{
    const int n = 20000;
    const double h = cross / n;
    double sum = 0.0;
    int i;
    for (i = 0; i <= n; ++i) {
        const double e = i * h;
        const double d = f * delta + (1.0 - f) * delta * exp(-pow(e / (f * delta), 2));
        const double g = e > 0.0 ? (sqrt(e * e + d * d) - d) / e : 0.0;
        sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * g;
    }
    return sum * h / 3.0;
}

/* The path distance with a lookahead: the kinematic LOS approach Delta G(|e| / Delta) instead
 * of |e|, which it approaches for a short lookahead; with a far ratio below 1 the approach of
 * the varying lookahead, within 0.03 m (schedule.h) from 1 m to 300 m off the path. */
static void test_path_lookahead(void)
{
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_schedule_request r;
    auvmpc_real x[AUVMPC_NX];
    const double a = 30.0 / 12.0, root = sqrt(1.0 + a * a);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    fixture_set_state(x, 100.0, 30.0, 0.0, 1.8, 0.0);
    def.path_lookahead = AUVMPC_R(12.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 275.0 + 12.0 * (root - 1.0 - log(0.5 * (1.0 + root))), 1e-3);
    /* a short lookahead: the approach tends to |e| (minus Delta (ln(2 a) - 1 + ln 2)...) */
    def.path_lookahead = AUVMPC_R(0.01);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 305.0, 0.1);
    {
        static const double offsets[] = {1.0, 5.0, 12.0, 30.0, 90.0, 300.0};
        static const double ratios[] = {0.3, 0.5, 0.8};
        int i, j;
        def.path_lookahead = AUVMPC_R(12.0);
        for (j = 0; j < 3; ++j) {
            def.path_lookahead_far_ratio = (auvmpc_real)ratios[j];
            CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OK);
            for (i = 0; i < 6; ++i) {
                fixture_set_state(x, 100.0, offsets[i], 0.0, 1.8, 0.0);
                CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                             AUVMPC_STATUS_OK);
                CHECK_CLOSE(r.distance, 275.0 + approach_reference(offsets[i], 12.0, ratios[j]),
                            AUVMPC_USE_FLOAT ? 0.04 : 0.03);
            }
        }
        /* a ratio of 1 is the constant formula */
        def.path_lookahead_far_ratio = AUVMPC_R(1.0);
        fixture_set_state(x, 100.0, 30.0, 0.0, 1.8, 0.0);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(r.distance, 275.0 + 12.0 * (root - 1.0 - log(0.5 * (1.0 + root))), 1e-3);
        def.path_lookahead_far_ratio = AUVMPC_R(0.0);
        CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail),
                     AUVMPC_STATUS_OUT_OF_DOMAIN);
        CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_PATH_LOOKAHEAD_FAR_RATIO);
        def.path_lookahead_far_ratio = AUVMPC_R(1.0);
    }
    def.path_lookahead = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_PATH_LOOKAHEAD);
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

/* One straight run of @p seconds at constant @p thrust of a surge plant taking @p factor times
 * it, observed every 0.1 s; returns the water-relative speed at the end. */
static double fly_surge(auvmpc_schedule *s, const auvmpc_model *model,
                        const auvmpc_schedule_settings *settings, double *t, double u,
                        double thrust, double factor, double yaw_rate, double seconds)
{
    const int steps = (int)(seconds / 0.1 + 0.5);
    int k, j;
    for (k = 0; k < steps; ++k) {
        CHECK_STATUS(auvmpc_schedule_observe(s, model, settings, (auvmpc_real)*t, (auvmpc_real)u,
                                             (auvmpc_real)yaw_rate, (auvmpc_real)thrust),
                     AUVMPC_STATUS_OK);
        for (j = 0; j < 10; ++j) { /* explicit Euler at 0.01 s: the plant, not the model's sim */
            const double drag =
                (double)auvmpc_model_surge_resistance(model, (auvmpc_real)u);
            u += 0.01 * (factor * thrust - drag) / (double)model->M[0];
        }
        *t += 0.1;
    }
    return u;
}

/* The feedback on the surge model learns a thrust factor from straight runs, ignores turns,
 * and a plan made after it asks for the thrust the water needs. */
static void test_feedback(const auvmpc_model *model)
{
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    const auvmpc_schedule_settings paper = fixture_schedule_preset(AUVMPC_PRESET_PAPER);
    auvmpc_schedule s, untouched;
    double t = 0.0, u = 1.5;
    int n;
    CHECK(def.feedback_period > AUVMPC_R(0.0) && !(paper.feedback_period > AUVMPC_R(0.0)));
    CHECK_STATUS(auvmpc_schedule_init(&s), AUVMPC_STATUS_OK);
    CHECK_CLOSE(s.thrust_factor, 1.0, 0.0);
    /* a turn: no block completes */
    u = fly_surge(&s, model, &def, &t, u, 100.0, 0.8, 0.1, 60.0);
    CHECK(s.blocks == 0u);
    CHECK_CLOSE(s.thrust_factor, 1.0, 0.0);
    /* straight, thrust changing between blocks (transients included): kappa -> 0.8 */
    for (n = 0; n < 12; ++n) {
        u = fly_surge(&s, model, &def, &t, u, n % 2 ? 150.0 : 90.0, 0.8, 0.0, 20.0);
    }
    printf("thrust factor learnt: %.6f after %u blocks\n", (double)s.thrust_factor, s.blocks);
    CHECK(s.blocks >= 10u);
    /* Euler at 0.01 s and the trapezoid at 0.1 s bound the block's integral error ~1e-4 */
    CHECK_CLOSE(s.thrust_factor, 0.8, 2e-3);
    /* the paper preset learns nothing */
    {
        auvmpc_schedule q;
        double tq = 0.0;
        CHECK_STATUS(auvmpc_schedule_init(&q), AUVMPC_STATUS_OK);
        (void)fly_surge(&q, model, &paper, &tq, 1.5, 100.0, 0.8, 0.0, 60.0);
        CHECK(q.blocks == 0u);
    }
    /* The scheduler's first plan with the factor learnt: the water gets the thrust the
     * model's own plan (factor 1, auvmpc_schedule_compute) asks for, at the same u_d. */
    {
        auvmpc_schedule_plan with_model;
        auvmpc_schedule_request req;
        auvmpc_guidance_manager m;
        auvmpc_schedule planner = s;
        auvmpc_real x[AUVMPC_NX];
        int updated = 0;
        CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                     AUVMPC_STATUS_OK);
        fixture_set_state(x, 100.0, 0.0, 0.0, 1.6, 0.0);
        planner.has_plan = 0;
        planner.job_active = 0;
        CHECK_STATUS(auvmpc_schedule_step(&planner, model, &def, &m, AUVMPC_R(50.0), x, NULL,
                                          &updated),
                     AUVMPC_STATUS_OK);
        CHECK(updated);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &req),
                     AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_schedule_compute(model, &def, &req, &with_model), AUVMPC_STATUS_OK);
        /* 24 bisections of the bracket of each: 1e-5 N, scaled by the factor */
        CHECK_CLOSE(planner.thrust_factor * planner.plan.thrust, with_model.thrust,
                    AUVMPC_USE_FLOAT ? 2e-2 : 1e-3);
        CHECK_CLOSE(planner.plan.surge_speed, with_model.surge_speed,
                    AUVMPC_USE_FLOAT ? 1e-4 : 1e-6);
    }
    /* argument errors change nothing */
    untouched = s;
    CHECK_STATUS(auvmpc_schedule_observe(&s, model, &def, (auvmpc_real)NAN, 1, 0, 100),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_schedule_observe(&s, model, &def, 1, 1, 0, AUVMPC_R(1e6)),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_schedule_observe(&s, NULL, &def, 1, 1, 0, 100),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    def.feedback_gain = AUVMPC_R(2.0);
    CHECK_STATUS(auvmpc_schedule_observe(&s, model, &def, 1, 1, 0, 100),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_FEEDBACK_GAIN);
    CHECK(memcmp(&s, &untouched, sizeof s) == 0);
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
    CHECK_STATUS(auvmpc_schedule_request_build(&paper, &m, 0, x, &est, &rp), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, 0, x, &est, &rd), AUVMPC_STATUS_OK);
    CHECK_CLOSE(rp.distance, rd.distance, 1e-3); /* on the path both distances agree */
    CHECK_STATUS(auvmpc_schedule_compute(model, &paper, &rp, &pp), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_compute(model, &def, &rd, &pd), AUVMPC_STATUS_OK);
    /* Against a 0.2 m/s head current the default plan needs about 0.2 m/s more water speed. */
    CHECK(pd.surge_speed > pp.surge_speed + AUVMPC_R(0.15));
    CHECK(pd.thrust > pp.thrust);
}

static void test_period_clock(const auvmpc_model *model)
{
    int preset_index;
    for (preset_index = 0; preset_index < 2; ++preset_index) {
        const auvmpc_preset which = preset_index == 0 ? AUVMPC_PRESET_PAPER : AUVMPC_PRESET_DEFAULT;
        auvmpc_schedule_settings s = fixture_schedule_preset(which);
        auvmpc_guidance_settings gs;
        auvmpc_guidance_manager m;
        auvmpc_schedule sch;
        auvmpc_guidance_output out;
        auvmpc_real x[AUVMPC_NX];
        auvmpc_real t = 0;
        double plan_times[64], expected, t_switch = -1.0, px = 0.0, py = 0.0;
        int n_plans = 0, k, updated;
        s.simulations_per_step = 0; /* whole plans: the clock itself (test_spread_plan) */
        CHECK_STATUS(auvmpc_guidance_settings_default(&gs), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                     AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_schedule_init(&sch), AUVMPC_STATUS_OK);
        /* Drive the legs at 1.5 m/s (on schedule), the time accumulated step by step as a
         * caller would. */
        for (k = 0; k < 4000; ++k) {
            auvmpc_status st;
            fixture_set_state(x, px, py, t_switch < 0.0 ? 0.0 : 1.5707963, 1.5, 0.0);
            st = auvmpc_guidance_manager_step(&m, &gs, t, x, &out);
            CHECK(st == AUVMPC_STATUS_OK);
            if (out.switched) {
                t_switch = (double)t;
            }
            st = auvmpc_schedule_step(&sch, model, &s, &m, t, x, NULL, &updated);
            CHECK(st == AUVMPC_STATUS_OK);
            if (updated && n_plans < 64) {
                plan_times[n_plans++] = (double)t;
            }
            if (t_switch < 0.0) {
                px += 0.15;
            } else {
                py += 0.15;
            }
            t += AUVMPC_R(0.1);
        }
        /* 375 m to the circle at 1.5 m/s: the switch comes at 250 s. */
        CHECK_CLOSE(t_switch, 250.0, 0.15);
        /* Paper: the fixed grid 0, 20, ..., 380 s and nothing extra at the switch. Default:
         * the grid up to the switch, a plan at the switch, then every 20 s from there. */
        expected = 0.0;
        for (k = 0; k < n_plans; ++k) {
            CHECK_CLOSE(plan_times[k], expected, 0.11);
            expected += 20.0;
            if (which == AUVMPC_PRESET_DEFAULT && expected > t_switch &&
                plan_times[k] < t_switch - 0.05) {
                expected = t_switch;
            }
        }
        CHECK(n_plans == (which == AUVMPC_PRESET_PAPER ? 20 : 13 + 1 + 7));
        CHECK(sch.plan.target == 2);
        CHECK(sch.updates == (unsigned int)n_plans);
        CHECK(sch.infeasible == 0u);
    }
}

static void test_estimator(void)
{
    auvmpc_estimator est, before;
    const double cn = 0.194 * cos(-2.740167), ce = 0.194 * sin(-2.740167); /* -157 deg */
    volatile auvmpc_real zero = 0;
    auvmpc_real g[2], w[2];
    double psi = 0.0, e10 = 0.0;
    int k;
    CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
    CHECK(est.samples == 0u);
    /* A biased first sample (+0.1 m/s north), then true samples while the vehicle turns: the
     * estimate decays to the truth with the time constant. */
    for (k = 0; k < 6000; ++k) { /* 600 s at 0.1 s = 20 tau */
        const double bias = k == 0 ? 0.1 : 0.0;
        const double c = cos(psi), s = sin(psi);
        /* Body current = R(psi)^T c; ground = water + body current. */
        w[0] = AUVMPC_R(1.8);
        w[1] = AUVMPC_R(0.05);
        g[0] = (auvmpc_real)(1.8 + c * (cn + bias) + s * ce);
        g[1] = (auvmpc_real)(0.05 - s * (cn + bias) + c * ce);
        CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), (auvmpc_real)psi, g, w),
                     AUVMPC_STATUS_OK);
        if (k == 0) {
            CHECK_CLOSE(est.north, cn + 0.1, FIXTURE_EST_TOL * 10.0); /* first sample taken as is */
        }
        if (k == 300) { /* 30 s = one time constant after the first sample */
            e10 = (double)est.north - cn;
        }
        /* Every 1000th sample is garbage: rejected, the state untouched. */
        if (k % 1000 == 500) {
            before = est;
            g[0] = zero / zero;
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            g[0] = AUVMPC_R(1.0);
            w[1] = AUVMPC_R(1.0) / zero;
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            w[1] = AUVMPC_R(500.0);
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, g, w),
                         AUVMPC_STATUS_OUT_OF_DOMAIN);
            w[1] = 0;
            CHECK_STATUS(auvmpc_estimator_update(&est, zero / zero, 0, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), zero / zero, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            CHECK_STATUS(auvmpc_estimator_update(&est, 0, 0, g, w),
                         AUVMPC_STATUS_OUT_OF_DOMAIN);
            CHECK(memcmp(&est, &before, sizeof est) == 0);
        }
        psi += 0.01;
    }
    /* After one time constant e^-1 of the bias is left. */
    CHECK_CLOSE(e10, 0.1 * exp(-1.0), 1e-4);
    CHECK_CLOSE(est.north, cn, 1e-5);
    CHECK_CLOSE(est.east, ce, 1e-5);
    {
        auvmpc_estimator_settings tau;
        CHECK_STATUS(auvmpc_estimator_settings_default(&tau), AUVMPC_STATUS_OK);
        CHECK_CLOSE(tau.time_constant, 30.0, 0.0);
        tau.time_constant = 0;
        CHECK_STATUS(auvmpc_estimator_settings_validate(&tau, &detail),
                     AUVMPC_STATUS_OUT_OF_DOMAIN);
        CHECK(detail.field == AUVMPC_FIELD_ESTIMATOR_TIME_CONSTANT &&
              detail.rule == AUVMPC_RULE_POSITIVE);
        CHECK_STATUS(auvmpc_estimator_init(&est, &tau), AUVMPC_STATUS_OUT_OF_DOMAIN);
        tau.time_constant = zero / zero;
        CHECK_STATUS(auvmpc_estimator_init(&est, &tau), AUVMPC_STATUS_NON_FINITE);
        CHECK_STATUS(auvmpc_estimator_init(NULL, &fixture_tau30), AUVMPC_STATUS_INVALID_ARGUMENT);
        CHECK_STATUS(auvmpc_estimator_init(&est, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    }
    memset(&before, 0, sizeof before);
    CHECK_STATUS(auvmpc_estimator_update(&before, AUVMPC_R(0.1), 0, g, w),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, NULL, w),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    /* A gap of hours: the gain saturates at 1 instead of evaluating exp of a huge number. */
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(1.0e6), 0, g, w),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(est.north, (double)(g[0] - w[0]), FIXTURE_EST_TOL);
}

static void test_bad_arguments(const auvmpc_model *model)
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
    bad.period = 0;
    CHECK_STATUS(auvmpc_schedule_compute(model, &bad, &r, &plan), AUVMPC_STATUS_OUT_OF_DOMAIN);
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
        auvmpc_estimator stray_est;
        memset(&stray_est, 0, sizeof stray_est);
        CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, &stray_est, &updated),
                     AUVMPC_STATUS_NOT_INITIALIZED);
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

/* A plan spread over steps: done after ceil(simulations / budget) steps, identical to the
 * plan computed at once, anchored at the time it was requested. */
static void test_spread_plan(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_settings gs;
    auvmpc_guidance_manager m;
    auvmpc_schedule sch;
    auvmpc_guidance_output out;
    auvmpc_schedule_request req;
    auvmpc_schedule_plan whole;
    auvmpc_real x[AUVMPC_NX];
    int k, updated = 0, steps_taken = 0;
    const int expected_steps = (3 + s.bisection_iterations + s.simulations_per_step - 1) /
                               s.simulations_per_step;
    CHECK_STATUS(auvmpc_guidance_settings_default(&gs), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_init(&sch), AUVMPC_STATUS_OK);
    fixture_set_state(x, 0.0, 0.0, 0.0, 1.5, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &gs, 0, x, &out), AUVMPC_STATUS_OK);
    /* The first plan is made whole: there is nothing to hold meanwhile. */
    CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, NULL, &updated),
                 AUVMPC_STATUS_OK);
    CHECK(updated == 1 && sch.has_plan);
    /* The next one, due at 20 s, is spread; the state is held at the request's. */
    fixture_set_state(x, 30.0, 0.0, 0.0, 1.5, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&s, &m, AUVMPC_R(20.0), x, NULL, &req),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &req, &whole), AUVMPC_STATUS_OK);
    for (k = 0; k < expected_steps + 5 && steps_taken == 0; ++k) {
        const auvmpc_real t = AUVMPC_R(20.0) + (auvmpc_real)k * AUVMPC_R(0.1);
        CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, t, x, NULL, &updated),
                     AUVMPC_STATUS_OK);
        if (updated) {
            steps_taken = k + 1;
        }
    }
    CHECK(steps_taken == expected_steps);
    CHECK(memcmp(&sch.plan, &whole, sizeof whole) == 0);
    CHECK_CLOSE(sch.next_time, 40.0, 0.01);

    /* With the step period known, the plan is made for when it takes effect: k - 1 periods
     * later, the distance covered meanwhile at the present speed taken off. */
    s.step_period = AUVMPC_R(0.1);
    CHECK_STATUS(auvmpc_schedule_init(&sch), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, 0, x, NULL, &updated),
                 AUVMPC_STATUS_OK);
    {
        const auvmpc_real lead = (auvmpc_real)(expected_steps - 1) * s.step_period;
        req.distance -= req.surge_speed * lead;
        req.time_left -= lead;
    }
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &req, &whole), AUVMPC_STATUS_OK);
    steps_taken = 0;
    for (k = 0; k < expected_steps + 5 && steps_taken == 0; ++k) {
        const auvmpc_real t = AUVMPC_R(20.0) + (auvmpc_real)k * AUVMPC_R(0.1);
        CHECK_STATUS(auvmpc_schedule_step(&sch, model, &s, &m, t, x, NULL, &updated),
                     AUVMPC_STATUS_OK);
        if (updated) {
            steps_taken = k + 1;
        }
    }
    CHECK(steps_taken == expected_steps);
    CHECK(memcmp(&sch.plan, &whole, sizeof whole) == 0);
}

/* Closed loop on a two-leg mission with the plant, a current, LOS, a PD rudder controller and
 * thrust F_Tn (the paper's R_FT = 50 pins F_T to F_Tn, so this is what its NMPC does to the
 * surge): both presets arrive, and the default preset on time. */
static void test_mission_on_time(const auvmpc_model *model)
{
    /* Two legs of 400 m in 230 s and 350 m in 200 s with a 90 deg turn, Table 2's current. */
    static const auvmpc_guidance_waypoint w[3] = {
        {0, 0, 0}, {AUVMPC_R(400.0), 0, AUVMPC_R(230.0)},
        {AUVMPC_R(400.0), AUVMPC_R(350.0), AUVMPC_R(430.0)}};
    const auvmpc_model_current current = {AUVMPC_R(0.194), AUVMPC_R(-2.740167)};
    int which;
    for (which = 0; which < 2; ++which) {
        auvmpc_schedule_settings s = fixture_schedule_preset(which == 0 ? AUVMPC_PRESET_PAPER
                                                       : AUVMPC_PRESET_DEFAULT);
        auvmpc_guidance_settings gs;
        auvmpc_guidance_manager m;
        auvmpc_schedule sch;
        auvmpc_estimator est;
        auvmpc_guidance_output out;
        auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
        auvmpc_real in[AUVMPC_NU] = {0, 0, 0};
        double lag[2] = {1e9, 1e9};
        int k, updated, reached, missed;
        auvmpc_status st = AUVMPC_STATUS_OK;
        CHECK_STATUS(auvmpc_guidance_settings_default(&gs), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, AUVMPC_R(25.0)), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_schedule_init(&sch), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
        for (k = 0; k < 6000 && st != AUVMPC_STATUS_MISSION_COMPLETE; ++k) {
            const auvmpc_real t = (auvmpc_real)(0.1 * k);
            auvmpc_autopilot_measurement dvl;
            double err, d;
            /* The DVL: ground velocity and velocity through the water. */
            fixture_measure(x, &current, &dvl);
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), x[AUVMPC_PSI],
                                                         &x[AUVMPC_U], dvl.water_velocity),
                         AUVMPC_STATUS_OK);
            st = auvmpc_guidance_manager_step(&m, &gs, t, x, &out);
            if (st == AUVMPC_STATUS_MISSION_COMPLETE) {
                break;
            }
            CHECK(st == AUVMPC_STATUS_OK);
            (void)auvmpc_schedule_step(&sch, model, &s, &m, t, x, &est, &updated);
            in[AUVMPC_FT] = sch.plan.thrust;
            err = fixture_wrap((double)(out.ref.psi_d - x[AUVMPC_PSI]));
            d = fixture_pd_rudder(err, (double)x[AUVMPC_R]);
            in[AUVMPC_D2] = (auvmpc_real)d;
            in[AUVMPC_D4] = (auvmpc_real)(-d);
            CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, &current, AUVMPC_R(0.1), x),
                         AUVMPC_STATUS_OK);
        }
        for (k = 1; k <= 2; ++k) {
            auvmpc_real t_arr;
            CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, k, &reached, &t_arr, &missed),
                         AUVMPC_STATUS_OK);
            CHECK(reached && !missed);
            if (reached) {
                lag[k - 1] = (double)(t_arr - w[k].t);
            }
        }
        printf("two-leg mission, %s preset: lags %+.2f s, %+.2f s; %u plans, %u infeasible\n",
               which == 0 ? "paper" : "default", lag[0], lag[1], sch.updates, sch.infeasible);
        CHECK(m.complete);
        if (which == 1) {
            CHECK(fabs(lag[0]) < 1.0 && fabs(lag[1]) < 1.0);
        } else {
            CHECK(fabs(lag[0]) < 10.0 && fabs(lag[1]) < 10.0);
        }
    }
}

/* The pursuit turn (STRAIGHT) built point by point: from the vehicle at the origin heading
 * along x, a turn of radius @p r toward the side of the point (d cos b, d sin b), b in
 * [0, pi], through phi, then the tangent of length L to the point. Returns R phi + L - d for
 * the phi in (0, 2 pi) whose tangent passes through the point (found by bisection on the
 * cross product), checking on the way that the tangent leaves the circle along the heading. */
static double pursuit_by_construction(double r, double d, double b)
{
    const double tx = d * cos(b), ty = d * sin(b);
    double lo = 0.0, hi = 3.141592653589793, phi = 0.0, px, py, len;
    int i;
    /* cross((cos phi, sin phi), T - P(phi)) falls from positive to 0 at the tangent */
    for (i = 0; i < 200; ++i) {
        phi = 0.5 * (lo + hi);
        px = r * sin(phi);
        py = r - r * cos(phi);
        if (cos(phi) * (ty - py) - sin(phi) * (tx - px) > 0.0) {
            lo = phi;
        } else {
            hi = phi;
        }
    }
    px = r * sin(phi);
    py = r - r * cos(phi);
    len = hypot(tx - px, ty - py);
    CHECK(cos(phi) * (tx - px) + sin(phi) * (ty - py) > 0.0); /* ahead, not behind */
    return r * phi + len - d;
}

/* The turn allowance (turn_radius_speed), with R = turn_radius_speed / U: R (dpsi - sin dpsi)
 * with dpsi from the course over ground to the LOS approach course chi_p + atan(-e / Delta)
 * (PATH; the leg's course on it, or without a lookahead), or the Dubins turn toward the
 * waypoint (STRAIGHT), R (dpsi - sin dpsi) far from it; nothing when the vehicle already flies
 * that course; validated like the other distances. */
static void test_turn_allowance(void)
{
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_schedule_settings straight = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_schedule_request plain, turned;
    auvmpc_real x[AUVMPC_NX];
    const double trs = 16.0, u = 1.6, half_pi = 1.5707963267948966;
    const double tol = AUVMPC_USE_FLOAT ? 1e-3 : 1e-9;
    CHECK(!(def.turn_radius_speed > AUVMPC_R(0.0))); /* off unless the autopilot sets it */
    straight.distance = AUVMPC_SCHEDULE_DISTANCE_STRAIGHT;
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    /* on the first leg (course 0), heading north-east... */
    fixture_set_state(x, 100.0, 0.0, 0.5 * half_pi, u, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &plain),
                 AUVMPC_STATUS_OK);
    def.turn_radius_speed = (auvmpc_real)trs;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(turned.distance - plain.distance,
                trs / u * (0.5 * half_pi - sin(0.5 * half_pi)), tol);
    /* ...a crab angle counts: the course over ground is psi + atan2(v, u) */
    fixture_set_state(x, 100.0, 0.0, 0.5 * half_pi, u, -u);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(turned.distance, plain.distance, tol);
    /* along the leg: nothing to add; the slowest speed counted is the floor */
    fixture_set_state(x, 100.0, 0.0, 0.0, 0.05, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(turned.distance, 275.0, 1e-3);
    fixture_set_state(x, 100.0, 0.0, half_pi, 0.05, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - 275.0, trs / (double)def.min_surge_speed * (half_pi - 1.0),
                AUVMPC_USE_FLOAT ? 1e-3 : 1e-6);
    /* STRAIGHT: to the bearing of the waypoint, here 45 deg off a vehicle heading east */
    straight.turn_radius_speed = (auvmpc_real)trs;
    fixture_set_state(x, 100.0, -300.0, 0.0, u, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&straight, &m, AUVMPC_R(50.0), x, NULL,
                                               &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - (sqrt(2.0) * 300.0 - 25.0),
                pursuit_by_construction(trs / u, sqrt(2.0) * 300.0, 0.5 * half_pi),
                AUVMPC_USE_FLOAT ? 2e-3 : 1e-6);
    /* far from the waypoint that is the course formula, to 1.3 % here (R = 10 m, 424 m) */
    CHECK(fabs((double)turned.distance - (sqrt(2.0) * 300.0 - 25.0) -
               trs / u * (0.5 * half_pi - sin(0.5 * half_pi))) < 0.02);
    /* slow, below the preset's floor speed (a floor the autopilot lowers to its steering
     * speed) */
    straight.min_surge_speed = AUVMPC_R(0.5);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&straight, &detail), AUVMPC_STATUS_OK);
    /* behind it: heading away, the turn through more than pi */
    fixture_set_state(x, 400.0, -60.0, -half_pi, 0.64, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&straight, &m, AUVMPC_R(50.0), x, NULL,
                                               &turned),
                 AUVMPC_STATUS_OK);
    CHECK((double)turned.distance - 35.0 > (trs / 0.64) * 3.141592653589793);
    /* near it, where the turn moves the bearing: 60 m off, 90 deg to starboard, R = 25 m
     * (1.6 times the course formula's 14.3 m) */
    fixture_set_state(x, 400.0, -60.0, 0.0, 0.64, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&straight, &m, AUVMPC_R(50.0), x, NULL,
                                               &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - (60.0 - 25.0),
                pursuit_by_construction(trs / 0.64, 60.0, half_pi),
                AUVMPC_USE_FLOAT ? 2e-3 : 1e-6);
    CHECK((double)turned.distance - 35.0 > 1.5 * (trs / 0.64) * (half_pi - 1.0));
    /* PATH off the leg: to the LOS approach course, 10 m to starboard with Delta = 20 m,
     * heading along the leg: atan(10 / 20) to turn */
    def.path_lookahead = AUVMPC_R(20.0);
    fixture_set_state(x, 100.0, 10.0, 0.0, u, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    def.turn_radius_speed = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &plain),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - (double)plain.distance,
                trs / u * (atan(0.5) - sin(atan(0.5))), tol);
    /* with the far ratio 0.5 the approach course is that of Delta(10 m) = 10 + 10 exp(-1) */
    {
        const double approach = atan(10.0 / (10.0 + 10.0 * exp(-1.0)));
        def.path_lookahead_far_ratio = AUVMPC_R(0.5);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &plain),
                     AUVMPC_STATUS_OK);
        def.turn_radius_speed = (auvmpc_real)trs;
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE((double)turned.distance - (double)plain.distance,
                    trs / u * (approach - sin(approach)), tol);
        def.path_lookahead_far_ratio = AUVMPC_R(1.0);
    }
    def.turn_radius_speed = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_TURN_RADIUS_SPEED);
}

/* The leg mission started at rest at the origin and its first plan (made whole) taken. */
static void start_leg_mission(const auvmpc_model *model, const auvmpc_schedule_settings *s,
                              auvmpc_guidance_manager *m, auvmpc_schedule *sch)
{
    auvmpc_guidance_settings gs;
    auvmpc_guidance_output out;
    auvmpc_real x[AUVMPC_NX];
    int updated = 0;
    CHECK_STATUS(auvmpc_guidance_settings_default(&gs), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_manager_init(m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_init(sch), AUVMPC_STATUS_OK);
    fixture_set_state(x, 0.0, 0.0, 0.0, 1.5, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(m, &gs, 0, x, &out), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_step(sch, model, s, m, 0, x, NULL, &updated), AUVMPC_STATUS_OK);
    CHECK(updated == 1);
}

/* Steps of 0.1 s from @p t0 with the state held at @p x until a plan is taken: the number of
 * steps (0 if none within @p max_steps). A taken plan may be infeasible. */
static int steps_until_plan(const auvmpc_model *model, const auvmpc_schedule_settings *s,
                            const auvmpc_guidance_manager *m, auvmpc_schedule *sch,
                            double t0, const auvmpc_real x[AUVMPC_NX], int max_steps)
{
    int k, updated = 0;
    for (k = 0; k < max_steps; ++k) {
        const auvmpc_real t = (auvmpc_real)t0 + (auvmpc_real)k * AUVMPC_R(0.1);
        const auvmpc_status st = auvmpc_schedule_step(sch, model, s, m, t, x, NULL, &updated);
        CHECK(st == AUVMPC_STATUS_OK || (updated && st == AUVMPC_STATUS_SCHEDULE_INFEASIBLE));
        if (updated) {
            return k + 1;
        }
    }
    return 0;
}

/* A spread plan whose bisection stops early (too early: two simulations) takes effect when its
 * led request was made for, not sooner (without wait_for_lead: once done); and with
 * re-planning at the switch, a periodic plan is held back while the vehicle reaches the
 * circle within twice that lead at its present speed. */
static void test_lead_and_hold(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_schedule_settings eager;
    auvmpc_guidance_manager m;
    auvmpc_schedule sch;
    auvmpc_real x[AUVMPC_NX];
    const int expected_steps = (3 + s.bisection_iterations + s.simulations_per_step - 1) /
                               s.simulations_per_step;
    s.step_period = AUVMPC_R(0.1);
    eager = s;
    eager.wait_for_lead = 0;
    CHECK(fixture_schedule_preset(AUVMPC_PRESET_PAPER).wait_for_lead == 0 && s.wait_for_lead == 1);
    /* at 20 s, 300 m along (75 m left, 230 s to go): far too early, found in 2 simulations */
    fixture_set_state(x, 300.0, 0.0, 0.0, 1.5, 0.0);
    start_leg_mission(model, &s, &m, &sch);
    CHECK(steps_until_plan(model, &s, &m, &sch, 20.0, x, expected_steps + 5) == expected_steps);
    CHECK(sch.plan.reason == AUVMPC_SCHEDULE_TOO_EARLY && sch.plan.simulations == 2);
    {
        auvmpc_schedule quick;
        start_leg_mission(model, &eager, &m, &quick);
        CHECK(steps_until_plan(model, &eager, &m, &quick, 20.0, x, expected_steps + 5) == 2);
    }
    /* 5 m from the circle at 1.5 m/s: 3.3 s, inside twice the 2.6 s lead: no periodic plan */
    fixture_set_state(x, 370.0, 0.0, 0.0, 1.5, 0.0);
    CHECK(steps_until_plan(model, &s, &m, &sch, 40.0, x, 60) == 0);
    CHECK(sch.job_active == 0);
    /* 20 m from it (13 s): planned as usual */
    fixture_set_state(x, 355.0, 0.0, 0.0, 1.5, 0.0);
    CHECK(steps_until_plan(model, &s, &m, &sch, 46.0, x, expected_steps + 5) == expected_steps);
    eager.wait_for_lead = 2;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&eager, &detail),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_WAIT_FOR_LEAD);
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
    test_request_build();
    test_path_lookahead();
    test_feedback(&model);
    test_cross_current(&model);
    test_presets_plan_differently(&model);
    test_period_clock(&model);
    test_spread_plan(&model);
    test_turn_allowance();
    test_lead_and_hold(&model);
    test_estimator();
    test_bad_arguments(&model);
    test_mission_on_time(&model);
    return check_report("test_schedule");
}
