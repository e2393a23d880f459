"""Figures of a campaign (matplotlib, Agg, PNG), for a control engineer to read at a glance:

* ``lag_max_distribution.png``: distribution of max |lag| per guidance law (histogram of each
  group, median and p90 marked);
* ``lag_vs_parameters.png``: max |lag| against each varied field, one panel per field;
* ``worst_trajectories.png``: the trajectories of the worst draws of each guidance law
  (re-flown in this process: a run depends on its spec only), with the waypoints.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from pyharness.campaign_file import Campaign
from pyharness.campaign_runs import fly_spec
from pyharness.campaign_summary import metric
from pyharness.plots import pyplot

COLORS = {"los": "tab:blue", "pp": "tab:orange"}
WORST_PER_LAW = 2


def _label(group: Mapping[str, Any]) -> str:
    return f"{group['guidance'].upper()} {group['preset']} {group['real']}"


def write(campaign: Campaign, summary: Mapping[str, Any], records: Sequence[Mapping[str, Any]],
          specs: Mapping[str, Mapping[str, Any]], out: Path) -> list[Path]:
    plt = pyplot()  # PlotsUnavailable without matplotlib
    written = []
    groups: dict[tuple[str, str, str], list[Mapping[str, Any]]] = {}
    for r in sorted(records, key=lambda r: r["key"]):
        groups.setdefault((r["guidance"], r["preset"], r["real"]), []).append(r)

    # distribution of max |lag|
    fig, ax = plt.subplots(figsize=(8, 4.5))
    every = [v for rs in groups.values() for v in (metric(r["result"], "lag.max_abs")
                                                   for r in rs) if v is not None]
    bins = np.linspace(0.0, max(every + [1.0]) * 1.05, 30)
    for (law, preset, real), rs in groups.items():
        values = np.array([v for v in (metric(r["result"], "lag.max_abs") for r in rs)
                           if v is not None])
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
    fig.tight_layout()
    path = out / "lag_max_distribution.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)

    # max |lag| against each varied field
    fields = sorted({k for r in records for k in r["world"] if k != "sensors.seed"})
    if fields:
        cols = min(4, len(fields))
        rows = math.ceil(len(fields) / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 2.8 * rows), squeeze=False)
        for ax, name in zip(axes.ravel(), fields):
            for (law, preset, real), rs in groups.items():
                pts = [(r["world"][name], metric(r["result"], "lag.max_abs")) for r in rs
                       if name in r["world"] and metric(r["result"], "lag.max_abs") is not None
                       and isinstance(r["world"][name], (int, float))]
                if pts:
                    x, y = zip(*pts)
                    ax.scatter(x, y, s=6, alpha=0.6, color=COLORS.get(law),
                               label=f"{law.upper()} {preset} {real}")
            ax.set_xlabel(name, fontsize=8)
            ax.set_ylabel("max |lag| (s)", fontsize=8)
            ax.tick_params(labelsize=7)
        for ax in axes.ravel()[len(fields):]:
            ax.set_visible(False)
        axes.ravel()[0].legend(fontsize=7)
        fig.suptitle(f"{campaign.name}: max |lag| against each varied field")
        fig.tight_layout()
        path = out / "lag_vs_parameters.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(path)

    # worst runs' trajectories
    fig, ax = plt.subplots(figsize=(8, 7))
    drawn_waypoints = False
    for (law, preset, real), rs in groups.items():
        ranked = sorted(rs, key=lambda r: (-(metric(r["result"], "lag.max_abs") or math.inf),
                                           r["draw"]))[:WORST_PER_LAW]
        for i, r in enumerate(ranked):
            spec = specs.get(r["key"])
            if spec is None:
                continue
            run = fly_spec(spec)
            state = np.asarray(run["state"], dtype=np.float64)
            lag = metric(r["result"], "lag.max_abs")
            ax.plot(state[:, 1], state[:, 0], color=COLORS.get(law), linewidth=1.0,
                    linestyle="-" if i == 0 else ":",
                    label=f"{law.upper()} {preset} {real} draw {r['draw']} "
                          f"(max |lag| {'-' if lag is None else f'{lag:.1f}'} s)")
            if not drawn_waypoints:
                wps = run.mission.waypoints
                ax.plot([w.y for w in wps], [w.x for w in wps], "k+", markersize=9,
                        label="waypoints")
                drawn_waypoints = True
    ax.set_xlabel("east y (m)")
    ax.set_ylabel("north x (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title(f"{campaign.name}: worst runs by max |lag|")
    ax.legend(fontsize=7)
    fig.tight_layout()
    path = out / "worst_trajectories.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)
    return written
