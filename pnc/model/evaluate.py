"""Exact evaluation of resolved expressions and statements.

This is the reference for the arithmetic of docs/language.md, "Numbers and
time", and the generated Python and C must agree with it bit for bit:

- int and fixed values are Python ints (fixed already scaled by 10**precision);
  an int operand of a fixed operation is scaled first (checked);
- fixed `*` is trunc(a*b / scale), fixed `/` is trunc(a*scale / b): the
  intermediate product must fit in int64 as well as the result (C has no
  portable 128-bit integer, and this keeps all back ends identical);
- `/` truncates toward zero, `mod` takes the sign of the dividend (C's `%`);
- any value outside int64, a division or `mod` by zero, and an assignment
  outside a variable's range raise `RunError`; the simulator turns it into
  an `end error: ...` trace line.

Expressions carry their `type` (pnc.frontend.validate sets it); they contain no `Name`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

from pnc.model import (Assign, Binary, Call, Conditional, Element, EnumValue, Expr, Fail, Field, If, Literal,
                       Model, Now, SetField, Stmt, TokenCount, TokenValue, Unary, Value, VarRef, Warn)
from pnc.model.visit import walk

INT64_MIN, INT64_MAX = -(2 ** 63), 2 ** 63 - 1

# The run-time error messages, shared word for word by all back ends.
DIVISION_BY_ZERO = "division by zero"
OVERFLOW = "overflow"


class RunError(Exception):
    """A run-time error of the model (not of pnc): ends the run with `end error`."""

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


class FailStatement(Exception):
    """`fail "text";` was executed."""

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message


def checked(value: int) -> int:
    if value < INT64_MIN or value > INT64_MAX:
        raise RunError(OVERFLOW)
    return value


def trunc_div(a: int, b: int) -> int:
    """a / b truncated toward zero, as C99 does; a checked int64 result."""
    if b == 0:
        raise RunError(DIVISION_BY_ZERO)
    q = abs(a) // abs(b)
    return checked(q if (a < 0) == (b < 0) else -q)


def c_mod(a: int, b: int) -> int:
    """a mod b with the sign of the dividend (C99 `%`)."""
    if b == 0:
        raise RunError(DIVISION_BY_ZERO)
    r = abs(a) % abs(b)
    return -r if a < 0 else r


def fixed_mul(a: int, b: int, scale: int) -> int:
    return trunc_div(checked(a * b), scale)


def fixed_div(a: int, b: int, scale: int) -> int:
    if b == 0:
        raise RunError(DIVISION_BY_ZERO)
    return trunc_div(checked(a * scale), b)


def is_fixed(expr: Expr) -> bool:
    return expr.type is not None and expr.type.kind == "fixed"


def is_int(expr: Expr) -> bool:
    return expr.type is not None and expr.type.kind == "int"


@dataclass
class Scope:
    """What an expression can read: the variables, the tokens per place, the
    clock (ticks) and the tokens bound by `select`.  Mutable by design: it is
    the simulator's working state, owned by one run."""

    variables: dict[str, Value]
    count: Callable[[str], int]
    now: int
    bound: dict[str, TokenValue]
    warn: Callable[[str], None] = lambda message: None
    # a random draw: (distribution, raw arguments, site, in a guard) -> raw value (pnc.model.draws.draw, keyed
    # by the run's seed, the transition and its firings; in a guard also the moment); None where nothing draws
    draw: Callable[[str, list[int], int, bool], int] | None = None
    # the arrays' values, made when the run started (pnc.model.draws.array_values)
    arrays: dict[str, tuple[Value, ...]] = field(default_factory=dict)


class Evaluator:
    """Evaluates one model's expressions; precomputes field indices."""

    def __init__(self, model: Model):
        self.scale = model.tick_scale()
        self.field_index = {(r.name, f.name): i for r in model.records for i, f in enumerate(r.fields)}
        self.ranges = {v.name: (v.low, v.high) for v in model.variables}
        self.var_types = {v.name: v.type for v in model.variables}
        self.enum_index = {(e.name, m): i for e in model.enums for i, m in enumerate(e.members)}

    # ---- expressions ----------------------------------------------------
    def value(self, expr: Expr, scope: Scope) -> Value:
        method = _DISPATCH[type(expr)]
        return method(self, expr, scope)

    def as_fixed(self, expr: Expr, scope: Scope) -> int:
        """The value of an int or fixed expression, as a scaled fixed."""
        v = self.value(expr, scope)
        return checked(v * self.scale) if is_int(expr) else v

    def _literal(self, expr: Literal, scope: Scope) -> Value:
        return expr.value

    def _var(self, expr: VarRef, scope: Scope) -> Value:
        return scope.variables[expr.name]

    def _field(self, expr: Field, scope: Scope) -> Value:
        token = scope.bound[expr.token]
        return token.values[self.field_index[(token.record, expr.field)]]

    def _now(self, expr: Now, scope: Scope) -> int:
        return scope.now

    def _tokens(self, expr: TokenCount, scope: Scope) -> int:
        return scope.count(expr.place)

    def _unary(self, expr: Unary, scope: Scope) -> Value:
        v = self.value(expr.operand, scope)
        return (not v) if expr.op == "not" else checked(-v)

    def _binary(self, expr: Binary, scope: Scope) -> Value:
        op = expr.op
        if op == "and":
            return bool(self.value(expr.left, scope)) and bool(self.value(expr.right, scope))
        if op == "or":
            return bool(self.value(expr.left, scope)) or bool(self.value(expr.right, scope))
        if op in _COMPARE:
            a, b = self._operands(expr, scope, is_fixed(expr.left) or is_fixed(expr.right))
            return _COMPARE[op](self._ordinal(a), self._ordinal(b))
        fixed = is_fixed(expr)
        a, b = self._operands(expr, scope, fixed)
        if op == "+":
            return checked(a + b)
        if op == "-":
            return checked(a - b)
        if op == "*":
            return fixed_mul(a, b, self.scale) if fixed else checked(a * b)
        if op == "/":
            return fixed_div(a, b, self.scale) if fixed else trunc_div(a, b)
        if op == "mod":
            return c_mod(a, b)
        raise AssertionError(f"unknown operator {op!r}")

    def _operands(self, expr: Binary, scope: Scope, fixed: bool) -> tuple[Value, Value]:
        if fixed:
            return self.as_fixed(expr.left, scope), self.as_fixed(expr.right, scope)
        return self.value(expr.left, scope), self.value(expr.right, scope)

    def _call(self, expr: Call, scope: Scope) -> Value:
        f, args = expr.func, expr.args
        if f == "int":
            v = self.value(args[0], scope)
            return trunc_div(v, self.scale) if is_fixed(args[0]) else v
        if f == "fixed":
            return self.as_fixed(args[0], scope)
        fixed = is_fixed(expr)
        values = [self.as_fixed(a, scope) if fixed else self.value(a, scope) for a in args]
        if expr.site is not None:
            assert scope.draw is not None, "a draw outside a firing"
            return scope.draw(f, values, expr.site, expr.moment)
        if f == "abs":
            return checked(abs(values[0]))
        if f == "min":
            return min(values[0], values[1])
        if f == "max":
            return max(values[0], values[1])
        if f == "clamp":
            return max(values[1], min(values[0], values[2]))
        raise AssertionError(f"unknown function {f!r}")

    def _element(self, expr: Element, scope: Scope) -> Value:
        values = scope.arrays[expr.array]
        index = self.value(expr.index, scope)
        if not 1 <= index <= len(values):
            raise RunError(index_out_of_range(expr.array))
        return values[index - 1]

    def _conditional(self, expr: Conditional, scope: Scope) -> Value:
        branch = expr.then if self.value(expr.condition, scope) else expr.otherwise
        return self.as_fixed(branch, scope) if is_fixed(expr) else self.value(branch, scope)

    def _ordinal(self, v: Value):
        """Enums compare by member index, as their C enumerators do."""
        return self.enum_index[(v.enum, v.member)] if isinstance(v, EnumValue) else v

    # ---- statements -----------------------------------------------------
    def execute(self, body: tuple[Stmt, ...], scope: Scope) -> None:
        for stmt in body:
            if isinstance(stmt, Assign):
                self.assign(stmt, scope)
            elif isinstance(stmt, SetField):
                token = scope.bound[stmt.token]
                index = self.field_index[(token.record, stmt.field)]
                values = list(token.values)
                values[index] = self.value(stmt.value, scope)
                scope.bound[stmt.token] = TokenValue(token.record, tuple(values))
            elif isinstance(stmt, If):
                self.execute(stmt.then if self.value(stmt.condition, scope) else stmt.otherwise, scope)
            elif isinstance(stmt, Warn):
                scope.warn(stmt.message)
            elif isinstance(stmt, Fail):
                raise FailStatement(stmt.message)
            else:
                raise AssertionError(f"unknown statement {stmt!r}")

    def assign(self, stmt: Assign, scope: Scope) -> None:
        kind = self.var_types[stmt.var].kind
        value = self.as_fixed(stmt.value, scope) if kind == "fixed" else self.value(stmt.value, scope)
        low, high = self.ranges[stmt.var]
        if (low is not None and self._ordinal(value) < self._ordinal(low)) or (high is not None and self._ordinal(value) > self._ordinal(high)):
            raise RunError(out_of_range(stmt.var))
        scope.variables[stmt.var] = value


def out_of_range(var: str) -> str:
    return f"{var} out of range"


def index_out_of_range(array: str) -> str:
    return f"index of {array} out of range"




_COMPARE: Mapping[str, Callable[[object, object], bool]] = {
    "==": lambda a, b: a == b, "!=": lambda a, b: a != b,
    "<": lambda a, b: a < b, "<=": lambda a, b: a <= b,
    ">": lambda a, b: a > b, ">=": lambda a, b: a >= b,
}

_DISPATCH = {
    Literal: Evaluator._literal, VarRef: Evaluator._var, Field: Evaluator._field, Now: Evaluator._now,
    TokenCount: Evaluator._tokens, Unary: Evaluator._unary, Binary: Evaluator._binary,
    Call: Evaluator._call, Conditional: Evaluator._conditional, Element: Evaluator._element,
}


def reads_now(expr: Expr | None) -> bool:
    """Does this expression read the clock?  (Only such guards can change
    without an event, so only they make the simulator re-check every tick.)  A draw in a guard
    does: it is drawn again at every moment (docs/semantics.md, "Random draws")."""
    return any(isinstance(node, Now) or (isinstance(node, Call) and node.moment) for node in walk(expr))


# --------------------------------------------------------------------------
# When could a guard that reads `now` become true?  (an exact shortcut)

_MIRROR = {">=": "<=", ">": "<", "<=": ">=", "<": ">", "==": "==", "!=": "!="}


def wake_time(evaluator: Evaluator, expr: Expr, scope: Scope) -> int | None:
    """A lower bound on the first tick after `scope.now` at which `expr` could
    be true if nothing but the clock changes; None: not before the next event.

    The semantics re-check such a guard every tick; this only lets a back end
    skip ticks at which the guard is provably false, so traces are the same.
    It is exact for `now >= E`, `now > E`, `now == E` (E not reading `now`)
    and their `and`/`or` combinations; anything else gives `now + 1` (poll).
    A sub-expression that raises gives `now + 1` too: the real evaluation at
    the next tick reports the error, as plain polling would."""
    following = scope.now + 1
    try:
        if not reads_now(expr):
            return following if evaluator.value(expr, scope) else None
        if isinstance(expr, Binary) and expr.op in ("and", "or"):
            left, right = wake_time(evaluator, expr.left, scope), wake_time(evaluator, expr.right, scope)
            if expr.op == "and":
                return None if left is None or right is None else max(left, right)
            return min((w for w in (left, right) if w is not None), default=None)
        if isinstance(expr, Binary) and expr.op in _MIRROR:
            if isinstance(expr.left, Now) and not reads_now(expr.right):
                return _compare_wake(expr.op, evaluator.as_fixed(expr.right, scope), scope.now)
            if isinstance(expr.right, Now) and not reads_now(expr.left):
                return _compare_wake(_MIRROR[expr.op], evaluator.as_fixed(expr.left, scope), scope.now)
    except RunError:
        return following
    return following


def _compare_wake(op: str, bound: int, now: int) -> int | None:
    """First tick t > now at which `t op bound` could hold (None: never)."""
    following = now + 1
    if op == ">=":
        return max(following, bound)
    if op == ">":
        return max(following, bound + 1)
    if op == "==":
        return bound if bound >= following else None
    if op in ("<=", "<"):
        limit = bound if op == "<=" else bound - 1
        return following if following <= limit else None
    return following  # "!="
