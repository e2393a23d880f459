/* The optimal control problem of cgmres.h (Eqs. 8, 9) and its evaluation: the reduced state,
 * the stage and terminal terms of the objective, the forward and backward sweeps, the local
 * rows of the optimality function F, its norm, and the condensed linear system and product
 * that the update and the Newton solver hand to GMRES. Everything here reads the solver and
 * writes only the work of its evaluation context. */
#include <math.h>
#include <stddef.h>

#include "cgmres_internal.h"
#include "../model/model_kernels.h"

static int reference_ok(const auvmpc_cgmres_reference *r)
{
    return r != NULL && AUVMPC_ISFINITE(r->surge_speed) && AUVMPC_ISFINITE(r->heading) &&
           AUVMPC_ISFINITE(r->thrust);
}

auvmpc_status auvmpc_cgmres_ocp_check_call(const auvmpc_cgmres *s, auvmpc_real t,
                                           const auvmpc_real *x,
                                           const auvmpc_cgmres_reference *reference)
{
    if (!cgmres_ready(s) || x == NULL || reference == NULL) {
        return s != NULL && !cgmres_ready(s) ? AUVMPC_STATUS_NOT_INITIALIZED
                                             : AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(t) || !auvmpc_all_finite(x, AUVMPC_NX) || !reference_ok(reference)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_real auvmpc_cgmres_ocp_horizon(const auvmpc_cgmres *s, auvmpc_real t)
{
    const auvmpc_real alpha = s->settings.horizon_growth;
    if (alpha > AUVMPC_R(0.0)) {
        const auvmpc_real age = t > s->info.t0 ? t - s->info.t0 : AUVMPC_R(0.0);
        return s->settings.horizon * (AUVMPC_R(1.0) - AUVMPC_EXP(-alpha * age));
    }
    return s->settings.horizon;
}

void auvmpc_cgmres_ocp_raw_inputs(const auvmpc_cgmres *s, const auvmpc_real *uh,
                                  auvmpc_real in[AUVMPC_NU])
{
    int j;
    for (j = 0; j < AUVMPC_NU; ++j) {
        in[j] = s->scaling.centre[j] + s->scaling.half_range[j] * uh[j];
    }
}

/* The heading error is wrapped once here, so the prediction is smooth and a reference across
 * +-180 deg is reached the short way. */
void auvmpc_cgmres_ocp_reduced_state(const auvmpc_real x[AUVMPC_NX],
                                     const auvmpc_cgmres_reference *reference,
                                     auvmpc_real z0[NZ])
{
    z0[Z_E] = auvmpc_wrap_pi_smooth(x[AUVMPC_PSI] - reference->heading);
    z0[Z_U] = x[AUVMPC_U];
    z0[Z_V] = x[AUVMPC_V];
    z0[Z_R] = x[AUVMPC_R];
}

/* ---- the objective (Eq. 8) ----------------------------------------------------------------- */

/* Eq. 8, stage term L_i with e = [u - u_d, v, psi - psi_d], and the rudder rate term
 * 1/2 R_rate,j ((d_j,i - d_j,i-1) / dt_p)^2 = 1/2 rate_gain_j (d_j,i - d_j,i-1)^2 against the
 * previous stage's rudders @p prev (the last command applied, for the first stage). The dummy
 * penalties -r_j w_j stand outside the factor 1/2 (Ohtsuka's form; see cgmres.h). Their
 * derivative -r_j is not returned: in normalised units it is the constant of the dummy row
 * 2 mt wh - 1 (local_rows). The stage cost does not depend on r, so dl_dz[Z_R] = 0. The rate
 * term's derivative with respect to @p prev is -rate, returned in dl_dprev (the rudders only;
 * the thrust has no rate term): the backward sweep adds it to the previous stage's gradient. */
void auvmpc_cgmres_ocp_stage(const auvmpc_cgmres *s, const auvmpc_cgmres_reference *reference,
                             const auvmpc_real z[NZ], const auvmpc_real in[AUVMPC_NU],
                             const auvmpc_real prev[AUVMPC_NU], const auvmpc_real *wh,
                             auvmpc_real *cost, auvmpc_real dl_dz[NZ],
                             auvmpc_real dl_du[AUVMPC_NU], auvmpc_real dl_dprev[2])
{
    const auvmpc_cgmres_weights *wt = &s->weights;
    const auvmpc_real *q = wt->stage;
    const auvmpc_real *kr = s->scaling.rate_gain;
    const auvmpc_real du = z[Z_U] - reference->surge_speed;
    const auvmpc_real dft = in[AUVMPC_FT] - reference->thrust;
    const auvmpc_real step2 = in[AUVMPC_D2] - prev[AUVMPC_D2];
    const auvmpc_real step4 = in[AUVMPC_D4] - prev[AUVMPC_D4];
    const auvmpc_real rate2 = kr[0] * step2, rate4 = kr[1] * step4;
    if (cost != NULL) {
        auvmpc_real l = AUVMPC_R(0.5) * (q[0] * du * du + q[1] * z[Z_V] * z[Z_V] +
                                         q[2] * z[Z_E] * z[Z_E]);
        int j;
        l += AUVMPC_R(0.5) * (wt->thrust * dft * dft +
                              wt->rudder[0] * in[AUVMPC_D2] * in[AUVMPC_D2] +
                              wt->rudder[1] * in[AUVMPC_D4] * in[AUVMPC_D4]);
        l += AUVMPC_R(0.5) * (rate2 * step2 + rate4 * step4);
        for (j = 0; j < AUVMPC_NU; ++j) {
            l -= wt->dummy[j] * s->scaling.half_range[j] * wh[j];
        }
        *cost = l;
    }
    if (dl_dz != NULL) {
        dl_dz[Z_E] = q[2] * z[Z_E];
        dl_dz[Z_U] = q[0] * du;
        dl_dz[Z_V] = q[1] * z[Z_V];
        dl_dz[Z_R] = AUVMPC_R(0.0);
    }
    if (dl_du != NULL) {
        dl_du[0] = wt->thrust * dft;
        dl_du[1] = wt->rudder[0] * in[AUVMPC_D2] + rate2;
        dl_du[2] = wt->rudder[1] * in[AUVMPC_D4] + rate4;
    }
    if (dl_dprev != NULL) {
        dl_dprev[0] = -rate2;
        dl_dprev[1] = -rate4;
    }
}

/* Eq. 8, terminal term phi(z_N) = 1/2 e_N' S_f e_N, and the terminal condition of the costate
 * equation, lambda_N = dphi/dz (the backward sweep starts from it). */
void auvmpc_cgmres_ocp_terminal(const auvmpc_cgmres *s, const auvmpc_cgmres_reference *reference,
                                const auvmpc_real zn[NZ], auvmpc_real *cost,
                                auvmpc_real lambda[NZ])
{
    const auvmpc_real *sf = s->weights.terminal;
    const auvmpc_real du = zn[Z_U] - reference->surge_speed;
    if (cost != NULL) {
        *cost = AUVMPC_R(0.5) * (sf[0] * du * du + sf[1] * zn[Z_V] * zn[Z_V] +
                                 sf[2] * zn[Z_E] * zn[Z_E]);
    }
    if (lambda != NULL) {
        lambda[Z_E] = sf[2] * zn[Z_E];
        lambda[Z_U] = sf[0] * du;
        lambda[Z_V] = sf[1] * zn[Z_V];
        lambda[Z_R] = AUVMPC_R(0.0);
    }
}

/* ---- the sweeps: G = normalised gradient of H without the constraint term ------------------ */

/* Explicit-Euler prediction. An exact evaluation fills work.points; the evaluation of a
 * difference quotient (ev->expansion set) expands each stage's kinetics point about the base
 * point's instead (model_kinetics_point_near), leaves work.points as it is, and puts
 * the expanded factors [tanh(10 u), U_f, beta_f] of stage i in factors[3i..3i+2]: the
 * evaluation's output g, whose stage-i entries the backward sweep writes only after it has
 * read them back (stage_point), so they need no RAM of their own. One loop for both, so
 * that the force terms are compiled once. */
static void predict(cgmres_eval *ev, const auvmpc_real *uh, const auvmpc_real z0[NZ],
                    auvmpc_real dt, auvmpc_real *factors)
{
    const auvmpc_cgmres *s = ev->solver;
    auvmpc_cgmres_work *wk = ev->work;
    const int n = s->settings.horizon_steps;
    int i, k;
    for (k = 0; k < NZ; ++k) {
        wk->z[k] = z0[k];
    }
    for (i = 0; i < n; ++i) {
        const auvmpc_real *zi = &wk->z[i * NZ];
        auvmpc_real *znext = &wk->z[(i + 1) * NZ];
        auvmpc_real in[AUVMPC_NU], nu_dot[3];
        auvmpc_model_kinetics_point expanded, *pt = &wk->points[i];
        auvmpc_cgmres_ocp_raw_inputs(s, &uh[AUVMPC_NU * i], in);
        if (ev->expansion != NULL) {
            pt = &expanded;
            model_kinetics_point_near(&ev->expansion[i], &zi[Z_U], in, pt);
            factors[AUVMPC_NU * i] = pt->tanh10u;
            factors[AUVMPC_NU * i + 1] = pt->uf;
            factors[AUVMPC_NU * i + 2] = pt->beta_f;
        } else {
            model_fill_point(&zi[Z_U], in, pt);
        }
        model_kinetics_at(&s->model, pt, in, nu_dot);
        znext[Z_E] = zi[Z_E] + dt * zi[Z_R];
        znext[Z_U] = zi[Z_U] + dt * nu_dot[0];
        znext[Z_V] = zi[Z_V] + dt * nu_dot[1];
        znext[Z_R] = zi[Z_R] + dt * nu_dot[2];
    }
}

void auvmpc_cgmres_ocp_forward_sweep(cgmres_eval *ev, const auvmpc_real *uh,
                                     const auvmpc_real z0[NZ], auvmpc_real dt)
{
    const auvmpc_model_kinetics_point *expansion = ev->expansion;
    ev->expansion = NULL; /* exact: work.points filled */
    predict(ev, uh, z0, dt, NULL);
    ev->expansion = expansion;
}

/* Stage i's kinetics point for the backward sweep: work.points[i] of an exact evaluation, or
 * for a difference quotient the point predict() expanded, rebuilt from z, the
 * inputs and the factors it left in g (U_f^2 as model_kinetics_point_near computes it,
 * bit for bit). */
static const auvmpc_model_kinetics_point *stage_point(const cgmres_eval *ev, int i,
                                                      const auvmpc_real nu[3],
                                                      const auvmpc_real in[AUVMPC_NU],
                                                      const auvmpc_real *g,
                                                      auvmpc_model_kinetics_point *scratch)
{
    if (ev->expansion == NULL) {
        return &ev->work->points[i];
    }
    scratch->nu[0] = nu[0];
    scratch->nu[1] = nu[1];
    scratch->nu[2] = nu[2];
    scratch->tanh10u = g[AUVMPC_NU * i];
    scratch->uf2 = nu[0] * nu[0] + nu[1] * nu[1];
    scratch->uf = g[AUVMPC_NU * i + 1];
    scratch->beta_f = g[AUVMPC_NU * i + 2];
    scratch->rudder_diff = in[AUVMPC_D2] - in[AUVMPC_D4];
    return scratch;
}

/* Costates backward from lambda_N (Eq. 8's terminal term): lambda_i = lambda_{i+1} +
 * dt dH/dz, H = L_i + lambda' f; the input gradient dH/du of each stage, scaled, into g. The
 * rudder rate term of stage i + 1 depends on the rudders of stage i too: its derivative
 * (next_rate, from the stage computed just before) joins stage i's gradient, and the first
 * stage's previous rudders are the last command applied (ev->previous: solution.last_inputs,
 * or its time-shifted value at the continuation's shifted point). The costates
 * do not change: the rate term depends on no state. Stage i's raw inputs are the previous
 * inputs of stage i + 1, computed there and carried down.
 * Out of line, so that its locals are not in auvmpc_cgmres_ocp_evaluate's frame while the
 * forward sweep runs (the deepest call chain of a step). */
static AUVMPC_NOINLINE void backward_sweep(cgmres_eval *ev, const auvmpc_real *uh, auvmpc_real dt,
                           auvmpc_real *g)
{
    const auvmpc_cgmres *s = ev->solver;
    const auvmpc_cgmres_work *wk = ev->work;
    const auvmpc_real *gradient_scale = s->scaling.gradient_scale;
    const int n = s->settings.horizon_steps;
    auvmpc_real lambda[NZ], next_rate[2] = {AUVMPC_R(0.0), AUVMPC_R(0.0)};
    auvmpc_real in[AUVMPC_NU], prev[AUVMPC_NU];
    int i, j;
    auvmpc_cgmres_ocp_terminal(s, ev->reference, &wk->z[n * NZ], NULL, lambda);
    auvmpc_cgmres_ocp_raw_inputs(s, &uh[AUVMPC_NU * (n - 1)], prev);
    for (i = n - 1; i >= 0; --i) {
        const auvmpc_real *zi = &wk->z[i * NZ];
        auvmpc_real dh_dz[NZ], dl_du[AUVMPC_NU], vjp_nu[3], vjp_in[3], carry[2];
        auvmpc_model_kinetics_point scratch;
        for (j = 0; j < AUVMPC_NU; ++j) {
            in[j] = prev[j];
        }
        if (i > 0) {
            auvmpc_cgmres_ocp_raw_inputs(s, &uh[AUVMPC_NU * (i - 1)], prev);
        } else {
            for (j = 0; j < AUVMPC_NU; ++j) {
                prev[j] = ev->previous[j];
            }
        }
        model_kinetics_vjp(&s->model, stage_point(ev, i, &zi[Z_U], in, g, &scratch),
                                  &lambda[Z_U], vjp_nu, vjp_in);
        /* dH/dz = dL/dz + (df/dz)' lambda, built in place on dL/dz */
        /* dL_{i+1} / d(rudders of stage i) joins dl_du; the stage's own dL_i / d(prev)
         * replaces it in next_rate, for stage i - 1 */
        carry[0] = next_rate[0];
        carry[1] = next_rate[1];
        auvmpc_cgmres_ocp_stage(s, ev->reference, zi, in, prev, NULL, NULL, dh_dz, dl_du,
                                next_rate);
        dl_du[1] += carry[0];
        dl_du[2] += carry[1];
        for (j = 0; j < AUVMPC_NU; ++j) {
            g[AUVMPC_NU * i + j] = gradient_scale[j] * (dl_du[j] + vjp_in[j]);
        }
        dh_dz[Z_U] += vjp_nu[0];
        dh_dz[Z_V] += vjp_nu[1];
        dh_dz[Z_R] = lambda[Z_E] + vjp_nu[2]; /* dL/dz[Z_R] = 0: not added */
        for (j = 0; j < NZ; ++j) {
            lambda[j] += dt * dh_dz[j];
        }
    }
}

void auvmpc_cgmres_ocp_evaluate(cgmres_eval *ev, const auvmpc_real *uh, const auvmpc_real z0[NZ],
                                auvmpc_real t, auvmpc_real *g)
{
    const auvmpc_real dt =
        auvmpc_cgmres_ocp_horizon(ev->solver, t) / (auvmpc_real)ev->solver->settings.horizon_steps;
    predict(ev, uh, z0, dt, g);
    backward_sweep(ev, uh, dt, g);
    ++ev->evaluations;
}

/* ---- the rows of F (Eq. 9 and the dummy condition) ----------------------------------------- */

auvmpc_real auvmpc_cgmres_ocp_optimality_norm(const auvmpc_cgmres *s, const auvmpc_real *g)
{
    auvmpc_real sum = AUVMPC_R(0.0);
    int k;
    for (k = 0; k < cgmres_dimension(s); ++k) {
        auvmpc_real fu, fw, fc;
        auvmpc_cgmres_ocp_local_rows(s, k, g[k], &fu, &fw, &fc);
        sum += fu * fu + fw * fw + fc * fc;
    }
    return AUVMPC_SQRT(sum);
}

/* ---- the condensed linear system -------------------------------------------------------------
 * With dF/dt = -zeta F imposed on every row, the dummy and constraint rows give the dummy and
 * multiplier rates in closed form from the input rate:
 *   wdot  = -(zeta Fc + 2 u udot) / (2 w),   mudot = -(zeta Fw + 2 mu wdot) / (2 w),
 * and substituting them into the stationarity rows leaves, for the input rates alone,
 *   A udot = b,  A = dG/dU + diag,  diag = 2 a mu (1 + u^2 / w^2),
 *   b = -zeta Fu + a zeta u (Fw / w - mu Fc / w^2) - dG/dt,
 * where dG/dt is the total derivative along the state's rate. Newton's method is the same
 * system with zeta = 1 and no time derivative.
 *
 * The continuation solves it from the last rates U'_0 (a warm start), so GMRES needs the
 * initial residual b - A U'_0, whose two derivatives are forward differences of G with the
 * same step h: dG/dt ~ (G(U, z0 + h z0', t + h) - G) / h and dG/dU U'_0 ~ (G(U + h U'_0, z0,
 * t) - G) / h. Their sum is, to the same first order in h, the single quotient
 *   (G(U + h U'_0, z0 + h z0', t + h) - G(U, z0, t)) / h,
 * one evaluation of G instead of two (Ohtsuka's operator needs G at the shifted point for
 * every product; here the products are taken at the base point (z0, t), whose G the update
 * has already, which differs from the shifted point's by O(h)). */

auvmpc_real auvmpc_cgmres_ocp_condensed_system(cgmres_eval *ev, auvmpc_real zeta,
                                               const auvmpc_real *g_base,
                                               const auvmpc_real *g_shift,
                                               const auvmpc_real *warm_start,
                                               auvmpc_real fd_step)
{
    const auvmpc_cgmres *s = ev->solver;
    auvmpc_cgmres_work *wk = ev->work;
    auvmpc_real sum = AUVMPC_R(0.0);
    int k;
    for (k = 0; k < cgmres_dimension(s); ++k) {
        const int j = k % AUVMPC_NU;
        const auvmpc_real u = s->solution.u[k], w = s->solution.w[k], mu = s->solution.mu[k];
        const auvmpc_real a = s->scaling.barrier[j];
        auvmpc_real fu, fw, fc, rhs;
        auvmpc_cgmres_ocp_local_rows(s, k, g_base[k], &fu, &fw, &fc);
        sum += fu * fu + fw * fw + fc * fc; /* as auvmpc_cgmres_ocp_optimality_norm */
        rhs = -zeta * fu + a * zeta * u * (fw / w - mu * fc / (w * w));
        wk->diag[k] = AUVMPC_R(2.0) * a * mu * (AUVMPC_R(1.0) + u * u / (w * w));
        if (g_shift != NULL) {
            rhs -= (g_shift[k] - g_base[k]) / fd_step + wk->diag[k] * warm_start[k];
        }
        wk->rhs[k] = rhs;
    }
    return AUVMPC_SQRT(sum);
}

/* A v = (G(U + h v, z0, t) - G(U, z0, t)) / h + diag v at the operator's point (z0, t) of the
 * context (cgmres_eval_at), whose G(U, z0, t) is work.g_base. */
void auvmpc_cgmres_ocp_condensed_product(void *context, const auvmpc_real *v, auvmpc_real *out)
{
    cgmres_eval *ev = (cgmres_eval *)context;
    auvmpc_cgmres_work *wk = ev->work;
    const auvmpc_real *u = ev->solver->solution.u;
    const auvmpc_real h = AUVMPC_FD_STEP;
    const int n = cgmres_dimension(ev->solver);
    int k;
    for (k = 0; k < n; ++k) {
        wk->u_probe[k] = u[k] + h * v[k];
    }
    auvmpc_cgmres_ocp_evaluate(ev, wk->u_probe, ev->operator_z0, ev->operator_time, wk->g_probe);
    for (k = 0; k < n; ++k) {
        out[k] = (wk->g_probe[k] - wk->g_base[k]) / h + wk->diag[k] * v[k];
    }
}
