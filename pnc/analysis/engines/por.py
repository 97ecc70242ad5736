"""Partial-order reduction with stubborn sets (Valmari), for deadlocks and
for reachability of a predicate.

In each marking only a *stubborn* set of the enabled transitions is fired.
The set is closed under two rules, for the markings of a P/T net with
inhibitor arcs:

- an enabled t in the set brings every transition it can disable or be
  disabled by: t' takes tokens from a place t reads (or t from one t' reads),
  or t' puts tokens into a place that inhibits t (or t into one inhibiting t');
- a disabled t brings the transitions that could enable it through one
  *scapegoat*: a place short of tokens for t (all that add to it) or an
  inhibiting place that holds too many (all that take from it); the
  scapegoat with the fewest such transitions is chosen.

Started from an enabled transition, such a set satisfies Valmari's D1
(a transition in the set commutes with any sequence outside it) and D2 (its
enabled members stay enabled while only outside transitions fire), so every
reachable deadlock is reachable in the reduced graph, and each trace found
is a real firing sequence of the full net.  Nothing else is preserved in
general: the reduced graph does not give state counts, bounds or liveness.

For EF predicate, the transitions that can change what the predicate reads
(its places, and the enabling of the transitions it reads) are *visible*: a
set with an enabled visible transition must contain all of them, and a state
whose reduced successors include an already visited one is fully expanded
(the ignoring proviso for a breadth-first search).  These are the standard
conditions under which stubborn sets preserve safety properties.

Priorities (the classical filter) break the commutation argument, so the
engine refuses nets that use them.
"""

from __future__ import annotations

import time
from collections import deque

import numpy as np

from pnc.analysis.engines.base import (
    Budget,
    Exploration,
    MarkingView,
    SearchResult,
    witness,
)
from pnc.errors import error
from pnc.model.net import Net

REDUCTION = "stubborn sets (deadlock-preserving)"
VISIBLE_REDUCTION = "stubborn sets (visible predicate, ignoring proviso)"
SEEDS = 6  # enabled transitions tried as the start of a set; the smallest set wins


class _Structure:
    """The net's dependency lists, in Python lists for the per-state closure."""

    def __init__(self, net: Net):
        self.net = net
        n_t = len(net.transitions)
        pre, inhibit, change = net.pre, net.inhibit, net.post - net.pre
        self.inputs = [[(int(p), int(pre[t, p])) for p in np.flatnonzero(pre[t])] for t in range(n_t)]
        self.inhibitors = [[(int(p), int(inhibit[t, p])) for p in np.flatnonzero(inhibit[t])] for t in range(n_t)]
        self.raisers = [list(map(int, np.flatnonzero(change[:, p] > 0))) for p in range(len(net.places))]
        self.lowerers = [list(map(int, np.flatnonzero(change[:, p] < 0))) for p in range(len(net.places))]
        lowers, raises = change < 0, change > 0
        reads, inhibited = pre > 0, inhibit > 0
        # can t disable u?  t lowers a place u reads, or raises a place inhibiting u
        disables = (lowers.astype(np.int64) @ reads.T.astype(np.int64) > 0) \
            | (raises.astype(np.int64) @ inhibited.T.astype(np.int64) > 0)
        both = disables | disables.T
        np.fill_diagonal(both, False)
        self.conflicts = [list(map(int, np.flatnonzero(both[t]))) for t in range(n_t)]

    def stubborn(self, marking, enabled: list[int], visible: set[int] | None) -> list[int]:
        """The enabled members of a stubborn set (the smallest of a few seeds)."""
        best = None
        enabled_set = set(enabled)
        for seed in enabled[:SEEDS]:
            members = self._closure(marking, seed, visible, enabled_set)
            if best is None or len(members) < len(best):
                best = members
            if len(best) == 1:
                break
        return sorted(best)

    def _closure(self, marking, seed: int, visible: set[int] | None, enabled: set[int]) -> set[int]:
        """The enabled members of the closure of {seed}; stops as soon as it
        holds every enabled transition (nothing left to reduce)."""
        chosen, work = {seed}, [seed]
        members = {seed}
        added_visible = False
        while work:
            t = work.pop()
            if t in enabled:
                more = self.conflicts[t]
                if visible is not None and not added_visible and t in visible:
                    added_visible = True
                    more = list(more) + list(visible)
            else:
                more = self._scapegoat(marking, t)
            for u in more:
                if u not in chosen:
                    chosen.add(u)
                    work.append(u)
                    if u in enabled:
                        members.add(u)
                        if len(members) == len(enabled):
                            return members
        return members

    def _enabled(self, marking, t: int) -> bool:
        return all(marking[p] >= w for p, w in self.inputs[t]) and \
            all(marking[p] < w for p, w in self.inhibitors[t])

    def _scapegoat(self, marking, t: int) -> list[int]:
        options = [self.raisers[p] for p, w in self.inputs[t] if marking[p] < w]
        options += [self.lowerers[p] for p, w in self.inhibitors[t] if marking[p] >= w]
        return min(options, key=len)


def _visible(net: Net, predicate) -> set[int]:
    """Transitions that can change what the predicate reads."""
    change = net.post - net.pre
    watched = np.zeros(len(net.places), bool)
    for place in predicate.places:
        watched[net.index_of_place(place)] = True
    for name in predicate.transitions:
        t = net.index_of_transition(name)
        watched |= (net.pre[t] > 0) | (net.inhibit[t] > 0)
    return set(map(int, np.flatnonzero((change[:, watched] != 0).any(axis=1))))


def _check(net: Net) -> None:
    if net.priority.any():
        raise error("partial-order reduction does not apply to the classical priority filter; "
                    "use --priorities ignored or another engine")


def _reduced_bfs(net: Net, budget: Budget, visible: set[int] | None, goal=None, max_deadlocks: int = 10,
                 progress=None):
    """Breadth-first search of the reduced graph: (ids, parent, via, dead, found, stop)."""
    _check(net)
    structure = _Structure(net)
    started = time.perf_counter()
    start = tuple(int(v) for v in net.m0)
    index = {start: 0}
    parent, via, markings = [-1], [-1], [start]
    dead, found, stop = [], None, None
    queue = deque([0])
    while queue:
        state = queue.popleft()
        marking = markings[state]
        if goal is not None and goal(marking):
            found = state
            stop = "found"
            break
        row = np.asarray(marking)
        enabled = np.flatnonzero((row >= net.pre).all(axis=1)
                                 & ~((net.inhibit > 0) & (row >= net.inhibit)).any(axis=1)).tolist()
        if not enabled:
            dead.append(state)
            continue
        fire = structure.stubborn(marking, enabled, visible)
        successors = [_fire(marking, net, t) for t in fire]
        if visible is not None and len(fire) < len(enabled) and any(s in index for s in successors):
            fire, successors = enabled, [_fire(marking, net, t) for t in enabled]  # the ignoring proviso
        for t, successor in zip(fire, successors):
            if successor not in index:
                index[successor] = len(markings)
                markings.append(successor)
                parent.append(state)
                via.append(t)
                queue.append(index[successor])
        if len(markings) >= budget.max_states:
            stop = "max-states"
            break
        if budget.seconds is not None and len(markings) % 1024 == 0 \
                and time.perf_counter() - started > budget.seconds:
            stop = "time"
            break
        if progress is not None and len(markings) % 65536 == 0:
            progress(dict(engine="por", phase="explore", states=len(markings), level=None,
                          frontier=len(queue), max_states=budget.max_states))
    return markings, parent, via, dead, found, stop, time.perf_counter() - started


def _fire(marking, net: Net, t: int) -> tuple:
    return tuple(int(v) for v in np.asarray(marking) - net.pre[t] + net.post[t])


def _path(parent, via, state: int) -> list[int]:
    steps = []
    while parent[state] >= 0:
        steps.append(via[state])
        state = parent[state]
    return steps[::-1]


def explore(net: Net, budget: Budget, *, max_deadlocks: int = 10, progress=None) -> Exploration:
    markings, parent, via, dead, _, stop, seconds = _reduced_bfs(net, budget, None, progress=progress)
    deadlocks = tuple(witness(net, _path(parent, via, s)) for s in dead[:max_deadlocks])
    complete = stop is None
    deadlock_free = False if dead else (True if complete else None)
    return Exploration("por", REDUCTION, complete, stop, len(markings), deadlock_free=deadlock_free,
                       deadlocks=deadlocks, seconds=seconds,
                       notes=(f"reduced graph: {len(markings):,} states",))


def search(net: Net, predicate, budget: Budget, *, progress=None) -> SearchResult:
    visible = _visible(net, predicate)

    def goal(marking) -> bool:
        return bool(np.asarray(predicate.evaluate(MarkingView(net, np.array([marking], np.int64))))[0])

    markings, parent, via, _, found, stop, seconds = _reduced_bfs(net, budget, visible, goal, progress=progress)
    if found is not None:
        return SearchResult(True, witness(net, _path(parent, via, found)), "por", VISIBLE_REDUCTION,
                            len(markings), False, "found", seconds)
    if stop is None:
        return SearchResult(False, None, "por", VISIBLE_REDUCTION, len(markings), True, None, seconds)
    return SearchResult(None, None, "por", VISIBLE_REDUCTION, len(markings), False, stop, seconds)
