"""The explicit engine: the full reachability graph (pnc.analysis.reachability),
then deadlocks with shortest witnesses, bounds, and liveness from the
terminal SCCs (pnc.analysis.liveness).  Exact whenever it completes."""

from __future__ import annotations

import numpy as np

from pnc.analysis import levels
from pnc.analysis.engines.base import (
    BoundResult,
    Budget,
    Exploration,
    MarkingView,
    SearchResult,
    environment_places,
    witness,
)
from pnc.analysis.liveness import analyse_graph, live_transitions
from pnc.analysis.reachability import EnablingRule, StateSpace
from pnc.analysis.reachability import explore as explore_graph
from pnc.memory import Ceiling
from pnc.model.net import Net, priority_filter

#: what the terminal SCCs take at their peak (pnc.analysis.liveness: SciPy's CSR copy of the graph,
#: each edge's source and target component, each state's label): bytes per edge and per state
SCC_BYTES_PER_EDGE, SCC_BYTES_PER_STATE = 20, 48


def fireable_rows(net: Net, space: StateSpace):
    """states -> (len, T) bool: the firing rule on explored states, in chunks."""
    rule = EnablingRule.of(net)

    def rows(states: np.ndarray) -> np.ndarray:
        out = []
        step = max(1024, (1 << 21) // max(1, len(net.places)))
        for a in range(0, len(states), step):
            marking_t = space.layout.unpack_t(space.keys[states[a:a + step]], np.int64)
            out.append(priority_filter(net, np.ascontiguousarray(rule.enabled_t(marking_t).T)))
        return np.concatenate(out) if out else np.zeros((0, len(net.transitions)), bool)
    return rows


def _progress(progress, phase: str, budget: Budget):
    """The explorer's progress: the caller's callable, told this phase
    (pnc.analysis.progress), or a bool (a bar of the explorer's own)."""
    if callable(progress):
        return lambda event: progress({**event, "engine": "explicit", "phase": phase,
                                       "max_states": budget.max_states})
    return bool(progress)


def explore(net: Net, budget: Budget, *, liveness: bool = True, max_deadlocks: int = 10, progress=None,
            seed_bounds: np.ndarray | None = None, bounded: np.ndarray | None = None,
            environment=frozenset(), observer=None, interpreted_only: bool = False) -> Exploration:
    """The reachability graph and what it proves; `interpreted_only`: the first round, without numba
    (pnc.analysis.levels.first_round: stopped with reachability.INTERPRETED where it runs out)."""
    search = levels.first_round if interpreted_only else explore_graph
    space = search(net, max_states=budget.max_states, max_memory_mib=budget.max_memory_mib,
                   record_graph=liveness, bounds=seed_bounds, progress=_progress(progress, "explore", budget),
                   seconds=budget.seconds, bounded=bounded, observer=observer)
    deadlocks = tuple(witness(net, space.path(int(s))) for s in space.dead_states[:max_deadlocks])
    facts = dict(engine="explicit", reduction=None, complete=space.complete, stop_reason=space.stop_reason,
                 explored=int(space.n_states), deadlocks=deadlocks, seconds=space.seconds, space=space,
                 n_deadlocks=len(space.dead_states) if space.complete else None)
    if space.dead_states.size:
        facts["deadlock_free"] = False
    if not space.complete:
        return Exploration(**facts)
    facts.update(states=int(space.n_states), edges=int(space.n_edges),
                 bounds={p: int(v) for p, v in zip(net.places, space.place_max)},
                 max_token_sum=int(space.max_token_sum), deadlock_free=not space.dead_states.size,
                 dead_transitions=tuple(t for t, f in zip(net.transitions, space.fired) if not f))
    ceiling = Ceiling(budget.max_memory_mib)
    if liveness:
        facts.update(_liveness(net, space, progress, ceiling))
    if environment and facts["stop_reason"] is None:  # (not when the ceiling already stopped the work)
        facts.update(_quiescent(net, space, environment, ceiling))
    return Exploration(**facts)


def _liveness(net: Net, space: StateSpace, progress, ceiling: Ceiling) -> dict:
    """Liveness, reversibility and the home marking from the terminal SCCs of the complete graph.
    The memory ceiling watches this work too: when the SCCs would pass it (or numpy runs out of
    memory), the three stay unknown and the exploration, complete, says why (stop_reason memory)."""
    need = SCC_BYTES_PER_EDGE * int(space.n_edges) + SCC_BYTES_PER_STATE * int(space.n_states)
    if space.indptr is None or ceiling.would_pass(need):  # (no graph: joining it would have passed the ceiling)
        return _stopped_after(ceiling, "the terminal SCCs")
    if callable(progress):
        progress({"engine": "explicit", "phase": "liveness"})
    try:
        graph = analyse_graph(space.indptr, space.successors)
        live = live_transitions(graph, fireable_rows(net, space))
    except MemoryError:
        return _stopped_after(ceiling, "the terminal SCCs")
    return dict(live_transitions=tuple(t for t, ok in zip(net.transitions, live) if ok),
                reversible=graph.reversible, home_marking=graph.n_terminal == 1,
                notes=(f"terminal SCCs: {graph.n_terminal}",), graph=graph)


def _stopped_after(ceiling: Ceiling, work: str) -> dict:
    return dict(stop_reason="memory", notes=(f"{work} were not computed: {ceiling.reason()}",))


def _quiescent(net: Net, space: StateSpace, environment, ceiling: Ceiling) -> dict:
    """How many explored markings are quiescent (only the environment can
    move, every place it feeds is empty), and the first (a shortest trace);
    nothing (unknown) when the memory ceiling is reached on the way."""
    env, fed = environment_places(net, environment)
    rows = fireable_rows(net, space)
    count, first = 0, None
    step = 1 << 16
    for a in range(0, space.n_states, step):
        if ceiling.reached():
            return _stopped_after(ceiling, "the quiescent markings")
        states = np.arange(a, min(space.n_states, a + step))
        quiet = ~rows(states)[:, ~env].any(axis=1) & (space.markings(states)[:, fed] == 0).all(axis=1)
        count += int(quiet.sum())
        if first is None and quiet.any():
            first = int(states[np.argmax(quiet)])
    return dict(quiescent=count, quiescent_witness=None if first is None else witness(net, space.path(first)))


def goal_of(net: Net, predicate):
    """(P, n) markings -> (n,) bool: the predicate on the explorer's chunks."""
    rule = EnablingRule.of(net)

    def fireable(markings: np.ndarray) -> np.ndarray:
        return priority_filter(net, np.ascontiguousarray(rule.enabled_t(np.ascontiguousarray(markings.T)).T))

    def goal(marking_t: np.ndarray) -> np.ndarray:
        view = MarkingView(net, marking_t.T.astype(np.int64), fireable)
        return np.asarray(predicate.evaluate(view), bool)
    return goal


def search(net: Net, predicate, budget: Budget, *, progress=None) -> SearchResult:
    space = explore_graph(net, max_states=budget.max_states, max_memory_mib=budget.max_memory_mib,
                          record_graph=False, progress=_progress(progress, "search", budget),
                          goal=goal_of(net, predicate), seconds=budget.seconds)
    found = space.extra.get("found")
    if found is not None:
        return SearchResult(True, witness(net, space.path(found)), "explicit", None, int(space.n_states),
                            False, "found", space.seconds)
    if space.complete:
        return SearchResult(False, None, "explicit", None, int(space.n_states), True, None, space.seconds)
    return SearchResult(None, None, "explicit", None, int(space.n_states), False, space.stop_reason, space.seconds)


def upper_bound(net: Net, weights: dict[str, int], budget: Budget) -> BoundResult:
    space = explore_graph(net, max_states=budget.max_states, max_memory_mib=budget.max_memory_mib,
                          record_graph=False, seconds=budget.seconds)
    if space.stop_reason == "unbounded":
        ancestor, state = space.covering
        grown = space.marking(state) > space.marking(ancestor)
        if any(grown[net.index_of_place(p)] and w > 0 for p, w in weights.items()):
            return BoundResult("omega", True, "explicit", witness(net, space.path(state)), int(space.n_states))
    if not space.complete:
        return BoundResult(None, False, "explicit", None, int(space.n_states))
    w = np.zeros(len(net.places), np.int64)
    for place, weight in weights.items():
        w[net.index_of_place(place)] = weight
    best, best_state = None, 0
    step = 1 << 16
    for a in range(0, space.n_states, step):
        values = space.markings(np.arange(a, min(space.n_states, a + step))) @ w
        i = int(np.argmax(values))
        if best is None or values[i] > best:
            best, best_state = int(values[i]), a + i
    return BoundResult(best, True, "explicit", witness(net, space.path(best_state)), int(space.n_states))
