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

from pnc.errors import NO_SPAN, Diagnostic, PncError, Span

#: comparison operators of `Compare`, and what each becomes under `not`
NEGATED = {"<": ">=", "<=": ">", "==": "!=", "!=": "==", ">=": "<", ">": "<="}


class PropertyKind:
    """A kind of property: one subclass per kind, one instance each (`AG`,
    `EF`, `BOUND`), and everything that differs between kinds declared on
    it: what it asks (`asks_formula`), which question of the engines
    answers it (`question`, pnc.analysis.engines.QUESTIONS says which
    engines answer which), the Model Checking Contest's element for it
    (`mcc`), its text in the DSL and what its answers mean in a report.
    `str(kind)` is its DSL keyword, as JSON and the reports write it; code
    asks the kind, never compares its keyword.  A new kind (LTL, CTL) is a
    new subclass here, its grammar rule, and the engines' entry point its
    `question` names (docs/where-to-change-what.md)."""

    keyword: str
    asks_formula: bool = True
    question: str = "reachability"
    mcc: tuple[str, ...] = ()

    def __str__(self) -> str:
        return self.keyword

    __repr__ = __str__

    def __reduce__(self):
        return kind_of, (self.keyword,)  # unpickled, a kind is the one instance again

    def text(self, prop: "Property", name: Callable[[str], str]) -> str:
        raise NotImplementedError

    def meaning(self, value, places: int) -> str:
        """A decided answer `value` in words, for a reader who does not read CTL."""
        raise NotImplementedError

    def colour(self, value) -> str:
        """A decided answer's colour in the HTML report: "yes" good news, "no" bad, "" neither."""
        return ""

    def doubtful(self, value) -> bool:
        """Whether the answer may come from behaviour an over-approximation
        (a module's skeleton) adds: a marking found, or the tokens unbounded."""
        return False


class Reachability(PropertyKind):
    """A temporal operator over a state formula φ that one search for a
    marking decides: the search looks for `target(φ)`; finding one gives
    `when_found`, a complete search that finds none `not when_found`."""

    when_found: bool
    holding: str      # meaning(True)
    failing: str      # meaning(False)

    def target(self, formula, negate):
        """What the search looks for, in any form of φ with its `negate`."""
        return formula if self.when_found else negate(formula)

    def invariant(self, formula, negate):
        """The formula every marking satisfies when no target is reachable."""
        return negate(formula) if self.when_found else formula

    def value(self, found: bool) -> bool:
        """The answer once a complete search found (True) or did not find (False) a target."""
        return found if self.when_found else not found

    @property
    def possibly(self) -> str:
        """A found target's answer when the search ran on an over-approximation."""
        return "possibly true" if self.when_found else "possibly false"

    def text(self, prop: "Property", name: Callable[[str], str]) -> str:
        return f"{self} {show(prop.formula, name)}"

    def meaning(self, value, places: int) -> str:
        return self.holding if value else self.failing

    def doubtful(self, value) -> bool:
        return value is self.when_found


class Always(Reachability):
    """AG φ: φ holds in every reachable marking (an invariant)."""

    keyword, when_found = "AG", False
    mcc = ("all-paths", "globally")
    holding, failing = "holds in every reachable marking", "violated in a reachable marking"

    def colour(self, value) -> str:
        return "yes" if value else "no"


class Eventually(Reachability):
    """EF φ: some reachable marking satisfies φ (a question: true is no fault)."""

    keyword, when_found = "EF", True
    mcc = ("exists-path", "finally")
    holding, failing = "some reachable marking satisfies it", "no reachable marking satisfies it"


class Bound(PropertyKind):
    """bound(P): the most tokens the places P hold together in a reachable
    marking (an int, or "omega"), answered by the engines' upper bound."""

    keyword = "bound"
    asks_formula = False
    question = "bound"
    mcc = ("place-bound",)

    def text(self, prop: "Property", name: Callable[[str], str]) -> str:
        return f"bound({', '.join(name(p) for p in prop.places)})"

    def meaning(self, value, places: int) -> str:
        if value == "omega":
            return "the tokens grow without bound"
        together = " together" if places > 1 else ""
        return f"never more than {value} token{'s' if value != 1 else ''}{together} in a reachable marking"

    def colour(self, value) -> str:
        return "no" if value == "omega" else "yes"

    def doubtful(self, value) -> bool:
        return value == "omega"


AG, EF, BOUND = Always(), Eventually(), Bound()
#: every kind by its DSL keyword
KINDS: dict[str, PropertyKind] = {kind.keyword: kind for kind in (AG, EF, BOUND)}


def kind_of(keyword: "str | PropertyKind") -> PropertyKind:
    """The kind a keyword names (a PropertyKind stays itself)."""
    if isinstance(keyword, PropertyKind):
        return keyword
    try:
        return KINDS[keyword]
    except KeyError:
        raise ValueError(f"no property kind {keyword!r} (kinds: {', '.join(KINDS)})") from None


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
    kind: PropertyKind                 # a keyword of KINDS is taken for its kind
    formula: Formula | None = None     # a kind that asks_formula (AG, EF)
    places: tuple[str, ...] = ()       # bound
    span: Span = NO_SPAN
    module: str | None = None          # declared in this module (checked in its scope too)
    description: str = ""
    #: "both": asked of the untimed and the timed semantics (the DSL); "untimed": of the
    #: classical atomic semantics only (the MCC defines its formulas on it)
    semantics: str = "both"

    def __post_init__(self):
        object.__setattr__(self, "kind", kind_of(self.kind))

    def text(self, name: Callable[[str], str] | None = None) -> str:
        """The property's body in the DSL's syntax (after `property NAME:`)."""
        return self.kind.text(self, name or quoted)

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


def check_unique(properties: list[Property]) -> None:
    """Each property's name once (an error at the second, with a note at the first)."""
    seen: dict[str, Span] = {}
    for prop in properties:
        if prop.name in seen:
            raise PncError([Diagnostic("error", f"property '{prop.name}' is declared twice", prop.span),
                            Diagnostic("note", "first declared here", seen[prop.name])])
        seen[prop.name] = prop.span
