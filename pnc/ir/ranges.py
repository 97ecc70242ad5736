"""Interval analysis over the IR's logic: the values every variable can hold.

A variable's range is the hull of its initial value and of every value an
assignment can store in it.  An assignment outside a declared range is a
run-time error, so the stored values stay within it.  Each transition's
bodies are evaluated on intervals with its own row of parameters:

- a `start` runs right after its guard held, with nothing changed in between
  but the input tokens, so the guard's comparisons of variables with numbers
  and with other variables narrow the entry state of `on start`;
- an `if` narrows each branch by its condition;
- every other read of a variable sees its whole range so far.

The ranges are iterated to a fixpoint; a variable still growing after a few
rounds is widened to its declared range, else to int64.  The result is sound
for every run: it only chooses storage widths, and an arithmetic overflow is
still checked where it happens.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.ir.program import (DRAW_OPS, Clock, Const, Element, Fail, Logic, Node, Op, Param, SetField, SetVar, TokenField,
                            Tokens, Var, Warn, When)
from pnc.model.draws import draw_interval
from pnc.model.evaluate import INT64_MAX, INT64_MIN

#: rounds before a growing range is widened
ROUNDS = 6

Interval = tuple[int, int]
FULL: Interval = (INT64_MIN, INT64_MAX)
BOOL: Interval = (0, 1)


def _clip(low: int, high: int) -> Interval:
    """Values beyond int64 are overflow errors: the value computed stays within int64."""
    return max(low, INT64_MIN), min(high, INT64_MAX)


def _hull(a: Interval, b: Interval) -> Interval:
    return min(a[0], b[0]), max(a[1], b[1])


def _trunc_div(a: int, b: int) -> int:
    q = abs(a) // abs(b)
    return q if (a < 0) == (b < 0) else -q


def _divisors(b: Interval) -> list[Interval]:
    """The divisor's range without 0 (a division by 0 is an error, not a value)."""
    parts = []
    if b[0] < 0:
        parts.append((b[0], min(b[1], -1)))
    if b[1] > 0:
        parts.append((max(b[0], 1), b[1]))
    return parts


def _divide(a: Interval, b: Interval, scale: int = 1) -> Interval | None:
    """trunc(a * scale / b): monotone in each argument where b keeps its sign, so the corners bound it."""
    values = [_trunc_div(x * scale, y) for part in _divisors(b) for x in a for y in part]
    return _clip(min(values), max(values)) if values else None


@dataclass
class Facts:
    """What the analysis knows about one model's run-time values."""

    scale: int
    var_declared: list[Interval | None]
    var_kinds: list[str]
    place_max: list[int]
    field_ranges: dict[tuple[str, int], Interval]  # (record, field) -> range of its raw values
    array_ranges: tuple[Interval, ...] = ()         # per array: every value an element can hold


class _Evaluator:
    """Interval values of one instance's expressions, in a flow state (variable -> interval)."""

    def __init__(self, facts: Facts, row: tuple[int, ...], slot_records: dict[int, str]):
        self.facts, self.row, self.slot_records = facts, row, slot_records

    def value(self, node: Node, state: dict[int, Interval]) -> Interval:
        if isinstance(node, Const):
            return node.value, node.value
        if isinstance(node, Param):
            return self.row[node.index], self.row[node.index]
        if isinstance(node, Var):
            return state[self.row[node.param]]
        if isinstance(node, Tokens):
            return 0, self.facts.place_max[self.row[node.param]]
        if isinstance(node, TokenField):
            return self.facts.field_ranges.get((self.slot_records[node.param], node.field), FULL)
        if isinstance(node, Clock):
            return 0, INT64_MAX
        if isinstance(node, Element):  # made when the run starts: any value the array can hold
            return self.facts.array_ranges[node.array]
        return self._op(node, state)

    def _op(self, node: Op, state) -> Interval:
        op, args = node.op, node.args
        if op in ("eq", "ne", "lt", "le", "gt", "ge", "and", "or", "not"):
            return BOOL
        if op == "if":
            return _hull(self.value(args[1], state), self.value(args[2], state))
        if op in DRAW_OPS:  # a free choice over every value the draw can take
            return _clip(*draw_interval(op, [self.value(a, state) for a in args[2:]], self.facts.scale))
        a = self.value(args[0], state)
        if op == "neg":
            return _clip(-a[1], -a[0])
        if op == "abs":
            low = 0 if a[0] <= 0 <= a[1] else min(abs(a[0]), abs(a[1]))
            return _clip(low, max(abs(a[0]), abs(a[1])))
        if op == "scale":
            return _clip(a[0] * self.facts.scale, a[1] * self.facts.scale)
        if op == "unscale":
            return _trunc_div(a[0], self.facts.scale), _trunc_div(a[1], self.facts.scale)
        b = self.value(args[1], state)
        if op == "clamp":
            c = self.value(args[2], state)
            return max(b[0], min(a[0], c[0])), max(b[1], min(a[1], c[1]))
        return self._binary(op, a, b)

    def _binary(self, op: str, a: Interval, b: Interval) -> Interval:
        if op == "add":
            return _clip(a[0] + b[0], a[1] + b[1])
        if op == "sub":
            return _clip(a[0] - b[1], a[1] - b[0])
        if op in ("mul", "fmul"):
            products = [x * y for x in a for y in b]
            low, high = min(products), max(products)
            if op == "fmul":
                scale = self.facts.scale
                low, high = _trunc_div(max(low, INT64_MIN), scale), _trunc_div(min(high, INT64_MAX), scale)
            return _clip(low, high)
        if op in ("div", "fdiv"):
            result = _divide(a, b, self.facts.scale if op == "fdiv" else 1)
            return result if result is not None else (0, 0)
        if op == "mod":
            biggest = max(abs(b[0]), abs(b[1])) - 1
            return (0 if a[0] >= 0 else -min(-a[0], biggest)), (0 if a[1] <= 0 else min(a[1], biggest))
        if op == "min":
            return min(a[0], b[0]), min(a[1], b[1])
        assert op == "max", op
        return max(a[0], b[0]), max(a[1], b[1])

    # ---- what a condition that holds says about variables
    def narrowed(self, condition: Node, state: dict[int, Interval], holds: bool) -> dict[int, Interval]:
        """`state` where `condition` is known to be `holds` (comparisons of a variable
        with anything, `and` when true, `or` when false, `not`); else unchanged."""
        if isinstance(condition, Op) and condition.op == "not":
            return self.narrowed(condition.args[0], state, not holds)
        if isinstance(condition, Op) and condition.op in ("and", "or") and holds == (condition.op == "and"):
            return self.narrowed(condition.args[1], self.narrowed(condition.args[0], state, holds), holds)
        if not (isinstance(condition, Op) and condition.op in _FLIP):
            return state
        op = condition.op if holds else _NEGATE[condition.op]
        left, right = condition.args
        state = self._narrow_side(left, op, self.value(right, state), state)
        return self._narrow_side(right, _FLIP[op], self.value(left, state), state)

    def _narrow_side(self, side: Node, op: str, other: Interval, state):
        if not isinstance(side, Var):
            return state
        v = self.row[side.param]
        low, high = state[v]
        if op == "lt":
            high = min(high, other[1] - 1)
        elif op == "le":
            high = min(high, other[1])
        elif op == "gt":
            low = max(low, other[0] + 1)
        elif op == "ge":
            low = max(low, other[0])
        elif op == "eq":
            low, high = max(low, other[0]), min(high, other[1])
        if low > high:  # the condition cannot hold: nothing flows here
            low, high = state[v]
        return {**state, v: (low, high)}


_FLIP = {"lt": "gt", "le": "ge", "gt": "lt", "ge": "le", "eq": "eq", "ne": "ne"}
_NEGATE = {"lt": "ge", "le": "gt", "gt": "le", "ge": "lt", "eq": "ne", "ne": "eq"}


def declared_ranges(variables, enum_sizes: list[int]) -> list[Interval | None]:
    """Per variable row: what it may hold by its type and declaration (None: anything)."""
    out = []
    for v in variables:
        if v.kind == "enum":
            out.append((0, enum_sizes[v.enum] - 1))
        elif v.kind == "bool":
            out.append(BOOL)
        else:
            out.append(None if v.low is None else (v.low, v.high))
    return out


def program_facts(program) -> Facts:
    """The facts of a lowered program (pnc.ir.program.Program), its variables' proven ranges included."""
    place_max = [p.capacity if p.record else (p.bound if p.bound is not None else program.limits.counter_max)
                 for p in program.places]
    fields = {(r.name, i): span for r in program.records for i, span in enumerate(r.ranges)}
    return Facts(program.scale, declared_ranges(program.variables, [len(e.members) for e in program.enums]),
                 [v.kind for v in program.variables], place_max, fields, tuple(a.range for a in program.arrays))


def variable_ranges(facts: Facts, instances: list[tuple[Logic, tuple[int, ...], dict[int, str]]],
                    initial: list[int], pinned: dict[int, Interval] | None = None) -> list[Interval]:
    """The range of every variable over every run.  `instances`: each
    transition's (body, row, slot parameter -> record).  `pinned`: variables
    whose range is given, not computed (an input: whatever the environment
    may write, its declared range)."""
    pinned = pinned or {}

    def pin(ranges: list[Interval]) -> list[Interval]:
        return [pinned.get(v, r) for v, r in enumerate(ranges)]

    ranges = pin([(value, value) for value in initial])
    for rounds in range(ROUNDS + 2):
        before = list(ranges)
        ranges = pin(_assigned(facts, instances, ranges, list(ranges)))
        if ranges == before:
            break
        if rounds >= ROUNDS:  # still growing: widen the end that grows
            ranges = [_widened(r, b, facts.var_declared[v] or FULL) for v, (r, b) in enumerate(zip(ranges, before))]
    # narrowing: the ranges are closed under every assignment; what the assignments
    # produce from them, with the initial values, is closed too and can only be smaller
    for _ in range(2):
        ranges = pin(_assigned(facts, instances, ranges, pin([(value, value) for value in initial])))
    return ranges


def _widened(now: Interval, before: Interval, limit: Interval) -> Interval:
    return (now[0] if now[0] == before[0] else limit[0]), (now[1] if now[1] == before[1] else limit[1])


def _assigned(facts: Facts, instances, ranges: list[Interval], into: list[Interval]) -> list[Interval]:
    """`into` grown by every value an assignment can store when the variables hold `ranges`."""
    for body, row, slot_records in instances:
        evaluator = _Evaluator(facts, row, slot_records)
        entry = dict(enumerate(ranges))
        if body.guard is not None:
            entry = evaluator.narrowed(body.guard, entry, True)
        _run(evaluator, body.on_start, entry, into, facts)
        _run(evaluator, body.on_complete, dict(enumerate(ranges)), into, facts)
    return into


def _run(evaluator: _Evaluator, stmts, state: dict[int, Interval], ranges: list[Interval], facts: Facts):
    for stmt in stmts:
        if isinstance(stmt, SetVar):
            v = evaluator.row[stmt.param]
            value = evaluator.value(stmt.value, state)
            declared = facts.var_declared[v]
            if declared is not None:
                value = (max(value[0], declared[0]), min(value[1], declared[1]))
                if value[0] > value[1]:  # every value is out of range: the assignment always fails
                    continue
            state[v] = value
            ranges[v] = _hull(ranges[v], value)
        elif isinstance(stmt, When):
            then = _run(evaluator, stmt.then, evaluator.narrowed(stmt.condition, dict(state), True), ranges, facts)
            otherwise = _run(evaluator, stmt.otherwise, evaluator.narrowed(stmt.condition, dict(state), False),
                             ranges, facts)
            for v in state:
                state[v] = _hull(then[v], otherwise[v])
        else:  # a token field keeps its declared range (a colour set's bools: 0 .. 1)
            assert isinstance(stmt, (Warn, Fail, SetField)), stmt
    return state
