"""A number a processor draws once and reads in several places, kept as one draw.

The translator is symbolic: `r = rand;` makes `r` stand for the draw `rand()`, and each
statement that reads `r` gets the call.  pnc draws at each call, GPenSIM once per run of the
processor, so a number read twice (`if and(ge(r, 0), lt(r, 0.95))`, a value clamped and then
written into a colour) would be two numbers.  Within one block (`on start` for a pre-processor,
`on complete` for a post-processor) the number is drawn into a variable of its own first, and
the statements read the variable: one draw per firing, as GPenSIM draws it once per run that
fires.  A number read both by the guard and by a block is not kept this way (the guard is
evaluated at every loop, the block once): the caller names it.
"""

from __future__ import annotations

from dataclasses import fields, replace

from pnc.errors import Span
from pnc.frontend.gpensim.symbolic import DRAWN
from pnc.frontend.gpensim.numbers import number_expr
from pnc.frontend.syntax import ArrayDecl, ListLiteral, VarDecl, unresolved_type
from pnc.model import FIXED, INT, Assign, Call, Expr, Literal, Name, Stmt
from pnc.model.visit import walk as walk_expr


def site_of(node: Expr) -> tuple | None:
    """Where in the processor files a draw is written (its identity: one number per run there)."""
    if isinstance(node, Call) and node.func in DRAWN:
        return node.span.file, node.span.line, node.span.column
    return None


def draws_in(items) -> list[Call]:
    """Every draw an expression, a statement or a tuple of them reads, in the order written."""
    found: list[Call] = []
    for expr in _expressions(items):
        found += [node for node in walk_expr(expr) if site_of(node) is not None]
    return found


def _expressions(items):
    if items is None:
        return
    if isinstance(items, Expr):
        yield items
        return
    if isinstance(items, tuple):
        for item in items:
            yield from _expressions(item)
        return
    for f in fields(items):
        value = getattr(items, f.name)
        if isinstance(value, (Expr, tuple, Stmt)):
            yield from _expressions(value)


def repeated_sites(items) -> dict[tuple, Span]:
    """The draw sites read more than once in `items`, each with where it is read the second time."""
    seen, repeated = set(), {}
    for call in draws_in(items):
        site = site_of(call)
        if site in seen and site not in repeated:
            repeated[site] = call.span
        seen.add(site)
    return repeated


def repeated_draw(items) -> Span | None:
    """The first draw read more than once in `items` (None: each is read once)."""
    return next(iter(repeated_sites(items).values()), None)


def hoist(block: tuple, transition: str, taken: set[str], redrawn: set) -> tuple[tuple, list[VarDecl], Span | None]:
    """`block` with each number drawn once and read several times drawn into a variable first;
    the variables to declare; and the first draw that cannot be kept so, or None: one site
    read with different arguments on different paths, or drawn more than once on one path
    (`redrawn`: a loop, a helper called twice) and read twice, where pnc cannot tell whose
    number each read is."""
    declarations, calls = [], {}
    for site in repeated_sites(block):
        found = [c for c in draws_in(block) if site_of(c) == site]
        if any(c != found[0] for c in found) or (transition, *site) in redrawn:
            return block, [], found[0].span
        name = _fresh(f"drawn_{transition}_{site[1]}", taken)
        calls[site] = (name, found[0])
    if not calls:
        return block, [], None
    block = tuple(_substitute(stmt, calls) for stmt in block)
    first = tuple(Assign(name, call, span=call.span) for name, call in calls.values())
    for name, call in calls.values():
        kind = INT if call.func == "randi" else FIXED
        initial = Literal(0, type=INT, span=call.span)
        declarations.append(VarDecl(name, unresolved_type(kind.kind), initial, span=call.span))
    return first + block, declarations, None


def _fresh(name: str, taken: set[str]) -> str:
    candidate, n = name, 1
    while candidate in taken:
        n += 1
        candidate = f"{name}_{n}"
    taken.add(candidate)
    return candidate


def _substitute(node, calls: dict):
    """`node` with every draw at a site of `calls` read from that site's variable."""
    if isinstance(node, tuple):
        return tuple(_substitute(item, calls) for item in node)
    if not isinstance(node, (Expr, Stmt)):
        return node
    site = site_of(node) if isinstance(node, Expr) else None
    if site in calls:
        return Name(calls[site][0], span=node.span, type=node.type)
    changes = {f.name: _substitute(getattr(node, f.name), calls) for f in fields(node)
               if f.name not in ("span", "type") and isinstance(getattr(node, f.name), (Expr, Stmt, tuple))}
    return replace(node, **changes) if changes else node


def drawn_declaration(array, span: Span) -> ArrayDecl:
    """The pnc array of a global_info array the main file draws (paths.ArrayField with a `drawn`):
    `array A: fixed[550] = reverse(sort(normrnd(58500, 1200)));`, made from pnc's seed when the run starts,
    in distribution what GPenSIM drew (docs/gpensim.md, "Random numbers")."""
    stages, kind = array.drawn.stages, array.element_kind

    def number(v: float) -> Expr:
        return Literal(int(v), span=span, type=INT) if kind == "int" else number_expr(v, span)

    base = stages[0]
    if base[0] == "list":
        initial: Expr = ListLiteral(tuple(number(v) for v in base[1]), span=span)
    else:  # randi's bounds are ints; every other draw's parameters are fixed
        initial = Call(base[1], tuple(number(v) for v in base[2]), span=span)
    for stage in stages[1:]:
        initial = Call(stage[0], (initial,), span=span)
    return ArrayDecl(array.array, unresolved_type(kind), array.length, initial, span)


def text_array_declaration(name: str, enum: str, members: dict[str, str], drawn, span: Span) -> ArrayDecl:
    """`array cr: CrValue[72] = shuffle([CrValue.A, ...]);`: a row of strings the main file shuffles
    (`C(randperm(n))`), one enum member per string, shuffled when the run starts."""
    items = tuple(Name(f"{enum}.{members[text]}", span=span) for text in drawn.stages[0][1])
    initial: Expr = ListLiteral(items, span=span)
    for stage in drawn.stages[1:]:
        initial = Call(stage[0], (initial,), span=span)
    return ArrayDecl(name, unresolved_type(enum), drawn.length, initial, span)
