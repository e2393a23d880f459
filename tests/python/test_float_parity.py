"""Float parity on the host: the whole Table 2 mission (data/c_auv4_table2.json) flown by the
float library and by the double library through the C runner ``auvmpc_sim_run`` (via
``pyharness.runner``), for both presets and both guidance laws: the same waypoint sequence
(every waypoint reached, in the same order, the same pass-by flags, the same sequence of
active waypoints step by step), arrival times within 0.5 s of each other, and no non-finite
value in either run.

The test needs both real types in one process (pyharness loads them side by side). ctest
registers every file once per real type (AUVMPC_TEST_REALS): the comparison runs under the
``double`` registration and is skipped under ``float``; a plain ``pytest`` runs it once.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from pyharness import load, paths
from pyharness.mission import GUIDANCE_LAWS, PRESETS, library_limits, load_mission
from pyharness.runner import Run, fly

ARRIVAL_TOLERANCE = 0.5
"""s, the largest allowed difference between the float and the double arrival times."""
CASES = [(preset, law) for preset in PRESETS for law in GUIDANCE_LAWS]
IDS = [f"{law}-{preset}" for preset, law in CASES]

_REALS = [r.strip() for r in os.environ.get("AUVMPC_TEST_REALS", "double,float").split(",")
          if r.strip()]
pytestmark = pytest.mark.skipif(
    "double" not in _REALS,
    reason="float/double parity runs once, under the double registration of this file")


@pytest.fixture(scope="module")
def runs() -> dict[tuple[str, str, str], Run]:
    out = {}
    for real in ("double", "float"):
        mission = load_mission(paths.data_dir() / "c_auv4_table2.json",
                               library_limits(load(real)))
        for preset, law in CASES:
            out[(preset, law, real)] = fly(mission, law, preset, real)
    return out


def _waypoint_sequence(run: Run) -> list[int]:
    """The active waypoint of every step with repeats collapsed: the order of the targets."""
    active = run["active_waypoint"]
    keep = np.concatenate(([True], active[1:] != active[:-1]))
    return active[keep].tolist()


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_same_waypoint_sequence(runs: dict, case: tuple[str, str]) -> None:
    double, single = runs[case + ("double",)], runs[case + ("float",)]
    assert double.completed and single.completed
    assert _waypoint_sequence(single) == _waypoint_sequence(double)
    assert [a.wp for a in single.arrivals] == [a.wp for a in double.arrivals]
    assert all(a.actual is not None for a in double.arrivals + single.arrivals)
    assert [a.missed for a in single.arrivals] == [a.missed for a in double.arrivals]


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_arrival_times_within_half_a_second(runs: dict, case: tuple[str, str]) -> None:
    double, single = runs[case + ("double",)], runs[case + ("float",)]
    gaps = {a.wp: abs(a.actual - b.actual) for a, b in zip(single.arrivals, double.arrivals)}
    worst = max(gaps.values())
    assert worst <= ARRIVAL_TOLERANCE, \
        f"{case}: float and double arrivals differ by up to {worst:.2f} s: " \
        f"{ {wp: round(g, 2) for wp, g in gaps.items() if g > ARRIVAL_TOLERANCE} }"


@pytest.mark.parametrize("case", CASES, ids=IDS)
def test_no_non_finite_value(runs: dict, case: tuple[str, str]) -> None:
    for real in ("double", "float"):
        run = runs[case + (real,)]
        assert run.non_finite == 0 and run.out_of_bounds == 0 and run.plant_status == "ok"
        for name, values in run.data.items():
            if np.issubdtype(values.dtype, np.floating):
                assert np.all(np.isfinite(values)), f"{real}: {name}"
