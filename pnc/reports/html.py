"""Reports a person opens and shows: one self-contained HTML file.

`analysis_html` (`pnc analyse --format html`): a summary table of every
scope, the composed model first, then per scope its picture, its verdicts,
the deadlocks with their firing sequences and the source line of each step,
the unbounded places with how they grow, the invariants, and what each
verdict is approximated by.  `simulation_html` (`pnc simulate --report`):
the plots of the run, its end and final marking, and the trace.

Everything is inside the one file: CSS inline, pictures as data: URIs (SVG
from Graphviz, PNG from matplotlib), no script, no font, no link out, so it
opens offline and can be mailed.  The page is laid out by report.html.j2;
this module computes what it shows.  Without Graphviz or matplotlib the
report still renders, and says which pictures are missing and why.
"""

from __future__ import annotations

import base64
import html
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import jinja2

from pnc.analysis.results import Report, ScopeResult
from pnc.errors import PncError
from pnc.model import Model, Module
from pnc.reports import properties as words
from pnc.reports import verdicts
from pnc.reports.highlight import highlighted, stylesheet
from pnc.reports.numbers import counted, short_count

#: scopes with deadlocks and at most this many states get their state graph drawn
MAX_STATE_GRAPH = 60


@dataclass
class Figure:
    """A picture in the page: a data: URI, or the reason it is missing."""

    title: str
    uri: str | None = None
    missing: str | None = None
    anchor: str | None = None


@dataclass
class Row:
    label: str
    value: str
    verdict: str = ""  # "yes" | "no" | "unknown" | "" (not a verdict): the colour
    note: str = ""
    holds: str = ""    # which runs the verdict is about ("" when it is not a verdict)
    caveat: str = ""   # what limits the verdict (ScopeResult.caveats), shown in its own cell


@dataclass
class Step:
    transition: str
    where: str
    line: str  # highlighted HTML of the source line ("" when there is none)


@dataclass
class PropertyView:
    """One property's row: its answer for the untimed and the timed runs."""

    id: str
    description: str
    formula: str        # highlighted HTML
    value: str
    verdict: str        # the colour of the untimed answer
    meaning: str
    timed: str          # the answer for every timed run, in words ("" when not asked)
    timed_verdict: str
    steps: list[Step]   # the untimed witness, each step with its source line
    steps_label: str
    where: str          # file:line:col of the property
    caveat: str = ""    # what limits the answer (ScopeResult.property_caveats)


@dataclass
class Section:
    anchor: str
    heading: str
    subtitle: str
    result: ScopeResult
    rows: list[Row]
    figure: Figure | None
    see_figure: tuple[str, str] | None  # (anchor, title) of a template's picture drawn elsewhere
    deadlocks: list[tuple[str, list[Step]]] = field(default_factory=list)
    omega: list[tuple[str, str]] = field(default_factory=list)
    invariants: list[str] = field(default_factory=list)
    t_invariants: list[str] = field(default_factory=list)
    approximations: list[str] = field(default_factory=list)
    state_graph: Figure | None = None
    properties: list[PropertyView] = field(default_factory=list)
    property_counts: str = ""
    timed_summary: list[str] = field(default_factory=list)
    summary_notes: tuple[str, ...] = ()  # bounded, deadlock-free, live, reversible: "timed too", "untimed only"
    summary_caveats: tuple[tuple[str, str], ...] = ()  # the same four: (short, whole) caveat, or ("", "")
    problem: bool = False
    places_only: bool = False  # a module of shared places: nothing of its own to verify


def _environment() -> jinja2.Environment:
    folder = resources.files("pnc.reports")
    environment = jinja2.Environment(
        loader=jinja2.FunctionLoader(lambda name: (folder / name).read_text(encoding="utf-8")),
        undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
        autoescape=True)
    environment.filters["count"] = short_count
    return environment


def _css() -> str:
    return (resources.files("pnc.reports") / "report.css").read_text(encoding="utf-8") + stylesheet()


def data_uri(data: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


# --------------------------------------------------------------------------
# Pictures


def _net_figure(picture, title: str, anchor: str | None = None) -> Figure:
    from pnc.reports.drawing import rendered

    try:
        return Figure(title, data_uri(rendered(picture, "svg"), "image/svg+xml"), anchor=anchor)
    except PncError as problem:  # no Graphviz: the report still tells everything else
        return Figure(title, missing=problem.diagnostics[0].message + (
            f" ({problem.diagnostics[0].hint})" if problem.diagnostics[0].hint else ""), anchor=anchor)


def _scope_figure(model: Model, result: ScopeResult, drawn_templates: dict[str, str]) -> tuple:
    """(figure, see_figure) of a scope: the module's picture, a template's
    once (the later instances point at it), the composition for the model."""
    from pnc.reports import drawing

    marking = drawing.initial_marking(model)
    if result.scope == "model":
        pictures, _ = drawing.pictures(model, marking=marking)
        title = "the composed model" if len(pictures) == 1 else "the composition: modules and the places they share"
        return _net_figure(pictures[0], title), None
    module = next((m for m in model.modules if m.name == result.name), None)
    if module is None:
        return None, None
    if module.instance_of:
        if module.instance_of in drawn_templates:
            return None, (drawn_templates[module.instance_of], f"template {module.instance_of}")
        anchor = f"template-{_slug(module.instance_of)}"
        drawn_templates[module.instance_of] = anchor
        instances = [m for m in model.modules if m.instance_of == module.instance_of]
        picture = drawing.module_picture(model, module, marking, instances)
        return _net_figure(picture, f"template {module.instance_of}, drawn once for its "
                                    f"{len(instances)} instances", anchor), None
    return _net_figure(drawing.module_picture(model, module, marking), f"module {module.name}"), None


def _state_graph_figure(model: Model, result: ScopeResult) -> Figure | None:
    """The reachability graph of a small scope with deadlocks, with their traces in red."""
    if not result.deadlocks or not result.complete or (result.states or 0) > MAX_STATE_GRAPH:
        return None
    from pnc.analysis.analyse import close_model, close_module
    from pnc.model.net import net_of
    from pnc.reports import drawing

    module = next((m for m in model.modules if m.name == result.name), None)
    closed = close_model(model)[0] if result.scope == "model" else close_module(model, module)[0]
    try:
        graph = drawing.state_graph(net_of(closed), result.priorities if result.priorities == "filter" else "ignored")
    except PncError:
        return None
    picture = drawing.reachability_picture(graph, f"reachability graph of {result.scope} {result.name}",
                                           [dead.trace for dead in result.deadlocks])
    return _net_figure(picture, "the reachability graph: deadlocks and the shortest trace to each in red")


# --------------------------------------------------------------------------
# Verdicts


def _verdict(value) -> str:
    return {True: "yes", False: "no", None: "unknown"}.get(value, str(value))


def _rows(r: ScopeResult) -> list[Row]:
    exploration = "complete" + verdicts.after_complete(r) if r.complete else f"stopped ({r.stop_reason})"
    how = f"engine {r.engine}" + (f", {r.reduction}" if r.reduction else "")
    untimed_only = words.deadlock_free_untimed_only(r)
    deadlock_note = (f"{len(r.deadlocks)} listed below" if r.deadlocks else
                     "" if r.quiescent_states is None else
                     f"{r.quiescent_states:,} quiescent marking{'s' if r.quiescent_states != 1 else ''}: only the "
                     "environment can move (waiting for input, not a deadlock)")
    if untimed_only:
        deadlock_note = "; ".join(filter(None, [untimed_only[0].upper() + untimed_only[1:], deadlock_note]))
    explored = short_count(r.explored_states) + (" state" if r.explored_states == 1 else " states")
    rows = [Row("exploration", f"{exploration}: {explored} in {r.seconds:.2f} s",
                "" if r.complete else "unknown", how),
            Row("reachable markings", short_count(r.states), "", _exact(r.states), holds="untimed runs"),
            Row("firings (edges)", short_count(r.edges), "", _exact(r.edges), holds="untimed runs"),
            Row("bounded", _verdict(r.bounded), _verdict(r.bounded), verdicts.bounds_text(r), _holds(r, "bounded")),
            Row("safe (1-bounded)", _verdict(r.safe), _neutral_no(r.safe), holds=_holds(r, "safe")),
            Row("deadlock-free", _verdict(r.deadlock_free), _verdict(r.deadlock_free), deadlock_note,
                _holds(r, "deadlock_free")),
            Row("dead transitions", verdicts.names_text(r.dead_transitions),
                "unknown" if r.dead_transitions is None else ("no" if r.dead_transitions else "yes"),
                holds=_holds(r, "dead_transitions")),
            Row("live (L4, every transition)", _verdict(r.live), _verdict(r.live),
                "" if r.live is None or r.live or r.live_transitions is None
                else f"{len(r.live_transitions)} of {r.transitions} transitions are live", _holds(r, "live")),
            Row("reversible", _verdict(r.reversible), _verdict(r.reversible), holds=_holds(r, "reversible")),
            Row("home marking", _verdict(r.home_marking), _verdict(r.home_marking), holds=_holds(r, "home_marking")),
            Row("conservative", _verdict(r.conservative), _neutral_no(r.conservative),
                holds=_holds(r, "conservative"))]
    if r.untimed_bounds:
        raised = [f"{p}: {v} untimed, {r.bounds[p]} timed" for p, v in r.untimed_bounds.items()
                  if v != r.bounds.get(p)]
        if raised:
            rows[3].note += f"; raised for the timed runs (tokens in flight): {verdicts.names_text(raised)}"
    return [_qualified(row, r) for row in rows]


#: a row's label -> the ScopeResult verdict whose caveats it carries
ROW_VERDICTS = {"reachable markings": "states", "firings (edges)": "states", "bounded": "bounded",
                "safe (1-bounded)": "safe", "deadlock-free": "deadlock_free", "dead transitions": "dead_transitions",
                "live (L4, every transition)": "live", "reversible": "reversible", "home marking": "home_marking"}


def _qualified(row: Row, r: ScopeResult) -> Row:
    """The row with its verdict's caveats; a "yes" that holds only under
    them is not shown as plain good news."""
    caveats = r.caveats(ROW_VERDICTS[row.label]) if row.label in ROW_VERDICTS else []
    if not caveats:
        return row
    row.caveat = "; ".join(caveats)
    if row.verdict == "yes":
        row.verdict = "qualified"
    return row


def _summary_caveat(r: ScopeResult, verdict: str) -> tuple[str, str]:
    """(the few words in the verdict table's cell, the whole caveat)."""
    caveats = r.caveats(verdict)
    if not caveats:
        return "", ""
    short = "; ".join(c.split(":")[0].split(";")[0] for c in caveats)
    return short, "; ".join(caveats)


def _summary_note(r: ScopeResult, verdict: str) -> str:
    """Beside a verdict in the summary: whether it holds for the timed runs
    too; for a deadlock-free "yes" that does not, say so (it is the verdict a
    controls engineer reads first)."""
    if words.timed_too(r, verdict):
        return "timed too"
    return "untimed only" if verdict == "deadlock_free" and words.deadlock_free_untimed_only(r) else ""


def _neutral_no(value) -> str:
    """The colour of a verdict that is a fact, not a fault, when it is "no"
    (more than one token in a place, a changing token count)."""
    return "" if value is False else _verdict(value)


def _holds(r: ScopeResult, verdict: str) -> str:
    return "untimed and timed runs" if words.timed_too(r, verdict) else "untimed runs"


def _exact(value: int | None) -> str:
    return f"exactly {value:,}" if value is not None and value >= 10**9 else ""


def _equation(vector: dict, m0: dict[str, int] | None) -> str:
    terms = " + ".join(name if weight == 1 else f"{weight}·{name}" for name, weight in vector.items())
    if m0 is None:
        return terms
    return f"{terms} = {sum(weight * m0.get(name, 0) for name, weight in vector.items())}"


def _steps(trace, spans) -> list[Step]:
    steps = []
    for name, where in zip(trace, list(spans) + [""] * (len(trace) - len(spans))):
        steps.append(Step(name, where, _source_line(where)))
    return steps


def _source_line(where: str) -> str:
    """The highlighted text of `file:line:col`, or "" when it cannot be read."""
    try:
        file, line, _ = where.rsplit(":", 2)
        text = Path(file).read_text(encoding="utf-8").splitlines()[int(line) - 1]
    except (ValueError, OSError, IndexError, UnicodeDecodeError):
        return ""
    return highlighted(text.strip()).rstrip("\n")


def _approximations(r: ScopeResult, composed: ScopeResult | None) -> list[str]:
    notes = [note] if (note := verdicts.open_module_note(r, composed)) else []
    if not r.complete:
        notes.append(f"The exploration stopped ({r.stop_reason}) after {r.explored_states:,} states: verdicts that "
                     "need the whole state space are unknown; bounds come from invariants where they are proven.")
    if r.over_approximated:
        notes.append(verdicts.skeleton_note(r))
    if r.priorities == "ignored":
        notes.append("Priorities (ip) are ignored: every enabled transition may fire, as while a higher one is "
                     "busy firing; this over-approximates the timed model.")
    elif r.priorities == "filter":
        notes.append("Priorities (ip) filter: only the highest enabled priority fires (the classical rule).")
    if r.composition:
        notes.append(f"From the modules alone ({r.composition['rule']}, docs/analysis.md): the bounds of "
                     f"{verdicts.names_text(r.composition['bounds'])} and the dead transitions "
                     f"{verdicts.names_text(r.composition['dead_transitions'])} come from each module explored "
                     "on its own, with the places it shares left free; they hold for the composed model.")
    notes += [f"Environment: {note}" for note in r.closure]
    return notes


def _property_views(r: ScopeResult, spans: dict[str, str]) -> list[PropertyView]:
    views = []
    for prop in r.properties:
        timed = words.timed_text(prop, r)
        witness = words.witness_text(prop)
        trace = list(prop.witness or ()) + list(prop.loop or ())
        views.append(PropertyView(
            id=prop.id, description=prop.description, formula=highlighted(prop.formula).strip(),
            value=words.value_text(prop), verdict=_answer_colour(prop.value, prop.kind),
            meaning=words.meaning(prop) + (f", {words.method_text(prop)}" if prop.method else ""),
            timed=timed, timed_verdict="" if not timed else "unknown" if prop.timed.get("value") is None else
            _answer_colour(prop.timed["value"], prop.kind),
            steps=_steps(trace, [spans.get(name, "") for name in trace]) if witness else [],
            steps_label=("after firing" + (f", then repeating {' '.join(prop.loop)}" if prop.loop else ""))
            if witness else "", where=prop.span, caveat="; ".join(r.property_caveats(prop))))
        if views[-1].caveat and views[-1].verdict == "yes":
            views[-1].verdict = "qualified"
    return views


def _property_counts(r: ScopeResult) -> str:
    """'1 true', and the scope's caveat when some answer carries one."""
    caveats = dict.fromkeys(c.split(";")[0] for p in r.properties for c in r.property_caveats(p))
    return words.counts(r.properties) + "".join(f" ({c})" for c in caveats)


def _answer_colour(value, kind) -> str:
    """An answer's colour (`PropertyKind.colour`: AG true and a finite bound
    are good news, AG false and ω bad, EF neither)."""
    return "unknown" if value is None else kind.colour(value)


def _section(model: Model, r: ScopeResult, drawn_templates: dict[str, str], pictures: bool,
             spans: dict[str, str], composed: ScopeResult | None) -> Section:
    module = next((m for m in model.modules if m.name == r.name), None) if r.scope == "module" else None
    figure, see = _scope_figure(model, r, drawn_templates) if pictures else (None, None)
    m0 = {p: t if isinstance(t, int) else len(t) for p, t in model.dynamics.m0}
    section = Section(
        anchor=f"{r.scope}-{_slug(r.name)}", heading=f"{r.scope} {r.name}", subtitle=_subtitle(module, r),
        result=r, rows=_rows(r), figure=figure, see_figure=see,
        deadlocks=[(", ".join(f"{p}={v}" for p, v in d.marking.items()) or "(empty)",
                    _steps(d.trace, d.trace_spans)) for d in r.deadlocks],
        omega=[(place, verdicts.pumping_text(pump, r.pumping)) for place, pump in (r.pumping or {}).items()],
        invariants=[_equation(v, m0) for v in r.p_invariants],
        t_invariants=[_equation(v, None) for v in r.t_invariants],
        approximations=_approximations(r, composed),
        state_graph=_state_graph_figure(model, r) if pictures else None,
        properties=_property_views(r, spans), property_counts=_property_counts(r),
        timed_summary=words.timed_summary(r),
        summary_notes=tuple(_summary_note(r, v) for v in ("bounded", "deadlock_free", "live", "reversible")),
        summary_caveats=tuple(_summary_caveat(r, v) for v in ("bounded", "deadlock_free", "live", "reversible")))
    section.places_only = r.transitions == len(r.environment)
    if section.places_only:
        section.rows = [row for row in section.rows if row.label in ("exploration", "bounded", "safe (1-bounded)")]
        section.approximations.insert(0, "This module has places only (shared with the modules that use them): "
                                         "deadlock, liveness and reversibility are verdicts of the modules around it.")
    section.problem = any(row.verdict in ("no", "unknown") for row in section.rows) or any(
        view.verdict == "no" for view in section.properties)
    return section


def _transition_spans(model: Model) -> dict[str, str]:
    """Each transition's declaration as `file:line:col`, by name (a split
    net's `t:complete` too, for the timed witnesses)."""
    from pnc.model.net import net_of

    net = net_of(model)
    spans = {name: str(span) for name, span in zip(net.transitions, net.transition_spans) if span}
    return spans | {f"{name}:complete": span for name, span in spans.items()}


def _subtitle(module: Module | None, r: ScopeResult) -> str:
    own = r.transitions - len(r.environment)
    parts = [f"{counted(r.places, 'place')}, {counted(own, 'transition')}"
             + (f" (and {len(r.environment)} of the environment that closes it)" if r.environment else "")]
    if module is not None and module.instance_of:
        parts.insert(0, f"{module.instance_of}({', '.join(text for _, text in module.arguments)})")
    if module is not None and module.title:
        parts.insert(0, module.title)
    return " · ".join(parts)


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else f"_{ord(c):x}" for c in name)


def _sources(model: Model) -> list[tuple[str, str]]:
    listed = []
    for source in model.sources:
        try:
            text = Path(source.path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError):
            continue
        if source.path.endswith(".pn"):
            listed.append((source.path, highlighted(text)))
        else:
            listed.append((source.path, html.escape(text)))
    return listed


def analysis_html(report: Report, model: Model, pictures: bool = True, migration=None, warnings=()) -> str:
    """The whole analysis report as one HTML page.  `migration`, for a model read from GPenSIM files:
    its migration score (pnc.frontend.gpensim.processors.MigrationScore), shown with the `warnings`
    about the processor logic pnc left out or approximated."""
    drawn_templates: dict[str, str] = {}
    ordered = sorted(report.results, key=lambda r: r.scope != "model")  # the composed model first
    spans = _transition_spans(model)
    composed = next((r for r in report.results if r.scope == "model"), None)
    sections = []
    for r, members in verdicts.instance_groups(ordered):  # agreeing instances of a template: one section
        section = _section(model, r, drawn_templates, pictures, spans, composed)
        together = verdicts.instances_text(members, report.results)
        if together:
            section.subtitle += f" · {together}"
        sections.append(section)
    return _environment().get_template("report.html.j2").render(
        kind="analysis", title=f"pnc analysis of {report.model}", version=report.pnc_version, model=model,
        sections=sections, sources=_sources(model), css=_css(), run=None, legend=words.LEGEND,
        not_asked=words.NOT_ASKED, migration=migration.line() if migration is not None else None,
        migration_notes=[f"{w.span.file}:{w.span.line}:{w.span.column}: {w.message}" for w in warnings
                         if "processor logic" in w.message])


# --------------------------------------------------------------------------
# A simulation run


@dataclass
class RunSummary:
    end: str
    reason: str
    events: int
    marking: str
    warnings: list[str]
    figures: list[Figure]
    trace: str
    trace_lines: int


def simulation_html(model: Model, run, trace: str, figures: list[Figure]) -> str:
    """`pnc simulate --report`: the run's plots, its end, and the trace."""
    from pnc.simulation.trajectory import format_decimal

    events = [e for e in run.events if e.kind in ("start", "complete")]
    flying = ", ".join(f"{t} (completes at {format_decimal(c, model.precision)})" for t, c in run.in_flight)
    summary = RunSummary(
        end=format_decimal(run.end_time, model.precision), reason=_reason(run.reason), events=len(events),
        marking=(", ".join(f"{p}={n}" for p, n in run.marking) or "(empty)")
        + (f"; firing: {flying}" if flying else ""),
        warnings=[line for line in trace.splitlines() if " warn " in line][:50],
        figures=figures, trace="\n".join(trace.splitlines()[:2000]), trace_lines=len(trace.splitlines()))
    return _environment().get_template("report.html.j2").render(
        kind="simulation", title=f"pnc simulation of {model.name}", version=_version(), model=model,
        sections=[], sources=_sources(model), css=_css(), run=summary, legend="", not_asked="")


#: the end of a run, in words (docs/semantics.md, "The end of a run")
REASONS = {"stop": "stop: the end time was reached", "quiescent": "quiescent: waiting for input from outside",
           "deadlock": "deadlock: nothing is firing and nothing can start"}


def _reason(reason: str) -> str:
    return REASONS.get(reason, reason)


def _version() -> str:
    from pnc.version import __version__

    return __version__
