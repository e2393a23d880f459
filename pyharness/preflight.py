"""Pre-flight checks of a mission against its vehicle: refusals for what cannot be flown at all,
and a feasibility table of its legs for what can be flown, if late.

Every limit comes from the vehicle model and the library (no number of one mission, no C constant
retyped here):

* **top speed**: the steady straight-ahead surge speed through the water at full thrust,
  ``auvmpc_model_steady_surge_speed(model, F_T_max)`` (2.57 m/s for c_auv4_surrogate);
* **floor speed**: the slowest speed the scheduler plans, as the autopilot derived it at init
  (``auvmpc_autopilot.adapted.schedule.min_surge_speed``: the slowest speed that still turns on
  ``turning_radius_max``, ``auvmpc_model_min_steering_speed``, or ``min_surge_speed``);
* **position range**: ``AUVMPC_NAVIGATION_POSITION_MAX`` of the build (the navigation filter
  holds no position beyond it), and, for the real type flown, positions whose spacing (the gap
  between neighbouring values of ``auvmpc_real``, ``numpy.spacing``) is at most
  :data:`POSITION_SPACING_FRACTION` of the acceptance radius. Why that fraction: Table 2 flown in
  float with every position shifted by an offset (acceptance radius 25 m) keeps its lags (max
  0.2-0.4 s, 0.30 s at the origin) up to 65 km (spacing 1/128 m = R/3200), gets 2.2 s at 131 km
  (1/64 m), 10.8 s at 1049 km and never arrives at 2097 km (1/4 m): the plant and the filter add
  0.1 s of motion (a few cm) to the position every step, which the float grid rounds. R/4096
  keeps the grid a thousandth of the circle the arrivals are judged by; in double it binds
  nowhere below the filter's range;
* **turning radius**: the steady full-rudder turn, ``auvmpc_model_turning_radius``.

Refusals (:func:`refuse`, a :class:`MissionError` "FILE: FIELD: RULE", exit 2 in the CLI), in
the order of the file's fields: ``current.speed`` at or above the top speed (the vehicle could
not even hold its ground against it; 50 m/s ended the run with out_of_domain);
``initial_state.x/y`` and ``waypoints[i].x/y`` outside the position range (a waypoint at
x = 1e12 m was flown and never reached); ``controller.min_surge_speed`` above the top speed (a
floor the vehicle cannot hold: 50 m/s made every arrival of Table 2 74-248 s early).
The mission checker (:mod:`pyharness.mission`) runs them with the double library for every file
it loads, campaign draws included; :func:`pyharness.runner.prepare` runs them again with each
run's library (the float build's positions) and makes the table.

The table (:func:`table`): per leg, from waypoint i to i + 1 (numbered from 1):
``length_m`` between the waypoints, ``time_s`` scheduled, ``ground_m_s`` = length / time,
``current_along_m_s`` and ``current_cross_m_s`` (the current's components along and across the
leg), ``water_m_s`` the speed through the water that makes that ground speed on the leg,
sqrt((ground - along)^2 + cross^2), and ``speed`` "ok" inside [floor, top], "late" above the top
speed, "early" below the floor (the scheduler does not plan slower; S-curves,
``extension_angle_max``, may burn the surplus). Then the turn at the leg's start waypoint (none
at the first): ``turn_deg`` the course change, ``radius_m`` the full-rudder turning radius at
the speed the vehicle arrives with (the previous leg's water speed inside [floor, top]), and
``allowed_m`` = R / tan(turn / 2): the radius of the arc tangent to both legs that starts where
the vehicle enters the acceptance circle (radius R) and switches to the next leg. ``turn``
"fits" when radius <= allowed, else "wide" (the vehicle overshoots the next leg; a U-turn never
fits). Legs that are "late", "early" or "wide" are listed as warnings; the flight goes on.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, Any, Optional

import numpy as np

from pyharness import constants
from pyharness.checker import MissionError
from pyharness.native import AuvmpcError, Native

if TYPE_CHECKING:
    from pyharness.mission import Mission

POSITION_SPACING_FRACTION = 1.0 / 4096.0
"""Largest spacing of ``auvmpc_real`` at a position, as a fraction of the acceptance radius."""


# ---- the vehicle -------------------------------------------------------------------------------
def _scalar(native: Native, function: str, model: Any, value: float) -> Optional[float]:
    """A model function of one real in and one out; None when the library finds no solution."""
    out = native.ffi.new("auvmpc_real *")
    status = native.status(function, model, value, out)
    if status == native.lib.AUVMPC_STATUS_NO_SOLUTION:
        return None
    if status != native.lib.AUVMPC_STATUS_OK:
        raise AuvmpcError(status, native.status_name(status), function)
    return float(out[0])


def top_speed(native: Native, model: Any) -> float:
    """m/s, the steady surge speed through the water at full thrust F_T_max."""
    speed = _scalar(native, "auvmpc_model_steady_surge_speed", model, float(model.p.F_T_max))
    assert speed is not None
    return speed


def turning_radius(native: Native, model: Any, speed: float) -> Optional[float]:
    """m, the steady full-rudder turning radius at @p speed; None if the rudders do not turn
    the vehicle there."""
    return _scalar(native, "auvmpc_model_turning_radius", model, speed)


def steering_speed(native: Native, model: Any, radius: float) -> Optional[float]:
    """m/s, the slowest speed whose full-rudder turn is at most @p radius; None if none."""
    return _scalar(native, "auvmpc_model_min_steering_speed", model, radius)


def model_of(native: Native, mission: Mission) -> Optional[Any]:
    """The mission's ``auvmpc_model *`` in @p native, or None when the library refuses its
    parameters (:func:`pyharness.runner.prepare` names that refusal)."""
    from pyharness import params
    source = mission.model_path() if isinstance(mission.model, str) else mission.model
    try:
        return params.build_model(native, source)
    except (params.ParameterError, AuvmpcError):
        return None


# ---- refusals ----------------------------------------------------------------------------------
def _positions(mission: Mission) -> list[tuple[str, float]]:
    out = [(f"initial_state.{k}", mission.initial_state[k]) for k in ("x", "y")]
    for i, w in enumerate(mission.waypoints):
        out += [(f"waypoints[{i}].x", w.x), (f"waypoints[{i}].y", w.y)]
    return out


def position_limit(native: Native, acceptance_radius: float) -> tuple[float, float]:
    """(the filter's range, the first |position| whose ``auvmpc_real`` spacing exceeds
    :data:`POSITION_SPACING_FRACTION` of @p acceptance_radius), both m: 65536 m in float at a
    25 m radius, 2^45 m in double (beyond the filter's range)."""
    filter_max = constants.load(native.real).real("AUVMPC_NAVIGATION_POSITION_MAX")
    finfo = np.finfo(native.np_dtype)
    # a radius near the ends of the doubles: no spacing is finer than the smallest subnormal
    # (a radius of 1e-320 m underflows to 0 here), no grid wider than the largest power of 2
    spacing = max(acceptance_radius * POSITION_SPACING_FRACTION, math.ldexp(1.0, -1074))
    # spacing(x) = 2^(e - mantissa bits) for x in [2^e, 2^(e+1)): the first e that breaks it
    exponent = math.floor(math.log2(spacing)) + int(finfo.nmant)
    return filter_max, math.ldexp(1.0, min(exponent + 1, 1023))


def refuse(mission: Mission, native: Native, model: Any) -> None:
    """Raises MissionError at the first field the vehicle (@p model) or the build (@p native)
    cannot fly (see the module doc)."""
    top = top_speed(native, model)
    where_top = (f"the vehicle's top speed, {top:.4g} m/s (its steady surge speed at full "
                 f"thrust, {float(model.p.F_T_max):g} N)")
    if mission.current_speed >= top:
        raise MissionError(mission.file, "current.speed", f"must be below {where_top}: the "
                           f"vehicle could not make way against it, got {mission.current_speed:g}")
    filter_max, grid = position_limit(native, mission.acceptance_radius)
    for where, value in _positions(mission):
        if abs(value) > filter_max:
            raise MissionError(mission.file, where, f"must be within +-{filter_max:g} m (the "
                               f"navigation filter's range, AUVMPC_NAVIGATION_POSITION_MAX), got "
                               f"{value:g}")
        if abs(value) >= grid:
            spacing = float(np.spacing(native.np_dtype(abs(value))))
            raise MissionError(mission.file, where, f"the {native.real} build resolves "
                               f"{value:g} m only to {spacing:.3g} m, more than 1/"
                               f"{1 / POSITION_SPACING_FRACTION:g} of the acceptance radius "
                               f"({mission.acceptance_radius:g} m): positions must be below "
                               f"{grid:g} m in magnitude (move the mission's origin nearer"
                               + (", or fly it with --real double)" if native.real == "float"
                                  else ")"))
    floor = mission.controller.get("min_surge_speed")
    if floor is not None and floor > top:
        raise MissionError(mission.file, "controller.min_surge_speed", f"must be at most "
                           f"{where_top}: a floor the vehicle cannot hold, got {floor:g}")


def check(mission: Mission, native: Native) -> None:
    """:func:`refuse` with the mission's own model built in @p native (nothing when the library
    refuses the model: the run's preparation names that)."""
    model = model_of(native, mission)
    if model is not None:
        refuse(mission, native, model)


# ---- the feasibility table ---------------------------------------------------------------------
@dataclass(frozen=True)
class Leg:
    """One leg of the table (see the module doc for each column)."""

    start: int                 # waypoint numbers, from 1
    end: int
    length_m: float
    time_s: float
    ground_m_s: float
    current_along_m_s: float
    current_cross_m_s: float
    water_m_s: float
    speed: str                 # "ok", "late", "early"
    turn_deg: Optional[float]  # course change at the start waypoint (None: the first leg)
    radius_m: Optional[float]  # full-rudder radius at the arrival speed (None: no turn found)
    allowed_m: Optional[float]  # R / tan(turn / 2) (None: the first leg or a straight)
    turn: Optional[str]        # "fits", "wide" (None: the first leg)


@dataclass(frozen=True)
class Feasibility:
    """The table of one run's vehicle, floor and real type."""

    real: str
    preset: str
    top_speed_m_s: float
    floor_speed_m_s: float
    full_thrust_n: float
    acceptance_radius_m: float
    current_m_s: float
    current_direction_deg: float
    legs: tuple[Leg, ...]

    def warnings(self) -> list[str]:
        """One line per leg that cannot be made as scheduled (its speed through the water is
        outside the vehicle's range)."""
        out = []
        for leg in self.legs:
            name = f"leg wp {leg.start} -> wp {leg.end}"
            if leg.speed == "late":
                out.append(f"{name}: {leg.length_m:.4g} m in {leg.time_s:.4g} s needs "
                           f"{leg.water_m_s:.3g} m/s through the water, above the top speed "
                           f"{self.top_speed_m_s:.3g} m/s: arrives late")
            elif leg.speed == "early":
                out.append(f"{name}: {leg.length_m:.4g} m in {leg.time_s:.4g} s needs "
                           f"{leg.water_m_s:.3g} m/s through the water, below the floor "
                           f"{self.floor_speed_m_s:.3g} m/s: arrives early unless S-curves "
                           f"burn the surplus")
        return out

    def wide_turns(self) -> list[int]:
        """Waypoints (numbered from 1) whose turn is wider than the acceptance circle allows."""
        return [leg.start for leg in self.legs if leg.turn == "wide"]

    def turn_note(self) -> str:
        """One line naming the turns that do not fit, "" when all do."""
        wide = [leg for leg in self.legs if leg.turn == "wide"]
        if not wide:
            return ""
        items = ", ".join(
            f"wp {leg.start} ({leg.turn_deg:.0f} deg: "
            + ("no steady turn" if leg.radius_m is None else f"radius {leg.radius_m:.3g} m")
            + f" > {leg.allowed_m:.2f} m)" for leg in wide)
        return (f"note: {len(wide)} turn(s) wider than the {self.acceptance_radius_m:g} m "
                f"acceptance circle allows (the vehicle overshoots the next leg): {items}")

    def to_json(self) -> dict[str, Any]:
        """The result file's ``preflight`` object."""
        doc = asdict(self)
        doc["legs"] = [{k: (round(v, 6) if isinstance(v, float) else v)
                        for k, v in leg.items()} for leg in doc["legs"]]
        doc["warnings"] = self.warnings()
        doc["wide_turns"] = self.wide_turns()
        return json_safe(doc)

    def header(self) -> str:
        return (f"{self.preset} preset, {self.real}: floor {self.floor_speed_m_s:.3g} m/s")

    def body(self) -> str:
        """The table's rows and its findings (the same for runs that differ only in their
        guidance law)."""
        lines = [f"{'leg':>9} {'length_m':>9} {'time_s':>8} {'ground_m/s':>10} "
                 f"{'along_m/s':>9} {'water_m/s':>9} {'speed':>5} {'turn_deg':>8} "
                 f"{'radius_m':>8} {'allowed_m':>9} {'turn':>4}\n"]

        def opt(value: Optional[float], width: int) -> str:
            if value is None:
                return f"{'-':>{width}}"
            return f"{'inf':>{width}}" if value == math.inf else f"{value:>{width}.1f}"

        for leg in self.legs:
            lines.append(f"{f'{leg.start}->{leg.end}':>9} {leg.length_m:>9.1f} {leg.time_s:>8.1f}"
                         f" {leg.ground_m_s:>10.3f} {leg.current_along_m_s:>9.3f} "
                         f"{leg.water_m_s:>9.3f} {leg.speed:>5} {opt(leg.turn_deg, 8)} "
                         f"{opt(leg.radius_m, 8)} {opt(leg.allowed_m, 9)} {leg.turn or '-':>4}\n")
        warnings = self.warnings()
        if warnings:
            lines.append(f"warning: {len(warnings)} leg(s) cannot be made as scheduled; flying "
                         "anyway (a late or early arrival is a result):\n")
            lines += [f"  {w}\n" for w in warnings]
        note = self.turn_note()
        if note:
            lines.append(note + "\n")
        if not warnings and not note:
            lines.append("every leg is within the vehicle's speed range and every turn fits\n")
        return "".join(lines)

    def text(self) -> str:
        """The printed table of this run alone."""
        return texts([self])


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def table(mission: Mission, native: Native, model: Any, floor: float,
          preset: str) -> Feasibility:
    """The feasibility table of @p mission for the vehicle @p model in @p native, with the
    scheduler's floor speed @p floor (m/s, as the autopilot derived it)."""
    top = top_speed(native, model)
    direction = math.radians(mission.current_direction_deg)
    current = (mission.current_speed * math.cos(direction),
               mission.current_speed * math.sin(direction))  # NED north, east
    points: Sequence[Any] = mission.waypoints
    legs: list[Leg] = []
    course_in: Optional[float] = None
    speed_in = 0.0
    for i in range(len(points) - 1):
        a, b = points[i], points[i + 1]
        dx, dy = b.x - a.x, b.y - a.y
        length, duration = math.hypot(dx, dy), b.t - a.t
        ex, ey = dx / length, dy / length
        along = current[0] * ex + current[1] * ey
        cross = -current[0] * ey + current[1] * ex
        ground = length / duration
        water = math.hypot(ground - along, cross)
        verdict = "late" if water > top else "early" if water < floor else "ok"
        course = math.atan2(dy, dx)
        turn_deg = radius = allowed = None
        fits = None
        if course_in is not None:
            turn = abs(_wrap(course - course_in))
            turn_deg = math.degrees(turn)
            radius = turning_radius(native, model, min(max(speed_in, floor, 1e-3), top))
            half = math.tan(turn / 2.0)
            allowed = mission.acceptance_radius / half if half > 0.0 else math.inf
            fits = "fits" if radius is not None and radius <= allowed else "wide"
        legs.append(Leg(start=i + 1, end=i + 2, length_m=length, time_s=duration,
                        ground_m_s=ground, current_along_m_s=along, current_cross_m_s=cross,
                        water_m_s=water, speed=verdict, turn_deg=turn_deg, radius_m=radius,
                        allowed_m=allowed, turn=fits))
        course_in, speed_in = course, water
    return Feasibility(real=native.real, preset=preset, top_speed_m_s=top,
                       floor_speed_m_s=floor, full_thrust_n=float(model.p.F_T_max),
                       acceptance_radius_m=mission.acceptance_radius,
                       current_m_s=mission.current_speed,
                       current_direction_deg=mission.current_direction_deg, legs=tuple(legs))


def texts(tables: Sequence[Feasibility]) -> str:
    """The tables of several runs, each distinct one once, headed by the runs it stands for
    (the guidance law does not change a table; the preset's floor and the real type may)."""
    groups: list[tuple[str, list[Feasibility]]] = []
    for item in tables:
        body = item.body()
        for seen, members in groups:
            if seen == body:
                members.append(item)
                break
        else:
            groups.append((body, [item]))
    out = []
    for body, members in groups:
        first = members[0]
        heads = list(dict.fromkeys(m.header() for m in members))
        out.append(f"pre-flight: top speed {first.top_speed_m_s:.3g} m/s (steady at full thrust "
                   f"{first.full_thrust_n:g} N); {'; '.join(heads)}; current "
                   f"{first.current_m_s:g} m/s toward {first.current_direction_deg:g} deg; "
                   f"acceptance radius {first.acceptance_radius_m:g} m\n{body}")
    return "".join(out)


def json_safe(doc: Mapping[str, Any]) -> dict[str, Any]:
    """@p doc with infinite allowances as null (JSON has no infinity)."""
    out = dict(doc)
    out["legs"] = [{k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                    for k, v in leg.items()} for leg in doc["legs"]]
    return out


__all__ = ["POSITION_SPACING_FRACTION", "Feasibility", "Leg", "check", "json_safe", "model_of",
           "position_limit", "refuse", "steering_speed", "table", "texts", "top_speed",
           "turning_radius"]
