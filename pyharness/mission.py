"""Mission files (docs/MISSION_FORMAT.md): loading and validation before anything runs.

``load_mission(path)`` parses a mission file and checks every rule of the format; any breach
raises :class:`MissionError`, whose message names the file, the field (a JSON path such as
``waypoints[3].t`` or ``controller.weights.stage[1]``) and the rule, e.g.::

    c_auv4_table2.json: waypoints[3].t: times must be strictly increasing (1018.5 after 1216.8)

Rules checked here, before anything runs:

* the file exists and is JSON whose top level is an object (read by
  :func:`pyharness.json_files.read`: UTF-8, no key twice in an object, no lone surrogate,
  nested at most 64 deep);
* missing required field (``name``, ``waypoints``, ``waypoints[i].x/.y/.t``, and
  ``current.speed`` / ``current.direction_deg`` once ``current`` is given);
* unknown field, at every level;
* wrong type (a number must be a JSON number, not a boolean or a string; an integer setting
  must be an integer; a string, object or array where one is expected); non-finite numbers;
* at least 2 and at most ``waypoints_max`` waypoints (AUVMPC_WAYPOINTS_MAX of the build, from
  pyharness.constants); waypoint times strictly increasing; consecutive waypoints farther apart
  than the acceptance radius; ``acceptance_radius`` > 0, ``current.speed`` >= 0, ``duration`` > 0;
* ``model``: a parameter file by name or path, or an inline object (checked against the C
  struct when the run is prepared, see ``pyharness.runner.prepare``);
* the ``controller`` keys (docs/MISSION_FORMAT.md holds their table, generated from
  :data:`pyharness.fields.CONTROLLER`): their kinds here, their ranges by the C library's own
  validator (``auvmpc_autopilot_settings_validate`` of the double build, with the file's preset
  and guidance law), whose refusal names the key in the file's unit
  (:func:`pyharness.fields.refusal_error`): no C rule is restated in Python.

Defaults (format spec): ``acceptance_radius`` the library's (25 m); no current; ``initial_state``
at the first waypoint, heading to the second, at rest (u = v = r = 0); a partial
``initial_state`` takes the missing components from that default; ``duration`` runs from the
first waypoint's time to the last scheduled time plus :data:`DURATION_MARGIN` (120 s);
``model`` the shipped ``c_auv4_surrogate``.

World fields (``plant``, ``actuators``, ``sensors``, ``navigation``; docs/WORLD_AND_CAMPAIGN.md)
are checked by ``pyharness.world.check_world`` with this checker, so their errors read the same.

``acceptance_radius`` is a top-level field, not a controller key. Command-line options (e.g.
``--guidance both``) override ``preset`` and ``guidance`` of the file. Checks that need the
library run in ``pyharness.runner.prepare`` and raise the same MissionError, still before any
run: an inline model's keys and ranges (field ``model``), and the C validators of the settings
(field ``controller.<key>``; e.g. a weight of 1e40, finite in double, too large for float).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

from pyharness import constants, fields, json_files, preflight, settings
from pyharness.checker import Checker, fmt
from pyharness.checker import MissionError as MissionError
from pyharness.mission_files import known_missions as known_missions
from pyharness.mission_files import known_models as known_models
from pyharness.mission_files import not_found as not_found
from pyharness.mission_files import model_file as model_file
from pyharness.mission_files import resolve_file as resolve_file
from pyharness.mission_files import shipped_file as shipped_file
from pyharness.json_files import kind
from pyharness.native import load
from pyharness.world import World, check_world

DURATION_MARGIN = 120.0
"""s simulated after the last scheduled time when the mission gives no duration."""
DEFAULT_MODEL = "c_auv4_surrogate"

GUIDANCE_LAWS = tuple(constants.GUIDANCE_LAW_CONSTANTS)
PRESETS = tuple(constants.PRESET_CONSTANTS)



def default_acceptance_radius() -> float:
    """m, the format's default acceptance radius: the library's (double build)."""
    return constants.load("double").real("AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT")


TOP_LEVEL_FIELDS = ("name", "description", "acceptance_radius", "current", "initial_state",
                    "waypoints", "duration", "model", "controller",
                    # the world (docs/WORLD_AND_CAMPAIGN.md, pyharness.world)
                    "plant", "actuators", "sensors", "navigation")
TOP_LEVEL_REQUIRED = ("name", "waypoints")
CURRENT_FIELDS = ("speed", "direction_deg")
INITIAL_STATE_FIELDS = ("x", "y", "psi_deg", "u", "v", "r")
WAYPOINT_FIELDS = ("x", "y", "t")
def _size(macro: str, real: str = "double") -> int:
    return constants.load(real).integer(macro)


@dataclass(frozen=True)
class Limits:
    """Compile-time sizes of the library a mission must fit (config.h, as built: the defaults
    are the double build's AUVMPC_WAYPOINTS_MAX, AUVMPC_N_MAX and AUVMPC_KMAX_MAX)."""

    waypoints_max: int = field(default_factory=lambda: _size("AUVMPC_WAYPOINTS_MAX"))
    horizon_steps_max: int = field(default_factory=lambda: _size("AUVMPC_N_MAX"))
    kmax_max: int = field(default_factory=lambda: _size("AUVMPC_KMAX_MAX"))


def library_limits(native: Any) -> Limits:
    """The sizes compiled into a loaded library (its real type's constants file, written by
    the same build; tests/python/test_constants.py checks them against the struct layout)."""
    real = str(native.real)
    return Limits(waypoints_max=_size("AUVMPC_WAYPOINTS_MAX", real),
                  horizon_steps_max=_size("AUVMPC_N_MAX", real),
                  kmax_max=_size("AUVMPC_KMAX_MAX", real))


@dataclass(frozen=True)
class Waypoint:
    x: float
    y: float
    t: float


@dataclass(frozen=True)
class Mission:
    """A validated mission with every default filled in (SI units, angles in degrees as in the
    file)."""

    file: str                      # the path as given, used in messages and reports
    name: str
    description: str
    acceptance_radius: float       # m
    current_speed: float           # m/s (0: no current)
    current_direction_deg: float   # deg, the direction the water flows toward
    has_current: bool
    initial_state: dict[str, float]  # x, y, psi_deg, u, v, r
    waypoints: tuple[Waypoint, ...]
    duration: float                # s simulated from waypoints[0].t
    model: Union[str, dict[str, Any]]  # a data-file name or an inline parameter object
    controller: dict[str, Any] = field(default_factory=dict)  # validated overrides
    world: Optional[World] = None  # plant, actuators, sensors, navigation

    @property
    def start_time(self) -> float:
        return self.waypoints[0].t

    def model_path(self) -> Optional[Path]:
        """The parameter file of a named model, None for an inline one."""
        return model_file(self.model) if isinstance(self.model, str) else None


# ---- the checker -------------------------------------------------------------------------------
class _Checker(Checker):
    """The sections of a mission file, of the shape checks of :class:`Checker`, against the
    library's sizes @p limits."""

    def __init__(self, file: str, limits: Limits, base_dir: Optional[Path] = None) -> None:
        super().__init__(file, base_dir)
        self.limits = limits

    def current(self, value: Any) -> tuple[float, float]:
        obj = self.obj("current", value, CURRENT_FIELDS, CURRENT_FIELDS)
        speed = self.number("current.speed", obj["speed"])
        if speed < 0.0:
            raise self.fail("current.speed", f"speed must be >= 0 (got {fmt(speed)})")
        return speed, self.number("current.direction_deg", obj["direction_deg"])

    def waypoints(self, value: Any, radius: float) -> tuple[Waypoint, ...]:
        if not isinstance(value, (list, tuple)):
            raise self.fail("waypoints", f"must be an array of waypoints, not {kind(value)}")
        if len(value) < 2:
            raise self.fail("waypoints", f"at least 2 waypoints are required (got {len(value)})")
        if len(value) > self.limits.waypoints_max:
            raise self.fail("waypoints", f"at most {self.limits.waypoints_max} waypoints fit the "
                            f"library (AUVMPC_WAYPOINTS_MAX), got {len(value)}")
        points: list[Waypoint] = []
        for i, item in enumerate(value):
            where = f"waypoints[{i}]"
            obj = self.obj(where, item, WAYPOINT_FIELDS, WAYPOINT_FIELDS)
            point = Waypoint(*(self.number(f"{where}.{k}", obj[k]) for k in WAYPOINT_FIELDS))
            if points:
                prev = points[-1]
                if not point.t > prev.t:
                    raise self.fail(f"{where}.t", "times must be strictly increasing "
                                    f"({fmt(point.t)} after {fmt(prev.t)})")
                gap = math.hypot(point.x - prev.x, point.y - prev.y)
                if not gap > radius:
                    raise self.fail(where, f"consecutive waypoints must be farther apart than "
                                    f"the acceptance radius ({gap:.3g} m from waypoints[{i - 1}],"
                                    f" radius {fmt(radius)} m)")
            points.append(point)
        return tuple(points)

    def initial_state(self, value: Any, default: dict[str, float]) -> dict[str, float]:
        obj = self.obj("initial_state", value, INITIAL_STATE_FIELDS)
        state = dict(default)
        for key in INITIAL_STATE_FIELDS:
            if key in obj:
                state[key] = self.number(f"initial_state.{key}", obj[key])
        return state

    def value(self, where: str, row: fields.Setting, value: Any) -> Any:
        """A controller value of the kind its row gives; its range is the library's."""
        if row.kind == "choice":
            return self.choice(where, value, row.choices)
        if row.kind == "boolean":
            return self.boolean(where, value)
        if row.kind == "integer":
            return self.integer(where, value)
        if row.kind == "vector":
            return self.vector(where, value, row.size or 0)
        if row.kind == "object":
            obj = self.obj(where, value, fields.keys(row.key))
            return {key: self.value(f"{where}.{key}", fields.setting(f"{row.key}.{key}"),
                                    obj[key])
                    for key in fields.keys(row.key) if key in obj}
        return self.number(where, value)

    def controller(self, value: Any, radius: float) -> dict[str, Any]:
        """The overrides, each of its kind (:data:`pyharness.fields.CONTROLLER`), then the
        settings they make judged by the library's validators (the double build; a run's own
        library judges them again when it is prepared)."""
        obj = self.obj("controller", value, fields.keys())
        out = {key: self.value(f"controller.{key}", fields.setting(key), item)
               for key, item in obj.items()}
        native = load("double")
        flown = settings.build(native, out, out.get("guidance", GUIDANCE_LAWS[0]),
                               out.get("preset", PRESETS[0]), radius)
        settings.check(native, self.file, out, flown)
        return out

    def mission(self, document: Any) -> Mission:
        doc = self.obj("", document, TOP_LEVEL_FIELDS, TOP_LEVEL_REQUIRED) \
            if isinstance(document, Mapping) else None
        if doc is None:
            raise self.fail("(top level)", f"must be an object, not {kind(document)}")
        name = self.string("name", doc["name"])
        if not name.strip():
            raise self.fail("name", "must not be empty")
        description = self.string("description", doc.get("description", ""))
        radius = (self.positive("acceptance_radius", doc["acceptance_radius"],
                                "acceptance radius must be")
                  if "acceptance_radius" in doc else default_acceptance_radius())
        has_current = "current" in doc
        speed, direction = self.current(doc["current"]) if has_current else (0.0, 0.0)
        waypoints = self.waypoints(doc["waypoints"], radius)
        first, second = waypoints[0], waypoints[1]
        default_state = {"x": first.x, "y": first.y,
                         "psi_deg": math.degrees(math.atan2(second.y - first.y,
                                                            second.x - first.x)),
                         "u": 0.0, "v": 0.0, "r": 0.0}
        state = (self.initial_state(doc["initial_state"], default_state)
                 if "initial_state" in doc else default_state)
        duration = (self.positive("duration", doc["duration"], "duration must be")
                    if "duration" in doc
                    else waypoints[-1].t - waypoints[0].t + DURATION_MARGIN)
        model = self.model(doc["model"]) if "model" in doc else DEFAULT_MODEL
        controller = (self.controller(doc["controller"], radius) if "controller" in doc
                      else {})
        flown = check_world(self, doc, model)
        mission = Mission(file=self.file, name=name, description=description,
                       acceptance_radius=radius, current_speed=speed,
                       current_direction_deg=direction, has_current=has_current,
                       initial_state=state, waypoints=waypoints, duration=duration,
                       model=model, controller=controller, world=flown)
        preflight.check(mission, load("double"))  # what the vehicle cannot fly at all
        return mission


# ---- entry points ------------------------------------------------------------------------------
def parse_mission(text: str, file: str = "<mission>", limits: Optional[Limits] = None,
                  base_dir: Optional[Path] = None) -> Mission:
    """Validates the JSON text of a mission; @p file names it in messages, @p base_dir is the
    folder a relative ``model`` path starts from (default: the current directory)."""
    try:
        document = json_files.parse(text)
    except json_files.Unreadable as exc:
        raise MissionError(file, exc.field, exc.rule) from None
    return _Checker(file, limits or Limits(), base_dir).mission(document)


def load_mission(path: Union[str, Path], limits: Optional[Limits] = None) -> Mission:
    """Reads and validates the mission file @p path; raises MissionError on any breach.
    @p limits: the library's sizes (``library_limits(native)``); default: ``Limits()``, the
    double build's sizes. A @p path that does not exist is looked up among the shipped
    missions by its name (:func:`resolve_file`)."""
    file = str(path)
    path = resolve_file(path)
    try:
        document = json_files.read(path)
    except FileNotFoundError:
        raise MissionError(file, "(file)", not_found("missions", known_missions())) from None
    except json_files.Unreadable as exc:
        raise MissionError(file, exc.field, exc.rule) from None
    checker = _Checker(file, limits or Limits(), Path(path).resolve().parent)
    return checker.mission(document)
