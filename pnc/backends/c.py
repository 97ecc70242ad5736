"""The C99 header and the C trace program: context for templates/controller.h.j2 and trace.c.j2.

Every identifier comes from the IR (mangled by pnc.ir.names), every string
through `c_string`, every comment through `c_comment`.
"""

from __future__ import annotations

from dataclasses import dataclass

import jinja2

from pnc.backends.c_logic import c_int64, transition_functions
from pnc.errors import error
from pnc.ir.limits import MAX_EVENTS_PER_INSTANT, zeno_message
from pnc.ir.lower import enum_indices, raw_token
from pnc.ir.names import c_comment, c_string
from pnc.ir.program import Program
from pnc.version import __version__

_ERRORS = ("DIV_ZERO", "OVERFLOW", "RANGE", "NEGATIVE_FT", "QUEUE_OVERFLOW", "COUNT_OVERFLOW", "FAIL", "ZENO",
           "BAD_PLACE")


def _byte_len(text: str) -> int:
    return len(text.encode("utf-8"))


def line_max(low: Program) -> int:
    """The longest trace line the header can format, plus the NUL."""
    time = 22
    names = [_byte_len(t.name) for t in low.transitions] or [0]
    values = sum(1 + _byte_len(v.name) + 1 + 22 for v in low.variables)
    event = time + 10 + max(names) + values
    warn = time + 6 + max(names) + 1 + max([_byte_len(m) for m in low.warn_messages] or [0])
    place_names = [_byte_len(p.name) for p in low.places] or [0]
    errors = max([_byte_len(m) for m in low.fail_messages] or [0]) + max(names) + 16
    errors = max(errors, max([_byte_len(v.name) for v in low.variables] or [0]) + max(names) + 20,
                 max(place_names) + 30, _byte_len(zeno_message()) + 8)
    end = time + 12 + errors
    in_flight = 7 + sum(2 + n + 22 for n in names)
    marking = time + 9 + sum(2 + n + 10 for n in place_names) + in_flight
    return max(event, warn, end, marking, 64) + 1


def _int_type(limit: int, signed: bool = False) -> str:
    for bits in (8, 16, 32):
        if limit < 2 ** (bits - (1 if signed else 0)):
            return f"{'' if signed else 'u'}int{bits}_t"
    return "int64_t" if signed else "uint64_t"


def header_context(low: Program) -> dict:
    n, N = low.base, low.base.upper()
    typed = [p for p in low.places if p.record]
    record_ids = {r.name: i for i, r in enumerate(low.records)}
    field_types = {"int": "int64_t", "fixed": "int64_t", "bool": "bool"}
    enum_sizes = [len(e.members) for e in low.enums]
    records = []
    for r in low.records:
        fields = [dict(c=f[1], name=c_comment(f[0]), name_c=c_string(f[0]), kind=f[2], enum=f[3],
                       members=enum_sizes[f[3]] if f[2] == "enum" else 0,
                       type=field_types.get(f[2]) or _int_type(max(enum_sizes[f[3]] if f[3] >= 0 else 1, 1)))
                  for f in r.fields]
        records.append(dict(c=r.c_name, name=c_comment(r.name), id=record_ids[r.name], fields=fields,
                            slots=max(1, r.slots), pool=max(1, r.pool)))
    pre, post, inhibit = _sparse(low, "inputs"), _sparse(low, "outputs"), _sparse(low, "inhibitors")
    unproven = low.limits.unproven()
    return dict(
        n=n, N=N, version=__version__, model_name=c_comment(low.name),
        sources=[(c_comment(path), sha) for path, sha in low.sources],
        precision=low.precision, scale=low.scale, max_events=MAX_EVENTS_PER_INSTANT,
        place_count=len(low.places), transition_count=len(low.transitions), var_count=len(low.variables),
        var_array=max(1, len(low.variables)), place_array=max(1, len(low.places)),
        transition_array=max(1, len(low.transitions)), slot_array=max(1, len(low.slots)),
        line_max=line_max(low), errors=list(enumerate(_ERRORS, 1)),
        counter_type=f"uint{low.limits.counter_bits}_t", counter_max=low.limits.counter_max,
        counter_note=_counter_note(low, unproven),
        max_capacity=max([p.capacity for p in typed] or [0]),
        places=[dict(index=p.index, c=p.c_name, comment=_place_comment(p), name=c_string(p.name),
                     record=record_ids.get(p.record, -1), capacity=p.capacity, offset=p.offset, m0=p.m0,
                     typed=bool(p.record), record_c=_record_c(low, p.record)) for p in low.places],
        used_records=sorted({_record_c(low, p.record) for p in typed}),
        typed_places=[dict(index=p.index, c=p.c_name, name=c_string(p.name), record_c=_record_c(low, p.record),
                           comment=_place_comment(p)) for p in typed],
        initial_tokens=[dict(place=p.index, record_c=_record_c(low, p.record),
                             init=initialiser(low, p.record, tok), comment=c_comment(p.name))
                        for p in typed for tok in p.m0_tokens],
        transitions=[dict(index=t.index, c=t.c_name, name=c_string(t.name), comment=_t_comment(t),
                          priority=t.priority, ft=str(t.firing_time) if -2 ** 31 < t.firing_time < 2 ** 31 else c_int64(t.firing_time), clock=int(t.clock),
                          **_logic_flags(low, t))
                     for t in low.transitions],
        pre=pre, post=post, inhibit=inhibit,
        scan=", ".join(str(i) for i in low.scan_order) or "0",
        variables=[dict(index=v.index, c=v.c_name, name=c_string(v.name), comment=c_comment(v.name),
                        kind={"int": 0, "fixed": 1, "bool": 2, "enum": 3}[v.kind], enum=v.enum,
                        init=c_int64(v.initial), line=v.line) for v in low.variables],
        enums=[dict(c=e.c_name, members=[(m_c, i, c_comment(m), c_string(m)) for i, (m, m_c) in enumerate(e.members)])
               for e in low.enums],
        enum_offsets=_enum_offsets(low),
        enum_names=[c_string(m) for e in low.enums for m, _ in e.members] or ['""'],
        records=records, slot_local=", ".join(str(s.local) for s in low.slots) or "0",
        inputs=[p.index for p in low.places if p.is_input],
        warn_messages=[c_string(m) for m in low.warn_messages] or ['""'],
        fail_messages=[c_string(m) for m in low.fail_messages] or ['""'],
        zeno=c_string(zeno_message()),
        logic=[block for t in range(len(low.transitions)) for block in transition_functions(low, t, n)],
        cost=_cost(low, pre, inhibit),
        weight_type=_int_type(max([e.weight for t in low.transitions for e in t.inputs + t.outputs]
                                  + [w for t in low.transitions for _, w in t.inhibitors] + [1])),
        slot_type=_int_type(len(low.slots) + 1, signed=True),
        start_type=_int_type(max(pre["total"], post["total"], inhibit["total"], len(low.slots), 1)),
        cap_type=_int_type(max([p.capacity + p.offset for p in low.places] + [p.m0 for p in low.places] + [1])),
        ft_type="int32_t" if all(-2 ** 31 <= t.firing_time < 2 ** 31 for t in low.transitions) else "int64_t",
        prio_type=_int_type(max([abs(t.priority) for t in low.transitions] + [1]) + 1, signed=True),
        index_type=_int_type(max(len(low.places), len(low.transitions), len(low.slots), 1) + 1),
    )


def _logic_flags(low: Program, t) -> dict:
    body = low.logic[t.logic] if t.logic >= 0 else None
    return dict(has_try=bool(body and body.has_try), has_start=bool(body and body.on_start),
                has_ft=bool(body and body.firing_time is not None), has_complete=bool(body and body.on_complete))


def _counter_note(low: Program, unproven) -> str:
    if unproven:
        listed = ", ".join(c_comment(p) for p in unproven[:12]) + (" ..." if len(unproven) > 12 else "")
        return (f"uint{low.limits.counter_bits}_t, checked on every deposit: no bound proven for "
                f"{len(unproven)} place(s): {listed}")
    return f"uint{low.limits.counter_bits}_t (every place has a proven bound), still checked on every deposit"


def _record_c(low: Program, record: str | None) -> str:
    return next((r.c_name for r in low.records if r.name == record), "")


def _place_comment(p) -> str:
    kind = f", {c_comment(p.record)} queue of {p.capacity}" if p.record else ""
    line = f" (line {p.line})" if p.line else ""
    return f"{c_comment(p.name)}{line}{kind}, {p.bound_note()}"


def _t_comment(t) -> str:
    line = f" (line {t.line})" if t.line else ""
    return f"{c_comment(t.name)}{line}"


def _sparse(low: Program, which: str) -> dict:
    """A sparse table: one row per transition, start offsets, flat entries."""
    starts, rows, total = [], [], 0
    for t in low.transitions:
        entries = getattr(t, which)
        starts.append(total)
        if which == "inputs":
            cells = [f"{{{e.place}, {e.weight}u, {e.select}, {e.keep}}}" for e in entries]
        elif which == "outputs":
            cells = [f"{{{e.place}, {e.weight}u, {e.slot}}}" for e in entries]
        else:
            cells = [f"{{{p}, {w}u}}" for p, w in entries]
        rows.append(dict(cells=", ".join(cells), comment=_t_comment(t), empty=not cells))
        total += len(cells)
    starts.append(total)
    return dict(starts=", ".join(map(str, starts)), rows=rows, total=total, max_row=max([len(getattr(t, which)) for t in low.transitions] or [0]))


def _enum_offsets(low: Program) -> str:
    offsets, total = [], 0
    for e in low.enums:
        offsets.append(total)
        total += len(e.members)
    return ", ".join(map(str, offsets)) or "0"


def _cost(low: Program, pre: dict, inhibit: dict) -> dict:
    t_count = len(low.transitions)
    capacity = max([p.capacity for p in low.places] or [0])
    selects = max([len(b.selects) for b in low.logic] or [0])
    per_scan = t_count * (pre["max_row"] + inhibit["max_row"] + selects * capacity)
    return dict(per_scan=per_scan, per_event=per_scan + t_count, transitions=t_count, capacity=capacity,
                selects=selects)


def initialiser(low: Program, record: str, raw: tuple[int, ...]) -> str:
    """A C99 initialiser for one token of `record` (raw field values)."""
    rec = next(r for r in low.records if r.name == record)
    enums = low.enums
    cells = []
    for (name, c_field, kind, enum), value in zip(rec.fields, raw):
        if kind == "enum":
            cells.append(f"{low.base.upper()}_{enums[enum].c_name}_{enums[enum].members[value][1]}")
        elif kind == "bool":
            cells.append("true" if value else "false")
        else:
            cells.append(c_int64(value))
    return "{" + ", ".join(cells) + "}"


def render_header(low: Program, env: jinja2.Environment) -> str:
    return env.get_template("controller.h.j2").render(**header_context(low))


def render_trace_program(low: Program, env: jinja2.Environment) -> str:
    return env.get_template("trace.c.j2").render(**header_context(low))


@dataclass(frozen=True)
class CTokenSpelling:
    """How the generated header spells one typed place's API (for firmware
    generators such as firmware/csv2c.py)."""

    state_type: str
    record_type: str
    push_function: str
    low: Program
    record: str

    def initialiser(self, token) -> str:
        return initialiser(self.low, self.record, raw_token(enum_indices(self.low), token))


def c_token_spelling(low: Program, place: str) -> CTokenSpelling:
    row = next((p for p in low.places if p.name == place and p.record), None)
    if row is None:
        raise error(f"'{place}' is not a typed place of {low.name}")
    record = next(r for r in low.records if r.name == row.record)
    return CTokenSpelling(f"{low.base}_state", f"{low.base}_{record.c_name}", f"{low.base}_push_{row.c_name}",
                          low, row.record)
