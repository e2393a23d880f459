"""numpy front end of the C/GMRES solver (include/auvmpc/cgmres.h) and of the dense GMRES
(include/auvmpc/gmres.h), bound to one real type.

Every number comes from the C library; this module only moves arrays in and out and raises
on an unexpected status. A reference is ``(surge_speed m/s, heading rad, thrust N)``; inputs
are ``[F_T, delta2, delta4]`` in N and rad, one row per horizon step.

Settings are a ``auvmpc_cgmres_settings`` struct filled from a preset; they can be edited as a
nested Python mapping (``{"kmax": 5, "weights": {"dummy": [5, 5, 5]}}``, the field names of
the C struct) or through the cffi struct itself (``solver.settings.kmax = 5`` followed by
``solver.init()``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Union

import numpy as np

from pyharness import constants
from pyharness.model import NU, NX, Model
from pyharness.native import AuvmpcError, Native, Refusal, ValidationError

PRESETS = constants.PRESET_CONSTANTS
_SATURATED_MACROS = ("AUVMPC_CGMRES_SATURATED_FT", "AUVMPC_CGMRES_SATURATED_D2",
                     "AUVMPC_CGMRES_SATURATED_D4")


def __getattr__(name: str) -> tuple[int, ...]:
    """SATURATED_BITS: AUVMPC_CGMRES_SATURATED_FT, _D2, _D4 of cgmres.h (macros, which the cffi
    declarations do not carry), from the build's constants file (pyharness.constants)."""
    if name == "SATURATED_BITS":
        values = constants.load("double")
        return tuple(values.integer(macro) for macro in _SATURATED_MACROS)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


Reference = Union[Sequence[float], np.ndarray]
SettingsSource = Union[Mapping[str, Any], Any, None]
"""Overrides of the preset as a (nested) mapping, a ``auvmpc_cgmres_settings *``, or None."""


# ---- settings ------------------------------------------------------------------------------

def _is_struct(ctype: Any) -> bool:
    return ctype.kind == "struct"


def _apply(ffi: Any, target: Any, overrides: Mapping[str, Any], where: str) -> None:
    fields = dict(ffi.typeof(target).item.fields if ffi.typeof(target).kind == "pointer"
                  else ffi.typeof(target).fields)
    for name, value in overrides.items():
        if name not in fields:
            raise KeyError(f"{where}: no field {name!r}; fields are {sorted(fields)}")
        ctype = fields[name].type
        if _is_struct(ctype):
            if not isinstance(value, Mapping):
                raise TypeError(f"{where}.{name} is a struct: give a mapping")
            _apply(ffi, getattr(target, name), value, f"{where}.{name}")
        elif ctype.kind == "array":
            values = list(np.asarray(value, dtype=np.float64).ravel())
            if len(values) != ctype.length:
                raise ValueError(f"{where}.{name} takes {ctype.length} values, not {len(values)}")
            array = getattr(target, name)
            for i, v in enumerate(values):
                array[i] = v
        else:
            setattr(target, name, value)


def _to_dict(ffi: Any, value: Any) -> Any:
    if not isinstance(value, ffi.CData):
        return value  # a scalar field reads as a Python number
    ctype = ffi.typeof(value)
    if ctype.kind == "pointer":
        return _to_dict(ffi, value[0])
    if ctype.kind == "struct":
        return {name: _to_dict(ffi, getattr(value, name)) for name, _ in ctype.fields}
    return [float(v) for v in value]  # the settings hold arrays of reals only


def settings_struct(native: Native, overrides: SettingsSource = None,
                    preset: str = "default") -> Any:
    """A new ``auvmpc_cgmres_settings *`` from @p preset with @p overrides applied (not
    validated: see :func:`validate_settings`). A cdata @p overrides is copied as it is."""
    ffi, lib = native.ffi, native.lib
    settings = ffi.new("auvmpc_cgmres_settings *")
    if overrides is not None and not isinstance(overrides, Mapping):
        settings[0] = overrides[0] if ffi.typeof(overrides).kind == "pointer" else overrides
        return settings
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, not {preset!r}")
    native.call("auvmpc_cgmres_settings_default", getattr(lib, PRESETS[preset]), settings)
    if overrides:
        _apply(ffi, settings, overrides, "settings")
    return settings


def settings_dict(native: Native, settings: SettingsSource = None,
                  preset: str = "default") -> dict[str, Any]:
    """The settings as a nested dict (field names of the C struct)."""
    return _to_dict(native.ffi, settings_struct(native, settings, preset))


SettingsError = ValidationError
"""What Solver raises for settings the library refuses (field, rule and bounds in ``refusal``)."""


def settings_refusal(native: Native, settings: SettingsSource = None,
                     preset: str = "default") -> Refusal | None:
    """None if ``auvmpc_cgmres_settings_validate`` accepts the preset with @p settings, else
    the first field it refused (declaration order) and why."""
    return native.refusal("auvmpc_cgmres_settings_validate",
                          settings_struct(native, settings, preset))


def check_settings(native: Native, settings: SettingsSource = None,
                   preset: str = "default") -> None:
    """Raises SettingsError, naming the field and the rule, unless the settings are valid."""
    native.validate("auvmpc_cgmres_settings_validate", settings_struct(native, settings, preset))


def validate_settings(native: Native, settings: SettingsSource = None,
                      preset: str = "default") -> str:
    """Status name of ``auvmpc_cgmres_settings_validate`` for the preset with @p settings."""
    refusal = settings_refusal(native, settings, preset)
    return "ok" if refusal is None else refusal.status


# ---- results ------------------------------------------------------------------------------

@dataclass(frozen=True)
class Output:
    """The fields of ``auvmpc_cgmres_output`` (inputs in N and rad)."""

    inputs: np.ndarray
    residual_before: float
    residual_after: float
    gmres_residual: float
    saturated: int
    f_evaluations: int
    gmres_iterations: int
    status: str


@dataclass(frozen=True)
class GmresReport:
    """The fields of ``auvmpc_gmres_report`` plus the status name of the call."""

    iterations: int
    operator_calls: int
    initial_residual: float
    residual: float
    status: str


def _output(native: Native, out: Any) -> Output:
    return Output(inputs=native.to_numpy(out.inputs), residual_before=float(out.residual_before),
                  residual_after=float(out.residual_after),
                  gmres_residual=float(out.gmres_residual), saturated=int(out.saturated),
                  f_evaluations=int(out.f_evaluations),
                  gmres_iterations=int(out.gmres_iterations),
                  status=native.status_name(out.status))


def array_length(native: Native, struct: str, field: str) -> int:
    """Length of the array field @p field of struct @p struct as compiled (sizes such as
    AUVMPC_GMRES_DIM_MAX are macros the cdef does not carry, but the array types do)."""
    fields = dict(native.ffi.typeof(struct).fields)
    return int(fields[field].type.length)


def limits(native: Native) -> dict[str, int]:
    """Compile-time sizes of the library: N_MAX, GMRES_DIM_MAX and KMAX_MAX."""
    kmax = array_length(native, "auvmpc_gmres_workspace", "givens_cos")
    dim = array_length(native, "auvmpc_cgmres_solution", "u")
    return {"N_MAX": array_length(native, "auvmpc_cgmres_work", "points"), "GMRES_DIM_MAX": dim,
            "KMAX_MAX": kmax}


# ---- the solver ----------------------------------------------------------------------------

class Solver:
    """An ``auvmpc_cgmres`` of one real type with array-in, array-out methods.

    Statuses that report an outcome rather than a failure ("not_converged", "saturated",
    "recovered", "diverged") are returned in the Output; other statuses raise AuvmpcError
    (SettingsError, naming the field and the rule, for settings the library refuses).

    The inspection calls (optimality, cost, product) run their sweeps in ``self.work``, an
    ``auvmpc_cgmres_work`` of their own: they leave the solver's bytes as they were."""

    INFORMATIVE = ("AUVMPC_STATUS_NOT_CONVERGED", "AUVMPC_STATUS_SATURATED",
                   "AUVMPC_STATUS_RECOVERED", "AUVMPC_STATUS_DIVERGED")

    def __init__(self, native: Native, model: Model, settings: SettingsSource = None,
                 preset: str = "default") -> None:
        self.native = native
        self.model = model
        self.settings = settings_struct(native, settings, preset)
        self.ptr = native.ffi.new("auvmpc_cgmres *")  # tens of KB: heap, not the stack
        self.work = native.ffi.new("auvmpc_cgmres_work *")  # scratch of the inspection calls
        self._accept = [getattr(native.lib, name) for name in self.INFORMATIVE]
        self.init()

    def init(self, settings: SettingsSource = None) -> None:
        """(Re-)runs ``auvmpc_cgmres_init`` with self.settings (after applying @p settings,
        a mapping of overrides); the solver must then be initialised again."""
        if settings is not None:
            if isinstance(settings, Mapping):
                _apply(self.native.ffi, self.settings, settings, "settings")
            else:
                self.settings = settings_struct(self.native, settings)
        check_settings(self.native, self.settings)
        self.native.call("auvmpc_cgmres_init", self.ptr, self.model.ptr, self.settings)

    # ---- sizes and scalings -------------------------------------------------------------
    @property
    def steps(self) -> int:
        """N, the horizon steps."""
        return int(self.ptr.settings.horizon_steps)

    @property
    def dt(self) -> float:
        """T / N of a fixed horizon (horizon_growth 0)."""
        return float(self.ptr.settings.horizon) / self.steps

    @property
    def centre(self) -> np.ndarray:
        return self.native.to_numpy(self.ptr.scaling.centre).astype(np.float64)

    @property
    def half_range(self) -> np.ndarray:
        return self.native.to_numpy(self.ptr.scaling.half_range).astype(np.float64)

    def weights(self) -> dict[str, Any]:
        """The weights the solver was set up with (a dict of floats and lists)."""
        return _to_dict(self.native.ffi, self.ptr.settings.weights)

    @property
    def previous_command(self) -> np.ndarray:
        """solution.last_inputs: the last command returned, the previous rudders delta_-1 of
        the rudder rate term (centred after init, the first command after start)."""
        return self.native.to_numpy(self.ptr.solution.last_inputs).astype(np.float64)

    @previous_command.setter
    def previous_command(self, inputs: Any) -> None:
        values = np.asarray(inputs, dtype=np.float64).ravel()
        if values.shape != (NU,):
            raise ValueError(f"previous_command takes {NU} values, not {values.size}")
        for j, v in enumerate(values):
            self.ptr.solution.last_inputs[j] = float(v)

    # ---- helpers ------------------------------------------------------------------------
    def _state(self, x: Any) -> Any:
        return self.native.reals(x, NX)

    def _ref(self, ref: Reference) -> Any:
        u_d, heading, thrust = (float(v) for v in ref)
        return self.native.ffi.new("auvmpc_cgmres_reference *",
                                   {"surge_speed": u_d, "heading": heading, "thrust": thrust})

    # ---- the control calls --------------------------------------------------------------
    def start(self, t: float, x: Any, ref: Reference) -> Output:
        """Start-up Newton-GMRES at (t, x); status "ok" or "not_converged"."""
        out = self.native.ffi.new("auvmpc_cgmres_output *")
        self.native.call("auvmpc_cgmres_start", self.ptr, t, self._state(x), self._ref(ref),
                         out, accept=self._accept)
        return _output(self.native, out)

    def update(self, t: float, x: Any, ref: Reference) -> Output:
        """One continuation update: the command for [t, t + dt)."""
        out = self.native.ffi.new("auvmpc_cgmres_output *")
        self.native.call("auvmpc_cgmres_update", self.ptr, t, self._state(x), self._ref(ref), out,
                         accept=self._accept)
        return _output(self.native, out)

    # ---- inspection ---------------------------------------------------------------------
    def solution(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(inputs, dummies, multipliers), each N x 3, raw units."""
        n = self.native
        count = NU * self.steps
        inputs, dummies, multipliers = n.empty(count), n.empty(count), n.empty(count)
        n.call("auvmpc_cgmres_get_solution", self.ptr, inputs, dummies, multipliers)
        shape = (self.steps, NU)
        return n.to_numpy(inputs, shape), n.to_numpy(dummies, shape), n.to_numpy(multipliers, shape)

    def set_solution(self, inputs: Any, dummies: Any = None, multipliers: Any = None) -> None:
        """Replaces the solution (raw units, N x 3 each); None dummies or multipliers are derived
        from the inputs by the library."""
        n = self.native
        count = NU * self.steps

        def arg(a: Any) -> Any:
            return n.ffi.NULL if a is None else n.reals(a, count)

        n.call("auvmpc_cgmres_set_solution", self.ptr, n.reals(inputs, count), arg(dummies),
               arg(multipliers))

    def optimality(self, t: float, x: Any, ref: Reference) -> tuple[np.ndarray, float]:
        """(F as N x 9: stationarity, dummy and constraint rows of each step; ||F||)."""
        n = self.native
        values, norm = n.empty(3 * NU * self.steps), n.ffi.new("auvmpc_real *")
        n.call("auvmpc_cgmres_optimality", self.ptr, self.work, t, self._state(x), self._ref(ref),
               values, norm)
        return n.to_numpy(values, (self.steps, 3 * NU)), float(norm[0])

    def cost(self, t: float, x: Any, ref: Reference) -> float:
        """The discretised objective at the current solution (raw units)."""
        value = self.native.ffi.new("auvmpc_real *")
        self.native.call("auvmpc_cgmres_cost", self.ptr, self.work, t, self._state(x),
                         self._ref(ref), value)
        return float(value[0])

    def product(self, t: float, x: Any, ref: Reference, v: Any) -> np.ndarray:
        """The condensed matrix-free product A v (3N values in, 3N out, normalised inputs)."""
        n = self.native
        count = NU * self.steps
        out = n.empty(count)
        n.call("auvmpc_cgmres_product", self.ptr, self.work, t, self._state(x), self._ref(ref),
               n.reals(v, count), out)
        return n.to_numpy(out)

    # ---- the normalisation of cgmres.h, for tests ----------------------------------------
    @property
    def row_scale(self) -> np.ndarray:
        """s_j = (R_j + 2 R_rate,j / dt_p^2) h_j^2 + r_j h_j from the weights (R: thrust, then
        rudder weights; R_rate: 0 for the thrust, then the rudder rate weights; dt_p = T_f / N)."""
        w, h = self.weights(), self.half_range
        dtp = float(self.ptr.settings.horizon) / self.steps
        curvature = np.array([w["thrust"], *w["rudder"]]) + \
            2.0 * np.array([0.0, *w["rudder_rate"]]) / dtp**2
        return curvature * h * h + np.array(w["dummy"]) * h

    @property
    def barrier(self) -> np.ndarray:
        """a_j = r_j h_j / s_j from the weights."""
        return np.array(self.weights()["dummy"]) * self.half_range / self.row_scale

    def normalised(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(uh, wh, mu~) of the current solution, N x 3 each: u = c + h uh, w = h wh,
        mu = r mu~ / h (float64 arrays computed from the raw solution)."""
        u, w, mu = (np.asarray(v, dtype=np.float64) for v in self.solution())
        h, r = self.half_range, np.array(self.weights()["dummy"])
        return (u - self.centre) / h, w / h, mu * h / r

    def newton_rhs(self, t: float, x: Any, ref: Reference) -> np.ndarray:
        """The condensed Newton right-hand side of csrc/cgmres_ocp.c at the current solution,
        -F_u + a uh (F_w / wh - mu~ F_c / wh^2), N x 3: the distance to the solution of F = 0 is
        about ||A^-1|| times its norm."""
        uh, wh, mt = self.normalised()
        values, _ = self.optimality(t, x, ref)
        values = np.asarray(values, dtype=np.float64)
        fu, fw, fc = values[:, :NU], values[:, NU:2 * NU], values[:, 2 * NU:]
        return -fu + self.barrier * uh * (fw / wh - mt * fc / wh**2)

    def condensed_matrix(self, t: float, x: Any, ref: Reference) -> np.ndarray:
        """The 3N x 3N matrix of the condensed product (column k = A e_k)."""
        dim = NU * self.steps
        return np.column_stack([np.asarray(self.product(t, x, ref, e), dtype=np.float64)
                                for e in np.eye(dim)])

    # ---- raw calls for tests of bad input -----------------------------------------------
    def status(self, function: str, t: float, x: Any, ref: Reference) -> str:
        """Status name of start/update/optimality/cost called with possibly non-finite
        arguments (nothing raised)."""
        n = self.native
        args: list[Any] = [self.ptr, t, self._state(x), self._ref(ref)]
        if function in ("start", "update"):
            args.append(n.ffi.new("auvmpc_cgmres_output *"))
        elif function == "optimality":
            args.insert(1, self.work)
            args += [n.empty(3 * NU * self.steps), n.ffi.new("auvmpc_real *")]
        elif function == "cost":
            args.insert(1, self.work)
            args.append(n.ffi.new("auvmpc_real *"))
        else:
            raise ValueError(f"unknown function {function!r}")
        return n.status_name(n.status(f"auvmpc_cgmres_{function}", *args))


# ---- dense GMRES -----------------------------------------------------------------------------

def gmres_dense(native: Native, A: Any, b: Any, x0: Any, kmax: int,
                tol: float = 0.0) -> tuple[np.ndarray, GmresReport, np.ndarray]:
    """``auvmpc_gmres_solve_dense`` on the row-major n x n @p A: (x, report, history of the
    kmax + 1 residual norms). A status other than OK gives x0 back and the status in report."""
    n_ = native
    matrix = np.asarray(A, dtype=np.float64)
    n = matrix.shape[0]
    if matrix.shape != (n, n):
        raise ValueError(f"A must be square, not {matrix.shape}")
    ws = n_.ffi.new("auvmpc_gmres_workspace *")
    report = n_.ffi.new("auvmpc_gmres_report *")
    x = n_.reals(x0, n)
    history = n_.empty(kmax + 1)
    status = n_.status("auvmpc_gmres_solve_dense", ws, n, n_.reals(matrix, n * n),
                       n_.reals(b, n), x, kmax, tol, report, history)
    rep = GmresReport(iterations=int(report.iterations),
                      operator_calls=int(report.operator_calls),
                      initial_residual=float(report.initial_residual),
                      residual=float(report.residual), status=n_.status_name(status))
    return n_.to_numpy(x), rep, n_.to_numpy(history)


__all__ = ["Output", "GmresReport", "Solver", "gmres_dense", "settings_struct", "settings_dict",
           "validate_settings", "settings_refusal", "check_settings", "Refusal",
           "SettingsError", "limits", "array_length", "PRESETS", "SATURATED_BITS",
           "AuvmpcError"]
