"""GPenSIM v10's run-time rules, as the numbers every execution shares.

Under `semantics = gpensim` (docs/gpensim.md, "GPenSIM's run-time rules") the
simulator, the generated Python and the generated C run GPenSIM's loop: a
clock that advances in steps of `clock_step` after every loop in which
nothing completed, transitions visited in `scan_order`, and completion
times compared as GPenSIM compares them, in IEEE doubles.  This module
defines those numbers once.
"""

from __future__ import annotations

from dataclasses import replace

from pnc.errors import error
from pnc.model import Model

#: GPenSIM's default MAX_LOOP (set_options), used when there is no stop_at
DEFAULT_MAX_LOOP = 200


def scan_order(model: Model, by_name_only: bool = False) -> list[int]:
    """Transition indices in the order GPenSIM visits enabled transitions:
    priority descending (the priorities the run starts with), ties by name in
    character-code order (pnstruct sorts names with MATLAB's unique();
    firing_start sorts priorities with a stable sort); `by_name_only`: by
    name alone, the order a stable sort by run-time priorities starts from."""
    names = [t.name for t in model.transitions]
    return sorted(range(len(names)), key=lambda i: (0 if by_name_only else -model.priority(names[i]),
                                                    [ord(c) for c in names[i]]))


def smallest_firing_time(model: Model) -> int:
    return min((model.firing_time(t.name) for t in model.transitions), default=0)


def clock_step(model: Model) -> int:
    """GPenSIM's delta_T in ticks: DELTA_TIME, else a quarter of the smallest
    firing time (0 when every firing time is 0: the clock then never moves)."""
    if model.dynamics.delta_time is not None:
        return model.dynamics.delta_time
    smallest = smallest_firing_time(model)
    return smallest // 4


def clock_step_is_exact(model: Model) -> bool:
    """Is the quarter of the smallest firing time a whole number of ticks?"""
    return model.dynamics.delta_time is not None or smallest_firing_time(model) % 4 == 0


def seconds(ticks: int, precision: int) -> float:
    """The double nearest `ticks` / 10**precision TU: what MATLAB reads from the
    decimal the model writes (both are correctly rounded)."""
    return ticks / 10 ** precision


def clock_step_seconds(model: Model) -> float:
    """delta_T as GPenSIM computes it: `0.25 * min ft` in doubles, or DELTA_TIME."""
    if model.dynamics.delta_time is not None:
        return seconds(model.dynamics.delta_time, model.precision)
    return 0.25 * seconds(smallest_firing_time(model), model.precision)


def max_loop(model: Model) -> int | None:
    """The number of loops a run without stop_at makes (None with a stop_at)."""
    if model.dynamics.stop_at is not None:
        return None
    return model.dynamics.max_loop or DEFAULT_MAX_LOOP


def with_semantics(model: Model, semantics: str | None) -> Model:
    """The model under the run-time rules `semantics` ("pnc" or "gpensim"; None keeps
    the model's own).  GPenSIM's clock step must be a whole number of ticks."""
    if semantics is None or semantics == model.dynamics.semantics:
        chosen = model
    else:
        chosen = replace(model, dynamics=replace(model.dynamics, semantics=semantics))
    if chosen.dynamics.semantics == "gpensim":
        check_clock_step(chosen)
    return chosen


def check_clock_step(model: Model) -> None:
    if clock_step_is_exact(model):
        return
    smallest = smallest_firing_time(model) / model.tick_scale()
    raise error(f"GPenSIM's clock step, a quarter of the smallest firing time ({smallest:g} TU), needs more "
                f"than the model's {model.precision} decimals", model.dynamics.span,
                f"write `precision {model.precision + 2};`, or give the step: `delta_time = ...;` in dynamics")
