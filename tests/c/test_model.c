/* Unit tests of the vehicle model: the checks listed in data/c_auv4_surrogate.json, symmetry,
 * and the parameter sets init refuses. (Argument refusals: test_arguments_control.c.) */
#include <string.h>

#include "auvmpc/model.h"
#include "check.h"
#include "fixture.h"

/* Tolerance for quantities computed in closed form, scaled to the real type. */
#define CLOSE_REL (AUVMPC_USE_FLOAT ? 1e-4 : 1e-10)

static void test_steady_speeds(const auvmpc_model *model)
{
    /* Values of the parameter file's notes (PARAMETERS.md): within 1 %. */
    static const double thrust[] = {50.0, 100.0, 150.0, 200.0, 249.8};
    static const double speed[] = {1.078, 1.577, 1.962, 2.286, 2.571};
    auvmpc_real u, f;
    int i;
    for (i = 0; i < 5; ++i) {
        CHECK_STATUS(auvmpc_model_steady_surge_speed(model, (auvmpc_real)thrust[i], &u),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(u, speed[i], 0.01 * speed[i]);
        CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, u, &f), AUVMPC_STATUS_OK);
        CHECK_CLOSE(f, thrust[i], thrust[i] * (AUVMPC_USE_FLOAT ? 1e-4 : 1e-9));
    }
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, AUVMPC_R(1.8), &f), AUVMPC_STATUS_OK);
    CHECK_CLOSE(f, 127.7, 0.01 * 127.7);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(model, AUVMPC_R(-100.0), &u), AUVMPC_STATUS_OK);
    CHECK_CLOSE(u, -1.577, 0.01 * 1.577);
}

/* Steady turn at cruise thrust with the rudders hard over: diameter and yaw rate. */
static void test_turning_circle(const auvmpc_model *model)
{
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real in[AUVMPC_NU];
    auvmpc_real f;
    double speed, diameter;
    int i;
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, AUVMPC_R(1.8), &f), AUVMPC_STATUS_OK);
    in[AUVMPC_FT] = f;
    in[AUVMPC_D2] = AUVMPC_DEG2RAD(AUVMPC_R(15.0));
    in[AUVMPC_D4] = -AUVMPC_DEG2RAD(AUVMPC_R(15.0));
    for (i = 0; i < 3000; ++i) { /* 300 s at 0.1 s: far past every time constant */
        CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, NULL, AUVMPC_R(0.1), x),
                     AUVMPC_STATUS_OK);
    }
    speed = sqrt((double)(x[AUVMPC_U] * x[AUVMPC_U] + x[AUVMPC_V] * x[AUVMPC_V]));
    diameter = 2.0 * speed / (double)x[AUVMPC_R];
    printf("turn: diameter %.3f m, yaw rate %.4f rad/s, u %.3f m/s, drift %.2f deg\n", diameter,
           (double)x[AUVMPC_R], (double)x[AUVMPC_U],
           atan2(-(double)x[AUVMPC_V], (double)x[AUVMPC_U]) * 57.29577951308232);
    CHECK_CLOSE(diameter, 16.07, 0.05 * 16.07);
    CHECK_CLOSE(x[AUVMPC_R], 0.183, 0.05 * 0.183);
    CHECK(x[AUVMPC_R] > 0); /* d2 = +d, d4 = -d turns to starboard */
}

/* The steady full-rudder turn of auvmpc_model_turning_radius (Newton on nu_dot = 0) against
 * the same turn flown with the plant's RK4 until it settles, at three speeds; the radius falls
 * with speed; the slowest steering speed turns on the radius asked for. */
static void test_turning_radius(const auvmpc_model *model)
{
    static const double speeds[] = {0.5, 1.0, 1.8};
    const auvmpc_model_params *p = &model->p;
    double previous = 1e30;
    auvmpc_real radius = 0, speed = 0, again = 0;
    int k, i;
    for (k = 0; k < 3; ++k) {
        auvmpc_real x[AUVMPC_NX] = {0, 0, 0, 0, 0, 0};
        auvmpc_real in[AUVMPC_NU];
        double flown, turn_speed;
        x[AUVMPC_U] = (auvmpc_real)speeds[k];
        CHECK_STATUS(auvmpc_model_turning_radius(model, x[AUVMPC_U], &radius), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, x[AUVMPC_U], &in[AUVMPC_FT]),
                     AUVMPC_STATUS_OK);
        in[AUVMPC_D2] = p->delta2_min;
        in[AUVMPC_D4] = p->delta4_max;
        for (i = 0; i < 6000; ++i) { /* 600 s: the slowest yaw transient is ~60 s at 0.5 m/s */
            CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, NULL, AUVMPC_R(0.1), x),
                         AUVMPC_STATUS_OK);
        }
        turn_speed = sqrt((double)(x[AUVMPC_U] * x[AUVMPC_U] + x[AUVMPC_V] * x[AUVMPC_V]));
        flown = turn_speed / fabs((double)x[AUVMPC_R]);
        /* the C-AUV#4 is symmetric: the widest of the two directions is this one */
        printf("turning radius at %.1f m/s: Newton %.4f m, flown %.4f m\n", speeds[k],
               (double)radius, flown);
        /* the settled RK4 flight against the Newton fixed point: float's 6000 steps round */
        CHECK_CLOSE(radius, flown, (AUVMPC_USE_FLOAT ? 1e-3 : 1e-6) * flown);
        /* the turning circle's speed ratio is the settled flight's, and the same radius */
        {
            auvmpc_real circle = 0, ratio = 0;
            CHECK_STATUS(auvmpc_model_turning_circle(model, (auvmpc_real)speeds[k], &circle,
                                                     &ratio),
                         AUVMPC_STATUS_OK);
            CHECK(!(circle < radius) && !(circle > radius));
            CHECK_CLOSE(ratio, turn_speed / speeds[k],
                        (AUVMPC_USE_FLOAT ? 1e-3 : 1e-6) * turn_speed / speeds[k]);
            CHECK(ratio > AUVMPC_R(0.5) && ratio < AUVMPC_R(1.0)); /* a turn costs speed */
        }
        CHECK((double)radius < previous);
        previous = (double)radius;
    }
    CHECK_CLOSE(previous, 8.03, 0.05); /* 1.8 m/s, as the turning circle above (16.07 m) */
    /* the slowest speed that turns on 25 m, and its radius */
    CHECK_STATUS(auvmpc_model_min_steering_speed(model, AUVMPC_R(25.0), &speed), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_turning_radius(model, speed, &again), AUVMPC_STATUS_OK);
    CHECK_CLOSE(again, 25.0, 25.0 * (AUVMPC_USE_FLOAT ? 1e-3 : 1e-8));
    CHECK(speed > AUVMPC_R(0.6) && speed < AUVMPC_R(0.7));
    /* tighter than the fastest turn: no speed; the output untouched */
    again = AUVMPC_R(-7.0);
    CHECK_STATUS(auvmpc_model_min_steering_speed(model, AUVMPC_R(1.0), &again),
                 AUVMPC_STATUS_NO_SOLUTION);
    CHECK_CLOSE(again, -7.0, 0.0);
}

static void test_equal_rudders_do_not_steer(const auvmpc_model *model)
{
    auvmpc_real x[AUVMPC_NX] = {AUVMPC_R(3.0), AUVMPC_R(-2.0), AUVMPC_R(0.7), AUVMPC_R(1.7), 0, 0};
    auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(120.0), AUVMPC_R(0.2), AUVMPC_R(0.2)};
    auvmpc_real xd[AUVMPC_NX];
    CHECK_STATUS(auvmpc_model_controller_derivative(model, x, in, xd), AUVMPC_STATUS_OK);
    CHECK_CLOSE(xd[AUVMPC_V], 0.0, 1e-12);
    CHECK_CLOSE(xd[AUVMPC_R], 0.0, 1e-12);
}

static void test_current_is_relative(const auvmpc_model *model)
{
    /* Drifting with the current and no thrust: the water-relative velocity is zero, so the
     * vehicle keeps drifting (no force), and its ground velocity equals the current. */
    auvmpc_model_current c = {AUVMPC_R(0.5), AUVMPC_DEG2RAD(AUVMPC_R(30.0))};
    auvmpc_real psi = AUVMPC_DEG2RAD(AUVMPC_R(-40.0));
    auvmpc_real x[AUVMPC_NX], xd[AUVMPC_NX];
    auvmpc_real in[AUVMPC_NU] = {0, 0, 0};
    x[AUVMPC_X] = 0;
    x[AUVMPC_Y] = 0;
    x[AUVMPC_PSI] = psi;
    x[AUVMPC_U] = c.speed * AUVMPC_COS(c.direction - psi);
    x[AUVMPC_V] = c.speed * AUVMPC_SIN(c.direction - psi);
    x[AUVMPC_R] = 0;
    CHECK_STATUS(auvmpc_model_plant_derivative(model, x, in, &c, xd), AUVMPC_STATUS_OK);
    CHECK_CLOSE(xd[AUVMPC_X], c.speed * AUVMPC_COS(c.direction), 1e-5);
    CHECK_CLOSE(xd[AUVMPC_Y], c.speed * AUVMPC_SIN(c.direction), 1e-5);
    CHECK_CLOSE(xd[AUVMPC_U], 0.0, 1e-5);
    CHECK_CLOSE(xd[AUVMPC_V], 0.0, 1e-5);
    CHECK_CLOSE(xd[AUVMPC_R], 0.0, 1e-5);
}

/* Parameter sets refused by auvmpc_model_init, rule by rule, the model left unmarked. */
static void test_params_refused(void)
{
    auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model other;
    volatile auvmpc_real zero = 0;
    memset(&other, 0, sizeof other);
    p.m = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_model_init(&other, &p), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(other.magic == 0u);
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    p.Y_vdot = AUVMPC_R(2000.0); /* m - Y_vdot < 0 */
    CHECK_STATUS(auvmpc_model_init(&other, &p), AUVMPC_STATUS_NOT_POSITIVE_DEFINITE);
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    p.delta2_min = p.delta2_max;
    CHECK_STATUS(auvmpc_model_init(&other, &p), AUVMPC_STATUS_OUT_OF_DOMAIN);
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    p.C_L = zero / zero;
    CHECK_STATUS(auvmpc_model_init(&other, &p), AUVMPC_STATUS_NON_FINITE);
}

/* ---- cross-flow drag (model.h: Y_vv |v| v + Y_rr |r| r, N_vv |v| v + N_rr |r| r) ---------- */

/* The C-AUV#4 with cross-flow drag of the size of its linear damping's (-200 kg/m against
 * Y_v = -682 kg/s; the surrogate itself has none). */
static auvmpc_model cross_flow_model(void)
{
    auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model model;
    memset(&model, 0, sizeof model);
    p.Y_vv = AUVMPC_R(-200.0);
    p.Y_rr = AUVMPC_R(2.0);
    p.N_vv = AUVMPC_R(-5.0);
    p.N_rr = AUVMPC_R(-30.0);
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.cross_flow == 1);
    return model;
}

/* The plant with and without current against tests/c/model_reference.py: Fossen's matrix form
 * of the kinetics in 40-digit arithmetic, from the equations of model.h, not from this code.
 * Double agrees to a few eps (the acceptance figure is 1e-12 relative); float to a few of its
 * eps on the terms, which cancel to a tenth of their size in v_dot and r_dot. Prints the
 * worst relative error. */
static void check_reference(const auvmpc_model *model, const double still_water[AUVMPC_NX],
                            const double in_current[AUVMPC_NX], const char *what)
{
    const auvmpc_model_current current = {AUVMPC_R(0.4), AUVMPC_R(1.0)};
    const auvmpc_real x[AUVMPC_NX] = {AUVMPC_R(12.0), AUVMPC_R(-7.5), AUVMPC_R(0.3),
                                      AUVMPC_R(1.6),  AUVMPC_R(-0.25), AUVMPC_R(0.12)};
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(110.0), AUVMPC_R(0.1), AUVMPC_R(-0.05)};
    const double rel = AUVMPC_USE_FLOAT ? 1e-5 : 1e-12;
    auvmpc_real xd[AUVMPC_NX], xc[AUVMPC_NX];
    double worst = 0.0;
    int i;
    CHECK_STATUS(auvmpc_model_controller_derivative(model, x, in, xd), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_plant_derivative(model, x, in, &current, xc), AUVMPC_STATUS_OK);
    for (i = 0; i < AUVMPC_NX; ++i) {
        const double e1 = fabs((double)xd[i] - still_water[i]) / fabs(still_water[i]);
        const double e2 = fabs((double)xc[i] - in_current[i]) / fabs(in_current[i]);
        worst = e1 > worst ? e1 : worst;
        worst = e2 > worst ? e2 : worst;
        CHECK_CLOSE(xd[i], still_water[i], rel * fabs(still_water[i]));
        CHECK_CLOSE(xc[i], in_current[i], rel * fabs(in_current[i]));
    }
    printf("%s model against the 40-digit reference: %.2e relative at worst\n", what, worst);
}

static void test_cross_flow_reference(void)
{
    static const double still_water[AUVMPC_NX] = {
        1.6024184342663046, 2.3399820837674182e-1, 1.2e-1, -5.7017609841403384e-2,
        1.2612614337316058e-1, 2.1708288820807084e-2};
    static const double in_current[AUVMPC_NX] = {
        1.6024184342663046, 2.3399820837674182e-1, 1.2e-1, -4.1197701105926396e-2,
        3.0511131776025543e-1, 5.2192108743552942e-2};
    const auvmpc_model model = cross_flow_model();
    check_reference(&model, still_water, in_current, "cross-flow");
}

/* The analytic Jacobians with the cross-flow (and lift) terms against central differences, at
 * a point of each sign of v and r (|v| v is C^1: its derivative 2 |v| is continuous, so
 * central differences are second-order accurate away from v = 0 and r = 0; u v and u r are
 * smooth). */
static void check_velocity_jacobians(const auvmpc_model *model)
{
    static const double velocities[2][3] = {{1.6, -0.25, 0.12}, {1.2, 0.3, -0.2}};
    const double h = AUVMPC_USE_FLOAT ? 1e-2 : 1e-5;
    const double tol = AUVMPC_USE_FLOAT ? 2e-3 : 1e-7;
    int k, i, j;
    for (k = 0; k < 2; ++k) {
        auvmpc_real x[AUVMPC_NX] = {0, 0, AUVMPC_R(0.4), 0, 0, 0};
        auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(90.0), AUVMPC_R(0.15), AUVMPC_R(-0.1)};
        auvmpc_real dfdx[AUVMPC_NX * AUVMPC_NX], dfdu[AUVMPC_NX * AUVMPC_NU];
        for (i = 0; i < 3; ++i) {
            x[AUVMPC_U + i] = (auvmpc_real)velocities[k][i];
        }
        CHECK_STATUS(auvmpc_model_controller_jacobians(model, x, in, dfdx, dfdu),
                     AUVMPC_STATUS_OK);
        for (j = AUVMPC_U; j < AUVMPC_NX; ++j) { /* the velocity columns carry the new terms */
            auvmpc_real plus[AUVMPC_NX], minus[AUVMPC_NX], fp[AUVMPC_NX], fm[AUVMPC_NX];
            double step;
            memcpy(plus, x, sizeof plus);
            memcpy(minus, x, sizeof minus);
            plus[j] += (auvmpc_real)h;
            minus[j] -= (auvmpc_real)h;
            step = (double)plus[j] - (double)minus[j];
            CHECK_STATUS(auvmpc_model_controller_derivative(model, plus, in, fp),
                         AUVMPC_STATUS_OK);
            CHECK_STATUS(auvmpc_model_controller_derivative(model, minus, in, fm),
                         AUVMPC_STATUS_OK);
            for (i = AUVMPC_U; i < AUVMPC_NX; ++i) {
                const double fd = ((double)fp[i] - (double)fm[i]) / step;
                const double an = (double)dfdx[i * AUVMPC_NX + j];
                CHECK_CLOSE(an, fd, tol * (1.0 + fabs(fd)));
            }
        }
    }
}

static void test_cross_flow_jacobians(void)
{
    const auvmpc_model model = cross_flow_model();
    check_velocity_jacobians(&model);
}

/* The cross-flow coefficients' rules: Y_vv and N_rr dissipate (<= 0), the cross couplings
 * take any sign, each refusal names its field; all four zero (-0 too) leaves the terms off. */
static void test_cross_flow_params(void)
{
    auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_status_detail detail;
    auvmpc_model model;
    volatile auvmpc_real zero = 0;
    p.Y_vv = AUVMPC_R(1.0);
    CHECK_STATUS(auvmpc_model_params_validate(&p, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_MODEL_Y_VV && detail.rule == AUVMPC_RULE_NON_POSITIVE);
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    p.N_rr = AUVMPC_R(1.0);
    CHECK_STATUS(auvmpc_model_params_validate(&p, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_MODEL_N_RR && detail.rule == AUVMPC_RULE_NON_POSITIVE);
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    p.Y_rr = zero / zero;
    CHECK_STATUS(auvmpc_model_params_validate(&p, &detail), AUVMPC_STATUS_NON_FINITE);
    CHECK(detail.field == AUVMPC_FIELD_MODEL_Y_RR);
    p.Y_rr = AUVMPC_R(40.0);
    p.N_vv = AUVMPC_R(-1.0) / zero;
    CHECK_STATUS(auvmpc_model_params_validate(&p, &detail), AUVMPC_STATUS_NON_FINITE);
    CHECK(detail.field == AUVMPC_FIELD_MODEL_N_VV);
    p.N_vv = AUVMPC_R(15.0); /* cross couplings of either sign */
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.cross_flow == 1);
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.cross_flow == 0);
    p.Y_vv = -zero;
    p.N_rr = -zero;
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.cross_flow == 0);
}

/* The steady-turn Newton (its Jacobian is the VJP's, the added terms included) against the
 * turn flown with RK4 at cruise, hard over; returns the Newton radius. */
static double check_turn(const auvmpc_model *model, const auvmpc_model *plain, const char *what)
{
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real in[AUVMPC_NU], radius = 0, plain_radius = 0;
    double flown;
    int i;
    CHECK_STATUS(auvmpc_model_turning_radius(model, x[AUVMPC_U], &radius), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_turning_radius(plain, x[AUVMPC_U], &plain_radius),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, x[AUVMPC_U], &in[AUVMPC_FT]),
                 AUVMPC_STATUS_OK);
    in[AUVMPC_D2] = model->p.delta2_min;
    in[AUVMPC_D4] = model->p.delta4_max;
    for (i = 0; i < 3000; ++i) {
        CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, NULL, AUVMPC_R(0.1), x),
                     AUVMPC_STATUS_OK);
    }
    flown = sqrt((double)(x[AUVMPC_U] * x[AUVMPC_U] + x[AUVMPC_V] * x[AUVMPC_V])) /
            fabs((double)x[AUVMPC_R]);
    printf("%s turning radius at 1.8 m/s: Newton %.4f m, flown %.4f m (none: %.4f m)\n", what,
           (double)radius, flown, (double)plain_radius);
    CHECK_CLOSE(radius, flown, (AUVMPC_USE_FLOAT ? 1e-3 : 1e-6) * flown);
    return (double)radius - (double)plain_radius;
}

/* With cross-flow drag: the extra sway and yaw drag widen the turn. */
static void test_cross_flow_turn(const auvmpc_model *plain)
{
    const auvmpc_model model = cross_flow_model();
    CHECK(check_turn(&model, plain, "cross-flow") > 0.0);
}

/* ---- speed-proportional lift (model.h: Y_uv u v + Y_ur u r, N_uv u v + N_ur u r) ----------- */

/* The cross-flow model with lift terms of the size of the C-AUV#4's linear terms at 1.8 m/s
 * (Y_uv u -540 against Y_v -682, N_uv u 270 against N_v 266, Y_ur u 360 against Y_r 542,
 * N_ur u -1080 against N_r -1310), so that both sets of terms are on together. */
static auvmpc_model lift_model(int cross_flow)
{
    auvmpc_model model = cross_flow_model();
    auvmpc_model_params p = model.p;
    if (!cross_flow) {
        p.Y_vv = p.Y_rr = p.N_vv = p.N_rr = AUVMPC_R(0.0);
    }
    p.Y_uv = AUVMPC_R(-300.0);
    p.Y_ur = AUVMPC_R(200.0);
    p.N_uv = AUVMPC_R(150.0);
    p.N_ur = AUVMPC_R(-600.0);
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.lift == 1 && model.cross_flow == cross_flow);
    return model;
}

/* The plant with cross-flow and lift against tests/c/model_reference.py (its second case). */
static void test_lift_reference(void)
{
    static const double still_water[AUVMPC_NX] = {
        1.6024184342663046, 2.3399820837674182e-1, 1.2e-1, -5.7017609841403384e-2,
        2.4293694306255005e-1, -1.4407065933447631e-1};
    static const double in_current[AUVMPC_NX] = {
        1.6024184342663046, 2.3399820837674182e-1, 1.2e-1, -4.1197701105926396e-2,
        4.7335961431621578e-1, -1.2921795230879917e-1};
    const auvmpc_model model = lift_model(1);
    check_reference(&model, still_water, in_current, "cross-flow + lift");
}

/* The Jacobians with lift, with and without the cross-flow drag (the u column gets
 * Y_uv v + Y_ur r, which the cross-flow terms do not touch). */
static void test_lift_jacobians(void)
{
    const auvmpc_model both = lift_model(1);
    const auvmpc_model alone = lift_model(0);
    check_velocity_jacobians(&both);
    check_velocity_jacobians(&alone);
}

/* The lift coefficients' rules: finite, of either sign, each refusal naming its field; all
 * four zero (-0 too) leaves the terms off, and one alone turns them on. */
static void test_lift_params(void)
{
    static const int codes[4] = {AUVMPC_FIELD_MODEL_Y_UV, AUVMPC_FIELD_MODEL_Y_UR,
                                 AUVMPC_FIELD_MODEL_N_UV, AUVMPC_FIELD_MODEL_N_UR};
    auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_status_detail detail;
    auvmpc_model model;
    volatile auvmpc_real zero = 0;
    int k;
    for (k = 0; k < 4; ++k) {
        auvmpc_real *const field[4] = {&p.Y_uv, &p.Y_ur, &p.N_uv, &p.N_ur};
        p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
        *field[k] = k % 2 ? zero / zero : AUVMPC_R(1.0) / zero;
        CHECK_STATUS(auvmpc_model_params_validate(&p, &detail), AUVMPC_STATUS_NON_FINITE);
        CHECK(detail.field == codes[k]);
        *field[k] = k % 2 ? AUVMPC_R(-1e3) : AUVMPC_R(1e3); /* either sign */
        CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
        CHECK(model.lift == 1 && model.cross_flow == 0);
        *field[k] = -*field[k];
        CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
        CHECK(model.lift == 1);
    }
    p = (auvmpc_model_params)AUVMPC_C_AUV4_SURROGATE_PARAMS;
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.lift == 0);
    p.Y_uv = p.Y_ur = p.N_uv = p.N_ur = -zero;
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    CHECK(model.lift == 0);
}

/* The steady turn with cross-flow and lift (the Newton's Jacobian is the VJP's, whose u
 * column carries the lift's Y_uv v + Y_ur r): Newton against RK4. */
static void test_lift_turn(const auvmpc_model *plain)
{
    const auvmpc_model model = lift_model(1);
    const auvmpc_model alone = lift_model(0);
    (void)check_turn(&model, plain, "cross-flow + lift");
    (void)check_turn(&alone, plain, "lift");
}

static void test_propeller(const auvmpc_model *model)
{
    auvmpc_real n;
    CHECK_STATUS(auvmpc_model_propeller_speed(model, AUVMPC_R(127.7), &n), AUVMPC_STATUS_OK);
    /* n = sqrt(F / (rho K_T D^4)) */
    CHECK_CLOSE(n, sqrt(127.7 / (1025.0 * 0.18 * pow(0.32, 4))), 1e-4 * (double)n);
    CHECK_STATUS(auvmpc_model_propeller_speed(model, AUVMPC_R(-127.7), &n), AUVMPC_STATUS_OK);
    CHECK(n < 0);
}

int main(void)
{
    auvmpc_model model = fixture_model();
    test_steady_speeds(&model);
    test_turning_circle(&model);
    test_turning_radius(&model);
    test_equal_rudders_do_not_steer(&model);
    test_current_is_relative(&model);
    test_params_refused();
    test_propeller(&model);
    test_cross_flow_reference();
    test_cross_flow_jacobians();
    test_cross_flow_params();
    test_cross_flow_turn(&model);
    test_lift_reference();
    test_lift_jacobians();
    test_lift_params();
    test_lift_turn(&model);
    (void)CLOSE_REL;
    return check_report("test_model");
}
