"""Liveness, reversibility and home markings from a complete reachability graph.

All three follow from the *terminal* (bottom) strongly connected components
of the graph: a transition is L4-live iff it is fireable in some state of
every terminal component; the net is reversible iff m0 is reachable from
everywhere (one component holds everything); home markings exist iff there
is exactly one terminal component, and they are its states.

The components come from SciPy's strongly connected components on the CSR
graph (Pearce's iterative variant of Tarjan's algorithm, in C): linear in
states + edges, with no sort and no Python object per state.  A component is
terminal iff no edge leaves it.  networkx's `attracting_components` stays as
the tests' independent oracle (`terminal_components_networkx`).  Graphs of
fewer than `SMALL_GRAPH` states and edges together take an iterative Tarjan
in Python instead: importing scipy.sparse (some 0.25 s of CPU) costs more
than the search on them (about 1 us per state or edge).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MAX_TERMINAL_COMPONENTS = 1000
SMALL_GRAPH = 200_000


@dataclass(frozen=True)
class Liveness:
    terminal_components: tuple[np.ndarray, ...] | None  # None: too many to list
    reversible: bool
    home_states: np.ndarray | None   # states that are home markings (None: unknown)
    n_terminal: int | None
    labels: np.ndarray | None = None      # component of each state
    terminal: np.ndarray | None = None    # bool per component label


def strong_components(indptr: np.ndarray, successors: np.ndarray) -> tuple[int, np.ndarray]:
    """(number of SCCs, label of each state), linear time."""
    if len(indptr) - 1 + len(successors) < SMALL_GRAPH:
        return _tarjan(indptr.tolist(), successors.tolist())
    from scipy.sparse import csr_matrix
    from scipy.sparse.csgraph import connected_components

    n = len(indptr) - 1
    graph = csr_matrix((np.ones(len(successors), np.int8), successors.astype(np.int32, copy=False),
                        indptr), shape=(n, n))
    return connected_components(graph, directed=True, connection="strong")


def _tarjan(indptr: list[int], successors: list[int]) -> tuple[int, np.ndarray]:
    """Tarjan's algorithm with an explicit stack (no recursion limit)."""
    n = len(indptr) - 1
    index, low, label = [-1] * n, [0] * n, [-1] * n
    stack, on_stack, counter, count = [], [False] * n, 0, 0
    for root in range(n):
        if index[root] >= 0:
            continue
        work = [(root, indptr[root])]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, edge = work[-1]
            if edge < indptr[v + 1]:
                work[-1] = (v, edge + 1)
                w = successors[edge]
                if index[w] < 0:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, indptr[w]))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
            if low[v] == index[v]:
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    label[w] = count
                    if w == v:
                        break
                count += 1
    return count, np.asarray(label, np.int64)


def terminal_labels(indptr: np.ndarray, successors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(label per state, bool per label: terminal, i.e. no edge leaves it)."""
    count, labels = strong_components(indptr, successors)
    sources = np.repeat(labels, np.diff(indptr))
    targets = labels[successors]
    terminal = np.ones(count, bool)
    terminal[sources[sources != targets]] = False
    return labels, terminal


def terminal_components(indptr, successors, limit=MAX_TERMINAL_COMPONENTS):
    """Terminal SCCs as sorted arrays of state ids (None past `limit` of them)."""
    labels, terminal = terminal_labels(indptr, successors)
    if terminal.sum() > limit:
        return None
    states = np.flatnonzero(terminal[labels])
    order = np.argsort(labels[states], kind="stable")
    states = states[order]
    cuts = np.flatnonzero(np.diff(labels[states])) + 1
    return [np.sort(c) for c in np.split(states, cuts)] if len(states) else []


def terminal_components_networkx(indptr, successors):
    """The oracle of the tests: networkx's attracting components."""
    import networkx as nx

    graph = nx.DiGraph()
    n = len(indptr) - 1
    graph.add_nodes_from(range(n))
    sources = np.repeat(np.arange(n), np.diff(indptr))
    graph.add_edges_from(zip(sources.tolist(), successors.tolist()))
    return [np.array(sorted(c), np.int64) for c in nx.attracting_components(graph)]


def analyse_graph(indptr: np.ndarray, successors: np.ndarray) -> Liveness:
    labels, terminal = terminal_labels(indptr, successors)
    n_terminal = int(terminal.sum())
    n = len(indptr) - 1
    reversible = n_terminal == 1 and bool(terminal[labels].all())
    home = np.flatnonzero(terminal[labels]) if n_terminal == 1 else np.zeros(0, np.int64)
    components = None
    if n_terminal <= MAX_TERMINAL_COMPONENTS:
        components = tuple(terminal_components(indptr, successors) or ())
    return Liveness(components, reversible or n == 0, home, n_terminal, labels, terminal)


def live_transitions(graph: Liveness, fireable_rows, chunk: int = 1 << 16) -> np.ndarray:
    """(T,) bool: fireable somewhere in every terminal component (L4-live).
    `fireable_rows(states) -> (len(states), T) bool` is the firing rule on
    explored states; it is evaluated on the states of terminal components
    only, in chunks, and folded per component with one sort."""
    states = np.flatnonzero(graph.terminal[graph.labels])
    order = np.argsort(graph.labels[states], kind="stable")
    states = states[order]
    compact = np.cumsum(np.r_[True, np.diff(graph.labels[states]) != 0]) - 1
    n_components = int(compact[-1]) + 1 if len(states) else 0
    seen = None
    for a in range(0, len(states), chunk):
        rows = fireable_rows(states[a:a + chunk])
        if seen is None:
            seen = np.zeros((n_components, rows.shape[1]), bool)
        part = compact[a:a + chunk]
        cuts = np.flatnonzero(np.r_[True, np.diff(part) != 0])
        seen[part[cuts]] |= np.logical_or.reduceat(rows, cuts, axis=0)
    if seen is None:
        return np.zeros(0, bool)
    return seen.all(axis=0)
