"""Where the cycles of an AVR program go, per function and per call site: `make -C firmware profile-avr`.

    python profile_avr.py --sim PROFILE_SIM [--mcu atmega2560] [--entry humanoid_tick] [--worst] [--top 25] FW.ELF

Runs FW.ELF under profile_sim (simavr, every instruction's cycles counted by its address and by the
call sites it ran under), counting only inside calls of ENTRY, and prints for each line the program
wrote (bench_avr.c: one per scenario) the cycles spent, by function (the innermost inlined function
of each address, from the ELF's debug lines; a library routine such as __divdi3 by its symbol), and by
call site (a call and everything below it: what a call of logic_try or of a 64-bit division costs
where it is made).  Needs avr-gcc's binutils (avr-nm, avr-addr2line) and the ELF built with -g.
"""

from __future__ import annotations

import argparse
import bisect
import re
import subprocess
import sys
from collections import defaultdict

ADDRESS = re.compile(r"0x[0-9a-f]+")


def symbols(elf: str) -> tuple[list[int], list[str]]:
    """The ELF's function symbols, sorted by byte address."""
    listing = subprocess.run(["avr-nm", "-n", elf], capture_output=True, text=True, check=True).stdout
    starts, names = [], []
    for row in listing.splitlines():
        parts = row.split()
        if len(parts) == 3 and parts[1] in "tTwW":
            starts.append(int(parts[0], 16))
            names.append(parts[2])
    return starts, names


def lines_of(elf: str, addresses: list[int]) -> dict[int, tuple[str, str]]:
    """byte address -> (innermost function, file:line), through avr-addr2line -f -i."""
    if not addresses:
        return {}
    query = "\n".join(f"0x{a:x}" for a in addresses) + "\n"
    out = subprocess.run(["avr-addr2line", "-f", "-i", "-a", "-e", elf], input=query, capture_output=True,
                         text=True, check=True).stdout.splitlines()
    result: dict[int, tuple[str, str]] = {}
    current, pair = None, []
    for row in out:  # per address: the address, then (function, file:line) from the innermost frame out
        if ADDRESS.fullmatch(row):
            current, pair = int(row, 16), []
            continue
        pair.append(row)
        if len(pair) == 2 and current not in result:
            result[current] = (pair[0], pair[1].rsplit("/", 1)[-1].split(" ")[0])
    return result


def parse(profile: str) -> list[tuple[str, dict[int, int], dict[int, int]]]:
    """(the program's line, self cycles, cycles under each call site) per line: each line's profile follows it."""
    runs: list[tuple[str, dict[int, int], dict[int, int]]] = []
    for row in profile.splitlines():
        kind, _, rest = row.partition(" ")
        if kind == "line":
            runs.append((rest, {}, {}))
        elif kind in ("self", "under") and runs:
            address, cycles = rest.split()
            runs[-1][1 if kind == "self" else 2][int(address, 16) * 2] = int(cycles)
    return runs


def report(elf: str, runs: list, top: int) -> None:
    starts, names = symbols(elf)
    everything = sorted({a for _, s, u in runs for a in (*s, *u)})
    where = lines_of(elf, everything)

    def symbol(address: int) -> str:
        i = bisect.bisect_right(starts, address) - 1
        return names[i] if i >= 0 else "?"

    for title, self_c, under in runs:
        total = sum(self_c.values())
        if total == 0:
            continue
        print(f"== {title}\n{total:,} cycles in all")
        by_function: dict[str, int] = defaultdict(int)
        for address, cycles in self_c.items():
            name = where.get(address, ("??", ""))[0]
            by_function[name if name != "??" else symbol(address)] += cycles
        print(f"  {'self cycles':>14} {'%':>6}  function (innermost inlined)")
        for name, cycles in sorted(by_function.items(), key=lambda kv: -kv[1])[:top]:
            print(f"  {cycles:14,} {100 * cycles / total:6.1f}  {name}")
        by_line: dict[tuple[str, str], int] = defaultdict(int)
        for address, cycles in self_c.items():
            by_line[where.get(address, (symbol(address), ""))] += cycles
        print(f"  {'self cycles':>14} {'%':>6}  source line (innermost inlined function)")
        for (name, place), cycles in sorted(by_line.items(), key=lambda kv: -kv[1])[:top]:
            print(f"  {cycles:14,} {100 * cycles / total:6.1f}  {place} {name}")
        print(f"  {'under a call':>14} {'%':>6}  call site (innermost function, line) in its symbol")
        for address, cycles in sorted(under.items(), key=lambda kv: -kv[1])[:top]:
            function, place = where.get(address, ("??", ""))
            print(f"  {cycles:14,} {100 * cycles / total:6.1f}  {function} {place} in {symbol(address)}")
        print()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("elf")
    parser.add_argument("--sim", required=True, help="the profile_sim program (make builds it)")
    parser.add_argument("--mcu", default="atmega2560")
    parser.add_argument("--entry", default="humanoid_tick", help="count inside calls of this function only")
    parser.add_argument("--worst", action="store_true", help="only the slowest call of ENTRY in each line's span")
    parser.add_argument("--top", type=int, default=25)
    args = parser.parse_args(argv)
    starts, names = symbols(args.elf)
    if args.entry not in names:
        print(f"profile_avr: {args.elf} has no function {args.entry}", file=sys.stderr)
        return 2
    entry = starts[names.index(args.entry)] // 2
    result = subprocess.run([args.sim, "-m", args.mcu, "-e", f"{entry:x}", *(["-w"] if args.worst else []), args.elf],
                            capture_output=True, text=True, timeout=7200)
    if result.returncode != 0:
        print(f"profile_avr: {args.sim} failed ({result.returncode}):\n{result.stderr}", file=sys.stderr)
        return 1
    report(args.elf, parse(result.stdout), args.top)
    return 0


if __name__ == "__main__":
    sys.exit(main())
