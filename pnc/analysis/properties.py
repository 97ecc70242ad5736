"""Checking properties (pnc.model.properties) on a flat net.

Three methods, cheapest first; each answer says which one gave it:
1. **structural** (`structural`): per-place upper bounds that hold in every
   run (P-invariants, the inhibitor rule) bound every linear atom, so some
   formulas are decided without exploring: `AG φ` when φ holds on the whole
   box of possible markings, `EF φ` when it holds nowhere, `bound(P)` when
   the marking m0 already reaches the box's bound.
2. **explicit** (`PropertyObserver`): on the fly, during the breadth-first
   exploration (pnc.analysis.reachability.explore's observer): `EF φ` is true
   at the first marking satisfying φ, `AG φ` false at the first violating
   it, with the shortest firing sequence as witness; a `bound` is the
   largest value seen, decided early when it meets the structural bound.
   The search stops once every property is decided.  When it explores every
   reachable marking, the rest follow (EF false, AG true, the maximum);
   when it stops early (--max-states, memory, an unbounded net) they are
   unknown, never guessed.  On an unbounded net a `bound` whose places the
   witnessed pumping loop raises is "omega".
3. **symbolic** (`symbolic_answers`): what the explicit graph cannot hold,
   one reachable set of the decision-diagram engine answers for all the
   open properties at once; `answer_properties` (--properties-only) runs
   the engines in the order of `--engine auto`.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from pnc.analysis.formulas import AllOf, AnyOf, Atom, Batch, compile_formula, compile_value, negate
from pnc.model.net import Net
from pnc.model.properties import Property, PropertyKind

UNKNOWN = None


@dataclass(frozen=True)
class PropertyResult:
    """One property's answer.  `value`: True / False (AG, EF), an int or
    "omega" (bound), None when unknown (`reason` says why)."""

    id: str
    kind: PropertyKind
    value: bool | int | str | None
    method: str | None = None        # "structural" | "explicit" | ...
    witness: tuple[str, ...] | None = None  # EF true / AG false: a firing sequence from m0; bound: to the maximum
    loop: tuple[str, ...] | None = None     # bound "omega": repeat this after the witness
    reason: str | None = None
    formula: str = ""
    description: str = ""
    span: str = ""
    timed: dict | None = None        # the answer for every timed run (`timed_answer`), when asked
    reduction: str | None = None     # the structural reductions of the net `method` ran on (pnc.analysis.reduce)

    def to_json(self) -> dict:
        data = {"id": self.id, "value": self.value, "kind": str(self.kind), "formula": self.formula,
                "method": self.method, "witness": None if self.witness is None else list(self.witness),
                "semantics": "untimed (atomic firing)", "timed": self.timed}
        if self.loop is not None:
            data["loop"] = list(self.loop)
        if self.reduction is not None:
            data["reduction"] = self.reduction
        if self.reason is not None:
            data["reason"] = self.reason
        if self.description:
            data["description"] = self.description
        if self.span:
            data["span"] = self.span
        return data


class Announcer:
    """Tells `listener(PropertyResult)` each property's answer once, the moment
    it is decided (a search that is killed later keeps what it announced).
    An answer found during a search comes without its witness (the final
    report has it); unknowns are not announced."""

    def __init__(self, listener=None):
        self.listener, self.told = listener, set()

    def __call__(self, result: PropertyResult) -> None:
        if self.listener is None or result.value is None or result.id in self.told:
            return
        self.told.add(result.id)
        self.listener(result)

    def all(self, results) -> list:
        for result in results:
            self(result)
        return results


def _announcer(on_answer) -> Announcer:
    return on_answer if isinstance(on_answer, Announcer) else Announcer(on_answer)


# --------------------------------------------------------------------------
# 1. structural: interval bounds of linear atoms


def _atom_range(atom: Atom, bounds, lows=None) -> tuple[float, float]:
    """The least and the largest value of the atom's sum with every M[p] in
    lows[p] .. bounds[p] (lows None: 0; a bound None: unbounded)."""
    low = high = 0.0
    for p, c in zip(atom.places, atom.coefficients):
        top = np.inf if bounds[p] is None else bounds[p]
        bottom = 0 if lows is None else lows[p]
        if c > 0:
            low, high = low + c * bottom, high + c * top
        else:
            low, high = low + c * top, high + c * bottom
    return low, high


def _narrowed(conjunct: list[Atom], bounds):
    """The box 0 .. bounds narrowed by the conjunct's atoms on one place each
    (`c * M[p] <= k`): (lows, highs), or None when some place is left no
    value."""
    lows, highs = [0] * len(bounds), list(bounds)
    for atom in conjunct:
        if len(atom.places) != 1:
            continue
        (p,), (c,) = atom.places, atom.coefficients
        if c > 0:
            highs[p] = atom.bound // c if highs[p] is None else min(highs[p], atom.bound // c)
        else:
            lows[p] = max(lows[p], -(-atom.bound // c))
        if highs[p] is not None and lows[p] > highs[p]:
            return None
    return lows, highs


def _three_valued(node, bounds):
    """True / False when the node has that value on every marking within
    `bounds` (0 <= M[p] <= bounds[p], None = unbounded), else None."""
    if isinstance(node, bool):
        return node
    if isinstance(node, Atom):
        low, high = _atom_range(node, bounds)
        return True if high <= node.bound else False if low > node.bound else None
    values = [_three_valued(part, bounds) for part in node.parts]
    decided, unit = (False, True) if isinstance(node, AllOf) else (True, False)
    if decided in values:
        return decided
    return unit if all(v is unit for v in values) else None


def structural(prop: Property, compiled, net: Net, bounds: list[int | None],
               invariants=(), equation=None) -> PropertyResult | None:
    """The answer from the per-place bounds and the P-invariants alone, or
    with `equation` (a pnc.analysis.stateequation.StateEquation of `net`)
    the state equation too, or None (`compiled`: the property's
    CompiledFormula or CompiledValue)."""
    if not prop.kind.asks_formula:
        top, method = _top(compiled, bounds, equation)
        if top is not None and top == int(net.m0[list(compiled.places)].sum()):
            return _answer(prop, top, method, witness=())
        return None
    if equation is not None and _asks_for_a_deadlock(prop) and equation.deadlock_free(bounds):
        return _answer(prop, prop.kind.value(False), equation.METHOD)  # no solution of the equation is dead
    node = compiled.nnf()
    unreached = prop.kind.value(False)  # the answer when no marking is a target (AG: no marking violates φ)
    if _three_valued(node, bounds) is unreached:  # φ is that everywhere: AG φ true, EF φ false
        return _answer(prop, unreached, "structural")
    conjuncts = _dnf(prop.kind.target(node, negate))
    if conjuncts is None:
        return None
    m0 = [int(v) for v in net.m0]
    open_ = [c for c in conjuncts if not _refuted(c, bounds, invariants, m0)]
    if not open_:
        return _answer(prop, unreached, "structural")
    if equation is not None and all(equation.infeasible(c) for c in open_):
        return _answer(prop, unreached, equation.METHOD)
    return None


def by_siphons(net: Net, properties: list[Property], results: list[PropertyResult]) -> list[PropertyResult]:
    """The open deadlock questions (EF deadlock, AG not deadlock) of `results`
    decided by siphons and traps (pnc.analysis.siphons: every set of places
    that could be the empty ones of a dead marking holds a trap marked at
    m0), where the argument proves that no reachable marking is dead.  Asked
    after a search has had its probe: most nets' deadlocks are found sooner
    by it, and the argument's cuts cost up to siphons.SECONDS_PER_NET."""
    asked = [i for i, (p, r) in enumerate(zip(properties, results)) if r.value is None and _asks_for_a_deadlock(p)]
    if not asked:
        return results
    from pnc.analysis import siphons

    if not siphons.deadlock_free(net):
        return results
    answers = list(results)
    for i in asked:
        answers[i] = _answer(properties[i], properties[i].kind.value(False), siphons.METHOD)
    return answers


def _asks_for_a_deadlock(prop: Property) -> bool:
    """EF deadlock, or AG not deadlock (the state equation's deadlock programme decides both)."""
    from pnc.model.properties import Deadlock, Not, Reachability

    def negated(formula):
        return formula.operand if isinstance(formula, Not) else Not(formula)

    return isinstance(prop.kind, Reachability) and isinstance(prop.kind.target(prop.formula, negated), Deadlock)


def _top(compiled, bounds, equation) -> tuple[int | None, str]:
    """The least upper bound of a CompiledValue known without a search, and
    the method that gave it ("structural" when the per-place bounds do as well)."""
    top = upper_bound(compiled, bounds)
    if equation is None:
        return top, "structural"
    solved = equation.maximum(compiled.places)
    if solved is not None and (top is None or solved < top):
        return solved, equation.METHOD
    return top, "structural"


MAX_CONJUNCTS = 64


def _dnf(node) -> list[list[Atom]] | None:
    """The normal form as a disjunction of conjunctions of atoms (None: more
    than MAX_CONJUNCTS of them, or true somewhere)."""
    if node is False:
        return []
    if node is True:
        return None
    if isinstance(node, Atom):
        return [[node]]
    parts = [_dnf(part) for part in node.parts]
    if any(p is None for p in parts):
        return None
    if isinstance(node, AnyOf):
        found = [c for p in parts for c in p]
        return found if len(found) <= MAX_CONJUNCTS else None
    product: list[list[Atom]] = [[]]
    for p in parts:
        product = [a + b for a in product for b in p]
        if len(product) > MAX_CONJUNCTS:
            return None
    return product


def _refuted(conjunct: list[Atom], bounds, invariants, m0: list[int]) -> bool:
    """No marking satisfies every atom: the atoms on one place each leave no
    value in common (`M[p] >= 1` and `not fireable(t)` with p t's only input
    place), one atom is out of the places' bounds so narrowed, or some
    P-invariant y (y . M <= y . m0 in every run, timed ones too: tokens in
    flight only lower it) cannot reach the weight the atoms' lower bounds
    put on it (`sum(a_p * M[p]) >= k` over disjoint places)."""
    box = _narrowed(conjunct, bounds)
    if box is None:
        return True
    low_of, bounds = box
    if any(_atom_range(atom, bounds, low_of)[0] > atom.bound for atom in conjunct):
        return True
    floors = [(atom.places, [-c for c in atom.coefficients], -atom.bound) for atom in conjunct
              if all(c < 0 for c in atom.coefficients) and atom.bound < 0]
    for y in invariants:
        used: set[int] = set()
        weight = Fraction(0)
        for places, weights, k in floors:
            if used & set(places):
                continue
            used |= set(places)
            weight += k * min(Fraction(y[p], a) for p, a in zip(places, weights))
        if weight > sum(c * m for c, m in zip(y, m0)):
            return True
    return False


def upper_bound(value, bounds: list[int | None]) -> int | None:
    """The largest `value` (a CompiledValue) the per-place bounds allow, or None."""
    return None if any(bounds[p] is None for p in value.places) else sum(bounds[p] for p in value.places)


def _answer(prop: Property, value, method: str, witness=None, loop=None, reason=None) -> PropertyResult:
    return PropertyResult(prop.name, prop.kind, value, method, witness, loop, reason, prop.text(),
                          prop.description, str(prop.span) if prop.span.line else "")


# --------------------------------------------------------------------------
# 2. explicit: on the fly, during the exploration


class PropertyObserver:
    """An observer for `explore`: evaluates every open property on each chunk
    of expanded states.  `stop_when_decided=False` lets the exploration go on
    (`pnc analyse` explores everything anyway, for its other verdicts).
    `state_equation`: True to try it on every property before the search,
    "bounds" on the bounds only (one cheap programme each, which lets the
    search stop where it meets them), False on none."""

    def __init__(self, net: Net, properties: list[Property], bounds: list[int | None],
                 stop_when_decided: bool = True, invariants=(), state_equation: bool = False,
                 on_answer=None):
        self.net, self.properties, self.stop_when_decided = net, properties, stop_when_decided
        self.announce = _announcer(on_answer)
        self.decided: dict[str, PropertyResult] = {}
        self.found: dict[str, int] = {}          # property -> state id (EF true / AG false)
        self.best: dict[str, tuple[int, int]] = {}  # bound -> (value, state id)
        self.top_method: dict[str, str] = {}     # bound -> the method of its upper bound
        self.open = []
        equation = None
        if state_equation and properties:
            from pnc.analysis import stateequation

            equation = stateequation.of(net) if stateequation.refusal(net) is None else None
        for prop in properties:
            compiled = compile_formula(prop.formula, net) if prop.kind.asks_formula else compile_value(prop.places, net)
            solving = equation if state_equation is True or not prop.kind.asks_formula else None
            answer = structural(prop, compiled, net, bounds, invariants, solving)
            if answer is not None:
                self.decided[prop.name] = answer
                self.announce(answer)
                continue
            top = None
            if not prop.kind.asks_formula:
                top, self.top_method[prop.name] = _top(compiled, bounds, equation)
            self.open.append((prop, compiled, top))

    @property
    def watching(self) -> bool:
        """Whether a property is left to decide (the explorer skips the batches otherwise)."""
        return bool(self.open)

    @property
    def reads_fireable(self) -> bool:
        """Whether an open property reads which transitions are fireable (else the explorer need
        not find a batch's fireable pairs for it: a bound, a formula over token counts)."""
        return any(prop.kind.asks_formula and compiled.transitions for prop, compiled, _ in self.open)

    def __call__(self, first: int, marking_t: np.ndarray, fireable) -> bool:
        still_open = []
        batch = Batch(self.net, marking_t, fireable)
        for prop, compiled, top in self.open:
            if not prop.kind.asks_formula:
                values = compiled.value(marking_t)
                row = int(values.argmax())
                if prop.name not in self.best or values[row] > self.best[prop.name][0]:
                    self.best[prop.name] = (int(values[row]), first + row)
                if top is not None and self.best[prop.name][0] >= top:
                    self.found[prop.name] = self.best[prop.name][1]
                    by_equation = self.top_method.get(prop.name) == "state equation"
                    self.announce(_answer(prop, self.best[prop.name][0],
                                          "explicit, state equation" if by_equation else "explicit"))
                    continue
            else:
                holds = compiled.holds(marking_t, batch=batch)
                hits = prop.kind.target(holds, np.logical_not)
                if hits.any():
                    self.found[prop.name] = first + int(hits.argmax())
                    self.announce(_answer(prop, prop.kind.value(True), "explicit"))
                    continue
            still_open.append((prop, compiled, top))
        self.open = still_open
        return self.stop_when_decided and not still_open

    def results(self, space, not_explored: str = "") -> list[PropertyResult]:
        """The answers once the exploration `space` (a StateSpace) ended;
        `space` None: nothing was explored, for the reason `not_explored`."""
        return [self._result(prop, space, not_explored) for prop in self.properties]

    def _result(self, prop: Property, space, not_explored: str = "") -> PropertyResult:
        if prop.name in self.decided:
            return self.decided[prop.name]
        if space is None:
            return _answer(prop, UNKNOWN, None, reason=not_explored)
        trace = self._trace(space, self.found.get(prop.name))
        if not prop.kind.asks_formula:
            return self._bound_result(prop, space, trace)
        if prop.name in self.found:
            return _answer(prop, prop.kind.value(True), "explicit", witness=trace)
        if space.complete:
            return _answer(prop, prop.kind.value(False), "explicit")
        return _answer(prop, UNKNOWN, None, reason=_why_unknown(space))

    def _bound_result(self, prop: Property, space, trace) -> PropertyResult:
        if prop.name in self.found or space.complete:
            value, state = self.best[prop.name]
            method = "explicit"
            if not space.complete and self.top_method.get(prop.name) == "state equation":
                method = "explicit, state equation"  # the search met the bound the equation proves
            return _answer(prop, value, method, witness=trace or self._trace(space, state))
        if space.stop_reason == "unbounded" and space.covering is not None:
            ancestor, state = space.covering
            pumped = space.marking(state) > space.marking(ancestor)
            if pumped[list(compile_value(prop.places, self.net).places)].any():
                names = self.net.transitions
                return _answer(prop, "omega", "explicit",
                               witness=tuple(names[t] for t in space.path(ancestor)),
                               loop=tuple(names[t] for t in space.path_between(ancestor, state)))
        return _answer(prop, UNKNOWN, None, reason=_why_unknown(space))

    def _trace(self, space, state: int | None):
        if state is None:
            return None
        return tuple(self.net.transitions[t] for t in space.path(int(state)))


def timed_answer(over: PropertyResult, source: str) -> dict:
    """What an answer on an over-approximation of the timed runs (`source`:
    the split net, or the atomic graph where it covers them) says about
    every timed run: AG true, EF false and bounds carry over (a bound as an
    upper bound); AG false and EF true are only possible, with the witness."""
    if over.value is None:
        return {"value": None, "source": source, "reason": over.reason}
    if not over.kind.asks_formula:
        return {"value": over.value, "source": source, "exact": False,
                "note": "an upper bound: no timed run exceeds it"}
    if over.value == over.kind.value(False):
        return {"value": over.value, "source": source}
    return {"value": None, "source": source, "possible_witness": list(over.witness or ()),
            "reason": over.kind.possibly + ": the witness may need firing times the model does not have"}


def _why_unknown(space) -> str:
    return {"max-states": f"the exploration stopped at --max-states ({space.n_states:,} states)",
            "memory": "the exploration stopped at --max-memory",
            "unbounded": "the net is unbounded: the explicit search cannot finish"}.get(
        space.stop_reason, f"the exploration stopped ({space.stop_reason})")


def check_properties(net: Net, properties: list[Property], *, bounds: list[int | None] | None = None,
                     max_states: int = 5_000_000, max_memory_mib: int = 4096,
                     progress=False) -> list[PropertyResult]:
    """Every property of `properties` on `net`: structural first, then one
    on-the-fly exploration that stops as soon as all are decided."""
    from pnc.analysis.invariants import p_invariants, structural_bounds
    from pnc.analysis.reachability import explore

    invariants = p_invariants(net)
    if bounds is None:
        bounds, _ = structural_bounds(net, invariants)
    observer = PropertyObserver(net, properties, bounds, invariants=invariants.vectors)
    if not observer.open:
        return observer.results(None)
    seed = np.array([b if b is not None else 1 for b in bounds], np.int64)
    space = explore(net, max_states=max_states, max_memory_mib=max_memory_mib, record_graph=False,
                    bounds=seed, progress=progress, observer=observer)
    return observer.results(space)


# --------------------------------------------------------------------------
# 3. after an engine's exploration (pnc.analysis.engines)


def observe_space(observer: PropertyObserver, net: Net, space) -> None:
    """Feed the states an explicit exploration stored to `observer`, in BFS
    order and in chunks, as the explorer would have (ids, so witnesses are
    the space's shortest paths)."""
    from pnc.analysis.reachability import EnablingRule
    from pnc.model.net import priority_filter

    rule = EnablingRule.of(net)
    step = max(1024, (1 << 21) // max(1, len(net.places), len(net.transitions)))
    for first in range(0, space.n_states, step):
        marking_t = space.layout.unpack_t(space.keys[first:first + step], np.int64)
        fireable = priority_filter(net, np.ascontiguousarray(rule.enabled_t(marking_t).T))
        if observer(first, marking_t, fireable) or not observer.open:
            return


def check_after(net: Net, properties: list[Property], bounds, invariants, found, budget, engine: str = "auto",
                progress=None, on_answer=None) -> list[PropertyResult]:
    """Every property of a scope that `found` (an engines.Exploration of
    `net`) explored: structural answers first, then the explicit states it
    stored, then, for what is still open, the engine that answered when it
    was not the explicit one (the symbolic engine decides EF/AG and bounds
    where the explicit graph does not fit)."""
    complete = found is not None and found.complete
    announce = _announcer(on_answer)
    observer = PropertyObserver(net, properties, bounds, stop_when_decided=False, invariants=invariants,
                                state_equation=not complete, on_answer=announce)
    space = getattr(found, "space", None)
    if observer.open and space is not None:
        observe_space(observer, net, space)
    why = f"the {found.engine} engine stopped ({found.stop_reason})" if found is not None else "not explored"
    results = observer.results(space, why)
    if not complete:
        results = by_siphons(net, properties, results)
    results = announce.all(results)
    if found is None or found.engine not in ("symbolic", "por"):
        return results  # the explicit engine stored what it saw; `auto` already tried the others
    if found.engine == "symbolic":
        return announce.all(symbolic_answers(net, properties, results, budget, progress))
    return [announce(answer) or answer for answer in
            (engine_answer(prop, net, budget, found.engine, progress) if result.value is None else result
             for prop, result in zip(properties, results))]


def answer_properties(net: Net, properties: list[Property], bounds, invariants, budget, engine: str = "auto",
                      progress=None, on_answer=None) -> tuple[list[PropertyResult], object]:
    """--properties-only: every property, each engine only for what the ones
    before it left open, in the order of `--engine auto` (engines/__init__):
    structural; the explicit search on a probe of AUTO_PROBE_STATES, stopped
    once all are decided; the symbolic engine, one reachable set for all of
    them (at most AUTO_SYMBOLIC_WORK unless the budget sets its work); the
    explicit search with the whole budget; partial-order reduction per
    EF/AG property.  `engine` other than auto: that one alone.  Returns the
    answers and the last explicit StateSpace (None if none ran)."""
    from dataclasses import replace

    from pnc.analysis import engines, levels
    from pnc.analysis.reachability import INTERPRETED, explore

    seed = np.array([b if b is not None else 1 for b in bounds], np.int64)
    engine = engines.check_engine(engine, net)  # "auto" keeps to the engines that take the net's arcs
    announce = _announcer(on_answer)

    def explicit(limit: int, asked: list[Property], state_equation: bool | str = engine == "auto",
                 first: bool = False):
        observer = PropertyObserver(net, asked, bounds, invariants=invariants, state_equation=state_equation,
                                    on_answer=announce)
        search = levels.first_round if first else explore
        space = search(net, bounds=seed, record_graph=False, observer=observer if observer.open else lambda *_: True,
                       max_states=limit, max_memory_mib=budget.max_memory_mib, progress=progress,
                       bounded=np.array([b is not None for b in bounds], bool))
        return announce.all(observer.results(space)), space

    def merged(results, asked, limit):
        again, space = explicit(limit, asked)
        answered = {r.id: r for r in again}
        return [answered.get(r.id, r) for r in results], space

    probe = budget.max_states if engine == "explicit" else min(budget.max_states, engines.AUTO_PROBE_STATES)
    space = None
    if engine in ("auto", "explicit"):
        # a glance first (the search without numba, pnc.analysis.levels, up to its budget; the state
        # equation on the bounds only), then the state equation for what is still open, before the probe
        results, space = explicit(probe, properties, state_equation="bounds" if engine == "auto" else False,
                                  first=True)
        glanced = space.stop_reason == INTERPRETED
        if engine == "auto" and _is_open(results) and glanced:
            results = _before_the_compiled_kernels(net, properties, results, (bounds, invariants), budget,
                                                   progress, announce)
        if _is_open(results) and glanced:
            results, space = merged(results, [p for p, r in zip(properties, results) if r.value is None], probe)
    else:
        results = PropertyObserver(net, properties, bounds, invariants=invariants).results(None, "not explored")
    if engine == "auto" and _is_open(results):
        results = announce.all(by_siphons(net, properties, results))
    if engine in ("auto", "symbolic") and _is_open(results):
        symbolic = budget if engine == "symbolic" else replace(budget, work=engines.symbolic_work(budget, None))
        results = announce.all(symbolic_answers(net, properties, results, symbolic, progress))
    if engine == "auto" and _is_open(results) and budget.max_states > probe:
        results, space = merged(results, [p for p, r in zip(properties, results) if r.value is None],
                                budget.max_states)
    if engine in ("auto", "por") and _is_open(results):
        results = [announce(r) or r for r in
                   (engine_answer(p, net, budget, "por", progress) if r.value is None and engines.answers("por", p.kind)
                    else r
                    for p, r in zip(properties, results))]
    return results, space


def _before_the_compiled_kernels(net: Net, properties, results, structure, budget, progress, announce):
    """Where the explicit probe would load its compiled kernels (the glance saw the interpreted kernels'
    share): the state equation, then the symbolic engine for AUTO_EARLY_SYMBOLIC_WORK
    (pnc.analysis.engines: loading numba costs more), on what is still open."""
    from dataclasses import replace

    from pnc.analysis import engines

    bounds, invariants = structure
    asked = [i for i, r in enumerate(results) if r.value is None]
    solved = PropertyObserver(net, [properties[i] for i in asked], bounds, invariants=invariants,
                              state_equation=True, on_answer=announce).results(None, "not explored")
    results = list(results)
    for i, answer in zip(asked, solved):
        results[i] = answer if answer.value is not None else results[i]
    if not _is_open(results):
        return results
    early = replace(budget, work=engines.symbolic_work(budget, engines.AUTO_EARLY_SYMBOLIC_WORK))
    answered = announce.all(symbolic_answers(net, properties, results, early, progress))
    return [new if new.value is not None else old for old, new in zip(results, answered)]


def _is_open(results) -> bool:
    return any(r.value is None for r in results)


def symbolic_answers(net: Net, properties: list[Property], results: list[PropertyResult], budget,
                     progress=None) -> list[PropertyResult]:
    """The properties `results` leaves open, decided by the symbolic engine
    over one reachable set (engines.answer_all); what it cannot decide stays
    open, with its reason."""
    from pnc.analysis import engines
    from pnc.analysis.formulas import Predicate
    from pnc.errors import PncError

    open_ = [i for i, r in enumerate(results) if r.value is None]
    searched = [i for i in open_ if properties[i].kind.question == "reachability"]
    bounded = [i for i in open_ if properties[i].kind.question == "bound"]
    if not searched and not bounded:
        return results
    try:
        predicates = []
        for i in searched:
            predicate = Predicate(properties[i].formula, net)
            predicates.append(properties[i].kind.target(predicate, Predicate.negated))
        weights = [{p: 1 for p in dict.fromkeys(properties[i].places)} for i in bounded]
        found, maxima = engines.answer_all(net, predicates, weights, budget, progress=progress)
    except PncError as problem:  # e.g. the priority filter, which the symbolic engine does not encode
        reason = problem.diagnostics[0].message
        return [replace_reason(r, reason) if r.value is None else r for r in results]
    answers = list(results)
    for i, one in zip(searched, found):
        prop = properties[i]
        if one.found is None:
            answers[i] = replace_reason(results[i], f"the symbolic engine stopped ({one.stop_reason})")
            continue
        value = prop.kind.value(one.found)
        witness = tuple(one.witness.trace) if one.found and one.witness is not None else None
        answers[i] = _answer(prop, value, "symbolic", witness=witness)
    for i, bound in zip(bounded, maxima):
        answers[i] = _answer(properties[i], bound.value, "symbolic") if bound.value is not None else \
            replace_reason(results[i], "the symbolic engine stopped")
    return answers


def replace_reason(result: PropertyResult, reason: str) -> PropertyResult:
    from dataclasses import replace

    return replace(result, reason=reason)


def engine_answer(prop: Property, net: Net, budget, engine: str, progress=None) -> PropertyResult:
    """One property from pnc.analysis.engines' search / upper_bound."""
    from pnc.analysis import engines
    from pnc.analysis.formulas import Predicate
    from pnc.errors import PncError

    refused = engines.refusal(engine, prop.kind)
    if refused:
        return _answer(prop, UNKNOWN, None, reason=refused)
    try:
        if prop.kind.question == "bound":
            bound = engines.upper_bound(net, {p: 1 for p in dict.fromkeys(prop.places)}, budget, engine)
            witness = None if bound.witness is None else tuple(bound.witness.trace)
            return _answer(prop, bound.value, bound.engine if bound.value is not None else None, witness=witness,
                           reason=None if bound.value is not None else f"the {bound.engine} engine stopped")
        asked = prop.kind.target(Predicate(prop.formula, net), Predicate.negated)
        found = engines.search(net, asked, budget, engine, progress=progress)
    except PncError as problem:  # e.g. an engine that cannot encode this net
        return _answer(prop, UNKNOWN, None, reason=problem.diagnostics[0].message)
    if found.found is None:
        return _answer(prop, UNKNOWN, None, reason=f"the {found.engine} engine stopped ({found.stop_reason})")
    value = prop.kind.value(found.found)
    witness = tuple(found.witness.trace) if found.found and found.witness is not None else None
    method = found.engine + (f", {found.reduction}" if found.reduction else "")
    return _answer(prop, value, method, witness=witness)
