"""Reference simulator == generated Python == compiled C, byte for byte.

- 30 seeded random models (tests/randomnets.py) are generated, their C
  headers compiled ONCE into one sanitized program (address + undefined
  behaviour), and each model's three traces compared;
- hypothesis drives many more random models through reference vs Python
  (in-process, no compiler, so it stays fast);
- every model in the repository (the humanoid with its figure-5 commands)
  goes through the real CLI: `pnc simulate`, `python X.py`, `X_trace`.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from pnc.generate import render_files
from pnc.lower import ticks_to_text
from randomnets import (batch_driver, compile_c, have_gcc, load_python_controller, models, python_trace,
                        reference_trace, run_program, seeded_model)

REPO = Path(__file__).resolve().parent.parent
SEEDS = range(1000, 1030)
CI = os.environ.get("CI") == "true"


def _need_gcc():
    if not have_gcc():
        if CI:
            pytest.fail("gcc is required in CI")
        pytest.skip("gcc not installed (CI installs it)")


@pytest.fixture(scope="session")
def batch(tmp_path_factory):
    """The seeded models, their generated files, and one compiled C program for all of them."""
    _need_gcc()
    directory = tmp_path_factory.mktemp("batch")
    bases, built = [], []
    for seed in SEEDS:
        model = seeded_model(seed)
        base = f"m{seed}"
        for name, content in render_files(model, base).items():
            (directory / name).write_text(content, encoding="utf-8")
        bases.append(base)
        built.append((seed, model, base))
    driver = directory / "driver.c"
    driver.write_text(batch_driver(bases), encoding="utf-8")
    program = directory / "driver"
    compile_c([driver], program, ["-I", str(directory)])
    return directory, program, built


@pytest.mark.parametrize("k", range(len(SEEDS)))
def test_random_model_three_backends_agree(batch, k):
    directory, program, built = batch
    seed, model, base = built[k]
    until = model.dynamics.stop_at
    expected = reference_trace(model)
    python = python_trace(load_python_controller(directory / f"{base}.py"), until)
    c = run_program([str(program), str(k), str(until)])
    assert python == expected, f"seed {seed}: generated Python differs from the reference"
    assert c == expected, f"seed {seed}: compiled C differs from the reference"


def test_random_batch_covers_the_semantics(batch):
    """The batch is only worth something if it exercises the interesting paths."""
    _, _, built = batch
    traces = [reference_trace(model) for _, model, _ in built]
    joined = "".join(traces)
    assert joined.count(" start ") > 100
    assert " warn " in joined
    assert "end error:" in joined
    assert "end deadlock" in joined and "end stop" in joined
    assert any(lg.selects and any(s.where is not None for s in lg.selects) for _, m, _ in built for lg in m.logic)
    assert any(a.inhibitor for _, m, _ in built for a in m.arcs)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(models())
def test_hypothesis_reference_equals_generated_python(tmp_path_factory, model):
    directory = tmp_path_factory.mktemp("hyp")
    files = render_files(model, "h")
    (directory / "h.py").write_text(files["h.py"], encoding="utf-8")
    module = load_python_controller(directory / "h.py")
    assert python_trace(module, model.dynamics.stop_at) == reference_trace(model)


# --------------------------------------------------------------------------
# Every model in the repository, through the real command line


def _repo_models():
    found = []
    for path in sorted((REPO / "models").iterdir()) if (REPO / "models").is_dir() else []:
        if path.is_dir() or path.suffix in (".pn", ".pnml"):
            found.append(path)
    return found


def _commands_for(path: Path) -> list[str]:
    figure5 = path / "commands" / "figure5.csv" if path.is_dir() else None
    return ["--commands", str(figure5)] if figure5 and figure5.exists() else []


@pytest.mark.parametrize("path", _repo_models(), ids=lambda p: p.name)
def test_repository_model_three_backends_agree(tmp_path, path):
    _need_gcc()
    commands = _commands_for(path)
    until = "440" if commands else "50"
    reference = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(path), "--until", until, *commands],
                               capture_output=True, text=True)
    assert reference.returncode == 0, reference.stderr
    compiled = subprocess.run([sys.executable, "-m", "pnc.cli", "compile", str(path), "-o", str(tmp_path)],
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
        from pnc.parse import load
        from pnc.simulate import command_place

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
