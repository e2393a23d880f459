"""Where the harness finds the repository, its data and the CMake build.

The defaults follow the repository layout (the package lives in ``<repo>/pyharness``), which is
right for a checkout and for ``pip install -e``. A non-editable ``pip install .`` copies the
package elsewhere, so there the two environment variables must point back at a checkout:

``AUVMPC_BUILD_DIR``
    CMake build directory holding ``pyharness/libauvmpc_py_<real>.so`` and the generated cffi
    declarations ``pyharness/auvmpc_cdef_<real>.h``. Default: ``<repo>/build``.
``AUVMPC_DATA_DIR``
    Directory of the parameter files (``c_auv4_surrogate.json``). Default: ``<repo>/data``.
"""

from __future__ import annotations

import os
from pathlib import Path

BUILD_DIR_ENV = "AUVMPC_BUILD_DIR"
DATA_DIR_ENV = "AUVMPC_DATA_DIR"

REPO_ROOT = Path(__file__).resolve().parent.parent
"""The checkout this package sits in (meaningful for a source tree or an editable install)."""

DEFAULT_PARAMS_FILE = "c_auv4_surrogate.json"


def _from_env(name: str, default: Path) -> Path:
    value = os.environ.get(name, "").strip()
    return Path(value).expanduser().resolve() if value else default


def build_dir() -> Path:
    """CMake build directory: ``$AUVMPC_BUILD_DIR`` or ``<repo>/build``."""
    return _from_env(BUILD_DIR_ENV, REPO_ROOT / "build")


def data_dir() -> Path:
    """Parameter and scenario files: ``$AUVMPC_DATA_DIR`` or ``<repo>/data``."""
    return _from_env(DATA_DIR_ENV, REPO_ROOT / "data")


def default_params_file() -> Path:
    """The shipped vehicle, C-AUV#4 surrogate."""
    return data_dir() / DEFAULT_PARAMS_FILE


def source_dir() -> Path | None:
    """The CMake source tree the libraries can be built from, or None if the package was
    installed away from a checkout."""
    return REPO_ROOT if (REPO_ROOT / "CMakeLists.txt").is_file() else None
