"""The mission file's names of the C library's fields: one table, read by every part of the
harness that needs them, so that a key is spelled once.

:data:`CONTROLLER` lists the ``controller`` keys of a mission file (docs/MISSION_FORMAT.md):
each key's kind, the member of ``auvmpc_autopilot_settings`` it writes, the field the C
validators name when they refuse it (``auvmpc_status_field_name``), the factor from the file's
unit to the library's and what it means. The mission checker takes its key list and kinds from
here, the runner the members it writes, :mod:`pyharness.schemas` the schema's keys and
descriptions and the format document its key table (:func:`markdown_table`).

:data:`PATHS` maps every C field name a refusal can carry to the mission file's path of the
value (``guidance.waypoints.t`` -> ``waypoints[i].t``, ``sim.world.rudder_rate`` ->
``actuators.rudder_rate_deg_s``), so that a C validator's refusal reads "FILE: FIELD: RULE" in
the file's own words and units (:func:`refusal_error`): the rules themselves stay in C.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Optional

from pyharness import constants
from pyharness.checker import MissionError
from pyharness.native import Refusal

DEG = math.pi / 180.0
"""rad per degree: the factor of every ``*_deg`` key."""


@dataclass(frozen=True)
class Setting:
    """One ``controller`` key of a mission file (a dotted key is inside an object:
    ``weights.stage``, ``navigation.sigma_heading_deg``)."""

    key: str
    kind: str
    """"choice", "number", "integer", "boolean", "vector" (of ``size`` numbers), "object"."""
    member: str
    """Its member of ``auvmpc_autopilot_settings``, dotted ("" for preset, guidance, objects)."""
    field: str
    """The C field name a validator's refusal carries ("" when none)."""
    meaning: str
    unit: str = ""
    factor: float = 1.0
    """Library unit per file unit (radians per degree for a ``_deg`` key)."""
    size: Optional[int] = None
    choices: tuple[str, ...] = ()


CONTROLLER: tuple[Setting, ...] = (
    Setting("preset", "choice", "", "", "this project's tuning or the paper's scheme "
            "(auvmpc_preset)", choices=tuple(constants.PRESET_CONSTANTS)),
    Setting("guidance", "choice", "", "", "line of sight or pure pursuit "
            "(auvmpc_guidance_law)", choices=tuple(constants.GUIDANCE_LAW_CONSTANTS)),
    Setting("lookahead", "number", "guidance.lookahead", "guidance.lookahead",
            "LOS lookahead Delta", "m"),
    Setting("horizon", "number", "solver.horizon", "cgmres.horizon",
            "prediction horizon T_f", "s"),
    Setting("horizon_steps", "integer", "solver.horizon_steps", "cgmres.horizon_steps",
            "horizon steps N, at most AUVMPC_N_MAX"),
    Setting("kmax", "integer", "solver.kmax", "cgmres.kmax",
            "GMRES iterations per update, at most AUVMPC_KMAX_MAX"),
    Setting("weights", "object", "", "", "NMPC weights in raw units, any of the six below"),
    Setting("weights.terminal", "vector", "solver.weights.terminal", "cgmres.weights.terminal",
            "terminal weights S_f on [u - u_d, v, psi - psi_d]", size=3),
    Setting("weights.stage", "vector", "solver.weights.stage", "cgmres.weights.stage",
            "stage weights Q on [u - u_d, v, psi - psi_d]", size=3),
    Setting("weights.thrust", "number", "solver.weights.thrust", "cgmres.weights.thrust",
            "R_FT, weight on (F_T - F_Tn)^2", "1/N^2"),
    Setting("weights.rudder", "vector", "solver.weights.rudder", "cgmres.weights.rudder",
            "R on [delta2, delta4]", "1/rad^2", size=2),
    Setting("weights.dummy", "vector", "solver.weights.dummy", "cgmres.weights.dummy",
            "dummy-input penalties r", size=3),
    Setting("weights.rudder_rate", "vector", "solver.weights.rudder_rate",
            "cgmres.weights.rudder_rate", "R_rate on the rudder rates", "1/(rad/s)^2", size=2),
    Setting("schedule_period", "number", "schedule.period", "schedule.period",
            "time between scheduler plans", "s"),
    Setting("min_surge_speed", "number", "schedule.min_surge_speed", "schedule.min_surge_speed",
            "floor on u_d (given alone, it is the floor: turning_radius_max 0)", "m/s"),
    Setting("schedule_distance", "choice", "schedule.distance", "schedule.distance",
            "distance the scheduler plans with: along the path or straight to the waypoint",
            choices=tuple(constants.SCHEDULE_DISTANCE_CONSTANTS)),
    Setting("replan_at_switch", "boolean", "schedule.replan_at_switch",
            "schedule.replan_at_switch", "plan at each waypoint switch"),
    Setting("use_current", "boolean", "schedule.use_current", "schedule.use_current",
            "add the estimated current to the scheduler's plans"),
    Setting("water_relative", "boolean", "water_relative", "autopilot.water_relative",
            "NMPC fed the velocities through the water"),
    Setting("turning_radius_max", "number", "turning_radius_max",
            "autopilot.turning_radius_max", "> 0: the floor on u_d is the slowest speed whose "
            "full-rudder turning radius is this", "m"),
    Setting("rudder_weight_speed", "number", "rudder_weight_speed",
            "autopilot.rudder_weight_speed", "speed at which the rudder weights apply as "
            "given; they scale with (U / this)^2; 0: fixed", "m/s"),
    Setting("lookahead_turning_radii", "number", "lookahead_turning_radii",
            "autopilot.lookahead_turning_radii", "LOS lookahead in full-rudder turning radii "
            "at the planned speed; 0: the lookahead as given"),
    Setting("extension_angle_max_deg", "number", "extension_angle_max",
            "autopilot.extension_angle_max", "largest S-curve angle that burns surplus time; "
            "0: none (at most AUVMPC_AUTOPILOT_EXTENSION_ANGLE_LIMIT)", "deg", DEG),
    Setting("approach_angle_max_deg", "number", "approach_angle_max",
            "autopilot.approach_angle_max", "largest LOS approach angle back across a leg "
            "the vehicle overshot in its turn, until the return is done; the heading passes "
            "the leg's course by about this; 0: none (at most "
            "AUVMPC_AUTOPILOT_APPROACH_ANGLE_LIMIT)", "deg", DEG),
    Setting("navigation", "object", "", "", "the autopilot's navigation filter "
            "(navigation.h), any of the five below"),
    Setting("navigation.enabled", "boolean", "navigation.enabled", "navigation.enabled",
            "the filter on (default preset) or off (paper preset; a vehicle with its own INS)"),
    Setting("navigation.sigma_position_m", "number", "navigation.sigma_position",
            "navigation.sigma_position", "position sigma the filter assumes", "m"),
    Setting("navigation.sigma_heading_deg", "number", "navigation.sigma_heading",
            "navigation.sigma_heading", "heading sigma the filter assumes", "deg", DEG),
    Setting("navigation.sigma_velocity_m_s", "number", "navigation.sigma_velocity",
            "navigation.sigma_velocity", "velocity sigma the filter assumes", "m/s"),
    Setting("navigation.sigma_yaw_rate_deg_s", "number", "navigation.sigma_yaw_rate",
            "navigation.sigma_yaw_rate", "yaw-rate sigma the filter assumes", "deg/s", DEG),
    Setting("schedule_feedback_period", "number", "schedule.feedback_period",
            "schedule.feedback_period", "straight running per thrust-factor block; 0: no "
            "feedback", "s"),
    Setting("lookahead_far_ratio", "number", "guidance.lookahead_far_ratio",
            "guidance.lookahead_far_ratio", "f: the LOS lookahead falls from Delta on the path "
            "to f Delta beyond a cross-track error of f Delta"),
    Setting("crab_from_current", "boolean", "crab_from_current", "autopilot.crab_from_current",
            "psi_d holds the estimated current's crab angle at the planned speed, not the "
            "measured sideslip"),
)
"""Every controller key, in the order of the format document."""


def keys(parent: str = "") -> tuple[str, ...]:
    """The keys of the ``controller`` object (@p parent ""), or of its object @p parent
    ("weights", "navigation"), in table order."""
    prefix = parent + "." if parent else ""
    return tuple(s.key[len(prefix):] for s in CONTROLLER
                 if s.key.startswith(prefix) and "." not in s.key[len(prefix):])


def setting(key: str) -> Setting:
    """The row of controller key @p key (dotted inside an object)."""
    for row in CONTROLLER:
        if row.key == key:
            return row
    raise KeyError(key)


@dataclass(frozen=True)
class Path:
    """Where a C field's value is in a mission file; ``{i}`` takes the array element."""

    path: str
    factor: float = 1.0


PATHS: dict[str, Path] = {
    **{s.field: Path("controller." + s.key, s.factor) for s in CONTROLLER if s.field},
    "guidance.acceptance_radius": Path("acceptance_radius"),
    "guidance.waypoint_count": Path("waypoints"),
    "guidance.waypoints.position": Path("waypoints[{i}]"),
    "guidance.waypoints.t": Path("waypoints[{i}].t"),
    "sim.current.speed": Path("current.speed"),
    "sim.current.direction": Path("current.direction_deg", DEG),
    "sim.initial_state": Path("initial_state"),
    "sim.start_time": Path("waypoints[0].t"),
    "sim.duration": Path("duration"),
    "sim.world.thrust_gain": Path("plant.thrust_gain"),
    "sim.world.rudder_rate": Path("actuators.rudder_rate_deg_s", DEG),
    "sim.world.rudder_tau": Path("actuators.rudder_tau_s"),
    "sim.world.thrust_tau": Path("actuators.thrust_tau_s"),
    "sim.world.noise_position": Path("sensors.state_noise.position_m"),
    "sim.world.noise_heading": Path("sensors.state_noise.heading_deg", DEG),
    "sim.world.noise_velocity": Path("sensors.state_noise.velocity_m_s"),
    "sim.world.noise_yaw_rate": Path("sensors.state_noise.yaw_rate_deg_s", DEG),
    "sim.world.fix_sigma": Path("sensors.position_fix.sigma_m"),
    "sim.world.fix_period": Path("sensors.position_fix.period_s"),
    "sim.world.fix_dropout": Path("sensors.position_fix.dropout"),
    "sim.world.heading_sigma": Path("sensors.heading.sigma_deg", DEG),
    "sim.world.heading_bias": Path("sensors.heading.bias_deg", DEG),
    "sim.world.gyro_sigma": Path("sensors.yaw_rate.sigma_deg_s", DEG),
    "sim.world.dvl_sigma": Path("sensors.dvl.sigma_m_s"),
}
"""C field name (``auvmpc_status_field_name``) -> the mission file's path of its value."""


def _number(value: float) -> str:
    return f"{value:.10g}"


def refusal_error(file: str, refusal: Refusal, value: Optional[float], real: str,
                  fallback: str) -> MissionError:
    """The MissionError of a C validator's @p refusal: at the mission path of its field (else
    at @p fallback), its rule with the bounds in the file's unit, the file's @p value, and the
    C field and library that refused it (@p real: "double" or "float")."""
    where = PATHS.get(refusal.field)
    if where is None:
        return MissionError(file, fallback, f"{refusal.field} {refusal.rule} (the {real} "
                            f"library: {refusal.status})")
    path = where.path.replace("{i}", str(max(refusal.index, 0)))
    if "{i}" not in where.path and refusal.index >= 0:
        path += f"[{refusal.index}]"
    rule = refusal.template.replace("low", _number(refusal.low / where.factor)).replace(
        "high", _number(refusal.high / where.factor))
    got = f"got {_number(value)}; " if value is not None else ""
    return MissionError(file, path, f"{rule} ({got}{refusal.field} of the {real} library)")
