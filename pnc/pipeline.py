"""The pipeline, written down in one place.

    load       pnc.frontend     text (pnc DSL, GPenSIM .m, PNML) -> a validated Model
    bounds     pnc.analysis     proven token bounds and most firings in flight
    lower      pnc.ir           Model + bounds -> the IR (pnc.ir.program.Program)
    emit       pnc.backends     IR -> Python controller, C header, C trace program
    simulate   pnc.simulation   the Python runtime (pnc/runtime/engine.py) over the IR

The order matters in one place: bounds must be known before lowering, because
they choose the integer widths and the queue capacities, and every execution
reads the very same IR, so that they agree even when a queue overflows.
`pnc simulate` runs the generated Python module itself (the runtime plus the
IR's tables and logic), so it is the Python execution; the reference
simulator (pnc.simulation.reference, the Model-level oracle) is for the tests.
Phases never call back up this list; this module is the only one that
strings them together (the CLI and pnc's Python API call it).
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
    from pnc.ir.program import Program
    from pnc.simulation.run import Run

#: the analyser's exploration cap when it is asked for bounds at compile/simulate time
BOUNDS_MAX_STATES = 2_000


def load(path, allow_roots=()) -> LoadResult:
    """Read and validate a model: a .pn file or folder, GPenSIM .m files, PNML.
    It reads files only inside its folder and `allow_roots` (docs/security.md)."""
    from pnc.frontend.load import load as load_model

    return load_model(path, allow_roots)


def model_of(model) -> Model:
    """The Model itself, from a Model or from `load`'s LoadResult (the Python API takes either);
    anything else is a TypeError that says what to pass, rather than an AttributeError deep
    inside a phase."""
    from pnc.frontend.load import LoadResult

    if isinstance(model, LoadResult):
        return model.model
    if isinstance(model, Model):
        return model
    raise TypeError(f"expected a model: pnc.load(path) or its .model, not {type(model).__name__}")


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


@functools.lru_cache(maxsize=32)
def proven_concurrency(model: Model) -> int | None:
    """The analyser's bound on the firings in flight at once (None when it fails:
    then the C engine keeps room for one firing per transition)."""
    from pnc.analysis.analyse import proven_concurrency as analysed

    try:
        return analysed(model)
    except Exception as problem:  # noqa: BLE001 - an analyser bug must not stop a compile
        print(f"pnc: note: no proven bound on the firings in flight ({type(problem).__name__}: {problem})",
              file=sys.stderr)
        return None


def limits(model: Model) -> Limits:
    """The run-time limits every execution of `model` applies."""
    from pnc.ir.limits import run_limits

    return run_limits(model, proven_bounds(model), proven_concurrency(model))


def lowered(model: Model, base: str | None = None, grow: bool = False) -> Program:
    """The model as the IR, with its proven bounds; its run-time policy (pnc's
    rules or GPenSIM's) is the model's `semantics`.  `grow`: for a simulation,
    whose queues without a declared or proven capacity are unbounded."""
    from pnc.ir.lower import lower

    return lower(model, proven_bounds(model), base, proven_concurrency(model), grow)


def render_files(model: Model, base: str | None = None) -> dict[str, str]:
    """Every output file's name and content, all with one build id (pnc.backends.build_id);
    nothing is written here."""
    from pnc.backends import build_id
    from pnc.backends.c import render_header, render_trace_program
    from pnc.backends.python import render_python
    from pnc.backends.templates import template_environment

    program = lowered(model, base)
    env = template_environment()
    placeholder = build_id.stand_in()
    return build_id.stamped({
        f"{program.base}.py": render_python(program, env, build_id=placeholder),
        f"{program.base}.h": render_header(program, env, build_id=placeholder),
        f"{program.base}_trace.c": render_trace_program(program, env, build_id=placeholder),
    }, placeholder)


def compile_model(model: Model, directory: str | Path, base: str | None = None) -> list[Path]:
    """Write the generated files into `directory`: all of them or none
    (pnc.output.write_all), so a failing compile leaves the old files."""
    from pnc.output import write_all

    return write_all(directory, render_files(model, base))


@functools.lru_cache(maxsize=8)
def python_controller(model: Model, base: str | None = None, grow: bool = False):
    """(IR, controller class) of the generated Python module, executed in memory (`grow`: with a
    simulation's unbounded queues, see lowered)."""
    from pnc.backends.python import load_python_module

    program = lowered(model, base, grow)
    return program, load_python_module(program).CONTROLLER


def simulate(model: Model, *, until: int | None = None,
             tokens: Mapping[str, list[TokenValue]] | None = None, arrivals=(), grow: bool = False,
             watch=None, inputs=(), seed: int = 0) -> Run:
    """One run of the Python runtime over the model's IR (what `pnc simulate`
    prints): from the initial marking until `until` ticks (default: the
    model's `stop_at`, else DEFAULT_HORIZON_TU, or under GPenSIM's rules its
    MAX_LOOP loops), after pushing `tokens`
    (place name -> tokens, FIFO order) at time 0, with the plain tokens of
    `arrivals` ((tick, place, count)) added and the sensor values of `inputs`
    ((tick, input, value)) written at the beginning of their instant.
    Run-time errors of the model end the run with reason `error: ...`;
    they are not exceptions.  `grow` (what `pnc simulate` runs): a queue with neither a declared nor a proven capacity never overflows.
    `watch` (pnc.simulation.run.Watch) stops a long run at an event count
    or a memory ceiling, with reason `limit: ...`.  `seed` keys the random draws (docs/semantics.md,
    "Random draws")."""
    from pnc.simulation.run import run_controller

    if arrivals and model.dynamics.semantics == "gpensim":
        raise _no_arrivals_under_gpensim()
    program, controller = python_controller(model, grow=grow)
    return run_controller(program, controller, program.default_until if until is None else until, tokens, arrivals,
                          watch, inputs, seed)


def simulate_tu(model: Model, until=None, tokens=None, seed: int = 0, limits=(None, None)) -> Run:
    """`pnc.simulate`: `simulate` with `until` in TU (int, str, Decimal),
    `tokens` as the CLI takes them (pnc.frontend.tokens.api_tokens), the seed of the random draws
    and `limits` (max events, max MiB of RSS; None: none), checked as `pnc simulate` checks them."""
    from pnc.frontend.tokens import api_tokens, parse_time
    from pnc.simulation.run import Watch

    ticks = None if until is None else parse_time(str(until), model.precision, "pnc.simulate(until=...)")
    max_events, max_memory_mib = (_api_limit(value, name) for value, name in zip(limits, API_LIMITS))
    pushes, arrivals = api_tokens(model, tokens)
    return simulate(model, until=ticks, tokens=pushes, arrivals=arrivals, seed=seed,
                    watch=Watch(max_events, max_memory_mib))


#: the keyword arguments of `pnc.simulate` that bound a run, in `simulate_tu`'s `limits` order
API_LIMITS = ("max_events", "max_memory_mib")


def _api_limit(value, name: str) -> int | None:
    """A limit as given to pnc.simulate: None, or a positive int (a located-in-words PncError else)."""
    from pnc.errors import error

    if value is None or (isinstance(value, int) and not isinstance(value, bool) and value > 0):
        return value
    raise error(f"pnc.simulate({name}=...) takes a positive int or None (no limit), not {value!r}")


def _no_arrivals_under_gpensim():
    from pnc.errors import error

    return error("plain tokens at given times (--tokens PLACE@T) run under pnc's rules only", hint="add --semantics pnc")


def reference_simulate(model: Model, *, until: int | None = None,
                       tokens: Mapping[str, list[TokenValue]] | None = None, arrivals=(), inputs=(),
                       seed: int = 0) -> Run:
    """One run of the reference simulator (the oracle) with the model's run-time limits; `inputs`: sensor
    values (tick, input, value) written at their times; `seed` keys the random draws."""
    if model.dynamics.semantics == "gpensim":
        from pnc.simulation.gpensim_loop import simulate_gpensim

        if arrivals or inputs:
            raise _no_arrivals_under_gpensim()
        return simulate_gpensim(model, limits(model), until=until, tokens=tokens, seed=seed)
    from pnc.simulation.reference import simulate as run

    return run(model, limits(model), until=until, tokens=tokens, arrivals=arrivals, inputs=inputs, seed=seed)
