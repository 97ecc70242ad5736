"""pnc: a Petri-net model compiler.

The pipeline (pnc.pipeline strings the phases together, in this order):

    pnc.frontend    text (pnc DSL, GPenSIM .m, PNML) -> a validated pnc.model.Model
    pnc.analysis    reachability, coverability, liveness, invariants, proven bounds
    pnc.ir          Model + proven bounds -> the IR every execution reads (docs/ir.md)
    pnc.runtime     the runtimes as source files (Python engine, C engine)
    pnc.simulation  runs of the Python runtime; the reference simulator (the oracle)
    pnc.backends    Python controller, C header, PNML and .pn text
    pnc.reports     verdicts, plots and pictures for people
    pnc.cli         the `pnc` command

The Python API is four functions; each imports its phase only when called,
so `import pnc` stays cheap.  `analyse`, `compile` and `simulate` take the
model or what `load` returned (a LoadResult, whose warnings are then the
caller's to show):

    result = pnc.load("models/humanoid")           # LoadResult: .model, .warnings
    report = pnc.analyse(result.model)            # analysis Report (.to_json())
    files = pnc.compile(result.model, "out")      # paths written
    run = pnc.simulate(result.model, until=440)   # simulation Run (.events in ticks, .reason); until in TU
"""

from __future__ import annotations

from pnc.version import __version__


def load(path):
    """Read and validate a model (a .pn file or folder, GPenSIM .m files, PNML)."""
    from pnc.pipeline import load as load_model

    return load_model(path)


def analyse(model, **options):
    """Verify each module (closed by its ports) and the composed model.
    Options are those of pnc.analysis.analyse.analyse_model."""
    from pnc.analysis.analyse import analyse_model
    from pnc.pipeline import model_of

    return analyse_model(model_of(model), **options)


def compile(model, directory, base=None):  # noqa: A001 - the verb users know, as in `pnc compile`
    """Write the Python controller and the C header into `directory`."""
    from pnc.pipeline import compile_model, model_of

    return compile_model(model_of(model), directory, base)


def simulate(model, *, until=None, tokens=None, seed=0, max_events=5_000_000, max_memory_mib=4096):
    """Run the model (pnc's Python runtime over its IR), as `pnc simulate` does.

    `until`: the stop time in TU (an int, a str such as "12.5" or a Decimal;
    default: the model's stop_at, else 1000 TU).  `tokens`: place -> what
    `--tokens`/`--commands` give: for a typed place a list of records (dicts
    {field: value}) or a CSV path; for a plain place a count (tokens at time
    0), a list of times in TU (one token at each; or (time, count) pairs) or a
    CSV path.  `seed` (an int in 0 .. 2**64 - 1): the run's random draws
    (docs/semantics.md, "Random draws"; the same seed gives the same run).
    `max_events` and `max_memory_mib` are `pnc simulate`'s --max-events and --max-memory, with
    their defaults (None: no limit): the run stops after the instant of its `max_events`-th
    event, or once the process's RSS reaches `max_memory_mib` MiB, and its reason is then
    "limit: ..." (as the trace's `end` line says), never a MemoryError.  The Run's event times are ticks (Run.precision decimals of a
    TU).  Bad input raises pnc.errors.PncError, which says what is wrong."""
    from pnc.pipeline import model_of, simulate_tu

    return simulate_tu(model_of(model), until, tokens, seed, limits=(max_events, max_memory_mib))


__all__ = ["__version__", "load", "analyse", "compile", "simulate"]
