"""Structural results: minimal semi-positive P- and T-invariants (Farkas),
conservativeness, and place bounds that follow from the invariants.

A P-invariant is y >= 0, y != 0 with C y = 0 (C[t, p] = post - pre): the
weighted token sum y . M is the same in every reachable marking, whatever
fires, so `y . M <= y . m0` bounds every place in its support.  This holds
for inhibitor arcs, priorities and run-time guards too, because it is a
property of each single firing.  A T-invariant is x >= 0 with x C = 0: a
firing count vector that reproduces the marking.

The Farkas algorithm eliminates one column at a time, combining rows of
opposite sign; rows whose support contains another row's support are not
minimal and are dropped.  It can blow up, so the number of rows is capped:
past the cap the result says `complete=False` (and the bounds it gives are
still valid, just maybe not all found).

An arc whose take depends on the marking (a kind that is not `linear` in
`pnc.model.arcs`: a reset arc) breaks every weighted token sum, so on a net
with such arcs (`Net.linear` false) no invariant is claimed: the results are
empty and incomplete, and conservativeness is unknown.
"""

from __future__ import annotations

from dataclasses import dataclass
import time

import numpy as np

from pnc.model.net import Net

MAX_ROWS = 2000
#: the Farkas algorithm's work cap, in matrix cells visited (each column's elimination reads every row):
#: about 2 s of CPU at the 3.5e8 cells/s measured here (NeoElection-PT-3's 972 places need 1.5e9).  A cap
#: of work, not of time, so that the invariants (and every structural bound from them) do not depend on
#: the machine's load
MAX_CELLS = 700_000_000
_MAX_COEFFICIENT = 1 << 40


@dataclass(frozen=True)
class Invariants:
    vectors: tuple[tuple[int, ...], ...]  # each over places (P-) or transitions (T-)
    complete: bool                         # False: the row cap stopped the algorithm


def _normalise(rows: np.ndarray) -> np.ndarray:
    """Each row divided by the gcd of its entries."""
    divisor = np.gcd.reduce(rows, axis=1) if rows.shape[1] else np.ones(len(rows), np.int64)
    return rows // np.maximum(divisor, 1)[:, None]


def _unique_rows(rows: np.ndarray) -> np.ndarray:
    """The distinct rows in ascending lexicographic order (np.unique(rows,
    axis=0), without its structured-dtype sort and its import of numpy.ma)."""
    if len(rows) < 2:
        return rows
    ordered = rows[np.lexsort(rows.T[::-1])]
    fresh = np.ones(len(ordered), bool)
    fresh[1:] = (ordered[1:] != ordered[:-1]).any(axis=1)
    return ordered[fresh]


def _supports(rows: np.ndarray, width: int) -> np.ndarray:
    """The identity part's supports as packed bit rows (R, words) uint8."""
    return np.packbits(rows[:, -width:] != 0, axis=1)


def _drop_non_minimal(old: np.ndarray, new: np.ndarray, width: int) -> np.ndarray:
    """Old rows are minimal among themselves; keep the new rows whose support
    contains no other row's, and the old rows that contain no new row's."""
    if len(new) == 0:
        return old
    new = _unique_rows(new)
    s_old, s_new = _supports(old, width), _supports(new, width)
    keep_new = np.ones(len(new), bool)
    keep_old = np.ones(len(old), bool)
    for i in range(len(new)):
        mine = s_new[i]
        if len(old) and ((s_old & mine) == s_old).all(axis=1).any():
            keep_new[i] = False  # an old row's support is inside this one
            continue
        inside = ((s_new & mine) == s_new).all(axis=1) & keep_new
        inside[i] = False
        if inside.any():
            keep_new[i] = False
            continue
        keep_old &= ~((s_old & mine) == mine).all(axis=1)
    return np.concatenate([old[keep_old], new[keep_new]], axis=0)


def _next_column(rows: np.ndarray, remaining: list[int]) -> int:
    """The column whose elimination creates the fewest rows (a classic
    heuristic; the first such in `remaining`)."""
    values = rows[:, remaining]
    pos, neg = (values > 0).sum(axis=0), (values < 0).sum(axis=0)
    return remaining[int(np.argmin(pos * neg - pos - neg))]


def farkas(matrix: np.ndarray, max_rows: int = MAX_ROWS, seconds: float | None = None,
           max_cells: int | None = MAX_CELLS) -> Invariants:
    """Minimal semi-positive y with y @ matrix = 0 (matrix: (n, m) integer).
    Stops with complete=False past `max_rows` rows, `max_cells` cells visited
    or a caller's `seconds` (wall time; None: no clock)."""
    deadline = time.perf_counter() + (float("inf") if seconds is None else seconds)
    n, m = matrix.shape
    rows = np.concatenate([np.asarray(matrix, np.int64), np.eye(n, dtype=np.int64)], axis=1)
    remaining = [c for c in range(m) if rows[:, c].any()]
    cells = 0
    while remaining:
        cells += rows.size
        if max_cells is not None and cells > max_cells:
            return Invariants(_vectors(rows, n), False)  # (the rows already done with every column)
        column = _next_column(rows, remaining)
        remaining.remove(column)
        values = rows[:, column]
        positive, negative = np.flatnonzero(values > 0), np.flatnonzero(values < 0)
        zero = rows[values == 0]
        if len(positive) * len(negative) + len(zero) > max_rows or time.perf_counter() > deadline:
            return Invariants(_vectors(zero, n), False)
        new = np.zeros((0, rows.shape[1]), np.int64)
        if len(positive) and len(negative):
            a = rows[positive][:, None, :] * (-values[negative])[None, :, None]
            b = rows[negative][None, :, :] * values[positive][:, None, None]
            new = _normalise((a + b).reshape(-1, rows.shape[1]))
            if np.abs(new).max() > _MAX_COEFFICIENT:
                return Invariants(_vectors(zero, n), False)
        rows = _drop_non_minimal(zero, new, n)
    return Invariants(_vectors(rows, n), True)


def _vectors(rows: np.ndarray, n: int) -> tuple[tuple[int, ...], ...]:
    found = {tuple(int(v) for v in row[-n:]) for row in rows if (row[:-n] == 0).all() and row[-n:].any()}
    return tuple(sorted(found, reverse=True))


#: what the invariants of a net that is not linear are: none proven (see the module docstring)
NONE_PROVEN = Invariants((), False)


def p_invariants(net: Net, max_rows: int = MAX_ROWS, seconds: float | None = None) -> Invariants:
    return farkas(net.incidence.T, max_rows, seconds) if net.linear else NONE_PROVEN


def t_invariants(net: Net, max_rows: int = MAX_ROWS, seconds: float | None = None) -> Invariants:
    return farkas(net.incidence, max_rows, seconds) if net.linear else NONE_PROVEN


def invariant_bounds(net: Net, invariants: Invariants) -> list[int | None]:
    """Per place: min over invariants y with y[p] > 0 of floor(y . m0 / y[p])."""
    bounds: list[int | None] = [None] * len(net.places)
    m0 = [int(v) for v in net.m0]
    for y in invariants.vectors:
        total = sum(c * m for c, m in zip(y, m0))
        for p, coefficient in enumerate(y):
            if coefficient > 0:
                bound = total // coefficient
                bounds[p] = bound if bounds[p] is None else min(bounds[p], bound)
    return bounds


def conservativeness(net: Net, invariants: Invariants) -> tuple[bool | None, bool]:
    """(conservative: some positive invariant covers every place, strictly
    conservative: the plain token count never changes)."""
    if not net.linear:
        return None, False
    strictly = not net.incidence.sum(axis=1).any()
    covered = np.zeros(len(net.places), bool)
    for y in invariants.vectors:
        covered |= np.asarray(y) > 0
    if covered.all() or strictly:
        return True, strictly
    # a place outside every minimal invariant is outside every invariant
    return (False if invariants.complete else None), strictly


def inhibitor_bounds(net: Net) -> list[int | None]:
    """Per place p: if every transition that adds tokens to p (C[t, p] > 0) is
    inhibited by p with some weight w_t, p never holds more than
    max(m0[p], max_t (w_t - 1 + C[t, p] + sum over the other transitions u of post[u, p])).
    None where some producer is not inhibited by p.

    Why, in the timed semantics (where tokens leave at the start and arrive
    at the completion, and a transition fires one at a time): let A be p's
    tokens plus the deposits into p still in flight.  Only a start changes A,
    by C[t, p], exactly as an atomic firing would; so A only grows when a
    producer starts, which it does only while p < w_t.  At that moment the
    deposits in flight are at most those of the other transitions, one
    firing each, whatever they are: a transition that takes a token from p
    and gives it back (a read arc) lowers p while it fires and lets a
    producer in, and its token comes back on top.  p <= A, so the bound holds
    for the atomic runs, the simulator and the generated counters alike."""
    bounds: list[int | None] = []
    incidence = net.incidence  # a property that computes post - pre: once, not per place
    for p in range(len(net.places)):
        producers = np.flatnonzero(incidence[:, p] > 0)
        weights = net.inhibit[producers, p]
        if (weights == 0).any():
            bounds.append(None)
            continue
        if producers.size == 0:
            bounds.append(int(net.m0[p]))
            continue
        deposits = int(net.post[:, p].sum())
        worst = max(int(w) - 1 + int(incidence[t, p]) + deposits - int(net.post[t, p])
                    for t, w in zip(producers, weights))
        bounds.append(max(int(net.m0[p]), worst))
    return bounds


def structural_bounds(net: Net, invariants: Invariants) -> tuple[list[int | None], list[str | None]]:
    """The smaller of the P-invariant and the inhibitor bound of each place,
    and which rule gave it ("p-invariant" | "inhibitor" | None)."""
    bounds, reasons = [], []
    for by_invariant, by_inhibitor in zip(invariant_bounds(net, invariants), inhibitor_bounds(net)):
        candidates = [(b, why) for b, why in ((by_invariant, "p-invariant"), (by_inhibitor, "inhibitor"))
                      if b is not None]
        best = min(candidates, default=(None, None))
        bounds.append(best[0])
        reasons.append(best[1])
    return bounds, reasons
