"""The timed over-approximation: the start/complete split net.

In the timed semantics (docs/semantics.md) a firing takes its input tokens
when it starts and gives its output tokens when it completes, and a
transition fires one at a time.  The atomic reachability graph does not cover
that when inhibitor arcs are present: while a deposit is in flight an
inhibited transition can start that the atomic rule would block (two
producers guarded by `p -o t` both start and leave 2 tokens in `p`).

`split_net(net, split)` replaces each transition t of `split` by
    t            (its start: takes pre[t] and the token of `t:idle`, gives `t:busy`;
                  inhibited as t is)
    t:complete   (takes `t:busy`, gives post[t] and `t:idle` back)
and keeps the other transitions atomic.  Priorities are dropped (a busy
higher-priority transition lets lower ones start), guards are already gone
(the P/T skeleton).  Every timed run, whatever the firing times, is then a
run of the split net up to the deposits of the unsplit transitions in
flight, which the split net has already made: its marking M' covers the
timed marking M (M' >= M), with equality on every place that only split
transitions produce into.  So, with `split` = `required_split(net)` (every
transition producing into a place that an inhibitor arc of another
transition reads):
- every enabling test sees in M' what the timed run sees (where M' > M on
  a place p that inhibits u, the deposit in flight is u's own, and u cannot
  start while it is busy), so the split net can follow the timed run step
  by step;
- its bounds bound every timed run (upper bounds, not exact: the firing
  times may never let the worst case happen);
- a dead marking of a timed run (nothing in flight, nothing can start) is a
  dead marking of the split net: deadlock-free here means deadlock-free there;
- an invariant `AG phi` that is *downward closed* (it stays true when tokens
  are removed: linear atoms `sum(c*M) <= k` with c >= 0, under and/or) and
  holds here, holds in every timed run, once each transition it needs
  fireable (or all of them for `deadlock`) is split: whether t is busy is in
  no place of the atomic net (`asked_idle`).
For any other formula, splitting also every transition that produces into a
place it reads (and each transition it asks `fireable` of, or all of them
for `deadlock`) makes M' equal M on what it reads: `AG phi` true here is
true in every timed run, `EF phi` false here is false there
(`property_split`).  Answers the other way round (a reachable deadlock, `AG`
false, `EF` true) are only *possible* in the timed model.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from pnc.analysis.formulas import AllOf, AnyOf, Atom, CompiledFormula
from pnc.model.arcs import ArcKind
from pnc.model.net import Net
from pnc.model.properties import Deadlock, Fireable, Not, children

COMPLETE, IDLE, BUSY = ":complete", ":idle", ":busy"


@dataclass(frozen=True, eq=False)
class SplitNet:
    net: Net                      # the split net: the original places first, then idle/busy per split transition
    original: Net
    split: tuple[int, ...]        # original transition ids that were split

    def project(self, marking) -> np.ndarray:
        """A split-net marking -> the original places (tokens in flight are in no place)."""
        return np.asarray(marking)[: len(self.original.places)]


def required_split(net: Net) -> set[int]:
    """Transitions whose deposits an inhibitor arc can miss while they are in
    flight: t produces into a place p that inhibits some *other* transition.
    p's inhibitor arcs on t itself cannot miss t's deposit: t does not start
    again before that firing completes (the capacity feeder `env>p`, a
    dispatcher that stops at its buffer's length)."""
    split: set[int] = set()
    for p in np.flatnonzero(net.inhibit.any(axis=0)):
        readers = set(np.flatnonzero(net.inhibit[:, p]).tolist())
        split |= {t for t in np.flatnonzero(net.post[:, p]).tolist() if readers - {t}}
    return split


def property_split(net: Net, compiled: CompiledFormula) -> set[int]:
    """What to split so that the split net sees exactly what the formula
    reads (module docstring): the transitions it needs idle (`asked_idle`),
    and for a formula that is not downward closed, every producer of a place
    it reads and each transition it asks `fireable` of."""
    if downward_closed(compiled.nnf()):
        return asked_idle(net, compiled.formula)
    reads = np.zeros(len(net.places), bool)
    reads[list(compiled.places)] = True
    producers = {int(t) for t in np.flatnonzero((net.post[:, reads] > 0).any(axis=1))}
    return producers | set(compiled.transitions)  # (every transition asked idle among them)


def asked_idle(net: Net, formula) -> set[int]:
    """The transitions whose `fireable` the formula needs true (under an even
    number of negations; every transition for such a `deadlock`, which a
    firing in flight ends).  A timed run cannot start t while t is busy, and
    no place of the atomic net shows that: `fireable(t)` of a t with no input
    place compiles to true, so `AG fireable(t)` held in the atomic graph and
    not in a timed run (tests/test_composition.py's random nets found it).  A
    negated one needs nothing: fewer tokens and a busy t only keep t from firing."""
    names: set[str] = set()
    stack = [(formula, True)]
    while stack:
        node, positive = stack.pop()
        if isinstance(node, Fireable) and positive:
            names.update(node.transitions)
        elif isinstance(node, Deadlock) and positive:
            return set(range(len(net.transitions)))
        stack.extend((child, positive != isinstance(node, Not)) for child in children(node))
    return {net.index_of_transition(t) for t in names}


def downward_closed(node) -> bool:
    """True when the linear normal form stays true as tokens are removed."""
    if isinstance(node, bool):
        return True
    if isinstance(node, Atom):
        return all(c >= 0 for c in node.coefficients)
    assert isinstance(node, (AllOf, AnyOf)), node
    return all(downward_closed(part) for part in node.parts)


def split_net(net: Net, split: set[int]) -> SplitNet:
    order = sorted(split)
    taken = set(net.places) | set(net.transitions)
    n_p, n_t, k = len(net.places), len(net.transitions), len(order)
    places = list(net.places)
    for t in order:
        places += [_fresh(net.transitions[t] + IDLE, taken), _fresh(net.transitions[t] + BUSY, taken)]
    transitions = list(net.transitions) + [_fresh(net.transitions[t] + COMPLETE, taken) for t in order]
    shape = (n_t + k, n_p + 2 * k)
    inputs = {kind: np.zeros(shape, np.int64) for kind in net.inputs}
    for kind, matrix in net.inputs.items():  # a start takes what every kind takes, as the simulator's does
        inputs[kind][:n_t, :n_p] = matrix
    pre, post = inputs[ArcKind.NORMAL], np.zeros(shape, np.int64)
    post[:n_t, :n_p] = net.post
    for i, t in enumerate(order):
        idle, busy, complete = n_p + 2 * i, n_p + 2 * i + 1, n_t + i
        post[t, :n_p] = 0              # the start gives nothing yet ...
        pre[t, idle], post[t, busy] = 1, 1
        pre[complete, busy] = 1        # ... the completion gives the outputs
        post[complete, :n_p], post[complete, idle] = net.post[t], 1
    m0 = np.concatenate([net.m0, np.tile([1, 0], k)]).astype(np.int64)
    spans = net.transition_spans + tuple(net.transition_spans[t] for t in order)
    place_spans = net.place_spans + tuple(net.transition_spans[t] for t in order for _ in range(2))
    built = Net.of_arcs(net.name, places, transitions, inputs, post, None, m0, place_spans, spans)
    return SplitNet(built, net, tuple(order))


def _fresh(name: str, taken: set[str]) -> str:
    while name in taken:
        name += "'"
    taken.add(name)
    return name


# --------------------------------------------------------------------------
# Checking the timed semantics of one scope


@dataclass(frozen=True)
class TimedCheck:
    """What the split net says about every timed run of a scope."""

    split: tuple[str, ...]            # the transitions split into start/complete
    complete: bool
    stop_reason: str | None
    states: int | None
    explored_states: int
    bounds: dict | None               # original place -> most tokens (complete only)
    deadlock_free: bool | None        # True: no timed run deadlocks; None otherwise (a dead marking here is possible)
    possible_deadlocks: list          # Deadlock (results.py): dead markings of the split net, with their traces
    dead_transitions: list | None     # never start in any timed run (complete only)
    properties: list                  # PropertyResult of the split net, in the order asked

    def to_json(self) -> dict:
        return {"construction": "start/complete split net (docs/analysis.md, 'Timed semantics')",
                "split": list(self.split), "complete": self.complete, "stop_reason": self.stop_reason,
                "states": self.states, "explored_states": self.explored_states, "bounds": self.bounds,
                "deadlock_free": self.deadlock_free,
                "possible_deadlocks": [{"marking": d.marking, "trace": list(d.trace)} for d in self.possible_deadlocks],
                "dead_transitions": self.dead_transitions}


def timed_split(net: Net, properties, priorities_filtered: bool) -> set[int] | None:
    """The transitions to split so that the timed questions of this scope are
    answered soundly, or None when the atomic graph already answers them
    (no inhibitor arc, no classical priority filter, only downward-closed
    invariants)."""
    from pnc.analysis.formulas import compile_formula

    split = required_split(net)
    for prop in properties:
        if prop.semantics != "both" or not prop.kind.asks_formula:
            continue
        asked = prop.kind.invariant(prop.formula, Not)  # EF phi false == AG not phi
        split |= property_split(net, compile_formula(asked, net))
    return split if split or priorities_filtered else None


def check_timed(net: Net, split: set[int], properties, bounds, invariants=(), *, budget, engine: str = "auto",
                max_deadlocks: int = 10, progress=None, skip: str = "") -> TimedCheck:
    """Explore the split net of `net` (priorities dropped) with the engines,
    and check every property asked of the timed semantics on it.  `bounds`:
    the original net's structural bounds (they hold for the split net too:
    P-invariants only lose weight to tokens in flight, the inhibitor rule
    already counts one deposit in flight per producer; `invariants`, the
    original P-invariants, for the same reason).  `skip`: do not explore, for
    this reason (the split net has at least the atomic graph's states, so it
    cannot finish where that one stopped at a limit): structural answers only."""
    from pnc.analysis import engines
    from pnc.analysis.properties import check_after
    from pnc.analysis.results import Deadlock

    unprioritised = net.derived(priority=False)
    split_net_ = split_net(unprioritised, split)
    full = split_net_.net
    extra = len(full.places) - len(net.places)
    full_bounds = list(bounds) + [1] * extra
    full_invariants = [tuple(y) + (0,) * extra for y in invariants]
    asked = [p for p in properties if p.semantics == "both"]
    names = tuple(net.transitions[t] for t in split_net_.split)
    if skip:
        answers = check_after(full, asked, full_bounds, full_invariants, None, budget)
        return TimedCheck(names, False, "not explored", None, 0, None, None, [], None,
                          [replace(a, reason=skip) if a.value is None else a for a in answers])
    seed = np.array([b if b is not None else 1 for b in full_bounds], np.int64)
    found = engines.explore(full, budget, engine, liveness=False, max_deadlocks=max_deadlocks, progress=progress,
                            seed_bounds=seed, bounded=np.array([b is not None for b in full_bounds], bool))
    dead = [Deadlock({p: v for p, v in w.marking.items() if p in set(net.places)}, tuple(w.trace))
            for w in found.deadlocks]
    complete = found.complete and found.reduction is None
    return TimedCheck(
        split=names, complete=complete, stop_reason=found.stop_reason,
        states=found.states if complete else None, explored_states=found.explored,
        bounds={p: found.bounds[p] for p in net.places} if complete and found.bounds else None,
        deadlock_free=True if found.deadlock_free else None,
        possible_deadlocks=dead,
        dead_transitions=[t for t in net.transitions if t in set(found.dead_transitions)]
        if complete and found.dead_transitions is not None else None,
        properties=check_after(full, asked, full_bounds, full_invariants, found, budget, engine, progress))
