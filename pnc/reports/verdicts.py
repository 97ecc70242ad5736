"""The analysis report rendered: JSON (`Report.to_json`, stable and documented
in docs/analysis.md), text for people, markdown for CI summaries.  Nothing
unknown is ever printed as a verdict.
"""

from __future__ import annotations

import json

from pnc.analysis.results import Report, ScopeResult


def render(report: Report, fmt: str) -> str:
    if fmt == "json":
        return json.dumps(report.to_json(), indent=2) + "\n"
    if fmt == "markdown":
        return render_markdown(report)
    return render_text(report)


def _verdict(value) -> str:
    return {True: "yes", False: "no", None: "unknown"}.get(value, str(value))


def count_text(value) -> str:
    return "unknown" if value is None else f"{value:,}"


def names_text(names, limit: int = 12) -> str:
    if names is None:
        return "unknown"
    if not names:
        return "none"
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names)} in all)" if len(names) > limit else "")


def bounds_text(result: ScopeResult) -> str:
    omega = [p for p, b in result.bounds.items() if b == "omega"]
    unknown = [p for p, b in result.bounds.items() if b is None]
    parts = []
    if result.k_bound is not None:
        parts.append(f"{result.k_bound}-bounded" + (" (safe)" if result.safe else ""))
    if omega:
        parts.append(f"unbounded places (ω): {names_text(omega)}")
    if unknown:
        parts.append(f"no bound proven for {names_text(unknown)}")
    return "; ".join(parts) or "no places"


def _scope_text(r: ScopeResult) -> list[str]:
    lines = [f"{r.scope} {r.name}: {r.places} places, {r.transitions} transitions"]
    status = "complete" if r.complete else f"INCOMPLETE (stopped: {r.stop_reason})"
    engine = r.engine + (f", {r.reduction}" if r.reduction else "")
    lines.append(f"  exploration: {status}; engine {engine}; "
                 f"{r.explored_states:,} states explored in {r.seconds:.2f} s")
    if r.properties_only:
        return lines + _properties_text(r)
    lines.append(f"  states: {count_text(r.states)}   edges (firings): {count_text(r.edges)}")
    lines.append(f"  bounded: {_verdict(r.bounded)}   {bounds_text(r)}{_holds_for(r, 'bounds')}")
    if r.untimed_bounds:
        raised = [f"{p}: {v} untimed, {r.bounds[p]} timed" for p, v in r.untimed_bounds.items()
                  if v != r.bounds.get(p)]
        lines.append(f"    raised for the timed runs (tokens in flight): {names_text(raised)}")
    for place, pump in (r.pumping or {}).items():
        lines.append(f"    ω {place}: {pumping_text(pump)}")
    if r.transitions == len(r.environment):  # a module of shared places
        lines.append("  places only: no transition of its own to verify; deadlock-freedom, liveness and "
                     "reversibility are verdicts of the modules around it")
        return lines
    lines.append(f"  deadlock-free: {_verdict(r.deadlock_free)}{_holds_for(r, 'deadlock_free')}"
                 + ("" if r.quiescent_states is None else
                    f"   quiescent markings (only the environment can move): {r.quiescent_states:,}"))
    for number, dead in enumerate(r.deadlocks, 1):
        marking = ", ".join(f"{p}={v}" for p, v in dead.marking.items()) or "(empty)"
        lines.append(f"    deadlock {number}: {marking}")
        kind = "shortest trace" if r.engine == "explicit" else "trace"
        lines.append(f"      {kind} ({_firings(len(dead.trace))}):" + ("" if dead.trace else " m0 itself"))
        for name, span in zip(dead.trace, dead.trace_spans):
            lines.append(f"        {name}  ({span})")
    lines.append(f"  dead transitions: {names_text(r.dead_transitions)}{_holds_for(r, 'dead_transitions')}")
    live_note = "" if r.live is None or r.live or r.live_transitions is None else \
        f" ({len(r.live_transitions)} of the transitions are live)"
    lines.append(f"  live (L4, every transition): {_verdict(r.live)}{live_note}")
    lines.append(f"  reversible: {_verdict(r.reversible)}   home marking: {_verdict(r.home_marking)}"
                 + ("" if r.terminal_components is None else f"   terminal SCCs: {r.terminal_components}"))
    capped = {kind: "" if r.invariants_complete.get(kind, True) else " (search capped)" for kind in "pt"}
    lines.append(f"  P-invariants: {len(r.p_invariants)}{capped['p']}   "
                 f"T-invariants: {len(r.t_invariants)}{capped['t']}   conservative: {_verdict(r.conservative)}")
    lines += _timed_text(r) + _properties_text(r)
    for note in r.closure:
        lines.append(f"  environment: {note}")
    if r.priorities != "none":
        lines.append(f"  priorities (ip): {r.priorities}" + (" (every enabled transition may fire, as while a "
                     "higher one is busy)" if r.priorities == "ignored" else " (only the highest enabled fire)"))
    if r.guarded_transitions:
        lines.append(f"  guarded transitions: {names_text(r.guarded_transitions)}")
    if r.over_approximated:
        lines.append(f"  {skeleton_note(r)}")
    return lines


#: the verdicts of `ScopeResult.over_approximated`, in words
SKELETON_WORDS = {"deadlock_free": "deadlock-freedom", "deadlocks": "the deadlocks", "live": "liveness",
                  "live_transitions": None, "reversible": "reversibility", "home_marking": "the home marking",
                  "states": "the state count", "edges": "the edge count",
                  "quiescent_states": "the quiescent markings"}


def skeleton_note(r: ScopeResult) -> str:
    """Which verdicts hold for the P/T skeleton only, and the real reasons why."""
    reasons = []
    if r.guarded_transitions:
        guarded = r.guarded_transitions
        if len(guarded) == 1:
            reasons.append(f"the guard of {guarded[0]} is not evaluated")
        elif len(guarded) <= 3:
            reasons.append(f"the guards of {', '.join(guarded)} are not evaluated")
        else:
            reasons.append(f"the guards of {len(guarded)} transitions are not evaluated")
    if r.priorities == "ignored":
        reasons.append("priorities are ignored")
    verdicts = [word for word in (SKELETON_WORDS.get(name, name) for name in r.over_approximated) if word]
    listed = ", ".join(verdicts[:-1]) + " and " + verdicts[-1] if len(verdicts) > 1 else "".join(verdicts)
    return (f"{listed[0].upper()}{listed[1:]} hold for the P/T skeleton only, because {' and '.join(reasons)}; "
            "bounds and safety hold for the model itself.")


def pumping_text(pump: dict) -> str:
    loop = " ".join(pump["loop"])
    return f"fire {' '.join(pump['prefix'])}, then repeat {loop}" if pump["prefix"] else f"repeat {loop} from m0"


def _firings(n: int) -> str:
    return f"{n} firing" + ("" if n == 1 else "s")



def _holds_for(r: ScopeResult, verdict: str) -> str:
    semantics = r.semantics.get(verdict)
    if not semantics:
        return ""
    return "   [untimed and timed]" if "timed" in semantics else "   [untimed only]"


def _timed_text(r: ScopeResult) -> list[str]:
    timed = r.timed
    if not timed:
        return []
    status = "complete" if timed["complete"] else f"INCOMPLETE ({timed['stop_reason']})"
    lines = [f"  timed runs (start/complete split of {names_text(timed['split'])}): {status}, "
             f"{timed['explored_states']:,} states"]
    if timed["complete"]:
        free = "yes" if timed["deadlock_free"] else "not proven"
        lines.append(f"    deadlock-free in every timed run: {free}")
    for dead in timed["possible_deadlocks"]:
        marking = ", ".join(f"{p}={v}" for p, v in dead["marking"].items()) or "(empty)"
        lines.append(f"    possible timed deadlock: {marking} after {' '.join(dead['trace']) or '(m0)'}")
    return lines


def _timed_value(prop) -> str:
    value = prop.timed["value"]
    if value is None and "possible_witness" in prop.timed:
        return "possibly false" if prop.kind == "AG" else "possibly true"
    return _property_value(value) + (" (upper bound)" if prop.kind == "bound" and value is not None else "")


def _property_value(value) -> str:
    if value is None or isinstance(value, bool):
        return {True: "true", False: "false", None: "unknown"}[value]
    return "unbounded (ω)" if value == "omega" else str(value)


def _properties_text(r: ScopeResult) -> list[str]:
    if not r.properties:
        return []
    lines = [f"  properties: {len(r.properties)}"]
    for prop in r.properties:
        how = f" ({prop.method})" if prop.method else f" ({prop.reason})"
        timed = "" if prop.timed is None else f"; timed: {_timed_value(prop)}"
        lines.append(f"    {prop.id}: {_property_value(prop.value)}{how}{timed}   {prop.formula}")
        if prop.witness:
            label = "reaching the bound" if prop.kind == "bound" else \
                "witness" if prop.kind == "EF" else "counterexample"
            lines.append(f"      {label} ({len(prop.witness)} firings): {' '.join(prop.witness)}")
        if prop.loop:
            lines.append(f"      then repeat: {' '.join(prop.loop)}")
    return lines

def render_text(report: Report) -> str:
    out = [f"pnc {report.pnc_version} analysis of {report.model}", ""]
    for result in report.results:
        out += _scope_text(result) + [""]
    return "\n".join(out)


def render_markdown(report: Report) -> str:
    out = [f"# Analysis of `{report.model}` (pnc {report.pnc_version})", "",
           "| scope | name | complete | states | edges | bounded | k | deadlock-free | live | reversible |"
           " dead transitions | guarded |",
           "| --- | --- | --- | ---: | ---: | --- | ---: | --- | --- | --- | --- | ---: |"]
    for r in report.results:
        dead = "unknown" if r.dead_transitions is None else str(len(r.dead_transitions))
        k = "" if r.k_bound is None else r.k_bound
        out.append(f"| {r.scope} | `{r.name}` | {_verdict(r.complete)} | {count_text(r.states)} "
                   f"| {count_text(r.edges)} | {_verdict(r.bounded)} | {k} | {_verdict(r.deadlock_free)} "
                   f"| {_verdict(r.live)} | {_verdict(r.reversible)} | {dead} | {len(r.guarded_transitions)} |")
    for r in report.results:
        omega = [p for p, b in r.bounds.items() if b == "omega"]
        if omega:
            out += ["", f"## Unbounded places (ω) of {r.scope} `{r.name}`", ""]
            for place in omega:
                pump = (r.pumping or {}).get(place)
                out.append(f"- `{place}`" + (f": {pumping_text(pump)}" if pump else ""))
        if r.deadlocks:
            out += ["", f"## Deadlocks of {r.scope} `{r.name}`", ""]
            for dead in r.deadlocks:
                marking = ", ".join(f"{p}={v}" for p, v in dead.marking.items()) or "(empty)"
                out.append(f"- `{marking}` after `{' '.join(dead.trace) or '(m0)'}`")
    notes = [f"- {r.scope} `{r.name}`: {skeleton_note(r)}" for r in report.results if r.over_approximated]
    if notes:
        out += ["", "## What is approximated", ""] + notes
    return "\n".join(out) + "\n"
