"""Where the harness finds its C libraries, its data files and its schemas.

Two layouts, found without any setting:

*Installed* (``pip install .``, a wheel, an sdist or a git URL; scikit-build-core runs the CMake
build): the package carries everything inside itself, ``pyharness/_native/`` (the shared
libraries ``libauvmpc_py_<real>.so``, their cffi declarations ``auvmpc_cdef_<real>.h`` and
``auvmpc_constants_<real>.json``, both real types), ``pyharness/data/`` (a copy of the
checkout's ``data/`` made at build time) and ``pyharness/schemas/`` (of ``docs/schemas/``).

*Checkout* (the package imported from a source tree, by ``PYTHONPATH``, the tests or
``pip install -e .``): the libraries of the CMake build directory ``<repo>/build`` (built on
first use, see ``pyharness.native``), ``<repo>/data`` and ``<repo>/docs/schemas``.

Environment variables, both optional:

``AUVMPC_BUILD_DIR``
    a CMake build directory whose ``pyharness/`` holds the libraries; wins over both layouts.
``AUVMPC_DATA_DIR``
    more directories of parameter and mission files (``os.pathsep``-separated), searched
    before the shipped data: a vehicle of your own can be named like a shipped one, and the
    shipped missions and vehicles keep working.
"""

from __future__ import annotations

import os
from pathlib import Path

BUILD_DIR_ENV = "AUVMPC_BUILD_DIR"
DATA_DIR_ENV = "AUVMPC_DATA_DIR"

PACKAGE_DIR = Path(__file__).resolve().parent
REPO_ROOT = PACKAGE_DIR.parent
"""The checkout this package sits in (meaningful for a source tree or an editable install)."""
PACKAGED_NATIVE_DIR = PACKAGE_DIR / "_native"
PACKAGED_DATA_DIR = PACKAGE_DIR / "data"
PACKAGED_SCHEMA_DIR = PACKAGE_DIR / "schemas"

DEFAULT_PARAMS_FILE = "c_auv4_surrogate.json"


def _from_env(name: str) -> Path | None:
    value = os.environ.get(name, "").strip()
    return Path(value).expanduser().resolve() if value else None


def source_dir() -> Path | None:
    """The CMake source tree the libraries can be built from, or None if the package was
    installed away from a checkout."""
    return REPO_ROOT if (REPO_ROOT / "CMakeLists.txt").is_file() else None


def installed() -> bool:
    """The package carries its own libraries (a wheel, not a checkout)."""
    return source_dir() is None and PACKAGED_NATIVE_DIR.is_dir()


def build_dir() -> Path | None:
    """The CMake build directory the libraries come from: ``$AUVMPC_BUILD_DIR``, else
    ``<repo>/build`` in a checkout; None for an installed package (no build directory)."""
    env = _from_env(BUILD_DIR_ENV)
    if env is not None:
        return env
    return None if installed() else REPO_ROOT / "build"


def native_dir() -> Path:
    """The directory of ``libauvmpc_py_<real>``, ``auvmpc_cdef_<real>.h`` and
    ``auvmpc_constants_<real>.json``."""
    build = build_dir()
    return PACKAGED_NATIVE_DIR if build is None else build / "pyharness"


def shipped_data_dir() -> Path:
    """The project's own data: ``pyharness/data`` when installed, else ``<repo>/data``."""
    return PACKAGED_DATA_DIR if source_dir() is None and PACKAGED_DATA_DIR.is_dir() \
        else REPO_ROOT / "data"


def data_dirs() -> list[Path]:
    """Where a name (of a vehicle or a mission) is looked up, in order: the directories of
    ``$AUVMPC_DATA_DIR``, then the shipped data."""
    value = os.environ.get(DATA_DIR_ENV, "")
    extra = [Path(p).expanduser().resolve() for p in value.split(os.pathsep) if p.strip()]
    return [*extra, shipped_data_dir()]


def data_dir() -> Path:
    """The shipped data directory (``data/`` of the checkout or of the package)."""
    return shipped_data_dir()


def find_data_file(file_name: str) -> Path | None:
    """The first ``<dir>/<file_name>`` of :func:`data_dirs` that exists."""
    for directory in data_dirs():
        candidate = directory / file_name
        try:
            if candidate.is_file():
                return candidate
        except (OSError, ValueError):  # a name no file can have (too long, a NUL): none
            continue
    return None


def default_params_file() -> Path:
    """The shipped vehicle, C-AUV#4 surrogate (a file of that name in ``$AUVMPC_DATA_DIR``
    takes its place)."""
    return find_data_file(DEFAULT_PARAMS_FILE) or shipped_data_dir() / DEFAULT_PARAMS_FILE


def schema_dir() -> Path:
    """The JSON Schemas of the file formats: ``pyharness/schemas`` when installed, else
    ``<repo>/docs/schemas``."""
    return PACKAGED_SCHEMA_DIR if source_dir() is None and PACKAGED_SCHEMA_DIR.is_dir() \
        else REPO_ROOT / "docs" / "schemas"
