"""The typed model: what every phase after the parser works on.

Everything here is a frozen dataclass and every element carries the `Span` of
the text it came from, so any later phase can point back at the source.  No
Lark object ever appears in these types.

Numbers.  All fixed-point values and all times are *scaled integers*: a model
has one `precision` d (decimal places, default 3), a fixed-point value v is
stored as the int round(v * 10**d), and one tick of the clock is 10**-d time
units (TU).  So `0.25` at precision 3 is the int 250, and a firing time of
0.25 TU is 250 ticks.  This is exact and identical in Python and C (int64).
`int` values are plain integers.  See docs/language.md, "Numbers and time".

Expressions are a small tree (`Expr` subclasses).  The parser builds them
with `type=None`; `pnc.frontend.validate` returns the same tree with every `type`
filled in and every name resolved, so later phases never look names up.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from pnc.errors import NO_SPAN, Span
from pnc.model.arcs import ArcKind
from pnc.model.properties import Property

# --------------------------------------------------------------------------
# Types of the run-time logic


@dataclass(frozen=True)
class Type:
    """`kind` is one of "int", "fixed", "bool", "enum", "record"; `name` names
    the enum or record type for those kinds."""

    kind: str
    name: str | None = None

    def __str__(self) -> str:
        return self.name if self.kind in ("enum", "record") else self.kind


INT = Type("int")
FIXED = Type("fixed")
BOOL = Type("bool")


@dataclass(frozen=True)
class EnumDecl:
    name: str
    members: tuple[str, ...]
    span: Span = NO_SPAN


@dataclass(frozen=True)
class FieldDecl:
    """A field of a token type, optionally with a range [low, high] that every
    token must respect (raw values once validated; expressions as parsed)."""

    name: str
    type: Type
    span: Span = NO_SPAN
    low: object = None
    high: object = None
    # `field: time;`: an absolute time of the model's clock, a fixed >= 0; the generated C keeps its low
    # 32 bits of ticks and reads them as the time nearest its clock (docs/language.md, "Times in tokens")
    clock: bool = False

    def in_range(self, value) -> bool:
        return (self.low is None or value >= self.low) and (self.high is None or value <= self.high)


@dataclass(frozen=True)
class RecordDecl:
    """A structured token type: `token Command { module: Module; ... }`."""

    name: str
    fields: tuple[FieldDecl, ...]
    span: Span = NO_SPAN

    def field_names(self) -> tuple[str, ...]:
        return tuple(f.name for f in self.fields)

    def is_colour_set(self) -> bool:
        """A bool field or more: a set of colours, merged by OR (GPenSIM's union); its other fields are
        values (GPenSIM's colours read as strings and numbers), which an output token starts at zero."""
        return any(f.type.kind == "bool" for f in self.fields)


# --------------------------------------------------------------------------
# Values.  An int/fixed value is a Python int (fixed already scaled), a bool is
# a bool, an enum value is an `EnumValue`, a token is a `TokenValue`.


@dataclass(frozen=True)
class EnumValue:
    enum: str
    member: str

    def __str__(self) -> str:
        return self.member


@dataclass(frozen=True)
class TokenValue:
    """A structured token: field values in the record's field order."""

    record: str
    values: tuple["Value", ...]


Value = Union[int, bool, EnumValue, TokenValue]

# --------------------------------------------------------------------------
# Expressions


@dataclass(frozen=True)
class Expr:
    span: Span = field(default=NO_SPAN, kw_only=True)
    type: Type | None = field(default=None, kw_only=True)


@dataclass(frozen=True)
class Literal(Expr):
    """A constant value (ints, scaled fixed, bools, enum values).  Named
    constants are folded into literals by the validator."""

    value: Value


@dataclass(frozen=True)
class Name(Expr):
    """An unresolved name, as parsed.  The validator replaces it with a
    `VarRef`, a `Literal` (constant or enum member) or a `Field`."""

    name: str


@dataclass(frozen=True)
class VarRef(Expr):
    name: str


@dataclass(frozen=True)
class Field(Expr):
    """`cmd.degrees`: a field of the token bound by a `select`."""

    token: str
    field: str


@dataclass(frozen=True)
class Now(Expr):
    """The current time in TU (a fixed-point value)."""


@dataclass(frozen=True)
class TokenCount(Expr):
    """`tokens(pX)`: the number of tokens in a place (an int)."""

    place: str


@dataclass(frozen=True)
class Unary(Expr):
    op: str  # "-" | "not"
    operand: Expr


@dataclass(frozen=True)
class Binary(Expr):
    op: str  # "+" "-" "*" "/" "mod" "==" "!=" "<" "<=" ">" ">=" "and" "or"
    left: Expr
    right: Expr


@dataclass(frozen=True)
class Call(Expr):
    """Built-in functions: abs, min, max, clamp, int, fixed, and the random draws of
    pnc.model.draws (randi, unifrnd, rand, randn, normrnd, exprnd)."""

    func: str
    args: tuple[Expr, ...]
    # a random draw's number in its logic block (the order written), set by the validator:
    # the key of its value in the run's stream (docs/semantics.md, "Random draws")
    site: int | None = field(default=None, kw_only=True)
    # a draw in a guard: re-drawn at every moment the guard is evaluated at (the instant under pnc's rules,
    # the loop under GPenSIM's), so a transition that waits on it is re-examined as one that reads `now`
    moment: bool = field(default=False, kw_only=True)


@dataclass(frozen=True)
class Element(Expr):
    """`X[i]`: element i (1 to its length, as MATLAB counts) of the array X, whose values are drawn or
    given when the run starts and never change (docs/language.md, "Arrays")."""

    array: str
    index: Expr


@dataclass(frozen=True)
class Conditional(Expr):
    """`if c then a else b` as an expression."""

    condition: Expr
    then: Expr
    otherwise: Expr


@dataclass(frozen=True)
class TokenLiteral(Expr):
    """`Command{module: HN, degrees: 5, ...}` (only in `m0` and token pushes)."""

    record: str
    fields: tuple[tuple[str, Expr], ...]


# --------------------------------------------------------------------------
# Statements (the bodies of `on start` / `on complete`)


@dataclass(frozen=True)
class Stmt:
    span: Span = field(default=NO_SPAN, kw_only=True)


@dataclass(frozen=True)
class Assign(Stmt):
    var: str
    value: Expr


@dataclass(frozen=True)
class SetField(Stmt):
    """`o.f = value;` in `on start`: a field of the transition's output token
    (`output o;`, docs/language.md "Run-time logic")."""

    token: str
    field: str
    value: Expr


@dataclass(frozen=True)
class If(Stmt):
    condition: Expr
    then: tuple[Stmt, ...]
    otherwise: tuple[Stmt, ...] = ()


@dataclass(frozen=True)
class Warn(Stmt):
    """`warn "text";` writes a `warn` event to the trace; the run goes on."""

    message: str


@dataclass(frozen=True)
class Fail(Stmt):
    """`fail "text";` stops the run with an `error` event."""

    message: str


# --------------------------------------------------------------------------
# The net structure


@dataclass(frozen=True)
class Place:
    name: str
    span: Span = NO_SPAN
    token_type: str | None = None  # record name for a place of structured tokens
    capacity: int | None = None    # declared queue capacity (`pX: Command[32]`)
    module: str | None = None      # the module that first declared it


@dataclass(frozen=True)
class Transition:
    name: str
    span: Span = NO_SPAN
    module: str | None = None


@dataclass(frozen=True)
class Arc:
    """An arc place->transition or transition->place.  Its `kind` says what it
    does (`pnc.model.arcs.ARC_RULES`): a normal arc moves tokens, an inhibitor
    arc (always place->transition) lets the transition fire only while
    tokens(place) < weight."""

    source: str
    target: str
    weight: int = 1
    kind: ArcKind = ArcKind.NORMAL
    span: Span = NO_SPAN


@dataclass(frozen=True)
class Port:
    place: str
    direction: str = "inout"  # "in" | "out" | "inout"
    span: Span = NO_SPAN
    unstated: bool = field(default=False, compare=False)  # inout because no direction was written (lint warns)


@dataclass(frozen=True)
class Variable:
    """A global variable ("pigeon hole"), optionally with a range [low, high]
    that every assignment must respect (a run-time error otherwise)."""

    name: str
    type: Type
    initial: Value
    low: Value | None = None
    high: Value | None = None
    span: Span = NO_SPAN
    module: str | None = None
    unit: str | None = None  # `unit "°"`: what the values measure, for plots and reports
    # `input` / `output` (docs/language.md, "Inputs and outputs"): "input" is written by the environment and only
    # read by the net; "output" is written by the net and read by the environment (a set-point, an enable line)
    direction: str = "var"
    follows: str | None = None  # an input's output: what the ideal plant (measured = commanded) copies into it

    @property
    def is_input(self) -> bool:
        return self.direction == "input"

    @property
    def is_output(self) -> bool:
        return self.direction == "output"


@dataclass(frozen=True)
class Constant:
    name: str
    type: Type
    value: Value
    span: Span = NO_SPAN


@dataclass(frozen=True)
class ArraySource:
    """How an array's values are made when the run starts (pnc.model.draws.array_values): `op` "list"
    (`values`: raw values), "draw" (one draw of `draw` on the raw `args` per element), or "sort",
    "reverse", "shuffle" of `inner`."""

    op: str
    values: tuple[int, ...] = ()
    draw: str | None = None
    args: tuple[int, ...] = ()
    inner: "ArraySource | None" = None

    def stages(self) -> tuple[tuple, ...]:
        """The steps from the innermost out, as every execution reads them: ("list", values) or ("draw",
        kind, args), then ("sort",), ("reverse",) or ("shuffle",) for each step around it."""
        if self.inner is not None:
            return self.inner.stages() + ((self.op,),)
        return (("list", self.values),) if self.op == "list" else (("draw", self.draw, self.args),)


@dataclass(frozen=True)
class Array:
    """A read-only array (`array X: fixed[n] = ...;`): its `length` values of `type` are made when the
    run starts, from the run's seed where `source` draws, and logic reads them with `X[i]`."""

    name: str
    type: Type
    length: int
    source: ArraySource
    span: Span = NO_SPAN
    module: str | None = None


@dataclass(frozen=True)
class Select:
    """`select cmd from pX where <cond>`: bind the first token of pX, in FIFO
    order, for which cond holds.  No match: the transition may not start.
    `takes` False (`peek cmd from pX where <cond>`): the token only guards the
    start; the arc from pX takes the tokens it takes without a select."""

    var: str
    place: str
    where: Expr | None = None
    span: Span = NO_SPAN
    takes: bool = True


@dataclass(frozen=True)
class Logic:
    """The run-time ("soft-coded") logic of one transition."""

    transition: str
    selects: tuple[Select, ...] = ()
    guard: Expr | None = None
    firing_time: Expr | None = None  # evaluated at start, after on_start
    on_start: tuple[Stmt, ...] = ()
    on_complete: tuple[Stmt, ...] = ()
    span: Span = NO_SPAN
    # `output o;`: the token put into the typed output places, made at the start
    # from the field-wise OR of the tokens of its type taken (a colour set's union)
    output: str | None = None


@dataclass(frozen=True)
class Module:
    """One GPenSIM DEF file: a named piece of net (plus its logic)."""

    name: str
    title: str = ""
    places: tuple[Place, ...] = ()
    transitions: tuple[Transition, ...] = ()
    arcs: tuple[Arc, ...] = ()
    ports: tuple[Port, ...] = ()
    variables: tuple[Variable, ...] = ()
    logic: tuple[Logic, ...] = ()
    span: Span = NO_SPAN
    properties: tuple[Property, ...] = ()  # declared in the module (`property NAME: ...;`)
    # where it came from (for pictures and reports), not what it means: a
    # model printed flat by pnc.backends.printer is the same model
    instance_of: str | None = field(default=None, compare=False)          # its template, if any
    arguments: tuple[tuple[str, str], ...] = field(default=(), compare=False)  # (parameter, argument text)


@dataclass(frozen=True)
class Dynamics:
    """The main simulation file's initial dynamics.  Times are in ticks.

    `semantics` chooses the run-time rules every execution applies:
    "pnc" (docs/semantics.md) or "gpensim" (GPenSIM v10's sampled loop,
    docs/gpensim.md), whose clock step is `delta_time` (GPenSIM's DELTA_TIME;
    None: a quarter of the smallest firing time), which starts at `start_at`
    and, without `stop_at`, ends after `max_loop` loops (None: GPenSIM's 200)."""

    m0: tuple[tuple[str, int | tuple[TokenValue, ...]], ...] = ()
    firing_times: tuple[tuple[str, int], ...] = ()  # explicit ft per transition
    default_firing_time: int = 0                    # `allothers`
    priorities: tuple[tuple[str, int], ...] = ()    # ip; default 0, higher first
    # ip entries that name an int variable: the transition's priority is its current value (GPenSIM's
    # priorset/priorinc/priordec; `priorities` holds its initial value)
    priority_vars: tuple[tuple[str, str], ...] = ()
    stop_at: int | None = None
    span: Span = NO_SPAN
    semantics: str = "pnc"                          # "pnc" | "gpensim"
    delta_time: int | None = None
    max_loop: int | None = None
    start_at: int = 0


@dataclass(frozen=True)
class SourceFile:
    path: str
    sha256: str


@dataclass(frozen=True)
class Model:
    """A composed, resolved, validated model (the result of `pnc.frontend.load.load`).

    Places and transitions are in their composition order: modules in the
    order the model lists them, elements in declaration order within each
    module, a shared place where it first appears.  That order is the
    index order of the flat net and the tie-break order of the simulator.
    """

    name: str
    modules: tuple[Module, ...]
    places: tuple[Place, ...]
    transitions: tuple[Transition, ...]
    arcs: tuple[Arc, ...]
    ports: tuple[Port, ...] = ()
    enums: tuple[EnumDecl, ...] = ()
    records: tuple[RecordDecl, ...] = ()
    constants: tuple[Constant, ...] = ()
    variables: tuple[Variable, ...] = ()
    logic: tuple[Logic, ...] = ()
    dynamics: Dynamics = Dynamics()
    precision: int = 3
    sources: tuple[SourceFile, ...] = ()
    span: Span = NO_SPAN
    properties: tuple[Property, ...] = ()  # every property: the modules' ones, then the top level's
    arrays: tuple[Array, ...] = ()  # read-only, made when the run starts (docs/language.md, "Arrays")

    # ---- lookups (cheap helpers; the model itself stays frozen) ----
    def place(self, name: str) -> Place:
        return next(p for p in self.places if p.name == name)

    def transition(self, name: str) -> Transition:
        return next(t for t in self.transitions if t.name == name)

    def logic_of(self, transition: str) -> Logic | None:
        return next((lg for lg in self.logic if lg.transition == transition), None)

    def record(self, name: str) -> RecordDecl:
        return next(r for r in self.records if r.name == name)

    def inputs(self) -> tuple[Variable, ...]:
        """The variables the environment writes, in declaration order."""
        return tuple(v for v in self.variables if v.is_input)

    def outputs(self) -> tuple[Variable, ...]:
        """The variables the environment reads, in declaration order."""
        return tuple(v for v in self.variables if v.is_output)

    def enum(self, name: str) -> EnumDecl:
        return next(e for e in self.enums if e.name == name)

    def firing_time(self, transition: str) -> int:
        """The constant firing time in ticks (a `firing_time` expression in the
        transition's logic overrides it at run time)."""
        return dict(self.dynamics.firing_times).get(transition, self.dynamics.default_firing_time)

    def priority(self, transition: str) -> int:
        """The priority the run starts with (a priority variable's initial value)."""
        var = self.priority_var(transition)
        if var is not None:
            return int(next(v.initial for v in self.variables if v.name == var))
        return dict(self.dynamics.priorities).get(transition, 0)

    def priority_var(self, transition: str) -> str | None:
        """The int variable whose value is the transition's priority, or None: fixed."""
        return dict(self.dynamics.priority_vars).get(transition)

    def tick_scale(self) -> int:
        """Ticks per TU, 10**precision; also the scale of fixed-point values."""
        return 10 ** self.precision
