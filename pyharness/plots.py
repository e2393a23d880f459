"""Figures of the paper's Sec. 3 from mission runs (matplotlib, Agg backend, PNG).

``write_plots(runs, directory)`` groups the runs by (preset, real type) and writes, per group,
the figures below comparing the guidance laws of that group. The file name carries the paper's
figure number; a ``_<preset>`` and/or ``_<real>`` suffix is added when the runs span more than
one preset or real type (e.g. ``fig04_10_trajectory_default.png``).

=================================== ========================================================
file                                content (paper figure)
=================================== ========================================================
fig04_10_trajectory.png             trajectory of each law with the waypoints and their
                                    acceptance circles; right: zoom on the turn window
                                    (Figs. 4, 10)
fig05_12_arrival_lags.png           arrival lag per waypoint of each law (Figs. 5, 12)
fig06_propeller_rpm.png             propeller speed n_p (Eq. 11, rpm); below: zoom on the
                                    lag window (Fig. 6)
fig07_surge_speed.png               surge speed u and its reference u_d per law (Fig. 7)
fig08_heading_lag.png               heading psi and psi_d in the lag window, unwrapped (Fig. 8)
fig09_rudders.png                   rudder angles delta2, delta4 per law (Fig. 9)
fig11_rudders_turn.png              rudders of each law in the turn window (Fig. 11)
fig13_step_time.png                 autopilot step time per update; right: enlarged turn
                                    window (Fig. 13)
=================================== ========================================================

The zoom windows are chosen from the mission (:func:`turn_wps`, :func:`lag_wps`), so that any
mission of 2 or more waypoints has every figure:

* the *turn window* spans two consecutive waypoints, the mission's sharpest turn and the
  sharper of its neighbours (WP6-WP7 of Table 2, the U-turn the paper enlarges in Figs. 10, 11
  and 13); a mission without a turn (2 waypoints, a straight line) gives WP1-WP2;
* the *lag window* spans the leg into the waypoint of the largest |arrival lag| over the runs
  (a waypoint never reached counts as the largest; the window then runs to the end of the
  data).

Every window is clipped to the time span of the data. A figure that cannot be drawn is
reported in one line (``log``) and the others are still written; without matplotlib,
:func:`write_plots` raises :class:`PlotsUnavailable` (the message says
``pip install 'pyharness[plots]'``) before writing anything.

Waypoints are numbered from 1 as in Table 2 (WP1 is the start). Times are absolute mission
time, s; vertical dotted lines mark arrivals.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, Optional

import numpy as np

from pyharness.mission import Mission
from pyharness.runner import LAW_NAMES, Run

LAW_COLORS = {"los": "tab:blue", "pp": "tab:red"}
LAW_STYLES = {"los": "-", "pp": "--"}
DPI = 110
INSTALL_HINT = "pip install 'pyharness[plots]'"
"""What to run to get the figures (matplotlib is the optional extra ``plots``)."""


class PlotsUnavailable(RuntimeError):
    """matplotlib cannot be imported: no figure can be drawn (the message says how to get it)."""


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend; PlotsUnavailable if matplotlib is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:
        raise PlotsUnavailable(f"matplotlib is not installed ({INSTALL_HINT})") from exc
    return plt


def _stderr(line: str) -> None:
    print(line, file=sys.stderr)


def _law(run: Run) -> str:
    return LAW_NAMES.get(run.guidance, run.guidance)


def _color(run: Run) -> str:
    return LAW_COLORS.get(run.guidance, "tab:green")


def _group_title(runs: Sequence[Run]) -> str:
    r = runs[0]
    return f"{r.mission.name}, {r.preset} preset, {r.real}"


# ---- zoom windows chosen from the mission ------------------------------------------------------
def _turn_angles(mission: Mission) -> list[float]:
    """Course change at each waypoint (index i: WP i+1), rad in [-pi, pi); 0 at the first and
    the last waypoint."""
    wps = mission.waypoints
    angles = [0.0] * len(wps)
    for i in range(1, len(wps) - 1):
        old = math.atan2(wps[i].y - wps[i - 1].y, wps[i].x - wps[i - 1].x)
        new = math.atan2(wps[i + 1].y - wps[i].y, wps[i + 1].x - wps[i].x)
        angles[i] = (new - old + math.pi) % (2.0 * math.pi) - math.pi
    return angles


def turn_wps(mission: Mission) -> tuple[int, int]:
    """(a, a + 1), numbered from 1: the waypoint of the sharpest turn (the first of equal ones,
    within 0.5 deg) and the neighbour with the sharper turn (the next one on a tie), so that a
    U-turn made of two turns is seen whole. (1, 2) for a mission without a turn."""
    angles = [abs(a) for a in _turn_angles(mission)]
    n = len(angles)
    if n < 3 or max(angles) == 0.0:
        return 1, 2
    sharpest = max(angles)
    k = next(i for i, a in enumerate(angles) if a >= sharpest - math.radians(0.5))
    # k is an interior index (1 .. n - 2): WP k+1; its neighbours are indices k - 1 and k + 1
    return (k + 1, k + 2) if angles[k + 1] >= angles[k - 1] else (k, k + 1)


def lag_wps(runs: Sequence[Run]) -> tuple[int, int]:
    """(w - 1, w), numbered from 1: the leg into the waypoint w of the largest |arrival lag|
    over @p runs; a waypoint never reached counts as the largest (the first such one)."""
    best_wp, best = 2, -1.0
    for arrival_index in range(len(runs[0].arrivals)):
        values = [run.arrivals[arrival_index] for run in runs
                  if arrival_index < len(run.arrivals)]
        lag = max((math.inf if a.lag is None else abs(a.lag)) for a in values)
        if lag > best:
            best_wp, best = values[0].wp, lag
    return best_wp - 1, best_wp


def _data_span(runs: Sequence[Run]) -> tuple[float, float]:
    starts = [float(r.t[0]) for r in runs if r.t.size]
    ends = [float(r.t[-1]) for r in runs if r.t.size]
    if not starts:
        return 0.0, 1.0
    return min(starts), max(ends)


def _window(runs: Sequence[Run], first_wp: int, last_wp: int, before: float,
            after: float) -> tuple[float, float]:
    """Time span from arriving at @p first_wp (minus @p before) to arriving at @p last_wp
    (plus @p after), over every run, clipped to the data. A waypoint not reached: its
    scheduled time for the start, the end of the run for the end."""
    mission = runs[0].mission
    starts, ends = [], []
    for run in runs:
        a, b = run.arrival_time(first_wp), run.arrival_time(last_wp)
        starts.append(a if a is not None else mission.waypoints[first_wp - 1].t)
        ends.append(b + after if b is not None else
                    (float(run.t[-1]) if run.t.size else mission.waypoints[last_wp - 1].t))
    lo, hi = _data_span(runs)
    span = max(lo, min(starts) - before), min(hi, max(ends))
    if span[1] - span[0] <= 0.0:  # a window outside the data: show all of it
        span = (lo, hi if hi > lo else lo + 1.0)
    return span


def _wps_label(wps: tuple[int, int]) -> str:
    return f"WP{wps[0]}-WP{wps[1]}"


def _turn_label(runs: Sequence[Run]) -> str:
    a, b = turn_wps(runs[0].mission)
    angles = _turn_angles(runs[0].mission)
    if angles[a - 1] == 0.0 and angles[b - 1] == 0.0:
        return f"{_wps_label((a, b))} (no turn in the mission)"
    turns = ", ".join(f"{math.degrees(angles[w - 1]):+.0f} deg at WP{w}" for w in (a, b)
                      if angles[w - 1] != 0.0)
    return f"sharpest turn {_wps_label((a, b))} ({turns})"


def _lag_label(runs: Sequence[Run]) -> str:
    a, b = lag_wps(runs)
    lags = [r.arrivals[b - 2].lag for r in runs if b - 2 < len(r.arrivals)]
    if any(lag is None for lag in lags):
        return f"{_wps_label((a, b))} (WP{b} not reached)"
    worst = max((lag for lag in lags if lag is not None), key=abs)
    return f"largest lag {_wps_label((a, b))} ({worst:+.1f} s at WP{b})"


def _select(run: Run, span: tuple[float, float]) -> np.ndarray:
    t = run.t
    return (t >= span[0]) & (t <= span[1])


def _mark_arrivals(ax: Any, runs: Sequence[Run], span: Optional[tuple[float, float]] = None,
                   label: bool = True) -> None:
    """Dotted vertical lines at each run's arrivals, labelled WPn at the top."""
    for run in runs:
        for a in run.arrivals:
            if a.actual is None or (span and not span[0] <= a.actual <= span[1]):
                continue
            ax.axvline(a.actual, color=_color(run), lw=0.6, ls=":", alpha=0.8)
    if label:
        run = runs[0]
        trans = ax.get_xaxis_transform()
        times = [a.actual for a in run.arrivals if a.actual is not None]
        width = (max(times) - min(times)) if span is None and len(times) > 1 else \
            (span[1] - span[0] if span else 1.0)
        previous, raised = -math.inf, False
        for a in run.arrivals:
            if a.actual is None or (span and not span[0] <= a.actual <= span[1]):
                continue
            # neighbours closer than 4 % of the axis: alternate the label height
            raised = (not raised) if a.actual - previous < 0.04 * width else False
            previous = a.actual
            ax.text(a.actual, 1.05 if raised else 1.01, f"WP{a.wp}", transform=trans,
                    fontsize=7, ha="center", va="bottom", color="0.3")


def _unwrap_deg(values: np.ndarray) -> np.ndarray:
    return np.degrees(np.unwrap(np.asarray(values, dtype=np.float64)))


# ---- figures -----------------------------------------------------------------------------------
def _trajectory_axes(ax: Any, runs: Sequence[Run], span: Optional[tuple[float, float]],
                     labels: bool) -> None:
    mission = runs[0].mission
    radius = mission.acceptance_radius
    wx = np.array([w.x for w in mission.waypoints])
    wy = np.array([w.y for w in mission.waypoints])
    # NED: north x up, east y to the right
    ax.plot(wy, wx, color="0.6", lw=0.8, ls="-", zorder=1, label="legs")
    names: dict[tuple[float, float], list[str]] = {}
    for i, (x, y) in enumerate(zip(wx, wy)):
        names.setdefault((float(x), float(y)), []).append(f"WP{i + 1}")
    for (x, y), at in names.items():  # one label for waypoints at one place ("WP1, WP5")
        ax.add_patch(_circle((y, x), radius))
        if labels:
            ax.annotate(", ".join(at), (y, x), textcoords="offset points", xytext=(4, 4),
                        fontsize=8, color="0.2", zorder=4,
                        bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none",
                              "alpha": 0.75})
    ax.plot(wy, wx, "k+", ms=7, zorder=3, label=f"waypoints ({radius:g} m circles)")
    for run in runs:
        pick = slice(None) if span is None else _select(run, span)
        state = run["state"][pick]
        ax.plot(state[:, 1], state[:, 0], color=_color(run), ls=LAW_STYLES.get(run.guidance, "-"),
                lw=1.2, label=f"NMPC {_law(run)}", zorder=2)
    ax.set_xlabel("East y [m]")
    ax.set_ylabel("North x [m]")
    ax.set_aspect("equal", adjustable="box")  # the callers set limits that fit the data
    ax.grid(True, lw=0.3)


def _circle(centre: tuple[float, float], radius: float) -> Any:
    from matplotlib.patches import Circle
    return Circle(centre, radius, fill=False, ec="0.5", lw=0.6, ls="--", zorder=1)


def _extent(runs: Sequence[Run]) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) of [north, east] over the waypoints, their circles and every trajectory, with
    a margin of 4 % of the larger side."""
    mission = runs[0].mission
    points = [np.array([[w.x, w.y] for w in mission.waypoints], dtype=np.float64)]
    points += [np.asarray(r["state"][:, :2], dtype=np.float64) for r in runs if r.t.size]
    every = np.concatenate(points)
    every = every[np.all(np.isfinite(every), axis=1)]
    lo, hi = every.min(axis=0), every.max(axis=0)
    pad = mission.acceptance_radius + 0.04 * float(np.max(hi - lo))
    return lo - pad, hi + pad


def fig_trajectory(plt: Any, runs: Sequence[Run]) -> Any:
    # the whole-mission panel takes the shape of the mission (east / north, within [0.4, 2.6])
    # so that its equal-aspect axes are filled by the data, whatever the mission's shape
    lo, hi = _extent(runs)
    north, east = float(hi[0] - lo[0]), float(hi[1] - lo[1])
    aspect = min(2.6, max(0.4, east / max(north, 1e-9)))
    if east < aspect * north:   # a mission narrower than the panel: widen its east range
        grow = 0.5 * (aspect * north - east)
        lo[1], hi[1] = lo[1] - grow, hi[1] + grow
    else:                       # flatter than the panel: heighten its north range
        grow = 0.5 * (east / aspect - north)
        lo[0], hi[0] = lo[0] - grow, hi[0] + grow
    height = 5.0
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(height * (aspect + 1.0) + 2.4, height + 1.5),
                                   gridspec_kw={"width_ratios": [aspect, 1.0]},
                                   layout="constrained")  # tight_layout misplaces aspect axes
    _trajectory_axes(ax, runs, None, True)
    ax.set_xlim(lo[1], hi[1])
    ax.set_ylim(lo[0], hi[0])
    mission = runs[0].mission
    if mission.has_current:
        d = math.radians(mission.current_direction_deg)
        ax.annotate("", xy=(0.88 + 0.05 * math.sin(d), 0.1 + 0.05 * math.cos(d)),
                    xytext=(0.88, 0.1), xycoords="axes fraction",
                    arrowprops={"arrowstyle": "->", "color": "tab:green"})
        ax.text(0.97, 0.02, f"current {mission.current_speed:g} m/s", fontsize=7,
                ha="right", transform=ax.transAxes, color="tab:green")
    ax.set_title("Trajectories (NED, north up)")  # the legend is the zoom's, same lines
    a, b = turn_wps(mission)
    span = _window(runs, a, b, 20.0, 25.0)
    _trajectory_axes(zoom, runs, span, True)
    pts = np.concatenate([r["state"][_select(r, span)][:, :2] for r in runs])
    wps = np.array([[mission.waypoints[i - 1].x, mission.waypoints[i - 1].y] for i in (a, b)])
    allp = np.concatenate([pts, wps]) if pts.size else wps
    pad = mission.acceptance_radius + 5.0
    lo, hi = allp.min(axis=0) - pad, allp.max(axis=0) + pad
    half = 0.5 * float(np.max(hi - lo))  # a square window: equal aspect without distortion
    centre = 0.5 * (lo + hi)
    zoom.set_xlim(centre[1] - half, centre[1] + half)
    zoom.set_ylim(centre[0] - half, centre[0] + half)
    zoom.set_title(f"Turn window: {_turn_label(runs)}\n{span[0]:.0f}-{span[1]:.0f} s",
                   fontsize=9)
    zoom.legend(loc="best", fontsize=8)
    fig.suptitle(f"Trajectory with waypoints and acceptance circles (Figs. 4, 10)\n"
                 f"{_group_title(runs)}")
    return fig


def fig_lags(plt: Any, runs: Sequence[Run]) -> Any:
    fig, ax = plt.subplots(figsize=(10, 4.5))
    wps = [a.wp for a in runs[0].arrivals]
    width = 0.8 / len(runs)
    for k, run in enumerate(runs):
        lags = np.array([np.nan if a.lag is None else a.lag for a in run.arrivals])
        x = np.arange(len(wps)) + (k - (len(runs) - 1) / 2) * width
        finite = lags[np.isfinite(lags)]
        extra = (f": max |lag| {np.max(np.abs(finite)):.2f} s, rms "
                 f"{np.sqrt(np.mean(finite ** 2)):.2f} s") if finite.size else ""
        ax.bar(x, lags, width=width, color=_color(run), label=f"NMPC {_law(run)}{extra}")
        missing = ~np.isfinite(lags)
        if missing.any():
            ax.plot(x[missing], np.zeros(missing.sum()), "x", color=_color(run),
                    label=f"NMPC {_law(run)}: not reached")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xticks(np.arange(len(wps)))
    ax.set_xticklabels([f"WP{w}" for w in wps], fontsize=8)
    ax.set_xlabel("waypoint (WP1 is the start)")
    ax.set_ylabel("arrival lag, actual - scheduled [s]")
    ax.grid(True, axis="y", lw=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Arrival time lags (Figs. 5, 12): {_group_title(runs)}")
    fig.tight_layout()
    return fig


def fig_rpm(plt: Any, runs: Sequence[Run]) -> Any:
    fig, (ax, zoom) = plt.subplots(2, 1, figsize=(11, 7))
    for run in runs:
        ax.plot(run.t, run["rpm"], color=_color(run), lw=0.7, label=f"NMPC {_law(run)}")
    _mark_arrivals(ax, runs[:1])
    ax.set_xlabel("time [s]")
    ax.set_ylabel("propeller speed n_p [rpm]")
    ax.set_title("Whole mission", fontsize=10, pad=20)
    ax.legend(fontsize=8, loc="lower right")
    ax.grid(True, lw=0.3)
    a, b = lag_wps(runs)
    span = _window(runs, a, b, 30.0, 30.0)
    for run in runs:
        pick = _select(run, span)
        zoom.plot(run.t[pick], run["rpm"][pick], color=_color(run), lw=1.0,
                  ls=LAW_STYLES.get(run.guidance, "-"), label=f"NMPC {_law(run)}")
    _mark_arrivals(zoom, runs, span)
    zoom.set_xlim(*span)
    zoom.set_xlabel("time [s]")
    zoom.set_ylabel("propeller speed n_p [rpm]")
    zoom.set_title(f"Lag window: {_lag_label(runs)}", fontsize=10, pad=20)
    zoom.legend(fontsize=8)
    zoom.grid(True, lw=0.3)
    fig.suptitle(f"Propeller speed, Eq. 11 (Fig. 6): {_group_title(runs)}")
    fig.tight_layout()
    return fig


def fig_speed(plt: Any, runs: Sequence[Run]) -> Any:
    fig, axes = plt.subplots(len(runs), 1, figsize=(11, 3.2 * len(runs)), sharex=True,
                             squeeze=False)
    for ax, run in zip(axes[:, 0], runs):
        ax.plot(run.t, run["state"][:, 3], color=_color(run), lw=0.8, label="u (over ground)")
        ax.plot(run.t, run["surge_speed_d"], color="k", lw=0.8, ls="--",
                label="u_d (scheduler, through the water)")
        _mark_arrivals(ax, [run])
        ax.set_ylabel("surge speed [m/s]")
        ax.set_title(f"NMPC {_law(run)}", fontsize=10, pad=20)
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(True, lw=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"Surge speed and its reference (Fig. 7): {_group_title(runs)}")
    fig.tight_layout()
    return fig


def fig_heading(plt: Any, runs: Sequence[Run]) -> Any:
    fig, ax = plt.subplots(figsize=(10, 5))
    a, b = lag_wps(runs)
    span = _window(runs, a, b, 40.0, 40.0)
    for run in runs:
        pick = _select(run, span)
        ax.plot(run.t[pick], _unwrap_deg(run["state"][pick, 2]), color=_color(run), lw=1.2,
                label=f"psi, NMPC {_law(run)}")
        ax.plot(run.t[pick], _unwrap_deg(run["psi_d"][pick]), color=_color(run), lw=0.9,
                ls=":", label=f"psi_d, NMPC {_law(run)}")
    _mark_arrivals(ax, runs, span)
    ax.set_xlim(*span)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("heading [deg] (from north, unwrapped)")
    ax.legend(fontsize=8)
    ax.grid(True, lw=0.3)
    ax.set_title(f"Heading in the lag window: {_lag_label(runs)} (Fig. 8)\n"
                 f"{_group_title(runs)}", pad=20)
    fig.tight_layout()
    return fig


def fig_rudders(plt: Any, runs: Sequence[Run]) -> Any:
    fig, axes = plt.subplots(len(runs), 1, figsize=(11, 3.2 * len(runs)), sharex=True,
                             squeeze=False)
    for ax, run in zip(axes[:, 0], runs):
        ax.plot(run.t, np.degrees(run["inputs"][:, 1]), color="tab:purple", lw=0.7,
                label="delta2 (lower rudder)")
        ax.plot(run.t, np.degrees(run["inputs"][:, 2]), color="tab:orange", lw=0.7, ls="--",
                label="delta4 (upper rudder)")
        for key in ("delta2",):
            for bound in run.bounds[key]:
                ax.axhline(math.degrees(bound), color="0.5", lw=0.5, ls=":")
        _mark_arrivals(ax, [run])
        ax.set_ylabel("rudder angle [deg]")
        ax.set_title(f"NMPC {_law(run)}", fontsize=10, pad=20)
        ax.legend(fontsize=8, loc="lower right")
        ax.grid(True, lw=0.3)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(f"Rudder angles (Fig. 9; dotted: bounds): {_group_title(runs)}")
    fig.tight_layout()
    return fig


def fig_turn_rudders(plt: Any, runs: Sequence[Run]) -> Any:
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    a, b = turn_wps(runs[0].mission)
    span = _window(runs, a, b, 15.0, 25.0)
    for ax, column, name in ((axes[0], 1, "delta2 (lower)"), (axes[1], 2, "delta4 (upper)")):
        for run in runs:
            pick = _select(run, span)
            ax.plot(run.t[pick], np.degrees(run["inputs"][pick, column]), color=_color(run),
                    ls=LAW_STYLES.get(run.guidance, "-"), lw=1.1, label=f"NMPC {_law(run)}")
        _mark_arrivals(ax, runs, span, label=ax is axes[0])
        ax.set_ylabel(f"{name} [deg]")
        ax.legend(fontsize=8)
        ax.grid(True, lw=0.3)
    axes[1].set_xlim(*span)
    axes[1].set_xlabel("time [s]")
    fig.suptitle(f"Rudders in the turn window: {_turn_label(runs)} (Fig. 11)\n"
                 f"{_group_title(runs)}")
    fig.tight_layout()
    return fig


def fig_step_time(plt: Any, runs: Sequence[Run]) -> Any:
    """Log scale: a plain update takes ~10 us, a step with a scheduler plan ~400 us, and a
    preempted step of a loaded host milliseconds; a linear axis would hide the first."""
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(13, 5.2),
                                   gridspec_kw={"width_ratios": [1.6, 1]})
    a, b = turn_wps(runs[0].mission)
    span = _window(runs, a, b, 15.0, 25.0)
    for run in runs:
        mask = run.update_mask()
        plan = mask & (run["schedule_updated"] != 0)
        plain = mask & ~plan
        t, us = run.t, np.asarray(run["step_time_us"], dtype=np.float64)
        median = float(np.median(us[plain])) if plain.any() else math.nan
        ls = LAW_STYLES.get(run.guidance, "-")
        for axis, lw, sel in ((ax, 0.4, plain), (zoom, 0.8, plain & (t >= span[0]) &
                                                  (t <= span[1]))):
            axis.plot(t[sel], us[sel], color=_color(run), lw=lw, ls=ls, alpha=0.8,
                      label=f"NMPC {_law(run)}, plain updates (median {median:.1f} us)")
        for axis, sel in ((ax, plan), (zoom, plan & (t >= span[0]) & (t <= span[1]))):
            axis.plot(t[sel], us[sel], "o", ms=3, mfc="none", color=_color(run),
                      label=f"NMPC {_law(run)}, steps with a scheduler plan")
    for axis in (ax, zoom):
        axis.set_yscale("log")
        axis.set_xlabel("time [s]")
        axis.set_ylabel("autopilot step time [us] (log scale)")
        axis.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7, loc="upper right")
    ax.axvspan(*span, color="0.85", zorder=0)
    ax.set_title("Whole mission (grey: the enlarged span)", fontsize=10, pad=20)
    _mark_arrivals(zoom, runs, span)
    zoom.set_xlim(*span)
    zoom.set_title(f"Turn window: {_turn_label(runs)}", fontsize=9, pad=20)
    fig.suptitle("Time of the whole autopilot step per control update, measured in this "
                 f"process (Fig. 13): {_group_title(runs)}")
    fig.tight_layout()
    return fig


FIGURES = (("fig04_10_trajectory", fig_trajectory),
           ("fig05_12_arrival_lags", fig_lags),
           ("fig06_propeller_rpm", fig_rpm),
           ("fig07_surge_speed", fig_speed),
           ("fig08_heading_lag", fig_heading),
           ("fig09_rudders", fig_rudders),
           ("fig11_rudders_turn", fig_turn_rudders),
           ("fig13_step_time", fig_step_time))
"""(file stem, function) of every figure, in paper order."""


def write_plots(runs: Sequence[Run], directory: Path,
                log: Callable[[str], None] = _stderr) -> list[Path]:
    """Writes every figure for each (preset, real) group of @p runs; returns the files
    written. A figure that cannot be drawn (or saved) is reported in one line to @p log, and
    the others are still drawn; PlotsUnavailable (before anything is written) without
    matplotlib. The runs are only read."""
    plt = pyplot()
    directory = Path(directory)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        log(f"no figures: cannot create {directory}: {exc}")
        return []
    presets = sorted({r.preset for r in runs})
    reals = sorted({r.real for r in runs})
    written = []
    for preset in presets:
        for real in reals:
            group = [r for r in runs if r.preset == preset and r.real == real]
            if not group:
                continue
            group.sort(key=lambda r: list(LAW_COLORS).index(r.guidance)
                       if r.guidance in LAW_COLORS else 99)
            suffix = (f"_{preset}" if len(presets) > 1 else "") + \
                     (f"_{real}" if len(reals) > 1 else "")
            for stem, make in FIGURES:
                path = directory / f"{stem}{suffix}.png"
                try:
                    fig = make(plt, group)
                    fig.savefig(path, dpi=DPI, bbox_inches="tight", pad_inches=0.1)
                    written.append(path)
                except Exception as exc:  # noqa: BLE001  one figure never loses the others
                    log(f"figure {path.name} not drawn: {type(exc).__name__}: {exc}")
                    path.unlink(missing_ok=True)  # no half-written or stale figure
                finally:
                    plt.close("all")
    return written
