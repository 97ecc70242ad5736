"""Saturation: the reachable markings as a multi-valued decision diagram.

Ciardo's saturation (Ciardo, Marmorstein and Siminiceanu, "The saturation
algorithm for symbolic state-space exploration", STTT 2006), as ITS-Tools and
GreatSPN build their state spaces.  One level per place, in the symbolic
engine's order (`symbolic.place_order`); the value at a level is the place's
token count, so a place of a thousand tokens is one node with a thousand
arcs, not ten bits counted one firing at a time.  The diagram is
quasi-reduced (every path visits every level), node 1 is the terminal and
node 0 the empty set.

A transition's relation is a product of local ones (Kronecker consistency):
at each place it touches, value i goes to i + C[t, p] if i >= pre and
i < inhibitor weight; other places keep their value.  Events are grouped by
their top level (the first place they touch).  A node at level k is
*saturated* when the set below it is closed under every event whose top is
at or below k; the reachable set is the saturated root above the initial
marking.  Saturating a node fires its own events to a local fixpoint on the
node itself, firing below through `_fire` (which saturates each node it
builds, so the recursion never leaves an unsaturated node behind).  Union
keeps saturation (an image of a union is the union of the images), so the
children of a node are unions of saturated nodes.

The priority filter is not a product of local relations: nets with
priorities stay with chaining (`symbolic.explore`).  A place beyond
MAX_TOKENS tokens stops the search as "unbounded", like the binary fields'
MAX_BITS.
"""

from __future__ import annotations

import sys
import time
from contextlib import contextmanager

import numpy as np

from pnc.analysis.engines.base import Meter, OutOfWork
from pnc.memory import Ceiling
from pnc.model.net import Net

MAX_TOKENS = 1 << 24   # as symbolic.MAX_BITS: a place beyond this is taken for unbounded
CHECK_EVERY = 4096     # budget checks, in saturated nodes
#: a step of saturation's Python loops (an arc visited, an event tried), in the work meter's units: three
#: of the decision-diagram nodes an oxidd image reads (bench/work.py: some 0.8 M steps and 2-4 M nodes per
#: CPU second)
STEP_WORK = 3


class Unbounded(Exception):
    pass


class Stopped(Exception):
    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


class Diagram:
    """The nodes of one net's quasi-reduced MDD and the saturation over them."""

    def __init__(self, net: Net, order: list[int], seconds: float | None = None,
                 max_memory_mib: int | None = None, started: float | None = None, meter: Meter | None = None):
        self.net, self.order = net, list(order)
        self.levels = len(order)
        self.level_of_place = np.empty(len(order), np.int64)
        self.level_of_place[self.order] = np.arange(self.levels)
        # node 0: empty, node 1: the terminal (level `levels`)
        self.level = [self.levels, self.levels]
        self.kids: list[tuple] = [(), ()]
        self.unique: dict = {}
        self.union_cache: dict = {}
        self.fire_cache: dict = {}
        self.started = time.perf_counter() if started is None else started
        self.seconds, self.ceiling, self.work = seconds, Ceiling(max_memory_mib), 0
        self.meter, self.counted, self.steps = meter or Meter(None), 0, 0
        self._events()

    # ---- the events ----------------------------------------------------------
    def _events(self) -> None:
        """Per transition: its local rule at each level it touches, top and bottom level."""
        net = self.net
        touched = (net.pre > 0) | (net.post > 0) | (net.inhibit > 0)
        self.local: list[dict[int, tuple[int, int, int]]] = []
        self.bottom: list[int] = []
        self.at_level: list[list[int]] = [[] for _ in range(self.levels)]
        for t in range(len(net.transitions)):
            rules = {int(self.level_of_place[p]): (int(net.pre[t, p]), int(net.post[t, p] - net.pre[t, p]),
                                                   int(net.inhibit[t, p]))
                     for p in np.flatnonzero(touched[t])}
            self.local.append(rules)
            self.bottom.append(max(rules, default=-1))
            if rules:
                self.at_level[min(rules)].append(t)

    @staticmethod
    def step(rule, i: int):
        """The value after the event at one level, or None where it is not enabled."""
        pre, change, inhibit = rule
        if i < pre or (inhibit and i >= inhibit):
            return None
        return i + change

    # ---- nodes ---------------------------------------------------------------
    def node(self, level: int, children: dict) -> int:
        if not children:
            return 0
        key = (level, tuple(sorted(children.items())))
        found = self.unique.get(key)
        if found is None:
            found = len(self.kids)
            self.unique[key] = found
            self.level.append(level)
            self.kids.append(key[1])
        return found

    def union(self, a: int, b: int) -> int:
        if a == b or b == 0:
            return a
        if a == 0:
            return b
        key = (a, b) if a < b else (b, a)
        found = self.union_cache.get(key)
        if found is None:
            children = dict(self.kids[a])
            self.steps += len(self.kids[b])
            for value, child in self.kids[b]:
                here = children.get(value)
                children[value] = child if here is None else self.union(here, child)
            found = self.node(self.level[a], children)
            self.union_cache[key] = found
        return found

    # ---- saturation ------------------------------------------------------------
    def built(self) -> int:
        """The work done so far, in the meter's units: every node created and every step of the
        loops of a saturation, an image and a union (an arc visited, an event tried)."""
        return STEP_WORK * (len(self.kids) + self.steps)

    def _check(self) -> None:
        self.work += 1
        if self.work % CHECK_EVERY != 1:  # the first node too: a budget already spent stops at once
            return
        built = self.built()
        try:
            self.meter.spend(built - self.counted)
        except OutOfWork:
            raise Stopped("work") from None
        finally:
            self.counted = built
        if self.seconds is not None and time.perf_counter() - self.started > self.seconds:
            raise Stopped("time")
        if self.ceiling.reached():
            raise Stopped("memory")

    def saturate(self, level: int, children: dict) -> int:
        """The node of `children` (saturated nodes one level down) closed
        under the events whose top is `level`, fired to a local fixpoint."""
        self._check()
        events = self.at_level[level]
        if events:
            pending, waiting = list(children), set(children)
            while pending:
                i = pending.pop()
                waiting.discard(i)
                self.steps += len(events)
                for t in events:
                    j = self.step(self.local[t][level], i)
                    if j is None:
                        continue
                    if j > MAX_TOKENS:
                        raise Unbounded()
                    below = self._fire(children[i], t, level + 1)
                    if below == 0:
                        continue
                    old = children.get(j, 0)
                    new = self.union(old, below)
                    if new != old:
                        children[j] = new
                        if j not in waiting:
                            waiting.add(j)
                            pending.append(j)
        return self.node(level, children)

    def _fire(self, q: int, t: int, level: int) -> int:
        """The saturated image of node q (at `level`) under t's part at and below `level`."""
        if level > self.bottom[t] or q == 0:
            return q
        key = (q, t)
        found = self.fire_cache.get(key)
        if found is not None:
            self.steps += 1
            return found
        rule = self.local[t].get(level)
        children: dict = {}
        self.steps += len(self.kids[q])
        for i, child in self.kids[q]:
            j = i if rule is None else self.step(rule, i)
            if j is None:
                continue
            if j > MAX_TOKENS:
                raise Unbounded()
            below = self._fire(child, t, level + 1)
            if below:
                old = children.get(j, 0)
                children[j] = self.union(old, below)
        found = self.saturate(level, children) if children else 0
        self.fire_cache[key] = found
        return found

    @contextmanager
    def _deep(self):
        """Room on the stack for recursions through every level."""
        limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(limit, 8 * self.levels + 1000))
        try:
            yield
        finally:
            sys.setrecursionlimit(limit)

    def reachable(self, m0) -> int:
        """The saturated root above the initial marking (built bottom-up, each node saturated)."""
        with self._deep():
            node = 1
            for level in reversed(range(self.levels)):
                node = self.saturate(level, {int(m0[self.order[level]]): node})
        self.meter.spent += self.built() - self.counted  # the last stretch, past the last check: done, counted
        self.counted = self.built()
        return node

    # ---- reading the set ----------------------------------------------------------
    def live_nodes(self, root: int) -> list[int]:
        """The nodes under `root`, root first, each before its children (levels grow); none when `root`
        is a terminal (the set of a net with no place)."""
        seen, out, stack = {root}, [], [root] if root > 1 else []
        while stack:
            n = stack.pop()
            out.append(n)
            for _, child in self.kids[n]:
                if child > 1 and child not in seen:
                    seen.add(child)
                    stack.append(child)
        out.sort(key=lambda n: self.level[n])
        return out

    def arcs(self, root: int) -> int:
        """How many arcs the set's nodes have."""
        return sum(len(self.kids[n]) for n in self.live_nodes(root))

    def count(self, root: int) -> int:
        """|set| (Python int, exact)."""
        counts = {0: 0, 1: 1}
        for n in reversed(self.live_nodes(root)):
            counts[n] = sum(counts[c] for _, c in self.kids[n])
        return counts[root]

    def max_sum(self, root: int) -> int:
        """The largest token sum of a marking of the set (longest path)."""
        best = {1: 0}
        for n in reversed(self.live_nodes(root)):
            best[n] = max(value + best[child] for value, child in self.kids[n])
        return best[root]

    def enabled_counts(self, root: int) -> list[int]:
        """Per transition, how many markings of the set enable it: the paths
        into each node at its top level times the paths below that pass its
        guards (levels it does not touch pass every value)."""
        nodes = self.live_nodes(root)
        into = {root: 1}
        for n in nodes:
            for _, child in self.kids[n]:
                into[child] = into.get(child, 0) + into[n]
        counts = {0: 0, 1: 1}
        for n in reversed(nodes):
            counts[n] = sum(counts[c] for _, c in self.kids[n])
        by_level: list[list[int]] = [[] for _ in range(self.levels)]
        for n in nodes:
            by_level[self.level[n]].append(n)
        out = []
        for t, rules in enumerate(self.local):
            if not rules:  # touches nothing: enabled everywhere
                out.append(counts[root])
                continue
            passing: dict = {}
            with self._deep():
                out.append(sum(into[n] * self._passing(n, t, counts, passing) for n in by_level[min(rules)]))
        return out

    def _passing(self, n: int, t: int, counts: dict, memo: dict) -> int:
        """How many paths below node n pass t's guards."""
        level = self.level[n]
        if level > self.bottom[t]:
            return counts[n]
        if n not in memo:
            rule = self.local[t].get(level)
            memo[n] = sum(self._passing(c, t, counts, memo) for v, c in self.kids[n]
                          if rule is None or self.step(rule, v) is not None)
        return memo[n]

    def without_enabled(self, root: int, t: int) -> int:
        """The markings of the set that do not enable t (t's guards are a
        product: a path leaves the set where it passes every one)."""
        rules, bottom, memo = self.local[t], self.bottom[t], {}

        def keep(n: int) -> int:
            level = self.level[n]
            if level > bottom:
                return 0
            found = memo.get(n)
            if found is None:
                rule, children = rules.get(level), {}
                for value, child in self.kids[n]:
                    left = keep(child) if rule is None or self.step(rule, value) is not None else child
                    if left:
                        children[value] = left
                found = memo[n] = self.node(level, children)
            return found
        with self._deep():
            return keep(root) if rules else 0

    def dead(self, root: int) -> int:
        """The markings of the set where nothing is enabled."""
        for t in sorted(range(len(self.local)), key=lambda t: self.bottom[t]):
            root = self.without_enabled(root, t)
            if root == 0:
                break
            self._check()
        return root

    def maxima(self, root: int) -> np.ndarray:
        """The largest value of each place in the set (the set's nodes all lie on paths to the terminal)."""
        out = np.zeros(self.levels, np.int64)
        for n in self.live_nodes(root):
            p = self.order[self.level[n]]
            out[p] = max(out[p], self.kids[n][-1][0])
        return out
