"""Mission files (docs/MISSION_FORMAT.md): every bad-input rule is rejected before anything runs
with a message naming the file, the field and the rule; defaults and overrides are applied.

Each test writes a variant of the Table 2 mission into tmp_path. The library fixture gives the
limits compiled into the library under test (AUVMPC_WAYPOINTS_MAX and friends)."""

from __future__ import annotations

import copy
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any, Callable

import pytest

from pyharness import Native, paths
from pyharness.mission import DURATION_MARGIN, Limits, MissionError, library_limits, load_mission
from pyharness.runner import prepare

TABLE2 = paths.data_dir() / "c_auv4_table2.json"


@pytest.fixture(scope="module")
def table2() -> dict[str, Any]:
    return json.loads(TABLE2.read_text())


@pytest.fixture
def limits(lib: Native) -> Limits:
    return library_limits(lib)


def write(tmp_path: Path, document: Any, name: str = "mission.json") -> Path:
    path = tmp_path / name
    path.write_text(document if isinstance(document, str) else json.dumps(document))
    return path


def variant(table2: dict[str, Any], edit: Callable[[dict[str, Any]], Any]) -> dict[str, Any]:
    document = copy.deepcopy(table2)
    edit(document)
    return document


def rejected(path: Path, field: str, *rule_words: str, limits: Limits | None = None) -> str:
    """Loads @p path expecting MissionError at @p field whose rule holds every word."""
    with pytest.raises(MissionError) as info:
        load_mission(path, limits)
    error = info.value
    message = str(error)
    assert message.startswith(f"{path}: {field}: "), message
    assert error.file == str(path) and error.field == field, message
    for word in rule_words:
        assert word in error.rule, message
    return message


def test_table2_file_is_valid(limits: Limits) -> None:
    mission = load_mission(TABLE2, limits)
    assert mission.name == "c_auv4_table2"
    assert len(mission.waypoints) == 17
    assert mission.acceptance_radius == 25.0
    assert (mission.current_speed, mission.current_direction_deg) == (0.194, -157.0)
    assert mission.initial_state == {"x": 0.0, "y": 0.0, "psi_deg": 0.0, "u": 1.8, "v": 0.0,
                                     "r": 0.0}
    assert mission.duration == 2505.0 + DURATION_MARGIN
    assert mission.model == "c_auv4_surrogate"


# ---- missing and unknown fields ----------------------------------------------------------------
@pytest.mark.parametrize("field,edit", [
    ("name", lambda d: d.pop("name")),
    ("waypoints", lambda d: d.pop("waypoints")),
    ("waypoints[2].t", lambda d: d["waypoints"][2].pop("t")),
    ("waypoints[0].x", lambda d: d["waypoints"][0].pop("x")),
    ("current.direction_deg", lambda d: d["current"].pop("direction_deg")),
])
def test_missing_required_field(tmp_path: Path, table2: dict, field: str, edit: Callable) -> None:
    rejected(write(tmp_path, variant(table2, edit)), field, "missing required field")


@pytest.mark.parametrize("field,edit", [
    ("speed_kn", lambda d: d.update(speed_kn=3.5)),
    ("current.depth", lambda d: d["current"].update(depth=10.0)),
    ("initial_state.psi", lambda d: d["initial_state"].update(psi=0.1)),
    ("waypoints[4].z", lambda d: d["waypoints"][4].update(z=5.0)),
    ("controller.gain", lambda d: d.update(controller={"gain": 2.0})),
    ("controller.acceptance_radius", lambda d: d.update(controller={"acceptance_radius": 9.0})),
    ("controller.weights.terminall",
     lambda d: d.update(controller={"weights": {"terminall": [1, 2, 3]}})),
])
def test_unknown_field_at_every_level(tmp_path: Path, table2: dict, field: str,
                                      edit: Callable) -> None:
    rejected(write(tmp_path, variant(table2, edit)), field, "unknown field")


def test_field_given_twice(tmp_path: Path) -> None:
    text = TABLE2.read_text().replace('"name": "c_auv4_table2",',
                                      '"name": "c_auv4_table2", "name": "again",')
    rejected(write(tmp_path, text), "name", "given twice")


# ---- waypoints ---------------------------------------------------------------------------------
@pytest.mark.parametrize("count", [0, 1])
def test_fewer_than_two_waypoints(tmp_path: Path, table2: dict, count: int) -> None:
    path = write(tmp_path, variant(table2, lambda d: d.update(waypoints=d["waypoints"][:count])))
    rejected(path, "waypoints", "at least 2 waypoints", f"(got {count})")


def test_too_many_waypoints(tmp_path: Path, table2: dict, limits: Limits) -> None:
    most = limits.waypoints_max

    def lawnmower(count: int) -> list[dict[str, float]]:
        return [{"x": 100.0 * i, "y": 0.0, "t": 60.0 * i} for i in range(count)]

    fits = write(tmp_path, variant(table2, lambda d: d.update(waypoints=lawnmower(most))), "a.json")
    assert len(load_mission(fits, limits).waypoints) == most
    over = write(tmp_path, variant(table2, lambda d: d.update(waypoints=lawnmower(most + 1))),
                 "b.json")
    rejected(over, "waypoints", f"at most {most} waypoints", "AUVMPC_WAYPOINTS_MAX",
             f"got {most + 1}", limits=limits)


def test_library_limits_are_read_from_the_struct_layout(lib: Native) -> None:
    limits = library_limits(lib)
    fields = dict(lib.ffi.typeof("auvmpc_guidance_manager").fields)
    assert limits.waypoints_max == fields["arrival"].type.length >= 2
    assert limits.horizon_steps_max >= 25 and limits.kmax_max >= 3  # the presets fit


def test_times_not_strictly_increasing(tmp_path: Path, table2: dict) -> None:
    path = write(tmp_path, variant(table2, lambda d: d["waypoints"][3].update(t=400.0)))
    message = rejected(path, "waypoints[3].t", "times must be strictly increasing",
                       "(400 after 444)")
    assert message == f"{path}: waypoints[3].t: times must be strictly increasing (400 after 444)"
    equal = write(tmp_path, variant(table2, lambda d: d["waypoints"][7].update(t=1018.5)), "e.json")
    rejected(equal, "waypoints[7].t", "strictly increasing", "(1018.5 after 1018.5)")


def test_consecutive_waypoints_inside_the_acceptance_radius(tmp_path: Path, table2: dict) -> None:
    # WP3 -> WP4 is 90 m: a 100 m radius swallows it
    path = write(tmp_path, variant(table2, lambda d: d.update(acceptance_radius=100.0)))
    rejected(path, "waypoints[3]", "farther apart than the acceptance radius", "radius 100 m")

    def duplicate(d: dict) -> None:
        d["waypoints"][5].update(x=d["waypoints"][4]["x"] + 3.0, y=d["waypoints"][4]["y"])

    rejected(write(tmp_path, variant(table2, duplicate), "d.json"), "waypoints[5]",
             "farther apart", "3 m from waypoints[4]")


# ---- numbers -----------------------------------------------------------------------------------
@pytest.mark.parametrize("field,old,new", [
    ("waypoints[2].x", '"x": 792.2, "y": 80.3', '"x": NaN, "y": 80.3'),
    ("current.speed", '"speed": 0.194', '"speed": Infinity'),
    ("initial_state.u", '"u": 1.8', '"u": 1e999'),
    ("acceptance_radius", '"acceptance_radius": 25.0', '"acceptance_radius": -Infinity'),
    ("waypoints[16].t", '"t": 2505.0', '"t": NaN'),
])
def test_non_finite_numbers(tmp_path: Path, field: str, old: str, new: str) -> None:
    text = TABLE2.read_text()
    assert old in text
    rejected(write(tmp_path, text.replace(old, new, 1)), field, "must be a finite number")


def test_non_finite_controller_weight(tmp_path: Path, table2: dict) -> None:
    text = json.dumps(variant(table2, lambda d: d.update(
        controller={"weights": {"stage": [20.0, float("nan"), 10.0]}})))
    assert "NaN" in text
    rejected(write(tmp_path, text), "controller.weights.stage[1]", "finite")


@pytest.mark.parametrize("field,edit,words", [
    ("name", lambda d: d.update(name=5), ("must be a string", "a number")),
    ("waypoints[1].x", lambda d: d["waypoints"][1].update(x="336.6"),
     ("must be a number", "a string")),
    ("acceptance_radius", lambda d: d.update(acceptance_radius=True),
     ("must be a number", "a boolean")),
    ("waypoints", lambda d: d.update(waypoints={"x": 0}), ("must be an array",)),
    ("waypoints[3]", lambda d: d["waypoints"].__setitem__(3, [792.2, 170.3, 494.0]),
     ("must be an object",)),
    ("current", lambda d: d.update(current=0.194), ("must be an object",)),
    ("controller", lambda d: d.update(controller=["los"]), ("must be an object",)),
    ("model", lambda d: d.update(model=7), ("must be a string",)),
    ("duration", lambda d: d.update(duration="2600"), ("must be a number",)),
    ("description", lambda d: d.update(description=None), ("must be a string", "null")),
])
def test_wrong_types(tmp_path: Path, table2: dict, field: str, edit: Callable,
                     words: tuple[str, ...]) -> None:
    rejected(write(tmp_path, variant(table2, edit)), field, *words)


@pytest.mark.parametrize("field,edit,words", [
    ("acceptance_radius", lambda d: d.update(acceptance_radius=0.0), ("> 0", "got 0")),
    ("acceptance_radius", lambda d: d.update(acceptance_radius=-5.0), ("> 0", "got -5")),
    ("current.speed", lambda d: d["current"].update(speed=-0.1), (">= 0", "got -0.1")),
    ("duration", lambda d: d.update(duration=0), ("> 0",)),
    ("duration", lambda d: d.update(duration=-100.0), ("> 0", "got -100")),
])
def test_negative_radius_speed_or_duration(tmp_path: Path, table2: dict, field: str,
                                           edit: Callable, words: tuple[str, ...]) -> None:
    rejected(write(tmp_path, variant(table2, edit)), field, *words)


# ---- model -------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["no_such_vehicle", "../data/c_auv4_surrogate", "",
                                  "c_auv4_table2"])  # a data file, but a mission
def test_unknown_model_name(tmp_path: Path, table2: dict, name: str) -> None:
    path = write(tmp_path, variant(table2, lambda d: d.update(model=name)))
    rejected(path, "model", "unknown model", "c_auv4_surrogate")  # lists the known ones


def test_named_and_inline_models(tmp_path: Path, table2: dict, lib: Native) -> None:
    named = load_mission(write(tmp_path, variant(table2, lambda d: d.update(
        model="c_auv4_surrogate.json")), "n.json"))
    assert named.model_path() == paths.data_dir() / "c_auv4_surrogate.json"
    vehicle = json.loads((paths.data_dir() / "c_auv4_surrogate.json").read_text())
    inline = load_mission(write(tmp_path, variant(table2, lambda d: d.update(model=vehicle)),
                                "i.json"))
    run = prepare(inline, "los", "default", lib.real)
    assert float(run.model.p.m) == vehicle["m"]
    # an inline model is checked by the library when the run is prepared, before any run
    # (a key of the inline vehicle is named inside "model")
    for bad, field, words in (({**vehicle, "mass": 545.0}, "model.mass", ("unknown",)),
                              ({**vehicle, "m": -545.0}, "model", ("rejected by the library",))):
        mission = load_mission(write(tmp_path, variant(table2, lambda d: d.update(model=bad)),
                                     "b.json"))
        with pytest.raises(MissionError) as info:
            prepare(mission, "los", "default", lib.real)
        assert info.value.field == field and str(info.value).startswith(f"{mission.file}: ")
        assert all(w in info.value.rule for w in words), str(info.value)


# ---- controller --------------------------------------------------------------------------------
@pytest.mark.parametrize("controller,field,words", [
    ({"guidance": "LOS"}, "controller.guidance", ("must be one of", "'los'", "'pp'")),
    ({"guidance": 1}, "controller.guidance", ("must be a string",)),
    ({"preset": "fast"}, "controller.preset", ("must be one of", "'default'", "'paper'")),
    ({"lookahead": 0.0}, "controller.lookahead", ("> 0",)),
    ({"horizon": -2.5}, "controller.horizon", ("> 0",)),
    ({"horizon_steps": 0}, "controller.horizon_steps", ("must be in [1, ", "cgmres.horizon_steps")),
    ({"horizon_steps": 1000}, "controller.horizon_steps", ("must be in [1, ", "got 1000")),
    ({"horizon_steps": 25.5}, "controller.horizon_steps", ("must be an integer",)),
    ({"kmax": 0}, "controller.kmax", ("must be in [1, ", "cgmres.kmax")),
    ({"kmax": True}, "controller.kmax", ("must be an integer",)),
    ({"schedule_period": 0}, "controller.schedule_period", ("(0, 10000000]", "got 0")),
    ({"schedule_period": 1e8}, "controller.schedule_period", ("(0, 10000000]", "got 100000000")),
    ({"min_surge_speed": -1.0}, "controller.min_surge_speed", ("[0, 100]", "got -1")),
    ({"min_surge_speed": 150.0}, "controller.min_surge_speed", ("[0, 100]", "got 150")),
    ({"schedule_distance": "curvy"}, "controller.schedule_distance", ("'path'", "'straight'")),
    ({"replan_at_switch": 1}, "controller.replan_at_switch", ("true or false",)),
    ({"water_relative": "yes"}, "controller.water_relative", ("true or false",)),
    ({"turning_radius_max": -5.0}, "controller.turning_radius_max", (">= 0",)),
    ({"rudder_weight_speed": -1.0}, "controller.rudder_weight_speed", ("[0, 100]", "got -1")),
    ({"lookahead_turning_radii": -1.5}, "controller.lookahead_turning_radii", (">= 0",)),
    ({"extension_angle_max_deg": 90.0}, "controller.extension_angle_max_deg",
     ("[0, 85.94366927]", "got 90")),
    ({"approach_angle_max_deg": -1.0}, "controller.approach_angle_max_deg",
     ("[0, 85.94366927]", "got -1")),
    ({"lookahead_far_ratio": 0.0}, "controller.lookahead_far_ratio", ("(0, 1]", "got 0")),
    ({"lookahead_far_ratio": 1.5}, "controller.lookahead_far_ratio", ("(0, 1]", "got 1.5")),
    ({"crab_from_current": 1}, "controller.crab_from_current", ("true or false",)),
    ({"weights": [1, 2]}, "controller.weights", ("must be an object",)),
    ({"weights": {"rudder": [50, 50, 50]}}, "controller.weights.rudder", ("hold 2 numbers",)),
    ({"weights": {"stage": 20}}, "controller.weights.stage", ("array of 3",)),
    ({"weights": {"dummy": [10, 0, 10]}}, "controller.weights.dummy[1]", ("> 0",)),
    ({"weights": {"thrust": -50}}, "controller.weights.thrust", (">= 0",)),
    ({"weights": {"terminal": [20, "10", 10]}}, "controller.weights.terminal[1]",
     ("must be a number",)),
])
def test_controller_values_of_the_wrong_kind(tmp_path: Path, table2: dict, limits: Limits,
                                             controller: dict, field: str,
                                             words: tuple[str, ...]) -> None:
    path = write(tmp_path, variant(table2, lambda d: d.update(controller=controller)))
    rejected(path, field, *words, limits=limits)


def test_controller_overrides_reach_the_settings(tmp_path: Path, table2: dict, lib: Native,
                                                 limits: Limits) -> None:
    controller = {"preset": "paper", "guidance": "pp", "lookahead": 8.0, "horizon": 2.0,
                  "horizon_steps": 20, "kmax": 5, "schedule_period": 10.0,
                  "min_surge_speed": 1.0, "schedule_distance": "path",
                  "replan_at_switch": True, "use_current": True,
                  "weights": {"terminal": [1, 2, 3], "stage": [4, 5, 6], "thrust": 7,
                              "rudder": [8, 9], "dummy": [10, 11, 12], "rudder_rate": [13, 14]}}
    mission = load_mission(write(tmp_path, variant(table2, lambda d: d.update(
        controller=controller, acceptance_radius=20.0))), limits)
    assert mission.controller == controller
    s = prepare(mission, "pp", "paper", lib.real).settings
    assert (s.guidance.law, s.guidance.lookahead) == (lib.lib.AUVMPC_GUIDANCE_PURE_PURSUIT, 8.0)
    assert (s.solver.horizon, s.solver.horizon_steps, s.solver.kmax) == (2.0, 20, 5)
    assert (s.schedule.period, s.schedule.min_surge_speed) == (10.0, 1.0)
    assert s.schedule.distance == lib.lib.AUVMPC_SCHEDULE_DISTANCE_PATH
    assert (s.schedule.replan_at_switch, s.schedule.use_current) == (1, 1)
    w = s.solver.weights
    assert list(w.terminal) + list(w.stage) + [w.thrust] + list(w.rudder) + list(w.dummy) + \
        list(w.rudder_rate) == list(range(1, 15))
    assert s.acceptance_radius == 20.0


def test_robustness_overrides_reach_the_settings(tmp_path: Path, table2: dict, lib: Native,
                                                 limits: Limits) -> None:
    controller = {"water_relative": False, "turning_radius_max": 30.0,
                  "rudder_weight_speed": 1.5, "lookahead_turning_radii": 2.0,
                  "extension_angle_max_deg": 45.0, "lookahead": 6.0,
                  "lookahead_far_ratio": 0.75, "crab_from_current": False,
                  "approach_angle_max_deg": 10.0}
    mission = load_mission(write(tmp_path, variant(table2, lambda d: d.update(
        controller=controller))), limits)
    s = prepare(mission, "los", "default", lib.real).settings
    assert (s.guidance.lookahead_far_ratio, s.crab_from_current) == (0.75, 0)
    assert (s.water_relative, s.turning_radius_max, s.rudder_weight_speed) == (0, 30.0, 1.5)
    assert (s.lookahead_turning_radii, s.guidance.lookahead) == (2.0, 6.0)
    assert s.schedule.path_lookahead == 6.0  # the LOS the plan assumes follows the lookahead
    assert math.isclose(s.extension_angle_max, math.radians(45.0), rel_tol=1e-6)
    assert math.isclose(s.approach_angle_max, math.radians(10.0), rel_tol=1e-6)
    # a floor given alone is the floor flown: no floor from the turning radius
    mission = load_mission(write(tmp_path, variant(table2, lambda d: d.update(
        controller={"min_surge_speed": 1.0}))), limits)
    s = prepare(mission, "pp", "default", lib.real).settings
    assert (s.schedule.min_surge_speed, s.turning_radius_max) == (1.0, 0.0)
    # the paper preset has none of them
    s = prepare(load_mission(write(tmp_path, table2), limits), "los", "paper", lib.real).settings
    assert (s.water_relative, s.turning_radius_max, s.rudder_weight_speed,
            s.lookahead_turning_radii, s.extension_angle_max, s.approach_angle_max,
            s.schedule.feedback_period, s.schedule.path_lookahead) == (0, 0, 0, 0, 0, 0, 0, 0)
    assert (s.crab_from_current, s.guidance.lookahead_far_ratio,
            s.schedule.path_lookahead_far_ratio) == (0, 1, 1)
    # the default preset's LOS: the crab, and the far lookahead in guidance and plans alike
    s = prepare(load_mission(write(tmp_path, table2), limits), "los", "default", lib.real).settings
    assert (s.crab_from_current, s.guidance.lookahead_far_ratio,
            s.schedule.path_lookahead_far_ratio) == (1, 0.5, 0.5)


def test_settings_the_library_rejects(tmp_path: Path, table2: dict, lib: Native) -> None:
    # finite in Python, too large for the library (AUVMPC_BIG: 1e150 double, 1e30 float): the
    # C validator's refusal names the key. 1e200 is refused when the file is loaded (the double
    # library's check); 1e40 passes it and only the float library refuses it, at prepare.
    with pytest.raises(MissionError) as info:
        load_mission(write(tmp_path, variant(table2, lambda d: d.update(
            controller={"weights": {"thrust": 1e200}}))))
    assert info.value.field == "controller.weights.thrust", str(info.value)
    assert "must be finite" in info.value.rule and "double library" in info.value.rule
    mission = load_mission(write(tmp_path, variant(table2, lambda d: d.update(
        controller={"weights": {"thrust": 1e40}})), "f.json"))
    if lib.real == "double":
        prepare(mission, "los", "default", lib.real)
        return
    with pytest.raises(MissionError) as info:
        prepare(mission, "los", "default", lib.real)
    assert info.value.field == "controller.weights.thrust", str(info.value)
    assert "got 1e+40" in info.value.rule and "float library" in info.value.rule


def test_the_controller_keys_table_is_generated(tmp_path: Path) -> None:
    """docs/MISSION_FORMAT.md's table of controller keys is the key table's, with the
    library's ranges: the same source as the schema (python -m pyharness.schemas)."""
    from pyharness import fields, schemas
    doc = (paths.REPO_ROOT / "docs" / "MISSION_FORMAT.md").read_text()
    assert schemas.controller_table() in doc
    for row in fields.CONTROLLER:
        assert f"| `{row.key}` |" in doc


# ---- defaults ----------------------------------------------------------------------------------
def test_defaults(tmp_path: Path) -> None:
    path = write(tmp_path, {"name": "square", "waypoints": [
        {"x": 10.0, "y": 20.0, "t": 100.0}, {"x": 10.0, "y": 120.0, "t": 160.0},
        {"x": 110.0, "y": 120.0, "t": 230.0}]})
    mission = load_mission(path)
    assert mission.acceptance_radius == 25.0
    assert not mission.has_current and mission.current_speed == 0.0
    assert mission.initial_state == {"x": 10.0, "y": 20.0, "psi_deg": 90.0, "u": 0.0, "v": 0.0,
                                     "r": 0.0}  # at wp 1, heading to wp 2 (east), at rest
    assert mission.start_time == 100.0
    assert mission.duration == pytest.approx(230.0 - 100.0 + DURATION_MARGIN)
    assert mission.model == "c_auv4_surrogate" and mission.controller == {}
    partial = write(tmp_path, {"name": "p", "initial_state": {"u": 1.5}, "waypoints": [
        {"x": 0, "y": 0, "t": 0}, {"x": 0, "y": -50, "t": 40}]}, "p.json")
    state = load_mission(partial).initial_state
    assert state["u"] == 1.5 and math.isclose(state["psi_deg"], -90.0)


# ---- the file itself ---------------------------------------------------------------------------
def test_unreadable_files(tmp_path: Path) -> None:
    rejected(tmp_path / "absent.json", "(file)", "file not found")
    rejected(write(tmp_path, '{"name": "x", "waypoints": [}'), "line 1 column 29",
             "not valid JSON")
    rejected(write(tmp_path, "[1, 2]", "list.json"), "(top level)", "must be an object")


# ---- the command line --------------------------------------------------------------------------
def test_cli_rejects_a_bad_file_before_running(tmp_path: Path, table2: dict,
                                               lib: Native) -> None:
    bad = write(tmp_path, variant(table2, lambda d: d["waypoints"][3].update(t=400.0)), "bad.json")
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "pyharness", "mission", str(bad), "--guidance",
                           "both", "--real", lib.real, "--out", str(out)], env=dict(os.environ),
                          cwd=paths.REPO_ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.strip() == (f"error: {bad}: waypoints[3].t: times must be strictly "
                                   "increasing (400 after 444)"), proc.stderr
    assert "Traceback" not in proc.stderr and proc.stdout == ""
    assert not out.exists()  # nothing ran, nothing was written
