"""What the symbolic executor (pnc.frontend.gpensim.symbolic) works with and
produces: run-time values (`Sym`), constants (`Const`), the paths through a
transition's processors (`Path`), and the tree of them (`Fork`, `Leaf`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from pnc.errors import Span
from pnc.frontend.matlab.syntax import Function
from pnc.frontend.matlab.values import Value
from pnc.model import INT, Binary, Expr, Literal, Unary


class Untranslatable(Exception):
    def __init__(self, reason: str, span: Span):
        super().__init__(reason)
        self.reason, self.span = reason, span


@dataclass(frozen=True)
class Sym:
    """A run-time value (see the module docstring)."""

    type: str   # "bool" | "int" | "fixed" | "enum:<Name>"
    g: Expr
    s: Expr
    q: Expr

    @staticmethod
    def same(type_: str, expr: Expr) -> "Sym":
        return Sym(type_, expr, expr, expr)

    def map(self, type_: str, build) -> "Sym":
        """`build(expr)` in each of the three views."""
        return Sym(type_, build(self.g), build(self.s), build(self.q))

    def join(self, other: "Sym", type_: str, build) -> "Sym":
        """`build(mine, other's)` in each of the three views."""
        return Sym(type_, build(self.g, other.g), build(self.s, other.s), build(self.q, other.q))


@dataclass(frozen=True)
class Const:
    """A value known when the model is read; `name` is the pnc constant that stands for it."""

    value: Value
    name: str | None = None


@dataclass(frozen=True)
class LeftOut:
    """The value of a local variable that a statement pnc left out would have set: whatever uses
    it is left out too (named with the statement it came from)."""

    name: str
    span: Span


@dataclass(frozen=True)
class Omission:
    """A statement of a processor pnc left out: where, why, and what that changes in the run."""

    transition: str
    span: Span
    reason: str
    effect: str
    locals_only: tuple[str, ...] | None = None   # the local variables it sets, when that is all it does
    kept: bool = False                           # translated, but it runs at other moments than in GPenSIM


@dataclass(frozen=True)
class Marker:
    """`global_info`, GPenSIM's `PN`, the processor's `transition` argument."""

    kind: str


@dataclass(frozen=True)
class TokenIds:
    """`tokIDs('p')`: the ids of the tokens in a place (pnc holds their number)."""

    place: str
    span: Span


@dataclass(frozen=True)
class TokenColours:
    """`get_color('p', tokID)`: the colours of the token selection `var` found in p."""

    var: str
    place: str
    span: Span


@dataclass(frozen=True)
class ColourItem:
    """`colors{k}` of get_color's colours: the k-th colour (1-based) of the token selection `var`
    found, a string or a number written as text.  pnc holds it in the colour set's value field
    `at<k>` (docs/gpensim.md, "Colours read back")."""

    var: str
    place: str
    index: int
    span: Span


@dataclass(frozen=True)
class NumberText:
    """`num2str(x)` of a run-time number: its text, as a colour holds it (pnc keeps the number)."""

    sym: Sym


@dataclass(frozen=True)
class ArrayText:
    """`global_info.C(i)` of a row of strings the main file shuffles (`C(randperm(n))`): element i of
    pnc's array `array` (of the enum `enum`, a member per string), made when the run starts."""

    array: str
    enum: str
    members: tuple[tuple[str, str], ...]   # (the string, its enum member)
    index: Sym
    span: Span


@dataclass(frozen=True)
class ColourList:
    """`transition.new_color = {...}` with colours known only at run time: each item a Const string,
    a ColourItem or a NumberText."""

    items: tuple


#: the kinds of value a colour position holds: text (an enum of the strings written) or a number
TEXT = "text"


@dataclass(frozen=True)
class Selection:
    """A colour selector (`tokenAnyColor('p', 1, {'red'})`): pnc's `select var from p where ...`.
    `kind` is the selector's name, `colours` the colours it names."""

    var: str
    place: str
    kind: str
    colours: tuple[str, ...]
    span: Span

    def same_as(self, other: Selection) -> bool:
        return (self.place, self.kind, self.colours) == (other.place, other.kind, other.colours)


@dataclass
class TransitionArg:
    """The `transition` struct a processor receives and returns."""

    name: str
    fields: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Variable:
    name: str       # pnc's variable
    type: str


@dataclass(frozen=True)
class ArrayField:
    """A global_info array of numbers known when the model is read that processors only shorten
    (`X = X(2:end)`, `X(end) = []`, `X = []`): pnc keeps it as two int variables, the positions of
    its first and last elements left (`<X>_first`, `<X>_last`; 1 and N at the start)."""

    name: str                  # the global_info field
    values: tuple[float, ...]
    first: str                 # pnc's variables
    last: str
    # an array the main file draws (pnc.frontend.matlab.values.Drawn): its values are pnc's array `array`,
    # made when the run starts; `values` is then empty
    drawn: object = None
    array: str = ""

    @property
    def length(self) -> int:
        return self.drawn.length if self.drawn is not None else len(self.values)

    @property
    def element_kind(self) -> str:
        """"int" or "fixed": what its elements are (randi draws ints; a list of whole numbers is ints)."""
        if self.drawn is None:
            return "int" if all(float(v) == int(v) for v in self.values) else "fixed"
        base = self.drawn.stages[0]
        if base[0] == "list":
            return "int" if all(float(v).is_integer() for v in base[1]) else "fixed"
        return "int" if base[1] == "randi" else "fixed"


@dataclass(frozen=True)
class ArrayView:
    """The elements `first .. last` (int Syms, 1-based) of an ArrayField, as a path has it now."""

    array: ArrayField
    first: "Sym"
    last: "Sym"


def array_length(view: ArrayView, span: Span) -> "Sym":
    """The number of elements a view holds: last - first + 1."""
    one = Literal(1, span=span, type=INT)
    return view.last.join(view.first, "int", lambda a, b: Binary("+", Binary("-", a, b, span=span), one, span=span))


@dataclass(frozen=True)
class SymRange:
    """`a:b` with a run-time end (`2:end` of an ArrayView), step 1."""

    start: object
    stop: object


@dataclass
class Path:
    locals: dict = field(default_factory=dict)
    assigned: dict = field(default_factory=dict)      # global_info field -> its Sym after this path's assignments
    effects: list = field(default_factory=list)       # pnc statements (q view), in order
    fires: list = field(default_factory=list)         # (fire value, span) of each processor run so far
    acquired: list = field(default_factory=list)      # (resource, instances, span)
    released: list = field(default_factory=list)      # (owner transition, span)
    colours: list = field(default_factory=list)       # spans of colour assignments
    selections: list = field(default_factory=list)    # Selection of each token* colour selector called
    paint: tuple | None = None                        # transition.new_color's colours (None: not assigned)
    copy: str | None = None                           # new_color = get_color(...): the selection copied
    values: tuple | None = None                       # new_color's colours in order: (item, its pnc value)
    picks: dict = field(default_factory=dict)         # place -> the token* function that last picked from it
    override: bool = False                            # transition.override
    handed: Span | None = None                        # where transition.selected_tokens was assigned
    first_effect: Span | None = None
    facts: list = field(default_factory=list)          # (condition, its value) of the forks taken to get here
    stopped: bool = False                              # ends in error(...): the run stops there
    drawn: dict = field(default_factory=dict)          # (file, line, column) of a draw -> times drawn on this path
    # copies of a priority a local read before a priorset changed it: copy -> (its place in effects,
    # the priority variable, span), made only if the local is read afterwards; and how many per variable
    pending_copies: dict = field(default_factory=dict)
    copies: dict = field(default_factory=dict)

    def known(self, value):
        """A condition this path has already decided, as a Const; else the value itself.  A decided
        `a and b` decided a and b too (`if fire && n > 1`), a failed `a or b` both, `not a` a."""
        for condition, outcome in self.facts:
            for implied, holds in _implied(condition, outcome):
                if _same(value, implied):
                    return Const(holds)
        return value


def _same(a, b) -> bool:
    """The same run-time value: equal in the views that read the state the attempt started from (a
    local's `q` view may since read a copy of a variable the actions changed)."""
    if isinstance(a, Sym) and isinstance(b, Sym):
        return (a.type, a.g, a.s) == (b.type, b.g, b.s)
    return a == b


def _implied(condition, outcome: bool):
    """(condition, outcome) and what it decides of the conditions it is made of."""
    yield condition, outcome
    if not isinstance(condition, Sym):
        return
    views = (condition.g, condition.s, condition.q)
    if all(isinstance(x, Unary) and x.op == "not" for x in views):
        yield from _implied(Sym("bool", *(x.operand for x in views)), not outcome)
    elif all(isinstance(x, Binary) and x.op == ("and" if outcome else "or") for x in views):
        for side in ("left", "right"):
            yield from _implied(Sym("bool", *(getattr(x, side) for x in views)), outcome)


@dataclass
class Leaf:
    path: Path


@dataclass
class Fork:
    condition: Sym
    then: object
    otherwise: object
    span: Span
    effects_before: int = 0   # the assignments made on the way here (the same in both branches)


@dataclass(frozen=True)
class Processor:
    """One processor function, run for one transition."""

    function: Function
    file: str
    kind: str   # "pre" | "post"


@dataclass
class Context:
    """What the executor knows about the model."""

    transition: str
    inputs: dict[str, int]                 # input place -> weight, of this transition
    places: set[str]
    transitions: set[str]
    variables: dict[str, Variable]         # global_info fields processors assign -> pnc variables
    constants: dict[str, Value]            # global_info fields processors only read -> their values
    enums: dict[str, tuple[str, ...]]      # enum type -> members (string-valued variables)
    resources: set[str]
    counters: dict[str, str]               # transition -> its times-fired variable (asked for on the way)
    find_function: object = None           # name -> (Function, file) of a helper function, or None
    priorities: dict = field(default_factory=dict)  # transition -> its priority variable (priorset, get_priority)
    arrays: dict = field(default_factory=dict)    # global_info field -> ArrayField (numbers, only shortened)
    text_arrays: dict = field(default_factory=dict)  # global_info field -> (pnc array, enum, members, Drawn) read
    int_copies: set = field(default_factory=set)  # <int variable>_read: a value read before it changed
    used_constants: set[str] = field(default_factory=set)
    numbers: list = field(default_factory=list)    # the decimals the logic writes (they choose the precision)
    dropped: list = field(default_factory=list)   # (what, span) of printing statements left out
    widen: dict = field(default_factory=dict)      # variable -> type its assignments need
    omitted: dict = field(default_factory=dict)    # (transition, span) -> Omission, the statements left out
    read_left_out: set = field(default_factory=set)  # (transition, line, column) of left-out values read later
    # colours read back by position (colors{k}): position -> TEXT / "int" / "fixed", as the last pass
    # decided (`slot_types`) and as this pass uses them (`slot_uses`: position -> kinds); the strings
    # written into text positions (the members of their enum)
    slot_types: dict = field(default_factory=dict)
    slot_uses: dict = field(default_factory=dict)
    slot_texts: set = field(default_factory=set)
    slot_reads: dict = field(default_factory=dict)   # (transition, place) -> span of a colors{k} read there
    slot_writes: dict = field(default_factory=dict)  # (transition, position) -> the kinds it writes there
    unwritten: bool = False                          # colours read by position that no new_color writes
    painted: bool = False                            # some transition.new_color is assigned
    slot_text_reads: dict = field(default_factory=dict)  # (transition, place, position) -> span: a string
    #                                                      compared where pnc holds numbers
    undrawn: set = field(default_factory=set)  # (transition, file, line, column) of draws read in several places
    redrawn: set = field(default_factory=set)  # (transition, file, line, column) of draws made twice on a path
    #                                            (a loop, a helper called twice): several numbers, one site


def identifier(name: str) -> str:
    text = re.sub(r"[^A-Za-z0-9_]", "_", name)
    return text if text and not text[0].isdigit() else "_" + text


def enum_member(value: str) -> str:
    """An enum member for a string value of global_info."""
    return identifier(value)


def numeric_type(a: str, b: str) -> str:
    for kind in (a, b):
        if kind not in ("int", "fixed"):
            raise Untranslatable(f"arithmetic on a {kind} value", Span("<processor>", 0, 0))
    return "fixed" if "fixed" in (a, b) else "int"
