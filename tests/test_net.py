"""The flat net and its firing rule (pnc/model/net.py)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pnc.analysis.reachability import enabling_matrix
from pnc.model import Arc, Dynamics, Model, Place, Transition
from pnc.model import arcs as arcs_rule
from pnc.model.arcs import ARC_RULES, ArcKind
from pnc.model.net import enabled_batch, net_of, priority_filter


def _model(arcs, m0=(), priorities=()):
    places = tuple(Place(n) for n in ("p", "q"))
    transitions = tuple(Transition(n) for n in ("t", "u"))
    return Model("m", (), places, transitions, tuple(arcs), dynamics=Dynamics(m0=m0, priorities=priorities))


def test_enabling_needs_every_input_and_respects_inhibitors():
    net = net_of(_model([Arc("p", "t", 2), Arc("t", "q"), Arc("q", "u", 1, kind=ArcKind.INHIBITOR), Arc("p", "u")]))
    markings = np.array([[0, 0], [1, 0], [2, 0], [2, 1], [1, 1]])
    assert enabled_batch(net, markings).tolist() == [
        [False, False], [False, True], [True, True], [True, False], [False, False]]
    assert net.fire(np.array([2, 0]), 0).tolist() == [0, 1]


def test_two_inhibitor_arcs_from_one_place_hold_below_the_smaller_weight():
    inhibitor = ArcKind.INHIBITOR
    net = net_of(_model([Arc("p", "t", 3, kind=inhibitor), Arc("p", "t", 2, kind=inhibitor), Arc("t", "q")]))
    assert net.inhibit[0, 0] == 2
    assert enabled_batch(net, np.array([[1, 0], [2, 0]]))[:, 0].tolist() == [True, False]


def test_parallel_arcs_add_up():
    net = net_of(_model([Arc("p", "t"), Arc("p", "t"), Arc("t", "q")]))
    assert net.pre[0, 0] == 2


def test_priority_filter_keeps_only_the_highest_enabled_level():
    net = net_of(_model([Arc("p", "t"), Arc("p", "u")], m0=(("p", 1),), priorities=(("u", 2),)))
    enabled = enabled_batch(net, net.m0[None, :])
    assert enabled.tolist() == [[True, True]]
    assert priority_filter(net, enabled).tolist() == [[False, True]]
    assert net.fireable(net.m0).tolist() == [False, True]


def _declared_arcs(net, t):
    """Transition t's input arcs and output arcs as `pnc.model.arcs` states them."""
    inputs = [(kind, int(p), int(matrix[t, p])) for kind, matrix in net.inputs.items() for p in np.flatnonzero(matrix[t])]
    return inputs, [(int(p), int(net.post[t, p])) for p in np.flatnonzero(net.post[t])]


_ARCS = st.lists(st.tuples(st.integers(0, 2), st.integers(0, 2), st.integers(1, 3),
                           st.sampled_from(sorted(ARC_RULES, key=lambda k: k.value)), st.booleans()), max_size=10)
_MARKINGS = st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3), st.integers(0, 3)), min_size=1, max_size=6)


def _random_model(arcs) -> tuple[Model, list[Arc]]:
    """Three places and three transitions with the drawn arcs (place, transition, weight, kind, into t)."""
    places, transitions = ("p0", "p1", "p2"), ("t0", "t1", "t2")
    model_arcs = [Arc(places[p], transitions[t], w if ARC_RULES[kind].weighted else 1, kind)
                  if into or kind is not ArcKind.NORMAL else Arc(transitions[t], places[p], w)
                  for p, t, w, kind, into in arcs]
    model = Model("m", (), tuple(Place(n) for n in places), tuple(Transition(n) for n in transitions),
                  tuple(model_arcs))
    return model, model_arcs


@settings(max_examples=60, deadline=None)
@given(_ARCS, _MARKINGS)
def test_the_matrix_rule_and_the_explorers_rule_are_the_declared_one(arcs, markings):
    """net_of merges repeated arcs as ArcRule.merge says, and enabled_batch,
    Net.fire and the explorer's EnablingRule agree with arcs.enabled/fire."""
    model, model_arcs = _random_model(arcs)
    places, transitions = [p.name for p in model.places], [t.name for t in model.transitions]
    net = net_of(model)
    for t, name in enumerate(transitions):
        merged: dict = {}
        for arc in (a for a in model_arcs if a.target == name):
            key = (arc.kind, places.index(arc.source))
            merged[key] = ARC_RULES[arc.kind].merge(merged[key], arc.weight) if key in merged else arc.weight
        assert sorted(_declared_arcs(net, t)[0], key=str) == sorted(((k, p, w) for (k, p), w in merged.items()),
                                                                    key=str)
    markings = np.array(markings, np.int64)
    expected = [[arcs_rule.enabled(m, _declared_arcs(net, t)[0]) for t in range(3)] for m in markings.tolist()]
    assert enabled_batch(net, markings).tolist() == expected
    assert enabling_matrix(net, markings).tolist() == expected
    for m in markings:
        for t in np.flatnonzero(net.enabled(m)):
            assert net.fire(m, int(t)).tolist() == arcs_rule.fire(m.tolist(), *_declared_arcs(net, int(t)))


@settings(max_examples=60, deadline=None)
@given(_ARCS, _MARKINGS)
def test_the_questions_about_the_structure_follow_the_declared_rule(arcs, markings):
    """Net.touched, moves, may_change and linear, which the analyses ask
    instead of naming a kind, agree with the arcs and with arcs.fire: a
    firing changes only places it may change, takes only where it moves
    tokens, and a linear net's firing is m + incidence."""
    model, model_arcs = _random_model(arcs)
    net = net_of(model)
    for t, name in enumerate(t.name for t in model.transitions):
        joined = {p for p, place in enumerate(model.places) for a in model_arcs
                  if {a.source, a.target} == {name, place.name}}
        assert set(np.flatnonzero(net.touched[t]).tolist()) == joined
    for m in np.array(markings, np.int64):
        for t in np.flatnonzero(net.enabled(m)):
            inputs, outputs = _declared_arcs(net, int(t))
            after = np.array(arcs_rule.fire(m.tolist(), inputs, outputs))
            assert not ((after != m) & ~net.may_change[t]).any()
            taken = np.array(arcs_rule.fire(m.tolist(), inputs, []))
            assert not ((taken != m) & ~net.moves[t]).any()
            if net.linear:
                assert after.tolist() == (m + net.incidence[t]).tolist()
    assert net.linear == all(ARC_RULES[kind].linear for kind in net.compiled.kinds)


def test_the_compiled_form_holds_each_kind_of_arc_once_in_csr():
    net = net_of(_model([Arc("p", "t", 2), Arc("q", "t", 3, kind=ArcKind.INHIBITOR), Arc("t", "q"),
                         Arc("p", "u"), Arc("u", "p")]))
    compiled = net.compiled
    assert compiled.kinds == {ArcKind.NORMAL, ArcKind.INHIBITOR}
    assert compiled.input_arcs(0) == [(ArcKind.NORMAL, 0, 2), (ArcKind.INHIBITOR, 1, 3)]
    assert compiled.input_arcs(1) == [(ArcKind.NORMAL, 0, 1)]
    assert compiled.post.row(0) == [(1, 1)] and compiled.post.row(1) == [(0, 1)]
    assert compiled.change.row(0) == [(0, -2), (1, 1)] and compiled.change.row(1) == []
    assert compiled.inputs[ArcKind.INHIBITOR].ptr.tolist() == [0, 1, 1]
    assert net_of(_model([Arc("p", "t")])).compiled.kinds == {ArcKind.NORMAL}
