/* Settings (defaults and validation), auvmpc_cgmres_init (the scaling of cgmres.h),
 * auvmpc_cgmres_start, and the damped Newton-GMRES solver that start-up and the update's
 * recovery share. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "cgmres_internal.h"
#include "gmres_internal.h"
#include "../core/core_internal.h"

/* Floor of the start-up dummy: the dummy's optimum 2 mt w = 1 keeps it away from zero, where
 * the constraint is singular. */
#define DUMMY_INIT_FLOOR AUVMPC_R(0.1)
/* Start-up guesses stay this far inside the bounds. */
#define INIT_INPUT_LIMIT AUVMPC_R(0.95)
/* Backtracking halvings per Newton step. */
#define NEWTON_BACKTRACKS 8
/* Bound of the Newton iteration and restart counts. */
#define NEWTON_COUNT_MAX 100

/* ---- settings --------------------------------------------------------------------------- */

/* The settings the presets set differently (docs/PRESETS.md, "Solver": each value's reason
 * and measurement); auvmpc_cgmres_settings_default() sets the others alike for both. */
static const struct {
    auvmpc_real rudder[AUVMPC_PRESET_COUNT];      /* R on each rudder, 1/rad^2 */
    auvmpc_real rudder_rate[AUVMPC_PRESET_COUNT]; /* R_rate on each rudder, 1/(rad/s)^2 */
    int kmax[AUVMPC_PRESET_COUNT];                /* GMRES iterations per update */
} presets = {
    /*                                 paper           default */
    /* rudder */      AUVMPC_BY_PRESET(AUVMPC_R(50.0), AUVMPC_R(30.0)),
    /* rudder_rate */ AUVMPC_BY_PRESET(AUVMPC_R(0.0), AUVMPC_R(1.0)), /* paper: no rate term */
    /* kmax */        AUVMPC_BY_PRESET(2, 3)};

auvmpc_status auvmpc_cgmres_settings_default(auvmpc_preset preset,
                                            auvmpc_cgmres_settings *settings)
{
    auvmpc_cgmres_settings s;
    int j;
    if (settings == NULL || (preset != AUVMPC_PRESET_PAPER && preset != AUVMPC_PRESET_DEFAULT)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* defined padding (see auvmpc_model_init) */
    s.weights.terminal[0] = AUVMPC_R(20.0);
    s.weights.terminal[1] = AUVMPC_R(10.0);
    s.weights.terminal[2] = AUVMPC_R(10.0);
    for (j = 0; j < 3; ++j) {
        s.weights.stage[j] = s.weights.terminal[j];
        s.weights.dummy[j] = AUVMPC_R(10.0);
    }
    s.weights.thrust = AUVMPC_R(50.0);
    s.weights.rudder[0] = presets.rudder[preset];
    s.weights.rudder[1] = s.weights.rudder[0];
    s.weights.rudder_rate[0] = presets.rudder_rate[preset];
    s.weights.rudder_rate[1] = s.weights.rudder_rate[0];
    s.horizon = AUVMPC_R(2.5);
    s.horizon_steps = 25;
    s.sampling_time = AUVMPC_R(0.1);
    s.zeta = AUVMPC_R(1.0) / s.sampling_time; /* deadbeat Euler on dF/dt = -zeta F */
    s.horizon_growth = AUVMPC_R(0.0);
    s.kmax = presets.kmax[preset];
    s.gmres_tolerance = AUVMPC_R(0.0);
    s.newton_iterations = 30;
    s.newton_restarts = 10;
    s.newton_tolerance = AUVMPC_USE_FLOAT ? AUVMPC_R(1.0e-4) : AUVMPC_R(1.0e-9);
    s.divergence_residual = AUVMPC_R(100.0);
    s.divergence_updates = 20;
    *settings = s;
    return AUVMPC_STATUS_OK;
}

/* Each check returns OK or refuses @p field through the core_internal.h helpers, so that
 * validate reads as the list of fields in declaration order. */

/* zeta dt in (0, 2): explicit Euler on dF/dt = -zeta F is stable. Reported as the range of
 * zeta, (0, 2 / sampling_time); tested as the product, as the rule is stated. */
static auvmpc_status check_zeta(const auvmpc_cgmres_settings *s, auvmpc_status_detail *detail)
{
    const auvmpc_real zdt = s->zeta * s->sampling_time;
    const auvmpc_status st = auvmpc_check_real(detail, AUVMPC_FIELD_CGMRES_ZETA, -1, s->zeta,
                                               AUVMPC_RULE_FINITE, AUVMPC_R(0.0), AUVMPC_R(0.0));
    if (st != AUVMPC_STATUS_OK) {
        return st;
    }
    if (!(zdt > AUVMPC_R(0.0)) || !(zdt < AUVMPC_R(2.0))) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN, AUVMPC_FIELD_CGMRES_ZETA,
                             AUVMPC_RULE_OPEN_RANGE, -1, AUVMPC_R(0.0),
                             AUVMPC_R(2.0) / s->sampling_time);
    }
    return AUVMPC_STATUS_OK;
}

#define CGMRES_AT(name) (unsigned short)offsetof(auvmpc_cgmres_settings, name)

/* The weights (each finite and >= 0, the dummies' > 0; an array's entries with their index)
 * and the horizon and timing fields before zeta, in declaration order. */
static const auvmpc_field_check timing_checks[] = {
    {CGMRES_AT(weights.terminal), AUVMPC_FIELD_CGMRES_TERMINAL_WEIGHT, AUVMPC_RULE_NON_NEGATIVE,
     3, 0},
    {CGMRES_AT(weights.stage), AUVMPC_FIELD_CGMRES_STAGE_WEIGHT, AUVMPC_RULE_NON_NEGATIVE, 3, 0},
    {CGMRES_AT(weights.thrust), AUVMPC_FIELD_CGMRES_THRUST_WEIGHT, AUVMPC_RULE_NON_NEGATIVE, 1,
     0},
    {CGMRES_AT(weights.rudder), AUVMPC_FIELD_CGMRES_RUDDER_WEIGHT, AUVMPC_RULE_NON_NEGATIVE, 2,
     0},
    {CGMRES_AT(weights.dummy), AUVMPC_FIELD_CGMRES_DUMMY_WEIGHT, AUVMPC_RULE_POSITIVE, 3, 0},
    {CGMRES_AT(weights.rudder_rate), AUVMPC_FIELD_CGMRES_RUDDER_RATE_WEIGHT,
     AUVMPC_RULE_NON_NEGATIVE, 2, 0},
    {CGMRES_AT(horizon), AUVMPC_FIELD_CGMRES_HORIZON, AUVMPC_RULE_POSITIVE, 0, 0},
    {CGMRES_AT(horizon_steps), AUVMPC_FIELD_CGMRES_HORIZON_STEPS,
     AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN, 1, AUVMPC_N_MAX},
    {CGMRES_AT(sampling_time), AUVMPC_FIELD_CGMRES_SAMPLING_TIME, AUVMPC_RULE_POSITIVE, 0, 0}};

/* The fields after zeta, in declaration order, but divergence_updates. */
static const auvmpc_field_check iteration_checks[] = {
    {CGMRES_AT(horizon_growth), AUVMPC_FIELD_CGMRES_HORIZON_GROWTH, AUVMPC_RULE_NON_NEGATIVE, 0,
     0},
    {CGMRES_AT(kmax), AUVMPC_FIELD_CGMRES_KMAX, AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN, 1,
     AUVMPC_KMAX_MAX},
    {CGMRES_AT(gmres_tolerance), AUVMPC_FIELD_CGMRES_GMRES_TOLERANCE, AUVMPC_RULE_NON_NEGATIVE,
     0, 0},
    {CGMRES_AT(newton_iterations), AUVMPC_FIELD_CGMRES_NEWTON_ITERATIONS,
     AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN, 1, NEWTON_COUNT_MAX},
    {CGMRES_AT(newton_restarts), AUVMPC_FIELD_CGMRES_NEWTON_RESTARTS,
     AUVMPC_CHECK_COUNT_OUT_OF_DOMAIN, 1, NEWTON_COUNT_MAX},
    {CGMRES_AT(newton_tolerance), AUVMPC_FIELD_CGMRES_NEWTON_TOLERANCE, AUVMPC_RULE_POSITIVE, 0,
     0},
    {CGMRES_AT(divergence_residual), AUVMPC_FIELD_CGMRES_DIVERGENCE_RESIDUAL,
     AUVMPC_RULE_POSITIVE, 0, 0}};


auvmpc_status auvmpc_cgmres_settings_validate(const auvmpc_cgmres_settings *settings,
                                              auvmpc_status_detail *detail)
{
    auvmpc_status st;
    if (settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    st = auvmpc_check_fields(detail, settings, timing_checks, AUVMPC_CHECKS(timing_checks));
    if (st == AUVMPC_STATUS_OK) {
        st = check_zeta(settings, detail);
    }
    if (st == AUVMPC_STATUS_OK) {
        st = auvmpc_check_fields(detail, settings, iteration_checks,
                                 AUVMPC_CHECKS(iteration_checks));
    }
    if (st == AUVMPC_STATUS_OK && settings->divergence_updates < 1) {
        st = auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN,
                           AUVMPC_FIELD_CGMRES_DIVERGENCE_UPDATES, AUVMPC_RULE_POSITIVE, -1,
                           AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    return st == AUVMPC_STATUS_OK ? auvmpc_accept(detail) : st;
}

/* ---- init ----------------------------------------------------------------------------------- */

auvmpc_status auvmpc_cgmres_init(auvmpc_cgmres *solver, const auvmpc_model *model,
                                 const auvmpc_cgmres_settings *settings)
{
    auvmpc_status status;
    auvmpc_real lo[3], hi[3];
    int j;
    if (solver == NULL || model == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    /* The model must come from auvmpc_model_init (its derived gains are what the sweeps use),
     * and its parameters must still be valid (a copy edited afterwards is refused). */
    if (auvmpc_model_check(model) != AUVMPC_STATUS_OK ||
        auvmpc_model_params_validate(&model->p, NULL) != AUVMPC_STATUS_OK) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    status = auvmpc_cgmres_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    solver->model = *model;
    solver->settings = *settings;
    solver->weights = settings->weights;
    lo[0] = model->p.F_T_min;
    hi[0] = model->p.F_T_max;
    lo[1] = model->p.delta2_min;
    hi[1] = model->p.delta2_max;
    lo[2] = model->p.delta4_min;
    hi[2] = model->p.delta4_max;
    /* The rudder rate term 1/2 R_rate (delta d / dt_p)^2 adds 2 R_rate / dt_p^2 to the
     * diagonal of the rudders' Hessian (its own stage and the next one): the row scale counts
     * it, so that the normalised rows stay of order one. dt_p = T_f / N, the prediction step
     * of the full horizon (also while the horizon grows, where T(t) / N starts at 0). */
    {
        const auvmpc_real dtp = settings->horizon / (auvmpc_real)settings->horizon_steps;
        for (j = 0; j < 2; ++j) {
            solver->scaling.rate_gain[j] = settings->weights.rudder_rate[j] / (dtp * dtp);
        }
    }
    for (j = 0; j < AUVMPC_NU; ++j) {
        const auvmpc_real h = AUVMPC_R(0.5) * (hi[j] - lo[j]);
        const auvmpc_real rw =
            j == 0 ? settings->weights.thrust
                   : settings->weights.rudder[j - 1] +
                         AUVMPC_R(2.0) * solver->scaling.rate_gain[j - 1];
        const auvmpc_real penalty = settings->weights.dummy[j] * h;
        const auvmpc_real scale = rw * h * h + penalty;
        solver->scaling.centre[j] = AUVMPC_R(0.5) * (hi[j] + lo[j]);
        solver->scaling.half_range[j] = h;
        solver->scaling.row_scale[j] = AUVMPC_R(1.0) / scale;
        solver->scaling.barrier[j] = penalty / scale;
        solver->scaling.gradient_scale[j] = solver->scaling.row_scale[j] * h;
        solver->solution.last_inputs[j] = auvmpc_clamp(AUVMPC_R(0.0), lo[j], hi[j]);
    }
    solver->info.bad_updates = 0;
    solver->info.last_step_fraction = AUVMPC_R(1.0);
    solver->info.f_evaluations = 0;
    solver->solution.has_solution = 0;
    solver->info.t0 = AUVMPC_R(0.0);
    solver->magic = CGMRES_MAGIC;
    return AUVMPC_STATUS_OK;
}

/* The weights in use become @p next; the rate gains R_rate,j / dt_p^2 and the barriers
 * a_j = r_j h_j / s_j (with the row scales of init) follow those of its weights that differ
 * from @p now, the caller's previous ones (the others keep their values bit for bit). */
static void follow_weights(auvmpc_cgmres *s, const auvmpc_cgmres_weights *now,
                           const auvmpc_cgmres_weights *next)
{
    const auvmpc_real dtp = s->settings.horizon / (auvmpc_real)s->settings.horizon_steps;
    int j;
    s->weights = *next;
    for (j = 0; j < 2; ++j) {
        if (!(next->rudder_rate[j] <= now->rudder_rate[j] &&
              next->rudder_rate[j] >= now->rudder_rate[j])) {
            s->scaling.rate_gain[j] = next->rudder_rate[j] / (dtp * dtp);
        }
    }
    for (j = 0; j < AUVMPC_NU; ++j) {
        if (!(next->dummy[j] <= now->dummy[j] && next->dummy[j] >= now->dummy[j])) {
            s->scaling.barrier[j] =
                next->dummy[j] * s->scaling.half_range[j] * s->scaling.row_scale[j];
        }
    }
}

/* The first of the fields that fix the time grid and the workspace that @p next changes. */
static int fixed_field_changed(const auvmpc_cgmres_settings *now,
                               const auvmpc_cgmres_settings *next)
{
    /* exact comparisons on purpose: any change to these is refused */
    if (!(next->horizon <= now->horizon && next->horizon >= now->horizon)) {
        return AUVMPC_FIELD_CGMRES_HORIZON;
    }
    if (next->horizon_steps != now->horizon_steps) {
        return AUVMPC_FIELD_CGMRES_HORIZON_STEPS;
    }
    if (!(next->sampling_time <= now->sampling_time &&
          next->sampling_time >= now->sampling_time)) {
        return AUVMPC_FIELD_CGMRES_SAMPLING_TIME;
    }
    if (!(next->horizon_growth <= now->horizon_growth &&
          next->horizon_growth >= now->horizon_growth)) {
        return AUVMPC_FIELD_CGMRES_HORIZON_GROWTH;
    }
    return AUVMPC_FIELD_NONE;
}

auvmpc_status auvmpc_cgmres_update_settings(auvmpc_cgmres *solver,
                                            const auvmpc_cgmres_settings *settings,
                                            auvmpc_status_detail *detail)
{
    auvmpc_status status;
    int fixed;
    if (solver == NULL || settings == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (solver->magic != CGMRES_MAGIC) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    status = auvmpc_cgmres_settings_validate(settings, detail);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    fixed = fixed_field_changed(&solver->settings, settings);
    if (fixed != AUVMPC_FIELD_NONE) {
        return auvmpc_refuse(detail, AUVMPC_STATUS_OUT_OF_DOMAIN, fixed,
                             AUVMPC_RULE_FIXED_AFTER_INIT, -1, AUVMPC_R(0.0), AUVMPC_R(0.0));
    }
    follow_weights(solver, &solver->settings.weights, &settings->weights);
    solver->settings = *settings;
    return AUVMPC_STATUS_OK;
}

/* ---- start-up and recovery: Newton-GMRES ---------------------------------------------------- */

void auvmpc_cgmres_place_duals(auvmpc_cgmres *s, int k)
{
    auvmpc_cgmres_solution *x = &s->solution;
    const auvmpc_real gap = AUVMPC_FABS(AUVMPC_R(1.0) - x->u[k] * x->u[k]);
    const auvmpc_real w = AUVMPC_SQRT(gap);
    x->w[k] = w > DUMMY_INIT_FLOOR ? w : DUMMY_INIT_FLOOR;
    x->mu[k] = AUVMPC_R(1.0) / (AUVMPC_R(2.0) * x->w[k]);
}

/* Inputs at the nominal thrust and centred rudders, just inside the bounds. */
static void initial_guess(auvmpc_cgmres *s, const auvmpc_cgmres_reference *reference)
{
    int i, j;
    for (i = 0; i < s->settings.horizon_steps; ++i) {
        for (j = 0; j < AUVMPC_NU; ++j) {
            const int k = AUVMPC_NU * i + j;
            const auvmpc_real target = j == 0 ? reference->thrust : AUVMPC_R(0.0);
            s->solution.u[k] = auvmpc_clamp((target - s->scaling.centre[j]) /
                                                s->scaling.half_range[j],
                                            -INIT_INPUT_LIMIT, INIT_INPUT_LIMIT);
            s->solution.u_rate[k] = AUVMPC_R(0.0);
            auvmpc_cgmres_place_duals(s, k);
        }
    }
}

/* Applies step * (du, dw, dmu) with the dual rates of the Newton system; keeps the dummies
 * above a fraction of their value (they must not cross zero). */
static void apply_newton_step(auvmpc_cgmres *s, const auvmpc_real *du, auvmpc_real step)
{
    auvmpc_cgmres_solution *x = &s->solution;
    int k;
    for (k = 0; k < cgmres_dimension(s); ++k) {
        auvmpc_real dw, dmu, w;
        auvmpc_cgmres_ocp_dual_rates(s, k, AUVMPC_R(1.0), du[k], &dw, &dmu);
        w = x->w[k] + step * dw;
        x->u[k] += step * du[k];
        x->w[k] = w > AUVMPC_R(0.1) * x->w[k] ? w : AUVMPC_R(0.1) * x->w[k];
        x->mu[k] += step * dmu;
        if (x->mu[k] < AUVMPC_R(0.0)) {
            x->mu[k] = AUVMPC_R(0.0);
        }
    }
}

/* Copies n values of each of three arrays. */
static void copy3(int n, auvmpc_real *u, auvmpc_real *w, auvmpc_real *mu, const auvmpc_real *u0,
                  const auvmpc_real *w0, const auvmpc_real *mu0)
{
    int k;
    for (k = 0; k < n; ++k) {
        u[k] = u0[k];
        w[k] = w0[k];
        mu[k] = mu0[k];
    }
}

/* Newton direction at (z0, t) by restarted GMRES into u_rate (used as scratch here). */
static int newton_direction(auvmpc_cgmres *s, cgmres_eval *ev, const auvmpc_real z0[NZ],
                            auvmpc_real t)
{
    auvmpc_cgmres_work *wk = &s->work;
    const int n = cgmres_dimension(s);
    int k, restart;
    (void)auvmpc_cgmres_ocp_condensed_system(ev, AUVMPC_R(1.0), wk->g_base, NULL, NULL,
                                             AUVMPC_FD_STEP);
    for (k = 0; k < n; ++k) {
        s->solution.u_rate[k] = AUVMPC_R(0.0);
    }
    cgmres_eval_at(ev, z0, t);
    for (restart = 0; restart < s->settings.newton_restarts; ++restart) {
        auvmpc_gmres_report rep;
        /* the core: its arguments are in range by construction; x is zero on the first pass
         * and a finished solve's finite result on the later ones */
        if (auvmpc_gmres_solve_core(&wk->gmres, n, auvmpc_cgmres_ocp_condensed_product, ev,
                                    wk->rhs, s->solution.u_rate, AUVMPC_KMAX_MAX,
                                    AUVMPC_R(1.0e-3), &rep, NULL,
                                    restart == 0) != AUVMPC_STATUS_OK) {
            return 0;
        }
        if (rep.residual <= AUVMPC_R(1.0e-3) * rep.initial_residual) {
            break;
        }
    }
    return auvmpc_all_finite(s->solution.u_rate, n);
}

/* One damped Newton iteration; returns the new residual norm (the old one if no step helped). */
static auvmpc_real newton_iteration(auvmpc_cgmres *s, cgmres_eval *ev, const auvmpc_real z0[NZ],
                                    auvmpc_real t, auvmpc_real norm)
{
    /* The iterate to backtrack to, in rhs/diag/g_shift: free once the direction is known
     * (u_probe/g_probe are the product's; see auvmpc_cgmres_work). */
    auvmpc_cgmres_work *wk = &s->work;
    auvmpc_cgmres_solution *x = &s->solution;
    auvmpc_real *saved_u = wk->rhs, *saved_w = wk->diag, *saved_mu = wk->g_shift;
    const int n = cgmres_dimension(s);
    auvmpc_real step = AUVMPC_R(1.0);
    int attempt;
    if (!newton_direction(s, ev, z0, t)) {
        return norm;
    }
    copy3(n, saved_u, saved_w, saved_mu, x->u, x->w, x->mu);
    for (attempt = 0; attempt < NEWTON_BACKTRACKS; ++attempt) {
        auvmpc_real trial;
        apply_newton_step(s, x->u_rate, step);
        auvmpc_cgmres_ocp_evaluate(ev, x->u, z0, t, wk->g_probe);
        trial = auvmpc_cgmres_ocp_optimality_norm(s, wk->g_probe);
        if (AUVMPC_ISFINITE(trial) && trial < norm) {
            int k;
            for (k = 0; k < n; ++k) {
                wk->g_base[k] = wk->g_probe[k];
            }
            return trial;
        }
        copy3(n, x->u, x->w, x->mu, saved_u, saved_w, saved_mu);
        step *= AUVMPC_R(0.5);
    }
    return norm;
}

/* Newton-GMRES on F(U, x, t) = 0 from the start-up guess; returns the final norm. One
 * function (no wrapper around a static solver) so that the recovery path, the deepest call
 * chain of an update, carries one frame less. */
auvmpc_real auvmpc_cgmres_restart(auvmpc_cgmres *s, cgmres_eval *ev, const auvmpc_real z0[NZ],
                                  auvmpc_real t)
{
    auvmpc_real norm;
    int it;
    initial_guess(s, ev->reference);
    auvmpc_cgmres_ocp_evaluate(ev, s->solution.u, z0, t, s->work.g_base);
    norm = auvmpc_cgmres_ocp_optimality_norm(s, s->work.g_base);
    for (it = 0; it < s->settings.newton_iterations && norm > s->settings.newton_tolerance;
         ++it) {
        const auvmpc_real next = newton_iteration(s, ev, z0, t, norm);
        if (!(next < norm)) {
            break;
        }
        norm = next;
    }
    for (it = 0; it < cgmres_dimension(s); ++it) {
        s->solution.u_rate[it] = AUVMPC_R(0.0);
    }
    return norm;
}

int auvmpc_cgmres_first_command(const auvmpc_cgmres *s, auvmpc_real out[AUVMPC_NU])
{
    const auvmpc_real lo[3] = {s->model.p.F_T_min, s->model.p.delta2_min, s->model.p.delta4_min};
    const auvmpc_real hi[3] = {s->model.p.F_T_max, s->model.p.delta2_max, s->model.p.delta4_max};
    static const int bit[3] = {AUVMPC_CGMRES_SATURATED_FT, AUVMPC_CGMRES_SATURATED_D2,
                               AUVMPC_CGMRES_SATURATED_D4};
    auvmpc_real raw[3];
    int j, flags = 0;
    auvmpc_cgmres_ocp_raw_inputs(s, s->solution.u, raw);
    for (j = 0; j < AUVMPC_NU; ++j) {
        const auvmpc_real c = auvmpc_clamp(raw[j], lo[j], hi[j]);
        if (!(c >= raw[j] && c <= raw[j])) {
            flags |= bit[j];
        }
        out[j] = c;
    }
    return flags;
}

void auvmpc_cgmres_clear_output(auvmpc_cgmres_output *out)
{
    int j;
    for (j = 0; j < AUVMPC_NU; ++j) {
        out->inputs[j] = AUVMPC_R(0.0);
    }
    out->residual_before = AUVMPC_R(0.0);
    out->residual_after = AUVMPC_R(0.0);
    out->gmres_residual = AUVMPC_R(0.0);
    out->saturated = 0;
    out->f_evaluations = 0;
    out->gmres_iterations = 0;
    out->step_fraction = AUVMPC_R(1.0);
    out->status = (int)AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_start(auvmpc_cgmres *solver, auvmpc_real t,
                                  const auvmpc_real x[AUVMPC_NX],
                                  const auvmpc_cgmres_reference *reference,
                                  auvmpc_cgmres_output *output)
{
    auvmpc_status status = auvmpc_cgmres_ocp_check_call(solver, t, x, reference);
    auvmpc_real z0[NZ], norm;
    auvmpc_cgmres_output out;
    cgmres_eval ev;
    int j;
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    ev = cgmres_eval_make(solver, &solver->work, reference);
    solver->info.t0 = t;
    solver->solution.has_solution = 1;
    solver->info.bad_updates = 0;
    auvmpc_cgmres_ocp_reduced_state(x, reference, z0);
    norm = auvmpc_cgmres_restart(solver, &ev, z0, t);
    solver->info.f_evaluations += ev.evaluations;
    auvmpc_cgmres_clear_output(&out);
    out.saturated = auvmpc_cgmres_first_command(solver, out.inputs);
    /* reported, never returned as NaN or inf (as in auvmpc_cgmres_update) */
    out.residual_before = AUVMPC_ISFINITE(norm) ? norm : AUVMPC_BIG;
    out.residual_after = out.residual_before;
    out.f_evaluations = ev.evaluations;
    status = norm <= solver->settings.newton_tolerance ? AUVMPC_STATUS_OK
                                                       : AUVMPC_STATUS_NOT_CONVERGED;
    out.status = (int)status;
    for (j = 0; j < AUVMPC_NU; ++j) {
        solver->solution.last_inputs[j] = out.inputs[j];
    }
    if (output != NULL) {
        *output = out;
    }
    return status;
}
