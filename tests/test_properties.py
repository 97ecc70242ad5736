"""Properties (`property NAME: AG ...;`, MCC XML formulas): the language, the
reader, and the checker against a brute-force evaluation over the explicit
graph of random nets (written here, on Python tuples and pnc.model.net's
firing rule)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pnc.analysis.analyse import analyse_model
from pnc.analysis.formulas import AllOf, AnyOf, compile_formula
from pnc.analysis.properties import check_properties
from pnc.cli import main
from pnc.errors import PncError
from pnc.frontend.load import load_text
from pnc.frontend.mcc import read_properties
from pnc.frontend.pnml import read_pnml
from pnc.model.net import Net, net_of
from pnc.model.properties import BOUND, EF, And, Compare, Deadlock, Fireable, Linear, Not, Or, Property, Truth

from conftest import MCC
from test_reachability import naive_bfs, nets

# --------------------------------------------------------------------------
# brute force: every reachable marking, every formula evaluated on tuples


def evaluate(formula, net: Net, marking: tuple[int, ...]) -> bool:
    if isinstance(formula, Truth):
        return formula.value
    if isinstance(formula, Not):
        return not evaluate(formula.operand, net, marking)
    if isinstance(formula, And):
        return all(evaluate(f, net, marking) for f in formula.operands)
    if isinstance(formula, Or):
        return any(evaluate(f, net, marking) for f in formula.operands)
    fireable = net.fireable(np.array(marking))
    if isinstance(formula, Fireable):
        return any(fireable[net.index_of_transition(t)] for t in formula.transitions)
    if isinstance(formula, Deadlock):
        return not fireable.any()
    total = {"left": formula.left, "right": formula.right}
    left, right = (sum(c * marking[net.index_of_place(p)] for p, c in side.coefficients) + side.constant
                   for side in total.values())
    return {"<": left < right, "<=": left <= right, "==": left == right, "!=": left != right,
            ">=": left >= right, ">": left > right}[formula.op]


def brute_force(prop: Property, net: Net, reachable) -> bool | int:
    if prop.kind is BOUND:
        return max(sum(m[net.index_of_place(p)] for p in set(prop.places)) for m in reachable)
    values = [evaluate(prop.formula, net, m) for m in reachable]
    return any(values) if prop.kind is EF else all(values)


@st.composite
def formulas(draw, net: Net, depth: int = 3):
    places, transitions = net.places, net.transitions
    kind = draw(st.sampled_from(["compare", "compare", "fireable", "deadlock", "truth"] +
                                (["not", "and", "or"] * 2 if depth else [])))
    if kind == "compare":
        terms = draw(st.lists(st.tuples(st.sampled_from(places), st.integers(-2, 2)), min_size=1, max_size=3))
        return Compare(draw(st.sampled_from(["<", "<=", "==", "!=", ">=", ">"])), Linear.of(terms),
                       Linear((), draw(st.integers(-1, 4))))
    if kind == "fireable":
        return Fireable(tuple(draw(st.lists(st.sampled_from(transitions), min_size=1, max_size=3, unique=True))))
    if kind == "deadlock":
        return Deadlock()
    if kind == "truth":
        return Truth(draw(st.booleans()))
    if kind == "not":
        return Not(draw(formulas(net, depth - 1)))
    parts = tuple(draw(st.lists(formulas(net, depth - 1), min_size=2, max_size=3)))
    return And(parts) if kind == "and" else Or(parts)


def markings_of(net: Net, most: int):
    """A strategy: a few arbitrary (not necessarily reachable) markings of `net`, as rows."""
    row = st.lists(st.integers(0, 4), min_size=len(net.places), max_size=len(net.places))
    return st.lists(row, min_size=1, max_size=most).map(np.array)


@st.composite
def nets_with_properties(draw):
    net = draw(nets(max_places=4, max_transitions=4))
    props = [Property(f"f{i}", draw(st.sampled_from(["AG", "EF"])), draw(formulas(net))) for i in range(4)]
    props.append(Property("b", "bound", None, tuple(draw(st.lists(st.sampled_from(net.places), min_size=1)))))
    return net, props


@settings(max_examples=60, deadline=None)
@given(nets_with_properties())
def test_every_answer_equals_the_brute_force_one(case):
    net, props = case
    reference = naive_bfs(net, 1000)
    results = check_properties(net, props, max_states=1500)
    if reference is None:  # too big (or unbounded): whatever is answered must still be right on what is seen
        for result in results:
            assert result.value is None or result.witness is not None or result.method == "structural"
        return
    reachable = reference[0]
    for prop, result in zip(props, results):
        assert result.value is not None, (prop, result)
        assert result.value == brute_force(prop, net, reachable), (prop, result)


@settings(max_examples=60, deadline=None)
@given(nets_with_properties())
def test_witnesses_replay_and_reach_what_they_claim(case):
    net, props = case
    for prop, result in zip(props, check_properties(net, props, max_states=1500)):
        if not result.witness and prop.kind is not BOUND:
            continue
        marking = net.m0.copy()
        for name in result.witness or ():
            t = net.index_of_transition(name)
            assert net.fireable(marking)[t]
            marking = net.fire(marking, t)
        if prop.kind is BOUND:
            if isinstance(result.value, int):
                assert sum(int(marking[net.index_of_place(p)]) for p in set(prop.places)) == result.value
        else:
            assert evaluate(prop.formula, net, tuple(int(v) for v in marking)) == (prop.kind is EF)


class _Evaluate:
    """An engine's algebra for `fold`: sets of markings as boolean vectors."""

    def __init__(self, marking_t):
        self.marking_t = marking_t

    def true(self):
        return np.ones(self.marking_t.shape[1], bool)

    def false(self):
        return np.zeros(self.marking_t.shape[1], bool)

    def atom(self, atom):
        return np.array(atom.coefficients) @ self.marking_t[list(atom.places)] <= atom.bound

    def and_(self, parts):
        return np.logical_and.reduce(parts)

    def or_(self, parts):
        return np.logical_or.reduce(parts)


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_the_linear_normal_form_means_the_formula(data):
    net = data.draw(nets(max_places=4, max_transitions=4))
    formula = data.draw(formulas(net))
    markings = data.draw(markings_of(net, 20))
    compiled = compile_formula(formula, net)
    direct = compiled.holds(markings.T)
    assert list(direct) == [evaluate(formula, net, tuple(m)) for m in markings]
    assert list(compiled.fold(_Evaluate(markings.T))) == list(direct)
    node = compiled.nnf()
    assert isinstance(node, (bool, AllOf, AnyOf)) or hasattr(node, "bound")
    # every place the formula reads (POR visibility) is in `places`
    for f in [formula]:
        assert {net.index_of_place(p) for p in _places_in(f)} <= compiled.places


def _places_in(formula):
    if isinstance(formula, Compare):
        return set(formula.left.places) | set(formula.right.places)
    if isinstance(formula, Not):
        return _places_in(formula.operand)
    if isinstance(formula, (And, Or)):
        return set().union(*(_places_in(f) for f in formula.operands))
    return set()


# --------------------------------------------------------------------------
# the DSL

SERVER = """
const SLOTS = 2;
module Server(N) {
    places 'p{N}Idle', 'p{N}Busy';
    transitions 't{N}Start', 't{N}Stop';
    arcs { 'p{N}Idle' -> 't{N}Start' -> 'p{N}Busy' -> 't{N}Stop' -> 'p{N}Idle'; pSlots -> 't{N}Start';
           't{N}Stop' -> pSlots; }
    property '{N}_one_job' "the server holds one job at a time": AG tokens('p{N}Idle') + tokens('p{N}Busy') == 1;
}
module A = Server(A);
module B = Server(B);
module Pool { places pSlots; }
dynamics { m0 = { pAIdle: 1, pBIdle: 1, pSlots: SLOTS }; }
property both_busy: EF tokens(pABusy) >= 1 and tokens(pBBusy) >= 1;
property never_idle_both_without_slots: AG not (tokens(pSlots) == 0 and fireable(tAStart));
property slots: bound(pSlots);
property stuck: EF deadlock;
"""


def test_properties_of_a_template_are_instantiated_and_checked_in_their_scopes():
    model = load_text(SERVER, "server.pn").model
    assert [p.name for p in model.properties] == ["A_one_job", "B_one_job", "both_busy",
                                                  "never_idle_both_without_slots", "slots", "stuck"]
    assert model.properties[0].module == "A" and model.properties[0].places == ()
    report = analyse_model(model)
    by_scope = {(r.scope, r.name): {p.id: p.value for p in r.properties} for r in report.results}
    assert by_scope[("module", "A")] == {"A_one_job": True}
    assert by_scope[("module", "Pool")] == {}
    assert by_scope[("model", "server")] == {"A_one_job": True, "B_one_job": True, "both_busy": True,
                                            "never_idle_both_without_slots": True, "slots": 2, "stuck": False}


def test_a_property_text_reads_back_as_the_same_property():
    model = load_text(SERVER, "server.pn").model
    for prop in model.properties:
        again = load_text(SERVER + f"\nproperty again: {prop.text()};\n", "again.pn").model.properties[-1]
        assert (again.kind, again.formula, again.places) == (prop.kind, prop.formula, prop.places)


def test_the_cli_prints_properties_and_json_gives_ids_and_values(tmp_path, capsys):
    source = tmp_path / "server.pn"
    source.write_text(SERVER)
    assert main(["analyse", str(source), "--format", "json", "--no-progress"]) == 0
    model = json.loads(capsys.readouterr().out)["results"][-1]
    values = {p["id"]: p["value"] for p in model["properties"]}
    assert values["slots"] == 2 and values["both_busy"] is True
    witness = next(p for p in model["properties"] if p["id"] == "both_busy")["witness"]
    assert sorted(witness) == ["tAStart", "tBStart"]
    assert main(["analyse", str(source), "--no-progress"]) == 0
    assert "both_busy: true" in capsys.readouterr().out


# --------------------------------------------------------------------------
# the MCC XML reader


def test_mcc_formulas_read_with_their_ids_and_kinds():
    model = read_pnml(MCC / "Philosophers-PT-000005.pnml")
    found = read_properties(MCC / "properties" / "Philosophers-PT-000005" / "UpperBounds.xml", model)
    assert len(found) == 16 and {p.kind for p in found} == {BOUND}
    assert found[0].name == "Philosophers-PT-000005-UpperBounds-00"


def _xml(body: str) -> str:
    return ('<?xml version="1.0"?>\n<property-set xmlns="http://mcc.lip6.fr/">\n  <property>\n'
            '    <id>x-00</id>\n    <formula>\n' + body + '\n    </formula>\n  </property>\n</property-set>\n')


@pytest.mark.parametrize("body, message", [
    ("<exists-path><finally><integer-le><tokens-count><place>fork_1</place></tokens-count>"
     "<integer-constant>1</integer-constant></integer-le></finally></exists-path>",
     "unknown place 'fork_1' in the formula"),
    ("<all-paths><finally><true/></finally></all-paths>", "pnc checks EF, AG and place-bound formulas"),
    ("<exists-path><finally><until/></finally></exists-path>", "unknown element <until>"),
])
def test_mcc_reader_errors_say_where_and_what(tmp_path, body, message):
    path = tmp_path / "f.xml"
    path.write_text(_xml(body))
    with pytest.raises(PncError) as problem:
        read_properties(path, read_pnml(MCC / "Philosophers-PT-000005.pnml"))
    text = problem.value.render()
    assert message in text and f"{path}:" in text


def test_mcc_formulas_name_pnml_ids_which_may_differ_from_names(tmp_path, capsys):
    pnml = tmp_path / "n.pnml"
    pnml.write_text(
        '<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml"><net id="n" '
        'type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">'
        '<place id="P1"><name><text>ready</text></name><initialMarking><text>2</text></initialMarking></place>'
        '<place id="P2"><name><text>done</text></name></place>'
        '<transition id="T1"><name><text>work</text></name></transition>'
        '<arc id="a1" source="P1" target="T1"/><arc id="a2" source="T1" target="P2"/>'
        '</page></net></pnml>')
    xml = tmp_path / "f.xml"
    xml.write_text(_xml("<place-bound><place>P2</place></place-bound>"))
    assert main(["analyse", str(pnml), "--properties", str(xml), "--format", "json", "--no-progress"]) == 0
    (result,) = json.loads(capsys.readouterr().out)["results"]
    assert result["properties"][0]["id"] == "x-00" and result["properties"][0]["value"] == 2


def test_properties_only_stops_as_soon_as_everything_is_decided(capsys):
    net = MCC / "Kanban-PT-00005.pnml"
    formulas_file = MCC / "properties" / "Kanban-PT-00005" / "UpperBounds.xml"
    assert main(["analyse", str(net), "--properties", str(formulas_file), "--properties-only",
                 "--format", "json", "--no-progress"]) == 0
    (result,) = json.loads(capsys.readouterr().out)["results"]
    assert result["stop_reason"] == "decided" and result["explored_states"] < 2_546_432
    assert all(isinstance(p["value"], int) for p in result["properties"])


def test_unknown_is_stated_when_the_search_stops_early():
    model = read_pnml(MCC / "Kanban-PT-00005.pnml")
    props = read_properties(MCC / "properties" / "Kanban-PT-00005" / "ReachabilityFireability.xml", model)
    results = check_properties(net_of(model), props, max_states=1000)
    unknown = [r for r in results if r.value is None]
    assert unknown and all("max-states" in r.reason for r in unknown)


def test_the_printer_writes_properties_back(tmp_path):
    from pnc.backends.printer import print_model

    model = load_text(SERVER, "server.pn").model
    again = load_text(print_model(model), "printed.pn").model
    assert [(p.name, p.kind, p.formula, p.places, p.module, p.description) for p in again.properties] == \
        [(p.name, p.kind, p.formula, p.places, p.module, p.description) for p in model.properties]


class _View:
    """An engine's batch view, as the engines' protocol describes it."""

    def __init__(self, net, markings):
        self.net, self.markings = net, markings
        self.n = len(markings)

    def tokens(self, place):
        return self.markings[:, self.net.index_of_place(place)]

    def fireable(self, transition):
        return np.array([self.net.fireable(m)[self.net.index_of_transition(transition)] for m in self.markings])


@settings(max_examples=80, deadline=None)
@given(st.data())
def test_the_engines_predicate_protocol_means_the_formula(data):
    from pnc.analysis.formulas import Predicate

    net = data.draw(nets(max_places=4, max_transitions=4))
    formula = data.draw(formulas(net))
    markings = data.draw(markings_of(net, 12))
    predicate = Predicate(formula, net)
    expected = [evaluate(formula, net, tuple(m)) for m in markings]
    assert list(predicate.evaluate(_View(net, markings))) == expected
    assert list(predicate.negated().evaluate(_View(net, markings))) == [not e for e in expected]
    assert predicate.places <= set(net.places) and predicate.transitions <= set(net.transitions)


def test_each_property_kind_is_one_object_that_some_engine_answers():
    import pickle

    from pnc.analysis import engines
    from pnc.frontend.mcc import MCC_KINDS
    from pnc.model.properties import AG, KINDS, kind_of

    assert list(KINDS) == ["AG", "EF", "bound"]
    for keyword, kind in KINDS.items():
        assert str(kind) == keyword and kind_of(keyword) is kind and pickle.loads(pickle.dumps(kind)) is kind
        assert engines.answers("auto", kind) and engines.answers("explicit", kind)
        assert kind.mcc == () or MCC_KINDS[kind.mcc] is kind  # a kind of pnc's own has no MCC element
    assert [engines.refusal("por", kind) for kind in KINDS.values()] == \
        [None, None, "partial-order reduction does not preserve bounds"]
    assert Property("p", "AG", Truth(True)).kind is AG
    with pytest.raises(ValueError, match="no property kind 'AF'"):
        Property("p", "AF", Truth(True))
    # what a complete search says, per kind: EF φ is true when φ is reached, AG φ when not φ is not
    assert [(KINDS[k].value(True), KINDS[k].value(False)) for k in ("AG", "EF")] == [(False, True), (True, False)]
