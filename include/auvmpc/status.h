/**
 * @file status.h
 * @brief The status codes every public auvmpc function returns, their names, and the detail a
 *        validate function gives about the first field it refused.
 *
 * A firmware library should say which field is wrong without printing and without carrying
 * strings it never shows: validate functions fill an auvmpc_status_detail with small codes
 * (AUVMPC_FIELD_*, AUVMPC_RULE_*) and the bounds that were broken. The code-to-text tables
 * (auvmpc_status_field_name(), auvmpc_status_rule_text()) live in their own source, linked only
 * into programs that call them (the Python harness, a ground-station tool).
 */
#ifndef AUVMPC_STATUS_H
#define AUVMPC_STATUS_H

#include "auvmpc/config.h"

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

/** Every field a validate function can refuse: X(CODE, "module.field"). One list, so the codes
 *  and their names cannot drift apart. */
#define AUVMPC_FIELD_LIST(X)                                                                  \
    X(NONE, "")                                                                               \
    /* model.h: auvmpc_model_params */                                                        \
    X(MODEL_RHO, "model.rho")                                                                 \
    X(MODEL_M, "model.m")                                                                     \
    X(MODEL_IZ, "model.Iz")                                                                   \
    X(MODEL_XG, "model.xg")                                                                   \
    X(MODEL_X_UDOT, "model.X_udot")                                                           \
    X(MODEL_Y_VDOT, "model.Y_vdot")                                                           \
    X(MODEL_Y_RDOT, "model.Y_rdot")                                                           \
    X(MODEL_N_VDOT, "model.N_vdot")                                                           \
    X(MODEL_N_RDOT, "model.N_rdot")                                                           \
    X(MODEL_X_U, "model.X_u")                                                                 \
    X(MODEL_Y_V, "model.Y_v")                                                                 \
    X(MODEL_Y_R, "model.Y_r")                                                                 \
    X(MODEL_N_V, "model.N_v")                                                                 \
    X(MODEL_N_R, "model.N_r")                                                                 \
    X(MODEL_D_QUAD, "model.D_quad")                                                           \
    X(MODEL_Y_VV, "model.Y_vv")                                                               \
    X(MODEL_Y_RR, "model.Y_rr")                                                               \
    X(MODEL_N_VV, "model.N_vv")                                                               \
    X(MODEL_N_RR, "model.N_rr")                                                               \
    X(MODEL_Y_UV, "model.Y_uv")                                                               \
    X(MODEL_Y_UR, "model.Y_ur")                                                               \
    X(MODEL_N_UV, "model.N_uv")                                                               \
    X(MODEL_N_UR, "model.N_ur")                                                               \
    X(MODEL_C_L, "model.C_L")                                                                 \
    X(MODEL_L_DELTA, "model.l_delta")                                                         \
    X(MODEL_K_T, "model.K_T")                                                                 \
    X(MODEL_D_P, "model.D_p")                                                                 \
    X(MODEL_F_T_MIN, "model.F_T_min")                                                         \
    X(MODEL_F_T_MAX, "model.F_T_max")                                                         \
    X(MODEL_DELTA2_MIN, "model.delta2_min")                                                   \
    X(MODEL_DELTA2_MAX, "model.delta2_max")                                                   \
    X(MODEL_DELTA4_MIN, "model.delta4_min")                                                   \
    X(MODEL_DELTA4_MAX, "model.delta4_max")                                                   \
    X(MODEL_MASS_MATRIX, "model.M")                                                           \
    X(MODEL_DERIVED_GAINS, "model.derived_gains")                                             \
    /* cgmres.h: auvmpc_cgmres_settings */                                                    \
    X(CGMRES_TERMINAL_WEIGHT, "cgmres.weights.terminal")                                      \
    X(CGMRES_STAGE_WEIGHT, "cgmres.weights.stage")                                            \
    X(CGMRES_THRUST_WEIGHT, "cgmres.weights.thrust")                                          \
    X(CGMRES_RUDDER_WEIGHT, "cgmres.weights.rudder")                                          \
    X(CGMRES_DUMMY_WEIGHT, "cgmres.weights.dummy")                                            \
    X(CGMRES_RUDDER_RATE_WEIGHT, "cgmres.weights.rudder_rate")                                \
    X(CGMRES_HORIZON, "cgmres.horizon")                                                       \
    X(CGMRES_HORIZON_STEPS, "cgmres.horizon_steps")                                           \
    X(CGMRES_SAMPLING_TIME, "cgmres.sampling_time")                                           \
    X(CGMRES_ZETA, "cgmres.zeta")                                                             \
    X(CGMRES_HORIZON_GROWTH, "cgmres.horizon_growth")                                         \
    X(CGMRES_KMAX, "cgmres.kmax")                                                             \
    X(CGMRES_GMRES_TOLERANCE, "cgmres.gmres_tolerance")                                       \
    X(CGMRES_NEWTON_ITERATIONS, "cgmres.newton_iterations")                                   \
    X(CGMRES_NEWTON_RESTARTS, "cgmres.newton_restarts")                                       \
    X(CGMRES_NEWTON_TOLERANCE, "cgmres.newton_tolerance")                                     \
    X(CGMRES_DIVERGENCE_RESIDUAL, "cgmres.divergence_residual")                               \
    X(CGMRES_DIVERGENCE_UPDATES, "cgmres.divergence_updates")                                 \
    /* guidance.h: auvmpc_guidance_settings and the mission of auvmpc_guidance_manager_init */\
    X(GUIDANCE_LAW, "guidance.law")                                                           \
    X(GUIDANCE_LOOKAHEAD, "guidance.lookahead")                                               \
    X(GUIDANCE_MIN_SPEED, "guidance.min_speed")                                               \
    X(GUIDANCE_LOOKAHEAD_FAR_RATIO, "guidance.lookahead_far_ratio")                           \
    X(GUIDANCE_WAYPOINT_COUNT, "guidance.waypoint_count")                                     \
    X(GUIDANCE_WAYPOINT_POSITION, "guidance.waypoints.position")                              \
    X(GUIDANCE_WAYPOINT_TIME, "guidance.waypoints.t")                                         \
    X(GUIDANCE_ACCEPTANCE_RADIUS, "guidance.acceptance_radius")                               \
    /* schedule.h: auvmpc_schedule_settings */                                                \
    X(SCHEDULE_PERIOD, "schedule.period")                                                     \
    X(SCHEDULE_DISTANCE, "schedule.distance")                                                 \
    X(SCHEDULE_USE_CURRENT, "schedule.use_current")                                           \
    X(SCHEDULE_REPLAN_AT_SWITCH, "schedule.replan_at_switch")                                 \
    X(SCHEDULE_MIN_SURGE_SPEED, "schedule.min_surge_speed")                                   \
    X(SCHEDULE_RK4_STEPS, "schedule.rk4_steps")                                               \
    X(SCHEDULE_BISECTION_ITERATIONS, "schedule.bisection_iterations")                         \
    X(SCHEDULE_SIMULATIONS_PER_STEP, "schedule.simulations_per_step")                         \
    X(SCHEDULE_STEP_PERIOD, "schedule.step_period")                                           \
    X(SCHEDULE_FEEDBACK_PERIOD, "schedule.feedback_period")                                   \
    X(SCHEDULE_FEEDBACK_GAIN, "schedule.feedback_gain")                                       \
    X(SCHEDULE_PATH_LOOKAHEAD, "schedule.path_lookahead")                                     \
    X(SCHEDULE_PATH_LOOKAHEAD_FAR_RATIO, "schedule.path_lookahead_far_ratio")                 \
    X(SCHEDULE_TURN_RADIUS_SPEED, "schedule.turn_radius_speed")                               \
    X(SCHEDULE_TURN_SPEED_LOSS, "schedule.turn_speed_loss")                                   \
    X(SCHEDULE_WAIT_FOR_LEAD, "schedule.wait_for_lead")                                       \
    /* estimator.h: auvmpc_estimator_settings */                                              \
    X(ESTIMATOR_TIME_CONSTANT, "estimator.time_constant")                                     \
    /* autopilot.h: auvmpc_autopilot_settings */                                              \
    X(AUTOPILOT_WATER_RELATIVE, "autopilot.water_relative")                                   \
    X(AUTOPILOT_TURNING_RADIUS_MAX, "autopilot.turning_radius_max")                           \
    X(AUTOPILOT_LOOKAHEAD_TURNING_RADII, "autopilot.lookahead_turning_radii")                 \
    X(AUTOPILOT_RUDDER_WEIGHT_SPEED, "autopilot.rudder_weight_speed")                         \
    X(AUTOPILOT_EXTENSION_ANGLE_MAX, "autopilot.extension_angle_max")                         \
    X(AUTOPILOT_CRAB_FROM_CURRENT, "autopilot.crab_from_current")                             \
    X(AUTOPILOT_APPROACH_ANGLE_MAX, "autopilot.approach_angle_max")                           \
    /* navigation.h: auvmpc_navigation_settings */                                        \
    X(NAVIGATION_ENABLED, "navigation.enabled")                                           \
    X(NAVIGATION_SIGMA_POSITION, "navigation.sigma_position")                             \
    X(NAVIGATION_SIGMA_HEADING, "navigation.sigma_heading")                               \
    X(NAVIGATION_SIGMA_VELOCITY, "navigation.sigma_velocity")                             \
    X(NAVIGATION_SIGMA_YAW_RATE, "navigation.sigma_yaw_rate")                             \
    X(NAVIGATION_ACCEL_SURGE, "navigation.accel_surge")                                   \
    X(NAVIGATION_ACCEL_SWAY, "navigation.accel_sway")                                     \
    X(NAVIGATION_ACCEL_YAW, "navigation.accel_yaw")                                       \
    X(NAVIGATION_POSITION_WALK, "navigation.position_walk")                               \
    X(NAVIGATION_HEADING_WALK, "navigation.heading_walk")                                 \
    X(NAVIGATION_CURRENT_WALK, "navigation.current_walk")                                 \
    X(NAVIGATION_CURRENT_INITIAL, "navigation.current_initial")                           \
    X(NAVIGATION_GATE, "navigation.gate")                                                 \
    X(NAVIGATION_GATE_RESET, "navigation.gate_reset")                                     \
    /* sim.h: auvmpc_sim_settings */                                                          \
    X(SIM_CURRENT_SPEED, "sim.current.speed")                                                 \
    X(SIM_CURRENT_DIRECTION, "sim.current.direction")                                         \
    X(SIM_INITIAL_STATE, "sim.initial_state")                                                 \
    X(SIM_START_TIME, "sim.start_time")                                                       \
    X(SIM_DURATION, "sim.duration")                                                           \
    X(SIM_PLANT_SUBSTEPS, "sim.plant_substeps")                                               \
    X(SIM_WATER_VELOCITY, "sim.water_velocity")                                               \
    X(SIM_STOP_AT_COMPLETION, "sim.stop_at_completion")                                       \
    /* sim.h: auvmpc_sim_world_settings */                                                    \
    X(SIM_WORLD_THRUST_GAIN, "sim.world.thrust_gain")                                         \
    X(SIM_WORLD_RUDDER_RATE, "sim.world.rudder_rate")                                         \
    X(SIM_WORLD_RUDDER_TAU, "sim.world.rudder_tau")                                           \
    X(SIM_WORLD_THRUST_TAU, "sim.world.thrust_tau")                                           \
    X(SIM_WORLD_NOISE_POSITION, "sim.world.noise_position")                                   \
    X(SIM_WORLD_NOISE_HEADING, "sim.world.noise_heading")                                     \
    X(SIM_WORLD_NOISE_VELOCITY, "sim.world.noise_velocity")                                   \
    X(SIM_WORLD_NOISE_YAW_RATE, "sim.world.noise_yaw_rate")                                   \
    X(SIM_WORLD_FIX_SIGMA, "sim.world.fix_sigma")                                             \
    X(SIM_WORLD_FIX_PERIOD, "sim.world.fix_period")                                           \
    X(SIM_WORLD_FIX_DROPOUT, "sim.world.fix_dropout")                                         \
    X(SIM_WORLD_HEADING_SIGMA, "sim.world.heading_sigma")                                     \
    X(SIM_WORLD_HEADING_BIAS, "sim.world.heading_bias")                                       \
    X(SIM_WORLD_GYRO_SIGMA, "sim.world.gyro_sigma")                                           \
    X(SIM_WORLD_DVL_SIGMA, "sim.world.dvl_sigma")                                             \
    X(SIM_WORLD_RAW_SENSORS, "sim.world.raw_sensors")

/** Every rule a validate function can report: X(CODE, "text"). low and high are the detail's
 *  bounds where the text names them. */
#define AUVMPC_RULE_LIST(X)                                                                   \
    X(NONE, "")                                                                               \
    X(FINITE, "must be finite")                                                               \
    X(POSITIVE, "must be > 0")                                                                \
    X(NON_NEGATIVE, "must be >= 0")                                                           \
    X(NON_POSITIVE, "must be <= 0")                                                           \
    X(CLOSED_RANGE, "must be in [low, high]")                                                 \
    X(OPEN_RANGE, "must be in (low, high)")                                                   \
    X(FLAG, "must be 0 or 1")                                                                 \
    X(KNOWN_VALUE, "must be one of its named constants")                                      \
    X(BELOW_MAXIMUM, "must be below the matching maximum")                                    \
    X(POSITIVE_DEFINITE, "must be positive definite")                                         \
    X(REPRESENTABLE, "must give derived values representable in auvmpc_real")                 \
    X(INCREASING, "must increase strictly from one waypoint to the next")                     \
    X(SEPARATED, "must be farther from the previous waypoint than the acceptance radius")     \
    X(LEFT_OPEN_RANGE, "must be in (low, high]")                                              \
    X(NOT_WITH_STATE_NOISE, "must be 0 while a state-noise sigma is set")                    \
    X(FIXED_AFTER_INIT, "cannot change after init")

#define AUVMPC_FIELD_ENUM_(code, name) AUVMPC_FIELD_##code,
#define AUVMPC_RULE_ENUM_(code, text) AUVMPC_RULE_##code,
/** Field codes of auvmpc_status_detail.field. */
enum auvmpc_status_field { AUVMPC_FIELD_LIST(AUVMPC_FIELD_ENUM_) AUVMPC_FIELD_COUNT };
/** Rule codes of auvmpc_status_detail.rule. */
enum auvmpc_status_rule { AUVMPC_RULE_LIST(AUVMPC_RULE_ENUM_) AUVMPC_RULE_COUNT };
#undef AUVMPC_FIELD_ENUM_
#undef AUVMPC_RULE_ENUM_

/** What a validate function refused: the first failing field in declaration order, the rule it
 *  broke and, for range rules, the bounds. Plain ints, not enums, so that the layout does not
 *  depend on -fshort-enums. A validate function that returns OK sets field and rule to NONE. */
typedef struct auvmpc_status_detail {
    int field;        /**< AUVMPC_FIELD_* */
    int rule;         /**< AUVMPC_RULE_* */
    int index;        /**< element of an array field (a waypoint, a weight component), or -1 */
    auvmpc_real low;  /**< lower bound of a range rule, else 0 */
    auvmpc_real high; /**< upper bound of a range rule, else 0 */
} auvmpc_status_detail;

/** The name of a field code, "module.field" (e.g. "cgmres.horizon_steps"); "unknown" out of
 *  range. Static string. */
const char *auvmpc_status_field_name(int field);

/** The text of a rule code (e.g. "must be > 0"); "unknown" out of range. Static string. */
const char *auvmpc_status_rule_text(int rule);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_STATUS_H */
