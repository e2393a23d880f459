#include "auvmpc/schedule.h"

#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

/* Marks initialised schedulers and estimators; a zeroed or garbage struct is refused. */
#define SCHEDULER_MAGIC 0x53434844u
#define ESTIMATOR_MAGIC 0x43555245u

/* Iterations of the steady-speed inversion. The count is fixed (no early stop) and the bracket
 * depends on the model alone, so u_d is an exactly monotone function of the thrust. 48 halvings
 * of a bracket of a few m/s reach the double epsilon; float stops changing after ~24. */
#define SPEED_BISECTIONS 48
/* Doublings of 1 m/s that search the top of the speed bracket (up to 4e9 m/s). */
#define SPEED_DOUBLINGS 32
/* RK4 step cap, as a multiple of the fastest surge time constant tau (at the top speed): one
 * tau keeps RK4 well inside its stability limit (2.8 tau) and lets 32 steps span ~100 s, long
 * enough for the speed to settle, after which the rest of the time is extrapolated at the
 * settled speed. Measured against the plant: 3 mm with 32 steps from cruise, up to 14 mm
 * from rest to full thrust (the early, large steps cross the whole transient), 5.5 cm with
 * 16 steps (tests/python/test_guidance_properties.py). */
#define STEP_PER_TAU AUVMPC_R(1.0)
/* Slack of the period clock, as a fraction of the period: absorbs the rounding of a time that
 * a caller accumulates step by step, so that a plan due at 20 s is not taken at 20.1 s. */
#define PERIOD_SLACK AUVMPC_R(1.0e-4)

static auvmpc_real clamp(auvmpc_real value, auvmpc_real lo, auvmpc_real hi)
{
    return value < lo ? lo : (value > hi ? hi : value);
}

static int is_flag(int value)
{
    return value == 0 || value == 1;
}

/* ---- settings ----------------------------------------------------------------------------- */

auvmpc_status auvmpc_schedule_settings_default(auvmpc_preset preset,
                                              auvmpc_schedule_settings *settings)
{
    auvmpc_schedule_settings s;
    if (settings == NULL || (preset != AUVMPC_PRESET_DEFAULT && preset != AUVMPC_PRESET_PAPER)) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* defined padding (see auvmpc_model_init) */
    s.period = AUVMPC_SCHEDULE_PERIOD_DEFAULT;
    s.min_surge_speed = AUVMPC_SCHEDULE_MIN_SPEED_DEFAULT;
    /* 32 steps: within 14 mm of the plant from rest to full thrust, the worst case (16 steps
     * left 5.5 cm, see STEP_PER_TAU). 24 halvings of the ~190 N thrust bracket: 1e-5 N, a few
     * hundredths of a millimetre of distance. */
    s.rk4_steps = AUVMPC_SCHEDULE_RK4_STEPS_MAX < 32 ? AUVMPC_SCHEDULE_RK4_STEPS_MAX : 32;
    s.bisection_iterations =
        AUVMPC_SCHEDULE_BISECTIONS_MAX < 24 ? AUVMPC_SCHEDULE_BISECTIONS_MAX : 24;
    /* A plan of 27 simulations over 9 control steps (0.9 s, led by that much) instead of one,
     * so that no step costs much more than another (README, embedded budget). */
    s.simulations_per_step = 3;
    s.step_period = AUVMPC_R(0.0);
    if (preset == AUVMPC_PRESET_PAPER) {
        /* Sec. 2.2 as written: "updated every 20 s by using straight-ahead simulation". */
        s.distance = AUVMPC_SCHEDULE_DISTANCE_STRAIGHT;
        s.use_current = 0;
        s.replan_at_switch = 0;
    } else {
        /* A plan made up to 20 s before a switch aims at the old waypoint for the first part
         * of the new leg; replanning at the switch removes that lag, the path distance is
         * what LOS actually flies, and the along-track current changes the ground speed. */
        s.distance = AUVMPC_SCHEDULE_DISTANCE_PATH;
        s.use_current = 1;
        s.replan_at_switch = 1;
    }
    *settings = s;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_settings_validate(const auvmpc_schedule_settings *s)
{
    if (s == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if ((s->distance != AUVMPC_SCHEDULE_DISTANCE_STRAIGHT &&
         s->distance != AUVMPC_SCHEDULE_DISTANCE_PATH) ||
        !is_flag(s->use_current) || !is_flag(s->replan_at_switch) || s->rk4_steps < 1 ||
        s->rk4_steps > AUVMPC_SCHEDULE_RK4_STEPS_MAX || s->bisection_iterations < 1 ||
        s->bisection_iterations > AUVMPC_SCHEDULE_BISECTIONS_MAX ||
        s->simulations_per_step < 0 ||
        s->simulations_per_step > AUVMPC_SCHEDULE_BISECTIONS_MAX + 3) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(s->period) || !AUVMPC_ISFINITE(s->min_surge_speed) ||
        !AUVMPC_ISFINITE(s->step_period)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (s->step_period < AUVMPC_R(0.0) || s->step_period > s->period) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    if (s->period <= AUVMPC_R(0.0) || s->period > AUVMPC_SCHEDULE_SPAN_MAX ||
        s->min_surge_speed < AUVMPC_R(0.0) || s->min_surge_speed > AUVMPC_SCHEDULE_SPEED_MAX) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

/* ---- straight-ahead surge model ----------------------------------------------------------- */

/* Surge resistance: the model's own kernel, odd and increasing in u (X_u <= 0 and
 * D_quad >= 0 are validated by the model). */
static auvmpc_real resistance(const auvmpc_model *model, auvmpc_real u)
{
    return auvmpc_model_surge_resistance(model, u);
}

/* d(resistance)/du at u >= 0; it grows with u, so its value at the top speed bounds the
 * stiffness of the whole simulation. */
static auvmpc_real resistance_slope(const auvmpc_model_params *p, auvmpc_real u)
{
    const auvmpc_real th = AUVMPC_TANH(AUVMPC_R(10.0) * u);
    return -p->X_u + p->D_quad * (AUVMPC_R(10.0) * (AUVMPC_R(1.0) - th * th) * u * u +
                                  AUVMPC_R(2.0) * u * th);
}

/* Smallest power-of-two speed whose resistance balances every admissible thrust; 0 if none
 * (a model without damping has no steady speed). Depends on the model only. */
static auvmpc_real speed_bracket_top(const auvmpc_model *model)
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_model *m = model;
    const auvmpc_real f = AUVMPC_FABS(p->F_T_max) > AUVMPC_FABS(p->F_T_min)
                              ? AUVMPC_FABS(p->F_T_max)
                              : AUVMPC_FABS(p->F_T_min);
    auvmpc_real top = AUVMPC_R(1.0);
    int i;
    for (i = 0; i < SPEED_DOUBLINGS && resistance(m, top) < f; ++i) {
        top *= AUVMPC_R(2.0);
    }
    return resistance(m, top) < f ? AUVMPC_R(0.0) : top;
}

/* Steady straight-ahead speed for a thrust: fixed-count bisection on [0, top]. */
static auvmpc_real steady_speed(const auvmpc_model *model, auvmpc_real thrust,
                                auvmpc_real top)
{
    const auvmpc_real f = AUVMPC_FABS(thrust);
    auvmpc_real lo = AUVMPC_R(0.0), hi = top, mid;
    int i;
    for (i = 0; i < SPEED_BISECTIONS; ++i) {
        mid = AUVMPC_R(0.5) * (lo + hi);
        if (resistance(model, mid) < f) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    mid = AUVMPC_R(0.5) * (lo + hi);
    return thrust < AUVMPC_R(0.0) ? -mid : mid;
}

/* What every simulation of one plan shares: auvmpc_schedule_sim (schedule.h) plus the
 * model's parameters. */
typedef struct surge_sim {
    const auvmpc_model *model;
    const auvmpc_schedule_sim *s;
} surge_sim;

static auvmpc_real surge_accel(const surge_sim *sim, auvmpc_real thrust, auvmpc_real u)
{
    return (thrust - resistance(sim->model, u)) * sim->s->inv_mass;
}

/* Ground distance covered at constant thrust: RK4 on (u, s) with s' = u + c, then the rest of
 * the time at the settled speed. Cost: 4 steps' worth of force evaluations per step. */
static auvmpc_real simulate(const surge_sim *sim, auvmpc_real thrust)
{
    auvmpc_real u = sim->s->u0, s = AUVMPC_R(0.0);
    const auvmpc_real h = sim->s->h, h6 = sim->s->h / AUVMPC_R(6.0);
    int i;
    for (i = 0; i < sim->s->steps; ++i) {
        const auvmpc_real k1 = surge_accel(sim, thrust, u);
        const auvmpc_real u1 = u + AUVMPC_R(0.5) * h * k1;
        const auvmpc_real k2 = surge_accel(sim, thrust, u1);
        const auvmpc_real u2 = u + AUVMPC_R(0.5) * h * k2;
        const auvmpc_real k3 = surge_accel(sim, thrust, u2);
        const auvmpc_real u3 = u + h * k3;
        const auvmpc_real k4 = surge_accel(sim, thrust, u3);
        s += h6 * (u + AUVMPC_R(2.0) * (u1 + u2) + u3) + h * sim->s->current;
        u += h6 * (k1 + AUVMPC_R(2.0) * (k2 + k3) + k4);
    }
    return s + sim->s->remainder * (u + sim->s->current);
}

/* Step size: the time left over the step count, capped by the stiffness at the fastest speed
 * the simulation can see (the start speed or the top speed: the speed moves monotonically from
 * the one toward the steady speed of the thrust, which is at most the other). */
static void setup_sim(const auvmpc_model *model, const auvmpc_schedule_settings *settings,
                      const auvmpc_schedule_request *req, auvmpc_real u_max,
                      auvmpc_schedule_sim *sim)
{
    const auvmpc_real u_ref = AUVMPC_FABS(req->surge_speed) > AUVMPC_FABS(u_max)
                                  ? AUVMPC_FABS(req->surge_speed)
                                  : AUVMPC_FABS(u_max);
    const auvmpc_real slope = resistance_slope(&model->p, u_ref);
    const auvmpc_real n = (auvmpc_real)settings->rk4_steps;
    const auvmpc_real mass = model->M[0];
    sim->inv_mass = AUVMPC_R(1.0) / mass;
    sim->u0 = req->surge_speed;
    sim->current = req->current_along;
    sim->steps = settings->rk4_steps;
    /* h slope / mass is h / tau at the stiffest point. */
    if (slope * req->time_left > STEP_PER_TAU * mass * n) {
        sim->h = STEP_PER_TAU * mass / slope;
        sim->remainder = req->time_left - n * sim->h;
    } else {
        sim->h = req->time_left / n;
        sim->remainder = AUVMPC_R(0.0);
    }
}

/* ---- plan --------------------------------------------------------------------------------- */

static auvmpc_status check_request(const auvmpc_schedule_request *r)
{
    if (!AUVMPC_ISFINITE(r->distance) || !AUVMPC_ISFINITE(r->time_left) ||
        !AUVMPC_ISFINITE(r->surge_speed) || !AUVMPC_ISFINITE(r->current_along)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (AUVMPC_FABS(r->distance) > AUVMPC_SCHEDULE_SPAN_MAX ||
        r->time_left > AUVMPC_SCHEDULE_SPAN_MAX ||
        AUVMPC_FABS(r->surge_speed) > AUVMPC_SCHEDULE_SPEED_MAX ||
        AUVMPC_FABS(r->current_along) > AUVMPC_SCHEDULE_SPEED_MAX) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

static auvmpc_status check_compute_args(const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_schedule_request *request,
                                        const auvmpc_schedule_job *job)
{
    auvmpc_status status;
    auvmpc_real probe;
    if (model == NULL || request == NULL || job == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    /* The model's own check of its initialisation (NOT_INITIALIZED for a stray struct). */
    status = auvmpc_model_thrust_for_surge_speed(model, AUVMPC_R(0.0), &probe);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_schedule_settings_validate(settings);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return check_request(request);
}

/* ---- plan, in bounded pieces ------------------------------------------------------------
 * A plan is a small state machine so that a caller can spread it over several control steps:
 * check full thrust (too late?), check the floor thrust (too early?), then a fixed number of
 * bisection halvings and a final simulation. The bisection bracket depends on the model and
 * settings only and the iteration count is fixed: a later deadline (more distance at every
 * thrust) can only move the result down, so F_Tn is monotone in the deadline. */

enum job_stage {
    JOB_CHECK_TOP = 1,
    JOB_CHECK_FLOOR = 2,
    JOB_BISECT = 3,
    JOB_FINAL = 4,
    JOB_DONE = 5
};

#define JOB_MAGIC 0x4a4f4253u

/* The result once the thrust is known: u_d, feasibility, finiteness. */
static auvmpc_status finish_job(const auvmpc_model *model, auvmpc_schedule_job *job)
{
    auvmpc_schedule_plan *plan = &job->plan;
    plan->surge_speed =
        clamp(steady_speed(model, plan->thrust, job->top), job->u_floor, job->u_max);
    plan->feasible = plan->reason == AUVMPC_SCHEDULE_ON_TIME;
    job->stage = JOB_DONE;
    if (!AUVMPC_ISFINITE(plan->covered) || !AUVMPC_ISFINITE(plan->thrust) ||
        !AUVMPC_ISFINITE(plan->surge_speed)) {
        return AUVMPC_STATUS_NON_FINITE; /* cannot happen inside the validated domain */
    }
    return plan->feasible ? AUVMPC_STATUS_OK : AUVMPC_STATUS_SCHEDULE_INFEASIBLE;
}

/* One simulation's worth of work; returns 1 when the thrust is final. */
static int job_advance(const auvmpc_model *model, auvmpc_schedule_job *job)
{
    surge_sim sim;
    auvmpc_schedule_plan *plan = &job->plan;
    auvmpc_real d;
    sim.model = model;
    sim.s = &job->sim;
    switch (job->stage) {
    case JOB_CHECK_TOP:
        d = simulate(&sim, job->f_hi);
        if (d < job->request.distance) {
            plan->thrust = job->f_hi;
            plan->covered = d;
            plan->reason = AUVMPC_SCHEDULE_TOO_LATE;
            return 1;
        }
        job->stage = JOB_CHECK_FLOOR;
        return 0;
    case JOB_CHECK_FLOOR:
        d = simulate(&sim, job->f_lo);
        if (d > job->request.distance) {
            plan->thrust = job->f_lo;
            plan->covered = d;
            plan->reason = AUVMPC_SCHEDULE_TOO_EARLY;
            return 1;
        }
        job->lo = job->f_lo;
        job->hi = job->f_hi;
        job->stage = job->iterations > 0 ? JOB_BISECT : JOB_FINAL;
        return 0;
    case JOB_BISECT: {
        const auvmpc_real mid = AUVMPC_R(0.5) * (job->lo + job->hi);
        if (simulate(&sim, mid) < job->request.distance) {
            job->lo = mid;
        } else {
            job->hi = mid;
        }
        if (++job->iteration >= job->iterations) {
            job->stage = JOB_FINAL;
        }
        return 0;
    }
    default:
        plan->thrust = AUVMPC_R(0.5) * (job->lo + job->hi);
        plan->covered = simulate(&sim, plan->thrust);
        plan->reason = AUVMPC_SCHEDULE_ON_TIME;
        return 1;
    }
}

auvmpc_status auvmpc_schedule_job_start(auvmpc_schedule_job *job, const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_schedule_request *request)
{
    auvmpc_schedule_job j;
    const auvmpc_model_params *p;
    auvmpc_status status = check_compute_args(model, settings, request, job);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    p = &model->p;
    memset(&j, 0, sizeof j); /* defined padding (see auvmpc_model_init) */
    j.top = speed_bracket_top(model);
    if (!(j.top > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* The thrust bracket: from what holds the floor speed (within the bounds) to full thrust. */
    j.f_hi = p->F_T_max;
    j.f_lo = clamp(resistance(model, clamp(settings->min_surge_speed, AUVMPC_R(0.0), j.top)),
                   p->F_T_min, p->F_T_max);
    j.lo = j.f_lo;
    j.hi = j.f_hi;
    j.u_max = steady_speed(model, j.f_hi, j.top);
    j.u_floor = settings->min_surge_speed < j.u_max ? settings->min_surge_speed : j.u_max;
    j.request = *request;
    j.iterations = settings->bisection_iterations;
    j.iteration = 0;
    j.plan.distance = request->distance;
    j.plan.time_left = request->time_left;
    j.plan.target = request->target;
    j.plan.simulations = 0;
    j.plan.covered = AUVMPC_R(0.0);
    j.plan.thrust = j.f_hi;
    j.plan.surge_speed = j.u_max;
    j.plan.reason = AUVMPC_SCHEDULE_PAST_DUE;
    j.plan.feasible = 0;
    j.stage = JOB_CHECK_TOP;
    if (request->time_left > AUVMPC_R(0.0)) {
        setup_sim(model, settings, request, j.u_max, &j.sim);
    } else {
        j.sim.inv_mass = AUVMPC_R(0.0);
        j.sim.u0 = AUVMPC_R(0.0);
        j.sim.current = AUVMPC_R(0.0);
        j.sim.h = AUVMPC_R(0.0);
        j.sim.remainder = AUVMPC_R(0.0);
        j.sim.steps = 0;
        j.stage = JOB_FINAL; /* late already: full thrust, nothing to simulate */
    }
    j.magic = JOB_MAGIC;
    *job = j;
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_job_step(auvmpc_schedule_job *job, const auvmpc_model *model,
                                      int max_simulations, int *done)
{
    int k;
    if (job == NULL || model == NULL || done == NULL || max_simulations < 1) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (job->magic != JOB_MAGIC) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    *done = job->stage == JOB_DONE;
    if (*done) {
        return job->plan.feasible ? AUVMPC_STATUS_OK : AUVMPC_STATUS_SCHEDULE_INFEASIBLE;
    }
    if (job->stage == JOB_FINAL && !(job->request.time_left > AUVMPC_R(0.0))) {
        *done = 1;
        return finish_job(model, job);
    }
    /* Each pass is one simulation; a job needs at most 3 + iterations of them. */
    for (k = 0; k < max_simulations && k < AUVMPC_SCHEDULE_BISECTIONS_MAX + 3; ++k) {
        ++job->plan.simulations;
        if (job_advance(model, job)) {
            *done = 1;
            return finish_job(model, job);
        }
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_compute(const auvmpc_model *model,
                                      const auvmpc_schedule_settings *settings,
                                      const auvmpc_schedule_request *request,
                                      auvmpc_schedule_plan *plan)
{
    auvmpc_schedule_job job;
    auvmpc_status status;
    int done = 0;
    if (plan == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_schedule_job_start(&job, model, settings, request);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_schedule_job_step(&job, model, AUVMPC_SCHEDULE_BISECTIONS_MAX + 3, &done);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        return status;
    }
    *plan = job.plan;
    return status;
}

/* ---- request from the mission state ------------------------------------------------------- */

static int estimator_is_ready(const auvmpc_estimator *e)
{
    return e != NULL && e->magic == ESTIMATOR_MAGIC;
}

static auvmpc_real path_distance(const auvmpc_guidance_leg *leg, auvmpc_real radius)
{
    const auvmpc_real along_left = leg->length - radius - leg->along;
    return (along_left > AUVMPC_R(0.0) ? along_left : AUVMPC_R(0.0)) + AUVMPC_FABS(leg->cross);
}

/* The along-track current and the present water-relative surge speed. */
static void current_terms(const auvmpc_schedule_settings *settings,
                          const auvmpc_estimator *estimator, const auvmpc_guidance_leg *leg,
                          const auvmpc_real x[], auvmpc_schedule_request *req)
{
    req->current_along = AUVMPC_R(0.0);
    req->surge_speed = x[AUVMPC_U];
    if (settings->use_current && estimator != NULL && estimator->samples > 0u) {
        const auvmpc_real psi = x[AUVMPC_PSI];
        req->current_along = estimator->north * AUVMPC_COS(leg->course) +
                             estimator->east * AUVMPC_SIN(leg->course);
        req->surge_speed = x[AUVMPC_U] - (estimator->north * AUVMPC_COS(psi) +
                                          estimator->east * AUVMPC_SIN(psi));
    }
}

static auvmpc_status check_build_args(const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      const auvmpc_real x[],
                                      const auvmpc_estimator *estimator,
                                      const auvmpc_schedule_request *request)
{
    int i;
    auvmpc_status status = auvmpc_schedule_settings_validate(settings);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (manager == NULL || x == NULL || request == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (settings->use_current && estimator != NULL && !estimator_is_ready(estimator)) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    if (!AUVMPC_ISFINITE(t)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (i = 0; i < AUVMPC_NX; ++i) {
        if (!AUVMPC_ISFINITE(x[i])) {
            return AUVMPC_STATUS_NON_FINITE;
        }
    }
    return AUVMPC_STATUS_OK;
}

auvmpc_status auvmpc_schedule_request_build(const auvmpc_schedule_settings *settings,
                                            const auvmpc_guidance_manager *manager,
                                            auvmpc_real t, const auvmpc_real x[],
                                            const auvmpc_estimator *estimator,
                                            auvmpc_schedule_request *request)
{
    auvmpc_schedule_request req;
    auvmpc_guidance_leg leg;
    auvmpc_status status = check_build_args(settings, manager, t, x, estimator, request);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Validates the manager and the position. */
    status = auvmpc_guidance_manager_active_leg(manager, x[AUVMPC_X], x[AUVMPC_Y], &leg);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    if (manager->complete) {
        return AUVMPC_STATUS_MISSION_COMPLETE;
    }
    memset(&req, 0, sizeof req); /* defined padding (see auvmpc_model_init) */
    req.target = manager->active;
    req.time_left = manager->waypoints[manager->active].t - t;
    if (!AUVMPC_ISFINITE(req.time_left)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    if (settings->distance == AUVMPC_SCHEDULE_DISTANCE_PATH) {
        req.distance = path_distance(&leg, manager->acceptance_radius);
    } else {
        req.distance = leg.distance - manager->acceptance_radius;
    }
    current_terms(settings, estimator, &leg, x, &req);
    *request = req;
    return AUVMPC_STATUS_OK;
}

/* ---- periodic scheduler ------------------------------------------------------------------- */

auvmpc_status auvmpc_schedule_init(auvmpc_schedule *scheduler)
{
    auvmpc_schedule s;
    if (scheduler == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    memset(&s, 0, sizeof s); /* the job is unused until a plan starts: defined all the same */
    s.plan.thrust = AUVMPC_R(0.0);
    s.plan.surge_speed = AUVMPC_R(0.0);
    s.plan.covered = AUVMPC_R(0.0);
    s.plan.distance = AUVMPC_R(0.0);
    s.plan.time_left = AUVMPC_R(0.0);
    s.plan.reason = AUVMPC_SCHEDULE_ON_TIME;
    s.plan.feasible = 0;
    s.plan.simulations = 0;
    s.plan.target = -1;
    s.anchor = AUVMPC_R(0.0);
    s.next_time = AUVMPC_R(0.0);
    s.has_plan = 0;
    s.job_active = 0;
    s.job.magic = 0u;
    s.updates = 0u;
    s.infeasible = 0u;
    s.magic = SCHEDULER_MAGIC;
    *scheduler = s;
    return AUVMPC_STATUS_OK;
}

static auvmpc_status scheduler_status(const auvmpc_schedule *scheduler)
{
    if (scheduler == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    return scheduler->magic == SCHEDULER_MAGIC ? AUVMPC_STATUS_OK
                                               : AUVMPC_STATUS_NOT_INITIALIZED;
}

auvmpc_status auvmpc_schedule_is_due(const auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      int *due)
{
    int is_due;
    auvmpc_status status = scheduler_status(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings);
    }
    if (status == AUVMPC_STATUS_OK && due == NULL) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_OK && !AUVMPC_ISFINITE(t)) {
        status = AUVMPC_STATUS_NON_FINITE;
    }
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_guidance_manager_check(manager);
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    is_due = !scheduler->has_plan ||
             t + PERIOD_SLACK * settings->period >= scheduler->next_time ||
             (settings->replan_at_switch && manager->active != scheduler->plan.target);
    *due = manager->complete ? 0 : is_due;
    return AUVMPC_STATUS_OK;
}

/* Next time on the grid anchor + k period strictly after t (with the slack). fmod is exact, so
 * the grid does not drift however long the mission runs. */
static auvmpc_real next_on_grid(auvmpc_real anchor, auvmpc_real period, auvmpc_real t)
{
    const auvmpc_real slack = PERIOD_SLACK * period;
    auvmpc_real phase = AUVMPC_FMOD(t - anchor + slack, period);
    if (phase < AUVMPC_R(0.0)) {
        phase += period;
    }
    return t + slack - phase + period;
}

static unsigned int saturating_increment(unsigned int count)
{
    return count < UINT_MAX ? count + 1u : count;
}

auvmpc_status auvmpc_schedule_accept(auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings, auvmpc_real t,
                                      const auvmpc_schedule_plan *plan)
{
    int restart;
    auvmpc_status status = scheduler_status(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings);
    }
    if (status == AUVMPC_STATUS_OK && plan == NULL) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status == AUVMPC_STATUS_OK &&
        (!AUVMPC_ISFINITE(t) || !AUVMPC_ISFINITE(plan->thrust) ||
         !AUVMPC_ISFINITE(plan->surge_speed) || !AUVMPC_ISFINITE(plan->covered))) {
        status = AUVMPC_STATUS_NON_FINITE;
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    restart = !scheduler->has_plan ||
              (settings->replan_at_switch && plan->target != scheduler->plan.target);
    if (restart) {
        scheduler->anchor = t;
    }
    scheduler->next_time = next_on_grid(scheduler->anchor, settings->period, t);
    scheduler->plan = *plan;
    scheduler->has_plan = 1;
    scheduler->updates = saturating_increment(scheduler->updates);
    if (!plan->feasible) {
        scheduler->infeasible = saturating_increment(scheduler->infeasible);
    }
    return AUVMPC_STATUS_OK;
}

/* Runs the plan in progress by the step's budget and records it once done. */
static auvmpc_status continue_job(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                  const auvmpc_schedule_settings *settings, int *updated)
{
    const int whole = AUVMPC_SCHEDULE_BISECTIONS_MAX + 3;
    const int budget = !scheduler->has_plan || settings->simulations_per_step == 0
                           ? whole
                           : settings->simulations_per_step;
    int done = 0;
    auvmpc_status status, plan_status;
    plan_status = auvmpc_schedule_job_step(&scheduler->job, model, budget, &done);
    if (plan_status != AUVMPC_STATUS_OK && plan_status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        scheduler->job_active = 0;
        return plan_status;
    }
    *updated = 0;
    if (!done) {
        return AUVMPC_STATUS_OK;
    }
    scheduler->job_active = 0;
    status = auvmpc_schedule_accept(scheduler, settings, scheduler->job.requested_at,
                                     &scheduler->job.plan);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    *updated = 1;
    return plan_status;
}

/* A plan spread over k steps takes effect k - 1 step periods after its request: plan for
 * then, assuming the present ground speed meanwhile (the plan in force holds it). */
static void lead_request(const auvmpc_schedule *scheduler,
                         const auvmpc_schedule_settings *settings,
                         auvmpc_schedule_request *request)
{
    const int per_step = settings->simulations_per_step;
    auvmpc_real lead;
    int steps;
    if (!scheduler->has_plan || per_step == 0) {
        return; /* made at once: no lead */
    }
    steps = (3 + settings->bisection_iterations + per_step - 1) / per_step;
    lead = (auvmpc_real)(steps - 1) * settings->step_period;
    if (!(lead < request->time_left)) {
        return; /* too close to the deadline to lead it */
    }
    request->distance -= (request->surge_speed + request->current_along) * lead;
    request->time_left -= lead;
}

auvmpc_status auvmpc_schedule_step(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                    const auvmpc_schedule_settings *settings,
                                    const auvmpc_guidance_manager *manager, auvmpc_real t,
                                    const auvmpc_real x[],
                                    const auvmpc_estimator *estimator, int *updated)
{
    auvmpc_schedule_request request;
    auvmpc_schedule_job job;
    int due = 0;
    auvmpc_status status;
    if (updated == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_schedule_is_due(scheduler, settings, manager, t, &due);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Build even when not due, so that bad arguments are reported on every call. */
    status = auvmpc_schedule_request_build(settings, manager, t, x, estimator, &request);
    if (status != AUVMPC_STATUS_OK) {
        return status; /* MISSION_COMPLETE included: nothing changes */
    }
    /* A plan in progress for a waypoint that is behind us now is dropped. */
    if (scheduler->job_active &&
        !(settings->replan_at_switch && scheduler->job.request.target != request.target)) {
        return continue_job(scheduler, model, settings, updated);
    }
    if (!due) {
        scheduler->job_active = 0;
        *updated = 0;
        return AUVMPC_STATUS_OK;
    }
    lead_request(scheduler, settings, &request);
    memset(&job, 0, sizeof job); /* defined padding (see auvmpc_model_init) */
    status = auvmpc_schedule_job_start(&job, model, settings, &request);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    job.requested_at = t;
    scheduler->job = job;
    scheduler->job_active = 1;
    return continue_job(scheduler, model, settings, updated);
}

/* ---- current estimator -------------------------------------------------------------------- */

auvmpc_status auvmpc_estimator_init(auvmpc_estimator *estimator,
                                            auvmpc_real time_constant)
{
    if (estimator == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!AUVMPC_ISFINITE(time_constant)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (time_constant <= AUVMPC_R(0.0)) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    estimator->north = AUVMPC_R(0.0);
    estimator->east = AUVMPC_R(0.0);
    estimator->time_constant = time_constant;
    estimator->samples = 0u;
    estimator->magic = ESTIMATOR_MAGIC;
    return AUVMPC_STATUS_OK;
}

static auvmpc_status check_sample(auvmpc_real dt, auvmpc_real psi, const auvmpc_real g[2],
                                  const auvmpc_real w[2])
{
    int i;
    if (!AUVMPC_ISFINITE(dt) || !AUVMPC_ISFINITE(psi)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    for (i = 0; i < 2; ++i) {
        if (!AUVMPC_ISFINITE(g[i]) || !AUVMPC_ISFINITE(w[i])) {
            return AUVMPC_STATUS_NON_FINITE;
        }
        /* A DVL outlier, not a velocity: reject it rather than let it into the estimate. */
        if (AUVMPC_FABS(g[i]) > AUVMPC_SCHEDULE_SPEED_MAX ||
            AUVMPC_FABS(w[i]) > AUVMPC_SCHEDULE_SPEED_MAX) {
            return AUVMPC_STATUS_OUT_OF_DOMAIN;
        }
    }
    return dt > AUVMPC_R(0.0) ? AUVMPC_STATUS_OK : AUVMPC_STATUS_OUT_OF_DOMAIN;
}

/* Low-pass gain 1 - exp(-dt / tau); beyond 50 time constants exp underflows to nothing. */
static auvmpc_real filter_gain(auvmpc_real dt, auvmpc_real tau)
{
    if (dt > AUVMPC_R(50.0) * tau) {
        return AUVMPC_R(1.0);
    }
    return AUVMPC_R(1.0) - AUVMPC_EXP(-dt / tau);
}

auvmpc_status auvmpc_estimator_update(auvmpc_estimator *estimator,
                                              auvmpc_real dt, auvmpc_real psi,
                                              const auvmpc_real nu_ground[2],
                                              const auvmpc_real nu_water[2])
{
    auvmpc_real du, dv, c, s, north, east, gain;
    auvmpc_status status;
    if (estimator == NULL || nu_ground == NULL || nu_water == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (estimator->magic != ESTIMATOR_MAGIC) {
        return AUVMPC_STATUS_NOT_INITIALIZED;
    }
    status = check_sample(dt, psi, nu_ground, nu_water);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    du = nu_ground[0] - nu_water[0];
    dv = nu_ground[1] - nu_water[1];
    c = AUVMPC_COS(psi);
    s = AUVMPC_SIN(psi);
    north = c * du - s * dv;
    east = s * du + c * dv;
    /* The first sample is the best estimate there is; filtering it from zero would only add
     * a start-up lag of a few time constants. */
    gain = estimator->samples == 0u ? AUVMPC_R(1.0)
                                    : filter_gain(dt, estimator->time_constant);
    estimator->north += gain * (north - estimator->north);
    estimator->east += gain * (east - estimator->east);
    estimator->samples = saturating_increment(estimator->samples);
    return AUVMPC_STATUS_OK;
}
