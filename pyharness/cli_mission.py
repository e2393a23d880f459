"""Flies a mission file (docs/MISSION_FORMAT.md) with the C autopilot and reports arrival times.

The whole closed loop (autopilot and plant with current, RK4 at the 0.1 s control period) runs
in C, one auvmpc_sim_run per run; a run stops at the step that completes the mission. One run
per combination of --guidance x --preset x --real. The file is validated completely, and every
run prepared and checked by the library, before the first run starts: a mission that breaks a
rule exits with status 2 and one message "FILE: FIELD: RULE" on stderr (no traceback); a failure
of the library during a run, or a run that did not complete the mission (reach the last
waypoint within the duration), exits with status 1 (after writing every output); else 0.

FILE is a path, or the name of a shipped mission: data/c_auv4_table2.json, c_auv4_table2.json
and c_auv4_table2 find the shipped Table 2 mission from any directory when no such file is
there.

Printed: the arrival table (scheduled time, then actual time and lag of each run side by side;
wp 1 is the start, as in Table 2 of the paper) and per run the lag max/rms, cross-track rms/max,
autopilot step time median/p99 (the wall time of the whole autopilot step measured by the C
runner in this process), scheduler plans and infeasible plans.

Outputs:
  --json OUT   the result file(s) of docs/MISSION_FORMAT.md: a single run writes one result
               object; several runs write a JSON list of result objects, in the order of the
               report (each names its guidance, preset and real).
  --csv FILE   every sample of every run, one row per control step, with columns guidance,
               preset, real, then t_s, the state, the commands, references and solver telemetry
               (units in the column names; angles in rad; wp numbered from 1).
  --plots DIR  PNG figures of the paper's Sec. 3 (see pyharness.plots): fig04_10_trajectory,
               fig05_12_arrival_lags, fig06_propeller_rpm, fig07_surge_speed,
               fig08_heading_lag, fig09_rudders, fig11_rudders_turn, fig13_step_time;
               with several presets or real types a _<preset> / _<real> suffix per group.
               The zoom windows come from the mission: its sharpest turn, its largest lag.
               Needs matplotlib (pip install 'pyharness[plots]'): without it the results are
               still written and one line says so; a figure that cannot be drawn is one line
               on stderr. Neither changes the exit status.
  --out DIR    all of it into DIR: report.txt, results.json (as --json), one
               result_<guidance>_<preset>_<real>.json per run (a single result object each),
               samples.csv and the figures.

Examples:
  python -m pyharness mission data/c_auv4_table2.json --guidance both --preset both \\
      --out out/table2                                 # the README's main job
  pyharness mission c_auv4_table2 --real float --json result.json
  pyharness mission my_mission.json --plots figures/
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pyharness.mission import GUIDANCE_LAWS, PRESETS, MissionError, library_limits, load_mission
from pyharness.native import REAL_TYPES, AuvmpcError, load

HELP = "fly a mission file (e.g. Table 2) and report arrival times, plots, results"

EXIT_BAD_MISSION = 2
EXIT_RUN_FAILED = 1
EXIT_NOT_COMPLETED = 1


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the mission command."""
    parser.add_argument("mission", metavar="FILE", help="mission file (JSON), e.g. "
                        "data/c_auv4_table2.json")
    parser.add_argument("--guidance", choices=(*GUIDANCE_LAWS, "both"), default=None,
                        help="guidance law: los (line of sight), pp (pure pursuit) or both; "
                        "overrides the file's controller.guidance (default: the file's, "
                        "else los)")
    parser.add_argument("--preset", choices=(*PRESETS, "both"), default=None,
                        help="controller preset: default (this project's tuning), paper (the "
                        "seed paper's scheme as written) or both; overrides the file's "
                        "controller.preset (default: the file's, else default)")
    parser.add_argument("--real", choices=(*REAL_TYPES, "both"), default="double",
                        help="real type of the C library build to run (default: double)")
    parser.add_argument("--json", metavar="OUT", type=Path, default=None,
                        help="write the result file: one object for one run, a JSON list of "
                        "objects for several runs")
    parser.add_argument("--csv", metavar="FILE", type=Path, default=None,
                        help="write every sample of every run as CSV")
    parser.add_argument("--plots", metavar="DIR", type=Path, default=None,
                        help="write the PNG figures into DIR (needs matplotlib)")
    parser.add_argument("--out", metavar="DIR", type=Path, default=None,
                        help="write report.txt, results.json, result_<law>_<preset>_<real>.json,"
                        " samples.csv and the figures into DIR")
    parser.add_argument("--quiet", action="store_true", help="do not print the report")


def _choices(value: str | None, from_file: str | None, fallback: str,
             every: Sequence[str]) -> list[str]:
    if value == "both":
        return list(every)
    return [value or from_file or fallback]


# ---- CSV ---------------------------------------------------------------------------------------
CSV_COLUMNS: tuple[tuple[str, Any], ...] = (
    ("t_s", lambda d: d["t"]),
    ("x_m", lambda d: d["state"][:, 0]), ("y_m", lambda d: d["state"][:, 1]),
    ("psi_rad", lambda d: d["state"][:, 2]), ("u_mps", lambda d: d["state"][:, 3]),
    ("v_mps", lambda d: d["state"][:, 4]), ("r_radps", lambda d: d["state"][:, 5]),
    ("F_T_N", lambda d: d["inputs"][:, 0]), ("delta2_rad", lambda d: d["inputs"][:, 1]),
    ("delta4_rad", lambda d: d["inputs"][:, 2]), ("n_p_rpm", lambda d: d["rpm"]),
    ("psi_d_rad", lambda d: d["psi_d"]), ("chi_d_rad", lambda d: d["chi_d"]),
    ("u_d_mps", lambda d: d["surge_speed_d"]), ("F_Tn_N", lambda d: d["thrust_nominal"]),
    ("cross_track_m", lambda d: d["cross_track"]), ("residual", lambda d: d["residual"]),
    ("gmres_residual", lambda d: d["gmres_residual"]),
    ("current_north_mps", lambda d: d["current"][:, 0]),
    ("current_east_mps", lambda d: d["current"][:, 1]),
    ("step_time_us", lambda d: d["step_time_us"]),
)
CSV_INT_COLUMNS = ("switched", "missed", "schedule_updated", "schedule_feasible", "saturated",
                   "f_evaluations")


def write_csv(runs: Sequence[Any], path: Path) -> None:
    """One row per sample of every run (floats with 10 significant digits)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    header = ["guidance", "preset", "real", *(c for c, _ in CSV_COLUMNS), "active_wp",
              *CSV_INT_COLUMNS, "status", "solver_status"]
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        for run in runs:
            d = run.data
            floats = [[f"{v:.10g}" for v in np.asarray(get(d), dtype=np.float64).tolist()]
                      for _, get in CSV_COLUMNS]
            ints = [(d["active_waypoint"] + 1).tolist(),
                    *(d[name].tolist() for name in CSV_INT_COLUMNS)]
            names = run.status_names
            status = [names.get(int(s), "unknown") for s in d["status"].tolist()]
            solver = [names.get(int(s), "unknown") for s in d["solver_status"].tolist()]
            tag = (run.guidance, run.preset, run.real)
            for row in zip(*floats, *ints, status, solver):
                writer.writerow((*tag, *row))


def _write_json(path: Path, payload: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload, indent=1, allow_nan=False) + "\n")


def _write_figures(runs: Sequence[Any], directories: Sequence[Path]) -> list[str]:
    """Draws the figures into each of @p directories (pyharness.plots); what was written, for
    the "wrote" line. Without matplotlib none, and one line says how to install it."""
    from pyharness import plots
    wrote: list[str] = []
    expected = len(plots.FIGURES) * len({(r.preset, r.real) for r in runs})
    for directory in directories:
        try:
            figures = plots.write_plots(runs, directory)
        except plots.PlotsUnavailable as exc:
            print(f"no figures: {exc}", file=sys.stderr)
            return wrote
        count = f"{len(figures)}" if len(figures) == expected else \
            f"{len(figures)} of {expected}"
        wrote.append(f"{count} figures in {directory}/")
    return wrote


def run(args: argparse.Namespace) -> int:
    """Validates, prepares every run, flies them, then prints and writes the outputs."""
    from pyharness import report, runner

    reals = list(REAL_TYPES) if args.real == "both" else [args.real]
    try:
        limits = [library_limits(load(real)) for real in reals]
        tightest = min(limits, key=lambda lim: lim.waypoints_max)
        mission = load_mission(args.mission, tightest)
        laws = _choices(args.guidance, mission.controller.get("guidance"), "los", GUIDANCE_LAWS)
        presets = _choices(args.preset, mission.controller.get("preset"), "default", PRESETS)
        prepared = [runner.prepare(mission, law, preset, real)
                    for real in reals for preset in presets for law in laws]
    except MissionError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_BAD_MISSION

    from pyharness import preflight
    checked = preflight.texts([p.preflight for p in prepared if p.preflight is not None])
    if not args.quiet:  # before flying: what the vehicle can make of each leg
        print(checked, end="", flush=True)
    for p in prepared:
        if p.preflight is not None and p.preflight.warnings() and args.quiet:
            print(f"warning: pre-flight: {'; '.join(p.preflight.warnings())}", file=sys.stderr)
            break
    try:
        runs = runner.run_all(prepared)
    except AuvmpcError as exc:
        print(f"error: run failed: {exc}", file=sys.stderr)
        return EXIT_RUN_FAILED
    results = [report.result(r) for r in runs]
    for res, p in zip(results, prepared):  # the table each run was checked with
        if p.preflight is not None:
            res["preflight"] = p.preflight.to_json()
    text = report.text_report(runs, results)
    if not args.quiet:
        print(text, end="")
    payload: Any = results[0] if len(results) == 1 else results
    wrote: list[str] = []
    if args.json is not None:
        _write_json(args.json, payload)
        wrote.append(str(args.json))
    if args.csv is not None:
        write_csv(runs, args.csv)
        wrote.append(str(args.csv))
    if args.out is not None:
        out: Path = args.out
        out.mkdir(parents=True, exist_ok=True)
        (out / "report.txt").write_text(checked + text)
        _write_json(out / "results.json", payload)
        for run_, res in zip(runs, results):
            _write_json(out / f"result_{run_.guidance}_{run_.preset}_{run_.real}.json", res)
        write_csv(runs, out / "samples.csv")
        wrote.append(f"{out}/ (report.txt, results.json, {len(runs)} result file"
                     f"{'s' if len(runs) != 1 else ''}, samples.csv)")
    # the figures last, from the results already written: a figure that cannot be drawn is
    # one line on stderr, and changes neither the results nor the exit status
    wrote += _write_figures(runs, [d for d in (args.plots, args.out) if d is not None])
    if wrote:
        print(f"wrote {'; '.join(wrote)}", file=sys.stderr)
    incomplete = [f"{r['guidance']} {r['preset']} {r['real']}" for r in results
                  if not r["completed"]]
    if incomplete:
        print(f"error: mission not completed by: {', '.join(incomplete)}", file=sys.stderr)
        return EXIT_NOT_COMPLETED
    return 0
