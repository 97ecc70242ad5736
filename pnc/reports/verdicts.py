"""The analysis report rendered: JSON (`Report.to_json`, stable and documented
in docs/analysis.md), text for people, markdown for CI summaries.  Nothing
unknown is ever printed as a verdict.
"""

from __future__ import annotations

import json
import re
import textwrap

from pnc.analysis.results import CAVEATED, Report, ScopeResult, skeleton_caveat
from pnc.reports import properties as words
from pnc.reports.numbers import count_text, counted, short_count


def render(report: Report, fmt: str) -> str:
    if fmt == "json":
        return json.dumps(report.to_json(), indent=2) + "\n"
    if fmt == "markdown":
        return render_markdown(report)
    return render_text(report)


def _verdict(value) -> str:
    return {True: "yes", False: "no", None: "unknown"}.get(value, str(value))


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


def after_complete(r: ScopeResult) -> str:
    """What a complete exploration's status adds when the work after it stopped (the memory ceiling
    reached before the terminal SCCs): "" when it did not."""
    if r.stop_reason != "memory":
        return ""
    return (", then stopped (memory) before the terminal SCCs: liveness, reversibility and the home "
            "marking are unknown")


def _scope_text(r: ScopeResult) -> list[str]:
    own = r.transitions - len(r.environment)
    lines = [f"{r.scope} {r.name}: {counted(r.places, 'place')}, {counted(own, 'transition')}"
             + (f" (and {len(r.environment)} of the environment that closes it)" if r.environment else "")]
    if r.module_alone():
        lines.append(f"  analysed {r.module_alone()[0].removeprefix('for ')}: its verdicts need not hold in the "
                     "composed model (a place declared a port of the module is fed or drained instead)")
    status = "complete" + after_complete(r) if r.complete else f"INCOMPLETE (stopped: {r.stop_reason})"
    engine = r.engine + (f", {r.reduction}" if r.reduction else "")
    lines.append(f"  exploration: {status}; engine {engine}; "
                 f"{counted(r.explored_states, 'state')} explored in {r.seconds:.2f} s")
    lines += _skeleton_line(r)
    if r.properties_only:
        return lines + _properties_text(r)
    lines.append(f"  states: {count_text(r.states)}   edges (firings): {count_text(r.edges)}{_holds_for(r, 'states')}")
    lines.append(f"  bounded: {_verdict(r.bounded)}   {bounds_text(r)}{_holds_for(r, 'bounded')}")
    if r.untimed_bounds:
        raised = [f"{p}: {v} untimed, {r.bounds[p]} timed" for p, v in r.untimed_bounds.items()
                  if v != r.bounds.get(p)]
        lines.append(f"    raised for the timed runs (tokens in flight): {names_text(raised)}")
    for place, pump in (r.pumping or {}).items():
        lines.append(f"    ω {place}: {pumping_text(pump, r.pumping)}")
    if r.transitions == len(r.environment):  # a module of shared places
        lines.append("  places only: no transition of its own to verify; deadlock-freedom, liveness and "
                     "reversibility are verdicts of the modules around it")
        return lines
    lines += _deadlocks_text(r)
    lines.append(f"  dead transitions: {names_text(r.dead_transitions)}{_holds_for(r, 'dead_transitions')}")
    if r.composition:
        lines.append(f"  from the modules alone ({r.composition['rule']}, docs/analysis.md): bounds of "
                     f"{names_text(r.composition['bounds'])}; dead: {names_text(r.composition['dead_transitions'])}")
    live_note = "" if r.live is None or r.live or r.live_transitions is None else \
        f" ({len(r.live_transitions)} of the transitions are live)"
    lines.append(f"  live (L4, every transition): {_verdict(r.live)}{live_note}{_holds_for(r, 'live')}")
    lines.append(f"  reversible: {_verdict(r.reversible)}   home marking: {_verdict(r.home_marking)}"
                 + ("" if r.terminal_components is None else f"   terminal SCCs: {r.terminal_components}")
                 + _holds_for(r, "reversible"))
    capped = {kind: "" if r.invariants_complete.get(kind, True) else " (search capped)" for kind in "pt"}
    lines.append(f"  P-invariants: {len(r.p_invariants)}{capped['p']}   "
                 f"T-invariants: {len(r.t_invariants)}{capped['t']}   conservative: {_verdict(r.conservative)}")
    return lines + _timed_text(r) + _properties_text(r) + _model_notes(r)


def _deadlocks_text(r: ScopeResult) -> list[str]:
    """The deadlock-freedom verdict, then each deadlock found with its trace."""
    untimed_only = words.deadlock_free_untimed_only(r)
    lines = [f"  deadlock-free: {_verdict(r.deadlock_free)}{_holds_for(r, 'deadlock_free')}"
             + (f"   [untimed only: {untimed_only}]" if untimed_only else "")
             + ("" if r.quiescent_states is None else
                f"   quiescent markings (only the environment can move): {r.quiescent_states:,}")]
    for number, dead in enumerate(r.deadlocks, 1):
        marking = ", ".join(f"{p}={v}" for p, v in dead.marking.items()) or "(empty)"
        lines.append(f"    deadlock {number}: {marking}")
        kind = "shortest trace" if r.engine == "explicit" else "trace"
        lines.append(f"      {kind} ({_firings(len(dead.trace))}):" + ("" if dead.trace else " m0 itself"))
        for name, span in zip(dead.trace, dead.trace_spans):
            lines.append(f"        {name}  ({span})")
    return lines


def _model_notes(r: ScopeResult) -> list[str]:
    """What the verdicts assumed of the model: its environment, priorities, guards and random draws."""
    lines = [f"  environment: {note}" for note in r.closure]
    if r.priorities != "none":
        lines.append(f"  priorities (ip): {r.priorities}" + (" (every enabled transition may fire, as while a "
                     "higher one is busy)" if r.priorities == "ignored" else " (only the highest enabled fire)"))
    if r.guarded_transitions:
        lines.append(f"  guarded transitions: {names_text(r.guarded_transitions)}")
    if r.random_draws:
        lines.append(f"  random draws: {names_text(r.random_draws)} (each a free choice over its range: the "
                     "verdicts hold for every value drawn, whatever the seed)")
    return lines


#: the verdicts of `ScopeResult.over_approximated`, in words
SKELETON_WORDS = {"deadlock_free": "deadlock-freedom", "deadlocks": "the deadlocks", "live": "liveness",
                  "live_transitions": None, "reversible": "reversibility", "home_marking": "the home marking",
                  "states": "the state count", "edges": "the edge count",
                  "quiescent_states": "the quiescent markings"}


def skeleton_note(r: ScopeResult) -> str:
    """Which verdicts hold for the P/T skeleton only, and the real reasons why."""
    reasons = r.approximation_reasons()
    verdicts = [word for word in (SKELETON_WORDS.get(name, name) for name in r.over_approximated) if word]
    listed = ", ".join(verdicts[:-1]) + " and " + verdicts[-1] if len(verdicts) > 1 else "".join(verdicts)
    return (f"{listed[0].upper()}{listed[1:]} hold for the P/T skeleton only, because {' and '.join(reasons)}; "
            "bounds and safety hold for the model itself.")


def open_module_note(r: ScopeResult, composed: ScopeResult | None) -> str | None:
    """For a module unbounded only because its environment feeds it at will:
    what the composed model says (a controls engineer reads "unbounded" as a
    fault of the machine, not of the module's test harness)."""
    if r.scope != "module" or r.bounded is not False or composed is None or composed.bounded is not True:
        return None
    return (f"Module {r.name} is unbounded when analysed alone, its input ports fed by an environment that does "
            f"not wait for the rest of the machine; in the composed model its neighbours pace it, and every place "
            f"is bounded (model {composed.name}).")


def pumping_text(pump: dict, pumping: dict | None = None) -> str:
    """An ω witness as it replays: the prefix, then the loop; a loop that
    takes from places already ω there (`pump_first`) repeats with their own
    loops (from `pumping`, every place's witness) before it in each round."""
    first = [q for q in pump.get("pump_first") or ()]
    feeding = [t for q in first for t in ((pumping or {}).get(q) or {}).get("loop", ())]
    loop = " ".join(feeding + list(pump["loop"]))
    text = f"fire {' '.join(pump['prefix'])}, then repeat {loop}" if pump["prefix"] else f"repeat {loop} from m0"
    if first:
        names = " and ".join(first)
        text += (f" (each round pumps {names} first, by {'their' if len(first) > 1 else 'its'} own loop "
                 f"{' '.join(feeding)})" if feeding else f" (each round needs {names} pumped first: see its witness)")
    return text


def _firings(n: int) -> str:
    return f"{n} firing" + ("" if n == 1 else "s")


def _holds_for(r: ScopeResult, verdict: str) -> str:
    """The tags a verdict carries where it stands: "timed too", and what
    limits it (ScopeResult.caveats)."""
    # the places behind "module alone" and the skeleton's reasons are said
    # once, under the scope's heading (`_skeleton_line`)
    tags = (["timed too"] if words.timed_too(r, verdict) else []) + [_short(c) for c in r.caveats(verdict)]
    return "".join(f"   [{tag}]" for tag in tags)


def _short(caveat: str) -> str:
    """A caveat's few words, its reasons left to the scope's heading:
    "for the P/T skeleton only", "for module A alone"."""
    return caveat.split(";")[0].split(":")[0]


def _skeleton_line(r: ScopeResult) -> list[str]:
    """Why the verdicts tagged "for the P/T skeleton only" are so, once per
    scope rather than beside each of them."""
    caveats = [c for v in CAVEATED for c in r.caveats(v)] + [c for p in r.properties for c in r.property_caveats(p)]
    tagged = skeleton_caveat(r) in caveats
    if not r.over_approximated or not tagged:
        return []
    return [f"  why [for the P/T skeleton only]: {' and '.join(r.approximation_reasons())}"]


def _timed_text(r: ScopeResult) -> list[str]:
    return [f"  {line}" for line in words.timed_summary(r)]


def _properties_text(r: ScopeResult) -> list[str]:
    if not r.properties:
        return []
    lines = [f"  properties: {len(r.properties)} ({words.counts(r.properties)})"]
    for prop in r.properties:
        timed = words.timed_text(prop, r)
        tags = (["timed too"] if timed == "timed too" else []) + [_short(c) for c in r.property_caveats(prop)]
        tag = "".join(f"   [{t}]" for t in tags)
        described = f'   "{prop.description}"' if prop.description else ""
        lines.append(f"    {prop.id}: {words.value_text(prop)}{tag}{described}")
        how = words.method_text(prop)
        lines.append(f"      {prop.formula}: {words.meaning(prop)}" + (f", {how}" if how else ""))
        witness = words.witness_text(prop)
        if witness:
            lines.append(f"      {witness[0]}: {witness[1]}")
        if timed and timed != "timed too":
            lines.append(f"      timed runs: {timed}")
    return lines


# --------------------------------------------------------------------------
# Instances of one template whose verdicts agree are said once


def _instance_signature(r: ScopeResult) -> tuple[str, ...]:
    """The text block of a module, with its own names (places, transitions,
    properties, the module's) replaced by their positions and the run time
    left out: two instances of a template with the same signature have the
    same verdicts, told in their own names."""
    names = [*r.own_names, *(p.id for p in r.properties), r.name]
    position = {name: f"\x00{n}\x00" for n, name in enumerate(names)}
    pattern = re.compile("(?<![A-Za-z0-9_])(" + "|".join(re.escape(n) for n in sorted(position, key=len, reverse=True))
                         + ")(?![A-Za-z0-9_])")
    lines = [re.sub(r" in \d+\.\d+ s$", "", line) for line in _scope_text(r)]
    return tuple(pattern.sub(lambda m: position[m.group(1)], line) for line in lines)


def instance_groups(results) -> list[tuple[ScopeResult, tuple[ScopeResult, ...]]]:
    """The results to show, each with the instances it stands for: the
    first instance of a template stands for every later one whose verdicts
    agree with it (itself included; a result that is no instance, or agrees
    with none, stands for itself alone). The text, Markdown and HTML reports
    all group so."""
    groups: dict[object, list[ScopeResult]] = {}
    for r in results:
        key = (r.template, _instance_signature(r)) if r.scope == "module" and r.template else id(r)
        groups.setdefault(key, []).append(r)
    return [(members[0], tuple(members)) for members in groups.values()]


def instances_text(members: tuple[ScopeResult, ...], results) -> str | None:
    """"the same verdicts for all 22 instances of AngleAxis: HNa, ...", or
    None for a result that stands for itself alone."""
    if len(members) < 2:
        return None
    template = members[0].template
    instances = sum(1 for r in results if r.scope == "module" and r.template == template)
    share = f"all {instances}" if instances == len(members) else f"{len(members)} of the {instances}"
    return (f"the same verdicts for {share} instances of {template}: {', '.join(m.name for m in members)} "
            f"(told for {members[0].name}; each of the others in its own names)")


def render_text(report: Report) -> str:
    legend = textwrap.wrap(words.LEGEND, 110)
    if any(r.over_approximated for r in report.results):
        legend += [""] + textwrap.wrap(words.SKELETON_LEGEND, 110)
    out = [f"pnc {report.pnc_version} analysis of {report.model}", "", *legend, ""]
    composed = next((r for r in report.results if r.scope == "model"), None)
    for result, members in instance_groups(report.results):
        note = open_module_note(result, composed)
        block = _scope_text(result)
        together = instances_text(members, report.results)
        if together:
            block.insert(1, "  " + together)
        out += block + ([f"  {note}"] if note else []) + [""]
    return "\n".join(out)
def _markdown_verdict(r: ScopeResult, verdict: str) -> str:
    tags = (["timed too"] if words.timed_too(r, verdict) else []) + r.caveats(verdict)
    return _verdict(getattr(r, verdict)) + "".join(f", {_cell(tag)}" for tag in tags)


def _markdown_properties(r: ScopeResult, together: str | None = None) -> list[str]:
    if not r.properties:
        return []
    out = ["", f"## Properties of {r.scope} {_code(r.name)}", *(["", _cell(together[0].upper() + together[1:]) + "."]
                                                              if together else []), "",
           "| property | untimed | timed runs | what it means | formula |", "| --- | --- | --- | --- | --- |"]
    for prop in r.properties:
        meaning = words.meaning(prop)
        witness = words.witness_text(prop)
        if witness:
            meaning += f" ({witness[0]} {_code(witness[1])})"
        how = words.method_text(prop)
        described = f" ({prop.description})" if prop.description else ""
        caveats = "".join(f" ({_cell(c)})" for c in r.property_caveats(prop))
        out.append(f"| {_code(prop.id)}{_cell(described)} | {words.value_text(prop)}{caveats} "
                   f"| {_cell(words.timed_text(prop, r)) or words.NOT_ASKED} | {_cell(meaning)}{', ' + how if how else ''} "
                   f"| {_code(prop.formula)} |")
    return out


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _code(text) -> str:
    """`text` as a Markdown code span inside a table: a model name may hold backticks and `|`
    (`'a`|b'`), which would end the span or split the cell and forge a verdict column.  The fence
    is longer than any run of backticks inside; `|` is escaped, as GitHub's tables need."""
    text = _cell(str(text))
    longest = max((len(run) for run in re.findall(r"`+", text)), default=0)
    fence = "`" * (longest + 1)
    padded = f" {text} " if longest or text.startswith(" ") else text
    return f"{fence}{padded}{fence}"


def render_markdown(report: Report) -> str:
    out = [f"# Analysis of {_code(report.model)} (pnc {report.pnc_version})", "", words.LEGEND, "",
           ("| scope | name | complete | states | edges | bounded | k | deadlock-free | live | reversible |"
            " dead transitions | guarded | properties |"),
           "| --- | --- | --- | ---: | ---: | --- | ---: | --- | --- | --- | --- | ---: | --- |"]
    shown = instance_groups(report.results)
    together = {r.name: instances_text(members, report.results) for r, members in shown}
    for r, _ in shown:
        dead = "unknown" if r.dead_transitions is None else str(len(r.dead_transitions))
        k = "" if r.k_bound is None else r.k_bound
        behaviour = (f"| {_markdown_verdict(r, 'deadlock_free')} | {_markdown_verdict(r, 'live')} "
                     f"| {_markdown_verdict(r, 'reversible')} ")
        if r.transitions == len(r.environment):  # a module of shared places: verdicts of the modules around it
            behaviour, dead = "| places only | | ", ""
        name = _code(r.name) + (f" ({_cell(together[r.name])})" if together[r.name] else "")
        out.append(f"| {r.scope} | {name} | {_verdict(r.complete)} | {short_count(r.states)} "
                   f"| {short_count(r.edges)} | {_markdown_verdict(r, 'bounded')} | {k} {behaviour}"
                   f"| {dead} | {len(r.guarded_transitions)} | {words.counts(r.properties) or 'none'} |")
    for r, _ in shown:
        out += _markdown_properties(r, together[r.name])
        omega = [p for p, b in r.bounds.items() if b == "omega"]
        if omega:
            out += ["", f"## Unbounded places (ω) of {r.scope} {_code(r.name)}", ""]
            for place in omega:
                pump = (r.pumping or {}).get(place)
                out.append(f"- {_code(place)}" + (f": {pumping_text(pump, r.pumping)}" if pump else ""))
        if r.deadlocks:
            out += ["", f"## Deadlocks of {r.scope} {_code(r.name)}", ""]
            for dead in r.deadlocks:
                marking = ", ".join(f"{p}={v}" for p, v in dead.marking.items()) or "(empty)"
                out.append(f"- {_code(marking)} after {_code(' '.join(dead.trace) or '(m0)')}")
    notes = [f"- {r.scope} {_code(r.name)}" + (f" (and {len(members) - 1} more instances of {r.template})"
                                               if len(members) > 1 else "") + f": {skeleton_note(r)}"
             for r, members in shown if r.over_approximated]
    if notes:
        out += ["", "## What is approximated", ""] + notes
    return "\n".join(out) + "\n"
