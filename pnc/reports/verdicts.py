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


def _count(value) -> str:
    return "unknown" if value is None else f"{value:,}"


def _names(names, limit: int = 12) -> str:
    if names is None:
        return "unknown"
    if not names:
        return "none"
    shown = ", ".join(names[:limit])
    return shown + (f", ... ({len(names)} in all)" if len(names) > limit else "")


def _bounds_line(result: ScopeResult) -> str:
    omega = [p for p, b in result.bounds.items() if b == "omega"]
    unknown = [p for p, b in result.bounds.items() if b is None]
    parts = []
    if result.k_bound is not None:
        parts.append(f"{result.k_bound}-bounded" + (" (safe)" if result.safe else ""))
    if omega:
        parts.append(f"unbounded places (ω): {_names(omega)}")
    if unknown:
        parts.append(f"no bound proven for {_names(unknown)}")
    return "; ".join(parts) or "no places"


def _scope_text(r: ScopeResult) -> list[str]:
    lines = [f"{r.scope} {r.name}: {r.places} places, {r.transitions} transitions"]
    status = "complete" if r.complete else f"INCOMPLETE (stopped: {r.stop_reason})"
    engine = r.engine + (f", {r.reduction}" if r.reduction else "")
    lines.append(f"  exploration: {status}; engine {engine}; {r.explored_states:,} states explored in {r.seconds:.2f} s")
    if r.properties_only:
        return lines + _properties_text(r)
    lines.append(f"  states: {_count(r.states)}   edges (firings): {_count(r.edges)}")
    lines.append(f"  bounded: {_verdict(r.bounded)}   {_bounds_line(r)}{_holds_for(r, 'bounds')}")
    if r.untimed_bounds:
        raised = [f"{p}: {v} untimed, {r.bounds[p]} timed" for p, v in r.untimed_bounds.items()
                  if v != r.bounds.get(p)]
        lines.append(f"    raised for the timed runs (tokens in flight): {_names(raised)}")
    for place, pump in (r.pumping or {}).items():
        lines.append(f"    ω {place}: fire {' '.join(pump['prefix']) or '(nothing)'}, "
                     f"then repeat {' '.join(pump['loop'])}")
    lines.append(f"  deadlock-free: {_verdict(r.deadlock_free)}{_holds_for(r, 'deadlock_free')}"
                 + ("" if r.quiescent_states is None else
                    f"   quiescent markings (only the environment can move): {r.quiescent_states:,}"))
    for number, dead in enumerate(r.deadlocks, 1):
        marking = ", ".join(f"{p}={v}" for p, v in dead.marking.items()) or "(empty)"
        lines.append(f"    deadlock {number}: {marking}")
        kind = "shortest trace" if r.engine == "explicit" else "trace"
        lines.append(f"      {kind} ({len(dead.trace)} firings):" + ("" if dead.trace else " m0 itself"))
        for name, span in zip(dead.trace, dead.trace_spans):
            lines.append(f"        {name}  ({span})")
    lines.append(f"  dead transitions: {_names(r.dead_transitions)}{_holds_for(r, 'dead_transitions')}")
    live_note = "" if r.live is None or r.live or r.live_transitions is None else \
        f" ({len(r.live_transitions)} of the transitions are live)"
    lines.append(f"  live (L4, every transition): {_verdict(r.live)}{live_note}")
    lines.append(f"  reversible: {_verdict(r.reversible)}   home marking: {_verdict(r.home_marking)}"
                 + ("" if r.terminal_components is None else f"   terminal SCCs: {r.terminal_components}"))
    lines.append(f"  P-invariants: {len(r.p_invariants)}{'' if r.invariants_complete.get('p', True) else ' (search capped)'}"
                 f"   T-invariants: {len(r.t_invariants)}{'' if r.invariants_complete.get('t', True) else ' (search capped)'}"
                 f"   conservative: {_verdict(r.conservative)}")
    lines += _timed_text(r) + _properties_text(r)
    for note in r.closure:
        lines.append(f"  environment: {note}")
    if r.priorities != "none":
        lines.append(f"  priorities (ip): {r.priorities}" + (" (every enabled transition may fire, as while a "
                     "higher one is busy)" if r.priorities == "ignored" else " (only the highest enabled fire)"))
    if r.guarded_transitions or r.priorities == "ignored":
        lines.append(f"  guarded transitions: {_names(r.guarded_transitions)}")
        lines.append("    (these verdicts are for the P/T skeleton only: " + ", ".join(r.over_approximated)
                     + "; bounds and safety hold for the guarded model)")
    return lines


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
    lines = [f"  timed runs (start/complete split of {_names(timed['split'])}): {status}, "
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
        out.append(f"| {r.scope} | `{r.name}` | {_verdict(r.complete)} | {_count(r.states)} | {_count(r.edges)} "
                   f"| {_verdict(r.bounded)} | {'' if r.k_bound is None else r.k_bound} | {_verdict(r.deadlock_free)} "
                   f"| {_verdict(r.live)} | {_verdict(r.reversible)} | {dead} | {len(r.guarded_transitions)} |")
    for r in report.results:
        if r.deadlocks:
            out += ["", f"## Deadlocks of {r.scope} `{r.name}`", ""]
            for dead in r.deadlocks:
                marking = ", ".join(f"{p}={v}" for p, v in dead.marking.items()) or "(empty)"
                out.append(f"- `{marking}` after `{' '.join(dead.trace) or '(m0)'}`")
    return "\n".join(out) + "\n"
