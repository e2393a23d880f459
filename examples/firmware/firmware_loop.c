/* A bare-metal control loop around auvmpc (README "Linking into firmware", docs/EMBEDDED.md): the autopilot is
 * owned statically (no heap, no large stack object), started before the loop, and stepped at
 * 10 Hz from the navigation driver's callback; every status the step can return is handled.
 * The board functions (board.h) are the image's own; board_host.c simulates them for ctest.
 *
 * What the loop does with each status of auvmpc_autopilot_step():
 *   OK, SATURATED, SCHEDULE_INFEASIBLE, RECOVERED  apply the command (always inside the
 *       bounds); log a saturation, a late schedule or a solver recovery
 *   DIVERGED            apply the command (the last good one); 50 in a row (5 s): abort
 *   NON_FINITE          apply the safe command the step wrote (nominal thrust, rudders centred);
 *                       10 bad navigation solutions in a row (1 s): abort
 *   MISSION_COMPLETE    apply the command (zero thrust, rudders centred) and stop stepping
 *   anything else       nothing was written: zero thrust, rudders centred, abort
 * Abort means zero thrust and rudders centred for good (a vehicle would then surface).
 * Waypoints in the telemetry are numbered from 1, as in the paper's Table 2 and every output
 * of the harness (WP1 is the start); output.active_waypoint is the 0-based index. */
#include "auvmpc/autopilot.h"
#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"
#include "board.h"

#define DIVERGED_LIMIT 50
#define NON_FINITE_LIMIT 10
#define WP_NUMBER(index) ((int)(index) + 1) /* the telemetry's waypoint number (from 1) */

typedef enum { APP_RUNNING, APP_COMPLETE, APP_ABORTED } app_state;

/* Everything the controller needs lives here, sized at compile time (sizeof(autopilot) is
 * about 11 KB in float with the default sizes; see the README's "Workspace sizes"). */
static auvmpc_model model;
static auvmpc_autopilot autopilot;
static const auvmpc_guidance_waypoint waypoints[] = AUVMPC_C_AUV4_TABLE2_WAYPOINTS;
static volatile app_state state = APP_RUNNING;
static int diverged_in_a_row;
static int non_finite_in_a_row;

static void safe_stop(const char *why, int status)
{
    board_set_actuators(AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.0));
    board_log(why, status);
    state = APP_ABORTED;
}

static void measurement_of(const board_navigation *sample, auvmpc_autopilot_measurement *m)
{
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        m->state[i] = sample->state[i];
    }
    m->water_velocity[0] = sample->water_velocity[0];
    m->water_velocity[1] = sample->water_velocity[1];
    m->has_water_velocity = sample->has_water_velocity;
}

/* The navigation driver's callback, 10 Hz: one control step per navigation solution. */
static void on_navigation(const board_navigation *sample)
{
    static auvmpc_autopilot_measurement measurement; /* static: off the interrupt's stack */
    static auvmpc_autopilot_output output;
    auvmpc_status status;

    if (state != APP_RUNNING) {
        return;
    }
    measurement_of(sample, &measurement);
    status = auvmpc_autopilot_step(&autopilot, sample->t, &measurement, &output);
    switch (status) {
    case AUVMPC_STATUS_OK:
    case AUVMPC_STATUS_SATURATED:
    case AUVMPC_STATUS_SCHEDULE_INFEASIBLE:
    case AUVMPC_STATUS_RECOVERED:
        board_set_actuators(output.inputs[0], output.inputs[1], output.inputs[2]);
        diverged_in_a_row = 0;
        non_finite_in_a_row = 0;
        if (status == AUVMPC_STATUS_RECOVERED) {
            board_log("solver recovered", status);
        } else if (status == AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
            board_log("schedule cannot be met, steering to WP", WP_NUMBER(output.active_waypoint));
        } else if (status == AUVMPC_STATUS_SATURATED) {
            board_log("command saturated", output.saturated);
        }
        if (output.switched) {
            board_log("waypoint switch, now steering to WP", WP_NUMBER(output.active_waypoint));
        }
        break;
    case AUVMPC_STATUS_DIVERGED:
        board_set_actuators(output.inputs[0], output.inputs[1], output.inputs[2]);
        if (++diverged_in_a_row >= DIVERGED_LIMIT) {
            safe_stop("solver diverged for 5 s: abort", status);
        }
        break;
    case AUVMPC_STATUS_NON_FINITE:
        board_set_actuators(output.inputs[0], output.inputs[1], output.inputs[2]);
        board_log("bad navigation solution, safe command", status);
        if (++non_finite_in_a_row >= NON_FINITE_LIMIT) {
            safe_stop("no navigation for 1 s: abort", status);
        }
        break;
    case AUVMPC_STATUS_MISSION_COMPLETE:
        board_set_actuators(output.inputs[0], output.inputs[1], output.inputs[2]);
        board_log("mission complete at WP", WP_NUMBER(output.active_waypoint));
        state = APP_COMPLETE;
        break;
    case AUVMPC_STATUS_INVALID_ARGUMENT:    /* t went backwards, or a wrong pointer */
    case AUVMPC_STATUS_OUT_OF_DOMAIN:
    case AUVMPC_STATUS_NOT_INITIALIZED:
    case AUVMPC_STATUS_NOT_POSITIVE_DEFINITE: /* never returned by a step */
    case AUVMPC_STATUS_NO_SOLUTION:
    case AUVMPC_STATUS_NOT_CONVERGED:
    case AUVMPC_STATUS_BUFFER_TOO_SMALL:
    case AUVMPC_STATUS_COUNT:
    default:
        safe_stop("autopilot step refused: abort", status);
        break;
    }
}

/* Model, settings, waypoints: validated once, before anything moves. */
static int app_init(void)
{
    static const auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    static auvmpc_autopilot_settings settings;
    auvmpc_status status = auvmpc_model_init(&model, &params);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_autopilot_settings_for_vehicle(AUVMPC_PRESET_DEFAULT,
                                                       AUVMPC_GUIDANCE_LOS, &model, &settings);
    }
    if (status == AUVMPC_STATUS_OK) {
        settings.acceptance_radius = AUVMPC_C_AUV4_TABLE2_ACCEPTANCE_RADIUS;
        status = auvmpc_autopilot_init(&autopilot, &model, &settings, waypoints,
                                       AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT);
    }
    if (status != AUVMPC_STATUS_OK) {
        board_log("autopilot init refused", status);
        return -1;
    }
    return 0;
}

int main(void)
{
    static board_navigation first;
    static auvmpc_autopilot_measurement measurement;
    auvmpc_status status;

    board_init();
    if (app_init() != 0) {
        safe_stop("no mission", 0);
        return 1;
    }
    /* The start-up work (first arrival-time plan, Newton initialisation of the NMPC) before
     * the loop, so that every step of the loop costs about the same. */
    board_first_navigation(&first);
    measurement_of(&first, &measurement);
    status = auvmpc_autopilot_start(&autopilot, first.t, &measurement);
    if (status == AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        board_log("first plan cannot meet the schedule: flying the best plan", status);
    } else if (status != AUVMPC_STATUS_OK) {
        safe_stop("autopilot start refused", status);
        return 1;
    }
    board_on_navigation(on_navigation);
    while (board_wait_for_interrupt()) {
        /* Everything happens in the callback; the main loop only sleeps. */
    }
    board_log(state == APP_COMPLETE ? "end: mission complete" : "end: mission not complete",
              (int)state);
    return state == APP_COMPLETE ? 0 : 1;
}
