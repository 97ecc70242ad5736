"""The visited-state store of the explorer: distinct packed markings (rows of
uint64 words) numbered in insertion order, behind an open-addressing hash
table kept in numpy arrays and probed with vectorised linear probing, so a
whole batch of successors is looked up and inserted at once."""

from __future__ import annotations

import numpy as np

_EMPTY = np.uint64(2**64 - 1)
_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1, _MIX2 = np.uint64(0xBF58476D1CE4E5B9), np.uint64(0x94D049BB133111EB)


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
    """Distinct packed keys, numbered in insertion order (growable arrays).

    The hash table is two parallel 1-D arrays, state ids (int32, -1 empty)
    and fingerprints (uint64): with one-word keys the fingerprint is the key
    itself (exact); with longer keys it is a 64-bit hash and a fingerprint
    match is confirmed against the stored key.  (1-D gathers are several
    times faster in numpy than gathering rows of a 2-D table.)
    """

    MAX_LOAD = 0.7

    def __init__(self, n_words: int, capacity: int = 1 << 12):
        self.n_words = n_words
        self.keys = np.zeros((capacity, n_words), np.uint64)
        self.count = 0
        self._new_table(1 << 13)

    def _new_table(self, size: int) -> None:
        self.table_id = np.full(size, -1, np.int32)
        self.table_fp = np.full(size, _EMPTY, np.uint64)

    def nbytes(self) -> int:
        return self.keys[: self.count].nbytes + self.table_id.nbytes + self.table_fp.nbytes

    def _fingerprint_and_slot(self, keys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        fingerprint = keys[:, 0].copy() if self.n_words == 1 else _hash(keys) >> np.uint64(1)
        # Fibonacci hashing: the top bits of fingerprint * 2**64/phi
        bits = np.uint64(64 - (len(self.table_id).bit_length() - 1))
        return fingerprint, ((fingerprint * _GOLDEN) >> bits).astype(np.intp)

    def insert(self, candidates: np.ndarray, want_ids: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Look up / add keys; returns (state id per candidate, bool: new).
        Without `want_ids` the ids of already known states are not fetched (-1)."""
        m = candidates.shape[0]
        self._reserve(self.count + m)
        fingerprint, slot = self._fingerprint_and_slot(candidates)
        mask = len(self.table_id) - 1
        # fast path: most candidates are found (or missed) at their first slot;
        # an empty slot's fingerprint is all ones, which no key or hash is
        hit = self.table_fp[slot] == fingerprint
        ids = np.full(m, -1, np.int64)
        is_new = np.zeros(m, bool)
        if want_ids or self.n_words > 1:
            ids[hit] = self.table_id[slot[hit]]
        if self.n_words > 1:
            found = np.flatnonzero(hit)
            hit[found] = (self.keys[ids[found]] == candidates[found]).all(axis=1)
        pending = np.flatnonzero(~hit)
        while len(pending):
            here = slot[pending]
            occupant = self.table_id[here].astype(np.int64)
            done = np.zeros(len(pending), bool)
            free = np.flatnonzero(occupant < 0)
            if len(free):
                won = self._claim(pending[free], here[free], candidates, fingerprint, ids, is_new)
                done[free[won]] = True
                lost = free[~won]
                occupant[lost] = self.table_id[here[lost]]
            same = ~done
            same[same] = self.table_fp[here[same]] == fingerprint[pending[same]]
            if self.n_words > 1 and same.any():
                where = np.flatnonzero(same)
                same[where] = (self.keys[occupant[where]] == candidates[pending[where]]).all(axis=1)
            ids[pending[same]] = occupant[same]
            done |= same
            pending = pending[~done]
            slot[pending] = (slot[pending] + 1) & mask
        return ids, is_new

    def _claim(self, claimants, slots, candidates, fingerprint, ids, is_new) -> np.ndarray:
        """Empty slots: one claimant per slot wins and becomes a new state."""
        tags = (-2 - claimants).astype(np.int32)
        self.table_id[slots] = tags
        won = self.table_id[slots] == tags
        winners = claimants[won]
        new_ids = self.count + np.arange(len(winners))
        self.keys[new_ids] = candidates[winners]
        self.table_id[slots[won]] = new_ids
        self.table_fp[slots[won]] = fingerprint[winners]
        self.count += len(winners)
        ids[winners], is_new[winners] = new_ids, True
        return won

    def _reserve(self, needed: int) -> None:
        if needed > len(self.keys):
            grown = np.zeros((max(needed, 2 * len(self.keys)), self.n_words), np.uint64)
            grown[: self.count] = self.keys[: self.count]
            self.keys = grown
        if needed > self.MAX_LOAD * len(self.table_id):
            size = len(self.table_id)
            while needed > self.MAX_LOAD * size:
                size *= 2
            self.rehash(size)

    def rehash(self, size: int | None = None) -> None:
        """Rebuild the table (after growth or after the keys were repacked)."""
        self._new_table(size or len(self.table_id))
        fingerprint, slot = self._fingerprint_and_slot(self.keys[: self.count])
        mask = len(self.table_id) - 1
        pending = np.arange(self.count)
        while len(pending):
            free = self.table_id[slot[pending]] < 0
            claim = pending[free]
            self.table_id[slot[claim]] = claim
            placed = np.zeros(len(pending), bool)
            placed[free] = self.table_id[slot[claim]] == claim
            self.table_fp[slot[pending[placed]]] = fingerprint[pending[placed]]
            pending = pending[~placed]
            slot[pending] = (slot[pending] + 1) & mask


