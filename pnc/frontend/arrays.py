"""Arrays: `array X: fixed[550] = sort(normrnd(58500, 1200));` (docs/language.md, "Arrays").

An array's values are made once, when the run starts, and never change: a
list of constants, or one draw per element from the run's seed, then sorted,
reversed or shuffled.  So an array is no state of the net: the analyses read
an element as a free choice among the values the array can hold, and every
execution makes the same values from the same seed (pnc.model.draws).
"""

from __future__ import annotations

from dataclasses import replace

from pnc.errors import did_you_mean, error
from pnc.model import FIXED, INT, Array, ArraySource, Call, Expr, Type
from pnc.model.draws import DISTRIBUTIONS, array_interval
from pnc.model.evaluate import INT64_MAX, INT64_MIN
from pnc.frontend.syntax import ArrayDecl, ListLiteral
from pnc.frontend.typecheck import ExprChecker, Scope, evaluate_constant

#: what may wrap an array's values: name -> what it does
STEPS = {"sort": "in ascending order", "reverse": "last first", "shuffle": "in a random order"}
#: at most this many elements in one array (a table in flash, a list in Python)
MAX_LENGTH = 65535


def resolve_arrays(decls: list[ArrayDecl], scope: Scope, resolve_type) -> tuple[Array, ...]:
    """The arrays in the order declared; `resolve_type(name, span)` types their elements."""
    arrays, seen = [], {}
    for decl in decls:
        if decl.name in seen or decl.name in scope.constants or decl.name in scope.variables:
            raise error(f"'{decl.name}' is declared twice", decl.span, "an array needs a name of its own")
        seen[decl.name] = decl.span
        element = resolve_type(decl.type.name, decl.span)
        if not 1 <= decl.length <= MAX_LENGTH:
            raise error(f"the array '{decl.name}' needs 1 to {MAX_LENGTH} elements, not {decl.length}", decl.span)
        source = _source(decl.initial, element, decl, ExprChecker(replace(scope, constant_only=True)))
        _check_range(source, element, decl, scope.precision)
        arrays.append(Array(decl.name, element, decl.length, source, decl.span))
    return tuple(arrays)


def _source(expr: Expr, element: Type, decl: ArrayDecl, checker: ExprChecker) -> ArraySource:
    if isinstance(expr, ListLiteral):
        if len(expr.items) != decl.length:
            raise error(f"the array '{decl.name}' has {decl.length} elements, but {len(expr.items)} values are "
                        "given", expr.span, f"give {decl.length} values, or declare {element}[{len(expr.items)}]")
        values = tuple(_raw(evaluate_constant(checker.expect(item, element, "an element"), checker.scope.precision),
                            element, checker.scope) for item in expr.items)
        return ArraySource("list", values=values)
    if isinstance(expr, Call) and expr.func in STEPS:
        if len(expr.args) != 1:
            raise error(f"{expr.func}() takes the array's values, one argument", expr.span)
        return ArraySource(expr.func, inner=_source(expr.args[0], element, decl, checker))
    if isinstance(expr, Call) and expr.func in DISTRIBUTIONS:
        return _draw(expr, element, decl, checker)
    raise error(f"the values of the array '{decl.name}' are a list [a, b, ...], a draw (one per element: "
                "normrnd(mu, sigma), randi(lo, hi), ...), or sort, reverse or shuffle of them", expr.span,
                did_you_mean(expr.func, list(STEPS) + list(DISTRIBUTIONS)) if isinstance(expr, Call) else None)


def _draw(expr: Call, element: Type, decl: ArrayDecl, checker: ExprChecker) -> ArraySource:
    arity, kind = DISTRIBUTIONS[expr.func]
    drawn = INT if kind == "int" else FIXED
    if element != drawn:
        raise error(f"type mismatch: {expr.func}() draws {drawn} values, but the array '{decl.name}' holds "
                    f"{element}", expr.span, "declare it int for randi, else fixed")
    if len(expr.args) != arity:
        raise error(f"{expr.func}() takes {arity} argument(s), not {len(expr.args)}", expr.span)
    args = tuple(evaluate_constant(checker.expect(a, drawn, f"an argument of {expr.func}()"),
                                   checker.scope.precision) for a in expr.args)
    bad = {"randi": lambda a: a[0] > a[1], "unifrnd": lambda a: a[0] > a[1], "normrnd": lambda a: a[1] < 0,
           "exprnd": lambda a: a[0] < 0}.get(expr.func, lambda a: False)
    if bad(args):
        raise error(f"bad parameters for {expr.func}(): no value can be drawn", expr.span)
    return ArraySource("draw", draw=expr.func, args=args)


def _raw(value, element: Type, scope: Scope) -> int:
    if element.kind == "enum":
        return scope.enums[element.name].members.index(value.member)
    return int(value)


def _check_range(source: ArraySource, element: Type, decl: ArrayDecl, precision: int) -> None:
    low, high = array_interval(source.stages(), 10 ** precision)
    if low < INT64_MIN or high > INT64_MAX:
        raise error(f"the values of the array '{decl.name}' can leave the 64-bit range", decl.initial.span,
                    "a smaller spread, or a lower precision")
