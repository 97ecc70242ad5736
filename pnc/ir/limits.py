"""Run-time limits, shared by the simulator and the generated code.

The analyser's proven bounds (passed in, never fetched here) choose the C
integer width of every token counter and the capacity of the token queues.
The reference simulator applies the same limits, so every execution agrees
even when a queue overflows.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.model import Model

#: a zero-time cycle: this many events at one instant end the run with an error
MAX_EVENTS_PER_INSTANT = 100_000
#: queue capacity of a typed place with neither a declared `[N]` nor a proven bound
DEFAULT_QUEUE_CAPACITY = 16
#: the same in `pnc simulate`, which never stops on a capacity the user did not choose: the
#: queue grows (a Python list) up to what a 32-bit counter holds
GROWN_QUEUE_CAPACITY = 2 ** 32 - 1

_WIDTHS = ((8, 2 ** 8 - 1), (16, 2 ** 16 - 1), (32, 2 ** 32 - 1))


def zeno_message() -> str:
    return f"zeno: more than {MAX_EVENTS_PER_INSTANT} events at one instant"


@dataclass(frozen=True)
class Limits:
    bounds: tuple[tuple[str, int | None], ...]  # proven bound per place (None = unproven)
    capacity: dict[str, int]                    # typed place -> queue capacity
    capacity_origin: dict[str, str]             # "declared" | "proven bound" | "default" | "unbounded (simulation)"
    counter_bits: int                           # width of every token counter in C
    counter_max: int                            # deposits beyond this are a run-time error
    in_flight: int = 0                          # proven most firings in flight at once (0: not known)

    def unproven(self) -> tuple[str, ...]:
        return tuple(p for p, b in self.bounds if b is None)


def run_limits(model: Model, bounds: dict[str, int | None], in_flight: int | None = None,
               grow: bool = False) -> Limits:
    """Queue capacities and counter widths from the proven `bounds` (place ->
    bound, None where none is proven); `in_flight`: the proven most firings in
    flight at once (pnc.analysis.concurrency), else the number of transitions
    (a transition fires one at a time).  `grow`: a simulation's limits, in which
    a queue with neither a declared nor a proven capacity is unbounded (a
    controller's default is a guess `pnc compile` names; a simulation must not
    stop on it, as GPenSIM's places are unbounded)."""
    capacity, origin = {}, {}
    for place in model.places:
        if place.token_type is None:
            continue
        if place.capacity is not None:
            capacity[place.name], origin[place.name] = place.capacity, "declared"
        elif bounds.get(place.name) is not None:
            # tokens pushed from outside come on top of what the net itself can
            # put there, so never go below the default
            capacity[place.name] = max(bounds[place.name], DEFAULT_QUEUE_CAPACITY)
            origin[place.name] = "proven bound"
        elif grow:
            capacity[place.name], origin[place.name] = GROWN_QUEUE_CAPACITY, "unbounded (simulation)"
        else:
            capacity[place.name], origin[place.name] = DEFAULT_QUEUE_CAPACITY, "default"
    needed = [capacity.get(p.name, bounds.get(p.name)) for p in model.places]
    bits, limit = _WIDTHS[-1]
    if all(n is not None for n in needed):
        bits, limit = next(((b, m) for b, m in _WIDTHS if max(needed, default=0) <= m), _WIDTHS[-1])
    flying = len(model.transitions) if in_flight is None else min(in_flight, len(model.transitions))
    return Limits(tuple((p.name, bounds.get(p.name)) for p in model.places), capacity, origin, bits, limit,
                  max(flying, 1))
