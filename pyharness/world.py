"""The simulated world of a mission (docs/WORLD_AND_CAMPAIGN.md): its fields and their checks,
into a :class:`World`. Building the C inputs of a world is :mod:`pyharness.world_build`, the
result fields a control engineer reads (rudder rate and straight-leg rms, weave, heading
overshoot) :mod:`pyharness.world_metrics`, their lines of the report :mod:`pyharness.report`.

Mission fields (all optional; a mission without them flies today's ideal world, bit for bit,
through ``auvmpc_sim_run``):

``plant``
    ``model`` (a parameter file name of the data directory or an inline object; default: the
    controller's model), ``scale`` (``{NAME: factor}``: multiplies coefficient NAME of the
    plant's parameters before ``auvmpc_model_init``; NAME is any coefficient of the parameter
    file, bounds excluded; factor finite and > 0), ``thrust_gain`` (> 0, at most 10).
``actuators``
    ``rudder_rate_deg_s`` (> 0; absent or null: no limit), ``rudder_tau_s`` and
    ``thrust_tau_s`` (>= 0; 0: no lag), at most 60 s.
``sensors``
    ``seed`` (integer 0 .. 2^64 - 1; default 0), ``state_noise`` (``position_m``,
    ``heading_deg``, ``velocity_m_s``, ``yaw_rate_deg_s``: sigmas >= 0), or the raw sensors
    ``position_fix`` (``sigma_m``, ``period_s`` > 0, ``dropout`` in [0, 1]), ``heading``
    (``sigma_deg``, ``bias_deg``), ``yaw_rate`` (``sigma_deg_s``), ``dvl`` (``sigma_m_s``);
    state noise and raw sensors both is an error.
``navigation``
    ``filter``: "none" (the autopilot receives the (noisy) state, and filters it itself when
    its preset's navigation filter is on: ``controller.navigation.enabled``) or "builtin" (the
    autopilot receives the raw sensors and fuses them with its own navigation filter, which is
    turned on for the run). Raw sensors need "builtin", and "builtin" needs raw sensors.

Choice: the state noise's ``velocity_m_s`` also applies, drawn independently, to the DVL water
track the autopilot's current estimator receives (a noisy velocity sensor is noisy through the
water as over ground); the 30 s low-pass of the estimator filters it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Optional, Union

from pyharness import params
from pyharness.checker import Checker
from pyharness.mission_files import model_file

ModelSource = Union[str, dict[str, Any], None]

WORLD_FIELDS = ("plant", "actuators", "sensors", "navigation")
PLANT_FIELDS = ("model", "scale", "thrust_gain")
ACTUATOR_FIELDS = ("rudder_rate_deg_s", "rudder_tau_s", "thrust_tau_s")
SENSOR_FIELDS = ("seed", "state_noise", "position_fix", "heading", "yaw_rate", "dvl")
STATE_NOISE_FIELDS = ("position_m", "heading_deg", "velocity_m_s", "yaw_rate_deg_s")
RAW_SENSOR_FIELDS = {"position_fix": ("sigma_m", "period_s", "dropout"),
                     "heading": ("sigma_deg", "bias_deg"),
                     "yaw_rate": ("sigma_deg_s",),
                     "dvl": ("sigma_m_s",)}
NAVIGATION_FIELDS = ("filter",)
FILTERS = ("none", "builtin")
SEED_MAX = 2 ** 64 - 1
THRUST_GAIN_MAX = 10.0
TAU_MAX = 60.0
"""s: a lag longer than this is not an actuator but a broken one (the legs last minutes)."""
RUDDER_RATE_MIN = 0.1
"""deg/s: a slower rudder cannot steer at all within a leg."""


@dataclass(frozen=True)
class World:
    """A validated world (units as in the file)."""

    plant_model: ModelSource = None          # None: the controller's model
    scale: dict[str, float] = field(default_factory=dict)
    thrust_gain: float = 1.0
    rudder_rate_deg_s: Optional[float] = None
    rudder_tau_s: float = 0.0
    thrust_tau_s: float = 0.0
    seed: int = 0
    state_noise: dict[str, float] = field(default_factory=dict)
    raw: dict[str, dict[str, float]] = field(default_factory=dict)
    navigation_filter: str = "none"
    given: bool = False                      # the mission named any world field
    controller_model: ModelSource = None     # the mission's (controller's) model

    @property
    def ideal(self) -> bool:
        """Plant = model, exact actuators and measurements."""
        same_plant = self.plant_model is None or self.plant_model == self.controller_model
        return (same_plant and all(f == 1.0 for f in self.scale.values()) and self.thrust_gain == 1.0
                and self.rudder_rate_deg_s is None and self.rudder_tau_s == 0.0
                and self.thrust_tau_s == 0.0 and not any(self.state_noise.values())
                and not self.raw)

    def describe(self) -> dict[str, Any]:
        """The ``world`` field of the result file."""
        plant_model = self.plant_model if not isinstance(self.plant_model, dict) else "inline"
        return {"plant": {"model": plant_model, "scale": dict(sorted(self.scale.items())),
                          "thrust_gain": self.thrust_gain},
                "actuators": {"rudder_rate_deg_s": self.rudder_rate_deg_s,
                              "rudder_tau_s": self.rudder_tau_s,
                              "thrust_tau_s": self.thrust_tau_s},
                "sensors": {"seed": self.seed,
                            "state_noise": {k: self.state_noise.get(k, 0.0)
                                            for k in STATE_NOISE_FIELDS},
                            **{k: dict(v) for k, v in self.raw.items()}},
                "navigation": {"filter": self.navigation_filter},
                "ideal": self.ideal}


# ---- checking -----------------------------------------------------------------------------------
def coefficient_names(source: ModelSource) -> list[str]:
    """Coefficients of a parameter file (every number at its top level: bounds and the
    informational keys excluded), in the file's order."""
    if isinstance(source, str):
        path = model_file(source)
        if path is None:
            raise params.ParameterError(source, "(file)", "no parameter file of that name "
                                        "or path")
        document = params.read_document(path)
    else:
        document = params.read_document(source)
    return [k for k, v in document.items()
            if k not in params.INFORMATIONAL_KEYS and k != "bounds"
            and isinstance(v, (int, float)) and not isinstance(v, bool)]


def check_world(checker: Checker, doc: Mapping[str, Any], mission_model: ModelSource) -> World:
    """The world fields of a mission document, checked with the mission's checker (so that a
    breach reads "FILE: FIELD: RULE" like every other mission error)."""
    given = any(key in doc for key in WORLD_FIELDS)
    plant_model: ModelSource = None
    scale: dict[str, float] = {}
    gain = 1.0
    if "plant" in doc:
        plant = checker.obj("plant", doc["plant"], PLANT_FIELDS)
        if "model" in plant:
            plant_model = checker.model(plant["model"], where="plant.model")
        if "scale" in plant:
            obj = checker.obj("plant.scale", plant["scale"], list(plant["scale"])
                              if isinstance(plant["scale"], Mapping) else ())
            try:
                known = coefficient_names(plant_model if plant_model is not None
                                          else mission_model)
            except ValueError as exc:
                raise checker.fail("plant.model", f"bad parameters: {exc}") from None
            for name, value in obj.items():
                where = f"plant.scale.{name}"
                if name not in known:
                    raise checker.fail(where, "unknown coefficient (the parameter file has: "
                                       f"{', '.join(known)})")
                factor = checker.number(where, value)
                if not factor > 0.0:
                    raise checker.fail(where, f"a scale factor must be > 0 (got {factor:g})")
                scale[name] = factor
        if "thrust_gain" in plant:
            gain = checker.number("plant.thrust_gain", plant["thrust_gain"])
            if not 0.0 < gain <= THRUST_GAIN_MAX:
                raise checker.fail("plant.thrust_gain", f"must be in (0, {THRUST_GAIN_MAX:g}] "
                                   f"(thrust the plant receives per newton commanded), got "
                                   f"{gain:g}")

    rate: Optional[float] = None
    taus = {"rudder_tau_s": 0.0, "thrust_tau_s": 0.0}
    if "actuators" in doc:
        act = checker.obj("actuators", doc["actuators"], ACTUATOR_FIELDS)
        if act.get("rudder_rate_deg_s") is not None:
            rate = checker.number("actuators.rudder_rate_deg_s", act["rudder_rate_deg_s"])
            if not rate >= RUDDER_RATE_MIN:
                raise checker.fail("actuators.rudder_rate_deg_s",
                                   f"must be >= {RUDDER_RATE_MIN:g} deg/s, or null for no limit "
                                   f"(got {rate:g}: a rudder that slow cannot steer)")
        for key in taus:
            if key in act:
                where = f"actuators.{key}"
                tau = checker.non_negative(where, act[key])
                if tau > TAU_MAX:
                    raise checker.fail(where, f"must be at most {TAU_MAX:g} s, got {tau:g}")
                taus[key] = tau

    seed = 0
    noise: dict[str, float] = {}
    raw: dict[str, dict[str, float]] = {}
    if "sensors" in doc:
        sensors = checker.obj("sensors", doc["sensors"], SENSOR_FIELDS)
        if "seed" in sensors:
            value = sensors["seed"]
            if isinstance(value, bool) or not isinstance(value, int):
                raise checker.fail("sensors.seed", f"must be an integer, not {value!r}")
            if not 0 <= value <= SEED_MAX:
                raise checker.fail("sensors.seed", f"must be in 0..2^64-1, got {value}")
            seed = int(value)
        if "state_noise" in sensors:
            obj = checker.obj("sensors.state_noise", sensors["state_noise"], STATE_NOISE_FIELDS)
            for key in STATE_NOISE_FIELDS:
                if key in obj:
                    noise[key] = checker.non_negative(f"sensors.state_noise.{key}", obj[key])
        for group, keys in RAW_SENSOR_FIELDS.items():
            if group not in sensors:
                continue
            obj = checker.obj(f"sensors.{group}", sensors[group], keys)
            values: dict[str, float] = {}
            for key in keys:
                if key not in obj:
                    continue
                where = f"sensors.{group}.{key}"
                if key == "bias_deg":
                    values[key] = checker.number(where, obj[key])
                elif key == "period_s":
                    values[key] = checker.positive(where, obj[key])
                elif key == "dropout":
                    p = checker.number(where, obj[key])
                    if not 0.0 <= p <= 1.0:
                        raise checker.fail(where, f"a dropout probability must be in [0, 1], "
                                           f"got {p:g}")
                    values[key] = p
                else:
                    values[key] = checker.non_negative(where, obj[key])
            raw[group] = values
        if "state_noise" in sensors and raw:
            raise checker.fail("sensors", "state_noise and the raw sensors "
                               f"({', '.join(raw)}) both: a mission models its measurement "
                               "error one way")
    nav_filter = "none"
    if "navigation" in doc:
        nav = checker.obj("navigation", doc["navigation"], NAVIGATION_FIELDS)
        if "filter" in nav:
            nav_filter = checker.choice("navigation.filter", nav["filter"], FILTERS)
    if nav_filter == "builtin" and not raw:
        raise checker.fail("navigation.filter", "\"builtin\" filters the raw sensors "
                           "(sensors.position_fix, heading, yaw_rate, dvl), and the mission has "
                           "none; with state noise the autopilot's filter, when "
                           "controller.navigation.enabled, smooths the noisy state")
    if raw and nav_filter != "builtin":
        raise checker.fail(f"sensors.{next(iter(raw))}", "raw sensors need navigation.filter "
                           "\"builtin\" (the autopilot's navigation filter fuses them)")
    return World(plant_model=plant_model, scale=scale, thrust_gain=gain,
                 rudder_rate_deg_s=rate, rudder_tau_s=taus["rudder_tau_s"],
                 thrust_tau_s=taus["thrust_tau_s"], seed=seed, state_noise=noise, raw=raw,
                 navigation_filter=nav_filter, given=given, controller_model=mission_model)
