"""The public macros of the C library, one source for the whole harness.

cffi sees the declarations of the headers but not their ``#define`` constants (sizes such as
``AUVMPC_N_MAX``, limits such as ``AUVMPC_SCHEDULE_SPAN_MAX``, defaults such as
``AUVMPC_GUIDANCE_LOOKAHEAD_DEFAULT``). The build writes them, per real type, into
``<build>/pyharness/auvmpc_constants_<real>.json`` with a host program compiled exactly like the
harness's shared library (``tools/constants_json.c``, CMake target ``auvmpc_constants_<real>``),
so the values here are the ones the library was compiled with, sizes of
``auvmpc/build_config.h`` included. Keys are the C macro names::

    from pyharness import constants
    constants.load("float").integer("AUVMPC_KMAX_MAX")       # 8
    constants.load().real("AUVMPC_SCHEDULE_SPAN_MAX")        # 1e7 (double build)

Reals are the values of ``auvmpc_real`` (a float build's ``AUVMPC_GUIDANCE_MIN_SPEED_DEFAULT``
is 0.05 rounded to float). Preset values (weights, horizons, ...) are not macros: they come from
the library's ``*_settings_default`` functions, called through cffi where they are needed.

The files are built together with the shared libraries (``pyharness.native`` builds both on
first use in a checkout). The names below map the mission-file vocabulary to the C enum
constants, whose values come from the loaded library (``getattr(native.lib, name)``).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Union

from pyharness import native, paths

PRESET_CONSTANTS: dict[str, str] = {"default": "AUVMPC_PRESET_DEFAULT",
                                    "paper": "AUVMPC_PRESET_PAPER"}
"""Preset names (mission files, command line) and their auvmpc_preset constants."""
GUIDANCE_LAW_CONSTANTS: dict[str, str] = {"los": "AUVMPC_GUIDANCE_LOS",
                                          "pp": "AUVMPC_GUIDANCE_PURE_PURSUIT"}
"""Guidance law names and their auvmpc_guidance_law constants."""
SCHEDULE_DISTANCE_CONSTANTS: dict[str, str] = {"path": "AUVMPC_SCHEDULE_DISTANCE_PATH",
                                               "straight": "AUVMPC_SCHEDULE_DISTANCE_STRAIGHT"}
"""Schedule distance names and their auvmpc_schedule_distance constants."""

Value = Union[int, float]


@dataclass(frozen=True)
class Constants:
    """The macro values of one real type's build, read from its JSON file."""

    real_type: str  # "double" or "float"
    values: Mapping[str, Value]
    path: Path

    def __getitem__(self, name: str) -> Value:
        try:
            return self.values[name]
        except KeyError:
            raise KeyError(f"{name} is not among the constants of {self.path}") from None

    def integer(self, name: str) -> int:
        """An integer macro (a size, a bit)."""
        value = self[name]
        if not isinstance(value, int) or isinstance(value, bool):
            raise TypeError(f"{name} = {value!r} in {self.path} is not an integer")
        return value

    def real(self, name: str) -> float:
        """A macro of type auvmpc_real, as a Python float."""
        value = self[name]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f"{name} = {value!r} in {self.path} is not a number")
        return float(value)


def constants_file(directory: Path, real: str) -> Path:
    """``<directory>/auvmpc_constants_<real>.json`` (directory: ``paths.native_dir()``, that
    is ``<build>/pyharness`` or the installed ``pyharness/_native``)."""
    return directory / f"auvmpc_constants_{real}.json"


def _read(path: Path, real: str) -> Constants:
    document = json.loads(path.read_text(encoding="utf-8"))
    if not isinstance(document, dict) or document.get("real") != real:
        raise ValueError(f"{path} does not hold the constants of the {real} build")
    values: dict[str, Value] = {}
    for key, value in document.items():
        if key != "real":
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f"{path}: {key} is not a number ({value!r})")
            values[key] = value
    return Constants(real_type=real, values=values, path=path)


@lru_cache(maxsize=None)
def _load(real: str, directory: Path) -> Constants:
    path = constants_file(directory, real)
    if not path.is_file():
        native.build_libraries(directory)
    if not path.is_file():
        raise FileNotFoundError(f"{directory} holds no {path.name}")
    return _read(path, real)


def load(real: str = "double") -> Constants:
    """The constants of real type @p real ("double" or "float"), once per build dir."""
    if real not in ("double", "float"):
        raise ValueError(f"real type must be one of ('double', 'float'), not {real!r}")
    return _load(real, paths.native_dir())


__all__ = ["GUIDANCE_LAW_CONSTANTS", "PRESET_CONSTANTS", "SCHEDULE_DISTANCE_CONSTANTS",
           "Constants", "constants_file", "load"]
