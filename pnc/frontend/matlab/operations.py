"""MATLAB's operations on values: arithmetic, concatenation, indexing.

Shared by the import-time interpreter (pnc.frontend.matlab.interpret) and
the processor translator (pnc.frontend.gpensim.symbolic), which folds
operations on constants with the very same rules.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pnc.errors import Span
from pnc.frontend.matlab.values import (
    Cell, EvalError, MapValue, NumArray, Opaque, Struct, Value, as_index, describe, elements, numel, scalar,
    unknown_of, check_elements,
)


@dataclass(frozen=True)
class CsList:
    """`c{:}`: several values where one is expected (spread into a list)."""

    values: tuple[Value, ...]


@dataclass(frozen=True)
class WholeIndex:
    """A bare `:` index."""


def new_map(args: list[Value], span: Span) -> MapValue:
    """containers.Map(), containers.Map(keys, values), containers.Map('KeyType', ..., 'ValueType', ...)."""
    if not args or (isinstance(args[0], str) and args[0] in ("KeyType", "ValueType", "UniformValues")):
        return MapValue()
    if len(args) < 2:
        raise EvalError("containers.Map takes keys and values", span)
    keys, values = args[0], args[1]
    keys = list(keys.data) if isinstance(keys, (Cell, NumArray)) else [keys]
    values = list(values.data) if isinstance(values, (Cell, NumArray)) and len(keys) > 1 else [values]
    if len(keys) != len(values):
        raise EvalError(f"containers.Map: {len(keys)} keys but {len(values)} values", span)
    result = MapValue()
    for key, value in zip(keys, values):
        result = result.with_entry(map_key(key, span), value)
    return result


def map_key(key: Value, span: Span):
    if isinstance(key, str):
        return str(key)
    return scalar(key, "a map key", span)


def binary_value(op: str, left: Value, right: Value, span: Span) -> Value:
    """MATLAB's `left op right` on numbers, logicals, arrays and (for == and ~=) strings."""
    if isinstance(left, str) and isinstance(right, str) and op in ("==", "~=", "!="):
        if len(left) != len(right) and len(left) != 1 and len(right) != 1:
            raise EvalError("comparing strings of different lengths with '=='; use strcmp", span)
        equal = left == right
        return equal if op == "==" else not equal
    function = _ARITHMETIC.get(op)
    if function is None:
        raise EvalError(f"pnc does not evaluate '{op}' here", span)
    logical = op in ("==", "~=", "!=", "<", "<=", ">", ">=", "&", "|")
    if op in ("*", "/") and isinstance(left, NumArray) and isinstance(right, NumArray) \
            and len(left) > 1 and len(right) > 1:
        raise EvalError("matrix products are not evaluated; use .* for element-wise products", span)
    return _combine(function, left, right, span, logical)


def _divide(a: float, b: float) -> float:
    if b == 0:
        return math.copysign(math.inf, a) if a else math.nan
    return a / b


_ARITHMETIC = {
    "+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b, ".*": lambda a, b: a * b,
    "/": _divide, "./": _divide, "\\": lambda a, b: _divide(b, a), ".\\": lambda a, b: _divide(b, a),
    "^": lambda a, b: a ** b, ".^": lambda a, b: a ** b,
    "==": lambda a, b: float(a == b), "~=": lambda a, b: float(a != b), "!=": lambda a, b: float(a != b),
    "<": lambda a, b: float(a < b), "<=": lambda a, b: float(a <= b),
    ">": lambda a, b: float(a > b), ">=": lambda a, b: float(a >= b),
    "&": lambda a, b: float(bool(a) and bool(b)), "|": lambda a, b: float(bool(a) or bool(b)),
}


def _numbers(value: Value, span: Span) -> tuple[tuple[int, int], list[float]] | None:
    if isinstance(value, bool):
        return None, [1.0 if value else 0.0]
    if isinstance(value, (float, int)):
        return None, [float(value)]
    if isinstance(value, NumArray):
        return (value.rows, value.cols), list(value.data)
    raise EvalError(f"arithmetic on {describe(value)}", span)


def _combine(function, left: Value, right: Value, span: Span, logical: bool) -> Value:
    left_shape, a = _numbers(left, span)
    right_shape, b = _numbers(right, span)
    if left_shape is None and right_shape is None:
        result = function(a[0], b[0])
        return bool(result) if logical else result
    shape = left_shape or right_shape
    if left_shape and right_shape and left_shape != right_shape:
        raise EvalError(f"arrays of sizes {left_shape} and {right_shape}", span)
    n = shape[0] * shape[1]
    a, b = (a * n if len(a) == 1 else a), (b * n if len(b) == 1 else b)
    return NumArray(shape[0], shape[1], tuple(function(x, y) for x, y in zip(a, b)))


def elementwise(function, value: Value, span: Span, logical: bool = False) -> Value:
    shape, numbers = _numbers(value, span)
    if shape is None:
        result = function(numbers[0])
        return bool(result) if logical else result
    return NumArray(shape[0], shape[1], tuple(function(x) for x in numbers))


def concatenate(rows: list[list[Value]], span: Span) -> Value:
    """`[a, b; c, d]`: strings join, numbers make an array, cells make a cell."""
    flat = [v for row in rows for v in row]
    unknown = unknown_of(*flat)
    if unknown is not None:
        return unknown
    if not flat:
        return NumArray(0, 0, ())
    check_elements(sum(len(v) if isinstance(v, str) else numel(v) for v in flat), span, "the joined array")
    if any(isinstance(v, Cell) for v in flat):
        return _concatenate_cells(rows, span)
    if all(isinstance(v, str) for v in flat):
        if len(rows) > 1:
            raise EvalError("a char matrix (strings in several rows)", span)
        return "".join(flat)
    if any(isinstance(v, (str, Struct, Opaque)) for v in flat):
        raise EvalError("pnc joins strings with strings and numbers with numbers only", span)
    built = [[x for v in row for x in elements(v)] for row in rows]
    widths = {len(r) for r in built if r}
    if len(widths) > 1:
        raise EvalError("the rows of this array have different lengths", span)
    built = [r for r in built if r]
    return NumArray(len(built), widths.pop() if widths else 0, tuple(float(x) for r in built for x in r))


def _concatenate_cells(rows: list[list[Value]], span: Span) -> Value:
    out_rows = []
    for row in rows:
        items: list[Value] = []
        for value in row:
            if isinstance(value, Cell):
                items.extend(value.data)
            elif isinstance(value, NumArray) and not value.data:
                continue
            else:
                items.append(value)
        if items:
            out_rows.append(items)
    if not out_rows:
        return Cell(0, 0, ())
    width = len(out_rows[0])
    if any(len(r) != width for r in out_rows):
        raise EvalError("the rows of this cell array have different lengths", span)
    return Cell(len(out_rows), width, tuple(v for r in out_rows for v in r))


def _positions(indices: list, base: Value, span: Span) -> list[int]:
    """0-based linear positions of `indices` into `base` (one or two indices)."""
    rows, cols = (base.rows, base.cols) if isinstance(base, (NumArray, Cell)) else (1, numel(base))
    if len(indices) == 1:
        return one_axis(indices[0], numel(base), span)
    if len(indices) == 2:
        r_list, c_list = one_axis(indices[0], rows, span), one_axis(indices[1], cols, span)
        return [(r, c) for c in c_list for r in r_list]
    raise EvalError("pnc indexes with one or two indices", span)


def one_axis(index, length: int, span: Span) -> list[int]:
    if isinstance(index, WholeIndex):
        return list(range(length))
    if isinstance(index, NumArray):
        return [as_index(v, span) - 1 for v in index.data]
    if isinstance(index, bool):
        return [0] if index else []
    return [as_index(index, span) - 1]


def index_value(base: Value, indices: list, braces: bool, span: Span) -> Value:
    if isinstance(base, MapValue):
        if len(indices) != 1:
            raise EvalError("a map takes one key", span)
        return base.get(map_key(indices[0], span), span)
    if isinstance(base, Struct):
        if all(not isinstance(i, WholeIndex) and scalar(i, "an index", span) == 1 for i in indices):
            return base
        raise EvalError("struct arrays are not evaluated", span)
    positions = _positions(indices, base, span)
    linear = [p if isinstance(p, int) else _linear(p, base) for p in positions]
    size = numel(base)
    for p in linear:
        if p >= size:
            raise EvalError(f"index {p + 1} exceeds the {size} elements", span)
    items = elements(base)  # linear positions count column by column, as elements() lists them
    picked = [items[p] for p in linear]
    if isinstance(base, str):
        return "".join(picked)
    if isinstance(base, Cell):
        if braces:
            return picked[0] if len(picked) == 1 else CsList(tuple(picked))
        return Cell.row(picked)
    if braces:
        raise EvalError(f"'{{...}}' on {describe(base)}, which is not a cell array", span)
    if not isinstance(base, NumArray):
        if linear == [0]:
            return base
        raise EvalError(f"index into {describe(base)}", span)
    return picked[0] if len(picked) == 1 else NumArray.row(picked)


def _linear(position: tuple[int, int], base: Value) -> int:
    rows = base.rows if isinstance(base, (NumArray, Cell)) else 1
    return position[1] * rows + position[0]


def set_index(base: Value, indices: list, value: Value, braces: bool, span: Span) -> Value:
    """`base(i) = value` / `base{i} = value` for row vectors and cells (growing them as MATLAB does),
    and `map(key) = value`."""
    if isinstance(base, MapValue):
        return base.with_entry(map_key(indices[0], span), value)
    if len(indices) == 2 and not isinstance(indices[0], WholeIndex) and scalar(indices[0], "an index", span) == 1:
        indices = indices[1:]
    if len(indices) != 1 or isinstance(indices[0], WholeIndex):
        raise EvalError("pnc assigns into row vectors and cell rows with one index", span)
    positions = one_axis(indices[0], numel(base), span)
    if isinstance(base, Cell) or braces or isinstance(value, Cell) and not isinstance(base, NumArray):
        items = list(elements(base)) if isinstance(base, Cell) else []
        new = list(value.data) if isinstance(value, Cell) and not braces else [value] * len(positions)
        return Cell.row(_placed(items, positions, new, NumArray(0, 0, ()), span))
    if isinstance(base, str) and isinstance(value, str):
        return "".join(_placed(list(base), positions, list(value) * len(positions), " ", span))
    items = [float(v) for v in elements(base)] if isinstance(base, NumArray) else \
        ([scalar(base, "an array", span)] if numel(base) else [])
    new = [float(v) for v in elements(value)] if isinstance(value, NumArray) else \
        [scalar(value, "an element", span)] * len(positions)
    return NumArray.row(_placed(items, positions, new, 0.0, span))


def _placed(items: list, positions: list[int], new: list, fill, span: Span) -> list:
    if len(new) != len(positions):
        raise EvalError(f"{len(new)} values into {len(positions)} places", span)
    check_elements(max(positions, default=-1) + 1, span, "the array after this assignment")
    for position, item in zip(positions, new):
        while len(items) <= position:
            items.append(fill)
        items[position] = item
    return items
