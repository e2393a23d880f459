"""The package's version: the CMake project's (``project(auvmpc VERSION ...)``), which is also
what scikit-build-core writes into an installed package's metadata."""

from __future__ import annotations

import re
from pathlib import Path


def _version() -> str:
    cmake = Path(__file__).resolve().parent.parent / "CMakeLists.txt"
    if cmake.is_file():  # a checkout: its own CMakeLists.txt, not some installed copy's metadata
        match = re.search(r"project\(auvmpc VERSION ([0-9.]+)", cmake.read_text())
        if match:
            return match.group(1)
    try:
        from importlib.metadata import version
        return version("pyharness")
    except Exception:  # noqa: BLE001  (no metadata: a bare copy of the sources)
        return "unknown"


__version__ = _version()
