"""The Model Checking Contest's XML formulas -> `pnc.model.properties.Property`s.

`pnc analyse NET --properties FILE.xml` reads the formula files of the MCC's
ReachabilityCardinality, ReachabilityFireability, UpperBounds (and
ReachabilityDeadlock) examinations: a `<property-set>` of `<property>`
elements, each with an `<id>` and a `<formula>` in the MCC's property
language (https://mcc.lip6.fr/, "property language"):

    <exists-path><finally> φ </finally></exists-path>      EF φ
    <all-paths><globally> φ </globally></all-paths>        AG φ
    <place-bound> <place>p</place>... </place-bound>      bound(p, ...)

with φ built from negation, conjunction, disjunction, exclusive-disjunction,
implication, equivalence, true, false, deadlock, is-fireable (a set of
transitions: one of them may fire) and the integer comparisons integer-le,
-lt, -eq, -ne, -ge, -gt over integer-constant, tokens-count (a sum over
places), integer-sum, integer-difference and integer-product (by constants).
Places and transitions are named by their PNML ids (`aliases` maps them to
the model's names when those differ).  Anything else is an error at its
line: a formula pnc cannot check is never silently skipped.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path
from typing import Mapping

from pnc.errors import Span, did_you_mean, error
from pnc.frontend.load import looks_like_pnml
from pnc.frontend.pnml import pnml_names
from pnc.model import Model
from pnc.model.properties import (
    KINDS, And, Compare, Deadlock, Fireable, Formula, Linear, Not, Or, Property, PropertyKind, Truth, check_unique,
)

#: formulas nested deeper than this are refused (the checkers walk formulas recursively)
MAX_FORMULA_DEPTH = 100
#: the most nodes a formula may have once implication, equivalence and exclusive-disjunction are
#: written with and/or/not: each equivalence doubles its operands, so 18 nested ones in 1 KB of
#: XML would be 2^18 copies
MAX_FORMULA_NODES = 10_000
INT64_MAX = 2 ** 63 - 1

COMPARISONS = {"integer-le": "<=", "integer-lt": "<", "integer-eq": "==", "integer-ne": "!=",
               "integer-ge": ">=", "integer-gt": ">"}
#: the property kinds by their MCC elements (a path quantifier and a temporal operator, or place-bound)
MCC_KINDS = {kind.mcc: kind for kind in KINDS.values() if kind.mcc}
QUANTIFIERS = {mcc[0] for mcc, kind in MCC_KINDS.items() if kind.asks_formula}  # a kind may have no MCC element


def read_properties(path: str | Path, model: Model, aliases: Mapping[str, str] | None = None) -> list[Property]:
    """Every property of an MCC formula file, checked against `model`."""
    path = Path(path)
    root, lines = _parse(path)
    reader = _Reader(str(path), lines, model, aliases or {})
    if _local(root.tag) != "property-set":
        raise error(f"expected an MCC <property-set>, found <{_local(root.tag)}>", reader.span(root))
    found = [reader.property(element) for element in root if _local(element.tag) == "property"]
    if not found:
        raise error("no <property> in this MCC formula file", reader.span(root))
    return found


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _parse(path: Path) -> tuple[ET.Element, dict[int, int]]:
    """The XML tree and each element's start line (fed line by line, as pnc.frontend.pnml does)."""
    parser = ET.XMLPullParser(events=("start",))
    lines: dict[int, int] = {}
    root = None
    try:
        with path.open("rb") as handle:
            for number, line in enumerate(handle, start=1):
                parser.feed(line)
                for _event, element in parser.read_events():
                    root = element if root is None else root
                    lines.setdefault(id(element), number)
            parser.close()
    except ET.ParseError as problem:
        line, column = problem.position
        raise error(f"not well-formed XML: {problem}", Span(str(path), line, column + 1)) from None
    except OSError as problem:
        raise error(f"cannot read {path}: {problem.strerror}", Span(str(path), 0, 0)) from None
    if root is None:
        raise error("expected an MCC <property-set>, found an empty file", Span(str(path), 1, 1))
    return root, lines


class _Reader:
    def __init__(self, file: str, lines: dict[int, int], model: Model, aliases: Mapping[str, str]):
        self.file, self.lines, self.aliases = file, lines, aliases
        self.places = {p.name for p in model.places}
        self.transitions = {t.name for t in model.transitions}

    def span(self, element: ET.Element) -> Span:
        return Span(self.file, self.lines.get(id(element), 0), 1)

    def _children(self, element: ET.Element) -> list[ET.Element]:
        return [c for c in element if _local(c.tag) != "description"]

    def _only_child(self, element: ET.Element) -> ET.Element:
        inner = self._children(element)
        if len(inner) != 1:
            raise error(f"expected one element inside <{_local(element.tag)}>, found {len(inner)}",
                        self.span(element))
        return inner[0]

    # ---- properties
    def property(self, element: ET.Element) -> Property:
        ident = element.find("{*}id")
        if ident is None or not (ident.text or "").strip():
            raise error("expected an <id> in this <property>", self.span(element))
        formula = element.find("{*}formula")
        if formula is None:
            raise error("expected a <formula> in this <property>", self.span(element))
        description = element.find("{*}description")
        name = ident.text.strip()
        kind, body, places = self._quantified(self._only_child(formula))
        if body is not None and _expanded_size(body, {}) > MAX_FORMULA_NODES:
            raise error(f"the formula of '{name}' has more than {MAX_FORMULA_NODES:,} terms once its "
                        "implications, equivalences and exclusive-disjunctions are expanded", self.span(element),
                        "nested <equivalence> doubles its operands at each level")
        return Property(name, kind, body, places, self.span(element), semantics="untimed",
                        description=(description.text or "").strip() if description is not None else "")

    def _quantified(self, element: ET.Element) -> tuple[PropertyKind, Formula | None, tuple[str, ...]]:
        tag = _local(element.tag)
        kind = MCC_KINDS.get((tag,))
        if kind is not None and not kind.asks_formula:
            return kind, None, tuple(self._name(p, self.places, "place") for p in self._children(element))
        inner = self._only_child(element) if tag in QUANTIFIERS else None
        kind = MCC_KINDS.get((tag, _local(inner.tag) if inner is not None else ""))
        if kind is None:
            shown = f"<{tag}>" + (f"<{_local(inner.tag)}>" if inner is not None else "")
            raise error(f"pnc checks EF, AG and place-bound formulas, not {shown}", self.span(element),
                        "the examinations ReachabilityCardinality, ReachabilityFireability, UpperBounds "
                        "and ReachabilityDeadlock use only these")
        return kind, self.formula(self._only_child(inner)), ()

    # ---- state formulas
    def formula(self, element: ET.Element, depth: int = 1) -> Formula:
        tag, span = _local(element.tag), self.span(element)
        if depth > MAX_FORMULA_DEPTH:
            raise error(f"nesting deeper than {MAX_FORMULA_DEPTH} levels in a formula", span)
        inner = self._children(element)
        deeper = depth + 1
        if tag in ("true", "false"):
            return Truth(tag == "true", span=span)
        if tag == "deadlock":
            return Deadlock(span=span)
        if tag == "negation":
            return Not(self.formula(self._only_child(element), deeper), span=span)
        if tag in ("conjunction", "disjunction"):
            return (And if tag == "conjunction" else Or)(tuple(self.formula(c, deeper) for c in inner), span=span)
        if tag in ("exclusive-disjunction", "implication", "equivalence"):
            return self._derived(tag, [self.formula(c, deeper) for c in inner], element)
        if tag == "is-fireable":
            return Fireable(tuple(self._name(t, self.transitions, "transition") for t in inner), span=span)
        if tag in COMPARISONS:
            if len(inner) != 2:
                raise error(f"expected two integer expressions in <{tag}>, found {len(inner)}", span)
            return Compare(COMPARISONS[tag], self.integer(inner[0], deeper), self.integer(inner[1], deeper), span=span)
        raise error(f"unknown element <{tag}> in a state formula", span,
                    did_you_mean(tag, ["negation", "conjunction", "disjunction", "is-fireable", "deadlock",
                                       *COMPARISONS]))

    def _derived(self, tag: str, operands: list[Formula], element: ET.Element) -> Formula:
        span = self.span(element)
        if len(operands) != 2:
            raise error(f"expected two operands in <{tag}>, found {len(operands)}", span)
        a, b = operands
        if tag == "implication":
            return Or((Not(a, span=span), b), span=span)
        same = Or((And((a, b), span=span), And((Not(a, span=span), Not(b, span=span)), span=span)), span=span)
        return same if tag == "equivalence" else Not(same, span=span)

    # ---- integer expressions
    def integer(self, element: ET.Element, depth: int = 1) -> Linear:
        """An integer expression; every constant and coefficient, also of a sum or product, in int64."""
        term = self._integer(element, depth)
        if any(abs(v) > INT64_MAX for v in (term.constant, *(c for _, c in term.coefficients))):
            raise error(f"<{_local(element.tag)}> is out of range: its numbers must fit in int64 "
                        f"(at most {INT64_MAX:,})", self.span(element))
        return term

    def _integer(self, element: ET.Element, depth: int) -> Linear:
        tag, span = _local(element.tag), self.span(element)
        if depth > MAX_FORMULA_DEPTH:
            raise error(f"nesting deeper than {MAX_FORMULA_DEPTH} levels in a formula", span)
        inner = self._children(element)
        if tag == "integer-constant":
            text = (element.text or "").strip()
            if not (text.lstrip("+-").isdigit() and len(text) <= 40):
                shown = text if len(text) <= 40 else text[:37] + "..."
                raise error(f"expected an integer in <integer-constant>, found {shown!r}", span)
            return Linear((), int(text))
        if tag == "tokens-count":
            return Linear.of((self._name(p, self.places, "place"), 1) for p in inner)
        if tag in ("integer-sum", "integer-difference") and inner:
            terms = [self.integer(c, depth + 1) for c in inner]
            total = terms[0]
            for term in terms[1:]:
                total = total.plus(term, 1 if tag == "integer-sum" else -1)
            return total
        if tag == "integer-product" and inner:
            return self._product([self.integer(c, depth + 1) for c in inner], span)
        raise error(f"unknown element <{tag}> in an integer expression", span,
                    did_you_mean(tag, ["integer-constant", "tokens-count", "integer-sum", "integer-difference"]))

    def _product(self, factors: list[Linear], span: Span) -> Linear:
        product = Linear((), 1)
        for factor in factors:
            if product.coefficients and factor.coefficients:
                raise error("a product of two token counts is not linear; pnc checks linear formulas", span)
            product = factor.times(product.constant) if not product.coefficients else product.times(factor.constant)
        return product

    def _name(self, element: ET.Element, known: set[str], what: str) -> str:
        text = (element.text or "").strip()
        if _local(element.tag) != what:
            raise error(f"expected <{what}>, found <{_local(element.tag)}>", self.span(element))
        name = self.aliases.get(text, text)
        if name not in known:
            raise error(f"unknown {what} '{text}' in the formula", self.span(element), did_you_mean(text, known))
        return name


def attach_properties(model: Model, model_path: str | Path, files: list[str]) -> Model:
    """`model` with the properties of MCC formula `files` added (`--properties`).
    A PNML net's formulas name elements by their PNML ids."""
    if not files:
        return model
    path = Path(model_path)
    aliases = pnml_names(path) if path.is_file() and looks_like_pnml(path) else {}
    added = [prop for file in files for prop in read_properties(file, model, aliases)]
    check_unique(list(model.properties) + added)
    return replace(model, properties=model.properties + tuple(added))


def _expanded_size(formula: Formula, seen: dict[int, int]) -> int:
    """Nodes of `formula` written out as a tree (operands shared by an expansion counted each
    time), computed over the shared graph, so in time linear in its XML."""
    key = id(formula)
    if key not in seen:
        operands = (formula.operand,) if isinstance(formula, Not) else getattr(formula, "operands", ())
        seen[key] = 1 + sum(_expanded_size(f, seen) for f in operands)
    return seen[key]

