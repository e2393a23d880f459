/**
 * @file cgmres.h
 * @brief NMPC of the seed paper (Eqs. 8-9) solved by Ohtsuka's continuation/GMRES method.
 *
 * Optimal control problem over the horizon T (N Euler steps of the controller's model, no
 * current): minimise
 *   1/2 e_N^T S_f e_N + sum_i dt { 1/2 [ e_i^T Q e_i + R_FT (F_T - F_Tn)^2 + R2 d2^2 + R4 d4^2 ]
 *                                  + 1/2 sum_{j = 2, 4} R_rate,j ((d_j,i - d_j,i-1) / dt_p)^2
 *                                  - r_1 w_1 - r_2 w_2 - r_3 w_3 }
 * with e = [u - u_d, v, wrap(psi - psi_d)], subject to the bound equalities of Eq. 9,
 *   (u_j - c_j)^2 + w_j^2 - h_j^2 = 0   (c_j centre, h_j half range of input j, w_j dummy).
 * The dummy penalties stand outside the factor 1/2 (Ohtsuka's form); the paper's Eq. 8 puts
 * them inside, which is the same problem with r halved.
 *
 * The rudder rate term (not in the paper: weight 0 in its preset) penalises the change of each
 * rudder from one stage to the next, so that the commands are ones a rate-limited servo can
 * follow. d_j,-1 is the rudder of the previous command, solution.last_inputs: the last command
 * the solver returned (centred rudders after auvmpc_cgmres_init; auvmpc_cgmres_start solves
 * against it and then sets it to its own first command). dt_p = T_f / N is the prediction step
 * of the full horizon (with horizon_growth > 0 the actual step T(t) / N starts at 0). The term
 * couples neighbouring stages through the inputs only: no state or costate changes.
 *
 * Internally every unknown is normalised to order one: u_j = c_j + h_j uh_j, w_j = h_j wh_j,
 * and the multiplier mu_j = r_j mt_j / h_j, so that the constraint reads uh^2 + wh^2 = 1 and the
 * dummy condition 2 mt wh = 1. The stationarity row of input j is divided by
 * s_j = (R_j + 2 R_rate,j / dt_p^2) h_j^2 + r_j h_j (R_rate = 0 for the thrust). These are
 * changes of variables and equation scalings only: the optimum is the one of the raw problem
 * with the caller's raw weights (docs/DESIGN.md).
 *
 * The dummies and multipliers are condensed out of the linear system exactly (their rows are
 * local and linear in their own rates), so GMRES runs over the 3N input rates alone.
 */
#ifndef AUVMPC_CGMRES_H
#define AUVMPC_CGMRES_H

#include "auvmpc/config.h"
#include "auvmpc/gmres.h"
#include "auvmpc/model.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Number of reduced states the solver predicts: [psi - psi_d, u, v, r]. Positions are left
 *  out: neither the objective nor the dynamics of the others depend on them. */
#define AUVMPC_CGMRES_NZ 4

/** Weights of the objective, raw units (N, rad, m/s, rad/s). */
typedef struct auvmpc_cgmres_weights {
    auvmpc_real terminal[3];  /**< S_f on [u - u_d, v, psi - psi_d] */
    auvmpc_real stage[3];     /**< Q on [u - u_d, v, psi - psi_d] */
    auvmpc_real thrust;       /**< R_FT on (F_T - F_Tn)^2, 1/N^2 */
    auvmpc_real rudder[2];    /**< R on [d2, d4], 1/rad^2 */
    auvmpc_real dummy[3];     /**< r_1..r_3 on the dummies of [F_T, d2, d4], 1/N, 1/rad (> 0) */
    auvmpc_real rudder_rate[2]; /**< R_rate on the rudder rates [(d2_i - d2_{i-1}) / dt_p,
                                     (d4_i - d4_{i-1}) / dt_p], 1/(rad/s)^2 (>= 0) */
} auvmpc_cgmres_weights;

/** Solver settings. Fill them with auvmpc_cgmres_settings_default() and adjust. */
typedef struct auvmpc_cgmres_settings {
    auvmpc_cgmres_weights weights;
    auvmpc_real horizon;          /**< T_f, s (> 0) */
    int horizon_steps;            /**< N, 1..AUVMPC_N_MAX */
    auvmpc_real sampling_time;    /**< control period dt, s (> 0) */
    auvmpc_real zeta;             /**< continuation gain, 1/s; zeta dt in (0, 2) */
    auvmpc_real horizon_growth;   /**< alpha of T(t) = T_f (1 - exp(-alpha t)), 1/s; 0: fixed */
    int kmax;                     /**< GMRES iterations per update, 1..AUVMPC_KMAX_MAX */
    auvmpc_real gmres_tolerance;  /**< relative early stop; 0 always runs kmax */
    int newton_iterations;        /**< start-up / recovery Newton iterations, 1..100 */
    int newton_restarts;          /**< GMRES(kmax_max) restarts per Newton iteration, 1..100 */
    auvmpc_real newton_tolerance; /**< start-up residual norm to reach (> 0) */
    auvmpc_real divergence_residual; /**< residual norm that counts as a bad update (> 0); 100
                                          times it re-initialises at once */
    int divergence_updates;       /**< consecutive bad updates before re-initialising (>= 1) */
} auvmpc_cgmres_settings;

/** What the objective tracks at this update. */
typedef struct auvmpc_cgmres_reference {
    auvmpc_real surge_speed; /**< u_d, m/s */
    auvmpc_real heading;     /**< psi_d, rad (any value; the error is wrapped) */
    auvmpc_real thrust;      /**< F_Tn, N */
} auvmpc_cgmres_reference;

/** Saturation flags of auvmpc_cgmres_output.saturated (one bit per input). */
#define AUVMPC_CGMRES_SATURATED_FT 1
#define AUVMPC_CGMRES_SATURATED_D2 2
#define AUVMPC_CGMRES_SATURATED_D4 4

/** The result of one update. */
typedef struct auvmpc_cgmres_output {
    auvmpc_real inputs[AUVMPC_NU];  /**< command for [t, t + dt): always inside the bounds */
    auvmpc_real residual_before;    /**< ||F(U, x, t)|| of the solution the command comes from
                                         (AUVMPC_BIG if it was not finite) */
    auvmpc_real step_fraction;      /**< fraction of the continuation step taken, (0, 1]: below
                                         1 when a full step would near a dummy's zero */
    auvmpc_real residual_after;     /**< first-order bound on ||F|| after the update:
                                         |1 - zeta dt| residual_before + dt gmres_residual */
    auvmpc_real gmres_residual;     /**< ||b - A dU/dt|| of the linear solve */
    int saturated;                  /**< AUVMPC_CGMRES_SATURATED_* bits: a command was clamped */
    int f_evaluations;              /**< optimality-function evaluations in this update */
    int gmres_iterations;           /**< Krylov iterations in this update */
    int status;                     /**< an auvmpc_status: the one the call returned (an int:
                                         the size of an enum depends on -fshort-enums) */
} auvmpc_cgmres_output;

/** Scaling of the unknowns and rows (see the file comment), fixed by auvmpc_cgmres_init from
 *  the model's bounds and the weights; the barriers and rate gains follow the weights in use
 *  (auvmpc_cgmres.weights) when those change. */
typedef struct auvmpc_cgmres_scaling {
    auvmpc_real centre[AUVMPC_NU];       /**< c_j */
    auvmpc_real half_range[AUVMPC_NU];   /**< h_j */
    auvmpc_real row_scale[AUVMPC_NU];    /**< 1 / s_j */
    auvmpc_real barrier[AUVMPC_NU];      /**< a_j = r_j h_j / s_j */
    auvmpc_real gradient_scale[AUVMPC_NU]; /**< h_j / s_j: raw input gradient to its row */
    auvmpc_real rate_gain[2];            /**< R_rate,j / dt_p^2 of the two rudders */
} auvmpc_cgmres_scaling;

/** The solution the solver carries from one update to the next, normalised (3 values per
 *  horizon step, step-major). */
typedef struct auvmpc_cgmres_solution {
    auvmpc_real u[AUVMPC_GMRES_DIM_MAX];      /**< inputs uh */
    auvmpc_real w[AUVMPC_GMRES_DIM_MAX];      /**< dummies wh */
    auvmpc_real mu[AUVMPC_GMRES_DIM_MAX];     /**< multipliers mu~ */
    auvmpc_real u_rate[AUVMPC_GMRES_DIM_MAX]; /**< input rates dU/dt of the last update */
    auvmpc_real last_inputs[AUVMPC_NU];       /**< last command returned (held on failure):
                                                   the previous rudders d_-1 of the rate term
                                                   (a caller may set them, e.g. to the servo
                                                   positions, before auvmpc_cgmres_start) */
    int has_solution;                         /**< 1 after auvmpc_cgmres_start or set_solution */
} auvmpc_cgmres_solution;

/** Scratch of the sweeps and of one linear solve; nothing in it survives a call. The update
 *  path uses the solver's own; the inspection calls take one from the caller, so that they
 *  leave the solver as it was.
 *
 *  Three phases reuse buffers whose first content is dead by then (no extra RAM for them):
 *  - the linear solve of an update (cgmres_update.c): GMRES's correction to the last input
 *    rates is held in g_shift, once the right-hand side is formed from it;
 *  - advance (cgmres_update.c): the dummy step dt wdot is held in g_probe and the
 *    multiplier step dt mudot in rhs, once the rates are solved;
 *  - a Newton iteration (cgmres_start.c): the iterate to backtrack to is saved in rhs (inputs),
 *    diag (dummies) and g_shift (multipliers), once the direction is solved. */
typedef struct auvmpc_cgmres_work {
    auvmpc_real g_base[AUVMPC_GMRES_DIM_MAX];  /**< G at (U, x, t): the base point, where the
                                                    condensed products are taken */
    auvmpc_real g_shift[AUVMPC_GMRES_DIM_MAX]; /**< G at (U + h U'_0, x + h xdot, t + h): the
                                                    time derivative and the warm start's
                                                    product in one difference quotient */
    auvmpc_real g_probe[AUVMPC_GMRES_DIM_MAX]; /**< G at a probe point U + h v */
    auvmpc_real u_probe[AUVMPC_GMRES_DIM_MAX]; /**< the probe point U + h v */
    auvmpc_real rhs[AUVMPC_GMRES_DIM_MAX];     /**< right-hand side of the condensed system */
    auvmpc_real diag[AUVMPC_GMRES_DIM_MAX];    /**< condensed constraint curvature */
    auvmpc_real z[(AUVMPC_N_MAX + 1) * AUVMPC_CGMRES_NZ]; /**< predicted reduced states */
    auvmpc_model_kinetics_point points[AUVMPC_N_MAX];     /**< kinetics of the forward sweep */
    auvmpc_gmres_workspace gmres;
} auvmpc_cgmres_work;

/** Counters and clocks of the solver. */
typedef struct auvmpc_cgmres_info {
    auvmpc_real t0;                 /**< time of start-up (horizon growth) */
    auvmpc_real last_step_fraction; /**< fraction of the Euler step the last update took */
    int bad_updates;                /**< consecutive updates above divergence_residual */
    int f_evaluations;              /**< optimality-function evaluations since init */
} auvmpc_cgmres_info;

/** Solver state and workspace: caller-owned, sized by AUVMPC_N_MAX and AUVMPC_KMAX_MAX. */
typedef struct auvmpc_cgmres {
    auvmpc_model model;
    auvmpc_cgmres_settings settings; /**< as the caller passed them (init, update_settings) */
    /** The objective's weights in use: settings.weights, with the rudder weights and the
     *  rudders' dummy penalties as the autopilot scales them with the speed flown
     *  (autopilot.rudder_weight_speed). */
    auvmpc_cgmres_weights weights;
    auvmpc_cgmres_scaling scaling;
    auvmpc_cgmres_solution solution;
    auvmpc_cgmres_work work;
    auvmpc_cgmres_info info;
    unsigned int magic;
} auvmpc_cgmres;

/** Fills @p settings with a preset. AUVMPC_PRESET_PAPER: the seed paper's S_f = Q =
 *  diag(20, 10, 10), R = diag(50, 50), R_FT = 50, r = 10 on every dummy, no rate term,
 *  T = 2.5 s, dt = 0.1 s, N = 25. AUVMPC_PRESET_DEFAULT: its rudder, rudder-rate and kmax
 *  values side by side with the paper's in docs/PRESETS.md ("Solver"), with why.
 * @return OK; INVALID_ARGUMENT for NULL settings or an unknown preset */
auvmpc_status auvmpc_cgmres_settings_default(auvmpc_preset preset,
                                            auvmpc_cgmres_settings *settings);

/** Checks settings against the model's compile-time limits (see the field comments), field
 *  by field in declaration order. NON_FINITE for a non-finite value, OUT_OF_DOMAIN for a value
 *  outside its domain, INVALID_ARGUMENT for NULL settings. @p detail (may be NULL) receives
 *  the first refused field (AUVMPC_FIELD_CGMRES_*), its rule, the weight component as index
 *  and the bounds of a range rule; FIELD_NONE on success. */
auvmpc_status auvmpc_cgmres_settings_validate(const auvmpc_cgmres_settings *settings,
                                              auvmpc_status_detail *detail);

/** Validates, copies model and settings into @p solver and marks it uninitialised; the first
 *  auvmpc_cgmres_start() must follow. NOT_INITIALIZED if @p model did not come from
 *  auvmpc_model_init(). On error @p solver is untouched. */
auvmpc_status auvmpc_cgmres_init(auvmpc_cgmres *solver, const auvmpc_model *model,
                                  const auvmpc_cgmres_settings *settings);

/** Changes the settings of a running solver, validated like auvmpc_cgmres_init(); the solution
 *  is kept. Every field may change but those that fix the time grid and the workspace:
 *  horizon, horizon_steps, sampling_time and horizon_growth (OUT_OF_DOMAIN, rule
 *  FIXED_AFTER_INIT in @p detail). New weights replace the weights in use; the row scaling
 *  stays (a change of variables, valid for any positive weight), the barriers and the rate
 *  gains follow the new weights. On error nothing changes.
 * @param[in,out] solver   initialised solver (NOT_INITIALIZED otherwise)
 * @param[in]     settings the new settings
 * @param[out]    detail   the first refused field and its rule, or NULL */
auvmpc_status auvmpc_cgmres_update_settings(auvmpc_cgmres *solver,
                                            const auvmpc_cgmres_settings *settings,
                                            auvmpc_status_detail *detail);

/** Start-up: solves F(U, x, t) = 0 by Newton-GMRES from dummies placed off the singular
 *  point. Returns OK, or NOT_CONVERGED with the best iterate kept (still usable). */
auvmpc_status auvmpc_cgmres_start(auvmpc_cgmres *solver, auvmpc_real t,
                                       const auvmpc_real x[AUVMPC_NX],
                                       const auvmpc_cgmres_reference *reference,
                                       auvmpc_cgmres_output *output);

/** One control update at time t with the measured state: returns the command for
 *  [t, t + dt) from the current solution and advances the solution by the continuation
 *  dU/dt = ... solved with GMRES. Status OK, SATURATED (command clamped), RECOVERED
 *  (diverged and re-initialised), DIVERGED (re-initialisation failed: last good command
 *  repeated), NON_FINITE / INVALID_ARGUMENT (rejected: nothing changed, output untouched),
 *  NOT_INITIALIZED (set up but neither initialised nor given a solution). */
auvmpc_status auvmpc_cgmres_update(auvmpc_cgmres *solver, auvmpc_real t,
                                   const auvmpc_real x[AUVMPC_NX],
                                   const auvmpc_cgmres_reference *reference,
                                   auvmpc_cgmres_output *output);

/* ---- inspection, for tests and tuning ------------------------------------------------------ */

/** Copies the solution in raw units: inputs, dummies and multipliers, 3 per step (N steps).
 *  Any pointer may be NULL. */
auvmpc_status auvmpc_cgmres_get_solution(const auvmpc_cgmres *solver, auvmpc_real *inputs,
                                         auvmpc_real *dummies, auvmpc_real *multipliers);

/** Replaces the solution (raw units). NULL dummies or multipliers are derived from the inputs
 *  as at start-up. Inputs must be strictly inside their bounds. */
auvmpc_status auvmpc_cgmres_set_solution(auvmpc_cgmres *solver, const auvmpc_real *inputs,
                                         const auvmpc_real *dummies,
                                         const auvmpc_real *multipliers);

/* The three calls below evaluate the problem at (t, x, reference) with the current solution.
 * They read the solver and change nothing in it: the sweeps run in @p work, scratch the caller
 * provides (any auvmpc_cgmres_work: its content on entry is ignored, on return unspecified).
 * It is most of the solver's size (7,720 of 9,676 bytes in float with the default sizes), so
 * give it static storage on a microcontroller, or heap memory on a host. */

/** The normalised optimality function F (9N values: per step the 3 stationarity rows, then the
 *  3 dummy rows, then the 3 constraint rows) at the current solution, and its norm. */
auvmpc_status auvmpc_cgmres_optimality(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                       auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                       const auvmpc_cgmres_reference *reference,
                                       auvmpc_real *values, auvmpc_real *norm);

/** The discretised objective (Eq. 8) at the current solution (raw units, dummy terms
 *  included). */
auvmpc_status auvmpc_cgmres_cost(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                 auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                 const auvmpc_cgmres_reference *reference, auvmpc_real *cost);

/** The condensed matrix-free product A v of the continuation's linear system at (x, t): the
 *  forward-difference directional derivative of the normalised stationarity rows plus the
 *  condensed constraint curvature. @p v and @p out hold 3N values. */
auvmpc_status auvmpc_cgmres_product(const auvmpc_cgmres *solver, auvmpc_cgmres_work *work,
                                    auvmpc_real t, const auvmpc_real x[AUVMPC_NX],
                                    const auvmpc_cgmres_reference *reference,
                                    const auvmpc_real *v, auvmpc_real *out);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_CGMRES_H */
