"""Regression on the Table 2 mission (data/c_auv4_table2.json), flown through cffi exactly as
tests/c/test_mission.c flies it from C, for both guidance laws and both presets, on the real
type under test (AUVMPC_TEST_REALS): completion, arrival lags within the issue's thresholds,
commands inside the bounds, no non-finite value, agreement with the golden result files
tests/golden/table2_<law>_<preset>_<real>.json (tests/golden/regenerate.py rewrites them), the
result-file contract of docs/MISSION_FORMAT.md, and the command line's outputs.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pyharness import Native, paths
from pyharness.__main__ import main
from pyharness.mission import GUIDANCE_LAWS, PRESETS, library_limits, load_mission
from pyharness.report import result, text_report
from pyharness.runner import Run, fly

GOLDEN = paths.REPO_ROOT / "tests" / "golden"
MAX_LAG = {("default", "los"): 1.0, ("default", "pp"): 2.0,
           ("paper", "los"): 10.0, ("paper", "pp"): 10.0}
"""s, the issue's thresholds on every arrival lag."""
CASES = [(preset, law) for preset in PRESETS for law in GUIDANCE_LAWS]
IDS = [f"{law}-{preset}" for preset, law in CASES]


@pytest.fixture(scope="module")
def runs(lib: Native) -> dict[tuple[str, str], Run]:
    mission = load_mission(paths.data_dir() / "c_auv4_table2.json", library_limits(lib))
    return {(preset, law): fly(mission, law, preset, lib.real) for preset, law in CASES}


@pytest.fixture(scope="module")
def results(runs: dict[tuple[str, str], Run]) -> dict[tuple[str, str], dict[str, Any]]:
    return {key: result(run) for key, run in runs.items()}


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_completes_and_reaches_every_waypoint(runs: dict, case: tuple[str, str]) -> None:
    run = runs[case]
    assert run.completed and run.plant_status == "ok"
    assert [a.wp for a in run.arrivals] == list(range(2, 18))
    assert all(a.actual is not None for a in run.arrivals)
    # the run stops at the completing step, which records the last arrival
    assert run.t[-1] == pytest.approx(run.arrivals[-1].actual, abs=1e-3)


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_arrival_lags_within_the_thresholds(runs: dict, case: tuple[str, str]) -> None:
    run, limit = runs[case], MAX_LAG[case]
    late = {a.wp: round(a.lag, 2) for a in run.arrivals if a.lag is None or abs(a.lag) > limit}
    assert not late, f"{run.label}: lags beyond {limit} s at waypoints {late}"


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_commands_inside_the_bounds_and_everything_finite(runs: dict, results: dict,
                                                          case: tuple[str, str]) -> None:
    run = runs[case]
    assert run.out_of_bounds == 0 and run.non_finite == 0
    assert results[case]["inputs"]["within_bounds"]
    inputs = run["inputs"]
    for column, key in enumerate(("F_T", "delta2", "delta4")):
        lo, hi = run.bounds[key]
        assert lo <= inputs[:, column].min() and inputs[:, column].max() <= hi, key
    for name, values in run.data.items():
        if np.issubdtype(values.dtype, np.floating):
            assert np.all(np.isfinite(values)), name
    assert results[case]["non_finite_samples"] == {}
    json.dumps(results[case], allow_nan=False)  # the result file is strict JSON in any case


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_heading_reference_is_the_course_less_the_crab(runs: dict, case: tuple[str, str]) -> None:
    """psi_d = chi_d - beta at every NMPC step. Default preset (crab_from_current): beta the
    estimated current's crab angle at the planned speed, asin(c_perp / u_d) with c_perp the
    current to starboard of chi_d; paper: the measured sideslip asin(v / U) over ground."""
    run = runs[case]
    mask = run.update_mask()
    chi, psi_d = run["chi_d"][mask], run["psi_d"][mask]
    if case[0] == "default":
        c = run["current"][mask]
        across = -c[:, 0] * np.sin(chi) + c[:, 1] * np.cos(chi)
        beta = np.arcsin(np.clip(across / np.maximum(run["surge_speed_d"][mask], 0.05), -1, 1))
    else:
        x = run["state_estimate"][mask]
        speed = np.maximum(np.hypot(x[:, 3], x[:, 4]), 0.05)
        beta = np.arcsin(np.clip(x[:, 4] / speed, -1, 1))
    error = (psi_d - (chi - beta) + np.pi) % (2 * np.pi) - np.pi
    tol = 2e-5 if run.real == "float" else 1e-12
    assert np.max(np.abs(error)) < tol
    # the current of the Table 2 mission crabs the default's heading by up to asin(0.194 / u_d)
    assert np.max(np.abs(beta)) > 0.05


# ---- golden files ------------------------------------------------------------------------------
# Tolerances. Arrivals are recorded at control steps (dt = 0.1 s), so a rounding difference
# (another compiler, FMA contraction, libm) that moves a waypoint switch across a step boundary
# moves that arrival by a whole period; on one machine the runs are bitwise identical. Double
# allows one period, float (with 2^-24 rounding everywhere in the loop) two; measured, the float
# and double runs switch at the same steps. The lag statistics then follow exactly: for arrival
# vectors a, b, |max|a| - max|b|| and |rms(a) - rms(b)| are both <= max |a - b| (triangle
# inequality), so they get the same bound. Completion moves by as much, and with it the number
# of NMPC updates (one per period). The cross-track statistic is over the whole run: a shifted
# switch changes the leg the error is measured from for those periods, the vehicle travelling
# U dt < 0.26 m per period; rms within 2 % per period allowed, max within 0.5 m per period.
# Input ranges are extremes of a closed loop: within 1 % of each input's full range per period.
# Scheduler plans happen on a timer and at switches: at most 2 more or fewer per period.
PERIODS = {"double": 1, "float": 2}
TIME_SLACK = 1e-3  # s: a float time near 2500 s is represented to within 1.2e-4 s


def golden(law: str, preset: str, real: str) -> dict[str, Any]:
    path = GOLDEN / f"table2_{law}_{preset}_{real}.json"
    if not path.is_file():
        pytest.fail(f"no golden file {path}: run tests/golden/regenerate.py")
    return json.loads(path.read_text())


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_matches_the_golden_result(runs: dict, results: dict, case: tuple[str, str]) -> None:
    preset, law = case
    run, got = runs[case], results[case]
    want = golden(law, preset, run.real)
    periods = PERIODS[run.real]
    time_tol = periods * run.sampling_time + TIME_SLACK
    assert (got["mission"], got["guidance"], got["preset"], got["real"]) == \
        (want["mission"], want["guidance"], want["preset"], want["real"])
    assert got["completed"] == want["completed"]
    assert [a["wp"] for a in got["arrivals"]] == [a["wp"] for a in want["arrivals"]]
    for a, b in zip(got["arrivals"], want["arrivals"]):
        assert a["scheduled"] == b["scheduled"]
        assert (a["actual"] is None) == (b["actual"] is None), a["wp"]
        if a["actual"] is not None:
            assert abs(a["actual"] - b["actual"]) <= time_tol, (a, b)
    for key in ("max_abs", "rms"):
        assert abs(got["lag"][key] - want["lag"][key]) <= time_tol, key
    assert abs(got["solver"]["updates"] - want["solver"]["updates"]) <= periods + 1
    xt, xt_want = got["cross_track"], want["cross_track"]
    assert xt["rms"] == pytest.approx(xt_want["rms"], rel=0.02 * periods)
    assert abs(xt["max"] - xt_want["max"]) <= 0.5 * periods
    assert got["inputs"]["within_bounds"] == want["inputs"]["within_bounds"]
    for key, column in (("F_T", "F_T"), ("delta2_deg", "delta2"), ("delta4_deg", "delta4")):
        lo, hi = run.bounds[column]
        span = (hi - lo) * (180.0 / math.pi if key.endswith("_deg") else 1.0)
        for value, expected in zip(got["inputs"][key], want["inputs"][key]):
            assert abs(value - expected) <= 0.01 * span * periods, (key, value, expected)
    for key in ("updates", "infeasible"):
        assert abs(got["schedule"][key] - want["schedule"][key]) <= 2 * periods, key


# ---- the result-file contract ------------------------------------------------------------------
NUMBER = (int, float)
CONTRACT: dict[str, Any] = {
    "mission": str, "guidance": str, "preset": str, "real": str, "completed": bool,
    "arrivals": list,
    "lag": {"max_abs": NUMBER, "rms": NUMBER},
    "cross_track": {"rms": NUMBER, "max": NUMBER},
    "inputs": {"within_bounds": bool, "F_T": list, "delta2_deg": list, "delta4_deg": list},
    "solver": {"updates": int, "time_us": {"median": NUMBER, "p99": NUMBER, "max": NUMBER},
               "residual": {"median": NUMBER, "max": NUMBER}, "status": dict},
    "schedule": {"updates": int, "infeasible": int},
    "wall_s": NUMBER,
}
"""Every field docs/MISSION_FORMAT.md names, with its JSON type."""


def check_contract(document: Any, contract: dict[str, Any], where: str = "") -> None:
    for key, kind in contract.items():
        assert key in document, f"result file lacks {where}{key}"
        if isinstance(kind, dict):
            check_contract(document[key], kind, f"{where}{key}.")
        else:
            assert isinstance(document[key], kind), f"{where}{key}: {document[key]!r}"


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_result_file_fields(runs: dict, results: dict, case: tuple[str, str]) -> None:
    run, res = runs[case], results[case]
    check_contract(res, CONTRACT)
    assert (res["mission"], res["guidance"], res["preset"], res["real"]) == \
        ("c_auv4_table2", case[1], case[0], run.real)
    for entry, waypoint in zip(res["arrivals"], run.mission.waypoints[1:]):
        assert set(entry) >= {"wp", "scheduled", "actual", "lag"}
        assert entry["scheduled"] == waypoint.t
        # both rounded to 9 significant digits in the file (exact for a float32 time)
        assert entry["lag"] == pytest.approx(entry["actual"] - entry["scheduled"], abs=1e-5)
    for key in ("F_T", "delta2_deg", "delta4_deg"):
        lo, hi = res["inputs"][key]
        assert lo <= hi
    assert -15.0 - 1e-4 <= res["inputs"]["delta2_deg"][0]  # degrees, not radians
    assert res["inputs"]["delta2_deg"][1] > 1.0
    assert sum(res["solver"]["status"].values()) == res["solver"]["updates"]
    assert res["solver"]["updates"] == run.steps - 1  # all but the completing step
    t = res["solver"]["time_us"]
    assert 0.0 < t["median"] <= t["p99"] <= t["max"]
    assert res["schedule"]["updates"] > 0 and res["wall_s"] > 0.0


def test_text_report_lists_every_waypoint(runs: dict) -> None:
    text = text_report([runs[case] for case in CASES])
    lines = text.splitlines()
    for wp in range(1, 18):
        assert any(line.split()[:1] == [str(wp)] for line in lines), wp
    assert "LOS default" in text and "PP paper" in text and "lag max" in text


# ---- the command line --------------------------------------------------------------------------
def test_cli_writes_results_csv_and_plots(tmp_path: Path, lib: Native,
                                          capsys: pytest.CaptureFixture[str]) -> None:
    out_json, out_csv, plots = tmp_path / "r.json", tmp_path / "s.csv", tmp_path / "plots"
    argv = ["mission", str(paths.data_dir() / "c_auv4_table2.json"), "--guidance", "both",
            "--preset", "default", "--real", lib.real, "--json", str(out_json),
            "--csv", str(out_csv)]
    try:
        import matplotlib  # noqa: F401
        argv += ["--plots", str(plots)]
    except ImportError:
        plots = None
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "Arrival times" in printed and "LOS default" in printed and "PP default" in printed
    document = json.loads(out_json.read_text())
    assert isinstance(document, list) and [d["guidance"] for d in document] == ["los", "pp"]
    for res in document:
        check_contract(res, CONTRACT)
    with out_csv.open() as stream:
        reader = csv.reader(stream)
        header = next(reader)
        rows = sum(1 for _ in reader)
    assert header[:4] == ["guidance", "preset", "real", "t_s"]
    assert rows == sum(d["steps"] for d in document)
    if plots is not None:
        names = sorted(p.name for p in plots.glob("*.png"))
        assert names == sorted(f"{stem}.png" for stem in (
            "fig04_10_trajectory", "fig05_12_arrival_lags", "fig06_propeller_rpm",
            "fig07_surge_speed", "fig08_heading_lag", "fig09_rudders",
            "fig11_rudders_turn", "fig13_step_time"))
        assert all((plots / n).stat().st_size > 10_000 for n in names)
