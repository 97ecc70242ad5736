"""One way to walk the expression tree of pnc.model.

`ExprVisitor.visit(e)` calls the subclass's `visit_<NodeClass>(e)`; a
subclass names only the node classes it handles (an unhandled one is a bug
and raises).  The evaluator, the IR lowering, the printer and the type
checker all walk expressions this way, so a new kind of expression is added
in one place per phase, and a forgotten one fails loudly.
"""

from __future__ import annotations

from typing import Callable

from pnc.model import (Binary, Call, Conditional, Element, Expr, Field, Literal, Name, Now, TokenCount, TokenLiteral,
                       Unary, VarRef)

#: every expression node class
NODES = (Literal, Name, VarRef, Field, Now, TokenCount, Unary, Binary, Call, Conditional, TokenLiteral, Element)


class ExprVisitor:
    """Dispatch on the node's class; the table is built once per subclass."""

    _methods: dict[type, Callable]

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        cls._methods = {node: getattr(cls, f"visit_{node.__name__}") for node in NODES
                        if hasattr(cls, f"visit_{node.__name__}")}

    def visit(self, expr: Expr):
        method = self._methods.get(type(expr))
        if method is None:
            raise AssertionError(f"{type(self).__name__} cannot handle {type(expr).__name__}")
        return method(self, expr)


def children(expr: Expr) -> tuple[Expr, ...]:
    """The direct sub-expressions, in evaluation order."""
    if isinstance(expr, Unary):
        return (expr.operand,)
    if isinstance(expr, Binary):
        return (expr.left, expr.right)
    if isinstance(expr, Call):
        return expr.args
    if isinstance(expr, Conditional):
        return (expr.condition, expr.then, expr.otherwise)
    if isinstance(expr, TokenLiteral):
        return tuple(value for _, value in expr.fields)
    if isinstance(expr, Element):
        return (expr.index,)
    return ()


def walk(expr: Expr | None):
    """Every node of the tree, parents first (nothing for None)."""
    stack = [expr] if expr is not None else []
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(children(node)))
