"""The outputs of a campaign (docs/WORLD_AND_CAMPAIGN.md): summary.json's object from the
records, the tables of the report and of docs/RESULTS.md, runs.jsonl read back, the timing split
between the C loop and the rest, and report.txt. Used by :func:`pyharness.campaign.run_campaign`
and the campaign plots."""

from __future__ import annotations

import json
import sys
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, Optional

import numpy as np

from pyharness.campaign_file import Campaign

METRICS = ("lag.max_abs", "lag.rms", "cross_track.rms", "rudder.rate_rms_deg_s",
           "rudder.straight_rms_deg", "heading_overshoot_deg.max")


# ---- summary -----------------------------------------------------------------------------------
def metric(result: Mapping[str, Any], name: str) -> Optional[float]:
    """A dotted metric of a result ("lag.max_abs"), None if absent or null."""
    value: Any = result
    for part in name.split("."):
        if not isinstance(value, Mapping) or part not in value:
            return None
        value = value[part]
    return None if value is None or isinstance(value, bool) else float(value)


def _stats(values: list[float]) -> dict[str, Optional[float]]:
    if not values:
        return {"median": None, "p90": None, "max": None}
    array = np.asarray(values, dtype=np.float64)
    return {"median": float(np.percentile(array, 50)), "p90": float(np.percentile(array, 90)),
            "max": float(np.max(array))}


def _troubled(result: Mapping[str, Any]) -> bool:
    counts = dict(result.get("solver", {}).get("status", {}))
    counts.update(result.get("step_status", {}))
    return any(counts.get(name, 0) > 0 for name in ("recovered", "diverged"))


def group_stats(members: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The counts and metrics of a group of records (a summary.json group without its names)."""
    results = [m["result"] for m in members]
    return {
        "runs": len(members),
        "completed": sum(1 for r in results if r.get("completed")),
        "weaves": sum(1 for r in results if r.get("weave")),
        "recovered_or_diverged": sum(1 for r in results if _troubled(r)),
        "metrics": {name: _stats([v for v in (metric(r, name) for r in results)
                                  if v is not None]) for name in METRICS},
    }


def summarise(campaign: Campaign, records: Iterable[Mapping[str, Any]]) -> dict[str, Any]:
    """summary.json's object (groups sorted by mission, guidance, preset, real), with the results
    per mission class and against each drawn generator parameter
    (:mod:`pyharness.campaign_breakdown`)."""
    from pyharness import campaign_breakdown  # built on this module's statistics
    ordered = sorted(records, key=lambda r: r["key"])
    classes = {entry.name: entry.mission_class for entry in campaign.missions}
    groups: dict[tuple[str, str, str, str], list[Mapping[str, Any]]] = {}
    for record in ordered:
        group = (record["mission"], record["guidance"], record["preset"], record["real"])
        groups.setdefault(group, []).append(record)
    out = []
    for (mission, law, preset, real), members in sorted(groups.items()):
        out.append({
            "mission": mission, "guidance": law, "preset": preset, "real": real,
            **group_stats(members),
            "worst": [{"draw": m["draw"], "lag.max_abs": metric(m["result"], "lag.max_abs")}
                      for m in sorted(members, key=lambda m: (
                          -(metric(m["result"], "lag.max_abs") or math.inf), m["draw"]))[:3]],
            "class": classes.get(mission, "file"),
        })
    return {"campaign": campaign.name, "draws": campaign.draws, "seed": campaign.seed,
            "file": campaign.file, "description": campaign.description,
            "vary": {k: {kind: list(p)} for k, (kind, p) in campaign.vary.items()},
            "base": campaign.base, "groups": out,
            **campaign_breakdown.breakdown(campaign, ordered)}


def _value(value: Optional[float], fmt: str = ".2f") -> str:
    return "-" if value is None else format(value, fmt)


def trio(stats: Mapping[str, Optional[float]]) -> str:
    """median / p90 / max, as the tables write them."""
    return f"{_value(stats['median'])} / {_value(stats['p90'])} / {_value(stats['max'])}"


def group_table(rows: Sequence[tuple[str, Mapping[str, Any]]]) -> list[str]:
    """The table of report.txt: one row per (label, group stats)."""
    head = (f"{'group':<28} {'runs':>4} {'done':>4} {'weave':>5} {'rec/div':>7} "
            f"{'max|lag| s med/p90/max':>23} {'lag rms p90':>11} {'xtrack rms p90':>14} "
            f"{'rate rms p90':>12} {'straight p90':>12} {'overshoot max':>13}")
    lines = [head, f"{'':<28} {'':>4} {'':>4} {'':>5} {'':>7} {'':>23} {'s':>11} {'m':>14} "
                   f"{'deg/s':>12} {'deg':>12} {'deg':>13}", "-" * len(head)]
    for label, g in rows:
        m = g["metrics"]
        lines.append(
            f"{label:<28} {g['runs']:>4} {g['completed']:>4} {g['weaves']:>5} "
            f"{g['recovered_or_diverged']:>7} {trio(m['lag.max_abs']):>23} "
            f"{_value(m['lag.rms']['p90']):>11} {_value(m['cross_track.rms']['p90']):>14} "
            f"{_value(m['rudder.rate_rms_deg_s']['p90']):>12} "
            f"{_value(m['rudder.straight_rms_deg']['p90']):>12} "
            f"{_value(m['heading_overshoot_deg.max']['max'], '.1f'):>13}")
    return lines


def label(group: Mapping[str, Any]) -> str:
    """"LOS default double": a group's guidance, preset and real type."""
    return f"{group['guidance'].upper()} {group['preset']} {group['real']}"


def summary_table(summary: Mapping[str, Any]) -> list[str]:
    """The per-group table of report.txt and of docs/RESULTS.md."""
    return group_table([(f"{g['mission']} {label(g)}", g) for g in summary["groups"]])


def markdown_table(summary: Mapping[str, Any]) -> list[str]:
    """The summary as a Markdown table (median / p90 / max of each metric)."""
    def f(value: Optional[float]) -> str:
        return "-" if value is None else f"{value:.2f}"

    def trio(stats: Mapping[str, Optional[float]]) -> str:
        return f"{f(stats['median'])} / {f(stats['p90'])} / {f(stats['max'])}"

    lines = ["| guidance | runs | completed | weaves | rec./div. | max abs lag (s) | lag rms (s) "
             "| cross-track rms (m) | rudder rate rms (deg/s) | straight rms (deg) "
             "| overshoot max (deg) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for g in summary["groups"]:
        m = g["metrics"]
        lines.append(f"| {g['guidance'].upper()} | {g['runs']} | {g['completed']} | "
                     f"{g['weaves']} | {g['recovered_or_diverged']} | {trio(m['lag.max_abs'])} | "
                     f"{trio(m['lag.rms'])} | {trio(m['cross_track.rms'])} | "
                     f"{trio(m['rudder.rate_rms_deg_s'])} | "
                     f"{trio(m['rudder.straight_rms_deg'])} | "
                     f"{trio(m['heading_overshoot_deg.max'])} |")
    return lines


# ---- outputs -----------------------------------------------------------------------------------
def read_records(path: Path) -> list[dict[str, Any]]:
    """The records of a runs.jsonl (a line cut short by an interrupted run is ignored)."""
    records: list[dict[str, Any]] = []
    if not path.is_file():
        return records
    for line in path.read_text().splitlines():
        try:
            record = json.loads(line)
        except ValueError:
            continue
        if isinstance(record, dict) and "key" in record and "result" in record:
            records.append(record)
    return records


def progress_bar(total: int, initial: int) -> Any:
    try:
        from tqdm import tqdm
    except ImportError:
        return None
    return tqdm(total=total, initial=initial, unit="run", desc="campaign",
                disable=not sys.stderr.isatty(), dynamic_ncols=True)


def timing(records: Sequence[Mapping[str, Any]]) -> dict[str, float]:
    """Time inside the C loop (auvmpc_sim_run) against the whole run function, summed."""
    total = sum(r.get("timing", {}).get("total_s", 0.0) for r in records)
    c = sum(r.get("timing", {}).get("c_s", 0.0) for r in records)
    return {"runs": len(records), "run_function_s": total, "c_loop_s": c,
            "c_fraction": c / total if total > 0 else math.nan}


def text_report(summary: Mapping[str, Any], records: Sequence[Mapping[str, Any]],
                wall_s: float, workers: str) -> str:
    t = timing(records)
    lines = [f"campaign {summary['campaign']} ({summary['file']}): {summary['draws']} draws, "
             f"seed {summary['seed']}", summary.get("description") or "",
             f"vary: {', '.join(summary['vary']) or '(nothing: draws differ in sensor noise)'}",
             f"base: {json.dumps(summary['base'])}", "",
             "Per group: completed runs, weaving runs (straight-leg rudder rms > 1 deg), runs "
             "where the solver recovered or diverged, and over the runs: max |lag| median / p90 "
             "/ max, p90 of lag rms, cross-track rms, rudder rate rms and straight-leg rudder "
             "rms, max heading overshoot.", *summary_table(summary), ""]
    for g in summary["groups"]:
        worst = ", ".join(f"draw {w['draw']} ({w['lag.max_abs']:.1f} s)"
                          if w["lag.max_abs"] is not None else f"draw {w['draw']} (no arrival)"
                          for w in g["worst"])
        lines.append(f"worst {g['mission']} {label(g)}: {worst}")
    from pyharness import campaign_breakdown  # built on this module's tables
    lines += ["", *campaign_breakdown.report_lines(summary)]
    lines += [f"{t['runs']} runs in this summary; this invocation {wall_s:.1f} s wall on "
              f"{workers}; inside the C loop (auvmpc_sim_run, timed by the run function around "
              f"the call) {t['c_loop_s']:.1f} s of {t['run_function_s']:.1f} s in the run "
              f"function ({100.0 * t['c_fraction']:.1f} %)"]
    return "\n".join(lines) + "\n"
