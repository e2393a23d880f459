#include "auvmpc/guidance.h"

#include <math.h>
#include <stddef.h>

#include "guidance_internal.h"
#include "../core/core_internal.h"

/* Marks an initialised waypoint manager; a zeroed or garbage struct is refused. */
#define MANAGER_MAGIC 0x57504d47u

auvmpc_status auvmpc_guidance_wrap_angle(auvmpc_real angle, auvmpc_real *wrapped)
{
    if (wrapped == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(angle)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    *wrapped = auvmpc_wrap_pi(angle);
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_guidance_settings_default(auvmpc_guidance_settings *settings)
{
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    settings->law = AUVMPC_GUIDANCE_LOS;
    settings->lookahead = AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT;
    settings->min_speed = AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT;
    settings->lookahead_far_ratio = AUVMPC_GUIDANCE_LOOKAHEAD_FAR_RATIO_DEFAULT;
    return AUVMPC_STATUS_OK;
}

/* The settings in declaration order. */
static const auvmpc_field_check settings_checks[] = {
    {(unsigned short)offsetof(auvmpc_guidance_settings, law), AUVMPC_FIELD_GUIDANCE_LAW,
     AUVMPC_CHECK_KNOWN, 0, AUVMPC_GUIDANCE_LAW_COUNT},
    {(unsigned short)offsetof(auvmpc_guidance_settings, lookahead),
     AUVMPC_FIELD_GUIDANCE_LOOKAHEAD, AUVMPC_RULE_POSITIVE, 0, 0},
    {(unsigned short)offsetof(auvmpc_guidance_settings, min_speed),
     AUVMPC_FIELD_GUIDANCE_MIN_SPEED, AUVMPC_RULE_POSITIVE, 0, 0}};

auvmpc_status auvmpc_guidance_settings_validate(const auvmpc_guidance_settings *settings,
                                                auvmpc_status_detail *detail)
{
    auvmpc_status status;
    if (settings == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_fields(detail, settings, settings_checks,
                                 AUVMPC_CHECKS(settings_checks));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, AUVMPC_FIELD_GUIDANCE_LOOKAHEAD_FAR_RATIO, -1,
                               settings->lookahead_far_ratio, AUVMPC_RULE_LEFT_OPEN_RANGE,
                               AUVMPC_R(0.0), AUVMPC_R(1.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_accept(detail);
}

/* ---- leg geometry ------------------------------------------------------------------------ */

static AUVMPC_NOINLINE int waypoint_finite(const auvmpc_guidance_waypoint *w)
{
    return AUVMPC_ISFINITE(w->x) && AUVMPC_ISFINITE(w->y) && AUVMPC_ISFINITE(w->t);
}

/* Unchecked: the leg has a non-zero length and every value is finite. */
void auvmpc_guidance_leg_core(const auvmpc_guidance_waypoint *from,
                              const auvmpc_guidance_waypoint *to, auvmpc_real x,
                         auvmpc_real y, auvmpc_guidance_leg *leg)
{
    const auvmpc_real lx = to->x - from->x, ly = to->y - from->y;
    const auvmpc_real length = AUVMPC_SQRT(lx * lx + ly * ly);
    /* The unit vector from the components instead of cos/sin of the course: exact to
     * rounding and two transcendental calls cheaper. */
    const auvmpc_real cx = lx / length, cy = ly / length;
    const auvmpc_real dx = x - from->x, dy = y - from->y;
    const auvmpc_real tx = to->x - x, ty = to->y - y;
    leg->along = dx * cx + dy * cy;
    leg->cross = -dx * cy + dy * cx;
    leg->length = length;
    leg->course = auvmpc_wrap_pi(AUVMPC_ATAN2(ly, lx));
    leg->distance = AUVMPC_SQRT(tx * tx + ty * ty);
}

/* Leg lengths must be far from zero and squares must not overflow: positions up to 1e15 m
 * (double) or 1e14 m (float's AUVMPC_BIG = 1e30 bounds the squares) are accepted. */
#define POSITION_LIMIT (AUVMPC_USE_FLOAT ? AUVMPC_R(1.0e14) : AUVMPC_R(1.0e15))

static AUVMPC_NOINLINE int positions_in_range(auvmpc_real a, auvmpc_real b)
{
    return AUVMPC_FABS(a) <= POSITION_LIMIT && AUVMPC_FABS(b) <= POSITION_LIMIT;
}

static AUVMPC_NOINLINE auvmpc_status leg_arguments(const auvmpc_guidance_waypoint *from,
                                                   const auvmpc_guidance_waypoint *to,
                                   auvmpc_real x, auvmpc_real y)
{
    if (from == NULL || to == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!waypoint_finite(from) || !waypoint_finite(to) || !AUVMPC_ISFINITE(x) ||
        !AUVMPC_ISFINITE(y)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!positions_in_range(from->x, from->y) || !positions_in_range(to->x, to->y) ||
        !positions_in_range(x, y)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* A leg of zero length has no course; nor has one whose squared length underflows to
     * zero (a subnormal offset), for which the unit vector would divide by zero. */
    {
        const auvmpc_real lx = to->x - from->x, ly = to->y - from->y;
        if (!(lx * lx + ly * ly > AUVMPC_R(0.0))) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_guidance_leg_geometry(const auvmpc_guidance_waypoint *from,
                                           const auvmpc_guidance_waypoint *to,
                                           auvmpc_real x, auvmpc_real y, auvmpc_guidance_leg *leg)
{
    auvmpc_status status = leg_arguments(from, to, x, y);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (leg == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    auvmpc_guidance_leg_core(from, to, x, y, leg);
    return AUVMPC_STATUS_OK;
}

/* ---- guidance laws ----------------------------------------------------------------------- */

/* Crab angle beta = asin(v / max(U, U_min)); the ratio is clamped because rounding can push
 * |v| / U past one, and the clamp is a comparison, not a NaN test. */
static auvmpc_real sideslip(auvmpc_real u, auvmpc_real v, auvmpc_real min_speed)
{
    auvmpc_real speed = AUVMPC_SQRT(u * u + v * v);
    if (speed < min_speed) {
        speed = min_speed;
    }
    return AUVMPC_ASIN(auvmpc_clamp(v / speed, AUVMPC_R(-1.0), AUVMPC_R(1.0)));
}


/* Unchecked: arguments validated, the leg already computed. */
static void reference_on_leg(const auvmpc_guidance_settings *settings, int law,
                             const auvmpc_guidance_waypoint *to, const auvmpc_real x[],
                             const auvmpc_guidance_leg *leg, auvmpc_guidance_ref *ref)
{
    auvmpc_real chi;
    if (law == AUVMPC_GUIDANCE_PURE_PURSUIT) {
        chi = auvmpc_guidance_pursuit_course(leg, to, x[AUVMPC_X], x[AUVMPC_Y]);
    } else {
        chi = auvmpc_guidance_los_course(leg, settings->lookahead,
                                         settings->lookahead_far_ratio);
    }
    ref->leg = *leg;
    ref->chi_d = auvmpc_wrap_pi(chi);
    ref->beta = sideslip(x[AUVMPC_U], x[AUVMPC_V], settings->min_speed);
    ref->psi_d = auvmpc_wrap_pi(ref->chi_d - ref->beta);
}

/* Speeds beyond this are no vehicle's; it also keeps u^2 + v^2 finite in float. */
static int speeds_in_range(const auvmpc_real x[])
{
    return AUVMPC_FABS(x[AUVMPC_U]) <= AUVMPC_R(1.0e6) &&
           AUVMPC_FABS(x[AUVMPC_V]) <= AUVMPC_R(1.0e6);
}

/* Preconditions: guidance_internal.h. Out of line: one copy for the two cores and the
 * autopilot's measurement check. */
AUVMPC_NOINLINE int auvmpc_guidance_state_in_domain(const auvmpc_real x[AUVMPC_NX])
{
    return speeds_in_range(x) && positions_in_range(x[AUVMPC_X], x[AUVMPC_Y]);
}

/* Validates everything auvmpc_guidance_compute and the update need besides the leg. */
static auvmpc_status state_arguments(const auvmpc_guidance_settings *settings,
                                     const auvmpc_real x[], const void *out)
{
    auvmpc_status status = auvmpc_guidance_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (x == NULL || out == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!auvmpc_all_finite(x, AUVMPC_NX)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    return speeds_in_range(x) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_OUT_OF_DOMAIN;
}

auvmpc_status auvmpc_guidance_compute(const auvmpc_guidance_settings *settings,
                                      const auvmpc_guidance_waypoint *from,
                                      const auvmpc_guidance_waypoint *to,
                                      const auvmpc_real x[AUVMPC_NX], auvmpc_guidance_ref *ref)
{
    auvmpc_status status = state_arguments(settings, x, ref);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = leg_arguments(from, to, x[AUVMPC_X], x[AUVMPC_Y]);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_guidance_compute_core(settings, from, to, x, ref);
}

/* Preconditions: guidance_internal.h. The two domain checks repeat the public function's
 * (state_arguments, leg_arguments) for a caller that checked finiteness only. */
auvmpc_status auvmpc_guidance_compute_core(const auvmpc_guidance_settings *settings,
                                           const auvmpc_guidance_waypoint *from,
                                           const auvmpc_guidance_waypoint *to,
                                           const auvmpc_real x[AUVMPC_NX],
                                           auvmpc_guidance_ref *ref)
{
    auvmpc_guidance_leg leg;
    auvmpc_guidance_ref result;
    if (!auvmpc_guidance_state_in_domain(x)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    auvmpc_guidance_leg_core(from, to, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    reference_on_leg(settings, settings->law, to, x, &leg, &result);
    *ref = result;
    return AUVMPC_STATUS_OK;
}

/* ---- waypoint manager -------------------------------------------------------------------- */

static int manager_is_ready(const auvmpc_guidance_manager *m)
{
    return m != NULL && m->magic == MANAGER_MAGIC && m->count >= 2 &&
           m->count <= AUVMPC_WAYPOINTS_MAX && m->active >= 1 && m->active < m->count;
}

/* One waypoint on its own: finite values, then a position in range, as a table of
 * auvmpc_check_real calls (the bounds are ignored by the rules without a range). */
typedef struct waypoint_check {
    unsigned char offset, field, rule;
} waypoint_check;

static const waypoint_check waypoint_checks[] = {
    {(unsigned char)offsetof(auvmpc_guidance_waypoint, x), AUVMPC_FIELD_GUIDANCE_WAYPOINT_POSITION,
     AUVMPC_RULE_FINITE},
    {(unsigned char)offsetof(auvmpc_guidance_waypoint, y), AUVMPC_FIELD_GUIDANCE_WAYPOINT_POSITION,
     AUVMPC_RULE_FINITE},
    {(unsigned char)offsetof(auvmpc_guidance_waypoint, t), AUVMPC_FIELD_GUIDANCE_WAYPOINT_TIME,
     AUVMPC_RULE_FINITE},
    {(unsigned char)offsetof(auvmpc_guidance_waypoint, x), AUVMPC_FIELD_GUIDANCE_WAYPOINT_POSITION,
     AUVMPC_RULE_CLOSED_RANGE},
    {(unsigned char)offsetof(auvmpc_guidance_waypoint, y), AUVMPC_FIELD_GUIDANCE_WAYPOINT_POSITION,
     AUVMPC_RULE_CLOSED_RANGE}};

static auvmpc_status check_waypoint(auvmpc_status_detail *detail, int i,
                                    const auvmpc_guidance_waypoint *w)
{
    auvmpc_status status = AUVMPC_STATUS_OK;
    int k;
    for (k = 0; k < AUVMPC_CHECKS(waypoint_checks) && status == AUVMPC_STATUS_OK; ++k) {
        const waypoint_check *c = &waypoint_checks[k];
        const auvmpc_real value =
            *(const auvmpc_real *)(const void *)((const char *)w + c->offset);
        status = auvmpc_check_real(detail, c->field, i, value, c->rule, -POSITION_LIMIT,
                                   POSITION_LIMIT);
    }
    return status;
}

/* Waypoint @p i (>= 1) against its predecessor. Spacing within the radius would switch at
 * once; a time that does not grow would make the schedule meaningless. */
static auvmpc_status check_leg(auvmpc_status_detail *detail, int i,
                               const auvmpc_guidance_waypoint *from,
                               const auvmpc_guidance_waypoint *to, auvmpc_real radius)
{
    const auvmpc_real dx = to->x - from->x;
    const auvmpc_real dy = to->y - from->y;
    if (!(to->t > from->t)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                             AUVMPC_FIELD_GUIDANCE_WAYPOINT_TIME, AUVMPC_RULE_INCREASING, i,
                             AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    if (!(dx * dx + dy * dy > radius * radius)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                             AUVMPC_FIELD_GUIDANCE_WAYPOINT_POSITION, AUVMPC_RULE_SEPARATED, i,
                             AUVMPC_R(0.0), radius);
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_guidance_mission_validate(const auvmpc_guidance_waypoint waypoints[],
                                               int count, auvmpc_real acceptance_radius,
                                               auvmpc_status_detail *detail)
{
    int i;
    auvmpc_status status;
    if (waypoints == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_count(detail, AUVMPC_STATUS_INVALID_ARGUMENT,
                                AUVMPC_FIELD_GUIDANCE_WAYPOINT_COUNT, count, 2,
                                AUVMPC_WAYPOINTS_MAX);
    for (i = 0; i < count && status == AUVMPC_STATUS_OK; ++i) {
        status = check_waypoint(detail, i, &waypoints[i]);
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_check_real(detail, AUVMPC_FIELD_GUIDANCE_ACCEPTANCE_RADIUS, -1,
                                   acceptance_radius, AUVMPC_RULE_POSITIVE, AUVMPC_R(0.0),
                                   AUVMPC_R(0.0));
    }
    for (i = 1; i < count && status == AUVMPC_STATUS_OK; ++i) {
        status = check_leg(detail, i, &waypoints[i - 1], &waypoints[i], acceptance_radius);
    }
    return status == AUVMPC_STATUS_OK ? auvmpc_accept(detail) : status;
}

auvmpc_status auvmpc_guidance_manager_init(auvmpc_guidance_manager *manager,
                                           const auvmpc_guidance_waypoint waypoints[], int count,
                                           auvmpc_real acceptance_radius)
{
    int i;
    auvmpc_status status;
    if (manager == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_guidance_mission_validate(waypoints, count, acceptance_radius, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    for (i = 0; i < AUVMPC_WAYPOINTS_MAX; ++i) {
        if (i < count) {
            manager->waypoints[i] = waypoints[i];
        } else {
            manager->waypoints[i] = waypoints[count - 1];
        }
        manager->arrival[i] = AUVMPC_R(0.0);
        manager->missed[i] = 0u;
    }
    manager->arrival[0] = waypoints[0].t;
    manager->count = count;
    manager->active = 1;
    manager->complete = 0;
    manager->misses = 0;
    manager->acceptance_radius = acceptance_radius;
    manager->magic = MANAGER_MAGIC;
    return AUVMPC_STATUS_OK;
}

static auvmpc_status manager_status(const auvmpc_guidance_manager *manager)
{
    if (manager == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return manager_is_ready(manager) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_NOT_INITIALIZED;
}

auvmpc_status auvmpc_guidance_manager_check(const auvmpc_guidance_manager *manager)
{
    return manager_status(manager);
}

auvmpc_status auvmpc_guidance_manager_active_leg(const auvmpc_guidance_manager *manager,
                                                 auvmpc_real x, auvmpc_real y,
                                                 auvmpc_guidance_leg *leg)
{
    auvmpc_status status = manager_status(manager);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_guidance_leg_geometry(&manager->waypoints[manager->active - 1],
                                        &manager->waypoints[manager->active], x, y, leg);
}

auvmpc_status auvmpc_guidance_manager_arrival(const auvmpc_guidance_manager *manager, int index,
                                              int *reached, auvmpc_real *time, int *missed)
{
    int is_reached;
    auvmpc_status status = manager_status(manager);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (reached == NULL || time == NULL || missed == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (index < 0 || index >= manager->count) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* Waypoints are reached in order, so the active index alone says which are done. */
    is_reached = index < manager->active || manager->complete;
    *reached = is_reached;
    *time = is_reached ? manager->arrival[index] : AUVMPC_R(0.0);
    *missed = is_reached ? (int)manager->missed[index] : 0;
    return AUVMPC_STATUS_OK;
}

/* Switching decision on the active leg: 0 none, 1 inside the circle, 2 passed by. */
static int switch_kind(const auvmpc_guidance_manager *m, const auvmpc_guidance_leg *leg)
{
    if (leg->distance <= m->acceptance_radius) {
        return 1;
    }
    if (leg->along > leg->length) {
        return 2;
    }
    return 0;
}

/* Records the arrival at the active waypoint and moves on; the caller has checked that the
 * mission is not complete. */
static void advance(auvmpc_guidance_manager *m, int kind, auvmpc_real t)
{
    const int k = m->active;
    m->arrival[k] = t;
    m->missed[k] = (unsigned char)(kind == 2 ? 1u : 0u);
    if (kind == 2) {
        ++m->misses;
    }
    if (k + 1 < m->count) {
        m->active = k + 1;
    } else {
        m->complete = 1;
    }
}

auvmpc_status auvmpc_guidance_manager_step(auvmpc_guidance_manager *manager,
                                     const auvmpc_guidance_settings *settings, auvmpc_real t,
                                     const auvmpc_real x[AUVMPC_NX], auvmpc_guidance_output *out)
{
    auvmpc_status status = manager_status(manager);
    if (status == AUVMPC_STATUS_OK) {
        status = state_arguments(settings, x, out);
    }
    if (status == AUVMPC_STATUS_OK && !AUVMPC_ISFINITE(t)) {
        status = AUVMPC_STATUS_NON_FINITE;
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_guidance_manager_step_core(manager, settings, t, x, out);
}

/* Preconditions: guidance_internal.h. The speed check repeats state_arguments' (it comes
 * before the time's in the public function); the position check is the public one's last. */
auvmpc_status auvmpc_guidance_manager_step_core(auvmpc_guidance_manager *manager,
                                                const auvmpc_guidance_settings *settings,
                                                auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                                auvmpc_guidance_output *out)
{
    auvmpc_guidance_leg leg;
    auvmpc_guidance_output result;
    auvmpc_guidance_manager *m = manager;
    int kind = 0;
    if (!auvmpc_guidance_state_in_domain(x)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* Everything is validated: from here on the call cannot fail, so it may change state. */
    auvmpc_guidance_leg_core(&m->waypoints[m->active - 1], &m->waypoints[m->active], x[AUVMPC_X],
                 x[AUVMPC_Y], &leg);
    if (!m->complete) {
        kind = switch_kind(m, &leg);
        if (kind != 0) {
            advance(m, kind, t);
            auvmpc_guidance_leg_core(&m->waypoints[m->active - 1], &m->waypoints[m->active],
                                     x[AUVMPC_X],
                         x[AUVMPC_Y], &leg);
        }
    }
    /* After the last waypoint, hold the last leg's line: pure pursuit of a waypoint the
     * vehicle is sitting on would swing the heading around. */
    reference_on_leg(settings, m->complete ? AUVMPC_GUIDANCE_LOS : settings->law,
                     &m->waypoints[m->active], x, &leg, &result.ref);
    result.active = m->active;
    result.switched = kind != 0;
    result.missed = kind == 2;
    result.complete = m->complete;
    *out = result;
    return m->complete ? AUVMPC_STATUS_MISSION_COMPLETE : AUVMPC_STATUS_OK;
}
