#!/usr/bin/env python3
"""A fuzzing campaign over every per-entry-point libFuzzer harness (docs/ROBUSTNESS.md,
"Fuzzing per entry point").

For each harness (fuzz/harnesses.cmake) and real type: fuzz for a budget (seconds and/or
executions) from fuzz/corpus/<harness> and fuzz/regressions/<harness>, in libFuzzer's fork mode
(-fork=N, default 1; 0 fuzzes in process); then merge and minimise the corpus (-merge=1 of the old
corpus and the new inputs into a fresh directory, which replaces fuzz/corpus/<harness>/, once per
real type so that inputs new to either build stay), measure the edges and features of the merged
corpus, and write a report: <report-dir>/campaign.json and campaign.md (harness, real type,
executions, exec/s, edges, features, corpus size, findings). Findings are libFuzzer's artifact
files (crash-, timeout-, oom-, leak-), kept in <report-dir>/<harness>-<real>/artifacts/; a real
one is fixed in csrc/ and its input copied to fuzz/regressions/<harness>/ (replayed by ctest).

    python3 tools/fuzz_campaign.py --seconds 60                  # every harness, double
    python3 tools/fuzz_campaign.py --build-dir build-fuzz --harness model --runs 1000000
    python3 tools/fuzz_campaign.py --real double --real float --fork 2 --seconds 300
    python3 tools/fuzz_campaign.py --seconds 120 --harness-seconds guidance=300

Python 3.11 standard library only. The fuzzers run under `nice -n 19` (--nice), one at a time.
"""
from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FINDING_PREFIXES = ("crash-", "timeout-", "oom-", "leak-", "slow-unit-")
# libFuzzer's status lines: "#123 NEW cov: 4 ft: 5 corp: 6/70b ..." in process, and
# "#123: cov: 4 ft: 5 corp: 6 exec/s: 7 oom/timeout/crash: 0/0/0 time: 8s ..." in fork mode.
STATUS = re.compile(r"^#(\d+):?\s.*?cov: (\d+) ft: (\d+) corp: (\d+)")
EXECUTED = re.compile(r"^stat::number_of_executed_units: (\d+)")


def harnesses() -> list[str]:
    text = (ROOT / "fuzz" / "harnesses.cmake").read_text(encoding="utf-8")
    match = re.search(r"set\(AUVMPC_FUZZ_HARNESSES\s+([^)]*)\)", text)
    if not match:
        sys.exit("fuzz/harnesses.cmake: no set(AUVMPC_FUZZ_HARNESSES ...)")
    return match.group(1).split()


def build(build_dir: Path, clang: str) -> None:
    """Configures (once) and builds the libFuzzer project fuzz/ with clang."""
    if not (build_dir / "CMakeCache.txt").exists():
        subprocess.run(["cmake", "-S", str(ROOT / "fuzz"), "-B", str(build_dir),
                        f"-DCMAKE_C_COMPILER={clang}", "-DCMAKE_BUILD_TYPE=RelWithDebInfo"],
                       check=True)
    subprocess.run(["cmake", "--build", str(build_dir), "--parallel", "2"], check=True)


def run_logged(cmd: list[str], log: Path, nice: int) -> tuple[int, float]:
    """Runs @p cmd with its output in @p log; returns (exit code, wall seconds)."""
    if nice > 0 and shutil.which("nice"):
        cmd = ["nice", "-n", str(nice)] + cmd
    env = dict(os.environ)
    env.setdefault("ASAN_OPTIONS", "detect_leaks=1:abort_on_error=1")
    env.setdefault("UBSAN_OPTIONS", "print_stacktrace=1:halt_on_error=1")
    start = time.monotonic()
    with log.open("w", encoding="utf-8") as out:
        out.write("$ " + " ".join(cmd) + "\n")
        out.flush()
        rc = subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT, env=env).returncode
    return rc, time.monotonic() - start


def parse(log: Path) -> dict:
    """Executions and the last coverage line of a libFuzzer log."""
    executions, last = None, None
    for line in log.read_text(encoding="utf-8", errors="replace").splitlines():
        m = STATUS.match(line)
        if m:
            last = [int(g) for g in m.groups()]
        m = EXECUTED.match(line)
        if m:
            executions = int(m.group(1))
    if executions is None and last is not None:
        executions = last[0]  # fork mode: the status lines count the jobs' executions
    return {"executions": executions or 0,
            "edges": last[1] if last else 0, "features": last[2] if last else 0}


def findings(artifacts: Path) -> list[str]:
    return sorted(p.name for p in artifacts.iterdir() if p.name.startswith(FINDING_PREFIXES))


def fuzz_one(exe: Path, harness: str, real: str, args, work: Path) -> dict:
    corpus, artifacts = work / "corpus", work / "artifacts"
    for d in (corpus, artifacts):
        d.mkdir(parents=True, exist_ok=True)
    seeds = [ROOT / "fuzz" / kind / harness for kind in ("corpus", "regressions")]
    seeds = [d for d in seeds if d.is_dir()]
    cmd = [str(exe), f"-max_len={args.max_len}", f"-timeout={args.timeout}",
           "-rss_limit_mb=2048", "-print_final_stats=1", f"-artifact_prefix={artifacts}/"]
    seconds = args.budget.get(harness, args.seconds)
    if seconds:
        cmd.append(f"-max_total_time={seconds}")
    if args.runs:
        cmd.append(f"-runs={args.runs}")
    if args.fork > 0:
        cmd += [f"-fork={args.fork}", "-ignore_crashes=1"]
    cmd += [str(corpus)] + [str(d) for d in seeds]
    rc, wall = run_logged(cmd, work / "fuzz.log", args.nice)
    row = {"harness": harness, "real": real, "exit_code": rc, "seconds": round(wall, 1)}
    row.update(parse(work / "fuzz.log"))
    row["exec_per_s"] = round(row["executions"] / wall) if wall > 0 else 0
    row["findings"] = findings(artifacts)
    return row


def merge(exes: dict[str, Path], harness: str, works: dict[str, Path], args, report: Path) -> dict:
    """Minimises fuzz/corpus/<harness> with the new inputs into a fresh directory, which then
    replaces the corpus; returns its size and the edges and features one replay of it reaches.
    One -merge=1 pass per real type built (@p exes: both, even when only one was fuzzed), so an
    input that only the other build needs stays."""
    target = ROOT / "fuzz" / "corpus" / harness
    fresh = report / f"{harness}-merged"
    shutil.rmtree(fresh, ignore_errors=True)
    fresh.mkdir(parents=True)
    sources = [str(target)] if target.is_dir() else []
    sources += [str(w / "corpus") for w in works.values()]
    for real, exe in exes.items():
        rc, _ = run_logged([str(exe), "-merge=1", f"-max_len={args.max_len}",
                            f"-timeout={args.timeout}", str(fresh)] + sources,
                           report / f"{harness}-{real}-merge.log", args.nice)
        if rc != 0:
            sys.exit(f"merge of {harness} ({real}) failed: see {report}/{harness}-{real}-merge.log")
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(fresh, target)
    stats = {}
    for real, exe in exes.items():
        log = report / f"{harness}-{real}-replay.log"
        run_logged([str(exe), "-runs=0", f"-max_len={args.max_len}", str(target)], log, args.nice)
        replay = parse(log)
        stats[real] = {"edges": replay["edges"], "features": replay["features"]}
    return {"corpus": len(list(target.iterdir())), "replay": stats}


def markdown(rows: list[dict], totals: dict) -> str:
    lines = ["| harness | real | executions | exec/s | edges | features | corpus | findings |",
             "|---|---|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        found = ", ".join(r["findings"]) if r["findings"] else "none"
        lines.append(f"| {r['harness']} | {r['real']} | {r['executions']:,} | "
                     f"{r['exec_per_s']:,} | {r['corpus_edges']} | {r['corpus_features']} | "
                     f"{r['corpus']} | {found} |")
    lines.append(f"| **total** | | **{totals['executions']:,}** | | | | "
                 f"{totals['corpus']} | {totals['findings']} |")
    return "\n".join(lines) + "\n"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", type=Path, default=ROOT / "build-fuzz",
                    help="libFuzzer build of fuzz/ (configured with clang if absent)")
    ap.add_argument("--no-build", action="store_true", help="use the build dir as it is")
    ap.add_argument("--clang", default=shutil.which("clang") or "clang")
    ap.add_argument("--harness", action="append", help="harness to run (default: all)")
    ap.add_argument("--real", action="append", choices=["double", "float"],
                    help="real type (repeatable; default double)")
    ap.add_argument("--seconds", type=int, default=0, help="fuzzing seconds per harness")
    ap.add_argument("--harness-seconds", action="append", default=[], metavar="NAME=SECONDS",
                    help="fuzzing seconds of one harness, overriding --seconds (repeatable)")
    ap.add_argument("--runs", type=int, default=0, help="executions per harness")
    ap.add_argument("--fork", type=int, default=1, help="libFuzzer -fork=N (0: in process)")
    ap.add_argument("--max-len", type=int, default=512)
    ap.add_argument("--timeout", type=int, default=30, help="seconds one input may take")
    ap.add_argument("--nice", type=int, default=19)
    ap.add_argument("--no-merge", action="store_true", help="leave fuzz/corpus as it is")
    ap.add_argument("--report-dir", type=Path, help="default: <build-dir>/campaign")
    args = ap.parse_args()
    if not args.seconds and not args.runs:
        args.seconds = 60
    args.budget = {}
    for item in args.harness_seconds:
        name, _, value = item.partition("=")
        if not value.isdigit():
            ap.error(f"--harness-seconds {item}: NAME=SECONDS")
        args.budget[name] = int(value)
    reals = args.real or ["double"]
    names = args.harness or harnesses()
    unknown = sorted(set(names) - set(harnesses()))
    if unknown:
        ap.error(f"unknown harness {', '.join(unknown)} (fuzz/harnesses.cmake)")
    build_dir = args.build_dir.resolve()
    if not args.no_build:
        build(build_dir, args.clang)
    report = (args.report_dir or build_dir / "campaign").resolve()
    report.mkdir(parents=True, exist_ok=True)
    rows = []
    for harness in names:
        exes = {real: build_dir / f"fuzz_{harness}_{real}" for real in reals}
        missing = [str(e) for e in exes.values() if not e.exists()]
        if missing:
            sys.exit(f"not built: {', '.join(missing)}")
        works = {}
        for real, exe in exes.items():
            works[real] = report / f"{harness}-{real}"
            shutil.rmtree(works[real] / "corpus", ignore_errors=True)
            row = fuzz_one(exe, harness, real, args, works[real])
            print(f"{harness} {real}: {row['executions']:,} executions, {row['exec_per_s']:,}/s, "
                  f"findings: {len(row['findings'])}", flush=True)
            rows.append(row)
        if args.no_merge:
            merged = {"corpus": 0, "replay": {}}
        else:
            built = {real: build_dir / f"fuzz_{harness}_{real}" for real in ("double", "float")}
            built = {real: exe for real, exe in built.items() if exe.exists()}
            merged = merge(built, harness, works, args, report)
        for row in rows:
            if row["harness"] == harness:
                row["corpus"] = merged["corpus"]
                replay = merged["replay"].get(row["real"], {})
                row["corpus_edges"] = replay.get("edges", row["edges"])
                row["corpus_features"] = replay.get("features", row["features"])
    totals = {"executions": sum(r["executions"] for r in rows),
              "corpus": sum({r["harness"]: r["corpus"] for r in rows}.values()),
              "findings": sum(len(r["findings"]) for r in rows)}
    result = {"fork": args.fork, "seconds": args.seconds, "budget": args.budget,
              "runs": args.runs,
              "rows": rows, "totals": totals}
    (report / "campaign.json").write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    (report / "campaign.md").write_text(markdown(rows, totals), encoding="utf-8")
    print(markdown(rows, totals))
    print(f"report: {report}/campaign.json, {report}/campaign.md")
    return 1 if totals["findings"] else 0


if __name__ == "__main__":
    sys.exit(main())
