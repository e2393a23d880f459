"""Sum the M4 image's per-address instruction counts by function.

    python embedded/m4_profile.py PROFILE ELF [--nm arm-none-eabi-nm] [--per N] [--top K]

PROFILE is the file the QEMU plugin writes with ``profile=FILE``
(embedded/qemu_insn_plugin.c: "<hex address> <count>" per executed instruction); ELF is the
image it ran. Functions are the text symbols of ``nm`` (static ones included), each address
credited to the symbol at or below it. ``--per`` divides by a count of steps (the bench's
5,200 control updates) to print instructions per step. Counts are of the whole run, start-up
and output included: the bench's own functions (main, the output formatting) are listed too.
Exit codes: 0 printed, 2 unreadable input.
"""
from __future__ import annotations

import argparse
import bisect
import subprocess
import sys


def text_symbols(elf: str, nm: str) -> list[tuple[int, str]]:
    listing = subprocess.run([nm, "--defined-only", elf], check=True, capture_output=True,
                             text=True).stdout
    symbols = []
    for line in listing.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "tTwW":
            symbols.append((int(parts[0], 16) & ~1, parts[2]))
    return sorted(symbols)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("profile")
    parser.add_argument("elf")
    parser.add_argument("--nm", default="arm-none-eabi-nm")
    parser.add_argument("--per", type=float, default=1.0, help="divide counts by this")
    parser.add_argument("--top", type=int, default=40)
    args = parser.parse_args(argv)
    try:
        symbols = text_symbols(args.elf, args.nm)
        with open(args.profile, encoding="ascii") as handle:
            rows = [line.split() for line in handle if line.strip()]
    except (OSError, subprocess.CalledProcessError) as error:
        print(f"m4_profile: {error}", file=sys.stderr)
        return 2
    starts = [address for address, _ in symbols]
    totals: dict[str, int] = {}
    for address_text, count_text in rows:
        at = bisect.bisect_right(starts, int(address_text, 16)) - 1
        name = symbols[at][1] if at >= 0 else "?"
        totals[name] = totals.get(name, 0) + int(count_text)
    whole = sum(totals.values())
    print(f"{'function':40s} {'instructions':>14s} {'share':>7s}")
    for name, count in sorted(totals.items(), key=lambda item: -item[1])[:args.top]:
        print(f"{name:40s} {count / args.per:14.0f} {100.0 * count / whole:6.2f}%")
    print(f"{'total':40s} {whole / args.per:14.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
