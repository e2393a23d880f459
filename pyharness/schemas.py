"""JSON Schemas (draft 2020-12) of the file formats, generated from the harness's own rules.

The schemas are made here, from the same field lists, choices and limits the checkers use
(``pyharness.mission``, ``pyharness.world``, ``pyharness.campaign_file``, the C macros of
``pyharness.constants``), so that they cannot drift from the validation: the files in
``docs/schemas/`` (shipped inside the package as ``pyharness/schemas/``) are this module's
output, and ``tests/python/test_schemas.py`` checks that they still are, and that the schemas
and the harness give the same verdict on every valid and invalid example the tests hold.

=========================== ======================================================
``mission.schema.json``     a mission file (docs/MISSION_FORMAT.md), world fields included
``world.schema.json``       the world fields (docs/WORLD_AND_CAMPAIGN.md): plant, actuators,
                            sensors, navigation
``vehicle.schema.json``     a vehicle parameter file (data/c_auv4_surrogate.json), also an
                            inline ``model``
``result.schema.json``      a result file (one run), and a list of them
``campaign.schema.json``    a campaign file, its generator entries included (each
                            generator's parameters from
                            :func:`pyharness.campaign_generators.generators`)
=========================== ======================================================

What a JSON Schema cannot say, and only the harness checks (:data:`HARNESS_ONLY`): waypoint
times strictly increasing and waypoints farther apart than the acceptance radius; a key given
twice; NaN and infinities (not JSON, but Python's parser reads them); an integer written as
``3.0``; that a named model or mission file exists; the sizes of a library built with other
than the default ``AUVMPC_*_MAX``; ``uniform`` bounds in order; a campaign's missions with
distinct names; a current below the vehicle's top speed (a generated mission's parameters
can ask for more); and that raw sensors and ``navigation.filter: "builtin"`` go together (a
rule between two top-level fields).

The controller keys come from :data:`pyharness.fields.CONTROLLER` and their ranges from the C
validators themselves (:func:`_library_range`), for the schema and for the table of
docs/MISSION_FORMAT.md (:func:`controller_table`) alike. Regenerate after changing a rule or a
key: ``python -m pyharness.schemas docs/schemas docs/MISSION_FORMAT.md``.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

from pyharness import fields, mission, native, params, paths, settings, world
from pyharness.schema_blocks import (  # noqa: F401 (DRAFT, BASE_ID: the API)
    BASE_ID, DRAFT, NAMES, clean, current_schema, enum, file_name, head, initial_state_schema,
    integer, limits, model_coefficients, non_negative, number, positive, record, schema_id,
    vector)
from pyharness.schemas_campaign import campaign_schema

HARNESS_ONLY: dict[str, str] = {
    "times must be strictly increasing": "waypoint times in order",
    "consecutive waypoints must be farther apart": "waypoints apart by the radius",
    "field given twice": "a key given twice",
    "must be a finite": "NaN and infinities",
    "must be finite": "a value beyond the library's real type (AUVMPC_BIG)",
    "must be an integer, not a number": "an integer written as a float (3.0)",
    "unknown model": "the named model file exists",
    "fit the library (AUVMPC_WAYPOINTS_MAX)": "a build's own waypoint count",
    "(AUVMPC_N_MAX)": "a build's own horizon size",
    "(AUVMPC_KMAX_MAX)": "a build's own GMRES size",
    "lo must be <= hi": "uniform bounds in order",
    "two missions have the same name": "distinct mission names",
    "no mission file": "the mission file exists",
    "is not a mission file": "the mission file is one",
    "cannot read": "the mission file is readable",
    "raw sensors need navigation.filter": "raw sensors fly through the builtin filter",
    "\"builtin\" filters the raw sensors": "the builtin filter needs raw sensors",
    "bad parameters": "the plant's parameter file is valid",
    "must be below the vehicle's top speed": "a current the vehicle can make way against "
                                             "(pre-flight: the vehicle's top speed)",
    "hi - lo must be a finite number": "uniform bounds a double can span",
    "not valid Unicode": "no lone surrogate in a string (pyharness.json_files)",
    "levels deep": "nesting depth (pyharness.json_files)",
}
"""Harness rules (a part of their message) that no schema expresses, and what they check."""


def mission_schema() -> dict[str, Any]:
    lim = limits()
    controller = _controller_schema()
    waypoint = record("A waypoint and its scheduled arrival time",
                      {"x": number("m, north (NED)"), "y": number("m, east (NED)"),
                       "t": number("s, scheduled arrival time; the first waypoint's is the "
                                   "start time; strictly increasing")},
                      mission.WAYPOINT_FIELDS, mission.WAYPOINT_FIELDS)
    world_ref = {key: {"$ref": f"{file_name('world')}#/$defs/{key}"}
                 for key in world.WORLD_FIELDS}
    props = {
        "name": {"type": "string", "description": "identifier, used in reports",
                 "pattern": "\\S"},
        "description": {"type": "string", "description": "free text"},
        "acceptance_radius": positive(f"m, switch to the next waypoint inside this distance "
                                      f"(default {clean(lim['radius'])})"),
        "current": current_schema(),
        "initial_state": initial_state_schema(),
        "waypoints": {"type": "array", "description": f"the waypoints, at least 2, at most "
                      f"AUVMPC_WAYPOINTS_MAX ({lim['waypoints_max']} in a default build); "
                      "times strictly increasing, consecutive waypoints farther apart than the "
                      "acceptance radius", "items": waypoint, "minItems": 2,
                      "maxItems": int(lim["waypoints_max"])},
        "duration": positive("s simulated from the first waypoint's time (default: the last "
                             f"scheduled time plus {clean(mission.DURATION_MARGIN)} s)"),
        "model": model_schema("the controller's vehicle"),
        "controller": controller,
        **world_ref,
    }
    out = head("mission", "auvmpc mission file",
               "A mission for the auvmpc autopilot (docs/MISSION_FORMAT.md): waypoints with "
               "arrival times, current, vehicle, controller overrides and the simulated world "
               "(docs/WORLD_AND_CAMPAIGN.md).")
    out.update(record(out["description"], props, mission.TOP_LEVEL_FIELDS,
                      mission.TOP_LEVEL_REQUIRED))
    return out


_RANGES = {"must be > 0": {"exclusiveMinimum": "0"}, "must be >= 0": {"minimum": "0"},
           "must be in [low, high]": {"minimum": "low", "maximum": "high"},
           "must be in (low, high]": {"exclusiveMinimum": "low", "maximum": "high"},
           "must be in (low, high)": {"exclusiveMinimum": "low", "exclusiveMaximum": "high"}}
"""The C rules (``auvmpc_status_rule_text``) a range of the schema can state, as its keywords."""


def _library_range(row: fields.Setting) -> dict[str, Any]:
    """The range the library's validator gives the controller key of @p row, as schema
    keywords in the file's unit: learnt by offering it a value far below and far above (the
    double build, the default preset), so the schema states the C rule and not a copy."""
    lib = native.load("double")
    rules: dict[str, Any] = {}
    probes: tuple[float, float] = ((-2 ** 31, 2 ** 31 - 1) if row.kind == "integer"
                                   else (-1e30, 1e30))
    for probe in probes:
        flat = {row.key: [probe] * (row.size or 0) if row.kind == "vector" else probe}
        controller: dict[str, Any] = {}
        for key, value in flat.items():
            parent, _, child = key.rpartition(".")
            (controller.setdefault(parent, {}) if parent else controller)[child or key] = value
        refusal = lib.refusal("auvmpc_autopilot_settings_validate",
                              settings.build(lib, controller, "los", "default", 25.0))
        if refusal is None or refusal.field != row.field or refusal.template not in _RANGES:
            continue
        bounds = {"0": 0.0, "low": refusal.low / row.factor, "high": refusal.high / row.factor}
        rules.update({k: clean(bounds[v]) for k, v in _RANGES[refusal.template].items()})
    if row.kind == "integer":
        rules = {k: int(v) for k, v in rules.items()}
    return rules


def _setting_schema(row: fields.Setting) -> dict[str, Any]:
    """The schema of one controller key, from its row of the key table."""
    description = (f"{row.unit}, " if row.unit else "") + row.meaning + (
        f" ({row.member if row.member.count('.') else 'autopilot.' + row.member})"
        if row.member else "")
    if row.kind == "choice":
        return enum(description, row.choices)
    if row.kind == "boolean":
        return {"type": "boolean", "description": description}
    if row.kind == "object":
        children = {key: _setting_schema(fields.setting(f"{row.key}.{key}"))
                    for key in fields.keys(row.key)}
        return record(description, children, fields.keys(row.key))
    number = {"type": "integer" if row.kind == "integer" else "number", **_library_range(row)}
    if row.kind == "vector":
        return vector(description, row.size or 0, number)
    return {**number, "description": description}


def _controller_schema() -> dict[str, Any]:
    return record("overrides of controller settings; unknown keys are an error",
                  {key: _setting_schema(fields.setting(key)) for key in fields.keys()},
                  fields.keys())


def model_schema(what: str) -> dict[str, Any]:
    return {"description": f"{what}: the name of a parameter file shipped with the project "
            "or in $AUVMPC_DATA_DIR (c_auv4_surrogate), the path of a parameter file relative "
            "to this file, or an inline parameter object (vehicle.schema.json)",
            "anyOf": [{"type": "string", "minLength": 1},
                      {"$ref": file_name("vehicle")}]}


def world_schema() -> dict[str, Any]:
    coefficients, _ = model_coefficients()
    plant = record("The vehicle simulated, when it differs from the controller's model", {
        "model": model_schema("the plant's vehicle (default: the controller's model)"),
        "scale": {"type": "object", "description": "factor (> 0) by coefficient name, applied "
                  "to the plant only", "propertyNames": {"enum": coefficients},
                  "additionalProperties": positive("factor")},
        "thrust_gain": positive("thrust the plant receives per newton commanded",
                                maximum=clean(world.THRUST_GAIN_MAX)),
    }, world.PLANT_FIELDS)
    tau = non_negative("s, first-order lag; 0: none", maximum=clean(world.TAU_MAX))
    actuators = record("Actuator dynamics (default: ideal)", {
        "rudder_rate_deg_s": {"description": "deg/s, rate limit of each rudder; absent or "
                              "null: none", "anyOf": [
                                  {"type": "number", "minimum": world.RUDDER_RATE_MIN},
                                  {"type": "null"}]},
        "rudder_tau_s": {**tau, "description": "s, first-order lag of each rudder; 0: none"},
        "thrust_tau_s": {**tau, "description": "s, first-order lag of the thrust; 0: none"},
    }, world.ACTUATOR_FIELDS)
    sigma = "sigma >= 0"
    raw = {
        "position_fix": record("raw position fixes (USBL/GNSS-like)", {
            "sigma_m": non_negative(f"m per axis, {sigma}"),
            "period_s": positive("s between fixes"),
            "dropout": number("probability that a fix is lost", minimum=0, maximum=1)},
            world.RAW_SENSOR_FIELDS["position_fix"]),
        "heading": record("raw compass", {"sigma_deg": non_negative(f"deg, {sigma}"),
                                          "bias_deg": number("deg, constant bias")},
                          world.RAW_SENSOR_FIELDS["heading"]),
        "yaw_rate": record("raw gyro", {"sigma_deg_s": non_negative(f"deg/s, {sigma}")},
                           world.RAW_SENSOR_FIELDS["yaw_rate"]),
        "dvl": record("raw DVL velocity (bottom and water track)",
                      {"sigma_m_s": non_negative(f"m/s per axis, {sigma}")},
                      world.RAW_SENSOR_FIELDS["dvl"]),
    }
    noise = record("white Gaussian noise on the navigation state the autopilot receives", {
        "position_m": non_negative("m, x and y"),
        "heading_deg": non_negative("deg, psi"),
        "velocity_m_s": non_negative("m/s, u and v over ground (and the DVL water track)"),
        "yaw_rate_deg_s": non_negative("deg/s, r")}, world.STATE_NOISE_FIELDS)
    sensors = record(
        "Measurement error: state_noise, or the raw sensors (not both). Raw sensors need "
        "navigation.filter \"builtin\": the autopilot's own filter fuses them "
        "(auvmpc_autopilot_step_sensors)", {
            "seed": integer("seed of every random draw of the run", 0, world.SEED_MAX),
            "state_noise": noise, **raw}, world.SENSOR_FIELDS,
        **{"not": {"required": ["state_noise"],
                   "anyOf": [{"required": [key]} for key in world.RAW_SENSOR_FIELDS]}})
    navigation = record("Navigation", {
        "filter": enum("\"none\": the autopilot receives the (noisy) state; \"builtin\": the "
                       "raw sensors go through the autopilot's navigation filter", world.FILTERS)},
        world.NAVIGATION_FIELDS)
    out = head("world", "auvmpc simulated world",
               "The world fields of a mission file (docs/WORLD_AND_CAMPAIGN.md), all "
               "optional: a mission without them flies the ideal world.")
    defs = {"plant": plant, "actuators": actuators, "sensors": sensors,
            "navigation": navigation}
    out.update({"type": "object", "$defs": defs,
                "properties": {key: {"$ref": f"#/$defs/{key}"} for key in world.WORLD_FIELDS}})
    return out


def vehicle_schema() -> dict[str, Any]:
    coefficients, bounded = model_coefficients()
    pair = {"type": "array", "description": "[lo, hi]", "items": {"type": "number"},
            "minItems": 2, "maxItems": 2}
    bound_props: dict[str, Any] = {}
    for name in bounded:
        bound_props[name] = {**pair, "description": f"[lo, hi] of {name}, SI units"}
        bound_props[name + "_deg"] = {**pair, "description": f"[lo, hi] of {name}, degrees"}
    bounds = {"type": "object", "description": "input bounds; a _deg suffix means degrees",
              "properties": bound_props, "additionalProperties": False,
              "allOf": [{"oneOf": [{"required": [n]}, {"required": [n + "_deg"]}]}
                        for n in bounded]}
    props: dict[str, Any] = {key: {"description": "informational"}
                             for key in sorted(params.INFORMATIONAL_KEYS)}
    props["name"] = {"type": "string", "description": "informational: the vehicle's name"}
    props["about"] = {"type": "string", "description": "informational: where it comes from"}
    for name in coefficients:
        default = (f", optional (default {clean(params.OPTIONAL_COEFFICIENTS[name])})"
                   if name in params.OPTIONAL_COEFFICIENTS else "")
        props[name] = number(f"coefficient {name} of auvmpc_model_params, SI units "
                             f"(data/PARAMETERS.md){default}")
    props["bounds"] = bounds
    out = head("vehicle", "auvmpc vehicle parameter file",
               "Every coefficient of auvmpc_model_params (the cross-flow drag Y_vv, Y_rr, "
               "N_vv, N_rr and the lift Y_uv, Y_ur, N_uv, N_ur optional, default 0) and the "
               "input bounds "
               "(data/c_auv4_surrogate.json, data/PARAMETERS.md); ranges are the C "
               "library's (auvmpc_model_params_validate).")
    out.update({"type": "object", "properties": props, "additionalProperties": False,
                "required": [*(name for name in coefficients
                               if name not in params.OPTIONAL_COEFFICIENTS), "bounds"]})
    return out


def _preflight_schema() -> dict[str, Any]:
    """The feasibility table of :mod:`pyharness.preflight`, as ``mission`` keeps it."""
    nullable = {"type": ["number", "null"]}
    leg = {"type": "object", "description": "one leg, from waypoint start to end",
           "required": ["start", "end", "length_m", "time_s", "ground_m_s", "water_m_s",
                        "speed", "turn"], "properties": {
               "start": {"type": "integer", "minimum": 1, "description": "waypoint number"},
               "end": {"type": "integer", "minimum": 2, "description": "waypoint number"},
               "length_m": non_negative("m, between the waypoints"),
               "time_s": positive("s, scheduled for the leg"),
               "ground_m_s": non_negative("m/s, length / time"),
               "current_along_m_s": number("m/s, the current along the leg"),
               "current_cross_m_s": number("m/s, the current across the leg (to starboard)"),
               "water_m_s": non_negative("m/s, speed through the water that makes the ground "
                                         "speed on the leg"),
               "speed": enum("ok inside [floor, top speed], late above, early below",
                             ("ok", "late", "early")),
               "turn_deg": {**nullable, "description": "deg, course change at the start "
                            "waypoint (null: the first leg)"},
               "radius_m": {**nullable, "description": "m, full-rudder turning radius at the "
                            "arrival speed (null: first leg, or no steady turn)"},
               "allowed_m": {**nullable, "description": "m, acceptance radius / tan(turn / 2) "
                             "(null: first leg or a straight)"},
               "turn": {"enum": ["fits", "wide", None], "description": "radius <= allowed "
                        "(fits) or not (wide: overshoots the next leg); null: the first leg"}}}
    return {"type": "object", "description": "pre-flight feasibility table "
            "(pyharness.preflight): each leg against the vehicle's speed range and turning "
            "circle", "required": ["top_speed_m_s", "floor_speed_m_s", "legs", "warnings"],
            "properties": {
                "real": enum("real type of the library", ("double", "float")),
                "preset": enum("controller preset", mission.PRESETS),
                "top_speed_m_s": positive("m/s, steady surge speed at full thrust"),
                "floor_speed_m_s": non_negative("m/s, the scheduler's floor speed"),
                "full_thrust_n": number("N, F_T_max"),
                "acceptance_radius_m": positive("m"),
                "current_m_s": non_negative("m/s"),
                "current_direction_deg": number("deg, toward which the water flows"),
                "legs": {"type": "array", "items": leg, "description": "one per leg"},
                "warnings": {"type": "array", "items": {"type": "string"},
                             "description": "legs that cannot be made as scheduled"},
                "wide_turns": {"type": "array", "items": {"type": "integer"},
                               "description": "waypoints whose turn is wide"}}}


def result_schema() -> dict[str, Any]:
    nullable = {"type": ["number", "null"]}
    stat = {"type": "object", "additionalProperties": {"type": ["number", "null"]}}
    arrival = {"type": "object", "description": "one waypoint after the first",
               "required": ["wp", "scheduled", "actual", "lag"], "properties": {
                   "wp": {"type": "integer", "minimum": 2,
                          "description": "waypoint number (wp 1 is the start)"},
                   "scheduled": number("s, scheduled arrival time"),
                   "actual": {**nullable, "description": "s, time of switching to the next "
                              "waypoint (the last: of entering its circle); null if never"},
                   "lag": {**nullable, "description": "s, actual - scheduled; null if never"},
                   "missed": {"type": "boolean", "description": "passed without entering the "
                              "acceptance circle"}}}
    rng = {"type": ["array", "null"], "items": {"type": "number"}, "minItems": 2,
           "maxItems": 2}
    props = {
        "mission": {"type": "string", "description": "the mission's name"},
        "guidance": enum("guidance law flown", mission.GUIDANCE_LAWS),
        "preset": enum("controller preset flown", mission.PRESETS),
        "real": enum("real type of the library", ("double", "float")),
        "completed": {"type": "boolean",
                      "description": "the last waypoint was reached within duration"},
        "arrivals": {"type": "array", "description": "one entry per waypoint after the first",
                     "items": arrival},
        "lag": {**stat, "description": "s, over the reached waypoints: max_abs, rms, ...",
                "required": ["max_abs", "rms"]},
        "cross_track": {**stat, "description": "m, distance from the active leg: rms, max",
                        "required": ["rms", "max"]},
        "inputs": {"type": "object", "description": "range of the commanded inputs",
                   "required": ["within_bounds", "F_T", "delta2_deg", "delta4_deg"],
                   "properties": {
                       "within_bounds": {"type": "boolean",
                                         "description": "every command inside the bounds"},
                       "F_T": {**rng, "description": "N, [min, max] commanded"},
                       "delta2_deg": {**rng, "description": "deg, [min, max] commanded"},
                       "delta4_deg": {**rng, "description": "deg, [min, max] commanded"}}},
        "solver": {"type": "object", "description": "the NMPC's updates",
                   "required": ["updates", "time_us", "residual", "status"], "properties": {
                       "updates": {"type": "integer", "minimum": 0,
                                   "description": "number of updates"},
                       "time_us": {**stat, "description": "us, wall time of an update in the "
                                   "host process: median, p99, max"},
                       "residual": {"type": "object", "description": "optimality residual "
                                    "norm after each update: median, max"},
                       "status": {"type": "object", "description": "updates by status name",
                                  "additionalProperties": {"type": "integer", "minimum": 0}}}},
        "schedule": {"type": "object", "description": "arrival-time scheduler",
                     "required": ["updates", "infeasible"], "properties": {
                         "updates": {"type": "integer", "minimum": 0,
                                     "description": "plans made"},
                         "infeasible": {"type": "integer", "minimum": 0,
                                        "description": "plans whose schedule cannot be met"}}},
        "wall_s": non_negative("s, wall time of the run"),
        "rudder": {"type": "object", "description": "docs/WORLD_AND_CAMPAIGN.md", "properties": {
            "rate_rms_deg_s": {**nullable, "description": "deg/s, rms commanded rudder rate"},
            "straight_rms_deg": {**nullable, "description": "deg, rms rudder on straight legs"}}},
        "weave": {"type": "boolean", "description": "rudder.straight_rms_deg > 1 deg"},
        "heading_overshoot_deg": {"type": "object", "description": "deg, per turn of at least "
                                  "60 deg and the largest", "properties": {
                                      "max": number("deg, largest overshoot"),
                                      "per_turn": {"type": "array", "description": "each turn",
                                                   "items": {"type": "object"}}}},
        "world": {"type": "object", "description": "the world the run flew"},
        "preflight": _preflight_schema(),
    }
    one = {"type": "object", "description": "The result of one run (extra fields allowed)",
           "required": ["mission", "guidance", "preset", "real", "completed", "arrivals", "lag",
                        "cross_track", "inputs", "solver", "schedule", "wall_s"],
           "properties": props}
    out = head("result", "auvmpc mission result",
               "A result file of `pyharness mission --json` (docs/MISSION_FORMAT.md, "
               "docs/WORLD_AND_CAMPAIGN.md): one result object, or a list of them for "
               "several runs. Adding fields is allowed.")
    out.update({"$defs": {"run": one},
                "oneOf": [{"$ref": "#/$defs/run"},
                          {"type": "array", "items": {"$ref": "#/$defs/run"}, "minItems": 1}]})
    return out


DOC_BEGIN = "<!-- controller keys: generated by python -m pyharness.schemas, do not edit -->"
DOC_END = "<!-- end of the controller keys -->"


def _range_text(rules: dict[str, Any]) -> str:
    """A range of schema keywords as the format document writes it."""
    low = ("(" + str(rules["exclusiveMinimum"]) if "exclusiveMinimum" in rules
           else "[" + str(rules["minimum"]) if "minimum" in rules else "")
    high = (str(rules["maximum"]) + "]" if "maximum" in rules
            else str(rules["exclusiveMaximum"]) + ")" if "exclusiveMaximum" in rules else "")
    if low and high:
        return f"in {low}, {high}"
    if low:
        return ("> " if low[0] == "(" else ">= ") + low[1:]
    return ""


def controller_table() -> str:
    """The table of controller keys of docs/MISSION_FORMAT.md, from the key table and the
    library's ranges (the same as the schema's), between :data:`DOC_BEGIN` and :data:`DOC_END`."""
    lines = [DOC_BEGIN, "", "| controller key | kind | unit | rule (the library's) | C field | "
             "meaning |", "|---|---|---|---|---|---|"]
    for row in fields.CONTROLLER:
        kind = (f"{row.size} numbers" if row.kind == "vector" else
                " or ".join(f'"{c}"' for c in row.choices) if row.kind == "choice" else row.kind)
        rule = _range_text(_library_range(row)) if row.field and row.kind in (
            "number", "integer", "vector") else ""
        lines.append(f"| `{row.key}` | {kind} | {row.unit} | {rule} | "
                     f"{'`' + row.field + '`' if row.field else ''} | {row.meaning} |")
    return "\n".join([*lines, "", DOC_END])


def with_controller_table(document: str) -> str:
    """@p document (docs/MISSION_FORMAT.md) with its generated table replaced by today's."""
    head, _, rest = document.partition(DOC_BEGIN)
    _, _, tail = rest.partition(DOC_END)
    return head + controller_table() + tail


def build() -> dict[str, dict[str, Any]]:
    """Every schema by name (:data:`NAMES`)."""
    return {"mission": mission_schema(), "world": world_schema(), "vehicle": vehicle_schema(),
            "result": result_schema(), "campaign": campaign_schema()}


def text(schema: dict[str, Any]) -> str:
    """The file's content: indented JSON, one trailing newline."""
    return json.dumps(schema, indent=1) + "\n"


def load(name: str) -> dict[str, Any]:
    """The shipped schema @p name (``pyharness.paths.schema_dir()``)."""
    document: dict[str, Any] = json.loads((paths.schema_dir() / file_name(name)).read_text())
    return document


def registry() -> Any:
    """A ``referencing.Registry`` of every shipped schema (needs the jsonschema package)."""
    from referencing import Registry, Resource
    return Registry().with_resources(
        (schema_id(name), Resource.from_contents(load(name))) for name in NAMES)


def validator(name: str) -> Any:
    """A ``jsonschema.Draft202012Validator`` of schema @p name, references resolved."""
    import jsonschema
    return jsonschema.Draft202012Validator(load(name), registry=registry())


def main(argv: list[str]) -> int:
    """``python -m pyharness.schemas DIR [MISSION_FORMAT.md]``: writes every schema into DIR,
    and the controller keys' table into the format document when one is given."""
    if len(argv) not in (1, 2):
        print("usage: python -m pyharness.schemas DIR [MISSION_FORMAT.md]", file=sys.stderr)
        return 2
    if len(argv) == 2:
        doc = Path(argv[1])
        doc.write_text(with_controller_table(doc.read_text()))
    folder = Path(argv[0])
    folder.mkdir(parents=True, exist_ok=True)
    for name, schema in build().items():
        (folder / file_name(name)).write_text(text(schema))
    print(f"wrote {len(NAMES)} schemas into {folder}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
