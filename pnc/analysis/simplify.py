"""Query simplification: formulas rewritten with what holds in every run.

Before the net is reduced for them (pnc.analysis.reduce), the properties are
rewritten with facts true at every reachable marking, so that they read
fewer places and transitions (and the reductions may remove more):
- a transition that can never fire (`reduce.may_fire`: a fixpoint from m0
  over the normal input arcs, which over-approximates the firings) is never
  fireable: `fireable(t, u)` drops t, and `fireable()` of none is false;
- a place that no transition which may fire changes keeps its m0 tokens
  (a place never marked among them, with 0): its terms become constants;
- constant folding: a comparison of two constants is true or false, and
  `and` / `or` / `not` fold their constant operands away.
Each rewrite keeps the formula's value at every reachable marking, so every
answer (and witness) of the simplified property is one of the original.
Not folded: bounds (their places only lose nothing by staying visible).
The fixpoint reads only normal input arcs and ignores inhibitor arcs, which
only forbid firings (so it is sound for them); `reduce.refusal` refuses the
other kinds by name, and then nothing is rewritten.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from pnc.model.net import Net
from pnc.model.properties import And, Compare, Fireable, Formula, Linear, Not, Or, Property, Truth

METHOD = "query simplification"

_COMPARE = {"<": int.__lt__, "<=": int.__le__, "==": int.__eq__, "!=": int.__ne__, ">=": int.__ge__,
            ">": int.__gt__}


def simplified(net: Net, properties: list[Property]) -> list[Property]:
    """`properties` with their formulas rewritten (the same objects where
    nothing changed)."""
    from pnc.analysis import reduce

    if reduce.refusal(net) is not None:
        return list(properties)
    constant, dead = fixed(net)
    if not constant and not dead:
        return list(properties)
    found = []
    for prop in properties:
        if not prop.kind.asks_formula:
            found.append(prop)
            continue
        formula = fold(prop.formula, constant, dead)
        found.append(prop if formula == prop.formula else replace(prop, formula=formula))
    return found


def fixed(net: Net) -> tuple[dict[str, int], frozenset[str]]:
    """The places whose tokens never change, with their tokens, and the
    transitions that never fire (`reduce.may_fire`): a place no transition
    that may fire changes keeps its m0."""
    from pnc.analysis import reduce

    _, live = reduce.may_fire(net)
    firing = [net.index_of_transition(t) for t in live]
    changed = net.may_change[firing].any(axis=0) if firing else np.zeros(len(net.places), bool)
    constant = {p: int(m) for p, m, moves in zip(net.places, net.m0, changed) if not moves}
    return constant, frozenset(net.transitions) - live


def fold(formula: Formula, constant: dict[str, int], dead: frozenset[str]) -> Formula:
    """`formula` with the places of `constant` replaced by their tokens, the
    transitions of `dead` never fireable, and its constants folded."""
    if isinstance(formula, Not):
        inner = fold(formula.operand, constant, dead)
        return Truth(not inner.value, span=formula.span) if isinstance(inner, Truth) else replace(formula, operand=inner)
    if isinstance(formula, (And, Or)):
        return _fold_junction(formula, constant, dead)
    if isinstance(formula, Fireable):
        kept = tuple(t for t in formula.transitions if t not in dead)
        if not kept:
            return Truth(False, span=formula.span)
        return formula if kept == formula.transitions else replace(formula, transitions=kept)
    if isinstance(formula, Compare):
        return _fold_compare(formula, constant)
    return formula


def _fold_junction(formula, constant, dead) -> Formula:
    absorbing = isinstance(formula, Or)  # true absorbs an `or`, false an `and`
    parts = []
    for part in (fold(f, constant, dead) for f in formula.operands):
        if isinstance(part, Truth):
            if part.value is absorbing:
                return Truth(absorbing, span=formula.span)
            continue
        parts.append(part)
    if not parts:
        return Truth(not absorbing, span=formula.span)
    if len(parts) == 1:
        return parts[0]
    return replace(formula, operands=tuple(parts))


def _fold_compare(formula: Compare, constant) -> Formula:
    left, right = _substituted(formula.left, constant), _substituted(formula.right, constant)
    if not left.coefficients and not right.coefficients:
        return Truth(_COMPARE[formula.op](left.constant, right.constant), span=formula.span)
    if left == formula.left and right == formula.right:
        return formula
    return replace(formula, left=left, right=right)


def _substituted(term: Linear, constant) -> Linear:
    return Linear(tuple((p, c) for p, c in term.coefficients if p not in constant),
                  term.constant + sum(c * constant[p] for p, c in term.coefficients if p in constant))

