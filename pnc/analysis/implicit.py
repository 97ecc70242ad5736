"""Implicit places, found by a linear programme over the state equation.

A place p is *implicit* when it never is the only reason a transition is
disabled: at every reachable marking, each transition that the other places
let fire finds enough tokens on p too.  Removing it then keeps every run of
the net, so the reachable markings seen on the other places, which
transitions are enabled there, and the deadlocks all stay as they are (the
state count does not: markings that differ only on p merge).

The sufficient condition (Colom and Silva's structurally implicit places, as
TAPAAL's verifypn and ITS-Tools use it): weights y >= 0 on the other places
with

    (a) y . C[:, t] <= C[p, t]                        for every transition t,
    (b) y . Pre[:, t] + m0[p] - y . m0 >= Pre[p, t]   for every t that reads p,

C the incidence (post - pre) and Pre the normal input arcs, places by
transitions.  By (a), M[p] - y . M never decreases along a firing, so at
every reachable M it is at least m0[p] - y . m0.  Where t is enabled by the
others, M >= Pre[:, t] on them, so M[p] >= y . M + m0[p] - y . m0 >=
y . Pre[:, t] + m0[p] - y . m0 >= Pre[p, t] by (b): t finds its tokens on p.

Arc kinds: inhibitor arcs on the other places only forbid firings, so (a)
still holds along every run and (b) only needs the normal arcs: handled.  An
inhibitor arc on p itself would be lost with p: such a p is never a
candidate.  Reset arcs break (a) (a reset takes what C cannot say) and are
refused by the caller (pnc.analysis.reduce.refusal) by name.

Two searches for y, cheapest first.  y on one place q (k times a
neighbour's tokens: the copies, complements and scaled twins that most
implicit places of real nets are): (a) and (b) are then bounds on k alone,
solved exactly in fractions, with no solver.  y on all the places: the
linear programme, by HiGHS (pnc.analysis.lp), only on nets of
`PROGRAMME_MIN_PLACES` places or more: on the smaller nets of
tests/data/mcc the programmes (up to 0.5 s of CPU a formula file) cost more
than the search they shortened (bench/README.md).  HiGHS computes in floating point, so a y it
returns is a proof only after (a) and (b) are checked again in exact
rational arithmetic (`_holds`): a rounding error can lose a removal but never
make one.
"""

from __future__ import annotations

import time
from fractions import Fraction

import numpy as np

#: CPU seconds the programmes of one net may take together (past them no more place is tried)
SECONDS_PER_NET = 1.0
#: seconds HiGHS may spend on one place's programme
SECONDS_PER_PLACE = 0.2
#: the largest denominator of the rational y a float solution is read as
DENOMINATOR = 10_000
#: the fewest places of a net on which the linear programme is tried (below it: one-place y only)
PROGRAMME_MIN_PLACES = 200


def implicit_places(pre: np.ndarray, post: np.ndarray, m0: np.ndarray, candidates, *,
                    seconds: float = SECONDS_PER_NET) -> list[int]:
    """The places among `candidates` (indices into the (T, P) matrices `pre`
    and `post`) that are implicit, each one in the net where the ones found
    before it are already removed (two copies of a place are each implicit
    because of the other: only one of them may go); no more are tried after
    `seconds` of CPU."""
    incidence = (post - pre).T.astype(np.int64)  # (P, T)
    inputs = pre.T.astype(np.int64)
    touches = (incidence != 0) | (inputs != 0)
    programme = len(m0) >= PROGRAMME_MIN_PLACES
    kept = np.ones(len(m0), bool)
    found: list[int] = []
    started = time.process_time()
    for p in candidates:
        if time.process_time() - started > seconds:
            break
        kept[p] = False
        weights = _one_place(p, kept, touches, incidence, inputs, m0)
        if weights is None and programme:
            weights = _weights(p, kept, incidence, inputs, m0)
        if weights is not None and _holds(p, weights, incidence, inputs, m0):
            found.append(p)
        else:
            kept[p] = True
    return found


def _one_place(p, kept, touches, incidence, inputs, m0) -> dict[int, Fraction] | None:
    """y = k on one kept neighbour q of p (or y = 0), k >= 0 exact: each
    constraint of (a) and (b) is a . k <= b, an upper bound on k where a > 0
    and a lower one where a < 0."""
    readers = np.flatnonzero(inputs[p])
    need = inputs[p, readers] - m0[p]                       # (b): k (m0[q] - Pre[q, t]) <= m0[p] - Pre[p, t]
    if (need <= 0).all() and (incidence[p] >= 0).all():
        return {}                                           # y = 0: p never drops below what it must give
    for q in np.flatnonzero(kept & touches[:, touches[p]].any(axis=1)).tolist():
        a = np.concatenate([incidence[q], m0[q] - inputs[q, readers]])
        b = np.concatenate([incidence[p], -need])
        if (b[a == 0] < 0).any():
            continue
        low = max((Fraction(int(bb), int(aa)) for aa, bb in zip(a, b) if aa < 0), default=Fraction(0))
        high = min((Fraction(int(bb), int(aa)) for aa, bb in zip(a, b) if aa > 0), default=None)
        low = max(low, Fraction(0))
        if high is None or low <= high:
            return {q: low} if low > 0 else {}
    return None


def _weights(p, kept, incidence, inputs, m0) -> dict[int, Fraction] | None:
    """y over all the kept places, from the linear programme (None: none
    found), read as small fractions (checked exactly after)."""
    from pnc.analysis import lp

    others = np.flatnonzero(kept)
    readers = np.flatnonzero(inputs[p])
    rows_a = incidence[others].T                                        # y . C[:, t] <= C[p, t]
    rows_b = m0[others][None, :] - inputs[others][:, readers].T        # y . (m0 - Pre[:, t]) <= m0[p] - Pre[p, t]
    limits = np.concatenate([incidence[p], m0[p] - inputs[p, readers]])
    found = lp.minimise(np.ones(len(others)), np.vstack([rows_a, rows_b]), limits, seconds=SECONDS_PER_PLACE)
    if found.status != lp.OPTIMAL:
        return None
    weights = {int(q): Fraction(float(v)).limit_denominator(DENOMINATOR) for q, v in zip(others, found.x) if v > 1e-12}
    return {q: w for q, w in weights.items() if w > 0}


def _holds(p, weights: dict[int, Fraction], incidence, inputs, m0) -> bool:
    """(a) and (b) in exact arithmetic for y = `weights` (place -> y[q] > 0)."""
    for t in range(incidence.shape[1]):
        if sum(w * int(incidence[q, t]) for q, w in weights.items()) > int(incidence[p, t]):
            return False
    start = int(m0[p]) - sum(w * int(m0[q]) for q, w in weights.items())
    for t in np.flatnonzero(inputs[p]).tolist():
        if sum(w * int(inputs[q, t]) for q, w in weights.items()) + start < int(inputs[p, t]):
            return False
    return True
