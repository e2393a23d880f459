#include "auvmpc/gmres.h"

#include "gmres_internal.h"

#include <math.h>
#include <stddef.h>

#define H_INDEX(row, col) ((row) * AUVMPC_KMAX_MAX + (col))

/* Four partial sums: independent chains the processor can overlap (the compiler may not
 * reassociate a single sum); the order is fixed, so results are deterministic. */
static auvmpc_real dot(const auvmpc_real *a, const auvmpc_real *b, int n)
{
    auvmpc_real s0 = AUVMPC_R(0.0), s1 = AUVMPC_R(0.0), s2 = AUVMPC_R(0.0), s3 = AUVMPC_R(0.0);
    int i;
    for (i = 0; i + 3 < n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; ++i) {
        s0 += a[i] * b[i];
    }
    return (s0 + s1) + (s2 + s3);
}

/* w -= h v, and then dot(w, next) of the updated w (next may be w itself: the squared
 * norm), in one pass with dot()'s four partial sums in dot()'s order: bit for bit the two
 * loops it replaces. */
static auvmpc_real subtract_then_dot(auvmpc_real *w, const auvmpc_real *v, auvmpc_real h,
                                     const auvmpc_real *next, int n)
{
    auvmpc_real s0 = AUVMPC_R(0.0), s1 = AUVMPC_R(0.0), s2 = AUVMPC_R(0.0), s3 = AUVMPC_R(0.0);
    int i;
    for (i = 0; i + 3 < n; i += 4) {
        w[i] -= h * v[i];
        w[i + 1] -= h * v[i + 1];
        w[i + 2] -= h * v[i + 2];
        w[i + 3] -= h * v[i + 3];
        s0 += w[i] * next[i];
        s1 += w[i + 1] * next[i + 1];
        s2 += w[i + 2] * next[i + 2];
        s3 += w[i + 3] * next[i + 3];
    }
    for (; i < n; ++i) {
        w[i] -= h * v[i];
        s0 += w[i] * next[i];
    }
    return (s0 + s1) + (s2 + s3);
}

/* One Arnoldi step: basis[k+1] = A basis[k], orthogonalised against basis[0..k] by modified
 * Gram-Schmidt, its coefficients in column k of the Hessenberg matrix. Each projection's
 * subtraction and the next coefficient's dot product (or, after the last, the squared norm)
 * share one pass. Returns the norm of the new vector before normalisation; @p product_norm
 * gets ||A basis[k]|| before the orthogonalisation, the scale the breakdown test compares
 * with. */
static auvmpc_real arnoldi_step(auvmpc_gmres_workspace *ws, int n, int k,
                                auvmpc_gmres_operator op, void *context,
                                auvmpc_real *product_norm)
{
    auvmpc_real *w = &ws->basis[(k + 1) * AUVMPC_GMRES_DIM_MAX];
    auvmpc_real norm, h, projected = AUVMPC_R(0.0);
    int j;
    op(context, &ws->basis[k * AUVMPC_GMRES_DIM_MAX], w);
    h = dot(w, ws->basis, n);
    for (j = 0; j <= k; ++j) {
        const auvmpc_real *vj = &ws->basis[j * AUVMPC_GMRES_DIM_MAX];
        ws->hessenberg[H_INDEX(j, k)] = h;
        projected += h * h;
        /* the next coefficient, or after the last ||w||^2 */
        h = subtract_then_dot(w, vj, h, j < k ? vj + AUVMPC_GMRES_DIM_MAX : w, n);
    }
    norm = AUVMPC_SQRT(h);
    ws->hessenberg[H_INDEX(k + 1, k)] = norm;
    /* ||A v_k||^2 = sum_j h_jk^2 + ||w||^2 (Pythagoras over the orthonormal basis and the
     * remainder): the scale of the breakdown test without a dot product of its own */
    *product_norm = AUVMPC_SQRT(projected + norm * norm);
    return norm;
}

/* Applies the earlier rotations to column k, then makes the rotation that zeroes its
 * subdiagonal entry; updates the rotated right-hand side. */
static void givens_step(auvmpc_gmres_workspace *ws, int k)
{
    int j;
    auvmpc_real a, b, d;
    for (j = 0; j < k; ++j) {
        const auvmpc_real h0 = ws->hessenberg[H_INDEX(j, k)];
        const auvmpc_real h1 = ws->hessenberg[H_INDEX(j + 1, k)];
        ws->hessenberg[H_INDEX(j, k)] = ws->givens_cos[j] * h0 + ws->givens_sin[j] * h1;
        ws->hessenberg[H_INDEX(j + 1, k)] = -ws->givens_sin[j] * h0 + ws->givens_cos[j] * h1;
    }
    a = ws->hessenberg[H_INDEX(k, k)];
    b = ws->hessenberg[H_INDEX(k + 1, k)];
    d = AUVMPC_SQRT(a * a + b * b);
    if (d > AUVMPC_R(0.0)) {
        ws->givens_cos[k] = a / d;
        ws->givens_sin[k] = b / d;
    } else {
        ws->givens_cos[k] = AUVMPC_R(1.0);
        ws->givens_sin[k] = AUVMPC_R(0.0);
    }
    ws->hessenberg[H_INDEX(k, k)] = d;
    ws->hessenberg[H_INDEX(k + 1, k)] = AUVMPC_R(0.0);
    ws->rhs[k + 1] = -ws->givens_sin[k] * ws->rhs[k];
    ws->rhs[k] = ws->givens_cos[k] * ws->rhs[k];
}

/* Solves the triangular system R y = g of size m in place of ws->rhs; returns 0 if a pivot
 * vanished or y is not finite. */
static int back_substitute(auvmpc_gmres_workspace *ws, int m)
{
    int i, j;
    for (i = m - 1; i >= 0; --i) {
        auvmpc_real s = ws->rhs[i];
        const auvmpc_real pivot = ws->hessenberg[H_INDEX(i, i)];
        for (j = i + 1; j < m; ++j) {
            s -= ws->hessenberg[H_INDEX(i, j)] * ws->rhs[j];
        }
        if (!(AUVMPC_FABS(pivot) > AUVMPC_R(0.0))) {
            return 0;
        }
        ws->rhs[i] = s / pivot;
    }
    return auvmpc_all_finite(ws->rhs, m);
}

static int arguments_ok(const auvmpc_gmres_workspace *ws, int n, auvmpc_gmres_operator op,
                        const auvmpc_real *b, const auvmpc_real *x, int kmax,
                        auvmpc_real tolerance)
{
    return ws != NULL && op != NULL && b != NULL && x != NULL && n >= 1 &&
           n <= AUVMPC_GMRES_DIM_MAX && kmax >= 1 && kmax <= AUVMPC_KMAX_MAX &&
           AUVMPC_ISFINITE(tolerance) && tolerance >= AUVMPC_R(0.0);
}

/* 1 if every entry of x is zero (a NaN is not). */
static int all_zero(const auvmpc_real *x, int n)
{
    int i, zero = 1;
    for (i = 0; i < n; ++i) {
        zero &= x[i] >= AUVMPC_R(0.0) && x[i] <= AUVMPC_R(0.0);
    }
    return zero;
}

/* r0 = b - A x0 into basis[0] (a nonzero initial guess). */
static void initial_residual(auvmpc_gmres_workspace *ws, int n, auvmpc_gmres_operator op,
                             void *context, const auvmpc_real *b, const auvmpc_real *x)
{
    auvmpc_real *v0 = ws->basis;
    int i;
    op(context, x, v0);
    for (i = 0; i < n; ++i) {
        v0[i] = b[i] - v0[i];
    }
}

/* Preconditions: gmres_internal.h. From a zero initial guess (@p from_zero) r0 is b itself
 * and takes no product, and v0 = b / beta is formed in one pass; otherwise r0 = b - A x0 and
 * x is added to. A b that is not finite makes beta so (its sum of squares is not finite: every
 * term is nonnegative), which is refused before anything is written: the public function's
 * check of b need not be repeated. */
auvmpc_status auvmpc_gmres_solve_core(auvmpc_gmres_workspace *ws, int n, auvmpc_gmres_operator op,
                                      void *context, const auvmpc_real *b, auvmpc_real *x,
                                      int kmax, auvmpc_real tolerance,
                                      auvmpc_gmres_report *report, auvmpc_real *history,
                                      int from_zero)
{
    auvmpc_real *v0 = ws->basis;
    auvmpc_real beta, bnorm, residual;
    int k, i, m = 0;
    if (from_zero) {
        beta = AUVMPC_SQRT(dot(b, b, n));
        bnorm = beta;
    } else {
        initial_residual(ws, n, op, context, b, x);
        beta = AUVMPC_SQRT(dot(v0, v0, n));
        bnorm = AUVMPC_SQRT(dot(b, b, n));
    }
    if (!AUVMPC_ISFINITE(beta)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    residual = beta;
    if (beta > AUVMPC_R(0.0)) {
        if (from_zero) {
            for (i = 0; i < n; ++i) {
                v0[i] = b[i] / beta;
            }
        } else {
            for (i = 0; i < n; ++i) {
                v0[i] /= beta;
            }
        }
        ws->rhs[0] = beta;
        for (k = 0; k < kmax; ++k) {
            auvmpc_real product_norm;
            const auvmpc_real hnext = arnoldi_step(ws, n, k, op, context, &product_norm);
            auvmpc_real *vnext = &ws->basis[(k + 1) * AUVMPC_GMRES_DIM_MAX];
            if (!AUVMPC_ISFINITE(hnext)) {
                return AUVMPC_STATUS_NON_FINITE;
            }
            givens_step(ws, k);
            m = k + 1;
            residual = AUVMPC_FABS(ws->rhs[k + 1]);
            /* A new direction that vanishes against the product it came from is the "happy
             * breakdown": the Krylov space is invariant and the solution exact. (Compared with
             * ||A v_k||, not with ||b||, so that scaling b alone changes nothing.) */
            if (!(hnext > AUVMPC_EPS * product_norm) || residual <= tolerance * bnorm) {
                break;
            }
            for (i = 0; i < n; ++i) {
                vnext[i] /= hnext;
            }
        }
        if (m > 0 && !back_substitute(ws, m)) {
            return AUVMPC_STATUS_NON_FINITE;
        }
    }
    /* x = x0 + V y; from zero, the first term is 0 + y_0 v_0, as if x had been zeroed. Formed
     * in basis column m first (the last Arnoldi direction, dead once y is solved; m <= kmax,
     * so the column exists): a sum of finite terms can still overflow (a nearly singular
     * A gives a y near the limit), and x must stay untouched when the result is refused. */
    if (m > 0) {
        auvmpc_real *sum = &ws->basis[m * AUVMPC_GMRES_DIM_MAX];
        int j = 0;
        if (from_zero) {
            const auvmpc_real y0 = ws->rhs[0];
            for (i = 0; i < n; ++i) {
                sum[i] = AUVMPC_R(0.0) + y0 * v0[i];
            }
            j = 1;
        } else {
            for (i = 0; i < n; ++i) {
                sum[i] = x[i];
            }
        }
        for (; j < m; ++j) {
            const auvmpc_real *vj = &ws->basis[j * AUVMPC_GMRES_DIM_MAX];
            for (i = 0; i < n; ++i) {
                sum[i] += ws->rhs[j] * vj[i];
            }
        }
        if (!auvmpc_all_finite(sum, n)) {
            return AUVMPC_STATUS_NON_FINITE;
        }
        for (i = 0; i < n; ++i) {
            x[i] = sum[i];
        }
    } else if (from_zero) {
        for (i = 0; i < n; ++i) {
            x[i] = AUVMPC_R(0.0);
        }
    }
    /* The residuals are published only on success: a failed call leaves history untouched.
     * They are not kept during the iteration (a stack array of KMAX_MAX + 1 values): residual
     * j + 1 was |rhs[j + 1]| with rhs[j + 1] = -sin_j rhs[j] (givens_step), a chain from
     * rhs[0] = beta that the same products in the same order recompute bit for bit. */
    if (history != NULL) {
        auvmpc_real r = beta;
        history[0] = beta;
        for (k = 1; k <= kmax; ++k) {
            if (k <= m) {
                r = -ws->givens_sin[k - 1] * r;
                history[k] = AUVMPC_FABS(r);
            } else {
                history[k] = residual;
            }
        }
    }
    if (report != NULL) {
        report->iterations = m;
        report->operator_calls = from_zero ? m : m + 1;
        report->initial_residual = beta;
        report->residual = residual;
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_gmres_solve(auvmpc_gmres_workspace *ws, int n, auvmpc_gmres_operator op,
                                 void *context, const auvmpc_real *b, auvmpc_real *x, int kmax,
                                 auvmpc_real tolerance, auvmpc_gmres_report *report,
                                 auvmpc_real *history)
{
    int zero;
    if (!arguments_ok(ws, n, op, b, x, kmax, tolerance)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    zero = all_zero(x, n); /* a zero x is finite */
    if (!auvmpc_all_finite(b, n) || (!zero && !auvmpc_all_finite(x, n))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    return auvmpc_gmres_solve_core(ws, n, op, context, b, x, kmax, tolerance, report, history,
                                   zero);
}

typedef struct dense_operator {
    const auvmpc_real *matrix;
    int n;
} dense_operator;

static void dense_product(void *context, const auvmpc_real *v, auvmpc_real *out)
{
    const dense_operator *d = (const dense_operator *)context;
    int i;
    for (i = 0; i < d->n; ++i) {
        out[i] = dot(&d->matrix[i * d->n], v, d->n);
    }
}

auvmpc_status auvmpc_gmres_solve_dense(auvmpc_gmres_workspace *ws, int n,
                                       const auvmpc_real *matrix, const auvmpc_real *b,
                                       auvmpc_real *x, int kmax, auvmpc_real tolerance,
                                       auvmpc_gmres_report *report, auvmpc_real *history)
{
    dense_operator d;
    if (matrix == NULL || n < 1 || n > AUVMPC_GMRES_DIM_MAX) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!auvmpc_all_finite(matrix, n * n)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    d.matrix = matrix;
    d.n = n;
    return auvmpc_gmres_solve(ws, n, dense_product, &d, b, x, kmax, tolerance, report, history);
}
