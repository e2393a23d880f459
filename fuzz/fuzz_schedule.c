/* Harness of the arrival-time scheduler (schedule.h): one plan from a request decoded from
 * bytes, the same plan spread over job steps, then the periodic scheduler stepping along a
 * mission with feedback observations. Decodes: up to 3 settings of the preset changed; a request
 * around a 300 m, 170 s leg at 1.6 m/s with a current and (sometimes) a turn of fuzzed geometry;
 * the job's chunk; for the scheduler: up to 8 steps, each a time, a position and a current.
 * Asserts: an allowed status; a refused plan writes nothing; a plan is finite with its thrust in
 * the model's bounds, feasible exactly when OK; the job reaches the byte-identical plan and then
 * only repeats its status; refused scheduler calls change nothing; the thrust factor stays in
 * its range. */
#include "fuzz_decode.h"

static void check_plan(const auvmpc_schedule_plan *plan, const auvmpc_model_params *p,
                       auvmpc_status s)
{
    FZ_CHECK(fz_finite(plan->thrust) && plan->thrust >= p->F_T_min && plan->thrust <= p->F_T_max);
    FZ_CHECK(fz_finite(plan->surge_speed) && fz_finite(plan->covered));
    FZ_CHECK(fz_finite(plan->distance) && fz_finite(plan->time_left));
    FZ_CHECK(plan->reason >= 0 && plan->reason <= 3);
    FZ_CHECK(plan->feasible == (plan->reason == AUVMPC_SCHEDULE_ON_TIME));
    FZ_CHECK((s == AUVMPC_STATUS_OK) == (plan->feasible == 1));
    FZ_CHECK(plan->simulations >= 0 && plan->simulations <= AUVMPC_SCHEDULE_BISECTIONS_MAX + 3);
}

static void decode_request(fz_reader *r, auvmpc_schedule_request *q)
{
    memset(q, 0, sizeof *q);
    q->distance = fz_real(r, AUVMPC_R(300.0));
    q->time_left = fz_real(r, AUVMPC_R(170.0));
    q->surge_speed = fz_real(r, AUVMPC_R(1.6));
    q->current_along = fz_real(r, AUVMPC_R(0.1));
    q->current_cross = fz_real(r, AUVMPC_R(0.1));
    q->target = fz_int(r, 1, 8);
    q->turn.mode = fz_pick(r, 2) == 0 ? 0 : fz_int(r, 1, 2);
    if (q->turn.mode != 0) {
        q->turn.radius_speed = fz_real(r, AUVMPC_R(20.0));
        q->turn.min_speed = fz_real(r, AUVMPC_R(1.0));
        q->turn.heading = fz_range(r, -AUVMPC_PI, AUVMPC_PI);
        q->turn.dpsi = fz_range(r, AUVMPC_R(0.0), AUVMPC_PI);
        q->turn.cross = fz_real(r, AUVMPC_R(30.0));
        q->turn.left = fz_real(r, AUVMPC_R(60.0));
        q->turn.lookahead = fz_real(r, AUVMPC_R(20.0));
        q->turn.far_ratio = fz_range(r, AUVMPC_R(0.05), AUVMPC_R(1.0));
        q->turn.speed_loss = fz_range(r, AUVMPC_R(0.0), AUVMPC_R(0.1));
        q->turn.counted = fz_real(r, AUVMPC_R(20.0));
    }
}

static void check_one_plan(fz_reader *r, const auvmpc_model *m, const auvmpc_schedule_settings *st)
{
    static auvmpc_schedule_job job, job_copy;
    auvmpc_schedule_request q;
    auvmpc_schedule_plan plan, plan_copy;
    const int chunk = fz_int(r, 1, 8);
    int i, done = 0;
    auvmpc_status s, sj;
    decode_request(r, &q);
    memset(&plan, 0x5a, sizeof plan);
    plan_copy = plan;
    s = auvmpc_schedule_compute(m, st, &q, &plan);
    FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(SCHEDULE_INFEASIBLE) | FZ_REJECTS);
    if (fz_is_rejection(s)) {
        FZ_CHECK(FZ_SAME(plan, plan_copy));
    } else {
        check_plan(&plan, &m->p, s);
        FZ_CHECK(q.turn.mode != 0 || FZ_SAME(plan.distance, q.distance));
        FZ_CHECK(FZ_SAME(plan.time_left, q.time_left) && plan.target == q.target);
    }
    memset(&job, 0x5a, sizeof job);
    job_copy = job;
    sj = auvmpc_schedule_job_start(&job, m, st, &q);
    FZ_EXPECT(sj, FZ_ST(OK) | FZ_REJECTS);
    FZ_CHECK((sj == AUVMPC_STATUS_OK) == !fz_is_rejection(s));
    if (sj != AUVMPC_STATUS_OK) {
        FZ_CHECK(FZ_SAME(job, job_copy));
        return;
    }
    for (i = 0; i < 2 * (AUVMPC_SCHEDULE_BISECTIONS_MAX + 3) && !done; ++i) {
        job_copy = job;
        sj = auvmpc_schedule_job_step(&job, m, chunk, &done);
        FZ_EXPECT(sj, FZ_ST(OK) | FZ_ST(SCHEDULE_INFEASIBLE) | FZ_ST(INVALID_ARGUMENT));
        if (sj == AUVMPC_STATUS_INVALID_ARGUMENT) {
            FZ_CHECK(chunk < 1 && FZ_SAME(job, job_copy));
            return;
        }
        FZ_CHECK(fz_is_flag(done));
    }
    FZ_CHECK(done);
    FZ_CHECK(sj == s && FZ_SAME(job.plan, plan));
    FZ_CHECK(auvmpc_schedule_job_step(&job, m, 1, &done) == s && done == 1);
}

static void check_scheduler(fz_reader *r, const auvmpc_model *m,
                            const auvmpc_schedule_settings *st)
{
    static auvmpc_schedule sc, copy;
    static auvmpc_guidance_manager mg;
    auvmpc_guidance_waypoint w[FZ_MISSION_MAX];
    auvmpc_guidance_settings g;
    auvmpc_guidance_output gout;
    auvmpc_schedule_request q, q_copy;
    auvmpc_real x[AUVMPC_NX], current[2], t = AUVMPC_R(0.0);
    const int count = fz_table2(w);
    const int steps = 1 + fz_pick(r, 8);
    int k, due, updated;
    auvmpc_status s;
    FZ_MUST(auvmpc_guidance_manager_init(&mg, w, count, AUVMPC_R(25.0)));
    FZ_MUST(auvmpc_guidance_settings_default(&g));
    FZ_MUST(auvmpc_schedule_init(&sc));
    fz_initial_state(x);
    for (k = 0; k < steps; ++k) {
        const auvmpc_real *est = fz_pick(r, 4) == 3 ? NULL : current;
        t = fz_pick(r, 8) == 7 ? fz_real(r, t) : t + fz_range(r, AUVMPC_R(0.0), AUVMPC_R(30.0));
        x[AUVMPC_X] = fz_real(r, w[mg.active].x - AUVMPC_R(30.0));
        x[AUVMPC_Y] = fz_real(r, w[mg.active].y);
        x[AUVMPC_U] = fz_real(r, AUVMPC_R(1.6));
        x[AUVMPC_R] = fz_real(r, AUVMPC_R(0.01));
        current[0] = fz_real(r, AUVMPC_R(-0.18));
        current[1] = fz_real(r, AUVMPC_R(-0.07));
        (void)auvmpc_guidance_manager_step(&mg, &g, t, x, &gout);
        due = 0x5a5a;
        s = auvmpc_schedule_is_due(&sc, st, &mg, t, &due);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        FZ_CHECK(s == AUVMPC_STATUS_OK ? fz_is_flag(due) : due == 0x5a5a);
        memset(&q, 0x5a, sizeof q);
        q_copy = q;
        s = auvmpc_schedule_request_build(st, &mg, t, x, est, &q);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(MISSION_COMPLETE) | FZ_REJECTS);
        if (s == AUVMPC_STATUS_OK) {
            FZ_CHECK(fz_finite(q.distance) && fz_finite(q.time_left) &&
                     fz_finite(q.surge_speed) && fz_finite(q.current_along) &&
                     fz_finite(q.current_cross) && q.target == mg.active);
        } else {
            FZ_CHECK(FZ_SAME(q, q_copy));
        }
        copy = sc;
        updated = 0x5a5a;
        s = auvmpc_schedule_step(&sc, m, st, &mg, t, x, est, &updated);
        FZ_EXPECT(s, FZ_ST(OK) | FZ_ST(SCHEDULE_INFEASIBLE) | FZ_ST(MISSION_COMPLETE) |
                         FZ_REJECTS);
        if (s == AUVMPC_STATUS_OK || s == AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
            FZ_CHECK(fz_is_flag(updated) && (s == AUVMPC_STATUS_OK || updated));
            if (updated) {
                check_plan(&sc.plan, &m->p, s);
            }
        } else {
            FZ_CHECK(updated == 0x5a5a && FZ_SAME(sc, copy));
        }
        copy = sc;
        s = auvmpc_schedule_observe(&sc, m, st, t, x[AUVMPC_U], x[AUVMPC_R],
                                    fz_real(r, sc.plan.thrust));
        FZ_EXPECT(s, FZ_ST(OK) | FZ_REJECTS);
        if (s != AUVMPC_STATUS_OK) {
            FZ_CHECK(FZ_SAME(sc, copy));
        }
        FZ_CHECK(fz_finite(sc.thrust_factor) &&
                 sc.thrust_factor >= AUVMPC_SCHEDULE_THRUST_FACTOR_MIN * AUVMPC_R(0.999) &&
                 sc.thrust_factor <= AUVMPC_SCHEDULE_THRUST_FACTOR_MAX * AUVMPC_R(1.001));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static auvmpc_model model;
    auvmpc_schedule_settings st;
    auvmpc_status_detail detail;
    fz_reader r;
    int i, changes;
    auvmpc_status v;
    fz_begin(&r, data, size);
    fz_model(&model);
    FZ_MUST(auvmpc_schedule_settings_default((auvmpc_preset)fz_pick(&r, 2), &st));
    changes = fz_pick(&r, 4);
    for (i = 0; i < changes; ++i) {
        fz_mutate_schedule(&r, &st);
    }
    memset(&detail, 0x5a, sizeof detail);
    v = auvmpc_schedule_settings_validate(&st, &detail);
    fz_check_detail(v, &detail);
    FZ_EXPECT(v, FZ_ST(OK) | FZ_REJECTS);
    check_one_plan(&r, &model, &st);
    if (fz_pick(&r, 2) == 0) {
        check_scheduler(&r, &model, &st);
    }
    return 0;
}
