"""The wording of the analysis reports (pnc.reports.verdicts): each verdict
says what it holds for and why, in the text and the markdown report."""

from __future__ import annotations

from pnc.analysis.analyse import analyse_model
from pnc.analysis.requirements import REQUIREMENTS
from pnc.cli import build_parser
from pnc.frontend.load import load_text
from pnc.reports.verdicts import render

PRIORITIES_ONLY = """
module m {
    places pA, pB, pC;
    transitions t1, t2, t3;
    arcs { pA -> t1 -> pB; pA -> t2 -> pC; pB -> t3 -> pA; }
    var x: int = 0;
    logic t1 { firing_time = 2; on start { x = 4; } }
}
dynamics { m0 = { pA: 1 }; ip = { t1: 2 }; }
"""


def report_of(source: str, fmt: str) -> str:
    return render(analyse_model(load_text(source, "m.pn").model, progress=False), fmt)


def test_a_firing_time_is_not_a_guard_and_the_note_names_the_real_reason():
    text = report_of(PRIORITIES_ONLY, "text")
    assert "guarded transitions" not in text
    assert "deadlock-free: no   [for the P/T skeleton only]" in text
    assert text.count("why [for the P/T skeleton only]: priorities are ignored\n") == 1


def test_guards_are_named_as_the_reason():
    source = PRIORITIES_ONLY.replace("firing_time = 2;", "guard x < 3;").replace("ip = { t1: 2 };", "")
    text = report_of(source, "text")
    assert "guarded transitions: t1" in text
    assert "why [for the P/T skeleton only]: the guard of t1 is not evaluated\n" in text
    assert "[for the P/T skeleton only: the guard" not in text  # the reason is told once, not at each verdict


def test_one_firing_is_singular():
    text = report_of("module m { places p, q; transitions t; arcs { p -> t -> q; } } dynamics { m0 = { p: 1 }; }",
                     "text")
    assert "shortest trace (1 firing):" in text


def test_markdown_names_the_unbounded_places_and_how_they_grow():
    source = """module m { places pReady, pStore; transitions tProduce;
                  arcs { pReady -> tProduce -> pReady; tProduce -> pStore; } }
                dynamics { m0 = { pReady: 1 }; }"""
    markdown = report_of(source, "markdown")
    assert "## Unbounded places (ω) of model `m`\n\n- `pStore`: repeat tProduce from m0" in markdown


def test_markdown_says_what_is_approximated():
    markdown = report_of(PRIORITIES_ONLY, "markdown")
    assert "## What is approximated\n\n- model `m`: Deadlock-freedom" in markdown


def test_require_help_lists_every_property():
    analyse = build_parser()._subparsers._group_actions[0].choices["analyse"]
    (require,) = [a for a in analyse._actions if "--require" in a.option_strings]
    assert all(name in require.help for name in REQUIREMENTS)


def test_a_module_of_places_only_says_so_instead_of_unknown():
    from pathlib import Path

    from pnc.frontend.load import load

    model = load(Path(__file__).resolve().parents[1] / "models/examples/philosophers.pn").model
    text = render(analyse_model(model, module="table", progress=False), "text")
    assert "places only: no transition of its own to verify" in text and "unknown" not in text


def test_a_module_unbounded_only_alone_says_the_composed_model_is_bounded():
    from pathlib import Path

    from pnc.frontend.load import load
    from pnc.reports.html import analysis_html

    model = load(Path(__file__).resolve().parents[1] / "models" / "examples" / "traffic_light.pn").model
    report = analyse_model(model, progress=False)
    note = ("Module Main is unbounded when analysed alone, its input ports fed by an environment that does not wait "
            "for the rest of the machine; in the composed model its neighbours pace it, and every place is bounded "
            "(model traffic).")
    assert f"  {note}\n" in render(report, "text")
    assert note in analysis_html(report, model, pictures=False)
    assert "Module junction is unbounded" not in render(report, "text")  # bounded alone: nothing to explain
