"""Fuzzes the harness's file readers (mission, campaign, vehicle) with the documents of
pyharness.reader_fuzz: a fixed seed, a given number of documents, and a watchdog per document.

Each document is judged in a worker process (pyharness.reader_fuzz.judge): accepted, refused
with one "FILE: FIELD: RULE" line, or a finding (any other exception, a refusal of another
shape, a warning). A worker that does not answer within --timeout seconds is a hang, one that
dies a crash: both are findings, and a new worker takes over. The report (stdout, and with
--json a file) gives per reader the documents, accepted, refused and findings, and the slowest
document's time; --findings DIR keeps each finding's files.

Examples:
  python tools/fuzz_readers.py                          # 100,002 documents, seed 1
  python tools/fuzz_readers.py --count 3000 --readers vehicle --json out/fuzz.json
  python tools/fuzz_readers.py --count 100000 --findings out/fuzz_findings
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import multiprocessing.connection
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Optional

from hypothesis import HealthCheck, Phase, given, seed, settings

from pyharness import reader_fuzz
from pyharness.reader_fuzz import Document, Outcome

FINDINGS_KEPT = 50
"""Findings listed in the report (and saved) per reader; the count includes them all."""
CHUNK = 1000
"""Documents per hypothesis run: one run remembers every choice it made (a run of 33,000
documents grew past 2 GB in 12 minutes), a new run forgets them."""


# ---- the worker --------------------------------------------------------------------------------
def _serve(connection: multiprocessing.connection.Connection, real: str) -> None:
    """Judges the documents it receives until it receives None (in its own folder)."""
    with tempfile.TemporaryDirectory(prefix="fuzz_readers_") as folder:
        while True:
            document = connection.recv()
            if document is None:
                return
            connection.send(reader_fuzz.judge(document, real, Path(folder)))


class Watchdog:
    """A worker process and the time limit on each of its answers."""

    def __init__(self, real: str, timeout: float) -> None:
        self.real, self.timeout = real, timeout
        # fork where there is one: a restarted worker needs no new imports
        self.context = (multiprocessing.get_context("fork")
                        if "fork" in multiprocessing.get_all_start_methods()
                        else multiprocessing.get_context("spawn"))
        self._start()

    def _start(self) -> None:
        self.connection, child = self.context.Pipe()
        self.process = self.context.Process(target=_serve, args=(child, self.real), daemon=True)
        self.process.start()
        child.close()

    def _restart(self) -> None:
        self.process.kill()
        self.process.join()
        self._start()

    def judge(self, document: Document) -> Outcome:
        """The worker's outcome of @p document, or a finding if it hangs or dies."""
        start = time.perf_counter()
        self.connection.send(document)
        try:
            if self.connection.poll(self.timeout):
                answer: Outcome = self.connection.recv()
                return answer
            problem = f"hang: no answer within {self.timeout:g} s"
        except (EOFError, OSError):
            problem = f"crash: the worker died (exit code {self.process.exitcode})"
        self._restart()
        return Outcome(document.reader, "finding", problem, time.perf_counter() - start)

    def close(self) -> None:
        self.connection.send(None)
        self.process.join(timeout=10)
        if self.process.is_alive():
            self.process.kill()


# ---- the tally ---------------------------------------------------------------------------------
@dataclass
class Tally:
    """One reader's counts."""

    documents: int = 0
    accepted: int = 0
    refused: int = 0
    findings: int = 0
    reader_s: float = 0.0
    """Time in the reader, all documents (the rest is generating them)."""
    slowest_s: float = 0.0
    slowest: str = ""
    listed: list[dict[str, Any]] = field(default_factory=list)

    def add(self, document: Document, outcome: Outcome, keep: Optional[Path]) -> None:
        self.documents += 1
        self.reader_s += outcome.seconds
        if outcome.seconds > self.slowest_s:
            self.slowest_s, self.slowest = outcome.seconds, document.origin
        if outcome.verdict == "accepted":
            self.accepted += 1
        elif outcome.verdict == "refused":
            self.refused += 1
        else:
            self.findings += 1
            if len(self.listed) < FINDINGS_KEPT:
                self.listed.append({"message": outcome.message, "origin": document.origin,
                                    "saved": _save(document, keep, self.findings)})


def _save(document: Document, folder: Optional[Path], number: int) -> Optional[str]:
    """Writes a finding's files into @p folder/<reader>-<number>/; their folder."""
    if folder is None:
        return None
    target = folder / f"{document.reader}-{number:04d}"
    target.mkdir(parents=True, exist_ok=True)
    reader_fuzz.write(document, target)
    (target / "origin.txt").write_text(document.origin + "\n", encoding="utf-8",
                                       errors="backslashreplace")
    return str(target)


def _chunk(reader: str, count: int, chunk_seed: int, tally: Tally, watchdog: Watchdog,
           keep: Optional[Path]) -> None:
    """@p count documents of @p reader from one hypothesis run seeded @p chunk_seed."""
    @seed(chunk_seed)
    @settings(max_examples=count, database=None, deadline=None, phases=[Phase.generate],
              suppress_health_check=list(HealthCheck), print_blob=False)
    @given(reader_fuzz.documents(reader))
    def run(document: Document) -> None:
        tally.add(document, watchdog.judge(document), keep)

    run()


def fuzz(reader: str, count: int, fixed_seed: int, watchdog: Watchdog,
         keep: Optional[Path]) -> Tally:
    """@p count documents of @p reader: hypothesis runs of :data:`CHUNK` documents, the k-th
    seeded from (@p fixed_seed, k), so that the run is the same for the same arguments."""
    tally = Tally()
    for k, start in enumerate(range(0, count, CHUNK)):
        _chunk(reader, min(CHUNK, count - start), fixed_seed * 1_000_003 + k, tally, watchdog,
               keep)
    return tally


# ---- the report --------------------------------------------------------------------------------
def report(tallies: dict[str, Tally], wall_s: float, arguments: argparse.Namespace) -> str:
    lines = [f"fuzz_readers: seed {arguments.seed}, {arguments.real}, time limit "
             f"{arguments.timeout:g} s per document, {wall_s:.0f} s in all",
             f"{'reader':>9} {'documents':>10} {'accepted':>9} {'refused':>9} "
             f"{'findings':>9} {'reader_s':>9} {'slowest_s':>10}"]
    for reader, t in tallies.items():
        lines.append(f"{reader:>9} {t.documents:>10} {t.accepted:>9} {t.refused:>9} "
                     f"{t.findings:>9} {t.reader_s:>9.0f} {t.slowest_s:>10.3f}")
    total = sum(t.documents for t in tallies.values())
    found = sum(t.findings for t in tallies.values())
    lines.append(f"{'total':>9} {total:>10} {'':>9} {'':>9} {found:>9}")
    for reader, t in tallies.items():
        lines.append(f"{reader}: slowest document ({t.slowest_s:.3f} s): {t.slowest}")
        lines += [f"  finding: {f['message']}  [{f['origin']}]" for f in t.listed]
    return "\n".join(lines) + "\n"


def parse_arguments(argv: Optional[list[str]] = None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--count", type=int, default=100_002,
                        help="documents in all, shared evenly by the readers (default 100002)")
    parser.add_argument("--seed", type=int, default=1, help="hypothesis seed (default 1)")
    parser.add_argument("--readers", default=",".join(reader_fuzz.READERS),
                        help="comma-separated readers (default: mission,campaign,vehicle)")
    parser.add_argument("--real", choices=("double", "float"), default="double",
                        help="the library the mission and vehicle readers use")
    parser.add_argument("--timeout", type=float, default=30.0,
                        help="seconds a document may take before it is a hang (default 30; "
                        "the longest documents, 26 MB, take a few)")
    parser.add_argument("--json", type=Path, default=None, help="also write the report here")
    parser.add_argument("--findings", type=Path, default=None,
                        help="save each listed finding's files into this folder")
    return parser.parse_args(argv)


def main(argv: Optional[list[str]] = None) -> int:
    """Runs the fuzz; exit status 0 without findings, 1 with."""
    arguments = parse_arguments(argv)
    readers = [r for r in arguments.readers.split(",") if r]
    unknown = set(readers) - set(reader_fuzz.READERS)
    if unknown or arguments.count < len(readers):
        print(f"error: --readers {sorted(unknown)} unknown or --count too small", file=sys.stderr)
        return 2
    start = time.perf_counter()
    watchdog = Watchdog(arguments.real, arguments.timeout)
    tallies: dict[str, Tally] = {}
    try:
        for i, reader in enumerate(readers):
            count = arguments.count // len(readers) + (i < arguments.count % len(readers))
            tallies[reader] = fuzz(reader, count, arguments.seed, watchdog, arguments.findings)
            print(f"{reader}: {tallies[reader].documents} documents, "
                  f"{tallies[reader].findings} findings", file=sys.stderr, flush=True)
    finally:
        watchdog.close()
    wall_s = time.perf_counter() - start
    text = report(tallies, wall_s, arguments)
    print(text, end="")
    if arguments.json is not None:
        arguments.json.parent.mkdir(parents=True, exist_ok=True)
        arguments.json.write_text(json.dumps({
            "seed": arguments.seed, "real": arguments.real, "timeout_s": arguments.timeout,
            "count": arguments.count, "wall_s": round(wall_s, 1),
            "readers": {r: asdict(t) for r, t in tallies.items()}}, indent=1) + "\n")
    return 1 if any(t.findings for t in tallies.values()) else 0


if __name__ == "__main__":
    sys.exit(main())
