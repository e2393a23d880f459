"""Missions drawn from a distribution (docs/WORLD_AND_CAMPAIGN.md, "Generated missions"): the
mission generators a campaign's ``missions`` may name beside mission files, their parameters,
the checks of a generator entry, and the mission of one draw.

A generator entry is ``{"generator": "survey", "name": "survey", "params": {...}}``; each
parameter is a constant or a distribution of the campaign file (``uniform``, ``normal``,
``choice``), checked before anything flies. Draw i of parameter P of the entry named N comes
from its own stream, ``field_stream(seed, i, "mission:N.P")``
(:func:`pyharness.campaign_draws.field_stream`), exactly as a vary field: a draw depends on
(seed, i), the entry's name and the parameter only, not on the order of the runs, the other
draws, the other parameters, the machine or the process. A per-leg parameter draws one value per
leg (or turn) from its stream in leg order, so drawing more legs keeps the first ones.

``parse_entry(fail, where, value)``
    the checked entry (:class:`GeneratorEntry`); a breach is ``fail(field, rule)``;
``generate(entry, seed, draw, fail)``
    the mission of one draw (:class:`Generated`): a complete mission document, the parameter
    values it was built from, those the generator changed to make it flyable, and the vehicle
    figures it used.

Generators (every length m, speed m/s, angle deg from north clockwise, NED):

``survey``
    ``lines`` parallel lines of ``line_length_m``, ``spacing_m`` apart, joined by cross legs of
    the spacing (the lawn-mower pattern a survey planner writes), the first from the start
    along ``heading_deg``, the next ones stepping to its ``side``;
``polygon``
    ``legs`` legs of ``leg_length_m`` each (drawn per leg), turning ``turn_deg`` (drawn per
    turn) to the ``turn_side`` at each waypoint; no self-intersection check.

Times (both): at constant speed along the waypoint polyline from t = 0, as a planner writes
them. ``speed_over`` "ground": every leg at ``speed_m_s`` over ground (the survey planner's
schedule speed); "water": every leg at ``speed_m_s`` through the water in the generator's
current, i.e. over ground ``along + sqrt(speed^2 - cross^2)`` with the current's components
along and across the leg.

Why the generator may change a drawn value (``adjusted`` in the run's record, which keeps what
was drawn): a polygon leg shorter than ``min_leg_turning_diameters`` full-rudder turning
diameters at the speed plus the two acceptance circles is lengthened to that (a leg the vehicle
cannot settle on measures the turn before it, not the leg); a survey's acceptance radius above
half the spacing or half the line length is lowered to it (the acceptance circles of a cross
leg's two ends must not overlap, or the vehicle switches past a waypoint it never reached and
the mission file would be refused). Turn angles, spacings and speeds fly as drawn.
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Callable, Optional

import numpy as np

from pyharness import constants, params, preflight
from pyharness.campaign_draws import Fail, distribution, field_stream, number, sample
from pyharness.native import load

ENTRY_FIELDS = ("generator", "name", "description", "params")
ENTRY_REQUIRED = ("generator",)
SPEED_OVER = ("ground", "water")


@dataclass(frozen=True)
class Param:
    """One parameter of a generator: its kind, unit, default and range (the rule a constant, a
    distribution's bounds and every drawn value must keep)."""

    name: str
    kind: str                  # "number", "integer" or "choice"
    unit: str
    default: Any
    meaning: str
    low: Optional[float] = None
    low_open: bool = False     # low itself excluded
    high: Optional[float] = None
    choices: tuple[str, ...] = ()
    per: str = ""              # "leg" or "turn": one value per leg / turn, each drawn

    def rule(self) -> str:
        """The range as a message says it: "> 0", "in [0, 180]", "one of 'a', 'b'"."""
        if self.kind == "choice":
            return "one of " + ", ".join(map(repr, self.choices))
        what = "an integer" if self.kind == "integer" else "a number"
        if self.low is not None and self.high is not None:
            return f"{what} in {'(' if self.low_open else '['}{self.low:g}, {self.high:g}]"
        if self.low is not None:
            return f"{what} {'>' if self.low_open else '>='} {self.low:g}"
        return what

    def problem(self, value: Any) -> Optional[str]:
        """Why @p value is not a value of this parameter, None when it is."""
        if self.kind == "choice":
            return None if isinstance(value, str) and value in self.choices else \
                f"must be {self.rule()}, not {value!r}"
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not math.isfinite(float(value)):
            return f"must be {self.rule()}, not {value!r}"
        if self.kind == "integer" and not isinstance(value, int):  # 3.0 too, as everywhere
            return (f"must be an integer, not a number {value!r} ({self.rule()})"
                    if float(value).is_integer() else f"must be {self.rule()}, not {value!r}")
        x = float(value)
        below = self.low is not None and (x <= self.low if self.low_open else x < self.low)
        above = self.high is not None and x > self.high
        return f"must be {self.rule()}, not {value!r}" if below or above else None


@dataclass(frozen=True)
class Generator:
    """A mission generator: its parameters and the function that lays out its mission."""

    name: str
    meaning: str
    params: tuple[Param, ...]
    build: Callable[[dict[str, Any], "Vehicle"], "Layout"]

    def param(self, name: str) -> Param:
        return next(p for p in self.params if p.name == name)


@dataclass(frozen=True)
class GeneratorEntry:
    """A checked generator entry of a campaign's ``missions``."""

    where: str                                   # its field, "missions[1]"
    generator: str
    name: str
    description: str
    values: dict[str, tuple[str, tuple[Any, ...]]]  # param -> ("constant", (v,)) or a distribution

    @property
    def drawn(self) -> tuple[str, ...]:
        """The parameters given as distributions (those a run's results are shown against)."""
        return tuple(k for k, (kind, _) in self.values.items() if kind != "constant")


@dataclass(frozen=True)
class Layout:
    """What a generator lays out from its parameter values."""

    waypoints: list[dict[str, float]]
    initial_state: dict[str, float]
    acceptance_radius: float
    summary: str                                 # the mission's description
    adjusted: dict[str, Any]                     # param -> the value drawn, where changed
    flown: dict[str, Any]                        # param -> the value flown, where changed
    derived: dict[str, float]                    # vehicle figures the layout used


@dataclass(frozen=True)
class Generated:
    """The mission of one draw of a generator entry."""

    document: dict[str, Any]                     # a complete mission file
    params: dict[str, Any]                       # every parameter, as flown
    adjusted: dict[str, Any]                     # param -> the value drawn, where changed
    derived: dict[str, float]

    def record(self, entry: GeneratorEntry) -> dict[str, Any]:
        """The ``generator`` object of the run's record in runs.jsonl."""
        return {"generator": entry.generator, "name": entry.name, "drawn": list(entry.drawn),
                "params": copy.deepcopy(self.params), "adjusted": copy.deepcopy(self.adjusted),
                "derived": dict(self.derived)}


# ---- the vehicle -------------------------------------------------------------------------------
class Vehicle:
    """The controller's vehicle (the shipped c_auv4_surrogate, the model a generated mission
    flies) as the generators need it: top speed and full-rudder turning radius (the double
    library's ``auvmpc_model_*``, as the pre-flight checks use them)."""

    def __init__(self) -> None:
        self.native = load("double")
        self.model = params.build_model(self.native, None)
        self.top_speed = preflight.top_speed(self.native, self.model)

    def turning_radius(self, speed: float) -> Optional[float]:
        """m at @p speed through the water (above the top speed: at the top speed, the fastest
        the vehicle goes); None when the rudders do not turn it there."""
        return preflight.turning_radius(self.native, self.model, min(speed, self.top_speed))


@functools.lru_cache(maxsize=1)
def vehicle() -> Vehicle:
    return Vehicle()


# ---- the layouts -------------------------------------------------------------------------------
def _unit(course_deg: float) -> tuple[float, float]:
    c = math.radians(course_deg)
    return math.cos(c), math.sin(c)


def _current(v: Mapping[str, Any]) -> tuple[float, float]:
    cx, cy = _unit(float(v["current_direction_deg"]))
    return float(v["current_speed_m_s"]) * cx, float(v["current_speed_m_s"]) * cy


def ground_speed(v: Mapping[str, Any], course_deg: float) -> float:
    """m/s over ground on a leg of course @p course_deg (see the module doc, "Times")."""
    speed = float(v["speed_m_s"])
    if v["speed_over"] == "ground":
        return speed
    (ex, ey), (cx, cy) = _unit(course_deg), _current(v)
    along, cross = cx * ex + cy * ey, -cx * ey + cy * ex
    return along + math.sqrt(speed * speed - cross * cross)


def _timed(points: Sequence[tuple[float, float]], v: Mapping[str, Any]) -> list[dict[str, float]]:
    """The waypoints at constant speed along the polyline from t = 0."""
    out = [{"x": points[0][0], "y": points[0][1], "t": 0.0}]
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        course = math.degrees(math.atan2(y1 - y0, x1 - x0))
        t = out[-1]["t"] + math.hypot(x1 - x0, y1 - y0) / ground_speed(v, course)
        out.append({"x": x1, "y": y1, "t": t})
    return out


def _start(v: Mapping[str, Any], craft: Vehicle) -> dict[str, float]:
    """At the start, on the first leg's course, at the schedule speed (at most the vehicle's
    top speed, so that the initial state is one it can hold)."""
    return {"x": float(v["start_x_m"]), "y": float(v["start_y_m"]),
            "psi_deg": float(v["heading_deg"]), "u": min(float(v["speed_m_s"]), craft.top_speed),
            "v": 0.0, "r": 0.0}


def _speed_text(v: Mapping[str, Any]) -> str:
    over = "over ground" if v["speed_over"] == "ground" else "through the water"
    return f"{float(v['speed_m_s']):.3g} m/s {over} along the polyline"


def _radius(craft: Vehicle, speed: float) -> float:
    radius = craft.turning_radius(speed)
    if radius is None:  # refused by generate(), which names the parameter
        raise ValueError(f"the vehicle does not turn at {speed:g} m/s")
    return radius


def survey_layout(v: dict[str, Any], craft: Vehicle) -> Layout:
    lines, length, spacing = int(v["lines"]), float(v["line_length_m"]), float(v["spacing_m"])
    ex, ey = _unit(float(v["heading_deg"]))
    side = 1.0 if v["side"] == "right" else -1.0
    nx, ny = -ey * side, ex * side  # right of the course: the course turned +90 deg (NED)
    x0, y0 = float(v["start_x_m"]), float(v["start_y_m"])
    points = []
    for i in range(lines):
        ends = (0.0, length) if i % 2 == 0 else (length, 0.0)
        for along in ends:
            points.append((x0 + along * ex + i * spacing * nx, y0 + along * ey + i * spacing * ny))
    radius = float(v["acceptance_radius_m"])
    limit = min(spacing, length) / 2.0 if lines > 1 else length / 2.0
    adjusted, flown = ({"acceptance_radius_m": radius}, {"acceptance_radius_m": limit}) \
        if radius > limit else ({}, {})
    radius = min(radius, limit)
    summary = (f"survey: {lines} lines of {length:.4g} m, {spacing:.4g} m apart, "
               f"{_speed_text(v)}, acceptance radius {radius:.3g} m")
    return Layout(waypoints=_timed(points, v), initial_state=_start(v, craft),
                  acceptance_radius=radius, summary=summary, adjusted=adjusted, flown=flown,
                  derived={"turning_radius_m": _radius(craft, float(v["speed_m_s"])),
                           "top_speed_m_s": craft.top_speed})


def polygon_layout(v: dict[str, Any], craft: Vehicle) -> Layout:
    radius = float(v["acceptance_radius_m"])
    turn_radius = _radius(craft, float(v["speed_m_s"]))
    shortest = float(v["min_leg_turning_diameters"]) * 2.0 * turn_radius + 2.0 * radius
    drawn = [float(x) for x in v["leg_length_m"]]
    lengths = [max(x, shortest) for x in drawn]
    course = float(v["heading_deg"])
    points = [(float(v["start_x_m"]), float(v["start_y_m"]))]
    for i, length in enumerate(lengths):
        if i > 0:
            course += float(v["turn_sign"][i - 1]) * float(v["turn_deg"][i - 1])
        ex, ey = _unit(course)
        points.append((points[-1][0] + length * ex, points[-1][1] + length * ey))
    adjusted, flown = ({"leg_length_m": drawn}, {"leg_length_m": lengths}) \
        if lengths != drawn else ({}, {})
    summary = (f"polygon: {len(lengths)} legs of {min(lengths):.4g}-{max(lengths):.4g} m, "
               f"turns of {_turns_text(v['turn_deg'])} deg, {_speed_text(v)}, "
               f"acceptance radius {radius:.3g} m")
    return Layout(waypoints=_timed(points, v), initial_state=_start(v, craft),
                  acceptance_radius=radius, summary=summary, adjusted=adjusted, flown=flown,
                  derived={"turning_radius_m": turn_radius, "min_leg_m": shortest,
                           "top_speed_m_s": craft.top_speed})


def _turns_text(turns: Sequence[Any]) -> str:
    return f"{min(turns):.3g}-{max(turns):.3g}" if turns else "no"


# ---- the generators ----------------------------------------------------------------------------
def _waypoints_max() -> int:
    return constants.load("double").integer("AUVMPC_WAYPOINTS_MAX")


def _common(speed_over: str, radius: float) -> tuple[Param, ...]:
    return (
        Param("speed_m_s", "number", "m/s", 1.5, "schedule speed: the times are this speed "
              "along the waypoint polyline (over ground or through the water, speed_over)",
              low=0.0, low_open=True),
        Param("speed_over", "choice", "", speed_over, "\"ground\": speed_m_s over ground on "
              "every leg (a survey planner's schedule speed); \"water\": speed_m_s through the "
              "water in the generator's current, the ground speed of each leg from the current",
              choices=SPEED_OVER),
        Param("acceptance_radius_m", "number", "m", radius, "the mission's acceptance_radius",
              low=0.0, low_open=True),
        Param("heading_deg", "number", "deg", 0.0, "course of the first line / leg, from north "
              "clockwise"),
        Param("start_x_m", "number", "m", 0.0, "north of the first waypoint (also the initial "
              "position)"),
        Param("start_y_m", "number", "m", 0.0, "east of the first waypoint"),
        Param("current_speed_m_s", "number", "m/s", 0.0, "the mission's current.speed",
              low=0.0),
        Param("current_direction_deg", "number", "deg", 0.0, "the mission's "
              "current.direction_deg, toward which the water flows"),
    )


@functools.lru_cache(maxsize=1)
def generators() -> dict[str, Generator]:
    """Every generator by name (the count limits are the double build's waypoint capacity)."""
    wp_max = _waypoints_max()
    survey = Generator("survey", "parallel lines joined by cross legs (lawn-mower pattern)", (
        Param("lines", "integer", "", 6, "number of parallel lines (2 waypoints each)",
              low=1, high=wp_max // 2),
        Param("line_length_m", "number", "m", 300.0, "length of each line", low=0.0,
              low_open=True),
        Param("spacing_m", "number", "m", 40.0, "distance between neighbouring lines (the "
              "cross legs' length)", low=0.0, low_open=True),
        Param("side", "choice", "", "right", "side of the first line the next lines step to, "
              "looking along heading_deg", choices=("right", "left")),
        *_common("ground", 10.0)), survey_layout)
    polygon = Generator("polygon", "legs of drawn lengths joined by turns of drawn angles", (
        Param("legs", "integer", "", 5, "number of legs (legs + 1 waypoints)", low=1,
              high=wp_max - 1),
        Param("leg_length_m", "number", "m", 250.0, "length of each leg, drawn per leg; "
              "lengthened to the shortest flyable leg (min_leg_turning_diameters)", low=0.0,
              low_open=True, per="leg"),
        Param("turn_deg", "number", "deg", 90.0, "course change at each waypoint between two "
              "legs, drawn per turn", low=0.0, high=180.0, per="turn"),
        Param("turn_side", "choice", "", "either", "\"right\", \"left\", or \"either\": each "
              "turn's side drawn with equal odds", choices=("either", "right", "left")),
        Param("min_leg_turning_diameters", "number", "", 2.0, "shortest leg: this many "
              "full-rudder turning diameters of the vehicle at speed_m_s, plus twice the "
              "acceptance radius", low=0.0),
        *_common("water", 25.0)), polygon_layout)
    return {g.name: g for g in (survey, polygon)}


# ---- the entry ---------------------------------------------------------------------------------
def _value_spec(fail: Fail, where: str, param: Param, value: Any) -> tuple[str, tuple[Any, ...]]:
    """A parameter's constant or distribution, every bound within the parameter's range."""
    if not isinstance(value, Mapping):
        problem = param.problem(value)
        if problem is not None:
            raise fail(where, problem)
        return "constant", (value,)
    kind, args = distribution(fail, where, value)
    at = f"{where}.{kind}"
    if param.kind == "choice" and kind != "choice":
        raise fail(at, f"{param.name} is {param.rule()}: a constant or a choice")
    if kind == "choice":
        for i, item in enumerate(args):
            problem = param.problem(item)
            if problem is not None:
                raise fail(f"{at}[{i}]", problem)
        return kind, args
    # a uniform's bounds are values; a normal's mean is in range (a count's need not be a
    # whole number: its draws are rounded), and its draws are checked one by one
    bounds = (0, 1) if kind == "uniform" else (0,)
    judge = param if kind == "uniform" else dataclasses.replace(param, kind="number")
    for i in bounds:
        problem = judge.problem(value[kind][i])  # as written: a count's 2.0 is not 2
        if problem is not None:
            raise fail(f"{at}[{i}]", problem)
    return kind, args


def parse_entry(fail: Fail, where: str, value: Any) -> GeneratorEntry:
    """The checked generator entry @p value of the campaign field @p where."""
    if not isinstance(value, Mapping):
        raise fail(where, "must be an object")
    for key in value:
        if key not in ENTRY_FIELDS:
            raise fail(f"{where}.{key}", f"unknown field (known: {', '.join(ENTRY_FIELDS)})")
    if "generator" not in value:
        raise fail(f"{where}.generator", "missing required field")
    known = generators()
    name = value["generator"]
    if not isinstance(name, str) or name not in known:
        raise fail(f"{where}.generator", f"unknown generator {name!r} (known: "
                   f"{', '.join(known)})")
    gen = known[name]
    label = value.get("name", name)
    if not isinstance(label, str) or not label.strip():
        raise fail(f"{where}.name", "must be a non-empty string")
    description = value.get("description", "")
    if not isinstance(description, str):
        raise fail(f"{where}.description", "must be a string")
    given = value.get("params", {})
    if not isinstance(given, Mapping):
        raise fail(f"{where}.params", "must be an object of parameters")
    names = [p.name for p in gen.params]
    for key in given:
        if key not in names:
            raise fail(f"{where}.params.{key}", f"unknown parameter of {name} (known: "
                       f"{', '.join(names)})")
    values = {p.name: (_value_spec(fail, f"{where}.params.{p.name}", p, given[p.name])
                       if p.name in given else ("constant", (p.default,))) for p in gen.params}
    return GeneratorEntry(where=where, generator=name, name=label, description=description,
                          values=values)


# ---- one draw ----------------------------------------------------------------------------------
def _one(rng: np.random.Generator, param: Param, kind: str, args: tuple[Any, ...]) -> Any:
    if param.kind == "integer" and kind == "uniform":  # every count in [lo, hi] alike
        return int(rng.integers(int(args[0]), int(args[1]), endpoint=True))
    value = sample(rng, kind, args)
    if param.kind == "integer" and kind == "normal":
        return int(round(value))
    return value


def _draw(entry: GeneratorEntry, param: Param, seed: int, draw: int, count: int,
          fail: Fail) -> Any:
    """The value of @p param in draw @p draw (a list of @p count for a per-leg one)."""
    kind, args = entry.values[param.name]
    if param.per and count < 1:  # one leg has no turn: nothing drawn, nothing to refuse
        return []
    if kind == "constant":
        values = [copy.deepcopy(args[0])] * count
    else:
        rng = field_stream(seed, draw, f"mission:{entry.name}.{param.name}")
        values = [_one(rng, param, kind, args) for _ in range(count)]
    for i, value in enumerate(values):
        problem = param.problem(value)
        if problem is not None:  # a normal's tail: named with the draw, before anything flies
            at = f", {param.per} {i + 1}" if param.per else ""
            raise fail(f"{entry.where}.params.{param.name}", f"draw {draw}{at}: {problem}")
    if param.kind == "integer":
        values = [int(v) for v in values]
    elif param.kind == "number":
        values = [float(v) for v in values]
    return values[:count] if param.per else values[0]


def draw_params(entry: GeneratorEntry, seed: int, draw: int, fail: Fail) -> dict[str, Any]:
    """Every parameter of @p entry in draw @p draw: the scalars, then the per-leg ones (as many
    as the draw's legs), then the turns' sides (one stream, one value per turn)."""
    gen = generators()[entry.generator]
    values = {p.name: _draw(entry, p, seed, draw, 1, fail) for p in gen.params if not p.per}
    legs = int(values.get("legs", 0))
    for p in gen.params:
        if p.per:
            values[p.name] = _draw(entry, p, seed, draw, legs if p.per == "leg" else legs - 1,
                                   fail)
    if "turn_side" in values:
        rng = field_stream(seed, draw, f"mission:{entry.name}.turn_sign")
        coins = rng.integers(0, 2, size=max(legs - 1, 0))
        side = values["turn_side"]
        values["turn_sign"] = [1 if side == "right" else -1 if side == "left" else
                               (1 if c else -1) for c in coins]
    return values


def _check_speed(entry: GeneratorEntry, v: Mapping[str, Any], draw: int, fail: Fail,
                 craft: Vehicle) -> None:
    """Times through the water need a ground speed on every leg; a turning radius needs a
    speed at which the rudders turn the vehicle."""
    speed, current = float(v["speed_m_s"]), float(v["current_speed_m_s"])
    where = f"{entry.where}.params.speed_m_s"
    if v["speed_over"] == "water" and not speed > current:
        raise fail(where, f"draw {draw}: {speed:g} m/s through the water must be above the "
                   f"current's {current:g} m/s (speed_over \"water\": a leg against it would "
                   f"have no ground speed)")
    if craft.turning_radius(speed) is None:
        raise fail(where, f"draw {draw}: the vehicle's rudders do not turn it at {speed:g} m/s "
                   f"(auvmpc_model_turning_radius)")


def generate(entry: GeneratorEntry, seed: int, draw: int, fail: Fail) -> Generated:
    """The mission of draw @p draw of @p entry (see the module doc)."""
    values = draw_params(entry, seed, draw, fail)
    craft = vehicle()
    _check_speed(entry, values, draw, fail, craft)
    layout = generators()[entry.generator].build(values, craft)
    flown = {p.name: layout.flown.get(p.name, values[p.name])
             for p in generators()[entry.generator].params}
    if "turn_sign" in values:  # the sides drawn, as "right"/"left" per turn
        flown["turn_sides"] = ["right" if s > 0 else "left" for s in values["turn_sign"]]
    about = (f"generated by {entry.generator}" + (f" entry {entry.name}" if entry.name !=
                                                  entry.generator else "") + f", draw {draw}")
    document = {
        "name": f"{entry.name}_{draw:06d}",
        "description": f"{layout.summary}; {about}" + (f"; {entry.description}"
                                                       if entry.description else ""),
        "acceptance_radius": layout.acceptance_radius,
        "current": {"speed": float(values["current_speed_m_s"]),
                    "direction_deg": float(values["current_direction_deg"])},
        "initial_state": layout.initial_state,
        "waypoints": layout.waypoints,
    }
    return Generated(document=document, params=flown, adjusted=layout.adjusted,
                     derived=layout.derived)


FIELD_PARAMS = {"acceptance_radius": "acceptance_radius_m", "current.speed": "current_speed_m_s",
                "current.direction_deg": "current_direction_deg", "initial_state": "speed_m_s",
                "waypoints": "speed_m_s"}
"""The parameter a refusal of a generated mission's field most likely comes from."""


def param_of(field_path: str) -> Optional[str]:
    """The parameter behind the mission field @p field_path of a generated mission, if any."""
    for prefix, name in FIELD_PARAMS.items():
        if field_path == prefix or field_path.startswith((prefix + ".", prefix + "[")):
            return name
    return None


__all__ = ["ENTRY_FIELDS", "ENTRY_REQUIRED", "Generated", "Generator", "GeneratorEntry",
           "Layout", "Param", "Vehicle", "draw_params", "generate", "generators",
           "ground_speed", "param_of", "parse_entry", "vehicle"]
