"""Reference simulator == generated Python == compiled C, byte for byte.

- 60 seeded random models (tests/randomnets.py), 24 of them again with reset
  arcs and 24 with selects through the queue index, are generated, their C
  headers compiled ONCE into one sanitized program (address + undefined
  behaviour), and each model's three traces compared; and once more run
  through tick with one unit of work per call, every instant spread over
  calls, by a loop that sleeps until next_event (C and Python: a call at
  next_event itself must run nothing), as a real-time loop runs them;
- hypothesis drives many more random models through reference vs Python
  (in-process, no compiler, so it stays fast);
- every model in the repository (the humanoid with its figure-5 commands)
  goes through the real CLI: `pnc simulate`, `python X.py`, `X_trace`.
"""

from __future__ import annotations

import re
import subprocess
import sys
from decimal import Decimal
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from pnc.model.arcs import ArcKind
from pnc.pipeline import limits, lowered, render_files
from pnc.ir.text import ticks_to_text
from randomnets import (batch_driver, compile_c, have_gcc, load_python_controller, models, models_with_keyed_selects,
                        models_with_resets, python_trace, reference_trace, run_program, seeded_model, with_inputs,
                        with_keyed_selects, with_resets)
from tools import require

REPO = Path(__file__).resolve().parent.parent
SEEDS = range(1000, 1060)
RESET_SEEDS = range(1000, 1024)  # these models again, with reset arcs (randomnets.with_resets)
KEYED_SEEDS = range(1000, 1024)  # and with selects led by a colour test, their places indexed (with_keyed_selects)


def _need_gcc():
    require("gcc", have_gcc())


@pytest.fixture(scope="session")
def batch(tmp_path_factory):
    """The seeded models, their generated files, and one compiled C program for all of them."""
    _need_gcc()
    directory = tmp_path_factory.mktemp("batch")
    bases, built, arrivals = [], [], {}
    for seed, variant in [*((seed, "m") for seed in SEEDS), *((seed, "r") for seed in RESET_SEEDS),
                          *((seed, "k") for seed in KEYED_SEEDS)]:
        model, schedule = seeded_model(seed), []
        if variant == "r":
            model = with_resets(model, seed)
        if variant == "k":
            model = with_keyed_selects(model, seed)
        if seed % 2:  # plain tokens at given times, for half of them
            model, schedule = with_inputs(model, seed)
        base = f"{variant}{seed}"
        for name, content in render_files(model, base).items():
            (directory / name).write_text(content, encoding="utf-8")
        bases.append(base)
        index = {p.name: i for i, p in enumerate(model.places)}
        arrivals[base] = [(tick, index[place], count) for tick, place, count in schedule]
        built.append((seed, model, base, schedule))
    driver = directory / "driver.c"
    driver.write_text(batch_driver(bases, arrivals), encoding="utf-8")
    program = directory / "driver"
    compile_c([driver], program, ["-I", str(directory)])
    # the same controllers in a real-time loop with one unit of work per tick: every instant spread over calls
    spread = directory / "driver_by_tick.c"
    spread.write_text(batch_driver(bases, arrivals, tick_work=1), encoding="utf-8")
    compile_c([spread], directory / "driver_by_tick", ["-I", str(directory)])
    # and each controller keeping the times in the state the other way than its default on this host
    # (docs/firmware.md, "Times in the state"): 64 where its firing times are proven short, 32 elsewhere
    other = [f"-D{base.upper()}_TIME_BITS={64 if _short_firing_times(directory / f'{base}.h') else 32}"
             for base in bases]
    compile_c([driver], directory / "driver_other_times", ["-I", str(directory), *other])
    return directory, program, built


def _short_firing_times(header: Path) -> bool:
    return "#define PNC_LONG_FT 0" in header.read_text(encoding="utf-8")


def _stops_at_a_firing_too_long_for_32_bits(trace: str, expected: str, scale: int) -> bool:
    """A model whose firing times are not proven short, its times kept in 32 bits: the trace is the
    reference's up to a start whose firing time is beyond 2^31 - 1 ticks, where the run ends with that
    error (docs/firmware.md, "Times in the state") instead; the reference's firing ends that far on."""
    mine, theirs = trace.splitlines(), expected.splitlines()
    cut = next((i for i, line in enumerate(mine) if " end error: firing time beyond 2^31 - 1 ticks" in line), None)
    if cut is None or cut >= len(theirs) or mine[:cut] != theirs[:cut]:
        return False
    when, _, transition = theirs[cut].partition(" start ")
    if not transition or mine[cut] != f"{when} end error: firing time beyond 2^31 - 1 ticks (TIME_BITS 32) in {transition}":
        return False
    ends = [line.split()[0] for line in theirs[cut + 1:] if line.endswith(f" complete {transition}")]
    ends += re.findall(rf"(?<![\w*/]){re.escape(transition)}@([-\d.]+)", theirs[-1])
    return bool(ends) and (Decimal(ends[0]) - Decimal(when)) * scale > 2**31 - 1


def values_outside_ranges(model) -> list[str]:
    """Every value the oracle's run stores that the IR's interval analysis (pnc.ir.ranges) missed."""
    from pnc.model import EnumValue
    from pnc.pipeline import lowered, reference_simulate

    program = lowered(model)
    ranges = {v.name: v.range for v in program.variables}
    enums = {(e.name, m): i for e in program.enums for i, (m, _) in enumerate(e.members)}
    run = reference_simulate(model)
    wrong = []
    for event in run.events:
        if event.kind not in ("start", "complete"):
            continue
        for name, value in event.changes:
            raw = enums[(value.enum, value.member)] if isinstance(value, EnumValue) else int(value)
            if not ranges[name][0] <= raw <= ranges[name][1]:
                wrong.append(f"{name}={raw} outside {ranges[name]}")
    return wrong


def most_in_flight(trace: str) -> int:
    """The most firings in flight at once in a trace (starts minus completions)."""
    flying = most = 0
    for line in trace.splitlines():
        kind = line.split()[1]
        flying += (kind == "start") - (kind == "complete")
        most = max(most, flying)
    return most


@pytest.mark.parametrize("k", range(len(SEEDS) + len(RESET_SEEDS) + len(KEYED_SEEDS)))
def test_random_model_three_backends_agree(batch, k):
    directory, program, built = batch
    seed, model, base, schedule = built[k]
    until = model.dynamics.stop_at
    expected = reference_trace(model, arrivals=schedule)
    module = load_python_controller(directory / f"{base}.py")
    python = python_trace(module, until, arrivals=schedule)
    tickless = python_trace(module, until, arrivals=schedule, tickless=True)
    c = run_program([str(program), str(k), str(until)])
    spread = run_program([str(directory / "driver_by_tick"), str(k), str(until)])
    assert python == expected, f"seed {seed}: generated Python differs from the reference"
    assert c == expected, f"seed {seed}: compiled C differs from the reference"
    assert spread == expected, f"seed {seed}: compiled C, its instants spread over ticks, differs from the reference"
    assert tickless == expected, f"seed {seed}: generated Python, sleeping until next_event, differs from the reference"
    other = run_program([str(directory / "driver_other_times"), str(k), str(until)])
    assert other == expected or _stops_at_a_firing_too_long_for_32_bits(other, expected, 10 ** model.precision), \
        f"seed {seed}: compiled C, its times kept the other way, differs from the reference"
    assert most_in_flight(expected) <= limits(model).in_flight, f"seed {seed}: the in-flight bound is not sound"
    assert values_outside_ranges(model) == [], f"seed {seed}: a variable's proven range is not sound"


def test_random_batch_covers_the_semantics(batch):
    """The batch is only worth something if it exercises the interesting paths."""
    _, _, built = batch
    traces = [reference_trace(model) for _, model, _, _ in built]
    joined = "".join(traces)
    assert joined.count(" start ") > 100
    assert " warn " in joined
    assert "end error:" in joined
    assert "end deadlock" in joined and "end stop" in joined
    assert any(lg.selects and any(s.where is not None for s in lg.selects) for _, m, _, _ in built for lg in m.logic)
    assert any(a.kind is ArcKind.INHIBITOR for _, m, _, _ in built for a in m.arcs)
    resets = [(reference_trace(m), m) for _, m, _, _ in built if any(a.kind is ArcKind.RESET for a in m.arcs)]
    assert len(resets) >= 20 and sum(" start " in trace for trace, _ in resets) >= 15
    assert any(any(a.kind is ArcKind.RESET and m.place(a.source).token_type for a in m.arcs) for _, m in resets)
    assert sum(bool(schedule) for _, _, _, schedule in built) >= 5  # plain tokens at given times, in all three
    keyed = [lowered(m) for _, m, base, _ in built if base.startswith("k")]
    assert sum(any(p.index_field >= 0 for p in program.places) for program in keyed) >= 10
    assert sum(any(s.key_field >= 0 and len(s.key_values) > 1 for b in program.logic for s in b.selects)
               for program in keyed) >= 3  # a choice of keys
    indexed_starts = [program.transitions[t].name for program in keyed for b in program.logic
                      if any(s.key_field >= 0 for s in b.selects) for t in b.instances]
    assert len(indexed_starts) >= 10


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(models_with_keyed_selects())
def test_hypothesis_the_queue_index_finds_what_the_scan_finds(tmp_path_factory, model):
    """Selects through the queue index (pnc.ir.index) against the reference simulator's scan."""
    directory = tmp_path_factory.mktemp("keyed")
    (directory / "k.py").write_text(render_files(model, "k")["k.py"], encoding="utf-8")
    module = load_python_controller(directory / "k.py")
    expected = reference_trace(model)
    assert python_trace(module, model.dynamics.stop_at) == expected
    assert python_trace(module, model.dynamics.stop_at, tickless=True) == expected


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(models())
def test_hypothesis_reference_equals_generated_python(tmp_path_factory, model):
    directory = tmp_path_factory.mktemp("hyp")
    files = render_files(model, "h")
    (directory / "h.py").write_text(files["h.py"], encoding="utf-8")
    module = load_python_controller(directory / "h.py")
    expected = reference_trace(model)
    assert python_trace(module, model.dynamics.stop_at) == expected
    assert most_in_flight(expected) <= limits(model).in_flight
    assert values_outside_ranges(model) == []


# --------------------------------------------------------------------------
# Every model in the repository, through the real command line


#: GPenSIM inputs among the test fixtures that are complete models with dynamics (hn_seed is broken on
#: purpose; HNa_pdf.m is one DEF file without firing times, a zero-time cycle already tested in test_simulate)
FIXTURE_MODELS = ("tests/fixtures/gpensim/factory",)


def _models_in(folder: Path) -> list[Path]:
    """A folder in which exactly one .pn file has the `model` block is one
    model (models/humanoid); otherwise each .pn/.pnml file and each sub-folder
    in it is one (models/examples)."""
    own = sorted(folder.glob("*.pn"))
    if sum("\nmodel " in "\n" + p.read_text(encoding="utf-8") for p in own) == 1 and len(own) > 1:
        return [folder]
    found = [p for p in sorted(folder.iterdir()) if p.suffix in (".pn", ".pnml")]
    for sub in sorted(p for p in folder.iterdir() if p.is_dir() and p.name != "commands"):
        found += _models_in(sub)
    return found


def _repo_models():
    models = _models_in(REPO / "models") if (REPO / "models").is_dir() else []
    return models + [REPO / f for f in FIXTURE_MODELS if (REPO / f).exists()]


def _commands_for(path: Path) -> list[str]:
    figure5 = path / "commands" / "figure5.csv" if path.is_dir() else None
    return ["--commands", str(figure5)] if figure5 and figure5.exists() else []


def _repo_cases() -> list[tuple[Path, list[str]]]:
    """Every repository model under its own rules; GPenSIM's models also under pnc's."""
    cases = []
    for path in _repo_models():
        cases.append(pytest.param(path, [], id=path.name))
        if any("gpensim" in part for part in path.parts[-2:]):
            cases.append(pytest.param(path, ["--semantics", "pnc"], id=f"{path.name}-pnc-rules"))
    return cases


@pytest.mark.parametrize("path, rules", _repo_cases())
def test_repository_model_three_backends_agree(tmp_path, path, rules):
    _need_gcc()
    commands = _commands_for(path)
    until = "440" if commands else "20"
    reference = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(path), "--until", until, *commands,
                                *rules], capture_output=True, text=True)
    assert reference.returncode == 0, reference.stderr
    compiled = subprocess.run([sys.executable, "-m", "pnc.cli", "compile", str(path), "-o", str(tmp_path), *rules],
                              capture_output=True, text=True)
    assert compiled.returncode == 0, compiled.stderr
    script = next(tmp_path.glob("*.py"))
    base = script.stem
    python = subprocess.run([sys.executable, str(script), "--until", until, *commands], capture_output=True, text=True)
    assert python.returncode == 0, python.stderr
    assert python.stdout == reference.stdout
    program = tmp_path / f"{base}_trace"
    compile_c([tmp_path / f"{base}_trace.c"], program)
    c_args = []
    if commands:
        from pnc.frontend.load import load
        from pnc.model.interface import command_place

        c_args = [command_place(load(str(path)).model), commands[1]]
    assert run_program([str(program), until, *c_args]) == reference.stdout


def test_humanoid_figure5_moves_as_the_paper_says():
    """The differential test is only meaningful if the humanoid really moves."""
    path = REPO / "models" / "humanoid"
    if not path.is_dir():
        pytest.skip("models/humanoid not there yet")
    out = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(path), "--until", "440",
                          *_commands_for(path)], capture_output=True, text=True, check=True).stdout
    assert "HN.gamma=5.000" in out and "TR.beta=-40.000" in out
    assert "HN.alpha=30.000" in out and "HN.alpha=-30.000" in out


def test_until_formatting_matches_precision():
    assert ticks_to_text(440000, 3) == "440.000"
    assert ticks_to_text(7, 0) == "7"
    assert ticks_to_text(5, 2) == "0.05"


# --------------------------------------------------------------------------
# Run-time errors: the same `end error:` line from all three back ends

ERROR_MODELS = {
    "range": ("var x: int = 0 in 0 .. 2;", "on complete { x = x + 1; }"),
    "division": ("var d: int = 0;", "on complete { d = 1 / d; }"),
    "mod": ("var d: fixed = 0;", "on start { d = 1.5 mod d; }"),
    "overflow": ("var d: int = 9223372036854775806;", "on complete { d = d + 1; }"),
    "fixed_product": ("var f: fixed = 4000000000;", "on complete { f = f * f; }"),
    "fail": ("var x: int = 0;", 'on complete { if x == 0 { warn "about to fail"; fail "*/ stop"; } }'),
    "negative_ft": ("var x: int = 0;", "firing_time = now - 1;"),
    "guard": ("var d: int = 0;", "guard 5 / d > 1;"),
}


def _error_model(declaration: str, logic: str) -> str:
    return (f"{declaration}\nmodule m {{ places p; transitions t; arcs {{ p -> t -> p; }} }}\n"
            f"logic t {{ {logic} }}\ndynamics {{ m0 = {{ p: 1 }}; ft = {{ t: 0.5 }}; stop_at = 10; }}\n")


ZENO = "module m { places p; transitions t; arcs { p -> t -> p; } }\ndynamics { m0 = { p: 1 }; stop_at = 1; }\n"
OVERFLOW = ("token Tok { n: int; }\nmodule m { places pQ: Tok[3], pR: Tok[2]; transitions t; arcs { pQ -> t -> pR; } }\n"
            "logic t { select k from pQ; }\n"
            "dynamics { m0 = { pQ: [Tok{n: 1}, Tok{n: 2}, Tok{n: 3}] }; ft = { t: 1 }; stop_at = 10; }\n")


def test_run_time_errors_are_identical_in_all_three(tmp_path):
    _need_gcc()
    from pnc.frontend.load import load_text

    sources = {name: _error_model(*parts) for name, parts in ERROR_MODELS.items()}
    sources.update(zeno=ZENO, queue=OVERFLOW)
    bases, models = [], []
    for name, source in sources.items():
        model = load_text(source, f"{name}.pn").model
        for file, content in render_files(model, f"e_{name}").items():
            (tmp_path / file).write_text(content, encoding="utf-8")
        bases.append(f"e_{name}")
        models.append((name, model))
    (tmp_path / "driver.c").write_text(batch_driver(bases), encoding="utf-8")
    compile_c([tmp_path / "driver.c"], tmp_path / "driver", ["-I", str(tmp_path)])
    seen = set()
    for k, (name, model) in enumerate(models):
        expected = reference_trace(model)
        end = expected.splitlines()[-2]
        assert " end error: " in end, (name, end)
        seen.add(end.split(" end error: ")[1].split(" in ")[0])
        assert python_trace(load_python_controller(tmp_path / f"e_{name}.py"), model.dynamics.stop_at) == expected, name
        assert run_program([str(tmp_path / "driver"), str(k), str(model.dynamics.stop_at)]) == expected, name
    assert {"x out of range", "division by zero", "overflow", "fail", "negative firing time",
            "queue overflow"} <= seen


PNML = """<?xml version="1.0" encoding="UTF-8"?>
<pnml><net id="mutex" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">
  <place id="idle1"><initialMarking><text>1</text></initialMarking></place>
  <place id="idle2"><initialMarking><text>1</text></initialMarking></place>
  <place id="lock"><initialMarking><text>1</text></initialMarking></place>
  <place id="crit1"/><place id="crit2"/>
  <transition id="enter1"/><transition id="enter2"/><transition id="leave1"/><transition id="leave2"/>
  <arc id="a1" source="idle1" target="enter1"/><arc id="a2" source="lock" target="enter1"/>
  <arc id="a3" source="enter1" target="crit1"/><arc id="a4" source="crit1" target="leave1"/>
  <arc id="a5" source="leave1" target="idle1"/><arc id="a6" source="leave1" target="lock"/>
  <arc id="b1" source="idle2" target="enter2"/><arc id="b2" source="lock" target="enter2"/>
  <arc id="b3" source="enter2" target="crit2"/><arc id="b4" source="crit2" target="leave2"/>
  <arc id="b5" source="leave2" target="idle2"/><arc id="b6" source="leave2" target="lock"/>
</page></net></pnml>
"""


def test_a_pnml_net_runs_through_all_three_with_unit_firing_times(tmp_path):
    _need_gcc()
    net = tmp_path / "mutex.pnml"
    net.write_text(PNML, encoding="utf-8")
    reference = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(net), "--until", "6"],
                               capture_output=True, text=True)
    assert reference.returncode == 0, reference.stderr
    assert reference.stdout.splitlines()[:3] == ["0.000 start enter1", "1.000 complete enter1", "1.000 start leave1"]
    out = tmp_path / "out"
    subprocess.run([sys.executable, "-m", "pnc.cli", "compile", str(net), "-o", str(out)], check=True,
                   capture_output=True)
    script = next(out.glob("*.py"))
    python = subprocess.run([sys.executable, str(script), "--until", "6"], capture_output=True, text=True, check=True)
    assert python.stdout == reference.stdout
    compile_c([out / f"{script.stem}_trace.c"], out / "trace")
    assert run_program([str(out / "trace"), "6"]) == reference.stdout


CLOCK_GUARDS = """
var x: fixed = 0;
token Tok { at: fixed; }
module m {
    places p, q, r, pQ: Tok;
    transitions tA, tB, tC, tD;
    arcs { p -> tA -> p; q -> tB -> q; r -> tC; pQ -> tD; }
}
logic tA { guard now >= x + 0.75; on complete { x = now; } }
logic tB { guard (now > 1.5 and now < 2) or now == 3.25; }
logic tC { guard not (now < 2.5); }
logic tD { select k from pQ where k.at <= now; }
dynamics { m0 = { p: 1, q: 1, r: 1, pQ: [Tok{at: 1.125}, Tok{at: 0.5}] }; ft = { allothers: 0.25 }; stop_at = 5; }
"""


def test_guards_on_the_clock_agree_in_all_three(tmp_path):
    """The reference skips provably idle ticks (wake_time); the generated code
    re-checks every tick: the traces must still be the same."""
    _need_gcc()
    from pnc.frontend.load import load_text

    model = load_text(CLOCK_GUARDS, "clock.pn").model
    for name, content in render_files(model, "clk").items():
        (tmp_path / name).write_text(content, encoding="utf-8")
    expected = reference_trace(model)
    assert "3.250 start tB" in expected and "2.500 start tC" in expected and "0.500 start tD" in expected
    assert python_trace(load_python_controller(tmp_path / "clk.py"), model.dynamics.stop_at) == expected
    compile_c([tmp_path / "clk_trace.c"], tmp_path / "clk")
    assert run_program([str(tmp_path / "clk"), "5"]) == expected


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(models_with_resets())
def test_hypothesis_reference_equals_generated_python_with_reset_arcs(tmp_path_factory, model):
    test_hypothesis_reference_equals_generated_python.hypothesis.inner_test(tmp_path_factory, model)
