"""numpy front end of the C model (include/auvmpc/model.h), bound to one real type.

Every number comes from the C library; this module only shapes arrays and raises on a bad
status. State ``x = [x, y, psi, u, v, r]``, inputs ``[F_T, delta2, delta4]`` (N, rad, rad), a
current ``(speed m/s, direction rad)`` toward which the water flows, or None for still water.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Union

import numpy as np

from pyharness.native import Native
from pyharness.params import ParamsSource, build_model

STATE_NAMES = ("X", "Y", "PSI", "U", "V", "R")
INPUT_NAMES = ("FT", "D2", "D4")
X, Y, PSI, U, V, R = range(len(STATE_NAMES))
FT, D2, D4 = range(len(INPUT_NAMES))
NX, NU = len(STATE_NAMES), len(INPUT_NAMES)
Current = Union[Sequence[float], None]
InputSchedule = Union[np.ndarray, Sequence[float], Sequence[Sequence[float]],
                      Callable[[float, np.ndarray], Any]]
"""Inputs of a simulation: one row of 3 for all steps, a (steps x 3) array, or a function
``(t, x) -> inputs`` called at the start of each step."""


def check_layout(lib: Any) -> None:
    """Confirms that the index constants above are the C enums (auvmpc_model_state_index,
    auvmpc_model_input_index), so Python code can index arrays by name without retyping risk."""
    expected = {**{f"AUVMPC_{n}": i for i, n in enumerate(STATE_NAMES)}, "AUVMPC_NX": NX,
                **{f"AUVMPC_{n}": i for i, n in enumerate(INPUT_NAMES)}, "AUVMPC_NU": NU}
    wrong = {name: getattr(lib, name) for name, i in expected.items() if getattr(lib, name) != i}
    if wrong:
        raise RuntimeError(f"model.h indices changed, update pyharness.model: {wrong}")


class Model:
    """An initialised ``auvmpc_model`` of one real type with array-in, array-out methods."""

    def __init__(self, native: Native, params: ParamsSource = None) -> None:
        check_layout(native.lib)
        self.native = native
        self.ptr = build_model(native, params)

    # ---- the struct -----------------------------------------------------------------------
    @property
    def M(self) -> np.ndarray:
        """The inertia matrix M = M_RB + M_A (3 x 3) as the C library derived it."""
        return self.native.to_numpy(self.ptr.M, (3, 3))

    @property
    def input_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) bounds of [F_T, delta2, delta4] in N and rad."""
        p = self.ptr.p
        return (np.array([p.F_T_min, p.delta2_min, p.delta4_min]),
                np.array([p.F_T_max, p.delta2_max, p.delta4_max]))

    def current(self, current: Current) -> Any:
        """``auvmpc_model_current *`` for a (speed, direction) pair, ffi.NULL for None."""
        if current is None:
            return self.native.ffi.NULL
        speed, direction = current
        return self.native.ffi.new("auvmpc_model_current *", {"speed": speed, "direction": direction})

    # ---- derivatives ----------------------------------------------------------------------
    def derivative(self, x: Any, u: Any, current: Current = None) -> np.ndarray:
        """Plant state derivative, with current."""
        n = self.native
        out = n.empty(NX)
        n.call("auvmpc_model_plant_derivative", self.ptr, n.reals(x, NX), n.reals(u, NU),
               self.current(current), out)
        return n.to_numpy(out)

    def controller_derivative(self, x: Any, u: Any) -> np.ndarray:
        """State derivative of the controller's model (no current)."""
        n = self.native
        out = n.empty(NX)
        n.call("auvmpc_model_controller_derivative", self.ptr, n.reals(x, NX), n.reals(u, NU),
               out)
        return n.to_numpy(out)

    def jacobians(self, x: Any, u: Any) -> tuple[np.ndarray, np.ndarray]:
        """Analytic (df/dx 6 x 6, df/du 6 x 3) of the controller's model."""
        n = self.native
        dfdx, dfdu = n.empty(NX * NX), n.empty(NX * NU)
        n.call("auvmpc_model_controller_jacobians", self.ptr, n.reals(x, NX), n.reals(u, NU),
               dfdx, dfdu)
        return n.to_numpy(dfdx, (NX, NX)), n.to_numpy(dfdu, (NX, NU))

    # ---- kernels of the solver's sweeps (unchecked in C: shapes are checked here) ----------
    def kinetics(self, nu: Any, u: Any) -> np.ndarray:
        """Body acceleration of the controller's model at body velocity @p nu (3 values)."""
        n = self.native
        point, out = n.ffi.new("auvmpc_model_kinetics_point *"), n.empty(3)
        n.lib.auvmpc_model_kinetics(self.ptr, n.reals(nu, 3), n.reals(u, NU), point, out)
        return n.to_numpy(out)

    def kinetics_vjp(self, nu: Any, u: Any, lam: Any) -> tuple[np.ndarray, np.ndarray]:
        """(d nu_dot / d nu)^T lam and (d nu_dot / d inputs)^T lam at (@p nu, @p u)."""
        n = self.native
        point, acc = n.ffi.new("auvmpc_model_kinetics_point *"), n.empty(3)
        out_nu, out_inputs = n.empty(3), n.empty(NU)
        n.lib.auvmpc_model_kinetics(self.ptr, n.reals(nu, 3), n.reals(u, NU), point, acc)
        n.lib.auvmpc_model_kinetics_vjp(self.ptr, point, n.reals(lam, 3), out_nu, out_inputs)
        return n.to_numpy(out_nu), n.to_numpy(out_inputs)

    # ---- integration ----------------------------------------------------------------------
    def rk4_step(self, x: Any, u: Any, dt: float, current: Current = None) -> np.ndarray:
        """One RK4 step of the plant, inputs held over @p dt."""
        n = self.native
        out = n.empty(NX)
        n.call("auvmpc_model_plant_rk4_step", self.ptr, n.reals(x, NX), n.reals(u, NU),
               self.current(current), dt, out)
        return n.to_numpy(out)

    def simulate(self, x0: Any, inputs: InputSchedule, dt: float, steps: int,
                 current: Current = None) -> np.ndarray:
        """(steps + 1) x 6 trajectory of the plant by RK4 steps of the C library; row 0 is x0.

        The state stays in one C buffer stepped in place (x_next may alias x), so a float build
        integrates in float throughout, as firmware would."""
        n = self.native
        schedule = _input_schedule(inputs, steps)
        state, cur = n.reals(x0, NX), self.current(current)
        trajectory = np.empty((steps + 1, NX), dtype=n.np_dtype)
        trajectory[0] = n.to_numpy(state)
        for k in range(steps):
            u = schedule(k, k * dt, trajectory[k].copy())
            n.call("auvmpc_model_plant_rk4_step", self.ptr, state, n.reals(u, NU), cur, dt,
                   state)
            trajectory[k + 1] = n.to_numpy(state)
        return trajectory

    # ---- propulsion -----------------------------------------------------------------------
    def _scalar(self, function: str, value: float) -> float:
        out = self.native.ffi.new("auvmpc_real *")
        self.native.call(function, self.ptr, value, out)
        return float(out[0])

    def propeller_speed(self, thrust: float) -> float:
        """Propeller speed (rev/s) that gives @p thrust (Eq. 11)."""
        return self._scalar("auvmpc_model_propeller_speed", thrust)

    def steady_surge_speed(self, thrust: float) -> float:
        """Steady straight-ahead water-relative surge speed (m/s) under @p thrust."""
        return self._scalar("auvmpc_model_steady_surge_speed", thrust)

    def thrust_for_surge_speed(self, speed: float) -> float:
        """Thrust (N) that holds a steady straight-ahead surge speed."""
        return self._scalar("auvmpc_model_thrust_for_surge_speed", speed)


def _input_schedule(inputs: InputSchedule, steps: int) -> Callable[[int, float, np.ndarray], Any]:
    """Normalises the three forms of InputSchedule to ``(k, t, x) -> inputs``."""
    if callable(inputs):
        return lambda k, t, x: inputs(t, x)
    table = np.asarray(inputs, dtype=np.float64)
    if table.shape == (NU,):
        return lambda k, t, x: table
    if table.ndim != 2 or table.shape[1] != NU or table.shape[0] < steps:
        raise ValueError(f"inputs must be 3 values or a ({steps} x 3) array, not {table.shape}")
    return lambda k, t, x: table[k]
