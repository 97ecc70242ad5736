"""The explicit explorer's inner loop, compiled (numba) once the net is worth
it (pnc.analysis.jit; `for_states`): expand states, and insert their
successors into the visited-state table.

The states are the rows of `keys` (packed markings, see
pnc.analysis.reachability.Layout) numbered in insertion order, so the rows
are the BFS queue: expanding state i appends its new successors at the end,
and a BFS level ends where i catches up with the count of states known when
the level began.

Work goes in chunks of states within one level, each in three passes:
1. every state of the chunk is unpacked once; its enabled transitions are
   found sparsely (only the transitions indexed under a marked input place
   are tested); the successors' keys (key + delta[t]) and their hashes are
   written to a candidate buffer in (state, transition) order;
2. the candidates are scattered by the top bits of their hash into
   partitions, each of which maps onto one small region of the table;
3. the partitions are probed one after the other (linear probing), so the
   table is walked region by region and stays in the cache.  A random probe
   per successor costs a trip to memory (about 80 ns on the shared machine,
   more than the rest of the work on a successor); the two passes over the
   buffer cost a few ns.

Table slots are one uint64.  With one-word keys the slot holds the key
itself (all ones is empty: bit 63 of a key is always 0) and, when state ids
of known successors are wanted, a parallel int32 array holds the ids.  With
longer keys the slot holds 32 bits of the hash above the state id + 1
(0 is empty), and a fingerprint match is confirmed against the stored key.

The probe meets new states in hash order; after each chunk they are
renumbered in the order of the first firing that reaches them, which also
gives them that firing's state as parent: ids, parents and traces are those
of a plain BFS, whatever the hash.  Everything the caller must do between calls (grow the arrays,
widen the fields, report progress, check budgets) is returned as a status.
"""

from __future__ import annotations

import sys
from typing import NamedTuple

import numpy as np

from pnc.analysis import jit

MIX1 = np.uint64(0xBF58476D1CE4E5B9)
MIX2 = np.uint64(0x94D049BB133111EB)
LOW32 = np.uint64(0xFFFFFFFF)
EMPTY_KEY = np.uint64(0xFFFFFFFFFFFFFFFF)
REGION_BITS = 12  # slots per partition of the table: 4096 x 8 bytes

# statuses of `expand`: done; the state budget `room` is reached; a buffer
# (levels, successors) is full; a bit field is too narrow
DONE, ROOM, FULL, OVERFLOW = 0, 1, 2, 3
# cursor fields (one int64 array, updated in place)
NEXT, COUNT, LEVEL_END, N_LEVELS, ROWS, N_SUCC, MAX_SUM = range(7)


def _mix(h, word):
    """One step of the key hash (splitmix64's finaliser over h ^ word).
    Helpers take scalars only: passing an array to a compiled helper costs
    two atomic reference-count updates per call, which tripled the probe."""
    h ^= word
    h ^= h >> np.uint64(30)
    h *= MIX1
    h ^= h >> np.uint64(27)
    h *= MIX2
    h ^= h >> np.uint64(31)
    return h


def empty_table(bits: int, n_words: int) -> np.ndarray:
    return np.full(1 << bits, EMPTY_KEY if n_words == 1 else 0, np.uint64)


def rehash(keys, count, table, table_bits, ids) -> None:
    """Fill `table` (empty, 2**table_bits slots) from keys[:count]."""
    mask = np.int64(len(table) - 1)
    one_word = keys.shape[1] == 1
    for i in range(count):
        h = np.uint64(0)
        for w in range(keys.shape[1]):
            h = _mix(h, keys[i, w])
        slot = np.int64(h >> np.uint64(64 - table_bits))
        if one_word:
            while table[slot] != EMPTY_KEY:
                slot = (slot + 1) & mask
            table[slot] = keys[i, 0]
            if len(ids):
                ids[slot] = i
        else:
            while table[slot] != 0:
                slot = (slot + 1) & mask
            table[slot] = (h << np.uint64(32)) | np.uint64(i + 1)


class Store(NamedTuple):
    """The visited states, as pnc.analysis.statestore.StateStore keeps them: the
    packed keys (one row per state, the BFS queue), the hash table of
    2**table_bits slots, the slots' state ids (one-word keys with the graph
    kept; else empty), and each state's BFS parent and transition."""

    keys: np.ndarray
    table: np.ndarray
    table_bits: int
    ids: np.ndarray
    parent: np.ndarray
    via: np.ndarray


class Packing(NamedTuple):
    """Where each place's count sits in a key (its word, shift and the
    field's capacity), and what each transition adds to a key (`delta`, one
    row of words per transition); pnc.analysis.reachability.Layout."""

    word: np.ndarray
    shift: np.ndarray
    capacity: np.ndarray
    delta: np.ndarray


class Arcs(NamedTuple):
    """The net's arcs as CSR arrays (pnc.analysis.reachability.kernel_arcs):
    each transition with inputs indexed under its rarest input place
    (`by_place_*`; `no_input_t` are the others); its normal inputs rarest
    first, its inhibitor arcs, the places it adds tokens to (`rise_*`) and
    the places its reset arcs empty, with what its normal arc there takes
    (`reset_*`); priorities apply only with `use_priority`."""

    by_place_ptr: np.ndarray
    by_place_t: np.ndarray
    no_input_t: np.ndarray
    in_ptr: np.ndarray
    in_place: np.ndarray
    in_weight: np.ndarray
    inh_ptr: np.ndarray
    inh_place: np.ndarray
    inh_weight: np.ndarray
    priority: np.ndarray
    use_priority: bool
    rise_ptr: np.ndarray
    rise_place: np.ndarray
    rise_amount: np.ndarray
    reset_ptr: np.ndarray
    reset_place: np.ndarray
    reset_taken: np.ndarray


class Tallies(NamedTuple):
    """What a call writes besides the states: each expanded state's
    out-degree, the successor ids (with `record`), the first state of each
    BFS level, the most tokens seen per place, the transitions fired, and
    the places whose bit field was too narrow."""

    degree: np.ndarray
    successors: np.ndarray
    record: bool
    levels: np.ndarray
    place_max: np.ndarray
    fired: np.ndarray
    needed: np.ndarray


class Candidates(NamedTuple):
    """Scratch space for one chunk's successors: their keys, hashes, the
    state and transition of each firing, and the same partitioned by hash
    (`part_edge[position]` is the firing at that position)."""

    keys: np.ndarray
    hash: np.ndarray
    state: np.ndarray
    t: np.ndarray
    part_keys: np.ndarray
    part_hash: np.ndarray
    part_edge: np.ndarray


def _probe(store, count, candidates, hashes, order, n_cand, cand, out, n_succ, born_edge, born_slot) -> int:
    """Pass 3 of `expand`: look every candidate up, in the order given; a new
    key becomes state `count`.  For the states new in this chunk it keeps
    the slot and the first firing (in (state, transition) order) that
    reaches them, with its parent and transition.  The probe is written out
    here, not called: see `_mix`."""
    keys, table, table_bits, ids, parent, via = store
    cand_state, cand_t, successors, record = cand.state, cand.t, out.successors, out.record
    first_new = count
    mask = np.int64(len(table) - 1)
    down = np.uint64(64 - table_bits)
    n_words = keys.shape[1]
    keep_ids = len(ids) > 0
    for position in range(n_cand):
        h = hashes[position]
        slot = np.int64(h >> down)
        state = -1
        found_at = slot
        if n_words == 1:  # the slot holds the key
            key = candidates[position, 0]
            while True:
                entry = table[slot]
                if entry == key:
                    if keep_ids:
                        state = np.int64(ids[slot])
                    break
                if entry == EMPTY_KEY:
                    table[slot] = key
                    if keep_ids:
                        ids[slot] = count
                    keys[count, 0] = key
                    state = count
                    found_at = slot
                    break
                slot = (slot + 1) & mask
        else:  # the slot holds a fingerprint (the hash's low half) and the id
            tag = h << np.uint64(32)
            while True:
                entry = table[slot]
                if entry == 0:
                    for w in range(n_words):
                        keys[count, w] = candidates[position, w]
                    table[slot] = tag | np.uint64(count + 1)
                    state = count
                    found_at = slot
                    break
                if (entry & ~LOW32) == tag:
                    other = np.int64(entry & LOW32) - 1
                    same = True
                    for w in range(n_words):
                        if keys[other, w] != candidates[position, w]:
                            same = False
                            break
                    if same:
                        state = other
                        break
                slot = (slot + 1) & mask
        e = order[position]
        if state == count:
            born_edge[count - first_new] = e
            born_slot[count - first_new] = found_at
            parent[count] = cand_state[e]
            via[count] = cand_t[e]
            count += 1
        elif state >= first_new and e < born_edge[state - first_new]:
            born_edge[state - first_new] = e
            parent[state] = cand_state[e]
            via[state] = cand_t[e]
        if record:
            successors[n_succ + e] = state
    return count


def _renumber(store, first_new, count, out, n_succ, n_cand, born_edge, born_slot, rank, scratch) -> None:
    """Number the states new in a chunk in the order of their first firing,
    as a plain BFS does (the probe met them in hash order): state ids,
    parents and traces do not depend on the hash."""
    keys, table, _, ids, parent, via = store
    successors, record = out.successors, out.record
    n_new = count - first_new
    if n_new < 2:
        return
    for k in range(n_new):
        rank[born_edge[k]] = k
    new_id = born_slot  # reused: the slots are read into the table first
    next_id = first_new
    for e in range(n_cand):
        k = rank[e]
        if k >= 0:
            rank[e] = -1
            born_edge[k] = next_id  # k's new id, for now
            next_id += 1
    n_words = keys.shape[1]
    keep_ids = len(ids) > 0
    for k in range(n_new):
        slot = born_slot[k]
        if n_words == 1:
            if keep_ids:
                ids[slot] = born_edge[k]
        else:
            table[slot] = (table[slot] & ~LOW32) | np.uint64(born_edge[k] + 1)
    for k in range(n_new):  # keys, parents and transitions move to the new ids
        for w in range(n_words):
            scratch[k, w] = keys[first_new + k, w]
    for k in range(n_new):
        new_id[k] = parent[first_new + k]
    for k in range(n_new):
        parent[born_edge[k]] = new_id[k]
    for k in range(n_new):
        new_id[k] = via[first_new + k]
    for k in range(n_new):
        via[born_edge[k]] = new_id[k]
    for k in range(n_new):
        for w in range(n_words):
            keys[born_edge[k], w] = scratch[k, w]
    if record:
        for e in range(n_succ, n_succ + n_cand):
            if successors[e] >= first_new:
                successors[e] = born_edge[successors[e] - first_new]


def expand(store, cursor, last, follow, max_rows, room, packing, arcs, out, cand) -> int:
    """Expand states from cursor[NEXT] on, up to `last` (or, with `follow`,
    while unexpanded states exist), at most `max_rows` of them.  Stops with
    ROOM before a state whose successors might not fit in `room` states;
    with FULL when `out.levels` or the successor buffer is full; with
    OVERFLOW before a state whose successor would leave a bit field
    (`out.needed` marks the places).  The tuples are unpacked into locals
    here: the loops below read plain arrays, as fast as loose arguments."""
    keys, table, table_bits, ids, parent, via = store
    word, shift, capacity, delta = packing
    (by_place_ptr, by_place_t, no_input_t, in_ptr, in_place, in_weight, inh_ptr, inh_place, inh_weight, priority,
     use_priority, rise_ptr, rise_place, rise_amount, reset_ptr, reset_place, reset_taken) = arcs
    degree, successors, record, levels, place_max, fired, needed = out
    cand_keys, cand_hash, cand_state, cand_t, part_keys, part_hash, part_edge = cand
    n_places, n_transitions = len(word), len(in_ptr) - 1
    n_words = keys.shape[1]
    capacity_c = len(cand_t)
    marking = np.zeros(n_places, np.int64)
    enabled = np.zeros(n_transitions, np.int64)
    i, count = cursor[NEXT], cursor[COUNT]
    level_end, n_levels = cursor[LEVEL_END], cursor[N_LEVELS]
    rows, n_succ, max_sum = cursor[ROWS], cursor[N_SUCC], cursor[MAX_SUM]
    status = DONE
    part_bits = max(0, table_bits - REGION_BITS)
    counts = np.zeros((1 << part_bits) + 1, np.int64)
    born_edge = np.empty(capacity_c, np.int64)
    born_slot = np.empty(capacity_c, np.int64)
    rank = np.full(capacity_c, -1, np.int64)
    while status == DONE:
        end = count if follow else last
        if i >= end or rows >= max_rows:
            break
        if i == level_end:  # the first state of a new BFS level
            if n_levels >= len(levels):
                status = FULL
                break
            levels[n_levels] = i
            n_levels += 1
            level_end = count
        if record and n_succ + capacity_c > len(successors):
            status = FULL
            break
        chunk_end = min(end, level_end, i + (max_rows - rows))
        # pass 1: the chunk's successors, in (state, transition) order
        n_cand, first = 0, i
        while i < chunk_end:
            total = 0
            for p in range(n_places):
                value = np.int64((keys[i, word[p]] >> shift[p]) & capacity[p])
                marking[p] = value
                total += value
            k = 0
            for j in range(len(no_input_t)):
                enabled[k] = no_input_t[j]
                k += 1
            for p in range(n_places):
                if marking[p] > 0:
                    for j in range(by_place_ptr[p], by_place_ptr[p + 1]):
                        t = by_place_t[j]
                        ok = True
                        for a in range(in_ptr[t], in_ptr[t + 1]):
                            if marking[in_place[a]] < in_weight[a]:
                                ok = False
                                break
                        if ok:
                            enabled[k] = t
                            k += 1
            if len(inh_place):
                kept = 0
                for j in range(k):
                    t = enabled[j]
                    ok = True
                    for a in range(inh_ptr[t], inh_ptr[t + 1]):
                        if marking[inh_place[a]] >= inh_weight[a]:
                            ok = False
                            break
                    if ok:
                        enabled[kept] = t
                        kept += 1
                k = kept
            if use_priority and k > 1:
                top = priority[enabled[0]]
                for j in range(1, k):
                    top = max(top, priority[enabled[j]])
                kept = 0
                for j in range(k):
                    if priority[enabled[j]] == top:
                        enabled[kept] = enabled[j]
                        kept += 1
                k = kept
            for j in range(1, k):  # ascending transition order, as the dense rule gives
                t = enabled[j]
                m = j - 1
                while m >= 0 and enabled[m] > t:
                    enabled[m + 1] = enabled[m]
                    m -= 1
                enabled[m + 1] = t
            if count + n_cand + k > room or n_cand + k > capacity_c:
                if i == first:
                    status = ROOM
                break
            overflow = False
            for j in range(k):
                t = enabled[j]
                for a in range(rise_ptr[t], rise_ptr[t + 1]):
                    p = rise_place[a]
                    if marking[p] + rise_amount[a] > np.int64(capacity[p]):
                        needed[p] = True
                        overflow = True
            if overflow:
                if i == first:
                    status = OVERFLOW
                break
            for j in range(k):
                t = enabled[j]
                for w in range(n_words):
                    cand_keys[n_cand, w] = keys[i, w] + delta[t, w]
                for a in range(reset_ptr[t], reset_ptr[t + 1]):  # a reset arc: what delta left beyond post goes
                    p = reset_place[a]
                    cand_keys[n_cand, word[p]] -= np.uint64(marking[p] - reset_taken[a]) << shift[p]
                h = np.uint64(0)
                for w in range(n_words):
                    h = _mix(h, cand_keys[n_cand, w])
                cand_hash[n_cand] = h
                cand_state[n_cand] = i
                cand_t[n_cand] = t
                fired[t] = True
                n_cand += 1
            for p in range(n_places):
                if marking[p] > place_max[p]:
                    place_max[p] = marking[p]
            if total > max_sum:
                max_sum = total
            degree[rows] = k
            rows += 1
            i += 1
        if n_cand == 0:
            continue
        # pass 2: partitions by the top bits of the hash (one table region each)
        source_keys, source_hash, order = cand_keys, cand_hash, part_edge
        if part_bits > 0 and n_cand > (4 << part_bits):
            counts[:] = 0
            down = np.uint64(64 - part_bits)
            for e in range(n_cand):
                counts[np.int64(cand_hash[e] >> down) + 1] += 1
            for g in range(1 << part_bits):
                counts[g + 1] += counts[g]
            for e in range(n_cand):
                g = np.int64(cand_hash[e] >> down)
                position = counts[g]
                counts[g] = position + 1
                part_edge[position] = e
                part_hash[position] = cand_hash[e]
                for w in range(n_words):
                    part_keys[position, w] = cand_keys[e, w]
            source_keys, source_hash = part_keys, part_hash
        else:
            for e in range(n_cand):
                part_edge[e] = e
        # pass 3: probe, region by region
        first_new = count
        count = _probe(store, count, source_keys, source_hash, order, n_cand, cand, out, n_succ, born_edge,
                       born_slot)
        _renumber(store, first_new, count, out, n_succ, n_cand, born_edge, born_slot, rank, part_keys)
        if record:
            n_succ += n_cand
    cursor[NEXT], cursor[COUNT] = i, count
    cursor[LEVEL_END], cursor[N_LEVELS] = level_end, n_levels
    cursor[ROWS], cursor[N_SUCC], cursor[MAX_SUM] = rows, n_succ, max_sum
    return status


#: the kernels, helpers first (the order pnc.analysis.jit compiles them in)
KERNELS = ("_mix", "rehash", "_probe", "_renumber", "expand")
#: below this many states the kernels run interpreted: loading numba and the
#: cached machine code costs more than interpreting them for that long (about
#: 1.5 s of CPU; interpreted, a state costs some microseconds per place and
#: transition, so wide nets get fewer: `interpreted_states`)
INTERPRETED_STATES = 2_000
INTERPRETED_WORK = 40_000  # states x (places + transitions): at most some 0.2 s interpreted


def interpreted_states(n_places: int, n_transitions: int) -> int:
    """How many states a net of this width explores interpreted."""
    return min(INTERPRETED_STATES, max(64, INTERPRETED_WORK // max(1, n_places + n_transitions)))


def for_states(states: int, interpret_below: int | None = None):
    """The kernels (a namespace of `KERNELS`) to use on a store of `states`
    states: this module's plain functions below the threshold (unless they
    are compiled already), their compiled versions from there on."""
    module = sys.modules[__name__]
    limit = INTERPRETED_STATES if interpret_below is None else interpret_below
    if states < limit and not jit.is_compiled(module):
        return module
    return jit.compiled(module, KERNELS)
