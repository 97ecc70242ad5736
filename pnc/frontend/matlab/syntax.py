"""MATLAB syntax nodes: frozen, each with the span of its text.

`Apply` is MATLAB's ambiguous `f(x)`: a call or an index, decided when the
program runs (by what `f` is).  `Brackets` is `[...]` or `{...}` with its rows;
`row_breaks` are where a row ended: a `;`, or a line break (which MATLAB
reads as `;` too, and which GPenSIM users often mean as a continuation).
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.errors import Span


@dataclass(frozen=True)
class Node:
    span: Span


# ---- expressions
@dataclass(frozen=True)
class Number(Node):
    value: float
    text: str


@dataclass(frozen=True)
class String(Node):
    value: str


@dataclass(frozen=True)
class Ident(Node):
    name: str


@dataclass(frozen=True)
class Colon(Node):
    """A bare `:` as an index (`x(:)`)."""


@dataclass(frozen=True)
class EndIndex(Node):
    """`end` inside an index (`x(end)`)."""


@dataclass(frozen=True)
class Field(Node):
    base: Node
    name: str


@dataclass(frozen=True)
class DynamicField(Node):
    base: Node
    name: Node


@dataclass(frozen=True)
class Apply(Node):
    base: Node
    args: tuple[Node, ...]


@dataclass(frozen=True)
class CellIndex(Node):
    base: Node
    args: tuple[Node, ...]


@dataclass(frozen=True)
class Brackets(Node):
    kind: str                        # "[" | "{"
    rows: tuple[tuple[Node, ...], ...]
    row_breaks: tuple[tuple[Span, str], ...] = ()  # (where, ";" or "newline") after each row but the last


@dataclass(frozen=True)
class BinOp(Node):
    op: str
    left: Node
    right: Node


@dataclass(frozen=True)
class UnOp(Node):
    op: str  # "-" | "+" | "~"
    operand: Node


@dataclass(frozen=True)
class Transpose(Node):
    operand: Node


@dataclass(frozen=True)
class Range(Node):
    start: Node
    step: Node | None
    stop: Node


@dataclass(frozen=True)
class FunctionHandle(Node):
    """`@name` or `@(args) body`."""

    name: str | None
    params: tuple[str, ...] = ()
    body: Node | None = None


# ---- statements
@dataclass(frozen=True)
class Assign(Node):
    targets: tuple[Node, ...]   # Ident / Field / Apply / CellIndex chains; several for [a, b] = f(...)
    value: Node


@dataclass(frozen=True)
class ExprStmt(Node):
    expr: Node


@dataclass(frozen=True)
class If(Node):
    clauses: tuple[tuple[Node, tuple[Node, ...]], ...]   # (condition, body) for if and each elseif
    otherwise: tuple[Node, ...] | None


@dataclass(frozen=True)
class Switch(Node):
    subject: Node
    cases: tuple[tuple[Node, tuple[Node, ...]], ...]
    otherwise: tuple[Node, ...] | None


@dataclass(frozen=True)
class For(Node):
    var: str
    iterable: Node
    body: tuple[Node, ...]


@dataclass(frozen=True)
class While(Node):
    condition: Node
    body: tuple[Node, ...]


@dataclass(frozen=True)
class Try(Node):
    body: tuple[Node, ...]
    handler: tuple[Node, ...]


@dataclass(frozen=True)
class Global(Node):
    names: tuple[str, ...]
    persistent: bool = False


@dataclass(frozen=True)
class Jump(Node):
    kind: str  # "break" | "continue" | "return"


@dataclass(frozen=True)
class Command(Node):
    """Command syntax: `clear all`, `hold on`, `format long`."""

    name: str
    words: tuple[str, ...]


@dataclass(frozen=True)
class Function(Node):
    name: str
    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    body: tuple[Node, ...]


@dataclass(frozen=True)
class MFile:
    """A parsed .m file: a script (its statements) and the functions it defines
    (for a function file, the first one is the file's own)."""

    path: str
    script: tuple[Node, ...]
    functions: tuple[Function, ...]

    @property
    def is_function_file(self) -> bool:
        return not self.script and bool(self.functions)

    def function(self, name: str) -> Function | None:
        return next((f for f in self.functions if f.name == name), None)


def walk(node):
    """Every node under `node` (itself included), depth first, in source order."""
    stack = [node]
    while stack:
        current = stack.pop()
        if isinstance(current, (tuple, list)):
            stack.extend(reversed(current))
            continue
        if not isinstance(current, Node):
            continue
        yield current
        children = [getattr(current, name) for name in current.__dataclass_fields__ if name != "span"]
        stack.extend(reversed(children))


def calls(node, name: str):
    """The `name(...)` applications under `node`."""
    return [n for n in walk(node) if isinstance(n, Apply) and isinstance(n.base, Ident) and n.base.name == name]
