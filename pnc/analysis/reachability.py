"""Explicit-state exploration of a flat net: the reachability graph.

States are *packed* markings: each place gets a bit field wide enough for the
largest count seen (or proven) so far, fields are laid into 64-bit words, and a
state is a row of W words.  Packing is linear, so firing `t` adds one constant
row `delta[t]` to the packed key (two's complement, modulo 2**64), which is
exact as long as no field leaves its width: the enabling rule keeps fields
non-negative and an explicit "would overflow" test (same shape as an
inhibitor test) widens the fields and repacks before that can happen.

The search is breadth first, in a compiled kernel (pnc.analysis.kernel,
numba): the stored keys are the BFS queue, each state is unpacked once, its
enabled transitions are found sparsely (only those indexed under a marked
input place are tested; priorities keep the highest present, as
`pnc.model.net.priority_filter`), and the successors of a chunk of states are
probed into an open-addressing table partitioned by hash, so the table is
walked region by region.  Each new state records its BFS parent and the
transition that reached it, so shortest witness traces come for free; the
successor ids of every firing are kept as a CSR graph for the liveness
analysis.  Python drives the kernel between calls: growing arrays, widening
fields, the search for pumping loops (unboundedness), budgets, progress, and
the `goal`/`observer` hooks, which see the markings unpacked in batches
(`enabling_matrix`, a numpy equivalent of `pnc.model.net.enabled_batch`,
gives them the fireable pairs).  Nothing here creates a Python object per
state.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

from pnc.memory import Ceiling
from pnc.model.arcs import ArcKind
from pnc.model.net import Net, csr_of, priority_filter
from pnc.analysis import jit, kernel
from pnc.analysis.progress import progress_for
from pnc.analysis.statestore import StateStore


# --------------------------------------------------------------------------
# The enabling rule, sparse and vectorised (equal to pnc.model.net.enabled_batch)


@dataclass(frozen=True, eq=False)
class _Threshold:
    """`any`/`all` over per-arc tests `marking[place] >= weight`, grouped by transition."""

    transitions: np.ndarray  # transitions having at least one arc, ascending
    starts: np.ndarray       # first arc of each of them
    places: np.ndarray
    weights: np.ndarray      # (arcs, 1), >= 0
    n_places: int            # of the net: every place a marking may mark, read by an arc or not
    _cast: dict = field(default_factory=dict)

    @staticmethod
    def of(matrix: np.ndarray) -> "_Threshold":
        t, p = np.nonzero(matrix)  # row-major: sorted by transition
        return _Threshold.of_arcs(t, p, matrix[t, p], matrix.shape[1])

    @staticmethod
    def of_arcs(t: np.ndarray, p: np.ndarray, w: np.ndarray, n_places: int) -> "_Threshold":
        transitions, starts = np.unique(t, return_index=True)
        return _Threshold(transitions, starts, p, np.maximum(w, 0).astype(np.int64)[:, None], n_places)

    def groups(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Transitions with the same number k of arcs, as (rows, (n_k, k) places,
        (n_k, k) weights): evaluated with k vector operations per group."""
        if "groups" not in self._cast:
            counts = np.diff(np.append(self.starts, len(self.places)))
            found = []
            for k in sorted(set(counts.tolist())):  # np.unique(counts) would import numpy.ma (~12 ms CPU)
                rows = np.flatnonzero(counts == k)
                arc = self.starts[rows][:, None] + np.arange(k)[None, :]
                found.append((rows, self.places[arc], self.weights[arc, 0]))
            self._cast["groups"] = found
        return self._cast["groups"]

    def reduce(self, marking_t: np.ndarray, ufunc) -> np.ndarray:
        """(P, n) markings -> (len(transitions), n) bool: `ufunc` (logical_and
        or logical_or) over the tests of each transition's arcs.  The markings'
        dtype must hold every weight (callers pick it so)."""
        if self.two_stage_applies(ufunc):
            return self._all_two_stage(marking_t)
        out = np.empty((len(self.transitions), marking_t.shape[1]), bool)
        for rows, places, weights in self.groups():
            weights = weights.astype(marking_t.dtype)
            acc = marking_t[places[:, 0]] >= weights[:, 0, None]
            for j in range(1, places.shape[1]):
                ufunc(acc, marking_t[places[:, j]] >= weights[:, j, None], out=acc)
            out[rows] = acc
        return out


    def two_stage_applies(self, ufunc=np.logical_and) -> bool:
        return ufunc is np.logical_and and len(self.transitions) >= 64 and len(self.places) > 2 * len(self.transitions)

    def all_pairs(self, marking_t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The (row into `transitions`, state) pairs where every arc's test
        holds, without a dense (T, n) matrix: a transition can only be
        enabled where its rarest input place is marked, so candidates come
        from the marked (place, state) pairs through an index of transitions
        by that place; only the candidates have all their arcs tested."""
        by_place_start, by_place_count, by_place_rows, arc_places, arc_weights = self._stages()
        places, states = np.nonzero(marking_t)
        counts = by_place_count[places]
        total = int(counts.sum())
        if total == 0:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        offsets = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        rows = by_place_rows[np.repeat(by_place_start[places], counts) + offsets]
        states = np.repeat(states, counts)
        for j in range(arc_places.shape[1]):  # rarest place first: candidates drop out early
            ok = marking_t[arc_places[rows, j], states] >= arc_weights[rows, j].astype(marking_t.dtype)
            rows, states = rows[ok], states[ok]
        return rows, states

    def _all_two_stage(self, marking_t: np.ndarray) -> np.ndarray:
        """`all` for nets with many transitions, through `all_pairs`."""
        rows, states = self.all_pairs(marking_t)
        out = np.zeros((len(self.transitions), marking_t.shape[1]), bool)
        out[rows, states] = True
        return out

    def _stages(self):
        """Index of transitions (rows) by their rarest input place (the one
        fewest transitions read, so it is marked least often), and every
        transition's arcs padded with always-true tests (weight 0).  The index
        spans all the net's places, not only those read: `all_pairs` looks up
        every marked place, and a place no transition reads may be marked."""
        if "stages" not in self._cast:
            n_places = self.n_places
            popularity = np.bincount(self.places, minlength=n_places)
            counts = np.diff(np.append(self.starts, len(self.places)))
            width = int(counts.max())
            first = np.zeros(len(counts), np.int64)
            arc_p, arc_w = np.zeros((len(counts), width), np.int64), np.zeros((len(counts), width), np.int64)
            for i, (start, k) in enumerate(zip(self.starts, counts)):
                arcs = sorted(range(start, start + k), key=lambda a: popularity[self.places[a]])
                first[i] = self.places[arcs[0]]
                arc_p[i, :k] = self.places[arcs]
                arc_w[i, :k] = self.weights[arcs, 0]
            rows = np.argsort(first, kind="stable")
            count = np.bincount(first, minlength=n_places)
            start = np.cumsum(count) - count
            self._cast["stages"] = (start, count, rows, arc_p, arc_w)
        return self._cast["stages"]


@dataclass(frozen=True, eq=False)
class EnablingRule:
    net: Net
    inputs: _Threshold
    inhibitors: _Threshold

    @staticmethod
    def of(net: Net) -> "EnablingRule":
        return EnablingRule(net, _Threshold.of(net.pre), _Threshold.of(net.inhibit))

    def enabled_t(self, marking_t: np.ndarray) -> np.ndarray:
        """(P, n) markings -> (T, n) bool, the rule of pnc.model.net.enabled_batch."""
        n = marking_t.shape[1]
        enabled = np.ones((len(self.net.transitions), n), dtype=bool)
        if len(self.inputs.places):
            enabled[self.inputs.transitions] = self.inputs.reduce(marking_t, np.logical_and)
        if len(self.inhibitors.places):
            enabled[self.inhibitors.transitions] &= ~self.inhibitors.reduce(marking_t, np.logical_or)
        return enabled


    def enabled_pairs(self, marking_t: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """(state, transition) pairs of the enabled firings in row-major order
        (as `np.nonzero` of the dense matrix), computed sparsely for wide nets
        (many transitions, every one with an input arc, no inhibitor arcs);
        None where the dense form is the one that applies."""
        inputs = self.inputs
        if len(self.inhibitors.places) or len(inputs.transitions) != len(self.net.transitions) \
                or not inputs.two_stage_applies():
            return None
        rows, states = inputs.all_pairs(marking_t)
        ts = inputs.transitions[rows]
        order = np.lexsort((ts, states))
        return states[order], ts[order]


def enabling_matrix(net: Net, markings: np.ndarray) -> np.ndarray:
    """(N, P) -> (N, T) bool; the same answer as `enabled_batch`, in O(N * arcs)."""
    return EnablingRule.of(net).enabled_t(np.ascontiguousarray(np.asarray(markings).T)).T


# --------------------------------------------------------------------------
# Packed markings


@dataclass(frozen=True, eq=False)
class Layout:
    """Bit fields: place p lives in word `word[p]` at bit `shift[p]`, `bits[p]` wide."""

    bits: np.ndarray
    word: np.ndarray
    shift: np.ndarray
    n_words: int
    one_bit_columns: np.ndarray | None = None  # bit positions when every field is 1 bit wide

    @staticmethod
    def for_bits(bits: np.ndarray) -> "Layout":
        """Fields at least `bits` wide, in as few words as they fit in; the
        bits a word has left over widen its fields (in turn, narrowest
        first), so a growing count seldom needs a repack of every state."""
        bits = np.asarray(bits, np.int64).copy()
        word, shift = np.zeros(len(bits), np.int64), np.zeros(len(bits), np.int64)
        current, offset, members = 0, 0, [[]]
        for p, b in enumerate(bits):
            if offset + b > 63:  # bit 63 stays 0: no key is all ones
                current, offset = current + 1, 0
                members.append([])
            word[p] = current
            members[current].append(p)
            offset += int(b)
        for places in members:
            spare = 63 - int(bits[places].sum())
            while spare > 0 and places:
                for p in sorted(places, key=lambda p: bits[p]):
                    if spare == 0 or bits[p] >= 62:
                        break
                    bits[p] += 1
                    spare -= 1
                if all(bits[p] >= 62 for p in places):
                    break
        for places in members:
            offset = 0
            for p in places:
                shift[p] = offset
                offset += int(bits[p])
        one_bit = (64 * word + shift) if (bits == 1).all() and sys.byteorder == "little" else None
        return Layout(bits, word, shift, current + 1, one_bit)

    @property
    def capacity(self) -> np.ndarray:
        """The largest count each field can hold."""
        return (np.int64(1) << self.bits) - 1

    def unpack_t(self, keys: np.ndarray, dtype) -> np.ndarray:
        """(n, W) keys -> (P, n) markings (transposed: one row per place)."""
        if self.one_bit_columns is not None:  # safe so far: every field is one bit
            bits = np.unpackbits(keys.view(np.uint8), axis=1, bitorder="little")
            return np.ascontiguousarray(bits[:, self.one_bit_columns].T).astype(dtype, copy=False)
        fields = keys.T[self.word] >> self.shift.astype(np.uint64)[:, None]
        return (fields & self.capacity.astype(np.uint64)[:, None]).astype(dtype)

    def pack(self, markings: np.ndarray) -> np.ndarray:
        """(n, P) markings -> (n, W) keys."""
        keys = np.zeros((markings.shape[0], self.n_words), np.uint64)
        shifted = markings.astype(np.uint64) << self.shift.astype(np.uint64)[None, :]
        for w in range(self.n_words):
            keys[:, w] = np.bitwise_or.reduce(shifted[:, self.word == w], axis=1)
        return keys

    def deltas(self, incidence: np.ndarray) -> np.ndarray:
        """(T, P) change -> (T, W) uint64 rows to add to a key (mod 2**64)."""
        out = np.zeros((incidence.shape[0], self.n_words), np.uint64)
        for w in range(self.n_words):
            columns = self.word == w
            for t in range(incidence.shape[0]):
                total = sum(int(c) << int(s) for c, s in zip(incidence[t, columns], self.shift[columns]) if c)
                out[t, w] = total % (1 << 64)
        return out


def bits_for(values: np.ndarray) -> np.ndarray:
    return np.maximum(1, np.ceil(np.log2(np.asarray(values, np.float64) + 1)).astype(np.int64))


def _dtype_for(max_value: int):
    for dtype in (np.uint8, np.uint16, np.uint32):
        if max_value <= np.iinfo(dtype).max:
            return dtype
    return np.int64


# --------------------------------------------------------------------------
# The result


@dataclass(frozen=True, eq=False)
class StateSpace:
    """What an exploration found.  When `complete` is False the counts are
    lower bounds and `stop_reason` says why it stopped."""

    net: Net
    complete: bool
    stop_reason: str | None  # None | "max-states" | "memory" | "time" | "unbounded" | "found" | "decided" | INTERPRETED
    n_states: int
    n_edges: int
    layout: Layout
    keys: np.ndarray          # (n_states, W) packed markings, in BFS order
    parent: np.ndarray        # (n_states,) BFS parent id, -1 for m0
    via: np.ndarray           # (n_states,) transition from the parent, -1 for m0
    depth_starts: np.ndarray  # first state id of each BFS level
    place_max: np.ndarray     # (P,) most tokens seen in each place
    max_token_sum: int
    dead_states: np.ndarray   # ids of explored states where nothing is fireable
    fired: np.ndarray         # (T,) bool: fired from some explored state
    indptr: np.ndarray | None = None   # CSR successors (None if not recorded)
    successors: np.ndarray | None = None
    covering: tuple[int, int] | None = None  # (ancestor, state) that strictly covers it
    seconds: float = 0.0
    extra: dict = field(default_factory=dict)

    def markings(self, ids) -> np.ndarray:
        ids = np.atleast_1d(np.asarray(ids, np.int64))
        return self.layout.unpack_t(self.keys[ids], np.int64).T

    def marking(self, state: int) -> np.ndarray:
        return self.markings([state])[0]

    def path(self, state: int) -> list[int]:
        """Transition ids of the shortest firing sequence from m0 to `state`."""
        steps = []
        while self.parent[state] >= 0:
            steps.append(int(self.via[state]))
            state = int(self.parent[state])
        return steps[::-1]

    def path_between(self, ancestor: int, state: int) -> list[int]:
        steps = []
        while state != ancestor:
            steps.append(int(self.via[state]))
            state = int(self.parent[state])
        return steps[::-1]

    def bytes_per_state(self) -> float:
        """Memory beyond the packed marking (table, parents, graph)."""
        extra = self.parent.nbytes + self.via.nbytes + self.extra.get("table_bytes", 0)
        if self.successors is not None:
            extra += self.successors.nbytes + self.indptr.nbytes
        return extra / max(1, self.n_states)


# --------------------------------------------------------------------------
# The search


def kernel_arcs(net: Net) -> kernel.Arcs:
    """The net as pnc.analysis.kernel reads it: arcs as CSR arrays.

    Each transition with input arcs is indexed under its *rarest* input place
    (the one fewest transitions read): it can be enabled only where that
    place is marked, so a state tests only the transitions indexed under its
    marked places.  Its arcs are tested rarest first, so a failing test comes
    early."""
    n_t, n_p = len(net.transitions), len(net.places)
    compiled = net.compiled
    normal = compiled.inputs[ArcKind.NORMAL]
    readers = np.bincount(normal.place, minlength=n_p)
    in_ptr, in_place, in_weight, rarest = [0], [], [], np.full(n_t, -1, np.int64)
    for t in range(n_t):
        arcs = sorted(normal.row(t), key=lambda arc: (readers[arc[0]], arc[0]))
        if arcs:
            rarest[t] = arcs[0][0]
        in_place += [p for p, _ in arcs]
        in_weight += [w for _, w in arcs]
        in_ptr.append(len(in_place))
    indexed = np.flatnonzero(rarest >= 0)
    order = indexed[np.argsort(rarest[indexed], kind="stable")]
    by_place_ptr = np.zeros(n_p + 1, np.int64)
    by_place_ptr[1:] = np.cumsum(np.bincount(rarest[indexed], minlength=n_p))
    inh = compiled.inputs[ArcKind.INHIBITOR]
    rise = csr_of(net.incidence > 0, net.incidence)
    # the priority filter runs only where some transition has a priority (0 everywhere: every enabled one fires)
    return kernel.Arcs(by_place_ptr, order.astype(np.int64), np.flatnonzero(rarest < 0).astype(np.int64),
                       np.asarray(in_ptr, np.int64), np.asarray(in_place, np.int64),
                       np.asarray(in_weight, np.int64), *inh, net.priority.astype(np.int64),
                       bool(net.priority.any()), *rise, *csr_of(net.inputs[ArcKind.RESET] != 0, net.pre))


#: the stop reason of an exploration asked to run `interpreted_only` that got as far as the compiled
#: kernels (pnc.analysis.kernel.interpreted_states)
INTERPRETED = "interpreted-only"


class _Explorer:
    """Drives pnc.analysis.kernel: one call expands up to `rows_per_call`
    states; between calls it grows the arrays, widens the bit fields,
    searches for pumping loops, checks the budget and reports progress."""

    def __init__(self, net: Net, max_states: int, ceiling: Ceiling, record_graph: bool,
                 bounds: np.ndarray | None, progress, goal=None, seconds: float | None = None,
                 bounded: np.ndarray | None = None, observer=None, interpreted_only: bool = False):
        self.net, self.max_states, self.ceiling = net, max_states, ceiling
        self.interpreted_only = interpreted_only
        self.observer, self.rule = observer, None
        self.record_graph = record_graph
        self.goal, self.found = goal, None
        self.deadline = None if seconds is None else time.perf_counter() + seconds
        # places proven bounded (e.g. by a P-invariant) can never be pumped:
        # a new maximum there needs no search for a covered ancestor
        self.pumpable = np.ones(len(net.places), bool) if bounded is None else ~np.asarray(bounded, bool)
        self.checked_max = np.zeros(len(net.places), np.int64)
        self.arcs = kernel_arcs(net)
        self.incidence = net.incidence
        seed = np.maximum(net.m0, 1) if bounds is None else np.maximum(net.m0, np.maximum(bounds, 1))
        self.layout = Layout.for_bits(bits_for(seed))
        self._refresh_layout()
        self.store = StateStore(self.layout.n_words, want_ids=record_graph)
        # a covering proves unboundedness only if the path can be replayed:
        # no priorities (a bigger marking may enable a preempting transition)
        self.monotone = not net.priority.any()
        # ... and no reset arc: a loop through one may cover its start and then repeat itself
        # without growing (boundedness of reset nets is undecidable), so their bounds are only searched
        self.pumps = self.monotone and net.linear
        self.progress = progress_for(progress, net.name, max_states)
        self._own_bar = not callable(progress)
        self.interpret_below = kernel.interpreted_states(len(net.places), len(net.transitions))

    def _refresh_layout(self) -> None:
        self.delta = self.layout.deltas(self.incidence)
        self.shift = self.layout.shift.astype(np.uint64)
        self.capacity = self.layout.capacity.astype(np.uint64)

    def _widen(self, needed: np.ndarray) -> None:
        """Give overflowing places twice the bits and repack every stored key."""
        old = self.layout
        bits = np.where(needed, old.bits * 2, old.bits)
        self.layout = Layout.for_bits(np.minimum(bits, 62))
        count = self.store.count
        keys = np.zeros((len(self.store.keys), self.layout.n_words), np.uint64)
        step = max(1, (1 << 22) // max(1, len(self.net.places)))
        for a in range(0, count, step):
            b = min(count, a + step)
            keys[a:b] = self.layout.pack(old.unpack_t(self.store.keys[a:b], np.int64).T)
        self.store.repacked(keys)
        self._refresh_layout()
        self._candidate_buffers()

    #: the candidate buffers' first size, in successors (they grow with the states stored)
    FIRST_BUFFER = 1 << 12

    def _buffer_size(self) -> int:
        """Candidates per chunk: 16 per state stored (a power of two), at
        least one state's worth, at most 2 MiB per buffer: a small net's
        search never touches megabytes it does not need (a freed buffer
        goes back to the heap, and the next exploration's zeroed one
        would be written over page by page)."""
        n_words, n_t = self.layout.n_words, len(self.net.transitions)
        wanted = 1 << max(self.FIRST_BUFFER.bit_length() - 1, (16 * self.store.count).bit_length())
        return max(4 * n_t, min(1 << 20, (1 << 21) // n_words, wanted))

    def _candidate_buffers(self) -> None:
        """The kernel's scratch space for one chunk's successors (and the
        successor ids of one call, when the graph is kept)."""
        size, n_words = self._buffer_size(), self.layout.n_words
        self.buffers = kernel.Candidates(np.zeros((size, n_words), np.uint64), np.zeros(size, np.uint64),
                                         np.zeros(size, np.int64), np.zeros(size, np.int64),
                                         np.zeros((size, n_words), np.uint64), np.zeros(size, np.uint64),
                                         np.zeros(size, np.int64))
        self.successors = np.zeros(4 * size if self.record_graph else 0, np.int32)

    def _grow_buffers(self) -> None:
        """Four times bigger buffers once the states stored ask for them."""
        if self._buffer_size() >= 4 * len(self.buffers.state):
            self._candidate_buffers()

    def run(self) -> StateSpace:
        started = time.perf_counter()
        net, n_t = self.net, len(self.net.transitions)
        store = self.store
        store.add_first(self.layout.pack(net.m0[None, :])[0])
        self.cursor = np.zeros(7, np.int64)
        self.cursor[kernel.COUNT], self.cursor[kernel.LEVEL_END] = 1, 0
        self.levels = np.zeros(64, np.int64)
        self.degree = np.zeros(self.ROWS_PER_CALL, np.int64)
        self.needed = np.zeros(len(net.places), bool)
        self._candidate_buffers()
        self.succ_chunks, self.out_degree, self.dead_chunks = [], [], []
        self.place_max = net.m0.astype(np.int64).copy()
        self.fired = np.zeros(n_t, bool)
        self.max_sum = int(net.m0.sum())
        stop, covering = None, None
        # states per kernel call (and per goal/observer batch, per progress report): fewer for wide nets,
        # so the display moves within a BFS level
        batch = self.rows_per_call = min(self.ROWS_PER_CALL, max(256, (1 << 21) // max(1, len(net.places), n_t)))
        while stop is None:
            first = int(self.cursor[kernel.NEXT])
            if first >= store.count:
                break
            observing = self.observer is not None and getattr(self.observer, "watching", True)
            watched = self.goal is not None or observing
            last = min(store.count, first + batch) if watched else store.count
            if self.goal is not None:  # sees each state before it is expanded
                hits = np.flatnonzero(self.goal(self.layout.unpack_t(store.keys[first:last], self._dtype())))
                if len(hits):
                    self.found, stop = first + int(hits[0]), "found"
                    break
            before = self.place_max.copy()
            try:
                stop = self._expand(last, follow=not watched)
            except MemoryError:  # an allocation the ceiling did not foresee (ulimit -v): keep what is found
                stop = "memory"
                break
            if stop == INTERPRETED:  # mid-batch: the caller runs the search again, and it sees this batch whole
                break
            expanded = int(self.cursor[kernel.NEXT])
            if observing and expanded > first:
                marking_t = self.layout.unpack_t(store.keys[first:expanded], self._dtype())
                pairs = self._fireable_pairs(marking_t) if getattr(self.observer, "reads_fireable", True) else None
                if self.observer(first, marking_t, pairs):
                    stop = stop or "decided"
            if self.pumps and self._worth_a_covering_search(self.place_max):
                covering = self._find_covering(first, expanded, before)
                stop = "unbounded" if covering is not None else stop
            stop = stop or self._limit_reached()
            self._report(int(self.cursor[kernel.N_LEVELS]) - 1, store.count - expanded)
        if self._own_bar:  # erase the bar drawn here (a caller's callable is the caller's)
            getattr(self.progress, "close", lambda: None)()
        return self._result(stop, covering, started)

    def _report(self, level: int, frontier: int) -> None:
        self.progress({"engine": "explicit", "phase": "explore", "states": self.store.count, "level": level,
                       "frontier": frontier, "max_states": self.max_states})

    ROWS_PER_CALL = 1 << 15

    def _expand(self, last: int, follow: bool) -> str | None:
        """One kernel call, repeated while it asks for more room or wider fields."""
        store, cursor = self.store, self.cursor
        while True:
            first = int(cursor[kernel.NEXT])
            needed = store.count + len(self.net.transitions)
            growth = store.growth_bytes(needed)
            if growth and self.ceiling.would_pass(growth):
                return "memory"  # stop before the copy, which needs the old and the new arrays at once
            if self.interpreted_only and store.count >= self.interpret_below:
                return INTERPRETED  # where `_kernels` would go compiled (by the count alone, as there)
            store.reserve(needed)
            self._grow_buffers()
            kernels, rows = self._kernels()
            with jit.interpreted():
                status = kernels.expand(
                    kernel.Store(store.keys, store.table, store.table_bits, store.ids, store.parent, store.via),
                    cursor, last, follow, rows, min(store.room(), self.max_states),
                    kernel.Packing(self.layout.word, self.shift, self.capacity, self.delta), self.arcs,
                    kernel.Tallies(self.degree, self.successors, self.record_graph, self.levels, self.place_max,
                                   self.fired, self.needed), self.buffers)
            store.count = int(cursor[kernel.COUNT])
            self._collect(first)
            if status == kernel.DONE:
                return None
            if status == kernel.ROOM and store.room() >= self.max_states:
                return "max-states"  # (otherwise the store grows on the next round)
            if status == kernel.FULL and cursor[kernel.N_LEVELS] >= len(self.levels):
                self.levels = np.concatenate([self.levels, np.zeros(len(self.levels), np.int64)])
            if status == kernel.OVERFLOW:
                if self.ceiling.would_pass(2 * store.keys.nbytes):  # the repacked keys are up to twice as wide
                    return "memory"
                self._widen(self.needed)
                self.needed[:] = False

    def _kernels(self):
        """The kernels for the next call and the states it may expand: the
        interpreted ones only up to their threshold (then the compiled ones)."""
        kernels = kernel.for_states(self.store.count, self.interpret_below)
        if kernels is kernel or self.interpreted_only:  # (the same calls, whichever kernels this process has)
            return kernels, max(1, min(self.rows_per_call, self.interpret_below - int(self.cursor[kernel.NEXT])))
        return kernels, self.rows_per_call

    def _fireable_pairs(self, marking_t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(state row, transition) of every fireable firing of a batch, in
        row-major order: what an observer is shown (the kernel keeps none)."""
        if self.rule is None:
            self.rule = EnablingRule.of(self.net)
        pairs = None if self.net.priority.any() else self.rule.enabled_pairs(marking_t)
        if pairs is None:
            pairs = np.nonzero(priority_filter(self.net, self.rule.enabled_t(marking_t).T))
        return pairs

    def _dtype(self):
        return _dtype_for(int(self.layout.capacity.max(initial=0)))  # (a net with no place has one state)

    def _collect(self, first: int) -> None:
        """Take the out-degrees (and successor ids) of the states a call expanded."""
        cursor = self.cursor
        rows, n_succ = int(cursor[kernel.ROWS]), int(cursor[kernel.N_SUCC])
        if rows:
            got = self.degree[:rows]
            self.dead_chunks.append(first + np.flatnonzero(got == 0))
            self.out_degree.append(got.astype(np.int32) if self.record_graph else np.array([got.sum()]))
        if self.record_graph and n_succ:
            self.succ_chunks.append(self.successors[:n_succ].copy())
        cursor[kernel.ROWS] = cursor[kernel.N_SUCC] = 0

    def _limit_reached(self) -> str | None:
        if self.store.count >= self.max_states:
            return "max-states"
        if self.deadline is not None and time.perf_counter() > self.deadline:
            return "time"
        if self.ceiling.reached():
            return "memory"
        return None

    def _worth_a_covering_search(self, place_max: np.ndarray) -> bool:
        """Search for a covered ancestor only when a place that could be
        unbounded reaches twice the maximum it had at the last search: a
        pumping loop doubles a place quickly, and the search costs a walk
        over the BFS depth, so this keeps it to O(log max) walks per place
        (one at every new maximum made deep chains quadratic)."""
        grown = self.pumpable & (place_max > 2 * self.checked_max)
        if not grown.any():
            return False
        self.checked_max[grown] = place_max[grown]
        return True

    def _find_covering(self, first: int, last: int, place_max: np.ndarray) -> tuple[int, int] | None:
        """A state among first..last-1 that strictly covers one of its BFS
        ancestors such that the path between them can be repeated forever:
        then the net is unbounded.  Firing is monotone except for inhibitor
        arcs, so the path replays from the bigger marking when no place that
        inhibits a transition of the path has grown.  Only states that beat
        `place_max` somewhere are candidates; the ancestors of up to 32 of
        them are walked together, one vector step per BFS level, and compared
        in blocks."""
        records = []
        step = max(256, (1 << 20) // max(1, len(self.net.places)))
        for a in range(first, last, step):
            marking_t = self.layout.unpack_t(self.store.keys[a:min(last, a + step)], np.int64)
            found = np.flatnonzero((marking_t > place_max[:, None]).any(axis=0))[:32 - len(records)]
            records += [(a + int(i), marking_t[:, i]) for i in found]
            if len(records) == 32:
                break
        if not records:
            return None
        states = np.array([s for s, _ in records], np.int64)
        current = np.stack([m for _, m in records], axis=1)          # (P, k)
        parent = self.store.parent
        chain, ids = [], parent[states].astype(np.int64)
        while (ids >= 0).any():
            chain.append(ids)
            ids = np.where(ids >= 0, parent[np.maximum(ids, 0)], -1)
        for block in range(0, len(chain), 256):
            ancestors = np.stack(chain[block:block + 256])         # (depth, k)
            valid = ancestors >= 0
            earlier = self.layout.unpack_t(self.store.keys[np.maximum(ancestors, 0).ravel()], np.int64)
            earlier = earlier.reshape(len(self.net.places), *ancestors.shape)
            covers = valid & (current[:, None, :] >= earlier).all(axis=0)
            for depth, column in zip(*np.nonzero(covers)):
                ancestor, state = int(ancestors[depth, column]), int(states[column])
                if self._replays(ancestor, state, current[:, column] - earlier[:, depth, column]):
                    return ancestor, state
        return None

    def _replays(self, ancestor: int, state: int, growth: np.ndarray) -> bool:
        if not self.net.inhibit.any():
            return True
        path = []
        while state != ancestor:
            path.append(int(self.store.via[state]))
            state = int(self.store.parent[state])
        inhibitors = self.net.inhibit[path] > 0
        return not (inhibitors & (growth > 0)[None, :]).any()

    def _joined_graph(self, count: int, out_degree, succ_chunks):
        """The CSR graph (indptr, successors) of a complete exploration, or (None, None) when joining
        its chunks would pass the memory ceiling or runs out of memory: the search stays complete,
        and the work that needs the graph (the terminal SCCs) is left undone."""
        edges = sum(len(chunk) for chunk in succ_chunks)
        if self.ceiling.would_pass(4 * edges + 16 * (count + 1)):
            return None, None
        try:
            degrees = np.concatenate(out_degree) if out_degree else np.zeros(0, np.int64)
            indptr = np.zeros(count + 1, np.int64)
            indptr[1:len(degrees) + 1] = np.cumsum(degrees)
            indptr[len(degrees) + 1:] = indptr[len(degrees)]
            return indptr, np.concatenate(succ_chunks) if succ_chunks else np.zeros(0, np.int32)
        except MemoryError:
            return None, None

    def _result(self, stop, covering, started) -> StateSpace:
        count, out_degree, succ_chunks, dead_chunks = self.store.count, self.out_degree, self.succ_chunks, self.dead_chunks
        n_edges = int(sum(int(d.sum()) for d in out_degree))
        depth_starts = self.levels[:max(1, int(self.cursor[kernel.N_LEVELS]))]
        place_max, fired = self.place_max, self.fired
        max_sum = max(self.max_sum, int(self.cursor[kernel.MAX_SUM]))
        store = self.store
        # at the memory ceiling, views: a copy would need the store twice, past the ceiling just kept
        stored = (store.parent[:count], store.via[:count], store.keys[:count])
        if stop != "memory" and not self.ceiling.would_pass(sum(a.nbytes for a in stored)):
            try:
                stored = tuple(np.copy(a) for a in stored)
            except MemoryError:  # (ulimit -v) the views serve as well
                pass
        parent, via, keys = stored
        indptr = successors = None
        if stop == "memory":  # nothing reads the graph of an unfinished search, and joining its chunks copies it
            succ_chunks = self.succ_chunks = []
        elif self.record_graph:
            indptr, successors = self._joined_graph(count, out_degree, succ_chunks)
        dead = np.concatenate(dead_chunks) if dead_chunks else np.zeros(0, np.int64)
        return StateSpace(
            self.net, stop is None, stop, count, n_edges, self.layout, keys,
            parent, via, np.asarray(depth_starts, np.int64), place_max, max_sum, dead, fired,
            indptr, successors, covering, time.perf_counter() - started,
            {"table_bytes": self.store.table_bytes(), "expanded": int(self.cursor[kernel.NEXT])},
        )


def explore(net: Net, *, max_states: int = 5_000_000, max_memory_mib: int = 4096,
            record_graph: bool = True, bounds: np.ndarray | None = None,
            progress=False, goal=None, seconds: float | None = None,
            bounded: np.ndarray | None = None, observer=None, interpreted_only: bool = False) -> StateSpace:
    """Breadth-first reachability graph of `net` from its m0 (see module docstring).

    `bounds` (per place, e.g. from P-invariants) only chooses the initial
    field widths; exploration stays exact without it.  `bounded` (bool per
    place, proven bounded) spares the search for pumping loops there.
    `goal((P, n) markings) -> (n,) bool` stops the search at the first state
    (in BFS order, so with a shortest trace) where it holds: `stop_reason`
    "found", its id in `extra["found"]`.  `observer(first_id, marking_t,
    (rows, ts))` sees every expanded batch in BFS order (state ids
    first_id.., their (P, n) markings and the fireable (state row,
    transition) pairs) and stops the search (`stop_reason` "decided") by
    returning True: several on-the-fly checks in one exploration; an
    observer whose `watching` is false is not shown the batches.
    `seconds` is a time budget (`stop_reason` "time").  `max_memory_mib`
    is a ceiling on the process's RSS (pnc.memory), checked after every
    kernel call and before every growth of the store (`stop_reason`
    "memory", also when an allocation fails with MemoryError).  `progress`: True for
    a bar on a terminal, or a callable told `{"engine", "phase", "states",
    "level", "frontier", "max_states"}` after every batch
    (pnc.analysis.progress).  `interpreted_only`: stop (`stop_reason` INTERPRETED) where the
    compiled kernels would take over, before numba is loaded; up to there, the same search
    (pnc.analysis.levels.first_round goes further without numba where it takes the net).
    """
    explorer = _Explorer(net, max_states, Ceiling(max_memory_mib), record_graph, bounds, progress,
                         goal, seconds, bounded, observer, interpreted_only)
    space = explorer.run()
    if explorer.found is not None:
        space.extra["found"] = explorer.found
    return space
