/* The periodic scheduler: the request from the mission state, and the scheduler object
 * (init, is_due, accept, step) that decides when to plan and spreads a plan over steps. */
#include "auvmpc/schedule.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "guidance_internal.h"
#include "schedule_internal.h"

/* ---- request from the mission state ------------------------------------------------------- */

/* The excess over the along-track distance of the kinematic LOS approach from |e| with a
 * constant lookahead: Delta G(|e| / Delta) (schedule.h, path_lookahead). */
static auvmpc_real constant_approach(auvmpc_real cross, auvmpc_real lookahead)
{
    const auvmpc_real a = AUVMPC_FABS(cross) / lookahead;
    const auvmpc_real root = AUVMPC_SQRT(AUVMPC_R(1.0) + a * a);
    return lookahead * (root - AUVMPC_R(1.0) - AUVMPC_LOG(AUVMPC_R(0.5) * (AUVMPC_R(1.0) + root)));
}

/* The far ratio's edge of the quadrature, in far lookaheads (schedule.h). */
#define APPROACH_QUADRATURE_EDGE AUVMPC_R(3.0)

/* The same with the cross-track-dependent lookahead Delta(e) (guidance.h): the integral of
 * (sqrt(e^2 + D^2) - D) / e = e / (sqrt(e^2 + D^2) + D), D = Delta(e), by 4-point
 * Gauss-Legendre over [0, min(|e|, 3 f Delta)], plus the constant formula at f Delta beyond. */
static auvmpc_real varying_approach(auvmpc_real cross, auvmpc_real lookahead,
                                    auvmpc_real far_ratio)
{
    static const auvmpc_real node[4] = {AUVMPC_R(0.0694318442029737), AUVMPC_R(0.3300094782075719),
                                        AUVMPC_R(0.6699905217924281), AUVMPC_R(0.9305681557970263)};
    static const auvmpc_real weight[4] = {AUVMPC_R(0.1739274225687269), AUVMPC_R(0.3260725774312731),
                                          AUVMPC_R(0.3260725774312731), AUVMPC_R(0.1739274225687269)};
    const auvmpc_real far = far_ratio * lookahead;
    const auvmpc_real distance = AUVMPC_FABS(cross);
    const auvmpc_real edge = APPROACH_QUADRATURE_EDGE * far;
    const auvmpc_real span = distance < edge ? distance : edge;
    auvmpc_real sum = AUVMPC_R(0.0);
    int i;
    for (i = 0; i < 4; ++i) {
        const auvmpc_real e = node[i] * span;
        const auvmpc_real d = auvmpc_guidance_lookahead_at(e, lookahead, far_ratio);
        sum += weight[i] * e / (AUVMPC_SQRT(e * e + d * d) + d);
    }
    sum *= span;
    if (distance > edge) {
        sum += constant_approach(distance, far) - constant_approach(edge, far);
    }
    return sum;
}

/* What the approach to the path adds to the along-track distance: |e| without a lookahead,
 * else the kinematic LOS approach's excess. */
static auvmpc_real approach_length(auvmpc_real cross, const auvmpc_schedule_settings *settings)
{
    if (!(settings->path_lookahead > AUVMPC_R(0.0))) {
        return AUVMPC_FABS(cross);
    }
    if (settings->path_lookahead_far_ratio < AUVMPC_R(1.0)) {
        return varying_approach(cross, settings->path_lookahead,
                                settings->path_lookahead_far_ratio);
    }
    return constant_approach(cross, settings->path_lookahead);
}

static auvmpc_real path_distance(const auvmpc_guidance_leg *leg, auvmpc_real radius,
                                 const auvmpc_schedule_settings *settings)
{
    const auvmpc_real along_left = leg->length - radius - leg->along;
    return (along_left > AUVMPC_R(0.0) ? along_left : AUVMPC_R(0.0)) +
           approach_length(leg->cross, settings);
}

/* Slowest speed the turn allowance evaluates the radius at, m/s: a vehicle nearly at rest
 * (and a zero floor) would otherwise get a radius without bound. */
#define TURN_SPEED_MIN AUVMPC_R(0.1)

/* What a turn of radius R toward a point at distance D and bearing b off the course adds to
 * D (pure pursuit): the arc R phi to the tangent through the point and the tangent L, less D
 * (a Dubins turn-straight path). With the turn's centre at R to the side of the point,
 * L^2 = D^2 - 2 D R sin b and phi = atan2(D sin b - R, D cos b) + atan2(R, L). For D >> R
 * this is the course formula R (b - sin b); the two part when R nears D, as at low speed
 * (a 90 deg turn onto a 56 m leg at 0.66 m/s, R = 25 m: 15.6 m against 9.7 m). phi is
 * taken in [0, 2 pi), b in [0, pi]. A point inside the turning circle (L^2 <= 0) is not
 * reachable this way: the course formula. */
static auvmpc_real pursuit_allowance(auvmpc_real radius, auvmpc_real distance,
                                     auvmpc_real bearing)
{
    const auvmpc_real sb = AUVMPC_SIN(bearing);
    const auvmpc_real tangent_sq = distance * (distance - AUVMPC_R(2.0) * radius * sb);
    auvmpc_real tangent, turn;
    if (!(tangent_sq > AUVMPC_R(0.0))) {
        return radius * (bearing - sb);
    }
    tangent = AUVMPC_SQRT(tangent_sq);
    turn = AUVMPC_ATAN2(distance * sb - radius, distance * AUVMPC_COS(bearing)) +
           AUVMPC_ATAN2(radius, tangent);
    if (turn < AUVMPC_R(0.0)) { /* a point behind: phi in [pi, 2 pi) */
        turn += AUVMPC_R(2.0) * AUVMPC_PI;
    }
    return radius * turn + tangent - distance;
}

/* What the turn still to make adds to the distance (schedule.h, turn_radius_speed), with
 * R = turn_radius_speed / U. For the path distance (LOS) the arc through dpsi to the course of
 * the LOS approach, chi_p + atan(-e / Delta) with the path lookahead Delta (the leg's course
 * without one), less the straight line it replaces (R dpsi of arc for R sin dpsi of progress
 * along that course): from there on the approach's own length (approach_length) counts the
 * rest of the turn onto the leg, which a lookahead of more than a turning radius lets the
 * vehicle follow. Counting the turn to the leg's course counted that part twice (c1, WP 17
 * after a 90 deg turn: up to 2.4 s early). For the straight distance (PP) the turn toward the
 * waypoint itself. */
static auvmpc_real turn_allowance(const auvmpc_schedule_settings *settings,
                                  const auvmpc_guidance_manager *manager,
                                  const auvmpc_guidance_leg *leg, const auvmpc_real x[],
                                  auvmpc_real water_speed)
{
    const auvmpc_guidance_waypoint *wp = &manager->waypoints[manager->active];
    auvmpc_real target, course, dpsi, speed, radius;
    if (!(settings->turn_radius_speed > AUVMPC_R(0.0))) {
        return AUVMPC_R(0.0);
    }
    if (settings->distance != AUVMPC_SCHEDULE_DISTANCE_PATH) {
        target = auvmpc_guidance_pursuit_course(leg, wp, x[AUVMPC_X], x[AUVMPC_Y]);
    } else if (settings->path_lookahead > AUVMPC_R(0.0)) {
        target = auvmpc_guidance_los_course(leg, settings->path_lookahead,
                                            settings->path_lookahead_far_ratio);
    } else {
        target = leg->course;
    }
    course = x[AUVMPC_PSI] + AUVMPC_ATAN2(x[AUVMPC_V], x[AUVMPC_U]); /* over ground */
    dpsi = AUVMPC_FABS(auvmpc_wrap_pi(target - course));
    speed = water_speed > settings->min_surge_speed ? water_speed : settings->min_surge_speed;
    speed = speed > TURN_SPEED_MIN ? speed : TURN_SPEED_MIN;
    radius = settings->turn_radius_speed / speed;
    if (settings->distance != AUVMPC_SCHEDULE_DISTANCE_PATH) {
        return pursuit_allowance(radius, leg->distance, dpsi);
    }
    return radius * (dpsi - AUVMPC_SIN(dpsi));
}

/* Below this distance to go, m, the request keeps the leg's component of the current. */
#define DISPLACEMENT_DISTANCE_MIN AUVMPC_R(1.0)

/* 1 when the plans count the current (use_current, and an estimate to count). */
static int uses_current(const auvmpc_schedule_settings *settings,
                        const auvmpc_estimator *estimator)
{
    return settings->use_current && estimator != NULL && estimator->samples > 0u;
}

/* The along- and cross-track current (the leg's components) and the present water-relative
 * surge speed. */
static void current_terms(const auvmpc_schedule_settings *settings,
                          const auvmpc_estimator *estimator, const auvmpc_guidance_leg *leg,
                          const auvmpc_real x[], auvmpc_schedule_request *req)
{
    req->current_along = AUVMPC_R(0.0);
    req->current_cross = AUVMPC_R(0.0);
    req->surge_speed = x[AUVMPC_U];
    if (uses_current(settings, estimator)) {
        const auvmpc_real psi = x[AUVMPC_PSI];
        req->current_along = estimator->north * AUVMPC_COS(leg->course) +
                             estimator->east * AUVMPC_SIN(leg->course);
        req->current_cross = -estimator->north * AUVMPC_SIN(leg->course) +
                             estimator->east * AUVMPC_COS(leg->course);
        req->surge_speed = x[AUVMPC_U] - (estimator->north * AUVMPC_COS(psi) +
                                          estimator->east * AUVMPC_SIN(psi));
    }
}

/* The current's share of the ground distance, m/s: its component along the displacement to
 * the acceptance circle over the distance the request flies. The line integral of a constant
 * current along any path is its dot product with the path's displacement, so this is the mean
 * of its component along the path actually flown: the LOS approach from a cross-track error,
 * or the line straight to the waypoint (PP), not the leg's course. With the leg's component
 * the plans missed by up to 2.4 s (LOS) and 2.0 s (PP) on the 31 s leg after a 90 deg turn in
 * 0.3-0.4 m/s currents (c1): flown at 57 deg to the leg at first, the approach met a current
 * the plan had not counted. The distance includes the approach's and the turn's extra
 * lengths, which add no displacement. Keeps the leg's component below 1 m to go. */
static auvmpc_real current_along_path(const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager,
                                      const auvmpc_guidance_leg *leg, const auvmpc_real x[],
                                      const auvmpc_estimator *estimator,
                                      const auvmpc_schedule_request *req)
{
    const auvmpc_real radius = manager->acceptance_radius;
    auvmpc_real along_displacement;
    if (!(req->distance > DISPLACEMENT_DISTANCE_MIN)) {
        return req->current_along;
    }
    if (settings->distance == AUVMPC_SCHEDULE_DISTANCE_PATH) {
        /* to the point of the leg a radius before its end: along the leg, and back across */
        const auvmpc_real left = leg->length - radius - leg->along;
        along_displacement = req->current_along * (left > AUVMPC_R(0.0) ? left : AUVMPC_R(0.0)) -
                             req->current_cross * leg->cross;
    } else {
        /* to the circle on the line to the waypoint */
        const auvmpc_guidance_waypoint *wp = &manager->waypoints[manager->active];
        const auvmpc_real left = leg->distance - radius;
        if (!(left > AUVMPC_R(0.0))) {
            return req->current_along;
        }
        along_displacement = (estimator->north * (wp->x - x[AUVMPC_X]) +
                              estimator->east * (wp->y - x[AUVMPC_Y])) *
                             (left / leg->distance);
    }
    {
        /* the mean component of a constant current along a path cannot exceed its speed; the
         * LOS approach length, shorter than |e|, could make it seem to where the approach will
         * not close e before the circle */
        const auvmpc_real speed = AUVMPC_SQRT(estimator->north * estimator->north +
                                              estimator->east * estimator->east);
        return auvmpc_clamp(along_displacement / req->distance, -speed, speed);
    }
}

static auvmpc_status check_build_args(const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      const auvmpc_real x[],
                                      const auvmpc_estimator *estimator,
                                      const auvmpc_schedule_request *request)
{
    auvmpc_status status = auvmpc_schedule_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (manager == NULL || x == NULL || request == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (estimator != NULL && auvmpc_estimator_check(estimator) != AUVMPC_STATUS_OK) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    if (!AUVMPC_ISFINITE(t)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    return auvmpc_all_finite(x, AUVMPC_NX) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_NON_FINITE;
}

/* auvmpc_schedule_request_build past its argument checks: the settings valid, the manager
 * initialised, t and x finite, x's position in range, the estimator NULL or initialised.
 * @p with_turn 0 leaves the turn allowance out: the step builds a request on every call to
 * check it, but plans (and so needs the allowance) only when one is due. */
static auvmpc_status request_core(const auvmpc_schedule_settings *settings,
                                  const auvmpc_guidance_manager *manager, auvmpc_real t,
                                  const auvmpc_real x[], const auvmpc_estimator *estimator,
                                  int with_turn, auvmpc_schedule_request *request)
{
    auvmpc_schedule_request req;
    auvmpc_guidance_leg leg;
    if (manager->complete) {
        return AUVMPC_STATUS_MISSION_COMPLETE;
    }
    auvmpc_guidance_leg_core(&manager->waypoints[manager->active - 1],
                             &manager->waypoints[manager->active], x[AUVMPC_X], x[AUVMPC_Y],
                             &leg);
    memset(&req, 0, sizeof req); /* defined padding (see auvmpc_model_init) */
    req.target = manager->active;
    req.time_left = manager->waypoints[manager->active].t - t;
    if (!AUVMPC_ISFINITE(req.time_left)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    if (settings->distance == AUVMPC_SCHEDULE_DISTANCE_PATH) {
        req.distance =
            path_distance(&leg, manager->acceptance_radius, settings);
    } else {
        req.distance = leg.distance - manager->acceptance_radius;
    }
    current_terms(settings, estimator, &leg, x, &req);
    if (with_turn) {
        req.distance += turn_allowance(settings, manager, &leg, x, req.surge_speed);
    }
    if (uses_current(settings, estimator)) {
        req.current_along = current_along_path(settings, manager, &leg, x, estimator, &req);
    }
    *request = req;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_request_build(const auvmpc_schedule_settings *settings,
                                            const auvmpc_guidance_manager *manager,
                                            auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                            const auvmpc_estimator *estimator,
                                            auvmpc_schedule_request *request)
{
    auvmpc_guidance_leg leg;
    auvmpc_status status = check_build_args(settings, manager, t, x, estimator, request);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Validates the manager and the position (the core computes the same leg again). */
    status = auvmpc_guidance_manager_active_leg(manager, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return request_core(settings, manager, t, x, estimator, 1, request);
}

/* The feedback's thrust factor for a plan: 1 unless it lies in its range (a factor the
 * feedback cannot produce, e.g. written by hand, is not planned with; a comparison, so a NaN
 * fails it too). */
static auvmpc_real plan_factor(const auvmpc_schedule *s)
{
    const auvmpc_real f = s->thrust_factor;
    return f >= AUVMPC_SCHEDULE_THRUST_FACTOR_MIN && f <= AUVMPC_SCHEDULE_THRUST_FACTOR_MAX
               ? f
               : AUVMPC_R(1.0);
}

/* ---- periodic scheduler ------------------------------------------------------------------- */

auvmpc_status auvmpc_schedule_init(auvmpc_schedule *scheduler)
{
    auvmpc_schedule s;
    if (scheduler == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* the job is unused until a plan starts: defined all the same */
    s.plan.thrust = AUVMPC_R(0.0);
    s.plan.surge_speed = AUVMPC_R(0.0);
    s.plan.covered = AUVMPC_R(0.0);
    s.plan.distance = AUVMPC_R(0.0);
    s.plan.time_left = AUVMPC_R(0.0);
    s.plan.reason = AUVMPC_SCHEDULE_ON_TIME;
    s.plan.feasible = 0;
    s.plan.simulations = 0;
    s.plan.target = -1;
    s.anchor = AUVMPC_R(0.0);
    s.next_time = AUVMPC_R(0.0);
    s.has_plan = 0;
    s.job_active = 0;
    s.job.magic = 0u;
    s.updates = 0u;
    s.infeasible = 0u;
    s.thrust_factor = AUVMPC_R(1.0);
    s.block_active = 0;
    s.blocks = 0u;
    s.magic = SCHEDULER_MAGIC;
    *scheduler = s;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_check(const auvmpc_schedule *scheduler)
{
    if (scheduler == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return scheduler->magic == SCHEDULER_MAGIC ? AUVMPC_STATUS_OK
                                               : AUVMPC_STATUS_NOT_INITIALIZED;
}

/* auvmpc_schedule_is_due past its argument checks (scheduler, settings, manager valid, t
 * finite). */
static int due_core(const auvmpc_schedule *scheduler, const auvmpc_schedule_settings *settings,
                    const auvmpc_guidance_manager *manager, auvmpc_real t)
{
    const int is_due = !scheduler->has_plan ||
                       t + PERIOD_SLACK * settings->period >= scheduler->next_time ||
                       (settings->replan_at_switch && manager->active != scheduler->plan.target);
    return manager->complete ? 0 : is_due;
}

auvmpc_status auvmpc_schedule_is_due(const auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      int *due)
{
    auvmpc_status status = auvmpc_schedule_check(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings, NULL);
    }
    if (status == AUVMPC_STATUS_OK && due == NULL) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_OK && !AUVMPC_ISFINITE(t)) {
        status = AUVMPC_STATUS_NON_FINITE;
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_guidance_manager_check(manager);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    *due = due_core(scheduler, settings, manager, t);
    return AUVMPC_STATUS_OK;
}

/* Next time on the grid anchor + k period strictly after t (with the slack). fmod is exact, so
 * the grid does not drift however long the mission runs. */
static auvmpc_real next_on_grid(auvmpc_real anchor, auvmpc_real period, auvmpc_real t)
{
    const auvmpc_real slack = PERIOD_SLACK * period;
    auvmpc_real phase = AUVMPC_FMOD(t - anchor + slack, period);
    if (phase < AUVMPC_R(0.0)) {
        phase += period;
    }
    return t + slack - phase + period;
}

static auvmpc_status accept_core(auvmpc_schedule *scheduler,
                                 const auvmpc_schedule_settings *settings, auvmpc_real t,
                                 const auvmpc_schedule_plan *plan);

auvmpc_status auvmpc_schedule_accept(auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings, auvmpc_real t,
                                      const auvmpc_schedule_plan *plan)
{
    auvmpc_status status = auvmpc_schedule_check(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings, NULL);
    }
    if (status == AUVMPC_STATUS_OK && plan == NULL) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return accept_core(scheduler, settings, t, plan);
}

/* auvmpc_schedule_accept past its argument checks (scheduler initialised, settings valid, plan
 * non-NULL); the values are checked here, the public function's last check. */
static auvmpc_status accept_core(auvmpc_schedule *scheduler,
                                 const auvmpc_schedule_settings *settings, auvmpc_real t,
                                 const auvmpc_schedule_plan *plan)
{
    int restart;
    if (!AUVMPC_ISFINITE(t) || !AUVMPC_ISFINITE(plan->thrust) ||
        !AUVMPC_ISFINITE(plan->surge_speed) || !AUVMPC_ISFINITE(plan->covered)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    restart = !scheduler->has_plan ||
              (settings->replan_at_switch && plan->target != scheduler->plan.target);
    if (restart) {
        scheduler->anchor = t;
    }
    scheduler->next_time = next_on_grid(scheduler->anchor, settings->period, t);
    scheduler->plan = *plan;
    scheduler->has_plan = 1;
    scheduler->updates = auvmpc_saturating_increment(scheduler->updates);
    if (!plan->feasible) {
        scheduler->infeasible = auvmpc_saturating_increment(scheduler->infeasible);
    }
    return AUVMPC_STATUS_OK;
}

/* Runs the plan in progress by the step's budget and records it once done and, with
 * wait_for_lead, due: a plan whose request was led (lead_request) then takes effect at the
 * time it was made for even when its bisection stops early (a schedule found too early or
 * too late after a simulation or two), because its distance already counts the lead as
 * flown under the plan in force. */
static auvmpc_status continue_job(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                  const auvmpc_schedule_settings *settings, auvmpc_real t,
                                  int *updated)
{
    const int whole = PLAN_SIMULATIONS_MAX;
    const int budget = !scheduler->has_plan || settings->simulations_per_step == 0
                           ? whole
                           : settings->simulations_per_step;
    int done = 0;
    auvmpc_status status, plan_status;
    plan_status = auvmpc_schedule_job_step_core(&scheduler->job, model, budget, &done);
    if (plan_status != AUVMPC_STATUS_OK && plan_status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        scheduler->job_active = 0;
        return plan_status;
    }
    *updated = 0;
    if (!done || (settings->wait_for_lead &&
                  t + AUVMPC_R(0.5) * settings->step_period < scheduler->job.effective_at)) {
        return AUVMPC_STATUS_OK;
    }
    scheduler->job_active = 0;
    status = accept_core(scheduler, settings, scheduler->job.requested_at, &scheduler->job.plan);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    *updated = 1;
    return plan_status;
}

/* Control steps a spread plan takes: at most 3 + bisection_iterations simulations,
 * simulations_per_step (> 0) of them per step. */
static int plan_steps(const auvmpc_schedule_settings *settings)
{
    const int per_step = settings->simulations_per_step;
    const int steps = (3 + settings->bisection_iterations + per_step - 1) / per_step;
    return steps;
}

/* A plan spread over k steps takes effect k - 1 step periods after its request: plan for
 * then, assuming the present ground speed meanwhile (the plan in force holds it). */
static auvmpc_real lead_request(const auvmpc_schedule *scheduler,
                                const auvmpc_schedule_settings *settings,
                                auvmpc_schedule_request *request)
{
    const int per_step = settings->simulations_per_step;
    auvmpc_real lead;
    int steps;
    if (!scheduler->has_plan || per_step == 0) {
        return AUVMPC_R(0.0); /* made at once: no lead */
    }
    steps = plan_steps(settings);
    lead = (auvmpc_real)(steps - 1) * settings->step_period;
    if (!(lead < request->time_left)) {
        return AUVMPC_R(0.0); /* too close to the deadline to lead it */
    }
    request->distance -= (request->surge_speed + request->current_along) * lead;
    request->time_left -= lead;
    return lead;
}

static auvmpc_status step_with_request(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                       const auvmpc_schedule_settings *settings, auvmpc_real t,
                                       int due, auvmpc_schedule_request *request, int *updated);

/* 1 if a periodic plan for the waypoint of the plan in force is held back: with re-planning
 * at the switch, a vehicle that reaches the acceptance circle at its present ground speed
 * within twice the time a spread plan takes to take effect would get a plan for a few
 * seconds at most (measured: full thrust for a fraction of a second's lateness, 1 m/s more
 * speed at the switch), which the next leg, planned at the switch anyway, then inherits as
 * a speed transient (Table 2 at 1 m/s: the last waypoint 12 s early). */
static int holds(const auvmpc_schedule *scheduler, const auvmpc_schedule_settings *settings,
                 const auvmpc_schedule_request *request)
{
    const int per_step = settings->simulations_per_step;
    auvmpc_real hold, speed;
    if (!scheduler->has_plan || !settings->replan_at_switch || per_step == 0 ||
        scheduler->plan.target != request->target) {
        return 0;
    }
    hold = AUVMPC_R(2.0) * (auvmpc_real)plan_steps(settings) * settings->step_period;
    speed = request->surge_speed + request->current_along;
    return speed > AUVMPC_R(0.0) && request->distance < speed * hold;
}

auvmpc_status auvmpc_schedule_step(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                    const auvmpc_schedule_settings *settings,
                                    const auvmpc_guidance_manager *manager, auvmpc_real t,
                                    const auvmpc_real x[AUVMPC_NX],
                                    const auvmpc_estimator *estimator, int *updated)
{
    auvmpc_schedule_request request;
    int due = 0;
    auvmpc_status status;
    if (updated == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_check(model); /* checked on every call, not only when planning */
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_schedule_is_due(scheduler, settings, manager, t, &due);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Build even when not due, so that bad arguments are reported on every call. */
    status = auvmpc_schedule_request_build(settings, manager, t, x, estimator, &request);
    if (status != AUVMPC_STATUS_OK) {
        return status; /* MISSION_COMPLETE included: nothing changes */
    }
    return step_with_request(scheduler, model, settings, t, due, &request, updated);
}

/* Preconditions: schedule_internal.h (what the public function checks above). */
auvmpc_status auvmpc_schedule_step_core(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_guidance_manager *manager, auvmpc_real t,
                                        const auvmpc_real x[AUVMPC_NX],
                                        const auvmpc_estimator *estimator, int *updated)
{
    auvmpc_schedule_request request;
    const int due = due_core(scheduler, settings, manager, t);
    auvmpc_status status;
    /* Nothing to plan and nothing in progress: step_with_request would only clear the flag,
     * so the request (the leg, the current terms: four sines and cosines) is not built. The
     * request's own failures cannot happen here but for a completed mission: t is finite
     * and so is every waypoint's time. */
    if (!due && !scheduler->job_active) {
        if (manager->complete) {
            return AUVMPC_STATUS_MISSION_COMPLETE;
        }
        *updated = 0;
        return AUVMPC_STATUS_OK;
    }
    status = request_core(settings, manager, t, x, estimator, due, &request);
    if (status != AUVMPC_STATUS_OK) {
        return status; /* MISSION_COMPLETE included: nothing changes */
    }
    return step_with_request(scheduler, model, settings, t, due, &request, updated);
}

/* The step once the request is built (both the public function and the core). */
static auvmpc_status step_with_request(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                       const auvmpc_schedule_settings *settings, auvmpc_real t,
                                       int due, auvmpc_schedule_request *request, int *updated)
{
    auvmpc_real lead;
    auvmpc_status status;
    /* A plan in progress for a waypoint that is behind us now is dropped. */
    if (scheduler->job_active &&
        !(settings->replan_at_switch && scheduler->job.request.target != request->target)) {
        return continue_job(scheduler, model, settings, t, updated);
    }
    if (due && holds(scheduler, settings, request)) {
        due = 0;
    }
    if (!due) {
        scheduler->job_active = 0;
        *updated = 0;
        return AUVMPC_STATUS_OK;
    }
    lead = lead_request(scheduler, settings, request);
    /* Built in place: auvmpc_schedule_job_start writes the whole job (zeroed padding
     * included) only on success, so a refused plan leaves the scheduler's job untouched,
     * and no copy of the job is staged on this frame, which stays live while the plan runs. */
    status = auvmpc_schedule_job_start_factor(&scheduler->job, model, settings, request,
                                              plan_factor(scheduler));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    scheduler->job.requested_at = t;
    scheduler->job.effective_at = t + lead;
    scheduler->job_active = 1;
    return continue_job(scheduler, model, settings, t, updated);
}

