/**
 * @file sim.h
 * @brief Host-side closed loop: the autopilot flying the plant (with current) for a mission.
 *
 * This is the only module where the plant with current and the controller meet; firmware links
 * everything but this. The runner writes one sample per control step into a caller-provided
 * buffer, so whole missions run in C (ctest) and from Python alike.
 */
#ifndef AUVMPC_SIM_H
#define AUVMPC_SIM_H

#include "auvmpc/autopilot.h"
#include "auvmpc/config.h"
#include "auvmpc/model.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of plant RK4 sub-steps per control period. */
#define AUVMPC_SIM_SUBSTEPS_MAX 100

/** How a mission is simulated. */
typedef struct auvmpc_sim_settings {
    auvmpc_model_current current;               /**< the plant's current (the controller's model has none) */
    auvmpc_real initial_state[AUVMPC_NX]; /**< plant state at start_time */
    auvmpc_real start_time;               /**< s */
    auvmpc_real duration;                 /**< simulated time, s (> 0) */
    int plant_substeps;                   /**< RK4 steps per control period, 1..AUVMPC_SIM_SUBSTEPS_MAX */
    int water_velocity;                   /**< 1: measurements carry the DVL water track */
    int stop_at_completion;               /**< 1: stop at the step that completes the mission */
} auvmpc_sim_settings;

/** One control step of a run. */
typedef struct auvmpc_sim_sample {
    auvmpc_real t;                   /**< s */
    auvmpc_real state[AUVMPC_NX];    /**< plant state the step measured */
    auvmpc_real inputs[AUVMPC_NU];   /**< command applied over the period */
    auvmpc_real psi_d;
    auvmpc_real chi_d;
    auvmpc_real surge_speed_d;
    auvmpc_real thrust_nominal;
    auvmpc_real cross_track;
    auvmpc_real residual;
    auvmpc_real gmres_residual;
    auvmpc_real current[2];          /**< estimated current (NED), m/s */
    auvmpc_real step_time_us;        /**< wall time of the autopilot step, microseconds */
    int active_waypoint;
    int switched;
    int missed;
    int schedule_updated;
    int schedule_feasible;
    int saturated;
    int f_evaluations;
    int status;                      /**< auvmpc_status of the autopilot step */
    int solver_status;               /**< auvmpc_status of the NMPC update */
} auvmpc_sim_sample;

/** Summary of a run. */
typedef struct auvmpc_sim_result {
    int steps;              /**< control steps run */
    int samples;            /**< samples written */
    int completed;          /**< 1 if the mission completed */
    auvmpc_real end_time;   /**< time after the last step, s */
    int out_of_bounds;      /**< commands outside the input bounds (must be 0) */
    int non_finite;         /**< steps with a non-finite command or state (must be 0) */
    int status_counts[AUVMPC_STATUS_COUNT]; /**< autopilot steps per status */
    int plant_status;       /**< auvmpc_status: OK, or the plant integration's failure (run
                                 stopped); an int: enum sizes vary with -fshort-enums */
} auvmpc_sim_result;

/** Fills @p settings with the defaults: no current, at rest at the origin, 1 sub-step,
 *  water velocity measured, stop at completion; duration must still be set. */
auvmpc_status auvmpc_sim_settings_default(auvmpc_sim_settings *settings);

/** Checks run settings field by field in declaration order: current speed finite, >= 0;
 *  direction, initial state, start time finite; duration finite, > 0; plant_substeps in
 *  1..AUVMPC_SIM_SUBSTEPS_MAX; flags 0 or 1.
 * @param[in]  settings settings to check
 * @param[out] detail   the first refused field and its rule, or NULL
 * @return OK, INVALID_ARGUMENT (NULL, a flag), NON_FINITE or OUT_OF_DOMAIN */
auvmpc_status auvmpc_sim_settings_validate(const auvmpc_sim_settings *settings,
                                           auvmpc_status_detail *detail);

/** Runs the closed loop. The autopilot must be freshly initialised (or continued on purpose);
 *  its control period is settings.solver.sampling_time.
 * @param[in,out] autopilot initialised autopilot (NOT_INITIALIZED otherwise)
 * @param[in]     model     the plant's initialised model (may differ from the controller's)
 * @param[in]     settings    run settings
 * @param[out]    samples   buffer of @p capacity samples, or NULL with capacity 0
 * @param[in]     capacity  samples the buffer holds; fewer than the run needs:
 *                          BUFFER_TOO_SMALL before anything runs
 * @param[out]    result    summary
 * @return OK (also when the mission did not complete: see result->completed), or an error */
auvmpc_status auvmpc_sim_run(auvmpc_autopilot *autopilot, const auvmpc_model *model,
                             const auvmpc_sim_settings *settings, auvmpc_sim_sample *samples,
                             int capacity, auvmpc_sim_result *result);

/** Number of control steps a run of @p settings takes at most (for sizing the sample buffer).
 * @return OK, INVALID_ARGUMENT (NULL), NOT_INITIALIZED (autopilot), OUT_OF_DOMAIN (any refused
 *         setting: auvmpc_sim_settings_validate says which) */
auvmpc_status auvmpc_sim_steps(const auvmpc_autopilot *autopilot, const auvmpc_sim_settings *settings,
                               int *steps);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_SIM_H */
