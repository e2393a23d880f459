/* A segment of the Table 2 mission flown in closed loop, for the Cortex-M4F image (QEMU
 * mps2-an386) and, built from this same file with the host compiler, its host twin.
 *
 * The plant (auvmpc_model_plant_rk4_step with the Table 2 current, one RK4 step per control
 * period) runs in the same program as the autopilot, exactly as the host runner csrc/sim/sim.c
 * does it (sim.c itself needs POSIX clocks, so the loop is written out here): measure, step
 * the autopilot, advance the plant with the command held.
 *
 * Output, one line per control step, every real number as the hex bit pattern of its
 * auvmpc_real (so two runs compare bit for bit, or numerically after decoding):
 *   H auvmpc-mission v1 real=<float|double> steps=<n> dt=<hex>
 *   S <k> <wp> <switched> <planned> <planning> <status> <F_T> <d2> <d4> <x> <y> <psi> <u> <v> <r>
 *   E steps=<n> switches=<n> plans=<n> nonfinite=<n> outofbounds=<n> stack=<bytes|-1>
 * <wp> is the active waypoint numbered from 1 (as in Table 2 and the harness), <planned> 1
 * when a scheduler plan completed in the step, <planning> 1 when a plan spread over several
 * steps is still in progress after it (auvmpc_schedule.job_active), so a step did scheduler
 * work when either is 1; x..r is the measured state of step k. On the M4 the stack below the
 * call of auvmpc_autopilot_step is painted before every step and scanned after it: `stack`
 * is the deepest use of one step (with the markers).
 *
 * marker_begin() / marker_end() bracket every auvmpc_autopilot_step call; the QEMU plugin
 * qemu_insn_plugin.c counts the instructions executed between them. Exit status 0 when every
 * step ran with finite commands inside the bounds. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "auvmpc/autopilot.h"
#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"

/** Simulated seconds (t = 0 .. M4_MISSION_SECONDS): 520 s covers three waypoint switches, the
 *  arrivals at wp 2, 3 and 4 of Table 2 (wp 1 is the start; scheduled at 187, 444, 494 s). */
#ifndef M4_MISSION_SECONDS
#define M4_MISSION_SECONDS 520
#endif

#if defined(__GNUC__)
#define M4_MARKER __attribute__((noinline, noclone, used))
#else
#define M4_MARKER
#endif

void marker_begin(void);
void marker_end(void);

/* Different side effects keep the two markers from being folded into one function. */
static volatile unsigned int marker_begins;
static volatile unsigned int marker_ends;
M4_MARKER void marker_begin(void) { marker_begins = marker_begins + 1u; }
M4_MARKER void marker_end(void) { marker_ends = marker_ends + 1u; }

/* ---- stack high-water mark of one step (M4 image only) ----------------------------------- */
#if defined(__arm__) && defined(AUVMPC_M4_IMAGE)
#define STACK_PAINT_WORDS 2048u /* 8 KiB below the caller's frame */
#define STACK_PATTERN 0xC5A5C5A5u
#define READ_SP(sp) __asm__ volatile("mov %0, sp" : "=r"(sp))
static void stack_paint(volatile uint32_t *sp)
{
    volatile uint32_t *p = sp - STACK_PAINT_WORDS;
    while (p < sp) {
        *p++ = STACK_PATTERN;
    }
}
static long stack_used(volatile uint32_t *sp)
{
    volatile uint32_t *p = sp - STACK_PAINT_WORDS;
    while (p < sp && *p == STACK_PATTERN) {
        ++p;
    }
    return (long)(sp - p) * 4L;
}
#endif

/* ---- fixed-format output without printf's floating point ---------------------------------- */
static char *put_text(char *p, const char *s)
{
    while (*s != '\0') {
        *p++ = *s++;
    }
    return p;
}

static char *put_long(char *p, long v)
{
    char digits[24];
    int n = 0;
    unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    if (v < 0) {
        *p++ = '-';
    }
    do {
        digits[n++] = (char)('0' + (int)(u % 10ul));
        u /= 10ul;
    } while (u != 0ul);
    while (n > 0) {
        *p++ = digits[--n];
    }
    return p;
}

static char *put_real(char *p, auvmpc_real v)
{
    static const char hex[] = "0123456789abcdef";
#if AUVMPC_USE_FLOAT
    uint32_t bits;
    int shift = 28;
#else
    uint64_t bits;
    int shift = 60;
#endif
    memcpy(&bits, &v, sizeof bits);
    for (; shift >= 0; shift -= 4) {
        *p++ = hex[(bits >> shift) & 0xFu];
    }
    return p;
}

/* ---- the closed loop ---------------------------------------------------------------------- */
static auvmpc_autopilot autopilot; /* 12 KiB in float: static, never on the stack */
static char line[512];
static char out_buffer[4096];

/* What the navigation system reports (as csrc/sim/sim.c): the plant state and the DVL water track,
 * the over-ground velocity minus the current in body axes. */
static void measure(const auvmpc_model_current *c, const auvmpc_real x[AUVMPC_NX],
                    auvmpc_autopilot_measurement *m)
{
    const auvmpc_real rel = c->direction - x[AUVMPC_PSI];
    int i;
    for (i = 0; i < AUVMPC_NX; ++i) {
        m->state[i] = x[i];
    }
    m->has_water_velocity = 1;
    m->water_velocity[0] = x[AUVMPC_U] - c->speed * AUVMPC_COS(rel);
    m->water_velocity[1] = x[AUVMPC_V] - c->speed * AUVMPC_SIN(rel);
}

static int finite_and_in_bounds(const auvmpc_model *m, const auvmpc_real in[AUVMPC_NU])
{
    return AUVMPC_ISFINITE(in[0]) && AUVMPC_ISFINITE(in[1]) && AUVMPC_ISFINITE(in[2]) &&
           in[0] >= m->p.F_T_min && in[0] <= m->p.F_T_max && in[1] >= m->p.delta2_min &&
           in[1] <= m->p.delta2_max && in[2] >= m->p.delta4_min && in[2] <= m->p.delta4_max;
}

int main(void)
{
    static const auvmpc_guidance_waypoint waypoints[] = AUVMPC_C_AUV4_TABLE2_WAYPOINTS;
    const int count = AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT;
    const auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    auvmpc_model model;
    auvmpc_autopilot_settings settings;
    auvmpc_model_current current;
    auvmpc_real x[AUVMPC_NX];
    auvmpc_real dt;
    long stack_max = -1;
    int steps, k, i, switches = 0, plans = 0, nonfinite = 0, out_of_bounds = 0;
    char *p;

    setvbuf(stdout, out_buffer, _IOFBF, sizeof out_buffer);
    if (auvmpc_model_init(&model, &params) != AUVMPC_STATUS_OK ||
        auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                         &settings) != AUVMPC_STATUS_OK) {
        fputs("error: model or settings\n", stdout);
        return 2;
    }
    settings.acceptance_radius = AUVMPC_C_AUV4_TABLE2_ACCEPTANCE_RADIUS;
    if (auvmpc_autopilot_init(&autopilot, &model, &settings, waypoints, count) !=
        AUVMPC_STATUS_OK) {
        fputs("error: autopilot init\n", stdout);
        return 2;
    }
    current.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    for (i = 0; i < AUVMPC_NX; ++i) {
        x[i] = x0[i];
    }
    dt = settings.solver.sampling_time;
    /* A step starts at every k dt < duration (the ratio rounded to the nearest integer). */
    steps = (int)((auvmpc_real)M4_MISSION_SECONDS / dt + AUVMPC_R(0.5));

    p = put_text(line, "H auvmpc-mission v1 real=" AUVMPC_REAL_NAME " steps=");
    p = put_long(p, steps);
    p = put_text(p, " dt=");
    p = put_real(p, dt);
    *p++ = '\n';
    *p = '\0';
    fputs(line, stdout);

    /* The start-up work (first plan, Newton initialisation) ahead of the control loop, as a
     * firmware would do before the mission clock starts: every measured step is then an
     * ordinary control update. */
    {
        auvmpc_autopilot_measurement m0;
        auvmpc_status started;
        measure(&current, x, &m0);
        started = auvmpc_autopilot_start(&autopilot, AUVMPC_R(0.0), &m0);
        if (started != AUVMPC_STATUS_OK && started != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
            fputs("error: autopilot start\n", stdout);
            return 2;
        }
    }
    for (k = 0; k < steps; ++k) {
        const auvmpc_real t = (auvmpc_real)k * dt;
        auvmpc_autopilot_measurement m;
        auvmpc_autopilot_output out;
        auvmpc_status status;
#if defined(__arm__) && defined(AUVMPC_M4_IMAGE)
        volatile uint32_t *sp;
        long used;
        READ_SP(sp);
        stack_paint(sp);
#endif
        measure(&current, x, &m);
        marker_begin();
        status = auvmpc_autopilot_step(&autopilot, t, &m, &out);
        marker_end();
#if defined(__arm__) && defined(AUVMPC_M4_IMAGE)
        used = stack_used(sp);
        if (used > stack_max) {
            stack_max = used;
        }
#endif
        switches += out.switched;
        plans += out.schedule_updated;
        if (!finite_and_in_bounds(&model, out.inputs)) {
            if (AUVMPC_ISFINITE(out.inputs[0]) && AUVMPC_ISFINITE(out.inputs[1]) &&
                AUVMPC_ISFINITE(out.inputs[2])) {
                ++out_of_bounds;
            } else {
                ++nonfinite;
            }
        }
        p = put_text(line, "S ");
        p = put_long(p, k);
        *p++ = ' ';
        p = put_long(p, (long)out.active_waypoint + 1); /* numbered from 1 */
        *p++ = ' ';
        p = put_long(p, out.switched);
        *p++ = ' ';
        p = put_long(p, out.schedule_updated);
        *p++ = ' ';
        p = put_long(p, autopilot.scheduler.job_active);
        *p++ = ' ';
        p = put_long(p, (long)status);
        for (i = 0; i < AUVMPC_NU; ++i) {
            *p++ = ' ';
            p = put_real(p, out.inputs[i]);
        }
        for (i = 0; i < AUVMPC_NX; ++i) {
            *p++ = ' ';
            p = put_real(p, x[i]);
        }
        *p++ = '\n';
        *p = '\0';
        fputs(line, stdout);
        if (out.complete) {
            ++k;
            break;
        }
        if (auvmpc_model_plant_rk4_step(&model, x, out.inputs, &current, dt, x) !=
            AUVMPC_STATUS_OK) {
            ++nonfinite;
            ++k;
            break;
        }
    }

    p = put_text(line, "E steps=");
    p = put_long(p, k);
    p = put_text(p, " switches=");
    p = put_long(p, switches);
    p = put_text(p, " plans=");
    p = put_long(p, plans);
    p = put_text(p, " nonfinite=");
    p = put_long(p, nonfinite);
    p = put_text(p, " outofbounds=");
    p = put_long(p, out_of_bounds);
    p = put_text(p, " stack=");
    p = put_long(p, stack_max);
    *p++ = '\n';
    *p = '\0';
    fputs(line, stdout);
    fflush(stdout);
    return (nonfinite == 0 && out_of_bounds == 0) ? 0 : 1;
}
