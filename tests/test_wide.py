"""Models with more than 255 transitions (issue 16: the closed-loop humanoid has 297).

The C engine's index types follow the model's sizes (pnc.backends.c: `_unsigned`): a transition's
index and rank, a logic body's, a wake-up slot's, a place's are 8-bit up to 255 and 16-bit beyond, with
"none" the largest number of the table's type.  Seeded random models past 255 transitions run through the
three executions (the reference simulator, the generated Python, the generated C through `run_until` and
through `tick` with one unit of work per call), and the header builds warning-free under gcc's strict flags,
clang's -Weverything (docs/firmware.md, "Compilers") and avr-gcc for the ATmega328P, where int is 16 bits.
"""

from __future__ import annotations

import shutil
import subprocess

import pytest

from pnc.backends.targets import target
from pnc.pipeline import lowered, render_files
from randomnets import (STRICT_C, WIDE_TRANSITIONS, batch_driver, compile_c, have_gcc, load_python_controller,
                        python_trace, reference_trace, run_program, wide_model)
from test_realtime_c import CLANG_ACCEPTED
from tools import require

#: seeds whose runs go on long enough to fire transitions past index 255 (the test checks that they do)
SEEDS = (3, 5, 6, 7)


@pytest.fixture(scope="module")
def wide(tmp_path_factory):
    require("gcc", have_gcc())
    directory = tmp_path_factory.mktemp("wide")
    bases, models = [], []
    for seed in SEEDS:
        model, base = wide_model(seed), f"w{seed}"
        for name, content in render_files(model, base).items():
            (directory / name).write_text(content, encoding="utf-8")
        bases.append(base)
        models.append(model)
    compile_c([_written(directory / "driver.c", batch_driver(bases))], directory / "driver", ["-I", str(directory)])
    compile_c([_written(directory / "by_tick.c", batch_driver(bases, tick_work=1))], directory / "by_tick",
              ["-I", str(directory)])
    return directory, bases, models


def _written(path, text: str):
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize("k", range(len(SEEDS)))
def test_a_model_past_255_transitions_runs_the_same_in_the_three_executions(wide, k):
    directory, bases, models = wide
    model, until = models[k], models[k].dynamics.stop_at
    assert WIDE_TRANSITIONS[0] <= len(model.transitions) <= WIDE_TRANSITIONS[1]
    expected = reference_trace(model)
    index = {t.name: i for i, t in enumerate(model.transitions)}
    started = [index[line.split()[2]] for line in expected.splitlines() if line.split()[1] == "start"]
    assert max(started) > 255, "no transition past index 255 fired: the seed no longer covers the 16-bit indices"
    assert python_trace(load_python_controller(directory / f"{bases[k]}.py"), until) == expected
    assert run_program([str(directory / "driver"), str(k), str(until)]) == expected
    assert run_program([str(directory / "by_tick"), str(k), str(until)]) == expected


def test_the_wide_headers_use_16_bit_transition_indices(wide):
    directory, bases, models = wide
    for base, model in zip(bases, models):
        header = (directory / f"{base}.h").read_text(encoding="utf-8")
        assert "#define PNC_TRANSITION_T uint16_t" in header and "#define PNC_RANK_T uint16_t" in header
        assert lowered(model).transitions[-1].index > 255


@pytest.mark.parametrize("compiler", ["gcc", "clang", "avr-gcc"])
@pytest.mark.parametrize("options", [[], ["-DPNC_TRACE=0", "-DPNC_CALLBACKS=0"]])
def test_a_wide_header_builds_clean_with_strict_flags(wide, tmp_path, compiler, options):
    if shutil.which(compiler) is None:
        require(compiler, False)
    directory, bases, _ = wide
    flags = {"gcc": STRICT_C, "clang": ["-std=c99", "-Weverything", "-Werror", *CLANG_ACCEPTED],
             "avr-gcc": [*target("atmega328p").flags, *STRICT_C]}[compiler]
    for base in bases:
        source = _written(tmp_path / f"{base}.c", f'#define {base.upper()}_IMPLEMENTATION\n#include "{base}.h"\n')
        built = subprocess.run([compiler, *flags, *options, "-I", str(directory), "-c", "-o", str(tmp_path / "x.o"),
                                str(source)], capture_output=True, text=True)
        assert built.returncode == 0, f"{compiler} {base}:\n{built.stderr[-4000:]}"
