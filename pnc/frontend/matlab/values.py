"""MATLAB values as the import-time interpreter holds them.

- a number is a Python `float` (MATLAB's double), a logical a `bool`;
- a char row vector is a `str`;
- a numeric array is a `NumArray` (row-major), a cell array a `Cell`;
- a struct is a `Struct` (fields in assignment order; values are copied on
  assignment, as in MATLAB, by never mutating one in place);
- `Unknown` is a value pnc could not compute (a random number, a function it
  does not have): it flows through arithmetic and is reported where pnc needs
  the value, with the reason and the place it came from;
- `Opaque` is a value of GPenSIM's own functions (`pnstruct`'s net, the
  initial dynamics), recorded rather than computed.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field
from typing import Any

from pnc.errors import Span

Value = Any  # float | bool | str | NumArray | Cell | Struct | Unknown | Opaque


class Text(str):
    """A string literal's value, with the span it was written at.  Anything
    computed from it (a concatenation) is a plain `str`."""

    span: Span

    def __new__(cls, value: str, span: Span):
        text = super().__new__(cls, value)
        text.span = span
        return text


class Num(float):
    """A number literal's value, with the span it was written at."""

    span: Span

    def __new__(cls, value: float, span: Span):
        number = super().__new__(cls, value)
        number.span = span
        return number


def span_of(value, default: Span) -> Span:
    """Where a value was written, if it is a literal; else `default`."""
    return getattr(value, "span", default)


@dataclass(frozen=True)
class NumArray:
    rows: int
    cols: int
    data: tuple[float, ...]

    @staticmethod
    def row(values) -> "NumArray":
        values = tuple(float(v) for v in values)
        return NumArray(1 if values else 0, len(values), values)

    def __len__(self) -> int:
        return len(self.data)


@dataclass(frozen=True)
class Cell:
    rows: int
    cols: int
    data: tuple[Value, ...]

    @staticmethod
    def row(values) -> "Cell":
        values = tuple(values)
        return Cell(1 if values else 0, len(values), values)

    def __len__(self) -> int:
        return len(self.data)


@dataclass(frozen=True)
class Struct:
    fields: tuple[tuple[str, Value], ...] = ()

    def get(self, name: str, default=None):
        return next((v for k, v in self.fields if k == name), default)

    def has(self, name: str) -> bool:
        return any(k == name for k, _ in self.fields)

    def with_field(self, name: str, value: Value) -> "Struct":
        if self.has(name):
            return Struct(tuple((k, value if k == name else v) for k, v in self.fields))
        return Struct(self.fields + ((name, value),))

    def names(self) -> list[str]:
        return [k for k, _ in self.fields]


@dataclass(frozen=True)
class MapValue:
    """`containers.Map`: keys (strings or numbers) -> values, in key order."""

    entries: tuple[tuple[object, Value], ...] = ()

    def get(self, key, span: Span) -> Value:
        for k, v in self.entries:
            if k == key:
                return v
        raise EvalError(f"the map has no key {key!r}", span)

    def with_entry(self, key, value: Value) -> "MapValue":
        kept = tuple((k, v) for k, v in self.entries if k != key)
        return MapValue(tuple(sorted(kept + ((key, value),), key=lambda kv: (isinstance(kv[0], str), kv[0]))))


@dataclass(frozen=True)
class Unknown:
    """A value pnc cannot compute: `reason` says why, `span` where."""

    reason: str
    span: Span


@dataclass(frozen=True)
class Drawn(Unknown):
    """An array drawn before the run (`sort(normrnd(mu, sd, [1, n]))`, `C(randperm(n))`): unknown to the
    MATLAB pnc runs, but a value pnc can make when its run starts (docs/language.md, "Arrays").
    `stages` from the inside out: ("draw", distribution, its arguments) or ("list", values: numbers
    or strings), then ("sort",), ("reverse",), ("shuffle",)."""

    length: int = 0
    stages: tuple = ()


@dataclass(frozen=True)
class Opaque:
    kind: str                       # "net" | "dynamics" | "results"
    payload: Any = field(default=None, compare=False)


class EvalError(Exception):
    """A statement pnc cannot run (an unknown function, a random number...)."""

    def __init__(self, reason: str, span: Span):
        super().__init__(reason)
        self.reason, self.span = reason, span


#: the most elements one MATLAB value may hold (`zeros(1e6, 1e6)`, `cell(1e9)`, `x(1e9) = 1`
#: would exhaust memory): a model's tables are small
MAX_ELEMENTS = 1_000_000


def check_elements(count: float, span: Span, what: str = "the array") -> int:
    """`count` as a whole number of elements, within MAX_ELEMENTS (an EvalError otherwise)."""
    if count != count or count in (float("inf"), float("-inf")):
        raise EvalError(f"{what} would have {count} elements", span)
    if count > MAX_ELEMENTS:
        raise EvalError(f"{what} would have {int(count):,} elements; pnc evaluates at most {MAX_ELEMENTS:,}", span)
    return max(0, int(count))


def unknown_of(*values: Value) -> Unknown | None:
    """The first Unknown among `values` (looking inside cells), if any."""
    for value in values:
        if isinstance(value, Unknown):
            return value
        if isinstance(value, Cell):
            inner = unknown_of(*value.data)
            if inner is not None:
                return inner
    return None


def is_numeric(value: Value) -> bool:
    return isinstance(value, (float, bool, int, NumArray))


def elements(value: Value) -> list[Value]:
    """The elements of an array in MATLAB's linear (column-major) order."""
    if isinstance(value, (NumArray, Cell)):
        if value.rows <= 1:
            return list(value.data)
        return [value.data[r * value.cols + c] for c in range(value.cols) for r in range(value.rows)]
    if isinstance(value, str):
        return list(value)
    return [value]


def numel(value: Value) -> int:
    if isinstance(value, (NumArray, Cell)):
        return len(value.data)
    if isinstance(value, str):
        return len(value)
    if isinstance(value, MapValue):
        return len(value.entries)
    return 1


def scalar(value: Value, what: str, span: Span) -> float:
    """A number from a MATLAB value: a double, a logical, or a 1x1 array."""
    if isinstance(value, bool):
        return 1.0 if value else 0.0
    if isinstance(value, (float, int)):
        return float(value)
    if isinstance(value, NumArray) and len(value.data) == 1:
        return value.data[0]
    if isinstance(value, Unknown):
        raise EvalError(value.reason, value.span)
    raise EvalError(f"{what} must be a number, not {describe(value)}", span)


def truth(value: Value, span: Span) -> bool:
    """MATLAB's `if` on a value: true iff non-empty and all elements non-zero."""
    if isinstance(value, Unknown):
        raise EvalError(value.reason, value.span)
    if isinstance(value, bool):
        return value
    if isinstance(value, (float, int)):
        return value != 0
    if isinstance(value, NumArray):
        return bool(value.data) and all(v != 0 for v in value.data)
    if isinstance(value, str):
        return bool(value) and all(c != "\0" for c in value)
    raise EvalError(f"a condition must be a number or a logical, not {describe(value)}", span)


def describe(value: Value) -> str:
    if isinstance(value, bool):
        return "a logical"
    if isinstance(value, (float, int)):
        return f"the number {format_number(value)}"
    if isinstance(value, str):
        return f"the string '{value}'"
    if isinstance(value, NumArray):
        return f"a {value.rows}x{value.cols} array"
    if isinstance(value, Cell):
        return f"a {value.rows}x{value.cols} cell array"
    if isinstance(value, Struct):
        return "a struct"
    if isinstance(value, MapValue):
        return "a containers.Map"
    if isinstance(value, Opaque):
        return f"GPenSIM's {value.kind}"
    if isinstance(value, Unknown):
        return "a value pnc cannot compute"
    return type(value).__name__


def is_whole(value: float) -> bool:
    """A finite whole number (`int(value)` is defined): never Inf or NaN."""
    return math.isfinite(value) and value == int(value)


def format_number(value: float) -> str:
    """`3`, `0.25`, `1e-05` -> as MATLAB's num2str shows them (short form): `Inf`, `NaN` too."""
    if not math.isfinite(value):
        return "NaN" if value != value else ("Inf" if value > 0 else "-Inf")
    if value == int(value) and abs(value) < 1e15:
        return str(int(value))
    return repr(float(value))


def as_index(value: Value, span: Span) -> int:
    number = scalar(value, "an index", span)
    if not is_whole(number) or number < 1:
        raise EvalError(f"index {format_number(number)} is not a positive integer", span)
    return int(number)
