"""Hostile input (issue 20): exit statuses CI can read, files only inside the
allowed roots, explicit limits instead of crashes."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from pnc.cli import EXIT_INTERNAL_ERROR, main

REPO = Path(__file__).resolve().parents[1]
MUTEX = str(REPO / "models" / "examples" / "mutex.pn")


def _crash(args):
    raise ZeroDivisionError("a bug")


@pytest.mark.parametrize("debug", [[], ["--debug"]])
def test_a_bug_in_pnc_exits_70_with_one_line_and_the_traceback_only_under_debug(monkeypatch, capsys, debug):
    from pnc.cli import commands

    monkeypatch.setattr(commands, "check", _crash)
    assert main(["check", MUTEX, *debug]) == EXIT_INTERNAL_ERROR == 70
    err = capsys.readouterr().err
    assert err.splitlines()[-1].startswith("pnc: internal error, please report (ZeroDivisionError")
    assert ("Traceback" in err) == bool(debug)
    if not debug:
        assert err.count("\n") == 1


def test_exit_statuses_0_1_2_from_the_real_command_line(tmp_path):
    def status(*args):
        return subprocess.run([sys.executable, "-m", "pnc", *args], capture_output=True, text=True,
                              cwd=REPO, check=False).returncode

    bad = tmp_path / "bad.pn"
    bad.write_text("module m { places p; transitions t; arcs { p -> q; } }\n")
    assert status("check", MUTEX) == 0
    dead = tmp_path / "dead.pn"
    dead.write_text("module m { places p; transitions t; arcs { p -> t; } }\ndynamics { m0 = { p: 1 }; }\n")
    assert status("analyse", MUTEX, "--no-progress", "--require", "bounded") == 0
    assert status("analyse", str(dead), "--no-progress", "--require", "deadlock-free") == 1
    assert status("analyse", MUTEX, "--no-progress", "--require", "no_such_verdict") == 2
    assert status("check", str(bad)) == 2
