"""Figures of a campaign (matplotlib, Agg, PNG), for a control engineer to read at a glance:

* ``lag_max_distribution.png``: distribution of max |lag| per guidance law (histogram of each
  group, median and p90 marked);
* ``lag_vs_parameters.png``: max |lag| against each varied field, one panel per field;
* ``lag_by_mission_class.png``: max |lag| per mission class ("file", or the generator), one box
  per class and guidance / preset / real;
* ``lag_vs_generated_parameters.png`` (campaigns with generated missions that draw a
  parameter): max |lag| against each drawn generator parameter, one scatter panel per
  parameter (a per-leg one by its smallest and largest value of the run, as report.txt bins it);
* ``worst_trajectories.png``: the trajectories of the worst draws of each guidance law
  (re-flown in this process: a run depends on its spec only), each with its waypoints.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Optional

import numpy as np

from pyharness.campaign_breakdown import parameter_values, record_class
from pyharness.campaign_file import Campaign
from pyharness.campaign_runs import fly_spec
from pyharness.campaign_summary import metric
from pyharness.plots import pyplot

COLORS = {"los": "tab:blue", "pp": "tab:orange"}
WORST_PER_LAW = 2

Groups = dict[tuple[str, str, str], list[Mapping[str, Any]]]


def _lag(record: Mapping[str, Any]) -> Optional[float]:
    return metric(record["result"], "lag.max_abs")


def _save(plt: Any, fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _panels(plt: Any, count: int) -> tuple[Any, Any]:
    cols = min(4, count)
    rows = math.ceil(count / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.8 * rows), squeeze=False)
    for ax in axes.ravel()[count:]:
        ax.set_visible(False)
    return fig, axes.ravel()


def _distribution(plt: Any, campaign: Campaign, groups: Groups, out: Path) -> Path:
    fig, ax = plt.subplots(figsize=(8, 4.5))
    every = [v for rs in groups.values() for v in (_lag(r) for r in rs) if v is not None]
    bins = np.linspace(0.0, max(every + [1.0]) * 1.05, 30)
    for (law, preset, real), rs in groups.items():
        values = np.array([v for v in (_lag(r) for r in rs) if v is not None])
        if values.size == 0:
            continue
        color = COLORS.get(law)
        ax.hist(values, bins=bins, histtype="step", linewidth=1.6, color=color,
                label=f"{law.upper()} {preset} {real} (n={values.size})")
        for q, style in ((50, "-"), (90, "--")):
            ax.axvline(float(np.percentile(values, q)), color=color, linestyle=style,
                       linewidth=0.9)
    ax.set_xlabel("max |arrival lag| over the mission (s)   (vertical: median solid, p90 dashed)")
    ax.set_ylabel("runs")
    ax.set_title(f"{campaign.name}: max |lag| per guidance law, {campaign.draws} draws")
    ax.legend()
    return _save(plt, fig, out / "lag_max_distribution.png")


def _scatter(ax: Any, groups: Groups, value_of: Any) -> None:
    """max |lag| against value_of(record) (a number, a string, or None: not shown), one colour
    per group; strings on a categorical axis."""
    points = [(key, value_of(r), _lag(r)) for key, rs in groups.items() for r in rs]
    points = [(k, x, y) for k, x, y in points if x is not None and y is not None]
    names = sorted({x for _, x, _ in points if isinstance(x, str)})
    for key in groups:
        mine = [((names.index(x) if isinstance(x, str) else x), y) for k, x, y in points
                if k == key]
        if mine:
            x, y = zip(*mine)
            ax.scatter(x, y, s=6, alpha=0.6, color=COLORS.get(key[0]),
                       label=f"{key[0].upper()} {key[1]} {key[2]}")
    if names:
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, fontsize=7)


def _against_world(plt: Any, campaign: Campaign, groups: Groups,
                   records: Sequence[Mapping[str, Any]], out: Path) -> Optional[Path]:
    fields = sorted({k for r in records for k in r["world"] if k != "sensors.seed"})
    if not fields:
        return None
    fig, axes = _panels(plt, len(fields))
    for ax, name in zip(axes, fields):
        _scatter(ax, groups, lambda r, n=name: (r["world"].get(n) if isinstance(
            r["world"].get(n), (int, float)) else None))
        ax.set_xlabel(name, fontsize=8)
        ax.set_ylabel("max |lag| (s)", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{campaign.name}: max |lag| against each varied field")
    return _save(plt, fig, out / "lag_vs_parameters.png")


def _by_class(plt: Any, campaign: Campaign, records: Sequence[Mapping[str, Any]],
              out: Path) -> Path:
    classes = {entry.name: entry.mission_class for entry in campaign.missions}
    boxes: dict[tuple[str, str, str, str], list[float]] = {}
    for r in records:
        lag = _lag(r)
        if lag is not None:
            key = (record_class(r, classes), r["guidance"], r["preset"], r["real"])
            boxes.setdefault(key, []).append(lag)
    fig, ax = plt.subplots(figsize=(max(6.0, 1.1 * len(boxes) + 2.0), 4.5))
    keys = sorted(boxes)
    if keys:
        parts = ax.boxplot([boxes[k] for k in keys], patch_artist=True)
        for patch, key in zip(parts["boxes"], keys):
            patch.set_facecolor(COLORS.get(key[1], "tab:gray"))
            patch.set_alpha(0.5)
        ax.set_xticks(range(1, len(keys) + 1))
        ax.set_xticklabels([f"{k[0]}\n{k[1].upper()} {k[2]}\n{k[3]} (n={len(boxes[k])})"
                            for k in keys], fontsize=7)
    ax.set_ylabel("max |arrival lag| over the mission (s)")
    ax.set_title(f"{campaign.name}: max |lag| per mission class")
    return _save(plt, fig, out / "lag_by_mission_class.png")


def _against_generated(plt: Any, campaign: Campaign, summary: Mapping[str, Any],
                       records: Sequence[Mapping[str, Any]], out: Path) -> Optional[Path]:
    items = [(p["mission"], p["parameter"], p["unit"]) for p in summary.get("parameters", [])]
    if not items:
        return None
    fig, axes = _panels(plt, len(items))
    for ax, (mission, name, unit) in zip(axes, items):
        base = name.split(".")[0]
        mine: Groups = {}
        for r in records:
            if r["mission"] == mission and "generator" in r:
                mine.setdefault((r["guidance"], r["preset"], r["real"]), []).append(r)
        _scatter(ax, mine, lambda r, n=name, b=base: dict(parameter_values(r, b)).get(n))
        ax.set_xlabel(f"{mission}: {name}" + (f" ({unit})" if unit else ""), fontsize=8)
        ax.set_ylabel("max |lag| (s)", fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{campaign.name}: max |lag| against each drawn generator parameter")
    return _save(plt, fig, out / "lag_vs_generated_parameters.png")


def _worst(plt: Any, campaign: Campaign, groups: Groups,
           specs: Mapping[str, Mapping[str, Any]], out: Path) -> Path:
    fig, ax = plt.subplots(figsize=(8, 7))
    drawn: set[str] = set()  # each mission's waypoints once (generated: one set per draw)
    for (law, preset, real), rs in groups.items():
        ranked = sorted(rs, key=lambda r: (-(_lag(r) or math.inf), r["draw"]))[:WORST_PER_LAW]
        for i, r in enumerate(ranked):
            spec = specs.get(r["key"])
            if spec is None:
                continue
            run = fly_spec(spec)
            state = np.asarray(run["state"], dtype=np.float64)
            lag = _lag(r)
            ax.plot(state[:, 1], state[:, 0], color=COLORS.get(law), linewidth=1.0,
                    linestyle="-" if i == 0 else ":",
                    label=f"{r['mission']} {law.upper()} {preset} {real} draw {r['draw']} "
                          f"(max |lag| {'-' if lag is None else f'{lag:.1f}'} s)")
            if run.mission.name not in drawn:
                wps = run.mission.waypoints
                ax.plot([w.y for w in wps], [w.x for w in wps], "k+", markersize=9,
                        label="waypoints" if not drawn else None)
                drawn.add(run.mission.name)
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{campaign.name}: worst runs by max |lag|")
    ax.legend(fontsize=7)
    return _save(plt, fig, out / "worst_trajectories.png")


def write(campaign: Campaign, summary: Mapping[str, Any], records: Sequence[Mapping[str, Any]],
          specs: Mapping[str, Mapping[str, Any]], out: Path) -> list[Path]:
    plt = pyplot()  # PlotsUnavailable without matplotlib
    ordered = sorted(records, key=lambda r: r["key"])
    groups: Groups = {}
    for r in ordered:
        groups.setdefault((r["guidance"], r["preset"], r["real"]), []).append(r)
    written = [_distribution(plt, campaign, groups, out),
               _against_world(plt, campaign, groups, ordered, out),
               _by_class(plt, campaign, ordered, out),
               _against_generated(plt, campaign, summary, ordered, out),
               _worst(plt, campaign, groups, specs, out)]
    return [p for p in written if p is not None]
