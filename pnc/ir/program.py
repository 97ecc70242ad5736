"""The IR: one lowered program that every execution reads (docs/ir.md).

It is data only: frozen tables of integers and names, no `Model`, no source
text of any target.  `pnc.ir.lower` builds it from a validated model and the
analyser's proven bounds; the Python runtime, the Python and C back ends and
`pnc simulate` only read it.

Values.  Every run-time value is an int64 *raw* value: ints as they are,
fixed-point values scaled by `scale`, bools 0/1, enum members by their index.

Logic.  The logic of a transition is an instance of a shared `Logic` body:
the body refers to variables, places, bound tokens and the numbers that
differ between instances only through *parameters*, and each instance
(transition) has one row of parameter values.  The 22 axes of the humanoid
are 22 rows of the same ten bodies.

Expressions are `Const`, `Param`, `Var`, `Tokens`, `TokenField`, `Clock`, `Element` (an array's) and
`Op` nodes; `Op.op` is one of `OPS` (the arithmetic is pnc.model.evaluate's,
and every runtime implements each op exactly so).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Union

from pnc.ir.limits import Limits

# --------------------------------------------------------------------------
# Expressions


@dataclass(frozen=True)
class Const:
    value: int


@dataclass(frozen=True)
class Param:
    """A number that differs between the instances of a body: its row's entry."""

    index: int


@dataclass(frozen=True)
class Var:
    """The variable named by parameter `param`."""

    param: int


@dataclass(frozen=True)
class Tokens:
    """The token count of the place named by parameter `param`."""

    param: int


@dataclass(frozen=True)
class TokenField:
    """Field `field` (its index in the record) of the token in the slot named by parameter `param`."""

    param: int
    field: int


@dataclass(frozen=True)
class Element:
    """Element `index` (from 1) of array `array` (its place in Program.arrays); outside 1 .. its length
    is the error `index of <array> out of range`."""

    array: int
    index: "Node"


@dataclass(frozen=True)
class Clock:
    """`now`, in ticks (a fixed-point value: one tick is one unit of the scale)."""


#: op -> number of arguments.  Checked ops raise `overflow` / `division by zero`
#: exactly where pnc.model.evaluate does; `and`, `or` and `if` evaluate lazily.
OPS = {
    "neg": 1, "not": 1, "abs": 1,
    "scale": 1,      # an int used as fixed: checked x * scale
    "unscale": 1,    # int(fixed): x / scale, truncated toward zero
    "add": 2, "sub": 2, "mul": 2,
    "div": 2,        # int /: truncated toward zero, checked
    "mod": 2,        # sign of the dividend, as C's %
    "fmul": 2,       # fixed *: trunc(a * b / scale), the product checked
    "fdiv": 2,       # fixed /: trunc(a * scale / b), the scaled dividend checked
    "min": 2, "max": 2,
    "eq": 2, "ne": 2, "lt": 2, "le": 2, "gt": 2, "ge": 2,
    "and": 2, "or": 2,
    "clamp": 3,      # max(lo, min(x, hi))
    "if": 3,         # cond ? a : b
    # random draws (pnc.model.draws): the first two arguments are Consts, the draw's site in its body and
    # 1 in a guard (drawn again at every instant, or every loop under GPenSIM's rules), else 0
    "randi": 4, "unifrnd": 4, "rand": 2, "randn": 2, "normrnd": 4, "exprnd": 3,
}
DRAW_OPS = frozenset({"randi", "unifrnd", "rand", "randn", "normrnd", "exprnd"})


@dataclass(frozen=True)
class Op:
    op: str
    args: tuple["Node", ...]


Node = Union[Const, Param, Var, Tokens, TokenField, Clock, Op, Element]


def children(node: Node) -> tuple[Node, ...]:
    if isinstance(node, Element):
        return (node.index,)
    return node.args if isinstance(node, Op) else ()


def walk(node: Node):
    """Every node of the tree, parents first."""
    stack = [node]
    while stack:
        current = stack.pop()
        yield current
        stack.extend(reversed(children(current)))


def body_roots(body) -> list[Node]:
    """Every expression of a body but its where clauses: its guard, firing time and statements'."""
    roots: list[Node] = [node for node in (body.guard, body.firing_time) if node is not None]
    pending = list(body.on_start) + list(body.on_complete)
    while pending:
        stmt = pending.pop()
        if isinstance(stmt, When):
            roots.append(stmt.condition)
            pending += list(stmt.then) + list(stmt.otherwise)
        elif isinstance(stmt, (SetVar, SetField)):
            roots.append(stmt.value)
    return roots


# --------------------------------------------------------------------------
# Statements


@dataclass(frozen=True)
class SetVar:
    """`var = value`; outside [low, high] (where given) is the error `<var> out of range`."""

    param: int
    value: Node
    low: Node | None = None
    high: Node | None = None


@dataclass(frozen=True)
class SetField:
    """`o.f = value`: field `field` of the token in the slot named by parameter
    `param` (a transition's output token, made at its start)."""

    param: int
    field: int
    value: Node


@dataclass(frozen=True)
class When:
    condition: Node
    then: tuple["Stmt", ...]
    otherwise: tuple["Stmt", ...] = ()


@dataclass(frozen=True)
class Warn:
    message: Node  # an index into Program.warn_messages


@dataclass(frozen=True)
class Fail:
    message: Node  # an index into Program.fail_messages


Stmt = Union[SetVar, SetField, When, Warn, Fail]


# --------------------------------------------------------------------------
# When could a guard that reads the clock become true?  (pnc.model.evaluate.wake_time)


@dataclass(frozen=True)
class WakeIf:
    """A part that does not read the clock: the next tick if it holds, else never."""

    condition: Node


@dataclass(frozen=True)
class WakeAt:
    """`now <op> bound` (op: ge gt le lt eq ne): its first tick after now."""

    op: str
    bound: Node


@dataclass(frozen=True)
class WakeAll:
    parts: tuple["Wake", ...]  # and: the latest, never if one never holds


@dataclass(frozen=True)
class WakeAny:
    parts: tuple["Wake", ...]  # or: the earliest


@dataclass(frozen=True)
class WakePoll:
    """Anything else: re-check at the next tick."""


Wake = Union[WakeIf, WakeAt, WakeAll, WakeAny, WakePoll]


# --------------------------------------------------------------------------
# Shared logic bodies


@dataclass(frozen=True)
class SelectStep:
    """`select` (or `peek`) into the slot named by parameter `slot`, from the place named
    by parameter `place`: the first token in FIFO order for which `where` holds."""

    slot: int
    place: int
    where: Node | None
    # the where clause's leading conjunct `token.F == v1 or token.F == v2 ...` when every instance's queue
    # is indexed by field F or not at all (pnc.ir.index): F, and the values (no token read, no error)
    key_field: int = -1
    key_values: tuple["Node", ...] = ()


PARAM_KINDS = ("var", "place", "slot", "value")


@dataclass(frozen=True)
class Logic:
    """One logic body, shared by the transitions in `instances`.

    `params` gives the kind of each parameter: a variable index, a place
    index, a global slot index or a plain number; `rows[i]` holds the
    parameter values of `instances[i]`.  `wake` is None when the start
    condition does not read the clock."""

    index: int
    params: tuple[str, ...]
    selects: tuple[SelectStep, ...]
    guard: Node | None
    wake: Wake | None
    firing_time: Node | None
    on_start: tuple[Stmt, ...]
    on_complete: tuple[Stmt, ...]
    instances: tuple[int, ...]
    rows: tuple[tuple[int, ...], ...]

    @property
    def has_try(self) -> bool:
        return bool(self.selects) or self.guard is not None


# --------------------------------------------------------------------------
# The tables


@dataclass(frozen=True)
class PlaceRow:
    index: int
    name: str
    c_name: str          # C identifier part (unique among places)
    line: int
    record: str | None   # record type of a typed place
    capacity: int        # queue capacity (0 for an untyped place)
    offset: int          # first cell of its queue in the record's pool
    m0: int
    m0_tokens: tuple[tuple[int, ...], ...]  # raw field values of the initial tokens
    bound: int | None
    is_input: bool       # tokens are pushed into it from outside (pnc.model.interface.input_places)
    readers: tuple[int, ...]  # transitions whose start condition reads this place
    index_field: int = -1  # the field its tokens are indexed by (pnc.ir.index), or -1: not indexed
    index_keys: int = 0    # the values of that field (an enum's members, a bool's two)

    def bound_note(self) -> str:
        """How the generated code states this place's bound in its comments."""
        return "bound unproven" if self.bound is None else f"proven bound {self.bound}"


@dataclass(frozen=True)
class InputRow:
    place: int
    weight: int       # 0: a reset arc (every token left goes; pnc.model.arcs)
    select: int       # global slot bound by a select on this place, or -1 (take the FIFO head; a peek's slot
                      # is never named here: its token only guards)
    keep: int         # global slot that keeps the (first) token taken, or -1
    merge: bool = False  # every token taken is OR-ed into the transition's output token (a colour set)


@dataclass(frozen=True)
class OutputRow:
    place: int
    weight: int
    slot: int         # global slot whose token is copied into a typed place, or -1


@dataclass(frozen=True)
class TransitionRow:
    index: int
    name: str
    c_name: str
    line: int
    priority: int
    firing_time: int                      # constant firing time in ticks (a logic firing_time overrides it)
    inputs: tuple[InputRow, ...]
    outputs: tuple[OutputRow, ...]
    inhibitors: tuple[tuple[int, int], ...]
    logic: int                            # its Logic body, or -1
    row: int                              # its row in that body, or -1
    clock: bool                           # its start condition reads `now`
    after_start: tuple[int, ...]          # transitions to re-examine after it starts
    after_complete: tuple[int, ...]       # ... after it completes (itself included)
    output: int = -1                      # global slot of its output token (`output o;`: all false, then
                                          # the merged inputs, then `on start`), or -1


@dataclass(frozen=True)
class VariableRow:
    index: int
    name: str
    c_name: str
    line: int
    kind: str              # int | fixed | bool | enum
    enum: int              # enum index for kind "enum", else -1
    initial: int
    low: int | None        # declared range (checked on every assignment)
    high: int | None
    readers: tuple[int, ...]  # transitions whose start condition reads it
    range: tuple[int, int] = (-(2 ** 63), 2 ** 63 - 1)  # every value it can hold (pnc.ir.ranges)
    direction: str = "var"  # "input": the environment writes it; "output": the environment reads it
    follows: int = -1       # an input's output (its index): what the ideal plant copies into it
    unit: str | None = None  # what its values measure (`unit "°"`), for the generated code's comments


@dataclass(frozen=True)
class ArrayRow:
    """A read-only array, made when the run starts: `stages` as pnc.model.draws.array_values reads
    them (("list", raw values) or ("draw", kind, raw args), then ("sort",), ("reverse",), ("shuffle",))."""

    index: int
    name: str
    c_name: str
    line: int
    kind: str              # int | fixed | bool | enum
    enum: int              # enum index for kind "enum", else -1
    length: int
    stages: tuple[tuple, ...]
    range: tuple[int, int]  # every value an element can hold

    @property
    def seeded(self) -> bool:
        """Does making it read the run's seed (a draw, a shuffle)?"""
        return any(stage[0] in ("draw", "shuffle") for stage in self.stages)


@dataclass(frozen=True)
class RecordRow:
    name: str
    c_name: str
    fields: tuple[tuple[str, str, str, int], ...]  # (name, c field, kind, enum index or -1)
    slots: int             # number of slots of this type
    pool: int              # total queue cells of this type
    ranges: tuple[tuple[int, int], ...] = ()       # per field: the raw values a token can hold
    clocks: tuple[bool, ...] = ()                  # per field: a time (`time`: the C keeps its low 32 bits)

    def is_time(self, field: int) -> bool:
        return bool(self.clocks) and self.clocks[field]


@dataclass(frozen=True)
class EnumRow:
    name: str
    c_name: str
    members: tuple[tuple[str, str], ...]  # (member, C spelling)


@dataclass(frozen=True)
class SlotRow:
    """A place for one bound token: a select's, or an input token kept for an output.

    A slot is *persistent* when its token is needed after the start: an
    output copies it, or the completion reads its fields.  Otherwise it is
    only used from the transition's start condition to its start, with no
    other event in between, so the C engine lets such slots share cells."""

    record: str
    local: int             # its number among the slots of its record
    transition: int
    persistent: bool = True


@dataclass(frozen=True)
class RunPolicy:
    """The run-time rules of every execution: pnc's own (docs/semantics.md) or GPenSIM v10's loop.

    Under `semantics = "gpensim"` (docs/gpensim.md, rules G1-G6) a run is a
    sequence of loops over a clock D that is an IEEE double in TU, from
    `start_at` (ticks; its double is `start_seconds`): the transitions
    enabled at a loop's start are visited once, in the scan order; then every
    firing due (completion <= D, in doubles) completes, in GPenSIM's queue
    order (a tie goes before the queued firing, or just after it when
    `prioritised` and its priority is lower); D += `clock_step` (TU, a
    double) only after a loop without completions.  Without a stop time a
    run makes `max_loop` loops.  Unselected tokens are taken newest first."""

    semantics: str = "pnc"             # "pnc" | "gpensim"
    clock_step: float = 0.0            # GPenSIM's delta_T in TU
    start_at: int = 0                  # ticks
    start_seconds: float = 0.0         # the clock's first value, a double in TU
    max_loop: int = 200                # loops of a run without a stop time (GPenSIM's MAX_LOOP)
    prioritised: bool = False          # some priority is not 0 (GPenSIM's queue then looks at priorities)
    # per transition, the variable whose value is its priority (priorset; -1: fixed), and the
    # transitions by name: a loop's visit order is then a stable sort of that by the priorities at its
    # start. Both empty when every priority is fixed.
    priority_vars: tuple[int, ...] = ()
    name_order: tuple[int, ...] = ()

    @property
    def gpensim(self) -> bool:
        return self.semantics == "gpensim"


@dataclass(frozen=True)
class Program:
    """Everything every execution needs, computed once."""

    name: str                      # the model's name, for titles
    base: str                      # file base name and C prefix (`humanoid`)
    python_class: str
    precision: int
    scale: int
    limits: Limits
    policy: RunPolicy
    places: tuple[PlaceRow, ...]
    transitions: tuple[TransitionRow, ...]
    variables: tuple[VariableRow, ...]
    records: tuple[RecordRow, ...]
    enums: tuple[EnumRow, ...]
    logic: tuple[Logic, ...]
    slots: tuple[SlotRow, ...]
    scan_order: tuple[int, ...]    # priority, then index (GPenSIM: priority, then name)
    warn_messages: tuple[str, ...]
    fail_messages: tuple[str, ...]
    default_until: int | None      # ticks; None: GPenSIM's max_loop loops (no stop_at)
    command_place: str | None
    sources: tuple[tuple[str, str], ...]  # (path, sha256)
    arrays: tuple[ArrayRow, ...] = ()

    def logic_of(self, transition: int) -> tuple[Logic, tuple[int, ...]] | None:
        """The body and the parameter row of a transition's logic."""
        t = self.transitions[transition]
        if t.logic < 0:
            return None
        body = self.logic[t.logic]
        return body, body.rows[t.row]

    def record(self, name: str) -> RecordRow:
        return next(r for r in self.records if r.name == name)

    @property
    def draws(self) -> bool:
        """Does some logic draw random numbers, or is there an array to make when a run starts (the
        runtimes then keep a seed and a firing count per transition)?"""
        return bool(self.arrays) or any(
            isinstance(node, Op) and node.op in DRAW_OPS for body in self.logic
            for root in body_roots(body) for node in walk(root))

    @property
    def inputs(self) -> tuple[VariableRow, ...]:
        return tuple(v for v in self.variables if v.direction == "input")

    @property
    def outputs(self) -> tuple[VariableRow, ...]:
        return tuple(v for v in self.variables if v.direction == "output")
