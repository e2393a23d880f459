/* The periodic scheduler (is_due, accept, step): decides when to plan and spreads a plan over
 * steps; its requests come from schedule_request.c, its lifecycle from schedule_settings.c. */
#include "auvmpc/schedule.h"

#include <math.h>
#include <stddef.h>

#include "schedule_internal.h"

/* The feedback's thrust factor for a plan: 1 unless it lies in its range (a factor the
 * feedback cannot produce, e.g. written by hand, is not planned with; a comparison, so a NaN
 * fails it too). */
static auvmpc_real plan_factor(const auvmpc_schedule *s)
{
    const auvmpc_real f = s->thrust_factor;
    return f >= AUVMPC_SCHEDULE_THRUST_FACTOR_MIN && f <= AUVMPC_SCHEDULE_THRUST_FACTOR_MAX
               ? f
               : AUVMPC_R(1.0);
}

/* ---- periodic scheduler ------------------------------------------------------------------- */

/* auvmpc_schedule_is_due past its argument checks (scheduler, settings, manager valid, t
 * finite). */
static int due_core(const auvmpc_schedule *scheduler, const auvmpc_schedule_settings *settings,
                    const auvmpc_guidance_manager *manager, auvmpc_real t)
{
    const int is_due = !scheduler->has_plan ||
                       t + PERIOD_SLACK * settings->period >= scheduler->next_time ||
                       (settings->replan_at_switch && manager->active != scheduler->plan.target);
    return manager->complete ? 0 : is_due;
}

auvmpc_status auvmpc_schedule_is_due(const auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings,
                                      const auvmpc_guidance_manager *manager, auvmpc_real t,
                                      int *due)
{
    auvmpc_status status = auvmpc_schedule_check(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings, NULL);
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
    *due = due_core(scheduler, settings, manager, t);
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

static auvmpc_status accept_core(auvmpc_schedule *scheduler,
                                 const auvmpc_schedule_settings *settings, auvmpc_real t,
                                 const auvmpc_schedule_plan *plan);

auvmpc_status auvmpc_schedule_accept(auvmpc_schedule *scheduler,
                                      const auvmpc_schedule_settings *settings, auvmpc_real t,
                                      const auvmpc_schedule_plan *plan)
{
    auvmpc_status status = auvmpc_schedule_check(scheduler);
    if (status == AUVMPC_STATUS_OK) {
        status = auvmpc_schedule_settings_validate(settings, NULL);
    }
    if (status == AUVMPC_STATUS_OK && plan == NULL) {
        status = AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    return accept_core(scheduler, settings, t, plan);
}

/* auvmpc_schedule_accept past its argument checks (scheduler initialised, settings valid, plan
 * non-NULL); the values are checked here, the public function's last check. */
static auvmpc_status accept_core(auvmpc_schedule *scheduler,
                                 const auvmpc_schedule_settings *settings, auvmpc_real t,
                                 const auvmpc_schedule_plan *plan)
{
    int restart;
    if (!AUVMPC_ISFINITE(t) || !AUVMPC_ISFINITE(plan->thrust) ||
        !AUVMPC_ISFINITE(plan->surge_speed) || !AUVMPC_ISFINITE(plan->covered)) {
        return AUVMPC_STATUS_NON_FINITE;
    }
    restart = !scheduler->has_plan ||
              (settings->replan_at_switch && plan->target != scheduler->plan.target);
    if (restart) {
        scheduler->anchor = t;
    }
    scheduler->next_time = next_on_grid(scheduler->anchor, settings->period, t);
    scheduler->plan = *plan;
    scheduler->has_plan = 1;
    scheduler->updates = auvmpc_saturating_increment(scheduler->updates);
    if (!plan->feasible) {
        scheduler->infeasible = auvmpc_saturating_increment(scheduler->infeasible);
    }
    return AUVMPC_STATUS_OK;
}

/* Runs the plan in progress by the step's budget and records it once done and, with
 * wait_for_lead, due: a plan whose request was led (lead_request) then takes effect at the
 * time it was made for even when its bisection stops early (a schedule found too early or
 * too late after a simulation or two), because its distance already counts the lead as
 * flown under the plan in force. */
static auvmpc_status continue_job(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                  const auvmpc_schedule_settings *settings, auvmpc_real t,
                                  int *updated)
{
    const int whole = PLAN_SIMULATIONS_MAX;
    const int budget = !scheduler->has_plan || settings->simulations_per_step == 0
                           ? whole
                           : settings->simulations_per_step;
    int done = 0;
    auvmpc_status status, plan_status;
    plan_status = auvmpc_schedule_job_step_core(&scheduler->job, model, budget, &done);
    if (plan_status != AUVMPC_STATUS_OK && plan_status != AUVMPC_STATUS_SCHEDULE_INFEASIBLE) {
        scheduler->job_active = 0;
        return plan_status;
    }
    *updated = 0;
    if (!done || (settings->wait_for_lead &&
                  t + AUVMPC_R(0.5) * settings->step_period < scheduler->job.effective_at)) {
        return AUVMPC_STATUS_OK;
    }
    scheduler->job_active = 0;
    status = accept_core(scheduler, settings, scheduler->job.requested_at, &scheduler->job.plan);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    *updated = 1;
    return plan_status;
}

/* Control steps a spread plan takes: at most 3 + bisection_iterations simulations,
 * simulations_per_step (> 0) of them per step. */
static int plan_steps(const auvmpc_schedule_settings *settings)
{
    const int per_step = settings->simulations_per_step;
    const int steps = (3 + settings->bisection_iterations + per_step - 1) / per_step;
    return steps;
}

/* A plan spread over k steps takes effect k - 1 step periods after its request: plan for
 * then, assuming the present ground speed meanwhile (the plan in force holds it). */
static auvmpc_real lead_request(const auvmpc_schedule *scheduler,
                                const auvmpc_schedule_settings *settings,
                                auvmpc_schedule_request *request)
{
    const int per_step = settings->simulations_per_step;
    auvmpc_real lead;
    int steps;
    if (!scheduler->has_plan || per_step == 0) {
        return AUVMPC_R(0.0); /* made at once: no lead */
    }
    steps = plan_steps(settings);
    lead = (auvmpc_real)(steps - 1) * settings->step_period;
    if (!(lead < request->time_left)) {
        return AUVMPC_R(0.0); /* too close to the deadline to lead it */
    }
    request->distance -= (request->surge_speed + request->current_along) * lead;
    request->time_left -= lead;
    return lead;
}

static auvmpc_status step_with_request(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                       const auvmpc_schedule_settings *settings, auvmpc_real t,
                                       int due, auvmpc_schedule_request *request, int *updated);

/* 1 if a periodic plan for the waypoint of the plan in force is held back: with re-planning
 * at the switch, a vehicle that reaches the acceptance circle at its present ground speed
 * within twice the time a spread plan takes to take effect would get a plan for a few
 * seconds at most (measured: full thrust for a fraction of a second's lateness, 1 m/s more
 * speed at the switch), which the next leg, planned at the switch anyway, then inherits as
 * a speed transient (Table 2 at 1 m/s: the last waypoint 12 s early). */
static int holds(const auvmpc_schedule *scheduler, const auvmpc_schedule_settings *settings,
                 const auvmpc_schedule_request *request)
{
    const int per_step = settings->simulations_per_step;
    auvmpc_real hold, speed;
    if (!scheduler->has_plan || !settings->replan_at_switch || per_step == 0 ||
        scheduler->plan.target != request->target) {
        return 0;
    }
    hold = AUVMPC_R(2.0) * (auvmpc_real)plan_steps(settings) * settings->step_period;
    speed = request->surge_speed + request->current_along;
    return speed > AUVMPC_R(0.0) && request->distance < speed * hold;
}

auvmpc_status auvmpc_schedule_step(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                    const auvmpc_schedule_settings *settings,
                                    const auvmpc_guidance_manager *manager, auvmpc_real t,
                                    const auvmpc_real x[AUVMPC_NX],
                                    const auvmpc_real *current, int *updated)
{
    auvmpc_schedule_request request;
    int due = 0;
    auvmpc_status status;
    if (updated == NULL) {
        return AUVMPC_STATUS_INVALID_ARGUMENT;
    }
    status = auvmpc_model_check(model); /* checked on every call, not only when planning */
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    status = auvmpc_schedule_is_due(scheduler, settings, manager, t, &due);
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    /* Build even when not due, so that bad arguments are reported on every call. */
    status = auvmpc_schedule_request_build(settings, manager, t, x, current, &request);
    if (status != AUVMPC_STATUS_OK) {
        return status; /* MISSION_COMPLETE included: nothing changes */
    }
    return step_with_request(scheduler, model, settings, t, due, &request, updated);
}

/* Preconditions: schedule_internal.h (what the public function checks above). */
auvmpc_status auvmpc_schedule_step_core(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                        const auvmpc_schedule_settings *settings,
                                        const auvmpc_guidance_manager *manager, auvmpc_real t,
                                        const auvmpc_real x[AUVMPC_NX],
                                        const auvmpc_real *current, int *updated)
{
    auvmpc_schedule_request request;
    const int due = due_core(scheduler, settings, manager, t);
    auvmpc_status status;
    /* Nothing to plan and nothing in progress: step_with_request would only clear the flag,
     * so the request (the leg, the current terms: four sines and cosines) is not built. The
     * request's own failures cannot happen here but for a completed mission: t is finite
     * and so is every waypoint's time. */
    if (!due && !scheduler->job_active) {
        if (manager->complete) {
            return AUVMPC_STATUS_MISSION_COMPLETE;
        }
        *updated = 0;
        return AUVMPC_STATUS_OK;
    }
    status = auvmpc_schedule_request_core(settings, manager, t, x, current, due, &request);
    if (status != AUVMPC_STATUS_OK) {
        return status; /* MISSION_COMPLETE included: nothing changes */
    }
    return step_with_request(scheduler, model, settings, t, due, &request, updated);
}

/* The step once the request is built (both the public function and the core). */
static auvmpc_status step_with_request(auvmpc_schedule *scheduler, const auvmpc_model *model,
                                       const auvmpc_schedule_settings *settings, auvmpc_real t,
                                       int due, auvmpc_schedule_request *request, int *updated)
{
    auvmpc_real lead;
    auvmpc_status status;
    /* A plan in progress for a waypoint that is behind us now is dropped. */
    if (scheduler->job_active &&
        !(settings->replan_at_switch && scheduler->job.request.target != request->target)) {
        return continue_job(scheduler, model, settings, t, updated);
    }
    if (due && holds(scheduler, settings, request)) {
        due = 0;
    }
    if (!due) {
        scheduler->job_active = 0;
        *updated = 0;
        return AUVMPC_STATUS_OK;
    }
    lead = lead_request(scheduler, settings, request);
    /* Built in place: auvmpc_schedule_job_start writes the whole job (zeroed padding
     * included) only on success, so a refused plan leaves the scheduler's job untouched,
     * and no copy of the job is staged on this frame, which stays live while the plan runs. */
    status = auvmpc_schedule_job_start_factor(&scheduler->job, model, settings, request,
                                              plan_factor(scheduler));
    if (status != AUVMPC_STATUS_OK) {
        return status;
    }
    scheduler->job.requested_at = t;
    scheduler->job.effective_at = t + lead;
    scheduler->job_active = 1;
    return continue_job(scheduler, model, settings, t, updated);
}

