/* Inspection for tests and tuning: the solution in raw units (get/set), and the optimality
 * function, the objective and the condensed product at a point. No real-time function lives
 * here, so a firmware image that never calls these links none of this file. The evaluations
 * read the solver and run their sweeps in a caller-provided work (cgmres.h). */
#include <math.h>
#include <stddef.h>

#include "cgmres_internal.h"

auvmpc_status auvmpc_cgmres_get_solution(const auvmpc_cgmres *solver, auvmpc_real *inputs,
                                         auvmpc_real *dummies, auvmpc_real *multipliers)
{
    int k;
    if (!cgmres_ready(solver)) {
        return solver == NULL ? AUVMPC_STATUS_INVALID_ARGUMENT : AUVMPC_STATUS_NOT_INITIALIZED;
    }
    for (k = 0; k < cgmres_dimension(solver); ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real h = solver->scaling.half_range[j];
        if (inputs != NULL) {
            inputs[k] = solver->scaling.centre[j] + h * solver->solution.u[k];
        }
        if (dummies != NULL) {
            dummies[k] = h * solver->solution.w[k];
        }
        if (multipliers != NULL) {
            multipliers[k] = solver->weights.dummy[j] * solver->solution.mu[k] / h;
        }
    }
    return AUVMPC_STATUS_OK;
}

/* OUT_OF_DOMAIN unless entry k of a raw solution can be normalised to finite values inside
 * the domain the updates keep (|uh| < 1, w > 0, mu >= 0). */
static auvmpc_status check_entry(const auvmpc_cgmres *solver, int k, const auvmpc_real *inputs,
                                 const auvmpc_real *dummies, const auvmpc_real *multipliers)
{
    const int j = k % AUVMPC_NU;
    const auvmpc_real h = solver->scaling.half_range[j];
    const auvmpc_real uh = (inputs[k] - solver->scaling.centre[j]) / h;
    if (!(uh > AUVMPC_R(-1.0) && uh < AUVMPC_R(1.0)) ||
        (dummies != NULL && !(dummies[k] > AUVMPC_R(0.0))) ||
        (multipliers != NULL && multipliers[k] < AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* The normalised dummy and multiplier must be finite too: a subnormal dummy would give the
     * multiplier 1 / (2 w) = inf. (Multipliers are >= 0, as every update keeps them.) */
    if (dummies != NULL) {
        const auvmpc_real w = dummies[k] / h;
        if (!(w > AUVMPC_R(0.0)) || !AUVMPC_ISFINITE(AUVMPC_R(1.0) / (AUVMPC_R(2.0) * w))) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    if (multipliers != NULL &&
        !AUVMPC_ISFINITE(multipliers[k] * h / solver->weights.dummy[j])) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_set_solution(auvmpc_cgmres *solver, const auvmpc_real *inputs,
                                         const auvmpc_real *dummies,
                                         const auvmpc_real *multipliers)
{
    auvmpc_cgmres_solution *x;
    int k, n;
    if (!cgmres_ready(solver) || inputs == NULL) {
        return solver != NULL && !cgmres_ready(solver) ? AUVMPC_STATUS_NOT_INITIALIZED
                                                       : AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    n = cgmres_dimension(solver);
    if (!auvmpc_all_finite(inputs, n) || (dummies != NULL && !auvmpc_all_finite(dummies, n)) ||
        (multipliers != NULL && !auvmpc_all_finite(multipliers, n))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (k = 0; k < n; ++k) {
        const auvmpc_status st = check_entry(solver, k, inputs, dummies, multipliers);
        if (st != AUVMPC_STATUS_OK) {
            return st;
        }
    }
    x = &solver->solution;
    for (k = 0; k < n; ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real h = solver->scaling.half_range[j];
        x->u[k] = (inputs[k] - solver->scaling.centre[j]) / h;
        x->u_rate[k] = AUVMPC_R(0.0);
        x->has_solution = 1;
        auvmpc_cgmres_place_duals(solver, k);
        if (dummies != NULL) {
            x->w[k] = dummies[k] / h;
            x->mu[k] = AUVMPC_R(1.0) / (AUVMPC_R(2.0) * x->w[k]);
        }
        if (multipliers != NULL) {
            x->mu[k] = multipliers[k] * h / solver->weights.dummy[j];
        }
    }
    return AUVMPC_STATUS_OK;
}

/* The checks of the three evaluations below: the call's and the work's. */
static auvmpc_status check_inspection(const auvmpc_cgmres *solver,
                                      const auvmpc_cgmres_work *work, auvmpc_real t,
                                      const auvmpc_real *x,
                                      const auvmpc_cgmres_reference *reference)
{
    const auvmpc_status status = auvmpc_cgmres_ocp_check_call(solver, t, x, reference);
    if (status == AUVMPC_STATUS_OK && work == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return status;
}

auvmpc_status auvmpc_cgmres_optimality(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                       auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                       const auvmpc_cgmres_reference *reference,
                                       auvmpc_real *values, auvmpc_real *norm)
{
    const auvmpc_status status = check_inspection(solver, work, t, x, reference);
    auvmpc_real z0[NZ], total;
    cgmres_eval ev;
    int k;
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    ev = cgmres_eval_make(solver, work, reference);
    auvmpc_cgmres_ocp_reduced_state(x, reference, z0);
    auvmpc_cgmres_ocp_evaluate(&ev, solver->solution.u, z0, t, work->g_base);
    /* Every row is at most the norm: a finite norm means finite values. */
    total = auvmpc_cgmres_ocp_optimality_norm(solver, work->g_base);
    if (!AUVMPC_ISFINITE(total)) {
        return AUVMPC_STATUS_NON_FINITE; /* values and norm untouched */
    }
    for (k = 0; k < cgmres_dimension(solver) && values != NULL; ++k) {
        const int i = k / AUVMPC_NU, j = k % AUVMPC_NU;
        auvmpc_real *row = &values[3 * AUVMPC_NU * i];
        auvmpc_cgmres_ocp_local_rows(solver, k, work->g_base[k], &row[j], &row[AUVMPC_NU + j],
                                     &row[2 * AUVMPC_NU + j]);
    }
    if (norm != NULL) {
        *norm = total;
    }
    return AUVMPC_STATUS_OK;
}

/* J of Eq. 8: sum_i dt L_i + phi(z_N), with the stage and terminal terms of the backward
 * sweep (cgmres_ocp.c) along the forward sweep of the current solution; L_i includes the
 * rudder rate term against the previous stage (the last command applied, for the first). */
auvmpc_status auvmpc_cgmres_cost(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                 auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                 const auvmpc_cgmres_reference *reference, auvmpc_real *cost)
{
    const auvmpc_status status = check_inspection(solver, work, t, x, reference);
    auvmpc_real z0[NZ], prev[AUVMPC_NU], dt, terminal, sum = AUVMPC_R(0.0);
    cgmres_eval ev;
    int i, n;
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (cost == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    n = solver->settings.horizon_steps;
    ev = cgmres_eval_make(solver, work, reference);
    auvmpc_cgmres_ocp_reduced_state(x, reference, z0);
    dt = auvmpc_cgmres_ocp_horizon(solver, t) / (auvmpc_real)n;
    auvmpc_cgmres_ocp_forward_sweep(&ev, solver->solution.u, z0, dt);
    for (i = 0; i < AUVMPC_NU; ++i) {
        prev[i] = solver->solution.last_inputs[i]; /* the first stage's rate term */
    }
    for (i = 0; i < n; ++i) {
        const int k = AUVMPC_NU * i;
        auvmpc_real in[AUVMPC_NU], l;
        int j;
        auvmpc_cgmres_ocp_raw_inputs(solver, &solver->solution.u[k], in);
        auvmpc_cgmres_ocp_stage(solver, reference, &work->z[i * NZ], in, prev,
                                &solver->solution.w[k], &l, NULL, NULL, NULL);
        sum += l * dt;
        for (j = 0; j < AUVMPC_NU; ++j) {
            prev[j] = in[j];
        }
    }
    auvmpc_cgmres_ocp_terminal(solver, reference, &work->z[n * NZ], &terminal, NULL);
    sum += terminal;
    if (!AUVMPC_ISFINITE(sum)) {
        return AUVMPC_STATUS_NON_FINITE; /* *cost untouched, as on every error */
    }
    *cost = sum;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_cgmres_product(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                    auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                    const auvmpc_cgmres_reference *reference,
                                    const auvmpc_real *v, auvmpc_real *out)
{
    const auvmpc_status status = check_inspection(solver, work, t, x, reference);
    auvmpc_real z0[NZ];
    cgmres_eval ev;
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (v == NULL || out == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!auvmpc_all_finite(v, cgmres_dimension(solver))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    ev = cgmres_eval_make(solver, work, reference);
    auvmpc_cgmres_ocp_reduced_state(x, reference, z0);
    auvmpc_cgmres_ocp_evaluate(&ev, solver->solution.u, z0, t, work->g_base);
    (void)auvmpc_cgmres_ocp_condensed_system(&ev, AUVMPC_R(1.0), work->g_base, NULL, NULL,
                                             AUVMPC_FD_STEP);
    cgmres_eval_at(&ev, z0, t);
    auvmpc_cgmres_ocp_condensed_product(&ev, v, out);
    return AUVMPC_STATUS_OK;
}
