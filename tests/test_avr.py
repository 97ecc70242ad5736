"""The controllers on 8-bit AVRs, emulated.

The humanoid's firmware (firmware/main.c, console_avr.c and the committed
generated/humanoid.h) runs the figure-5 commands on an ATmega2560 (an Arduino
Mega 2560: its closed loop needs more RAM than an Uno has, docs/firmware.md
"Which AVR") under qemu-system-avr and under simavr; its UART output must be
byte-identical to `pnc simulate`, and it must fit the chip with the stack it
really used (painted and measured by console_avr.c).  A few random nets run on
an ATmega328P (an Arduino Uno).

Needs avr-gcc, avr-libc, qemu-system-avr and simavr (Debian: gcc-avr avr-libc
qemu-system-misc simavr); without them these tests skip locally and fail
under CI=true.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from randomnets import reference_trace, seeded_model
from test_firmware import (FIRMWARE, GENERATED, WRAP_SCRIPT, WRAP_UNTIL, make, require_tools, run, simulator_trace,
                           wrap_reference)

from pnc.backends.targets import target
from pnc.pipeline import render_files

UNO = target("atmega328p")
MEGA = target("atmega2560")  # the humanoid's firmware (firmware/avr.mk)
AVR_TOOLS = (UNO.compiler, UNO.size, "make", *UNO.emulators)
FLASH = MEGA.flash
RAM = MEGA.ram
#: the closed-loop humanoid's controller object with the trace measured 37.3 KB (docs/firmware.md)
CONTROLLER_FLASH = 48 * 1024
#: one state with the firmware's 16 command cells and the 4-letter inbox measured 1 996 B with the closed
#: loop (an encoder, a wake-up slot and two places more per axis): it stays within an Uno's 2 KiB, the stack
#: does not (docs/firmware.md, "Which AVR")
STATE = 2 * 1024
#: avr_run.py's options for the firmware's chip (its defaults are the Uno's, for the random nets below)
ON_THE_MEGA = ("--mcu", MEGA.name, "--board", MEGA.board)


def avr_size(path: Path) -> tuple[int, int, int]:
    text, data, bss = (int(n) for n in run([UNO.size, path]).stdout.splitlines()[1].split()[:3])
    return text, data, bss


@pytest.fixture(scope="module")
def avr_build(tmp_path_factory) -> Path:
    require_tools(*AVR_TOOLS)
    build = tmp_path_factory.mktemp("avr")
    make(FIRMWARE, build, "avr")
    return build


@pytest.fixture(scope="module")
def avr_runs(avr_build) -> dict[str, subprocess.CompletedProcess]:
    elf = avr_build / "avr" / "fw.elf"
    # main.c skips the calls an idle controller would spend doing nothing (humanoid_next_event): 827 calls
    # instead of one per tick (440 001), 284 of them with work left (an instant spread over calls)
    return {emulator: run([sys.executable, FIRMWARE / "avr_run.py", "--emulator", emulator, *ON_THE_MEGA,
                           "--timeout", "300", elf], timeout=360)
            for emulator in ("qemu", "simavr")}


@pytest.mark.parametrize("emulator", ["qemu", "simavr"])
def test_the_mega_prints_the_simulators_trace(avr_runs, emulator):
    trace = avr_runs[emulator].stdout
    assert "HN.gamma=5.000" in trace and trace.endswith("\n")
    assert trace == simulator_trace()


def test_command_times_past_the_old_cap_and_a_32_bit_wrap_on_the_mega(tmp_path):
    """test_firmware's chain of commands to 5 000 000 TU, past 2^32 ticks, on the 8-bit core (both emulators)."""
    require_tools(*AVR_TOOLS)
    script = tmp_path / "wrap.csv"
    script.write_text(WRAP_SCRIPT)
    reference = wrap_reference(script)
    make(FIRMWARE, tmp_path, "avr", COMMANDS=str(script), UNTIL=WRAP_UNTIL)
    for emulator in ("qemu", "simavr"):
        trace = run([sys.executable, FIRMWARE / "avr_run.py", "--emulator", emulator, *ON_THE_MEGA, "--timeout",
                     "300", tmp_path / "avr" / "fw.elf"], timeout=360).stdout
        assert trace == reference, emulator


def test_the_firmware_fits_an_arduino_mega(avr_build, avr_runs, capsys):
    text, data, bss = avr_size(avr_build / "avr" / "fw.elf")
    controller = sum(avr_size(avr_build / "avr" / "controller.o")[:2])
    stack = int(re.search(r"stack=(\d+)", avr_runs["qemu"].stderr).group(1))
    assert stack == int(re.search(r"stack=(\d+)", avr_runs["simavr"].stderr).group(1))
    with capsys.disabled():
        print(f"\nATmega2560 firmware: flash {text + data} B of {FLASH} (controller {controller} B); "
              f"RAM {data + bss} B static + {stack} B stack (measured) of {RAM}")
    assert text + data <= FLASH
    assert controller <= CONTROLLER_FLASH
    assert data + bss + stack <= RAM
    assert 0 < stack < 1024


def test_the_link_fails_when_the_stack_would_not_fit(tmp_path):
    """avr_ram.ld: .data + .bss must leave AVR_STACK bytes of the RAM; all of it for the stack does not fit."""
    require_tools(*AVR_TOOLS)
    failed = subprocess.run(["make", "-s", "-C", FIRMWARE, f"BUILD={tmp_path}", f"GEN={GENERATED}",
                             f"PYTHON={sys.executable}", f"AVR_STACK={MEGA.ram}", "avr"],
                            capture_output=True, text=True, stdin=subprocess.DEVNULL, timeout=300)
    assert failed.returncode != 0
    assert "leave less RAM for the stack than AVR_STACK" in failed.stderr


def test_the_state_and_its_tables_fit_and_tables_stay_in_flash(avr_build):
    """The controller keeps no RAM of its own (its tables and names are PROGMEM),
    and one state with the firmware's 16 command cells is at most 2 KiB."""
    text, data, bss = avr_size(avr_build / "avr" / "controller.o")
    assert data == 0 and bss == 0
    _, _, main_bss = avr_size(avr_build / "avr" / "main.o")
    assert main_bss <= STATE  # main.o's .bss is the static humanoid_state


AVR_MAIN = """\
#include "console.h"
#define {N}_IMPLEMENTATION
#include "{n}.h"
static {n}_state state;
static void write_trace(void *ctx, const char *text, uint32_t length) {{ (void)ctx; console_write_n(text, length); }}
int main(void) {{
    {n}_init(&state);
    {n}_set_trace(&state, write_trace, 0);
    (void){n}_run_until(&state, INT64_C({until}));
    {n}_finish(&state, INT64_C({until}));
    console_exit(0);
    return 0;
}}
"""


def _uno_cases():
    """(id, model): random nets under pnc's rules, and under GPenSIM's, whose clock is a double (an AVR's
    `double` has 32 bits: the engine adds the 64-bit ones in integers), with GPenSIM's own sums (rules_clock)."""
    from gpensim_oracle import ORACLE
    from randomnets import under_gpensim

    from pnc.frontend.load import load

    yield from ((f"seed{seed}", lambda seed=seed: seeded_model(seed)) for seed in (1003, 1011, 1017))
    yield "gpensim-seed1005", lambda: under_gpensim(seeded_model(1005), 1005)
    yield "gpensim-rules_clock", lambda: load(ORACLE / "rules_clock").model


@pytest.mark.parametrize("case", [make for _, make in _uno_cases()], ids=[name for name, _ in _uno_cases()])
def test_random_nets_run_on_the_uno_as_in_the_simulator(tmp_path, case):
    require_tools(*AVR_TOOLS)
    model = case()
    base = "m"
    for name, content in render_files(model, base).items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    until = -1 if model.dynamics.stop_at is None else model.dynamics.stop_at  # -1: GPenSIM's MAX_LOOP loops
    (tmp_path / "main.c").write_text(AVR_MAIN.format(n=base, N=base.upper(), until=until), encoding="utf-8")
    elf = tmp_path / "main.elf"
    run([UNO.compiler, *UNO.flags, f"-DF_CPU={UNO.cpu_hz}UL", "-std=c99", "-Wall", "-Wextra", "-Werror",
         "-pedantic", "-Wconversion", "-Wshadow", "-DPNC_CALLBACKS=0", "-I", tmp_path, "-I", FIRMWARE,
         tmp_path / "main.c", FIRMWARE / "console_avr.c", "-o", elf])
    result = run([sys.executable, FIRMWARE / "avr_run.py", elf], timeout=180)
    assert result.stdout == reference_trace(model)

