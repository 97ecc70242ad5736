"""IR logic bodies -> C99 statements, as three-address code.

C leaves the order in which function arguments are evaluated open, so every
checked operation gets its own statement and temporary, followed by
`if (s->error) <bail>`: the first run-time error is then the one
pnc.model.evaluate reports.  Values are int64 (raw: fixed scaled, bools
0/1, enum members by index).

Where a body's parameters come from is a `CParams` strategy: `RowParams`
writes one instance's values as constants (one C function per transition).
"""

from __future__ import annotations

from pnc.ir.program import (Clock, Const, Fail, Logic, Node, Op, Param, Program, SetVar, TokenField, Tokens, Var,
                            Warn, When)
from pnc.model.evaluate import INT64_MIN


def c_int64(value: int) -> str:
    if value == INT64_MIN:
        return "INT64_MIN"
    return f"INT64_C({value})" if value >= 0 else f"(-INT64_C({-value}))"


class RowParams:
    """One instance's parameter values, written into the code as constants."""

    def __init__(self, program: Program, body: Logic, row: tuple[int, ...]):
        self.program, self.body, self.row = program, body, row

    def value(self, k: int) -> str:
        return c_int64(self.row[k])

    def var(self, k: int) -> str:
        return f"s->vars[{self.row[k]}]"

    def var_index(self, k: int) -> str:
        return str(self.row[k])

    def place(self, k: int) -> str:
        return str(self.row[k])

    def slot(self, k: int) -> str:
        """The state member holding the token of slot parameter k."""
        slot = self.program.slots[self.row[k]]
        record = self.program.record(slot.record)
        return f"s->slot_{record.c_name}[{slot.local}]"

    def slot_index(self, k: int) -> str:
        return str(self.row[k])

    def slot_record(self, k: int) -> str:
        return self.program.slots[self.row[k]].record


_CHECKED = {"add": "add", "sub": "sub", "mul": "mul", "div": "div", "mod": "mod", "fmul": "fmul", "fdiv": "fdiv"}
_COMPARE = {"eq": "==", "ne": "!=", "lt": "<", "le": "<=", "gt": ">", "ge": ">="}


class CLogic:
    """C statements for one body's expressions and statements.  `prefix` is
    the generated identifier prefix (`humanoid`), `bail` the statement that
    leaves the current function after an error."""

    def __init__(self, program: Program, params, prefix: str):
        self.program, self.params, self.prefix = program, params, prefix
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

    def field(self, node: TokenField) -> str:
        record = self.program.record(self.params.slot_record(node.param))
        return f"{self.params.slot(node.param)}.{record.fields[node.field][1]}"

    def expr(self, node: Node) -> str:
        if isinstance(node, Const):
            return c_int64(node.value)
        if isinstance(node, Param):
            return self.params.value(node.index)
        if isinstance(node, Var):
            return self.params.var(node.param)
        if isinstance(node, TokenField):
            return f"(int64_t){self.field(node)}"
        if isinstance(node, Clock):
            return "s->now"
        if isinstance(node, Tokens):
            # through a function: a cast of a narrow counter would let gcc flag
            # comparisons with negative constants as always false (-Wtype-limits)
            return f"{self.prefix}_count_of(s, {self.params.place(node.param)})"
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
            return self.call(_CHECKED[op], *values)
        if op in _COMPARE:
            return self.temp(f"({values[0]} {_COMPARE[op]} {values[1]})", False)
        if op == "not":
            return self.temp(f"!{values[0]}", False)
        if op in ("neg", "abs"):
            return self.call(op, values[0])
        if op == "scale":
            return self.call("mul", values[0], c_int64(self.scale))
        if op == "unscale":
            return self.call("div", values[0], c_int64(self.scale))
        if op in ("min", "max"):
            sign = "<" if op == "min" else ">"
            return self.temp(f"({values[0]} {sign} {values[1]} ? {values[0]} : {values[1]})", False)
        assert op == "clamp", op
        return self.temp(f"{self.prefix}_clamp({values[0]}, {values[1]}, {values[2]})", False)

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

    def body(self, stmts) -> None:
        for stmt in stmts:
            if isinstance(stmt, SetVar):
                self._assign(stmt)
            elif isinstance(stmt, When):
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
                self.emit(f"{self.prefix}_warn(s, (int){self.expr(stmt.message)});")
            elif isinstance(stmt, Fail):
                self.emit(f"{self.prefix}_fail(s, {self.prefix.upper()}_ERR_FAIL, (int){self.expr(stmt.message)});")
                self.emit(self.bail)

    def _assign(self, stmt: SetVar) -> None:
        value = self.expr(stmt.value)
        checks = [f"{value} < {self.expr(stmt.low)}"] if stmt.low is not None else []
        checks += [f"{value} > {self.expr(stmt.high)}"] if stmt.high is not None else []
        if checks:
            self.emit(f"if ({' || '.join(checks)}) {{")
            self.emit(f"    {self.prefix}_fail(s, {self.prefix.upper()}_ERR_RANGE, {self.params.var_index(stmt.param)});")
            self.emit(f"    {self.bail}")
            self.emit("}")
        self.emit(f"{self.params.var(stmt.param)} = {value};")


def transition_functions(program: Program, t: int, prefix: str) -> list[str]:
    """The C functions of one transition's logic (`<prefix>_try_<t>` ...), its row's values as constants."""
    from pnc.ir.names import c_comment

    found = program.logic_of(t)
    if found is None:
        return []
    body, row = found
    params = RowParams(program, body, row)
    emit = CLogic(program, params, prefix)
    transition = program.transitions[t]
    note = f"/* {c_comment(transition.name)} (line {transition.line}) */"
    state = f"{prefix}_state *s"
    blocks = []
    if body.has_try:
        emit.start("return false;")
        for s in body.selects:
            record = program.record(params.slot_record(s.slot))
            i, place = f"i{s.slot}", params.place(s.place)
            emit.emit(f"uint32_t {i};")
            emit.emit(f"for ({i} = 0; {i} < (uint32_t)s->marking[{place}]; {i}++) {{")
            emit.depth += 1
            emit.emit(f"{prefix}_get_{record.c_name}(s, {place}, {i}, &{params.slot(s.slot)});")
            emit.emit(f"if ({emit.expr(s.where)}) break;" if s.where is not None else "break;")
            emit.depth -= 1
            emit.emit("}")
            emit.emit(f"if ({i} >= (uint32_t)s->marking[{place}]) return false;")
            emit.emit(f"s->positions[{params.slot_index(s.slot)}] = {i};")
        emit.emit(f"return {emit.expr(body.guard)} != 0;" if body.guard is not None else "return true;")
        blocks.append(f"{note}\nstatic bool {prefix}_try_{t}({state}) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    if body.on_start:
        emit.start("return;")
        emit.body(body.on_start)
        blocks.append(f"{note}\nstatic void {prefix}_start_{t}({state}) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    if body.firing_time is not None:
        emit.start("return 0;")
        value = emit.expr(body.firing_time)
        emit.emit(f"return {value};")
        blocks.append(f"{note}\nstatic int64_t {prefix}_ft_{t}({state}) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    if body.on_complete:
        emit.start("return;")
        emit.body(body.on_complete)
        blocks.append(f"{note}\nstatic void {prefix}_complete_{t}({state}) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    return blocks
