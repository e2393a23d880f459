"""Result files (docs/MISSION_FORMAT.md, "Result file") and the text report of mission runs.

``result(run)`` returns the result object with every field of the format, same names and units,
plus extra fields (allowed by the format) marked below:

* ``arrivals``: one entry per waypoint after the first, numbered from 1 as in Table 2 of the
  paper (wp 1 is the start, so the list holds wp 2..17 for the Table 2 mission); ``actual`` is
  the switching time recorded by the C waypoint manager (``auvmpc_guidance_manager_arrival``),
  ``null`` if never reached. Extra: ``missed`` (reached by a pass-by, not inside the circle).
* ``lag``: ``max_abs`` and ``rms`` over the reached waypoints (``null`` if none). Extra:
  ``mean``, ``reached``.
* ``cross_track``: rms and max of the absolute cross-track distance over every sample, m.
* ``inputs``: ``F_T`` (N), ``delta2_deg``, ``delta4_deg`` (deg): [min, max] over the NMPC
  updates (the completion step's safe command, zero thrust, is not an NMPC command);
  ``within_bounds``: every command of every step, the completion step included, inside the
  model's bounds (the C runner's ``out_of_bounds`` count is 0 and the samples agree).
* ``solver``: ``updates`` = steps in which the NMPC updated (all steps but the completion step
  and rejected measurements); ``time_us`` median / p99 / max of the samples' ``step_time_us``
  over those updates: the wall time of the whole ``auvmpc_autopilot_step`` (guidance,
  scheduler and NMPC) measured with CLOCK_MONOTONIC by the C runner inside this (the host)
  process, so it depends on the machine and its load; ``residual`` median / max of the NMPC
  optimality residual ``||F||`` of each update (over the finite values; extra:
  ``residual.non_finite``, how many were NaN or infinite); ``status`` counts of the NMPC update status by
  the library's status name. Extra: ``time_us.mean``.
* ``schedule``: ``updates`` and ``infeasible`` of the autopilot's scheduler (plans made, plans
  that cannot meet their scheduled time).
* ``wall_s``: wall time of the ``auvmpc_sim_run`` call (the whole closed loop in C), s.
* Extra: ``steps``, ``end_time``, ``duration``, ``step_status`` (autopilot step statuses by
  name), ``plant_status``, ``non_finite`` (the C runner's count of non-finite commands or
  states), ``non_finite_samples`` (per sample field, how many samples hold a NaN or infinity:
  {} when clean), ``sampling_time``, ``acceptance_radius``,
  ``settings`` (the effective ``auvmpc_autopilot_settings`` after the mission's overrides).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Optional

import numpy as np

from pyharness import world_metrics
from pyharness.runner import LAW_NAMES, Run
from pyharness.world import World


def _extension(run: Any) -> dict[str, Any]:
    """How much of the run flew the S-curve that burns surplus time (autopilot.h,
    extension_angle_max): seconds, and the largest angle in degrees."""
    angle = np.asarray(run["extension_angle"], dtype=np.float64)
    on = angle > 0.0
    return {"seconds": _round(float(np.count_nonzero(on)) * float(run.sampling_time)),
            "max_angle_deg": _round(float(np.max(angle)) * 180.0 / math.pi) if angle.size
            else 0.0}


def _round(value: float, digits: int = 9) -> float:
    """Rounds to @p digits significant digits: the JSON stays readable and exact enough."""
    if value == 0.0 or not math.isfinite(value):
        return float(value)
    return float(f"{value:.{digits}g}")


def _range(values: np.ndarray, scale: float = 1.0) -> list[float]:
    if values.size == 0:
        return [math.nan, math.nan]
    return [_round(float(np.min(values)) * scale), _round(float(np.max(values)) * scale)]


def within_bounds(run: Run) -> bool:
    """Every command inside the model's bounds: the C runner's count and the samples."""
    inputs = run["inputs"]
    ok = run.out_of_bounds == 0 and bool(np.all(np.isfinite(inputs)))
    for column, key in enumerate(("F_T", "delta2", "delta4")):
        lo, hi = run.bounds[key]
        ok = ok and bool(np.all((inputs[:, column] >= lo) & (inputs[:, column] <= hi)))
    return ok


def lag_stats(run: Run) -> dict[str, Optional[float]]:
    lags = np.array([a.lag for a in run.arrivals if a.lag is not None], dtype=np.float64)
    if lags.size == 0:
        return {"max_abs": None, "rms": None, "mean": None, "reached": 0}
    return {"max_abs": _round(float(np.max(np.abs(lags)))),
            "rms": _round(float(np.sqrt(np.mean(lags ** 2)))),
            "mean": _round(float(np.mean(lags))), "reached": int(lags.size)}


def non_finite_samples(run: Run) -> dict[str, list[float]]:
    """Per sample field holding a NaN or infinity: the times of those samples."""
    found = {}
    for name, values in run.data.items():
        if np.issubdtype(values.dtype, np.floating):
            bad = ~np.isfinite(values.reshape(len(values), -1)).all(axis=1)
            if bad.any():
                found[name] = [float(t) for t in run.t[bad]]
    return found


def _finite(values: np.ndarray) -> np.ndarray:
    return values[np.isfinite(values)]


def jsonable(value: Any) -> Any:
    """@p value with every NaN or infinity replaced by None, so the file is strict JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    return value


def result(run: Run) -> dict[str, Any]:
    """The result object of one run (docs/MISSION_FORMAT.md, extra fields allowed). Statistics
    are over the finite values; the non-finite ones are counted (``residual.non_finite``,
    ``non_finite_samples``), and any NaN left becomes null."""
    updates = run.update_mask()
    times = _finite(np.asarray(run["step_time_us"][updates], dtype=np.float64))
    residual_all = np.asarray(run["residual"][updates], dtype=np.float64)
    residual = _finite(residual_all)
    cross = np.abs(_finite(np.asarray(run["cross_track"], dtype=np.float64)))
    inputs = np.asarray(run["inputs"][updates], dtype=np.float64)
    inputs = inputs[np.isfinite(inputs).all(axis=1)]
    bad = non_finite_samples(run)
    solver_status: dict[str, int] = {}
    for code, count in zip(*np.unique(run["solver_status"][updates], return_counts=True)):
        solver_status[run.status_names.get(int(code), "unknown")] = int(count)

    def stat(values: np.ndarray, q: float) -> Optional[float]:
        return _round(float(np.percentile(values, q))) if values.size else None

    return jsonable({
        "mission": run.mission.name,
        "guidance": run.guidance,
        "preset": run.preset,
        "real": run.real,
        "completed": run.completed,
        "arrivals": [{"wp": a.wp, "scheduled": _round(a.scheduled),
                      "actual": None if a.actual is None else _round(a.actual),
                      "lag": None if a.lag is None else _round(a.lag), "missed": a.missed}
                     for a in run.arrivals],
        "lag": lag_stats(run),
        "cross_track": {"rms": _round(float(np.sqrt(np.mean(cross ** 2)))) if cross.size else None,
                        "max": _round(float(np.max(cross))) if cross.size else None},
        "inputs": {"within_bounds": within_bounds(run),
                   "F_T": _range(inputs[:, 0]),
                   "delta2_deg": _range(inputs[:, 1], 180.0 / math.pi),
                   "delta4_deg": _range(inputs[:, 2], 180.0 / math.pi)},
        "solver": {"updates": int(np.count_nonzero(updates)),
                   "time_us": {"median": stat(times, 50), "p99": stat(times, 99),
                               "max": _round(float(np.max(times))) if times.size else None,
                               "mean": _round(float(np.mean(times))) if times.size else None},
                   "residual": {"median": stat(residual, 50),
                                "max": _round(float(np.max(residual))) if residual.size
                                else None,
                                "non_finite": int(residual_all.size - residual.size)},
                   "status": solver_status},
        "schedule": {"updates": run.schedule_updates, "infeasible": run.schedule_infeasible,
                     "extension": _extension(run)},
        "wall_s": _round(run.wall_s, 4),
        # extra fields
        "steps": run.steps,
        "end_time": _round(run.end_time),
        "duration": _round(run.mission.duration),
        "sampling_time": _round(run.sampling_time),
        "acceptance_radius": _round(run.mission.acceptance_radius),
        "step_status": dict(run.step_status_counts),
        "plant_status": run.plant_status,
        "non_finite": run.non_finite,
        "non_finite_samples": {name: len(ts) for name, ts in bad.items()},
        "settings": run.settings,
        # docs/WORLD_AND_CAMPAIGN.md: rudder, weave, heading_overshoot_deg, world
        **_world_fields(run),
    })


def _world_fields(run: Run) -> dict[str, Any]:
    fields = world_metrics.metrics(run)
    flown = run.mission.world if run.mission.world is not None else World()
    fields["world"] = flown.describe()
    return fields


# ---- text report -------------------------------------------------------------------------------
def _num(value: Optional[float], fmt: str, width: int) -> str:
    """@p value formatted as ``{sign}{width}{fmt}`` (fmt like ".1f" or "+.1f"), "-" if None."""
    if value is None:
        return f"{'-':>{width}}"
    sign = "+" if fmt.startswith("+") else ""
    return f"{value:{sign}{width}{fmt.lstrip('+')}}"


def run_title(run: Run) -> str:
    return f"{LAW_NAMES.get(run.guidance, run.guidance)} {run.preset} {run.real}"


def arrival_table(runs: Sequence[Run]) -> list[str]:
    """Waypoint, scheduled time, then actual time and lag of each run side by side."""
    mission = runs[0].mission
    col = max(18, *(len(run_title(r)) for r in runs))  # actual 9 + space + lag 7 + mark 1
    head1 = f"{'':>4} {'':>10}" + "".join(f" | {run_title(r):^{col}}" for r in runs)
    head2 = f"{'wp':>4} {'sched. s':>10}" + "".join(
        f" | {'actual s':>{col - 9}} {'lag s':>7} " for _ in runs)
    lines = [head1, head2, "-" * len(head2)]
    lines.append(f"{1:>4} {mission.waypoints[0].t:10.1f}" +
                 "".join(f" | {'(start)':>{col - 9}} {'':>7} " for _ in runs))
    for i in range(1, len(mission.waypoints)):
        row = f"{i + 1:>4} {mission.waypoints[i].t:10.1f}"
        for r in runs:
            a = r.arrivals[i - 1]
            mark = "*" if a.missed else " "
            row += f" | {_num(a.actual, '.1f', col - 9)} {_num(a.lag, '+.1f', 7)}{mark}"
        lines.append(row)
    if any(a.missed for r in runs for a in r.arrivals):
        lines.append("* reached by a pass-by, outside the acceptance circle")
    return lines


def summary_table(runs: Sequence[Run], results: Sequence[dict[str, Any]]) -> list[str]:
    """Per run: completion, lag max/rms, cross-track rms/max, step time median/p99, ..."""
    head = (f"{'run':<20} {'done':>4} {'lag max':>8} {'lag rms':>8} {'xtrack rms':>10} "
            f"{'xtrack max':>10} {'step med':>9} {'step p99':>9} {'sched':>6} {'infeas':>6} "
            f"{'in bnds':>7} {'wall s':>7}")
    lines = [head, f"{'':<20} {'':>4} {'s':>8} {'s':>8} {'m':>10} {'m':>10} {'us':>9} "
                   f"{'us':>9} {'plans':>6} {'':>6} {'':>7} {'':>7}", "-" * len(head)]
    for run, res in zip(runs, results):
        lag, xt, tm = res["lag"], res["cross_track"], res["solver"]["time_us"]
        lines.append(
            f"{run_title(run):<20} {'yes' if res['completed'] else 'NO':>4} "
            f"{_num(lag['max_abs'], '.2f', 8)} {_num(lag['rms'], '.2f', 8)} "
            f"{_num(xt['rms'], '.2f', 10)} {_num(xt['max'], '.2f', 10)} "
            f"{_num(tm['median'], '.1f', 9)} {_num(tm['p99'], '.1f', 9)} "
            f"{res['schedule']['updates']:>6} {res['schedule']['infeasible']:>6} "
            f"{'yes' if res['inputs']['within_bounds'] else 'NO':>7} {res['wall_s']:7.2f}")
    return lines


def text_report(runs: Sequence[Run], results: Optional[Sequence[dict[str, Any]]] = None) -> str:
    """The report printed by ``python -m pyharness mission``."""
    if not runs:
        return "no runs\n"
    results = list(results) if results is not None else [result(r) for r in runs]
    mission = runs[0].mission
    lines = [f"mission {mission.name} ({mission.file}): {len(mission.waypoints)} waypoints, "
             f"acceptance radius {mission.acceptance_radius:g} m, "
             + (f"current {mission.current_speed:g} m/s toward {mission.current_direction_deg:g}"
                " deg" if mission.has_current else "no current")
             + f", {mission.duration:g} s simulated at most", "",
             "Arrival times (wp 1 is the start; lag = actual - scheduled):",
             *arrival_table(runs), "",
             "Summary (step time: the whole autopilot step, measured in this process):",
             *summary_table(runs, results), *_world_lines(runs, results)]
    for run, res in zip(runs, results):
        others = {k: v for k, v in res["solver"]["status"].items() if k != "ok"}
        if others or not res["completed"] or res["non_finite"]:
            lines.append(f"  {run_title(run)}: NMPC statuses {res['solver']['status']}, "
                         f"steps {res['step_status']}, plant {res['plant_status']}")
        for name, ts in non_finite_samples(run).items():
            shown = ", ".join(f"{t:.1f}" for t in ts[:5]) + (" ..." if len(ts) > 5 else "")
            lines.append(f"  {run_title(run)}: WARNING non-finite {name} in {len(ts)} "
                         f"sample(s), t = {shown} s")
    return "\n".join(lines) + "\n"


def _world_lines(runs: Sequence[Run], results: Sequence[dict[str, Any]]) -> list[str]:
    """Lines of the mission report: the world flown (when not ideal) and per run the rudder
    rate rms, straight-leg rms, weave flag and largest heading overshoot."""
    titles = [run_title(r) for r in runs]
    if not results:
        return []
    lines = [""]
    flown = results[0].get("world", {})
    if not flown.get("ideal", True):
        lines.append("World: " + _describe_line(flown))
    lines.append(f"{'run':<20} {'rudder rate rms':>15} {'straight rms':>12} {'weave':>5} "
                 f"{'overshoot max':>13}")
    lines.append(f"{'':<20} {'deg/s':>15} {'deg':>12} {'':>5} {'deg':>13}")
    for title, res in zip(titles, results):
        rudder = res.get("rudder", {})

        def f(value: Any) -> str:
            return "-" if value is None else f"{value:.2f}"
        lines.append(f"{title:<20} {f(rudder.get('rate_rms_deg_s')):>15} "
                     f"{f(rudder.get('straight_rms_deg')):>12} "
                     f"{'yes' if res.get('weave') else 'no':>5} "
                     f"{f(res.get('heading_overshoot_deg', {}).get('max')):>13}")
    return lines


def _describe_line(flown: Mapping[str, Any]) -> str:
    plant, act, sensors = flown["plant"], flown["actuators"], flown["sensors"]
    parts = []
    if plant["model"] is not None:
        parts.append(f"plant {plant['model']}")
    if plant["scale"]:
        parts.append("scale " + ", ".join(f"{k} x{v:.3g}" for k, v in plant["scale"].items()))
    if plant["thrust_gain"] != 1.0:
        parts.append(f"thrust gain {plant['thrust_gain']:.3g}")
    if act["rudder_rate_deg_s"] is not None:
        parts.append(f"rudder rate {act['rudder_rate_deg_s']:g} deg/s")
    for key, name in (("rudder_tau_s", "rudder lag"), ("thrust_tau_s", "thrust lag")):
        if act[key]:
            parts.append(f"{name} {act[key]:g} s")
    noise = {k: v for k, v in sensors["state_noise"].items() if v}
    if noise:
        parts.append("state noise " + ", ".join(f"{k} {v:g}" for k, v in noise.items()))
    parts.append(f"seed {sensors['seed']}")
    return "; ".join(parts)
