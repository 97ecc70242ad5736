"""Explicit-state exploration of a flat net: the reachability graph, with numpy.

States are *packed* markings: each place gets a bit field wide enough for the
largest count seen (or proven) so far, fields are laid into 64-bit words, and a
state is a row of W words.  Packing is linear, so firing `t` adds one constant
row `delta[t]` to the packed key (two's complement, modulo 2**64), which is
exact as long as no field leaves its width: the enabling rule keeps fields
non-negative and an explicit "would overflow" test (same shape as an
inhibitor test) widens the fields and repacks before that can happen.

The search is breadth first.  A level's frontier is unpacked in chunks,
the enabling rule is evaluated for the whole chunk at once (`enabling_matrix`,
a sparse equivalent of `pnc.model.net.enabled_batch`, proven equal in the tests;
priorities go through `pnc.model.net.priority_filter` itself), the successors of
every (state, fireable transition) pair are formed by adding rows, and all of
them are looked up in / inserted into an open-addressing hash table kept in
numpy arrays (vectorised linear probing).  Each new state records its BFS
parent and the transition that reached it, so shortest witness traces come
for free; the successor ids of every firing are kept as a CSR graph for the
liveness analysis.  Nothing here creates a Python object per state.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

from pnc.model.net import Net, priority_filter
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
    _cast: dict = field(default_factory=dict)

    @staticmethod
    def of(matrix: np.ndarray) -> "_Threshold":
        t, p = np.nonzero(matrix)  # row-major: sorted by transition
        return _Threshold.of_arcs(t, p, matrix[t, p])

    @staticmethod
    def of_arcs(t: np.ndarray, p: np.ndarray, w: np.ndarray) -> "_Threshold":
        transitions, starts = np.unique(t, return_index=True)
        return _Threshold(transitions, starts, p, np.maximum(w, 0).astype(np.int64)[:, None])

    def groups(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Transitions with the same number k of arcs, as (rows, (n_k, k) places,
        (n_k, k) weights): evaluated with k vector operations per group."""
        if "groups" not in self._cast:
            counts = np.diff(np.append(self.starts, len(self.places)))
            found = []
            for k in np.unique(counts):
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
        transition's arcs padded with always-true tests (weight 0)."""
        if "stages" not in self._cast:
            n_places = int(self.places.max()) + 1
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
        word, shift = np.zeros(len(bits), np.int64), np.zeros(len(bits), np.int64)
        current, offset = 0, 0
        for p, b in enumerate(bits):
            if offset + b > 63:  # bit 63 stays 0: no key is all ones
                current, offset = current + 1, 0
            word[p], shift[p] = current, offset
            offset += int(b)
        one_bit = (64 * word + shift) if (np.asarray(bits) == 1).all() and sys.byteorder == "little" else None
        return Layout(np.asarray(bits, np.int64), word, shift, current + 1, one_bit)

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


def _bits_for(values: np.ndarray) -> np.ndarray:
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
    stop_reason: str | None  # None | "max-states" | "memory" | "unbounded" | "decided" (by the observer)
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


class _Explorer:
    def __init__(self, net: Net, max_states: int, max_bytes: int, record_graph: bool,
                 bounds: np.ndarray | None, progress, goal=None, seconds: float | None = None,
                 bounded: np.ndarray | None = None, observer=None):
        self.net, self.max_states, self.max_bytes = net, max_states, max_bytes
        self.observer = observer
        self.record_graph = record_graph
        self.goal, self.found = goal, None
        self.deadline = None if seconds is None else time.perf_counter() + seconds
        # places proven bounded (e.g. by a P-invariant) can never be pumped:
        # a new maximum there needs no search for a covered ancestor
        self.pumpable = np.ones(len(net.places), bool) if bounded is None else ~np.asarray(bounded, bool)
        self.checked_max = np.zeros(len(net.places), np.int64)
        self.rule = EnablingRule.of(net)
        self.incidence = net.incidence
        seed = np.maximum(net.m0, 1) if bounds is None else np.maximum(net.m0, np.maximum(bounds, 1))
        self.layout = Layout.for_bits(_bits_for(seed))
        self._refresh_layout()
        self.store = StateStore(self.layout.n_words)
        # a covering proves unboundedness only if the path can be replayed:
        # no priorities (a bigger marking may enable a preempting transition)
        self.monotone = not net.priority.any()
        self.progress = progress_for(progress, net.name, max_states)
        self._own_bar = not callable(progress)

    def _refresh_layout(self) -> None:
        self.delta = self.layout.deltas(self.incidence)
        capacity = self.layout.capacity
        # t would overflow place p iff M[p] >= capacity[p] + 1 - C[t, p] (for C > 0);
        # per transition a padded row of such tests (padding repeats a real test)
        t, p = np.nonzero(self.incidence > 0)
        thresholds = capacity[p] + 1 - self.incidence[t, p]
        self.rise = None
        if len(t):
            counts = np.bincount(t, minlength=len(self.net.transitions))
            width = int(counts.max())
            rise_p = np.zeros((len(counts), width), np.int64)
            rise_thr = np.full((len(counts), width), int(capacity.max()) + 1, np.int64)
            starts = np.cumsum(counts) - counts
            for row in np.flatnonzero(counts):
                k = counts[row]
                rise_p[row, :] = p[starts[row]]
                rise_thr[row, :] = max(0, thresholds[starts[row]])
                rise_p[row, :k] = p[starts[row]:starts[row] + k]
                rise_thr[row, :k] = np.maximum(0, thresholds[starts[row]:starts[row] + k])
            max_rise = np.maximum(self.incidence, 0).max(axis=0)
        largest = max(int(capacity.max()) + 1, int(self.net.pre.max(initial=0)),
                      int(self.net.inhibit.max(initial=0)))
        self.dtype = _dtype_for(largest)
        if len(t):
            self.rise = (rise_p, rise_thr.astype(self.dtype), max_rise)

    def _widen(self, needed: np.ndarray) -> None:
        """Give overflowing places twice the bits and repack every stored key."""
        old = self.layout
        bits = np.where(needed, old.bits * 2, old.bits)
        self.layout = Layout.for_bits(np.minimum(bits, 62))
        count = self.store.count
        keys = np.zeros((max(count, 1), self.layout.n_words), np.uint64)
        step = max(1, (1 << 22) // max(1, len(self.net.places)))
        for a in range(0, count, step):
            b = min(count, a + step)
            keys[a:b] = self.layout.pack(old.unpack_t(self.store.keys[a:b], np.int64).T)
        self.store.keys = keys
        self.store.n_words = self.layout.n_words
        self.store.rehash()
        self._refresh_layout()

    def _fireable(self, marking_t: np.ndarray) -> np.ndarray:
        return priority_filter(self.net, np.ascontiguousarray(self.rule.enabled_t(marking_t).T))

    def _would_overflow(self, marking_t: np.ndarray, rows: np.ndarray, ts: np.ndarray) -> np.ndarray | None:
        """Places whose field is too narrow for some successor, or None."""
        if self.rise is None:
            return None
        rise_places, rise_thresholds, max_rise = self.rise
        if (marking_t.max(axis=1) + max_rise <= self.layout.capacity).all():
            return None  # no firing can reach a field's limit from this chunk
        bad = np.zeros(len(ts), bool)
        for j in range(rise_places.shape[1]):
            bad |= marking_t[rise_places[ts, j], rows] >= rise_thresholds[ts, j]
        if not bad.any():
            return None
        after = marking_t[:, rows[bad]].T.astype(np.int64) + self.incidence[ts[bad]]
        return (after > self.layout.capacity[None, :]).any(axis=0)

    def run(self) -> StateSpace:
        started = time.perf_counter()
        net, n_p, n_t = self.net, len(self.net.places), len(self.net.transitions)
        self.store.insert(self.layout.pack(net.m0[None, :]))
        succ_chunks, out_degree, dead_chunks = [], [], []
        self.graph_bytes = 0
        self.parent = np.full(1 << 12, -1, np.int32)   # by state id (ids within a
        self.via = np.full(1 << 12, -1, np.int32)      # chunk are not in candidate order)
        place_max = net.m0.astype(np.int64).copy()
        max_sum = int(net.m0.sum())
        fired = np.zeros(n_t, bool)
        n_edges, level, level_start, level_end = 0, 0, 0, 1
        depth_starts = [0]
        stop, covering = None, None
        chunk = max(256, (1 << 21) // max(1, n_p, n_t, len(self.rule.inputs.places) // 4))
        while level_start < level_end and stop is None:
            a = level_start
            while a < level_end and stop is None:
                b = min(level_end, a + chunk)
                marking_t = self.layout.unpack_t(self.store.keys[a:b], self.dtype)
                if self.goal is not None:
                    hits = np.flatnonzero(self.goal(marking_t))
                    if len(hits):
                        self.found, stop = a + int(hits[0]), "found"
                        break
                pairs = None if self.net.priority.any() else self.rule.enabled_pairs(marking_t)
                if pairs is None:
                    rows, ts = np.nonzero(self._fireable(marking_t))
                else:
                    rows, ts = pairs
                widen = self._would_overflow(marking_t, rows, ts)
                if widen is not None:
                    self._widen(widen)
                    continue  # redo this chunk with the wider layout
                if self.observer is not None and self.observer(a, marking_t, (rows, ts)):
                    stop = "decided"
                successors = self.store.keys[a + rows] + self.delta[ts]
                ids, is_new = self.store.insert(successors, want_ids=self.record_graph)
                self._record_parents(ids[is_new], a + rows[is_new], ts[is_new])
                if self.record_graph:
                    succ_chunks.append(ids.astype(np.int32))
                degree = np.bincount(rows, minlength=b - a)
                out_degree.append(degree)
                dead_chunks.append(a + np.flatnonzero(degree == 0))
                fired[ts] = True
                n_edges += len(ts)
                chunk_max = marking_t.max(axis=1).astype(np.int64)
                if self.monotone and self._worth_a_covering_search(chunk_max):
                    covering = self._find_covering(a, marking_t, place_max)
                    stop = "unbounded" if covering is not None else stop
                np.maximum(place_max, chunk_max, out=place_max)
                max_sum = max(max_sum, int(marking_t.sum(axis=0, dtype=np.int64).max()))
                a = b
                stop = stop or self._limit_reached(succ_chunks)
                self._report(level, level_end - b)  # after every chunk: within a wide level too
            if stop == "found":
                break
            new_start, new_end = level_end, self.store.count
            if new_end > new_start:
                depth_starts.append(new_start)
            level += 1
            level_start, level_end = new_start, new_end
        if self._own_bar:  # erase the bar drawn here (a caller's callable is the caller's)
            getattr(self.progress, "close", lambda: None)()
        return self._result(stop, n_edges, succ_chunks, out_degree, dead_chunks,
                            depth_starts, place_max, max_sum, fired, covering, started)

    def _report(self, level: int, frontier: int) -> None:
        self.progress({"engine": "explicit", "phase": "explore", "states": self.store.count, "level": level,
                       "frontier": frontier, "max_states": self.max_states})

    def _limit_reached(self, succ_chunks) -> str | None:
        if self.store.count >= self.max_states:
            return "max-states"
        if self.deadline is not None and time.perf_counter() > self.deadline:
            return "time"
        if succ_chunks:
            self.graph_bytes += succ_chunks[-1].nbytes
        if self.store.nbytes() + self.graph_bytes + 8 * self.store.count > self.max_bytes:
            return "memory"
        return None

    def _record_parents(self, new_ids, parents, transitions) -> None:
        if self.store.count > len(self.parent):
            size = max(self.store.count, 2 * len(self.parent))
            self.parent = np.concatenate([self.parent, np.full(size - len(self.parent), -1, np.int32)])
            self.via = np.concatenate([self.via, np.full(size - len(self.via), -1, np.int32)])
        self.parent[new_ids] = parents
        self.via[new_ids] = transitions

    def _worth_a_covering_search(self, chunk_max: np.ndarray) -> bool:
        """Search for a covered ancestor only when a place that could be
        unbounded reaches twice the maximum it had at the last search: a
        pumping loop doubles a place quickly, and the search costs a walk
        over the BFS depth, so this keeps it to O(log max) walks per place
        (one at every new maximum made deep chains quadratic)."""
        grown = self.pumpable & (chunk_max > 2 * self.checked_max)
        if not grown.any():
            return False
        self.checked_max[grown] = chunk_max[grown]
        return True

    def _find_covering(self, first, marking_t, place_max) -> tuple[int, int] | None:
        """A state of this chunk that strictly covers one of its BFS ancestors
        such that the path between them can be repeated forever: then the net
        is unbounded.  Firing is monotone except for inhibitor arcs, so the
        path replays from the bigger marking when no place that inhibits a
        transition of the path has grown.  The ancestors of up to 32 states
        are walked together, one vector step per BFS level, and compared in
        blocks."""
        record = np.flatnonzero((marking_t > place_max[:, None]).any(axis=0))[:32]
        if not len(record):
            return None
        states = first + record.astype(np.int64)
        current = marking_t[:, record].astype(np.int64)          # (P, k)
        chain, ids = [], self.parent[states].astype(np.int64)
        while (ids >= 0).any():
            chain.append(ids)
            ids = np.where(ids >= 0, self.parent[np.maximum(ids, 0)], -1)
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
            path.append(int(self.via[state]))
            state = int(self.parent[state])
        inhibitors = self.net.inhibit[path] > 0
        return not (inhibitors & (growth > 0)[None, :]).any()

    def _result(self, stop, n_edges, succ_chunks, out_degree, dead_chunks,
                depth_starts, place_max, max_sum, fired, covering, started) -> StateSpace:
        count = self.store.count
        parent, via = self.parent[:count].copy(), self.via[:count].copy()
        indptr = successors = None
        if self.record_graph:
            degrees = np.concatenate(out_degree) if out_degree else np.zeros(0, np.int64)
            indptr = np.zeros(count + 1, np.int64)
            indptr[1:len(degrees) + 1] = np.cumsum(degrees)
            indptr[len(degrees) + 1:] = indptr[len(degrees)]
            successors = np.concatenate(succ_chunks) if succ_chunks else np.zeros(0, np.int32)
        dead = np.concatenate(dead_chunks) if dead_chunks else np.zeros(0, np.int64)
        return StateSpace(
            self.net, stop is None, stop, count, n_edges, self.layout, self.store.keys[:count].copy(),
            parent, via, np.asarray(depth_starts, np.int64), place_max, max_sum, dead, fired,
            indptr, successors, covering, time.perf_counter() - started,
            {"table_bytes": self.store.table_id.nbytes + self.store.table_fp.nbytes,
             "expanded": int(sum(len(d) for d in out_degree))},
        )


def explore(net: Net, *, max_states: int = 5_000_000, max_memory_mib: int = 4096,
            record_graph: bool = True, bounds: np.ndarray | None = None,
            progress=False, goal=None, seconds: float | None = None,
            bounded: np.ndarray | None = None, observer=None) -> StateSpace:
    """Breadth-first reachability graph of `net` from its m0 (see module docstring).

    `bounds` (per place, e.g. from P-invariants) only chooses the initial
    field widths; exploration stays exact without it.  `bounded` (bool per
    place, proven bounded) spares the search for pumping loops there.
    `goal((P, n) markings) -> (n,) bool` stops the search at the first state
    (in BFS order, so with a shortest trace) where it holds: `stop_reason`
    "found", its id in `extra["found"]`.  `observer(first_id, marking_t,
    (rows, ts))` sees every expanded chunk in BFS order (state ids first_id..,
    their (P, n) markings and the fireable (state row, transition) pairs) and stops the search
    (`stop_reason` "decided") by returning True: several on-the-fly checks
    in one exploration (pnc.analysis.properties).  `seconds` is a time budget
    (`stop_reason` "time").  `progress`: True for a bar on a terminal, or a
    callable told `{"engine", "phase", "states", "level", "frontier",
    "max_states"}` after every chunk (pnc.analysis.progress).
    """
    explorer = _Explorer(net, max_states, max_memory_mib << 20, record_graph, bounds, progress,
                         goal, seconds, bounded, observer)
    space = explorer.run()
    if explorer.found is not None:
        space.extra["found"] = explorer.found
    return space
