"""How a model meets the world outside it: the places tokens are pushed into
at run time, the place `--commands` feeds, and the horizon of a run.

The analyser (free feeders for input places), the simulator and the lowering
(the generated controllers' `push` and default horizon) all ask here, so they
agree on which places are inputs.
"""

from __future__ import annotations

from pnc.errors import error
from pnc.model import Model

#: the horizon of a run, in TU, when neither --until nor stop_at is given
DEFAULT_HORIZON_TU = 1000


def flows(arcs, places: set[str]) -> tuple[set[str], set[str]]:
    consumed = {a.source for a in arcs if not a.inhibitor and a.source in places}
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


def command_place(model: Model) -> str:
    """The place `--commands` pushes into: the unique typed `in` port place
    that no transition produces into."""
    produced = {a.target for a in model.arcs if not a.inhibitor and a.source not in {p.name for p in model.places}}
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
