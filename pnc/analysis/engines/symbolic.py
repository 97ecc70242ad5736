"""The symbolic engine: sets of markings as binary decision diagrams (oxidd).

Encoding.  Place p holds an unsigned binary number of `bits[p]` bits
(least significant first); every bit has a current and a next variable,
interleaved, and places follow the net's order (a module's places are
adjacent, which keeps nets made of loosely coupled modules small).  The
widths come from the structural bounds when known; a firing that would
carry out of a field is detected (`overflow`), the field is doubled and the
search starts again, so the encoding never truncates silently.

Transitions.  For t, only the places it touches are in its relation:
En_t(x) (x_p >= pre, x_p < inhibitor weight) and x'_p = x_p + C[t, p] for the
places it changes, a carry-chain adder per place.  The image of a set S is
(exists x_changed. S & R_t)[x' -> x], the pre-image the same backwards.

The reachable set comes from one of two searches (`method_for` picks):

- saturation (`pnc.analysis.engines.saturation`): a multi-valued diagram, one
  level per place, each node closed under its own events before its parent
  is built, then read into this encoding (`_from_diagram`), with every field
  exactly as wide as its place's largest value.  It answers the whole set
  (no early stop), and keeps no records: a witness is searched for by
  chaining towards its target, within the same budget;
- chaining (`_Search`): each transition applied in turn to the whole set,
  with records a witness is rebuilt from, stopping at the first marking of a
  goal (what EF searches use).

On the fixpoint:

- states = |Reach| (exact, Python int: sat_count is arbitrary precision);
- edges = sum over t of |Reach & En_t|;
- deadlocks = Reach & not(any En_t), counted, with witnesses;
- bounds: the largest value of each field in Reach (greedy from the top bit),
  max token sum by a longest-path pass over the diagram;
- liveness: if m0 is reachable from every reachable marking (one backward
  fixpoint) the net is reversible, m0 is a home marking, and t is live iff
  it is enabled somewhere in Reach; otherwise t is live iff Reach implies
  EF En_t (one backward fixpoint per transition), and home markings exist iff
  every marking reaches the one terminal component found from m0.

Priorities (the classical filter) are encoded in chaining's relations
only: saturation's are products of local ones, so a net with priorities is
chained.  pnc ignores priorities by default, and `auto` keeps the explicit
engine where they apply.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from pnc.analysis.engines.base import (
    BoundResult,
    Budget,
    Exploration,
    Meter,
    OutOfWork,
    SearchResult,
    Witness,
    environment_places,
    marking_dict,
)
from pnc.memory import Ceiling
from pnc.model.net import Net

MAX_BITS = 24          # a field wider than this means "too wide to encode" (likely unbounded)
MIN_NODES = 1 << 20    # oxidd allocates its node table up front: start small, grow on demand
BYTES_PER_NODE = 24
CHAINING_SPREAD = 0.35  # method_for: the mean span (a fraction of the places) from which safe nets are chained


class Overflow(Exception):
    def __init__(self, places):
        super().__init__(places)
        self.places = places


class OutOfBudget(Exception):
    def __init__(self, reason: str):
        super().__init__(reason)
        self.reason = reason


#: an image's work is the size of the set it reads, measured at every SAMPLE_IMAGES-th image (counting a
#: diagram's nodes costs about as much as an image that hits oxidd's cache; sets grow smoothly in between)
SAMPLE_IMAGES = 32


class _Limits:
    """One call's budget as it is spent: the work meter (base.Meter: the nodes
    each image reads), the memory ceiling and the caller's wall clock, if any."""

    def __init__(self, budget: Budget):
        self.budget, self.started = budget, time.perf_counter()
        self.meter, self.ceiling = Meter(budget.work), Ceiling(budget.max_memory_mib)
        self._images, self._size = 0, 1

    def read(self, states) -> None:
        """An image reads `states`: its nodes are the work (as last sampled)."""
        if self._images % SAMPLE_IMAGES == 0:
            self._size = max(1, states.node_count())
        self._images += 1
        try:
            self.meter.spend(self._size)
        except OutOfWork:
            raise OutOfBudget("work") from None

    def seconds(self) -> float:
        """Wall time since the call began (reported, never a limit of pnc's own)."""
        return time.perf_counter() - self.started

    def check(self) -> None:
        if self.budget.seconds is not None and time.perf_counter() - self.started > self.budget.seconds:
            raise OutOfBudget("time")
        if self.ceiling.reached():
            raise OutOfBudget("memory")


@dataclass
class _Transition:
    index: int
    enabled: object        # En_t over current variables
    relation: object       # En_t & x' = x + C on the changed places
    cur_changed: object    # cube of the changed places' current variables
    nxt_changed: object    # cube of their next variables
    to_cur: object         # substitution x' -> x on the changed places
    to_nxt: object         # substitution x -> x' on the changed places
    overflow: object       # En_t & some changed field would carry out
    repeats: bool          # t may fire twice in a row (its inputs can hold enough)


class Encoding:
    """The variables of a net's markings in one oxidd manager."""

    def __init__(self, net: Net, bits: np.ndarray, nodes: int, limits: _Limits | None = None):
        import oxidd.bdd as obdd
        from oxidd.util import BooleanOperator

        self.net, self.bits, self.limits = net, np.asarray(bits, np.int64), limits
        self.AND = BooleanOperator.AND
        self.manager = obdd.BDDManager(nodes, max(1 << 16, nodes // 4), 1)
        total = int(self.bits.sum())
        self.manager.add_vars(2 * total)
        self.n_cur = total
        self.cur, self.nxt = [[] for _ in self.bits], [[] for _ in self.bits]
        k = 0
        for p in place_order(net):
            self.cur[p] = [2 * (k + i) for i in range(self.bits[p])]
            self.nxt[p] = [2 * (k + i) + 1 for i in range(self.bits[p])]
            k += int(self.bits[p])
        self.true, self.false = self.manager.true(), self.manager.false()
        self.capacity = (np.int64(1) << self.bits) - 1
        self.structural = [self._enabling(t) for t in range(len(net.transitions))]
        self.transitions = [self._transition(t) for t in range(len(net.transitions))]
        # chaining order: deepest first, by the top-most variable a transition
        # touches (as saturation works bottom-up); measured on the composed
        # humanoid it is 15x faster than the net's order
        touched = (net.pre > 0) | (net.post > 0) | (net.inhibit > 0)
        top = [min((self.cur[p][0] for p in np.flatnonzero(row)), default=2 * total) for row in touched]
        self.order = [self.transitions[t] for t in sorted(range(len(top)), key=lambda t: -top[t])]

    # ---- building blocks --------------------------------------------------
    def var(self, v: int):
        return self.manager.var(v)

    def cube(self, variables):
        out = self.true
        for v in variables:
            out = out & self.var(v)
        return out

    def equals(self, p: int, value: int, primed: bool = False):
        """x_p == value (value within the field)."""
        out = self.true
        for i, v in enumerate(self.nxt[p] if primed else self.cur[p]):
            out = out & (self.var(v) if (value >> i) & 1 else ~self.var(v))
        return out

    def at_least(self, p: int, k: int):
        """x_p >= k, built from the least significant bit up."""
        if k <= 0:
            return self.true
        if k > self.capacity[p]:
            return self.false
        out = self.true
        for i, v in enumerate(self.cur[p]):
            out = (self.var(v) & out) if (k >> i) & 1 else (self.var(v) | out)
        return out

    def adds(self, p: int, c: int):
        """x'_p == x_p + c, with no carry out of the field (c may be negative:
        then x_p == x'_p + |c|)."""
        a, b = (self.cur[p], self.nxt[p]) if c >= 0 else (self.nxt[p], self.cur[p])
        c = abs(c)
        n = len(a)
        # carry[i][carry_in] = the relation on bits i.. given the carry into bit i
        below = {0: self.true, 1: self.false}  # past the top bit: no carry may be left
        for i in reversed(range(n)):
            here = {}
            for carry in (0, 1):
                options = self.false
                for bit in (0, 1):
                    total = bit + ((c >> i) & 1) + carry
                    out_bit, carry_out = total & 1, total >> 1
                    lit_a = self.var(a[i]) if bit else ~self.var(a[i])
                    lit_b = self.var(b[i]) if out_bit else ~self.var(b[i])
                    options = options | (lit_a & lit_b & below[carry_out])
                here[carry] = options
            below = here
        if c >> n:  # the constant itself does not fit: never
            return self.false
        return below[0]

    def _enabling(self, t: int):
        """En_t by tokens and inhibitor arcs alone."""
        net, enabled = self.net, self.true
        for p in np.flatnonzero(net.pre[t]):
            enabled = enabled & self.at_least(int(p), int(net.pre[t, p]))
        for p in np.flatnonzero(net.inhibit[t]):
            enabled = enabled & ~self.at_least(int(p), int(net.inhibit[t, p]))
        return enabled

    def _transition(self, t: int) -> _Transition:
        net = self.net
        enabled, overflow = self.structural[t], self.false
        # the classical priority filter (pnc.model.net.priority_filter): t may
        # fire only where no transition of a higher priority is enabled
        for u in np.flatnonzero(net.priority > net.priority[t]):
            enabled = enabled & ~self.structural[int(u)]
        change = net.post[t] - net.pre[t]
        changed = [int(p) for p in np.flatnonzero(change)]
        relation = enabled
        for p in changed:
            c = int(change[p])
            if c > 0:
                overflow = overflow | self.at_least(p, int(self.capacity[p]) + 1 - c)
            relation = relation & self.adds(p, c)
        cur_vars = [v for p in changed for v in self.cur[p]]
        nxt_vars = [v for p in changed for v in self.nxt[p]]
        to_cur = self.true.make_substitution([(n, self.var(c)) for c, n in zip(cur_vars, nxt_vars)])
        to_nxt = self.true.make_substitution([(c, self.var(n)) for c, n in zip(cur_vars, nxt_vars)])
        repeats = all(self.capacity[p] + net.post[t, p] >= 2 * net.pre[t, p] for p in np.flatnonzero(net.pre[t]))
        return _Transition(t, enabled, relation, self.cube(cur_vars), self.cube(nxt_vars), to_cur, to_nxt,
                           enabled & overflow, bool(repeats))

    # ---- images -------------------------------------------------------------
    def image(self, tr: _Transition, states):
        if self.limits is not None:
            self.limits.read(states)
        return states.apply_exists(self.AND, tr.relation, tr.cur_changed).substitute(tr.to_cur)

    def preimage(self, tr: _Transition, states):
        if self.limits is not None:
            self.limits.read(states)
        return states.substitute(tr.to_nxt).apply_exists(self.AND, tr.relation, tr.nxt_changed)

    def marking(self, states) -> np.ndarray:
        """One marking of a non-empty set (unassigned bits read as 0)."""
        cube = states.pick_cube()
        return np.array([sum(1 << i for i, v in enumerate(vs) if cube[v]) for vs in self.cur], np.int64)

    def state(self, marking) -> object:
        """The one marking as a cube, built from the last variable up: each
        literal then sits above the diagram it is joined to (one new node per
        bit, where joining the places' cubes in place order rebuilt it)."""
        literals = sorted(((v, (int(value) >> i) & 1) for p, value in enumerate(marking)
                           for i, v in enumerate(self.cur[p])), reverse=True)
        out = self.true
        for v, bit in literals:
            out = (self.var(v) if bit else ~self.var(v)) & out
        return out

    def count(self, states) -> int:
        return states.sat_count(2 * self.n_cur) >> self.n_cur

    def field_max(self, states, p: int) -> int:
        value = 0
        for i in reversed(range(len(self.cur[p]))):
            bit = self.var(self.cur[p][i])
            if (states & bit).satisfiable():
                states, value = states & bit, value | (1 << i)
            else:
                states = states & ~bit
        return value

    def max_weighted(self, states, weights: np.ndarray) -> int | None:
        """max over the set of sum(weights[p] * x_p): longest path through the
        diagram (a variable skipped on a path takes its better value)."""
        if not states.satisfiable():
            return None
        gain = np.zeros(2 * self.n_cur + 1, object)
        for p, vs in enumerate(self.cur):
            for i, v in enumerate(vs):
                gain[v] = int(weights[p]) << i
        free = [0] * (2 * self.n_cur + 1)  # best sum of the variables from level l down, all free
        for level in reversed(range(2 * self.n_cur)):
            free[level] = free[level + 1] + max(0, gain[level])
        memo: dict = {}

        def best(f, level: int):
            top = f.node_level()
            top = 2 * self.n_cur if top is None else top
            skipped = free[level] - free[top]
            if top == 2 * self.n_cur:
                return skipped if f.valid() else None
            if f in memo:
                inner = memo[f]
            else:
                high, low = f.cofactors()
                a, b = best(high, top + 1), best(low, top + 1)
                a = None if a is None else a + gain[top]
                inner = max(x for x in (a, b) if x is not None)
                memo[f] = inner
            return skipped + inner

        import sys
        limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(limit, 4 * self.n_cur + 100))
        try:
            return best(states, 0)
        finally:
            sys.setrecursionlimit(limit)


def _span(touched: np.ndarray, position: np.ndarray) -> int:
    """Sum over transitions of the distance between the first and last place they touch."""
    spans = 0
    for row in touched:
        where = position[row]
        if len(where):
            spans += int(where.max() - where.min())
    return spans


def place_order(net: Net, rounds: int = 24) -> list[int]:
    """The places' order in the diagram: the net's own (a model keeps a
    module's places together) unless the FORCE heuristic (Aloul, Markov and
    Sakallah 2003: move each place to the mean centre of the transitions
    touching it, repeatedly) makes the transitions' spans smaller.  Chaining
    and image sizes both grow with the span; PNML files list places in any
    order (the MCC's philosophers list all forks first)."""
    n = len(net.places)
    touched = [np.flatnonzero(row) for row in (net.pre > 0) | (net.post > 0) | (net.inhibit > 0)]
    touched = [row for row in touched if len(row)]
    if n < 3 or not touched:
        return list(range(n))
    best = np.arange(n)
    best_span = _span(touched, best)
    position = best.astype(np.float64)
    for _ in range(rounds):
        centre = np.zeros(n)
        weight = np.zeros(n)
        for row in touched:
            c = position[row].mean()
            centre[row] += c
            weight[row] += 1
        moved = np.where(weight > 0, centre / np.maximum(weight, 1), position)
        order = np.argsort(moved, kind="stable")
        rank = np.empty(n, np.int64)
        rank[order] = np.arange(n)
        span = _span(touched, rank)
        if span < best_span:
            best, best_span = rank.copy(), span
        position = rank.astype(np.float64)
    return [int(p) for p in np.argsort(best, kind="stable")]


# --------------------------------------------------------------------------
# The search


def _initial_bits(net: Net, seed_bounds) -> np.ndarray:
    need = np.maximum(net.m0, 1)
    need = np.maximum(need, net.pre.max(axis=0, initial=0))
    need = np.maximum(need, net.inhibit.max(axis=0, initial=0))
    if seed_bounds is not None:
        need = np.maximum(need, np.asarray(seed_bounds, np.int64))
    return np.maximum(1, np.ceil(np.log2(need.astype(np.float64) + 1)).astype(np.int64))


class _Search:
    """Reachability by chaining: each transition in turn is applied to the
    whole set reached so far, until a full round adds nothing.  (Breadth-first
    frontiers of a product of independent components are not products, and
    their diagrams explode; the reached sets chaining builds stay close to
    products, so they stay small.)  After each transition that added
    markings, the reached set is kept as a record (transition, reached): a
    marking first in record i has a predecessor through record i's
    transition in record i - 1, so a witness is rebuilt backwards."""

    def __init__(self, enc: Encoding, limits: _Limits, progress):
        self.enc, self.limits, self.progress = enc, limits, progress
        self.records: list[tuple[int, object]] = []
        self.rounds = 0

    @property
    def note(self) -> str:
        return f"{self.rounds} chaining rounds, {self.enc.n_cur} state variables"

    def run(self, goal=None):
        """The fixpoint, or the first markings meeting `goal` (returns
        (reached, hit)).  Raises Overflow / OutOfBudget."""
        enc = self.enc
        init = enc.state(enc.net.m0)
        reached = init
        self.records = [(-1, init)]
        if goal is not None and (init & goal).satisfiable():
            return reached, init & goal
        # a transition needs applying again only after the set grew since its last turn
        seen = {tr.index: enc.false for tr in enc.transitions}
        changed = True
        while changed:
            changed = False
            self.rounds += 1
            for tr in enc.order:
                if seen[tr.index] == reached:
                    continue
                seen[tr.index] = reached
                if (reached & tr.overflow).satisfiable():
                    raise Overflow(self._overflowing(tr, reached))
                grown = reached | enc.image(tr, reached)
                if grown == reached:
                    continue
                changed = True
                while True:  # fire t to its own fixpoint: a feeder fills its place in one turn
                    self.records.append((tr.index, grown))
                    if goal is not None:
                        hit = grown & ~reached & goal
                        if hit.satisfiable():
                            return grown, hit
                    reached = grown
                    if not tr.repeats:
                        break
                    self.limits.check()  # a place of a million tokens is a million turns
                    if (reached & tr.overflow).satisfiable():
                        raise Overflow(self._overflowing(tr, reached))
                    grown = reached | enc.image(tr, reached)
                    if grown == reached:
                        break
                seen[tr.index] = reached
                self.limits.check()  # after each transition: a round of a wide net can be long
            if self.progress is not None:
                self.progress(dict(engine="symbolic", phase="explore", level=self.rounds,
                                   states=None, frontier=None, max_states=None))
        return reached, None

    def _overflowing(self, tr: _Transition, frontier) -> list[int]:
        enc, net = self.enc, self.enc.net
        change = net.post[tr.index] - net.pre[tr.index]
        return [int(p) for p in np.flatnonzero(change > 0)
                if (frontier & tr.enabled & enc.at_least(int(p), int(enc.capacity[p]) + 1 - int(change[p])))
                .satisfiable()]

    def _first_record(self, states, below: int) -> int:
        """The first record (of the first `below`) meeting `states`: the
        records grow, so a binary search."""
        low, high = 0, below - 1
        while low < high:
            middle = (low + high) // 2
            if (self.records[middle][1] & states).satisfiable():
                high = middle
            else:
                low = middle + 1
        return low

    def trace_to(self, target) -> list[int]:
        """A firing sequence from m0 to some marking of `target`."""
        enc = self.enc
        at = self._first_record(target, len(self.records))
        state = enc.state(enc.marking(self.records[at][1] & target))
        steps = []
        while at > 0:
            t = self.records[at][0]
            before = enc.preimage(enc.transitions[t], state) & self.records[at - 1][1]
            at = self._first_record(before, at)
            steps.append(t)
            state = enc.state(enc.marking(self.records[at][1] & before))
        return steps[::-1]


def _witness(net: Net, steps: list[int]) -> Witness:
    marking = net.m0.copy()
    for t in steps:
        marking = net.fire(marking, t)
    return Witness(tuple(net.transitions[t] for t in steps), marking_dict(net, marking))


class _Saturated:
    """The reachable set saturation built (`pnc.analysis.engines.saturation`),
    as `finish` reads a search: the diagram itself, and its encoding, the
    set's BDD and witnesses on demand (a chaining search towards the target
    keeps the records a trace is rebuilt from; saturation itself keeps none)."""

    def __init__(self, net: Net, bits: np.ndarray, nodes: int, limits: _Limits, diagram, root: int):
        self.net, self.bits, self.nodes, self.diagram, self.root = net, bits, nodes, diagram, root
        self.note = f"saturation ({len(diagram.kids)} MDD nodes), {int(bits.sum())} state variables"
        self.last: _Search | None = None
        self._enc = self._reached = None
        self.limits = limits  # the witnesses' searches are within the same budget

    @property
    def enc(self) -> Encoding:
        if self._enc is None:
            self._enc = Encoding(self.net, self.bits, self.nodes, self.limits)
        return self._enc

    def bdd(self, node: int):
        """A set of the diagram (a node of it) in the encoding."""
        return _from_diagram(self.enc, self.diagram, node)

    @property
    def reached(self):
        if self._reached is None:
            self._reached = self.bdd(self.root)
        return self._reached

    def trace_to(self, target) -> list[int]:
        """A firing sequence to some marking of `target`; the last search's
        records serve again when they already reach the target.  Raises
        OutOfBudget when the budget is spent."""
        if self.last is None or not (self.last.records[-1][1] & target).satisfiable():
            self.last = _Search(self.enc, self.limits, None)
            self.last.run(target)
        return self.last.trace_to(target)


def saturates(net: Net) -> bool:
    """Whether saturation applies: its relations are products of local ones,
    which the classical priority filter is not."""
    return not net.priority.any()


def method_for(net: Net) -> str:
    """How the whole reachable set is built: saturation where it applies,
    except where no place starts with more than one token and transitions
    span on average CHAINING_SPREAD of the places or more: there chaining
    wins (measured with bench/saturation.py over the 43 nets of
    tests/data/mcc, the 11 of its large/ and the 12 held-out ones: Dekker-PT-020,
    mean span 0.40, chaining 3.3 s and saturation over 60; PhilosophersDyn-PT-10,
    0.41, saturation over 60; the others of that kind above 0.35 have at most
    6,144 markings, and those of that kind left to saturation span at most
    0.34, SimpleLoadBal-PT-02)."""
    if not saturates(net):
        return "chaining"
    starts_safe = int(net.m0.max(initial=0)) <= 1
    return "chaining" if starts_safe and mean_span(net) >= CHAINING_SPREAD else "saturation"


def mean_span(net: Net) -> float:
    """The mean over transitions of the places between the first and the last
    one each touches (in the diagram's order), as a fraction of all places."""
    order = place_order(net)
    level = np.empty(len(order), np.int64)
    level[order] = np.arange(len(order))
    touched = [level[np.flatnonzero(row)] for row in (net.pre > 0) | (net.post > 0) | (net.inhibit > 0)]
    spans = [int(where.max() - where.min()) + 1 for where in touched if len(where)]
    return float(np.mean(spans)) / len(order) if spans else 0.0


def _saturate(net: Net, limits: _Limits):
    """(diagram, root): the reachable set by saturation (raises OutOfBudget)."""
    from pnc.analysis.engines import saturation

    budget = limits.budget
    diagram = saturation.Diagram(net, place_order(net), budget.seconds, budget.max_memory_mib, limits.started,
                                 limits.meter)
    try:
        return diagram, diagram.reachable(net.m0)
    except saturation.Stopped as stop:
        raise OutOfBudget(stop.reason) from None
    except saturation.Unbounded:
        raise OutOfBudget("unbounded") from None


def _from_diagram(enc: Encoding, diagram, root: int):
    """The BDD of an MDD: each node's arcs split on its place's bits, the
    least significant first (the encoding's order), shared per node."""
    done = {0: enc.false, 1: enc.true}

    def split(entries, variables, i: int):
        if not entries:
            return enc.false
        if i == len(variables):
            return entries[0][1]
        high = [e for e in entries if (e[0] >> i) & 1]
        low = [e for e in entries if not (e[0] >> i) & 1]
        return enc.var(variables[i]).ite(split(high, variables, i + 1), split(low, variables, i + 1))

    for node in reversed(diagram.live_nodes(root)):
        variables = enc.cur[diagram.order[diagram.level[node]]]
        done[node] = split([(value, done[child]) for value, child in diagram.kids[node]], variables, 0)
    return done[root]


def _run(net: Net, limits: _Limits, seed_bounds, progress, finish, goal_of=None, method: str = "chaining",
         lazy: bool = False):
    """finish(search, reached, hit) on a wide enough encoding, or raises OutOfBudget.
    `method`: "chaining" (the search below, which stops at the first marking
    meeting the goal) or "saturation" (the whole reachable set, no goal;
    `lazy`: finish gets None for `reached` and asks the search for what it needs).
    The node table starts small (oxidd allocates it up front) and grows 8x
    whenever it fills, up to the memory budget."""
    budget = limits.budget
    bits = _initial_bits(net, seed_bounds)
    nodes, most = MIN_NODES, max(MIN_NODES, (budget.max_memory_mib << 20) // BYTES_PER_NODE)
    if method == "saturation":  # the encoding exactly as wide as the largest values (and the arcs' weights)
        diagram, root = _saturate(net, limits)
        bits = np.maximum(bits, _initial_bits(net, diagram.maxima(root)))
        # room for the set's BDD from the start (each MDD arc splits on its place's bits)
        arcs = diagram.arcs(root) * int(bits.max(initial=0))
        while nodes < min(most, 4 * arcs):
            nodes *= 8
    while True:
        try:
            if method == "saturation":  # (the encoding is built when first used, inside this loop)
                saturated = _Saturated(net, bits, nodes, limits, diagram, root)
                return finish(saturated, None if lazy else saturated.reached, None)
            enc = Encoding(net, bits, nodes, limits)
            search = _Search(enc, limits, progress)
            reached, hit = search.run(None if goal_of is None else goal_of(enc))
            return finish(search, reached, hit)
        except Overflow as wide:
            bits = bits.copy()  # (saturation's widths are exact: only chaining overflows)
            bits[wide.places] *= 2
            if bits.max() > MAX_BITS:
                raise OutOfBudget("unbounded") from None
        except Exception as problem:  # oxidd's DDMemoryError
            if type(problem).__name__ != "DDMemoryError" and not isinstance(problem, MemoryError):
                raise
            grown = min(most, nodes * 8)
            if nodes >= most or Ceiling(budget.max_memory_mib).would_pass(grown * BYTES_PER_NODE):
                raise OutOfBudget("memory") from None
            nodes = grown


def explore(net: Net, budget: Budget, *, liveness: bool = True, max_deadlocks: int = 10, progress=None,
            seed_bounds=None, environment=frozenset(), method: str | None = None) -> Exploration:
    """The reachable set's facts; `method` "chaining", "saturation" or None (`method_for`)."""
    limits = _Limits(budget)

    def finish(search: _Search, reached, _hit) -> Exploration:
        if isinstance(search, _Saturated):
            return _saturated_facts(search, limits, liveness, max_deadlocks, environment)
        enc = search.enc
        any_enabled = enc.false
        edges = 0
        for tr in enc.transitions:
            here = reached & tr.enabled
            edges += enc.count(here)
            any_enabled = any_enabled | here
        dead = reached & ~any_enabled
        n_dead = enc.count(dead)
        bounds = {name: enc.field_max(reached, p) for p, name in enumerate(net.places)}
        facts = dict(states=enc.count(reached), edges=edges, bounds=bounds,
                     max_token_sum=enc.max_weighted(reached, np.ones(len(net.places), np.int64)),
                     deadlock_free=n_dead == 0, n_deadlocks=n_dead,
                     dead_transitions=tuple(net.transitions[tr.index] for tr in enc.transitions
                                            if not (reached & tr.enabled).satisfiable()))
        facts.update(_by_bdd(search, reached, lambda: dead, n_dead, limits, liveness, max_deadlocks, environment))
        return Exploration("symbolic", None, True, None, facts["states"], seconds=limits.seconds(),
                           work=limits.meter.spent, notes=(search.note,), **facts)

    try:
        return _run(net, limits, seed_bounds, progress, finish, method=method or method_for(net), lazy=True)
    except OutOfBudget as out:
        return Exploration("symbolic", None, False, out.reason, 0, seconds=limits.seconds(), work=limits.meter.spent)


def _saturated_facts(search: _Saturated, limits: _Limits, liveness: bool, max_deadlocks: int,
                     environment) -> Exploration:
    """Counts, bounds and deadlocks read off the diagram itself; the encoding
    is built only for what needs it (witnesses, liveness, quiescence)."""
    from pnc.analysis.engines.saturation import Stopped

    diagram, root, net = search.diagram, search.root, search.net
    enabled = diagram.enabled_counts(root)
    try:
        dead = diagram.dead(root)
    except Stopped as stop:
        raise OutOfBudget(stop.reason) from None
    n_dead = diagram.count(dead)
    maxima = diagram.maxima(root)
    facts = dict(states=diagram.count(root), edges=sum(enabled),
                 bounds={name: int(maxima[p]) for p, name in enumerate(net.places)},
                 max_token_sum=diagram.max_sum(root), deadlock_free=n_dead == 0, n_deadlocks=n_dead,
                 dead_transitions=tuple(net.transitions[t] for t, n in enumerate(enabled) if not n))
    if liveness or environment or (n_dead and max_deadlocks):
        facts.update(_by_bdd(search, search.reached, lambda: search.bdd(dead), n_dead, limits, liveness,
                             max_deadlocks, environment))
    return Exploration("symbolic", None, True, None, facts["states"], seconds=limits.seconds(),
                       work=limits.meter.spent, notes=(search.note,), **facts)


def _by_bdd(search, reached, dead_set, n_dead: int, limits: _Limits, liveness: bool,
            max_deadlocks: int, environment) -> dict:
    """The facts read from the set's BDD: deadlock witnesses, liveness, quiescence."""
    enc, net, facts = search.enc, search.enc.net, {}
    deadlocks = []
    dead = dead_set() if n_dead else enc.false
    remaining = dead
    # (saturation keeps no records: its witnesses are searched for, within the budget; where that runs
    # out, the exploration stops like any other, so a deadlock is never reported without its witness)
    while len(deadlocks) < min(max_deadlocks, n_dead):
        one = enc.state(enc.marking(remaining))
        deadlocks.append(_witness(net, search.trace_to(one)))
        remaining = remaining & ~one
    facts["deadlocks"] = tuple(deadlocks)
    if liveness:
        facts.update(_liveness(enc, reached, limits, dead, n_dead))
    if environment:
        env, fed = environment_places(net, environment)
        quiet = reached
        for tr in enc.transitions:
            if not env[tr.index]:
                quiet = quiet & ~tr.enabled
        for p in np.flatnonzero(fed):
            quiet = quiet & enc.equals(int(p), 0)
        facts["quiescent"] = enc.count(quiet)
        if facts["quiescent"]:  # m0 when it is one (no search: the empty trace), else one found by search
            init = enc.state(net.m0)
            target = init if (quiet & init).satisfiable() else enc.state(enc.marking(quiet))
            facts["quiescent_witness"] = _witness(net, search.trace_to(target))
    return facts


def _chain(enc: Encoding, reached, start, step, limits: _Limits):
    """The closure of `start` inside `reached` under `step(transition, set)`
    (image or pre-image), by chaining with local fixpoints, like the search."""
    seen = start & reached
    changed = True
    while changed:
        changed = False
        for tr in enc.order:
            while True:
                grown = seen | (step(tr, seen) & reached)
                if grown == seen:
                    break
                seen, changed = grown, True
                if not tr.repeats:
                    break
        limits.check()
    return seen


def _backward(enc: Encoding, reached, target, limits: _Limits):
    """The markings of `reached` from which some marking of `target` is reachable."""
    return _chain(enc, reached, target, enc.preimage, limits)


def _forward(enc: Encoding, reached, source, limits: _Limits):
    return _chain(enc, reached, source, enc.image, limits)


def _liveness(enc: Encoding, reached, limits: _Limits, dead=None, n_dead: int = 0) -> dict:
    try:
        init = enc.state(enc.net.m0)
        if n_dead:  # a dead marking is a terminal component where nothing fires: nothing is live
            if n_dead > 1:  # two terminal components: no home marking, not reversible
                return dict(reversible=False, home_marking=False, live_transitions=())
            home = _backward(enc, reached, dead, limits) == reached
            return dict(reversible=home and enc.count(reached) == 1, home_marking=home, live_transitions=())
        home = _backward(enc, reached, init, limits)
        if home == reached:  # reversible: one terminal component, everything
            live = [tr for tr in enc.transitions if (reached & tr.enabled).satisfiable()]
            return dict(reversible=True, home_marking=True,
                        live_transitions=tuple(enc.net.transitions[tr.index] for tr in live))
        # a terminal component below m0: walk down until forward(s) is inside backward(s)
        # (from m0 itself they are the whole reachable set and `home`)
        forward, back = reached, home
        while True:
            outside = forward & ~back
            if not outside.satisfiable():
                break
            state = enc.state(enc.marking(outside))
            forward = _forward(enc, reached, state, limits)
            back = _backward(enc, reached, state, limits)
        unique = _backward(enc, reached, forward, limits) == reached
        # A live transition can fire again from every marking, so it is enabled somewhere in this terminal
        # component (`forward`); when the component is the only one (a home marking), every marking reaches
        # it and that is enough: no backward search per transition.
        candidates = [tr for tr in enc.transitions if (forward & tr.enabled).satisfiable()]
        live = candidates if unique else \
            [tr for tr in candidates if _backward(enc, reached, reached & tr.enabled, limits) == reached]
        return dict(reversible=False, home_marking=unique,
                    live_transitions=tuple(enc.net.transitions[tr.index] for tr in live))
    except OutOfBudget:
        return {}


# --------------------------------------------------------------------------
# Predicates


class Atoms:
    """What a predicate's `symbolic(atoms)` builds its set from."""

    OPS = ("<", "<=", "==", "!=", ">=", ">")
    MAX_PARTIAL_SUMS = 200_000

    def __init__(self, enc: Encoding):
        self.enc = enc
        self.true, self.false = enc.true, enc.false
        self._place = {p: i for i, p in enumerate(enc.net.places)}
        self._transition = {t: i for i, t in enumerate(enc.net.transitions)}

    def fireable(self, transition: str):
        return self.enc.transitions[self._transition[transition]].enabled

    def linear(self, coefficients: dict[str, int], op: str, constant: int):
        """sum(coef * M(p)) op constant."""
        if op not in self.OPS:
            raise ValueError(f"unknown comparison {op!r}")
        terms = sorted(((self._place[p], int(c)) for p, c in coefficients.items() if c), key=lambda x: x[0])
        test = {"<": lambda s: s < constant, "<=": lambda s: s <= constant, "==": lambda s: s == constant,
                "!=": lambda s: s != constant, ">=": lambda s: s >= constant, ">": lambda s: s > constant}[op]
        enc = self.enc
        if len(terms) == 1 and terms[0][1] == 1 and op in (">=", ">", "<", "<="):
            p = terms[0][0]
            at_least = {">=": constant, ">": constant + 1, "<": constant, "<=": constant + 1}[op]
            out = enc.at_least(p, at_least)
            return out if op in (">=", ">") else ~out
        memo: dict = {}
        work = [0]

        def build(i: int, partial: int):
            if i == len(terms):
                return enc.true if test(partial) else enc.false
            key = (i, partial)
            if key not in memo:
                work[0] += 1
                if work[0] > self.MAX_PARTIAL_SUMS:
                    raise OutOfBudget("predicate too large to encode")
                p, c = terms[i]
                out = enc.false
                for value in range(int(enc.capacity[p]) + 1):
                    out = out | (enc.equals(p, value) & build(i + 1, partial + c * value))
                memo[key] = out
            return memo[key]
        return build(0, 0)


def search(net: Net, predicate, budget: Budget, *, progress=None) -> SearchResult:
    limits = _Limits(budget)

    def finish(found: _Search, reached, hit) -> SearchResult:
        seconds = limits.seconds()
        if hit is None:
            return SearchResult(False, None, "symbolic", None, found.enc.count(reached), True, None, seconds)
        return SearchResult(True, _witness(net, found.trace_to(hit)), "symbolic", None, found.enc.count(reached),
                            False, "found", seconds)

    try:
        return _run(net, limits, None, progress, finish, lambda enc: predicate.symbolic(Atoms(enc)))
    except OutOfBudget as out:
        return SearchResult(None, None, "symbolic", None, 0, False, out.reason, limits.seconds())


def upper_bound(net: Net, weights: dict[str, int], budget: Budget) -> BoundResult:
    w = np.zeros(len(net.places), np.int64)
    for place, weight in weights.items():
        w[net.index_of_place(place)] = weight

    def finish(found: _Search, reached, _hit) -> BoundResult:
        return BoundResult(found.enc.max_weighted(reached, w), True, "symbolic", None, found.enc.count(reached))

    try:
        return _run(net, _Limits(budget), None, None, finish, method=method_for(net))
    except OutOfBudget:
        return BoundResult(None, False, "symbolic")


def search_all(net: Net, predicates, budget: Budget, *, progress=None) -> list[SearchResult]:
    """EF p for many predicates over one reachable set (one fixpoint for all):
    a predicate whose symbolic form cannot be built is answered None."""
    return answer_all(net, predicates, (), budget, progress=progress)[0]


def answer_all(net: Net, predicates, weights, budget: Budget, *,
               progress=None) -> tuple[list[SearchResult], list[BoundResult]]:
    """search_all's answers for `predicates`, and upper_bound's for each of
    `weights` ({place: weight}), over one reachable set."""
    limits = _Limits(budget)
    vectors = []
    for weight in weights:
        w = np.zeros(len(net.places), np.int64)
        for place, c in weight.items():
            w[net.index_of_place(place)] = c
        vectors.append(w)

    def finish(found: _Search, reached, _hit):
        atoms, answers = Atoms(found.enc), []
        explored = found.enc.count(reached)
        for predicate in predicates:
            try:
                hit = reached & predicate.symbolic(atoms)
            except OutOfBudget as out:
                answers.append(SearchResult(None, None, "symbolic", None, explored, False, out.reason))
                continue
            seconds = limits.seconds()
            if not hit.satisfiable():
                answers.append(SearchResult(False, None, "symbolic", None, explored, True, None, seconds))
                continue
            try:
                trace = found.trace_to(hit)
            except OutOfBudget as out:  # true, but no witness in time: unknown (a verdict comes with its witness)
                answers.append(SearchResult(None, None, "symbolic", None, explored, False, f"witness: {out.reason}"))
                continue
            answers.append(SearchResult(True, _witness(net, trace), "symbolic", None, explored, True, "found",
                                        seconds))
        maxima = [BoundResult(found.enc.max_weighted(reached, w), True, "symbolic", None, explored) for w in vectors]
        return answers, maxima

    try:
        return _run(net, limits, None, progress, finish, method=method_for(net))
    except OutOfBudget as out:
        return ([SearchResult(None, None, "symbolic", None, 0, False, out.reason) for _ in predicates],
                [BoundResult(None, False, "symbolic") for _ in vectors])
