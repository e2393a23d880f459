/* The shared decoding, checks and fixture of the per-entry-point harnesses (fuzz_decode.h).
 * Compiled into each harness program, once per real type. */
#include "fuzz_decode.h"

#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"

/* ---- checks ------------------------------------------------------------------------------- */

void fz_fail(const char *file, int line, const char *what)
{
    fprintf(stderr, "%s:%d: check failed [%s]: %s\n", file, line, AUVMPC_REAL_NAME, what);
    abort();
}

void fz_expect(const char *file, int line, auvmpc_status status, unsigned allowed)
{
    const int code = (int)status;
    char text[96];
    if (code < 0 || code >= (int)AUVMPC_STATUS_COUNT) {
        snprintf(text, sizeof text, "status %d is not a known status", code);
        fz_fail(file, line, text);
    }
    if ((allowed & (1u << (unsigned)code)) == 0u) {
        snprintf(text, sizeof text, "status %s is not allowed here", auvmpc_status_name(status));
        fz_fail(file, line, text);
    }
}

int fz_is_rejection(auvmpc_status s)
{
    return s == AUVMPC_STATUS_INVALID_ARGUMENT || s == AUVMPC_STATUS_NON_FINITE ||
           s == AUVMPC_STATUS_OUT_OF_DOMAIN || s == AUVMPC_STATUS_NOT_INITIALIZED ||
           s == AUVMPC_STATUS_NOT_POSITIVE_DEFINITE || s == AUVMPC_STATUS_BUFFER_TOO_SMALL;
}

int fz_finite(auvmpc_real v)
{
    return AUVMPC_ISFINITE(v) ? 1 : 0;
}

int fz_all_finite(const auvmpc_real *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!fz_finite(v[i])) {
            return 0;
        }
    }
    return 1;
}

int fz_wrapped(auvmpc_real a)
{
    return a > -AUVMPC_PI && a <= AUVMPC_PI;
}

int fz_is_flag(int v)
{
    return v == 0 || v == 1;
}

int fz_in_bounds(const auvmpc_model_params *p, const auvmpc_real in[AUVMPC_NU])
{
    return in[0] >= p->F_T_min && in[0] <= p->F_T_max && in[1] >= p->delta2_min &&
           in[1] <= p->delta2_max && in[2] >= p->delta4_min && in[2] <= p->delta4_max;
}

void fz_check_detail(auvmpc_status s, const auvmpc_status_detail *d)
{
    if (s == AUVMPC_STATUS_OK) {
        FZ_CHECK(d->field == AUVMPC_FIELD_NONE && d->rule == AUVMPC_RULE_NONE && d->index == -1);
    } else {
        FZ_CHECK(d->field >= 0 && d->field < (int)AUVMPC_FIELD_COUNT);
        FZ_CHECK(d->rule >= 0 && d->rule < (int)AUVMPC_RULE_COUNT);
        FZ_CHECK(d->index >= -1 && d->index < AUVMPC_WAYPOINTS_MAX + 2);
    }
}

/* ---- the byte reader ---------------------------------------------------------------------- */

void fz_begin(fz_reader *r, const uint8_t *data, size_t size)
{
    r->data = data;
    r->size = size;
    r->pos = 0;
}

unsigned fz_byte(fz_reader *r)
{
    return r->pos < r->size ? (unsigned)r->data[r->pos++] : 0u;
}

int fz_left(const fz_reader *r)
{
    return r->pos < r->size;
}

int fz_pick(fz_reader *r, int n)
{
    const unsigned b = fz_byte(r);
    return n <= 1 ? 0 : (int)(b % (unsigned)n);
}

int fz_int(fz_reader *r, int lo, int hi)
{
    const unsigned b = fz_byte(r);
    const unsigned span = (unsigned)(hi - lo) + 1u;
    switch (b) {
    case 255u: return INT_MIN;
    case 254u: return INT_MAX;
    case 253u: return lo - 1;
    case 252u: return hi + 1;
    case 251u: return -1;
    default: break;
    }
    if (span > 250u) {
        const unsigned low = fz_byte(r);
        return lo + (int)(((b << 8) | low) % span);
    }
    return lo + (int)(b % span);
}

#if AUVMPC_USE_FLOAT
#define FZ_TINY AUVMPC_R(1.0e-40) /* subnormal */
#else
#define FZ_TINY AUVMPC_R(1.0e-310)
#endif

/* The edge cases, by the byte's offset from 192. */
static auvmpc_real edge(fz_reader *r, unsigned k, auvmpc_real typical)
{
    switch (k) {
    case 0u: return AUVMPC_R(0.0);
    case 1u: return -AUVMPC_R(0.0);
    case 2u: return AUVMPC_R(1.0);
    case 3u: return AUVMPC_R(-1.0);
    case 4u: return (auvmpc_real)NAN;
    case 5u: return (auvmpc_real)INFINITY;
    case 6u: return -(auvmpc_real)INFINITY;
    case 7u: return AUVMPC_BIG;
    case 8u: return -AUVMPC_BIG;
    case 9u: return AUVMPC_BIG * AUVMPC_R(0.5);
    case 10u: return FZ_TINY;
    case 11u: return AUVMPC_EPS;
    case 12u: return -typical;
    case 13u: return typical * AUVMPC_R(1.0e3);
    case 14u: return typical * AUVMPC_R(1.0e-3);
    case 15u: return typical * AUVMPC_R(1.0e6);
    case 16u: return typical * AUVMPC_R(1.0e-6);
    case 17u: {
        auvmpc_real v;
        unsigned char bytes[sizeof(auvmpc_real)];
        size_t i;
        for (i = 0; i < sizeof bytes; ++i) {
            bytes[i] = (unsigned char)fz_byte(r);
        }
        memcpy(&v, bytes, sizeof v);
        return v;
    }
    case 18u: {
        const int small = (int)fz_byte(r) - 128;
        return (auvmpc_real)small;
    }
    case 19u: return typical + typical * AUVMPC_EPS;
    case 20u: return typical - typical * AUVMPC_EPS;
    case 21u: return AUVMPC_R(1.0e7);
    case 22u: return AUVMPC_R(1.0001e7);
    case 23u: return AUVMPC_R(100.0);
    case 24u: return AUVMPC_R(100.01);
    case 25u: return AUVMPC_PI;
    case 26u: return -AUVMPC_PI;
    case 27u: return AUVMPC_PI * AUVMPC_R(0.5);
    case 28u: return typical * AUVMPC_R(10.0);
    case 29u: return typical * AUVMPC_R(0.1);
    default:
        /* a coarse sweep of -2.. 2 typical */
        return typical * ((auvmpc_real)k - AUVMPC_R(46.0)) / AUVMPC_R(8.0);
    }
}

auvmpc_real fz_real(fz_reader *r, auvmpc_real typical)
{
    const unsigned b = fz_byte(r);
    if (b == 0u) {
        return typical;
    }
    if (b < 192u) {
        return typical * (AUVMPC_R(0.25) + (auvmpc_real)b / AUVMPC_R(128.0));
    }
    return edge(r, b - 192u, typical);
}

auvmpc_real fz_range(fz_reader *r, auvmpc_real lo, auvmpc_real hi)
{
    const unsigned b = fz_byte(r);
    unsigned low;
    if (b >= 240u) {
        return fz_real(r, (b & 1u) ? hi : lo);
    }
    low = fz_byte(r);
    {
        const unsigned grid = (b << 8) | low; /* 0 .. 61439 */
        const auvmpc_real f = (auvmpc_real)grid / AUVMPC_R(61439.0);
        return lo + (hi - lo) * f;
    }
}

void fz_state(fz_reader *r, const auvmpc_real around[AUVMPC_NX], auvmpc_real x[AUVMPC_NX])
{
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        x[i] = fz_real(r, around[i]);
    }
}

void fz_inputs(fz_reader *r, const auvmpc_model_params *p, auvmpc_real in[AUVMPC_NU])
{
    const auvmpc_real lo[AUVMPC_NU] = {p->F_T_min, p->delta2_min, p->delta4_min};
    const auvmpc_real hi[AUVMPC_NU] = {p->F_T_max, p->delta2_max, p->delta4_max};
    int i;
    for (i = 0; i < AUVMPC_NU; ++i) {
        in[i] = fz_range(r, lo[i], hi[i]);
    }
}

/* ---- the fixture -------------------------------------------------------------------------- */

void fz_model(auvmpc_model *model)
{
    const auvmpc_model_params p = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    memset(model, 0, sizeof *model);
    FZ_MUST(auvmpc_model_init(model, &p));
}

void fz_initial_state(auvmpc_real x[AUVMPC_NX])
{
    static const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    memcpy(x, x0, sizeof x0);
}

int fz_table2(auvmpc_guidance_waypoint w[FZ_MISSION_MAX])
{
    static const auvmpc_guidance_waypoint table2[] = AUVMPC_C_AUV4_TABLE2_WAYPOINTS;
    memcpy(w, table2, sizeof table2);
    return AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT;
}

int fz_mission(fz_reader *r, auvmpc_guidance_waypoint w[FZ_MISSION_MAX])
{
    const int wide = fz_pick(r, 8) == 7;
    const int drawn = wide ? fz_int(r, 0, AUVMPC_WAYPOINTS_MAX + 1) : fz_int(r, 2, 6);
    const int n = drawn >= 0 && drawn <= FZ_MISSION_MAX ? drawn : 2;
    const int edits = fz_pick(r, 4);
    int i;
    for (i = 0; i < n; ++i) {
        w[i].x = AUVMPC_R(100.0) * (auvmpc_real)((i + 1) / 2);
        w[i].y = AUVMPC_R(80.0) * (auvmpc_real)(i / 2);
        w[i].t = AUVMPC_R(60.0) * (auvmpc_real)i;
    }
    for (i = 0; i < edits && n > 0; ++i) {
        const int at = fz_pick(r, n);
        w[at].x = fz_real(r, w[at].x);
        w[at].y = fz_real(r, w[at].y);
        w[at].t = fz_real(r, w[at].t);
    }
    return drawn;
}

void fz_autopilot_settings(auvmpc_preset preset, auvmpc_guidance_law law,
                           auvmpc_autopilot_settings *s)
{
    FZ_MUST(auvmpc_autopilot_settings_default(preset, law, s));
    s->acceptance_radius = AUVMPC_C_AUV4_TABLE2_ACCEPTANCE_RADIUS;
}

void fz_mutate_solver(fz_reader *r, auvmpc_cgmres_settings *s)
{
    auvmpc_cgmres_weights *w = &s->weights;
    auvmpc_real *const reals[] = {
        &w->terminal[0], &w->terminal[1], &w->terminal[2], &w->stage[0],    &w->stage[1],
        &w->stage[2],    &w->thrust,      &w->rudder[0],   &w->rudder[1],   &w->dummy[0],
        &w->dummy[1],    &w->dummy[2],    &s->horizon,     &s->sampling_time, &s->zeta,
        &s->horizon_growth, &s->gmres_tolerance, &s->newton_tolerance,
        &s->divergence_residual, &w->rudder_rate[0], &w->rudder_rate[1]};
    const int nreal = (int)(sizeof reals / sizeof reals[0]);
    const int k = fz_pick(r, nreal + 5);
    switch (k - nreal) {
    case 0: s->horizon_steps = fz_int(r, 1, AUVMPC_N_MAX); break;
    case 1: s->kmax = fz_int(r, 1, AUVMPC_KMAX_MAX); break;
    /* Newton's start-up is the costly part: few iterations keep an input fast */
    case 2: s->newton_iterations = fz_int(r, 1, 12); break;
    case 3: s->newton_restarts = fz_int(r, 1, 4); break;
    case 4: s->divergence_updates = fz_int(r, 1, 40); break;
    default: *reals[k] = fz_real(r, *reals[k]); break;
    }
}

void fz_mutate_schedule(fz_reader *r, auvmpc_schedule_settings *s)
{
    switch (fz_pick(r, 16)) {
    case 0: s->period = fz_real(r, s->period); break;
    case 1: s->distance = fz_int(r, 0, 1); break;
    case 2: s->use_current = fz_int(r, 0, 1); break;
    case 3: s->replan_at_switch = fz_int(r, 0, 1); break;
    case 4: s->min_surge_speed = fz_real(r, s->min_surge_speed); break;
    case 5: s->rk4_steps = fz_int(r, 1, AUVMPC_SCHEDULE_RK4_STEPS_MAX); break;
    case 6: s->bisection_iterations = fz_int(r, 1, AUVMPC_SCHEDULE_BISECTIONS_MAX); break;
    case 7: s->simulations_per_step = fz_int(r, 0, AUVMPC_SCHEDULE_BISECTIONS_MAX + 3); break;
    case 8: s->step_period = fz_real(r, AUVMPC_R(0.1)); break;
    case 9: s->feedback_period = fz_real(r, AUVMPC_R(10.0)); break;
    case 10: s->feedback_gain = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(1.0)); break;
    case 11: s->path_lookahead = fz_real(r, AUVMPC_R(20.0)); break;
    case 12: s->path_lookahead_far_ratio = fz_range(r, AUVMPC_R(0.05), AUVMPC_R(1.0)); break;
    case 13: s->turn_radius_speed = fz_real(r, AUVMPC_R(16.0)); break;
    case 14: s->turn_speed_loss = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(0.1)); break;
    default: s->wait_for_lead = fz_int(r, 0, 1); break;
    }
}

void fz_mutate_navigation(fz_reader *r, auvmpc_navigation_settings *s)
{
    auvmpc_real *const reals[] = {
        &s->sigma_position, &s->sigma_heading, &s->sigma_velocity, &s->sigma_yaw_rate,
        &s->accel_surge,    &s->accel_sway,    &s->accel_yaw,      &s->position_walk,
        &s->heading_walk,   &s->current_walk,  &s->current_initial, &s->gate};
    const int nreal = (int)(sizeof reals / sizeof reals[0]);
    const int k = fz_pick(r, nreal + 2);
    if (k == nreal) {
        /* small counts reach the reset after a few outliers */
        s->gate_reset = fz_int(r, 1, 6);
    } else if (k == nreal + 1) {
        s->enabled = fz_int(r, 0, 1);
    } else {
        *reals[k] = fz_real(r, *reals[k]);
    }
}
