"""The initial dynamics struct and GPenSIM's global options -> pnc's dynamics.

GPenSIM v10 (initialdynamics, set_options) reads, from the struct passed to
`initialdynamics` (whatever it is called):
- `m0`: name, count pairs, or a vector in GPenSIM's place order (sorted names);
- `ft`: name, time pairs; a time is a number, `[h m s]`, or a string MATLAB
  evaluates at each firing (`'unifrnd(1, 2)'`); `'allothers'` (any case) gives
  every transition whose time is still 0 (so it overrides an explicit 0 too);
- `ip`: priorities; `re`: resources (see pnc.frontend.gpensim.processors);
  `fc_fixed`, `fc_variable`, `rc_fixed`, `rc_variable`: costs;
and from `global_info`: `STOP_AT`, `START_AT` (numbers or `[h m s]`),
`DELTA_TIME`, `MAX_LOOP`, and options pnc does not have (named in warnings).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from pnc.errors import Diagnostic, PncError, Span, did_you_mean
from pnc.frontend.gpensim.numbers import choose_precision, decimal_text, number_expr, rounded
from pnc.frontend.gpensim.random_times import NotADraw, firing_time_expr
from pnc.frontend.gpensim.run import Evaluated
from pnc.frontend.matlab.interpret import Interpreter, Workspace
from pnc.frontend.matlab.parser import parse_matlab
from pnc.frontend.matlab.syntax import Apply, ExprStmt, Ident, walk
from pnc.frontend.matlab.values import Cell, EvalError, NumArray, Unknown, Value, describe, is_whole, scalar, span_of
from pnc.frontend.syntax import DynamicsDecl, DynamicsItem, MapEntry
from pnc.model import INT, Literal, Name

ALL_OTHERS = "allothers"
#: the largest time pnc's clock holds: int64 ticks at the finest precision (6 decimals)
MAX_TIME = 9e12

GLOBAL_OPTIONS = ("STOP_AT", "START_AT", "DELTA_TIME", "MAX_LOOP")
UNSUPPORTED_OPTIONS = {
    "REAL_TIME": "GPenSIM's real-time mode (the clock follows the wall clock); pnc simulates in model time",
    "FIRING_SEQ": "a prescribed firing sequence; pnc fires by priority, as GPenSIM does without it",
    "FS_REPEAT": "part of the FIRING_SEQ option, which pnc does not have",
    "FS_ALLOW_PARALLEL": "part of the FIRING_SEQ option, which pnc does not have",
    "STOP_SIMULATION": "a flag processors set to stop the run; pnc's processors cannot stop it",
}
QUIET_OPTIONS = ("PRINT_LOOP_NUMBER",)  # printing only
COSTS = ("fc_fixed", "fc_variable", "rc_fixed", "rc_variable")
#: the mean of each random function GPenSIM models use in firing-time strings
MEANS = {
    "rand": lambda *_: 0.5, "randn": lambda *_: 0.0,
    "randi": lambda limits, *_: (sum(limits) / 2 if isinstance(limits, tuple) else (1 + limits) / 2),
    "unifrnd": lambda a, b=None: (a + b) / 2 if b is not None else a, "normrnd": lambda mu, *_: mu,
    "exprnd": lambda mu, *_: mu, "poissrnd": lambda mu, *_: mu,
}


def _mean_of(name: str):
    def hook(interpreter, args, span):
        numbers = []
        for arg in args:
            if isinstance(arg, NumArray):
                numbers.append(tuple(arg.data))
            else:
                numbers.append(scalar(arg, f"an argument of {name}", span))
        return float(MEANS[name](*numbers))
    return hook


@dataclass
class Timed:
    value: float
    span: Span
    name: str = ""
    name_span: Span | None = None


@dataclass
class RawDynamics:
    """The dynamics in doubles, before the model's precision is chosen."""

    m0: list[tuple[str, int, Span, Span]] = field(default_factory=list)
    ft: list[Timed] = field(default_factory=list)
    allothers: Timed | None = None
    ip: list[tuple[str, int, Span, Span]] = field(default_factory=list)
    stop_at: Timed | None = None
    start_at: Timed | None = None
    delta_time: Timed | None = None
    max_loop: tuple[int, Span] | None = None
    resources: Value = None
    resources_at: Span | None = None
    span: Span | None = None
    # firing-time strings pnc draws at every firing: transition (or allothers) -> its firing_time expression
    random_ft: dict = field(default_factory=dict)
    random_numbers: list = field(default_factory=list)  # the decimals those expressions write

    def times(self, transitions: list[str]) -> list[float]:
        """Every time the model holds, for its precision; with GPenSIM's clock step."""
        values = [t.value for t in self.ft]
        values += [t.value for t in (self.allothers, self.stop_at, self.start_at, self.delta_time) if t]
        return values + [self.clock_step(transitions)]

    def firing_time(self, transition: str) -> float:
        explicit = next((t.value for t in self.ft if t.name == transition), 0.0)
        if explicit == 0 and self.allothers is not None:
            return self.allothers.value
        return explicit

    def clock_step(self, transitions: list[str]) -> float:
        """GPenSIM's delta_T: DELTA_TIME, else a quarter of the smallest firing time."""
        if self.delta_time is not None:
            return self.delta_time.value
        return 0.25 * min((self.firing_time(t) for t in transitions), default=0.0)


class _Reader:
    def __init__(self, evaluated: Evaluated, places: list[str], transitions: list[str]):
        self.e, self.places, self.transitions = evaluated, places, transitions
        self.current_key = ALL_OTHERS   # the ft entry being read (its random firing time, if any)
        self.told_random = False        # the note on pnc's stream is given once
        self.warnings: list[Diagnostic] = []
        self.raw = RawDynamics(span=evaluated.dynamics_call)

    def warn(self, message: str, span: Span, hint: str | None = None) -> None:
        self.warnings.append(Diagnostic("warning", message, span, hint))

    def field_span(self, name: str) -> Span:
        return self.e.dynamics_at.get(name, self.e.dynamics_call or self.e.pnstruct_at)

    def pairs(self, name: str) -> list[tuple[str, Value, Span, Span]]:
        value = self.e.dynamics.get(name)
        span = self.field_span(name)
        if value is None:
            return []
        if isinstance(value, Unknown):
            self.warn(f"pnc cannot compute {name}: {value.reason}; it is ignored", value.span)
            return []
        if isinstance(value, NumArray) and not value.data:
            return []
        if not isinstance(value, Cell):
            raise PncError(Diagnostic("error", f"{name} must be a cell list of name, value pairs, not "
                                      f"{describe(value)}", span))
        items = list(value.data)
        if len(items) % 2:
            raise PncError(Diagnostic("error", f"{name} holds {len(items)} items, not name, value pairs",
                                      span_of(items[-1], span)))
        out = []
        for i in range(0, len(items), 2):
            key, item = items[i], items[i + 1]
            if not isinstance(key, str):
                raise PncError(Diagnostic("error", f"expected a quoted name in {name}, found {describe(key)}",
                                          span_of(key, span)))
            key_span = span_of(key, span)
            out.append((str(key), item, key_span, key_span if isinstance(item, Unknown) else span_of(item, key_span)))
        return out

    # ---- m0
    def m0(self) -> None:
        value = self.e.dynamics.get("m0")
        if isinstance(value, NumArray) and value.data:
            self.m0_vector(value)
            return
        for place, count, name_span, value_span in self.pairs("m0"):
            tokens = self.count(count, f"the initial marking of '{place}'", value_span)
            if tokens is not None:
                self.raw.m0.append((place, tokens, name_span, value_span))

    def m0_vector(self, value: NumArray) -> None:
        """`dyn.m0 = [1 0 2]`: one count per place, in GPenSIM's (sorted) place order."""
        order = gpensim_order(self.places)
        span = self.field_span("m0")
        if len(value.data) != len(order):
            raise PncError(Diagnostic("error", f"m0 has {len(value.data)} numbers but the net has {len(order)} "
                                      "places (GPenSIM: 'initial marking must be same length as number of "
                                      "places')", span, "the order is the sorted place names: " + ", ".join(order)))
        for place, count in zip(order, value.data):
            tokens = self.count(count, f"the initial marking of '{place}'", span)
            if tokens:
                self.raw.m0.append((place, tokens, span, span))

    def count(self, value: Value, what: str, span: Span) -> int | None:
        if isinstance(value, Unknown):
            self.warn(f"{what} is not a constant ({value.reason}); pnc starts the place empty", span,
                      f"the value comes from {value.span}; write the number in the converted model's m0")
            return None
        if isinstance(value, bool) or not isinstance(value, (float, int)) or value < 0 or not is_whole(value):
            raise PncError(Diagnostic("error", f"{what} must be a whole number of tokens, not {describe(value)}",
                                      span))
        return int(value)

    # ---- ft
    def ft(self) -> None:
        for name, value, name_span, value_span in self.pairs("ft"):
            key = self.transition_key(name, name_span)
            self.current_key = key
            self.raw.random_ft.pop(key, None)  # a time given twice: the last one counts, as in GPenSIM
            seconds = self.time(value, f"the firing time of '{name}'", value_span)
            if seconds is None:
                continue
            timed = Timed(seconds, value_span, key, name_span)
            if key == ALL_OTHERS:
                self.raw.allothers = timed
            else:
                self.raw.ft = [t for t in self.raw.ft if t.name != key] + [timed]
        self.check_zero_times()

    def transition_key(self, name: str, span: Span) -> str:
        if name.lower() == ALL_OTHERS:
            return ALL_OTHERS  # GPenSIM compares with strcmpi
        if name not in self.transitions and \
                did_you_mean(name.lower(), [ALL_OTHERS, *self.transitions]) == f"did you mean '{ALL_OTHERS}'?":
            self.warn(f"'{name}' in ft is not a transition; read as '{ALL_OTHERS}'", span,
                      f"did you mean '{ALL_OTHERS}'? (GPenSIM would not recognise '{name}')")
            return ALL_OTHERS
        return name

    def time(self, value: Value, what: str, span: Span) -> float | None:
        if isinstance(value, Unknown):
            self.warn(f"{what} is not a constant ({value.reason}); ignored", span, f"it comes from {value.span}")
            return None
        if isinstance(value, NumArray) and len(value.data) == 3:
            hours, minutes, seconds = value.data
            value = seconds + 60 * minutes + 3600 * hours  # then checked as a number: [0 0 NaN] is NaN
        if isinstance(value, str):
            return self.random_time(str(value), what, span)
        if isinstance(value, bool) or not isinstance(value, (float, int)) or not math.isfinite(value) or value < 0:
            raise PncError(Diagnostic("error", f"{what} must be a non-negative number or [h m s], not "
                                      f"{describe(value)}", span))
        if value > MAX_TIME:  # times are int64 ticks at up to 6 decimals
            raise PncError(Diagnostic("error", f"{what} is {describe(value)}, more than the {MAX_TIME:.0e} TU pnc's "
                                      "64-bit clock holds", span))
        return float(value)

    def random_time(self, text: str, what: str, span: Span) -> float | None:
        """GPenSIM evaluates a string firing time at every firing (a random delay, such as
        `'unifrnd(1, 3)'` or `'2 + 0.5*randn(1)'`).  pnc runs deterministically: it takes
        the value with every random draw at its mean (for a linear expression, the mean)."""
        try:
            statements = parse_matlab(text, str(span)).script
        except PncError:
            statements = ()
        if len(statements) != 1 or not isinstance(statements[0], ExprStmt):
            self.warn(f"{what} is '{text}', which is not an expression pnc can read; ignored", span)
            return None
        interpreter = Interpreter(lambda name: None, {name: _mean_of(name) for name in MEANS})
        try:
            value = interpreter.single(interpreter.expression(statements[0].expr, Workspace()), span)
            mean = scalar(value, what, span)
        except EvalError as problem:
            self.warn(f"{what} is '{text}', which MATLAB evaluates at every firing; pnc cannot ({problem.reason}), "
                      "and ignores it", span, "write a number in the converted model's ft")
            return None
        if not any(isinstance(n, Apply) and isinstance(n.base, Ident) and n.base.name in MEANS
                   for n in walk(statements[0].expr)):
            return mean
        numbers: list[float] = []
        try:
            self.raw.random_ft[self.current_key] = firing_time_expr(statements[0].expr, numbers)
            self.raw.random_numbers += numbers
        except NotADraw:
            self.warn(f"{what} is '{text}', a random delay GPenSIM draws at every firing; pnc draws rand, randi, "
                      f"randn, unifrnd, normrnd and exprnd, not this, and uses its mean, {decimal_text(mean)}", span,
                      "write the time you want in the converted model's ft, or a firing_time with pnc's draws")
            return mean
        if not self.told_random:
            self.told_random = True
            self.warn(f"{what} is '{text}', a random delay GPenSIM draws at every firing: pnc draws it at every "
                      "firing too, from its own seeded stream (pnc simulate --seed), so runs match GPenSIM's in "
                      "distribution, not firing by firing (MATLAB's Mersenne Twister cannot be matched); GPenSIM's "
                      f"clock step takes one sample of it, pnc its mean, {decimal_text(mean)}", span,
                      "docs/gpensim.md, 'Random numbers'")
        return mean

    def check_zero_times(self) -> None:
        if self.raw.allothers is not None and self.raw.allothers.value:
            return
        given = {t.name: t.value for t in self.raw.ft}
        zero = [t for t in self.transitions if not given.get(t)]
        if given and any(given.values()) and zero:
            self.warn("GPenSIM v10 stops this model with 'Some firing times are zero' (when any firing time is "
                      "given, all must be non-zero, or an 'allothers' given); pnc runs it with 0 for "
                      + ", ".join(zero[:5]) + (" ..." if len(zero) > 5 else ""), self.field_span("ft"),
                      "add 'allothers', T to the ft list")

    # ---- ip, resources, costs, the rest
    def ip(self) -> None:
        for name, value, name_span, value_span in self.pairs("ip"):
            if isinstance(value, Unknown):
                self.warn(f"the priority of '{name}' is not a constant ({value.reason}); ignored", value_span)
                continue
            if isinstance(value, bool) or not isinstance(value, (float, int)) or not is_whole(value):
                raise PncError(Diagnostic("error", f"the priority of '{name}' must be a whole number, not "
                                          f"{describe(value)}", value_span))
            self.raw.ip.append((name, int(value), name_span, value_span))

    def other_fields(self) -> None:
        for name in self.e.dynamics.names():
            if name in ("m0", "ft", "ip"):
                continue
            if name == "re":
                self.raw.resources, self.raw.resources_at = self.e.dynamics.get("re"), self.field_span("re")
            elif name in COSTS:
                self.warn(f"'{name}' gives firing costs; pnc does not compute costs, and ignores it",
                          self.field_span(name))
            else:
                self.warn(f"'{name}' is not a field GPenSIM's initialdynamics reads; ignored", self.field_span(name),
                          did_you_mean(name, ["m0", "ft", "ip", "re", *COSTS]))

    def options(self) -> None:
        info, spans = self.e.global_info, self.e.global_info_at
        for name in GLOBAL_OPTIONS:
            if info.has(name):
                self.option(name, info.get(name), spans.get(name, self.e.pnstruct_at))
        for name, meaning in UNSUPPORTED_OPTIONS.items():
            if info.has(name) and not (name == "STOP_SIMULATION" and not info.get(name)):
                self.warn(f"global_info.{name} is {meaning}; ignored", spans.get(name, self.e.pnstruct_at))

    def option(self, name: str, value: Value, span: Span) -> None:
        if name == "MAX_LOOP":
            if isinstance(value, (float, int)) and not isinstance(value, bool) and math.isfinite(value) and value >= 1:
                self.raw.max_loop = (int(value), span)
            else:
                self.warn(f"global_info.MAX_LOOP is {describe(value)}, not a number of loops; ignored", span)
            return
        seconds = self.time(value, f"global_info.{name}", span)
        if seconds is None:
            return
        timed = Timed(seconds, span)
        if name == "STOP_AT":
            self.raw.stop_at = timed
        elif name == "START_AT":
            self.raw.start_at = timed if seconds else None
        elif seconds > 0:
            self.raw.delta_time = timed
        else:
            self.warn("global_info.DELTA_TIME is 0; GPenSIM then never advances its clock, pnc uses a quarter "
                      "of the smallest firing time", span)


def gpensim_order(names: list[str]) -> list[str]:
    """GPenSIM's order of places and transitions: MATLAB's unique(), by character code."""
    return sorted(set(names), key=lambda n: [ord(c) for c in n])


def read_dynamics(evaluated: Evaluated, places: list[str], transitions: list[str]) -> tuple[RawDynamics, list]:
    reader = _Reader(evaluated, places, transitions)
    if evaluated.dynamics is not None:
        reader.m0()
        reader.ft()
        reader.ip()
        reader.other_fields()
    reader.options()
    return reader.raw, reader.warnings


def dynamics_decl(raw: RawDynamics, precision: int, transitions: list[str], warnings: list[Diagnostic],
                  span: Span, colourless=None, priorities: dict | None = None) -> DynamicsDecl:
    """The dynamics block the importer writes (GPenSIM's run-time rules switched on).
    `colourless(place, span)`: the initial token of a coloured place (else None: a plain place);
    `priorities`: transition -> the variable its priority is (the processors change it)."""

    def initial(place: str, n: int, at: Span):
        token = colourless(place, at) if colourless else None
        return Literal(n, span=at, type=INT) if token is None else tuple([token] * n)

    def time(timed: Timed):
        value = rounded(timed.value, precision)
        if value != timed.value:
            warnings.append(Diagnostic("warning", f"{decimal_text(timed.value)} has more than {precision} "
                                       f"decimals; pnc rounds it to {decimal_text(value)}", timed.span))
        return number_expr(value, timed.span)

    items = []
    if raw.m0:
        items.append(DynamicsItem("m0", tuple(MapEntry(p, initial(p, n, vs), ns, vs)
                                              for p, n, ns, vs in raw.m0), span))
    times = [t for t in raw.ft if not (t.value == 0 and raw.allothers is not None and raw.allothers.value)]
    entries = [MapEntry(t.name, time(t), t.name_span, t.span) for t in times]
    if raw.allothers is not None:
        entries.append(MapEntry(ALL_OTHERS, time(raw.allothers), raw.allothers.name_span, raw.allothers.span))
    if entries:
        items.append(DynamicsItem("ft", tuple(entries), span))
    priorities = priorities or {}
    fixed = [MapEntry(t, Literal(n, span=vs, type=INT), ns, vs) for t, n, ns, vs in raw.ip if t not in priorities]
    changing = [MapEntry(t, Name(var, span=span), span, span) for t, var in priorities.items()]
    if fixed or changing:
        items.append(DynamicsItem("ip", tuple(fixed + changing), span))
    for key in ("stop_at", "start_at", "delta_time"):
        timed = getattr(raw, key)
        if timed is not None:
            items.append(DynamicsItem(key, time(timed), timed.span))
    if raw.max_loop is not None and raw.stop_at is None:
        items.append(DynamicsItem("max_loop", Literal(raw.max_loop[0], span=raw.max_loop[1], type=INT),
                                  raw.max_loop[1]))
    items.append(DynamicsItem("semantics", Name("gpensim", span=span), span))
    return DynamicsDecl(tuple(items), span)


def model_precision(raw: RawDynamics, transitions: list[str], extra=()) -> int:
    return choose_precision([*raw.times(transitions), *raw.random_numbers, *extra])


def random_firing_times(raw: RawDynamics, transitions: list[str]) -> dict:
    """transition -> the firing_time expression of its random firing-time string (`allothers`' for
    every transition whose own time is 0, as GPenSIM gives it)."""
    given = {t.name: t.value for t in raw.ft}
    times = {t: raw.random_ft[t] for t in transitions if t in raw.random_ft}
    if ALL_OTHERS in raw.random_ft:
        times.update({t: raw.random_ft[ALL_OTHERS] for t in transitions if not given.get(t) and t not in times})
    return times
