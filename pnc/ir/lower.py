"""Lowering: a validated model + its proven bounds -> the IR (pnc.ir.program).

The pipeline position matters: bounds must be known before lowering, because
the analyser's proven bounds (passed in by pnc.pipeline, never fetched here)
choose the integer widths of the marking and the capacity of the token
queues (pnc.ir.limits.run_limits).  Names, rows, slots, the shared logic
bodies and the dependency lists are all computed here; the back ends only
format them.
"""

from __future__ import annotations

from pnc.errors import PncError
from pnc.ir.limits import Limits, run_limits
from pnc.ir.index import index_queues
from pnc.ir.logic import Names, lower_logic, share_bodies
from pnc.ir.names import Namer, c_identifier, python_identifier
from pnc.ir.ranges import Facts, declared_ranges, variable_ranges
from pnc.ir.program import (ArrayRow, EnumRow, InputRow, Logic, OutputRow, PlaceRow, Program, RecordRow, RunPolicy,
                            SetField, SetVar, SlotRow, TokenField, Tokens, TransitionRow, Var, VariableRow, When,
                            walk)
from pnc.model import Model, TokenValue
from pnc.model.arcs import ArcKind
from pnc.model.draws import array_interval
from pnc.model.gpensim import DEFAULT_MAX_LOOP, clock_step_seconds, seconds
from pnc.model.gpensim import scan_order as gpensim_scan_order
from pnc.model.interface import command_place, default_until, input_places, token_sources
from pnc.model.net import net_of

#: names the generated C API uses itself: a model element never gets them
C_API_WORDS = frozenset({"state", "init", "add_tokens", "set_trace", "run_until", "step", "on_complete",
                          "finish", "var", "format_var", "marking", "now", "count"})


def lower(model: Model, bounds: dict[str, int | None], base: str | None = None,
          in_flight: int | None = None, grow: bool = False) -> Program:
    """The model as the IR.  `bounds` and `in_flight` (the analyser's proven
    bounds and most firings in flight) must be known here: they choose the
    counter width, the queue capacities and the size of the in-flight list
    (`grow`: a simulation's, pnc.ir.limits.run_limits)."""
    return build(model, base, run_limits(model, bounds, in_flight, grow))


def run_policy(model: Model) -> RunPolicy:
    """The run-time rules the model asks for (`semantics` in its dynamics),
    with GPenSIM's numbers as pnc.model.gpensim defines them."""
    if model.dynamics.semantics != "gpensim":
        return RunPolicy()
    start = model.dynamics.start_at
    variables = {v.name: i for i, v in enumerate(model.variables)}
    changing = [model.priority_var(t.name) for t in model.transitions]
    dynamic = any(v is not None for v in changing)
    return RunPolicy("gpensim", clock_step_seconds(model), start, seconds(start, model.precision),
                     model.dynamics.max_loop or DEFAULT_MAX_LOOP,
                     dynamic or any(model.priority(t.name) for t in model.transitions),
                     tuple(-1 if v is None else variables[v] for v in changing) if dynamic else (),
                     tuple(gpensim_scan_order(model, by_name_only=True)) if dynamic else ())


def _scan_order(model: Model, transitions) -> tuple[int, ...]:
    """pnc's: priority, then index; GPenSIM's: priority, then name (pnc.model.gpensim.scan_order)."""
    if model.dynamics.semantics == "gpensim":
        index = {t.name: t.index for t in transitions}
        return tuple(index[model.transitions[i].name] for i in gpensim_scan_order(model))
    return tuple(sorted(range(len(transitions)), key=lambda i: (-transitions[i].priority, i)))


def _default_until(model: Model) -> int | None:
    """The stop time of a run given none; None: GPenSIM's MAX_LOOP loops."""
    if model.dynamics.semantics == "gpensim" and model.dynamics.stop_at is None:
        return None
    return default_until(model)


def build(model: Model, base: str | None, limits: Limits) -> Program:
    net = net_of(model)
    names = Names(model, {name: i for i, name in enumerate(net.places)},
                  {v.name: i for i, v in enumerate(model.variables)},
                  {(e.name, m): i for e in model.enums for i, m in enumerate(e.members)},
                  {(r.name, f.name): i for r in model.records for i, f in enumerate(r.fields)},
                  array_index={a.name: i for i, a in enumerate(model.arrays)})
    records = _record_rows(model)
    places = _place_rows(model, net, limits, names)
    slots: list[SlotRow] = []
    arcs, lowered = [], []
    for t, name in enumerate(net.transitions):
        slot_of, select_at = _select_slots(model, name, t, places, names, slots)
        arcs.append(_arcs(model, net, t, name, places, slot_of, select_at, slots))
        logic = model.logic_of(name)
        if logic is not None:
            lowered.append(lower_logic(names, t, logic, slot_of))
    bodies, where = share_bodies(lowered)
    slots = _mark_persistent(slots, arcs, bodies, where)
    reads = _start_condition_reads(net, arcs, bodies, where)
    place_readers = _readers(len(places), [r[0] for r in reads])
    var_readers = _readers(len(model.variables), [r[1] for r in reads])
    transitions = _transition_rows(model, net, arcs, bodies, where, place_readers, var_readers)
    places = tuple(PlaceRow(**{**p.__dict__, "readers": place_readers[p.index]}) for p in places)
    places, bodies = index_queues(places, records, [len(e.members) for e in _enum_rows(model)], bodies)
    field_ranges = _field_ranges(model)
    variables = _variable_rows(model, names, var_readers)
    ranges = variable_ranges(_facts(model, places, variables, field_ranges, limits), [
        (bodies[logic], bodies[logic].rows[row], {k: slots[v].record for k, v in enumerate(bodies[logic].rows[row])
                                                  if bodies[logic].params[k] == "slot"})
        for _, (logic, row) in sorted(where.items())], [v.initial for v in variables],
        _input_ranges(model, variables))
    variables = tuple(VariableRow(**{**v.__dict__, "range": r}) for v, r in zip(variables, ranges))
    return Program(
        name=model.name, base=c_identifier(base or model.name), python_class=_class_name(model.name),
        precision=model.precision, scale=model.tick_scale(), limits=limits, policy=run_policy(model),
        places=places, transitions=transitions,
        variables=variables,
        records=tuple(RecordRow(r.name, r.c_name, r.fields, sum(s.record == r.name for s in slots),
                                sum(p.capacity for p in places if p.record == r.name),
                                tuple(field_ranges[(r.name, i)] for i in range(len(r.fields))), r.clocks)
                 for r in records),
        enums=_enum_rows(model), logic=bodies, slots=tuple(slots),
        scan_order=_scan_order(model, transitions),
        warn_messages=tuple(names.warn_ids), fail_messages=tuple(names.fail_ids),
        default_until=_default_until(model), command_place=_command_place_or_none(model),
        sources=tuple((s.path, s.sha256) for s in model.sources), arrays=_array_rows(model))


def _array_rows(model: Model) -> tuple[ArrayRow, ...]:
    namer = Namer(c_identifier)
    enum_ids = {e.name: i for i, e in enumerate(model.enums)}
    return tuple(ArrayRow(i, a.name, namer(a.name), a.span.line, a.type.kind,
                          enum_ids.get(a.type.name, -1) if a.type.kind == "enum" else -1, a.length,
                          a.source.stages(), array_interval(a.source.stages(), model.tick_scale()))
                 for i, a in enumerate(model.arrays))


def raw_token(program_enums: dict[tuple[str, str], int], token: TokenValue) -> tuple[int, ...]:
    """A token's field values as raw ints (enum members by index)."""
    return tuple(program_enums[(v.enum, v.member)] if hasattr(v, "member") else int(v) for v in token.values)


def enum_indices(program: Program) -> dict[tuple[str, str], int]:
    return {(e.name, m): i for e in program.enums for i, (m, _) in enumerate(e.members)}


def _field_ranges(model: Model) -> dict[tuple[str, int], tuple[int, int]]:
    """(record, field index) -> the raw values a token's field can hold."""
    ranges = {}
    for r in model.records:
        for i, f in enumerate(r.fields):
            if f.type.kind == "enum":
                ranges[(r.name, i)] = (0, len(model.enum(f.type.name).members) - 1)
            elif f.type.kind == "bool":
                ranges[(r.name, i)] = (0, 1)
            elif f.low is not None:
                ranges[(r.name, i)] = (f.low, f.high)
            else:
                ranges[(r.name, i)] = (-(2 ** 63), 2 ** 63 - 1)
    return ranges


def _facts(model: Model, places, variables, field_ranges, limits: Limits) -> Facts:
    declared = declared_ranges(variables, [len(e.members) for e in model.enums])
    place_max = [p.capacity if p.record else (p.bound if p.bound is not None else limits.counter_max) for p in places]
    return Facts(model.tick_scale(), declared, [v.kind for v in variables], place_max, field_ranges,
                 tuple(array_interval(a.source.stages(), model.tick_scale()) for a in model.arrays))


def _command_place_or_none(model: Model) -> str | None:
    try:
        return command_place(model)
    except PncError:
        return None


#: the classes of the Python runtime (pnc/runtime/engine.py), which a generated module defines too
RUNTIME_CLASSES = frozenset({"Controller", "GpensimController", "Program", "Event", "APIError"})


def _class_name(name: str) -> str:
    ident = python_identifier(name)
    stem = ident[:1].upper() + ident[1:]
    stem = stem[:-len("Controller")] if stem.endswith("Controller") else stem
    chosen = stem + "Controller"
    return stem + "ModelController" if chosen in RUNTIME_CLASSES else chosen


# --------------------------------------------------------------------------
# Rows


def _enum_rows(model: Model) -> tuple[EnumRow, ...]:
    enum_namer = Namer(c_identifier)
    rows = []
    for enum in model.enums:
        member_namer = Namer(c_identifier)
        rows.append(EnumRow(enum.name, enum_namer(enum.name), tuple((m, member_namer(m)) for m in enum.members)))
    return tuple(rows)


def _record_rows(model: Model) -> list[RecordRow]:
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
        rows.append(RecordRow(record.name, c_name, fields, 0, 0, clocks=tuple(f.clock for f in record.fields)))
    return rows


def _place_rows(model: Model, net, limits: Limits, names: Names) -> list[PlaceRow]:
    namer = Namer(c_identifier)
    m0_tokens = {p: t for p, t in model.dynamics.m0 if not isinstance(t, int)}
    bounds = dict(limits.bounds)
    inputs = set(input_places(model))
    offsets: dict[str, int] = {}
    rows = []
    for i, place in enumerate(model.places):
        capacity = limits.capacity.get(place.name, 0)
        offset = offsets.get(place.token_type, 0) if place.token_type else 0
        if place.token_type:
            offsets[place.token_type] = offset + capacity
        tokens = tuple(tuple(names.raw(v) for v in t.values) for t in m0_tokens.get(place.name, ()))
        rows.append(PlaceRow(i, place.name, namer(place.name), place.span.line, place.token_type, capacity,
                             offset, int(net.m0[i]), tokens, bounds.get(place.name), place.name in inputs, ()))
    return rows


def _variable_rows(model: Model, names: Names, readers: list[tuple[int, ...]]) -> tuple[VariableRow, ...]:
    namer = Namer(c_identifier)
    enum_ids = {e.name: i for i, e in enumerate(model.enums)}

    def raw(value):
        return None if value is None else names.raw(value)

    index = {v.name: i for i, v in enumerate(model.variables)}
    return tuple(VariableRow(i, v.name, namer(v.name), v.span.line, v.type.kind,
                             enum_ids.get(v.type.name, -1) if v.type.kind == "enum" else -1,
                             names.raw(v.initial), raw(v.low), raw(v.high), readers[i],
                             direction=v.direction, follows=index[v.follows] if v.follows else -1, unit=v.unit)
                 for i, v in enumerate(model.variables))


def _input_ranges(model: Model, variables: tuple[VariableRow, ...]) -> dict[int, tuple[int, int]]:
    """An input holds whatever the environment may write: its declared range (bool 0..1, an enum its members)."""
    pinned = {}
    for v in variables:
        if v.direction != "input":
            continue
        if v.kind == "enum":
            pinned[v.index] = (0, len(model.enums[v.enum].members) - 1)
        elif v.kind == "bool":
            pinned[v.index] = (0, 1)
        else:
            pinned[v.index] = (min(v.low, v.initial), max(v.high, v.initial))
    return pinned


# --------------------------------------------------------------------------
# Slots and arcs


def _select_slots(model: Model, name: str, t: int, places: list[PlaceRow], names: Names,
                  slots: list[SlotRow]) -> tuple[dict[str, tuple[str, int]], dict[int, int]]:
    """A new global slot for each select of transition `name`: select
    variable -> (record, slot), and place -> the slot selected from it."""
    logic = model.logic_of(name)
    slot_of, select_at = {}, {}
    for select in (logic.selects if logic else ()):
        place = names.place_index[select.place]
        slot_of[select.var] = (places[place].record, _new_slot(slots, places[place].record, t))
        if select.takes:  # a peek's token only guards: the arc takes what it takes without a select
            select_at[place] = slot_of[select.var][1]
    if logic is not None and logic.output is not None:
        record = _output_record(model, name)
        slot_of[logic.output] = (record, _new_slot(slots, record, t))
    return slot_of, select_at


def _output_record(model: Model, transition: str) -> str:
    """The record type of a transition's typed output places (one, validate checked)."""
    return next(model.place(a.target).token_type for a in model.arcs
                if a.source == transition and a.kind is ArcKind.NORMAL and model.place(a.target).token_type)


def _mark_persistent(slots: list[SlotRow], arcs, bodies: tuple[Logic, ...], where) -> list[SlotRow]:
    """Which slots hold their token past the start (SlotRow.persistent)."""
    needed = {o.slot for _, outputs, _ in arcs for o in outputs if o.slot >= 0}
    for t, (logic, row) in where.items():
        values = bodies[logic].rows[row]
        for stmt in _statements(bodies[logic].on_complete):
            for tree in _trees(stmt):
                needed |= {values[n.param] for n in walk(tree) if isinstance(n, TokenField)}
    return [SlotRow(s.record, s.local, s.transition, i in needed) for i, s in enumerate(slots)]


def _statements(stmts):
    for stmt in stmts:
        yield stmt
        if isinstance(stmt, When):
            yield from _statements(stmt.then)
            yield from _statements(stmt.otherwise)


def _trees(stmt):
    if isinstance(stmt, SetVar):
        return [t for t in (stmt.value, stmt.low, stmt.high) if t is not None]
    if isinstance(stmt, SetField):
        return [stmt.value]
    if isinstance(stmt, When):
        return [stmt.condition]
    return [stmt.message]


def _new_slot(slots: list[SlotRow], record: str, t: int) -> int:
    slots.append(SlotRow(record, sum(s.record == record for s in slots), t))
    return len(slots) - 1


def _arcs(model: Model, net, t: int, name: str, places: list[PlaceRow], slot_of, select_at,
          slots: list[SlotRow]):
    """(inputs, outputs, inhibitors) of transition t.  An input keeps its
    first token in a slot when an output copies that record without a select
    (pnc.model.interface.token_sources).  A reset arc is an input of weight 0
    (it needs nothing and takes every token left), after the normal inputs."""
    sources = token_sources(model)
    wanted = {src.name for (tr, _), src in sources.items() if tr == name and src.kind == "input"}
    logic = model.logic_of(name)
    merged = slot_of[logic.output][0] if logic is not None and logic.output is not None else None
    kept: dict[str, int] = {}
    inputs = []
    for p in range(len(places)):
        weight = int(net.pre[t, p])
        if not weight:
            continue
        record, select = places[p].record, select_at.get(p, -1)
        keep = select
        if record in wanted and select < 0 and record not in kept:
            keep = kept[record] = _new_slot(slots, record, t)
        inputs.append(InputRow(p, weight, select, keep, record is not None and record == merged))
    inputs += [InputRow(p, 0, -1, -1) for p in range(len(places)) if net.inputs[ArcKind.RESET][t, p]]
    outputs = []
    for p in range(len(places)):
        weight = int(net.post[t, p])
        if not weight:
            continue
        slot = -1
        if places[p].record:
            source = sources[(name, places[p].name)]
            slot = kept[source.name] if source.kind == "input" else slot_of[source.name][1]
        outputs.append(OutputRow(p, weight, slot))
    inhibitors = tuple((int(p), int(net.inhibit[t, p])) for p in range(len(places)) if net.inhibit[t, p])
    return tuple(inputs), tuple(outputs), inhibitors


# --------------------------------------------------------------------------
# Dependencies: who must be re-examined after an event


def _start_condition_reads(net, arcs, bodies: tuple[Logic, ...], where) -> list[tuple[set[int], set[int]]]:
    """Per transition: the places and variables its start condition reads
    (arcs, inhibitors, selects, tokens() and variables in guard and wheres)."""
    reads = []
    for t in range(len(net.transitions)):
        inputs, _, inhibitors = arcs[t]
        places = {i.place for i in inputs} | {p for p, _ in inhibitors}
        variables: set[int] = set()
        if t in where:
            body = bodies[where[t][0]]
            row = body.rows[where[t][1]]
            trees = [s.where for s in body.selects if s.where is not None]
            trees += [body.guard] if body.guard is not None else []
            places |= {row[s.place] for s in body.selects}
            for tree in trees:
                for node in walk(tree):
                    if isinstance(node, Var):
                        variables.add(row[node.param])
                    elif isinstance(node, Tokens):
                        places.add(row[node.param])
        reads.append((places, variables))
    return reads


def _readers(count: int, reads: list[set[int]]) -> list[tuple[int, ...]]:
    readers: list[list[int]] = [[] for _ in range(count)]
    for t, elements in enumerate(reads):
        for element in elements:
            readers[element].append(t)
    return [tuple(r) for r in readers]


def assigned(stmts) -> set[int]:
    """The variable parameters a statement list may assign."""
    found: set[int] = set()
    for stmt in stmts:
        if isinstance(stmt, SetVar):
            found.add(stmt.param)
        elif isinstance(stmt, When):
            found |= assigned(stmt.then) | assigned(stmt.otherwise)
    return found


def _transition_rows(model: Model, net, arcs, bodies, where, place_readers, var_readers) -> tuple[TransitionRow, ...]:
    namer = Namer(c_identifier)
    rows = []
    outputs_token = [(lg := model.logic_of(name)) is not None and lg.output is not None for name in net.transitions]
    for t, name in enumerate(net.transitions):
        inputs, outputs, inhibitors = arcs[t]
        logic, row = where.get(t, (-1, -1))
        started, completed = set(), {t}
        for i in inputs:
            started |= set(place_readers[i.place])
        for o in outputs:
            completed |= set(place_readers[o.place])
        if logic >= 0:
            body, values = bodies[logic], bodies[logic].rows[row]
            for param in assigned(body.on_start):
                started |= set(var_readers[values[param]])
            for param in assigned(body.on_complete):
                completed |= set(var_readers[values[param]])
        started.discard(t)  # it is firing: it cannot start again before it completes
        output = next((o.slot for o in outputs if o.slot >= 0), -1) if outputs_token[t] else -1
        rows.append(TransitionRow(
            t, name, namer(name), model.transition(name).span.line, model.priority(name), model.firing_time(name),
            inputs, outputs, inhibitors, logic, row, logic >= 0 and bodies[logic].wake is not None,
            tuple(sorted(started)), tuple(sorted(completed)), output))
    return tuple(rows)

