#!/usr/bin/env python3
"""Writes the seed corpus fuzz/corpus/api/ of the API harness fuzz/fuzz_api.c (docs/ROBUSTNESS.md).

The harness reads its input as a program: byte 0 picks the baseline, then each byte picks an
operation (index modulo the operation count) whose arguments follow. A zero byte always means
"the typical value", and an exhausted input reads as zeros, so short seeds stand for long, valid
call sequences that libFuzzer then mutates. Run from anywhere: python3 fuzz/make_corpus.py
"""
import os

# Operation indices, in the order of operations[] in fuzz_api.c.
(PARAMS, MODEL_EVAL, GMRES, SOLVER_SETTINGS, SOLVER_INIT, SOLVER_UPDATE, SOLVER_INSPECT,
 CORRUPT, GUIDANCE, MANAGER_INIT, MANAGER_UPDATE, SCHEDULE, SCHEDULER, ESTIMATOR, AP_INIT,
 AP_STEP, AP_START, SIM, STATUS_NAME) = range(19)

# Baseline flags (byte 0).
PAPER, PURE_PURSUIT, TABLE2, NO_CURRENT, NO_DVL = 1, 2, 4, 8, 16

# rd_real edge cases (see rd_real): byte values.
NAN, INF, BIG, TINY = 132, 133, 135, 138


def steps(count, fault=3, every=0, teleport=2):
    """Bytes of one AP_STEP operation: count steps (1..24) with no fault, and a jump next to the
    active waypoint every `every` steps (0: never)."""
    out = [AP_STEP, count - 1]
    for k in range(count):
        f = teleport if every and k % every == every - 1 else fault
        out += [0, 0, f]  # the world's autopilot, nominal time, fault kind
    return out


SEEDS = {
    # the model: odd parameters, then every evaluation, also with NaN and huge inputs
    "model": [0, PARAMS, 0, 18, 70, 1, MODEL_EVAL, 0, 0, 0, 0, NAN, 0, 0, 0, 0, 0, 1,
              MODEL_EVAL, 0, BIG, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0],
    # GMRES: a small dense system, a big one, and a NaN product mid-iteration
    "gmres": [0, GMRES, 1, 5, 5, 0, 1, 0, 9, GMRES, 0, 90, 3, 0, 1, 0, 1,
              GMRES, 1, 6, 6, 0, 0, 0, 3, 1],
    # solver settings (horizon, kmax), start-up and updates
    "solver": [0, SOLVER_SETTINGS, 0, 12, 0, 0, 1, SOLVER_INIT, 0, SOLVER_UPDATE, 7,
               SOLVER_INSPECT, 0, SOLVER_INSPECT, 2, SOLVER_INSPECT, 3, SOLVER_INSPECT, 4],
    # forced divergence: huge inputs in the solution, then updates (recovery)
    "diverge": [0, SOLVER_UPDATE, 2, CORRUPT, 0, 7, 0, 141, 1, 141, 2, 143, 3, 143,
                SOLVER_UPDATE, 7],
    # guidance laws and the waypoint manager
    "guidance": [PURE_PURSUIT, GUIDANCE, 0, 0, 0, 1, GUIDANCE, 140, 0, 0, 4, 0, 0, TINY],
    # a mission of the manager flown to completion by jumps from waypoint to waypoint
    "manager": [0, MANAGER_INIT, 1, 3, 0, 0, 1, MANAGER_UPDATE, 0, 0, 0, 0, 0, 15]
               + [0] * 8 * 16,
    # plans: on time, too late, too early, past due, spread over job steps
    "schedule": [0, SCHEDULE, 0, 0, 4, 0, 0, SCHEDULE, 0, 0, 4, 0, 1,
                 SCHEDULE, 0, 0, 4, 0, 127, SCHEDULE, 0, 0, 4, 0, 140],
    # the periodic scheduler and the current estimator
    "scheduler": [0, SCHEDULER, 0, 0, 0, 0, 0, SCHEDULER, 0, 20, 0, ESTIMATOR, 0, 0, 7,
                  SCHEDULER, 1, 0, 0, 0],
    # the autopilot over Table 2: a few hundred steps with jumps along the mission
    "mission": [TABLE2] + steps(24) + steps(24, every=6) * 12,
    # sensor faults: NaN state components mid-run, then recovery
    "faults": [0] + steps(12) + [AP_STEP, 7] + [0, 0, 0, 0, NAN] * 8 + steps(12),
    # autopilot settings and mission edits, ahead-of-loop start, then steps
    "autopilot": [PAPER | NO_DVL, AP_INIT, 1, 1, 1, 0, 0, AP_START, 0, 3] + steps(16),
    # tiny closed-loop runs, and the status names
    "sim": [NO_CURRENT, SIM, 8, 1, SIM, 65, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 200,
            STATUS_NAME, 5, STATUS_NAME, 0],
}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = os.path.join(here, "corpus", "api")
    os.makedirs(out, exist_ok=True)
    for name, data in SEEDS.items():
        with open(os.path.join(out, name), "wb") as f:
            f.write(bytes(data))
    print(f"wrote {len(SEEDS)} seeds to {out}")


if __name__ == "__main__":
    main()
