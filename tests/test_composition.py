"""Verdicts of a composed model from its modules alone (pnc.analysis.composition):
sound on random nets split into random modules, and used by `pnc analyse` when
the composed state space does not fit."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from test_engines import nets

from pnc.analysis.composition import combined, project_modules, projection_net
from pnc.analysis.engines import Budget, explore
from pnc.cli import main

BUDGET = Budget(max_states=3000)  # by states alone: a verdict must not depend on the machine's load


@settings(max_examples=60, deadline=None)
@given(nets(max_places=6, max_transitions=6), st.data())
def test_module_bounds_and_dead_transitions_hold_in_the_composition(net, data):
    owner = data.draw(st.lists(st.integers(0, 2), min_size=len(net.transitions), max_size=len(net.transitions)))
    modules = {f"m{k}": frozenset(t for t, o in zip(net.transitions, owner) if o == k) for k in range(3)}
    whole = explore(net, BUDGET, "explicit", liveness=False)
    if not whole.complete:
        return
    bounds, _, dead = combined(project_modules(net, modules, BUDGET, "explicit"))
    for place, bound in bounds.items():
        assert whole.bounds[place] is not None and whole.bounds[place] <= bound
    assert set(dead) <= set(whole.dead_transitions)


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
