"""`property NAME: AG ...;` declarations -> checked `pnc.model.properties.Property`s.

A property reads the marking only: token sums (`tokens(p)`, integer
constants, `+`, `-`, multiplication by a constant), comparisons, `fireable(t,
...)`, `deadlock`, `true`/`false`, `and`/`or`/`not`.  It cannot read the
run-time variables: the analysis works on the P/T skeleton, where they do not
exist.  Every mistake is an error at its own spot, with a "did you mean".
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.errors import PncError, Span, did_you_mean, error
from pnc.model import BOOL, INT, Binary, Call, Conditional, Expr, Literal, Name, Now, TokenCount, Unary
from pnc.model.properties import And, Compare, Deadlock, Fireable, Formula, Linear, Not, Or, Property, Truth
from pnc.frontend.syntax import DecimalLiteral, FireableRef, PropertyDecl

COMPARISONS = {"<", "<=", "==", "!=", ">=", ">"}
READS = "a property reads the marking: tokens(p), fireable(t), deadlock, integer constants"


@dataclass(frozen=True)
class PropertyScope:
    """What the names of one property may mean."""

    places: frozenset[str]
    transitions: frozenset[str]
    constants: dict[str, Literal]
    variables: frozenset[str] = frozenset()
    module: str | None = None  # a module's property reads only that module's net
    composed: frozenset[str] = frozenset()  # every place and transition of the model (for the hint)

    def where(self) -> str:
        return f" of module {self.module}" if self.module else ""


def resolve_property(decl: PropertyDecl, scope: PropertyScope) -> Property:
    if not decl.kind.asks_formula:
        places = tuple(_place(name, span, scope) for name, span in decl.places)
        return Property(decl.name, decl.kind, None, places, decl.span, scope.module, decl.description)
    formula = Formulas(scope).formula(decl.expr)
    return Property(decl.name, decl.kind, formula, (), decl.span, scope.module, decl.description)


def _place(name: str, span: Span, scope: PropertyScope) -> str:
    return _element(name, span, scope, "place")


def _transition(name: str, span: Span, scope: PropertyScope) -> str:
    return _element(name, span, scope, "transition")


def _element(name: str, span: Span, scope: PropertyScope, kind: str) -> str:
    """`name` if it is a place (kind "place") or transition of the scope, else a located error."""
    known, other = (scope.places, scope.transitions) if kind == "place" else (scope.transitions, scope.places)
    if name in known:
        return name
    if scope.module and name in scope.composed:
        raise error(f"{kind} '{name}' is not in module {scope.module}", span,
                    "a module's property reads only that module's places and transitions; declare it at the "
                    "top level (outside every module) to read the composed model")
    hint = did_you_mean(name, known)
    if name in other:
        hint = (f"'{name}' is a transition; fireable({name}) asks whether it may fire" if kind == "place"
                else f"'{name}' is a place; tokens({name}) counts its tokens")
    where = "a property" if kind == "place" else "fireable(...)"
    raise error(f"unknown {kind} '{name}' in {where}{scope.where()}", span, hint)


class Formulas:
    """Expression trees (as parsed) -> formulas and linear terms."""

    def __init__(self, scope: PropertyScope):
        self.scope = scope

    def formula(self, expr: Expr) -> Formula:
        if isinstance(expr, Binary) and expr.op in ("and", "or"):
            operands = self._flatten(expr, expr.op)
            return (And if expr.op == "and" else Or)(operands, span=expr.span)
        if isinstance(expr, Unary) and expr.op == "not":
            return Not(self.formula(expr.operand), span=expr.span)
        if isinstance(expr, Binary) and expr.op in COMPARISONS:
            return Compare(expr.op, self.linear(expr.left), self.linear(expr.right), span=expr.span)
        if isinstance(expr, FireableRef):
            names = tuple(_transition(name, span, self.scope) for name, span in expr.transitions)
            return Fireable(names, span=expr.span)
        if isinstance(expr, Literal) and expr.type == BOOL:
            return Truth(bool(expr.value), span=expr.span)
        if isinstance(expr, Name):
            return self._named_formula(expr)
        if self._is_number(expr):
            raise error("expected a condition here, found a number", expr.span,
                        "compare it, e.g. tokens(p) <= 1")
        raise self._unsupported(expr)

    def _flatten(self, expr: Expr, op: str) -> tuple[Formula, ...]:
        if isinstance(expr, Binary) and expr.op == op:
            return self._flatten(expr.left, op) + self._flatten(expr.right, op)
        return (self.formula(expr),)

    def _named_formula(self, expr: Name) -> Formula:
        constant = self.scope.constants.get(expr.name)
        if constant is not None and constant.type == BOOL:
            return Truth(bool(constant.value), span=expr.span)
        if expr.name == "deadlock":
            return Deadlock(span=expr.span)
        if constant is not None or expr.name in self.scope.places:
            raise error(f"expected a condition here, found the number '{expr.name}'", expr.span,
                        f"compare it, e.g. tokens({expr.name}) <= 1" if expr.name in self.scope.places else None)
        raise self._unknown(expr)

    def linear(self, expr: Expr) -> Linear:
        if isinstance(expr, TokenCount):
            return Linear(((_place(expr.place, expr.span, self.scope), 1),))
        if isinstance(expr, Literal) and expr.type == INT:
            return Linear((), int(expr.value))
        if isinstance(expr, Unary) and expr.op == "-":
            return self.linear(expr.operand).times(-1)
        if isinstance(expr, Binary) and expr.op in ("+", "-"):
            return self.linear(expr.left).plus(self.linear(expr.right), 1 if expr.op == "+" else -1)
        if isinstance(expr, Binary) and expr.op == "*":
            return self._product(expr)
        if isinstance(expr, Name):
            constant = self.scope.constants.get(expr.name)
            if constant is not None and constant.type == INT:
                return Linear((), int(constant.value))
            if expr.name in self.scope.places:
                raise error(f"'{expr.name}' is a place; a property counts its tokens with tokens({expr.name})",
                            expr.span)
            if constant is not None:
                raise error(f"the constant '{expr.name}' is {constant.type}; token counts are integers", expr.span)
            raise self._unknown(expr)
        if isinstance(expr, DecimalLiteral):
            raise error(f"token counts are integers, found {expr.text}", expr.span)
        if isinstance(expr, Binary) and expr.op in ("/", "mod"):
            raise error(f"'{expr.op}' is not allowed in a property: token sums are linear", expr.span,
                        "use +, - and multiplication by a constant")
        if isinstance(expr, (Binary, Unary, FireableRef)) or (isinstance(expr, Literal) and expr.type == BOOL):
            raise error("expected a number here, found a condition", expr.span)
        raise self._unsupported(expr)

    def _product(self, expr: Binary) -> Linear:
        left, right = self.linear(expr.left), self.linear(expr.right)
        if not left.coefficients:
            return right.times(left.constant)
        if not right.coefficients:
            return left.times(right.constant)
        raise error("a product of two token counts is not linear", expr.span,
                    "multiply token counts by constants only")

    @staticmethod
    def _is_number(expr: Expr) -> bool:
        return isinstance(expr, (TokenCount, DecimalLiteral)) or (isinstance(expr, Literal) and expr.type == INT) \
            or (isinstance(expr, Binary) and expr.op in ("+", "-", "*", "/", "mod"))

    def _unknown(self, expr: Name) -> PncError:
        if expr.name in self.scope.variables:
            return error(f"'{expr.name}' is a variable; {READS}", expr.span,
                         "the analysis drops the run-time logic, so it cannot see variables")
        known = ["deadlock", *self.scope.constants]
        return error(f"unknown name '{expr.name}' in a property", expr.span,
                     did_you_mean(expr.name, known) or READS)

    def _unsupported(self, expr: Expr) -> PncError:
        what = {Now: "'now'", Call: "a function call", Conditional: "'if ... then ... else'"}.get(type(expr),
                                                                                               "this expression")
        if isinstance(expr, Call) and expr.func in ("tokens", "fireable"):
            what = f"{expr.func}(...) with this argument"
        return error(f"{what} is not allowed in a property; {READS}", expr.span)
