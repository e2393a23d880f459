"""The result fields of a run a control engineer checks first (docs/WORLD_AND_CAMPAIGN.md):
the commanded rudder rate rms, the rudder rms on straight legs and its weave flag, and the
heading overshoot after each turn, from a run's samples.
"""

from __future__ import annotations

import math
from typing import Any, Optional

import numpy as np

WEAVE_THRESHOLD_DEG = 1.0
"""deg: a straight-leg rudder rms above this is a weave."""
STRAIGHT_AFTER_S = 60.0
"""s after a switch before a leg counts as straight (the turn is over)."""
STRAIGHT_MIN_LEG_S = 90.0
"""s: a shorter leg has no straight part."""
STRAIGHT_AFTER_EXTENSION_S = STRAIGHT_AFTER_S
"""s after the path extension's S-curve ends before the leg counts as straight again (the
vehicle turns back onto the leg like after a switch)."""
TURN_MIN_DEG = 60.0
"""deg: a smaller course change is not a turn whose overshoot is measured."""


# ---- helpers -----------------------------------------------------------------------------------
def wrap(angle: np.ndarray) -> np.ndarray:
    """Angles into [-pi, pi)."""
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def _rms(values: np.ndarray) -> Optional[float]:
    values = values[np.isfinite(values)]
    return float(np.sqrt(np.mean(values ** 2))) if values.size else None


def _near_extension(t: np.ndarray, extension_angle: np.ndarray) -> np.ndarray:
    """Samples on the path extension's S-curve (autopilot.h, extension_angle_max: the course
    alternates on purpose to burn a schedule's surplus time) or within
    STRAIGHT_AFTER_EXTENSION_S after it: a commanded zig-zag, not a weave about the leg."""
    active = np.flatnonzero(extension_angle != 0.0)
    if active.size == 0:
        return np.zeros(t.shape, dtype=bool)
    last = np.full(t.shape, -np.inf)
    last[active] = t[active]
    last = np.maximum.accumulate(last)  # time of the latest extension sample so far
    return t < last + STRAIGHT_AFTER_EXTENSION_S


def metrics(run: Any) -> dict[str, Any]:
    """rudder.rate_rms_deg_s, rudder.straight_rms_deg, weave and heading_overshoot_deg of a
    run, by the definitions of docs/WORLD_AND_CAMPAIGN.md, from its samples. Choices: the
    completion step's safe command (rudders centred, not an NMPC command) is left out; the start
    of the mission counts as the switch that begins the first leg and the end of the run ends
    the last; the path extension's S-curve and the minute after it are not straight running;
    angles in degrees."""
    t = np.asarray(run["t"], dtype=np.float64)
    rudders = np.asarray(run["inputs"][:, 1:3], dtype=np.float64)
    mask = run.update_mask()
    dt = float(run.sampling_time)
    deg = 180.0 / math.pi
    # commanded rudder rate between consecutive NMPC commands
    keep = mask[1:] & mask[:-1]
    rate = (np.diff(rudders, axis=0)[keep] / dt * deg).ravel()
    switched = np.flatnonzero(np.asarray(run["switched"]) != 0)
    switches = t[switched]
    bounds = np.concatenate(([t[0]] if t.size else [], switches,
                             [t[-1] + dt] if t.size else []))
    straight = np.zeros(t.shape, dtype=bool)
    for start, end in zip(bounds[:-1], bounds[1:]):
        if end - start >= STRAIGHT_MIN_LEG_S:
            straight |= (t >= start + STRAIGHT_AFTER_S) & (t < end)
    straight &= mask & ~_near_extension(t, np.asarray(run["extension_angle"]))
    straight_rms = _rms(rudders[straight].ravel() * deg)

    waypoints = run.mission.waypoints
    psi = np.asarray(run["state"][:, 2], dtype=np.float64)
    psi_d = np.asarray(run["psi_d"], dtype=np.float64)
    active = np.asarray(run["active_waypoint"])
    turns = []
    for n, k in enumerate(switched):
        target = int(active[k])          # the waypoint the vehicle now steers to
        if target < 2 or target >= len(waypoints):
            continue                     # completion, or no leg before the switched waypoint
        a, b, c = waypoints[target - 2], waypoints[target - 1], waypoints[target]
        old = math.atan2(b.y - a.y, b.x - a.x)
        new = math.atan2(c.y - b.y, c.x - b.x)
        change = float(wrap(np.array(new - old)))
        if abs(change) * deg < TURN_MIN_DEG:
            continue
        s = t[k]
        end = switches[n + 1] if n + 1 < switches.size else t[-1] + dt
        length = end - s
        window = (t >= s + min(length / 2.0, 60.0)) & (t <= s + min(length, 120.0))
        if not window.any():
            continue
        ref = math.atan2(float(np.mean(np.sin(psi_d[window]))),
                         float(np.mean(np.cos(psi_d[window]))))
        leg = (t >= s) & (t < end)
        past = np.sign(change) * wrap(psi[leg] - ref)
        overshoot = max(0.0, float(np.max(past)) * deg) if past.size else 0.0
        turns.append({"wp": target, "t": float(s), "course_change_deg": change * deg,
                      "overshoot_deg": overshoot})
    return {"rudder": {"rate_rms_deg_s": _rms(rate), "straight_rms_deg": straight_rms},
            "weave": bool(straight_rms is not None and straight_rms > WEAVE_THRESHOLD_DEG),
            "heading_overshoot_deg": {"max": max((x["overshoot_deg"] for x in turns),
                                                 default=0.0),
                                      "per_turn": turns}}
