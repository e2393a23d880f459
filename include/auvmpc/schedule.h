/**
 * @file schedule.h
 * @brief Arrival-time scheduler (seed paper Sec. 2.2).
 *
 * The paper updates the desired surge speed u_d and the nominal thrust F_Tn "every 20 s by
 * using straight-ahead simulation results". Here a plan is: the constant thrust F_Tn that,
 * applied from now until the active waypoint's scheduled time, makes the straight-ahead surge
 * model (v = r = 0)
 *     (m - X_udot) du_r/dt = F + X_u u_r - D_quad tanh(10 u_r) u_r^2,   ds/dt = a(u_r) + c_a
 * cover the distance left, starting from the present water-relative surge speed u_r (c_a is
 * the along-track current, 0 when the settings ignore the current; a(u) = u without a
 * cross-track current c_x, else sign(u) sqrt(max(u^2 - c_x^2, 0)): the vehicle crabs into a
 * cross current, and only that part of its speed goes along the track). F_Tn is found by bisection
 * between the thrust that holds the floor speed and the maximum thrust; u_d is the steady
 * water-relative surge speed that F_Tn holds, so the two references the NMPC tracks agree with
 * each other once the speed has settled.
 *
 * Distance left (settings.distance):
 *   STRAIGHT  |waypoint - vehicle| - R               (straight line to the acceptance circle)
 *   PATH      max(0, L - R - s) + |e|               (along the leg to where the circle crosses
 *                                                    it, plus the cross-track offset LOS flies)
 * with L the leg length, s the along-track and e the cross-track distance, R the acceptance
 * radius. Both aim at the circle rather than at the waypoint: the switch (the recorded
 * arrival) happens R earlier (docs/PRESETS.md has the measurement).
 *
 * A schedule that cannot be met is reported, never hidden: the call returns
 * AUVMPC_STATUS_SCHEDULE_INFEASIBLE and still writes the best plan (full thrust when late,
 * the floor speed when early) with the reason. Every output is finite and bounded.
 *
 * Cost of one plan (auvmpc_schedule_compute): at most 3 + bisection_iterations straight-ahead
 * simulations (full thrust, floor thrust, the bisection, the final check) of rk4_steps RK4
 * steps, each step 4 evaluations of the surge force (one tanh each). With the compile-time
 * maxima (48 x 64) that is 51 x 64 x 4 = 13 056 tanh calls; the defaults (24 iterations x 32
 * steps) need at most 27 x 32 x 4 = 3 456, plus about 100 resistance evaluations of the
 * fixed-count speed inversions (measured on a desktop x86-64: ~0.15 ms default, ~0.6 ms at the
 * maxima). The computation is a separate pure function so that a caller
 * may run it outside the control step, or amortise it; auvmpc_schedule_step() combines
 * "is it due", the request, the plan and its bookkeeping for the simple case.
 */
#ifndef AUVMPC_SCHEDULE_H
#define AUVMPC_SCHEDULE_H

#include "auvmpc/config.h"
#include "auvmpc/guidance.h"
#include "auvmpc/model.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Default schedule period, s (the seed paper's value). */
#define AUVMPC_SCHEDULE_PERIOD_DEFAULT AUVMPC_R(20.0)
/** Default floor on u_d, m/s: the rudder force scales with U^2, and below about 1.2 m/s the
 *  optimal rudder for a large heading error becomes too small to turn in time. */
#define AUVMPC_SCHEDULE_MIN_SPEED_DEFAULT AUVMPC_R(1.2)
/** Largest distance and time left a plan accepts (m, s): keeps every product finite in float. */
#define AUVMPC_SCHEDULE_SPAN_MAX AUVMPC_R(1.0e7)
/** Yaw rate above which a feedback block is abandoned, rad/s (2 deg/s): in a turn the sway
 *  and yaw couple into the surge drag, which the straight-ahead model does not hold. */
#define AUVMPC_SCHEDULE_FEEDBACK_YAW_RATE AUVMPC_R(0.035)
/** Range of the thrust factor the feedback accepts (a block outside it is discarded). */
#define AUVMPC_SCHEDULE_THRUST_FACTOR_MIN AUVMPC_R(0.5)
#define AUVMPC_SCHEDULE_THRUST_FACTOR_MAX AUVMPC_R(2.0)
/** Largest speed (surge, current) the scheduler accepts, m/s. */
#define AUVMPC_SCHEDULE_SPEED_MAX AUVMPC_R(100.0)

/** Which distance the scheduler plans to cover (see the file comment). */
typedef enum auvmpc_schedule_distance {
    AUVMPC_SCHEDULE_DISTANCE_STRAIGHT = 0, /**< straight line to the acceptance circle */
    AUVMPC_SCHEDULE_DISTANCE_PATH = 1,     /**< along the leg to the circle plus |cross-track| */
    AUVMPC_SCHEDULE_DISTANCE_COUNT = 2     /**< number of modes (not a mode) */
} auvmpc_schedule_distance;

/** Why a plan does not meet its schedule. */
typedef enum auvmpc_schedule_reason {
    AUVMPC_SCHEDULE_ON_TIME = 0,   /**< feasible: the plan arrives on time */
    AUVMPC_SCHEDULE_TOO_LATE = 1,  /**< even full thrust arrives after the scheduled time */
    AUVMPC_SCHEDULE_PAST_DUE = 2,  /**< the scheduled time has already passed */
    AUVMPC_SCHEDULE_TOO_EARLY = 3  /**< even the floor speed arrives before the scheduled time */
} auvmpc_schedule_reason;

/** Scheduler settings. Fill with auvmpc_schedule_settings_default() and adjust (the presets'
 *  values, and why: docs/PRESETS.md). */
typedef struct auvmpc_schedule_settings {
    auvmpc_real period;               /**< s between periodic plans (> 0) */
    int distance;                     /**< auvmpc_schedule_distance: distance left to plan for
                                           (an int: enum sizes vary with -fshort-enums) */
    int use_current;                  /**< 1: plan with the estimated current: its mean
                                           component along the path flown (its component
                                           along the displacement to the circle over the
                                           request's distance) adds to the ground speed, its
                                           part across the leg takes the crab angle off it */
    int replan_at_switch;             /**< 1: plan again at each waypoint switch (and restart
                                           the period there); 0: fixed grid t0 + k period */
    auvmpc_real min_surge_speed;      /**< floor on u_d, m/s (>= 0) */
    int rk4_steps;                    /**< 1..AUVMPC_SCHEDULE_RK4_STEPS_MAX */
    int bisection_iterations;         /**< 1..AUVMPC_SCHEDULE_BISECTIONS_MAX */
    /** Straight-ahead simulations auvmpc_schedule_step() runs per call once a first plan
     *  exists (a plan needs at most 3 + bisection_iterations): spreads a plan over a few
     *  control steps so none of them costs much more than the others. 0: whole plans. */
    int simulations_per_step;
    /** Period at which auvmpc_schedule_step() is called, s (>= 0): a plan spread over k
     *  steps is made for k - 1 periods after its request (wait_for_lead). 0: no lead. The
     *  autopilot sets it to its control period. */
    auvmpc_real step_period;
    /** Feedback on the surge model (s, >= 0; 0: off): every block of this length flown
     *  straight (|r| below AUVMPC_SCHEDULE_FEEDBACK_YAW_RATE) measures the thrust factor
     *  kappa = (M_11 (u_end - u_start) + int R(u_r) dt) / int F_T dt, what the water takes per
     *  newton commanded relative to the model (a thrust-coefficient or drag error), and plans
     *  with the filtered kappa (auvmpc_schedule_observe). */
    auvmpc_real feedback_period;
    /** Weight of each new block in the filtered factor, [0, 1] (0: off). */
    auvmpc_real feedback_gain;
    /** Lookahead of the LOS the PATH distance assumes, m (>= 0). 0: the cross-track offset
     *  counts whole, |e| (a law that turns straight onto the path). > 0: the length of the
     *  kinematic LOS approach e(s) = e0 exp(-s / Delta) beyond its along-track part,
     *  Delta G(|e| / Delta), G(a) = sqrt(1 + a^2) - 1 - ln((1 + sqrt(1 + a^2)) / 2), which
     *  tends to |e| for a short lookahead and to e^2 / (4 Delta) for a long one. */
    auvmpc_real path_lookahead;
    /** Far ratio f of that LOS's lookahead, (0, 1]; default 1 (constant). < 1: the lookahead
     *  falls from Delta on the path to f Delta beyond |e| = f Delta (guidance.h), and the
     *  approach's length beyond its along-track part is the integral of
     *  (sqrt(e^2 + Delta(e)^2) - Delta(e)) / e over [0, |e|] (for a constant Delta the formula
     *  above), by 4-point Gauss-Legendre up to 3 f Delta, where the lookahead has reached
     *  f Delta to within 1e-4, and by the constant formula beyond (within 0.03 m of the
     *  exact integral for f = 0.3 to 1). The autopilot sets it to its guidance's. */
    auvmpc_real path_lookahead_far_ratio;
    /** Turn allowance, m^2/s (0 .. AUVMPC_SCHEDULE_SPAN_MAX; 0: straight-line plans): the vehicle's
     *  turning radius times its speed, R(U) U, which the radius's 1/U growth at low speed keeps
     *  about constant. The request's distance gains R (dpsi - sin dpsi), the excess of an arc of
     *  radius R through dpsi over the straight line it replaces, for the heading change dpsi still
     *  to make from the course over ground: to the course of the LOS approach, chi_p +
     *  atan(-e / path_lookahead) (PATH; the leg's course without a lookahead; the approach's own
     *  length counts the rest of the turn onto the leg), or, for STRAIGHT, the exact
     *  turn-then-tangent (Dubins) path toward the waypoint, R phi + L - D, which is R (dpsi - sin
     *  dpsi) to the waypoint's bearing far from it and more when R nears the distance D (the
     *  bearing moves while the vehicle turns); R = turn_radius_speed / U at the present water speed
     *  U, at least min_surge_speed. A turn that carries the vehicle across the leg (PATH: from
     *  e with the course h off the leg's, it ends at e + sgn(h) R (1 - cos h), beyond the leg)
     *  counts R |h| of arc, R sin|h| of progress and the approach back from beyond, when that
     *  is more. The request keeps the turn (auvmpc_schedule_request.turn), and the plan counts
     *  it again at the mean speed of every thrust it tries: a slower plan turns wider. The
     *  autopilot, when it derives the floor speed from
     *  turning_radius_max, uses turning_radius_max times that speed for a 0 here. Why: a plan then
     *  counts the slow, wide turns of a slow schedule instead of arriving late after them. */
    auvmpc_real turn_radius_speed;
    /** Speed lost in a full-rudder turn, s^2/m^2, in [0, 1] (0: none; both presets): a turn
     *  entered at U runs at U (1 - k U^2), at least a tenth of U, and with
     *  turn_radius_speed > 0 the arc of the turn still to make counts 1 / (1 - k U^2) times, the
     *  time it takes at that speed. The autopilot derives k from the model's steady full-rudder
     *  turn (auvmpc_model_turning_circle) at the geometric mean of its floor speed and the
     *  steady speed of full thrust, when it derives turn_radius_speed. Why: the loss grows with
     *  U^2 (the rudders' drag and the turn's drift; C-AUV#4: 2 % at 0.66 m/s, 13 % at 1.5, 22 %
     *  at 2.0), and a survey's cross leg is two 90 deg turns at full rudder in 20-30 s. */
    auvmpc_real turn_speed_loss;
    /** 1: a spread plan takes effect when its led request was made for (step_period), even
     *  when its bisection stops sooner. 0: as soon as it is done. Why: a schedule found too
     *  early or too late in a simulation or two would otherwise act a lead early on a
     *  distance that already counts the lead as flown. */
    int wait_for_lead;
} auvmpc_schedule_settings;

/** The turn still to make, as a request carries it so that a plan can count it at the speed
 *  it plans rather than the present one (the full-rudder radius R = radius_speed / U grows as
 *  U falls: a plan that slows into a turn makes it wider). mode 0: none (the request's
 *  distance is final). */
typedef struct auvmpc_schedule_turn {
    int mode;                /**< 0 none, 1 the path (LOS), 2 straight to the waypoint (PP) */
    auvmpc_real radius_speed; /**< R U of the full-rudder turn, m^2/s (turn_radius_speed) */
    auvmpc_real min_speed;   /**< slowest U the radius is evaluated at, m/s */
    auvmpc_real heading;     /**< path: course over ground less the leg's, rad, (-pi, pi];
                                  pursuit: |bearing of the waypoint off the course|, [0, pi] */
    auvmpc_real dpsi;        /**< path: |turn to the LOS approach's course|, rad */
    auvmpc_real cross;       /**< path: cross-track error e, m */
    auvmpc_real left;        /**< path: along-track distance left to the circle, m (>= 0);
                                  pursuit: distance to the waypoint, m */
    auvmpc_real lookahead;   /**< path: the plans' LOS lookahead, m (0: none) */
    auvmpc_real speed_loss;  /**< the turn's speed loss k (turn_speed_loss), s^2/m^2 */
    auvmpc_real far_ratio;   /**< path: its far ratio, (0, 1] (pursuit: unused, [0, 1]) */
    auvmpc_real counted;     /**< the turn's length the distance holds (at the present speed), m */
} auvmpc_schedule_turn;

/** What one plan is asked to do: plain numbers, so it can be computed anywhere. */
typedef struct auvmpc_schedule_request {
    auvmpc_real distance;      /**< ground distance left, m (<= 0: already there) */
    auvmpc_real time_left;     /**< time until the scheduled arrival, s (<= 0: past due) */
    auvmpc_real surge_speed;   /**< present water-relative surge speed u_r, m/s */
    auvmpc_real current_along; /**< current added to the ground speed, m/s: its mean
                                    component along the path (c . displacement / distance;
                                    the leg's component below 1 m to go) */
    auvmpc_real current_cross; /**< cross-track current, m/s: the vehicle crabs against it,
                                    and only sqrt(u^2 - c_x^2) of its speed u through the
                                    water goes along the track (0: none) */
    int target;                /**< waypoint index the plan is for (bookkeeping only) */
    auvmpc_schedule_turn turn; /**< the turn the distance counts, re-evaluated by the plan at
                                    each speed it tries (mode 0: the distance as it is) */
} auvmpc_schedule_request;

/** A plan. */
typedef struct auvmpc_schedule_plan {
    auvmpc_real thrust;       /**< nominal thrust F_Tn, N, within the model's bounds */
    auvmpc_real surge_speed;  /**< u_d: steady water-relative surge speed held by F_Tn, m/s */
    auvmpc_real covered;      /**< ground distance the simulation covers in time_left, m */
    auvmpc_real distance;     /**< the distance the plan is for, m: the request's, with its
                                   turn (request.turn) counted at the plan's own mean speed */
    auvmpc_real time_left;    /**< the request's time left, s */
    int reason;               /**< auvmpc_schedule_reason: ON_TIME when feasible (an int:
                                   enum sizes vary with -fshort-enums) */
    int feasible;             /**< 1 when reason is ON_TIME */
    int simulations;          /**< straight-ahead simulations this plan ran (cost) */
    int target;               /**< the request's target waypoint */
} auvmpc_schedule_plan;

/** The straight-ahead simulation one plan runs many times (internal to a job). */
typedef struct auvmpc_schedule_sim {
    auvmpc_real inv_mass;  /**< 1 / (m - X_udot) */
    auvmpc_real u0;        /**< initial water-relative surge speed, m/s */
    auvmpc_real current;   /**< along-track current, m/s */
    auvmpc_real cross_sq;  /**< square of the cross-track current, m^2/s^2 */
    auvmpc_real h;         /**< RK4 step, s */
    auvmpc_real remainder; /**< time left after the RK4 steps, covered at the final speed, s */
    auvmpc_real thrust_factor; /**< thrust the water takes per newton commanded (1: model) */
    int steps;             /**< RK4 steps */
} auvmpc_schedule_sim;

/** A plan in progress: auvmpc_schedule_job_step() advances it by a bounded number of
 *  straight-ahead simulations per call, so a control step's cost stays bounded. */
typedef struct auvmpc_schedule_job {
    auvmpc_schedule_request request;
    auvmpc_schedule_plan plan; /**< the result once done (plan.simulations counts the work) */
    auvmpc_schedule_sim sim;
    auvmpc_real f_lo, f_hi;    /**< thrust bracket: floor-speed thrust, full thrust */
    auvmpc_real lo, hi;        /**< current bisection bracket */
    auvmpc_real top;           /**< top of the steady-speed bracket, m/s */
    auvmpc_real u_max, u_floor;
    auvmpc_real requested_at;  /**< time the request describes, s (set by the scheduler) */
    auvmpc_real effective_at;  /**< time the plan takes effect, s: requested_at plus the lead
                                    its request was made for (set by the scheduler; with
                                    wait_for_lead a plan done sooner waits until then) */
    int iterations, iteration, stage;
    unsigned int magic;
} auvmpc_schedule_job;

/** Bookkeeping of the periodic scheduler: when the next plan is due and the latest plan. */
typedef struct auvmpc_schedule {
    auvmpc_schedule_job job;   /**< the plan being computed (when job_active) */
    int job_active;            /**< 1 while a plan is spread over steps */
    auvmpc_schedule_plan plan; /**< latest plan (valid when has_plan) */
    auvmpc_real anchor;        /**< start of the period grid, s */
    auvmpc_real next_time;     /**< time of the next periodic plan, s */
    int has_plan;              /**< 1 after the first plan */
    unsigned int updates;      /**< plans made */
    unsigned int infeasible;   /**< plans that could not meet their schedule */
    /* Feedback on the surge model (settings.feedback_period): the factor plans use, and the
     * block being measured. */
    auvmpc_real thrust_factor;    /**< filtered kappa, 1 until a block is measured */
    auvmpc_real block_start;      /**< time the block began, s */
    auvmpc_real block_speed;      /**< u_r at its start, m/s */
    auvmpc_real block_impulse;    /**< int F_T dt so far, N s */
    auvmpc_real block_resistance; /**< int R(u_r) dt so far, N s */
    auvmpc_real last_time;        /**< time of the latest observation, s */
    auvmpc_real last_thrust;      /**< thrust commanded at it, N */
    auvmpc_real last_resistance;  /**< R(u_r) at it, N */
    int block_active;             /**< 1 while a block is being measured */
    unsigned int blocks;          /**< blocks measured into the factor */
    unsigned int magic;        /**< set by auvmpc_schedule_init */
} auvmpc_schedule;

/** Settings of a preset. AUVMPC_PRESET_PAPER: Sec. 2.2 as written (a fixed 20 s grid of
 *  straight-line plans without the current); AUVMPC_PRESET_DEFAULT: this project's. Both
 *  presets' values side by side, and why: docs/PRESETS.md ("Scheduler").
 * @param[in]  preset   which preset
 * @param[out] settings filled on success */
auvmpc_status auvmpc_schedule_settings_default(auvmpc_preset preset,
                                              auvmpc_schedule_settings *settings);

/** Checks settings field by field in declaration order: period finite in
 *  (0, AUVMPC_SCHEDULE_SPAN_MAX], known distance mode, flags 0 or 1, floor finite in
 *  [0, AUVMPC_SCHEDULE_SPEED_MAX], step and iteration counts in range, step_period finite in
 *  [0, period].
 * @param[in]  settings settings to check
 * @param[out] detail   the first refused field and its rule, or NULL
 * @return OK; INVALID_ARGUMENT (NULL, unknown mode, a flag or count out of range);
 *         NON_FINITE; OUT_OF_DOMAIN */
auvmpc_status auvmpc_schedule_settings_validate(const auvmpc_schedule_settings *settings,
                                               auvmpc_status_detail *detail);

/** Builds the request for the manager's active waypoint from the vehicle state.
 * @param[in]  settings  scheduler settings (distance mode, use of the current)
 * @param[in]  manager   initialised waypoint manager, mission not complete
 * @param[in]  t         time, s
 * @param[in]  x         vehicle state, AUVMPC_NX values (u over ground)
 * @param[in]  current   the estimated current, NED north and east, m/s (finite), or NULL (no
 *                       current known); used only with settings->use_current
 * @param[out] request   written only on success
 * @return MISSION_COMPLETE (nothing written) once the mission is complete */
auvmpc_status auvmpc_schedule_request_build(const auvmpc_schedule_settings *settings,
                                            const auvmpc_guidance_manager *manager,
                                            auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                            const auvmpc_real *current,
                                            auvmpc_schedule_request *request);

/** Computes a plan (pure: no state). Bounded cost, see the file comment.
 * @param[in]  model    initialised model (surge coefficients and thrust bounds)
 * @param[in]  settings scheduler settings (floor speed, step and iteration counts)
 * @param[in]  request  |distance|, time_left at most AUVMPC_SCHEDULE_SPAN_MAX; speeds at most
 *                      AUVMPC_SCHEDULE_SPEED_MAX in magnitude
 * @param[out] plan     written on OK and on SCHEDULE_INFEASIBLE
 * @return OK, SCHEDULE_INFEASIBLE (plan written, see plan->reason), or an argument error
 *         (nothing written; OUT_OF_DOMAIN also when the model has no steady speed) */
auvmpc_status auvmpc_schedule_compute(const auvmpc_model *model,
                                      const auvmpc_schedule_settings *settings,
                                      const auvmpc_schedule_request *request,
                                      auvmpc_schedule_plan *plan);

/** Starts a plan for @p request (validated like auvmpc_schedule_compute); no simulation yet.
 * @param[out] job      written only on success */
auvmpc_status auvmpc_schedule_job_start(auvmpc_schedule_job *job, const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_schedule_request *request);

/** Runs at most @p max_simulations (>= 1) simulations of a started job.
 * @param[out] done 1 once job->plan holds the result
 * @return OK while running or when done and feasible; SCHEDULE_INFEASIBLE when done and the
 *         schedule cannot be met; an argument error otherwise */
auvmpc_status auvmpc_schedule_job_step(auvmpc_schedule_job *job, const auvmpc_model *model,
                                      int max_simulations, int *done);

/** Starts a scheduler: no plan yet, so the first step plans.
 * @param[out] scheduler filled on success */
auvmpc_status auvmpc_schedule_init(auvmpc_schedule *scheduler);

/** Checks that @p scheduler was made by auvmpc_schedule_init.
 * @return OK, INVALID_ARGUMENT (NULL) or NOT_INITIALIZED */
auvmpc_status auvmpc_schedule_check(const auvmpc_schedule *scheduler);

/** Whether a plan is due at @p t: no plan yet, the period has elapsed (a slack of 1e-4
 *  period absorbs the rounding of accumulated time), or (replan_at_switch) the active waypoint
 *  differs from the latest plan's target. Never due once the mission is complete.
 * @param[in]  scheduler initialised scheduler
 * @param[in]  settings  scheduler settings
 * @param[in]  manager   initialised waypoint manager
 * @param[in]  t         time, s
 * @param[out] due       1 if due, else 0 */
auvmpc_status auvmpc_schedule_is_due(const auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      int *due);

/** Records a plan computed for time @p t and advances the period clock.
 * @param[in,out] scheduler initialised scheduler
 * @param[in]     settings  scheduler settings
 * @param[in]     t         time the plan was requested at, s
 * @param[in]     plan      a plan from auvmpc_schedule_compute */
auvmpc_status auvmpc_schedule_accept(auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings, auvmpc_real t,
                                      const auvmpc_schedule_plan *plan);

/** One control step of the scheduler: if due, builds the request and starts a plan; runs
 *  settings->simulations_per_step simulations of the plan in progress (all of them for the
 *  first plan, or when 0) and records the plan once done. A spread plan takes effect some
 *  steps after its request, so it is made for that time: the distance the vehicle covers
 *  meanwhile at its present speed (settings->step_period per step) is taken off the
 *  distance and the time left. A switch to another waypoint abandons a plan in
 *  progress for the old one (with replan_at_switch). The latest finished plan stays in
 *  scheduler->plan.
 * @param[in,out] scheduler initialised scheduler
 * @param[in]     model     initialised model
 * @param[in]     settings  scheduler settings
 * @param[in]     manager   initialised waypoint manager (after this step's guidance update)
 * @param[in]     t         time, s
 * @param[in]     x         vehicle state, AUVMPC_NX values
 * @param[in]     current   estimated current, NED north and east, m/s, or NULL (none known)
 * @param[out]    updated   1 if a new plan was made this step
 * @return OK; SCHEDULE_INFEASIBLE if a plan was made this step and cannot meet its schedule;
 *         MISSION_COMPLETE (nothing changed) once the mission is complete; or an argument
 *         error (nothing changed) */
auvmpc_status auvmpc_schedule_step(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                    const auvmpc_schedule_settings *settings,
                                    const auvmpc_guidance_manager *manager, auvmpc_real t,
                                    const auvmpc_real x[AUVMPC_NX],
                                    const auvmpc_real *current, int *updated);

/** Feedback on the surge model: one observation per control step of what the vehicle did.
 *  The thrust @p thrust commanded at @p t is taken to act until the next observation. Does
 *  nothing while settings->feedback_period is 0. A block is abandoned (and a new one started)
 *  when |yaw_rate| exceeds AUVMPC_SCHEDULE_FEEDBACK_YAW_RATE or time goes back; a block of
 *  feedback_period seconds updates scheduler->thrust_factor by feedback_gain toward its
 *  measured factor, if that lies in [AUVMPC_SCHEDULE_THRUST_FACTOR_MIN, _MAX]. Plans started
 *  after that use it.
 * @param[in,out] scheduler   initialised scheduler
 * @param[in]     model       initialised model (surge mass and resistance)
 * @param[in]     settings    scheduler settings
 * @param[in]     t           time, s
 * @param[in]     surge_speed water-relative surge speed u_r, m/s (|u_r| <= SPEED_MAX)
 * @param[in]     yaw_rate    r, rad/s
 * @param[in]     thrust      commanded thrust from @p t on, N
 * @return OK or an argument error (nothing changed) */
auvmpc_status auvmpc_schedule_observe(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                      const auvmpc_schedule_settings *settings, auvmpc_real t,
                                      auvmpc_real surge_speed, auvmpc_real yaw_rate,
                                      auvmpc_real thrust);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_SCHEDULE_H */
