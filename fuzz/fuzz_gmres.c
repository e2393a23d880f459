/* Harness of GMRES (gmres.h): the dense solver and the operator form. Decodes: the dimension
 * (mostly 1..8, sometimes up to AUVMPC_GMRES_DIM_MAX), kmax, tolerance, a matrix kind (scaled
 * identity, diagonally dominant, free, zero) filled by a small generator seeded from the input
 * plus up to 4 entries from it, b and x0, an operator product that turns NaN at a given call,
 * whether a history is kept. Asserts: an allowed status; a refusal writes neither x, the report
 * nor the history; on OK x is finite (nothing past n written), the iteration and product counts
 * agree with kmax and the initial guess, the residuals are finite and do not grow, the history
 * is finite (nothing past kmax + 1 written). */
#include "fuzz_decode.h"

typedef struct nan_operator {
    const auvmpc_real *matrix;
    int n;
    int calls;
    int nan_at; /* the product number that returns NaN, or -1 */
} nan_operator;

static void product(void *context, const auvmpc_real *v, auvmpc_real *out)
{
    nan_operator *op = (nan_operator *)context;
    int i, j;
    for (i = 0; i < op->n; ++i) {
        auvmpc_real s = AUVMPC_R(0.0);
        for (j = 0; j < op->n; ++j) {
            s += op->matrix[i * op->n + j] * v[j];
        }
        out[i] = s;
    }
    if (op->calls == op->nan_at) {
        out[0] = (auvmpc_real)NAN;
    }
    ++op->calls;
}

static auvmpc_gmres_workspace ws;
static auvmpc_real matrix[AUVMPC_GMRES_DIM_MAX * AUVMPC_GMRES_DIM_MAX];
static auvmpc_real b[AUVMPC_GMRES_DIM_MAX], x[AUVMPC_GMRES_DIM_MAX], x0[AUVMPC_GMRES_DIM_MAX];

static void fill(fz_reader *r, int dim)
{
    const int kind = fz_pick(r, 4);
    unsigned seed = fz_byte(r) + 1u;
    int i, k;
    for (i = 0; i < dim * dim; ++i) {
        seed = seed * 1103515245u + 12345u;
        matrix[i] = kind == 3 ? AUVMPC_R(0.0)
                              : (auvmpc_real)((int)((seed >> 16) % 201u) - 100) / AUVMPC_R(400.0);
        if (kind < 2 && i % (dim + 1) == 0) {
            matrix[i] += kind == 0 ? AUVMPC_R(1.0) : (auvmpc_real)dim;
        }
    }
    for (k = 0; k < 4; ++k) {
        const int at = fz_pick(r, dim * dim);
        matrix[at] = fz_real(r, matrix[at]);
    }
    for (i = 0; i < dim; ++i) {
        b[i] = i < 8 ? fz_real(r, AUVMPC_R(1.0)) : (auvmpc_real)(i % 7) - AUVMPC_R(3.0);
        x[i] = i < 4 ? fz_real(r, AUVMPC_R(0.0)) : AUVMPC_R(0.0);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    auvmpc_real history[AUVMPC_KMAX_MAX + 2], history_copy[AUVMPC_KMAX_MAX + 2];
    auvmpc_gmres_report report, report_copy;
    nan_operator op;
    fz_reader rd, *r = &rd;
    int big, n, dim, kmax, nan_at, use_history, zero, i;
    auvmpc_real tolerance;
    auvmpc_status s;
    fz_begin(r, data, size);
    big = fz_pick(r, 8) == 7;
    n = big ? fz_int(r, 1, AUVMPC_GMRES_DIM_MAX) : fz_int(r, 1, 8);
    kmax = fz_int(r, 1, AUVMPC_KMAX_MAX);
    tolerance = fz_real(r, AUVMPC_R(1.0e-6));
    nan_at = fz_pick(r, 8) == 7 ? fz_int(r, 0, AUVMPC_KMAX_MAX) : -1;
    use_history = fz_pick(r, 2);
    dim = n >= 1 && n <= AUVMPC_GMRES_DIM_MAX ? n : 8;
    fill(r, dim);
    memset(x + dim, 0x5a, sizeof x - (size_t)dim * sizeof x[0]);
    memcpy(x0, x, sizeof x);
    memset(history, 0x5a, sizeof history);
    memcpy(history_copy, history, sizeof history);
    memset(&report, 0x5a, sizeof report);
    report_copy = report;
    op.matrix = matrix;
    op.n = dim;
    op.calls = 0;
    op.nan_at = nan_at;
    if (nan_at >= 0 || fz_pick(r, 2) == 0) {
        s = auvmpc_gmres_solve(&ws, n, product, &op, b, x, kmax, tolerance, &report,
                               use_history ? history : NULL);
    } else {
        s = auvmpc_gmres_solve_dense(&ws, n, matrix, b, x, kmax, tolerance, &report,
                                     use_history ? history : NULL);
        op.calls = -1; /* the dense form calls no operator of ours */
    }
    FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(INVALID_ARGUMENT) | FZ_ST(NON_FINITE));
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(memcmp(x, x0, sizeof x) == 0);
        FZ_CHECK(FZ_SAME(report, report_copy));
        FZ_CHECK(memcmp(history, history_copy, sizeof history) == 0);
        return 0;
    }
    FZ_CHECK(fz_all_finite(x, n));
    FZ_CHECK(memcmp(&x[n], &x0[n], sizeof x - (size_t)n * sizeof x[0]) == 0);
    FZ_CHECK(report.iterations >= 0 && report.iterations <= kmax);
    /* a zero initial guess has residual b: no product for it */
    for (i = 0, zero = 1; i < n; ++i) {
        zero &= !(x0[i] < AUVMPC_R(0.0) || x0[i] > AUVMPC_R(0.0));
    }
    FZ_CHECK(report.operator_calls == report.iterations + (zero ? 0 : 1));
    FZ_CHECK(op.calls < 0 || op.calls == report.operator_calls);
    FZ_CHECK(fz_finite(report.residual) && report.residual >= AUVMPC_R(0.0));
    FZ_CHECK(fz_finite(report.initial_residual) && report.initial_residual >= AUVMPC_R(0.0));
    /* Givens rotations never increase the least-squares residual (up to rounding) */
    FZ_CHECK(report.residual <= report.initial_residual * (AUVMPC_R(1.0) + AUVMPC_R(1.0e-4)));
    if (use_history) {
        FZ_CHECK(fz_all_finite(history, kmax + 1));
        FZ_CHECK(memcmp(&history[kmax + 1], &history_copy[kmax + 1],
                        sizeof history - (size_t)(kmax + 1) * sizeof history[0]) == 0);
    }
    return 0;
}
