/* The simulated world (sim.h, "The world around the controller"): each element checked against
 * an independent computation. The generator against splitmix64's published outputs; the noise
 * against its stated sigma (within sampling error) and its seed; the actuators against the
 * closed-form lag and ramp; a plant scale factor and the thrust gain against the steady surge
 * speed of the quadratic resistance; an ideal world against auvmpc_sim_run, sample for sample.
 * (Argument refusals: test_arguments_mission.c.) */
#include <string.h>

#include "auvmpc/sim.h"
#include "check.h"
#include "fixture.h"

#define MAX_SAMPLES 30000
#define DRAWS 40000

static auvmpc_autopilot autopilot;
static auvmpc_sim_sample samples_a[MAX_SAMPLES];
static auvmpc_sim_sample samples_b[MAX_SAMPLES];

/* Relative tolerance of the real type for comparisons of computed values. */
static double tol(double scale) { return 64.0 * (double)AUVMPC_EPS * scale; }

static void test_rng(void)
{
    /* splitmix64 reference outputs for seed 0 (Vigna's splitmix64.c) */
    static const unsigned long long expected[3] = {0xE220A8397B1DCDAFULL, 0x6E789E6AA1B965F4ULL,
                                                   0x06C45D188009454FULL};
    auvmpc_sim_rng rng, again;
    unsigned long long v = 0, w = 0;
    double sum = 0.0, sum_sq = 0.0, lo = 1.0, hi = 0.0;
    int i, differ = 0;
    CHECK_STATUS(auvmpc_sim_rng_seed(&rng, 0ULL), AUVMPC_STATUS_OK);
    for (i = 0; i < 3; ++i) {
        CHECK_STATUS(auvmpc_sim_rng_next(&rng, &v), AUVMPC_STATUS_OK);
        CHECK(v == expected[i]);
    }

    /* the same seed, the same stream; another seed, another stream */
    (void)auvmpc_sim_rng_seed(&rng, 12345ULL);
    (void)auvmpc_sim_rng_seed(&again, 12345ULL);
    for (i = 0; i < 100; ++i) {
        (void)auvmpc_sim_rng_next(&rng, &v);
        (void)auvmpc_sim_rng_next(&again, &w);
        CHECK(v == w);
    }
    (void)auvmpc_sim_rng_seed(&again, 12346ULL);
    (void)auvmpc_sim_rng_seed(&rng, 12345ULL);
    for (i = 0; i < 100; ++i) {
        (void)auvmpc_sim_rng_next(&rng, &v);
        (void)auvmpc_sim_rng_next(&again, &w);
        differ += v != w;
    }
    CHECK(differ == 100);

    /* uniform in (0, 1): mean 1/2, variance 1/12 */
    for (i = 0; i < DRAWS; ++i) {
        auvmpc_real u = 0;
        CHECK_STATUS(auvmpc_sim_rng_uniform(&rng, &u), AUVMPC_STATUS_OK);
        sum += (double)u;
        sum_sq += (double)u * (double)u;
        lo = (double)u < lo ? (double)u : lo;
        hi = (double)u > hi ? (double)u : hi;
    }
    CHECK(lo > 0.0 && hi < 1.0);
    CHECK_CLOSE(sum / DRAWS, 0.5, 5.0 * sqrt(1.0 / 12.0 / DRAWS));
    CHECK_CLOSE(sum_sq / DRAWS - (sum / DRAWS) * (sum / DRAWS), 1.0 / 12.0, 0.002);

    /* standard normal: mean 0, variance 1 within 5 standard errors, kurtosis 3 */
    sum = sum_sq = 0.0;
    {
        double sum_4 = 0.0;
        for (i = 0; i < DRAWS; ++i) {
            auvmpc_real n = 0;
            CHECK_STATUS(auvmpc_sim_rng_normal(&rng, &n), AUVMPC_STATUS_OK);
            sum += (double)n;
            sum_sq += (double)n * (double)n;
            sum_4 += (double)n * (double)n * (double)n * (double)n;
        }
        CHECK_CLOSE(sum / DRAWS, 0.0, 5.0 / sqrt((double)DRAWS));
        CHECK_CLOSE(sum_sq / DRAWS, 1.0, 5.0 * sqrt(2.0 / DRAWS));
        CHECK_CLOSE(sum_4 / DRAWS, 3.0, 5.0 * sqrt(96.0 / DRAWS));
    }
}

/* The refusal names the field and the rule (auvmpc_status_detail). */
static void check_refusal(const auvmpc_sim_world_settings *w, auvmpc_status status, int field,
                          int rule)
{
    auvmpc_status_detail detail;
    memset(&detail, 0x5a, sizeof detail);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(w, &detail), status);
    CHECK(detail.field == field && detail.rule == rule && detail.index == -1);
}

static void test_validate_detail(void)
{
    auvmpc_sim_world_settings w;
    auvmpc_status_detail detail;
    (void)auvmpc_sim_world_settings_default(&w);
    memset(&detail, 0x5a, sizeof detail);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, &detail), AUVMPC_STATUS_OK);
    CHECK(detail.field == AUVMPC_FIELD_NONE && detail.rule == AUVMPC_RULE_NONE);
    w.rudder_tau = AUVMPC_R(-1.0);
    check_refusal(&w, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_SIM_WORLD_RUDDER_TAU,
                  AUVMPC_RULE_NON_NEGATIVE);
    w.thrust_gain = AUVMPC_R(0.0); /* an earlier field: reported first */
    check_refusal(&w, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_SIM_WORLD_THRUST_GAIN,
                  AUVMPC_RULE_POSITIVE);
    (void)auvmpc_sim_world_settings_default(&w);
    w.heading_bias = AUVMPC_BIG * AUVMPC_R(2.0);
    check_refusal(&w, AUVMPC_STATUS_NON_FINITE, AUVMPC_FIELD_SIM_WORLD_HEADING_BIAS,
                  AUVMPC_RULE_FINITE);
    (void)auvmpc_sim_world_settings_default(&w);
    w.fix_dropout = AUVMPC_R(1.5);
    memset(&detail, 0x5a, sizeof detail);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, &detail), AUVMPC_STATUS_OUT_OF_DOMAIN);
    CHECK(detail.field == AUVMPC_FIELD_SIM_WORLD_FIX_DROPOUT &&
          detail.rule == AUVMPC_RULE_CLOSED_RANGE);
    CHECK_CLOSE(detail.low, 0.0, 0.0);
    CHECK_CLOSE(detail.high, 1.0, 0.0);
    (void)auvmpc_sim_world_settings_default(&w);
    w.raw_sensors = 2;
    check_refusal(&w, AUVMPC_STATUS_INVALID_ARGUMENT, AUVMPC_FIELD_SIM_WORLD_RAW_SENSORS,
                  AUVMPC_RULE_FLAG);
    w.raw_sensors = 1;
    w.noise_position = AUVMPC_R(0.5);
    w.fix_period = AUVMPC_R(1.0);
    check_refusal(&w, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_SIM_WORLD_RAW_SENSORS,
                  AUVMPC_RULE_NOT_WITH_STATE_NOISE);
    w.noise_position = AUVMPC_R(0.0);
    w.fix_period = AUVMPC_R(0.0);
    check_refusal(&w, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_SIM_WORLD_FIX_PERIOD,
                  AUVMPC_RULE_POSITIVE);
}

static void test_validate(void)
{
    auvmpc_sim_world_settings w;
    CHECK_STATUS(auvmpc_sim_world_settings_default(&w), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OK);
    w.noise_position = AUVMPC_R(-0.1);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    (void)auvmpc_sim_world_settings_default(&w);
    w.rudder_tau = AUVMPC_R(-1.0);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    (void)auvmpc_sim_world_settings_default(&w);
    w.thrust_gain = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    (void)auvmpc_sim_world_settings_default(&w);
    w.thrust_tau = AUVMPC_BIG * AUVMPC_R(2.0);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_NON_FINITE);
    (void)auvmpc_sim_world_settings_default(&w);
    w.raw_sensors = 1;
    w.fix_period = AUVMPC_R(1.0);
    w.fix_dropout = AUVMPC_R(1.5);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    w.fix_dropout = AUVMPC_R(0.1);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OK);
    w.noise_heading = AUVMPC_R(0.01); /* state noise and raw sensors both */
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    w.noise_heading = AUVMPC_R(0.0);
    w.fix_period = AUVMPC_R(0.0);
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_OUT_OF_DOMAIN);
    w.raw_sensors = 2;
    CHECK_STATUS(auvmpc_sim_world_settings_validate(&w, NULL), AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* The delivered rudder never moves faster than its limit and follows its lag. */
static void test_actuators(void)
{
    const double h = 0.05, rate = 10.0 * 3.14159265358979323846 / 180.0, tau = 0.2;
    const auvmpc_real cmd[AUVMPC_NU] = {AUVMPC_R(100.0), AUVMPC_R(0.2), AUVMPC_R(-0.25)};
    const auvmpc_real zero[AUVMPC_NU] = {AUVMPC_R(50.0), AUVMPC_R(0.0), AUVMPC_R(0.0)};
    auvmpc_sim_world_settings w;
    auvmpc_sim_world_state s;
    auvmpc_real in[AUVMPC_NU];
    double prev[AUVMPC_NU];
    int k, j;

    /* lag only: y_k = u + (y_0 - u) exp(-k h / tau), the closed form of the first-order lag */
    (void)auvmpc_sim_world_settings_default(&w);
    w.rudder_tau = (auvmpc_real)tau;
    w.thrust_tau = AUVMPC_R(1.0);
    w.thrust_gain = AUVMPC_R(0.9);
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_world_actuate(&w, &s, zero, (auvmpc_real)h, in), AUVMPC_STATUS_OK);
    CHECK_CLOSE(in[0], 0.9 * 50.0, tol(50.0)); /* the first command is delivered at once */
    CHECK_CLOSE(in[1], 0.0, 0.0);
    for (k = 1; k <= 60; ++k) {
        const double decay = exp(-(double)k * h / tau), decay_t = exp(-(double)k * h / 1.0);
        CHECK_STATUS(auvmpc_sim_world_actuate(&w, &s, cmd, (auvmpc_real)h, in), AUVMPC_STATUS_OK);
        CHECK_CLOSE(in[1], 0.2 * (1.0 - decay), tol(1.0));
        CHECK_CLOSE(in[2], -0.25 * (1.0 - decay), tol(1.0));
        CHECK_CLOSE(in[0], 0.9 * (100.0 + (50.0 - 100.0) * decay_t), tol(100.0));
    }

    /* rate only: a ramp at the limit, min(k rate h, u) */
    (void)auvmpc_sim_world_settings_default(&w);
    w.rudder_rate = (auvmpc_real)rate;
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_OK);
    (void)auvmpc_sim_world_actuate(&w, &s, zero, (auvmpc_real)h, in);
    for (k = 1; k <= 60; ++k) {
        const double ramp = (double)k * rate * h;
        (void)auvmpc_sim_world_actuate(&w, &s, cmd, (auvmpc_real)h, in);
        CHECK_CLOSE(in[1], ramp < 0.2 ? ramp : 0.2, tol(1.0));
        CHECK_CLOSE(in[2], ramp < 0.25 ? -ramp : -0.25, tol(1.0));
        CHECK_CLOSE(in[0], 100.0, 0.0); /* thrust: no lag, no limit, exactly the command */
    }

    /* both, with commands jumping every few steps: the rate never exceeds the limit */
    w.rudder_tau = (auvmpc_real)tau;
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_OK);
    (void)auvmpc_sim_world_actuate(&w, &s, zero, (auvmpc_real)h, in);
    for (j = 0; j < AUVMPC_NU; ++j) {
        prev[j] = (double)in[j];
    }
    for (k = 0; k < 2000; ++k) {
        const auvmpc_real sign = (k / 37) % 2 ? AUVMPC_R(1.0) : AUVMPC_R(-1.0);
        const auvmpc_real c[AUVMPC_NU] = {AUVMPC_R(80.0), sign * AUVMPC_R(0.26),
                                          sign * AUVMPC_R(0.01) * (auvmpc_real)(k % 29)};
        (void)auvmpc_sim_world_actuate(&w, &s, c, (auvmpc_real)h, in);
        for (j = 1; j < AUVMPC_NU; ++j) {
            CHECK(fabs((double)in[j] - prev[j]) <= rate * h * (1.0 + 1e-5) + tol(1.0));
            prev[j] = (double)in[j];
        }
    }
}

/* State noise: the stated sigma per axis (within sampling error), reproducible from the seed. */
static void test_noise(void)
{
    const double sigma[8] = {0.5, 0.5, 0.00872664626, 0.02, 0.02, 0.00349065850, 0.02, 0.02};
    auvmpc_sim_world_settings w;
    auvmpc_sim_world_state s, again;
    double sum[8] = {0}, sum_sq[8] = {0}, cross = 0.0;
    int k, j, same = 1, differ = 0;
    (void)auvmpc_sim_world_settings_default(&w);
    w.noise_position = (auvmpc_real)sigma[0];
    w.noise_heading = (auvmpc_real)sigma[2];
    w.noise_velocity = (auvmpc_real)sigma[3];
    w.noise_yaw_rate = (auvmpc_real)sigma[5];
    w.seed = 7ULL;
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_world_start(&w, &again), AUVMPC_STATUS_OK);
    for (k = 0; k < DRAWS; ++k) {
        auvmpc_autopilot_measurement m, n;
        double e[8];
        memset(&m, 0, sizeof m);
        m.state[AUVMPC_X] = AUVMPC_R(100.0);
        m.state[AUVMPC_PSI] = AUVMPC_R(1.0);
        m.state[AUVMPC_U] = AUVMPC_R(1.8);
        m.has_water_velocity = 1;
        m.water_velocity[0] = AUVMPC_R(1.7);
        n = m;
        CHECK_STATUS(auvmpc_sim_world_measure(&w, &s, &m), AUVMPC_STATUS_OK);
        (void)auvmpc_sim_world_measure(&w, &again, &n);
        same = same && memcmp(&m, &n, sizeof m) == 0;
        e[0] = (double)m.state[0] - 100.0;
        e[1] = (double)m.state[1];
        e[2] = (double)m.state[2] - (double)AUVMPC_R(1.0);
        e[3] = (double)m.state[3] - (double)AUVMPC_R(1.8);
        e[4] = (double)m.state[4];
        e[5] = (double)m.state[5];
        e[6] = (double)m.water_velocity[0] - (double)AUVMPC_R(1.7);
        e[7] = (double)m.water_velocity[1];
        for (j = 0; j < 8; ++j) {
            sum[j] += e[j];
            sum_sq[j] += e[j] * e[j];
        }
        cross += e[0] * e[1];
    }
    CHECK(same);
    for (j = 0; j < 8; ++j) {
        const double sd = sqrt(sum_sq[j] / DRAWS);
        /* 5 standard errors of the mean and of the standard deviation (sigma / sqrt(2 n)),
         * plus the rounding of a float state of 100 m */
        CHECK_CLOSE(sum[j] / DRAWS, 0.0, 5.0 * sigma[j] / sqrt((double)DRAWS) + tol(100.0));
        CHECK_CLOSE(sd, sigma[j], 5.0 * sigma[j] / sqrt(2.0 * DRAWS) + tol(100.0));
    }
    /* x and y independent: correlation within 5 / sqrt(n) */
    CHECK(fabs(cross / DRAWS) / (sigma[0] * sigma[0]) < 5.0 / sqrt((double)DRAWS));

    /* another seed: other samples */
    w.seed = 8ULL;
    (void)auvmpc_sim_world_start(&w, &again);
    w.seed = 7ULL;
    (void)auvmpc_sim_world_start(&w, &s);
    for (k = 0; k < 100; ++k) {
        auvmpc_autopilot_measurement m, n;
        memset(&m, 0, sizeof m);
        n = m;
        (void)auvmpc_sim_world_measure(&w, &s, &m);
        (void)auvmpc_sim_world_measure(&w, &again, &n);
        differ += memcmp(&m.state[0], &n.state[0], sizeof m.state[0]) != 0;
    }
    CHECK(differ == 100);

    /* no noise: the measurement is untouched */
    {
        auvmpc_autopilot_measurement m, n;
        (void)auvmpc_sim_world_settings_default(&w);
        (void)auvmpc_sim_world_start(&w, &s);
        memset(&m, 0, sizeof m);
        m.state[AUVMPC_X] = AUVMPC_R(3.0);
        n = m;
        (void)auvmpc_sim_world_measure(&w, &s, &m);
        CHECK(memcmp(&m, &n, sizeof m) == 0);
    }
}

/* Raw sensors: a fix every period, lost at the dropout rate; compass bias; sigmas. */
static void test_raw_sensors(void)
{
    const int steps = 50000;
    const auvmpc_real x[AUVMPC_NX] = {AUVMPC_R(10.0), AUVMPC_R(-5.0), AUVMPC_R(0.5),
                                      AUVMPC_R(1.8), AUVMPC_R(0.1), AUVMPC_R(0.01)};
    const auvmpc_real water[2] = {AUVMPC_R(1.7), AUVMPC_R(0.05)};
    auvmpc_sim_world_settings w;
    auvmpc_sim_world_state s;
    auvmpc_sim_raw raw;
    double fix_sq = 0.0, head = 0.0, head_sq = 0.0;
    int k, due = 0, valid = 0;
    (void)auvmpc_sim_world_settings_default(&w);
    w.raw_sensors = 1;
    w.fix_sigma = AUVMPC_R(2.0);
    w.fix_period = AUVMPC_R(1.0);
    w.fix_dropout = AUVMPC_R(0.1);
    w.heading_sigma = AUVMPC_R(0.01);
    w.heading_bias = AUVMPC_R(0.02);
    w.gyro_sigma = AUVMPC_R(0.003);
    w.dvl_sigma = AUVMPC_R(0.02);
    w.seed = 3ULL;
    CHECK_STATUS(auvmpc_sim_world_start(&w, &s), AUVMPC_STATUS_OK);
    for (k = 0; k < steps; ++k) {
        CHECK_STATUS(auvmpc_sim_world_sense(&w, &s, x, water, AUVMPC_R(0.1), &raw),
                     AUVMPC_STATUS_OK);
        due += raw.position_due;
        if (raw.position_valid) {
            ++valid;
            fix_sq += ((double)raw.position[0] - 10.0) * ((double)raw.position[0] - 10.0);
        }
        head += (double)raw.heading - (double)x[AUVMPC_PSI];
        head_sq += ((double)raw.heading - (double)x[AUVMPC_PSI] - 0.02) *
                   ((double)raw.heading - (double)x[AUVMPC_PSI] - 0.02);
    }
    /* one fix per second of the 5000 s (float time steps may add or drop one) */
    CHECK(due - steps / 10 <= 2 && steps / 10 - due <= 2);
    CHECK(due == s.fixes && due - valid == s.dropouts);
    CHECK_CLOSE((double)(due - valid) / due, 0.1, 5.0 * sqrt(0.09 / due));
    CHECK_CLOSE(sqrt(fix_sq / valid), 2.0, 5.0 * 2.0 / sqrt(2.0 * valid));
    CHECK_CLOSE(head / steps, 0.02, 5.0 * 0.01 / sqrt((double)steps));
    CHECK_CLOSE(sqrt(head_sq / steps), 0.01, 5.0 * 0.01 / sqrt(2.0 * steps));
}

/* A plant scale factor and a thrust gain change the steady speed as the model predicts:
 * D u^2 - X_u u = gain F (tanh(10 u) = 1 at cruise), solved by the quadratic formula. */
static void test_plant_scale(void)
{
    const double scale = 1.2, gain = 0.9, thrust = 127.7;
    auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model plant;
    auvmpc_sim_world_settings w;
    auvmpc_sim_world_state s;
    const auvmpc_real cmd[AUVMPC_NU] = {(auvmpc_real)thrust, AUVMPC_R(0.0), AUVMPC_R(0.0)};
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real predicted = 0;
    double d, xu, expected;
    int k;
    p.D_quad *= (auvmpc_real)scale;
    CHECK_STATUS(auvmpc_model_init(&plant, &p), AUVMPC_STATUS_OK);
    d = (double)p.D_quad;
    xu = -(double)p.X_u;
    expected = (-xu + sqrt(xu * xu + 4.0 * d * gain * thrust)) / (2.0 * d);
    CHECK_STATUS(auvmpc_model_steady_surge_speed(&plant, (auvmpc_real)(gain * thrust), &predicted),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(predicted, expected, 1e-4);
    (void)auvmpc_sim_world_settings_default(&w);
    w.thrust_gain = (auvmpc_real)gain;
    w.thrust_tau = AUVMPC_R(1.0);
    (void)auvmpc_sim_world_start(&w, &s);
    for (k = 0; k < 4000; ++k) { /* 400 s: about 90 surge time constants */
        auvmpc_real in[AUVMPC_NU];
        CHECK_STATUS(auvmpc_sim_world_actuate(&w, &s, cmd, AUVMPC_R(0.1), in), AUVMPC_STATUS_OK);
        CHECK_STATUS(auvmpc_model_plant_rk4_step(&plant, x, in, NULL, AUVMPC_R(0.1), x),
                     AUVMPC_STATUS_OK);
    }
    printf("  D_quad x %.1f, thrust gain %.2f at %.1f N: steady %.5f m/s, predicted %.5f "
           "(the model: 1.8)\n", scale, gain, thrust, (double)x[AUVMPC_U], expected);
    CHECK_CLOSE(x[AUVMPC_U], expected, 1e-4);
    CHECK(x[AUVMPC_U] < AUVMPC_R(1.79)); /* slower than the unscaled plant's 1.8 m/s at 127.7 N */
}

/* 1: the autopilot's own navigation filter off (raw sensors go through the run's filter). */
static int fly_filter_off = 0;

static int fly(const auvmpc_model *model, const auvmpc_model *plant,
               const auvmpc_sim_world_settings *world, auvmpc_sim_sample *samples,
               auvmpc_real duration, auvmpc_sim_result *result)
{
    auvmpc_autopilot_settings settings;
    auvmpc_sim_settings config;
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &settings);
    if (fly_filter_off) {
        settings.navigation.enabled = 0;
    }
    CHECK_STATUS(auvmpc_autopilot_init(&autopilot, model, &settings, fixture_table2,
                                       FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
    fixture_table2_sim(duration, &config);
    if (world == NULL) {
        return (int)auvmpc_sim_run(&autopilot, plant, &config, samples, MAX_SAMPLES, result);
    }
    return (int)auvmpc_sim_run_world(&autopilot, plant, &config, world, samples, MAX_SAMPLES,
                                     result);
}

static void test_ideal_world_and_seed(void)
{
    const auvmpc_model model = fixture_model();
    auvmpc_model plant = model;
    auvmpc_sim_world_settings w;
    auvmpc_sim_result ra, rb;
    int k, differ = 0;
    (void)auvmpc_sim_world_settings_default(&w);
    w.seed = 99ULL; /* a seed without noise changes nothing */
    /* the whole Table 2 mission: bit for bit the ideal run */
    CHECK_STATUS(fly(&model, &model, NULL, samples_a, AUVMPC_R(2625.0), &ra), AUVMPC_STATUS_OK);
    CHECK_STATUS(fly(&model, &plant, &w, samples_b, AUVMPC_R(2625.0), &rb), AUVMPC_STATUS_OK);
    CHECK(ra.completed == 1 && rb.completed == 1);
    CHECK(ra.samples == rb.samples && ra.steps == rb.steps);
    CHECK(memcmp(ra.status_counts, rb.status_counts, sizeof ra.status_counts) == 0);
    CHECK(fixture_same_samples(samples_a, samples_b, ra.samples));

    /* a noisy world with actuators: twice with the same seed, the same run; another seed,
     * another run */
    w.noise_position = AUVMPC_R(0.5);
    w.noise_heading = AUVMPC_DEG2RAD(AUVMPC_R(0.5));
    w.noise_velocity = AUVMPC_R(0.02);
    w.noise_yaw_rate = AUVMPC_DEG2RAD(AUVMPC_R(0.2));
    w.rudder_rate = AUVMPC_DEG2RAD(AUVMPC_R(10.0));
    w.rudder_tau = AUVMPC_R(0.2);
    w.thrust_tau = AUVMPC_R(1.0);
    w.thrust_gain = AUVMPC_R(0.95);
    w.seed = 5ULL;
    CHECK_STATUS(fly(&model, &plant, &w, samples_a, AUVMPC_R(500.0), &ra), AUVMPC_STATUS_OK);
    CHECK_STATUS(fly(&model, &plant, &w, samples_b, AUVMPC_R(500.0), &rb), AUVMPC_STATUS_OK);
    CHECK(ra.samples == rb.samples && ra.samples == 5000);
    CHECK(fixture_same_samples(samples_a, samples_b, ra.samples));
    CHECK(ra.out_of_bounds == 0 && ra.non_finite == 0);
    w.seed = 6ULL;
    CHECK_STATUS(fly(&model, &plant, &w, samples_b, AUVMPC_R(500.0), &rb), AUVMPC_STATUS_OK);
    for (k = 0; k < rb.samples && k < ra.samples; ++k) {
        differ += memcmp(&samples_a[k].inputs[AUVMPC_D2], &samples_b[k].inputs[AUVMPC_D2],
                         sizeof(auvmpc_real)) != 0;
    }
    CHECK(differ > 4000);

    /* raw sensors go to the autopilot's own navigation filter: with its filter off the run is
     * refused; with it on (the default preset) the run flies, and the estimate stays near the
     * truth */
    (void)auvmpc_sim_world_settings_default(&w);
    w.raw_sensors = 1;
    w.fix_period = AUVMPC_R(1.0);
    w.fix_sigma = AUVMPC_R(2.0);
    w.heading_sigma = AUVMPC_DEG2RAD(AUVMPC_R(0.5));
    w.gyro_sigma = AUVMPC_DEG2RAD(AUVMPC_R(0.2));
    w.dvl_sigma = AUVMPC_R(0.02);
    fly_filter_off = 1;
    CHECK_STATUS(fly(&model, &plant, &w, samples_b, AUVMPC_R(10.0), &rb),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
    fly_filter_off = 0;
    CHECK_STATUS(fly(&model, &plant, &w, samples_b, AUVMPC_R(300.0), &rb), AUVMPC_STATUS_OK);
    CHECK(rb.samples == 3000 && rb.out_of_bounds == 0 && rb.non_finite == 0);
    for (k = 0; k < rb.samples; ++k) {
        const double ex = (double)samples_b[k].state_estimate[AUVMPC_X] -
                          (double)samples_b[k].state[AUVMPC_X];
        const double ey = (double)samples_b[k].state_estimate[AUVMPC_Y] -
                          (double)samples_b[k].state[AUVMPC_Y];
        /* fixes of 2 m per axis: the estimate within 3 sigma of a fix, every step */
        CHECK(sqrt(ex * ex + ey * ey) < 6.0);
    }
    w.raw_sensors = 0;
    w.rudder_tau = AUVMPC_R(-1.0);
    CHECK_STATUS(fly(&model, &plant, &w, samples_b, AUVMPC_R(10.0), &rb),
                 AUVMPC_STATUS_OUT_OF_DOMAIN);
}

int main(void)
{
    test_rng();
    test_validate();
    test_validate_detail();
    test_actuators();
    test_noise();
    test_raw_sensors();
    test_plant_scale();
    test_ideal_world_and_seed();
    return check_report("test_world");
}
