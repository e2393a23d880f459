"""Compares two runs of embedded/m4_mission.c (the M4 image under QEMU and its host twin).

    python3 compare_m4.py m4.txt host.txt --params data/c_auv4_surrogate.json [--exact]
                          [--full-scale-tol 2e-3]

Checks, step by step: the same header (real type, steps, dt), the same number of steps, the
same integer columns (active waypoint, switch, plan, planning, status) at every step, at least
two waypoint switches, no non-finite or out-of-bounds command on either side; then the three
commands F_T, delta2, delta4:
  --exact           every command bit-identical (and the measured states too);
  otherwise         |a - b| <= tol * full scale of the command (the larger bound magnitude
                    from the parameter file: 249.8 N, 15 deg), tol = --full-scale-tol.
Prints the agreement figures either way: bit-identical steps, the largest plain relative
difference |a - b| / max(|a|, |b|) of F_T, and the largest difference over full scale of each
command. Exit status 0 when every check passes. Python standard library only.
"""

from __future__ import annotations

import argparse
import json
import math
import struct
import sys

INT_COLUMNS = ("wp", "switched", "planned", "planning", "status")
COMMANDS = ("F_T", "delta2", "delta4")
STATES = ("x", "y", "psi", "u", "v", "r")


def decode(word: str) -> float:
    if len(word) == 8:
        return struct.unpack(">f", bytes.fromhex(word))[0]
    if len(word) == 16:
        return struct.unpack(">d", bytes.fromhex(word))[0]
    raise ValueError(f"not a hex real: {word!r}")


def load(path: str) -> dict:
    header, steps, end = None, [], None
    with open(path, encoding="ascii", errors="replace") as f:
        for line in f:
            fields = line.split()
            if not fields:
                continue
            if fields[0] == "H":
                header = dict(item.split("=", 1) for item in fields[3:] if "=" in item)
            elif fields[0] == "S":
                ints = tuple(int(v) for v in fields[2:2 + len(INT_COLUMNS)])
                words = fields[2 + len(INT_COLUMNS):]
                if len(words) != len(COMMANDS) + len(STATES):
                    raise ValueError(f"{path}: malformed line {line!r}")
                steps.append((int(fields[1]), ints, words))
            elif fields[0] == "E":
                end = {k: int(v) for k, v in (item.split("=", 1) for item in fields[1:])}
    if header is None or end is None:
        raise ValueError(f"{path}: no header or no end line (did the run stop early?)")
    return {"header": header, "steps": steps, "end": end}


def full_scales(params_path: str) -> list[float]:
    with open(params_path, encoding="utf-8") as f:
        bounds = json.load(f)["bounds"]
    return [max(abs(v) for v in bounds["F_T"]),
            math.radians(max(abs(v) for v in bounds["delta2_deg"])),
            math.radians(max(abs(v) for v in bounds["delta4_deg"]))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("target")
    ap.add_argument("host")
    ap.add_argument("--params", required=True)
    ap.add_argument("--exact", action="store_true")
    ap.add_argument("--full-scale-tol", type=float, default=2e-3)
    args = ap.parse_args()
    a, b = load(args.target), load(args.host)
    scale = full_scales(args.params)
    errors: list[str] = []

    for key in ("real", "steps", "dt"):
        if a["header"].get(key) != b["header"].get(key):
            errors.append(f"header {key}: {a['header'].get(key)} vs {b['header'].get(key)}")
    if len(a["steps"]) != len(b["steps"]):
        errors.append(f"steps: {len(a['steps'])} vs {len(b['steps'])}")
    for name, run in (("target", a), ("host", b)):
        if run["end"]["nonfinite"] or run["end"]["outofbounds"]:
            errors.append(f"{name}: {run['end']['nonfinite']} non-finite, "
                          f"{run['end']['outofbounds']} out-of-bounds commands")

    switches_a = [k for k, ints, _ in a["steps"] if ints[1]]
    switches_b = [k for k, ints, _ in b["steps"] if ints[1]]
    if switches_a != switches_b:
        errors.append(f"waypoint switches at steps {switches_a} vs {switches_b}")
    if len(switches_a) < 2:
        errors.append(f"only {len(switches_a)} waypoint switches in the segment (need >= 2)")

    identical = 0
    first_int_mismatch = None
    worst_rel_ft = (0.0, -1)
    worst_fs = [(0.0, -1)] * len(COMMANDS)
    worst_state = [0.0] * len(STATES)
    for (ka, ia, wa), (kb, ib, wb) in zip(a["steps"], b["steps"]):
        if ka != kb or ia != ib:
            if first_int_mismatch is None:
                first_int_mismatch = (ka, ia, ib)
            continue
        if wa == wb:
            identical += 1
        va = [decode(w) for w in wa]
        vb = [decode(w) for w in wb]
        if not all(math.isfinite(v) for v in va + vb):
            errors.append(f"step {ka}: non-finite value")
            continue
        for j in range(len(COMMANDS)):
            d = abs(va[j] - vb[j])
            if d / scale[j] > worst_fs[j][0]:
                worst_fs[j] = (d / scale[j], ka)
        d, m = abs(va[0] - vb[0]), max(abs(va[0]), abs(vb[0]))
        if m > 0 and d / m > worst_rel_ft[0]:
            worst_rel_ft = (d / m, ka)
        for j in range(len(STATES)):
            worst_state[j] = max(worst_state[j], abs(va[3 + j] - vb[3 + j]))
    if first_int_mismatch is not None:
        k, ia, ib = first_int_mismatch
        errors.append(f"step {k}: integer columns {dict(zip(INT_COLUMNS, ia))} vs "
                      f"{dict(zip(INT_COLUMNS, ib))}")

    n = min(len(a["steps"]), len(b["steps"]))
    print(f"steps {n}, real {a['header'].get('real')}, waypoint switches at steps "
          f"{switches_a} (target) and {switches_b} (host)")
    print(f"bit-identical steps (commands and states): {identical} of {n}")
    print(f"F_T: max |a-b|/max(|a|,|b|) = {worst_rel_ft[0]:.3g} (step {worst_rel_ft[1]})")
    for j, name in enumerate(COMMANDS):
        print(f"{name}: max |a-b|/full scale = {worst_fs[j][0]:.3g} (step {worst_fs[j][1]}, "
              f"full scale {scale[j]:.6g})")
    print("states: max |a-b| " + ", ".join(f"{s} {v:.3g}" for s, v in zip(STATES, worst_state)))

    if args.exact:
        if identical != n:
            errors.append(f"--exact: {n - identical} steps differ")
    else:
        for j, name in enumerate(COMMANDS):
            if worst_fs[j][0] > args.full_scale_tol:
                errors.append(f"{name}: difference {worst_fs[j][0]:.3g} of full scale at step "
                              f"{worst_fs[j][1]} exceeds {args.full_scale_tol:g}")
    for e in errors:
        print("FAIL: " + e)
    print("parity: " + ("ok" if not errors else "FAILED"))
    return 0 if not errors else 1


if __name__ == "__main__":
    sys.exit(main())
