/* The real-time kernels of the model: the force terms of the kinetics (Eqs. 2-6), the body
 * acceleration and its vector-Jacobian product (the solver's sweeps), the analytic Jacobians,
 * and the straight-ahead surge resistance (the scheduler's simulations). */
#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>

#include "model_internal.h"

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
    if (pt->uf2 > AUVMPC_MODEL_REST_SPEED_SQ) {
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
    if (pt->uf2 > AUVMPC_MODEL_REST_SPEED_SQ) {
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
    const auvmpc_real dq = AUVMPC_R(10.0) * (AUVMPC_R(1.0) - th * th) * u + AUVMPC_R(2.0) * th;
    return model->p.X_u - model->p.D_quad * dq * u;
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
    if (!auvmpc_model_arguments_ok(x, inputs)) {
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
    if (!auvmpc_all_finite(jx, AUVMPC_NX * AUVMPC_NX) || !auvmpc_all_finite(ju,
        AUVMPC_NX * AUVMPC_NU)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    (void)auvmpc_model_publish(jx, AUVMPC_NX * AUVMPC_NX, dfdx);
    return auvmpc_model_publish(ju, AUVMPC_NX * AUVMPC_NU, dfdu);
}

/* d nu_dot / d nu at a point auvmpc_model_kinetics filled: M^-1 (d g / d nu), row-major
 * (model_internal.h; the navigation filter's prediction). */
void auvmpc_model_kinetics_jacobian(const auvmpc_model *model,
                                    const auvmpc_model_kinetics_point *point,
                                    auvmpc_real jacobian[9])
{
    auvmpc_real dg_dnu[9], dg_din[9];
    int i, j, l;
    force_jacobian(model, point, dg_dnu, dg_din);
    for (i = 0; i < 3; ++i) {
        for (j = 0; j < 3; ++j) {
            auvmpc_real a = AUVMPC_R(0.0);
            for (l = 0; l < 3; ++l) {
                a += model->Minv[i * 3 + l] * dg_dnu[l * 3 + j];
            }
            jacobian[i * 3 + j] = a;
        }
    }
}

auvmpc_real auvmpc_model_surge_resistance(const auvmpc_model *model, auvmpc_real u)
{
    return (-model->p.X_u + model->p.D_quad * tanh10(u) * u) * u;
}
