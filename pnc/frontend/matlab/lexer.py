"""MATLAB's tokens, with the context rules that make MATLAB hard to lex.

- A quote `'` starts a string, except right after a value (`a'`, `x(1)'`),
  where it is the transpose operator.
- Inside `[...]` and `{...}` a space between two values separates elements
  (`[1 2 3]`, `{'p1' 'p2'}`), and so does a space before a sign that is
  glued to its operand (`[a -b]` is two elements, `[a - b]` one).  The lexer
  inserts the comma MATLAB implies, marked `implied`.
- `...` continues a line (the rest of the line is a comment); `%` starts a
  comment; a line holding only `%{` opens a block comment up to a line
  holding only `%}`.
- A line break inside brackets is a row break, kept as a `newline` token so
  the parser can tell it from `;`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from pnc.errors import Span, error

KEYWORDS = frozenset({
    "if", "elseif", "else", "end", "for", "parfor", "while", "switch", "case", "otherwise", "function",
    "return", "break", "continue", "global", "persistent", "try", "catch",
})

_OPERATORS = (".^", ".*", "./", ".\\", ".'", "==", "~=", "!=", "<=", ">=", "&&", "||",
              "+", "-", "*", "/", "\\", "^", "<", ">", "&", "|", "~", "!", "=", ":", ",", ";",
              "(", ")", "[", "]", "{", "}", ".", "@")

_NUMBER = re.compile(r"(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_BLOCK_OPEN = re.compile(r"[ \t]*%\{[ \t]*\r?$")
_BLOCK_CLOSE = re.compile(r"[ \t]*%\}[ \t]*\r?$")


@dataclass(frozen=True)
class Token:
    kind: str          # number | string | name | keyword | op | newline | eof
    text: str          # as written (for strings: the value, quotes removed, '' unescaped)
    span: Span
    space_before: bool = False
    implied: bool = False  # a ',' the lexer inserted between space-separated elements

    def is_op(self, *texts: str) -> bool:
        return self.kind == "op" and self.text in texts

    def is_keyword(self, *texts: str) -> bool:
        return self.kind == "keyword" and self.text in texts


def _ends_value(token: Token | None) -> bool:
    if token is None:
        return False
    if token.kind in ("number", "string", "name"):
        return True
    return token.is_op(")", "]", "}", "'", ".'") or token.is_keyword("end")


class _Lexer:
    def __init__(self, text: str, file: str):
        self.text, self.file = text, file
        self.pos, self.line, self.line_start = 0, 1, 0
        self.tokens: list[Token] = []
        self.brackets: list[str] = []
        self.space = False

    # ---- positions
    def span(self, start: int, end: int) -> Span:
        column = start - self.line_start + 1
        return Span(self.file, self.line, column, self.line, column + max(1, end - start))

    def previous(self) -> Token | None:
        return self.tokens[-1] if self.tokens else None

    def in_list(self) -> bool:
        return bool(self.brackets) and self.brackets[-1] in "[{"

    # ---- the loop
    def run(self) -> list[Token]:
        if _BLOCK_OPEN.match(self.current_line()):
            self.block_comment()
        while self.pos < len(self.text):
            self.step()
        self.tokens.append(Token("eof", "", Span(self.file, self.line, self.pos - self.line_start + 1)))
        return self.tokens

    def step(self) -> None:
        char = self.text[self.pos]
        if char in " \t\r\f":
            self.pos += 1
            self.space = True
        elif char == "\n":
            self.newline_token()
        elif char == "%":
            self.comment()
        elif self.text.startswith("...", self.pos):
            self.continuation()
        elif char == "'" and not self.is_transpose():
            self.string("'")
        elif char == '"':
            self.string('"')
        else:
            self.value_or_operator()

    def newline_token(self) -> None:
        self.emit(Token("newline", "\n", self.span(self.pos, self.pos + 1)))
        self.pos += 1
        self.line, self.line_start = self.line + 1, self.pos
        self.space = False
        if _BLOCK_OPEN.match(self.current_line()):
            self.block_comment()

    def current_line(self) -> str:
        end = self.text.find("\n", self.pos)
        return self.text[self.pos:] if end < 0 else self.text[self.pos:end]

    def block_comment(self) -> None:
        opening = self.span(self.pos, self.pos + 2)
        while self.pos < len(self.text):
            end = self.text.find("\n", self.pos)
            if end < 0:
                break
            closes = _BLOCK_CLOSE.match(self.text[self.pos:end]) is not None
            self.pos = end + 1
            self.line, self.line_start = self.line + 1, self.pos
            if closes:
                return
        raise error("this block comment '%{' is never closed", opening, "close it with a line holding only '%}'")

    def comment(self) -> None:
        end = self.text.find("\n", self.pos)
        self.pos = len(self.text) if end < 0 else end

    def continuation(self) -> None:
        end = self.text.find("\n", self.pos)
        if end < 0:
            self.pos = len(self.text)
            return
        self.pos = end + 1
        self.line, self.line_start = self.line + 1, self.pos
        self.space = True

    def is_transpose(self) -> bool:
        previous = self.previous()
        if self.space and (self.in_list() or self.starts_command()):
            return False  # [a 'b'] and `cd 'folder'` hold strings
        return _ends_value(previous)

    def starts_command(self) -> bool:
        """Is the last token a name that begins a statement (`disp 'x'`)?"""
        if len(self.tokens) < 1 or self.tokens[-1].kind != "name":
            return False
        before = self.tokens[-2] if len(self.tokens) > 1 else None
        return before is None or before.kind == "newline" or before.is_op(";", ",")

    def string(self, quote: str) -> None:
        start, i, parts = self.pos, self.pos + 1, []
        while True:
            if i >= len(self.text) or self.text[i] == "\n":
                raise error("this string is never closed", self.span(start, start + 1),
                            f"end it with {quote} on the same line")
            if self.text[i] == quote:
                if self.text.startswith(quote * 2, i):
                    parts.append(quote)
                    i += 2
                    continue
                break
            parts.append(self.text[i])
            i += 1
        self.emit(Token("string", "".join(parts), self.span(start, i + 1), self.space))
        self.pos = i + 1

    def value_or_operator(self) -> None:
        for pattern, kind in ((_NUMBER, "number"), (_NAME, "name")):
            match = pattern.match(self.text, self.pos)
            if match:
                text = match.group()
                kind = "keyword" if kind == "name" and text in KEYWORDS else kind
                self.emit(Token(kind, text, self.span(self.pos, match.end()), self.space))
                self.pos = match.end()
                return
        operator = next((op for op in (*_OPERATORS, "'") if self.text.startswith(op, self.pos)), None)
        if operator is None:
            char = self.text[self.pos]
            raise error(f"unexpected character {char!r}", self.span(self.pos, self.pos + 1))
        self.emit(Token("op", operator, self.span(self.pos, self.pos + len(operator)), self.space))
        self.pos += len(operator)
        self.track_brackets(operator)

    def track_brackets(self, operator: str) -> None:
        if operator in "([{":
            self.brackets.append(operator)
        elif operator in ")]}" and self.brackets:
            self.brackets.pop()

    # ---- emitting, with the implied commas of [a b] and {'x' 'y'}
    def emit(self, token: Token) -> None:
        if self.in_list() and token.space_before and _ends_value(self.previous()) and self.begins_value(token):
            self.tokens.append(Token("op", ",", token.span, False, implied=True))
        self.tokens.append(token)
        self.space = False

    def begins_value(self, token: Token) -> bool:
        if token.kind in ("number", "string", "name"):
            return True
        if token.is_op("(", "[", "{", "@"):
            return True
        following = self.text[self.pos + len(token.text):][:1]  # tokens are emitted before the lexer moves on
        if token.is_op("+", "-"):
            return following not in (" ", "\t")
        if token.is_op("~", "!"):
            return following != "="
        return False


def tokenize(text: str, file: str) -> list[Token]:
    """The tokens of a .m file; lexical errors are PncErrors with a location."""
    return _Lexer(text, file).run()
