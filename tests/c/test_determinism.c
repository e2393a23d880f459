/* Determinism and re-entrancy:
 *   - two runs of the Table 2 mission (auvmpc_sim_run) write byte-identical samples (the wall
 *     time of each step aside) and leave byte-identical autopilots;
 *   - two autopilots with different settings and missions, stepped interleaved, give exactly
 *     the outputs each gives when run alone (no hidden shared state);
 *   - an autopilot copied mid-mission (a plain struct copy) continues exactly as the original
 *     (no pointers into itself). */
#include <string.h>

#include "auvmpc/sim.h"
#include "check.h"
#include "fixture.h"

#define MAX_SAMPLES 30000
#define MAX_STEPS 27000

static auvmpc_sim_sample samples_a[MAX_SAMPLES], samples_b[MAX_SAMPLES];
static auvmpc_autopilot ap_a, ap_b, ap_c;
static auvmpc_autopilot_output trace[4][MAX_STEPS];

/* Settings are made once per kind and shared: a settings struct built on the stack carries
 * indeterminate padding bytes, which the autopilot copies (its values are all set). */
static void init_table2(auvmpc_autopilot *ap, const auvmpc_model *m, auvmpc_preset preset,
                        auvmpc_guidance_law law)
{
    static auvmpc_autopilot_settings made[2][2];
    static int ready[2][2];
    auvmpc_autopilot_settings *s = &made[preset == AUVMPC_PRESET_PAPER][law != 0];
    if (!ready[preset == AUVMPC_PRESET_PAPER][law != 0]) {
        fixture_table2_settings(preset, law, s);
        ready[preset == AUVMPC_PRESET_PAPER][law != 0] = 1;
    }
    CHECK_STATUS(auvmpc_autopilot_init(ap, m, s, fixture_table2, FIXTURE_TABLE2_COUNT),
                 AUVMPC_STATUS_OK);
}

/* A second mission: a small box, flown with pure pursuit and the paper's preset. */
static void init_box(auvmpc_autopilot *ap, const auvmpc_model *m)
{
    static const auvmpc_guidance_waypoint wp[] = {{AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.0)},
                                         {AUVMPC_R(0.0), AUVMPC_R(300.0), AUVMPC_R(170.0)},
                                         {AUVMPC_R(-200.0), AUVMPC_R(300.0), AUVMPC_R(285.0)},
                                         {AUVMPC_R(-200.0), AUVMPC_R(0.0), AUVMPC_R(455.0)},
                                         {AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(570.0)}};
    auvmpc_autopilot_settings s;
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_PAPER,
                                                  AUVMPC_GUIDANCE_PURE_PURSUIT, &s),
                 AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_autopilot_init(ap, m, &s, wp, (int)(sizeof wp / sizeof wp[0])),
                 AUVMPC_STATUS_OK);
}

static void two_runs_identical(const auvmpc_model *m)
{
    auvmpc_sim_settings c;
    auvmpc_sim_result ra, rb;
    int i, first_difference = -1;
    fixture_table2_sim(AUVMPC_R(2700.0), &c);
    init_table2(&ap_a, m, AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS);
    init_table2(&ap_b, m, AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS);
    CHECK_STATUS(auvmpc_sim_run(&ap_a, m, &c, samples_a, MAX_SAMPLES, &ra), AUVMPC_STATUS_OK);
    CHECK_STATUS(auvmpc_sim_run(&ap_b, m, &c, samples_b, MAX_SAMPLES, &rb), AUVMPC_STATUS_OK);
    for (i = 0; i < ra.samples && i < rb.samples; ++i) {
        /* the wall time of the step is the only field that may differ */
        samples_a[i].step_time_us = 0;
        samples_b[i].step_time_us = 0;
        if (first_difference < 0 && memcmp(&samples_a[i], &samples_b[i], sizeof samples_a[i])) {
            first_difference = i;
        }
    }
    printf("two runs: %d and %d samples, completed %d/%d, first differing sample %d\n",
           ra.samples, rb.samples, ra.completed, rb.completed, first_difference);
    CHECK(ra.completed == 1);
    CHECK(memcmp(&ra, &rb, sizeof ra) == 0);
    CHECK(first_difference < 0);
    CHECK(memcmp(samples_a, samples_b, sizeof samples_a) == 0);
    CHECK(memcmp(&ap_a, &ap_b, sizeof ap_a) == 0);
}

/* A plant and its autopilot, advanced one control step at a time. */
typedef struct vehicle {
    auvmpc_autopilot *ap;
    const auvmpc_model *model;
    auvmpc_model_current current;
    auvmpc_real x[AUVMPC_NX];
    int k;
    int done;
} vehicle;

static void vehicle_start(vehicle *v, auvmpc_autopilot *ap, const auvmpc_model *m,
                          auvmpc_real current_speed)
{
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    v->ap = ap;
    v->model = m;
    v->current.speed = current_speed;
    v->current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    memcpy(v->x, x0, sizeof x0);
    v->k = 0;
    v->done = 0;
}

static void vehicle_step(vehicle *v, auvmpc_autopilot_output *out)
{
    const auvmpc_real dt = v->ap->settings.solver.sampling_time;
    auvmpc_autopilot_measurement m;
    fixture_measure(v->x, &v->current, &m);
    memset(out, 0, sizeof *out);
    (void)auvmpc_autopilot_step(v->ap, (auvmpc_real)v->k * dt, &m, out);
    CHECK_STATUS(auvmpc_model_plant_rk4_step(v->model, v->x, out->inputs, &v->current, dt, v->x),
                 AUVMPC_STATUS_OK);
    ++v->k;
    v->done = out->complete || v->k >= MAX_STEPS;
}

static int fly_alone(vehicle *v, auvmpc_autopilot_output *outs)
{
    while (!v->done) {
        vehicle_step(v, &outs[v->k]);
    }
    return v->k;
}

static void interleaved_equals_alone(const auvmpc_model *m)
{
    vehicle a, b;
    int na, nb, ka, kb, i;
    /* alone */
    init_table2(&ap_a, m, AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS);
    vehicle_start(&a, &ap_a, m, AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED);
    na = fly_alone(&a, trace[0]);
    init_box(&ap_b, m);
    vehicle_start(&b, &ap_b, m, AUVMPC_R(0.3));
    nb = fly_alone(&b, trace[1]);
    /* interleaved: one step of each in turn, until both are done */
    init_table2(&ap_a, m, AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS);
    vehicle_start(&a, &ap_a, m, AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED);
    init_box(&ap_b, m);
    vehicle_start(&b, &ap_b, m, AUVMPC_R(0.3));
    while (!a.done || !b.done) {
        if (!a.done) {
            vehicle_step(&a, &trace[2][a.k]);
        }
        if (!b.done) {
            vehicle_step(&b, &trace[3][b.k]);
        }
    }
    ka = a.k;
    kb = b.k;
    printf("interleaved: Table 2 %d steps (alone %d), box %d steps (alone %d)\n", ka, na, kb, nb);
    CHECK(ka == na && kb == nb);
    CHECK(trace[0][na - 1].complete == 1 && trace[1][nb - 1].complete == 1);
    for (i = 0; i < na && i < ka; ++i) {
        if (memcmp(&trace[0][i], &trace[2][i], sizeof trace[0][i]) != 0) {
            printf("  Table 2 differs first at step %d\n", i);
            CHECK(0);
            break;
        }
    }
    for (i = 0; i < nb && i < kb; ++i) {
        if (memcmp(&trace[1][i], &trace[3][i], sizeof trace[1][i]) != 0) {
            printf("  box differs first at step %d\n", i);
            CHECK(0);
            break;
        }
    }
}

/* A struct copy taken mid-mission is a complete, independent autopilot. */
static void copy_continues(const auvmpc_model *m)
{
    vehicle a, c;
    int i, same = 1;
    init_table2(&ap_a, m, AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_PURE_PURSUIT);
    vehicle_start(&a, &ap_a, m, AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED);
    for (i = 0; i < 5000; ++i) {
        vehicle_step(&a, &trace[0][i]);
    }
    ap_c = ap_a; /* the copy ... */
    c = a;
    c.ap = &ap_c;
    memset(&ap_a.solver.work, 0xff, sizeof ap_a.solver.work); /* ... owes nothing to scratch */
    for (i = 0; i < 3000; ++i) {
        vehicle_step(&a, &trace[0][i]);
        vehicle_step(&c, &trace[1][i]);
        same = same && memcmp(&trace[0][i], &trace[1][i], sizeof trace[0][i]) == 0;
    }
    printf("copy at step 5000: the next 3000 steps %s\n", same ? "identical" : "DIFFER");
    CHECK(same);
    CHECK(memcmp(a.x, c.x, sizeof a.x) == 0);
}

int main(void)
{
    const auvmpc_model m = fixture_model();
    two_runs_identical(&m);
    interleaved_equals_alone(&m);
    copy_continues(&m);
    return check_report("test_determinism");
}
