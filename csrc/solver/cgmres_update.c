/* The real-time path: one continuation update per control period (auvmpc_cgmres_update). It
 * solves the condensed continuation system for the input rates, advances the solution by a
 * step shortened by the fraction-to-the-boundary rule, and re-initialises by Newton
 * (cgmres_start.c) when the residual says the iteration has diverged. */
#include <math.h>
#include <stddef.h>

#include "cgmres_internal.h"
#include "gmres_internal.h"
#include "../model/model_kernels.h"

/* Floor of the normalised dummy after a step: the dummy's optimum 2 mt w = 1 keeps it away from
 * zero, and this only catches a step that would cross it (the constraint is singular at 0). */
#define DUMMY_FLOOR AUVMPC_R(1.0e-3)
/* A residual this many times divergence_residual triggers re-initialisation at once. */
#define AUVMPC_DIVERGENCE_FACTOR AUVMPC_R(100.0)

/* Rate of the reduced state under the command being applied (the controller's model), at
 * the kinetics point of the base point's first stage: the base sweep filled work.points[0] at
 * (z0, the first stage's inputs) already. */
static void reduced_rate(const auvmpc_cgmres *s, const auvmpc_real z0[NZ], auvmpc_real zdot[NZ])
{
    auvmpc_real in[AUVMPC_NU];
    auvmpc_cgmres_ocp_raw_inputs(s, s->solution.u, in);
    model_kinetics_at(&s->model, &s->work.points[0], in, &zdot[Z_U]);
    zdot[Z_E] = z0[Z_R];
}

/* G(U + h U'_0, z0 + h z0', t + h) into work.g_shift: the time derivative and the warm start's
 * product in one difference quotient (auvmpc_cgmres_ocp_condensed_system), expanded about the
 * base point's sweep like every quotient of the update. The previous command of the rudder
 * rate term moves along its own rate: the next update's d_-1 is the @p command returned now,
 * so it moves at (command - last_inputs) / sampling_time. Out of line: the shifted point stays
 * off the stack during the linear solve. */
static AUVMPC_NOINLINE void shifted_evaluation(const auvmpc_cgmres *s, cgmres_eval *ev,
                                               const auvmpc_real z0[NZ], auvmpc_real t,
                                               auvmpc_real h,
                                               const auvmpc_real command[AUVMPC_NU])
{
    auvmpc_cgmres_work *wk = ev->work;
    const auvmpc_real *last = s->solution.last_inputs;
    const auvmpc_real move = h / s->settings.sampling_time;
    auvmpc_real zdot[NZ], z_shift[NZ], previous[AUVMPC_NU];
    int k;
    reduced_rate(s, z0, zdot);
    for (k = 0; k < NZ; ++k) {
        z_shift[k] = z0[k] + h * zdot[k];
    }
    for (k = 0; k < AUVMPC_NU; ++k) {
        previous[k] = last[k] + move * (command[k] - last[k]);
    }
    for (k = 0; k < cgmres_dimension(s); ++k) {
        wk->u_probe[k] = s->solution.u[k] + h * s->solution.u_rate[k];
    }
    ev->previous = previous;
    ev->expansion = wk->points;
    auvmpc_cgmres_ocp_evaluate(ev, wk->u_probe, z_shift, t + h, wk->g_shift);
    ev->expansion = NULL;
    ev->previous = last;
}

/* The continuation system at the base point, whose G is work.g_base: the shifted evaluation
 * and the condensed system (work.rhs, work.diag); returns ||F|| at the base point, which the
 * condensed system's loop forms on the way (the update's health check needs it before the
 * linear solve, and an unhealthy update has spent one evaluation for nothing: rare, and the
 * recovery that follows costs far more). */
static auvmpc_real continuation_system(auvmpc_cgmres *s, cgmres_eval *ev,
                                       const auvmpc_real z0[NZ], auvmpc_real t,
                                       const auvmpc_real command[AUVMPC_NU])
{
    auvmpc_cgmres_work *wk = &s->work;
    const auvmpc_real h = AUVMPC_FD_STEP;
    shifted_evaluation(s, ev, z0, t, h, command);
    return auvmpc_cgmres_ocp_condensed_system(ev, s->settings.zeta, wk->g_base, wk->g_shift,
                                              s->solution.u_rate, h);
}

/* Solves the continuation system (continuation_system) for the input rates from the last
 * ones; returns the GMRES status. GMRES solves for the correction d = U' - U'_0 from zero, so
 * that it needs no product for the initial residual (the shifted evaluation holds it); d is
 * kept in g_shift, free once the right-hand side is formed. The products are taken at the
 * base point (z0, t). */
static auvmpc_status continuation_direction(auvmpc_cgmres *s, cgmres_eval *ev,
                                            const auvmpc_real z0[NZ], auvmpc_real t,
                                            auvmpc_gmres_report *rep)
{
    auvmpc_cgmres_work *wk = &s->work;
    const int n = cgmres_dimension(s);
    auvmpc_real *correction = wk->g_shift;
    auvmpc_status status;
    cgmres_eval_at(ev, z0, t);
    ev->expansion = wk->points;
    /* the solver's settings were validated at init: kmax and the tolerance in range */
    status = auvmpc_gmres_solve_core(&wk->gmres, n, auvmpc_cgmres_ocp_condensed_product, ev,
                                     wk->rhs, correction, s->settings.kmax,
                                     s->settings.gmres_tolerance, rep, NULL, 1);
    ev->expansion = NULL;
    if (status == AUVMPC_STATUS_OK) {
        int k;
        for (k = 0; k < n; ++k) {
            s->solution.u_rate[k] += correction[k];
        }
    }
    return status;
}

/* The step fraction @p alpha, lowered if need be so that @p value + alpha @p change stays
 * above half of @p value; over every dummy and multiplier, the largest fraction in (0, 1]
 * that keeps each above half its value: the interior-point "fraction to the boundary" rule.
 * A full Euler step with zeta dt = 1 is a Newton step of the linearised system; after a large
 * reference jump (a nominal thrust moving off its bound, where the dummy is small) it can
 * cross w = 0, where the constraint is singular, and the iteration blows up. */
static auvmpc_real step_fraction(auvmpc_real alpha, auvmpc_real value, auvmpc_real change)
{
    if (change < AUVMPC_R(0.0) && value + change < AUVMPC_R(0.5) * value) {
        const auvmpc_real a = AUVMPC_R(0.5) * value / -change;
        return a < alpha ? a : alpha;
    }
    return alpha;
}

/* Advances the solution by one sampling period along the rates, shortened by step_fraction();
 * refuses (returns 0 and changes nothing) if any new value would not be finite. */
static int advance_solution(auvmpc_cgmres *s)
{
    auvmpc_cgmres_solution *x = &s->solution;
    const auvmpc_real dt = s->settings.sampling_time;
    const auvmpc_real zeta = s->settings.zeta;
    const int n = cgmres_dimension(s);
    /* dt wdot and dt mudot, in g_probe and rhs: free once the rates are solved (see
     * auvmpc_cgmres_work) */
    auvmpc_real *w_step = s->work.g_probe, *mu_step = s->work.rhs;
    auvmpc_real alpha = AUVMPC_R(1.0);
    int k, finite = 1;
    for (k = 0; k < n; ++k) {
        auvmpc_real wdot, mudot;
        auvmpc_cgmres_ocp_dual_rates(s, k, zeta, x->u_rate[k], &wdot, &mudot);
        w_step[k] = dt * wdot;
        mu_step[k] = dt * mudot;
        /* one pass: the three checks of auvmpc_all_finite, fused */
        finite &= AUVMPC_ISFINITE(w_step[k]) & AUVMPC_ISFINITE(mu_step[k]) &
                  AUVMPC_ISFINITE(x->u_rate[k]);
    }
    if (!finite) {
        return 0;
    }
    /* the step fraction over dummies and multipliers in one pass (a minimum: any order); a
     * loop of its own, so that the one above has no branches (vectorised on hosts) */
    for (k = 0; k < n; ++k) {
        alpha = step_fraction(alpha, x->w[k], w_step[k]);
        alpha = step_fraction(alpha, x->mu[k], mu_step[k]);
    }
    for (k = 0; k < n; ++k) {
        const auvmpc_real w = x->w[k] + alpha * w_step[k];
        const auvmpc_real mu = x->mu[k] + alpha * mu_step[k];
        x->u[k] += alpha * dt * x->u_rate[k];
        x->w[k] = w > DUMMY_FLOOR ? w : DUMMY_FLOOR;
        x->mu[k] = mu > AUVMPC_R(0.0) ? mu : AUVMPC_R(0.0);
    }
    s->info.last_step_fraction = alpha;
    return 1;
}

/* The residual the update leaves, to first order: dF/dt = -zeta F + r with r the GMRES
 * residual, so one Euler period leaves at most |1 - zeta dt| ||F|| + dt ||r|| (triangle
 * inequality). Evaluating F again would cost one more sweep pair per update (a sixth of the
 * update at kmax = 3); the exact value at the measured state is the next update's
 * residual_before. */
static auvmpc_real predicted_residual(const auvmpc_cgmres *s, auvmpc_real before,
                                      auvmpc_real gmres_residual)
{
    const auvmpc_real dt = s->settings.sampling_time;
    return AUVMPC_FABS(AUVMPC_R(1.0) - s->settings.zeta * dt) * before + dt * gmres_residual;
}

/* Diverged: re-initialise by Newton at the measured state. */
static auvmpc_status recover(auvmpc_cgmres *s, cgmres_eval *ev, const auvmpc_real z0[NZ],
                             auvmpc_real t, auvmpc_cgmres_output *out)
{
    const auvmpc_real norm = auvmpc_cgmres_restart(s, ev, z0, t);
    int j;
    s->info.bad_updates = 0;
    if (AUVMPC_ISFINITE(norm) && norm < s->settings.divergence_residual) {
        out->saturated = auvmpc_cgmres_first_command(s, out->inputs);
        out->residual_after = norm;
        return AUVMPC_STATUS_RECOVERED;
    }
    for (j = 0; j < AUVMPC_NU; ++j) {
        out->inputs[j] = s->solution.last_inputs[j];
    }
    out->residual_after = AUVMPC_ISFINITE(norm) ? norm : AUVMPC_BIG;
    return AUVMPC_STATUS_DIVERGED;
}

void auvmpc_cgmres_set_rudder_weights(auvmpc_cgmres *s, const auvmpc_real rudder[2],
                                      const auvmpc_real dummy[2])
{
    int j;
    for (j = 0; j < 2; ++j) {
        const int input = j + 1; /* the inputs are [F_T, d2, d4] */
        s->weights.rudder[j] = rudder[j];
        s->weights.dummy[input] = dummy[j];
        s->scaling.barrier[input] =
            dummy[j] * s->scaling.half_range[input] * s->scaling.row_scale[input];
    }
}

auvmpc_status auvmpc_cgmres_update(auvmpc_cgmres *solver, auvmpc_real t,
                                   const auvmpc_real x[AUVMPC_NX],
                                   const auvmpc_cgmres_reference *reference,
                                   auvmpc_cgmres_output *output)
{
    const auvmpc_status status = auvmpc_cgmres_ocp_check_call(solver, t, x, reference);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (!solver->solution.has_solution) {
        return AUVMPC_STATUS_NOT_INITIALIZED; /* set up, but neither started nor set */
    }
    if (output == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return auvmpc_cgmres_update_core(solver, t, x, reference, output);
}

/* The continuation update up to its health check: the command, the residual, and when healthy
 * the rates solved and the solution advanced, with the status in @p status; 0 when the update
 * must recover. @p out->f_evaluations counts its evaluations. Out of line, as recover_update:
 * the two frames are never on the stack together (the recovery's Newton-GMRES is the deepest
 * chain of a step). */
static AUVMPC_NOINLINE int continue_update(auvmpc_cgmres *solver, auvmpc_real t,
                                           const auvmpc_real x[AUVMPC_NX],
                                           const auvmpc_cgmres_reference *reference,
                                           auvmpc_cgmres_output *out, auvmpc_status *status)
{
    auvmpc_gmres_report rep;
    auvmpc_real z0[NZ];
    cgmres_eval ev;
    int healthy;
    ev = cgmres_eval_make(solver, &solver->work, reference);
    auvmpc_cgmres_ocp_reduced_state(x, reference, z0);
    auvmpc_cgmres_ocp_evaluate(&ev, solver->solution.u, z0, t, solver->work.g_base);
    out->saturated = auvmpc_cgmres_first_command(solver, out->inputs);
    out->residual_before = continuation_system(solver, &ev, z0, t, out->inputs);
    /* A residual far above the threshold is a divergence now, not after divergence_updates. */
    healthy = AUVMPC_ISFINITE(out->residual_before) &&
              out->residual_before <
                  solver->settings.divergence_residual * AUVMPC_DIVERGENCE_FACTOR;
    if (!AUVMPC_ISFINITE(out->residual_before)) {
        out->residual_before = AUVMPC_BIG; /* reported, never returned as NaN or inf */
    }
    if (healthy) {
        healthy = continuation_direction(solver, &ev, z0, t, &rep) ==
                      AUVMPC_STATUS_OK &&
                  advance_solution(solver);
    }
    if (healthy) {
        out->gmres_residual = rep.residual;
        out->gmres_iterations = rep.iterations;
        out->step_fraction = solver->info.last_step_fraction;
        out->residual_after = predicted_residual(solver, out->residual_before, rep.residual);
        solver->info.bad_updates = out->residual_before > solver->settings.divergence_residual
                                       ? solver->info.bad_updates + 1
                                       : 0;
        healthy = AUVMPC_ISFINITE(out->residual_after) &&
                  solver->info.bad_updates < solver->settings.divergence_updates;
        *status = out->saturated != 0 ? AUVMPC_STATUS_SATURATED : AUVMPC_STATUS_OK;
    }
    out->f_evaluations = ev.evaluations;
    return healthy;
}

/* Diverged: re-initialise by Newton at the measured state, in an evaluation context of its own
 * (the update's context holds nothing the recovery reads: Newton sets its product's point). */
static AUVMPC_NOINLINE auvmpc_status recover_update(auvmpc_cgmres *solver, auvmpc_real t,
                                                    const auvmpc_real x[AUVMPC_NX],
                                                    const auvmpc_cgmres_reference *reference,
                                                    auvmpc_cgmres_output *out)
{
    auvmpc_real z0[NZ];
    cgmres_eval ev = cgmres_eval_make(solver, &solver->work, reference);
    auvmpc_status status;
    auvmpc_cgmres_ocp_reduced_state(x, reference, z0);
    status = recover(solver, &ev, z0, t, out);
    out->f_evaluations += ev.evaluations;
    return status;
}

/* Preconditions: cgmres_internal.h. */
auvmpc_status auvmpc_cgmres_update_core(auvmpc_cgmres *solver, auvmpc_real t,
                                        const auvmpc_real x[AUVMPC_NX],
                                        const auvmpc_cgmres_reference *reference,
                                        auvmpc_cgmres_output *output)
{
    /* Past the argument checks every path writes the output, so it is filled in place. */
    auvmpc_cgmres_output *out = output;
    auvmpc_status status = AUVMPC_STATUS_OK;
    int j;
    auvmpc_cgmres_clear_output(out);
    if (!continue_update(solver, t, x, reference, out, &status)) {
        status = recover_update(solver, t, x, reference, out);
    }
    for (j = 0; j < AUVMPC_NU; ++j) {
        solver->solution.last_inputs[j] = out->inputs[j];
    }
    solver->info.f_evaluations += out->f_evaluations;
    out->status = (int)status;
    return status;
}
