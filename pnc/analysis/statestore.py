"""The visited-state store of the explorer: distinct packed markings (rows of
uint64 words) numbered in insertion order, each with its BFS parent and the
transition that reached it, behind an open-addressing hash table of one
uint64 per slot (pnc.analysis.kernel says what a slot holds and probes it).

Memory beyond the markings: 4 + 4 bytes of parent and transition per state,
and 8 bytes per slot at a load between 0.35 and 0.7: 19 to 31 bytes a state
(4 bytes more per slot when the ids of one-word keys are kept for the graph).
"""

from __future__ import annotations

import numpy as np

from pnc.analysis import jit, kernel


class StateStore:
    MAX_LOAD = 0.7

    def __init__(self, n_words: int, capacity: int = 1 << 12, want_ids: bool = False):
        self.n_words, self.want_ids = n_words, want_ids
        self.keys = np.zeros((capacity, n_words), np.uint64)
        self.parent = np.full(capacity, -1, np.int32)  # BFS parent, -1 for m0
        self.via = np.full(capacity, -1, np.int32)     # transition from the parent
        self.count = 0
        self._new_table(13)

    def _keeps_ids(self) -> bool:
        return self.want_ids and self.n_words == 1  # longer keys have the id in the slot

    def _new_table(self, bits: int) -> None:
        # allocate first: a MemoryError leaves the store as it was
        table = kernel.empty_table(bits, self.n_words)
        ids = np.zeros(1 << bits if self._keeps_ids() else 0, np.int32)
        self.table_bits, self.table, self.ids = bits, table, ids

    def add_first(self, key: np.ndarray) -> None:
        self.keys[0] = key
        self.count = 1
        _rehash(self.keys, self.count, self.table, self.table_bits, self.ids)

    def room(self) -> int:
        """How many states fit before something must grow."""
        return min(len(self.keys), int(self.MAX_LOAD * len(self.table)))

    def _grown_sizes(self, needed: int) -> tuple[int | None, int | None]:
        """(new number of key rows, new table bits) that `needed` states take; None: no growth."""
        size = max(needed, 2 * len(self.keys)) if needed > len(self.keys) else None
        bits = None
        if needed > self.MAX_LOAD * len(self.table):
            bits = self.table_bits
            while needed > self.MAX_LOAD * (1 << bits):
                bits += 1
        return size, bits

    def growth_bytes(self, needed: int) -> int:
        """The bytes `reserve(needed)` would allocate (the old arrays live while they are copied)."""
        size, bits = self._grown_sizes(needed)
        extra = 0 if size is None else size * (8 * self.n_words + 8)
        if bits is not None:
            extra += (1 << bits) * (8 + (4 if self._keeps_ids() else 0))
        return extra

    def reserve(self, needed: int) -> None:
        size, bits = self._grown_sizes(needed)
        if size is not None:
            keys, parent, via = _grown(self.keys, size, 0), _grown(self.parent, size, -1), _grown(self.via, size, -1)
            self.keys, self.parent, self.via = keys, parent, via
        if bits is not None:
            self._new_table(bits)
            _rehash(self.keys, self.count, self.table, self.table_bits, self.ids)

    def repacked(self, keys: np.ndarray) -> None:
        """Take the keys in a new layout and rebuild the table for them."""
        self.keys, self.n_words = keys, keys.shape[1]
        self._new_table(self.table_bits)
        _rehash(self.keys, self.count, self.table, self.table_bits, self.ids)

    def nbytes(self) -> int:
        return self.keys[: self.count].nbytes + self.table_bytes() + 8 * self.count

    def table_bytes(self) -> int:
        return self.table.nbytes + self.ids.nbytes


def _rehash(keys, count, table, table_bits, ids) -> None:
    kernels = kernel.for_states(count)
    with jit.interpreted():
        kernels.rehash(keys, count, table, table_bits, ids)


def _grown(array: np.ndarray, size: int, fill) -> np.ndarray:
    grown = np.full((size,) + array.shape[1:], fill, array.dtype)
    grown[: len(array)] = array
    return grown
