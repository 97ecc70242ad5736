"""How many firings can be in flight at once: a bound from P-invariants.

In the timed semantics a firing takes its input tokens when it starts and
gives its outputs when it completes, so the net runs as its start/complete
split: one `busy_t` place per transition holds the firings of t in flight.
For a P-invariant y of the net (y . C = 0, y >= 0), every start moves
y . pre_t from the marking into busy_t and every completion moves it back:

    y . M  +  sum_t (y . pre_t) * busy_t  =  y . m0      in every reachable state.

Tokens pushed into input places change nothing here, because the invariants
are those of the net with a free feeder per input place, which are zero on
the input places.  So the transitions with y . pre_t > 0 cannot have more
firings in flight than the most of them whose y . pre_t fit into y . m0,
and each transition has at most one firing in flight (semantics.md).  The
bound below covers transitions with invariants greedily and counts every
other transition once; it holds for guards, priorities and inhibitors too,
since they only remove behaviour.
"""

from __future__ import annotations

import numpy as np

from pnc.analysis.invariants import Invariants
from pnc.model.net import Net


def _fitting(needs: list[int], budget: int) -> int:
    """The most of `needs` whose sum fits in `budget` (smallest first)."""
    count, total = 0, 0
    for need in sorted(needs):
        if total + need > budget:
            break
        count, total = count + 1, total + need
    return count


def max_in_flight(net: Net, invariants: Invariants, transitions: int) -> int:
    """A sound upper bound on the firings in flight at once, counting the
    first `transitions` transitions of `net` (the others are its feeders)."""
    groups = []
    for vector in invariants.vectors:
        y = np.array(vector, dtype=np.int64)
        needs = net.pre[:transitions] @ y
        groups.append(({t: int(needs[t]) for t in np.flatnonzero(needs)}, int(net.m0 @ y)))
    covered: set[int] = set()
    total = 0
    while True:
        best = None
        for needs, budget in groups:
            members = [t for t in needs if t not in covered]
            cap = _fitting([needs[t] for t in members], budget)
            if members and (best is None or len(members) - cap > best[0]):
                best = (len(members) - cap, members, cap)
        if best is None or best[0] <= 0:
            break
        covered |= set(best[1])
        total += best[2]
    return max(1, total + transitions - len(covered))
