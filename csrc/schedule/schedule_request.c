/* The scheduler's request from the mission state: the distance to go (along the path with the
 * LOS approach, or straight to the circle), the turn still to make, the current's share, and
 * auvmpc_schedule_request_build. */
#include "auvmpc/schedule.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "../guidance/guidance_internal.h"
#include "schedule_internal.h"

/* ---- request from the mission state ------------------------------------------------------- */

/* Beyond this |e| / Delta, sqrt(1 + a^2) is a to the last bit (1 / (2 a^2) below half an ulp),
 * while a^2 may overflow. */
#if AUVMPC_USE_FLOAT
#define APPROACH_ROOT_EXACT AUVMPC_R(1.0e4)
#else
#define APPROACH_ROOT_EXACT AUVMPC_R(1.0e8)
#endif

/* The excess over the along-track distance of the kinematic LOS approach from |e| with a
 * constant lookahead: Delta G(|e| / Delta) (schedule.h, path_lookahead). A lookahead tiny
 * against |e| (a subnormal one: a = inf) made it inf - inf, a NaN distance: there the root is a,
 * Delta a = |e|, and the excess tends to |e|. */
static auvmpc_real constant_approach(auvmpc_real cross, auvmpc_real lookahead)
{
    const auvmpc_real e = AUVMPC_FABS(cross);
    const auvmpc_real a = e / lookahead;
    if (a > APPROACH_ROOT_EXACT) {
        if (!AUVMPC_ISFINITE(a)) {
            return e;
        }
        return e - lookahead * (AUVMPC_R(1.0) + AUVMPC_LOG(AUVMPC_R(0.5) * (AUVMPC_R(1.0) + a)));
    }
    {
        const auvmpc_real root = AUVMPC_SQRT(AUVMPC_R(1.0) + a * a);
        return lookahead *
               (root - AUVMPC_R(1.0) - AUVMPC_LOG(AUVMPC_R(0.5) * (AUVMPC_R(1.0) + root)));
    }
}

/* The far ratio's edge of the quadrature, in far lookaheads (schedule.h). */
#define APPROACH_QUADRATURE_EDGE AUVMPC_R(3.0)

/* The same with the cross-track-dependent lookahead Delta(e) (guidance.h): the integral of
 * (sqrt(e^2 + D^2) - D) / e = e / (sqrt(e^2 + D^2) + D), D = Delta(e), by 4-point
 * Gauss-Legendre over [0, min(|e|, 3 f Delta)], plus the constant formula at f Delta beyond. */
static auvmpc_real varying_approach(auvmpc_real cross, auvmpc_real lookahead,
                                    auvmpc_real far_ratio)
{
    /* 4-point Gauss-Legendre on [0, 1]: nodes (1 -+ x_i) / 2, weights w_i / 2 */
    static const auvmpc_real node[4] = {
        AUVMPC_R(0.0694318442029737), AUVMPC_R(0.3300094782075719),
        AUVMPC_R(0.6699905217924281), AUVMPC_R(0.9305681557970263)};
    static const auvmpc_real weight[4] = {
        AUVMPC_R(0.1739274225687269), AUVMPC_R(0.3260725774312731),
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
static auvmpc_real approach_length(auvmpc_real cross, auvmpc_real lookahead,
                                   auvmpc_real far_ratio)
{
    if (!(lookahead > AUVMPC_R(0.0))) {
        return AUVMPC_FABS(cross);
    }
    if (far_ratio < AUVMPC_R(1.0)) {
        return varying_approach(cross, lookahead, far_ratio);
    }
    return constant_approach(cross, lookahead);
}

static auvmpc_real path_distance(const auvmpc_guidance_leg *leg, auvmpc_real radius,
                                 const auvmpc_schedule_settings *settings)
{
    const auvmpc_real along_left = leg->length - radius - leg->along;
    return (along_left > AUVMPC_R(0.0) ? along_left : AUVMPC_R(0.0)) +
           approach_length(leg->cross, settings->path_lookahead,
                           settings->path_lookahead_far_ratio);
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

/* The path's turn at radius R (LOS): the arc through dpsi to the course of the LOS approach,
 * chi_p + atan(-e / Delta) with the path lookahead Delta (the leg's course without one), less
 * the straight line it replaces (R dpsi of arc for R sin dpsi of progress along that course):
 * from there on the approach's own length counts the rest of the turn onto the leg. Counting
 * the turn to the leg's course instead counted that part twice (c1, WP 17 after a 90 deg turn:
 * up to 2.4 s early). Unless the turn carries the vehicle across the leg: a vehicle at e whose
 * course is h off the leg's ends its turn parallel to the leg at e' = e + sgn(h) R (1 - cos h),
 * R sin|h| further along, after R |h| of arc, and comes back from e' beyond the leg (a survey's
 * cross leg at 1.0 m/s: R = 16.6 m from a 10 m circle, 6 m beyond). The path is then the
 * larger of the two: R |h| + (left - R sin|h|) + approach(e') against left + approach(e). */
/* Slowest fraction of the entry speed a turn is taken to keep (turn_speed_loss). */
#define TURN_SPEED_RATIO_MIN AUVMPC_R(0.1)

/* What the turn's lower speed adds to an arc of length @p arc entered at @p speed:
 * arc (1 / ratio - 1) with ratio = 1 - k U^2, the distance the straight speed covers in the
 * extra time (turn_speed_loss). */
static auvmpc_real slow_arc(const auvmpc_schedule_turn *turn, auvmpc_real arc, auvmpc_real speed)
{
    auvmpc_real ratio;
    if (!(turn->speed_loss > AUVMPC_R(0.0))) {
        return AUVMPC_R(0.0);
    }
    ratio = AUVMPC_R(1.0) - turn->speed_loss * speed * speed;
    ratio = ratio > TURN_SPEED_RATIO_MIN ? ratio : TURN_SPEED_RATIO_MIN;
    return arc * (AUVMPC_R(1.0) / ratio - AUVMPC_R(1.0));
}

static auvmpc_real path_turn_length(const auvmpc_schedule_turn *turn, auvmpc_real radius,
                                    auvmpc_real speed)
{
    const auvmpc_real h = turn->heading, e = turn->cross;
    const auvmpc_real arc = radius * AUVMPC_FABS(h);
    const auvmpc_real shift = radius * (AUVMPC_R(1.0) - AUVMPC_COS(h));
    const auvmpc_real end = h > AUVMPC_R(0.0) ? e + shift : e - shift;
    const auvmpc_real lead = radius * (turn->dpsi - AUVMPC_SIN(turn->dpsi));
    auvmpc_real rest, beyond;
    if (!((e > AUVMPC_R(0.0) && end < AUVMPC_R(0.0)) ||
          (e < AUVMPC_R(0.0) && end > AUVMPC_R(0.0)))) {
        return lead + slow_arc(turn, radius * turn->dpsi, speed);
    }
    rest = turn->left - radius * AUVMPC_SIN(AUVMPC_FABS(h));
    beyond = arc + (rest > AUVMPC_R(0.0) ? rest : AUVMPC_R(0.0)) +
             approach_length(end, turn->lookahead, turn->far_ratio) -
             (turn->left + approach_length(e, turn->lookahead, turn->far_ratio));
    return (beyond > lead ? beyond : lead) + slow_arc(turn, arc, speed);
}

auvmpc_real auvmpc_schedule_turn_length(const auvmpc_schedule_turn *turn, auvmpc_real speed)
{
    auvmpc_real u, radius;
    if (turn->mode == 0) {
        return AUVMPC_R(0.0);
    }
    u = speed > turn->min_speed ? speed : turn->min_speed;
    u = u > TURN_SPEED_MIN ? u : TURN_SPEED_MIN;
    radius = turn->radius_speed / u;
    if (turn->mode == 2) {
        return pursuit_allowance(radius, turn->left, turn->heading) +
               slow_arc(turn, radius * turn->heading, u);
    }
    return path_turn_length(turn, radius, u);
}

/* The turn still to make (schedule.h, turn_radius_speed), with R = turn_radius_speed / U: its
 * geometry, kept in the request for the plan to count at each speed it tries, and its length
 * at the present water speed. For the path distance (LOS) path_turn_length; for the straight
 * distance (PP) the turn toward the waypoint itself. */
static void turn_geometry(const auvmpc_schedule_settings *settings,
                          const auvmpc_guidance_manager *manager, const auvmpc_guidance_leg *leg,
                          const auvmpc_real x[], auvmpc_real water_speed,
                          auvmpc_schedule_turn *turn)
{
    const auvmpc_guidance_waypoint *wp = &manager->waypoints[manager->active];
    const auvmpc_real course = x[AUVMPC_PSI] + AUVMPC_ATAN2(x[AUVMPC_V], x[AUVMPC_U]); /* over ground */
    auvmpc_real target;
    memset(turn, 0, sizeof *turn);
    if (!(settings->turn_radius_speed > AUVMPC_R(0.0))) {
        return;
    }
    turn->radius_speed = settings->turn_radius_speed;
    turn->min_speed = settings->min_surge_speed;
    turn->speed_loss = settings->turn_speed_loss;
    if (settings->distance != AUVMPC_SCHEDULE_DISTANCE_PATH) {
        target = auvmpc_guidance_pursuit_course(leg, wp, x[AUVMPC_X], x[AUVMPC_Y]);
        turn->mode = 2;
        turn->heading = AUVMPC_FABS(auvmpc_wrap_pi(target - course));
        turn->left = leg->distance;
    } else {
        const auvmpc_real left = leg->length - manager->acceptance_radius - leg->along;
        target = settings->path_lookahead > AUVMPC_R(0.0)
                     ? auvmpc_guidance_los_course(leg, settings->path_lookahead,
                                                  settings->path_lookahead_far_ratio)
                     : leg->course;
        turn->mode = 1;
        turn->heading = auvmpc_wrap_pi(course - leg->course);
        turn->dpsi = AUVMPC_FABS(auvmpc_wrap_pi(target - course));
        turn->cross = leg->cross;
        turn->left = left > AUVMPC_R(0.0) ? left : AUVMPC_R(0.0);
        turn->lookahead = settings->path_lookahead;
        turn->far_ratio = settings->path_lookahead_far_ratio;
    }
    turn->counted = auvmpc_schedule_turn_length(turn, water_speed);
}

/* Below this distance to go, m, the request keeps the leg's component of the current. */
#define DISPLACEMENT_DISTANCE_MIN AUVMPC_R(1.0)

/* 1 when the plans count the current (use_current, and an estimate to count). */
static int uses_current(const auvmpc_schedule_settings *settings, const auvmpc_real *current)
{
    return settings->use_current && current != NULL;
}

/* The along- and cross-track current (the leg's components) and the present water-relative
 * surge speed. */
static void current_terms(const auvmpc_schedule_settings *settings,
                          const auvmpc_real *current, const auvmpc_guidance_leg *leg,
                          const auvmpc_real x[], auvmpc_schedule_request *req)
{
    req->current_along = AUVMPC_R(0.0);
    req->current_cross = AUVMPC_R(0.0);
    req->surge_speed = x[AUVMPC_U];
    if (uses_current(settings, current)) {
        const auvmpc_real psi = x[AUVMPC_PSI];
        req->current_along = current[0] * AUVMPC_COS(leg->course) +
                             current[1] * AUVMPC_SIN(leg->course);
        req->current_cross = -current[0] * AUVMPC_SIN(leg->course) +
                             current[1] * AUVMPC_COS(leg->course);
        req->surge_speed = x[AUVMPC_U] - (current[0] * AUVMPC_COS(psi) +
                                          current[1] * AUVMPC_SIN(psi));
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
                                      const auvmpc_real *current,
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
        along_displacement = (current[0] * (wp->x - x[AUVMPC_X]) +
                              current[1] * (wp->y - x[AUVMPC_Y])) *
                             (left / leg->distance);
    }
    {
        /* the mean component of a constant current along a path cannot exceed its speed; the
         * LOS approach length, shorter than |e|, could make it seem to where the approach will
         * not close e before the circle */
        const auvmpc_real speed = AUVMPC_SQRT(current[0] * current[0] +
                                              current[1] * current[1]);
        return auvmpc_clamp(along_displacement / req->distance, -speed, speed);
    }
}

static auvmpc_status check_build_args(const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      const auvmpc_real x[],
                                      const auvmpc_real *current,
                                      const auvmpc_schedule_request *request)
{
    auvmpc_status status = auvmpc_schedule_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (manager == NULL || x == NULL || request == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(t) || (current != NULL && !auvmpc_all_finite(current, 2))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!auvmpc_all_finite(x, AUVMPC_NX)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    /* a current the plans would refuse (schedule.h, AUVMPC_SCHEDULE_SPEED_MAX) is refused here:
     * in float its products with a distance overflowed into an infinite current_along */
    if (uses_current(settings, current) && (AUVMPC_FABS(current[0]) > AUVMPC_SCHEDULE_SPEED_MAX ||
                                            AUVMPC_FABS(current[1]) > AUVMPC_SCHEDULE_SPEED_MAX)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

/* Preconditions: schedule_internal.h. */
auvmpc_status auvmpc_schedule_request_core(const auvmpc_schedule_settings *settings,
                                           const auvmpc_guidance_manager *manager, auvmpc_real t,
                                           const auvmpc_real x[], const auvmpc_real *current,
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
    current_terms(settings, current, &leg, x, &req);
    if (with_turn) {
        turn_geometry(settings, manager, &leg, x, req.surge_speed, &req.turn);
        req.distance += req.turn.counted;
    }
    if (uses_current(settings, current)) {
        req.current_along = current_along_path(settings, manager, &leg, x, current, &req);
    }
    *request = req;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_request_build(const auvmpc_schedule_settings *settings,
                                            const auvmpc_guidance_manager *manager,
                                            auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                            const auvmpc_real *current,
                                            auvmpc_schedule_request *request)
{
    auvmpc_guidance_leg leg;
    auvmpc_status status = check_build_args(settings, manager, t, x, current, request);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Validates the manager and the position (the core computes the same leg again). */
    status = auvmpc_guidance_manager_active_leg(manager, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_schedule_request_core(settings, manager, t, x, current, 1, request);
}
