"""Sharp turns (issue 21): after a turn wider than the acceptance circle allows, LOS returns
across the new leg at no more than the approach limit (autopilot.approach_angle_max), so the
heading passes the leg's course by about that much, not by the 20-40 deg of an unlimited LOS
intercept; pure pursuit and the paper preset are untouched by the limit.

The missions are drawn here (no file of the repository): a long first leg, one turn of
120-150 deg either way, a long second leg, scheduled at a constant speed, in a current."""
from __future__ import annotations

import json
import math
from typing import Any

import pytest

from pyharness import Native, report, runner
from pyharness.mission import parse_mission


def _turn_mission(turn_deg: float, speed: float, current: float,
                  controller: dict[str, Any]) -> dict[str, Any]:
    legs = [(0.0, 250.0), (turn_deg, 300.0)]
    x = y = t = 0.0
    waypoints = [{"x": 0.0, "y": 0.0, "t": 0.0}]
    for course, length in legs:
        x += length * math.cos(math.radians(course))
        y += length * math.sin(math.radians(course))
        t += length / speed
        waypoints.append({"x": round(x, 3), "y": round(y, 3), "t": round(t, 2)})
    return {"name": f"turn_{turn_deg:+.0f}", "waypoints": waypoints,
            "initial_state": {"u": speed},
            "current": {"speed": current, "direction_deg": 75.0},
            "controller": controller}


def _overshoot(doc: dict[str, Any], guidance: str, real: str) -> tuple[float, float]:
    """(heading overshoot max deg, max abs lag s) of the mission flown."""
    run = runner.fly(parse_mission(json.dumps(doc)), guidance, real=real)
    res = report.result(run)
    assert res["completed"]
    return res["heading_overshoot_deg"]["max"], res["lag"]["max_abs"]


LIMIT_DEG = 6.0


@pytest.mark.parametrize("turn_deg", [110.0, 125.0, -125.0, 140.0, -140.0, 150.0, -150.0])
def test_los_returns_within_the_approach_limit(lib: Native, turn_deg: float) -> None:
    doc = _turn_mission(turn_deg, 1.4, 0.15, {"approach_angle_max_deg": LIMIT_DEG})
    overshoot, lag = _overshoot(doc, "los", lib.real)
    # The limit bounds the course asked for; the heading follows it with the NMPC's own small
    # overshoot and the crab's change through the return (a few degrees).
    assert overshoot <= LIMIT_DEG + 3.0, overshoot
    assert lag <= 1.0, lag


@pytest.mark.parametrize("turn_deg", [140.0, 150.0, -150.0])
def test_without_the_limit_los_overshoots(lib: Native, turn_deg: float) -> None:
    """The turns that leave this vehicle beyond the new leg (the part is what buys it)."""
    doc = _turn_mission(turn_deg, 1.4, 0.15, {"approach_angle_max_deg": 0.0})
    overshoot, _ = _overshoot(doc, "los", lib.real)
    assert overshoot > LIMIT_DEG + 10.0, overshoot


def test_pure_pursuit_is_untouched(lib: Native) -> None:
    on = _turn_mission(150.0, 1.4, 0.15, {"approach_angle_max_deg": 6.0})
    off = _turn_mission(150.0, 1.4, 0.15, {"approach_angle_max_deg": 0.0})
    run_on = runner.fly(parse_mission(json.dumps(on)), "pp", real=lib.real)
    run_off = runner.fly(parse_mission(json.dumps(off)), "pp", real=lib.real)
    assert (run_on["inputs"] == run_off["inputs"]).all()
