"""DEF structs -> pnc modules, the way GPenSIM v10's pnstruct reads them.

GPenSIM (png_process_DEF_files): a DEF's struct may have `PN_name`,
`set_of_Ps`, `set_of_Ts`, `set_of_As` (from, to, weight triples),
`set_of_Is` (inhibitor triples) and `set_of_Ports`.  A DEF with
`set_of_Ports` is a *module*; its ports are **transitions** (its own
transitions that meet the rest of the model), and its name is `PN_name`.
Places are global: a place declared in several DEFs is one place, and an arc
in one DEF may name another DEF's place or transition (an inter-modular
connector).  An arc given twice keeps the last weight (the incidence matrix
is overwritten).

pnc's modules have *place* ports.  So the importer derives them: a place of a
module is a port when a transition of another DEF touches it or another DEF
declares it (`in` when only this module takes from it, `out` when it only
gives to it, else `inout`); the GPenSIM transition ports are kept for the
processor files (`GpensimModule.ports`), which apply to them differently.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from pnc.errors import Diagnostic, Span, error
from pnc.frontend.gpensim.run import DefFile
from pnc.frontend.matlab.values import Cell, NumArray, Unknown, Value, describe, format_number, is_whole, span_of
from pnc.frontend.syntax import ModuleDecl
from pnc.model import INT, Arc, Literal, Place, Port, Transition
from pnc.model.arcs import ArcKind

DEF_FIELDS = ("PN_name", "set_of_Ps", "set_of_Ts", "set_of_As", "set_of_Is", "set_of_Ports")
IGNORED_FIELDS = {
    "FN_name": "a name GPenSIM v10 does not read (it reads PN_name); pnc keeps it as the module's title",
    "set_of_IOPorts": "not a GPenSIM v10 field (v10 reads set_of_Ports); no ports are declared",
}


@dataclass
class GpensimModule:
    """A DEF as GPenSIM sees it, for the processor files."""

    module: str                      # pnc's module name (the DEF function, without _pdf/_def)
    gpensim_name: str                # GPenSIM's module name: PN_name, else the function name
    transitions: list[str]
    ports: list[str]                 # GPenSIM's transition ports
    is_module: bool                  # has set_of_Ports: MOD_<name>_PRE/POST apply
    places: list[str] = field(default_factory=list)
    port_spans: dict[str, Span] = field(default_factory=dict)


def module_name(function_name: str) -> str:
    return re.sub(r"_(pdf|def)$", "", function_name, flags=re.IGNORECASE)


class _DefReader:
    def __init__(self, d: DefFile, warnings: list[Diagnostic]):
        self.d, self.warnings = d, warnings

    def span(self, name: str) -> Span:
        return self.d.fields_at.get(name, self.d.header)

    def names(self, name: str) -> list[tuple[str, Span]]:
        value = self.d.struct.get(name)
        if value is None:
            return []
        items = self.flat(value, name)
        out = []
        for item in items:
            if not isinstance(item, str):
                raise error(f"{name} lists {describe(item)}; GPenSIM expects quoted names",
                            span_of(item, self.span(name)), _unknown_hint(item))
            out.append((str(item), span_of(item, self.span(name))))
        return out

    def flat(self, value: Value, name: str) -> list[Value]:
        if isinstance(value, Unknown):
            raise error(f"pnc cannot compute {name}: {value.reason}", value.span)
        if isinstance(value, str):
            return [value]
        if isinstance(value, NumArray) and not value.data:
            return []
        if not isinstance(value, Cell):
            raise error(f"{name} must be a cell list {{...}}, not {describe(value)}", self.span(name))
        if value.rows > 1 and value.cols > 1:
            self.warnings.append(Diagnostic(
                "warning", f"{name} is a {value.rows}x{value.cols} cell (';' or a line break starts a new row "
                "in MATLAB, and GPenSIM reads the cell column by column); pnc reads it row by row, as one list",
                self.span(name), "write it as one row: end the lines with '...' and separate items with ','"))
            return list(value.data)
        return list(value.data)

    def triples(self, name: str, kind: ArcKind) -> list[tuple[Arc, object, Span, Span]]:
        value = self.d.struct.get(name)
        if value is None:
            return []
        items = self.flat(value, name)
        if len(items) % 3:
            last = span_of(items[-1], self.span(name)) if items else self.span(name)
            raise error(f"{name} holds {len(items)} items, not a multiple of 3 ('from', 'to', weight)", last)
        arcs: dict[tuple[str, str], tuple[Arc, object, Span, Span]] = {}
        for i in range(0, len(items), 3):
            source, target, weight = items[i:i + 3]
            ends = []
            for end in (source, target):
                if not isinstance(end, str):
                    raise error(f"expected a quoted place or transition name in {name}, found {describe(end)}",
                                span_of(end, self.span(name)), _unknown_hint(end))
                ends.append(span_of(end, self.span(name)))
            key = (str(source), str(target))
            if key in arcs:
                self.warnings.append(Diagnostic(
                    "warning", f"the arc '{source}' -> '{target}' is given twice in {name}; GPenSIM keeps the "
                    "last weight, and so does pnc", ends[0]))
            arc_span = Span(ends[0].file, ends[0].line, ends[0].column, ends[1].end_line, ends[1].end_column)
            arcs[key] = (Arc(str(source), str(target), 1, kind, arc_span),
                         self.weight(weight, name), ends[0], ends[1])
        return list(arcs.values())

    def weight(self, value: Value, name: str):
        span = span_of(value, self.span(name))
        if isinstance(value, Unknown):
            raise error(f"pnc cannot compute this weight in {name}: {value.reason}", value.span)
        if isinstance(value, bool) or not isinstance(value, (float, int)):
            raise error(f"an arc weight in {name} must be a number, not {describe(value)}", span)
        if not is_whole(value):
            raise error(f"arc weight {format_number(value)} in {name} is not a whole number", span,
                        "weights count tokens: a positive integer")
        return Literal(int(value), span=span, type=INT)

    def title(self) -> str:
        for name in ("PN_name", "FN_name"):
            value = self.d.struct.get(name)
            if isinstance(value, str):
                return str(value)
        return ""

    def warn_other_fields(self) -> None:
        for name in self.d.struct.names():
            if name in DEF_FIELDS:
                continue
            if name in IGNORED_FIELDS:
                if name == "set_of_IOPorts" and not self.flat(self.d.struct.get(name), name):
                    continue
                message = f"'{name}' is {IGNORED_FIELDS[name]}"
            else:
                message = f"'{name}' is not a field GPenSIM reads from a DEF; ignored"
            self.warnings.append(Diagnostic("warning", message, self.span(name)))


def read_def(d: DefFile, warnings: list[Diagnostic]) -> tuple[ModuleDecl, GpensimModule]:
    reader = _DefReader(d, warnings)
    places = tuple(Place(n, s) for n, s in reader.names("set_of_Ps"))
    transitions = tuple(Transition(n, s) for n, s in reader.names("set_of_Ts"))
    arcs = tuple(reader.triples("set_of_As", ArcKind.NORMAL) + reader.triples("set_of_Is", ArcKind.INHIBITOR))
    ports = reader.names("set_of_Ports")
    reader.warn_other_fields()
    name = module_name(d.name)
    title = reader.title()
    gpensim_name = str(d.struct.get("PN_name")) if isinstance(d.struct.get("PN_name"), str) else d.name
    module = ModuleDecl(name, title, places, transitions, arcs, (), (), (), (), d.header)
    info = GpensimModule(name, gpensim_name, [t.name for t in transitions], [n for n, _ in ports],
                         d.struct.has("set_of_Ports"), [p.name for p in places], dict(ports))
    return module, info


def check_ports(modules: list[GpensimModule]) -> None:
    """GPenSIM checks every port name as a transition (check_valid_transition)."""
    transitions = {t for m in modules for t in m.transitions}
    places = {p for m in modules for p in m.places}
    for m in modules:
        for port, span in m.port_spans.items():
            if port in transitions:
                continue
            if port in places:
                raise error(f"'{port}' in set_of_Ports is a place; GPenSIM's ports are transitions "
                            f"(GPenSIM stops with: \"{port}\": Wrong transition name !)", span,
                            "list the module's transitions that connect it to the other modules")
            raise error(f"unknown transition '{port}' in set_of_Ports", span)


def with_place_ports(decls: list[ModuleDecl]) -> list[ModuleDecl]:
    """Each module gets the places it shares with the other DEFs as pnc ports."""
    owner_of_transition = {t.name: m.name for m in decls for t in m.transitions}
    declared_in: dict[str, set[str]] = {}
    for m in decls:
        for p in m.places:
            declared_in.setdefault(p.name, set()).add(m.name)
    takes: dict[str, set[str]] = {}   # place -> modules whose transitions take from it
    gives: dict[str, set[str]] = {}   # place -> modules whose transitions give to it
    for m in decls:
        for arc, _, _, _ in m.arcs:
            if arc.source in declared_in and arc.target in owner_of_transition:
                takes.setdefault(arc.source, set()).add(owner_of_transition[arc.target])
            elif arc.target in declared_in and arc.source in owner_of_transition:
                gives.setdefault(arc.target, set()).add(owner_of_transition[arc.source])
    out = []
    for m in decls:
        ports = []
        for p in m.places:
            users = takes.get(p.name, set()) | gives.get(p.name, set()) | declared_in[p.name]
            if users <= {m.name}:
                continue
            mine_take, mine_give = m.name in takes.get(p.name, ()), m.name in gives.get(p.name, ())
            direction = "in" if mine_take and not mine_give else "out" if mine_give and not mine_take else "inout"
            ports.append(Port(p.name, direction, p.span))
        out.append(ModuleDecl(m.name, m.title, m.places, m.transitions, m.arcs, tuple(ports), m.variables,
                              m.constants, m.logic, m.span))
    return out


def _unknown_hint(value: Value) -> str | None:
    return f"it comes from {value.span}" if isinstance(value, Unknown) else None
