"""Pre-flight checks (pyharness.preflight, issue 24 item 3): refusals naming the field for what the
vehicle or the build cannot fly, and the per-leg feasibility table printed before flying and kept
in the result file. The four findings of the issue exactly, then mistakes of our own, the table's
numbers on Table 2 and a survey, and no false refusal of the shipped missions and campaigns."""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pyharness import Native, constants, paths, preflight, runner
from pyharness.__main__ import main
from pyharness.campaign_file import CampaignError, load_campaign
from pyharness.mission import MissionError, parse_mission

TABLE2: dict[str, Any] = json.loads((paths.data_dir() / "c_auv4_table2.json").read_text())
# /work/shared/scenarios/dev/survey_40m.json: 6 lines of 300 m, 40 m apart, 1.5 m/s, R = 10 m
SURVEY: dict[str, Any] = {
    "name": "survey_40m", "acceptance_radius": 10.0,
    "initial_state": {"x": 0.0, "y": 0.0, "psi_deg": 0.0, "u": 1.5, "v": 0.0, "r": 0.0},
    "current": {"speed": 0.1, "direction_deg": 60.0},
    "waypoints": [{"x": x, "y": y, "t": t} for x, y, t in (
        (0.0, 0.0, 0.0), (300.0, 0.0, 200.0), (300.0, 40.0, 226.7), (0.0, 40.0, 426.7),
        (0.0, 80.0, 453.3), (300.0, 80.0, 653.3), (300.0, 120.0, 680.0), (0.0, 120.0, 880.0),
        (0.0, 160.0, 906.7), (300.0, 160.0, 1106.7), (300.0, 200.0, 1133.3),
        (0.0, 200.0, 1333.3))]}


def table2(**changes: Any) -> dict[str, Any]:
    doc = copy.deepcopy(TABLE2)
    doc.update(changes)
    return doc


def write(tmp_path: Path, doc: dict[str, Any], name: str = "m.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def refused(doc: dict[str, Any]) -> MissionError:
    with pytest.raises(MissionError) as raised:
        parse_mission(json.dumps(doc), "m.json")
    return raised.value


def top(lib: Native) -> float:
    return preflight.top_speed(lib, preflight.model_of(lib, parse_mission(json.dumps(TABLE2))))


def cli(tmp_path: Path, doc: dict[str, Any], capsys: pytest.CaptureFixture[str],
        *extra: str) -> tuple[int, str, str]:
    code = main(["mission", str(write(tmp_path, doc)), *extra])
    out = capsys.readouterr()
    return code, out.out, out.err


# ---- the findings of the issue, redone as written ----------------------------------------------
def test_a_50_m_s_current_exits_2_naming_current_speed(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = cli(tmp_path, table2(current={"speed": 50.0, "direction_deg": 0.0}),
                         capsys)
    assert code == 2 and out == ""
    assert "m.json: current.speed: must be below the vehicle's top speed, 2.571 m/s" in err
    assert "got 50" in err and "out_of_domain" not in err


def test_a_waypoint_at_1e12_m_exits_2_naming_it(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    doc = table2()
    doc["waypoints"][5]["x"] = 1e12
    code, out, err = cli(tmp_path, doc, capsys)
    assert code == 2 and out == ""
    assert "m.json: waypoints[5].x: must be within +-1e+07 m" in err
    assert "AUVMPC_NAVIGATION_POSITION_MAX" in err and "got 1e+12" in err


def test_min_surge_speed_50_exits_2_naming_it(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = cli(tmp_path, table2(controller={"min_surge_speed": 50}), capsys)
    assert code == 2 and out == ""
    assert "m.json: controller.min_surge_speed: must be at most the vehicle's top speed" in err


def test_a_300_m_leg_in_5_s_is_warned_before_the_flight_and_kept(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = {"name": "leg5", "waypoints": [{"x": 0, "y": 0, "t": 0}, {"x": 300, "y": 0, "t": 5}]}
    # --json, not --out: figures of missions under 7 waypoints are issue 24 item 1's
    code, out, err = cli(tmp_path, doc, capsys, "--json", str(tmp_path / "results.json"))
    assert code == 0  # flying late is a result
    table = out.index("pre-flight: top speed 2.57 m/s")
    assert table < out.index("Arrival times")  # before the flight's report
    assert "     1->2     300.0      5.0     60.000" in out and " late " in out
    assert ("warning: 1 leg(s) cannot be made as scheduled" in out
            and "leg wp 1 -> wp 2: 300 m in 5 s needs 60 m/s through the water, above the top "
            "speed 2.57 m/s: arrives late" in out)
    result = json.loads((tmp_path / "results.json").read_text())
    assert result["preflight"]["legs"][0]["speed"] == "late"
    assert result["preflight"]["warnings"] == [
        "leg wp 1 -> wp 2: 300 m in 5 s needs 60 m/s through the water, above the top speed "
        "2.57 m/s: arrives late"]
    assert result["arrivals"][0]["lag"] > 90.0


# ---- mistakes of our own -----------------------------------------------------------------------
def test_current_just_below_the_top_speed_flies_warned_at_and_above_is_refused(
        lib: Native) -> None:
    speed = top(lib)
    below = table2(current={"speed": speed * 0.999, "direction_deg": 180.0})
    mission = parse_mission(json.dumps(below))
    prepared = runner.prepare(mission, "los", "default", lib.real)
    assert prepared.preflight is not None
    late = [leg for leg in prepared.preflight.legs if leg.speed == "late"]
    assert late and prepared.preflight.warnings()  # the northbound legs, against the current
    for value in (float(np.float32(speed)) * 1.0001, 3.0, 1e6):
        assert refused(table2(current={"speed": value, "direction_deg": 0.0})).field == \
            "current.speed"


def test_speed_settings_against_the_vehicle(lib: Native) -> None:
    speed = top(lib)
    assert refused(table2(controller={"min_surge_speed": -0.5})).field == \
        "controller.min_surge_speed"  # the library's own range [0, 100]
    error = refused(table2(controller={"min_surge_speed": speed * 1.01}))
    assert error.field == "controller.min_surge_speed" and "cannot hold" in error.rule
    mission = parse_mission(json.dumps(table2(controller={"min_surge_speed": 2.5})))
    prepared = runner.prepare(mission, "los", "paper", lib.real)
    assert prepared.preflight is not None
    assert prepared.preflight.floor_speed_m_s == pytest.approx(2.5, rel=1e-6)
    assert all(leg.speed == "early" for leg in prepared.preflight.legs)  # 1.6-2.0 m/s


def test_positions_at_the_filter_limit(lib: Native) -> None:
    limit = constants.load("double").real("AUVMPC_NAVIGATION_POSITION_MAX")
    doc = table2()
    doc["waypoints"][16] = {"x": limit, "y": -limit, "t": 1e8}
    parse_mission(json.dumps(doc))  # at the limit: accepted (double)
    doc["waypoints"][16]["y"] = -math.nextafter(limit, math.inf)
    assert refused(doc).field == "waypoints[16].y"
    state = table2(initial_state={"x": 2e7})
    assert refused(state).field == "initial_state.x"


def test_the_float_grid_refuses_far_origins_for_float_only(lib: Native) -> None:
    filter_max, grid = preflight.position_limit(lib, 25.0)
    assert filter_max == 1e7
    assert grid == (65536.0 if lib.real == "float" else 2.0 ** 45)
    for offset, ok in ((60000.0, True), (70000.0, lib.real == "double")):
        doc = table2()
        for w in doc["waypoints"]:
            w["x"] += offset
        doc["initial_state"]["x"] += offset
        mission = parse_mission(json.dumps(doc))  # the double library judges the file
        if ok:
            runner.prepare(mission, "los", "default", lib.real)
        else:
            with pytest.raises(MissionError) as raised:
                runner.prepare(mission, "los", "default", lib.real)
            assert raised.value.field == "initial_state.x"
            assert "resolves" in raised.value.rule and "--real double" in raised.value.rule


def test_a_float_campaign_refuses_a_far_origin_before_anything_runs(tmp_path: Path) -> None:
    doc = table2()
    for w in doc["waypoints"]:
        w["y"] += 1e5
    doc["initial_state"]["y"] = 1e5
    write(tmp_path, doc, "far.json")
    campaign = {"name": "far", "missions": ["far.json"], "real": ["float"], "draws": 1,
                "seed": 1}
    with pytest.raises(CampaignError) as raised:
        load_campaign(write(tmp_path, campaign, "c.json"))
    assert "initial_state.y" in str(raised.value) and "float build resolves" in str(raised.value)
    campaign["real"] = ["double"]
    load_campaign(write(tmp_path, campaign, "c.json"))


def test_a_u_turn_tighter_than_the_circle_is_wide_and_flies(lib: Native) -> None:
    doc = {"name": "u", "waypoints": [{"x": 0, "y": 0, "t": 0}, {"x": 300, "y": 0, "t": 170},
                                      {"x": 0, "y": 30, "t": 340}]}
    prepared = runner.prepare(parse_mission(json.dumps(doc)), "los", "default", lib.real)
    table = prepared.preflight
    assert table is not None and table.warnings() == []
    turn = table.legs[1]
    assert turn.turn_deg is not None
    assert turn.turn_deg == pytest.approx(180.0 - math.degrees(math.atan2(30, 300)))
    assert turn.allowed_m == pytest.approx(25.0 / math.tan(math.radians(turn.turn_deg) / 2))
    assert turn.turn == "wide" and table.wide_turns() == [2]
    assert "note: 1 turn(s) wider than the 25 m acceptance circle" in table.text()


# ---- the table's numbers -----------------------------------------------------------------------
def test_table2_numbers(lib: Native) -> None:
    mission = parse_mission(json.dumps(TABLE2))
    model = preflight.model_of(lib, mission)
    for preset, floor in (("default", preflight.steering_speed(lib, model, 25.0)),
                          ("paper", constants.load(lib.real).real(
                              "AUVMPC_SCHEDULE_MIN_SPEED_DEFAULT"))):
        table = runner.prepare(mission, "los", preset, lib.real).preflight
        assert table is not None
        assert table.top_speed_m_s == pytest.approx(2.5705, abs=1e-4)
        assert table.floor_speed_m_s == pytest.approx(floor, rel=1e-6)
        assert len(table.legs) == 16 and table.warnings() == [] and table.wide_turns() == []
        first = table.legs[0]
        c = (0.194 * math.cos(math.radians(-157.0)), 0.194 * math.sin(math.radians(-157.0)))
        assert first.length_m == pytest.approx(336.6) and first.time_s == 187.0
        assert first.current_along_m_s == pytest.approx(c[0], abs=1e-9)
        assert first.water_m_s == pytest.approx(math.hypot(336.6 / 187.0 - c[0], c[1]))
        assert first.water_m_s == pytest.approx(1.980, abs=5e-4)
        for leg in table.legs:  # every leg is 1.8 m/s times its duration long
            assert leg.ground_m_s == pytest.approx(1.8, abs=3e-3) and leg.speed == "ok"
        assert [round(leg.turn_deg or 0.0) for leg in table.legs] == [
            0, 10, 80, 90, 10, 100, 90, 10, 80, 90, 10, 100, 90, 45, 90, 90]
        right = table.legs[3]  # the 90 deg turn at wp 4: allowed radius = R
        assert right.allowed_m == pytest.approx(25.0)
        assert right.radius_m == pytest.approx(
            preflight.turning_radius(lib, model, table.legs[2].water_m_s), rel=1e-9)


def test_survey_numbers_and_result_schema(lib: Native) -> None:
    from pyharness import report, schemas
    mission = parse_mission(json.dumps(SURVEY))
    prepared = runner.prepare(mission, "los", "default", lib.real)
    table = prepared.preflight
    assert table is not None and table.warnings() == []
    assert [leg.length_m for leg in table.legs] == pytest.approx([300.0, 40.0] * 5 + [300.0])
    for leg in table.legs[1:]:
        assert leg.turn_deg == pytest.approx(90.0) and leg.allowed_m == pytest.approx(10.0)
    # radius 9.4-10.5 m at 1.41-1.55 m/s against 10 m: the turns after the long legs overshoot
    assert 2 in table.wide_turns() and 4 not in table.wide_turns()
    doc = table.to_json()
    assert doc["legs"][1]["allowed_m"] == pytest.approx(10.0) and doc["wide_turns"]
    result = report.result(runner.execute(prepared))
    result["preflight"] = doc
    schemas.validator("result").validate(json.loads(json.dumps(result, allow_nan=False)))


# ---- no false refusals -------------------------------------------------------------------------
@pytest.mark.parametrize("path", sorted((paths.data_dir() / "campaigns").glob("*.json")),
                         ids=lambda p: p.stem)
def test_shipped_campaigns_pass_every_draw(path: Path) -> None:
    load_campaign(path, check_runs=True)


def test_table2_flies_with_no_finding(lib: Native, tmp_path: Path,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = cli(tmp_path, TABLE2, capsys, "--real", lib.real, "--preset", "both",
                         "--json", str(tmp_path / "r.json"))
    assert code == 0 and "warning" not in out + err
    assert "every leg is within the vehicle's speed range and every turn fits" in out
    assert out.count("pre-flight:") == 1  # one table: the presets differ only in their floor
    results = json.loads((tmp_path / "r.json").read_text())
    assert [r["preflight"]["preset"] for r in results] == ["default", "paper"]
