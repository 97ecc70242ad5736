"""The rules of docs/semantics.md, one by one, on small hand-made models."""

from __future__ import annotations

import subprocess
import sys

import pytest

from pnc.cli import main
from pnc.errors import PncError
from pnc.model.evaluate import INT64_MAX
from pnc.frontend.load import load_text
from pnc.frontend.tokens import parse_time
from pnc.model.interface import command_place
from pnc.pipeline import reference_simulate, simulate
from pnc.simulation.run import format_trace


def trace(source: str, until: int | None = None, tokens=None) -> list[str]:
    """The trace of `pnc simulate` (the Python runtime over the IR), checked
    against the reference simulator's (the oracle) on every rule below."""
    model = load_text(source).model
    runtime = format_trace(model, simulate(model, until=until, tokens=tokens))
    assert runtime == format_trace(model, reference_simulate(model, until=until, tokens=tokens))
    return runtime.splitlines()


def test_inputs_leave_at_start_outputs_arrive_at_completion():
    lines = trace("""
        module m { places pA, pB; transitions tA, tB; arcs { pA -> tA -> pB; pB -> tB; } }
        dynamics { m0 = { pA: 1 }; ft = { tA: 2, tB: 1 }; stop_at = 10; }""")
    # a token deposited at t can start a firing at t
    assert lines == ["0.000 start tA", "2.000 complete tA", "2.000 start tB", "3.000 complete tB",
                     "3.000 end deadlock", "3.000 marking"]


def test_starts_are_tried_before_completions_at_one_instant():
    lines = trace("""
        module m { places pA, pG; transitions tA, tG; arcs { pA -> tA -> pA; pG -> tG; } }
        logic tG { guard now >= 1; }
        dynamics { m0 = { pA: 1, pG: 1 }; ft = { tA: 1, tG: 5 }; stop_at = 2; }""")
    assert lines[:4] == ["0.000 start tA", "1.000 start tG", "1.000 complete tA", "1.000 start tA"]


def test_a_transition_fires_one_at_a_time():
    lines = trace("""
        module m { places pA, pB; transitions tA; arcs { pA -> tA -> pB; } }
        dynamics { m0 = { pA: 3 }; ft = { tA: 1 }; stop_at = 10; }""")
    assert [l for l in lines if "start" in l] == ["0.000 start tA", "1.000 start tA", "2.000 start tA"]
    assert lines[-1] == "3.000 marking pB=3"


def test_higher_priority_starts_first_even_with_a_higher_index():
    lines = trace("""
        module m { places p; transitions tLow, tHigh; arcs { p -> tLow; p -> tHigh; } }
        dynamics { m0 = { p: 1 }; ft = { allothers: 1 }; ip = { tHigh: 2 }; stop_at = 5; }""")
    assert lines[0] == "0.000 start tHigh"
    assert not any("tLow" in l for l in lines)


def test_equal_priorities_are_broken_by_the_lower_index():
    lines = trace("""
        module m { places p; transitions tFirst, tSecond; arcs { p -> tSecond; p -> tFirst; } }
        dynamics { m0 = { p: 1 }; ft = { allothers: 1 }; stop_at = 5; }""")
    assert lines[0] == "0.000 start tFirst"


def test_enabledness_is_rechecked_after_each_start():
    lines = trace("""
        module m { places p, q; transitions t1, t2; arcs { p -> t1 -> q; p -> t2; } }
        dynamics { m0 = { p: 1 }; ft = { allothers: 1 }; stop_at = 5; }""")
    assert lines[:2] == ["0.000 start t1", "1.000 complete t1"]


@pytest.mark.parametrize("weight, fires", [(2, False), (3, True)])
def test_an_inhibitor_allows_firing_only_below_its_weight(weight, fires):
    lines = trace(f"""
        module m {{ places pI, pA; transitions t; arcs {{ pA -> t; }} inhibitors {{ pI -o t * {weight}; }} }}
        dynamics {{ m0 = {{ pI: 2, pA: 1 }}; ft = {{ t: 1 }}; stop_at = 5; }}""")
    assert ("0.000 start t" in lines) == fires


def test_nothing_happens_at_stop_at_itself():
    lines = trace("""
        module m { places p; transitions t; arcs { p -> t -> p; } }
        dynamics { m0 = { p: 1 }; ft = { t: 1 }; stop_at = 2; }""")
    # the firing that started at 1 is still in flight at the stop
    assert lines == ["0.000 start t", "1.000 complete t", "1.000 start t", "2.000 end stop", "2.000 marking firing t@2.000"]


def test_until_overrides_stop_at():
    model = load_text("""
        module m { places p; transitions t; arcs { p -> t -> p; } }
        dynamics { m0 = { p: 1 }; ft = { t: 1 }; stop_at = 2; }""").model
    assert format_trace(model, simulate(model, until=1500)).splitlines()[-2] == "1.500 end stop"


def test_deadlock_reports_time_and_marking():
    lines = trace("""
        module m { places pA, pB, pC; transitions t; arcs { pA -> t -> pB; pC -> t; } }
        dynamics { m0 = { pA: 2, pC: 1 }; ft = { t: 0.25 }; stop_at = 100; }""")
    assert lines[-2:] == ["0.250 end deadlock", "0.250 marking pA=1 pB=1"]


def test_a_zero_time_cycle_is_a_zeno_error():
    lines = trace("""
        module m { places p; transitions t; arcs { p -> t -> p; } }
        dynamics { m0 = { p: 1 }; stop_at = 1; }""")
    assert lines[-2] == "0.000 end error: zeno: more than 100000 events at one instant"


def test_completions_at_one_instant_go_by_start_order():
    lines = trace("""
        module m { places a, b; transitions tSlow, tFast; arcs { a -> tSlow; b -> tFast; } }
        dynamics { m0 = { a: 1, b: 1 }; ft = { tSlow: 1, tFast: 1 }; ip = { tFast: 1 }; stop_at = 5; }""")
    assert lines[:4] == ["0.000 start tFast", "0.000 start tSlow", "1.000 complete tFast", "1.000 complete tSlow"]


def test_guard_reading_now_starts_exactly_at_its_time():
    lines = trace("""
        module m { places p; transitions t; arcs { p -> t; } }
        logic t { guard now >= 2.125; }
        dynamics { m0 = { p: 1 }; ft = { t: 1 }; stop_at = 5; }""")
    assert lines[0] == "2.125 start t"


SELECTS = """
    enum Color { red, green }
    token Tok { n: int; c: Color; }
    var total: int = 0;
    module m {
        places pQ: Tok, pOut: Tok;
        transitions tPick;
        arcs { pQ -> tPick -> pOut; }
    }
    logic tPick {
        select k from pQ where k.c == green;
        on start { total = total + k.n; }
    }
    dynamics { m0 = { pQ: [Tok{n: 1, c: red}, Tok{n: 2, c: green}, Tok{n: 4, c: green}] }; ft = { tPick: 1 }; stop_at = 10; }
"""


def test_select_takes_the_first_matching_token_in_fifo_order():
    lines = trace(SELECTS)
    assert lines[0] == "0.000 start tPick total=2"
    assert lines[2] == "1.000 start tPick total=6"
    assert lines[-2:] == ["2.000 end deadlock", "2.000 marking pQ=1 pOut=2"]


def test_outputs_into_a_typed_place_copy_the_selected_token():
    model = load_text(SELECTS).model
    run = simulate(model)
    assert run.reason == "deadlock"
    # the remaining token is the red one: the two green ones moved on
    assert dict(run.variables)["total"] == 6


def test_pushed_tokens_arrive_at_time_zero():
    model = load_text(SELECTS).model
    from pnc.model import EnumValue, TokenValue

    extra = TokenValue("Tok", (8, EnumValue("Color", "green")))
    run = simulate(model, tokens={"pQ": [extra]})
    assert dict(run.variables)["total"] == 14


ERRORS = """
    var x: int = 0 in 0 .. 2;
    var d: int = 0;
    module m { places p; transitions t; arcs { p -> t -> p; } }
    logic t { on complete { %s } }
    dynamics { m0 = { p: 1 }; ft = { t: 1 }; stop_at = 10; }
"""


@pytest.mark.parametrize("body, message", [
    ("x = x + 1;", "x out of range in t"),
    ("d = 1 / d;", "division by zero in t"),
    ("d = 9223372036854775807; d = d + 1;", "overflow in t"),
    ('fail "stop here";', "fail in t: stop here"),
])
def test_run_time_errors_end_the_run_with_their_message(body, message):
    lines = trace(ERRORS % body)
    assert lines[-2].endswith("end error: " + message)


def test_warn_lines_come_before_their_event():
    lines = trace(ERRORS % 'warn "careful";')
    assert lines[1:3] == ["1.000 warn t careful", "1.000 complete t"]


def test_negative_firing_time_is_an_error():
    lines = trace("""
        module m { places p; transitions t; arcs { p -> t; } }
        logic t { firing_time = 0 - 1; }
        dynamics { m0 = { p: 1 }; stop_at = 10; }""")
    assert lines[-2] == "0.000 end error: negative firing time in t"


def test_queue_overflow_is_reported_never_silent():
    lines = trace("""
        token Tok { n: int; }
        module m { places pQ: Tok[2], pR: Tok[1]; transitions t; arcs { pQ -> t -> pR; } }
        logic t { select k from pQ; }
        dynamics { m0 = { pQ: [Tok{n: 1}, Tok{n: 2}] }; ft = { t: 1 }; stop_at = 10; }""")
    assert lines[-2] == "2.000 end error: queue overflow in pR"


def test_parse_time_is_exact_and_checked():
    assert parse_time("60.25", 3) == 60250
    assert parse_time("7", 0) == 7
    with pytest.raises(PncError):
        parse_time("1.2345", 3)
    with pytest.raises(PncError):
        parse_time("-1", 3)


def test_completion_time_overflow_is_an_error():
    lines = trace(f"""
        module m {{ places p; transitions t; arcs {{ p -> t; }} }}
        logic t {{ firing_time = {INT64_MAX // 1000}; }}
        dynamics {{ m0 = {{ p: 1 }}; stop_at = 10; }}""", until=5)
    assert lines[0] == "0.000 start t"
    lines = trace("""
        module m { places p, q; transitions t, u; arcs { q -> u -> p; p -> t; } }
        logic t { firing_time = 9223372036854775; }
        dynamics { m0 = { q: 1 }; ft = { u: 1 }; stop_at = 10; }""")
    assert lines[-2] == "1.000 end error: overflow in t"


# --------------------------------------------------------------------------
# The command line


def test_cli_simulate_writes_the_trace(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_text("module m { places p; transitions t; arcs { p -> t; } }\n"
                     "dynamics { m0 = { p: 1 }; ft = { t: 1 }; stop_at = 3; }\n", encoding="utf-8")
    assert main(["simulate", str(model)]) == 0
    assert capsys.readouterr().out.splitlines() == ["0.000 start t", "1.000 complete t", "1.000 end deadlock",
                                                    "1.000 marking"]
    out = tmp_path / "trace.txt"
    assert main(["simulate", str(model), "--until", "0.5", "--trace", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == "0.000 start t\n0.500 end stop\n0.500 marking firing t@1.000\n"


def test_cli_simulate_exit_status_on_bad_input_and_run_errors(tmp_path):
    model = tmp_path / "m.pn"
    model.write_text(ERRORS % "x = x + 3;", encoding="utf-8")
    bad_until = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(model), "--until", "soon"],
                               capture_output=True, text=True)
    assert bad_until.returncode == 2 and "--until expects" in bad_until.stderr and "Traceback" not in bad_until.stderr
    failing = subprocess.run([sys.executable, "-m", "pnc.cli", "simulate", str(model)], capture_output=True, text=True)
    assert failing.returncode == 1 and "end error: x out of range in t" in failing.stdout


def test_cli_tokens_and_commands(tmp_path, capsys):
    model = tmp_path / "m.pn"
    model.write_text(SELECTS.replace("places pQ: Tok", "ports in pQ;\n        places pQ: Tok"), encoding="utf-8")
    csv = tmp_path / "more.csv"
    csv.write_text("# extra tokens\nc, n\nGREEN, 8\n", encoding="utf-8")
    assert main(["simulate", str(model), "--tokens", f"pQ={csv}"]) == 0
    assert "total=14" in capsys.readouterr().out
    assert main(["simulate", str(model), "--commands", str(csv)]) == 0
    assert "total=14" in capsys.readouterr().out
    assert main(["simulate", str(model), "--tokens", f"pQQ={csv}"]) == 2
    assert "did you mean 'pQ'" in capsys.readouterr().err


def test_command_place_must_be_unique():
    model = load_text(SELECTS).model
    with pytest.raises(PncError, match="candidates: none"):
        command_place(model)


def test_a_long_wait_on_the_clock_is_cheap_and_exact(count_calls):
    from pnc.simulation.reference import Simulator

    instants = count_calls(Simulator, "_next_instant")
    lines = trace("""
        var late: bool = false;
        module m { places p, q; transitions t, u; arcs { p -> t; q -> u; } }
        logic t { guard now >= 400.125 and not late; }
        logic u { guard now == 3.5 or now > 1000; }
        dynamics { m0 = { p: 1, q: 1 }; ft = { t: 1, u: 1 }; stop_at = 500; }""")
    assert lines[:2] == ["3.500 start u", "4.500 complete u"]
    assert lines[2] == "400.125 start t"
    assert instants() <= 10  # the clock jumps to the next wake-up: 500 000 ticks are skipped, not polled
