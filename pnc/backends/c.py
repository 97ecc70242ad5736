"""The C99 header and the C trace program: the IR's tables, the shared logic
bodies, and pnc's C engine (pnc/runtime/pnc_engine.h/.c) verbatim.

templates/controller.h.j2 and trace.c.j2 lay out what this module computes:
every identifier comes from the IR (mangled by pnc.ir.names), every string
goes through `c_string`, every comment through `c_comment`, and every table
gets the narrowest integer type its values need.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import NamedTuple

import jinja2

from pnc.backends.build_id import ZERO as ZERO_BUILD_ID
from pnc.backends.c_engine import header_defines, header_undefs
from pnc.backends.c_logic import CBody, body_functions, c_int64, c_int_type, c_signed_bits, firing_time_high
from pnc.backends.targets import TARGETS
from pnc.errors import error
from pnc.ir.limits import MAX_EVENTS_PER_INSTANT

#: tick's work per call by default (units: a candidate examined, a start, a completion): on an ATmega328P
#: at 16 MHz the humanoid's worst call stays under 1 ms with it (bench/avr_step.py, docs/firmware.md)
TICK_WORK = 14
from pnc.ir.lower import enum_indices, raw_token
from pnc.ir.names import c_comment, c_string
from pnc.ir.program import Program
from pnc.ir.text import ticks_to_text
from pnc.model.evaluate import INT64_MAX, INT64_MIN
from pnc.resources import data_dir
from pnc.version import __version__

#: a C99 compiler need not accept longer string literals (-Woverlength-strings)
STRING_CHUNK = 4000
#: the longest firing time a 32-bit kept completion holds (<N>_TIME_BITS 32: ticks after the clock's epoch)
LONGEST_32BIT_TIME = 2**31 - 1
_KINDS = {"int": 0, "fixed": 1, "bool": 2, "enum": 3}
#: how the engine reads a constant table of each type (from flash on an AVR)
_READ = {"uint8_t": "PNC_R8", "uint16_t": "PNC_R16", "uint32_t": "PNC_R32", "int64_t": "PNC_R64"}


def runtime_file(name: str) -> str:
    return (data_dir("runtime") / name).read_text(encoding="utf-8")


def _list(values, per_line: int = 16) -> str:
    """Numbers for a C initialiser, `per_line` to a line (never empty: C has no empty initialiser)."""
    items = [str(v) for v in values] or ["0"]
    return ",\n    ".join(", ".join(items[i:i + per_line]) for i in range(0, len(items), per_line))


def _unsigned(limit: int) -> str:
    return c_int_type(0, max(limit, 0))


def _offsets(lists) -> tuple[list[int], list[int]]:
    """A CSR table: the start of each list (and the end of the last), and the flat entries."""
    first, flat = [], []
    for items in lists:
        first.append(len(flat))
        flat.extend(items)
    first.append(len(flat))
    return first, flat


# --------------------------------------------------------------------------
# Slots: persistent ones have their own cell, the others share scratch cells


def slot_cells(program: Program) -> tuple[dict[int, int], dict[str, int]]:
    """Global slot -> cell index in its record's slot array; record -> cells."""
    cells: dict[int, int] = {}
    persistent: dict[str, int] = {}
    for i, slot in enumerate(program.slots):
        if slot.persistent:
            cells[i] = persistent.get(slot.record, 0)
            persistent[slot.record] = cells[i] + 1
    scratch: dict[str, int] = {}
    for t in program.transitions:
        used: dict[str, int] = {}
        for i, slot in enumerate(program.slots):
            if slot.transition == t.index and not slot.persistent:
                cells[i] = persistent.get(slot.record, 0) + used.get(slot.record, 0)
                used[slot.record] = used.get(slot.record, 0) + 1
        for record, count in used.items():
            scratch[record] = max(scratch.get(record, 0), count)
    totals = {r.name: persistent.get(r.name, 0) + scratch.get(r.name, 0) for r in program.records}
    return cells, totals


def var_storage(program: Program) -> list[tuple[int, int]]:
    """Per variable: the width of the array that holds it and its index there: its proven range's, or wider
    where that lets instances of a logic body share one C function (_share_widths)."""
    bits = _share_widths(program, [c_signed_bits(*v.range) for v in program.variables])
    counts: dict[int, int] = {}
    where = []
    for width in bits:
        where.append((width, counts.get(width, 0)))
        counts[width] = counts.get(width, 0) + 1
    return where


def _share_widths(program: Program, bits: list[int]) -> list[int]:
    """The instances of a body whose variables are all as narrow or narrower than those of a bigger group of
    its instances join that group (widened to its widths): one C function less for a few bytes of RAM.  The
    humanoid's TR.alpha (16 bits where the other angles have 32) and TRa_n, TRa_k (8 where the others have
    16) made seven one-instance copies of the axis's bodies, 1.1 KB of Cortex-M3 flash, for 4 B of state.
    Instances of other widths (a body shared by `goal == angle` and `k == n`) stay apart."""
    changed = True
    while changed:  # widening a variable may let another body's instances join: until nothing moves
        changed = False
        for body in program.logic:
            var_params = [k for k, kind in enumerate(body.params) if kind == "var"]
            groups: dict[tuple[int, ...], list[tuple[int, ...]]] = {}
            for row in body.rows:
                groups.setdefault(tuple(bits[row[k]] for k in var_params), []).append(row)
            for widths, rows in sorted(groups.items(), key=lambda g: len(g[1])):
                wider = [w for w, r in groups.items() if len(r) > len(rows) and w != widths
                         and all(a <= b for a, b in zip(widths, w))]
                if not wider:
                    continue
                into = max(wider, key=lambda w: len(groups[w]))
                for row in rows:
                    for k, width in zip(var_params, into):
                        bits[row[k]] = max(bits[row[k]], width)
                changed = True
                break
    return bits


def _var_global_order(storage) -> list[int]:
    """The variables by array (8 bits first) and index there: var_global[base of the array + index] = the variable."""
    return sorted(range(len(storage)), key=lambda v: storage[v])


def _var_global_bases(storage) -> dict[int, int]:
    """Where each array's variables start in var_global."""
    return {bits: sum(1 for b, _ in storage if b < bits) for bits in (8, 16, 32, 64)}


def _c_bodies(program: Program, prefix: str, cells: dict[int, int], storage) -> list[CBody]:
    """The C bodies: an IR body's instances, split by the widths of their variables."""
    records = {r.name: r.c_name for r in program.records}
    bases = _var_global_bases(storage)
    bodies: list[CBody] = []
    for body in program.logic:
        slot_params = [k for k, kind in enumerate(body.params) if kind == "slot"]
        var_params = [k for k, kind in enumerate(body.params) if kind == "var"]
        groups: dict[tuple[int, ...], list[int]] = {}
        for i, row in enumerate(body.rows):
            groups.setdefault(tuple(storage[row[k]][0] for k in var_params), []).append(i)
        for widths, members in groups.items():
            rows = tuple(tuple(cells[v] if k in slot_params else storage[v][1] if k in var_params else v
                               for k, v in enumerate(body.rows[i]))
                         for i in members)
            slot_records = {k: records[program.slots[body.rows[members[0]][k]].record] for k in slot_params}
            bodies.append(CBody(len(bodies), body, tuple(body.instances[i] for i in members), rows, slot_records,
                                dict(zip(var_params, widths)), {k: bases[bits] for k, bits in zip(var_params, widths)},
                                prefix))
    return bodies


# --------------------------------------------------------------------------
# The context


def header_context(program: Program) -> dict:
    n, N = program.base, program.base.upper()
    cells, slot_totals = slot_cells(program)
    storage = var_storage(program)
    bodies = _c_bodies(program, n, cells, storage)
    typed = [p for p in program.places if p.record]
    queue_of = {p.index: q for q, p in enumerate(typed)}
    record_ids = {r.name: i for i, r in enumerate(program.records)}
    context = dict(
        n=n, N=N, version=__version__, model_name=c_comment(program.name),
        sources=[(c_comment(path), sha) for path, sha in program.sources],
        precision=program.precision, scale=program.scale, max_events=MAX_EVENTS_PER_INSTANT, tick_work=TICK_WORK,
        place_count=len(program.places), transition_count=len(program.transitions),
        var_count=len(program.variables), counter_max=program.limits.counter_max,
        counter_type=f"uint{program.limits.counter_bits}_t", counter_note=_counter_note(program),
        places=[dict(index=p.index, c=p.c_name, comment=_place_comment(p)) for p in program.places],
        transitions=[dict(index=t.index, c=t.c_name, comment=_t_comment(t)) for t in program.transitions],
        variables=[dict(index=v.index, c=v.c_name, comment=c_comment(v.name)) for v in program.variables],
        enums=[dict(c=e.c_name, members=[(m_c, i, c_comment(m)) for i, (m, m_c) in enumerate(e.members)])
               for e in program.enums],
        records=_records(program, slot_totals),
        typed_places=[dict(index=p.index, c=p.c_name, record_c=program.record(p.record).c_name,
                           capacity=p.capacity, comment=_place_comment(p)) for p in typed],
        read=_READ,
        gpensim=_gpensim(program),
        random=program.draws,
        arrays=_arrays(program),
        var_bases=_var_global_bases(storage),
        var_arrays=[(bits, sum(1 for b, _ in storage if b == bits)) for bits in (8, 16, 32, 64)
                    if any(b == bits for b, _ in storage)],
        var_global=_list(_var_global_order(storage)),
        io=_io(program, storage),
    )
    context.update(_structure(program, queue_of, record_ids, cells, bodies, storage))
    context.update(_queue_index(program, typed))
    ranged = {r["c"]: [f for f in r["fields"] if f["ranged"]] for r in context["records"]}
    for p in context["typed_places"]:
        p["ranged"] = bool(ranged[p["record_c"]])
    # one range check per record type that a push function takes, shared by its places' push functions
    pushed = dict.fromkeys(p["record_c"] for p in context["typed_places"] if p["ranged"])
    context["range_checks"] = [dict(record_c=c, fields=ranged[c]) for c in pushed]
    # the typed input places take commands from interrupts through the inbox
    posted = [p for p in context["typed_places"] if p["index"] in context["inputs"]]
    context["inbox"] = dict(places=posted, records=list(dict.fromkeys(p["record_c"] for p in posted))) \
        if posted else None
    context.update(_trace_tables(program))
    context.update(_logic(program, bodies))
    context["cost"] = _cost(program, context)
    context["pnc_defines"], context["pnc_undefs"] = header_defines(context), header_undefs(context)
    return context


_ARRAY_BASES = {"list": 0, "randi": 1, "unifrnd": 2, "rand": 3, "randn": 4, "normrnd": 5, "exprnd": 6}
_ARRAY_STEPS = {"sort": 1, "reverse": 2, "shuffle": 3}


def _arrays(program: Program) -> dict | None:
    """The arrays' tables (pnc_engine.c's init_arrays reads them), or None: the model has none."""
    if not program.arrays:
        return None
    first, base, args, listed, steps = [0], [], [], [], []
    width = max(len(a.stages) - 1 for a in program.arrays) or 1
    for a in program.arrays:
        first.append(first[-1] + a.length)
        head = a.stages[0]
        if head[0] == "list":
            base.append(0)
            args += [len(listed), 0]
            listed += list(head[1])
        else:
            base.append(_ARRAY_BASES[head[1]])
            args += (list(head[2]) + [0, 0])[:2]
        own = [_ARRAY_STEPS[stage[0]] for stage in a.stages[1:]]
        steps += own + [0] * (width - len(own))
    return dict(count=len(program.arrays), total=first[-1], first=_list(f"{v}u" for v in first), base=_list(base),
                args=_list(f"INT64_C({v})" for v in args), list=_list(f"INT64_C({v})" for v in listed or [0]),
                list_count=max(len(listed), 1), steps=width, step=_list(steps))


def _double_bits(value: float) -> str:
    return f"0x{struct.unpack('<Q', struct.pack('<d', value))[0]:016X}"


def _gpensim(program: Program) -> dict | None:
    """GPenSIM's loop parameters for the C engine: its doubles as their bits (the engine adds them in
    integer arithmetic), priorities as their rank among the model's priorities."""
    policy = program.policy
    if not policy.gpensim:
        return None
    levels = sorted({t.priority for t in program.transitions})
    return dict(step=_double_bits(policy.clock_step), step_text=repr(policy.clock_step),
                start=_double_bits(policy.start_seconds), start_text=repr(policy.start_seconds),
                start_ticks=policy.start_at, max_loop_c=f"{policy.max_loop}u", prioritised=policy.prioritised,
                priority_class=_list(levels.index(t.priority) for t in program.transitions),
                dynamic_priority=bool(policy.priority_vars),
                priority_var=_list(v + 1 for v in policy.priority_vars),
                priority_fixed=_list(f"INT64_C({t.priority})" for t in program.transitions),
                name_order=_list(policy.name_order))


def _field_type(kind: str, low: int, high: int) -> str:
    """A token field's C type: the narrowest its declared range allows (enums by their members)."""
    if kind == "bool":
        return "bool"
    return _unsigned(high) if kind == "enum" else f"int{c_signed_bits(low, high)}_t"


def _records(program: Program, slot_totals: dict[str, int]) -> list[dict]:
    enum_sizes = [len(e.members) for e in program.enums]
    rows, first = [], 0
    for i, r in enumerate(program.records):
        fields = [dict(c=f[1], name=c_comment(f[0]), name_c=c_string(f[0]), kind=f[2], enum=f[3],
                       members=enum_sizes[f[3]] if f[2] == "enum" else 0,
                       type="uint32_t" if r.is_time(k) else _field_type(f[2], *span), time=r.is_time(k),
                       ranged=(f[2] in ("int", "fixed") and span != (INT64_MIN, INT64_MAX) and not r.is_time(k))
                       or (f[2] == "enum" and enum_sizes[f[3]] < 1 << (8 * _C_SIZES[_unsigned(span[1])])),
                       low=c_int64(span[0]), high=c_int64(span[1]))
                  for k, (f, span) in enumerate(zip(r.fields, r.ranges))]
        pool = max(1, r.pool)
        kinds = {f[2] == "bool" for f in r.fields}
        rows.append(dict(c=r.c_name, name=c_comment(r.name), id=i, fields=fields, pool=pool,
                         values=kinds == {True, False},   # a colour set with value fields: its merge is masked
                         slots=max(1, slot_totals.get(r.name, 0)), first_cell=first))
        first += pool
    return rows


def _initial_marking(program: Program) -> dict:
    """The untyped places' initial marking, dense (a count per place) or sparse (the marked places and their
    counts), whichever takes less flash: a robot's net marks a few places of many."""
    m0 = [0 if p.record else p.m0 for p in program.places]
    marked = [p for p, count in enumerate(m0) if count]
    place_bytes, count_bytes = _C_SIZES[_unsigned(len(m0))], program.limits.counter_bits // 8
    sparse = len(marked) * (place_bytes + count_bytes) < len(m0) * count_bytes
    return dict(m0=_list(m0), m0_sparse=sparse, m0_marked=len(marked), m0_place=_list(marked),
                m0_count=_list(m0[p] for p in marked))


class _RelativeLists(NamedTuple):
    """Lists of numbers, each stored as a pattern (its numbers less the lowest) plus that lowest one, the base:
    the instances of one module template read the same pattern of transitions, so it is stored once."""
    of: list[int]      # per list: its pattern
    base: list[int]    # per list: its lowest number (0 for an empty list)
    first: list[int]   # per pattern: its first entry in flat (and the end of the last)
    flat: list[int]

    def tables(self) -> dict:
        return dict(of=_list(self.of), base=_list(self.base), first=_list(self.first), flat=_list(self.flat),
                    patterns=len(self.first) - 1, pattern_type=_unsigned(len(self.first) - 1))


def _relative_lists(lists) -> _RelativeLists:
    index: dict[tuple[int, ...], int] = {}
    of, base = [], []
    for items in lists:
        low = min(items, default=0)
        of.append(index.setdefault(tuple(i - low for i in items), len(index)))
        base.append(low)
    first, flat = _offsets(index)
    return _RelativeLists(of, base, first, flat)


class _Shape(NamedTuple):
    """What identical transitions share, with places relative to each one's base: the instances of one
    module template differ only by where their places start, so their arcs are stored once."""
    arcs: tuple[tuple[int, int, int], ...]   # (place - base, weight, extra): inputs, inhibitors, outputs
    inputs: int
    inhibitors: int
    body: int                                # its logic body (the largest number of its table's type: none)


class _Shapes(NamedTuple):
    table: list[_Shape]   # the distinct shapes, in order of first use
    of: list[int]         # per transition: its shape
    base: list[int]       # per transition: the place its arcs' places count from (the lowest of them)


def _arc_shapes(program: Program, cells, body_of, no_body: int) -> _Shapes:
    """Every transition's arcs as a shared shape plus a place base (see _Shape); `no_body`: a shape without logic."""
    index: dict[_Shape, int] = {}
    of, base = [], []
    for t in program.transitions:
        body = program.logic[t.logic] if t.logic >= 0 else None
        row = body.rows[t.row] if body else ()
        select_index = {row[s.slot]: j for j, s in enumerate(body.selects)} if body else {}
        arcs = [(i.place, i.weight,
                 0x80 | select_index[i.select] if i.select >= 0 else (cells[i.keep] if i.keep >= 0 else 255))
                for i in t.inputs]
        arcs += [(p, 1, w) for p, w in t.inhibitors]  # an inhibitor has no token: its weight goes there
        arcs += [(o.place, o.weight, cells[o.slot] if o.slot >= 0 else 255) for o in t.outputs]
        low = min((p for p, _, _ in arcs), default=0)
        shape = _Shape(tuple((p - low, w, x) for p, w, x in arcs), len(t.inputs), len(t.inhibitors),
                       body_of.get(t.index, no_body))
        of.append(index.setdefault(shape, len(index)))
        base.append(low)
    return _Shapes(list(index), of, base)


def _io(program: Program, storage) -> dict | None:
    """The inputs and outputs (docs/firmware.md, "Inputs and outputs"): where each is stored, its raw range, and
    which inputs follow which outputs (the ideal plant); None when the model declares neither."""
    if not program.inputs and not program.outputs:
        return None
    out_number = {v.index: k for k, v in enumerate(program.outputs)}

    def row(k: int, v) -> dict:
        bits, at = storage[v.index]
        low, high = (v.low, v.high) if v.kind in ("int", "fixed") and v.low is not None else v.range
        return dict(k=k, c=v.c_name, var=v.index, where=f"v{bits}[{at}]", ctype=f"int{bits}_t", kind=v.kind,
                    low=c_int64(low), high=c_int64(high), comment=c_comment(_io_note(program, v, low, high)))

    inputs = [row(k, v) for k, v in enumerate(program.inputs)]
    for i, v in zip(inputs, program.inputs, strict=True):
        i["follows"] = out_number.get(v.follows, -1)
    outputs = [row(k, v) for k, v in enumerate(program.outputs)]
    for o in outputs:
        o["followers"] = [i for i in inputs if i["follows"] == o["k"]]
    return dict(inputs=inputs, outputs=outputs,
                var_output=_list(out_number.get(v.index, 255) for v in program.variables))


def _io_note(program: Program, v, low: int, high: int) -> str:
    """`HN.alpha: fixed -70.000 .. 70.000 °, raw x 1000`: what a driver needs to know of one input or output."""
    def text(raw: int) -> str:
        return ticks_to_text(raw, program.precision) if v.kind == "fixed" else str(raw)

    unit = (v.unit or "").replace("°", "deg")  # C comments are ASCII
    note = f"{v.name}: {v.kind} {text(low)} .. {text(high)}" + (f" {unit}" if unit else "")
    if v.kind == "fixed":
        note += f", raw = value x {program.scale}"
    if v.follows >= 0:
        note += f"; follows {program.variables[v.follows].name}"
    return note


def _queue_index(program: Program, typed) -> dict:
    """The queue index (pnc.ir.index): per queue its first cell number in the state's first_of (0xFFFF:
    not indexed) and its number of keys; per indexed queue, the field its key is read from."""
    bases, base = [], 0
    for p in typed:
        bases.append(base if p.index_field >= 0 else 0xFFFF)
        base += p.index_keys
    record_ids = {r.name: i for i, r in enumerate(program.records)}
    keyed = [dict(queue=q, record_c=program.record(p.record).c_name, record_id=record_ids[p.record],
                  field_c=program.record(p.record).fields[p.index_field][1],
                  comment=f"{c_comment(p.name)}: {c_comment(program.record(p.record).fields[p.index_field][0])}")
             for q, p in enumerate(typed) if p.index_field >= 0]
    return dict(index_cells=base, queue_index=_list(bases), queue_keys=_list(p.index_keys for p in typed),
                keyed_queues=keyed)


def _structure(program: Program, queue_of, record_ids, cells, bodies, storage) -> dict:
    """The net's tables: arcs, readers, queues, in flight, clock."""
    rank = {t: r for r, t in enumerate(program.scan_order)}
    body_of = {t: b.index for b in bodies for t in b.instances}
    shapes = _arc_shapes(program, cells, body_of, _no(len(bodies)))
    places = [p for shape in shapes.table for p, _, _ in shape.arcs]
    weights = [w for shape in shapes.table for _, w, _ in shape.arcs]
    tokens = [x for shape in shapes.table for _, _, x in shape.arcs]
    arc_rows = _offsets([shape.arcs for shape in shapes.table])[0]
    place_readers = _relative_lists([[rank[t] for t in p.readers] for p in program.places])
    var_readers = _relative_lists([[rank[t] for t in v.readers] for v in program.variables])
    clocks = [t.index for t in program.transitions if t.clock]
    total_cells = sum(max(1, r.pool) for r in program.records)
    offsets = max(len(places), len(place_readers.flat), len(var_readers.flat), 1)
    identity = list(program.scan_order) == list(range(len(program.transitions)))
    typed = [p for p in program.places if p.record]
    return dict(
        identity_scan=identity, scan=_list(program.scan_order), rank=_list(rank[t] for t in range(len(rank))),
        rank_type=_unsigned(len(program.transitions)), transition_type=_unsigned(len(program.transitions)),
        place_type=_unsigned(len(program.places)), var_type=_unsigned(len(program.variables)),
        offset_type=_unsigned(offsets), cell_type=_unsigned(total_cells + 1),
        no_cell=_max_of(_unsigned(total_cells + 1)),
        arc_rows=[dict(comment=_t_comment(t), shape=shapes.of[t.index]) for t in program.transitions],
        shape_type=_unsigned(len(shapes.table)), shape_count=len(shapes.table),
        arc_base=_list(shapes.base), arc_inputs=_list(shape.inputs for shape in shapes.table),
        arc_inhibitors=_list(shape.inhibitors for shape in shapes.table),
        shape_body=_list(shape.body for shape in shapes.table), body_type=_unsigned(len(bodies)),
        arc_place=_list(places), unit_weights=all(w == 1 for w in weights),
        weight_type=_unsigned(max(weights + [1])), arc_weight=_list(weights), arc_extra=_list(tokens),
        extra_type=_unsigned(max(tokens + [0])),
        has_extra=bool(typed) or any(t.inhibitors for t in program.transitions),
        arc_first=_list(arc_rows),
        place_readers=place_readers.tables(), var_readers=var_readers.tables(),
        **_initial_marking(program),
        inputs=[p.index for p in program.places if p.is_input],
        queues=len(typed), place_queue=_list(queue_of.get(p.index, 255) for p in program.places),
        typed_record=_list(record_ids[p.record] for p in typed),
        output_tokens=any(t.output >= 0 for t in program.transitions),
        output_record=_list(record_ids[program.slots[t.output].record] if t.output >= 0 else 255
                            for t in program.transitions),
        output_cell=_list(cells[t.output] if t.output >= 0 else 0 for t in program.transitions),
        output_cell_type=_unsigned(max([cells[t.output] for t in program.transitions if t.output >= 0] + [0])),
        queue_capacity=_list(p.capacity for p in typed),
        total_cells=total_cells, in_flight=program.limits.in_flight,
        flying_type=_unsigned(program.limits.in_flight + 1),
        clocks=len(clocks), clock_transitions=_list(clocks),
        clock_slot_type=_unsigned(len(clocks)), no_clock=_max_of(_unsigned(len(clocks))),
        clock_of=_list(clocks.index(t.index) if t.clock else _no(len(clocks)) for t in program.transitions),
        selects=max([len(b.body.selects) for b in bodies] + [1]),
        initial_tokens=[dict(place=p.index, record_c=program.record(p.record).c_name,
                             init=initialiser(program, p.record, tok), comment=c_comment(p.name))
                        for p in typed for tok in p.m0_tokens],
        var_init=[(f"v{storage[v.index][0]}[{storage[v.index][1]}]", _narrow(c_int64(v.initial), storage[v.index][0]))
                  for v in program.variables if v.initial != 0],
    )


def _narrow(value: str, bits: int) -> str:
    return value if bits == 64 else f"(int{bits}_t){value}"


def _no(count: int) -> int:
    """The entry that means "none" in a table of indices below `count`: the largest number of the table's type
    (`_unsigned(count)`: 255 up to 255 indices, 65535 beyond), which no index reaches."""
    return int(_max_of(_unsigned(count)).rstrip("u"), 16)


def _max_of(c_type: str) -> str:
    return {"uint8_t": "0xFFu", "uint16_t": "0xFFFFu", "uint32_t": "0xFFFFFFFFu"}[c_type]


def _trace_tables(program: Program) -> dict:
    """The names and messages the trace prints, in string chunks (flash on an AVR)."""
    chunks: list[list[bytes]] = [[b""]]
    sizes = [1]
    position: dict[str, int] = {"": 0}

    def add(text: str) -> int:
        if text in position:
            return position[text]
        data = text.encode("utf-8")
        if sizes[-1] + len(data) + 1 > STRING_CHUNK:
            chunks.append([])
            sizes.append(0)
        offset = (len(chunks) - 1) * 8192 + sizes[-1]
        chunks[-1].append(data)
        sizes[-1] += len(data) + 1
        position[text] = offset
        return offset

    place_at = [add(p.name) for p in program.places]
    transition_at = [add(t.name) for t in program.transitions]
    var_at = [add(v.name) for v in program.variables]
    array_at = [add(a.name) for a in program.arrays]
    enum_at = [add(m) for e in program.enums for m, _ in e.members]
    enum_first, total = [], 0
    for e in program.enums:
        enum_first.append(total)
        total += len(e.members)
    warn_at = [add(m) for m in program.warn_messages]
    fail_at = [add(m) for m in program.fail_messages]
    return dict(
        name_chunks=[c_string("".join(piece.decode("utf-8") + "\0" for piece in chunk)) for chunk in chunks],
        place_name_at=_list(place_at), transition_name_at=_list(transition_at), var_name_at=_list(var_at),
        enum_name_at=_list(enum_at), enum_first=_list(enum_first), warn_at=_list(warn_at), fail_at=_list(fail_at),
        var_kind=_list(_KINDS[v.kind] for v in program.variables),
        array_name_at=_list(array_at),
        var_enum=_list(max(v.enum, 0) for v in program.variables),
    )


_C_SIZES = {f"{sign}int{bits}_t": bits // 8 for sign in ("", "u") for bits in (8, 16, 32, 64)}


def _logic(program: Program, bodies: list[CBody]) -> dict:
    functions, row_tables = [], []
    row_of = {t: i for b in bodies for i, t in enumerate(b.instances)}
    for body in bodies:
        note = _body_note(program, body)
        if body.has_params:
            types = body.field_types()
            # the widest fields first: a row then needs no padding between them
            order = sorted(range(len(types)), key=lambda k: -_C_SIZES[types[k]])
            names = body.column_names()
            fields = " ".join(f"{types[k]} {names[k]};" for k in order)
            rows = ",\n    ".join(
                "{" + ", ".join(_c_value(row[k], types[k]) for k in order) + "}"
                + f" /* {c_comment(program.transitions[t].name)} */" for row, t in zip(body.rows, body.instances))
            row_tables.append(dict(type=body.row_type, fields=fields, table=f"{body.row_type}s", rows=rows,
                                   count=len(body.rows), note=note))
        functions += body_functions(program, body, note)
    row_count = max([len(b.rows) for b in bodies] + [1])
    fts = [t.firing_time for t in program.transitions]
    overridden = {t for b in bodies if b.body.firing_time is not None for t in b.instances}
    longest = max([ft for t, ft in enumerate(fts) if t not in overridden]
                  + [firing_time_high(program, b) for b in bodies if b.body.firing_time is not None] + [0])
    return dict(
        long_ft=longest > LONGEST_32BIT_TIME,
        time32_targets=" || ".join(f"defined({t.predefined})" for t in TARGETS if t.time_bits == 32) or "0",
        row_tables=row_tables, functions=functions,
        row_of=_list(row_of.get(t.index, 0) for t in program.transitions), row_type=_unsigned(row_count),
        bodies=[dict(index=b.index, params=b.has_params, row_type=b.row_type, table=f"{b.row_type}s",
                     has_try=b.body.has_try, has_wake=b.body.wake is not None,
                     has_start=bool(b.body.on_start), has_ft=b.body.firing_time is not None,
                     has_complete=bool(b.body.on_complete)) for b in bodies],
        zero_ft=all(ft == 0 for ft in fts), ft=_list(c_int64(ft) for ft in fts),
        journal=max([_assigned_count(b.body) for b in bodies] + [1]),
        has_logic=bool(bodies),
    )


def _c_value(value: int, c_type: str) -> str:
    return c_int64(value) if c_type == "int64_t" else (f"{value}u" if c_type.startswith("u") else str(value))


def _assigned_count(body) -> int:
    from pnc.ir.lower import assigned

    return max(len(assigned(body.on_start)), len(assigned(body.on_complete)))


def _body_note(program: Program, body: CBody) -> str:
    first = program.transitions[body.instances[0]]
    more = len(body.instances) - 1
    line = f" (line {first.line})" if first.line else ""
    return c_comment(first.name) + (f" and {more} more" if more else "") + line


def _counter_note(program: Program) -> str:
    unproven = program.limits.unproven()
    bits = program.limits.counter_bits
    if unproven:
        listed = ", ".join(c_comment(p) for p in unproven[:12]) + (" ..." if len(unproven) > 12 else "")
        return f"uint{bits}_t, checked on every deposit: no bound proven for {len(unproven)} place(s): {listed}"
    return f"uint{bits}_t (every place has a proven bound), still checked on every deposit"


def _place_comment(p) -> str:
    kind = f", {c_comment(p.record)} queue of {p.capacity}" if p.record else ""
    line = f" (line {p.line})" if p.line else ""
    return f"{c_comment(p.name)}{line}{kind}, {p.bound_note()}"


def _t_comment(t) -> str:
    line = f" (line {t.line})" if t.line else ""
    return f"{c_comment(t.name)}{line}"


def _cost(program: Program, context: dict) -> dict:
    """The worst case of one event, for the header's comment."""
    place_marks = max([len(p.readers) for p in program.places] + [0])
    var_marks = max([len(v.readers) for v in program.variables] + [0])
    arcs = max([len(t.inputs) + len(t.inhibitors) + len(t.outputs) for t in program.transitions] + [0])
    capacity = max([p.capacity for p in program.places] + [0])
    indexed = sum(p.index_field >= 0 for p in program.places)
    return dict(arcs=arcs, place_marks=place_marks, var_marks=var_marks, capacity=capacity, indexed=indexed,
                selects=context["selects"], in_flight=context["in_flight"], transitions=len(program.transitions),
                clocks=context["clocks"])


def initialiser(program: Program, record: str, raw: tuple[int, ...]) -> str:
    """A C99 initialiser for one token of `record` (raw field values)."""
    rec = program.record(record)
    enums = program.enums
    cells = []
    for k, ((_name, _c_field, kind, enum), value) in enumerate(zip(rec.fields, raw)):
        if rec.is_time(k):
            cells.append(f"UINT32_C({value % 2 ** 32})")  # its low 32 bits of ticks (PNC(time_of) reads them)
        elif kind == "enum":
            cells.append(f"{program.base.upper()}_{enums[enum].c_name}_{enums[enum].members[value][1]}")
        elif kind == "bool":
            cells.append("true" if value else "false")
        else:
            cells.append(c_int64(value))
    return "{" + ", ".join(cells) + "}"


def render_header(program: Program, env: jinja2.Environment, build_id: str = ZERO_BUILD_ID) -> str:
    return env.get_template("controller.h.j2").render(
        engine_h=runtime_file("pnc_engine.h"), engine_c=runtime_file("pnc_engine.c"), build_id=build_id,
        **header_context(program))


def render_trace_program(program: Program, env: jinja2.Environment, build_id: str = ZERO_BUILD_ID) -> str:
    context = dict(header_context(program), build_id=build_id)
    used = {p.record for p in program.places if p.record}
    records, first = [], 0
    for r in context["records"]:
        held = program.records[r["id"]].name in used
        records.append(dict(r, used=held, first_field=first if held else 0))
        first += len(r["fields"]) if held else 0
    enum_first, total = [], 0
    for e in program.enums:
        enum_first.append(str(total))
        total += len(e.members)
    record_ids = {r.name: i for i, r in enumerate(program.records)}
    return env.get_template("trace.c.j2").render(**{
        **context, "records": records, "trace_h": runtime_file("pnc_trace.h"), "trace_c": runtime_file("pnc_trace.c"),
        "max_fields": max((len(r["fields"]) for r in records if r["used"]), default=1),
        "enum_names": [c_string(m) for e in program.enums for m, _ in e.members],
        "enum_first_list": ", ".join(enum_first) or "0",
        "place_record_list": ", ".join(str(record_ids.get(p.record, -1)) for p in program.places) or "0"})


@dataclass(frozen=True)
class CTokenSpelling:
    """How the generated header spells one typed place's API (for firmware
    generators such as firmware/csv2c.py)."""

    state_type: str
    record_type: str
    push_function: str
    program: Program
    record: str

    def initialiser(self, token) -> str:
        return initialiser(self.program, self.record, raw_token(enum_indices(self.program), token))


def c_token_spelling(program: Program, place: str) -> CTokenSpelling:
    row = next((p for p in program.places if p.name == place and p.record), None)
    if row is None:
        raise error(f"'{place}' is not a typed place of {program.name}")
    record = program.record(row.record)
    return CTokenSpelling(f"{program.base}_state", f"{program.base}_{record.c_name}",
                          f"{program.base}_push_{row.c_name}", program, row.record)
