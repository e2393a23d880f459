/* Private to the autopilot's sources (not installed, not part of the API):
 *   autopilot_settings.c  start-up: the presets and the settings' validation
 *   autopilot_init.c      start-up: init, update_settings, what the settings derive
 *   autopilot.c           real time: check, the step as its phases, and start
 *   autopilot_adapt.c     real time: what the default preset adds to the paper's step
 * The functions below are called by the step on its own, initialised autopilot, with a finite
 * state (the step's checks): they check nothing. */
#ifndef AUVMPC_AUTOPILOT_INTERNAL_H
#define AUVMPC_AUTOPILOT_INTERNAL_H

#include "auvmpc/autopilot.h"

#include "../core/core_internal.h"

/* Marks an initialised autopilot (autopilot_init.c); a zeroed or garbage struct is refused. */
#define AUTOPILOT_MAGIC 0x4155544fu

/* The state the NMPC predicts from (water_relative): @p x with the body velocities through the
 * water (the step's current), into @p z. */
void auvmpc_autopilot_solver_state(const auvmpc_autopilot *ap, const auvmpc_real x[AUVMPC_NX],
                                   auvmpc_real z[AUVMPC_NX]);

/* The NMPC's rudder weights for the water-relative surge speed of @p z (rudder_weight_speed). */
void auvmpc_autopilot_rudder_weights(auvmpc_autopilot *ap, const auvmpc_real z[AUVMPC_NX]);

/* The LOS lookahead, and the scheduler's path lookahead, for the latest plan's speed
 * (lookahead_turning_radii), into ap->adapted. */
void auvmpc_autopilot_adapt_lookahead(auvmpc_autopilot *ap);

/* The S-curve angle for the latest plan, and the S-curve on this step's course and heading
 * (extension_angle_max). */
void auvmpc_autopilot_plan_extension(auvmpc_autopilot *ap);
void auvmpc_autopilot_apply_extension(auvmpc_autopilot *ap);

/* The heading for the course @p chi_d: with crab_from_current, chi_d less the crab angle of the
 * step's current at the planned speed; otherwise @p psi_d, the guidance's. */
auvmpc_real auvmpc_autopilot_crab_heading(const auvmpc_autopilot *ap,
                                          const auvmpc_real x[AUVMPC_NX], auvmpc_real chi_d,
                                          auvmpc_real psi_d);

/* This step's command and speed into the scheduler's surge feedback (schedule.feedback_period). */
void auvmpc_autopilot_observe_surge(auvmpc_autopilot *ap, auvmpc_real t);

/* The approach limit of the LOS course on the far side of a leg after its turn
 * (approach_angle_max) on the step context's course and heading; @p switched: this step
 * switched onto the leg. */
void auvmpc_autopilot_limit_approach(auvmpc_autopilot *ap, const auvmpc_guidance_leg *leg,
                                     int switched);

#endif /* AUVMPC_AUTOPILOT_INTERNAL_H */
