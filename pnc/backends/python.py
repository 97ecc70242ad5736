"""Emit the Python controller: the runtime verbatim, the IR's tables, and one
factory per shared logic body (templates/controller.py.j2 lays them out).

A factory takes one parameter row and returns the body's functions for that
instance (closures over the row), so the 22 axes of the humanoid share one
body each.  `logic_source` is also what `pnc simulate` executes, so the
simulator and the generated module run the same code.
"""

from __future__ import annotations

import re

import jinja2

from pnc.backends.build_id import ZERO as ZERO_BUILD_ID
from pnc.ir.limits import MAX_EVENTS_PER_INSTANT
from pnc.ir.names import python_comment, python_string
from pnc.ir.program import (Clock, Const, Element, Fail, Logic, Node, Op, Param, Program, SetField, SetVar, TokenField,
                            Tokens, Var, Wake, WakeAll, WakeAny, WakeAt, WakeIf, WakePoll, Warn, When)
from pnc.resources import data_dir
from pnc.version import __version__

RUNTIME = "engine.py"


def runtime_source() -> str:
    """pnc/runtime/engine.py, as the generated module includes it."""
    return (data_dir("runtime") / RUNTIME).read_text(encoding="utf-8")


def _tuple(items) -> str:
    """A Python tuple literal body: `1, 2,` (a trailing comma keeps 1-tuples tuples)."""
    return "".join(f"{item}, " for item in items).rstrip()


def _line_note(line: int) -> str:
    return f" (line {line})" if line else ""


# --------------------------------------------------------------------------
# Logic bodies -> Python


_CALLS = {"add": "_chk({0} + {1})", "sub": "_chk({0} - {1})", "mul": "_chk({0} * {1})", "div": "_div({0}, {1})",
          "mod": "_mod({0}, {1})", "fmul": "_fmul({0}, {1}, {scale})", "fdiv": "_fdiv({0}, {1}, {scale})",
          "min": "_min({0}, {1})", "max": "_max({0}, {1})", "clamp": "_clamp({0}, {1}, {2})",
          "neg": "_chk(-{0})", "abs": "_chk(abs({0}))", "not": "(not {0})",
          "scale": "_chk({0} * {scale})", "unscale": "_div({0}, {scale})",
          "eq": "({0} == {1})", "ne": "({0} != {1})", "lt": "({0} < {1})", "le": "({0} <= {1})",
          "gt": "({0} > {1})", "ge": "({0} >= {1})",
          "and": "(bool({0}) and bool({1}))", "or": "(bool({0}) or bool({1}))", "if": "({1} if {0} else {2})",
          "randi": "_draw(c, 'randi', {scale}, {0}, {1}, {2}, {3})",
          "unifrnd": "_draw(c, 'unifrnd', {scale}, {0}, {1}, {2}, {3})",
          "rand": "_draw(c, 'rand', {scale}, {0}, {1})", "randn": "_draw(c, 'randn', {scale}, {0}, {1})",
          "normrnd": "_draw(c, 'normrnd', {scale}, {0}, {1}, {2}, {3})",
          "exprnd": "_draw(c, 'exprnd', {scale}, {0}, {1}, {2})"}


class PythonLogic:
    """Python text for one body's expressions and statements.  Inside the
    functions: `V` variables, `M` marking, `B` slots, `now`, `p<k>` params."""

    def __init__(self, scale: int):
        self.scale = scale

    def expr(self, node: Node) -> str:
        if isinstance(node, Const):
            return str(node.value)
        if isinstance(node, Param):
            return f"p{node.index}"
        if isinstance(node, Var):
            return f"V[p{node.param}]"
        if isinstance(node, Tokens):
            return f"M[p{node.param}]"
        if isinstance(node, TokenField):
            return f"B[p{node.param}][{node.field}]"
        if isinstance(node, Clock):
            return "now"
        if isinstance(node, Op):
            return _CALLS[node.op].format(*(self.expr(a) for a in node.args), scale=self.scale)
        if isinstance(node, Element):
            return f"_element(c, {node.array}, {self.expr(node.index)})"
        raise AssertionError(f"cannot format {node!r}")

    def body(self, stmts, depth: int) -> list[str]:
        pad = "    " * depth
        lines: list[str] = []
        for stmt in stmts:
            if isinstance(stmt, SetVar):
                lines.append(f"{pad}v = {self.expr(stmt.value)}")
                checks = [f"v < {self.expr(stmt.low)}"] if stmt.low is not None else []
                checks += [f"v > {self.expr(stmt.high)}"] if stmt.high is not None else []
                if checks:
                    lines += [f"{pad}if {' or '.join(checks)}:", f"{pad}    raise _RangeError(p{stmt.param})"]
                lines.append(f"{pad}V[p{stmt.param}] = v")
            elif isinstance(stmt, SetField):
                token, k = f"B[p{stmt.param}]", stmt.field
                lines.append(f"{pad}{token} = {token}[:{k}] + (int({self.expr(stmt.value)}),) + {token}[{k + 1}:]")
            elif isinstance(stmt, When):
                lines.append(f"{pad}if {self.expr(stmt.condition)}:")
                lines += self.body(stmt.then, depth + 1) or [pad + "    pass"]
                if stmt.otherwise:
                    lines.append(f"{pad}else:")
                    lines += self.body(stmt.otherwise, depth + 1)
            elif isinstance(stmt, Warn):
                lines.append(f"{pad}c._warn({self.expr(stmt.message)})")
            elif isinstance(stmt, Fail):
                lines.append(f"{pad}raise _Fail({self.expr(stmt.message)})")
        return lines

    def wake(self, wake: Wake) -> str:
        """Each part evaluated on its own: an error in it means `now + 1` (pnc.model.evaluate.wake_time)."""
        if isinstance(wake, WakeIf):
            return f"_wtry(lambda: now + 1 if {self.expr(wake.condition)} else None, now)"
        if isinstance(wake, WakeAt):
            return f"_wtry(lambda: _wcmp({wake.op!r}, {self.expr(wake.bound)}, now), now)"
        if isinstance(wake, (WakeAll, WakeAny)):
            combine = "_wand" if isinstance(wake, WakeAll) else "_wor"
            text = self.wake(wake.parts[0])
            for part in wake.parts[1:]:
                text = f"{combine}({text}, {self.wake(part)})"
            return text
        assert isinstance(wake, WakePoll)
        return "now + 1"


def logic_factory(body: Logic, scale: int, note: str) -> str:
    """`def _logic_N(p0, ...)`: the body's (try, wake, start, complete) for one row."""
    emit = PythonLogic(scale)
    params = ", ".join(f"p{i}" for i in range(len(body.params)))
    blocks, names = [], []
    if body.has_try:
        lines = ["def try_(c):"]
        for s in body.selects:
            condition = emit.expr(s.where) if s.where is not None else "True"
            lines += [*_scan(emit, s), f"        B[p{s.slot}] = token",
                      f"        if {condition}:", f"            c.positions[p{s.slot}] = i", "            break",
                      "    else:", "        return False"]
        lines.append(f"    return bool({emit.expr(body.guard)})" if body.guard is not None else "    return True")
        blocks.append(_with_locals(lines))
    names.append("try_" if body.has_try else "None")
    if body.wake is not None:
        lines = ["def wake(c):"]
        if isinstance(body.wake, WakePoll):
            lines.append("    return c.now + 1")
        else:
            for s in body.selects:
                condition = emit.expr(s.where) if s.where is not None else "True"
                lines += [*_scan(emit, s), f"        B[p{s.slot}] = token",
                          f"        if {condition}:", "            break", "    else:", "        return None"]
            lines.append(f"    return {emit.wake(body.wake)}")
        blocks.append(_with_locals(lines))
    names.append("wake" if body.wake is not None else "None")
    if body.on_start or body.firing_time is not None:
        lines = ["def start(c):", *emit.body(body.on_start, 1)]
        if body.firing_time is not None:
            lines += [f"    ft = {emit.expr(body.firing_time)}", "    if ft < 0:",
                      "        raise _RunError('negative firing time')", "    return ft"]
        blocks.append(_with_locals(lines))
    names.append("start" if body.on_start or body.firing_time is not None else "None")
    if body.on_complete:
        blocks.append(_with_locals(["def complete(c):", *emit.body(body.on_complete, 1)]))
    names.append("complete" if body.on_complete else "None")
    inner = "\n\n".join("\n".join("    " + line if line else line for line in block.splitlines()) for block in blocks)
    return (f"def _logic_{body.index}({params}):  # {note}\n" + (inner + "\n\n" if inner else "")
            + f"    return {', '.join(names)}")


def _scan(emit: PythonLogic, s) -> list[str]:
    """The loop over the tokens a select tests, `i` and `token`: every one, or through the queue index
    (pnc.ir.index) only those of its key."""
    if s.key_field < 0:
        return [f"    for i, token in enumerate(c.queues[p{s.place}]):"]
    keys = [emit.expr(value) for value in s.key_values]
    choice = f"({keys[0]},)" if len(keys) == 1 else f"({', '.join(keys)})"
    return [f"    queue = c.queues[p{s.place}]", f"    for i in _at_keys(queue, {s.key_field}, {choice}):",
            "        token = queue[i]"]


_LOCALS = (("V", "    V = c.vars"), ("M", "    M = c.marking"), ("B", "    B = c.bound"), ("now", "    now = c.now"))


def _with_locals(lines: list[str]) -> str:
    """The function with only the local aliases its body uses (fast, and no unused names)."""
    body = "\n".join(lines[1:])
    used = [line for name, line in _LOCALS if re.search(rf"(?<![.\w]){name}\b", body)]
    return "\n".join([lines[0], *used, *lines[1:]])


def _body_note(program: Program, body: Logic) -> str:
    first = python_comment(program.transitions[body.instances[0]].name)
    more = len(body.instances) - 1
    return first + (f" and {more} more" if more else "")


def logic_source(program: Program) -> str:
    """The logic factories and the table of each transition's (body, row)."""
    blocks = [logic_factory(body, program.scale, _body_note(program, body)) for body in program.logic]
    return "\n\n\n".join(blocks)


# --------------------------------------------------------------------------
# The module


def python_context(program: Program) -> dict:
    typed = [p for p in program.places if p.record]
    records = {r.name: r for r in program.records}
    writes = _writes(program)
    return dict(
        version=__version__, model_title=_docstring_text(program.name),
        model_name=python_string(program.name),
        sources=[(_docstring_text(path), sha) for path, sha in program.sources],
        class_name=program.python_class, base=program.base, precision=program.precision, scale=program.scale,
        max_events=MAX_EVENTS_PER_INSTANT, counter_max=program.limits.counter_max,
        default_until="None" if program.default_until is None else program.default_until,
        command_place=python_string(program.command_place) if program.command_place else "None",
        example_place=python_string(typed[0].name) if typed else "'<typed place>'",
        semantics=python_string(program.policy.semantics), gpensim=_gpensim(program),
        controller_base="GpensimController" if program.policy.gpensim else "Controller",
        places=[dict(index=p.index, name_literal=python_string(p.name), note=_place_note(p)) for p in program.places],
        transitions=[_python_transition(program, t, writes) for t in program.transitions],
        m0=_tuple(p.m0 for p in program.places),
        inputs=_tuple(p.index for p in program.places if p.is_input),
        capacity=", ".join(f"{p.index}: {p.capacity}" for p in typed),
        place_records=", ".join(f"{p.index}: {python_string(p.record)}" for p in typed),
        queues0=", ".join(f"{p.index}: [{', '.join(repr(tok) for tok in p.m0_tokens)}]" for p in typed),
        index=", ".join(f"{p.index}: ({p.index_field}, {p.index_keys})" for p in typed if p.index_field >= 0),
        readers=[dict(list=_tuple(p.readers), comment=f"{p.index} {python_comment(p.name)}") for p in program.places],
        firing_time=_tuple(t.firing_time for t in program.transitions),
        scan_order=_tuple(program.scan_order),
        clock=_tuple(t.clock for t in program.transitions),
        variables=[dict(name_literal=python_string(v.name), kind=v.kind, note=_line_note(v.line))
                   for v in program.variables],
        var_kinds=_tuple(python_string(v.kind) for v in program.variables),
        var_enums=_tuple(v.enum for v in program.variables),
        var_init=_tuple(v.initial for v in program.variables),
        arrays=[dict(row=repr((a.length, a.stages)), comment=f"{python_comment(a.name)}{_line_note(a.line)}")
                for a in program.arrays],
        array_names=_tuple(python_string(a.name) for a in program.arrays),
        enums=[_tuple(python_string(m) for m, _ in e.members) for e in program.enums],
        record_fields=", ".join(f"{p.index}: ({_record_fields(records[p.record])})" for p in typed),
        slot_count=len(program.slots),
        warn_messages=_tuple(python_string(m) for m in program.warn_messages),
        fail_messages=_tuple(python_string(m) for m in program.fail_messages),
        logic=logic_source(program),
        logic_names=_tuple(f"_logic_{b.index}" for b in program.logic),
        io_inputs=[dict(row=_tuple([v.index, v.follows, *_input_range(v), "(" + _tuple(v.readers) + ")"]),
                        comment=python_comment(v.name)) for v in program.inputs],
        io_outputs=_tuple(v.index for v in program.outputs),
    )


def _input_range(v) -> tuple[int, int]:
    """The raw values the environment may write into an input (bool 0..1; an enum is checked by its name)."""
    if v.kind in ("int", "fixed"):
        return v.low, v.high
    return v.range


def _gpensim(program: Program) -> dict | None:
    """GPenSIM's loop parameters as Python literals (floats print exactly: repr round-trips)."""
    policy = program.policy
    if not policy.gpensim:
        return None
    return dict(clock_step=repr(policy.clock_step), start_at=policy.start_at, start_seconds=repr(policy.start_seconds),
                max_loop=policy.max_loop, prioritised=policy.prioritised,
                priority=_tuple(t.priority for t in program.transitions),
                priority_vars=_tuple(policy.priority_vars) if policy.priority_vars else "",
                name_order=_tuple(policy.name_order))


def _record_fields(record) -> str:
    """((name, kind, enum, low, high), ...) of a record, as the runtime's Program reads them."""
    return _tuple("(" + _tuple([python_string(f[0]), python_string(f[2]), f[3], *_field_range(f[2], span)]) + ")"
                  for f, span in zip(record.fields, record.ranges))


def _field_range(kind: str, span: tuple[int, int]) -> tuple:
    """A field's declared range for the runtime's checks, (None, None) when it has none."""
    if kind in ("int", "fixed") and span != (-(2 ** 63), 2 ** 63 - 1):
        return span
    return (None, None)


def _writes(program: Program) -> dict[int, tuple[tuple[int, ...], tuple[int, ...]]]:
    """Per transition: the variables its start and its completion may assign (sorted: the trace's order)."""
    from pnc.ir.lower import assigned

    out = {}
    for t in program.transitions:
        if t.logic < 0:
            out[t.index] = ((), ())
            continue
        body, row = program.logic_of(t.index)
        out[t.index] = tuple(tuple(sorted({row[k] for k in assigned(stmts)}))
                             for stmts in (body.on_start, body.on_complete))
    return out


def _docstring_text(text: str) -> str:
    """Text safe inside a (non-raw) docstring: one line, backslashes doubled, no closing quotes."""
    return python_comment(text).replace("\\", "\\\\").replace(3 * '"', 3 * "'")


def _place_note(p) -> str:
    kind = f" {python_comment(p.record)}[{p.capacity}]" if p.record else ""
    return f"{kind}{_line_note(p.line)}, {p.bound_note()}"


def _python_transition(program: Program, t, writes) -> dict:
    logic = "None" if t.logic < 0 else f"({t.logic}, ({_tuple(program.logic[t.logic].rows[t.row])}))"
    return dict(
        index=t.index, name_literal=python_string(t.name), note=_line_note(t.line),
        comment=f"{t.index} {python_comment(t.name)}",
        pre=_tuple(f"({i.place}, {i.weight}, {i.select}, {i.keep})" for i in t.inputs),
        post=_tuple(f"({o.place}, {o.weight}, {o.slot})" for o in t.outputs),
        output=_output_token(program, t),
        inhibit=_tuple(f"({p}, {w})" for p, w in t.inhibitors),
        after_start=_tuple(t.after_start), after_complete=_tuple(t.after_complete),
        writes_start=_tuple(writes[t.index][0]), writes_complete=_tuple(writes[t.index][1]),
        logic=logic)


def _output_token(program: Program, t) -> str:
    """`(slot, fields, (merged places), values)` of a transition's output token, or None; `values`:
    None for a colour set of bools only, else a 1 per field merged (a bool), 0 per value field (kept at 0)."""
    if t.output < 0:
        return "None"
    record = program.record(program.slots[t.output].record)
    merged = sorted({i.place for i in t.inputs if i.merge})
    kinds = [kind for _, _, kind, _ in record.fields]
    values = "None" if all(k == "bool" for k in kinds) else f"({_tuple(int(k == 'bool') for k in kinds)})"
    return f"({t.output}, {len(record.fields)}, ({_tuple(merged)}), {values})"


def render_python(program: Program, env: jinja2.Environment, build_id: str = ZERO_BUILD_ID) -> str:
    return env.get_template("controller.py.j2").render(runtime=runtime_source(), build_id=build_id,
                                                       **python_context(program))


def load_python_module(program: Program):
    """The generated module, executed in memory (`pnc simulate` runs it)."""
    import types

    from pnc.backends.templates import template_environment

    source = render_python(program, template_environment())
    module = types.ModuleType(f"pnc_generated_{program.base}")
    exec(compile(source, f"<pnc: {program.base}.py>", "exec"), module.__dict__)  # noqa: S102 - pnc's own output
    return module
