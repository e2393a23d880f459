"""Results per mission class and against each drawn generator parameter
(docs/WORLD_AND_CAMPAIGN.md, "Outputs"): what answers "does this controller hold on surveys with
20-100 m spacing?" from one campaign.

``breakdown(campaign, records)``
    summary.json's ``classes`` (the groups' counts and metrics per mission class, ``"file"``
    for missions listed as files, else the generator's name, over every mission of the class)
    and ``parameters`` (for each generator entry and each parameter it draws: the runs binned by
    the value drawn, per guidance / preset / real, with max |lag| and cross-track rms
    statistics);
``report_lines(summary)``
    their tables in report.txt.

Bins: a parameter with at most :data:`BINS` distinct values drawn (a choice, a small count) has
one bin per value; otherwise :data:`BINS` equal-width bins over the range drawn, the last one
closed. A per-leg parameter (polygon ``leg_length_m``, ``turn_deg``) is shown by its smallest
and its largest value of the run (``leg_length_m.min``, ``turn_deg.max``): the shortest leg and
the sharpest turn are where a run is hardest.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Optional

import numpy as np

from pyharness import campaign_generators as generators
from pyharness.campaign_file import Campaign
from pyharness.campaign_summary import _stats, group_stats, group_table, label, metric, trio

BINS = 5
"""Bins per parameter: 200 draws leave about 40 runs a bin and a law; 10 still show a trend."""
BIN_METRICS = ("lag.max_abs", "cross_track.rms")


def record_class(record: Mapping[str, Any], classes: Mapping[str, str]) -> str:
    """The mission class of a record: its entry's, else what the record says it flew."""
    if record["mission"] in classes:
        return classes[record["mission"]]
    generated = record.get("generator")
    return str(generated["generator"]) if isinstance(generated, Mapping) else "file"


def by_class(campaign: Campaign, records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """summary.json's ``classes``: sorted by class, guidance, preset, real."""
    classes = {entry.name: entry.mission_class for entry in campaign.missions}
    groups: dict[tuple[str, str, str, str], list[Mapping[str, Any]]] = {}
    for r in records:
        key = (record_class(r, classes), r["guidance"], r["preset"], r["real"])
        groups.setdefault(key, []).append(r)
    return [{"class": c, "guidance": law, "preset": preset, "real": real,
             "missions": sorted({m["mission"] for m in members}), **group_stats(members)}
            for (c, law, preset, real), members in sorted(groups.items())]


def parameter_values(record: Mapping[str, Any], name: str) -> list[tuple[str, Any]]:
    """(label, value) of parameter @p name in a generated run's record: itself, or the smallest
    and largest value of a per-leg one; none when the record does not have it."""
    params = record.get("generator", {}).get("params", {})
    value = params.get(name)
    if isinstance(value, list):
        numbers = [v for v in value if isinstance(v, (int, float)) and not isinstance(v, bool)]
        return [(f"{name}.min", min(numbers)), (f"{name}.max", max(numbers))] if numbers else []
    return [] if value is None else [(name, value)]


def bins(values: Sequence[Any]) -> list[tuple[Any, Any]]:
    """(lo, hi) of each bin of @p values (lo == hi: one value's bin); see the module doc."""
    distinct = sorted(set(values), key=lambda v: (isinstance(v, str), v))
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in distinct)
    if not numeric or len(distinct) <= BINS:
        return [(v, v) for v in distinct]
    edges = np.linspace(float(distinct[0]), float(distinct[-1]), BINS + 1)
    return [(float(a), float(b)) for a, b in zip(edges[:-1], edges[1:])]


def _inside(value: Any, lo: Any, hi: Any, last: bool) -> bool:
    if lo == hi:
        return bool(value == lo)
    return bool(lo <= value < hi or (last and value == hi))


def _bin_groups(members: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    groups: dict[tuple[str, str, str], list[Mapping[str, Any]]] = {}
    for r in members:
        groups.setdefault((r["guidance"], r["preset"], r["real"]), []).append(r)
    return [{"guidance": law, "preset": preset, "real": real, "runs": len(rs),
             "completed": sum(1 for r in rs if r["result"].get("completed")),
             "metrics": {name: _stats([v for v in (metric(r["result"], name) for r in rs)
                                       if v is not None]) for name in BIN_METRICS}}
            for (law, preset, real), rs in sorted(groups.items())]


def _one_parameter(entry: generators.GeneratorEntry, name: str, unit: str,
                   pairs: Sequence[tuple[Any, Mapping[str, Any]]]) -> dict[str, Any]:
    edges = bins([v for v, _ in pairs])
    out = []
    for i, (lo, hi) in enumerate(edges):
        inside = [r for v, r in pairs if _inside(v, lo, hi, i == len(edges) - 1)]
        out.append({"lo": lo, "hi": hi, "runs": len(inside), "groups": _bin_groups(inside)})
    return {"mission": entry.name, "generator": entry.generator, "parameter": name,
            "unit": unit, "bins": out}


def by_parameter(campaign: Campaign,
                 records: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """summary.json's ``parameters``: per generator entry (in the file's order), per drawn
    parameter (in the generator's order)."""
    out = []
    for entry in campaign.missions:
        gen = entry.generator
        if gen is None:
            continue
        members = [r for r in records if r["mission"] == entry.name and "generator" in r]
        spec = generators.generators()[gen.generator]
        for name in gen.drawn:
            labelled: dict[str, list[tuple[Any, Mapping[str, Any]]]] = {}
            for r in members:
                for text, value in parameter_values(r, name):
                    labelled.setdefault(text, []).append((value, r))
            for text, pairs in labelled.items():
                out.append(_one_parameter(gen, text, spec.param(name).unit, pairs))
    return out


def breakdown(campaign: Campaign, records: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The keys summary.json adds (see the module doc)."""
    return {"classes": by_class(campaign, records),
            "parameters": by_parameter(campaign, records)}


# ---- report.txt --------------------------------------------------------------------------------
def _bin_text(lo: Any, hi: Any) -> str:
    if lo == hi:
        return str(lo) if isinstance(lo, (str, int)) else f"{lo:.4g}"
    return f"{lo:.4g} - {hi:.4g}"


def _parameter_lines(item: Mapping[str, Any]) -> list[str]:
    names = sorted({(g["guidance"], g["preset"], g["real"]) for b in item["bins"]
                    for g in b["groups"]})
    unit = f" ({item['unit']})" if item["unit"] else ""
    head = f"  {'bin':<17}" + "".join(
        f" {label({'guidance': n[0], 'preset': n[1], 'real': n[2]}):>28}" for n in names)
    sub = f"  {'':<17}" + "".join(f" {'runs':>4} {'max|lag| med/p90/max':>23}" for _ in names)
    entry = item["mission"] if item["mission"] == item["generator"] else \
        f"{item['mission']} ({item['generator']})"
    lines = [f"{entry}, {item['parameter']}{unit}:", head, sub]
    for b in item["bins"]:
        by_name = {(g["guidance"], g["preset"], g["real"]): g for g in b["groups"]}
        cells = []
        for n in names:
            g: Optional[Mapping[str, Any]] = by_name.get(n)
            cells.append(f" {0:>4} {'-':>23}" if g is None else
                         f" {g['runs']:>4} {trio(g['metrics']['lag.max_abs']):>23}")
        lines.append(f"  {_bin_text(b['lo'], b['hi']):<17}" + "".join(cells))
    return lines


def report_lines(summary: Mapping[str, Any]) -> list[str]:
    """The per-class table, then one binned table per drawn generator parameter."""
    classes = summary.get("classes", [])
    lines: list[str] = []
    if classes:
        lines += ["Per mission class (\"file\": the missions listed as files; else the "
                  "generator), over every mission of the class:",
                  *group_table([(f"{c['class']} {label(c)}", c) for c in classes]), ""]
    parameters = summary.get("parameters", [])
    if parameters:
        lines += [f"Against each drawn generator parameter: runs and max |lag| (s) median / p90 "
                  f"/ max per bin of the value drawn ({BINS} equal-width bins over the range "
                  "drawn, or one per value; a per-leg parameter by its smallest (.min) and "
                  "largest (.max) value of the run):"]
        for item in parameters:
            lines += [*_parameter_lines(item), ""]
    return lines
