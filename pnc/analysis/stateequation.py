"""The state equation as a linear programme: "not reachable" and place bounds
without a search.

Every marking M reached from m0 by a firing sequence with Parikh vector x
(how often each transition fired) satisfies

    M = m0 + C^T x,    x >= 0 integer,    M >= 0,

C the (T, P) incidence matrix.  So if no integer x >= 0 makes m0 + C^T x a
marking that satisfies a conjunction of linear atoms (pnc.analysis.formulas:
sum(c * M[p]) <= b), no reachable marking satisfies it: EF φ is false (AG ¬φ
true) when that holds for every conjunct of φ's disjunctive normal form.
And max sum(M[P]) over the equation's solutions bounds the places P.

The equation is an over-approximation (a solution need not be reachable: a
transition may have to fire before it is enabled), so it proves only "no"
and upper bounds, never "yes".  Soundness for each kind of arc:
- normal arcs: C is post - pre, the equation above;
- inhibitor arcs only forbid firings: every run of the net is a run of the
  net without them, so the equation of the net without them still holds;
- priorities likewise only forbid firings.
Any other kind (reset arcs: a firing empties a place by an amount C cannot
say) would make the equation wrong: `refusal` names it, and the method is
not used.  Each problem goes to HiGHS (pnc.analysis.lp): the LP relaxation
first (an infeasible relaxation is a proof; it is also the cheap case), then
the integer programme where the relaxation is feasible.  A bound is the
relaxation's maximum, rounded down, tightened by the integer programme's
dual bound (a proven upper bound even when the solver stops at a gap)
unless m0 already meets it.
"""

from __future__ import annotations

import math
import time

import numpy as np

from pnc.model.arcs import ArcKind, unsupported_kinds
from pnc.model.net import Net

#: the arc kinds whose firing rule the state equation over-approximates soundly
HANDLES = frozenset({ArcKind.NORMAL, ArcKind.INHIBITOR})
#: seconds HiGHS may spend on one problem (a problem it does not finish proves nothing)
SECONDS_PER_PROBLEM = 0.5
#: CPU seconds all the problems of one net may take together: past them the
#: equation answers nothing more and the search decides (a formula's DNF can
#: have 64 conjuncts, an MCC file 16 formulas)
SECONDS_PER_NET = 4.0
#: rounding slack of the floating-point solver on integer data
EPS = 1e-6
METHOD = "state equation"


def refusal(net: Net) -> str | None:
    """Why the state equation is not sound for `net` (None: it is): the
    kinds of input arc it uses (pnc.model.arcs) that it does not handle."""
    other = unsupported_kinds(net.compiled.kinds, HANDLES)
    if other:
        return f"the state equation does not handle {', '.join(other)} arcs"
    return None


class StateEquation:
    """The equation of one net, with the problems it answered remembered."""

    METHOD = METHOD

    def __init__(self, net: Net):
        self.net = net
        self.refused = refusal(net)
        self.c_t = np.asarray(net.incidence, np.float64).T  # (P, T): M = m0 + c_t @ x
        self.m0 = np.asarray(net.m0, np.float64)
        self._answers: dict = {}
        self.seconds = 0.0  # CPU time spent on this net's problems

    def infeasible(self, conjunct) -> bool:
        """True when no solution of the equation satisfies every atom of
        `conjunct` (pnc.analysis.formulas.Atom: sum(c * M[p]) <= bound)."""
        if self.refused is not None:
            return False
        key = tuple(sorted((a.places, a.coefficients, a.bound) for a in conjunct))
        if key not in self._answers:
            if self._spent():
                return False
            self._answers[key] = self._timed(self._infeasible, conjunct)
        return self._answers[key]

    def _spent(self) -> bool:
        return self.seconds >= SECONDS_PER_NET

    def _timed(self, solve, argument):
        started = time.process_time()
        try:
            return solve(argument)
        finally:
            self.seconds += time.process_time() - started

    def _infeasible(self, conjunct) -> bool:
        rows, limits = self._rows(conjunct)
        if _solve(rows, limits, None, integral=False) == "infeasible":
            return True
        return _solve(rows, limits, None, integral=True) == "infeasible"

    def maximum(self, places: tuple[int, ...]) -> int | None:
        """An upper bound of sum(M[p] for p in places) over the reachable
        markings (None: the equation allows any value, or no answer in time)."""
        if self.refused is not None:
            return None
        key = ("max", tuple(sorted(places)))
        if key not in self._answers:
            if self._spent():
                return None
            self._answers[key] = self._timed(self._maximum, places)
        return self._answers[key]

    def _maximum(self, places) -> int | None:
        weights = np.zeros(len(self.m0))
        weights[list(places)] = 1.0
        rows, limits = self._rows(())
        objective = -(weights @ self.c_t)  # maximise weights . (m0 + c_t x)
        relaxed = _solve(rows, limits, objective, integral=False)
        if not isinstance(relaxed, float):
            return None  # unbounded even over the reals: so over the integers
        top = math.floor(weights @ self.m0 - relaxed + EPS)
        if top <= weights @ self.m0:
            return top  # m0 meets the relaxation's bound: no integer programme needed
        found = _solve(rows, limits, objective, integral=True)
        if not isinstance(found, float):
            return top
        return min(top, math.floor(weights @ self.m0 - found + EPS))

    def deadlock_free(self, bounds: list[int | None]) -> bool:
        """True when no solution of the equation is a dead marking, so no
        reachable marking is one (False: no proof).  A marking is dead when
        each transition has a reason to be disabled: a normal input arc
        (p, w) with M[p] <= w - 1, or an inhibitor arc (p, w) with M[p] >= w;
        a binary variable per reason chooses it, and an input arc's reason
        needs the place's upper bound `bounds[p]` (its big M: a place with
        none makes no proof)."""
        if self.refused is not None or self._spent():
            return False
        key = ("deadlock", tuple(bounds))
        if key not in self._answers:
            self._answers[key] = self._timed(self._deadlock_free, bounds)
        return self._answers[key]

    def _deadlock_free(self, bounds) -> bool:
        compiled = self.net.compiled
        n_p, n_t = self.c_t.shape
        reasons = []  # (transition, place, weight, is an inhibitor)
        for t in range(n_t):
            mine = [(t, p, w, kind is ArcKind.INHIBITOR) for kind, p, w in compiled.input_arcs(t)]
            if not mine:
                return False  # always enabled: no dead marking at all, which the search sees at m0
            reasons += mine
        if any(not inhibitor and bounds[p] is None for _, p, _, inhibitor in reasons):
            return False
        rows, limits = [np.hstack([-self.c_t, np.zeros((n_p, len(reasons)))])], [self.m0]
        for r, (t, p, w, inhibitor) in enumerate(reasons):
            row = np.zeros(n_t + len(reasons))
            if inhibitor:  # M[p] >= w z:  -c_t[p] x + w z <= m0[p]
                row[:n_t], row[n_t + r], limit = -self.c_t[p], w, self.m0[p]
            else:  # M[p] <= w - 1 + U (1 - z):  c_t[p] x + U z <= w - 1 + U - m0[p]
                top = bounds[p]
                row[:n_t], row[n_t + r], limit = self.c_t[p], top, w - 1 + top - self.m0[p]
            rows.append(row[None, :])
            limits.append(np.array([limit]))
        for t in range(n_t):  # at least one reason per transition: -sum z <= -1
            row = np.zeros(n_t + len(reasons))
            row[[n_t + r for r, reason in enumerate(reasons) if reason[0] == t]] = -1.0
            rows.append(row[None, :])
            limits.append(np.array([-1.0]))
        a, b = np.vstack(rows), np.concatenate(limits)
        upper = np.concatenate([np.full(n_t, np.inf), np.ones(len(reasons))])
        return _solve_bounded(a, b, upper) == "infeasible"

    def _rows(self, conjunct) -> tuple[np.ndarray, np.ndarray]:
        """A_ub x <= b_ub over x: M >= 0 (-c_t x <= m0), and each atom
        a . (m0 + c_t x) <= bound."""
        rows, limits = [-self.c_t], [self.m0]
        for atom in conjunct:
            a = np.zeros(len(self.m0))
            for p, c in zip(atom.places, atom.coefficients):
                a[p] += c
            rows.append((a @ self.c_t)[None, :])
            limits.append(np.array([atom.bound - a @ self.m0]))
        return np.vstack(rows), np.concatenate(limits)


def _solve(rows: np.ndarray, limits: np.ndarray, objective, integral: bool):
    """"infeasible", the minimum (a proven lower bound of the objective: the
    dual bound of an integer programme), or None (unbounded, or stopped)."""
    from pnc.analysis import lp

    cost = np.zeros(rows.shape[1]) if objective is None else objective
    found = lp.minimise(cost, rows, limits, integral=integral, seconds=SECONDS_PER_PROBLEM)
    if found.status == lp.INFEASIBLE:
        return "infeasible"
    if not integral:
        return found.value if found.status == lp.OPTIMAL else None
    if objective is None:
        return None
    if found.dual_bound is not None:
        return found.dual_bound
    return found.value if found.status == lp.OPTIMAL and found.gap == 0 else None


def _solve_bounded(rows: np.ndarray, limits: np.ndarray, upper: np.ndarray):
    """"infeasible" or None: the integer programme A x <= b, 0 <= x <= upper."""
    from pnc.analysis import lp

    cost = np.zeros(rows.shape[1])
    for integral in (False, True):  # the relaxation first: infeasible there is the cheap proof
        if lp.minimise(cost, rows, limits, upper=upper, integral=integral,
                       seconds=SECONDS_PER_PROBLEM).status == lp.INFEASIBLE:
            return "infeasible"
    return None


_EQUATIONS: dict[int, StateEquation] = {}


def of(net: Net) -> StateEquation:
    """The one StateEquation of `net` (the several observers of one analysis
    share its answers)."""
    equation = _EQUATIONS.get(id(net))
    if equation is None or equation.net is not net:
        if len(_EQUATIONS) > 16:
            _EQUATIONS.clear()
        equation = _EQUATIONS[id(net)] = StateEquation(net)
    return equation
