"""Instances of one template whose verdicts agree are told once, in the
text, Markdown and HTML reports alike (issue 21: the humanoid's 22 axes
were 22 near-identical blocks); an instance whose verdicts differ keeps its
own block, and the JSON keeps every result."""

from __future__ import annotations

from pnc.analysis.analyse import analyse_model
from pnc.frontend.load import load_text
from pnc.reports import verdicts
from pnc.reports.html import analysis_html

AXES = """
module Axis(A) {
    places 'p{A}Idle', 'p{A}Busy';
    transitions 't{A}Go', 't{A}Back';
    arcs { 'p{A}Idle' -> 't{A}Go' -> 'p{A}Busy' -> 't{A}Back' -> 'p{A}Idle'; }
    property '{A}_one': AG tokens('p{A}Idle') + tokens('p{A}Busy') == 1;
}
module X = Axis(X);
module Y = Axis(Y);
module Z = Axis(Z);
module W = Axis(W);
module stuck { places pStuck; transitions tStuck; arcs { pStuck -> tStuck; } }
dynamics { m0 = { pXIdle: 1, pYIdle: 1, pZIdle: 1, pWIdle: 2, pStuck: 1 }; }
"""


def _report():
    model = load_text(AXES, "axes.pn").model
    return model, analyse_model(model)


def test_agreeing_instances_are_told_once_and_a_differing_one_alone():
    model, report = _report()
    text = verdicts.render_text(report)
    assert "the same verdicts for 3 of the 4 instances of Axis: X, Y, Z (told for X" in text
    assert "\nmodule X:" in text and "\nmodule Y:" not in text and "\nmodule Z:" not in text
    assert "\nmodule W:" in text  # two tokens: 2-bounded, and its property fails: its own block
    assert "\nmodule stuck:" in text and "\nmodel axes:" in text
    assert len(report.to_json()["results"]) == 6 and "own_names" not in report.to_json()["results"][0]
    assert report.to_json()["results"][0]["template"] == "Axis"


def test_markdown_and_html_group_the_same_instances():
    model, report = _report()
    markdown = verdicts.render_markdown(report)
    rows = [line for line in markdown.splitlines() if line.startswith("| module")]
    assert [row.split("|")[2].split()[0] for row in rows] == ["`X`", "`W`", "`stuck`"]
    assert "the same verdicts for 3 of the 4 instances of Axis: X, Y, Z" in rows[0]
    assert "## Properties of module `Y`" not in markdown and "## Properties of module `W`" in markdown
    page = analysis_html(report, model, pictures=False)
    assert "the same verdicts for 3 of the 4 instances of Axis: X, Y, Z" in page
    assert 'id="module-X"' in page and 'id="module-Y"' not in page and 'id="module-W"' in page


def test_all_instances_agreeing_say_all():
    model = load_text(AXES.replace("pWIdle: 2", "pWIdle: 1"), "axes.pn").model
    text = verdicts.render_text(analyse_model(model))
    assert "the same verdicts for all 4 instances of Axis: X, Y, Z, W (told for X" in text
    assert text.count("\nmodule ") == 2  # X for the four, and stuck


def test_a_witness_says_when_it_need_not_be_the_shortest():
    """--properties-only gives the explicit engine's shortest witness, as a
    full analysis does; the symbolic engine and partial-order reduction find
    a witness, often longer (paint_shop: 13 firings, 17 with POR, 23
    symbolic), and the report says so (issue 21)."""
    from pathlib import Path

    from pnc.reports import properties as words

    source = (Path(__file__).resolve().parents[1] / "models/examples/paint_shop.pn").read_text(encoding="utf-8")
    model = load_text(source + "\nproperty three: EF tokens(pShipped) >= 3;\n", "paint_shop.pn").model

    def answer(**options):
        result = next(r for r in analyse_model(model, **options).results if r.scope == "model")
        return next(p for p in result.properties if p.id == "three")

    full, only = answer(), answer(properties_only=True, reductions=False)
    assert full.value is True and only.witness == full.witness and len(full.witness) == 13
    assert words.witness_text(only)[0] == "after firing"
    # with the reductions one transition is pre-agglomerated with its consumers: the witness is shortest
    # on the reduced net, not necessarily on this one, and the report says so
    reduced = answer(properties_only=True)
    assert "pre-agglomerations" in reduced.reduction and reduced.value is True and len(reduced.witness) >= 13
    assert words.witness_text(reduced)[0].startswith("after firing (found on the reduced net")
    for engine in ("por", "symbolic"):
        other = answer(properties_only=True, engine=engine)
        assert other.value is True and len(other.witness) >= 13  # 17 and 23 when written
        assert "a shorter sequence may exist: --engine explicit finds the shortest" in words.witness_text(other)[0]
