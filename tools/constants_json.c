/* Writes the public macros of auvmpc (the values cffi cannot see: #define constants are not in
 * the preprocessed declarations) as one JSON object, for the Python harness:
 *
 *   auvmpc_constants_<real> <output.json>
 *
 * Built by CMake with the same definitions as the harness's shared library of that real type
 * (AUVMPC_USE_FLOAT, the sizes of auvmpc/build_config.h) and run at build time; the output is
 * <build>/pyharness/auvmpc_constants_<real>.json, read by pyharness/constants.py. Keys are the C
 * macro names; reals are the values of auvmpc_real, printed exactly (17 significant digits). */
#include <stdio.h>

#include "auvmpc/auvmpc.h"
#include "auvmpc/sim.h"

#define INT_LIST(X)                                                                            \
    X(AUVMPC_USE_FLOAT)                                                                        \
    X(AUVMPC_N_MAX)                                                                            \
    X(AUVMPC_KMAX_MAX)                                                                         \
    X(AUVMPC_WAYPOINTS_MAX)                                                                    \
    X(AUVMPC_SCHEDULE_RK4_STEPS_MAX)                                                           \
    X(AUVMPC_SCHEDULE_BISECTIONS_MAX)                                                          \
    X(AUVMPC_GMRES_DIM_MAX)                                                                    \
    X(AUVMPC_CGMRES_NZ)                                                                        \
    X(AUVMPC_CGMRES_SATURATED_FT)                                                              \
    X(AUVMPC_CGMRES_SATURATED_D2)                                                              \
    X(AUVMPC_CGMRES_SATURATED_D4)                                                              \
    X(AUVMPC_SIM_SUBSTEPS_MAX)                                                                 \
    X(AUVMPC_NAVIGATION_GATE_RESET_MAX)                                                        \
    X(AUVMPC_NAV_NS)

#define REAL_LIST(X)                                                                           \
    X(AUVMPC_EPS)                                                                              \
    X(AUVMPC_BIG)                                                                              \
    X(AUVMPC_FD_STEP)                                                                          \
    X(AUVMPC_TOL)                                                                              \
    X(AUVMPC_PI)                                                                               \
    X(AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT)                                                       \
    X(AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT)                                               \
    X(AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT)                                                       \
    X(AUVMPC_SCHEDULE_PERIOD_DEFAULT)                                                          \
    X(AUVMPC_SCHEDULE_MIN_SPEED_DEFAULT)                                                       \
    X(AUVMPC_ESTIMATOR_TIME_CONSTANT_DEFAULT)                                                  \
    X(AUVMPC_SCHEDULE_SPAN_MAX)                                                                \
    X(AUVMPC_SCHEDULE_SPEED_MAX)                                                               \
    X(AUVMPC_NAVIGATION_SUBSTEP)                                                               \
    X(AUVMPC_NAVIGATION_DT_MAX)                                                                \
    X(AUVMPC_NAVIGATION_POSITION_MAX)                                                          \
    X(AUVMPC_NAVIGATION_SPEED_MAX)                                                             \
    X(AUVMPC_NAVIGATION_YAW_RATE_MAX)                                                          \
    X(AUVMPC_AUTOPILOT_EXTENSION_ANGLE_LIMIT)                                                  \
    X(AUVMPC_AUTOPILOT_APPROACH_ANGLE_LIMIT)

#define PRINT_INT(name) fprintf(out, ",\n  \"%s\": %ld", #name, (long)(name));
/* The value as auvmpc_real first (a float build rounds the literal), then widened exactly. */
#define PRINT_REAL(name)                                                                       \
    {                                                                                          \
        const auvmpc_real value = (name);                                                      \
        fprintf(out, ",\n  \"%s\": %.17g", #name, (double)value);                              \
    }

int main(int argc, char **argv)
{
    FILE *out;
    if (argc != 2) {
        fprintf(stderr, "usage: %s <output.json>\n", argv[0]);
        return 2;
    }
    out = fopen(argv[1], "w");
    if (out == NULL) {
        perror(argv[1]);
        return 1;
    }
    fprintf(out, "{\n  \"real\": \"%s\"", AUVMPC_REAL_NAME);
    INT_LIST(PRINT_INT)
    REAL_LIST(PRINT_REAL)
    fprintf(out, "\n}\n");
    if (fclose(out) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
