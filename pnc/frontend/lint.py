"""Warnings about a valid model: things that are allowed but probably wrong."""

from __future__ import annotations

from pnc.errors import Diagnostic, PncError
from pnc.model import Model


def model_warnings(model: Model, used_variables: set[str]) -> list[Diagnostic]:
    warnings = _unconnected(model) + _never_enabled(model) + _repeated_arcs(model)
    for variable in model.variables:
        if variable.name not in used_variables:
            warnings.append(Diagnostic("warning", f"variable '{variable.name}' is never used", variable.span))
    return warnings


def _unconnected(model: Model) -> list[Diagnostic]:
    touched = {a.source for a in model.arcs} | {a.target for a in model.arcs}
    found = [Diagnostic("warning", f"place '{p.name}' is not connected to any transition", p.span)
             for p in model.places if p.name not in touched]
    found += [Diagnostic("warning", f"transition '{t.name}' is not connected to any place", t.span)
              for t in model.transitions if t.name not in touched]
    return found


def _never_enabled(model: Model) -> list[Diagnostic]:
    """A transition with an (untyped) input place that starts empty and that
    no transition ever fills can never fire.  Typed places are skipped: their
    tokens come from outside (pushed commands)."""
    produced = {a.target for a in model.arcs if not a.inhibitor}
    initial = {place for place, tokens in model.dynamics.m0 if tokens}
    typed = {p.name for p in model.places if p.token_type}
    places = {p.name for p in model.places}
    warnings, reported = [], set()
    for arc in model.arcs:
        if arc.inhibitor or arc.target in reported or arc.source not in places:
            continue
        if arc.source in produced or arc.source in initial or arc.source in typed:
            continue
        reported.add(arc.target)
        warnings.append(Diagnostic(
            "warning", f"transition '{arc.target}' can never fire: its input place '{arc.source}' has no "
            "initial tokens and no transition puts tokens into it", arc.span))
    return warnings


def _repeated_arcs(model: Model) -> list[Diagnostic]:
    """The same arc written twice (easy in long GPenSIM triple lists) is
    allowed, but the net then adds the weights (or, for inhibitors, the
    weights must agree, see `check_inhibitor_repeats`): say so, at the second one."""
    first: dict[tuple[str, str, bool], list] = {}
    for arc in model.arcs:
        first.setdefault((arc.source, arc.target, arc.inhibitor), []).append(arc)
    warnings = []
    for (source, target, inhibitor), arcs in first.items():
        if len(arcs) < 2:
            continue
        if inhibitor:
            effect = "one applies"  # validate rejects repeated inhibitors whose weights differ
        else:
            effect = f"the weights add up to {sum(a.weight for a in arcs)}"
        kind = "inhibitor arc" if inhibitor else "arc"
        arrow = "-o" if inhibitor else "->"
        warnings.append(Diagnostic("warning", f"{kind} {source} {arrow} {target} is written {len(arcs)} times; "
                                   f"{effect}", arcs[1].span))
    return warnings


def check_inhibitor_repeats(arcs) -> None:
    """Two inhibitor arcs p -o t with different weights: "fewer than 2" and
    "fewer than 3" at once is surely a slip, and which one the author meant
    is not ours to guess."""
    weights: dict[tuple[str, str], object] = {}
    for arc in arcs:
        if not arc.inhibitor:
            continue
        earlier = weights.setdefault((arc.source, arc.target), arc)
        if earlier.weight != arc.weight:
            raise PncError([
                Diagnostic("error", f"inhibitor arc {arc.source} -o {arc.target} is written twice with different "
                           f"weights ({earlier.weight} and {arc.weight})", arc.span,
                           "keep one: the transition is enabled while the place holds fewer than w tokens"),
                Diagnostic("note", "first written here", earlier.span)])
