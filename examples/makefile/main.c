/* The Makefile example (examples/README.md, "Without CMake"): an autopilot on the shipped
 * vehicle and the Table 2 waypoints, started and stepped ten times with the vehicle running
 * straight at 1.8 m/s at the start point. It prints the real type and the size of the autopilot
 * as this file sees them (from the installed auvmpc/build_config.h: nothing was defined on the
 * command line) and the first command. Exit status 0 when every step gave a command inside the
 * bounds. */
#include <stdio.h>

#include "auvmpc/auvmpc.h"
#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"

int main(void)
{
    static const auvmpc_guidance_waypoint waypoints[] = AUVMPC_C_AUV4_TABLE2_WAYPOINTS;
    static const auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    static auvmpc_model model;
    static auvmpc_autopilot autopilot;
    auvmpc_autopilot_settings settings;
    auvmpc_autopilot_measurement m = {{0, 0, 0, AUVMPC_R(1.8), 0, 0}, {AUVMPC_R(1.8), 0}, 1};
    auvmpc_autopilot_output out;
    auvmpc_status status;
    int k;

    printf("auvmpc %s, real type %s, sizeof(auvmpc_autopilot) %lu, N_MAX %d\n",
           AUVMPC_BUILD_VERSION, AUVMPC_REAL_NAME, (unsigned long)sizeof autopilot,
           AUVMPC_N_MAX);
    status = auvmpc_model_init(&model, &params);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                                   &settings);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_autopilot_init(&autopilot, &model, &settings, waypoints,
                                       AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_autopilot_start(&autopilot, AUVMPC_R(0.0), &m);
    }
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        fprintf(stderr, "set-up failed: %s\n", auvmpc_status_name(status));
        return 1;
    }
    for (k = 0; k < 10; ++k) {
        status = auvmpc_autopilot_step(&autopilot, (auvmpc_real)k * AUVMPC_R(0.1), &m, &out);
        if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_SATURATED &&
            status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
            fprintf(stderr, "step %d: %s\n", k, auvmpc_status_name(status));
            return 1;
        }
        if (!(out.inputs[0] >= model.p.F_T_min && out.inputs[0] <= model.p.F_T_max)) {
            fprintf(stderr, "step %d: thrust %g out of bounds\n", k, (double)out.inputs[0]);
            return 1;
        }
    }
    printf("after %d steps: F_T %.1f N, u_d %.2f m/s\n", k, (double)out.inputs[0],
           (double)out.surge_speed_d);
    return 0;
}
