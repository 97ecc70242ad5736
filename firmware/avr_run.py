"""Run an AVR program under an emulator and print what it wrote to its UART.

    python avr_run.py [--emulator qemu|simavr] [--mcu atmega328p] [--board uno] [--timeout S] FW.ELF

The MCU (simavr's -m) and the board (qemu-system-avr's -M) are the targets
registry's (firmware/targets.mk): an ATmega328P on an Uno by default, an
ATmega2560 on a Mega 2560 for the humanoid's firmware (firmware/avr.mk).

The program (console_avr.c) writes its text, then one report line
`##avr stack=<bytes> status=<n>`, then sleeps with interrupts off.  The text
goes to stdout byte for byte, the report to stderr, and the exit status is
the program's.

- qemu-system-avr -M <board> prints the UART raw on -serial stdio but never exits:
  it is stopped at the EOT.
- simavr exits by itself when the program sleeps with interrupts off, but
  writes the UART to stderr a line at a time between colour codes, a newline
  shown as '.' and a line cut every 256 characters: that is undone here.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import time

REPORT = re.compile(rb"(?:^|\n)##avr (stack=\d+ status=(\d+))\n")


def run_qemu(elf: str, timeout: float, board: str = "uno") -> bytes:
    process = subprocess.Popen(["qemu-system-avr", "-M", board, "-nographic", "-serial", "stdio",
                                "-monitor", "none", "-bios", elf], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    output = bytearray()
    deadline = time.monotonic() + timeout
    try:
        while not REPORT.search(output):
            if time.monotonic() > deadline:
                raise SystemExit(f"avr_run: no end marker within {timeout} s")
            chunk = process.stdout.read1(65536)
            if not chunk:
                raise SystemExit("avr_run: qemu-system-avr ended before the program did: "
                                 + process.stderr.read().decode(errors="replace"))
            output += chunk
    finally:
        process.kill()
        process.wait()
    return bytes(output)


def simavr_text(uart: bytes) -> bytes:
    """simavr's stderr: each line of the UART as ESC[32m line ESC[0m, '\\n' written as '.\\n', cut at 256."""
    text = bytearray()
    for piece in re.split(rb"\x1b\[32m|\x1b\[0m", uart):
        if not piece.endswith(b"\n"):
            continue
        line = piece[:-1]
        if len(line) == 256 and not line.endswith(b"."):
            text += line                      # the line buffer was full: no newline here
        elif line.endswith(b"."):
            text += line[:-1] + b"\n"
        else:
            text += line
    return bytes(text)


def run_simavr(elf: str, timeout: float, mcu: str = "atmega328p") -> bytes:
    result = subprocess.run(["simavr", "-m", mcu, "-f", "16000000", elf], capture_output=True,
                            timeout=timeout)
    return simavr_text(result.stderr)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("elf")
    parser.add_argument("--emulator", choices=("qemu", "simavr"), default="qemu")
    parser.add_argument("--mcu", default="atmega328p", help="simavr's MCU (the registry's target name)")
    parser.add_argument("--board", default="uno", help="qemu-system-avr's machine (the registry's board)")
    parser.add_argument("--timeout", type=float, default=120)
    args = parser.parse_args(argv)
    if args.emulator == "qemu":
        output = run_qemu(args.elf, args.timeout, args.board)
    else:
        output = run_simavr(args.elf, args.timeout, args.mcu)
    found = REPORT.search(output)
    if found is None:
        raise SystemExit(f"avr_run: the program did not end (no report line under {args.emulator})")
    text = output[:found.start()] + (b"\n" if found.group(0).startswith(b"\n") else b"")
    sys.stdout.buffer.write(text)
    sys.stdout.flush()
    print(found.group(1).decode(), file=sys.stderr)
    return int(found.group(2))


if __name__ == "__main__":
    sys.exit(main())
