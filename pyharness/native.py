"""Loading the CMake-built shared libraries with cffi in ABI mode, one per real type.

The tests must exercise the very binaries CMake built with the project's warning flags, so
nothing is compiled here: the declarations come from ``auvmpc_cdef_<real>.h`` (the public
headers run through the C preprocessor by the build) and the code from
``libauvmpc_py_<real>.so``. Both real types live side by side in one process, each with its own
``cffi.FFI`` (``auvmpc_real`` differs) and opened with ``RTLD_LOCAL`` so that the identically
named symbols of the two libraries never resolve to each other.

An installed package (``pip install .``, a wheel) carries the files of both real types in
``pyharness/_native/``. In a checkout (or ``pip install -e .``) they come from the CMake build
``<repo>/build``, and if they are missing the first ``load`` configures and builds them with
CMake; see ``pyharness.paths`` for the directories and ``AUVMPC_BUILD_DIR``. Files that exist
are used as they are, never rebuilt (concurrent test processes share them): after changing the
C code, rebuild with ``cmake --build build`` (or ``bash scripts/test.sh``).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections.abc import Collection, Iterable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import cffi
import numpy as np

from pyharness import paths

REAL_TYPES: tuple[str, ...] = ("double", "float")
_NP_DTYPES: dict[str, type[np.floating[Any]]] = {"double": np.float64, "float": np.float32}
_LIBRARY_NAMES = ("lib{stem}.so", "lib{stem}.dylib", "{stem}.dll")


class AuvmpcError(RuntimeError):
    """A library call returned a status other than ``AUVMPC_STATUS_OK``."""

    def __init__(self, status_code: int, status_name: str, function: str) -> None:
        super().__init__(f"{function} returned {status_name} ({status_code})")
        self.status_code = status_code
        self.status_name = status_name
        self.function = function


@dataclass(frozen=True)
class Refusal:
    """What a validate function refused (``auvmpc_status_detail``): the status name, the field
    ("cgmres.horizon_steps"), the rule's text with its bounds filled in ("must be in [1, 32]"),
    the array element (or -1), the bounds, the status code and the rule's text before the
    bounds are filled in ("must be in [low, high]", for a caller that states them in its own
    unit)."""

    status: str
    field: str
    rule: str
    index: int
    low: float
    high: float
    code: int
    template: str

    def __str__(self) -> str:
        where = f"{self.field}[{self.index}]" if self.index >= 0 else self.field
        return f"{where} {self.rule} ({self.status})"


class ValidationError(AuvmpcError):
    """A validate function refused its argument; ``detail`` names the field and the rule, e.g.
    "cgmres.horizon_steps must be in [1, 32] (got 40)" (the library's own names and texts,
    ``auvmpc_status_field_name`` and ``auvmpc_status_rule_text``), ``refusal`` holds the same
    as data."""

    def __init__(self, function: str, refusal: Refusal, detail: str) -> None:
        super().__init__(refusal.code, refusal.status, function)
        self.args = (f"{function} returned {refusal.status} ({refusal.code})"
                     + (f": {detail}" if detail else ""),)
        self.detail = detail
        self.refusal = refusal


def _number(value: float) -> str:
    return f"{value:.10g}"


def _member(struct: Any, path: str, index: int) -> Any:
    """The value at the dotted @p path inside @p struct (element @p index of an array), or None
    when the path names no member (a derived quantity such as "model.M")."""
    value = struct
    try:
        for name in path.split("."):
            value = getattr(value, name)
        if index >= 0:
            value = value[index]
        return float(value)
    except (AttributeError, IndexError, TypeError, ValueError):
        return None


# Field-name prefix -> member of the struct validated (auvmpc_autopilot_settings holds one
# settings struct per module; the other validate functions take the module's own struct).
_PARTS = {"cgmres": "solver", "guidance": "guidance", "schedule": "schedule",
          "estimator": "estimator"}


@dataclass(frozen=True)
class Native:
    """One loaded real type: its ``ffi``, its ``lib`` and the numpy view of ``auvmpc_real``.

    This is the only place that moves numbers between numpy and C buffers.
    """

    real: str
    ffi: cffi.FFI
    lib: Any
    path: Path

    @property
    def np_dtype(self) -> type[np.floating]:
        """numpy scalar type of ``auvmpc_real``."""
        return _NP_DTYPES[self.real]

    @property
    def eps(self) -> float:
        """Machine epsilon of ``auvmpc_real`` (tolerances of the tests derive from it)."""
        return float(np.finfo(self.np_dtype).eps)

    # ---- buffers --------------------------------------------------------------------------
    def reals(self, values: Iterable[float] | np.ndarray | float, count: int | None = None) -> Any:
        """A new ``auvmpc_real[]`` holding @p values (flattened, row-major), checked to hold
        exactly @p count numbers when given, so a wrong shape fails here and not in C."""
        array = np.ascontiguousarray(np.asarray(values, dtype=self.np_dtype).ravel())
        if count is not None and array.size != count:
            raise ValueError(f"expected {count} values, got {array.size}")
        buffer = self.ffi.new("auvmpc_real[]", max(array.size, 1))
        self.ffi.memmove(buffer, array, array.nbytes)
        return buffer

    def empty(self, count: int) -> Any:
        """A zeroed ``auvmpc_real[count]`` for a function to write into."""
        return self.ffi.new("auvmpc_real[]", count)

    def to_numpy(self, buffer: Any, shape: int | tuple[int, ...] | None = None) -> np.ndarray:
        """A numpy copy (dtype ``np_dtype``) of a C array of ``auvmpc_real``."""
        array = np.frombuffer(self.ffi.buffer(buffer), dtype=self.np_dtype).copy()
        return array if shape is None else array.reshape(shape)

    # ---- calls ----------------------------------------------------------------------------
    def status_name(self, status: int) -> str:
        """The library's own name of a status code ("ok", "non_finite", ...)."""
        return self.ffi.string(self.lib.auvmpc_status_name(status)).decode("ascii")

    def status(self, function: str, *args: Any) -> int:
        """Calls ``lib.<function>(*args)`` and returns its raw status (tests of bad input)."""
        return int(getattr(self.lib, function)(*args))

    def detail_text(self, detail: Any, struct: Any = None) -> str:
        """ "field rule (got value)" of an ``auvmpc_status_detail``, the value read from
        @p struct (the validated struct) when the field is one of its members; "" when the
        detail names no field."""
        field = int(detail.field)
        if field == 0:
            return ""
        name = self.ffi.string(self.lib.auvmpc_status_field_name(field)).decode("ascii")
        rule = self.ffi.string(self.lib.auvmpc_status_rule_text(int(detail.rule))).decode("ascii")
        rule = rule.replace("low", _number(float(detail.low))).replace(
            "high", _number(float(detail.high)))
        index = int(detail.index)
        if index >= 0 and ".waypoints." in name:  # guidance.waypoints[3].t
            label = name.replace(".waypoints.", f".waypoints[{index}].", 1)
        else:
            label = f"{name}[{index}]" if index >= 0 else name
        text = f"{label} {rule}"
        if struct is not None:
            module, _, member = name.partition(".")
            value = _member(struct, member, index)
            if value is None and module in _PARTS:
                value = _member(struct, f"{_PARTS[module]}.{member}", index)
            if value is None and member.startswith("waypoints.") and index >= 0:
                value = _member(struct[index], member.rpartition(".")[2], -1)
            if value is not None:
                text += f" (got {_number(value)})"
        return text

    def refusal(self, function: str, *args: Any) -> Refusal | None:
        """Calls the validate function ``lib.<function>(*args, detail)``: None if it accepts,
        else the first field it refused (declaration order) and why."""
        refusal, _ = self._validate(function, args)
        return refusal

    def validate(self, function: str, *args: Any) -> None:
        """Calls the validate function ``lib.<function>(*args, detail)``; raises
        ValidationError naming the refused field and rule unless it returns OK. The first
        argument is the struct validated (its value goes into the message)."""
        refusal, text = self._validate(function, args)
        if refusal is not None:
            raise ValidationError(function, refusal, text)

    def _validate(self, function: str, args: tuple[Any, ...]) -> tuple[Refusal | None, str]:
        ffi, lib = self.ffi, self.lib
        detail = ffi.new("auvmpc_status_detail *")
        status = self.status(function, *args, detail)
        if status == lib.AUVMPC_STATUS_OK:
            return None, ""
        low, high = float(detail.low), float(detail.high)
        rule = ffi.string(lib.auvmpc_status_rule_text(int(detail.rule))).decode("ascii")
        refusal = Refusal(status=self.status_name(status),
                          field=ffi.string(lib.auvmpc_status_field_name(int(detail.field)))
                          .decode("ascii"),
                          rule=rule.replace("low", _number(low)).replace("high", _number(high)),
                          index=int(detail.index), low=low, high=high, code=int(status),
                          template=rule)
        struct = (args[0] if args and isinstance(args[0], ffi.CData)
                  and ffi.typeof(args[0]).kind in ("pointer", "array") else None)
        return refusal, self.detail_text(detail, struct)

    def call(self, function: str, *args: Any, accept: Collection[int] = ()) -> int:
        """Calls ``lib.<function>(*args)``; raises AuvmpcError unless it returns OK or a code
        in @p accept (for informative statuses such as "saturated"). Returns the status."""
        status = self.status(function, *args)
        if status != self.lib.AUVMPC_STATUS_OK and status not in accept:
            raise AuvmpcError(status, self.status_name(status), function)
        return status


def _find_library(directory: Path, real: str) -> Path | None:
    for pattern in _LIBRARY_NAMES:
        candidate = directory / pattern.format(stem=f"auvmpc_py_{real}")
        if candidate.is_file():
            return candidate
    return None


def _artifacts(directory: Path, real: str) -> tuple[Path | None, Path]:
    return _find_library(directory, real), directory / f"auvmpc_cdef_{real}.h"


def _run(command: list[str]) -> None:
    """Runs a build step with its output on stderr, keeping stdout for the caller's results."""
    print("pyharness:", " ".join(command), file=sys.stderr, flush=True)
    try:
        sink = sys.stderr.fileno()
    except (AttributeError, OSError, ValueError):  # a captured stderr has no descriptor
        sink = None
    subprocess.run(command, check=True, stdout=sink)


def build_libraries(directory: Path) -> None:
    """Configures the build directory of @p directory (``<build>/pyharness``) from the
    checkout and builds the harness libraries of both real types (only their targets, so this
    is quick and touches nothing else)."""
    build = paths.build_dir()
    source = paths.source_dir()
    cmake = shutil.which("cmake")
    if build is None or source is None or cmake is None or directory != build / "pyharness":
        why = ("cmake not found" if cmake is None else
               "the package is neither installed with its libraries nor in a checkout")
        raise FileNotFoundError(
            f"no auvmpc harness libraries in {directory} and no way to build them ({why}); "
            f"reinstall the package (pip install .), or build the project with CMake and set "
            f"{paths.BUILD_DIR_ENV} to its build dir")
    _run([cmake, "-S", str(source), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release"])
    targets = [arg for real in REAL_TYPES for arg in ("--target", f"auvmpc_py_{real}")]
    _run([cmake, "--build", str(build), *targets])


def _ensure_built(directory: Path, real: str) -> tuple[Path, Path]:
    library, cdef = _artifacts(directory, real)
    if library is None or not cdef.is_file():
        build_libraries(directory)
        library, cdef = _artifacts(directory, real)
    if library is None or not cdef.is_file():
        raise FileNotFoundError(f"{directory} holds no auvmpc_py_{real} library")
    return library, cdef


@lru_cache(maxsize=None)
def _load(real: str, directory: Path) -> Native:
    library, cdef = _ensure_built(directory, real)
    ffi = cffi.FFI()
    ffi.cdef(cdef.read_text())
    lib = ffi.dlopen(str(library), ffi.RTLD_NOW | ffi.RTLD_LOCAL)
    return Native(real=real, ffi=ffi, lib=lib, path=library)


def load(real: str = "double") -> Native:
    """The library of real type @p real ("double" or "float"), loaded once per directory
    (``pyharness.paths.native_dir()``)."""
    if real not in REAL_TYPES:
        raise ValueError(f"real type must be one of {REAL_TYPES}, not {real!r}")
    return _load(real, paths.native_dir())
