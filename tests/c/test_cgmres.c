/* C/GMRES solver: start-up, closed-loop heading step, bounds, the settings rules, inspection
 * that leaves the solver as it was, and the rudder rate term (gradient against finite
 * differences, the previous command at the first stage). (Bad input, unchecked models and the
 * other argument refusals: test_arguments_control.c.) */
#include <string.h>

#include "auvmpc/cgmres.h"
#include "check.h"
#include "fixture.h"

/* The solver workspace is large: keep it out of the stack of main. */
static auvmpc_cgmres solver_storage;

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
        if (!fixture_in_bounds(model, out.inputs)) {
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

/* One broken setting per case (plus one with two): the status and the detail validate reports. */
typedef struct rule_case {
    int field, rule, index;
    auvmpc_status status;
    double low, high;
} rule_case;

static void break_setting(auvmpc_cgmres_settings *s, int which, auvmpc_real nan)
{
    switch (which) {
    case 0: s->weights.terminal[1] = AUVMPC_R(-1.0); break;
    case 1: s->weights.terminal[2] = nan; break;
    case 2: s->weights.stage[0] = AUVMPC_R(-1.0); break;
    case 3: s->weights.thrust = AUVMPC_R(-1.0); break;
    case 4: s->weights.rudder[1] = AUVMPC_R(-1.0); break;
    case 5: s->weights.dummy[2] = AUVMPC_R(0.0); break;
    case 6: s->horizon = AUVMPC_R(0.0); break;
    case 7: s->horizon = nan; break;
    case 8: s->horizon_steps = 0; break;
    case 9: s->horizon_steps = AUVMPC_N_MAX + 1; break;
    case 10: s->sampling_time = AUVMPC_R(-0.1); break;
    case 11: s->zeta = AUVMPC_R(20.0); break; /* zeta dt = 2 */
    case 12: s->zeta = AUVMPC_R(0.0); break;
    case 13: s->zeta = nan; break;
    case 14: s->horizon_growth = AUVMPC_R(-1.0); break;
    case 15: s->kmax = 0; break;
    case 16: s->kmax = AUVMPC_KMAX_MAX + 1; break;
    case 17: s->gmres_tolerance = AUVMPC_R(-1.0); break;
    case 18: s->newton_iterations = 101; break;
    case 19: s->newton_restarts = 0; break;
    case 20: s->newton_tolerance = AUVMPC_R(0.0); break;
    case 21: s->divergence_residual = AUVMPC_R(-1.0); break;
    case 22: s->divergence_updates = 0; break;
    case 23: s->weights.rudder_rate[1] = AUVMPC_R(-1.0); break;
    case 24: s->weights.rudder_rate[0] = nan; break;
    default: s->kmax = 0; s->horizon_steps = 0; break; /* the first in declaration order */
    }
}

static void test_settings_rules(void)
{
#define OOD AUVMPC_STATUS_OUT_OF_DOMAIN
#define NF AUVMPC_STATUS_NON_FINITE
#define F(name) AUVMPC_FIELD_CGMRES_##name
#define R(name) AUVMPC_RULE_##name
    static const rule_case cases[] = {
        {F(TERMINAL_WEIGHT), R(NON_NEGATIVE), 1, OOD, 0, 0},
        {F(TERMINAL_WEIGHT), R(FINITE), 2, NF, 0, 0},
        {F(STAGE_WEIGHT), R(NON_NEGATIVE), 0, OOD, 0, 0},
        {F(THRUST_WEIGHT), R(NON_NEGATIVE), -1, OOD, 0, 0},
        {F(RUDDER_WEIGHT), R(NON_NEGATIVE), 1, OOD, 0, 0},
        {F(DUMMY_WEIGHT), R(POSITIVE), 2, OOD, 0, 0},
        {F(HORIZON), R(POSITIVE), -1, OOD, 0, 0},
        {F(HORIZON), R(FINITE), -1, NF, 0, 0},
        {F(HORIZON_STEPS), R(CLOSED_RANGE), -1, OOD, 1, AUVMPC_N_MAX},
        {F(HORIZON_STEPS), R(CLOSED_RANGE), -1, OOD, 1, AUVMPC_N_MAX},
        {F(SAMPLING_TIME), R(POSITIVE), -1, OOD, 0, 0},
        {F(ZETA), R(OPEN_RANGE), -1, OOD, 0, 20},
        {F(ZETA), R(OPEN_RANGE), -1, OOD, 0, 20},
        {F(ZETA), R(FINITE), -1, NF, 0, 0},
        {F(HORIZON_GROWTH), R(NON_NEGATIVE), -1, OOD, 0, 0},
        {F(KMAX), R(CLOSED_RANGE), -1, OOD, 1, AUVMPC_KMAX_MAX},
        {F(KMAX), R(CLOSED_RANGE), -1, OOD, 1, AUVMPC_KMAX_MAX},
        {F(GMRES_TOLERANCE), R(NON_NEGATIVE), -1, OOD, 0, 0},
        {F(NEWTON_ITERATIONS), R(CLOSED_RANGE), -1, OOD, 1, 100},
        {F(NEWTON_RESTARTS), R(CLOSED_RANGE), -1, OOD, 1, 100},
        {F(NEWTON_TOLERANCE), R(POSITIVE), -1, OOD, 0, 0},
        {F(DIVERGENCE_RESIDUAL), R(POSITIVE), -1, OOD, 0, 0},
        {F(DIVERGENCE_UPDATES), R(POSITIVE), -1, OOD, 0, 0},
        {F(RUDDER_RATE_WEIGHT), R(NON_NEGATIVE), 1, OOD, 0, 0},
        {F(RUDDER_RATE_WEIGHT), R(FINITE), 0, NF, 0, 0},
        {F(HORIZON_STEPS), R(CLOSED_RANGE), -1, OOD, 1, AUVMPC_N_MAX},
    };
#undef OOD
#undef NF
#undef F
#undef R
    volatile auvmpc_real zero = 0;
    const auvmpc_real nan = zero / zero;
    auvmpc_cgmres_settings good, bad;
    auvmpc_status_detail d;
    int i;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &good), AUVMPC_STATUS_OK);
    memset(&d, 0x5a, sizeof d);
    CHECK_STATUS(auvmpc_cgmres_settings_validate(&good, &d), AUVMPC_STATUS_OK);
    CHECK(d.field == AUVMPC_FIELD_NONE && d.rule == AUVMPC_RULE_NONE && d.index == -1);
    for (i = 0; i < (int)(sizeof cases / sizeof cases[0]); ++i) {
        const rule_case *c = &cases[i];
        bad = good;
        break_setting(&bad, i, nan);
        memset(&d, 0x5a, sizeof d);
        CHECK_STATUS(auvmpc_cgmres_settings_validate(&bad, &d), c->status);
        CHECK_STATUS(auvmpc_cgmres_settings_validate(&bad, NULL), c->status);
        if (d.field != c->field || d.rule != c->rule || d.index != c->index) {
            printf("case %d: field %s rule \"%s\" index %d\n", i,
                   auvmpc_status_field_name(d.field), auvmpc_status_rule_text(d.rule), d.index);
        }
        CHECK(d.field == c->field);
        CHECK(d.rule == c->rule);
        CHECK(d.index == c->index);
        CHECK_CLOSE(d.low, c->low, 1.0e-4);
        CHECK_CLOSE(d.high, c->high, 1.0e-4);
    }
}

/* optimality, cost and product read the solver and write only the caller's work. */
static void test_inspection_is_const(const auvmpc_model *model)
{
    auvmpc_cgmres *s = &solver_storage;
    static auvmpc_cgmres before;
    static auvmpc_cgmres_work work;
    static auvmpc_real values[9 * AUVMPC_N_MAX], v[3 * AUVMPC_N_MAX], av[3 * AUVMPC_N_MAX];
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_output out;
    auvmpc_cgmres_reference ref = {AUVMPC_R(1.8), AUVMPC_R(0.5), AUVMPC_R(127.0)};
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real norm = 0, cost = 0;
    int k;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_start(s, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    CHECK(out.status == (int)AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_update(s, AUVMPC_R(0.1), x, &ref, &out), AUVMPC_STATUS_OK);
    for (k = 0; k < 3 * set.horizon_steps; ++k) {
        v[k] = AUVMPC_R(0.01) * (auvmpc_real)(k % 7);
    }
    memcpy(&before, s, sizeof before);
    ref.heading = AUVMPC_R(0.7);
    CHECK_STATUS(auvmpc_cgmres_optimality(s, &work, AUVMPC_R(0.2), x, &ref, values, &norm),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_cost(s, &work, AUVMPC_R(0.2), x, &ref, &cost), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_product(s, &work, AUVMPC_R(0.2), x, &ref, v, av),
                 AUVMPC_STATUS_OK);
    CHECK(memcmp(s, &before, sizeof before) == 0);
    CHECK(norm > AUVMPC_R(0.0) && AUVMPC_ISFINITE(cost)); /* the dummy terms may make J < 0 */
}

/* The gradient rows G of the stationarity (F_u minus its constraint term 2 a mu~ uh) are
 * dJ/duh / dt scaled by 1 / s_j: checked against central differences of auvmpc_cgmres_cost
 * with the rudder rate term on (R_rate 0.5 and 0.8). Then the previous command: moving
 * solution.last_inputs changes the cost by the first stage's rate term alone and, of the
 * gradient, the first stage's rudder rows alone, by s_j^-1 h_j R_rate / dt_p^2 times the move. */
static void test_rate_term_gradient(const auvmpc_model *model)
{
    auvmpc_cgmres *s = &solver_storage;
    static auvmpc_cgmres_work work;
    static auvmpc_real values[9 * AUVMPC_N_MAX], moved[9 * AUVMPC_N_MAX];
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_output out;
    auvmpc_cgmres_reference ref = {AUVMPC_R(1.8), AUVMPC_R(0.4), AUVMPC_R(127.0)};
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.7), AUVMPC_R(0.05), AUVMPC_R(-0.02)};
    auvmpc_real norm = 0, c0 = 0, c1 = 0, cp = 0, cm = 0;
    const double eps = AUVMPC_USE_FLOAT ? 1.0e-2 : 1.0e-5;
    const double rel = AUVMPC_USE_FLOAT ? 1.0e-2 : 1.0e-7;
    double dt, dtp, worst = 0.0, largest = 0.0, expected = 0.0;
    static double sweep[3 * AUVMPC_N_MAX], differences[3 * AUVMPC_N_MAX];
    int k, n;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    CHECK(!(set.weights.rudder_rate[0] > 0) && !(set.weights.rudder_rate[0] < 0) &&
          !(set.weights.rudder_rate[1] > 0) && !(set.weights.rudder_rate[1] < 0));
    set.weights.rudder_rate[0] = AUVMPC_R(0.5);
    set.weights.rudder_rate[1] = AUVMPC_R(0.8);
    /* small dummy weights: the dummy terms (with r = 10, -r h w sums to about -5,000 for the
     * thrust) would leave the cost's rounding larger than the differences in float */
    set.weights.dummy[0] = AUVMPC_R(0.01);
    set.weights.dummy[1] = AUVMPC_R(0.01);
    set.weights.dummy[2] = AUVMPC_R(0.01);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
    s->solution.last_inputs[1] = AUVMPC_R(0.05); /* rudders somewhere off the centre */
    s->solution.last_inputs[2] = AUVMPC_R(-0.03);
    CHECK_STATUS(auvmpc_cgmres_start(s, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    /* a point off the optimum, so that every gradient row is nonzero */
    CHECK_STATUS(auvmpc_cgmres_update(s, AUVMPC_R(0.0), x, &ref, &out), AUVMPC_STATUS_OK);
    ref.heading = AUVMPC_R(0.9);
    s->solution.last_inputs[1] = AUVMPC_R(-0.1);
    s->solution.last_inputs[2] = AUVMPC_R(0.12);
    n = 3 * set.horizon_steps;
    dt = (double)set.horizon / set.horizon_steps;
    dtp = dt;
    CHECK_STATUS(auvmpc_cgmres_optimality(s, &work, 0, x, &ref, values, &norm), AUVMPC_STATUS_OK);
    for (k = 0; k < n; ++k) {
        const int i = k / 3, j = k % 3;
        const auvmpc_real keep = s->solution.u[k];
        const double g = (double)values[9 * i + j] - 2.0 * (double)s->scaling.barrier[j] *
                                                         (double)s->solution.mu[k] *
                                                         (double)keep;
        double fd;
        s->solution.u[k] = keep + (auvmpc_real)eps;
        CHECK_STATUS(auvmpc_cgmres_cost(s, &work, 0, x, &ref, &cp), AUVMPC_STATUS_OK);
        s->solution.u[k] = keep - (auvmpc_real)eps;
        CHECK_STATUS(auvmpc_cgmres_cost(s, &work, 0, x, &ref, &cm), AUVMPC_STATUS_OK);
        s->solution.u[k] = keep;
        fd = ((double)cp - (double)cm) / (2.0 * eps) * (double)s->scaling.row_scale[j] / dt;
        sweep[k] = g;
        differences[k] = fd;
        largest = fabs(g) > largest ? fabs(g) : largest;
    }
    /* errors relative to the largest row: the cost's rounding over 2 eps is absolute */
    for (k = 0; k < n; ++k) {
        const double err = fabs(differences[k] - sweep[k]) / largest;
        worst = err > worst ? err : worst;
        if (err > rel) {
            printf("gradient row %d (stage %d, input %d): sweep %.9g, differences %.9g\n", k,
                   k / 3, k % 3, sweep[k], differences[k]);
        }
    }
    printf("rate term: worst gradient error %.3g of the largest row (%.3g) over %d rows\n",
           worst, largest, n);
    CHECK(worst <= rel);
    /* the previous command, honoured at the first stage only */
    CHECK_STATUS(auvmpc_cgmres_cost(s, &work, 0, x, &ref, &c0), AUVMPC_STATUS_OK);
    s->solution.last_inputs[1] = AUVMPC_R(0.2);
    s->solution.last_inputs[2] = AUVMPC_R(-0.15);
    CHECK_STATUS(auvmpc_cgmres_cost(s, &work, 0, x, &ref, &c1), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_optimality(s, &work, 0, x, &ref, moved, &norm), AUVMPC_STATUS_OK);
    {
        const double d2 = (double)s->scaling.centre[1] +
                          (double)s->scaling.half_range[1] * (double)s->solution.u[1];
        const double d4 = (double)s->scaling.centre[2] +
                          (double)s->scaling.half_range[2] * (double)s->solution.u[2];
        const double r2 = (double)set.weights.rudder_rate[0] / (dtp * dtp);
        const double r4 = (double)set.weights.rudder_rate[1] / (dtp * dtp);
        expected = 0.5 * dt * (r2 * ((d2 - 0.2) * (d2 - 0.2) - (d2 + 0.1) * (d2 + 0.1)) +
                               r4 * ((d4 + 0.15) * (d4 + 0.15) - (d4 - 0.12) * (d4 - 0.12)));
        CHECK_CLOSE((double)c1 - (double)c0, expected,
                    (AUVMPC_USE_FLOAT ? 1.0e-5 : 1.0e-12) * (fabs((double)c0) + 1.0) * 50.0);
        /* d G_0,j / d prev_j = -s_j^-1 h_j R_rate,j / dt_p^2 */
        CHECK_CLOSE((double)moved[1] - (double)values[1],
                    -(double)s->scaling.row_scale[1] * (double)s->scaling.half_range[1] * r2 *
                        (0.2 + 0.1),
                    AUVMPC_USE_FLOAT ? 1.0e-4 : 1.0e-12);
        CHECK_CLOSE((double)moved[2] - (double)values[2],
                    -(double)s->scaling.row_scale[2] * (double)s->scaling.half_range[2] * r4 *
                        (-0.15 - 0.12),
                    AUVMPC_USE_FLOAT ? 1.0e-4 : 1.0e-12);
    }
    CHECK(memcmp(&moved[0], &values[0], sizeof moved[0]) == 0); /* no rate term on F_T */
    for (k = 3; k < 9 * set.horizon_steps; ++k) {
        /* the first stage's other rows, and every later stage: bit for bit */
        CHECK(memcmp(&moved[k], &values[k], sizeof moved[k]) == 0);
    }
    /* the term is counted in the row scale: s_j = (R_j + 2 R_rate,j / dt_p^2) h_j^2 + r_j h_j */
    for (k = 1; k < 3; ++k) {
        const double h = (double)s->scaling.half_range[k];
        const double sj = ((double)set.weights.rudder[k - 1] +
                           2.0 * (double)set.weights.rudder_rate[k - 1] / (dtp * dtp)) *
                              h * h +
                          (double)set.weights.dummy[k] * h;
        CHECK_CLOSE(1.0 / (double)s->scaling.row_scale[k], sj, sj * 1.0e-5);
    }
}

/* Closed loop, 90 deg heading step at cruise from centred rudders (the rudders' position
 * before start-up, as init leaves solution.last_inputs): the rudder rate weight lowers the
 * largest commanded rudder rate, the first jump included, and the continuation keeps the
 * residual small (the previous command moves along its own rate at the shifted point). */
static double step_rate(const auvmpc_model *model, auvmpc_real weight, double *max_residual)
{
    auvmpc_cgmres *s = &solver_storage;
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_output out;
    auvmpc_cgmres_reference ref = {AUVMPC_R(1.8), AUVMPC_R(1.5707963), AUVMPC_R(0.0)};
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    double last = 0.0, fastest = 0.0;
    int k;
    CHECK_STATUS(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &set), AUVMPC_STATUS_OK);
    set.weights.rudder_rate[0] = weight;
    set.weights.rudder_rate[1] = weight;
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, ref.surge_speed, &ref.thrust),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_init(s, model, &set), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_cgmres_start(s, 0, x, &ref, &out), AUVMPC_STATUS_OK);
    *max_residual = 0.0;
    for (k = 0; k < 600; ++k) {
        const auvmpc_status st =
            auvmpc_cgmres_update(s, (auvmpc_real)k * set.sampling_time, x, &ref, &out);
        CHECK(st == AUVMPC_STATUS_OK || st == AUVMPC_STATUS_SATURATED);
        if (k > 0 && (double)out.residual_before > *max_residual) {
            *max_residual = (double)out.residual_before;
        }
        if (fabs((double)out.inputs[1] - last) > fastest) {
            fastest = fabs((double)out.inputs[1] - last);
        }
        last = (double)out.inputs[1];
        CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, out.inputs, NULL, set.sampling_time, x),
                     AUVMPC_STATUS_OK);
    }
    CHECK_CLOSE((double)x[AUVMPC_PSI], 1.5707963, 0.02);
    return fastest / (double)set.sampling_time * 57.29577951308232;
}

static void test_rate_term_closed_loop(const auvmpc_model *model)
{
    double res0 = 0.0, res1 = 0.0;
    const double fast0 = step_rate(model, AUVMPC_R(0.0), &res0);
    const double fast1 = step_rate(model, AUVMPC_R(1.0), &res1);
    printf("90 deg step: largest rudder rate %.2f deg/s (R_rate 0), %.2f deg/s (R_rate 1); "
           "max residual %.3g, %.3g\n", fast0, fast1, res0, res1);
    CHECK(fast1 < 0.7 * fast0); /* 97.7 and 61.9 deg/s: the first command, from rest */
    CHECK(res0 < 0.01 && res1 < 0.1);
}

int main(void)
{
    auvmpc_model model = fixture_model();
    test_heading_step(&model, 90.0);
    test_heading_step(&model, -90.0);
    test_heading_step(&model, 179.0);
    test_settings_rules();
    test_inspection_is_const(&model);
    test_rate_term_gradient(&model);
    test_rate_term_closed_loop(&model);
    return check_report("test_cgmres");
}
