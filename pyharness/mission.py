"""Mission files (docs/MISSION_FORMAT.md): loading and validation before anything runs.

``load_mission(path)`` parses a mission file and checks every rule of the format; any breach
raises :class:`MissionError`, whose message names the file, the field (a JSON path such as
``waypoints[3].t`` or ``controller.weights.stage[1]``) and the rule, e.g.::

    c_auv4_table2.json: waypoints[3].t: times must be strictly increasing (1018.5 after 1216.8)

Rules checked here (pure Python, no library call):

* the file exists and is JSON whose top level is an object; no key appears twice in an object;
* missing required field (``name``, ``waypoints``, ``waypoints[i].x/.y/.t``, and
  ``current.speed`` / ``current.direction_deg`` once ``current`` is given);
* unknown field, at every level (top level, ``current``, ``initial_state``, each waypoint,
  ``controller``, ``controller.weights``);
* wrong type (a number must be a JSON number, not a boolean or a string; an integer setting
  must be an integer; a string, object or array where one is expected);
* non-finite number (Python's json parser accepts ``NaN``, ``Infinity`` and overflows such as
  ``1e999``: all rejected);
* at least 2 and at most ``waypoints_max`` waypoints (the C constant AUVMPC_WAYPOINTS_MAX, 64 by
  default: :func:`library_limits` gives the loaded library's, from pyharness.constants);
* waypoint times strictly increasing; consecutive waypoints farther apart than the acceptance
  radius (the C waypoint manager's rule);
* ``acceptance_radius`` > 0, ``current.speed`` >= 0, ``duration`` > 0;
* ``model``: the name of a parameter file ``<name>.json`` of the data directories (see
  ``pyharness.paths``: ``$AUVMPC_DATA_DIR``, then the shipped data; a JSON file with a
  ``bounds`` object, so a mission file there is not a model), or the path of a parameter file
  (relative to the mission file's folder, or absolute), or an inline object (its keys are
  checked against the C struct when the run is prepared, see ``pyharness.runner.prepare``);
* controller values of the right kind and in range (below).

Defaults (format spec): ``acceptance_radius`` 25 m; no current; ``initial_state`` at the first
waypoint, heading to the second, at rest (u = v = r = 0; the spec's default, kept although the
C autopilot is tuned for a running vehicle); a partial ``initial_state`` takes the missing
components from that default; ``duration`` runs from the first waypoint's time (the start) to the
last scheduled time plus :data:`DURATION_MARGIN` (120 s); ``model`` the shipped
``c_auv4_surrogate``.

Controller overrides (``controller`` object; every key optional, unknown keys are an error):

==================== ============================================ =========================
key                  meaning (C field)                            rule
==================== ============================================ =========================
preset               "default" or "paper" (auvmpc_preset)         one of the two
guidance             "los" or "pp" (auvmpc_guidance_law)          one of the two
lookahead            LOS lookahead Delta, m (guidance.lookahead)  > 0
lookahead_far_ratio  f: the LOS lookahead falls from Delta on the  in (0, 1]
                     path to f Delta beyond |e| = f Delta
                     (guidance.lookahead_far_ratio)
horizon              prediction horizon T_f, s (solver.horizon)   > 0
horizon_steps        N (solver.horizon_steps)                     integer 1..AUVMPC_N_MAX
kmax                 GMRES iterations (solver.kmax)               integer 1..AUVMPC_KMAX_MAX
weights              object, any of: terminal [3], stage [3]      finite; dummy > 0,
                     (on [u - u_d, v, psi - psi_d]), thrust,      the others >= 0
                     rudder [2], dummy [3], rudder_rate [2]
                     (solver.weights)
schedule_period      s between scheduler plans (schedule.period)  > 0, at most 1e7
min_surge_speed      floor on u_d, m/s (schedule.min_surge_speed) 0..100
                     (given alone, it is the floor: turning_radius_max 0)
turning_radius_max   m; > 0 derives the floor on u_d from the     >= 0
                     full-rudder turning radius (autopilot.turning_radius_max)
schedule_distance    "path" or "straight" (schedule.distance)     one of the two
replan_at_switch     plan at each switch (schedule.replan_...)    boolean
use_current          add the estimated current (schedule.use_...) boolean
schedule_feedback_period  s of straight running per thrust-factor  >= 0
                     block, 0: no feedback (schedule.feedback_period)
water_relative       NMPC fed velocities through the water        boolean
                     (autopilot.water_relative)
crab_from_current    psi_d holds the estimated current's crab     boolean
                     angle, not the measured sideslip
                     (autopilot.crab_from_current)
navigation           object, any of: enabled (boolean: the        sigmas > 0
                     autopilot's navigation filter on or off),
                     sigma_position_m, sigma_heading_deg,
                     sigma_velocity_m_s, sigma_yaw_rate_deg_s
                     (navigation.sigma_*)
==================== ============================================ =========================

World fields (``plant``, ``actuators``, ``sensors``, ``navigation``; docs/WORLD_AND_CAMPAIGN.md)
are checked by ``pyharness.world.check_world`` with this checker, so their errors read the same.

``acceptance_radius`` is a top-level field, not a controller key. Command-line options (e.g.
``--guidance both``) override ``preset`` and ``guidance`` of the file. Checks that need the
library run in ``pyharness.runner.prepare`` and raise the same MissionError, still before any
run: an inline model's keys and ranges (field ``model``), and the C validators of the settings
(field ``controller``; e.g. a weight too large for the real type, 1e200 in either build).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional, Union

from pyharness import constants
from pyharness.world import World, check_world
from pyharness.checker import Checker, fmt, kind, object_pairs
from pyharness.checker import MissionError as MissionError
from pyharness.mission_files import known_models as known_models
from pyharness.mission_files import model_file as model_file
from pyharness.mission_files import resolve_file as resolve_file
from pyharness.mission_files import shipped_file as shipped_file

DURATION_MARGIN = 120.0
"""s simulated after the last scheduled time when the mission gives no duration."""
DEFAULT_MODEL = "c_auv4_surrogate"

GUIDANCE_LAWS = tuple(constants.GUIDANCE_LAW_CONSTANTS)
PRESETS = tuple(constants.PRESET_CONSTANTS)
SCHEDULE_DISTANCES = tuple(constants.SCHEDULE_DISTANCE_CONSTANTS)

# C macros the rules use, read from the build's constants file (pyharness.constants, double
# build: the file format's rules do not depend on the real type) when first used:
#   DEFAULT_ACCEPTANCE_RADIUS  m, the format's default (AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT)
#   SCHEDULE_SPEED_MAX         m/s, the largest floor speed the scheduler accepts
#   SCHEDULE_SPAN_MAX          s, the longest schedule period the scheduler accepts
_MACROS = {"DEFAULT_ACCEPTANCE_RADIUS": "AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT",
           "SCHEDULE_SPEED_MAX": "AUVMPC_SCHEDULE_SPEED_MAX",
           "SCHEDULE_SPAN_MAX": "AUVMPC_SCHEDULE_SPAN_MAX"}


def _macro(name: str) -> float:
    return constants.load("double").real(_MACROS[name])


def __getattr__(name: str) -> float:
    """DEFAULT_ACCEPTANCE_RADIUS, SCHEDULE_SPEED_MAX, SCHEDULE_SPAN_MAX (see _MACROS)."""
    if name in _MACROS:
        return _macro(name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


TOP_LEVEL_FIELDS = ("name", "description", "acceptance_radius", "current", "initial_state",
                    "waypoints", "duration", "model", "controller",
                    # the world (docs/WORLD_AND_CAMPAIGN.md, pyharness.world)
                    "plant", "actuators", "sensors", "navigation")
TOP_LEVEL_REQUIRED = ("name", "waypoints")
CURRENT_FIELDS = ("speed", "direction_deg")
INITIAL_STATE_FIELDS = ("x", "y", "psi_deg", "u", "v", "r")
WAYPOINT_FIELDS = ("x", "y", "t")
CONTROLLER_FIELDS = ("preset", "guidance", "lookahead", "horizon", "horizon_steps", "kmax",
                     "weights", "schedule_period", "min_surge_speed", "schedule_distance",
                     "replan_at_switch", "use_current", "water_relative",
                     "turning_radius_max", "rudder_weight_speed",
                     "lookahead_turning_radii", "extension_angle_max_deg", "navigation",
                     "schedule_feedback_period", "lookahead_far_ratio", "crab_from_current")
NAVIGATION_FIELDS = {"enabled": None, "sigma_position_m": 1.0, "sigma_heading_deg": math.pi / 180.0,
                     "sigma_velocity_m_s": 1.0, "sigma_yaw_rate_deg_s": math.pi / 180.0}
"""Keys of controller.navigation and the factor to SI (None: the boolean)."""
WEIGHT_SIZES = {"terminal": 3, "stage": 3, "thrust": None, "rudder": 2, "dummy": 3,
                "rudder_rate": 2}
"""Keys of controller.weights and their lengths (None: a single number)."""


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

    def weights(self, value: Any) -> dict[str, Any]:
        obj = self.obj("controller.weights", value, tuple(WEIGHT_SIZES))
        out: dict[str, Any] = {}
        for key, size in WEIGHT_SIZES.items():
            if key not in obj:
                continue
            where = f"controller.weights.{key}"
            values = ([self.number(where, obj[key])] if size is None
                      else self.vector(where, obj[key], size))
            for i, v in enumerate(values):
                at = where if size is None else f"{where}[{i}]"
                if key == "dummy" and not v > 0.0:
                    raise self.fail(at, f"dummy weights must be > 0 (got {fmt(v)})")
                if v < 0.0:
                    raise self.fail(at, f"weights must be >= 0 (got {fmt(v)})")
            out[key] = values[0] if size is None else values
        return out

    def controller(self, value: Any) -> dict[str, Any]:
        obj = self.obj("controller", value, CONTROLLER_FIELDS)
        lim = self.limits
        out: dict[str, Any] = {}
        for key, item in obj.items():
            where = f"controller.{key}"
            if key == "preset":
                out[key] = self.choice(where, item, PRESETS)
            elif key == "guidance":
                out[key] = self.choice(where, item, GUIDANCE_LAWS)
            elif key == "schedule_distance":
                out[key] = self.choice(where, item, SCHEDULE_DISTANCES)
            elif key in ("lookahead", "horizon"):
                out[key] = self.positive(where, item)
            elif key == "lookahead_far_ratio":
                ratio = self.positive(where, item)
                if ratio > 1.0:
                    raise self.fail(where, f"must be in (0, 1], got {fmt(ratio)}")
                out[key] = ratio
            elif key == "extension_angle_max_deg":
                angle = self.non_negative(where, item)
                if angle > 85.0:
                    raise self.fail(where, f"must be at most 85 deg, got {fmt(angle)}")
                out[key] = math.radians(angle)
            elif key in ("turning_radius_max", "rudder_weight_speed", "lookahead_turning_radii",
                         "schedule_feedback_period"):
                out[key] = self.non_negative(where, item)
            elif key == "schedule_period":
                period = self.positive(where, item)
                span_max = _macro("SCHEDULE_SPAN_MAX")
                if period > span_max:
                    raise self.fail(where, f"must be at most {fmt(span_max)} s "
                                    f"(AUVMPC_SCHEDULE_SPAN_MAX), got {fmt(period)}")
                out[key] = period
            elif key == "horizon_steps":
                out[key] = self.integer(where, item, 1, lim.horizon_steps_max, "AUVMPC_N_MAX")
            elif key == "kmax":
                out[key] = self.integer(where, item, 1, lim.kmax_max, "AUVMPC_KMAX_MAX")
            elif key == "min_surge_speed":
                speed = self.non_negative(where, item)
                speed_max = _macro("SCHEDULE_SPEED_MAX")
                if speed > speed_max:
                    raise self.fail(where, f"must be at most {fmt(speed_max)} m/s "
                                    f"(AUVMPC_SCHEDULE_SPEED_MAX), got {fmt(speed)}")
                out[key] = speed
            elif key in ("replan_at_switch", "use_current", "water_relative",
                         "crab_from_current"):
                out[key] = self.boolean(where, item)
            elif key == "weights":
                out[key] = self.weights(item)
            elif key == "navigation":
                out[key] = self.navigation(item)
        return out

    def navigation(self, value: Any) -> dict[str, Any]:
        obj = self.obj("controller.navigation", value, tuple(NAVIGATION_FIELDS))
        out: dict[str, Any] = {}
        for key in NAVIGATION_FIELDS:
            if key not in obj:
                continue
            where = f"controller.navigation.{key}"
            out[key] = (self.boolean(where, obj[key]) if key == "enabled"
                        else self.positive(where, obj[key]))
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
                  if "acceptance_radius" in doc else _macro("DEFAULT_ACCEPTANCE_RADIUS"))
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
        controller = self.controller(doc["controller"]) if "controller" in doc else {}
        flown = check_world(self, doc, model)
        return Mission(file=self.file, name=name, description=description,
                       acceptance_radius=radius, current_speed=speed,
                       current_direction_deg=direction, has_current=has_current,
                       initial_state=state, waypoints=waypoints, duration=duration,
                       model=model, controller=controller, world=flown)


# ---- entry points ------------------------------------------------------------------------------
def parse_mission(text: str, file: str = "<mission>", limits: Optional[Limits] = None,
                  base_dir: Optional[Path] = None) -> Mission:
    """Validates the JSON text of a mission; @p file names it in messages, @p base_dir is the
    folder a relative ``model`` path starts from (default: the current directory)."""
    try:
        document = json.loads(text, object_pairs_hook=object_pairs)
    except json.JSONDecodeError as exc:
        raise MissionError(file, f"line {exc.lineno} column {exc.colno}",
                           f"not valid JSON: {exc.msg}") from None
    except RecursionError:
        raise MissionError(file, "(top level)", "not valid JSON: nested too deeply") from None
    return _Checker(file, limits or Limits(), base_dir).mission(document)


def load_mission(path: Union[str, Path], limits: Optional[Limits] = None) -> Mission:
    """Reads and validates the mission file @p path; raises MissionError on any breach.
    @p limits: the library's sizes (``library_limits(native)``); default: ``Limits()``, the
    double build's sizes. A @p path that does not exist is looked up among the shipped
    missions by its name (:func:`resolve_file`)."""
    file = str(path)
    path = resolve_file(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise MissionError(file, "(file)", "file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise MissionError(file, "(file)", f"cannot be read: {exc}") from None
    return parse_mission(text, file, limits, Path(path).resolve().parent)
