"""The printer round-trips models, and `pnc convert` writes .pn and PNML."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pnc.errors import NO_SPAN, Span
from pnc.frontend.load import load, load_text
from pnc.backends.printer import element, fixed_text, print_model

REPO = Path(__file__).resolve().parent.parent
FIXTURES = REPO / "tests" / "fixtures" / "gpensim"


def without_spans(value):
    if isinstance(value, Span):
        return NO_SPAN
    if isinstance(value, tuple):
        return tuple(without_spans(v) for v in value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return dataclasses.replace(value, **{f.name: without_spans(getattr(value, f.name))
                                             for f in dataclasses.fields(value)})
    return value


def assert_round_trip(model):
    printed = print_model(model)
    again = load_text(printed, "printed.pn").model
    assert dataclasses.replace(without_spans(again), sources=()) == \
        dataclasses.replace(without_spans(model), sources=())
    assert print_model(again) == printed  # canonical: printing is a fixed point


@pytest.mark.parametrize("path", [
    REPO / "models" / "humanoid", FIXTURES / "hn_seed" / "HNa_pdf.m", FIXTURES / "factory",
], ids=lambda p: p.name)
def test_round_trip_of_real_models(path):
    if not path.exists():
        pytest.fail(f"{path} is missing")
    assert_round_trip(load(path).model)


LOGIC = """
precision 2;
enum Axis { alpha, beta }
token Command { axis: Axis; degrees: fixed; n: int; ok: bool; }
const DELTA: fixed = 0.5;
var angle: fixed = 0 in -70 .. 70.5;
module m {
    places pQ: Command[4], 'p-out';
    transitions 'tmodule';
    arcs { pQ -> 'tmodule' -> 'p-out' * 3; 'p-out' -o 'tmodule' * 2; }
    ports in pQ, out 'p-out';
    var count: int = 0;
    logic 'tmodule' {
        select cmd from pQ where cmd.axis == alpha and not cmd.ok;
        guard (if now > 1.5 then tokens('p-out') else 0) < 3;
        on start { angle = max(angle, cmd.degrees) mod 7; count = -count; }
        firing_time = cmd.degrees / cmd.n - DELTA;
        on complete { if count > 2 { warn "say \\"hi\\""; } else { if count < 0 { fail "no"; } } }
    }
}
var late: bool = true;
dynamics { m0 = { pQ: [Command{axis: beta, degrees: -2.5, n: 2, ok: false}] }; ft = { allothers: 0.01 }; }
"""


def test_round_trip_of_every_construct():
    assert_round_trip(load_text(LOGIC, "logic.pn").model)


NAMES = st.from_regex(r"[a-z][a-zA-Z0-9_+\-]{0,6}", fullmatch=True)


@settings(max_examples=60, deadline=None)
@given(st.lists(NAMES, min_size=2, max_size=8, unique=True), st.data())
def test_round_trip_of_random_nets(names, data):
    places, transitions = names[: len(names) // 2], names[len(names) // 2:]
    arcs, inhibitor_weights = [], {}
    for _ in range(data.draw(st.integers(0, 6))):
        p, t = data.draw(st.sampled_from(places)), data.draw(st.sampled_from(transitions))
        w = data.draw(st.integers(1, 4))
        inhibitor_w = inhibitor_weights.setdefault((p, t), w)  # a repeated inhibitor must repeat its weight
        arcs.append(data.draw(st.sampled_from([f"{element(p)} -> {element(t)} * {w};",
                                               f"{element(t)} -> {element(p)} * {w};",
                                               f"{element(p)} -o {element(t)} * {inhibitor_w};"])))
    text = (f"module m {{ places {', '.join(map(element, places))}; "
            f"transitions {', '.join(map(element, transitions))}; arcs {{ {' '.join(arcs)} }} }}\n"
            f"dynamics {{ m0 = {{ {element(places[0])}: {data.draw(st.integers(0, 9))} }}; }}")
    assert_round_trip(load_text(text, "random.pn").model)


def test_fixed_text_and_quoting():
    assert [fixed_text(v, 3) for v in (0, 250, -70000, -5)] == ["0.000", "0.250", "-70.000", "-0.005"]
    assert fixed_text(7, 0) == "7"
    assert [element(n) for n in ("pA", "pHNa+", "in", "1p")] == ["pA", "'pHNa+'", "'in'", "'1p'"]


def cli(*args):
    return subprocess.run([sys.executable, "-m", "pnc.cli", *args], capture_output=True, text=True, cwd=REPO)


def test_convert_def_to_stdout_and_to_a_folder(tmp_path):
    run = cli("convert", str(FIXTURES / "hn_seed" / "HNa_pdf.m"))
    assert run.returncode == 0
    assert "module HNa \"Head & Neck, Alpha angle on the X-axis\" {" in run.stdout
    assert "'pHNa+' -> 'tHNa+';" in run.stdout
    assert "missing '...' continuation" in run.stderr
    run = cli("convert", str(FIXTURES / "hn_seed" / "HNa_pdf.m"), "-o", str(tmp_path) + "/")
    assert run.returncode == 0 and (tmp_path / "HNa.pn").exists()
    assert cli("check", str(tmp_path / "HNa.pn")).returncode == 0


def test_convert_to_pnml_and_back(tmp_path):
    out = tmp_path / "factory.pnml"
    run = cli("convert", str(FIXTURES / "factory"), "--to", "pnml", "-o", str(out))
    assert run.returncode == 0, run.stderr
    assert "<pnml" in out.read_text()
    back = cli("convert", str(out))
    assert back.returncode == 0, back.stderr
    assert "tProduce" in back.stdout


def test_convert_bad_input_writes_nothing(tmp_path):
    bad = tmp_path / "bad.pn"
    bad.write_text("module m { places p; transitions t; arcs { p -> q; } }")
    out = tmp_path / "out.pn"
    run = cli("convert", str(bad), "-o", str(out))
    assert run.returncode == 2 and not out.exists()
    assert "Traceback" not in run.stderr and "unknown place or transition 'q'" in run.stderr


def test_convert_to_pnml_says_what_it_drops(tmp_path):
    out = tmp_path / "conveyor.pnml"
    run = cli("convert", "models/examples/conveyor.pn", "--to", "pnml", "-o", str(out))
    assert run.returncode == 0, run.stderr
    assert ("warning: PNML holds the P/T net and its initial marking only; dropped: the 2 modules (the net is "
            "flat); 4 logic blocks") in run.stderr
    assert "firing times (ft); stop_at" in run.stderr
    again = cli("convert", str(out), "--to", "pnml", "-o", str(tmp_path / "again.pnml"))
    assert again.returncode == 0 and "warning" not in again.stderr  # a plain net loses nothing


def test_convert_into_an_unwritable_place_is_a_located_error(tmp_path):
    target = tmp_path / "no" / "such" / "dir" / "x.pnml"
    (tmp_path / "no").write_text("a file, not a directory")
    run = cli("convert", "models/examples/mutex.pn", "--to", "pnml", "-o", str(target))
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert f"{target}: error: cannot write '{target}'" in run.stderr


def test_what_convert_writes_is_in_the_canonical_layout(tmp_path):
    """`pnc convert X -o x.pn` then `pnc fmt --check x.pn` passes (issue 21)."""
    out = tmp_path / "bottling.pn"
    assert cli("convert", str(REPO / "models/examples/gpensim_bottling"), "-o", str(out)).returncode == 0
    assert cli("fmt", "--check", str(out)).returncode == 0
    assert "logic tFeed { guard (line == LineValue.running); }" in out.read_text(encoding="utf-8")
