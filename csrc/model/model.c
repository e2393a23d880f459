/* The model's start-up: parameter validation (field by field, naming the refused one),
 * auvmpc_model_init (the inertia matrix, its inverse and the gains derived once) and the check
 * of an initialised model. The kinetics are in model_kinetics.c, the state derivatives in
 * model_plant.c, the straight-ahead surge in model_surge.c. */
#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "model_internal.h"
#include "../core/core_internal.h"

/* Marks an initialised model; a zeroed or garbage struct is refused by the checked calls. */
#define MODEL_MAGIC 0x4d4f444cu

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
    {offsetof(auvmpc_model_params, D_quad), AUVMPC_FIELD_MODEL_D_QUAD, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    /* cross-flow drag: the direct terms dissipate, the cross couplings take any sign */
    {offsetof(auvmpc_model_params, Y_vv), AUVMPC_FIELD_MODEL_Y_VV, AUVMPC_RULE_NON_POSITIVE, 0,
     0},
    {offsetof(auvmpc_model_params, Y_rr), AUVMPC_FIELD_MODEL_Y_RR, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_vv), AUVMPC_FIELD_MODEL_N_VV, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_rr), AUVMPC_FIELD_MODEL_N_RR, AUVMPC_RULE_NON_POSITIVE, 0,
     0},
    /* speed-proportional lift: lift derivatives of either sign occur (a fin ahead of the centre
     * of gravity destabilises), and no derived quantity needs a sign, so finite is the rule */
    {offsetof(auvmpc_model_params, Y_uv), AUVMPC_FIELD_MODEL_Y_UV, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, Y_ur), AUVMPC_FIELD_MODEL_Y_UR, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_uv), AUVMPC_FIELD_MODEL_N_UV, AUVMPC_RULE_FINITE, 0, 0},
    {offsetof(auvmpc_model_params, N_ur), AUVMPC_FIELD_MODEL_N_UR, AUVMPC_RULE_FINITE, 0, 0},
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
    /* The cross-flow terms are skipped when all four are zero, so that such a model costs and
     * rounds exactly as the model without them (-0.0 counts as zero). */
    built.cross_flow = AUVMPC_FABS(params->Y_vv) + AUVMPC_FABS(params->Y_rr) +
                           AUVMPC_FABS(params->N_vv) + AUVMPC_FABS(params->N_rr) >
                       AUVMPC_R(0.0);
    /* Likewise the speed-proportional lift terms. */
    built.lift = AUVMPC_FABS(params->Y_uv) + AUVMPC_FABS(params->Y_ur) +
                     AUVMPC_FABS(params->N_uv) + AUVMPC_FABS(params->N_ur) >
                 AUVMPC_R(0.0);
    /* The kernels test this one flag before either set, so that a model with neither pays
     * one branch per evaluation, as before the lift terms. */
    built.added_terms = built.cross_flow || built.lift;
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
