/* The Table 2 mission flown in C: completes, arrives close to schedule, commands in bounds. */
#include "auvmpc/sim.h"
#include "check.h"
#include "fixture.h"

#define MAX_SAMPLES 30000

static auvmpc_autopilot autopilot;
static auvmpc_sim_sample samples[MAX_SAMPLES];

static void fly(auvmpc_preset preset, auvmpc_guidance_law law, double max_lag_allowed)
{
    const auvmpc_guidance_waypoint *waypoints = fixture_table2;
    const int count = FIXTURE_TABLE2_COUNT;
    const auvmpc_model model = fixture_model();
    auvmpc_autopilot_settings settings;
    auvmpc_sim_settings config;
    auvmpc_sim_result result;
    double max_lag = 0.0, sum_sq = 0.0;
    int i, reached = 0;
    fixture_table2_settings(preset, law, &settings);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, &model, &settings, waypoints, count),
                 AUVMPC_STATUS_OK);
    fixture_table2_sim(waypoints[count - 1].t + AUVMPC_R(120.0), &config);
    CHECK_STATUS(auvmpc_sim_run(&autopilot, &model, &config, samples, MAX_SAMPLES, &result),
                 AUVMPC_STATUS_OK);
    for (i = 1; i < count; ++i) {
        int got = 0, missed = 0;
        auvmpc_real when = 0;
        CHECK_STATUS(auvmpc_guidance_manager_arrival(&autopilot.manager, i, &got, &when, &missed),
                     AUVMPC_STATUS_OK);
        if (got) {
            const double lag = (double)(when - waypoints[i].t);
            ++reached;
            sum_sq += lag * lag;
            if (fabs(lag) > max_lag) {
                max_lag = fabs(lag);
            }
            printf("  wp %2d scheduled %7.1f actual %7.1f lag %+6.2f%s\n", i + 1,
                   (double)waypoints[i].t, (double)when, lag, missed ? " (missed)" : "");
        }
    }
    printf("%s %s: completed %d, steps %d, max |lag| %.2f s, rms %.2f s, out of bounds %d\n",
           preset == AUVMPC_PRESET_PAPER ? "paper" : "default",
           law == AUVMPC_GUIDANCE_LOS ? "los" : "pp", result.completed, result.steps, max_lag,
           sqrt(sum_sq / (reached > 0 ? reached : 1)), result.out_of_bounds);
    for (i = 0; i < AUVMPC_STATUS_COUNT; ++i) {
        if (result.status_counts[i] > 0) {
            printf("    status %-20s %d\n", auvmpc_status_name((auvmpc_status)i),
                   result.status_counts[i]);
        }
    }
    CHECK(result.completed == 1);
    CHECK(reached == count - 1);
    CHECK(result.out_of_bounds == 0);
    CHECK(result.non_finite == 0);
    /* The solver never needed its recovery on this mission. */
    CHECK(result.status_counts[AUVMPC_STATUS_RECOVERED] == 0);
    CHECK(result.status_counts[AUVMPC_STATUS_DIVERGED] == 0);
    CHECK(max_lag <= max_lag_allowed);
    if (preset == AUVMPC_PRESET_DEFAULT) {
        /* No weaving: 113-133 s after the switch at WP 2 (on the 463 m leg to WP 3) the
         * rudders are still. The paper's heading weight with LOS left +-1 deg there. */
        double rudder = 0.0;
        for (i = 0; i < result.samples; ++i) {
            if (samples[i].t > AUVMPC_R(300.0) && samples[i].t < AUVMPC_R(320.0) &&
                fabs((double)samples[i].inputs[AUVMPC_D2]) > rudder) {
                rudder = fabs((double)samples[i].inputs[AUVMPC_D2]);
            }
        }
        printf("    max |delta2| in 300-320 s: %.3f deg\n", rudder * 57.29577951308232);
        CHECK(rudder * 57.29577951308232 < 0.1);
    }
}

int main(void)
{
    fly(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, 1.0);
    fly(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_PURE_PURSUIT, 2.0);
    fly(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_LOS, 10.0);
    fly(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_PURE_PURSUIT, 10.0);
    return check_report("test_mission");
}
