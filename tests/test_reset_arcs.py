"""Reset arcs (pnc.model.arcs: `p ->> t` never holds t back; firing empties p
after the normal arcs took theirs) through the DSL, pnc fmt, PNML, the
engines and the simulator.  The random-net tests hold every engine to the
declared rule (test_engines) and the three executions to each other
(test_differential); these pin the front ends and the exact answers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pnc.analysis.engines import Budget, explore
from pnc.analysis.invariants import p_invariants, t_invariants
from pnc.backends.pnml import write_pnml
from pnc.backends.printer import print_model
from pnc.cli import main
from pnc.errors import PncError
from pnc.frontend.load import load_text
from pnc.frontend.pnml import read_pnml
from pnc.model.arcs import ArcKind
from pnc.model.net import Net, net_of
from pnc.pipeline import reference_simulate

COUNTER = """\
# fill counts up to 3; clear empties the counter and the trigger at once
module m {
    places a, b, c;
    transitions fill, clear;
    arcs {
        fill -> a;
        a -o fill * 3;
        c ->> clear -> b;
        a ->> clear;
        b -o clear;
    }
}

dynamics {
    m0 = { c: 1 };
    ft = { allothers: 1 };
    stop_at = 10;
}
"""


def _kinds(model) -> list[tuple[str, str, ArcKind]]:
    return sorted((a.source, a.target, a.kind) for a in model.arcs)


def test_the_dsl_reads_a_reset_arc_and_pnc_fmt_writes_it_back():
    model = load_text(COUNTER, "counter.pn").model
    assert [(s, t) for s, t, kind in _kinds(model) if kind is ArcKind.RESET] == [("a", "clear"), ("c", "clear")]
    printed = print_model(model)
    assert "a ->> clear;" in printed and "c ->> clear;" in printed
    assert _kinds(load_text(printed, "again.pn").model) == _kinds(model)


def test_the_net_empties_a_reset_place_after_the_normal_arcs_took_theirs():
    net = Net.build("n", ["p", "q"], ["t"], [[1, 0]], [[0, 2]], reset=[[1, 1]], m0=[5, 7])
    assert net.enabled(np.array([1, 0])).tolist() == [True]
    assert net.fire(net.m0, 0).tolist() == [0, 2]  # p: 5 - 1, then emptied; q: 7 emptied, then 2 given


def test_the_explicit_engine_answers_and_auto_chooses_it():
    net = net_of(load_text(COUNTER, "counter.pn").model)
    found = explore(net, Budget(max_states=1000), "auto")
    assert (found.engine, found.complete, found.states, found.edges) == ("explicit", True, 8, 10)
    assert found.bounds == {"a": 3, "b": 1, "c": 1}
    assert [w.marking for w in found.deadlocks] == [{"a": 3, "b": 1}]


def test_an_engine_that_does_not_implement_reset_arcs_refuses_them_by_name():
    net = net_of(load_text(COUNTER, "counter.pn").model)
    for engine in ("symbolic", "por"):
        with pytest.raises(PncError, match=f"the {engine} engine does not implement reset arcs"):
            explore(net, Budget(max_states=1000), engine)


def test_a_loop_that_covers_its_start_through_a_reset_arc_is_not_called_unbounded():
    """0 -> 1 -> 1 ...: t covers its start, yet repeats without growing (no pumping on reset nets)."""
    net = Net.build("n", ["c"], ["t"], [[0]], [[1]], reset=[[1]])
    found = explore(net, Budget(max_states=1000), "explicit")
    assert (found.complete, found.stop_reason, found.states, found.bounds) == (True, None, 2, {"c": 1})


def test_no_invariant_is_claimed_for_a_net_with_reset_arcs():
    net = Net.build("n", ["p", "q"], ["t", "u"], [[1, 0], [0, 1]], [[0, 1], [1, 0]], reset=[[0, 0], [0, 1]])
    assert p_invariants(net).vectors == () and not p_invariants(net).complete
    assert t_invariants(net).vectors == () and not t_invariants(net).complete


def test_the_simulator_empties_the_place_when_the_firing_starts():
    run = reference_simulate(load_text(COUNTER, "counter.pn").model)
    starts = [e.transition for e in run.events if e.kind == "start"]
    assert starts[:2] == ["fill", "clear"]  # both enabled at 0; clear's start empties a (and c)


def test_pnml_carries_reset_arcs_both_ways(tmp_path: Path):
    model = load_text(COUNTER, "counter.pn").model
    text = write_pnml(model)
    assert text.count('<type value="reset"/>') == 2
    path = tmp_path / "counter.pnml"
    path.write_text(text, encoding="utf-8")
    assert [(s, t) for s, t, kind in _kinds(read_pnml(path)) if kind is ArcKind.RESET] == [("a", "clear"),
                                                                                            ("c", "clear")]


def test_pnml_reads_the_arctype_attribute_too(tmp_path: Path):
    path = tmp_path / "r.pnml"
    path.write_text("""<?xml version="1.0"?>
<pnml><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">
  <place id="p"><initialMarking><text>2</text></initialMarking></place>
  <transition id="t"/>
  <arc id="a1" source="p" target="t" arctype="reset"/>
</page></net></pnml>
""", encoding="utf-8")
    net = net_of(read_pnml(path))
    assert net.inputs[ArcKind.RESET].tolist() == [[1]] and net.pre.tolist() == [[0]]


def test_a_reset_arc_from_a_transition_is_refused_with_its_place(tmp_path: Path, capsys):
    path = tmp_path / "bad.pn"
    path.write_text("module m {\n    places p;\n    transitions t;\n    arcs { t ->> p; }\n}\n", encoding="utf-8")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:4:12: error: reset arc from the transition 't': a reset arc goes from a place to a " \
           "transition" in err
    assert "write it as 'place ->> t'" in err


def test_a_reset_arc_is_drawn_with_a_double_arrowhead():
    from pnc.reports import drawing

    (picture,), _ = drawing.pictures(load_text(COUNTER, "counter.pn").model)
    dot = picture.graph.source
    assert dot.count("arrowhead=normalnormal") == 2 and dot.count("arrowhead=odot") == 2
