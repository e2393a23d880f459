#!/usr/bin/env python3
"""Regenerates the golden result files of the Table 2 mission used by
tests/python/test_mission_table2.py: ``table2_<law>_<preset>_<real>.json``, one result file
(docs/MISSION_FORMAT.md) per guidance law (los, pp), preset (default, paper) and real type.

Run it after a change that is meant to move the results (e.g. a scheduler fix), review the
printed arrival changes, and commit the files with the change:

    AUVMPC_BUILD_DIR=build python tests/golden/regenerate.py            # both real types
    AUVMPC_BUILD_DIR=build python tests/golden/regenerate.py --real float

The files hold the whole result, wall times included; the test compares only what is
deterministic (arrivals, lags, cross-track, input ranges, counts), never the timings.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent.parent))  # the checkout's pyharness, without installing

from pyharness import paths  # noqa: E402
from pyharness.mission import GUIDANCE_LAWS, PRESETS, library_limits, load_mission  # noqa: E402
from pyharness.native import REAL_TYPES, load  # noqa: E402
from pyharness.report import result  # noqa: E402
from pyharness.runner import fly  # noqa: E402

MISSION = "c_auv4_table2.json"


def golden_path(law: str, preset: str, real: str) -> Path:
    """The golden file of one run."""
    return HERE / f"table2_{law}_{preset}_{real}.json"


def _changes(old: dict, new: dict) -> str:
    moved = [f"wp {b['wp']}: {a['actual']} -> {b['actual']}"
             for a, b in zip(old.get("arrivals", []), new["arrivals"])
             if a.get("actual") != b["actual"]]
    return "; ".join(moved) if moved else "arrivals unchanged"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--real", choices=(*REAL_TYPES, "both"), default="both")
    args = parser.parse_args(argv)
    reals = REAL_TYPES if args.real == "both" else (args.real,)
    for real in reals:
        mission = load_mission(paths.data_dir() / MISSION, library_limits(load(real)))
        for preset in PRESETS:
            for law in GUIDANCE_LAWS:
                res = result(fly(mission, law, preset, real))
                path = golden_path(law, preset, real)
                old = json.loads(path.read_text()) if path.is_file() else {}
                path.write_text(json.dumps(res, indent=1, allow_nan=False) + "\n")
                lag = res["lag"]
                print(f"{path.name}: completed {res['completed']}, max |lag| {lag['max_abs']} s, "
                      f"rms {lag['rms']} s; {_changes(old, res) if old else 'new file'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
