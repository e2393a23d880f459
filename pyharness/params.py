"""Vehicle parameter files -> ``auvmpc_model_params`` -> an initialised ``auvmpc_model``.

A parameter file (see ``data/c_auv4_surrogate.json``) holds every coefficient of
``auvmpc_model_params`` at the top level and the input bounds as
``"bounds": {"F_T": [lo, hi], "delta2_deg": [lo, hi], "delta4_deg": [lo, hi]}``; a ``_deg`` suffix
means degrees, converted to the radians the struct takes. ``name``, ``about`` and ``checks``
are informational. The key names are read from the struct itself (``ffi.typeof``), so a field
added to the C header is required here without editing this module, except the few of
:data:`OPTIONAL_COEFFICIENTS`, which a file may leave out. Range checks are the C library's
(``auvmpc_model_params_validate``); this module only checks the file's shape.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import AbstractSet, Any, Union

from pyharness import json_files, paths
from pyharness.json_files import FileRuleError, key_path, kind, number_text
from pyharness.native import AuvmpcError, Native, ValidationError

ParamsSource = Union[str, Path, Mapping[str, Any], None]
"""A parameter file, an already parsed mapping, or None for the shipped vehicle."""

INFORMATIONAL_KEYS = frozenset({"name", "about", "checks"})
OPTIONAL_COEFFICIENTS = {"Y_vv": 0.0, "Y_rr": 0.0, "N_vv": 0.0, "N_rr": 0.0,
                         "Y_uv": 0.0, "Y_ur": 0.0, "N_uv": 0.0, "N_ur": 0.0}
"""Coefficients a parameter file may leave out, and their value then: the cross-flow drag and
the speed-proportional lift (issue 22), which a vehicle without them (the C-AUV#4 surrogate)
does not have to spell out; 0 is the model without the terms, bit for bit."""
_BOUND_SUFFIXES = ("_min", "_max")
_DEGREES = "_deg"


class ParameterError(FileRuleError):
    """A parameter file has the wrong shape (unknown or missing keys, a non-number...), or the
    library refuses its numbers (:func:`read_vehicle`). ``str()`` is ``"FILE: FIELD: RULE"``
    (one line), FILE :data:`INLINE` for a vehicle given as an object; the parts are kept as
    attributes."""

    def in_mission(self, where: str) -> tuple[str, str]:
        """(field, rule) of this error in a mission whose @p where ("model", "plant.model")
        gives the vehicle: an inline vehicle's field is inside @p where, a file's is its own."""
        if self.file == INLINE:
            return f"{where}.{self.field}", self.rule
        return where, f"bad parameters: {self}"


INLINE = "(inline)"
"""The FILE of a ParameterError about a vehicle given as an object, not a file."""


def _label(source: ParamsSource) -> str:
    if isinstance(source, Mapping):
        return INLINE
    return str(source if source is not None else paths.default_params_file())


def read_document(source: ParamsSource = None) -> dict[str, Any]:
    """The parsed parameter document of @p source, informational keys included."""
    if isinstance(source, Mapping):
        return dict(source)
    path = Path(source) if source is not None else paths.default_params_file()
    try:
        document = json_files.read(path)
    except FileNotFoundError:
        hint = f" (set {paths.DATA_DIR_ENV} to the data directory)" if source is None else ""
        raise ParameterError(str(path), "(file)", f"parameter file not found{hint}") from None
    except json_files.Unreadable as error:
        raise ParameterError(str(path), error.field, error.rule) from None
    if not isinstance(document, dict):
        raise ParameterError(str(path), "(top level)",
                             f"must be a JSON object, not {kind(document)}")
    return document


def _field_names(native: Native) -> tuple[list[str], list[str]]:
    """(coefficients, bounded inputs) of ``auvmpc_model_params``: 'F_T' for F_T_min/F_T_max."""
    names = [name for name, _ in native.ffi.typeof("auvmpc_model_params").fields]
    bounded = [n[: -len(_BOUND_SUFFIXES[0])] for n in names if n.endswith(_BOUND_SUFFIXES[0])]
    coefficients = [n for n in names if not n.endswith(_BOUND_SUFFIXES)]
    return coefficients, bounded


def _number(file: str, where: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ParameterError(file, where, f"must be a number, not {kind(value)}")
    try:
        return float(value)
    except OverflowError:  # an integer beyond the largest double
        raise ParameterError(file, where, f"must be a finite number, not "
                             f"{number_text(value)}") from None


def _check_keys(file: str, prefix: str, present: Sequence[str], required: AbstractSet[str],
                optional: AbstractSet[str]) -> None:
    """The first unknown key of @p present (in its order), else the first missing one."""
    for key in present:
        if key not in required and key not in optional:
            raise ParameterError(file, key_path(prefix, key), "unknown field (known: "
                                 f"{', '.join(sorted(required | optional))})")
    missing = sorted(required - set(present))
    if missing:
        also = f" (also missing: {', '.join(missing[1:])})" if missing[1:] else ""
        raise ParameterError(file, key_path(prefix, missing[0]), f"missing required field{also}")


def _bounds(file: str, document: Mapping[str, Any], bounded: list[str]) -> dict[str, float]:
    bounds = document["bounds"]
    if not isinstance(bounds, Mapping):
        raise ParameterError(file, "bounds", f"must be an object, not {kind(bounds)}")
    known = {*bounded, *(name + _DEGREES for name in bounded)}
    _check_keys(file, "bounds", list(bounds), set(), known)
    for name in bounded:  # each input once: in its unit or in degrees
        given = [key for key in (name, name + _DEGREES) if key in bounds]
        if len(given) != 1:
            rule = ("missing required field (give it in SI units or with _deg in degrees)"
                    if not given else f"given twice, as {given[0]} and {given[1]}")
            raise ParameterError(file, f"bounds.{name}", rule)
    fields: dict[str, float] = {}
    for key, pair in bounds.items():
        base, in_degrees = key.removesuffix(_DEGREES), key.endswith(_DEGREES)
        where = f"bounds.{key}"
        if not isinstance(pair, (list, tuple)) or len(pair) != 2:
            raise ParameterError(file, where, f"must be [lo, hi], not {kind(pair)}"
                                 + (f" of {len(pair)}" if isinstance(pair, list) else ""))
        lo, hi = (_number(file, f"{where}[{i}]", v) for i, v in enumerate(pair))
        scale = math.pi / 180.0 if in_degrees else 1.0
        fields[base + "_min"], fields[base + "_max"] = lo * scale, hi * scale
    return fields


def struct_fields(native: Native, source: ParamsSource = None) -> dict[str, float]:
    """Every field of ``auvmpc_model_params`` by name, in SI units (rudder bounds in rad)."""
    document = read_document(source)
    file = _label(source)
    coefficients, bounded = _field_names(native)
    optional = set(OPTIONAL_COEFFICIENTS)
    _check_keys(file, "", list(document), (set(coefficients) - optional) | {"bounds"},
                INFORMATIONAL_KEYS | optional)
    fields = {name: _number(file, name, document[name]) if name in document
              else OPTIONAL_COEFFICIENTS[name] for name in coefficients}
    fields.update(_bounds(file, document, bounded))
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
    """The vehicle reader (model-demo's ``--params``): :func:`build_model`, with the library's
    refusal of a number a ParameterError too, at the file's key ("m", "bounds.F_T")."""
    try:
        return build_model(native, source)
    except ValidationError as error:
        refusal = error.refusal
        member = refusal.field.removeprefix("model.")
        base = member.removesuffix("_min").removesuffix("_max")
        field = f"bounds.{base}" if base != member else (member or "(parameters)")
        rule = error.detail.removeprefix(refusal.field).strip() or refusal.rule
        raise ParameterError(_label(source), field, f"{rule} ({refusal.field} of the "
                             f"{native.real} library)") from None
    except AuvmpcError as error:
        raise ParameterError(_label(source), "(parameters)", f"rejected by the {native.real} "
                             f"library ({error.function}: {error.status_name})") from None
