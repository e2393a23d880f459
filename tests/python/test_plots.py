"""The figures of a mission (pyharness.plots) for any mission of 2 or more waypoints, and the
mission command's outputs with and without matplotlib.

"Without matplotlib" is simulated in this process: ``sys.modules["matplotlib"] = None`` makes
every ``import matplotlib`` raise ImportError, as on an install without the ``plots`` extra.
"""

from __future__ import annotations

import json
import math
import sys
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyharness import paths, plots, runner
from pyharness.__main__ import main
from pyharness.mission import load_mission, parse_mission
from pyharness.native import Native

matplotlib = pytest.importorskip("matplotlib")

STEMS = sorted(stem for stem, _ in plots.FIGURES)


def _mission_doc(legs: list[tuple[float, float]], radius: float, speed: float,
                 current: float) -> dict[str, Any]:
    """A mission whose legs are (course deg, length m), scheduled at @p speed."""
    x = y = t = 0.0
    waypoints = [{"x": 0.0, "y": 0.0, "t": 0.0}]
    for course, length in legs:
        x += length * math.cos(math.radians(course))
        y += length * math.sin(math.radians(course))
        t += length / speed
        waypoints.append({"x": round(x, 3), "y": round(y, 3), "t": round(t, 2)})
    doc: dict[str, Any] = {"name": "random", "acceptance_radius": radius,
                           "waypoints": waypoints}
    if current > 0.0:
        doc["current"] = {"speed": current, "direction_deg": 30.0}
    return doc


def _names(directory: Path) -> list[str]:
    return sorted(p.stem for p in directory.glob("*.png"))


# ---- the windows come from the mission -----------------------------------------------------------
def test_table2_windows_are_the_papers_turn() -> None:
    mission = load_mission(paths.data_dir() / "c_auv4_table2.json")
    assert plots.turn_wps(mission) == (6, 7)  # the U-turn of Figs. 10, 11 and 13


def test_windows_of_a_straight_mission() -> None:
    two = parse_mission(json.dumps(_mission_doc([(0.0, 150.0)], 10.0, 1.6, 0.0)))
    assert plots.turn_wps(two) == (1, 2)
    three = parse_mission(json.dumps(_mission_doc([(0.0, 100.0), (0.0, 100.0)], 10.0, 1.6,
                                                  0.0)))
    assert plots.turn_wps(three) == (1, 2)


# ---- every figure for any mission ---------------------------------------------------------------
@settings(max_examples=10, suppress_health_check=[HealthCheck.too_slow])
@given(legs=st.lists(st.tuples(st.floats(-180.0, 180.0), st.floats(40.0, 90.0)),
                     min_size=1, max_size=19),
       radius=st.sampled_from([5.0, 10.0, 15.0]),
       speed=st.floats(1.2, 2.2), current=st.sampled_from([0.0, 0.2]),
       guidance=st.sampled_from(["los", "pp"]))
def test_every_figure_is_written_for_any_mission(legs: list[tuple[float, float]],
                                                 radius: float, speed: float, current: float,
                                                 guidance: str) -> None:
    """Random missions of 2-20 waypoints (short legs, any turns, late or early schedules):
    every figure is written and none is reported as failed."""
    mission = parse_mission(json.dumps(_mission_doc(legs, radius, speed, current)))
    run = runner.fly(mission, guidance)
    failed: list[str] = []
    with tempfile.TemporaryDirectory() as directory:
        written = plots.write_plots([run], Path(directory), log=failed.append)
        assert failed == []
        assert sorted(p.stem for p in written) == STEMS == _names(Path(directory))
        assert all(p.stat().st_size > 5_000 for p in written)


def test_a_figure_that_fails_is_one_line_and_the_others_are_written(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    mission = parse_mission(json.dumps(_mission_doc([(0.0, 80.0), (90.0, 80.0)], 10.0, 1.6,
                                                    0.0)))
    run = runner.fly(mission)

    def broken(plt: Any, runs: Any) -> Any:
        plt.figure()
        raise IndexError("list index out of range")

    figures = list(plots.FIGURES)
    figures[1] = (figures[1][0], broken)
    monkeypatch.setattr(plots, "FIGURES", tuple(figures))
    (tmp_path / f"{figures[1][0]}.png").write_text("a stale figure")
    failed: list[str] = []
    written = plots.write_plots([run], tmp_path, log=failed.append)
    assert failed == [f"figure {figures[1][0]}.png not drawn: IndexError: list index out of "
                      "range"]
    assert len(written) == len(figures) - 1
    assert _names(tmp_path) == sorted(s for s, _ in figures if s != figures[1][0])


# ---- the mission command ------------------------------------------------------------------------
def _mission_file(tmp_path: Path, legs: list[tuple[float, float]]) -> Path:
    path = tmp_path / "mine.json"
    path.write_text(json.dumps(_mission_doc(legs, 10.0, 1.6, 0.0)))
    return path


BOX = [(0.0, 100.0), (90.0, 100.0), (180.0, 100.0), (-90.0, 100.0)]


@pytest.mark.parametrize("legs", [[(20.0, 150.0)], BOX], ids=["2 waypoints", "5 waypoints"])
def test_cli_writes_every_figure_for_a_short_mission(
        tmp_path: Path, lib: Native, legs: list[tuple[float, float]],
        capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    code = main(["mission", str(_mission_file(tmp_path, legs)), "--real", lib.real,
                 "--guidance", "both", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 0, err
    assert _names(out) == STEMS
    assert err.strip().splitlines() == [
        f"wrote {out}/ (report.txt, results.json, 2 result files, samples.csv); "
        f"{len(STEMS)} figures in {out}/"]


def test_cli_without_matplotlib_writes_the_results_and_says_how(
        tmp_path: Path, lib: Native, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)   # import matplotlib: ImportError
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    out, figures = tmp_path / "out", tmp_path / "figures"
    code = main(["mission", str(_mission_file(tmp_path, BOX)), "--real", lib.real,
                 "--out", str(out), "--plots", str(figures), "--json",
                 str(tmp_path / "r.json"), "--quiet"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 0, err
    assert err == ["no figures: matplotlib is not installed (pip install 'pyharness[plots]')",
                   f"wrote {tmp_path / 'r.json'}; {out}/ (report.txt, results.json, 1 result "
                   "file, samples.csv)"]
    assert {p.name for p in out.iterdir()} == {
        "report.txt", "results.json", f"result_los_default_{lib.real}.json", "samples.csv"}
    assert json.loads((tmp_path / "r.json").read_text())["completed"] is True
    assert not list(out.glob("*.png")) and not figures.exists()


def test_cli_not_completed_keeps_exit_1_with_the_figures(
        tmp_path: Path, lib: Native, capsys: pytest.CaptureFixture[str]) -> None:
    doc = _mission_doc([(0.0, 120.0)], 10.0, 1.6, 0.0)
    doc["duration"] = 30.0   # stops long before WP2
    path = tmp_path / "short.json"
    path.write_text(json.dumps(doc))
    out = tmp_path / "out"
    code = main(["mission", str(path), "--real", lib.real, "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 1, err
    assert _names(out) == STEMS
    assert "mission not completed by" in err


# ---- the campaign command -----------------------------------------------------------------------
def test_campaign_without_matplotlib_says_so_and_does_not_claim_plots(
        tmp_path: Path, lib: Native, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    (tmp_path / "two.json").write_text(json.dumps(_mission_doc([(0.0, 120.0)], 10.0, 1.6, 0.0)))
    path = tmp_path / "c.json"
    path.write_text(json.dumps({"name": "tiny", "missions": ["two.json"], "guidance": ["los"],
                                "real": [lib.real], "draws": 1, "seed": 1,
                                "vary": {"plant.thrust_gain": {"uniform": [0.95, 1.05]}}}))
    out = tmp_path / "out"
    code = main(["campaign", str(path), "--out", str(out), "--workers", "1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 0, err
    assert "no plots: matplotlib is not installed (pip install 'pyharness[plots]')" in err
    assert err[-1] == f"wrote {out}/: runs.jsonl, summary.json, report.txt"
    assert {p.name for p in out.iterdir()} == {"runs.jsonl", "summary.json", "report.txt"}
