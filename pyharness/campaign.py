"""Monte-Carlo campaigns (docs/WORLD_AND_CAMPAIGN.md, "Campaign file"): every draw of the world
for every mission x guidance x preset x real type, run locally on every core or on a Dask
cluster, with the same results either way.

The pieces live one idea a module, each usable on its own, from the bottom up:

:mod:`pyharness.campaign_file`
    the file, its checks, the draws and the runs (``load_campaign``, ``draw_world``,
    ``run_specs``);
:mod:`pyharness.campaign_runs`
    flying runs (``run_one``, ``execute``);
:mod:`pyharness.campaign_summary`
    summary.json's object and the text report, from the records sorted by key (the same
    whatever the order the runs finished in);
:mod:`pyharness.campaign_plots`
    the figures.

This module is their top: :func:`run_campaign` writes the outputs (runs.jsonl, summary.json,
report.txt, plots).
"""

from __future__ import annotations

import json
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Optional

from pyharness import campaign_plots
from pyharness.campaign_file import Campaign, run_specs
from pyharness.campaign_runs import execute
from pyharness.campaign_summary import progress_bar, read_records, summarise, text_report
from pyharness.plots import PlotsUnavailable

def run_campaign(campaign: Campaign, out: Path, scheduler: Optional[str] = None,
                 workers: Optional[int] = None, resume: bool = False, plots: bool = True,
                 log: Callable[[str], None] = lambda s: print(s, file=sys.stderr),
                 figures: Optional[list[Path]] = None) -> dict[str, Any]:
    """Runs (the rest of) @p campaign into @p out and writes every output; returns the
    summary. The plots are drawn last, from the results already written: without matplotlib,
    or when they cannot be drawn, one line to @p log says so; @p figures, when given,
    receives the files written."""
    out.mkdir(parents=True, exist_ok=True)
    runs_path = out / "runs.jsonl"
    specs = run_specs(campaign)
    keys = {s["key"] for s in specs}
    done = [r for r in read_records(runs_path) if r["key"] in keys] if resume else []
    done_keys = {r["key"] for r in done}
    todo = [s for s in specs if s["key"] not in done_keys]
    if resume:  # rewrite without partial lines or runs of another campaign
        runs_path.write_text("".join(json.dumps(r, allow_nan=False) + "\n" for r in done))
    else:
        runs_path.write_text("")
    where = (f"the Dask cluster at {scheduler}" if scheduler is not None
             else f"{workers or os.cpu_count() or 1} local process(es)")
    log(f"campaign {campaign.name}: {len(specs)} runs, {len(done)} already in {runs_path}, "
        f"{len(todo)} to run on {where}")
    records = list(done)
    bar = progress_bar(len(specs), len(done))
    start = time.perf_counter()
    with runs_path.open("a") as stream:
        def on_record(record: dict[str, Any]) -> None:
            stream.write(json.dumps(record, allow_nan=False) + "\n")
            stream.flush()
            records.append(record)
            if bar is not None:
                bar.update(1)
        try:
            execute(todo, on_record, scheduler=scheduler, workers=workers)
        finally:
            if bar is not None:
                bar.close()
    wall = time.perf_counter() - start
    summary = summarise(campaign, records)
    (out / "summary.json").write_text(json.dumps(summary, indent=1, allow_nan=False) + "\n")
    (out / "report.txt").write_text(text_report(summary, [r for r in records
                                                          if r["key"] not in done_keys],
                                                wall, where))
    if plots:
        try:  # matplotlib is optional: campaign_plots imports it only when it draws
            written = campaign_plots.write(campaign, summary, records,
                                           {s["key"]: s for s in specs}, out)
        except PlotsUnavailable as exc:
            log(f"no plots: {exc}")
        except Exception as exc:  # noqa: BLE001  the results are written: never lose them
            log(f"no plots: {type(exc).__name__}: {exc}")
        else:
            if figures is not None:
                figures.extend(written)
    return summary
