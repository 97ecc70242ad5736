"""MATLAB's array functions, as real main files use them to build the initial dynamics.

`sort`, `unique`, `find`, `cumsum`, `repmat`, `linspace` ... on row and column
vectors (and, where MATLAB allows it, on cells of strings), with MATLAB's
shapes: a function of a column gives a column.  Each takes the evaluated
arguments and the call's span; `MULTI` holds the ones with a second output
(`[sorted, order] = sort(x)`), returning every output.
"""

from __future__ import annotations

import itertools
import math

from pnc.errors import Span
from pnc.frontend.matlab.values import Cell, EvalError, NumArray, Value, check_elements, describe, numel, scalar


def _vector(value: Value, span: Span, what: str) -> tuple[list[float], bool]:
    """The numbers of a vector (a scalar is a 1x1 one), and whether it is a column."""
    if isinstance(value, bool) or isinstance(value, (int, float)):
        return [float(value)], False
    if isinstance(value, NumArray) and (value.rows <= 1 or value.cols <= 1):
        return list(value.data), value.cols == 1 and value.rows > 1
    raise EvalError(f"pnc evaluates {what} on a vector of numbers, not {describe(value)}", span)


def _shaped(values, column: bool) -> Value:
    values = [float(v) for v in values]
    if column:
        return NumArray(len(values), 1 if values else 0, tuple(values))
    return NumArray.row(values)


def _descending(args: list[Value], span: Span) -> bool:
    for option in args[1:]:
        if isinstance(option, str) and option.lower() in ("ascend", "descend"):
            return option.lower() == "descend"
        if not isinstance(option, str):
            raise EvalError("pnc sorts along a vector's own dimension (sort(x), sort(x, 'descend'))", span)
    return False


def sort_outputs(args: list[Value], span: Span) -> list[Value]:
    """`[sorted, order] = sort(x)`, `sort(x, 'descend')`: stable, as MATLAB's; a cell of strings
    sorts by character code."""
    value, descending = args[0], _descending(args, span)
    if isinstance(value, Cell):
        if not all(isinstance(v, str) for v in value.data):
            raise EvalError("sort of a cell needs a cell of strings", span)
        order = sorted(range(len(value.data)), key=lambda i: value.data[i], reverse=descending)
        column = value.cols == 1 and value.rows > 1
        sorted_cell = Cell(len(order), 1, tuple(value.data[i] for i in order)) if column else \
            Cell.row(value.data[i] for i in order)
        return [sorted_cell, _shaped((i + 1 for i in order), column)]
    numbers, column = _vector(value, span, "sort")
    if descending:  # MATLAB keeps equal elements in their order in both directions
        order = sorted(range(len(numbers)), key=lambda i: -numbers[i])
    else:
        order = sorted(range(len(numbers)), key=lambda i: numbers[i])
    if not isinstance(value, NumArray):
        return [numbers[0], 1.0]
    return [_shaped((numbers[i] for i in order), column), _shaped((i + 1 for i in order), column)]


def unique_outputs(args: list[Value], span: Span) -> list[Value]:
    """`unique(x)`: the distinct values, sorted; a second output gives where each first occurs
    (MATLAB's default now is the first occurrence)."""
    value = args[0]
    if isinstance(value, Cell):
        if not all(isinstance(v, str) for v in value.data):
            raise EvalError("unique of a cell needs a cell of strings", span)
        distinct = sorted(set(value.data))
        column = value.cols == 1 and value.rows > 1
        first = [value.data.index(v) + 1 for v in distinct]
        cell = Cell(len(distinct), 1, tuple(distinct)) if column else Cell.row(distinct)
        return [cell, _shaped(first, True)]
    numbers, column = _vector(value, span, "unique")
    distinct = sorted(set(numbers))
    return [_shaped(distinct, column), _shaped((numbers.index(v) + 1 for v in distinct), True)]


def _find(args: list[Value], span: Span) -> Value:
    """`find(x)`, `find(x, n)`: the 1-based places of the non-zero elements (the first n)."""
    numbers, column = _vector(args[0], span, "find")
    found = [i + 1 for i, v in enumerate(numbers) if v != 0]
    if len(args) > 1:
        found = found[:int(scalar(args[1], "find's count", span))]
    result = _shaped(found, column)
    return result.data[0] if len(result.data) == 1 else result


def _accumulate(function, name: str):
    def run(args: list[Value], span: Span) -> Value:
        numbers, column = _vector(args[0], span, name)
        return _shaped(itertools.accumulate(numbers, function), column)
    return run


def _flip(args: list[Value], span: Span) -> Value:
    value = args[0]
    if isinstance(value, str):
        return value[::-1]
    if isinstance(value, Cell) and (value.rows <= 1 or value.cols <= 1):
        return Cell(value.rows, value.cols, value.data[::-1])
    numbers, column = _vector(value, span, "flip")
    return _shaped(reversed(numbers), column)


def _linspace(args: list[Value], span: Span) -> Value:
    """`linspace(a, b, n)` (n = 100 by default), end points exact, as MATLAB computes it."""
    a, b = scalar(args[0], "linspace's start", span), scalar(args[1], "linspace's end", span)
    n = check_elements(math.floor(scalar(args[2], "linspace's count", span)), span) if len(args) > 2 else 100
    if n < 1:
        return NumArray(1, 0, ())
    if n == 1:
        return NumArray.row([b])
    step = (b - a) / (n - 1)
    return NumArray.row([a + k * step for k in range(n - 1)] + [b])


def _repmat(args: list[Value], span: Span) -> Value:
    """`repmat(x, m, n)` / `repmat(x, [m n])` for a scalar, a vector, a string or a cell row."""
    counts = [int(scalar(v, "repmat's count", span)) for v in args[1:]] if len(args) > 2 else None
    if counts is None:
        shape = args[1] if len(args) > 1 else 1.0
        counts = [int(v) for v in shape.data] if isinstance(shape, NumArray) else \
            [int(scalar(shape, "repmat's count", span))] * 2
    rows, cols = (counts + [counts[0]])[:2] if len(counts) == 1 else counts[:2]
    value = args[0]
    check_elements(float(rows) * cols * max(1, numel(value)), span, "repmat's result")
    if isinstance(value, str):
        if rows != 1:
            raise EvalError("pnc repeats a string along its row only (repmat('ab', 1, n))", span)
        return value * cols
    if isinstance(value, Cell):
        if value.rows > 1:
            raise EvalError("pnc repeats a cell row (repmat({'a'}, m, n))", span)
        row = value.data * cols
        return Cell(rows, len(row), row * rows) if row else Cell(0, 0, ())
    numbers, column = _vector(value, span, "repmat")
    if column and len(numbers) > 1:
        if cols != 1:
            raise EvalError("pnc repeats a column vector down its column only (repmat(x, m, 1))", span)
        return _shaped(numbers * rows, True)
    row = numbers * cols
    return NumArray(rows, len(row), tuple(row * rows)) if rows and row else NumArray(0, 0, ())


def _any_all(pick):
    def run(args: list[Value], span: Span) -> Value:
        if isinstance(args[0], NumArray) and not args[0].data:
            return pick is all
        numbers, _ = _vector(args[0], span, pick.__name__)
        return pick(v != 0 for v in numbers)
    return run


def _mean(args: list[Value], span: Span) -> Value:
    numbers, _ = _vector(args[0], span, "mean")
    return math.fsum(numbers) / len(numbers) if numbers else math.nan


def _concatenate(vertical: bool):
    def run(args: list[Value], span: Span) -> Value:
        if all(isinstance(v, str) for v in args) and not vertical:
            return "".join(args)
        if any(isinstance(v, Cell) for v in args):
            data = tuple(d for v in args for d in (v.data if isinstance(v, Cell) else (v,)))
            return Cell(len(data), 1, data) if vertical else Cell.row(data)
        numbers = [x for v in args for x in _vector(v, span, "concatenation")[0]]
        return _shaped(numbers, vertical)
    return run


FUNCTIONS = {
    "sort": lambda args, span: sort_outputs(args, span)[0],
    "unique": lambda args, span: unique_outputs(args, span)[0],
    "find": _find,
    "cumsum": _accumulate(lambda a, b: a + b, "cumsum"),
    "cumprod": _accumulate(lambda a, b: a * b, "cumprod"),
    "fliplr": _flip, "flipud": _flip, "flip": _flip,
    "linspace": _linspace, "repmat": _repmat,
    "any": _any_all(any), "all": _any_all(all),
    "mean": _mean,
    "horzcat": _concatenate(False), "vertcat": _concatenate(True),
    "isrow": lambda args, span: isinstance(args[0], NumArray) and args[0].rows == 1,
    "iscolumn": lambda args, span: isinstance(args[0], NumArray) and args[0].cols == 1,
    "isvector": lambda args, span: isinstance(args[0], NumArray) and 1 in (args[0].rows, args[0].cols),
    "isscalar": lambda args, span: not isinstance(args[0], (NumArray, Cell)) or len(args[0]) == 1,
}

MULTI = {"sort": sort_outputs, "unique": unique_outputs}
