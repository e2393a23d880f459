"""The checks a mission file is made of (docs/MISSION_FORMAT.md): the error every breach raises
("FILE: FIELD: RULE", one line), and :class:`Checker`, the
shape and kind checks (object, number, integer, string, choice, boolean, vector, model). The
lowest layer of the file checkers: :mod:`pyharness.world` and :mod:`pyharness.mission` build
their sections of it, and neither needs the other to do so.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Optional, Union

from pyharness import paths
from pyharness.json_files import Object as Object
from pyharness.json_files import FileRuleError, key_path, kind, number_text
from pyharness.json_files import object_pairs as object_pairs
from pyharness.mission_files import _is_name, _model_path, known_models, model_file

INT_MAX = 2 ** 31 - 1
"""The largest C int (an int32 platform's: every target of the library)."""


class MissionError(FileRuleError):
    """A mission file breaks a rule of docs/MISSION_FORMAT.md. ``str()`` is
    ``"<file>: <field>: <rule>"``; the parts are kept as attributes."""


def fmt(value: float) -> str:
    """A number in a message: as short as it is exact enough to recognise."""
    return f"{value:g}"


class Checker:
    """The shape and kind checks every section of a mission file is made of, each raising
    MissionError at the field's JSON path; the mission checker (:mod:`pyharness.mission`) and
    the world's (:mod:`pyharness.world`) are built of them, so their errors read alike."""

    def __init__(self, file: str, base_dir: Optional[Path] = None) -> None:
        self.file = file
        self.base_dir = (base_dir or Path.cwd()).resolve()
        """Folder that relative paths in the file (``model``) start from: the file's own."""

    def fail(self, where: str, rule: str) -> MissionError:
        return MissionError(self.file, where, rule)

    # -- shapes
    def obj(self, where: str, value: Any, known: Sequence[str],
            required: Sequence[str] = ()) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(where, f"must be an object, not {kind(value)}")
        for key in getattr(value, "duplicates", ()):
            raise self.fail(key_path(where, key), "field given twice")
        for key in value:
            if key not in known:
                raise self.fail(key_path(where, key),
                                f"unknown field (known: {', '.join(known)})")
        for key in required:
            if key not in value:
                raise self.fail(key_path(where, key), "missing required field")
        return value

    def number(self, where: str, value: Any) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.fail(where, f"must be a number, not {kind(value)}")
        try:
            number = float(value)
        except OverflowError:  # an integer beyond the largest double
            raise self.fail(where, f"must be a finite number, not {number_text(value)}") from None
        if not math.isfinite(number):
            raise self.fail(where, f"must be a finite number, not {value!r}")
        return number

    def positive(self, where: str, value: Any, what: str = "") -> float:
        number = self.number(where, value)
        if not number > 0.0:
            raise self.fail(where, f"{what or 'must be'} > 0 (got {fmt(number)})")
        return number

    def non_negative(self, where: str, value: Any) -> float:
        number = self.number(where, value)
        if number < 0.0:
            raise self.fail(where, f"must be >= 0 (got {fmt(number)})")
        return number

    def integer(self, where: str, value: Any) -> int:
        """A JSON integer that fits a C int (its range is the library's to judge)."""
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and not math.isfinite(value):
                raise self.fail(where, f"must be a finite integer, not {value!r}")
            raise self.fail(where, f"must be an integer, not {kind(value)}"
                            + (f" {value!r}" if isinstance(value, float) else ""))
        if not -INT_MAX - 1 <= value <= INT_MAX:
            raise self.fail(where, f"must fit a C int, got {number_text(value)}")
        return int(value)

    def string(self, where: str, value: Any) -> str:
        if not isinstance(value, str):
            raise self.fail(where, f"must be a string, not {kind(value)}")
        return value

    def choice(self, where: str, value: Any, choices: Sequence[str]) -> str:
        text = self.string(where, value)
        if text not in choices:
            raise self.fail(where, f"must be one of {', '.join(map(repr, choices))}, "
                            f"not {text!r}")
        return text

    def boolean(self, where: str, value: Any) -> bool:
        if not isinstance(value, bool):
            raise self.fail(where, f"must be true or false, not {kind(value)}")
        return value

    def vector(self, where: str, value: Any, size: int) -> list[float]:
        if not isinstance(value, (list, tuple)):
            raise self.fail(where, f"must be an array of {size} numbers, not {kind(value)}")
        if len(value) != size:
            raise self.fail(where, f"must hold {size} numbers, not {len(value)}")
        return [self.number(f"{where}[{i}]", v) for i, v in enumerate(value)]

    # -- sections

    def model(self, value: Any, where: str = "model") -> Union[str, dict[str, Any]]:
        """A shipped (or $AUVMPC_DATA_DIR) name is kept as given; a path to a parameter file
        becomes its absolute path, so the mission means the same file wherever it runs."""
        if isinstance(value, Mapping):
            return dict(value)
        name = self.string(where, value)
        stem = name[:-5] if name.endswith(".json") else name
        if _is_name(name) and model_file(name) is not None and stem in known_models():
            return name
        path = _model_path(name, self.base_dir)
        if path is not None:
            return str(path)
        known = ", ".join(known_models()) or "none"
        folders = ", ".join(str(d) for d in paths.data_dirs())
        raise self.fail(where, f"unknown model {name!r}: neither a parameter file at that path "
                        f"(relative to {self.base_dir}) nor a vehicle of that name in "
                        f"{folders} (known: {known})")
