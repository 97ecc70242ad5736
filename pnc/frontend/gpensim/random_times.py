"""GPenSIM's random firing times (`dyn.ft = {'t', 'unifrnd(1, 3)'}`) as pnc draws.

GPenSIM evaluates a string firing time with MATLAB's `eval` at every firing.  pnc translates the
string into a `firing_time` expression of the transition's logic, with its draws (`unifrnd`,
`normrnd`, `exprnd`, `rand`, `randn`, `randi`: pnc.model.draws) and the arithmetic around them,
so every firing draws again, as GPenSIM's does.  GPenSIM's own stream (MATLAB's Mersenne
Twister) cannot be matched: a run matches GPenSIM's in distribution, not firing by firing.
"""

from __future__ import annotations

from pnc.errors import Span
from pnc.frontend.gpensim.numbers import number_expr
from pnc.frontend.matlab.syntax import Apply, BinOp, Brackets, Ident, Node, Number, UnOp
from pnc.model import INT, Binary, Call, Expr, Literal, Unary

#: MATLAB function -> (pnc draw, the number of its value arguments; the rest must ask for one number)
DRAWS = {"rand": ("rand", 0), "randn": ("randn", 0), "unifrnd": ("unifrnd", 2), "normrnd": ("normrnd", 2),
         "exprnd": ("exprnd", 1), "randi": ("randi", 1)}
OPERATORS = {"+": "+", "-": "-", "*": "*", ".*": "*", "/": "/", "./": "/"}


class NotADraw(Exception):
    """The string is outside what pnc translates (it then takes the string's mean)."""


def firing_time_expr(node: Node, numbers: list[float]) -> Expr:
    """The pnc expression of a firing-time string's MATLAB expression; `numbers` collects its
    decimals (they choose the model's precision)."""
    if isinstance(node, Number):
        numbers.append(float(node.value))
        return number_expr(float(node.value), node.span)
    if isinstance(node, UnOp) and node.op in ("-", "+"):
        inner = firing_time_expr(node.operand, numbers)
        return Unary("-", inner, span=node.span) if node.op == "-" else inner
    if isinstance(node, BinOp) and node.op in OPERATORS:
        return Binary(OPERATORS[node.op], firing_time_expr(node.left, numbers), firing_time_expr(node.right, numbers),
                      span=node.span)
    if isinstance(node, Apply) and isinstance(node.base, Ident) and node.base.name in DRAWS:
        return _draw(node.base.name, list(node.args), node.span, numbers)
    raise NotADraw(node.span)


def _draw(name: str, args: list[Node], span: Span, numbers: list[float]) -> Expr:
    func, arity = DRAWS[name]
    values, sizes = args[:arity], args[arity:]
    if len(values) < arity or not all(_is_one(size) for size in sizes):
        raise NotADraw(span)
    if func == "randi":
        bounds = _whole_numbers(values[0])
        bounds = [1, *bounds] if len(bounds) == 1 else bounds
        if len(bounds) != 2:
            raise NotADraw(span)
        return Call("randi", tuple(Literal(b, span=span, type=INT) for b in bounds), span=span)
    return Call(func, tuple(firing_time_expr(v, numbers) for v in values), span=span)


def _whole_numbers(node: Node) -> list[int]:
    items = [x for row in node.rows for x in row] if isinstance(node, Brackets) and node.kind == "[" else [node]
    if not all(isinstance(x, Number) and float(x.value) == int(x.value) for x in items):
        raise NotADraw(node.span)
    return [int(x.value) for x in items]


def _is_one(node: Node) -> bool:
    return all(isinstance(x, Number) and float(x.value) == 1.0 for x in
               ([x for row in node.rows for x in row] if isinstance(node, Brackets) else [node]))
