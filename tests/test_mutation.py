"""Property: whatever is done to a valid model file, `pnc check` either
accepts it (exit 0) or reports a located error (exit 2, `file:line:col:
error:`), and never shows a traceback."""

from __future__ import annotations

import io
import re
import tempfile
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pnc.cli import main

SEEDS = [
    """# producer / consumer
module producer "Produce items" {
    places pIdle, pBuffer;
    transitions tProduce;
    arcs { pIdle -> tProduce -> pIdle; tProduce -> pBuffer * 2; }
    ports out pBuffer;
}
module consumer {
    places pBuffer, 'p-Done+';
    transitions 'tConsume';
    arcs { 'pBuffer', 'tConsume', 2,  'tConsume', 'p-Done+', 1; }
    inhibitors { 'p-Done+' -o tProduce * 5; }
    ports in pBuffer;
}
model factory { modules producer, consumer; }
dynamics { m0 = { pIdle: 1 }; ft = { tProduce: 1.5, allothers: 0.25 }; ip = { tConsume: 2 }; stop_at = 100; }
""",
    """precision 2;
enum Axis { alpha, beta }
token Command { axis: Axis; degrees: fixed; n: int; }
const DELTA: fixed = 0.5;
var angle: fixed = 0 in -70 .. 70.5;
var count: int = 0;
module m { places pQ: Command[4], pDone; transitions t; arcs { pQ -> t -> pDone; } }
logic t {
    select cmd from pQ where cmd.axis == alpha and cmd.n > 0;
    guard now >= 1 and tokens(pDone) < 3;
    on start { angle = clamp(angle + cmd.degrees, -70, 70); count = count + 1; }
    firing_time = cmd.degrees / cmd.n - DELTA;
    on complete { if count > 2 { warn "many"; } else { count = 0; } }
}
dynamics { m0 = { pQ: [Command{axis: Axis.alpha, degrees: 5, n: 2}] }; }
""",
    """module Axis(L, A, LO, HI) "{L} {A}" {
    places 'p{L}{A}', 'p{L}{A}+';
    transitions 't{L}{A}+';
    arcs { 'p{L}{A}' -> 't{L}{A}+' -> 'p{L}{A}+'; }
    var {L}.{A}: fixed = 0 in LO .. HI;
    logic 't{L}{A}+' { on complete { {L}.{A} = min({L}.{A} + 0.5, HI); } }
}
module HNa = Axis(HN, alpha, -70, 70);
module HNb = Axis(HN, beta, -40, 30.5);
dynamics { m0 = { pHNalpha: 1 }; }
""",
]

ALPHABET = st.sampled_from(list("{}()[];:,.'\"-+*/<>=#%o \n\tpt01_aZ") + ["->", "-o", "..", "module", "logic"])


@st.composite
def mutated(draw):
    text = draw(st.sampled_from(SEEDS))
    for _ in range(draw(st.integers(1, 3))):
        text = draw(_one_mutation(text))
    return text


def _one_mutation(text: str):
    n = len(text)
    position = st.integers(0, max(0, n - 1))
    names = sorted(set(re.findall(r"[A-Za-z_][A-Za-z0-9_]*", text))) or ["x"]
    return st.one_of(
        position.map(lambda i: text[:i] + text[i + 1:]),                                       # delete
        st.tuples(position, ALPHABET).map(lambda a: text[:a[0]] + a[1] + text[a[0]:]),          # insert
        position.map(lambda i: text[:i] + text[i + 1:i + 2] + text[i:i + 1] + text[i + 2:]),   # swap
        position.map(lambda i: text[:i]),                                                       # truncate
        st.tuples(st.sampled_from(names), st.sampled_from(list("xq_1"))).map(                   # misspell
            lambda a: re.sub(rf"\b{a[0]}\b", a[0][:-1] + a[1], text, count=1)),
    )


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_check_accepts_or_reports_a_located_error(text):
    path, status, err = _check(text, "mutant.pn")
    assert status in (0, 2)
    assert "Traceback" not in err
    if status == 2:
        assert re.search(rf"^{re.escape(str(path))}:\d+:\d+: error: ", err, re.M), err


def _check(text: str, name: str) -> tuple[Path, int, str]:
    """`pnc check` on `text` saved as `name`: (the path it had, exit status, stderr)."""
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / name
        path.write_text(text, encoding="utf-8")
        err = io.StringIO()
        with redirect_stderr(err), redirect_stdout(io.StringIO()):
            status = main(["check", str(path)])
    return path, status, err.getvalue()


def test_seeds_are_valid():
    for seed in SEEDS:
        _, status, err = _check(seed, "seed.pn")
        assert status == 0, err


GPENSIM_SEED = (Path(__file__).parent / "fixtures" / "gpensim" / "hn_seed" / "HNa_pdf.m").read_text(encoding="utf-8")


@st.composite
def mutated_def(draw):
    text = GPENSIM_SEED
    for _ in range(draw(st.integers(1, 3))):
        text = draw(_one_mutation(text))
    return text


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated_def())
def test_gpensim_import_accepts_or_reports_a_located_error(text):
    path, status, err = _check(text, "HNa_pdf.m")
    assert status in (0, 2)
    assert "Traceback" not in err
    if status == 2:
        assert re.search(rf"^{re.escape(str(path))}(:\d+:\d+)?: error: ", err, re.M), err
