/* C/GMRES solver: start-up, closed-loop heading step, bounds, bad input. */
#include <string.h>

#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/cgmres.h"
#include "check.h"

static auvmpc_model make_model(void)
{
    auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model model;
    CHECK_STATUS(auvmpc_model_init(&model, &p), AUVMPC_STATUS_OK);
    return model;
}

/* The solver workspace is large: keep it out of the stack of main. */
static auvmpc_cgmres solver_storage;

static int inside_bounds(const auvmpc_model *m, const auvmpc_real in[3])
{
    return in[0] >= m->p.F_T_min && in[0] <= m->p.F_T_max && in[1] >= m->p.delta2_min &&
           in[1] <= m->p.delta2_max && in[2] >= m->p.delta4_min && in[2] <= m->p.delta4_max;
}

/* 90 deg heading step at cruise speed: short way, little overshoot, small residual. */
static void test_heading_step(const auvmpc_model *model, double target_deg)
{
    auvmpc_cgmres *s = &solver_storage;
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_output out;
    auvmpc_cgmres_reference ref;
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    double max_overshoot = 0.0, max_residual = 0.0, psi_deg = 0.0, min_heading = 0.0;
    int k, bad_status = 0, out_of_bounds = 0;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
    ref.surge_speed = AUVMPC_R(1.8);
    ref.heading = (auvmpc_real)(target_deg * 3.14159265358979 / 180.0);
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, ref.surge_speed, &ref.thrust),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_start(s, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    printf("init: residual %.3g, evaluations %d, first command %.2f N %.2f %.2f deg\n",
           (double)out.residual_before, out.f_evaluations, (double)out.inputs[0],
           (double)out.inputs[1] * 57.2958, (double)out.inputs[2] * 57.2958);
    for (k = 0; k < 600; ++k) {
        const auvmpc_real t = (auvmpc_real)k * set.sampling_time;
        auvmpc_status st = auvmpc_cgmres_update(s, t, x, &ref, &out);
        if (st != AUVMPC_STATUS_OK && st != AUVMPC_STATUS_SATURATED) {
            ++bad_status;
        }
        if (!inside_bounds(model, out.inputs)) {
            ++out_of_bounds;
        }
        CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, out.inputs, NULL, set.sampling_time, x),
                     AUVMPC_STATUS_OK);
        psi_deg = (double)x[AUVMPC_PSI] * 57.29577951308232;
        if (target_deg > 0 && psi_deg - target_deg > max_overshoot) {
            max_overshoot = psi_deg - target_deg;
        }
        if (target_deg < 0 && target_deg - psi_deg > max_overshoot) {
            max_overshoot = target_deg - psi_deg;
        }
        if (psi_deg * (target_deg > 0 ? 1.0 : -1.0) < min_heading) {
            min_heading = psi_deg * (target_deg > 0 ? 1.0 : -1.0);
        }
        if (k > 0 && (double)out.residual_before > max_residual) {
            max_residual = (double)out.residual_before;
        }
        if (k < 40 && (k % 5 == 0)) {
            printf("t %.1f psi %.2f deg u %.3f  F %.2f d2 %.2f d4 %.2f  res %.2e -> %.2e gm %.2e\n",
                   (double)t, psi_deg, (double)x[AUVMPC_U], (double)out.inputs[0],
                   (double)out.inputs[1] * 57.2958, (double)out.inputs[2] * 57.2958,
                   (double)out.residual_before, (double)out.residual_after,
                   (double)out.gmres_residual);
        }
    }
    printf("step %.0f deg: final heading %.3f deg, overshoot %.3f deg, wrong-way %.3f deg, "
           "max residual %.3g, evaluations/update %d\n",
           target_deg, psi_deg, max_overshoot, min_heading, max_residual, out.f_evaluations);
    CHECK(bad_status == 0);
    CHECK(out_of_bounds == 0);
    CHECK_CLOSE(psi_deg, target_deg, 1.0);
    CHECK(max_overshoot < 5.0);
    CHECK(min_heading > -1.0); /* never turned the long way */
}

static void test_rejects_bad_input(const auvmpc_model *model)
{
    auvmpc_cgmres *s = &solver_storage;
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

int main(void)
{
    auvmpc_model model = make_model();
    test_heading_step(&model, 90.0);
    test_heading_step(&model, -90.0);
    test_heading_step(&model, 179.0);
    test_rejects_bad_input(&model);
    return check_report("test_cgmres");
}
