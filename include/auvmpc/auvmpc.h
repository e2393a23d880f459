/**
 * @file auvmpc.h
 * @brief Umbrella header: every public module of auvmpc.
 */
#ifndef AUVMPC_AUVMPC_H
#define AUVMPC_AUVMPC_H

#include "auvmpc/config.h"
#include "auvmpc/status.h"
#include "auvmpc/model.h"
#include "auvmpc/gmres.h"
#include "auvmpc/cgmres.h"
#include "auvmpc/autopilot.h"
#include "auvmpc/sim.h"
#include "auvmpc/guidance.h"
#include "auvmpc/estimator.h"
#include "auvmpc/navigation.h"
#include "auvmpc/schedule.h"

#endif /* AUVMPC_AUVMPC_H */
