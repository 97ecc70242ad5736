"""How a model meets the world outside it: the places tokens are pushed into
at run time, the place `--commands` feeds, and the horizon of a run.

The analyser (free feeders for input places), the simulator and the lowering
(the generated controllers' `push` and default horizon) all ask here, so they
agree on which places are inputs.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.errors import error
from pnc.model import Model
from pnc.model.arcs import ArcKind

#: the horizon of a run, in TU, when neither --until nor stop_at is given
DEFAULT_HORIZON_TU = 1000


def flows(arcs, places: set[str]) -> tuple[set[str], set[str]]:
    consumed = {a.source for a in arcs if a.kind is ArcKind.NORMAL and a.source in places}
    produced = {a.target for a in arcs if a.target in places}
    return consumed, produced


def input_places(model: Model) -> list[str]:
    """Places that tokens are pushed into at run time: `in` ports and typed
    places that no transition of the model produces into."""
    _, produced = flows(model.arcs, {p.name for p in model.places})
    ports = {port.place for module in model.modules for port in module.ports if port.direction == "in"}
    ports |= {port.place for port in model.ports if port.direction == "in"}
    return [p.name for p in model.places
            if p.name not in produced and (p.name in ports or p.token_type is not None)]



def dead_end_reason(model: Model, counts) -> str:
    """The name of a dead state (nothing in flight, nothing may start, nothing
    waits on the clock), as the trace's `end` line and the analysis say it:
    "quiescent" when the model has input places and they are all empty (the
    controller waits for its environment), else "deadlock".  `counts` is the
    token count of every place, in place order."""
    index = {p.name: i for i, p in enumerate(model.places)}
    inputs = input_places(model)
    return "quiescent" if inputs and all(counts[index[p]] == 0 for p in inputs) else "deadlock"

def command_place(model: Model) -> str:
    """The place `--commands` pushes into: the unique typed `in` port place
    that no transition produces into."""
    places = {p.name for p in model.places}
    produced = {a.target for a in model.arcs if a.kind is ArcKind.NORMAL and a.source not in places}
    typed = {p.name for p in model.places if p.token_type}
    candidates = sorted({port.place for port in model.ports
                         if port.direction == "in" and port.place in typed and port.place not in produced},
                        key=[p.name for p in model.places].index)
    if len(candidates) != 1:
        listing = ", ".join(candidates) or "none"
        raise error(f"--commands needs exactly one typed 'in' port place that no transition fills; "
                    f"candidates: {listing}", model.span, "use --tokens PLACE=CSV to name the place")
    return candidates[0]


def default_until(model: Model) -> int:
    """The horizon in ticks when none is given: `stop_at`, else DEFAULT_HORIZON_TU."""
    if model.dynamics.stop_at is not None:
        return model.dynamics.stop_at
    return DEFAULT_HORIZON_TU * model.tick_scale()


# --------------------------------------------------------------------------
# Where the tokens put into a typed place come from (GPenSIM's colour inheritance)


@dataclass(frozen=True)
class TokenSource:
    kind: str  # "select": the token bound to select variable `name`;
    name: str  # "input": the first token taken of record type `name`; "output": `output name;`


def token_sources(model: Model) -> dict[tuple[str, str], TokenSource]:
    """(transition, typed output place) -> where its tokens come from
    (docs/semantics.md, "Tokens"): its output token (`output o;`), else the
    first select on a place of the same record type, else the first token of
    that type the transition takes."""
    places = {p.name: p for p in model.places}
    sources = {}
    for arc in model.arcs:
        if arc.kind is not ArcKind.NORMAL or arc.source in places or not places[arc.target].token_type:
            continue
        sources[(arc.source, arc.target)] = _source_of(model, arc.source, places[arc.target].token_type, arc)
    return sources


def _source_of(model: Model, transition: str, record: str, arc) -> TokenSource:
    places = {p.name: p for p in model.places}
    logic = model.logic_of(transition)
    if logic is not None and logic.output is not None:
        return TokenSource("output", logic.output)
    for select in (logic.selects if logic else ()):
        if select.takes and places[select.place].token_type == record:
            return TokenSource("select", select.var)
    for a in model.arcs:
        if a.kind is ArcKind.NORMAL and a.target == transition and places.get(a.source) \
                and places[a.source].token_type == record:
            return TokenSource("input", record)
    raise error(f"transition '{transition}' puts tokens into typed place '{arc.target}' but takes no "
                f"token of type {record} to copy", arc.span,
                f"add `select x from <a place of type {record}>;` to the logic of {transition}")
