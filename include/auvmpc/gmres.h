/**
 * @file gmres.h
 * @brief Matrix-free GMRES (Saad and Schultz 1986; Kelley 1995, ch. 3) in static memory.
 *
 * Arnoldi with modified Gram-Schmidt and Givens rotations, a fixed maximum of iterations so
 * that the cost of a call is bounded, and an optional relative tolerance for an early stop.
 * The operator is a callback, so the same routine serves C/GMRES's forward-difference
 * Jacobian products and the dense test systems.
 */
#ifndef AUVMPC_GMRES_H
#define AUVMPC_GMRES_H

#include "auvmpc/config.h"
#include "auvmpc/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest system a GMRES workspace holds: three inputs per horizon step. */
#define AUVMPC_GMRES_DIM_MAX (3 * AUVMPC_N_MAX)

/** Computes out = A v for a vector of the system's dimension. */
typedef void (*auvmpc_gmres_operator)(void *context, const auvmpc_real *v, auvmpc_real *out);

/** Scratch memory of one GMRES call: the Krylov basis and the small least-squares problem. */
typedef struct auvmpc_gmres_workspace {
    auvmpc_real basis[(AUVMPC_KMAX_MAX + 1) * AUVMPC_GMRES_DIM_MAX];
    auvmpc_real hessenberg[(AUVMPC_KMAX_MAX + 1) * AUVMPC_KMAX_MAX];
    auvmpc_real givens_cos[AUVMPC_KMAX_MAX];
    auvmpc_real givens_sin[AUVMPC_KMAX_MAX];
    auvmpc_real rhs[AUVMPC_KMAX_MAX + 1];
} auvmpc_gmres_workspace;

/** What a GMRES call did. */
typedef struct auvmpc_gmres_report {
    int iterations;                /**< Krylov iterations taken (<= kmax) */
    int operator_calls;            /**< products A v evaluated: iterations, plus 1 for A x0
                                        unless the initial guess is zero */
    auvmpc_real initial_residual;  /**< ||b - A x0|| */
    auvmpc_real residual;          /**< ||b - A x|| of the returned x (least-squares value) */
} auvmpc_gmres_report;

/** Solves A x = b approximately in the Krylov space of the initial residual.
 * @param[in]     ws         scratch memory
 * @param[in]     n          dimension, 1..AUVMPC_GMRES_DIM_MAX
 * @param[in]     op         the operator A (called iterations + 1 times; iterations times
 *                           for an initial guess of zeros, whose residual is b)
 * @param[in]     context    passed to @p op
 * @param[in]     b          right-hand side, n values
 * @param[in,out] x          initial guess on entry (warm start), solution on return
 * @param[in]     kmax       iterations, 1..AUVMPC_KMAX_MAX
 * @param[in]     tolerance  stop when ||r|| <= tolerance ||b||; 0 runs all kmax iterations
 * @param[out]    report     what happened, or NULL
 * @param[out]    history    kmax + 1 residual norms (entry k after k iterations; entries after
 *                           an early stop repeat the last), or NULL
 * @return OK; INVALID_ARGUMENT; NON_FINITE if b, x or a product is not finite (x untouched). */
auvmpc_status auvmpc_gmres_solve(auvmpc_gmres_workspace *ws, int n, auvmpc_gmres_operator op,
                                 void *context, const auvmpc_real *b, auvmpc_real *x, int kmax,
                                 auvmpc_real tolerance, auvmpc_gmres_report *report,
                                 auvmpc_real *history);

/** auvmpc_gmres_solve() with the operator a dense row-major n x n matrix (tests, examples). */
auvmpc_status auvmpc_gmres_solve_dense(auvmpc_gmres_workspace *ws, int n,
                                       const auvmpc_real *matrix, const auvmpc_real *b,
                                       auvmpc_real *x, int kmax, auvmpc_real tolerance,
                                       auvmpc_gmres_report *report, auvmpc_real *history);

#ifdef __cplusplus
}
#endif

#endif /* AUVMPC_GMRES_H */
