"""The command line (issue 13): the console script's program, --version, every subcommand's
--help with an example and the exit statuses (0 done, 1 mission not completed, 2 bad input);
a mission's model given as a path to a parameter file; shipped missions found by name from any
directory; model-demo's numbers derived from the vehicle given."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from pyharness import Native, __version__, paths
from pyharness.__main__ import COMMANDS, build_parser, main
from pyharness.mission import MissionError, load_mission
from pyharness.model import Model
from pyharness.params import read_document

TABLE2 = paths.data_dir() / "c_auv4_table2.json"


def harness(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(paths.REPO_ROOT)}
    return subprocess.run([sys.executable, "-m", "pyharness", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as raised:
        main(["--version"])
    assert raised.value.code == 0
    assert __version__ in capsys.readouterr().out
    cmake = (paths.REPO_ROOT / "CMakeLists.txt").read_text()
    assert f"project(auvmpc VERSION {__version__} " in cmake


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_subcommand_help_has_an_example_and_the_exit_codes(
        command: str, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as raised:
        main([command, "--help"])
    assert raised.value.code == 0
    text = capsys.readouterr().out
    assert "Example" in text and f"pyharness {command}" in text, text
    for line in ("0  done", "1  not done", "2  bad input"):
        assert line in text


def test_campaign_help_gives_one_status_for_a_run_that_does_not_complete(
        capsys: pytest.CaptureFixture[str]) -> None:
    """Its description and the shared epilog agree: such runs are results, exit 0."""
    with pytest.raises(SystemExit):
        main(["campaign", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "0 when every run was flown, also when some did not complete their mission" in text
    assert "0 done (campaign: every run flown; runs that did not complete their mission are " \
        "results" in text
    assert "1 not done: the mission command's mission not completed" in text


def test_top_level_help_lists_examples_and_exit_codes() -> None:
    text = build_parser().format_help()
    assert "examples:" in text and "exit status:" in text and "--version" in text


def test_bad_input_exits_2_and_an_incomplete_mission_exits_1(tmp_path: Path, lib: Native) -> None:
    bad_params = tmp_path / "broken.json"
    bad_params.write_text("{")
    proc = harness("model-demo", "--params", str(bad_params), "--real", lib.real, cwd=tmp_path)
    assert proc.returncode == 2 and "not valid JSON" in proc.stderr, proc.stderr
    short = json.loads(TABLE2.read_text())
    short["duration"] = 100.0  # WP 2 is due at 187 s
    (tmp_path / "short.json").write_text(json.dumps(short))
    proc = harness("mission", "short.json", "--real", lib.real, "--json", "r.json",
                   cwd=tmp_path)
    assert proc.returncode == 1, proc.stderr
    assert "mission not completed" in proc.stderr
    assert json.loads((tmp_path / "r.json").read_text())["completed"] is False  # still written


def test_shipped_mission_by_name_from_another_directory(tmp_path: Path, lib: Native) -> None:
    for given in ("data/c_auv4_table2.json", "c_auv4_table2"):
        proc = harness("mission", given, "--real", lib.real, "--quiet", "--json", "r.json",
                       cwd=tmp_path)
        assert proc.returncode == 0, proc.stderr
        assert json.loads((tmp_path / "r.json").read_text())["completed"]


# ---- a user's own vehicle ----------------------------------------------------------------------
def own_vehicle(folder: Path, **changes: Any) -> Path:
    document = read_document()
    document.update(changes)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "remus100.json"
    path.write_text(json.dumps(document))
    return path


def test_model_as_a_path_relative_to_the_mission(tmp_path: Path, lib: Native) -> None:
    vehicle = own_vehicle(tmp_path / "vehicles", m=600.0)
    mission = json.loads(TABLE2.read_text())
    mission["model"] = "vehicles/remus100.json"
    (tmp_path / "missions").mkdir()
    file = tmp_path / "missions" / "m.json"
    mission["model"] = "../vehicles/remus100.json"
    file.write_text(json.dumps(mission))
    loaded = load_mission(file)
    assert loaded.model_path() == vehicle.resolve()
    from pyharness.runner import prepare
    assert float(prepare(loaded, "los", "default", lib.real).model.p.m) == 600.0
    # the message names the path as given, once, with no doubled suffix
    mission["model"] = "../vehicles/remus100.json.missing"
    file.write_text(json.dumps(mission))
    with pytest.raises(MissionError) as info:
        load_mission(file)
    assert info.value.field == "model" and ".json.json" not in str(info.value)
    assert "unknown model '../vehicles/remus100.json.missing'" in info.value.rule


def test_data_dir_elsewhere_keeps_the_shipped_missions(tmp_path: Path, lib: Native,
                                                       monkeypatch: pytest.MonkeyPatch) -> None:
    own_vehicle(tmp_path / "mine", Iz=400.0)
    monkeypatch.setenv(paths.DATA_DIR_ENV, str(tmp_path / "mine"))
    mission = json.loads(TABLE2.read_text())
    mission["model"] = "remus100"  # a name from $AUVMPC_DATA_DIR
    file = tmp_path / "m.json"
    file.write_text(json.dumps(mission))
    assert load_mission(file).model_path() == tmp_path / "mine" / "remus100.json"
    assert load_mission(TABLE2).model == "c_auv4_surrogate"  # the shipped one still resolves
    proc = harness("mission", "data/c_auv4_table2.json", "--real", lib.real, "--quiet",
                   cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr


def test_model_demo_derives_its_numbers_from_the_vehicle(tmp_path: Path, lib: Native) -> None:
    from types import SimpleNamespace
    from pyharness.cli_model_demo import settings_for
    none = SimpleNamespace(thrusts=None, cruise_speed=None, rudder_deg=None)
    shipped = settings_for(Model(lib), none)
    assert shipped.thrusts[0] == pytest.approx(50.0, abs=0.1)
    assert shipped.thrusts[-1] == pytest.approx(249.8)
    assert shipped.cruise_speed == pytest.approx(1.8)
    assert shipped.rudder_deg == pytest.approx(15.0)
    bounds = {"F_T": [-100.0, 100.0], "delta2_deg": [-20.0, 20.0], "delta4_deg": [-25.0, 25.0]}
    small = own_vehicle(tmp_path, bounds=bounds)
    demo = settings_for(Model(lib, small), none)
    assert demo.thrusts == pytest.approx([20.0, 40.0, 60.0, 80.0, 100.0])
    assert demo.rudder_deg == pytest.approx(20.0)
    assert demo.cruise_speed < shipped.cruise_speed
    proc = harness("model-demo", "--params", str(small), "--real", lib.real, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "turning circle at +-20 deg" in proc.stdout and "100.0" in proc.stdout


def test_a_missing_file_lists_the_shipped_names(tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str]) -> None:
    """One line naming what can be flown instead (from the data directories)."""
    from pyharness.mission_files import known_campaigns, known_missions
    assert "c_auv4_table2" in known_missions() and "m1_model_mismatch" in known_campaigns()
    assert "c_auv4_surrogate" not in known_missions()  # a vehicle, not a mission
    for command, kind, names in (("mission", "missions", known_missions()),
                                 ("campaign", "campaigns", known_campaigns())):
        assert main([command, "nonexist"]) == 2
        assert capsys.readouterr().err == (f"error: nonexist: (file): file not found "
                                           f"(shipped {kind}: {', '.join(names)})\n")
