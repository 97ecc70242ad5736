"""The Python API (`pnc.simulate`) takes what the CLI takes (issue 21, items
6 and 7): `until` in TU, plain tokens as a count or as times in TU (a button
press), records as dicts, and a bad value is a PncError that says what is
wrong, never a raw TypeError."""

from __future__ import annotations

import inspect
from pathlib import Path

import pytest

import pnc
from pnc.errors import PncError
from pnc.frontend.load import load_text
from pnc.simulation.run import format_trace

from conftest import one_transition_net

BUTTON = one_transition_net("m", "pButton", "tLight", "pLit", "ft = { tLight: 1 };")

RECORDS = """
enum Color { red, green }
token Tok { n: int; c: Color; }
module m {
    places pQ: Tok, pOut;
    transitions tTake;
    arcs { pQ -> tTake -> pOut; }
}
dynamics { ft = { tTake: 0.5 }; }
"""


def lines(model, **options) -> list[str]:
    return format_trace(model, pnc.simulate(model, **options)).splitlines()


def test_until_is_in_tu():
    model = load_text(BUTTON.replace("tLight: 1", "tLight: 10"), "m.pn").model  # still firing at the end
    assert lines(model, until=3, tokens={"pButton": 1})[-2] == "3.000 end stop"
    assert lines(model, until="2.5", tokens={"pButton": 1})[-2] == "2.500 end stop"


def test_plain_tokens_as_a_count_or_as_times_in_tu():
    model = load_text(BUTTON, "m.pn").model
    counted = lines(model, until=10, tokens={"pButton": 2})
    assert counted[-1] == "2.000 marking pLit=2"
    timed = lines(model, until=10, tokens={"pButton": [2, "12.5", (5, 2)]})
    assert [line for line in timed if "start" in line] == [
        "2.000 start tLight", "5.000 start tLight", "6.000 start tLight"]
    assert timed[-1] == "7.000 marking pLit=3"  # 12.5 TU is after the end of the run


def test_records_as_dicts():
    model = load_text(RECORDS, "m.pn").model
    run = pnc.simulate(model, until=5, tokens={"pQ": [{"n": 1, "c": "green"}, {"n": 2, "c": "red"}]})
    assert format_trace(model, run).splitlines()[-1] == "1.000 marking pOut=2"


@pytest.mark.parametrize("tokens, message", [
    ({"pButon": 2}, "pnc.simulate(tokens=...): 'pButon' is not a place of m"),
    ({"pButton": -1}, "'pButton': a count of tokens is >= 0, got -1"),
    ({"pButton": ["soon"]}, "expects a non-negative time in TU"),
    ({"pButton": 1.5}, "'pButton' holds plain tokens: give a count, a list of times in TU or a CSV path, got float"),
])
def test_bad_tokens_say_what_is_wrong(tokens, message):
    model = load_text(BUTTON, "m.pn").model
    with pytest.raises(PncError) as problem:
        pnc.simulate(model, until=1, tokens=tokens)
    assert message in str(problem.value)


def test_a_record_with_a_wrong_field_says_which():
    model = load_text(RECORDS, "m.pn").model
    with pytest.raises(PncError) as problem:
        pnc.simulate(model, until=1, tokens={"pQ": [{"n": 1, "colour": "red"}]})
    assert "a Tok token has the fields n, c; unknown: colour; missing: c" in str(problem.value)


TRAFFIC = str(Path(__file__).resolve().parents[1] / "models" / "examples" / "traffic_light.pn")


def test_the_simulate_limits_of_the_cli_bound_a_run_of_the_api():
    """max_events and max_memory_mib are --max-events and --max-memory, with the same defaults; the run
    stops where the CLI's would, with the same reason and trace."""
    from pnc import memory
    from pnc.cli import DEFAULT_MAX_EVENTS, build_parser

    defaults = inspect.signature(pnc.simulate).parameters
    options = build_parser().parse_args(["simulate", "m.pn"])
    assert defaults["max_events"].default == options.max_events == DEFAULT_MAX_EVENTS
    assert defaults["max_memory_mib"].default == options.max_memory
    model = pnc.load(TRAFFIC).model
    run = pnc.simulate(model, until=10**9, max_events=500)
    assert run.reason == "limit: 500 events (--max-events 500)"  # the 500th event ends its instant
    assert [e.kind for e in run.events[-2:]] == ["end", "marking"] and len(run.events) == 502
    with memory.probed_by(lambda: 8 << 30):
        assert pnc.simulate(model, until=10**9, max_memory_mib=64).reason == "limit: memory (--max-memory 64 MiB)"
    with memory.probed_by(lambda: 8 << 30):  # no ceiling: the run reaches its end
        assert pnc.simulate(model, until=100, max_memory_mib=None).reason == "stop"


@pytest.mark.parametrize("limits", [{"max_events": 0}, {"max_events": "5"}, {"max_memory_mib": -1},
                                    {"max_events": True}, {"max_memory_mib": 1.5}])
def test_a_bad_limit_is_a_pnc_error(limits):
    with pytest.raises(PncError, match=r"pnc.simulate\(max_\w+=\.\.\.\) takes a positive int or None"):
        pnc.simulate(load_text(BUTTON, "m.pn").model, until=1, **limits)


def test_the_verbs_take_what_load_returned(tmp_path: Path):
    """`pnc.simulate(pnc.load(path))` works as the model itself does; the LoadResult's warnings
    stay the caller's to show."""
    source = tmp_path / "button.pn"
    source.write_text(BUTTON)
    result = pnc.load(source)
    assert pnc.simulate(result, tokens={"pButton": [1, 2]}).events == pnc.simulate(
        result.model, tokens={"pButton": [1, 2]}).events
    assert verdicts(pnc.analyse(result)) == verdicts(pnc.analyse(result.model))
    written = pnc.compile(result, tmp_path / "out")
    assert {Path(path).name for path in written} == {Path(path).name for path in pnc.compile(result.model, tmp_path / "again")}


def verdicts(report) -> dict:
    """The report's JSON without the scopes' measured seconds."""
    answer = report.to_json()
    for scope in answer["results"]:
        scope.pop("seconds", None)
    return answer


@pytest.mark.parametrize("wrong", ["models/humanoid", 42, None])
def test_a_verb_given_no_model_says_what_to_pass(wrong):
    with pytest.raises(TypeError, match=r"pnc.load\(path\) or its .model"):
        pnc.simulate(wrong)
