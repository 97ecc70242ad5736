"""`pnc analyse`: verify each module (closed by its ports) and the composed model.

The pipeline for one scope (a closed net):

    close the ports -> flat net (pnc.model.net.net_of) -> P/T-invariants (structural,
    cheap, also bound the places) -> explore the reachability graph (the
    invariant bounds only size the packed fields) -> if the exploration finds
    a marking strictly covering an ancestor: Karp–Miller for the ω bounds ->
    deadlocks with their shortest traces, dead transitions, terminal SCCs for
    liveness / reversibility / home markings -> a `ScopeResult`.

Every verdict is True, False or None (unknown: exploration incomplete, too
many components, ...); nothing is cut off silently.  The closure of ports and
what the skeleton's verdicts mean for a model with run-time logic are
documented in docs/analysis.md.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np

from pnc.version import __version__
from pnc.analysis.coverability import ARC_KINDS as COVERABILITY_ARC_KINDS
from pnc.analysis.coverability import karp_miller
from pnc.errors import did_you_mean, error
from pnc.analysis.invariants import conservativeness, p_invariants, structural_bounds, t_invariants
from pnc.model import Arc, Model, Module, Transition
from pnc.model.properties import Truth
from pnc.model.arcs import ArcKind, unsupported_kinds
from pnc.model.interface import flows, input_places
from pnc.model.net import Net, net_of
from pnc.analysis import composition, engines, reduce, simplify
from pnc.analysis.progress import progress_for
from pnc.analysis.properties import Announcer, PropertyObserver, answer_properties, check_after, timed_answer
from pnc.analysis.reachability import StateSpace, explore
from pnc.analysis.results import Deadlock, Report, ScopeResult
from pnc.analysis.timed import check_timed, required_split, split_net, timed_split
from pnc.analysis.witnesses import earliest_covering, shorten_loop, shortest_loop

DEFAULT_MAX_STATES = 5_000_000


# --------------------------------------------------------------------------
# Closing a scope: environment transitions for the open ports


def _fresh(name: str, taken: set[str]) -> str:
    while name in taken:
        name += "'"
    taken.add(name)
    return name


def _with_environment(model: Model, name: str, places, transitions, arcs, feed, drain,
                      modules) -> tuple[Model, tuple[str, ...], tuple[str, ...]]:
    """A model of `places`/`transitions`/`arcs` plus a feeder for each place
    in `feed` (adds one token while the place is empty: inhibitor of weight 1)
    and a drain for each place in `drain` (takes one token)."""
    taken = {p.name for p in places} | {t.name for t in transitions}
    env_t, env_arcs, notes = [], [], []
    for place in feed:
        t = _fresh(f"env>{place}", taken)
        capacity = model.place(place).capacity
        need = capacity or max([a.weight for a in arcs if a.source == place and a.kind is ArcKind.NORMAL],
                               default=1)
        env_t.append(Transition(t, model.place(place).span, module="<environment>"))
        env_arcs += [Arc(place, t, need, kind=ArcKind.INHIBITOR), Arc(t, place, 1)]
        if capacity:
            notes.append(f"{place}: fed by {t} (pushes one token at a time while the queue has room: "
                         f"fewer than its capacity {capacity})")
        else:
            notes.append(f"{place}: fed by {t} (one token whenever it holds fewer than {need})"
                         if need > 1 else f"{place}: fed by {t} (one token whenever it is empty)")
    for place in drain:
        t = _fresh(f"{place}>env", taken)
        env_t.append(Transition(t, model.place(place).span, module="<environment>"))
        env_arcs.append(Arc(place, t, 1))
        notes.append(f"{place}: drained by {t} (takes one token at a time)")
    names = {p.name for p in places}
    t_names = {t.name for t in transitions}
    dynamics = replace(model.dynamics,
                       m0=tuple((p, m) for p, m in model.dynamics.m0 if p in names),
                       firing_times=tuple(x for x in model.dynamics.firing_times if x[0] in t_names),
                       priorities=tuple(x for x in model.dynamics.priorities if x[0] in t_names))
    closed = replace(model, name=name, modules=modules, places=tuple(places),
                     transitions=tuple(transitions) + tuple(env_t), arcs=tuple(arcs) + tuple(env_arcs),
                     logic=tuple(lg for lg in model.logic if lg.transition in t_names), dynamics=dynamics)
    return closed, tuple(t.name for t in env_t), tuple(notes)


def close_module(model: Model, module: Module):
    """The module alone: its own places (and any its arcs touch), transitions
    and arcs; `in` ports and places it consumes that another module produces
    are fed; `out` ports and places it produces that another module consumes
    are drained."""
    own = {t.name for t in module.transitions}
    # an arc declared here on another module's transition belongs to that one
    arcs = [a for a in module.arcs if a.source in own or a.target in own]
    names = {p.name for p in module.places} | {a.source for a in arcs} | {a.target for a in arcs}
    names -= own
    places = [p for p in model.places if p.name in names]
    consumed, produced = flows(arcs, names)
    others = [a for a in model.arcs if a.source not in own and a.target not in own]
    other_consumed, other_produced = flows(others, names)
    direction = {port.place: port.direction for port in module.ports}
    feed = [p.name for p in places if p.name not in produced and (
        direction.get(p.name) == "in" or (p.name in consumed and p.name in other_produced))]
    drain = [p.name for p in places if p.name not in consumed and (
        direction.get(p.name) == "out" or (p.name in produced and p.name in other_consumed))]
    return _with_environment(model, module.name, places, module.transitions, arcs, feed, drain, (module,))


def written_elsewhere(model: Model, module: Module) -> dict[str, list[str]]:
    """The places of `module` alone that other modules' transitions change
    and that its closure neither feeds nor drains (place -> those modules):
    analysed alone, such a place only changes when the module changes it, so
    a verdict of the module alone need not hold in the composed model (a
    place read only through an inhibitor arc stays empty, say)."""
    if not module.transitions:  # places only: the modules around it are judged
        return {}
    closed, environment, _ = close_module(model, module)
    own = {t.name for t in module.transitions}
    fed_or_drained = {a.source for a in closed.arcs if a.target in environment} | \
        {a.target for a in closed.arcs if a.source in environment}
    scope = {p.name for p in closed.places} - fed_or_drained
    owner = {t.name: t.module for t in model.transitions}
    writers: dict[str, set[str]] = {}
    for arc in model.arcs:
        if arc.kind in (ArcKind.INHIBITOR, ArcKind.READ):  # these test a place, they do not write it
            continue
        place, transition = (arc.source, arc.target) if arc.source in scope else (arc.target, arc.source)
        if place in scope and transition in owner and transition not in own:
            writers.setdefault(place, set()).add(owner[transition] or model.name)
    return {p: sorted(writers[p]) for p in sorted(writers, key=[q.name for q in closed.places].index)}


def close_model(model: Model):
    """The composed model: `in` ports that no transition produces are fed,
    `out` ports that no transition consumes are drained."""
    names = {p.name for p in model.places}
    consumed, produced = flows(model.arcs, names)
    ports = [port for module in model.modules for port in module.ports] + list(model.ports)
    feed = sorted({p.place for p in ports if p.direction == "in" and p.place not in produced})
    drain = sorted({p.place for p in ports if p.direction == "out" and p.place not in consumed})
    return _with_environment(model, model.name, model.places, model.transitions, model.arcs,
                             feed, drain, model.modules)


# --------------------------------------------------------------------------
# Analysing one closed scope


def _guarded(model: Model) -> list[str]:
    """Transitions whose logic can forbid a firing that the skeleton allows:
    a guard, or a `select ... where`.  A `firing_time` or a plain select
    (the FIFO head) forbids nothing."""
    return [lg.transition for lg in model.logic
            if lg.guard is not None or any(select.where is not None for select in lg.selects)]


def _drawing(model: Model) -> list[str]:
    """Transitions whose logic draws random numbers (pnc.model.draws)."""
    from pnc.model.visit import walk

    def draws(logic) -> bool:
        roots = [logic.guard, logic.firing_time, *_statement_exprs(logic.on_start),
                 *_statement_exprs(logic.on_complete)]
        return any(getattr(node, "site", None) is not None for root in roots for node in walk(root))

    return [lg.transition for lg in model.logic if draws(lg)]


def _statement_exprs(stmts) -> list:
    from pnc.model import If

    found = []
    for stmt in stmts:
        if isinstance(stmt, If):
            found += [stmt.condition, *_statement_exprs(stmt.then), *_statement_exprs(stmt.otherwise)]
        elif hasattr(stmt, "value"):
            found.append(stmt.value)
    return found


def skeleton(model: Model, priorities: str = "ignored") -> Net:
    """The net the analysis explores.  By default priorities are ignored: in
    the timed semantics a busy higher-priority transition lets lower ones
    start, so the classical filter would exclude real behaviour; ignoring them
    over-approximates (like dropping guards).  "filter" applies the classical
    prioritised rule (pnc.model.net.priority_filter)."""
    net = net_of(model)
    if priorities == "filter" and model.dynamics.priority_vars:
        t, var = model.dynamics.priority_vars[0]
        raise error(f"the priority of '{t}' changes at run time (the variable '{var}'): the classical "
                    "prioritised rule needs fixed priorities", model.dynamics.span,
                    "analyse with priorities ignored (the default)")
    if priorities == "filter" or not net.priority.any():
        return net
    return net.derived(priority=False)


@dataclass(frozen=True)
class ScopeOptions:
    """How one scope is analysed (`analyse_model`'s options, the same for every scope).
    `properties_only`: no verdict but the properties, the search stopped as soon as
    every one is decided, on the net reduced for them (pnc.analysis.reduce) unless
    not `reductions`.  `progress`: True for a bar on a terminal, or a callable
    (pnc.analysis.progress).  `on_answer(scope, PropertyResult)` hears each
    property's answer the moment it is decided (pnc.analysis.properties.Announcer)."""

    max_states: int = DEFAULT_MAX_STATES
    max_memory_mib: int = 4096
    max_deadlocks: int = 10
    progress: object = False
    priorities: str = "ignored"
    engine: str = "auto"
    seconds: float | None = None
    properties_only: bool = False
    on_answer: object = None
    reductions: bool = True


def analyse_scope(scope: str, model: Model, environment=(), closure=(), *, properties=(),
                  options: ScopeOptions = ScopeOptions()) -> ScopeResult:
    """The verdicts of one closed scope, and its `properties` (ScopeOptions says how)."""
    max_states, max_memory_mib, max_deadlocks = options.max_states, options.max_memory_mib, options.max_deadlocks
    priorities, engine, on_answer = options.priorities, options.engine, options.on_answer
    report = progress_for(options.progress, f"{scope} {model.name}", max_states)
    announce = None if on_answer is None else Announcer(lambda result: on_answer(scope, result))
    try:
        report({"phase": "invariants"})
        net = skeleton(model, priorities)
        budget = engines.Budget(max_states, max_memory_mib, options.seconds)
        if options.properties_only:  # the invariants of the net the properties are answered on, when asked
            return _properties_scope(scope, model, net, list(properties), _lazy_structure(net),
                                     environment, closure, budget, engine, report, announce, options.reductions)
        p_inv = p_invariants(net)
        inv_bounds, bound_reasons = structural_bounds(net, p_inv)
        t_inv = t_invariants(net)
        seed = np.array([b if b is not None else 1 for b in inv_bounds], np.int64)
        bounded = np.array([b is not None for b in inv_bounds], bool)
        found = engines.explore(net, budget, engine, max_deadlocks=max_deadlocks, progress=report,
                                seed_bounds=seed, bounded=bounded, environment=frozenset(environment),
                                observer=_live_answers(net, list(properties), inv_bounds, p_inv.vectors, announce))
        own = [i for i, t in enumerate(model.transitions) if t.name not in set(environment)]
        # the scope's result, refined verdict by verdict: each step below is a replace() of named fields
        result = _exploration_facts(scope, model, net, found, (p_inv, t_inv), environment, closure)
        if found.complete and found.engine == "por":
            result = replace(result, **_partial_facts(net, found.space, inv_bounds), deadlock_free=found.deadlock_free)
        elif found.complete:
            result = replace(result, **_complete_facts(net, found, own), **_quiescence(found, environment))
        elif found.stop_reason == "unbounded":
            report({"phase": "coverability"})
            result = replace(result, **_unbounded_facts(net, found.space, own, inv_bounds, max_deadlocks,
                                                        max_memory_mib))
        else:
            result = replace(result, **_partial_facts(net, found.space, inv_bounds),
                             bound_reasons={net.places[p]: why for p, why in enumerate(bound_reasons) if why})
        report({"phase": "properties"})
        result = replace(result, properties=check_after(net, list(properties), inv_bounds, p_inv.vectors, found,
                                                        budget, engine, report, on_answer=announce))
        timed_limits = dict(budget=_timed_budget(budget, found), engine=_timed_engine(engine, found),
                            max_deadlocks=max_deadlocks,
                            progress=lambda event: report({**event, "phase": "timed runs (split net)"}))
        result = replace(result, **_timed_facts(model, result, (inv_bounds, p_inv.vectors), own, list(properties),
                                                priorities == "filter", timed_limits))
        result = replace(result, **_deadlock_consequences(net, result))
        if not own:  # a scope of places only (a shared resource): no behaviour of its own to judge
            result = replace(result, deadlock_free=None, deadlocks=[], live=None, reversible=None,
                             home_marking=None, quiescent_states=None)
        return result
    finally:
        getattr(report, "close", lambda: None)()


def _live_answers(net: Net, properties, bounds, invariants, announce) -> PropertyObserver | None:
    """A full analysis decides the properties after its exploration (so the
    report's answers are those of the graph the verdicts come from); this
    observer tells `announce` before it, the structural answers at once and
    each one the explicit search finds (EF true, AG false, a bound met) in
    the batch where it finds it, so a run killed later keeps them.  None
    when nobody listens or nothing is asked."""
    if announce is None or not properties:
        return None
    observer = PropertyObserver(net, properties, bounds, stop_when_decided=False, invariants=invariants,
                                on_answer=announce)
    return observer if observer.watching else None


#: the split net's exploration gets this many times the atomic one's states and symbolic work, and at
#: least TIMED_MIN_STATES states and TIMED_MIN_WORK work (about 10 s of the symbolic engine): budgets of
#: states and work, not of time, so that the timed verdicts do not depend on the machine's load
TIMED_FACTOR, TIMED_MIN_STATES, TIMED_MIN_WORK = 3, 1_000_000, 10 * engines.WORK_PER_SECOND


def _timed_budget(budget: engines.Budget, found) -> engines.Budget:
    """The split net has more states than the atomic graph; its exploration is
    an extra answer, so it may not cost much more than the atomic one did
    (`found`: an engines.Exploration, a StateSpace or None)."""
    explored = getattr(found, "explored", None)
    explored = getattr(found, "n_states", 0) if explored is None else explored
    states = min(budget.max_states, max(TIMED_MIN_STATES, TIMED_FACTOR * int(explored)))
    work = max(TIMED_MIN_WORK, TIMED_FACTOR * getattr(found, "work", 0))
    return replace(budget, max_states=states, work=work if budget.work is None else min(budget.work, work))


def _timed_engine(engine: str, found) -> str:
    """The engine that answered the atomic graph answers the split net (under
    `auto`): trying the others again there costs their whole budgets.  Not
    after the symbolic engine's early round, before the explicit engine had
    its budget: the split net gets `auto` again."""
    if engine != "auto" or engines.EARLY_NOTE in found.notes:
        return engine
    return found.engine


def _lazy_structure(net: Net):
    """A function giving `net`'s structural bounds and P-invariants (`structural_bounds`,
    `p_invariants`), computed the first time it is called: --properties-only answers on the net
    reduced for the properties, so the whole net's (Farkas's algorithm: seconds on a large net)
    are seldom needed."""

    @functools.cache
    def structure() -> tuple[list, tuple]:
        p_inv = p_invariants(net)
        return structural_bounds(net, p_inv)[0], p_inv.vectors
    return structure


def _properties_scope(scope, model, net, properties, structure, environment, closure, budget, engine,
                      report, announce=None, reductions=True) -> ScopeResult:
    """--properties-only: one explicit exploration, stopped once every property
    is decided; what it leaves open goes to the chosen engine."""
    results, space, reduction = _answer_reduced(net, properties, structure, budget, engine, report, announce,
                                                reductions)
    results, timed = _timed_properties_only(model, net, properties, results, structure,
                                            dict(budget=_timed_budget(budget, space), engine=engine,
                                                 max_deadlocks=0, progress=lambda e: report(
                                                     {**e, "phase": "timed runs (split net)"})))
    complete = space is not None and space.complete
    stop = None if space is None else space.stop_reason
    if not complete and all(r.value is not None for r in results):
        stop = "decided"  # by the explicit search, or by an engine after it (pnc.analysis.properties)
    elif space is None:
        stop = f"not explored explicitly (--engine {engine})"
    return ScopeResult(scope, model.name, len(net.places), len(net.transitions), complete,
                       stop, round(getattr(space, "seconds", 0.0), 3),
                       explored_states=0 if space is None else space.n_states,
                       environment=list(environment), closure=list(closure),
                       properties=results, properties_only=True, timed=timed,
                       reduction=reduction.summary() if reduction is not None else None)


def _answer_reduced(net, properties, structure, budget, engine, report, announce, reductions: bool):
    """The answers of `properties`, simplified (pnc.analysis.simplify) on the
    net reduced for them (pnc.analysis.reduce; `reductions` False: as they
    are, on `net` itself), each with its own formula's text and its witness
    mapped back to `net`; the last explicit space, and the Reduction (None:
    none used)."""
    if not reductions:
        return (*answer_properties(net, properties, *structure(), budget, engine, report, on_answer=announce), None)
    asked = simplify.simplified(net, properties)
    reduction = reduce.for_properties(net, asked)
    if reduction is None or not reduction.reduced or not reduction.net.places:  # no place: constant formulas
        reduction, small, (bounds, invariants) = None, net, structure()
    else:
        small = reduction.net
        p_inv = p_invariants(small)
        bounds, invariants = structural_bounds(small, p_inv)[0], p_inv.vectors
    originals = {p.name: p for p in properties}
    folded = {p.name for p in asked if p.kind.asks_formula and isinstance(p.formula, Truth)}

    def mapped(result):
        method = simplify.METHOD if result.id in folded else result.method
        if reduction is None:
            return replace(result, formula=originals[result.id].text(), method=method)
        return replace(result, witness=reduction.trace(result.witness), loop=reduction.trace(result.loop),
                       reduction=reduction.summary(), formula=originals[result.id].text(), method=method)

    heard = None if announce is None else (lambda result: announce(mapped(result)))
    results, space = answer_properties(small, asked, bounds, invariants, budget, engine, report, on_answer=heard)
    return [mapped(r) for r in results], space, reduction


def _timed_properties_only(model: Model, net: Net, properties, results, structure, limits: dict):
    """--properties-only: the answers for every timed run, as a full analysis
    gives them: from the atomic graph where it covers the timed runs, else
    from the split net (explored for the properties alone; its summary is
    the second value, None when it was not needed)."""
    asked = [p for p in properties if p.semantics == "both"]
    if not asked:
        return results, None
    base = skeleton(model, "ignored")
    split = timed_split(base, properties, bool(net.priority.any()))
    summary = None
    if split is None:
        timed = {p.name: timed_answer(r, "atomic graph") for p, r in zip(properties, results) if p in asked}
    else:
        check = check_timed(base, split, properties, *structure(), **limits)
        timed = {r.id: timed_answer(r, "split net") for r in check.properties}
        summary = check.to_json()
    return [replace(r, timed=timed.get(r.id)) for r in results], summary


def _exploration_facts(scope, model, net, found, invariants, environment, closure) -> ScopeResult:
    """What every scope reports, whatever the engine found (the verdicts after it refine it)."""
    p_inv, t_inv = invariants
    conservative, strictly = conservativeness(net, p_inv)
    result = ScopeResult(
        scope=scope, name=model.name, places=len(net.places), transitions=len(net.transitions),
        complete=found.complete, stop_reason=found.stop_reason, seconds=round(found.seconds, 3),
        p_invariants=[{net.places[p]: c for p, c in enumerate(y) if c} for y in p_inv.vectors],
        t_invariants=[{net.transitions[t]: c for t, c in enumerate(x) if c} for x in t_inv.vectors],
        invariants_complete={"p": p_inv.complete, "t": t_inv.complete},
        conservative=conservative, strictly_conservative=strictly,
        guarded_transitions=_guarded(model), random_draws=_drawing(model), environment=list(environment),
        closure=list(closure),
        deadlocks=[_deadlock(net, w) for w in found.deadlocks], explored_states=found.explored,
        priorities=priorities_of(model, net), engine=found.engine, reduction=found.reduction,
    )
    if found.deadlock_free is False:
        result = replace(result, deadlock_free=False, live=False)
    return result


def priorities_of(model: Model, net: Net) -> str:
    if not any(model.priority(t.name) for t in model.transitions):
        return "none"
    return "filter" if net.priority.any() else "ignored"


def _deadlock(net: Net, found: engines.Witness) -> Deadlock:
    index = {t: i for i, t in enumerate(net.transitions)}
    return Deadlock(found.marking, found.trace, tuple(str(net.transition_spans[index[t]]) for t in found.trace))


def _quiescence(found: engines.Exploration, environment) -> dict:
    """Markings where only the environment can move and every input place is
    empty: the controller waits for its environment (not a deadlock)."""
    if not environment or found.quiescent is None:
        return {}
    return dict(quiescent_states=found.quiescent,
                quiescent_witness=None if found.quiescent_witness is None else
                {"marking": found.quiescent_witness.marking, "trace": list(found.quiescent_witness.trace)})


def _deadlock_consequences(net: Net, result: ScopeResult) -> dict:
    """What reachable deadlocks decide even where the graph is not complete:
    from a dead marking other than m0, m0 is out of reach (not reversible);
    two different dead markings cannot both be reached from each other (no
    home marking)."""
    if result.reversible is not None and result.home_marking is not None:
        return {}
    start = {net.places[p]: int(v) for p, v in enumerate(net.m0) if v}
    dead = [d.marking for d in result.deadlocks]
    out = {}
    if result.reversible is None and any(m != start for m in dead):
        out["reversible"] = False
    if result.home_marking is None and len({tuple(sorted(m.items())) for m in dead}) > 1:
        out["home_marking"] = False
    return out


def _timed_facts(model: Model, result: ScopeResult, structure, own: list[int], properties, filtered: bool,
                 limits: dict) -> dict:
    """The verdicts for every timed run (pnc.analysis.timed), and which
    semantics each reported verdict holds for.  Where the atomic graph does
    not cover the timed runs (inhibitor arcs, the classical priority filter,
    invariants that are not downward closed), the split net is explored and
    the reported bounds are its (upper bounds for both semantics); the atomic
    graph's exact maxima stay in `untimed_bounds`.  `structure`: the
    scope's structural bounds and P-invariants (they hold for timed runs too)."""
    inv_bounds, invariants = structure
    base = skeleton(model, "ignored")
    untimed = result.properties
    filtered = filtered and net_of(model).priority.any()
    asked = list(properties)
    split = timed_split(base, asked, filtered)
    proven = {} if split is None or filtered else _timed_by_modules(model, base, asked, untimed, inv_bounds)
    if proven:  # the invariants the modules they read prove alone need no split of the whole model
        asked = [p for p in asked if p.name not in proven]
        split = timed_split(base, asked, filtered)
    covered = split is None
    timed = {p.name: timed_answer(r, "atomic graph") for p, r in zip(properties, untimed)
             if p.semantics == "both" and covered}
    timed.update(proven)
    if covered:  # the atomic graph over-approximates every timed run, for every question asked
        out = {"semantics": _semantics(result, covered=True, timed_deadlock_free=result.deadlock_free)}
    else:
        skip = "" if result.complete or result.stop_reason == "unbounded" else \
            f"the split net was not explored: the atomic exploration already stopped ({result.stop_reason})"
        check = check_timed(base, split, asked, inv_bounds, invariants, **limits, skip=skip)
        timed.update({r.id: timed_answer(r, "split net") for r in check.properties})
        own_names = {base.transitions[t] for t in own}
        shown = check if check.dead_transitions is None else \
            replace(check, dead_transitions=[t for t in check.dead_transitions if t in own_names])
        out = {"timed": shown.to_json(), **_timed_bounds(base, result, check, inv_bounds)}
        out["semantics"] = _semantics(replace(result, **out), covered=False, timed_deadlock_free=check.deadlock_free)
    out["properties"] = [replace(r, timed=timed.get(r.id)) for r in untimed]
    return out


def _timed_by_modules(model: Model, net: Net, properties, untimed, bounds) -> dict:
    """Timed answers of a composed model's invariants (AG true, EF false in the
    atomic graph) from the modules they read, alone (pnc.analysis.composition)."""
    if len(model.modules) < 2:
        return {}
    answered = {r.id: r for r in untimed}
    invariants = [p for p in properties if p.semantics == "both" and p.kind.asks_formula
                  and answered[p.name].value == p.kind.value(False)]
    groups = {m.name: frozenset(t.name for t in m.transitions) for m in model.modules}
    return composition.timed_invariants(net, groups, invariants, bounds)


def _timed_bounds(net: Net, result: ScopeResult, check, inv_bounds) -> dict:
    """Bounds that hold for both semantics: the split net's maxima, or the
    structural bounds when its exploration stopped; ω stays ω."""
    atomic = result.bounds
    if check.complete:
        sound = [check.bounds[p] for p in net.places]
    else:
        sound = list(inv_bounds)
    omega = {i for i, p in enumerate(net.places) if atomic.get(p) == "omega"}
    out = _bounds_facts(net, sound, omega)
    if any(atomic.get(p) != out["bounds"][p] for p in net.places):
        out["untimed_bounds"] = atomic
    if out["safe"] is None and result.safe is False:  # an exact untimed maximum above 1
        out["safe"] = False
    return out


def _semantics(result: ScopeResult, covered: bool, timed_deadlock_free) -> dict:
    """Verdict -> the semantics it holds for ("untimed": atomic firing, the
    classical reachability graph; "timed": every run of the timed
    simulator, whatever the firing times, as an over-approximation)."""
    both, untimed = ["untimed", "timed"], ["untimed"]
    deadlock_free = result.deadlock_free
    return {
        "bounds": both, "bounded": both if result.bounded is True else untimed,
        "safe": both if result.safe is True else untimed,
        "deadlock_free": both if deadlock_free is True and timed_deadlock_free is True else untimed,
        "deadlocks": untimed,
        "dead_transitions": both if covered else untimed,
        "live": untimed, "live_transitions": untimed, "reversible": untimed, "home_marking": untimed,
        "states": untimed, "edges": untimed, "p_invariants": untimed, "conservative": untimed,
    }


def _bounds_facts(net: Net, bounds: list[int | None], omega: set[int] = frozenset(), exact: bool = False) -> dict:
    """`bounds`: upper bounds per place (None: none), the maxima themselves
    when `exact`; `omega`: places proven unbounded.  Not safe needs a place
    proven to hold 2 tokens: an exact maximum above 1, or an ω."""
    shown = {net.places[p]: ("omega" if p in omega else b) for p, b in enumerate(bounds)}
    if omega:
        bounded = False
    elif all(b is not None for b in bounds):
        bounded = True
    else:
        bounded = None
    k = max((b for b in bounds if b is not None), default=0) if bounded else None
    if bounded is False or (exact and k is not None and k > 1):
        safe = False
    else:
        safe = True if k is not None and k <= 1 else None
    return dict(bounds=shown, bounded=bounded, k_bound=k, safe=safe)


def _complete_facts(net: Net, found: engines.Exploration, own: list[int]) -> dict:
    facts = _bounds_facts(net, [found.bounds[p] for p in net.places], exact=True)
    own_names = [net.transitions[t] for t in own]
    dead = [t for t in own_names if t in set(found.dead_transitions or ())]
    live = None
    if found.live_transitions is not None:
        live = [t for t in own_names if t in set(found.live_transitions)]
    elif found.deadlock_free is False:
        live = []
    graph = found.graph
    facts.update(states=found.states, edges=found.edges, max_token_sum=found.max_token_sum,
                 deadlock_free=found.deadlock_free, dead_transitions=dead,
                 live_transitions=live, live=None if live is None else len(live) == len(own),
                 reversible=found.reversible,
                 terminal_components=None if graph is None else graph.n_terminal,
                 home_marking=found.home_marking,
                 home_states=None if graph is None or graph.home_states is None else int(len(graph.home_states)),
                 bytes_per_state=None if found.space is None else round(found.space.bytes_per_state(), 1))
    return facts


def _unbounded_facts(net: Net, space: StateSpace, own: list[int], inv_bounds, max_deadlocks: int,
                     max_memory_mib: int) -> dict:
    ancestor, state = earliest_covering(net, space) or space.covering
    prefix = space.path(ancestor)
    loop = shortest_loop(net, space, ancestor) or space.path_between(ancestor, state)
    loop = shorten_loop(net, prefix, loop)
    pumped = {int(p) for p in np.flatnonzero(np.asarray(net.incidence)[loop].sum(axis=0) > 0)}
    witness = {"prefix": [net.transitions[t] for t in prefix], "loop": [net.transitions[t] for t in loop]}
    if unsupported_kinds(net.compiled.kinds, COVERABILITY_ARC_KINDS):  # keep to what the witness proves
        facts = _bounds_facts(net, [b for b in inv_bounds], pumped)
        facts["bounds"] = {net.places[p]: ("omega" if p in pumped else b) for p, b in enumerate(inv_bounds)}
        facts.update(covering_witness=witness, reversible=None,
                     pumping={net.places[p]: dict(witness, pump_first=[]) for p in sorted(pumped)})
        return facts
    cover = karp_miller(net, max_memory_mib=max_memory_mib)
    omega = {p for p, b in enumerate(cover.bounds) if b is None} | pumped
    # an unfinished coverability graph proves the ω it found, nothing else
    bounds = list(cover.bounds) if cover.complete else [None] * len(net.places)
    facts = _bounds_facts(net, bounds, omega, exact=cover.complete)
    if not cover.complete:
        facts["bounds"] = {net.places[p]: ("omega" if p in omega else None) for p in range(len(net.places))}
    facts.update(pumping={net.places[p]: _pump(net, p, pump) for p, pump in sorted(cover.pumps.items())},
                 covering_witness=witness,
                 coverability_nodes=cover.nodes, coverability_complete=cover.complete,
                 reversible=None)
    for p in pumped:  # the explorer's witness is a real, self-contained one: prefer it where it pumps
        facts["pumping"][net.places[p]] = dict(witness, pump_first=[])
    if cover.complete:
        dead = [net.transitions[t] for t in own if not cover.fireable[t]]
        facts["dead_transitions"] = dead
        if dead:
            facts["live"] = False
    deadlocks = _coverability_deadlocks(net, cover, max_deadlocks)
    if deadlocks and not space.dead_states.size:
        facts.update(deadlocks=deadlocks, deadlock_free=False, live=False)
    return facts


def _pump(net: Net, place: int, pump) -> dict:
    loop = list(pump.loop) if pump.needs else shorten_loop(net, list(pump.prefix), list(pump.loop), [place])
    return {"prefix": [net.transitions[t] for t in pump.prefix], "loop": [net.transitions[t] for t in loop],
            "pump_first": [net.places[q] for q in pump.needs]}


def _coverability_deadlocks(net: Net, cover, cap: int) -> list[Deadlock]:
    """The dead nodes of the coverability graph, each made a real run (its
    ω places pumped enough): deadlocks the explorer had not reached yet."""
    found = []
    for node in cover.dead_nodes[:cap]:
        realised = cover.realise(net, node)
        if realised is not None:
            sequence, marking = realised
            found.append(Deadlock({net.places[p]: v for p, v in enumerate(marking) if v},
                                  tuple(net.transitions[t] for t in sequence),
                                  tuple(str(net.transition_spans[t]) for t in sequence)))
    return found


def _partial_facts(net: Net, space: StateSpace | None, inv_bounds: list[int | None]) -> dict:
    """Stopped by --max-states or the memory guard: only what is proven."""
    facts = _bounds_facts(net, inv_bounds)
    if space is not None:
        facts["observed_max"] = {net.places[p]: int(v) for p, v in enumerate(space.place_max)}
    return facts


# --------------------------------------------------------------------------
# Public entry points


def analyse_model(model: Model, *, module: str | None = None, max_states: int = DEFAULT_MAX_STATES,
                  max_memory_mib: int = 4096, max_deadlocks: int = 10, progress: bool = False,
                  priorities: str = "ignored", engine: str = "auto", properties_only: bool = False,
                  on_answer=None, reductions: bool = True) -> Report:
    """Analyse every module (closed by its ports) and the composed model, or
    only `module`.  A model of one module (a PNML net) gives one result.
    Each scope checks the properties declared for it: a module its own, the
    composed model all of them (`properties_only`: only those).
    `on_answer(scope, PropertyResult)`: told each answer as soon as it is decided.
    `reductions` False: --properties-only explores the net as it is (pnc.analysis.reduce)."""
    if max_states < 1:
        raise error(f"expected a positive number for --max-states, found {max_states}")
    if priorities not in ("ignored", "filter"):
        raise error(f"expected 'ignored' or 'filter' for priorities, found {priorities!r}")
    engines.check_engine(engine)
    options = ScopeOptions(max_states=max_states, max_memory_mib=max_memory_mib, max_deadlocks=max_deadlocks,
                           progress=progress, priorities=priorities, engine=engine, properties_only=properties_only,
                           on_answer=on_answer, reductions=reductions)
    names = [m.name for m in model.modules]
    if module is not None:
        if module not in names:
            raise error(f"no module named '{module}' in model '{model.name}'",
                        hint=did_you_mean(module, names) or f"modules: {', '.join(names)}")
        chosen = [next(m for m in model.modules if m.name == module)]
    else:
        chosen = list(model.modules) if len(model.modules) > 1 else []
    results = [replace(analyse_scope("module", *close_module(model, m), options=options,
                                     properties=[p for p in model.properties if p.module == m.name]),
                       written_elsewhere=written_elsewhere(model, m), template=m.instance_of,
                       own_names=tuple(e.name for e in (*m.places, *m.transitions))) for m in chosen]
    if module is None:
        closed = close_model(model)
        composed = analyse_scope("model", *closed, options=options, properties=model.properties)
        if not composed.complete and composed.stop_reason != "unbounded" and len(model.modules) > 1:
            composed = _with_composition(composed, model, closed[0], options)
        results.append(composed)
    return Report(__version__, model.name, tuple(results))


#: each module's projection gets at most this many states and this much symbolic work (about 10 s)
COMPOSITION_STATES, COMPOSITION_WORK = 1_000_000, 10 * engines.WORK_PER_SECOND


def _with_composition(result: ScopeResult, model: Model, closed: Model, options: ScopeOptions) -> ScopeResult:
    """Bounds and dead transitions of an unfinished composed model from its
    modules explored alone (pnc.analysis.composition: sound, never exact)."""
    net = skeleton(closed, options.priorities)
    groups = {m.name: frozenset(t.name for t in m.transitions) for m in model.modules}
    budget = engines.Budget(min(options.max_states, COMPOSITION_STATES), options.max_memory_mib, options.seconds,
                            COMPOSITION_WORK)
    projections = composition.project_modules(net, groups, budget, options.engine)
    bounds, source, dead = composition.combined(projections)
    tighter = {p: b for p, b in bounds.items()
               if not isinstance(result.bounds.get(p), int) or b < result.bounds[p]}
    if not tighter and not dead:
        return result
    merged = [tighter.get(p, result.bounds.get(p)) for p in net.places]
    facts = _bounds_facts(net, merged)
    reasons = dict(result.bound_reasons or {})
    reasons.update({p: f"module {source[p]} alone, its shared places free (composition)" for p in tighter})
    known_dead = sorted(set(result.dead_transitions or ()) | set(dead))
    facts.update(bound_reasons=reasons, composition={
        "rule": "free-environment projection",
        "bounds": sorted(tighter), "dead_transitions": dead,
        "modules": {m.module: {"places": len(m.places), "complete": m.complete, "states": m.states,
                               "engine": m.engine, "used": m.complete and not m.inhibitors}
                    for m in projections}})
    if dead:
        facts.update(dead_transitions=known_dead, live=False)
    return replace(result, **facts)


def proven_bounds(model: Model, max_states: int = 100_000) -> dict[str, int | None]:
    """Token bounds per place that hold in every run (None: none proven),
    also when any number of tokens is pushed into the input places
    (`input_places`) at run time: each gets a free feeder transition, so the
    bounds of the places it reaches are not taken from m0 alone.  P-invariant
    bounds of that closed net, sharpened by a complete exploration when it has
    at most `max_states` states (of the start/complete split net when there
    are inhibitor arcs: the bounds hold for the timed semantics, whatever
    the firing times).  Run-time logic only removes behaviour, so
    these bound the model with its logic too.  Pushing tokens into any other
    place (e.g. `_add_tokens` on an internal place) is not covered."""
    net = free_input_net(model)
    bounds, _ = structural_bounds(net, p_invariants(net, seconds=None))  # no clock: deterministic
    # The explorer fires atomically.  In the timed semantics outputs arrive
    # only when a firing completes, and an inhibitor arc may let a second
    # transition start meanwhile, so with inhibitor arcs the timed model can
    # exceed the atomic maxima (tests/test_bounds.py): explore the split net
    # then (pnc.analysis.timed), whose maxima bound every timed run.
    split = required_split(net)
    explored = split_net(net, split).net if split else net
    seed = np.array([b if b is not None else 1 for b in bounds] + [1] * (len(explored.places) - len(net.places)),
                    np.int64)
    space = explore(explored, max_states=max_states, record_graph=False, bounds=seed)
    if space.complete:
        return {p: int(v) for p, v in zip(net.places, space.place_max)}
    return dict(zip(net.places, bounds))


def free_input_net(model: Model) -> Net:
    """The P/T skeleton with a free feeder for every input place: what any
    environment pushing tokens into the input places can do."""
    return _with_free_inputs(skeleton(model), input_places(model))


def proven_concurrency(model: Model) -> int:
    """A bound on the firings in flight at once in every timed run (also with
    any tokens pushed into the input places): pnc.analysis.concurrency."""
    from pnc.analysis.concurrency import max_in_flight

    net = free_input_net(model)
    return max_in_flight(net, p_invariants(net, seconds=None), len(model.transitions))


def _with_free_inputs(net: Net, places: list[str]) -> Net:
    """`net` plus one transition per input place that adds a token, always enabled."""
    if not places:
        return net
    extra = np.zeros((len(places), len(net.places)), np.int64)
    for row, place in enumerate(places):
        extra[row, net.index_of_place(place)] = 1
    zeros = np.zeros_like(extra)
    return net.derived(transitions=net.transitions + tuple(f"push>{p}" for p in places),
                       inputs={kind: np.vstack([matrix, zeros]) for kind, matrix in net.inputs.items()},
                       post=np.vstack([net.post, extra]),
                       priority=np.concatenate([net.priority, np.zeros(len(places), np.int64)]),
                       transition_spans=net.transition_spans + tuple(net.place_spans[net.index_of_place(p)]
                                                                     for p in places))
