/* Closed-loop benchmark of the C/GMRES update.
 *
 * The plant (RK4, no current) follows a heading reference that steps by +-60 deg every 30 s and
 * a speed reference that alternates between 1.8 and 1.4 m/s every 45 s, so the solver works
 * through turns and speed changes. Prints wall time per update (median, p99, max), optimality
 * evaluations per update, an analytic count of floating-point operations per update, and
 * residual statistics. Usage: auvmpc_bench [updates] [N] [kmax] [preset], preset "default"
 * (the solver's default settings, rudder rate term included) or "paper"; kmax "preset" keeps
 * the preset's own (3 default, 2 paper). With AUVMPC_BENCH_CROSS_FLOW=1 in the environment the
 * model has cross-flow drag (Y_vv -200, Y_rr 2, N_vv -5, N_rr -30: the cost of those terms;
 * the C-AUV#4 surrogate has none); with AUVMPC_BENCH_LIFT=1 it has the speed-proportional lift
 * terms (Y_uv -300, Y_ur 200, N_uv 150, N_ur -600: the cost of those; both switches may be on). */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/cgmres.h"

#define MAX_UPDATES 200000

static double now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e6 + (double)ts.tv_nsec * 1e-3;
}

static int compare_doubles(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Floating-point operations of one update, counted from the source of cgmres_ocp.c,
 * cgmres_update.c, gmres.c and model_kernels.h (additions, multiplications, divisions and
 * square roots each count 1; tanh and atan count 1 each, though libm spends tens of
 * instructions on them). Per horizon step of an exact evaluation (the base point): forward
 * sweep 85 (kinetics 68, raw inputs 6, Euler 8, tanh/atan/sqrt 3), backward sweep 150 (force
 * Jacobian 70, three 3x3 transposed products 45, the rest 35). The evaluations of the
 * difference quotients (the shifted point with the warm start, and kmax products) expand tanh
 * and atan about the base point instead: 12 more per step (9 in the forward sweep, 3 to
 * rebuild the point). */
static double flops_per_update(int n_steps, int kmax, int evaluations)
{
    const double n = 3.0 * n_steps;
    const double exact = 235.0 * n_steps + 12.0, expanded = 247.0 * n_steps + 12.0;
    const int quotient_evaluations = evaluations > 1 ? evaluations - 1 : 0;
    const double arnoldi = 2.0 * n * kmax * (kmax + 1) + 3.0 * n * kmax + 2.0 * n * kmax;
    const double quotients = (kmax + 1) * 5.0 * n; /* probe point and difference quotient */
    const double system = 22.0 * n + 24.0 * n + 20.0 * n; /* rhs, advance, two norms */
    return (evaluations - quotient_evaluations) * exact + quotient_evaluations * expanded +
           arnoldi + quotients + system;
}

static double percentile(double *sorted, int count, double p)
{
    int index = (int)(p * (double)(count - 1) + 0.5);
    return sorted[index];
}

int main(int argc, char **argv)
{
    static double times[MAX_UPDATES], residuals[MAX_UPDATES];
    static auvmpc_cgmres solver;
    auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    auvmpc_model model;
    auvmpc_cgmres_settings set;
    auvmpc_cgmres_reference ref;
    auvmpc_cgmres_output out;
    auvmpc_real x[AUVMPC_NX] = {0, 0, 0, AUVMPC_R(1.8), 0, 0};
    int updates = argc > 1 ? atoi(argv[1]) : 3000;
    const char *preset_name = argc > 4 ? argv[4] : "default";
    auvmpc_preset preset = AUVMPC_PRESET_DEFAULT;
    long evaluations = 0, iterations = 0;
    int k, bad = 0;
    if (updates < 1 || updates > MAX_UPDATES) {
        fprintf(stderr, "updates must be 1..%d\n", MAX_UPDATES);
        return 2;
    }
    if (strcmp(preset_name, "paper") == 0) {
        preset = AUVMPC_PRESET_PAPER;
    } else if (strcmp(preset_name, "default") != 0) {
        fprintf(stderr, "preset must be \"default\" or \"paper\", got \"%s\"\n", preset_name);
        return 2;
    }
    if (getenv("AUVMPC_BENCH_CROSS_FLOW") != NULL && strcmp(getenv("AUVMPC_BENCH_CROSS_FLOW"),
                                                            "1") == 0) {
        params.Y_vv = AUVMPC_R(-200.0);
        params.Y_rr = AUVMPC_R(2.0);
        params.N_vv = AUVMPC_R(-5.0);
        params.N_rr = AUVMPC_R(-30.0);
    }
    if (getenv("AUVMPC_BENCH_LIFT") != NULL && strcmp(getenv("AUVMPC_BENCH_LIFT"), "1") == 0) {
        params.Y_uv = AUVMPC_R(-300.0);
        params.Y_ur = AUVMPC_R(200.0);
        params.N_uv = AUVMPC_R(150.0);
        params.N_ur = AUVMPC_R(-600.0);
    }
    if (auvmpc_model_init(&model, &params) != AUVMPC_STATUS_OK ||
        auvmpc_cgmres_settings_default(preset, &set) != AUVMPC_STATUS_OK) {
        return 1;
    }
    if (argc > 2) {
        set.horizon_steps = atoi(argv[2]);
    }
    if (argc > 3 && strcmp(argv[3], "preset") != 0) {
        set.kmax = atoi(argv[3]);
    }
    if (auvmpc_cgmres_init(&solver, &model, &set) != AUVMPC_STATUS_OK) {
        fprintf(stderr, "settings rejected (N <= %d, kmax <= %d)\n", AUVMPC_N_MAX, AUVMPC_KMAX_MAX);
        return 2;
    }
    ref.surge_speed = AUVMPC_R(1.8);
    ref.heading = AUVMPC_R(0.0);
    auvmpc_model_thrust_for_surge_speed(&model, ref.surge_speed, &ref.thrust);
    auvmpc_cgmres_start(&solver, 0, x, &ref, &out);
    for (k = 0; k < updates; ++k) {
        const auvmpc_real t = (auvmpc_real)k * set.sampling_time;
        const int turn = k / 300, speed = k / 450;
        double t0, t1;
        ref.heading = AUVMPC_DEG2RAD((auvmpc_real)((turn % 2 == 0 ? 0 : 60) + (turn % 4 == 3 ? -120 : 0)));
        ref.surge_speed = speed % 2 == 0 ? AUVMPC_R(1.8) : AUVMPC_R(1.4);
        auvmpc_model_thrust_for_surge_speed(&model, ref.surge_speed, &ref.thrust);
        t0 = now_us();
        if (auvmpc_cgmres_update(&solver, t, x, &ref, &out) > AUVMPC_STATUS_SATURATED) {
            ++bad;
        }
        t1 = now_us();
        times[k] = t1 - t0;
        residuals[k] = (double)out.residual_before;
        evaluations += out.f_evaluations;
        iterations += out.gmres_iterations;
        auvmpc_model_plant_rk4_step(&model, x, out.inputs, NULL, set.sampling_time, x);
    }
    qsort(times, (size_t)updates, sizeof times[0], compare_doubles);
    qsort(residuals, (size_t)updates, sizeof residuals[0], compare_doubles);
    printf("auvmpc_bench real=%s preset=%s N=%d kmax=%d updates=%d workspace=%zu bytes "
           "cross_flow=%d lift=%d\n", AUVMPC_REAL_NAME, preset_name, set.horizon_steps, set.kmax,
           updates, sizeof solver, model.cross_flow, model.lift);
    printf("time_us median=%.2f p99=%.2f max=%.2f\n", percentile(times, updates, 0.5),
           percentile(times, updates, 0.99), times[updates - 1]);
    printf("f_evaluations/update=%.2f gmres_iterations/update=%.2f flops/update=%.0f\n",
           (double)evaluations / updates, (double)iterations / updates,
           flops_per_update(set.horizon_steps, set.kmax,
                            (int)((evaluations + updates / 2) / updates)));
    printf("residual median=%.3g p99=%.3g max=%.3g bad_status=%d\n",
           percentile(residuals, updates, 0.5), percentile(residuals, updates, 0.99),
           residuals[updates - 1], bad);
    return bad == 0 ? 0 : 1;
}
