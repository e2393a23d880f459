/* libFuzzer harness of every public entry point of auvmpc (docs/ROBUSTNESS.md).
 *
 * The input is read as a small program: its first byte picks a baseline (preset, guidance law,
 * mission, DVL), and every following byte picks an operation whose arguments are read from the
 * bytes after it: model parameters, states, inputs, settings, waypoints, times, requests,
 * plans, solver corruption and call sequences, for model, gmres, cgmres, guidance, schedule,
 * autopilot and sim (tiny durations). Every call is checked for
 *   - a known status, and one its documentation allows;
 *   - on a rejected call: the object and the outputs are byte-for-byte what they were
 *     (memcmp against a copy; the outputs are pre-filled with a sentinel), except where the
 *     header documents a write (autopilot NON_FINITE writes the safe command, the scheduler's
 *     SCHEDULE_INFEASIBLE writes its plan);
 *   - on success: finite outputs inside their documented bounds; every command inside the
 *     model's input bounds, whatever the status.
 * Arguments are read one per statement, so the bytes map to the same calls under any compiler
 * (fuzz/make_regressions.py writes its inputs by hand from this reading order).
 * A failed check prints the line and aborts, which libFuzzer records as a crash. The same file
 * is linked with fuzz/replay_main.c into fuzz_replay_<real> (ctest fuzz.regressions.<real>). */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "auvmpc/auvmpc.h"
#include "auvmpc/sim.h"
#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* ---- checks ---------------------------------------------------------------------------------- */

static void fuzz_fail(int line, const char *what)
{
    fprintf(stderr, "fuzz_api.c:%d: check failed [%s]: %s\n", line, AUVMPC_REAL_NAME, what);
    abort();
}

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            fuzz_fail(__LINE__, #cond);                                                 \
        }                                                                               \
    } while (0)

/* The same bytes as a copy taken before the call. */
#define SAME(a, b) (memcmp(&(a), &(b), sizeof(a)) == 0)

#define ST(name) (1u << (unsigned)AUVMPC_STATUS_##name)
/* The argument errors every checked call may return. */
#define REJECTS (ST(INVALID_ARGUMENT) | ST(NON_FINITE) | ST(OUT_OF_DOMAIN) | ST(NOT_INITIALIZED))

static void expect_status(int line, auvmpc_status status, unsigned allowed)
{
    const int code = (int)status;
    char text[96];
    if (code < 0 || code >= (int)AUVMPC_STATUS_COUNT) {
        snprintf(text, sizeof text, "status %d is not a known status", code);
        fuzz_fail(line, text);
    }
    if ((allowed & (1u << (unsigned)code)) == 0u) {
        snprintf(text, sizeof text, "status %s is not allowed here",
                 auvmpc_status_name(status));
        fuzz_fail(line, text);
    }
}
#define EXPECT(status, allowed) expect_status(__LINE__, (status), (allowed))

static int is_rejection(auvmpc_status s)
{
    return s == AUVMPC_STATUS_INVALID_ARGUMENT || s == AUVMPC_STATUS_NON_FINITE ||
           s == AUVMPC_STATUS_OUT_OF_DOMAIN || s == AUVMPC_STATUS_NOT_INITIALIZED ||
           s == AUVMPC_STATUS_NOT_POSITIVE_DEFINITE || s == AUVMPC_STATUS_BUFFER_TOO_SMALL;
}

static int finite(auvmpc_real v)
{
    return isfinite(v) != 0;
}

static int all_finite(const auvmpc_real *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!finite(v[i])) {
            return 0;
        }
    }
    return 1;
}

static int is_zero(auvmpc_real v)
{
    return !(v < AUVMPC_R(0.0)) && !(v > AUVMPC_R(0.0));
}

/* An angle the library wraps: (-pi, pi]. */
static int wrapped(auvmpc_real a)
{
    return a > -AUVMPC_PI && a <= AUVMPC_PI;
}

static int in_bounds(const auvmpc_model_params *p, const auvmpc_real in[AUVMPC_NU])
{
    return in[0] >= p->F_T_min && in[0] <= p->F_T_max && in[1] >= p->delta2_min &&
           in[1] <= p->delta2_max && in[2] >= p->delta4_min && in[2] <= p->delta4_max;
}

static int is_flag(int v)
{
    return v == 0 || v == 1;
}

/* ---- the byte reader ----------------------------------------------------------------------- */

typedef struct reader {
    const uint8_t *data;
    size_t size;
    size_t pos;
} reader;

/* Next byte; 0 once the input is exhausted (0 always means "the typical value"). */
static unsigned rd_byte(reader *r)
{
    return r->pos < r->size ? (unsigned)r->data[r->pos++] : 0u;
}

static int rd_left(const reader *r)
{
    return r->pos < r->size;
}

/* An int, mostly in [lo, hi] (small spans), sometimes one of the edges outside it. */
static int rd_int(reader *r, int lo, int hi)
{
    const unsigned b = rd_byte(r);
    const unsigned span = (unsigned)(hi - lo) + 1u;
    switch (b) {
    case 255u:
        return INT_MIN;
    case 254u:
        return INT_MAX;
    case 253u:
        return lo - 1;
    case 252u:
        return hi + 1;
    case 251u:
        return -1;
    default:
        break;
    }
    if (span > 240u) {
        const unsigned wide = (b << 8) | rd_byte(r);
        return lo + (int)(wide % span);
    }
    return lo + (int)(b % span);
}

#if AUVMPC_USE_FLOAT
#define TINY_REAL AUVMPC_R(1.0e-40) /* subnormal */
#else
#define TINY_REAL AUVMPC_R(1.0e-310)
#endif

/* A real near @p typical, or an edge case: zeros, units, NaN, infinities, the library's
 * AUVMPC_BIG, subnormals, the documented range limits, raw bits. */
static auvmpc_real rd_real(reader *r, auvmpc_real typical)
{
    const unsigned b = rd_byte(r);
    if (b == 0u) {
        return typical;
    }
    if (b < 128u) {
        return typical * (AUVMPC_R(0.5) + (auvmpc_real)b / AUVMPC_R(128.0));
    }
    switch (b) {
    case 128u: return AUVMPC_R(0.0);
    case 129u: return -AUVMPC_R(0.0);
    case 130u: return AUVMPC_R(1.0);
    case 131u: return AUVMPC_R(-1.0);
    case 132u: return (auvmpc_real)NAN;
    case 133u: return (auvmpc_real)INFINITY;
    case 134u: return -(auvmpc_real)INFINITY;
    case 135u: return AUVMPC_BIG;
    case 136u: return -AUVMPC_BIG;
    case 137u: return AUVMPC_BIG * AUVMPC_R(0.5);
    case 138u: return TINY_REAL;
    case 139u: return AUVMPC_EPS;
    case 140u: return -typical;
    case 141u: return typical * AUVMPC_R(1.0e3);
    case 142u: return typical * AUVMPC_R(1.0e-3);
    case 143u: return typical * AUVMPC_R(1.0e6);
    case 144u: return typical * AUVMPC_R(1.0e-6);
    case 145u: {
        auvmpc_real v;
        unsigned char bytes[sizeof(auvmpc_real)];
        size_t i;
        for (i = 0; i < sizeof bytes; ++i) {
            bytes[i] = (unsigned char)rd_byte(r);
        }
        memcpy(&v, bytes, sizeof v);
        return v;
    }
    case 146u: return (auvmpc_real)((int)rd_byte(r) - 128);
    case 147u: return typical + typical * AUVMPC_EPS;
    case 148u: return AUVMPC_R(1.0e15);
    case 149u: return AUVMPC_R(1.0001e15);
    case 150u: return AUVMPC_R(1.0e6);
    case 151u: return AUVMPC_SCHEDULE_SPEED_MAX;
    case 152u: return AUVMPC_SCHEDULE_SPEED_MAX * AUVMPC_R(1.0001);
    case 153u: return AUVMPC_SCHEDULE_SPAN_MAX;
    case 154u: return -AUVMPC_SCHEDULE_SPAN_MAX;
    case 155u: return AUVMPC_PI;
    case 156u: return -AUVMPC_PI;
    case 157u: return AUVMPC_PI * AUVMPC_R(0.5);
    default:
        return typical * ((auvmpc_real)b - AUVMPC_R(200.0)) / AUVMPC_R(16.0);
    }
}

/* ---- the world the operations act on ------------------------------------------------------- */

#define MISSION_MAX (AUVMPC_WAYPOINTS_MAX + 2)
#define SIM_CAPACITY 64

typedef struct world {
    auvmpc_model model;
    auvmpc_autopilot_settings settings;
    auvmpc_guidance_waypoint waypoints[MISSION_MAX];
    int count;
    auvmpc_cgmres_settings solver_settings;
    auvmpc_cgmres solver;
    int solver_started;
    auvmpc_guidance_manager manager;
    auvmpc_schedule scheduler;
    auvmpc_estimator estimator;
    auvmpc_autopilot autopilot;
    auvmpc_real x[AUVMPC_NX]; /* plant state the autopilot flies */
    auvmpc_real t;            /* time of its next step */
    auvmpc_real dt;
    auvmpc_model_current current;
    int water;
} world;

/* Large objects are static: the autopilot alone is tens of kilobytes. */
static world W;
static auvmpc_cgmres solver_copy, solver_trial;
static auvmpc_cgmres_work inspect_work; /* the inspection calls' scratch (cgmres.h) */
static auvmpc_autopilot autopilot_copy, autopilot_trial;
static const auvmpc_model zero_model;
static const auvmpc_cgmres zero_solver;
static const auvmpc_autopilot zero_autopilot;
static const auvmpc_guidance_manager zero_manager;
static const auvmpc_schedule zero_scheduler;
static const auvmpc_estimator zero_estimator;
static auvmpc_schedule_job zero_job; /* never written: the calls refuse it */
/* Half-filled objects: the world's own, copied, with the mark of their init cleared (as if
 * the fields had been filled by hand and init never called). Every call must refuse them
 * like zeroed ones. Rebuilt by reset_world. */
static auvmpc_model half_model;
static auvmpc_cgmres half_solver;
static auvmpc_autopilot half_autopilot;
static auvmpc_guidance_manager half_manager;
static auvmpc_schedule half_scheduler;
static auvmpc_estimator half_estimator;
static auvmpc_schedule_job half_job;
/* The detail validate calls fill (or NULL), checked against their status by check_detail. */
static auvmpc_status_detail fuzz_detail;
static auvmpc_status_detail *fuzz_detail_used;
static auvmpc_gmres_workspace gmres_ws;
static auvmpc_real gmres_matrix[AUVMPC_GMRES_DIM_MAX * AUVMPC_GMRES_DIM_MAX];
static auvmpc_sim_sample sim_samples[SIM_CAPACITY];

static void must(auvmpc_status s)
{
    if (s != AUVMPC_STATUS_OK) {
        fuzz_fail(__LINE__, auvmpc_status_name(s));
    }
}

/* A detail for a validate call, or NULL; poisoned so that check_detail sees what it wrote. */
static auvmpc_status_detail *detail_or_null(reader *r)
{
    memset(&fuzz_detail, 0x5a, sizeof fuzz_detail);
    fuzz_detail_used = rd_byte(r) % 4u == 0u ? NULL : &fuzz_detail;
    return fuzz_detail_used;
}

/* After a validate call: OK names no field; a refusal names a known field and rule. */
static void check_detail(auvmpc_status s)
{
    const auvmpc_status_detail *d = fuzz_detail_used;
    if (d == NULL) {
        return;
    }
    if (s == AUVMPC_STATUS_OK) {
        CHECK(d->field == AUVMPC_FIELD_NONE && d->rule == AUVMPC_RULE_NONE && d->index == -1);
    } else {
        CHECK(d->field >= 0 && d->field < (int)AUVMPC_FIELD_COUNT);
        CHECK(d->rule >= 0 && d->rule < (int)AUVMPC_RULE_COUNT);
        CHECK(d->index >= -1 && d->index < AUVMPC_WAYPOINTS_MAX);
    }
}

static void initial_state(auvmpc_real x[AUVMPC_NX])
{
    static const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    memcpy(x, x0, sizeof x0);
}

/* A short mission consistent with the vehicle (about 1.8 m/s). */
static int short_mission(auvmpc_guidance_waypoint *w)
{
    static const auvmpc_guidance_waypoint m[3] = {{AUVMPC_R(0.0), AUVMPC_R(0.0), AUVMPC_R(0.0)},
                                         {AUVMPC_R(120.0), AUVMPC_R(0.0), AUVMPC_R(70.0)},
                                         {AUVMPC_R(120.0), AUVMPC_R(90.0), AUVMPC_R(125.0)}};
    memcpy(w, m, sizeof m);
    return 3;
}

static void reset_world(unsigned flags)
{
    static const auvmpc_guidance_waypoint table2[] = AUVMPC_C_AUV4_TABLE2_WAYPOINTS;
    const auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    const auvmpc_preset preset = (flags & 1u) ? AUVMPC_PRESET_PAPER : AUVMPC_PRESET_DEFAULT;
    const auvmpc_guidance_law law =
        (flags & 2u) ? AUVMPC_GUIDANCE_PURE_PURSUIT : AUVMPC_GUIDANCE_LOS;
    must(auvmpc_model_init(&W.model, &p));
    must(auvmpc_autopilot_settings_default(preset, law, &W.settings));
    if (flags & 4u) {
        W.count = AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT;
        memcpy(W.waypoints, table2, sizeof table2);
    } else {
        W.count = short_mission(W.waypoints);
    }
    W.solver_settings = W.settings.solver;
    must(auvmpc_cgmres_init(&W.solver, &W.model, &W.solver_settings));
    W.solver_started = 0;
    must(auvmpc_guidance_manager_init(&W.manager, W.waypoints, W.count,
                                      W.settings.acceptance_radius));
    must(auvmpc_schedule_init(&W.scheduler));
    must(auvmpc_estimator_init(&W.estimator, &W.settings.estimator));
    must(auvmpc_autopilot_init(&W.autopilot, &W.model, &W.settings, W.waypoints, W.count));
    half_model = W.model;
    half_model.magic = 0u;
    half_solver = W.solver;
    half_solver.magic = 0u;
    half_autopilot = W.autopilot;
    half_autopilot.magic = 0u;
    half_manager = W.manager;
    half_manager.magic = 0u;
    half_scheduler = W.scheduler;
    half_scheduler.magic = 0u;
    half_estimator = W.estimator;
    half_estimator.magic = 0u;
    {
        auvmpc_schedule_request q;
        memset(&q, 0, sizeof q);
        q.distance = AUVMPC_R(100.0);
        q.time_left = AUVMPC_R(60.0);
        q.surge_speed = AUVMPC_R(1.5);
        q.target = 1;
        must(auvmpc_schedule_job_start(&half_job, &W.model, &W.settings.schedule, &q));
        half_job.magic = 0u;
    }
    initial_state(W.x);
    W.t = AUVMPC_R(0.0);
    W.dt = W.settings.solver.sampling_time;
    W.current.speed = (flags & 8u) ? AUVMPC_R(0.0) : AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    W.current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    W.water = (flags & 16u) ? 0 : 1;
}

/* A model pointer for a call: mostly the world's, sometimes a zeroed struct or NULL. */
static const auvmpc_model *pick_model(reader *r)
{
    const unsigned b = rd_byte(r) % 16u;
    if (b == 13u) {
        return &half_model;
    }
    return b == 14u ? &zero_model : (b == 15u ? NULL : &W.model);
}

/* A state near @p around, one or more components possibly replaced by edge cases. */
static void rd_state(reader *r, const auvmpc_real around[AUVMPC_NX], auvmpc_real x[AUVMPC_NX])
{
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        x[i] = rd_real(r, around[i]);
    }
}

/* ---- model ------------------------------------------------------------------------------- */

static auvmpc_real *param_field(auvmpc_model_params *p, int k)
{
    auvmpc_real *const fields[] = {
        &p->rho,     &p->m,       &p->Iz,         &p->xg,         &p->X_udot,
        &p->Y_vdot,  &p->Y_rdot,  &p->N_vdot,     &p->N_rdot,     &p->X_u,
        &p->Y_v,     &p->Y_r,     &p->N_v,        &p->N_r,        &p->D_quad,
        &p->Y_vv,    &p->Y_rr,    &p->N_vv,       &p->N_rr,       &p->Y_uv,
        &p->Y_ur,    &p->N_uv,    &p->N_ur,
        &p->C_L,     &p->l_delta, &p->K_T,        &p->D_p,        &p->F_T_min,
        &p->F_T_max, &p->delta2_min, &p->delta2_max, &p->delta4_min, &p->delta4_max};
    const int count = (int)(sizeof fields / sizeof fields[0]);
    return fields[(k % count + count) % count];
}

static void check_model(const auvmpc_model *m)
{
    CHECK(all_finite(m->M, 9));
    CHECK(all_finite(m->Minv, 9));
    CHECK(finite(m->lift_gain) && finite(m->prop_gain) && finite(m->surge_inv));
    CHECK(all_finite(m->sway_yaw_inv, 4));
    CHECK(finite(m->c_vr) && finite(m->c_rr) && finite(m->c_ur) && finite(m->c_nur) &&
          finite(m->c_munk));
}

static void op_params(reader *r)
{
    static auvmpc_model trial, copy;
    auvmpc_model_params p = W.model.p;
    auvmpc_status s, s2;
    int i;
    const int changes = 1 + (int)(rd_byte(r) % 3u);
    for (i = 0; i < changes; ++i) {
        auvmpc_real *f = param_field(&p, rd_int(r, 0, 32));
        *f = rd_real(r, *f);
    }
    s = auvmpc_model_params_validate(&p, detail_or_null(r));
    check_detail(s);
    EXPECT(s, ST(OK) | ST(NON_FINITE) | ST(OUT_OF_DOMAIN) | ST(NOT_POSITIVE_DEFINITE));
    memset(&trial, 0x5a, sizeof trial);
    copy = trial;
    s2 = auvmpc_model_init(&trial, &p);
    CHECK(s2 == s);
    if (s2 != AUVMPC_STATUS_OK) {
        CHECK(SAME(trial, copy));
    } else {
        check_model(&trial);
        if (rd_byte(r) & 1u) {
            /* later operations use the odd but valid model; a plan in progress belongs to the
             * model it was started with, so the scheduler starts afresh */
            W.model = trial;
            must(auvmpc_schedule_init(&W.scheduler));
        }
    }
    CHECK(auvmpc_model_params_validate(NULL, NULL) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(auvmpc_model_init(NULL, &p) == AUVMPC_STATUS_INVALID_ARGUMENT);
    memset(&trial, 0x5a, sizeof trial);
    copy = trial;
    CHECK(auvmpc_model_init(&trial, NULL) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(SAME(trial, copy));
}

static void op_model_eval(reader *r)
{
    static const auvmpc_real typical_in[AUVMPC_NU] = {AUVMPC_R(100.0), AUVMPC_R(0.1),
                                                      AUVMPC_R(-0.1)};
    const auvmpc_model *m = pick_model(r);
    auvmpc_real x[AUVMPC_NX], in[AUVMPC_NU], out[AUVMPC_NX], out_copy[AUVMPC_NX];
    auvmpc_real alias[AUVMPC_NX], alias_copy[AUVMPC_NX];
    auvmpc_real dfdx[AUVMPC_NX * AUVMPC_NX + 1], dfdu[AUVMPC_NX * AUVMPC_NU + 1];
    auvmpc_real dfdx_copy[AUVMPC_NX * AUVMPC_NX + 1], dfdu_copy[AUVMPC_NX * AUVMPC_NU + 1];
    auvmpc_model_current current;
    const auvmpc_model_current *cur = NULL;
    auvmpc_real dt, value, value_copy;
    auvmpc_status s, s_alias;
    int i;
    rd_state(r, W.x, x);
    for (i = 0; i < AUVMPC_NU; ++i) {
        in[i] = rd_real(r, typical_in[i]);
    }
    if (rd_byte(r) % 4u != 0u) {
        current.speed = rd_real(r, AUVMPC_R(0.3));
        current.direction = rd_real(r, AUVMPC_R(1.0));
        cur = &current;
    }
    dt = rd_real(r, AUVMPC_R(0.01));

    memset(out, 0x5a, sizeof out);
    memcpy(out_copy, out, sizeof out);
    s = auvmpc_model_plant_derivative(m, x, in, cur, out);
    EXPECT(s, ST(OK) | REJECTS);
    CHECK(s == AUVMPC_STATUS_OK ? all_finite(out, AUVMPC_NX)
                                : memcmp(out, out_copy, sizeof out) == 0);
    CHECK(auvmpc_model_plant_derivative(m, x, in, cur, NULL) != AUVMPC_STATUS_OK);

    memcpy(out, out_copy, sizeof out);
    s = auvmpc_model_controller_derivative(m, x, in, out);
    EXPECT(s, ST(OK) | REJECTS);
    CHECK(s == AUVMPC_STATUS_OK ? all_finite(out, AUVMPC_NX)
                                : memcmp(out, out_copy, sizeof out) == 0);

    /* RK4 into another array and in place (x_next may alias x): the same result. */
    memcpy(out, out_copy, sizeof out);
    s = auvmpc_model_plant_rk4_step(m, x, in, cur, dt, out);
    EXPECT(s, ST(OK) | REJECTS);
    CHECK(s == AUVMPC_STATUS_OK ? all_finite(out, AUVMPC_NX)
                                : memcmp(out, out_copy, sizeof out) == 0);
    memcpy(alias, x, sizeof x);
    memcpy(alias_copy, x, sizeof x);
    s_alias = auvmpc_model_plant_rk4_step(m, alias, in, cur, dt, alias);
    CHECK(s_alias == s);
    CHECK(s == AUVMPC_STATUS_OK ? memcmp(alias, out, sizeof out) == 0
                                : memcmp(alias, alias_copy, sizeof x) == 0);
    CHECK(auvmpc_model_plant_rk4_step(m, x, in, cur, dt, NULL) != AUVMPC_STATUS_OK);

    memset(dfdx, 0x5a, sizeof dfdx);
    memset(dfdu, 0x5a, sizeof dfdu);
    memcpy(dfdx_copy, dfdx, sizeof dfdx);
    memcpy(dfdu_copy, dfdu, sizeof dfdu);
    s = auvmpc_model_controller_jacobians(m, x, in, dfdx, dfdu);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        CHECK(all_finite(dfdx, AUVMPC_NX * AUVMPC_NX));
        CHECK(all_finite(dfdu, AUVMPC_NX * AUVMPC_NU));
        /* nothing past the documented sizes */
        CHECK(memcmp(&dfdx[AUVMPC_NX * AUVMPC_NX], &dfdx_copy[AUVMPC_NX * AUVMPC_NX],
                     sizeof dfdx[0]) == 0);
        CHECK(memcmp(&dfdu[AUVMPC_NX * AUVMPC_NU], &dfdu_copy[AUVMPC_NX * AUVMPC_NU],
                     sizeof dfdu[0]) == 0);
    } else {
        CHECK(memcmp(dfdx, dfdx_copy, sizeof dfdx) == 0);
        CHECK(memcmp(dfdu, dfdu_copy, sizeof dfdu) == 0);
    }

    memset(&value, 0x5a, sizeof value);
    value_copy = value;
    s = auvmpc_model_propeller_speed(m, in[AUVMPC_FT], &value);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        CHECK(finite(value) && !(value * in[AUVMPC_FT] < AUVMPC_R(0.0)));
    } else {
        CHECK(SAME(value, value_copy));
    }

    value = value_copy;
    s = auvmpc_model_thrust_for_surge_speed(m, x[AUVMPC_U], &value);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        /* The resistance is odd and increasing: its sign is the speed's. */
        CHECK(finite(value) && !(value * x[AUVMPC_U] < AUVMPC_R(0.0)));
    } else {
        CHECK(SAME(value, value_copy));
    }

    value = value_copy;
    s = auvmpc_model_steady_surge_speed(m, in[AUVMPC_FT], &value);
    EXPECT(s, ST(OK) | ST(NO_SOLUTION) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        CHECK(finite(value) && !(value * in[AUVMPC_FT] < AUVMPC_R(0.0)));
    } else {
        CHECK(SAME(value, value_copy));
    }

    /* The steady turn and the slowest steering speed: positive, finite, or nothing written. */
    value = value_copy;
    s = auvmpc_model_turning_radius(m, x[AUVMPC_U], &value);
    EXPECT(s, ST(OK) | ST(NO_SOLUTION) | REJECTS);
    CHECK(s == AUVMPC_STATUS_OK ? finite(value) && value > AUVMPC_R(0.0)
                                : SAME(value, value_copy));
    value = value_copy;
    s = auvmpc_model_min_steering_speed(m, rd_real(r, AUVMPC_R(25.0)), &value);
    EXPECT(s, ST(OK) | ST(NO_SOLUTION) | REJECTS);
    CHECK(s == AUVMPC_STATUS_OK ? finite(value) && value > AUVMPC_R(0.0)
                                : SAME(value, value_copy));
}

/* ---- gmres ------------------------------------------------------------------------------- */

typedef struct nan_operator {
    const auvmpc_real *matrix;
    int n;
    int calls;
    int nan_at; /* the product number that returns NaN, or -1 */
} nan_operator;

static void nan_product(void *context, const auvmpc_real *v, auvmpc_real *out)
{
    nan_operator *op = (nan_operator *)context;
    int i, j;
    for (i = 0; i < op->n; ++i) {
        auvmpc_real s = AUVMPC_R(0.0);
        for (j = 0; j < op->n; ++j) {
            s += op->matrix[i * op->n + j] * v[j];
        }
        out[i] = s;
    }
    if (op->calls == op->nan_at) {
        out[0] = (auvmpc_real)NAN;
    }
    ++op->calls;
}

static void op_gmres(reader *r)
{
    static auvmpc_real b[AUVMPC_GMRES_DIM_MAX], x[AUVMPC_GMRES_DIM_MAX];
    static auvmpc_real x_copy[AUVMPC_GMRES_DIM_MAX];
    auvmpc_real history[AUVMPC_KMAX_MAX + 2], history_copy[AUVMPC_KMAX_MAX + 2];
    auvmpc_gmres_report report, report_copy;
    nan_operator op;
    const int big = rd_byte(r) % 8u == 0u;
    const int n = big ? rd_int(r, 1, AUVMPC_GMRES_DIM_MAX) : rd_int(r, 1, 8);
    const int kmax = rd_int(r, 1, AUVMPC_KMAX_MAX);
    const auvmpc_real tolerance = rd_real(r, AUVMPC_R(1.0e-6));
    const unsigned kind = rd_byte(r) % 4u;
    const int nan_at = rd_byte(r) % 8u == 0u ? rd_int(r, 0, AUVMPC_KMAX_MAX) : -1;
    const int use_history = (int)(rd_byte(r) % 2u);
    const int dim = n >= 1 && n <= AUVMPC_GMRES_DIM_MAX ? n : 8;
    unsigned seed = rd_byte(r) + 1u;
    auvmpc_status s;
    int i, k;
    /* The matrix: a scaled identity, diagonally dominant, free, or zero; a few entries from
     * the input, the rest from a small generator so that big systems cost few bytes. */
    for (i = 0; i < dim * dim; ++i) {
        seed = seed * 1103515245u + 12345u;
        gmres_matrix[i] = kind == 3u ? AUVMPC_R(0.0)
                                     : (auvmpc_real)((int)((seed >> 16) % 201u) - 100) /
                                           AUVMPC_R(400.0);
        if (kind != 2u && kind != 3u && i % (dim + 1) == 0) {
            gmres_matrix[i] += kind == 0u ? AUVMPC_R(1.0) : (auvmpc_real)dim;
        }
    }
    for (k = 0; k < 4; ++k) {
        const int at = rd_int(r, 0, dim * dim - 1);
        if (at >= 0 && at < dim * dim) {
            gmres_matrix[at] = rd_real(r, gmres_matrix[at]);
        }
    }
    for (i = 0; i < dim; ++i) {
        b[i] = i < 8 ? rd_real(r, AUVMPC_R(1.0)) : (auvmpc_real)(i % 7) - AUVMPC_R(3.0);
        x[i] = i < 4 ? rd_real(r, AUVMPC_R(0.0)) : AUVMPC_R(0.0);
    }
    memcpy(x_copy, x, sizeof x);
    memset(history, 0x5a, sizeof history);
    memcpy(history_copy, history, sizeof history);
    memset(&report, 0x5a, sizeof report);
    report_copy = report;
    op.matrix = gmres_matrix;
    op.n = dim;
    op.calls = 0;
    op.nan_at = nan_at;
    if (nan_at >= 0) {
        s = auvmpc_gmres_solve(&gmres_ws, n, nan_product, &op, b, x, kmax, tolerance, &report,
                               use_history ? history : NULL);
    } else {
        s = auvmpc_gmres_solve_dense(&gmres_ws, n, gmres_matrix, b, x, kmax, tolerance, &report,
                                     use_history ? history : NULL);
    }
    EXPECT(s, ST(OK) | ST(INVALID_ARGUMENT) | ST(NON_FINITE));
    if (s != AUVMPC_STATUS_OK) {
        CHECK(memcmp(x, x_copy, sizeof x) == 0);
        CHECK(SAME(report, report_copy));
        CHECK(memcmp(history, history_copy, sizeof history) == 0);
        return;
    }
    CHECK(all_finite(x, n));
    CHECK(memcmp(&x[n], &x_copy[n], sizeof x - (size_t)n * sizeof x[0]) == 0);
    CHECK(report.iterations >= 0 && report.iterations <= kmax);
    {
        /* A zero initial guess has residual b: no product for it. */
        int zero = 1;
        for (i = 0; i < n; ++i) {
            zero &= !(x_copy[i] < AUVMPC_R(0.0) || x_copy[i] > AUVMPC_R(0.0));
        }
        CHECK(report.operator_calls == report.iterations + (zero ? 0 : 1));
        if (nan_at >= 0) {
            CHECK(op.calls == report.operator_calls);
        }
    }
    CHECK(finite(report.residual) && report.residual >= AUVMPC_R(0.0));
    CHECK(finite(report.initial_residual) && report.initial_residual >= AUVMPC_R(0.0));
    /* Givens rotations never increase the least-squares residual (up to rounding). */
    CHECK(report.residual <= report.initial_residual * (AUVMPC_R(1.0) + AUVMPC_R(1.0e-4)));
    if (use_history) {
        CHECK(all_finite(history, kmax + 1));
        CHECK(memcmp(&history[kmax + 1], &history_copy[kmax + 1],
                     sizeof history - (size_t)(kmax + 1) * sizeof history[0]) == 0);
    }
    CHECK(is_rejection(
        auvmpc_gmres_solve_dense(NULL, n, gmres_matrix, b, x, kmax, tolerance, NULL, NULL)));
    CHECK(auvmpc_gmres_solve(&gmres_ws, n, NULL, NULL, b, x, kmax, tolerance, NULL, NULL) ==
          AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* ---- cgmres ------------------------------------------------------------------------------ */

static void mutate_solver_settings(reader *r, auvmpc_cgmres_settings *s)
{
    auvmpc_cgmres_weights *w = &s->weights;
    auvmpc_real *const reals[] = {
        &w->terminal[0], &w->terminal[1], &w->terminal[2], &w->stage[0], &w->stage[1],
        &w->stage[2],    &w->thrust,      &w->rudder[0],   &w->rudder[1], &w->dummy[0],
        &w->dummy[1],    &w->dummy[2],    &s->horizon,     &s->sampling_time, &s->zeta,
        &s->horizon_growth, &s->gmres_tolerance, &s->newton_tolerance, &s->divergence_residual,
        &w->rudder_rate[0], &w->rudder_rate[1]};
    const int nreal = (int)(sizeof reals / sizeof reals[0]);
    const int k = rd_int(r, 0, nreal + 5);
    if (k < 0 || k > nreal + 5) {
        return;
    }
    switch (k - nreal) {
    case 0: s->horizon_steps = rd_int(r, 1, AUVMPC_N_MAX); break;
    case 1: s->kmax = rd_int(r, 1, AUVMPC_KMAX_MAX); break;
    case 2: s->newton_iterations = rd_int(r, 1, 100); break;
    case 3: s->newton_restarts = rd_int(r, 1, 100); break;
    case 4: s->divergence_updates = rd_int(r, 1, 40); break;
    default:
        if (k >= 0 && k < nreal) {
            *reals[k] = rd_real(r, *reals[k]);
        }
        break;
    }
}

/* Settings whose start-up alone may run ~10^5 sweeps (legal, but a few of them would make one
 * input take a minute under the sanitizers): checked when made, not adopted for later calls. */
static int too_slow(const auvmpc_cgmres_settings *s)
{
    return s->newton_iterations > 0 && s->newton_restarts > 0 &&
           s->newton_iterations * s->newton_restarts > 1000;
}

/* Every auvmpc_cgmres_output is finite, in bounds and consistent with its status. */
static void check_solver_output(const auvmpc_cgmres_output *o, const auvmpc_model_params *p,
                                auvmpc_status s)
{
    CHECK(in_bounds(p, o->inputs));
    CHECK(finite(o->residual_before) && o->residual_before >= AUVMPC_R(0.0));
    CHECK(finite(o->residual_after) && o->residual_after >= AUVMPC_R(0.0));
    CHECK(finite(o->gmres_residual) && o->gmres_residual >= AUVMPC_R(0.0));
    CHECK(o->step_fraction > AUVMPC_R(0.0) && o->step_fraction <= AUVMPC_R(1.0));
    CHECK(o->saturated >= 0 && o->saturated <= 7);
    CHECK(o->f_evaluations >= 0 && o->gmres_iterations >= 0);
    CHECK(o->status == (int)s);
    CHECK(s != AUVMPC_STATUS_SATURATED || o->saturated != 0);
}

static auvmpc_cgmres *pick_solver(reader *r)
{
    const unsigned b = rd_byte(r) % 16u;
    if (b == 13u || b == 14u) {
        solver_trial = b == 13u ? half_solver : zero_solver;
        return &solver_trial;
    }
    return b == 15u ? NULL : &W.solver;
}

static void rd_reference(reader *r, auvmpc_cgmres_reference *ref)
{
    ref->surge_speed = rd_real(r, AUVMPC_R(1.6));
    ref->heading = rd_real(r, AUVMPC_R(0.4));
    ref->thrust = rd_real(r, AUVMPC_R(60.0));
}

/* Initialize (or, once initialised, update) with arguments from the input. */
static void solver_call(reader *r, int update)
{
    auvmpc_cgmres *sv = pick_solver(r);
    auvmpc_cgmres_reference ref;
    auvmpc_cgmres_output out, out_copy;
    auvmpc_real x[AUVMPC_NX];
    const auvmpc_real t = rd_real(r, W.t);
    const int null_output = rd_byte(r) % 16u == 15u;
    auvmpc_status s;
    rd_state(r, W.x, x);
    rd_reference(r, &ref);
    if (sv != NULL) {
        solver_copy = *sv;
    }
    memset(&out, 0x5a, sizeof out);
    out_copy = out;
    if (update) {
        s = auvmpc_cgmres_update(sv, t, x, &ref, null_output ? NULL : &out);
        EXPECT(s, ST(OK) | ST(SATURATED) | ST(RECOVERED) | ST(DIVERGED) | REJECTS);
    } else {
        s = auvmpc_cgmres_start(sv, t, x, &ref, null_output ? NULL : &out);
        EXPECT(s, ST(OK) | ST(NOT_CONVERGED) | REJECTS);
    }
    if (is_rejection(s)) {
        CHECK(SAME(out, out_copy));
        if (sv != NULL) {
            CHECK(memcmp(sv, &solver_copy, sizeof *sv) == 0);
        }
        return;
    }
    CHECK(sv != NULL);
    if (!null_output) {
        check_solver_output(&out, &sv->model.p, s);
    }
    if (sv == &W.solver) {
        W.solver_started = 1;
    }
}

/* The API asks for one initialize after setup. */
static void ensure_started(void)
{
    auvmpc_cgmres_reference ref;
    auvmpc_cgmres_output out;
    auvmpc_status s;
    if (W.solver_started) {
        return;
    }
    ref.surge_speed = AUVMPC_R(1.6);
    ref.heading = AUVMPC_R(0.0);
    ref.thrust = AUVMPC_R(60.0);
    s = auvmpc_cgmres_start(&W.solver, W.t, W.x, &ref, &out);
    EXPECT(s, ST(OK) | ST(NOT_CONVERGED));
    check_solver_output(&out, &W.solver.model.p, s);
    W.solver_started = 1;
}

static void op_solver_settings(reader *r)
{
    auvmpc_cgmres_settings s = W.solver_settings, s_copy;
    const auvmpc_model *m = pick_model(r);
    auvmpc_status_detail detail;
    auvmpc_status v, status;
    int i;
    const int changes = 1 + (int)(rd_byte(r) % 3u);
    const int preset = rd_int(r, -1, 3);
    for (i = 0; i < changes; ++i) {
        mutate_solver_settings(r, &s);
    }
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_cgmres_settings_validate(&s, &detail);
    EXPECT(v, ST(OK) | ST(NON_FINITE) | ST(OUT_OF_DOMAIN));
    /* the detail names a cgmres field and a rule exactly when the settings are refused */
    if (v == AUVMPC_STATUS_OK) {
        CHECK(detail.field == AUVMPC_FIELD_NONE && detail.rule == AUVMPC_RULE_NONE);
    } else {
        CHECK(detail.field >= AUVMPC_FIELD_CGMRES_TERMINAL_WEIGHT &&
              detail.field <= AUVMPC_FIELD_CGMRES_DIVERGENCE_UPDATES);
        CHECK((v == AUVMPC_STATUS_NON_FINITE) == (detail.rule == AUVMPC_RULE_FINITE));
    }
    memset(&solver_trial, 0x5a, sizeof solver_trial);
    solver_copy = solver_trial;
    status = auvmpc_cgmres_init(&solver_trial, m, &s);
    EXPECT(status, ST(OK) | REJECTS);
    if (m == &W.model) {
        CHECK(status == v);
    }
    if (status != AUVMPC_STATUS_OK) {
        CHECK(memcmp(&solver_trial, &solver_copy, sizeof solver_trial) == 0);
    } else if ((rd_byte(r) & 1u) && !too_slow(&s)) {
        W.solver = solver_trial;
        W.solver_settings = s;
        W.solver_started = 0;
    }
    memset(&s, 0x5a, sizeof s);
    s_copy = s;
    status = auvmpc_cgmres_settings_default((auvmpc_preset)preset, &s);
    if (preset == 0 || preset == 1) {
        CHECK(status == AUVMPC_STATUS_OK);
        CHECK(auvmpc_cgmres_settings_validate(&s, NULL) == AUVMPC_STATUS_OK);
    } else {
        CHECK(status == AUVMPC_STATUS_INVALID_ARGUMENT && SAME(s, s_copy));
    }
    CHECK(auvmpc_cgmres_settings_validate(NULL, &detail) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(auvmpc_cgmres_init(NULL, &W.model, &W.solver_settings) ==
          AUVMPC_STATUS_INVALID_ARGUMENT);
}

static void op_solver_init(reader *r)
{
    solver_call(r, 0);
}

static void op_solver_update(reader *r)
{
    const int updates = 1 + (int)(rd_byte(r) % 8u);
    int k;
    ensure_started();
    for (k = 0; k < updates && k < 16; ++k) {
        solver_call(r, 1);
        W.t += W.solver.settings.sampling_time;
    }
}

static void op_solver_inspect(reader *r)
{
    static auvmpc_real a[AUVMPC_GMRES_DIM_MAX + 1], b[AUVMPC_GMRES_DIM_MAX + 1];
    static auvmpc_real c[AUVMPC_GMRES_DIM_MAX + 1], values[3 * AUVMPC_GMRES_DIM_MAX + 1];
    static auvmpc_real a_copy[AUVMPC_GMRES_DIM_MAX + 1], values_copy[3 * AUVMPC_GMRES_DIM_MAX + 1];
    auvmpc_cgmres *sv;
    auvmpc_cgmres_reference ref;
    auvmpc_real x[AUVMPC_NX], value, value_copy, norm, norm_copy;
    const unsigned which = rd_byte(r) % 5u;
    auvmpc_status s = AUVMPC_STATUS_OK;
    int n, k;
    ensure_started();
    sv = pick_solver(r);
    n = sv != NULL && sv->magic == W.solver.magic ? 3 * sv->settings.horizon_steps
                                                  : AUVMPC_GMRES_DIM_MAX;
    rd_state(r, W.x, x);
    rd_reference(r, &ref);
    if (sv != NULL) {
        solver_copy = *sv;
    }
    memset(a, 0x5a, sizeof a);
    memset(b, 0x5a, sizeof b);
    memset(c, 0x5a, sizeof c);
    memcpy(a_copy, a, sizeof a);
    switch (which) {
    case 0: /* get */
        s = auvmpc_cgmres_get_solution(sv, a, rd_byte(r) & 1u ? b : NULL, c);
        EXPECT(s, ST(OK) | ST(INVALID_ARGUMENT) | ST(NOT_INITIALIZED));
        if (s == AUVMPC_STATUS_OK) {
            CHECK(all_finite(a, n) && all_finite(c, n));
            CHECK(memcmp(&a[n], &a_copy[n], sizeof a[0]) == 0); /* nothing past 3N */
        } else {
            CHECK(memcmp(a, a_copy, sizeof a) == 0);
        }
        break;
    case 1: { /* set: inputs near the current solution, dummies and multipliers optional */
        const int with_dummies = (int)(rd_byte(r) % 2u), with_mult = (int)(rd_byte(r) % 2u);
        if (auvmpc_cgmres_get_solution(&W.solver, a, b, c) != AUVMPC_STATUS_OK) {
            break;
        }
        for (k = 0; k < 4; ++k) {
            const int at = rd_int(r, 0, AUVMPC_GMRES_DIM_MAX - 1);
            if (at >= 0 && at < AUVMPC_GMRES_DIM_MAX) {
                a[at] = rd_real(r, a[at]);
                b[at] = rd_real(r, b[at]);
                c[at] = rd_real(r, c[at]);
            }
        }
        s = auvmpc_cgmres_set_solution(sv, a, with_dummies ? b : NULL, with_mult ? c : NULL);
        EXPECT(s, ST(OK) | REJECTS);
        if (s != AUVMPC_STATUS_OK && sv != NULL) {
            CHECK(memcmp(sv, &solver_copy, sizeof *sv) == 0);
        }
        return;
    }
    case 2: { /* optimality (arguments read one per statement: a fixed byte order) */
        const auvmpc_real t = rd_real(r, W.t);
        const int with_values = (int)(rd_byte(r) & 1u);
        memset(values, 0x5a, sizeof values);
        memcpy(values_copy, values, sizeof values);
        memset(&norm, 0x5a, sizeof norm);
        norm_copy = norm;
        s = auvmpc_cgmres_optimality(sv, &inspect_work, t, x, &ref, with_values ? values : NULL,
                                     &norm);
        EXPECT(s, ST(OK) | REJECTS);
        if (s == AUVMPC_STATUS_OK) {
            CHECK(finite(norm) && norm >= AUVMPC_R(0.0));
            CHECK(memcmp(&values[3 * n], &values_copy[3 * n], sizeof values[0]) == 0);
        } else {
            CHECK(SAME(norm, norm_copy));
            CHECK(memcmp(values, values_copy, sizeof values) == 0);
        }
        break;
    }
    case 3: /* cost */
        memset(&value, 0x5a, sizeof value);
        value_copy = value;
        s = auvmpc_cgmres_cost(sv, &inspect_work, rd_real(r, W.t), x, &ref, &value);
        EXPECT(s, ST(OK) | REJECTS);
        CHECK(s == AUVMPC_STATUS_OK ? finite(value) : SAME(value, value_copy));
        CHECK(auvmpc_cgmres_cost(sv, &inspect_work, W.t, W.x, &ref, NULL) != AUVMPC_STATUS_OK);
        break;
    default: /* product */
        for (k = 0; k < AUVMPC_GMRES_DIM_MAX; ++k) {
            b[k] = k < 6 ? rd_real(r, AUVMPC_R(0.1)) : AUVMPC_R(0.01) * (auvmpc_real)(k % 5);
        }
        s = auvmpc_cgmres_product(sv, &inspect_work, rd_real(r, W.t), x, &ref, b, a);
        EXPECT(s, ST(OK) | REJECTS);
        CHECK(auvmpc_cgmres_product(sv, &inspect_work, W.t, W.x, &ref, b, NULL) !=
              AUVMPC_STATUS_OK);
        CHECK(auvmpc_cgmres_product(sv, &inspect_work, W.t, W.x, &ref, NULL, a) !=
              AUVMPC_STATUS_OK);
        if (s == AUVMPC_STATUS_OK) {
            CHECK(memcmp(&a[n], &a_copy[n], sizeof a[0]) == 0);
        } else {
            CHECK(memcmp(a, a_copy, sizeof a) == 0);
        }
        break;
    }
    /* get, optimality, cost and product read the solver only, whatever they return: their
     * scratch is inspect_work */
    if (sv != NULL) {
        CHECK(memcmp(sv, &solver_copy, sizeof *sv) == 0);
    }
}

/* Forced divergence: values of the solution replaced by garbage from the domain the solver
 * itself keeps them in (inputs: any finite value; dummies: > 0; multipliers: >= 0, 0 being the
 * clamp of a Newton step); the next updates must recover or hold the last good command, in
 * bounds either way. */
static void op_corrupt_solver(reader *r)
{
    const int which = (int)(rd_byte(r) % 3u);
    const int count = 1 + (int)(rd_byte(r) % 8u);
    int k;
    ensure_started();
    for (k = 0; k < count && k < 8; ++k) {
        const int at = rd_int(r, 0, 3 * W.solver.settings.horizon_steps - 1);
        auvmpc_cgmres_solution *sol = &W.solver.solution;
        auvmpc_real *array = which == 0 ? sol->u : (which == 1 ? sol->w : sol->mu);
        auvmpc_real v;
        if (at < 0 || at >= 3 * W.solver.settings.horizon_steps) {
            continue;
        }
        v = rd_real(r, array[at] + AUVMPC_R(1.0e3));
        if (finite(v) && (which == 0 || v > AUVMPC_R(0.0) || (which == 2 && is_zero(v)))) {
            array[at] = v;
        }
    }
    solver_call(r, 1);
}

/* ---- guidance ---------------------------------------------------------------------------- */

static void check_leg(const auvmpc_guidance_leg *leg)
{
    CHECK(finite(leg->along) && finite(leg->cross));
    CHECK(finite(leg->length) && leg->length > AUVMPC_R(0.0));
    CHECK(finite(leg->distance) && leg->distance >= AUVMPC_R(0.0));
    CHECK(wrapped(leg->course));
}

static void check_ref(const auvmpc_guidance_ref *ref)
{
    check_leg(&ref->leg);
    CHECK(wrapped(ref->chi_d) && wrapped(ref->psi_d));
    CHECK(ref->beta >= -AUVMPC_PI * AUVMPC_R(0.5) && ref->beta <= AUVMPC_PI * AUVMPC_R(0.5));
}

static void rd_waypoint(reader *r, const auvmpc_guidance_waypoint *around, auvmpc_guidance_waypoint *w)
{
    w->x = rd_real(r, around->x);
    w->y = rd_real(r, around->y);
    w->t = rd_real(r, around->t);
}

static void rd_guidance_settings(reader *r, auvmpc_guidance_settings *g)
{
    *g = W.settings.guidance;
    if (rd_byte(r) % 4u == 0u) {
        g->law = rd_int(r, 0, 1);
        g->lookahead = rd_real(r, g->lookahead);
        g->min_speed = rd_real(r, g->min_speed);
    }
}

static void op_guidance(reader *r)
{
    auvmpc_guidance_settings g;
    auvmpc_guidance_waypoint from, to;
    auvmpc_guidance_leg leg, leg_copy;
    auvmpc_guidance_ref ref, ref_copy;
    auvmpc_real x[AUVMPC_NX], angle = rd_real(r, AUVMPC_R(3.0)), w, w_copy;
    auvmpc_status s, v;
    const int a = rd_int(r, 0, W.count - 2);
    rd_guidance_settings(r, &g);
    rd_waypoint(r, &W.waypoints[a >= 0 && a < W.count - 1 ? a : 0], &from);
    rd_waypoint(r, &W.waypoints[a >= 0 && a < W.count - 1 ? a + 1 : 1], &to);
    rd_state(r, W.x, x);

    memset(&w, 0x5a, sizeof w);
    w_copy = w;
    s = auvmpc_guidance_wrap_angle(angle, &w);
    EXPECT(s, ST(OK) | ST(NON_FINITE));
    CHECK(s == AUVMPC_STATUS_OK ? wrapped(w) : SAME(w, w_copy));
    CHECK(auvmpc_guidance_wrap_angle(angle, NULL) == AUVMPC_STATUS_INVALID_ARGUMENT);

    v = auvmpc_guidance_settings_validate(&g, detail_or_null(r));
    check_detail(v);
    EXPECT(v, ST(OK) | REJECTS);

    memset(&leg, 0x5a, sizeof leg);
    leg_copy = leg;
    s = auvmpc_guidance_leg_geometry(&from, &to, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        check_leg(&leg);
    } else {
        CHECK(SAME(leg, leg_copy));
    }

    memset(&ref, 0x5a, sizeof ref);
    ref_copy = ref;
    s = auvmpc_guidance_compute(&g, &from, &to, x, &ref);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        CHECK(v == AUVMPC_STATUS_OK);
        check_ref(&ref);
    } else {
        CHECK(SAME(ref, ref_copy));
    }
    CHECK(auvmpc_guidance_settings_default(NULL) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(auvmpc_guidance_settings_default(&g) == AUVMPC_STATUS_OK);
    CHECK(auvmpc_guidance_settings_validate(&g, NULL) == AUVMPC_STATUS_OK);
}

/* A mission read from the input: consistent legs of about 100 m at 1.7 m/s, then edits. */
static int rd_mission(reader *r, auvmpc_guidance_waypoint *w)
{
    const int count = rd_byte(r) % 8u == 0u ? rd_int(r, 0, AUVMPC_WAYPOINTS_MAX + 1)
                                            : rd_int(r, 2, 6);
    const int n = count >= 0 && count <= MISSION_MAX ? count : 2;
    const int edits = (int)(rd_byte(r) % 4u);
    int i;
    for (i = 0; i < n; ++i) {
        w[i].x = AUVMPC_R(100.0) * (auvmpc_real)((i + 1) / 2);
        w[i].y = AUVMPC_R(80.0) * (auvmpc_real)(i / 2);
        w[i].t = AUVMPC_R(60.0) * (auvmpc_real)i;
    }
    for (i = 0; i < edits && n > 0; ++i) {
        const int at = rd_int(r, 0, n - 1);
        if (at >= 0 && at < n) {
            rd_waypoint(r, &w[at], &w[at]);
        }
    }
    return count;
}

static auvmpc_guidance_manager *pick_manager(reader *r, auvmpc_guidance_manager *scratch)
{
    const unsigned b = rd_byte(r) % 16u;
    if (b == 13u || b == 14u) {
        *scratch = b == 13u ? half_manager : zero_manager;
        return scratch;
    }
    return b == 15u ? NULL : &W.manager;
}

static void op_manager_init(reader *r)
{
    static auvmpc_guidance_manager trial, copy;
    auvmpc_guidance_waypoint w[MISSION_MAX];
    const int count = rd_mission(r, w);
    const auvmpc_real radius = rd_real(r, AUVMPC_R(25.0));
    auvmpc_status s;
    memset(&trial, 0x5a, sizeof trial);
    copy = trial;
    s = auvmpc_guidance_mission_validate(w, count, radius, detail_or_null(r));
    check_detail(s);
    CHECK(s == auvmpc_guidance_manager_init(&trial, w, count, radius));
    if (s != AUVMPC_STATUS_OK) {
        CHECK(SAME(trial, copy));
    }
    memset(&trial, 0x5a, sizeof trial);
    s = auvmpc_guidance_manager_init(&trial, w, count, radius);
    EXPECT(s, ST(OK) | REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        CHECK(SAME(trial, copy));
    } else {
        CHECK(trial.count == count && trial.active == 1 && trial.complete == 0);
        CHECK(auvmpc_guidance_manager_check(&trial) == AUVMPC_STATUS_OK);
        if (rd_byte(r) & 1u) {
            W.manager = trial;
        }
    }
    CHECK(auvmpc_guidance_manager_check(NULL) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(auvmpc_guidance_manager_check(&zero_manager) == AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK(auvmpc_guidance_manager_check(&half_manager) == AUVMPC_STATUS_NOT_INITIALIZED);
    CHECK(auvmpc_guidance_manager_init(NULL, w, count, radius) ==
          AUVMPC_STATUS_INVALID_ARGUMENT);
}

/* A position for the manager's active leg: at the target, past it, or anywhere. */
static void rd_position_on_mission(reader *r, const auvmpc_guidance_manager *m,
                                   auvmpc_real x[AUVMPC_NX])
{
    const unsigned where = rd_byte(r) % 4u;
    rd_state(r, W.x, x);
    if (m != NULL && m->count >= 2 && m->count <= AUVMPC_WAYPOINTS_MAX && m->active >= 1 &&
        m->active < m->count && where < 2u) {
        const auvmpc_guidance_waypoint *to = &m->waypoints[m->active];
        x[AUVMPC_X] = to->x + (where == 0u ? AUVMPC_R(3.0) : AUVMPC_R(60.0));
        x[AUVMPC_Y] = to->y - AUVMPC_R(2.0);
    }
}

static void check_guidance_output(const auvmpc_guidance_manager *m,
                                  const auvmpc_guidance_output *o, auvmpc_status s)
{
    check_ref(&o->ref);
    CHECK(o->active >= 1 && o->active < m->count && o->active == m->active);
    CHECK(is_flag(o->switched) && is_flag(o->missed) && is_flag(o->complete));
    CHECK(!o->missed || o->switched);
    CHECK(o->complete == (s == AUVMPC_STATUS_MISSION_COMPLETE));
}

static void op_manager_update(reader *r)
{
    static auvmpc_guidance_manager scratch, copy;
    auvmpc_guidance_settings g;
    auvmpc_guidance_output out, out_copy;
    auvmpc_guidance_leg leg, leg_copy;
    auvmpc_guidance_manager *m = pick_manager(r, &scratch);
    auvmpc_real x[AUVMPC_NX], t = W.t, when, when_copy;
    const int steps = 1 + (int)(rd_byte(r) % 16u);
    int k, reached, missed, reached_copy, missed_copy, index;
    auvmpc_status s;
    rd_guidance_settings(r, &g);
    for (k = 0; k < steps && k < 32; ++k) {
        t = rd_real(r, t + AUVMPC_R(1.0));
        rd_position_on_mission(r, m, x);
        if (m != NULL) {
            copy = *m;
        }
        memset(&out, 0x5a, sizeof out);
        out_copy = out;
        s = auvmpc_guidance_manager_step(m, &g, t, x, &out);
        EXPECT(s, ST(OK) | ST(MISSION_COMPLETE) | REJECTS);
        if (is_rejection(s)) {
            CHECK(SAME(out, out_copy));
            CHECK(m == NULL || SAME(*m, copy));
        } else {
            check_guidance_output(m, &out, s);
        }
    }
    index = rd_int(r, 0, MISSION_MAX);
    memset(&when, 0x5a, sizeof when);
    when_copy = when;
    reached = missed = reached_copy = missed_copy = 0x5a5a;
    CHECK(auvmpc_guidance_manager_arrival(m, index, NULL, &when, &missed) != AUVMPC_STATUS_OK);
    CHECK(SAME(when, when_copy) && missed == missed_copy);
    s = auvmpc_guidance_manager_arrival(m, index, &reached, &when, &missed);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        CHECK(is_flag(reached) && is_flag(missed) && finite(when));
        CHECK(reached || (is_zero(when) && missed == 0));
    } else {
        CHECK(SAME(when, when_copy) && reached == reached_copy && missed == missed_copy);
    }
    rd_state(r, W.x, x);
    memset(&leg, 0x5a, sizeof leg);
    leg_copy = leg;
    s = auvmpc_guidance_manager_active_leg(m, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    EXPECT(s, ST(OK) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        check_leg(&leg);
    } else {
        CHECK(SAME(leg, leg_copy));
    }
}

/* ---- schedule ------------------------------------------------------------------------------ */

static void mutate_schedule_settings(reader *r, auvmpc_schedule_settings *s)
{
    switch (rd_int(r, 0, 9)) {
    case 0: s->period = rd_real(r, s->period); break;
    case 8: s->turn_radius_speed = rd_real(r, AUVMPC_R(16.0)); break;
    case 9: s->wait_for_lead = rd_int(r, 0, 2); break; /* 2: refused */
    case 1: s->distance = rd_int(r, 0, 1); break;
    case 2: s->use_current = rd_int(r, 0, 1); break;
    case 3: s->replan_at_switch = rd_int(r, 0, 1); break;
    case 4: s->min_surge_speed = rd_real(r, s->min_surge_speed); break;
    case 5: s->rk4_steps = rd_int(r, 1, AUVMPC_SCHEDULE_RK4_STEPS_MAX); break;
    case 6: s->bisection_iterations = rd_int(r, 1, AUVMPC_SCHEDULE_BISECTIONS_MAX); break;
    default: s->simulations_per_step = rd_int(r, 0, AUVMPC_SCHEDULE_BISECTIONS_MAX + 3); break;
    }
}

static void check_plan(const auvmpc_schedule_plan *plan, const auvmpc_model_params *p,
                       auvmpc_status s)
{
    CHECK(finite(plan->thrust) && plan->thrust >= p->F_T_min && plan->thrust <= p->F_T_max);
    CHECK(finite(plan->surge_speed) && finite(plan->covered));
    CHECK(finite(plan->distance) && finite(plan->time_left));
    CHECK((int)plan->reason >= 0 && (int)plan->reason <= 3);
    CHECK(plan->feasible == (plan->reason == AUVMPC_SCHEDULE_ON_TIME));
    CHECK((s == AUVMPC_STATUS_OK) == (plan->feasible == 1));
    CHECK(plan->simulations >= 0 && plan->simulations <= AUVMPC_SCHEDULE_BISECTIONS_MAX + 3);
}

static void rd_request(reader *r, auvmpc_schedule_request *q)
{
    q->distance = rd_real(r, AUVMPC_R(300.0));
    q->time_left = rd_real(r, AUVMPC_R(170.0));
    q->surge_speed = rd_real(r, AUVMPC_R(1.6));
    q->current_along = rd_real(r, AUVMPC_R(0.1));
    q->target = rd_int(r, 0, 8);
    q->current_cross = rd_real(r, AUVMPC_R(0.1));
    /* the turn a plan re-counts at its own speed (schedule.h): none, or a path or pursuit turn
     * of fuzzed geometry (unknown modes and out-of-range values included, refused) */
    memset(&q->turn, 0, sizeof q->turn);
    q->turn.mode = rd_int(r, 0, 3);
    if (q->turn.mode != 0) {
        q->turn.radius_speed = rd_real(r, AUVMPC_R(20.0));
        q->turn.min_speed = rd_real(r, AUVMPC_R(1.0));
        q->turn.heading = rd_real(r, AUVMPC_R(3.5));
        q->turn.dpsi = rd_real(r, AUVMPC_R(3.5));
        q->turn.cross = rd_real(r, AUVMPC_R(30.0));
        q->turn.left = rd_real(r, AUVMPC_R(60.0));
        q->turn.lookahead = rd_real(r, AUVMPC_R(20.0));
        q->turn.far_ratio = rd_real(r, AUVMPC_R(1.0));
        q->turn.speed_loss = rd_real(r, AUVMPC_R(0.1));
        q->turn.counted = rd_real(r, AUVMPC_R(20.0));
    }
}

static void op_schedule(reader *r)
{
    static auvmpc_schedule_job job, job_copy;
    auvmpc_schedule_settings settings = W.settings.schedule;
    auvmpc_schedule_request q;
    auvmpc_schedule_plan plan, plan_copy;
    const auvmpc_model *m = pick_model(r);
    const int changes = (int)(rd_byte(r) % 3u);
    const int chunk = rd_int(r, 1, 8);
    auvmpc_status s, sj;
    int i, done = 0;
    for (i = 0; i < changes; ++i) {
        mutate_schedule_settings(r, &settings);
    }
    rd_request(r, &q);
    s = auvmpc_schedule_settings_validate(&settings, detail_or_null(r));
    EXPECT(s, ST(OK) | REJECTS);
    check_detail(s);
    memset(&plan, 0x5a, sizeof plan);
    plan_copy = plan;
    s = auvmpc_schedule_compute(m, &settings, &q, &plan);
    EXPECT(s, ST(OK) | ST(SCHEDULE_INFEASIBLE) | REJECTS);
    if (is_rejection(s)) {
        CHECK(SAME(plan, plan_copy));
    } else {
        check_plan(&plan, &m->p, s);
        /* the request's distance, or with a turn the one at the plan's own speed */
        CHECK(q.turn.mode != 0 ? AUVMPC_ISFINITE(plan.distance)
                               : SAME(plan.distance, q.distance));
        CHECK(SAME(plan.time_left, q.time_left));
        CHECK(plan.target == q.target);
    }
    /* The same plan spread over calls of the job: byte-identical to the whole plan. */
    memset(&job, 0x5a, sizeof job);
    job_copy = job;
    sj = auvmpc_schedule_job_start(&job, m, &settings, &q);
    EXPECT(sj, ST(OK) | REJECTS);
    CHECK((sj == AUVMPC_STATUS_OK) == !is_rejection(s));
    if (sj != AUVMPC_STATUS_OK) {
        CHECK(memcmp(&job, &job_copy, sizeof job) == 0);
        return;
    }
    for (i = 0; i < 2 * (AUVMPC_SCHEDULE_BISECTIONS_MAX + 3) && !done; ++i) {
        sj = auvmpc_schedule_job_step(&job, m, chunk, &done);
        EXPECT(sj, ST(OK) | ST(SCHEDULE_INFEASIBLE) | ST(INVALID_ARGUMENT));
        if (sj == AUVMPC_STATUS_INVALID_ARGUMENT) {
            CHECK(chunk < 1);
            break;
        }
        CHECK(is_flag(done));
    }
    if (done) {
        CHECK(sj == s);
        CHECK(SAME(job.plan, plan));
        /* a finished job only repeats its status */
        CHECK(auvmpc_schedule_job_step(&job, m, 1, &done) == s && done == 1);
    }
    CHECK(auvmpc_schedule_job_step(&zero_job, &W.model, 1, &done) ==
          AUVMPC_STATUS_NOT_INITIALIZED);
    {
        static auvmpc_schedule_job half_copy;
        half_copy = half_job;
        CHECK(auvmpc_schedule_job_step(&half_job, &W.model, 1, &done) ==
              AUVMPC_STATUS_NOT_INITIALIZED);
        CHECK(SAME(half_job, half_copy));
    }
}

static void op_scheduler(reader *r)
{
    static auvmpc_schedule copy, scratch;
    auvmpc_schedule_settings settings = W.settings.schedule;
    auvmpc_schedule_request q, q_copy;
    auvmpc_schedule_plan plan;
    auvmpc_real x[AUVMPC_NX];
    auvmpc_schedule *sc = &W.scheduler;
    const auvmpc_real current[2] = {W.estimator.north, W.estimator.east};
    const auvmpc_real *est = rd_byte(r) % 4u == 0u ? NULL : current;
    const auvmpc_real t = rd_real(r, W.t + AUVMPC_R(1.0));
    const unsigned pick = rd_byte(r) % 16u;
    int due = 0x5a5a, updated = 0x5a5a;
    auvmpc_status s;
    if (pick == 13u || pick == 14u) {
        scratch = pick == 13u ? half_scheduler : zero_scheduler;
        sc = &scratch;
    } else if (pick == 15u) {
        sc = NULL;
    }
    if (rd_byte(r) % 4u == 0u) {
        mutate_schedule_settings(r, &settings);
    }
    rd_position_on_mission(r, &W.manager, x);

    s = auvmpc_schedule_is_due(sc, &settings, &W.manager, t, &due);
    EXPECT(s, ST(OK) | REJECTS);
    CHECK(s == AUVMPC_STATUS_OK ? is_flag(due) : due == 0x5a5a);

    memset(&q, 0x5a, sizeof q);
    q_copy = q;
    s = auvmpc_schedule_request_build(&settings, &W.manager, t, x, est, &q);
    EXPECT(s, ST(OK) | ST(MISSION_COMPLETE) | REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        CHECK(finite(q.distance) && finite(q.time_left) && finite(q.surge_speed) &&
              finite(q.current_along) && finite(q.current_cross));
        CHECK(q.target == W.manager.active);
    } else {
        CHECK(SAME(q, q_copy));
    }

    if (sc != NULL) {
        copy = *sc;
    }
    s = auvmpc_schedule_step(sc, &W.model, &settings, &W.manager, t, x, est, &updated);
    EXPECT(s, ST(OK) | ST(SCHEDULE_INFEASIBLE) | ST(MISSION_COMPLETE) | REJECTS);
    if (s == AUVMPC_STATUS_OK || s == AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        CHECK(is_flag(updated));
        if (updated) {
            check_plan(&sc->plan, &W.model.p, s);
        }
        CHECK(s == AUVMPC_STATUS_OK || updated);
    } else {
        CHECK(updated == 0x5a5a);
        CHECK(sc == NULL || SAME(*sc, copy));
    }

    /* A plan from anywhere: accepted if finite, else refused with nothing changed. */
    plan = W.scheduler.plan;
    plan.thrust = rd_real(r, plan.thrust);
    plan.surge_speed = rd_real(r, plan.surge_speed);
    plan.target = rd_int(r, 0, 8);
    if (sc != NULL) {
        copy = *sc;
    }
    s = auvmpc_schedule_accept(sc, &settings, rd_real(r, t), &plan);
    EXPECT(s, ST(OK) | REJECTS);
    if (s != AUVMPC_STATUS_OK && sc != NULL) {
        CHECK(SAME(*sc, copy));
    }
    if (s == AUVMPC_STATUS_OK && sc == &W.scheduler) {
        CHECK(finite(W.scheduler.next_time));
    }

    /* The surge feedback: an observation changes nothing when refused, and the factor stays
     * finite and inside its range. */
    if (sc != NULL) {
        copy = *sc;
    }
    s = auvmpc_schedule_observe(sc, &W.model, &settings, rd_real(r, t), rd_real(r, x[AUVMPC_U]),
                                rd_real(r, x[AUVMPC_R]), rd_real(r, AUVMPC_R(100.0)));
    EXPECT(s, ST(OK) | REJECTS);
    if (s != AUVMPC_STATUS_OK && sc != NULL) {
        CHECK(SAME(*sc, copy));
    }
    if (s == AUVMPC_STATUS_OK && sc == &W.scheduler) {
        CHECK(finite(sc->thrust_factor) &&
              sc->thrust_factor >= AUVMPC_SCHEDULE_THRUST_FACTOR_MIN * AUVMPC_R(0.999) &&
              sc->thrust_factor <= AUVMPC_SCHEDULE_THRUST_FACTOR_MAX * AUVMPC_R(1.001));
    }
}

static void op_estimator(reader *r)
{
    static auvmpc_estimator trial, copy;
    auvmpc_estimator *e = &W.estimator;
    auvmpc_estimator_settings es;
    auvmpc_real g[2], w[2];
    auvmpc_status s;
    const unsigned pick = rd_byte(r) % 16u;
    int k;
    const int samples = 1 + (int)(rd_byte(r) % 8u);
    memset(&trial, 0x5a, sizeof trial);
    copy = trial;
    es.time_constant = rd_real(r, AUVMPC_R(30.0));
    s = auvmpc_estimator_settings_validate(&es, detail_or_null(r));
    check_detail(s);
    CHECK(s == auvmpc_estimator_init(&trial, &es));
    CHECK(s == AUVMPC_STATUS_OK || SAME(trial, copy));
    s = auvmpc_estimator_init(&trial, &es);
    EXPECT(s, ST(OK) | REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        CHECK(SAME(trial, copy));
    } else if (pick == 13u) {
        W.estimator = trial;
    }
    if (pick == 12u || pick == 14u) {
        trial = pick == 12u ? half_estimator : zero_estimator;
        e = &trial;
    } else if (pick == 15u) {
        e = NULL;
    }
    for (k = 0; k < samples && k < 16; ++k) {
        const auvmpc_real dt = rd_real(r, AUVMPC_R(0.1));
        const auvmpc_real psi = rd_real(r, AUVMPC_R(0.5));
        g[0] = rd_real(r, AUVMPC_R(1.7));
        g[1] = rd_real(r, AUVMPC_R(0.1));
        w[0] = rd_real(r, AUVMPC_R(1.6));
        w[1] = rd_real(r, AUVMPC_R(-0.05));
        if (e != NULL) {
            copy = *e;
        }
        s = auvmpc_estimator_update(e, dt, psi, g, w);
        EXPECT(s, ST(OK) | REJECTS);
        if (s != AUVMPC_STATUS_OK) {
            CHECK(e == NULL || SAME(*e, copy));
        } else {
            /* A convex combination of samples of at most 2 sqrt(2) SPEED_MAX. */
            const auvmpc_real limit = AUVMPC_R(3.0) * AUVMPC_SCHEDULE_SPEED_MAX;
            CHECK(finite(e->north) && finite(e->east));
            CHECK(AUVMPC_FABS(e->north) <= limit && AUVMPC_FABS(e->east) <= limit);
        }
    }
}

/* ---- autopilot --------------------------------------------------------------------------- */

static void mutate_autopilot_settings(reader *r, auvmpc_autopilot_settings *s)
{
    switch (rd_int(r, 0, 5)) {
    case 0:
    case 1: mutate_solver_settings(r, &s->solver); break;
    case 2: mutate_schedule_settings(r, &s->schedule); break;
    case 3:
        s->guidance.law = rd_int(r, 0, 1);
        s->guidance.lookahead = rd_real(r, s->guidance.lookahead);
        s->guidance.min_speed = rd_real(r, s->guidance.min_speed);
        break;
    case 4: s->acceptance_radius = rd_real(r, s->acceptance_radius); break;
    default: s->estimator.time_constant = rd_real(r, s->estimator.time_constant); break;
    }
}

static void op_autopilot_init(reader *r)
{
    auvmpc_autopilot_settings s, s_copy;
    auvmpc_guidance_waypoint w[MISSION_MAX];
    const int preset = rd_int(r, -1, 2), law = rd_int(r, -1, 2);
    const int changes = (int)(rd_byte(r) % 4u);
    const int own_mission = (int)(rd_byte(r) % 4u == 0u);
    const auvmpc_model *m = pick_model(r);
    int count, i;
    auvmpc_status st;
    memset(&s, 0x5a, sizeof s);
    s_copy = s;
    st = auvmpc_autopilot_settings_default((auvmpc_preset)preset, (auvmpc_guidance_law)law, &s);
    if ((preset == 0 || preset == 1) && (law == 0 || law == 1)) {
        CHECK(st == AUVMPC_STATUS_OK);
    } else {
        CHECK(st == AUVMPC_STATUS_INVALID_ARGUMENT && SAME(s, s_copy));
        s = W.settings;
    }
    for (i = 0; i < changes; ++i) {
        mutate_autopilot_settings(r, &s);
    }
    if (own_mission) {
        count = rd_mission(r, w);
    } else {
        count = W.count;
        memcpy(w, W.waypoints, sizeof w);
    }
    memset(&autopilot_trial, 0x5a, sizeof autopilot_trial);
    autopilot_copy = autopilot_trial;
    {
        /* Settings the validator refuses are refused by init (for a real model). */
        const auvmpc_status v = auvmpc_autopilot_settings_validate(&s, detail_or_null(r));
        check_detail(v);
        EXPECT(v, ST(OK) | REJECTS);
        st = auvmpc_autopilot_init(&autopilot_trial, m, &s, w, count);
        CHECK(v == AUVMPC_STATUS_OK || m != &W.model || st != AUVMPC_STATUS_OK);
        CHECK(m == &W.model || st != AUVMPC_STATUS_OK);
    }
    EXPECT(st, ST(OK) | ST(NOT_POSITIVE_DEFINITE) | REJECTS);
    if (st != AUVMPC_STATUS_OK) {
        CHECK(memcmp(&autopilot_trial, &autopilot_copy, sizeof autopilot_trial) == 0);
        return;
    }
    if (too_slow(&s.solver)) {
        return;
    }
    W.autopilot = autopilot_trial;
    W.settings = s;
    W.count = count;
    memcpy(W.waypoints, w, sizeof w);
    W.dt = s.solver.sampling_time;
    W.t = AUVMPC_R(0.0);
    initial_state(W.x);
    W.x[AUVMPC_X] = w[0].x;
    W.x[AUVMPC_Y] = w[0].y;
}

static void check_autopilot_output(const auvmpc_autopilot *ap, const auvmpc_autopilot_output *o,
                                   auvmpc_status s)
{
    const unsigned solver_ok = ST(OK) | ST(SATURATED) | ST(RECOVERED) | ST(DIVERGED);
    CHECK(in_bounds(&ap->solver.model.p, o->inputs));
    CHECK(o->active_waypoint >= 1 && o->active_waypoint < ap->manager.count);
    CHECK(is_flag(o->complete) && is_flag(o->switched) && is_flag(o->missed));
    CHECK(finite(o->thrust_nominal)); /* a reference, not a command: 0 before any plan */
    if (s == AUVMPC_STATUS_NON_FINITE) {
        return; /* only the safe command and the mission progress are reported */
    }
    CHECK(wrapped(o->psi_d) && wrapped(o->chi_d));
    CHECK(finite(o->surge_speed_d) && finite(o->cross_track) && finite(o->along_track));
    CHECK(finite(o->residual) && o->residual >= AUVMPC_R(0.0));
    CHECK(finite(o->residual_after) && finite(o->gmres_residual));
    CHECK(finite(o->current[0]) && finite(o->current[1]));
    CHECK(is_flag(o->schedule_updated) && is_flag(o->schedule_feasible));
    CHECK(o->saturated >= 0 && o->saturated <= 7);
    CHECK(o->complete == (s == AUVMPC_STATUS_MISSION_COMPLETE));
    EXPECT((auvmpc_status)o->solver_status, solver_ok);
    EXPECT((auvmpc_status)o->schedule_status, ST(OK) | ST(SCHEDULE_INFEASIBLE) | REJECTS);
}

/* A measurement of the plant state, sometimes with a fault. */
static void rd_measurement(reader *r, auvmpc_autopilot_measurement *m)
{
    const unsigned fault = rd_byte(r);
    const auvmpc_real rel = W.current.direction - W.x[AUVMPC_PSI];
    memcpy(m->state, W.x, sizeof W.x);
    m->has_water_velocity = W.water;
    m->water_velocity[0] = W.x[AUVMPC_U] - W.current.speed * AUVMPC_COS(rel);
    m->water_velocity[1] = W.x[AUVMPC_V] - W.current.speed * AUVMPC_SIN(rel);
    switch (fault % 8u) {
    case 0: { /* one component replaced */
        const int at = rd_int(r, 0, AUVMPC_NX - 1);
        if (at >= 0 && at < AUVMPC_NX) {
            m->state[at] = rd_real(r, m->state[at]);
        }
        break;
    }
    case 1: /* DVL water track */
        m->water_velocity[0] = rd_real(r, m->water_velocity[0]);
        m->water_velocity[1] = rd_real(r, m->water_velocity[1]);
        m->has_water_velocity = rd_int(r, 0, 1);
        break;
    case 2: { /* next to the active waypoint: the mission moves on */
        const auvmpc_guidance_manager *mg = &W.autopilot.manager;
        if (mg->active >= 1 && mg->active < mg->count) {
            m->state[AUVMPC_X] = mg->waypoints[mg->active].x + AUVMPC_R(2.0);
            m->state[AUVMPC_Y] = mg->waypoints[mg->active].y;
            memcpy(W.x, m->state, sizeof W.x);
        }
        break;
    }
    default:
        break;
    }
}

static auvmpc_autopilot *pick_autopilot(reader *r)
{
    const unsigned b = rd_byte(r) % 16u;
    if (b == 13u || b == 14u) {
        autopilot_trial = b == 13u ? half_autopilot : zero_autopilot;
        return &autopilot_trial;
    }
    return b == 15u ? NULL : &W.autopilot;
}

static void op_autopilot_start(reader *r)
{
    auvmpc_autopilot *ap = pick_autopilot(r);
    auvmpc_autopilot_measurement m;
    auvmpc_status s;
    rd_measurement(r, &m);
    if (ap != NULL) {
        autopilot_copy = *ap;
    }
    s = auvmpc_autopilot_start(ap, rd_real(r, W.t), &m);
    EXPECT(s, ST(OK) | ST(SCHEDULE_INFEASIBLE) | REJECTS);
    if (is_rejection(s) && ap != NULL) {
        CHECK(memcmp(ap, &autopilot_copy, sizeof *ap) == 0);
    }
}

static void op_autopilot_step(reader *r)
{
    const int steps = 1 + (int)(rd_byte(r) % 24u);
    int k;
    for (k = 0; k < steps && k < 48; ++k) {
        auvmpc_autopilot *ap = pick_autopilot(r);
        auvmpc_autopilot_measurement m;
        auvmpc_autopilot_output out, out_copy;
        const unsigned timing = rd_byte(r);
        const auvmpc_real t = timing % 8u == 7u ? rd_real(r, W.t) : W.t;
        const int null_output = timing == 255u;
        auvmpc_status s;
        rd_measurement(r, &m);
        if (ap != NULL) {
            autopilot_copy = *ap;
        }
        memset(&out, 0x5a, sizeof out);
        out_copy = out;
        s = auvmpc_autopilot_step(ap, t, &m, null_output ? NULL : &out);
        EXPECT(s, ST(OK) | ST(SATURATED) | ST(SCHEDULE_INFEASIBLE) | ST(RECOVERED) |
                      ST(DIVERGED) | ST(MISSION_COMPLETE) | REJECTS);
        if (s == AUVMPC_STATUS_NON_FINITE) {
            /* measurement rejected: safe command written, no state changed */
            CHECK(ap != NULL);
            CHECK(memcmp(ap, &autopilot_copy, sizeof *ap) == 0);
            if (!null_output) {
                check_autopilot_output(ap, &out, s);
            }
            continue;
        }
        if (is_rejection(s)) {
            CHECK(SAME(out, out_copy));
            CHECK(ap == NULL || memcmp(ap, &autopilot_copy, sizeof *ap) == 0);
            continue;
        }
        CHECK(ap != NULL && !null_output);
        check_autopilot_output(ap, &out, s);
        if (ap == &W.autopilot) {
            /* fly the plant over the period; a plant driven out of range starts afresh */
            auvmpc_real next[AUVMPC_NX];
            if (auvmpc_model_plant_rk4_step(&ap->solver.model, W.x, out.inputs, &W.current, W.dt,
                                            next) == AUVMPC_STATUS_OK) {
                memcpy(W.x, next, sizeof next);
            } else {
                initial_state(W.x);
            }
            W.t = t + W.dt;
        }
    }
}

/* ---- sim --------------------------------------------------------------------------------- */

static void op_sim(reader *r)
{
    static auvmpc_sim_result result, result_copy;
    auvmpc_sim_settings c;
    auvmpc_autopilot *ap = &autopilot_trial;
    /* The fuzzer may draw values just outside the range; above the buffer's real size the
     * harness would lie about its capacity (the caller's error, not the library's), so those
     * are clamped; negative ones stay, to test the rejection. */
    const int drawn_capacity = rd_int(r, 0, SIM_CAPACITY);
    const int capacity = drawn_capacity > SIM_CAPACITY ? SIM_CAPACITY : drawn_capacity;
    const int with_buffer = (int)(rd_byte(r) % 8u != 0u);
    int steps = 0x5a5a, k, sum;
    auvmpc_status s, s_steps;
    CHECK(auvmpc_sim_settings_default(NULL) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(auvmpc_sim_settings_default(&c) == AUVMPC_STATUS_OK);
    c.current.speed = rd_real(r, W.current.speed);
    c.current.direction = rd_real(r, W.current.direction);
    rd_state(r, W.x, c.initial_state);
    c.start_time = rd_real(r, W.t);
    c.duration = rd_real(r, AUVMPC_R(5.0) * W.dt);
    c.plant_substeps = rd_int(r, 1, AUVMPC_SIM_SUBSTEPS_MAX);
    c.water_velocity = rd_int(r, 0, 1);
    c.stop_at_completion = rd_int(r, 0, 1);
    autopilot_trial = W.autopilot;
    switch (rd_byte(r) % 16u) {
    case 14u: autopilot_trial = half_autopilot; break;
    case 15u: autopilot_trial = zero_autopilot; break;
    default: break;
    }
    CHECK(auvmpc_sim_steps(NULL, &c, &steps) == AUVMPC_STATUS_INVALID_ARGUMENT);
    CHECK(auvmpc_sim_steps(ap, &c, NULL) == AUVMPC_STATUS_INVALID_ARGUMENT && steps == 0x5a5a);
    {
        /* Settings the validator refuses, sim_steps refuses (as OUT_OF_DOMAIN). */
        const auvmpc_status v = auvmpc_sim_settings_validate(&c, detail_or_null(r));
        check_detail(v);
        EXPECT(v, ST(OK) | REJECTS);
        s_steps = auvmpc_sim_steps(ap, &c, &steps);
        CHECK(v == AUVMPC_STATUS_OK || s_steps != AUVMPC_STATUS_OK);
    }
    EXPECT(s_steps, ST(OK) | ST(INVALID_ARGUMENT) | ST(OUT_OF_DOMAIN) | ST(NOT_INITIALIZED));
    if (s_steps != AUVMPC_STATUS_OK) {
        CHECK(steps == 0x5a5a);
    } else {
        CHECK(steps >= 1);
    }
    /* Long runs only with a buffer too small for them (refused before running). */
    if (s_steps == AUVMPC_STATUS_OK && steps > SIM_CAPACITY && !(with_buffer && capacity > 0)) {
        return;
    }
    autopilot_copy = *ap;
    memset(&result, 0x5a, sizeof result);
    result_copy = result;
    s = auvmpc_sim_run(ap, &ap->solver.model, &c, with_buffer ? sim_samples : NULL,
                       with_buffer ? capacity : 0, &result);
    EXPECT(s, ST(OK) | ST(BUFFER_TOO_SMALL) | ST(INVALID_ARGUMENT) | ST(OUT_OF_DOMAIN) |
                  ST(NOT_INITIALIZED));
    if (s != AUVMPC_STATUS_OK) {
        CHECK(SAME(result, result_copy));
        /* Refused before the first step: the autopilot is untouched. (OUT_OF_DOMAIN may also
         * be the autopilot's refusal of a state the plant reached mid-run.) */
        if (s_steps != AUVMPC_STATUS_OK || s != AUVMPC_STATUS_OUT_OF_DOMAIN) {
            CHECK(memcmp(ap, &autopilot_copy, sizeof *ap) == 0);
        }
        CHECK(s != AUVMPC_STATUS_BUFFER_TOO_SMALL || (with_buffer && capacity < steps));
        return;
    }
    CHECK(s_steps == AUVMPC_STATUS_OK);
    CHECK(result.steps >= 0 && result.steps <= steps);
    CHECK(result.out_of_bounds == 0);
    CHECK(result.non_finite == 0 || result.non_finite == 1);
    CHECK((result.plant_status == AUVMPC_STATUS_OK) == (result.non_finite == 0));
    CHECK(is_flag(result.completed) && finite(result.end_time));
    for (k = 0, sum = 0; k < (int)AUVMPC_STATUS_COUNT; ++k) {
        CHECK(result.status_counts[k] >= 0);
        sum += result.status_counts[k];
    }
    CHECK(sum == result.steps);
    CHECK(result.samples == (with_buffer ? result.steps : 0));
    for (k = 0; k < result.samples; ++k) {
        const auvmpc_sim_sample *smp = &sim_samples[k];
        CHECK(in_bounds(&ap->solver.model.p, smp->inputs));
        CHECK(finite(smp->t) && finite(smp->step_time_us));
        CHECK(smp->status >= 0 && smp->status < (int)AUVMPC_STATUS_COUNT);
    }
}

/* ---- status names -------------------------------------------------------------------------- */

static void op_status_name(reader *r)
{
    const int code = rd_int(r, -3, (int)AUVMPC_STATUS_COUNT + 2);
    const char *name = auvmpc_status_name((auvmpc_status)code);
    CHECK(name != NULL && name[0] != '\0');
    CHECK((strcmp(name, "unknown") == 0) == (code < 0 || code >= (int)AUVMPC_STATUS_COUNT));
}

/* ---- the program ------------------------------------------------------------------------- */

typedef void (*operation)(reader *r);

static const operation operations[] = {
    op_params,        op_model_eval,     op_gmres,          op_solver_settings,
    op_solver_init,   op_solver_update,  op_solver_inspect, op_corrupt_solver,
    op_guidance,      op_manager_init,   op_manager_update, op_schedule,
    op_scheduler,     op_estimator,      op_autopilot_init, op_autopilot_step,
    op_autopilot_start, op_sim,          op_status_name};

/* Bounds the work of one input (the slowest operations run a few Newton initialisations). */
#define OPERATIONS_MAX 48

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r;
    int done = 0;
    const unsigned count = (unsigned)(sizeof operations / sizeof operations[0]);
    r.data = data;
    r.size = size;
    r.pos = 0;
    reset_world(rd_byte(&r));
    while (rd_left(&r) && done < OPERATIONS_MAX) {
        operations[rd_byte(&r) % count](&r);
        ++done;
    }
    return 0;
}
