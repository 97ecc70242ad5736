"""The `dynamics` block (GPenSIM's main simulation file) -> `model.Dynamics`.

Times are fixed-point values in TU and become ticks (the scaled value, since
one tick is 10**-precision TU).  Part of validation (pnc.frontend.validate, step 6).
"""

from __future__ import annotations

from dataclasses import replace

from pnc.errors import NO_SPAN, Span, did_you_mean, error
from pnc.model import FIXED, INT, Dynamics, Expr, Name, TokenLiteral, TokenValue, Type
from pnc.frontend.syntax import DynamicsDecl, DynamicsItem, MapEntry
from pnc.frontend.typecheck import MAX_TOKEN_COUNT, ExprChecker, Scope, evaluate_constant

KEYS = ("m0", "ft", "ip", "stop_at", "semantics", "delta_time", "max_loop", "start_at")
ALIASES = {"STOP_AT": "stop_at", "STOP_at": "stop_at", "DELTA_TIME": "delta_time", "MAX_LOOP": "max_loop",
           "START_AT": "start_at"}
SEMANTICS = ("pnc", "gpensim")
ALL_OTHERS = "allothers"


def build_dynamics(decl: DynamicsDecl | None, places, transitions, scope: Scope) -> Dynamics:
    if decl is None:
        return Dynamics()
    seen: dict[str, Span] = {}
    values: dict = {}
    for item in decl.items:
        key = ALIASES.get(item.key, item.key)
        if key not in KEYS:
            raise error(f"unknown dynamics entry '{item.key}'", item.span,
                        did_you_mean(item.key, KEYS) or f"entries: {', '.join(KEYS)}")
        if key in seen:
            raise error(f"'{key}' is given twice in the dynamics", item.span)
        seen[key] = item.span
        values[key] = _ENTRY[key](item, places, transitions, replace(scope, constant_only=True))
    ft = values.get("ft", ((), 0))
    ip = values.get("ip", ((), ()))
    if ip[1] and values.get("semantics") != "gpensim":
        raise error(f"the priority of '{ip[1][0][0]}' changes at run time (the variable '{ip[1][0][1]}'): "
                    "pnc runs that under GPenSIM's rules only", seen["ip"], "write `semantics = gpensim;`")
    if values.get("semantics") == "gpensim" and "delta_time" not in values:
        _check_quarter_step(ft, transitions, scope, seen["semantics"])
    return Dynamics(m0=values.get("m0", ()), firing_times=ft[0], default_firing_time=ft[1],
                    priorities=ip[0], priority_vars=ip[1], stop_at=values.get("stop_at"), span=decl.span,
                    semantics=values.get("semantics", "pnc"), delta_time=values.get("delta_time"),
                    max_loop=values.get("max_loop"), start_at=values.get("start_at", 0))


def _check_quarter_step(ft, transitions, scope: Scope, span: Span) -> None:
    """Under GPenSIM's rules the clock steps by a quarter of the smallest firing time:
    that must be a whole number of ticks (pnc.model.gpensim.clock_step)."""
    times = dict(ft[0])
    smallest = min((times.get(t, ft[1]) for t in transitions), default=0)
    if smallest % 4:
        raise error(f"GPenSIM's clock step, a quarter of the smallest firing time ({smallest} ticks), is not a "
                    f"whole number of ticks at precision {scope.precision}", span,
                    f"write `precision {scope.precision + 2};`, or give the step: `delta_time = ...;`")


def _map_entries(item: DynamicsItem) -> tuple[MapEntry, ...]:
    if not isinstance(item.value, tuple):
        raise error(f"'{item.key}' takes a map: {item.key} = {{ name: value, ... }};", item.value.span)
    keys: dict[str, Span] = {}
    for entry in item.value:
        if entry.key in keys:
            raise error(f"'{entry.key}' appears twice in {item.key}", entry.span)
        keys[entry.key] = entry.span
    return item.value


def _constant(expr: Expr, wanted: Type, what: str, scope: Scope):
    if isinstance(expr, tuple):
        raise error(f"{what} must be a number, not a list of tokens", expr[0].span if expr else NO_SPAN)
    return evaluate_constant(ExprChecker(scope).expect(expr, wanted, what), scope.precision)


def _m0(item: DynamicsItem, places, transitions, scope: Scope):
    marking = []
    for entry in _map_entries(item):
        place = places.get(entry.key)
        if place is None:
            if entry.key in transitions:
                raise error(f"'{entry.key}' is a transition; m0 gives the initial tokens of places", entry.span)
            raise error(f"unknown place '{entry.key}' in m0", entry.span, did_you_mean(entry.key, places))
        if place.token_type is None:
            count = _constant(entry.value, INT, f"the initial tokens of '{entry.key}'", scope)
            if count < 0:
                raise error(f"negative initial marking {count} for '{entry.key}'", entry.value_span)
            if count > MAX_TOKEN_COUNT:
                raise error(f"initial marking {count} for '{entry.key}' is larger than a token counter holds "
                            f"({MAX_TOKEN_COUNT})", entry.value_span, "token counters are at most 32 bits")
            marking.append((entry.key, count))
        elif isinstance(entry.value, tuple):
            marking.append((entry.key, tuple(_token(t, place, scope) for t in entry.value)))
        else:
            raise error(f"'{entry.key}' holds {place.token_type} tokens: give them as a list", entry.value_span,
                        f"{entry.key}: [{place.token_type}{{...}}, ...]")
    return tuple(marking)


def _token(literal: TokenLiteral, place, scope: Scope) -> TokenValue:
    if literal.record != place.token_type:
        raise error(f"'{place.name}' holds {place.token_type} tokens, not {literal.record}", literal.span)
    fields = scope.records[literal.record]
    given = dict(literal.fields)
    for name, value in literal.fields:
        if name not in fields:
            raise error(f"unknown field '{name}' of {literal.record}", value.span,
                        did_you_mean(name, fields) or f"fields: {', '.join(fields)}")
    missing = [f for f in fields if f not in given]
    if missing:
        raise error(f"{literal.record} token without {', '.join(missing)}", literal.span,
                    "every field needs a value")
    values = tuple(_constant(given[f], t, f"field '{f}'", scope) for f, t in fields.items())
    for f, value in zip(fields, values):
        low, high = scope.field_ranges.get((literal.record, f), (None, None))
        if low is not None and not low <= value <= high:
            raise error(f"field '{f}' of this {literal.record} token is outside its range", given[f].span,
                        "the token type declares `in LO .. HI` for it")
    return TokenValue(literal.record, values)


def _ft(item: DynamicsItem, places, transitions, scope: Scope):
    times, default = [], 0
    for entry in _map_entries(item):
        ticks = _constant(entry.value, FIXED, f"the firing time of '{entry.key}'", scope)
        if ticks < 0:
            raise error(f"negative firing time for '{entry.key}'", entry.value_span, "firing times are >= 0 TU")
        if entry.key == ALL_OTHERS:
            default = ticks
            continue
        _need_transition(entry, "ft", transitions, places, extra=(ALL_OTHERS,))
        times.append((entry.key, ticks))
    return tuple(times), default


def _ip(item: DynamicsItem, places, transitions, scope: Scope):
    """(constant priorities, priority variables): `t: 2`, or `t: v` with v an int variable whose
    current value is t's priority (GPenSIM's priorset; docs/gpensim.md, "Run-time rules")."""
    priorities, variables = [], []
    for entry in _map_entries(item):
        _need_transition(entry, "ip", transitions, places)
        if isinstance(entry.value, Name) and entry.value.name in scope.variables:
            if scope.variables[entry.value.name] != INT:
                raise error(f"the priority of '{entry.key}' is the variable '{entry.value.name}', which is not "
                            "an int", entry.value_span, "a priority variable is declared `var v: int = ...;`")
            variables.append((entry.key, entry.value.name))
            continue
        priorities.append((entry.key, _constant(entry.value, INT, f"the priority of '{entry.key}'", scope)))
    return tuple(priorities), tuple(variables)


def _stop_at(item: DynamicsItem, places, transitions, scope: Scope):
    return _time(item, scope)


def _time(item: DynamicsItem, scope: Scope) -> int:
    key = ALIASES.get(item.key, item.key)
    if isinstance(item.value, tuple):
        raise error(f"{key} takes a time, not a map", item.span)
    ticks = _constant(item.value, FIXED, key, scope)
    if ticks < 0:
        raise error(f"{key} is negative", item.value.span)
    return ticks


def _semantics(item: DynamicsItem, places, transitions, scope: Scope) -> str:
    value = item.value
    name = getattr(value, "name", None) if not isinstance(value, tuple) else None
    if name not in SEMANTICS:
        raise error("semantics is pnc or gpensim", value.span if not isinstance(value, tuple) else item.span,
                    did_you_mean(str(name), SEMANTICS) or "semantics = gpensim; runs GPenSIM v10's rules "
                    "(docs/gpensim.md)")
    return name


def _delta_time(item: DynamicsItem, places, transitions, scope: Scope) -> int:
    ticks = _time(item, scope)
    if ticks == 0:
        raise error("delta_time must be positive", item.value.span, "it is the step of GPenSIM's clock")
    return ticks


def _max_loop(item: DynamicsItem, places, transitions, scope: Scope) -> int:
    loops = _constant(item.value, INT, "max_loop", scope)
    if loops < 1:
        raise error("max_loop must be at least 1", item.value.span)
    return loops


def _start_at(item: DynamicsItem, places, transitions, scope: Scope) -> int:
    return _time(item, scope)


def _need_transition(entry: MapEntry, where: str, transitions, places, extra=()) -> None:
    if entry.key not in transitions:
        what = " ('{0}' is a place)".format(entry.key) if entry.key in places else ""
        raise error(f"unknown transition '{entry.key}' in {where}{what}", entry.span,
                    did_you_mean(entry.key, [*transitions, *extra]))


_ENTRY = {"m0": _m0, "ft": _ft, "ip": _ip, "stop_at": _stop_at, "semantics": _semantics,
          "delta_time": _delta_time, "max_loop": _max_loop, "start_at": _start_at}
