/* Private to the cgmres module (not installed, not part of the API): what its four files share.
 *   cgmres_ocp.c      the optimal control problem (Eqs. 8, 9): sweeps, costs, rows of F, the
 *                     condensed system and its product
 *   cgmres_update.c   the real-time path: auvmpc_cgmres_update
 *   cgmres_start.c    settings, init, start-up and the Newton-GMRES recovery solver
 *   cgmres_inspect.c  inspection for tests and tuning (firmware need not link it)
 * embedded/ranges.c includes this header too, to record the costates of the backward sweep. */
#ifndef AUVMPC_CGMRES_INTERNAL_H
#define AUVMPC_CGMRES_INTERNAL_H

#include "auvmpc/cgmres.h"
#include "../core/core_internal.h"

/* Marks a solver that went through auvmpc_cgmres_init. */
#define CGMRES_MAGIC 0x43474d52u
#define NZ AUVMPC_CGMRES_NZ
/* Layout of the reduced state z = [psi - psi_d, u, v, r]. */
#define Z_E 0
#define Z_U 1
#define Z_V 2
#define Z_R 3

/* One evaluation context of the problem: what the sweeps read (the solver: model, settings,
 * scaling, solution), where they write (work), the reference they track, and how many sweep
 * pairs they ran. It is also the context of the condensed product handed to GMRES. The
 * solver is read only through it; the update and start-up paths change the solution between
 * evaluations through their own, non-const, pointer. */
typedef struct cgmres_eval {
    const auvmpc_cgmres *solver;
    auvmpc_cgmres_work *work;
    const auvmpc_cgmres_reference *reference;
    const auvmpc_real *previous; /* d_-1 of the rudder rate term: solution.last_inputs, or the
                                    continuation's time-shifted value */
    /* NULL: evaluations are exact and write work.points. Set (to work.points, holding the
       sweep of the base point G(U, z0, t)) for the difference quotients of the update: their
       sweeps expand tanh and atan to first order about it (model_kinetics_point_near) and
       leave work.points as it is. */
    const auvmpc_model_kinetics_point *expansion;
    /* The point (z0, t) of the condensed product, whose G(U, z0, t) is work.g_base (set by
       cgmres_eval_at before the product is handed to GMRES). */
    const auvmpc_real *operator_z0;
    auvmpc_real operator_time;
    int evaluations; /* sweep pairs (evaluations of G) run in this context */
} cgmres_eval;

static inline cgmres_eval cgmres_eval_make(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                           const auvmpc_cgmres_reference *reference)
{
    cgmres_eval ev;
    ev.solver = solver;
    ev.work = work;
    ev.reference = reference;
    ev.previous = solver->solution.last_inputs;
    ev.expansion = NULL;
    ev.operator_z0 = NULL;
    ev.operator_time = AUVMPC_R(0.0);
    ev.evaluations = 0;
    return ev;
}

/* The condensed product of @p ev at (z0, t): the caller has G(U, z0, t) in work.g_base. */
static inline void cgmres_eval_at(cgmres_eval *ev, const auvmpc_real z0[AUVMPC_CGMRES_NZ],
                                  auvmpc_real t)
{
    ev->operator_z0 = z0;
    ev->operator_time = t;
}

/* Number of unknowns of the condensed system, 3N. */
static inline int cgmres_dimension(const auvmpc_cgmres *s)
{
    return AUVMPC_NU * s->settings.horizon_steps;
}

static inline int cgmres_ready(const auvmpc_cgmres *s)
{
    return s != NULL && s->magic == CGMRES_MAGIC;
}

/* ---- cgmres_ocp.c -------------------------------------------------------------------------- */

/* The checks every call at (t, x, reference) makes: OK, or the status to return. */
auvmpc_status auvmpc_cgmres_ocp_check_call(const auvmpc_cgmres *s, auvmpc_real t,
                                           const auvmpc_real *x,
                                           const auvmpc_cgmres_reference *reference);

/* Horizon length T(t) (fixed, or growing from start-up). */
auvmpc_real auvmpc_cgmres_ocp_horizon(const auvmpc_cgmres *s, auvmpc_real t);

/* Raw inputs u_j = c_j + h_j uh_j of one stage. */
void auvmpc_cgmres_ocp_raw_inputs(const auvmpc_cgmres *s, const auvmpc_real *uh,
                                  auvmpc_real in[AUVMPC_NU]);

/* The reduced initial state z0 of the measured x (heading error wrapped once). */
void auvmpc_cgmres_ocp_reduced_state(const auvmpc_real x[AUVMPC_NX],
                                     const auvmpc_cgmres_reference *reference,
                                     auvmpc_real z0[NZ]);

/* Eq. 8, one stage: L_i = 1/2 [e' Q e + R_FT (F_T - F_Tn)^2 + R2 d2^2 + R4 d4^2
 * + sum_j R_rate,j ((d_j - prev_j) / dt_p)^2] - sum r_j w_j (without the factor dt) into *cost,
 * and its gradient (dL/dz, dL/du in raw units, dL/d(prev rudders)) into dl_dz, dl_du and
 * dl_dprev; any output may be NULL. @p prev holds the previous stage's raw inputs (the last
 * command applied, for the first stage). @p wh (normalised dummies) is read only for the
 * cost. */
void auvmpc_cgmres_ocp_stage(const auvmpc_cgmres *s, const auvmpc_cgmres_reference *reference,
                             const auvmpc_real z[NZ], const auvmpc_real in[AUVMPC_NU],
                             const auvmpc_real prev[AUVMPC_NU], const auvmpc_real *wh,
                             auvmpc_real *cost, auvmpc_real dl_dz[NZ],
                             auvmpc_real dl_du[AUVMPC_NU], auvmpc_real dl_dprev[2]);

/* Eq. 8, terminal term: phi = 1/2 e_N' S_f e_N into *cost and the terminal costate
 * lambda_N = dphi/dz into lambda; either may be NULL. */
void auvmpc_cgmres_ocp_terminal(const auvmpc_cgmres *s, const auvmpc_cgmres_reference *reference,
                                const auvmpc_real zn[NZ], auvmpc_real *cost,
                                auvmpc_real lambda[NZ]);

/* Explicit-Euler prediction of z over the horizon into work->z and work->points. */
void auvmpc_cgmres_ocp_forward_sweep(cgmres_eval *ev, const auvmpc_real *uh,
                                     const auvmpc_real z0[NZ], auvmpc_real dt);

/* G(U, z0, t) into g: one forward and one backward sweep (counted in ev->evaluations). */
void auvmpc_cgmres_ocp_evaluate(cgmres_eval *ev, const auvmpc_real *uh, const auvmpc_real z0[NZ],
                                auvmpc_real t, auvmpc_real *g);

/* The stationarity, dummy and constraint rows of entry k of F for the gradient entry g:
 * stationarity fu = G + 2 a mu~ uh, dummy row fw = 2 mu~ wh - 1, constraint (Eq. 9,
 * normalised) fc = uh^2 + wh^2 - 1. Inline: every row loop of the update calls it. */
static inline void auvmpc_cgmres_ocp_local_rows(const auvmpc_cgmres *s, int k, auvmpc_real g,
                                                auvmpc_real *fu, auvmpc_real *fw,
                                                auvmpc_real *fc)
{
    const int j = k % AUVMPC_NU;
    const auvmpc_real u = s->solution.u[k], w = s->solution.w[k], mu = s->solution.mu[k];
    *fu = g + AUVMPC_R(2.0) * s->scaling.barrier[j] * mu * u;
    *fw = AUVMPC_R(2.0) * mu * w - AUVMPC_R(1.0);
    *fc = u * u + w * w - AUVMPC_R(1.0);
}

/* ||F|| over all 9N rows for the gradient g. */
auvmpc_real auvmpc_cgmres_ocp_optimality_norm(const auvmpc_cgmres *s, const auvmpc_real *g);

/* The condensed system's right-hand side (work->rhs) and curvature (work->diag) at the base
 * point g_base. With @p g_shift NULL (Newton's system) the right-hand side is b. Otherwise
 * g_shift is G(U + h U'_0, z0 + h z0', t + h) and @p warm_start U'_0 (h = fd_step), and the
 * right-hand side is the initial residual b - A U'_0 of the continuation system, with the
 * time derivative and the product A U'_0 in one difference quotient (cgmres_ocp.c). Returns
 * ||F|| at the base point, from the rows the loop forms anyway (bit for bit
 * auvmpc_cgmres_ocp_optimality_norm of g_base: the update's residual without a pass of its
 * own). */
auvmpc_real auvmpc_cgmres_ocp_condensed_system(cgmres_eval *ev, auvmpc_real zeta,
                                               const auvmpc_real *g_base,
                                               const auvmpc_real *g_shift,
                                               const auvmpc_real *warm_start,
                                               auvmpc_real fd_step);

/* The condensed product (an auvmpc_gmres_operator; context: a cgmres_eval). */
void auvmpc_cgmres_ocp_condensed_product(void *context, const auvmpc_real *v, auvmpc_real *out);

/* Dummy and multiplier rates of entry k for an input rate (the closed forms of the condensed
 * system, cgmres_ocp.c): wdot = -(zeta Fc + 2 u udot) / (2 w),
 * mudot = -(zeta Fw + 2 mu wdot) / (2 w). The stationarity row is not needed. */
static inline void auvmpc_cgmres_ocp_dual_rates(const auvmpc_cgmres *s, int k, auvmpc_real zeta,
                                                auvmpc_real udot, auvmpc_real *wdot,
                                                auvmpc_real *mudot)
{
    const auvmpc_real u = s->solution.u[k], w = s->solution.w[k], mu = s->solution.mu[k];
    const auvmpc_real fw = AUVMPC_R(2.0) * mu * w - AUVMPC_R(1.0);
    const auvmpc_real fc = u * u + w * w - AUVMPC_R(1.0);
    *wdot = -(zeta * fc + AUVMPC_R(2.0) * u * udot) / (AUVMPC_R(2.0) * w);
    *mudot = -(zeta * fw + AUVMPC_R(2.0) * mu * *wdot) / (AUVMPC_R(2.0) * w);
}

/* ---- cgmres_start.c ---------------------------------------------------------------------- */

/* The command from the first step of the solution, clamped into the bounds; returns the
 * AUVMPC_CGMRES_SATURATED_* bits. */
int auvmpc_cgmres_first_command(const auvmpc_cgmres *s, auvmpc_real out[AUVMPC_NU]);

/* Every field of an output at its neutral value. */
void auvmpc_cgmres_clear_output(auvmpc_cgmres_output *out);

/* Dummy off the singular point w = 0 and multiplier from the dummy condition, for entry k. */
void auvmpc_cgmres_place_duals(auvmpc_cgmres *s, int k);

/* Recovery: a new start-up guess and Newton-GMRES at (z0, t); returns the final norm. The
 * evaluations are counted in ev (whose solver must be s and work &s->work). */
auvmpc_real auvmpc_cgmres_restart(auvmpc_cgmres *s, cgmres_eval *ev, const auvmpc_real z0[NZ],
                                  auvmpc_real t);

/* ---- cgmres_update.c ----------------------------------------------------------------------- */

/* The rudders' weights R_2, R_4 and their dummy penalties r_2, r_4 (of the weights in use), and the
 * barriers a_j = r_j h_j / s_j that carry the penalties into the rows, with the row scales s_j
 * of init (a change of variables, valid for any positive weight). For the autopilot's weights
 * for the speed flown (autopilot.rudder_weight_speed); the caller passes weights the settings'
 * rules accept (rudder >= 0, dummy > 0). */
void auvmpc_cgmres_set_rudder_weights(auvmpc_cgmres *s, const auvmpc_real rudder[2],
                                      const auvmpc_real dummy[2]);

/* auvmpc_cgmres_update past its argument checks, for the autopilot's every step. The caller
 * guarantees what auvmpc_cgmres_ocp_check_call and the update check: @p solver initialised
 * and started (has_solution), @p t and @p x finite, @p reference non-NULL with finite values
 * (AUVMPC_ISFINITE), @p output non-NULL. */
auvmpc_status auvmpc_cgmres_update_core(auvmpc_cgmres *solver, auvmpc_real t,
                                        const auvmpc_real x[AUVMPC_NX],
                                        const auvmpc_cgmres_reference *reference,
                                        auvmpc_cgmres_output *output);

#endif /* AUVMPC_CGMRES_INTERNAL_H */
