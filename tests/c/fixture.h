/* The shared fixture of the C tests: the shipped vehicle, the Table 2 mission, and the small
 * helpers more than one test file needs, written once so that a test file holds only its
 * module's tests. tests/CMakeLists.txt builds fixture.c once per real type and links it into
 * every test program. Public headers only, like the tests. */
#ifndef AUVMPC_TEST_FIXTURE_H
#define AUVMPC_TEST_FIXTURE_H

#include "auvmpc/c_auv4_surrogate.h"
#include "auvmpc/c_auv4_table2.h"
#include "auvmpc/sim.h"

/* Failures of the checks made inside the fixture: check.h's counter is per translation unit,
 * so check_report() adds these to the test file's own. */
int fixture_failures(void);

/* ---- the shipped vehicle and Table 2 --------------------------------------------------- */

/* The C-AUV#4 surrogate (AUVMPC_C_AUV4_SURROGATE_PARAMS), initialised (zeroed first, so that
 * two fixtures are byte for byte equal). */
auvmpc_model fixture_model(void);

#define FIXTURE_TABLE2_COUNT AUVMPC_C_AUV4_TABLE2_WAYPOINT_COUNT
/* The waypoints of the paper's Table 2 (AUVMPC_C_AUV4_TABLE2_WAYPOINTS). */
extern const auvmpc_guidance_waypoint fixture_table2[FIXTURE_TABLE2_COUNT];

/* The preset's autopilot settings for @p law with Table 2's acceptance radius. */
void fixture_table2_settings(auvmpc_preset preset, auvmpc_guidance_law law,
                             auvmpc_autopilot_settings *settings);

/* Run settings of Table 2: its current and initial state, @p duration seconds. */
void fixture_table2_sim(auvmpc_real duration, auvmpc_sim_settings *config);

/* ---- small helpers ----------------------------------------------------------------------- */

/* x = (px, py, psi, u, v, r = 0). */
void fixture_set_state(auvmpc_real x[AUVMPC_NX], double px, double py, double psi, double u,
                       double v);

/* An angle wrapped to (-pi, pi] by auvmpc_guidance_wrap_angle, in double. */
double fixture_wrap(double angle);

/* The measurement a DVL gives of plant state @p x in @p current: the state (velocities over
 * ground) and the water track, the velocity through the water. */
void fixture_measure(const auvmpc_real x[AUVMPC_NX], const auvmpc_model_current *current,
                     auvmpc_autopilot_measurement *m);

/* 1 when the inputs are inside the model's bounds. */
int fixture_in_bounds(const auvmpc_model *model, const auvmpc_real in[AUVMPC_NU]);

/* The PD heading controller of the closed loops without the NMPC: d = err - 1.5 r, clamped to
 * 15 deg (d2 = d, d4 = -d turns to starboard for d > 0). */
double fixture_pd_rudder(double heading_error, double yaw_rate);

/* 1 when @p n samples are equal but for the wall time of the step. */
int fixture_same_samples(const auvmpc_sim_sample *a, const auvmpc_sim_sample *b, int n);

/* A 200 m square flown counter-clockwise from the origin, 100 s a side. */
extern const auvmpc_guidance_waypoint fixture_square[4];

/* A manager of @p count waypoints (zeroed first), acceptance radius 25 m. */
auvmpc_guidance_manager fixture_manager(const auvmpc_guidance_waypoint *w, int count);

/* ---- the scheduler's tests (test_schedule_*.c, test_estimator.c) ------------------------ */

/* The estimator's default time constant. */
extern const auvmpc_estimator_settings fixture_tau30;
/* Current estimate: exact arithmetic on 0.2 m/s components. */
#define FIXTURE_EST_TOL (AUVMPC_USE_FLOAT ? 1e-5 : 1e-12)

/* A two-leg mission: 400 m north in 250 s, then 300 m east in 185 s. */
extern const auvmpc_guidance_waypoint fixture_leg_mission[3];

/* The preset's schedule settings, checked to validate. */
auvmpc_schedule_settings fixture_schedule_preset(auvmpc_preset which);

/* A request toward waypoint 1: distance, time left, surge speed, along-track current. */
auvmpc_schedule_request fixture_request(double distance, double time_left, double u0, double c);

#endif
