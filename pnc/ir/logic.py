"""Lowering of the run-time logic: model expressions -> shared IR bodies.

Each transition's logic is lowered with *every* variable, place, bound token
and literal behind a parameter (`_Lowering`).  Transitions whose lowered
bodies are equal share one `Logic`; within such a group, a literal that has
the same value in every instance goes back into the body as a constant, the
others stay parameters with one value per instance (`share_bodies`).

The lowering implements pnc.model.evaluate exactly: which operand is scaled,
which op is checked, and the left-to-right order in which sub-expressions
are evaluated (so the first run-time error is the same one everywhere).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from pnc.ir.program import (Clock, Const, Element, Fail, Logic, Node, Op, Param, SelectStep, SetField, SetVar, Stmt,
                            TokenField, Tokens, Var, Wake, WakeAll, WakeAny, WakeAt, WakeIf, WakePoll, Warn, When)
from pnc.model import (Assign, Binary, Call, Conditional, EnumValue, Expr, Fail as FailStmt, Field, If, Literal,
                       Model, Now, SetField as SetFieldStmt, TokenCount, Unary, VarRef, Warn as WarnStmt)
from pnc.model import Element as ModelElement
from pnc.model import Logic as ModelLogic
from pnc.model.evaluate import INT64_MAX, INT64_MIN, reads_now
from pnc.model.visit import ExprVisitor

_COMPARE = {"==": "eq", "!=": "ne", "<": "lt", "<=": "le", ">": "gt", ">=": "ge"}
_MIRROR = {"ge": "le", "gt": "lt", "le": "ge", "lt": "gt", "eq": "eq", "ne": "ne"}


def _is(expr: Expr, kind: str) -> bool:
    return expr.type is not None and expr.type.kind == kind


@dataclass
class Names:
    """Indices of the model's elements, and the message tables being built."""

    model: Model
    place_index: dict[str, int]
    var_index: dict[str, int]
    enum_index: dict[tuple[str, str], int]
    field_index: dict[tuple[str, str], int]
    warn_ids: dict[str, int] = field(default_factory=dict)
    array_index: dict[str, int] = field(default_factory=dict)
    fail_ids: dict[str, int] = field(default_factory=dict)

    def raw(self, value) -> int:
        """A model value as its raw int (enum members by index, bools 0/1)."""
        if isinstance(value, EnumValue):
            return self.enum_index[(value.enum, value.member)]
        return int(value)

    def warn_id(self, message: str) -> int:
        return self.warn_ids.setdefault(message, len(self.warn_ids))

    def fail_id(self, message: str) -> int:
        return self.fail_ids.setdefault(message, len(self.fail_ids))


@dataclass
class _Params:
    """The parameters of one transition's body, in order of first use."""

    kinds: list[str] = field(default_factory=list)
    values: list[int] = field(default_factory=list)
    classes: list[object] = field(default_factory=list)  # what instances sharing a body must agree on
    shared: dict[tuple[str, int], int] = field(default_factory=dict)

    def ref(self, kind: str, value: int, klass: object = None) -> int:
        """A variable, place or slot: one parameter per element, however often used.
        `klass` (a slot's record type) must be the same in every instance of a body."""
        key = (kind, value)
        if key not in self.shared:
            self.shared[key] = self.number(kind, value, klass)
        return self.shared[key]

    def number(self, kind: str, value: int, klass: object = None) -> int:
        self.kinds.append(kind)
        self.values.append(value)
        self.classes.append(klass)
        return len(self.kinds) - 1

    def value(self, value: int) -> Param:
        """A literal: its own parameter at every use (share_bodies folds the constant ones)."""
        return Param(self.number("value", value))


class _Lowering(ExprVisitor):
    """One transition's logic -> IR nodes; `params` collects its parameter values."""

    def __init__(self, names: Names, record_of_slot: dict[str, tuple[str, int]]):
        self.names = names
        self.scale = names.model.tick_scale()
        self.params = _Params()
        self.slot_of = record_of_slot  # select var -> (record, global slot)

    # ---- expressions (pnc.model.evaluate.Evaluator.value) ----
    def visit_Literal(self, e: Literal) -> Node:
        return self.params.value(self.names.raw(e.value))

    def visit_VarRef(self, e: VarRef) -> Node:
        return Var(self.params.ref("var", self.names.var_index[e.name]))

    def visit_Field(self, e: Field) -> Node:
        record, slot = self.slot_of[e.token]
        return TokenField(self.params.ref("slot", slot, record), self.names.field_index[(record, e.field)])

    def visit_Element(self, e: ModelElement) -> Node:
        return Element(self.names.array_index[e.array], self.visit(e.index))

    def visit_Now(self, e: Now) -> Node:
        return Clock()

    def visit_TokenCount(self, e: TokenCount) -> Node:
        return Tokens(self.params.ref("place", self.names.place_index[e.place]))

    def visit_Unary(self, e: Unary) -> Node:
        return Op("not" if e.op == "not" else "neg", (self.visit(e.operand),))

    def visit_Binary(self, e: Binary) -> Node:
        if e.op in ("and", "or"):
            return Op(e.op, (self.visit(e.left), self.visit(e.right)))
        if e.op in _COMPARE:
            pick = self.fixed if (_is(e.left, "fixed") or _is(e.right, "fixed")) else self.visit
            return Op(_COMPARE[e.op], (pick(e.left), pick(e.right)))
        fixed = _is(e, "fixed")
        pick = self.fixed if fixed else self.visit
        left, right = pick(e.left), pick(e.right)
        op = {"+": "add", "-": "sub", "*": "fmul" if fixed else "mul", "/": "fdiv" if fixed else "div",
              "mod": "mod"}[e.op]
        return Op(op, (left, right))

    def visit_Call(self, e: Call) -> Node:
        if e.func == "int":
            inner = self.visit(e.args[0])
            return Op("unscale", (inner,)) if _is(e.args[0], "fixed") else inner
        if e.func == "fixed":
            return self.fixed(e.args[0])
        if e.site is not None:  # a random draw: its site, then its arguments (ints, or fixed)
            pick = self.fixed if _is(e, "fixed") else self.visit
            return Op(e.func, (Const(e.site), Const(int(e.moment)), *(pick(a) for a in e.args)))
        pick = self.fixed if _is(e, "fixed") else self.visit
        return Op(e.func, tuple(pick(a) for a in e.args))

    def visit_Conditional(self, e: Conditional) -> Node:
        pick = self.fixed if _is(e, "fixed") else self.visit
        return Op("if", (self.visit(e.condition), pick(e.then), pick(e.otherwise)))

    def fixed(self, e: Expr) -> Node:
        """Evaluator.as_fixed: an int operand scaled (checked); a literal scaled now when it fits."""
        if not _is(e, "int"):
            return self.visit(e)
        if isinstance(e, Literal) and INT64_MIN <= e.value * self.scale <= INT64_MAX:
            return self.params.value(e.value * self.scale)
        return Op("scale", (self.visit(e),))

    # ---- statements (Evaluator.execute) ----
    def body(self, stmts) -> tuple[Stmt, ...]:
        return tuple(self.statement(s) for s in stmts)

    def statement(self, stmt) -> Stmt:
        if isinstance(stmt, Assign):
            variable = next(v for v in self.names.model.variables if v.name == stmt.var)
            value = self.fixed(stmt.value) if variable.type.kind == "fixed" else self.visit(stmt.value)
            param = self.params.ref("var", self.names.var_index[stmt.var])
            low = None if variable.low is None else self.params.value(self.names.raw(variable.low))
            high = None if variable.high is None else self.params.value(self.names.raw(variable.high))
            return SetVar(param, value, low, high)
        if isinstance(stmt, SetFieldStmt):
            record, slot = self.slot_of[stmt.token]
            return SetField(self.params.ref("slot", slot, record), self.names.field_index[(record, stmt.field)],
                            self.visit(stmt.value))
        if isinstance(stmt, If):
            return When(self.visit(stmt.condition), self.body(stmt.then), self.body(stmt.otherwise))
        if isinstance(stmt, WarnStmt):
            return Warn(self.params.value(self.names.warn_id(stmt.message)))
        if isinstance(stmt, FailStmt):
            return Fail(self.params.value(self.names.fail_id(stmt.message)))
        raise AssertionError(f"unknown statement {stmt!r}")

    # ---- when could time alone make the start condition true? (evaluate.wake_time) ----
    def wake(self, e: Expr) -> Wake:
        if not reads_now(e):
            return WakeIf(self.visit(e))
        if isinstance(e, Binary) and e.op in ("and", "or"):
            parts = (self.wake(e.left), self.wake(e.right))
            return WakeAll(parts) if e.op == "and" else WakeAny(parts)
        if isinstance(e, Binary) and e.op in _COMPARE:
            op = _COMPARE[e.op]
            if isinstance(e.left, Now) and not reads_now(e.right):
                return WakeAt(op, self.fixed(e.right))
            if isinstance(e.right, Now) and not reads_now(e.left):
                return WakeAt(_MIRROR[op], self.fixed(e.left))
        return WakePoll()


@dataclass(frozen=True)
class LoweredLogic:
    """One transition's body before sharing: every reference is a parameter."""

    transition: int
    key: tuple  # the body with parameter numbers: equal keys share a Logic
    kinds: tuple[str, ...]
    values: tuple[int, ...]


def lower_logic(names: Names, transition: int, logic: ModelLogic,
                slot_of: dict[str, tuple[str, int]]) -> LoweredLogic:
    """The logic of one transition, every reference behind a parameter.
    `slot_of` maps each select variable to its (record, global slot)."""
    lowering = _Lowering(names, slot_of)
    selects = []
    for select in logic.selects:
        slot = lowering.params.ref("slot", slot_of[select.var][1], slot_of[select.var][0])
        place = lowering.params.ref("place", names.place_index[select.place])
        where = lowering.visit(select.where) if select.where is not None else None
        selects.append(SelectStep(slot, place, where))
    guard = lowering.visit(logic.guard) if logic.guard is not None else None
    wake = None
    if any(reads_now(s.where) for s in logic.selects):
        wake = WakePoll()
    elif reads_now(logic.guard):
        wake = lowering.wake(logic.guard)
    firing_time = lowering.fixed(logic.firing_time) if logic.firing_time is not None else None
    on_start = lowering.body(logic.on_start)
    on_complete = lowering.body(logic.on_complete)
    params = lowering.params
    key = (tuple(params.kinds), tuple(params.classes), tuple(selects), guard, wake, firing_time, on_start, on_complete)
    return LoweredLogic(transition, key, tuple(params.kinds), tuple(params.values))


def share_bodies(lowered: list[LoweredLogic]) -> tuple[tuple[Logic, ...], dict[int, tuple[int, int]]]:
    """Group equal bodies into shared `Logic`s; returns them and, per
    transition, (logic index, row index)."""
    groups: dict[tuple, list[LoweredLogic]] = {}
    for item in lowered:
        groups.setdefault(item.key, []).append(item)
    bodies, where = [], {}
    for index, members in enumerate(groups.values()):
        bodies.append(_shared(index, members))
        for row, member in enumerate(members):
            where[member.transition] = (index, row)
    return tuple(bodies), where


def _shared(index: int, members: list[LoweredLogic]) -> Logic:
    kinds = members[0].kinds
    columns = list(zip(*(m.values for m in members))) if kinds else []
    mapping: dict[int, Node | int] = {}
    kept: list[int] = []
    same_numbers: dict[tuple[int, ...], int] = {}
    for i, kind in enumerate(kinds):
        if kind == "value" and len(set(columns[i])) == 1:
            mapping[i] = Const(columns[i][0])  # the same number in every instance: a constant
        elif kind == "value" and columns[i] in same_numbers:
            mapping[i] = same_numbers[columns[i]]  # equal to another number in every instance: one parameter
        else:
            mapping[i] = len(kept)
            kept.append(i)
            if kind == "value":
                same_numbers[columns[i]] = mapping[i]
    kinds_kept = tuple(kinds[i] for i in kept)
    rows = tuple(tuple(m.values[i] for i in kept) for m in members)
    renumber = _Renumber(mapping)
    _, _, selects, guard, wake, firing_time, on_start, on_complete = members[0].key
    return Logic(index, kinds_kept, tuple(renumber.select(s) for s in selects), renumber.node(guard),
                 renumber.wake(wake), renumber.node(firing_time), renumber.body(on_start),
                 renumber.body(on_complete), tuple(m.transition for m in members), rows)


class _Renumber:
    """Rewrites parameter references: a folded literal becomes its Const."""

    def __init__(self, mapping: dict[int, Node | int]):
        self.mapping = mapping

    def index(self, i: int) -> int:
        new = self.mapping[i]
        assert isinstance(new, int), "a variable, place or slot parameter is never folded"
        return new

    def node(self, node: Node | None) -> Node | None:
        if node is None:
            return None
        if isinstance(node, Param):
            new = self.mapping[node.index]
            return new if not isinstance(new, int) else Param(new)
        if isinstance(node, Var):
            return Var(self.index(node.param))
        if isinstance(node, Tokens):
            return Tokens(self.index(node.param))
        if isinstance(node, TokenField):
            return TokenField(self.index(node.param), node.field)
        if isinstance(node, Op):
            return Op(node.op, tuple(self.node(a) for a in node.args))
        if isinstance(node, Element):
            return Element(node.array, self.node(node.index))
        return node

    def select(self, s: SelectStep) -> SelectStep:
        return SelectStep(self.index(s.slot), self.index(s.place), self.node(s.where))

    def body(self, stmts: tuple[Stmt, ...]) -> tuple[Stmt, ...]:
        return tuple(self.statement(s) for s in stmts)

    def statement(self, stmt: Stmt) -> Stmt:
        if isinstance(stmt, SetVar):
            return SetVar(self.index(stmt.param), self.node(stmt.value), self.node(stmt.low), self.node(stmt.high))
        if isinstance(stmt, SetField):
            return SetField(self.index(stmt.param), stmt.field, self.node(stmt.value))
        if isinstance(stmt, When):
            return When(self.node(stmt.condition), self.body(stmt.then), self.body(stmt.otherwise))
        return replace(stmt, message=self.node(stmt.message))

    def wake(self, wake: Wake | None) -> Wake | None:
        if isinstance(wake, WakeIf):
            return WakeIf(self.node(wake.condition))
        if isinstance(wake, WakeAt):
            return WakeAt(wake.op, self.node(wake.bound))
        if isinstance(wake, (WakeAll, WakeAny)):
            return type(wake)(tuple(self.wake(w) for w in wake.parts))
        return wake
