"""The library's layering, checked: every call and every include between modules runs down.

A module is a folder of csrc/ (its public header in include/auvmpc/). The modules stand on
floors in this order, each allowed to use the ones below it and never one beside or above it:

    core < model < {solver, guidance, navigation} < schedule < autopilot < sim

Two graphs are read: the includes of every csrc/ file and public header, and the calls between
the library's object files (each object's undefined symbols matched to the object that defines
them, from `nm`). An edge from a module to one on its own floor or above is an arrow up, and
fails the check. The call graph's floors are counted too: the longest chain of calls between
files (files that call each other count as one), which must not exceed --max-floors.

    python tools/check_layers.py --source . --objects build/CMakeFiles/auvmpc_double.dir/csrc
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from pathlib import Path

FLOORS = {"core": 0, "model": 1, "solver": 2, "guidance": 2, "navigation": 2, "schedule": 3,
          "autopilot": 4, "sim": 5}
"""The floor of each module (csrc/<module>/)."""

PUBLIC = {"config.h": "core", "status.h": "core", "model.h": "model", "gmres.h": "solver",
          "cgmres.h": "solver", "guidance.h": "guidance", "estimator.h": "navigation",
          "navigation.h": "navigation", "schedule.h": "schedule", "autopilot.h": "autopilot",
          "sim.h": "sim", "auvmpc.h": "autopilot", "build_config.h": "core"}
"""The module each public header belongs to (auvmpc.h, the firmware face, sits with the
autopilot: it includes every firmware module and no simulator)."""

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def module_of(path: Path, source: Path) -> str:
    rel = path.resolve().relative_to(source.resolve())
    if rel.parts[0] == "include":
        return PUBLIC[rel.name]
    return rel.parts[1]


def arrow_up(user: str, used: str) -> bool:
    return used != user and FLOORS[used] >= FLOORS[user]


def include_edges(source: Path) -> list[tuple[Path, Path]]:
    files = sorted((source / "csrc").rglob("*.[ch]")) + sorted(
        (source / "include" / "auvmpc").glob("*.h"))
    edges = []
    for f in files:
        for name in INCLUDE.findall(f.read_text(encoding="utf-8")):
            if name.startswith("auvmpc/"):
                target = source / "include" / name
            else:
                target = (f.parent / name)
            if target.name in ("build_config.h",) or target.name.startswith("c_auv4"):
                continue
            if not target.exists():
                raise SystemExit(f"{f}: includes {name}, which does not exist")
            edges.append((f, target.resolve()))
    return edges


def call_edges(objects: Path, nm: str) -> tuple[list[Path], dict[Path, set[Path]]]:
    # objects straight under csrc/ are left from the flat layout of an older build tree
    objs = sorted(o for o in objects.rglob("*.o") if o.parent != objects)
    if not objs:
        raise SystemExit(f"no object files under {objects}")
    defined: dict[str, Path] = {}
    undefined: dict[Path, set[str]] = {}
    for o in objs:
        out = subprocess.run([nm, "--defined-only", "-g", str(o)], check=True,
                             capture_output=True, text=True).stdout
        for line in out.splitlines():
            parts = line.split()
            if len(parts) == 3:
                defined[parts[2]] = o
        out = subprocess.run([nm, "-u", str(o)], check=True, capture_output=True,
                             text=True).stdout
        undefined[o] = {line.split()[-1] for line in out.splitlines() if line.strip()}
    graph = {o: {defined[s] for s in undefined[o] if s in defined and defined[s] != o}
             for o in objs}
    return objs, graph


def floors(objs: list[Path], graph: dict[Path, set[Path]]) -> tuple[int, list[Path]]:
    """The longest chain of calls (strongly connected files condensed), and one such chain."""
    index: dict[Path, int] = {}
    low: dict[Path, int] = {}
    stack: list[Path] = []
    on: set[Path] = set()
    comp: dict[Path, int] = {}
    counter = [0]
    comps: list[list[Path]] = []

    for root in objs:  # Tarjan's algorithm, iterative (no recursion)
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = counter[0]
        counter[0] += 1
        stack.append(root)
        on.add(root)
        while work:
            node, it = work[-1]
            nxt = next(it, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter[0]
                    counter[0] += 1
                    stack.append(nxt)
                    on.add(nxt)
                    work.append((nxt, iter(sorted(graph[nxt]))))
                elif nxt in on:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                members = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp[w] = len(comps)
                    members.append(w)
                    if w == node:
                        break
                comps.append(members)
    # Tarjan emits components callees first: a component's depth follows from its callees'.
    depth = [1] * len(comps)
    best_next: list[int | None] = [None] * len(comps)
    for c, members in enumerate(comps):
        for m in members:
            for callee in graph[m]:
                d = comp[callee]
                if d != c and depth[d] + 1 > depth[c]:
                    depth[c] = depth[d] + 1
                    best_next[c] = d
    top = max(range(len(comps)), key=lambda c: depth[c])
    chain, c = [], top
    while c is not None:
        chain.append(sorted(comps[c])[0])
        c = best_next[c]
    return depth[top], chain


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--source", type=Path, required=True)
    parser.add_argument("--objects", type=Path, required=True,
                        help="the object files of one library build (csrc/ mirrored)")
    parser.add_argument("--nm", default="nm")
    parser.add_argument("--max-floors", type=int, default=8)
    args = parser.parse_args()
    source = args.source.resolve()
    bad = []
    for user, used in include_edges(source):
        mu, md = module_of(user, source), module_of(used, source)
        if arrow_up(mu, md):
            bad.append(f"include up: {user.relative_to(source)} ({mu}) -> "
                       f"{used.relative_to(source)} ({md})")
    objs, graph = call_edges(args.objects, args.nm)

    def mod(o: Path) -> str:
        return o.relative_to(args.objects.resolve() if args.objects.is_absolute()
                             else args.objects).parts[0]

    for o in objs:
        for callee in sorted(graph[o]):
            if arrow_up(mod(o), mod(callee)):
                bad.append(f"call up: {o.name} ({mod(o)}) -> {callee.name} ({mod(callee)})")
    n, chain = floors(objs, graph)
    print(f"{len(objs)} objects in {len({mod(o) for o in objs})} modules; calls stand on {n} "
          f"floors (max {args.max_floors}): " + " -> ".join(o.name.split('.')[0] for o in chain))
    for line in bad:
        print(line)
    if n > args.max_floors:
        print(f"{n} floors: more than {args.max_floors}")
    ok = not bad and n <= args.max_floors
    print("layers: OK, no arrow up" if ok else f"layers: FAILED ({len(bad)} arrows up)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
