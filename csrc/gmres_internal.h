/* Private to the library (not installed, not part of the API): the GMRES entry C/GMRES's
 * update calls on every step, past the argument checks of auvmpc_gmres_solve. */
#ifndef AUVMPC_GMRES_INTERNAL_H
#define AUVMPC_GMRES_INTERNAL_H

#include "auvmpc/gmres.h"

#include "internal.h"

/* auvmpc_gmres_solve from the initial guess x = 0, which x need not hold: x is written (with
 * what auvmpc_gmres_solve returns for a zeroed x, bit for bit) and only on success. The caller
 * guarantees what auvmpc_gmres_solve checks first: @p ws, @p op, @p b and @p x non-NULL,
 * 1 <= n <= AUVMPC_GMRES_DIM_MAX, 1 <= kmax <= AUVMPC_KMAX_MAX, @p tolerance finite and
 * >= 0. A b that is not finite is refused (AUVMPC_STATUS_NON_FINITE) as there. */
auvmpc_status auvmpc_gmres_solve_from_zero_core(auvmpc_gmres_workspace *ws, int n,
                                                auvmpc_gmres_operator op, void *context,
                                                const auvmpc_real *b, auvmpc_real *x, int kmax,
                                                auvmpc_real tolerance,
                                                auvmpc_gmres_report *report);

#endif /* AUVMPC_GMRES_INTERNAL_H */
