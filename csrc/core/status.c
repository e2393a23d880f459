#include "auvmpc/status.h"

const char *auvmpc_status_name(auvmpc_status status)
{
    /* Indexed by the enum value; a const table, not a mutable global. */
    static const char *const names[AUVMPC_STATUS_COUNT] = {
        "ok",
        "invalid_argument",
        "non_finite",
        "out_of_domain",
        "not_positive_definite",
        "not_initialized",
        "no_solution",
        "saturated",
        "not_converged",
        "diverged",
        "recovered",
        "schedule_infeasible",
        "mission_complete",
        "buffer_too_small",
    };
    /* Through an int: with short enums (arm-none-eabi) the enum is unsigned and a direct
     * comparison with 0 would be always false (-Wtype-limits). */
    const int code = (int)status;
    if (code < 0 || code >= (int)AUVMPC_STATUS_COUNT) {
        return "unknown";
    }
    return names[code];
}
