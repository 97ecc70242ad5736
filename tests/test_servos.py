"""The AVR firmware's servo signals, checked in the emulator.

The firmware (firmware/main.c with servo_pca9685.c) drives the humanoid's 22 joints through two
PCA9685 PWM boards on I2C.  `make -C firmware run-servos` runs it under simavr with two emulated
PCA9685s on the TWI bus (firmware/servo_sim.c, on Debian's libsimavr) and firmware/servo_check.py
checks, at every instant of figure 5 and so at the end of each command, that each joint's pulse is
within one PWM count (4.88 us) and 1 degree of its commanded angle, at 50 Hz.

Needs avr-gcc, avr-libc, a host C compiler and libsimavr-dev (.ci/run installs them); without them
these tests skip locally and fail under CI=true.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest
import tools
from pnc.backends.targets import TARGETS
from test_firmware import COMMANDS, FIRMWARE, MODEL, UNTIL, make, require_tools, run

sys.path.insert(0, str(FIRMWARE))
import servo_check

SIMAVR_HEADER = Path("/usr/include/simavr/sim_avr.h")


def require_simavr_library() -> None:
    require_tools("avr-gcc", "make", "cc")
    tools.require("libsimavr-dev", SIMAVR_HEADER.exists(), "Debian: libsimavr-dev; .ci/run installs it")


#: the Mega's firmware prints the trace (build/avr), the Uno's is the lean one (build/avr-atmega328p: no
#: trace, its clock marks instead; docs/firmware.md, "A worked example")
BUILDS = {"atmega2560": ("ATMEGA2560", "avr"), "atmega328p": ("ATMEGA328P", "avr-atmega328p")}


@pytest.fixture(scope="module", params=list(BUILDS))
def servo_build(request, tmp_path_factory) -> tuple[str, Path, subprocess.CompletedProcess]:
    require_simavr_library()
    mcu = request.param
    make_mcu, directory = BUILDS[mcu]
    build = tmp_path_factory.mktemp("servos")
    make(FIRMWARE, build, "avr", str(build / "servo_sim"), AVR_MCU=make_mcu)
    elf = build / directory / "fw.elf"
    return mcu, elf, subprocess.run([sys.executable, FIRMWARE / "servo_check.py", MODEL, COMMANDS, elf,
                                     "--until", UNTIL, "--sim", build / "servo_sim", "--mcu", mcu],
                                    capture_output=True, text=True, timeout=900, cwd=FIRMWARE, check=False)


@pytest.fixture(scope="module")
def servo_run(servo_build) -> subprocess.CompletedProcess:
    return servo_build[2]


def test_every_joint_pulse_matches_its_commanded_angle(servo_run, capsys):
    assert servo_run.returncode == 0, servo_run.stdout + servo_run.stderr
    summary = re.search(r"22 joints at (\d+) instants \((\d+) pulses\): worst ([\d.]+) us \(([\d.]+) PWM counts\), "
                        r"([\d.]+) deg; all within one count and 1 deg", servo_run.stdout)
    assert summary, servo_run.stdout
    instants, pulses = int(summary.group(1)), int(summary.group(2))
    assert pulses == 22 * instants and instants > 400
    assert float(summary.group(4)) <= 1.0 and float(summary.group(5)) <= 1.0
    with capsys.disabled():
        print("\n" + servo_run.stdout)


def test_the_end_of_each_figure5_command_is_in_the_table(servo_run):
    """Figure 5's four commands: HN.gamma +5 by 60, TR.beta to -40 by 120, HN.alpha to 30 by 180, to -30 by 240."""
    rows = re.findall(r"^\| ([\d.]+) \| (\S+) \| (-?[\d.]+) \|", servo_run.stdout, re.MULTILINE)
    assert rows == [("60.000", "HN.gamma", "5.000"), ("120.000", "TR.beta", "-40.000"),
                    ("180.000", "HN.alpha", "30.000"), ("240.000", "HN.alpha", "-30.000")]


def test_the_firmware_leaves_the_stack_it_measured(servo_build):
    """The link kept AVR_STACK bytes (avr_ram.ld); what the run measured fits in the RAM left over."""
    mcu, elf, servo_run = servo_build
    stack = int(re.search(r"stack=(\d+) status=0", servo_run.stdout).group(1))
    text, data, bss = map(int, run(["avr-size", elf]).stdout.splitlines()[1].split()[:3])
    target = next(t for t in TARGETS if t.name == mcu)
    assert text + data <= target.flash
    assert target.ram - (data + bss) >= stack, f"{mcu}: {data + bss} B static, {stack} B of stack"


def test_the_driver_builds_for_the_uno_too(tmp_path):
    """servo_pca9685.c uses only what both AVRs have (the TWI, <util/twi.h>): it compiles clean for the ATmega328P."""
    require_tools("avr-gcc")
    run(["avr-gcc", "-mmcu=atmega328p", "-Os", "-DF_CPU=16000000UL", "-std=c99", "-Wall", "-Wextra", "-pedantic",
         "-Wconversion", "-Wshadow", "-Werror", "-DFIRMWARE_SERVOS", "-I", FIRMWARE.parent / "generated",
         "-I", FIRMWARE, "-c", FIRMWARE / "servo_pca9685.c", "-o", tmp_path / "servo.o"])


# The checker itself, on pulses it is handed: a test that passes must be able to fail.

JOINT = servo_check.Joint("HN.alpha", -70000, 70000)
COUNT = 122 * 40  # ns: one PWM count at PRE_SCALE 121
PERIOD = 4096 * COUNT


def failures(width_ns: int, raw: int, period: int = PERIOD, joint=JOINT, span=(500.0, 2500.0)) -> list[str]:
    check = servo_check.Check(*span, 1000, [])
    check.joint(0, 0, joint, raw, (width_ns, period))
    return check.failures


def test_the_check_allows_one_count_and_no_more():
    """HN.alpha at 0 wants 1500 us: 307 counts (1498.16) and 308 (1503.04) are within one count, 306
    (1493.28, 1.38 counts) and 310 are not."""
    assert failures(307 * COUNT, 0) == [] and failures(308 * COUNT, 0) == []
    assert len(failures(306 * COUNT, 0)) == 1 and len(failures(310 * COUNT, 0)) == 1


def test_the_check_allows_1_degree_and_no_more():
    """A 210-degree joint over 1000 .. 2000 us, where one count (4.88 us) is 1.02 degrees: at 65.622
    degrees (1502.96 us) 307 counts (1498.16 us) are within a count but 1.01 degrees off."""
    shoulder = servo_check.Joint("LA.beta", -40000, 170000)
    assert failures(307 * COUNT, 65000, joint=shoulder, span=(1000.0, 2000.0)) == []   # 1500 us: 0.39 deg
    refused = failures(307 * COUNT, 65622, joint=shoulder, span=(1000.0, 2000.0))
    assert len(refused) == 1 and "(0.98 counts, 1.01 deg off)" in refused[0]


def test_the_check_refuses_a_missing_pulse_and_a_wrong_rate():
    assert "no 50 Hz pulse" in failures(0, 0, period=0)[0]
    assert "no 50 Hz pulse" in failures(307 * COUNT, 0, period=PERIOD // 2)[0]
