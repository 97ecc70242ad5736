"""Pictures of a net with Graphviz (`pnc draw`), in the notation of timed
Petri nets:

- a place is a circle holding its tokens (dots, or a number from 5 on); a
  port has a double ring;
- a transition is a bar: black when it fires in no time, white with its
  firing time when it takes time;
- an arc carries its weight when it is not 1; an inhibitor arc ends in a
  small circle, a reset arc in a double arrowhead;
- each module is a cluster; a place that several modules share sits
  between their clusters;
- a name is written beneath its node, inside its module's frame (never in
  another's, never cut off at the picture's edge: see `_captioned`).

A model too big to read in one picture is drawn as its composition (the
modules and the places they share) plus one picture per module, a module
template once for all its instances.  `--reachability` draws the state graph
of a small net instead, with its deadlocks and the shortest firing sequence
to each highlighted.

The DOT text is written in composition order and Graphviz's `dot` layout is
deterministic, so the same model gives the same bytes on every run.  The
`graphviz` package writes the DOT and runs `dot` (Debian: `graphviz`).
"""

from __future__ import annotations

from collections import deque
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path

from pnc.errors import did_you_mean, error
from pnc.ir.names import Namer, file_stem
from pnc.model import Model, Module
from pnc.model.arcs import ARC_RULES, ArcKind
from pnc.output import write_all

#: more places and transitions than this are not legible in one picture
MAX_LEGIBLE_NODES = 150
MAX_LEGIBLE_ARCS = 250
#: the largest state graph `--reachability` draws
MAX_DRAWN_STATES = 200

FONT = "DejaVu Sans"
TIMED_FILL, INPUT_PORT, OUTPUT_PORT, SHARED = "white", "#1f77b4", "#d62728", "#7f7f7f"
DEADLOCK_FILL, WITNESS = "#f6c6c6", "#c0392b"


@dataclass(frozen=True)
class Picture:
    """One picture to write: `part` names the module (or template) it shows
    beside the main picture ("" for the main picture itself).  It is a model
    name, so it becomes part of a file name only through write_pictures."""

    part: str
    graph: object  # graphviz.Digraph
    engine: str = "dot"


def _graphviz():
    try:
        import graphviz
    except ImportError:
        raise error("drawing needs the graphviz package, which is not installed",
                    hint="pip install graphviz  (and Debian's graphviz for the dot program)") from None
    return graphviz


def _digraph(title: str):
    graph = _graphviz().Digraph(
        graph_attr={"rankdir": "LR", "fontname": FONT, "fontsize": "12", "labelloc": "t", "label": title,
                    "nodesep": "0.35", "ranksep": "0.45", "forcelabels": "true", "newrank": "true"},
        node_attr={"fontname": FONT, "fontsize": "10"},
        edge_attr={"fontname": FONT, "fontsize": "9", "arrowsize": "0.7"})
    return graph


def _id(kind: str, name: str) -> str:
    """A node's DOT id: the name in hex, since a ':' in an id would name a
    port and a quote or backslash needs escaping (ids never show)."""
    return kind + name.encode("utf-8").hex()


def _label(text: str) -> str:
    """A name in a label: backslashes and <...> mean nothing to Graphviz."""
    return _graphviz().escape(text)


# --------------------------------------------------------------------------
# Nets


def tokens_label(count: int) -> str:
    """What a place shows: up to four dots, else the number."""
    if count <= 0:
        return ""
    if count <= 4:
        dots = "●" * count
        return dots if count <= 2 else dots[:2] + "\n" + dots[2:]
    return str(count)


def initial_marking(model: Model) -> dict[str, int]:
    return {place: tokens if isinstance(tokens, int) else len(tokens) for place, tokens in model.dynamics.m0}


def _time_label(model: Model, transition: str, uniform: bool) -> str | None:
    """The firing time as drawn under a timed transition ("" when every
    transition takes the same time (`uniform`), which the title says; None
    when it takes no time)."""
    logic = model.logic_of(transition)
    if logic is not None and logic.firing_time is not None:
        return "firing_time"
    ticks = model.firing_time(transition)
    if not ticks:
        return None
    return "" if uniform else _decimal(ticks, model.precision) + " TU"


def _uniform_time(model: Model) -> str | None:
    """'every transition takes 1 TU' when all do (as in PNML nets), else None."""
    times = {model.firing_time(t.name) for t in model.transitions}
    if len(times) != 1 or not next(iter(times)) or any(lg.firing_time is not None for lg in model.logic):
        return None
    return f"every transition takes {_decimal(times.pop(), model.precision)} TU"


def _net_title(model: Model, what: str) -> str:
    uniform = _uniform_time(model)
    return _label(f"{model.name}: {what}" + (f"; {uniform}" if uniform else ""))


def _decimal(ticks: int, precision: int) -> str:
    whole, part = divmod(abs(ticks), 10 ** precision)
    text = f"{whole}.{part:0{precision}d}".rstrip("0").rstrip(".") if precision else str(whole)
    return ("-" if ticks < 0 else "") + text


def _place_node(graph, model: Model, place: str, marking: dict[str, int] | None, port: str | None,
                foreign: bool = False) -> None:
    count = (marking or {}).get(place, 0)
    declared = model.place(place)
    name = place + (f": {declared.token_type}" if declared.token_type else "") + (
        f"[{declared.capacity}]" if declared.capacity else "")
    attributes = {"shape": "circle", "fixedsize": "true", "width": "0.42", "label": tokens_label(count)}
    caption = name
    if port:
        words = {"in": "in port", "out": "out port"}.get(port, "port")
        attributes.update(peripheries="2", color={"in": INPUT_PORT, "out": OUTPUT_PORT}.get(port, "black"))
        caption = f"{name} ({words})"
    if foreign:
        attributes.update(style="dashed", color=SHARED, fontcolor=SHARED)
    _captioned(graph, _id("p", place), caption, attributes, SHARED if foreign else "black")


def _transition_node(graph, model: Model, transition: str, uniform: bool) -> None:
    time = _time_label(model, transition, uniform)
    timed = time is not None
    attributes = {"shape": "rect", "fixedsize": "true", "width": "0.14" if timed else "0.09", "height": "0.5",
                  "label": "", "style": "filled", "fillcolor": TIMED_FILL if timed else "black"}
    _captioned(graph, _id("t", transition), transition + (f"\n{time}" if time else ""), attributes, "black")


def _captioned(graph, node: str, caption: str, attributes: dict[str, str], color: str) -> None:
    """A node with its name beneath it, as the label of a frameless cluster
    of its own. Graphviz places an `xlabel` after the layout, wherever it
    finds room: in another module's frame, or cut off at the picture's
    edge; a cluster's label is part of the layout, inside its module's frame."""
    with graph.subgraph(name=f"cluster_{node}") as frame:
        frame.attr(label=_label(caption), labelloc="b", peripheries="0", margin="2", fontname=FONT,
                   fontsize="10", fontcolor=color, style="")
        frame.node(node, **attributes)


def _arc_edges(graph, arcs, transitions: set[str]) -> None:
    for arc in arcs:
        tail = _id("t" if arc.source in transitions else "p", arc.source)
        head = _id("t" if arc.target in transitions else "p", arc.target)
        attributes = {"label": str(arc.weight)} if arc.weight != 1 else {}
        attributes.update(ARC_RULES[arc.kind].picture)
        graph.edge(tail, head, **attributes)


def _port_directions(modules) -> dict[str, str]:
    """place -> in, out or inout: "port" when the modules do not agree (an
    out port of one module is often the in port of the next)."""
    directions: dict[str, str] = {}
    for module in modules:
        for port in module.ports:
            seen = directions.setdefault(port.place, port.direction)
            if seen != port.direction:
                directions[port.place] = "port"
    return directions


def _users(model: Model) -> dict[str, list[str]]:
    """place -> the modules whose transitions or declarations touch it, in order."""
    owner = {t.name: t.module for t in model.transitions}
    users: dict[str, list[str]] = {p.name: [] for p in model.places}
    for module in model.modules:
        touched = [p.name for p in module.places]
        touched += [a.source if a.target in owner else a.target for a in module.arcs]
        for place in touched:
            if place in users and module.name not in users[place]:
                users[place].append(module.name)
    return users


def _module_title(module: Module) -> str:
    title = f"module {module.name}"
    if module.instance_of:
        title += f" = {module.instance_of}({', '.join(text for _, text in module.arguments)})"
    return title + (f"\n{module.title}" if module.title else "")


def net_picture(model: Model, marking: dict[str, int] | None = None) -> Picture:
    """The whole model: a cluster per module, shared places between them."""
    graph = _digraph(_net_title(model, f"{len(model.places)} places, {len(model.transitions)} transitions"))
    uniform = _uniform_time(model) is not None  # once: a PNML net has thousands of transitions
    users = _users(model)
    directions = _port_directions(model.modules)
    transitions = {t.name for t in model.transitions}
    clustered = len(model.modules) > 1 or any(m.ports for m in model.modules)
    for number, module in enumerate(model.modules):
        own_places = [p.name for p in model.places if users[p.name] == [module.name]]
        own_transitions = [t.name for t in module.transitions]
        if not own_places and not own_transitions:
            continue  # a module of shared places only: nothing inside a frame
        target = graph.subgraph(name=f"cluster_{number}") if clustered else nullcontext(graph)
        with target as cluster:
            if clustered:
                cluster.attr(label=_label(_module_title(module)), style="rounded", color="#999999",
                             fontname=FONT, fontsize="11", labeljust="l")
            for place in own_places:
                _place_node(cluster, model, place, marking, directions.get(place))
            for transition in own_transitions:
                _transition_node(cluster, model, transition, uniform)
    for place in (p.name for p in model.places if len(users[p.name]) != 1):
        _place_node(graph, model, place, marking, directions.get(place))
    _arc_edges(graph, model.arcs, transitions)
    return Picture("", graph)


def module_picture(model: Model, module: Module, marking: dict[str, int] | None = None,
                   instances: list[Module] | None = None) -> Picture:
    """One module: its transitions, the places they touch (another module's
    places dashed, outside the cluster), its ports.  For a template,
    `instances` lists every instance; the picture shows the first one."""
    own_transitions = {t.name for t in module.transitions}
    arcs = [a for a in module.arcs if a.source in own_transitions or a.target in own_transitions]
    declared = [p.name for p in module.places]
    touched = [a.source if a.target in own_transitions else a.target for a in arcs]
    drawn = set(declared) | set(touched)
    ordered = [p.name for p in model.places if p.name in drawn]
    users = _users(model)
    directions = _port_directions([module])
    if instances:
        template = module.instance_of
        parameters = ", ".join(name for name, _ in module.arguments)
        title = (f"template {template}({parameters}), drawn for its instance {module.name}"
                 + (f"\n{module.title}" if module.title else "")
                 + f"\n{len(instances)} instances: " + _wrapped([m.name for m in instances]))
    else:
        title = _module_title(module)
    graph = _digraph(_net_title(model, title))
    uniform = _uniform_time(model) is not None
    with graph.subgraph(name="cluster_module") as cluster:
        cluster.attr(label="", style="rounded", color="#999999")
        for place in ordered:
            if place in declared or users.get(place) == [module.name]:
                _place_node(cluster, model, place, marking, directions.get(place))
        for transition in (t.name for t in module.transitions):
            _transition_node(cluster, model, transition, uniform)
    for place in ordered:
        if not (place in declared or users.get(place) == [module.name]):
            _place_node(graph, model, place, marking, None, foreign=True)
    _arc_edges(graph, arcs, own_transitions)
    return Picture(instances[0].instance_of if instances else module.name, graph)


def _count(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _wrapped(names: list[str], per_line: int = 11) -> str:
    return "\n".join(", ".join(names[i:i + per_line]) for i in range(0, len(names), per_line))


def composition_picture(model: Model, marking: dict[str, int] | None = None) -> Picture:
    """The modules as boxes and the places they share as circles: who feeds
    whom.  Places used inside one module only are left out."""
    graph = _digraph(_label(f"{model.name}: {len(model.modules)} modules and the places they share "
                            f"({len(model.places)} places, {len(model.transitions)} transitions in all)"))
    users = _users(model)
    directions = _port_directions(model.modules)
    shared = [p.name for p in model.places if len(users[p.name]) > 1]
    owner = {t.name: t.module for t in model.transitions}
    for module in model.modules:
        label = module.name + (f"\n{module.instance_of}({', '.join(t for _, t in module.arguments)})"
                               if module.instance_of else (f"\n{module.title}" if module.title else ""))
        label += f"\n{_count(len(module.places), 'place')}, {_count(len(module.transitions), 'transition')}"
        graph.node(_id("m", module.name), shape="box", style="rounded", label=_label(label))
    for place in shared:
        _place_node(graph, model, place, marking, directions.get(place))
    seen = set()
    for arc in model.arcs:
        if arc.source in owner and arc.target in shared:
            edge = (_id("m", owner[arc.source]), _id("p", arc.target), False)
        elif arc.target in owner and arc.source in shared:
            edge = (_id("p", arc.source), _id("m", owner[arc.target]), arc.kind is ArcKind.INHIBITOR)
        else:
            continue
        if edge not in seen:
            seen.add(edge)
            graph.edge(edge[0], edge[1], **({"arrowhead": "odot", "style": "dashed"} if edge[2] else {}))
    return Picture("", graph)


def pictures(model: Model, module: str | None = None,
             marking: dict[str, int] | None = None) -> tuple[list[Picture], str | None]:
    """The pictures `pnc draw` writes, and a note for the user (or None).

    With `module`, the one module (or template) named; a small model in one
    picture; a big one as its composition plus a picture per module, each
    template once."""
    if module is not None:  # the one picture asked for goes to the -o file itself
        chosen = _chosen_module(model, module, marking)
        return [Picture("", chosen.graph, chosen.engine)], None
    nodes = len(model.places) + len(model.transitions)
    if nodes <= MAX_LEGIBLE_NODES and len(model.arcs) <= MAX_LEGIBLE_ARCS or len(model.modules) == 1:
        picture = net_picture(model, marking)
        if nodes <= MAX_LEGIBLE_NODES and len(model.arcs) <= MAX_LEGIBLE_ARCS:
            return [picture], None
        # dot's crossing minimisation takes minutes on a dense net; a force layout takes seconds
        picture.graph.attr(overlap="false", splines="false")
        note = (f"{model.name} has {nodes} places and transitions and {len(model.arcs)} arcs in one module: "
                "too many to read in one picture; drawn with a force-directed layout (zoom into the SVG)")
        return [Picture(picture.part, picture.graph, "sfdp")], note
    drawn = [composition_picture(model, marking)]
    templates: dict[str, list[Module]] = {}
    for m in model.modules:
        if m.instance_of:
            templates.setdefault(m.instance_of, []).append(m)
    for m in model.modules:
        if not m.instance_of:
            drawn.append(module_picture(model, m, marking))
        elif templates[m.instance_of][0] is m:
            drawn.append(module_picture(model, m, marking, templates[m.instance_of]))
    size = (f"{nodes} places and transitions" if nodes > MAX_LEGIBLE_NODES else f"{len(model.arcs)} arcs")
    limit = MAX_LEGIBLE_NODES if nodes > MAX_LEGIBLE_NODES else MAX_LEGIBLE_ARCS
    note = (f"{model.name} has {size}, too many to read in one picture (at most {limit}): drawing its "
            f"composition of {len(model.modules)} modules, and each module on its own"
            + (f" (each template once: {', '.join(templates)})" if templates else ""))
    return drawn, note


def _chosen_module(model: Model, name: str, marking) -> Picture:
    for m in model.modules:
        if m.name == name:
            return module_picture(model, m, marking)
    instances = [m for m in model.modules if m.instance_of == name]
    if instances:
        return module_picture(model, instances[0], marking, instances)
    known = [m.name for m in model.modules] + sorted({m.instance_of for m in model.modules if m.instance_of})
    raise error(f"{model.name} has no module or template '{name}'",
                hint=did_you_mean(name, known) or "modules: " + ", ".join(known[:20]))


# --------------------------------------------------------------------------
# The reachability graph of a small net


@dataclass(frozen=True)
class StateGraph:
    places: tuple[str, ...]
    transitions: tuple[str, ...]
    markings: list[tuple[int, ...]]       # state id -> marking; 0 is m0
    edges: list[tuple[int, int, int]]     # (from state, transition index, to state)
    parent: dict[int, tuple[int, int]]    # BFS tree: state -> (parent, transition)
    deadlocks: list[int]

    def witness(self, state: int) -> list[tuple[int, int, int]]:
        """The shortest firing sequence from m0 to `state`, as edges."""
        path = []
        while state in self.parent:
            before, t = self.parent[state]
            path.append((before, t, state))
            state = before
        return path[::-1]


def state_graph(net, priorities: str = "ignored", max_states: int = MAX_DRAWN_STATES) -> StateGraph:
    """Breadth first over the firing rule of pnc.model.net; stops with a
    PncError past `max_states` markings (an unbounded net never ends)."""
    start = tuple(int(v) for v in net.m0)
    index = {start: 0}
    markings, edges, parent, deadlocks = [start], [], {}, []
    queue = deque([0])
    while queue:
        state = queue.popleft()
        marking = markings[state]
        fireable = net.fireable(marking) if priorities == "filter" else net.enabled(marking)
        successors = [t for t in range(len(net.transitions)) if fireable[t]]
        if not successors:
            deadlocks.append(state)
        for t in successors:
            after = tuple(int(v) for v in net.fire(marking, t))
            if after not in index:
                if len(markings) >= max_states:
                    raise error(f"the reachability graph of {net.name} has more than {max_states} markings: too "
                                "many to draw legibly",
                                hint="`pnc analyse` counts and checks them; `--module M` draws one module's graph")
                index[after] = len(markings)
                markings.append(after)
                parent[index[after]] = (state, t)
                queue.append(index[after])
            edges.append((state, t, index[after]))
    return StateGraph(net.places, net.transitions, markings, edges, parent, deadlocks)


def _marking_label(places, marking) -> str:
    marked = [p if n == 1 else f"{p}={n}" for p, n in zip(places, marking) if n]
    return "\n".join(marked) if marked else "(empty)"


def replayed(graph_of: StateGraph, trace) -> list[tuple[int, int, int]]:
    """The edges a firing sequence (transition names) takes from m0."""
    step = {(source, graph_of.transitions[t]): (source, t, target) for source, t, target in graph_of.edges}
    state, path = 0, []
    for name in trace:
        edge = step[(state, name)]
        path.append(edge)
        state = edge[2]
    return path


def reachability_picture(graph_of: StateGraph, title: str, witnesses=None) -> Picture:
    """Each marking a box, m0 bold, deadlocks red, and in red the firing
    sequence to each deadlock: `witnesses` (the traces `pnc analyse`
    reports), else the graph's own shortest paths."""
    if witnesses is None:
        paths = [graph_of.witness(dead) for dead in graph_of.deadlocks]
    else:
        paths = [replayed(graph_of, trace) for trace in witnesses]
    highlighted = {edge for path in paths for edge in path}
    dead = set(graph_of.deadlocks)
    summary = (f"{len(graph_of.markings)} markings, {len(graph_of.edges)} firings, "
               + (f"{len(dead)} deadlock{'s' if len(dead) != 1 else ''} (red), shortest trace to each in red"
                  if dead else "no deadlock"))
    graph = _digraph(_label(f"{title}\n{summary}"))
    graph.attr(rankdir="TB")
    for state, marking in enumerate(graph_of.markings):
        label = ("m0\n" if state == 0 else "") + ("deadlock\n" if state in dead else "")
        attributes = {"shape": "box", "style": "rounded", "label": _label(label + _marking_label(graph_of.places,
                                                                                              marking))}
        if state == 0:
            attributes.update(penwidth="2.2")
        if state in dead:
            attributes.update(style="rounded,filled", fillcolor=DEADLOCK_FILL, color=WITNESS)
        graph.node(f"s{state}", **attributes)
    for edge in graph_of.edges:
        source, t, target = edge
        attributes = {"label": _label(graph_of.transitions[t])}
        if edge in highlighted:
            attributes.update(color=WITNESS, fontcolor=WITNESS, penwidth="2.2")
        graph.edge(f"s{source}", f"s{target}", **attributes)
    return Picture("", graph)


# --------------------------------------------------------------------------
# Writing


FORMATS = {".svg": "svg", ".png": "png", ".pdf": "pdf", ".dot": None, ".gv": None}


def rendered(picture: Picture, fmt: str | None) -> bytes:
    """The picture's bytes: DOT text for fmt None, else what `dot` makes."""
    if fmt is None:
        return picture.graph.source.encode("utf-8")
    graphviz = _graphviz()
    try:
        return picture.graph.pipe(format=fmt, engine=picture.engine, quiet=True)
    except graphviz.ExecutableNotFound:
        raise error("drawing needs Graphviz's dot program, which is not installed",
                    hint="Debian/Ubuntu: apt install graphviz; macOS: brew install graphviz") from None
    except graphviz.CalledProcessError as failure:
        raise error(f"Graphviz failed: {failure.stderr.decode(errors='replace').strip()}") from None


def output_format(path: str | Path) -> str | None:
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise error(f"cannot draw into '{path}': the file name must end in .svg, .png, .pdf or .dot")
    return FORMATS[suffix]


def picture_files(drawn: list[Picture], path: str | Path) -> dict[str, Picture]:
    """File name (inside `path`'s folder) -> picture: the main one is `path`,
    the others <stem>.<part><ext> beside it.  A part is a module name, which
    may hold `/`, `..` or a newline, so it is spelt by the project's one name
    mangler (pnc.ir.names): every file lands in `path`'s folder, and two
    names that mangle alike get a counter instead of overwriting each other."""
    path = Path(path)
    namer = Namer(file_stem)
    return {path.name if not p.part else f"{path.stem}.{namer(p.part)}{path.suffix}": p for p in drawn}


def write_pictures(drawn: list[Picture], path: str | Path) -> list[Path]:
    """Write every picture (picture_files names them); all are rendered
    before any is written."""
    path = Path(path)
    fmt = output_format(path)
    files = {name: rendered(p, fmt) for name, p in picture_files(drawn, path).items()}
    return write_all(path.parent, files)

