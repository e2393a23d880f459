/* Private to the model and the solver (not installed, not part of the API): the model's
 * real-time kernels, inline, so that the solver's sweeps (cgmres_ocp.c) run them without a
 * call per stage, and the model's public kernels (model_kinetics.c: auvmpc_model_kinetics,
 * auvmpc_model_kinetics_vjp, the Jacobians, the surge resistance) are the same code. The force
 * terms are named after the paper's equations (Eqs. 2-6). Unchecked: the caller has checked
 * the model and the arguments. */
#ifndef AUVMPC_MODEL_KERNELS_H
#define AUVMPC_MODEL_KERNELS_H

#include "model_internal.h"

/* ---- kinetics ----------------------------------------------------------------------------- */

/* Above this |10 u| the tanh rounds to exactly 1 in auvmpc_real: 1 - exp(-2a) and
 * 1 + exp(-2a) both round to 1 once exp(-2a) < eps / 4, i.e. a > ln(4 / eps) / 2 (8.7 in
 * float, 18.7 in double). Returning 1 there is bit-identical and skips the exp: in float
 * every surge speed above 0.9 m/s, the whole of a cruise and of the scheduler's plans. */
#if AUVMPC_USE_FLOAT
#define MODEL_TANH_IS_ONE AUVMPC_R(9.0)
#else
#define MODEL_TANH_IS_ONE AUVMPC_R(19.0)
#endif

/* tanh(10 u). Away from zero it is evaluated through one exp, which is several times cheaper
 * than libm's tanh and as accurate there (no cancellation for |10 u| >= 0.5); near zero, where
 * 1 - exp(-2y) would cancel, libm's tanh is used. */
static inline auvmpc_real model_tanh10(auvmpc_real u)
{
    const auvmpc_real y = AUVMPC_R(10.0) * u;
    const auvmpc_real a = AUVMPC_FABS(y);
    auvmpc_real t, th;
    if (a < AUVMPC_R(0.5)) {
        return AUVMPC_TANH(y);
    }
    if (a >= MODEL_TANH_IS_ONE) {
        return y < AUVMPC_R(0.0) ? AUVMPC_R(-1.0) : AUVMPC_R(1.0);
    }
    t = AUVMPC_EXP(AUVMPC_R(-2.0) * a);
    th = (AUVMPC_R(1.0) - t) / (AUVMPC_R(1.0) + t);
    return y < AUVMPC_R(0.0) ? -th : th;
}

static inline void model_fill_point(const auvmpc_real nu[3], const auvmpc_real inputs[3],
                       auvmpc_model_kinetics_point *pt)
{
    pt->nu[0] = nu[0];
    pt->nu[1] = nu[1];
    pt->nu[2] = nu[2];
    pt->tanh10u = model_tanh10(nu[0]);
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
static inline auvmpc_real model_thrust_force(const auvmpc_real inputs[AUVMPC_NU])
{
    return inputs[AUVMPC_FT];
}

/* Rudder lift (Eq. 5): sway force Y = q ((d4 - d2) - 2 beta_f), q = 0.5 rho C_L U_f^2; its yaw
 * moment is -l_delta Y. */
static inline auvmpc_real model_rudder_sway_force(const auvmpc_model *model,
                                     const auvmpc_model_kinetics_point *pt)
{
    return model->lift_gain * pt->uf2 * (-pt->rudder_diff - AUVMPC_R(2.0) * pt->beta_f);
}

/* Coriolis and centripetal terms (Eq. 3, rigid body and added mass), -C(nu) nu:
 *   [(m - Y_vdot) r v + (m x_g - Y_rdot) r^2, -(m - X_udot) u r,
 *    (Y_rdot - m x_g) u r + (Y_vdot - X_udot) u v]. */
static inline void model_coriolis_force(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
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
static inline auvmpc_real model_surge_damping_force(const auvmpc_model *model,
                                       const auvmpc_model_kinetics_point *pt)
{
    const auvmpc_real u = pt->nu[0];
    return (model->p.X_u - model->p.D_quad * pt->tanh10u * u) * u;
}

/* Cross-flow drag (model.h; Fossen 2011's nonlinear damping): the sway force
 * Y_vv |v| v + Y_rr |r| r and the yaw moment N_vv |v| v + N_rr |r| r, with the exact |.|. */
static inline void model_cross_flow_force(const auvmpc_model *model,
                                          const auvmpc_model_kinetics_point *pt,
                                          auvmpc_real *sway, auvmpc_real *yaw)
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real vv = AUVMPC_FABS(pt->nu[1]) * pt->nu[1];
    const auvmpc_real rr = AUVMPC_FABS(pt->nu[2]) * pt->nu[2];
    *sway = p->Y_vv * vv + p->Y_rr * rr;
    *yaw = p->N_vv * vv + p->N_rr * rr;
}

/* Speed-proportional lift (model.h; Prestero 2001's Y_uv, Y_ur, N_uv, N_ur): the sway force
 * (Y_uv v + Y_ur r) u and the yaw moment (N_uv v + N_ur r) u, beyond the Munk and Coriolis
 * terms of C_A and the rudders' incidence lift of Eq. 5, which the kinetics write themselves. */
static inline void model_lift_force(const auvmpc_model *model,
                                    const auvmpc_model_kinetics_point *pt, auvmpc_real *sway,
                                    auvmpc_real *yaw)
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = pt->nu[0], v = pt->nu[1], r = pt->nu[2];
    *sway = (p->Y_uv * v + p->Y_ur * r) * u;
    *yaw = (p->N_uv * v + p->N_ur * r) * u;
}

/* g = thrust + Coriolis + damping + rudder (+ cross-flow drag) (+ lift):
 *   g0 = F_T + (m - Y_vdot) r v + (m x_g - Y_rdot) r^2 + X_u u - D_quad tanh(10u) u^2
 *   g1 = Y_rudder - (m - X_udot) u r + Y_v v + Y_r r [+ Y_vv |v| v + Y_rr |r| r]
 *   g2 = -l_delta Y_rudder + (Y_rdot - m x_g) u r + (Y_vdot - X_udot) u v + N_v v + N_r r
 *        [+ N_vv |v| v + N_rr |r| r] [+ N_uv u v + N_ur u r]
 * with [+ Y_uv u v + Y_ur u r] at the end of g1 too. The cross-flow terms and then the lift
 * terms are added last and only when the model has them (model->cross_flow, model->lift), so
 * that without them every sum is the seed paper's, in its order, bit for bit. */
static inline void model_force_vector(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                         const auvmpc_real inputs[AUVMPC_NU], auvmpc_real g[3])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real v = pt->nu[1], r = pt->nu[2];
    const auvmpc_real y_rudder = model_rudder_sway_force(model, pt);
    auvmpc_real c[3];
    model_coriolis_force(model, pt, c);
    g[0] = model_thrust_force(inputs) + c[0] + model_surge_damping_force(model, pt);
    g[1] = y_rudder + c[1] + p->Y_v * v + p->Y_r * r;
    g[2] = -p->l_delta * y_rudder + c[2] + p->N_v * v + p->N_r * r;
    if (model->added_terms) { /* one test for both when the model has neither */
        auvmpc_real sway, yaw;
        if (model->cross_flow) {
            model_cross_flow_force(model, pt, &sway, &yaw);
            g[1] += sway;
            g[2] += yaw;
        }
        if (model->lift) {
            model_lift_force(model, pt, &sway, &yaw);
            g[1] += sway;
            g[2] += yaw;
        }
    }
}

/* Partial derivatives of the cross-flow drag: d(|v| v)/dv = 2 |v| (continuous, so the
 * kinetics stay C^1), and the same in r; the sway force's [d/dv, d/dr] and the yaw
 * moment's. */
static inline void model_cross_flow_gradient(const auvmpc_model *model,
                                             const auvmpc_model_kinetics_point *pt,
                                             auvmpc_real sway[2], auvmpc_real yaw[2])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real dv = AUVMPC_R(2.0) * AUVMPC_FABS(pt->nu[1]);
    const auvmpc_real dr = AUVMPC_R(2.0) * AUVMPC_FABS(pt->nu[2]);
    sway[0] = p->Y_vv * dv;
    sway[1] = p->Y_rr * dr;
    yaw[0] = p->N_vv * dv;
    yaw[1] = p->N_rr * dr;
}

/* Partial derivatives of the lift terms, the sway force's [d/du, d/dv, d/dr] and the yaw
 * moment's: d((Y_uv v + Y_ur r) u) = (Y_uv v + Y_ur r) du + Y_uv u dv + Y_ur u dr. */
static inline void model_lift_gradient(const auvmpc_model *model,
                                       const auvmpc_model_kinetics_point *pt,
                                       auvmpc_real sway[3], auvmpc_real yaw[3])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = pt->nu[0], v = pt->nu[1], r = pt->nu[2];
    sway[0] = p->Y_uv * v + p->Y_ur * r;
    sway[1] = p->Y_uv * u;
    sway[2] = p->Y_ur * u;
    yaw[0] = p->N_uv * v + p->N_ur * r;
    yaw[1] = p->N_uv * u;
    yaw[2] = p->N_ur * u;
}

/* Partial derivatives of the rudder sway force Y with respect to u and v. */
static inline void model_rudder_force_gradient(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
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

static inline auvmpc_real model_surge_force_slope(const auvmpc_model *model, auvmpc_real u,
                                            auvmpc_real th)
{
    const auvmpc_real dq = AUVMPC_R(10.0) * (AUVMPC_R(1.0) - th * th) * u + AUVMPC_R(2.0) * th;
    return model->p.X_u - model->p.D_quad * dq * u;
}

/* y = M^-1 x, using the block structure of M (surge decoupled from sway-yaw). */
static inline void model_apply_inverse_inertia(const auvmpc_model *model, const auvmpc_real x[3],
                                  auvmpc_real y[3])
{
    const auvmpc_real *b = model->sway_yaw_inv;
    y[0] = model->surge_inv * x[0];
    y[1] = b[0] * x[1] + b[1] * x[2];
    y[2] = b[2] * x[1] + b[3] * x[2];
}

/* y = M^-T x. */
static inline void model_apply_inverse_inertia_transposed(const auvmpc_model *model, const auvmpc_real x[3],
                                             auvmpc_real y[3])
{
    const auvmpc_real *b = model->sway_yaw_inv;
    y[0] = model->surge_inv * x[0];
    y[1] = b[0] * x[1] + b[2] * x[2];
    y[2] = b[1] * x[1] + b[3] * x[2];
}

static inline void model_kinetics_at(const auvmpc_model *model, const auvmpc_model_kinetics_point *point,
                              const auvmpc_real inputs[AUVMPC_NU], auvmpc_real nu_dot[3])
{
    auvmpc_real g[3];
    model_force_vector(model, point, inputs, g);
    model_apply_inverse_inertia(model, g, nu_dot);
}

/* nu_dot = M^-1 g(nu, inputs), with the point filled (auvmpc_model_kinetics). */
static inline void model_kinetics(const auvmpc_model *model, const auvmpc_real nu[3],
                                  const auvmpc_real inputs[AUVMPC_NU],
                                  auvmpc_model_kinetics_point *point, auvmpc_real nu_dot[3])
{
    model_fill_point(nu, inputs, point);
    model_kinetics_at(model, point, inputs, nu_dot);
}

/* The kinetics point at (@p nu, @p inputs) with tanh(10 u) and atan(v / U_f) expanded to first
 * order about @p base (a point the exact kinetics filled): no exp or atan. It differs from
 * the exact point by O(|nu - base->nu|^2), which is what the solver's difference quotients
 * (G(U + h v) - G(U)) / h tolerate: their own truncation error is of the same order.
 * The first-order expansions:
 *   tanh(10 u) ~ th_b + 10 (1 - th_b^2) du,
 *   atan(v / U_f) ~ beta_b + u_b (u_b dv - v_b du) / (U_b (U_b^2 + v_b^2)),
 * the second from d beta = u (u dv - v du) / (U_f (U_f^2 + v^2)) (differentiate
 * atan(v / sqrt(u^2 + v^2))). U_f^2 and U_f themselves are exact (a multiply-add and a square
 * root), and so are the cross-flow drag and the lift terms, computed from nu itself (|v| v and
 * u v cost a multiply each).
 * Near rest, where the expansion of atan has no base, the point is filled exactly. */
static inline void model_kinetics_point_near(const auvmpc_model_kinetics_point *base,
                                      const auvmpc_real nu[3],
                                      const auvmpc_real inputs[AUVMPC_NU],
                                      auvmpc_model_kinetics_point *point)
{
    const auvmpc_real ub = base->nu[0], vb = base->nu[1];
    const auvmpc_real du = nu[0] - ub, dv = nu[1] - vb;
    const auvmpc_real th = base->tanh10u;
    point->uf2 = nu[0] * nu[0] + nu[1] * nu[1];
    if (!(base->uf2 > AUVMPC_MODEL_REST_SPEED_SQ && point->uf2 > AUVMPC_MODEL_REST_SPEED_SQ)) {
        model_fill_point(nu, inputs, point);
        return;
    }
    point->nu[0] = nu[0];
    point->nu[1] = nu[1];
    point->nu[2] = nu[2];
    point->tanh10u = th + AUVMPC_R(10.0) * (AUVMPC_R(1.0) - th * th) * du;
    point->uf = AUVMPC_SQRT(point->uf2);
    point->beta_f =
        base->beta_f + ub * (ub * dv - vb * du) / (base->uf * (base->uf2 + vb * vb));
    point->rudder_diff = inputs[AUVMPC_D2] - inputs[AUVMPC_D4];
}

/* (d g / d nu)^T w and (d g / d inputs)^T w written out, without forming the Jacobian: the
 * rudder terms enter through w1 - l_delta w2 only. */
static inline void model_kinetics_vjp(const auvmpc_model *model, const auvmpc_model_kinetics_point *point,
                               const auvmpc_real lambda[3], auvmpc_real out_nu[3],
                               auvmpc_real out_inputs[AUVMPC_NU])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = point->nu[0], v = point->nu[1], r = point->nu[2];
    const auvmpc_real slope = model_surge_force_slope(model, u, point->tanh10u);
    auvmpc_real w[3], y_u, y_v, lever;
    model_apply_inverse_inertia_transposed(model, lambda, w);
    model_rudder_force_gradient(model, point, &y_u, &y_v);
    lever = w[1] - p->l_delta * w[2];
    out_nu[0] = slope * w[0] + y_u * lever - model->c_ur * r * w[1] +
                (model->c_nur * r + model->c_munk * v) * w[2];
    out_nu[1] = model->c_vr * r * w[0] + y_v * lever + p->Y_v * w[1] +
                (model->c_munk * u + p->N_v) * w[2];
    out_nu[2] = (model->c_vr * v + AUVMPC_R(2.0) * model->c_rr * r) * w[0] +
                (p->Y_r - model->c_ur * u) * w[1] + (model->c_nur * u + p->N_r) * w[2];
    if (model->added_terms) { /* added last, as in model_force_vector */
        auvmpc_real sway[3], yaw[3];
        if (model->cross_flow) {
            model_cross_flow_gradient(model, point, sway, yaw);
            out_nu[1] += sway[0] * w[1] + yaw[0] * w[2];
            out_nu[2] += sway[1] * w[1] + yaw[1] * w[2];
        }
        if (model->lift) {
            model_lift_gradient(model, point, sway, yaw);
            out_nu[0] += sway[0] * w[1] + yaw[0] * w[2];
            out_nu[1] += sway[1] * w[1] + yaw[1] * w[2];
            out_nu[2] += sway[2] * w[1] + yaw[2] * w[2];
        }
    }
    out_inputs[0] = w[0];
    out_inputs[1] = -model->lift_gain * point->uf2 * lever;
    out_inputs[2] = -out_inputs[1];
}

/* Straight-ahead surge resistance -X_u u + D_quad tanh(10 u) u^2 (auvmpc_model_surge_resistance;
 * inline for the scheduler's straight-ahead simulations, four per RK4 step). */
static inline auvmpc_real model_surge_resistance(const auvmpc_model *model, auvmpc_real u)
{
    return (-model->p.X_u + model->p.D_quad * model_tanh10(u) * u) * u;
}

#endif /* AUVMPC_MODEL_KERNELS_H */
