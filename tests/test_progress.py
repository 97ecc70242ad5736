"""The progress display: it moves within a BFS level, shows the share of
--max-states, names the phases after the exploration, and prints nothing
when stderr is not a terminal."""

from __future__ import annotations

import io

import numpy as np

from pnc.analysis.analyse import ScopeOptions, analyse_scope
from pnc.analysis.progress import Progress, progress_for, silent
from pnc.analysis.reachability import explore
from pnc.cli import main
from pnc.frontend.load import load_text
from pnc.model.net import Net

from conftest import MCC


def toggles(n: int, padding: int) -> Net:
    """n independent two-state toggles (2**n states) and `padding` unused
    places: many places make the explorer's chunks small."""
    places = [f"x{i}" for i in range(n)] + [f"y{i}" for i in range(n)] + [f"pad{i}" for i in range(padding)]
    pre, post = np.zeros((2 * n, len(places)), np.int64), np.zeros((2 * n, len(places)), np.int64)
    for i in range(n):
        pre[2 * i, i], post[2 * i, n + i] = 1, 1
        pre[2 * i + 1, n + i], post[2 * i + 1, i] = 1, 1
    m0 = np.zeros(len(places), np.int64)
    m0[:n] = 1
    return Net.build("toggles", places, [f"t{i}" for i in range(2 * n)], pre, post, m0=m0)


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_the_display_moves_within_a_bfs_level():
    events = []
    space = explore(toggles(13, 4000), record_graph=False, progress=events.append)
    assert space.n_states == 2 ** 13
    per_level: dict[int, int] = {}
    for event in events:
        per_level[event["level"]] = per_level.get(event["level"], 0) + 1
        assert event["max_states"] == 5_000_000 and event["phase"] == "explore"
    assert max(per_level.values()) > 1
    assert [e["states"] for e in events] == sorted(e["states"] for e in events)


def test_a_terminal_gets_a_bar_with_the_share_of_max_states_and_the_phases():
    terminal = Terminal()
    progress = Progress("model toggles", 10_000, terminal)
    progress({"phase": "explore", "engine": "explicit", "states": 2_500, "level": 3, "frontier": 40,
              "max_states": 10_000})
    progress({"phase": "liveness"})
    progress.close()
    drawn = terminal.getvalue()
    assert "25% of --max-states, 2,500 states, level 3, frontier 40" in drawn
    assert "model toggles: explore (explicit)" in drawn and "model toggles: liveness" in drawn


def test_the_phases_after_the_exploration_are_reported():
    events = []
    model = load_text("module m { places a, b; transitions t, u; arcs { a -> t -> b -> u -> a; } "
                      "inhibitors { b -o u * 2; } } dynamics { m0 = { a: 1 }; }", "m.pn").model
    analyse_scope("model", model, options=ScopeOptions(progress=events.append))
    phases = [e["phase"] for e in events]
    assert phases[0] == "invariants" and "explore" in phases and "liveness" in phases
    assert "timed runs (split net)" in phases


def test_nothing_is_printed_when_stderr_is_not_a_terminal(capsys):
    assert progress_for(True, "x", 10, io.StringIO()) is silent
    assert main(["analyse", str(MCC / "Philosophers-PT-000010.pnml"), "--format", "json"]) == 0
    assert capsys.readouterr().err == ""
