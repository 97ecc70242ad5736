"""The verification engines behind one interface.

    explore(net, budget, engine)          the reachable markings: counts, bounds, deadlocks, liveness
    search(net, predicate, budget, engine)    EF predicate, stopping at the first hit (AG = not EF not)
    upper_bound(net, weights, budget, engine) max of a weighted token sum

Engines (docs/analysis.md says what each proves):

    explicit   the full reachability graph, a compiled BFS (exact, shortest witnesses)
    por        stubborn-set partial-order reduction (deadlocks; predicates made visible)
    symbolic   decision diagrams: saturation over an MDD or chaining over BDDs (oxidd), exact counts,
               bounds, deadlocks, liveness
    auto       a portfolio: rounds of explicit (from AUTO_PROBE_STATES states) and symbolic (from
               AUTO_FIRST_SYMBOLIC_WORK), budgets growing AUTO_GROWTH-fold, the first complete
               answer wins; then por for the deadlock verdict.  Before explicit first loads its
               compiled kernels, symbolic has AUTO_EARLY_SYMBOLIC_WORK.  Every budget of auto's
               own is of states or work (base.Meter), never of time: the same net gets the same
               engine, answers and witnesses on any machine, under any load

Each result names the engine and the reduction that answered.  Witnesses are
always firing sequences of the full net.  Engines are imported when used, so
`import pnc` stays cheap.
"""

from __future__ import annotations

import time
from dataclasses import replace

from pnc.analysis.progress import progress_for
from pnc.analysis.engines.base import (
    ARC_KINDS,
    ENGINES,
    QUESTIONS,
    BoundResult,
    Budget,
    Exploration,
    MarkingView,
    Predicate,
    SearchResult,
    Witness,
    answers,
    check_arc_kinds,
    choose,
    refusal,
    replay,
)
from pnc.errors import did_you_mean, error
from pnc.model.net import Net
from pnc.model.properties import BOUND

__all__ = [
    "ARC_KINDS",
    "ENGINES",
    "QUESTIONS",
    "BoundResult",
    "Budget",
    "Exploration",
    "MarkingView",
    "Predicate",
    "SearchResult",
    "Witness",
    "answers",
    "check_arc_kinds",
    "check_engine",
    "choose",
    "explore",
    "refusal",
    "replay",
    "search",
    "answer_all",
    "search_all",
    "upper_bound",
]


#: `auto`: the explicit engine's first try, in states (a few seconds at most)
AUTO_PROBE_STATES = 250_000
#: the symbolic engine's work (base.Meter units) that weighs about one second of CPU on the machine
#: it was measured on (docs/analysis.md: `python bench/work.py`); auto's budgets below are multiples
WORK_PER_SECOND = 3_000_000
#: `auto`: the symbolic engine's work in its last round when the budget sets none (about 60 s)
AUTO_SYMBOLIC_WORK = 60 * WORK_PER_SECOND
#: `auto`: the symbolic engine's first round (about 2 s)
AUTO_FIRST_SYMBOLIC_WORK = 2 * WORK_PER_SECOND
#: `auto`: how much each round's budgets grow
AUTO_GROWTH = 8
#: `auto`: the symbolic engine's round when the explicit engine is about to load its compiled kernels
#: (about 0.25 s).  Loading them (numba's import and its cached machine code) costs some 0.65 s of CPU
#: before the first compiled state; this round costs at most 0.25 s more where it fails, and answers a
#: net the decision diagrams count at once without them (ResAllocation-PT-R003C010's 823,552 markings:
#: 0.06 s)
AUTO_EARLY_SYMBOLIC_WORK = WORK_PER_SECOND // 4


#: the stop reasons after which a bigger round may finish: its budget ran out (memory or unbounded: no round helps)
OUT_OF_TIME = ("work", "time")

#: the note on an answer of that round: the explicit engine has not had its budget (so the split net
#: of the timed analysis gets `auto` too, pnc.analysis.analyse._timed_engine)
EARLY_NOTE = "answered before the explicit engine loaded its compiled kernels"


def check_engine(engine: str, net: Net | None = None) -> str:
    """`engine` if it is one, and (given `net`) if it implements the net's
    kinds of arc; "auto" becomes the one engine that can take them when some cannot (`choose`)."""
    if engine not in ENGINES:
        raise error(f"unknown engine '{engine}'; expected one of {', '.join(ENGINES)}",
                    hint=did_you_mean(engine, ENGINES))
    if net is not None:
        engine = choose(net, engine)
        check_arc_kinds(net, engine)
    return engine


def _por_applies(net: Net) -> bool:
    """Stubborn sets do not commute under the classical priority filter
    (pnc ignores priorities by default, see pnc.analysis.analyse.skeleton)."""
    return not net.priority.any()


def _left(budget: Budget, started: float) -> Budget:
    if budget.seconds is None:
        return budget
    return replace(budget, seconds=max(0.0, budget.seconds - (time.perf_counter() - started)))


def explore(net: Net, budget: Budget | None = None, engine: str = "auto", *, liveness: bool = True,
            max_deadlocks: int = 10, progress=None, seed_bounds=None, bounded=None,
            environment=frozenset(), observer=None) -> Exploration:
    """The reachable markings of `net` with the chosen engine (see the module
    docstring).  `environment`: names of the transitions that stand for the
    world outside (the closure of open ports); a marking where only they can
    move and every place they feed is empty is *quiescent*, counted apart
    from deadlocks (where nothing at all can move).  `observer`: shown every
    batch the explicit engine expands (pnc.analysis.reachability.explore's
    observer; it cannot stop the search), in each round of `auto`."""
    engine = check_engine(engine, net)
    budget = budget or Budget()
    started = time.perf_counter()
    options = dict(liveness=liveness, max_deadlocks=max_deadlocks, environment=environment)
    if engine == "explicit":
        from pnc.analysis.engines import explicit

        return explicit.explore(net, budget, progress=progress, seed_bounds=seed_bounds, bounded=bounded,
                                observer=observer, **options)
    if engine == "symbolic":
        from pnc.analysis.engines import symbolic

        return symbolic.explore(net, budget, progress=_callback(progress), seed_bounds=seed_bounds, **options)
    if engine == "por":
        from pnc.analysis.engines import por

        return por.explore(net, budget, max_deadlocks=max_deadlocks, progress=_callback(progress))
    display = progress_for(progress, net.name, budget.max_states) if progress is True else progress
    try:  # one display for every round of every engine (the symbolic engine draws none of its own)
        return _auto(net, budget, started, display, seed_bounds, bounded, options, observer)
    finally:
        if display is not progress:
            getattr(display, "close", lambda: None)()


def _auto(net: Net, budget: Budget, started: float, progress, seed_bounds, bounded, options,
          observer=None) -> Exploration:
    """A portfolio that never hangs on one engine: rounds of the explicit
    engine on a state budget and the symbolic engine on a work budget, each
    round's budgets AUTO_GROWTH times the last, the first complete answer
    wins.  A round's restart costs at most the work of the rounds before, so
    the total stays within a constant factor of the faster engine's alone
    (the doubling argument of restarts).  Once the explicit engine has had
    all of --max-states, the symbolic engine gets the rest (the budget's
    work, AUTO_SYMBOLIC_WORK without one), and then POR gives the
    deadlock verdict.  Before the explicit engine first goes past its interpreted
    kernels, the symbolic engine has AUTO_EARLY_SYMBOLIC_WORK; then that explicit
    round runs again, compiled.  Where that happens depends on the net alone
    (pnc.analysis.kernel.interpreted_states), never on what the process loaded before.
    A caller's `budget.seconds` (wall time) also bounds every round."""
    from pnc.analysis.engines import explicit
    from pnc.analysis.reachability import INTERPRETED

    states, work, symbolic_lost = min(budget.max_states, AUTO_PROBE_STATES), AUTO_FIRST_SYMBOLIC_WORK, False
    early = True
    while True:
        found = explicit.explore(net, replace(_left(budget, started), max_states=states), progress=progress,
                                 seed_bounds=seed_bounds, bounded=bounded, observer=observer,
                                 interpreted_only=early, **options)
        if found.stop_reason == INTERPRETED:
            early = False
            answer = _symbolic_round(net, budget, started, AUTO_EARLY_SYMBOLIC_WORK, progress, seed_bounds,
                                     options)
            if answer.complete:
                return replace(answer, notes=(*answer.notes, EARLY_NOTE))
            symbolic_lost = answer.stop_reason not in OUT_OF_TIME
            continue  # the same explicit round, compiled
        if found.complete or found.stop_reason in ("unbounded", "time"):
            return found
        last_round = states >= budget.max_states or found.stop_reason == "memory"  # a bigger round needs more
        if not symbolic_lost:
            answer = _symbolic_round(net, budget, started, None if last_round else work, progress,
                                     seed_bounds, options)
            if answer.complete:
                return answer
            symbolic_lost = answer.stop_reason not in OUT_OF_TIME  # memory or unbounded: no bigger round helps
        if last_round:
            break
        states, work = min(budget.max_states, states * AUTO_GROWTH), work * AUTO_GROWTH
    if not _por_applies(net):
        return found
    return _then_por(net, found, budget, started, options["max_deadlocks"], progress)


def symbolic_work(budget: Budget, work: int | None) -> int:
    """A round of `work` (None: the last round) within the caller's budget: the
    budget's own work where it sets one, AUTO_SYMBOLIC_WORK where it does not."""
    most = AUTO_SYMBOLIC_WORK if budget.work is None else budget.work
    return most if work is None else min(work, most)


def _symbolic_round(net: Net, budget: Budget, started: float, work: int | None, progress, seed_bounds,
                    options) -> Exploration:
    """The symbolic engine for `work` (None: the last round, all there is),
    never past the caller's wall-time budget (if any)."""
    from pnc.analysis.engines import symbolic

    return symbolic.explore(net, replace(_left(budget, started), work=symbolic_work(budget, work)),
                            progress=_callback(progress), seed_bounds=seed_bounds, **options)


def _callback(progress):
    """The engines report progress to a callable; a bool asks only the
    explicit engine for its own terminal line."""
    return progress if callable(progress) else None


def _then_por(net, earlier: Exploration, budget, started, max_deadlocks, progress) -> Exploration:
    """When neither full engine finished: the deadlock verdict from the reduced
    graph, keeping what the earlier engine proved (e.g. a deadlock it found)."""
    from pnc.analysis.engines import por

    reduced = por.explore(net, _left(budget, started), max_deadlocks=max_deadlocks, progress=_callback(progress))
    if reduced.deadlock_free is None:
        return earlier
    return reduced


def search(net: Net, predicate, budget: Budget | None = None, engine: str = "auto", *, progress=None) -> SearchResult:
    """EF `predicate` (pnc.analysis.engines.base.Predicate) on `net`."""
    engine = check_engine(engine, net)
    budget = budget or Budget()
    started = time.perf_counter()
    if engine in ("auto", "explicit"):
        from pnc.analysis.engines import explicit

        found = explicit.search(net, predicate, budget, progress=progress)
        if engine == "explicit" or found.found is not None:
            return found
    if engine in ("auto", "symbolic") and hasattr(predicate, "symbolic"):
        from pnc.analysis.engines import symbolic

        found = symbolic.search(net, predicate, _left(budget, started), progress=_callback(progress))
        if engine == "symbolic" or found.found is not None:
            return found
    if engine == "symbolic":
        raise error("the symbolic engine needs the predicate's symbolic form")
    if engine == "auto" and not _por_applies(net):
        return found
    from pnc.analysis.engines import por

    reduced = por.search(net, predicate, _left(budget, started) if engine == "auto" else budget,
                         progress=_callback(progress))
    return reduced if engine == "por" or reduced.found is not None else found


def search_all(net: Net, predicates, budget: Budget | None = None, *, progress=None) -> list[SearchResult]:
    """EF p for each predicate, with the symbolic engine: one reachable set for
    all of them (the explicit engine's equivalent is reachability.explore's
    observer hook)."""
    from pnc.analysis.engines import symbolic

    check_arc_kinds(net, "symbolic")
    return symbolic.search_all(net, predicates, budget or Budget(), progress=_callback(progress))


def answer_all(net: Net, predicates, weights, budget: Budget | None = None, *,
               progress=None) -> tuple[list[SearchResult], list[BoundResult]]:
    """search_all for `predicates` and upper_bound for each of `weights`
    ({place: weight}), with the symbolic engine, over one reachable set."""
    from pnc.analysis.engines import symbolic

    check_arc_kinds(net, "symbolic")
    return symbolic.answer_all(net, predicates, weights, budget or Budget(), progress=_callback(progress))


def upper_bound(net: Net, weights: dict[str, int], budget: Budget | None = None, engine: str = "auto") -> BoundResult:
    """max over reachable M of sum(weights[p] * M(p))."""
    engine = check_engine(engine, net)
    budget = budget or Budget()
    started = time.perf_counter()
    if not answers(engine, BOUND):
        able = ", ".join(name for name, asked in QUESTIONS.items() if BOUND.question in asked)
        raise error(f"{refusal(engine, BOUND)}; use {able} or auto")
    if engine in ("auto", "explicit"):
        from pnc.analysis.engines import explicit

        found = explicit.upper_bound(net, weights, budget)
        if engine == "explicit" or found.value is not None:
            return found
    from pnc.analysis.engines import symbolic

    return symbolic.upper_bound(net, weights, _left(budget, started))
