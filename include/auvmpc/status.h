/**
 * @file status.h
 * @brief The status codes every public auvmpc function returns, and their names.
 */
#ifndef AUVMPC_STATUS_H
#define AUVMPC_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

/** Result of a call. AUVMPC_STATUS_OK is 0; every other value says what went wrong or what
 *  the call had to do. A call that returns an error leaves its outputs and state untouched,
 *  unless its documentation says otherwise. */
typedef enum auvmpc_status {
    AUVMPC_STATUS_OK = 0,                 /**< success */
    AUVMPC_STATUS_INVALID_ARGUMENT = 1,   /**< null pointer, size out of range, bad setting */
    AUVMPC_STATUS_NON_FINITE = 2,         /**< an input (or a result) is NaN, infinite or huge */
    AUVMPC_STATUS_OUT_OF_DOMAIN = 3,      /**< finite but outside what the function accepts */
    AUVMPC_STATUS_NOT_POSITIVE_DEFINITE = 4, /**< the inertia matrix M is not positive definite */
    AUVMPC_STATUS_NOT_INITIALIZED = 5,    /**< the object was not initialised by its _init */
    AUVMPC_STATUS_NO_SOLUTION = 6,        /**< a bounded search found no root in its bracket */
    AUVMPC_STATUS_SATURATED = 7,          /**< done, but a result was clamped to its bounds */
    AUVMPC_STATUS_NOT_CONVERGED = 8,      /**< an iteration hit its bound before its tolerance */
    AUVMPC_STATUS_DIVERGED = 9,           /**< the solver diverged; last good inputs were kept */
    AUVMPC_STATUS_RECOVERED = 10,         /**< the solver diverged and was re-initialised */
    AUVMPC_STATUS_SCHEDULE_INFEASIBLE = 11, /**< the arrival time cannot be met */
    AUVMPC_STATUS_MISSION_COMPLETE = 12,  /**< the last waypoint was reached */
    AUVMPC_STATUS_BUFFER_TOO_SMALL = 13,  /**< a caller-provided buffer was too small */
    AUVMPC_STATUS_COUNT = 14              /**< number of status codes (not a status) */
} auvmpc_status;

/** The status's name, e.g. "ok" or "non_finite"; "unknown" for a value out of range.
 *  The returned string is static and must not be freed. */
const char *auvmpc_status_name(auvmpc_status status);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_STATUS_H */
