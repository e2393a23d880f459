"""pyharness: Python harness of the auvmpc C library (cffi ABI mode over the CMake build).

``load("double")`` / ``load("float")`` give the loaded library of one real type; ``Model`` wraps
the vehicle model with numpy in and out. See ``pyharness.paths`` for where the build and the
data are found, and ``python -m pyharness --help`` for the command line.
"""

from pyharness._version import __version__
from pyharness.native import REAL_TYPES, AuvmpcError, Native, load
from pyharness.model import Model
from pyharness.params import ParameterError

__all__ = ["__version__", "REAL_TYPES", "AuvmpcError", "Native", "load", "Model", "ParameterError"]
