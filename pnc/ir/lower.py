"""Lowering: the model -> flat tables (pnc.ir.rows) for the back ends.

The pipeline position matters: bounds must be known before lowering, because
the analyser's proven bounds (passed in by pnc.pipeline, never fetched here)
choose the C integer width of the marking and the capacity of the token
queues (pnc.ir.limits.run_limits).  Names, rows, slots and the lowered logic
are all computed here; the templates only lay them out.
"""

from __future__ import annotations

import dataclasses

from pnc.model.evaluate import reads_now
from pnc.ir.limits import Limits, run_limits
from pnc.ir.rows import (EnumRow, InputRow, Lowered, OutputRow, PlaceRow, RecordRow, TransitionRow,
                         VariableRow, token_sources)
from pnc.ir.logic import CLogic, LogicContext, PythonLogic
from pnc.errors import PncError
from pnc.model import Model, TokenValue
from pnc.model.interface import command_place, default_until
from pnc.ir.names import Namer, c_identifier, python_identifier
from pnc.model.net import net_of


#: names the generated C API uses itself: a model element never gets them
C_API_WORDS = frozenset({"state", "init", "add_tokens", "set_trace", "run_until", "step", "on_complete",
                          "finish", "var", "format_var", "marking", "now", "count"})


def lower(model: Model, bounds: dict[str, int | None], base: str | None = None) -> Lowered:
    """The model as tables.  `bounds` (the analyser's proven bounds) must be
    known here: they choose the counter width and queue capacities."""
    return build(model, base, run_limits(model, bounds))


def build(model: Model, base: str | None, limits: Limits) -> Lowered:
    base = c_identifier(base or model.name)
    net = net_of(model)
    enums = _enum_rows(model)
    records = _record_pre_rows(model)
    enum_index = {(e.name, m): i for e in model.enums for i, m in enumerate(e.members)}
    field_index = {(r.name, f.name): i for r in model.records for i, f in enumerate(r.fields)}
    place_index = {name: i for i, name in enumerate(net.places)}
    var_index = {v.name: i for i, v in enumerate(model.variables)}
    ctx = LogicContext(model, place_index, var_index, enum_index, field_index)
    ctx.field_c = {(r.name, f[0]): f[1] for r in records for f in r.fields}
    places = _place_rows(model, net, limits, ctx)
    slots = _Slots()
    transitions, py_logic, c_logic = [], [], []
    slot_arrays = {r.name: f"slot_{r.c_name}" for r in records}
    transition_namer = Namer(c_identifier)
    for t, name in enumerate(net.transitions):
        row, py_code, c_code = _transition(model, net, t, name, places, slots, ctx, base, slot_arrays)
        row = dataclasses.replace(row, c_name=transition_namer(name))
        transitions.append(row)
        py_logic += py_code
        c_logic += c_code
    records = tuple(RecordRow(r.name, r.c_name, r.fields, slots.count(r.name), sum(p.capacity for p in places if p.record == r.name))
                    for r in records)
    scan = tuple(sorted(range(len(transitions)), key=lambda i: (-transitions[i].priority, i)))
    return Lowered(
        model=model, base=base, python_class=_class_name(model.name), precision=model.precision,
        scale=model.tick_scale(), limits=limits, places=tuple(places), transitions=tuple(transitions),
        variables=_variable_rows(model, ctx), records=records, enums=enums, scan_order=scan,
        slot_records=tuple(slots.records), slot_local=tuple(slots.local),
        warn_messages=tuple(ctx.warn_ids), fail_messages=tuple(ctx.fail_ids),
        python_logic=tuple(py_logic), c_logic=tuple(c_logic),
        default_until=default_until(model), command_place=_command_place_or_none(model),
        sources=tuple((s.path, s.sha256) for s in model.sources))


def _command_place_or_none(model: Model) -> str | None:
    try:
        return command_place(model)
    except PncError:
        return None


def _class_name(name: str) -> str:
    ident = python_identifier(name)
    return ident[:1].upper() + ident[1:] + ("Controller" if not ident.endswith("Controller") else "")


class _Slots:
    """Token slots: one per select and one per kept input token.  Numbered
    globally (Python) and within their record type (C arrays)."""

    def __init__(self):
        self.records: list[str] = []
        self.local: list[int] = []

    def new(self, record: str) -> int:
        self.local.append(self.records.count(record))
        self.records.append(record)
        return len(self.records) - 1

    def count(self, record: str) -> int:
        return self.records.count(record)


def _enum_rows(model: Model) -> tuple[EnumRow, ...]:
    enum_namer = Namer(c_identifier)
    rows = []
    for enum in model.enums:
        member_namer = Namer(c_identifier)
        rows.append(EnumRow(enum.name, enum_namer(enum.name), tuple((m, member_namer(m)) for m in enum.members)))
    return tuple(rows)


def _record_pre_rows(model: Model) -> list[RecordRow]:
    namer = Namer(c_identifier, reserved=C_API_WORDS)
    enum_ids = {e.name: i for i, e in enumerate(model.enums)}
    rows = []
    for record in model.records:
        c_name = namer(record.name)
        if c_name.startswith("push_"):
            c_name = namer(record.name + "_record")
        field_namer = Namer(c_identifier)
        fields = tuple((f.name, field_namer(f.name), f.type.kind,
                        enum_ids.get(f.type.name, -1) if f.type.kind == "enum" else -1) for f in record.fields)
        rows.append(RecordRow(record.name, c_name, fields, 0, 0))
    return rows


def raw_token(ctx: LogicContext, token: TokenValue) -> tuple[int, ...]:
    return tuple(ctx.literal(v) for v in token.values)


def _place_rows(model: Model, net, limits: Limits, ctx: LogicContext) -> list[PlaceRow]:
    namer = Namer(c_identifier)
    m0_tokens = {p: t for p, t in model.dynamics.m0 if not isinstance(t, int)}
    bounds = dict(limits.bounds)
    offsets: dict[str, int] = {}
    rows = []
    for i, place in enumerate(model.places):
        capacity = limits.capacity.get(place.name, 0)
        offset = offsets.get(place.token_type, 0) if place.token_type else 0
        if place.token_type:
            offsets[place.token_type] = offset + capacity
        tokens = tuple(raw_token(ctx, t) for t in m0_tokens.get(place.name, ()))
        rows.append(PlaceRow(i, place.name, namer(place.name), place.span.line, place.token_type, capacity,
                             offset, int(net.m0[i]), tokens, bounds.get(place.name)))
    return rows


def _variable_rows(model: Model, ctx: LogicContext) -> tuple[VariableRow, ...]:
    namer = Namer(c_identifier)
    enum_ids = {e.name: i for i, e in enumerate(model.enums)}
    rows = []
    for i, v in enumerate(model.variables):
        def raw(value):
            return None if value is None else ctx.literal(value)
        rows.append(VariableRow(i, v.name, namer(v.name), v.span.line, v.type.kind,
                                enum_ids.get(v.type.name, -1) if v.type.kind == "enum" else -1,
                                ctx.literal(v.initial), raw(v.low), raw(v.high)))
    return tuple(rows)


def _transition(model: Model, net, t: int, name: str, places, slots: _Slots, ctx: LogicContext, base: str,
                slot_arrays: dict[str, str]):
    logic = model.logic_of(name)
    selects = logic.selects if logic else ()
    ctx.slot_of = {}
    select_rows = []
    for select in selects:
        record = places[ctx.place_index[select.place]].record
        slot = slots.new(record)
        ctx.slot_of[select.var] = (record, slot)
        select_rows.append((slot, ctx.place_index[select.place], select.var))
    inputs, keep_of_record = _inputs(net, t, places, select_rows, slots, model, name)
    outputs = _outputs(net, t, places, model, name, ctx, keep_of_record)
    inhibitors = tuple((int(p), int(net.inhibit[t, p])) for p in range(len(places)) if net.inhibit[t, p])
    clock = logic is not None and (reads_now(logic.guard) or any(reads_now(s.where) for s in selects))
    row = TransitionRow(
        t, name, "", model.transition(name).span.line, model.priority(name), model.firing_time(name),
        inputs, outputs, inhibitors, clock, tuple(select_rows),
        has_try=bool(selects) or (logic is not None and logic.guard is not None),
        has_start=bool(logic and logic.on_start), has_ft=bool(logic and logic.firing_time is not None),
        has_complete=bool(logic and logic.on_complete))
    py_code = _python_functions(ctx, row, logic) if logic else []
    c_code = _c_functions(ctx, row, logic, base, slot_arrays, places, slots) if logic else []
    return row, py_code, c_code


def _inputs(net, t, places, select_rows, slots: _Slots, model: Model, name: str):
    """Input rows; a kept slot for the first token taken of each record type
    that an output copies without a select (see token_sources)."""
    sources = token_sources(model)
    wanted = {src.name for (tr, _), src in sources.items() if tr == name and src.kind == "input"}
    select_at = {p: slot for slot, p, _ in select_rows}
    keep_of_record: dict[str, int] = {}
    rows = []
    for p in range(len(places)):
        weight = int(net.pre[t, p])
        if not weight:
            continue
        record = places[p].record
        select = select_at.get(p, -1)
        keep = select
        if record in wanted and select < 0 and record not in keep_of_record:
            keep = slots.new(record)
            keep_of_record[record] = keep
        rows.append(InputRow(p, weight, select, keep))
    return tuple(rows), keep_of_record


def _outputs(net, t, places, model: Model, name: str, ctx: LogicContext, keep_of_record):
    sources = token_sources(model)
    rows = []
    for p in range(len(places)):
        weight = int(net.post[t, p])
        if not weight:
            continue
        slot = -1
        if places[p].record:
            source = sources[(name, places[p].name)]
            slot = ctx.slot_of[source.name][1] if source.kind == "select" else keep_of_record[source.name]
        rows.append(OutputRow(p, weight, slot))
    return tuple(rows)


# --------------------------------------------------------------------------
# Logic functions


def _python_functions(ctx: LogicContext, row: TransitionRow, logic) -> list[str]:
    emit = PythonLogic(ctx)
    blocks = []
    if row.has_try:
        lines = [f"def _try_{row.index}(c):  # {_py_comment(row.name)}"]
        for (slot, place, var), select in zip(row.selects, logic.selects):
            lines += [f"    for i, token in enumerate(c.queues[{place}]):", f"        B[{slot}] = token"]
            condition = emit.expr(select.where) if select.where is not None else "True"
            lines += [f"        if {condition}:", f"            c.positions[{slot}] = i", "            break",
                      "    else:", "        return False"]
        lines.append(f"    return bool({emit.expr(logic.guard)})" if logic.guard is not None else "    return True")
        blocks.append(_with_locals(lines))
    if row.clock:
        blocks.append(_python_wake(emit, row, logic))
    if row.has_start or row.has_ft:
        lines = [f"def _start_{row.index}(c):  # {_py_comment(row.name)}"]
        lines += emit.body(logic.on_start, 1, row.name)
        if row.has_ft:
            lines += [f"    ft = {emit.fixed(logic.firing_time)}", "    if ft < 0:",
                      "        raise _RunError('negative firing time')", "    return ft"]
        else:
            lines.append(f"    return {row.firing_time}")
        blocks.append(_with_locals(lines))
    if row.has_complete:
        lines = [f"def _complete_{row.index}(c):  # {_py_comment(row.name)}"]
        lines += emit.body(logic.on_complete, 1, row.name)
        blocks.append(_with_locals(lines))
    return blocks


def _python_wake(emit: PythonLogic, row: TransitionRow, logic) -> str:
    """`_wake_N(c)`: when could time alone let this transition start? (see pnc.model.evaluate.wake_time)"""
    lines = [f"def _wake_{row.index}(c):  # {_py_comment(row.name)}"]
    if any(reads_now(s.where) for s in logic.selects):
        return _with_locals(lines + ["    return c.now + 1"])
    for (slot, place, var), select in zip(row.selects, logic.selects):
        condition = emit.expr(select.where) if select.where is not None else "True"
        lines += [f"    for token in c.queues[{place}]:", f"        B[{slot}] = token", f"        if {condition}:",
                  "            break", "    else:", "        return None"]
    lines += ["    try:", f"        return {emit.wake(logic.guard)}", "    except _RunError:", "        return now + 1"]
    return _with_locals(lines)


_LOCALS = (("V", "    V = c.vars"), ("M", "    M = c.marking"), ("B", "    B = c.bound"), ("now", "    now = c.now"))


def _with_locals(lines: list[str]) -> str:
    """The function with only the local aliases its body uses (fast, and no unused names)."""
    import re

    body = "\n".join(lines[1:])
    used = [line for name, line in _LOCALS if re.search(rf"\b{name}\b", body)]
    if len(lines) == 1:
        lines = lines + ["    pass"]
    return "\n".join([lines[0], *used, *lines[1:]])


def _py_comment(text: str) -> str:
    from pnc.ir.names import python_comment

    return python_comment(text)


def _c_functions(ctx: LogicContext, row: TransitionRow, logic, base: str, slot_arrays, places,
                 slots: _Slots) -> list[str]:
    from pnc.ir.names import c_comment

    local = {v: (rec, slots.local[slot]) for v, (rec, slot) in ctx.slot_of.items()}
    saved = ctx.slot_of
    ctx.slot_of = local
    emit = CLogic(ctx, base, slot_arrays)
    blocks = []
    note = f"/* {c_comment(row.name)} (line {row.line}) */"
    if row.has_try:
        emit.start("return false;")
        for (slot, place, var), select in zip(row.selects, logic.selects):
            record = places[place].record
            k = local[var][1]
            i = f"i{slot}"
            emit.emit(f"uint32_t {i};")
            emit.emit(f"for ({i} = 0; {i} < (uint32_t)s->marking[{place}]; {i}++) {{")
            emit.depth += 1
            emit.emit(f"{base}_get_{_rec_c(record, slot_arrays)}(s, {place}, {i}, &s->{slot_arrays[record]}[{k}]);")
            if select.where is not None:
                value = emit.expr(select.where)
                emit.emit(f"if ({value}) break;")
            else:
                emit.emit("break;")
            emit.depth -= 1
            emit.emit("}")
            emit.emit(f"if ({i} >= (uint32_t)s->marking[{place}]) return false;")
            emit.emit(f"s->positions[{slot}] = {i};")
        if logic.guard is not None:
            value = emit.expr(logic.guard)
            emit.emit(f"return {value} != 0;")
        else:
            emit.emit("return true;")
        blocks.append(f"{note}\nstatic bool {base}_try_{row.index}({base}_state *s) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    if row.has_start:
        emit.start("return;")
        emit.body(logic.on_start)
        blocks.append(f"{note}\nstatic void {base}_start_{row.index}({base}_state *s) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    if row.has_ft:
        emit.start("return 0;")
        value = emit.fixed(logic.firing_time)
        emit.emit(f"return {value};")
        blocks.append(f"{note}\nstatic int64_t {base}_ft_{row.index}({base}_state *s) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    if row.has_complete:
        emit.start("return;")
        emit.body(logic.on_complete)
        blocks.append(f"{note}\nstatic void {base}_complete_{row.index}({base}_state *s) {{\n    (void)s;\n" + "\n".join(emit.lines) + "\n}")
    ctx.slot_of = saved
    return blocks


def _rec_c(record: str, slot_arrays) -> str:
    return slot_arrays[record][len("slot_"):]

