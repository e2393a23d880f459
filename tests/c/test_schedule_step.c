/* The scheduler stepped through a mission (auvmpc_schedule_step, _observe): the surge
 * model's feedback, the period clock, plans spread over steps, their lead and hold, and a
 * closed-loop straight-and-turn mission arriving on time. */
#include <string.h>

#include "auvmpc/estimator.h"
#include "auvmpc/guidance.h"
#include "auvmpc/model.h"
#include "auvmpc/schedule.h"
#include "check.h"
#include "fixture.h"

/* What the last validate call refused. */
static auvmpc_status_detail detail;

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
            (void)auvmpc_schedule_step(&sch, model, &s, &m, t, x, CURRENT_OF(&est), &updated);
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
    test_feedback(&model);
    test_period_clock(&model);
    test_spread_plan(&model);
    test_lead_and_hold(&model);
    test_mission_on_time(&model);
    return check_report("test_schedule_step");
}
