/* A minimal test harness for the C tests: checks count failures and name the line. */
#ifndef AUVMPC_TEST_CHECK_H
#define AUVMPC_TEST_CHECK_H

#include <math.h>
#include <stdio.h>

#include "auvmpc/config.h"
#include "auvmpc/estimator.h"

/* Per translation unit: each test file counts its own failures. The shared fixture
 * (fixture.c) has its own counter, which check_report() adds through fixture_failures(). */
static int check_failures = 0;
int fixture_failures(void);

#define CHECK(cond)                                                                     \
    do {                                                                                \
        if (!(cond)) {                                                                  \
            ++check_failures;                                                           \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);    \
        }                                                                               \
    } while (0)

/* |a - b| <= tol, printing both values on failure. */
#define CHECK_CLOSE(a, b, tol)                                                          \
    do {                                                                                \
        double check_a_ = (double)(a), check_b_ = (double)(b);                          \
        if (!(fabs(check_a_ - check_b_) <= (double)(tol))) {                            \
            ++check_failures;                                                           \
            fprintf(stderr, "%s:%d: CHECK_CLOSE failed: %s = %.9g, %s = %.9g, tol %.3g\n", \
                    __FILE__, __LINE__, #a, check_a_, #b, check_b_, (double)(tol));     \
        }                                                                               \
    } while (0)

#define CHECK_STATUS(call, expected)                                                    \
    do {                                                                                \
        int check_s_ = (int)(call);                                                     \
        if (check_s_ != (int)(expected)) {                                              \
            ++check_failures;                                                           \
            fprintf(stderr, "%s:%d: %s returned %d, expected %d\n", __FILE__, __LINE__, \
                    #call, check_s_, (int)(expected));                                  \
        }                                                                               \
    } while (0)

/* static inline: fixture.c includes this header without reporting, and an unused inline
 * function is no warning. */
static inline int check_report(const char *name)
{
    const int failures = check_failures + fixture_failures();
    if (failures == 0) {
        printf("%s [%s]: all checks passed\n", name, AUVMPC_REAL_NAME);
        return 0;
    }
    printf("%s [%s]: %d checks failed\n", name, AUVMPC_REAL_NAME, failures);
    return 1;
}

/* The current of an estimator as the scheduler takes it: NULL until the estimator has a sample
 * (no current known), else its (north, east), in a buffer of its own. */
static inline const auvmpc_real *check_current_of(const auvmpc_estimator *estimator)
{
    static auvmpc_real current[2];
    if (estimator->samples == 0u) {
        return NULL;
    }
    current[0] = estimator->north;
    current[1] = estimator->east;
    return current;
}
#define CURRENT_OF(estimator) check_current_of(estimator)

#endif
