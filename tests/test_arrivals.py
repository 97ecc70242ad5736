"""Plain tokens at given times (`--tokens PLACE@T1,T2`, or a CSV of time and
count): a button press.  The runtime (pnc simulate), the reference
simulator and the generated Python's host program agree on every schedule."""

from __future__ import annotations

import subprocess
import sys

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from pnc.cli import main
from pnc.errors import PncError
from pnc.frontend.load import load_text
from pnc.frontend.tokens import arrival_times, read_arrivals_csv
from pnc.pipeline import compile_model, reference_simulate, simulate
from pnc.simulation.run import format_trace
from pnc.simulation.trajectory import token_trajectories
from randomnets import seeded_model
from tools import require_tools

BUTTON = """
# each press of the button (a token from outside) asks for one 5 TU crossing phase
module crossing {
    places pButton, pIdle, pWalk;
    transitions tStart, tEnd;
    arcs { pButton -> tStart; pIdle -> tStart -> pWalk -> tEnd -> pIdle; }
    ports in pButton;
}
dynamics { m0 = { pIdle: 1 }; ft = { tEnd: 5 }; stop_at = 30; }
"""
MODEL = load_text(BUTTON, "button.pn").model
PRESSES = [(2000, "pButton", 1), (3500, "pButton", 2), (20000, "pButton", 1)]


def both(model, arrivals, until=None) -> str:
    runtime = format_trace(model, simulate(model, until=until, arrivals=arrivals))
    assert runtime == format_trace(model, reference_simulate(model, until=until, arrivals=arrivals))
    return runtime


def test_a_press_starts_at_its_time_and_later_ones_wait_their_turn():
    lines = both(MODEL, PRESSES).splitlines()
    starts = [line.split()[0] for line in lines if " start tStart" in line]
    assert starts == ["2.000", "7.000", "12.000", "20.000"]  # the clock stops at 2 though nothing else is due
    assert lines[-2:] == ["25.000 end quiescent", "25.000 marking pIdle=1"]


def test_a_press_at_or_after_the_end_never_arrives():
    lines = both(MODEL, [(30000, "pButton", 1), (31000, "pButton", 1)]).splitlines()
    assert lines == ["0.000 end quiescent", "0.000 marking pIdle=1"]


def test_the_counts_over_time_include_the_presses():
    run = simulate(MODEL, arrivals=PRESSES)
    counts = token_trajectories(MODEL, run, PRESSES)
    assert counts["pButton"] == ((0, 0), (2000, 0), (3500, 2), (7000, 1), (12000, 0), (20000, 0))
    assert {p: series[-1][1] for p, series in counts.items() if series[-1][1]} == dict(run.marking)


def test_too_many_tokens_is_the_usual_overflow_error():
    lines = both(MODEL, [(1000, "pButton", 2**40)]).splitlines()
    assert lines[-2] == "1.000 end error: token count overflow in pButton"


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 10_000), st.lists(st.tuples(st.integers(0, 40), st.integers(1, 3)), max_size=6))
def test_the_runtime_and_the_reference_agree_on_random_nets_and_schedules(seed, schedule):
    model = seeded_model(seed)
    plain = [p.name for p in model.places if not p.token_type]
    assume(plain)
    scale = 10 ** model.precision
    arrivals = sorted((tick * scale // 2, plain[(tick + count) % len(plain)], count) for tick, count in schedule)
    both(model, arrivals, until=25 * scale)


def test_the_cli_takes_times_and_csv_files(tmp_path, capsys):
    model = tmp_path / "button.pn"
    model.write_text(BUTTON)
    (tmp_path / "presses.csv").write_text("# presses\ntime, count\n2, 1\n3.5, 2\n20, 1\n")
    assert main(["simulate", str(model), "--tokens", "pButton@2,3.5,3.5,20"]) == 0
    by_times = capsys.readouterr().out
    assert main(["simulate", str(model), "--tokens", f"pButton={tmp_path / 'presses.csv'}"]) == 0
    assert capsys.readouterr().out == by_times == both(MODEL, PRESSES)


def test_the_generated_pythons_host_program_takes_the_same_schedule(tmp_path):
    compile_model(MODEL, tmp_path)
    (tmp_path / "presses.csv").write_text("time, count\n2, 1\n3.5, 2\n20, 1\n")
    for option in ("pButton@2,3.5,3.5,20", f"pButton={tmp_path / 'presses.csv'}"):
        out = subprocess.run([sys.executable, str(tmp_path / "button.py"), "--tokens", option],
                             capture_output=True, text=True, check=True).stdout
        assert out == both(MODEL, PRESSES)


def test_the_generated_pythons_host_program_says_which_line_of_a_schedule_is_wrong(tmp_path):
    """Exit 2 with file:line, as the C trace program does, not a SystemExit from the runtime's library."""
    compile_model(MODEL, tmp_path)
    bad, missing = tmp_path / "bad.csv", tmp_path / "missing.csv"
    bad.write_text("time, count\n2, 1\n3.5, x\n")
    for path, message in ((bad, f"{bad}:3: bad time or count"),
                          (missing, f"cannot read {missing}: [Errno 2] No such file or directory: '{missing}'")):
        run = subprocess.run([sys.executable, str(tmp_path / "button.py"), "--tokens", f"pButton={path}"],
                             capture_output=True, text=True)
        assert (run.returncode, run.stderr.splitlines()[-1]) == (2, f"button.py: error: {message}")


def test_bad_schedules_are_clear_errors(tmp_path):
    typed = load_text("token C { n: int; } module m { places pIn: C, pOut; transitions t; "
                      "arcs { pIn -> t -> pOut; } ports in pIn; }", "m.pn").model
    with pytest.raises(PncError, match="'pIn' is a typed place"):
        arrival_times(typed, "pIn", "1")
    with pytest.raises(PncError, match="'pButon' is not a place.*") as problem:
        arrival_times(MODEL, "pButon", "1")
    assert "did you mean 'pButton'?" in problem.value.render()
    with pytest.raises(PncError, match="non-negative time in TU with at most 3 decimals"):
        arrival_times(MODEL, "pButton", "1.2345")
    bad = tmp_path / "bad.csv"
    bad.write_text("time, presses\n1, 2\n")
    with pytest.raises(PncError) as problem:
        read_arrivals_csv(MODEL, "pButton", bad)
    assert "bad.csv:1:7: error: unexpected column 'presses'" in problem.value.render()


def test_the_c_trace_program_takes_the_same_schedule(tmp_path):
    """The C engine (`advance_to`) and the generated trace program: a CSV of time,count for a plain place."""
    
    from randomnets import compile_c, run_program

    require_tools("gcc")
    compile_model(MODEL, tmp_path)
    (tmp_path / "presses.csv").write_text("time, count\n2, 1\n3.5, 2\n20, 1\n")
    compile_c([tmp_path / "button_trace.c"], tmp_path / "trace")
    out = run_program([str(tmp_path / "trace"), "30", "pButton", str(tmp_path / "presses.csv")])
    assert out == both(MODEL, PRESSES)
