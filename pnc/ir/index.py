"""Which token queues are indexed, and by which field (docs/ir.md, "The queue index").

A select takes the first token in FIFO order for which its where clause holds.  Many selects begin
with a test of one field against a value that does not depend on the token: the humanoid's link
dispatchers pull `cmd.module == L` out of one shared buffer.  Scanning the buffer for each of them
makes every command waiting there cost every dispatcher a test; an index of the waiting tokens by
that field lets a select go straight to the first token with its value, and lets it fail at once
when there is none.

The index never changes what a select finds: a token the index skips has another value of the
field, so the where clause's first conjunct is false for it, and that conjunct cannot fail (its
values are constants, parameters or variables), so skipping it skips no error either.

A typed place is indexed by field F when some select from it begins with `token.F == v` (or a
disjunction of such tests on F), F is an enum or a bool, and the place holds at least
`INDEX_FACTOR` tokens per value of F: the index keeps one cell number per value, so for a short
queue it would cost more memory than its scan costs time (the humanoid's link buffers of 8 are
scanned; its command buffer of 64 is indexed by its 10 links).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

from pnc.ir.program import Const, Logic, Node, Op, Param, PlaceRow, RecordRow, SelectStep, TokenField, Var

#: a place is indexed by a field when its capacity is at least this many times the field's values
INDEX_FACTOR = 4


def select_key(select: SelectStep, params: tuple[str, ...]) -> tuple[int, tuple[Node, ...]] | None:
    """(F, values) of a where clause whose first conjunct is `token.F == v` or a disjunction of them on
    one field F, each v a constant, a number parameter or a variable (no token read, no error); else None."""
    if select.where is None:
        return None
    leading = select.where
    while isinstance(leading, Op) and leading.op == "and":
        leading = leading.args[0]
    tests = _disjuncts(leading)
    found = [_field_test(test, select.slot, params) for test in tests]
    if not found or any(f is None for f in found) or len({f[0] for f in found}) != 1:
        return None
    return found[0][0], tuple(f[1] for f in found)


def _disjuncts(node: Node) -> list[Node]:
    if isinstance(node, Op) and node.op == "or":
        return _disjuncts(node.args[0]) + _disjuncts(node.args[1])
    return [node]


def _field_test(node: Node, slot: int, params: tuple[str, ...]) -> tuple[int, Node] | None:
    """(F, v) for `token.F == v` or `v == token.F` on the select's own token."""
    if not (isinstance(node, Op) and node.op == "eq"):
        return None
    for field, value in (node.args, node.args[::-1]):
        if isinstance(field, TokenField) and field.param == slot and _plain(value, params):
            return field.field, value
    return None


def _plain(node: Node, params: tuple[str, ...]) -> bool:
    """A value that reads no token and cannot fail."""
    return (isinstance(node, (Const, Var)) or (isinstance(node, Param) and params[node.index] == "value"))


def _key_count(record: RecordRow, field: int, enum_sizes: list[int]) -> int:
    """How many values the field has (0: not a field an index can key on)."""
    _, _, kind, enum = record.fields[field]
    return enum_sizes[enum] if kind == "enum" else 2 if kind == "bool" else 0


def index_queues(places: tuple[PlaceRow, ...], records: list[RecordRow], enum_sizes: list[int],
                 bodies: tuple[Logic, ...]) -> tuple[tuple[PlaceRow, ...], tuple[Logic, ...]]:
    """The places with their index field chosen, and the bodies with each select's key where every
    instance's place is indexed by the key's field or not at all (and one of them is)."""
    votes: dict[int, Counter] = {}
    for body in bodies:
        for select in body.selects:
            key = select_key(select, body.params)
            if key is not None:
                for row in body.rows:
                    votes.setdefault(row[select.place], Counter())[key[0]] += 1
    by_name = {r.name: r for r in records}
    chosen = []
    for place in places:
        field, keys = -1, 0
        if place.index in votes:
            best = min(votes[place.index].items(), key=lambda item: (-item[1], item[0]))[0]
            count = _key_count(by_name[place.record], best, enum_sizes)
            if count and place.capacity >= INDEX_FACTOR * count:
                field, keys = best, count
        chosen.append(replace(place, index_field=field, index_keys=keys))
    indexed = tuple(chosen)
    return indexed, tuple(_keyed_body(body, indexed) for body in bodies)


def _keyed_body(body: Logic, places: tuple[PlaceRow, ...]) -> Logic:
    selects = []
    for select in body.selects:
        key = select_key(select, body.params)
        if key is not None:
            fields = {places[row[select.place]].index_field for row in body.rows}
            if key[0] in fields and fields <= {key[0], -1}:
                select = replace(select, key_field=key[0], key_values=key[1])
        selects.append(select)
    return replace(body, selects=tuple(selects))
