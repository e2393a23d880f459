"""Flying a campaign's runs (:func:`pyharness.campaign_file.run_specs`): one run as a pure
function of its spec, and many in a local process pool or on a Dask cluster, with the same
records either way.

``run_one(spec)``
    validates, flies the run in C and returns its record (``runs.jsonl`` line: key, mission,
    guidance, preset, real, draw, world, result, timing, the mission file it was read from or
    generated for (``file``), the mission it flew, complete (``mission_document``), and for a
    generated mission its ``generator`` record: the parameters drawn);
``execute(specs, ...)``
    runs the specs in a local process pool (every core by default) or through
    ``distributed.Client(scheduler)``, calling back as runs finish.
"""

from __future__ import annotations

import copy
import json
import os
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, Optional

from pyharness import report, runner
from pyharness.mission import parse_mission

def fly_spec(spec: Mapping[str, Any]) -> Any:
    """The :class:`pyharness.runner.Run` of a spec (for plots that need the samples)."""
    mission = parse_mission(json.dumps(spec["document"]), f"{spec['file']} (draw "
                            f"{spec['draw']})", base_dir=Path(spec["file"]).resolve().parent)
    return runner.execute(runner.prepare(mission, spec["guidance"], spec["preset"],
                                         spec["real"]), rpm=False)


def run_one(spec: Mapping[str, Any]) -> dict[str, Any]:
    """One run: a pure function of @p spec (the same record on any machine or process, but for
    the timing fields)."""
    start = time.perf_counter()
    run = fly_spec(spec)
    result = report.result(run)
    total = time.perf_counter() - start
    record = {"key": spec["key"], "mission": spec["mission"], "guidance": spec["guidance"],
              "preset": spec["preset"], "real": spec["real"], "draw": spec["draw"],
              "world": spec["world"], "result": result,
              "timing": {"total_s": total, "c_s": run.wall_s, "pid": os.getpid()},
              # what it flew, complete: a run replays as a plain mission file
              # (pyharness campaign-replay), generated or not
              "file": spec["file"], "mission_document": spec["document"]}
    if "generator" in spec:
        record["generator"] = spec["generator"]
    return record


def comparable(record: Mapping[str, Any]) -> dict[str, Any]:
    """@p record without what depends on the machine (timing, wall and step times)."""
    out = copy.deepcopy(dict(record))
    out.pop("timing", None)
    result = out.get("result", {})
    result.pop("wall_s", None)
    solver = result.get("solver", {})
    solver.pop("time_us", None)
    return out


def execute(specs: Sequence[Mapping[str, Any]], on_record: Callable[[dict[str, Any]], None],
            scheduler: Optional[str] = None, workers: Optional[int] = None) -> None:
    """Runs @p specs and calls @p on_record with each record as it finishes (in the caller's
    process): on the Dask cluster at @p scheduler, else in a local pool of @p workers processes
    (default: every core; 1: in this process)."""
    if not specs:
        return
    if scheduler is not None:
        from distributed import Client, as_completed
        # distributed ships type hints, but not for these two: the only untyped calls here.
        with Client(scheduler, timeout="30s") as client:  # type: ignore[no-untyped-call]
            futures = client.map(run_one, list(specs), key=[f"auvmpc-run-{s['key']}"
                                                          for s in specs], pure=False)
            for future in as_completed(futures):  # type: ignore[no-untyped-call]
                on_record(future.result())
                future.release()
        return
    count = workers or os.cpu_count() or 1
    if count == 1:
        for spec in specs:
            on_record(run_one(spec))
        return
    import concurrent.futures
    import multiprocessing
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=count, mp_context=context) as pool:
        futures = [pool.submit(run_one, spec) for spec in specs]
        for future in concurrent.futures.as_completed(futures):
            on_record(future.result())
