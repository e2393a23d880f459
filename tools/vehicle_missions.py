"""The Table 2-like mission, the survey and the r1-world campaign of a vehicle, scaled from the
C-AUV#4's by the vehicle's own turning circle and cruise speed (issue 22, item 2).

    python tools/vehicle_missions.py remus100 nps_auv2          # writes data/, data/campaigns/
    python tools/vehicle_missions.py --check remus100 nps_auv2  # fails if the files differ

Lengths scale with the full-rudder turning diameter at the cruise speed (the size that decides
whether a leg and a turn fit), speeds with the cruise speed, times with both: a leg of the
C-AUV#4's mission that took its turning circle n diameters at 1.8 m/s takes the vehicle n of
its diameters at its own cruise. The cruise speed is the steady speed at half the largest thrust
(model-demo's, to 0.1 m/s). The C-AUV#4's mission and survey: data/c_auv4_table2.json and
shared/scenarios/dev/survey_40m.json (6 lines of 300 m, 40 m apart, 1.5 m/s, radius 10 m,
current 0.1 m/s toward 60 deg).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path
from typing import Any

from pyharness import paths, preflight
from pyharness.model import Model
from pyharness.native import load
from pyharness.params import read_document
from vehicle_sources import write_or_check  # the same folder: tools/

DATA = paths.REPO_ROOT / "data"
REFERENCE = "c_auv4_surrogate"
SURVEY = {"lines": 6, "length": 300.0, "spacing": 40.0, "speed": 1.5, "radius": 10.0,
          "current": 0.1, "current_direction_deg": 60.0}
"""The C-AUV#4 survey the vehicles' surveys are scaled from (survey_40m)."""


def figures(name: str) -> tuple[float, float]:
    """(cruise speed m/s, full-rudder turning diameter m at it) of the vehicle file @p name."""
    native = load("double")
    model = Model(native, DATA / f"{name}.json")
    _, upper = model.input_bounds
    cruise = round(model.steady_surge_speed(0.5 * float(upper[0])), 1)
    radius = preflight.turning_radius(native, model.ptr, cruise)
    if radius is None:
        raise SystemExit(f"{name}: the rudders do not turn it at {cruise} m/s")
    return cruise, 2.0 * radius


def table2_like(name: str, length: float, speed: float) -> dict[str, Any]:
    """Table 2's mission with lengths times @p length and speeds times @p speed."""
    table2 = json.loads((DATA / "c_auv4_table2.json").read_text(encoding="utf-8"))
    time = length / speed
    state = dict(table2["initial_state"])
    state["u"] = round(state["u"] * speed, 3)
    return {
        "name": f"{name}_table2",
        "description": f"The Table 2 mission (data/c_auv4_table2.json) scaled to the {name}: "
                       f"lengths x {length:.4g} (its full-rudder turning diameter at cruise "
                       f"over the C-AUV#4's), speeds x {speed:.4g} (its cruise over 1.8 m/s), "
                       f"times x {time:.4g}; by tools/vehicle_missions.py.",
        "model": name,
        "acceptance_radius": round(table2["acceptance_radius"] * length, 2),
        "current": {"speed": round(table2["current"]["speed"] * speed, 4),
                    "direction_deg": table2["current"]["direction_deg"]},
        "initial_state": state,
        "waypoints": [{"x": round(w["x"] * length, 2), "y": round(w["y"] * length, 2),
                       "t": round(w["t"] * time, 2)} for w in table2["waypoints"]],
    }


def survey(name: str, length: float, speed: float) -> dict[str, Any]:
    """survey_40m scaled: lines along north, each next line to the east; times at the survey
    speed over ground along the polyline (as a survey planner writes them)."""
    s = SURVEY
    line, spacing = round(s["length"] * length, 1), round(s["spacing"] * length, 1)
    ground = round(s["speed"] * speed, 3)
    points = []
    for i in range(int(s["lines"])):
        ends = (0.0, line) if i % 2 == 0 else (line, 0.0)
        points += [(along, i * spacing) for along in ends]
    waypoints, t = [], 0.0
    for k, (x, y) in enumerate(points):
        if k:
            t += math.hypot(x - points[k - 1][0], y - points[k - 1][1]) / ground
        waypoints.append({"x": x, "y": y, "t": round(t, 2)})
    return {
        "name": f"{name}_survey",
        "description": f"survey: {s['lines']} lines of {line:g} m, {spacing:g} m apart, "
                       f"{ground:g} m/s along the polyline, acceptance radius "
                       f"{round(s['radius'] * length, 1):g} m (survey_40m of the C-AUV#4 "
                       f"scaled as {name}_table2 is); by tools/vehicle_missions.py.",
        "model": name,
        "acceptance_radius": round(s["radius"] * length, 1),
        "current": {"speed": round(s["current"] * speed, 4),
                    "direction_deg": s["current_direction_deg"]},
        "initial_state": {"x": 0.0, "y": 0.0, "psi_deg": 0.0, "u": ground, "v": 0.0,
                          "r": 0.0},
        "waypoints": waypoints,
    }


def campaign(name: str) -> dict[str, Any]:
    """r1's world (data/campaigns/r1_realistic.json) over the vehicle's two missions, every
    coefficient of its file drawn +-20 % (r1 draws the C-AUV#4's)."""
    r1 = json.loads((DATA / "campaigns" / "r1_realistic.json").read_text(encoding="utf-8"))
    vehicle = read_document(DATA / f"{name}.json")
    vary = {key: value for key, value in r1["vary"].items()
            if not key.startswith("plant.scale.")}
    for key in r1["vary"]:
        if key.startswith("plant.scale."):
            vary[key] = r1["vary"][key]
    for key in ("Y_vv", "Y_rr", "N_vv", "N_rr"):
        if vehicle.get(key, 0.0) != 0.0:
            vary[f"plant.scale.{key}"] = {"uniform": [0.8, 1.2]}
    return {**r1, "name": f"{name}_r1",
            "description": f"r1's world ({r1['description']}) over the {name}'s scaled "
                           "Table 2 mission and survey; its cross-flow drag drawn too",
            "missions": [f"{name}_table2", f"{name}_survey"], "draws": 100, "vary": vary}


def documents(names: list[str]) -> dict[Path, dict[str, Any]]:
    ref_speed, ref_diameter = 1.8, figures(REFERENCE)[1]
    out: dict[Path, dict[str, Any]] = {}
    for name in names:
        cruise, diameter = figures(name)
        length, speed = diameter / ref_diameter, cruise / ref_speed
        out[DATA / f"{name}_table2.json"] = table2_like(name, length, speed)
        out[DATA / f"{name}_survey.json"] = survey(name, length, speed)
        out[DATA / "campaigns" / f"{name}_r1.json"] = campaign(name)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("vehicles", nargs="+", help="vehicle files in data/, by name")
    parser.add_argument("--check", action="store_true",
                        help="compare with the files in data/ instead of writing them")
    args = parser.parse_args(argv)
    return write_or_check(documents(args.vehicles), args.check, "tools/vehicle_missions.py")


if __name__ == "__main__":
    sys.exit(main())
