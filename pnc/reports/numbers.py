"""Counts in words ("1 place", "2.98 × 10²⁸ states"): the reports' and `pnc check`'s, in a module of
its own so that `pnc check` does not import the analysis results the reports read."""

from __future__ import annotations

SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def short_count(value: int | None) -> str:
    """A count as people read it: 14, 1,234,567, 2.98 × 10²⁸ (exact in the JSON)."""
    if value is None:
        return "unknown"
    if value < 10**9:
        return f"{value:,}"
    exponent = len(str(value)) - 1
    return f"{value / 10**exponent:.2f} × 10{str(exponent).translate(SUPERSCRIPT)}"


def count_text(value: int | None) -> str:
    """short_count, with the exact number after a short one."""
    short = short_count(value)
    return short if value is None or value < 10**9 else f"{short} ({value:,})"


def counted(n: int, word: str) -> str:
    """'1 place', '2 places', '3 properties', '2.98 × 10²⁸ (29,830,...) states'."""
    if n == 1:
        return f"1 {word}"
    return f"{count_text(n)} " + (f"{word[:-1]}ies" if word.endswith("y") else f"{word}s")
