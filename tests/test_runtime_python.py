"""pnc's Python runtime (pnc/runtime/engine.py) on its own: hand-written
tables, no model, no compiler; and it passes the linter.

The differential tests (test_differential.py) prove it agrees with the
reference simulator on many models; these pin what the engine itself
promises: its event-driven re-examination, wake-ups on the clock, and clear
API errors.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from pnc.runtime import engine
from pnc.runtime.engine import APIError, Controller, Program

RUNTIME = Path(engine.__file__)


def tables(**changes) -> dict:
    """A producer/consumer: tProduce (ft 1) puts a token into pBuf, tConsume
    (ft 0.5) takes it; pCmd is a typed input place (Cmd: axis enum, degrees
    fixed) that nothing reads.  Precision 3."""
    base = dict(
        name="tiny", precision=3, scale=1000, max_events=100, counter_max=255, default_until=5000,
        command_place="pCmd", semantics="pnc",
        places=("pIdle", "pBuf", "pCmd"), m0=(1, 0, 0), inputs=(2,), capacity={2: 2},
        place_records={2: "Cmd"}, queues0={2: []},
        record_fields={2: (("axis", "enum", 0, None, None), ("degrees", "fixed", -1, -90000, 90000))},
        readers=((0,), (1,), ()),
        transitions=("tProduce", "tConsume"), firing_time=(1000, 500), scan_order=(0, 1), clock=(False, False),
        pre=(((0, 1, -1, -1),), ((1, 1, -1, -1),)), post=(((0, 1, -1), (1, 1, -1)), ()), output=(None, None),
        inhibit=((), ()),
        after_start=((), ()), after_complete=((0, 1), (0, 1)),
        writes_start=((), ()), writes_complete=((), ()),
        variables=(), var_kinds=(), var_enums=(), var_init=(), enum_members=(("alpha", "beta"),),
        slot_count=0, warn_messages=(), fail_messages=(), logic=(), logic_rows=(None, None))
    base.update(changes)
    return base


def run(program: Program, until: int) -> list[str]:
    controller = Controller(program)
    lines: list[str] = []
    controller.trace = lines.append
    controller.run_until_ticks(until)
    controller.finish_ticks(until)
    return lines


def test_a_hand_written_program_runs_the_timed_semantics():
    assert run(Program(**tables()), 2600) == [
        "0.000 start tProduce", "1.000 complete tProduce", "1.000 start tProduce", "1.000 start tConsume",
        "1.500 complete tConsume", "2.000 complete tProduce", "2.000 start tProduce", "2.000 start tConsume",
        "2.500 complete tConsume", "2.600 end stop", "2.600 marking firing tProduce@3.000"]


def test_only_the_transitions_an_event_touches_are_re_examined():
    """tConsume's guard runs when pBuf changes (a completion of tProduce), not at every event."""
    calls = []

    def consume_logic():
        def try_(c):
            calls.append(c.now)
            return True
        return try_, None, None, None

    program = Program(**tables(logic=(consume_logic,), logic_rows=(None, (0, ())),
                               after_complete=((0, 1), (0,))))  # tConsume's completion changes nothing it reads
    lines = run(program, 3500)
    assert lines[-2] == "3.500 end stop"
    # its guard runs only once pBuf holds a token, after each completion of tProduce; never at 1.5, 2.5
    assert calls == [1000, 2000, 3000]


def test_a_guard_on_the_clock_wakes_up_at_its_time_without_polling():
    """`guard now >= 1.25` on tProduce: one check at 0 gives the wake-up 1250, the next is at 1250."""
    calls = []

    def produce_logic(bound):
        def try_(c):
            calls.append(c.now)
            return c.now >= bound

        def wake(c):
            return max(c.now + 1, bound)
        return try_, wake, None, None

    program = Program(**tables(logic=(produce_logic,), logic_rows=((0, (1250,)), None), clock=(True, False)))
    lines = run(program, 2000)
    assert lines[0] == "1.250 start tProduce"
    assert calls == [0, 1250]


def test_a_dead_run_waiting_for_input_is_quiescent_and_a_closed_one_deadlocked():
    program = Program(**tables(m0=(0, 0, 0)))
    assert run(program, 1000)[-2:] == ["0.000 end quiescent", "0.000 marking"]
    controller = Controller(program)
    assert controller.push("pCmd", {"axis": "beta", "degrees": "12.5"})
    controller.run_until_ticks(1000)
    controller.finish_ticks(1000)
    assert [e.line for e in controller.events()] == ["0.000 end deadlock", "0.000 marking pCmd=1"]
    closed = Program(**tables(m0=(0, 0, 0), inputs=()))
    assert run(closed, 1000)[-2] == "0.000 end deadlock"


@pytest.mark.parametrize("call, message", [
    (lambda c: c.push("pRaw", {}), "tiny has no place 'pRaw'"),
    (lambda c: c.push("pBuff", {}), "did you mean 'pBuf'?"),
    (lambda c: c.push("pBuf", {}), "push: pBuf holds plain tokens, not records; use add_tokens('pBuf', n)"),
    (lambda c: c.push("pCmd", {"axis": "beta"}), "a Cmd token needs degrees (its fields: axis, degrees)"),
    (lambda c: c.push("pCmd", {"axis": "beta", "degrees": 1, "speed": 2}), "Cmd has no field 'speed'"),
    (lambda c: c.push("pCmd", {"axis": "gamma", "degrees": 1}), "Cmd.axis: 'gamma' is not one of alpha, beta"),
    (lambda c: c.push("pCmd", {"axis": "beta", "degrees": "0.0001"}), "Cmd.degrees: '0.0001' has more than 3"),
    (lambda c: c.push("pCmd", {"axis": "beta", "degrees": "x"}), "Cmd.degrees: 'x' is not a number"),
    (lambda c: c.push("pCmd", [1, 2]), "pCmd: a Cmd token is a dict {field: value}"),
    (lambda c: c.push("pCmd", {"axis": "beta", "degrees": 91}),
     "Cmd.degrees: 91 is outside its range -90.000 .. 90.000"),
    (lambda c: c.push("pCmd", (0, 90001)), "Cmd.degrees: 90001 is outside its range"),
    (lambda c: c.add_tokens("pCmd", 1), "add_tokens: pCmd holds Cmd records; use push('pCmd', {...})"),
    (lambda c: c.add_tokens("pBuf", -1), "add_tokens: the count is an int >= 0, got -1"),
    (lambda c: c.on_complete("tEat", print), "tiny has no transition 'tEat'"),
    (lambda c: c.run_until("soon"), "run_until: 'soon' is not a time in TU"),
    (lambda c: c.advance_to("0.0005"), "advance_to: '0.0005' has more than 3 decimals"),
    (lambda c: c.finish("later"), "finish: 'later' is not a time in TU"),
])
def test_every_api_error_says_what_is_wrong(call, message):
    controller = Controller(Program(**tables()))
    with pytest.raises(APIError) as problem:
        call(controller)
    assert message in str(problem.value)
    assert isinstance(problem.value, ValueError)  # what callers already catch


def test_a_full_queue_refuses_the_token_and_the_run_goes_on():
    controller = Controller(Program(**tables()))
    assert controller.push("pCmd", {"axis": 0, "degrees": 1})
    assert controller.push("pCmd", (1, 2500))
    assert not controller.push("pCmd", {"axis": "alpha", "degrees": 1})
    controller.run_until_ticks(1000)
    controller.finish_ticks(1000)
    assert controller.error is None and " end error" not in controller.events()[-2].line


def test_the_runtime_imports_nothing_but_the_standard_library():
    code = (f"import sys; sys.path.insert(0, {str(RUNTIME.parent)!r}); import engine; "
            "print(sorted(m for m in sys.modules if m.startswith('pnc')))")
    out = subprocess.run([sys.executable, "-I", "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


#: what the runtimes are linted for (pyflakes, pycodestyle, bugbear, simplify, pylint's checks)
RUFF_RULES = ["--select", "E,F,W,B,SIM,PL", "--ignore", "PLR2004,PLR0911,PLR0912,PLR0913,PLR0915,PLR0917",
              "--line-length", "120"]


def test_the_runtime_is_lint_clean():
    ruff = shutil.which("ruff") or str(Path(sys.executable).parent / "ruff")
    if not Path(ruff).exists():
        if os.environ.get("CI") == "true":
            pytest.fail("ruff is in the test extra; CI installs it")
        pytest.skip("ruff not installed (pip install -e '.[test]')")
    result = subprocess.run([ruff, "check", "--no-cache", *RUFF_RULES, str(RUNTIME)], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_every_time_of_the_api_is_in_tu_unless_its_name_says_ticks():
    """run_until, advance_to and finish take TU; *_ticks take ticks (issue 21: three units in one API)."""
    program = Program(**tables())
    in_tu, in_ticks = Controller(program), Controller(program)
    for controller in (in_tu, in_ticks):
        assert controller.push("pCmd", {"axis": "beta", "degrees": "12.5"})
    in_tu.advance_to("0.125")
    in_ticks.advance_to_ticks(125)
    assert in_tu.now == in_ticks.now == 125
    in_tu.run_until(1)
    in_ticks.run_until_ticks(1000)
    in_tu.finish(1)
    in_ticks.finish_ticks(1000)
    assert [e.line for e in in_tu.events()] == [e.line for e in in_ticks.events()]
