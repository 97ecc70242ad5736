"""A run of a model: its events and how it ended, and the trace text.

`run_controller` drives a controller of the Python runtime (pnc/runtime/
engine.py, over the IR: what `pnc simulate` runs) and returns its `Run`; the
reference simulator (pnc.simulation.reference, the oracle) returns the same
type, so traces, plots and tests read either.  The trace format is
docs/semantics.md, "Trace format".
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

from pnc.ir.program import Program
from pnc.memory import Ceiling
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
    reason: str                     # "stop" | "quiescent" | "deadlock" | "error: <message>" | "limit: <what>"
    marking: tuple[tuple[str, int], ...]
    variables: tuple[tuple[str, Value], ...]
    precision: int = 3
    in_flight: tuple[tuple[str, int], ...] = ()  # (transition, completion tick) at the end, in completion order
    refused: tuple[tuple[str, int], ...] = ()   # pushes refused (a full queue): (place, index among its tokens)


# --------------------------------------------------------------------------
# The runtime's run as a Run


#: instants between two looks at the memory (and two updates of the progress line)
INSTANTS_PER_CHECK = 256


class Watch:
    """What keeps a long run in bounds (`pnc simulate --max-events/--max-memory`):
    between instants it counts the events and measures the process's RSS
    (pnc.memory), and it stops the run at the first limit reached, or when an
    allocation fails with MemoryError.  `progress(now_ticks, events)`, if
    given, is told where the run is at every check (a line on a terminal)."""

    def __init__(self, max_events: int | None = None, max_memory_mib: int | None = None, progress=None):
        self.max_events, self.ceiling, self.progress = max_events, Ceiling(max_memory_mib), progress
        self.events: list = []       # the runtime's events taken so far, in order
        self.stopped: str | None = None  # the limit that stopped the run, as the trace's `end` says it
        self.instants = 0            # over every call: a plant's loop runs one or two instants a call

    def run(self, controller, until) -> bool:
        """`controller.run_until_ticks(until)`, checked; False if a limit stopped it."""
        try:
            while self.stopped is None and controller.step_ticks(until):
                self.instants += 1
                self._check(controller, self.instants % INSTANTS_PER_CHECK == 0)
        except MemoryError:  # what the ceiling did not foresee (ulimit -v): keep the run so far
            self.stopped = "limit: out of memory"
        return self.stopped is None

    def _check(self, controller, probe: bool) -> None:
        """The events after each instant; the memory and the progress line every few instants."""
        self.events.extend(controller.events())
        if self.max_events is not None and len(self.events) >= self.max_events:
            self.stopped = f"limit: {len(self.events)} events (--max-events {self.max_events})"
        elif probe and self.ceiling.reached():
            self.stopped = f"limit: memory (--max-memory {self.ceiling.mib} MiB)"
        elif probe and self.progress is not None:
            self.progress(controller.now, len(self.events))


def run_controller(program: Program, controller_class, until: int | None,
                   tokens: Mapping[str, list[TokenValue]] | None = None, arrivals=(),
                   watch: Watch | None = None, inputs=(), seed: int = 0) -> Run:
    """Push `tokens` at time 0 into a new controller, add the plain tokens of
    `arrivals` ((tick, place, count)) and write the sensor values of `inputs`
    ((tick, input, model value)) at their times, run it until `until` ticks
    (None: GPenSIM's max_loop loops) and finish it (its `end` and `marking`
    events).  `watch` stops it early at its limits: the run ends then, with
    reason `limit: ...`, where it stopped.  `seed` keys the random draws."""
    watch = watch or Watch()
    controller, refused = started_controller(program, controller_class, tokens, seed)
    enums = {(e.name, m): i for e in program.enums for i, (m, _) in enumerate(e.members)}
    numbers = {v.name: k for k, v in enumerate(program.inputs)}
    due = sorted([(tick, 0, i, place, count) for i, (tick, place, count) in enumerate(arrivals)]
                 + [(tick, 1, i, name, value) for i, (tick, name, value) in enumerate(inputs)], key=lambda d: d[:3])
    for tick, kind, _, what, amount in due:
        if (until is not None and tick >= until) or not watch.run(controller, tick):
            break
        controller.advance_to_ticks(tick)
        if kind == 0:
            controller.add_tokens(what, amount)
        else:
            controller.set_input_raw(numbers[what], _raw(enums, amount))
    watch.run(controller, until)
    return finished_run(program, controller, until, refused, watch)


def started_controller(program: Program, controller_class, tokens: Mapping[str, list[TokenValue]] | None = None,
                       seed: int = 0):
    """A new controller (its random draws keyed by `seed`) with `tokens` (place -> model tokens) pushed at
    time 0, and the pushes a full queue refused ((place, index among its tokens): the run goes on without them)."""
    controller = controller_class(seed=seed) if seed else controller_class()
    enums = {(e.name, m): i for e in program.enums for i, (m, _) in enumerate(e.members)}
    refused = tuple((place, i) for place, values in (tokens or {}).items() for i, token in enumerate(values)
                    if not controller.push(place, tuple(_raw(enums, v) for v in token.values)))
    return controller, refused


def finished_run(program: Program, controller, until: int, refused: tuple[tuple[str, int], ...] = (),
                 watch: Watch | None = None) -> Run:
    """Finish a controller that has run every instant before `until` (its
    `end` and `marking` events) and return its run (with the pushes `refused`).
    A run a `watch` stopped ends where it stopped, with the watch's reason."""
    stopped = watch.stopped if watch is not None else None
    controller.finish_ticks(controller.now if stopped else until)
    values = _Values(program)
    taken = (watch.events if watch is not None else []) + controller.events()
    events = [_event(values, e) for e in taken]
    if stopped:
        events[-2] = replace(events[-2], message=stopped)
    end, marking = events[-2], events[-1]
    return Run(tuple(events), end.time, end.message, marking.changes,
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
