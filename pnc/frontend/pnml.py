"""Reading PNML (ISO/IEC 15909-2) place/transition nets (pnc.backends.pnml writes them).

`read_pnml` reads a P/T net as the Model Checking Contest publishes it into a
one-module `Model`: places, transitions, arcs with their `inscription`
weights, `initialMarking`, inhibitor and reset arcs (`<type value="inhibitor"/>`,
`<type value="reset"/>`, or an `arctype` attribute, as some tools write them),
all pages flattened.  Names
come from `<name><text>` and fall back to the element's id (also when two
elements would share a name).  Every transition fires in 1 TU and there are no
priorities, so the timed simulator and the untimed analyser both apply.

The file is read with `iterparse`, which also gives each element its line
(through the expat parser's position) so spans point at the XML.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from pnc.errors import Span, error
from pnc.model import Arc, Dynamics, Model, Module, Place, Transition
from pnc.model.arcs import ARC_RULES, ArcKind

INT64_MAX = 2 ** 63 - 1
PNML_NS = "http://www.pnml.org/version-2009/grammar/pnml"
PTNET_TYPE = "http://www.pnml.org/version-2009/grammar/ptnet"
DEFAULT_PRECISION = 3


@dataclass
class _Raw:
    """What the XML says, before names are resolved (ids -> names)."""

    net_name: str = ""
    places: list[tuple[str, str, int, int]] = field(default_factory=list)   # id, name, m0, line
    transitions: list[tuple[str, str, int]] = field(default_factory=list)   # id, name, line
    arcs: list[tuple[str, str, str, int, ArcKind, int]] = field(default_factory=list)  # id, src, dst, w, kind, line


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _child(element: ET.Element, name: str) -> ET.Element | None:
    return next((c for c in element if _local(c.tag) == name), None)


def _label_text(element: ET.Element, label: str) -> str | None:
    """The text of `<label><text>...</text></label>` (or `<label>...</label>`)."""
    node = _child(element, label)
    if node is None:
        return None
    text_node = _child(node, "text")
    text = text_node.text if text_node is not None else node.text
    return text.strip() if text and text.strip() else None


def _int_label(element: ET.Element, label: str, default: int, span: Span) -> int:
    """A marking or weight: a whole number in the int64 range that the analyser and the
    generated code count in (checked here, so no later phase overflows); a weight is at least 1."""
    text = _label_text(element, label)
    if text is None:
        return default
    if len(text) > 40 or not text.lstrip("+").isdigit():
        shown = text if len(text) <= 40 else text[:37] + "..."
        raise error(f"expected a non-negative integer in <{label}>, found {shown!r}", span)
    value = int(text)
    if value > INT64_MAX:
        raise error(f"the number in <{label}> is out of range: {value} is more than {INT64_MAX} (2^63 - 1)", span)
    if value == 0 and label == "inscription":
        raise error("an arc weight of 0 (<inscription> 0): a weight is at least 1", span,
                    "leave the arc out, or give it weight 1")
    return value


def _name(text: str | None, span: Span) -> str | None:
    """A <name> or id as a pnc name: printable, since names reach traces and reports, where a
    newline would forge a line."""
    if text is not None and not text.isprintable():
        bad = next(ch for ch in text if not ch.isprintable())
        raise error(f"the PNML name {text!r} holds the control character {bad!r}", span,
                    "names are printable text: no newline, tab or other control character")
    return text


def _arc_kind(arc: ET.Element) -> ArcKind:
    kind = arc.get("arctype") or arc.get("type") or ""
    type_node = _child(arc, "type")
    if type_node is not None:
        kind = type_node.get("value") or _label_text(arc, "type") or kind
    return {kind.value: kind for kind in ARC_RULES}.get(kind.strip().lower(), ArcKind.NORMAL)  # by the kind's name


_LAST_PARSED: dict[tuple, _Raw] = {}


def _parsed(path: Path) -> _Raw:
    """`_parse(path)`, once per version of the file: `read_pnml` and
    `pnml_names` (the names --properties' formulas use) read the same file,
    and the XML is most of the cost of reading a net."""
    from pnc.frontend.sources import file_sha256

    try:  # by content: a file rewritten within the clock's resolution is another file
        key = (str(path.resolve()), file_sha256(path))
    except OSError:
        return _parse(path)  # its own located error
    if key not in _LAST_PARSED:
        _LAST_PARSED.clear()
        _LAST_PARSED[key] = _parse(path)
    return _LAST_PARSED[key]


def _parse(path: Path) -> _Raw:
    raw = _Raw()
    parser = ET.XMLPullParser(events=("start", "end"))
    lines: dict[int, int] = {}
    try:
        with path.open("rb") as handle:
            # feed line by line so that each element's start line is known
            for number, line in enumerate(handle, start=1):
                parser.feed(line)
                for event, element in parser.read_events():
                    if event == "start":
                        lines.setdefault(id(element), number)
                    else:
                        _collect(raw, element, lines.get(id(element), 0), path)
            parser.close()
            for event, element in parser.read_events():
                if event == "end":
                    _collect(raw, element, lines.get(id(element), 0), path)
    except ET.ParseError as problem:
        line, column = problem.position
        raise error(f"not well-formed PNML: {problem}", Span(str(path), line, column + 1)) from None
    except OSError as problem:
        raise error(f"cannot read {path}: {problem.strerror}", Span(str(path), 0, 0)) from None
    return raw


def _collect(raw: _Raw, element: ET.Element, line: int, path: Path) -> None:
    kind = _local(element.tag)
    span = Span(str(path), line, 1)
    if kind == "net":
        raw.net_name = _name(_label_text(element, "name") or element.get("id"), span) or path.stem
    elif kind == "place":
        pid = _require_id(element, span)
        raw.places.append((pid, _name(_label_text(element, "name"), span) or pid,
                           _int_label(element, "initialMarking", 0, span), line))
    elif kind == "transition":
        tid = _require_id(element, span)
        raw.transitions.append((tid, _name(_label_text(element, "name"), span) or tid, line))
    elif kind == "arc":
        source, target = element.get("source"), element.get("target")
        if not source or not target:
            raise error("expected an <arc> with 'source' and 'target' attributes", span)
        raw.arcs.append((element.get("id", ""), source, target,
                         _int_label(element, "inscription", 1, span), _arc_kind(element), line))


def _require_id(element: ET.Element, span: Span) -> str:
    ident = element.get("id")
    if not ident:
        raise error(f"expected an 'id' attribute on <{_local(element.tag)}>", span)
    return _name(ident, span)


def _unique_names(elements: list[tuple[str, str, int]], taken: set[str], file: str) -> dict[str, str]:
    """id -> name for (id, name, line) triples; an element whose name is already used keeps its
    id instead."""
    names = {}
    for ident, name, line in elements:
        chosen = name if name not in taken else ident
        if chosen in taken:
            raise error(f"two PNML elements are both called {chosen!r}; expected unique ids",
                        Span(file, max(line, 1), 1))
        taken.add(chosen)
        names[ident] = chosen
    return names


def read_pnml(path: str | Path) -> Model:
    """A PNML P/T net as a one-module `Model` (see the module docstring)."""
    path = Path(path)
    raw = _parsed(path)
    file = str(path)
    taken: set[str] = set()
    place_names = _unique_names([(i, n, line) for i, n, _, line in raw.places], taken, file)
    transition_names = _unique_names(raw.transitions, taken, file)
    places = tuple(Place(place_names[i], Span(file, line, 1), module=raw.net_name)
                   for i, _, _, line in raw.places)
    transitions = tuple(Transition(transition_names[i], Span(file, line, 1), module=raw.net_name)
                        for i, _, line in raw.transitions)
    arcs = tuple(_arc(place_names, transition_names, a, file) for a in raw.arcs)
    m0 = tuple((place_names[i], m) for i, _, m, _ in raw.places if m)
    module = Module(raw.net_name, places=places, transitions=transitions, arcs=arcs,
                    span=Span(file, 1, 1))
    dynamics = Dynamics(m0=m0, default_firing_time=10 ** DEFAULT_PRECISION)
    return Model(raw.net_name or path.stem, (module,), places, transitions, arcs,
                 dynamics=dynamics, precision=DEFAULT_PRECISION, span=Span(file, 1, 1))


def pnml_names(path: str | Path) -> dict[str, str]:
    """PNML id -> the name `read_pnml` gives that place or transition (formula
    files such as the MCC's name elements by id)."""
    raw = _parsed(Path(path))
    taken: set[str] = set()
    names = _unique_names([(i, n, line) for i, n, _, line in raw.places], taken, str(path))
    names.update(_unique_names(raw.transitions, taken, str(path)))
    return names


def _arc(place_names, transition_names, raw_arc, file: str) -> Arc:
    ident, source, target, weight, kind, line = raw_arc
    span = Span(file, line, 1)
    if source in place_names and target in transition_names:
        return Arc(place_names[source], transition_names[target], weight, kind, span)
    if source in transition_names and target in place_names and kind is ArcKind.NORMAL:
        return Arc(transition_names[source], place_names[target], weight, ArcKind.NORMAL, span)
    known = set(place_names) | set(transition_names)
    missing = next((end for end in (source, target) if end not in known), None)
    if missing is not None:
        raise error(f"arc {ident!r} refers to {missing!r}, which is no place or transition", span)
    others = [kind.value for kind in ARC_RULES if kind is not ArcKind.NORMAL]
    raise error(f"arc {ident!r} must join a place and a transition "
                f"({', '.join(others[:-1])} and {others[-1]} arcs go from a place to a transition)", span)
