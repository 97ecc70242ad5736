"""pnc's C engine (pnc/runtime/pnc_engine.h, pnc_engine.c) on its own.

tests/c/engine_test.c is a small model written by hand in the layout the C
back end generates; it includes the engine from pnc/runtime/ and checks the
engine's promises (event-driven re-examination, wake-ups on the clock,
quiescence, the firings in flight, queue overflow, bad arguments, checked
arithmetic).  Built with the strict flags and the sanitizers, with the trace
and callbacks on and off, and for the Cortex-M3 and the AVR when their
compilers are there.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

from randomnets import SANITIZE, STRICT_C

HERE = Path(__file__).resolve().parent
RUNTIME = HERE.parent / "pnc" / "runtime"
TEST = HERE / "c" / "engine_test.c"


def _need(tool: str) -> str:
    found = shutil.which(tool)
    if found is None:
        if os.environ.get("CI") == "true":
            pytest.fail(f"{tool} is required in CI")
        pytest.skip(f"{tool} not installed (CI installs it)")
    return found


def test_the_engine_keeps_its_promises(tmp_path):
    gcc = _need("gcc")
    program = tmp_path / "engine_test"
    built = subprocess.run([gcc, *STRICT_C, *SANITIZE, "-I", str(RUNTIME), "-o", str(program), str(TEST)],
                           capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    run = subprocess.run([str(program)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0 and run.stdout == "ok\n", run.stdout + run.stderr


@pytest.mark.parametrize("compiler, flags", [
    ("gcc", ["-O2", "-DPNC_TRACE=0", "-DPNC_CALLBACKS=0"]),
    ("arm-none-eabi-gcc", ["-mcpu=cortex-m3", "-mthumb", "-Os", "-ffreestanding"]),
    ("avr-gcc", ["-mmcu=atmega328p", "-Os"]),
])
def test_the_engine_compiles_strictly_everywhere(tmp_path, compiler, flags):
    """Every target, and with the options off: the engine alone, no warnings."""
    cc = _need(compiler)
    source = tmp_path / "engine_only.c"
    # the test's model without its main(): the engine and the model's tables only
    text = TEST.read_text(encoding="utf-8")
    source.write_text(text[:text.index("/* ---- the checks ---- */")].replace("#include <stdio.h>\n", "")
                      .replace("#include <string.h>\n", ""), encoding="utf-8")
    built = subprocess.run([cc, *STRICT_C, *flags, "-I", str(RUNTIME), "-c", "-o", str(tmp_path / "engine.o"),
                            str(source)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
