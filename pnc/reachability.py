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
a sparse equivalent of `pnc.net.enabled_batch`, proven equal in the tests;
priorities go through `pnc.net.priority_filter` itself), the successors of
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

from pnc.net import Net, priority_filter

EMPTY = -1
_MIX1, _MIX2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)


# --------------------------------------------------------------------------
# The enabling rule, sparse and vectorised (equal to pnc.net.enabled_batch)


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

    def weights_as(self, dtype) -> np.ndarray:
        if dtype not in self._cast:
            self._cast[dtype] = self.weights.astype(dtype)
        return self._cast[dtype]

    def reduce(self, marking_t: np.ndarray, ufunc) -> np.ndarray:
        """(P, n) markings -> (len(transitions), n) bool.  The markings' dtype
        must hold every weight (callers pick it so)."""
        tests = marking_t[self.places] >= self.weights_as(marking_t.dtype)
        return ufunc.reduceat(tests, self.starts, axis=0)


@dataclass(frozen=True, eq=False)
class EnablingRule:
    net: Net
    inputs: _Threshold
    inhibitors: _Threshold

    @staticmethod
    def of(net: Net) -> "EnablingRule":
        return EnablingRule(net, _Threshold.of(net.pre), _Threshold.of(net.inhibit))

    def enabled_t(self, marking_t: np.ndarray) -> np.ndarray:
        """(P, n) markings -> (T, n) bool, the rule of pnc.net.enabled_batch."""
        n = marking_t.shape[1]
        enabled = np.ones((len(self.net.transitions), n), dtype=bool)
        if len(self.inputs.places):
            enabled[self.inputs.transitions] = self.inputs.reduce(marking_t, np.logical_and)
        if len(self.inhibitors.places):
            enabled[self.inhibitors.transitions] &= ~self.inhibitors.reduce(marking_t, np.logical_or)
        return enabled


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

    @staticmethod
    def for_bits(bits: np.ndarray) -> "Layout":
        word, shift = np.zeros(len(bits), np.int64), np.zeros(len(bits), np.int64)
        current, offset = 0, 0
        for p, b in enumerate(bits):
            if offset + b > 64:
                current, offset = current + 1, 0
            word[p], shift[p] = current, offset
            offset += int(b)
        return Layout(np.asarray(bits, np.int64), word, shift, current + 1)

    @property
    def capacity(self) -> np.ndarray:
        """The largest count each field can hold."""
        return (np.int64(1) << self.bits) - 1

    def unpack_t(self, keys: np.ndarray, dtype) -> np.ndarray:
        """(n, W) keys -> (P, n) markings (transposed: one row per place)."""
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
# The state store: packed keys plus an open-addressing hash table


def _hash(keys: np.ndarray) -> np.ndarray:
    h = np.zeros(keys.shape[0], np.uint64)
    for w in range(keys.shape[1]):
        h ^= keys[:, w]
        h ^= h >> np.uint64(30)
        h *= _MIX1
        h ^= h >> np.uint64(27)
        h *= _MIX2
        h ^= h >> np.uint64(31)
    return h


class StateStore:
    """Distinct packed keys, numbered in insertion order (growable arrays)."""

    def __init__(self, n_words: int, capacity: int = 1 << 12):
        self.keys = np.zeros((capacity, n_words), np.uint64)
        self.count = 0
        self.table = np.full(1 << 13, EMPTY, np.int32)

    def nbytes(self) -> int:
        return self.keys.nbytes + self.table.nbytes

    def insert(self, candidates: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Look up / add keys; returns (state id per candidate, bool: new)."""
        m = candidates.shape[0]
        self._reserve(self.count + m)
        ids = np.empty(m, np.int64)
        is_new = np.zeros(m, bool)
        mask = np.uint64(len(self.table) - 1)
        slot = (_hash(candidates) & mask).astype(np.int64)
        pending = np.arange(m)
        while len(pending):
            here = slot[pending]
            occupant = self.table[here]
            free = occupant == EMPTY
            if free.any():
                claim = pending[free]
                self.table[here[free]] = -2 - claim  # one claimant per slot wins
                won = claim[self.table[slot[claim]] == -2 - claim]
                new_ids = self.count + np.arange(len(won))
                self.keys[new_ids] = candidates[won]
                self.table[slot[won]] = new_ids
                self.count += len(won)
                ids[won], is_new[won] = new_ids, True
                occupant = self.table[here]
            done = np.zeros(len(pending), bool)
            taken = occupant >= 0
            same = taken.copy()
            same[taken] = (self.keys[occupant[taken]] == candidates[pending[taken]]).all(axis=1)
            ids[pending[same]] = occupant[same]
            done |= same
            moving = pending[~done]
            slot[moving] = (slot[moving] + 1) & int(mask)
            pending = moving
        return ids, is_new

    def _reserve(self, needed: int) -> None:
        if needed > len(self.keys):
            grown = np.zeros((max(needed, 2 * len(self.keys)), self.keys.shape[1]), np.uint64)
            grown[: self.count] = self.keys[: self.count]
            self.keys = grown
        if 2 * needed > len(self.table):
            size = len(self.table)
            while 2 * needed > size:
                size *= 2
            self.rehash(size)

    def rehash(self, size: int | None = None) -> None:
        """Rebuild the table (after growth or after the keys were repacked)."""
        self.table = np.full(size or len(self.table), EMPTY, np.int32)
        mask = len(self.table) - 1
        slot = (_hash(self.keys[: self.count]) & np.uint64(mask)).astype(np.int64)
        pending = np.arange(self.count)
        while len(pending):
            free = self.table[slot[pending]] == EMPTY
            claim = pending[free]
            self.table[slot[claim]] = claim
            placed = np.zeros(len(pending), bool)
            placed[free] = self.table[slot[claim]] == claim
            moving = pending[~placed]
            slot[moving] = (slot[moving] + 1) & mask
            pending = moving


# --------------------------------------------------------------------------
# The result


@dataclass(frozen=True, eq=False)
class StateSpace:
    """What an exploration found.  When `complete` is False the counts are
    lower bounds and `stop_reason` says why it stopped."""

    net: Net
    complete: bool
    stop_reason: str | None  # None | "max-states" | "memory" | "unbounded"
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


class _Progress:
    def __init__(self, enabled: bool):
        self.enabled = enabled and sys.stderr.isatty()
        self.start = time.perf_counter()
        self.drawn = False

    def show(self, states: int, level: int, frontier: int) -> None:
        if not self.enabled or time.perf_counter() - self.start < 1.0:
            return
        rate = states / max(1e-9, time.perf_counter() - self.start)
        sys.stderr.write(f"\rexploring: {states:,} states, level {level}, frontier {frontier:,}, "
                         f"{rate:,.0f} states/s ")
        sys.stderr.flush()
        self.drawn = True

    def close(self) -> None:
        if self.drawn:
            sys.stderr.write("\n")


class _Explorer:
    def __init__(self, net: Net, max_states: int, max_bytes: int, record_graph: bool,
                 bounds: np.ndarray | None, progress: bool):
        self.net, self.max_states, self.max_bytes = net, max_states, max_bytes
        self.record_graph = record_graph
        self.rule = EnablingRule.of(net)
        self.incidence = net.incidence
        seed = np.maximum(net.m0, 1) if bounds is None else np.maximum(net.m0, np.maximum(bounds, 1))
        self.layout = Layout.for_bits(_bits_for(seed))
        self._refresh_layout()
        self.store = StateStore(self.layout.n_words)
        self.monotone = not net.inhibit.any() and not net.priority.any()
        self.progress = _Progress(progress)

    def _refresh_layout(self) -> None:
        self.delta = self.layout.deltas(self.incidence)
        capacity = self.layout.capacity
        # t would overflow place p iff M[p] >= capacity[p] + 1 - C[t, p] (for C > 0)
        t, p = np.nonzero(self.incidence > 0)
        thresholds = capacity[p] + 1 - self.incidence[t, p]
        self.overflow = _Threshold.of_arcs(t, p, thresholds) if len(t) else None
        largest = max(int(capacity.max()), int(self.net.pre.max(initial=0)),
                      int(self.net.inhibit.max(initial=0)), int(thresholds.max(initial=0)))
        self.dtype = _dtype_for(largest)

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
        self.store.rehash()
        self._refresh_layout()

    def _fireable(self, marking_t: np.ndarray) -> np.ndarray:
        return priority_filter(self.net, np.ascontiguousarray(self.rule.enabled_t(marking_t).T))

    def _would_overflow(self, marking_t: np.ndarray, fire: np.ndarray) -> np.ndarray | None:
        """Places whose field is too narrow for some successor, or None."""
        if self.overflow is None:
            return None
        over = np.zeros_like(fire.T)
        over[self.overflow.transitions] = self.overflow.reduce(marking_t, np.logical_or)
        bad = over.T & fire
        if not bad.any():
            return None
        rows, ts = np.nonzero(bad)
        after = marking_t[:, rows].T.astype(np.int64) + self.incidence[ts]
        return (after > self.layout.capacity[None, :]).any(axis=0)

    def run(self) -> StateSpace:
        started = time.perf_counter()
        net, n_p, n_t = self.net, len(self.net.places), len(self.net.transitions)
        self.store.insert(self.layout.pack(net.m0[None, :]))
        parents, vias, succ_chunks, out_degree, dead_chunks = [np.array([-1])], [np.array([-1])], [], [], []
        place_max = net.m0.astype(np.int64).copy()
        max_sum = int(net.m0.sum())
        fired = np.zeros(n_t, bool)
        n_edges, level, level_start, level_end = 0, 0, 0, 1
        depth_starts = [0]
        stop, covering = None, None
        chunk = max(256, (1 << 21) // max(1, n_p, n_t, len(self.rule.inputs.places)))
        while level_start < level_end and stop is None:
            a = level_start
            while a < level_end and stop is None:
                b = min(level_end, a + chunk)
                marking_t = self.layout.unpack_t(self.store.keys[a:b], self.dtype)
                fire = self._fireable(marking_t)
                widen = self._would_overflow(marking_t, fire)
                if widen is not None:
                    self._widen(widen)
                    continue  # redo this chunk with the wider layout
                rows, ts = np.nonzero(fire)
                successors = self.store.keys[a + rows] + self.delta[ts]
                ids, is_new = self.store.insert(successors)
                parents.append((a + rows[is_new]).astype(np.int32))
                vias.append(ts[is_new].astype(np.int32))
                if self.record_graph:
                    succ_chunks.append(ids.astype(np.int32))
                degree = fire.sum(axis=1)
                out_degree.append(degree)
                dead_chunks.append(a + np.flatnonzero(degree == 0))
                fired[ts] = True
                n_edges += len(ts)
                a = b
                stop = self._limit_reached(succ_chunks)
            new_start, new_end = level_end, self.store.count
            if new_end > new_start:
                level_max, level_sum = self._level_stats(new_start, new_end)
                if self.monotone and stop is None and (level_max > place_max).any():
                    covering = self._find_covering(new_start, new_end, place_max, parents, vias)
                    if covering is not None:
                        stop = "unbounded"
                np.maximum(place_max, level_max, out=place_max)
                max_sum = max(max_sum, level_sum)
                depth_starts.append(new_start)
            level += 1
            level_start, level_end = new_start, new_end
            self.progress.show(self.store.count, level, new_end - new_start)
        self.progress.close()
        return self._result(stop, n_edges, parents, vias, succ_chunks, out_degree, dead_chunks,
                            depth_starts, place_max, max_sum, fired, covering, started)

    def _limit_reached(self, succ_chunks) -> str | None:
        if self.store.count >= self.max_states:
            return "max-states"
        graph = sum(c.nbytes for c in succ_chunks)
        if self.store.nbytes() + graph + 8 * self.store.count > self.max_bytes:
            return "memory"
        return None

    def _level_stats(self, start: int, end: int) -> tuple[np.ndarray, int]:
        level_max = np.zeros(len(self.net.places), np.int64)
        level_sum = 0
        step = max(1024, (1 << 22) // max(1, len(self.net.places)))
        for a in range(start, end, step):
            marking_t = self.layout.unpack_t(self.store.keys[a:min(end, a + step)], np.int64)
            np.maximum(level_max, marking_t.max(axis=1), out=level_max)
            level_sum = max(level_sum, int(marking_t.sum(axis=0).max()))
        return level_max, level_sum

    def _find_covering(self, start, end, place_max, parents, vias) -> tuple[int, int] | None:
        """A new state that strictly covers one of its BFS ancestors (then the
        net is unbounded: the path between them can be repeated forever)."""
        parent = np.concatenate(parents)
        ids = np.arange(start, end)
        marking_t = self.layout.unpack_t(self.store.keys[start:end], np.int64)
        record = (marking_t > place_max[:, None]).any(axis=0)
        for state in ids[record][:32]:
            current = self.layout.unpack_t(self.store.keys[[state]], np.int64)[:, 0]
            ancestor = int(parent[state])
            while ancestor >= 0:
                earlier = self.layout.unpack_t(self.store.keys[[ancestor]], np.int64)[:, 0]
                if (current >= earlier).all():
                    return ancestor, int(state)
                ancestor = int(parent[ancestor])
        return None

    def _result(self, stop, n_edges, parents, vias, succ_chunks, out_degree, dead_chunks,
                depth_starts, place_max, max_sum, fired, covering, started) -> StateSpace:
        count = self.store.count
        parent = np.concatenate(parents).astype(np.int32)[:count]
        via = np.concatenate(vias).astype(np.int32)[:count]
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
            {"table_bytes": self.store.table.nbytes,
             "expanded": int(sum(len(d) for d in out_degree))},
        )


def explore(net: Net, *, max_states: int = 5_000_000, max_memory_mib: int = 4096,
            record_graph: bool = True, bounds: np.ndarray | None = None,
            progress: bool = False) -> StateSpace:
    """Breadth-first reachability graph of `net` from its m0 (see module docstring).

    `bounds` (per place, e.g. from P-invariants) only chooses the initial
    field widths; exploration stays exact without it.
    """
    return _Explorer(net, max_states, max_memory_mib << 20, record_graph, bounds, progress).run()
