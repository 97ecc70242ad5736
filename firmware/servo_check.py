"""Check the AVR firmware's servo pulses against the joint angles its controller commands.

    python firmware/servo_check.py MODEL COMMANDS --until T --sim SERVO_SIM [--mcu atmega2560]
                                   [--min-us 500] [--max-us 2500] FW.ELF

FW.ELF runs under SERVO_SIM (firmware/servo_sim.c: simavr with two PCA9685 boards at 0x40 and
0x41 on the I2C bus), which logs every change of a channel's pulse with the number of trace bytes
the firmware had written by then.  The check:

- the firmware's trace (its UART) is `pnc simulate`'s for the same commands, byte for byte, so
  each line is one event of the run and its position says when the controller's clock passed it;
  a lean firmware (the Uno's, without the trace) writes instead where the controller's clock stands
  after each call that moved it (`@<ticks>` lines, firmware/main.c): they must rise to the end time,
  the run must end with status 0, and the first mark past an instant says when the clock passed it;
- output n (the header's HUMANOID_OUT_ numbering, the model's declaration order) drives channel
  n % 16 of the board at 0x40 + n / 16 (firmware/servo.h), and every other channel stays off;
- every driven channel runs at 50 Hz (within 1 %: PRE_SCALE 121 gives 50.03 Hz);
- at every instant of the run, as the boards stand before the trace's first line after it (the
  firmware sends what an instant changed after the tick that ran it), each joint's pulse is within
  one PWM count of its commanded angle mapped linearly from the joint's range (its output's
  declared range) onto MIN_US .. MAX_US, and read back through that mapping, within 1 degree.

It prints the joints at the end of each command (the first instant from the command's start at
which its joint holds the target; the commands and joints from the robot description beside the
model, robot/joints.toml, as `pnc simulate --plant` reads them), then the worst errors over every
instant and joint.  Exit status 0 when all holds, 1 otherwise (each failure listed), 2 for bad input.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from avr_run import REPORT

from pnc.errors import PncError
from pnc.frontend.tokens import parse_time, read_tokens_csv
from pnc.ir.text import ticks_to_text
from pnc.model.interface import command_place
from pnc.pipeline import load, lowered, simulate
from pnc.simulation.plant import PlantRun, command_targets
from pnc.simulation.robot import load_robot, robot_path
from pnc.simulation.run import format_trace

CHANNELS, BASE_ADDRESS = 16, 0x40
SERVO_HZ, RATE_TOLERANCE = 50.0, 0.01
ANGLE_TOLERANCE = 1.0  # degrees


@dataclass(frozen=True)
class Joint:
    name: str
    low: int   # raw, as the controller's values
    high: int

    def pulse_us(self, raw: float, min_us: float, max_us: float) -> float:
        return min_us + (raw - self.low) / (self.high - self.low) * (max_us - min_us)

    def raw_at(self, pulse_us: float, min_us: float, max_us: float) -> float:
        return self.low + (pulse_us - min_us) / (max_us - min_us) * (self.high - self.low)


@dataclass(frozen=True)
class Instant:
    time: int
    boundary: int                 # trace bytes before the first line after this instant
    angles: tuple[int, ...]       # raw, one per joint


def run_firmware(sim: str, mcu: str, elf: str, log: Path, timeout: float) -> tuple[str, str]:
    """(the trace, the report line) of FW.ELF under servo_sim; the channel log goes to `log`."""
    uart = log.with_suffix(".uart")
    result = subprocess.run([sim, "-m", mcu, "-o", str(uart), "-l", str(log), elf], capture_output=True, check=False,
                            timeout=timeout)
    if result.returncode != 0:
        raise SystemExit(f"servo_check: {sim} failed ({result.returncode}): {result.stderr.decode(errors='replace')}")
    output = uart.read_bytes()
    found = REPORT.search(output)
    if found is None:
        raise SystemExit("servo_check: the firmware did not end (no ##avr report line)")
    text = output[:found.start()] + (b"\n" if found.group(0).startswith(b"\n") else b"")
    return text.decode(), found.group(1).decode()


def read_log(path: Path) -> list[tuple[int, int, int, int, int]]:
    """(uart bytes, board, channel, width ns, period ns) of each change, in the order they happened."""
    rows = []
    for line in path.read_text().splitlines():
        words = line.split()
        fields = dict(zip(words[2::2], words[3::2]))
        rows.append((int(fields["uart"]), int(words[1], 16) - BASE_ADDRESS, int(fields["channel"]),
                     int(fields["width_ns"]), int(fields["period_ns"])))
    return rows


def instants(run, lines: list[str], joints: list[Joint], initial: dict[str, int]) -> list[Instant]:
    """The commanded angles after each instant of `run`, with where its lines end in the trace."""
    values = dict(initial)
    offsets, position = [], 0
    for line in lines:
        offsets.append(position)
        position += len(line.encode())
    out, firings = [], ("start", "complete", "warn")
    for i, event in enumerate(run.events):
        values.update(event.changes if event.kind in ("start", "complete") else ())
        following = run.events[i + 1] if i + 1 < len(run.events) else None
        if event.kind in firings and (following is None or following.kind not in firings
                                      or following.time != event.time):
            boundary = offsets[i + 1] if i + 1 < len(offsets) else position
            out.append(Instant(event.time, boundary, tuple(values[j.name] for j in joints)))
    return out


def clock_marks(text: str) -> list[tuple[int, int]]:
    """A lean firmware's `@<ticks>` lines: (UART bytes before the line, ticks).  The firmware writes a
    mark after the flush of its call, so the pulses of the instants that call ran are logged before
    the mark's first byte, and those of the next call's instants at its end or later."""
    marks, position = [], 0
    for line in text.splitlines(keepends=True):
        if not line.startswith("@") or not line[1:].strip().isdigit():
            raise SystemExit(f"servo_check: not a clock mark of the lean firmware: {line!r}")
        marks.append((position, int(line[1:])))
        position += len(line.encode())
    return marks


def marked_instants(steps: list[Instant], marks: list[tuple[int, int]], until: int, failures: list[str]) -> list[Instant]:
    """The instants with their boundaries where the lean firmware's clock first passed them."""
    times = [ticks for _, ticks in marks]
    if times != sorted(set(times)) or not times or times[-1] != until:
        failures.append(f"the clock marks do not rise to the end time {until}: {times[:3]} .. {times[-3:]}")
    out = []
    for step in steps:
        passed = next((position for position, ticks in marks if ticks > step.time), None)
        if passed is None:
            failures.append(f"the clock never passed the instant at {step.time} ticks")
            continue
        out.append(Instant(step.time, passed, step.angles))
    return out


def channel_states(log, instants_: list[Instant]):
    """For each instant, {(board, channel): (width ns, period ns)} as the boards stood at its boundary."""
    state, k = {}, 0
    for instant in instants_:
        while k < len(log) and log[k][0] <= instant.boundary:
            state[log[k][1:3]] = log[k][3:]
            k += 1
        yield dict(state)


@dataclass
class Check:
    min_us: float
    max_us: float
    scale: int
    failures: list[str]
    worst_us: float = 0.0
    worst_counts: float = 0.0
    worst_deg: float = 0.0
    checked: int = 0

    def joint(self, time: int, n: int, joint: Joint, raw: int, channel) -> tuple[float, float, float, float]:
        """(expected us, measured us, error us, error degrees) of joint n at `time`; records failures."""
        width, period = channel if channel is not None else (0, 0)
        expected, measured = joint.pulse_us(raw, self.min_us, self.max_us), width / 1000
        count_us = period / 4096 / 1000
        error_us = abs(measured - expected)
        error_deg = abs(joint.raw_at(measured, self.min_us, self.max_us) - raw) / self.scale
        when = ticks_to_text(time, len(str(self.scale)) - 1)
        if period == 0 or abs(1e9 / period - SERVO_HZ) > RATE_TOLERANCE * SERVO_HZ:
            self.failures.append(f"{when}: {joint.name} (output {n}): no 50 Hz pulse (period {period} ns)")
        elif error_us > count_us + 1e-9 or error_deg > ANGLE_TOLERANCE:
            self.failures.append(f"{when}: {joint.name} at {raw / self.scale:g} deg wants {expected:.2f} us, "
                                 f"the board puts out {measured:.2f} us ({error_us / count_us:.2f} counts, "
                                 f"{error_deg:.2f} deg off)")
        if period:
            self.worst_counts = max(self.worst_counts, error_us / count_us)
        self.worst_us, self.worst_deg = max(self.worst_us, error_us), max(self.worst_deg, error_deg)
        self.checked += 1
        return expected, measured, error_us, error_deg


def wiring(n: int) -> tuple[int, int]:
    return n // CHANNELS, n % CHANNELS


def command_ends(run, model_path: str, program, joints: list[Joint], instants_: list[Instant]) -> list[tuple[int, int]]:
    """(instant index, joint index) at the end of each command: the first instant from its start at
    which its joint holds its target.  No robot description beside the model: none."""
    path = robot_path(model_path)
    if path is None:
        return []
    modules = {j.name: j.module for j in load_robot(path).joints if j.module}
    scale = 10 ** program.precision
    initial = tuple((row.name, row.initial) for row in program.variables)
    names = [j.name for j in joints]
    ends = set()
    for joint, start, _, target in command_targets(PlantRun(run, tuple(names), (), initial), modules, scale):
        n, goal = names.index(joint), round(target * scale)
        end = next((i for i, s in enumerate(instants_) if s.time >= start and s.angles[n] == goal), None)
        if end is not None:
            ends.add((end, n))
    return sorted(ends)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model")
    parser.add_argument("commands")
    parser.add_argument("elf")
    parser.add_argument("--until", required=True)
    parser.add_argument("--sim", required=True, help="servo_sim (firmware/Makefile builds it)")
    parser.add_argument("--mcu", default="atmega2560")
    parser.add_argument("--min-us", type=float, default=500.0, help="the pulse at a joint's low end (SERVO_MIN_US)")
    parser.add_argument("--max-us", type=float, default=2500.0, help="the pulse at its high end (SERVO_MAX_US)")
    parser.add_argument("--timeout", type=float, default=900)
    parser.add_argument("--log", default=None, help="keep the channel log here")
    args = parser.parse_args(argv)
    try:
        model = load(args.model).model
        until = parse_time(args.until, model.precision)
        tokens = read_tokens_csv(model, command_place(model), args.commands)
    except PncError as problem:
        print(problem.render(), file=sys.stderr)
        return 2
    program = lowered(model)
    run = simulate(model, until=until, tokens={command_place(model): tokens})
    reference = format_trace(model, run)
    log = Path(args.log or Path(args.elf).with_suffix(".servos.log"))
    trace, report = run_firmware(args.sim, args.mcu, args.elf, log, args.timeout)
    print(f"servo_check: {args.elf} under {Path(args.sim).name} ({args.mcu}): {report}")
    lean = trace.startswith("@")
    if lean and not report.endswith("status=0"):
        print(f"servo_check: the lean firmware ended with {report}", file=sys.stderr)
        return 1
    if not lean and trace != reference:
        mismatch = next(i for i, (a, b) in enumerate(zip(trace.splitlines() + [""], reference.splitlines() + [""]))
                        if a != b)
        print(f"servo_check: the firmware's trace is not pnc simulate's (line {mismatch + 1})", file=sys.stderr)
        return 1
    joints = [Joint(v.name, int(v.low), int(v.high)) for v in model.outputs()]
    initial = {row.name: row.initial for row in program.variables}
    steps = instants(run, reference.splitlines(keepends=True), joints, initial)
    check = Check(args.min_us, args.max_us, 10 ** program.precision, [])
    if lean:
        steps = marked_instants(steps, clock_marks(trace), until, check.failures)
    table = dict.fromkeys(command_ends(run, args.model, program, joints, steps), None)
    for i, (instant, boards) in enumerate(zip(steps, channel_states(read_log(log), steps))):
        for n, joint in enumerate(joints):
            result = check.joint(instant.time, n, joint, instant.angles[n], boards.get(wiring(n)))
            if (i, n) in table:
                table[(i, n)] = (instant.time, joint.name, instant.angles[n], *result)
        unused = {key: value for key, value in boards.items()
                  if key not in {wiring(n) for n in range(len(joints))} and value[0] != 0}
        check.failures.extend(f"board 0x{BASE_ADDRESS + b:02x} channel {c}: a pulse on a channel no joint uses"
                              for b, c in unused)
    print_table(table.values(), check, len(steps), len(joints))
    for failure in check.failures[:40]:
        print("FAIL " + failure, file=sys.stderr)
    return 1 if check.failures else 0


def print_table(rows, check: Check, instants_count: int, joints_count: int) -> None:
    precision = len(str(check.scale)) - 1
    print(f"\nmapping: each joint's range onto {check.min_us:g} .. {check.max_us:g} us, 50 Hz (PCA9685 "
          "PRE_SCALE 121)\n")
    print("| end of command (TU) | joint | commanded (deg) | pulse wanted (us) | put out (us) | error (us) | error (deg) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for time, name, raw, expected, measured, error_us, error_deg in rows:
        print(f"| {ticks_to_text(time, precision)} | {name} | {raw / check.scale:.3f} | {expected:.2f} | "
              f"{measured:.2f} | {error_us:.2f} | {error_deg:.3f} |")
    print(f"\n{joints_count} joints at {instants_count} instants ({check.checked} pulses): worst {check.worst_us:.2f} us "
          f"({check.worst_counts:.2f} PWM counts), {check.worst_deg:.3f} deg; "
          f"{'all within one count and 1 deg' if not check.failures else f'{len(check.failures)} failures'}")


if __name__ == "__main__":
    sys.exit(main())
