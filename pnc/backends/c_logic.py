"""IR logic bodies -> C99 functions, one set per shared body, as three-address code.

C leaves the order in which function arguments are evaluated open, so every
checked operation gets its own statement and temporary, followed by
`if (s->error) <bail>`: the first run-time error is then the one
pnc.model.evaluate reports.  Values are int64 (raw: fixed scaled, bools
0/1, enum members by index).

A body's functions take the state and a pointer to one row of its parameter
table (`const <model>_row<k> *p`): `p->p3` is parameter 3 of the instance
being run.  The dispatchers (`<model>_logic_try` ...) find the body and row of
a transition and call them; the engine (pnc/runtime/pnc_engine.c) calls the
dispatchers.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.ir.program import (Clock, Const, Fail, Logic, Node, Op, Param, Program, SetVar, TokenField, Tokens, Var,
                            Wake, WakeAll, WakeAny, WakeAt, WakeIf, WakePoll, Warn, When)
from pnc.model.evaluate import INT64_MIN

_WAKE_OPS = {"ge": 0, "gt": 1, "le": 2, "lt": 3, "eq": 4, "ne": 5}
_CHECKED = {"add", "sub", "mul", "div", "mod", "fmul", "fdiv", "neg", "abs"}
_COMPARE = {"eq": "==", "ne": "!=", "lt": "<", "le": "<=", "gt": ">", "ge": ">="}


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


@dataclass(frozen=True)
class CBody:
    """The C spelling of one body for the instances whose variables have the
    same widths: its row type and the C value of every row.  A variable
    parameter k is its index in the array of its width (`p<k>`) and, last in
    the row, its index among all variables (`g<k>`)."""

    index: int                          # its number among the C bodies
    body: Logic
    instances: tuple[int, ...]          # transitions
    rows: tuple[tuple[int, ...], ...]   # the row values, then the global index of each variable parameter
    slot_records: dict[int, str]        # slot parameter -> record C name
    var_bits: dict[int, int]            # variable parameter -> the width of its array
    prefix: str

    @property
    def row_type(self) -> str:
        return f"{self.prefix}_row{self.index}"

    def column_names(self) -> list[str]:
        return [f"p{k}" for k in range(len(self.body.params))] + [f"g{k}" for k in sorted(self.var_bits)]

    @property
    def has_params(self) -> bool:
        return bool(self.body.params)

    def field_types(self) -> list[str]:
        return [c_int_type(min(column), max(column)) for column in zip(*self.rows)] if self.rows[0] else []

    def function(self, kind: str) -> str:
        return f"{self.prefix}_{kind}{self.index}"


class CLogic:
    """C statements for one body.  `bail` is the statement that leaves the
    current function after an error."""

    def __init__(self, program: Program, body: CBody):
        self.program, self.body, self.prefix = program, body, body.prefix
        self.scale = program.scale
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

    # ---- parameters ----
    def param(self, k: int) -> str:
        return f"p->p{k}"

    def var(self, k: int) -> str:
        return f"s->v{self.body.var_bits[k]}[{self.param(k)}]"

    def var_index(self, k: int) -> str:
        return f"(int)p->g{k}"

    def slot(self, k: int) -> str:
        return f"s->slot_{self.body.slot_records[k]}[{self.param(k)}]"

    # ---- expressions ----
    def expr(self, node: Node) -> str:
        if isinstance(node, Const):
            return c_int64(node.value)
        if isinstance(node, Param):
            return f"(int64_t){self.param(node.index)}"
        if isinstance(node, Var):
            return f"(int64_t){self.var(node.param)}"
        if isinstance(node, TokenField):
            record = next(r for r in self.program.records if r.c_name == self.body.slot_records[node.param])
            return f"(int64_t){self.slot(node.param)}.{record.fields[node.field][1]}"
        if isinstance(node, Clock):
            return "s->now"
        if isinstance(node, Tokens):
            # through a function: a cast of a narrow counter would let gcc flag
            # comparisons with negative constants as always false (-Wtype-limits)
            return f"{self.prefix}_count_of(s, (int){self.param(node.param)})"
        assert isinstance(node, Op), node
        return self._op(node)

    def _op(self, node: Op) -> str:
        op, args = node.op, node.args
        if op == "and":
            return self._branch(self.expr(args[0]), lambda: f"({self.expr(args[1])} != 0)", lambda: "0")
        if op == "or":
            return self._branch(self.expr(args[0]), lambda: "1", lambda: f"({self.expr(args[1])} != 0)")
        if op == "if":
            return self._branch(self.expr(args[0]), lambda: self.expr(args[1]), lambda: self.expr(args[2]))
        values = [self.expr(a) for a in args]
        if op in _CHECKED:
            return self.call(op, *values)
        if op in _COMPARE:
            return self.temp(f"({values[0]} {_COMPARE[op]} {values[1]})", False)
        if op == "not":
            return self.temp(f"!{values[0]}", False)
        if op == "scale":
            return self.call("mul", values[0], c_int64(self.scale))
        if op == "unscale":
            return self.call("div", values[0], c_int64(self.scale))
        return self.temp(f"{self.prefix}_{op}({', '.join(values)})", False)  # min, max, clamp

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

    # ---- statements ----
    def statements(self, stmts) -> None:
        for stmt in stmts:
            if isinstance(stmt, SetVar):
                self._assign(stmt)
            elif isinstance(stmt, When):
                condition = self.expr(stmt.condition)
                self.emit(f"if ({condition}) {{")
                self.depth += 1
                self.statements(stmt.then)
                self.depth -= 1
                if stmt.otherwise:
                    self.emit("} else {")
                    self.depth += 1
                    self.statements(stmt.otherwise)
                    self.depth -= 1
                self.emit("}")
            elif isinstance(stmt, Warn):
                self.emit(f"{self.prefix}_warn(s, (int){self.expr(stmt.message)});")
            elif isinstance(stmt, Fail):
                self.emit(f"{self.prefix}_fail(s, PNC_ERR_FAIL, (int){self.expr(stmt.message)});")
                self.emit(self.bail)

    def _assign(self, stmt: SetVar) -> None:
        value = self.expr(stmt.value)
        if not value.startswith("t"):
            value = self.temp(value, False)  # `x = x` must not compare x with itself
        checks = [f"{value} < {self.expr(stmt.low)}"] if stmt.low is not None else []
        checks += [f"{value} > {self.expr(stmt.high)}"] if stmt.high is not None else []
        index = self.var_index(stmt.param)
        if checks:
            self.emit(f"if ({' || '.join(checks)}) {{")
            self.emit(f"    {self.prefix}_fail(s, PNC_ERR_RANGE, {index});")
            self.emit(f"    {self.bail}")
            self.emit("}")
        target, bits = self.var(stmt.param), self.body.var_bits[stmt.param]
        self.emit(f"if ({value} != (int64_t){target}) {{")
        self.emit(f"    {self.prefix}_touch_var(s, {index}, (int64_t){target});")
        # the value is within the variable's proven range (pnc.ir.ranges): its width holds it
        self.emit(f"    {target} = {value if bits == 64 else f'(int{bits}_t){value}'};")
        self.emit("}")

    def selects(self, found_position: bool, missing: str) -> None:
        """Bind the body's selects, each to the first matching token in FIFO order."""
        for j, select in enumerate(self.body.body.selects):
            record = self.body.slot_records[select.slot]
            first = next(i for i, r in enumerate(self.program.records) if r.c_name == record)
            self.emit("{")
            self.depth += 1
            self.emit("PNC_CELL_T c;")
            self.emit("uint16_t i = 0;")
            self.emit(f"for (c = s->queue_head[PNC_R8({self.prefix}_place_queue[{self.param(select.place)}])]; "
                      f"c != PNC_NO_CELL; c = s->next_cell[c], i++) {{")
            self.depth += 1
            self.emit(f"{self.slot(select.slot)} = s->pool_{record}[c - PNC_FIRST_CELL_{first}];")
            if select.where is not None:
                value = self.expr(select.where)
                self.emit(f"if ({value}) {{")
                self.emit("    break;")
                self.emit("}")
            else:
                self.emit("break;")
            self.depth -= 1
            self.emit("}")
            self.emit(f"if (c == PNC_NO_CELL) {{ {missing} }}")
            if found_position:
                self.emit(f"s->positions[{j}] = i;")
            else:
                self.emit("(void)i;")
            self.depth -= 1
            self.emit("}")


# --------------------------------------------------------------------------
# The functions of one body


def _function(signature: str, note: str, lines: list[str]) -> str:
    used = ["    (void)s;"] + (["    (void)p;"] if "*p)" in signature else [])
    return f"/* {note} */\n{signature} {{\n" + "\n".join(used + lines) + "\n}"


def body_functions(program: Program, body: CBody, note: str) -> list[str]:
    """The row table and the functions of one shared body."""
    b, n = body.body, body.prefix
    params = f", const {body.row_type} *p" if body.has_params else ""
    emit = CLogic(program, body)
    blocks = []
    if b.has_try:
        emit.start("return false;")
        emit.selects(True, "return false;")
        emit.emit(f"return {emit.expr(b.guard)} != 0;" if b.guard is not None else "return true;")
        blocks.append(_function(f"static bool {body.function('try')}({n}_state *s{params})", note, emit.lines))
    if b.wake is not None:
        blocks += _wake_functions(program, body, note, params)
    if b.on_start or b.firing_time is not None:
        returns = b.firing_time is not None
        emit.start("return 0;" if returns else "return;")
        emit.statements(b.on_start)
        if returns:
            value = emit.expr(b.firing_time)
            emit.emit(f"return {value};")
        kind = "int64_t" if returns else "void"
        blocks.append(_function(f"static {kind} {body.function('start')}({n}_state *s{params})", note, emit.lines))
    if b.on_complete:
        emit.start("return;")
        emit.statements(b.on_complete)
        blocks.append(_function(f"static void {body.function('complete')}({n}_state *s{params})", note, emit.lines))
    return blocks


def _wake_functions(program: Program, body: CBody, note: str, params: str) -> list[str]:
    """`<n>_wake<k>`: the first tick at which time alone could let the
    instance start (PNC_NEVER: not before an event).  Each part of the guard
    is its own function: an error in one part means `now + 1` for that part
    (pnc.model.evaluate.wake_time)."""
    b, n = body.body, body.prefix
    args = "s, p" if body.has_params else "s"
    parts: list[str] = []
    emit = CLogic(program, body)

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
            emit.emit(f"return {value} != 0 ? s->now + 1 : PNC_NEVER;")
        else:
            assert isinstance(wake, WakeAt)
            value = emit.expr(wake.bound)
            emit.emit(f"return {n}_wake_cmp({_WAKE_OPS[wake.op]}, {value}, s->now);")
        parts.append(_function(f"static int64_t {body.function('wake')}_{index}({n}_state *s{params})", note,
                               emit.lines))
        return f"{n}_wake_part(s, {body.function('wake')}_{index}({args}))"

    main = CLogic(program, body)
    main.start("{ s->error = 0; return s->now + 1; }")
    if isinstance(b.wake, WakePoll):
        main.emit("return s->now + 1;")
    else:
        main.selects(False, "return PNC_NEVER;")
        main.emit(f"return {combine(b.wake)};")
    return parts + [_function(f"static int64_t {body.function('wake')}({n}_state *s{params})", note, main.lines)]
