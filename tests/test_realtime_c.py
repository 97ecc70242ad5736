"""The real-time contract of the generated C controller (docs/firmware.md), on the committed humanoid.

tests/c/realtime_humanoid.c drives generated/humanoid.h as a timer-driven main loop does: tick(now) once per
tick, a command pushed into an idle controller starts when it was pushed and moves over its duration; a full
queue refuses the push with a status and the run goes on (room says when there is space again); a token with
an enum member or a number outside its declared range is refused.  Built with the strict flags and the
sanitizers.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from randomnets import SANITIZE, STRICT_C
from test_runtime_c import _need

HERE = Path(__file__).resolve().parent
GENERATED = HERE.parent / "generated"


def test_the_humanoid_keeps_the_real_time_contract(tmp_path):
    gcc = _need("gcc")
    program = tmp_path / "realtime"
    built = subprocess.run([gcc, *STRICT_C, *SANITIZE, "-I", str(GENERATED), "-o", str(program),
                            str(HERE / "c" / "realtime_humanoid.c")], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    run = subprocess.run([str(program)], capture_output=True, text=True, timeout=120)
    assert run.returncode == 0 and run.stdout == "ok\n", run.stdout + run.stderr


# clang -Weverything's warnings the generated C keeps, on purpose (docs/firmware.md, "Compilers"):
CLANG_ACCEPTED = (
    "-Wno-padded",                      # the state struct is laid out by field, not packed by hand
    "-Wno-packed",                      # the logic rows are packed for their flash reads, needed or not
    "-Wno-declaration-after-statement",  # C99 code: declarations where they are used
)


@pytest.mark.parametrize("options", [[], ["-DPNC_TRACE=0", "-DPNC_CALLBACKS=0"]])
def test_the_humanoid_header_is_clang_weverything_clean(tmp_path, options):
    clang = _need("clang")
    built = subprocess.run([clang, "-std=c99", "-Weverything", "-Werror", *CLANG_ACCEPTED, *options, "-I",
                            str(GENERATED), "-c", "-o", str(tmp_path / "controller.o"),
                            str(HERE.parent / "firmware" / "controller.c")], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
