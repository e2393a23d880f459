/* What the default preset adds to the paper's step (real time; docs/PRESETS.md): the state
 * the NMPC predicts from (through the water), its rudder weights for the speed flown, the LOS
 * lookahead for the planned speed, the S-curve that burns surplus time, and the scheduler's
 * observation of the surge. Each does nothing while its setting is 0, so the paper preset's
 * step is the paper's. */
#include <math.h>
#include <stddef.h>

#include "autopilot_internal.h"
#include "../solver/cgmres_internal.h"
#include "../schedule/schedule_internal.h"

/* The state the NMPC predicts from: the measured one, with the body velocities through the
 * water when the settings ask for them: nu_r = nu - R(psi)^T c (Fossen 2011, Sec. 10.3), the
 * current rotated into the body frame. */
void auvmpc_autopilot_solver_state(const auvmpc_autopilot *ap, const auvmpc_real x[AUVMPC_NX],
                                   auvmpc_real z[AUVMPC_NX])
{
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        z[i] = x[i];
    }
    if (ap->settings.water_relative) {
        const auvmpc_real *c = ap->step.current;
        const auvmpc_real cp = AUVMPC_COS(x[AUVMPC_PSI]), sp = AUVMPC_SIN(x[AUVMPC_PSI]);
        z[AUVMPC_U] -= c[0] * cp + c[1] * sp;
        z[AUVMPC_V] -= -c[0] * sp + c[1] * cp;
    }
}

/* The NMPC's rudder weights for the speed it flies at (rudder_weight_speed): the given weights
 * and the rudders' dummy penalties times (U / U_ref)^2. The heading error the rudder can take
 * off within the horizon grows with U^2 (Eq. 5), so every term that prices the rudder scales
 * with it, the penalty that keeps it off its bound too: with the weights alone scaled, that
 * penalty held the rudder at 9 deg of 15 through a 90 deg turn at 0.85 m/s (a 1.0 m/s
 * schedule: 3-4 s late at the last waypoint). The rate term, a property of the servo, stays.
 * Only the objective changes; the solver's scaling, a change of variables fixed at init, stays
 * valid for any positive weight. */
void auvmpc_autopilot_rudder_weights(auvmpc_autopilot *ap, const auvmpc_real z[AUVMPC_NX])
{
    const auvmpc_cgmres_weights *given = &ap->settings.solver.weights;
    const auvmpc_real ref = ap->settings.rudder_weight_speed;
    auvmpc_real ratio, factor, rudder[2], dummy[2];
    int j;
    if (!(ref > AUVMPC_R(0.0))) {
        return;
    }
    ratio = auvmpc_clamp(AUVMPC_FABS(z[AUVMPC_U]) / ref, AUVMPC_R(0.1), AUVMPC_R(10.0));
    factor = ratio * ratio;
    for (j = 0; j < 2; ++j) {
        rudder[j] = given->rudder[j] * factor;
        dummy[j] = given->dummy[j + 1] * factor;
    }
    auvmpc_cgmres_set_rudder_weights(&ap->solver, rudder, dummy);
}

/* The full-rudder turning radius at @p speed from the table of auvmpc_autopilot_adapted
 * (linear in 1 / U between its speeds, exact for the 1 / U law; at its ends its end values);
 * R_max U_floor / U where there is no table. */
static auvmpc_real radius_at(const auvmpc_autopilot *ap, auvmpc_real speed)
{
    const auvmpc_autopilot_adapted *a = &ap->adapted;
    const auvmpc_real *u = a->radius_speed, *r = a->radius;
    int k;
    if (!(u[0] > AUVMPC_R(0.0))) {
        return ap->settings.turning_radius_max * a->steering_speed / speed;
    }
    if (speed <= u[0]) {
        return r[0];
    }
    for (k = 1; k < AUVMPC_AUTOPILOT_RADIUS_SPEEDS; ++k) {
        if (speed <= u[k]) {
            const auvmpc_real w = (AUVMPC_R(1.0) / u[k - 1] - AUVMPC_R(1.0) / speed) /
                                  (AUVMPC_R(1.0) / u[k - 1] - AUVMPC_R(1.0) / u[k]);
            return r[k - 1] + w * (r[k] - r[k - 1]);
        }
    }
    return r[AUVMPC_AUTOPILOT_RADIUS_SPEEDS - 1];
}

/* The LOS lookahead for the latest plan's speed (lookahead_turning_radii): k R(u_d) with R the
 * model's full-rudder turning radius at u_d (radius_at), never below Delta_0 nor evaluated
 * below the floor. The scheduler's path distance assumes the same lookahead. */
void auvmpc_autopilot_adapt_lookahead(auvmpc_autopilot *ap)
{
    const auvmpc_autopilot_settings *s = &ap->settings;
    const auvmpc_real floor = ap->adapted.steering_speed; /* its radius: turning_radius_max */
    auvmpc_real speed, lookahead;
    if (!(s->lookahead_turning_radii > AUVMPC_R(0.0)) || !(floor > AUVMPC_R(0.0)) ||
        !ap->scheduler.has_plan) {
        return;
    }
    speed = ap->scheduler.plan.surge_speed > floor ? ap->scheduler.plan.surge_speed : floor;
    lookahead = s->lookahead_turning_radii * radius_at(ap, speed);
    if (lookahead < s->guidance.lookahead) {
        lookahead = s->guidance.lookahead;
    }
    ap->adapted.guidance.lookahead = lookahead;
    if (s->schedule.path_lookahead > AUVMPC_R(0.0)) {
        ap->adapted.schedule.path_lookahead = lookahead;
    }
}

/* The heading for the course @p chi_d (crab_from_current): chi_d less the crab angle of the
 * estimated current at the latest plan's speed; @p psi_d (the guidance's) when off. */
auvmpc_real auvmpc_autopilot_crab_heading(const auvmpc_autopilot *ap,
                                          const auvmpc_real x[AUVMPC_NX], auvmpc_real chi_d,
                                          auvmpc_real psi_d)
{
    const auvmpc_real *c = ap->step.current;
    auvmpc_real speed, across;
    if (!ap->settings.crab_from_current) {
        return psi_d;
    }
    speed = ap->scheduler.has_plan
                ? ap->scheduler.plan.surge_speed
                : AUVMPC_SQRT(x[AUVMPC_U] * x[AUVMPC_U] + x[AUVMPC_V] * x[AUVMPC_V]);
    if (speed < ap->settings.guidance.min_speed) {
        speed = ap->settings.guidance.min_speed;
    }
    /* the current's component to starboard of the course, which the crab turns into */
    across = -c[0] * AUVMPC_SIN(chi_d) + c[1] * AUVMPC_COS(chi_d);
    return auvmpc_wrap_pi(chi_d -
                          AUVMPC_ASIN(auvmpc_clamp(across / speed, AUVMPC_R(-1.0), AUVMPC_R(1.0))));
}

/* The turn onto the active leg, rad (positive: to starboard); 0 on the first leg. */
static auvmpc_real turn_onto_leg(const auvmpc_guidance_manager *m, const auvmpc_guidance_leg *leg)
{
    const auvmpc_guidance_waypoint *a, *b;
    if (m->active < 2) {
        return AUVMPC_R(0.0);
    }
    a = &m->waypoints[m->active - 2];
    b = &m->waypoints[m->active - 1];
    return auvmpc_wrap_pi(leg->course - AUVMPC_ATAN2(b->y - a->y, b->x - a->x));
}

/* The approach angle allowed back across the leg: the limit, or the angle that still brings
 * the vehicle onto the leg by its acceptance circle when the leg left is too short for the
 * limit (a survey's cross leg: 5 m beyond it, 25 m of leg); no limit past that point. */
static auvmpc_real return_angle(const auvmpc_autopilot *ap, const auvmpc_guidance_leg *leg,
                                auvmpc_real limit)
{
    const auvmpc_real left = leg->length - ap->manager.acceptance_radius - leg->along;
    auvmpc_real needed;
    if (!(left > AUVMPC_R(0.0))) {
        return AUVMPC_PI;
    }
    needed = AUVMPC_ATAN2(AUVMPC_FABS(leg->cross), left);
    return needed > limit ? needed : limit;
}

/* The approach limit (approach_angle_max) on this step's course and heading. The far side of
 * a leg is the one away from its turn (a starboard turn leaves a vehicle that turns too wide
 * to port of the new leg, e < 0). From the switch on, there the LOS angle chi_d - chi_p is
 * held within the limit (or the angle that returns it by the circle, return_angle); the
 * limit ends, on either side, once the vehicle runs along the leg
 * within it: its course over ground psi + beta and the LOS angle both within the limit of
 * the leg's course (the return is done, or there was none). The course and the heading turn
 * by the same angle, as for the S-curve. */
void auvmpc_autopilot_limit_approach(auvmpc_autopilot *ap, const auvmpc_guidance_leg *leg,
                                     int switched)
{
    auvmpc_autopilot_step_context *c = &ap->step;
    const auvmpc_real limit = ap->settings.approach_angle_max;
    auvmpc_real turn, angle, along, bound, limited;
    if (!(limit > AUVMPC_R(0.0)) || ap->settings.guidance.law != AUVMPC_GUIDANCE_LOS ||
        ap->manager.complete) {
        return;
    }
    if (switched) {
        ap->adapted.approach_limited = 1;
    }
    turn = turn_onto_leg(&ap->manager, leg);
    if (!ap->adapted.approach_limited || !(AUVMPC_FABS(turn) > AUVMPC_R(0.0))) {
        return;
    }
    angle = auvmpc_wrap_pi(c->chi_d - leg->course);
    along = auvmpc_wrap_pi(ap->estimate[AUVMPC_PSI] + (c->chi_d - c->psi_d) - leg->course);
    if (AUVMPC_FABS(angle) <= limit && AUVMPC_FABS(along) <= limit) {
        ap->adapted.approach_limited = 0;
        return;
    }
    if ((turn > AUVMPC_R(0.0)) == (leg->cross > AUVMPC_R(0.0))) {
        return; /* the near side */
    }
    bound = return_angle(ap, leg, limit);
    if (AUVMPC_FABS(angle) <= bound) {
        return;
    }
    limited = angle > AUVMPC_R(0.0) ? bound : -bound;
    c->chi_d = auvmpc_wrap_pi(c->chi_d + (limited - angle));
    c->psi_d = auvmpc_wrap_pi(c->psi_d + (limited - angle));
}

/* Half-width of the S-curve, m: half the acceptance radius, so that a vehicle arriving on
 * either side of the path still enters the circle. */
static auvmpc_real extension_half_width(const auvmpc_autopilot *ap)
{
    return AUVMPC_R(0.5) * ap->settings.acceptance_radius;
}

/* The S-curve angle for the latest plan (extension_angle_max): cos(theta) = distance /
 * covered when even the floor speed covers more than the distance left, else 0; none within
 * four half-widths of the circle, so that the vehicle is back on the path when it gets there. */
void auvmpc_autopilot_plan_extension(auvmpc_autopilot *ap)
{
    const auvmpc_schedule_plan *plan = &ap->scheduler.plan;
    const auvmpc_real limit = ap->settings.extension_angle_max;
    auvmpc_real ratio;
    if (!(limit > AUVMPC_R(0.0)) || !ap->scheduler.has_plan ||
        plan->reason != AUVMPC_SCHEDULE_TOO_EARLY || !(plan->covered > AUVMPC_R(0.0)) ||
        plan->distance < AUVMPC_R(4.0) * extension_half_width(ap)) {
        ap->adapted.extension_angle = AUVMPC_R(0.0);
        return;
    }
    ratio = auvmpc_clamp(plan->distance / plan->covered, AUVMPC_COS(limit), AUVMPC_R(1.0));
    /* at the clamp, 1 - cos^2 rounds with an error relative to the small angle's square: the
     * angle could come out a few ulps above the limit it is bounded by */
    ap->adapted.extension_angle =
        auvmpc_clamp(AUVMPC_ATAN2(AUVMPC_SQRT(AUVMPC_R(1.0) - ratio * ratio), ratio),
                     AUVMPC_R(0.0), limit);
}

/* The S-curve on this step's course and heading: the side flips once the cross-track error
 * reaches the half-width on it (positive e: starboard of the path, where a course chi_d + theta
 * leads); the course and the heading turn by the angle together. */
void auvmpc_autopilot_apply_extension(auvmpc_autopilot *ap)
{
    auvmpc_autopilot_step_context *c = &ap->step;
    auvmpc_autopilot_adapted *a = &ap->adapted;
    const auvmpc_real half_width = extension_half_width(ap);
    const auvmpc_real theta = a->extension_angle;
    if (!(theta > AUVMPC_R(0.0))) {
        return;
    }
    if (a->extension_side > 0 && c->cross_track >= half_width) {
        a->extension_side = -1;
    } else if (a->extension_side < 0 && c->cross_track <= -half_width) {
        a->extension_side = 1;
    }
    {
        const auvmpc_real turn = a->extension_side > 0 ? theta : -theta;
        c->chi_d = auvmpc_wrap_pi(c->chi_d + turn);
        c->psi_d = auvmpc_wrap_pi(c->psi_d + turn);
    }
}

/* The scheduler's feedback on the surge model: this step's command and the speed it was
 * issued at (through the water when the NMPC sees it so, over ground otherwise). */
void auvmpc_autopilot_observe_surge(auvmpc_autopilot *ap, auvmpc_real t)
{
    const auvmpc_real *z = ap->step.solver_state;
    const auvmpc_real u = auvmpc_clamp(z[AUVMPC_U], -AUVMPC_SCHEDULE_SPEED_MAX,
                                       AUVMPC_SCHEDULE_SPEED_MAX);
    /* The core: scheduler, model and settings the autopilot's own, validated at init; the
     * state finite (checked by the step), the command inside the bounds (the solver's). */
    auvmpc_schedule_observe_core(&ap->scheduler, &ap->solver.model, &ap->adapted.schedule, t, u,
                                 z[AUVMPC_R], ap->solver_output.inputs[AUVMPC_FT]);
}
