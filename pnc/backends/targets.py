"""The microcontroller targets, declared once.

Each `Target` says how to build for one MCU (its cross compiler, size tool and
code-generation flags), how to run a program for it (its emulators) and how
much memory it has.  Everything that builds for a target reads this registry:

- the footprint `pnc compile` prints (`pnc.backends.footprint`);
- the tests that cross-compile or emulate (tests/test_runtime_c.py,
  test_generate.py, test_avr.py, test_firmware.py, test_examples_c.py);
- the firmware makefiles, through firmware/targets.mk, which this module
  writes (`python -m pnc.backends.targets --mk > firmware/targets.mk`; a test
  checks that the committed file is the one it writes).

A new MCU is one entry here (its makefile prefix names its variables:
`<PREFIX>_CC`, `<PREFIX>_FLAGS`, ...) plus its start-up files in firmware/.
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass


@dataclass(frozen=True)
class Target:
    name: str                  # as the footprint report names it
    make_prefix: str           # its variables in firmware/targets.mk
    compiler: str
    size: str                  # the binutils size tool (Berkeley format: text, data, bss)
    nm: str                    # the binutils symbol lister
    flags: tuple[str, ...]     # code generation: the CPU and the optimisation the footprint is measured at
    emulators: tuple[str, ...]  # programs that run its firmware (the first is the default; none: built only)
    flash: int                 # bytes of program memory
    ram: int                   # bytes of data memory
    cpu_hz: int                # the core clock the firmware is built for (F_CPU)
    board: str                 # the board the emulators run
    ram_start: int = 0         # the data address of the first byte of RAM (an AVR's registers and I/O come first)
    predefined: str = ""       # the macro its compiler predefines for it (the generated header's per-target defaults)
    time_bits: int = 64        # the default <N>_TIME_BITS of a model whose firing times are not proven short

    @property
    def tools(self) -> tuple[str, ...]:
        """Every program a build and run for this target needs."""
        return (self.compiler, self.size, self.nm, *self.emulators)


TARGETS: tuple[Target, ...] = (
    Target("cortex-m3", "CORTEX_M3", "arm-none-eabi-gcc", "arm-none-eabi-size", "arm-none-eabi-nm",
           ("-mcpu=cortex-m3", "-mthumb", "-Os", "-ffreestanding"), ("qemu-system-arm",),
           flash=256 * 1024, ram=64 * 1024, cpu_hz=50_000_000, board="lm3s6965evb", predefined="__ARM_ARCH_7M__"),
    Target("atmega328p", "ATMEGA328P", "avr-gcc", "avr-size", "avr-nm", ("-mmcu=atmega328p", "-Os"),
           ("qemu-system-avr", "simavr"), flash=32 * 1024, ram=2 * 1024, cpu_hz=16_000_000, board="uno",
           ram_start=0x100, predefined="__AVR_ATmega328P__", time_bits=32),
    # the humanoid's AVR firmware: its closed loop needs more than the ATmega328P's 2 KiB of RAM
    # (docs/firmware.md, "Which AVR"); the same AVR core and clock, 8 KiB of RAM and 256 KiB of flash
    Target("atmega2560", "ATMEGA2560", "avr-gcc", "avr-size", "avr-nm", ("-mmcu=atmega2560", "-Os"),
           ("qemu-system-avr", "simavr"), flash=256 * 1024, ram=8 * 1024, cpu_hz=16_000_000, board="mega2560",
           ram_start=0x200, predefined="__AVR_ATmega2560__", time_bits=32),
)


def target(name: str) -> Target:
    """The registered target called `name`."""
    for t in TARGETS:
        if t.name == name:
            return t
    raise KeyError(f"no target {name!r}; the targets are {', '.join(t.name for t in TARGETS)}")


def makefile(targets: tuple[Target, ...] = TARGETS) -> str:
    """firmware/targets.mk: each target's tools, flags and limits as make variables."""
    lines = ["# The MCU targets, written by `python -m pnc.backends.targets --mk` from",
             "# pnc/backends/targets.py (the one registry): edit that file, then run the command.",
             "# A `?=` variable may be overridden (`make CORTEX_M3_CC=...`).",
             "ifndef PNC_TARGETS_MK", "PNC_TARGETS_MK := 1"]
    for t in targets:
        p = t.make_prefix
        lines += ["", f"# {t.name}",
                  f"{p}_NAME := {t.name}",
                  f"{p}_CC ?= {t.compiler}",
                  f"{p}_SIZE ?= {t.size}",
                  f"{p}_NM ?= {t.nm}",
                  f"{p}_FLAGS := {' '.join(t.flags)}",
                  *([f"{p}_EMULATOR ?= {t.emulators[0]}"] if t.emulators else []),  # none: it builds, nothing runs it
                  f"{p}_BOARD := {t.board}",
                  f"{p}_CPU_HZ := {t.cpu_hz}",
                  f"{p}_FLASH := {t.flash}",
                  f"{p}_RAM := {t.ram}",
                  f"{p}_RAM_START := {t.ram_start:#x}"]
    return "\n".join(lines + ["", "endif"]) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m pnc.backends.targets", description=__doc__.splitlines()[0])
    parser.add_argument("--mk", action="store_true", help="write firmware/targets.mk to stdout")
    args = parser.parse_args(argv)
    if args.mk:
        sys.stdout.write(makefile())
    else:
        for t in TARGETS:
            runs = ", ".join(t.emulators) or "no emulator"
            print(f"{t.name}: {t.compiler} {' '.join(t.flags)}; {t.size}; {runs}; flash {t.flash} B, RAM {t.ram} B")
    return 0


if __name__ == "__main__":
    sys.exit(main())
