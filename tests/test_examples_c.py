"""examples/c: the C example builds and runs on the host and under QEMU, and
prints the angles the reference simulator computes.

The example prints `t=T NAME=VALUE ...` per checkpoint (the commanded angles
after everything that happens at T) and a `servo moves:` line counting the
completion callbacks.  Its output must be the Python example's
(examples/python/drive_humanoid.py, same controller generated as Python), its
angles must be those of `pnc simulate --angles`, and the paper's figure-5
end points are also checked literally.
"""

from __future__ import annotations

import csv
import re
import subprocess
import sys
from decimal import Decimal
from pathlib import Path

import pytest

from test_firmware import COMMANDS, CROSS_TOOLS, GENERATED, HOST_TOOLS, MODEL, QEMU_TIMEOUT, REPO, \
    require_tools, run

EXAMPLE = REPO / "examples" / "c"
CHECKPOINT = re.compile(r"^t=(\d+(?:\.\d+)?) (.*)$")
ASSIGNMENT = re.compile(r"(\S+)=(-?\d+(?:\.\d+)?)")

# The paper's figure 5: where the four commands leave the robot.
FIGURE5 = {
    0: {"HN.alpha": "0.000", "HN.gamma": "0.000", "TR.beta": "0.000"},
    60: {"HN.alpha": "0.000", "HN.gamma": "5.000", "TR.beta": "0.000"},
    120: {"HN.alpha": "0.000", "HN.gamma": "5.000", "TR.beta": "-40.000"},
    180: {"HN.alpha": "30.000", "HN.gamma": "5.000", "TR.beta": "-40.000"},
    240: {"HN.alpha": "-30.000", "HN.gamma": "5.000", "TR.beta": "-40.000"},
    440: {"HN.alpha": "-30.000", "HN.gamma": "5.000", "TR.beta": "-40.000"},
}
# 0.5 degrees per move: 5 up, 30 up then 60 down, 40 down.
SERVO_MOVES = "servo moves: tHNa+ 60, tHNa- 120, tHNg+ 10, tTRb- 80"


def make_example(build: Path, target: str, timeout: float = 180) -> str:
    return run(["make", "-s", "-C", EXAMPLE, f"BUILD={build}", f"GEN={GENERATED}", target],
               timeout=timeout).stdout


def checkpoints(output: str) -> dict[Decimal, dict[str, str]]:
    """`t=60.000 HN.gamma=5.000 ...` lines -> {60: {"HN.gamma": "5.000", ...}}."""
    found = {}
    for line in output.splitlines():
        if match := CHECKPOINT.match(line):
            found[Decimal(match.group(1))] = dict(ASSIGNMENT.findall(match.group(2)))
    return found


def reference_angles_at(times: list[Decimal], directory: Path) -> dict[Decimal, dict[str, str]]:
    """Every angle after every event at or before each time, from `pnc
    simulate --angles` (one CSV row per change, a column per angle)."""
    table = directory / "angles.csv"
    run([sys.executable, "-m", "pnc.cli", "simulate", MODEL, "--commands", COMMANDS,
         "--until", str(max(times) + 1), "--angles", table], cwd=REPO)
    rows = list(csv.DictReader(table.read_text().splitlines()))
    return {time: [row for row in rows if Decimal(row["time"]) <= time][-1] for time in times}


@pytest.fixture(scope="module")
def host_output(tmp_path_factory) -> str:
    require_tools(*HOST_TOOLS)
    return make_example(tmp_path_factory.mktemp("example"), "host")


def test_example_on_host_prints_the_figure5_angles(host_output):
    printed = checkpoints(host_output)
    assert printed == {Decimal(time): angles for time, angles in FIGURE5.items()}, host_output
    assert host_output.splitlines()[-1] == SERVO_MOVES


def test_example_angles_are_the_simulators(host_output, tmp_path):
    printed = checkpoints(host_output)
    reference = reference_angles_at(sorted(printed), tmp_path)
    for time, angles in printed.items():
        assert angles == {name: reference[time][name] for name in angles}, f"t={time}"


def test_example_prints_what_the_python_example_prints(host_output):
    python = run([sys.executable, REPO / "examples" / "python" / "drive_humanoid.py",
                  "--generated", GENERATED], cwd=REPO).stdout
    assert host_output == python


def test_example_under_qemu_prints_the_same(host_output, tmp_path):
    require_tools(*CROSS_TOOLS)
    qemu = make_example(tmp_path, "cortex-m", timeout=QEMU_TIMEOUT + 120)
    assert qemu == host_output


def test_example_fails_loudly_without_a_header(tmp_path):
    """A wrong GEN is a build error naming the missing header, not a silent success."""
    require_tools(*HOST_TOOLS)
    result = subprocess.run(["make", "-s", "-C", EXAMPLE, f"BUILD={tmp_path}", f"GEN={tmp_path / 'none'}",
                             "host"], capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    assert result.returncode != 0
    assert "humanoid.h" in result.stderr
