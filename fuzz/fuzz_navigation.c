/* Harness of the navigation filter (navigation.h) and the current estimator (estimator.h).
 * Decodes: up to 3 filter settings changed (gate_reset mostly small, so that a run of outliers
 * reaches the gate's reset path); a start state and water track around Table 2's; then up to
 * 12 periods, each a prediction (inputs in bounds, dt) and a correction by a navigation state
 * or by raw sensors (validity flags, values near the truth, outliers that the gate rejects,
 * non-finite readings); then an estimator with its time constant and up to 8 DVL samples.
 * Asserts: validate and init agree; a refused call changes nothing (memcmp of the filter or
 * estimator); after every accepted call the state is finite, the covariance exactly symmetric
 * with its diagonal in (0, 1e12] (the floor and ceiling navigation_update.c keeps), the
 * rejection runs below gate_reset, the counters never go back; the estimate is finite; the
 * estimator's current stays finite and bounded. */
#include "fuzz_decode.h"

static void check_filter(const auvmpc_navigation *f, const auvmpc_navigation *before)
{
    int i, j;
    FZ_CHECK(fz_all_finite(f->s, AUVMPC_NAV_NS));
    for (i = 0; i < AUVMPC_NAV_NS; ++i) {
        const auvmpc_real d = f->P[i * AUVMPC_NAV_NS + i];
        FZ_CHECK(fz_finite(d) && d > AUVMPC_R(0.0) && d <= AUVMPC_R(1.0e12));
        for (j = 0; j < AUVMPC_NAV_NS; ++j) {
            FZ_CHECK(fz_finite(f->P[i * AUVMPC_NAV_NS + j]));
            FZ_CHECK(FZ_SAME(f->P[i * AUVMPC_NAV_NS + j], f->P[j * AUVMPC_NAV_NS + i]));
        }
    }
    for (i = 0; i < AUVMPC_NAV_CHANNELS; ++i) {
        FZ_CHECK(f->rejected_run[i] >= 0 && f->rejected_run[i] < f->settings.gate_reset);
    }
    FZ_CHECK(f->accepted >= before->accepted && f->rejected >= before->rejected);
}

/* A reading near @p truth, an outlier (a jump the gate should refuse), or an edge case. */
static auvmpc_real reading(fz_reader *r, auvmpc_real truth, auvmpc_real outlier)
{
    switch (fz_pick(r, 4)) {
    case 2: return truth + outlier * fz_range(r, AUVMPC_R(-1.0), AUVMPC_R(1.0));
    case 3: return fz_real(r, truth);
    default: return truth;
    }
}

static void correct(fz_reader *r, auvmpc_navigation *f, const auvmpc_real truth[AUVMPC_NX],
                    const auvmpc_real water[2])
{
    static auvmpc_navigation copy;
    auvmpc_status s;
    copy = *f;
    if (fz_pick(r, 2) == 0) {
        auvmpc_real x[AUVMPC_NX], w[2];
        const int with_water = fz_pick(r, 2);
        x[AUVMPC_X] = reading(r, truth[AUVMPC_X], AUVMPC_R(500.0));
        x[AUVMPC_Y] = reading(r, truth[AUVMPC_Y], AUVMPC_R(500.0));
        x[AUVMPC_PSI] = reading(r, truth[AUVMPC_PSI], AUVMPC_R(3.0));
        x[AUVMPC_U] = reading(r, truth[AUVMPC_U], AUVMPC_R(5.0));
        x[AUVMPC_V] = reading(r, truth[AUVMPC_V], AUVMPC_R(5.0));
        x[AUVMPC_R] = reading(r, truth[AUVMPC_R], AUVMPC_R(1.0));
        w[0] = reading(r, water[0], AUVMPC_R(5.0));
        w[1] = reading(r, water[1], AUVMPC_R(5.0));
        s = auvmpc_navigation_correct_state(f, x, with_water ? w : NULL);
    } else {
        auvmpc_navigation_sensors z;
        memset(&z, 0, sizeof z);
        z.position_valid = fz_int(r, 0, 1);
        z.bottom_valid = fz_int(r, 0, 1);
        z.water_valid = fz_int(r, 0, 1);
        z.position[0] = reading(r, truth[AUVMPC_X], AUVMPC_R(500.0));
        z.position[1] = reading(r, truth[AUVMPC_Y], AUVMPC_R(500.0));
        z.heading = reading(r, truth[AUVMPC_PSI], AUVMPC_R(3.0));
        z.yaw_rate = reading(r, truth[AUVMPC_R], AUVMPC_R(1.0));
        z.bottom_velocity[0] = reading(r, truth[AUVMPC_U], AUVMPC_R(5.0));
        z.bottom_velocity[1] = reading(r, truth[AUVMPC_V], AUVMPC_R(5.0));
        z.water_velocity[0] = reading(r, water[0], AUVMPC_R(5.0));
        z.water_velocity[1] = reading(r, water[1], AUVMPC_R(5.0));
        s = auvmpc_navigation_correct_sensors(f, &z);
    }
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(*f, copy));
    } else {
        check_filter(f, &copy);
    }
}

static void check_navigation(fz_reader *r, const auvmpc_model *model)
{
    static auvmpc_navigation f, copy;
    auvmpc_navigation_settings ns;
    auvmpc_status_detail detail;
    auvmpc_real truth[AUVMPC_NX], water[2], in[AUVMPC_NU], state[AUVMPC_NX], current[2];
    const int changes = fz_pick(r, 4);
    int i, periods;
    auvmpc_status s, v;
    FZ_MUST(auvmpc_navigation_settings_default(&ns));
    for (i = 0; i < changes; ++i) {
        fz_mutate_navigation(r, &ns);
    }
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_navigation_settings_validate(&ns, &detail);
    fz_check_detail(v, &detail);
    memset(&f, 0x5a, sizeof f);
    copy = f;
    s = auvmpc_navigation_init(&f, &ns);
    FZ_CHECK(s == v);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(f, copy));
        return;
    }
    fz_initial_state(truth);
    water[0] = AUVMPC_R(1.98);
    water[1] = AUVMPC_R(0.08);
    {
        auvmpc_real x0[AUVMPC_NX], w0[2];
        const int with_water = fz_pick(r, 2);
        fz_state(r, truth, x0);
        w0[0] = fz_real(r, water[0]);
        w0[1] = fz_real(r, water[1]);
        copy = f;
        s = auvmpc_navigation_start(&f, x0, with_water ? w0 : NULL);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        if (s != AUVMPC_STATUS_OK) {
            FZ_CHECK(FZ_SAME(f, copy));
            FZ_MUST(auvmpc_navigation_start(&f, truth, water));
        }
        check_filter(&f, &copy);
    }
    periods = 1 + fz_pick(r, 12);
    for (i = 0; i < periods; ++i) {
        const auvmpc_real dt = fz_pick(r, 8) == 7 ? fz_real(r, AUVMPC_R(0.1)) : AUVMPC_R(0.1);
        fz_inputs(r, &model->p, in);
        copy = f;
        s = auvmpc_navigation_predict(&f, model, in, dt);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        if (s != AUVMPC_STATUS_OK) {
            FZ_CHECK(FZ_SAME(f, copy));
        } else {
            check_filter(&f, &copy);
        }
        /* the truth moves on straight ahead */
        truth[AUVMPC_X] += truth[AUVMPC_U] * AUVMPC_R(0.1);
        correct(r, &f, truth, water);
    }
    memset(current, 0x5a, sizeof current);
    s = auvmpc_navigation_estimate(&f, state, fz_pick(r, 2) ? current : NULL);
    FZ_MUST(s);
    FZ_CHECK(fz_all_finite(state, AUVMPC_NX));
}

static void check_estimator(fz_reader *r)
{
    static auvmpc_estimator e, copy;
    auvmpc_estimator_settings es;
    auvmpc_real g[2], w[2];
    const int samples = 1 + fz_pick(r, 8);
    int k;
    auvmpc_status s, v;
    es.time_constant = fz_real(r, AUVMPC_R(30.0));
    v = auvmpc_estimator_settings_validate(&es, NULL);
    memset(&e, 0x5a, sizeof e);
    copy = e;
    s = auvmpc_estimator_init(&e, &es);
    FZ_CHECK(s == v);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(e, copy));
        return;
    }
    for (k = 0; k < samples; ++k) {
        const auvmpc_real dt = fz_real(r, AUVMPC_R(0.1));
        const auvmpc_real psi = fz_real(r, AUVMPC_R(0.5));
        g[0] = fz_real(r, AUVMPC_R(1.7));
        g[1] = fz_real(r, AUVMPC_R(0.1));
        w[0] = fz_real(r, AUVMPC_R(1.6));
        w[1] = fz_real(r, AUVMPC_R(-0.05));
        copy = e;
        s = auvmpc_estimator_update(&e, dt, psi, g, w);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        if (s != AUVMPC_STATUS_OK) {
            FZ_CHECK(FZ_SAME(e, copy));
        } else {
            /* a convex combination of samples of at most 2 sqrt(2) SPEED_MAX */
            const auvmpc_real limit = AUVMPC_R(3.0) * AUVMPC_ESTIMATOR_SPEED_MAX;
            FZ_CHECK(fz_finite(e.north) && fz_finite(e.east));
            FZ_CHECK(AUVMPC_FABS(e.north) <= limit && AUVMPC_FABS(e.east) <= limit);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static auvmpc_model model;
    fz_reader r;
    fz_begin(&r, data, size);
    fz_model(&model);
    check_navigation(&r, &model);
    check_estimator(&r);
    return 0;
}
