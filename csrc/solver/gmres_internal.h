/* Private to the library (not installed, not part of the API): the GMRES entry C/GMRES's
 * update calls on every step, past the argument checks of auvmpc_gmres_solve. */
#ifndef AUVMPC_GMRES_INTERNAL_H
#define AUVMPC_GMRES_INTERNAL_H

#include "auvmpc/gmres.h"

#include "../core/core_internal.h"

/* auvmpc_gmres_solve past its argument checks (C/GMRES calls it directly, with settings
 * validated at init: one frame fewer on the step's deepest path). The caller guarantees what
 * auvmpc_gmres_solve checks first: @p ws, @p op, @p b and @p x non-NULL,
 * 1 <= n <= AUVMPC_GMRES_DIM_MAX, 1 <= kmax <= AUVMPC_KMAX_MAX, @p tolerance finite and >= 0,
 * and, unless @p from_zero, x finite. @p from_zero 1: the initial guess is x = 0, which x need
 * not hold: x is written (with what auvmpc_gmres_solve returns for a zeroed x, bit for bit),
 * not read. Either way x and @p history (may be NULL) change only on success. A b that is not
 * finite is refused (AUVMPC_STATUS_NON_FINITE) as there. */
auvmpc_status auvmpc_gmres_solve_core(auvmpc_gmres_workspace *ws, int n, auvmpc_gmres_operator op,
                                      void *context, const auvmpc_real *b, auvmpc_real *x,
                                      int kmax, auvmpc_real tolerance,
                                      auvmpc_gmres_report *report, auvmpc_real *history,
                                      int from_zero);

#endif /* AUVMPC_GMRES_INTERNAL_H */
