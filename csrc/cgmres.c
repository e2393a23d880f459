#include "auvmpc/cgmres.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#define CGMRES_MAGIC 0x43474d52u
#define NZ AUVMPC_CGMRES_NZ
/* Layout of the reduced state z = [psi - psi_d, u, v, r]. */
#define Z_E 0
#define Z_U 1
#define Z_V 2
#define Z_R 3

/* Floors of the normalised dummy: the dummy's optimum 2 mt w = 1 keeps it away from zero, and
 * these only catch a step that would cross it (the constraint is singular at w = 0). */
#define DUMMY_FLOOR AUVMPC_R(1.0e-3)
#define DUMMY_INIT_FLOOR AUVMPC_R(0.1)
/* Start-up guesses stay this far inside the bounds. */
#define INIT_INPUT_LIMIT AUVMPC_R(0.95)
/* Backtracking halvings per Newton step. */
#define NEWTON_BACKTRACKS 8
/* A residual this many times divergence_residual triggers re-initialisation at once. */
#define AUVMPC_DIVERGENCE_FACTOR AUVMPC_R(100.0)

/* ---- small helpers ------------------------------------------------------------------------- */

static int finite_vector(const auvmpc_real *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!AUVMPC_ISFINITE(v[i])) {
            return 0;
        }
    }
    return 1;
}

static auvmpc_real clamp(auvmpc_real v, auvmpc_real lo, auvmpc_real hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static auvmpc_real wrap_angle(auvmpc_real a)
{
    return AUVMPC_ATAN2(AUVMPC_SIN(a), AUVMPC_COS(a));
}

static int dimension(const auvmpc_cgmres *s)
{
    return AUVMPC_NU * s->settings.horizon_steps;
}

static int solver_ready(const auvmpc_cgmres *s)
{
    return s != NULL && s->magic == CGMRES_MAGIC;
}

static auvmpc_real horizon_length(const auvmpc_cgmres *s, auvmpc_real t)
{
    const auvmpc_real alpha = s->settings.horizon_growth;
    if (alpha > AUVMPC_R(0.0)) {
        const auvmpc_real age = t > s->t0 ? t - s->t0 : AUVMPC_R(0.0);
        return s->settings.horizon * (AUVMPC_R(1.0) - AUVMPC_EXP(-alpha * age));
    }
    return s->settings.horizon;
}

static void raw_inputs(const auvmpc_cgmres *s, const auvmpc_real *uh, auvmpc_real in[3])
{
    int j;
    for (j = 0; j < AUVMPC_NU; ++j) {
        in[j] = s->centre[j] + s->half_range[j] * uh[j];
    }
}

/* The reduced initial state; the heading error is wrapped once here, so the prediction is
 * smooth and a reference across +-180 deg is reached the short way. */
static void reduced_state(const auvmpc_real x[AUVMPC_NX], const auvmpc_cgmres_reference *ref,
                          auvmpc_real z0[NZ])
{
    z0[Z_E] = wrap_angle(x[AUVMPC_PSI] - ref->heading);
    z0[Z_U] = x[AUVMPC_U];
    z0[Z_V] = x[AUVMPC_V];
    z0[Z_R] = x[AUVMPC_R];
}

/* ---- the sweeps: G = normalised gradient of H without the constraint term ------------------ */

static void forward_sweep(auvmpc_cgmres *s, const auvmpc_real *uh, const auvmpc_real z0[NZ],
                          auvmpc_real dt)
{
    const int n = s->settings.horizon_steps;
    int i, k;
    for (k = 0; k < NZ; ++k) {
        s->z[k] = z0[k];
    }
    for (i = 0; i < n; ++i) {
        const auvmpc_real *zi = &s->z[i * NZ];
        auvmpc_real *znext = &s->z[(i + 1) * NZ];
        auvmpc_real in[3], nu_dot[3];
        raw_inputs(s, &uh[AUVMPC_NU * i], in);
        auvmpc_model_kinetics(&s->model, &zi[Z_U], in, &s->points[i], nu_dot);
        znext[Z_E] = zi[Z_E] + dt * zi[Z_R];
        znext[Z_U] = zi[Z_U] + dt * nu_dot[0];
        znext[Z_V] = zi[Z_V] + dt * nu_dot[1];
        znext[Z_R] = zi[Z_R] + dt * nu_dot[2];
    }
}

static void backward_sweep(auvmpc_cgmres *s, const auvmpc_real *uh, auvmpc_real dt,
                           auvmpc_real *g)
{
    const auvmpc_cgmres_weights *wt = &s->settings.weights;
    const int n = s->settings.horizon_steps;
    const auvmpc_real *zn = &s->z[n * NZ];
    auvmpc_real lambda[NZ];
    int i, j;
    lambda[Z_E] = wt->terminal[2] * zn[Z_E];
    lambda[Z_U] = wt->terminal[0] * (zn[Z_U] - s->ref.surge_speed);
    lambda[Z_V] = wt->terminal[1] * zn[Z_V];
    lambda[Z_R] = AUVMPC_R(0.0);
    for (i = n - 1; i >= 0; --i) {
        const auvmpc_real *zi = &s->z[i * NZ];
        auvmpc_real in[3], dl_du[3], vjp_nu[3], vjp_in[3];
        auvmpc_real dh_dz[NZ];
        raw_inputs(s, &uh[AUVMPC_NU * i], in);
        auvmpc_model_kinetics_vjp(&s->model, &s->points[i], &lambda[Z_U], vjp_nu, vjp_in);
        dl_du[0] = wt->thrust * (in[AUVMPC_FT] - s->ref.thrust);
        dl_du[1] = wt->rudder[0] * in[AUVMPC_D2];
        dl_du[2] = wt->rudder[1] * in[AUVMPC_D4];
        for (j = 0; j < AUVMPC_NU; ++j) {
            g[AUVMPC_NU * i + j] = s->row_scale[j] * s->half_range[j] * (dl_du[j] + vjp_in[j]);
        }
        dh_dz[Z_E] = wt->stage[2] * zi[Z_E];
        dh_dz[Z_U] = wt->stage[0] * (zi[Z_U] - s->ref.surge_speed) + vjp_nu[0];
        dh_dz[Z_V] = wt->stage[1] * zi[Z_V] + vjp_nu[1];
        dh_dz[Z_R] = lambda[Z_E] + vjp_nu[2];
        for (j = 0; j < NZ; ++j) {
            lambda[j] += dt * dh_dz[j];
        }
    }
}

/* G(U, z0, t): one forward and one backward sweep. */
static void evaluate_g(auvmpc_cgmres *s, const auvmpc_real *uh, const auvmpc_real z0[NZ],
                       auvmpc_real t, auvmpc_real *g)
{
    const auvmpc_real dt = horizon_length(s, t) / (auvmpc_real)s->settings.horizon_steps;
    forward_sweep(s, uh, z0, dt);
    backward_sweep(s, uh, dt, g);
    ++s->f_evaluations;
}

/* The three rows of one (step, input) pair of the normalised F. */
static void local_rows(const auvmpc_cgmres *s, int k, auvmpc_real g, auvmpc_real *fu,
                       auvmpc_real *fw, auvmpc_real *fc)
{
    const int j = k % AUVMPC_NU;
    const auvmpc_real u = s->u[k], w = s->w[k], mu = s->mu[k];
    *fu = g + AUVMPC_R(2.0) * s->barrier[j] * mu * u;
    *fw = AUVMPC_R(2.0) * mu * w - AUVMPC_R(1.0);
    *fc = u * u + w * w - AUVMPC_R(1.0);
}

static auvmpc_real optimality_norm(const auvmpc_cgmres *s, const auvmpc_real *g)
{
    auvmpc_real sum = AUVMPC_R(0.0);
    int k;
    for (k = 0; k < dimension(s); ++k) {
        auvmpc_real fu, fw, fc;
        local_rows(s, k, g[k], &fu, &fw, &fc);
        sum += fu * fu + fw * fw + fc * fc;
    }
    return AUVMPC_SQRT(sum);
}

/* ---- the condensed linear system -------------------------------------------------------------
 * With dF/dt = -zeta F imposed on every row, the dummy and constraint rows give the dummy and
 * multiplier rates in closed form from the input rate:
 *   wdot  = -(zeta Fc + 2 u udot) / (2 w),   mudot = -(zeta Fw + 2 mu wdot) / (2 w),
 * and substituting them into the stationarity rows leaves, for the input rates alone,
 *   dG/dU udot + diag udot = -zeta Fu + a zeta u (Fw / w - mu Fc / w^2) - dG/dt,
 *   diag = 2 a mu (1 + u^2 / w^2).
 * Newton's method is the same system with zeta = 1 and no time derivative. */

static void condensed_system(auvmpc_cgmres *s, auvmpc_real zeta, const auvmpc_real *g_base,
                             const auvmpc_real *g_shift, auvmpc_real fd_step)
{
    int k;
    for (k = 0; k < dimension(s); ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real u = s->u[k], w = s->w[k], mu = s->mu[k], a = s->barrier[j];
        auvmpc_real fu, fw, fc, rhs;
        local_rows(s, k, g_base[k], &fu, &fw, &fc);
        rhs = -zeta * fu + a * zeta * u * (fw / w - mu * fc / (w * w));
        if (g_shift != NULL) {
            rhs -= (g_shift[k] - g_base[k]) / fd_step;
        }
        s->rhs[k] = rhs;
        s->diag[k] = AUVMPC_R(2.0) * a * mu * (AUVMPC_R(1.0) + u * u / (w * w));
    }
}

/* A v = (G(U + h v, z', t') - G(U, z', t')) / h + diag v, with (z', t') and G(U, z', t') in the
 * solver's operator context (op_z0, op_time, g_shift). */
static void condensed_product(void *context, const auvmpc_real *v, auvmpc_real *out)
{
    auvmpc_cgmres *s = (auvmpc_cgmres *)context;
    const auvmpc_real h = AUVMPC_FD_STEP;
    const int n = dimension(s);
    int k;
    for (k = 0; k < n; ++k) {
        s->u_probe[k] = s->u[k] + h * v[k];
    }
    evaluate_g(s, s->u_probe, s->op_z0, s->op_time, s->g_probe);
    for (k = 0; k < n; ++k) {
        out[k] = (s->g_probe[k] - s->g_shift[k]) / h + s->diag[k] * v[k];
    }
}

/* Dummy and multiplier rates for an input rate (see condensed_system). */
static void dual_rates(const auvmpc_cgmres *s, int k, auvmpc_real zeta, auvmpc_real g,
                       auvmpc_real udot, auvmpc_real *wdot, auvmpc_real *mudot)
{
    auvmpc_real fu, fw, fc;
    const auvmpc_real w = s->w[k];
    local_rows(s, k, g, &fu, &fw, &fc);
    *wdot = -(zeta * fc + AUVMPC_R(2.0) * s->u[k] * udot) / (AUVMPC_R(2.0) * w);
    *mudot = -(zeta * fw + AUVMPC_R(2.0) * s->mu[k] * *wdot) / (AUVMPC_R(2.0) * w);
}

/* ---- settings --------------------------------------------------------------------------- */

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
    /* The paper's R = 50 per rad^2 on each rudder; the default preset uses 30: the rudder
     * force scales with U^2, and with 50 a vehicle slowed by its schedule at the start of a
     * short leg turned too little to arrive on time (Table 2 pure pursuit, wp 17: 6.2 s
     * late). Lags stay within 1 s (LOS) and 2 s (PP) for R from 25 to 35 (README). */
    s.weights.rudder[0] = preset == AUVMPC_PRESET_PAPER ? AUVMPC_R(50.0) : AUVMPC_R(30.0);
    s.weights.rudder[1] = s.weights.rudder[0];
    s.horizon = AUVMPC_R(2.5);
    s.horizon_steps = 25;
    s.sampling_time = AUVMPC_R(0.1);
    s.zeta = AUVMPC_R(1.0) / s.sampling_time; /* deadbeat Euler on dF/dt = -zeta F */
    s.horizon_growth = AUVMPC_R(0.0);
    s.kmax = 3; /* residuals equal those of kmax = 5 and 10 in the benchmark loop (README) */
    s.gmres_tolerance = AUVMPC_R(0.0);
    s.newton_iterations = 30;
    s.newton_restarts = 10;
    s.newton_tolerance = AUVMPC_USE_FLOAT ? AUVMPC_R(1.0e-4) : AUVMPC_R(1.0e-9);
    s.divergence_residual = AUVMPC_R(100.0);
    s.divergence_updates = 20;
    *settings = s;
    return AUVMPC_STATUS_OK;
}

static int weights_ok(const auvmpc_cgmres_weights *w)
{
    const auvmpc_real all[] = {w->terminal[0], w->terminal[1], w->terminal[2], w->stage[0],
                               w->stage[1],    w->stage[2],    w->thrust,      w->rudder[0],
                               w->rudder[1]};
    int i;
    for (i = 0; i < (int)(sizeof all / sizeof all[0]); ++i) {
        if (!AUVMPC_ISFINITE(all[i]) || all[i] < AUVMPC_R(0.0)) {
            return 0;
        }
    }
    for (i = 0; i < 3; ++i) {
        if (!AUVMPC_ISFINITE(w->dummy[i]) || !(w->dummy[i] > AUVMPC_R(0.0))) {
            return 0;
        }
    }
    return 1;
}

auvmpc_status auvmpc_cgmres_settings_validate(const auvmpc_cgmres_settings *s,
                                              auvmpc_status_detail *detail)
{
    auvmpc_real zdt;
    (void)detail; /* not filled yet: a refusal leaves the caller's detail as it was */
    if (s == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(s->horizon) || !AUVMPC_ISFINITE(s->sampling_time) ||
        !AUVMPC_ISFINITE(s->zeta) || !AUVMPC_ISFINITE(s->horizon_growth) ||
        !AUVMPC_ISFINITE(s->gmres_tolerance) || !AUVMPC_ISFINITE(s->newton_tolerance) ||
        !AUVMPC_ISFINITE(s->divergence_residual)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    zdt = s->zeta * s->sampling_time;
    if (!weights_ok(&s->weights) || !(s->horizon > AUVMPC_R(0.0)) ||
        !(s->sampling_time > AUVMPC_R(0.0)) || !(zdt > AUVMPC_R(0.0)) ||
        !(zdt < AUVMPC_R(2.0)) || s->horizon_growth < AUVMPC_R(0.0) ||
        s->horizon_steps < 1 || s->horizon_steps > AUVMPC_N_MAX || s->kmax < 1 ||
        s->kmax > AUVMPC_KMAX_MAX || s->gmres_tolerance < AUVMPC_R(0.0) ||
        s->newton_iterations < 1 || s->newton_iterations > 100 || s->newton_restarts < 1 ||
        s->newton_restarts > 100 || !(s->newton_tolerance > AUVMPC_R(0.0)) ||
        !(s->divergence_residual > AUVMPC_R(0.0)) || s->divergence_updates < 1) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_init(auvmpc_cgmres *solver, const auvmpc_model *model,
                                  const auvmpc_cgmres_settings *settings)
{
    auvmpc_status status;
    auvmpc_real lo[3], hi[3];
    int j;
    if (solver == NULL || model == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_params_validate(&model->p, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    status = auvmpc_cgmres_settings_validate(settings, NULL);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    solver->model = *model;
    solver->settings = *settings;
    lo[0] = model->p.F_T_min;
    hi[0] = model->p.F_T_max;
    lo[1] = model->p.delta2_min;
    hi[1] = model->p.delta2_max;
    lo[2] = model->p.delta4_min;
    hi[2] = model->p.delta4_max;
    for (j = 0; j < AUVMPC_NU; ++j) {
        const auvmpc_real h = AUVMPC_R(0.5) * (hi[j] - lo[j]);
        const auvmpc_real rw = j == 0 ? settings->weights.thrust : settings->weights.rudder[j - 1];
        const auvmpc_real penalty = settings->weights.dummy[j] * h;
        const auvmpc_real scale = rw * h * h + penalty;
        solver->centre[j] = AUVMPC_R(0.5) * (hi[j] + lo[j]);
        solver->half_range[j] = h;
        solver->row_scale[j] = AUVMPC_R(1.0) / scale;
        solver->barrier[j] = penalty / scale;
        solver->last_inputs[j] = clamp(AUVMPC_R(0.0), lo[j], hi[j]);
    }
    solver->bad_updates = 0;
    solver->last_step_fraction = AUVMPC_R(1.0);
    solver->f_evaluations = 0;
    solver->has_solution = 0;
    solver->t0 = AUVMPC_R(0.0);
    solver->magic = CGMRES_MAGIC;
    return AUVMPC_STATUS_OK;
}

/* ---- start-up and recovery: Newton-GMRES ---------------------------------------------------- */

static int reference_ok(const auvmpc_cgmres_reference *r)
{
    return r != NULL && AUVMPC_ISFINITE(r->surge_speed) && AUVMPC_ISFINITE(r->heading) &&
           AUVMPC_ISFINITE(r->thrust);
}

static int call_ok(const auvmpc_cgmres *s, auvmpc_real t, const auvmpc_real *x,
                   const auvmpc_cgmres_reference *ref, auvmpc_status *status)
{
    if (!solver_ready(s) || x == NULL || ref == NULL) {
        *status = s != NULL && !solver_ready(s) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                : AUVMPC_STATUS_INVALID_ARGUMENT;
        return 0;
    }
    if (!AUVMPC_ISFINITE(t) || !finite_vector(x, AUVMPC_NX) || !reference_ok(ref)) {
        *status = AUVMPC_STATUS_NON_FINITE;
        return 0;
    }
    return 1;
}

/* Dummies off the singular point w = 0 and multipliers from the dummy condition. */
static void place_duals(auvmpc_cgmres *s, int k)
{
    const auvmpc_real gap = AUVMPC_FABS(AUVMPC_R(1.0) - s->u[k] * s->u[k]);
    const auvmpc_real w = AUVMPC_SQRT(gap);
    s->w[k] = w > DUMMY_INIT_FLOOR ? w : DUMMY_INIT_FLOOR;
    s->mu[k] = AUVMPC_R(1.0) / (AUVMPC_R(2.0) * s->w[k]);
}

static void initial_guess(auvmpc_cgmres *s)
{
    int i, j;
    for (i = 0; i < s->settings.horizon_steps; ++i) {
        for (j = 0; j < AUVMPC_NU; ++j) {
            const int k = AUVMPC_NU * i + j;
            const auvmpc_real target = j == 0 ? s->ref.thrust : AUVMPC_R(0.0);
            s->u[k] = clamp((target - s->centre[j]) / s->half_range[j], -INIT_INPUT_LIMIT,
                            INIT_INPUT_LIMIT);
            s->u_rate[k] = AUVMPC_R(0.0);
            place_duals(s, k);
        }
    }
}

/* Applies step * (du, dw, dmu) with the dual rates of the Newton system; keeps the dummies
 * above a fraction of their value (they must not cross zero). */
static void apply_newton_step(auvmpc_cgmres *s, const auvmpc_real *du, auvmpc_real step,
                              const auvmpc_real *g)
{
    int k;
    for (k = 0; k < dimension(s); ++k) {
        auvmpc_real dw, dmu, w;
        dual_rates(s, k, AUVMPC_R(1.0), g[k], du[k], &dw, &dmu);
        w = s->w[k] + step * dw;
        s->u[k] += step * du[k];
        s->w[k] = w > AUVMPC_R(0.1) * s->w[k] ? w : AUVMPC_R(0.1) * s->w[k];
        s->mu[k] += step * dmu;
        if (s->mu[k] < AUVMPC_R(0.0)) {
            s->mu[k] = AUVMPC_R(0.0);
        }
    }
}

static void save_solution(const auvmpc_cgmres *s, auvmpc_real *u, auvmpc_real *w,
                          auvmpc_real *mu)
{
    int k;
    for (k = 0; k < dimension(s); ++k) {
        u[k] = s->u[k];
        w[k] = s->w[k];
        mu[k] = s->mu[k];
    }
}

static void restore_solution(auvmpc_cgmres *s, const auvmpc_real *u, const auvmpc_real *w,
                             const auvmpc_real *mu)
{
    int k;
    for (k = 0; k < dimension(s); ++k) {
        s->u[k] = u[k];
        s->w[k] = w[k];
        s->mu[k] = mu[k];
    }
}

/* Newton direction at (z0, t) by restarted GMRES into u_rate (used as scratch here). */
static int newton_direction(auvmpc_cgmres *s, const auvmpc_real z0[NZ], auvmpc_real t)
{
    const int n = dimension(s);
    int k, restart;
    condensed_system(s, AUVMPC_R(1.0), s->g_base, NULL, AUVMPC_FD_STEP);
    for (k = 0; k < n; ++k) {
        s->g_shift[k] = s->g_base[k];
        s->u_rate[k] = AUVMPC_R(0.0);
    }
    for (k = 0; k < NZ; ++k) {
        s->op_z0[k] = z0[k];
    }
    s->op_time = t;
    for (restart = 0; restart < s->settings.newton_restarts; ++restart) {
        auvmpc_gmres_report rep;
        if (auvmpc_gmres_solve(&s->gmres, n, condensed_product, s, s->rhs, s->u_rate,
                               AUVMPC_KMAX_MAX, AUVMPC_R(1.0e-3), &rep, NULL) !=
            AUVMPC_STATUS_OK) {
            return 0;
        }
        if (rep.residual <= AUVMPC_R(1.0e-3) * rep.initial_residual) {
            break;
        }
    }
    return finite_vector(s->u_rate, n);
}

/* One damped Newton iteration; returns the new residual norm (the old one if no step helped). */
static auvmpc_real newton_iteration(auvmpc_cgmres *s, const auvmpc_real z0[NZ], auvmpc_real t,
                                    auvmpc_real norm)
{
    /* u_probe/g_probe are used by the product; save the iterate in rhs/diag/g_shift, which
     * are free once the direction is known. */
    auvmpc_real *save_u = s->rhs, *save_w = s->diag, *save_mu = s->g_shift;
    auvmpc_real step = AUVMPC_R(1.0);
    int attempt;
    if (!newton_direction(s, z0, t)) {
        return norm;
    }
    save_solution(s, save_u, save_w, save_mu);
    for (attempt = 0; attempt < NEWTON_BACKTRACKS; ++attempt) {
        auvmpc_real trial;
        apply_newton_step(s, s->u_rate, step, s->g_base);
        evaluate_g(s, s->u, z0, t, s->g_probe);
        trial = optimality_norm(s, s->g_probe);
        if (AUVMPC_ISFINITE(trial) && trial < norm) {
            int k;
            for (k = 0; k < dimension(s); ++k) {
                s->g_base[k] = s->g_probe[k];
            }
            return trial;
        }
        restore_solution(s, save_u, save_w, save_mu);
        step *= AUVMPC_R(0.5);
    }
    return norm;
}

/* Newton-GMRES on F(U, x, t) = 0 from the current solution; returns the final norm. */
static auvmpc_real newton_solve(auvmpc_cgmres *s, const auvmpc_real z0[NZ], auvmpc_real t)
{
    auvmpc_real norm;
    int it;
    evaluate_g(s, s->u, z0, t, s->g_base);
    norm = optimality_norm(s, s->g_base);
    for (it = 0; it < s->settings.newton_iterations && norm > s->settings.newton_tolerance;
         ++it) {
        const auvmpc_real next = newton_iteration(s, z0, t, norm);
        if (!(next < norm)) {
            break;
        }
        norm = next;
    }
    for (it = 0; it < dimension(s); ++it) {
        s->u_rate[it] = AUVMPC_R(0.0);
    }
    return norm;
}

/* The command from the first step of the solution, clamped into the bounds. */
static int first_command(const auvmpc_cgmres *s, auvmpc_real out[AUVMPC_NU])
{
    const auvmpc_real lo[3] = {s->model.p.F_T_min, s->model.p.delta2_min, s->model.p.delta4_min};
    const auvmpc_real hi[3] = {s->model.p.F_T_max, s->model.p.delta2_max, s->model.p.delta4_max};
    static const int bit[3] = {AUVMPC_CGMRES_SATURATED_FT, AUVMPC_CGMRES_SATURATED_D2, AUVMPC_CGMRES_SATURATED_D4};
    auvmpc_real raw[3];
    int j, flags = 0;
    raw_inputs(s, s->u, raw);
    for (j = 0; j < AUVMPC_NU; ++j) {
        const auvmpc_real c = clamp(raw[j], lo[j], hi[j]);
        if (!(c >= raw[j] && c <= raw[j])) {
            flags |= bit[j];
        }
        out[j] = c;
    }
    return flags;
}

static void clear_output(auvmpc_cgmres_output *out)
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
    out->status = AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_start(auvmpc_cgmres *solver, auvmpc_real t,
                                       const auvmpc_real x[AUVMPC_NX],
                                       const auvmpc_cgmres_reference *reference,
                                       auvmpc_cgmres_output *output)
{
    auvmpc_status status;
    auvmpc_real z0[NZ], norm;
    auvmpc_cgmres_output out;
    int evaluations;
    if (!call_ok(solver, t, x, reference, &status)) {
        return status;
    }
    evaluations = solver->f_evaluations;
    solver->ref = *reference;
    solver->t0 = t;
    solver->has_solution = 1;
    solver->bad_updates = 0;
    reduced_state(x, reference, z0);
    initial_guess(solver);
    norm = newton_solve(solver, z0, t);
    clear_output(&out);
    out.saturated = first_command(solver, out.inputs);
    /* reported, never returned as NaN or inf (as in auvmpc_cgmres_update) */
    out.residual_before = AUVMPC_ISFINITE(norm) ? norm : AUVMPC_BIG;
    out.residual_after = out.residual_before;
    out.f_evaluations = solver->f_evaluations - evaluations;
    status = norm <= solver->settings.newton_tolerance ? AUVMPC_STATUS_OK
                                                       : AUVMPC_STATUS_NOT_CONVERGED;
    out.status = status;
    {
        int j;
        for (j = 0; j < AUVMPC_NU; ++j) {
            solver->last_inputs[j] = out.inputs[j];
        }
    }
    if (output != NULL) {
        *output = out;
    }
    return status;
}

/* ---- the continuation update ------------------------------------------------------------- */

/* Rate of the reduced state under the command being applied (the controller's model). */
static void reduced_rate(auvmpc_cgmres *s, const auvmpc_real z0[NZ], auvmpc_real zdot[NZ])
{
    auvmpc_model_kinetics_point pt;
    auvmpc_real in[3];
    raw_inputs(s, s->u, in);
    auvmpc_model_kinetics(&s->model, &z0[Z_U], in, &pt, &zdot[Z_U]);
    zdot[Z_E] = z0[Z_R];
}

/* Solves the continuation system for the input rates; returns the GMRES status. */
static auvmpc_status continuation_direction(auvmpc_cgmres *s, const auvmpc_real z0[NZ],
                                            auvmpc_real t, auvmpc_gmres_report *rep)
{
    const auvmpc_real h = AUVMPC_FD_STEP;
    auvmpc_real zdot[NZ];
    int k;
    reduced_rate(s, z0, zdot);
    for (k = 0; k < NZ; ++k) {
        s->op_z0[k] = z0[k] + h * zdot[k];
    }
    s->op_time = t + h;
    evaluate_g(s, s->u, s->op_z0, s->op_time, s->g_shift);
    condensed_system(s, s->settings.zeta, s->g_base, s->g_shift, h);
    return auvmpc_gmres_solve(&s->gmres, dimension(s), condensed_product, s, s->rhs, s->u_rate,
                              s->settings.kmax, s->settings.gmres_tolerance, rep, NULL);
}

/* Largest step fraction in (0, 1] that keeps every dummy and multiplier above half its
 * value: the interior-point "fraction to the boundary" rule. A full Euler step with
 * zeta dt = 1 is a Newton step of the linearised system; after a large reference jump (a
 * nominal thrust moving off its bound, where the dummy is small) it can cross w = 0, where the
 * constraint is singular, and the iteration blows up. */
static auvmpc_real step_fraction(const auvmpc_real *value, const auvmpc_real *change, int n)
{
    auvmpc_real alpha = AUVMPC_R(1.0);
    int k;
    for (k = 0; k < n; ++k) {
        if (change[k] < AUVMPC_R(0.0) && value[k] + change[k] < AUVMPC_R(0.5) * value[k]) {
            const auvmpc_real a = AUVMPC_R(0.5) * value[k] / -change[k];
            alpha = a < alpha ? a : alpha;
        }
    }
    return alpha;
}

/* Advances the solution by one sampling period along the rates, shortened by step_fraction();
 * refuses (returns 0 and changes nothing) if any new value would not be finite. */
static int advance_solution(auvmpc_cgmres *s)
{
    const auvmpc_real dt = s->settings.sampling_time;
    const auvmpc_real zeta = s->settings.zeta;
    const int n = dimension(s);
    auvmpc_real *w_step = s->g_probe, *mu_step = s->rhs; /* free once the rates are known */
    auvmpc_real alpha;
    int k;
    for (k = 0; k < n; ++k) {
        auvmpc_real wdot, mudot;
        dual_rates(s, k, zeta, s->g_base[k], s->u_rate[k], &wdot, &mudot);
        w_step[k] = dt * wdot;
        mu_step[k] = dt * mudot;
    }
    if (!finite_vector(w_step, n) || !finite_vector(mu_step, n) ||
        !finite_vector(s->u_rate, n)) {
        return 0;
    }
    alpha = step_fraction(s->w, w_step, n);
    {
        const auvmpc_real beta = step_fraction(s->mu, mu_step, n);
        alpha = beta < alpha ? beta : alpha;
    }
    for (k = 0; k < n; ++k) {
        const auvmpc_real w = s->w[k] + alpha * w_step[k];
        const auvmpc_real mu = s->mu[k] + alpha * mu_step[k];
        s->u[k] += alpha * dt * s->u_rate[k];
        s->w[k] = w > DUMMY_FLOOR ? w : DUMMY_FLOOR;
        s->mu[k] = mu > AUVMPC_R(0.0) ? mu : AUVMPC_R(0.0);
    }
    s->last_step_fraction = alpha;
    return 1;
}

/* The residual the update leaves, to first order: dF/dt = -zeta F + r with r the GMRES
 * residual, so one Euler period leaves at most |1 - zeta dt| ||F|| + dt ||r|| (triangle
 * inequality). Evaluating F again would cost one more sweep pair per update (a seventh of the
 * update at kmax = 3); the exact value at the measured state is the next update's
 * residual_before. */
static auvmpc_real predicted_residual(const auvmpc_cgmres *s, auvmpc_real before,
                                      auvmpc_real gmres_residual)
{
    const auvmpc_real dt = s->settings.sampling_time;
    return AUVMPC_FABS(AUVMPC_R(1.0) - s->settings.zeta * dt) * before + dt * gmres_residual;
}

/* Diverged: re-initialise by Newton at the measured state. */
static auvmpc_status recover(auvmpc_cgmres *s, const auvmpc_real z0[NZ], auvmpc_real t,
                             auvmpc_cgmres_output *out)
{
    auvmpc_real norm;
    int j;
    initial_guess(s);
    norm = newton_solve(s, z0, t);
    s->bad_updates = 0;
    if (AUVMPC_ISFINITE(norm) && norm < s->settings.divergence_residual) {
        out->saturated = first_command(s, out->inputs);
        out->residual_after = norm;
        return AUVMPC_STATUS_RECOVERED;
    }
    for (j = 0; j < AUVMPC_NU; ++j) {
        out->inputs[j] = s->last_inputs[j];
    }
    out->residual_after = AUVMPC_ISFINITE(norm) ? norm : AUVMPC_BIG;
    return AUVMPC_STATUS_DIVERGED;
}

auvmpc_status auvmpc_cgmres_update(auvmpc_cgmres *solver, auvmpc_real t,
                                   const auvmpc_real x[AUVMPC_NX],
                                   const auvmpc_cgmres_reference *reference,
                                   auvmpc_cgmres_output *output)
{
    /* Past the argument checks every path writes the output, so it is filled in place. */
    auvmpc_cgmres_output *out = output;
    auvmpc_status status;
    auvmpc_gmres_report rep;
    auvmpc_real z0[NZ];
    int evaluations, j, healthy;
    if (!call_ok(solver, t, x, reference, &status)) {
        return status;
    }
    if (!solver->has_solution) {
        return AUVMPC_STATUS_NOT_INITIALIZED; /* set up, but neither initialised nor set */
    }
    if (output == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    evaluations = solver->f_evaluations;
    clear_output(out);
    solver->ref = *reference;
    reduced_state(x, reference, z0);
    evaluate_g(solver, solver->u, z0, t, solver->g_base);
    out->residual_before = optimality_norm(solver, solver->g_base);
    out->saturated = first_command(solver, out->inputs);
    /* A residual far above the threshold is a divergence now, not after divergence_updates. */
    healthy = AUVMPC_ISFINITE(out->residual_before) &&
              out->residual_before <
                  solver->settings.divergence_residual * AUVMPC_DIVERGENCE_FACTOR;
    if (!AUVMPC_ISFINITE(out->residual_before)) {
        out->residual_before = AUVMPC_BIG; /* reported, never returned as NaN or inf */
    }
    if (healthy) {
        healthy = continuation_direction(solver, z0, t, &rep) == AUVMPC_STATUS_OK &&
                  advance_solution(solver);
    }
    if (healthy) {
        out->gmres_residual = rep.residual;
        out->gmres_iterations = rep.iterations;
        out->step_fraction = solver->last_step_fraction;
        out->residual_after = predicted_residual(solver, out->residual_before, rep.residual);
        solver->bad_updates = out->residual_before > solver->settings.divergence_residual
                                  ? solver->bad_updates + 1
                                  : 0;
        healthy = AUVMPC_ISFINITE(out->residual_after) &&
                  solver->bad_updates < solver->settings.divergence_updates;
        status = out->saturated != 0 ? AUVMPC_STATUS_SATURATED : AUVMPC_STATUS_OK;
    }
    if (!healthy) {
        status = recover(solver, z0, t, out);
    }
    for (j = 0; j < AUVMPC_NU; ++j) {
        solver->last_inputs[j] = out->inputs[j];
    }
    out->f_evaluations = solver->f_evaluations - evaluations;
    out->status = status;
    return status;
}

/* ---- inspection ---------------------------------------------------------------------------- */

auvmpc_status auvmpc_cgmres_get_solution(const auvmpc_cgmres *solver, auvmpc_real *inputs,
                                         auvmpc_real *dummies, auvmpc_real *multipliers)
{
    int k;
    if (!solver_ready(solver)) {
        return solver == NULL ? AUVMPC_STATUS_INVALID_ARGUMENT : AUVMPC_STATUS_NOT_INITIALIZED;
    }
    for (k = 0; k < dimension(solver); ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real h = solver->half_range[j];
        if (inputs != NULL) {
            inputs[k] = solver->centre[j] + h * solver->u[k];
        }
        if (dummies != NULL) {
            dummies[k] = h * solver->w[k];
        }
        if (multipliers != NULL) {
            multipliers[k] = solver->settings.weights.dummy[j] * solver->mu[k] / h;
        }
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_set_solution(auvmpc_cgmres *solver, const auvmpc_real *inputs,
                                         const auvmpc_real *dummies,
                                         const auvmpc_real *multipliers)
{
    int k, n;
    if (!solver_ready(solver) || inputs == NULL) {
        return solver != NULL && !solver_ready(solver) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    n = dimension(solver);
    if (!finite_vector(inputs, n) || (dummies != NULL && !finite_vector(dummies, n)) ||
        (multipliers != NULL && !finite_vector(multipliers, n))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (k = 0; k < n; ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real h = solver->half_range[j];
        const auvmpc_real uh = (inputs[k] - solver->centre[j]) / h;
        if (!(uh > AUVMPC_R(-1.0) && uh < AUVMPC_R(1.0)) ||
            (dummies != NULL && !(dummies[k] > AUVMPC_R(0.0))) ||
            (multipliers != NULL && multipliers[k] < AUVMPC_R(0.0))) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
        /* The normalised dummy and multiplier must be finite too: a subnormal dummy would
         * give the multiplier 1 / (2 w) = inf. (Multipliers are >= 0, as every update keeps
         * them.) */
        if (dummies != NULL) {
            const auvmpc_real w = dummies[k] / h;
            if (!(w > AUVMPC_R(0.0)) || !AUVMPC_ISFINITE(AUVMPC_R(1.0) / (AUVMPC_R(2.0) * w))) {
                return AUVMPC_STATUS_OUT_OF_DOMAIN;
            }
        }
        if (multipliers != NULL &&
            !AUVMPC_ISFINITE(multipliers[k] * h / solver->settings.weights.dummy[j])) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    for (k = 0; k < n; ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real h = solver->half_range[j];
        solver->u[k] = (inputs[k] - solver->centre[j]) / h;
        solver->u_rate[k] = AUVMPC_R(0.0);
        solver->has_solution = 1;
        place_duals(solver, k);
        if (dummies != NULL) {
            solver->w[k] = dummies[k] / h;
            solver->mu[k] = AUVMPC_R(1.0) / (AUVMPC_R(2.0) * solver->w[k]);
        }
        if (multipliers != NULL) {
            solver->mu[k] = multipliers[k] * h / solver->settings.weights.dummy[j];
        }
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_optimality(auvmpc_cgmres *solver, auvmpc_real t,
                                       const auvmpc_real x[AUVMPC_NX],
                                       const auvmpc_cgmres_reference *reference,
                                       auvmpc_real *values, auvmpc_real *norm)
{
    auvmpc_status status;
    auvmpc_real z0[NZ], total;
    int k;
    if (!call_ok(solver, t, x, reference, &status)) {
        return status;
    }
    solver->ref = *reference;
    reduced_state(x, reference, z0);
    evaluate_g(solver, solver->u, z0, t, solver->g_base);
    /* Every row is at most the norm: a finite norm means finite values. */
    total = optimality_norm(solver, solver->g_base);
    if (!AUVMPC_ISFINITE(total)) {
        return AUVMPC_STATUS_NON_FINITE; /* values and norm untouched */
    }
    for (k = 0; k < dimension(solver) && values != NULL; ++k) {
        const int i = k / AUVMPC_NU, j = k % AUVMPC_NU;
        auvmpc_real *row = &values[3 * AUVMPC_NU * i];
        local_rows(solver, k, solver->g_base[k], &row[j], &row[AUVMPC_NU + j],
                   &row[2 * AUVMPC_NU + j]);
    }
    if (norm != NULL) {
        *norm = total;
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_cost(auvmpc_cgmres *solver, auvmpc_real t,
                                 const auvmpc_real x[AUVMPC_NX],
                                 const auvmpc_cgmres_reference *reference, auvmpc_real *cost)
{
    const auvmpc_cgmres_weights *wt;
    auvmpc_status status;
    auvmpc_real z0[NZ], dt, sum = AUVMPC_R(0.0);
    int i, j;
    if (!call_ok(solver, t, x, reference, &status)) {
        return status;
    }
    if (cost == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    wt = &solver->settings.weights;
    solver->ref = *reference;
    reduced_state(x, reference, z0);
    dt = horizon_length(solver, t) / (auvmpc_real)solver->settings.horizon_steps;
    forward_sweep(solver, solver->u, z0, dt);
    for (i = 0; i <= solver->settings.horizon_steps; ++i) {
        const auvmpc_real *z = &solver->z[i * NZ];
        const auvmpc_real *q = i < solver->settings.horizon_steps ? wt->stage : wt->terminal;
        const auvmpc_real du = z[Z_U] - reference->surge_speed;
        auvmpc_real l = AUVMPC_R(0.5) * (q[0] * du * du + q[1] * z[Z_V] * z[Z_V] +
                                         q[2] * z[Z_E] * z[Z_E]);
        if (i < solver->settings.horizon_steps) {
            auvmpc_real in[3];
            raw_inputs(solver, &solver->u[AUVMPC_NU * i], in);
            l += AUVMPC_R(0.5) * (wt->thrust * (in[0] - reference->thrust) *
                                      (in[0] - reference->thrust) +
                                  wt->rudder[0] * in[1] * in[1] + wt->rudder[1] * in[2] * in[2]);
            for (j = 0; j < AUVMPC_NU; ++j) {
                l -= wt->dummy[j] * solver->half_range[j] * solver->w[AUVMPC_NU * i + j];
            }
            l *= dt;
        }
        sum += l;
    }
    if (!AUVMPC_ISFINITE(sum)) {
        return AUVMPC_STATUS_NON_FINITE; /* *cost untouched, as on every error */
    }
    *cost = sum;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_product(auvmpc_cgmres *solver, auvmpc_real t,
                                    const auvmpc_real x[AUVMPC_NX],
                                    const auvmpc_cgmres_reference *reference,
                                    const auvmpc_real *v, auvmpc_real *out)
{
    auvmpc_status status;
    auvmpc_real z0[NZ];
    int k;
    if (!call_ok(solver, t, x, reference, &status)) {
        return status;
    }
    if (v == NULL || out == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!finite_vector(v, dimension(solver))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    solver->ref = *reference;
    reduced_state(x, reference, z0);
    evaluate_g(solver, solver->u, z0, t, solver->g_shift);
    condensed_system(solver, AUVMPC_R(1.0), solver->g_shift, NULL, AUVMPC_FD_STEP);
    for (k = 0; k < NZ; ++k) {
        solver->op_z0[k] = z0[k];
    }
    solver->op_time = t;
    condensed_product(solver, v, out);
    return AUVMPC_STATUS_OK;
}
