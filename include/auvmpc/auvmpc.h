/**
 * @file auvmpc.h
 * @brief The firmware face: what a vehicle's control loop includes. Every module a firmware
 *        image links (no simulator: `auvmpc/sim.h` is host-side and included on its own).
 *
 * A firmware loop needs five calls (examples/firmware/firmware_loop.c):
 *   auvmpc_model_init()                  the vehicle (its parameters and bounds), once
 *   auvmpc_autopilot_settings_default()  a preset for a guidance law, once, then adjusted
 *   auvmpc_autopilot_init()              validates everything and takes the mission, once
 *   auvmpc_autopilot_start()             optional: the first plan and the NMPC's start-up
 *                                        before the mission clock runs
 *   auvmpc_autopilot_step()              every control period: measurement in, command out
 * and auvmpc_status_name() to log a status. The per-module headers below are for advanced use
 * (a solver or a filter on its own, tests, tuning).
 */
#ifndef AUVMPC_AUVMPC_H
#define AUVMPC_AUVMPC_H

#include "auvmpc/config.h"
#include "auvmpc/status.h"
#include "auvmpc/model.h"
#include "auvmpc/gmres.h"
#include "auvmpc/cgmres.h"
#include "auvmpc/guidance.h"
#include "auvmpc/estimator.h"
#include "auvmpc/navigation.h"
#include "auvmpc/schedule.h"
#include "auvmpc/autopilot.h"

#endif /* AUVMPC_AUVMPC_H */
