"""Short witnesses for unbounded places: a shortest prefix and a short loop.

The explorer stops at the first covering it notices (a state strictly above
one of its BFS ancestors), which it only looks for where some place reaches
a new maximum, so that covering can lie deep in the graph.  Here:
- `earliest_covering` scans the explored graph level by level for the
  shallowest state that strictly covers an ancestor (at most `max_gap` steps
  up) through a loop that can be repeated: the prefix is a shortest path to
  the ancestor (BFS), and prefix + loop is as short as such a pair gets
  along BFS paths;
- `shortest_loop` searches the explored graph breadth first from that
  ancestor for the nearest state covering it: the shortest pumping loop
  from there (firings of unrelated components interleaved on the BFS tree
  path drop out);
- `shorten_loop` then drops every single firing of the loop that is not
  needed (the loop stays enabled after the prefix, its effect stays >= 0
  everywhere and > 0 on the pumped places).
"""

from __future__ import annotations

from collections import deque

import numpy as np

from pnc.model import arcs as arc_rule
from pnc.model.net import Net


def earliest_covering(net: Net, space, max_gap: int = 64) -> tuple[int, int] | None:
    """(ancestor, state) of the shallowest repeatable covering in `space`, or None."""
    parent = space.parent
    for level, start in enumerate(space.depth_starts):
        end = space.depth_starts[level + 1] if level + 1 < len(space.depth_starts) else space.n_states
        states = np.arange(start, end)
        markings = space.markings(states)
        ancestors = parent[states].astype(np.int64)
        for _ in range(min(level, max_gap)):
            alive = ancestors >= 0
            if not alive.any():
                break
            earlier = space.markings(np.where(alive, ancestors, 0))
            covers = alive & (markings >= earlier).all(axis=1) & (markings > earlier).any(axis=1)
            for row in np.flatnonzero(covers):
                loop = space.path_between(int(ancestors[row]), int(states[row]))
                if repeatable(net, loop, markings[row] - earlier[row]):
                    return int(ancestors[row]), int(states[row])
            ancestors = np.where(alive, parent[np.maximum(ancestors, 0)], -1)
    return None


def shortest_loop(net: Net, space, ancestor: int, max_depth: int = 64, budget: int = 50_000) -> list[int] | None:
    """Transition ids of a shortest loop from `ancestor`, within the explored
    graph of `space` (it needs the successor graph), to a state that
    repeatably covers it; None if there is none within the limits."""
    if space.indptr is None:
        return None
    start = space.marking(ancestor)
    back: dict[int, tuple[int, int]] = {ancestor: (-1, -1)}
    queue = deque([(ancestor, 0)])
    while queue and len(back) < budget:
        state, depth = queue.popleft()
        if depth >= max_depth:
            continue
        labels = np.flatnonzero(net.fireable(space.marking(state)))
        targets = space.successors[space.indptr[state]:space.indptr[state + 1]]
        for t, target in zip(labels, targets):
            target = int(target)
            if target in back:
                continue
            back[target] = (state, int(t))
            marking = space.marking(target)
            if (marking >= start).all() and (marking > start).any():
                loop = _walk_back(back, target)
                if repeatable(net, loop, marking - start):
                    return loop
            queue.append((target, depth + 1))
    return None


def _walk_back(back: dict, state: int) -> list[int]:
    steps = []
    while back[state][0] >= 0:
        state, t = back[state]
        steps.append(t)
    return steps[::-1]


def repeatable(net: Net, loop, growth) -> bool:
    """A loop with effect `growth` >= 0 replays from the bigger marking unless
    a place that inhibits one of its transitions grows (firing is monotone
    otherwise).  Priorities are not looked at: callers explore without them."""
    if not len(loop) or (np.asarray(growth) < 0).any():
        return False
    inhibitors = net.inhibit[list(loop)] > 0
    return not (inhibitors & (np.asarray(growth) > 0)[None, :]).any()


def shorten_loop(net: Net, prefix: list[int], loop: list[int], pumping=None) -> list[int]:
    """`loop` with every firing dropped that it does not need (module
    docstring).  `pumping`: place ids that must still grow (the witness of
    those places); by default some place the loop pumps."""
    start = _replay(net, [int(v) for v in net.m0], prefix)
    if start is None:
        return loop
    effect = np.asarray(net.incidence)[list(loop)].sum(axis=0)
    pumped = effect > 0
    if pumping is not None:
        pumped = np.zeros_like(pumped)
        pumped[list(pumping)] = True
    needed = np.all if pumping is not None else np.any
    kept = list(loop)
    i = 0
    while i < len(kept):
        candidate = kept[:i] + kept[i + 1:]
        change = np.asarray(net.incidence)[candidate].sum(axis=0) if candidate else np.zeros_like(effect)
        if candidate and (change >= 0).all() and needed(change[pumped] > 0) and \
                _replay(net, start, candidate) is not None and repeatable(net, candidate, change):
            kept = candidate
        else:
            i += 1
    return kept


def _replay(net: Net, marking: list[int], sequence) -> list[int] | None:
    """The marking after firing `sequence` by the declared rule, or None if a firing is not enabled."""
    compiled = net.compiled
    for t in sequence:
        inputs = compiled.input_arcs(t)
        if not arc_rule.enabled(marking, inputs):
            return None
        marking = arc_rule.fire(marking, inputs, compiled.post.row(t))
    return marking
