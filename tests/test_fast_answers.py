"""Answers without a search, and answers as they are found (issue 19): the
state equation against the explicit engine on random nets, its refusal of
arc kinds it does not handle, and the answer stream."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from test_reachability import nets

from pnc.analysis import stateequation
from pnc.analysis.formulas import Atom
from pnc.analysis.reachability import explore
from pnc.model.net import Net

REPO = Path(__file__).resolve().parents[1]
MCC = REPO / "tests" / "data" / "mcc"


@st.composite
def conjuncts(draw, n_places: int):
    """1-3 atoms sum(c * M[p]) <= b over the net's places."""
    atoms = []
    for _ in range(draw(st.integers(1, 3))):
        places = draw(st.lists(st.integers(0, n_places - 1), min_size=1, max_size=3, unique=True))
        coefficients = draw(st.lists(st.integers(-2, 2).filter(bool), min_size=len(places), max_size=len(places)))
        atoms.append(Atom(tuple(places), tuple(coefficients), draw(st.integers(-4, 4))))
    return atoms


def _holds(atom: Atom, marking: np.ndarray) -> bool:
    return sum(c * int(marking[p]) for p, c in zip(atom.places, atom.coefficients)) <= atom.bound


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_the_state_equation_never_refutes_a_reachable_marking(data):
    """Where it says "infeasible", no reachable marking satisfies the atoms;
    its bound of a place set is at least the largest reachable sum (inhibitor
    arcs and priorities included: they only forbid firings)."""
    net = data.draw(nets())
    space = explore(net, max_states=3_000)
    assume(space.complete)
    markings = [space.marking(s) for s in range(space.n_states)]
    equation = stateequation.StateEquation(net)
    conjunct = data.draw(conjuncts(len(net.places)))
    if equation.infeasible(conjunct):
        assert not any(all(_holds(a, m) for a in conjunct) for m in markings)
    places = tuple(data.draw(st.lists(st.integers(0, len(net.places) - 1), min_size=1, unique=True)))
    top = equation.maximum(places)
    assert top is None or top >= max(int(m[list(places)].sum()) for m in markings)


def test_the_state_equation_proves_what_a_search_could_not_finish():
    """A token that can never come back: `pGone` stays empty forever, in a net
    whose other part has more states than the search may store."""
    pre = np.array([[1, 0, 0], [0, 0, 0]])    # tLeak: pSource -> pSink; tGrow: -> pSink (unbounded)
    post = np.array([[0, 1, 0], [0, 1, 0]])
    net = Net.build("leak", ["pSource", "pSink", "pGone"], ["tLeak", "tGrow"], pre, post, m0=np.array([1, 0, 0]))
    equation = stateequation.StateEquation(net)
    assert equation.infeasible([Atom((2,), (-1,), -1)])      # pGone >= 1: never
    assert not equation.infeasible([Atom((1,), (-1,), -5)])  # pSink >= 5: the equation allows it (and so does the net)
    assert equation.maximum((0,)) == 1 and equation.maximum((1,)) is None  # pSink is unbounded


def test_the_state_equation_refuses_arc_kinds_it_does_not_handle_by_name():
    from pnc.model.arcs import ArcKind

    net = Net.build("n", ["p"], ["t"], np.array([[1]]), np.array([[0]]), np.array([[2]]), m0=np.array([1]))
    assert stateequation.refusal(net) is None  # normal and inhibitor arcs
    net.compiled  # noqa: B018 (computed once per net; a reset arc is a kind the net form reports)
    object.__setattr__(net.compiled, "kinds", net.compiled.kinds | {ArcKind.RESET})
    assert stateequation.refusal(net) == "the state equation does not handle reset arcs"
    equation = stateequation.StateEquation(net)
    assert not equation.infeasible([Atom((0,), (-1,), -5)]) and equation.maximum((0,)) is None


def _published(name: str, short: str) -> dict:
    answers = {}
    for line in (MCC / "oracles" / f"{name}-{short}.out").read_text().splitlines():
        if line.startswith("FORMULA "):
            _, ident, value, *_ = line.split()
            answers[ident] = value == "TRUE" if value in ("TRUE", "FALSE") else int(value)
    return answers


def test_answers_are_announced_once_each_as_they_are_decided_and_agree_with_the_report():
    from pnc.analysis.analyse import analyse_model
    from pnc.frontend.mcc import attach_properties
    from pnc.frontend.pnml import read_pnml

    name = "Philosophers-PT-000010"
    path = MCC / f"{name}.pnml"
    files = [str(MCC / "properties" / name / f"{e}.xml") for e in ("ReachabilityCardinality", "UpperBounds")]
    heard = []
    report = analyse_model(attach_properties(read_pnml(path), path, files), properties_only=True,
                           on_answer=lambda scope, result: heard.append((scope, result)))
    final = {r.id: r for r in report.results[0].properties}
    assert len(heard) == len({r.id for _, r in heard}) == len(final)  # each once, all of them decided
    published = {**_published(name, "RC"), **_published(name, "UB")}
    for scope, result in heard:
        assert scope == "model" and result.value == final[result.id].value == published[result.id]
    assert {"structural", "state equation"} <= {r.method for _, r in heard}


def test_properties_the_glance_leaves_open_go_to_the_decision_diagrams_before_the_compiled_kernels(monkeypatch):
    """--properties-only on 59,049 markings: the glance (the search in numpy, pnc.analysis.levels, up to
    its budget) finds some witnesses; past it, the state equation and then the symbolic engine's early
    round answer the rest, without numba; the same answers as the published ones and as the compiled
    probe's when that round has no time."""
    from pnc.analysis import engines, jit
    from pnc.analysis.analyse import analyse_model
    from pnc.frontend.mcc import attach_properties
    from pnc.frontend.pnml import read_pnml

    def no_numba(*_):
        raise AssertionError("the compiled kernels were loaded")

    name = "Philosophers-PT-000010"
    path = MCC / f"{name}.pnml"
    model = attach_properties(read_pnml(path), path, [str(MCC / "properties" / name / "ReachabilityCardinality.xml")])
    monkeypatch.setattr(jit, "is_compiled", lambda module: False)
    with monkeypatch.context() as patched:
        patched.setattr(jit, "compiled", no_numba)
        early = analyse_model(model, properties_only=True).results[0].properties
    assert {r.method for r in early} == {"structural", "explicit", "state equation", "symbolic"}
    monkeypatch.setattr(engines, "AUTO_EARLY_SYMBOLIC_WORK", 0)
    probed = analyse_model(model, properties_only=True).results[0].properties
    assert {r.method for r in probed} == {"structural", "state equation", "explicit"}
    published = _published(name, "RC")
    assert [r.value for r in early] == [r.value for r in probed] == [published[r.id] for r in early]


class _Killed(Exception):
    """Stands for a time limit's kill: the run ends where it is."""


def _full_analysis(name: str, progress, on_answer=None, max_states: int = 30_000):
    """A full `pnc analyse` (not --properties-only) of an MCC net with its
    three formula files, stopped by a state budget (never by the clock)."""
    from pnc.analysis.analyse import analyse_model
    from pnc.frontend.mcc import attach_properties
    from pnc.frontend.pnml import read_pnml

    path = MCC / f"{name}.pnml"
    files = [str(MCC / "properties" / name / f"{e}.xml")
             for e in ("ReachabilityCardinality", "ReachabilityFireability", "UpperBounds")]
    return analyse_model(attach_properties(read_pnml(path), path, files), max_states=max_states,
                         engine="explicit", progress=progress, on_answer=on_answer)


def test_a_full_analysis_tells_each_answer_the_moment_the_search_finds_it():
    name = "Philosophers-PT-000010"
    explored, heard = [0], []

    def progress(event):
        if event.get("phase") == "explore":
            explored[0] = event["states"]

    report = _full_analysis(name, progress, lambda scope, result: heard.append((explored[0], scope, result)))
    (result,) = report.results
    assert result.stop_reason == "max-states"
    published = {**_published(name, "RC"), **_published(name, "RF"), **_published(name, "UB")}
    final = {r.id: r for r in result.properties}
    assert len(heard) == len({r.id for _, _, r in heard})  # each once
    for _, scope, answer in heard:
        assert scope == "model" and answer.value == final[answer.id].value == published[answer.id]
    during = [r for states, _, r in heard if 0 < states < result.explored_states and r.method == "explicit"]
    assert len(during) >= 10  # found by the search, told before it stopped
    assert all(states == 0 for states, _, r in heard if r.method == "structural")  # before the search
    unheard = _full_analysis(name, progress=None).results[0]
    assert [r.to_json() for r in unheard.properties] == [r.to_json() for r in result.properties]


def test_a_full_analysis_killed_in_its_search_keeps_the_answers_it_told():
    name = "Philosophers-PT-000010"
    heard = []

    def progress(event):  # a kill once the search has seen 13,000 states
        if event.get("phase") == "explore" and event["states"] >= 13_000:
            raise _Killed

    try:
        _full_analysis(name, progress, lambda scope, result: heard.append(result))
    except _Killed:
        pass
    else:
        raise AssertionError("the run was not stopped")
    published = {**_published(name, "RC"), **_published(name, "RF"), **_published(name, "UB")}
    assert sum(r.method == "explicit" for r in heard) >= 10
    assert all(r.value == published[r.id] for r in heard)


def test_the_answer_stream_is_written_line_by_line(tmp_path):
    name = "Philosophers-PT-000010"
    stream = tmp_path / "answers.jsonl"
    done = subprocess.run([sys.executable, "-m", "pnc", "analyse", str(MCC / f"{name}.pnml"), "--properties",
                           str(MCC / "properties" / name / "UpperBounds.xml"), "--properties-only",
                           "--no-progress", "--stream", str(stream)], cwd=REPO, capture_output=True, text=True,
                          check=False)
    assert done.returncode == 0, done.stderr
    lines = [json.loads(line) for line in stream.read_text().splitlines()]
    published = _published(name, "UB")
    assert sorted(line["id"] for line in lines) == sorted(published)
    assert all(line["value"] == published[line["id"]] and line["scope"] == "model" for line in lines)


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_the_state_equation_never_calls_a_net_with_a_reachable_deadlock_deadlock_free(data):
    """Where its deadlock programme is infeasible, the search finds no dead
    marking (inhibitor arcs included: a reason to be disabled each)."""
    from pnc.analysis.invariants import p_invariants, structural_bounds

    net = data.draw(nets())
    net = Net.build(net.name, net.places, net.transitions, net.pre, net.post, net.inhibit, None, net.m0)
    space = explore(net, max_states=3_000)
    assume(space.complete)
    bounds, _ = structural_bounds(net, p_invariants(net, seconds=None))  # bounded by rows, not by the clock
    if stateequation.StateEquation(net).deadlock_free(bounds):
        assert not len(space.dead_states)


def test_the_state_equation_proves_a_cycle_deadlock_free():
    """a -> t0 -> b -> t1 -> a with one token: never dead, and the equation says so."""
    from pnc.model.properties import Deadlock, Property
    from pnc.analysis.properties import PropertyObserver

    net = Net.build("cycle", ["a", "b"], ["t0", "t1"], np.array([[1, 0], [0, 1]]), np.array([[0, 1], [1, 0]]),
                    m0=np.array([1, 0]))
    observer = PropertyObserver(net, [Property("stuck", "EF", Deadlock())], [1, 1], state_equation=True)
    (answer,) = observer.results(None)
    assert answer.value is False and answer.method == "state equation"
