"""Lowering of the run-time logic (expressions and statements) to Python and C.

Both emitters implement pnc.model.evaluate exactly, including the order in which
sub-expressions are evaluated (so the first run-time error is the same one):

- Python: one expression per source expression, calling small checked
  helpers (`_chk`, `_div`, ...) of the generated module; Python evaluates
  arguments left to right, as pnc.model.evaluate does;
- C: three-address code.  C leaves the order of evaluation of function
  arguments unspecified, so every checked operation gets its own statement
  and temporary, followed by `if (s->error) return ...;`.

Values in generated code are all int64: ints, scaled fixed, bools as 0/1,
enum members as their index.  Tokens bound by `select` live in numbered
slots (`slot_of[var]`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pnc.model.evaluate import INT64_MAX, INT64_MIN
from pnc.model import (Assign, Binary, Call, Conditional, EnumValue, Expr, Fail, Field, If, Literal,
                       Model, Now, Stmt, TokenCount, Unary, VarRef, Warn)


def _is(expr: Expr, kind: str) -> bool:
    return expr.type is not None and expr.type.kind == kind


@dataclass
class LogicContext:
    """What an emitter needs to know about the model to lower one transition's logic."""

    model: Model
    place_index: dict[str, int]
    var_index: dict[str, int]
    enum_index: dict[tuple[str, str], int]
    field_index: dict[tuple[str, str], int]
    slot_of: dict[str, tuple[str, int]] = field(default_factory=dict)  # select var -> (record, slot)
    warn_ids: dict[str, int] = field(default_factory=dict)
    fail_ids: dict[str, int] = field(default_factory=dict)
    field_c: dict[tuple[str, str], str] = field(default_factory=dict)  # (record, field) -> C member

    def literal(self, value) -> int:
        if isinstance(value, EnumValue):
            return self.enum_index[(value.enum, value.member)]
        return int(value)

    def warn_id(self, message: str) -> int:
        return self.warn_ids.setdefault(message, len(self.warn_ids))

    def fail_id(self, message: str) -> int:
        return self.fail_ids.setdefault(message, len(self.fail_ids))


def _scaled_literal(expr: Expr, scale: int) -> int | None:
    """An int literal used as a fixed, scaled at compile time when that cannot overflow."""
    if isinstance(expr, Literal) and _is(expr, "int") and INT64_MIN <= expr.value * scale <= INT64_MAX:
        return expr.value * scale
    return None


# --------------------------------------------------------------------------
# Python


class PythonLogic:
    """Python source for expressions and statement bodies.  Inside the
    generated functions: `V` variables, `M` marking, `B` slots, `now`."""

    def __init__(self, ctx: LogicContext):
        self.ctx = ctx
        self.scale = ctx.model.tick_scale()

    def expr(self, e: Expr) -> str:
        if isinstance(e, Literal):
            return str(self.ctx.literal(e.value))
        if isinstance(e, VarRef):
            return f"V[{self.ctx.var_index[e.name]}]"
        if isinstance(e, Field):
            record, slot = self.ctx.slot_of[e.token]
            return f"B[{slot}][{self.ctx.field_index[(record, e.field)]}]"
        if isinstance(e, Now):
            return "now"
        if isinstance(e, TokenCount):
            return f"M[{self.ctx.place_index[e.place]}]"
        if isinstance(e, Unary):
            inner = self.expr(e.operand)
            return f"(not {inner})" if e.op == "not" else f"_chk(-{inner})"
        if isinstance(e, Binary):
            return self._binary(e)
        if isinstance(e, Call):
            return self._call(e)
        if isinstance(e, Conditional):
            pick = self.fixed if _is(e, "fixed") else self.expr
            return f"({pick(e.then)} if {self.expr(e.condition)} else {pick(e.otherwise)})"
        raise AssertionError(f"cannot lower {e!r}")

    def fixed(self, e: Expr) -> str:
        """The expression as a scaled fixed (an int operand is scaled, checked)."""
        if not _is(e, "int"):
            return self.expr(e)
        constant = _scaled_literal(e, self.scale)
        return str(constant) if constant is not None else f"_chk({self.expr(e)} * {self.scale})"

    def _binary(self, e: Binary) -> str:
        op = e.op
        if op in ("and", "or"):
            return f"(bool({self.expr(e.left)}) {op} bool({self.expr(e.right)}))"
        if op in ("==", "!=", "<", "<=", ">", ">="):
            pick = self.fixed if (_is(e.left, "fixed") or _is(e.right, "fixed")) else self.expr
            return f"({pick(e.left)} {op} {pick(e.right)})"
        fixed = _is(e, "fixed")
        pick = self.fixed if fixed else self.expr
        a, b = pick(e.left), pick(e.right)
        if op in ("+", "-"):
            return f"_chk({a} {op} {b})"
        if op == "*":
            return f"_fmul({a}, {b})" if fixed else f"_chk({a} * {b})"
        if op == "/":
            return f"_fdiv({a}, {b})" if fixed else f"_div({a}, {b})"
        return f"_mod({a}, {b})"

    def _call(self, e: Call) -> str:
        f, args = e.func, e.args
        if f == "int":
            return f"_div({self.expr(args[0])}, {self.scale})" if _is(args[0], "fixed") else self.expr(args[0])
        if f == "fixed":
            return self.fixed(args[0])
        pick = self.fixed if _is(e, "fixed") else self.expr
        values = [pick(a) for a in args]
        if f == "abs":
            return f"_chk(abs({values[0]}))"
        if f in ("min", "max"):
            return f"_{f}({values[0]}, {values[1]})"
        return f"_clamp({values[0]}, {values[1]}, {values[2]})"

    def wake(self, e: Expr) -> str:
        """Python for pnc.model.evaluate.wake_time: a lower bound on the next tick at
        which `e` could hold by time alone (an exception means: poll)."""
        from pnc.model.evaluate import reads_now

        if not reads_now(e):
            return f"(now + 1 if {self.expr(e)} else None)"
        if isinstance(e, Binary) and e.op in ("and", "or"):
            return f"_w{e.op}({self.wake(e.left)}, {self.wake(e.right)})"
        mirror = {">=": "<=", ">": "<", "<=": ">=", "<": ">", "==": "==", "!=": "!="}
        if isinstance(e, Binary) and e.op in mirror:
            if isinstance(e.left, Now) and not reads_now(e.right):
                return f"_wcmp({e.op!r}, {self.fixed(e.right)}, now)"
            if isinstance(e.right, Now) and not reads_now(e.left):
                return f"_wcmp({mirror[e.op]!r}, {self.fixed(e.left)}, now)"
        return "now + 1"

    def body(self, stmts: tuple[Stmt, ...], indent: int, transition: str) -> list[str]:
        pad = "    " * indent
        lines: list[str] = []
        for stmt in stmts:
            if isinstance(stmt, Assign):
                lines += self._assign(stmt, pad)
            elif isinstance(stmt, If):
                lines.append(f"{pad}if {self.expr(stmt.condition)}:")
                lines += self.body(stmt.then, indent + 1, transition) or [pad + "    pass"]
                if stmt.otherwise:
                    lines.append(f"{pad}else:")
                    lines += self.body(stmt.otherwise, indent + 1, transition)
            elif isinstance(stmt, Warn):
                lines.append(f"{pad}c._warn({self.ctx.warn_id(stmt.message)})")
            elif isinstance(stmt, Fail):
                lines.append(f"{pad}raise _Fail({self.ctx.fail_id(stmt.message)})")
        return lines

    def _assign(self, stmt: Assign, pad: str) -> list[str]:
        variable = next(v for v in self.ctx.model.variables if v.name == stmt.var)
        value = self.fixed(stmt.value) if variable.type.kind == "fixed" else self.expr(stmt.value)
        i = self.ctx.var_index[stmt.var]
        lines = [f"{pad}v = {value}"]
        checks = []
        if variable.low is not None:
            checks.append(f"v < {self.ctx.literal(variable.low)}")
        if variable.high is not None:
            checks.append(f"v > {self.ctx.literal(variable.high)}")
        if checks:
            lines.append(f"{pad}if {' or '.join(checks)}:")
            lines.append(f"{pad}    raise _RunError(_RANGE_MESSAGES[{i}])")
        lines.append(f"{pad}V[{i}] = v")
        return lines


# --------------------------------------------------------------------------
# C


class CLogic:
    """C99 statements for expressions and bodies, as three-address code.
    `prefix` is the generated identifier prefix (`humanoid`), `bail` the
    statement that leaves the current function after an error."""

    def __init__(self, ctx: LogicContext, prefix: str, slot_arrays: dict[str, str]):
        self.ctx = ctx
        self.prefix = prefix
        self.slot_arrays = slot_arrays  # record -> state member holding its slots
        self.scale = ctx.model.tick_scale()
        self.lines: list[str] = []
        self.depth = 1
        self.temps = 0
        self.bail = "return 0;"

    def start(self, bail: str) -> None:
        self.lines, self.depth, self.temps, self.bail = [], 1, 0, bail

    def emit(self, line: str) -> None:
        self.lines.append("    " * self.depth + line)

    def temp(self, value: str, checked: bool) -> str:
        name = f"t{self.temps}"
        self.temps += 1
        self.emit(f"int64_t {name} = {value};")
        if checked:
            self.emit(f"if (s->error) {self.bail}")
        return name

    def call(self, helper: str, *args: str) -> str:
        return self.temp(f"{self.prefix}_{helper}(s, {', '.join(args)})", checked=True)

    def expr(self, e: Expr) -> str:
        if isinstance(e, Literal):
            return c_int64(self.ctx.literal(e.value))
        if isinstance(e, VarRef):
            return f"s->vars[{self.ctx.var_index[e.name]}]"
        if isinstance(e, Field):
            record, slot = self.ctx.slot_of[e.token]
            return f"(int64_t)s->{self.slot_arrays[record]}[{slot}].{self.ctx.field_c[(record, e.field)]}"
        if isinstance(e, Now):
            return "s->now"
        if isinstance(e, TokenCount):
            # through a function: a cast of a narrow counter would let gcc flag
            # comparisons with negative constants as always false (-Wtype-limits)
            return f"{self.prefix}_count_of(s, {self.ctx.place_index[e.place]})"
        if isinstance(e, Unary):
            inner = self.expr(e.operand)
            return self.temp(f"!{inner}", False) if e.op == "not" else self.call("neg", inner)
        if isinstance(e, Binary):
            return self._binary(e)
        if isinstance(e, Call):
            return self._call(e)
        if isinstance(e, Conditional):
            pick = self.fixed if _is(e, "fixed") else self.expr
            condition = self.expr(e.condition)
            return self._branch(condition, lambda: pick(e.then), lambda: pick(e.otherwise))
        raise AssertionError(f"cannot lower {e!r}")

    def _branch(self, condition: str, then, otherwise) -> str:
        name = f"t{self.temps}"
        self.temps += 1
        self.emit(f"int64_t {name};")
        self.emit(f"if ({condition}) {{")
        self.depth += 1
        self.emit(f"{name} = {then()};")
        self.depth -= 1
        self.emit("} else {")
        self.depth += 1
        self.emit(f"{name} = {otherwise()};")
        self.depth -= 1
        self.emit("}")
        return name

    def fixed(self, e: Expr) -> str:
        if not _is(e, "int"):
            return self.expr(e)
        constant = _scaled_literal(e, self.scale)
        return c_int64(constant) if constant is not None else self.call("mul", self.expr(e), c_int64(self.scale))

    def _binary(self, e: Binary) -> str:
        op = e.op
        if op == "and":
            return self._branch(self.expr(e.left), lambda: f"({self.expr(e.right)} != 0)", lambda: "0")
        if op == "or":
            return self._branch(self.expr(e.left), lambda: "1", lambda: f"({self.expr(e.right)} != 0)")
        if op in ("==", "!=", "<", "<=", ">", ">="):
            pick = self.fixed if (_is(e.left, "fixed") or _is(e.right, "fixed")) else self.expr
            a = pick(e.left)
            b = pick(e.right)
            return self.temp(f"({a} {op} {b})", False)
        fixed = _is(e, "fixed")
        pick = self.fixed if fixed else self.expr
        a = pick(e.left)
        b = pick(e.right)
        helper = {"+": "add", "-": "sub", "*": "fmul" if fixed else "mul", "/": "fdiv" if fixed else "div",
                  "mod": "mod"}[op]
        return self.call(helper, a, b)

    def _call(self, e: Call) -> str:
        f, args = e.func, e.args
        if f == "int":
            inner = self.expr(args[0])
            return self.call("div", inner, c_int64(self.scale)) if _is(args[0], "fixed") else inner
        if f == "fixed":
            return self.fixed(args[0])
        pick = self.fixed if _is(e, "fixed") else self.expr
        values = [pick(a) for a in args]
        if f == "abs":
            return self.call("abs", values[0])
        if f in ("min", "max"):
            sign = "<" if f == "min" else ">"
            return self.temp(f"({values[0]} {sign} {values[1]} ? {values[0]} : {values[1]})", False)
        return self.temp(f"{self.prefix}_clamp({values[0]}, {values[1]}, {values[2]})", False)

    def body(self, stmts: tuple[Stmt, ...]) -> None:
        for stmt in stmts:
            if isinstance(stmt, Assign):
                self._assign(stmt)
            elif isinstance(stmt, If):
                condition = self.expr(stmt.condition)
                self.emit(f"if ({condition}) {{")
                self.depth += 1
                self.body(stmt.then)
                self.depth -= 1
                if stmt.otherwise:
                    self.emit("} else {")
                    self.depth += 1
                    self.body(stmt.otherwise)
                    self.depth -= 1
                self.emit("}")
            elif isinstance(stmt, Warn):
                self.emit(f"{self.prefix}_warn(s, {self.ctx.warn_id(stmt.message)});")
            elif isinstance(stmt, Fail):
                self.emit(f"{self.prefix}_fail(s, {self.prefix.upper()}_ERR_FAIL, {self.ctx.fail_id(stmt.message)});")
                self.emit(self.bail)

    def _assign(self, stmt: Assign) -> None:
        variable = next(v for v in self.ctx.model.variables if v.name == stmt.var)
        value = self.fixed(stmt.value) if variable.type.kind == "fixed" else self.expr(stmt.value)
        i = self.ctx.var_index[stmt.var]
        checks = []
        if variable.low is not None:
            checks.append(f"{value} < {c_int64(self.ctx.literal(variable.low))}")
        if variable.high is not None:
            checks.append(f"{value} > {c_int64(self.ctx.literal(variable.high))}")
        if checks:
            self.emit(f"if ({' || '.join(checks)}) {{")
            self.emit(f"    {self.prefix}_fail(s, {self.prefix.upper()}_ERR_RANGE, {i});")
            self.emit(f"    {self.bail}")
            self.emit("}")
        self.emit(f"s->vars[{i}] = {value};")


def c_int64(value: int) -> str:
    if value == INT64_MIN:
        return "INT64_MIN"
    return f"INT64_C({value})" if value >= 0 else f"(-INT64_C({-value}))"
