#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "model_internal.h"
#include "validate_internal.h"

/* Marks an initialised model; a zeroed or garbage struct is refused by the checked calls. */
#define MODEL_MAGIC 0x4d4f444cu

/* Below this U_f^2 the sideslip angle of the rudders is taken as zero: U_f^2 atan(v/U_f) and
 * its derivatives vanish continuously there, and atan(v/U_f) itself is undefined at rest. */
#define REST_SPEED_SQ (AUVMPC_EPS * AUVMPC_R(16.0))

/* Iterations of the steady-speed search: enough to halve a bracket of 1e6 m/s below the
 * double epsilon; float converges earlier and stops on its tolerance. */
#define SURGE_BISECTION_ITERATIONS 96
/* Doublings of 1 m/s that search the top of its bracket (up to 1.8e19 m/s). */
#define SURGE_DOUBLINGS 64

/* OK for no current or a finite current with speed >= 0. */
static auvmpc_status current_status(const auvmpc_model_current *current)
{
    if (current == NULL) {
        return AUVMPC_STATUS_OK;
    }
    if (!AUVMPC_ISFINITE(current->speed) || !AUVMPC_ISFINITE(current->direction)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    return current->speed >= AUVMPC_R(0.0) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_OUT_OF_DOMAIN;
}

static void inertia_matrix(const auvmpc_model_params *p, auvmpc_real M[9])
{
    M[0] = p->m - p->X_udot;
    M[1] = AUVMPC_R(0.0);
    M[2] = AUVMPC_R(0.0);
    M[3] = AUVMPC_R(0.0);
    M[4] = p->m - p->Y_vdot;
    M[5] = p->m * p->xg - p->Y_rdot;
    M[6] = AUVMPC_R(0.0);
    M[7] = p->m * p->xg - p->N_vdot;
    M[8] = p->Iz - p->N_rdot;
}

/* Positive definiteness of a possibly non-symmetric M means x^T M x > 0 for all x != 0, i.e.
 * the symmetric part is positive definite: test its leading principal minors. */
static int is_positive_definite(const auvmpc_real M[9])
{
    auvmpc_real s[9];
    int i, j;
    auvmpc_real minor2, minor3;
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            s[(i) * 3 + (j)] = AUVMPC_R(0.5) * (M[(i) * 3 + (j)] + M[(j) * 3 + (i)]);
        }
    }
    minor2 = s[0] * s[4] - s[1] * s[3];
    minor3 = s[0] * (s[4] * s[8] - s[5] * s[7]) -
             s[1] * (s[3] * s[8] - s[5] * s[6]) +
             s[2] * (s[3] * s[7] - s[4] * s[6]);
    return s[0] > AUVMPC_R(0.0) && minor2 > AUVMPC_R(0.0) && minor3 > AUVMPC_R(0.0);
}

/* Inverse of the inertia matrix of inertia_matrix() by the adjugate, with its structure: the
 * entries a[1], a[2], a[3], a[6] are +0 (surge apart from sway-yaw), and the caller has checked
 * positive definiteness, so a[0], a[4], a[8] > 0. Every product with one of those zeros is
 * left out where IEEE arithmetic makes it vanish exactly (x - (+0) = x, and +0 * a[8] = +0),
 * and kept where it sets the sign of a zero entry (+0 * a[5] and +0 * a[7] carry the sign of
 * a[5] and a[7]; +0 - p gives +0, not -0, for p = +0), so that every entry is bit-identical to
 * the general 3x3 adjugate formula. The determinant is a[0] (a[4] a[8] - a[5] a[7]); the
 * general formula adds signed zeros to it, which changes nothing unless it is zero, and then
 * both inverses are non-finite (refused by derived_representable). */
static void invert3(const auvmpc_real a[9], auvmpc_real inv[9])
{
    const auvmpc_real zero = AUVMPC_R(0.0);
    const auvmpc_real d = a[4] * a[8] - a[5] * a[7];
    const auvmpc_real k = AUVMPC_R(1.0) / (a[0] * d);
    const auvmpc_real zero5 = k * (zero * a[5]); /* k (a1 a5 - a2 a4), k (a5 a6 - a3 a8) */
    const auvmpc_real zero7 = k * (zero * a[7]); /* k (a2 a7 - a1 a8), k (a3 a7 - a4 a6) */
    inv[0] = k * d;
    inv[1] = zero7;
    inv[2] = zero5;
    inv[3] = zero5;
    inv[4] = k * (a[0] * a[8]);
    inv[5] = k * (zero - a[0] * a[5]);
    inv[6] = zero7;
    inv[7] = k * (zero - a[0] * a[7]);
    inv[8] = k * (a[0] * a[4]);
}

/* An input's bounds: both finite, both inside (-limit, limit) when @p limit > 0, min < max. */
static auvmpc_status check_bounds(auvmpc_status_detail *detail, int min_field, auvmpc_real lo,
                                  int max_field, auvmpc_real hi, auvmpc_real limit)
{
    const int rule = limit > AUVMPC_R(0.0) ? AUVMPC_RULE_OPEN_RANGE : AUVMPC_RULE_FINITE;
    auvmpc_status status = auvmpc_check_real(detail, min_field, -1, lo, rule, -limit, limit);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_check_real(detail, max_field, -1, hi, rule, -limit, limit);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (!(lo < hi)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN, min_field,
                             AUVMPC_RULE_BELOW_MAXIMUM, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    return AUVMPC_STATUS_OK;
}

/* The coefficients before the input bounds, in declaration order, and the rule each obeys
 * (AUVMPC_RULE_FINITE: any finite value). */
static const auvmpc_field_check coefficient_checks[] = {
    {offsetof(auvmpc_model_params, rho), AUVMPC_FIELD_MODEL_RHO, AUVMPC_RULE_POSITIVE, 0, 0},
    {offsetof(auvmpc_model_params, m), AUVMPC_FIELD_MODEL_M, AUVMPC_RULE_POSITIVE, 0, 0},
    {offsetof(auvmpc_model_params, Iz), AUVMPC_FIELD_MODEL_IZ, AUVMPC_RULE_POSITIVE, 0, 0},
    {offsetof(auvmpc_model_params, xg), AUVMPC_FIELD_MODEL_XG, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, X_udot), AUVMPC_FIELD_MODEL_X_UDOT, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, Y_vdot), AUVMPC_FIELD_MODEL_Y_VDOT, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, Y_rdot), AUVMPC_FIELD_MODEL_Y_RDOT, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_vdot), AUVMPC_FIELD_MODEL_N_VDOT, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_rdot), AUVMPC_FIELD_MODEL_N_RDOT, AUVMPC_RULE_FINITE, 0, 0},
    /* surge damping dissipates */
    {offsetof(auvmpc_model_params, X_u), AUVMPC_FIELD_MODEL_X_U, AUVMPC_RULE_NON_POSITIVE, 0, 0},
    {offsetof(auvmpc_model_params, Y_v), AUVMPC_FIELD_MODEL_Y_V, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, Y_r), AUVMPC_FIELD_MODEL_Y_R, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_v), AUVMPC_FIELD_MODEL_N_V, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_r), AUVMPC_FIELD_MODEL_N_R, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, D_quad), AUVMPC_FIELD_MODEL_D_QUAD, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {offsetof(auvmpc_model_params, C_L), AUVMPC_FIELD_MODEL_C_L, AUVMPC_RULE_NON_NEGATIVE, 0, 0},
    {offsetof(auvmpc_model_params, l_delta), AUVMPC_FIELD_MODEL_L_DELTA, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, K_T), AUVMPC_FIELD_MODEL_K_T, AUVMPC_RULE_POSITIVE, 0, 0},
    {offsetof(auvmpc_model_params, D_p), AUVMPC_FIELD_MODEL_D_P, AUVMPC_RULE_POSITIVE, 0, 0}};

/* Finite parameters can still make the quantities auvmpc_model_init derives overflow (or the
 * thrust gain underflow to zero): refuse them, so an initialised model is finite. */
static int derived_representable(const auvmpc_model_params *p, const auvmpc_real M[9])
{
    auvmpc_real Minv[9];
    const auvmpc_real d2 = p->D_p * p->D_p;
    const auvmpc_real prop_gain = p->rho * p->K_T * d2 * d2;
    const auvmpc_real derived[] = {AUVMPC_R(0.5) * p->rho * p->C_L, prop_gain,
                                   p->m * p->xg - p->Y_rdot, p->Y_vdot - p->X_udot,
                                   p->m - p->Y_vdot, p->m - p->X_udot};
    invert3(M, Minv);
    return auvmpc_all_finite(M, 9) && auvmpc_all_finite(Minv, 9) &&
           auvmpc_all_finite(derived, (int)(sizeof derived / sizeof derived[0])) &&
           prop_gain > AUVMPC_R(0.0);
}

auvmpc_status auvmpc_model_params_validate(const auvmpc_model_params *p,
                                           auvmpc_status_detail *detail)
{
    const auvmpc_real rudder_limit = AUVMPC_PI * AUVMPC_R(0.5);
    auvmpc_real M[9];
    auvmpc_status status;
    if (p == NULL) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NONE,
                             AUVMPC_RULE_NONE, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    status = auvmpc_check_fields(detail, p, coefficient_checks,
                                 AUVMPC_CHECKS(coefficient_checks));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = check_bounds(detail, AUVMPC_FIELD_MODEL_F_T_MIN, p->F_T_min,
                          AUVMPC_FIELD_MODEL_F_T_MAX, p->F_T_max, AUVMPC_R(0.0));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = check_bounds(detail, AUVMPC_FIELD_MODEL_DELTA2_MIN, p->delta2_min,
                          AUVMPC_FIELD_MODEL_DELTA2_MAX, p->delta2_max, rudder_limit);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = check_bounds(detail, AUVMPC_FIELD_MODEL_DELTA4_MIN, p->delta4_min,
                          AUVMPC_FIELD_MODEL_DELTA4_MAX, p->delta4_max, rudder_limit);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    inertia_matrix(p, M);
    if (!is_positive_definite(M)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_NOT_POSITIVE_DEFINITE,
                             AUVMPC_FIELD_MODEL_MASS_MATRIX, AUVMPC_RULE_POSITIVE_DEFINITE, -1,
                             AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    if (!derived_representable(p, M)) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                             AUVMPC_FIELD_MODEL_DERIVED_GAINS, AUVMPC_RULE_REPRESENTABLE, -1,
                             AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    return auvmpc_accept(detail);
}

auvmpc_status auvmpc_model_init(auvmpc_model *model, const auvmpc_model_params *params)
{
    auvmpc_model built;
    auvmpc_real d2;
    auvmpc_status status;
    if (model == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_params_validate(params, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    memset(&built, 0, sizeof built); /* defined padding: models made alike are byte-identical */
    built.p = *params;
    inertia_matrix(params, built.M);
    invert3(built.M, built.Minv);
    built.lift_gain = AUVMPC_R(0.5) * params->rho * params->C_L;
    d2 = params->D_p * params->D_p;
    built.prop_gain = params->rho * params->K_T * d2 * d2;
    built.c_vr = params->m - params->Y_vdot;
    built.c_rr = params->m * params->xg - params->Y_rdot;
    built.c_ur = params->m - params->X_udot;
    built.c_nur = params->Y_rdot - params->m * params->xg;
    built.c_munk = params->Y_vdot - params->X_udot;
    built.surge_inv = built.Minv[0];
    built.sway_yaw_inv[0] = built.Minv[4];
    built.sway_yaw_inv[1] = built.Minv[5];
    built.sway_yaw_inv[2] = built.Minv[7];
    built.sway_yaw_inv[3] = built.Minv[8];
    built.magic = MODEL_MAGIC;
    *model = built;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_check(const auvmpc_model *model)
{
    if (model == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return model->magic == MODEL_MAGIC ? AUVMPC_STATUS_OK : AUVMPC_STATUS_NOT_INITIALIZED;
}

/* ---- kinetics ----------------------------------------------------------------------------- */

/* tanh(10 u). Away from zero it is evaluated through one exp, which is several times cheaper
 * than libm's tanh and as accurate there (no cancellation for |10 u| >= 0.5); near zero, where
 * 1 - exp(-2y) would cancel, libm's tanh is used. */
static auvmpc_real tanh10(auvmpc_real u)
{
    const auvmpc_real y = AUVMPC_R(10.0) * u;
    const auvmpc_real a = AUVMPC_FABS(y);
    auvmpc_real t, th;
    if (a < AUVMPC_R(0.5)) {
        return AUVMPC_TANH(y);
    }
    t = a < AUVMPC_R(40.0) ? AUVMPC_EXP(AUVMPC_R(-2.0) * a) : AUVMPC_R(0.0);
    th = (AUVMPC_R(1.0) - t) / (AUVMPC_R(1.0) + t);
    return y < AUVMPC_R(0.0) ? -th : th;
}

static void fill_point(const auvmpc_real nu[3], const auvmpc_real inputs[3],
                       auvmpc_model_kinetics_point *pt)
{
    pt->nu[0] = nu[0];
    pt->nu[1] = nu[1];
    pt->nu[2] = nu[2];
    pt->tanh10u = tanh10(nu[0]);
    pt->uf2 = nu[0] * nu[0] + nu[1] * nu[1];
    if (pt->uf2 > REST_SPEED_SQ) {
        pt->uf = AUVMPC_SQRT(pt->uf2);
        pt->beta_f = AUVMPC_ATAN(nu[1] / pt->uf);
    } else {
        pt->uf = AUVMPC_R(0.0);
        pt->beta_f = AUVMPC_R(0.0);
    }
    pt->rudder_diff = inputs[AUVMPC_D2] - inputs[AUVMPC_D4];
}

/* ---- the force terms of the kinetics (Eqs. 2-6) ----------------------------------------
 * M nu_dot = g = tau - C(nu) nu - D nu - D_q (Eq. 2), with the coefficients collected in
 * auvmpc_model_init (see model.h for the matrices). Each term below is one equation's part of
 * g; force_vector adds them in the order the kernels always have, so results stay
 * bit-identical. */

/* Thrust (Eq. 6): F_T along the body x axis, its only component. */
static auvmpc_real thrust_force(const auvmpc_real inputs[AUVMPC_NU])
{
    return inputs[AUVMPC_FT];
}

/* Rudder lift (Eq. 5): sway force Y = q ((d4 - d2) - 2 beta_f), q = 0.5 rho C_L U_f^2; its yaw
 * moment is -l_delta Y. */
static auvmpc_real rudder_sway_force(const auvmpc_model *model,
                                     const auvmpc_model_kinetics_point *pt)
{
    return model->lift_gain * pt->uf2 * (-pt->rudder_diff - AUVMPC_R(2.0) * pt->beta_f);
}

/* Coriolis and centripetal terms (Eq. 3, rigid body and added mass), -C(nu) nu:
 *   [(m - Y_vdot) r v + (m x_g - Y_rdot) r^2, -(m - X_udot) u r,
 *    (Y_rdot - m x_g) u r + (Y_vdot - X_udot) u v]. */
static void coriolis_force(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                           auvmpc_real c[3])
{
    const auvmpc_real u = pt->nu[0], v = pt->nu[1], r = pt->nu[2];
    c[0] = (model->c_vr * v + model->c_rr * r) * r;
    c[1] = -model->c_ur * u * r;
    c[2] = (model->c_nur * r + model->c_munk * v) * u;
}

/* Surge damping (Eq. 4), linear and quadratic: -(-X_u u) - D_quad tanh(10 u) u^2. The sway
 * and yaw rows of -D nu (Y_v v + Y_r r, N_v v + N_r r) are added term by term in
 * force_vector: summed apart first they would round differently. */
static auvmpc_real surge_damping_force(const auvmpc_model *model,
                                       const auvmpc_model_kinetics_point *pt)
{
    const auvmpc_real u = pt->nu[0];
    return (model->p.X_u - model->p.D_quad * pt->tanh10u * u) * u;
}

/* g = thrust + Coriolis + damping + rudder:
 *   g0 = F_T + (m - Y_vdot) r v + (m x_g - Y_rdot) r^2 + X_u u - D_quad tanh(10u) u^2
 *   g1 = Y_rudder - (m - X_udot) u r + Y_v v + Y_r r
 *   g2 = -l_delta Y_rudder + (Y_rdot - m x_g) u r + (Y_vdot - X_udot) u v + N_v v + N_r r */
static void force_vector(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                         const auvmpc_real inputs[AUVMPC_NU], auvmpc_real g[3])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real v = pt->nu[1], r = pt->nu[2];
    const auvmpc_real y_rudder = rudder_sway_force(model, pt);
    auvmpc_real c[3];
    coriolis_force(model, pt, c);
    g[0] = thrust_force(inputs) + c[0] + surge_damping_force(model, pt);
    g[1] = y_rudder + c[1] + p->Y_v * v + p->Y_r * r;
    g[2] = -p->l_delta * y_rudder + c[2] + p->N_v * v + p->N_r * r;
}

/* Partial derivatives of the rudder sway force Y with respect to u and v. */
static void rudder_force_gradient(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                                  auvmpc_real *y_u, auvmpc_real *y_v)
{
    const auvmpc_real u = pt->nu[0], v = pt->nu[1];
    auvmpc_real g_u = AUVMPC_R(0.0), g_v = AUVMPC_R(0.0);
    if (pt->uf2 > REST_SPEED_SQ) {
        /* G = U_f^2 atan(v/U_f): dG/du = 2u atan - u v U_f/(U_f^2 + v^2),
         *                       dG/dv = 2v atan + u^2 U_f/(U_f^2 + v^2). */
        const auvmpc_real k = pt->uf / (pt->uf2 + v * v);
        g_u = AUVMPC_R(2.0) * u * pt->beta_f - u * v * k;
        g_v = AUVMPC_R(2.0) * v * pt->beta_f + u * u * k;
    }
    *y_u = AUVMPC_R(-2.0) * model->lift_gain * (u * pt->rudder_diff + g_u);
    *y_v = AUVMPC_R(-2.0) * model->lift_gain * (v * pt->rudder_diff + g_v);
}

auvmpc_real auvmpc_model_surge_force_slope(const auvmpc_model *model, auvmpc_real u,
                                           auvmpc_real th)
{
    return model->p.X_u -
           model->p.D_quad * (AUVMPC_R(10.0) * (AUVMPC_R(1.0) - th * th) * u + AUVMPC_R(2.0) * th) * u;
}

/* Partial derivatives of g with respect to nu and to the inputs (row-major 3 x 3). */
static void force_jacobian(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                           auvmpc_real dg_dnu[9], auvmpc_real dg_din[9])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = pt->nu[0], v = pt->nu[1], r = pt->nu[2];
    const auvmpc_real lift = model->lift_gain * pt->uf2;
    auvmpc_real y_u, y_v;
    rudder_force_gradient(model, pt, &y_u, &y_v);
    dg_dnu[0] = auvmpc_model_surge_force_slope(model, pt->nu[0], pt->tanh10u);
    dg_dnu[1] = model->c_vr * r;
    dg_dnu[2] = model->c_vr * v + AUVMPC_R(2.0) * model->c_rr * r;
    dg_dnu[3] = y_u - model->c_ur * r;
    dg_dnu[4] = y_v + p->Y_v;
    dg_dnu[5] = -model->c_ur * u + p->Y_r;
    dg_dnu[6] = -p->l_delta * y_u + model->c_nur * r + model->c_munk * v;
    dg_dnu[7] = -p->l_delta * y_v + model->c_munk * u + p->N_v;
    dg_dnu[8] = model->c_nur * u + p->N_r;
    dg_din[0] = AUVMPC_R(1.0);
    dg_din[1] = AUVMPC_R(0.0);
    dg_din[2] = AUVMPC_R(0.0);
    dg_din[3] = AUVMPC_R(0.0);
    dg_din[4] = -lift;
    dg_din[5] = lift;
    dg_din[6] = AUVMPC_R(0.0);
    dg_din[7] = p->l_delta * lift;
    dg_din[8] = -p->l_delta * lift;
}

/* y = M^-1 x, using the block structure of M (surge decoupled from sway-yaw). */
static void apply_inverse_inertia(const auvmpc_model *model, const auvmpc_real x[3],
                                  auvmpc_real y[3])
{
    const auvmpc_real *b = model->sway_yaw_inv;
    y[0] = model->surge_inv * x[0];
    y[1] = b[0] * x[1] + b[1] * x[2];
    y[2] = b[2] * x[1] + b[3] * x[2];
}

/* y = M^-T x. */
static void apply_inverse_inertia_transposed(const auvmpc_model *model, const auvmpc_real x[3],
                                             auvmpc_real y[3])
{
    const auvmpc_real *b = model->sway_yaw_inv;
    y[0] = model->surge_inv * x[0];
    y[1] = b[0] * x[1] + b[2] * x[2];
    y[2] = b[1] * x[1] + b[3] * x[2];
}

void auvmpc_model_kinetics(const auvmpc_model *model, const auvmpc_real nu[3],
                           const auvmpc_real inputs[AUVMPC_NU], auvmpc_model_kinetics_point *point,
                           auvmpc_real nu_dot[3])
{
    auvmpc_real g[3];
    fill_point(nu, inputs, point);
    force_vector(model, point, inputs, g);
    apply_inverse_inertia(model, g, nu_dot);
}

/* (d g / d nu)^T w and (d g / d inputs)^T w written out, without forming the Jacobian: the
 * rudder terms enter through w1 - l_delta w2 only. */
void auvmpc_model_kinetics_vjp(const auvmpc_model *model, const auvmpc_model_kinetics_point *point,
                               const auvmpc_real lambda[3], auvmpc_real out_nu[3],
                               auvmpc_real out_inputs[AUVMPC_NU])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = point->nu[0], v = point->nu[1], r = point->nu[2];
    const auvmpc_real slope = auvmpc_model_surge_force_slope(model, u, point->tanh10u);
    auvmpc_real w[3], y_u, y_v, lever;
    apply_inverse_inertia_transposed(model, lambda, w);
    rudder_force_gradient(model, point, &y_u, &y_v);
    lever = w[1] - p->l_delta * w[2];
    out_nu[0] = slope * w[0] + y_u * lever - model->c_ur * r * w[1] +
                (model->c_nur * r + model->c_munk * v) * w[2];
    out_nu[1] = model->c_vr * r * w[0] + y_v * lever + p->Y_v * w[1] +
                (model->c_munk * u + p->N_v) * w[2];
    out_nu[2] = (model->c_vr * v + AUVMPC_R(2.0) * model->c_rr * r) * w[0] +
                (p->Y_r - model->c_ur * u) * w[1] + (model->c_nur * u + p->N_r) * w[2];
    out_inputs[0] = w[0];
    out_inputs[1] = -model->lift_gain * point->uf2 * lever;
    out_inputs[2] = -out_inputs[1];
}

/* ---- state derivatives --------------------------------------------------------------------- */

static int arguments_ok(const auvmpc_real x[], const auvmpc_real inputs[])
{
    return auvmpc_all_finite(x, AUVMPC_NX) && auvmpc_all_finite(inputs, AUVMPC_NU);
}

/* Derivative with the body current nu_c (zero for the controller's model). */
static void derivative_with_current(const auvmpc_model *model, const auvmpc_real x[],
                                    const auvmpc_real inputs[], const auvmpc_model_current *current,
                                    auvmpc_real out[AUVMPC_NX])
{
    auvmpc_model_kinetics_point pt;
    auvmpc_real nu_r[3], nu_dot_r[3];
    auvmpc_real uc = AUVMPC_R(0.0), vc = AUVMPC_R(0.0);
    const auvmpc_real c = AUVMPC_COS(x[AUVMPC_PSI]);
    const auvmpc_real s = AUVMPC_SIN(x[AUVMPC_PSI]);
    const auvmpc_real r = x[AUVMPC_R];
    if (current != NULL) {
        const auvmpc_real rel = current->direction - x[AUVMPC_PSI];
        uc = current->speed * AUVMPC_COS(rel);
        vc = current->speed * AUVMPC_SIN(rel);
    }
    nu_r[0] = x[AUVMPC_U] - uc;
    nu_r[1] = x[AUVMPC_V] - vc;
    nu_r[2] = r;
    auvmpc_model_kinetics(model, nu_r, inputs, &pt, nu_dot_r);
    out[AUVMPC_X] = c * x[AUVMPC_U] - s * x[AUVMPC_V];
    out[AUVMPC_Y] = s * x[AUVMPC_U] + c * x[AUVMPC_V];
    out[AUVMPC_PSI] = r;
    /* A constant NED current seen from the turning body: d/dt [u_c, v_c] = [r v_c, -r u_c]. */
    out[AUVMPC_U] = nu_dot_r[0] + r * vc;
    out[AUVMPC_V] = nu_dot_r[1] - r * uc;
    out[AUVMPC_R] = nu_dot_r[2];
}

/* Copies a computed vector to the caller only if it is finite, so overflow never escapes. */
static auvmpc_status publish(const auvmpc_real *value, int count, auvmpc_real *out)
{
    int i;
    if (!auvmpc_all_finite(value, count)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (i = 0; i < count; ++i) {
        out[i] = value[i];
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_plant_derivative(const auvmpc_model *model,
                                            const auvmpc_real x[AUVMPC_NX],
                                            const auvmpc_real inputs[AUVMPC_NU],
                                            const auvmpc_model_current *current,
                                            auvmpc_real xdot[AUVMPC_NX])
{
    auvmpc_real out[AUVMPC_NX];
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (x == NULL || inputs == NULL || xdot == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!arguments_ok(x, inputs)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (current_status(current) != AUVMPC_STATUS_OK) {
        return current_status(current);
    }
    derivative_with_current(model, x, inputs, current, out);
    return publish(out, AUVMPC_NX, xdot);
}

auvmpc_status auvmpc_model_controller_derivative(const auvmpc_model *model,
                                                 const auvmpc_real x[AUVMPC_NX],
                                                 const auvmpc_real inputs[AUVMPC_NU],
                                                 auvmpc_real xdot[AUVMPC_NX])
{
    return auvmpc_model_plant_derivative(model, x, inputs, NULL, xdot);
}

auvmpc_status auvmpc_model_plant_rk4_step(const auvmpc_model *model,
                                          const auvmpc_real x[AUVMPC_NX],
                                          const auvmpc_real inputs[AUVMPC_NU],
                                          const auvmpc_model_current *current, auvmpc_real dt,
                                          auvmpc_real x_next[AUVMPC_NX])
{
    auvmpc_real k[4][AUVMPC_NX], probe[AUVMPC_NX], out[AUVMPC_NX];
    static const auvmpc_real stage_step[3] = {AUVMPC_R(0.5), AUVMPC_R(0.5), AUVMPC_R(1.0)};
    int stage, i;
    auvmpc_status status;
    if (x_next == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_plant_derivative(model, x, inputs, current, k[0]);
    if (status == AUVMPC_STATUS_OK && !(AUVMPC_ISFINITE(dt) && dt > AUVMPC_R(0.0))) {
        return AUVMPC_ISFINITE(dt) ? AUVMPC_STATUS_OUT_OF_DOMAIN : AUVMPC_STATUS_NON_FINITE;
    }
    for (stage = 0; stage < 3 && status == AUVMPC_STATUS_OK; ++stage) {
        for (i = 0; i < AUVMPC_NX; ++i) {
            probe[i] = x[i] + stage_step[stage] * dt * k[stage][i];
        }
        status = auvmpc_model_plant_derivative(model, probe, inputs, current, k[stage + 1]);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    for (i = 0; i < AUVMPC_NX; ++i) {
        out[i] = x[i] + dt / AUVMPC_R(6.0) *
                            (k[0][i] + AUVMPC_R(2.0) * (k[1][i] + k[2][i]) + k[3][i]);
    }
    return publish(out, AUVMPC_NX, x_next);
}

auvmpc_status auvmpc_model_controller_jacobians(const auvmpc_model *model,
                                                const auvmpc_real x[AUVMPC_NX],
                                                const auvmpc_real inputs[AUVMPC_NU],
                                                auvmpc_real dfdx[AUVMPC_NX * AUVMPC_NX],
                                                auvmpc_real dfdu[AUVMPC_NX * AUVMPC_NU])
{
    auvmpc_model_kinetics_point pt;
    auvmpc_real dg_dnu[9], dg_din[9], nu[3];
    auvmpc_real jx[AUVMPC_NX * AUVMPC_NX] = {0}, ju[AUVMPC_NX * AUVMPC_NU] = {0};
    auvmpc_real c, s;
    int i, j, l;
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (x == NULL || inputs == NULL || dfdx == NULL || dfdu == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!arguments_ok(x, inputs)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    c = AUVMPC_COS(x[AUVMPC_PSI]);
    s = AUVMPC_SIN(x[AUVMPC_PSI]);
    jx[AUVMPC_X * AUVMPC_NX + AUVMPC_PSI] = -s * x[AUVMPC_U] - c * x[AUVMPC_V];
    jx[AUVMPC_X * AUVMPC_NX + AUVMPC_U] = c;
    jx[AUVMPC_X * AUVMPC_NX + AUVMPC_V] = -s;
    jx[AUVMPC_Y * AUVMPC_NX + AUVMPC_PSI] = c * x[AUVMPC_U] - s * x[AUVMPC_V];
    jx[AUVMPC_Y * AUVMPC_NX + AUVMPC_U] = s;
    jx[AUVMPC_Y * AUVMPC_NX + AUVMPC_V] = c;
    jx[AUVMPC_PSI * AUVMPC_NX + AUVMPC_R] = AUVMPC_R(1.0);
    nu[0] = x[AUVMPC_U];
    nu[1] = x[AUVMPC_V];
    nu[2] = x[AUVMPC_R];
    fill_point(nu, inputs, &pt);
    force_jacobian(model, &pt, dg_dnu, dg_din);
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            auvmpc_real a = AUVMPC_R(0.0), b = AUVMPC_R(0.0);
            for (l = 0; l < 3; ++l) {
                a += model->Minv[(i) * 3 + (l)] * dg_dnu[(l) * 3 + (j)];
                b += model->Minv[(i) * 3 + (l)] * dg_din[(l) * 3 + (j)];
            }
            jx[(AUVMPC_U + i) * AUVMPC_NX + AUVMPC_U + j] = a;
            ju[(AUVMPC_U + i) * AUVMPC_NU + j] = b;
        }
    }
    if (!auvmpc_all_finite(jx, AUVMPC_NX * AUVMPC_NX) || !auvmpc_all_finite(ju, AUVMPC_NX * AUVMPC_NU)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    (void)publish(jx, AUVMPC_NX * AUVMPC_NX, dfdx);
    return publish(ju, AUVMPC_NX * AUVMPC_NU, dfdu);
}

/* ---- propulsion ----------------------------------------------------------------------------- */

auvmpc_status auvmpc_model_propeller_speed(const auvmpc_model *model, auvmpc_real thrust,
                                           auvmpc_real *rev_per_s)
{
    auvmpc_real n;
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (rev_per_s == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(thrust)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    n = AUVMPC_SQRT(AUVMPC_FABS(thrust) / model->prop_gain);
    if (!AUVMPC_ISFINITE(n)) {
        return AUVMPC_STATUS_NON_FINITE; /* a huge thrust over a tiny gain */
    }
    *rev_per_s = thrust < AUVMPC_R(0.0) ? -n : n;
    return AUVMPC_STATUS_OK;
}

auvmpc_real auvmpc_model_surge_resistance(const auvmpc_model *model, auvmpc_real u)
{
    return (-model->p.X_u + model->p.D_quad * tanh10(u) * u) * u;
}

auvmpc_real auvmpc_model_surge_speed_bracket(const auvmpc_model *model, auvmpc_real force,
                                             int doublings)
{
    auvmpc_real top = AUVMPC_R(1.0);
    int i;
    for (i = 0; i < doublings && auvmpc_model_surge_resistance(model, top) < force; ++i) {
        top *= AUVMPC_R(2.0);
    }
    return auvmpc_model_surge_resistance(model, top) < force ? AUVMPC_R(0.0) : top;
}

auvmpc_real auvmpc_model_surge_speed_bisect(const auvmpc_model *model, auvmpc_real force,
                                            auvmpc_real top, int iterations,
                                            int stop_at_tolerance)
{
    auvmpc_real lo = AUVMPC_R(0.0), hi = top;
    int i;
    for (i = 0; i < iterations; ++i) {
        const auvmpc_real mid = AUVMPC_R(0.5) * (lo + hi);
        if (auvmpc_model_surge_resistance(model, mid) < force) {
            lo = mid;
        } else {
            hi = mid;
        }
        if (stop_at_tolerance && hi - lo <= AUVMPC_TOL * hi) {
            break;
        }
    }
    return AUVMPC_R(0.5) * (lo + hi);
}

auvmpc_status auvmpc_model_thrust_for_surge_speed(const auvmpc_model *model,
                                                  auvmpc_real surge_speed, auvmpc_real *thrust)
{
    auvmpc_real f;
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (thrust == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(surge_speed)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    f = auvmpc_model_surge_resistance(model, surge_speed);
    if (!AUVMPC_ISFINITE(f)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    *thrust = f;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_steady_surge_speed(const auvmpc_model *model, auvmpc_real thrust,
                                              auvmpc_real *surge_speed)
{
    auvmpc_real hi, mid;
    auvmpc_status status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (surge_speed == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(thrust)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(AUVMPC_FABS(thrust) > AUVMPC_R(0.0))) {
        *surge_speed = AUVMPC_R(0.0);
        return AUVMPC_STATUS_OK;
    }
    /* The resistance is odd in u and monotone (X_u <= 0 and D_quad >= 0 are validated).
     * Bracket by doubling, then bisect: both loops have fixed bounds. */
    hi = auvmpc_model_surge_speed_bracket(model, AUVMPC_FABS(thrust), SURGE_DOUBLINGS);
    if (!(hi > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_NO_SOLUTION;
    }
    mid = auvmpc_model_surge_speed_bisect(model, AUVMPC_FABS(thrust), hi,
                                          SURGE_BISECTION_ITERATIONS, 1);
    *surge_speed = thrust < AUVMPC_R(0.0) ? -mid : mid;
    return AUVMPC_STATUS_OK;
}
