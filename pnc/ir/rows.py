"""The lowered model: flat tables (rows) that the back ends only format.

Everything the templates print is computed in pnc.ir.lower (and pnc.ir.logic
for the expressions): templates only lay out what Python decided.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.errors import error
from pnc.ir.limits import Limits
from pnc.model import Model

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
