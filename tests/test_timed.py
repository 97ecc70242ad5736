"""The timed over-approximation (pnc.analysis.timed) against the timed
simulator: on random nets with inhibitor arcs and random firing times, no
marking of any simulated run exceeds a reported bound, a run ends in a
deadlock only where the analysis allows one, and an invariant proven for the
timed semantics holds in every marking of the run."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from pnc.analysis.analyse import analyse_model, proven_bounds, skeleton
from pnc.analysis.reachability import explore
from pnc.analysis.timed import required_split, split_net
from pnc.frontend.load import load_text
from pnc.model import Arc, Dynamics, Model, Place, Transition
from pnc.model.arcs import ArcKind
from pnc.model.net import Net, net_of
from pnc.model.properties import Compare, Linear, Or, Property
from pnc.pipeline import simulate

from randomnets import models

# The issue's example: two producers guarded by inhibitors both start while pX is empty.
INHIBITED = """
module m { places pX, pDone; transitions tA, tB, tC;
           arcs { tA -> pX; tB -> pX; pX -> tC -> pDone; }
           inhibitors { pX -o tA; pX -o tB; pDone -o tA * 3; pDone -o tB * 3; } }
dynamics { ft = { tA: 1, tB: 1, tC: 5 }; stop_at = 30; }
"""


def markings_of_run(model: Model, run) -> list[np.ndarray]:
    """Every marking of the run, after each start and each completion (tokens
    leave at the start and arrive at the completion)."""
    net = net_of(model)
    marking = net.m0.copy()
    seen = [marking.copy()]
    for event in run.events:
        if event.kind in ("start", "complete"):
            t = net.index_of_transition(event.transition)
            marking = marking - net.pre[t] if event.kind == "start" else marking + net.post[t]
            seen.append(marking.copy())
    return seen


def test_the_issue_example_reports_the_timed_bound_and_names_the_semantics():
    model = load_text(INHIBITED, "inhibited.pn").model
    peak = max(int(m[0]) for m in markings_of_run(model, simulate(model)))
    assert peak == 2
    (result,) = analyse_model(model).results
    assert result.bounds["pX"] == 2 and result.untimed_bounds["pX"] == 1
    assert result.semantics["bounds"] == ["untimed", "timed"]
    assert result.semantics["deadlocks"] == ["untimed"]
    assert result.timed["split"] == ["tA", "tB", "tC"]
    assert {"pDone": 4} in [d["marking"] for d in result.timed["possible_deadlocks"]]
    assert proven_bounds(model)["pX"] == 2


@st.composite
def timed_nets(draw):
    """P/T models with inhibitor arcs, weights and random firing times (0 included)."""
    n_p, n_t = draw(st.integers(1, 4)), draw(st.integers(1, 4))
    places = [Place(f"p{i}") for i in range(n_p)]
    transitions = [Transition(f"t{i}") for i in range(n_t)]
    arcs = []
    for t in transitions:
        for p in places:
            kind = draw(st.sampled_from(["", "", "in", "out", "inhibit", "guarded out"]))
            if kind == "in":
                arcs.append(Arc(p.name, t.name, draw(st.integers(1, 2))))
            if kind in ("out", "guarded out"):
                arcs.append(Arc(t.name, p.name, draw(st.integers(1, 2))))
            if kind in ("inhibit", "guarded out"):  # guarded: produce only while p is low (the issue's pattern)
                arcs.append(Arc(p.name, t.name, draw(st.integers(1, 3)), kind=ArcKind.INHIBITOR))
    consumers = {a.target for a in arcs if a.kind is ArcKind.NORMAL}
    # a transition with no input could fire at time 0 forever: give those a positive time
    times = tuple((t.name, draw(st.integers(0 if t.name in consumers else 1, 4))) for t in transitions)
    m0 = tuple((p.name, v) for p in places if (v := draw(st.integers(0, 2))))
    priorities = tuple((t.name, draw(st.integers(0, 2))) for t in transitions if draw(st.booleans()))
    return Model("timed", (), tuple(places), tuple(transitions), tuple(arcs),
                 dynamics=Dynamics(m0=m0, firing_times=times, default_firing_time=1, priorities=priorities,
                                   stop_at=40), precision=0)


def _within(marking: np.ndarray, places, bounds) -> bool:
    return all(not isinstance(bounds[p], int) or int(marking[i]) <= bounds[p] for i, p in enumerate(places))


@settings(max_examples=150, deadline=None)
@given(timed_nets())
def test_no_timed_run_exceeds_a_reported_bound_or_breaks_a_timed_invariant(model):
    net = net_of(model)
    invariant = Property("few", "AG", Or((Compare("<=", Linear(((net.places[0], 1),)), Linear((), 1)),
                                          Compare("<=", Linear(tuple((p, 1) for p in net.places)), Linear((), 3)))))
    model = Model(**{**model.__dict__, "properties": (invariant,)})
    (result,) = analyse_model(model, max_states=20_000).results
    run = simulate(model)
    markings = markings_of_run(model, run)
    code_bounds = proven_bounds(model)
    for marking in markings:
        assert _within(marking, net.places, result.bounds)
        assert _within(marking, net.places, code_bounds)
    if result.deadlock_free and "timed" in result.semantics["deadlock_free"]:
        assert run.reason != "deadlock"
    (checked,) = result.properties
    if checked.timed and checked.timed["value"] is True:
        assert all(int(m[0]) <= 1 or int(m.sum()) <= 3 for m in markings)


@settings(max_examples=60, deadline=None)
@given(models(nasty=False))
def test_random_models_with_logic_stay_within_the_reported_bounds(model):
    (result,) = analyse_model(model, max_states=20_000).results[-1:]
    run = simulate(model)
    for marking in markings_of_run(model, run):
        assert _within(marking, [p.name for p in model.places], result.bounds)


def test_the_split_net_keeps_the_original_places_and_one_firing_at_a_time():
    net = net_of(load_text(INHIBITED, "inhibited.pn").model)
    split = split_net(net, required_split(net))
    assert split.net.places[:2] == ("pX", "pDone")
    assert split.net.transitions == ("tA", "tB", "tC", "tA:complete", "tB:complete", "tC:complete")
    assert "tA:idle" in split.net.places and "tA:busy" in split.net.places


# A read arc lowers p while its transition fires, so a producer guarded by
# `p -o t` can start meanwhile; the token read comes back on top (found by
# the random runs above: p0 reaches 2 although every producer checks p0 < 1).
READ_ARC = """
module m { places p0, p1; transitions tRead, tFill;
           arcs { p0 -> tRead -> p0; p1 -> tFill -> p0; }
           inhibitors { p0 -o tFill; } }
dynamics { m0 = { p1: 2 }; ft = { tRead: 1, tFill: 0 }; stop_at = 10; }
"""


def test_a_read_arc_in_flight_counts_in_the_inhibitor_rule():
    model = load_text(READ_ARC, "read.pn").model
    peak = max(int(m[0]) for m in markings_of_run(model, simulate(model)))
    assert peak == 2
    from pnc.analysis.invariants import inhibitor_bounds

    net = net_of(model)
    assert inhibitor_bounds(net)[net.index_of_place("p0")] == 2
    (result,) = analyse_model(model).results
    assert result.bounds["p0"] >= 2 and proven_bounds(model)["p0"] >= 2


def split_states(split, model: Model, run) -> list[tuple[int, ...]]:
    """The split-net marking after each start and completion of the run: the
    original places get an unsplit transition's outputs at its start (the
    atomic view), a split one's at its completion; `t:busy` while it fires."""
    net, order = split.original, split.split
    marking = np.concatenate([net.m0, np.tile([1, 0], len(order))]).astype(np.int64)
    slot = {t: len(net.places) + 2 * i for i, t in enumerate(order)}
    states = [tuple(marking)]
    for event in run.events:
        if event.kind not in ("start", "complete"):
            continue
        t = net.index_of_transition(event.transition)
        n = len(net.places)
        if event.kind == "start":
            marking[:n] -= net.pre[t]
            if t in slot:
                marking[slot[t]: slot[t] + 2] = (0, 1)
            else:
                marking[:n] += net.post[t]
        elif t in slot:
            marking[:n] += net.post[t]
            marking[slot[t]: slot[t] + 2] = (1, 0)
        states.append(tuple(marking))
    return states


@settings(max_examples=120, deadline=None)
@given(timed_nets(), st.sampled_from(["pnc", "gpensim"]), st.integers(1, 3))
@example(load_text(INHIBITED, "inhibited.pn").model, "pnc", 1)
@example(load_text(INHIBITED, "inhibited.pn").model, "gpensim", 2)
def test_every_timed_run_is_a_run_of_the_split_net(model, semantics, delta_time):
    """The theorem behind the timed verdicts (docs/analysis.md): a timed run,
    under pnc's rules or GPenSIM's (whose clock steps of delta_time let a
    completion fall anywhere in [t, t + delta_time]), only visits markings of
    the split net; with no transition to split, of the atomic graph."""
    model = replace(model, dynamics=replace(model.dynamics, semantics=semantics, delta_time=delta_time))
    base = skeleton(model)
    split = split_net(base, required_split(base))
    space = explore(split.net, max_states=20_000, record_graph=False)
    assume(space.complete)
    reachable = {tuple(int(v) for v in m) for m in space.markings(np.arange(space.n_states))}
    run = simulate(model)
    assume(not run.reason.startswith("error"))
    for state in split_states(split, model, run):
        assert state in reachable


# A transition inhibited only by what it produces itself (a dispatcher that
# stops at its buffer's length, the capacity feeder) cannot start again while
# its deposit is in flight: the atomic graph covers it, nothing is split.
DISPATCHER = """
module m { places pIn, pBuffer; transitions tDispatch, tServe;
           arcs { pIn -> tDispatch -> pBuffer -> tServe; }
           inhibitors { pBuffer -o tDispatch * 2; } }
dynamics { m0 = { pIn: 5 }; ft = { tDispatch: 1, tServe: 3 }; stop_at = 30; }
"""


def test_a_transition_inhibited_by_its_own_output_is_not_split():
    model = load_text(DISPATCHER, "dispatcher.pn").model
    assert required_split(net_of(model)) == set()
    (result,) = analyse_model(model).results
    assert result.timed is None and result.bounds["pBuffer"] == 2
    assert result.semantics["deadlock_free"] == ["untimed"]  # it deadlocks once pIn is used up
    assert result.semantics["bounds"] == ["untimed", "timed"]
    assert max(int(m[1]) for m in markings_of_run(model, simulate(model))) <= 2


def test_the_composed_humanoid_needs_no_split_net():
    """Its inhibitor arcs are the dispatchers' own buffer limits and the
    environment's queue capacity, so its timed verdicts are the atomic ones."""
    from pnc.analysis.analyse import close_model
    from pnc.frontend.load import load

    from conftest import REPO

    model = load(REPO / "models" / "humanoid").model
    closed = close_model(model)[0]
    assert required_split(skeleton(closed)) == set()


def test_fireable_of_a_transition_with_no_input_place_reads_whether_it_is_busy():
    """`fireable(t)` of a t without input places is true in every atomic marking, and false in a timed
    run while t's firing lasts: the split must hold t (tests/test_composition.py's random nets found the
    compositional proof answering `AG fireable(t)` true)."""
    from pnc.analysis.properties import check_properties
    from pnc.analysis.timed import timed_split
    from pnc.model.properties import AG, Fireable
    from pnc.model.properties import Property as Prop

    free = [[0]]
    net = Net.build("free", ["p"], ["t"], np.array(free), np.array(free), np.array(free), m0=np.array([0]))
    prop = Prop("f", AG, Fireable(("t",)))
    split = timed_split(net, [prop], False)
    assert split == {0}
    (answer,) = check_properties(split_net(net, split).net, [prop], max_states=100)
    assert (answer.value, answer.witness) == (False, ("t",))
