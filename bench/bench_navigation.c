/* The navigation filter's cost per control step: STEPS periods of a vehicle turning slowly at
 * 1.8 m/s, each a prediction over 0.1 s, a correction by a navigation state with water track,
 * a correction by raw sensors (a fix every tenth period) and an estimate. Count each call with
 * bash bench/callgrind_navigation.sh (callgrind, one function collected at a time). */
#include <stdio.h>

#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/navigation.h"

#define STEPS 10000

int main(void)
{
    const auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(127.7), AUVMPC_R(-0.05), AUVMPC_R(0.05)};
    static auvmpc_navigation f;
    auvmpc_model model;
    auvmpc_navigation_settings s;
    auvmpc_navigation_sensors m = {{AUVMPC_R(0.0), AUVMPC_R(0.0)}, AUVMPC_R(0.1), AUVMPC_R(0.01),
                                   {AUVMPC_R(1.8), AUVMPC_R(0.01)}, {AUVMPC_R(1.7), AUVMPC_R(0.0)},
                                   0, 1, 1};
    auvmpc_real x[AUVMPC_NX] = {AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.1),
                                AUVMPC_R(1.8), AUVMPC_R(0.01), AUVMPC_R(0.01)};
    auvmpc_real w[2] = {AUVMPC_R(1.7), AUVMPC_R(0.0)}, est[AUVMPC_NX], c[2];
    int k, bad = 0;
    bad |= auvmpc_model_init(&model, &p) != AUVMPC_STATUS_OK;
    bad |= auvmpc_navigation_settings_default(&s) != AUVMPC_STATUS_OK;
    bad |= auvmpc_navigation_init(&f, &s) != AUVMPC_STATUS_OK;
    bad |= auvmpc_navigation_start(&f, x, w) != AUVMPC_STATUS_OK;
    for (k = 0; k < STEPS; ++k) {
        x[AUVMPC_X] += AUVMPC_R(0.18);
        x[AUVMPC_PSI] += AUVMPC_R(0.001);
        m.position[0] = x[AUVMPC_X];
        m.heading = x[AUVMPC_PSI];
        m.position_valid = (k % 10) == 0;
        bad |= auvmpc_navigation_predict(&f, &model, in, AUVMPC_R(0.1)) != AUVMPC_STATUS_OK;
        bad |= auvmpc_navigation_correct_state(&f, x, w) != AUVMPC_STATUS_OK;
        bad |= auvmpc_navigation_correct_sensors(&f, &m) != AUVMPC_STATUS_OK;
        bad |= auvmpc_navigation_estimate(&f, est, c) != AUVMPC_STATUS_OK;
    }
    printf("%d steps, x %.3f m, sizeof(auvmpc_navigation) %u bytes\n", STEPS, (double)est[0],
           (unsigned)sizeof f);
    return bad;
}
