"""pnc compile: deterministic, injection-proof, atomic, strict C99, and usable as an API."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.backends.targets import TARGETS, target
from pnc.cli import main
from pnc.pipeline import render_files
from pnc.frontend.load import load_text
from randomnets import (STRICT_C, compile_c, have_gcc, load_python_controller, python_trace, reference_trace,
                        run_program)
from tools import require, require_tools

REPO = Path(__file__).resolve().parent.parent

HOSTILE = """
token Cmd { n: int; }
var total: int = 0;
module '__init__' {
    places 'pHNa+', 'x*/y', 'int', 'while', '"; DROP', 'p x', 'q??/': Cmd, 'r*/': Cmd;
    transitions 'tHNa+', 't*/', 'main', 'self', 'state', 'init';
    arcs { 'pHNa+' -> 'tHNa+' -> 'x*/y' -> 't*/' -> 'int' -> 'main' -> 'while' -> 'self' -> '"; DROP';
           'q??/' -> 'state' -> 'r*/' -> 'init'; 'init' -> 'p x'; }
    ports in 'q??/';
}
logic 'state' { select c from 'q??/'; on complete { total = total + c.n; } }
logic 'init' { select c from 'r*/'; on start { warn "*/ ??/ \\" \\\\ done"; } }
model 'x*/y' { modules '__init__'; }
dynamics { m0 = { 'pHNa+': 2, 'q??/': [Cmd{n: 3}, Cmd{n: 4}] }; ft = { allothers: 0.5 }; stop_at = 10; }
"""


def _need_gcc():
    require("gcc", have_gcc())


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    directory = tmp_path_factory.mktemp("hostile")
    source = directory / "hostile.pn"
    source.write_text(HOSTILE, encoding="utf-8")
    out = directory / "out"
    assert main(["compile", str(source), "-o", str(out)]) == 0
    return load_text(HOSTILE, str(source)).model, out


def test_compile_writes_the_three_files_named_after_the_model(hostile):
    _, out = hostile
    assert sorted(p.name for p in out.iterdir()) == ["x_star_slash_y.h", "x_star_slash_y.py", "x_star_slash_y_trace.c"]


def test_hostile_names_compile_strictly_and_behave(hostile):
    _need_gcc()
    model, out = hostile
    expected = reference_trace(model)
    assert "warn init */ ??/" in expected and "total=7" in expected
    assert python_trace(load_python_controller(out / "x_star_slash_y.py"), model.dynamics.stop_at) == expected
    program = out / "trace"
    compile_c([out / "x_star_slash_y_trace.c"], program)
    assert run_program([str(program), "10"]) == expected
    python = subprocess.run([sys.executable, str(out / "x_star_slash_y.py"), "--until", "10"], capture_output=True,
                            text=True, check=True)
    assert python.stdout == expected


def test_header_uses_only_stdint_and_stdbool_and_no_heap(hostile):
    _, out = hostile
    header = (out / "x_star_slash_y.h").read_text(encoding="utf-8")
    code = re.sub(r"/\*.*?\*/", "", header, flags=re.S)
    # and, on an AVR only, avr-libc's header for the tables in flash
    assert re.findall(r"#include\s*<([^>]+)>", code) == ["stdbool.h", "stdint.h", "avr/pgmspace.h"]
    assert re.search(r"#if defined\(__AVR__\)\n#include <avr/pgmspace.h>", code)
    for banned in ("malloc", "calloc", "realloc", "free(", "printf", "stdio", "FILE", "float", "double"):
        assert banned not in code, banned


def test_header_names_sources_hashes_and_version_without_timestamps(hostile):
    model, out = hostile
    header = (out / "x_star_slash_y.h").read_text(encoding="utf-8")
    python = (out / "x_star_slash_y.py").read_text(encoding="utf-8")
    for text in (header, python):
        assert "pnc 0.1.0" in text
        assert all(s.sha256 in text for s in model.sources) and model.sources
        assert not re.search(r"20\d\d-\d\d-\d\d|\d\d:\d\d:\d\d", text)


def test_each_table_row_names_its_element_and_line(hostile):
    _, out = hostile
    header = (out / "x_star_slash_y.h").read_text(encoding="utf-8")
    assert re.search(r"    \d+, /\* \d+ tHNa\+ \(line \d+\) \*/", header)  # the transition's arcs
    assert "* /" in header  # the `*/` in names was defused inside comments


def _compile_in_subprocess(source: Path, out: Path, seed: str) -> dict[str, bytes]:
    env = dict(os.environ, PYTHONHASHSEED=seed)
    subprocess.run([sys.executable, "-m", "pnc.cli", "compile", str(source), "-o", str(out)], env=env, check=True,
                   capture_output=True)
    return {p.name: p.read_bytes() for p in sorted(out.iterdir())}


@pytest.mark.parametrize("which", ["hostile", "humanoid"])
def test_output_is_deterministic_across_hash_seeds(tmp_path, which):
    if which == "hostile":
        source = tmp_path / "hostile.pn"
        source.write_text(HOSTILE, encoding="utf-8")
    else:
        source = REPO / "models" / "humanoid"
        if not source.is_dir():
            pytest.skip("models/humanoid not there yet")
    first = _compile_in_subprocess(source, tmp_path / "a", "1")
    second = _compile_in_subprocess(source, tmp_path / "b", "2")
    assert first == second and len(first) == 3


def test_a_failing_compile_leaves_previous_files_untouched(tmp_path, monkeypatch, capsys):
    source = tmp_path / "m.pn"
    source.write_text(HOSTILE, encoding="utf-8")
    out = tmp_path / "out"
    assert main(["compile", str(source), "-o", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    import pnc.backends.c

    def broken(*_args, **_kwargs):
        from pnc.errors import error
        raise error("simulated failure while rendering the C trace program")

    monkeypatch.setattr(pnc.backends.c, "render_trace_program", broken)
    source.write_text(HOSTILE.replace("stop_at = 10", "stop_at = 20"), encoding="utf-8")
    assert main(["compile", str(source), "-o", str(out)]) == 2
    assert "simulated failure" in capsys.readouterr().err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_a_model_error_is_reported_not_raised(tmp_path, capsys):
    source = tmp_path / "bad.pn"
    source.write_text("module m { places p; transitions t; arcs { p -> tt; } }\n", encoding="utf-8")
    assert main(["compile", str(source), "-o", str(tmp_path / "out")]) == 2
    assert "error" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


API_MODEL = """
enum Axis { alpha, beta }
token Cmd { axis: Axis; degrees: fixed; }
var angle: fixed = 0 in -90 .. 90;
var moves: int = 0;
module m {
    places pCmd: Cmd[4], pDone;
    transitions tMove;
    arcs { pCmd -> tMove -> pDone; }
    ports in pCmd;
}
logic tMove { select c from pCmd where c.axis == beta; on complete { angle = angle + c.degrees; moves = moves + 1; } }
dynamics { ft = { tMove: 0.25 }; stop_at = 100; }
"""


def test_generated_python_is_an_importable_controller(tmp_path):
    model = load_text(API_MODEL).model
    (tmp_path / "api.py").write_text(render_files(model, "api")["api.py"], encoding="utf-8")
    module = load_python_controller(tmp_path / "api.py")
    c = module.CONTROLLER()
    completed = []
    c.on_complete("tMove", lambda controller: completed.append(controller.now))
    assert c.push("pCmd", {"axis": "beta", "degrees": "12.5"})
    assert c.push("pCmd", {"axis": "alpha", "degrees": 1})
    assert c.push("pCmd", {"axis": "beta", "degrees": -2})
    c.run_until(1)
    assert completed == [250, 500]
    assert str(c.variables()["angle"]) == "10.5" and c.variables()["moves"] == 2
    assert c.marking_dict() == {"pCmd": 1, "pDone": 2}
    lines = [e.line for e in c.events()]
    assert lines == ["0.000 start tMove", "0.250 complete tMove angle=12.500 moves=1", "0.250 start tMove",
                     "0.500 complete tMove angle=10.500 moves=2"]
    assert c.events() == []
    for _ in range(3):
        assert c.push("pCmd", {"axis": "alpha", "degrees": 0})
    assert not c.push("pCmd", {"axis": "alpha", "degrees": 0})  # capacity 4: refused, and the run goes on
    assert c.marking_dict()["pCmd"] == 4 and c.error is None


C_API_MAIN = r"""
#include <stdio.h>
#define API_IMPLEMENTATION
#include "api.h"

static int completions = 0;
static void on_move(void *ctx, api_state *s, int t) { (void)ctx; (void)s; completions += t == API_T_tMove; }
static void ignore(void *ctx, const char *text, uint32_t length) { (void)ctx; (void)text; (void)length; }

int main(void) {
    static api_state s;
    char text[32];
    api_Cmd beta = {API_Axis_beta, INT64_C(12500)};
    api_Cmd alpha = {API_Axis_alpha, INT64_C(1000)};
    int i, result = 0;
    api_init(&s);
    api_set_trace(&s, ignore, NULL);
    api_on_complete(&s, on_move, NULL);
    if (api_push_pCmd(&s, &beta) != API_OK || api_push_pCmd(&s, &alpha) != API_OK) return 1;
    if (api_run_until(&s, 1000) != API_OK) return 2;
    api_format_var(&s, API_V_angle, text, sizeof text);
    printf("%d %s %lld %u\n", completions, text, (long long)api_var(&s, API_V_moves), api_tokens(&s, API_P_pCmd));
    for (i = 0; i < 4; i++) result = api_push_pCmd(&s, &alpha);
    printf("%d %d\n", result == API_ERR_FULL && api_error(&s) == API_OK && api_room(&s, API_P_pCmd) == 0u,
           api_add_tokens(&s, API_P_pCmd, 1) == API_ERR_BAD_PLACE);
    return 0;
}
"""


def test_generated_c_api_pushes_runs_and_reads(tmp_path):
    _need_gcc()
    model = load_text(API_MODEL).model
    for name, content in render_files(model, "api").items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    (tmp_path / "main.c").write_text(C_API_MAIN, encoding="utf-8")
    compile_c([tmp_path / "main.c"], tmp_path / "main", ["-I", str(tmp_path)])
    assert run_program([str(tmp_path / "main")]).splitlines() == ["1 12.500 1 1", "1 1"]


def test_compile_reports_the_footprint_per_target(tmp_path, capsys):
    require_tools(*(t.compiler for t in TARGETS))
    source = tmp_path / "api.pn"
    source.write_text(API_MODEL, encoding="utf-8")
    assert main(["compile", str(source), "-o", str(tmp_path / "out")]) == 0
    report = capsys.readouterr().out
    for name in (t.name for t in TARGETS):
        line = next(line for line in report.splitlines() if line.startswith(name))
        sizes = [int(n) for n in re.findall(r"(?:flash|state) (\d+) B", line)]
        assert len(sizes) == 4 and all(0 < n < 16384 for n in sizes), line
        with_trace, lean = sizes[0], sizes[2]
        assert lean < with_trace  # the trace and the callback are left out


def test_headers_cross_compile_strictly_for_cortex_m(hostile, tmp_path):
    cortex = target("cortex-m3")
    require_tools(cortex.compiler)
    gcc = cortex.compiler
    _, out = hostile
    model = load_text(API_MODEL).model
    for name, content in render_files(model, "api").items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    for header, base in ((out / "x_star_slash_y.h", "x_star_slash_y"), (tmp_path / "api.h", "api")):
        unit = tmp_path / f"{base}_unit.c"
        unit.write_text(f'#define {base.upper()}_IMPLEMENTATION\n#include "{header}"\n{base}_state state;\n',
                        encoding="utf-8")
        built = subprocess.run([gcc, *cortex.flags, "-c", *STRICT_C,
                                str(unit), "-o", str(tmp_path / f"{base}.o")], capture_output=True, text=True)
        assert built.returncode == 0, built.stderr


def test_backslashes_and_quotes_in_names_cannot_break_the_python_module(tmp_path):
    from pnc.model import Arc, Dynamics, Model, Place, Transition

    model = Model(name='a\\N{x """ \\', modules=(), places=(Place('p\\N"""'),), transitions=(Transition("t'\\x"),),
                  arcs=(Arc('p\\N"""', "t'\\x"),), dynamics=Dynamics(m0=(('p\\N"""', 1),), stop_at=1000))
    files = render_files(model, "bs")
    (tmp_path / "bs.py").write_text(files["bs.py"], encoding="utf-8")
    module = load_python_controller(tmp_path / "bs.py")
    assert python_trace(module, 1000) == reference_trace(model)


def test_generated_python_waits_on_the_clock_cheaply(tmp_path, count_calls):
    model = load_text("""
        module m { places p, q; transitions t, u; arcs { p -> t; q -> u; } }
        logic t { guard now >= 400.125; }
        logic u { guard now == 3.5 or now > 1000; }
        dynamics { m0 = { p: 1, q: 1 }; ft = { t: 1, u: 1 }; stop_at = 500; }""").model
    (tmp_path / "w.py").write_text(render_files(model, "w")["w.py"], encoding="utf-8")
    module = load_python_controller(tmp_path / "w.py")
    instants = count_calls(module.Controller, "_next_instant")
    out = python_trace(module, 500_000)
    assert instants() <= 10  # the clock jumps to the next wake-up: 500 000 ticks are skipped, not polled
    assert out == reference_trace(model) and "400.125 start t" in out


def test_compile_name_option_sets_the_base_name(tmp_path, capsys):
    source = tmp_path / "api.pn"
    source.write_text(API_MODEL, encoding="utf-8")
    assert main(["compile", str(source), "-o", str(tmp_path / "out"), "--name", "my-robot"]) == 0
    printed = capsys.readouterr().out
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["my_minus_robot.h", "my_minus_robot.py",
                                                                  "my_minus_robot_trace.c"]
    assert "wrote " in printed and "my_minus_robot.h" in printed
    header = (tmp_path / "out" / "my_minus_robot.h").read_text(encoding="utf-8")
    assert "int my_minus_robot_push_pCmd(my_minus_robot_state *s, const my_minus_robot_Cmd *token);" in header


SETTLED_MODEL = """
var level: int = 1 in -3 .. 1;
var high: int = 0;
var low: int = 0;
var held: int = 0;
module m {
    places pGo, pDone;
    transitions tSet;
    arcs { pGo -> tSet -> pDone; }
}
logic tSet {
    on complete {
        high = max(4611686018427387904, level * 100);
        low = min(level, 2000000000);
        held = clamp(level * 100, -1000000000, 1000000000);
    }
}
dynamics { m0 = { pGo: 1 }; stop_at = 10; }
"""


def test_a_min_max_or_clamp_its_ranges_settle_compiles_strictly(tmp_path):
    """max(4611686018427387904, level * 100) with level in -3 .. 1: the operand is known, and the
    comparison `INT64_C(4611686018427387904) > (int64_t)t` gcc's -Wtype-limits rejects (found in a
    random model of tests/test_differential.py) is not written; the three executions agree."""
    require("gcc", have_gcc())
    model = load_text(SETTLED_MODEL).model
    for name, content in render_files(model, "settled").items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    header = (tmp_path / "settled.h").read_text(encoding="utf-8")
    assert "INT64_C(4611686018427387904) >" not in header
    compile_c([tmp_path / "settled_trace.c"], tmp_path / "trace")
    expected = reference_trace(model, until=10)
    assert run_program([str(tmp_path / "trace"), "10"]) == expected
    module = load_python_controller(tmp_path / "settled.py")
    assert python_trace(module, until=10) == expected
    assert "complete tSet high=4611686018427387904 low=1 held=100\n" in expected
