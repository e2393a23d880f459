/* The plan: the straight-ahead surge simulation, the plan job (its bisection on the thrust,
 * spread over bounded pieces) and auvmpc_schedule_compute, the whole plan at once. */
#include "auvmpc/schedule.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "../model/model_kernels.h"
#include "schedule_internal.h"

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

/* ---- straight-ahead surge model ----------------------------------------------------------- */

/* The surge resistance is the model's own kernel, odd and increasing in u (X_u <= 0 and
 * D_quad >= 0 are validated by the model). Its slope at u >= 0 grows with u, so its value at
 * the top speed bounds the stiffness of the whole simulation. */
static auvmpc_real resistance_slope(const auvmpc_model *model, auvmpc_real u)
{
    return -auvmpc_model_surge_force_slope(model, u, AUVMPC_TANH(AUVMPC_R(10.0) * u));
}

/* Smallest power-of-two speed whose resistance balances every admissible thrust; 0 if none
 * (a model without damping has no steady speed). Depends on the model only. */
static auvmpc_real speed_bracket_top(const auvmpc_model *model)
{
    const auvmpc_model_params *p = &model->p;
    const auvmpc_real f = AUVMPC_FABS(p->F_T_max) > AUVMPC_FABS(p->F_T_min)
                              ? AUVMPC_FABS(p->F_T_max)
                              : AUVMPC_FABS(p->F_T_min);
    return auvmpc_model_surge_speed_bracket(model, f, SPEED_DOUBLINGS);
}

/* Steady straight-ahead speed for a thrust: fixed-count bisection on [0, top]. */
static AUVMPC_NOINLINE auvmpc_real steady_speed(const auvmpc_model *model, auvmpc_real thrust,
                                auvmpc_real top)
{
    const auvmpc_real speed =
        auvmpc_model_surge_speed_bisect(model, AUVMPC_FABS(thrust), top, SPEED_BISECTIONS, 0);
    return thrust < AUVMPC_R(0.0) ? -speed : speed;
}

/* What every simulation of one plan shares: auvmpc_schedule_sim (schedule.h) plus the
 * model's parameters. */
typedef struct surge_sim {
    const auvmpc_model *model;
    const auvmpc_schedule_sim *s;
} surge_sim;

/* The thrust the water takes is thrust_factor times the commanded one (1: the model). */
static auvmpc_real surge_accel(const surge_sim *sim, auvmpc_real thrust, auvmpc_real u)
{
    return (sim->s->thrust_factor * thrust - model_surge_resistance(sim->model, u)) *
           sim->s->inv_mass;
}

/* The part of the speed u through the water that goes along the track: all of it without a
 * cross current (exactly u: the paper's plans are unchanged), else what is left once the
 * vehicle crabs into it. */
static auvmpc_real along(const surge_sim *sim, auvmpc_real u)
{
    const auvmpc_real c2 = sim->s->cross_sq;
    auvmpc_real a2;
    if (!(c2 > AUVMPC_R(0.0))) {
        return u;
    }
    a2 = u * u - c2;
    a2 = a2 > AUVMPC_R(0.0) ? AUVMPC_SQRT(a2) : AUVMPC_R(0.0);
    return u < AUVMPC_R(0.0) ? -a2 : a2;
}

/* Ground distance covered at constant thrust: RK4 on (u, s) with s' = a(u) + c, then the rest
 * of the time at the settled speed. Cost: 4 steps' worth of force evaluations per step. */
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
        s += h6 * (along(sim, u) + AUVMPC_R(2.0) * (along(sim, u1) + along(sim, u2)) +
                   along(sim, u3)) +
             h * sim->s->current;
        u += h6 * (k1 + AUVMPC_R(2.0) * (k2 + k3) + k4);
    }
    return s + sim->s->remainder * (along(sim, u) + sim->s->current);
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
    const auvmpc_real slope = resistance_slope(model, u_ref);
    const auvmpc_real n = (auvmpc_real)settings->rk4_steps;
    const auvmpc_real mass = model->M[0];
    sim->inv_mass = AUVMPC_R(1.0) / mass;
    sim->u0 = req->surge_speed;
    sim->current = req->current_along;
    sim->cross_sq = req->current_cross * req->current_cross;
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

/* The request's turn (auvmpc_schedule_turn): a known mode, and for a turn every value finite
 * and in the domain its geometry can have. */
static auvmpc_status check_turn(const auvmpc_schedule_turn *turn)
{
    const auvmpc_real values[] = {turn->radius_speed, turn->min_speed, turn->heading,
                                  turn->dpsi, turn->cross, turn->left, turn->lookahead,
                                  turn->far_ratio, turn->speed_loss, turn->counted};
    if (turn->mode == 0) {
        return AUVMPC_STATUS_OK;
    }
    if (turn->mode != 1 && turn->mode != 2) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (!auvmpc_all_finite(values, (int)(sizeof values / sizeof values[0]))) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (!(turn->radius_speed >= AUVMPC_R(0.0)) || turn->radius_speed > AUVMPC_SCHEDULE_SPAN_MAX ||
        !(turn->min_speed >= AUVMPC_R(0.0)) || turn->min_speed > AUVMPC_SCHEDULE_SPEED_MAX ||
        AUVMPC_FABS(turn->heading) > AUVMPC_PI || !(turn->dpsi >= AUVMPC_R(0.0)) ||
        turn->dpsi > AUVMPC_PI || AUVMPC_FABS(turn->cross) > AUVMPC_SCHEDULE_SPAN_MAX ||
        !(turn->left >= AUVMPC_R(0.0)) || turn->left > AUVMPC_SCHEDULE_SPAN_MAX ||
        !(turn->lookahead >= AUVMPC_R(0.0)) || turn->lookahead > AUVMPC_SCHEDULE_SPAN_MAX ||
        (turn->mode == 1 && !(turn->far_ratio > AUVMPC_R(0.0))) ||
        !(turn->far_ratio >= AUVMPC_R(0.0)) || turn->far_ratio > AUVMPC_R(1.0) ||
        !(turn->speed_loss >= AUVMPC_R(0.0)) || turn->speed_loss > AUVMPC_R(1.0) ||
        AUVMPC_FABS(turn->counted) > AUVMPC_SCHEDULE_SPAN_MAX) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return AUVMPC_STATUS_OK;
}

static auvmpc_status check_request(const auvmpc_schedule_request *r)
{
    if (!AUVMPC_ISFINITE(r->distance) || !AUVMPC_ISFINITE(r->time_left) ||
        !AUVMPC_ISFINITE(r->surge_speed) || !AUVMPC_ISFINITE(r->current_along) ||
        !AUVMPC_ISFINITE(r->current_cross)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    if (AUVMPC_FABS(r->distance) > AUVMPC_SCHEDULE_SPAN_MAX ||
        r->time_left > AUVMPC_SCHEDULE_SPAN_MAX ||
        AUVMPC_FABS(r->surge_speed) > AUVMPC_SCHEDULE_SPEED_MAX ||
        AUVMPC_FABS(r->current_along) > AUVMPC_SCHEDULE_SPEED_MAX ||
        AUVMPC_FABS(r->current_cross) > AUVMPC_SCHEDULE_SPEED_MAX) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    return check_turn(&r->turn);
}

static auvmpc_status check_compute_args(const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_schedule_request *request,
                                        const auvmpc_schedule_job *job)
{
    auvmpc_status status;
    if (request == NULL || job == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_schedule_settings_validate(settings, NULL); /* then the core's check_request */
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

/* The result once the thrust is known: u_d, feasibility, finiteness. */
static auvmpc_status finish_job(const auvmpc_model *model, auvmpc_schedule_job *job)
{
    auvmpc_schedule_plan *plan = &job->plan;
    plan->surge_speed = auvmpc_clamp(
        steady_speed(model, job->sim.thrust_factor * plan->thrust, job->top), job->u_floor,
        job->u_max);
    plan->feasible = plan->reason == AUVMPC_SCHEDULE_ON_TIME;
    job->stage = JOB_DONE;
    if (!AUVMPC_ISFINITE(plan->covered) || !AUVMPC_ISFINITE(plan->thrust) ||
        !AUVMPC_ISFINITE(plan->surge_speed)) {
        return AUVMPC_STATUS_NON_FINITE; /* cannot happen inside the validated domain */
    }
    return plan->feasible ? AUVMPC_STATUS_OK : AUVMPC_STATUS_SCHEDULE_INFEASIBLE;
}

/* The distance a simulation that covers @p covered must cover: the request's, with its turn
 * counted at the simulation's own mean speed through the water (covered / time_left less the
 * current) instead of the present speed. A slower plan turns wider (turn_radius_speed / U), so
 * the distance it must cover grows as the thrust falls and covered - required stays monotone
 * in the thrust: the bisection still brackets one crossing. */
static auvmpc_real required_distance(const auvmpc_schedule_job *job, auvmpc_real covered)
{
    const auvmpc_schedule_request *r = &job->request;
    auvmpc_real speed;
    if (r->turn.mode == 0 || !(r->time_left > AUVMPC_R(0.0))) {
        return r->distance;
    }
    speed = covered / r->time_left - r->current_along;
    return r->distance - r->turn.counted + auvmpc_schedule_turn_length(&r->turn, speed);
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
        if (d < required_distance(job, d)) {
            plan->thrust = job->f_hi;
            plan->covered = d;
            plan->distance = required_distance(job, d);
            plan->reason = AUVMPC_SCHEDULE_TOO_LATE;
            return 1;
        }
        job->stage = JOB_CHECK_FLOOR;
        return 0;
    case JOB_CHECK_FLOOR:
        d = simulate(&sim, job->f_lo);
        if (d > required_distance(job, d)) {
            plan->thrust = job->f_lo;
            plan->covered = d;
            plan->distance = required_distance(job, d);
            plan->reason = AUVMPC_SCHEDULE_TOO_EARLY;
            return 1;
        }
        job->lo = job->f_lo;
        job->hi = job->f_hi;
        job->stage = job->iterations > 0 ? JOB_BISECT : JOB_FINAL;
        return 0;
    case JOB_BISECT: {
        const auvmpc_real mid = AUVMPC_R(0.5) * (job->lo + job->hi);
        d = simulate(&sim, mid);
        if (d < required_distance(job, d)) {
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
        plan->distance = required_distance(job, plan->covered);
        plan->reason = AUVMPC_SCHEDULE_ON_TIME;
        return 1;
    }
}

auvmpc_status auvmpc_schedule_job_start(auvmpc_schedule_job *job, const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_schedule_request *request)
{
    const auvmpc_status status = check_compute_args(model, settings, request, job);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_schedule_job_start_core(job, model, settings, request);
}

/* Preconditions: schedule_internal.h. The request is the public function's last check. */
auvmpc_status auvmpc_schedule_job_start_core(auvmpc_schedule_job *job, const auvmpc_model *model,
                                             const auvmpc_schedule_settings *settings,
                                             const auvmpc_schedule_request *request)
{
    return auvmpc_schedule_job_start_factor(job, model, settings, request, AUVMPC_R(1.0));
}

/* Preconditions: schedule_internal.h. */
auvmpc_status auvmpc_schedule_job_start_factor(auvmpc_schedule_job *job,
                                               const auvmpc_model *model,
                                               const auvmpc_schedule_settings *settings,
                                               const auvmpc_schedule_request *request,
                                               auvmpc_real factor)
{
    auvmpc_schedule_job j;
    const auvmpc_model_params *p;
    auvmpc_real floor_speed;
    auvmpc_status status = check_request(request);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    p = &model->p;
    memset(&j, 0, sizeof j); /* defined padding (see auvmpc_model_init) */
    j.top = speed_bracket_top(model);
    if (!(j.top > AUVMPC_R(0.0))) {
        return AUVMPC_STATUS_OUT_OF_DOMAIN;
    }
    /* The thrust bracket: from what holds the floor speed (within the bounds) to full thrust,
     * in commanded newtons (the water takes factor times them). */
    j.f_hi = p->F_T_max;
    floor_speed = auvmpc_clamp(settings->min_surge_speed, AUVMPC_R(0.0), j.top);
    j.f_lo = auvmpc_clamp(auvmpc_model_surge_resistance(model, floor_speed) / factor,
                          p->F_T_min, p->F_T_max);
    j.lo = j.f_lo;
    j.hi = j.f_hi;
    j.u_max = steady_speed(model, factor * j.f_hi, j.top);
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
        j.sim.thrust_factor = factor;
    } else {
        j.sim.inv_mass = AUVMPC_R(0.0);
        j.sim.u0 = AUVMPC_R(0.0);
        j.sim.current = AUVMPC_R(0.0);
        j.sim.cross_sq = AUVMPC_R(0.0);
        j.sim.h = AUVMPC_R(0.0);
        j.sim.remainder = AUVMPC_R(0.0);
        j.sim.thrust_factor = factor;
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
    auvmpc_status status;
    if (job == NULL || done == NULL || max_simulations < 1) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_check(model);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return auvmpc_schedule_job_step_core(job, model, max_simulations, done);
}

/* Preconditions: schedule_internal.h. */
auvmpc_status auvmpc_schedule_job_step_core(auvmpc_schedule_job *job, const auvmpc_model *model,
                                            int max_simulations, int *done)
{
    int k;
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
    for (k = 0; k < max_simulations && k < PLAN_SIMULATIONS_MAX; ++k) {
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
    status = auvmpc_schedule_job_step(&job, model, PLAN_SIMULATIONS_MAX, &done);
    if (status != AUVMPC_STATUS_OK && status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        return status;
    }
    *plan = job.plan;
    return status;
}

