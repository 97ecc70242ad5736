"""Verdicts of a composed model from its modules alone (pnc.analysis.composition):
sound on random nets split into random modules, and used by `pnc analyse` when
the composed state space does not fit."""

from __future__ import annotations

import json
from types import SimpleNamespace

import numpy as np
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from test_engines import nets

from test_properties import formulas

from pnc.analysis.composition import combined, free_projection, project_modules, projection_net, timed_invariants
from pnc.analysis.engines import Budget, explore
from pnc.analysis.invariants import p_invariants, structural_bounds
from pnc.analysis.properties import check_properties
from pnc.analysis.timed import split_net
from pnc.cli import main
from pnc.model.properties import AG, Property

BUDGET = Budget(max_states=3000)  # by states alone: a verdict must not depend on the machine's load


@settings(max_examples=60, deadline=None)
@given(nets(max_places=6, max_transitions=6), st.data())
def test_module_bounds_and_dead_transitions_hold_in_the_composition(net, data):
    owner = data.draw(st.lists(st.integers(0, 2), min_size=len(net.transitions), max_size=len(net.transitions)))
    modules = {f"m{k}": frozenset(t for t, o in zip(net.transitions, owner) if o == k) for k in range(3)}
    whole = explore(net, BUDGET, "explicit", liveness=False)
    assume(whole.complete)
    bounds, _, dead = combined(project_modules(net, modules, BUDGET, "explicit"))
    for place, bound in bounds.items():
        assert whole.bounds[place] is not None and whole.bounds[place] <= bound
    assert set(dead) <= set(whole.dead_transitions)


@settings(max_examples=150, deadline=None)
@given(nets(max_places=6, max_transitions=8, max_weight=1), st.data())
def test_an_invariant_its_modules_prove_alone_holds_in_every_timed_run_of_the_composition(net, data):
    """Formulas over one random module's places and transitions (as a module's properties are), against
    the truth: N with every transition split into its start and its completion (every order of events a
    timed run can have, whatever the firing times), and the atomic N, explored completely.  About one
    example in ten is proven this way (the others are false, or need the whole net)."""
    owner = data.draw(st.lists(st.integers(0, 3), min_size=len(net.transitions), max_size=len(net.transitions)))
    modules = {f"m{k}": frozenset(t for t, o in zip(net.transitions, owner) if o == k) for k in range(4)}
    mine = sorted(modules[data.draw(st.sampled_from(sorted(m for m in modules if modules[m])))])
    rows = [net.transitions.index(t) for t in mine]
    touched = sorted({int(p) for t in rows for p in np.flatnonzero(net.pre[t] + net.post[t] + net.inhibit[t])})
    view = SimpleNamespace(places=[net.places[p] for p in touched or [0]], transitions=mine)
    props = [Property(f"f{i}", data.draw(st.sampled_from(["AG", "EF"])), data.draw(formulas(view, 2)))
             for i in range(3)]
    bounds, _ = structural_bounds(net, p_invariants(net))
    proven = timed_invariants(net, modules, props, bounds)
    every_event = split_net(net, set(range(len(net.transitions)))).net
    for prop in props:
        if prop.name not in proven:
            continue
        assert proven[prop.name]["value"] is (prop.kind is AG)
        for truth_net in (every_event, net):
            (truth,) = check_properties(truth_net, [prop], max_states=20_000)
            assert truth.value in (None, proven[prop.name]["value"]), (prop, truth_net.name)


def test_the_free_projection_keeps_the_shared_places_for_the_environment():
    net, module = _two_modules()
    free = free_projection(net, module, [1, 1, 3])
    assert free.places == ("pA", "pB", "pShared")
    assert free.transitions == ("tAB", "tBA", "env+pShared", "env-pShared")
    add, take = free.transitions.index("env+pShared"), free.transitions.index("env-pShared")
    assert free.inhibit[add].tolist() == [0, 0, 3] and free.pre[take].tolist() == [0, 0, 1]
    # tBA adds to pShared and tOther takes from it: no invariant bounds it, so nothing is proven this way
    assert free_projection(net, module, structural_bounds(net, p_invariants(net))[0]) is None


def test_the_projection_keeps_the_places_only_the_module_changes():
    net = projection_net(*_two_modules())
    assert net.places == ("pA", "pB") and net.transitions == ("tAB", "tBA")


def _two_modules():
    from pnc.model.net import Net
    # tAB/tBA move a token between pA and pB and read/write pShared; tOther changes pShared only
    pre = np.array([[1, 0, 1], [0, 1, 0], [0, 0, 1]])
    post = np.array([[0, 1, 1], [1, 0, 1], [0, 0, 0]])
    net = Net.build("two", ["pA", "pB", "pShared"], ["tAB", "tBA", "tOther"], pre, post, m0=np.array([1, 0, 2]))
    return net, frozenset({"tAB", "tBA"})


PHILOSOPHER = """
module Philosopher(I, L, R) {
    places 'pThink{I}', 'pLeft{I}', 'pEat{I}';
    transitions 'tTakeLeft{I}', 'tTakeRight{I}', 'tRelease{I}';
    arcs {
        'pThink{I}' -> 'tTakeLeft{I}' -> 'pLeft{I}' -> 'tTakeRight{I}' -> 'pEat{I}' -> 'tRelease{I}' -> 'pThink{I}';
        'pFork{L}' -> 'tTakeLeft{I}';  'pFork{R}' -> 'tTakeRight{I}';
        'tRelease{I}' -> 'pFork{L}';   'tRelease{I}' -> 'pFork{R}';
    }
    ports 'pFork{L}', 'pFork{R}';
}
module spare {
    places pFeed, pGrow;
    transitions tGrow;
    arcs { pFeed -> tGrow -> pFeed; tGrow -> pGrow; }
}
"""


def _ring(tmp_path, n: int = 8):
    """n philosophers round a table, and a module whose place no invariant bounds."""
    forks = ", ".join(f"pFork{i}" for i in range(n))
    text = PHILOSOPHER + f"module table {{ places {forks}; }}\n" + "".join(
        f"module P{i} = Philosopher({i}, {i}, {(i + 1) % n});\n" for i in range(n))
    text += f"model ring {{ modules table, spare, {', '.join(f'P{i}' for i in range(n))}; }}\n"
    marked = ", ".join([f"pThink{i}: 1" for i in range(n)] + [f"pFork{i}: 1" for i in range(n)])
    text += f"dynamics {{ m0 = {{ {marked} }}; }}\n"
    (tmp_path / "ring.pn").write_text(text)
    return tmp_path / "ring.pn"


def test_analyse_answers_bounds_and_dead_transitions_of_an_unfinished_composition(tmp_path, capsys):
    n = 8
    ring = _ring(tmp_path, n)
    main(["analyse", str(ring), "--engine", "explicit", "--max-states", "200",
          "--format", "json", "--no-progress"])
    composed = json.loads(capsys.readouterr().out)["results"][-1]
    assert composed["scope"] == "model" and not composed["complete"]
    # pGrow is fed only by tGrow, which its module alone shows dead; no invariant bounds it
    assert composed["bounds"]["pGrow"] == 0 and "composition" in composed["bound_reasons"]["pGrow"]
    assert composed["dead_transitions"] == ["tGrow"] and composed["live"] is False
    assert composed["composition"]["modules"]["P0"]["complete"]
    assert all(composed["bounds"][f"pThink{i}"] == 1 for i in range(n))


def test_the_html_report_says_which_verdicts_came_from_the_modules_alone(tmp_path):
    ring = _ring(tmp_path)
    main(["analyse", str(ring), "--engine", "explicit", "--max-states", "200",
          "--format", "html", "-o", str(tmp_path / "ring.html"), "--no-progress"])
    page = (tmp_path / "ring.html").read_text()
    assert "From the modules alone (free-environment projection" in page
    assert "the dead transitions tGrow come from each module explored on its own" in page
