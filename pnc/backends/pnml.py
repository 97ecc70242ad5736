"""Writing a model's P/T skeleton as PNML (ISO/IEC 15909-2), and saying what
PNML cannot carry."""

from __future__ import annotations

from xml.sax.saxutils import escape, quoteattr

from pnc.frontend.pnml import PNML_NS, PTNET_TYPE
from pnc.model import Model
from pnc.model.arcs import ArcKind


def write_pnml(model: Model) -> str:
    """The model's P/T skeleton as PNML (one page; logic and timing are dropped)."""
    m0 = {place: (tokens if isinstance(tokens, int) else len(tokens)) for place, tokens in model.dynamics.m0}
    out = ['<?xml version="1.0" encoding="utf-8"?>', f'<pnml xmlns="{PNML_NS}">',
           f'  <net id={quoteattr(model.name)} type="{PTNET_TYPE}">',
           f"    <name><text>{escape(model.name)}</text></name>", '    <page id="page0">']
    for place in model.places:
        out.append(f"      <place id={quoteattr(place.name)}><name><text>{escape(place.name)}</text></name>")
        if m0.get(place.name):
            out.append(f"        <initialMarking><text>{m0[place.name]}</text></initialMarking>")
        out.append("      </place>")
    for transition in model.transitions:
        out.append(f"      <transition id={quoteattr(transition.name)}>"
                   f"<name><text>{escape(transition.name)}</text></name></transition>")
    for number, arc in enumerate(model.arcs, start=1):
        out.append(f"      <arc id=\"a{number}\" source={quoteattr(arc.source)} target={quoteattr(arc.target)}>")
        if arc.weight != 1:
            out.append(f"        <inscription><text>{arc.weight}</text></inscription>")
        if arc.kind is not ArcKind.NORMAL:
            out.append(f'        <type value="{arc.kind.value}"/>')
        out.append("      </arc>")
    out += ["    </page>", "  </net>", "</pnml>", ""]
    return "\n".join(out)


def pnml_losses(model: Model) -> list[str]:
    """What a PNML P/T net cannot hold, so `--to pnml` says what it drops
    instead of quietly turning a controller into a different net."""
    dynamics = model.dynamics
    lost = []
    if len(model.modules) > 1:
        lost.append(f"the {len(model.modules)} modules (the net is flat)")
    if model.logic:
        lost.append(f"{len(model.logic)} logic blocks (guards, selects, actions, firing_time)")
    if model.variables:
        lost.append(f"{len(model.variables)} variables")
    if any(p.token_type for p in model.places):
        lost.append("token types of typed places (tokens become counts)")
    one_tu = 10 ** model.precision  # what a PNML net's transitions take when read back
    if dynamics.firing_times or dynamics.default_firing_time not in (0, one_tu):
        lost.append("firing times (ft)")
    if dynamics.priorities:
        lost.append("priorities (ip)")
    if dynamics.stop_at is not None:
        lost.append("stop_at")
    if model.properties:
        lost.append(f"{len(model.properties)} properties (PNML has no formulas; the MCC keeps them in XML files)")
    return lost
