"""Campaigns (docs/WORLD_AND_CAMPAIGN.md, "Campaign file"): the file's rules, the seed derivation
(property tests: draw i's world depends on (seed, i) and its field only, not on the order, the
other draws or the other fields), the shipped campaign files, and local runs that give the same
records whatever the number of workers, with --resume skipping what is done."""

from __future__ import annotations

import dataclasses
import json
import random
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyharness import Native, paths
from pyharness import campaign as cmp
from pyharness import campaign_file as cf
from pyharness import campaign_runs as cr
from pyharness import campaign_summary

TABLE2 = paths.data_dir() / "c_auv4_table2.json"
SHIPPED = paths.data_dir() / "campaigns"


def short_mission(tmp_path: Path) -> Path:
    """Table 2's first four waypoints (494 s): a run takes a few tens of milliseconds."""
    doc = json.loads(TABLE2.read_text())
    doc["name"] = "table2_first_legs"
    doc["waypoints"] = doc["waypoints"][:4]
    path = tmp_path / "short.json"
    path.write_text(json.dumps(doc))
    return path


def campaign_doc(real: str = "double", **changes: Any) -> dict[str, Any]:
    doc = {"name": "small", "missions": ["short.json"], "guidance": ["los", "pp"],
           "preset": ["default"], "real": [real], "draws": 3, "seed": 5,
           "base": {"actuators": {"rudder_rate_deg_s": 10.0, "rudder_tau_s": 0.2}},
           "vary": {"plant.scale.D_quad": {"uniform": [0.8, 1.2]},
                    "plant.thrust_gain": {"normal": [1.0, 0.05]},
                    "sensors.state_noise.position_m": {"choice": [0.0, 0.5]},
                    "current.speed": {"uniform": [0.0, 0.3]}}}
    doc.update(changes)
    return doc


def write_campaign(tmp_path: Path, doc: dict[str, Any], name: str = "c.json") -> Path:
    short_mission(tmp_path)
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


# ---- seed derivation ---------------------------------------------------------------------------
def _campaign(seed: int, draws: int, vary: dict[str, Any]) -> cf.Campaign:
    doc = {"name": "p", "missions": ["c_auv4_table2"], "draws": draws, "seed": seed,
           "vary": vary}
    return cf.parse_campaign(doc, "p.json", paths.data_dir())


VARY = {"plant.scale.*": {"uniform": [0.8, 1.2]}, "plant.thrust_gain": {"uniform": [0.9, 1.1]},
        "current.direction_deg": {"normal": [0.0, 90.0]},
        "sensors.state_noise.position_m": {"choice": [0.0, 0.5, 2.0]}}


@settings(max_examples=25)
@given(seed=st.integers(0, 2 ** 63 - 1), draws=st.lists(st.integers(0, 5000), min_size=1,
                                                         max_size=6, unique=True),
       extra=st.integers(1, 3000), shuffle_seed=st.integers(0, 1000))
def test_a_draw_depends_on_seed_and_draw_only(seed: int, draws: list[int], extra: int,
                                              shuffle_seed: int) -> None:
    small = _campaign(seed, max(draws) + 1, VARY)
    big = _campaign(seed, max(draws) + 1 + extra, VARY)
    entry = small.missions[0]
    alone = {i: cf.draw_world(small, entry, i) for i in draws}
    order = list(draws)
    random.Random(shuffle_seed).shuffle(order)
    for i in order:  # any order, a campaign with more draws: the same worlds
        assert cf.draw_world(big, entry, i) == alone[i]
    # every coefficient of the parameter file, each in its range, drawn independently
    names = [k for k in alone[draws[0]] if k.startswith("plant.scale.")]
    assert len(names) == len(cf.scale_names(entry, {})) >= 12
    for world in alone.values():
        assert all(0.8 <= world[k] <= 1.2 for k in names)
        assert world["sensors.state_noise.position_m"] in (0.0, 0.5, 2.0)
        assert 0 <= world["sensors.seed"] < 2 ** 64
    if len(draws) > 1:
        assert len({w["sensors.seed"] for w in alone.values()}) == len(draws)


@settings(max_examples=25)
@given(seed=st.integers(0, 2 ** 63 - 1), draw=st.integers(0, 10 ** 5))
def test_a_field_does_not_depend_on_the_other_fields(seed: int, draw: int) -> None:
    every = _campaign(seed, draw + 1, VARY)
    one = _campaign(seed, draw + 1, {"plant.thrust_gain": VARY["plant.thrust_gain"]})
    a = cf.draw_world(every, every.missions[0], draw)
    b = cf.draw_world(one, one.missions[0], draw)
    assert a["plant.thrust_gain"] == b["plant.thrust_gain"]
    assert a["sensors.seed"] == b["sensors.seed"]


def test_base_sets_the_sensor_seed_for_every_draw() -> None:
    doc = {"name": "p", "missions": ["c_auv4_table2"], "draws": 4, "seed": 1,
           "base": {"sensors": {"seed": 9}}, "vary": {}}
    c = cf.parse_campaign(doc, "p.json", paths.data_dir())
    assert all("sensors.seed" not in cf.draw_world(c, c.missions[0], i) for i in range(4))
    spec = cf.run_specs(c)[3]
    assert spec["document"]["sensors"]["seed"] == 9


# ---- the campaign file -------------------------------------------------------------------------
BAD = [
    (lambda d: d.update(colour="red"), "colour", "unknown field"),
    (lambda d: d.pop("draws"), "draws", "missing"),
    (lambda d: d.update(draws=0), "draws", "integer in 1.."),
    (lambda d: d.update(missions=["nowhere.json"]), "missions[0]", "no mission file"),
    (lambda d: d.update(guidance=["los", "ilos"]), "guidance[1]", "one of"),
    (lambda d: d.update(real=["half"]), "real[0]", "one of"),
    (lambda d: d["vary"].update({"plant.scale.D_quad": {"uniform": [1.2, 0.8]}}),
     "vary.plant.scale.D_quad.uniform", "lo must be <= hi"),
    (lambda d: d["vary"].update({"plant.thrust_gain": {"gamma": [1, 2]}}),
     "vary.plant.thrust_gain.gamma", "unknown distribution"),
    (lambda d: d["vary"].update({"controller.horizon": {"uniform": [1, 2]}}),
     "vary.controller.horizon", "dotted path"),
    (lambda d: d["vary"].update({"plant.scale.Nope": {"uniform": [1, 2]}}),
     "vary.plant.scale.Nope", "unknown coefficient"),
    (lambda d: d["vary"].update({"sensors.state_noise.position_m": {"normal": [-1.0, 0.1]}}),
     "vary.sensors.state_noise.position_m", ">= 0"),
    (lambda d: d["base"].update(sensors={"state_noise": {"heading_deg": -1}}),
     "base.sensors.state_noise.heading_deg", ">= 0"),
    (lambda d: d["base"].update(navigation={"filter": "builtin"}),
     "base.navigation.filter", "has none"),
]


@pytest.mark.parametrize("edit,where,words", BAD, ids=[b[1] for b in BAD])
def test_bad_campaigns_are_refused_before_anything_runs(tmp_path: Path, edit: Any, where: str,
                                                        words: str) -> None:
    doc = campaign_doc()
    doc["vary"]["sensors.state_noise.position_m"] = {"uniform": [0.0, 0.5]}
    edit(doc)
    path = write_campaign(tmp_path, doc)
    with pytest.raises(cf.CampaignError) as info:
        cf.load_campaign(path)
    message = str(info.value)
    assert message.startswith(f"{path}: {where}"), message
    assert words in message, message


def test_the_shipped_campaigns_load() -> None:
    files = sorted(SHIPPED.glob("*.json"))
    assert [f.stem for f in files] == ["c1_currents", "g3_generated_surveys",
                                       "m1_model_mismatch", "n1_state_noise",
                                       "n2_state_noise_2m", "nps_auv2_r1", "r1_realistic",
                                       "remus100_r1", "s1_raw_sensors"]
    for path in files:
        c = cf.load_campaign(path)
        first = c.missions[0]
        vehicle = path.stem.removesuffix("_r1") if path.stem.endswith("_r1") else "c_auv4"
        assert first.name == ("survey" if first.generator is not None else f"{vehicle}_table2")
        assert c.guidance == ("los", "pp")
        assert len(cf.run_specs(c)) == 2 * c.draws * len(c.missions)


def test_a_mission_path_relative_to_the_campaign_file(tmp_path: Path) -> None:
    # the layout of the shared files: campaigns/x.json -> ../scenarios/c_auv4_table2.json
    (tmp_path / "scenarios").mkdir()
    (tmp_path / "campaigns").mkdir()
    (tmp_path / "scenarios" / "c_auv4_table2.json").write_text(TABLE2.read_text())
    doc = json.loads((SHIPPED / "m1_model_mismatch.json").read_text())
    doc["missions"] = ["../scenarios/c_auv4_table2.json"]
    path = tmp_path / "campaigns" / "m1.json"
    path.write_text(json.dumps(doc))
    c = cf.load_campaign(path, check_runs=False)
    assert Path(c.missions[0].file).resolve() == \
        (tmp_path / "scenarios" / "c_auv4_table2.json").resolve()


# ---- running -----------------------------------------------------------------------------------
def _run(tmp_path: Path, lib: Native, out: str, workers: int, draws: int = 3,
         resume: bool = False) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    path = write_campaign(tmp_path, campaign_doc(lib.real))
    c = dataclasses.replace(cf.load_campaign(path), draws=draws)
    summary = cmp.run_campaign(c, tmp_path / out, workers=workers, resume=resume, plots=False,
                               log=lambda s: None)
    return summary, campaign_summary.read_records(tmp_path / out / "runs.jsonl")


def _same(a: list[dict[str, Any]], b: list[dict[str, Any]]) -> bool:
    key = lambda r: r["key"]  # noqa: E731
    return [cr.comparable(r) for r in sorted(a, key=key)] == \
        [cr.comparable(r) for r in sorted(b, key=key)]


def test_results_are_the_same_whatever_the_workers(tmp_path: Path, lib: Native) -> None:
    s1, r1 = _run(tmp_path, lib, "one", workers=1)
    s2, r2 = _run(tmp_path, lib, "two", workers=2)
    assert len(r1) == len(r2) == 6
    assert _same(r1, r2)
    assert s1 == s2
    assert len({r["timing"]["pid"] for r in r2}) >= 1
    group = s1["groups"][0]
    assert group["runs"] == 3 and set(group["metrics"]) == set(campaign_summary.METRICS)
    values = [r["result"]["lag"]["max_abs"] for r in r1 if r["guidance"] == "los"]
    assert group["metrics"]["lag.max_abs"]["p90"] == pytest.approx(np.percentile(values, 90))
    # every run records the world it flew
    for r in r1:
        assert r["result"]["world"]["actuators"]["rudder_rate_deg_s"] == 10.0
        assert r["result"]["world"]["sensors"]["seed"] == r["world"]["sensors.seed"]
        assert r["result"]["world"]["plant"]["scale"]["D_quad"] == \
            r["world"]["plant.scale.D_quad"]


def test_resume_runs_only_what_is_missing(tmp_path: Path, lib: Native) -> None:
    _, first = _run(tmp_path, lib, "out", workers=1, draws=2)
    with (tmp_path / "out" / "runs.jsonl").open("a") as stream:
        stream.write('{"key": "cut sh')  # an interrupted write
    summary, records = _run(tmp_path, lib, "out", workers=1, draws=3, resume=True)
    assert len(records) == 6
    by_key = {r["key"]: r for r in records}
    for r in first:  # untouched, timing included: not run again
        assert by_key[r["key"]] == r
    fresh, fresh_records = _run(tmp_path, lib, "fresh", workers=1, draws=3)
    assert _same(records, fresh_records) and summary == fresh


def test_cli_refuses_a_bad_campaign_flies_s1_and_writes_the_outputs(tmp_path: Path,
                                                                    lib: Native) -> None:
    env_cmd = [sys.executable, "-m", "pyharness", "campaign"]
    broken = campaign_doc(lib.real, draws=2)
    broken["base"]["navigation"] = {"filter": "builtin"}  # and no raw sensors
    bad = subprocess.run([*env_cmd, str(write_campaign(tmp_path, broken, "broken.json")),
                          "--out", str(tmp_path / "b")], capture_output=True, text=True,
                         timeout=120)
    assert bad.returncode == 2 and "has none" in bad.stderr
    assert "Traceback" not in bad.stderr and not (tmp_path / "b").exists()
    # s1, raw sensors through the library's navigation filter: one draw of each law
    s1 = subprocess.run([*env_cmd, str(SHIPPED / "s1_raw_sensors.json"), "--out",
                         str(tmp_path / "s1"), "--draws", "1", "--workers", "1"],
                        capture_output=True, text=True, timeout=300)
    assert s1.returncode == 0, s1.stderr
    s1_summary = json.loads((tmp_path / "s1" / "summary.json").read_text())
    assert len(s1_summary["groups"]) == 2
    doc = campaign_doc(lib.real, draws=2)
    path = write_campaign(tmp_path, doc)
    ok = subprocess.run([*env_cmd, str(path), "--out", str(tmp_path / "o"), "--workers", "1"],
                        capture_output=True, text=True, timeout=300)
    assert ok.returncode == 0, ok.stderr
    names = {p.name for p in (tmp_path / "o").iterdir()}
    assert {"runs.jsonl", "summary.json", "report.txt"} <= names
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["campaign"] == "small" and len(summary["groups"]) == 2
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return
    assert {"lag_max_distribution.png", "lag_vs_parameters.png",
            "worst_trajectories.png"} <= names
    assert "inside the C loop" in (tmp_path / "o" / "report.txt").read_text()
