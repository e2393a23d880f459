"""Building blocks of the JSON Schemas of :mod:`pyharness.schemas` (shared by the file
formats' schemas there and the campaign's in :mod:`pyharness.schemas_campaign`): typed fields,
records (objects with exactly the checker's fields), the current and the initial state."""

from __future__ import annotations

from typing import Any

from pyharness import constants, mission, native, params

DRAFT = "https://json-schema.org/draft/2020-12/schema"
BASE_ID = "https://auvmpc.example/schemas/"
"""Where the schemas say they live ($id). A name, not a download address: validators resolve
the references between the files by it (load them all, see :func:`registry`)."""
NAMES = ("mission", "world", "vehicle", "result", "campaign")


def file_name(name: str) -> str:
    return f"{name}.schema.json"


def schema_id(name: str) -> str:
    return BASE_ID + file_name(name)


# ---- building blocks ---------------------------------------------------------------------------
def number(description: str, **rules: Any) -> dict[str, Any]:
    return {"type": "number", "description": description, **rules}


def positive(description: str, **rules: Any) -> dict[str, Any]:
    return number(description, exclusiveMinimum=0, **rules)


def non_negative(description: str, **rules: Any) -> dict[str, Any]:
    return number(description, minimum=0, **rules)


def integer(description: str, lo: int, hi: int) -> dict[str, Any]:
    return {"type": "integer", "description": description, "minimum": lo, "maximum": hi}


def enum(description: str, choices: Any) -> dict[str, Any]:
    return {"type": "string", "description": description, "enum": list(choices)}


def vector(description: str, size: int, item: dict[str, Any]) -> dict[str, Any]:
    return {"type": "array", "description": description, "items": item, "minItems": size,
            "maxItems": size}


def record(description: str, properties: dict[str, Any], order: Any,
           required: Any = (), **extra: Any) -> dict[str, Any]:
    """An object with exactly the fields @p order (the checker's own list), all described."""
    missing = [key for key in order if key not in properties]
    unknown = [key for key in properties if key not in order]
    if missing or unknown:
        raise AssertionError(f"schema and checker disagree on fields: {missing} {unknown}")
    out: dict[str, Any] = {"type": "object", "description": description,
                           "properties": {key: properties[key] for key in order},
                           "additionalProperties": False}
    if required:
        out["required"] = list(required)
    out.update(extra)
    return out


def head(name: str, title: str, description: str) -> dict[str, Any]:
    return {"$schema": DRAFT, "$id": schema_id(name), "title": title,
            "description": description}


def limits() -> dict[str, float]:
    c = constants.load("double")
    return {"waypoints_max": c.integer("AUVMPC_WAYPOINTS_MAX"),
            "radius": c.real("AUVMPC_GUIDANCE_ACCEPTANCE_RADIUS_DEFAULT")}


def model_coefficients() -> tuple[list[str], list[str]]:
    """(coefficients, bounded inputs) of auvmpc_model_params, read from the C struct."""
    return params._field_names(native.load("double"))


def clean(value: float) -> Any:
    return int(value) if float(value).is_integer() else value



def current_schema(partial: bool = False) -> dict[str, Any]:
    props = {"speed": non_negative("m/s, speed of the irrotational constant current"),
             "direction_deg": number("deg, direction the water flows toward, NED, from north "
                                     "clockwise")}
    return record("Ocean current (default: none)" + (", any of its fields" if partial else ""),
                  props, mission.CURRENT_FIELDS, () if partial else mission.CURRENT_FIELDS)


def initial_state_schema() -> dict[str, Any]:
    props = {"x": number("m, north"), "y": number("m, east"),
             "psi_deg": number("deg, heading"), "u": number("m/s, surge speed"),
             "v": number("m/s, sway speed"), "r": number("rad/s, yaw rate")}
    return record("Initial state; a missing component takes the default: at the first "
                  "waypoint, heading to the second, at rest", props,
                  mission.INITIAL_STATE_FIELDS)
