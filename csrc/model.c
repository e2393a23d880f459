#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Marks an initialised model; a zeroed or garbage struct is refused by the checked calls. */
#define MODEL_MAGIC 0x4d4f444cu

/* Below this U_f^2 the sideslip angle of the rudders is taken as zero: U_f^2 atan(v/U_f) and
 * its derivatives vanish continuously there, and atan(v/U_f) itself is undefined at rest. */
#define REST_SPEED_SQ (AUVMPC_EPS * AUVMPC_R(16.0))

/* Iterations of the steady-speed search: enough to halve a bracket of 1e6 m/s below the
 * double epsilon; float converges earlier and stops on its tolerance. */
#define SURGE_BISECTION_ITERATIONS 96

static int all_finite(const auvmpc_real *values, int count)
{
    int i;
    for (i = 0; i < count; ++i) {
        if (!AUVMPC_ISFINITE(values[i])) {
            return 0;
        }
    }
    return 1;
}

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

static int model_is_ready(const auvmpc_model *model)
{
    return model != NULL && model->magic == MODEL_MAGIC;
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

/* Inverse by the adjugate; the caller has checked positive definiteness (det > 0). */
static void invert3(const auvmpc_real a[9], auvmpc_real inv[9])
{
    auvmpc_real det = a[0] * (a[4] * a[8] - a[5] * a[7]) -
                      a[1] * (a[3] * a[8] - a[5] * a[6]) +
                      a[2] * (a[3] * a[7] - a[4] * a[6]);
    auvmpc_real k = AUVMPC_R(1.0) / det;
    inv[0] = k * (a[4] * a[8] - a[5] * a[7]);
    inv[1] = k * (a[2] * a[7] - a[1] * a[8]);
    inv[2] = k * (a[1] * a[5] - a[2] * a[4]);
    inv[3] = k * (a[5] * a[6] - a[3] * a[8]);
    inv[4] = k * (a[0] * a[8] - a[2] * a[6]);
    inv[5] = k * (a[2] * a[3] - a[0] * a[5]);
    inv[6] = k * (a[3] * a[7] - a[4] * a[6]);
    inv[7] = k * (a[1] * a[6] - a[0] * a[7]);
    inv[8] = k * (a[0] * a[4] - a[1] * a[3]);
}

static int rudder_bounds_ok(auvmpc_real lo, auvmpc_real hi)
{
    const auvmpc_real limit = AUVMPC_PI * AUVMPC_R(0.5);
    return lo < hi && lo > -limit && hi < limit;
}

auvmpc_status auvmpc_model_params_validate(const auvmpc_model_params *p)
{
    auvmpc_real M[9];
    if (p == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    {
        const auvmpc_real values[] = {
            p->rho, p->m, p->Iz, p->xg, p->X_udot, p->Y_vdot, p->Y_rdot, p->N_vdot, p->N_rdot,
            p->X_u, p->Y_v, p->Y_r, p->N_v, p->N_r, p->D_quad, p->C_L, p->l_delta, p->K_T,
            p->D_p, p->F_T_min, p->F_T_max, p->delta2_min, p->delta2_max, p->delta4_min,
            p->delta4_max};
        if (!all_finite(values, (int)(sizeof values / sizeof values[0]))) {
            return AUVMPC_STATUS_NON_FINITE;
        }
    }
    if (p->rho <= AUVMPC_R(0.0) || p->m <= AUVMPC_R(0.0) || p->Iz <= AUVMPC_R(0.0) ||
        p->K_T <= AUVMPC_R(0.0) || p->D_p <= AUVMPC_R(0.0) || p->D_quad < AUVMPC_R(0.0) ||
        p->C_L < AUVMPC_R(0.0) || p->X_u > AUVMPC_R(0.0)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    if (!(p->F_T_min < p->F_T_max) || !rudder_bounds_ok(p->delta2_min, p->delta2_max) ||
        !rudder_bounds_ok(p->delta4_min, p->delta4_max)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    inertia_matrix(p, M);
    if (!is_positive_definite(M)) {
        return AUVMPC_STATUS_NOT_POSITIVE_DEFINITE;
    }
    /* Finite parameters can still make the quantities auvmpc_model_init derives overflow (or
     * the thrust gain underflow to zero): refuse them here, so an initialised model is finite. */
    {
        auvmpc_real Minv[9];
        const auvmpc_real d2 = p->D_p * p->D_p;
        const auvmpc_real prop_gain = p->rho * p->K_T * d2 * d2;
        const auvmpc_real derived[] = {AUVMPC_R(0.5) * p->rho * p->C_L, prop_gain,
                                       p->m * p->xg - p->Y_rdot, p->Y_vdot - p->X_udot,
                                       p->m - p->Y_vdot, p->m - p->X_udot};
        invert3(M, Minv);
        if (!all_finite(M, 9) || !all_finite(Minv, 9) ||
            !all_finite(derived, (int)(sizeof derived / sizeof derived[0])) ||
            !(prop_gain > AUVMPC_R(0.0))) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_init(auvmpc_model *model, const auvmpc_model_params *params)
{
    auvmpc_model built;
    auvmpc_real d2;
    auvmpc_status status;
    if (model == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_params_validate(params);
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
    return model_is_ready(model) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_NOT_INITIALIZED;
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

/* g = tau - C(nu) nu - D nu - D_q, written out with the coefficients collected in
 * auvmpc_model_init (see model.h for the matrices):
 *   g0 = F_T + (m - Y_vdot) r v + (m x_g - Y_rdot) r^2 + X_u u - D_quad tanh(10u) u^2
 *   g1 = Y_rudder - (m - X_udot) u r + Y_v v + Y_r r
 *   g2 = -l_delta Y_rudder + (Y_rdot - m x_g) u r + (Y_vdot - X_udot) u v + N_v v + N_r r */
static void force_vector(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                         auvmpc_real thrust, auvmpc_real g[3])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = pt->nu[0], v = pt->nu[1], r = pt->nu[2];
    /* Rudder sway force Y = q((d4 - d2) - 2 beta_f); its yaw moment is -l_delta Y. */
    const auvmpc_real y_rudder =
        model->lift_gain * pt->uf2 * (-pt->rudder_diff - AUVMPC_R(2.0) * pt->beta_f);
    g[0] = thrust + (model->c_vr * v + model->c_rr * r) * r +
           (p->X_u - p->D_quad * pt->tanh10u * u) * u;
    g[1] = y_rudder - model->c_ur * u * r + p->Y_v * v + p->Y_r * r;
    g[2] = -p->l_delta * y_rudder + (model->c_nur * r + model->c_munk * v) * u + p->N_v * v +
           p->N_r * r;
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

/* d/du of the surge resistance X_u u - D_quad tanh(10u) u^2. */
static auvmpc_real surge_force_slope(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt)
{
    const auvmpc_real u = pt->nu[0], th = pt->tanh10u;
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
    dg_dnu[0] = surge_force_slope(model, pt);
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
                           const auvmpc_real inputs[3], auvmpc_model_kinetics_point *point,
                           auvmpc_real nu_dot[3])
{
    auvmpc_real g[3];
    fill_point(nu, inputs, point);
    force_vector(model, point, inputs[AUVMPC_FT], g);
    apply_inverse_inertia(model, g, nu_dot);
}

/* (d g / d nu)^T w and (d g / d inputs)^T w written out, without forming the Jacobian: the
 * rudder terms enter through w1 - l_delta w2 only. */
void auvmpc_model_kinetics_vjp(const auvmpc_model *model, const auvmpc_model_kinetics_point *point,
                               const auvmpc_real lambda[3], auvmpc_real out_nu[3],
                               auvmpc_real out_inputs[3])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = point->nu[0], v = point->nu[1], r = point->nu[2];
    auvmpc_real w[3], y_u, y_v, lever;
    apply_inverse_inertia_transposed(model, lambda, w);
    rudder_force_gradient(model, point, &y_u, &y_v);
    lever = w[1] - p->l_delta * w[2];
    out_nu[0] = surge_force_slope(model, point) * w[0] + y_u * lever - model->c_ur * r * w[1] +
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
    return all_finite(x, AUVMPC_NX) && all_finite(inputs, AUVMPC_NU);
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
    if (!all_finite(value, count)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (i = 0; i < count; ++i) {
        out[i] = value[i];
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_model_plant_derivative(const auvmpc_model *model, const auvmpc_real x[],
                                            const auvmpc_real inputs[],
                                            const auvmpc_model_current *current, auvmpc_real xdot[])
{
    auvmpc_real out[AUVMPC_NX];
    if (!model_is_ready(model) || x == NULL || inputs == NULL || xdot == NULL) {
        return model != NULL && !model_is_ready(model) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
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
                                                 const auvmpc_real x[],
                                                 const auvmpc_real inputs[], auvmpc_real xdot[])
{
    return auvmpc_model_plant_derivative(model, x, inputs, NULL, xdot);
}

auvmpc_status auvmpc_model_plant_rk4_step(const auvmpc_model *model, const auvmpc_real x[],
                                          const auvmpc_real inputs[],
                                          const auvmpc_model_current *current, auvmpc_real dt,
                                          auvmpc_real x_next[])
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
                                                const auvmpc_real x[],
                                                const auvmpc_real inputs[], auvmpc_real dfdx[],
                                                auvmpc_real dfdu[])
{
    auvmpc_model_kinetics_point pt;
    auvmpc_real dg_dnu[9], dg_din[9], nu[3];
    auvmpc_real jx[AUVMPC_NX * AUVMPC_NX] = {0}, ju[AUVMPC_NX * AUVMPC_NU] = {0};
    auvmpc_real c, s;
    int i, j, l;
    if (!model_is_ready(model) || x == NULL || inputs == NULL || dfdx == NULL || dfdu == NULL) {
        return model != NULL && !model_is_ready(model) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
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
    if (!all_finite(jx, AUVMPC_NX * AUVMPC_NX) || !all_finite(ju, AUVMPC_NX * AUVMPC_NU)) {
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
    if (!model_is_ready(model) || rev_per_s == NULL) {
        return model != NULL && !model_is_ready(model) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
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

auvmpc_status auvmpc_model_thrust_for_surge_speed(const auvmpc_model *model,
                                                  auvmpc_real surge_speed, auvmpc_real *thrust)
{
    auvmpc_real f;
    if (!model_is_ready(model) || thrust == NULL) {
        return model != NULL && !model_is_ready(model) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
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
    auvmpc_real lo, hi, mid = AUVMPC_R(0.0);
    int i;
    if (!model_is_ready(model) || surge_speed == NULL) {
        return model != NULL && !model_is_ready(model) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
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
    hi = AUVMPC_R(1.0);
    for (i = 0; i < 64 && auvmpc_model_surge_resistance(model, hi) < AUVMPC_FABS(thrust); ++i) {
        hi *= AUVMPC_R(2.0);
    }
    if (auvmpc_model_surge_resistance(model, hi) < AUVMPC_FABS(thrust)) {
        return AUVMPC_STATUS_NO_SOLUTION;
    }
    lo = AUVMPC_R(0.0);
    for (i = 0; i < SURGE_BISECTION_ITERATIONS; ++i) {
        mid = AUVMPC_R(0.5) * (lo + hi);
        if (auvmpc_model_surge_resistance(model, mid) < AUVMPC_FABS(thrust)) {
            lo = mid;
        } else {
            hi = mid;
        }
        if (hi - lo <= AUVMPC_TOL * hi) {
            break;
        }
    }
    mid = AUVMPC_R(0.5) * (lo + hi);
    *surge_speed = thrust < AUVMPC_R(0.0) ? -mid : mid;
    return AUVMPC_STATUS_OK;
}
