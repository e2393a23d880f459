"""numpy front end of the guidance laws, the waypoint manager (include/auvmpc/guidance.h) and
the arrival-time scheduler (include/auvmpc/schedule.h), bound to one real type.

Every number comes from the C library; this module only moves values in and out and raises
:class:`~pyharness.native.AuvmpcError` on a bad status. Angles are in rad, positions in m,
times in s; a state is ``[x, y, psi, u, v, r]`` and a waypoint ``(x, y, t)`` (``t`` may be left
out where only the position matters).

Tests of bad input need the raw status and their own (sentinel-filled) output structs: the
``*_raw`` functions take every argument as it is passed to C (cdata or plain numbers), call
the function once and return its status without raising.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Optional, Union

import numpy as np

from pyharness import constants
from pyharness.model import NX, Model
from pyharness.native import AuvmpcError, Native

LAWS = constants.GUIDANCE_LAW_CONSTANTS
"""Guidance law names (as in the mission files) and their auvmpc_guidance_law constants."""
PRESETS = constants.PRESET_CONSTANTS
REASONS = {"AUVMPC_SCHEDULE_ON_TIME": "on_time", "AUVMPC_SCHEDULE_TOO_LATE": "too_late",
           "AUVMPC_SCHEDULE_PAST_DUE": "past_due", "AUVMPC_SCHEDULE_TOO_EARLY": "too_early"}
"""auvmpc_schedule_reason constants and the names the plan dicts use."""

# Macro values of the headers, read from the build's constants file (pyharness.constants) when
# first used; the module attributes are those of the double build (real-agnostic callers), the
# functions below use the constants of their own library's real type.
_MACROS = {
    "LOOKAHEAD_DEFAULT": "AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT",          # m
    "MIN_SPEED_DEFAULT": "AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT",          # m/s
    "ACCEPTANCE_RADIUS_DEFAULT": "AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT",  # m
    # largest |distance| and time left a plan accepts (m, s)
    "SPAN_MAX": "AUVMPC_SCHEDULE_SPAN_MAX",
    "SPEED_MAX": "AUVMPC_SCHEDULE_SPEED_MAX",                          # largest |speed|, m/s
}


def __getattr__(name: str) -> float:
    """LOOKAHEAD_DEFAULT, MIN_SPEED_DEFAULT, ACCEPTANCE_RADIUS_DEFAULT, SPAN_MAX, SPEED_MAX:
    the C macros of :data:`_MACROS` (double build)."""
    if name in _MACROS:
        return constants.load("double").real(_MACROS[name])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


Waypoint = Union[Sequence[float], np.ndarray, Any]
"""(x, y) or (x, y, t), or an ``auvmpc_guidance_waypoint *`` / ``auvmpc_guidance_waypoint`` cdata."""
ScheduleSettings = Union[str, Mapping[str, Any], Any, None]
"""A preset name, a mapping of field overrides (optionally with a "preset" key, default
"default"), an ``auvmpc_schedule_settings *``, or None (the default preset)."""


# ---- small conversions -----------------------------------------------------------------------

def waypoints_array(native: Native, rows: Any) -> Any:
    """A new ``auvmpc_guidance_waypoint[]`` from an N x 3 array of (x, y, t) (N >= 1)."""
    table = np.asarray(rows, dtype=np.float64)
    if table.ndim != 2 or table.shape[1] != 3 or table.shape[0] < 1:
        raise ValueError(f"waypoints must be an N x 3 array of (x, y, t), not {table.shape}")
    return native.ffi.new("auvmpc_guidance_waypoint[]", [tuple(map(float, row)) for row in table])


def waypoint(native: Native, value: Waypoint) -> Any:
    """An ``auvmpc_guidance_waypoint *`` for (x, y[, t]); cdata is passed through unchanged."""
    if isinstance(value, native.ffi.CData):
        return value
    values = [float(v) for v in np.asarray(value, dtype=np.float64).ravel()]
    if len(values) not in (2, 3):
        raise ValueError(f"a waypoint is (x, y) or (x, y, t), not {len(values)} values")
    x, y, t = (values + [0.0])[:3]
    return native.ffi.new("auvmpc_guidance_waypoint *", {"x": x, "y": y, "t": t})


def _real_out(native: Native) -> Any:
    return native.ffi.new("auvmpc_real *")


def wrap_angle(native: Native, angle: float) -> float:
    """``auvmpc_guidance_wrap_angle``: @p angle wrapped to (-pi, pi]."""
    out = _real_out(native)
    native.call("auvmpc_guidance_wrap_angle", angle, out)
    return float(out[0])


# ---- guidance laws ---------------------------------------------------------------------------

@dataclass(frozen=True)
class Leg:
    """The fields of ``auvmpc_guidance_leg``."""

    along: float
    cross: float
    length: float
    course: float
    distance: float


@dataclass(frozen=True)
class Reference:
    """The fields of ``auvmpc_guidance_ref`` with its leg flattened in."""

    chi_d: float
    beta: float
    psi_d: float
    along: float
    cross: float
    length: float
    course: float
    distance: float

    @property
    def leg(self) -> Leg:
        return Leg(self.along, self.cross, self.length, self.course, self.distance)


def _leg(out: Any) -> Leg:
    return Leg(along=float(out.along), cross=float(out.cross), length=float(out.length),
               course=float(out.course), distance=float(out.distance))


def _reference(ref: Any) -> Reference:
    leg = _leg(ref.leg)
    return Reference(chi_d=float(ref.chi_d), beta=float(ref.beta), psi_d=float(ref.psi_d),
                     along=leg.along, cross=leg.cross, length=leg.length, course=leg.course,
                     distance=leg.distance)


def guidance_settings(native: Native, law: str = "los", lookahead: float | None = None,
                      min_speed: float | None = None) -> Any:
    """A new ``auvmpc_guidance_settings *``: the defaults with @p law ("los"/"pp" or the C
    enum value) and the given @p lookahead and @p min_speed (not validated)."""
    settings = native.ffi.new("auvmpc_guidance_settings *")
    native.call("auvmpc_guidance_settings_default", settings)
    if isinstance(law, str):
        if law not in LAWS:
            raise ValueError(f"guidance law must be one of {sorted(LAWS)}, not {law!r}")
        settings.law = getattr(native.lib, LAWS[law])
    else:
        settings.law = law
    if lookahead is not None:
        settings.lookahead = lookahead
    if min_speed is not None:
        settings.min_speed = min_speed
    return settings


def leg_geometry(native: Native, from_wp: Waypoint, to_wp: Waypoint, x: float,
                 y: float) -> Leg:
    """``auvmpc_guidance_leg_geometry`` of the position (x, y) on the leg from -> to."""
    out = native.ffi.new("auvmpc_guidance_leg *")
    native.call("auvmpc_guidance_leg_geometry", waypoint(native, from_wp),
                waypoint(native, to_wp), x, y, out)
    return _leg(out)


def guidance_compute(native: Native, law: str, lookahead: float | None, from_wp: Waypoint,
                     to_wp: Waypoint, state: Any, min_speed: float | None = None) -> Reference:
    """``auvmpc_guidance_compute``: the reference of @p law on the leg from -> to for the
    6-value @p state (lookahead None: the default 5 m)."""
    out = native.ffi.new("auvmpc_guidance_ref *")
    native.call("auvmpc_guidance_compute", guidance_settings(native, law, lookahead, min_speed),
                waypoint(native, from_wp), waypoint(native, to_wp), native.reals(state, NX),
                out)
    return _reference(out)


# ---- waypoint manager ------------------------------------------------------------------------

@dataclass(frozen=True)
class Update:
    """The fields of ``auvmpc_guidance_output`` and the status of the call."""

    ref: Reference
    active: int
    switched: bool
    missed: bool
    complete: bool
    status: str  # "ok" or "mission_complete"


@dataclass(frozen=True)
class Arrival:
    """``auvmpc_guidance_manager_arrival`` of one waypoint."""

    reached: bool
    time: float
    missed: bool


class WaypointManager:
    """An ``auvmpc_guidance_manager`` of one real type, initialised from an N x 3 array of
    (x, y, t) and an acceptance radius (m)."""

    def __init__(self, native: Native, waypoints: Any,
                 acceptance_radius: float | None = None) -> None:
        """@p acceptance_radius None: AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT."""
        if acceptance_radius is None:
            acceptance_radius = constants.load(native.real).real(
                "AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT")
        self.native = native
        self.ptr = native.ffi.new("auvmpc_guidance_manager *")
        rows = waypoints_array(native, waypoints)
        # a refused mission names its waypoint, field and rule (ValidationError)
        native.validate("auvmpc_guidance_mission_validate", rows, len(rows), acceptance_radius)
        native.call("auvmpc_guidance_manager_init", self.ptr, rows, len(rows),
                    acceptance_radius)

    @property
    def count(self) -> int:
        return int(self.ptr.count)

    @property
    def active(self) -> int:
        """Index of the target waypoint (1..count-1)."""
        return int(self.ptr.active)

    @property
    def complete(self) -> bool:
        return bool(self.ptr.complete)

    @property
    def misses(self) -> int:
        return int(self.ptr.misses)

    @property
    def acceptance_radius(self) -> float:
        return float(self.ptr.acceptance_radius)

    def update(self, t: float, state: Any, law: str = "los", lookahead: float | None = None,
               min_speed: float | None = None) -> Update:
        """``auvmpc_guidance_manager_step`` at time @p t; "mission_complete" is a result, not an
        error (the output is valid then too)."""
        n = self.native
        out = n.ffi.new("auvmpc_guidance_output *")
        status = n.call("auvmpc_guidance_manager_step", self.ptr,
                        guidance_settings(n, law, lookahead, min_speed), t, n.reals(state, NX),
                        out, accept=(n.lib.AUVMPC_STATUS_MISSION_COMPLETE,))
        return Update(ref=_reference(out.ref), active=int(out.active),
                      switched=bool(out.switched), missed=bool(out.missed),
                      complete=bool(out.complete), status=n.status_name(status))

    def active_leg(self, x: float, y: float) -> Leg:
        """``auvmpc_guidance_manager_active_leg`` at (x, y)."""
        out = self.native.ffi.new("auvmpc_guidance_leg *")
        self.native.call("auvmpc_guidance_manager_active_leg", self.ptr, x, y, out)
        return _leg(out)

    def arrival(self, index: int) -> Arrival:
        """``auvmpc_guidance_manager_arrival`` of waypoint @p index."""
        ffi = self.native.ffi
        reached, time, missed = ffi.new("int *"), ffi.new("auvmpc_real *"), ffi.new("int *")
        self.native.call("auvmpc_guidance_manager_arrival", self.ptr, index, reached, time,
                         missed)
        return Arrival(reached=bool(reached[0]), time=float(time[0]), missed=bool(missed[0]))

    def arrivals(self) -> list[Arrival]:
        return [self.arrival(i) for i in range(self.count)]


# ---- scheduler -------------------------------------------------------------------------------

def schedule_settings(native: Native, settings: ScheduleSettings = None) -> Any:
    """A new ``auvmpc_schedule_settings *`` (see :data:`ScheduleSettings`; not validated).
    Mapping values for ``distance`` may be "straight"/"path" as well as the C enum value."""
    ffi, lib = native.ffi, native.lib
    out = ffi.new("auvmpc_schedule_settings *")
    if settings is not None and not isinstance(settings, (str, Mapping)):
        out[0] = settings[0] if ffi.typeof(settings).kind == "pointer" else settings
        return out
    overrides = dict(settings) if isinstance(settings, Mapping) else {}
    preset = settings if isinstance(settings, str) else overrides.pop("preset", "default")
    if preset not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, not {preset!r}")
    native.call("auvmpc_schedule_settings_default", getattr(lib, PRESETS[preset]), out)
    fields = {name for name, _ in ffi.typeof("auvmpc_schedule_settings").fields}
    for name, value in overrides.items():
        if name not in fields:
            raise KeyError(f"schedule settings have no field {name!r}; fields are "
                           f"{sorted(fields)}")
        if name == "distance" and isinstance(value, str):
            value = getattr(lib, f"AUVMPC_SCHEDULE_DISTANCE_{value.upper()}")
        setattr(out, name, value)
    return out


def schedule_settings_dict(native: Native, settings: ScheduleSettings = None) -> dict[str, Any]:
    """The settings as a dict of the C struct's fields."""
    struct = schedule_settings(native, settings)
    return {name: getattr(struct, name)
            for name, _ in native.ffi.typeof("auvmpc_schedule_settings").fields}


def _reason_name(native: Native, code: int) -> str:
    for constant, name in REASONS.items():
        if getattr(native.lib, constant) == code:
            return name
    return f"unknown({code})"


def plan_dict(native: Native, plan: Any, status: int | None = None) -> dict[str, Any]:
    """The fields of an ``auvmpc_schedule_plan`` (reason as a name, reason_code the enum), and
    the status name of the call that made it when given."""
    out = {"thrust": float(plan.thrust), "surge_speed": float(plan.surge_speed),
           "covered": float(plan.covered), "distance": float(plan.distance),
           "time_left": float(plan.time_left), "reason": _reason_name(native, int(plan.reason)),
           "reason_code": int(plan.reason), "feasible": bool(plan.feasible),
           "simulations": int(plan.simulations), "target": int(plan.target)}
    if status is not None:
        out["status"] = native.status_name(status)
    return out


def request_struct(native: Native, distance: float, time_left: float, surge_speed: float,
                   current_along: float = 0.0, target: int = 1) -> Any:
    """A new ``auvmpc_schedule_request *`` holding the given numbers."""
    return native.ffi.new("auvmpc_schedule_request *", {
        "distance": distance, "time_left": time_left, "surge_speed": surge_speed,
        "current_along": current_along, "target": target})


def schedule_compute(model: Model, settings: ScheduleSettings, distance: float,
                     time_left: float, surge_speed: float, current_along: float = 0.0,
                     target: int = 1) -> dict[str, Any]:
    """``auvmpc_schedule_compute`` for one request; an infeasible schedule is a result (the
    plan dict says why, "status" is "schedule_infeasible"), other statuses raise."""
    n = model.native
    plan = n.ffi.new("auvmpc_schedule_plan *")
    status = n.call("auvmpc_schedule_compute", model.ptr, schedule_settings(n, settings),
                    request_struct(n, distance, time_left, surge_speed, current_along, target),
                    plan, accept=(n.lib.AUVMPC_STATUS_SCHEDULE_INFEASIBLE,))
    return plan_dict(n, plan, status)


def schedule_request(native: Native, settings: ScheduleSettings, manager: WaypointManager,
                     t: float, state: Any,
                     current: Optional[Sequence[float]] = None) -> dict[str, Any]:
    """``auvmpc_schedule_request_build`` for the manager's active waypoint. Raises
    AuvmpcError ("mission_complete" included) when no request can be built. @p current is the
    estimated current (north, east, m/s), or None when none is known."""
    ffi = native.ffi
    out = ffi.new("auvmpc_schedule_request *")
    native.call("auvmpc_schedule_request_build", schedule_settings(native, settings),
                manager.ptr, t, native.reals(state, NX),
                ffi.NULL if current is None else native.reals(current, 2), out)
    return {"distance": float(out.distance), "time_left": float(out.time_left),
            "surge_speed": float(out.surge_speed), "current_along": float(out.current_along),
            "current_cross": float(out.current_cross),
            "target": int(out.target)}


# ---- raw-status calls (bad-input tests) ------------------------------------------------------

def _ptr(native: Native, value: Any) -> Any:
    return native.ffi.NULL if value is None else value


def wrap_angle_raw(native: Native, angle: float, out: Any) -> int:
    """Raw status of ``auvmpc_guidance_wrap_angle(angle, out)``; @p out an ``auvmpc_real *`` or None."""
    return native.status("auvmpc_guidance_wrap_angle", angle, _ptr(native, out))


def leg_geometry_raw(native: Native, from_wp: Any, to_wp: Any, x: float, y: float,
                     out: Any) -> int:
    """Raw status of ``auvmpc_guidance_leg_geometry``; waypoints as for :func:`waypoint`,
    None for NULL."""
    return native.status("auvmpc_guidance_leg_geometry",
                         _ptr(native, None if from_wp is None else waypoint(native, from_wp)),
                         _ptr(native, None if to_wp is None else waypoint(native, to_wp)),
                         x, y, _ptr(native, out))


def guidance_compute_raw(native: Native, settings: Any, from_wp: Any, to_wp: Any, state: Any,
                         out: Any) -> int:
    """Raw status of ``auvmpc_guidance_compute``; @p settings a cdata (see
    :func:`guidance_settings`), @p state 6 numbers (or cdata), None for NULL anywhere."""
    n = native
    x = None if state is None else (state if isinstance(state, n.ffi.CData)
                                    else n.reals(state, NX))
    return n.status("auvmpc_guidance_compute", _ptr(n, settings),
                    _ptr(n, None if from_wp is None else waypoint(n, from_wp)),
                    _ptr(n, None if to_wp is None else waypoint(n, to_wp)), _ptr(n, x),
                    _ptr(n, out))


def manager_init_raw(native: Native, manager: Any, waypoints: Any, count: int | None,
                     acceptance_radius: float) -> int:
    """Raw status of ``auvmpc_guidance_manager_init``; @p waypoints an N x 3 array (or cdata,
    None for NULL), @p count None for its length."""
    n = native
    rows = waypoints
    if waypoints is not None and not isinstance(waypoints, n.ffi.CData):
        rows = waypoints_array(n, waypoints)
    if count is None:
        count = 0 if rows is None else len(rows)
    return n.status("auvmpc_guidance_manager_init", _ptr(n, manager), _ptr(n, rows), count,
                    acceptance_radius)


def guidance_update_raw(native: Native, manager: Any, settings: Any, t: float, state: Any,
                        out: Any) -> int:
    """Raw status of ``auvmpc_guidance_manager_step`` (arguments as C takes them, None for NULL)."""
    n = native
    x = None if state is None else (state if isinstance(state, n.ffi.CData)
                                    else n.reals(state, NX))
    return n.status("auvmpc_guidance_manager_step", _ptr(n, manager), _ptr(n, settings), t,
                    _ptr(n, x), _ptr(n, out))


def schedule_compute_raw(native: Native, model_ptr: Any, settings: Any, request: Any,
                         plan: Any) -> int:
    """Raw status of ``auvmpc_schedule_compute`` (cdata arguments, None for NULL)."""
    n = native
    return n.status("auvmpc_schedule_compute", _ptr(n, model_ptr), _ptr(n, settings),
                    _ptr(n, request), _ptr(n, plan))


__all__ = ["ACCEPTANCE_RADIUS_DEFAULT", "LAWS", "LOOKAHEAD_DEFAULT", "MIN_SPEED_DEFAULT",
           "PRESETS", "REASONS", "SPAN_MAX", "SPEED_MAX", "Arrival", "AuvmpcError", "Leg",
           "Reference", "Update", "WaypointManager", "guidance_compute", "guidance_compute_raw",
           "guidance_settings", "guidance_update_raw", "leg_geometry", "leg_geometry_raw",
           "manager_init_raw", "plan_dict", "request_struct", "schedule_compute",
           "schedule_compute_raw", "schedule_request", "schedule_settings",
           "schedule_settings_dict", "waypoint", "waypoints_array", "wrap_angle",
           "wrap_angle_raw"]
