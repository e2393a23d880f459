/* board.h on a workstation: the C-AUV#4 simulated with the library's plant model and the
 * Table 2 current, its navigation solution delivered every 0.1 s to the registered callback,
 * the actuator commands held until the next one. One solution (at t = 100 s) is corrupted with
 * a NaN, as a glitching driver would, so that the loop's NON_FINITE path runs too. The board
 * shuts down once the mission is complete or aborted, or after 3000 s.
 * Output: the telemetry lines of board_log (waypoint switches and the like), a summary. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "auvmpc/model.h"
#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"
#include "board.h"

#define PERIOD AUVMPC_R(0.1)
#define END_TIME AUVMPC_R(3000.0)
#define GLITCH_STEP 1000L

static auvmpc_model plant;
static auvmpc_model_current current;
static auvmpc_real x[AUVMPC_NX];
static auvmpc_real command[AUVMPC_NU];
static board_navigation_callback callback;
static long tick;
static int finished;
static long events;

static void navigation(board_navigation *s)
{
    const auvmpc_real rel = current.direction - x[AUVMPC_PSI];
    int i;
    s->t = (auvmpc_real)tick * PERIOD;
    for (i = 0; i < AUVMPC_NX; ++i) {
        s->state[i] = x[i];
    }
    s->water_velocity[0] = x[AUVMPC_U] - current.speed * AUVMPC_COS(rel);
    s->water_velocity[1] = x[AUVMPC_V] - current.speed * AUVMPC_SIN(rel);
    s->has_water_velocity = 1;
}

void board_init(void)
{
    const auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    if (auvmpc_model_init(&plant, &params) != AUVMPC_STATUS_OK) {
        fputs("board: plant model refused\n", stderr);
        finished = 1;
    }
    current.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    memcpy(x, x0, sizeof x);
}

void board_first_navigation(board_navigation *sample) { navigation(sample); }

void board_on_navigation(board_navigation_callback cb) { callback = cb; }

void board_set_actuators(auvmpc_real thrust, auvmpc_real delta2, auvmpc_real delta4)
{
    command[0] = thrust;
    command[1] = delta2;
    command[2] = delta4;
}

void board_log(const char *event, int value)
{
    ++events;
    if (strcmp(event, "command saturated") != 0) { /* 12 of them on Table 2: too chatty */
        printf("[%8.1f s] %s (%d)\n", (double)((auvmpc_real)tick * PERIOD), event, value);
    }
    if (strncmp(event, "mission complete", 16) == 0 || strstr(event, "abort") != NULL) {
        finished = 1;
    }
}

/* One "interrupt" per control period: the navigation solution of the vehicle now, then the
 * vehicle moves for one period under the commands the callback set. */
int board_wait_for_interrupt(void)
{
    board_navigation sample;
    if (finished || (auvmpc_real)tick * PERIOD > END_TIME || callback == NULL) {
        printf("board: shut down at %.1f s, x %.1f m, y %.1f m, %ld events\n",
               (double)((auvmpc_real)tick * PERIOD), (double)x[AUVMPC_X], (double)x[AUVMPC_Y],
               events);
        return 0;
    }
    navigation(&sample);
    if (tick == GLITCH_STEP) {
        sample.state[AUVMPC_PSI] = (auvmpc_real)NAN;
    }
    callback(&sample);
    if (auvmpc_model_plant_rk4_step(&plant, x, command, &current, PERIOD, x) !=
        AUVMPC_STATUS_OK) {
        fputs("board: plant step failed\n", stderr);
        finished = 1;
    }
    ++tick;
    return 1;
}
