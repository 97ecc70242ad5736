"""Property formulas: the questions a user asks of a net (docs/analysis.md, "Properties").

A `Property` is one of
    AG φ        φ holds in every reachable marking (an invariant);
    EF φ        some reachable marking satisfies φ;
    bound(P)    the largest number of tokens the places P hold together, over
                every reachable marking (an integer, or unbounded).
φ is a state formula: and/or/not over comparisons of linear token sums
(`tokens(a) + 2*tokens(b) <= 3`), `fireable(t, ...)` (one of the transitions
may fire) and `deadlock` (none may fire).  The DSL (`property NAME: AG ...;`)
and the Model Checking Contest's XML formulas (pnc.frontend.mcc) both read
into these types; pnc.analysis.formulas evaluates them on batches of markings.
Names are place and transition names of the model, resolved and checked by
the reader; every node keeps the span of its text.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Callable

from pnc.errors import NO_SPAN, Span

#: comparison operators of `Compare`, and what each becomes under `not`
NEGATED = {"<": ">=", "<=": ">", "==": "!=", "!=": "==", ">=": "<", ">": "<="}
KINDS = ("AG", "EF", "bound")


@dataclass(frozen=True)
class Linear:
    """sum(c * tokens(p)) + constant: an integer term of a comparison."""

    coefficients: tuple[tuple[str, int], ...] = ()  # (place, c), each place once, c != 0
    constant: int = 0

    @staticmethod
    def of(terms, constant: int = 0) -> "Linear":
        """Sum up (place, c) pairs: repeated places add, zero coefficients vanish."""
        total: dict[str, int] = {}
        for place, c in terms:
            total[place] = total.get(place, 0) + c
        return Linear(tuple((p, c) for p, c in total.items() if c), constant)

    def plus(self, other: "Linear", sign: int = 1) -> "Linear":
        return Linear.of(list(self.coefficients) + [(p, sign * c) for p, c in other.coefficients],
                         self.constant + sign * other.constant)

    def times(self, k: int) -> "Linear":
        return Linear.of([(p, k * c) for p, c in self.coefficients], k * self.constant)

    @property
    def places(self) -> tuple[str, ...]:
        return tuple(p for p, _ in self.coefficients)

    def text(self, name: Callable[[str], str]) -> str:
        parts = [("" if c == 1 else "-" if c == -1 else f"{c} * ") + f"tokens({name(p)})"
                 for p, c in self.coefficients]
        if self.constant or not parts:
            parts.append(str(self.constant))
        return " + ".join(parts).replace("+ -", "- ")

    def __str__(self) -> str:
        return self.text(quoted)


@dataclass(frozen=True)
class Formula:
    span: Span = field(default=NO_SPAN, kw_only=True, compare=False)


@dataclass(frozen=True)
class Truth(Formula):
    value: bool


@dataclass(frozen=True)
class Not(Formula):
    operand: Formula


@dataclass(frozen=True)
class And(Formula):
    operands: tuple[Formula, ...]


@dataclass(frozen=True)
class Or(Formula):
    operands: tuple[Formula, ...]


@dataclass(frozen=True)
class Compare(Formula):
    op: str  # one of NEGATED
    left: Linear
    right: Linear


@dataclass(frozen=True)
class Fireable(Formula):
    """Some transition of `transitions` may fire (MCC's is-fireable of a set)."""

    transitions: tuple[str, ...]


@dataclass(frozen=True)
class Deadlock(Formula):
    """No transition may fire."""


@dataclass(frozen=True)
class Property:
    name: str
    kind: str                          # "AG" | "EF" | "bound"
    formula: Formula | None = None     # AG / EF
    places: tuple[str, ...] = ()       # bound
    span: Span = NO_SPAN
    module: str | None = None          # declared in this module (checked in its scope too)
    description: str = ""
    #: "both": asked of the untimed and the timed semantics (the DSL); "untimed": of the
    #: classical atomic semantics only (the MCC defines its formulas on it)
    semantics: str = "both"

    def text(self, name: Callable[[str], str] | None = None) -> str:
        """The property's body in the DSL's syntax (after `property NAME:`)."""
        name = name or quoted
        if self.kind == "bound":
            return f"bound({', '.join(name(p) for p in self.places)})"
        return f"{self.kind} {show(self.formula, name)}"

    def __str__(self) -> str:
        return self.text()


_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")


def quoted(name: str) -> str:
    """A place or transition name as the DSL writes it."""
    return name if _PLAIN.match(name) else f"'{name}'"


def places_read(formula: Formula) -> set[str]:
    """The places a formula's token terms read (not those behind fireable)."""
    if isinstance(formula, Compare):
        return set(formula.left.places) | set(formula.right.places)
    return set().union(*(places_read(f) for f in children(formula)))


def transitions_read(formula: Formula) -> set[str]:
    if isinstance(formula, Fireable):
        return set(formula.transitions)
    return set().union(*(transitions_read(f) for f in children(formula)))


def children(formula: Formula) -> tuple[Formula, ...]:
    if isinstance(formula, Not):
        return (formula.operand,)
    if isinstance(formula, (And, Or)):
        return formula.operands
    return ()


def show(formula: Formula, name: Callable[[str], str] = quoted) -> str:
    """The formula in the DSL's syntax (for reports, error messages and the printer)."""
    if isinstance(formula, Truth):
        return "true" if formula.value else "false"
    if isinstance(formula, Not):
        return f"not {_operand(formula.operand, name)}"
    if isinstance(formula, (And, Or)):
        word = " and " if isinstance(formula, And) else " or "
        return word.join(_operand(f, name) for f in formula.operands)
    if isinstance(formula, Compare):
        return f"{formula.left.text(name)} {formula.op} {formula.right.text(name)}"
    if isinstance(formula, Fireable):
        return f"fireable({', '.join(name(t) for t in formula.transitions)})"
    assert isinstance(formula, Deadlock), formula
    return "deadlock"


def _operand(formula: Formula, name) -> str:
    text = show(formula, name)
    return f"({text})" if isinstance(formula, (And, Or, Compare)) else text
