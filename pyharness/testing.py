"""Helpers for tests that compare results of a real type against bounds derived from its
machine epsilon (in the spirit of numpy.testing), and for tests of bad input that check a
refused call wrote nothing. They compute no model quantity themselves: the scales come from the
library's own derivative and Jacobian. Shared here so that the property tests of each module
(tests/python/test_*_properties.py) use one definition.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pyharness.model import NX, PSI, X, Y, Model
from pyharness.native import Native

SENTINEL_BYTE = 0xA5
"""The byte a bad-input test fills an output with, to see that a refused call left it alone."""

CROSS_FLOW = {"Y_vv": -200.0, "Y_rr": 2.0, "N_vv": -5.0, "N_rr": -30.0}
"""Cross-flow drag coefficients of the tests' second vehicle (the C-AUV#4 surrogate has none):
of the size of its linear sway and yaw damping's, both cross couplings nonzero."""

LIFT = {"Y_uv": -300.0, "Y_ur": 200.0, "N_uv": 150.0, "N_ur": -600.0}
"""Speed-proportional lift coefficients of the tests' third vehicle (with CROSS_FLOW too): of
the size of the C-AUV#4's linear terms at 1.8 m/s (Y_uv u -540 against Y_v -682, N_uv u 270
against N_v 266, Y_ur u 360 against Y_r 542, N_ur u -1080 against N_r -1310)."""


def f64(values: object) -> np.ndarray:
    """@p values as float64, the type every error is computed in."""
    return np.asarray(values, dtype=np.float64)


def as_real(model: Model, values: object) -> np.ndarray:
    """@p values rounded to the library's real type, so a comparison compares what C saw."""
    return np.asarray(values, dtype=model.native.np_dtype)


def assert_within(model: Model, got: object, expected: object, bound: object) -> None:
    """|got - expected| <= bound elementwise, with the real type's smallest normal number as a
    floor: results that underflow to subnormals lose their relative accuracy."""
    floor = float(np.finfo(model.native.np_dtype).tiny)
    error = np.abs(f64(got) - f64(expected))
    limit = f64(bound) + floor
    assert np.all(error <= limit), (
        f"error {error} exceeds bound {bound} (worst ratio {np.max(error / limit):.3g})")


def term_scale(model: Model, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Per component of the controller's f(x, u), a bound on the terms that sum to it.

    f is a sum of terms of degree <= 2 in its arguments (with tanh and atan factors), and each
    term t is at most |dt/dz_j| |z_j| for one of its arguments z_j; dt/dz_j is one of the terms
    of the Jacobian entry J_ij, so summing jacobian_term_scale times |z| bounds them all even
    where J_ij itself cancels. A computed f_i carries a few eps of this scale."""
    z = np.abs(f64(np.concatenate([x, u])))
    return jacobian_term_scale(model, x, u) @ z


def jacobian_term_scale(model: Model, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Per entry of the analytic [df/dx, df/du] (6 x 9), a bound on the terms that sum to it.

    An entry of the Jacobian is a constant plus terms linear in the arguments z_k (f has degree
    <= 2): each of those is at most |dJ/dz_k| |z_k|, and the constants together at most |J| plus
    all of them. The second derivatives are central differences of the analytic Jacobian; only
    their size matters here, so a relative step of 1e-4 will do."""
    z = f64(np.concatenate([x, u]))
    bound = np.abs(_jacobian(model, x, u))
    bound[:, [X, Y]] = 0.0  # positions enter nothing
    for k in range(PSI, len(z)):
        step = 1e-4 * (1.0 + abs(z[k]))
        plus, minus = z.copy(), z.copy()
        plus[k] += step
        minus[k] -= step
        slope = (_jacobian(model, plus[:NX], plus[NX:]) -
                 _jacobian(model, minus[:NX], minus[NX:])) / (2.0 * step)
        bound += 2.0 * np.abs(slope) * abs(z[k])
    return bound


def _jacobian(model: Model, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    """[df/dx, df/du] of the C library as one float64 6 x 9 array."""
    dfdx, dfdu = model.jacobians(x, u)
    return f64(np.hstack([dfdx, dfdu]))


# ---- bad input: the right status and nothing written ------------------------------------------
def real(lib: Native, value: float) -> float:
    """@p value rounded to the library's real type (as C receives it), back as a float64."""
    return float(lib.np_dtype(value))


def status_code(lib: Native, name: str) -> int:
    """The code of status @p name ("non_finite") in the loaded library."""
    return int(getattr(lib.lib, "AUVMPC_STATUS_" + name.upper()))


def filled(lib: Native, ctype: str) -> Any:
    """A new ``ctype *`` with every byte SENTINEL_BYTE."""
    ffi = lib.ffi
    out = ffi.new(ctype + " *")
    size = ffi.sizeof(ctype)
    ffi.memmove(out, bytes([SENTINEL_BYTE]) * size, size)
    return out


def snapshot(lib: Native, cdata: Any) -> bytes:
    """The bytes of @p cdata, to compare before and after a refused call."""
    return bytes(lib.ffi.buffer(cdata))


def big(lib: Native) -> float:
    """A finite value beyond AUVMPC_BIG (1e30 float, 1e150 double): non-finite to the library."""
    return 2.0e30 if lib.real == "float" else 2.0e150


def bad_values(lib: Native) -> list[float]:
    """Values every real input must refuse as non-finite."""
    return [math.nan, math.inf, -math.inf, big(lib), -big(lib)]
