"""Missions drawn from a distribution (docs/WORLD_AND_CAMPAIGN.md, "Generated missions"): a
draw's mission depends on (seed, draw), the entry's name and the parameter only (property
tests: any order, more draws, other parameters, the entry's place in the list); generated
missions are valid missions whatever the parameters (hypothesis), laid out as documented
(times at constant speed along the polyline, legs long enough, turns as drawn); bad entries
are refused naming file, field and rule; a run replays as a plain mission file to the same
result; summary groups are named by the generator entry, and the report bins the results by
each drawn parameter."""

from __future__ import annotations

import copy
import json
import math
import random
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness import Native, paths
from pyharness import campaign as cmp
from pyharness import campaign_file as cf
from pyharness import campaign_generators as gens
from pyharness.campaign_runs import comparable
from pyharness.campaign_summary import read_records
from pyharness.mission import parse_mission

SHIPPED = paths.data_dir() / "campaigns"
DOC = paths.REPO_ROOT / "docs" / "WORLD_AND_CAMPAIGN.md"

SURVEY = {"generator": "survey",
          "params": {"lines": {"uniform": [2, 6]}, "spacing_m": {"uniform": [20.0, 100.0]},
                     "acceptance_radius_m": {"uniform": [8.0, 25.0]},
                     "speed_m_s": {"uniform": [0.8, 2.0]},
                     "side": {"choice": ["left", "right"]}}}
POLYGON = {"generator": "polygon",
           "params": {"legs": {"uniform": [1, 8]}, "leg_length_m": {"uniform": [20.0, 450.0]},
                      "turn_deg": {"normal": [90.0, 20.0]}, "speed_m_s": {"uniform": [1.0, 2.0]},
                      "current_speed_m_s": {"uniform": [0.0, 0.3]},
                      "current_direction_deg": {"uniform": [-180.0, 180.0]}}}


def _campaign(missions: list[Any], seed: int = 1, draws: int = 4, **extra: Any) -> cf.Campaign:
    doc = {"name": "gen", "missions": missions, "draws": draws, "seed": seed, **extra}
    return cf.parse_campaign(doc, "gen.json", paths.data_dir())


def _mission(campaign: cf.Campaign, name: str, draw: int) -> cf.Draw:
    entry = next(m for m in campaign.missions if m.name == name)
    return cf.draw_mission(campaign, entry, draw)


# ---- determinism -------------------------------------------------------------------------------
@settings(max_examples=20)
@given(seed=st.integers(0, 2 ** 63 - 1), draws=st.lists(st.integers(0, 5000), min_size=1,
                                                         max_size=5, unique=True),
       extra=st.integers(1, 1000), shuffle_seed=st.integers(0, 1000))
def test_a_draw_depends_on_seed_and_draw_only(seed: int, draws: list[int], extra: int,
                                              shuffle_seed: int) -> None:
    small = _campaign([SURVEY, POLYGON], seed, max(draws) + 1)
    # more draws, the entries the other way round: the same missions
    big = _campaign([POLYGON, SURVEY], seed, max(draws) + 1 + extra)
    alone = {(name, i): _mission(small, name, i) for name in ("survey", "polygon")
             for i in draws}
    order = list(alone)
    random.Random(shuffle_seed).shuffle(order)
    for key in order:
        again = _mission(big, *key)
        assert again.document == alone[key].document
        assert again.generator == alone[key].generator
    if len(draws) > 1:
        assert len({json.dumps(alone[("survey", i)].document) for i in draws}) == len(draws)


@settings(max_examples=15)
@given(seed=st.integers(0, 2 ** 63 - 1), draw=st.integers(0, 10 ** 5))
def test_a_parameter_does_not_depend_on_the_others(seed: int, draw: int) -> None:
    only = {"generator": "survey", "params": {"spacing_m": SURVEY["params"]["spacing_m"]}}
    every = _mission(_campaign([SURVEY], seed, draw + 1), "survey", draw).generator
    one = _mission(_campaign([only], seed, draw + 1), "survey", draw).generator
    assert every is not None and one is not None
    assert every["params"]["spacing_m"] == one["params"]["spacing_m"]
    assert one["drawn"] == ["spacing_m"] and one["params"]["lines"] == 6  # the default


def test_more_legs_keep_the_first_legs_and_names_separate_streams() -> None:
    few = {"generator": "polygon", "params": {"legs": 3, "leg_length_m": {"uniform": [100, 400]},
                                              "turn_deg": {"uniform": [10, 170]}}}
    many = copy.deepcopy(few)
    many["params"]["legs"] = 9
    other = {**copy.deepcopy(few), "name": "other"}
    c = _campaign([few, other], 7, 2)
    a = _mission(c, "polygon", 1).generator
    b = _mission(_campaign([many], 7, 2), "polygon", 1).generator
    o = _mission(c, "other", 1).generator
    assert a is not None and b is not None and o is not None
    assert b["params"]["turn_deg"][:2] == a["params"]["turn_deg"]
    assert len(b["params"]["turn_deg"]) == 8 and len(b["params"]["turn_sides"]) == 8
    assert o["params"]["turn_deg"] != a["params"]["turn_deg"]  # its own streams, by name


def test_counts_are_integers_whatever_the_distribution() -> None:
    entry = {"generator": "survey", "params": {"lines": {"normal": [4.5, 1.0]}}}
    c = _campaign([entry, {"generator": "polygon", "params": {"legs": {"uniform": [2, 4]}}}],
                  3, 30)
    seen = {"survey": set(), "polygon": set()}
    for draw in range(30):
        for name, count in (("survey", "lines"), ("polygon", "legs")):
            made = _mission(c, name, draw)
            assert made.generator is not None
            value = made.generator["params"][count]
            assert isinstance(value, int)
            seen[name].add(value)
            points = len(made.document["waypoints"])
            assert points == (2 * value if name == "survey" else value + 1)
    assert seen["polygon"] == {2, 3, 4} and len(seen["survey"]) >= 3


# ---- valid missions, laid out as documented ----------------------------------------------------
def _legs(doc: dict[str, Any]) -> list[tuple[float, float, float]]:
    """(length, course deg, time) of each leg."""
    w = doc["waypoints"]
    return [(math.hypot(b["x"] - a["x"], b["y"] - a["y"]),
             math.degrees(math.atan2(b["y"] - a["y"], b["x"] - a["x"])), b["t"] - a["t"])
            for a, b in zip(w, w[1:])]


def _water_speed(doc: dict[str, Any], length: float, course: float, time: float) -> float:
    c = math.radians(doc["current"]["direction_deg"])
    cx, cy = doc["current"]["speed"] * math.cos(c), doc["current"]["speed"] * math.sin(c)
    ex, ey = math.cos(math.radians(course)), math.sin(math.radians(course))
    along, cross = cx * ex + cy * ey, -cx * ey + cy * ex
    return math.hypot(length / time - along, cross)


def _wrap(angle: float) -> float:
    return (angle + 180.0) % 360.0 - 180.0


def _valid(made: gens.Generated, name: str) -> None:
    parse_mission(json.dumps(made.document), f"{name}.json")  # the checker of mission files


numbers = st.floats(allow_nan=False, allow_infinity=False)


@settings(max_examples=40)
@given(lines=st.integers(1, 32), length=st.floats(1.0, 2000.0), spacing=st.floats(1.0, 300.0),
       speed=st.floats(0.3, 3.0), radius=st.floats(1.0, 60.0), heading=numbers.filter(
           lambda h: abs(h) < 1e6), side=st.sampled_from(["left", "right"]),
       over=st.sampled_from(["ground", "water"]), current=st.floats(0.0, 0.25),
       direction=st.floats(-360.0, 360.0), start=st.tuples(st.floats(-5e3, 5e3),
                                                           st.floats(-5e3, 5e3)))
def test_surveys_are_valid_missions_laid_out_as_documented(
        lines: int, length: float, spacing: float, speed: float, radius: float, heading: float,
        side: str, over: str, current: float, direction: float,
        start: tuple[float, float]) -> None:
    params = {"lines": lines, "line_length_m": length, "spacing_m": spacing, "side": side,
              "speed_m_s": max(speed, current + 0.05), "speed_over": over,
              "acceptance_radius_m": radius, "heading_deg": heading, "start_x_m": start[0],
              "start_y_m": start[1], "current_speed_m_s": current,
              "current_direction_deg": direction}
    made = _mission(_campaign([{"generator": "survey", "params": params}], draws=1),
                    "survey", 0)
    doc = made.document
    _valid(gens.Generated(doc, {}, {}, {}), "survey")
    legs = _legs(doc)
    assert len(doc["waypoints"]) == 2 * lines and doc["waypoints"][0]["t"] == 0.0
    assert doc["acceptance_radius"] == pytest.approx(
        min(radius, (min(spacing, length) if lines > 1 else length) / 2))
    turn = 90.0 if side == "right" else -90.0
    for k, (leg, course, time) in enumerate(legs):
        line = k % 2 == 0
        assert leg == pytest.approx(length if line else spacing, rel=1e-9, abs=1e-6)
        expected = heading + (180.0 * (k // 2 % 2) if line else turn)
        assert _wrap(course - expected) == pytest.approx(0.0, abs=1e-6)
        speed_flown = leg / time if over == "ground" else _water_speed(doc, leg, course, time)
        assert speed_flown == pytest.approx(params["speed_m_s"], rel=1e-9)


@settings(max_examples=40)
@given(legs=st.integers(1, 63), lengths=st.tuples(st.floats(1.0, 100.0), st.floats(0.0, 900.0)),
       turns=st.tuples(st.floats(0.0, 180.0), st.floats(0.0, 180.0)),
       side=st.sampled_from(["either", "left", "right"]), speed=st.floats(0.5, 2.6),
       radius=st.floats(1.0, 40.0), diameters=st.floats(0.0, 4.0),
       over=st.sampled_from(["ground", "water"]), current=st.floats(0.0, 0.4),
       direction=st.floats(-180.0, 180.0), seed=st.integers(0, 2 ** 32))
def test_polygons_are_valid_missions_with_flyable_legs_and_the_turns_drawn(
        legs: int, lengths: tuple[float, float], turns: tuple[float, float], side: str,
        speed: float, radius: float, diameters: float, over: str, current: float,
        direction: float, seed: int) -> None:
    params = {"legs": legs, "leg_length_m": {"uniform": [lengths[0], lengths[0] + lengths[1]]},
              "turn_deg": {"uniform": sorted(turns)}, "turn_side": side,
              "speed_m_s": max(speed, current + 0.05), "speed_over": over,
              "acceptance_radius_m": radius, "min_leg_turning_diameters": diameters,
              "current_speed_m_s": current, "current_direction_deg": direction}
    made = _mission(_campaign([{"generator": "polygon", "params": params}], seed, 1),
                    "polygon", 0)
    assert made.generator is not None
    drawn, derived = made.generator["params"], made.generator["derived"]
    _valid(gens.Generated(made.document, {}, {}, {}), "polygon")
    flown = _legs(made.document)
    assert len(flown) == legs == len(drawn["leg_length_m"])
    shortest = diameters * 2.0 * derived["turning_radius_m"] + 2.0 * radius
    assert derived["min_leg_m"] == pytest.approx(shortest)
    asked = made.generator["adjusted"].get("leg_length_m", drawn["leg_length_m"])
    for k, (leg, course, time) in enumerate(flown):
        assert leg == pytest.approx(max(asked[k], shortest), rel=1e-9)
        assert leg >= shortest * (1 - 1e-12)
        speed_flown = leg / time if over == "ground" else \
            _water_speed(made.document, leg, course, time)
        assert speed_flown == pytest.approx(params["speed_m_s"], rel=1e-9)
    for k in range(1, legs):  # the course changes by the turn drawn, to the side drawn
        sign = 1.0 if drawn["turn_sides"][k - 1] == "right" else -1.0
        assert side in ("either", drawn["turn_sides"][k - 1])
        assert _wrap(flown[k][1] - flown[k - 1][1] - sign * drawn["turn_deg"][k - 1]) == \
            pytest.approx(0.0, abs=1e-6)


def test_the_shipped_example_asks_about_surveys_in_r1s_world() -> None:
    g3 = json.loads((SHIPPED / "g3_generated_surveys.json").read_text())
    r1 = json.loads((SHIPPED / "r1_realistic.json").read_text())
    assert g3["base"] == r1["base"] and g3["vary"] == r1["vary"]
    assert g3["guidance"] == ["los", "pp"] and g3["preset"] == ["default"]
    (entry,) = g3["missions"]
    assert entry["generator"] == "survey" and entry["params"] == {
        "spacing_m": {"uniform": [20.0, 100.0]}, "acceptance_radius_m": {"uniform": [8.0, 25.0]},
        "speed_m_s": {"uniform": [0.8, 2.0]}}
    c = cf.load_campaign(SHIPPED / "g3_generated_surveys.json")  # every draw checked
    assert [m.name for m in c.missions] == ["survey"] and len(cf.run_specs(c)) == 2 * c.draws


def test_the_documentation_names_every_parameter_and_its_example_loads() -> None:
    text = DOC.read_text()
    for gen in gens.generators().values():
        section = text.split(f"### `{gen.name}`", 1)[1].split("\n### ", 1)[0]
        for p in gen.params:
            assert re.search(rf"`{p.name}`", section), (gen.name, p.name)
    block = text.split("## Generated missions", 1)[1].split("```json\n", 1)[1].split("```")[0]
    c = cf.parse_campaign(json.loads(block), "doc.json", paths.data_dir())
    assert [m.mission_class for m in c.missions] == ["survey", "polygon", "file"]


# ---- refusals ----------------------------------------------------------------------------------
BAD = [
    ({"generator": "spiral"}, "missions[0].generator", "unknown generator 'spiral'"),
    ({"params": {}}, "missions[0].generator", "missing required field"),
    ({"generator": "survey", "colour": 1}, "missions[0].colour", "unknown field"),
    ({"generator": "survey", "params": {"width_m": 3}}, "missions[0].params.width_m",
     "unknown parameter of survey"),
    ({"generator": "survey", "params": {"lines": 2.5}}, "missions[0].params.lines",
     "an integer in [1, 32]"),
    ({"generator": "survey", "params": {"lines": 3.0}}, "missions[0].params.lines",
     "must be an integer, not a number 3.0"),
    ({"generator": "survey", "params": {"lines": {"normal": [40.5, 1]}}},
     "missions[0].params.lines.normal[0]", "a number in [1, 32]"),
    ({"generator": "survey", "params": {"lines": {"uniform": [1, 40]}}},
     "missions[0].params.lines.uniform[1]", "an integer in [1, 32]"),
    ({"generator": "survey", "params": {"spacing_m": 0}}, "missions[0].params.spacing_m",
     "a number > 0"),
    ({"generator": "survey", "params": {"spacing_m": "wide"}}, "missions[0].params.spacing_m",
     "a number > 0, not 'wide'"),
    ({"generator": "survey", "params": {"spacing_m": {"uniform": [100, 20]}}},
     "missions[0].params.spacing_m.uniform", "lo must be <= hi"),
    ({"generator": "survey", "params": {"spacing_m": {"gamma": [1, 2]}}},
     "missions[0].params.spacing_m.gamma", "unknown distribution"),
    ({"generator": "survey", "params": {"side": {"uniform": [0, 1]}}},
     "missions[0].params.side.uniform", "a constant or a choice"),
    ({"generator": "survey", "params": {"side": {"choice": ["right", "up"]}}},
     "missions[0].params.side.choice[1]", "one of 'right', 'left'"),
    ({"generator": "polygon", "params": {"turn_deg": {"uniform": [20, 200]}}},
     "missions[0].params.turn_deg.uniform[1]", "in [0, 180]"),
    ({"generator": "polygon", "params": {"speed_over": "air"}},
     "missions[0].params.speed_over", "one of 'ground', 'water'"),
    ({"generator": "survey", "name": " "}, "missions[0].name", "non-empty"),
    # a generator named by no string (found by tools/fuzz_readers.py: a TypeError before)
    ({"generator": {"survey": 1}}, "missions[0].generator", "unknown generator"),
    ({"generator": ["survey"]}, "missions[0].generator", "unknown generator"),
    ({"generator": "polygon", "params": []}, "missions[0].params", "must be an object"),
    (3, "missions[0]", "a mission file (a string) or a generator entry"),
    # a draw's value outside the range: refused with the draw before anything flies
    ({"generator": "survey", "params": {"spacing_m": {"normal": [1.0, 50.0]}}},
     "missions[0].params.spacing_m", "draw "),
    ({"generator": "polygon", "params": {"speed_m_s": 0.2, "current_speed_m_s": 0.3}},
     "missions[0].params.speed_m_s", "must be above the current's 0.3 m/s"),
    # the mission checker on the generated mission names the parameter it comes from
    ({"generator": "survey", "params": {"current_speed_m_s": 5.0, "speed_over": "ground"}},
     "missions[0].params.current_speed_m_s", "generated mission survey, draw 0: current.speed"),
]


@pytest.mark.parametrize("entry,where,words", BAD, ids=[b[1] + ":" + b[2][:12] for b in BAD])
def test_bad_generator_entries_are_refused_naming_file_field_and_rule(
        tmp_path: Path, entry: Any, where: str, words: str) -> None:
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"name": "bad", "missions": [entry], "draws": 20, "seed": 3}))
    with pytest.raises(cf.CampaignError) as info:
        cf.load_campaign(path)
    message = str(info.value)
    assert message.startswith(f"{path}: {where}: "), message
    assert words in message, message


def test_two_entries_of_one_name_are_refused(tmp_path: Path) -> None:
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"name": "bad", "missions": [SURVEY, {"generator": "survey"}],
                                "draws": 1, "seed": 3}))
    with pytest.raises(cf.CampaignError, match=r"c.json: missions: two missions have the same "
                       r"name \(give a generator entry a \"name\""):
        cf.load_campaign(path)


def test_the_cli_refuses_a_bad_entry_with_exit_2_before_anything_flies(tmp_path: Path) -> None:
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"name": "bad", "draws": 2, "seed": 3, "missions": [
        {"generator": "survey", "params": {"lines": 0}}]}))
    proc = subprocess.run([sys.executable, "-m", "pyharness", "campaign", str(path), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert f"{path}: missions[0].params.lines: must be an integer in [1, 32], not 0" in \
        proc.stderr
    assert "Traceback" not in proc.stderr and not (tmp_path / "out").exists()


# ---- flying: groups, report, replay ------------------------------------------------------------
SHORT = {"generator": "survey", "params": {"lines": 2, "line_length_m": 150.0,
                                           "spacing_m": {"uniform": [25.0, 60.0]},
                                           "speed_m_s": {"choice": [1.2, 1.8]}}}


@pytest.fixture(scope="module")
def flown(tmp_path_factory: pytest.TempPathFactory, lib: Native) -> tuple[Path, dict[str, Any]]:
    """A small campaign of short surveys and a two-leg file mission, flown once."""
    folder = tmp_path_factory.mktemp(f"gen_{lib.real}")
    (folder / "two.json").write_text(json.dumps({
        "name": "two_legs", "current": {"speed": 0.0, "direction_deg": 30.0},
        "waypoints": [{"x": 0, "y": 0, "t": 0}, {"x": 150, "y": 0, "t": 100},
                      {"x": 150, "y": 150, "t": 200}]}))
    (folder / "c.json").write_text(json.dumps({
        "name": "small", "missions": [SHORT, "two.json"], "guidance": ["los", "pp"],
        "real": [lib.real], "draws": 3, "seed": 11,
        "vary": {"current.speed": {"uniform": [0.0, 0.2]}}}))
    campaign = cf.load_campaign(folder / "c.json")
    summary = cmp.run_campaign(campaign, folder / "out", workers=1, plots=False,
                               log=lambda s: None)
    return folder, summary


def test_summary_groups_are_named_by_the_generator_entry(
        flown: tuple[Path, dict[str, Any]]) -> None:
    folder, summary = flown
    names = [(g["mission"], g["guidance"], g["class"]) for g in summary["groups"]]
    assert names == [("survey", "los", "survey"), ("survey", "pp", "survey"),
                     ("two_legs", "los", "file"), ("two_legs", "pp", "file")]
    for g in summary["groups"]:  # every key of the public contract, still there
        assert {"mission", "guidance", "preset", "real", "runs", "completed", "weaves",
                "recovered_or_diverged", "metrics"} <= set(g) and g["runs"] == 3
    assert [(c["class"], c["guidance"]) for c in summary["classes"]] == [
        ("file", "los"), ("file", "pp"), ("survey", "los"), ("survey", "pp")]
    drawn = [(p["mission"], p["parameter"]) for p in summary["parameters"]]
    assert drawn == [("survey", "spacing_m"), ("survey", "speed_m_s")]
    speed = summary["parameters"][1]
    assert all(b["lo"] == b["hi"] and b["lo"] in (1.2, 1.8) for b in speed["bins"])  # a choice
    assert sum(b["runs"] for b in speed["bins"]) == 6  # 3 draws x 2 laws
    report = (folder / "out" / "report.txt").read_text()
    assert "Per mission class" in report and "survey, spacing_m (m):" in report


def test_records_carry_the_mission_flown_and_the_parameters_drawn(
        flown: tuple[Path, dict[str, Any]]) -> None:
    folder, _ = flown
    records = read_records(folder / "out" / "runs.jsonl")
    assert len(records) == 12
    for r in records:
        doc = r["mission_document"]
        parse_mission(json.dumps(doc), "record")  # a complete, valid mission
        assert doc["current"]["speed"] == r["world"]["current.speed"]
        if r["mission"] == "survey":
            g = r["generator"]
            assert g["generator"] == "survey" and g["drawn"] == ["spacing_m", "speed_m_s"]
            assert 25.0 <= g["params"]["spacing_m"] <= 60.0
            assert g["params"]["speed_m_s"] in (1.2, 1.8)
            assert doc["waypoints"][2]["y"] == pytest.approx(g["params"]["spacing_m"])
        else:
            assert "generator" not in r and doc["name"] == "two_legs"


def test_a_run_replays_as_a_mission_file_to_the_same_result(
        flown: tuple[Path, dict[str, Any]], lib: Native) -> None:
    folder, _ = flown
    runs = folder / "out" / "runs.jsonl"
    records = {r["key"]: r for r in read_records(runs)}
    command = [sys.executable, "-m", "pyharness"]
    listed = subprocess.run([*command, "campaign-replay", str(runs)], capture_output=True,
                            text=True, timeout=120)
    assert listed.returncode == 0 and listed.stdout.split() == sorted(records)
    for key in (f"survey/pp/default/{lib.real}/000002", f"two_legs/los/default/{lib.real}/000001"):
        mission = folder / f"{key.split('/')[0]}.json"
        replay = subprocess.run([*command, "campaign-replay", str(runs), "--run", key, "--out",
                                 str(mission)], capture_output=True, text=True, timeout=120)
        assert replay.returncode == 0, replay.stderr
        doc = json.loads(mission.read_text())
        assert doc["controller"] == {"guidance": key.split("/")[1], "preset": "default"}
        result = folder / "result.json"
        fly = subprocess.run([*command, "mission", str(mission), "--real", lib.real, "--quiet",
                              "--json", str(result)], capture_output=True, text=True,
                             timeout=120)
        assert fly.returncode == 0, fly.stderr
        again = json.loads(result.read_text())
        again.pop("preflight")
        assert comparable({"result": again}) == comparable({"result": records[key]["result"]})
    missing = subprocess.run([*command, "campaign-replay", str(runs), "--run", "nope"],
                             capture_output=True, text=True, timeout=120)
    assert missing.returncode == 2 and f"{runs}: --run: no run 'nope'" in missing.stderr
