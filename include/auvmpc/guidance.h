/**
 * @file guidance.h
 * @brief Guidance laws (LOS, with a constant or cross-track-dependent lookahead; pure pursuit)
 *        and the waypoint manager.
 *
 * Conventions: NED frame, angles in radians from north clockwise, wrapped to (-pi, pi].
 * The active leg runs from the previous waypoint to the active (target) waypoint; the first
 * waypoint is the start, so the first leg is wp0 -> wp1.
 *
 * Leg geometry, with course chi_p = atan2(y1 - y0, x1 - x0) and the vehicle at (x, y):
 *   along  s = (x - x0) cos chi_p + (y - y0) sin chi_p    (distance travelled along the leg)
 *   cross  e = -(x - x0) sin chi_p + (y - y0) cos chi_p   (positive: vehicle to starboard of
 *                                                          the path, i.e. to its right)
 * Guidance (seed paper Sec. 2.3, Eq. 10; Fossen 2011, Sec. 10.3.2):
 *   LOS           chi_d = chi_p + atan(-e / Delta(e))     (lookahead-based steering)
 *   pure pursuit  chi_d = atan2(y1 - y, x1 - x)
 *   both          psi_d = wrap(chi_d - beta),  beta = asin(v / U),  U = sqrt(u^2 + v^2)
 * with u, v the body velocities over ground, so that beta is the crab angle a current causes.
 * Below the speed U_min the ratio is v / U_min instead of v / U: beta then fades continuously
 * to zero at rest instead of jumping, and no division by zero can occur.
 *
 * The lookahead (Fossen 2011, Sec. 10.3.2, the time-varying lookahead
 * Delta(e) = (Delta_max - Delta_min) exp(-gamma e^2) + Delta_min), with the far ratio f:
 *   Delta(e) = f Delta + (1 - f) Delta exp(-(e / (f Delta))^2)
 * Delta on the path, where a long lookahead keeps position noise out of chi_d, falling to
 * f Delta once |e| exceeds f Delta, so that a vehicle far from the path (after a switch onto
 * the next leg, 20 m off it) makes for it more directly instead of closing the offset at the
 * slow rate U / Delta of a long lookahead. f = 1: the constant lookahead of the paper.
 */
#ifndef AUVMPC_GUIDANCE_H
#define AUVMPC_GUIDANCE_H

#include "auvmpc/config.h"
#include "auvmpc/model.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default lookahead distance Delta of LOS, m (the seed paper's value). */
#define AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT AUVMPC_R(5.0)
/** Default acceptance radius, m (the C-AUV#4's value, Sec. 3.1). */
#define AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT AUVMPC_R(25.0)
/** Default far ratio of the lookahead: 1, a constant lookahead. */
#define AUVMPC_GUIDANCE_LOOKAHEAD_FAR_RATIO_DEFAULT AUVMPC_R(1.0)
/** Default speed below which the sideslip fades out, m/s. */
#define AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT AUVMPC_R(0.05)

/** Guidance law that turns the leg geometry into a desired course. */
typedef enum auvmpc_guidance_law {
    AUVMPC_GUIDANCE_LOS = 0,          /**< line of sight with constant lookahead */
    AUVMPC_GUIDANCE_PURE_PURSUIT = 1, /**< straight at the active waypoint */
    AUVMPC_GUIDANCE_LAW_COUNT = 2     /**< number of laws (not a law) */
} auvmpc_guidance_law;

/** A waypoint: NED position (m) and scheduled arrival time (s). */
typedef struct auvmpc_guidance_waypoint {
    auvmpc_real x;
    auvmpc_real y;
    auvmpc_real t;
} auvmpc_guidance_waypoint;

/** Settings of the guidance law. Fill with auvmpc_guidance_settings_default() and adjust. */
typedef struct auvmpc_guidance_settings {
    int law;                  /**< auvmpc_guidance_law: LOS (default) or pure pursuit (an int:
                                   enum sizes vary with -fshort-enums) */
    auvmpc_real lookahead;    /**< Delta (Eq. 10), m (> 0); default 5 */
    auvmpc_real min_speed;    /**< U_min of the sideslip, m/s (> 0); default 0.05 */
    auvmpc_real lookahead_far_ratio; /**< f of Delta(e) (file comment), (0, 1]; default 1
                                          (constant; the autopilot's presets:
                                          docs/PRESETS.md) */
} auvmpc_guidance_settings;

/** Geometry of the vehicle relative to one leg (see the file comment for the formulas). */
typedef struct auvmpc_guidance_leg {
    auvmpc_real along;    /**< along-track distance from the leg's start, m */
    auvmpc_real cross;    /**< cross-track error, m, positive = vehicle to starboard of path */
    auvmpc_real length;   /**< leg length, m */
    auvmpc_real course;   /**< leg course chi_p, rad, (-pi, pi] */
    auvmpc_real distance; /**< straight-line distance to the leg's end waypoint, m */
} auvmpc_guidance_leg;

/** What a guidance law asks for on one leg. */
typedef struct auvmpc_guidance_ref {
    auvmpc_guidance_leg leg;     /**< geometry of the leg the reference was computed on */
    auvmpc_real chi_d;  /**< desired course over ground, rad, (-pi, pi] */
    auvmpc_real beta;   /**< sideslip (crab) angle asin(v / U), rad */
    auvmpc_real psi_d;  /**< desired heading chi_d - beta, rad, (-pi, pi] */
} auvmpc_guidance_ref;

/** Result of one control step of the waypoint manager plus guidance. */
typedef struct auvmpc_guidance_output {
    auvmpc_guidance_ref ref; /**< reference on the active leg, after any switch of this step */
    int active;   /**< index of the active (target) waypoint after this step */
    int switched; /**< 1 if this step switched away from a waypoint (recorded its arrival) */
    int missed;   /**< 1 if that switch was a pass-by: the circle was never entered */
    int complete; /**< 1 once the last waypoint has been reached (stays 1) */
} auvmpc_guidance_output;

/** The waypoint manager: a caller-owned copy of the mission and its progress.
 *  Create it with auvmpc_guidance_manager_init(); only the guidance functions change it. */
typedef struct auvmpc_guidance_manager {
    auvmpc_guidance_waypoint waypoints[AUVMPC_WAYPOINTS_MAX]; /**< the mission, wp0 = start */
    auvmpc_real arrival[AUVMPC_WAYPOINTS_MAX];  /**< switching time of each reached waypoint */
    unsigned char missed[AUVMPC_WAYPOINTS_MAX]; /**< 1 if reached by pass-by, not the circle */
    int count;           /**< number of waypoints, 2..AUVMPC_WAYPOINTS_MAX */
    int active;          /**< index of the target waypoint, 1..count-1 */
    int complete;        /**< 1 once the last waypoint has been reached */
    int misses;          /**< number of pass-by switches so far */
    auvmpc_real acceptance_radius; /**< switch inside this distance of the target, m (> 0) */
    unsigned int magic;  /**< set by auvmpc_guidance_manager_init */
} auvmpc_guidance_manager;

/** Wraps an angle to (-pi, pi] with one exact fmod (no loop, any finite angle).
 * @param[in]  angle   rad, finite
 * @param[out] wrapped rad, (-pi, pi]; written only on success */
auvmpc_status auvmpc_guidance_wrap_angle(auvmpc_real angle, auvmpc_real *wrapped);

/** Default guidance settings: LOS, constant lookahead 5 m, sideslip fade-out below 0.05 m/s.
 * @param[out] settings filled on success */
auvmpc_status auvmpc_guidance_settings_default(auvmpc_guidance_settings *settings);

/** Checks guidance settings field by field in declaration order: a known law, finite positive
 *  lookahead and min_speed, a far ratio in (0, 1].
 * @param[in]  settings settings to check
 * @param[out] detail   the first refused field and its rule, or NULL
 * @return OK, INVALID_ARGUMENT (NULL, unknown law), NON_FINITE or OUT_OF_DOMAIN */
auvmpc_status auvmpc_guidance_settings_validate(const auvmpc_guidance_settings *settings,
                                                auvmpc_status_detail *detail);

/** Geometry of the position (x, y) relative to the leg @p from -> @p to.
 * @param[in]  from  start waypoint of the leg
 * @param[in]  to    end waypoint; must differ from @p from (OUT_OF_DOMAIN otherwise)
 * @param[in]  x     north position of the vehicle, m
 * @param[in]  y     east position of the vehicle, m
 * @param[out] leg   geometry; written only on success */
auvmpc_status auvmpc_guidance_leg_geometry(const auvmpc_guidance_waypoint *from,
                                           const auvmpc_guidance_waypoint *to,
                                           auvmpc_real x, auvmpc_real y, auvmpc_guidance_leg *leg);

/** Guidance law on one leg, without any waypoint switching (pure function).
 * @param[in]  settings guidance settings
 * @param[in]  from     start waypoint of the leg
 * @param[in]  to       end (target) waypoint
 * @param[in]  x        vehicle state, AUVMPC_NX values (u, v over ground)
 * @param[out] ref      reference; written only on success */
auvmpc_status auvmpc_guidance_compute(const auvmpc_guidance_settings *settings,
                                      const auvmpc_guidance_waypoint *from,
                                      const auvmpc_guidance_waypoint *to,
                                      const auvmpc_real x[AUVMPC_NX], auvmpc_guidance_ref *ref);

/** Checks a mission: 2..AUVMPC_WAYPOINTS_MAX waypoints (INVALID_ARGUMENT otherwise); then
 *  each waypoint's values finite (NON_FINITE) and its position within the representable
 *  range (OUT_OF_DOMAIN); the radius finite and > 0; then strictly increasing times and
 *  consecutive waypoints farther apart than the radius (OUT_OF_DOMAIN). The detail's index
 *  is the refused waypoint.
 * @param[in]  waypoints         @p count waypoints
 * @param[in]  count             number of waypoints
 * @param[in]  acceptance_radius m
 * @param[out] detail            the first refused field and its rule, or NULL */
auvmpc_status auvmpc_guidance_mission_validate(const auvmpc_guidance_waypoint waypoints[],
                                               int count, auvmpc_real acceptance_radius,
                                               auvmpc_status_detail *detail);

/** Validates a mission (auvmpc_guidance_mission_validate) and starts it: target wp1 on the
 *  leg wp0 -> wp1, no arrivals yet except wp0, whose arrival is its own scheduled time (it
 *  is the start).
 * @param[out] manager           filled on success, untouched on error
 * @param[in]  waypoints         @p count waypoints, copied
 * @param[in]  count             number of waypoints
 * @param[in]  acceptance_radius m (> 0) */
auvmpc_status auvmpc_guidance_manager_init(auvmpc_guidance_manager *manager,
                                           const auvmpc_guidance_waypoint waypoints[], int count,
                                           auvmpc_real acceptance_radius);

/** Checks that @p manager was made by auvmpc_guidance_manager_init and is consistent.
 * @param[in] manager manager to check
 * @return OK, INVALID_ARGUMENT (NULL) or NOT_INITIALIZED */
auvmpc_status auvmpc_guidance_manager_check(const auvmpc_guidance_manager *manager);

/** Geometry of the vehicle relative to the manager's active leg.
 * @param[in]  manager initialised manager
 * @param[in]  x       north position, m
 * @param[in]  y       east position, m
 * @param[out] leg     geometry; written only on success */
auvmpc_status auvmpc_guidance_manager_active_leg(const auvmpc_guidance_manager *manager,
                                                 auvmpc_real x, auvmpc_real y,
                                                 auvmpc_guidance_leg *leg);

/** Arrival record of one waypoint (arrival = switching time; for the last waypoint, the time
 *  of entering its circle; for wp0, its scheduled time).
 * @param[in]  manager initialised manager
 * @param[in]  index   waypoint index, 0..count-1
 * @param[out] reached 1 if the waypoint has been reached
 * @param[out] time    arrival time, s; 0 when not reached
 * @param[out] missed  1 if reached by pass-by without entering the circle */
auvmpc_status auvmpc_guidance_manager_arrival(const auvmpc_guidance_manager *manager, int index,
                                              int *reached, auvmpc_real *time, int *missed);

/** One control step: switching, then guidance on the (possibly new) active leg.
 *
 *  Switching (at most one switch per call): the target is reached when the vehicle is within
 *  the acceptance radius, or when it has passed the target along the leg (along > length)
 *  without entering the circle; the latter counts as a miss. The arrival time @p t is recorded.
 *  Reaching the last waypoint completes the mission; from then on every call returns
 *  AUVMPC_STATUS_MISSION_COMPLETE and steers by LOS along the extension of the last leg, so
 *  the output stays usable.
 * @param[in,out] manager  initialised manager
 * @param[in]     settings guidance settings
 * @param[in]     t        time, s
 * @param[in]     x        vehicle state, AUVMPC_NX values
 * @param[out]    out      result; written on OK and on MISSION_COMPLETE
 * @return OK, MISSION_COMPLETE, or an argument error (then nothing is written) */
auvmpc_status auvmpc_guidance_manager_step(auvmpc_guidance_manager *manager,
                                     const auvmpc_guidance_settings *settings, auvmpc_real t,
                                     const auvmpc_real x[AUVMPC_NX], auvmpc_guidance_output *out);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_GUIDANCE_H */
