"""Tunes one weight: the LOS heading weight of the NMPC (controller.weights.stage[2], the
default preset's 80; the paper's is 10), flown on the Table 2 mission for a few values, with the
arrival lag at every waypoint plotted side by side (one bar per value) and a table printed.

    python examples/tune_weight.py                          # 10, 40, 80, 120
    python examples/tune_weight.py --values 20 80 --real float --out lags.png

Runs wherever pyharness is installed (pip install ., or a checkout on PYTHONPATH) and needs
matplotlib (the plots extra). ctest runs it as example.tune_weight.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pyharness import paths, report, runner
from pyharness.mission import parse_mission


def fly(document: dict, stage_psi: float, real: str) -> dict:
    """The result of Table 2 with LOS, the default preset, and Q_psi = @p stage_psi."""
    doc = json.loads(json.dumps(document))
    # the preset's own stage weights (from the C library), with the heading entry replaced
    preset = runner.prepare(parse_mission(json.dumps(doc), "table2"), "los", "default", real)
    stage = [float(w) for w in preset.settings.solver.weights.stage]
    stage[2] = stage_psi
    doc["controller"] = {"weights": {"stage": stage}}
    mission = parse_mission(json.dumps(doc), f"table2 (Q_psi {stage_psi:g})")
    run = runner.execute(runner.prepare(mission, "los", "default", real), rpm=False)
    return report.result(run)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--values", type=float, nargs="+", default=[10.0, 40.0, 80.0, 120.0],
                        help="values of the heading weight Q_psi to fly")
    parser.add_argument("--real", choices=("double", "float"), default="double")
    parser.add_argument("--out", type=Path, default=Path("tune_weight_lags.png"),
                        help="the figure (PNG)")
    args = parser.parse_args()

    document = json.loads((paths.data_dir() / "c_auv4_table2.json").read_text())
    results = {value: fly(document, value, args.real) for value in args.values}

    waypoints = [a["wp"] for a in next(iter(results.values()))["arrivals"]]
    print(f"{'Q_psi':>6} {'completed':>9} {'max |lag| s':>11} {'rms lag s':>9}")
    for value, res in results.items():
        print(f"{value:6g} {str(res['completed']):>9} {res['lag']['max_abs']:11.2f} "
              f"{res['lag']['rms']:9.2f}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    fig, ax = plt.subplots(figsize=(10, 4))
    width = 0.8 / len(results)
    for i, (value, res) in enumerate(results.items()):
        lags = [np.nan if a["lag"] is None else a["lag"] for a in res["arrivals"]]
        ax.bar(np.arange(len(waypoints)) + (i - (len(results) - 1) / 2) * width, lags, width,
               label=f"Q_psi = {value:g}")
    ax.set_xticks(np.arange(len(waypoints)), [str(w) for w in waypoints])
    ax.set_xlabel("waypoint")
    ax.set_ylabel("arrival lag, s")
    ax.set_title(f"Table 2, LOS, default preset, {args.real}: heading weight")
    ax.axhline(0.0, color="black", linewidth=0.5)
    ax.legend()
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=100)
    print(f"wrote {args.out}")
    return 0 if all(res["completed"] for res in results.values()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
