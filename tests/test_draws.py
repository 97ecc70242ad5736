"""Random draws (docs/semantics.md, "Random draws"): one seeded, counter-based stream in every execution.

- the reference (pnc.model.draws) pinned on known words, its distributions checked statistically;
- the language: where a draw is allowed, its types, its located errors, `pnc fmt`;
- reference simulator == generated Python == compiled C on seeded random nets with draws, for several
  seeds, and hypothesis over many more (reference vs generated Python);
- the seed: the same seed the same run, another seed another run, in the CLI, the API and the C program.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pnc.errors import PncError
from pnc.frontend.load import load_text
from pnc.model import draws
from pnc.pipeline import limits, render_files
from randomnets import (compile_c, have_gcc, load_python_controller, models, reference_trace, run_program,
                        seeded_driver, seeded_model, seeded_python_trace, under_gpensim)
from tools import require

SCALE = 1000
DRAW_SEEDS = range(3000, 3024)
RUN_SEEDS = (0, 1, 2 ** 64 - 1)

MACHINE = """
precision 3;
module machine {
    places pIn, pBusy, pDone;
    transitions tWork, tSort;
    arcs { pIn -> tWork -> pBusy -> tSort -> pDone; }
    var bad: bool = false;
    var scrapped: int = 0 in 0 .. 100;
    var late: fixed = 0;
    logic tWork {
        on start { bad = rand() < 0.1; late = normrnd(2, 0.5) + exprnd(1) - randn(); }
        firing_time = unifrnd(1, 3);
    }
    logic tSort { on complete { if bad { scrapped = scrapped + randi(1, 1); } } }
}
dynamics { m0 = { pIn: 30 }; stop_at = 200; }
"""


def _values(kind: str, args: list[int], count: int, seed: int = 5) -> list[int]:
    return [draws.draw(kind, args, SCALE, lambda j, n=n: draws.word(seed, 0, n, 0, 0, j)) for n in range(count)]


# ---- the reference stream -------------------------------------------------------------------------------

def test_the_stream_is_pinned():
    """Changing the mixing changes every seeded run: this pins it (docs/semantics.md gives the formula)."""
    assert draws.mix64(0) == 0
    z = 0
    for w in (0, 1, 0, 0, 0):
        z = draws.mix64((z + draws.GOLDEN * (w + 1)) & draws.MASK)
    assert draws.word(0, 0, 1, 0, 0, 0) == z
    assert draws.word(7, 3, 2, 0, 1, 0) == 0x475C64154C13539D
    words = {draws.word(seed, t, n, m, site, j) for seed in (0, 1) for t in range(3) for n in range(3)
             for m in range(2) for site in range(3) for j in range(2)}
    assert len(words) == 2 * 3 * 3 * 2 * 3 * 2  # every key its own word


def test_neg_log2_is_exact_at_powers_of_two_and_monotone():
    assert draws.neg_log2_q32(2 ** 53) == 0
    assert draws.neg_log2_q32(1) == 53 << 32
    assert draws.neg_log2_q32(2 ** 52) == 1 << 32
    samples = [draws.neg_log2_q32(u) for u in (3, 1000, 2 ** 20 + 7, 2 ** 40 + 3, 2 ** 53 - 1)]
    assert samples == sorted(samples, reverse=True)
    assert abs(draws.neg_log2_q32(3 * 2 ** 50) / 2 ** 32 - (53 - 50 - 1.584962500721156)) < 2 ** -31


@pytest.mark.parametrize("kind, args, mean, sd, low, high", [
    ("randi", [1, 6], 3.5, 1.708, 1, 6),
    ("unifrnd", [500, 1500], 1.0, 0.2887, 0.5, 1.5),
    ("rand", [], 0.4995, 0.2887, 0.0, 0.999),
    ("randn", [], 0.0, 1.0, -6.0, 6.0),
    ("normrnd", [2000, 500], 2.0, 0.5, -1.0, 5.0),
    ("exprnd", [2000], 2.0, 2.0, 0.0, 73.5),
])
def test_each_distribution_has_its_mean_and_spread(kind, args, mean, sd, low, high):
    n = 20000
    unit = 1 if kind == "randi" else SCALE
    values = [v / unit for v in _values(kind, args, n)]
    assert low <= min(values) and max(values) <= high
    assert abs(statistics.fmean(values) - mean) < 4 * sd / n ** 0.5
    assert abs(statistics.pstdev(values) - sd) < 0.05 * sd


def test_rand_below_p_holds_with_probability_p_and_randi_hits_both_ends():
    values = _values("rand", [], 20000)
    assert abs(sum(v < 300 for v in values) / 20000 - 0.3) < 0.015
    assert set(_values("randi", [-1, 1], 200)) == {-1, 0, 1}


def test_bad_parameters_are_run_time_errors():
    for kind, args in (("randi", [3, 2]), ("unifrnd", [1, 0]), ("normrnd", [0, -1]), ("exprnd", [-1])):
        with pytest.raises(draws.RunError, match="bad random parameter"):
            _values(kind, args, 1)
    with pytest.raises(draws.RunError, match="overflow"):
        _values("randi", [-(2 ** 63), 2 ** 63 - 1], 1)


def test_the_intervals_hold_every_draw():
    for kind, args in (("randi", [-3, 9]), ("unifrnd", [-500, 2500]), ("rand", []), ("randn", []),
                       ("normrnd", [1000, 300]), ("exprnd", [700])):
        low, high = draws.draw_interval(kind, [(a, a) for a in args], SCALE)
        assert all(low <= v <= high for v in _values(kind, args, 3000))


# ---- the language ---------------------------------------------------------------------------------------

def _check(text: str):
    return load_text(text, "m.pn").model


@pytest.mark.parametrize("logic, message", [
    ("select k from pQ where randi(0, 1) == 1;", "not allowed in a where clause"),
    ("on start { n = randi(1.5, 3); }", "randi() draws ints, so its bounds must be int"),
    ("on start { n = randi(1); }", "randi() takes 2 argument(s), not 1"),
    ("on start { x = rand(1); }", "rand() takes 0 argument(s), not 1"),
    ("on start { n = rand(); }", "type mismatch"),
    ("on start { x = normrnd(true, 1); }", "needs numbers"),
])
def test_a_bad_draw_is_a_located_error(logic, message):
    text = f"""token T {{ a: int; }}
module m {{
    places pA, pQ: T;
    transitions t1;
    arcs {{ pA -> t1 -> pA; pQ -> t1; }}
    var n: int = 0;
    var x: fixed = 0;
    logic t1 {{ {logic} }}
}}
dynamics {{ m0 = {{ pA: 1 }}; }}
"""
    with pytest.raises(PncError) as caught:
        _check(text)
    shown = caught.value.render()
    assert message in shown and "m.pn:8:" in shown and "^" in shown


def test_a_guard_may_draw_and_is_then_re_examined_as_one_that_reads_the_clock():
    model = _check("""module m { places p, q; transitions t; arcs { p -> t -> q; }
        logic t { guard randi(1, 4) == 1; } }
        dynamics { m0 = { p: 3 }; stop_at = 10; }""")
    from pnc.model.evaluate import reads_now

    assert reads_now(model.logic_of("t").guard)
    traces = {_seeded_reference(model, seed) for seed in range(6)}
    assert len(traces) > 1  # the seed decides when t fires
    assert all(trace.count(" start t") == 3 for trace in traces)


def test_a_draw_is_not_a_constant():
    with pytest.raises(PncError, match="draws a random number; a constant value is needed here"):
        _check("module m { places p; transitions t; arcs { p -> t; } var n: int = randi(1, 2); }")


def test_sites_are_numbered_in_the_order_written():
    model = _check(MACHINE)
    logic = model.logic_of("tWork")
    from pnc.model.visit import walk

    sites = [node.site for stmt in logic.on_start for node in walk(stmt.value) if getattr(node, "site", None) is not None]
    assert sites == [0, 1, 2, 3]
    assert [n.site for n in walk(logic.firing_time) if getattr(n, "site", None) is not None] == [4]


def test_fmt_keeps_the_draws(tmp_path):
    path = tmp_path / "m.pn"
    path.write_text(MACHINE, encoding="utf-8")
    run = subprocess.run([sys.executable, "-m", "pnc", "fmt", str(path)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    formatted = path.read_text(encoding="utf-8")
    assert "firing_time = unifrnd(1, 3);" in formatted and "randi(1, 1)" in formatted
    assert reference_trace(_check(formatted)) == reference_trace(_check(MACHINE))


# ---- the executions agree -------------------------------------------------------------------------------

def _seeded_reference(model, seed: int) -> str:
    from pnc.pipeline import reference_simulate
    from pnc.simulation.run import format_trace

    return format_trace(model, reference_simulate(model, seed=seed))


def _driver(bases: list[str]) -> str:
    return seeded_driver(bases, {base for base in bases if f"{base}_init_seeded" in _HEADERS[base]})


_HEADERS: dict[str, str] = {}


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    require("gcc", have_gcc())
    directory = tmp_path_factory.mktemp("draws")
    built = []
    for seed in DRAW_SEEDS:
        model, base = seeded_model(seed, draws=True), f"d{seed}"
        if seed % 2:  # half of them under GPenSIM's loop: a guard's draws are drawn again at every loop
            model = under_gpensim(model, seed)
        for name, content in render_files(model, base).items():
            (directory / name).write_text(content, encoding="utf-8")
        _HEADERS[base] = (directory / f"{base}.h").read_text(encoding="utf-8")
        built.append((model, base))
    (directory / "driver.c").write_text(_driver([base for _, base in built]), encoding="utf-8")
    compile_c([directory / "driver.c"], directory / "driver", ["-I", str(directory)])
    return directory, built


@pytest.mark.parametrize("k", range(len(DRAW_SEEDS)))
def test_three_executions_agree_on_random_nets_with_draws(batch, k):
    directory, built = batch
    model, base = built[k]
    until = model.dynamics.stop_at
    module = load_python_controller(directory / f"{base}.py")
    for seed in RUN_SEEDS:
        expected = _seeded_reference(model, seed)
        assert seeded_python_trace(module, until, seed) == expected, f"{base} seed {seed}: Python differs"
        assert run_program([str(directory / "driver"), str(k), str(seed), str(until)]) == expected, \
            f"{base} seed {seed}: C differs"


def test_the_batch_draws_and_the_seed_matters(batch):
    """Worth something only if the draws are there, change the runs and sometimes fail."""
    _, built = batch
    drawing = [m for m, base in built if "init_seeded" in _HEADERS[base]]
    assert len(drawing) >= 15
    traces = {m.name + str(i): (_seeded_reference(m, 0), _seeded_reference(m, 1)) for i, m in enumerate(drawing)}
    assert sum(a != b for a, b in traces.values()) >= 8
    assert any("bad random parameter" in a + b for a, b in traces.values())


def test_the_proven_ranges_hold_what_was_drawn(batch):
    from test_differential import values_outside_ranges

    _, built = batch
    for model, base in built:
        assert values_outside_ranges(model) == [], base


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(models(draws=True), st.integers(0, 2 ** 64 - 1))
def test_hypothesis_reference_equals_generated_python_with_draws(tmp_path_factory, model, seed):
    directory = tmp_path_factory.mktemp("hypdraws")
    (directory / "h.py").write_text(render_files(model, "h")["h.py"], encoding="utf-8")
    module = load_python_controller(directory / "h.py")
    assert seeded_python_trace(module, model.dynamics.stop_at, seed) == _seeded_reference(model, seed)
    assert limits(model) is not None


# ---- the seed from outside ------------------------------------------------------------------------------

def test_the_seed_chooses_the_run_in_the_cli_the_api_and_the_generated_programs(tmp_path):
    import pnc

    path = tmp_path / "machine.pn"
    path.write_text(MACHINE, encoding="utf-8")

    def cli(*args):
        run = subprocess.run([sys.executable, "-m", "pnc", "simulate", str(path), *args], capture_output=True,
                             text=True)
        return run.returncode, run.stdout

    code, zero = cli()
    assert code == 0 and cli("--seed", "0") == (0, zero)
    _, seven = cli("--seed", "7")
    assert seven != zero and cli("--seed", "7") == (0, seven)
    assert cli("--seed", "-1")[0] == 2 and cli("--seed", str(2 ** 64))[0] == 2
    model = pnc.load(str(path)).model
    from pnc.simulation.run import format_trace

    assert format_trace(model, pnc.simulate(model, seed=7)) == seven
    out = tmp_path / "out"
    pnc.compile(model, out)
    python = subprocess.run([sys.executable, str(out / "machine.py"), "--seed", "7"], capture_output=True, text=True)
    assert python.stdout == seven
    if have_gcc():
        compile_c([out / "machine_trace.c"], out / "machine_trace", ["-I", str(out)])
        assert run_program([str(out / "machine_trace"), "--seed", "7", "200"]) == seven
        assert run_program([str(out / "machine_trace"), "200"]) == zero


def test_a_model_without_draws_keeps_no_seed_in_c():
    model = seeded_model(1000)
    header = render_files(model, "plain")["plain.h"]
    assert "#define PNC_RANDOM 0" in header and "init_seeded(" not in header.split("pnc_engine.c")[0]


def test_the_python_controller_refuses_a_bad_seed(tmp_path):
    model = _check(MACHINE)
    (tmp_path / "m.py").write_text(render_files(model, "m")["m.py"], encoding="utf-8")
    module = load_python_controller(tmp_path / "m.py")
    for bad in (-1, 2 ** 64, "3", 1.5):
        with pytest.raises(ValueError, match="seed"):
            module.CONTROLLER(seed=bad)
    assert Path(tmp_path / "m.py").exists()


# ---- a GPenSIM model with random numbers ----------------------------------------------------------------

GPENSIM_FILES = {
    "main.m": "global global_info\nglobal_info.STOP_AT = 40;\nglobal_info.P = 3;\npns = pnstruct({'m_pdf'});\n"
              "dyn.m0 = {'pA', 6};\ndyn.ft = {'t1', 'unifrnd(1, 3)', 't2', 1, 'allothers', '0.5 + exprnd(1)'};\n"
              "pni = initialdynamics(pns, dyn);\nsim = gpensim(pni);\n",
    "m_pdf.m": "function [png] = m_pdf()\npng.PN_name = 'M';\npng.set_of_Ps = {'pA', 'pB', 'pC'};\n"
               "png.set_of_Ts = {'t1', 't2', 't3'};\n"
               "png.set_of_As = {'pA', 't1', 1, 't1', 'pB', 1, 'pB', 't2', 1, 't2', 'pC', 1, 'pC', 't3', 1, "
               "'t3', 'pA', 1};\n",
    "t2_pre.m": "function [fire, transition] = t2_pre(transition)\nglobal global_info\n"
                "v = randi([1, global_info.P]);\nif v == 1\n    fire = 1;\nelse\n    fire = 0;\nend\n",
    "t3_post.m": "function [] = t3_post(transition)\nglobal global_info\n"
                 "global_info.late = normrnd(2, 0.5);\n",
}


def test_a_gpensim_model_draws_the_same_in_the_three_executions(tmp_path):
    import pnc

    for name, text in GPENSIM_FILES.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    (tmp_path / "main.m").write_text(GPENSIM_FILES["main.m"].replace("global_info.P = 3;\n",
                                                                     "global_info.P = 3;\nglobal_info.late = 0;\n"))
    loaded = pnc.load(str(tmp_path))
    model = loaded.model
    assert model.logic_of("t1").firing_time.func == "unifrnd"
    assert model.logic_of("t3").firing_time is not None  # allothers' random time
    assert model.logic_of("t2").guard is not None and model.logic_of("t3").on_complete
    assert sum("Mersenne Twister" in w.message for w in loaded.warnings) == 1
    out = tmp_path / "out"
    pnc.compile(model, out)
    module = load_python_controller(out / f"{model.name}.py")
    until = model.dynamics.stop_at
    runs = set()
    if have_gcc():
        compile_c([out / f"{model.name}_trace.c"], out / "trace", ["-I", str(out)])
    for seed in (0, 1, 99):
        expected = _seeded_reference(model, seed)
        runs.add(expected)
        assert seeded_python_trace(module, until, seed) == expected
        if have_gcc():
            assert run_program([str(out / "trace"), "--seed", str(seed), str(until / model.tick_scale())]) == expected
    assert len(runs) == 3 and all(" start t2" in run and "late=" in run for run in runs)
