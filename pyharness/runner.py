"""Runs a validated mission through the C library: the autopilot flying the plant in C
(``auvmpc_sim_run``, include/auvmpc/sim.h), samples and arrivals back as numpy.

Two phases, so that every error surfaces before anything runs:

``prepare(mission, guidance, preset, real)``
    builds the ``auvmpc_model`` (a parameter file of the data directory or the mission's inline
    object, via ``pyharness.params``), the ``auvmpc_autopilot_settings`` of the preset and the
    guidance law with the mission's overrides written into the cffi struct, the waypoints, and
    the ``auvmpc_sim_settings``; then runs ``auvmpc_autopilot_init`` and ``auvmpc_sim_steps`` on
    it once as a dry check. Any rejection raises ``MissionError`` naming the field.
``execute(prepared)``
    one ``auvmpc_sim_run`` over the whole mission into a buffer of ``auvmpc_sim_steps`` samples,
    converted to a :class:`Run` (dict of numpy arrays plus the summary).

Choices: ``plant_substeps = 1`` (one RK4 step of the plant per 0.1 s control period, allowed by
the issue); the DVL water track is measured (``water_velocity = 1``, the library default);
``stop_at_completion = 1``: the run ends at the step that completes the mission (the last
sample is that step, so the plots end on the arrival at the last waypoint), and the statistics
of the result file cover the mission only, not a drift after it.

Progress: ``auvmpc_sim_run`` cannot be continued from Python in chunks without re-integrating
(its result does not return the plant state after the last step), so progress is shown per
run, see :func:`run_all`.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np

from pyharness import fields, world_build
from pyharness import params as params_module
from pyharness import preflight as preflight_module
from pyharness import settings as autopilot_settings
from pyharness.mission import Mission, MissionError, library_limits
from pyharness.native import AuvmpcError, Native, ValidationError, load

LAW_NAMES = {"los": "LOS", "pp": "PP"}


def cdata_to_python(ffi: Any, value: Any) -> Any:
    """A cffi struct or array (or a scalar) as plain dicts, lists and numbers."""
    if isinstance(value, (int, float)):
        return value
    ctype = ffi.typeof(value)
    if ctype.kind == "struct":
        return {name: cdata_to_python(ffi, getattr(value, name)) for name, _ in ctype.fields}
    if ctype.kind == "array":
        return [cdata_to_python(ffi, item) for item in value]
    return value


def _sample_dtype(native: Native) -> np.dtype:
    """numpy view of ``auvmpc_sim_sample`` built from cffi's layout (names, offsets, size)."""
    ffi = native.ffi
    names, formats, offsets = [], [], []
    for name, fld in ffi.typeof("auvmpc_sim_sample").fields:
        ctype = fld.type
        shape: tuple[int, ...] = ()
        if ctype.kind == "array":
            shape, ctype = (ctype.length,), ctype.item
        if ctype.kind == "enum" or ctype.cname == "int":
            base = np.dtype(f"i{ffi.sizeof('int')}")
        elif ctype.cname in ("double", "float"):
            base = np.dtype(np.float64 if ctype.cname == "double" else np.float32)
        else:
            raise TypeError(f"auvmpc_sim_sample.{name}: unexpected type {ctype.cname}")
        names.append(name)
        formats.append((base, shape) if shape else base)
        offsets.append(fld.offset)
    return np.dtype({"names": names, "formats": formats, "offsets": offsets,
                     "itemsize": ffi.sizeof("auvmpc_sim_sample")})


@dataclass
class Prepared:
    """Everything one run needs, validated by the library."""

    mission: Mission
    guidance: str
    preset: str
    native: Native
    model: Any        # auvmpc_model * (controller and plant: the same vehicle)
    settings: Any     # auvmpc_autopilot_settings *
    waypoints: Any    # auvmpc_guidance_waypoint[]
    sim_settings: Any       # auvmpc_sim_settings *
    steps: int        # samples the run needs at most
    plant: Any = None           # auvmpc_model * of the plant when the world has its own
    world_settings: Any = None  # auvmpc_sim_world_settings * when the mission gives a world
    preflight: Optional[preflight_module.Feasibility] = None  # the legs against the vehicle

    @property
    def real(self) -> str:
        return self.native.real

    @property
    def label(self) -> str:
        return f"{self.guidance}/{self.preset}/{self.real}"


@dataclass
class Arrival:
    wp: int                  # numbered from 1 as in Table 2 (wp 1 is the start)
    scheduled: float         # s
    actual: Optional[float]  # s, None if never reached
    missed: bool             # reached by a pass-by without entering the circle

    @property
    def lag(self) -> Optional[float]:
        return None if self.actual is None else self.actual - self.scheduled


@dataclass
class Run:
    """One finished run: the samples as numpy arrays (one entry per control step) and the
    summary. ``data`` holds every member of ``auvmpc_sim_sample`` under its C name (``state``
    N x 6, ``inputs`` N x 3, ``psi_d``, ``surge_speed_d``, ``thrust_nominal``, ``cross_track``,
    ``residual``, ``step_time_us``, ``active_waypoint``, ``switched``, ``status``, ...) plus
    ``rpm`` (propeller speed from the commanded thrust, Eq. 11, rev/min)."""

    mission: Mission
    guidance: str
    preset: str
    real: str
    data: dict[str, np.ndarray]
    arrivals: list[Arrival]
    completed: bool
    steps: int
    end_time: float
    out_of_bounds: int
    non_finite: int
    step_status_counts: dict[str, int]
    plant_status: str
    schedule_updates: int
    schedule_infeasible: int
    bounds: dict[str, tuple[float, float]]  # F_T (N), delta2, delta4 (rad)
    settings: dict[str, Any]
    sampling_time: float
    wall_s: float
    status_names: dict[int, str] = field(default_factory=dict)

    def __getitem__(self, key: str) -> np.ndarray:
        return self.data[key]

    @property
    def t(self) -> np.ndarray:
        return self.data["t"]

    @property
    def label(self) -> str:
        return f"{self.guidance}/{self.preset}/{self.real}"

    def update_mask(self) -> np.ndarray:
        """Steps in which the NMPC updated (not the completion step, not a rejected
        measurement)."""
        skip = [code for code, name in self.status_names.items()
                if name in ("mission_complete", "non_finite")]
        return ~np.isin(self.data["status"], skip)

    def arrival_time(self, wp: int) -> Optional[float]:
        """Arrival time of waypoint @p wp (numbered from 1; wp 1 is the start time)."""
        if wp == 1:
            return self.mission.waypoints[0].t
        return self.arrivals[wp - 2].actual


# ---- building the C inputs ---------------------------------------------------------------------
def _model(native: Native, mission: Mission) -> Any:
    source = mission.model_path() if isinstance(mission.model, str) else mission.model
    try:
        return params_module.build_model(native, source)
    except params_module.ParameterError as exc:
        raise MissionError(mission.file, *exc.in_mission("model")) from None
    except ValidationError as exc:
        raise MissionError(mission.file, "model", f"rejected by the library "
                           f"({exc.status_name}): {exc.detail}") from None
    except AuvmpcError as exc:
        raise MissionError(mission.file, "model",
                           f"rejected by the library ({exc.status_name})") from None


def _sim_settings(native: Native, mission: Mission) -> Any:
    sim_settings = native.ffi.new("auvmpc_sim_settings *")
    native.call("auvmpc_sim_settings_default", sim_settings)
    sim_settings.current.speed = mission.current_speed
    sim_settings.current.direction = math.radians(mission.current_direction_deg)
    s = mission.initial_state
    for i, value in enumerate((s["x"], s["y"], math.radians(s["psi_deg"]), s["u"], s["v"],
                               s["r"])):
        sim_settings.initial_state[i] = value
    sim_settings.start_time = mission.start_time
    sim_settings.duration = mission.duration
    sim_settings.plant_substeps = 1
    sim_settings.water_velocity = 1
    sim_settings.stop_at_completion = 1
    return sim_settings


def prepare(mission: Mission, guidance: str, preset: str, real: str = "double") -> Prepared:
    """Builds and checks one run (see the module doc). Raises MissionError on any rejection."""
    native = load(real)
    limits = library_limits(native)
    if len(mission.waypoints) > limits.waypoints_max:
        raise MissionError(mission.file, "waypoints", f"at most {limits.waypoints_max} "
                           f"waypoints fit the {real} library (AUVMPC_WAYPOINTS_MAX), got "
                           f"{len(mission.waypoints)}")
    model = _model(native, mission)
    builtin = mission.world is not None and mission.world.navigation_filter == "builtin"
    settings = autopilot_settings.build(native, mission.controller, guidance, preset,
                                        mission.acceptance_radius, builtin, model)
    autopilot_settings.check(native, mission.file, mission.controller, settings)
    waypoints = native.ffi.new("auvmpc_guidance_waypoint[]", [
        {"x": w.x, "y": w.y, "t": w.t} for w in mission.waypoints])
    sim_settings = _sim_settings(native, mission)
    try:
        native.validate("auvmpc_guidance_mission_validate", waypoints, len(mission.waypoints),
                        settings.acceptance_radius)
        native.validate("auvmpc_sim_settings_validate", sim_settings)
    except ValidationError as exc:  # named in the file's words by the field table
        raise fields.refusal_error(mission.file, exc.refusal, None, native.real,
                                   "waypoints") from None
    _check_against_the_model(native, mission, model, settings)
    preflight_module.refuse(mission, native, model)  # this build's positions, this vehicle
    plant, world_settings = _world(native, mission)
    probe = native.ffi.new("auvmpc_autopilot *")
    status = native.status("auvmpc_autopilot_init", probe, model, settings, waypoints,
                           len(mission.waypoints))
    if status != native.lib.AUVMPC_STATUS_OK:
        raise MissionError(mission.file, "waypoints", "mission rejected by the library "
                           f"(auvmpc_autopilot_init: {native.status_name(status)})")
    steps = native.ffi.new("int *")
    status = native.status("auvmpc_sim_steps", probe, sim_settings, steps)
    if status != native.lib.AUVMPC_STATUS_OK:
        raise MissionError(mission.file, "duration", "run rejected by the library "
                           f"(auvmpc_sim_steps: {native.status_name(status)})")
    feasibility = preflight_module.table(mission, native, model,
                                         float(probe.adapted.schedule.min_surge_speed), preset)
    return Prepared(mission=mission, guidance=guidance, preset=preset, native=native,
                    model=model, settings=settings, waypoints=waypoints, sim_settings=sim_settings,
                    steps=int(steps[0]), plant=plant, world_settings=world_settings,
                    preflight=feasibility)


INITIAL_SPEED_MARGIN = 1.5
"""An initial |u| or |v| may exceed the model's steady speed at full thrust by this factor."""


def _check_against_the_model(native: Native, mission: Mission, model: Any,
                             settings: Any) -> None:
    """Fields that are numbers of the right kind but meaningless for the vehicle: an initial
    speed the vehicle cannot reach, a horizon shorter than the period its command is held."""
    speed = native.ffi.new("auvmpc_real *")
    native.call("auvmpc_model_steady_surge_speed", model, model.p.F_T_max, speed)
    limit = INITIAL_SPEED_MARGIN * float(speed[0])
    for key in ("u", "v"):
        value = mission.initial_state[key]
        if not abs(value) <= limit:
            raise MissionError(mission.file, f"initial_state.{key}", f"|{key}| must be at most "
                               f"{limit:.3g} m/s ({INITIAL_SPEED_MARGIN:g} x the model's steady "
                               f"speed at full thrust, {float(speed[0]):.3g} m/s), got {value:g}")
    period = float(settings.solver.sampling_time)
    horizon = float(settings.solver.horizon)
    if horizon < period * (1.0 - 1e-6):
        raise MissionError(mission.file, "controller.horizon", f"must be at least the control "
                           f"period, {period:g} s (the time each command is held: a shorter "
                           f"horizon predicts nothing of the vehicle's response; 0.01 s flew "
                           f"Table 2 118 s late, 1e-6 s never completed it), got {horizon:g}")


def _world(native: Native, mission: Mission) -> tuple[Any, Any]:
    """(plant, world settings) of the mission's world; (None, None) without world fields, so that
    such a mission flies through auvmpc_sim_run exactly as before."""
    world = mission.world
    if world is None or not world.given:
        return None, None
    plant = world_build.plant_model(native, mission)
    settings = world_build.world_settings(native, world)
    try:
        native.validate("auvmpc_sim_world_settings_validate", settings)
    except ValidationError as exc:  # named in the file's words by the field table
        raise fields.refusal_error(mission.file, exc.refusal, None, native.real,
                                   "sensors") from None
    return plant, settings


# ---- running -----------------------------------------------------------------------------------
def execute(prepared: Prepared, rpm: bool = True) -> Run:
    """Initialises a fresh autopilot and flies the whole mission in one ``auvmpc_sim_run``.
    @p rpm False leaves out ``data["rpm"]`` (one library call per sample: campaigns, whose
    results do not use it, skip it)."""
    native, mission = prepared.native, prepared.mission
    ffi, lib = native.ffi, native.lib
    autopilot = ffi.new("auvmpc_autopilot *")  # ~24 kB: on the heap, never on a stack
    native.call("auvmpc_autopilot_init", autopilot, prepared.model, prepared.settings,
                prepared.waypoints, len(mission.waypoints))
    samples = ffi.new("auvmpc_sim_sample[]", prepared.steps)
    result = ffi.new("auvmpc_sim_result *")
    start = time.perf_counter()
    if prepared.world_settings is None:
        native.call("auvmpc_sim_run", autopilot, prepared.model, prepared.sim_settings, samples,
                    prepared.steps, result)
    else:
        native.call("auvmpc_sim_run_world", autopilot, prepared.plant, prepared.sim_settings,
                    prepared.world_settings, samples, prepared.steps, result)
    wall_s = time.perf_counter() - start

    count = int(result.samples)
    raw = np.frombuffer(ffi.buffer(samples), dtype=_sample_dtype(native), count=count)
    data = {name: np.array(raw[name]) for name in raw.dtype.names or ()}
    if rpm:
        rev = ffi.new("auvmpc_real *")
        speeds = np.empty(count, dtype=native.np_dtype)
        for k, thrust in enumerate(data["inputs"][:, 0].tolist()):
            native.call("auvmpc_model_propeller_speed", prepared.model, thrust, rev)
            speeds[k] = rev[0] * 60.0
        data["rpm"] = speeds

    arrivals = []
    reached, when, missed = ffi.new("int *"), ffi.new("auvmpc_real *"), ffi.new("int *")
    for i in range(1, len(mission.waypoints)):
        native.call("auvmpc_guidance_manager_arrival", ffi.addressof(autopilot.manager), i,
                    reached, when, missed)
        arrivals.append(Arrival(wp=i + 1, scheduled=mission.waypoints[i].t,
                                actual=float(when[0]) if reached[0] else None,
                                missed=bool(missed[0])))

    names = {code: native.status_name(code) for code in range(lib.AUVMPC_STATUS_COUNT)}
    p = prepared.model.p
    return Run(
        mission=mission, guidance=prepared.guidance, preset=prepared.preset, real=native.real,
        data=data, arrivals=arrivals, completed=bool(result.completed), steps=int(result.steps),
        end_time=float(result.end_time), out_of_bounds=int(result.out_of_bounds),
        non_finite=int(result.non_finite),
        step_status_counts={names[c]: int(result.status_counts[c]) for c in names
                            if result.status_counts[c] > 0},
        plant_status=native.status_name(result.plant_status),
        schedule_updates=int(autopilot.scheduler.updates),
        schedule_infeasible=int(autopilot.scheduler.infeasible),
        bounds={"F_T": (float(p.F_T_min), float(p.F_T_max)),
                "delta2": (float(p.delta2_min), float(p.delta2_max)),
                "delta4": (float(p.delta4_min), float(p.delta4_max))},
        settings=cdata_to_python(ffi, prepared.settings[0]),
        sampling_time=float(prepared.settings.solver.sampling_time), wall_s=wall_s,
        status_names=names)


def _progress(items: Sequence[Prepared]) -> Iterable[Prepared]:
    """@p items with a tqdm bar (one tick per run) when tqdm is installed and both stdout and
    stderr are terminals; the items unchanged otherwise."""
    if not (sys.stdout.isatty() and sys.stderr.isatty()) or len(items) < 1:
        return items
    try:
        from tqdm import tqdm
    except ImportError:
        return items
    return tqdm(items, desc="mission runs", unit="run", leave=False)


def run_all(prepared: Sequence[Prepared],
            on_run: Optional[Callable[[Run], None]] = None) -> list[Run]:
    """Executes every prepared run in order (a progress bar per run, see _progress)."""
    runs = []
    bar = _progress(prepared)
    for item in bar:
        if hasattr(bar, "set_postfix_str"):
            bar.set_postfix_str(item.label)
        run = execute(item)
        runs.append(run)
        if on_run is not None:
            on_run(run)
    return runs


def fly(mission: Mission, guidance: str = "los", preset: str = "default",
        real: str = "double") -> Run:
    """prepare + execute of one run (for scripts and tests)."""
    return execute(prepare(mission, guidance, preset, real))
