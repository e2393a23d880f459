"""Prints what the vehicle model does, measured by simulating the C library: steady speed
against thrust, the thrust that holds the cruise speed, and the steady turning circle with
the rudders at +-delta (delta2 = +delta, delta4 = -delta for a starboard turn) at cruise
thrust; also the surge time constant and the sway-yaw eigenvalues at cruise speed.
Compare with data/PARAMETERS.md. Every real type is run through its own library build.
"""

from __future__ import annotations

import argparse
import math

from pyharness import maneuvers
from pyharness.model import Model
from pyharness.native import REAL_TYPES, load

HELP = "speed, turning circle and time constants of the vehicle model"
DEFAULT_THRUSTS = (50.0, 100.0, 150.0, 200.0, 249.8)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the model-demo command."""
    parser.add_argument("--real", choices=(*REAL_TYPES, "both"), default="both",
                        help="real type of the library to run (default: both)")
    parser.add_argument("--params", metavar="JSON", default=None,
                        help="vehicle parameter file (default: data/c_auv4_surrogate.json)")
    parser.add_argument("--thrusts", metavar="N", type=float, nargs="+",
                        default=list(DEFAULT_THRUSTS), help="thrusts of the speed table, N")
    parser.add_argument("--cruise-speed", metavar="M_S", type=float, default=1.8,
                        help="cruise speed, m/s (default: 1.8)")
    parser.add_argument("--rudder-deg", metavar="DEG", type=float, default=15.0,
                        help="rudder angle of the turning circle, deg (default: 15)")
    parser.add_argument("--dt", metavar="S", type=float, default=0.05,
                        help="RK4 step of the simulations, s (default: 0.05)")


def _speed_table(model: Model, thrusts: list[float], dt: float) -> list[str]:
    rows = ["  thrust N   speed m/s (simulated)   speed m/s (C bisection)   propeller rev/s"]
    for thrust in thrusts:
        simulated = maneuvers.simulated_steady_speed(model, thrust, dt)
        rows.append(f"  {thrust:8.1f}   {simulated:21.4f}   {model.steady_surge_speed(thrust):23.4f}"
                    f"   {model.propeller_speed(thrust):15.2f}")
    return rows


def _turns(model: Model, rudder_deg: float, thrust: float, dt: float) -> list[str]:
    rows = ["  rudder deg   diameter m   yaw rate rad/s   speed m/s   drift deg"]
    for sign in (1.0, -1.0):
        turn = maneuvers.turning_circle(model, math.radians(sign * rudder_deg), thrust, dt)
        rows.append(f"  {sign * rudder_deg:+10.1f}   {turn.diameter:10.2f}   {turn.yaw_rate:+14.4f}"
                    f"   {turn.speed:9.3f}   {math.degrees(turn.drift_angle):+9.2f}")
    return rows


def report(model: Model, args: argparse.Namespace) -> list[str]:
    """The demo's lines for one model."""
    cruise = args.cruise_speed
    thrust = model.thrust_for_surge_speed(cruise)
    eigenvalues = maneuvers.sway_yaw_eigenvalues(model, cruise)
    return [
        *_speed_table(model, args.thrusts, args.dt),
        f"thrust for {cruise:g} m/s: {thrust:.2f} N",
        f"turning circle at +-{args.rudder_deg:g} deg rudders and {thrust:.2f} N:",
        *_turns(model, args.rudder_deg, thrust, args.dt),
        f"surge time constant at {cruise:g} m/s: "
        f"{maneuvers.surge_time_constant(model, cruise):.3f} s",
        f"sway-yaw eigenvalues at {cruise:g} m/s: "
        + ", ".join(f"{complex(e).real:.4f}{complex(e).imag:+.4f}j" for e in eigenvalues),
    ]


def run(args: argparse.Namespace) -> int:
    """Prints the report for each requested real type."""
    reals = REAL_TYPES if args.real == "both" else (args.real,)
    for real in reals:
        native = load(real)
        print(f"== real type {real} ({native.path.name}) ==")
        print("\n".join(report(Model(native, args.params), args)))
    return 0
