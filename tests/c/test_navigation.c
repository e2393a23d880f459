/* The navigation filter (navigation.h) against a simulated vehicle: the plant with a constant
 * current (auvmpc_model_plant_rk4_step), the same model as the filter's, measured with seeded
 * white noise of the sensor class the defaults are tuned for. Checks: settings refused field by
 * field; convergence from a wrong start; the noise of a noisy state reduced by a measured
 * factor on a straight leg and in a turn; a constant current estimated; an outlier gated; raw
 * sensors. (Argument refusals: test_arguments_mission.c; the presets: test_autopilot.c.) */
#include <string.h>

#include "auvmpc/navigation.h"
#include "auvmpc/sim.h"
#include "check.h"
#include "fixture.h"

#define DT AUVMPC_R(0.1)

/* Measured reduction factors (rms of the noisy state over rms of the estimate), double build,
 * seed 7: see test_noise_reduction. */
#define STRAIGHT_POSITION_FACTOR 24.9886634
#define STRAIGHT_HEADING_FACTOR 5.136614
#define TURN_POSITION_FACTOR 21.6255138
#define TURN_HEADING_FACTOR 5.44158515
#define DEG (3.14159265358979323846 / 180.0)

static auvmpc_model model;
static auvmpc_sim_rng rng;

/* The noise of the noisy navigation state (n2_state_noise_2m's: 2 m, 0.5 deg, 0.02 m/s,
 * 0.2 deg/s). */
static const double sigma_position = 2.0, sigma_heading = 0.5 * DEG, sigma_velocity = 0.02,
                    sigma_yaw_rate = 0.2 * DEG;

static double gauss(double sigma)
{
    auvmpc_real z = AUVMPC_R(0.0);
    (void)auvmpc_sim_rng_normal(&rng, &z);
    return sigma * (double)z;
}

/* The vehicle: plant state (velocities over ground) in a current, its water track. */
typedef struct vehicle {
    auvmpc_real x[AUVMPC_NX];
    auvmpc_model_current current;
} vehicle;

static void water_track(const vehicle *v, auvmpc_real w[2])
{
    auvmpc_autopilot_measurement m;
    fixture_measure(v->x, &v->current, &m);
    w[0] = m.water_velocity[0];
    w[1] = m.water_velocity[1];
}

static void noisy_state(const vehicle *v, auvmpc_real z[AUVMPC_NX], auvmpc_real w[2])
{
    water_track(v, w);
    z[AUVMPC_X] = v->x[AUVMPC_X] + (auvmpc_real)gauss(sigma_position);
    z[AUVMPC_Y] = v->x[AUVMPC_Y] + (auvmpc_real)gauss(sigma_position);
    z[AUVMPC_PSI] = v->x[AUVMPC_PSI] + (auvmpc_real)gauss(sigma_heading);
    z[AUVMPC_U] = v->x[AUVMPC_U] + (auvmpc_real)gauss(sigma_velocity);
    z[AUVMPC_V] = v->x[AUVMPC_V] + (auvmpc_real)gauss(sigma_velocity);
    z[AUVMPC_R] = v->x[AUVMPC_R] + (auvmpc_real)gauss(sigma_yaw_rate);
    w[0] += (auvmpc_real)gauss(sigma_velocity);
    w[1] += (auvmpc_real)gauss(sigma_velocity);
}

static void start_vehicle(vehicle *v, double current_speed, double current_direction)
{
    memset(v, 0, sizeof *v);
    v->x[AUVMPC_U] = AUVMPC_R(1.8);
    v->current.speed = (auvmpc_real)current_speed;
    v->current.direction = (auvmpc_real)current_direction;
}

static void advance(vehicle *v, const auvmpc_real in[AUVMPC_NU])
{
    CHECK_STATUS(auvmpc_model_plant_rk4_step(&model, v->x, in, &v->current, DT, v->x),
                 AUVMPC_STATUS_OK);
}

static void new_filter(auvmpc_navigation *f)
{
    auvmpc_navigation_settings s;
    CHECK_STATUS(auvmpc_navigation_settings_default(&s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_init(f, &s), AUVMPC_STATUS_OK);
}

/* ---- settings ---------------------------------------------------------------------------- */

static void refused(const auvmpc_navigation_settings *s, auvmpc_status status, int field)
{
    auvmpc_status_detail d;
    auvmpc_navigation f;
    memset(&d, 0, sizeof d);
    CHECK_STATUS(auvmpc_navigation_settings_validate(s, &d), status);
    CHECK(d.field == field);
    memset(&f, 0x5a, sizeof f);
    CHECK_STATUS(auvmpc_navigation_init(&f, s), status);
}

static void test_settings(void)
{
    auvmpc_navigation_settings s, bad;
    auvmpc_status_detail d;
    CHECK_STATUS(auvmpc_navigation_settings_default(&s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_settings_validate(&s, &d), AUVMPC_STATUS_OK);
    CHECK(d.field == AUVMPC_FIELD_NONE);
    CHECK(s.enabled == 1);
    bad = s;
    bad.enabled = 2;
    refused(&bad, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_NAVIGATION_ENABLED);
    bad = s;
    bad.sigma_position = AUVMPC_R(0.0);
    refused(&bad, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_SIGMA_POSITION);
    bad = s;
    bad.sigma_heading = AUVMPC_BIG * AUVMPC_R(10.0);
    refused(&bad, AUVMPC_STATUS_NON_FINITE, AUVMPC_FIELD_NAVIGATION_SIGMA_HEADING);
    bad = s;
    bad.accel_yaw = AUVMPC_R(-1.0);
    refused(&bad, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_ACCEL_YAW);
    bad = s;
    bad.current_walk = AUVMPC_R(1.0e13); /* its square would overflow float */
    refused(&bad, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_CURRENT_WALK);
    bad = s;
    bad.gate = AUVMPC_R(0.0);
    refused(&bad, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_GATE);
    bad = s;
    bad.gate_reset = 0;
    refused(&bad, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_GATE_RESET);
    /* the first refused field in declaration order */
    bad.sigma_velocity = AUVMPC_R(-1.0);
    refused(&bad, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_NAVIGATION_SIGMA_VELOCITY);
}

/* ---- convergence, noise, current ---------------------------------------------------------- */

/* Flies @p steps periods with the rudders at @p rudder_deg (both, opposite: a turn), the filter
 * correcting with the noisy state and its water track; from step @p from on accumulates the
 * squared errors of the measurement and of the estimate (position, heading, yaw rate) and of
 * the estimated current. */
typedef struct errors {
    double meas_pos, est_pos, meas_psi, est_psi, meas_r, est_r, current, n;
} errors;

static void fly(auvmpc_navigation *f, vehicle *v, int steps, int from, double rudder_deg,
                errors *e)
{
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(127.7), (auvmpc_real)(-rudder_deg * DEG),
                                       (auvmpc_real)(rudder_deg * DEG)};
    int k;
    memset(e, 0, sizeof *e);
    for (k = 0; k < steps; ++k) {
        auvmpc_real z[AUVMPC_NX], w[2], est[AUVMPC_NX], c[2];
        double dx, dy, cn, ce;
        advance(v, in);
        CHECK_STATUS(auvmpc_navigation_predict(f, &model, in, DT), AUVMPC_STATUS_OK);
        noisy_state(v, z, w);
        CHECK_STATUS(auvmpc_navigation_correct_state(f, z, w), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_navigation_estimate(f, est, c), AUVMPC_STATUS_OK);
        if (k < from) {
            continue;
        }
        dx = (double)z[AUVMPC_X] - (double)v->x[AUVMPC_X];
        dy = (double)z[AUVMPC_Y] - (double)v->x[AUVMPC_Y];
        e->meas_pos += dx * dx + dy * dy;
        dx = (double)est[AUVMPC_X] - (double)v->x[AUVMPC_X];
        dy = (double)est[AUVMPC_Y] - (double)v->x[AUVMPC_Y];
        e->est_pos += dx * dx + dy * dy;
        dx = (double)z[AUVMPC_PSI] - (double)v->x[AUVMPC_PSI];
        e->meas_psi += dx * dx;
        dx = (double)est[AUVMPC_PSI] - (double)v->x[AUVMPC_PSI];
        e->est_psi += dx * dx;
        dx = (double)z[AUVMPC_R] - (double)v->x[AUVMPC_R];
        e->meas_r += dx * dx;
        dx = (double)est[AUVMPC_R] - (double)v->x[AUVMPC_R];
        e->est_r += dx * dx;
        cn = (double)v->current.speed * cos((double)v->current.direction);
        ce = (double)v->current.speed * sin((double)v->current.direction);
        e->current += ((double)c[0] - cn) * ((double)c[0] - cn) +
                      ((double)c[1] - ce) * ((double)c[1] - ce);
        e->n += 1.0;
    }
    e->meas_pos = sqrt(e->meas_pos / e->n);
    e->est_pos = sqrt(e->est_pos / e->n);
    e->meas_psi = sqrt(e->meas_psi / e->n);
    e->est_psi = sqrt(e->est_psi / e->n);
    e->meas_r = sqrt(e->meas_r / e->n);
    e->est_r = sqrt(e->est_r / e->n);
    e->current = sqrt(e->current / e->n);
}

static void test_wrong_start(void)
{
    auvmpc_navigation f;
    vehicle v;
    errors e;
    auvmpc_real x0[AUVMPC_NX];
    int i;
    (void)auvmpc_sim_rng_seed(&rng, 11ULL);
    start_vehicle(&v, 0.2, 60.0 * DEG);
    new_filter(&f);
    /* 30 m and 20 deg off, no current, standing still: every channel far outside its gate */
    for (i = 0; i < AUVMPC_NX; ++i) {
        x0[i] = v.x[i];
    }
    x0[AUVMPC_X] += AUVMPC_R(30.0);
    x0[AUVMPC_Y] -= AUVMPC_R(20.0);
    x0[AUVMPC_PSI] += (auvmpc_real)(20.0 * DEG);
    x0[AUVMPC_U] = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_navigation_start(&f, x0, NULL), AUVMPC_STATUS_OK);
    /* the gate holds the first measurements, reopens each channel after gate_reset (2 s), and
     * from 20 s on the errors are those of a filter started right (test_noise_reduction:
     * 0.11 m, 0.10 deg, 0.004 m/s) */
    fly(&f, &v, 200, 200, 0.0, &e);
    CHECK(f.rejected > 0u);
    fly(&f, &v, 1000, 0, 0.0, &e);
    printf("  wrong start (30 m, 20 deg, at rest, no current): from 20 to 120 s position rms "
           "%.3f m, heading %.3f deg, current %.4f m/s; %u rejected\n", e.est_pos,
           e.est_psi / DEG, e.current, f.rejected);
    CHECK(e.est_pos < 0.3);
    CHECK(e.est_psi < 0.2 * DEG);
    CHECK(e.current < 0.01);
}

/* The reduction factors on a straight leg and in a steady turn (rudders 10 deg), measured with
 * this seed: pinned within what the real type moves them (double: the rounding of libm, 1e-6
 * relative; float: the same draws rounded to float and float arithmetic, measured 0.5 % on
 * the position, so 3 %), and each above the least the filter must do. */
static void test_noise_reduction(void)
{
    const double rel = AUVMPC_USE_FLOAT ? 0.03 : 1e-6;
    auvmpc_navigation f;
    vehicle v;
    errors e;
    auvmpc_real x0[AUVMPC_NX], w[2];
    (void)auvmpc_sim_rng_seed(&rng, 7ULL);
    start_vehicle(&v, 0.2, -157.0 * DEG);
    new_filter(&f);
    noisy_state(&v, x0, w);
    CHECK_STATUS(auvmpc_navigation_start(&f, x0, w), AUVMPC_STATUS_OK);
    fly(&f, &v, 600, 600, 0.0, &e); /* settle for 60 s */
    fly(&f, &v, 3000, 0, 0.0, &e);
    printf("  straight leg: position rms %.3f -> %.3f m (x %.2f), heading %.3f -> %.3f deg "
           "(x %.2f), yaw rate %.3f -> %.3f deg/s, current %.4f m/s\n", e.meas_pos, e.est_pos,
           e.meas_pos / e.est_pos, e.meas_psi / DEG, e.est_psi / DEG, e.meas_psi / e.est_psi,
           e.meas_r / DEG, e.est_r / DEG, e.current);
    CHECK(e.meas_pos / e.est_pos > 4.0);
    CHECK(e.meas_psi / e.est_psi > 3.0);
    CHECK(e.est_r < e.meas_r);
    CHECK(e.current < 0.005);
    CHECK_CLOSE(e.meas_pos / e.est_pos, STRAIGHT_POSITION_FACTOR,
                rel * STRAIGHT_POSITION_FACTOR);
    CHECK_CLOSE(e.meas_psi / e.est_psi, STRAIGHT_HEADING_FACTOR, rel * STRAIGHT_HEADING_FACTOR);

    fly(&f, &v, 3000, 300, 10.0, &e); /* a steady turn after 30 s of entry */
    printf("  turn:         position rms %.3f -> %.3f m (x %.2f), heading %.3f -> %.3f deg "
           "(x %.2f), yaw rate %.3f -> %.3f deg/s, current %.4f m/s\n", e.meas_pos, e.est_pos,
           e.meas_pos / e.est_pos, e.meas_psi / DEG, e.est_psi / DEG, e.meas_psi / e.est_psi,
           e.meas_r / DEG, e.est_r / DEG, e.current);
    CHECK(e.meas_pos / e.est_pos > 3.0);
    CHECK(e.meas_psi / e.est_psi > 2.0);
    CHECK(e.est_r < e.meas_r);
    CHECK(e.current < 0.01);
    CHECK_CLOSE(e.meas_pos / e.est_pos, TURN_POSITION_FACTOR, rel * TURN_POSITION_FACTOR);
    CHECK_CLOSE(e.meas_psi / e.est_psi, TURN_HEADING_FACTOR, rel * TURN_HEADING_FACTOR);
}

/* A constant current from the water track alone, from a start that knows none. */
static void test_current(void)
{
    auvmpc_navigation f;
    vehicle v;
    errors e;
    auvmpc_real x0[AUVMPC_NX], w[2];
    (void)auvmpc_sim_rng_seed(&rng, 3ULL);
    start_vehicle(&v, 0.3, 100.0 * DEG);
    new_filter(&f);
    noisy_state(&v, x0, w);
    CHECK_STATUS(auvmpc_navigation_start(&f, x0, NULL), AUVMPC_STATUS_OK);
    fly(&f, &v, 3000, 1800, 3.0, &e);
    printf("  current 0.3 m/s: rms error %.4f m/s over the last 120 s\n", e.current);
    /* DVL 0.02 m/s at 10 Hz, current walk 0.002 m/s/sqrt(s): a few mm/s */
    CHECK(e.current < 0.006);
}

/* A wild position (a 50 m jump) is gated, counted and leaves the estimate where it was; a jump
 * that persists (the vehicle really is elsewhere) reopens the channel after gate_reset. */
static void test_gate(void)
{
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(127.7), AUVMPC_R(0.0), AUVMPC_R(0.0)};
    auvmpc_navigation f;
    vehicle v;
    errors e;
    auvmpc_real x0[AUVMPC_NX], w[2], z[AUVMPC_NX], before[AUVMPC_NX], after[AUVMPC_NX];
    unsigned int rejected;
    int k;
    (void)auvmpc_sim_rng_seed(&rng, 5ULL);
    start_vehicle(&v, 0.1, 0.0);
    new_filter(&f);
    noisy_state(&v, x0, w);
    CHECK_STATUS(auvmpc_navigation_start(&f, x0, w), AUVMPC_STATUS_OK);
    fly(&f, &v, 600, 0, 0.0, &e);
    rejected = f.rejected;
    advance(&v, in);
    CHECK_STATUS(auvmpc_navigation_predict(&f, &model, in, DT), AUVMPC_STATUS_OK);
    noisy_state(&v, z, w);
    z[AUVMPC_X] += AUVMPC_R(50.0);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, before, NULL), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_correct_state(&f, z, w), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_navigation_estimate(&f, after, NULL), AUVMPC_STATUS_OK);
    CHECK(f.rejected == rejected + 1u);
    CHECK(fabs((double)after[AUVMPC_X] - (double)before[AUVMPC_X]) < 0.1);
    /* the jump persists: reopened after gate_reset rejections in a row, then followed */
    for (k = 0; k < f.settings.gate_reset + 20; ++k) {
        advance(&v, in);
        CHECK_STATUS(auvmpc_navigation_predict(&f, &model, in, DT), AUVMPC_STATUS_OK);
        noisy_state(&v, z, w);
        z[AUVMPC_X] += AUVMPC_R(50.0);
        CHECK_STATUS(auvmpc_navigation_correct_state(&f, z, w), AUVMPC_STATUS_OK);
    }
    CHECK_STATUS(auvmpc_navigation_estimate(&f, after, NULL), AUVMPC_STATUS_OK);
    CHECK(fabs((double)after[AUVMPC_X] - ((double)v.x[AUVMPC_X] + 50.0)) < 5.0);
    CHECK(f.rejected == rejected + (unsigned int)f.settings.gate_reset - 1u);
}

/* Raw sensors: fixes of 2 m at 1 Hz (none in between), compass, gyro, DVL. */
static void test_sensors(void)
{
    const auvmpc_real in[AUVMPC_NU] = {AUVMPC_R(127.7), AUVMPC_R(-0.05), AUVMPC_R(0.05)};
    auvmpc_navigation f;
    vehicle v;
    auvmpc_real x0[AUVMPC_NX], w[2], est[AUVMPC_NX], c[2];
    double sq = 0.0, n = 0.0;
    int k;
    (void)auvmpc_sim_rng_seed(&rng, 9ULL);
    start_vehicle(&v, 0.2, 1.0);
    new_filter(&f);
    noisy_state(&v, x0, w);
    CHECK_STATUS(auvmpc_navigation_start(&f, x0, w), AUVMPC_STATUS_OK);
    for (k = 0; k < 6000; ++k) {
        auvmpc_navigation_sensors m;
        auvmpc_real truth_w[2];
        advance(&v, in);
        water_track(&v, truth_w);
        CHECK_STATUS(auvmpc_navigation_predict(&f, &model, in, DT), AUVMPC_STATUS_OK);
        memset(&m, 0, sizeof m);
        m.position_valid = k % 10 == 0;
        m.position[0] = v.x[AUVMPC_X] + (auvmpc_real)gauss(2.0);
        m.position[1] = v.x[AUVMPC_Y] + (auvmpc_real)gauss(2.0);
        m.heading = v.x[AUVMPC_PSI] + (auvmpc_real)gauss(sigma_heading);
        m.yaw_rate = v.x[AUVMPC_R] + (auvmpc_real)gauss(sigma_yaw_rate);
        m.bottom_valid = 1;
        m.bottom_velocity[0] = v.x[AUVMPC_U] + (auvmpc_real)gauss(sigma_velocity);
        m.bottom_velocity[1] = v.x[AUVMPC_V] + (auvmpc_real)gauss(sigma_velocity);
        m.water_valid = 1;
        m.water_velocity[0] = truth_w[0] + (auvmpc_real)gauss(sigma_velocity);
        m.water_velocity[1] = truth_w[1] + (auvmpc_real)gauss(sigma_velocity);
        CHECK_STATUS(auvmpc_navigation_correct_sensors(&f, &m), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_navigation_estimate(&f, est, c), AUVMPC_STATUS_OK);
        if (k >= 1200) {
            const double dx = (double)est[AUVMPC_X] - (double)v.x[AUVMPC_X];
            const double dy = (double)est[AUVMPC_Y] - (double)v.x[AUVMPC_Y];
            sq += dx * dx + dy * dy;
            n += 1.0;
        }
    }
    printf("  raw sensors, fixes 2 m at 1 Hz: position rms %.3f m (a fix: %.3f m)\n",
           sqrt(sq / n), 2.0 * sqrt(2.0));
    CHECK(sqrt(sq / n) < 1.0);
}

int main(void)
{
    model = fixture_model();
    printf("sizeof(auvmpc_navigation) = %u bytes\n", (unsigned)sizeof(auvmpc_navigation));
    test_settings();
    test_wrong_start();
    test_noise_reduction();
    test_current();
    test_gate();
    test_sensors();
    return check_report("test_navigation");
}
