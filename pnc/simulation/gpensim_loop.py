"""GPenSIM v10's simulation loop, for models with `semantics = gpensim`.

The reference simulator (pnc.simulation.reference) runs pnc's instants; this
subclass runs GPenSIM's loop instead (docs/gpensim.md, "Run-time rules"), as
GPenSIM's gpensim.m, firing_start.m, add_to_events_queue.m, firing_complete.m
and timer_increment.m do:

1. E = the transitions enabled by the marking at the loop's start;
2. visit E in `scan_order` (priority, then name); one still enabled, idle,
   and allowed by its logic starts;
3. complete every firing due (completion <= clock) in the completion queue's
   order;
4. if nothing completed, the clock advances by its step.

The clock is a double, summed step by step as GPenSIM sums it, and a firing
started at D completes at D + ft computed in doubles: GPenSIM's times are
those sums, so pnc's are too (they are printed rounded to the precision).
Enabling, logic, tokens and the trace are the reference simulator's.
"""

from __future__ import annotations

from pnc.ir.limits import MAX_EVENTS_PER_INSTANT, zeno_message
from pnc.model import Model, TokenValue
from pnc.model.evaluate import RunError
from pnc.model.gpensim import clock_step_seconds, max_loop, scan_order, seconds
from pnc.simulation.reference import Simulator, run_simulator
from pnc.simulation.run import Run


class GpensimSimulator(Simulator):
    def __init__(self, model: Model, limits, until: int | None, seed: int = 0):
        self.scale = model.tick_scale()
        self.stop = None if until is None else until / self.scale
        super().__init__(model, limits, until if until is not None else 0, seed)
        self.scan_order = scan_order(model)
        self.step_seconds = clock_step_seconds(model)
        self.max_loops = max_loop(model) if until is None else None
        self.priority_vars = [model.priority_var(name) for name in self.net.transitions]
        self.prioritised = any(self.net.priority[t] for t in range(len(self.net.transitions))) or \
            any(self.priority_vars)
        self.name_order = scan_order(model, by_name_only=True)
        self.clock = model.dynamics.start_at / self.scale
        self.now = model.dynamics.start_at
        self.queue: list[tuple[float, int]] = []   # (completion in doubles, transition), GPenSIM's EIP order
        self.loops = 0

    def _moment(self) -> int:
        return self.loops  # GPenSIM runs a pre-processor once per loop: a guard's draws are drawn again each loop

    # ---- the loop
    def _run_loop(self) -> str:
        if self.pending_error is not None:
            return "error: " + self.pending_error
        events_here = 0
        while True:
            self.loops += 1
            self.now = self._ticks(self.clock)
            try:
                started = self._starts()
                completed = self._completions()
            except RunError as problem:
                return "error: " + problem.message
            if completed:  # the clock stays: count the events at this time
                events_here += started + completed
                if events_here > MAX_EVENTS_PER_INSTANT:
                    return "error: " + zeno_message()
            else:
                events_here = 0
                if not started and self._dead():
                    return "dead"
                if self.step_seconds == 0 and not started:
                    return self._frozen_clock()
                self.clock = self.clock + self.step_seconds
            if self._finished():
                return self._stop()

    def _finished(self) -> bool:
        if self.stop is not None:
            return self.clock >= self.stop
        return self.loops >= self.max_loops

    def _stop(self) -> str:
        if self.stop is None:
            self.until = self._ticks(self.clock)
        return "stop"

    def _frozen_clock(self) -> str:
        if self.stop is None:
            self.loops = self.max_loops
            self.until = self._ticks(self.clock)
            return "stop"
        return ("error: GPenSIM's clock step is 0 (every firing time is 0), so its clock never reaches "
                "stop_at: GPenSIM would loop forever")

    def _ticks(self, clock: float) -> int:
        return round(clock * self.scale)

    def _dead(self) -> bool:
        """Nothing in flight and nothing that time alone could let start: the
        trace can have no more events (GPenSIM would idle until its stop)."""
        if self.queue:
            return False
        enabled = self._enabled_vector()
        return not any(enabled[t] and self.clock_dependent[t] for t in range(len(enabled)))

    # ---- one loop's starts and completions
    def _priority(self, t: int) -> int:
        """t's priority now: a priority variable's value (priorset), else dyn.ip's."""
        var = self.priority_vars[t]
        return int(self.net.priority[t]) if var is None else int(self.variables[var])

    def _visit_order(self) -> list[int]:
        """firing_start's order, computed at the loop's start from the priorities then (MATLAB's
        stable sort by priority, descending, of the transitions in name order)."""
        if not any(self.priority_vars):
            return self.scan_order
        return sorted(self.name_order, key=lambda t: -self._priority(t))

    def _starts(self) -> int:
        enabled = self._enabled_vector()
        visit = [t for t in self._visit_order() if enabled[t]]
        started = 0
        for t in visit:
            if self.firing[t] is None and self._enabled_vector()[t]:
                found = self._logic_allows(t)
                if found is not None:
                    self._start(t, *found)
                    self._enqueue(t)
                    started += 1
        return started

    def _enqueue(self, t: int) -> None:
        """add_to_events_queue: before the first firing that completes later, or at the same
        time (last in, first out), unless priorities exist and this one's is lower than that
        one's: then right after it."""
        firing = self.firing[t]
        completion = self.clock + seconds(firing.completion - self.now, self.model.precision)
        i = 0
        while i < len(self.queue):
            queued, other = self.queue[i]
            if completion < queued:
                break
            if completion == queued:
                if self.prioritised and self._priority(t) < self._priority(other):
                    i += 1
                break
            i += 1
        self.queue.insert(i, (completion, t))

    def _in_flight_order(self) -> list[int]:
        """GPenSIM's completion order is its queue's (G3)."""
        return [t for _, t in self.queue]

    def _completions(self) -> int:
        completed = 0
        while self.queue and self.queue[0][0] <= self.clock:
            _, t = self.queue.pop(0)
            self._complete(t)
            completed += 1
        return completed

    # ---- tokens: GPenSIM takes the newest tokens of a place, a selected one first
    def _take_inputs(self, t: int, positions: dict) -> tuple[dict[str, TokenValue], list[TokenValue]]:
        logic = self.logic[t]
        selected_at = {s.place: positions[s.var] for s in logic.selects if s.takes} if logic else {}
        taken: dict[str, TokenValue] = {}
        every: list[TokenValue] = []
        for p, weight in self.inputs[t]:
            self.counts[p] -= weight
            if p not in self.queues:
                continue
            queue = self.queues[p]
            name = self.place_names[p]
            picked = [queue.pop(selected_at[name])] if name in selected_at else []
            while len(picked) < weight:
                picked.append(queue.pop())
            taken.setdefault(picked[0].record, picked[0])
            every += picked
        self._enabled = None
        return taken, every


def simulate_gpensim(model: Model, limits, *, until: int | None = None,
                     tokens=None, seed: int = 0) -> Run:
    """One run under GPenSIM's rules: until `until` ticks, else the model's stop_at, else
    GPenSIM's MAX_LOOP loops (see pnc.simulation.reference.simulate for the rest)."""
    return run_simulator(GpensimSimulator(model, limits, model.dynamics.stop_at if until is None else until, seed),
                         tokens)
