"""Breadth-first exploration in numpy, one BFS level at a time: the explicit
search of a small state space without the compiled kernels.

pnc.analysis.reachability's explorer runs in numba kernels (and, below a few
thousand states, the same kernels interpreted, state by state).  Loading
numba and its cached machine code costs more CPU than many whole answers
(some 0.7 s; pnc.analysis.engines), and interpreted, a state costs
microseconds per place and transition.  Here a level is expanded with a few
array operations over all its states at once: the enabled (state,
transition) pairs (reachability.EnablingRule, the net's priority filter),
the successors as rows `marking + incidence[t]`, and the new ones among them
by a dict over the rows' bytes (the one Python step per successor).  Levels
are cheap while they are wide; `explore` stops at a budget of work
(`LEVEL_WORK`, about 0.3 s: successors, states by the input arcs they
test, a price per level) so that large state spaces and deep, narrow ones
go to the compiled explorer early.

The result is the explorer's StateSpace (reachability.StateSpace): BFS ids,
parents and the transitions that reached each state (so witnesses are
shortest paths), the keys packed in a reachability.Layout fitted to the
largest counts seen, and the CSR graph when asked.  Observers and goals
see the same batches (each level's markings and fireable pairs, in BFS
order) as in the compiled search.  Handled: normal and inhibitor arcs and
priorities (`refusal` names any other kind: a reset arc's firing is not a
constant row).  An unbounded net is never claimed: its search stops at the
budget (`stop_reason` "max-states") and the compiled explorer, which finds
pumping loops, takes over.
"""

from __future__ import annotations

import time

import numpy as np

from pnc.model.arcs import ArcKind, unsupported_kinds
from pnc.model.net import Net, priority_filter

#: the arc kinds whose firing is `marking + incidence[t]` where the enabling rule allows it
HANDLES = frozenset({ArcKind.NORMAL, ArcKind.INHIBITOR})
#: the work of one exploration by default, in units of about a microsecond (`_work`): some 0.3 s
LEVEL_WORK = 300_000
#: what one level costs beyond its states and successors (its dozen numpy calls: some 0.15 ms)
LEVEL_PRICE = 150
#: the most cells (states x places) the stored markings may take
MAX_CELLS = 1 << 25


def refusal(net: Net) -> str | None:
    """Why this explorer does not take `net` (None: it does)."""
    other = unsupported_kinds(net.compiled.kinds, HANDLES)
    return f"the level explorer does not handle {', '.join(other)} arcs" if other else None


def _dtype(net: Net, bounds):
    """The narrowest signed type whose half holds every weight, m0 and the
    places' proven `bounds` (None: not all proven; the search stops at a
    count past that half, `explore`)."""
    top = int(max(net.m0.max(initial=0), net.pre.max(initial=0), net.inhibit.max(initial=0),
                  net.post.max(initial=0), 0 if bounds is None else max(bounds, default=0)))
    narrow = np.int8 if bounds is not None and top < 1 << 6 else np.int16
    return narrow if top < 1 << (8 * np.dtype(narrow).itemsize - 2) else np.int32 if top < 1 << 29 else np.int64


class _Levels:
    """The search's state: every stored marking by level, the dict of their bytes, parents, tallies."""

    def __init__(self, net: Net, dtype, record_graph: bool):
        from pnc.analysis.reachability import EnablingRule

        self.net, self.dtype, self.record_graph = net, dtype, record_graph
        self.rule = EnablingRule.of(net)
        self.incidence = net.incidence.astype(dtype)
        self.limit = np.iinfo(dtype).max // 2  # a count past it stops the search (see `explore`)
        m0 = net.m0.astype(dtype)[None, :]
        self.seen = {m0.tobytes(): 0}
        self.markings, self.parents, self.vias = [m0], [np.full(1, -1, np.int64)], [np.full(1, -1, np.int64)]
        self.degrees, self.successors, self.dead = [], [], []
        self.depth_starts = [0]
        self.fired = np.zeros(len(net.transitions), bool)
        self.place_max = net.m0.astype(np.int64).copy()
        self.max_sum = int(net.m0.sum())
        self.edges = 0

    @property
    def count(self) -> int:
        return len(self.seen)

    def fireable(self, frontier: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, transition) of every fireable firing of the level's markings, row-major."""
        marking_t = np.ascontiguousarray(frontier.T)
        pairs = None if self.net.priority.any() else self.rule.enabled_pairs(marking_t)
        if pairs is None:
            pairs = np.nonzero(priority_filter(self.net, self.rule.enabled_t(marking_t).T))
        return pairs

    def expand(self, first: int, frontier: np.ndarray, pairs, room: int) -> tuple[np.ndarray, bool]:
        """The new markings the level's firings reach (at most `room` of them: the second value
        says whether some were left out), stored with their parents; tallies updated."""
        rows, ts = pairs
        self.fired[ts] = True
        degree = np.bincount(rows, minlength=len(frontier))
        self.dead.append(first + np.flatnonzero(degree == 0))
        self.degrees.append(degree)
        self.edges += len(rows)
        after = frontier[rows] + self.incidence[ts]
        width = after.shape[1] * after.itemsize
        raw = after.tobytes()
        seen, count = self.seen, self.count
        keys = (raw[i:i + width] for i in range(0, len(raw), width)) if width else (b"" for _ in rows)
        ids = np.fromiter((seen.setdefault(key, len(seen)) for key in keys), np.int64, len(rows))
        fresh = np.flatnonzero(ids >= count)
        _, at = np.unique(ids[fresh], return_index=True)
        new = fresh[at]  # the first firing that reached each new marking, in id order
        cut = len(new) > room
        if cut:
            for i in new[room:]:
                del seen[raw[i * width:(i + 1) * width]]
            new = new[:room]
            ids = np.where(ids >= count + room, -1, ids)
        if self.record_graph:
            self.successors.append(ids.astype(np.int32))
        level = after[new]
        self.markings.append(level)
        self.parents.append(first + rows[new])
        self.vias.append(ts[new].astype(np.int64))
        if len(level):
            np.maximum(self.place_max, level.max(axis=0), out=self.place_max)
            self.max_sum = max(self.max_sum, int(level.sum(axis=1, dtype=np.int64).max()))
        return level, cut

    def space(self, stop: str | None, expanded: int, started: float):
        """The reachability.StateSpace of what was stored (the graph only of a complete search)."""
        from pnc.analysis.reachability import Layout, StateSpace, bits_for

        count = self.count
        layout = Layout.for_bits(bits_for(np.maximum(self.place_max, 1)))
        keys = layout.pack(np.concatenate(self.markings)) if count else np.zeros((0, layout.n_words), np.uint64)
        indptr = successors = None
        if stop is None and self.record_graph:
            indptr = np.zeros(count + 1, np.int64)
            np.cumsum(np.concatenate(self.degrees), out=indptr[1:expanded + 1])
            successors = np.concatenate(self.successors) if self.successors else np.zeros(0, np.int32)
        dead = np.concatenate(self.dead) if self.dead else np.zeros(0, np.int64)
        return StateSpace(self.net, stop is None, stop, count, self.edges, layout, keys,
                          np.concatenate(self.parents), np.concatenate(self.vias),
                          np.asarray(self.depth_starts, np.int64), self.place_max, self.max_sum, dead, self.fired,
                          indptr, successors, None, time.perf_counter() - started,
                          {"table_bytes": 0, "expanded": expanded, "explorer": "levels"})


#: the stop reason of a search that spent its work budget (or met a count its rows cannot hold):
#: the compiled explorer takes over from there
BUDGET = "levels-budget"


def explore(net: Net, *, max_states: int, record_graph: bool = False, observer=None, goal=None,
            work: int | None = None, progress=None, bounds=None, max_memory_mib: int | None = None,
            seconds: float | None = None):
    """The reachability.StateSpace of a breadth-first search of `net` from m0,
    as reachability.explore gives it (`observer`, `goal`, `max_states` and
    `record_graph` alike), or None where `refusal` says this explorer does
    not apply.  `work` (default LEVEL_WORK): the search stops (`stop_reason`
    BUDGET) before a level whose work (`_work`) would take it past that, or at a count past half of what its rows hold (`bounds`:
    every place's proven bound, or None, which choose them); `progress` a
    callable told each level as reachability's explorer tells it;
    `max_memory_mib` the ceiling on the process's memory (pnc.memory;
    `stop_reason` "memory"), `seconds` a time budget (`stop_reason` "time")."""
    from pnc.memory import Ceiling

    if refusal(net) is not None:
        return None
    started = time.perf_counter()
    limits = (LEVEL_WORK if work is None else work, Ceiling(max_memory_mib),
              None if seconds is None else started + seconds)
    known = None if bounds is None or any(b is None for b in bounds) else [int(b) for b in bounds]
    levels = _Levels(net, _dtype(net, known), record_graph)
    first, frontier, spent, stop = 0, levels.markings[0], 0, None
    while len(frontier):
        if goal is not None:
            hits = np.flatnonzero(goal(np.ascontiguousarray(frontier.T)))
            if len(hits):
                stop, levels.found = "found", first + int(hits[0])
                break
        pairs = levels.fireable(frontier)
        spent += _work(net, len(frontier), len(pairs[0]))
        stop = _limit(levels, spent, len(pairs[0]), limits)
        if stop is not None:
            break
        if observer is not None and getattr(observer, "watching", True) and \
                observer(first, np.ascontiguousarray(frontier.T), pairs):
            stop, first = "decided", first + len(frontier)
            break
        expanded = len(frontier)
        frontier, cut = levels.expand(first, frontier, pairs, max_states - levels.count)
        first += expanded
        if len(frontier):
            levels.depth_starts.append(first)
        if progress:
            progress({"engine": "explicit", "phase": "explore", "states": levels.count,
                      "level": len(levels.depth_starts) - 1, "frontier": len(frontier), "max_states": max_states})
        if cut:
            stop = "max-states"
            break
    space = levels.space(stop, first, started)
    if stop == "found":
        space.extra["found"] = levels.found
    return space


def _work(net: Net, states: int, successors: int) -> int:
    """What a level of `states` states and `successors` firings costs, in about microseconds (measured
    on the MCC nets): per successor its row and its bytes' lookup, more on wide nets; per state the
    test of every input arc, vectorised; LEVEL_PRICE the level."""
    arcs = net.compiled.inputs[ArcKind.NORMAL].place.size + net.compiled.inputs[ArcKind.INHIBITOR].place.size
    return successors * (100 + len(net.places)) // 200 + states * arcs // 400 + LEVEL_PRICE


def _limit(levels: _Levels, spent: int, successors: int, limits) -> str | None:
    """Why the search stops before the next level (None: it goes on): BUDGET (the work,
    a count the rows may not hold, MAX_CELLS), "memory" or "time"."""
    work, ceiling, deadline = limits
    if spent > work or levels.place_max.max(initial=0) > levels.limit or \
            (levels.count + successors) * len(levels.net.places) > MAX_CELLS:
        return BUDGET
    if ceiling.reached():
        return "memory"
    if deadline is not None and time.perf_counter() > deadline:
        return "time"
    return None



def first_round(net: Net, *, max_states: int, max_memory_mib: int, record_graph: bool, bounds=None,
                bounded=None, progress=None, seconds: float | None = None, observer=None):
    """reachability.explore(net, interpreted_only=True, ...) with its arguments, by this explorer where
    it takes the net (else by the interpreted kernels): its StateSpace, with reachability.INTERPRETED
    as the stop reason where the budget ran out, so the caller goes on to the compiled kernels (or to
    another engine).  `bounds` (the seed of the bit fields) are proven where `bounded` says so; where
    they are not all proven, the interpreted kernels run."""
    from dataclasses import replace

    from pnc.analysis import reachability

    proven = None
    if bounds is not None and bounded is not None and np.asarray(bounded, bool).all():
        proven = [int(b) for b in bounds]
    # a net not proven bounded may be unbounded: the interpreted kernels search for pumping loops
    # and prove it before another engine is tried (this search would only run out of its budget)
    space = None if proven is None else explore(
        net, max_states=max_states, record_graph=record_graph, observer=observer,
        progress=progress if callable(progress) else None, bounds=proven, max_memory_mib=max_memory_mib,
        seconds=seconds)
    if space is None:
        return reachability.explore(net, max_states=max_states, max_memory_mib=max_memory_mib,
                                    record_graph=record_graph, bounds=bounds, bounded=bounded, progress=progress,
                                    seconds=seconds, observer=observer, interpreted_only=True)
    if space.stop_reason == BUDGET:
        return replace(space, stop_reason=reachability.INTERPRETED)
    return space
