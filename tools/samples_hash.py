"""One SHA-256 over the samples of a fixed set of closed-loop runs: the check that a change
meant to keep behaviour (a refactor) kept it bit for bit.

The set: the Table 2 mission with both guidance laws, both presets and both real types; every
mission of ``--missions`` (both laws, default preset, double); and the first ``--draws`` draws of
every campaign of ``--campaigns`` (their worlds: noise, mismatch, raw sensors, currents), as the
campaign flies them. Every sample field but the step's wall time enters the hash, as the raw
bytes of its numpy array, in a fixed order. Prints one line per run (its own hash) with
``--verbose``, and the total last.

    python tools/samples_hash.py --missions DIR --campaigns DIR [--draws 2] [--verbose]

Libraries: those of ``$AUVMPC_BUILD_DIR`` (or the checkout's build/), as the harness finds them.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from pyharness import campaign_file, campaign_runs  # noqa: E402
from pyharness import mission as mission_mod  # noqa: E402
from pyharness import runner  # noqa: E402

SKIP = {"step_time_us"}


def run_digest(run: runner.Run) -> str:
    h = hashlib.sha256()
    for name in sorted(run.data):
        if name in SKIP:
            continue
        h.update(name.encode())
        h.update(run.data[name].tobytes())
    return h.hexdigest()


def runs(missions: Path | None, campaigns: Path | None, draws: int):
    table2 = mission_mod.load_mission(REPO / "data" / "c_auv4_table2.json")
    for real in ("double", "float"):
        for preset in ("default", "paper"):
            for law in ("los", "pp"):
                yield (f"table2/{law}/{preset}/{real}",
                       lambda m=table2, l=law, p=preset, r=real: runner.fly(m, l, p, r))
    if missions is not None:
        for path in sorted(missions.glob("*.json")):
            mission = mission_mod.load_mission(path)
            for law in ("los", "pp"):
                yield (f"{path.stem}/{law}", lambda m=mission, l=law: runner.fly(m, l))
    if campaigns is not None:
        for path in sorted(campaigns.glob("*.json")):
            camp = campaign_file.load_campaign(path, check_runs=False)
            for spec in campaign_file.run_specs(camp):
                if spec["draw"] < draws:
                    yield (f"{path.stem}/{spec['key']}",
                           lambda s=spec: campaign_runs.fly_spec(s))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--missions", type=Path, default=None)
    parser.add_argument("--campaigns", type=Path, default=None)
    parser.add_argument("--draws", type=int, default=2)
    parser.add_argument("--verbose", action="store_true")
    parser.add_argument("--json", type=Path, default=None, help="write each run's hash here")
    args = parser.parse_args()
    total = hashlib.sha256()
    each: dict[str, str] = {}
    for key, fly in runs(args.missions, args.campaigns, args.draws):
        digest = run_digest(fly())
        each[key] = digest
        total.update(key.encode())
        total.update(digest.encode())
        if args.verbose:
            print(f"{digest[:16]}  {key}", flush=True)
    if args.json is not None:
        args.json.write_text(json.dumps(each, indent=1, sort_keys=True) + "\n")
    print(f"{total.hexdigest()}  {len(each)} runs")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
