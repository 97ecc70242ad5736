"""GPenSIM's token colours -> a pnc colour set (docs/gpensim.md, "Token colours").

GPenSIM v10 (firing_start, consume_tokens, the token*Color selectors): a token
carries a set of strings; a firing's output tokens all get `new_color` if
`override`, else `new_color` united with the colours of every token it
consumed; the selectors pick the oldest tokens with any / all / exactly /
none of some colours.  pnc says the same with one record of bools, `Colors`,
one field per colour the processors name:
- every place that can hold a coloured token gets that type: the outputs of
  a transition that paints (new_color) or takes from such a place, and the
  places a selector reads (a fixed point over the net);
- a transition with such an output place declares `output o;` (the union is
  built in), and each path of its pre-processors that fires sets `o.<colour> =
  true` for its new colours and, under override, `false` for the others;
- a selector becomes `select tokN from p where ...` (pnc's select is FIFO: the
  oldest first, as GPenSIM's loop over the token bank).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from pnc.errors import Span
from pnc.frontend.gpensim.paths import TEXT, ArrayText, Const, NumberText, Omission, Path, Selection, \
    Untranslatable, identifier
from pnc.model import BOOL, INT, Assign, Binary, Element, Expr, FieldDecl, Literal, Name, Select, TokenLiteral, Unary
from pnc.frontend.gpensim.numbers import number_expr
from pnc.frontend.gpensim.symbolic import COLOUR_TEXT, NO_COLOUR, colour_member, number_text, slot_field
from pnc.frontend.syntax import unresolved_type
from pnc.model import RecordDecl

RECORD = "Colors"
OUTPUT = "o"
RESERVED = {"in", "out", "on", "start", "complete", "if", "then", "else", "and", "or", "not", "mod", "true", "false",
            "now", "tokens", "select", "peek", "from", "where", "guard", "output", "warn", "fail"}


@dataclass
class ColourPlan:
    fields: dict[str, str]                          # colour (GPenSIM's string) -> field of Colors
    places: set[str]                                # places that can hold coloured tokens
    outputs: set[str] = field(default_factory=set)  # transitions that declare `output o;`
    slots: dict[int, str] = field(default_factory=dict)  # colour position read back -> TEXT / "int" / "fixed"
    texts: tuple[str, ...] = ()                     # the strings text positions hold (ColourText's members)

    def record(self, span: Span) -> RecordDecl:
        flags = tuple(FieldDecl(f, unresolved_type("bool"), span) for f in self.fields.values())
        values = tuple(FieldDecl(slot_field(k), unresolved_type(COLOUR_TEXT if kind == TEXT else kind), span)
                       for k, kind in sorted(self.slots.items()))
        return RecordDecl(RECORD, flags + values, span)

    def colourless(self, span: Span) -> TokenLiteral:
        """GPenSIM's initial tokens: no colour."""
        values = tuple((slot_field(k), Name(f"{COLOUR_TEXT}.{NO_COLOUR}", span=span) if kind == TEXT else
                        Literal(0, span=span, type=INT)) for k, kind in sorted(self.slots.items()))
        return TokenLiteral(RECORD, tuple((f, Literal(False, span=span, type=BOOL)) for f in self.fields.values())
                            + values, span=span)


def plan_colours(paths: dict[str, list[Path]], inputs: dict[str, set[str]],
                 outputs: dict[str, set[str]]) -> ColourPlan | None:
    """`paths`: the firing paths of each transition's pre-processors.  None: no colours."""
    names = [c for ps in paths.values() for p in ps for c in (p.paint or ())]
    names += [text for ps in paths.values() for p in ps for item, _ in (p.values or ()) if isinstance(item, ArrayText)
              for text, _ in item.members]   # each string a shuffled row can give
    names += [c for ps in paths.values() for p in ps for s in p.selections for c in s.colours]
    selected = {s.place for ps in paths.values() for p in ps for s in p.selections}
    painting = {t for t, ps in paths.items() if any(p.paint or p.copy or p.values for p in ps)}
    if not names and not selected:
        return None
    coloured = set(selected)
    grown = True
    while grown:
        grown = False
        for t, out in outputs.items():
            if (t in painting or inputs.get(t, set()) & coloured) and not out <= coloured:
                coloured |= out
                grown = True
    plan = ColourPlan(_fields(names), coloured)
    plan.outputs = {t for t, out in outputs.items() if out & coloured}
    return plan


def _fields(colours: list[str]) -> dict[str, str]:
    fields: dict[str, str] = {}
    for colour in dict.fromkeys(colours):
        name = identifier(colour)
        name = "c_" + name if name in RESERVED or re.fullmatch(r"at\d+", name) else name
        while name in fields.values():
            name += "_"
        fields[colour] = name
    return fields


def selections_of(firing: list[Path], transition: str, omitted: dict | None = None) -> tuple[list[Selection], bool]:
    """The selections every firing path makes (pnc's selects hold on every start), and whether the
    firing takes the tokens they find.  A selection whose token is not handed to
    `transition.selected_tokens` (`fire = tokID` alone) still guards the firing in GPenSIM, but the
    firing then takes the place's newest tokens: on every path, that is pnc's `peek` (False); on
    some paths only, pnc keeps the guard and takes the token found, and names the difference in
    `omitted`."""
    if not firing:
        return [], True
    first = firing[0].selections
    if first and all(path.handed is None for path in firing):
        for path in firing:
            if len(path.selections) != len(first) or not all(a.same_as(b) for a, b in zip(path.selections, first,
                                                                                          strict=True)):
                break
        else:
            return list(first), False
    for path in firing:
        if len(path.selections) != len(first) or not all(a.same_as(b) for a, b in zip(path.selections, first,
                                                                                      strict=True)):
            span = (path.selections or first)[0].span
            raise Untranslatable(f"the colour selections of '{transition}' differ between the ways it fires "
                                 "(pnc's selects hold on every start)", span)
        if path.selections and path.handed is None and omitted is not None:
            found = path.selections[0]
            omitted.setdefault((transition, found.span.file, found.span.line, found.span.column), Omission(
                transition, found.span, f"the token {found.kind} finds is not given to transition.selected_tokens",
                "pnc keeps the colour guard and takes the token found; GPenSIM takes the newest tokens of "
                f"'{found.place}', which may be of other colours", kept=True))
        elif path.selections and path.handed is None:
            raise Untranslatable(f"the token {path.selections[0].kind} found is not given to "
                                 "transition.selected_tokens: GPenSIM would take the newest token instead",
                                 path.selections[0].span)
    return list(first), True


def select_of(selection: Selection, plan: ColourPlan, takes: bool = True) -> Select:
    span = selection.span
    if selection.kind == "tokenAny":   # the oldest token, whatever its colours (get_color of tokenAny's pick)
        return Select(selection.var, selection.place, None, span, takes)
    field_of = {c: Name(f"{selection.var}.{plan.fields[c]}", span=span) for c in plan.fields}
    named = [field_of[c] for c in selection.colours]
    others = [field_of[c] for c in plan.fields if c not in selection.colours]

    def all_of(exprs: list[Expr]) -> Expr:
        return _fold("and", exprs, True, span)

    def any_of(exprs: list[Expr]) -> Expr:
        return _fold("or", exprs, False, span)

    def negated(exprs: list[Expr]) -> list[Expr]:
        return [Unary("not", e, span=span) for e in exprs]

    exactly = all_of(named + negated(others))
    where = {
        "tokenAnyColor": lambda: any_of(named), "tokenAllColor": lambda: all_of(named),
        "tokenEXColor": lambda: exactly, "tokenWOAnyColor": lambda: all_of(negated(named)),
        "tokenWOAllColor": lambda: Unary("not", all_of(named), span=span),
        "tokenWOEXColor": lambda: Unary("not", exactly, span=span),
        "tokenColorless": lambda: all_of(negated(list(field_of.values()))),
    }[selection.kind]()
    return Select(selection.var, selection.place, where, span, takes)


def painting(path: Path, plan: ColourPlan, span: Span) -> tuple:
    """`o.<colour> = ...` for a firing path: its new colours true; under override, the others false.
    `new_color = get_color(...)` sets the colours of the token copied (`tok.c`), and under override
    only those."""
    if path.copy is not None:
        def copied(name: str) -> Expr:
            mine = Name(f"{path.copy}.{name}", span=span)
            return mine if path.override else Binary("or", Name(f"{OUTPUT}.{name}", span=span), mine, span=span)
        values = tuple(Assign(f"{OUTPUT}.{slot_field(k)}", Name(f"{path.copy}.{slot_field(k)}", span=span), span=span)
                       for k in sorted(plan.slots)) if path.override else ()
        return tuple(Assign(f"{OUTPUT}.{name}", copied(name), span=span) for name in plan.fields.values()) + values
    if path.values is not None and any(not isinstance(item, Const) for item, _ in path.values):
        return _painted_values(path, plan, span)
    if path.paint is None and not path.override:
        return ()
    new = set(path.paint or ())
    return tuple(Assign(f"{OUTPUT}.{name}", Literal(colour in new, span=span, type=BOOL), span=span)
                 for colour, name in plan.fields.items() if colour in new or path.override) + \
        _positions(path, plan, span)


def _positions(path: Path, plan: ColourPlan, span: Span) -> tuple:
    """`o.at<k> = ...`: the colours by position, under override (without it GPenSIM sorts the union
    of new_color and the input tokens' colours, positions pnc does not keep)."""
    if not path.override or not path.values:
        return ()
    return tuple(Assign(f"{OUTPUT}.{slot_field(k)}", value, span=span)
                 for k, (_, value) in enumerate(path.values, 1) if k in plan.slots and value is not None)


def _painted_values(path: Path, plan: ColourPlan, span: Span) -> tuple:
    """new_color with colours known at run time (`{colors{1}, num2str(n + 1)}`): each colour flag is
    whether one of them is that colour; then the positions."""
    flags = []
    for colour, name in plan.fields.items():
        matches = _fold("or", [m for item, _ in path.values if (m := _is_colour(item, colour, plan, span)) is not None],
                        False, span)
        if not path.override:
            matches = Binary("or", Name(f"{OUTPUT}.{name}", span=span), matches, span=span)
        flags.append(Assign(f"{OUTPUT}.{name}", matches, span=span))
    return tuple(flags) + _positions(path, plan, span)


def _is_colour(item, colour: str, plan: ColourPlan, span: Span) -> Expr | None:
    """Whether colour `item` of new_color is the string `colour` (None: never)."""
    number = number_text(colour)
    if isinstance(item, Const):
        return Literal(True, span=span, type=BOOL) if str(item.value) == colour else None
    if isinstance(item, NumberText):
        return None if number is None else Binary("==", item.sym.q, number_expr(number, span), span=span)
    if isinstance(item, ArrayText):
        member = dict(item.members).get(colour)
        return None if member is None else Binary("==", Element(item.array, item.index.q, span=span),
                                                  Name(f"{item.enum}.{member}", span=span), span=span)
    field_name = Name(f"{item.var}.{slot_field(item.index)}", span=span)
    if plan.slots.get(item.index, TEXT) == TEXT:
        if colour not in plan.texts:
            return None
        return Binary("==", field_name, Name(f"{COLOUR_TEXT}.{colour_member(colour)}", span=span), span=span)
    return None if number is None else Binary("==", field_name, number_expr(number, span), span=span)


def _fold(op: str, exprs: list[Expr], empty: bool, span: Span) -> Expr:
    if not exprs:
        return Literal(empty, span=span, type=BOOL)
    result = exprs[0]
    for e in exprs[1:]:
        result = Binary(op, result, e, span=span)
    return result
