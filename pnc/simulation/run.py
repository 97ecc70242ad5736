"""A run of a model: its events and how it ended, and the trace text.

`run_controller` drives a controller of the Python runtime (pnc/runtime/
engine.py, over the IR: what `pnc simulate` runs) and returns its `Run`; the
reference simulator (pnc.simulation.reference, the oracle) returns the same
type, so traces, plots and tests read either.  The trace format is
docs/semantics.md, "Trace format".
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from pnc.ir.program import Program
from pnc.ir.text import format_value, ticks_to_text
from pnc.model import EnumValue, Model, TokenValue, Value


@dataclass(frozen=True)
class Event:
    """One line of the trace.  `time` is in ticks; `changes` are (variable,
    new value) for start/complete and (place, tokens) for the final marking,
    which also lists the firings `in_flight` as (transition, completion tick)."""

    time: int
    kind: str  # "start" | "complete" | "warn" | "end" | "marking"
    transition: str | None = None
    changes: tuple[tuple[str, Value], ...] = ()
    message: str = ""
    in_flight: tuple[tuple[str, int], ...] = ()


@dataclass(frozen=True)
class Run:
    events: tuple[Event, ...]
    end_time: int
    reason: str                     # "stop" | "quiescent" | "deadlock" | "error: <message>"
    marking: tuple[tuple[str, int], ...]
    variables: tuple[tuple[str, Value], ...]
    precision: int = 3
    in_flight: tuple[tuple[str, int], ...] = ()  # (transition, completion tick) at the end, in completion order
    refused: tuple[tuple[str, int], ...] = ()   # pushes refused (a full queue): (place, index among its tokens)


# --------------------------------------------------------------------------
# The runtime's run as a Run


def run_controller(program: Program, controller_class, until: int | None,
                   tokens: Mapping[str, list[TokenValue]] | None = None, arrivals=()) -> Run:
    """Push `tokens` at time 0 into a new controller, add the plain tokens of
    `arrivals` ((tick, place, count)) at their times, run it until `until`
    ticks (None: GPenSIM's max_loop loops) and finish it (its `end` and
    `marking` events)."""
    controller, refused = started_controller(program, controller_class, tokens)
    for tick, place, count in sorted(arrivals):
        if tick >= until:
            break
        controller.advance_to_ticks(tick)
        controller.add_tokens(place, count)
    controller.run_until_ticks(until)
    return finished_run(program, controller, until, refused)


def started_controller(program: Program, controller_class, tokens: Mapping[str, list[TokenValue]] | None = None):
    """A new controller with `tokens` (place -> model tokens) pushed at time 0, and the pushes a full queue
    refused ((place, index among its tokens): the run goes on without them)."""
    controller = controller_class()
    enums = {(e.name, m): i for e in program.enums for i, (m, _) in enumerate(e.members)}
    refused = tuple((place, i) for place, values in (tokens or {}).items() for i, token in enumerate(values)
                    if not controller.push(place, tuple(_raw(enums, v) for v in token.values)))
    return controller, refused


def finished_run(program: Program, controller, until: int, refused: tuple[tuple[str, int], ...] = ()) -> Run:
    """Finish a controller that has run every instant before `until` (its
    `end` and `marking` events) and return its run (with the pushes `refused`)."""
    controller.finish_ticks(until)
    values = _Values(program)
    events = tuple(_event(values, e) for e in controller.events())
    end, marking = events[-2], events[-1]
    return Run(events, end.time, end.message, marking.changes,
               tuple((v.name, values.value(v.index, raw)) for v, raw in zip(program.variables, controller.vars)),
               program.precision, marking.in_flight, refused)


def refusal_note(place: str, pushed: int, refused: list[int]) -> str:
    """The warning for the tokens a full queue refused; the generated Python CLI prints the same
    (pnc.runtime.engine.refusal_note: the runtime imports nothing of pnc), the C trace program too."""
    return (f"warning: {place} was full: {len(refused)} of the {pushed} tokens pushed into it refused "
            f"(the first is token {refused[0] + 1}): the run goes on without them")


def _raw(enums, value) -> int:
    return enums[(value.enum, value.member)] if isinstance(value, EnumValue) else int(value)


class _Values:
    """Raw runtime values -> model values (fixed and int as ints, bools, enum members)."""

    def __init__(self, program: Program):
        self.program = program

    def value(self, var: int, raw: int) -> Value:
        row = self.program.variables[var]
        if row.kind == "bool":
            return bool(raw)
        if row.kind == "enum":
            enum = self.program.enums[row.enum]
            return EnumValue(enum.name, enum.members[raw][0])
        return int(raw)


def _event(values: _Values, e) -> Event:
    program = values.program
    if e.kind == "marking":
        return Event(e.time, "marking", None, tuple((program.places[p].name, n) for p, n in e.raw_changes),
                     in_flight=tuple((program.transitions[t].name, c) for t, c in e.in_flight))
    if e.kind == "end":
        return Event(e.time, "end", None, (), e.message)
    changes = tuple((program.variables[i].name, values.value(i, v)) for i, v in e.raw_changes)
    return Event(e.time, e.kind, program.transitions[e.index].name, changes, e.message)


# --------------------------------------------------------------------------
# The trace


def format_event(model: Model, event: Event) -> str:
    time = ticks_to_text(event.time, model.precision)
    if event.kind in ("start", "complete"):
        types = {v.name: v.type for v in model.variables}
        changes = "".join(f" {n}={format_value(v, types[n], model.precision)}" for n, v in event.changes)
        return f"{time} {event.kind} {event.transition}{changes}"
    if event.kind == "warn":
        return f"{time} warn {event.transition} {event.message}"
    if event.kind == "end":
        return f"{time} end {event.message}"
    firing = "".join(f" {t}@{ticks_to_text(c, model.precision)}" for t, c in event.in_flight)
    return f"{time} marking" + "".join(f" {p}={n}" for p, n in event.changes) + (f" firing{firing}" if firing else "")


def format_trace(model: Model, run: Run) -> str:
    return "".join(format_event(model, event) + "\n" for event in run.events)
