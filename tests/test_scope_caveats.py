"""A verdict says its scope where it stands (issue 21, items 1, 3 and 4):
a module alone whose places another module changes, and a P/T skeleton
without its guards, are named in the verdict's own cell in the text,
markdown, HTML and JSON reports, and `--require` means one thing for every
kind of property."""

from __future__ import annotations

import json
from pathlib import Path

from pnc.analysis.analyse import analyse_model
from pnc.analysis.requirements import failed_requirements, parse_requirements
from pnc.cli import main
from pnc.frontend.load import load_text
from pnc.reports.html import analysis_html
from pnc.reports.verdicts import render

ALARM = """
module A { places pAIdle, pADone; transitions tA; arcs { pAIdle -> tA -> pADone; }
           inhibitors { pAlarm -o tA; }
           property a_never_alarmed: AG tokens(pAlarm) == 0; }
module B { places pAlarm, pBIdle; transitions tRaise; arcs { pBIdle -> tRaise -> pAlarm; } }
dynamics { m0 = { pAIdle: 1, pBIdle: 1 }; }
"""

GUARDED = """
module m {
    places pA, pB;
    transitions t1, t2;
    arcs { pA -> t1 -> pB; pB -> t2 -> pA; }
    var x: int = 0;
    logic t1 { guard x < 3; on start { x = x + 1; } }
}
dynamics { m0 = { pA: 1 }; }
"""

ALONE = "for module A alone; pAlarm is written by B"
SKELETON = "for the P/T skeleton only: the guard of t1 is not evaluated"


def analysed(source: str, **options):
    model = load_text(source, "m.pn").model
    return model, analyse_model(model, progress=False, **options)


def test_a_module_verdict_that_another_module_falsifies_is_scoped_in_every_format():
    model, report = analysed(ALARM)
    module_a = next(r for r in report.results if r.name == "A")
    assert module_a.written_elsewhere == {"pAlarm": ["B"]}
    text = render(report, "text")
    assert "a_never_alarmed: true   [timed too]   [for module A alone]" in text
    assert "analysed module A alone; pAlarm is written by B" in text  # why, once under the heading
    assert "deadlock-free: no   [for module A alone]" in text
    assert f"| true ({ALONE}) |" in render(report, "markdown")
    data = json.loads(render(report, "json"))["results"][0]
    assert data["properties"][0]["caveats"] == [ALONE] and data["caveats"]["deadlock_free"] == [ALONE]
    assert data["written_elsewhere"] == {"pAlarm": ["B"]}
    html = analysis_html(report, model, pictures=False)
    assert f'<td class="qualified">true<div class="caveat">{ALONE}</div></td>' in html
    # module B changes only its own places: nothing to say
    assert "[for module B alone" not in text


def test_require_on_a_module_alone_is_checked_again_on_the_composition():
    model, report = analysed(ALARM)
    wanted = parse_requirements("A:a_never_alarmed", model)
    assert failed_requirements(report, wanted) == [
        f"module A: property a_never_alarmed holds {ALONE}; the composed model m: fails"]
    _, alone = analysed(ALARM, module="A")
    assert failed_requirements(alone, wanted) == [
        f"module A: property a_never_alarmed holds {ALONE}; not checked on the composed model (analysed with --module)"]


def test_require_on_a_module_alone_is_met_when_the_composition_meets_it(capsys):
    mutex = Path(__file__).resolve().parents[1] / "models/examples/mutex.pn"
    assert main(["analyse", str(mutex), "--require", "deadlock-free,live", "--no-progress"]) == 0
    assert "[for module process1 alone]" in capsys.readouterr().out


def test_the_cli_fails_the_alarm_requirement(tmp_path, capsys):
    path = tmp_path / "alarm.pn"
    path.write_text(ALARM, encoding="utf-8")
    assert main(["analyse", str(path), "--require", "A:a_never_alarmed", "--no-progress"]) == 1
    assert f"requirement not met: module A: property a_never_alarmed holds {ALONE}" in capsys.readouterr().err


def test_a_skeleton_verdict_carries_its_caveat_in_its_own_cell():
    model, report = analysed(GUARDED)
    text = render(report, "text")
    assert "deadlock-free: yes   [timed too]   [for the P/T skeleton only]" in text
    assert text.count(f"why [{SKELETON.replace(': ', ']: ')}\n") == 1
    assert text.count("for the P/T skeleton only\" is about the net without its run-time logic") == 1
    assert "bounded: yes   1-bounded (safe)   [timed too]\n" in text  # bounds hold for the model itself
    assert f"| yes, timed too, {SKELETON} |" in render(report, "markdown")
    data = json.loads(render(report, "json"))["results"][0]
    assert data["caveats"]["deadlock_free"] == [SKELETON] and "bounded" not in data["caveats"]
    html = analysis_html(report, model, pictures=False)
    assert '<td class="qualified">yes <span class="timed">timed too</span> <span class="caveat" ' \
           f'title="{SKELETON}">for the P/T skeleton only</span></td>' in html
    assert f'<div class="caveat">{SKELETON}</div>' in html


PUMP = """
module m {
    places pFeed, pQueue, pPressed;
    transitions tFeed, tPress;
    arcs { pFeed -> tFeed -> pQueue; tFeed -> pFeed; pQueue -> tPress -> pPressed; tPress -> pQueue; }
    property pressed: bound(pPressed);
    property fed: bound(pFeed);
}
dynamics { m0 = { pFeed: 1 }; ft = { tFeed: 1, tPress: 1 }; }
"""


def test_require_fails_a_bound_property_that_is_unknown_or_unbounded():
    model, report = analysed(PUMP)
    assert [(p.id, p.value) for p in report.results[0].properties][1] == ("fed", 1)
    assert failed_requirements(report, parse_requirements("fed", model)) == []
    problems = failed_requirements(report, parse_requirements("pressed", model))
    assert problems and problems[0].startswith("model m: property pressed ")
    assert failed_requirements(report, parse_requirements("properties", model)) == problems


PUMP_FIRST = """
module m {
    places pFeed, pQueue, pPressed;
    transitions tFeed, tPress;
    arcs { pFeed -> tFeed -> pQueue; tFeed -> pFeed; pQueue -> tPress -> pPressed; }
}
dynamics { m0 = { pFeed: 1 }; }
"""


def replay(net, steps: list[str]):
    """The marking after firing `steps` from m0; None when one is not enabled."""
    marking = net.m0.copy()
    for name in steps:
        t = net.transitions.index(name)
        if (marking < net.pre[t]).any():
            return None
        marking = marking - net.pre[t] + net.post[t]
    return marking


def test_an_omega_witness_that_needs_another_place_pumped_replays_as_written():
    from pnc.analysis.analyse import skeleton

    model, report = analysed(PUMP_FIRST)
    r = report.results[0]
    assert r.pumping["pPressed"]["pump_first"] == ["pQueue"]
    written = "fire tFeed, then repeat tFeed tPress (each round pumps pQueue first, by its own loop tFeed)"
    assert f"ω pPressed: {written}" in render(report, "text")
    assert f"- `pPressed`: {written}" in render(report, "markdown")
    assert written in analysis_html(report, model, pictures=False)
    net, pressed = skeleton(model), 2
    rounds = [replay(net, ["tFeed"] + ["tFeed", "tPress"] * k) for k in (1, 2, 3)]
    assert all(m is not None for m in rounds)
    assert [int(m[pressed]) for m in rounds] == [1, 2, 3]


def test_properties_only_gives_the_timed_answers_a_full_analysis_gives():
    """--properties-only kept no timed answer: no "timed too" tag (issue 21)."""
    import re

    text = (Path(__file__).resolve().parents[1] / "docs/analysis.md").read_text(encoding="utf-8")
    source = re.search(r"## Properties\n.*?```pn\n(.*?)```", text, re.S).group(1)
    _, full = analysed(source, module=None)
    _, only = analysed(source, properties_only=True)
    composed = next(r for r in full.results if r.scope == "model")
    alone = next(r for r in only.results if r.scope == "model")
    from pnc.reports import properties as words

    assert [words.timed_text(p, alone) for p in alone.properties] == \
        [words.timed_text(p, composed) for p in composed.properties]
    assert [words.timed_text(p, alone) for p in alone.properties].count("timed too") == 3
    assert [p.witness for p in alone.properties] == [p.witness for p in composed.properties]
