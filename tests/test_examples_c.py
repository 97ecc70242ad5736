"""examples/c: the C example builds and runs on the host and under QEMU, and
prints the angles the reference simulator computes.

The example prints one line per checkpoint, `at t=T: NAME=VALUE ...`, listing
every angle that is not 0 after everything that happens at T.  The expected
values are read from `pnc simulate --angles`, and the paper's end points
(figure 5) are also checked literally.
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
CHECKPOINT = re.compile(r"^at t=(\d+): ?(.*)$")
ASSIGNMENT = re.compile(r"(\S+)=(-?\d+(?:\.\d+)?)")

# The paper's figure 5: where the four commands leave the robot.
FIGURE5_END_POINTS = {
    60: {"HN.gamma": "5.000"},
    120: {"HN.gamma": "5.000", "TR.beta": "-40.000"},
    180: {"HN.gamma": "5.000", "TR.beta": "-40.000", "HN.alpha": "30.000"},
    240: {"HN.gamma": "5.000", "TR.beta": "-40.000", "HN.alpha": "-30.000"},
    440: {"HN.gamma": "5.000", "TR.beta": "-40.000", "HN.alpha": "-30.000"},
}


def make_example(build: Path, target: str, timeout: float = 180) -> str:
    return run(["make", "-s", "-C", EXAMPLE, f"BUILD={build}", f"GEN={GENERATED}", target],
               timeout=timeout).stdout


def checkpoints(output: str) -> dict[int, dict[str, str]]:
    """`at t=60: HN.gamma=5.000` lines -> {60: {"HN.gamma": "5.000"}}."""
    found = {}
    for line in output.splitlines():
        if match := CHECKPOINT.match(line):
            found[int(match.group(1))] = dict(ASSIGNMENT.findall(match.group(2)))
    return found


def reference_angles_at(times: list[int], directory: Path) -> dict[int, dict[str, str]]:
    """The non-zero angles after every event at or before each time, from
    `pnc simulate --angles` (one CSV row per change, a column per angle)."""
    table = directory / "angles.csv"
    run([sys.executable, "-m", "pnc.cli", "simulate", MODEL, "--commands", COMMANDS,
         "--until", str(max(times) + 1), "--angles", table], cwd=REPO)
    rows = list(csv.DictReader(table.read_text().splitlines()))
    result = {}
    for time in times:
        last = [row for row in rows if Decimal(row["time"]) <= time][-1]
        result[time] = {name: value for name, value in last.items()
                        if name != "time" and Decimal(value) != 0}
    return result


@pytest.fixture(scope="module")
def host_output(tmp_path_factory) -> str:
    require_tools(*HOST_TOOLS)
    return make_example(tmp_path_factory.mktemp("example"), "host")


def test_example_on_host_prints_the_reference_angles(host_output, tmp_path):
    printed = checkpoints(host_output)
    assert set(printed) >= set(FIGURE5_END_POINTS), host_output
    for time, angles in FIGURE5_END_POINTS.items():
        assert printed[time] == angles, f"at t={time}: {host_output}"
    assert printed == reference_angles_at(sorted(printed), tmp_path)


def test_example_under_qemu_prints_the_same(host_output, tmp_path):
    require_tools(*CROSS_TOOLS)
    qemu = make_example(tmp_path, "cortex-m", timeout=QEMU_TIMEOUT + 120)
    assert qemu == host_output


def test_example_fails_loudly_without_a_header(tmp_path):
    """A wrong GEN is a build error naming the missing header, not a silent success."""
    require_tools(*HOST_TOOLS)
    result = subprocess.run(["make", "-s", "-C", EXAMPLE, f"BUILD={tmp_path}", f"GEN={tmp_path / 'none'}",
                             "host"], capture_output=True, text=True, timeout=60)
    assert result.returncode != 0
    assert "humanoid.h" in result.stderr
