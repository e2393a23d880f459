/**
 * @file navigation.h
 * @brief Navigation filter: a small extended Kalman filter that fuses DVL velocities (bottom and
 *        water track), compass, gyro and position fixes, or smooths a noisy navigation state,
 *        so that guidance and the NMPC see a smooth, consistent estimate.
 *
 * State s = [x, y, psi, u_r, v_r, r, c_N, c_E]: NED position (m), heading (rad), body velocities
 * through the water (m/s), yaw rate (rad/s) and the NED current (m/s). Prediction over dt with
 * the controller's model driven by the last command (explicit Euler, sub-steps of at most
 * AUVMPC_NAVIGATION_SUBSTEP):
 *
 *   x' = u_r cos psi - v_r sin psi + c_N,   y' = u_r sin psi + v_r cos psi + c_E,   psi' = r,
 *   [u_r, v_r, r]' = M^-1 g([u_r, v_r, r], inputs)   (auvmpc_model_kinetics),   c' = white noise,
 *
 * P <- F P F' + Q dt with F = I + dt A (A the Jacobian; the kinetics block from
 * auvmpc_model_controller_jacobians) and Q diagonal: white accelerations (surge, sway, yaw) that
 * absorb the model's mismatch, a slow random walk of the position, the heading and the current.
 * Corrections are sequential scalar updates (no matrix inverse), each gated: a measurement whose
 * normalised innovation exceeds `gate` sigmas is rejected and counted; after `gate_reset`
 * rejections in a row of one channel its state's variance is widened by the innovation squared
 * and the measurement taken, so that a filter started wrong (or a real jump) recovers. Heading
 * innovations are wrapped; the covariance is symmetrised and floored after every call.
 *
 * Lifecycle: auvmpc_navigation_settings_default() -> _settings_validate() -> _init() ->
 * _start() -> per period _predict() then _correct_state() or _correct_sensors() -> _estimate().
 * Every function checks its arguments; a refused call changes nothing.
 */
#ifndef AUVMPC_NAVIGATION_H
#define AUVMPC_NAVIGATION_H

#include "auvmpc/config.h"
#include "auvmpc/model.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Indices of the filter state. */
enum auvmpc_navigation_state_index {
    AUVMPC_NAV_X = 0, AUVMPC_NAV_Y = 1, AUVMPC_NAV_PSI = 2, AUVMPC_NAV_UR = 3, AUVMPC_NAV_VR = 4,
    AUVMPC_NAV_R = 5, AUVMPC_NAV_CN = 6, AUVMPC_NAV_CE = 7, AUVMPC_NAV_NS = 8
};

/** Scalar measurement channels (the gate's consecutive-rejection counters, one per scalar so
 *  that a good east fix does not reset the count of a rejected north one). */
enum auvmpc_navigation_channel {
    AUVMPC_NAV_CHANNEL_NORTH = 0, AUVMPC_NAV_CHANNEL_EAST = 1, AUVMPC_NAV_CHANNEL_HEADING = 2,
    AUVMPC_NAV_CHANNEL_SURGE = 3, AUVMPC_NAV_CHANNEL_SWAY = 4, AUVMPC_NAV_CHANNEL_YAW_RATE = 5,
    AUVMPC_NAV_CHANNEL_WATER_SURGE = 6, AUVMPC_NAV_CHANNEL_WATER_SWAY = 7,
    AUVMPC_NAV_CHANNELS = 8
};

/** Longest prediction sub-step, s (explicit Euler of the kinetics stays accurate). */
#define AUVMPC_NAVIGATION_SUBSTEP AUVMPC_R(0.1)
/** Longest prediction accepted in one call, s (longer: OUT_OF_DOMAIN, start again). */
#define AUVMPC_NAVIGATION_DT_MAX AUVMPC_R(5.0)
/** Largest position component accepted, m. */
#define AUVMPC_NAVIGATION_POSITION_MAX AUVMPC_R(1.0e7)
/** Largest velocity component accepted (a DVL outlier beyond), m/s. */
#define AUVMPC_NAVIGATION_SPEED_MAX AUVMPC_R(100.0)
/** Largest yaw rate accepted, rad/s. */
#define AUVMPC_NAVIGATION_YAW_RATE_MAX AUVMPC_R(100.0)
/** Largest gate_reset. */
#define AUVMPC_NAVIGATION_GATE_RESET_MAX 100000

/** Filter settings. Fill with auvmpc_navigation_settings_default() and adjust. Sigmas are one
 *  standard deviation of white measurement noise; walks and accelerations are square roots of
 *  white-noise spectral densities (variance added per second). */
typedef struct auvmpc_navigation_settings {
    int enabled;                 /**< used by the autopilot only: 1 filters its measurements,
                                      0 bypasses the filter (a vehicle with its own INS) */
    auvmpc_real sigma_position;  /**< position fix or navigation position, m (> 0) */
    auvmpc_real sigma_heading;   /**< compass or navigation heading, rad (> 0) */
    auvmpc_real sigma_velocity;  /**< DVL bottom and water track, velocity over ground, m/s */
    auvmpc_real sigma_yaw_rate;  /**< gyro or navigation yaw rate, rad/s (> 0) */
    auvmpc_real accel_surge;     /**< unmodelled surge acceleration, m/s^2 per sqrt(Hz) (> 0) */
    auvmpc_real accel_sway;      /**< unmodelled sway acceleration, m/s^2 per sqrt(Hz) (> 0) */
    auvmpc_real accel_yaw;       /**< unmodelled yaw acceleration, rad/s^2 per sqrt(Hz) (> 0) */
    auvmpc_real position_walk;   /**< position random walk, m per sqrt(s) (> 0) */
    auvmpc_real heading_walk;    /**< heading random walk, rad per sqrt(s) (> 0) */
    auvmpc_real current_walk;    /**< current random walk, m/s per sqrt(s) (> 0) */
    auvmpc_real current_initial; /**< sigma of the current at start without water track, m/s */
    auvmpc_real gate;            /**< innovation gate, sigmas (> 0) */
    int gate_reset;              /**< rejections in a row that reopen a channel,
                                      1..AUVMPC_NAVIGATION_GATE_RESET_MAX */
} auvmpc_navigation_settings;

/** Raw sensor readings of one period. Validity flags 0 or 1; heading and yaw rate always
 *  present. */
typedef struct auvmpc_navigation_sensors {
    auvmpc_real position[2];        /**< x, y fix, m (when position_valid) */
    auvmpc_real heading;            /**< compass, rad */
    auvmpc_real yaw_rate;           /**< gyro, rad/s */
    auvmpc_real bottom_velocity[2]; /**< DVL bottom track u, v over ground, m/s (bottom_valid) */
    auvmpc_real water_velocity[2];  /**< DVL water track u_r, v_r, m/s (water_valid) */
    int position_valid;             /**< 1: a fix arrived in this period */
    int bottom_valid;               /**< 1: bottom track valid */
    int water_valid;                /**< 1: water track valid */
} auvmpc_navigation_sensors;

/** The filter: caller-owned, fixed size. */
typedef struct auvmpc_navigation {
    auvmpc_navigation_settings settings;
    auvmpc_real s[AUVMPC_NAV_NS];                  /**< state estimate */
    auvmpc_real P[AUVMPC_NAV_NS * AUVMPC_NAV_NS];  /**< covariance, row-major, symmetric */
    unsigned int accepted;                       /**< scalar measurements taken (saturates) */
    unsigned int rejected;                       /**< scalar measurements gated out */
    int rejected_run[AUVMPC_NAV_CHANNELS];       /**< rejections in a row, per channel */
    int started;                                 /**< 1 once _start succeeded */
    unsigned int magic;                          /**< set by auvmpc_navigation_init */
} auvmpc_navigation;

/** Defaults for a DVL-aided AUV: sigmas position 2 m, heading 0.5 deg, velocity 0.02 m/s, yaw
 *  rate 0.2 deg/s; process noise for +-20 % coefficient mismatch, +-15 % thrust and actuator
 *  lags (derived, with the measurements behind them, in docs/PRESETS.md); gate 5 sigmas,
 *  reset after 20 rejections; enabled 1 (the autopilot's paper preset sets 0). */
auvmpc_status auvmpc_navigation_settings_default(auvmpc_navigation_settings *settings);

/** Checks settings field by field in declaration order: enabled a flag (INVALID_ARGUMENT);
 *  every real finite (NON_FINITE) and in (0, 1e6] in float, (0, 1e12] in double, so that its
 *  square stays finite (OUT_OF_DOMAIN); gate_reset in 1..AUVMPC_NAVIGATION_GATE_RESET_MAX.
 * @param[out] detail the first refused field (AUVMPC_FIELD_NAVIGATION_*), or NULL */
auvmpc_status auvmpc_navigation_settings_validate(const auvmpc_navigation_settings *settings,
                                                  auvmpc_status_detail *detail);

/** Initialises a filter (not started). On error @p filter is untouched. */
auvmpc_status auvmpc_navigation_init(auvmpc_navigation *filter,
                                     const auvmpc_navigation_settings *settings);

/** Checks that @p filter was made by auvmpc_navigation_init.
 * @return OK, INVALID_ARGUMENT (NULL) or NOT_INITIALIZED */
auvmpc_status auvmpc_navigation_check(const auvmpc_navigation *filter);

/** Starts (or restarts) the filter at the navigation state @p x0 (velocities over ground) and,
 *  when @p water_velocity is not NULL, the water track [u_r, v_r] (the current follows from
 *  their difference); without it the current starts at zero with sigma current_initial.
 *  Covariance: the measurement sigmas squared.
 * @return OK, INVALID_ARGUMENT, NOT_INITIALIZED, NON_FINITE, OUT_OF_DOMAIN (beyond the
 *         AUVMPC_NAVIGATION_*_MAX limits) */
auvmpc_status auvmpc_navigation_start(auvmpc_navigation *filter,
                                      const auvmpc_real x0[AUVMPC_NX],
                                      const auvmpc_real water_velocity[2]);

/** Predicts over @p dt (0 <= dt <= AUVMPC_NAVIGATION_DT_MAX; 0 does nothing) with @p inputs
 *  held (the command applied over the period), using the controller's @p model.
 * @return OK, INVALID_ARGUMENT (NULL, not started), NOT_INITIALIZED (filter or model),
 *         NON_FINITE, OUT_OF_DOMAIN (dt out of range) */
auvmpc_status auvmpc_navigation_predict(auvmpc_navigation *filter, const auvmpc_model *model,
                                        const auvmpc_real inputs[AUVMPC_NU], auvmpc_real dt);

/** Corrects with a navigation state @p x (x, y, psi, u, v over ground, r; sigmas position,
 *  heading, velocity, yaw rate) and, when @p water_velocity is not NULL, the water track.
 * @return OK, INVALID_ARGUMENT (NULL, not started), NOT_INITIALIZED, NON_FINITE, OUT_OF_DOMAIN
 *         (beyond the limits); gated measurements are counted in filter->rejected, not errors */
auvmpc_status auvmpc_navigation_correct_state(auvmpc_navigation *filter,
                                              const auvmpc_real x[AUVMPC_NX],
                                              const auvmpc_real water_velocity[2]);

/** Corrects with raw sensors: heading, yaw rate, and each valid position fix, bottom and water
 *  track. Flags other than 0 and 1: INVALID_ARGUMENT. Values of invalid readings are ignored
 *  (they need not be finite). Statuses as auvmpc_navigation_correct_state. */
auvmpc_status auvmpc_navigation_correct_sensors(auvmpc_navigation *filter,
                                                const auvmpc_navigation_sensors *sensors);

/** The estimate: @p state as the autopilot's measurement (x, y, psi, u, v over ground, r) and
 *  the NED current (north, east); @p current may be NULL.
 * @return OK, INVALID_ARGUMENT (NULL, not started), NOT_INITIALIZED */
auvmpc_status auvmpc_navigation_estimate(const auvmpc_navigation *filter,
                                         auvmpc_real state[AUVMPC_NX], auvmpc_real current[2]);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_NAVIGATION_H */
