"""One error type for every phase, and one way to print it.

Every problem pnc reports about a user's input is a `Diagnostic`: a severity,
a message, a source span, and an optional hint ("did you mean ...?").
`PncError` carries one or more error diagnostics; the CLI catches it, prints
`render()` for each diagnostic and exits with status 2.  Nothing else in pnc
prints errors, so the format is the same for syntax, model, analysis and
code-generation problems.
"""

from __future__ import annotations

import difflib
import functools
from dataclasses import dataclass
from pathlib import Path
from typing import Iterable


@dataclass(frozen=True)
class Span:
    """A place in a source file.  Lines and columns count from 1.

    `end_column` is exclusive and only meaningful when `end_line == line`;
    it sets the width of the caret underline.
    """

    file: str
    line: int
    column: int
    end_line: int | None = None
    end_column: int | None = None

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


#: a span for things that have no text behind them (built in code, defaults)
NO_SPAN = Span("<builtin>", 0, 0)


@dataclass(frozen=True)
class Diagnostic:
    severity: str  # "error" | "warning" | "note"
    message: str
    span: Span = NO_SPAN
    hint: str | None = None

    def render(self, source_text: str | None = None) -> str:
        """`file:line:col: severity: message`, the source line, a caret, the hint."""
        head = f"{self._where()}: {self.severity}: {self.message}"
        lines = [head]
        text = source_text if source_text is not None else _read_source(self.span.file)
        if text is not None and self.span.line:
            source_lines = _lines_of(text)
            if 0 < self.span.line <= len(source_lines):
                width = 1
                if self.span.end_line in (None, self.span.line) and self.span.end_column:
                    width = max(1, self.span.end_column - self.span.column)
                src, column, width = _window(source_lines[self.span.line - 1], self.span.column, width)
                lines.append("    " + src.expandtabs(1))  # a tab is one column, as the caret counts it
                lines.append("    " + " " * (column - 1) + "^" + "~" * (width - 1))
        if self.hint:
            lines.append(f"    hint: {self.hint}")
        return "\n".join(lines)


    def _where(self) -> str:
        """`file:line:col`, just `file` without a line, `pnc` without a file."""
        if self.span.file == NO_SPAN.file:
            return "pnc"
        return str(self.span) if self.span.line else self.span.file


@functools.lru_cache(maxsize=16)
def _lines_of(text: str) -> tuple[str, ...]:
    """A source's lines, split once for all its diagnostics (20,000 warnings about one file
    split it 20,000 times: quadratic).  A str caches its hash, so a hit costs no pass over it."""
    return tuple(text.splitlines())


#: the most of a source line a diagnostic shows (a generated or hostile file may hold a 1 MB line)
SHOWN_LINE = 120


def _window(src: str, column: int, width: int) -> tuple[str, int, int]:
    """The part of a long line around `column`, with `...` where it is cut; the caret's column
    and width in that part."""
    if len(src) <= SHOWN_LINE:
        return src, column, width
    start = max(0, min(column - 1 - SHOWN_LINE // 3, len(src) - SHOWN_LINE))
    part = src[start:start + SHOWN_LINE]
    prefix = "..." if start else ""
    suffix = "..." if start + SHOWN_LINE < len(src) else ""
    column = column - start + len(prefix)
    width = max(1, min(width, len(part) + len(prefix) - column + 1))
    return prefix + part + suffix, column, width


class PncError(Exception):
    """Bad input.  Carries the diagnostics to print; the CLI exits with status 2."""

    def __init__(self, diagnostics: Diagnostic | Iterable[Diagnostic]):
        if isinstance(diagnostics, Diagnostic):
            diagnostics = [diagnostics]
        self.diagnostics = list(diagnostics)
        super().__init__("\n".join(d.message for d in self.diagnostics))

    def render(self) -> str:
        return "\n".join(d.render() for d in self.diagnostics)


def error(message: str, span: Span = NO_SPAN, hint: str | None = None) -> PncError:
    """Shorthand: `raise error("unknown place 'x'", span, hint)`."""
    return PncError(Diagnostic("error", message, span, hint))


def did_you_mean(name: str, known: Iterable[str]) -> str | None:
    """A 'did you mean' hint for a misspelt name, or None when nothing is close."""
    close = difflib.get_close_matches(name, sorted(set(known)), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


_source_cache: dict[str, str | None] = {}


def register_source(file: str, text: str) -> None:
    """Remember a file's text so diagnostics can show it without re-reading."""
    _source_cache[file] = text


def _read_source(file: str) -> str | None:
    if file not in _source_cache:
        try:
            _source_cache[file] = Path(file).read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError):
            _source_cache[file] = None
    return _source_cache[file]
