"""A mission's ``auvmpc_autopilot_settings``: the preset's and guidance law's defaults with the
mission's ``controller`` overrides written in through the key table (:data:`pyharness.fields.
CONTROLLER`), and the library's own validators as the only judge of their ranges.

Both the mission checker (once per file, with the double library and the file's preset and
guidance, so that a bad value is refused when the file is loaded) and the runner (per run, with
the run's library) build and check the settings here, so a value means and is refused the same
in both.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Optional

from pyharness import constants, fields
from pyharness.checker import MissionError
from pyharness.native import Native, ValidationError


def member_owner(settings: Any, member: str) -> tuple[Any, str]:
    """The struct holding dotted @p member of @p settings, and the member's last name."""
    *groups, name = member.split(".")
    owner = settings
    for group in groups:
        owner = getattr(owner, group)
    return owner, name


def _write(settings: Any, row: fields.Setting, value: Any) -> None:
    owner, name = member_owner(settings, row.member)
    if row.kind == "vector":
        array = getattr(owner, name)
        for i, item in enumerate(value):
            array[i] = item * row.factor if row.factor != 1.0 else item
    elif row.kind == "boolean":
        setattr(owner, name, int(bool(value)))
    elif row.factor != 1.0:
        setattr(owner, name, value * row.factor)
    else:
        setattr(owner, name, value)


def _flat(controller: Mapping[str, Any]) -> dict[str, Any]:
    """{dotted key: value} of a checked controller object."""
    out: dict[str, Any] = {}
    for key, value in controller.items():
        if fields.setting(key).kind == "object":
            out.update({f"{key}.{k}": v for k, v in value.items()})
        else:
            out[key] = value
    return out


def build(native: Native, controller: Mapping[str, Any], guidance: str, preset: str,
          acceptance_radius: float, builtin_filter: bool = False, model: Any = None) -> Any:
    """The ``auvmpc_autopilot_settings *`` of @p preset and @p guidance for the vehicle
    @p model (an ``auvmpc_model *``: ``auvmpc_autopilot_settings_for_vehicle``; None: the plain
    preset, ``auvmpc_autopilot_settings_default``) with the checked @p controller overrides;
    @p builtin_filter turns the autopilot's navigation filter on (the run hands it the raw
    sensors)."""
    lib, ffi = native.lib, native.ffi
    settings = ffi.new("auvmpc_autopilot_settings *")
    preset_c = getattr(lib, constants.PRESET_CONSTANTS[preset])
    law_c = getattr(lib, constants.GUIDANCE_LAW_CONSTANTS[guidance])
    if model is None:
        native.call("auvmpc_autopilot_settings_default", preset_c, law_c, settings)
    else:
        native.call("auvmpc_autopilot_settings_for_vehicle", preset_c, law_c, model, settings)
    for key, value in _flat(controller).items():
        row = fields.setting(key)
        if row.kind == "choice" and row.member:
            owner, name = member_owner(settings, row.member)
            setattr(owner, name, getattr(lib, constants.SCHEDULE_DISTANCE_CONSTANTS[value]))
        elif row.member:
            _write(settings, row, value)
    if "lookahead" in controller and settings.schedule.path_lookahead > 0.0:
        settings.schedule.path_lookahead = controller["lookahead"]  # the LOS the plan assumes
    if "min_surge_speed" in controller and "turning_radius_max" not in controller:
        settings.turning_radius_max = 0.0  # a floor given by the mission is the floor flown
    if builtin_filter:
        settings.navigation.enabled = 1  # the raw sensors go to the autopilot's own filter
    settings.acceptance_radius = acceptance_radius
    return settings


def _value(controller: Mapping[str, Any], refusal_field: str, index: int) -> Optional[float]:
    """The file's value of the controller key whose C field is @p refusal_field."""
    flat = _flat(controller)
    for row in fields.CONTROLLER:
        if row.field == refusal_field and row.key in flat:
            value = flat[row.key]
            if isinstance(value, list):
                return float(value[index]) if 0 <= index < len(value) else None
            return float(value)
    return None


def check(native: Native, file: str, controller: Mapping[str, Any], settings: Any) -> None:
    """``auvmpc_autopilot_settings_validate`` on @p settings; a refusal of a key the mission
    set is a MissionError at that key ("FILE: controller.lookahead: must be > 0 (got 0; ...)"),
    one of a preset value the overrides made invalid a MissionError at "controller"."""
    try:
        native.validate("auvmpc_autopilot_settings_validate", settings)
    except ValidationError as exc:
        refusal = exc.refusal
        value = _value(controller, refusal.field, refusal.index)
        if value is None:
            raise MissionError(file, "controller", "settings rejected by the "
                               f"{native.real} library (auvmpc_autopilot_settings_validate: "
                               f"{refusal.status}): {exc.detail}") from None
        raise fields.refusal_error(file, refusal, value, native.real, "controller") from None
