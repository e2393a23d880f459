/* A minimal consumer of auvmpc: builds the shipped vehicle's model from the generated parameter
 * header, evaluates the controller's model once and prints the real type it was compiled with.
 * Exit status 0 on success, 1 on any failure. */

/* The definitions must come from the auvmpc::auvmpc target (config.h would default the real
 * type to double and the sizes to its own defaults). */
#ifndef AUVMPC_USE_FLOAT
#error "auvmpc::auvmpc did not carry its AUVMPC_USE_FLOAT definition"
#endif
#ifndef AUVMPC_HAVE_BUILD_CONFIG
#error "auvmpc::auvmpc did not carry AUVMPC_HAVE_BUILD_CONFIG (the sizes of auvmpc/build_config.h)"
#endif

#include <stdio.h>
#include <string.h>

#include "auvmpc/auvmpc.h"
#include "auvmpc/c_auv4_surrogate.h"

/* |a - b| <= tol without libm. */
static int close_to(auvmpc_real a, auvmpc_real b, auvmpc_real tol)
{
    return (a - b <= tol) && (b - a <= tol);
}

int main(void)
{
    const auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model model;
    /* Straight ahead at 1.8 m/s with 100 N of thrust, below the ~128 N that holds that speed. */
    const auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    const auvmpc_real inputs[AUVMPC_NU] = {AUVMPC_R(100.0), 0, 0};
    auvmpc_real xdot[AUVMPC_NX];
    auvmpc_status status;

    status = auvmpc_model_init(&model, &params);
    if (status != AUVMPC_STATUS_OK) {
        fprintf(stderr, "auvmpc_model_init: %s\n", auvmpc_status_name(status));
        return 1;
    }
    status = auvmpc_model_controller_derivative(&model, x, inputs, xdot);
    if (status != AUVMPC_STATUS_OK) {
        fprintf(stderr, "auvmpc_model_controller_derivative: %s\n", auvmpc_status_name(status));
        return 1;
    }
    /* Kinematics at psi = 0: x_dot = u, y_dot = v, psi_dot = r; and the vehicle slows down. A
     * library built with another real type than this file would fail here. */
    if (!close_to(xdot[AUVMPC_X], AUVMPC_R(1.8), AUVMPC_R(1e-5))
        || !close_to(xdot[AUVMPC_Y], 0, AUVMPC_R(1e-5))
        || !close_to(xdot[AUVMPC_PSI], 0, AUVMPC_R(1e-5)) || !(xdot[AUVMPC_U] < 0)) {
        fprintf(stderr, "unexpected derivative: x' %g, y' %g, psi' %g, u' %g\n",
                (double)xdot[AUVMPC_X], (double)xdot[AUVMPC_Y], (double)xdot[AUVMPC_PSI],
                (double)xdot[AUVMPC_U]);
        return 1;
    }
    printf("status: %s, u' = %g m/s^2\n", auvmpc_status_name(status), (double)xdot[AUVMPC_U]);
    printf("real type: %s\n", AUVMPC_REAL_NAME);
    printf("sizes: N_MAX %d KMAX_MAX %d WAYPOINTS_MAX %d (build_config.h: N_MAX %d)\n",
           AUVMPC_N_MAX, AUVMPC_KMAX_MAX, AUVMPC_WAYPOINTS_MAX, AUVMPC_BUILD_N_MAX);
#ifdef CONSUMER_EXPECTED_N_MAX
    if (AUVMPC_N_MAX != CONSUMER_EXPECTED_N_MAX) {
        fprintf(stderr, "expected AUVMPC_N_MAX %d\n", CONSUMER_EXPECTED_N_MAX);
        return 1;
    }
#endif
#ifdef CONSUMER_EXPECTED_REAL
    if (strcmp(AUVMPC_REAL_NAME, CONSUMER_EXPECTED_REAL) != 0) {
        fprintf(stderr, "expected the real type %s\n", CONSUMER_EXPECTED_REAL);
        return 1;
    }
#endif
    return 0;
}
