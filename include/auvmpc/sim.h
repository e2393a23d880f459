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
#include "auvmpc/navigation.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of plant RK4 sub-steps per control period. */
#define AUVMPC_SIM_SUBSTEPS_MAX 100

/** How a mission is simulated. */
typedef struct auvmpc_sim_settings {
    auvmpc_model_current current;         /**< the plant's current (not the controller model's) */
    auvmpc_real initial_state[AUVMPC_NX]; /**< plant state at start_time */
    auvmpc_real start_time;               /**< s */
    auvmpc_real duration;                 /**< simulated time, s (> 0) */
    int plant_substeps;                   /**< RK4 steps per period, 1..AUVMPC_SIM_SUBSTEPS_MAX */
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
    auvmpc_real state_estimate[AUVMPC_NX]; /**< the state the autopilot worked with (its
                                                filter's estimate, or its measurement) */
    auvmpc_real step_time_us;        /**< wall time of the autopilot step, microseconds */
    auvmpc_real extension_angle;     /**< S-curve angle in effect, rad (0: on the path) */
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
auvmpc_status auvmpc_sim_steps(const auvmpc_autopilot *autopilot,
                               const auvmpc_sim_settings *settings,
                               int *steps);

/* ---- The world around the controller: plant mismatch, actuators, measurement error ------------
 *
 * auvmpc_sim_run flies an ideal world: the plant receives the command itself and the autopilot
 * the plant's exact state. auvmpc_sim_run_world puts a world between them
 * (docs/WORLD_AND_CAMPAIGN.md):
 *
 *   command -> first-order lag (tau, integrated exactly per plant sub-step h:
 *              y += (1 - exp(-h/tau)) (u - y)) -> rudder rate limit (|dy| <= rate h per sub-step)
 *           -> thrust gain -> plant, held over the RK4 sub-step;
 *   plant state -> white Gaussian noise on x, y, psi, u, v, r (and on the DVL water track, with the
 *              velocity sigma, drawn independently), redrawn every control period -> autopilot.
 *
 * The plant mismatch itself is the plant model passed to the run (the caller builds it from scaled
 * parameters); the thrust gain lives here. The actuators start at the first command (the vehicle
 * is assumed to be running steadily at the start). Random numbers come from auvmpc_sim_rng, seeded
 * from the settings: no global state, no rand(); the integer stream is the same in float and
 * double builds and a Gaussian sample is computed from it in double and then rounded to
 * auvmpc_real, so the same seed gives the same run, bit for bit, in each real type.
 * A world with every field at its default (auvmpc_sim_world_settings_default) flies exactly as
 * auvmpc_sim_run. With raw_sensors = 1 the run senses the plant every period
 * (auvmpc_sim_world_sense) and hands the autopilot the raw readings
 * (auvmpc_autopilot_step_sensors): the autopilot's navigation filter fuses them, so it must be on
 * (settings.navigation.enabled = 1: OUT_OF_DOMAIN otherwise). The simulator never drives a
 * filter itself. */

/** A small seeded generator: splitmix64 (Steele, Lea and Flood 2014) on a 64-bit state. */
typedef struct auvmpc_sim_rng {
    unsigned long long state;
} auvmpc_sim_rng;

/** What the world does; fill with auvmpc_sim_world_settings_default(). Sigmas and lags >= 0. */
typedef struct auvmpc_sim_world_settings {
    auvmpc_real thrust_gain;     /**< plant thrust per newton commanded (> 0; 1: exact) */
    auvmpc_real rudder_rate;     /**< rate limit of each rudder, rad/s (> 0), or 0: none */
    auvmpc_real rudder_tau;      /**< first-order lag of each rudder, s; 0: none */
    auvmpc_real thrust_tau;      /**< first-order lag of the thrust, s; 0: none */
    auvmpc_real noise_position;  /**< sigma on x and y the autopilot receives, m */
    auvmpc_real noise_heading;   /**< sigma on psi, rad */
    auvmpc_real noise_velocity;  /**< sigma on u, v (over ground) and on the water track, m/s */
    auvmpc_real noise_yaw_rate;  /**< sigma on r, rad/s */
    auvmpc_real fix_sigma;       /**< raw position fix: sigma per axis, m */
    auvmpc_real fix_period;      /**< s between fixes (> 0 when raw_sensors) */
    auvmpc_real fix_dropout;     /**< probability that a fix is lost, [0, 1] */
    auvmpc_real heading_sigma;   /**< compass sigma, rad */
    auvmpc_real heading_bias;    /**< compass constant bias, rad */
    auvmpc_real gyro_sigma;      /**< gyro sigma, rad/s */
    auvmpc_real dvl_sigma;       /**< DVL bottom and water track sigma per axis, m/s */
    int raw_sensors;             /**< 1: raw sensors instead of state noise (not both) */
    unsigned long long seed;     /**< seed of every random draw of the run */
} auvmpc_sim_world_settings;

/** The world's state during a run: caller-owned (auvmpc_sim_run_world keeps its own). */
typedef struct auvmpc_sim_world_state {
    auvmpc_real actuators[AUVMPC_NU]; /**< delivered thrust (before the gain) and rudders */
    auvmpc_real fix_timer;            /**< s until the next raw position fix */
    auvmpc_sim_rng rng;
    int started;                      /**< 0 until the first command set the actuators */
    int fixes;                        /**< raw position fixes due so far */
    int dropouts;                     /**< of which lost */
} auvmpc_sim_world_state;

/** One set of raw sensor readings (auvmpc_sim_world_sense); the run hands them to the
 *  navigation filter as an auvmpc_navigation_sensors (bottom track always valid, water track
 *  when the run measures it). */
typedef struct auvmpc_sim_raw {
    auvmpc_real position[2];        /**< x, y fix, m (valid when position_valid) */
    auvmpc_real heading;            /**< compass, rad */
    auvmpc_real yaw_rate;           /**< gyro, rad/s */
    auvmpc_real bottom_velocity[2]; /**< DVL bottom track u, v over ground, m/s */
    auvmpc_real water_velocity[2];  /**< DVL water track u_r, v_r, m/s */
    int position_valid;             /**< 1: a fix arrived in this period */
    int position_due;               /**< 1: a fix was due (arrived or lost) */
} auvmpc_sim_raw;

/** Seeds @p rng (any seed, 0 included). */
auvmpc_status auvmpc_sim_rng_seed(auvmpc_sim_rng *rng, unsigned long long seed);

/** Next 64-bit integer of the stream. */
auvmpc_status auvmpc_sim_rng_next(auvmpc_sim_rng *rng, unsigned long long *value);

/** Uniform in (0, 1): ((next >> 11) + 0.5) 2^-53 in double, rounded to auvmpc_real (clamped
 *  inside (0, 1) in float). One integer draw. */
auvmpc_status auvmpc_sim_rng_uniform(auvmpc_sim_rng *rng, auvmpc_real *value);

/** Standard normal by Box-Muller, sqrt(-2 ln u1) cos(2 pi u2) in double from two integer draws
 *  (u1, u2 as in auvmpc_sim_rng_uniform), rounded to auvmpc_real. */
auvmpc_status auvmpc_sim_rng_normal(auvmpc_sim_rng *rng, auvmpc_real *value);

/** The ideal world: thrust gain 1, no lags, no rate limit, no noise, no raw sensors, seed 0. */
auvmpc_status auvmpc_sim_world_settings_default(auvmpc_sim_world_settings *settings);

/** Checks @p settings field by field in declaration order: finite; thrust_gain > 0; rates, lags
 *  and sigmas >= 0; dropout in [0, 1]; raw_sensors 0 or 1, with no state noise and a
 *  fix_period > 0. @p detail (may be NULL) receives the first refused field
 *  (AUVMPC_FIELD_SIM_WORLD_*) and its rule. */
auvmpc_status auvmpc_sim_world_settings_validate(const auvmpc_sim_world_settings *settings,
                                                 auvmpc_status_detail *detail);

/** Starts a world: seeds the generator from settings->seed, actuators unset, fix due now. */
auvmpc_status auvmpc_sim_world_start(const auvmpc_sim_world_settings *settings,
                                     auvmpc_sim_world_state *state);

/** Advances the actuators by @p h (> 0) toward @p command and writes what the plant receives
 *  over that sub-step: [thrust_gain * thrust, delta2, delta4]. The first call sets the
 *  actuators to the command. */
auvmpc_status auvmpc_sim_world_actuate(const auvmpc_sim_world_settings *settings,
                                       auvmpc_sim_world_state *state,
                                       const auvmpc_real command[AUVMPC_NU], auvmpc_real h,
                                       auvmpc_real plant_inputs[AUVMPC_NU]);

/** Adds the state noise to @p measurement in place (draws x, y, psi, u, v, r, then the two
 *  water-track components when the measurement has them). No draw when every sigma is 0. */
auvmpc_status auvmpc_sim_world_measure(const auvmpc_sim_world_settings *settings,
                                       auvmpc_sim_world_state *state,
                                       auvmpc_autopilot_measurement *measurement);

/** The raw sensors over one control period @p dt (> 0) for the plant state @p x and its true
 *  water track @p water_velocity: a position fix when its timer runs out (lost with probability
 *  fix_dropout), compass with bias, gyro, DVL bottom and water track. */
auvmpc_status auvmpc_sim_world_sense(const auvmpc_sim_world_settings *settings,
                                     auvmpc_sim_world_state *state, const auvmpc_real x[AUVMPC_NX],
                                     const auvmpc_real water_velocity[2], auvmpc_real dt,
                                     auvmpc_sim_raw *raw);

/** auvmpc_sim_run in the world @p world (NULL: the ideal world, the same as auvmpc_sim_run).
 *  @p plant is the plant's model (for a model mismatch, built from other parameters than the
 *  autopilot's). */
auvmpc_status auvmpc_sim_run_world(auvmpc_autopilot *autopilot, const auvmpc_model *plant,
                                   const auvmpc_sim_settings *settings,
                                   const auvmpc_sim_world_settings *world,
                                   auvmpc_sim_sample *samples, int capacity,
                                   auvmpc_sim_result *result);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_SIM_H */
