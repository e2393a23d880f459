/* The real-time kernels of the model: the force terms of the kinetics (Eqs. 2-6), the body
 * acceleration and its vector-Jacobian product (the solver's sweeps), the analytic Jacobians,
 * and the straight-ahead surge resistance (the scheduler's simulations). */
#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>

#include "model_kernels.h"

/* Partial derivatives of g with respect to nu and to the inputs (row-major 3 x 3). */
static void force_jacobian(const auvmpc_model *model, const auvmpc_model_kinetics_point *pt,
                           auvmpc_real dg_dnu[9], auvmpc_real dg_din[9])
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real u = pt->nu[0], v = pt->nu[1], r = pt->nu[2];
    const auvmpc_real lift = model->lift_gain * pt->uf2;
    auvmpc_real y_u, y_v;
    model_rudder_force_gradient(model, pt, &y_u, &y_v);
    dg_dnu[0] = model_surge_force_slope(model, pt->nu[0], pt->tanh10u);
    dg_dnu[1] = model->c_vr * r;
    dg_dnu[2] = model->c_vr * v + AUVMPC_R(2.0) * model->c_rr * r;
    dg_dnu[3] = y_u - model->c_ur * r;
    dg_dnu[4] = y_v + p->Y_v;
    dg_dnu[5] = -model->c_ur * u + p->Y_r;
    dg_dnu[6] = -p->l_delta * y_u + model->c_nur * r + model->c_munk * v;
    dg_dnu[7] = -p->l_delta * y_v + model->c_munk * u + p->N_v;
    dg_dnu[8] = model->c_nur * u + p->N_r;
    if (model->cross_flow) { /* added last, as in model_force_vector */
        auvmpc_real sway[2], yaw[2];
        model_cross_flow_gradient(model, pt, sway, yaw);
        dg_dnu[4] += sway[0];
        dg_dnu[5] += sway[1];
        dg_dnu[7] += yaw[0];
        dg_dnu[8] += yaw[1];
    }
    if (model->lift) { /* added last, as in model_force_vector */
        auvmpc_real sway[3], yaw[3];
        model_lift_gradient(model, pt, sway, yaw);
        dg_dnu[3] += sway[0];
        dg_dnu[4] += sway[1];
        dg_dnu[5] += sway[2];
        dg_dnu[6] += yaw[0];
        dg_dnu[7] += yaw[1];
        dg_dnu[8] += yaw[2];
    }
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

void auvmpc_model_kinetics(const auvmpc_model *model, const auvmpc_real nu[3],
                           const auvmpc_real inputs[AUVMPC_NU], auvmpc_model_kinetics_point *point,
                           auvmpc_real nu_dot[3])
{
    model_kinetics(model, nu, inputs, point, nu_dot);
}

void auvmpc_model_kinetics_vjp(const auvmpc_model *model, const auvmpc_model_kinetics_point *point,
                               const auvmpc_real lambda[3], auvmpc_real out_nu[3],
                               auvmpc_real out_inputs[AUVMPC_NU])
{
    model_kinetics_vjp(model, point, lambda, out_nu, out_inputs);
}

auvmpc_real auvmpc_model_surge_force_slope(const auvmpc_model *model, auvmpc_real u,
                                           auvmpc_real th)
{
    return model_surge_force_slope(model, u, th);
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
    model_fill_point(nu, inputs, &pt);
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
    return model_surge_resistance(model, u);
}
