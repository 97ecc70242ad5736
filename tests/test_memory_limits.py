"""`--max-memory` is a ceiling on pnc's resident memory (issue 20): every engine
that explores, and `pnc simulate`, stops itself with what it has, never with a
MemoryError.  The RSS probe is swapped (pnc.memory.probed_by), so these tests
see the same memory on every machine."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pnc import memory
from pnc.analysis import engines
from pnc.analysis.coverability import karp_miller
from pnc.analysis.engines import Budget
from pnc.cli import main
from pnc.model.net import Net, net_of
from pnc.pipeline import load

REPO = Path(__file__).resolve().parents[1]
PHILOSOPHERS = str(REPO / "models" / "examples" / "philosophers.pn")
TRAFFIC = str(REPO / "models" / "examples" / "traffic_light.pn")
UNBOUNDED = str(REPO / "models" / "examples" / "producer_unbounded.pn")

GIB = 1 << 30


def _net(path: str) -> Net:
    return net_of(load(path).model)


def _growing(start: int, step: int):
    """An RSS that grows by `step` bytes at every look: a store filling up."""
    seen = [start - step]

    def probe() -> int:
        seen[0] += step
        return seen[0]

    return probe


@pytest.mark.parametrize("engine", ["explicit", "por", "symbolic", "auto"])
def test_every_engine_stops_at_the_memory_ceiling_with_a_partial_answer(engine):
    net = _net(PHILOSOPHERS)
    with memory.probed_by(lambda: 8 * GIB):
        found = engines.explore(net, Budget(max_memory_mib=4096), engine)
    assert not found.complete and found.stop_reason == "memory"
    with memory.probed_by(lambda: 64 << 20):  # far below the ceiling: the same net completes
        assert engines.explore(net, Budget(max_memory_mib=4096), engine).complete


def _toggles(tmp_path, n: int) -> Net:
    """n independent two-state places: 2**n states."""
    arcs = " ".join(f"p{i} -> t{i} -> q{i} -> u{i} -> p{i};" for i in range(n))
    places = ", ".join(f"p{i}, q{i}" for i in range(n))
    transitions = ", ".join(f"t{i}, u{i}" for i in range(n))
    m0 = ", ".join(f"p{i}: 1" for i in range(n))
    path = tmp_path / "toggles.pn"
    path.write_text(f"module m {{ places {places}; transitions {transitions}; arcs {{ {arcs} }} }}\n"
                    f"dynamics {{ m0 = {{ {m0} }}; }}\n")
    return _net(str(path))


def test_the_explorer_stops_before_a_growth_would_pass_the_ceiling(tmp_path):
    """Growing the store copies it: the explorer looks before the copy, not after."""
    net = _toggles(tmp_path, 14)
    with memory.probed_by(lambda: 4096 * memory.MIB - 1):  # one byte below: any growth passes it
        found = engines.explore(net, Budget(max_memory_mib=4096), "explicit")
    assert found.stop_reason == "memory" and found.explored < 1 << 14


def test_a_memory_error_ends_the_exploration_with_its_partial_answer(monkeypatch, tmp_path):
    """Under `ulimit -v` numpy raises MemoryError when the store grows: the answer so far stays."""
    from pnc.analysis import statestore

    def no_memory(array, size, fill):
        raise MemoryError

    monkeypatch.setattr(statestore, "_grown", no_memory)
    found = engines.explore(_toggles(tmp_path, 14), Budget(), "explicit")
    assert found.stop_reason == "memory" and not found.complete and found.explored >= 1


def test_karp_miller_stops_at_the_ceiling():
    net = _net(UNBOUNDED)
    with memory.probed_by(lambda: 8 * GIB):
        cover = karp_miller(net, max_memory_mib=4096)
    assert not cover.complete and cover.stop_reason == "memory"
    assert karp_miller(net, max_memory_mib=None).complete


def test_analyse_reports_the_memory_stop_and_exits_0(capsys):
    with memory.probed_by(_growing(100 << 20, 1 << 20)):
        status = main(["analyse", PHILOSOPHERS, "--no-progress", "--engine", "explicit", "--max-memory", "101",
                       "--format", "json"])
    assert status == 0
    report = json.loads(capsys.readouterr().out)
    text = json.dumps(report)
    assert '"stop_reason": "memory"' in text and '"complete": false' in text


def test_simulate_stops_at_the_memory_ceiling_with_the_trace_so_far(capsys):
    with memory.probed_by(lambda: 8 * GIB):
        status = main(["simulate", TRAFFIC, "--until", "1000000000", "--max-memory", "64"])
    captured = capsys.readouterr()
    assert status == 1
    lines = captured.out.splitlines()
    assert lines[-2].endswith(" end limit: memory (--max-memory 64 MiB)")
    assert lines[-1].split()[1] == "marking"
    assert sum(" start " in line for line in lines) > 10  # the run so far is kept
    assert "stopped early" in captured.err


def test_simulate_stops_at_max_events(capsys, tmp_path):
    trace = tmp_path / "t.txt"
    assert main(["simulate", TRAFFIC, "--until", "1000000000", "--max-events", "500", "--trace", str(trace)]) == 1
    lines = trace.read_text().splitlines()
    assert lines[-2].endswith(" end limit: 500 events (--max-events 500)") or " end limit: 50" in lines[-2]
    assert len(lines) - 2 >= 500 and len(lines) - 2 < 520  # stopped after the instant of the 500th event


def test_a_short_run_is_not_touched_by_the_limits(capsys):
    with memory.probed_by(lambda: 64 << 20):
        assert main(["simulate", TRAFFIC, "--until", "100"]) == 0
    assert capsys.readouterr().out.splitlines()[-2].endswith(" end stop")


def test_a_memory_error_while_simulating_ends_the_run_with_its_trace():
    from pnc.simulation.run import Watch

    class Controller:
        now, steps = 0, 0

        def step_ticks(self, until):
            self.steps += 1
            if self.steps == 5:
                raise MemoryError
            return True

        def events(self):
            return ["e"]

    watch = Watch()
    assert watch.run(Controller(), 100) is False
    assert watch.stopped == "limit: out of memory" and watch.events == ["e"] * 4


class _StillPlant:
    """A plant with no joints that never moves: the controller runs beside it, as with MuJoCo."""

    joints: tuple[str, ...] = ()
    period_ticks = 1000

    def measure(self, tick, commanded):
        return ()

    def step(self, tick, commanded):
        pass


@pytest.mark.parametrize("limit, probe, reason", [
    (dict(max_events=300), 64 << 20, "limit: 30"), (dict(max_memory_mib=64), 8 * GIB, "limit: memory")])
def test_a_run_beside_a_plant_stops_at_the_limits_too(limit, probe, reason):
    from pnc.pipeline import python_controller
    from pnc.simulation.plant import run_with_plant
    from pnc.simulation.run import Watch

    program, controller = python_controller(load(TRAFFIC).model, grow=True)
    with memory.probed_by(lambda: probe):
        run = run_with_plant(program, controller, _StillPlant(), 10 ** 12, watch=Watch(**limit)).run
    assert run.reason.startswith(reason) and run.events[-2].message == run.reason
    assert run.end_time < 10 ** 12


def _ceiling_after_the_exploration(monkeypatch):
    """An RSS far below the ceiling while the explicit engine explores, far above it after each
    exploration: every exploration completes and the work after it meets the ceiling."""
    from pnc.analysis.engines import explicit

    after = [False]

    def exploring(*args, **kwargs):
        after[0] = False
        space = real(*args, **kwargs)
        after[0] = True
        return space

    real = explicit.explore_graph
    monkeypatch.setattr(explicit, "explore_graph", exploring)
    return memory.probed_by(lambda: 8 * GIB if after[0] else 1 << 20)


def test_the_ceiling_watches_the_terminal_sccs_after_a_complete_exploration(monkeypatch):
    net = _net(PHILOSOPHERS)
    with _ceiling_after_the_exploration(monkeypatch):
        found = engines.explore(net, Budget(max_memory_mib=4096), "explicit")
    assert found.complete and found.stop_reason == "memory" and found.graph is None
    assert found.states and found.deadlock_free is not None  # what the graph itself says stays
    assert found.live_transitions is None and found.reversible is None and found.home_marking is None
    assert "--max-memory 4096 MiB" in found.notes[0]


def test_a_memory_error_in_the_terminal_sccs_leaves_them_unknown(monkeypatch):
    from pnc.analysis.engines import explicit

    def no_memory(indptr, successors):
        raise MemoryError

    monkeypatch.setattr(explicit, "analyse_graph", no_memory)
    found = engines.explore(_net(PHILOSOPHERS), Budget(), "explicit")
    assert found.complete and found.stop_reason == "memory" and found.live_transitions is None


def test_analyse_reports_the_ceiling_after_a_complete_exploration(monkeypatch, capsys):
    """The partial report: exit 0, the exploration complete, the SCCs' verdicts unknown and why; a
    --require'd verdict left unknown exits 1 (docs/security.md)."""
    command = ["analyse", TRAFFIC, "--no-progress", "--engine", "explicit", "--max-memory", "64"]
    with _ceiling_after_the_exploration(monkeypatch):
        assert main([*command, "--format", "json"]) == 0
    scope = next(r for r in json.loads(capsys.readouterr().out)["results"] if r["scope"] == "model")
    assert scope["complete"] is True and scope["stop_reason"] == "memory"
    assert scope["live"] is None and scope["home_marking"] is None and scope["states"] > 0
    with _ceiling_after_the_exploration(monkeypatch):
        assert main(command) == 0
    text = capsys.readouterr().out
    assert ("exploration: complete, then stopped (memory) before the terminal SCCs: liveness, reversibility "
            "and the home marking are unknown") in text
    assert "live (L4, every transition): unknown" in text
    with _ceiling_after_the_exploration(monkeypatch):
        assert main([*command, "--require", "live"]) == 1


def test_the_ceiling_watches_the_join_of_a_complete_graph(monkeypatch):
    """Joining the successor chunks into one graph copies them (under `ulimit -v` a 4-million-state
    net died there): past the ceiling, or on a MemoryError, the search stays complete without its graph."""
    from pnc.analysis import reachability

    done = [False]
    result = reachability._Explorer._result

    def finishing(self, *args):
        done[0] = True
        return result(self, *args)

    monkeypatch.setattr(reachability._Explorer, "_result", finishing)
    net = _net(PHILOSOPHERS)
    with memory.probed_by(lambda: 8 * GIB if done[0] else 1 << 20):
        found = engines.explore(net, Budget(max_memory_mib=4096), "explicit")
    assert found.complete and found.space.indptr is None and found.stop_reason == "memory"
    assert found.states == found.space.n_states and found.live_transitions is None
    monkeypatch.setattr(reachability._Explorer, "_result", result)

    class NoMemoryToJoin:  # numpy as the explorer sees it: out of memory for the join's first copy
        def __getattr__(self, name):
            if name == "concatenate" and done[0]:
                done[0] = False
                raise MemoryError
            return getattr(np, name)

    done[0] = False
    monkeypatch.setattr(reachability._Explorer, "_result", finishing)
    monkeypatch.setattr(reachability, "np", NoMemoryToJoin())
    found = engines.explore(net, Budget(max_memory_mib=4096), "explicit")
    assert found.complete and found.space.indptr is None and found.stop_reason == "memory"
