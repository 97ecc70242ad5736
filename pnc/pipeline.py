"""The pipeline, written down in one place.

    load       pnc.frontend     text (pnc DSL, GPenSIM .m, PNML) -> a validated Model
    bounds     pnc.analysis     proven token bounds of the model's P/T skeleton
    lower      pnc.ir           Model + bounds -> flat tables (Lowered)
    emit       pnc.backends     Lowered -> Python controller, C header, C trace program
    simulate   pnc.simulation   the reference timed simulator, with the same limits

The order matters in one place: bounds must be known before lowering, because
they choose the C integer widths and the queue capacities, and the simulator
must run with the very same limits, so that every execution agrees even when
a queue overflows.  Phases never call back up this list; this module is the
only one that strings them together (the CLI and pnc's Python API call it).
"""

from __future__ import annotations

import functools
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Mapping

from pnc.model import Model, TokenValue

if TYPE_CHECKING:  # the phases are imported when they run
    from pnc.frontend.load import LoadResult
    from pnc.ir.limits import Limits
    from pnc.ir.rows import Lowered
    from pnc.simulation.simulate import Run

#: the analyser's exploration cap when it is asked for bounds at compile/simulate time
BOUNDS_MAX_STATES = 2_000


def load(path) -> LoadResult:
    """Read and validate a model: a .pn file or folder, GPenSIM .m files, PNML."""
    from pnc.frontend.load import load as load_model

    return load_model(path)


@functools.lru_cache(maxsize=32)
def proven_bounds(model: Model) -> dict[str, int | None]:
    """The analyser's proven token bounds (`pnc.analysis.analyse.proven_bounds`:
    sound for any tokens pushed into the input places, and free of any clock,
    so the output bytes do not depend on the machine), or all unproven when it
    fails: the controllers then get wide checked counters, which is always
    safe.  Cached per model, since the simulator and the code generator must
    use the very same limits."""
    from pnc.analysis.analyse import proven_bounds as analysed_bounds

    try:
        return analysed_bounds(model, max_states=BOUNDS_MAX_STATES)
    except Exception as problem:  # noqa: BLE001 - an analyser bug must not stop a compile
        print(f"pnc: note: no proven bounds ({type(problem).__name__}: {problem}); using checked 32-bit counters",
              file=sys.stderr)
        return {p.name: None for p in model.places}


def limits(model: Model) -> Limits:
    """The run-time limits every execution of `model` applies."""
    from pnc.ir.limits import run_limits

    return run_limits(model, proven_bounds(model))


def lowered(model: Model, base: str | None = None) -> Lowered:
    """The model as the back ends' tables, with its proven bounds."""
    from pnc.ir.lower import lower

    return lower(model, proven_bounds(model), base)


def render_files(model: Model, base: str | None = None) -> dict[str, str]:
    """Every output file's name and content; nothing is written here."""
    from pnc.backends.c import render_header, render_trace_program
    from pnc.backends.python import render_python
    from pnc.backends.templates import template_environment

    low = lowered(model, base)
    env = template_environment()
    return {
        f"{low.base}.py": render_python(low, env),
        f"{low.base}.h": render_header(low, env),
        f"{low.base}_trace.c": render_trace_program(low, env),
    }


def compile_model(model: Model, directory: str | Path, base: str | None = None) -> list[Path]:
    """Write the generated files into `directory`: all of them or none
    (pnc.output.write_all), so a failing compile leaves the old files."""
    from pnc.output import write_all

    return write_all(directory, render_files(model, base))


def simulate(model: Model, *, until: int | None = None,
             tokens: Mapping[str, list[TokenValue]] | None = None) -> Run:
    """One run of the reference simulator with the model's run-time limits
    (see pnc.simulation.simulate.simulate)."""
    from pnc.simulation.simulate import simulate as run

    return run(model, limits(model), until=until, tokens=tokens)
