"""Vehicle parameter files -> ``auvmpc_model_params`` -> an initialised ``auvmpc_model``.

A parameter file (see ``data/c_auv4_surrogate.json``) holds every coefficient of
``auvmpc_model_params`` at the top level and the input bounds as
``"bounds": {"F_T": [lo, hi], "delta2_deg": [lo, hi], "delta4_deg": [lo, hi]}``; a ``_deg`` suffix
means degrees, converted to the radians the struct takes. ``name``, ``about`` and ``checks``
are informational. The key names are read from the struct itself (``ffi.typeof``), so a field
added to the C header is required here without editing this module. Range checks are the C
library's (``auvmpc_model_params_validate``); this module only checks the file's shape.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import AbstractSet, Any, Union

from pyharness import paths
from pyharness.native import Native

ParamsSource = Union[str, Path, Mapping[str, Any], None]
"""A parameter file, an already parsed mapping, or None for the shipped vehicle."""

INFORMATIONAL_KEYS = frozenset({"name", "about", "checks"})
_BOUND_SUFFIXES = ("_min", "_max")
_DEGREES = "_deg"


class ParameterError(ValueError):
    """A parameter file has the wrong shape (unknown or missing keys, a non-number...)."""


def read_document(source: ParamsSource = None) -> dict[str, Any]:
    """The parsed parameter document of @p source, informational keys included."""
    if isinstance(source, Mapping):
        return dict(source)
    path = Path(source) if source is not None else paths.default_params_file()
    try:
        document = json.loads(path.read_text())
    except FileNotFoundError:
        hint = f" (set {paths.DATA_DIR_ENV} to the data directory)" if source is None else ""
        raise ParameterError(f"parameter file not found: {path}{hint}") from None
    except json.JSONDecodeError as error:
        raise ParameterError(f"{path} is not valid JSON: {error}") from None
    if not isinstance(document, dict):
        raise ParameterError(f"{path} must hold a JSON object")
    return document


def _field_names(native: Native) -> tuple[list[str], list[str]]:
    """(coefficients, bounded inputs) of ``auvmpc_model_params``: 'F_T' for F_T_min/F_T_max."""
    names = [name for name, _ in native.ffi.typeof("auvmpc_model_params").fields]
    bounded = [n[: -len(_BOUND_SUFFIXES[0])] for n in names if n.endswith(_BOUND_SUFFIXES[0])]
    coefficients = [n for n in names if not n.endswith(_BOUND_SUFFIXES)]
    return coefficients, bounded


def _number(where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(f"{where} must be a number, not {value!r}")
    return float(value)


def _check_keys(where: str, present: AbstractSet[str], required: AbstractSet[str],
                optional: AbstractSet[str]) -> None:
    missing, unknown = required - present, present - required - optional
    if missing or unknown:
        parts = [f"missing {sorted(missing)}" if missing else "",
                 f"unknown {sorted(unknown)}" if unknown else ""]
        raise ParameterError(f"{where}: " + ", ".join(p for p in parts if p) +
                             f"; expected {sorted(required)}")


def _bounds(document: Mapping[str, Any], bounded: list[str]) -> dict[str, float]:
    bounds = document["bounds"]
    if not isinstance(bounds, Mapping):
        raise ParameterError("'bounds' must be an object")
    keys = {key: (key.removesuffix(_DEGREES), key.endswith(_DEGREES)) for key in bounds}
    _check_keys("bounds (a _deg suffix means degrees)", {base for base, _ in keys.values()},
                set(bounded), set())
    if len(keys) != len(bounded):
        raise ParameterError(f"bounds: each of {bounded} must appear once")
    fields: dict[str, float] = {}
    for key, (base, in_degrees) in keys.items():
        pair = bounds[key]
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise ParameterError(f"bounds.{key} must be [lo, hi], not {pair!r}")
        lo, hi = (_number(f"bounds.{key}", v) for v in pair)
        scale = math.pi / 180.0 if in_degrees else 1.0
        fields[base + "_min"], fields[base + "_max"] = lo * scale, hi * scale
    return fields


def struct_fields(native: Native, source: ParamsSource = None) -> dict[str, float]:
    """Every field of ``auvmpc_model_params`` by name, in SI units (rudder bounds in rad)."""
    document = read_document(source)
    coefficients, bounded = _field_names(native)
    _check_keys("parameters", set(document), set(coefficients) | {"bounds"}, INFORMATIONAL_KEYS)
    fields = {name: _number(name, document[name]) for name in coefficients}
    fields.update(_bounds(document, bounded))
    return fields


def params_struct(native: Native, source: ParamsSource = None) -> Any:
    """A new ``auvmpc_model_params *`` filled from @p source (not yet validated by C)."""
    return native.ffi.new("auvmpc_model_params *", struct_fields(native, source))


def build_model(native: Native, source: ParamsSource = None) -> Any:
    """A new ``auvmpc_model *`` initialised by ``auvmpc_model_init``; raises ValidationError
    (an AuvmpcError) naming the field and rule if the C library rejects the parameters (e.g.
    "model.M must be positive definite")."""
    params = params_struct(native, source)
    native.validate("auvmpc_model_params_validate", params)
    model = native.ffi.new("auvmpc_model *")
    native.call("auvmpc_model_init", model, params)
    return model


def read_vehicle(native: Native, source: ParamsSource = None) -> Any:
    """The vehicle reader (model-demo's ``--params``): :func:`build_model`."""
    return build_model(native, source)
