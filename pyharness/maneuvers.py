"""Standard manoeuvres measured by simulating the C plant: the numbers of data/PARAMETERS.md.

These are measurements on trajectories (or on the C Jacobian), not models of their own: the
dynamics are always the library's, so the same functions serve the demo and the tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pyharness.model import R, U, V, Model

RISE_FRACTION = 1.0 - math.exp(-1.0)
"""A first-order response covers this fraction of a step in one time constant."""
LAP_MAX_S = 3600.0
"""Longest lap :func:`turning_circle` simulates: a vehicle whose rudders turn it slower (a
valid file with a rudder lift of 1e-6 m^2 takes 13 days a lap, 22 million steps) gets the
steady radius U / r instead of a fit."""


@dataclass(frozen=True)
class TurningCircle:
    """A steady turn: diameter of the path (m), yaw rate (rad/s), speed over ground (m/s) and
    drift angle atan2(v, u) (rad)."""

    diameter: float
    yaw_rate: float
    speed: float
    drift_angle: float


def cruise_state(speed: float) -> np.ndarray:
    """Straight ahead at @p speed, heading north, at the origin."""
    return np.array([0.0, 0.0, 0.0, speed, 0.0, 0.0])


def simulated_steady_speed(model: Model, thrust: float, dt: float = 0.1,
                           duration: float | None = None) -> float:
    """Surge speed after @p duration s straight ahead from rest at constant @p thrust (default:
    long enough for the surge time constant at that speed to die out, twenty of them and at
    least 200 s; the C-AUV#4's is about 7 s at 50 N, a 5 t vehicle's 40 s and more)."""
    if duration is None:
        speed = model.steady_surge_speed(thrust)
        tau = linear_surge_time_constant(model, speed) if speed > 0.0 else math.inf
        duration = max(200.0, min(20.0 * tau, LAP_MAX_S))
    steps = round(duration / dt)
    trajectory = model.simulate(cruise_state(0.0), [thrust, 0.0, 0.0], dt, steps)
    return float(trajectory[-1, U])


def fit_circle(xy: np.ndarray) -> tuple[np.ndarray, float]:
    """(centre, radius) of the least-squares circle through points @p xy (n x 2), by the
    linear (Kasa) fit x^2 + y^2 = 2 a x + 2 b y + c."""
    points = np.asarray(xy, dtype=np.float64)
    design = np.column_stack([2.0 * points, np.ones(len(points))])
    rhs = np.sum(points**2, axis=1)
    (a, b, c), *_ = np.linalg.lstsq(design, rhs, rcond=None)
    return np.array([a, b]), float(math.sqrt(c + a * a + b * b))


def turning_circle(model: Model, rudder: float, thrust: float, dt: float = 0.05,
                   settle: float | None = None) -> TurningCircle:
    """Steady turn with delta2 = +rudder, delta4 = -rudder (rad) at constant @p thrust, from a
    straight run at the steady speed of that thrust. After @p settle s (default: ten linearised
    surge time constants, at least 200 s) the path of one more revolution is fitted with a
    circle."""
    inputs = [thrust, rudder, -rudder]
    start = cruise_state(model.steady_surge_speed(thrust))
    if settle is None:
        settle = max(200.0, min(10.0 * linear_surge_time_constant(model, float(start[U])),
                                LAP_MAX_S))
    settled = model.simulate(start, inputs, dt, round(settle / dt))[-1]
    u, v, r = (float(settled[i]) for i in (U, V, R))
    speed = math.hypot(u, v)
    period = 2.0 * math.pi / abs(r) if r != 0.0 else math.inf
    if not period <= LAP_MAX_S:  # a vehicle that hardly turns: its steady radius, U / r
        diameter = 2.0 * speed / abs(r) if r != 0.0 else math.inf
    else:
        lap = model.simulate(settled, inputs, dt, math.ceil(period / dt))
        diameter = 2.0 * fit_circle(lap[:, :2])[1]
    return TurningCircle(diameter=diameter, yaw_rate=r, speed=speed,
                         drift_angle=math.atan2(v, u))


def linear_surge_time_constant(model: Model, speed: float) -> float:
    """-1 / (d u_dot / d u) of the C library's analytic Jacobian straight ahead at @p speed (s):
    what sets how long the manoeuvres below must run for a vehicle of any size."""
    dfdx, _ = model.jacobians(cruise_state(speed), [model.thrust_for_surge_speed(speed), 0, 0])
    slope = float(dfdx[U, U])
    return -1.0 / slope if slope < 0.0 else math.inf


def surge_time_constant(model: Model, speed: float, relative_step: float = 0.01,
                        dt: float = 0.02, duration: float | None = None) -> float:
    """Time (s) the surge speed takes to cover 1 - 1/e of its change after a small thrust step
    (@p relative_step of the thrust that holds @p speed), i.e. the linearised time constant,
    measured on a run of @p duration s (default: ten linearised time constants, at least 40)."""
    if duration is None:
        duration = max(40.0, min(10.0 * linear_surge_time_constant(model, speed), LAP_MAX_S))
    thrust = model.thrust_for_surge_speed(speed)
    stepped = thrust * (1.0 + relative_step)
    target = speed + RISE_FRACTION * (model.steady_surge_speed(stepped) - speed)
    u = model.simulate(cruise_state(speed), [stepped, 0.0, 0.0], dt,
                       round(duration / dt))[:, U].astype(np.float64)
    k = int(np.argmax(u >= target))
    if k == 0:
        raise ValueError("the surge speed did not rise through its target; lengthen duration")
    return dt * (k - 1 + (target - u[k - 1]) / (u[k] - u[k - 1]))


def sway_yaw_eigenvalues(model: Model, speed: float) -> np.ndarray:
    """Eigenvalues (1/s, ascending real part) of the (v, r) block of the C library's analytic
    Jacobian, straight ahead at @p speed with the thrust that holds it."""
    dfdx, _ = model.jacobians(cruise_state(speed), [model.thrust_for_surge_speed(speed), 0, 0])
    block = dfdx[V:R + 1, V:R + 1].astype(np.float64)
    return np.sort_complex(np.linalg.eigvals(block))
