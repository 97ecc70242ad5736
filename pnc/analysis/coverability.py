"""Karp–Miller coverability: an answer for unbounded nets.

The explorer stops with `stop_reason="unbounded"` as soon as a marking
strictly covers one of its ancestors.  Then this builds the coverability
graph: markings over N ∪ {ω}; a successor that strictly covers an ancestor
on its path gets ω in every place where it is larger (the path between them
can be repeated to pump those places as high as one likes).  Markings are
deduplicated globally, which keeps the graph finite and small.

The construction is sound for plain P/T nets (monotone firing).  Inhibitor
arcs and priorities break monotonicity, so callers only use it without them.
Each ω comes with its pumping sequence: a firing sequence from m0 to the
covered ancestor (the prefix) and the loop that strictly increases the place.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

from pnc.memory import Ceiling
from pnc.model.arcs import ArcKind
from pnc.model.net import Net

#: the kinds of arc Karp–Miller implements: it needs monotone firing (more tokens never disable)
ARC_KINDS = frozenset({ArcKind.NORMAL})

OMEGA = -1  # in a coverability marking: unboundedly many tokens


@dataclass(frozen=True)
class Pump:
    prefix: tuple[int, ...]  # transitions from m0 to the covered node of the graph
    loop: tuple[int, ...]    # repeating this adds tokens to the place
    needs: tuple[int, ...] = ()  # places already ω there: pump them first (their own pumps)


@dataclass(frozen=True)
class Coverability:
    complete: bool
    nodes: int
    bounds: tuple[int | None, ...]  # None = ω (unbounded)
    pumps: dict                      # place index -> Pump
    fireable: tuple[bool, ...]       # transition enabled in some coverability node
    dead_nodes: tuple[int, ...] = ()  # nodes where no transition is enabled, in BFS order
    tree: tuple = ()                 # (parent, via, loops per node, markings): for `realise`
    stop_reason: str | None = None   # why it is not complete: "max-nodes" or "memory"

    def realise(self, net: Net, node: int, max_repeats: int = 1 << 12):
        """A real firing sequence from m0 to a marking of `node` (its finite
        places exactly, its ω places some number), and that marking: the
        tree path with each acceleration's loop repeated N times, for the
        smallest N = 1, 2, 4, ... that lets every firing happen.  None if
        none up to `max_repeats` does (never for a complete graph of a
        net without inhibitor arcs, where some N always works)."""
        parent, via, loops, _ = self.tree
        steps = []
        while parent[node] >= 0:
            steps.append((via[node], loops[node]))
            node = parent[node]
        repeats = 1
        while repeats <= max_repeats:
            sequence = [x for t, grow in reversed(steps) for x in [t] + [u for loop in grow for u in loop] * repeats]
            marking = _replay(net, sequence)
            if marking is not None:
                return sequence, marking
            repeats *= 2
        return None


def _enabled(marking, pre_arcs) -> bool:
    return all(marking[p] == OMEGA or marking[p] >= w for p, w in pre_arcs)


def _fire(marking, change) -> list[int]:
    return [m if m == OMEGA else m + change[p] for p, m in enumerate(marking)]


def _replay(net: Net, sequence: list[int]) -> list[int] | None:
    """The marking after firing `sequence` from m0, or None if a firing is not enabled."""
    marking = [int(v) for v in net.m0]
    pre, change = net.pre.tolist(), net.incidence.tolist()
    for t in sequence:
        if any(m < w for m, w in zip(marking, pre[t])):
            return None
        marking = [m + c for m, c in zip(marking, change[t])]
    return marking


#: nodes between two looks at the process's memory (pnc.memory)
NODES_PER_MEMORY_CHECK = 1024


def karp_miller(net: Net, max_nodes: int = 100_000, max_memory_mib: int | None = None) -> Coverability:
    """The coverability graph, breadth first, of at most `max_nodes` nodes, stopping (incomplete)
    when the process's RSS reaches `max_memory_mib` (--max-memory)."""
    pre_arcs = [net.compiled.inputs[ArcKind.NORMAL].row(t) for t in range(len(net.transitions))]
    change = [[int(v) for v in row] for row in net.incidence]
    root = tuple(int(v) for v in net.m0)
    index = {root: 0}
    parent, via, markings, loops = [-1], [-1], [root], [()]
    pumps: dict[int, Pump] = {}
    fireable = [False] * len(net.transitions)
    dead = []
    queue = deque([0])
    ceiling, stop, expanded = Ceiling(max_memory_mib), None, 0
    while queue:
        expanded += 1
        if len(markings) >= max_nodes:
            stop = "max-nodes"
            break
        if expanded % NODES_PER_MEMORY_CHECK == 1 and ceiling.reached():
            stop = "memory"
            break
        node = queue.popleft()
        enabled = [t for t, arcs in enumerate(pre_arcs) if _enabled(markings[node], arcs)]
        if not enabled:
            dead.append(node)
        for t in enabled:
            fireable[t] = True
            grown: list[tuple[int, ...]] = []
            successor = _accelerate(_fire(markings[node], change[t]), node, t, markings, parent, via, pumps,
                                    grown)
            if successor not in index:
                index[successor] = len(markings)
                markings.append(successor)
                parent.append(node)
                via.append(t)
                loops.append(tuple(grown))
                queue.append(index[successor])
    bounds = tuple(None if any(m[p] == OMEGA for m in markings) else max(m[p] for m in markings)
                   for p in range(len(net.places)))
    return Coverability(not queue, len(markings), bounds, pumps, tuple(fireable), tuple(dead),
                        (parent, via, loops, markings), None if not queue else stop)


def _path(node: int, parent, via) -> list[int]:
    steps = []
    while parent[node] >= 0:
        steps.append(via[node])
        node = parent[node]
    return steps[::-1]


def _accelerate(successor: list[int], node: int, t: int, markings, parent, via, pumps,
                loops_out: list) -> tuple[int, ...]:
    """ω where the successor strictly covers an ancestor (node and above);
    each loop that put an ω there is appended to `loops_out`."""
    ancestor = node
    while ancestor >= 0:
        earlier = markings[ancestor]
        covers = all(s == OMEGA or (e != OMEGA and s >= e) for s, e in zip(successor, earlier))
        if covers and list(earlier) != successor:
            grown = [p for p, (s, e) in enumerate(zip(successor, earlier))
                     if s != OMEGA and e != OMEGA and s > e]
            if grown:
                prefix = _path(ancestor, parent, via)
                loop = _path(node, parent, via)[len(prefix):] + [t]
                # ω at the ancestor, or made ω on the way down to this node: the loop may take from them
                needs = tuple(q for q, s in enumerate(successor) if s == OMEGA)
                loops_out.append(tuple(loop))
                for p in grown:
                    pumps.setdefault(p, Pump(tuple(prefix), tuple(loop), needs))
                    successor[p] = OMEGA
        ancestor = parent[ancestor]
    return tuple(successor)
