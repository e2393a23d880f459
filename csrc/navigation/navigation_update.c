/* The navigation filter's real-time cores (navigation_internal.h): start, prediction with the
 * controller's model, sequential gated scalar corrections, and the estimate. Every loop is
 * bounded by AUVMPC_NAV_NS or by the sub-step count; no matrix is inverted. */
#include "auvmpc/navigation.h"

#include <stddef.h>

#include "../model/model_internal.h"
#include "navigation_internal.h"

#define NS AUVMPC_NAV_NS
#define AT(i, j) ((i) * NS + (j))

/* Largest number of prediction sub-steps (AUVMPC_NAVIGATION_DT_MAX / AUVMPC_NAVIGATION_SUBSTEP,
 * rounded up, with a margin for rounding). */
#define SUBSTEPS_MAX 60

/* Diagonal floor of the covariance per state (units squared): keeps it positive definite in
 * float after many updates, far below what any sensor resolves. */
static const auvmpc_real variance_floor[NS] = {
    AUVMPC_R(1.0e-6), AUVMPC_R(1.0e-6), AUVMPC_R(1.0e-10), AUVMPC_R(1.0e-10),
    AUVMPC_R(1.0e-10), AUVMPC_R(1.0e-12), AUVMPC_R(1.0e-10), AUVMPC_R(1.0e-10)};

/* Ceiling of the diagonal: a filter left predicting for hours stays finite in float. */
#define VARIANCE_MAX AUVMPC_R(1.0e12)

static auvmpc_real square(auvmpc_real a)
{
    return a * a;
}

/* The start covariance: the measurement sigmas squared, the current's from @p current_sigma. */
static void reset_covariance(auvmpc_navigation *f, auvmpc_real current_sigma)
{
    const auvmpc_navigation_settings *c = &f->settings;
    int i;
    for (i = 0; i < NS * NS; ++i) {
        f->P[i] = AUVMPC_R(0.0);
    }
    f->P[AT(0, 0)] = square(c->sigma_position);
    f->P[AT(1, 1)] = square(c->sigma_position);
    f->P[AT(2, 2)] = square(c->sigma_heading);
    f->P[AT(3, 3)] = square(c->sigma_velocity);
    f->P[AT(4, 4)] = square(c->sigma_velocity);
    f->P[AT(5, 5)] = square(c->sigma_yaw_rate);
    f->P[AT(6, 6)] = square(current_sigma);
    f->P[AT(7, 7)] = square(current_sigma);
}

/* Symmetric, diagonal within [floor, VARIANCE_MAX], finite; a covariance that is not finite
 * (a filter driven to its state limits by outliers gets there) restarts from the start
 * covariance, within the same limits. */
static void condition(auvmpc_navigation *f)
{
    int i, j, finite = 1;
    for (i = 0; i < NS; ++i) {
        for (j = i + 1; j < NS; ++j) {
            const auvmpc_real m = AUVMPC_R(0.5) * (f->P[AT(i, j)] + f->P[AT(j, i)]);
            f->P[AT(i, j)] = m;
            f->P[AT(j, i)] = m;
            finite &= AUVMPC_ISFINITE(m); /* both halves: one check */
        }
        f->P[AT(i, i)] = auvmpc_clamp(f->P[AT(i, i)], variance_floor[i], VARIANCE_MAX);
        finite &= AUVMPC_ISFINITE(f->P[AT(i, i)]);
    }
    if (!finite) {
        reset_covariance(f, f->settings.current_initial);
        /* the start covariance is diagonal: its diagonal within the same limits */
        for (i = 0; i < NS; ++i) {
            f->P[AT(i, i)] = auvmpc_clamp(f->P[AT(i, i)], variance_floor[i], VARIANCE_MAX);
        }
    }
}

void auvmpc_navigation_start_core(auvmpc_navigation *filter, const auvmpc_real x0[AUVMPC_NX],
                                  const auvmpc_real water_velocity[2])
{
    auvmpc_navigation *f = filter;
    const auvmpc_real c = AUVMPC_COS(x0[AUVMPC_PSI]), s = AUVMPC_SIN(x0[AUVMPC_PSI]);
    auvmpc_real du = AUVMPC_R(0.0), dv = AUVMPC_R(0.0), current_sigma;
    int i;
    if (water_velocity != NULL) {
        du = x0[AUVMPC_U] - water_velocity[0];
        dv = x0[AUVMPC_V] - water_velocity[1];
        /* ground minus water: two velocity errors */
        current_sigma = AUVMPC_R(1.5) * f->settings.sigma_velocity;
    } else {
        current_sigma = f->settings.current_initial;
    }
    f->s[AUVMPC_NAV_X] = x0[AUVMPC_X];
    f->s[AUVMPC_NAV_Y] = x0[AUVMPC_Y];
    f->s[AUVMPC_NAV_PSI] = x0[AUVMPC_PSI];
    f->s[AUVMPC_NAV_UR] = x0[AUVMPC_U] - du;
    f->s[AUVMPC_NAV_VR] = x0[AUVMPC_V] - dv;
    f->s[AUVMPC_NAV_R] = x0[AUVMPC_R];
    f->s[AUVMPC_NAV_CN] = c * du - s * dv;
    f->s[AUVMPC_NAV_CE] = s * du + c * dv;
    reset_covariance(f, current_sigma);
    /* floored like after every other call: a sigma the settings accept (any value > 0) may
     * square to below the floor, down to 0 (a subnormal sigma), which no update could undo */
    condition(f);
    for (i = 0; i < AUVMPC_NAV_CHANNELS; ++i) {
        f->rejected_run[i] = 0;
    }
    f->started = 1;
}

/* ---- prediction -------------------------------------------------------------------------- */

/* The nonzero entries of the continuous Jacobian A at one point: the kinematic rows (position
 * on heading, water velocity and current; heading on yaw rate) and the kinetics block. */
typedef struct nav_jacobian {
    auvmpc_real xp, xu, xv; /* d x_dot / d (psi, u_r, v_r); d/d c_N = 1 */
    auvmpc_real yp, yu, yv; /* d y_dot / d (psi, u_r, v_r); d/d c_E = 1 */
    auvmpc_real k[9];       /* d nu_dot / d nu */
} nav_jacobian;

/* M <- (I + dt A) M on the rows (stride_i = NS, stride_j = 1) or M <- M (I + dt A)' on the
 * columns (stride_i = 1, stride_j = NS), in place: the rows that others read are updated after
 * them, the kinetic block through a copy. */
static void apply_transition(auvmpc_real *M, const nav_jacobian *a, auvmpc_real dt, int si,
                             int sj)
{
    auvmpc_real kin[3 * NS];
    int i, j, l;
#define E(r, col) M[(r) * si + (col) * sj]
    for (j = 0; j < NS; ++j) {
        E(0, j) += dt * (a->xp * E(2, j) + a->xu * E(3, j) + a->xv * E(4, j) + E(6, j));
        E(1, j) += dt * (a->yp * E(2, j) + a->yu * E(3, j) + a->yv * E(4, j) + E(7, j));
        E(2, j) += dt * E(5, j);
    }
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < NS; ++j) {
            auvmpc_real sum = AUVMPC_R(0.0);
            for (l = 0; l < 3; ++l) {
                sum += a->k[i * 3 + l] * E(3 + l, j);
            }
            kin[i * NS + j] = E(3 + i, j) + dt * sum;
        }
    }
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < NS; ++j) {
            E(3 + i, j) = kin[i * NS + j];
        }
    }
#undef E
}

/* The kinetics at state @p s: nu_dot and the kinetic block @p k of the Jacobian; 0 when
 * either is not finite. Shared by a sub-step and its dry run (substeps_finite), so that both
 * see the same numbers. */
static int kinetics_at(const auvmpc_model *model, const auvmpc_real *s,
                       const auvmpc_real inputs[AUVMPC_NU], auvmpc_real nu_dot[3],
                       auvmpc_real k[9])
{
    auvmpc_model_kinetics_point pt;
    auvmpc_real nu[3];
    nu[0] = s[AUVMPC_NAV_UR];
    nu[1] = s[AUVMPC_NAV_VR];
    nu[2] = s[AUVMPC_NAV_R];
    auvmpc_model_kinetics(model, nu, inputs, &pt, nu_dot);
    auvmpc_model_kinetics_jacobian(model, &pt, k);
    return auvmpc_all_finite(nu_dot, 3) && auvmpc_all_finite(k, 9);
}

/* The Euler step of the state over h, from the kinetics nu_dot at it and the cosine and sine
 * of its heading. */
static void euler_state(auvmpc_real *s, auvmpc_real h, auvmpc_real cp, auvmpc_real sp,
                        const auvmpc_real nu_dot[3])
{
    const auvmpc_real ur = s[AUVMPC_NAV_UR], vr = s[AUVMPC_NAV_VR], r = s[AUVMPC_NAV_R];
    s[AUVMPC_NAV_X] += h * (ur * cp - vr * sp + s[AUVMPC_NAV_CN]);
    s[AUVMPC_NAV_Y] += h * (ur * sp + vr * cp + s[AUVMPC_NAV_CE]);
    s[AUVMPC_NAV_PSI] += h * r;
    s[AUVMPC_NAV_UR] += h * nu_dot[0];
    s[AUVMPC_NAV_VR] += h * nu_dot[1];
    s[AUVMPC_NAV_R] += h * nu_dot[2];
}

/* One Euler sub-step of the state and its covariance over h. */
static auvmpc_status predict_step(auvmpc_navigation *f, const auvmpc_model *model,
                                  const auvmpc_real inputs[AUVMPC_NU], auvmpc_real h)
{
    const auvmpc_navigation_settings *c = &f->settings;
    auvmpc_real *s = f->s;
    nav_jacobian a;
    auvmpc_real nu_dot[3];
    const auvmpc_real cp = AUVMPC_COS(s[AUVMPC_NAV_PSI]), sp = AUVMPC_SIN(s[AUVMPC_NAV_PSI]);
    const auvmpc_real ur = s[AUVMPC_NAV_UR], vr = s[AUVMPC_NAV_VR];
    if (!kinetics_at(model, s, inputs, nu_dot, a.k)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    a.xp = -ur * sp - vr * cp;
    a.xu = cp;
    a.xv = -sp;
    a.yp = ur * cp - vr * sp;
    a.yu = sp;
    a.yv = cp;
    apply_transition(f->P, &a, h, NS, 1);
    apply_transition(f->P, &a, h, 1, NS);
    f->P[AT(0, 0)] += square(c->position_walk) * h;
    f->P[AT(1, 1)] += square(c->position_walk) * h;
    f->P[AT(2, 2)] += square(c->heading_walk) * h;
    f->P[AT(3, 3)] += square(c->accel_surge) * h;
    f->P[AT(4, 4)] += square(c->accel_sway) * h;
    f->P[AT(5, 5)] += square(c->accel_yaw) * h;
    f->P[AT(6, 6)] += square(c->current_walk) * h;
    f->P[AT(7, 7)] += square(c->current_walk) * h;
    euler_state(s, h, cp, sp, nu_dot);
    return AUVMPC_STATUS_OK;
}

/* Keeps the state inside the filter's limits (what the public functions accept), so that a
 * prediction from the model can never carry it where the kinetics overflow: after each
 * prediction sub-step and once after a set of corrections (which evaluate no kinetics, and
 * whose accepted steps are finite: scalar_update checks them). */
static void bound_state(auvmpc_real *s)
{
    const auvmpc_real pmax = AUVMPC_NAVIGATION_POSITION_MAX;
    const auvmpc_real vmax = AUVMPC_NAVIGATION_SPEED_MAX;
    s[AUVMPC_NAV_X] = auvmpc_clamp(s[AUVMPC_NAV_X], -pmax, pmax);
    s[AUVMPC_NAV_Y] = auvmpc_clamp(s[AUVMPC_NAV_Y], -pmax, pmax);
    s[AUVMPC_NAV_PSI] = auvmpc_clamp(s[AUVMPC_NAV_PSI], -pmax, pmax);
    s[AUVMPC_NAV_UR] = auvmpc_clamp(s[AUVMPC_NAV_UR], -vmax, vmax);
    s[AUVMPC_NAV_VR] = auvmpc_clamp(s[AUVMPC_NAV_VR], -vmax, vmax);
    s[AUVMPC_NAV_R] = auvmpc_clamp(s[AUVMPC_NAV_R], -AUVMPC_NAVIGATION_YAW_RATE_MAX,
                                   AUVMPC_NAVIGATION_YAW_RATE_MAX);
    s[AUVMPC_NAV_CN] = auvmpc_clamp(s[AUVMPC_NAV_CN], -vmax, vmax);
    s[AUVMPC_NAV_CE] = auvmpc_clamp(s[AUVMPC_NAV_CE], -vmax, vmax);
}

/* Whether every one of @p n sub-steps keeps the kinetics finite: the state's sub-steps alone,
 * on a copy (no covariance). The first sub-step checks before it changes anything, but a later
 * one can still fail (a command far outside the bounds, once the state has moved), and a refused
 * prediction must leave the filter as it was. Only for n > 1: the control period's single
 * sub-step costs nothing more. */
static int substeps_finite(const auvmpc_navigation *f, const auvmpc_model *model,
                           const auvmpc_real inputs[AUVMPC_NU], auvmpc_real h, int n)
{
    auvmpc_real s[NS], nu_dot[3], k[9];
    int i;
    for (i = 0; i < NS; ++i) {
        s[i] = f->s[i];
    }
    for (i = 0; i < n; ++i) {
        const auvmpc_real cp = AUVMPC_COS(s[AUVMPC_NAV_PSI]), sp = AUVMPC_SIN(s[AUVMPC_NAV_PSI]);
        if (!kinetics_at(model, s, inputs, nu_dot, k)) {
            return 0;
        }
        euler_state(s, h, cp, sp, nu_dot);
        bound_state(s);
    }
    return 1;
}

auvmpc_status auvmpc_navigation_predict_core(auvmpc_navigation *filter,
                                             const auvmpc_model *model,
                                             const auvmpc_real inputs[AUVMPC_NU],
                                             auvmpc_real dt)
{
    /* sub-steps of at most AUVMPC_NAVIGATION_SUBSTEP (one at the 0.1 s control period; the
     * relative slack keeps a period that rounds just above it at one) */
    int n = (int)(dt / (AUVMPC_NAVIGATION_SUBSTEP * (AUVMPC_R(1.0) + AUVMPC_R(1.0e-4)))) + 1;
    auvmpc_real h;
    int k;
    n = n < 1 ? 1 : (n > SUBSTEPS_MAX ? SUBSTEPS_MAX : n);
    h = dt / (auvmpc_real)n;
    if (n > 1 && !substeps_finite(filter, model, inputs, h, n)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (k = 0; k < n; ++k) {
        const auvmpc_status status = predict_step(filter, model, inputs, h);
        if (status != AUVMPC_STATUS_OK) {
            /* unreachable: the first sub-step checks before it changes anything, and
             * substeps_finite ran the later ones */
            condition(filter);
            return status;
        }
        bound_state(filter->s);
    }
    condition(filter);
    return AUVMPC_STATUS_OK;
}

/* ---- corrections ------------------------------------------------------------------------- */

/* Restarts state @p i from a reopened channel's measurement: its variance widened by the
 * innovation squared and its correlations dropped, so that the jump moves this state alone
 * (through the correlations a 30 m position error would be read as a current of 1.5 m/s, which
 * the gate would then hold for minutes). */
static void widen_state(auvmpc_navigation *f, int i, auvmpc_real innovation)
{
    int j;
    for (j = 0; j < NS; ++j) {
        if (j != i) {
            f->P[AT(i, j)] = AUVMPC_R(0.0);
            f->P[AT(j, i)] = AUVMPC_R(0.0);
        }
    }
    f->P[AT(i, i)] += square(innovation);
}

/* A measurement row: its nonzero entries (at most four: a velocity over ground), in
 * increasing index order, so that sums over them add the same terms in the same order as over
 * the dense row (the zero terms add exact zeros): results are those of the dense row. */
#define ROW_MAX 4
typedef struct nav_row {
    int count;
    int index[ROW_MAX];
    auvmpc_real value[ROW_MAX];
} nav_row;

/* ph = P h' and S = variance + h P h' for the sparse row @p h. */
static auvmpc_real project(const auvmpc_navigation *f, const nav_row *h, auvmpc_real variance,
                           auvmpc_real ph[NS])
{
    auvmpc_real S = variance;
    int i, k;
    for (i = 0; i < NS; ++i) {
        auvmpc_real sum = AUVMPC_R(0.0);
        for (k = 0; k < h->count; ++k) {
            sum += f->P[AT(i, h->index[k])] * h->value[k];
        }
        ph[i] = sum;
    }
    for (k = 0; k < h->count; ++k) {
        S += h->value[k] * ph[h->index[k]];
    }
    return S;
}

/* P <- P - ph ph' / S on the upper triangle, mirrored: P is symmetric on entry (condition()
 * leaves it so, and every change to it here is symmetric), and ph_i ph_j = ph_j ph_i, so the
 * mirrored entries are the ones the full update computes. */
static void downdate(auvmpc_navigation *f, const auvmpc_real ph[NS], auvmpc_real S)
{
    int i, j;
    for (i = 0; i < NS; ++i) {
        for (j = i; j < NS; ++j) {
            const auvmpc_real p = f->P[AT(i, j)] - ph[i] * ph[j] / S;
            f->P[AT(i, j)] = p;
            f->P[AT(j, i)] = p;
        }
    }
}

/* One gated scalar update with the measurement row @p h, innovation @p innovation and noise
 * variance @p variance. A reopened channel widens state @p widen, or, for @p widen = NS (a
 * velocity over ground, which the water track pins to u_r), the current. Returns 1 if the
 * measurement was taken. */
static int scalar_update(auvmpc_navigation *f, const nav_row *h, auvmpc_real innovation,
                         auvmpc_real variance, int channel, int widen)
{
    auvmpc_real ph[NS], next[NS];
    auvmpc_real S = project(f, h, variance, ph);
    const auvmpc_real gate2 = square(f->settings.gate);
    int i;
    if (square(innovation) > gate2 * S) {
        if (f->rejected_run[channel] + 1 < f->settings.gate_reset) {
            ++f->rejected_run[channel];
            f->rejected = auvmpc_saturating_increment(f->rejected);
            return 0;
        }
        /* reopened: the state was wrong (a wrong start, a real jump), not the measurement */
        if (widen < NS) {
            widen_state(f, widen, innovation);
        } else {
            widen_state(f, AUVMPC_NAV_CN, innovation);
            widen_state(f, AUVMPC_NAV_CE, innovation);
        }
        S = project(f, h, variance, ph);
    }
    f->rejected_run[channel] = 0;
    for (i = 0; i < NS; ++i) {
        next[i] = f->s[i] + ph[i] / S * innovation;
    }
    if (!auvmpc_all_finite(next, NS)) {
        return 0;
    }
    for (i = 0; i < NS; ++i) {
        f->s[i] = next[i];
    }
    downdate(f, ph, S);
    f->accepted = auvmpc_saturating_increment(f->accepted);
    return 1;
}

/* A measurement of state @p index itself. */
static void direct(auvmpc_navigation *f, int index, auvmpc_real innovation, auvmpc_real sigma,
                   int channel)
{
    nav_row h;
    h.count = 1;
    h.index[0] = index;
    h.value[0] = AUVMPC_R(1.0);
    (void)scalar_update(f, &h, innovation, square(sigma), channel, index);
}

/* A heading: innovation wrapped, then the estimate put on the measurement's branch (a
 * multiple of 2 pi: nothing else changes), so that it reads like the heading it replaces. */
static void heading(auvmpc_navigation *f, auvmpc_real psi, auvmpc_real sigma)
{
    direct(f, AUVMPC_NAV_PSI, auvmpc_wrap_pi(psi - f->s[AUVMPC_NAV_PSI]), sigma,
           AUVMPC_NAV_CHANNEL_HEADING);
    f->s[AUVMPC_NAV_PSI] = psi + auvmpc_wrap_pi(f->s[AUVMPC_NAV_PSI] - psi);
}

/* The velocity over ground [u, v] = nu_r + R(psi)' c, linearised at the current estimate. */
static void ground_velocity(auvmpc_navigation *f, const auvmpc_real v[2], auvmpc_real sigma)
{
    int axis;
    for (axis = 0; axis < 2; ++axis) {
        const auvmpc_real *s = f->s;
        const auvmpc_real c = AUVMPC_COS(s[AUVMPC_NAV_PSI]), sn = AUVMPC_SIN(s[AUVMPC_NAV_PSI]);
        const auvmpc_real cn = s[AUVMPC_NAV_CN], ce = s[AUVMPC_NAV_CE];
        nav_row h;
        auvmpc_real predicted;
        h.count = 4;
        h.index[0] = AUVMPC_NAV_PSI;
        h.index[1] = axis == 0 ? AUVMPC_NAV_UR : AUVMPC_NAV_VR;
        h.index[2] = AUVMPC_NAV_CN;
        h.index[3] = AUVMPC_NAV_CE;
        h.value[1] = AUVMPC_R(1.0);
        if (axis == 0) {
            predicted = s[AUVMPC_NAV_UR] + cn * c + ce * sn;
            h.value[0] = -cn * sn + ce * c;
            h.value[2] = c;
            h.value[3] = sn;
        } else {
            predicted = s[AUVMPC_NAV_VR] - cn * sn + ce * c;
            h.value[0] = -cn * c - ce * sn;
            h.value[2] = -sn;
            h.value[3] = c;
        }
        (void)scalar_update(f, &h, v[axis] - predicted, square(sigma),
                            AUVMPC_NAV_CHANNEL_SURGE + axis, NS);
    }
}

static void water_velocity(auvmpc_navigation *f, const auvmpc_real w[2], auvmpc_real sigma)
{
    direct(f, AUVMPC_NAV_UR, w[0] - f->s[AUVMPC_NAV_UR], sigma,
           AUVMPC_NAV_CHANNEL_WATER_SURGE);
    direct(f, AUVMPC_NAV_VR, w[1] - f->s[AUVMPC_NAV_VR], sigma, AUVMPC_NAV_CHANNEL_WATER_SWAY);
}

static void position(auvmpc_navigation *f, const auvmpc_real p[2], auvmpc_real sigma)
{
    direct(f, AUVMPC_NAV_X, p[0] - f->s[AUVMPC_NAV_X], sigma, AUVMPC_NAV_CHANNEL_NORTH);
    direct(f, AUVMPC_NAV_Y, p[1] - f->s[AUVMPC_NAV_Y], sigma, AUVMPC_NAV_CHANNEL_EAST);
}

void auvmpc_navigation_correct_state_core(auvmpc_navigation *filter,
                                          const auvmpc_real x[AUVMPC_NX],
                                          const auvmpc_real water[2])
{
    auvmpc_navigation *f = filter;
    const auvmpc_navigation_settings *c = &f->settings;
    /* velocities first: they carry the most information per sample and linearise the
     * ground-velocity rows for the position and heading updates that follow */
    if (water != NULL) {
        water_velocity(f, water, c->sigma_velocity);
    }
    ground_velocity(f, &x[AUVMPC_U], c->sigma_velocity);
    direct(f, AUVMPC_NAV_R, x[AUVMPC_R] - f->s[AUVMPC_NAV_R], c->sigma_yaw_rate,
           AUVMPC_NAV_CHANNEL_YAW_RATE);
    heading(f, x[AUVMPC_PSI], c->sigma_heading);
    position(f, &x[AUVMPC_X], c->sigma_position);
    bound_state(f->s);
    condition(f);
}

void auvmpc_navigation_correct_sensors_core(auvmpc_navigation *filter,
                                            const auvmpc_navigation_sensors *m)
{
    auvmpc_navigation *f = filter;
    const auvmpc_navigation_settings *c = &f->settings;
    if (m->water_valid) {
        water_velocity(f, m->water_velocity, c->sigma_velocity);
    }
    if (m->bottom_valid) {
        ground_velocity(f, m->bottom_velocity, c->sigma_velocity);
    }
    direct(f, AUVMPC_NAV_R, m->yaw_rate - f->s[AUVMPC_NAV_R], c->sigma_yaw_rate,
           AUVMPC_NAV_CHANNEL_YAW_RATE);
    heading(f, m->heading, c->sigma_heading);
    if (m->position_valid) {
        position(f, m->position, c->sigma_position);
    }
    bound_state(f->s);
    condition(f);
}

void auvmpc_navigation_estimate_core(const auvmpc_navigation *filter,
                                     auvmpc_real state[AUVMPC_NX], auvmpc_real current[2])
{
    const auvmpc_real *s = filter->s;
    const auvmpc_real c = AUVMPC_COS(s[AUVMPC_NAV_PSI]), sn = AUVMPC_SIN(s[AUVMPC_NAV_PSI]);
    const auvmpc_real cn = s[AUVMPC_NAV_CN], ce = s[AUVMPC_NAV_CE];
    state[AUVMPC_X] = s[AUVMPC_NAV_X];
    state[AUVMPC_Y] = s[AUVMPC_NAV_Y];
    state[AUVMPC_PSI] = s[AUVMPC_NAV_PSI];
    state[AUVMPC_U] = s[AUVMPC_NAV_UR] + cn * c + ce * sn;
    state[AUVMPC_V] = s[AUVMPC_NAV_VR] - cn * sn + ce * c;
    state[AUVMPC_R] = s[AUVMPC_NAV_R];
    if (current != NULL) {
        current[0] = cn;
        current[1] = ce;
    }
}
