"""pnc's C engine (pnc/runtime/pnc_engine.h, pnc_engine.c) on its own.

tests/c/engine_test.c is a small model written by hand in the layout the C
back end generates (its configuration macros are TINY_CONFIG below, written
through their declaration in pnc/backends/c_engine.py); it includes the
engine from pnc/runtime/ and checks the
engine's promises (event-driven re-examination, wake-ups on the clock,
quiescence, the firings in flight, queue overflow, bad arguments, checked
arithmetic).  Built with the strict flags and the sanitizers, with the trace
and callbacks on and off, and for the Cortex-M3 and the AVR when their
compilers are there.  The engine's `PNC_` names are checked against that
declaration: none read that nobody declares, none declared that it never reads.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from pnc.backends.c_engine import ENGINE_MACROS, HEADER_MACROS, OPTIONS, define_lines
from pnc.backends.targets import TARGETS
from randomnets import SANITIZE, STRICT_C
from tools import require_tools

HERE = Path(__file__).resolve().parent
RUNTIME = HERE.parent / "pnc" / "runtime"
TEST = HERE / "c" / "engine_test.c"
TEMPLATES = HERE.parent / "templates"

#: the test model's configuration: 4 places, 3 transitions, 1 variable, one clock, one queue of Cmd tokens
TINY_CONFIG = {
    "PNC": "tiny_##name", "PNC_PLACE_COUNT": "4", "PNC_TRANSITION_COUNT": "3", "PNC_VAR_COUNT": "1",
    "PNC_CANDIDATE_BYTES": "1u", "PNC_IN_FLIGHT": "3u", "PNC_CLOCKS": "1", "PNC_GPENSIM": "0", "PNC_RANDOM": "0", "PNC_ARRAYS": "0",
    "PNC_JOURNAL": "1u", "PNC_HAS_QUEUES": "1", "PNC_OUTPUT_TOKENS": "0", "PNC_IO": "0", "PNC_QUEUES": "1u", "PNC_INDEX_CELLS": "0u",
    "PNC_RECORDS": "1u", "PNC_INPUT_COUNT": "1u", "PNC_INBOX": "0u", "PNC_TICK_WORK": "8u", "PNC_MAX_EVENTS_PER_INSTANT": "100u",
    "PNC_COUNT_MAX": "255u",
    "PNC_TICKS_PER_TU": "INT64_C(1000)", "PNC_PRECISION": "3", "PNC_COUNT_T": "tiny_count",
    "PNC_RANK_T": "uint8_t", "PNC_TRANSITION_T": "uint8_t", "PNC_PLACE_T": "uint8_t", "PNC_VAR_T": "uint8_t", "PNC_CELL_T": "uint8_t",
    "PNC_NO_CELL": "((uint8_t)0xFFu)", "PNC_FLYING_T": "uint8_t", "PNC_READ_OFFSET": "PNC_R8(x)",
    "PNC_READ_PLACE": "PNC_R8(x)", "PNC_READ_RANK": "PNC_R8(x)", "PNC_READ_CELL": "((uint8_t)PNC_R8(x))",
    "PNC_READ_COUNT": "PNC_R8(x)", "PNC_ARC_WEIGHT": "1u", "PNC_INHIBITOR_WEIGHT": "PNC_R8(tiny_arc_extra[arc])",
    "PNC_SCAN": "(rank)", "PNC_RANK": "((unsigned)(t))", "PNC_CLOCK_OF": "PNC_R8(tiny_clock_of[t])", "PNC_NO_CLOCK": "0xFFu",
    "PNC_CLOCK_TRANSITION": "PNC_R8(tiny_clock_transitions[c])", "PNC_SHAPE": "PNC_R8(tiny_arc_shape[t])",
    "PNC_ARC_PLACE": "(PNC_R8(tiny_arc_base[t]) + PNC_R8(tiny_arc_place[arc]))",
    "PNC_PLACE_READERS": "PNC_R8(tiny_place_readers_of[x])", "PNC_VAR_READERS": "PNC_R8(tiny_var_readers_of[x])",
    "PNC_VAR_GLOBAL": "(i)", "PNC_TIME_BITS": "TINY_TIME_BITS", "PNC_WHEN_T": "tiny_when", "PNC_LONG_FT": "1",
}


def _config_dir(tmp_path: Path) -> Path:
    """A folder with engine_test_config.h: TINY_CONFIG's defines, through the declaration."""
    (tmp_path / "engine_test_config.h").write_text("\n".join(define_lines(TINY_CONFIG)) + "\n", encoding="utf-8")
    return tmp_path


def _need(tool: str) -> str:
    require_tools(tool)
    return shutil.which(tool)


@pytest.mark.parametrize("time_bits", [64, 32])
def test_the_engine_keeps_its_promises(tmp_path, time_bits):
    gcc = _need("gcc")
    program = tmp_path / "engine_test"
    built = subprocess.run([gcc, *STRICT_C, *SANITIZE, f"-DTINY_TIME_BITS={time_bits}", "-I", str(RUNTIME),
                            "-I", str(_config_dir(tmp_path)),
                            "-o", str(program), str(TEST)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    run = subprocess.run([str(program)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0 and run.stdout == "ok\n", run.stdout + run.stderr


@pytest.mark.parametrize("compiler, flags", [
    ("gcc", ["-O2", "-DPNC_TRACE=0", "-DPNC_CALLBACKS=0"]),
    ("gcc", ["-O2", "-DTINY_TIME_BITS=32"]),
    ("gcc", ["-O2", "-DTINY_TIME_BITS=32", "-DPNC_TRACE=0"]),
    *((t.compiler, list(t.flags)) for t in TARGETS),
])
def test_the_engine_compiles_strictly_everywhere(tmp_path, compiler, flags):
    """Every target, and with the options off: the engine alone, no warnings."""
    cc = _need(compiler)
    source = tmp_path / "engine_only.c"
    # the test's model without its main(): the engine and the model's tables only
    text = TEST.read_text(encoding="utf-8")
    source.write_text(text[:text.index("/* ---- the checks ---- */")].replace("#include <stdio.h>\n", "")
                      .replace("#include <string.h>\n", ""), encoding="utf-8")
    built = subprocess.run([cc, *STRICT_C, *flags, "-I", str(RUNTIME), "-I", str(_config_dir(tmp_path)), "-c",
                            "-o", str(tmp_path / "engine.o"), str(source)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr


def _names(text: str) -> set[str]:
    """The PNC_ names (and the PNC(...) prefix) a C text uses, comments left out."""
    code = re.sub(r"/\*.*?\*/|//[^\n]*", " ", text, flags=re.S)
    return set(re.findall(r"\bPNC_[A-Z0-9_]+", code)) | ({"PNC"} if re.search(r"\bPNC\(", code) else set())


def _engine_text() -> str:
    return "".join((RUNTIME / name).read_text(encoding="utf-8") for name in ("pnc_engine.h", "pnc_engine.c"))


def test_the_engine_reads_only_declared_names_and_every_declared_one():
    text = _engine_text()
    own = set(re.findall(r"#\s*define\s+(PNC_[A-Z0-9_]+)", text))  # the engine's own constants and defaults
    declared = {m.name for m in ENGINE_MACROS}
    read = _names(text)
    assert sorted(read - own - declared) == []  # read, but nobody declares it
    assert sorted(declared - read) == []        # declared, but the engine never reads it
    assert {m.name for m in OPTIONS} <= own     # the user's switches have their defaults in the engine


def test_the_header_defines_what_is_declared_and_its_own_macros_are_read():
    template = (TEMPLATES / "controller.h.j2").read_text(encoding="utf-8")
    written = set(re.findall(r"#define\s+(PNC\w*)", template))
    assert written == {"PNC"} | {m.name for m in OPTIONS}  # every other define comes from the declaration
    generated_code = template + (HERE.parent / "pnc" / "backends" / "c_logic.py").read_text(encoding="utf-8")
    for macro in HEADER_MACROS:
        assert re.search(rf"\b{macro.name}", re.sub(r"#(define|undef) PNC\w*", "", generated_code)), macro.name


def test_the_test_model_configures_every_macro_the_engine_needs():
    unconditional = {m.name for m in ENGINE_MACROS if not m.when}
    assert sorted(unconditional - set(TINY_CONFIG)) == []
    with pytest.raises(KeyError, match="PNC_CLOCK_STEP is not declared"):
        define_lines({"PNC_CLOCK_STEP": "0"})


#: the trace program's tables for the test model (pnc/runtime/pnc_trace.h): pCmd holds Cmd tokens
#: (axis an enum of x, y, z; degrees a fixed number in [-180, 180]), the other places plain tokens
TINY_TRACE_TABLES = r"""
#define PNC_TP_PLACES 4
#define PNC_TP_PRECISION 3
#define PNC_TP_TYPED 1
#define PNC_TP_GPENSIM 0
#include "pnc_trace.h"
#define PNC_TP_MAX_FIELDS 2
union pnc_tp_token { tiny_Cmd r0; };
static const int pnc_tp_record_of[] = { -1, -1, -1, 0 };
static const char *const pnc_tp_enum_members[] = { "x", "y", "z", "" };
static const int pnc_tp_enum_first[] = { 0 };
static const struct pnc_tp_field pnc_tp_fields[] = {
    { "axis", (uint16_t)offsetof(tiny_Cmd, axis), (uint8_t)sizeof(((tiny_Cmd *)0)->axis),
      PNC_TP_ENUM, 0, 0, 0, 3, INT64_C(0), INT64_C(2) },
    { "degrees", (uint16_t)offsetof(tiny_Cmd, degrees), (uint8_t)sizeof(((tiny_Cmd *)0)->degrees),
      PNC_TP_NUMBER, 3, 1, -1, 0, INT64_C(-180000), INT64_C(180000) },
};
static const struct pnc_tp_record pnc_tp_records[] = { { 0, 2 } };
#include "pnc_trace.c"
"""


@pytest.fixture(scope="module")
def trace_program(tmp_path_factory) -> Path:
    """The trace runtime (pnc/runtime/pnc_trace.c) on the test model, built with the strict flags and sanitizers."""
    gcc = _need("gcc")
    tmp_path = tmp_path_factory.mktemp("trace")
    text = TEST.read_text(encoding="utf-8")
    source = tmp_path / "trace_test.c"
    source.write_text(text[:text.index("/* ---- the checks ---- */")] + TINY_TRACE_TABLES, encoding="utf-8")
    program = tmp_path / "trace_test"
    built = subprocess.run([gcc, *STRICT_C, *SANITIZE, "-I", str(RUNTIME), "-I", str(_config_dir(tmp_path)),
                            "-o", str(program), str(source)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    return program


def test_the_trace_runtime_reads_typed_and_plain_tokens_on_its_own(tmp_path, trace_program):
    program = trace_program
    (tmp_path / "cmds.csv").write_text("# three commands\ndegrees, axis\n90.5, Y\n-180, x\n\n1, z\n", encoding="utf-8")
    (tmp_path / "go.csv").write_text("time,count\n1.5,1\n", encoding="utf-8")
    run = subprocess.run([str(program), "3", "pCmd", "cmds.csv", "pGo", "go.csv"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    # pCmd's pool holds two tokens: the third is refused, and the run goes on
    assert run.stderr == ("warning: pCmd was full: 1 of the 3 tokens pushed into it refused (the first is token 3): "
                          "the run goes on without them\n")
    assert "tWait" in run.stdout  # pGo's token arrived at 1.5, after the clock's 1.25


@pytest.mark.parametrize("rows, message", [
    ("axis,degrees\nw,1\n", "cmds.csv:2: unknown value: 'w'"),
    ("axis,degrees\nx,180.001\n", "cmds.csv:2: outside the field's range: '180.001'"),
    ("axis,degrees\nx,1.0001\n", "cmds.csv:2: bad number: '1.0001'"),
    ("axis\nx\n", "cmds.csv:1: missing column: ''"),
    ("axis,degrees\nx\n", "cmds.csv:2: wrong number of cells: 'x'"),
])
def test_the_trace_runtime_stops_at_a_bad_cell_with_its_line(tmp_path, trace_program, rows, message):
    program = trace_program
    (tmp_path / "cmds.csv").write_text(rows, encoding="utf-8")
    run = subprocess.run([str(program), "3", "pCmd", "cmds.csv"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=60)
    assert (run.returncode, run.stderr.strip()) == (2, message)
