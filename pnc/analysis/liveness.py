"""Liveness, reversibility and home markings from a complete reachability graph.

All three follow from the *terminal* (bottom) strongly connected components
of the graph: a transition is L4-live iff it is fireable in some state of
every terminal component; the net is reversible iff m0 is reachable from
everywhere (one component holds everything); home markings exist iff there
is exactly one terminal component, and they are its states.

Small graphs go through networkx (`attracting_components`).  Large ones
(millions of edges, where building a networkx graph alone takes minutes) use
breadth-first searches over CSR arrays with numpy: a terminal component is
found as a set F = forward(v) with backward(v) ∩ F = F; if not, any state of
F outside backward(v) has a strictly smaller forward set, so the loop ends.
The tests check both ways agree.
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx
import numpy as np

NETWORKX_MAX_EDGES = 200_000
MAX_TERMINAL_COMPONENTS = 1000


@dataclass(frozen=True)
class Liveness:
    terminal_components: tuple[np.ndarray, ...] | None  # None: too many to list
    reversible: bool
    home_states: np.ndarray | None   # states that are home markings (None: unknown)
    n_terminal: int | None


def _reach(indptr: np.ndarray, targets: np.ndarray, seeds: np.ndarray,
           allowed: np.ndarray | None = None) -> np.ndarray:
    """Bool mask of states reachable from `seeds` (inside `allowed`)."""
    seen = np.zeros(len(indptr) - 1, bool)
    frontier = np.unique(np.asarray(seeds, np.int64))
    seen[frontier] = True
    while len(frontier):
        starts, counts = indptr[frontier], indptr[frontier + 1] - indptr[frontier]
        total = int(counts.sum())
        if total == 0:
            break
        offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        neighbours = targets[np.repeat(starts, counts) + offsets]
        neighbours = neighbours[~seen[neighbours]]
        if allowed is not None:
            neighbours = neighbours[allowed[neighbours]]
        frontier = np.unique(neighbours)
        seen[frontier] = True
    return seen


def reverse_csr(indptr: np.ndarray, successors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = len(indptr) - 1
    sources = np.repeat(np.arange(n, dtype=np.int32), np.diff(indptr))
    order = np.argsort(successors, kind="stable")
    rev_indptr = np.zeros(n + 1, np.int64)
    rev_indptr[1:] = np.cumsum(np.bincount(successors, minlength=n))
    return rev_indptr, sources[order]


def terminal_components_numpy(indptr, successors, limit=MAX_TERMINAL_COMPONENTS):
    """Terminal SCCs as arrays of state ids (None past `limit` of them)."""
    n = len(indptr) - 1
    rev = reverse_csr(indptr, successors)
    found: list[np.ndarray] = []
    dead = np.flatnonzero(np.diff(indptr) == 0)
    found.extend(dead[:, None])
    if len(found) > limit:
        return None
    resolved = _reach(*rev, dead) if len(dead) else np.zeros(n, bool)
    while not resolved.all():
        start = int(np.flatnonzero(~resolved)[0])
        component = _terminal_below(indptr, successors, rev, start)
        found.append(component)
        if len(found) > limit:
            return None
        resolved |= _reach(*rev, component)
    return found


def _terminal_below(indptr, successors, rev, start: int) -> np.ndarray:
    while True:
        forward = _reach(indptr, successors, [start])
        backward = _reach(*rev, [start], allowed=forward)
        outside = forward & ~backward
        if not outside.any():
            return np.flatnonzero(forward)
        start = int(np.flatnonzero(outside)[0])


def terminal_components_networkx(indptr, successors):
    graph = nx.DiGraph()
    n = len(indptr) - 1
    graph.add_nodes_from(range(n))
    sources = np.repeat(np.arange(n), np.diff(indptr))
    graph.add_edges_from(zip(sources.tolist(), successors.tolist()))
    return [np.array(sorted(c), np.int64) for c in nx.attracting_components(graph)]


def analyse_graph(indptr: np.ndarray, successors: np.ndarray) -> Liveness:
    if len(successors) <= NETWORKX_MAX_EDGES:
        components = terminal_components_networkx(indptr, successors)
    else:
        components = terminal_components_numpy(indptr, successors)
    n = len(indptr) - 1
    if components is None:  # more than the limit, so certainly not one: no home marking
        return Liveness(None, False, np.zeros(0, np.int64), None)
    components = sorted(components, key=lambda c: int(c[0]))
    reversible = len(components) == 1 and len(components[0]) == n
    home = components[0] if len(components) == 1 else np.zeros(0, np.int64)
    return Liveness(tuple(components), reversible, home, len(components))


def live_transitions(components, fireable_in) -> np.ndarray:
    """(T,) bool: fireable somewhere in every terminal component.
    `fireable_in(states) -> (T,) bool` evaluates the firing rule on states."""
    live = None
    for component in components:
        here = fireable_in(component)
        live = here if live is None else live & here
        if not live.any():
            break
    return live
