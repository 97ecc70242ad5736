"""The parser: what the DSL says becomes the right model objects."""

from __future__ import annotations

import pytest

from pnc.errors import PncError
from pnc.model import FIXED, INT, Binary, Call, EnumValue, Field, Literal, TokenValue, VarRef
from pnc.model.arcs import ArcKind
from pnc.frontend.load import load, load_text

FACTORY = """
module producer "Produce items" {
    places pIdle, pBuffer;
    transitions tProduce;
    arcs { pIdle -> tProduce -> pIdle; tProduce -> pBuffer * 2; }
    ports out pBuffer;
}
module consumer {
    places pBuffer, 'p-Done+';
    transitions 'tConsume';
    arcs { 'pBuffer', 'tConsume', 2,  'tConsume', 'p-Done+', 1; }
    inhibitors { 'p-Done+' -o tProduce * 5; }
    ports in pBuffer;
}
model factory { modules producer, consumer; }
dynamics { m0 = { pIdle: 1 }; ft = { tProduce: 1.5, allothers: 0.25 }; ip = { tConsume: 2 }; STOP_AT = 100; }
"""


def test_modules_compose_and_shared_places_merge():
    model = load_text(FACTORY, "factory.pn").model
    assert model.name == "factory"
    assert [p.name for p in model.places] == ["pIdle", "pBuffer", "p-Done+"]
    assert [t.name for t in model.transitions] == ["tProduce", "tConsume"]
    assert model.place("pBuffer").module == "producer"
    assert [m.title for m in model.modules] == ["Produce items", ""]


def test_chains_triples_weights_and_inhibitors():
    model = load_text(FACTORY, "factory.pn").model
    arcs = [(a.source, a.target, a.weight, a.kind is ArcKind.INHIBITOR) for a in model.arcs]
    assert arcs == [
        ("pIdle", "tProduce", 1, False), ("tProduce", "pIdle", 1, False), ("tProduce", "pBuffer", 2, False),
        ("pBuffer", "tConsume", 2, False), ("tConsume", "p-Done+", 1, False), ("p-Done+", "tProduce", 5, True),
    ]


def test_ports_and_dynamics_in_ticks():
    model = load_text(FACTORY, "factory.pn").model
    assert [(p.place, p.direction) for p in model.ports] == [("pBuffer", "out"), ("pBuffer", "in")]
    dyn = model.dynamics
    assert dyn.m0 == (("pIdle", 1),)
    assert dyn.firing_times == (("tProduce", 1500),) and dyn.default_firing_time == 250
    assert dyn.priorities == (("tConsume", 2),) and dyn.stop_at == 100_000
    assert model.firing_time("tConsume") == 250 and model.priority("tProduce") == 0


def test_spans_point_at_the_text():
    model = load_text(FACTORY, "factory.pn").model
    span = model.transition("tConsume").span
    assert (span.file, span.line, span.column) == ("factory.pn", 10, 17)
    assert model.arcs[0].span.line == 5


def test_without_model_block_every_module_is_composed_in_order():
    model = load_text("module b { places x; } module a { places y; }", "two.pn").model
    assert [m.name for m in model.modules] == ["b", "a"] and model.name == "two"


LOGIC = """
precision 2;
enum Axis { alpha, beta }
enum Other { beta, gamma }
token Command { axis: Axis; degrees: fixed; n: int; }
const DELTA: fixed = 0.5;
const STEPS = 2 * 3;
var angle: fixed = 0 in -70 .. 70.5;
var count: int = 0;
module m { places pQ: Command[4], pDone; transitions t; arcs { pQ -> t -> pDone; } }
logic t {
    select cmd from pQ where cmd.axis == alpha and cmd.n > 0;
    guard now >= 1 and tokens(pDone) < STEPS;
    on start { angle = clamp(angle + cmd.degrees, -70, 70); count = count + 1; }
    firing_time = cmd.degrees / cmd.n - DELTA;
    on complete { if count > 2 { warn "many"; } else { count = 0; } }
}
dynamics { m0 = { pQ: [Command{axis: Axis.alpha, degrees: 5, n: 2}, Command{n: 1, degrees: -2.5, axis: beta}] }; }
"""


def test_logic_is_resolved_and_typed():
    model = load_text(LOGIC, "logic.pn").model
    logic = model.logic_of("t")
    where = logic.selects[0].where
    assert isinstance(where, Binary) and where.type.kind == "bool"
    assert where.left.left == Field("cmd", "axis", span=where.left.left.span, type=where.left.left.type)
    assert where.left.right.value == EnumValue("Axis", "alpha")
    assign = logic.on_start[0]
    assert assign.var == "angle" and assign.value.type == FIXED
    clamp = assign.value
    assert isinstance(clamp, Call) and [a.value for a in clamp.args[1:]] == [-7000, 7000]
    # int -> fixed promotion is explicit: cmd.degrees / fixed(cmd.n)
    division = logic.firing_time.left
    assert division.right == Call("fixed", (division.right.args[0],), span=division.right.span, type=FIXED)
    assert logic.firing_time.right == Literal(50, span=logic.firing_time.right.span, type=FIXED)
    assert isinstance(logic.on_start[1].value.left, VarRef) and logic.on_start[1].value.type == INT


def test_constants_variables_and_token_values():
    model = load_text(LOGIC, "logic.pn").model
    assert [(c.name, c.value) for c in model.constants] == [("DELTA", 50), ("STEPS", 6)]
    angle = model.variables[0]
    assert (angle.initial, angle.low, angle.high) == (0, -7000, 7050)
    assert model.place("pQ").capacity == 4 and model.place("pQ").token_type == "Command"
    tokens = dict(model.dynamics.m0)["pQ"]
    assert tokens == (TokenValue("Command", (EnumValue("Axis", "alpha"), 500, 2)),
                      TokenValue("Command", (EnumValue("Axis", "beta"), -250, 1)))


def test_shared_enum_member_takes_its_type_from_the_context():
    model = load_text(LOGIC.replace("cmd.axis == alpha", "cmd.axis == beta"), "logic.pn").model
    assert model.logic[0].selects[0].where.left.right.value == EnumValue("Axis", "beta")
    with pytest.raises(PncError, match="member of several enums"):
        load_text(LOGIC.replace("guard now >= 1", "guard beta == beta"), "logic.pn")


TEMPLATE = """
module Axis(L, A, LO, HI) "{L} {A}" {
    places 'p{L}{A}', 'p{L}{A}+';
    transitions 't{L}{A}+';
    arcs { 'p{L}{A}' -> 't{L}{A}+' -> 'p{L}{A}+'; }
    var {L}.{A}: fixed = 0 in LO .. HI;
    logic 't{L}{A}+' { on complete { {L}.{A} = min({L}.{A} + 0.5, HI); } }
}
module HNa = Axis(HN, alpha, -70, 70);
module HNb = Axis(HN, beta, -40, 30.5);
"""


def test_template_instances_are_ordinary_modules():
    model = load_text(TEMPLATE, "t.pn").model
    assert [m.name for m in model.modules] == ["HNa", "HNb"]
    assert [p.name for p in model.places] == ["pHNalpha", "pHNalpha+", "pHNbeta", "pHNbeta+"]
    assert model.modules[1].title == "HN beta"
    assert [(v.name, v.low, v.high, v.module) for v in model.variables] == [
        ("HN.alpha", -70000, 70000, "HNa"), ("HN.beta", -40000, 30500, "HNb")]
    assert [lg.transition for lg in model.logic] == ["tHNalpha+", "tHNbeta+"]
    assert model.logic[1].on_complete[0].value.args[1].value == 30500


def test_directory_and_imports(tmp_path):
    (tmp_path / "b.pn").write_text('import "sub/shared.pn";\nmodule b { places p; transitions t; arcs { p -> t; } }')
    (tmp_path / "a.pn").write_text("module a { places p; transitions u; arcs { u -> p; } }")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "shared.pn").write_text('import "../b.pn";\ndynamics { m0 = { p: 2 }; }')
    model = load(tmp_path).model
    assert [m.name for m in model.modules] == ["a", "b"]
    assert model.dynamics.m0 == (("p", 2),)
    assert [s.path for s in model.sources] == ["a.pn", "b.pn", "sub/shared.pn"]
    assert model.name == tmp_path.name
    with pytest.raises(PncError) as outside:  # ../b.pn is outside the folder of the file given
        load(tmp_path / "sub" / "shared.pn")
    assert outside.value.diagnostics[0].span.line == 1 and "--allow-root" in outside.value.diagnostics[0].hint
    single = load(tmp_path / "sub" / "shared.pn", allow_roots=[tmp_path]).model
    assert [s.path for s in single.sources] == ["shared.pn", "../b.pn"]


def test_missing_import_is_a_located_error(tmp_path):
    (tmp_path / "m.pn").write_text('import "nope.pn";\n')
    with pytest.raises(PncError) as problem:
        load(tmp_path / "m.pn")
    assert problem.value.diagnostics[0].span.line == 1
    assert "cannot find the imported file" in problem.value.diagnostics[0].message


def test_grammar_is_shipped_as_package_data():
    from pnc.resources import data_dir

    assert "module_def" in (data_dir("grammar") / "pnc.lark").read_text()


def test_humanoid_model_checks_without_errors():
    from pathlib import Path

    result = load(Path(__file__).resolve().parent.parent / "models" / "humanoid")
    assert len(result.model.modules) > 2 and len(result.model.transitions) > 9
    assert all(w.severity == "warning" for w in result.warnings)


def test_no_lark_object_leaks_into_the_model():
    from dataclasses import fields, is_dataclass

    import lark

    def walk(value, path="model"):
        assert not isinstance(value, (lark.Token, lark.Tree)), path
        if isinstance(value, tuple):
            for i, item in enumerate(value):
                walk(item, f"{path}[{i}]")
        elif is_dataclass(value) and not isinstance(value, type):
            for f in fields(value):
                walk(getattr(value, f.name), f"{path}.{f.name}")

    for text in (FACTORY, LOGIC, TEMPLATE):
        walk(load_text(text, "x.pn").model)
