"""Prints what a vehicle model does, measured by simulating the C library: steady speed
against thrust, the thrust that holds the cruise speed, and the steady turning circle with
the rudders at +-delta (delta2 = +delta, delta4 = -delta for a starboard turn) at cruise
thrust; also the surge time constant and the sway-yaw eigenvalues at cruise speed.
Compare with data/PARAMETERS.md. Every real type is run through its own library build.

The vehicle is the shipped C-AUV#4 surrogate, or any parameter file given with --params (a
path, or the name of a file in $AUVMPC_DATA_DIR or the shipped data). Unless given, the
numbers of the demo come from that vehicle itself: the thrusts of the table are 1 .. 4 steps
of a fifth of its largest thrust (F_T bound; the step to two significant digits) and that
largest thrust, the cruise speed is its steady speed at half of that thrust
(rounded to 0.1 m/s), and the rudder angle is the smaller of its two rudders' largest angles.
For the C-AUV#4 that is 50 .. 249.8 N, 1.8 m/s and 15 deg.

Examples:
  python -m pyharness model-demo
  python -m pyharness model-demo --params my_vehicle.json --real double
  python -m pyharness model-demo --thrusts 80 160 --cruise-speed 1.5 --rudder-deg 10
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import dataclass
from pathlib import Path

from pyharness import maneuvers
from pyharness.model import Model
from pyharness.native import REAL_TYPES, AuvmpcError, load
from pyharness.params import ParamsSource, read_document, read_vehicle

HELP = "speed, turning circle and time constants of a vehicle model"
THRUST_STEPS = 5
EXIT_NOT_MEASURED = 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the model-demo command."""
    parser.add_argument("--real", choices=(*REAL_TYPES, "both"), default="both",
                        help="real type of the library to run (default: both)")
    parser.add_argument("--params", metavar="JSON", default=None,
                        help="vehicle parameter file: a path or a data-file name "
                        "(default: data/c_auv4_surrogate.json)")
    parser.add_argument("--thrusts", metavar="N", type=float, nargs="+", default=None,
                        help="thrusts of the speed table, N (default: fifths of the vehicle's "
                        "largest thrust)")
    parser.add_argument("--cruise-speed", metavar="M_S", type=float, default=None,
                        help="cruise speed, m/s (default: the vehicle's steady speed at half "
                        "its largest thrust, to 0.1 m/s)")
    parser.add_argument("--rudder-deg", metavar="DEG", type=float, default=None,
                        help="rudder angle of the turning circle, deg (default: the vehicle's "
                        "largest rudder angle)")
    parser.add_argument("--dt", metavar="S", type=float, default=0.05,
                        help="RK4 step of the simulations, s (default: 0.05)")


@dataclass(frozen=True)
class DemoSettings:
    """The numbers a demo uses: given on the command line or derived from the vehicle."""

    thrusts: list[float]
    cruise_speed: float
    rudder_deg: float


def settings_for(model: Model, args: argparse.Namespace) -> DemoSettings:
    """The demo's thrusts, cruise speed and rudder angle: those of @p args where given, else
    derived from the vehicle's bounds and steady speeds (see the module doc)."""
    lower, upper = model.input_bounds
    thrust_max = float(upper[0])
    thrusts = args.thrusts
    if thrusts is None:
        step = float(f"{thrust_max / THRUST_STEPS:.2g}")  # two significant digits
        thrusts = [step * k for k in range(1, THRUST_STEPS) if step * k < thrust_max]
        thrusts = [t for t in [*thrusts, thrust_max] if t >= float(lower[0])]
    cruise = args.cruise_speed
    if cruise is None:
        cruise = round(model.steady_surge_speed(0.5 * thrust_max), 1)
    rudder = args.rudder_deg
    if rudder is None:
        largest = min(max(abs(float(lower[i])), abs(float(upper[i]))) for i in (1, 2))
        rudder = round(math.degrees(largest), 2)
    return DemoSettings(thrusts=list(thrusts), cruise_speed=float(cruise),
                        rudder_deg=float(rudder))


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
    demo = settings_for(model, args)
    cruise = demo.cruise_speed
    thrust = model.thrust_for_surge_speed(cruise)
    eigenvalues = maneuvers.sway_yaw_eigenvalues(model, cruise)
    p = model.ptr.p
    # Only a vehicle that has cross-flow drag says so: the C-AUV#4's report is as it was. Its
    # derivative 2 |v| vanishes straight ahead, so it shows in the turns, not the eigenvalues.
    # The lift terms (derivatives Y_uv u ...) show in both; a vehicle with them says so too.
    cross_flow = ([f"cross-flow drag: Y_vv {p.Y_vv:g} kg/m, Y_rr {p.Y_rr:g} kg m/rad^2, "
                   f"N_vv {p.N_vv:g} kg, N_rr {p.N_rr:g} kg m^2/rad^2"]
                  if int(model.ptr.cross_flow) else [])
    lift = ([f"speed-proportional lift: Y_uv {p.Y_uv:g} kg/m, Y_ur {p.Y_ur:g} kg/rad, "
             f"N_uv {p.N_uv:g} kg, N_ur {p.N_ur:g} kg m/rad"] if int(model.ptr.lift) else [])
    return [
        *cross_flow,
        *lift,
        *_speed_table(model, demo.thrusts, args.dt),
        f"thrust for {cruise:g} m/s: {thrust:.2f} N",
        f"turning circle at +-{demo.rudder_deg:g} deg rudders and {thrust:.2f} N:",
        *_turns(model, demo.rudder_deg, thrust, args.dt),
        f"surge time constant at {cruise:g} m/s: "
        f"{maneuvers.surge_time_constant(model, cruise):.3f} s",
        f"sway-yaw eigenvalues at {cruise:g} m/s: "
        + ", ".join(f"{complex(e).real:.4f}{complex(e).imag:+.4f}j" for e in eigenvalues),
    ]


def file_checks(source: ParamsSource) -> list[str]:
    """The figures the vehicle file itself states (its informational ``checks``: for a mapped
    vehicle the source's own equations, tools/vehicle_sources.py), to read beside the above."""
    checks = read_document(source).get("checks")
    if not isinstance(checks, dict) or not checks:
        return []
    return ["the file's own figures (checks), to compare:",
            *(f"  {key}: {value}" for key, value in checks.items())]


def run(args: argparse.Namespace) -> int:
    """Prints the report for each requested real type."""
    from pyharness.mission import model_file
    if args.params is not None and not Path(args.params).is_file():
        args.params = model_file(str(args.params)) or args.params  # a data-file name
    reals = REAL_TYPES if args.real == "both" else (args.real,)
    for real in reals:
        native = load(real)
        read_vehicle(native, args.params)  # a refusal is "FILE: FIELD: RULE", exit 2
        print(f"== real type {real} ({native.path.name}) ==")
        try:
            lines = report(Model(native, args.params), args)
        except (ArithmeticError, ValueError, AuvmpcError) as exc:  # a vehicle the demo
            # cannot measure (it diverges, never rises to a speed): not done, one line
            print(f"error: {args.params or 'the vehicle'}: cannot be measured in {real}: "
                  f"{exc}", file=sys.stderr)
            return EXIT_NOT_MEASURED
        print("\n".join(lines))
    print("\n".join(file_checks(args.params)))
    return 0
