"""GPenSIM's run-time rules in every execution (issues 8 and 9).

The oracle is the reference simulator's GPenSIM loop (pnc.simulation.gpensim_loop),
which tests/test_gpensim_oracle.py holds to GPenSIM v10's own traces.  Here `pnc
simulate` (the Python runtime over the IR), the generated Python and the generated
C give its trace byte for byte: on every model with a GPenSIM trace, and on seeded
random nets under `semantics = gpensim` (clock steps given and GPenSIM's own,
with and without priorities, clocks that start late).  And the C engine's clock,
IEEE doubles in integer arithmetic, adds, divides and rounds as Python's floats do.
"""

from __future__ import annotations

import random
import struct
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from gpensim_oracle import models
from pnc.frontend.load import load, load_text
from pnc.pipeline import render_files
from randomnets import (batch_driver, compile_c, have_gcc, load_python_controller, python_trace, reference_trace,
                        run_program, runtime_trace, seeded_model, under_gpensim)
from randomnets import models as nets
from test_colours import random_coloured_model
from tools import require

ORACLE_MODELS = models()
SEEDS = range(24)
COLOUR_SEEDS = range(8)
PRIORITY_SEEDS = range(10)
IDS = [m.name for m in ORACLE_MODELS] + [f"seed{s}" for s in SEEDS] + [f"colours{s}" for s in COLOUR_SEEDS] + \
    [f"priorities{s}" for s in PRIORITY_SEEDS]


def random_priority_model(seed: int) -> str:
    """A random net under GPenSIM's rules whose priorities change at run time (GPenSIM's priorset):
    transitions that compete for shared places, each priority an int variable that `on start` and
    `on complete` set, raise and lower, from constants and from other priorities."""
    rng = random.Random(seed)
    n = rng.randint(3, 7)
    names = [f"t{rng.choice('xyzw')}{k}" for k in range(n)]   # names out of index order: GPenSIM sorts them
    shared = [f"pR{k}" for k in range(rng.randint(1, 3))]
    arcs, logic = [], []
    for k, t in enumerate(names):
        resource = rng.choice(shared)
        arcs += [f"pIn -> {t} -> pOut{k};", f"{resource} -> {t} -> {resource};"]
        blocks = []
        for when in ("start", "complete"):
            changes = []
            for _ in range(rng.randint(0, 2)):
                target, other = rng.choice(names), rng.choice(names)
                value = rng.choice([f"{rng.randint(-3, 3)}", f"p_{target} + {rng.randint(1, 3)}",
                                    f"p_{target} - {rng.randint(1, 3)}", f"p_{other} - 1", f"p_{other} + 1"])
                changes.append(f"p_{target} = {value};")
            if changes:
                blocks.append(f"on {when} {{ {' '.join(changes)} }}")
        if blocks:
            logic.append(f"logic {t} {{ {' '.join(blocks)} }}")
    variables = [f"var p_{t}: int = {rng.randint(-2, 3)};" for t in names]
    ip = ", ".join(f"{t}: p_{t}" if rng.random() < 0.8 else f"{t}: {rng.randint(0, 2)}" for t in names)
    ft = ", ".join(f"{t}: {rng.choice(['1', '1.5', '2', '0.5'])}" for t in names)
    m0 = ", ".join([f"pIn: {rng.randint(4, 14)}"] + [f"{r}: {rng.randint(1, 2)}" for r in shared])
    places = ", ".join(["pIn", *shared, *(f"pOut{k}" for k in range(n))])
    return "\n".join([*variables, f"module m {{ places {places}; transitions {', '.join(names)};",
                      "arcs {", *arcs, "} }", *logic,
                      f"dynamics {{ m0 = {{ {m0} }}; ft = {{ {ft} }}; ip = {{ {ip} }}; stop_at = 12; "
                      "semantics = gpensim; }"])


def _need_gcc():
    require("gcc", have_gcc())


def _cases():
    """The GPenSIM models, the random nets, and random nets of colour sets (GPenSIM's unions, the newest taken)."""
    return [(m.name, load(m).model) for m in ORACLE_MODELS] + \
        [(f"seed{s}", under_gpensim(seeded_model(s), s)) for s in SEEDS] + \
        [(f"colours{s}", under_gpensim(load_text(random_coloured_model(s), "colours.pn").model, s))
         for s in COLOUR_SEEDS] + \
        [(f"priorities{s}", load_text(random_priority_model(s), "priorities.pn").model) for s in PRIORITY_SEEDS]


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """Every case compiled: its generated Python, and one C program (strict, sanitized) for all."""
    _need_gcc()
    directory = tmp_path_factory.mktemp("gpensim")
    cases = _cases()
    bases = [f"g{k}" for k in range(len(cases))]
    for base, (_, model) in zip(bases, cases):
        for name, content in render_files(model, base).items():
            (directory / name).write_text(content, encoding="utf-8")
    (directory / "driver.c").write_text(batch_driver(bases), encoding="utf-8")
    compile_c([directory / "driver.c"], directory / "driver", ["-I", str(directory)])
    return directory, cases


@pytest.mark.parametrize("k", range(len(IDS)), ids=IDS)
def test_every_execution_runs_gpensims_loop(batch, k):
    directory, cases = batch
    name, model = cases[k]
    until = model.dynamics.stop_at  # None: GPenSIM's MAX_LOOP loops (-1 for the C engine)
    expected = reference_trace(model)
    assert runtime_trace(model) == expected, f"{name}: pnc simulate differs from the GPenSIM loop"
    assert python_trace(load_python_controller(directory / f"g{k}.py"), until) == expected, \
        f"{name}: the generated Python differs"
    assert run_program([str(directory / "driver"), str(k), str(-1 if until is None else until)]) == expected, \
        f"{name}: the generated C differs"


def test_the_random_nets_exercise_gpensims_rules(batch):
    _, cases = batch
    randoms = [model for name, model in cases if name.startswith(("seed", "colours"))]
    changing = [model for name, model in cases if name.startswith("priorities")]
    # the run-time priorities change the order: some run starts a transition of lower initial priority first
    assert sum(_starts_below_initial_priority(model) for model in changing) >= 3
    joined = "".join(reference_trace(model) for model in randoms)
    assert joined.count(" start ") > 100 and " complete " in joined
    assert "end stop" in joined and ("end deadlock" in joined or "end quiescent" in joined)
    assert any(m.dynamics.delta_time is not None for m in randoms)
    assert any(m.dynamics.delta_time is None for m in randoms)
    assert any(m.dynamics.start_at > 0 for m in randoms)
    assert any(not any(p for _, p in m.dynamics.priorities) for m in randoms)
    assert any(any(p for _, p in m.dynamics.priorities) for m in randoms)
    assert any(p.token_type for m in randoms for p in m.places)  # typed places: GPenSIM takes the newest
    assert any(lg.output for m in randoms for lg in m.logic)  # colour sets: the union of what is taken


def _starts_below_initial_priority(model) -> bool:
    """Does some loop start a transition while an enabled one of higher initial priority waits?"""
    lines = [line.split() for line in reference_trace(model).splitlines()]
    starts: dict[str, list[str]] = {}
    for words in lines:
        if len(words) >= 3 and words[1] == "start":
            starts.setdefault(words[0], []).append(words[2])
    return any(model.priority(a) < model.priority(b) for names in starts.values() for a, b in zip(names, names[1:]))


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(nets(), st.integers(0, 2 ** 16))
def test_hypothesis_the_runtime_runs_gpensims_loop(net, seed):
    """Random nets from hypothesis under GPenSIM's rules: pnc simulate (the Python runtime) = the GPenSIM loop."""
    model = under_gpensim(net, seed)
    assert runtime_trace(model) == reference_trace(model)


# --------------------------------------------------------------------------
# The C engine's doubles (pnc/runtime/pnc_engine.c, "GPenSIM's clock") against Python's floats

DOUBLES_DRIVER = r"""
#include <inttypes.h>
#include <stdio.h>
#define M_IMPLEMENTATION
#include "m.h"
int main(void) {
    char op;
    uint64_t a, b;
    while (scanf(" %c %" SCNu64 " %" SCNu64, &op, &a, &b) == 3) {
        if (op == 'a') {
            printf("%" PRIu64 "\n", m_dadd(a, b));
        } else if (op == 'r') {
            printf("%" PRIu64 "\n", m_dratio(a, b));
        } else {
            printf("%" PRId64 "\n", m_dticks(a));
        }
    }
    return 0;
}
"""


def bits(x: float) -> int:
    return struct.unpack("<Q", struct.pack("<d", x))[0]


def double(b: int) -> float:
    return struct.unpack("<d", struct.pack("<Q", b))[0]


def _additions(rng: random.Random) -> list[tuple[float, float]]:
    """Sums as GPenSIM's clock makes them, ties, carries, subnormals and far-apart exponents."""
    cases = [(0.0, 0.0), (1.0, 2.0 ** -53), (1.0, 3 * 2.0 ** -53), (1.0 + 2.0 ** -52, 2.0 ** -53), (5e-324, 5e-324),
             (2.0 ** -1022, 2.0 ** -1074), (1.0, 1e-300), (0.1, 0.2), (1.7, 1.3), (3.05, 0.25), (2.0 ** 52, 0.5)]
    for _ in range(1500):
        kind = rng.randrange(4)
        if kind == 0:  # a clock and its step, as GPenSIM sums them
            clock = rng.randrange(10 ** 5) / 10 ** rng.randrange(4)
            cases.append((clock, rng.choice([0.05, 0.025, 0.25, 0.1, 1 / 3, 0.3])))
        elif kind == 1:  # any two non-negative finite doubles
            cases.append((double(rng.randrange(0x7FEFFFFFFFFFFFFF)), double(rng.randrange(0x7FEFFFFFFFFFFFFF))))
        elif kind == 2:  # close exponents: the interesting roundings
            a = double(rng.randrange(0x3000000000000000, 0x4400000000000000))
            cases.append((a, double(bits(a) + rng.randrange(-2 ** 55, 2 ** 55))))
        else:  # subnormals
            cases.append((double(rng.randrange(2 ** 52)), double(rng.randrange(2 ** 53))))
    return cases


def test_the_c_engines_doubles_are_pythons(tmp_path):
    _need_gcc()
    model = load(ORACLE_MODELS[0]).model
    for name, content in render_files(model, "m").items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    (tmp_path / "doubles.c").write_text(DOUBLES_DRIVER, encoding="utf-8")
    compile_c([tmp_path / "doubles.c"], tmp_path / "doubles", ["-I", str(tmp_path)])
    rng = random.Random(8)
    scale = model.tick_scale()
    additions = _additions(rng)
    ratios = [(n, d) for n, d in [(1, 3), (2, 3), (1, 10), (3, 20), (2 ** 62, 7), (0, 5), (1, 2 ** 61)]] + \
        [(rng.randrange(2 ** rng.randrange(1, 63)), rng.randrange(1, 2 ** rng.randrange(1, 61))) for _ in range(1500)]
    clocks = [rng.randrange(10 ** 9) / 10 ** rng.randrange(6) for _ in range(1000)] + \
        [double(rng.randrange(0x3000000000000000, 0x4300000000000000)) for _ in range(1000)] + [0.0, 5e-324, 2.5e-3]
    text = "".join(f"a {bits(a)} {bits(b)}\n" for a, b in additions) + \
        "".join(f"r {n} {d}\n" for n, d in ratios) + "".join(f"t {bits(x)} 0\n" for x in clocks)
    got = iter(run_program([str(tmp_path / "doubles")], input_text=text).split())
    for a, b in additions:
        assert int(next(got)) == bits(a + b), f"{a!r} + {b!r}"
    for n, d in ratios:
        assert int(next(got)) == bits(n / d), f"{n} / {d}"
    for x in clocks:
        exact = Fraction(x) * scale
        assert int(next(got)) == round(exact), f"ticks of {x!r}"  # round(): ties to even, as the engine
        if abs(exact - round(exact)) < Fraction(1, 4) and exact < 2 ** 52:  # near whole ticks: as Python rounds
            assert round(exact) == round(x * scale)
