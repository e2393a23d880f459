"""The float and the double builds of the solver agree, at start-up and in closed loop.

Both builds run the same algorithm on the same initial state and reference; each closes its own
loop with the plant of its own real type (Model.rk4_step, as firmware would). Their commands
may differ only by the rounding of float, and the tolerance below says how large that can be:

* start-up: both Newton iterates are within kappa ||rhs|| of the exact optimum, kappa =
  ||A^-1|| of the condensed Jacobian (measured from the double build) and rhs the condensed
  Newton residual each build is left with (its float value carries the rounding of F,
  amplified by the condensation);
* each update: float forms the Jacobian products by forward differences with the step
  h = AUVMPC_FD_STEP = 1e-3 of config.h, relative accuracy h + eps/h, so its solution step
  differs by that fraction of the step; the continuation does not amplify earlier differences
  (dF/dt = -zeta F with |1 - zeta dt| <= 1), so they add up at most: (h + eps/h) times the sum
  of the normalised solution steps so far;
* the plants: the float plant's state differs by its rounding, which moves the optimum by the
  sensitivity of the first input to the reduced state (measured by Newton in double) times the
  state difference;
* a factor 2 for the second-order terms of these first-order estimates.

The comparison needs both libraries, so it runs once, in the float pass of ctest.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness import Model, Native, load
from pyharness.solver import Solver

UPDATES = 50
FLOAT_FD_STEP = 1.0e-3  # AUVMPC_FD_STEP of the float build (config.h)
EXAMPLES = 20


def _floats(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False, allow_subnormal=False)


@pytest.fixture(scope="module")
def pair(lib: Native) -> dict[str, tuple[Native, Model]]:
    if lib.real != "float":
        pytest.skip("float against double runs once, in the float pass")
    double = load("double")
    return {"float": (lib, Model(lib)), "double": (double, Model(double))}


def reduced(x: np.ndarray, heading: float) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    return np.array([math.atan2(math.sin(x[2] - heading), math.cos(x[2] - heading)), *x[3:]])


def sensitivity(solver: Solver, x: np.ndarray, ref: tuple[float, float, float]) -> float:
    """max over the reduced state components z_k of ||d uh_0 / d z_k||_inf (central
    differences of the start-up Newton solution; step 1e-4, far above its 1e-9 tolerance)."""
    step, worst = 1.0e-4, 0.0
    for k in (2, 3, 4, 5):  # psi, u, v, r
        firsts = []
        for sign in (1.0, -1.0):
            moved = x.copy()
            moved[k] += sign * step
            assert solver.start(0.0, moved, ref).status == "ok"
            firsts.append(solver.normalised()[0][0])
        worst = max(worst, float(np.max(np.abs(firsts[0] - firsts[1]))) / (2 * step))
    return worst


def noise_of_f(lib: Native, n: int) -> float:
    """Rounding of ||F|| (8 sqrt(N) eps per row of an N-step sweep, sqrt(9N) rows)."""
    return 8.0 * math.sqrt(n) * math.sqrt(9.0 * n) * lib.eps


def run(lib: Native, model: Model, x0: np.ndarray, ref: tuple[float, float, float],
        preset: str) -> dict[str, Any]:
    solver = Solver(lib, model, preset=preset)
    dt = float(solver.ptr.settings.sampling_time)
    start = solver.start(0.0, x0, ref)
    assert start.status == "ok", start
    uh0 = solver.normalised()
    result: dict[str, Any] = {"solver": solver, "start": start.inputs.astype(np.float64),
                              "rhs": float(np.linalg.norm(solver.newton_rhs(0.0, x0, ref))),
                              "amplification": float(np.max(
                                  1.0 + solver.barrier * np.abs(uh0[0]) / uh0[1] +
                                  solver.barrier * np.abs(uh0[0]) * uh0[2] / uh0[1]**2))}
    x = np.asarray(x0, dtype=lib.np_dtype)
    previous = uh0[0]
    inputs, steps, states = [], [], []
    for k in range(UPDATES):
        out = solver.update(k * dt, x, ref)
        assert out.status == "ok", out
        inputs.append(out.inputs.astype(np.float64))
        current = solver.normalised()[0]
        steps.append(float(np.max(np.abs(current - previous))))
        previous = current
        x = model.rk4_step(x, out.inputs, dt)
        states.append(reduced(x, ref[1]))
    result.update(inputs=np.array(inputs), steps=np.array(steps), states=np.array(states))
    return result


def agreement(pair: dict[str, tuple[Native, Model]], x0: np.ndarray,
              ref: tuple[float, float, float], preset: str) -> dict[str, float]:
    flt_lib, _ = pair["float"]
    runs = {real: run(*pair[real], x0, ref, preset) for real in ("float", "double")}
    f, d = runs["float"], runs["double"]
    solver = d["solver"]
    h = solver.half_range
    # kappa and the sensitivity at the start (double build, at its own solution).
    solver.start(0.0, x0, ref)
    kappa = 1.0 / np.linalg.svd(solver.condensed_matrix(0.0, x0, ref), compute_uv=False)[-1]
    slope = sensitivity(solver, np.asarray(x0, dtype=np.float64), ref)
    n = solver.steps

    noise = noise_of_f(flt_lib, n) * f["amplification"]
    start_tol = 2.0 * kappa * (f["rhs"] + d["rhs"] + 2.0 * noise)
    start_diff = np.abs(f["start"] - d["start"]) / h
    assert np.all(start_diff <= start_tol), (start_diff, start_tol)

    relative = FLOAT_FD_STEP + flt_lib.eps / FLOAT_FD_STEP
    drift = np.cumsum(d["steps"])
    state_diff = np.max(np.abs(f["states"] - d["states"]), axis=1)
    state_diff = np.concatenate([[0.0], state_diff[:-1]])  # update k sees the state of k - 1
    loop_tol = 2.0 * (start_tol / 2.0 + relative * drift + slope * state_diff)
    loop_diff = np.max(np.abs(f["inputs"] - d["inputs"]) / h, axis=1)
    worst = int(np.argmax(loop_diff / loop_tol))
    assert np.all(loop_diff <= loop_tol), (
        f"update {worst}: normalised difference {loop_diff[worst]:.3g} > {loop_tol[worst]:.3g}")
    last = np.abs(f["inputs"][-1] - d["inputs"][-1])
    every = np.max(np.abs(f["inputs"] - d["inputs"]), axis=0)
    first = np.abs(f["start"] - d["start"])
    return {"start_thrust_N": float(first[0]), "start_rudder_deg": math.degrees(max(first[1:])),
            "last_thrust_N": float(last[0]), "last_rudder_deg": math.degrees(max(last[1:])),
            "loop_thrust_N": float(every[0]), "loop_rudder_deg": math.degrees(max(every[1:])),
            "worst_ratio": float(max(np.max(start_diff / start_tol), np.max(loop_diff / loop_tol)))}


FIGURES: list[dict[str, float]] = []


@pytest.fixture(scope="module", autouse=True)
def report_figures(lib: Native):
    FIGURES.clear()
    yield
    if FIGURES:
        worst = {k: max(f[k] for f in FIGURES) for k in FIGURES[0]}
        print(f"\nfloat vs double over {len(FIGURES)} cases: "
              + ", ".join(f"{k} {v:.3g}" for k, v in worst.items()))


def test_heading_step_of_30_deg(pair: dict[str, tuple[Native, Model]]) -> None:
    double_model = pair["double"][1]
    x0 = np.array([0.0, 0.0, math.radians(30.0), 1.8, 0.0, 0.0])
    ref = (1.8, 0.0, double_model.thrust_for_surge_speed(1.8))
    FIGURES.append(agreement(pair, x0, ref, "default"))


@settings(max_examples=EXAMPLES)
@given(u=_floats(1.2, 2.2), v=_floats(-0.2, 0.2), r=_floats(-0.1, 0.1),
       error_deg=_floats(-60.0, 60.0), psi_d=_floats(-math.pi, math.pi),
       u_d=_floats(1.2, 2.0), offset=_floats(-20.0, 20.0),
       preset=st.sampled_from(["default", "paper"]))
def test_float_and_double_agree(pair: dict[str, tuple[Native, Model]], u: float, v: float,
                                r: float, error_deg: float, psi_d: float, u_d: float,
                                offset: float, preset: str) -> None:
    double_model = pair["double"][1]
    x0 = np.array([0.0, 0.0, psi_d + math.radians(error_deg), u, v, r])
    ref = (u_d, psi_d, double_model.thrust_for_surge_speed(u_d) + offset)
    FIGURES.append(agreement(pair, x0, ref, preset))
