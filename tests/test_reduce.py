"""Structural reductions (pnc.analysis.reduce): on random nets the reduced
net reaches the same markings as the original on the places the properties
read, every marking of the reduced net maps back to a firing sequence of the
original that replays and ends in the same marking on the kept places; the
rules refuse what they do not handle by name; and on MCC nets the answers
stay the published ones, with witnesses that replay on the original."""

from __future__ import annotations

from collections import deque

import numpy as np
import pytest
from conftest import MCC
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from test_reachability import nets

from pnc.analysis import reduce
from pnc.analysis.analyse import analyse_model
from pnc.analysis.engines import replay
from pnc.analysis.formulas import compile_formula
from pnc.frontend.mcc import read_properties
from pnc.frontend.pnml import read_pnml
from pnc.model import Model
from pnc.model.arcs import ArcKind
from pnc.model.net import Net, net_of
from pnc.model.properties import (
    BOUND,
    EF,
    Compare,
    Deadlock,
    Fireable,
    Linear,
    Property,
)

LIMIT = 2_000


def reachable(net: Net, limit: int = LIMIT):
    """marking -> a shortest firing sequence to it (None: more than `limit`)."""
    start = tuple(int(v) for v in net.m0)
    seen, queue = {start: ()}, deque([start])
    while queue:
        marking = queue.popleft()
        for t in np.flatnonzero(net.fireable(np.array(marking))):
            after = tuple(int(v) for v in net.fire(np.array(marking), t))
            if after not in seen:
                if len(seen) >= limit:
                    return None
                seen[after] = seen[marking] + (net.transitions[t],)
                queue.append(after)
    return seen


def seen_by(net: Net, markings, places, transitions) -> set:
    """What the properties can tell of each marking: the visible places'
    tokens and which visible transitions are enabled."""
    p = [net.index_of_place(name) for name in places]
    t = [net.index_of_transition(name) for name in transitions]
    return {(tuple(m[i] for i in p), tuple(bool(x) for x in net.enabled(np.array(m))[t])) for m in markings}


@st.composite
def asked(draw, net: Net) -> list[Property]:
    """A bound on some places, a fireable of some transitions, maybe a deadlock."""
    places = draw(st.lists(st.sampled_from(net.places), max_size=2, unique=True))
    transitions = draw(st.lists(st.sampled_from(net.transitions), max_size=2, unique=True))
    found = [Property("b", "bound", places=tuple(places))] if places else []
    if transitions:
        found.append(Property("f", "EF", Fireable(tuple(transitions))))
    if draw(st.booleans()):
        found.append(Property("d", "EF", Deadlock()))
    return found


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_the_reduced_net_shows_the_properties_what_the_original_shows(data):
    net = data.draw(nets(max_places=6, max_transitions=6))
    net = Net.build(net.name, net.places, net.transitions, net.pre, net.post, net.inhibit, None, net.m0)
    properties = data.draw(asked(net))
    reduction = reduce.for_properties(net, properties)
    big, small = reachable(net), reachable(reduction.net)
    assume(big is not None and small is not None)
    places, transitions = reduce.visible(net, properties)
    assert seen_by(net, big, places, transitions) == seen_by(reduction.net, small, places, transitions)
    if any(p.kind is EF and isinstance(p.formula, Deadlock) for p in properties):
        dead = [m for m in big if not net.enabled(np.array(m)).any()]
        dead_small = [m for m in small if not reduction.net.enabled(np.array(m)).any()]
        assert bool(dead) == bool(dead_small)
    kept = [net.index_of_place(p) for p in reduction.net.places]
    for marking, trace in small.items():  # every reduced run is a run of the original, to the same marking
        assert tuple(int(v) for v in replay(net, reduction.trace(trace))[kept]) == marking


@st.composite
def sparse_nets(draw, max_places=7, max_transitions=6) -> Net:
    """Nets whose transitions read and write one or two places each (weights
    1 and 2, an inhibitor arc now and then): the shapes of sequences, forks
    and copies where the agglomerations and implicit places apply."""
    n_p, n_t = draw(st.integers(2, max_places)), draw(st.integers(1, max_transitions))
    pre, post, inhibit = (np.zeros((n_t, n_p), np.int64) for _ in range(3))
    for t in range(n_t):
        for matrix in (pre, post):
            for p in draw(st.lists(st.integers(0, n_p - 1), min_size=1, max_size=draw(st.integers(1, 2)), unique=True)):
                matrix[t, p] = draw(st.sampled_from((1, 1, 1, 2)))
        if draw(st.integers(0, 5)) == 0:
            inhibit[t, draw(st.integers(0, n_p - 1))] = draw(st.integers(1, 2))
    m0 = np.array(draw(st.lists(st.sampled_from((0, 0, 1, 2)), min_size=n_p, max_size=n_p)))
    return Net.build("sparse", [f"p{i}" for i in range(n_p)], [f"t{i}" for i in range(n_t)], pre, post, inhibit,
                     None, m0)


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_agglomerations_and_implicit_places_keep_what_the_properties_see(data):
    """The same check on sparse nets, where every rule applies now and then;
    and, whatever is asked, a deadlock is reachable in one net if and only if
    in the other."""
    net = data.draw(sparse_nets())
    properties = [Property("b", "bound", places=(data.draw(st.sampled_from(net.places)),))]
    if data.draw(st.integers(0, 3)) == 0:
        properties += data.draw(asked(net))
    reduction = reduce.for_properties(net, properties)
    big, small = reachable(net), reachable(reduction.net)
    assume(big is not None and small is not None)
    places, transitions = reduce.visible(net, properties)
    assert seen_by(net, big, places, transitions) == seen_by(reduction.net, small, places, transitions)
    dead = any(not net.enabled(np.array(m)).any() for m in big)
    assert dead == any(not reduction.net.enabled(np.array(m)).any() for m in small)
    kept = [net.index_of_place(p) for p in reduction.net.places]
    for marking, trace in small.items():
        assert tuple(int(v) for v in replay(net, reduction.trace(trace))[kept]) == marking


def test_a_transition_waits_for_its_consumers_and_its_witness_replays():
    """Pre-agglomeration: `go` moves a token from idle (read by go alone) to
    busy (filled by go alone); busy's consumers a and b become go;a and go;b."""
    places = ["idle", "busy", "left", "right"]
    pre = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 1, 0, 0]])
    post = np.array([[0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    net = Net.build("pre", places, ["go", "a", "b"], pre, post, m0=np.array([2, 0, 0, 0]))
    properties = [Property("b", "bound", places=("left",))]
    reduction = reduce.for_properties(net, properties)
    assert reduction.applied["pre-agglomerations"] == 1
    assert reduction.net.transitions == ("go.a", "go.b") and "busy" not in reduction.net.places
    assert reduction.trace(("go.b", "go.a")) == ("go", "b", "go", "a")
    assert tuple(replay(net, reduction.trace(("go.b", "go.a")))) == (0, 0, 1, 1)
    # a formula reading idle keeps go where it is, and so does one that asks for deadlocks
    reading = [Property("i", "EF", Compare(">=", Linear.of([("idle", 1)]), Linear((), 1)))]
    assert "pre-agglomerations" not in reduce.for_properties(net, reading).applied
    asking = [*properties, Property("d", "EF", Deadlock())]
    assert "pre-agglomerations" not in reduce.for_properties(net, asking).applied


def test_an_implicit_place_goes_and_a_needed_one_stays():
    """`mutex` and `free` both guard `enter`, which takes 2 tokens of mutex
    and 1 of free; mutex = 2 free + 1 is an invariant, so mutex holds 3
    tokens whenever free holds one: mutex is implicit (y = 2 on free).  With
    1 token in mutex at m0 it is the one that disables `enter`: not
    implicit, it stays."""
    places = ["free", "busy", "mutex"]
    pre = np.array([[1, 0, 2], [0, 1, 0]])
    post = np.array([[0, 1, 0], [1, 0, 2]])
    properties = [Property("b", "bound", places=("busy",))]

    def reduced(m0):
        return reduce.for_properties(Net.build("imp", places, ["enter", "leave"], pre, post, m0=np.array(m0)),
                                     properties)

    kept = reduced([1, 0, 3])
    assert kept.applied == {"implicit places": 1} and kept.net.places == ("free", "busy")
    assert "mutex" in reduced([1, 0, 1]).net.places  # (there free is the implicit one: enter never fires)
    # an inhibitor arc on the place would be lost with it: never a candidate
    inhibit = np.zeros_like(pre)
    inhibit[1, 2] = 4
    guarded = Net.build("imp", places, ["enter", "leave"], pre, post, inhibit, m0=np.array([1, 0, 3]))
    assert "mutex" in reduce.for_properties(guarded, properties).net.places


def test_exact_rules_keep_the_state_count():
    """Dead transitions, empty, constant and parallel places, duplicate
    transitions: the markings stay the same, one for one."""
    places = ["a", "b", "copy", "never", "lock"]
    # t0: a -> b (and copy -> copy's twin arcs), t1: b -> a, t1bis: same as t1, tDead: never -> a, tLock: lock -o
    pre = np.array([[1, 0, 1, 0, 0], [0, 1, 0, 0, 0], [0, 1, 0, 0, 0], [0, 0, 0, 1, 0], [0, 0, 0, 0, 0]])
    post = np.array([[0, 1, 0, 0, 0], [1, 0, 1, 0, 0], [1, 0, 1, 0, 0], [1, 0, 0, 0, 0], [0, 0, 0, 0, 0]])
    inhibit = np.zeros_like(pre)
    inhibit[4, 4] = 1  # tLock is never enabled: lock always holds its token
    net = Net.build("exact", places, ["t0", "t1", "t1bis", "tDead", "tLock"], pre, post, inhibit,
                    m0=np.array([1, 0, 2, 0, 1]))
    properties = [Property("b", "bound", places=("a", "b"))]
    reduction = reduce.for_properties(net, properties)
    assert reduction.net.places == ("a", "b") and reduction.net.transitions == ("t0", "t1")
    assert set(reduction.applied) == {"dead transitions", "empty places", "constant places", "parallel places",
                                      "duplicate transitions"}
    assert len(reachable(net)) == len(reachable(reduction.net)) == 2


def test_a_sequence_is_fused_and_its_witness_replays_on_the_original():
    """start -> [t1] -> mid -> [t2] -> end: mid is fused away; the trace of
    the fused transition is t1, t2."""
    pre = np.array([[1, 0, 0], [0, 1, 0]])
    post = np.array([[0, 1, 0], [0, 0, 1]])
    net = Net.build("seq", ["start", "mid", "end"], ["t1", "t2"], pre, post, m0=np.array([1, 0, 0]))
    properties = [Property("b", "bound", places=("start",))]
    reduction = reduce.for_properties(net, properties)
    assert reduction.applied["sequence fusions"] == 1 and "mid" not in reduction.net.places
    (fused,) = reduction.net.transitions
    assert reduction.trace((fused,)) == ("t1", "t2")
    # a formula that reads `end` keeps t2's outputs visible: nothing is fused
    reading = [Property("e", "EF", Compare(">=", Linear.of([("end", 1)]), Linear()))]
    assert "sequence fusions" not in reduce.for_properties(net, reading).applied
    # nor where a formula asks for deadlocks
    assert "sequence fusions" not in reduce.for_properties(net, [*properties, Property("d", "EF", Deadlock())]).applied


def test_the_rules_refuse_reset_arcs_and_priorities_by_name():
    net = Net.build("n", ["p"], ["t"], np.array([[1]]), np.array([[0]]), m0=np.array([1]))
    assert reduce.refusal(net) is None
    object.__setattr__(net.compiled, "kinds", net.compiled.kinds | {ArcKind.RESET})
    assert reduce.refusal(net) == "the structural reductions do not handle reset arcs"
    assert reduce.for_properties(net, []) is None
    ranked = Net.build("n", ["p"], ["t"], np.array([[1]]), np.array([[0]]), priority=np.array([1]), m0=np.array([1]))
    assert "priorities" in reduce.refusal(ranked)


def _published(name: str) -> dict:
    answers = {}
    for short in ("RC", "RF", "UB"):
        for line in (MCC / "oracles" / f"{name}-{short}.out").read_text().splitlines():
            if line.startswith("FORMULA "):
                _, ident, value, *_ = line.split()
                answers[ident] = value == "TRUE" if value in ("TRUE", "FALSE") else int(value)
    return answers


@pytest.mark.parametrize("name", ["NeoElection-PT-2", "Railroad-PT-005", "IBM703-PT-none"])
def test_mcc_answers_on_the_reduced_net_are_published_and_their_witnesses_replay(name):
    model = read_pnml(MCC / f"{name}.pnml")
    properties = []
    for examination in ("ReachabilityCardinality", "ReachabilityFireability", "UpperBounds"):
        properties += read_properties(MCC / "properties" / name / f"{examination}.xml", model)
    (result,) = analyse_model(Model(**{**model.__dict__, "properties": tuple(properties)}),
                              properties_only=True).results
    assert result.reduction and result.reduction.startswith(reduce.METHOD)
    assert {r.id: r.value for r in result.properties} == _published(name)
    net = net_of(model)
    by_name = {p.name: p for p in properties}
    for answer in result.properties:
        if answer.witness is None or answer.kind is BOUND:
            continue
        end = replay(net, answer.witness)  # raises if a step is not fireable on the original
        holds = compile_formula(by_name[answer.id].formula, net).holds(end[:, None], net.fireable(end)[None, :])[0]
        assert holds == (answer.kind is EF)  # EF true: the witness ends where φ holds; AG false: where it fails


def test_formulas_fold_what_holds_in_every_run():
    """tDead never fires (its input is never marked), `lock` never changes:
    fireable(tDead) is false, tokens(lock) is 1, and the constants fold."""
    from pnc.analysis import simplify
    from pnc.frontend.load import load_text
    from pnc.model.properties import And, Not, Or, Truth

    model = load_text("""
module m { places a, b, never, lock; transitions t0, t1, tDead; arcs { a -> t0 -> b; b -> t1 -> a; never -> tDead -> a; } }
dynamics { m0 = { a: 1, lock: 1 }; }
property x: EF fireable(tDead);
""", "fold.pn").model
    net = net_of(model)
    lock = Compare("==", Linear.of([("lock", 1)]), Linear((), 1))
    a_tokens = Compare(">=", Linear.of([("a", 1), ("never", 3)]), Linear((), 1))
    asked = [Property("x", "EF", Fireable(("tDead",))), Property("y", "AG", Or((lock, a_tokens))),
             Property("z", "EF", And((Not(Fireable(("tDead",))), a_tokens)))]
    x, y, z = simplify.simplified(net, asked)
    assert x.formula == Truth(False) and y.formula == Truth(True)
    assert z.formula == Compare(">=", Linear.of([("a", 1)]), Linear((), 1))
    (result,) = analyse_model(model, properties_only=True).results
    (answer,) = result.properties
    assert answer.value is False and answer.method == simplify.METHOD
    assert answer.formula == model.properties[0].text()  # the answer shows the formula that was asked
    from pnc.analysis.results import Report
    from pnc.reports.verdicts import render

    assert "proven by simplifying the formula" in render(Report("0", "fold", (result,)), "text")
