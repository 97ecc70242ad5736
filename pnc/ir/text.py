"""Text of times and values, as the trace prints them (docs/semantics.md)."""

from __future__ import annotations

from pnc.model import EnumValue, Type, Value


def ticks_to_text(ticks: int, precision: int) -> str:
    return fixed_to_text(ticks, precision)


def fixed_to_text(value: int, precision: int) -> str:
    sign = "-" if value < 0 else ""
    whole, frac = divmod(abs(value), 10 ** precision)
    return f"{sign}{whole}.{frac:0{precision}d}" if precision else f"{sign}{whole}"


def format_value(value: Value, type_: Type, precision: int) -> str:
    if type_.kind == "fixed":
        return fixed_to_text(value, precision)
    if type_.kind == "bool":
        return "true" if value else "false"
    if isinstance(value, EnumValue):
        return value.member
    return str(value)
