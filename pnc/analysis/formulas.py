"""Property formulas compiled against a flat net, for the engines.

`compile_formula(formula, net)` gives a `CompiledFormula`:
- `holds(marking_t, fireable=None) -> (n,) bool` for a batch of markings in
  the explorer's layout ((P, n), one row per place).  `fireable` is the
  explorer's own fireable matrix (n, T), or its (rows, ts) pairs, when it has one (so
  `fireable(t)` and `deadlock` mean exactly what the explorer fires,
  priorities included); without it the net's rule is evaluated here.
- `places`: every place the formula reads, the input and inhibitor places
  behind each `fireable(t)` included (a transition is *visible* for partial
  order reduction iff it changes one of them);
- `nnf()`: the formula in negation normal form over linear atoms
  `sum(c_p * M[p]) <= k` (`fireable(t)` expanded into its enabling
  conditions), and `fold(algebra)`: that form walked with an engine's own
  `true/false/atom/and_/or_` callbacks, e.g. to build a decision diagram.
`compile_value(places, net)` is the integer counterpart for `bound(...)`.
pnc.model.properties defines the formulas; pnc.analysis.engines.base.Predicate is the protocol.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np

from pnc.analysis.reachability import EnablingRule
from pnc.model.net import Net, priority_filter
from pnc.model.properties import (
    And, Compare, Deadlock, Fireable, Formula, Not, Or, Truth, children, places_read, transitions_read,
)


# --------------------------------------------------------------------------
# Negation normal form over linear atoms: the symbolic form


@dataclass(frozen=True)
class Atom:
    """sum(coefficients[i] * M[places[i]]) <= bound."""

    places: tuple[int, ...]
    coefficients: tuple[int, ...]
    bound: int


@dataclass(frozen=True)
class AllOf:
    parts: tuple  # of Atom | AllOf | AnyOf | bool


@dataclass(frozen=True)
class AnyOf:
    parts: tuple


class Algebra(Protocol):
    """What `fold` needs from an engine (sets of markings, BDDs, ...)."""

    def true(self): ...
    def false(self): ...
    def atom(self, atom: Atom): ...
    def and_(self, parts: list): ...
    def or_(self, parts: list): ...


def fold(node, algebra: Algebra):
    if node is True:
        return algebra.true()
    if node is False:
        return algebra.false()
    if isinstance(node, Atom):
        return algebra.atom(node)
    parts = [fold(p, algebra) for p in node.parts]
    return algebra.and_(parts) if isinstance(node, AllOf) else algebra.or_(parts)


def _atom(terms: dict[int, int], op: str, k: int):
    """`sum(terms) op k` as atoms `... <= bound` (== and != need two)."""
    places = tuple(sorted(terms))
    up = tuple(terms[p] for p in places)
    down = tuple(-c for c in up)
    if not places:  # a constant comparison
        return bool({"<": 0 < k, "<=": 0 <= k, "==": 0 == k, "!=": 0 != k, ">=": 0 >= k, ">": 0 > k}[op])
    if op == "<=":
        return Atom(places, up, k)
    if op == "<":
        return Atom(places, up, k - 1)
    if op == ">=":
        return Atom(places, down, -k)
    if op == ">":
        return Atom(places, down, -k - 1)
    if op == "==":
        return AllOf((Atom(places, up, k), Atom(places, down, -k)))
    return AnyOf((Atom(places, up, k - 1), Atom(places, down, -k - 1)))


def _enabled_node(net: Net, t: int):
    parts = [Atom((int(p),), (-1,), -int(net.pre[t, p])) for p in np.flatnonzero(net.pre[t])]
    parts += [Atom((int(p),), (1,), int(net.inhibit[t, p]) - 1) for p in np.flatnonzero(net.inhibit[t])]
    return AllOf(tuple(parts)) if parts else True


def negate(node):
    """The normal form of not node."""
    if isinstance(node, bool):
        return not node
    if isinstance(node, Atom):  # not (a <= k)  ==  -a <= -k - 1
        return Atom(node.places, tuple(-c for c in node.coefficients), -node.bound - 1)
    return (AnyOf if isinstance(node, AllOf) else AllOf)(tuple(negate(p) for p in node.parts))


def _simplify(kind, parts):
    unit, zero = (True, False) if kind is AllOf else (False, True)
    kept = []
    for part in parts:
        if part is zero:
            return zero
        if part is not unit:
            kept.extend(part.parts if isinstance(part, kind) else [part])
    if not kept:
        return unit
    return kept[0] if len(kept) == 1 else kind(tuple(kept))


# --------------------------------------------------------------------------
# The compiled formula


@dataclass(frozen=True, eq=False)
class CompiledFormula:
    formula: Formula
    net: Net
    places: frozenset[int]
    transitions: frozenset[int]
    _cache: dict = field(default_factory=dict, repr=False)

    def holds(self, marking_t: np.ndarray, fireable: np.ndarray | None = None, batch: "Batch | None" = None):
        """(n,) bool; `batch` shares one batch's fireable sets between formulas."""
        if "plan" not in self._cache:
            self._cache["plan"] = _plan(self.formula, self.net)
        return (batch or Batch(self.net, marking_t, fireable)).value(self._cache["plan"])

    def nnf(self):
        """The formula as AllOf/AnyOf/Atom/bool (module docstring)."""
        if "nnf" not in self._cache:
            self._cache["nnf"] = self._nnf(self.formula, positive=True)
        return self._cache["nnf"]

    def fold(self, algebra: Algebra):
        return fold(self.nnf(), algebra)

    def _nnf(self, f: Formula, positive: bool):
        if isinstance(f, Not):
            return self._nnf(f.operand, not positive)
        if isinstance(f, (And, Or)):
            kind = AllOf if isinstance(f, And) == positive else AnyOf
            return _simplify(kind, [self._nnf(g, positive) for g in f.operands])
        if isinstance(f, Truth):
            return f.value == positive
        if isinstance(f, Compare):
            terms, k = _difference(f, self.net)
            node = _atom(terms, f.op, k)
            return node if positive else negate(node)
        if isinstance(f, Fireable):
            node = _simplify(AnyOf, [_fireable_node(self.net, self.net.index_of_transition(t))
                                     for t in f.transitions])
            return node if positive else negate(node)
        assert isinstance(f, Deadlock), f
        node = _simplify(AnyOf, [_enabled_node(self.net, t) for t in range(len(self.net.transitions))])
        return negate(node) if positive else node


def _difference(f: Compare, net: Net) -> tuple[dict[int, int], int]:
    """`left op right` as `sum(terms) op k`."""
    terms: dict[int, int] = {}
    for linear, sign in ((f.left, 1), (f.right, -1)):
        for place, c in linear.coefficients:
            p = net.index_of_place(place)
            terms[p] = terms.get(p, 0) + sign * c
    return {p: c for p, c in terms.items() if c}, f.right.constant - f.left.constant


def _fireable_node(net: Net, t: int):
    """Enabled, and (classical priorities) no enabled transition of a higher priority."""
    enabled = _enabled_node(net, t)
    higher = np.flatnonzero(net.priority > net.priority[t])
    return _simplify(AllOf, [enabled, *(negate(_enabled_node(net, int(u))) for u in higher)])


# --------------------------------------------------------------------------
# Evaluation on a batch: the formula with every name resolved to an index (a plan)


def _plan(f: Formula, net: Net):
    if isinstance(f, Truth):
        return ("truth", f.value)
    if isinstance(f, Not):
        return ("not", _plan(f.operand, net))
    if isinstance(f, (And, Or)):
        return ("and" if isinstance(f, And) else "or", [_plan(g, net) for g in f.operands])
    if isinstance(f, Compare):
        terms, k = _difference(f, net)
        places = np.array(sorted(terms), np.int64)
        return ("compare", _COMPARE[f.op], places, np.array([terms[p] for p in places], np.int64), k)
    if isinstance(f, Fireable):
        return ("fireable", np.array([net.index_of_transition(t) for t in f.transitions], np.int64))
    assert isinstance(f, Deadlock), f
    return ("deadlock",)


class Batch:
    """One batch of markings ((P, n)); its fireable sets ((T, n), one row per
    transition) are computed once, when first asked, from what the caller
    gives: an (n, T) matrix, the explorer's (rows, ts) pairs, or nothing."""

    def __init__(self, net: Net, marking_t: np.ndarray, fireable: np.ndarray | None = None):
        self.net, self.marking_t = net, marking_t
        self._given = fireable
        self._fireable_t = None

    def fireable_t(self) -> np.ndarray:
        if self._fireable_t is None and isinstance(self._given, tuple):  # the explorer's (rows, ts) pairs
            rows, ts = self._given
            self._fireable_t = np.zeros((len(self.net.transitions), self.marking_t.shape[1]), bool)
            self._fireable_t[ts, rows] = True
        if self._fireable_t is None:
            fireable = self._given
            if fireable is None:
                enabled = EnablingRule.of(self.net).enabled_t(np.ascontiguousarray(self.marking_t, dtype=np.int64))
                fireable = priority_filter(self.net, np.ascontiguousarray(enabled.T))
            self._fireable_t = np.ascontiguousarray(fireable.T)
        return self._fireable_t

    def value(self, plan) -> np.ndarray:
        kind = plan[0]
        if kind == "truth":
            return np.full(self.marking_t.shape[1], plan[1])
        if kind == "not":
            return ~self.value(plan[1])
        if kind in ("and", "or"):
            combine: Callable = np.logical_and if kind == "and" else np.logical_or
            result = self.value(plan[1][0])
            for part in plan[1][1:]:
                result = combine(result, self.value(part))
            return result
        if kind == "compare":
            _, compare, places, coefficients, k = plan
            if len(places) == 1 and coefficients[0] == 1:
                return compare(self.marking_t[places[0]].astype(np.int64), k)
            total = coefficients @ self.marking_t[places].astype(np.int64) if len(places) else \
                np.zeros(self.marking_t.shape[1], np.int64)
            return compare(total, k)
        if kind == "fireable":
            return self.fireable_t()[plan[1]].any(axis=0)
        return ~self.fireable_t().any(axis=0)


_COMPARE = {"<": np.less, "<=": np.less_equal, "==": np.equal, "!=": np.not_equal,
            ">=": np.greater_equal, ">": np.greater}


def compile_formula(formula: Formula, net: Net) -> CompiledFormula:
    transitions = {net.index_of_transition(t) for t in transitions_read(formula)}
    if _reads_deadlock(formula):
        transitions = set(range(len(net.transitions)))
    if net.priority.any():  # fireable(t) also reads the transitions that preempt it
        transitions |= {int(u) for t in list(transitions) for u in np.flatnonzero(net.priority > net.priority[t])}
    places = {net.index_of_place(p) for p in places_read(formula)}
    for t in transitions:
        places |= {int(p) for p in np.flatnonzero(net.pre[t] | net.inhibit[t])}
    return CompiledFormula(formula, net, frozenset(places), frozenset(transitions))


def _reads_deadlock(formula: Formula) -> bool:
    return isinstance(formula, Deadlock) or any(_reads_deadlock(f) for f in children(formula))


@dataclass(frozen=True, eq=False)
class CompiledValue:
    """sum(M[p] for p in places): the term a `bound(...)` maximises."""

    places: tuple[int, ...]

    def value(self, marking_t: np.ndarray) -> np.ndarray:
        if not self.places:
            return np.zeros(marking_t.shape[1], np.int64)
        return marking_t[list(self.places)].astype(np.int64).sum(axis=0)


def compile_value(places, net: Net) -> CompiledValue:
    return CompiledValue(tuple(dict.fromkeys(net.index_of_place(p) for p in places)))


# --------------------------------------------------------------------------
# The engines' predicate protocol (pnc.analysis.engines.base.Predicate)


class Predicate:
    """A state formula as pnc.analysis.engines asks for it: by names, over an
    engine's batch view (`view.n`, `view.tokens(place)`, `view.fireable(t)`)
    or its symbolic atoms (`atoms.linear({place: c}, op, k)`,
    `atoms.fireable(t)`, `atoms.true`, `atoms.false`, with & | ~)."""

    def __init__(self, formula: Formula, net: Net):
        self.formula, self.net, self.all_transitions = formula, net, net.transitions
        self.places = frozenset(places_read(formula))
        self.transitions = frozenset(net.transitions) if _reads_deadlock(formula) else \
            frozenset(transitions_read(formula))

    def negated(self) -> "Predicate":
        """not φ: what `search` looks for to refute AG φ."""
        return Predicate(Not(self.formula), self.net)

    def evaluate(self, view) -> np.ndarray:
        return self._walk(self.formula, _ViewAlgebra(view))

    def symbolic(self, atoms):
        return self._walk(self.formula, atoms)

    def _walk(self, f: Formula, atoms):
        if isinstance(f, Truth):
            return atoms.true if f.value else atoms.false
        if isinstance(f, Not):
            return ~self._walk(f.operand, atoms)
        if isinstance(f, (And, Or)):
            result = self._walk(f.operands[0], atoms)
            for g in f.operands[1:]:
                result = (result & self._walk(g, atoms)) if isinstance(f, And) else (result | self._walk(g, atoms))
            return result
        if isinstance(f, Compare):
            terms: dict[str, int] = {}
            for linear, sign in ((f.left, 1), (f.right, -1)):
                for place, c in linear.coefficients:
                    terms[place] = terms.get(place, 0) + sign * c
            return atoms.linear({p: c for p, c in terms.items() if c}, f.op, f.right.constant - f.left.constant)
        names = f.transitions if isinstance(f, Fireable) else self.all_transitions
        result = atoms.false
        for name in names:
            result = result | atoms.fireable(name)
        return result if isinstance(f, Fireable) else ~result


class _ViewAlgebra:
    """Evaluates the atoms on an engine's batch view (numpy bool arrays)."""

    def __init__(self, view):
        self.view = view
        self.true, self.false = np.ones(view.n, bool), np.zeros(view.n, bool)

    def linear(self, terms: dict[str, int], op: str, k: int) -> np.ndarray:
        total = np.zeros(self.view.n, np.int64)
        for place, c in terms.items():
            total += c * np.asarray(self.view.tokens(place), np.int64)
        return _COMPARE[op](total, k)

    def fireable(self, transition: str) -> np.ndarray:
        return np.asarray(self.view.fireable(transition), bool)
