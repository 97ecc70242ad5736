"""Every engine against the explicit one on random nets, through the one
interface (pnc.analysis.engines): the same counts, bounds, deadlocks,
liveness and search answers, and witnesses that replay on the full net."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pnc.analysis.coverability import karp_miller
from pnc.analysis.engines import Budget, explore, replay, search, search_all, upper_bound
from pnc.analysis.engines.base import MarkingView
from pnc.model import arcs as arc_rule
from pnc.model.arcs import ArcKind
from pnc.model.net import Net

# bounded by states alone: a verdict must not depend on how loaded the machine is
BUDGET = Budget(max_states=3000)


@st.composite
def nets(draw, max_places=5, max_transitions=5, max_weight=2, inhibitors=True, priorities=False, resets=False):
    """Random P/T nets (inhibitor arcs; priorities, the classical filter, and reset arcs only when
    asked: POR refuses priorities, and only some engines implement reset arcs)."""
    n_p = draw(st.integers(1, max_places))
    n_t = draw(st.integers(1, max_transitions))
    row = st.lists(st.integers(0, max_weight), min_size=n_p, max_size=n_p)
    matrix = st.lists(row, min_size=n_t, max_size=n_t)
    pre, post = np.array(draw(matrix)), np.array(draw(matrix))
    inhibit = np.array(draw(matrix)) * np.array(draw(st.lists(st.lists(st.booleans(), min_size=n_p, max_size=n_p),
                                                              min_size=n_t, max_size=n_t)))
    inhibit = inhibit if inhibitors and draw(st.booleans()) else np.zeros_like(inhibit)
    m0 = np.array(draw(st.lists(st.integers(0, 3), min_size=n_p, max_size=n_p)))
    priority = np.array(draw(st.lists(st.integers(0, 2), min_size=n_t, max_size=n_t))) if priorities else None
    reset = np.array(draw(st.lists(st.lists(st.integers(0, 3).map(lambda x: x == 0), min_size=n_p, max_size=n_p),
                                   min_size=n_t, max_size=n_t))) if resets else None
    return Net.build("random", [f"p{i}" for i in range(n_p)], [f"t{i}" for i in range(n_t)],
                     pre, post, inhibit, priority, m0, reset=reset)


def _dead(net: Net, marking_dict) -> bool:
    marking = np.array([marking_dict.get(p, 0) for p in net.places])
    return not net.fireable(marking).any()


def _replays_to(net: Net, found) -> None:
    end = replay(net, found.trace)
    assert {p: int(v) for p, v in zip(net.places, end) if v} == found.marking


@settings(max_examples=60, deadline=None)
@given(nets())
def test_symbolic_equals_explicit(net):
    _symbolic_is_explicit(net)


@settings(max_examples=40, deadline=None)
@given(nets(priorities=True))
def test_symbolic_equals_explicit_under_the_priority_filter(net):
    _symbolic_is_explicit(net)


@settings(max_examples=60, deadline=None)
@given(nets(max_weight=3))
def test_saturation_and_chaining_each_equal_explicit(net):
    """The symbolic engine's two ways to its reachable set (`auto` and
    --engine symbolic pick by symbolic.method_for), each on the same nets."""
    _symbolic_is_explicit(net, "saturation")
    _symbolic_is_explicit(net, "chaining")


def _symbolic_is_explicit(net, method=None):
    from pnc.analysis.engines import symbolic

    reference = explore(net, BUDGET, "explicit")
    assume(reference.complete)  # unbounded or too big for the reference: nothing to compare
    found = explore(net, BUDGET, "symbolic") if method is None else symbolic.explore(net, BUDGET, method=method)
    assert found.complete and found.engine == "symbolic"
    assert (found.states, found.edges, found.max_token_sum) == (reference.states, reference.edges,
                                                                reference.max_token_sum)
    assert found.bounds == reference.bounds
    assert (found.deadlock_free, found.n_deadlocks) == (reference.deadlock_free, reference.n_deadlocks)
    assert set(found.dead_transitions) == set(reference.dead_transitions)
    assert set(found.live_transitions) == set(reference.live_transitions)
    assert (found.reversible, found.home_marking) == (reference.reversible, reference.home_marking)
    for dead in found.deadlocks:
        _replays_to(net, dead)
        assert _dead(net, dead.marking)


@settings(max_examples=60, deadline=None)
@given(nets(max_places=6, max_transitions=6))
def test_stubborn_sets_keep_every_deadlock(net):
    reference = explore(net, BUDGET, "explicit", max_deadlocks=10_000)
    assume(reference.complete)
    reduced = explore(net, BUDGET, "por", max_deadlocks=10_000)
    assert reduced.complete and reduced.reduction and reduced.explored <= reference.states
    assert reduced.deadlock_free == reference.deadlock_free
    assert {tuple(sorted(d.marking.items())) for d in reduced.deadlocks} == \
        {tuple(sorted(d.marking.items())) for d in reference.deadlocks}
    for dead in reduced.deadlocks:
        _replays_to(net, dead)


class AtLeast:
    """A tiny predicate of the interface's protocol: M(place) >= k, or t fireable."""

    def __init__(self, place=None, k=0, transition=None):
        self.place, self.k, self.transition = place, k, transition
        self.places = frozenset([place] if place else [])
        self.transitions = frozenset([transition] if transition else [])

    def evaluate(self, view: MarkingView) -> np.ndarray:
        if self.transition:
            return view.fireable(self.transition)
        return view.tokens(self.place) >= self.k

    def symbolic(self, atoms):
        if self.transition:
            return atoms.fireable(self.transition)
        return atoms.linear({self.place: 1}, ">=", self.k)

    def holds(self, net: Net, marking: dict) -> bool:
        m = np.array([marking.get(p, 0) for p in net.places])
        if self.transition:
            return bool(net.fireable(m)[net.index_of_transition(self.transition)])
        return m[net.index_of_place(self.place)] >= self.k


@settings(max_examples=60, deadline=None)
@given(nets(), st.integers(0, 5), st.integers(0, 4), st.booleans())
def test_search_agrees_on_every_engine(net, which, k, by_transition):
    reference = explore(net, BUDGET, "explicit")
    assume(reference.complete)
    predicate = AtLeast(transition=net.transitions[which % len(net.transitions)]) if by_transition \
        else AtLeast(net.places[which % len(net.places)], k)
    if by_transition:
        expected = predicate.transition not in reference.dead_transitions
    else:
        expected = reference.bounds[predicate.place] >= k
    answers = [search(net, predicate, BUDGET, engine) for engine in ("explicit", "symbolic", "por")]
    answers += search_all(net, [predicate, AtLeast(net.places[0], 0)], BUDGET)[:1]  # one fixpoint, many predicates
    for answer in answers:
        assert answer.found is expected, answer.engine
        if expected:
            _replays_to(net, answer.witness)
            assert predicate.holds(net, answer.witness.marking)


@settings(max_examples=40, deadline=None)
@given(nets(), st.lists(st.integers(0, 2), min_size=6, max_size=6))
def test_upper_bounds_agree(net, weights):
    reference = explore(net, BUDGET, "explicit")
    assume(reference.complete)
    w = {p: weights[i] for i, p in enumerate(net.places)}
    markings = reference.space.markings(np.arange(reference.states))
    expected = int((markings @ np.array([w[p] for p in net.places])).max())
    assert upper_bound(net, w, BUDGET, "explicit").value == expected
    assert upper_bound(net, w, BUDGET, "symbolic").value == expected


def test_counts_beyond_int64_are_exact():
    # 40 independent two-place toggles: 2**40 markings; 70 of them: beyond int64
    k = 70
    found = explore(_toggles(k), Budget(max_states=1000), "auto")
    assert found.engine == "symbolic" and found.states == 2 ** k and isinstance(found.states, int)
    assert found.edges == k * 2 ** k and found.deadlock_free is True and found.reversible is True


def test_an_unknown_engine_is_a_clear_error():
    from pnc.errors import PncError

    net = Net.build("one", ["p"], ["t"], [[1]], [[1]], m0=np.array([1]))
    with pytest.raises(PncError, match="unknown engine 'symbolc'"):
        explore(net, BUDGET, "symbolc")


def test_deep_chains_and_long_buffers_are_explored_completely():
    """The shapes that made the covering search quadratic (issue 10): a
    10,001-level chain and a buffer of capacity 2,000; bench/reachability.py
    --targets times them."""
    chain = Net.build("chain", ["pA", "pB"], ["tMove"], [[3, 0]], [[0, 3]], m0=np.array([30000, 0]))
    found = explore(chain, Budget(), "explicit")
    assert (found.states, found.bounds, found.n_deadlocks) == (10_001, {"pA": 30000, "pB": 30000}, 1)
    assert len(found.deadlocks[0].trace) == 10_000
    # places pProdIdle, pFree, pBuf, pConsIdle; transitions tProduce, tConsume
    buffer = Net.build("pc", ["pProdIdle", "pFree", "pBuf", "pConsIdle"], ["tProduce", "tConsume"],
                       [[1, 1, 0, 0], [0, 0, 1, 1]], [[1, 0, 1, 0], [0, 1, 0, 1]], m0=np.array([1, 2000, 0, 1]))
    found = explore(buffer, Budget(), "explicit")
    assert found.states == 2001 and found.bounds["pBuf"] == 2000 and found.reversible is True


def _cycle(tokens: int) -> Net:
    """Issue 21's net: two places, two transitions, `tokens` tokens going round."""
    return Net.build("cycle", ["pIdle", "pBusy"], ["tStart", "tStop"], np.array([[1, 0], [0, 1]]),
                     np.array([[0, 1], [1, 0]]), m0=np.array([tokens, 0]))


def test_the_symbolic_engine_keeps_its_time_budget_within_one_transitions_turns():
    """A place of a million tokens is a million turns of one transition's
    fixpoint; the budget is checked in that loop too (it hung auto)."""
    from pnc.analysis.engines import symbolic

    found = symbolic.explore(_cycle(1_000_000), Budget(seconds=0.0))
    assert (found.complete, found.stop_reason) == (False, "time")


@pytest.mark.parametrize("method", ["chaining", "saturation"])
def test_the_symbolic_engine_stops_at_its_work_budget_the_same_way_every_time(method):
    """Work, not seconds: a budget too small stops at "work", and a run's work is
    counted from what it builds, so two runs spend exactly the same and a budget
    of exactly that finishes (on any machine, under any load)."""
    from pnc.analysis.engines import symbolic

    assert symbolic.explore(_cycle(1_000_000), Budget(work=1_000), method=method).stop_reason == "work"
    net = _cycle(300)
    first, again = (symbolic.explore(net, Budget(), method=method) for _ in range(2))
    assert first.complete and first.states == 301 and first.work == again.work > 0
    exact = symbolic.explore(net, Budget(work=first.work), method=method)
    assert (exact.complete, exact.work, exact.live_transitions) == (True, first.work, first.live_transitions)
    # one unit less: the last part (the liveness search) runs out, and says so by not answering
    short = symbolic.explore(net, Budget(work=first.work - 1), method=method)
    assert (short.complete, short.stop_reason) == (False, "work") or \
        (short.complete, short.live_transitions, short.states) == (True, None, 301)


def test_saturation_counts_a_place_of_many_tokens_exactly():
    """A million tokens going round: one MDD node of a million arcs, where
    binary counters fire one token per image (the test above)."""
    from pnc.analysis.engines import symbolic

    found = symbolic.explore(_cycle(200_000), Budget(), method="saturation")
    assert (found.complete, found.states, found.edges, found.bounds) == (True, 200_001, 400_000,
                                                                          {"pIdle": 200_000, "pBusy": 200_000})
    assert found.reversible is True and set(found.live_transitions) == {"tStart", "tStop"}


def test_auto_is_a_portfolio_whose_rounds_grow_until_one_engine_finishes(monkeypatch):
    """Budgets by states and work, not by the clock: a symbolic round of no
    work fails, and the explicit rounds grow 8-fold until one is complete."""
    from pnc.analysis import engines

    monkeypatch.setattr(engines, "AUTO_PROBE_STATES", 100)
    monkeypatch.setattr(engines, "AUTO_FIRST_SYMBOLIC_WORK", 0)
    monkeypatch.setattr(engines, "AUTO_EARLY_SYMBOLIC_WORK", 0)
    rounds = []
    real = engines._symbolic_round
    monkeypatch.setattr(engines, "_symbolic_round", lambda *a: rounds.append(a[3]) or real(*a))
    found = explore(_cycle(5_000), Budget(max_states=100_000))
    assert (found.engine, found.complete, found.states) == ("explicit", True, 5_001)
    # after the 100- and the 800-state rounds; then the early one, as the 6,400-state round's search in
    # numpy runs out of its work (this cycle is 5,001 levels deep, levels.LEVEL_PRICE each), and that
    # round again finishes, compiled
    assert rounds == [0, 0, 0]


def _toggles(k: int) -> Net:
    """k independent two-place toggles: 2**k markings on a net of 2k places and 2k transitions."""
    pre = np.zeros((2 * k, 2 * k), np.int64)
    post = np.zeros_like(pre)
    for i in range(k):
        pre[2 * i, 2 * i] = post[2 * i, 2 * i + 1] = 1
        pre[2 * i + 1, 2 * i + 1] = post[2 * i + 1, 2 * i] = 1
    return Net.build("toggles", [f"p{i}" for i in range(2 * k)], [f"t{i}" for i in range(2 * k)], pre, post,
                     m0=np.array([1, 0] * k))


def test_auto_asks_the_decision_diagrams_before_it_loads_the_compiled_kernels(monkeypatch):
    """4,096 markings, past the explicit engine's first round (the search in numpy, its budget made
    small here): the symbolic engine answers without numba; where it does not within its work, the
    explicit round runs again, compiled, and gives the same facts."""
    from pnc.analysis import engines, jit, levels

    def no_numba(*_):
        raise AssertionError("the compiled kernels were loaded")

    monkeypatch.setattr(levels, "LEVEL_WORK", 2_000)
    monkeypatch.setattr(jit, "is_compiled", lambda module: False)
    with monkeypatch.context() as patched:
        patched.setattr(jit, "compiled", no_numba)
        early = explore(_toggles(12), Budget())
    assert (early.engine, early.complete, early.states) == ("symbolic", True, 4096)
    assert engines.EARLY_NOTE in early.notes
    monkeypatch.setattr(engines, "AUTO_EARLY_SYMBOLIC_WORK", 0)
    compiled = explore(_toggles(12), Budget())
    assert (compiled.engine, compiled.complete, compiled.stop_reason) == ("explicit", True, None)
    for fact in ("states", "edges", "bounds", "max_token_sum", "deadlock_free", "reversible", "live_transitions"):
        assert getattr(early, fact) == getattr(compiled, fact), fact


def test_the_split_net_gets_auto_again_after_the_early_symbolic_round():
    """The timed analysis keeps to the engine that answered the atomic graph, unless that was the early
    round: the explicit engine has not had its budget there."""
    from pnc.analysis import engines
    from pnc.analysis.analyse import _timed_engine
    from pnc.analysis.engines.base import Exploration

    early = Exploration("symbolic", None, True, None, 4, notes=("2 chaining rounds", engines.EARLY_NOTE))
    later = Exploration("symbolic", None, True, None, 4, notes=("2 chaining rounds",))
    assert (_timed_engine("auto", early), _timed_engine("auto", later)) == ("auto", "symbolic")
    assert _timed_engine("explicit", early) == "explicit"


def _declared_reachability(net: Net, limit: int = 3000):
    """Breadth-first search by the declared rule alone (pnc.model.arcs), the
    oracle the engines derive their own forms from: (markings, edges, the
    transitions that fire somewhere), or None past `limit` markings."""
    compiled = net.compiled
    arcs = [(compiled.input_arcs(t), compiled.post.row(t)) for t in range(len(net.transitions))]
    start = tuple(int(v) for v in net.m0)
    seen, queue, edges, fired = {start}, [start], 0, set()
    while queue:
        marking = queue.pop()
        for t, (inputs, outputs) in enumerate(arcs):
            if arc_rule.enabled(marking, inputs):
                after = tuple(arc_rule.fire(marking, inputs, outputs))
                edges, fired = edges + 1, fired | {t}
                if after not in seen:
                    seen.add(after)
                    queue.append(after)
                    if len(seen) > limit:
                        return None
    return seen, edges, fired


@settings(max_examples=60, deadline=None)
@given(nets(resets=True))
def test_every_engine_follows_the_declared_firing_rule(net):
    """Every engine that declares the net's kinds of arc (base.ARC_KINDS)
    reaches exactly what the declared rule reaches, and every other refuses
    the net by the name of the kind; `auto` runs one that implements them.
    The POR engine gives no state counts: it is held to the deadlocks, here
    and above.  Karp-Miller, on the nets with normal arcs alone it takes,
    finds the same fireable transitions."""
    from pnc.analysis.engines import base
    from pnc.errors import PncError

    oracle = _declared_reachability(net)
    assume(oracle is not None)
    markings, edges, fired = oracle
    dead = sum(not any(arc_rule.enabled(m, net.compiled.input_arcs(t)) for t in range(len(net.transitions)))
               for m in markings)
    for engine, kinds in [*base.ARC_KINDS.items(), ("auto", None)]:
        missing = arc_rule.unsupported_kinds(net.compiled.kinds, kinds) if kinds else []
        if missing:
            with pytest.raises(PncError, match=f"the {engine} engine does not implement {missing[0]}"):
                explore(net, BUDGET, engine)
            continue
        found = explore(net, BUDGET, engine)
        assert found.complete and found.deadlock_free == (dead == 0)
        if found.engine != "por":  # a reduced graph gives no counts
            assert (found.states, found.edges) == (len(markings), edges)
            assert found.bounds == {p: max(m[i] for m in markings) for i, p in enumerate(net.places)}
            assert found.n_deadlocks == dead
    if net.compiled.kinds <= {ArcKind.NORMAL}:
        assert {t for t, ok in enumerate(karp_miller(net).fireable) if ok} == fired


def test_an_engine_refuses_a_kind_of_arc_it_does_not_implement_by_name(monkeypatch):
    from pnc.analysis.engines import base
    from pnc.errors import PncError

    net = Net.build("n", ["p"], ["t"], [[0]], [[1]], inhibit=[[2]])
    monkeypatch.setitem(base.ARC_KINDS, "symbolic", frozenset({ArcKind.NORMAL}))
    with pytest.raises(PncError, match="the symbolic engine does not implement inhibitor arcs"):
        explore(net, BUDGET, "symbolic")
    assert explore(net, BUDGET, "auto").engine == "explicit"  # auto keeps to the engines that take the net
    assert explore(net, BUDGET, "explicit").states == 3  # 0, 1, 2 tokens: t stops at 2


@pytest.mark.parametrize("n_transitions", [0, 1, 3])
@pytest.mark.parametrize("method", [None, "saturation", "chaining"])
def test_a_net_with_no_place_has_one_marking_in_every_engine(n_transitions, method):
    """A module of transitions with no arcs projects to a net with no place (the compositional timed
    proof builds such nets): one marking, dead exactly when there is no transition."""
    empty = np.zeros((n_transitions, 0), np.int64)
    net = Net.build("none", [], [f"t{i}" for i in range(n_transitions)], empty, empty, empty, m0=np.zeros(0, np.int64))
    from pnc.analysis.engines import symbolic

    for found in (explore(net, BUDGET, "explicit"), explore(net, BUDGET, "auto"),
                  explore(net, BUDGET, "symbolic") if method is None else symbolic.explore(net, BUDGET, method=method)):
        assert found.complete and (found.states, found.edges) == (1, n_transitions)
        assert (found.deadlock_free, found.dead_transitions, found.reversible) == (n_transitions > 0, (), True)
