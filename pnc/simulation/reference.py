"""The reference timed simulator: the oracle every execution is compared with.

It reads the `Model` itself, not the IR, and shares no code with the
runtimes: structural enabling is `pnc.model.net`'s firing rule
(`Net.enabled`), the run-time logic is evaluated by the AST evaluator
`pnc.model.evaluate`, and everything else here is docs/semantics.md written
down once, as plainly as possible: one firing at a time per transition,
starts before completions at one instant, priority then index order, exact
event times, every transition re-checked at every scan.  It is slow on
purpose.  `pnc simulate` runs the Python runtime over the IR
(pnc.simulation.run); the tests and `bench/controller.py` run this.
"""

from __future__ import annotations


from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

from pnc.ir.limits import MAX_EVENTS_PER_INSTANT, Limits, zeno_message
from pnc.model import EnumValue, Model, TokenValue, Value, draws
from pnc.model.arcs import ARC_RULES, ArcKind
from pnc.model.evaluate import Evaluator, FailStatement, RunError, Scope, checked, reads_now, wake_time
from pnc.model.interface import dead_end_reason, default_until, token_sources
from pnc.model.net import net_of
from pnc.simulation.run import Event, Run


@dataclass
class _Firing:
    completion: int
    seq: int
    bound: dict[str, TokenValue]
    taken: dict[str, TokenValue]  # record type -> first token taken of that type


class Simulator:
    """One run of one model.  Mutable working state, private to `simulate`."""

    def __init__(self, model: Model, limits: Limits, until: int, seed: int = 0):
        self.model, self.until = model, until
        self.seed = seed
        self.scale = model.tick_scale()
        self.net = net_of(model)
        self.evaluator = Evaluator(model)
        self.limits = limits
        self.sources = token_sources(model)
        self.place_names = self.net.places
        self.place_index = {name: i for i, name in enumerate(self.place_names)}
        self.counts = [int(c) for c in self.net.m0]
        self.queues: dict[int, list[TokenValue]] = {
            self.place_index[p.name]: [] for p in model.places if p.token_type}
        for place, tokens in model.dynamics.m0:
            if not isinstance(tokens, int):
                self.queues[self.place_index[place]] = list(tokens)
        self.variables = {v.name: v.initial for v in model.variables}
        self.arrays = draws.model_arrays(model, seed)  # made once, when the run starts
        self.var_order = [v.name for v in model.variables if not v.is_input]  # the net never writes an input
        # the ideal plant (measured = commanded): input -> the output it follows, until the environment writes it
        self.following = {v.name: v.follows for v in model.inputs() if v.follows is not None}
        self.input_types = {v.name: v.type for v in model.inputs()}
        self._follow()
        self.input_writes: list[tuple[int, str, Value]] = []  # sensor values due later: (tick, input, value)
        self.logic = [model.logic_of(t) for t in self.net.transitions]
        self.scan_order = sorted(range(len(self.net.transitions)),
                                 key=lambda t: (-int(self.net.priority[t]), t))
        self.clock_dependent = [lg is not None and (reads_now(lg.guard) or any(reads_now(s.where) for s in lg.selects))
                                for lg in self.logic]
        self.inputs = [_row(self.net.pre[t]) for t in range(len(self.net.transitions))]
        self.outputs = [_row(self.net.post[t]) for t in range(len(self.net.transitions))]
        # the input arcs of the other kinds (the normal ones are `inputs`), in the order firing takes them in
        self.other_arcs = [[(ARC_RULES[kind], p, w) for kind in self.net.compiled.kinds_in_order
                            if kind is not ArcKind.NORMAL for p, w in self.net.compiled.inputs[kind].row(t)]
                           for t in range(len(self.net.transitions))]
        self.firing: list[_Firing | None] = [None] * len(self.net.transitions)
        self.started = [0] * len(self.net.transitions)  # per transition: its firings so far (the draws' counter)
        self.seq = 0
        self.now = 0
        self.events: list[Event] = []
        self.pending_error: str | None = None
        self._enabled: list[bool] | None = None
        self.arrivals: list[tuple[int, str, int]] = []  # plain tokens due later: (tick, place, count)

    # ---- the environment ------------------------------------------------
    def push(self, place: str, tokens: list[TokenValue]) -> list[int]:
        """Push `tokens` in order; the indices of those refused because the queue was full (the run goes
        on without them, as the generated controllers' push refuses them)."""
        p = self.place_index[place]
        refused = []
        for i, token in enumerate(tokens):
            if self.pending_error is None and not self._room(p, 1):
                refused.append(i)
            elif self.pending_error is None:
                self.queues[p].append(token)
                self.counts[p] += 1
                self._enabled = None
        return refused

    def add_tokens(self, place: str, count: int) -> None:
        p = self.place_index[place]
        if self.pending_error is None and not self._room(p, count):
            self.pending_error = f"token count overflow in {place}"
        if self.pending_error is None:
            self.counts[p] += count
            self._enabled = None

    def _arrive(self) -> None:
        """The tokens and the sensor values due now arrive at the very beginning of the instant."""
        while self.arrivals and self.arrivals[0][0] <= self.now:
            _, place, count = self.arrivals.pop(0)
            self.add_tokens(place, count)
        while self.input_writes and self.input_writes[0][0] <= self.now:
            _, name, value = self.input_writes.pop(0)
            self.following.pop(name, None)  # written by the environment: no longer the ideal plant
            self.variables[name] = bool(value) if self.input_types[name].kind == "bool" else value

    def _follow(self) -> None:
        """The ideal plant after every event: an input that follows an output reads its value."""
        for name, output in self.following.items():
            self.variables[name] = self.variables[output]

    # ---- the run --------------------------------------------------------
    def run(self) -> Run:
        reason = self._run_loop()
        if reason == "dead":
            reason = dead_end_reason(self.model, self.counts)
        end = self.until if reason == "stop" else self.now
        marking = tuple((self.place_names[p], c) for p, c in enumerate(self.counts) if c)
        in_flight = tuple((self.net.transitions[t], self.firing[t].completion) for t in self._in_flight_order())
        self.events.append(Event(end, "end", None, (), reason))
        self.events.append(Event(end, "marking", None, marking, in_flight=in_flight))
        return Run(tuple(self.events), end, reason, marking,
                   tuple((n, self.variables[n]) for n in self.var_order), self.model.precision, in_flight)

    def _in_flight_order(self) -> list[int]:
        """The transitions firing now, in completion order (completion, then start order)."""
        return sorted((t for t, f in enumerate(self.firing) if f is not None),
                      key=lambda t: (self.firing[t].completion, self.firing[t].seq))

    def _run_loop(self) -> str:
        if self.pending_error is not None:
            return "error: " + self.pending_error
        while self.now < self.until:
            self._arrive()
            if self.pending_error is not None:
                return "error: " + self.pending_error
            try:
                self._instant()
            except RunError as problem:
                return "error: " + problem.message
            following = self._next_instant()
            if following is None:
                return "dead"
            self.now = following
        return "stop"

    def _next_instant(self) -> int | None:
        times = [f.completion for f in self.firing if f is not None]
        if self.arrivals:  # an arrival is an event: the clock stops there
            times.append(self.arrivals[0][0])
        if self.input_writes:  # so is a sensor value
            times.append(self.input_writes[0][0])
        if any(self.clock_dependent):
            times += [w for t in range(len(self.firing)) if (w := self._clock_wake(t)) is not None]
        return min(times) if times else None

    def _clock_wake(self, t: int) -> int | None:
        """For an idle, structurally enabled transition held back by logic
        that reads `now`: the next tick at which time alone could let it
        start (semantics: every tick; `wake_time` skips provably idle ticks)."""
        if not (self.clock_dependent[t] and self.firing[t] is None and self._enabled_vector()[t]):
            return None
        logic = self.logic[t]
        if any(reads_now(s.where) for s in logic.selects):
            return self.now + 1
        scope = self._scope({})
        try:
            if any(self._select(select, scope) is None for select in logic.selects):
                return None  # a select on tokens that only an event can change
        except RunError:
            return self.now + 1
        return wake_time(self.evaluator, logic.guard, scope)

    def _instant(self) -> None:
        events_here = 0
        while True:
            changed = False
            while (choice := self._best_startable()) is not None:
                self._start(*choice)
                events_here = self._count(events_here)
                changed = True
            while (t := self._earliest_due()) is not None:
                self._complete(t)
                events_here = self._count(events_here)
                changed = True
            if not changed:
                return

    def _count(self, events_here: int) -> int:
        if events_here + 1 > MAX_EVENTS_PER_INSTANT:
            raise RunError(zeno_message())
        return events_here + 1

    # ---- enabling -------------------------------------------------------
    def _enabled_vector(self) -> list[bool]:
        """pnc.model.net's firing rule on the current marking, recomputed only after
        the marking changed (a plain list: indexing numpy scalars is slow)."""
        if self._enabled is None:
            self._enabled = self.net.enabled(np.array(self.counts, dtype=np.int64)).tolist()
        return self._enabled

    def _best_startable(self) -> tuple[int, dict, dict] | None:
        enabled = self._enabled_vector()
        for t in self.scan_order:
            if self.firing[t] is None and enabled[t]:
                found = self._logic_allows(t)
                if found is not None:
                    return (t, *found)
        return None

    def _logic_allows(self, t: int) -> tuple[dict, dict] | None:
        """The tokens bound by the selects (and their queue positions) if the
        selects all match and the guard holds; None otherwise."""
        logic = self.logic[t]
        if logic is None:
            return {}, {}
        scope = self._scope({}, t)
        positions: dict[str, int] = {}
        try:
            for select in logic.selects:
                position = self._select(select, scope)
                if position is None:
                    return None
                positions[select.var] = position
            if logic.guard is not None and not self.evaluator.value(logic.guard, scope):
                return None
        except RunError as problem:
            raise RunError(f"{problem.message} in {self.net.transitions[t]}") from None
        return scope.bound, positions

    def _select(self, select, scope: Scope) -> int | None:
        for position, token in enumerate(self.queues[self.place_index[select.place]]):
            scope.bound[select.var] = token
            if select.where is None or self.evaluator.value(select.where, scope):
                return position
        scope.bound.pop(select.var, None)
        return None

    def _scope(self, bound: dict, firing: int | None = None) -> Scope:
        """What logic reads; `firing`: the transition whose start or completion runs (its draws)."""
        scope = Scope(self.variables, self._count_of, self.now, bound, self._warn, arrays=self.arrays)
        if firing is not None:
            counter, moment = self.started[firing], 1 + self._moment()
            scope.draw = lambda kind, args, site, in_guard: draws.draw(kind, args, self.scale, lambda j: draws.word(
                self.seed, firing, counter, moment if in_guard else 0, site, j))
        return scope

    def _moment(self) -> int:
        """When a guard's draws are drawn again: at every instant (GPenSIM's rules: every loop)."""
        return self.now

    def _count_of(self, place: str) -> int:
        return self.counts[self.place_index[place]]

    # ---- starting and completing ---------------------------------------
    def _start(self, t: int, bound: dict, positions: dict) -> None:
        name = self.net.transitions[t]
        self._current = name
        taken, every_token = self._take_inputs(t, positions)
        for rule, p, weight in self.other_arcs[t]:  # what they take once the normal arcs took theirs
            gone = int(rule.takes(self.counts[p], weight))
            self.counts[p] -= gone
            del self.queues.get(p, [])[:gone]  # from a typed place, its oldest tokens
        before = dict(self.variables)
        logic = self.logic[t]
        if logic is not None and logic.output is not None:
            bound[logic.output] = self._output_token(t, every_token)
        self.started[t] += 1
        scope = self._scope(bound, t)
        duration = self.model.firing_time(name)
        try:
            if logic is not None:
                self.evaluator.execute(logic.on_start, scope)
                if logic.firing_time is not None:
                    duration = self.evaluator.as_fixed(logic.firing_time, scope)
                    if duration < 0:
                        raise RunError("negative firing time")
            completion = checked(self.now + duration)
        except RunError as problem:
            raise RunError(f"{problem.message} in {name}") from None
        except FailStatement as failed:
            raise RunError(f"fail in {name}: {failed.message}") from None
        self.firing[t] = _Firing(completion, self.seq, bound, taken)
        self.seq += 1
        self._follow()
        self.events.append(Event(self.now, "start", name, self._changes(before)))

    def _take_inputs(self, t: int, positions: dict) -> tuple[dict[str, TokenValue], list[TokenValue]]:
        """Remove t's input tokens: (record -> the first token taken of it, every token taken).
        From a typed place, the selected token (else the head), then the next ones in FIFO order."""
        logic = self.logic[t]
        selected_at = {s.place: positions[s.var] for s in logic.selects if s.takes} if logic else {}
        taken: dict[str, TokenValue] = {}
        every: list[TokenValue] = []
        for p, weight in self.inputs[t]:
            self.counts[p] -= weight
            if p in self.queues:
                queue = self.queues[p]
                picked = [queue.pop(selected_at.get(self.place_names[p], 0))] + queue[:weight - 1]
                del queue[:weight - 1]
                taken.setdefault(picked[0].record, picked[0])
                every += picked
        self._enabled = None
        return taken, every

    def _output_token(self, t: int, every: list[TokenValue]) -> TokenValue:
        """The start of `output o;`: the field-wise OR of the taken tokens of its colour set; its value
        fields (int, fixed, enum) start at zero, the enum's first member."""
        record = next(self.model.place(name).token_type for p, _ in self.outputs[t]
                      if self.model.place(name := self.place_names[p]).token_type)
        fields = self.model.record(record).fields
        merged = [False if f.type.kind == "bool" else
                  EnumValue(f.type.name, self.model.enum(f.type.name).members[0]) if f.type.kind == "enum" else 0
                  for f in fields]
        for token in every:
            if token.record == record:
                merged = [a or bool(b) if f.type.kind == "bool" else a
                          for f, a, b in zip(fields, merged, token.values, strict=True)]
        return TokenValue(record, tuple(merged))

    def _earliest_due(self) -> int | None:
        due = [(f.completion, f.seq, t) for t, f in enumerate(self.firing) if f is not None and f.completion <= self.now]
        return min(due)[2] if due else None

    def _complete(self, t: int) -> None:
        name = self.net.transitions[t]
        self._current = name
        firing = self.firing[t]
        self.firing[t] = None
        self._deposit(t, firing)
        before = dict(self.variables)
        logic = self.logic[t]
        try:
            if logic is not None:
                self.evaluator.execute(logic.on_complete, self._scope(firing.bound, t))
        except RunError as problem:
            raise RunError(f"{problem.message} in {name}") from None
        except FailStatement as failed:
            raise RunError(f"fail in {name}: {failed.message}") from None
        self._follow()
        self.events.append(Event(self.now, "complete", name, self._changes(before)))

    def _deposit(self, t: int, firing: _Firing) -> None:
        for p, weight in self.outputs[t]:
            place = self.place_names[p]
            if not self._room(p, weight):
                raise RunError(("queue overflow in " if p in self.queues else "token count overflow in ") + place)
            self.counts[p] += weight
            if p in self.queues:
                source = self.sources[(self.net.transitions[t], place)]
                token = firing.taken[source.name] if source.kind == "input" else firing.bound[source.name]
                self.queues[p].extend([token] * weight)
        self._enabled = None

    def _room(self, p: int, weight: int) -> bool:
        if p in self.queues:
            return self.counts[p] + weight <= self.limits.capacity[self.place_names[p]]
        return self.counts[p] + weight <= self.limits.counter_max

    def _changes(self, before: Mapping[str, Value]) -> tuple[tuple[str, Value], ...]:
        return tuple((n, self.variables[n]) for n in self.var_order if self.variables[n] != before[n])

    def _warn(self, message: str) -> None:
        self.events.append(Event(self.now, "warn", self._current, (), message))


def _row(row: np.ndarray) -> tuple[tuple[int, int], ...]:
    """A dense pre/post row as (place, weight) pairs in place order."""
    return tuple((int(p), int(row[p])) for p in np.flatnonzero(row))


def simulate(model: Model, limits: Limits, *, until: int | None = None,
             tokens: Mapping[str, list[TokenValue]] | None = None, arrivals=(), inputs=(), seed: int = 0) -> Run:
    """Run `model` with the run-time `limits` (pnc.ir.limits.run_limits: the
    same queue capacities and counter widths as the generated code) from its
    initial marking until `until` ticks (default: its `stop_at`, else
    DEFAULT_HORIZON_TU), after pushing `tokens` (place name -> tokens, FIFO
    order) at time 0, and with plain tokens `arrivals` ((tick, place, count))
    and sensor values `inputs` ((tick, input, model value)) at the very
    beginning of their instant (an input not written follows its output); `seed` keys the random
    draws (docs/semantics.md, "Random draws").  Run-time errors of the
    model end the run with reason `error: ...`; they are not exceptions."""
    if model.dynamics.semantics != "pnc":
        raise ValueError("a model under GPenSIM's rules runs in pnc.simulation.gpensim_loop (pnc.pipeline.simulate "
                         "chooses)")
    return run_simulator(Simulator(model, limits, default_until(model) if until is None else until, seed), tokens,
                         arrivals, inputs)


def run_simulator(simulator: Simulator, tokens: Mapping[str, list[TokenValue]] | None, arrivals=(),
                  inputs=()) -> Run:
    """Push `tokens` (place name -> tokens, FIFO order) at time 0, schedule
    the plain `arrivals` and the sensor values `inputs`, then run."""
    refused = tuple((place, i) for place, values in (tokens or {}).items() for i in simulator.push(place, list(values)))
    simulator.arrivals = sorted(a for a in arrivals if a[0] < simulator.until)  # none at or after the end
    simulator.input_writes = sorted((w for w in inputs if w[0] < simulator.until), key=lambda w: w[0])
    return replace(simulator.run(), refused=refused)
