/* Settings are the caller's: after a whole mission the autopilot's and the solver's settings
 * read back byte for byte what the caller passed (what adapts lives in their state), and a
 * change in flight goes through auvmpc_*_update_settings, which validates like init, refuses
 * the fields that cannot change, and changes nothing when it refuses. */
#include <string.h>

#include "auvmpc/auvmpc.h"
#include "check.h"
#include "fixture.h"

static auvmpc_autopilot autopilot, twin, before;

static auvmpc_autopilot_settings preset(auvmpc_preset which, auvmpc_guidance_law law)
{
    auvmpc_autopilot_settings s;
    memset(&s, 0, sizeof s); /* defined padding, so that memcmp compares the values */
    fixture_table2_settings(which, law, &s);
    return s;
}

/* The plant of a simple closed loop (no world): the controller's model in the Table 2
 * current, one RK4 step per control period. */
static void advance(const auvmpc_model *model, const auvmpc_real u[AUVMPC_NU],
                    auvmpc_real x[AUVMPC_NX])
{
    auvmpc_model_current c;
    c.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    c.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, u, &c, AUVMPC_R(0.1), x),
                 AUVMPC_STATUS_OK);
}

static void measurement_of(const auvmpc_real x[AUVMPC_NX], auvmpc_autopilot_measurement *m)
{
    memset(m, 0, sizeof *m);
    memcpy(m->state, x, sizeof m->state);
}

/* Flies Table 2 to its end with @p settings; every @p every steps (0: never) the twin gets an
 * update_settings with the same values. The two must fly bit for bit alike, and both keep the
 * caller's settings. */
static void fly(auvmpc_preset which, auvmpc_guidance_law law, int every)
{
    const auvmpc_autopilot_settings given = preset(which, law);
    const auvmpc_autopilot_settings copy = given;
    const auvmpc_model model = fixture_model();
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    const int count = FIXTURE_TABLE2_COUNT;
    const int steps = (int)(fixture_table2[count - 1].t / AUVMPC_R(0.1)) + 1200;
    auvmpc_real x[AUVMPC_NX], y[AUVMPC_NX];
    int k, same = 1, complete = 0;
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, &model, &given, fixture_table2, count),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_init(&twin, &model, &given, fixture_table2, count),
                 AUVMPC_STATUS_OK);
    memcpy(x, x0, sizeof x);
    memcpy(y, x0, sizeof y);
    for (k = 0; k < steps && !complete; ++k) {
        const auvmpc_real t = (auvmpc_real)k * AUVMPC_R(0.1);
        auvmpc_autopilot_measurement m, n;
        auvmpc_autopilot_output a, b;
        measurement_of(x, &m);
        measurement_of(y, &n);
        if (every > 0 && k % every == every - 1) {
            CHECK_STATUS(auvmpc_autopilot_update_settings(&twin, &given, NULL), AUVMPC_STATUS_OK);
        }
        (void)auvmpc_autopilot_step(&autopilot, t, &m, &a);
        (void)auvmpc_autopilot_step(&twin, t, &n, &b);
        same = same && memcmp(a.inputs, b.inputs, sizeof a.inputs) == 0 &&
               memcmp(&a.psi_d, &b.psi_d, sizeof a.psi_d) == 0;
        complete = a.complete;
        advance(&model, a.inputs, x);
        advance(&model, b.inputs, y);
    }
    CHECK(complete);
    CHECK(same);
    CHECK(memcmp(&given, &copy, sizeof given) == 0);
    CHECK(memcmp(&autopilot.settings, &given, sizeof given) == 0);
    CHECK(memcmp(&twin.settings, &given, sizeof given) == 0);
    CHECK(memcmp(&autopilot.solver.settings, &given.solver, sizeof given.solver) == 0);
    CHECK(memcmp(&autopilot.navigation.settings, &given.navigation,
                 sizeof given.navigation) == 0);
    printf("%s %s: %d steps, settings unchanged, update_settings every %d steps: same flight %d\n",
           which == AUVMPC_PRESET_PAPER ? "paper" : "default",
           law == AUVMPC_GUIDANCE_LOS ? "los" : "pp", k, every, same);
}

/* A refused update changes nothing, and names the field and the rule. */
static void refuse(const auvmpc_autopilot_settings *next, auvmpc_status expected, int field,
                   int rule)
{
    auvmpc_status_detail detail;
    before = autopilot;
    memset(&detail, 0, sizeof detail);
    CHECK_STATUS(auvmpc_autopilot_update_settings(&autopilot, next, &detail), expected);
    CHECK(detail.field == field);
    CHECK(detail.rule == rule);
    if (detail.field != field || detail.rule != rule) {
        printf("  refused %s (%s), expected %s (%s)\n", auvmpc_status_field_name(detail.field),
               auvmpc_status_rule_text(detail.rule), auvmpc_status_field_name(field),
               auvmpc_status_rule_text(rule));
    }
    CHECK(memcmp(&autopilot, &before, sizeof autopilot) == 0);
}

static void test_update_settings(void)
{
    const auvmpc_model model = fixture_model();
    auvmpc_autopilot_settings s = preset(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS);
    auvmpc_autopilot_settings next;
    auvmpc_status_detail detail;
    CHECK_STATUS(auvmpc_autopilot_update_settings(NULL, &s, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    memset(&twin, 0, sizeof twin);
    CHECK_STATUS(auvmpc_autopilot_update_settings(&twin, &s, NULL),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, &model, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_update_settings(&autopilot, NULL, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
    next = s;
    next.solver.horizon_steps = s.solver.horizon_steps - 1;
    refuse(&next, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_CGMRES_HORIZON_STEPS,
           AUVMPC_RULE_FIXED_AFTER_INIT);
    next = s;
    next.solver.sampling_time = AUVMPC_R(0.125);
    refuse(&next, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_CGMRES_SAMPLING_TIME,
           AUVMPC_RULE_FIXED_AFTER_INIT);
    next = s;
    next.acceptance_radius = AUVMPC_R(10.0);
    refuse(&next, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_GUIDANCE_ACCEPTANCE_RADIUS,
           AUVMPC_RULE_FIXED_AFTER_INIT);
    next = s;
    next.navigation.enabled = 0;
    refuse(&next, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_ENABLED,
           AUVMPC_RULE_FIXED_AFTER_INIT);
    /* validated like init: the same refusal as auvmpc_autopilot_settings_validate */
    next = s;
    next.solver.zeta = AUVMPC_R(-1.0);
    {
        auvmpc_status_detail expected;
        const auvmpc_status status = auvmpc_autopilot_settings_validate(&next, &expected);
        CHECK(status != AUVMPC_STATUS_OK);
        refuse(&next, status, expected.field, expected.rule);
    }
    /* what may change does: the solver's tolerance and the rudders' weights in use, and the
     * lookahead the guidance flies with (derived again) */
    next = s;
    next.solver.gmres_tolerance = AUVMPC_R(1.0e-3);
    next.solver.weights.rudder[0] = AUVMPC_R(60.0);
    next.rudder_weight_speed = AUVMPC_R(0.0);
    next.lookahead_turning_radii = AUVMPC_R(0.0);
    next.guidance.lookahead = AUVMPC_R(7.0);
    memset(&detail, 0x5a, sizeof detail);
    CHECK_STATUS(auvmpc_autopilot_update_settings(&autopilot, &next, &detail), AUVMPC_STATUS_OK);
    CHECK(detail.field == AUVMPC_FIELD_NONE);
    CHECK(memcmp(&autopilot.settings, &next, sizeof next) == 0);
    CHECK(memcmp(&autopilot.solver.settings, &next.solver, sizeof next.solver) == 0);
    CHECK_CLOSE(autopilot.solver.weights.rudder[0], 60.0, 0.0);
    CHECK_CLOSE(autopilot.adapted.guidance.lookahead, 7.0, 0.0);
}

/* The default preset for a vehicle: on the C-AUV#4 (the thrust range the preset was tuned on)
 * the plain preset bit for bit; a vehicle with a quarter of its thrust range gets 16 times
 * the thrust weight and 4 times its dummy penalty, nothing else changes; the paper preset is
 * the paper's for any vehicle; a model never initialised is refused, nothing written. */
static void test_for_vehicle(void)
{
    const auvmpc_model model = fixture_model();
    auvmpc_model_params p = model.p;
    auvmpc_model small, never;
    auvmpc_autopilot_settings plain, derived, out;
    memset(&plain, 0, sizeof plain);
    memset(&derived, 0, sizeof derived);
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                                   &plain), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_settings_for_vehicle(AUVMPC_PRESET_DEFAULT,
                                                       AUVMPC_GUIDANCE_LOS, &model, &derived),
                 AUVMPC_STATUS_OK);
    CHECK(memcmp(&plain, &derived, sizeof plain) == 0);
    p.F_T_min = p.F_T_min / AUVMPC_R(4.0);
    p.F_T_max = p.F_T_max / AUVMPC_R(4.0);
    CHECK_STATUS(auvmpc_model_init(&small, &p), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_settings_for_vehicle(AUVMPC_PRESET_DEFAULT,
                                                       AUVMPC_GUIDANCE_LOS, &small, &derived),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(derived.solver.weights.thrust, 16.0 * (double)plain.solver.weights.thrust,
                1e-9 * (double)plain.solver.weights.thrust);
    CHECK_CLOSE(derived.solver.weights.dummy[0], 4.0 * (double)plain.solver.weights.dummy[0],
                1e-9 * (double)plain.solver.weights.dummy[0]);
    derived.solver.weights.thrust = plain.solver.weights.thrust;
    derived.solver.weights.dummy[0] = plain.solver.weights.dummy[0];
    CHECK(memcmp(&plain, &derived, sizeof plain) == 0);
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_LOS,
                                                   &plain), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_settings_for_vehicle(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_LOS,
                                                       &small, &derived), AUVMPC_STATUS_OK);
    CHECK(memcmp(&plain, &derived, sizeof plain) == 0);
    memset(&never, 0, sizeof never);
    memset(&out, 0x5a, sizeof out);
    derived = out;
    CHECK_STATUS(auvmpc_autopilot_settings_for_vehicle(AUVMPC_PRESET_DEFAULT,
                                                       AUVMPC_GUIDANCE_LOS, &never, &out),
                 AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK(memcmp(&derived, &out, sizeof out) == 0);
    CHECK_STATUS(auvmpc_autopilot_settings_for_vehicle(AUVMPC_PRESET_DEFAULT,
                                                       AUVMPC_GUIDANCE_LOS, &model, NULL),
                 AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* What init derives from the vehicle: the floor (the slowest speed turning on the acceptance
 * circle, at least a quarter of the top speed) and the table of the model's own turning radius
 * from the floor to the top speed that the LOS lookahead reads. On the C-AUV#4 the circle sets
 * the floor; a vehicle whose turn cross-flow drag holds (linear sway-yaw damping ten times
 * smaller, cross-flow drag added) turns tighter than the circle at any speed, and the quarter
 * of its top speed is its floor. */
static void test_derived_from_vehicle(void)
{
    const auvmpc_model model = fixture_model();
    auvmpc_model_params p = model.p;
    auvmpc_model drag;
    auvmpc_autopilot_settings s = preset(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS);
    auvmpc_real top, radius, floor;
    int k;
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, &model, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_min_steering_speed(&model, s.turning_radius_max, &floor),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(autopilot.adapted.steering_speed, floor, 0.0);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(&model, model.p.F_T_max, &top),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(autopilot.adapted.radius_speed[0], floor, 0.0);
    CHECK_CLOSE(autopilot.adapted.radius_speed[AUVMPC_AUTOPILOT_RADIUS_SPEEDS - 1], top, 0.0);
    for (k = 0; k < AUVMPC_AUTOPILOT_RADIUS_SPEEDS; ++k) {
        CHECK_STATUS(auvmpc_model_turning_radius(&model, autopilot.adapted.radius_speed[k],
                                                 &radius), AUVMPC_STATUS_OK);
        CHECK_CLOSE(autopilot.adapted.radius[k], radius, 0.0);
        CHECK(k == 0 || (autopilot.adapted.radius_speed[k] > autopilot.adapted.radius_speed[k - 1] &&
                         autopilot.adapted.radius[k] < autopilot.adapted.radius[k - 1]));
    }
    p.Y_v /= AUVMPC_R(10.0);
    p.Y_r /= AUVMPC_R(10.0);
    p.N_v /= AUVMPC_R(10.0);
    p.N_r /= AUVMPC_R(10.0);
    p.Y_vv = AUVMPC_R(-1500.0);
    p.N_rr = AUVMPC_R(-3000.0);
    CHECK_STATUS(auvmpc_model_init(&drag, &p), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, &drag, &s, fixture_table2,
                                       FIXTURE_TABLE2_COUNT), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(&drag, p.F_T_max, &top), AUVMPC_STATUS_OK);
    CHECK_CLOSE(autopilot.adapted.steering_speed, 0.25 * (double)top, 1e-6);
    CHECK_STATUS(auvmpc_model_turning_radius(&drag, autopilot.adapted.steering_speed, &radius),
                 AUVMPC_STATUS_OK);
    CHECK(radius < s.turning_radius_max);
    CHECK_CLOSE(autopilot.adapted.schedule.turn_radius_speed,
                (double)radius * (double)autopilot.adapted.steering_speed, 1e-6);
}

int main(void)
{
    test_for_vehicle();
    test_derived_from_vehicle();
    fly(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, 0);
    fly(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_PURE_PURSUIT, 97);
    fly(AUVMPC_PRESET_PAPER, AUVMPC_GUIDANCE_LOS, 211);
    test_update_settings();
    return check_report("test_autopilot_settings");
}
