"""The reduced breadth-first search of the partial-order engine, compiled
(numba): per marking, the enabled transitions, a stubborn set among them
(pnc.analysis.engines.por states the rules), the ignoring proviso, and the
visited-state table.

Markings are stored unpacked, one row of `markings` per state (the BFS
queue, numbered in insertion order); a table slot is one uint64, 32 bits
of the marking's hash above its state id + 1 (0 is empty).  Everything the
caller must do between calls (grow the arrays, test the goal, check the
budget, report progress) is returned as a status.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from pnc.analysis import jit, kernel
from pnc.analysis.kernel import LOW32

_mix = jit.compiled(kernel, kernel.KERNELS)._mix  # this module is imported only to run compiled

# statuses of `search`
DONE, ROOM, OVERFLOW = 0, 1, 2
# cursor fields (one int64 array, updated in place)
NEXT, COUNT, N_DEAD = range(3)


@njit(cache=True)
def _hash(row):
    """FNV-style over the counts, then splitmix's finaliser."""
    h = np.uint64(0xCBF29CE484222325)
    for p in range(len(row)):
        h = (h ^ np.uint64(row[p])) * np.uint64(0x100000001B3)
    return _mix(np.uint64(0), h)


@njit(cache=True)
def _find(markings, table, table_bits, row, h) -> int:
    """The state id of `row`, or -(slot + 1) of the empty slot where it goes."""
    mask = np.int64(len(table) - 1)
    slot = np.int64(h >> np.uint64(64 - table_bits))
    tag = h << np.uint64(32)
    while True:
        entry = table[slot]
        if entry == 0:
            return -(slot + 1)
        if (entry & ~LOW32) == tag:
            other = np.int64(entry & LOW32) - 1
            same = True
            for p in range(len(row)):
                if markings[other, p] != row[p]:
                    same = False
                    break
            if same:
                return other
        slot = (slot + 1) & mask


@njit(cache=True)
def rehash(markings, count, table, table_bits) -> None:
    """Fill `table` (empty) with the states 0..count-1."""
    for i in range(count):
        h = _hash(markings[i])
        found = _find(markings, table, table_bits, markings[i], h)
        table[-found - 1] = (h << np.uint64(32)) | np.uint64(i + 1)


class Dependencies(NamedTuple):
    """What the search reads beside the explicit explorer's arcs
    (pnc.analysis.kernel.Arcs: its enabling index and the normal and
    inhibitor inputs), built by pnc.analysis.engines.por._Structure: each
    transition's change of the marking, and the dependency lists: the
    transitions each one can disable or be disabled by (`conflict_*`), and
    per place those that add to it (`raise_*`) and take from it (`lower_*`)."""

    change_ptr: np.ndarray
    change_place: np.ndarray
    change: np.ndarray
    conflict_ptr: np.ndarray
    conflict_t: np.ndarray
    raise_ptr: np.ndarray
    raise_t: np.ndarray
    lower_ptr: np.ndarray
    lower_t: np.ndarray


class Visited(NamedTuple):
    """The states: one marking per row (the BFS queue), the hash table of
    2**table_bits slots, each state's BFS parent and transition."""

    markings: np.ndarray
    table: np.ndarray
    table_bits: int
    parent: np.ndarray
    via: np.ndarray


class Visible(NamedTuple):
    """The transitions a predicate sees, as a mask and as ids; `used` is
    False for the deadlock search (nothing is visible)."""

    mask: np.ndarray
    ids: np.ndarray
    used: bool


@njit(cache=True)
def _enabled(marking, t, in_ptr, in_place, in_weight, inh_ptr, inh_place, inh_weight) -> bool:
    for a in range(in_ptr[t], in_ptr[t + 1]):
        if marking[in_place[a]] < in_weight[a]:
            return False
    for a in range(inh_ptr[t], inh_ptr[t + 1]):
        if marking[inh_place[a]] >= inh_weight[a]:
            return False
    return True


@njit(cache=True)
def _successor(marking, t, successor, change_ptr, change_place, change) -> None:
    successor[:] = marking
    for a in range(change_ptr[t], change_ptr[t + 1]):
        successor[change_place[a]] += change[a]


@njit(cache=True)
def _closure(marking, seed, is_enabled, n_enabled, visible, chosen, work, members, arcs, deps) -> int:
    """The enabled members of the closure of {seed} into `members`; returns
    their number (stops early once every enabled transition is in).
    `work` lists the chosen transitions in the order they were chosen;
    `chosen` is all False on entry and on return."""
    visible_mask, visible_t, use_visible = visible
    in_ptr, in_place, in_weight = arcs.in_ptr, arcs.in_place, arcs.in_weight
    inh_ptr, inh_place, inh_weight = arcs.inh_ptr, arcs.inh_place, arcs.inh_weight
    conflict_ptr, conflict_t, raise_ptr, raise_t = deps.conflict_ptr, deps.conflict_t, deps.raise_ptr, deps.raise_t
    lower_ptr, lower_t = deps.lower_ptr, deps.lower_t
    work[0] = seed
    chosen[seed] = True
    members[0] = seed
    n_work, n_members, top = 1, 1, 0
    added_visible = not use_visible
    while top < n_work and n_members < n_enabled:
        t = work[top]
        top += 1
        for step in range(2):  # what t brings: one or two lists of transitions
            if is_enabled[t] and step == 0:  # every transition it can disable or be disabled by
                source, a, b = conflict_t, conflict_ptr[t], conflict_ptr[t + 1]
            elif is_enabled[t] and not added_visible and visible_mask[t]:  # every visible one
                added_visible = True
                source, a, b = visible_t, 0, len(visible_t)
            elif not is_enabled[t] and step == 0:  # a scapegoat: the fewest that could enable t
                source, a, b = raise_t, 0, 0
                best = 1 << 62
                for arc in range(in_ptr[t], in_ptr[t + 1]):
                    p = in_place[arc]
                    if marking[p] < in_weight[arc] and raise_ptr[p + 1] - raise_ptr[p] < best:
                        source, a, b = raise_t, raise_ptr[p], raise_ptr[p + 1]
                        best = b - a
                for arc in range(inh_ptr[t], inh_ptr[t + 1]):
                    p = inh_place[arc]
                    if marking[p] >= inh_weight[arc] and lower_ptr[p + 1] - lower_ptr[p] < best:
                        source, a, b = lower_t, lower_ptr[p], lower_ptr[p + 1]
                        best = b - a
            else:
                break
            for j in range(a, b):
                u = source[j]
                if not chosen[u]:
                    chosen[u] = True
                    work[n_work] = u
                    n_work += 1
                    if is_enabled[u]:
                        members[n_members] = u
                        n_members += 1
    for j in range(n_work):
        chosen[work[j]] = False
    return n_members


@njit(cache=True)
def search(visited, cursor, last, max_rows, room, dead, seeds, visible, arcs, deps, limit) -> int:
    """Expand states cursor[NEXT] .. last-1 of the reduced graph (with
    `last` < 0: while unexpanded states exist), at most `max_rows`.  Stops
    with ROOM before a state whose successors might not fit in `room`
    states, with OVERFLOW before a successor that would exceed `limit`
    tokens in a place (the markings' dtype)."""
    markings, table, table_bits, parent, via = visited
    by_place_ptr, by_place_t, no_input_t = arcs.by_place_ptr, arcs.by_place_t, arcs.no_input_t
    in_ptr, in_place, in_weight = arcs.in_ptr, arcs.in_place, arcs.in_weight
    inh_ptr, inh_place, inh_weight = arcs.inh_ptr, arcs.inh_place, arcs.inh_weight
    change_ptr, change_place, change = deps.change_ptr, deps.change_place, deps.change
    use_visible = visible.used
    n_t, n_p = len(in_ptr) - 1, markings.shape[1]
    is_enabled = np.zeros(n_t, np.bool_)
    enabled = np.zeros(n_t, np.int64)
    chosen = np.zeros(n_t, np.bool_)
    work = np.zeros(n_t + 1, np.int64)
    members = np.zeros(n_t, np.int64)
    best = np.zeros(n_t, np.int64)
    fire = np.zeros(n_t, np.int64)
    successor = np.zeros(n_p, markings.dtype)
    i, count, n_dead = cursor[NEXT], cursor[COUNT], cursor[N_DEAD]
    stop_at = i + max_rows
    status = DONE
    while i < (count if last < 0 else last) and i < stop_at:
        if count + n_t > room:
            status = ROOM
            break
        marking = markings[i]
        k = 0
        for j in range(len(no_input_t)):
            t = no_input_t[j]
            if _enabled(marking, t, in_ptr, in_place, in_weight, inh_ptr, inh_place, inh_weight):
                enabled[k] = t
                k += 1
        for p in range(n_p):
            if marking[p] > 0:
                for j in range(by_place_ptr[p], by_place_ptr[p + 1]):
                    t = by_place_t[j]
                    if _enabled(marking, t, in_ptr, in_place, in_weight, inh_ptr, inh_place, inh_weight):
                        enabled[k] = t
                        k += 1
        for j in range(1, k):  # ascending transition order: the seeds are the first enabled
            t = enabled[j]
            m = j - 1
            while m >= 0 and enabled[m] > t:
                enabled[m + 1] = enabled[m]
                m -= 1
            enabled[m + 1] = t
        for j in range(k):
            is_enabled[enabled[j]] = True
        if k == 0:
            if n_dead < len(dead):
                dead[n_dead] = i
            n_dead += 1
            i += 1
            continue
        n_best = k + 1
        for s in range(min(seeds, k)):
            n = _closure(marking, enabled[s], is_enabled, k, visible, chosen, work, members, arcs, deps)
            if n < n_best:
                n_best = n
                best[:n] = members[:n]
            if n_best == 1:
                break
        if n_best >= k:
            n_fire = k
            fire[:k] = enabled[:k]
        else:
            n_fire = n_best
            fire[:n_fire] = np.sort(best[:n_fire])
        overflow = False
        for j in range(n_fire):
            for a in range(change_ptr[fire[j]], change_ptr[fire[j] + 1]):
                if marking[change_place[a]] + change[a] > limit:
                    overflow = True
        if use_visible and n_fire < k:  # the ignoring proviso: a visited successor expands everything
            for j in range(n_fire):
                _successor(marking, fire[j], successor, change_ptr, change_place, change)
                if _find(markings, table, table_bits, successor, _hash(successor)) >= 0:
                    n_fire = k
                    fire[:k] = enabled[:k]
                    break
            if n_fire == k:
                for j in range(k):
                    for a in range(change_ptr[fire[j]], change_ptr[fire[j] + 1]):
                        if marking[change_place[a]] + change[a] > limit:
                            overflow = True
        for j in range(k):
            is_enabled[enabled[j]] = False
        if overflow:
            status = OVERFLOW
            break
        for j in range(n_fire):
            t = fire[j]
            _successor(marking, t, successor, change_ptr, change_place, change)
            h = _hash(successor)
            found = _find(markings, table, table_bits, successor, h)
            if found < 0:
                markings[count] = successor
                table[-found - 1] = (h << np.uint64(32)) | np.uint64(count + 1)
                parent[count] = i
                via[count] = t
                count += 1
        i += 1
    cursor[NEXT], cursor[COUNT], cursor[N_DEAD] = i, count, n_dead
    return status
