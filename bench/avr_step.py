"""The worst call of the controller on an AVR at 16 MHz, before and now, side by side.

    python bench/avr_step.py [--before REV] [--mcu ATMEGA328P]

Runs firmware/bench_avr.c (`make -C firmware bench-avr`: a tick per 1 ms, every call timed by Timer1
under simavr; its waitingN scenarios dispatch a command past N commands waiting in the shared buffer) twice: on the committed generated/humanoid.h, and on the header of git revision REV (by
default the commit before the real-time API, where the loop's call was advance_to; tick is advance_to
plus the inbox).  Prints one row per scenario: the worst call in ms, the tick it happened at, and
issue 16's target.  The MCU is the firmware's (firmware/avr.mk's AVR_MCU: a make prefix of the
targets registry) unless --mcu names another; on the ATmega328P the bench has the 16 command cells that
fit its RAM beside its stack (firmware/avr.mk), so pushes beyond them are refused (counted), and a header
whose state does not fit is said so.  Needs avr-gcc, simavr and make.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
BEFORE = "44f28fb"  # main before issue 16's real-time API
TARGETS = {"figure5": "<= 1 ms", "22axes": "<= 2 ms", "burst24": "<= 2 ms", "waiting0": "", "waiting4": "",
           "waiting8": "", "waiting12": ""}
CYCLES_PER_US = 16  # 16 MHz
LINE = re.compile(r"^(\w+) us=(\d+) tick=(\d+) refused=(\d+) behind=(\d+)(?: total=(\d+))?$", re.MULTILINE)


def firmware_mcu() -> str:
    """The MCU firmware/avr.mk builds for by default (its make prefix, ATMEGA2560)."""
    found = re.search(r"^AVR_MCU \?= (\w+)$", (REPO / "firmware" / "avr.mk").read_text(encoding="utf-8"), re.MULTILINE)
    return found.group(1) if found else "ATMEGA328P"


def measure(header_dir: Path, build: Path, mcu: str, extra: str = "") -> dict[str, tuple[int, ...]]:
    """scenario -> (worst microseconds, at tick, refused pushes, ticks of added latency, all calls' us)."""
    result = subprocess.run(["make", "-s", "-C", str(REPO / "firmware"), f"BUILD={build}", f"GEN={header_dir}",
                             f"PYTHON={sys.executable}", f"BENCH_EXTRA={extra}", f"AVR_MCU={mcu}", "bench-avr"],
                            capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=3600)
    if result.returncode != 0 and "leave less RAM for the stack" in result.stderr:
        return {}  # the header's state does not fit this MCU with the bench's cells and stack (avr_ram.ld)
    if result.returncode != 0:
        raise SystemExit(f"bench-avr failed:\n{result.stdout}\n{result.stderr}")
    return {name: tuple(int(x or 0) for x in numbers) for name, *numbers in LINE.findall(result.stdout)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--before", default=BEFORE, help=f"the git revision to compare with (default {BEFORE})")
    parser.add_argument("--mcu", default=firmware_mcu(), help="the targets registry's make prefix (ATMEGA328P ...)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as scratch:
        old = Path(scratch) / "before"
        old.mkdir()
        header = subprocess.run(["git", "-C", str(REPO), "show", f"{args.before}:generated/humanoid.h"],
                                capture_output=True, text=True, check=True).stdout
        (old / "humanoid.h").write_text(header, encoding="utf-8")
        has_tick = "_tick(" in header or "PNC(tick)(" in header  # the engine pasted in names it PNC(tick)
        extra = "" if has_tick else "-Dhumanoid_tick=humanoid_advance_to"
        before = measure(old, Path(scratch) / "build-before", args.mcu, extra)
        now = measure(REPO / "generated", Path(scratch) / "build-now", args.mcu)
    print(f"{args.mcu.lower()} at 16 MHz (simavr), lean controller, one call per 1 ms tick: the worst call")
    print(f"{'scenario':<10} {'before (' + args.before + ')':>32} {'now':>32} {'target':>9}")
    for name, target in TARGETS.items():
        cells = []
        for run in (before, now):
            if not run:
                cells.append("does not fit (RAM)")
                continue
            us, tick, refused, behind = run.get(name, (0, 0, 0, 0, 0))[:4]
            cells.append(f"{us / 1000:.3f} ms @ tick {tick}" + (f" ({refused} refused)" if refused else "")
                         + (f" +{behind} ticks" if behind else ""))
        print(f"{name:<10} {cells[0]:>32} {cells[1]:>32} {target:>9}")
    print_waiting(args.before, before, now)
    return 0


def print_waiting(rev: str, before: dict, now: dict) -> None:
    """The waitingN scenarios: the cycles of one TU (a dispatch past N waiting commands, the head's and
    the torso's moves), and what each waiting command adds to it."""
    counts = [n for n in (0, 4, 8, 12) if f"waiting{n}" in before and f"waiting{n}" in now
              and not before[f"waiting{n}"][2] and not now[f"waiting{n}"][2]]
    if len(counts) < 2:
        return
    print()
    print("N commands waiting in pCommandsBuffer, a command dispatched past them each TU: cycles per TU")
    print(f"{'N waiting':>10} {'before (' + rev + ')':>20} {'now':>12}")
    per_tu = {}
    for n in counts:
        per_tu[n] = [run[f"waiting{n}"][4] * CYCLES_PER_US / 20 for run in (before, now)]
        print(f"{n:10d} {per_tu[n][0]:20,.0f} {per_tu[n][1]:12,.0f}")
    # from the first N > 0: with commands waiting, the other links' dispatchers are enabled and examined
    # whenever the buffer changes (their cost does not grow with N); what grows with N is the scan
    first, last = counts[1], counts[-1]
    added = [(per_tu[last][k] - per_tu[first][k]) / (last - first) for k in (0, 1)]
    worst = [(run[f"waiting{last}"][0] - run[f"waiting{first}"][0]) * CYCLES_PER_US / (last - first)
             for run in (before, now)]
    print(f"each waiting command (N = {first} to {last}) adds {added[0]:,.0f} cycles per TU before, {added[1]:,.0f} "
          f"now; to the worst call {worst[0]:,.0f} before, {worst[1]:,.0f} now")


if __name__ == "__main__":
    sys.exit(main())
