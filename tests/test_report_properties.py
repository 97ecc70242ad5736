"""How the reports read the properties and the two semantics (pnc.reports.properties):
each property with its id, description, formula, answer, witness and method; each verdict
saying whether it also holds for the timed runs, and why not when it does not; the same
in the text, markdown and HTML reports."""

from __future__ import annotations

import re
import shutil
from dataclasses import replace

import pytest

from pnc.analysis.analyse import analyse_model
from pnc.frontend.load import load_text
from pnc.reports import properties as words
from pnc.reports.verdicts import render

SERVERS = """
const SLOTS = 2;
module Server(N) {
    places 'p{N}Idle', 'p{N}Busy';
    transitions 't{N}Start', 't{N}Stop';
    arcs { 'p{N}Idle' -> 't{N}Start' -> 'p{N}Busy' -> 't{N}Stop' -> 'p{N}Idle';
           pSlots -> 't{N}Start'; 't{N}Stop' -> pSlots; }
    property '{N}_one_job' "the server holds one job at a time":
        AG tokens('p{N}Idle') + tokens('p{N}Busy') == 1;
}
module A = Server(A);
module B = Server(B);
module Pool { places pSlots; }
dynamics { m0 = { pAIdle: 1, pBIdle: 1, pSlots: SLOTS }; ft = { tAStop: 2, tBStop: 3 }; }

property both_busy: EF tokens(pABusy) >= 1 and tokens(pBBusy) >= 1;
property slots: bound(pSlots);
property never_both "wrong on purpose": AG not (tokens(pABusy) >= 1 and tokens(pBBusy) >= 1);
"""


@pytest.fixture(scope="module")
def servers(tmp_path_factory):
    path = tmp_path_factory.mktemp("servers") / "servers.pn"
    path.write_text(SERVERS, encoding="utf-8")
    model = load_text(SERVERS, str(path)).model
    return model, analyse_model(model, progress=False)


def scope(report, name: str):
    return next(r for r in report.results if r.name == name)


def test_the_text_report_explains_the_two_semantics_once_and_marks_what_holds_for_timed_runs(servers):
    _, report = servers
    text = render(report, "text")
    assert text.count("Untimed runs: every order in which the transitions can fire") == 1
    model = text[text.index("model servers"):]
    assert "  bounded: yes   2-bounded   [timed too]" in model
    assert "  deadlock-free: yes   [timed too]" in model
    assert "  live (L4, every transition): yes\n" in model  # liveness is about the untimed runs only
    assert ("  timed runs: explored with tAStart, tAStop, tBStart, tBStop split into a start and a completion "
            "(16 markings): deadlock-free in every timed run") in model


def test_each_property_reads_as_its_answer_meaning_witness_and_timed_answer(servers):
    _, report = servers
    model = render(report, "text").split("model servers")[1]
    assert "  properties: 5 (3 true, 1 false, 1 bound)" in model
    assert '    A_one_job: true   "the server holds one job at a time"\n' in model
    assert ("      AG tokens(pAIdle) + tokens(pABusy) == 1: holds in every reachable marking, by exploring the "
            "reachable markings") in model
    # while tAStart fires, its token is in neither place: the timed answer says so, in words
    assert ("      timed runs: possibly false, if the firing times allow: tAStart starts (and tAStart is still "
            "firing: its inputs are taken, its outputs not given yet)") in model
    assert "    slots: 2   [timed too]\n      bound(pSlots): never more than 2 tokens in a reachable marking" in model
    never = model[model.index("    never_both"):]
    assert never.startswith('    never_both: false   "wrong on purpose"\n')
    assert "      after firing: tAStart tBStart\n" in never
    assert ("      timed runs: possibly false, if the firing times allow: tAStart starts, tBStart starts, "
            "tAStart completes, tBStart completes") in never


def test_a_deadlock_free_verdict_not_proven_for_timed_runs_says_why(servers):
    _, report = servers
    model = scope(report, "servers")
    stopped = replace(model, semantics={**model.semantics, "deadlock_free": ["untimed"]},
                      timed={**model.timed, "complete": False, "stop_reason": "time", "explored_states": 1234})
    assert words.deadlock_free_untimed_only(stopped) == (
        "not proven for the timed runs: their exploration ran out of time after 1,234 states")
    text = render(replace(report, results=[stopped]), "text")
    assert ("  deadlock-free: yes   [untimed only: not proven for the timed runs: their exploration ran out of "
            "time after 1,234 states]") in text
    assert "so only the verdicts marked \"timed too\" hold for them" in text
    assert words.deadlock_free_untimed_only(model) is None


def test_no_dead_transition_untimed_is_not_claimed_for_timed_runs(servers):
    _, report = servers
    model = scope(report, "servers")
    model = replace(model, semantics={**model.semantics, "dead_transitions": ["untimed", "timed"]})
    assert not model.dead_transitions and not words.timed_too(model, "dead_transitions")
    assert words.timed_too(replace(model, dead_transitions=["tX"]), "dead_transitions")


def test_timed_steps_name_starts_completions_and_what_is_still_firing():
    assert words.timed_steps(["tA", "tA:complete", "tB"], split=["tA"]) == "tA starts, tA completes, tB fires"
    assert words.timed_steps(["tA", "tB", "tB:complete"], split=["tA", "tB"]) == (
        "tA starts, tB starts, tB completes (and tA is still firing: its inputs are taken, its outputs not given yet)")
    assert words.timed_steps(["tA", "tB"], split=["tA", "tB"]).endswith("(and tA, tB are still firing)")


def test_the_markdown_report_has_a_properties_table_per_scope(servers):
    _, report = servers
    markdown = render(report, "markdown")
    assert "| model | `servers` | yes | 4 | 8 | yes, timed too | 2 | yes, timed too | yes | yes | 0 | 0 | " \
           "3 true, 1 false, 1 bound |" in markdown
    table = markdown[markdown.index("## Properties of model `servers`"):]
    assert "| property | untimed | timed runs | what it means | formula |" in table
    assert ("| `never_both` (wrong on purpose) | false | possibly false, if the firing times allow: tAStart starts, "
            "tBStart starts, tAStart completes, tBStart completes | violated in a reachable marking (after firing "
            "`tAStart tBStart`), by exploring the reachable markings | `AG not ((tokens(pABusy) >= 1) and "
            "(tokens(pBBusy) >= 1))` |") in table


def test_an_mcc_formula_gets_no_timed_answer_and_the_report_says_not_asked(tmp_path):
    from conftest import MCC

    from pnc.cli import main

    net = MCC / "Kanban-PT-00005.pnml"
    formulas = MCC / "properties" / "Kanban-PT-00005" / "UpperBounds.xml"
    out = tmp_path / "kanban.md"
    assert main(["analyse", str(net), "--properties", str(formulas), "--properties-only", "--format", "markdown",
                 "-o", str(out), "--no-progress"]) == 0
    rows = [line for line in out.read_text().splitlines() if line.startswith("| `Kanban-PT-00005-UpperBounds-")]
    assert len(rows) == 16 and all("| not asked (an untimed formula) |" in row for row in rows)
    assert all("never more than" in row for row in rows)


def test_the_html_report_shows_the_properties_and_which_runs_each_verdict_holds_for(servers, tmp_path):
    if shutil.which("dot") is None:
        pytest.skip("Graphviz's dot is not installed")
    from pnc.reports.html import analysis_html

    model, report = servers
    page = analysis_html(report, model)
    assert page.count("Untimed runs: every order") == 1
    assert '<td class="holds">untimed and timed runs</td>' in page and '<td class="holds">untimed runs</td>' in page
    assert "<h3>Properties: 3 true, 1 false, 1 bound</h3>" in page
    row = page[page.index("<code>never_both</code>"):]
    row = row[:row.index("</tr>")]
    assert '<div class="description">wrong on purpose</div>' in row and '<td class="no">false</td>' in row
    steps = re.findall(r'<li><code class="transition">(\w+)</code> <span class="where">([^<]+)</span>', row)
    assert [name for name, _ in steps] == ["tAStart", "tBStart"]
    lines = SERVERS.splitlines()
    declared = next(n for n, line in enumerate(lines, 1) if "transitions 't{N}Start'" in line)
    stated = next(n for n, line in enumerate(lines, 1) if line.startswith("property never_both"))
    assert all(where.endswith(f"servers.pn:{declared}:17") for _, where in steps)  # the template's declaration
    assert "stated at " in row and f"servers.pn:{stated}:10" in row
    assert re.search(r'<span class="\w+">AG</span> <span class="k">not</span>', row)  # the formula highlighted


INHIBITED = """
module m {
    places pX, pDone;
    transitions tA, tB, tC;
    arcs { tA -> pX; tB -> pX; pX -> tC -> pDone; }
    inhibitors { pX -o tA; pX -o tB; pDone -o tA * 3; pDone -o tB * 3; }
}
dynamics { ft = { tA: 1, tB: 1, tC: 5 }; stop_at = 30; }
"""


def test_possible_timed_deadlocks_and_raised_bounds_read_in_words():
    """docs/analysis.md's example: two starts at one instant overfill pX in a timed run."""
    text = render(analyse_model(load_text(INHIBITED, "m.pn").model, progress=False), "text")
    assert "    raised for the timed runs (tokens in flight): pX: 1 untimed, 2 timed, pDone: 3 untimed, 5 timed" in text
    assert ("  timed runs: explored with tA, tB, tC split into a start and a completion (66 markings): not proven "
            "deadlock-free; possible timed deadlocks (the firing times may rule them out):\n"
            "    pDone=3 after tA starts, tB starts, tA completes, tC starts,") in text
    assert "  deadlock-free: no\n" in text  # found in the untimed runs: no "timed too", no "untimed only" either
