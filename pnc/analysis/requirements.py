"""`pnc analyse --require [SCOPE:]PROP,...`: the verdicts a CI run insists on.

Each requirement names a verdict (REQUIREMENTS), `properties` (every
property of the scope holds: AG and EF true, bound(...) a proven number) or
one property, for one composition scope: the composed model alone, every
module (closed by its ports), one module, or all of them.  A verdict that
fails *or is unknown* fails the requirement, for every kind alike: a
bound(...) property fails when its answer is unknown or ω.
"""

from __future__ import annotations

from dataclasses import dataclass

from pnc.analysis.results import Report, ScopeResult
from pnc.errors import did_you_mean, error
from pnc.model import Model

REQUIREMENTS = {
    "deadlock-free": lambda r: r.deadlock_free,
    "bounded": lambda r: r.bounded,
    "safe": lambda r: r.safe,
    "live": lambda r: r.live,
    "reversible": lambda r: r.reversible,
    "no-dead-transitions": lambda r: None if r.dead_transitions is None else not r.dead_transitions,
    "home-marking": lambda r: r.home_marking,
    "conservative": lambda r: r.conservative,
}


SCOPES = ("all", "model", "modules")


@dataclass(frozen=True)
class Requirement:
    """One item of `--require [SCOPE:]NAME`: NAME is a verdict of
    REQUIREMENTS, `properties` (every AG/EF property holds) or a property's
    name; SCOPE is `all` (every module that has transitions, and the composed
    model; the default), `model` (the composed model alone), `modules`
    (every module, closed by its ports) or one module's name."""

    scope: str
    name: str

    def __str__(self) -> str:
        return self.name if self.scope == "all" else f"{self.scope}:{self.name}"


def parse_requirements(text: str, model: Model | None = None) -> list[Requirement]:
    """The `--require` list, checked against the verdicts and, given the
    model, its modules and properties."""
    wanted = []
    for item in (w.strip() for w in text.split(",")):
        if not item:
            continue
        scope, _, name = item.rpartition(":")
        wanted.append(Requirement(scope.strip() or "all", name.strip()))
    if model is not None:
        modules = [m.name for m in model.modules]
        properties = [p.name for p in model.properties]
        for req in wanted:
            if req.scope not in SCOPES and req.scope not in modules:
                raise error(f"unknown scope '{req.scope}' in --require {req}; expected all, model, modules or a "
                            "module's name", hint=did_you_mean(req.scope, [*SCOPES, *modules]))
            known = [*REQUIREMENTS, "properties", *properties]
            if req.name not in known:
                raise error(f"unknown property '{req.name}' in --require; expected one of {', '.join(REQUIREMENTS)}, "
                            "properties, or a property of the model", hint=did_you_mean(req.name, known))
    return wanted


def _in_scope(result: ScopeResult, scope: str) -> bool:
    if scope == "all":
        return True
    if scope in ("model", "modules"):
        return result.scope == scope.rstrip("s")
    return result.scope == "module" and result.name == scope


def failed_requirements(report: Report, wanted: list[Requirement]) -> list[str]:
    """Each requirement that fails or is unknown, in words (empty: all met).
    A verdict of a module alone whose places other modules change
    (`ScopeResult.module_alone`) is met only when the composed model of the
    same report meets it too (re-checked on the composition)."""
    composed = next((r for r in report.results if r.scope == "model"), None)
    problems = []
    for req in wanted:
        chosen = [r for r in report.results if _in_scope(r, req.scope)]
        if not chosen:
            problems.append(f"{req}: no such scope was analysed")
        for result in chosen:
            if result.transitions == len(result.environment) and req.scope == "all":
                continue  # places only: nothing of its own to require
            problems += _scope_problems(result, req.name, composed)
    return problems


def _scope_problems(result: ScopeResult, name: str, composed: ScopeResult | None) -> list[str]:
    problems = []
    for label, verdict in _verdicts(result, name):
        where = f"{result.scope} {result.name}: {label}"
        if not _met(verdict):
            problems.append(f"{where} {'unknown' if verdict in (None, 'omega') else 'fails'}"
                            + (" (unbounded: ω)" if verdict == "omega" else ""))
        elif result.module_alone():
            again = None if composed is None else dict(_verdicts(composed, name)).get(label, None)
            if not _met(again):
                checked = ("not checked on the composed model (analysed with --module)" if composed is None
                           else f"the composed model {composed.name}: {_word(again)}")
                problems.append(f"{where} holds {result.module_alone()[0]}; {checked}")
    return problems


def _met(verdict) -> bool:
    """True, or a proven bound (an int): a property of every kind means the same."""
    return verdict is True or (isinstance(verdict, int) and not isinstance(verdict, bool))


def _word(verdict) -> str:
    return {True: "holds", False: "fails", None: "unknown", "omega": "unbounded (ω)"}.get(verdict, str(verdict))


def _verdicts(result: ScopeResult, name: str):
    if name in REQUIREMENTS:
        return [(name, REQUIREMENTS[name](result))]
    checked = [p for p in result.properties if name in ("properties", p.id)]
    return [(f"property {p.id}", p.value) for p in checked]
