/* Harness of the C/GMRES NMPC (cgmres.h). The start-up (Newton) costs many updates, so the
 * harness builds a few solvers once, on the first input (set up only; started at Table 2's
 * state; started and then tracking a 60 deg heading step for 20 updates, mid-transient; the
 * paper preset started) and every input begins from a copy of one of them. Decodes: which
 * copy; settings changed through update_settings (or, for the unstarted one, init with changed
 * settings); the solution replaced through set_solution or corrupted in place within the
 * domain the solver keeps it in (a forced divergence, values up to 1e6); then 1..3 updates,
 * each a time step, a state around the trajectory and a reference; then one inspection call
 * (few updates: an input stays cheap, 2,000 a second under the sanitizers). Asserts: an
 * allowed status; a refused call leaves the solver byte for byte as it was and writes no
 * output; every output is finite, in the model's bounds and consistent with its status; the
 * inspection calls never change the solver and write nothing past 3N (9N) values. */
#include "fuzz_decode.h"

enum { SETUP, STARTED, TURNING, PAPER, COPIES };

static auvmpc_model model;
static auvmpc_cgmres copies[COPIES];
static auvmpc_cgmres sv, copy;
static auvmpc_cgmres_work work;
static const auvmpc_cgmres_reference nominal = {AUVMPC_R(1.6), AUVMPC_R(0.0), AUVMPC_R(60.0)};

/* A residual: a number, >= 0; AUVMPC_BIG stands for one that was not finite (cgmres.h), so
 * the bound derived from it may exceed AUVMPC_BIG but not overflow. */
static int residual_ok(auvmpc_real v)
{
    return isfinite(v) && v >= AUVMPC_R(0.0);
}

static void check_output(const auvmpc_cgmres_output *o, auvmpc_status s)
{
    FZ_CHECK(fz_in_bounds(&sv.model.p, o->inputs));
    FZ_CHECK(residual_ok(o->residual_before) && o->residual_before <= AUVMPC_BIG);
    FZ_CHECK(residual_ok(o->residual_after) && residual_ok(o->gmres_residual));
    FZ_CHECK(o->step_fraction > AUVMPC_R(0.0) && o->step_fraction <= AUVMPC_R(1.0));
    FZ_CHECK(o->saturated >= 0 && o->saturated <= 7);
    FZ_CHECK(o->f_evaluations >= 0 && o->gmres_iterations >= 0);
    FZ_CHECK(o->status == (int)s && (s != AUVMPC_STATUS_SATURATED || o->saturated != 0));
}

static void build_copies(void)
{
    auvmpc_cgmres_settings st;
    auvmpc_cgmres_output out;
    auvmpc_cgmres_reference ref = nominal;
    auvmpc_real x[AUVMPC_NX];
    int k;
    fz_model(&model);
    fz_initial_state(x);
    FZ_MUST(auvmpc_cgmres_settings_default(AUVMPC_PRESET_DEFAULT, &st));
    FZ_MUST(auvmpc_cgmres_init(&copies[SETUP], &model, &st));
    copies[STARTED] = copies[SETUP];
    FZ_EXPECT(auvmpc_cgmres_start(&copies[STARTED], AUVMPC_R(0.0), x, &ref, &out),
              FZ_ST(OK) | FZ_ST(NOT_CONVERGED));
    copies[TURNING] = copies[STARTED];
    ref.heading = AUVMPC_R(1.05);
    for (k = 1; k <= 20; ++k) {
        FZ_EXPECT(auvmpc_cgmres_update(&copies[TURNING], (auvmpc_real)k * st.sampling_time, x,
                                       &ref, &out),
                  FZ_ST(OK) | FZ_ST(SATURATED));
        FZ_MUST(auvmpc_model_plant_rk4_step(&model, x, out.inputs, NULL, st.sampling_time, x));
    }
    FZ_MUST(auvmpc_cgmres_settings_default(AUVMPC_PRESET_PAPER, &st));
    FZ_MUST(auvmpc_cgmres_init(&copies[PAPER], &model, &st));
    fz_initial_state(x);
    FZ_EXPECT(auvmpc_cgmres_start(&copies[PAPER], AUVMPC_R(0.0), x, &nominal, &out),
              FZ_ST(OK) | FZ_ST(NOT_CONVERGED));
}

/* Settings changed in flight (or at init for the solver not yet started). */
static void change_settings(fz_reader *r, int which)
{
    auvmpc_cgmres_settings st = sv.settings;
    auvmpc_status_detail detail;
    auvmpc_status s;
    fz_mutate_solver(r, &st);
    copy = sv;
    memset(&detail, 0x5a, sizeof detail);
    s = which == SETUP ? auvmpc_cgmres_init(&sv, &model, &st)
                       : auvmpc_cgmres_update_settings(&sv, &st, &detail);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (which != SETUP) {
        fz_check_detail(s, &detail);
    }
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(sv, copy));
    }
}

/* The solution replaced (raw units through set_solution) or corrupted in place within the
 * domain the solver keeps it in: dummies > 0, multipliers >= 0, and every value of a
 * magnitude up to 1e6 (test_faults' forced divergence): a normalised input of 1e149 maps to a
 * raw one beyond AUVMPC_BIG, which get_solution then reports as it is (set_solution, the way in
 * through the API, takes raw inputs strictly inside the bounds). */
static void change_solution(fz_reader *r)
{
    static auvmpc_real u[AUVMPC_GMRES_DIM_MAX], w[AUVMPC_GMRES_DIM_MAX], mu[AUVMPC_GMRES_DIM_MAX];
    const int n = 3 * sv.settings.horizon_steps;
    const int how = fz_pick(r, 2);
    const int count = 1 + fz_pick(r, 6);
    int k;
    auvmpc_status s;
    if (how == 0) {
        FZ_MUST(auvmpc_cgmres_get_solution(&sv, u, w, mu));
        for (k = 0; k < count; ++k) {
            const int at = fz_pick(r, n);
            u[at] = fz_real(r, u[at]);
            w[at] = fz_real(r, w[at]);
            mu[at] = fz_real(r, mu[at]);
        }
        copy = sv;
        s = auvmpc_cgmres_set_solution(&sv, u, fz_pick(r, 2) ? w : NULL, fz_pick(r, 2) ? mu : NULL);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        if (s != AUVMPC_STATUS_OK) {
            FZ_CHECK(FZ_SAME(sv, copy));
        }
        return;
    }
    for (k = 0; k < count; ++k) {
        const int which = fz_pick(r, 3), at = fz_pick(r, n);
        auvmpc_real *a = which == 0 ? sv.solution.u : (which == 1 ? sv.solution.w : sv.solution.mu);
        const auvmpc_real v = fz_real(r, a[at] + AUVMPC_R(1.0e3));
        const int allowed = which == 0 || v > AUVMPC_R(0.0) || (which == 2 && !(v < AUVMPC_R(0.0)));
        if (fz_finite(v) && AUVMPC_FABS(v) <= AUVMPC_R(1.0e6) && allowed) {
            a[at] = v;
        }
    }
}

static void inspect(fz_reader *r, auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                    const auvmpc_cgmres_reference *ref)
{
    static auvmpc_real a[3 * AUVMPC_GMRES_DIM_MAX + 1], b[AUVMPC_GMRES_DIM_MAX + 1];
    static auvmpc_real a_copy[3 * AUVMPC_GMRES_DIM_MAX + 1];
    const int n = 3 * sv.settings.horizon_steps;
    int written = n; /* values the call may write: 3N, or 9N for the optimality function */
    auvmpc_real value, value_copy;
    auvmpc_status s;
    int k;
    copy = sv;
    memset(a, 0x5a, sizeof a);
    memcpy(a_copy, a, sizeof a);
    memset(&value, 0x5a, sizeof value);
    value_copy = value;
    switch (fz_pick(r, 4)) {
    case 0:
        s = auvmpc_cgmres_get_solution(&sv, a, NULL, b);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        FZ_CHECK(s != AUVMPC_STATUS_OK || fz_all_finite(a, n));
        break;
    case 1:
        s = auvmpc_cgmres_optimality(&sv, &work, t, x, ref, fz_pick(r, 2) ? a : NULL, &value);
        written = 3 * n;
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        FZ_CHECK(s == AUVMPC_STATUS_OK ? fz_finite(value) && value >= AUVMPC_R(0.0)
                                       : FZ_SAME(value, value_copy));
        break;
    case 2:
        s = auvmpc_cgmres_cost(&sv, &work, t, x, ref, &value);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        FZ_CHECK(s == AUVMPC_STATUS_OK ? fz_finite(value) : FZ_SAME(value, value_copy));
        break;
    default:
        for (k = 0; k < n; ++k) {
            b[k] = k < 6 ? fz_real(r, AUVMPC_R(0.1)) : AUVMPC_R(0.01) * (auvmpc_real)(k % 5);
        }
        s = auvmpc_cgmres_product(&sv, &work, t, x, ref, b, a);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        break;
    }
    FZ_CHECK(s == AUVMPC_STATUS_OK || memcmp(a, a_copy, sizeof a) == 0);
    FZ_CHECK(memcmp(&a[written], &a_copy[written], sizeof a[0]) == 0);
    FZ_CHECK(FZ_SAME(sv, copy));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static int built;
    auvmpc_cgmres_reference ref;
    auvmpc_cgmres_output out, out_copy;
    auvmpc_real x[AUVMPC_NX], x0[AUVMPC_NX], t;
    fz_reader rd, *r = &rd;
    int which, updates, k;
    auvmpc_status s;
    if (!built) {
        build_copies();
        built = 1;
    }
    fz_begin(r, data, size);
    /* the unstarted copy is picked rarely: its start-up is the costly Newton */
    which = fz_pick(r, 128) == 127 ? SETUP : 1 + fz_pick(r, COPIES - 1);
    sv = copies[which];
    t = (auvmpc_real)(which == TURNING ? 20 : 0) * sv.settings.sampling_time;
    fz_initial_state(x0);
    if (fz_pick(r, 4) == 3) {
        change_settings(r, which);
    }
    if (which != SETUP && fz_pick(r, 4) == 3) {
        change_solution(r);
    }
    updates = 1 + fz_pick(r, 3);
    for (k = 0; k < updates; ++k) {
        const int start = which == SETUP && k == 0;
        t = fz_pick(r, 8) == 7 ? fz_real(r, t) : t + sv.settings.sampling_time;
        fz_state(r, x0, x);
        ref.surge_speed = fz_real(r, nominal.surge_speed);
        ref.heading = fz_real(r, AUVMPC_R(1.0));
        ref.thrust = fz_real(r, nominal.thrust);
        copy = sv;
        memset(&out, 0x5a, sizeof out);
        out_copy = out;
        s = start ? auvmpc_cgmres_start(&sv, t, x, &ref, &out)
                  : auvmpc_cgmres_update(&sv, t, x, &ref, &out);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(NOT_CONVERGED) | FZ_ST(SATURATED) | FZ_ST(RECOVERED) |
                         FZ_ST(DIVERGED) | FZ_REJECTS);
        FZ_CHECK(!start || s == AUVMPC_STATUS_OK || s == AUVMPC_STATUS_NOT_CONVERGED ||
                 fz_is_rejection(s));
        if (fz_is_rejection(s)) {
            FZ_CHECK(FZ_SAME(out, out_copy) && FZ_SAME(sv, copy));
            if (start) {
                return 0; /* not started: nothing more to update */
            }
            continue;
        }
        check_output(&out, s);
    }
    inspect(r, t, x, &ref);
    return 0;
}
