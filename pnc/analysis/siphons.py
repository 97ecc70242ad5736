"""Deadlock-freedom from siphons and traps (Commoner's argument), without a search.

A *trap* Q is a set of places that every transition taking a token from Q
puts a token back into: once Q holds a token it holds one in every later
marking (a firing that empties one place of Q refills another).  So a trap
marked at m0 is marked in every reachable marking.

At a dead marking M of a net whose input arcs all have weight 1, every
transition has an input place that is empty: the empty places D = {p :
M[p] = 0} meet the preset of every transition (so D is a siphon), and D
contains no trap marked at m0.  Hence when no set of places meets every
preset without containing a marked trap, no reachable marking is dead.

The search for such a set is an integer programme over a binary per place
(each transition's preset holds a chosen place; at least one place), solved
by HiGHS (pnc.analysis.lp), with cuts: for a solution D, the largest
trap Q inside D (a fixpoint: drop each place an output transition of which
puts nothing back into what is left); Q marked at m0 excludes every D that
contains Q (the empty places of a dead reachable marking never do), and the
programme is solved again; Q unmarked is a set the argument cannot exclude,
and there is no proof.  Infeasible: the net is deadlock-free.

Arc kinds: normal arcs of weight 1 on the inputs (any weight on the
outputs).  An input arc of weight w > 1 disables with tokens left, an
inhibitor arc disables without an empty input place, and a reset arc empties
a trap: `refusal` names them and the method is not used.  Priorities and
guards only forbid firings, which creates no dead marking where none is
(a marking is dead when no transition is enabled, whatever the priorities).
"""

from __future__ import annotations

import time

import numpy as np

from pnc.model.arcs import ArcKind, unsupported_kinds
from pnc.model.net import Net

#: the arc kinds of the argument (normal input arcs of weight 1 only)
HANDLES = frozenset({ArcKind.NORMAL})
METHOD = "siphons and traps"
#: cuts (marked traps) tried before giving up
MAX_CUTS = 200
#: seconds HiGHS may spend on one programme (one it does not finish proves nothing)
SECONDS_PER_PROBLEM = 0.5
#: CPU seconds all the programmes of one net may take together
SECONDS_PER_NET = 1.0


def refusal(net: Net) -> str | None:
    """Why the argument does not hold for `net` (None: it does)."""
    other = unsupported_kinds(net.compiled.kinds, HANDLES)
    if other:
        return f"the siphon-trap argument does not handle {', '.join(other)} arcs"
    if (np.asarray(net.pre) > 1).any():
        return "the siphon-trap argument does not handle input arcs of weight above 1"
    return None


def largest_trap(net: Net, places: np.ndarray) -> np.ndarray:
    """The largest trap inside the set `places` (bool per place)."""
    takes, gives = np.asarray(net.pre) > 0, np.asarray(net.post) > 0
    trap = np.asarray(places, bool).copy()
    while True:
        leaks = ~(gives[:, trap].any(axis=1))  # transitions that put nothing back into the trap
        dropped = trap & takes[leaks].any(axis=0)
        if not dropped.any():
            return trap
        trap &= ~dropped


_PROOFS: dict[int, tuple[Net, bool]] = {}


def deadlock_free(net: Net) -> bool:
    """True when the argument proves that no reachable marking is dead (False:
    no proof); asked again of the same net, the answer it gave."""
    known = _PROOFS.get(id(net))
    if known is None or known[0] is not net:
        if len(_PROOFS) > 16:
            _PROOFS.clear()
        known = _PROOFS[id(net)] = (net, _search(net))
    return known[1]


def _search(net: Net) -> bool:
    if refusal(net) is not None:
        return False
    takes = np.asarray(net.pre) > 0
    if len(net.transitions) == 0:
        return False  # m0 itself is dead
    if not takes.any(axis=1).all():
        return True  # a transition with no input place is always enabled
    rows = [takes.astype(np.float64)]           # each preset holds a chosen place: row . d >= 1
    lower = [np.ones(len(net.transitions))]
    upper = [np.full(len(net.transitions), np.inf)]
    m0 = np.asarray(net.m0)
    started = time.process_time()
    for _ in range(MAX_CUTS):
        if time.process_time() - started > SECONDS_PER_NET:
            return False
        chosen = _solve(np.vstack(rows), np.concatenate(lower), np.concatenate(upper))
        if chosen is None:
            return False
        if chosen is True:
            return True
        trap = largest_trap(net, chosen)
        if not trap.any() or not m0[trap].any():
            return False  # a set the argument cannot exclude
        rows.append(trap.astype(np.float64)[None, :])  # not all of the marked trap Q: sum over Q <= |Q| - 1
        lower.append(np.array([-np.inf]))
        upper.append(np.array([trap.sum() - 1.0]))
    return False


def _solve(rows: np.ndarray, lower: np.ndarray, upper: np.ndarray):
    """True when no binary d satisfies lower <= rows d <= upper; the places of
    a smallest solution (bool per place) otherwise; None when HiGHS stops."""
    from pnc.analysis import lp

    n = rows.shape[1]
    found = lp.minimise(np.ones(n), rows, upper, lower=lower, upper=np.ones(n), integral=True,
                        seconds=SECONDS_PER_PROBLEM)
    if found.status == lp.INFEASIBLE:
        return True
    if found.status != lp.OPTIMAL or found.x is None:
        return None
    return found.x > 0.5
