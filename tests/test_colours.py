"""Colour sets and output tokens (docs/language.md "Run-time logic"): a token
type with bool fields is a set of colours; `output o;` is the token a
transition puts out, made at its start from the OR of the colours it takes
(its value fields, ints and enums, start at zero).

The reference simulator (the oracle), the Python runtime, the generated
Python and the generated C agree on seeded random coloured nets.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from pnc.errors import PncError
from pnc.backends.printer import print_model
from pnc.frontend.load import load_text
from pnc.pipeline import render_files
from randomnets import batch_driver, compile_c, have_gcc, load_python_controller, python_trace, reference_trace, \
    run_program, runtime_trace

COLOURS = ("red", "green", "blue")


def _model(text: str):
    return load_text(text, "colours.pn").model


def random_coloured_model(seed: int) -> str:
    """A small net over one colour set: weights up to 2 on typed places, output tokens whose
    colours are set from tokens(), other colours and constants, selects and peeks on colours."""
    r = random.Random(seed)
    places = [f"p{i}" for i in range(r.randint(3, 5))]
    lines = ["precision 1;", "enum K { k0, k1, k2 }",
             f"token C {{ {' '.join(f'{c}: bool;' for c in COLOURS)} n: int; k: K; }}", "module m {",
             f"    places pSrc, {', '.join(p + ': C' for p in places)};"]
    transitions, arcs, logic = [], [], []
    for k in range(r.randint(3, 6)):
        t = f"t{k}"
        transitions.append(t)
        sources = ["pSrc"] if k == 0 else r.sample(["pSrc"] + places, r.randint(1, 2))
        targets = r.sample(places, r.randint(1, 2))
        arcs += [f"{p} -> {t}{' * 2' if r.random() < 0.3 else ''};" for p in sources]
        arcs += [f"{t} -> {p}{' * 2' if r.random() < 0.2 else ''};" for p in targets]
        items = []
        typed = [p for p in sources if p != "pSrc"]
        if typed and r.random() < 0.5:
            colour = r.choice(COLOURS)
            verb = "peek" if r.random() < 0.4 else "select"   # peek: the token guards, the arc takes its own
            value = r.choice(["", " and x.n < 2", " or x.k == k1"])   # value fields: GPenSIM's colours as data
            items.append(f"{verb} x from {typed[0]} where ({'not ' if r.random() < 0.5 else ''}x.{colour}{value});")
        items.append("output o;")
        sets = []
        if any(i.startswith(("select", "peek")) for i in items) and r.random() < 0.6:
            sets.append(r.choice(["o.n = x.n + 1;", "o.k = x.k;", "o.n = x.n * 2 - 1; o.k = k2;"]))
        elif r.random() < 0.4:
            sets.append(r.choice(["o.n = tokens(pSrc);", "o.k = k1;", "o.n = o.n + 3;"]))
        for colour in r.sample(COLOURS, r.randint(0, 2)):
            value = r.choice(["true", "false", f"tokens({r.choice(places)}) > 1", f"not o.{r.choice(COLOURS)}",
                              f"o.{r.choice(COLOURS)} or now > 3"])
            sets.append(f"o.{colour} = {value};")
        if sets:
            items.append("on start { " + " ".join(sets) + " }")
        logic.append(f"logic {t} {{ {' '.join(items)} }}")
    lines += [f"    transitions {', '.join(transitions)};", "    arcs { " + " ".join(arcs) + " }", "}"]
    lines += logic
    times = ", ".join(f"{t}: {r.choice(['0.5', '1', '1.5', '2'])}" for t in transitions)
    def token():
        return "C{" + ", ".join(f"{c}: {r.choice(['true', 'false'])}" for c in COLOURS) + \
            f", n: {r.randint(0, 2)}, k: {r.choice(['k0', 'k1', 'k2'])}}}"
    marked = ", ".join(f"{p}: [{', '.join(token() for _ in range(r.randint(1, 3)))}]" for p in places[:2])
    lines.append(f"dynamics {{ m0 = {{ pSrc: {r.randint(2, 6)}, {marked} }}; ft = {{ {times} }}; stop_at = 12; }}")
    return "\n".join(lines) + "\n"


SEEDS = range(40)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_runtime_makes_the_oracles_colours(seed):
    model = _model(random_coloured_model(seed))
    assert runtime_trace(model) == reference_trace(model)


def test_colours_decide_the_run():
    """The union matters: a select on a colour fires only on merged tokens."""
    model = _model("""
token C { red: bool; blue: bool; }
module m {
    places pIn, pA: C, pB: C, pMix: C, pBoth, pOne;
    transitions tRed, tBlue, tMix, tBoth, tOne;
    arcs { pIn -> tRed -> pA; pIn -> tBlue -> pB; pA -> tMix; pB -> tMix -> pMix;
           pMix -> tBoth -> pBoth; pMix -> tOne -> pOne; }
}
logic tRed { output c; on start { c.red = true; } }
logic tBlue { output c; on start { c.blue = true; } }
logic tMix { output c; }
logic tBoth { select x from pMix where x.red and x.blue; }
logic tOne { select x from pMix where x.red != x.blue; }
dynamics { m0 = { pIn: 4 }; ft = { allothers: 1 }; }
""")
    trace = reference_trace(model)
    assert "marking pBoth=2" in trace and "tOne" not in trace
    assert runtime_trace(model) == trace


def test_a_peek_guards_and_the_arc_takes_its_own_token():
    """`peek`: the token found only guards the start; the arc takes the head (pnc's rules) or the
    newest token (GPenSIM's, here the blue one), whose colour then reaches pOut."""
    text = """
token C { red: bool; blue: bool; }
module m {
    places pQ: C, pOut: C, pRed, pBlue;
    transitions tTake, tRed, tBlue;
    arcs { pQ -> tTake -> pOut; pOut -> tRed -> pRed; pOut -> tBlue -> pBlue; }
}
logic tTake { peek x from pQ where x.red; output o; }
logic tRed { select x from pOut where x.red; }
logic tBlue { select x from pOut where x.blue; }
dynamics { m0 = { pQ: [C{red: true, blue: false}, C{red: false, blue: true}] };
           ft = { allothers: 1 }; stop_at = 1.5; SEMANTICS }
"""
    pnc_rules = _model(text.replace("SEMANTICS", ""))
    gpensim = _model(text.replace("SEMANTICS", "semantics = gpensim;"))
    assert "peek x from pQ where x.red;" in print_model(pnc_rules)
    selecting = _model(text.replace("SEMANTICS", "semantics = gpensim;").replace("peek x", "select x"))
    for model, first in ((pnc_rules, "tRed"), (gpensim, "tBlue"), (selecting, "tRed")):
        trace = reference_trace(model)
        assert f"1.000 start {first}" in trace and runtime_trace(model) == trace, trace


def test_generated_python_and_c_make_the_same_colours(tmp_path: Path):
    seeds = list(SEEDS)[:6]
    bases = []
    for seed in seeds:
        model = _model(random_coloured_model(seed))
        base = f"colours{seed}"
        bases.append(base)
        for name, text in render_files(model, base).items():
            (tmp_path / name).write_text(text, encoding="utf-8")
        until = model.dynamics.stop_at
        assert python_trace(load_python_controller(tmp_path / f"{base}.py"), until) == runtime_trace(model)
    if not have_gcc():
        pytest.skip("no gcc")
    (tmp_path / "driver.c").write_text(batch_driver(bases), encoding="utf-8")
    compile_c([tmp_path / "driver.c"], tmp_path / "driver", ["-I", str(tmp_path)])
    for k, seed in enumerate(seeds):
        model = _model(random_coloured_model(seed))
        assert run_program([str(tmp_path / "driver"), str(k), str(model.dynamics.stop_at)]) == runtime_trace(model)


@pytest.mark.parametrize("logic, message", [
    ("logic t { output o; }", "one token type"),
    ("logic u { output o; }", "needs a colour set"),
    ("logic v { output o; on complete { o.red = true; } }", "the output token is made at the start"),
    ("logic v { select x from pC; output o; on start { x.red = true; } }", "selected tokens are read-only"),
    ("logic v { output o; guard o.red; }", "unknown"),
    ("logic v { output o; on start { o.red = 3; } }", "bool"),
])
def test_output_token_mistakes(logic, message):
    text = """
token C { red: bool; }
token N { n: int; }
module m { places p, pC: C, pN: N; transitions t, u, v;
           arcs { p -> t -> p; pN -> u -> pN; pC -> v -> pC; } }
""" + logic
    with pytest.raises(PncError) as problem:
        _model(text)
    assert message in str(problem.value)


def test_the_printer_writes_output_tokens():
    from pnc.backends.printer import print_model

    model = _model(random_coloured_model(3))
    again = _model(print_model(model))
    assert reference_trace(again) == reference_trace(model)


def test_more_output_tokens_than_a_byte_counts(tmp_path):
    """300 transitions with an output token: their slots are numbered past 255 in C.  (Not 300 typed
    places: the C tables of queues hold up to 255 of them, issue 8.)"""
    n = 300
    text = "token C { red: bool; }\nmodule m { places pIn, pOut: C[400]; transitions " + \
        ", ".join(f"t{i}" for i in range(n)) + "; arcs { " + " ".join(f"pIn -> t{i} -> pOut;" for i in range(n)) + \
        " } }\n" + \
        "\n".join(f"logic t{i} {{ output o; on start {{ o.red = now > {i % 3}; }} }}" for i in range(n)) + \
        "\ndynamics { m0 = { pIn: 400 }; ft = { allothers: 1 }; stop_at = 3; }\n"
    model = _model(text)
    header = render_files(model, "many")["many.h"]
    assert "static const uint16_t many_output_cell[300]" in header
    for name, body in render_files(model, "many").items():
        (tmp_path / name).write_text(body, encoding="utf-8")
    assert python_trace(load_python_controller(tmp_path / "many.py"), 3000) == runtime_trace(model) \
        == reference_trace(model)
    if have_gcc():
        compile_c([tmp_path / "many_trace.c"], tmp_path / "many_trace")
        assert run_program([str(tmp_path / "many_trace"), "3"]) == runtime_trace(model)
