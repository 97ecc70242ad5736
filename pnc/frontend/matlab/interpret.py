"""Runs MATLAB on constants: what a GPenSIM model computes before it simulates.

The main simulation file and the DEF files it names are ordinary MATLAB:
variables, arithmetic, `if`/`switch`/`for` on `global_info`, helper
functions in other files.  `Interpreter` runs them as MATLAB would, with
doubles, strings, cell arrays and structs, and with `global` variables
shared between files.  GPenSIM's own functions are `hooks` supplied by the
caller (pnc.frontend.gpensim records `pnstruct` and `initialdynamics` rather
than running them).

What cannot be computed (a random number, a function with no file) becomes an
`Unknown` that carries the reason and the place; it is reported only if pnc
needs the value.  A statement that fails outright is a warning.  A condition
that cannot be decided is an error: the model would depend on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

from pnc.errors import NO_SPAN, Diagnostic, Span, error
from pnc.frontend.matlab.builtins import FUNCTIONS, MULTI, OUTPUT, RANDOM
from pnc.frontend.matlab.drawn import drawn_array, drawn_selection, drawn_step
from pnc.frontend.matlab.syntax import (
    Apply, Assign, BinOp, Brackets, CellIndex, Colon, Command, DynamicField, EndIndex, ExprStmt, Field, For,
    Function, FunctionHandle, Global, Ident, If, Jump, MFile, Node, Number, Range, String, Switch, Transpose, Try,
    UnOp, While,
)
from pnc.frontend.matlab.operations import (
    CsList, WholeIndex, binary_value, concatenate, elementwise, index_value, new_map, set_index,
)
from pnc.frontend.matlab.values import (
    Cell, Drawn, EvalError, MapValue, Num, NumArray, Struct, Text, Unknown, Value, describe, elements, numel, scalar, truth,
    unknown_of,
)

MAX_LOOP_ITERATIONS = 100_000
OPERATOR_FUNCTIONS = {"gt": ">", "ge": ">=", "lt": "<", "le": "<=", "eq": "==", "ne": "~=", "plus": "+",
                      "minus": "-", "times": ".*", "mtimes": "*", "rdivide": "./", "mrdivide": "/", "power": ".^"}
MAX_CALL_DEPTH = 64
#: expressions evaluated in one run: nested loops (each within MAX_LOOP_ITERATIONS) could
#: otherwise multiply into 10^10 steps.  A count, not a clock, so every machine gives the same answer.
MAX_STEPS = 1_000_000

Hook = Callable[["Interpreter", list, Span], Value]


class StopScript(Exception):
    """Raised by a hook to end the main simulation file (at `gpensim(...)`)."""


class _Break(Exception):
    pass


class _Continue(Exception):
    pass


class _Return(Exception):
    pass


@dataclass
class Workspace:
    variables: dict[str, Value] = field(default_factory=dict)
    global_names: set[str] = field(default_factory=set)
    file: MFile | None = None
    nargin: int = 0
    nargout: int = 0


class Interpreter:
    def __init__(self, find_file: Callable[[str], MFile | None], hooks: dict[str, Hook]):
        self.find_file = find_file
        self.hooks = hooks
        self.globals: dict[str, Value] = {}
        self.warnings: list[Diagnostic] = []
        self.depth = 0
        self.steps = 0
        self._ends: list[tuple[Value, int, int]] = []  # (indexed value, argument count, argument position)
        self.assigned_at: dict[tuple[str, ...], Span] = {}  # ("png", "set_of_As") -> the last assignment's target

    # ---- entry points
    def run_script(self, mfile: MFile, workspace: Workspace | None = None) -> Workspace:
        workspace = workspace or Workspace(file=mfile)
        try:
            self.block(mfile.script, workspace)
        except _Return:
            pass
        return workspace

    def call_function(self, function: Function, file: MFile, args: list[Value], span: Span,
                      nargout: int = 1) -> list[Value]:
        if self.depth >= MAX_CALL_DEPTH:
            raise EvalError(f"calls nest deeper than {MAX_CALL_DEPTH} (a recursion?)", span)
        workspace = Workspace(file=file, nargin=len(args), nargout=nargout)
        for name, value in zip(function.inputs, args):
            workspace.variables[name] = value
        self.depth += 1
        try:
            self.block(function.body, workspace)
        except _Return:
            pass
        finally:
            self.depth -= 1
        outputs = []
        for name in function.outputs[:max(1, nargout)]:
            if not self.has(workspace, name):
                if nargout == 0:
                    break
                raise EvalError(f"{function.name} does not set its output '{name}'", function.span)
            outputs.append(self.lookup(workspace, name))
        return outputs

    def warn(self, message: str, span: Span, hint: str | None = None) -> None:
        self.warnings.append(Diagnostic("warning", message, span, hint))

    # ---- variables
    def has(self, workspace: Workspace, name: str) -> bool:
        if name in workspace.global_names:
            return name in self.globals
        return name in workspace.variables

    def lookup(self, workspace: Workspace, name: str) -> Value:
        if name in workspace.global_names:
            return self.globals.get(name, NumArray(0, 0, ()))
        return workspace.variables[name]

    def bind(self, workspace: Workspace, name: str, value: Value) -> None:
        if name in workspace.global_names:
            self.globals[name] = value
        else:
            workspace.variables[name] = value

    # ---- statements
    def block(self, statements, workspace: Workspace) -> None:
        for statement in statements:
            self.statement(statement, workspace)

    def statement(self, node: Node, workspace: Workspace) -> None:
        handler = _STATEMENTS.get(type(node))
        if handler is None:
            raise error(f"pnc cannot run this {type(node).__name__} statement", node.span)
        handler(self, node, workspace)

    def assign(self, node: Assign, workspace: Workspace) -> None:
        nargout = len(node.targets)
        try:
            if nargout > 1:
                values = self.call_expression(node.value, workspace, nargout)
            else:
                values = [self.single(self.expression(node.value, workspace), node.value.span)]
        except EvalError as problem:
            values = [Unknown(problem.reason, problem.span)] * nargout
        for target, value in zip(node.targets, values):
            if isinstance(target, Ident) and target.name == "~":
                continue
            path = _field_path(target)
            if path:
                self.assigned_at[path] = target.span
            try:
                self.store(target, value, workspace)
            except EvalError as problem:
                self.warn(f"pnc cannot run this assignment: {problem.reason}", problem.span)

    def expression_statement(self, node: ExprStmt, workspace: Workspace) -> None:
        if isinstance(node.expr, Ident) and node.expr.name == "clear" and "clear" not in workspace.variables:
            self.clear((), workspace)   # `clear;`: the command form with nothing after it
            return
        try:
            if isinstance(node.expr, (Ident, Apply)) and self._names_function(node.expr, workspace):
                self.call_expression(node.expr, workspace, 0)
            else:
                self.expression(node.expr, workspace)
        except EvalError as problem:
            self.warn(f"pnc cannot run this statement: {problem.reason}", problem.span,
                      "what it computes is unknown to pnc; a value that depends on it is reported where it is used")

    def command(self, node: Command, workspace: Workspace) -> None:
        if node.name == "clear":
            self.clear(node.words, workspace)
            return
        try:
            self.call(node.name, list(node.words), node.span, workspace, 0)
        except EvalError as problem:
            self.warn(f"pnc cannot run this command: {problem.reason}", problem.span)

    def clear(self, words, workspace: Workspace) -> None:
        if not words or words[0] in ("all", "variables", "-all"):
            workspace.variables.clear()
        if words and words[0] in ("all", "global", "-all"):
            self.globals.clear()
            workspace.global_names.clear()
        for word in words:
            if word not in ("all", "variables", "global", "functions", "-all"):
                workspace.variables.pop(word, None)

    def global_statement(self, node: Global, workspace: Workspace) -> None:
        for name in node.names:
            workspace.global_names.add(name)
            self.globals.setdefault(name, NumArray(0, 0, ()))

    def if_statement(self, node: If, workspace: Workspace) -> None:
        for condition, body in node.clauses:
            if self.condition(condition, workspace, "if"):
                self.block(body, workspace)
                return
        if node.otherwise is not None:
            self.block(node.otherwise, workspace)

    def switch_statement(self, node: Switch, workspace: Workspace) -> None:
        subject = self.decided(node.subject, workspace, "the switch")
        for value_node, body in node.cases:
            value = self.decided(value_node, workspace, "a case")
            options = value.data if isinstance(value, Cell) else (value,)
            if any(_case_matches(subject, option) for option in options):
                self.block(body, workspace)
                return
        if node.otherwise is not None:
            self.block(node.otherwise, workspace)

    def for_statement(self, node: For, workspace: Workspace) -> None:
        iterable = self.decided(node.iterable, workspace, "the loop's range")
        items = _columns(iterable)
        if len(items) > MAX_LOOP_ITERATIONS:
            raise error(f"this loop runs {len(items)} times; pnc evaluates at most {MAX_LOOP_ITERATIONS}", node.span)
        for item in items:
            self.bind(workspace, node.var, item)
            try:
                self.block(node.body, workspace)
            except _Break:
                break
            except _Continue:
                continue

    def while_statement(self, node: While, workspace: Workspace) -> None:
        for _ in range(MAX_LOOP_ITERATIONS):
            if not self.condition(node.condition, workspace, "while"):
                return
            try:
                self.block(node.body, workspace)
            except _Break:
                return
            except _Continue:
                continue
        raise error(f"this loop runs more than {MAX_LOOP_ITERATIONS} times", node.span,
                    "pnc evaluates loops over constants only")

    def try_statement(self, node: Try, workspace: Workspace) -> None:
        try:
            self.block(node.body, workspace)
        except EvalError:
            self.block(node.handler, workspace)

    def jump(self, node: Jump, workspace: Workspace) -> None:
        raise {"break": _Break, "continue": _Continue, "return": _Return}[node.kind]()

    def condition(self, node: Node, workspace: Workspace, what: str) -> bool:
        try:
            value = self.expression(node, workspace)
            return truth(self.single(value, node.span), node.span)
        except EvalError as problem:
            raise error(f"pnc cannot decide this {what}: {problem.reason}", node.span,
                        f"the value comes from {problem.span}" if problem.span != node.span else None) from None

    def decided(self, node: Node, workspace: Workspace, what: str) -> Value:
        """A value control flow depends on: what cannot be computed is an error here."""
        try:
            value = self.single(self.expression(node, workspace), node.span)
        except EvalError as problem:
            raise error(f"pnc cannot compute {what}: {problem.reason}", node.span,
                        f"the value comes from {problem.span}" if problem.span != node.span else None) from None
        return self.known(value, what, node.span)

    def known(self, value: Value, what: str, span: Span) -> Value:
        unknown = unknown_of(value)
        if unknown is not None:
            raise error(f"pnc cannot compute {what}: {unknown.reason}", span,
                        f"the value comes from {unknown.span}" if unknown.span != span else None)
        return value

    # ---- assignment targets
    def store(self, target: Node, value: Value, workspace: Workspace) -> None:
        if isinstance(target, Ident):
            self.bind(workspace, target.name, value)
            return
        if isinstance(target, (Field, DynamicField)):
            base = self.current(target.base, workspace, Struct())
            if not isinstance(base, Struct):
                base = Struct() if numel(base) == 0 else base
            if not isinstance(base, Struct):
                raise EvalError(f"a field of {describe(base)}", target.span)
            name = target.name if isinstance(target, Field) else self.text(target.name, workspace)
            self.store(target.base, base.with_field(name, value), workspace)
            return
        if isinstance(target, (Apply, CellIndex)):
            empty = Cell(0, 0, ()) if isinstance(target, CellIndex) or isinstance(value, Cell) else NumArray(0, 0, ())
            base = self.current(target.base, workspace, empty)
            indices = self.indices(target.args, base, workspace)
            self.store(target.base, set_index(base, indices, value, isinstance(target, CellIndex), target.span),
                       workspace)
            return
        raise EvalError("this is not something a value can be assigned to", target.span)

    def current(self, node: Node, workspace: Workspace, default: Value) -> Value:
        """The present value of an assignment target's base, or `default` if it has none yet."""
        if isinstance(node, Ident):
            return self.lookup(workspace, node.name) if self.has(workspace, node.name) else default
        if isinstance(node, (Field, DynamicField)):
            base = self.current(node.base, workspace, Struct())
            name = node.name if isinstance(node, Field) else self.text(node.name, workspace)
            return base.get(name, default) if isinstance(base, Struct) else default
        return self.expression(node, workspace)

    def text(self, node: Node, workspace: Workspace) -> str:
        value = self.expression(node, workspace)
        if not isinstance(value, str):
            raise EvalError(f"a field name must be a string, not {describe(value)}", node.span)
        return value

    # ---- expressions
    def expression(self, node: Node, workspace: Workspace) -> Value:
        """The value of `node`.  Python's own numeric failures (`log(0)`, `10^400` as an int,
        `floor(inf)` as an index, an array too large for memory) become an EvalError at the
        innermost expression, so each is a located warning or error, never a traceback."""
        handler = _EXPRESSIONS.get(type(node))
        if handler is None:
            raise EvalError(f"pnc cannot evaluate {type(node).__name__}", node.span)
        self.steps += 1
        if self.steps > MAX_STEPS:
            raise error(f"the MATLAB code runs more than {MAX_STEPS:,} evaluation steps; pnc stops here",
                        node.span, "pnc evaluates what a model computes before it simulates: loops over "
                        "constants, not long computations")
        try:
            return handler(self, node, workspace)
        except (ArithmeticError, ValueError, MemoryError) as problem:
            raise EvalError(numeric_reason(problem), node.span) from None

    def single(self, value: Value, span: Span) -> Value:
        if isinstance(value, CsList):
            if len(value.values) != 1:
                raise EvalError(f"{len(value.values)} values where one is expected", span)
            return value.values[0]
        return value

    def ident(self, node: Ident, workspace: Workspace) -> Value:
        if self.has(workspace, node.name):
            return self.lookup(workspace, node.name)
        return self.call(node.name, [], node.span, workspace, 1)[0]

    def field(self, node: Field, workspace: Workspace) -> Value:
        base = self.single(self.expression(node.base, workspace), node.base.span)
        if isinstance(base, Struct) and not base.has(node.name) and _field_path(node):
            raise EvalError(f"'{'.'.join(_field_path(node))}' is not set", node.span)
        return self._field_of(base, node.name, node.span)

    def dynamic_field(self, node: DynamicField, workspace: Workspace) -> Value:
        base = self.single(self.expression(node.base, workspace), node.base.span)
        return self._field_of(base, self.text(node.name, workspace), node.span)

    @staticmethod
    def _field_of(base: Value, name: str, span: Span) -> Value:
        if isinstance(base, Unknown):
            return base
        if isinstance(base, MapValue) and name == "Count":
            return float(len(base.entries))
        if not isinstance(base, Struct):
            raise EvalError(f"'.{name}' of {describe(base)}", span)
        if not base.has(name):
            raise EvalError(f"there is no field '{name}'", span)
        return base.get(name)

    def apply(self, node: Apply, workspace: Workspace) -> Value:
        values = self.call_expression(node, workspace, 1)
        return values[0] if len(values) == 1 else CsList(tuple(values))

    def _names_function(self, node: Node, workspace: Workspace) -> bool:
        base = node.base if isinstance(node, Apply) else node
        return isinstance(base, Ident) and not self.has(workspace, base.name)

    def call_expression(self, node: Node, workspace: Workspace, nargout: int) -> list[Value]:
        """`f(args)` as a call when `f` is no variable, else an index; returns the values."""
        if isinstance(node, Apply) and _is_containers_map(node.base, self, workspace):
            return [new_map(self.arguments(node.args, workspace), node.span)]
        if isinstance(node, Apply) and self._names_function(node, workspace):
            args = self.arguments(node.args, workspace)
            return self.call(node.base.name, args, node.span, workspace, nargout)
        if isinstance(node, Ident) and not self.has(workspace, node.name):
            return self.call(node.name, [], node.span, workspace, nargout)
        if isinstance(node, Apply):
            base = self.single(self.expression(node.base, workspace), node.base.span)
            if isinstance(base, Unknown):
                return [base]
            indices = self.indices(node.args, base, workspace, drawn=True)
            if any(isinstance(i, Drawn) for i in indices):  # C(randperm(n)): C shuffled when the run starts
                selected = drawn_selection(base, indices, node.span)
                return [selected if selected is not None else next(i for i in indices if isinstance(i, Drawn))]
            return [index_value(base, indices, False, node.span)]
        return [self.single(self.expression(node, workspace), node.span)]

    def arguments(self, nodes, workspace: Workspace) -> list[Value]:
        values: list[Value] = []
        for node in nodes:
            value = self.expression(node, workspace)
            values.extend(value.values if isinstance(value, CsList) else [value])
        return values

    def call(self, name: str, args: list[Value], span: Span, workspace: Workspace, nargout: int) -> list[Value]:
        if name in self.hooks:  # a hook returns one value, or a list of them (several outputs)
            value = self.hooks[name](self, args, span)
            return value if isinstance(value, list) else [value]
        local = workspace.file.function(name) if workspace.file else None
        if local is not None:
            return self.call_function(local, workspace.file, args, span, nargout)
        if name in RANDOM and unknown_of(*args) is None and (drawn := drawn_array(name, args, span)) is not None:
            return [drawn]
        if name in ("sort", "fliplr", "flipud", "flip") and args and isinstance(args[0], Drawn) and nargout <= 1:
            stepped = drawn_step(name, args, span)
            return [stepped if stepped is not None else args[0]]
        if name in RANDOM:
            raise EvalError(f"'{name}' draws a random number before the run; pnc draws only while the model "
                            "runs (in processors and firing times)", span)
        if name == "nargin":
            return [float(workspace.nargin)]
        if name == "nargout":
            return [float(workspace.nargout)]
        if name in OPERATOR_FUNCTIONS and len(args) == 2:  # gt(a, b) is a > b
            unknown = unknown_of(*args)
            return [unknown if unknown is not None else binary_value(OPERATOR_FUNCTIONS[name], args[0], args[1], span)]
        if name in ("not", "and", "or", "xor") and args:
            unknown = unknown_of(*args)
            if unknown is not None:
                return [unknown]
            truths = [truth(a, span) for a in args]
            return [{"not": lambda t: not t[0], "and": all, "or": any,
                     "xor": lambda t: t[0] != t[1]}[name](truths)]
        if name in FUNCTIONS:
            unknown = unknown_of(*args)
            if unknown is not None:
                return [unknown] * max(1, nargout)
            if name == "size" and nargout > 1 and len(args) == 1:  # [rows, cols] = size(x)
                shape = FUNCTIONS["size"](args, span)
                return [shape.data[0], shape.data[1]] + [1.0] * (nargout - 2)
            if name in MULTI and nargout > 1:
                return MULTI[name](args, span)[:nargout]
            return [FUNCTIONS[name](args, span)]
        mfile = self.find_file(name)
        if mfile is not None:
            if mfile.is_function_file:
                return self.call_function(mfile.functions[0], mfile, args, span, nargout)
            if self.depth >= MAX_CALL_DEPTH:
                raise EvalError(f"scripts run each other deeper than {MAX_CALL_DEPTH} (a recursion?)", span)
            self.depth += 1
            try:
                self.run_script(mfile, workspace)
            finally:
                self.depth -= 1
            return [NumArray(0, 0, ())]
        if name in OUTPUT:
            return [NumArray(0, 0, ())]
        raise EvalError(f"'{name}' is neither a MATLAB function pnc knows nor a file {name}.m in the model's "
                        "folders", span)

    def cell_index(self, node: CellIndex, workspace: Workspace) -> Value:
        base = self.single(self.expression(node.base, workspace), node.base.span)
        if isinstance(base, Unknown):
            return base
        return index_value(base, self.indices(node.args, base, workspace), True, node.span)

    def indices(self, nodes, base: Value, workspace: Workspace, drawn: bool = False) -> list:
        """The values of the subscripts; `drawn`: a Drawn one is kept (`C(randperm(n))`, where the caller
        knows what to do with it), else it is what it was before pnc knew such draws: a random number
        pnc cannot compute here."""
        result = []
        for position, node in enumerate(nodes):
            if isinstance(node, Colon):
                result.append(WholeIndex())
                continue
            self._ends.append((base, len(nodes), position))
            try:
                value = self.single(self.expression(node, workspace), node.span)
                if isinstance(value, Drawn) and not drawn:
                    raise EvalError(value.reason, value.span)
                result.append(value if isinstance(value, Drawn) else self.known(value, "an index", node.span))
            finally:
                self._ends.pop()
        return result

    def end_index(self, node: EndIndex, workspace: Workspace) -> Value:
        if not self._ends:
            raise EvalError("'end' outside an index", node.span)
        base, count, position = self._ends[-1]
        if count == 1:
            return float(numel(base))
        shape = (base.rows, base.cols) if isinstance(base, (NumArray, Cell)) else (1, numel(base))
        return float(shape[position] if position < 2 else 1)

    def brackets(self, node: Brackets, workspace: Workspace) -> Value:
        rows = [[v for item in row for v in _spread(self.element(item, workspace))] for row in node.rows]
        if node.kind == "{":
            return self.cell_literal(rows, node)
        return concatenate(rows, node.span)

    def element(self, node: Node, workspace: Workspace) -> Value:
        """One item of [...] or {...}: a value that cannot be computed stays that one item's problem."""
        try:
            return self.expression(node, workspace)
        except EvalError as problem:
            return Unknown(problem.reason, problem.span)

    def cell_literal(self, rows: list[list[Value]], node: Brackets) -> Value:
        if not rows:
            return Cell(0, 0, ())
        widths = {len(r) for r in rows}
        if len(widths) == 1:
            width = widths.pop()
            return Cell(len(rows), width, tuple(v for r in rows for v in r))
        span, kind = node.row_breaks[0] if node.row_breaks else (node.span, ";")
        if kind == "newline":
            self.warn("not valid MATLAB: missing '...' continuation (a line break inside {...} starts a new "
                      "row); pnc reads the cell as one list, as GPenSIM users mean it", span,
                      "end the line with '...'")
        else:
            self.warn("';' inside {...} starts a new row in MATLAB; pnc reads the cell as one list", span)
        return Cell.row(v for r in rows for v in r)

    def number(self, node: Number, workspace: Workspace) -> Value:
        return Num(node.value, node.span)

    def string(self, node: String, workspace: Workspace) -> Value:
        return Text(node.value, node.span)

    def range_expression(self, node: Range, workspace: Workspace) -> Value:
        start = self.scalar(node.start, workspace)
        step = self.scalar(node.step, workspace) if node.step is not None else 1.0
        stop = self.scalar(node.stop, workspace)
        if step == 0 or (stop - start) / step < 0:
            return NumArray(1, 0, ())
        count = int(math.floor((stop - start) / step + 1e-10)) + 1
        if count > MAX_LOOP_ITERATIONS:
            raise EvalError(f"the range has {count} elements", node.span)
        return NumArray.row(start + i * step for i in range(count))

    def scalar(self, node: Node, workspace: Workspace) -> float:
        value = self.single(self.expression(node, workspace), node.span)
        if isinstance(value, NumArray) and value.data:
            value = value.data[0]  # MATLAB: `1:size(x)` counts to the first element
        return scalar(value, "a range end", node.span)

    def unary(self, node: UnOp, workspace: Workspace) -> Value:
        value = self.single(self.expression(node.operand, workspace), node.operand.span)
        if isinstance(value, Unknown):
            return value
        if node.op == "~":
            return elementwise(lambda x: float(x == 0), value, node.span, logical=True)
        if node.op == "-":
            return elementwise(lambda x: -x, value, node.span)
        return value

    def transpose(self, node: Transpose, workspace: Workspace) -> Value:
        value = self.single(self.expression(node.operand, workspace), node.operand.span)
        if isinstance(value, (NumArray, Cell)):
            data = tuple(value.data[r * value.cols + c] for c in range(value.cols) for r in range(value.rows))
            return type(value)(value.cols, value.rows, data)
        return value

    def binary(self, node: BinOp, workspace: Workspace) -> Value:
        if node.op in ("&&", "||"):
            left = truth(self.single(self.expression(node.left, workspace), node.left.span), node.left.span)
            if left == (node.op == "||"):
                return left
            return truth(self.single(self.expression(node.right, workspace), node.right.span), node.right.span)
        left = self.single(self.expression(node.left, workspace), node.left.span)
        right = self.single(self.expression(node.right, workspace), node.right.span)
        unknown = unknown_of(left, right)
        if unknown is not None:
            return unknown
        return binary_value(node.op, left, right, node.span)

    def function_handle(self, node: FunctionHandle, workspace: Workspace) -> Value:
        return Unknown("pnc does not evaluate function handles", node.span)


def _is_containers_map(node: Node, interpreter: "Interpreter", workspace: Workspace) -> bool:
    return isinstance(node, Field) and node.name == "Map" and isinstance(node.base, Ident) and \
        node.base.name == "containers" and not interpreter.has(workspace, "containers")


def _field_path(node: Node) -> tuple[str, ...]:
    """`png.set_of_As` -> ("png", "set_of_As"); () for anything but a plain dotted name."""
    if isinstance(node, Ident):
        return (node.name,)
    if isinstance(node, Field):
        base = _field_path(node.base)
        return base + (node.name,) if base else ()
    return ()


def _spread(value: Value) -> list[Value]:
    return list(value.values) if isinstance(value, CsList) else [value]


def _columns(value: Value) -> list[Value]:
    """What `for x = value` iterates over: the columns (elements of a row)."""
    if isinstance(value, NumArray):
        if value.rows <= 1:
            return list(value.data)
        return [NumArray(value.rows, 1, tuple(value.data[r * value.cols + c] for r in range(value.rows)))
                for c in range(value.cols)]
    if isinstance(value, Cell):
        return [Cell(1, 1, (v,)) for v in elements(value)] if value.rows <= 1 else \
            [Cell(value.rows, 1, tuple(value.data[r * value.cols + c] for r in range(value.rows)))
             for c in range(value.cols)]
    if isinstance(value, str):
        return list(value)
    return [value]


def _case_matches(subject: Value, option: Value) -> bool:
    if isinstance(subject, str) or isinstance(option, str):
        return isinstance(subject, str) and isinstance(option, str) and subject == option
    try:
        return scalar(subject, "", NO_SPAN) == scalar(option, "", NO_SPAN)
    except EvalError:
        return False


_STATEMENTS = {
    Assign: Interpreter.assign, ExprStmt: Interpreter.expression_statement, Command: Interpreter.command,
    Global: Interpreter.global_statement, If: Interpreter.if_statement, Switch: Interpreter.switch_statement,
    For: Interpreter.for_statement, While: Interpreter.while_statement, Try: Interpreter.try_statement,
    Jump: Interpreter.jump,
}

_EXPRESSIONS = {
    Number: Interpreter.number, String: Interpreter.string, Ident: Interpreter.ident, Field: Interpreter.field,
    DynamicField: Interpreter.dynamic_field, Apply: Interpreter.apply, CellIndex: Interpreter.cell_index,
    Brackets: Interpreter.brackets, BinOp: Interpreter.binary, UnOp: Interpreter.unary,
    Transpose: Interpreter.transpose, Range: Interpreter.range_expression, EndIndex: Interpreter.end_index,
    FunctionHandle: Interpreter.function_handle,
}


def numeric_reason(problem: BaseException) -> str:
    """Why Python refused a MATLAB computation, in MATLAB's terms."""
    text = str(problem)
    if isinstance(problem, MemoryError):
        return "the value does not fit in memory"
    if isinstance(problem, OverflowError) or "infinity" in text:
        return "a value is infinite or too large (MATLAB's Inf), where pnc needs a finite number"
    if "NaN" in text or "nan" in text:
        return "a value is NaN, where pnc needs a number"
    if "math domain error" in text:
        return "the result is complex or undefined (sqrt of a negative number, log of 0); pnc computes real numbers"
    return f"pnc cannot compute this ({type(problem).__name__}: {text[:80]})"

