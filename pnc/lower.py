"""Lowering: the model -> flat tables and source strings for the code generators.

The pipeline position matters: bounds must be known before lowering, because
`pnc.analyse.proven_bounds` chooses the C integer width of the marking and the
capacity of the token queues (`run_limits`).  The reference simulator applies
the same limits, so the three back ends agree even when a queue overflows.

Everything the templates print is computed here (or in pnc.exprgen for the
expressions): templates only lay out what Python decided.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass

import numpy as np

from pnc.errors import error
from pnc.model import EnumValue, Model, Type, Value
from pnc.net import net_of

#: a zero-time cycle: this many events at one instant end the run with an error
MAX_EVENTS_PER_INSTANT = 100_000
#: queue capacity of a typed place with neither a declared `[N]` nor a proven bound
DEFAULT_QUEUE_CAPACITY = 16

_WIDTHS = ((8, 2 ** 8 - 1), (16, 2 ** 16 - 1), (32, 2 ** 32 - 1))


def zeno_message() -> str:
    return f"zeno: more than {MAX_EVENTS_PER_INSTANT} events at one instant"


# --------------------------------------------------------------------------
# Text of times and values (the trace format of docs/semantics.md)


def ticks_to_text(ticks: int, precision: int) -> str:
    return fixed_to_text(ticks, precision)


def fixed_to_text(value: int, precision: int) -> str:
    sign = "-" if value < 0 else ""
    whole, frac = divmod(abs(value), 10 ** precision)
    return f"{sign}{whole}.{frac:0{precision}d}" if precision else f"{sign}{whole}"


def format_value(value: Value, type_: Type, precision: int) -> str:
    if type_.kind == "fixed":
        return fixed_to_text(value, precision)
    if type_.kind == "bool":
        return "true" if value else "false"
    if isinstance(value, EnumValue):
        return value.member
    return str(value)


# --------------------------------------------------------------------------
# Run-time limits, shared by the simulator and the generated code


@dataclass(frozen=True)
class Limits:
    bounds: tuple[tuple[str, int | None], ...]  # proven bound per place (None = unproven)
    capacity: dict[str, int]                    # typed place -> queue capacity
    capacity_origin: dict[str, str]             # "declared" | "proven bound" | "default"
    counter_bits: int                           # width of every token counter in C
    counter_max: int                            # deposits beyond this are a run-time error

    def unproven(self) -> tuple[str, ...]:
        return tuple(p for p, b in self.bounds if b is None)


#: the analyser's exploration cap when it is asked for bounds at compile/simulate time
BOUNDS_MAX_STATES = 2_000


@functools.lru_cache(maxsize=32)
def proven_bounds(model: Model) -> dict[str, int | None]:
    """The analyser's proven token bounds (`pnc.analyse.proven_bounds`: sound
    for any tokens pushed into the input places, and free of any clock, so the
    output bytes do not depend on the machine), or all unproven when it fails:
    the controllers then get wide checked counters, which is always safe.
    Cached per model, since the simulator and the code generator must use the
    very same limits."""
    from pnc.analyse import proven_bounds as analysed_bounds

    try:
        return analysed_bounds(model, max_states=BOUNDS_MAX_STATES)
    except Exception as problem:  # noqa: BLE001 - an analyser bug must not stop a compile
        print(f"pnc: note: no proven bounds ({type(problem).__name__}: {problem}); using checked 32-bit counters",
              file=sys.stderr)
        return {p.name: None for p in model.places}


def run_limits(model: Model, bounds: dict[str, int | None] | None = None) -> Limits:
    bounds = proven_bounds(model) if bounds is None else bounds
    capacity, origin = {}, {}
    for place in model.places:
        if place.token_type is None:
            continue
        if place.capacity is not None:
            capacity[place.name], origin[place.name] = place.capacity, "declared"
        elif bounds.get(place.name) is not None:
            # tokens pushed from outside come on top of what the net itself can
            # put there, so never go below the default
            capacity[place.name] = max(bounds[place.name], DEFAULT_QUEUE_CAPACITY)
            origin[place.name] = "proven bound"
        else:
            capacity[place.name], origin[place.name] = DEFAULT_QUEUE_CAPACITY, "default"
    needed = [capacity.get(p.name, bounds.get(p.name)) for p in model.places]
    bits, limit = _WIDTHS[-1]
    if all(n is not None for n in needed):
        bits, limit = next(((b, m) for b, m in _WIDTHS if max(needed, default=0) <= m), _WIDTHS[-1])
    return Limits(tuple((p.name, bounds.get(p.name)) for p in model.places), capacity, origin, bits, limit)


# --------------------------------------------------------------------------
# Where the tokens put into a typed place come from (colour inheritance)


@dataclass(frozen=True)
class TokenSource:
    kind: str  # "select": the token bound to select variable `name`;
    name: str  # "input": the first token taken of record type `name`


def token_sources(model: Model) -> dict[tuple[str, str], TokenSource]:
    places = {p.name: p for p in model.places}
    sources = {}
    for arc in model.arcs:
        if arc.inhibitor or arc.source in places or not places[arc.target].token_type:
            continue
        sources[(arc.source, arc.target)] = _source_of(model, arc.source, places[arc.target].token_type, arc)
    return sources


def _source_of(model: Model, transition: str, record: str, arc) -> TokenSource:
    places = {p.name: p for p in model.places}
    logic = model.logic_of(transition)
    for select in (logic.selects if logic else ()):
        if places[select.place].token_type == record:
            return TokenSource("select", select.var)
    for a in model.arcs:
        if not a.inhibitor and a.target == transition and places.get(a.source) and places[a.source].token_type == record:
            return TokenSource("input", record)
    raise error(f"transition '{transition}' puts tokens into typed place '{arc.target}' but takes no "
                f"token of type {record} to copy", arc.span,
                f"add `select x from <a place of type {record}>;` to the logic of {transition}")


# --------------------------------------------------------------------------
# The tables


@dataclass(frozen=True)
class PlaceRow:
    index: int
    name: str
    c_name: str          # C identifier part (unique among places)
    line: int
    record: str | None   # record type of a typed place
    capacity: int        # queue capacity (0 for an untyped place)
    offset: int          # first cell of its queue in the record's pool
    m0: int
    m0_tokens: tuple[tuple[int, ...], ...]  # raw field values of the initial tokens
    bound: int | None

    def bound_note(self) -> str:
        """How the generated code states this place's bound in its comments."""
        return "bound unproven" if self.bound is None else f"proven bound {self.bound}"


@dataclass(frozen=True)
class InputRow:
    place: int
    weight: int
    select: int       # slot bound by a select on this place, or -1 (take the FIFO head)
    keep: int         # slot that keeps the (first) token taken, or -1


@dataclass(frozen=True)
class OutputRow:
    place: int
    weight: int
    slot: int         # slot whose token is copied into a typed place, or -1


@dataclass(frozen=True)
class TransitionRow:
    index: int
    name: str
    c_name: str
    line: int
    priority: int
    firing_time: int                      # constant firing time in ticks
    inputs: tuple[InputRow, ...]
    outputs: tuple[OutputRow, ...]
    inhibitors: tuple[tuple[int, int], ...]
    clock: bool                           # logic reads `now`: re-check every tick while waiting
    selects: tuple[tuple[int, int, str], ...]  # (slot, place, select var)
    has_try: bool
    has_start: bool
    has_ft: bool
    has_complete: bool


@dataclass(frozen=True)
class VariableRow:
    index: int
    name: str
    c_name: str
    line: int
    kind: str              # int | fixed | bool | enum
    enum: int              # enum index for kind "enum", else -1
    initial: int
    low: int | None
    high: int | None


@dataclass(frozen=True)
class RecordRow:
    name: str
    c_name: str
    fields: tuple[tuple[str, str, str, int], ...]  # (name, c field, kind, enum index or -1)
    slots: int             # number of select/keep slots of this type
    pool: int              # total queue cells of this type


@dataclass(frozen=True)
class EnumRow:
    name: str
    c_name: str
    members: tuple[tuple[str, str], ...]  # (member, C spelling)


@dataclass(frozen=True)
class Lowered:
    """Everything the templates print, computed once."""

    model: Model
    base: str                      # file base name and C prefix (`humanoid`)
    python_class: str
    precision: int
    scale: int
    limits: Limits
    places: tuple[PlaceRow, ...]
    transitions: tuple[TransitionRow, ...]
    variables: tuple[VariableRow, ...]
    records: tuple[RecordRow, ...]
    enums: tuple[EnumRow, ...]
    scan_order: tuple[int, ...]
    slot_records: tuple[str, ...]  # record of every slot, by global slot number (Python)
    slot_local: tuple[int, ...]    # slot number within its record's array (C)
    warn_messages: tuple[str, ...]
    fail_messages: tuple[str, ...]
    python_logic: tuple[str, ...]  # generated Python functions, one source block each
    c_logic: tuple[str, ...]       # generated C functions
    default_until: int
    command_place: str | None
    sources: tuple[tuple[str, str], ...]  # (path, sha256)


# --------------------------------------------------------------------------
# Building the tables


_C_API_WORDS = frozenset({"state", "init", "add_tokens", "set_trace", "run_until", "step", "on_complete",
                          "finish", "var", "format_var", "marking", "now", "count"})


def lower(model: Model, base: str | None = None, bounds: dict[str, int | None] | None = None) -> Lowered:
    """The model as tables.  `bounds` (pnc.analyse.proven_bounds) must be known
    here: they choose the counter width and queue capacities."""
    from pnc.lower_tables import build

    return build(model, base, run_limits(model, bounds))


@dataclass(frozen=True)
class CTokenSpelling:
    """How the generated header spells one typed place's API (for firmware
    generators such as firmware/csv2c.py)."""

    state_type: str
    record_type: str
    push_function: str
    low: Lowered
    record: str

    def initialiser(self, token) -> str:
        from pnc.generate_c import initialiser
        from pnc.lower_logic import LogicContext
        from pnc.lower_tables import raw_token

        model = self.low.model
        ctx = LogicContext(model, {}, {}, {(e.name, m): i for e in model.enums for i, m in enumerate(e.members)}, {})
        return initialiser(self.low, self.record, raw_token(ctx, token))


def c_token_spelling(model: Model, place: str, name: str | None = None) -> CTokenSpelling:
    low = lower(model, name)
    row = next((p for p in low.places if p.name == place and p.record), None)
    if row is None:
        raise error(f"'{place}' is not a typed place of {model.name}")
    record = next(r for r in low.records if r.name == row.record)
    return CTokenSpelling(f"{low.base}_state", f"{low.base}_{record.c_name}", f"{low.base}_push_{row.c_name}",
                          low, row.record)
