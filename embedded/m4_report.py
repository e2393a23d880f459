"""Reports on the Cortex-M4F build of auvmpc (Python standard library only).

    m4_report.py stack --ci-dir DIR --objdump TOOL [--elf IMAGE] [--root auvmpc_autopilot_step]
        Worst-case stack depth of ROOT: the call graph and frame sizes GCC wrote with
        -fstack-usage -fcallgraph-info=su (*.ci next to the library's objects), indirect calls
        resolved to every function whose address the library takes (relocations other than
        calls, from objdump -r on the objects), and the frames of the functions outside the
        library (libm, libc) estimated from the linked IMAGE's disassembly (push, vpush and
        sub sp in the function, all counted, and its bl / b calls). Prints the deepest path.
    m4_report.py libm --map IMAGE.map
        The libauvmpc, libm and libc archive members the image links, the functions they
        define and their .text bytes, from the linker map.
    m4_report.py linked --map IMAGE.map --elf IMAGE --objdump TOOL [--ci-dir DIR] [--top 25]
        The library code the image actually links (input sections of libauvmpc_<real>.a members kept
        by --gc-sections: .text and .rodata, libm and libc excluded), per object and per
        function (largest first), each function with why it is linked: which entry points of
        the library reach it in the image's call graph (disassembly of the IMAGE, plus the
        indirect calls of the .ci files in DIR): the step (auvmpc_autopilot_step; "step:rare"
        when only the divergence re-initialisation or the solver's own start reach it), start-up
        (auvmpc_autopilot_start), init and validation (auvmpc_autopilot_init, *_default,
        auvmpc_model_init) and the test plant of m4_mission.c (auvmpc_model_plant_rk4_step).
    m4_report.py insn --counts COUNTS --run MISSION_OUTPUT [--mhz 168] [--cpi 1.3]
        Instructions per control update from qemu_insn_plugin.c's counts, joined with the
        image's per-step lines: median and max over all updates and split into the start-up
        update (step 0: the NMPC's Newton initialisation), updates with scheduler work (a plan
        in progress or completed) and plain updates; cycles and milliseconds at MHz are an
        estimate: instructions x CPI (an assumption, not a measurement).
"""

from __future__ import annotations

import argparse
import glob
import os
import re
import statistics
import subprocess
import sys
from collections import defaultdict

BRANCH_RE = re.compile(r"^(blx?|b|b(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al))(\.[wn])?$|^cbn?z$")
CALL_RELOCS = {"R_ARM_THM_CALL", "R_ARM_THM_JUMP24", "R_ARM_THM_JUMP19", "R_ARM_CALL",
               "R_ARM_JUMP24", "R_ARM_PC24", "R_ARM_THM_JUMP11", "R_ARM_THM_JUMP8"}


# ---- stack ----------------------------------------------------------------------------------
def parse_ci(paths: list[str]):
    """Nodes (title -> name, bytes or None, qualifier, file) and edges of GCC's .ci files."""
    nodes: dict[str, dict] = {}
    edges: dict[str, set] = defaultdict(set)
    files: dict[str, str] = {}  # .ci path -> source path (the graph title)
    node_re = re.compile(r'node: \{ title: "([^"]*)" label: "([^"]*)"')
    edge_re = re.compile(r'edge: \{ sourcename: "([^"]*)" targetname: "([^"]*)"')
    for path in paths:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        m = re.search(r'graph: \{ title: "([^"]*)"', text)
        files[path] = m.group(1) if m else path
        for title, label in node_re.findall(text):
            parts = label.split("\\n")
            info = {"name": parts[0], "bytes": None, "qual": None, "where": ""}
            if len(parts) >= 2:
                info["where"] = parts[1]
            if len(parts) >= 3:
                m = re.match(r"(\d+) bytes \(([^)]*)\)", parts[2])
                if m:
                    info["bytes"], info["qual"] = int(m.group(1)), m.group(2)
            old = nodes.get(title)
            if old is None or (old["bytes"] is None and info["bytes"] is not None):
                nodes[title] = info
        for source, target in edge_re.findall(text):
            edges[source].add(target)
    return nodes, edges, files


def address_taken(objdump: str, objects: list[str], ci_files: dict[str, str],
                  nodes: dict[str, dict]) -> set[str]:
    """Titles of the functions whose address some object takes (non-call relocations)."""
    taken = set()
    for obj in objects:
        source = None
        ci = os.path.splitext(obj)[0] + ".ci"  # x.c.obj -> x.c.ci
        if ci in ci_files:
            source = ci_files[ci]
        out = subprocess.run([objdump, "-r", obj], check=True, capture_output=True,
                             text=True).stdout
        section = ""
        for line in out.splitlines():
            m = re.match(r"RELOCATION RECORDS FOR \[([^\]]+)\]", line)
            if m:
                section = m.group(1)
                continue
            # code and data only: debug info and unwind tables name every function
            if not section.startswith((".text", ".rodata", ".data")):
                continue
            fields = line.split()
            if len(fields) != 3 or fields[1] in CALL_RELOCS or not fields[1].startswith("R_"):
                continue
            sym = fields[2].split("+")[0]
            if sym.startswith(".text."):
                sym = sym[len(".text."):]
            for title in ([f"{source}:{sym}"] if source else []) + [sym]:
                if title in nodes and nodes[title]["bytes"] is not None:
                    taken.add(title)
                    break
    return taken


def parse_disassembly(objdump: str, elf: str):
    """Frames (estimated) and call edges of every function of the linked image."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                         capture_output=True, text=True).stdout
    frames: dict[str, int] = defaultdict(int)
    calls: dict[str, set] = defaultdict(set)
    current = None
    head_re = re.compile(r"^[0-9a-f]+ <([^>]+)>:$")
    for line in out.splitlines():
        m = head_re.match(line)
        if m:
            current = m.group(1)
            frames[current] += 0
            continue
        if current is None or ":\t" not in line:
            continue
        insn = line.split(":\t", 1)[1].strip()
        op, _, args = insn.partition("\t")
        op = op.strip()
        if op.startswith(("push", "stmdb")) and (op.startswith("push") or "sp!" in args):
            frames[current] += 4 * count_registers(args)
        elif op.startswith("vpush"):
            frames[current] += count_fp_bytes(args)
        elif op.startswith(("sub", "subw")) and re.match(r"sp,\s*(sp,\s*)?#", args):
            frames[current] += int(re.search(r"#(\d+)", args).group(1))
        elif op.startswith("str") and re.search(r"\[sp, #-(\d+)\]!", args):
            frames[current] += int(re.search(r"\[sp, #-(\d+)\]!", args).group(1))
        m = re.search(r"<([^>+]+)>", args)
        if m and BRANCH_RE.match(op) and m.group(1) != current:
            calls[current].add(m.group(1))  # a call, or a tail call (counted as a call)
    return frames, calls


def count_registers(args: str) -> int:
    body = args[args.find("{") + 1:args.find("}")]
    n = 0
    for item in body.split(","):
        item = item.strip()
        if "-" in item:
            lo, hi = item.split("-")
            n += int(hi[1:]) - int(lo[1:]) + 1
        elif item:
            n += 1
    return n


def count_fp_bytes(args: str) -> int:
    body = args[args.find("{") + 1:args.find("}")].strip()
    size = 8 if body.startswith("d") else 4
    return size * count_registers("{" + body + "}")


def cmd_stack(a) -> int:
    ci_paths = sorted(glob.glob(os.path.join(a.ci_dir, "**", "*.ci"), recursive=True))
    if not ci_paths:
        print(f"no .ci files in {a.ci_dir} (built with -fcallgraph-info=su?)")
        return 1
    nodes, edges, ci_files = parse_ci(ci_paths)
    objects = sorted(glob.glob(os.path.join(a.ci_dir, "**", "*.obj"), recursive=True) +
                     glob.glob(os.path.join(a.ci_dir, "**", "*.o"), recursive=True))
    taken = address_taken(a.objdump, objects, ci_files, nodes)
    frames, dcalls = parse_disassembly(a.objdump, a.elf) if a.elf else ({}, {})
    if frames:  # only what the image links can be called
        taken = {t for t in taken if nodes[t]["name"] in frames}
    root = a.root
    if root not in nodes:
        print(f"{root} is not in the call graph")
        return 1
    memo: dict[str, tuple[int, list]] = {}
    notes: set[str] = set()

    def ext_depth(name: str, stack: tuple) -> tuple[int, list]:
        key = "ext:" + name
        if key in memo:
            return memo[key]
        if name not in frames:
            notes.add(f"{name}: not in the image, counted as 0 bytes")
            return 0, [(name, 0, "unknown")]
        best = (0, [])
        for callee in sorted(dcalls.get(name, ())):
            if callee in stack:
                notes.add(f"recursion {name} -> {callee} (not followed)")
                continue
            best = max(best, ext_depth(callee, stack + (callee,)), key=lambda r: r[0])
        result = (frames[name] + best[0], [(name, frames[name], "disassembly")] + best[1])
        memo[key] = result
        return result

    cut: set[str] = set()

    def depth(title: str, stack: tuple) -> tuple[int, list]:
        if title in memo:
            return memo[title]
        info = nodes.get(title)
        if info is not None and info["name"] in cut:
            return (0, [])
        if info is None or info["bytes"] is None:
            name = info["name"] if info else title
            if name.startswith("__builtin_"):
                name = name[len("__builtin_"):]  # GCC's name for a memcpy it kept as a call
            return ext_depth(name, (name,))
        if info["qual"] != "static":
            notes.add(f"{info['name']}: frame {info['qual']}")
        best = (0, [])
        for target in sorted(edges.get(title, ())):
            targets = sorted(taken) if target == "__indirect_call" else [target]
            for t in targets:
                if t in stack:
                    notes.add(f"recursion {title} -> {t} (not followed)")
                    continue
                best = max(best, depth(t, stack + (t,)), key=lambda r: r[0])
        where = os.path.basename(info["where"].split(":")[0])
        result = (info["bytes"] + best[0], [(info["name"], info["bytes"], where)] + best[1])
        memo[title] = result
        return result

    total, path = depth(root, (root,))
    lib_only = sum(b for _, b, w in path if w not in ("disassembly", "unknown"))
    print(f"worst-case stack of {root}: {total} bytes")
    print(f"  library frames on that path: {lib_only} bytes (GCC -fstack-usage, exact); "
          f"libm/libc frames: {total - lib_only} bytes (estimated from the disassembly)")
    print("  deepest path:")
    for name, size, where in path:
        print(f"    {size:5d}  {name}  [{where}]")
    print("  indirect calls resolved to: " +
          (", ".join(sorted(nodes[t]["name"] for t in taken)) or "(none)"))
    for n in sorted(notes):
        print("  note: " + n)
    if a.without:
        cut.update(x for x in a.without.split(",") if x)
        memo.clear()
        total2, path2 = depth(root, (root,))
        print(f"worst-case stack of {root} without {', '.join(sorted(cut))}: {total2} bytes")
        print("  deepest path: " + " > ".join(f"{n} {b}" for n, b, _ in path2))
    return 0


# ---- libm -----------------------------------------------------------------------------------
def cmd_libm(a) -> int:
    with open(a.map, encoding="utf-8", errors="replace") as f:
        lines = f.read().splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if l.startswith("Linker script and memory map"))
    except StopIteration:
        start = 0
    member_re = re.compile(r"(lib(\w+)\.a)\(([^)]+)\)")
    sizes: dict[tuple, int] = defaultdict(int)
    symbols: dict[tuple, list] = defaultdict(list)
    current = None
    pending = None
    for line in lines[start:]:
        m = re.match(r"^ (\.text\S*|\.rodata\S*|\.data\S*|\.bss\S*)\s*$", line)
        if m:
            pending = m.group(1)
            continue
        m = re.match(r"^ ?(\.text\S*|\.rodata\S*|\.data\S*|\.bss\S*)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)$", line)
        if m and (m.group(1) or pending):
            section = m.group(1) or pending
            pending = None
            mm = member_re.search(m.group(4))
            current = (mm.group(1), mm.group(3)) if mm else None
            if current and section.startswith(".text"):
                sizes[current] += int(m.group(3), 16)
            elif current and section.startswith(".rodata"):
                sizes[current + ("rodata",)] += int(m.group(3), 16)
            continue
        pending = None
        m = re.match(r"^\s+0x([0-9a-f]+)\s+([A-Za-z_][\w.]*)$", line)
        if m and current:
            symbols[current].append(m.group(2))
    for lib in ("libauvmpc_float.a", "libauvmpc_double.a", "libm.a", "libc.a", "libc_nano.a"):
        members = sorted(k for k in sizes if k[0] == lib and len(k) == 2)
        if not members:
            continue
        total = sum(sizes[k] for k in members)
        ro = sum(sizes.get(k + ("rodata",), 0) for k in members)
        what = " (the library as linked: unused functions dropped)" if lib.startswith("libauvmpc") else ""
        print(f"{lib}{what}: {len(members)} members, .text {total} bytes, .rodata {ro} bytes")
        for k in members:
            funcs = ", ".join(symbols.get(k, [])) or "-"
            print(f"  {k[1]:32s} {sizes[k]:6d}  {funcs}")
    return 0


# ---- linked library code ----------------------------------------------------------------------
LIB_MEMBER_RE = re.compile(r"lib(auvmpc(?:_float|_double)?)\.a\(([^)]+)\)$")
# Entry points of the library that the image calls, and the tag of what reaches from each.
ROOT_TAGS = [
    ("auvmpc_autopilot_step", "step"),
    ("auvmpc_autopilot_start", "start-up"),
    ("auvmpc_autopilot_init", "init"),
    ("auvmpc_autopilot_settings_default", "init"),
    ("auvmpc_model_init", "init"),
    ("auvmpc_model_plant_rk4_step", "test plant"),
]
# Reached from the step only through these: the re-initialisation after a divergence.
# (auvmpc_cgmres_start: the step starts the solver itself only if auvmpc_autopilot_start was
# not called.)
RECOVERY_CUTS = ("recover", "newton_solve", "auvmpc_cgmres_start")


def parse_map_sections(path: str):
    """Input sections placed in the image: (section, size, archive member or object)."""
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().splitlines()
    try:
        start = next(i for i, l in enumerate(lines) if l.startswith("Linker script and memory map"))
    except StopIteration:
        start = 0
    out = []
    pending = None
    full_re = re.compile(r"^ (\.\S+)\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    cont_re = re.compile(r"^\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$")
    for line in lines[start:]:
        m = full_re.match(line)
        if m:
            out.append((m.group(1), int(m.group(2), 16), int(m.group(3), 16), m.group(4)))
            pending = None
            continue
        m = re.match(r"^ (\.\S+)\s*$", line)
        if m:
            pending = m.group(1)
            continue
        m = cont_re.match(line)
        if m and pending:
            out.append((pending, int(m.group(1), 16), int(m.group(2), 16), m.group(3)))
        pending = None
    return [(sec, size, where) for sec, addr, size, where in out if size > 0]


def image_call_graph(objdump: str, elf: str, ci_dir: str | None):
    """Call edges of the linked image (bl/b from the disassembly) plus, from the .ci files,
    every function with an indirect call pointing to every address-taken function that the
    image contains."""
    frames, calls = parse_disassembly(objdump, elf)
    if ci_dir:
        ci_paths = sorted(glob.glob(os.path.join(ci_dir, "**", "*.ci"), recursive=True))
        if ci_paths:
            nodes, edges, ci_files = parse_ci(ci_paths)
            objects = sorted(glob.glob(os.path.join(ci_dir, "**", "*.obj"), recursive=True) +
                             glob.glob(os.path.join(ci_dir, "**", "*.o"), recursive=True))
            taken = {nodes[t]["name"] for t in address_taken(objdump, objects, ci_files, nodes)}
            taken = {name for name in frames if name.split(".")[0] in taken}
            for title, targets in edges.items():
                if "__indirect_call" in targets:
                    caller = title.rsplit(":", 1)[-1]
                    for name in frames:
                        if name == caller:
                            calls[name] |= taken
    return frames, calls


def reach(calls, root: str, cut=()) -> set[str]:
    seen = set()
    todo = [root]
    while todo:
        f = todo.pop()
        if f in seen or f in cut:
            continue
        seen.add(f)
        todo.extend(calls.get(f, ()))
    return seen


def cmd_linked(a) -> int:
    sections = parse_map_sections(a.map)
    per_fn: dict[str, list] = {}
    per_member: dict[str, list] = defaultdict(lambda: [0, 0])
    for sec, size, where in sections:
        m = LIB_MEMBER_RE.search(where)
        if not m:
            continue
        member = m.group(2)
        if sec.startswith(".text"):
            kind = 0
        elif sec.startswith(".rodata"):
            kind = 1
        else:
            continue
        per_member[member][kind] += size
        name = sec.split(".", 2)[2] if sec.count(".") >= 2 else f"({sec} of {member})"
        entry = per_fn.setdefault(name, [member, 0, 0])
        entry[1 + kind] += size
    text = sum(v[0] for v in per_member.values())
    ro = sum(v[1] for v in per_member.values())
    total = text + ro
    print(f"library code linked into the image (map, libauvmpc_<real>.a members only): .text {text} + "
          f".rodata {ro} = {total} bytes = {total / 1024:.2f} KiB")
    print(f"  {'object':24s} {'.text':>7s} {'.rodata':>8s}")
    for member in sorted(per_member, key=lambda k: -sum(per_member[k])):
        t, r = per_member[member]
        print(f"  {member:24s} {t:7d} {r:8d}")
    tags: dict[str, list] = defaultdict(list)
    if a.elf:
        _, calls = image_call_graph(a.objdump, a.elf, a.ci_dir)
        step_all = reach(calls, "auvmpc_autopilot_step")
        step_plain = reach(calls, "auvmpc_autopilot_step", RECOVERY_CUTS)
        for root, tag in ROOT_TAGS:
            if tag == "step":
                for f in step_all:
                    tags[f].append("step" if f in step_plain else "step:rare")
            else:
                for f in reach(calls, root):
                    if tag not in tags[f]:
                        tags[f].append(tag)
    shown = sorted(per_fn.items(), key=lambda kv: -(kv[1][1] + kv[1][2]))
    if a.top:
        shown_list = shown[:a.top]
    else:
        shown_list = shown
    print(f"  functions, largest first ({len(per_fn)} sections; "
          f"{'all' if len(shown_list) == len(shown) else f'top {len(shown_list)}'}), "
          "bytes, object, reached from:")
    for name, (member, t, r) in shown_list:
        why = ", ".join(tags.get(name, [])) or ("data" if t == 0 else "?")
        print(f"    {t + r:6d}  {name:40s} {member:20s} {why}")
    if a.elf:
        groups: dict[str, int] = defaultdict(int)
        for name, (member, t, r) in per_fn.items():
            tg = tags.get(name, [])
            if "step" in tg:
                g = "step (every control update)"
            elif "step:rare" in tg:
                g = ("step, only on divergence recovery or a step without start"
                     + (" (and start-up)" if "start-up" in tg else ""))
            elif "start-up" in tg:
                g = "start-up only"
            elif "init" in tg:
                g = "init / settings / validation only"
            elif "test plant" in tg:
                g = "test plant of m4_mission.c only (not firmware)"
            else:
                g = "other (data, unresolved)"
            groups[g] += t + r
        print("  bytes by what first needs them:")
        for g, n in sorted(groups.items(), key=lambda kv: -kv[1]):
            print(f"    {n:6d}  {g}")
        plant = sum(n for g, n in groups.items() if g.startswith("test plant"))
        firmware = total - plant
        print(f"firmware library code (linked, without the test plant): {firmware} bytes "
              f"= {firmware / 1024:.2f} KiB"
              + (f"; budget {a.budget} bytes: {'ok' if firmware <= a.budget else 'EXCEEDED'}"
                 if a.budget else ""))
    return 0


# ---- instruction counts ---------------------------------------------------------------------
def cmd_insn(a) -> int:
    counts = {}
    with open(a.counts, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            k, n = line.split()
            counts[int(k)] = int(n)
    steps = []
    with open(a.run, encoding="ascii", errors="replace") as f:
        for line in f:
            fields = line.split()
            if fields and fields[0] == "S":
                steps.append((int(fields[1]), int(fields[4]), int(fields[5])))
    if len(counts) != len(steps):
        print(f"{len(counts)} counted regions but {len(steps)} steps")
        return 1
    groups = {"all updates": [], "start-up update (step 0)": [],
              "with scheduler work": [], "plain (no scheduler work)": []}
    for k, planned, planning in steps:
        n = counts[k]
        groups["all updates"].append(n)
        if k == 0:
            groups["start-up update (step 0)"].append(n)
        elif planned or planning:
            groups["with scheduler work"].append(n)
        else:
            groups["plain (no scheduler work)"].append(n)
    per_ms = a.mhz * 1e3
    print(f"M4 instructions per auvmpc_autopilot_step ({len(steps)} control updates, "
          f"counted by QEMU TCG, deterministic)")
    print(f"{'':28s} {'n':>6s} {'median':>9s} {'max':>9s}   estimate at {a.mhz:g} MHz, "
          f"CPI {a.cpi:g}: median / max")
    for name, values in groups.items():
        if not values:
            continue
        med, top = statistics.median(values), max(values)
        print(f"{name:28s} {len(values):6d} {med:9.0f} {top:9d}   "
              f"{med * a.cpi / per_ms:6.3f} ms / {top * a.cpi / per_ms:6.3f} ms")
    allv = groups["all updates"]
    med = statistics.median(allv)
    rest = groups["with scheduler work"] + groups["plain (no scheduler work)"]
    print(f"budget: median {med:.0f} <= 300000: {'yes' if med <= 300000 else 'NO'}; "
          f"max {max(allv)} = {max(allv) / med:.2f} x median (<= 1.5: "
          f"{'yes' if max(allv) <= 1.5 * med else 'NO'}); without the start-up update "
          f"max {max(rest)} = {max(rest) / med:.2f} x median")
    print(f"(cycles = instructions x {a.cpi:g} is an assumption: single-cycle ALU and FPU "
          f"operations, multi-cycle loads, branches, VDIV/VSQRT (14 cycles) and flash wait "
          f"states; not measured)")
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description="Reports on the M4 build of auvmpc")
    sub = ap.add_subparsers(dest="command", required=True)
    s = sub.add_parser("stack")
    s.add_argument("--ci-dir", required=True)
    s.add_argument("--objdump", required=True)
    s.add_argument("--elf")
    s.add_argument("--root", default="auvmpc_autopilot_step")
    s.add_argument("--without", default="",
                   help="comma-separated functions whose calls are not followed, for a "
                        "second figure (e.g. the divergence recovery: recover,newton_solve)")
    s = sub.add_parser("libm")
    s.add_argument("--map", required=True)
    s = sub.add_parser("linked")
    s.add_argument("--map", required=True)
    s.add_argument("--elf")
    s.add_argument("--objdump", default="arm-none-eabi-objdump")
    s.add_argument("--ci-dir")
    s.add_argument("--top", type=int, default=0)
    s.add_argument("--budget", type=int, default=0)
    s = sub.add_parser("insn")
    s.add_argument("--counts", required=True)
    s.add_argument("--run", required=True)
    s.add_argument("--mhz", type=float, default=168.0)
    s.add_argument("--cpi", type=float, default=1.3)
    a = ap.parse_args()
    return {"stack": cmd_stack, "libm": cmd_libm, "linked": cmd_linked,
            "insn": cmd_insn}[a.command](a)


if __name__ == "__main__":
    sys.exit(main())
