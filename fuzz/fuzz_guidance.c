/* Harness of guidance and the waypoint manager (guidance.h). Decodes: a mission (Table 2 or a
 * generated one with up to 3 waypoints perturbed, count sometimes out of range), the acceptance
 * radius, guidance settings (law, lookahead, far ratio, min speed), then up to 24 steps, each a
 * time and a position: inside the target's circle, past the target, off the leg, or anything.
 * Asserts: validate and init agree, a refused init leaves the manager untouched, a refused step
 * writes nothing and changes nothing; on OK the reference is finite and wrapped, the active
 * waypoint only moves forward, by at most one per step, completion is sticky and reported
 * as MISSION_COMPLETE; arrival records and the active leg are consistent. */
#include "fuzz_decode.h"

static void check_leg(const auvmpc_guidance_leg *leg)
{
    FZ_CHECK(fz_finite(leg->along) && fz_finite(leg->cross));
    FZ_CHECK(fz_finite(leg->length) && leg->length > AUVMPC_R(0.0));
    FZ_CHECK(fz_finite(leg->distance) && leg->distance >= AUVMPC_R(0.0));
    FZ_CHECK(fz_wrapped(leg->course));
}

static void check_ref(const auvmpc_guidance_ref *ref)
{
    check_leg(&ref->leg);
    FZ_CHECK(fz_wrapped(ref->chi_d) && fz_wrapped(ref->psi_d));
    FZ_CHECK(ref->beta >= -AUVMPC_PI * AUVMPC_R(0.5) && ref->beta <= AUVMPC_PI * AUVMPC_R(0.5));
}

static void decode_settings(fz_reader *r, auvmpc_guidance_settings *g)
{
    FZ_MUST(auvmpc_guidance_settings_default(g));
    if (fz_pick(r, 2) == 1) {
        g->law = fz_int(r, 0, 1);
        g->lookahead = fz_real(r, AUVMPC_R(20.0));
        g->lookahead_far_ratio = fz_range(r, AUVMPC_R(0.05), AUVMPC_R(1.0));
        g->min_speed = fz_real(r, g->min_speed);
    }
}

/* The pure functions on one leg of the mission. */
static void check_pure(fz_reader *r, const auvmpc_guidance_settings *g,
                       const auvmpc_guidance_waypoint *from, const auvmpc_guidance_waypoint *to,
                       const auvmpc_real x[AUVMPC_NX])
{
    auvmpc_guidance_leg leg, leg_copy;
    auvmpc_guidance_ref ref, ref_copy;
    auvmpc_status_detail detail;
    auvmpc_real w, w_copy;
    const auvmpc_real angle = fz_real(r, AUVMPC_R(7.0));
    auvmpc_status s, v;
    memset(&w, 0x5a, sizeof w);
    w_copy = w;
    s = auvmpc_guidance_wrap_angle(angle, &w);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(NON_FINITE));
    FZ_CHECK(s == AUVMPC_STATUS_OK ? fz_wrapped(w) : FZ_SAME(w, w_copy));
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_guidance_settings_validate(g, &detail);
    fz_check_detail(v, &detail);
    FZ_EXPECT(v, FZ_ST(OK) | FZ_REJECTS);
    memset(&leg, 0x5a, sizeof leg);
    leg_copy = leg;
    s = auvmpc_guidance_leg_geometry(from, to, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        check_leg(&leg);
    } else {
        FZ_CHECK(FZ_SAME(leg, leg_copy));
    }
    memset(&ref, 0x5a, sizeof ref);
    ref_copy = ref;
    s = auvmpc_guidance_compute(g, from, to, x, &ref);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        FZ_CHECK(v == AUVMPC_STATUS_OK);
        check_ref(&ref);
    } else {
        FZ_CHECK(FZ_SAME(ref, ref_copy));
    }
}

/* A position for the active leg: near the target, past it, off the leg, or anything. */
static void decode_position(fz_reader *r, const auvmpc_guidance_manager *m,
                            auvmpc_real x[AUVMPC_NX])
{
    const auvmpc_guidance_waypoint *to = &m->waypoints[m->active];
    const auvmpc_guidance_waypoint *from = &m->waypoints[m->active - 1];
    const int where = fz_pick(r, 5);
    const auvmpc_real f = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(1.2));
    auvmpc_real x0[AUVMPC_NX];
    fz_initial_state(x0);
    x0[AUVMPC_X] = from->x + f * (to->x - from->x);
    x0[AUVMPC_Y] = from->y + f * (to->y - from->y);
    if (where == 0) {
        x0[AUVMPC_X] = to->x + fz_range(r, -m->acceptance_radius, m->acceptance_radius);
        x0[AUVMPC_Y] = to->y;
    } else if (where == 1) {
        x0[AUVMPC_Y] += fz_range(r, AUVMPC_R(-80.0), AUVMPC_R(80.0));
    }
    if (where == 4) {
        fz_state(r, x0, x);
    } else {
        memcpy(x, x0, sizeof x0);
        x[AUVMPC_PSI] = fz_range(r, -AUVMPC_PI, AUVMPC_PI);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static auvmpc_guidance_manager m, copy;
    auvmpc_guidance_waypoint w[FZ_MISSION_MAX];
    auvmpc_guidance_settings g;
    auvmpc_guidance_output out, out_copy;
    auvmpc_guidance_leg leg, leg_copy;
    auvmpc_status_detail detail;
    auvmpc_real x[AUVMPC_NX], t, radius, when;
    fz_reader rd, *r = &rd;
    int count, steps, k, reached, missed;
    auvmpc_status s, v;
    fz_begin(r, data, size);
    count = fz_pick(r, 4) == 0 ? fz_table2(w) : fz_mission(r, w);
    radius = fz_real(r, AUVMPC_R(25.0));
    decode_settings(r, &g);
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_guidance_mission_validate(w, count, radius, &detail);
    fz_check_detail(v, &detail);
    memset(&m, 0x5a, sizeof m);
    copy = m;
    s = auvmpc_guidance_manager_init(&m, w, count, radius);
    FZ_CHECK(s == v);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(m, copy));
        return 0;
    }
    FZ_CHECK(m.count == count && m.active == 1 && m.complete == 0);
    FZ_CHECK(auvmpc_guidance_manager_check(&m) == AUVMPC_STATUS_OK);
    decode_position(r, &m, x);
    check_pure(r, &g, &w[0], &w[1], x);
    t = w[0].t;
    steps = 1 + fz_pick(r, 24);
    for (k = 0; k < steps; ++k) {
        const int active = m.active, complete = m.complete;
        t = fz_pick(r, 8) == 7 ? fz_real(r, t) : t + fz_range(r, AUVMPC_R(0.0), AUVMPC_R(40.0));
        decode_position(r, &m, x);
        copy = m;
        memset(&out, 0x5a, sizeof out);
        out_copy = out;
        s = auvmpc_guidance_manager_step(&m, &g, t, x, &out);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(MISSION_COMPLETE) | FZ_REJECTS);
        if (fz_is_rejection(s)) {
            FZ_CHECK(FZ_SAME(out, out_copy) && FZ_SAME(m, copy));
            continue;
        }
        check_ref(&out.ref);
        FZ_CHECK(out.active == m.active && m.active >= 1 && m.active < m.count);
        FZ_CHECK(m.active == active || (m.active == active + 1 && out.switched));
        FZ_CHECK(fz_is_flag(out.switched) && fz_is_flag(out.missed) && fz_is_flag(out.complete));
        FZ_CHECK(!out.missed || out.switched);
        FZ_CHECK(out.complete == (s == AUVMPC_STATUS_MISSION_COMPLETE));
        FZ_CHECK(!complete || out.complete);
    }
    /* the records of every waypoint (and one past the end) */
    for (k = -1; k <= m.count; ++k) {
        memset(&when, 0x5a, sizeof when);
        reached = missed = 0x5a5a;
        s = auvmpc_guidance_manager_arrival(&m, k, &reached, &when, &missed);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        if (s == AUVMPC_STATUS_OK) {
            FZ_CHECK(k >= 0 && k < m.count);
            FZ_CHECK(fz_is_flag(reached) && fz_is_flag(missed) && fz_finite(when));
            FZ_CHECK(reached || (!(when < AUVMPC_R(0.0) || when > AUVMPC_R(0.0)) && !missed));
            FZ_CHECK(k == 0 || k >= m.active || reached);
        } else {
            FZ_CHECK(reached == 0x5a5a && missed == 0x5a5a);
        }
    }
    memset(&leg, 0x5a, sizeof leg);
    leg_copy = leg;
    s = auvmpc_guidance_manager_active_leg(&m, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
    if (s == AUVMPC_STATUS_OK) {
        check_leg(&leg);
    } else {
        FZ_CHECK(FZ_SAME(leg, leg_copy));
    }
    return 0;
}
