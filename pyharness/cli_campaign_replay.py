"""Writes one run of a campaign's runs.jsonl as a plain mission file (docs/WORLD_AND_CAMPAIGN.md,
"Replaying a run"): the mission it flew, complete (a generated mission with every waypoint and
time, base and the draw's world written in), with controller.guidance and controller.preset set
to the run's, so that `pyharness mission FILE --real REAL` flies that run again and gives its
result (timing fields aside).

RUNS is the runs.jsonl of a campaign's output folder; --run is the run's key as runs.jsonl and
report.txt write it (MISSION/GUIDANCE/PRESET/REAL/DRAW, e.g. survey/los/default/double/000003).
Without --run the keys are listed, one a line. The mission is written to --out (default: stdout)
after the mission checker has accepted it.

Examples:
  python -m pyharness campaign-replay out/g3/runs.jsonl
  python -m pyharness campaign-replay out/g3/runs.jsonl --run survey/pp/default/double/000007 \\
      --out survey_7.json
  python -m pyharness mission survey_7.json --real double --out out/survey_7
"""

from __future__ import annotations

import argparse
import copy
import json
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pyharness.checker import Checker
from pyharness.mission import MissionError

HELP = "write one run of a campaign's runs.jsonl as a mission file that flies it again"

EXIT_BAD_INPUT = 2


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the campaign-replay command."""
    parser.add_argument("runs", metavar="RUNS", type=Path,
                        help="a campaign's runs.jsonl, e.g. out/g3/runs.jsonl")
    # dest "key": args.run is the command's function (pyharness.__main__)
    parser.add_argument("--run", metavar="KEY", dest="key", default=None,
                        help="the run's key, e.g. survey/los/default/double/000003 (default: "
                        "list the keys)")
    parser.add_argument("--out", metavar="FILE", type=Path, default=None,
                        help="mission file to write (default: stdout)")


def _absolute_models(doc: dict[str, Any], base_dir: Path, file: str) -> None:
    """A vehicle named by a path relative to the run's mission file is written as its absolute
    path, so that the replayed file flies the same vehicle from wherever it is saved."""
    checker = Checker(file, base_dir)
    if isinstance(doc.get("model"), str):
        doc["model"] = checker.model(doc["model"])
    plant = doc.get("plant")
    if isinstance(plant, dict) and isinstance(plant.get("model"), str):
        plant["model"] = checker.model(plant["model"], where="plant.model")


def replay_document(record: Mapping[str, Any], file: str = "<replay>") -> dict[str, Any]:
    """The mission file of a runs.jsonl record (see the module doc); MissionError when the
    record holds no complete mission (written before records carried one) or a vehicle path
    that no longer resolves."""
    if not isinstance(record.get("mission_document"), dict):
        raise MissionError(file, str(record.get("key")), "the record holds no mission_document "
                           "(runs.jsonl written before records carried the mission they flew: "
                           "fly the campaign again)")
    doc = copy.deepcopy(dict(record["mission_document"]))
    controller = doc.get("controller")
    doc["controller"] = {**(controller if isinstance(controller, dict) else {}),
                         "guidance": record["guidance"], "preset": record["preset"]}
    source = record.get("file")
    base_dir = Path(source).resolve().parent if isinstance(source, str) else Path.cwd()
    _absolute_models(doc, base_dir, file)
    return doc


def run(args: argparse.Namespace) -> int:
    from pyharness.campaign_summary import read_records
    from pyharness.mission import parse_mission
    if not args.runs.is_file():
        print(f"error: {args.runs}: (file): file not found", file=sys.stderr)
        return EXIT_BAD_INPUT
    records = sorted(read_records(args.runs), key=lambda r: str(r["key"]))
    if args.key is None:
        print("\n".join(str(r["key"]) for r in records))
        return 0
    found = [r for r in records if r["key"] == args.key]
    if not found:
        known = ", ".join(str(r["key"]) for r in records[:3])
        print(f"error: {args.runs}: --run: no run {args.key!r} ({len(records)} runs"
              + (f", e.g. {known}" if known else "") + "; without --run: every key)",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    name = str(args.out) if args.out is not None else "<stdout>"
    try:
        doc = replay_document(found[0], name)
        parse_mission(json.dumps(doc), name, base_dir=Path.cwd())  # what `mission` will accept
    except MissionError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    text = json.dumps(doc, indent=1, allow_nan=False) + "\n"
    if args.out is None:
        sys.stdout.write(text)
    else:
        args.out.write_text(text)
        print(f"wrote {args.out}: mission {doc.get('name')} of run {args.key}; fly it again: "
              f"pyharness mission {args.out} --real {found[0]['real']}", file=sys.stderr)
    return 0
