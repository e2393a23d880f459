/* Harness of the model (model.h): parameters validated and initialised, then every evaluation
 * of the initialised model at a decoded state and inputs. Decodes: up to 3 parameters of the
 * C-AUV#4 surrogate perturbed; a state around Table 2's; inputs inside the bounds (mostly);
 * a current; dt; speeds and a radius for the steady-turn functions. Asserts: validate and init
 * agree, a refused init leaves the model byte for byte as it was; an initialised model's
 * derived values are finite; every evaluation returns an allowed status, finite outputs on OK
 * and leaves its outputs untouched on a refusal; RK4 in place equals RK4 into another array;
 * the steady speeds have the sign of their thrust, the turning radius and steering speed are
 * positive. */
#include "fuzz_decode.h"

static void check_init(fz_reader *r, auvmpc_model *model)
{
    static auvmpc_model trial, copy;
    auvmpc_model_params p = model->p;
    auvmpc_status_detail detail;
    auvmpc_status v, s;
    const int changes = fz_pick(r, 4);
    int i;
    for (i = 0; i < changes; ++i) {
        auvmpc_real *const fields[] = {
            &p.rho,    &p.m,      &p.Iz,    &p.xg,         &p.X_udot,     &p.Y_vdot,
            &p.Y_rdot, &p.N_vdot, &p.N_rdot, &p.X_u,       &p.Y_v,        &p.Y_r,
            &p.N_v,    &p.N_r,    &p.D_quad, &p.C_L,       &p.l_delta,    &p.K_T,
            &p.D_p,    &p.F_T_min, &p.F_T_max, &p.delta2_min, &p.delta2_max, &p.delta4_min,
            &p.delta4_max};
        auvmpc_real *f = fields[fz_pick(r, (int)(sizeof fields / sizeof fields[0]))];
        *f = fz_real(r, *f);
    }
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_model_params_validate(&p, &detail);
    fz_check_detail(v, &detail);
    FZ_EXPECT(v, FZ_ST(OK) | FZ_ST(NON_FINITE) | FZ_ST(OUT_OF_DOMAIN) |
                     FZ_ST(NOT_POSITIVE_DEFINITE));
    memset(&trial, 0x5a, sizeof trial);
    copy = trial;
    s = auvmpc_model_init(&trial, &p);
    FZ_CHECK(s == v);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(trial, copy));
        return;
    }
    FZ_CHECK(auvmpc_model_check(&trial) == AUVMPC_STATUS_OK);
    FZ_CHECK(fz_all_finite(trial.M, 9) && fz_all_finite(trial.Minv, 9));
    FZ_CHECK(fz_finite(trial.lift_gain) && fz_finite(trial.prop_gain) &&
             fz_finite(trial.surge_inv) && fz_all_finite(trial.sway_yaw_inv, 4));
    *model = trial; /* the evaluations use the odd but valid model */
}

/* out is written on OK (finite), untouched otherwise. */
static void check_vector(auvmpc_status s, const auvmpc_real *out, const auvmpc_real *copy, int n)
{
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        FZ_CHECK(fz_all_finite(out, n));
    } else {
        FZ_CHECK(memcmp(out, copy, (size_t)n * sizeof out[0]) == 0);
    }
}

static void check_evaluations(fz_reader *r, const auvmpc_model *m)
{
    auvmpc_real x[AUVMPC_NX], x0[AUVMPC_NX], in[AUVMPC_NU], out[AUVMPC_NX], copy[AUVMPC_NX];
    auvmpc_real alias[AUVMPC_NX], dfdx[AUVMPC_NX * AUVMPC_NX + 1];
    auvmpc_real dfdu[AUVMPC_NX * AUVMPC_NU + 1], jcopy[AUVMPC_NX * AUVMPC_NX + 1];
    auvmpc_model_current current;
    const auvmpc_model_current *cur = NULL;
    auvmpc_real dt;
    auvmpc_status s, s2;
    fz_initial_state(x0);
    fz_state(r, x0, x);
    fz_inputs(r, &m->p, in);
    if (fz_pick(r, 4) != 0) {
        current.speed = fz_real(r, AUVMPC_R(0.2));
        current.direction = fz_real(r, AUVMPC_R(-2.7));
        cur = &current;
    }
    dt = fz_real(r, AUVMPC_R(0.1));
    memset(copy, 0x5a, sizeof copy);

    memcpy(out, copy, sizeof out);
    s = auvmpc_model_plant_derivative(m, x, in, cur, out);
    check_vector(s, out, copy, AUVMPC_NX);
    memcpy(out, copy, sizeof out);
    s = auvmpc_model_controller_derivative(m, x, in, out);
    check_vector(s, out, copy, AUVMPC_NX);

    memcpy(out, copy, sizeof out);
    s = auvmpc_model_plant_rk4_step(m, x, in, cur, dt, out);
    check_vector(s, out, copy, AUVMPC_NX);
    memcpy(alias, x, sizeof x);
    s2 = auvmpc_model_plant_rk4_step(m, alias, in, cur, dt, alias);
    FZ_CHECK(s2 == s);
    FZ_CHECK(s == AUVMPC_STATUS_OK ? memcmp(alias, out, sizeof out) == 0
                                   : memcmp(alias, x, sizeof x) == 0);

    memset(dfdx, 0x5a, sizeof dfdx);
    memset(dfdu, 0x5a, sizeof dfdu);
    memcpy(jcopy, dfdx, sizeof jcopy);
    s = auvmpc_model_controller_jacobians(m, x, in, dfdx, dfdu);
    check_vector(s, dfdx, jcopy, AUVMPC_NX * AUVMPC_NX);
    check_vector(s, dfdu, jcopy, AUVMPC_NX * AUVMPC_NU);
    /* nothing past the documented sizes, whatever the status */
    FZ_CHECK(memcmp(&dfdx[AUVMPC_NX * AUVMPC_NX], jcopy, sizeof dfdx[0]) == 0);
    FZ_CHECK(memcmp(&dfdu[AUVMPC_NX * AUVMPC_NU], jcopy, sizeof dfdu[0]) == 0);
}

#define POSITIVE AUVMPC_R(0.0)

/* The scalar functions: finite with the sign of @p sign (POSITIVE: > 0), or nothing written. */
static void check_scalar(auvmpc_status s, unsigned allowed, auvmpc_real value,
                         auvmpc_real copy, auvmpc_real sign, int positive)
{
    FZ_EXPECT(s, allowed | FZ_ST(OK) | FZ_REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(value, copy));
    } else if (positive) {
        FZ_CHECK(fz_finite(value) && value > AUVMPC_R(0.0));
    } else {
        FZ_CHECK(fz_finite(value) && !(value * sign < AUVMPC_R(0.0)));
    }
}

static void check_steady(fz_reader *r, const auvmpc_model *m)
{
    const auvmpc_real thrust = fz_real(r, AUVMPC_R(60.0));
    const auvmpc_real speed = fz_real(r, AUVMPC_R(1.6));
    const auvmpc_real radius = fz_real(r, AUVMPC_R(25.0));
    const int which = fz_pick(r, 4);
    auvmpc_real v, ratio, copy, ratio_copy;
    auvmpc_status s;
    memset(&copy, 0x5a, sizeof copy);
    v = copy;
    s = auvmpc_model_propeller_speed(m, thrust, &v);
    check_scalar(s, 0u, v, copy, thrust, 0);
    v = copy;
    s = auvmpc_model_thrust_for_surge_speed(m, speed, &v);
    check_scalar(s, 0u, v, copy, speed, 0);
    v = copy;
    s = auvmpc_model_steady_surge_speed(m, thrust, &v);
    check_scalar(s, FZ_ST(NO_SOLUTION), v, copy, thrust, 0);
    /* the steady turns run Newton (and a bisection of it): one of them per input */
    v = copy;
    ratio = copy;
    ratio_copy = copy;
    if (which == 0) {
        s = auvmpc_model_turning_radius(m, speed, &v);
        check_scalar(s, FZ_ST(NO_SOLUTION), v, copy, POSITIVE, 1);
    } else if (which == 1) {
        s = auvmpc_model_turning_circle(m, speed, &v, &ratio);
        check_scalar(s, FZ_ST(NO_SOLUTION), v, copy, POSITIVE, 1);
        check_scalar(s, FZ_ST(NO_SOLUTION), ratio, ratio_copy, POSITIVE, 1);
    } else if (which == 2) {
        s = auvmpc_model_min_steering_speed(m, radius, &v);
        check_scalar(s, FZ_ST(NO_SOLUTION), v, copy, POSITIVE, 1);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static auvmpc_model model;
    fz_reader r;
    fz_begin(&r, data, size);
    fz_model(&model);
    check_init(&r, &model);
    check_evaluations(&r, &model);
    check_steady(&r, &model);
    /* a model nobody initialised is refused by every evaluation */
    {
        static const auvmpc_model zero;
        auvmpc_real x[AUVMPC_NX] = {0}, in[AUVMPC_NU] = {0}, out[AUVMPC_NX];
        FZ_CHECK(auvmpc_model_controller_derivative(&zero, x, in, out) ==
                 AUVMPC_STATUS_NOT_INITIALIZED);
        FZ_CHECK(auvmpc_model_init(NULL, &model.p) == AUVMPC_STATUS_INVALID_ARGUMENT);
    }
    return 0;
}
