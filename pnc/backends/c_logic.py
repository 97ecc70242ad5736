"""IR logic bodies -> C99 functions, one set per shared body, as three-address code.

C leaves the order in which function arguments are evaluated open, so every
operation gets its own statement and temporary, and a checked one is
followed by `if (s->error) <bail>`: the first run-time error is then the one
pnc.model.evaluate reports.  Values are raw (fixed scaled, bools 0/1, enum
members by index).

The proven ranges (pnc.ir.ranges) decide how each operation is written:
every instance of the body is evaluated on intervals along the code, and

- an operation that cannot overflow or divide by zero in any instance is
  plain C, not a checked helper (and an assignment that cannot leave its
  variable's declared range has no check);
- a value that fits 32 bits in every instance is computed in 32 bits (an
  8-bit target pays dearly for 64-bit arithmetic);
- anything that could still fail is checked, as before: never undefined
  behaviour.

A body's functions take the state and a pointer to one row of its parameter
table (`const <model>_row<k> *p`): `p->p3` is parameter 3 of the instance
being run.  The dispatchers (`<model>_logic_try` ...) find the body and row
of a transition and call them; the engine (pnc/runtime/pnc_engine.c) calls
the dispatchers.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.ir.program import (DRAW_OPS, Clock, Const, Element, Fail, Logic, Node, Op, Param, Program, SetField, SetVar,
                            TokenField, Tokens, Var, Wake, WakeAll, WakeAny, WakeAt, WakeIf, WakePoll, Warn, When)
from pnc.ir.ranges import Facts, _Evaluator, _hull, program_facts
from pnc.model.evaluate import INT64_MIN

_WAKE_OPS = {"ge": 0, "gt": 1, "le": 2, "lt": 3, "eq": 4, "ne": 5}
_COMPARE = {"eq": "==", "ne": "!=", "lt": "<", "le": "<=", "gt": ">", "ge": ">="}
_ARITHMETIC = {"add": "+", "sub": "-", "mul": "*"}
INT32_MIN, INT32_MAX = -(2 ** 31), 2 ** 31 - 1


def c_int64(value: int) -> str:
    if value == INT64_MIN:
        return "INT64_MIN"
    return f"INT64_C({value})" if value >= 0 else f"(-INT64_C({-value}))"


def c_signed_bits(low: int, high: int) -> int:
    """The narrowest signed width (8, 16, 32, 64) holding low .. high."""
    return next(bits for bits in (8, 16, 32, 64) if -(2 ** (bits - 1)) <= low and high < 2 ** (bits - 1))


def c_int_type(low: int, high: int) -> str:
    """The narrowest C integer type holding low .. high."""
    for bits in (8, 16, 32):
        if 0 <= low and high < 2 ** bits:
            return f"uint{bits}_t"
        if -(2 ** (bits - 1)) <= low and high < 2 ** (bits - 1):
            return f"int{bits}_t"
    return "int64_t"


def _fits(low: int, high: int, bits: int = 64) -> bool:
    return -(2 ** (bits - 1)) <= low and high < 2 ** (bits - 1)


@dataclass(frozen=True)
class CBody:
    """The C spelling of one body for the instances whose variables have the
    same widths: its row type and the C value of every row.  A variable
    parameter k is its index in the array of its width (`p<k>`); its index
    among all variables (for the journal and its readers) is read from the
    header's var_global table at var_base[k] + p<k>."""

    index: int                          # its number among the C bodies
    body: Logic
    instances: tuple[int, ...]          # transitions
    rows: tuple[tuple[int, ...], ...]   # the row values
    slot_records: dict[int, str]        # slot parameter -> record C name
    var_bits: dict[int, int]            # variable parameter -> the width of its array
    var_base: dict[int, int]            # variable parameter -> where its array starts in var_global
    prefix: str

    @property
    def row_type(self) -> str:
        return f"{self.prefix}_row{self.index}"

    @property
    def has_params(self) -> bool:
        return bool(self.body.params)

    def column_names(self) -> list[str]:
        return [f"p{k}" for k in range(len(self.body.params))]

    def field_types(self) -> list[str]:
        return [c_int_type(min(column), max(column)) for column in zip(*self.rows)] if self.rows[0] else []

    def function(self, kind: str) -> str:
        return f"{self.prefix}_{kind}{self.index}"


@dataclass(frozen=True)
class CValue:
    """A C expression, its type, and the interval its value lies in (in every instance)."""

    text: str
    ctype: str
    low: int
    high: int

    def as_type(self, ctype: str) -> str:
        return self.text if self.ctype == ctype else f"({ctype}){self.text}"

    def leading(self, ctype: str) -> str:
        """As the first operand of an operation in `ctype`: a small literal is an `int`, 16 bits on
        an AVR, so it is cast, or `4500 * 1000` would be computed (and overflow) in 16 bits."""
        literal = self.low == self.high and self.text.strip("()-").isdigit()
        return f"({ctype}){self.text}" if literal else self.as_type(ctype)

    @property
    def fits32(self) -> bool:
        return _fits(self.low, self.high, 32)


class Flow:
    """The intervals of the variables along a body, one state per instance (pnc.ir.ranges)."""

    def __init__(self, evaluators: list[_Evaluator], states: list[dict[int, tuple[int, int]]], facts: Facts):
        self.evaluators, self.states, self.facts = evaluators, states, facts

    def interval(self, node: Node) -> tuple[int, int]:
        values = [e.value(node, s) for e, s in zip(self.evaluators, self.states)]
        low, high = values[0]
        for value in values[1:]:
            low, high = _hull((low, high), value)
        return low, high

    def narrowed(self, condition: Node, holds: bool) -> Flow:
        states = [e.narrowed(condition, dict(s), holds) for e, s in zip(self.evaluators, self.states)]
        return Flow(self.evaluators, states, self.facts)

    def copy(self) -> Flow:
        return Flow(self.evaluators, [dict(s) for s in self.states], self.facts)

    def assign(self, stmt: SetVar) -> None:
        for evaluator, state in zip(self.evaluators, self.states):
            v = evaluator.row[stmt.param]
            low, high = evaluator.value(stmt.value, state)
            declared = self.facts.var_declared[v]
            if declared is not None:
                low, high = max(low, declared[0]), min(high, declared[1])
            if low <= high:
                state[v] = (low, high)

    def join(self, other: Flow) -> None:
        for mine, theirs in zip(self.states, other.states):
            for v in mine:
                mine[v] = _hull(mine[v], theirs[v])

    def declared(self, stmt: SetVar) -> list[tuple[int, int] | None]:
        return [self.facts.var_declared[e.row[stmt.param]] for e in self.evaluators]


def entry_flow(program: Program, body: CBody, facts: Facts, after_guard: bool) -> Flow:
    """The variables' proven ranges for each instance; after its guard held, narrowed by it."""
    evaluators, states = [], []
    for t in body.instances:
        logic, row = program.logic_of(t)
        slots = {k: program.slots[row[k]].record for k, kind in enumerate(logic.params) if kind == "slot"}
        evaluator = _Evaluator(facts, row, slots)
        state = {v.index: v.range for v in program.variables}
        if after_guard and logic.guard is not None:
            state = evaluator.narrowed(logic.guard, state, True)
        evaluators.append(evaluator)
        states.append(state)
    return Flow(evaluators, states, facts)


class CLogic:
    """C statements for one body.  `bail` is the statement that leaves the
    current function after an error; `flow` the intervals where the code is."""

    def __init__(self, program: Program, body: CBody, facts: Facts | None = None):
        self.program, self.body, self.prefix = program, body, body.prefix
        self.facts = facts or program_facts(program)
        self.scale = program.scale
        self.lines: list[str] = []
        self.depth = 1
        self.temps = 0
        self.bail = "return 0;"
        self.scanned: set[int] = set()
        self.flow = entry_flow(program, body, self.facts, False)

    def start(self, bail: str, after_guard: bool = False) -> None:
        self.lines, self.depth, self.temps, self.bail = [], 1, 0, bail
        self.flow = entry_flow(self.program, self.body, self.facts, after_guard)

    def emit(self, line: str) -> None:
        self.lines.append("    " * self.depth + line)

    def temp(self, value: str, low: int, high: int, computed_in: str = "int") -> CValue:
        """A temporary of 32 bits when its interval fits them, else 64; `computed_in`: the
        type of `value` (a 64-bit value proven to fit 32 bits is cast, exactly)."""
        ctype = "int32_t" if _fits(low, high, 32) else "int64_t"
        if ctype == "int32_t" and computed_in == "int64_t":
            value = f"(int32_t)({value})"
        name = f"t{self.temps}"
        self.temps += 1
        self.emit(f"{ctype} {name} = {value};")
        return CValue(name, ctype, low, high)

    def checked(self, helper: str, low: int, high: int, *args: CValue) -> CValue:
        """A checked int64 helper of the engine (the error ends the run, as pnc.model.evaluate's)."""
        return self._call_checked(f"{self.prefix}_{helper}(s, {', '.join(a.as_type('int64_t') for a in args)})",
                                  low, high)

    def _call_checked(self, text: str, low: int, high: int) -> CValue:
        name = f"t{self.temps}"
        self.temps += 1
        self.emit(f"int64_t {name} = {text};")
        self.emit(f"if (s->error) {self.bail}")
        return CValue(name, "int64_t", low, high)

    # ---- parameters ----
    def param(self, k: int) -> str:
        return f"p->p{k}"

    def var(self, k: int) -> str:
        return f"s->v{self.body.var_bits[k]}[{self.param(k)}]"

    def var_index(self, k: int) -> str:
        return f"(int)PNC_VAR_GLOBAL({self.body.var_base[k]}u + {self.param(k)})"

    def slot(self, k: int) -> str:
        if k in self.scanned:  # a select's where-clause reads the queued token in place (no copy per token)
            return "(*queued)"
        return f"s->slot_{self.body.slot_records[k]}[{self.param(k)}]"

    def _record(self, k: int):
        return next(r for r in self.program.records if r.c_name == self.body.slot_records[k])

    # ---- expressions ----
    def expr(self, node: Node) -> CValue:
        low, high = self.flow.interval(node)
        if isinstance(node, Const):
            return _constant(node.value)
        if isinstance(node, Param):
            return CValue(self.param(node.index), "row", low, high)
        if isinstance(node, Var):
            return CValue(self.var(node.param), f"int{self.body.var_bits[node.param]}_t", low, high)
        if isinstance(node, TokenField):
            record = self._record(node.param)
            text = f"{self.slot(node.param)}.{record.fields[node.field][1]}"
            if record.is_time(node.field):  # its low 32 bits, read as the time nearest the clock
                return CValue(f"{self.prefix}_time_of(s, {text})", "int64_t", low, high)
            return CValue(text, "field", low, high)
        if isinstance(node, Clock):
            return CValue("s->now", "int64_t", low, high)
        if isinstance(node, Tokens):
            # through a function: a cast of a narrow counter would let gcc flag
            # comparisons with negative constants as always false (-Wtype-limits)
            return CValue(f"{self.prefix}_count_of(s, (int){self.param(node.param)})", "int64_t", low, high)
        if isinstance(node, Element):  # the engine's X[i] (pnc_engine.c): the index checked
            index = self.expr(node.index)
            return self._call_checked(f"{self.prefix}_element(s, {node.array}u, {index.as_type('int64_t')})",
                                      low, high)
        assert isinstance(node, Op), node
        return self._op(node, low, high)

    def _op(self, node: Op, low: int, high: int) -> CValue:
        op, args = node.op, node.args
        if op == "and":
            left = self.expr(args[0])
            return self._branch(left, lambda: self._truth(args[1]), lambda: CValue("0", "int32_t", 0, 0), 0, 1)
        if op == "or":
            left = self.expr(args[0])
            return self._branch(left, lambda: CValue("1", "int32_t", 1, 1), lambda: self._truth(args[1]), 0, 1)
        if op == "if":
            condition = self.expr(args[0])
            return self._branch(condition, lambda: self.expr(args[1]), lambda: self.expr(args[2]), low, high)
        if op in DRAW_OPS:  # the engine's draw (pnc_engine.c): the site, then the raw arguments
            values = [self.expr(a) for a in args[2:]]
            text = ", ".join([f"{args[0].value}u", f"{args[1].value}u", *(v.as_type("int64_t") for v in values)])
            return self._call_checked(f"{self.prefix}_{op}(s, {text})", low, high)
        if op in ("fmul", "fdiv"):
            unscaled = self._unscaled(op, args, low, high)
            if unscaled is not None:
                return unscaled
        values = [self.expr(a) for a in args]
        if op in _COMPARE:
            decided = _decided(op, *values)
            if decided is not None:  # (a comparison a narrow type settles would also upset -Wtype-limits)
                for value in values:
                    if value.text.startswith("t"):
                        self.emit(f"(void){value.text};")  # evaluated for its errors only
                return CValue(str(int(decided)), "int32_t", int(decided), int(decided))
            if values[0].text == values[1].text:  # `now <= now`: one value, a known answer (-Wtautological-compare)
                same = int(op in ("eq", "le", "ge"))
                return CValue(str(same), "int32_t", same, same)
            common = self._common(*values)
            return self.temp(f"{values[0].as_type(common)} {_COMPARE[op]} {values[1].as_type(common)}", 0, 1)
        if op == "not":
            return self.temp(f"!{values[0].text}", 0, 1)
        if op in ("min", "max"):
            return self._min_max(op, *values, low, high)
        if op == "clamp":
            x, lo, hi = values
            below = self._min_max("min", x, hi, min(x.low, hi.low), min(x.high, hi.high))
            return self._min_max("max", lo, below, low, high)
        return self._arithmetic(op, values, low, high)

    def _unscaled(self, op: str, args: list[Node], low: int, high: int) -> CValue | None:
        """fmul(int_to_fixed(x), b) is exactly x * b, and fdiv(a, int_to_fixed(y)) exactly trunc(a / y): the
        scale cancels, so a counter times a duration needs no division (a 64-bit one on an 8-bit chip); so
        it does for an integer literal, which arrives already made fixed (`x / 10`: a constant 10 * scale).
        Only where the intervals prove the scaled form cannot overflow either, so the errors stay the same."""
        scaled = [isinstance(a, Op) and a.op == "scale" for a in args]
        whole = [isinstance(a, Const) and a.value != 0 and a.value % self.scale == 0 for a in args]
        if op == "fdiv" and whole[1]:  # `x / 10`: the literal made fixed at compile time, 10 * scale
            (a_low, a_high), y = self.flow.interval(args[0]), args[1].value // self.scale
            if not _fits(a_low * self.scale, a_high * self.scale):
                return None
            return self._arithmetic("div", [self.expr(args[0]), _constant(y)], low, high)
        if op == "fmul" and any(whole) and not any(scaled):  # `x * 3`: a * (3 * scale) / scale is a * 3
            x, y = (args[1], args[0].value) if whole[0] else (args[0], args[1].value)
            x_low, x_high = self.flow.interval(x)
            if not _fits(min(x_low * y, x_high * y), max(x_low * y, x_high * y)):
                return None
            return self._arithmetic("mul", [self.expr(x), _constant(y // self.scale)], low, high)
        if op == "fmul" and any(scaled):
            x, b = (args[0].args[0], args[1]) if scaled[0] else (args[1].args[0], args[0])
            (x_low, x_high), b_range = self.flow.interval(x), self.flow.interval(b)
            corners = [p * q * self.scale for p in (x_low, x_high) for q in b_range]
            if not (_fits(x_low * self.scale, x_high * self.scale) and _fits(min(corners), max(corners))):
                return None
            return self._arithmetic("mul", [self.expr(x), self.expr(b)], low, high)
        if op == "fdiv" and scaled[1]:
            (a_low, a_high), (y_low, y_high) = self.flow.interval(args[0]), self.flow.interval(args[1].args[0])
            if not (_fits(a_low * self.scale, a_high * self.scale) and _fits(y_low * self.scale, y_high * self.scale)):
                return None
            return self._arithmetic("div", [self.expr(args[0]), self.expr(args[1].args[0])], low, high)
        return None

    def _common(self, *values: CValue) -> str:
        return "int32_t" if all(v.fits32 for v in values) else "int64_t"

    def _truth(self, node: Node) -> CValue:
        value = self.expr(node)
        return CValue(f"({value.text} != 0)", "int", 0, 1)

    def _min_max(self, op: str, a: CValue, b: CValue, low: int, high: int) -> CValue:
        """min(a, b) / max(a, b): `a < b ? a : b`, or the operand itself where the intervals settle which
        one it is (the comparison there would upset -Wtype-limits: a wide constant against a narrow type)."""
        first_wins = _decided("le" if op == "min" else "ge", a, b)
        second_wins = _decided("le" if op == "min" else "ge", b, a)
        if first_wins or second_wins:
            chosen, other = (a, b) if first_wins else (b, a)
            if other.text.startswith("t"):
                self.emit(f"(void){other.text};")  # evaluated for its errors only
            return chosen
        common = self._common(a, b)
        sign = "<" if op == "min" else ">"
        return self.temp(f"{a.as_type(common)} {sign} {b.as_type(common)} ? {a.as_type(common)} : "
                         f"{b.as_type(common)}", low, high, common)

    def _arithmetic(self, op: str, values: list[CValue], low: int, high: int) -> CValue:
        """An operation that can fail: plain C where the intervals prove it cannot, else the checked helper."""
        a = values[0]
        b = values[1] if len(values) > 1 else None
        scale = _constant(self.scale)
        if op in _ARITHMETIC:
            return self._plain(f"{{a}} {_ARITHMETIC[op]} {{b}}", _exact(op, a, b), low, high, a, b) or \
                self.checked(op, low, high, a, b)
        if op == "neg":
            return self._plain("-{a}", (-a.high, -a.low), low, high, a) or self.checked("neg", low, high, a)
        if op == "abs":
            exact = (0, max(abs(a.low), abs(a.high)))
            return self._plain("{a} < 0 ? -{a} : {a}", exact, low, high, a) or self.checked("abs", low, high, a)
        if op == "scale":
            return self._plain("{a} * {b}", _exact("mul", a, scale), low, high, a, scale) or \
                self.checked("mul", low, high, a, scale)
        if op == "unscale":  # by the scale, never 0: cannot fail
            return self._plain("{a} / {b}", _quotient(a, scale), low, high, a, scale)
        if op == "div" and _quotient(a, b) is not None and not (a.fits32 and b.fits32) \
                and _fits(a.low, a.high, 48) and _fits(b.low, b.high, 16):
            # a 64-bit dividend by a small divisor: two 32-bit divisions (the engine's div_narrow), not one
            # of 64 bits, a slow library loop on an 8-bit chip
            return self.temp(f"{self.prefix}_div_narrow({a.as_type('int64_t')}, {b.as_type('int32_t')})", low, high,
                             "int64_t")
        if op in ("div", "mod"):
            quotient = _quotient(a, b)
            pattern = "{a} / {b}" if op == "div" else "{a} % {b}"
            found = self._plain(pattern, quotient, low, high, a, b) if quotient is not None else None
            return found or self.checked(op, low, high, a, b)
        if op == "fmul":
            product = _exact("mul", a, b)
            if _fits(*product):
                common = "int32_t" if _fits(*product, 32) and a.fits32 and b.fits32 else "int64_t"
                return self.temp(f"{a.leading(common)} * {b.as_type(common)} / {scale.as_type(common)}", low, high,
                                 common)
            return self.checked("fmul", low, high, a, b)
        assert op == "fdiv", op
        scaled = _exact("mul", a, scale)
        dividend = CValue("", "int64_t", *scaled)
        quotient = _quotient(dividend, b) if _fits(*scaled) else None
        if quotient is not None and _fits(*quotient):
            common = "int32_t" if _fits(*scaled, 32) and _fits(*quotient, 32) and b.fits32 else "int64_t"
            return self.temp(f"{a.leading(common)} * {scale.as_type(common)} / {b.as_type(common)}", low, high,
                             common)
        return self.checked("fdiv", low, high, a, b)

    def _plain(self, pattern: str, exact: tuple[int, int], low: int, high: int, *values: CValue) -> CValue | None:
        """The operation in plain C when its exact result cannot overflow: in 32 bits when it and its
        operands fit them; None when it could overflow."""
        if not _fits(*exact):
            return None
        common = "int32_t" if _fits(*exact, 32) and all(v.fits32 for v in values) else "int64_t"
        names = dict(zip("ab", (v.leading(common) if k == 0 else v.as_type(common) for k, v in enumerate(values))))
        return self.temp(pattern.format(**names), low, high, common)

    def _branch(self, condition: CValue, then, otherwise, low: int, high: int) -> CValue:
        ctype = "int32_t" if _fits(low, high, 32) else "int64_t"
        name = f"t{self.temps}"
        self.temps += 1
        self.emit(f"{ctype} {name};")
        self.emit(f"if ({condition.text}) {{")
        self.depth += 1
        value = then()
        self.emit(f"{name} = {value.as_type(ctype)};")
        self.depth -= 1
        self.emit("} else {")
        self.depth += 1
        value = otherwise()
        self.emit(f"{name} = {value.as_type(ctype)};")
        self.depth -= 1
        self.emit("}")
        return CValue(name, ctype, low, high)

    # ---- statements ----
    def statements(self, stmts) -> None:
        for stmt in stmts:
            if isinstance(stmt, SetVar):
                self._assign(stmt)
                self.flow.assign(stmt)
            elif isinstance(stmt, SetField):
                record = self._record(stmt.param)
                _, c_field, kind, _ = record.fields[stmt.field]
                # a value field (int, fixed, enum) of a colour set: its declared range sets its C width
                ctype = "bool" if kind == "bool" else f"int{c_signed_bits(*record.ranges[stmt.field])}_t" \
                    if kind != "enum" else c_int_type(*record.ranges[stmt.field])
                self.emit(f"{self.slot(stmt.param)}.{c_field} = {self.expr(stmt.value).as_type(ctype)};")
            elif isinstance(stmt, When):
                condition = self.expr(stmt.condition)
                before = self.flow
                self.emit(f"if ({condition.text}) {{")
                self.depth += 1
                self.flow = before.narrowed(stmt.condition, True)
                self.statements(stmt.then)
                after = self.flow
                self.depth -= 1
                self.flow = before.narrowed(stmt.condition, False)
                if stmt.otherwise:
                    self.emit("} else {")
                    self.depth += 1
                    self.statements(stmt.otherwise)
                    self.depth -= 1
                self.emit("}")
                self.flow.join(after)
            elif isinstance(stmt, Warn):
                self.emit(f"{self.prefix}_warn(s, (int){self.expr(stmt.message).text});")
            elif isinstance(stmt, Fail):
                self.emit(f"{self.prefix}_fail(s, PNC_ERR_FAIL, (int){self.expr(stmt.message).text});")
                self.emit(self.bail)

    def _assign(self, stmt: SetVar) -> None:
        value = self.expr(stmt.value)
        if not value.text.startswith("t"):  # `x = x` must not compare x with itself
            value = self.temp(value.as_type("int64_t"), value.low, value.high, "int64_t")
        declared = self.flow.declared(stmt)
        checks = []
        if stmt.low is not None:
            low = self.expr(stmt.low)
            if any(d is None or value.low < d[0] for d in declared):
                checks.append(f"{value.as_type('int64_t')} < {low.as_type('int64_t')}")
        if stmt.high is not None:
            high = self.expr(stmt.high)
            if any(d is None or value.high > d[1] for d in declared):
                checks.append(f"{value.as_type('int64_t')} > {high.as_type('int64_t')}")
        index = self.var_index(stmt.param)
        if checks:
            self.emit(f"if ({' || '.join(checks)}) {{")
            self.emit(f"    {self.prefix}_fail(s, PNC_ERR_RANGE, {index});")
            self.emit(f"    {self.bail}")
            self.emit("}")
        target, bits = self.var(stmt.param), self.body.var_bits[stmt.param]
        self.emit(f"if ({value.as_type('int64_t')} != (int64_t){target}) {{")
        at = f"{self.body.var_base[stmt.param]}u + {self.param(stmt.param)}"
        self.emit(f"    {self.prefix}_touch_var_at(s, {at}, (int64_t){target});")
        # the value is within the variable's proven range (pnc.ir.ranges): its width holds it
        self.emit(f"    {target} = {value.as_type(f'int{bits}_t')};")
        self.emit("}")

    def selects(self, keep_found: bool, missing: str) -> None:
        """Bind the body's selects, each to the first matching token in FIFO order (`keep_found`: and
        note its cell, which the start takes)."""
        for j, select in enumerate(self.body.body.selects):
            record = self.body.slot_records[select.slot]
            first = next(i for i, r in enumerate(self.program.records) if r.c_name == record)
            self.emit("{")
            self.depth += 1
            self.emit(f"int q = (int)PNC_R8({self.prefix}_place_queue[{self.param(select.place)}]);")
            self.emit("PNC_CELL_T c;")
            self.emit(f"for (c = {self._select_start(select)}; c != PNC_NO_CELL; c = s->next_cell[c]) {{")
            self.depth += 1
            cell = f"s->pool_{record}[c - PNC_FIRST_CELL_{first}]"
            if select.where is not None:
                self.emit(f"const {self.prefix}_{record} *queued = &{cell};")
                self.emit("(void)queued;")
                self.scanned = {select.slot}
                value = self.expr(select.where)
                self.scanned = set()
                self.emit(f"if ({value.text}) {{")
                self.emit("    break;")
                self.emit("}")
            else:
                self.emit("break;")
            self.depth -= 1
            self.emit("}")
            self.emit(f"if (c == PNC_NO_CELL) {{ {missing} }}")
            self.emit(f"{self.slot(select.slot)} = {cell}; /* the token found, bound once */")
            if keep_found:
                self.emit(f"s->found[{j}] = c;")
            self.depth -= 1
            self.emit("}")

    @staticmethod
    def _key(value: CValue) -> str:
        """A key value as the index takes it: an unsigned (PNC_NO_KEY when it is none: no token holds it)."""
        if 0 <= value.low and value.high < 0xFFFF:
            return f"(unsigned){value.text}"
        wide = value.as_type("int64_t")
        return f"({wide} < 0 || {wide} >= 0xFFFF ? PNC_NO_KEY : (unsigned){wide})"

    def _select_start(self, select) -> str:
        """Where a select's scan of queue q starts: the head, or through the queue index (pnc.ir.index)
        the first token of its key, or nowhere when none of its keys is there."""
        if select.key_field < 0:
            return "s->queue_head[q]"
        keys = [self._key(self.expr(value)) for value in select.key_values]
        if len(keys) == 1:
            return f"{self.prefix}_index_seek(s, q, {keys[0]})"
        held = " || ".join(f"{self.prefix}_index_holds(s, q, {key})" for key in keys)
        return f"({held}) ? s->queue_head[q] : PNC_NO_CELL"


def _constant(value: int) -> CValue:
    if _fits(value, value, 16):
        return CValue(str(value) if value >= 0 else f"({value})", "int32_t", value, value)
    if _fits(value, value, 32):
        return CValue(f"INT32_C({value})" if value >= 0 else f"(-INT32_C({-value}))", "int32_t", value, value)
    return CValue(c_int64(value), "int64_t", value, value)


def _decided(op: str, a: CValue, b: CValue) -> bool | None:
    """A comparison the intervals settle in every instance (True/False), else None."""
    always = {"lt": (a.high < b.low, a.low >= b.high), "le": (a.high <= b.low, a.low > b.high),
              "gt": (a.low > b.high, a.high <= b.low), "ge": (a.low >= b.high, a.high < b.low),
              "eq": (a.low == a.high == b.low == b.high, a.high < b.low or b.high < a.low),
              "ne": (a.high < b.low or b.high < a.low, a.low == a.high == b.low == b.high)}[op]
    return True if always[0] else False if always[1] else None


def _quotient(a: CValue, b: CValue) -> tuple[int, int] | None:
    """The exact interval of trunc(a / b), unbounded; None if b may be 0.  Trunc division is monotone
    in each argument where b keeps its sign, so the corners bound it."""
    if b.low <= 0 <= b.high:
        return None
    values = []
    for x in (a.low, a.high):
        for y in (b.low, b.high):
            q = abs(x) // abs(y)
            values.append(q if (x < 0) == (y < 0) else -q)
    return min(values), max(values)


def _exact(op: str, a: CValue, b: CValue) -> tuple[int, int]:
    """The exact result interval of a + b, a - b, a * b (unbounded integers)."""
    if op == "add":
        return a.low + b.low, a.high + b.high
    if op == "sub":
        return a.low - b.high, a.high - b.low
    products = [x * y for x in (a.low, a.high) for y in (b.low, b.high)]
    return min(products), max(products)


# --------------------------------------------------------------------------
# The functions of one body


def _function(signature: str, note: str, lines: list[str]) -> str:
    used = ["    (void)s;"] + (["    (void)p;"] if "*p)" in signature else [])
    return f"/* {note} */\n{signature} {{\n" + "\n".join(used + lines) + "\n}"


def body_functions(program: Program, body: CBody, note: str) -> list[str]:
    """The functions of one shared body."""
    b, n = body.body, body.prefix
    facts = program_facts(program)
    params = f", const {body.row_type} *p" if body.has_params else ""
    emit = CLogic(program, body, facts)
    blocks = []
    if b.has_try:
        emit.start("return false;")
        emit.selects(True, "return false;")
        emit.emit(f"return {emit.expr(b.guard).text} != 0;" if b.guard is not None else "return true;")
        blocks.append(_function(f"static bool {body.function('try')}({n}_state *s{params})", note, emit.lines))
    if b.wake is not None:
        blocks += _wake_functions(program, body, note, params, facts)
    if b.on_start or b.firing_time is not None:
        returns = b.firing_time is not None
        emit.start("return 0;" if returns else "return;", after_guard=True)
        emit.statements(b.on_start)
        if returns:
            value = emit.expr(b.firing_time)
            emit.emit(f"return {value.as_type('int64_t')};")
        kind = "int64_t" if returns else "void"
        blocks.append(_function(f"static {kind} {body.function('start')}({n}_state *s{params})", note, emit.lines))
    if b.on_complete:
        emit.start("return;")
        emit.statements(b.on_complete)
        blocks.append(_function(f"static void {body.function('complete')}({n}_state *s{params})", note, emit.lines))
    return blocks


def firing_time_high(program: Program, body: CBody) -> int:
    """The most ticks the body's firing time can be in any of its instances (the top of its interval,
    after its guard held and its on_start ran), which decides whether 32 bits keep its completions."""
    emit = CLogic(program, body, program_facts(program))
    emit.start("return 0;", after_guard=True)
    emit.statements(body.body.on_start)
    return emit.expr(body.body.firing_time).high


def _wake_functions(program: Program, body: CBody, note: str, params: str, facts: Facts) -> list[str]:
    """`<n>_wake<k>`: the first tick at which time alone could let the
    instance start (PNC_NEVER: not before an event).  Each part of the guard
    is its own function: an error in one part means `now + 1` for that part
    (pnc.model.evaluate.wake_time)."""
    b, n = body.body, body.prefix
    args = "s, p" if body.has_params else "s"
    parts: list[str] = []
    emit = CLogic(program, body, facts)

    def combine(wake: Wake) -> str:
        if isinstance(wake, (WakeAll, WakeAny)):
            helper = "wake_and" if isinstance(wake, WakeAll) else "wake_or"
            text = combine(wake.parts[0])
            for part in wake.parts[1:]:
                text = f"{n}_{helper}({text}, {combine(part)})"
            return text
        if isinstance(wake, WakePoll):
            return "s->now + 1"
        index = len(parts)
        emit.start("return PNC_WAKE_ERROR;")
        if isinstance(wake, WakeIf):
            value = emit.expr(wake.condition)
            emit.emit(f"return {value.text} != 0 ? s->now + 1 : PNC_NEVER;")
        else:
            assert isinstance(wake, WakeAt)
            value = emit.expr(wake.bound)
            emit.emit(f"return {n}_wake_cmp({_WAKE_OPS[wake.op]}, {value.as_type('int64_t')}, s->now);")
        parts.append(_function(f"static int64_t {body.function('wake')}_{index}({n}_state *s{params})", note,
                               emit.lines))
        return f"{n}_wake_part(s, {body.function('wake')}_{index}({args}))"

    main = CLogic(program, body, facts)
    main.start("{ s->error = 0; return s->now + 1; }")
    if isinstance(b.wake, WakePoll):
        main.emit("return s->now + 1;")
    else:
        main.selects(False, "return PNC_NEVER;")
        main.emit(f"return {combine(b.wake)};")
    return parts + [_function(f"static int64_t {body.function('wake')}({n}_state *s{params})", note, main.lines)]


