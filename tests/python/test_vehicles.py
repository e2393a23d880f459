"""The two published vehicles (issue 22): their files are what tools/vehicle_sources.py and
tools/vehicle_missions.py write, the REMUS 100's model turns as its source does, and every
shipped vehicle's missions fly to completion with both laws, every command in its bounds."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from pyharness import paths
from pyharness.maneuvers import turning_circle
from pyharness.mission import load_mission
from pyharness.model import Model
from pyharness.native import Native
from pyharness.report import result
from pyharness.runner import fly

VEHICLES = ("remus100", "nps_auv2")
TOOLS = paths.REPO_ROOT / "tools"


@pytest.mark.parametrize("tool", ["vehicle_sources.py", "vehicle_missions.py"])
def test_the_files_are_the_tools_output(tool: str) -> None:
    args = [sys.executable, str(TOOLS / tool), "--check"]
    if tool == "vehicle_missions.py":
        args += list(VEHICLES)
    done = subprocess.run(args, capture_output=True, text=True, timeout=300,
                          env={**__import__("os").environ, "PYTHONPATH": str(paths.REPO_ROOT)})
    assert done.returncode == 0, done.stderr


def test_remus_turns_as_its_source(lib: Native) -> None:
    # Prestero's own equations (the file's checks) against the mapped model, same entry speed,
    # thrust and rudder: the mapping is exact but for the model's rudder force on U_f^2
    # instead of u^2 and beta_f's atan, which differ in the turn's few degrees of drift
    document = json.loads((paths.data_dir() / "remus100.json").read_text())
    source = document["checks"]["source_turn_full_rudder_at_1.5_mps"]
    model = Model(lib, paths.data_dir() / "remus100.json")
    turn = turning_circle(model, 0.349065850398866, model.thrust_for_surge_speed(1.5))
    assert turn.diameter == pytest.approx(source["diameter_m"], rel=0.02)
    assert abs(turn.yaw_rate) == pytest.approx(abs(source["yaw_rate_radps"]), rel=0.02)


@pytest.mark.parametrize("vehicle", VEHICLES)
@pytest.mark.parametrize("mission", ["table2", "survey"])
def test_the_vehicles_missions_fly(lib: Native, vehicle: str, mission: str) -> None:
    flown = load_mission(paths.data_dir() / f"{vehicle}_{mission}.json")
    for law in ("los", "pp"):
        res = result(fly(flown, law, "default", lib.real))
        assert res["completed"] and res["inputs"]["within_bounds"]
        assert res["non_finite"] == 0
