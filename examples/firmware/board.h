/* The board support a firmware image provides, as the example control loop uses it. On the
 * vehicle these wrap the navigation driver's interrupt, the actuator outputs and the idle
 * instruction; board_host.c implements them on a workstation with a simulated vehicle so that
 * ctest can fly the loop (example.firmware_loop). */
#ifndef EXAMPLE_BOARD_H
#define EXAMPLE_BOARD_H

#include "auvmpc/config.h"

/** One navigation solution, as the navigation driver delivers it (10 Hz). */
typedef struct board_navigation {
    auvmpc_real t;                 /**< s, mission clock */
    auvmpc_real state[AUVMPC_NX];  /**< x, y (NED, m), psi (rad), u, v over ground, r */
    auvmpc_real water_velocity[2]; /**< DVL water track, body frame, m/s */
    int has_water_velocity;        /**< 1 when the DVL has water track */
} board_navigation;

typedef void (*board_navigation_callback)(const board_navigation *sample);

void board_init(void);
/** Blocks until the first navigation solution is available and copies it. */
void board_first_navigation(board_navigation *sample);
/** Registers the function the navigation interrupt calls with every solution (10 Hz). */
void board_on_navigation(board_navigation_callback callback);
/** Thrust (N) and rudder angles (rad) to the actuators. */
void board_set_actuators(auvmpc_real thrust, auvmpc_real delta2, auvmpc_real delta4);
/** Sleeps until the next interrupt (WFI); returns 0 when the board is shut down (the host
 *  simulation's end; a vehicle never returns 0). */
int board_wait_for_interrupt(void);
/** One line of telemetry (a UART on the vehicle). */
void board_log(const char *event, int value);

#endif
