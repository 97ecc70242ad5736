"""Runs a transition's processor files symbolically: MATLAB -> pnc logic.

A GPenSIM pre-processor is a function of the run-time state (`global_info`,
the marking, the clock) that answers `fire` and may change `global_info`.
For one transition, `transition.name` is a constant, so most of the code
(`if strcmp(transition.name, 'tX')`, `switch transition.name`) folds away;
what is left depends on run-time values.  The executor follows every path
through it (a condition on a run-time value forks), and a path ends in a
`Leaf`: the values `fire` took, the assignments made, the resources asked
for.  `pnc.frontend.gpensim.processors` turns the tree into a guard and
`on start` / `on complete` blocks.

A run-time value (`Sym`) carries its pnc expression three times over, for the
three moments pnc evaluates logic at:
- `g`: in the guard (the state GPenSIM's pre-processor saw);
- `s`: on entry to `on start` (the start has taken the input tokens, so
  `ntokens('p')` is `tokens(p) + w` for an input place) or `on complete`;
- `q`: at this point of the actions (after the assignments made so far).
Anything outside the translated subset raises `Untranslatable`, located.
"""

from __future__ import annotations

import copy
import dataclasses
from pathlib import PurePath

from pnc.errors import Span
from pnc.frontend.gpensim.functions import (
    CALLS, COLOUR_FUNCTIONS, FUNCTION_OPERATORS, OUTPUT_FUNCTIONS, RESOURCE_FUNCTIONS, SECOND_OUTPUTS,
)
from pnc.frontend.gpensim.paths import (
    TEXT, ArrayText, ArrayView, ColourItem, ColourList, Const, Context, Fork, Leaf, LeftOut, Marker, NumberText,
    Omission, Path, Processor, Sym, SymRange, TokenColours, TransitionArg, Untranslatable, Variable, array_length,
    enum_member, identifier, numeric_type,
)
from pnc.frontend.matlab.builtins import FUNCTIONS, RANDOM
from pnc.frontend.matlab.operations import WholeIndex, binary_value, index_value
from pnc.frontend.matlab.syntax import (
    Apply, Assign, BinOp, Brackets, CellIndex, Command, EndIndex, ExprStmt, Field, For, Global, Ident, If, Jump,
    Node, Number, Range, String, Switch, Transpose, Try, UnOp, While, walk,
)
from pnc.frontend.matlab.values import (Cell, Drawn, EvalError, NumArray, Struct, Unknown, Value, describe, is_whole,
                                        numel, scalar, truth)
from pnc.frontend.gpensim.numbers import number_expr
from pnc.model.visit import walk as walk_expr
from pnc.model import BOOL, INT, Assign as PncAssign, Binary, Call, Conditional, Element, Expr, \
    Fail as PncFail, Literal, Name, Unary

MAX_LEAVES = 512
#: the random functions pnc translates, into its draws of the same names (pnc.model.draws)
DRAWN = frozenset({"rand", "randi", "randn", "unifrnd", "normrnd", "exprnd"})
COMPARISONS = {"==": "==", "~=": "!=", "!=": "!=", "<": "<", "<=": "<=", ">": ">", ">=": ">="}


#: helper functions a processor may have open at once: the translation runs each call (no
#: recursion: a processor that calls itself is found by bench/fuzz.py, not by a GPenSIM model)
MAX_HELPER_DEPTH = 16


class Executor:
    def __init__(self, context: Context, processors: list[Processor]):
        self.c, self.processors = context, processors
        self.leaves = 0
        self.ends: list = []   # (indexed value, argument count) while an index's arguments are evaluated
        self.phase = processors[0].kind if processors else "pre"
        self.current = processors[0] if processors else None

    # ---- the tree
    def run(self):
        frames = []
        for processor in reversed(self.processors):
            frames.append(("exit", processor))
            frames.append(("block", processor.function.body, 0))
            frames.append(("enter", processor))
        return self.resume(tuple(frames), Path())

    def resume(self, frames: tuple, path: Path):
        while frames:
            frame, frames = frames[-1], frames[:-1]
            kind = frame[0]
            if kind == "enter":
                self.enter(frame[1], path)
            elif kind == "exit":
                self.exit(frame[1], path)
            elif kind == "block":
                _, statements, index = frame
                if index >= len(statements):
                    continue
                frames = frames + (("block", statements, index + 1),)
                fork = self.statement(statements[index], frames, path)
                if fork is not None:
                    return fork
            elif kind == "for":
                _, var, items, index, body = frame
                if index < len(items):
                    path.locals[var] = items[index]
                    frames = frames + (("for", var, items, index + 1, body), ("block", body, 0))
            elif kind == "return_to":
                self.return_to(frame, path)
        self.leaves += 1
        if self.leaves > MAX_LEAVES:
            raise Untranslatable(f"more than {MAX_LEAVES} paths through the processors",
                                 self.processors[0].function.span)
        return Leaf(path)

    def fork(self, condition: Sym, then_frames: tuple, else_frames: tuple, path: Path, span: Span):
        for copy_ in list(path.pending_copies):   # the branches share the effects so far: make them now
            self.make_copy(copy_, path)
        other = copy.deepcopy(path)
        path.facts.append((condition, True))
        other.facts.append((condition, False))
        before = len(path.effects)
        return Fork(condition, self.resume(then_frames, path), self.resume(else_frames, other), span, before)

    def enter(self, processor: Processor, path: Path) -> None:
        function = processor.function
        self.current = processor
        path.locals = {}
        if function.inputs:
            path.locals[function.inputs[0]] = TransitionArg(self.c.transition)

    def exit(self, processor: Processor, path: Path) -> None:
        function = processor.function
        if processor.kind == "pre":
            name = function.outputs[0] if function.outputs else "fire"
            value = path.locals.get(name)
            if value is None:
                value = Const(False)  # MATLAB stops with "fire undefined"; GPenSIM cannot start it either
            path.fires.append((value, function.span))

    # ---- helper functions: a call that is a whole statement runs the callee's body in place
    def helper_call(self, node: Node, frames: tuple, path: Path):
        """`[fire, transition] = pre_tX(transition)`, `x = f(a)`, `f(a);` with f in a file of the model (or
        a local function): the frames that run f's body and bind its outputs; None if f is no helper."""
        targets = node.targets if isinstance(node, Assign) else ()
        call = node.value if isinstance(node, Assign) else node.expr
        base = call.base if isinstance(call, Apply) else call
        if not isinstance(base, Ident) or base.name in path.locals or base.name in CALLS or \
                base.name in FUNCTIONS or self.c.find_function is None:
            return None
        found = self.c.find_function(base.name)
        if found is None:
            return None
        function, _ = found
        try:  # what goes wrong before the callee runs costs only this call statement
            if len(targets) > max(1, len(function.outputs)):
                raise Untranslatable(f"'{base.name}' has {len(function.outputs)} outputs", node.span)
            if sum(1 for f in frames if f[0] == "return_to") >= MAX_HELPER_DEPTH:
                raise Untranslatable(f"helper functions call each other deeper than {MAX_HELPER_DEPTH} levels "
                                     "(a recursion?)", node.span)
            args = [self.eval(a, path) for a in call.args] if isinstance(call, Apply) else []
        except Untranslatable as problem:
            self.leave_out(node, problem, path)
            return self.resume(frames, path)
        callee = {name: value for name, value in zip(function.inputs, args)}
        frame = ("return_to", targets, copy.deepcopy(path.locals), function)
        path.locals = callee
        return self.resume(frames + (frame, ("block", function.body, 0)), path)

    def return_to(self, frame, path: Path) -> None:
        _, targets, caller, function = frame
        outputs = [path.locals.get(name) for name in function.outputs]
        path.locals = copy.deepcopy(caller)
        for target, value in zip(targets, outputs):
            if value is None:
                raise Untranslatable(f"'{function.name}' does not set its output", function.span)
            self.store(target, value, target.span, path)

    # ---- statements
    def statement(self, node: Node, frames: tuple, path: Path):
        if isinstance(node, (Assign, ExprStmt)):
            inlined = self.helper_call(node, frames, path)
            if inlined is not None:
                return inlined
        try:  # a statement outside the subset costs only itself (leave_out says what that changes)
            if _is_error_call(node, path):
                return self.stop_with_error(node, path)
            if isinstance(node, Assign):
                self.assign(node, path)
                return None
            if isinstance(node, ExprStmt):
                self.expression_statement(node, path)
                return None
            plan = self.plan(node, frames, path)
        except Untranslatable as problem:
            self.leave_out(node, problem, path)
            return None
        if plan is None:
            return self.other_statement(node, frames, path)
        if plan[0] == "resume":
            return self.resume(plan[1], path)
        _, condition, then_frames, else_frames, span = plan
        return self.fork(condition, then_frames, else_frames, path, span)

    def plan(self, node: Node, frames: tuple, path: Path):
        """Where a compound statement goes, decided before anything after it runs (so that what
        goes wrong in it is told from what goes wrong later): ("resume", frames), ("fork",
        condition, then frames, else frames, span), or None for a simple statement."""
        if isinstance(node, If):
            return self.if_plan(node, frames, path)
        if isinstance(node, Switch):
            return self.switch_plan(node, frames, path)
        if isinstance(node, For):
            items = self.constant(self.eval(node.iterable, path), node.iterable.span, "the loop's range")
            return ("resume", frames + (("for", node.var, _iterate(items), 0, node.body),))
        if isinstance(node, While):
            condition = self.truth(self.eval(node.condition, path), node.condition.span)
            if not (isinstance(condition, Const) and not condition.value):
                raise Untranslatable("a while loop on a run-time value", node.span)
            return ("resume", frames)
        if isinstance(node, Try):
            raise Untranslatable("try/catch", node.span)
        if isinstance(node, Command) and node.name not in OUTPUT_FUNCTIONS and node.name not in ("clc", "format", "hold"):
            raise Untranslatable(f"the command '{node.name}'", node.span)
        return None

    def leave_out(self, node: Node, problem: Untranslatable, path: Path) -> None:
        """A statement outside the subset: the path goes on without it, and the statement is named
        with what that changes in the run.  What it would have set is no longer known: `fire`
        becomes true (the guard is dropped, never made stricter than GPenSIM's), a local variable
        a `LeftOut` (what uses it is left out in turn)."""
        effects, names = [], []
        for target in _targets(node):
            effects.append(self.forget(target, node.span, path))
            if isinstance(path.locals.get(getattr(target, "name", "")), LeftOut):
                names.append(target.name)
        for call in _called(node):
            effect = _CALL_EFFECTS.get(call)
            if effect:
                effects.append(effect)
        locals_only = tuple(names) if names and len(names) == len(effects) else None
        if not effects:
            effects.append("nothing the run depends on is lost")
        reason = problem.reason
        if (problem.span.line, problem.span.column) != (node.span.line, node.span.column):
            reason += f" (at {problem.span.line}:{problem.span.column})"
        key = (self.c.transition, node.span.file, node.span.line, node.span.column)
        self.c.omitted.setdefault(key, Omission(self.c.transition, node.span, reason,
                                                "; ".join(dict.fromkeys(effects)), locals_only))

    def forget(self, target: Node, span: Span, path: Path) -> str:
        """What leaving out an assignment to `target` changes."""
        if isinstance(target, Ident):
            outputs = self.current.function.outputs if self.current is not None else ()
            if self.phase == "pre" and target.name in {"fire", *outputs[:1]}:
                path.locals[target.name] = Const(True)
                return "guard dropped: the transition may fire when GPenSIM would not"
            path.locals[target.name] = LeftOut(target.name, span)
            return f"'{target.name}' is not known after it, and what uses it is left out too"
        if _array_target(target, path, self.c.arrays):
            return f"global_info.{target.base.name} keeps its elements here, where GPenSIM changes it"
        if isinstance(target, Field) and isinstance(target.base, Ident):
            base = path.locals.get(target.base.name)
            if isinstance(base, Marker) and base.kind == "global_info":
                return f"global_info.{target.name} keeps its value here, where GPenSIM changes it"
            if isinstance(base, TransitionArg):
                return _FIELD_EFFECTS.get(target.name, f"transition.{target.name} is not set")
            path.locals[target.base.name] = LeftOut(target.base.name, span)
            return f"'{target.base.name}' is not known after it, and what uses it is left out too"
        return "an assignment is lost"

    def stop_with_error(self, node: ExprStmt, path: Path):
        """`error('...')`: GPenSIM stops the simulation there.  pnc's `fail "..."` stops the run as
        the firing starts (a pre-processor: the path fires, so that its `on start` runs) or completes
        (a post-processor); nothing after it runs."""
        args = [self.eval(a, path) for a in node.expr.args] if isinstance(node.expr, Apply) else []
        message = args[0].value if args and isinstance(args[0], Const) and isinstance(args[0].value, str) else "error"
        path.effects.append(PncFail(message, span=node.span))
        path.first_effect = path.first_effect or node.span
        path.stopped = True
        if self.phase == "pre":
            path.fires.append((Const(True), node.span))
        return self.resume((), path)

    def other_statement(self, node: Node, frames: tuple, path: Path):
        if isinstance(node, Global):
            for name in node.names:
                path.locals[name] = Marker({"global_info": "global_info", "PN": "PN"}.get(name, "global"))
        elif isinstance(node, Jump):
            if node.kind == "return":
                return self.resume(_after_return(frames), path)
            return self.resume(_after_jump(frames, node), path)
        elif isinstance(node, Command):
            self.c.dropped.append((node.name, node.span))
        else:
            raise Untranslatable(f"a {type(node).__name__} statement", node.span)
        return None

    def if_plan(self, node: If, frames: tuple, path: Path):
        (condition_node, body), rest = node.clauses[0], node.clauses[1:]
        condition = path.known(self.truth(self.eval(condition_node, path), condition_node.span))
        otherwise: tuple = ()
        if rest:
            otherwise = (If(node.span, rest, node.otherwise),)
        elif node.otherwise is not None:
            otherwise = node.otherwise
        then_frames = frames + (("block", body, 0),)
        else_frames = frames + (("block", otherwise, 0),)
        if isinstance(condition, Const):
            return ("resume", then_frames if condition.value else else_frames)
        return ("fork", condition, then_frames, else_frames, condition_node.span)

    def switch_plan(self, node: Switch, frames: tuple, path: Path):
        subject = self.eval(node.subject, path)
        for index, (value_node, body) in enumerate(node.cases):
            value = self.constant(self.eval(value_node, path), value_node.span, "a case value")
            options = value.data if isinstance(value, Cell) else (value,)
            matches = [self.equals(subject, Const(option), value_node.span) for option in options]
            match = self.any_of(matches, value_node.span)
            rest = Switch(node.span, node.subject, node.cases[index + 1:], node.otherwise)
            if isinstance(match, Const):
                if match.value:
                    return ("resume", frames + (("block", body, 0),))
                continue
            return ("fork", match, frames + (("block", body, 0),), frames + (("block", (rest,), 0),), value_node.span)
        return ("resume", frames + (("block", node.otherwise or (), 0),))

    def assign(self, node: Assign, path: Path) -> None:
        if len(node.targets) == 2 and self.second_output(node.value, path) is not None:
            first, second = self.eval(node.value, path), self.second_output(node.value, path)
            for target, value in zip(node.targets, (first, second)):
                self.store(target, value, node.span, path)
            return
        if len(node.targets) != 1:
            raise Untranslatable("an assignment to several outputs of a function pnc does not know", node.span)
        self.store(node.targets[0], self.eval(node.value, path), node.span, path)

    def second_output(self, call: Node, path: Path):
        """`[ids, n] = tokenArrivedEarly('p', 2)`: the second output of a function that has one pnc
        translates (SECOND_OUTPUTS), else None."""
        if not (isinstance(call, Apply) and isinstance(call.base, Ident) and call.base.name in SECOND_OUTPUTS
                and call.base.name not in path.locals):
            return None
        args = [self.eval(a, path) for a in call.args]
        return SECOND_OUTPUTS[call.base.name](self, args, call.span, path)

    def store(self, target: Node, value, span: Span, path: Path) -> None:
        if isinstance(target, Ident) and isinstance(value, (ColourItem, NumberText, ColourList, TokenColours)) and \
                self.phase == "pre" and self.current is not None and \
                target.name == (self.current.function.outputs[0] if self.current.function.outputs else "fire"):
            self.truth(value, span)   # a colour is no answer to "fire?": named, the guard dropped
        if isinstance(target, Ident):
            if target.name != "~":
                path.locals[target.name] = value
            return
        if _array_target(target, path, self.c.arrays):
            self.delete_from_array(target, value, span, path)
            return
        if isinstance(target, Field) and isinstance(target.base, Ident):
            base = path.locals.get(target.base.name)
            if isinstance(base, Marker) and base.kind == "global_info":
                self.assign_global(target.name, value, span, path)
                return
            if isinstance(base, TransitionArg):
                self.assign_transition_field(base, target.name, value, span, path)
                return
            if base is None or isinstance(base, Const) and isinstance(base.value, Struct):
                struct = base.value if isinstance(base, Const) else Struct()
                path.locals[target.base.name] = Const(struct.with_field(target.name, self.constant(
                    value, span, "a field of a local struct")))
                return
        raise Untranslatable("this assignment (pnc translates assignments to local variables, global_info "
                             "fields and the transition's fields)", target.span)

    def assign_global(self, name: str, value, span: Span, path: Path) -> None:
        if name in self.c.arrays:
            self.assign_array(name, value, span, path)
            return
        variable = self.c.variables[name]
        sym = self.as_type(value, variable, span)
        if variable.type == "int":  # a local that read the old value keeps it (`i = n + 1; n = n + 1; C(i)`)
            self.keep_reads(variable.name, path, span)
        path.effects.append(PncAssign(variable.name, sym.q, span=span))
        path.first_effect = path.first_effect or span
        path.assigned[name] = Sym(variable.type, sym.g, sym.s, Name(variable.name, span=span))

    def assign_transition_field(self, arg: TransitionArg, name: str, value, span: Span, path: Path) -> None:
        if name in ("new_color", "override", "selected_tokens"):
            arg.fields[name] = value
            self.c.painted = self.c.painted or name == "new_color"
            if name == "new_color" and isinstance(value, TokenColours):
                path.colours.append(span)
                path.paint, path.copy = None, value.var   # the colours of the token a selection found
                path.values = None
            elif name == "new_color" and isinstance(value, (ColourList, ColourItem, NumberText, ArrayText)):
                items = value.items if isinstance(value, ColourList) else (value,)
                path.colours.append(span)
                path.paint = tuple(str(i.value) for i in items if isinstance(i, Const))
                path.values = self.valued(self.ordered(items, span), span)
                path.copy = None
            elif name == "new_color":
                path.colours.append(span)
                path.paint = _colour_names(self.constant(value, span, "transition.new_color"), span)
                path.values = self.valued(self.ordered(tuple(Const(c) for c in path.paint), span), span) \
                    if self.c.slot_types else None
                path.copy = None
            elif name == "override":
                path.override = bool(self.truth(value, span).value) if isinstance(value, Const) else None
                if path.override is None:
                    raise Untranslatable("transition.override from a run-time value", span)
            else:
                path.handed = span
            return
        # GPenSIM reads back only the fields above; the others change nothing after the processor
        arg.fields[name] = value
        self.c.dropped.append((f"transition.{name} is left out: " + (
            "pnc keeps no firing costs" if name == "additional_cost" else
            "GPenSIM never reads it back, so it changes nothing"), span))

    def ordered(self, items: tuple, span: Span) -> tuple:
        """new_color's colours as the output token holds them: in the order given when the transition's
        own pre-processor (tX_pre) is its only one; else GPenSIM unites them with the others' (MATLAB's
        union: sorted, each once), which pnc can do only for colours known when the model is read."""
        own = len(self.processors) == 1 and PurePath(self.processors[0].file).name == f"{self.c.transition}_pre.m"
        if own or len(items) <= 1:
            return items
        if all(isinstance(i, Const) for i in items):
            return tuple(Const(t) for t in sorted({str(i.value) for i in items}))
        raise Untranslatable("new_color's colours from run-time values in a MOD_/COMMON_PRE file, or beside "
                             "another pre-processor: GPenSIM sorts them (MATLAB's union), and pnc keeps the "
                             "positions of such colours only as tX_pre gives them", span)

    def valued(self, items: tuple, span: Span) -> tuple:
        """(item, the pnc value its position holds, None: not held) for each of new_color's colours."""
        return tuple((item, self.slot_value(item, k, span)) for k, item in enumerate(items, 1))

    def expression_statement(self, node: ExprStmt, path: Path) -> None:
        expr = node.expr
        if isinstance(expr, (Apply, Ident)):
            name = (expr.base if isinstance(expr, Apply) else expr)
            if isinstance(name, Ident) and name.name in OUTPUT_FUNCTIONS and name.name not in path.locals:
                self.c.dropped.append((name.name, node.span))
                return
        self.eval(expr, path)

    # ---- expressions
    def eval(self, node: Node, path: Path):
        if isinstance(node, Number):
            return Const(node.value)
        if isinstance(node, String):
            return Const(node.value)
        if isinstance(node, Ident):
            if node.name in path.locals:
                value = path.locals[node.name]
                if isinstance(value, LeftOut):
                    self.c.read_left_out.add((self.c.transition, value.span.file, value.span.line, value.span.column))
                    raise Untranslatable(f"it uses '{node.name}', set by a statement pnc left out (line "
                                         f"{value.span.line})", node.span)
                self.used_copies(value, path)
                return value
            return self.call(node.name, [], node.span, path)
        if isinstance(node, Field):
            return self.field(node, path)
        if isinstance(node, Apply):
            if isinstance(node.base, Ident) and node.base.name not in path.locals:
                args = [self.eval(a, path) for a in node.args]
                return self.call(node.base.name, args, node.span, path)
            base = self.eval(node.base, path)
            self.ends.append((base, len(node.args)))
            try:
                args = [self.eval(a, path) for a in node.args]
            finally:
                self.ends.pop()
            return self.index(base, args, node.span)
        if isinstance(node, Range):
            if node.step is None and self.ends and isinstance(self.ends[-1][0], ArrayView):
                return SymRange(self.eval(node.start, path), self.eval(node.stop, path))
            parts = [self.constant(self.eval(p, path), p.span, "a range end")
                     for p in (node.start, node.step or Number(node.span, 1.0, "1"), node.stop)]
            start, step, stop = (float(scalar(p, "a range end", node.span)) for p in parts)
            count = int((stop - start) / step + 1e-10) + 1 if step and (stop - start) / step >= 0 else 0
            return Const(NumArray.row(start + i * step for i in range(count)))
        if isinstance(node, EndIndex):
            if self.ends and isinstance(self.ends[-1][0], ArrayView):
                return ArrayEnd(self.ends[-1][0])
            if not self.ends or not isinstance(self.ends[-1][0], Const):
                raise Untranslatable("'end' in an index of a run-time value", node.span)
            base, count = self.ends[-1]
            return Const(float(numel(base.value)) if count == 1 else float(len(base.value)))
        if isinstance(node, BinOp):
            return self.binary(node, path)
        if isinstance(node, UnOp):
            return self.unary(node.op, self.eval(node.operand, path), node.span)
        if isinstance(node, Transpose):
            return self.eval(node.operand, path)
        if isinstance(node, Brackets):
            return self.brackets(node, path)
        if isinstance(node, CellIndex):
            colours = self.eval(node.base, path)
            if isinstance(colours, TokenColours):
                return self.colour_item(colours, [self.eval(a, path) for a in node.args], node.span)
            base = self.constant(colours, node.span, "a cell array")
            args = [self.constant(self.eval(a, path), a.span, "an index") for a in node.args]
            return Const(_index_value(base, args, node.span, braces=True))
        raise Untranslatable(f"the expression {type(node).__name__}", node.span)

    def field(self, node: Field, path: Path):
        base = self.eval(node.base, path)
        if isinstance(base, TransitionArg):
            if node.name == "name":
                return Const(base.name)
            if node.name in base.fields:
                return base.fields[node.name]
            if node.name in ("new_color", "selected_tokens"):
                return Const(Cell(0, 0, ()))
            if node.name == "override":
                return Const(0.0)
            raise Untranslatable(f"transition.{node.name}", node.span)
        if isinstance(base, Marker):
            if base.kind == "global_info":
                return self.global_field(node.name, node.span, path)
            raise Untranslatable("GPenSIM's internal state PN (use ntokens, current_time, timesfired)", node.span)
        if isinstance(base, Const) and isinstance(base.value, Struct):
            if not base.value.has(node.name):
                raise Untranslatable(f"there is no field '{node.name}'", node.span)
            return Const(base.value.get(node.name))
        if isinstance(base, Const) and isinstance(base.value, tuple) and base.value[0] == "place":
            if node.name == "tokens":
                return CALLS["ntokens"](self, [Const(base.value[1])], node.span, path)
            raise Untranslatable(f"get_place(...).{node.name} (pnc reads .tokens)", node.span)
        if isinstance(base, Const) and isinstance(base.value, tuple) and base.value[0] == "transition":
            return self.transition_record(base.value[1], node.name, node.span)
        raise Untranslatable(f"'.{node.name}' of a run-time value", node.span)

    def global_field(self, name: str, span: Span, path: Path):
        if name in path.assigned:
            return path.assigned[name]
        if name in self.c.arrays:
            array = self.c.arrays[name]
            return ArrayView(array, Sym.same("int", Name(array.first, span=span)),
                             Sym.same("int", Name(array.last, span=span)))
        if name in self.c.variables:
            variable = self.c.variables[name]
            return Sym.same(variable.type, Name(variable.name, span=span))
        if name in self.c.constants:
            return Const(self.c.constants[name], name)
        raise Untranslatable(f"global_info.{name} is read before anything sets it", span)

    def transition_record(self, transition: str, name: str, span: Span):
        if name == "times_fired":
            return Sym.same("int", Name(self.counter(transition, span), span=span))
        raise Untranslatable(f"get_trans(...).{name}", span)

    def counter(self, transition: str, span: Span) -> str:
        if transition not in self.c.transitions:
            raise Untranslatable(f"'{transition}' is not a transition", span)
        return self.c.counters.setdefault(transition, f"timesfired_{identifier(transition)}")

    def index(self, base, args: list, span: Span):
        if isinstance(base, ArrayView):
            return self.array_index(base, args, span)
        if isinstance(base, Const) and isinstance(base.value, Drawn) and base.name is not None and len(args) == 1:
            text = self.text_array(base, args[0], span)
            if text is not None:
                return text
        if isinstance(base, Const) and isinstance(base.value, Unknown):  # say why it is unknown
            raise Untranslatable(f"{base.value.reason} (at {base.value.span})", span)
        if isinstance(base, Const) and all(isinstance(a, Const) for a in args):
            return Const(_index_value(base.value, [a.value for a in args], span, braces=False))
        if isinstance(base, Sym) and all(isinstance(a, Const) and a.value == 1 for a in args):
            return base
        raise Untranslatable("indexing with a run-time value", span)

    def brackets(self, node: Brackets, path: Path):
        # each item once: evaluating it again per row doubled the work at every level of nesting
        evaluated = [[self.eval(item, path) for item in row] for row in node.rows]
        values = [v for row in evaluated for v in row]
        if all(isinstance(v, Const) for v in values):
            rows = [[v.value for v in row] for row in evaluated]
            if node.kind == "{":
                return Const(Cell.row(v for r in rows for v in r) if len(rows) <= 1 else
                             Cell(len(rows), len(rows[0]), tuple(v for r in rows for v in r)))
            flat = [v for r in rows for v in r]
            if all(isinstance(v, str) for v in flat):
                return Const("".join(flat))
            if len(flat) == 1:
                return Const(flat[0])
            try:
                return Const(NumArray.row(float(v) for v in flat))
            except (TypeError, ValueError):
                raise Untranslatable("this array", node.span) from None
        if len(values) == 1 and node.kind == "[":
            return values[0]
        if node.kind == "{" and len(node.rows) <= 1 and all(
                isinstance(v, (ColourItem, NumberText)) or isinstance(v, Const) and isinstance(v.value, str)
                for v in values):
            return ColourList(tuple(values))   # new_color's colours, some known only at run time
        raise Untranslatable("an array of run-time values", node.span)

    # ---- colours read back by position (docs/gpensim.md, "Colours read back")
    def colour_item(self, colours: TokenColours, args: list, span: Span) -> ColourItem:
        if len(args) != 1 or not isinstance(args[0], Const) or isinstance(args[0].value, (str, bool)) or \
                not isinstance(args[0].value, (float, int)) or not is_whole(args[0].value) or args[0].value < 1:
            raise Untranslatable("a token's colours indexed by a run-time value (pnc reads colors{k}, k a number)",
                                 span)
        index = int(args[0].value)
        if self.c.unwritten:
            raise Untranslatable("colours read by position that no transition.new_color of the model writes (the "
                                 "tokens have no colours: GPenSIM stops on colors{k})", span)
        self.c.slot_reads.setdefault((self.c.transition, colours.place), span)
        return ColourItem(colours.var, colours.place, index, span)

    def slot_type(self, index: int, use: str) -> str:
        """The kind of value colour position `index` holds (TEXT, "int", "fixed"), as the last pass
        decided it (a number where str2num reads one, else text); `use` (TEXT, "int", "fixed",
        "number", "numtext") is recorded for the next pass."""
        self.c.slot_uses.setdefault(index, set()).add(use)
        decided = self.c.slot_types.get(index)
        if decided is None:
            return "int" if use == "number" else use if use in ("int", "fixed") else TEXT
        return decided

    def slot_sym(self, item: ColourItem, use: str) -> Sym:
        kind = self.slot_type(item.index, use)
        type_ = f"enum:{COLOUR_TEXT}" if kind == TEXT else kind
        return Sym.same(type_, Name(f"{item.var}.{slot_field(item.index)}", span=item.span))

    def slot_value(self, item, index: int, span: Span) -> Expr | None:
        """The pnc value of colour `item` written at position `index` of new_color; None where the
        position holds the other kind of value (named if a reader of the output reads it there)."""
        wrote = self.c.slot_writes.setdefault((self.c.transition, index), set())
        if isinstance(item, Const):
            text = str(item.value)
            number = number_text(text)
            kind = self.slot_type(index, "numtext" if number is not None else TEXT)
            wrote.add(TEXT if number is None else "numtext")
            if kind == TEXT:
                self.c.slot_texts.add(text)
                return Name(f"{COLOUR_TEXT}.{colour_member(text)}", span=span)
            return None if number is None else self.lift(Const(number), span).q
        if isinstance(item, ArrayText):  # its flags are painted; pnc keeps no position for it
            wrote.add(TEXT)
            return None
        if isinstance(item, NumberText):
            kind = self.slot_type(index, item.sym.type)
            wrote.add(item.sym.type)
            if kind == TEXT:
                return None
            return item.sym.q if kind == item.sym.type or kind == "fixed" else Call("int", (item.sym.q,), span=span)
        source, kind = self.c.slot_types.get(item.index, TEXT), self.c.slot_types.get(index, TEXT)
        self.slot_type(item.index, source)
        self.slot_type(index, source)
        wrote.add(source)
        if (source == TEXT) != (kind == TEXT):
            return None
        return Name(f"{item.var}.{slot_field(item.index)}", span=span)

    # ---- calls
    def call(self, name: str, args: list, span: Span, path: Path):
        handler = CALLS.get(name)
        if handler is not None:
            return handler(self, args, span, path)
        if name in FUNCTION_OPERATORS:
            return self.arithmetic_or_compare(FUNCTION_OPERATORS[name], args, span)
        if name in DRAWN:
            return self.draw(name, args, span, path)
        if name in RANDOM:
            raise Untranslatable(f"'{name}' draws random numbers pnc does not draw (it draws rand, randi, randn, "
                                 "unifrnd, normrnd and exprnd)", span)
        if name in RESOURCE_FUNCTIONS:
            raise Untranslatable(f"'{name}' (pnc translates requestSR, which names the resources it takes)", span)
        if name in PRIORITY_FUNCTIONS and name != "priorcomp":
            return self.priority_call(name, args, span, path)
        if name in PRIORITY_FUNCTIONS:
            raise Untranslatable(f"'{name}' (pnc translates get_priority, priorset, priorinc and priordec)", span)
        if name in COLOUR_FUNCTIONS:
            raise Untranslatable(f"'{name}' reads token colours, which pnc does not translate yet", span)
        if name in OUTPUT_FUNCTIONS:
            self.c.dropped.append((name, span))
            return Const(NumArray(0, 0, ()))
        if name in FUNCTIONS and all(isinstance(a, Const) for a in args):
            try:
                return Const(FUNCTIONS[name]([a.value for a in args], span))
            except EvalError as problem:
                raise Untranslatable(problem.reason, problem.span) from None
        raise Untranslatable(f"'{name}' is not in the subset of MATLAB pnc translates", span)


    # ---- run-time priorities (GPenSIM's priorset/priorinc/priordec; docs/gpensim.md, "Run-time rules")
    def priority_call(self, name: str, args: list, span: Span, path: Path):
        """`get_priority('tX')` reads tX's priority; `priorset('tX', v)`, `priorinc('tX', v)` and
        `priordec('tX', v)` (v 1 by default) change it: tX's priority becomes the int variable
        `priority_tX`, read and written as a global_info field is."""
        if not args or not isinstance(args[0], Const) or not isinstance(args[0].value, str):
            raise Untranslatable(f"'{name}' needs a transition name known when the model is read", span)
        transition = str(args[0].value)
        if transition not in self.c.transitions:
            raise Untranslatable(f"'{transition}' is not a transition (GPenSIM stops here)", span)
        var = self.c.priorities.setdefault(transition, f"priority_{identifier(transition)}")
        key = f"<priority of {transition}>"   # no global_info field can be called so
        current = path.assigned.get(key) or Sym.same("int", Name(var, span=span))
        if name == "get_priority":
            return current
        if name == "priorset" and len(args) != 2 or name != "priorset" and len(args) > 2:
            raise Untranslatable(f"'{name}' with {len(args)} arguments", span)
        step = self.lift(args[1] if len(args) == 2 else Const(1.0), span)
        if step.type != "int":
            raise Untranslatable(f"a priority that is not a whole number ('{name}'): pnc's priorities are ints",
                                 span)
        value = step if name == "priorset" else \
            self.arithmetic_or_compare("+" if name == "priorinc" else "-", [current, step], span)
        self.keep_reads(var, path, span)
        path.effects.append(PncAssign(var, value.q, span=span))
        path.first_effect = path.first_effect or span
        path.assigned[key] = Sym("int", value.g, value.s, Name(var, span=span))
        return Const(NumArray(0, 0, ()))

    def text_array(self, base: Const, index, span: Span) -> ArrayText | None:
        """`global_info.C(i)` of a shuffled row of strings: an element of pnc's enum array (None: not such a row)."""
        stages = base.value.stages
        if stages[0][0] != "list" or not all(isinstance(v, str) for v in stages[0][1]):
            return None
        at = self.lift(index, span)
        if at.type != "int":
            raise Untranslatable(f"global_info.{base.name} indexed by a value that is not a whole number", span)
        name = identifier(base.name)
        enum = identifier(base.name[:1].upper() + base.name[1:] + "Value")
        members = tuple((text, colour_member(text)) for text in dict.fromkeys(stages[0][1]))
        self.c.text_arrays[base.name] = (name, enum, members, base.value)
        return ArrayText(name, enum, members, at, span)

    # ---- global_info arrays that processors shorten (paths.ArrayField)
    def array_index(self, view: ArrayView, args: list, span: Span):
        """`X(k)`, `X(end)`: an element (a chain of conditionals over its position); `X(a:b)`: a view."""
        if len(args) != 1:
            raise Untranslatable(f"global_info.{view.array.name} indexed by {len(args)} subscripts", span)
        arg = args[0]
        if isinstance(arg, SymRange):
            return ArrayView(view.array, self.position(view, arg.start, span), self.position(view, arg.stop, span))
        if view.array.drawn is not None:  # drawn by the main file: pnc's array, made when the run starts
            self.c.numbers += [v for v in view.array.drawn.stages[0][-1] if v != int(v)]
            return self.position(view, arg, span).map(view.array.element_kind,
                                                      lambda at: Element(view.array.array, at, span=span))
        self.c.numbers += [v for v in view.array.values if v != int(v)]   # they choose the precision
        return array_element(view.array, self.position(view, arg, span), span)

    def position(self, view: ArrayView, k, span: Span) -> Sym:
        """Where element k of a view is in its array: `end` its last, else first + k - 1."""
        if isinstance(k, ArrayEnd):
            return view.last
        if isinstance(k, Const) and isinstance(k.value, (int, float)) and not isinstance(k.value, bool) \
                and is_whole(k.value):
            if k.value == 1:
                return view.first
            return self.arithmetic_or_compare("+", [view.first, Const(float(k.value - 1))], span)
        if not isinstance(k, (Sym, Const)):
            raise Untranslatable(f"global_info.{view.array.name} indexed by this", span)
        at = self.lift(k, span)
        if at.type != "int":
            raise Untranslatable(f"global_info.{view.array.name} indexed by a value that is not a whole number", span)
        return self.arithmetic_or_compare("-", [self.arithmetic_or_compare("+", [view.first, at], span),
                                                Const(1.0)], span)

    def assign_array(self, name: str, value, span: Span, path: Path) -> None:
        array = self.c.arrays[name]
        current = self.global_field(name, span, path)
        if _is_empty(value):
            value = ArrayView(array, self.arithmetic_or_compare("+", [current.last, Const(1.0)], span), current.last)
        if not isinstance(value, ArrayView) or value.array is not array:
            raise Untranslatable(f"global_info.{name} given a value that is not a part of it (pnc translates "
                                 f"shortening it: X = X(2:end), X(end) = [], X = [])", span)
        self.set_cursors(array, value, span, path)

    def delete_from_array(self, target: Apply, value, span: Span, path: Path) -> None:
        """`global_info.X(end) = []`, `global_info.X(1) = []`."""
        array = self.c.arrays[target.base.name]
        view = self.global_field(array.name, span, path)
        if not _is_empty(value) or len(target.args) != 1:
            raise Untranslatable(f"this assignment to an element of global_info.{array.name} (pnc translates "
                                 "deleting its first or last one)", span)
        arg = target.args[0]
        if isinstance(arg, EndIndex):
            shorter = ArrayView(array, view.first, self.arithmetic_or_compare("-", [view.last, Const(1.0)], span))
        elif isinstance(arg, Number) and arg.value == 1:
            shorter = ArrayView(array, self.arithmetic_or_compare("+", [view.first, Const(1.0)], span), view.last)
        else:
            raise Untranslatable(f"deleting an element inside global_info.{array.name} (pnc translates deleting "
                                 "its first or last one)", span)
        self.set_cursors(array, shorter, span, path)

    def set_cursors(self, array, view: ArrayView, span: Span, path: Path) -> None:
        first, last = view.first.q, view.last.q
        changes = [(var, q) for var, q in ((array.first, first), (array.last, last))
                   if not (isinstance(q, Name) and q.name == var)]
        if len(changes) == 2 and _reads(last, array.first):   # the new last is computed from the old first
            copy_ = f"{array.first}_read"
            self.c.int_copies.add(copy_)
            path.effects.append(PncAssign(copy_, Name(array.first, span=span), span=span))
            changes[1] = (array.last, _renamed(last, array.first, copy_))
        for var, q in changes:
            self.keep_reads(var, path, span)
            path.effects.append(PncAssign(var, q, span=span))
            path.first_effect = path.first_effect or span
        path.assigned[array.name] = ArrayView(
            array, Sym("int", view.first.g, view.first.s, Name(array.first, span=span)),
            Sym("int", view.last.g, view.last.s, Name(array.last, span=span)))

    def keep_reads(self, var: str, path: Path, span: Span) -> None:
        """Before `var` is assigned: a local that read it (`p = get_priority('tX'); priorset('tX', p - 1);
        priorset('tY', p - 1)`) must keep the value it read, so `var` is copied into `<var>_read` first
        and such locals read the copy (pnc's logic has no local variables); the copy is made only if one
        of them is read afterwards."""
        stale = [k for k, v in path.locals.items() if isinstance(v, Sym) and _reads(v.q, var)]
        if not stale:
            return
        path.copies[var] = path.copies.get(var, 0) + 1
        copy_ = f"{var}_read" + (str(path.copies[var]) if path.copies[var] > 1 else "")
        path.pending_copies[copy_] = (len(path.effects), var, span)   # made when a local reads it (used_copies)
        for k in stale:
            old = path.locals[k]
            path.locals[k] = Sym(old.type, old.g, old.s, _renamed(old.q, var, copy_))

    def used_copies(self, value, path: Path) -> None:
        """A local read now that reads a pending copy of a priority: the copy is made where it was due."""
        if not path.pending_copies or not isinstance(value, Sym):
            return
        for copy_ in [c for c in path.pending_copies if _reads(value.q, c)]:
            self.make_copy(copy_, path)

    def make_copy(self, copy_: str, path: Path) -> None:
        at, var, span = path.pending_copies.pop(copy_)
        path.effects.insert(at, PncAssign(copy_, Name(var, span=span), span=span))
        path.pending_copies = {c: (i + 1 if i >= at else i, v, s) for c, (i, v, s) in path.pending_copies.items()}
        self.c.int_copies.add(copy_)

    def draw(self, name: str, args: list, span: Span, path: Path) -> Sym:
        """One random number from pnc's stream (docs/semantics.md, "Random draws"): GPenSIM's own stream
        (MATLAB's Mersenne Twister) cannot be matched, so the run matches GPenSIM in distribution."""
        if (self.c.transition, span.file, span.line, span.column) in self.c.undrawn:
            raise Untranslatable(f"the number '{name}' draws here is read in more than one place, and pnc would "
                                 "draw it again at each (GPenSIM draws it once)", span)
        site = (span.file, span.line, span.column)
        path.drawn[site] = path.drawn.get(site, 0) + 1
        if path.drawn[site] > 1:
            self.c.redrawn.add((self.c.transition, *site))
        arity = {"rand": 0, "randn": 0, "randi": 1, "unifrnd": 2, "normrnd": 2, "exprnd": 1}[name]
        values, sizes = args[:arity], args[arity:]
        if len(values) < arity or any(not (isinstance(a, Const) and _is_one(a.value)) for a in sizes):
            raise Untranslatable(f"'{name}' with these arguments (pnc draws one number at a time)", span)
        if name == "randi":
            bounds = values[0].value if isinstance(values[0], Const) else None
            data = tuple(bounds.data) if isinstance(bounds, NumArray) else (bounds,)
            data = (1.0, *data) if len(data) == 1 else data
            if len(data) != 2 or not all(isinstance(v, (int, float)) and float(v) == int(v) for v in data):
                raise Untranslatable("'randi' with bounds that are not two whole numbers known when the model is "
                                     "read", span)
            bounds = tuple(Literal(int(v), span=span, type=INT) for v in data)
            return Sym.same("int", Call("randi", bounds, span=span))
        lifted = [_as_number(self.lift(a, span)) for a in values]
        return Sym("fixed", *(Call(name, tuple(getattr(a, view) for a in lifted), span=span) for view in "gsq"))

    # ---- operators
    def binary(self, node: BinOp, path: Path):
        if node.op in ("&&", "||"):
            left = self.truth(self.eval(node.left, path), node.left.span)
            if isinstance(left, Const):
                if left.value == (node.op == "||"):
                    return left
                return self.truth(self.eval(node.right, path), node.right.span)
            right = self.truth(self.eval(node.right, path), node.right.span)
            return self.combine_logic("or" if node.op == "||" else "and", left, right, node.span)
        left, right = self.eval(node.left, path), self.eval(node.right, path)
        if node.op in ("&", "|"):
            return self.combine_logic("and" if node.op == "&" else "or", self.truth(left, node.span),
                                      self.truth(right, node.span), node.span)
        return self.arithmetic_or_compare(node.op, [left, right], node.span)

    def arithmetic_or_compare(self, op: str, args: list, span: Span):
        left, right = args
        if isinstance(left, Const) and isinstance(right, Const):
            try:
                return Const(binary_value(op, left.value, right.value, span))
            except EvalError as problem:
                raise Untranslatable(problem.reason, span) from None
        if op in ("==", "~=", "!=") and (_is_string(left) or _is_string(right)):
            equal = self.equals(left, right, span)
            return equal if op == "==" else self.unary("~", equal, span)
        a, b = _as_number(self.lift(left, span)), _as_number(self.lift(right, span))
        if op in COMPARISONS:
            if a.type.startswith("enum:") or b.type.startswith("enum:"):
                if a.type != b.type or op not in ("==", "~=", "!="):
                    raise Untranslatable("comparing an enum value", span)
            return a.join(b, "bool", lambda x, y: Binary(COMPARISONS[op], x, y, span=span))
        if op in ("+", "-", "*", ".*"):
            kind = numeric_type(a.type, b.type)
            return a.join(b, kind, lambda x, y: Binary(op.lstrip("."), x, y, span=span))
        if op in ("/", "./"):
            def divide(x: Expr, y: Expr) -> Expr:
                return Binary("/", Call("fixed", (x,), span=span), y, span=span)
            return a.join(b, "fixed", divide)
        if op in ("^", ".^") and isinstance(right, Const) and right.value in (2.0, 3.0):
            power = a
            for _ in range(int(right.value) - 1):
                power = power.join(a, a.type, lambda x, y: Binary("*", x, y, span=span))
            return power
        raise Untranslatable(f"the operator '{op}' on run-time values", span)

    def unary(self, op: str, value, span: Span):
        if isinstance(value, Const):
            if op == "~":
                return Const(not truth(value.value, span))
            if op == "-":
                return Const(-value.value if isinstance(value.value, (float, int)) else
                             binary_value("-", 0.0, value.value, span))
            return value
        if op == "~":
            sym = self.truth(value, span)
            return sym.map("bool", lambda x: Unary("not", x, span=span))
        sym = self.lift(value, span)
        if op == "-":
            return sym.map(sym.type, lambda x: Unary("-", x, span=span))
        return sym

    def combine_logic(self, op: str, a, b, span: Span):
        if isinstance(a, Const):
            a, b = b, a
        if isinstance(b, Const):
            if bool(b.value) == (op == "or"):
                return b
            return a
        return a.join(b, "bool", lambda x, y: Binary(op, x, y, span=span))

    def any_of(self, values: list, span: Span):
        result = Const(False)
        for value in values:
            result = self.combine_logic("or", result, value, span) if not isinstance(result, Const) or \
                not isinstance(value, Const) else Const(bool(result.value) or bool(value.value))
        return result

    def equals(self, a, b, span: Span):
        if isinstance(b, ColourItem):
            a, b = b, a
        if isinstance(a, ColourItem):
            if isinstance(b, Const) and isinstance(b.value, str):
                number = number_text(str(b.value))
                if self.c.slot_types.get(a.index) in ("int", "fixed"):   # a number, as num2str writes it
                    if number is None:
                        self.c.slot_text_reads.setdefault((self.c.transition, a.place, a.index), span)
                        return Const(False)
                    return self.arithmetic_or_compare("==", [self.slot_sym(a, "number"), Const(number)], span)
                a = self.slot_sym(a, TEXT)
            elif isinstance(b, ColourItem):
                kind = self.c.slot_types.get(a.index, TEXT)
                a, b = self.slot_sym(a, kind), self.slot_sym(b, kind)
            else:
                raise Untranslatable("a token's colour compared with a value that is not a string", span)
        if isinstance(a, Const) and isinstance(b, Const):
            return Const(a.value == b.value if not (isinstance(a.value, str) and isinstance(b.value, str))
                         else str(a.value) == str(b.value))
        if isinstance(b, Sym):
            a, b = b, a
        if not isinstance(a, Sym):
            raise Untranslatable("comparing run-time values pnc does not hold", span)
        if isinstance(b, Sym) and a.type.startswith("enum:"):   # two strings held at run time
            if a.type != b.type:
                raise Untranslatable("comparing strings of two different kinds", span)
            return a.join(b, "bool", lambda x, y: Binary("==", x, y, span=span))
        if a.type.startswith("enum:") and isinstance(b, Const) and isinstance(b.value, str):
            enum = a.type[5:]
            if str(b.value) not in self.c.enums.get(enum, ()):
                return Const(False)
            member = Name(f"{COLOUR_TEXT}.{colour_member(str(b.value))}" if enum == COLOUR_TEXT else
                          enum_member(str(b.value)), span=span)
            return a.map("bool", lambda x: Binary("==", x, member, span=span))
        return self.arithmetic_or_compare("==", [a, b], span)

    # ---- conversions
    def truth(self, value, span: Span):
        """MATLAB's truth of a value: a Const bool, or a bool Sym."""
        if isinstance(value, Const):
            try:
                return Const(truth(value.value, span))
            except EvalError as problem:
                raise Untranslatable(problem.reason, span) from None
        if isinstance(value, (ColourItem, NumberText, ColourList, TokenColours)):
            raise Untranslatable("a token's colour (read back with get_color) as a condition: pnc compares such "
                                 "colours (strcmp) and reads numbers from them (str2num)", span)
        if not isinstance(value, Sym):
            raise Untranslatable(f"the truth of {describe(value)}", span)
        if value.type == "bool":
            return value
        if value.type.startswith("enum:"):
            raise Untranslatable("an enum value as a condition", span)
        zero = Literal(0, span=span, type=INT)
        return value.map("bool", lambda x: _condition_of(x) or Binary("!=", x, zero, span=span))

    def lift(self, value, span: Span) -> Sym:
        """A Const as a pnc expression (a named constant by its name)."""
        if isinstance(value, ArrayEnd):   # `end` where a number is wanted: the view's length
            value = array_length(value.view, span)
        if isinstance(value, Sym):
            return value
        if isinstance(value, NumberText):
            return value.sym
        if isinstance(value, ColourItem):
            raise Untranslatable("a token's colour (colors{k}) used as a value: pnc compares it (strcmp), reads "
                                 "a number from it (str2num, str2double) and hands it on in new_color", span)
        if not isinstance(value, Const):
            raise Untranslatable("this value in an expression", span)
        v = value.value
        if isinstance(v, NumArray) and len(v.data) == 1:
            v = v.data[0]
        if isinstance(v, bool):
            expr: Expr = Literal(v, span=span, type=BOOL)
            kind = "bool"
        elif isinstance(v, (float, int)):
            if v != v or v in (float("inf"), float("-inf")):
                raise Untranslatable(f"the number {v}", span)
            expr, kind = number_expr(float(v), span), "int" if float(v) == int(v) else "fixed"
            if kind == "fixed":
                self.c.numbers.append(float(v))
        else:
            raise Untranslatable(f"{describe(v)} in an expression", span)
        if value.name is not None:
            self.c.used_constants.add(value.name)
            expr = Name(value.name, span=span)
        return Sym.same(kind, expr)

    def as_type(self, value, variable: Variable, span: Span) -> Sym:
        if variable.type.startswith("enum:"):
            if isinstance(value, Const) and isinstance(value.value, str):
                return Sym.same(variable.type, Name(enum_member(str(value.value)), span=span))
            if isinstance(value, Sym) and value.type == variable.type:
                return value
            raise Untranslatable(f"global_info.{variable.name} holds strings; this is not one", span)
        if variable.type == "bool":
            return self.truth(value, span) if not isinstance(value, Const) else \
                Sym.same("bool", Literal(truth(value.value, span), span=span, type=BOOL))
        sym = self.lift(value, span) if not (isinstance(value, Sym) and value.type == "bool") else \
            value.map("int", lambda x: Conditional(x, Literal(1, type=INT), Literal(0, type=INT), span=span))
        if sym.type == "fixed" and variable.type == "int":
            self.c.widen[variable.name] = "fixed"
        return sym

    def constant(self, value, span: Span, what: str) -> Value:
        if isinstance(value, (ColourItem, NumberText, ColourList)):
            raise Untranslatable(f"a token's colour (read back with get_color) as {what}: pnc compares such "
                                 "colours (strcmp), reads numbers from them (str2num, str2double) and hands "
                                 "them on in new_color", span)
        if isinstance(value, TokenColours):
            raise Untranslatable(f"the colours get_color read from '{value.place}' used as strings (pnc holds "
                                 "a token's colours as a set of flags, not GPenSIM's list of strings; it "
                                 "translates handing them on, transition.new_color = colors)", span)
        if not isinstance(value, Const):
            raise Untranslatable(f"{what} must be known when the model is read", span)
        if isinstance(value.value, tuple):
            raise Untranslatable(f"{what}", span)
        return value.value


_CALL_EFFECTS = {
    "requestSR": "the resource is not taken: the transition may fire while GPenSIM waits for it",
    "request": "the resource is not taken: the transition may fire while GPenSIM waits for it",
    "requestAR": "the resource is not taken: the transition may fire while GPenSIM waits for it",
    "requestWR": "the resource is not taken: the transition may fire while GPenSIM waits for it",
    "requestGR": "the resource is not taken: the transition may fire while GPenSIM waits for it",
    "release": "the resources are not given back here",
    "error": "GPenSIM stops the simulation here; pnc goes on",
    **{name: "the priority change is lost: where transitions compete, pnc keeps the priorities dyn.ip gives and "
              "may start another one than GPenSIM" for name in ("priorset", "priorinc", "priordec")},
}

#: GPenSIM's run-time priorities: pnc's are fixed when the model is read (the scan order of every execution)
PRIORITY_FUNCTIONS = frozenset({"get_priority", "priorset", "priorinc", "priordec", "priorcomp"})

_FIELD_EFFECTS = {
    "selected_tokens": "the token choice is lost: the transition takes its newest tokens, not the ones selected",
    "new_color": "the colour is lost: the output tokens do not get it",
    "override": "the override is lost: the output tokens keep the input tokens' colours",
}


@dataclasses.dataclass(frozen=True)
class ArrayEnd:
    """`end` in an index of an ArrayView: its last element, or its length where a number is wanted."""

    view: ArrayView


def _array_target(target: Node, path: Path, arrays: dict) -> bool:
    """`global_info.X(...)` with X an array processors shorten."""
    return isinstance(target, Apply) and isinstance(target.base, Field) and isinstance(target.base.base, Ident) \
        and getattr(path.locals.get(target.base.base.name), "kind", None) == "global_info" \
        and target.base.name in arrays


def _is_empty(value) -> bool:
    """`[]`, `{}` (the bracket evaluator makes an empty `[]` the empty string)."""
    return isinstance(value, Const) and (value.value == "" or isinstance(value.value, (NumArray, Cell))
                                         and not value.value.data)


def array_element(array, position: Sym, span: Span) -> Sym:
    """The element at `position` of a known array: `if position == 1 then v1 else if ... else vN`
    (GPenSIM stops on a position outside the array; pnc reads the last element there)."""
    kind = array.element_kind

    def literal(v: float) -> Expr:
        return Literal(int(v), span=span, type=INT) if kind == "int" else number_expr(v, span)

    def chain(at: Expr) -> Expr:
        expr = literal(array.values[-1])
        for k in range(len(array.values) - 1, 0, -1):
            expr = Conditional(Binary("==", at, Literal(k, span=span, type=INT), span=span),
                               literal(array.values[k - 1]), expr, span=span)
        return expr
    return position.map(kind, chain)


def _reads(expr: Expr, var: str) -> bool:
    return any(isinstance(n, Name) and n.name == var for n in walk_expr(expr))


def _renamed(expr: Expr, var: str, to: str) -> Expr:
    """`expr` with every read of `var` reading `to` instead."""
    if isinstance(expr, Name):
        return dataclasses.replace(expr, name=to) if expr.name == var else expr
    changes = {}
    for f in dataclasses.fields(expr):
        value = getattr(expr, f.name)
        if isinstance(value, Expr):
            changes[f.name] = _renamed(value, var, to)
        elif isinstance(value, tuple) and value and all(isinstance(v, Expr) for v in value):
            changes[f.name] = tuple(_renamed(v, var, to) for v in value)
    return dataclasses.replace(expr, **changes) if changes else expr


def _is_error_call(node: Node, path: Path) -> bool:
    expr = node.expr if isinstance(node, ExprStmt) else None
    base = expr.base if isinstance(expr, Apply) else expr
    return isinstance(base, Ident) and base.name == "error" and "error" not in path.locals


def _targets(node: Node) -> list:
    """The targets of every assignment in a statement (an `if` or a loop included)."""
    return [t for n in walk(node) if isinstance(n, Assign) for t in n.targets if not
            (isinstance(t, Ident) and t.name == "~")]


def _called(node: Node) -> list[str]:
    names = [n.base.name for n in walk(node) if isinstance(n, Apply) and isinstance(n.base, Ident)]
    names += [n.expr.name for n in walk(node) if isinstance(n, ExprStmt) and isinstance(n.expr, Ident)]
    return names


def _colour_names(value, span: Span) -> tuple[str, ...]:
    """transition.new_color's value: a string or a cell of strings (empty: no colour)."""
    items = list(value.data) if isinstance(value, (Cell, NumArray)) else [value]
    if not all(isinstance(c, str) for c in items):
        raise Untranslatable("transition.new_color takes strings", span)
    return tuple(dict.fromkeys(str(c) for c in items if c != ""))


def _as_number(sym: Sym) -> Sym:
    """MATLAB's logicals are numbers in arithmetic and comparisons: true is 1."""
    if sym.type != "bool":
        return sym
    return sym.map("int", lambda x: Conditional(x, Literal(1, span=x.span, type=INT), Literal(0, span=x.span, type=INT),
                                                span=x.span))


def _condition_of(expr: Expr) -> Expr | None:
    """`if c then 1 else 0` as a truth value is `c`; a non-zero literal is true."""
    if isinstance(expr, Conditional) and _literal_is(expr.then, 1) and _literal_is(expr.otherwise, 0):
        return expr.condition
    if isinstance(expr, Literal) and expr.type == INT:
        return Literal(expr.value != 0, span=expr.span, type=BOOL)
    return None


def _literal_is(expr: Expr, value: int) -> bool:
    return isinstance(expr, Literal) and expr.type == INT and expr.value == value


def _is_string(value) -> bool:
    return isinstance(value, Const) and isinstance(value.value, str) or \
        isinstance(value, Sym) and value.type.startswith("enum:")


def _iterate(value: Value) -> list:
    if isinstance(value, NumArray):
        return [Const(v) for v in value.data]
    if isinstance(value, Cell):
        return [Const(Cell(1, 1, (v,))) for v in value.data]
    return [Const(value)]


def _after_jump(frames: tuple, jump: Jump) -> tuple:
    """The frames after `break` (the loop is left) or `continue` (its next item): the loop is
    unrolled, so this path skips the rest of the body, and after `break` the loop's frame."""
    for index in range(len(frames) - 1, -1, -1):
        kind = frames[index][0]
        if kind == "for":
            return frames[:index + 1] if jump.kind == "continue" else frames[:index]
        if kind in ("exit", "return_to"):
            break
    raise Untranslatable(f"'{jump.kind}' outside a loop", jump.span)


def _after_return(frames: tuple) -> tuple:
    """The frames after a `return`: everything up to the current function's end is skipped (its
    return to the caller, or the processor's exit)."""
    for index in range(len(frames) - 1, -1, -1):
        if frames[index][0] in ("exit", "return_to"):
            return frames[:index + 1]
    return ()


def _index_value(base: Value, args: list, span: Span, braces: bool) -> Value:
    try:
        return index_value(base, [a if not isinstance(a, str) or a != ":" else WholeIndex() for a in args], braces, span)
    except EvalError as problem:
        raise Untranslatable(problem.reason, span) from None




#: the enum of the strings a token's colours hold by position, and its member for no colour
COLOUR_TEXT = "ColourText"
NO_COLOUR = "none"


def slot_field(index: int) -> str:
    """The colour set's value field for colour `index` (1-based) of GPenSIM's list."""
    return f"at{index}"


def colour_member(text: str) -> str:
    member = enum_member(text)
    return member + "_" if member == NO_COLOUR else member


def number_text(text: str) -> float | None:
    """The number a string is, when num2str writes that number so (`'2'`, `'0.5'`); else None."""
    try:
        number = float(text)
    except ValueError:
        return None
    if number != number or number in (float("inf"), float("-inf")):
        return None
    return number if FUNCTIONS["num2str"]([number], None) == text else None


def _is_one(value) -> bool:
    """A size argument that asks for one number (`rand(1)`, `randn(1, 1)`)."""
    data = value.data if isinstance(value, NumArray) else (value,)
    return all(isinstance(v, (int, float)) and float(v) == 1.0 for v in data)
