/* The steady turn at full rudder: its radius at a given straight-ahead speed, and the slowest
 * speed at which the vehicle still turns on a given radius (the scheduler's floor on u_d).
 *
 * Why a slowest speed exists: the rudder force grows with U_f^2 (Eq. 5) while the linear sway
 * and yaw damping grow only with v and r, so the steady yaw rate at full rudder falls like U^2
 * at low speed and the turning radius U / r grows like 1 / U (C-AUV#4: 8 m at 1.8 m/s, 16 m at
 * 1.0 m/s, 34 m at 0.5 m/s). Start-up only: a few hundred kinetics evaluations. */
#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>

#include "model_internal.h"

/* Newton iterations of one steady turn: from straight ahead it converges in 3-9 (C-AUV#4,
 * 0.3-3 m/s), quadratically once close. */
#define TURN_NEWTON_ITERATIONS 40
/* Bisection steps of the slowest speed: a bracket of 2^k m/s halved below 1e-6 of it. */
#define TURN_BISECTIONS 40
/* Doublings of 0.125 m/s that look for a speed turning tighter than the radius asked for. */
#define TURN_DOUBLINGS 12

/* d nu_dot / d nu at @p point, row-major, from the vector-Jacobian product with unit vectors. */
static void kinetics_jacobian(const auvmpc_model *m, const auvmpc_model_kinetics_point *point,
                              auvmpc_real jac[9])
{
    int i, k;
    for (i = 0; i < 3; ++i) {
        auvmpc_real unit[3] = {AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.0)};
        auvmpc_real row[3], unused[AUVMPC_NU];
        unit[i] = AUVMPC_R(1.0);
        auvmpc_model_kinetics_vjp(m, point, unit, row, unused);
        for (k = 0; k < 3; ++k) {
            jac[3 * i + k] = row[k];
        }
    }
}

/* Solves jac d = rhs by Cramer's rule (3 x 3); 0 if jac is singular to working precision. */
static int solve3(const auvmpc_real a[9], const auvmpc_real b[3], auvmpc_real d[3])
{
    const auvmpc_real c0 = a[4] * a[8] - a[5] * a[7];
    const auvmpc_real c1 = a[5] * a[6] - a[3] * a[8];
    const auvmpc_real c2 = a[3] * a[7] - a[4] * a[6];
    const auvmpc_real det = a[0] * c0 + a[1] * c1 + a[2] * c2;
    auvmpc_real scale = AUVMPC_R(0.0);
    int i;
    for (i = 0; i < 9; ++i) {
        scale = AUVMPC_FABS(a[i]) > scale ? AUVMPC_FABS(a[i]) : scale;
    }
    if (!(AUVMPC_FABS(det) > AUVMPC_EPS * scale * scale * scale)) {
        return 0;
    }
    d[0] = (b[0] * c0 + b[1] * (a[2] * a[7] - a[1] * a[8]) + b[2] * (a[1] * a[5] - a[2] * a[4])) /
           det;
    d[1] = (b[0] * c1 + b[1] * (a[0] * a[8] - a[2] * a[6]) + b[2] * (a[2] * a[3] - a[0] * a[5])) /
           det;
    d[2] = (b[0] * c2 + b[1] * (a[1] * a[6] - a[0] * a[7]) + b[2] * (a[0] * a[4] - a[1] * a[3])) /
           det;
    return 1;
}

/* The steady turn nu (nu_dot = 0) under @p inputs, by Newton's method from straight ahead at
 * @p u0; 1 once a step is below the tolerance, 0 if it does not converge. */
static int steady_turn(const auvmpc_model *m, const auvmpc_real inputs[AUVMPC_NU],
                       auvmpc_real u0, auvmpc_real nu[3])
{
    int it;
    nu[0] = u0;
    nu[1] = AUVMPC_R(0.0);
    nu[2] = AUVMPC_R(0.0);
    for (it = 0; it < TURN_NEWTON_ITERATIONS; ++it) {
        auvmpc_model_kinetics_point point;
        auvmpc_real f[3], jac[9], step[3];
        auvmpc_model_kinetics(m, nu, inputs, &point, f);
        kinetics_jacobian(m, &point, jac);
        f[0] = -f[0];
        f[1] = -f[1];
        f[2] = -f[2];
        if (!solve3(jac, f, step) || !auvmpc_all_finite(step, 3)) {
            return 0;
        }
        nu[0] += step[0];
        nu[1] += step[1];
        nu[2] += step[2];
        if (AUVMPC_FABS(step[0]) + AUVMPC_FABS(step[1]) <= AUVMPC_TOL * AUVMPC_FABS(nu[0]) &&
            AUVMPC_FABS(step[2]) <= AUVMPC_TOL * (AUVMPC_FABS(nu[2]) + AUVMPC_EPS)) {
            return 1;
        }
    }
    return 0;
}

/* Radius U / |r| of the steady full-rudder turn entered at the straight-ahead speed @p speed
 * (> 0), the wider of the two turning directions, and in @p ratio (may be NULL) the speed of
 * that turn over @p speed; 0 if a turn does not settle. */
static auvmpc_real turn_circle(const auvmpc_model *m, auvmpc_real speed, auvmpc_real *ratio)
{
    const auvmpc_model_params *p = &m->p;
    auvmpc_real widest = AUVMPC_R(0.0), widest_speed = AUVMPC_R(0.0);
    int side;
    for (side = 0; side < 2; ++side) {
        auvmpc_real inputs[AUVMPC_NU], nu[3], turn_speed, radius;
        inputs[AUVMPC_FT] = auvmpc_model_surge_resistance(m, speed);
        inputs[AUVMPC_D2] = side == 0 ? p->delta2_min : p->delta2_max;
        inputs[AUVMPC_D4] = side == 0 ? p->delta4_max : p->delta4_min;
        if (!steady_turn(m, inputs, speed, nu)) {
            return AUVMPC_R(0.0);
        }
        turn_speed = AUVMPC_SQRT(nu[0] * nu[0] + nu[1] * nu[1]);
        if (!(AUVMPC_FABS(nu[2]) * AUVMPC_BIG > turn_speed)) {
            return AUVMPC_R(0.0); /* no yaw rate: the rudders do not turn it */
        }
        radius = turn_speed / AUVMPC_FABS(nu[2]);
        if (radius > widest) {
            widest = radius;
            widest_speed = turn_speed;
        }
    }
    if (ratio != NULL) {
        *ratio = widest_speed / speed;
    }
    return widest;
}

auvmpc_status auvmpc_model_turning_radius(const auvmpc_model *model, auvmpc_real surge_speed,
                                          auvmpc_real *radius)
{
    auvmpc_real ratio;
    return auvmpc_model_turning_circle(model, surge_speed, radius, &ratio);
}

auvmpc_status auvmpc_model_turning_circle(const auvmpc_model *model, auvmpc_real surge_speed,
                                          auvmpc_real *radius, auvmpc_real *speed_ratio)
{
    auvmpc_real r, ratio = AUVMPC_R(0.0);
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (radius == NULL || speed_ratio == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(surge_speed)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(surge_speed > AUVMPC_R(0.0)) || surge_speed > AUVMPC_MODEL_TURN_SPEED_MAX) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    r = turn_circle(model, surge_speed, &ratio);
    if (!(r > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_NO_SOLUTION;
    }
    *radius = r;
    *speed_ratio = ratio;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_min_steering_speed(const auvmpc_model *model, auvmpc_real radius,
                                              auvmpc_real *speed)
{
    auvmpc_real lo = AUVMPC_R(0.0), hi = AUVMPC_R(0.125), top_speed = AUVMPC_R(0.0);
    int i;
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (speed == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(radius)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(radius > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* Only speeds the propeller can hold: up to the steady speed at full thrust. */
    status = auvmpc_model_steady_surge_speed(model, model->p.F_T_max, &top_speed);
    if (status != AUVMPC_STATUS_OK || !(top_speed > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_NO_SOLUTION;
    }
    for (i = 0; i < TURN_DOUBLINGS; ++i) {
        const auvmpc_real r = turn_circle(model, hi < top_speed ? hi : top_speed, NULL);
        if ((r > AUVMPC_R(0.0) && r <= radius) || !(hi < top_speed)) {
            break;
        }
        lo = hi;
        hi *= AUVMPC_R(2.0);
    }
    hi = hi < top_speed ? hi : top_speed;
    {
        const auvmpc_real r = turn_circle(model, hi, NULL);
        if (!(r > AUVMPC_R(0.0) && r <= radius)) {
            return AUVMPC_STATUS_NO_SOLUTION; /* even the fastest turn is wider */
        }
    }
    /* The radius falls with speed: keep hi turning within it, lo not (or not settling). */
    for (i = 0; i < TURN_BISECTIONS && hi - lo > AUVMPC_TOL * hi; ++i) {
        const auvmpc_real mid = AUVMPC_R(0.5) * (lo + hi);
        const auvmpc_real r = turn_circle(model, mid, NULL);
        if (r > AUVMPC_R(0.0) && r <= radius) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    *speed = hi;
    return AUVMPC_STATUS_OK;
}
