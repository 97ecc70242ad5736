"""Verdicts a user can act on: deadlocks found through the coverability
graph, reversibility and safety decided by what is already known, short ω
witnesses (a shortest prefix and a short pumping loop)."""

from __future__ import annotations


import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pnc.analysis.analyse import analyse_model
from pnc.cli import main
from pnc.frontend.load import load_text
from pnc.model import Arc, Dynamics, Model, Place, Transition
from pnc.model.net import net_of

# b grows without bound; three b make `stop` possible, which ends everything.
GROW_THEN_STOP = """
module m { places a, b, c; transitions gen, stop; arcs { a -> gen -> a; gen -> b; a -> stop -> c; b -> stop * 3; } }
dynamics { m0 = { a: 1 }; }
"""

# a two-step pump (t1, t2) among toggles, and a one-off shortcut into `out`
NOISY_PUMP = """
module m {
    places a, b, c, out, x1, y1, x2, y2, x3, y3;
    transitions t1, t2, once, f1, g1, f2, g2, f3, g3;
    arcs { a -> t1 -> b; b -> t2 -> a; t2 -> out; c -> once -> out;
           x1 -> f1 -> y1 -> g1 -> x1; x2 -> f2 -> y2 -> g2 -> x2; x3 -> f3 -> y3 -> g3 -> x3; }
}
dynamics { m0 = { a: 1, c: 1, x1: 1, x2: 1, x3: 1 }; }
"""


def replay(net, names):
    marking = net.m0.copy()
    for name in names:
        t = net.index_of_transition(name)
        assert net.enabled(marking)[t], name
        marking = net.fire(marking, t)
    return marking


def test_a_deadlock_in_the_coverability_graph_is_reported_with_a_real_trace():
    model = load_text(GROW_THEN_STOP, "grow.pn").model
    (result,) = analyse_model(model).results
    assert result.stop_reason == "unbounded" and result.bounds["b"] == "omega"
    assert result.deadlock_free is False and result.live is False
    assert result.deadlocks  # the explored part may hold several: each one real
    net = net_of(model)
    for dead in result.deadlocks:
        final = replay(net, dead.trace)
        assert not net.enabled(final).any()
        assert dead.marking == {p: int(v) for p, v in zip(net.places, final) if v}
        assert dead.trace[-1] == "stop"


def test_a_deadlock_other_than_m0_makes_the_net_not_reversible_even_when_exploration_stops():
    model = load_text(GROW_THEN_STOP, "grow.pn").model
    (result,) = analyse_model(model).results
    assert result.reversible is False


def test_unbounded_means_not_safe():
    (result,) = analyse_model(load_text(GROW_THEN_STOP, "grow.pn").model).results
    assert result.bounded is False and result.safe is False


def test_omega_witnesses_are_a_shortest_prefix_and_a_short_loop():
    model = load_text(NOISY_PUMP, "noisy.pn").model
    (result,) = analyse_model(model).results
    witness = result.pumping["out"]
    assert len(witness["prefix"]) + len(witness["loop"]) <= 2
    assert sorted(witness["loop"]) == ["t1", "t2"]
    net = net_of(model)
    start = replay(net, witness["prefix"])
    after = replay(net, witness["prefix"] + witness["loop"])
    assert (after >= start).all() and after[net.index_of_place("out")] > start[net.index_of_place("out")]
    out = net.index_of_place("out")
    assert replay(net, witness["prefix"] + witness["loop"] * 3)[out] - start[out] == 3


# The consumer alone is fed forever (its port's environment), so it counts
# without bound; in the composed model the producer makes three items only.
PRODUCER_CONSUMER = """
module Producer { places pStock, pItems; transitions tMake; arcs { pStock -> tMake -> pItems; } ports out pItems; }
module Consumer { places pItems, pCount; transitions tUse; arcs { pItems -> tUse -> pCount; } ports in pItems;
                  property few: AG tokens(pCount) <= 3; }
dynamics { m0 = { pStock: 3 }; }
property all_used: EF tokens(pCount) == 3;
"""


@pytest.mark.parametrize("require, status", [
    ("bounded", 1), ("model:bounded", 0), ("modules:bounded", 1), ("Consumer:bounded", 1), ("Producer:bounded", 0),
    ("model:properties", 0), ("Consumer:few", 1), ("model:few,model:all_used", 0), ("properties", 1),
])
def test_require_names_its_composition_scope(tmp_path, capsys, require, status):
    path = tmp_path / "pc.pn"
    path.write_text(PRODUCER_CONSUMER)
    assert main(["analyse", str(path), "--require", require, "--no-progress", "--format", "json"]) == status
    err = capsys.readouterr().err
    assert ("requirement not met" in err) == (status == 1)


@pytest.mark.parametrize("require, message", [("Consumr:bounded", "did you mean 'Consumer'?"),
                                              ("model:fwe", "did you mean 'few'?")])
def test_require_rejects_unknown_scopes_and_names(tmp_path, capsys, require, message):
    path = tmp_path / "pc.pn"
    path.write_text(PRODUCER_CONSUMER)
    assert main(["analyse", str(path), "--require", require, "--no-progress"]) == 2
    assert message in capsys.readouterr().err


@st.composite
def growing_nets(draw):
    """Small P/T nets (weights, no inhibitors) that often pump some place."""
    n_p, n_t = draw(st.integers(2, 4)), draw(st.integers(1, 4))
    places, transitions = [Place(f"p{i}") for i in range(n_p)], [Transition(f"t{i}") for i in range(n_t)]
    arcs = []
    for t in transitions:
        for p in places:
            kind = draw(st.sampled_from(["", "", "in", "out", "out"]))
            if kind:
                weight = draw(st.integers(1, 2))
                arcs.append(Arc(p.name, t.name, weight) if kind == "in" else Arc(t.name, p.name, weight))
    m0 = tuple((p.name, v) for p in places if (v := draw(st.integers(0, 2))))
    return Model("grow", (), tuple(places), tuple(transitions), tuple(arcs), dynamics=Dynamics(m0=m0))


def shortest_distance(net, target: np.ndarray, limit: int) -> int | None:
    """Breadth-first over the net from m0: the fewest firings that reach `target` (up to `limit`)."""
    level, seen = [net.m0.copy()], {tuple(net.m0)}
    for depth in range(limit + 1):
        if any((m == target).all() for m in level):
            return depth
        following = []
        for m in level:
            for t in np.flatnonzero(net.enabled(m)):
                after = net.fire(m, int(t))
                if tuple(after) not in seen:
                    seen.add(tuple(after))
                    following.append(after)
        level = following
    return None


@settings(max_examples=80, deadline=None)
@given(growing_nets())
def test_every_omega_witness_pumps_its_place_after_a_shortest_prefix(model):
    (result,) = analyse_model(model, max_states=5_000).results
    net = net_of(model)
    for place, witness in (result.pumping or {}).items():
        if witness["pump_first"]:
            continue  # Karp-Miller's: it pumps once those places have been pumped
        p = net.index_of_place(place)
        start = replay(net, witness["prefix"])
        assert witness["loop"]
        after = [replay(net, witness["prefix"] + witness["loop"] * k) for k in (1, 2, 3)]
        assert (after[0] >= start).all() and after[2][p] > after[1][p] > after[0][p] > start[p]
        assert shortest_distance(net, start, len(witness["prefix"])) == len(witness["prefix"])
