"""pnc against GPenSIM v10 itself, on models written for these tests.

The traces in tests/data/gpensim/*/gpensim_v10.trace were recorded by
running each model in GPenSIM 10.0 under GNU Octave (tests/gpensim_oracle.py).
The import must give GPenSIM's own net (places, transitions, arcs), initial
marking, firing times (after `allothers`), priorities and clock step.
"""

from __future__ import annotations

import pytest

from gpensim_oracle import models, oracle
from pnc.frontend.gpensim.processors import RESOURCE_MODULE
from pnc.frontend.load import load
from pnc.model.arcs import ArcKind
from pnc.model.gpensim import clock_step_seconds
from pnc.backends.printer import print_model
from pnc.pipeline import simulate
from pnc.simulation.run import format_trace

MODELS = models()


@pytest.fixture(params=MODELS, ids=[m.name for m in MODELS])
def imported(request):
    return request.param, load(request.param).model, oracle(request.param)


def test_there_are_oracle_models():
    assert len(MODELS) >= 10
    assert all("GPenSIM 10.0" in oracle(m).version for m in MODELS)


def resource_places(model) -> set[str]:
    """The places pnc adds for GPenSIM's resources (dyn.re), which GPenSIM keeps outside its net."""
    return {p.name for m in model.modules if m.name == RESOURCE_MODULE for p in m.places}


def test_the_net_is_gpensims(imported):
    _, model, trace = imported
    resources = resource_places(model)
    places = [p for p in model.places if p.name not in resources]
    arcs = [a for a in model.arcs if a.kind is ArcKind.NORMAL and not {a.source, a.target} & resources]
    inhibitors = [a for a in model.arcs if a.kind is ArcKind.INHIBITOR]
    assert (len(places), len(model.transitions), len(arcs), len(inhibitors)) == \
        (trace.places, trace.transitions, trace.arcs, trace.inhibitors)
    assert sorted(p.name for p in places) == sorted(trace.m0)
    assert sorted(t.name for t in model.transitions) == sorted(trace.ft)


def test_the_initial_dynamics_are_gpensims(imported):
    _, model, trace = imported
    scale = model.tick_scale()
    resources = resource_places(model)
    counts = {p: n if isinstance(n, int) else len(n) for p, n in model.dynamics.m0}  # coloured: colourless tokens
    assert {p: n for p, n in counts.items() if n and p not in resources} == {p: n for p, n in trace.m0.items() if n}
    assert {t: model.firing_time(t) / scale for t in trace.ft} == pytest.approx(trace.ft)
    changing = {t for t in trace.ip if model.priority_var(t)}   # compared at the end, below
    assert {t: model.priority(t) for t in trace.ip if t not in changing} == \
        {t: p for t, p in trace.ip.items() if t not in changing}
    assert clock_step_seconds(model) == trace.delta_t
    assert model.dynamics.semantics == "gpensim"


def firings(model, run) -> list[tuple[int, int, str]]:
    """(start, completion, transition) of every completed firing, in completion order, in ticks."""
    started: dict[str, int] = {}
    out = []
    for event in run.events:
        if event.kind == "start":
            started[event.transition] = event.time
        elif event.kind == "complete":
            out.append((started[event.transition], event.time, event.transition))
    return out


@pytest.mark.parametrize("model_dir", MODELS, ids=[m.name for m in MODELS])
def test_the_simulation_is_gpensims(model_dir):
    """Under GPenSIM's rules pnc fires what GPenSIM fired, when it fired it.  Without any
    priority GPenSIM picks among enabled transitions at random: then the firings of each
    instant are compared as a set."""
    model, trace = load(model_dir).model, oracle(model_dir)
    scale = model.tick_scale()
    run = simulate(model)
    expected = [(round(s * scale), round(c * scale), t) for s, c, t in trace.fires]
    got = firings(model, run)
    if not any(model.priority(t.name) for t in model.transitions):
        got, expected = sorted(got, key=lambda f: (f[1], f[2])), sorted(expected, key=lambda f: (f[1], f[2]))
    assert got == expected
    resources = resource_places(model)
    assert {p: n for p, n in run.marking if p not in resources} == trace.marking
    final = dict(run.variables)   # GPenSIM's trace holds the priorities the run ended with
    assert {t: final[v] for t in trace.ip if (v := model.priority_var(t))} == \
        {t: p for t, p in trace.ip.items() if model.priority_var(t)}


def test_priorities_change_at_run_time_as_in_gpensim():
    """priorset, priorinc, priordec and get_priority (a value read once, written into two
    priorities): pnc's priorities are variables, and each loop visits in their order then."""
    model_dir = next(m for m in MODELS if m.name == "run_time_priority")
    model = load(model_dir).model
    assert {t.name: model.priority_var(t.name) for t in model.transitions} == \
        {"tA": "priority_tA", "tB": "priority_tB", "tC": "priority_tC"}
    assert [model.priority(t) for t in ("tA", "tB", "tC")] == [3, 2, 1]
    assert [t for _, _, t in oracle(model_dir).fires][:5] == ["tA", "tB", "tA", "tC", "tB"]


@pytest.mark.parametrize("model_dir", MODELS, ids=[m.name for m in MODELS])
def test_the_converted_model_runs_the_same(model_dir, tmp_path):
    """`pnc convert` writes a .pn model that runs exactly as the GPenSIM files do."""
    model = load(model_dir).model
    converted = tmp_path / "converted.pn"
    converted.write_text(print_model(model), encoding="utf-8")
    again = load(converted).model
    assert format_trace(again, simulate(again)) == format_trace(model, simulate(model))
