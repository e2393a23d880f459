/* sizeof of every workspace struct of auvmpc, two ways:
 *  - as an object file: each array auvmpc_sizeof_<name> has exactly sizeof(<name>) bytes, so
 *    `nm -S` on the object reads the sizes of the target (the M4 cross build) without running;
 *  - as a program (-DAUVMPC_SIZES_MAIN): prints "<name> <bytes>" lines (host, either real).
 * Every size is that of the configured AUVMPC_N_MAX, AUVMPC_KMAX_MAX, AUVMPC_WAYPOINTS_MAX. */
#include "auvmpc/autopilot.h"

#define AUVMPC_SIZES(X)                                                                        \
    X(auvmpc_model)                                                                            \
    X(auvmpc_cgmres)                                                                           \
    X(auvmpc_cgmres_solution)                                                                  \
    X(auvmpc_cgmres_work)                                                                      \
    X(auvmpc_gmres_workspace)                                                                  \
    X(auvmpc_guidance_manager)                                                                 \
    X(auvmpc_schedule)                                                                        \
    X(auvmpc_estimator)                                                                \
    X(auvmpc_autopilot_settings)                                                               \
    X(auvmpc_autopilot)                                                                        \
    X(auvmpc_autopilot_measurement)                                                                      \
    X(auvmpc_autopilot_output)

#define AUVMPC_SIZE_SYMBOL(type) unsigned char auvmpc_sizeof_##type[sizeof(type)];
AUVMPC_SIZES(AUVMPC_SIZE_SYMBOL)

#ifdef AUVMPC_SIZES_MAIN
#include <stdio.h>

#define AUVMPC_SIZE_LINE(type) printf("%s %lu\n", #type, (unsigned long)sizeof(type));
int main(void)
{
    printf("real %s N_MAX %d KMAX_MAX %d WAYPOINTS_MAX %d\n", AUVMPC_REAL_NAME, AUVMPC_N_MAX,
           AUVMPC_KMAX_MAX, AUVMPC_WAYPOINTS_MAX);
    AUVMPC_SIZES(AUVMPC_SIZE_LINE)
    return 0;
}
#endif
