"""Random valid, resolved, typed Models for differential tests.

`random_model(r)` builds one model from a chooser `r` with `integers(lo, hi)`,
`booleans()` and `choice(seq)`; `models()` is the hypothesis strategy,
`seeded_model(seed)` the same generator driven by `random.Random(seed)` (for
batches of C programs compiled once per test session).

The models have places (some typed with a record), transitions, weights,
inhibitors, priorities, firing times incl. 0, guards and actions over
int/fixed/bool/enum variables, selects with where-clauses on token fields,
firing_time expressions, and names that are hostile to generated code.  A
zero firing time is only given to transitions that consume from a place no
transition refills, so no zero-time cycle runs into the Zeno limit.
"""

from __future__ import annotations

import random
from dataclasses import replace

from hypothesis import strategies as st

from pnc.model import (BOOL, FIXED, INT, Arc, Array, ArraySource, Assign, Binary, Call, Conditional, Dynamics,
                       Element, EnumDecl, EnumValue,
                       FieldDecl, Field, If, Literal, Logic, Model, Now, Place, Port, RecordDecl, Select,
                       TokenCount, TokenValue, Transition, Type, Unary, VarRef, Variable, Warn)
from pnc.model.arcs import ArcKind

COLOR = Type("enum", "Color")
MEMBERS = ("red", "green", "blue")
RECORD = "Tok"
FIELDS = (("a", INT), ("f", FIXED), ("c", COLOR), ("b", BOOL))
EDGES = (2 ** 63 - 1, -(2 ** 63), 2 ** 62, -(2 ** 62), 3037000499, -3037000500, 10 ** 15, -(10 ** 15))
NASTY = ("pHNa+", "x*/y", "__init__", "int", "while", '"; DROP', "p x", "a??/b", "t*/", "/*c", "self", "None")


class _Seeded:
    def __init__(self, seed: int):
        self.rng = random.Random(seed)

    def integers(self, lo: int, hi: int) -> int:
        return self.rng.randint(lo, hi)

    def booleans(self) -> bool:
        return self.rng.random() < 0.5

    def choice(self, seq):
        return seq[self.rng.randrange(len(seq))]


class _Drawn:
    def __init__(self, draw):
        self.draw = draw

    def integers(self, lo: int, hi: int) -> int:
        return self.draw(st.integers(lo, hi))

    def booleans(self) -> bool:
        return self.draw(st.booleans())

    def choice(self, seq):
        return self.draw(st.sampled_from(list(seq)))


class _Builder:
    def __init__(self, r, precision: int, nasty: bool, draws: bool = False):
        self.r, self.precision, self.scale = r, precision, 10 ** precision
        self.nasty = nasty
        self.draws = draws       # random draws may appear (randi, unifrnd ...: pnc.model.draws)
        self.drawing = False     # ... here: in on start, a firing time, on complete
        self.sites = 0           # the draws of the logic block so far (each one's site)
        self.moment = False      # draws in a guard
        self.vars: list[Variable] = []
        self.places: list[Place] = []
        self.bound: list[str] = []  # select variables in scope
        self.used_names: set[str] = set()

    def name(self, prefix: str, i: int) -> str:
        if self.nasty and self.r.integers(0, 2) == 0:
            candidate = self.r.choice(NASTY)
            if candidate not in self.used_names:
                self.used_names.add(candidate)
                return candidate
        name = f"{prefix}{i}"
        self.used_names.add(name)
        return name

    # ---- expressions ----
    def expr(self, kind: str, depth: int):
        r = self.r
        if self.drawing and kind in ("int", "fixed") and r.integers(0, 3) == 0:
            return self._draw(kind, depth)
        leaf = depth <= 0 or r.integers(0, 2) == 0
        if kind == "int":
            return self._int_leaf() if leaf else self._int_node(depth)
        if kind == "fixed":
            return self._fixed_leaf() if leaf else self._fixed_node(depth)
        if kind == "bool":
            return self._bool_leaf() if leaf else self._bool_node(depth)
        return self._enum(depth)

    def _draw(self, kind: str, depth: int):
        """A random draw; its arguments may be anything (a bad one is the run's error in every execution)."""
        r = self.r
        if kind == "int":
            func = "randi"
            lo = self.expr("int", depth - 1) if r.integers(0, 3) == 0 else Literal(r.integers(-5, 3), type=INT)
            args = (lo, Literal(r.integers(3, 40), type=INT) if r.integers(0, 5) else self.expr("int", depth - 1))
        else:
            func = r.choice(("unifrnd", "rand", "randn", "normrnd", "exprnd"))
            def small(lo, hi):
                return Literal(r.integers(lo, hi) * self.scale // 2, type=FIXED) if r.integers(0, 4) \
                    else self.expr("fixed", depth - 1)
            args = {"unifrnd": lambda: (small(-2, 2), small(2, 6)), "rand": lambda: (), "randn": lambda: (),
                    "normrnd": lambda: (small(-2, 6), small(0, 3)), "exprnd": lambda: (small(0, 4),)}[func]()
        self.sites += 1
        return Call(func, args, type=INT if kind == "int" else FIXED, site=self.sites - 1, moment=self.moment)

    def _vars_of(self, kind: str):
        return [v for v in self.vars if v.type.kind == kind]

    def _field(self, name: str, type_: Type):
        if not self.bound:
            return None
        return Field(self.r.choice(self.bound), name, type=type_)

    def _int_leaf(self):
        r = self.r
        pick = r.integers(0, 4)
        if pick == 1 and self._vars_of("int"):
            return VarRef(r.choice(self._vars_of("int")).name, type=INT)
        if pick == 2 and self.places:
            return TokenCount(r.choice(self.places).name, type=INT)
        if pick == 3 and self.bound:
            return self._field("a", INT)
        if r.integers(0, 7) == 0:  # the edges of int64, where overflow checks live
            return Literal(r.choice(EDGES), type=INT)
        return Literal(r.integers(-4, 9), type=INT)

    def _int_node(self, depth: int):
        r = self.r
        op = r.choice(("+", "-", "*", "/", "mod", "abs", "min", "clamp", "int", "neg", "if"))
        if op in ("/", "mod"):
            divisor = Literal(r.choice((1, 2, 3, -2, 7)), type=INT) if r.integers(0, 12) else self.expr("int", 0)
            return Binary(op, self.expr("int", depth - 1), divisor, type=INT)
        if op in ("+", "-", "*"):
            return Binary(op, self.expr("int", depth - 1), self.expr("int", depth - 1), type=INT)
        if op == "abs":
            return Call("abs", (self.expr("int", depth - 1),), type=INT)
        if op == "min":
            return Call(r.choice(("min", "max")), (self.expr("int", depth - 1), self.expr("int", depth - 1)), type=INT)
        if op == "clamp":
            return Call("clamp", (self.expr("int", depth - 1), Literal(-3, type=INT), Literal(r.integers(-3, 20), type=INT)), type=INT)
        if op == "int":
            return Call("int", (self.expr("fixed", depth - 1),), type=INT)
        if op == "neg":
            return Unary("-", self.expr("int", depth - 1), type=INT)
        return Conditional(self.expr("bool", depth - 1), self.expr("int", depth - 1), self.expr("int", depth - 1), type=INT)

    def _fixed_leaf(self):
        r = self.r
        pick = r.integers(0, 4)
        if pick == 1 and self._vars_of("fixed"):
            return VarRef(r.choice(self._vars_of("fixed")).name, type=FIXED)
        if pick == 2:
            return Now(type=FIXED)
        if pick == 3 and self.bound:
            return self._field("f", FIXED)
        if r.integers(0, 7) == 0:
            return Literal(r.choice(EDGES), type=FIXED)
        return Literal(r.integers(-3 * self.scale, 5 * self.scale) // max(1, self.scale // 4 or 1) * max(1, self.scale // 4 or 1),
                       type=FIXED)

    def _fixed_node(self, depth: int):
        r = self.r
        op = r.choice(("+", "-", "*", "/", "mixed", "fixed", "abs", "max", "if", "mod"))
        if op == "mod":
            return Binary(op, self.expr("fixed", depth - 1), Literal(3 * self.scale // 2 or 1, type=FIXED), type=FIXED)
        if op in ("+", "-", "*"):
            return Binary(op, self.expr("fixed", depth - 1), self.expr("fixed", depth - 1), type=FIXED)
        if op == "/":
            divisor = Literal(r.choice((1, 2, 4)) * self.scale, type=FIXED) if r.integers(0, 12) else self.expr("fixed", 0)
            return Binary("/", self.expr("fixed", depth - 1), divisor, type=FIXED)
        if op == "mixed":
            left, right = self.expr("fixed", depth - 1), self.expr("int", depth - 1)
            if r.booleans():
                left, right = right, left
            return Binary(r.choice(("+", "-", "*", "/")), left, right, type=FIXED)
        if op == "fixed":
            return Call("fixed", (self.expr("int", depth - 1),), type=FIXED)
        if op == "abs":
            return Call("abs", (self.expr("fixed", depth - 1),), type=FIXED)
        if op == "max":
            return Call(r.choice(("min", "max")), (self.expr("fixed", depth - 1), self.expr("int", depth - 1)), type=FIXED)
        return Conditional(self.expr("bool", depth - 1), self.expr("fixed", depth - 1), self.expr("int", depth - 1), type=FIXED)

    def _bool_leaf(self):
        r = self.r
        pick = r.integers(0, 3)
        if pick == 1 and self._vars_of("bool"):
            return VarRef(r.choice(self._vars_of("bool")).name, type=BOOL)
        if pick == 2 and self.bound:
            return self._field("b", BOOL)
        return Literal(r.booleans(), type=BOOL)

    def _bool_node(self, depth: int):
        r = self.r
        op = r.choice(("cmp", "cmp", "fcmp", "and", "or", "not", "enum"))
        if op == "cmp":
            return Binary(r.choice(("==", "!=", "<", "<=", ">", ">=")), self.expr("int", depth - 1),
                          self.expr("int", depth - 1), type=BOOL)
        if op == "fcmp":
            return Binary(r.choice(("<", "<=", ">", ">=", "==")), self.expr("fixed", depth - 1),
                          self.expr(r.choice(("fixed", "int")), depth - 1), type=BOOL)
        if op in ("and", "or"):
            return Binary(op, self.expr("bool", depth - 1), self.expr("bool", depth - 1), type=BOOL)
        if op == "not":
            return Unary("not", self.expr("bool", depth - 1), type=BOOL)
        return Binary(r.choice(("==", "!=")), self._enum(depth - 1), self._enum(depth - 1), type=BOOL)

    def _enum(self, depth: int):
        r = self.r
        pick = r.integers(0, 3)
        if pick == 1 and self._vars_of("enum"):
            return VarRef(r.choice(self._vars_of("enum")).name, type=COLOR)
        if pick == 2 and self.bound:
            return self._field("c", COLOR)
        if pick == 3 and depth > 0:
            return Conditional(self.expr("bool", depth - 1), self._enum(depth - 1), self._enum(depth - 1), type=COLOR)
        return Literal(EnumValue("Color", r.choice(MEMBERS)), type=COLOR)

    def statements(self, depth: int, count: int):
        r = self.r
        out = []
        for _ in range(count):
            pick = r.integers(0, 6)
            if pick <= 3 and self.vars:
                v = r.choice(self.vars)
                out.append(Assign(v.name, self.expr(v.type.kind, 2)))
            elif pick == 4 and depth > 0:
                out.append(If(self.expr("bool", 2), tuple(self.statements(depth - 1, 1)),
                              tuple(self.statements(depth - 1, r.integers(0, 1)))))
            elif pick == 5:
                out.append(Warn(r.choice(("hello", "watch */ out", 'quote " and \\ back', "x??/y"))))
        return out


def _initial(kind: str, r, scale: int):
    if kind == "int":
        return r.integers(-3, 3)
    if kind == "fixed":
        return r.integers(-2, 2) * scale
    if kind == "bool":
        return r.booleans()
    return EnumValue("Color", r.choice(MEMBERS))


def _token(r, scale: int) -> TokenValue:
    return TokenValue(RECORD, (r.integers(-2, 6), r.integers(0, 8) * scale // 4, EnumValue("Color", r.choice(MEMBERS)),
                               r.booleans()))


def random_model(r, nasty: bool = True, draws: bool = False, places: tuple[int, int] = (1, 5),
                 transitions: tuple[int, int] = (1, 5)) -> Model:
    """`places`, `transitions`: how many of each, drawn between the two (wide_model asks for hundreds)."""
    precision = r.choice((0, 1, 2, 3, 3))
    scale = 10 ** precision
    b = _Builder(r, precision, nasty, draws)
    for i in range(r.integers(0, 4)):
        kind = r.choice(("int", "fixed", "bool", "enum"))
        type_ = {"int": INT, "fixed": FIXED, "bool": BOOL, "enum": COLOR}[kind]
        low = high = None
        initial = _initial(kind, r, scale)
        if kind in ("int", "fixed") and r.integers(0, 2) == 0:
            unit = 1 if kind == "int" else scale
            low, high = -20 * unit, 20 * unit
        b.vars.append(Variable(r.choice((f"v{i}", f"m{i}.x")) if not nasty else f"v{i}", type_, initial, low, high))
    n_places = r.integers(*places)
    for i in range(n_places):
        typed = r.integers(0, 2) == 0
        capacity = r.choice((None, 2, 4, 8)) if typed else None
        b.places.append(Place(b.name("p", i), token_type=RECORD if typed else None, capacity=capacity))
    transitions = [Transition(b.name("t", i)) for i in range(r.integers(*transitions))]
    arcs, logic = [], []
    for t in transitions:
        inputs = _pick_places(r, b.places, 0, 2)
        typed_inputs = [p for p in inputs if p.token_type]
        for p in inputs:
            arcs.append(Arc(p.name, t.name, 1 if p.token_type else r.integers(1, 2)))
        for p in _pick_places(r, b.places, 0, 2):
            if p.token_type and not typed_inputs:
                continue
            arcs.append(Arc(t.name, p.name, 1 if p.token_type else r.integers(1, 2)))
        if r.integers(0, 3) == 0:
            p = r.choice(b.places)
            if p.name not in {a.source for a in arcs if a.target == t.name}:
                arcs.append(Arc(p.name, t.name, r.integers(1, 3), kind=ArcKind.INHIBITOR))
        logic_block = _logic(b, r, t, typed_inputs)
        if logic_block is not None:
            logic.append(logic_block)
    refilled = {a.target for a in arcs if a.kind is ArcKind.NORMAL and a.source in {t.name for t in transitions}}
    firing_times = []
    for t in transitions:
        sources = [a.source for a in arcs if a.target == t.name and a.kind is ArcKind.NORMAL]
        may_be_instant = any(s not in refilled for s in sources)
        ticks = r.integers(0 if may_be_instant else 1, 8) * scale // 4 or (0 if may_be_instant else 1)
        firing_times.append((t.name, ticks))
    logic = [_instant_safe(lg, dict(firing_times)) for lg in logic]
    m0 = []
    for p in b.places:
        if p.token_type:
            tokens = tuple(_token(r, scale) for _ in range(r.integers(0, min(3, p.capacity or 3))))
            if tokens:
                m0.append((p.name, tokens))
        elif (count := r.integers(0, 3)):
            m0.append((p.name, count))
    priorities = tuple((t.name, r.integers(0, 2)) for t in transitions if r.booleans())
    stop_at = r.integers(2, 12) * scale if precision < 3 else r.integers(2, 6) * scale // 2
    ports = tuple(Port(p.name, "in") for p in b.places if p.token_type and p.name not in refilled)
    return Model(
        name=r.choice(("rnd", "net", "__init__", "x*/y", "while")) if nasty else "rnd",
        modules=(), places=tuple(b.places), transitions=tuple(transitions), arcs=tuple(arcs), ports=ports,
        enums=(EnumDecl("Color", MEMBERS),),
        records=(RecordDecl(RECORD, tuple(FieldDecl(n, t) for n, t in FIELDS)),),
        variables=tuple(b.vars), logic=tuple(logic),
        dynamics=Dynamics(m0=tuple(m0), firing_times=tuple(firing_times), default_firing_time=scale,
                          priorities=priorities, stop_at=stop_at),
        precision=precision)


def _pick_places(r, places, lo, hi):
    count = r.integers(lo, min(hi, len(places)))
    chosen = []
    for _ in range(count):
        p = r.choice(places)
        if p not in chosen:
            chosen.append(p)
    return chosen


def _logic(b: _Builder, r, t: Transition, typed_inputs) -> Logic | None:
    if r.integers(0, 3) == 0 and not typed_inputs:
        return None
    b.bound = []
    selects = []
    for i, p in enumerate(typed_inputs):
        if r.integers(0, 2):
            var = f"k{i}"
            where = None
            if r.booleans():
                b.bound = [var]
                where = b.expr("bool", 2)
            selects.append(Select(var, p.name, where))
    b.bound = [s.var for s in selects]
    b.drawing, b.sites = b.draws, 0  # draws are allowed from here on (not in a where clause)
    b.moment = True  # a guard's draws are drawn again at every moment
    guard = b.expr("bool", 2) if r.integers(0, 2) == 0 else None
    b.moment = False
    on_start = tuple(b.statements(1, r.integers(0, 2) + b.draws))
    firing_time = None
    if r.integers(0, 4 - 2 * b.draws) == 0:
        firing_time = Call("max", (b.expr("fixed", 1), Literal(r.choice((-1, 1, 2)) * b.scale // 2 or 1, type=FIXED)),
                           type=FIXED)
    on_complete = tuple(b.statements(1, r.integers(0, 2)))
    b.bound, b.drawing = [], False
    return Logic(t.name, tuple(selects), guard, firing_time, on_start, on_complete)


def _instant_safe(logic: Logic, firing_times: dict[str, int]) -> Logic:
    """A firing_time expression may not make a refilled transition instant (Zeno)."""
    if logic.firing_time is None or firing_times[logic.transition] == 0:
        return logic
    floor = Literal(1, type=FIXED)
    return Logic(logic.transition, logic.selects, logic.guard,
                 Call("max", (logic.firing_time, floor), type=FIXED), logic.on_start, logic.on_complete)


@st.composite
def models(draw, nasty: bool = True, draws: bool = False) -> Model:
    return random_model(_Drawn(draw), nasty, draws)


def seeded_model(seed: int, nasty: bool = True, draws: bool = False) -> Model:
    return random_model(_Seeded(seed), nasty, draws)


#: a wide model's transitions: past 255, so the C engine's transition, rank and logic-body indices are 16-bit
WIDE_TRANSITIONS = (256, 300)


def wide_model(seed: int) -> Model:
    """A random model with more than 255 transitions (and about as many places), seeded.  Logic on one
    transition in four (and on every one that selects), so that one of hundreds of random run-time errors
    does not end every run at its first instant."""
    model = random_model(_Seeded(seed), False, places=(200, 280), transitions=WIDE_TRANSITIONS)
    return replace(model, logic=tuple(lg for i, lg in enumerate(model.logic) if i % 4 == 0 or lg.selects))


# --------------------------------------------------------------------------
# Running the three back ends (shared by the codegen tests)

import importlib.util  # noqa: E402
import shutil  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402

STRICT_C = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wconversion", "-Wshadow"]
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=undefined", "-O0"]


def reference_trace(model: Model, until: int | None = None, tokens=None, arrivals=(), inputs=()) -> str:
    """The oracle's trace: the Model-level reference simulator (pnc.simulation.reference); `inputs`:
    sensor values (tick, input, value) written at their times."""
    from pnc.pipeline import reference_simulate
    from pnc.simulation.run import format_trace

    return format_trace(model, reference_simulate(model, until=until, tokens=tokens, arrivals=arrivals,
                                                  inputs=inputs))


def with_inputs(model: Model, seed: int) -> tuple[Model, list[tuple[int, str, int]]]:
    """The model with one or two plain places made `in` ports, and a few tokens at given times
    for them, drawn from the seed: (tick, place, count) in time order.  (Tokens from outside go
    into input places: the proofs the C engine is sized by count on that.)"""
    from dataclasses import replace

    from pnc.model import Port

    plain = [p.name for p in model.places if not p.token_type]
    until = model.dynamics.stop_at or 0
    if not plain or until < 2:
        return model, []
    rng = random.Random(seed)
    chosen = sorted({rng.choice(plain) for _ in range(2)})
    model = replace(model, ports=model.ports + tuple(Port(p, "in") for p in chosen))
    return model, sorted((rng.randrange(until), rng.choice(chosen), rng.randint(1, 2)) for _ in range(3))


def with_resets(model: Model, seed: int) -> Model:
    """The model with reset arcs (pnc.model.arcs: firing empties the place) from random places,
    plain and typed, into about half of its transitions, drawn from the seed; some on a place
    the transition also takes from (the normal arc takes first, the reset the rest)."""
    from dataclasses import replace

    rng = random.Random(seed)
    resets = [Arc(rng.choice(model.places).name, t.name, 1, kind=ArcKind.RESET)
              for t in model.transitions if rng.random() < 0.5]
    return replace(model, arcs=model.arcs + tuple(resets))


def with_keyed_selects(model: Model, seed: int) -> Model:
    """The model with every select's where clause led by a test of the token's colour, `k.c == red`
    (or `k.c == red or k.c == v0`, an enum variable), and its typed places long enough (at least 12, four
    per colour) to be indexed by that field (pnc.ir.index): the index, against the scan of the reference."""
    from dataclasses import replace

    rng = random.Random(seed)
    enum_vars = [v.name for v in model.variables if v.type == COLOR]

    def value():
        if enum_vars and rng.random() < 0.3:
            return VarRef(rng.choice(enum_vars), type=COLOR)
        return Literal(EnumValue("Color", rng.choice(MEMBERS)), type=COLOR)

    def keyed(select: Select) -> Select:
        test = Binary("==", Field(select.var, "c", type=COLOR), value(), type=BOOL)
        if rng.random() < 0.3:
            test = Binary("or", test, Binary("==", value(), Field(select.var, "c", type=COLOR), type=BOOL), type=BOOL)
        where = test if select.where is None else Binary("and", test, select.where, type=BOOL)
        return replace(select, where=where)

    logic = tuple(replace(lg, selects=tuple(keyed(s) for s in lg.selects)) for lg in model.logic)
    places = tuple(replace(p, capacity=rng.choice((None, 12, 16))) if p.token_type else p for p in model.places)
    return replace(model, logic=logic, places=places)


@st.composite
def models_with_keyed_selects(draw, nasty: bool = True) -> Model:
    return with_keyed_selects(random_model(_Drawn(draw), nasty), draw(st.integers(0, 1 << 30)))


@st.composite
def models_with_resets(draw, nasty: bool = True) -> Model:
    return with_resets(random_model(_Drawn(draw), nasty), draw(st.integers(0, 1 << 30)))


def under_gpensim(model: Model, seed: int) -> Model:
    """The model under GPenSIM's rules (semantics = gpensim), with half of the seeds giving the
    clock step (delta_time) themselves and the rest taking GPenSIM's quarter of the smallest
    firing time when that is whole ticks; priorities from the model, or none (then GPenSIM's
    order is by name alone)."""
    from dataclasses import replace

    from pnc.model.gpensim import clock_step_is_exact, smallest_firing_time

    rng = random.Random(seed)
    dynamics = replace(model.dynamics, semantics="gpensim")
    smallest = smallest_firing_time(model)
    if seed % 2 or not clock_step_is_exact(replace(model, dynamics=dynamics)):
        dynamics = replace(dynamics, delta_time=rng.choice([max(1, smallest // 4), max(1, smallest // 3),
                                                            rng.randint(1, max(1, smallest or 1))]))
    if rng.random() < 0.3:
        dynamics = replace(dynamics, priorities=())
    if rng.random() < 0.3:
        dynamics = replace(dynamics, start_at=rng.randrange(0, max(1, (model.dynamics.stop_at or 2) // 2)))
    return replace(model, dynamics=dynamics)


def runtime_trace(model: Model, until: int | None = None, tokens=None) -> str:
    """`pnc simulate`'s trace: the Python runtime over the IR."""
    from pnc.pipeline import simulate
    from pnc.simulation.run import format_trace

    return format_trace(model, simulate(model, until=until, tokens=tokens))


def load_python_controller(path: Path):
    spec = importlib.util.spec_from_file_location(f"pnc_generated_{abs(hash(str(path)))}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def python_trace(module, until: int, pushes=(), arrivals=(), tickless: bool = False) -> str:
    """Run a generated Python controller in-process; `pushes` are (place, raw token tuple),
    `arrivals` (tick, place, count) in time order.  `tickless`: as a host loop that sleeps until
    next_event, advancing the clock only to next_event + 1 (after a call at next_event itself, which
    must do nothing) and to the arrivals."""
    lines: list[str] = []
    c = module.CONTROLLER()
    c.trace = lines.append
    advance = (lambda ticks: _sleep_through(c, lines, ticks)) if tickless else c.advance_to_ticks
    for place, token in pushes:
        c.push(place, token)
    for tick, place, count in arrivals:
        if tick >= until:
            break
        advance(tick)
        c.add_tokens(place, count)
    if tickless:
        advance(until)
    c.run_until_ticks(until)
    c.finish_ticks(until)
    return "".join(line + "\n" for line in lines)


def _sleep_through(c, lines: list[str], ticks: int) -> None:
    """advance_to_ticks(ticks) in the calls a loop that sleeps until next_event makes."""
    while (due := c.next_event()) is not None and due < ticks:
        if due > c.now:
            written = len(lines)
            c.advance_to_ticks(due)
            assert len(lines) == written, f"next_event said {due}, but advance_to_ticks({due}) ran events"
        c.advance_to_ticks(due + 1)
    c.advance_to_ticks(ticks)


def have_gcc() -> bool:
    return shutil.which("gcc") is not None


def compile_c(sources: list[Path], output: Path, extra: list[str] = ()) -> None:
    result = subprocess.run(["gcc", *STRICT_C, *SANITIZE, *extra, "-o", str(output), *map(str, sources)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError("gcc failed:\n" + result.stderr[-6000:])


def run_program(args: list[str], timeout: float = 60, input_text: str | None = None) -> str:
    result = subprocess.run(args, capture_output=True, text=True, timeout=timeout, input=input_text)
    assert result.returncode == 0, result.stderr[-3000:]
    return result.stdout


def batch_driver(bases: list[str], arrivals: dict[str, list[tuple[int, int, int]]] | None = None,
                 tick_work: int | None = None) -> str:
    """One C program running any of several generated controllers: `prog K UNTIL_TICKS`;
    `arrivals`: per base, plain tokens (tick, place index, count) to add at their times.  With
    `tick_work`, the controllers run as a real-time loop does, through tick with that much work per
    call: every instant is spread over calls (the caller calls again while work is left)."""
    lines = ["#include <stdio.h>", "#include <stdlib.h>"]
    for base in bases:
        if tick_work is not None:
            lines += [f"#define {base.upper()}_TICK_WORK {tick_work}u"]
        lines += [f"#define {base.upper()}_IMPLEMENTATION", f'#include "{base}.h"']
    if tick_work is not None:
        lines += _tick_through(bases)
    counted = " trace_bytes += length;" if tick_work is not None else ""
    lines += ["static void print_trace(void *ctx, const char *text, uint32_t length) "
              f"{{ (void)ctx; fwrite(text, 1, length, stdout);{counted} }}",
              "int main(int argc, char **argv) {", "    int k;", "    int64_t until;",
              "    if (argc != 3) return 2;", "    k = atoi(argv[1]);", "    until = (int64_t)atoll(argv[2]);",
              "    switch (k) {"]
    for k, base in enumerate(bases):
        lines += [f"    case {k}: {{", f"        static {base}_state s;", f"        {base}_init(&s);",
                  f"        {base}_set_trace(&s, print_trace, NULL);"]
        for tick, place, count in (arrivals or {}).get(base, ()):
            advance = f"{base}_advance_to" if tick_work is None else f"{base}_tick_through"
            lines += [f"        if (INT64_C({tick}) < until) {{", f"            (void){advance}(&s, INT64_C({tick}));",
                      f"            (void){base}_add_tokens(&s, {place}, {count}u);", "        }"]
        if tick_work is not None:
            lines += [f"        (void){base}_tick_through(&s, until);"]
        lines += [f"        (void){base}_run_until(&s, until);", f"        {base}_finish(&s, until);", "        break;",
                  "    }"]
    lines += ["    default:", "        return 2;", "    }", "    return 0;", "}"]
    return "\n".join(lines) + "\n"


def _tick_through(bases: list[str]) -> list[str]:
    """<base>_tick_through(s, now): tick until every instant before now is done, as a tickless loop does:
    a call only at next_event + 1 (and again while work is left), after a call at next_event itself that
    must write nothing (else next_event was late: exit 3).  GPenSIM's rules have no tick: the run_until
    after it runs them."""
    lines = ["static unsigned long trace_bytes; /* written so far: a call that must do nothing writes none */"]
    for base in bases:
        N = base.upper()
        lines += [f"static int {base}_tick_through({base}_state *s, int64_t now) {{", f"#ifdef {N}_GPENSIM",
                  f"    return {base}_advance_to(s, now); /* PNC_ERR_POLICY: nothing done, as the plain driver */",
                  "#else", "    for (;;) {", f"        int64_t due = {base}_next_event(s), call = now;", "        int result;",
                  "        if (due != PNC_NEVER && due < now) {",
                  "            unsigned long before = trace_bytes;",
                  "            if (s->instant == 0u && due > s->now) { /* an open instant goes on at its own time */",
                  f"                (void){base}_tick(s, due);",
                  "                if (trace_bytes != before) {",
                  '                    fprintf(stderr, "next_event said %lld, but tick(%lld) ran events\\n", '
                  "(long long)due, (long long)due);",
                  "                    exit(3);", "                }", "            }",
                  "            call = due + 1;", "        }",
                  f"        result = {base}_tick(s, call);",
                  f"        if (result < 0 || (result != {N}_WORK_LEFT && call == now)) {{", "            return result;",
                  "        }", "    }", "#endif", "}"]
    return lines


def python_executable() -> str:
    return sys.executable


def with_arrays(model: Model, seed: int) -> Model:
    """The model with arrays made when the run starts (docs/language.md, "Arrays"): an int array drawn by
    randi (sometimes sorted, reversed or shuffled), a fixed one of normrnd or exprnd draws, an enum list
    shuffled; and about a third of the int, fixed and enum literals of its logic replaced by elements of
    them, indexed by a literal or by an int variable folded into the array's length, now and then one past
    the end (the error `index of X out of range`, in every execution)."""
    rng = random.Random(seed)
    scale = model.tick_scale()
    def wrapped(source: ArraySource) -> ArraySource:
        for step in rng.choice(((), ("sort",), ("reverse",), ("shuffle",), ("sort", "reverse"), ("shuffle", "sort"))):
            source = ArraySource(step, inner=source)
        return source

    arrays = (Array("ai", INT, rng.randint(1, 9), wrapped(ArraySource("draw", draw="randi",
                                                                        args=(rng.randint(-5, 0), rng.randint(0, 30))))),
              Array("af", FIXED, rng.randint(1, 40), wrapped(rng.choice((
                  ArraySource("draw", draw="normrnd", args=(rng.randint(0, 8) * scale, rng.randint(0, 3) * scale)),
                  ArraySource("draw", draw="exprnd", args=(rng.randint(0, 4) * scale,)))))),
              Array("ac", COLOR, 4, ArraySource("shuffle", inner=ArraySource("list", values=(0, 1, 2, 2)))))
    types = {a.type: a for a in arrays}
    int_vars = [v.name for v in model.variables if v.type == INT]

    def index(array: Array):
        if int_vars and rng.random() < 0.4:
            folded = Call("abs", (Binary("mod", VarRef(rng.choice(int_vars), type=INT),
                                         Literal(array.length, type=INT), type=INT),), type=INT)
            return Binary("+", folded, Literal(1, type=INT), type=INT)
        return Literal(rng.randint(1, array.length + (rng.random() < 0.3)), type=INT)

    def expr(e):
        if isinstance(e, Literal) and e.type in types and rng.random() < 0.35:
            array = types[e.type]
            return Element(array.name, index(array), type=array.type)
        if isinstance(e, Unary):
            return replace(e, operand=expr(e.operand))
        if isinstance(e, Binary):
            return replace(e, left=expr(e.left), right=expr(e.right))
        if isinstance(e, Call) and e.func not in ("clamp",):
            return replace(e, args=tuple(expr(a) for a in e.args))
        if isinstance(e, Conditional):
            return replace(e, condition=expr(e.condition), then=expr(e.then), otherwise=expr(e.otherwise))
        return e

    def stmts(body):
        out = []
        for s in body:
            if isinstance(s, If):
                s = replace(s, condition=expr(s.condition), then=stmts(s.then), otherwise=stmts(s.otherwise))
            elif hasattr(s, "value"):
                s = replace(s, value=expr(s.value))
            out.append(s)
        return tuple(out)

    logic = tuple(replace(lg, guard=expr(lg.guard) if lg.guard is not None else None,
                          firing_time=expr(lg.firing_time) if lg.firing_time is not None else None,
                          selects=tuple(replace(s, where=expr(s.where) if s.where is not None else None)
                                        for s in lg.selects),
                          on_start=stmts(lg.on_start), on_complete=stmts(lg.on_complete)) for lg in model.logic)
    return replace(model, arrays=arrays, logic=logic)


def seeded_python_trace(module, until: int, seed: int) -> str:
    """The trace of a generated Python module's controller whose draws (and arrays) are keyed by `seed`."""
    lines: list[str] = []
    c = module.CONTROLLER(seed=seed)
    c.trace = lines.append
    c.run_until_ticks(until)
    c.finish_ticks(until)
    return "".join(line + "\n" for line in lines)


def seeded_driver(bases: list[str], seeded: set[str]) -> str:
    """`prog K SEED UNTIL`: controller K of `bases`, its draws keyed by SEED (those in `seeded`: the
    others draw nothing and have no seed)."""
    lines = ["#include <stdio.h>", "#include <stdlib.h>"]
    for base in bases:
        lines += [f"#define {base.upper()}_IMPLEMENTATION", f'#include "{base}.h"']
    lines += ["static void out(void *ctx, const char *text, uint32_t length) { (void)ctx; fwrite(text, 1, length, stdout); }",
              "int main(int argc, char **argv) {", "    uint64_t seed; int64_t until;", "    if (argc != 4) return 2;",
              "    seed = (uint64_t)strtoull(argv[2], NULL, 10);", "    until = (int64_t)atoll(argv[3]);",
              "    switch (atoi(argv[1])) {"]
    for k, base in enumerate(bases):
        init = f"{base}_init_seeded(&s, seed);" if base in seeded else f"(void)seed; {base}_init(&s);"
        lines += [f"    case {k}: {{", f"        static {base}_state s;", f"        {init}",
                  f"        {base}_set_trace(&s, out, NULL);", f"        (void){base}_run_until(&s, until);",
                  f"        {base}_finish(&s, until);", "        break;", "    }"]
    lines += ["    default: return 2;", "    }", "    return 0;", "}"]
    return "\n".join(lines) + "\n"
