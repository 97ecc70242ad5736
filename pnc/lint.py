"""Warnings about a valid model: things that are allowed but probably wrong."""

from __future__ import annotations

from pnc.errors import Diagnostic
from pnc.model import Model


def model_warnings(model: Model, used_variables: set[str]) -> list[Diagnostic]:
    warnings = _unconnected(model) + _never_enabled(model)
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
