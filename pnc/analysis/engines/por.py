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

import numpy as np

from pnc.analysis.engines.base import (
    Budget,
    Exploration,
    MarkingView,
    SearchResult,
    witness,
)
from pnc.errors import error
from pnc.memory import Ceiling
from pnc.model.net import Net

REDUCTION = "stubborn sets (deadlock-preserving)"
VISIBLE_REDUCTION = "stubborn sets (visible predicate, ignoring proviso)"
SEEDS = 6  # enabled transitions tried as the start of a set; the smallest set wins


def _csr(rows: list[list[int]]) -> tuple[np.ndarray, np.ndarray]:
    ptr = np.zeros(len(rows) + 1, np.int64)
    ptr[1:] = np.cumsum([len(r) for r in rows])
    return ptr, np.array([x for r in rows for x in r], np.int64)


class _Structure:
    """The net's dependency lists as CSR arrays, for the compiled search
    (pnc.analysis.engines.stubborn); the enabling index is the explicit
    explorer's (each transition under its rarest input place)."""

    def __init__(self, net: Net):
        from pnc.analysis.reachability import kernel_arcs

        pre, inhibit, change = net.pre, net.inhibit, net.post - net.pre
        lowers, raises = change < 0, change > 0
        reads, inhibited = pre > 0, inhibit > 0
        # can t disable u?  t lowers a place u reads, or raises a place inhibiting u
        # (products of 0/1 matrices in floats: BLAS, exact for these counts; integer products are not BLAS)
        disables = (lowers.astype(np.float64) @ reads.T.astype(np.float64) > 0) \
            | (raises.astype(np.float64) @ inhibited.T.astype(np.float64) > 0)
        both = disables | disables.T
        np.fill_diagonal(both, False)
        from pnc.analysis.engines import stubborn

        self.arcs = kernel_arcs(net)
        self.deps = stubborn.Dependencies(*net.compiled.change,
                                          *_csr([list(np.flatnonzero(both[t])) for t in range(len(net.transitions))]),
                                          *_csr([list(np.flatnonzero(raises[:, p])) for p in range(len(net.places))]),
                                          *_csr([list(np.flatnonzero(lowers[:, p])) for p in range(len(net.places))]))


_DTYPES = (np.int8, np.int16, np.int32, np.int64)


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


class _Store:
    """The reduced graph's states as the compiled search reads them
    (pnc.analysis.engines.stubborn.Visited), grown between its calls: the
    markings widened to the next integer type when a count would overflow,
    the arrays doubled when the next state's successors might not fit."""

    def __init__(self, net: Net):
        self.dtype = next(d for d in _DTYPES if int(net.m0.max(initial=0)) <= np.iinfo(d).max // 2)
        self.markings = np.zeros((1024, len(net.places)), self.dtype)
        self.markings[0] = net.m0
        self.parent, self.via = np.full(1024, -1, np.int64), np.full(1024, -1, np.int64)
        self.table_bits = 12
        self.table = np.zeros(1 << self.table_bits, np.uint64)
        self.n_t = len(net.transitions)

    def visited(self):
        from pnc.analysis.engines import stubborn

        return stubborn.Visited(self.markings, self.table, self.table_bits, self.parent, self.via)

    def room(self, max_states: int) -> int:
        return min(len(self.markings), len(self.table) // 2, max_states + self.n_t - 1)

    def after(self, status: int, count: int, budget: Budget, ceiling: Ceiling) -> str | None:
        """What a call's status asks: wider markings, or more room (None), or a stop ("memory")."""
        from pnc.analysis.engines import stubborn

        try:
            if status == stubborn.OVERFLOW and ceiling.would_pass(2 * self.markings.nbytes):
                return "memory"  # before the wider copy, which needs the old and the new markings at once
            if status == stubborn.OVERFLOW:
                self.dtype = _DTYPES[_DTYPES.index(self.dtype) + 1]
                self.markings = self.markings.astype(self.dtype)
            elif status == stubborn.ROOM and count < budget.max_states:
                if ceiling.would_pass(_growth_bytes(self.markings, self.table, count, self.n_t)):
                    return "memory"
                self.markings, self.parent, self.via, self.table, self.table_bits = _grown(
                    self.markings, self.parent, self.via, self.table, self.table_bits, count, self.n_t)
        except MemoryError:  # an allocation the ceiling did not foresee (ulimit -v): keep what is found
            return "memory"
        return None


def _visibility(net: Net, visible: set[int] | None):
    from pnc.analysis.engines import stubborn

    watched = np.zeros(len(net.transitions), bool)
    if visible is not None:
        watched[sorted(visible)] = True
    return stubborn.Visible(watched, np.flatnonzero(watched).astype(np.int64), visible is not None)


def _reduced_bfs(net: Net, budget: Budget, visible: set[int] | None, goal=None, max_deadlocks: int = 10,
                 progress=None):
    """Breadth-first search of the reduced graph: (count, parent, via, dead,
    found, stop, seconds, n_dead).  `goal((n, P) markings) -> (n,) bool`
    sees each state before it is expanded."""
    from pnc.analysis.engines import stubborn

    _check(net)
    structure, seen = _Structure(net), _visibility(net, visible)
    started = time.perf_counter()
    store = _Store(net)
    stubborn.rehash(store.markings, 1, store.table, store.table_bits)
    cursor = np.array([0, 1, 0], np.int64)
    dead = np.zeros(max(1, max_deadlocks), np.int64)
    batch = max(256, (1 << 20) // max(1, len(net.places) + len(net.transitions)))
    ceiling = Ceiling(budget.max_memory_mib)
    found, stop = None, None
    while stop is None:
        first, count = int(cursor[stubborn.NEXT]), int(cursor[stubborn.COUNT])
        if first >= count:
            break
        last = -1
        if goal is not None:
            last = min(count, first + batch)
            hits = np.flatnonzero(goal(store.markings[first:last]))
            if len(hits):
                found, stop = first + int(hits[0]), "found"
                break
        status = stubborn.search(store.visited(), cursor, last, batch, store.room(budget.max_states), dead,
                                 SEEDS, seen, structure.arcs, structure.deps, np.iinfo(store.dtype).max)
        count = int(cursor[stubborn.COUNT])
        stop = store.after(status, count, budget, ceiling) or _limit_reached(count, budget, started, ceiling)
        if progress is not None:
            progress(dict(engine="por", phase="explore", states=count, level=None,
                          frontier=count - int(cursor[stubborn.NEXT]), max_states=budget.max_states))
    count, n_dead = int(cursor[stubborn.COUNT]), int(cursor[stubborn.N_DEAD])
    return (count, store.parent, store.via, dead[:min(n_dead, len(dead))].tolist(), found, stop,
            time.perf_counter() - started, n_dead)


def _limit_reached(count: int, budget: Budget, started: float, ceiling: Ceiling) -> str | None:
    if count >= budget.max_states:
        return "max-states"
    if budget.seconds is not None and time.perf_counter() - started > budget.seconds:
        return "time"
    return "memory" if ceiling.reached() else None


def _growth_bytes(markings: np.ndarray, table: np.ndarray, count: int, n_t: int) -> int:
    """What `_grown` allocates: the new arrays, while the old ones are copied."""
    extra = 2 * (markings.nbytes + 16 * len(markings)) if count + n_t > len(markings) else 0
    return extra + (2 * table.nbytes if count + n_t > len(table) // 2 else 0)


def _grown(markings, parent, via, table, table_bits: int, count: int, n_t: int):
    """The store with room for `n_t` more states: the markings doubled, the hash table twice the slots."""
    from pnc.analysis.engines import stubborn

    if count + n_t > len(markings):
        size = 2 * len(markings)
        markings = np.concatenate([markings, np.zeros_like(markings)])
        parent, via = (np.concatenate([a, np.full(size - len(a), -1, np.int64)]) for a in (parent, via))
    if count + n_t > len(table) // 2:
        table_bits += 1
        table = np.zeros(1 << table_bits, np.uint64)
        stubborn.rehash(markings, count, table, table_bits)
    return markings, parent, via, table, table_bits


def _path(parent, via, state: int) -> list[int]:
    steps = []
    while parent[state] >= 0:
        steps.append(int(via[state]))
        state = int(parent[state])
    return steps[::-1]


def explore(net: Net, budget: Budget, *, max_deadlocks: int = 10, progress=None) -> Exploration:
    count, parent, via, dead, _, stop, seconds, n_dead = _reduced_bfs(net, budget, None, None, max_deadlocks,
                                                                       progress)
    deadlocks = tuple(witness(net, _path(parent, via, s)) for s in dead[:max_deadlocks])
    complete = stop is None
    deadlock_free = False if n_dead else (True if complete else None)
    return Exploration("por", REDUCTION, complete, stop, count, deadlock_free=deadlock_free,
                       deadlocks=deadlocks, seconds=seconds,
                       notes=(f"reduced graph: {count:,} states",))


def search(net: Net, predicate, budget: Budget, *, progress=None) -> SearchResult:
    visible = _visible(net, predicate)

    def goal(markings: np.ndarray) -> np.ndarray:
        return np.asarray(predicate.evaluate(MarkingView(net, markings.astype(np.int64))), bool)

    count, parent, via, _, found, stop, seconds, _ = _reduced_bfs(net, budget, visible, goal, 0, progress)
    if found is not None:
        return SearchResult(True, witness(net, _path(parent, via, found)), "por", VISIBLE_REDUCTION,
                            count, False, "found", seconds)
    if stop is None:
        return SearchResult(False, None, "por", VISIBLE_REDUCTION, count, True, None, seconds)
    return SearchResult(None, None, "por", VISIBLE_REDUCTION, count, False, stop, seconds)
