/* Faults in flight: whole missions flown with the C API (auvmpc_autopilot_step and the plant's
 * RK4 step, so that the fault can change anything between two steps) while the autopilot is
 * hit by
 *   nonfinite   NaN and infinite sensor values (and a NaN time) for a few steps mid-mission
 *   jump        a 50 m jump of the navigation position
 *   current     the current stepping from 0 to 0.5 m/s mid-leg
 *   diverge     the solver forced to diverge: its solution overwritten with huge values
 *   strict      a divergence threshold nothing can meet: re-initialisation over and over
 *   saturate    a schedule that needs more than full thrust for a long stretch
 *   late        a schedule already past due at the start, then too late
 *   early       a schedule that even the floor speed beats (too early)
 * Each case ends with the mission completed (or a clear status) and no command outside the
 * input bounds; it prints how it ended. `test_faults_double nonfinite diverge` runs only the
 * named cases (valgrind.mission does). */
#include <stdlib.h>
#include <string.h>

#include "auvmpc/autopilot.h"
#include "check.h"
#include "fixture.h"

#define DEG (57.29577951308232)

typedef struct flight flight;
/* Called before each step with the measurement about to be given (it may change it, the plant
 * state, the current or the autopilot itself). */
typedef void (*fault_hook)(flight *f, int k, auvmpc_real t, auvmpc_autopilot_measurement *m);

struct flight {
    const char *name;
    auvmpc_model model;
    auvmpc_autopilot ap;
    auvmpc_guidance_waypoint wp[AUVMPC_WAYPOINTS_MAX];
    int count;
    auvmpc_model_current current;
    auvmpc_real x[AUVMPC_NX];
    auvmpc_real dt;
    fault_hook hook;
    /* what happened */
    int steps, completed, out_of_bounds, non_finite_commands, unknown_status;
    int at_full_thrust;          /* steps with F_T >= 95 % of F_T_max */
    int status_counts[AUVMPC_STATUS_COUNT];
    int reasons[4];              /* plans by auvmpc_schedule_reason */
    auvmpc_real end_time;
    auvmpc_autopilot_output last;
    /* scratch of the hooks */
    int marker;
    double worst_cross_after_fault, cross_at_end_of_window;
};

static flight F; /* large (the autopilot): static */
static auvmpc_autopilot snapshot;

static int finite3(const auvmpc_real in[AUVMPC_NU])
{
    return isfinite(in[0]) && isfinite(in[1]) && isfinite(in[2]);
}

/* Table 2 with the surrogate vehicle and the default preset (LOS); no current unless set. */
static void prepare(const char *name, fault_hook hook)
{
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    memset(&F, 0, sizeof F);
    F.name = name;
    F.hook = hook;
    F.model = fixture_model();
    F.count = FIXTURE_TABLE2_COUNT;
    memcpy(F.wp, fixture_table2, sizeof fixture_table2);
    memcpy(F.x, x0, sizeof x0);
    F.current.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    F.current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
}

static void start(const auvmpc_autopilot_settings *settings)
{
    CHECK_STATUS(auvmpc_autopilot_init(&F.ap, &F.model, settings, F.wp, F.count),
                 AUVMPC_STATUS_OK);
    F.dt = settings->solver.sampling_time;
}

static void start_default(void)
{
    auvmpc_autopilot_settings s;
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    start(&s);
}

/* The navigation solution and the DVL water track of the plant state. */
static void measure(auvmpc_autopilot_measurement *m)
{
    fixture_measure(F.x, &F.current, m);
}

/* One control step at step k: measure (through the hook), step the autopilot, record, fly
 * the plant over the period. Returns the status; 0 in *stop when the run can go on. */
static auvmpc_status step_once(int k, auvmpc_autopilot_output *out, int *stop)
{
    const auvmpc_real t = (auvmpc_real)k * F.dt;
    auvmpc_autopilot_measurement m;
    auvmpc_status s;
    int code;
    measure(&m);
    if (F.hook != NULL) {
        F.hook(&F, k, t, &m);
    }
    s = auvmpc_autopilot_step(&F.ap, t, &m, out);
    code = (int)s;
    F.steps = k + 1;
    *stop = 1;
    if (code < 0 || code >= (int)AUVMPC_STATUS_COUNT) {
        ++F.unknown_status;
        return s;
    }
    ++F.status_counts[code];
    if (s == AUVMPC_STATUS_INVALID_ARGUMENT || s == AUVMPC_STATUS_OUT_OF_DOMAIN ||
        s == AUVMPC_STATUS_NOT_INITIALIZED) {
        return s; /* refused: no command (a clear status, counted) */
    }
    if (!finite3(out->inputs)) {
        ++F.non_finite_commands;
    }
    if (!fixture_in_bounds(&F.model, out->inputs)) {
        ++F.out_of_bounds;
    }
    if (out->inputs[AUVMPC_FT] >= AUVMPC_R(0.95) * F.model.p.F_T_max) {
        ++F.at_full_thrust;
    }
    if (out->schedule_updated && (int)F.ap.scheduler.plan.reason >= 0 &&
        (int)F.ap.scheduler.plan.reason < 4) {
        ++F.reasons[F.ap.scheduler.plan.reason];
    }
    F.last = *out;
    CHECK_STATUS(auvmpc_model_plant_rk4_step(&F.model, F.x, out->inputs, &F.current, F.dt, F.x),
                 AUVMPC_STATUS_OK);
    F.end_time = t + F.dt;
    F.completed = out->complete;
    *stop = F.completed;
    return s;
}

/* Flies from step @p first until the mission completes or @p slack seconds after the last
 * scheduled time. */
static void fly_from(int first, double slack)
{
    const int max_steps = (int)(((double)F.wp[F.count - 1].t + slack) / (double)F.dt) + 1;
    int k, stop = 0;
    for (k = first; k < max_steps && !stop; ++k) {
        auvmpc_autopilot_output out;
        (void)step_once(k, &out, &stop);
    }
}

static void fly(double slack)
{
    fly_from(0, slack);
}

/* Prints how the case ended: completion, statuses, arrival lags. Returns the largest |lag|. */
static double report(void)
{
    double max_lag = 0.0, sum_lag = 0.0;
    int i, reached = 0;
    for (i = 1; i < F.count; ++i) {
        int got = 0, missed = 0;
        auvmpc_real when = 0;
        CHECK_STATUS(auvmpc_guidance_manager_arrival(&F.ap.manager, i, &got, &when, &missed),
                     AUVMPC_STATUS_OK);
        if (got) {
            const double lag = (double)(when - F.wp[i].t);
            ++reached;
            sum_lag += lag;
            max_lag = fabs(lag) > max_lag ? fabs(lag) : max_lag;
        }
    }
    printf("%-9s %s at %.1f s after %d steps; %d/%d waypoints, max |lag| %.1f s, mean lag "
           "%+.1f s; out of bounds %d, non-finite commands %d, >= 95 %% thrust %d steps; plans: "
           "on time %d, too late %d, past due %d, too early %d\n",
           F.name, F.completed ? "completed" : "NOT completed", (double)F.end_time, F.steps,
           reached, F.count - 1, max_lag, reached > 0 ? sum_lag / reached : 0.0,
           F.out_of_bounds, F.non_finite_commands, F.at_full_thrust, F.reasons[0], F.reasons[1],
           F.reasons[2], F.reasons[3]);
    printf("          statuses:");
    for (i = 0; i < (int)AUVMPC_STATUS_COUNT; ++i) {
        if (F.status_counts[i] > 0) {
            printf(" %s %d", auvmpc_status_name((auvmpc_status)i), F.status_counts[i]);
        }
    }
    printf("\n");
    /* Common to every case: a command was always given and always in bounds. */
    CHECK(F.unknown_status == 0);
    CHECK(F.out_of_bounds == 0);
    CHECK(F.non_finite_commands == 0);
    return max_lag;
}

/* ---- nonfinite: NaN / inf sensor values for a few steps -------------------------------------- */

#define NF_FIRST 1500 /* t = 150 s, on the first leg */
#define NF_LAST 1509

static void hook_nonfinite(flight *f, int k, auvmpc_real t, auvmpc_autopilot_measurement *m)
{
    (void)t;
    if (k >= NF_FIRST && k <= NF_LAST) {
        const int which = k % 4;
        if (which == 0) {
            m->state[AUVMPC_PSI] = (auvmpc_real)NAN;
        } else if (which == 1) {
            m->state[AUVMPC_U] = (auvmpc_real)INFINITY;
        } else if (which == 2) {
            m->state[AUVMPC_X] = -(auvmpc_real)INFINITY;
            m->water_velocity[0] = (auvmpc_real)NAN;
        } else {
            m->state[AUVMPC_R] = AUVMPC_BIG; /* "huge" counts as non-finite */
        }
        memcpy(&snapshot, &f->ap, sizeof snapshot);
    }
}

static void case_nonfinite(void)
{
    const int window_end = NF_LAST + 200;
    int k, stop = 0, bad_after = 0, nan_time_ok;
    prepare("nonfinite", hook_nonfinite);
    start_default();
    /* step by step through the fault window, checking every step of it */
    for (k = 0; k <= window_end && !stop; ++k) {
        auvmpc_autopilot_output out;
        const auvmpc_status s = step_once(k, &out, &stop);
        if (k >= NF_FIRST && k <= NF_LAST) {
            /* rejected: the safe command (latest nominal thrust, rudders centred) and no state
             * change (the hook took the snapshot just before the step) */
            CHECK(s == AUVMPC_STATUS_NON_FINITE);
            CHECK(memcmp(&snapshot, &F.ap, sizeof snapshot) == 0);
            CHECK_CLOSE(out.inputs[AUVMPC_FT], F.ap.scheduler.plan.thrust, 0);
            CHECK_CLOSE(out.inputs[AUVMPC_D2], 0, 0);
            CHECK_CLOSE(out.inputs[AUVMPC_D4], 0, 0);
        } else if (k > NF_LAST + 5 && s != AUVMPC_STATUS_OK && s != AUVMPC_STATUS_SATURATED &&
                   s != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
            ++bad_after; /* recovered within 5 steps of finite data */
        }
    }
    /* a NaN time is refused the same way (safe command, nothing changed) */
    {
        auvmpc_autopilot_measurement m;
        auvmpc_autopilot_output out;
        measure(&m);
        memcpy(&snapshot, &F.ap, sizeof snapshot);
        ++F.status_counts[AUVMPC_STATUS_NON_FINITE];
        nan_time_ok = auvmpc_autopilot_step(&F.ap, (auvmpc_real)NAN, &m, &out) ==
                          AUVMPC_STATUS_NON_FINITE &&
                      memcmp(&snapshot, &F.ap, sizeof snapshot) == 0 &&
                      fixture_in_bounds(&F.model, out.inputs);
        CHECK(nan_time_ok);
    }
    /* then the rest of the mission */
    fly_from(window_end + 1, 120.0);
    (void)report();
    printf("          %d steps rejected as non_finite (safe command held), %d non-ok statuses "
           "after the recovery window, NaN time refused: %s\n",
           F.status_counts[AUVMPC_STATUS_NON_FINITE], bad_after, nan_time_ok ? "yes" : "NO");
    CHECK(F.completed);
    CHECK(F.status_counts[AUVMPC_STATUS_NON_FINITE] == NF_LAST - NF_FIRST + 1 + 1);
    CHECK(bad_after == 0);
}

/* ---- jump: the navigation position jumps by 50 m --------------------------------------------- */

#define JUMP_STEP 3000 /* t = 300 s, on the 463 m leg to WP 3 */

static void hook_jump(flight *f, int k, auvmpc_real t, auvmpc_autopilot_measurement *m)
{
    (void)t;
    if (k == JUMP_STEP) {
        /* a navigation reset: the position estimate moves 50 m to port of the leg (west of a
         * north-going leg) and the vehicle now is where the new estimate says */
        f->x[AUVMPC_Y] -= AUVMPC_R(50.0);
        m->state[AUVMPC_Y] = f->x[AUVMPC_Y];
        f->marker = 1;
    }
    /* The default preset's navigation filter gates the jump for gate_reset measurements (2 s)
     * before it takes it as a reset (navigation.h): the worst cross-track of the next 5 s. */
    if (k > JUMP_STEP && k <= JUMP_STEP + 50 &&
        fabs((double)f->last.cross_track) > f->worst_cross_after_fault) {
        f->worst_cross_after_fault = fabs((double)f->last.cross_track);
    }
    if (k == JUMP_STEP + 601) {
        f->cross_at_end_of_window = fabs((double)f->last.cross_track);
    }
}

static void case_jump(void)
{
    double lag;
    prepare("jump", hook_jump);
    start_default();
    /* the optional start-up ahead of the loop */
    {
        auvmpc_autopilot_measurement m;
        measure(&m);
        CHECK_STATUS(auvmpc_autopilot_start(&F.ap, 0, &m), AUVMPC_STATUS_OK);
    }
    fly(300.0);
    lag = report();
    printf("          cross-track at the jump %.1f m, %.1f m 60 s later\n",
           F.worst_cross_after_fault, F.cross_at_end_of_window);
    CHECK(F.completed);
    CHECK(F.marker == 1);
    CHECK(F.worst_cross_after_fault > 45.0 && F.cross_at_end_of_window < 5.0);
    CHECK(F.status_counts[AUVMPC_STATUS_RECOVERED] + F.status_counts[AUVMPC_STATUS_DIVERGED] ==
          0);
    CHECK(lag < 20.0);
}

/* ---- current: 0 -> 0.5 m/s mid-leg ------------------------------------------------------------- */

#define CURRENT_STEP 3000 /* t = 300 s, mid-leg to WP 3 */

static void hook_current(flight *f, int k, auvmpc_real t, auvmpc_autopilot_measurement *m)
{
    (void)t;
    (void)m;
    if (k == CURRENT_STEP) {
        f->current.speed = AUVMPC_R(0.5);
        f->current.direction = AUVMPC_DEG2RAD(AUVMPC_R(-120.0)); /* mostly against, across */
        f->marker = 1;
    }
    if (k == CURRENT_STEP + 1500) { /* 150 s later: the estimate has converged */
        const double n = 0.5 * cos(-120.0 / DEG), e = 0.5 * sin(-120.0 / DEG);
        /* the estimate the previous step reported */
        f->worst_cross_after_fault =
            hypot((double)f->last.current[0] - n, (double)f->last.current[1] - e);
    }
}

static void case_current(void)
{
    double lag;
    prepare("current", hook_current);
    F.current.speed = 0;
    start_default();
    fly(600.0);
    lag = report();
    printf("          current estimate error 150 s after the step: %.3f m/s\n",
           F.worst_cross_after_fault);
    CHECK(F.completed);
    CHECK(F.worst_cross_after_fault < 0.05);
    CHECK(lag < 30.0);
}

/* ---- diverge: the solver's solution overwritten with huge values ------------------------------- */

#define DIVERGE_STEP 2000

static void hook_diverge(flight *f, int k, auvmpc_real t, auvmpc_autopilot_measurement *m)
{
    (void)t;
    (void)m;
    if (k == DIVERGE_STEP || k == DIVERGE_STEP + 7000) {
        int i;
        for (i = 0; i < 3 * f->ap.solver.settings.horizon_steps; ++i) {
            f->ap.solver.solution.u[i] = AUVMPC_R(1.0e6) * (auvmpc_real)((i % 3) - 1);
            f->ap.solver.solution.mu[i] = AUVMPC_R(1.0e6);
        }
        f->marker = k;
    }
}

static void case_diverge(void)
{
    double lag;
    prepare("diverge", hook_diverge);
    start_default();
    fly(300.0);
    lag = report();
    CHECK(F.completed);
    /* each corruption is detected at once and the solver re-initialised */
    CHECK(F.status_counts[AUVMPC_STATUS_RECOVERED] >= 2);
    CHECK(F.status_counts[AUVMPC_STATUS_DIVERGED] == 0);
    CHECK(lag < 5.0);
}

/* ---- strict: a divergence threshold that every update exceeds ---------------------------------- */

static void case_strict(void)
{
    auvmpc_autopilot_settings s;
    double lag;
    prepare("strict", NULL);
    fixture_table2_settings(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS, &s);
    /* flight residuals are 1e-3 to 1 with the navigation filter (0.01 to 1 without) */
    s.solver.divergence_residual = AUVMPC_R(1.0e-4);
    s.solver.divergence_updates = 50;
    start(&s);
    fly(600.0);
    lag = report();
    /* re-initialised every 50 updates, and the mission still flies */
    CHECK(F.completed);
    CHECK(F.status_counts[AUVMPC_STATUS_RECOVERED] + F.status_counts[AUVMPC_STATUS_DIVERGED] >
          100);
    CHECK(lag < 30.0);
}

/* ---- schedules that cannot be met -------------------------------------------------------------- */

/* A four-leg survey with the legs' times scaled by @p pace (1: about 1.8 m/s). */
static void survey(double pace, double first_time_offset)
{
    static const double xy[5][2] = {{0, 0}, {400, 0}, {400, 100}, {0, 100}, {0, 200}};
    double t = 0.0;
    int i;
    F.count = 5;
    for (i = 0; i < 5; ++i) {
        if (i > 0) {
            t += hypot(xy[i][0] - xy[i - 1][0], xy[i][1] - xy[i - 1][1]) / 1.8 * pace;
        }
        F.wp[i].x = (auvmpc_real)xy[i][0];
        F.wp[i].y = (auvmpc_real)xy[i][1];
        F.wp[i].t = (auvmpc_real)(i > 0 ? t + first_time_offset : t);
    }
}

static void case_saturate(void)
{
    double lag;
    prepare("saturate", NULL);
    survey(0.5, 0.0); /* 3.6 m/s asked: full thrust holds about 2.6 m/s */
    start_default();
    fly(900.0);
    lag = report();
    CHECK(F.completed);
    CHECK(F.at_full_thrust > F.steps / 2); /* saturated for most of the mission */
    CHECK(F.reasons[AUVMPC_SCHEDULE_TOO_LATE] + F.reasons[AUVMPC_SCHEDULE_PAST_DUE] > 0);
    CHECK(F.status_counts[AUVMPC_STATUS_SCHEDULE_INFEASIBLE] > 0);
    CHECK(lag > 50.0); /* late, and said so */
}

static void case_late(void)
{
    prepare("late", NULL);
    survey(1.0, -220.0); /* WP 1 due 2 s after the start, 400 m away */
    start_default();
    fly(900.0);
    (void)report();
    CHECK(F.completed);
    CHECK(F.reasons[AUVMPC_SCHEDULE_PAST_DUE] + F.reasons[AUVMPC_SCHEDULE_TOO_LATE] > 0);
    CHECK(F.status_counts[AUVMPC_STATUS_SCHEDULE_INFEASIBLE] > 0);
}

static void case_early(void)
{
    double lag;
    prepare("early", NULL);
    survey(3.0, 0.0); /* 0.6 m/s asked: below the 0.66 m/s floor */
    start_default();
    fly(900.0);
    lag = report();
    CHECK(F.completed);
    CHECK(F.reasons[AUVMPC_SCHEDULE_TOO_EARLY] > 0);
    CHECK(F.status_counts[AUVMPC_STATUS_SCHEDULE_INFEASIBLE] > 0);
    CHECK(lag > 10.0); /* early (the S-curve burns part of the surplus), and said so */
}

/* ------------------------------------------------------------------------------------------------ */

typedef struct named_case {
    const char *name;
    void (*run)(void);
} named_case;

int main(int argc, char **argv)
{
    static const named_case cases[] = {
        {"nonfinite", case_nonfinite}, {"jump", case_jump},       {"current", case_current},
        {"diverge", case_diverge},     {"strict", case_strict},   {"saturate", case_saturate},
        {"late", case_late},           {"early", case_early}};
    const int count = (int)(sizeof cases / sizeof cases[0]);
    int i, j;
    for (i = 0; i < count; ++i) {
        int wanted = argc < 2;
        for (j = 1; j < argc; ++j) {
            wanted = wanted || strcmp(argv[j], cases[i].name) == 0;
        }
        if (wanted) {
            cases[i].run();
        }
    }
    for (j = 1; j < argc; ++j) {
        int known = 0;
        for (i = 0; i < count; ++i) {
            known = known || strcmp(argv[j], cases[i].name) == 0;
        }
        if (!known) {
            fprintf(stderr, "unknown case %s\n", argv[j]);
            return 2;
        }
    }
    return check_report("test_faults");
}
