/* Unit tests of the guidance laws and the waypoint manager: angle wrap, leg geometry and its
 * sign convention, closed-loop convergence of LOS, pure pursuit, invariance under rigid motions
 * and mirroring, switching (circle, pass-by, completion), extremes. (Argument refusals of the
 * laws and the manager: test_arguments_control.c.) */
#include <string.h>

#include "auvmpc/guidance.h"
#include "auvmpc/model.h"
#include "check.h"
#include "fixture.h"

/* Angles computed in closed form: a few ulps of the real type times the angle's magnitude
 * (float carries ~7 digits, so 1e-5 rad is well above its rounding of a 3 rad angle). */
#define ANGLE_TOL (AUVMPC_USE_FLOAT ? 2e-5 : 1e-12)
/* Invariance under a rigid motion of a scene of a few hundred metres: the rotated coordinates
 * carry the rounding of positions of that size (float: ~3e-5 m on 300 m), which the guidance
 * angles inherit divided by the lookahead (5 m). */
#define INVARIANCE_TOL (AUVMPC_USE_FLOAT ? 2e-4 : 1e-10)

static auvmpc_guidance_settings los_settings(void)
{
    auvmpc_guidance_settings s;
    CHECK_STATUS(auvmpc_guidance_settings_default(&s), AUVMPC_STATUS_OK);
    return s;
}

static void test_wrap(void)
{
    static const double angles[] = {0.0, 1.0, -1.0, 3.0, -3.0, 3.2, -3.2, 7.0, -7.0,
                                    100.0, -100.0, 12345.678, -98765.4321, 1.0e6};
    int i;
    for (i = 0; i < (int)(sizeof angles / sizeof angles[0]); ++i) {
        const double a = (double)(auvmpc_real)angles[i];
        const double got = fixture_wrap(a);
        /* The same angle up to whole turns, and inside (-pi, pi]. */
        CHECK(got > -(double)AUVMPC_PI && got <= (double)AUVMPC_PI);
        CHECK_CLOSE(sin(got), sin(a), ANGLE_TOL * (1.0 + fabs(a)));
        CHECK_CLOSE(cos(got), cos(a), ANGLE_TOL * (1.0 + fabs(a)));
    }
    /* The boundary: pi stays, -pi maps to pi, 3 pi to pi. */
    CHECK_CLOSE(fixture_wrap((double)AUVMPC_PI), (double)AUVMPC_PI, 0.0);
    CHECK_CLOSE(fixture_wrap(-(double)AUVMPC_PI), (double)AUVMPC_PI, 0.0);
    CHECK(fixture_wrap(3.0 * (double)AUVMPC_PI) > 0.0);
    /* Huge angles are still reduced into range (meaningless, but bounded and finite). */
    CHECK(fabs(fixture_wrap(AUVMPC_USE_FLOAT ? 1e29 : 1e140)) <= (double)AUVMPC_PI);
}

static void test_leg_geometry(void)
{
    /* Leg north-east at 45 deg from (10, 20), 100 m long. */
    const double c = sqrt(0.5);
    auvmpc_guidance_waypoint a = {AUVMPC_R(10.0), AUVMPC_R(20.0), 0};
    auvmpc_guidance_waypoint b = {0, 0, AUVMPC_R(100.0)};
    auvmpc_guidance_leg leg;
    b.x = (auvmpc_real)(10.0 + 100.0 * c);
    b.y = (auvmpc_real)(20.0 + 100.0 * c);
    /* 30 m along, then 4 m to the right of the track: south-east, i.e. -x (south), +y (east). */
    CHECK_STATUS(auvmpc_guidance_leg_geometry(&a, &b, (auvmpc_real)(10.0 + 30.0 * c - 4.0 * c),
                                              (auvmpc_real)(20.0 + 30.0 * c + 4.0 * c), &leg),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(leg.along, 30.0, 1e-4);
    CHECK_CLOSE(leg.cross, 4.0, 1e-4); /* starboard of a north-east track is south-east */
    CHECK_CLOSE(leg.length, 100.0, 1e-4);
    CHECK_CLOSE(leg.course, 0.25 * (double)AUVMPC_PI, ANGLE_TOL);
    CHECK_CLOSE(leg.distance, sqrt(70.0 * 70.0 + 16.0), 1e-4);
    /* A westward leg has course -pi/2; a southward one pi, not -pi. */
    b.x = a.x;
    b.y = a.y - AUVMPC_R(50.0);
    CHECK_STATUS(auvmpc_guidance_leg_geometry(&a, &b, a.x, a.y, &leg), AUVMPC_STATUS_OK);
    CHECK_CLOSE(leg.course, -0.5 * (double)AUVMPC_PI, ANGLE_TOL);
    b.x = a.x - AUVMPC_R(50.0);
    b.y = a.y;
    CHECK_STATUS(auvmpc_guidance_leg_geometry(&a, &b, a.x, a.y, &leg), AUVMPC_STATUS_OK);
    CHECK(leg.course > AUVMPC_R(3.0));
    /* A leg of zero length has no course. */
    CHECK_STATUS(auvmpc_guidance_leg_geometry(&a, &a, a.x, a.y, &leg),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
}

static void test_los_and_sideslip_formulas(void)
{
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_waypoint a = {0, 0, 0}, b = {AUVMPC_R(300.0), 0, AUVMPC_R(100.0)};
    auvmpc_real x[AUVMPC_NX];
    auvmpc_guidance_ref ref;
    double beta;
    /* Northbound leg, vehicle 5 m east (starboard): LOS asks for -45 deg. */
    fixture_set_state(x, 50.0, 5.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.chi_d, -0.25 * (double)AUVMPC_PI, ANGLE_TOL);
    CHECK_CLOSE(ref.psi_d, ref.chi_d, ANGLE_TOL);
    CHECK_CLOSE(ref.beta, 0.0, 0.0);
    /* Crabbing to starboard (v > 0): the heading is turned to port by beta = asin(v / U). */
    fixture_set_state(x, 50.0, 0.0, 0.0, 1.8, 0.3);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    beta = asin(0.3 / sqrt(1.8 * 1.8 + 0.09));
    CHECK_CLOSE(ref.beta, beta, ANGLE_TOL);
    CHECK_CLOSE(ref.psi_d, -beta, ANGLE_TOL);
    /* Pure sideways motion: beta = 90 deg exactly, the ratio clamped to 1. */
    fixture_set_state(x, 50.0, 0.0, 0.0, 0.0, 1.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.beta, 0.5 * (double)AUVMPC_PI, ANGLE_TOL);
    /* At rest beta is 0, and below U_min it fades continuously: v / U_min. */
    fixture_set_state(x, 50.0, 0.0, 0.0, 0.0, 0.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.beta, 0.0, 0.0);
    fixture_set_state(x, 50.0, 0.0, 0.0, 0.0, 0.01);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.beta, asin(0.01 / (double)s.min_speed), ANGLE_TOL);
    /* Heading wraps: on a southbound leg psi_d is near +-pi, and wrapped. */
    b.x = AUVMPC_R(-300.0);
    fixture_set_state(x, -50.0, -1.0, 3.1, 1.8, -0.2);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK(ref.psi_d > -AUVMPC_PI && ref.psi_d <= AUVMPC_PI);
    CHECK(ref.chi_d > -AUVMPC_PI && ref.chi_d <= AUVMPC_PI);
}

static void test_pure_pursuit(void)
{
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_waypoint a = {0, 0, 0}, b = {AUVMPC_R(200.0), AUVMPC_R(150.0), AUVMPC_R(100.0)};
    auvmpc_real x[AUVMPC_NX];
    auvmpc_guidance_ref ref;
    static const double pos[][2] = {{0, 0}, {50, -40}, {-30, 80}, {190, 160}, {250, 100}};
    int i;
    s.law = AUVMPC_GUIDANCE_PURE_PURSUIT;
    for (i = 0; i < 5; ++i) {
        fixture_set_state(x, pos[i][0], pos[i][1], 0.3, 1.8, 0.0);
        CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
        CHECK_CLOSE(ref.chi_d, atan2(150.0 - pos[i][1], 200.0 - pos[i][0]), ANGLE_TOL);
        CHECK_CLOSE(ref.psi_d, ref.chi_d, ANGLE_TOL);
    }
    /* The crab angle is removed the same way as for LOS. */
    fixture_set_state(x, 0.0, 0.0, 0.3, 1.5, -0.2);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.psi_d, fixture_wrap(atan2(150.0, 200.0) + asin(0.2 / sqrt(2.25 + 0.04))),
                ANGLE_TOL);
}

/* Closed loop with a kinematic unicycle at 1.8 m/s whose turn rate is a proportional heading
 * controller limited to the vehicle's 0.18 rad/s: LOS must bring a 40 m offset down to zero. */
/* The cross-track-dependent lookahead, Delta(e) = f Delta + (1 - f) Delta exp(-(e / f Delta)^2):
 * on the path chi_d is that of the lookahead Delta, far from it that of f Delta, between them
 * the formula, f = 1 the constant law bit for bit; the course stays odd in e and moves toward
 * the path monotonically (no course reversal anywhere). */
static void test_los_varying_lookahead(void)
{
    auvmpc_guidance_settings s = los_settings(), constant = los_settings();
    auvmpc_guidance_waypoint a = {0, 0, 0}, b = {AUVMPC_R(300.0), 0, AUVMPC_R(100.0)};
    auvmpc_real x[AUVMPC_NX];
    auvmpc_guidance_ref ref, ref_constant;
    const double delta = 16.0, f = 0.5;
    double previous = 0.0;
    int k;
    s.lookahead = (auvmpc_real)delta;
    constant.lookahead = (auvmpc_real)delta;
    s.lookahead_far_ratio = (auvmpc_real)f;
    for (k = 0; k <= 40; ++k) {
        const double e = 0.5 * k, d = f * delta + (1.0 - f) * delta * exp(-pow(e / (f * delta), 2));
        fixture_set_state(x, 50.0, e, 0.0, 1.8, 0.0);
        CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
        CHECK_CLOSE(ref.chi_d, atan(-e / d), ANGLE_TOL);
        CHECK(k == 0 || (double)ref.chi_d < previous); /* monotone toward the path */
        previous = (double)ref.chi_d;
        fixture_set_state(x, 50.0, -e, 0.0, 1.8, 0.0); /* mirrored: the opposite course */
        CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref_constant), AUVMPC_STATUS_OK);
        CHECK_CLOSE(ref_constant.chi_d, -ref.chi_d, ANGLE_TOL);
    }
    /* Far off (beyond 9 f Delta, no exp evaluated) the lookahead is f Delta. */
    fixture_set_state(x, 50.0, 100.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.chi_d, atan(-100.0 / (f * delta)), ANGLE_TOL);
    /* Near the path it is Delta: the course of the constant law to second order in e. */
    fixture_set_state(x, 50.0, 0.01, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_compute(&constant, &a, &b, x, &ref_constant), AUVMPC_STATUS_OK);
    CHECK_CLOSE(ref.chi_d, ref_constant.chi_d, AUVMPC_USE_FLOAT ? 1e-6 : 1e-9);
    /* f = 1 is the constant law, bit for bit. */
    s.lookahead_far_ratio = AUVMPC_R(1.0);
    fixture_set_state(x, 50.0, 7.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_guidance_compute(&constant, &a, &b, x, &ref_constant), AUVMPC_STATUS_OK);
    CHECK(memcmp(&ref.chi_d, &ref_constant.chi_d, sizeof ref.chi_d) == 0);
    /* The ratio must be in (0, 1]. */
    s.lookahead_far_ratio = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OUT_OF_DOMAIN);
    s.lookahead_far_ratio = AUVMPC_R(1.5);
    CHECK_STATUS(auvmpc_guidance_settings_validate(&s, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
}

static void test_los_converges_unicycle(void)
{
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_waypoint a = {0, 0, 0}, b = {AUVMPC_R(2000.0), AUVMPC_R(500.0), AUVMPC_R(1000.0)};
    auvmpc_real x[AUVMPC_NX];
    auvmpc_guidance_ref ref;
    double px = 0.0, py = 40.0, psi = 1.2, e_first = 0.0, e_mid = 0.0, e_max_late = 0.0;
    const double dt = 0.1;
    int k;
    for (k = 0; k < 3000; ++k) { /* 300 s */
        double err, rate;
        fixture_set_state(x, px, py, psi, 1.8, 0.0);
        CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
        if (k == 0) {
            e_first = fabs((double)ref.leg.cross);
        }
        if (k == 600) {
            e_mid = fabs((double)ref.leg.cross);
        }
        if (k >= 2000 && fabs((double)ref.leg.cross) > e_max_late) {
            e_max_late = fabs((double)ref.leg.cross);
        }
        err = fixture_wrap((double)ref.psi_d - psi);
        rate = 0.5 * err;
        rate = rate > 0.18 ? 0.18 : (rate < -0.18 ? -0.18 : rate);
        psi = fixture_wrap(psi + rate * dt);
        px += 1.8 * cos(psi) * dt;
        py += 1.8 * sin(psi) * dt;
    }
    printf("LOS unicycle: |e| %.2f m -> %.3f m at 60 s -> max %.2e m after 200 s\n", e_first,
           e_mid, e_max_late);
    CHECK(e_first > 30.0);
    CHECK(e_mid < 0.1 * e_first);
    CHECK(e_max_late < 1e-3);
}

/* Closed loop with the model's plant, a cross current and a PD heading controller on the
 * rudders: with beta taken from the velocities over ground the vehicle crabs and the
 * cross-track error goes to zero. Steering the course alone (psi_d + beta = chi_d) leaves the
 * offset Delta tan(crab) that the sideslip term removes. Returns the max |e| of the last 100 s
 * and the last beta. */
static double plant_run(const auvmpc_model *model, int compensate, double *beta_late)
{
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_waypoint a = {0, 0, 0}, b = {AUVMPC_R(3000.0), 0, AUVMPC_R(2000.0)};
    auvmpc_model_current current = {AUVMPC_R(0.3), AUVMPC_R(1.5707963)}; /* toward the east */
    auvmpc_real x[AUVMPC_NX] = {0, AUVMPC_R(-30.0), 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real in[AUVMPC_NU];
    auvmpc_guidance_ref ref;
    double e_late = 0.0;
    int k;
    CHECK_STATUS(auvmpc_model_thrust_for_surge_speed(model, AUVMPC_R(1.8), &in[AUVMPC_FT]),
                 AUVMPC_STATUS_OK);
    for (k = 0; k < 4000; ++k) { /* 400 s at 0.1 s */
        double err, d;
        CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
        err = fixture_wrap((double)(ref.psi_d - x[AUVMPC_PSI]) +
                           (compensate ? 0.0 : (double)ref.beta));
        d = fixture_pd_rudder(err, (double)x[AUVMPC_R]); /* d2 - d4 > 0 turns to starboard */
        in[AUVMPC_D2] = (auvmpc_real)d;
        in[AUVMPC_D4] = (auvmpc_real)(-d);
        CHECK_STATUS(auvmpc_model_plant_rk4_step(model, x, in, &current, AUVMPC_R(0.1), x),
                     AUVMPC_STATUS_OK);
        if (k >= 3000) {
            e_late = fabs((double)ref.leg.cross) > e_late ? fabs((double)ref.leg.cross) : e_late;
            *beta_late = (double)ref.beta;
        }
    }
    return e_late;
}

static void test_los_converges_plant_with_current(void)
{
    const auvmpc_model model = fixture_model();
    double beta = 0.0, beta_off = 0.0, e, e_off;
    e = plant_run(&model, 1, &beta);
    e_off = plant_run(&model, 0, &beta_off);
    printf("LOS plant, 0.3 m/s cross current: max |e| %.2e m over the last 100 s, crab %.2f deg;"
           " without the sideslip term %.3f m\n", e, beta * 57.29577951308232, e_off);
    CHECK(e < 0.01);
    CHECK(e_off > 0.5); /* about 5 m x tan(9.6 deg) = 0.85 m */
    /* The current pushes east (starboard): the vehicle heads to port of the track, so its
     * ground velocity points to starboard of its bow (v > 0) and beta > 0 is removed. */
    CHECK(beta > 0.1);
}

/* Rotating and translating the whole scene rotates psi_d; mirroring it negates psi_d. */
static void test_invariance(void)
{
    auvmpc_guidance_settings s = los_settings();
    unsigned long seed = 12345u;
    int trial, law;
    for (law = 0; law < 2; ++law) {
        s.law = law == 0 ? AUVMPC_GUIDANCE_LOS : AUVMPC_GUIDANCE_PURE_PURSUIT;
        for (trial = 0; trial < 200; ++trial) {
            double r[9], th, c, sn, tx, ty;
            auvmpc_guidance_waypoint a, b, a2, b2;
            auvmpc_real x[AUVMPC_NX], x2[AUVMPC_NX];
            auvmpc_guidance_ref ref, ref2;
            int i;
            for (i = 0; i < 9; ++i) { /* uniform in [-1, 1) from a fixed LCG */
                seed = seed * 1103515245u + 12345u;
                r[i] = (double)((seed >> 8) & 0xFFFFu) / 32768.0 - 1.0;
            }
            a.x = (auvmpc_real)(100.0 * r[0]);
            a.y = (auvmpc_real)(100.0 * r[1]);
            a.t = 0;
            b.x = (auvmpc_real)(100.0 * r[0] + 150.0 + 50.0 * r[2]);
            b.y = (auvmpc_real)(100.0 * r[1] + 100.0 * r[3]);
            b.t = AUVMPC_R(100.0);
            fixture_set_state(x, 80.0 * r[4], 60.0 * r[5], 3.0 * r[6], 1.8, 0.3 * r[7]);
            th = 3.1 * r[8];
            c = cos(th);
            sn = sin(th);
            tx = 37.0;
            ty = -21.0;
            a2 = a;
            b2 = b;
            a2.x = (auvmpc_real)(c * (double)a.x - sn * (double)a.y + tx);
            a2.y = (auvmpc_real)(sn * (double)a.x + c * (double)a.y + ty);
            b2.x = (auvmpc_real)(c * (double)b.x - sn * (double)b.y + tx);
            b2.y = (auvmpc_real)(sn * (double)b.x + c * (double)b.y + ty);
            memcpy(x2, x, sizeof x);
            x2[AUVMPC_X] = (auvmpc_real)(c * (double)x[AUVMPC_X] - sn * (double)x[AUVMPC_Y] + tx);
            x2[AUVMPC_Y] = (auvmpc_real)(sn * (double)x[AUVMPC_X] + c * (double)x[AUVMPC_Y] + ty);
            x2[AUVMPC_PSI] = (auvmpc_real)((double)x[AUVMPC_PSI] + th);
            CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
            CHECK_STATUS(auvmpc_guidance_compute(&s, &a2, &b2, x2, &ref2), AUVMPC_STATUS_OK);
            CHECK_CLOSE(fixture_wrap((double)ref2.psi_d - (double)ref.psi_d - th), 0.0,
                        INVARIANCE_TOL);
            CHECK_CLOSE(ref2.leg.cross, ref.leg.cross, 1e3 * INVARIANCE_TOL);
            CHECK_CLOSE(ref2.leg.along, ref.leg.along, 1e3 * INVARIANCE_TOL);
            /* Mirror y -> -y: starboard becomes port, v and every angle change sign. */
            a2 = a;
            b2 = b;
            a2.y = -a.y;
            b2.y = -b.y;
            memcpy(x2, x, sizeof x);
            x2[AUVMPC_Y] = -x[AUVMPC_Y];
            x2[AUVMPC_V] = -x[AUVMPC_V];
            x2[AUVMPC_PSI] = -x[AUVMPC_PSI];
            CHECK_STATUS(auvmpc_guidance_compute(&s, &a2, &b2, x2, &ref2), AUVMPC_STATUS_OK);
            CHECK_CLOSE(fixture_wrap((double)ref2.psi_d + (double)ref.psi_d), 0.0,
                        ANGLE_TOL * 10.0);
            CHECK_CLOSE(ref2.leg.cross, -ref.leg.cross, 0.0);
        }
    }
}

static void test_switching(void)
{
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_manager m = fixture_manager(fixture_square, 4);
    auvmpc_guidance_output out;
    auvmpc_real x[AUVMPC_NX];
    auvmpc_real t;
    int reached, missed;
    CHECK(m.active == 1 && m.count == 4 && !m.complete && m.misses == 0);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, 0, &reached, &t, &missed), AUVMPC_STATUS_OK);
    CHECK(reached == 1 && missed == 0);
    CHECK_CLOSE(t, 0.0, 0.0);
    /* 26 m short of wp1: no switch. */
    fixture_set_state(x, 174.0, 0.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(96.0), x, &out), AUVMPC_STATUS_OK);
    CHECK(out.active == 1 && !out.switched && !out.complete);
    CHECK_CLOSE(out.ref.leg.distance, 26.0, 1e-4);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, 1, &reached, &t, &missed), AUVMPC_STATUS_OK);
    CHECK(reached == 0);
    /* 24 m short: switch, arrival recorded, the reference is already on the next leg. */
    fixture_set_state(x, 176.0, 0.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(97.5), x, &out), AUVMPC_STATUS_OK);
    CHECK(out.active == 2 && out.switched && !out.missed && !out.complete);
    CHECK_CLOSE(out.ref.leg.course, 0.5 * (double)AUVMPC_PI, ANGLE_TOL);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, 1, &reached, &t, &missed), AUVMPC_STATUS_OK);
    CHECK(reached == 1 && missed == 0);
    CHECK_CLOSE(t, 97.5, 0.0);
    /* The next step does not switch again. */
    fixture_set_state(x, 177.0, 0.0, 0.5, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(97.6), x, &out), AUVMPC_STATUS_OK);
    CHECK(out.active == 2 && !out.switched);
    CHECK(m.misses == 0);
}

static void test_pass_by_and_completion(void)
{
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_manager m = fixture_manager(fixture_square, 4);
    auvmpc_guidance_output out;
    auvmpc_real x[AUVMPC_NX];
    auvmpc_real t;
    int reached, missed, k;
    /* Past wp1 along the leg but 30 m off to port (outside the circle): a miss. */
    fixture_set_state(x, 200.5, -30.0, 0.0, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(101.0), x, &out), AUVMPC_STATUS_OK);
    CHECK(out.switched && out.missed && out.active == 2);
    CHECK(m.misses == 1);
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, 1, &reached, &t, &missed), AUVMPC_STATUS_OK);
    CHECK(reached == 1 && missed == 1);
    CHECK_CLOSE(t, 101.0, 0.0);
    /* wp2 through its circle. */
    fixture_set_state(x, 210.0, 190.0, 1.5, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(205.0), x, &out), AUVMPC_STATUS_OK);
    CHECK(out.switched && !out.missed && out.active == 3);
    /* The last waypoint: completion, reported from now on; its arrival is not overwritten. */
    fixture_set_state(x, 20.0, 200.0, 3.1, 1.8, 0.0);
    CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, AUVMPC_R(299.0), x, &out),
                 AUVMPC_STATUS_MISSION_COMPLETE);
    CHECK(out.switched && out.complete && out.active == 3);
    for (k = 0; k < 5; ++k) {
        fixture_set_state(x, 10.0 - 5.0 * k, 203.0, 3.1, 1.8, 0.0);
        CHECK_STATUS(auvmpc_guidance_manager_step(&m, &s, (auvmpc_real)(300.0 + k), x, &out),
                     AUVMPC_STATUS_MISSION_COMPLETE);
        CHECK(!out.switched && out.complete);
        /* Holding the last leg's line (southbound): LOS corrects the 3 m offset to port by
         * steering to starboard, west of south. */
        CHECK(out.ref.chi_d > AUVMPC_R(2.5) || out.ref.chi_d < AUVMPC_R(-2.5));
    }
    CHECK_STATUS(auvmpc_guidance_manager_arrival(&m, 3, &reached, &t, &missed), AUVMPC_STATUS_OK);
    CHECK(reached == 1 && missed == 0);
    CHECK_CLOSE(t, 299.0, 0.0);
    CHECK(m.misses == 1);
}

/* The Table 2 mission flown by the unicycle with LOS: every waypoint through its circle. */
static void test_mission_unicycle(void)
{
    auvmpc_guidance_manager m;
    auvmpc_guidance_settings s = los_settings();
    auvmpc_guidance_output out;
    auvmpc_real x[AUVMPC_NX];
    double px = 0.0, py = 0.0, psi = 0.0;
    int k, law, switches;
    for (law = 0; law < 2; ++law) {
        auvmpc_status st = AUVMPC_STATUS_OK;
        s.law = law == 0 ? AUVMPC_GUIDANCE_LOS : AUVMPC_GUIDANCE_PURE_PURSUIT;
        m = fixture_manager(fixture_table2, FIXTURE_TABLE2_COUNT);
        px = py = psi = 0.0;
        switches = 0;
        for (k = 0; k < 30000 && st == AUVMPC_STATUS_OK; ++k) {
            double rate;
            fixture_set_state(x, px, py, psi, 1.8, 0.0);
            st = auvmpc_guidance_manager_step(&m, &s, (auvmpc_real)(0.1 * k), x, &out);
            switches += out.switched;
            rate = 0.5 * fixture_wrap((double)out.ref.psi_d - psi);
            rate = rate > 0.18 ? 0.18 : (rate < -0.18 ? -0.18 : rate);
            psi = fixture_wrap(psi + rate * 0.1);
            px += 1.8 * cos(psi) * 0.1;
            py += 1.8 * sin(psi) * 0.1;
        }
        printf("Table 2 mission, unicycle, %s: complete %d after %.1f s, %d switches, %d misses\n",
               law == 0 ? "LOS" : "PP", m.complete, 0.1 * (k - 1), switches, m.misses);
        CHECK(st == AUVMPC_STATUS_MISSION_COMPLETE && m.complete);
        CHECK(switches == 16);
        CHECK(m.misses == 0);
    }
}

/* Extreme but valid inputs give finite, in-range outputs. */
static void test_extremes_stay_finite(void)
{
    auvmpc_guidance_settings s = los_settings();
    const double big = AUVMPC_USE_FLOAT ? 1e13 : 1e14;
    auvmpc_guidance_waypoint a = {0, 0, 0}, b = {0, 0, AUVMPC_R(1.0)};
    auvmpc_real x[AUVMPC_NX];
    auvmpc_guidance_ref ref;
    int law;
    b.x = (auvmpc_real)big;
    b.y = (auvmpc_real)(-big);
    s.lookahead = AUVMPC_R(1.0e-6);
    for (law = 0; law < 2; ++law) {
        s.law = law == 0 ? AUVMPC_GUIDANCE_LOS : AUVMPC_GUIDANCE_PURE_PURSUIT;
        fixture_set_state(x, -big, big, 1.0e6, 1.0e5, -1.0e5);
        CHECK_STATUS(auvmpc_guidance_compute(&s, &a, &b, x, &ref), AUVMPC_STATUS_OK);
        CHECK(AUVMPC_ISFINITE(ref.leg.along) && AUVMPC_ISFINITE(ref.leg.cross) &&
              AUVMPC_ISFINITE(ref.leg.distance));
        CHECK(ref.psi_d > -AUVMPC_PI && ref.psi_d <= AUVMPC_PI);
        CHECK(ref.beta >= -AUVMPC_PI && ref.beta <= AUVMPC_PI);
    }
}

int main(void)
{
    test_wrap();
    test_leg_geometry();
    test_los_and_sideslip_formulas();
    test_los_varying_lookahead();
    test_pure_pursuit();
    test_los_converges_unicycle();
    test_los_converges_plant_with_current();
    test_invariance();
    test_switching();
    test_pass_by_and_completion();
    test_mission_unicycle();
    test_extremes_stay_finite();
    return check_report("test_guidance");
}
