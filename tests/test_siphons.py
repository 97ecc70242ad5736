"""pnc.analysis.siphons: deadlock-freedom from siphons and traps, held to the
explicit search on random nets, and its refusal of the arcs it does not handle."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from test_reachability import nets

from pnc.analysis import siphons
from pnc.analysis.reachability import explore
from pnc.model.net import Net


def _ordinary(net: Net) -> Net:
    """`net` with its input arcs of weight 1 and no inhibitor arc (outputs and priorities kept)."""
    return Net.build(net.name, net.places, net.transitions, np.minimum(net.pre, 1), net.post, None, net.priority,
                     net.m0)


@settings(max_examples=150, deadline=None)
@given(nets(max_places=5, max_transitions=5, max_weight=2))
def test_a_net_the_argument_calls_deadlock_free_has_no_reachable_dead_marking(net):
    net = _ordinary(net)
    if siphons.deadlock_free(net):
        space = explore(net, max_states=3_000)
        assert not len(space.dead_states)  # a dead marking found, even in a partial search, refutes it


@settings(max_examples=60, deadline=None)
@given(nets(max_places=5, max_transitions=5, max_weight=2))
def test_the_largest_trap_is_a_trap_and_holds_every_trap_inside_the_set(net):
    chosen = np.array([bool(i % 2) or i == 0 for i in range(len(net.places))])
    trap = siphons.largest_trap(net, chosen)
    takes, gives = net.pre > 0, net.post > 0
    assert not (trap & ~chosen).any()
    for t in range(len(net.transitions)):
        if (takes[t] & trap).any():
            assert (gives[t] & trap).any()  # what takes from the trap puts back into it


def test_a_marked_cycle_is_proved_and_a_net_that_stops_is_not():
    cycle = Net.build("cycle", ["a", "b"], ["t0", "t1"], np.array([[1, 0], [0, 1]]), np.array([[0, 1], [1, 0]]),
                      m0=np.array([1, 0]))
    assert siphons.deadlock_free(cycle)
    stops = Net.build("stops", ["a", "b"], ["t0"], np.array([[1, 0]]), np.array([[0, 1]]), m0=np.array([1, 0]))
    assert not siphons.deadlock_free(stops)
    empty = Net.build("empty", ["a", "b"], ["t0", "t1"], np.array([[1, 0], [0, 1]]), np.array([[0, 1], [1, 0]]),
                      m0=np.array([0, 0]))
    assert not siphons.deadlock_free(empty)  # its only trap is unmarked: dead at m0


def test_the_arcs_it_does_not_handle_are_refused_by_name():
    pre, post, m0 = np.array([[1, 0], [0, 1]]), np.array([[0, 1], [1, 0]]), np.array([1, 0])
    inhibited = Net.build("i", ["a", "b"], ["t0", "t1"], pre, post, np.array([[0, 1], [0, 0]]), None, m0)
    assert siphons.refusal(inhibited) == "the siphon-trap argument does not handle inhibitor arcs"
    assert not siphons.deadlock_free(inhibited)
    weighted = Net.build("w", ["a", "b"], ["t0", "t1"], pre * 2, post * 2, m0=m0 * 2)
    assert siphons.refusal(weighted) == "the siphon-trap argument does not handle input arcs of weight above 1"
    assert not siphons.deadlock_free(weighted)


# A token goes round p0 .. p6; each step reads the pump c and gives two back, so c grows without bound:
# neither the search nor the state equation's deadlock programme (c has no bound; the formula's normal
# form has 2^7 conjuncts) decides, while every set meeting each preset holds a marked trap ({c} or the ring).
PUMP = "module m { places c, " + ", ".join(f"p{i}" for i in range(7)) + "; transitions " + \
    ", ".join(f"t{i}" for i in range(7)) + "; arcs { " + \
    " ".join(f"p{i} -> t{i} -> p{(i + 1) % 7}; c -> t{i} -> c * 2;" for i in range(7)) + " } }" \
    " dynamics { m0 = { p0: 1, c: 1 }; } property stuck: EF deadlock; property moving: AG not deadlock;"


def test_an_unbounded_net_the_search_cannot_finish_is_proved_deadlock_free():
    """PUMP: decided by siphons and traps, with --properties-only (on the net
    as it is) and in a full analysis.  With the structural reductions the
    counter c is an implicit place (it never drops below the 1 token each
    transition needs), the ring left is bounded, and the search decides."""
    from pnc.analysis.analyse import analyse_model
    from pnc.frontend.load import load_text

    model = load_text(PUMP, "pump.pn").model
    for properties_only, reductions in ((True, False), (False, True)):
        (result,) = [r for r in analyse_model(model, properties_only=properties_only, reductions=reductions).results
                     if r.scope == "model"]
        answers = {p.id: (p.value, p.method) for p in result.properties}
        assert answers == {"stuck": (False, siphons.METHOD), "moving": (True, siphons.METHOD)}
    (result,) = [r for r in analyse_model(model, properties_only=True).results if r.scope == "model"]
    assert {p.id: p.value for p in result.properties} == {"stuck": False, "moving": True}
    assert result.reduction == "structural reductions (implicit places 1): 8 places, 7 transitions -> 7, 7"
