/* The current estimator (estimator.h): the first sample taken as is, the decay of a bias with
 * the time constant while the vehicle turns, garbage samples rejected without a change, the
 * settings, and a gap of hours. */
#include <string.h>

#include "auvmpc/estimator.h"
#include "check.h"
#include "fixture.h"

/* What the last validate call refused. */
static auvmpc_status_detail detail;

static void test_estimator(void)
{
    auvmpc_estimator est, before;
    const double cn = 0.194 * cos(-2.740167), ce = 0.194 * sin(-2.740167); /* -157 deg */
    volatile auvmpc_real zero = 0;
    auvmpc_real g[2], w[2];
    double psi = 0.0, e10 = 0.0;
    int k;
    CHECK_STATUS(auvmpc_estimator_init(&est, &fixture_tau30), AUVMPC_STATUS_OK);
    CHECK(est.samples == 0u);
    /* A biased first sample (+0.1 m/s north), then true samples while the vehicle turns: the
     * estimate decays to the truth with the time constant. */
    for (k = 0; k < 6000; ++k) { /* 600 s at 0.1 s = 20 tau */
        const double bias = k == 0 ? 0.1 : 0.0;
        const double c = cos(psi), s = sin(psi);
        /* Body current = R(psi)^T c; ground = water + body current. */
        w[0] = AUVMPC_R(1.8);
        w[1] = AUVMPC_R(0.05);
        g[0] = (auvmpc_real)(1.8 + c * (cn + bias) + s * ce);
        g[1] = (auvmpc_real)(0.05 - s * (cn + bias) + c * ce);
        CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), (auvmpc_real)psi, g, w),
                     AUVMPC_STATUS_OK);
        if (k == 0) {
            CHECK_CLOSE(est.north, cn + 0.1, FIXTURE_EST_TOL * 10.0); /* first sample taken as is */
        }
        if (k == 300) { /* 30 s = one time constant after the first sample */
            e10 = (double)est.north - cn;
        }
        /* Every 1000th sample is garbage: rejected, the state untouched. */
        if (k % 1000 == 500) {
            before = est;
            g[0] = zero / zero;
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            g[0] = AUVMPC_R(1.0);
            w[1] = AUVMPC_R(1.0) / zero;
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            w[1] = AUVMPC_R(500.0);
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), 0, g, w),
                         AUVMPC_STATUS_OUT_OF_DOMAIN);
            w[1] = 0;
            CHECK_STATUS(auvmpc_estimator_update(&est, zero / zero, 0, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(0.1), zero / zero, g, w),
                         AUVMPC_STATUS_NON_FINITE);
            CHECK_STATUS(auvmpc_estimator_update(&est, 0, 0, g, w),
                         AUVMPC_STATUS_OUT_OF_DOMAIN);
            CHECK(memcmp(&est, &before, sizeof est) == 0);
        }
        psi += 0.01;
    }
    /* After one time constant e^-1 of the bias is left. */
    CHECK_CLOSE(e10, 0.1 * exp(-1.0), 1e-4);
    CHECK_CLOSE(est.north, cn, 1e-5);
    CHECK_CLOSE(est.east, ce, 1e-5);
    {
        auvmpc_estimator_settings tau;
        CHECK_STATUS(auvmpc_estimator_settings_default(&tau), AUVMPC_STATUS_OK);
        CHECK_CLOSE(tau.time_constant, 30.0, 0.0);
        tau.time_constant = 0;
        CHECK_STATUS(auvmpc_estimator_settings_validate(&tau, &detail),
                     AUVMPC_STATUS_OUT_OF_DOMAIN);
        CHECK(detail.field == AUVMPC_FIELD_ESTIMATOR_TIME_CONSTANT &&
              detail.rule == AUVMPC_RULE_POSITIVE);
        CHECK_STATUS(auvmpc_estimator_init(&est, &tau), AUVMPC_STATUS_OUT_OF_DOMAIN);
        tau.time_constant = zero / zero;
        CHECK_STATUS(auvmpc_estimator_init(&est, &tau), AUVMPC_STATUS_NON_FINITE);
    }
    /* A gap of hours: the gain saturates at 1 instead of evaluating exp of a huge number. */
    CHECK_STATUS(auvmpc_estimator_update(&est, AUVMPC_R(1.0e6), 0, g, w),
                 AUVMPC_STATUS_OK);
    CHECK_CLOSE(est.north, (double)(g[0] - w[0]), FIXTURE_EST_TOL);
}

int main(void)
{
    test_estimator();
    return check_report("test_estimator");
}
