"""The parse tree of one .pn file, as pnc's own frozen dataclasses.

`TreeBuilder` (one method per grammar rule) turns Lark's tree into these objects; no
Lark `Tree` or `Token` survives it.  What is here is still *unresolved*:
names are plain strings, expressions are `Name`s with `type=None`, numbers
with a decimal point are `DecimalLiteral`s (their scale depends on the
model's `precision`, which may be declared in another file), and templates
are not yet instantiated.  `pnc.frontend.validate` turns a list of `ParsedFile`s into
a `pnc.model.Model`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

from lark import Token

from pnc.errors import Span, error
from pnc.model import (
    Arc, Assign, Binary, BOOL, Call, Conditional, Element, EnumDecl, Expr, Fail, FieldDecl, If, INT, Literal, Logic,
    Name, Now, Place, Port, RecordDecl, Select, Stmt, TokenCount, TokenLiteral, Transition, Type, Unary, Warn,
)
from pnc.model.arcs import ARC_KIND_OF_ARROW, ArcKind
from pnc.model.properties import AG, BOUND, EF, PropertyKind


@dataclass(frozen=True)
class DecimalLiteral(Expr):
    """`0.25` as written; the validator scales it by 10**precision."""

    text: str


@dataclass(frozen=True)
class ListLiteral(Expr):
    """`[a, b, ...]` as written: only an array's initial values (docs/language.md, "Arrays")."""

    items: tuple[Expr, ...]


@dataclass(frozen=True)
class ArrayDecl:
    """`array X: fixed[550] = sort(normrnd(58500, 1200));` as written."""

    name: str
    type: Type
    length: int
    initial: Expr
    span: Span


@dataclass(frozen=True)
class FireableRef(Expr):
    """`fireable(t, ...)` as written: only property formulas may use it."""

    transitions: tuple[tuple[str, Span], ...]


@dataclass(frozen=True)
class PropertyDecl:
    """`property NAME ["text"]: AG expr;` (or EF, or `bound(p, ...)`) as written;
    pnc.frontend.properties turns the expression into a formula."""

    name: str
    kind: PropertyKind
    expr: Expr | None
    places: tuple[tuple[str, Span], ...]        # bound(...)
    description: str
    span: Span


def unresolved_type(name: str) -> Type:
    """A type as written (`fixed`, `Axis`); the validator resolves it."""
    return Type("unresolved", name)


@dataclass(frozen=True)
class VarDecl:
    name: str
    type: Type
    initial: Expr
    low: Expr | None = None
    high: Expr | None = None
    span: Span | None = None
    module: str | None = None
    unit: str | None = None  # what its values measure, for plots ("°", "mm")
    direction: str = "var"   # "var" | "input" (the environment writes it) | "output" (the environment reads it)
    follows: str | None = None          # an input's output, copied into it by the ideal plant
    follows_span: Span | None = None


@dataclass(frozen=True)
class ConstDecl:
    name: str
    type: Type | None
    value: Expr
    span: Span | None = None


@dataclass(frozen=True)
class ModuleDecl:
    """A module, or a template when `params` is not None.  Arc weights are
    still expressions (a template parameter or a constant may stand there)."""

    name: str
    title: str
    places: tuple[Place, ...]
    transitions: tuple[Transition, ...]
    arcs: tuple[tuple[Arc, Expr, Span, Span], ...]  # arc, weight, source span, target span
    ports: tuple[Port, ...]
    variables: tuple[VarDecl, ...]
    constants: tuple[ConstDecl, ...]
    logic: tuple[Logic, ...]
    span: Span
    params: tuple[str, ...] | None = None
    instance_of: str | None = None
    properties: tuple[PropertyDecl, ...] = ()
    arguments: tuple[tuple[str, str], ...] = ()  # an instance's (parameter, argument text)


@dataclass(frozen=True)
class InstanceDecl:
    name: str
    template: str
    args: tuple[tuple[str, Expr], ...]  # (text substituted for {P}, value of P)
    span: Span
    template_span: Span


@dataclass(frozen=True)
class ModelDecl:
    name: str
    title: str
    modules: tuple[tuple[str, Span], ...]
    span: Span


@dataclass(frozen=True)
class MapEntry:
    key: str
    value: Expr | tuple[TokenLiteral, ...]
    span: Span
    value_span: Span


@dataclass(frozen=True)
class DynamicsItem:
    key: str
    value: Expr | tuple[MapEntry, ...]
    span: Span


@dataclass(frozen=True)
class DynamicsDecl:
    items: tuple[DynamicsItem, ...]
    span: Span


@dataclass(frozen=True)
class ImportDecl:
    path: str
    span: Span


@dataclass(frozen=True)
class PrecisionDecl:
    value: int
    span: Span


@dataclass(frozen=True)
class ParsedFile:
    path: str
    items: tuple[object, ...]


class Named(NamedTuple):
    text: str
    span: Span


def _unquote(token: Token) -> str:
    text = str(token)
    return text[1:-1] if text.startswith("'") else text


def _string_value(token: Token) -> str:
    body = str(token)[1:-1]
    out, i = [], 0
    while i < len(body):
        if body[i] == "\\" and i + 1 < len(body):
            out.append(body[i + 1])
            i += 2
        else:
            out.append(body[i])
            i += 1
    return "".join(out)


def _weight_expr(weight):
    """A weight is a signed number, (text, expr), or a name expression."""
    return weight[1] if isinstance(weight, tuple) else weight


class TreeBuilder:
    """Lark tree -> syntax objects.  One method per grammar rule, called as `rule(meta, children)` with
    its children already built (pnc.frontend.parse.build_syntax walks the tree)."""

    def __init__(self, file: str):
        self.file = file

    # ---- spans
    def token_span(self, token: Token) -> Span:
        return Span(self.file, token.line, token.column, token.end_line, token.end_column)

    def meta_span(self, meta) -> Span:
        if getattr(meta, "empty", True):
            return Span(self.file, 1, 1)
        return Span(self.file, meta.line, meta.column, meta.end_line, meta.end_column)

    @staticmethod
    def join(first: Span, last: Span) -> Span:
        return Span(first.file, first.line, first.column, last.end_line, last.end_column)

    # ---- names
    def element_name(self, token: Token) -> Named:
        """An `element_name` of the grammar: its one token (pnc.frontend.parse keeps no Tree for it)."""
        return Named(_unquote(token), self.token_span(token))

    def dotted_name(self, meta, children):
        return Named(".".join(str(c) for c in children), self.meta_span(meta))

    def name_list(self, meta, children):
        return tuple(str(c) for c in children)

    # ---- top level
    def start(self, meta, children):
        return tuple(children)

    def import_stmt(self, meta, children):
        return ImportDecl(_string_value(children[0]), self.meta_span(meta))

    def precision_stmt(self, meta, children):
        return PrecisionDecl(int(children[0]), self.meta_span(meta))

    def model_def(self, meta, children):
        name, title, *modules = children
        return ModelDecl(name.text, _string_value(title) if title else "",
                         tuple((m.text, m.span) for m in modules), self.meta_span(meta))

    def enum_def(self, meta, children):
        name, *members = children
        return EnumDecl(str(name), tuple(str(m) for m in members), self.meta_span(meta))

    def record_def(self, meta, children):
        name, *fields = children
        return RecordDecl(str(name), tuple(fields), self.meta_span(meta))

    def field_decl(self, meta, children):
        name, type_name, low, high = children
        return FieldDecl(str(name), unresolved_type(str(type_name)), self.meta_span(meta), low, high)

    def const_def(self, meta, children):
        name, type_name, value = children
        return ConstDecl(name.text, unresolved_type(str(type_name)) if type_name else None, value,
                         self.meta_span(meta))

    def var_def(self, meta, children):
        kind, name, type_name, initial, low, high, unit, follows = children
        return VarDecl(name.text, unresolved_type(str(type_name)), initial, low, high, self.meta_span(meta),
                       unit=_string_value(unit) if unit else None, direction=kind,
                       follows=follows.text if follows else None, follows_span=follows.span if follows else None)

    def array_def(self, meta, children):
        name, type_name, length, initial = children
        return ArrayDecl(name.text, unresolved_type(str(type_name)), int(length), initial, self.meta_span(meta))

    def var_kind(self, meta, children):
        return str(children[0])

    # ---- modules
    def module_def(self, meta, children):
        name, title, body = children
        return self._module(name, title, body, meta, None)

    def template_def(self, meta, children):
        name, params, title, body = children
        return self._module(name, title, body, meta, params)

    def _module(self, name: Named, title, body, meta, params) -> ModuleDecl:
        parts: dict[str, list] = {"places": [], "transitions": [], "arcs": [], "ports": [],
                                  "variables": [], "constants": [], "logic": [], "properties": []}
        for kind, items in body:
            parts[kind].extend(items)
        return ModuleDecl(
            name.text, _string_value(title) if title else "",
            tuple(parts["places"]), tuple(parts["transitions"]), tuple(parts["arcs"]),
            tuple(parts["ports"]), tuple(parts["variables"]), tuple(parts["constants"]),
            tuple(parts["logic"]), name.span,
            params, properties=tuple(parts["properties"]),
        )

    def instance_def(self, meta, children):
        name, template, *args = children
        arg_pairs = []
        for arg in args:
            if arg is None:
                continue
            if isinstance(arg, Named):
                arg_pairs.append((arg.text, Name(arg.text, span=arg.span)))
            else:
                text, value = arg
                arg_pairs.append((text, value))
        return InstanceDecl(name.text, str(template), tuple(arg_pairs), name.span, self.token_span(template))

    def module_body(self, meta, children):
        grouped = []
        for child in children:
            if isinstance(child, VarDecl):
                grouped.append(("variables", [child]))
            elif isinstance(child, ConstDecl):
                grouped.append(("constants", [child]))
            elif isinstance(child, Logic):
                grouped.append(("logic", [child]))
            elif isinstance(child, PropertyDecl):
                grouped.append(("properties", [child]))
            else:
                grouped.append(child)
        return grouped

    def places_stmt(self, meta, children):
        # a place with neither a type nor a capacity comes as its name (pnc.frontend.parse._NamesAsTokens)
        return ("places", [c if isinstance(c, Place) else Place(c.text, c.span) for c in children])

    def place_decl(self, meta, children):
        name, type_name, capacity = children
        return Place(name.text, name.span, str(type_name) if type_name else None,
                     int(capacity) if capacity else None)

    def transitions_stmt(self, meta, children):
        return ("transitions", [Transition(c.text, c.span) for c in children])

    def ports_stmt(self, meta, children):
        return ("ports", list(children))

    def port_decl(self, meta, children):
        direction, name = children
        return Port(name.text, direction or "inout", self.meta_span(meta), unstated=direction is None)

    def port_direction(self, meta, children):
        return str(children[0])

    # ---- arcs: each arc is (Arc with weight 1, weight expression)
    def arcs_block(self, meta, children):
        return ("arcs", [arc for group in children for arc in group])

    def inhibitors_block(self, meta, children):
        arcs = []
        for group in children:
            for arc, weight, source_span, target_span in group:
                arcs.append((Arc(arc.source, arc.target, 1, ArcKind.INHIBITOR, arc.span), weight, source_span,
                             target_span))
        return ("arcs", arcs)

    def chain(self, meta, children):
        first, *hops = children
        arcs, source = [], first
        for op, target, weight in hops:
            span = self.join(source.span, target.span)
            arcs.append((Arc(source.text, target.text, 1, ARC_KIND_OF_ARROW[op], span),
                         weight or Literal(1, span=span, type=INT), source.span, target.span))
            source = target
        return arcs

    def hop(self, meta, children):
        op, target, weight = children
        return (str(op), target, _weight_expr(weight))

    def reset_hop(self, meta, children):
        op, target = children
        return (str(op), target, None)  # a reset arc has no weight

    def inhibitor_chain(self, meta, children):
        source, _op, target, weight = children
        weight = _weight_expr(weight)
        span = self.join(source.span, target.span)
        return [(Arc(source.text, target.text, 1, ArcKind.INHIBITOR, span), weight or Literal(1, span=span, type=INT),
                 source.span, target.span)]

    def triples(self, meta, children):
        return list(children)

    def triple(self, meta, children):
        source, target, weight = children
        return (Arc(source.text, target.text, 1, ArcKind.NORMAL, self.join(source.span, target.span)),
                _weight_expr(weight), source.span, target.span)

    def signed_number(self, meta, children):
        sign, number = children
        span = self.meta_span(meta)
        text = ("-" if sign else "") + str(number)
        value: Expr = (DecimalLiteral(str(number), span=self.token_span(number)) if "." in str(number)
                       else Literal(int(number), span=self.token_span(number), type=INT))
        if sign:
            value = Unary("-", value, span=span)
        return (text, value)

    def weight_name(self, meta, children):
        return Name(str(children[0]), span=self.token_span(children[0]))

    def __default__(self, data, children, meta):
        raise AssertionError(f"no builder for grammar rule {data!r}")

    # ---- dynamics
    def dynamics_def(self, meta, children):
        return DynamicsDecl(tuple(children), self.meta_span(meta))

    def dynamics_item(self, meta, children):
        key, value = children
        return DynamicsItem(str(key), value, self.token_span(key))

    def map(self, meta, children):
        return tuple(c for c in children if c is not None)

    def map_entry(self, meta, children):
        key, value = children
        value_span = value.span if isinstance(value, Expr) else (value[0].span if value else key.span)
        return MapEntry(key.text, value, key.span, value_span)

    def token_list(self, meta, children):
        return tuple(c for c in children if c is not None)

    def token_literal(self, meta, children):
        name, *fields = children
        return TokenLiteral(str(name), tuple(f for f in fields if f is not None), span=self.meta_span(meta))

    def field_init(self, meta, children):
        name, value = children
        return (str(name), value)

    # ---- properties
    def property_def(self, meta, children):
        name, description, (kind, expr, places) = children
        return PropertyDecl(name.text, kind, expr, places, _string_value(description) if description else "",
                            name.span)

    def always(self, meta, children):
        return (AG, children[0], ())

    def eventually(self, meta, children):
        return (EF, children[0], ())

    def place_bound(self, meta, children):
        return (BOUND, None, tuple((c.text, c.span) for c in children if c is not None))

    def fireable(self, meta, children):
        return FireableRef(tuple((c.text, c.span) for c in children if c is not None), span=self.meta_span(meta))

    # ---- logic
    def logic_def(self, meta, children):
        name, *items = children
        selects, starts, completes, guards, times, outputs = [], [], [], [], [], []
        for kind, value, span in items:
            {"select": selects, "on_start": starts, "on_complete": completes,
             "guard": guards, "firing_time": times, "output": outputs}[kind].append((value, span))
        for what, found in (("guard", guards), ("firing_time", times), ("on start", starts),
                            ("on complete", completes), ("output", outputs)):
            if len(found) > 1:
                raise error(f"a second '{what}' in the logic of '{name.text}'", found[1][1],
                            "each logic block has at most one of each; combine them")
        return Logic(
            name.text, tuple(v for v, _ in selects), guards[0][0] if guards else None,
            times[0][0] if times else None, starts[0][0] if starts else (),
            completes[0][0] if completes else (), name.span, outputs[0][0] if outputs else None,
        )

    def select_stmt(self, meta, children):
        var, place, where = children
        span = self.meta_span(meta)
        return ("select", Select(str(var), place.text, where, span), span)

    def peek_stmt(self, meta, children):
        var, place, where = children
        span = self.meta_span(meta)
        return ("select", Select(str(var), place.text, where, span, takes=False), span)

    def output_stmt(self, meta, children):
        return ("output", str(children[0]), self.meta_span(meta))

    def guard_stmt(self, meta, children):
        return ("guard", children[0], self.meta_span(meta))

    def firing_time_stmt(self, meta, children):
        return ("firing_time", children[0], self.meta_span(meta))

    def on_start(self, meta, children):
        return ("on_start", children[0], self.meta_span(meta))

    def on_complete(self, meta, children):
        return ("on_complete", children[0], self.meta_span(meta))

    def block(self, meta, children) -> tuple[Stmt, ...]:
        return tuple(children)

    def assign_stmt(self, meta, children):
        target, value = children
        return Assign(target.text, value, span=target.span)

    def if_stmt(self, meta, children):
        condition, then, otherwise = children
        if isinstance(otherwise, If):
            otherwise = (otherwise,)
        return If(condition, then, otherwise or (), span=self.meta_span(meta))

    def warn_stmt(self, meta, children):
        return Warn(_string_value(children[0]), span=self.meta_span(meta))

    def fail_stmt(self, meta, children):
        return Fail(_string_value(children[0]), span=self.meta_span(meta))

    # ---- expressions
    def conditional_expr(self, meta, children):
        condition, then, otherwise = children
        return Conditional(condition, then, otherwise, span=self.meta_span(meta))

    def binary_or(self, meta, children):
        return Binary("or", children[0], children[1], span=self.meta_span(meta))

    def binary_and(self, meta, children):
        return Binary("and", children[0], children[1], span=self.meta_span(meta))

    def binary(self, meta, children):
        left, op, right = children
        return Binary(str(op), left, right, span=self.meta_span(meta))

    def not_op(self, meta, children):
        return Unary("not", children[0], span=self.meta_span(meta))

    def negate(self, meta, children):
        return Unary("-", children[0], span=self.meta_span(meta))

    def int_literal(self, meta, children):
        return Literal(int(children[0]), span=self.token_span(children[0]), type=INT)

    def decimal_literal(self, meta, children):
        return DecimalLiteral(str(children[0]), span=self.token_span(children[0]))

    def true(self, meta, children):
        return Literal(True, span=self.meta_span(meta), type=BOOL)

    def false(self, meta, children):
        return Literal(False, span=self.meta_span(meta), type=BOOL)

    def now(self, meta, children):
        return Now(span=self.meta_span(meta))

    def token_count(self, meta, children):
        return TokenCount(children[0].text, span=self.meta_span(meta))

    def call(self, meta, children):
        func, *args = children
        return Call(str(func), tuple(a for a in args if a is not None), span=self.meta_span(meta))

    def element(self, meta, children):
        name, index = children
        return Element(str(name), index, span=self.meta_span(meta))  # typed by the validator

    def list_literal(self, meta, children):
        return ListLiteral(tuple(c for c in children if c is not None), span=self.meta_span(meta))

    def name_ref(self, meta, children):
        return Name(children[0].text, span=children[0].span)
