/**
 * @file autopilot.h
 * @brief The function firmware calls once per control period: waypoint manager, arrival-time
 *        scheduler, guidance and the C/GMRES NMPC combined.
 *
 * One step, in order: validate the measurement; when settings.navigation.enabled, run the
 * navigation filter (start at the first step; later predict over t - last_time with the
 * previous step's command, then correct with the measurement and its water track) and use its
 * estimate and current from here on; otherwise feed the current estimator (when the DVL's
 * water-relative velocity is given) and use the measurement; switch waypoints and compute
 * psi_d (guidance); plan u_d and F_Tn when due (scheduler); update the NMPC and return its
 * command. A firmware with its own INS sets settings.navigation.enabled = 0.
 *
 * Safe commands: while a measurement is not finite the step returns NON_FINITE and commands the
 * latest nominal thrust F_Tn with the rudders centred, changing no state; after the last
 * waypoint it returns MISSION_COMPLETE and commands zero thrust with the rudders centred.
 */
#ifndef AUVMPC_AUTOPILOT_H
#define AUVMPC_AUTOPILOT_H

#include "auvmpc/cgmres.h"
#include "auvmpc/config.h"
#include "auvmpc/estimator.h"
#include "auvmpc/guidance.h"
#include "auvmpc/model.h"
#include "auvmpc/navigation.h"
#include "auvmpc/schedule.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest S-curve angle the settings accept, rad (about 86 deg: progress must not stop). */
#define AUVMPC_AUTOPILOT_EXTENSION_ANGLE_LIMIT AUVMPC_R(1.5)
/** Largest approach angle the settings accept, rad (about 86 deg: a limit at 90 deg binds
 *  nowhere). */
#define AUVMPC_AUTOPILOT_APPROACH_ANGLE_LIMIT AUVMPC_R(1.5)

/** Everything an autopilot can be tuned with. Fill with auvmpc_autopilot_settings_default();
 *  the presets' values, and why, in docs/PRESETS.md. */
typedef struct auvmpc_autopilot_settings {
    auvmpc_cgmres_settings solver;
    auvmpc_guidance_settings guidance;
    auvmpc_schedule_settings schedule;
    auvmpc_real acceptance_radius;      /**< m (> 0) */
    auvmpc_estimator_settings estimator; /**< the current estimate's low-pass (filter off) */
    auvmpc_navigation_settings navigation; /**< the navigation filter; enabled 0: bypassed */
    /** 1: the NMPC predicts from the velocities through the water, nu_r = nu - R(psi)^T c
     *  with c the estimated current, for which its model (Eq. 7, the plant's Eqs. 2-6 in
     *  nu_r for an irrotational constant current) is exact; its references u_d (the
     *  scheduler's steady water-relative speed) and v = 0 are then water-relative too.
     *  0: the velocities over ground, as the paper (a model without current). Why: a
     *  steady current then leaves no steady heading error. */
    int water_relative;
    /** Largest full-rudder turning radius the scheduler may slow down to, m (>= 0). > 0: at
     *  init the scheduler's floor on u_d (schedule.min_surge_speed) is replaced by the slowest
     *  speed whose turning radius is this (auvmpc_model_min_steering_speed); where the vehicle
     *  cannot turn that tightly at all, the floor stays. 0: keep schedule.min_surge_speed.
     *  Why: a slower vehicle could not turn onto the next leg within a circle this size. */
    auvmpc_real turning_radius_max;
    /** LOS lookahead in turning radii at the planned speed (>= 0; 0: guidance.lookahead as
     *  given). LOS asks for a course rate of about U / Delta near the path, and the vehicle
     *  turns at U / R(U) at most, with a turning radius R that grows like 1 / U at low speed
     *  (model.h). > 0 (needs turning_radius_max > 0): after each plan the autopilot's
     *  guidance uses lookahead = max(Delta_0, k R(u_d)) and its scheduler, when its
     *  path_lookahead is > 0, the same, with Delta_0 the guidance.lookahead given and R(u_d) =
     *  R_max U_floor / u_d from the floor's speed and radius. */
    auvmpc_real lookahead_turning_radii;
    /** Speed U_ref at which the rudder weights apply as given, m/s, in
     *  [0, AUVMPC_SCHEDULE_SPEED_MAX] (0: always as given). > 0: before each update the
     *  NMPC's rudder weights and the rudders' dummy penalties are solver.weights.rudder and
     *  .dummy[1..2] times (U / U_ref)^2, with U the water-relative surge speed (at least a
     *  tenth of U_ref); the rate weights, a property of the servo, stay. Why: the rudders'
     *  moment grows with U^2 (Eq. 5), so the heading loop keeps its bandwidth at every speed. */
    auvmpc_real rudder_weight_speed;
    /** Largest angle of the S-curve that burns surplus time, rad, in
     *  [0, AUVMPC_AUTOPILOT_EXTENSION_ANGLE_LIMIT] (0: none).
     *  When even the floor speed arrives early (the plan's reason TOO_EARLY: it covers
     *  `covered` > `distance` in the time left), the course alternates between chi_d + theta
     *  and chi_d - theta, switching side when the cross-track error reaches half the
     *  acceptance radius, with cos(theta) = distance / covered (at most this angle): the
     *  progress along the leg slows by cos(theta), the path grows by 1 / cos(theta). Each plan
     *  sets theta anew (0 once the floor speed is slow enough). */
    auvmpc_real extension_angle_max;
    /** 1: the heading reference holds the crab angle of the estimated current,
     *  psi_d = chi_d - asin(c_perp / U) with c_perp the current's component to starboard of
     *  the course chi_d (after the S-curve's turn) and U the latest plan's surge speed (the
     *  measured speed before the first plan), at least guidance.min_speed; the ratio clamped
     *  to [-1, 1]. 0: the guidance's measured sideslip, asin(v / U) over ground (Eq. 10, the
     *  paper). Why: the measured sideslip also holds the sway of the turn, which swings
     *  through it; the current's crab is the steady offset the course needs. */
    int crab_from_current;
    /** Largest LOS approach angle on the far side of a leg after its turn, rad, in
     *  [0, AUVMPC_AUTOPILOT_APPROACH_ANGLE_LIMIT] (0: none). A turn wider than the acceptance circle allows leaves the vehicle
     *  beyond the new leg (on the side away from the turn); LOS then asks for a course back
     *  across it of atan(e / Delta), which the heading passes the new leg's course by
     *  (Fossen 2011, Sec. 10.3.2, the approach angle). > 0: from the switch until the limit no
     *  longer binds, on that far side, chi_d is held within this angle of the leg's course
     *  (the heading with it): the vehicle returns at this approach angle, and its heading
     *  passes the leg's by about this much. The angle is the overshoot the mission accepts,
     *  not a property of the vehicle. LOS only (pure pursuit aims at the waypoint). */
    auvmpc_real approach_angle_max;
} auvmpc_autopilot_settings;

/** One measurement from a navigation system: the navigation state and, when the DVL has
 *  water track, the velocity through the water. (Raw sensors go to
 *  auvmpc_autopilot_step_sensors() instead.) */
typedef struct auvmpc_autopilot_measurement {
    auvmpc_real state[AUVMPC_NX]; /**< x, y (NED, m), psi (rad), u, v over ground (m/s), r */
    auvmpc_real water_velocity[2]; /**< u_r, v_r through the water, m/s (if has_water_velocity) */
    int has_water_velocity;        /**< 1 if water_velocity is valid */
} auvmpc_autopilot_measurement;

/** Command and telemetry of one step. */
typedef struct auvmpc_autopilot_output {
    auvmpc_real inputs[AUVMPC_NU]; /**< F_T (N), delta2, delta4 (rad): always inside bounds */
    auvmpc_real psi_d;          /**< desired heading, rad */
    auvmpc_real chi_d;          /**< desired course, rad */
    auvmpc_real surge_speed_d;  /**< u_d, m/s */
    auvmpc_real thrust_nominal; /**< F_Tn, N */
    auvmpc_real cross_track;    /**< m, positive: vehicle to starboard of the active leg */
    auvmpc_real along_track;    /**< m along the active leg */
    auvmpc_real residual;       /**< NMPC optimality residual before the update */
    auvmpc_real residual_after; /**< first-order bound after the update */
    auvmpc_real gmres_residual;
    auvmpc_real current[2];     /**< estimated current, NED north and east, m/s */
    auvmpc_real state_estimate[AUVMPC_NX]; /**< the state guidance and NMPC used: the
                                                navigation filter's estimate, or the
                                                measurement when the filter is off */
    int active_waypoint;        /**< index of the target waypoint */
    int switched;               /**< 1 if this step switched waypoints */
    int missed;                 /**< 1 if that switch was a pass-by */
    int complete;               /**< 1 once the mission is complete */
    int schedule_updated;       /**< 1 if the scheduler planned in this step */
    int schedule_feasible;      /**< 1 if the latest plan meets its scheduled time */
    auvmpc_real extension_angle; /**< S-curve angle in effect (extension_angle_max), rad; 0:
                                      flying the path */
    int saturated;              /**< AUVMPC_CGMRES_SATURATED_* bits of the NMPC command */
    int f_evaluations;          /**< NMPC optimality evaluations in this step */
    /* Statuses as ints: the size of an enum varies with -fshort-enums. */
    int solver_status;          /**< auvmpc_status of the NMPC update */
    int schedule_status;        /**< auvmpc_status of the scheduler step */
} auvmpc_autopilot_output;

/** Speeds at which auvmpc_autopilot_adapted holds the model's full-rudder turning radius. */
#define AUVMPC_AUTOPILOT_RADIUS_SPEEDS 6

/** What the autopilot derives from its settings at init and adapts in flight. The settings
 *  stay as the caller passed them; the guidance and the scheduler run with these. */
typedef struct auvmpc_autopilot_adapted {
    /** settings.guidance, with the LOS lookahead for the latest plan's speed
     *  (lookahead_turning_radii) */
    auvmpc_guidance_settings guidance;
    /** settings.schedule, with the control period as step_period, the steering speed as the
     *  floor min_surge_speed (turning_radius_max), and the guidance's LOS for the plans' path
     *  (path_lookahead, path_lookahead_far_ratio) */
    auvmpc_schedule_settings schedule;
    auvmpc_real steering_speed; /**< slowest speed turning on turning_radius_max, m/s; 0: not
                                     derived (then the schedule's own floor holds) */
    /** The model's full-rudder turning radius (auvmpc_model_turning_radius, m) at speeds from
     *  the steering speed to the steady speed of full thrust, spaced geometrically, for the
     *  LOS lookahead (lookahead_turning_radii); radius_speed[0] = 0: not derived. How the
     *  radius goes with speed is the vehicle's: about 1 / U where linear damping holds the
     *  turn, about constant where cross-flow drag or speed-proportional lift does. */
    auvmpc_real radius_speed[AUVMPC_AUTOPILOT_RADIUS_SPEEDS];
    auvmpc_real radius[AUVMPC_AUTOPILOT_RADIUS_SPEEDS];
    auvmpc_real extension_angle; /**< S-curve angle of the latest plan, rad (0: none) */
    int extension_side;       /**< +1: S-curve steering to starboard of the path, -1: port */
    int approach_limited;     /**< 1 from a switch until the approach limit no longer binds
                                   (approach_angle_max) */
} auvmpc_autopilot_adapted;

/** What one step's phases hand each other (scratch: nothing in it survives a step). Kept in
 *  the object rather than on the stack, so that it costs no stack on the solver's call chain. */
typedef struct auvmpc_autopilot_step_context {
    auvmpc_real current[2];       /**< the current estimate, NED north and east, m/s (0: none) */
    int has_current;              /**< 1 once there is an estimate (the filter's or the DVL's) */
    int schedule_updated;         /**< 1 if the scheduler planned in this step */
    int schedule_status;          /**< auvmpc_status of the scheduler step */
    auvmpc_real chi_d;            /**< the guidance's course, then the S-curve's, rad */
    auvmpc_real psi_d;            /**< the guidance's heading (chi_d - beta), then the S-curve's */
    auvmpc_real cross_track;      /**< the guidance's cross-track error, m */
    auvmpc_cgmres_reference reference; /**< what the NMPC tracks */
    auvmpc_real solver_state[AUVMPC_NX]; /**< the state the NMPC predicts from (see
                                              water_relative) */
} auvmpc_autopilot_step_context;

/** An autopilot: caller-owned, fixed size. Create it with auvmpc_autopilot_init(). */
typedef struct auvmpc_autopilot {
    /* The model is the solver's copy, solver.model (one copy, not two). */
    auvmpc_autopilot_settings settings; /**< as the caller passed them (init, update_settings) */
    auvmpc_autopilot_adapted adapted;
    auvmpc_guidance_manager manager;
    auvmpc_schedule scheduler;
    auvmpc_estimator estimator; /**< the DVL low-pass (navigation filter off) */
    auvmpc_navigation navigation; /**< initialised even when settings.navigation.enabled = 0 */
    auvmpc_cgmres solver;
    auvmpc_autopilot_step_context step; /**< scratch of one step */
    auvmpc_cgmres_output solver_output; /**< the NMPC's latest report: its inputs are the
                                             command the navigation filter predicts with */
    auvmpc_real estimate[AUVMPC_NX]; /**< state of the latest accepted step (filtered) */
    auvmpc_real last_time;    /**< time of the latest accepted step */
    int steps;                /**< accepted steps */
    int started;              /**< 1 once the NMPC has been initialised */
    unsigned int magic;
} auvmpc_autopilot;

/** Settings of a preset for a guidance law: the solver's and the scheduler's presets, the
 *  guidance, estimator and navigation defaults, and the autopilot's own (what differs between
 *  AUVMPC_PRESET_PAPER and _DEFAULT, and why: docs/PRESETS.md).
 * @return OK; INVALID_ARGUMENT for NULL settings, an unknown preset or law */
auvmpc_status auvmpc_autopilot_settings_default(auvmpc_preset preset, auvmpc_guidance_law law,
                                               auvmpc_autopilot_settings *settings);

/** auvmpc_autopilot_settings_default() for the vehicle @p model: the default preset's
 *  quantities that depend on the vehicle computed from its coefficients and bounds (today the
 *  thrust weight and its dummy penalty, normalised by the thrust's range; docs/PRESETS.md,
 *  "Derived from the vehicle"); the paper preset as
 *  auvmpc_autopilot_settings_default(). Use it for any vehicle; the plain default is the
 *  C-AUV#4's tuning. @p settings is written only on success.
 * @return OK; NOT_INITIALIZED for a model auvmpc_model_init did not make; INVALID_ARGUMENT for
 *         NULL, an unknown preset or law */
auvmpc_status auvmpc_autopilot_settings_for_vehicle(auvmpc_preset preset,
                                                   auvmpc_guidance_law law,
                                                   const auvmpc_model *model,
                                                   auvmpc_autopilot_settings *settings);

/** Checks every part of the settings, in declaration order: solver
 *  (auvmpc_cgmres_settings_validate), guidance, schedule, acceptance radius (finite, > 0),
 *  estimator, navigation.
 * @param[in]  settings settings to check
 * @param[out] detail   the first refused field and its rule, or NULL
 * @return OK or the refusing part's status */
auvmpc_status auvmpc_autopilot_settings_validate(const auvmpc_autopilot_settings *settings,
                                                auvmpc_status_detail *detail);

/** Validates everything and starts a mission; the NMPC is initialised at the first step.
 *  On error @p autopilot is untouched.
 * @param[out] autopilot filled on success
 * @param[in]  model     initialised model (NOT_INITIALIZED otherwise)
 * @param[in]  settings  validated like auvmpc_autopilot_settings_validate()
 * @param[in]  waypoints @p count waypoints, validated like auvmpc_guidance_mission_validate()
 * @param[in]  count     number of waypoints */
auvmpc_status auvmpc_autopilot_init(auvmpc_autopilot *autopilot, const auvmpc_model *model,
                                    const auvmpc_autopilot_settings *settings,
                                    const auvmpc_guidance_waypoint waypoints[], int count);

/** Changes the settings of a running autopilot, validated like auvmpc_autopilot_init(); the
 *  mission, the plan, the filter's estimate and the NMPC's solution are kept, and what the
 *  autopilot derives from the settings is derived again. Every field may change but
 *  acceptance_radius (the mission's switching circles), navigation.enabled, and the solver's
 *  time grid (auvmpc_cgmres_update_settings): OUT_OF_DOMAIN with rule FIXED_AFTER_INIT in
 *  @p detail. On error nothing changes.
 * @param[in,out] autopilot initialised autopilot (NOT_INITIALIZED otherwise)
 * @param[in]     settings  the new settings
 * @param[out]    detail    the first refused field and its rule, or NULL */
auvmpc_status auvmpc_autopilot_update_settings(auvmpc_autopilot *autopilot,
                                               const auvmpc_autopilot_settings *settings,
                                               auvmpc_status_detail *detail);

/** Checks that @p autopilot was made by auvmpc_autopilot_init.
 * @return OK, INVALID_ARGUMENT (NULL) or NOT_INITIALIZED */
auvmpc_status auvmpc_autopilot_check(const auvmpc_autopilot *autopilot);

/** Optional: the start-up work of the first step (the first arrival-time plan and the NMPC's
 *  Newton initialisation, several times an ordinary step's cost) done ahead of the control
 *  loop, e.g. before the mission clock starts, so that every auvmpc_autopilot_step() of the
 *  loop costs about the same. Without it the first step does this work. A second call, or a
 *  call after the first step, does nothing.
 * @return OK, SCHEDULE_INFEASIBLE (planned, cannot be met), NON_FINITE (measurement rejected,
 *         nothing changed), or an argument error (nothing changed) */
auvmpc_status auvmpc_autopilot_start(auvmpc_autopilot *autopilot, auvmpc_real t,
                                     const auvmpc_autopilot_measurement *measurement);

/** One control step at time @p t (s, not decreasing between steps).
 * @return OK, SATURATED (command clamped), SCHEDULE_INFEASIBLE (planned, cannot be met),
 *         RECOVERED / DIVERGED (solver), MISSION_COMPLETE, NON_FINITE (measurement rejected:
 *         the safe command is written, no state changes), INVALID_ARGUMENT / OUT_OF_DOMAIN
 *         (nothing written, no state changes; with the navigation filter on, also a
 *         measurement beyond the filter's AUVMPC_NAVIGATION_*_MAX limits). */
auvmpc_status auvmpc_autopilot_step(auvmpc_autopilot *autopilot, auvmpc_real t,
                                    const auvmpc_autopilot_measurement *measurement,
                                    auvmpc_autopilot_output *output);

/** One control step at time @p t from raw sensors (position fix, compass, gyro, DVL bottom and
 *  water track) instead of a navigation state: the autopilot's navigation filter fuses them
 *  (settings.navigation.enabled must be 1: INVALID_ARGUMENT otherwise), then the step goes on
 *  as auvmpc_autopilot_step(). The filter starts from the readings at the first step (or after
 *  a gap beyond AUVMPC_NAVIGATION_DT_MAX): at the fix, else at the position it holds, else at
 *  the mission's first waypoint (the launch point); later it predicts with the previous
 *  command and corrects with every valid reading (navigation.h).
 * @return as auvmpc_autopilot_step(); the readings are checked as
 *         auvmpc_navigation_correct_sensors() checks them (INVALID_ARGUMENT for a flag other
 *         than 0 or 1, NON_FINITE with the safe command for a non-finite heading, yaw rate or
 *         valid reading, OUT_OF_DOMAIN beyond the filter's limits) */
auvmpc_status auvmpc_autopilot_step_sensors(auvmpc_autopilot *autopilot, auvmpc_real t,
                                            const auvmpc_navigation_sensors *sensors,
                                            auvmpc_autopilot_output *output);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_AUTOPILOT_H */
