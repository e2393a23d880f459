/* Ranges for a fixed-point port: the whole Table 2 mission (default preset, LOS, Table 2
 * current, plant and measurement as in csrc/sim/sim.c), run step by step with
 * auvmpc_autopilot_step; after every step the largest magnitude of every state, input,
 * costate, multiplier and workspace array of the autopilot is recorded. Prints one table row
 * per quantity: name, max |x|, the integer bits of a signed Q format that holds it
 * (ceil(log2(max + 1)) + 1 sign bit) and the fraction bits left in a 32-bit word.
 *
 * The costates are not stored by the library (the backward sweep keeps them in a local
 * array): they are recomputed after each step by sweep_costates(), the backward sweep of
 * csrc/solver/cgmres_ocp.c with a max-tracker added. It calls the same terminal and stage functions
 * (Eq. 8, through the private csrc/solver/cgmres_internal.h) on the forward sweep that
 * auvmpc_cgmres_optimality() leaves in a separate work at the step's (t, x, reference), so
 * the mission is not disturbed. Only the costate recursion itself is repeated here: keep it in
 * step with backward_sweep().
 *
 * With --cross-flow the vehicle has cross-flow drag (Y_vv -200, Y_rr 2, N_vv -5, N_rr -30, the
 * bench's; the C-AUV#4 surrogate has none), so that the ranges of its forces are seen too; with
 * --lift the speed-proportional lift (Y_uv -300, Y_ur 200, N_uv 150, N_ur -600, the bench's).
 *
 *   ranges [--markdown] [--cross-flow] [--lift]   (built for double by auvmpc_embedded.cmake) */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "auvmpc/autopilot.h"
#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"
#include "../csrc/solver/cgmres_internal.h"

#define MAX_ROWS 128

typedef struct row {
    const char *name;
    const char *what;
    double max;
} row;

static row rows[MAX_ROWS];
static int row_count;

/* Records the largest |v[i * stride]| of n values under @p name. */
static void track(const char *name, const char *what, const auvmpc_real *v, int n, int stride)
{
    row *r = NULL;
    int i;
    for (i = 0; i < row_count; ++i) {
        if (strcmp(rows[i].name, name) == 0) {
            r = &rows[i];
            break;
        }
    }
    if (r == NULL) {
        if (row_count == MAX_ROWS) {
            return;
        }
        r = &rows[row_count++];
        r->name = name;
        r->what = what;
        r->max = 0.0;
    }
    for (i = 0; i < n; ++i) {
        const double a = fabs((double)v[i * stride]);
        if (a > r->max) {
            r->max = a;
        }
    }
}

static void track1(const char *name, const char *what, auvmpc_real v)
{
    track(name, what, &v, 1, 1);
}

static auvmpc_autopilot autopilot;
static auvmpc_cgmres_work probe;
static auvmpc_real values[9 * AUVMPC_N_MAX];

/* backward_sweep() of csrc/solver/cgmres_ocp.c recording the costates lambda = [lambda_e, lambda_u,
 * lambda_v, lambda_r] of every stage, on a work whose z and points hold the forward sweep of
 * the solver's solution. */
static void sweep_costates(const auvmpc_cgmres *s, const auvmpc_cgmres_work *wk,
                           const auvmpc_cgmres_reference *ref, auvmpc_real t)
{
    static const char *names[NZ] = {
        "costate lambda_e (heading error)", "costate lambda_u", "costate lambda_v",
        "costate lambda_r"};
    const int n = s->settings.horizon_steps;
    const auvmpc_real dt = auvmpc_cgmres_ocp_horizon(s, t) / (auvmpc_real)n;
    auvmpc_real lambda[NZ];
    int i, j;
    auvmpc_cgmres_ocp_terminal(s, ref, &wk->z[n * NZ], NULL, lambda);
    for (j = 0; j < NZ; ++j) {
        track1(names[j], "backward sweep (transient)", lambda[j]);
    }
    for (i = n - 1; i >= 0; --i) {
        const auvmpc_real *zi = &wk->z[i * NZ];
        auvmpc_real in[AUVMPC_NU], dl_dz[NZ], dl_du[AUVMPC_NU], vjp_nu[3], vjp_in[3], dh_dz[NZ];
        auvmpc_cgmres_ocp_raw_inputs(s, &s->solution.u[AUVMPC_NU * i], in);
        auvmpc_model_kinetics_vjp(&s->model, &wk->points[i], &lambda[Z_U], vjp_nu, vjp_in);
        track("vjp (d nu_dot/d inputs)^T lambda", "backward sweep (transient)", vjp_in, 3, 1);
        /* the rudder rate term depends on no state: prev = in leaves dl_dz as it is */
        auvmpc_cgmres_ocp_stage(s, ref, zi, in, in, NULL, NULL, dl_dz, dl_du, NULL);
        dh_dz[Z_E] = dl_dz[Z_E];
        dh_dz[Z_U] = dl_dz[Z_U] + vjp_nu[0];
        dh_dz[Z_V] = dl_dz[Z_V] + vjp_nu[1];
        dh_dz[Z_R] = lambda[Z_E] + vjp_nu[2];
        for (j = 0; j < NZ; ++j) {
            lambda[j] += dt * dh_dz[j];
            track1(names[j], "backward sweep (transient)", lambda[j]);
        }
    }
}

/* The cross-flow drag at a kinetics point (model_kernels.h): the products |v| v and |r| r, the
 * derivatives 2 |v| and 2 |r|, and the sway force and yaw moment (zero without the terms). */
static void cross_flow_ranges(const auvmpc_model *m, const auvmpc_model_kinetics_point *p)
{
    const auvmpc_real vv = AUVMPC_FABS(p->nu[1]) * p->nu[1];
    const auvmpc_real rr = AUVMPC_FABS(p->nu[2]) * p->nu[2];
    track1("cross-flow |v| v, |r| r", "kinetics point", vv);
    track1("cross-flow |v| v, |r| r", "kinetics point", rr);
    track1("cross-flow 2 |v|, 2 |r|", "kinetics point", AUVMPC_R(2.0) * p->nu[1]);
    track1("cross-flow 2 |v|, 2 |r|", "kinetics point", AUVMPC_R(2.0) * p->nu[2]);
    track1("cross-flow sway force", "kinetics point", m->p.Y_vv * vv + m->p.Y_rr * rr);
    track1("cross-flow yaw moment", "kinetics point", m->p.N_vv * vv + m->p.N_rr * rr);
}

/* The speed-proportional lift at a kinetics point (model_kernels.h): the products u v and u r
 * (its derivatives in v and r are u itself, its derivative in u is the force over u) and the
 * sway force and yaw moment (zero without the terms). */
static void lift_ranges(const auvmpc_model *m, const auvmpc_model_kinetics_point *p)
{
    const auvmpc_real uv = p->nu[0] * p->nu[1];
    const auvmpc_real ur = p->nu[0] * p->nu[2];
    track1("lift u v, u r", "kinetics point", uv);
    track1("lift u v, u r", "kinetics point", ur);
    track1("lift sway force", "kinetics point", m->p.Y_uv * uv + m->p.Y_ur * ur);
    track1("lift yaw moment", "kinetics point", m->p.N_uv * uv + m->p.N_ur * ur);
}

static void scan(const auvmpc_autopilot *ap, const auvmpc_real x[AUVMPC_NX],
                 const auvmpc_autopilot_output *out, auvmpc_real t)
{
    static const char *state_names[AUVMPC_NX] = {"state x (north)", "state y (east)",
                                                 "state psi", "state u", "state v",
                                                 "state r"};
    static const char *input_names[AUVMPC_NU] = {"input F_T", "input delta2", "input delta4"};
    static const char *z_names[AUVMPC_CGMRES_NZ] = {"solver.z e = psi - psi_d", "solver.z u",
                                                    "solver.z v", "solver.z r"};
    static const char *raw_names[3][AUVMPC_NU] = {
        {"horizon inputs F_T (raw)", "horizon inputs delta2 (raw)", "horizon inputs delta4 (raw)"},
        {"dummies w_F (raw)", "dummies w_d2 (raw)", "dummies w_d4 (raw)"},
        {"multipliers mu_F (raw)", "multipliers mu_d2 (raw)", "multipliers mu_d4 (raw)"}};
    static auvmpc_real raw[3][3 * AUVMPC_N_MAX];
    const auvmpc_cgmres *s = &ap->solver;
    const auvmpc_cgmres_solution *sol = &s->solution;
    const auvmpc_cgmres_work *wk = &s->work;
    const int n = 3 * s->settings.horizon_steps, kmax = s->settings.kmax;
    const auvmpc_gmres_workspace *g = &wk->gmres;
    auvmpc_cgmres_reference ref;
    const auvmpc_schedule *sc = &ap->scheduler;
    int i, j;
    for (i = 0; i < AUVMPC_NX; ++i) {
        track1(state_names[i], "measured state", x[i]);
    }
    for (i = 0; i < AUVMPC_NU; ++i) {
        track1(input_names[i], "command", out->inputs[i]);
    }
    track1("time t", "step argument", t);
    if (auvmpc_cgmres_get_solution(s, raw[0], raw[1], raw[2]) == AUVMPC_STATUS_OK) {
        for (i = 0; i < 3; ++i) {
            for (j = 0; j < AUVMPC_NU; ++j) {
                track(raw_names[i][j], "auvmpc_cgmres_get_solution", &raw[i][j], n / 3, 3);
            }
        }
    }
    track("solver.solution.u (normalised inputs)", "cgmres", sol->u, n, 1);
    track("solver.solution.w (normalised dummies)", "cgmres", sol->w, n, 1);
    track("solver.solution.mu (normalised multipliers)", "cgmres", sol->mu, n, 1);
    track("solver.solution.u_rate", "cgmres", sol->u_rate, n, 1);
    track("solver.work.g_base", "cgmres scratch", wk->g_base, n, 1);
    track("solver.work.g_shift", "cgmres scratch", wk->g_shift, n, 1);
    track("solver.work.g_probe", "cgmres scratch", wk->g_probe, n, 1);
    track("solver.work.u_probe", "cgmres scratch", wk->u_probe, n, 1);
    track("solver.work.rhs", "cgmres scratch", wk->rhs, n, 1);
    track("solver.work.diag", "cgmres scratch", wk->diag, n, 1);
    for (j = 0; j < AUVMPC_CGMRES_NZ; ++j) {
        track(z_names[j], "cgmres prediction", &wk->z[j], s->settings.horizon_steps + 1,
              AUVMPC_CGMRES_NZ);
    }
    for (i = 0; i < s->settings.horizon_steps; ++i) {
        const auvmpc_model_kinetics_point *p = &wk->points[i];
        track("points.nu", "kinetics point", p->nu, 3, 1);
        track1("points.tanh10u", "kinetics point", p->tanh10u);
        track1("points.uf2", "kinetics point", p->uf2);
        track1("points.uf", "kinetics point", p->uf);
        track1("points.beta_f", "kinetics point", p->beta_f);
        track1("points.rudder_diff", "kinetics point", p->rudder_diff);
        cross_flow_ranges(&s->model, p);
        lift_ranges(&s->model, p);
    }
    for (i = 0; i <= kmax; ++i) {
        track("gmres.basis", "gmres", &g->basis[i * AUVMPC_GMRES_DIM_MAX], n, 1);
    }
    track("gmres.hessenberg", "gmres", g->hessenberg,
          (AUVMPC_KMAX_MAX + 1) * AUVMPC_KMAX_MAX, 1);
    track("gmres.givens_cos", "gmres", g->givens_cos, kmax, 1);
    track("gmres.givens_sin", "gmres", g->givens_sin, kmax, 1);
    track("gmres.rhs", "gmres", g->rhs, kmax + 1, 1);
    track1("output.psi_d", "guidance", out->psi_d);
    track1("output.chi_d", "guidance", out->chi_d);
    track1("output.cross_track", "guidance", out->cross_track);
    track1("output.along_track", "guidance", out->along_track);
    track1("output.residual", "cgmres", out->residual);
    track1("output.residual_after", "cgmres", out->residual_after);
    track1("output.gmres_residual", "cgmres", out->gmres_residual);
    track("estimator.north/east", "current estimator", out->current, 2, 1);
    track1("plan.thrust (F_Tn)", "scheduler", sc->plan.thrust);
    track1("plan.surge_speed (u_d)", "scheduler", sc->plan.surge_speed);
    track1("plan.covered", "scheduler", sc->plan.covered);
    track1("plan.distance", "scheduler", sc->plan.distance);
    track1("plan.time_left", "scheduler", sc->plan.time_left);
    if (sc->job_active) {
        const auvmpc_schedule_job *jb = &sc->job;
        track1("job.request.distance", "scheduler job", jb->request.distance);
        track1("job.request.time_left", "scheduler job", jb->request.time_left);
        track1("job.request.surge_speed", "scheduler job", jb->request.surge_speed);
        track1("job.request.current_along", "scheduler job", jb->request.current_along);
        track1("job.request.current_cross", "scheduler job", jb->request.current_cross);
        track1("job.sim.inv_mass", "scheduler job", jb->sim.inv_mass);
        track1("job.sim.u0", "scheduler job", jb->sim.u0);
        track1("job.sim.h", "scheduler job", jb->sim.h);
        track1("job.sim.remainder", "scheduler job", jb->sim.remainder);
        track1("job.f_lo/f_hi/lo/hi (thrust brackets)", "scheduler job", jb->f_lo);
        track1("job.f_lo/f_hi/lo/hi (thrust brackets)", "scheduler job", jb->f_hi);
        track1("job.f_lo/f_hi/lo/hi (thrust brackets)", "scheduler job", jb->lo);
        track1("job.f_lo/f_hi/lo/hi (thrust brackets)", "scheduler job", jb->hi);
        track1("job.top/u_max/u_floor (speeds)", "scheduler job", jb->top);
        track1("job.top/u_max/u_floor (speeds)", "scheduler job", jb->u_max);
        track1("job.top/u_max/u_floor (speeds)", "scheduler job", jb->u_floor);
        track1("job.requested_at", "scheduler job", jb->requested_at);
    }
    track1("scheduler.anchor", "scheduler", sc->anchor);
    track1("scheduler.next_time", "scheduler", sc->next_time);
    track("model.M", "model constant", ap->solver.model.M, 9, 1);
    track("model.Minv", "model constant", ap->solver.model.Minv, 9, 1);
    track1("model.lift_gain/prop_gain", "model constant", ap->solver.model.lift_gain);
    track1("model.lift_gain/prop_gain", "model constant", ap->solver.model.prop_gain);
    track1("model.c_* (coriolis/munk)", "model constant", ap->solver.model.c_vr);
    track1("model.c_* (coriolis/munk)", "model constant", ap->solver.model.c_rr);
    track1("model.c_* (coriolis/munk)", "model constant", ap->solver.model.c_ur);
    track1("model.c_* (coriolis/munk)", "model constant", ap->solver.model.c_nur);
    track1("model.c_* (coriolis/munk)", "model constant", ap->solver.model.c_munk);
    track1("model.Y_vv/Y_rr/N_vv/N_rr (cross-flow)", "model constant", ap->solver.model.p.Y_vv);
    track1("model.Y_vv/Y_rr/N_vv/N_rr (cross-flow)", "model constant", ap->solver.model.p.Y_rr);
    track1("model.Y_vv/Y_rr/N_vv/N_rr (cross-flow)", "model constant", ap->solver.model.p.N_vv);
    track1("model.Y_vv/Y_rr/N_vv/N_rr (cross-flow)", "model constant", ap->solver.model.p.N_rr);
    track1("model.Y_uv/Y_ur/N_uv/N_ur (lift)", "model constant", ap->solver.model.p.Y_uv);
    track1("model.Y_uv/Y_ur/N_uv/N_ur (lift)", "model constant", ap->solver.model.p.Y_ur);
    track1("model.Y_uv/Y_ur/N_uv/N_ur (lift)", "model constant", ap->solver.model.p.N_uv);
    track1("model.Y_uv/Y_ur/N_uv/N_ur (lift)", "model constant", ap->solver.model.p.N_ur);
    /* the costates and the optimality function at the updated solution, for the step's
     * reference (the one the update tracked) */
    ref.surge_speed = out->surge_speed_d;
    ref.heading = out->psi_d;
    ref.thrust = out->thrust_nominal;
    {
        auvmpc_real norm;
        if (auvmpc_cgmres_optimality(s, &probe, t, x, &ref, values, &norm) == AUVMPC_STATUS_OK) {
            track("optimality F (9N rows)", "auvmpc_cgmres_optimality", values,
                  9 * s->settings.horizon_steps, 1);
            sweep_costates(s, &probe, &ref, t);
        }
    }
}

static int integer_bits(double max)
{
    return (int)ceil(log2(max + 1.0)) + 1;
}

int main(int argc, char **argv)
{
    static const auvmpc_guidance_waypoint waypoints[] = AUVMPC_C_AUV4_TABLE2_WAYPOINTS;
    const int count = AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT;
    auvmpc_model_params params = AUVMPC_C_AUV4_SURROGATE_PARAMS;
    const auvmpc_real x0[AUVMPC_NX] = AUVMPC_C_AUV4_TABLE2_INITIAL_STATE;
    int markdown = 0;
    auvmpc_model model;
    auvmpc_autopilot_settings settings;
    auvmpc_model_current current;
    auvmpc_real x[AUVMPC_NX], dt;
    int i, k, steps, completed = 0;

    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--markdown") == 0) {
            markdown = 1;
        } else if (strcmp(argv[i], "--cross-flow") == 0) {
            params.Y_vv = AUVMPC_R(-200.0);
            params.Y_rr = AUVMPC_R(2.0);
            params.N_vv = AUVMPC_R(-5.0);
            params.N_rr = AUVMPC_R(-30.0);
        } else if (strcmp(argv[i], "--lift") == 0) {
            params.Y_uv = AUVMPC_R(-300.0);
            params.Y_ur = AUVMPC_R(200.0);
            params.N_uv = AUVMPC_R(150.0);
            params.N_ur = AUVMPC_R(-600.0);
        }
    }
    if (auvmpc_model_init(&model, &params) != AUVMPC_STATUS_OK ||
        auvmpc_autopilot_settings_default(AUVMPC_PRESET_DEFAULT, AUVMPC_GUIDANCE_LOS,
                                         &settings) != AUVMPC_STATUS_OK) {
        fprintf(stderr, "ranges: model or settings rejected\n");
        return 2;
    }
    settings.acceptance_radius = AUVMPC_C_AUV4_TABLE2_ACCEPTANCE_RADIUS;
    if (auvmpc_autopilot_init(&autopilot, &model, &settings, waypoints, count) !=
        AUVMPC_STATUS_OK) {
        fprintf(stderr, "ranges: autopilot init rejected\n");
        return 2;
    }
    current.speed = AUVMPC_C_AUV4_TABLE2_CURRENT_SPEED;
    current.direction = AUVMPC_C_AUV4_TABLE2_CURRENT_DIRECTION;
    for (i = 0; i < AUVMPC_NX; ++i) {
        x[i] = x0[i];
    }
    dt = settings.solver.sampling_time;
    steps = (int)((waypoints[count - 1].t + AUVMPC_R(120.0)) / dt + AUVMPC_R(0.5));
    for (k = 0; k < steps && !completed; ++k) {
        const auvmpc_real t = (auvmpc_real)k * dt;
        const auvmpc_real rel = current.direction - x[AUVMPC_PSI];
        auvmpc_autopilot_measurement m;
        auvmpc_autopilot_output out;
        auvmpc_status status;
        for (i = 0; i < AUVMPC_NX; ++i) {
            m.state[i] = x[i];
        }
        m.has_water_velocity = 1;
        m.water_velocity[0] = x[AUVMPC_U] - current.speed * AUVMPC_COS(rel);
        m.water_velocity[1] = x[AUVMPC_V] - current.speed * AUVMPC_SIN(rel);
        status = auvmpc_autopilot_step(&autopilot, t, &m, &out);
        if (status == AUVMPC_STATUS_INVALID_ARGUMENT || status == AUVMPC_STATUS_OUT_OF_DOMAIN ||
            status == AUVMPC_STATUS_NOT_INITIALIZED) {
            fprintf(stderr, "ranges: step %d rejected (%s)\n", k, auvmpc_status_name(status));
            return 1;
        }
        completed = out.complete;
        if (!completed) {
            scan(&autopilot, x, &out, t);
            if (auvmpc_model_plant_rk4_step(&model, x, out.inputs, &current, dt, x) !=
                AUVMPC_STATUS_OK) {
                fprintf(stderr, "ranges: plant failed at step %d\n", k);
                return 1;
            }
        }
    }
    printf(markdown ? "Table 2 mission, %s, %d steps, %s%s%s\n\n"
                    : "# Table 2 mission, %s, %d steps, %s%s%s\n",
           AUVMPC_REAL_NAME, k, completed ? "completed" : "NOT completed",
           model.cross_flow ? ", with cross-flow drag" : "", model.lift ? ", with lift" : "");
    if (markdown) {
        printf("| quantity | where | max abs | integer bits (with sign) | fraction bits in 32 |\n");
        printf("|---|---|---:|---:|---:|\n");
    } else {
        printf("%-40s %-28s %12s %5s %5s\n", "# quantity", "where", "max_abs", "ibits",
               "fbits");
    }
    for (i = 0; i < row_count; ++i) {
        const int ib = integer_bits(rows[i].max);
        if (markdown) {
            printf("| %s | %s | %.4g | %d | %d |\n", rows[i].name, rows[i].what, rows[i].max,
                   ib, 32 - ib);
        } else {
            printf("%-40s %-28s %12.4g %5d %5d\n", rows[i].name, rows[i].what, rows[i].max, ib,
                   32 - ib);
        }
    }
    return completed ? 0 : 1;
}
