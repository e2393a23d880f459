/* The scheduler's request from the mission state (auvmpc_schedule_request_build): distances
 * straight and along the path, the current's share, the LOS approach with a constant and a
 * varying lookahead, and the turn allowance. */
#include <math.h>

#include "auvmpc/guidance.h"
#include "auvmpc/schedule.h"
#include "../../csrc/schedule/schedule_internal.h" /* auvmpc_schedule_turn_length */
#include "check.h"
#include "fixture.h"

/* What the last validate call refused. */
static auvmpc_status_detail detail;

static void test_request_build(void)
{
    auvmpc_schedule_settings paper = fixture_schedule_preset(AUVMPC_PRESET_PAPER);
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_estimator est;
    auvmpc_schedule_request r;
    auvmpc_real x[AUVMPC_NX];
    const auvmpc_real ground[2] = {AUVMPC_R(1.8), AUVMPC_R(0.1)};
    const auvmpc_real water[2] = {AUVMPC_R(2.0), AUVMPC_R(0.1)};
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
    /* Heading north: ground - water = -0.2 m/s surge, a 0.2 m/s current toward the south. */
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, ground, water),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(est.north, -0.2, FIXTURE_EST_TOL);
    CHECK_CLOSE(est.east, 0.0, FIXTURE_EST_TOL);
    /* 100 m along the first leg, 30 m to starboard, heading 30 deg. */
    fixture_set_state(x, 100.0, 30.0, 0.5235988, 1.8, 0.1);
    CHECK_STATUS(auvmpc_schedule_request_build(&paper, &m, AUVMPC_R(50.0), x, CURRENT_OF(&est), &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, sqrt(300.0 * 300.0 + 900.0) - 25.0, 1e-3);
    CHECK_CLOSE(r.time_left, 200.0, 1e-4);
    CHECK_CLOSE(r.surge_speed, 1.8, 1e-6);  /* paper: no current */
    CHECK_CLOSE(r.current_along, 0.0, 0.0);
    CHECK(r.target == 1);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, CURRENT_OF(&est), &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 400.0 - 25.0 - 100.0 + 30.0, 1e-3);
    /* the current along the displacement to the circle's crossing of the leg (275 m north,
     * 30 m west), over the distance flown: -0.2 m/s x 275 m / 305 m */
    CHECK_CLOSE(r.current_along, -0.2 * 275.0 / 305.0, FIXTURE_EST_TOL);
    CHECK_CLOSE(r.current_cross, 0.0, FIXTURE_EST_TOL);
    CHECK_CLOSE(r.surge_speed, 1.8 + 0.2 * cos(0.5235988), 1e-5); /* u_r = u - u_c */
    /* A current across the leg (0.3 m/s east, the vehicle 30 m east of it): it works against
     * the approach, -0.3 x 30 m over 305 m; to the waypoint (PP) its component along the
     * 275.5 m of the line to the circle, (300, -30) / 301.5 m. */
    {
        auvmpc_estimator cross_est;
        const auvmpc_real g2[2] = {AUVMPC_R(2.0), AUVMPC_R(0.4)};
        auvmpc_schedule_settings pp = def;
        const double line = sqrt(300.0 * 300.0 + 900.0);
        pp.distance = AUVMPC_SCHEDULE_DISTANCE_STRAIGHT;
        CHECK_STATUS(auvmpc_estimator_init(&cross_est, &fixture_tau30), AUVMPC_STATUS_OK);
        fixture_set_state(x, 0.0, 0.0, 0.0, 1.8, 0.1);
        CHECK_STATUS(auvmpc_estimator_update(&cross_est, AUVMPC_R(0.1), 0, g2, water),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(cross_est.east, 0.3, FIXTURE_EST_TOL);
        fixture_set_state(x, 100.0, 30.0, 0.5235988, 1.8, 0.1);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, CURRENT_OF(&cross_est), &r),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(r.current_cross, 0.3, FIXTURE_EST_TOL);
        CHECK_CLOSE(r.current_along, -0.3 * 30.0 / 305.0, FIXTURE_EST_TOL);
        CHECK_STATUS(auvmpc_schedule_request_build(&pp, &m, AUVMPC_R(50.0), x, CURRENT_OF(&cross_est), &r),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(r.distance, line - 25.0, 1e-3);
        CHECK_CLOSE(r.current_along, 0.3 * -30.0 / line, FIXTURE_EST_TOL);
        /* 5 m before the circle's crossing, 24 m off with a 20 m lookahead: the approach
         * length (6.3 m) is shorter than the displacement across (24 m), whose current
         * component would be 0.64 m/s of a 0.3 m/s current; held at the current's speed */
        {
            auvmpc_schedule_settings los = def;
            los.path_lookahead = AUVMPC_R(20.0);
            fixture_set_state(x, 370.0, 24.0, 0.0, 1.8, 0.1);
            CHECK_STATUS(auvmpc_schedule_request_build(&los, &m, AUVMPC_R(50.0), x, CURRENT_OF(&cross_est),
                                                       &r),
                         AUVMPC_STATUS_OK);
            CHECK(r.distance < AUVMPC_R(12.0));
            CHECK_CLOSE(r.current_along, -0.3, FIXTURE_EST_TOL);
        }
    }
    /* No estimator, or one without samples: no current. */
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.current_along, 0.0, 0.0);
    /* Past the circle's crossing of the leg, the path distance is the cross-track part. */
    fixture_set_state(x, 390.0, 30.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 30.0, 1e-4);
}

/* The excess of the kinematic LOS approach from |e| over its along-track part with the
 * lookahead Delta(e) of far ratio f (guidance.h): the integral of (sqrt(e^2 + D^2) - D) / e,
 * by composite Simpson on 20,000 intervals (the reference of the scheduler's quadrature). */
static double approach_reference(double cross, double delta, double f)
{
    const int n = 20000;
    const double h = cross / n;
    double sum = 0.0;
    int i;
    for (i = 0; i <= n; ++i) {
        const double e = i * h;
        const double d = f * delta + (1.0 - f) * delta * exp(-pow(e / (f * delta), 2));
        const double g = e > 0.0 ? (sqrt(e * e + d * d) - d) / e : 0.0;
        sum += (i == 0 || i == n ? 1.0 : (i % 2 ? 4.0 : 2.0)) * g;
    }
    return sum * h / 3.0;
}

/* The path distance with a lookahead: the kinematic LOS approach Delta G(|e| / Delta) instead
 * of |e|, which it approaches for a short lookahead; with a far ratio below 1 the approach of
 * the varying lookahead, within 0.03 m (schedule.h) from 1 m to 300 m off the path. */
static void test_path_lookahead(void)
{
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_schedule_request r;
    auvmpc_real x[AUVMPC_NX];
    const double a = 30.0 / 12.0, root = sqrt(1.0 + a * a);
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    fixture_set_state(x, 100.0, 30.0, 0.0, 1.8, 0.0);
    def.path_lookahead = AUVMPC_R(12.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 275.0 + 12.0 * (root - 1.0 - log(0.5 * (1.0 + root))), 1e-3);
    /* a short lookahead: the approach tends to |e| (minus Delta (ln(2 a) - 1 + ln 2)...) */
    def.path_lookahead = AUVMPC_R(0.01);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(r.distance, 305.0, 0.1);
    {
        static const double offsets[] = {1.0, 5.0, 12.0, 30.0, 90.0, 300.0};
        static const double ratios[] = {0.3, 0.5, 0.8};
        int i, j;
        def.path_lookahead = AUVMPC_R(12.0);
        for (j = 0; j < 3; ++j) {
            def.path_lookahead_far_ratio = (auvmpc_real)ratios[j];
            CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OK);
            for (i = 0; i < 6; ++i) {
                fixture_set_state(x, 100.0, offsets[i], 0.0, 1.8, 0.0);
                CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                             AUVMPC_STATUS_OK);
                CHECK_CLOSE(r.distance, 275.0 + approach_reference(offsets[i], 12.0, ratios[j]),
                            AUVMPC_USE_FLOAT ? 0.04 : 0.03);
            }
        }
        /* a ratio of 1 is the constant formula */
        def.path_lookahead_far_ratio = AUVMPC_R(1.0);
        fixture_set_state(x, 100.0, 30.0, 0.0, 1.8, 0.0);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &r),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE(r.distance, 275.0 + 12.0 * (root - 1.0 - log(0.5 * (1.0 + root))), 1e-3);
        def.path_lookahead_far_ratio = AUVMPC_R(0.0);
        CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail),
                     AUVMPC_STATUS_OUT_OF_DOMAIN);
        CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_PATH_LOOKAHEAD_FAR_RATIO);
        def.path_lookahead_far_ratio = AUVMPC_R(1.0);
    }
    def.path_lookahead = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_PATH_LOOKAHEAD);
}

/* The pursuit turn (STRAIGHT) built point by point: from the vehicle at the origin heading
 * along x, a turn of radius @p r toward the side of the point (d cos b, d sin b), b in
 * [0, pi], through phi, then the tangent of length L to the point. Returns R phi + L - d for
 * the phi in (0, 2 pi) whose tangent passes through the point (found by bisection on the
 * cross product), checking on the way that the tangent leaves the circle along the heading. */
static double pursuit_by_construction(double r, double d, double b)
{
    const double tx = d * cos(b), ty = d * sin(b);
    double lo = 0.0, hi = 3.141592653589793, phi = 0.0, px, py, len;
    int i;
    /* cross((cos phi, sin phi), T - P(phi)) falls from positive to 0 at the tangent */
    for (i = 0; i < 200; ++i) {
        phi = 0.5 * (lo + hi);
        px = r * sin(phi);
        py = r - r * cos(phi);
        if (cos(phi) * (ty - py) - sin(phi) * (tx - px) > 0.0) {
            lo = phi;
        } else {
            hi = phi;
        }
    }
    px = r * sin(phi);
    py = r - r * cos(phi);
    len = hypot(tx - px, ty - py);
    CHECK(cos(phi) * (tx - px) + sin(phi) * (ty - py) > 0.0); /* ahead, not behind */
    return r * phi + len - d;
}

/* The turn allowance (turn_radius_speed), with R = turn_radius_speed / U: R (dpsi - sin dpsi)
 * with dpsi from the course over ground to the LOS approach course chi_p + atan(-e / Delta)
 * (PATH; the leg's course on it, or without a lookahead), or the Dubins turn toward the
 * waypoint (STRAIGHT), R (dpsi - sin dpsi) far from it; nothing when the vehicle already flies
 * that course; validated like the other distances. */
static void test_turn_allowance(void)
{
    auvmpc_schedule_settings def = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_schedule_settings straight = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_schedule_request plain, turned;
    auvmpc_real x[AUVMPC_NX];
    const double trs = 16.0, u = 1.6, half_pi = 1.5707963267948966;
    const double tol = AUVMPC_USE_FLOAT ? 1e-3 : 1e-9;
    CHECK(!(def.turn_radius_speed > AUVMPC_R(0.0))); /* off unless the autopilot sets it */
    straight.distance = AUVMPC_SCHEDULE_DISTANCE_STRAIGHT;
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    /* on the first leg (course 0), heading north-east... */
    fixture_set_state(x, 100.0, 0.0, 0.5 * half_pi, u, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &plain),
                 AUVMPC_STATUS_OK);
    def.turn_radius_speed = (auvmpc_real)trs;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(turned.distance - plain.distance,
                trs / u * (0.5 * half_pi - sin(0.5 * half_pi)), tol);
    /* ...a crab angle counts: the course over ground is psi + atan2(v, u) */
    fixture_set_state(x, 100.0, 0.0, 0.5 * half_pi, u, -u);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(turned.distance, plain.distance, tol);
    /* along the leg: nothing to add; the slowest speed counted is the floor */
    fixture_set_state(x, 100.0, 0.0, 0.0, 0.05, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(turned.distance, 275.0, 1e-3);
    fixture_set_state(x, 100.0, 0.0, half_pi, 0.05, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - 275.0, trs / (double)def.min_surge_speed * (half_pi - 1.0),
                AUVMPC_USE_FLOAT ? 1e-3 : 1e-6);
    /* STRAIGHT: to the bearing of the waypoint, here 45 deg off a vehicle heading east */
    straight.turn_radius_speed = (auvmpc_real)trs;
    fixture_set_state(x, 100.0, -300.0, 0.0, u, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&straight, &m, AUVMPC_R(50.0), x, NULL,
                                               &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - (sqrt(2.0) * 300.0 - 25.0),
                pursuit_by_construction(trs / u, sqrt(2.0) * 300.0, 0.5 * half_pi),
                AUVMPC_USE_FLOAT ? 2e-3 : 1e-6);
    /* far from the waypoint that is the course formula, to 1.3 % here (R = 10 m, 424 m) */
    CHECK(fabs((double)turned.distance - (sqrt(2.0) * 300.0 - 25.0) -
               trs / u * (0.5 * half_pi - sin(0.5 * half_pi))) < 0.02);
    /* slow, below the preset's floor speed (a floor the autopilot lowers to its steering
     * speed) */
    straight.min_surge_speed = AUVMPC_R(0.5);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&straight, &detail), AUVMPC_STATUS_OK);
    /* behind it: heading away, the turn through more than pi */
    fixture_set_state(x, 400.0, -60.0, -half_pi, 0.64, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&straight, &m, AUVMPC_R(50.0), x, NULL,
                                               &turned),
                 AUVMPC_STATUS_OK);
    CHECK((double)turned.distance - 35.0 > (trs / 0.64) * 3.141592653589793);
    /* near it, where the turn moves the bearing: 60 m off, 90 deg to starboard, R = 25 m
     * (1.6 times the course formula's 14.3 m) */
    fixture_set_state(x, 400.0, -60.0, 0.0, 0.64, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&straight, &m, AUVMPC_R(50.0), x, NULL,
                                               &turned),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - (60.0 - 25.0),
                pursuit_by_construction(trs / 0.64, 60.0, half_pi),
                AUVMPC_USE_FLOAT ? 2e-3 : 1e-6);
    CHECK((double)turned.distance - 35.0 > 1.5 * (trs / 0.64) * (half_pi - 1.0));
    /* PATH off the leg: to the LOS approach course, 10 m to starboard with Delta = 20 m,
     * heading along the leg: atan(10 / 20) to turn */
    def.path_lookahead = AUVMPC_R(20.0);
    fixture_set_state(x, 100.0, 10.0, 0.0, u, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    def.turn_radius_speed = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &plain),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE((double)turned.distance - (double)plain.distance,
                trs / u * (atan(0.5) - sin(atan(0.5))), tol);
    /* with the far ratio 0.5 the approach course is that of Delta(10 m) = 10 + 10 exp(-1) */
    {
        const double approach = atan(10.0 / (10.0 + 10.0 * exp(-1.0)));
        def.path_lookahead_far_ratio = AUVMPC_R(0.5);
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &plain),
                     AUVMPC_STATUS_OK);
        def.turn_radius_speed = (auvmpc_real)trs;
        CHECK_STATUS(auvmpc_schedule_request_build(&def, &m, AUVMPC_R(50.0), x, NULL, &turned),
                     AUVMPC_STATUS_OK);
        CHECK_CLOSE((double)turned.distance - (double)plain.distance,
                    trs / u * (approach - sin(approach)), tol);
        def.path_lookahead_far_ratio = AUVMPC_R(1.0);
    }
    def.turn_radius_speed = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&def, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_TURN_RADIUS_SPEED);
}

/* Constant-lookahead LOS approach excess (schedule_request.c), by its closed form. */
static double approach_by_formula(double e, double delta)
{
    const double a = fabs(e) / delta, root = sqrt(1.0 + a * a);
    return delta * (root - 1.0 - log(0.5 * (1.0 + root)));
}

/* A turn that carries the vehicle across the leg (PATH): 10 m to starboard of a leg running
 * north, heading west at U, R = turn_radius_speed / U. At 1.6 m/s (R = 10 m) the turn ends on
 * the leg: the LOS lead as before. At 1.0 m/s (R = 16 m) it ends 6 m beyond, after 16 m of the
 * leg and a quarter circle: R pi/2 + (left - R) + approach(6) against left + approach(10). The
 * speed lost in the turn (turn_speed_loss k) adds arc (1 / (1 - k U^2) - 1). The turn is kept
 * in the request (request.turn) and auvmpc_schedule_turn_length's value at the present speed
 * is what the distance counts. */
static void test_turn_across_the_leg(void)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_schedule_request plain, turned;
    auvmpc_real x[AUVMPC_NX];
    const double trs = 16.0, delta = 20.0, half_pi = 1.5707963267948966, k = 0.05;
    const double tol = AUVMPC_USE_FLOAT ? 2e-3 : 1e-9;
    const double lead_angle = half_pi - atan(0.5); /* from west to the LOS course, -atan(1/2) */
    double r, lead, beyond, arc;
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    s.path_lookahead = (auvmpc_real)delta;
    s.min_surge_speed = AUVMPC_R(0.5); /* below the speeds counted here */
    fixture_set_state(x, 100.0, 10.0, -half_pi, 1.0, 0.0);
    CHECK_STATUS(auvmpc_schedule_request_build(&s, &m, AUVMPC_R(50.0), x, NULL, &plain),
                 AUVMPC_STATUS_OK);
    CHECK(plain.turn.mode == 0); /* no turn_radius_speed: nothing kept */
    s.turn_radius_speed = (auvmpc_real)trs;
    CHECK_STATUS(auvmpc_schedule_request_build(&s, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    CHECK(turned.turn.mode == 1);
    r = trs / 1.0;
    lead = r * (lead_angle - sin(lead_angle));
    beyond = r * half_pi - r + approach_by_formula(6.0, delta) - approach_by_formula(10.0, delta);
    CHECK(beyond > lead);
    CHECK_CLOSE((double)turned.distance - (double)plain.distance, beyond, tol);
    CHECK_CLOSE(turned.turn.counted, beyond, tol);
    /* the same turn counted at 1.6 m/s ends on the leg: the lead */
    r = trs / 1.6;
    CHECK_CLOSE(auvmpc_schedule_turn_length(&turned.turn, AUVMPC_R(1.6)),
                r * (lead_angle - sin(lead_angle)), tol);
    /* the speed lost in the turn, at 1.0 m/s on the quarter circle it flies */
    s.turn_speed_loss = (auvmpc_real)k;
    CHECK_STATUS(auvmpc_schedule_settings_validate(&s, &detail), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_request_build(&s, &m, AUVMPC_R(50.0), x, NULL, &turned),
                 AUVMPC_STATUS_OK);
    arc = 16.0 * half_pi;
    CHECK_CLOSE((double)turned.distance - (double)plain.distance,
                beyond + arc * (1.0 / (1.0 - k) - 1.0), tol);
    s.turn_speed_loss = AUVMPC_R(-0.1);
    CHECK_STATUS(auvmpc_schedule_settings_validate(&s, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SCHEDULE_TURN_SPEED_LOSS);
}

/* A plan counts the turn at the speed it plans: slowing into the turn above makes the turn
 * wider and the distance longer, so the plan it makes is faster than one that kept the turn
 * at the present speed, and its distance is the one at its own mean speed. */
static void test_plan_counts_the_turn_at_its_speed(const auvmpc_model *model)
{
    auvmpc_schedule_settings s = fixture_schedule_preset(AUVMPC_PRESET_DEFAULT);
    auvmpc_guidance_manager m;
    auvmpc_schedule_request req, fixed;
    auvmpc_schedule_plan plan, kept;
    auvmpc_real x[AUVMPC_NX];
    const double half_pi = 1.5707963267948966;
    CHECK_STATUS(auvmpc_guidance_manager_init(&m, fixture_leg_mission, 3, AUVMPC_R(25.0)),
                 AUVMPC_STATUS_OK);
    s.path_lookahead = AUVMPC_R(20.0);
    s.turn_radius_speed = AUVMPC_R(16.0);
    s.min_surge_speed = AUVMPC_R(0.5);
    fixture_set_state(x, 100.0, 10.0, -half_pi, 1.6, 0.0);
    /* 275 m to go on the leg in 250 s: a plan slower than 1.6 m/s */
    CHECK_STATUS(auvmpc_schedule_request_build(&s, &m, AUVMPC_R(0.0), x, NULL, &req),
                 AUVMPC_STATUS_OK);
    fixed = req;
    fixed.turn.mode = 0;
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &req, &plan), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_schedule_compute(model, &s, &fixed, &kept), AUVMPC_STATUS_OK);
    CHECK(plan.surge_speed < AUVMPC_R(1.6));
    CHECK(plan.distance > req.distance);   /* the wider turn of the slower plan */
    CHECK(plan.surge_speed > kept.surge_speed);
    CHECK_CLOSE(kept.distance, req.distance, 1e-9);
}

int main(void)
{
    test_request_build();
    test_path_lookahead();
    test_turn_allowance();
    test_turn_across_the_leg();
    {
        const auvmpc_model model = fixture_model();
        test_plan_counts_the_turn_at_its_speed(&model);
    }
    return check_report("test_schedule_request");
}
