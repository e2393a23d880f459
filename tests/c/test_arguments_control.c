/* Argument refusal, in one place with test_arguments_mission.c: for every public function of
 * model.h, gmres.h, cgmres.h and guidance.h, in the order of its header, the NULL pointers,
 * unknown values, non-finite and out-of-range arguments it refuses with the status its header
 * documents, and that a refused call leaves its outputs and objects untouched. (Objects that
 * their init never made, passed to every function: test_objects.c. The rules of each settings
 * struct, field by field with the detail: the module's own test file.) */
#include <string.h>

#include "auvmpc/auvmpc.h"
#include "check.h"
#include "fixture.h"

/* The solver is large: static, like the objects of the other tests. */
static auvmpc_cgmres solver;
static auvmpc_cgmres_work work;

/* ---- model.h ------------------------------------------------------------------------------ */

/* validate, init, check: NULL pointers. */
static void model_setup_arguments(const auvmpc_model *model)
{
    const auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model other;
    auvmpc_status_detail d;
    CHECK_STATUS(auvmpc_model_params_validate(NULL, &d), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_params_validate(&p, NULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_init(NULL, &p), AUVMPC_STATUS_INVALID_ARGUMENT);
    memset(&other, 0, sizeof other);
    CHECK_STATUS(auvmpc_model_init(&other, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(other.magic == 0u);
    CHECK_STATUS(auvmpc_model_check(model), AUVMPC_STATUS_OK);
}

/* The plant's derivative and RK4 step: an unmarked model, NULL pointers, a NaN state, an
 * infinite input and a negative step, each with nothing written. */
static void plant_arguments(const auvmpc_model *model)
{
    auvmpc_model other;
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(100.0), 0, 0};
    auvmpc_real out[AUVMPC_NX] = {AUVMPC_R(7.0), AUVMPC_R(7.0), AUVMPC_R(7.0),
                                  AUVMPC_R(7.0), AUVMPC_R(7.0), AUVMPC_R(7.0)};
    volatile auvmpc_real zero = 0;
    int i;
    memset(&other, 0, sizeof other);
    CHECK_STATUS(auvmpc_model_plant_derivative(&other, x, in, NULL, out),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_model_plant_derivative(NULL, x, in, NULL, out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_plant_derivative(model, NULL, in, NULL, out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    x[AUVMPC_V] = zero / zero;
    CHECK_STATUS(auvmpc_model_plant_derivative(model, x, in, NULL, out), AUVMPC_STATUS_NON_FINITE);
    x[AUVMPC_V] = 0;
    in[AUVMPC_FT] = AUVMPC_R(1.0) / zero;
    CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, NULL, AUVMPC_R(0.1), out),
                 AUVMPC_STATUS_NON_FINITE);
    in[AUVMPC_FT] = AUVMPC_R(100.0);
    CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, NULL, AUVMPC_R(-0.1), out),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    for (i = 0; i < AUVMPC_NX; ++i) {
        CHECK(out[i] > AUVMPC_R(6.9) && out[i] < AUVMPC_R(7.1)); /* nothing written */
    }
}

/* The controller's derivative and Jacobians, the propeller and the steady speeds: NULL
 * pointers and non-finite values, nothing written. (auvmpc_model_kinetics, _kinetics_vjp and
 * _surge_resistance are unchecked hot-path kernels: nothing to refuse.) */
static void controller_arguments(const auvmpc_model *model)
{
    const auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(100.0), 0, 0};
    auvmpc_real jx[AUVMPC_NX * AUVMPC_NX], jx_copy[AUVMPC_NX * AUVMPC_NX];
    auvmpc_real ju[AUVMPC_NX * AUVMPC_NU];
    auvmpc_real xd[AUVMPC_NX], value = AUVMPC_R(-7.0);
    memset(jx, 0x5a, sizeof jx);
    memcpy(jx_copy, jx, sizeof jx);
    CHECK_STATUS(auvmpc_model_controller_derivative(model, x, NULL, xd),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_controller_derivative(NULL, x, in, xd),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_controller_jacobians(model, x, in, jx, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_controller_jacobians(model, NULL, in, jx, ju),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(memcmp(jx, jx_copy, sizeof jx) == 0);
    CHECK_STATUS(auvmpc_model_propeller_speed(model, AUVMPC_R(100.0), NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_propeller_speed(model, (auvmpc_real)NAN, &value),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, AUVMPC_R(1.5), NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, (auvmpc_real)INFINITY, &value),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(NULL, AUVMPC_R(100.0), &value),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(model, (auvmpc_real)NAN, &value),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_CLOSE(value, -7.0, 0.0);
}

/* The turning radius and the slowest steering speed: out of range, non-finite, NULL; the
 * output untouched. */
static void turn_arguments(const auvmpc_model *model)
{
    auvmpc_real again = AUVMPC_R(-7.0);
    CHECK_STATUS(auvmpc_model_turning_radius(model, AUVMPC_R(0.0), &again),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_model_turning_radius(model, AUVMPC_R(200.0), &again),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_model_turning_radius(model, (auvmpc_real)NAN, &again),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_model_turning_radius(model, AUVMPC_R(1.0), NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_min_steering_speed(model, AUVMPC_R(-1.0), &again),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_model_min_steering_speed(model, (auvmpc_real)INFINITY, &again),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_model_min_steering_speed(NULL, AUVMPC_R(25.0), &again),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_CLOSE(again, -7.0, 0.0);
}

/* ---- gmres.h ------------------------------------------------------------------------------ */

static void identity(void *context, const auvmpc_real *v, auvmpc_real *out)
{
    (void)context;
    out[0] = v[0];
    out[1] = v[1];
}

/* Workspace, sizes, operator and vectors: INVALID_ARGUMENT; a NaN right-hand side, a NaN
 * guess or matrix: NON_FINITE; x untouched by every refusal. */
static void gmres_arguments(void)
{
    static auvmpc_gmres_workspace ws;
    const auvmpc_real a[4] = {AUVMPC_R(2.0), 0, 0, AUVMPC_R(3.0)};
    const auvmpc_real nan_a[4] = {AUVMPC_R(2.0), (auvmpc_real)NAN, 0, AUVMPC_R(3.0)};
    const auvmpc_real b[2] = {AUVMPC_R(1.0), AUVMPC_R(1.0)};
    const auvmpc_real nan_b[2] = {AUVMPC_R(1.0), (auvmpc_real)NAN};
    auvmpc_real x[2] = {AUVMPC_R(7.0), AUVMPC_R(7.0)}, nan_x[2] = {(auvmpc_real)NAN, 0};
    const int big = AUVMPC_GMRES_DIM_MAX + 1;
    CHECK_STATUS(auvmpc_gmres_solve(NULL, 2, identity, NULL, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 0, identity, NULL, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, big, identity, NULL, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, NULL, NULL, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, identity, NULL, NULL, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, identity, NULL, b, NULL, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, identity, NULL, b, x, 0, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, identity, NULL, b, x, AUVMPC_KMAX_MAX + 1, 0, NULL,
                                    NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, identity, NULL, nan_b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_gmres_solve(&ws, 2, identity, NULL, b, nan_x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_gmres_solve_dense(&ws, 2, NULL, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve_dense(&ws, big, a, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_gmres_solve_dense(&ws, 2, nan_a, b, x, 2, 0, NULL, NULL),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK(x[0] > AUVMPC_R(6.9) && x[0] < AUVMPC_R(7.1) && x[1] > AUVMPC_R(6.9) &&
          x[1] < AUVMPC_R(7.1));
    CHECK_STATUS(auvmpc_gmres_solve_dense(&ws, 2, a, b, x, 2, 0, NULL, NULL), AUVMPC_STATUS_OK);
    CHECK_CLOSE(x[0], 0.5, 1e-5);
}

/* ---- cgmres.h ----------------------------------------------------------------------------- */

/* settings_default, settings_validate, init, start: unknown preset, NULL pointers. */
static void solver_setup_arguments(const auvmpc_model *model)
{
    auvmpc_cgmres_settings set;
    auvmpc_status_detail d;
    auvmpc_cgmres_output out;
    const auvmpc_cgmres_reference ref = {AUVMPC_R(1.8), AUVMPC_R(0.5), AUVMPC_R(127.0)};
    const auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    CHECK_STATUS(auvmpc_cgmres_settings_default((auvmpc_preset)5, &set),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_settings_validate(NULL, &d), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_init(NULL, model, &set), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_init(&solver, model, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_init(&solver, model, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_start(&solver, 0, NULL, &ref, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_start(&solver, 0, x, NULL, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    /* (start's output may be NULL: the start-up is the work, the command comes from update) */
    CHECK_STATUS(auvmpc_cgmres_start(&solver, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_update(&solver, 0, x, &ref, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_update(&solver, 0, NULL, &ref, &out),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* Settings out of range, an update before the start, a NaN state or reference (the output and
 * the solution untouched), a NULL solver. */
static void solver_bad_input(const auvmpc_model *model)
{
    auvmpc_cgmres *s = &solver;
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_output out, before;
    auvmpc_cgmres_reference ref = {AUVMPC_R(1.8), AUVMPC_R(0.5), AUVMPC_R(127.0)};
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real u_before[3 * AUVMPC_N_MAX], u_after[3 * AUVMPC_N_MAX];
    volatile auvmpc_real zero = 0;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    set.zeta = AUVMPC_R(2.0) / set.sampling_time;
    CHECK_STATUS(auvmpc_cgmres_settings_validate(&set, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    set.zeta = AUVMPC_R(10.0);
    set.horizon_steps = AUVMPC_N_MAX + 1;
    CHECK_STATUS(auvmpc_cgmres_settings_validate(&set, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    set.horizon_steps = 25;
    set.weights.dummy[1] = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_cgmres_settings_validate(&set, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    set.weights.dummy[1] = AUVMPC_R(10.0);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
    /* Set up but without a solution yet: an update has nothing to continue from. */
    CHECK_STATUS(auvmpc_cgmres_update(s, 0, x, &ref, &out), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_cgmres_start(s, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_get_solution(s, u_before, NULL, NULL), AUVMPC_STATUS_OK);
    memset(&before, 0x5a, sizeof before);
    out = before;
    x[AUVMPC_R] = zero / zero;
    CHECK_STATUS(auvmpc_cgmres_update(s, AUVMPC_R(0.1), x, &ref, &out), AUVMPC_STATUS_NON_FINITE);
    CHECK(memcmp(&out, &before, sizeof out) == 0);
    x[AUVMPC_R] = 0;
    ref.heading = AUVMPC_R(1.0) / zero;
    CHECK_STATUS(auvmpc_cgmres_update(s, AUVMPC_R(0.1), x, &ref, &out), AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_cgmres_get_solution(s, u_after, NULL, NULL), AUVMPC_STATUS_OK);
    CHECK(memcmp(u_before, u_after, sizeof(auvmpc_real) * 75) == 0);
    CHECK_STATUS(auvmpc_cgmres_update(NULL, 0, x, &ref, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* auvmpc_cgmres_init refuses a model that never went through auvmpc_model_init, even with
 * valid parameters copied in, and leaves the solver as it was. */
static void solver_unchecked_model(const auvmpc_model *model)
{
    auvmpc_cgmres *s = &solver;
    static auvmpc_cgmres before;
    auvmpc_cgmres_settings set;
    auvmpc_model fake;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    memset(s, 0x5a, sizeof *s);
    memcpy(&before, s, sizeof before);
    memset(&fake, 0, sizeof fake);
    CHECK_STATUS(auvmpc_model_check(&fake), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_cgmres_init(s, &fake, &set), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK(memcmp(s, &before, sizeof before) == 0);
    fake.p = model->p; /* valid parameters, but no derived gains and no magic */
    CHECK_STATUS(auvmpc_cgmres_init(s, &fake, &set), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK(memcmp(s, &before, sizeof before) == 0);
    CHECK_STATUS(auvmpc_model_check(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_model_check(model), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
}

/* get_solution and set_solution: a NULL solver or inputs, inputs on or beyond their bounds, a
 * zero dummy, a negative multiplier, a NaN: the solution untouched; then a valid one taken.
 * optimality, cost and product without their work: INVALID_ARGUMENT. */
static void solver_solution_arguments(const auvmpc_model *model)
{
    static auvmpc_real u[3 * AUVMPC_N_MAX], w[3 * AUVMPC_N_MAX], mu[3 * AUVMPC_N_MAX];
    static auvmpc_real again[3 * AUVMPC_N_MAX], values[9 * AUVMPC_N_MAX];
    static auvmpc_real v[3 * AUVMPC_N_MAX], av[3 * AUVMPC_N_MAX];
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_output out;
    auvmpc_cgmres_reference ref = {AUVMPC_R(1.8), AUVMPC_R(0.5), AUVMPC_R(127.0)};
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real norm = 0, cost = 0, keep;
    auvmpc_cgmres *s = &solver;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_start(s, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_get_solution(NULL, u, w, mu), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_get_solution(s, u, w, mu), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_set_solution(NULL, u, w, mu), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_set_solution(s, NULL, w, mu), AUVMPC_STATUS_INVALID_ARGUMENT);
    keep = u[1];
    u[1] = model->p.delta2_max; /* on the bound: not strictly inside */
    CHECK_STATUS(auvmpc_cgmres_set_solution(s, u, NULL, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    u[1] = (auvmpc_real)NAN;
    CHECK_STATUS(auvmpc_cgmres_set_solution(s, u, NULL, NULL), AUVMPC_STATUS_NON_FINITE);
    u[1] = keep;
    keep = w[2];
    w[2] = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_cgmres_set_solution(s, u, w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    w[2] = keep;
    keep = mu[0];
    mu[0] = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_cgmres_set_solution(s, u, NULL, mu), AUVMPC_STATUS_OUT_OF_DOMAIN);
    mu[0] = keep;
    CHECK_STATUS(auvmpc_cgmres_get_solution(s, again, NULL, NULL), AUVMPC_STATUS_OK);
    CHECK(memcmp(u, again, sizeof(auvmpc_real) * 3 * (size_t)set.horizon_steps) == 0);
    CHECK_STATUS(auvmpc_cgmres_set_solution(s, u, w, mu), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_optimality(s, NULL, AUVMPC_R(0.2), x, &ref, values, &norm),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_cost(s, NULL, AUVMPC_R(0.2), x, &ref, &cost),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_product(s, NULL, AUVMPC_R(0.2), x, &ref, v, av),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_cgmres_cost(s, &work, AUVMPC_R(0.2), NULL, &ref, &cost),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* ---- guidance.h --------------------------------------------------------------------------- */

/* wrap_angle: NaN, infinity, NULL, nothing written; settings_default and _validate, the leg
 * geometry and the mission check: NULL pointers and a count out of range. */
static void guidance_arguments(void)
{
    auvmpc_real w = AUVMPC_R(9.0);
    volatile auvmpc_real zero = 0;
    auvmpc_guidance_settings s;
    auvmpc_guidance_leg leg;
    auvmpc_status_detail d;
    const auvmpc_guidance_waypoint *sq = fixture_square;
    CHECK_STATUS(auvmpc_guidance_wrap_angle(zero / zero, &w), AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_guidance_wrap_angle(AUVMPC_R(1.0) / zero, &w), AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_guidance_wrap_angle(AUVMPC_R(1.0), NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(w > AUVMPC_R(8.9)); /* nothing written */
    CHECK_STATUS(auvmpc_guidance_settings_default(&s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_settings_validate(NULL, &d), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_settings_validate(&s, NULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_leg_geometry(NULL, &sq[1], 0, 0, &leg),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_leg_geometry(&sq[0], &sq[1], 0, 0, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_leg_geometry(&sq[0], &sq[1], zero / zero, 0, &leg),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_guidance_mission_validate(NULL, 4, AUVMPC_R(25.0), &d),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_mission_validate(sq, 1, AUVMPC_R(25.0), &d),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_mission_validate(sq, 4, AUVMPC_R(25.0), NULL), AUVMPC_STATUS_OK);
}

/* active_leg: a NULL output, a non-finite position. */
static void manager_leg_arguments(void)
{
    const auvmpc_guidance_manager m = fixture_manager(fixture_square, 4);
    auvmpc_guidance_leg leg;
    CHECK_STATUS(auvmpc_guidance_manager_active_leg(&m, AUVMPC_R(10.0), 0, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_active_leg(&m, (auvmpc_real)NAN, 0, &leg),
                 AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_guidance_manager_check(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* auvmpc_guidance_manager_init: a count out of range, NULL pointers, a bad radius, times that
 * do not increase, a non-finite waypoint, waypoints too close: nothing written by any. */
static void manager_init_arguments(void)
{
    auvmpc_guidance_waypoint w[AUVMPC_WAYPOINTS_MAX + 1];
    auvmpc_guidance_manager m, before;
    volatile auvmpc_real zero = 0;
    int i;
    for (i = 0; i <= AUVMPC_WAYPOINTS_MAX; ++i) {
        w[i].x = (auvmpc_real)(100.0 * i);
        w[i].y = 0;
        w[i].t = (auvmpc_real)(60.0 * i);
    }
    memset(&m, 0xA5, sizeof m);
    before = m;
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 1, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, AUVMPC_WAYPOINTS_MAX + 1, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, NULL, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_init(NULL, w, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, AUVMPC_R(0.0)),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, zero / zero), AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, AUVMPC_R(100.0)), /* spacing = radius */
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    w[2].t = w[1].t; /* times must increase strictly */
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    w[2].t = AUVMPC_R(120.0);
    w[1].y = AUVMPC_R(1.0) / zero;
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_NON_FINITE);
    w[1].y = 0;
    w[2].x = AUVMPC_R(110.0); /* 10 m from wp1 */
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(memcmp(&m, &before, sizeof m) == 0); /* nothing written by any rejected call */
    w[2].x = AUVMPC_R(200.0);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, w, AUVMPC_WAYPOINTS_MAX, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK(m.count == AUVMPC_WAYPOINTS_MAX);
}

/* The manager's step, compute and arrival: each refused call leaves the manager, the output
 * and the reference as they were; then a valid call switches as it should. */
static void manager_step_arguments(void)
{
    auvmpc_guidance_settings s, bad;
    auvmpc_guidance_manager m = fixture_manager(fixture_square, 4), before, stray;
    auvmpc_guidance_output out, out_before;
    auvmpc_guidance_ref ref, ref_before;
    auvmpc_real x[AUVMPC_NX];
    volatile auvmpc_real zero = 0;
    int reached, missed;
    auvmpc_real t;
    CHECK_STATUS(auvmpc_guidance_settings_default(&s), AUVMPC_STATUS_OK);
    memset(&out, 0x5A, sizeof out);
    memset(&ref, 0x5A, sizeof ref);
    out_before = out;
    ref_before = ref;
    before = m;
    memset(&stray, 0, sizeof stray);
    /* A position inside wp1's circle: any accepted call would switch. */
    fixture_set_state(x, 190.0, 0.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&stray, &s, 0, x, &out), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_guidance_manager_step(NULL, &s, 0, x, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, NULL, 0, x, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, 0, NULL, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, 0, x, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, zero / zero, x, &out), AUVMPC_STATUS_NON_FINITE);
    x[AUVMPC_V] = zero / zero;
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, 0, x, &out), AUVMPC_STATUS_NON_FINITE);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &fixture_square[0], &fixture_square[1], x, &ref),
                 AUVMPC_STATUS_NON_FINITE);
    x[AUVMPC_V] = 0;
    x[AUVMPC_PSI] = AUVMPC_R(1.0) / zero;
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, 0, x, &out), AUVMPC_STATUS_NON_FINITE);
    x[AUVMPC_PSI] = 0;
    x[AUVMPC_X] = AUVMPC_R(1.0e20); /* finite but absurd */
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, 0, x, &out), AUVMPC_STATUS_OUT_OF_DOMAIN);
    x[AUVMPC_X] = AUVMPC_R(190.0);
    bad = s;
    bad.lookahead = 0;
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &bad, 0, x, &out), AUVMPC_STATUS_OUT_OF_DOMAIN);
    bad.lookahead = zero / zero;
    CHECK_STATUS(auvmpc_guidance_compute(&bad, &fixture_square[0], &fixture_square[1], x, &ref),
                 AUVMPC_STATUS_NON_FINITE);
    bad = s;
    bad.min_speed = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &bad, 0, x, &out), AUVMPC_STATUS_OUT_OF_DOMAIN);
    bad = s;
    bad.law = (auvmpc_guidance_law)7;
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &bad, 0, x, &out), AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &fixture_square[0], &fixture_square[0], x, &ref),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_guidance_compute(&s, NULL, &fixture_square[0], x, &ref),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(memcmp(&m, &before, sizeof m) == 0);
    CHECK(memcmp(&out, &out_before, sizeof out) == 0);
    CHECK(memcmp(&ref, &ref_before, sizeof ref) == 0);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, 4, &reached, &t, &missed),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, -1, &reached, &t, &missed),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&stray, 0, &reached, &t, &missed),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_guidance_manager_check(&m), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_manager_check(&stray), AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_guidance_settings_default(NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
    /* The valid call after all that switches as it should. */
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(95.0), x, &out), AUVMPC_STATUS_OK);
    CHECK(out.switched && out.active == 2);
}

int main(void)
{
    const auvmpc_model model = fixture_model();
    model_setup_arguments(&model);
    plant_arguments(&model);
    controller_arguments(&model);
    turn_arguments(&model);
    gmres_arguments();
    solver_setup_arguments(&model);
    solver_bad_input(&model);
    solver_unchecked_model(&model);
    solver_solution_arguments(&model);
    guidance_arguments();
    manager_init_arguments();
    manager_step_arguments();
    manager_leg_arguments();
    return check_report("test_arguments_control");
}
