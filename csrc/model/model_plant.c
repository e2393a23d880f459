/* The state derivatives: the plant with an irrotational constant current (Eqs. 1-6) and the
 * controller's model without it (Eq. 7), and one classical Runge-Kutta step of the plant. */
#include "auvmpc/model.h"

#include <math.h>
#include <stddef.h>

#include "model_internal.h"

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

/* ---- state derivatives --------------------------------------------------------------------- */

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
    if (!auvmpc_model_arguments_ok(x, inputs)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (current_status(current) != AUVMPC_STATUS_OK) {
        return current_status(current);
    }
    derivative_with_current(model, x, inputs, current, out);
    return auvmpc_model_publish(out, AUVMPC_NX, xdot);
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
    return auvmpc_model_publish(out, AUVMPC_NX, x_next);
}
