"""Arrays made when the run starts (docs/language.md, "Arrays"): `array X: fixed[n] = sort(normrnd(mu, sigma));`.

- the language: the forms of an array's values, `X[i]`, the located errors, `pnc fmt` and `pnc convert`;
- the values: pnc.model.draws.array_values pinned (sorted, reversed, shuffled: a permutation of the list);
- reference simulator == `pnc simulate` (the Python runtime) == generated Python == compiled C on seeded
  random nets with arrays (tests/randomnets.with_arrays), under pnc's rules and GPenSIM's, for several
  seeds, and hypothesis over many more (reference vs generated Python);
- the analyses: an element is any value the array can hold (the proven ranges hold what was made).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pnc.errors import PncError
from pnc.frontend.load import load_text
from pnc.model import draws
from pnc.pipeline import render_files
from randomnets import (compile_c, have_gcc, load_python_controller, models, run_program, seeded_driver,
                        seeded_model, seeded_python_trace, under_gpensim, with_arrays)
from tools import require

ARRAY_SEEDS = range(4100, 4124)
RUN_SEEDS = (0, 1, 2 ** 64 - 1)

QUEUE = """
# arrivals drawn when the run starts and taken in time order; a colour per token from a shuffled list
enum Colour { red, green, blue }
array arrive: fixed[5] = sort(normrnd(10, 2));
array colours: Colour[4] = shuffle([red, green, blue, red]);
array gaps: int[3] = [3, 1, 2];
var next: int = 1;
var reds: int = 0;
module m {
    places pWait, pIn;
    transitions tArrive, tServe;
    arcs { pWait -> tArrive -> pIn; pIn -> tServe; }
}
logic tArrive {
    guard now >= arrive[next];
    on start { next = next + 1; }
}
logic tServe {
    firing_time = gaps[(next mod 3) + 1] / 10;
    on complete { if colours[(next mod 4) + 1] == red { reds = reds + 1; } }
}
dynamics { m0 = { pWait: 5 }; stop_at = 100; }
"""


def _model(text: str):
    return load_text(text, "q.pn").model


def _reference(model, seed: int) -> str:
    from pnc.pipeline import reference_simulate
    from pnc.simulation.run import format_trace

    return format_trace(model, reference_simulate(model, seed=seed))


# ---- the values ------------------------------------------------------------------------------------------

def test_the_values_are_pinned_and_each_step_does_what_it_says():
    def made(stages, length, seed=7):
        return draws.array_values(stages, length, 1000, lambda i, s, j: draws.array_word(seed, 0, i, s, j))

    drawn = made((("draw", "randi", (1, 100)),), 6)
    assert drawn == made((("draw", "randi", (1, 100)),), 6)            # a function of the seed
    assert drawn != made((("draw", "randi", (1, 100)),), 6, seed=8)
    assert made((("draw", "randi", (1, 100)), ("sort",)), 6) == sorted(drawn)
    assert made((("draw", "randi", (1, 100)), ("sort",), ("reverse",)), 6) == sorted(drawn, reverse=True)
    listed = tuple(range(20))
    shuffled = made((("list", listed), ("shuffle",)), 20)
    assert sorted(shuffled) == list(listed) and shuffled != list(listed)
    assert made((("draw", "normrnd", (5000, 1000)),), 3) == [3962, 4410, 5397]  # pinned: a change breaks every recorded run


def test_the_interval_holds_every_value_made():
    for stages in ((("draw", "normrnd", (5000, 1000)), ("sort",)), (("draw", "exprnd", (2000,)),),
                   (("list", (4, -2, 9)), ("shuffle",))):
        low, high = draws.array_interval(stages, 1000)
        for seed in range(20):
            values = draws.array_values(stages, len(stages[0][1]) if stages[0][0] == "list" else 30, 1000,
                                        lambda i, s, j, seed=seed: draws.array_word(seed, 0, i, s, j))
            assert all(low <= v <= high for v in values)


# ---- the language ----------------------------------------------------------------------------------------

def test_an_array_is_printed_and_read_back_the_same(tmp_path):
    from pnc.backends.printer import print_model

    model = _model(QUEUE)
    printed = print_model(model)
    assert "array arrive: fixed[5] = sort(normrnd(10.000, 2.000));" in printed
    assert "array colours: Colour[4] = shuffle([Colour.red, Colour.green, Colour.blue, Colour.red]);" in printed
    again = load_text(printed, "again.pn").model
    def meaning(m):
        return [(a.name, a.type, a.length, a.source) for a in m.arrays]

    assert meaning(again) == meaning(model)
    assert _reference(again, 3) == _reference(model, 3)


@pytest.mark.parametrize("text, message", [
    ("array a: int[2] = [1, 2, 3];", "has 2 elements, but 3 values are given"),
    ("array a: int[2] = normrnd(1, 2);", "normrnd() draws fixed values, but the array 'a' holds int"),
    ("array a: int[2] = randi(5, 1);", "bad parameters for randi()"),
    ("array a: fixed[2] = sort(3);", "the values of the array 'a' are a list"),
    ("array a: int[0] = randi(1, 2);", "needs 1 to 65535 elements"),
    ("array a: int[1] = [1];\narray a: int[1] = [2];", "'a' is declared twice"),
    ("var n: int = 0;\narray a: int[1] = [n];", "'n' is a variable; a constant value is needed here"),
    ("array a: int[2] = [1, 2];\nlogic t { guard a == 1; }", "'a' is an array; logic reads one element"),
    ("array a: int[2] = [1, 2];\nlogic t { guard b[1] == 1; }", "'b' is not an array"),
    ("array a: int[2] = [1, 2];\nlogic t { guard a[1.5] == 1; }", "the index of 'a' must be int"),
    ("logic t { guard [1, 2] == 1; }", "a list [...] is only the values of an array"),
])
def test_a_bad_array_is_a_located_error(text, message):
    net = "module m { places p; transitions t; arcs { p -> t; } }\ndynamics { m0 = { p: 1 }; }\n"
    with pytest.raises(PncError) as caught:
        load_text(net + text, "bad.pn")
    diagnostic = caught.value.diagnostics[0]
    assert message in diagnostic.message
    assert diagnostic.span.line >= 3


def test_an_index_out_of_range_ends_the_run_in_every_execution(tmp_path):
    text = QUEUE.replace("guard now >= arrive[next];", "guard now >= arrive[next + 5];")
    path = tmp_path / "q.pn"
    path.write_text(text, encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "pnc", "simulate", str(path)], capture_output=True, text=True)
    assert "end error: index of arrive out of range in tArrive" in run.stdout
    assert run.stdout == _reference(_model(text), 0)


# ---- every execution makes the same values -------------------------------------------------------------

def test_the_queue_model_runs_the_same_in_the_reference_and_pnc_simulate():
    model = _model(QUEUE)
    traces = {seed: _reference(model, seed) for seed in (0, 1, 5)}
    assert len(set(traces.values())) == 3                     # the seed makes the arrays
    for seed, expected in traces.items():
        assert runtime_trace_seeded(model, seed) == expected


def runtime_trace_seeded(model, seed: int) -> str:
    from pnc.pipeline import simulate
    from pnc.simulation.run import format_trace

    return format_trace(model, simulate(model, seed=seed))


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    require("gcc", have_gcc())
    directory = tmp_path_factory.mktemp("arrays")
    built = []
    for seed in ARRAY_SEEDS:
        model, base = with_arrays(seeded_model(seed, draws=seed % 3 == 0), seed), f"a{seed}"
        if seed % 2:  # half of them under GPenSIM's loop
            model = under_gpensim(model, seed)
        for name, content in render_files(model, base).items():
            (directory / name).write_text(content, encoding="utf-8")
        built.append((model, base))
    (directory / "driver.c").write_text(seeded_driver([base for _, base in built], {base for _, base in built}), encoding="utf-8")
    compile_c([directory / "driver.c"], directory / "driver", ["-I", str(directory)])
    return directory, built


@pytest.mark.parametrize("k", range(len(ARRAY_SEEDS)))
def test_four_executions_agree_on_random_nets_with_arrays(batch, k):
    directory, built = batch
    model, base = built[k]
    until = model.dynamics.stop_at
    module = load_python_controller(directory / f"{base}.py")
    for seed in RUN_SEEDS:
        expected = _reference(model, seed)
        assert runtime_trace_seeded(model, seed) == expected, f"{base} seed {seed}: pnc simulate differs"
        assert seeded_python_trace(module, until, seed) == expected, f"{base} seed {seed}: Python differs"
        assert run_program([str(directory / "driver"), str(k), str(seed), str(until)]) == expected, \
            f"{base} seed {seed}: C differs"


def test_the_batch_reads_its_arrays_and_the_seed_matters(batch):
    """Worth something only if the elements are read, change the runs and sometimes fail."""
    _, built = batch
    assert sum(_reads_an_array(m) for m, _ in built) >= len(built) // 2
    traces = [(_reference(m, 0), _reference(m, 1)) for m, _ in built]
    assert sum(a != b for a, b in traces) >= 6
    assert any("end error: index of a" in a + b for a, b in traces)


def _reads_an_array(model) -> bool:
    from pnc.model import Element, If
    from pnc.model.visit import walk

    def roots(body):
        for stmt in body:
            yield getattr(stmt, "value", None) or getattr(stmt, "condition", None)
            if isinstance(stmt, If):
                yield from roots(stmt.then + stmt.otherwise)

    return any(isinstance(node, Element) for lg in model.logic
               for root in (lg.guard, lg.firing_time, *roots(lg.on_start + lg.on_complete),
                            *(s.where for s in lg.selects)) for node in walk(root))


def test_the_proven_ranges_hold_what_was_made(batch):
    from test_differential import values_outside_ranges

    _, built = batch
    for model, base in built:
        assert values_outside_ranges(model) == [], base


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(models(draws=True), st.integers(0, 2 ** 30), st.integers(0, 2 ** 64 - 1))
def test_hypothesis_reference_equals_generated_python_with_arrays(tmp_path_factory, model, arrays_seed, seed):
    model = with_arrays(model, arrays_seed)
    directory = tmp_path_factory.mktemp("hyparrays")
    (directory / "h.py").write_text(render_files(model, "h")["h.py"], encoding="utf-8")
    module = load_python_controller(directory / "h.py")
    assert seeded_python_trace(module, model.dynamics.stop_at, seed) == _reference(model, seed)


# ---- GPenSIM main files that draw arrays -----------------------------------------------------------------

DRAWN_ARRIVALS = Path(__file__).parent / "data" / "gpensim_random" / "drawn_arrivals"


def test_a_main_file_that_draws_arrival_times_keeps_them_as_an_array_in_every_execution(tmp_path):
    """`sort(normrnd(10, 3, [1, 20]), 'descend')` popped from the end by tArrive_pre (Romssa Arena's
    pattern): an array made when the run starts, the same in the four executions; the processor's
    logic translated fully (GPenSIM's means over runs: bench/gpensim_random.py, docs/gpensim.md)."""
    import pnc

    loaded = pnc.load(str(DRAWN_ARRIVALS))
    model = loaded.model
    (array,) = model.arrays
    assert (array.name, array.length) == ("ARRIVE", 20)
    assert array.source.stages() == (("draw", "normrnd", (10000, 3000)), ("sort",), ("reverse",))
    assert not [w for w in loaded.warnings if "leaves out" in w.message]
    same_in_every_execution = _executions(model, tmp_path)
    arrived = set()
    for seed in (0, 1, 99):
        arrived.add(same_in_every_execution(seed).count("start tArrive"))
    assert len(arrived) > 1 and all(0 < n <= 20 for n in arrived)


def _executions(model, tmp_path):
    """A check of one seed: the reference's trace, once `pnc simulate`, the generated Python and the
    compiled C were found to print it too."""
    import pnc

    out = tmp_path / "out"
    pnc.compile(model, out)
    module = load_python_controller(out / f"{model.name}.py")
    until = model.dynamics.stop_at
    if have_gcc():
        compile_c([out / f"{model.name}_trace.c"], out / "trace", ["-I", str(out)])

    def check(seed: int) -> str:
        expected = _reference(model, seed)
        assert runtime_trace_seeded(model, seed) == expected
        assert seeded_python_trace(module, until, seed) == expected
        if have_gcc():
            assert run_program([str(out / "trace"), "--seed", str(seed), str(until / model.tick_scale())]) == expected
        return expected
    return check


def test_a_permutation_of_a_list_and_a_drawn_row_are_known_as_draws_of_the_main_file():
    from pnc.frontend.matlab.drawn import drawn_array, drawn_selection, drawn_step
    from pnc.frontend.matlab.values import Cell, Drawn, NumArray
    from pnc.errors import NO_SPAN

    row = drawn_array("normrnd", [5.0, 2.0, NumArray.row([1, 4])], NO_SPAN)
    assert (row.length, row.stages) == (4, (("draw", "normrnd", (5.0, 2.0)),))
    assert drawn_step("sort", [row, "descend"], NO_SPAN).stages[1:] == (("sort",), ("reverse",))
    assert drawn_array("normrnd", [5.0, 2.0, NumArray.row([3, 4])], NO_SPAN) is None   # a matrix: not kept
    order = drawn_array("randperm", [3.0], NO_SPAN)
    shuffled = drawn_selection(Cell.row(["A", "B", "C"]), [order], NO_SPAN)
    assert isinstance(shuffled, Drawn) and shuffled.stages == (("list", ("A", "B", "C")), ("shuffle",))
    assert drawn_selection(Cell.row(["A", "B"]), [order], NO_SPAN) is None                # lengths differ


SHUFFLED_COLOURS = Path(__file__).parent / "data" / "gpensim_random" / "shuffled_colours"


def test_a_colour_list_the_main_file_shuffles_is_handed_out_in_its_drawn_order(tmp_path):
    """`colours(randperm(numel(colours)))` read at a run-time index into new_color (sbthepotato's pattern):
    an enum array shuffled when the run starts.  Whatever the order, two of the four tokens are 'A': GPenSIM 10
    fires tA twice and tOther twice in every run (5 of 5 under Octave, bench/gpensim_random.py --runs 5), and
    so does pnc for every seed, in every execution; the order itself follows the seed."""
    import pnc

    model = pnc.load(str(SHUFFLED_COLOURS)).model
    (array,) = model.arrays
    assert array.type.kind == "enum" and array.source.op == "shuffle"
    same_in_every_execution = _executions(model, tmp_path)
    orders = set()
    for seed in range(6):
        trace = same_in_every_execution(seed)
        assert trace.count("complete tA\n") == 2 and trace.count("complete tOther\n") == 2, trace
        orders.add(tuple(line.split()[-1] for line in trace.splitlines() if " complete t" in line))
    assert len(orders) > 1
