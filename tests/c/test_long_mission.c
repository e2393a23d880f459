/* A long survey: a lawn-mower pattern (400 m lanes, 50 m apart, 20 lanes east then back west)
 * flown for hours at 1.8 m/s through the Table 2 current. One autopilot holds at most
 * AUVMPC_WAYPOINTS_MAX waypoints, so each batch is that many waypoints of the pattern, and at
 * the end of a batch the autopilot is re-initialised with the next one, starting from the
 * waypoint just reached, at the same plant state and on the same clock (consistent times:
 * cumulative distance / 1.8 m/s from the re-initialisation).
 *
 * Checks: no non-finite value (commands, states, telemetry), no command outside the bounds, no
 * solver divergence, statistics that do not drift (rms arrival lag, mean |cross-track| and rms
 * residual of the last window within bounds of the first window's), and memory that does not
 * grow (resident set from /proc/self/statm).
 *
 * Duration: the first argument or AUVMPC_LONG_MISSION_HOURS (environment), in simulated hours;
 * 10 by default, which ctest runs (about 5 s per real type on a desktop x86-64). The fast mode
 * of the sanitized and coverage builds is 1 hour (AUVMPC_LONG_MISSION_HOURS=1, set by
 * cmake/run_sanitized_tests.cmake and cmake/run_coverage.cmake):
 *   AUVMPC_LONG_MISSION_HOURS=1 build/tests/test_long_mission_float
 * The windows compared are min(1 h, duration / 4) long. */
#define _POSIX_C_SOURCE 199309L
#include <stdlib.h>
#include <time.h>

#include "auvmpc/autopilot.h"
#include "check.h"
#include "fixture.h"

/* AddressSanitizer grows the resident set by itself (shadow pages, fake stacks). */
#if defined(__SANITIZE_ADDRESS__)
#define UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define UNDER_ASAN 1
#endif
#endif
#ifndef UNDER_ASAN
#define UNDER_ASAN 0
#endif

#define LANE_LENGTH 400.0
#define LANE_SPACING 50.0
#define LANES 20
#define SPEED 1.8
#define WINDOWS_MAX 64

static auvmpc_autopilot ap;

/* Waypoint i of the endless pattern: lane j = i / 2 runs north on even lanes, south on odd
 * ones; lanes move east for LANES lanes, then back west (a triangle wave). */
static void pattern_point(long i, double *x, double *y)
{
    const long j = i / 2, period = 2 * (LANES - 1);
    const long m = j % period;
    const long lane = m < LANES ? m : period - m;
    const int north_first = j % 2 == 0;
    const int second = (int)(i % 2);
    *x = (north_first ? second : !second) ? LANE_LENGTH : 0.0;
    *y = LANE_SPACING * (double)lane;
}

static double pattern_distance(long i) /* from waypoint i - 1 to i */
{
    double x0, y0, x1, y1;
    pattern_point(i - 1, &x0, &y0);
    pattern_point(i, &x1, &y1);
    return hypot(x1 - x0, y1 - y0);
}

/* A batch: waypoints first .. first + AUVMPC_WAYPOINTS_MAX - 1, the first at time t0. */
static int make_batch(long first, double t0, auvmpc_guidance_waypoint *wp)
{
    double t = t0;
    int i;
    for (i = 0; i < AUVMPC_WAYPOINTS_MAX; ++i) {
        double x, y;
        if (i > 0) {
            t += pattern_distance(first + i) / SPEED;
        }
        pattern_point(first + i, &x, &y);
        wp[i].x = (auvmpc_real)x;
        wp[i].y = (auvmpc_real)y;
        wp[i].t = (auvmpc_real)t;
    }
    return AUVMPC_WAYPOINTS_MAX;
}

/* Resident set size in kB (0 if /proc is not there). */
static long resident_kb(void)
{
    long size = 0, resident = 0;
    FILE *f = fopen("/proc/self/statm", "r");
    if (f == NULL) {
        return 0;
    }
    if (fscanf(f, "%ld %ld", &size, &resident) != 2) {
        resident = 0;
    }
    fclose(f);
    return resident * 4; /* 4 kB pages (x86-64, arm64 Linux defaults) */
}

typedef struct window_stats {
    long rss_kb; /* resident set at the window's first step */
    int steps, arrivals, recovered, infeasible;
    double lag_sq, lag_max, cross_abs, residual_sq, residual_max;
} window_stats;

static double rms_lag(const window_stats *w)
{
    return w->arrivals > 0 ? sqrt(w->lag_sq / w->arrivals) : 0.0;
}

static double mean_cross(const window_stats *w)
{
    return w->steps > 0 ? w->cross_abs / w->steps : 0.0;
}

static double rms_residual(const window_stats *w)
{
    return w->steps > 0 ? sqrt(w->residual_sq / w->steps) : 0.0;
}

static int all_finite(const auvmpc_real *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) {
            return 0;
        }
    }
    return 1;
}

int main(int argc, char **argv)
{
    static window_stats win[WINDOWS_MAX];
    static auvmpc_guidance_waypoint wp[AUVMPC_WAYPOINTS_MAX];
    const char *env = getenv("AUVMPC_LONG_MISSION_HOURS");
    const double hours = argc > 1 ? atof(argv[1]) : (env != NULL ? atof(env) : 10.0);
    const double duration = hours * 3600.0;
    const double window = duration / 4.0 < 3600.0 ? duration / 4.0 : 3600.0;
    const auvmpc_model model = fixture_model();
    auvmpc_autopilot_settings settings;
    auvmpc_model_current current;
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    auvmpc_real dt;
    long first = 0, steps, k, rss_start = 0, rss_end, rss_reference = 0;
    int batches = 1, windows, non_finite = 0, out_of_bounds = 0, diverged = 0, refused = 0;
    int w, last, reference_window = 1;
    struct timespec c0, c1;
    double cpu;
    if (!(hours > 0.0) || hours > 1000.0) {
        fprintf(stderr, "duration %g h out of range\n", hours);
        return 2;
    }
    windows = (int)(duration / window + 0.5);
    if (windows > WINDOWS_MAX) {
        windows = WINDOWS_MAX;
    }
    CHECK_STATUS(auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                                  &settings),
                 AUVMPC_STATUS_OK);
    dt = settings.solver.sampling_time;
    current.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    make_batch(first, 0.0, wp);
    CHECK_STATUS(auvmpc_autopilot_init(&ap, &model, &settings, wp, AUVMPC_WAYPOINTS_MAX),
                 AUVMPC_STATUS_OK);
    steps = (long)(duration / (double)dt + 0.5);
    printf("long mission [%s]: %.2f h simulated (%ld steps), windows of %.0f min, batches of %d "
           "waypoints\n",
           AUVMPC_REAL_NAME, hours, steps, window / 60.0, AUVMPC_WAYPOINTS_MAX);
    clock_gettime(CLOCK_MONOTONIC, &c0);
    for (k = 0; k < steps; ++k) {
        /* the clock as a firmware keeps it: step count times the period */
        const auvmpc_real t = (auvmpc_real)k * dt;
        const double td = (double)k * (double)dt;
        window_stats *s;
        auvmpc_autopilot_measurement m;
        auvmpc_autopilot_output out;
        auvmpc_status status;
        w = (int)(td / window);
        s = &win[w < windows ? w : windows - 1];
        fixture_measure(x, &current, &m);
        status = auvmpc_autopilot_step(&ap, t, &m, &out);
        if (status == AUVMPC_STATUS_INVALID_ARGUMENT || status == AUVMPC_STATUS_OUT_OF_DOMAIN ||
            status == AUVMPC_STATUS_NOT_INITIALIZED || status == AUVMPC_STATUS_NON_FINITE) {
            ++refused;
            break;
        }
        if (k == 100) {
            rss_start = resident_kb();
        }
        if (s->steps == 0) {
            s->rss_kb = resident_kb();
        }
        if (!all_finite(out.inputs, AUVMPC_NU) || !isfinite(out.residual) ||
            !isfinite(out.cross_track) || !isfinite(out.psi_d)) {
            ++non_finite;
        }
        if (!fixture_in_bounds(&model, out.inputs)) {
            ++out_of_bounds;
        }
        diverged += status == AUVMPC_STATUS_DIVERGED;
        s->recovered += status == AUVMPC_STATUS_RECOVERED;
        s->infeasible += out.schedule_updated && !out.schedule_feasible;
        ++s->steps;
        s->cross_abs += fabs((double)out.cross_track);
        s->residual_sq += (double)out.residual * (double)out.residual;
        if ((double)out.residual > s->residual_max) {
            s->residual_max = (double)out.residual;
        }
        if (out.switched) {
            const int reached = out.complete ? ap.manager.count - 1 : out.active_waypoint - 1;
            const double lag = td - (double)ap.manager.waypoints[reached].t;
            ++s->arrivals;
            s->lag_sq += lag * lag;
            if (fabs(lag) > s->lag_max) {
                s->lag_max = fabs(lag);
            }
        }
        CHECK_STATUS(auvmpc_model_plant_rk4_step(&model, x, out.inputs, &current, dt, x),
                     AUVMPC_STATUS_OK);
        if (!all_finite(x, AUVMPC_NX)) {
            ++non_finite;
            break;
        }
        if (out.complete) {
            /* the next batch from the waypoint just reached, same state, same clock */
            first += AUVMPC_WAYPOINTS_MAX - 1;
            make_batch(first, td + (double)dt, wp);
            CHECK_STATUS(auvmpc_autopilot_init(&ap, &model, &settings, wp, AUVMPC_WAYPOINTS_MAX),
                         AUVMPC_STATUS_OK);
            ++batches;
            if (batches == 2) {
                reference_window = w + 1; /* the hand-over's code has run by then */
            }
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &c1);
    cpu = (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
    rss_end = resident_kb();
    for (w = 0; w < windows; ++w) {
        const window_stats *s = &win[w];
        printf("  %5.1f-%5.1f h: %3d arrivals, lag rms %5.2f s max %5.2f s, mean |cross| %5.2f m, "
               "residual rms %.3g max %.3g, recovered %d, infeasible plans %d, resident %ld kB\n",
               w * window / 3600.0, (w + 1) * window / 3600.0, s->arrivals, rms_lag(s),
               s->lag_max, mean_cross(s), rms_residual(s), s->residual_max, s->recovered,
               s->infeasible, s->rss_kb);
    }
    printf("  %ld steps in %.1f s wall (%.1f us/step), %d batches, non-finite %d, out of bounds "
           "%d, diverged %d, refused %d, resident %ld kB -> %ld kB\n",
           k, cpu, 1e6 * cpu / (double)(k > 0 ? k : 1), batches, non_finite, out_of_bounds,
           diverged, refused, rss_start, rss_end);
    CHECK(k == steps);
    CHECK(refused == 0 && non_finite == 0 && out_of_bounds == 0 && diverged == 0);
    /* no drift: the last window against the first (an absolute slack for tiny values) */
    last = windows - 1;
    CHECK(win[0].arrivals > 0 && win[last].arrivals > 0);
    CHECK(rms_lag(&win[last]) <= 2.0 * rms_lag(&win[0]) + 1.0);
    CHECK(win[last].lag_max <= 2.0 * win[0].lag_max + 2.0);
    CHECK(mean_cross(&win[last]) <= 2.0 * mean_cross(&win[0]) + 0.5);
    CHECK(rms_residual(&win[last]) <= 2.0 * rms_residual(&win[0]) + 0.05);
    /* The library allocates nothing: once every code path has run (the first window, and the
     * first batch hand-over if there is one), the resident set stays where it was. */
    if (reference_window < windows) {
        rss_reference = win[reference_window].rss_kb;
    } else {
        rss_reference = win[windows - 1].rss_kb;
    }
    printf("  resident set: %ld kB at window %d, %ld kB at the end\n", rss_reference,
           reference_window, rss_end);
    if (UNDER_ASAN) {
        printf("  (resident set not checked under AddressSanitizer)\n");
    } else {
        CHECK(rss_end - rss_reference <= 64);
    }
    return check_report("test_long_mission");
}
