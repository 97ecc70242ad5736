"""MATLAB doubles as pnc's exact decimals.

pnc holds times and fixed-point values as integers at the model's precision
(docs/language.md).  A GPenSIM model's numbers are doubles; each becomes the
shortest decimal that reads back as the same double (`0.1` stays 0.1, `1/4`
is 0.25), and the model's precision is the most decimals any of its times
needs, at least pnc's default 3 and at most MAX_PRECISION (a value finer than
that is rounded, with a warning).
"""

from __future__ import annotations

import math
from decimal import ROUND_HALF_EVEN, Decimal

from pnc.model import INT, Expr, Literal, Unary
from pnc.frontend.syntax import DecimalLiteral

DEFAULT_PRECISION = 3
MAX_PRECISION = 6


def decimal_text(value: float) -> str:
    """`3.0` -> "3", `0.1` -> "0.1", `1e-05` -> "0.00001".  Inf and NaN have no decimal: the
    readers of times and counts refuse them first (a ValueError here is a bug of theirs)."""
    if not math.isfinite(value):
        raise ValueError(f"no decimal for {value}")
    if value == int(value):
        return str(int(value))
    text = format(Decimal(repr(float(value))), "f")
    return text.rstrip("0").rstrip(".") if "." in text else text


def decimals(value: float) -> int:
    text = decimal_text(abs(value))
    return len(text.split(".")[1]) if "." in text else 0


def choose_precision(values) -> int:
    needed = max((decimals(v) for v in values), default=0)
    return min(MAX_PRECISION, max(DEFAULT_PRECISION, needed))


def rounded(value: float, precision: int) -> float:
    """The value at `precision` decimals (half to even, as decimal rounding)."""
    quantum = Decimal(1).scaleb(-precision)
    return float(Decimal(repr(float(value))).quantize(quantum, rounding=ROUND_HALF_EVEN))


def number_expr(value: float, span) -> Expr:
    """A pnc literal for a double: an int when whole, else a decimal."""
    negative = value < 0
    text = decimal_text(abs(value))
    expr: Expr = DecimalLiteral(text, span=span) if "." in text else Literal(int(text), span=span, type=INT)
    return Unary("-", expr, span=span) if negative else expr
