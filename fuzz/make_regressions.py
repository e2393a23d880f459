#!/usr/bin/env python3
"""Writes fuzz/regressions/api/: one input per bug the API harness found (docs/ROBUSTNESS.md).

Each input is the smallest call sequence that fails a check of fuzz/fuzz_api.c against the
library as it was before its fix, and passes after it. They are written out byte by byte, with
the harness's reading order in the comments, so that they keep their meaning when the harness
grows (a raw libFuzzer crash file only means something to the harness that found it). Every
input is replayed in both real types by ctest fuzz.regressions.<real>; where the two types
need different bytes there are two files.

Run from anywhere: python3 fuzz/make_regressions.py
"""
import os
import struct

# Operation indices (operations[] in fuzz_api.c).
(PARAMS, MODEL_EVAL, GMRES, SOLVER_SETTINGS, SOLVER_INIT, SOLVER_UPDATE, SOLVER_INSPECT,
 CORRUPT, GUIDANCE, MANAGER_INIT, MANAGER_UPDATE, SCHEDULE, SCHEDULER, ESTIMATOR, AP_INIT,
 AP_STEP, AP_START, SIM, STATUS_NAME) = range(19)

# rd_real bytes: 0 the typical value, then the edge cases.
TYPICAL, ZERO, NAN, HALF_BIG, TINY, RAW, MILLI, MICRO = 0, 128, 132, 137, 138, 145, 142, 144
D_P = 18  # index of D_p in param_field()
BASELINE = 0  # default preset, LOS, short mission, current, DVL

# A state whose surge speed is AUVMPC_BIG / 2: finite for the argument checks, but its sweep
# overflows.
HUGE_SURGE_STATE = [TYPICAL, TYPICAL, TYPICAL, HALF_BIG, TYPICAL, TYPICAL]
TYPICAL_REFERENCE = [TYPICAL] * 3

REGRESSIONS = {
    # gmres.c: history was written before a NON_FINITE return. A 5 x 5 diagonally dominant
    # system, kmax 6, history on, the third operator product NaN (mid-iteration).
    "gmres-history-written-on-non-finite": [
        BASELINE, GMRES,
        1,          # not big
        4,          # n = 1 + 4 % 8 = 5
        5,          # kmax = 1 + 5 % 8 = 6
        TYPICAL,    # tolerance 1e-6
        1,          # kind: diagonally dominant
        0, 2,       # NaN from product 2
        1,          # history
        7,          # matrix generator seed
        0, TYPICAL, 1, TYPICAL, 2, TYPICAL, 3, TYPICAL,  # four matrix edits, unchanged
    ] + [TYPICAL] * 9,  # b = 1 (5 values) and x = 0 (4 values), interleaved
    # cgmres_inspect.c (then cgmres.c): auvmpc_cgmres_cost wrote *cost, then returned NON_FINITE.
    "cgmres-cost-written-on-non-finite": [
        BASELINE, SOLVER_INSPECT, 3,  # which: cost
        0,                            # the world's solver
    ] + HUGE_SURGE_STATE + TYPICAL_REFERENCE + [TYPICAL],  # t
    # cgmres_inspect.c (then cgmres.c): auvmpc_cgmres_optimality returned OK with a NaN norm.
    "cgmres-optimality-ok-with-non-finite-norm": [
        BASELINE, SOLVER_INSPECT, 2,  # which: optimality
        0,
    ] + HUGE_SURGE_STATE + TYPICAL_REFERENCE + [TYPICAL, 1],  # t, with values
    # cgmres_start.c (then cgmres.c): auvmpc_cgmres_start reported a NaN residual (AUVMPC_BIG documented).
    "cgmres-initialize-reports-non-finite-residual": [
        BASELINE, SOLVER_INIT,
        0,        # the world's solver
        TYPICAL,  # t
        0,        # an output
    ] + HUGE_SURGE_STATE + TYPICAL_REFERENCE,
    # model.c: D_p = AUVMPC_BIG / 2 is finite, but rho K_T D_p^4 overflows; init accepted it.
    "model-init-derived-gain-overflows": [
        BASELINE, PARAMS,
        0,              # one change
        D_P, HALF_BIG,  # D_p
    ],
    # guidance.c: a leg from (0, 0) to (subnormal, 0) passed the zero-length test; along and
    # cross came back NaN with OK.
    "guidance-leg-squared-length-underflows": [
        BASELINE, GUIDANCE,
        TYPICAL,                   # the angle to wrap
        0,                         # leg 0 -> 1 of the mission
        1,                         # guidance settings unchanged
        TYPICAL, TYPICAL, TYPICAL,  # from: wp0 = (0, 0, 0)
        TINY, ZERO, TYPICAL,       # to: (subnormal, 0), wp1's time
    ] + [TYPICAL] * 6,             # the vehicle at the start state (0, 0)
    # autopilot.c: a NaN time returned NON_FINITE without the safe command.
    "autopilot-non-finite-time-without-safe-command": [
        BASELINE, AP_STEP,
        0,    # one step
        0,    # the world's autopilot
        7,    # timing: a time from the input ...
        NAN,  # ... NaN
        3,    # no measurement fault
    ],
    # cgmres_inspect.c (then cgmres.c): auvmpc_cgmres_set_solution took a subnormal dummy (> 0) whose multiplier
    # 1 / (2 w) is inf, with OK; a get then returned the inf.
    "cgmres-set-solution-subnormal-dummy": [
        BASELINE, SOLVER_INSPECT, 1,  # which: set
        0,
    ] + [TYPICAL] * 6 + TYPICAL_REFERENCE + [
        1, 0,                         # with dummies, without multipliers
        0, TYPICAL, TINY, TYPICAL,    # input 0: its dummy subnormal
        1, 0, 0, 0, 2, 0, 0, 0, 3, 0, 0, 0,  # three edits that change nothing
        SOLVER_INSPECT, 0,            # which: get
        0,
    ] + [TYPICAL] * 6 + TYPICAL_REFERENCE + [1],  # with dummies
    # model.c: the propeller speed of a huge thrust over a tiny (valid) thrust gain was inf,
    # with OK. Float: D_p = 0.32e-6 * 1e-3 (gain ~2e-36), thrust AUVMPC_BIG / 2.
    "model-propeller-speed-overflows-float": [
        BASELINE, PARAMS,
        1,                           # two changes
        D_P, MICRO, D_P, MILLI,      # D_p * 1e-6 * 1e-3
        1,                           # adopt the model
        MODEL_EVAL,
        0,                           # the world's model
    ] + [TYPICAL] * 6 + [
        HALF_BIG, TYPICAL, TYPICAL,  # inputs: thrust AUVMPC_BIG / 2
        0,                           # no current
        TYPICAL,                     # dt
    ],
    # The same in double: D_p = 1e-50 as raw bits (gain ~2e-198).
    "model-propeller-speed-overflows-double": [
        BASELINE, PARAMS,
        0,
        D_P, RAW,
    ] + list(struct.pack("<d", 1e-50)) + [
        1,
        MODEL_EVAL,
        0,
    ] + [TYPICAL] * 6 + [HALF_BIG, TYPICAL, TYPICAL, 0, TYPICAL],
}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "regressions", "api")
    os.makedirs(out, exist_ok=True)
    for name in os.listdir(out):
        if name not in REGRESSIONS and not name.startswith("."):
            os.remove(os.path.join(out, name))  # inputs of an older harness
    for name, data in REGRESSIONS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(bytes(data))
    print(f"wrote {len(REGRESSIONS)} regression inputs to {out}")


if __name__ == "__main__":
    main()
