"""`pnc analyse` through the real CLI: the JSON shape, --require, -o, modules
and their closure, unbounded nets, honest limits, guards, the humanoid."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pnc.analysis.analyse import analyse_model, proven_bounds
from pnc.cli import main
from pnc.frontend.load import load, load_text

from conftest import one_transition_net

REPO = Path(__file__).resolve().parents[1]

FACTORY = """
module producer "Produce items into a buffer" {
    places pIdle, pBuffer;
    transitions tProduce;
    arcs { pIdle -> tProduce -> pIdle; tProduce -> pBuffer; }
    ports out pBuffer;
}
module consumer {
    places pBuffer, pDone;
    transitions tConsume;
    arcs { pBuffer -> tConsume -> pDone; }
    ports in pBuffer;
}
model factory { modules producer, consumer; }
dynamics { m0 = { pIdle: 1 }; }
"""

# two processes sharing one lock, each with one token: deadlock-free, live, reversible
MUTEX = """
module mutex {
    places idle1, crit1, idle2, crit2, lock;
    transitions enter1, leave1, enter2, leave2;
    arcs {
        idle1 -> enter1 -> crit1; lock -> enter1;
        crit1 -> leave1 -> idle1; leave1 -> lock;
        idle2 -> enter2 -> crit2; lock -> enter2;
        crit2 -> leave2 -> idle2; leave2 -> lock;
    }
}
dynamics { m0 = { idle1: 1, idle2: 1, lock: 1 }; }
"""

# one-shot: after `go` nothing can fire (a deadlock after one step)
ONESHOT = one_transition_net("oneshot", "a", "go", "b", "m0 = { a: 1 };")

REQUIRED_KEYS = {"scope", "name", "places", "transitions", "complete", "states", "edges", "bounded", "bounds",
                 "deadlock_free", "deadlocks", "dead_transitions", "live", "reversible", "p_invariants",
                 "t_invariants", "guarded_transitions"}


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def run_json(capsys, *argv):
    code = main(["analyse", *map(str, argv), "--format", "json", "--no-progress"])
    return code, json.loads(capsys.readouterr().out)


def test_json_has_the_documented_shape_and_right_verdicts(tmp_path, capsys):
    code, report = run_json(capsys, write(tmp_path, "mutex.pn", MUTEX))
    assert code == 0 and set(report) == {"pnc_version", "model", "results"}
    (result,) = report["results"]
    assert REQUIRED_KEYS <= set(result)
    assert (result["scope"], result["states"], result["edges"]) == ("model", 3, 4)
    assert result["bounds"] == {"idle1": 1, "crit1": 1, "idle2": 1, "crit2": 1, "lock": 1}
    assert result["deadlock_free"] is True and result["deadlocks"] == []
    assert result["live"] is True and result["reversible"] is True and result["dead_transitions"] == []
    assert {"crit1": 1, "crit2": 1, "lock": 1} in result["p_invariants"]
    assert {"enter1": 1, "leave1": 1} in result["t_invariants"]


def test_deadlock_is_reported_with_its_trace_and_source_line(tmp_path, capsys):
    path = write(tmp_path, "oneshot.pn", ONESHOT)
    assert main(["analyse", str(path), "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "deadlock-free: no" in text and "deadlock 1: b=1" in text
    assert f"go  ({path}:3:" in text  # the transition's declaration line
    code, report = run_json(capsys, path)
    (result,) = report["results"]
    assert result["deadlocks"] == [{"marking": {"b": 1}, "trace": ["go"], "trace_spans": [result["deadlocks"][0]["trace_spans"][0]]}]
    assert result["deadlock_free"] is False and result["live"] is False  # deadlock-free is not live


@pytest.mark.parametrize("require, expected", [("deadlock-free", 1), ("bounded,safe", 0), ("reversible", 1)])
def test_require_gates_the_exit_status(tmp_path, capsys, require, expected):
    path = write(tmp_path, "oneshot.pn", ONESHOT)
    assert main(["analyse", str(path), "--require", require, "--no-progress"]) == expected
    if expected:
        assert "requirement not met" in capsys.readouterr().err


def test_require_rejects_an_unknown_property_with_a_hint(tmp_path, capsys):
    path = write(tmp_path, "mutex.pn", MUTEX)
    assert main(["analyse", str(path), "--require", "deadlok-free"]) == 2
    err = capsys.readouterr().err
    assert "unknown property 'deadlok-free'" in err and "did you mean 'deadlock-free'?" in err


def test_unknown_is_not_a_pass(tmp_path, capsys):
    path = write(tmp_path, "mutex.pn", MUTEX)
    assert main(["analyse", str(path), "--engine", "explicit", "--max-states", "2", "--require", "deadlock-free",
                 "--no-progress"]) == 1
    assert "deadlock-free unknown" in capsys.readouterr().err


def test_max_states_gives_complete_false_and_nulls(tmp_path, capsys):
    code, report = run_json(capsys, write(tmp_path, "mutex.pn", MUTEX), "--max-states", "2", "--engine", "explicit")
    (result,) = report["results"]
    assert result["complete"] is False and result["stop_reason"] == "max-states"
    assert result["states"] is None and result["deadlock_free"] is None and result["live"] is None
    assert result["bounds"]["lock"] == 1  # still proven, by a P-invariant
    assert result["bounded"] is True and result["engine"] == "explicit"


def test_auto_answers_with_decision_diagrams_where_the_explicit_graph_does_not_fit(tmp_path, capsys):
    code, report = run_json(capsys, write(tmp_path, "mutex.pn", MUTEX), "--max-states", "2")
    (result,) = report["results"]
    assert result["engine"] == "symbolic" and result["complete"] is True and result["reduction"] is None
    assert (result["states"], result["edges"], result["deadlock_free"], result["live"]) == (3, 4, True, True)


def test_output_file_and_markdown(tmp_path, capsys):
    out = tmp_path / "report.md"
    assert main(["analyse", str(write(tmp_path, "mutex.pn", MUTEX)), "--format", "markdown", "-o", str(out)]) == 0
    assert capsys.readouterr().out == f"wrote {out} (markdown: 1 scope analysed)\n"  # the report is in the file
    assert "| model | `mutex` | yes | 3 | 4 | yes, timed too | 1 | yes, timed too | yes | yes | 0 | 0 | none |" in out.read_text()


def test_every_module_and_the_composed_model_with_their_closure(tmp_path, capsys):
    code, report = run_json(capsys, write(tmp_path, "factory.pn", FACTORY))
    scopes = [(r["scope"], r["name"]) for r in report["results"]]
    assert scopes == [("module", "producer"), ("module", "consumer"), ("model", "factory")]
    producer, consumer, factory = report["results"]
    assert producer["environment"] == ["pBuffer>env"]   # its out port is drained
    assert consumer["environment"] == ["env>pBuffer"]   # its in port is fed while empty
    assert producer["bounded"] is False and producer["bounds"]["pBuffer"] == "omega"
    assert producer["pumping"]["pBuffer"]["loop"] == ["tProduce"]
    assert consumer["bounds"]["pDone"] == "omega"
    assert factory["bounded"] is False and factory["bounds"]["pBuffer"] == "omega"


def test_module_option_analyses_one_module(tmp_path, capsys):
    code, report = run_json(capsys, write(tmp_path, "factory.pn", FACTORY), "--module", "consumer")
    assert [r["name"] for r in report["results"]] == ["consumer"]
    assert main(["analyse", str(tmp_path / "factory.pn"), "--module", "consumr"]) == 2
    assert "did you mean 'consumer'?" in capsys.readouterr().err


def test_karp_miller_bounds_and_pumps_on_an_unbounded_pnml_net(tmp_path, capsys):
    pnml = """<?xml version="1.0"?>
<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml"><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet">
<page id="g"><place id="src"><initialMarking><text>1</text></initialMarking></place><place id="acc"/><place id="out"/>
<transition id="gen"/><transition id="move"/>
<arc id="a1" source="src" target="gen"/><arc id="a2" source="gen" target="src"/><arc id="a3" source="gen" target="acc"/>
<arc id="a4" source="acc" target="move"/><arc id="a5" source="move" target="out"><inscription><text>2</text></inscription></arc>
</page></net></pnml>"""
    code, report = run_json(capsys, write(tmp_path, "pump.pnml", pnml), "--require", "bounded")
    assert code == 1
    (result,) = report["results"]
    assert result["bounds"] == {"src": 1, "acc": "omega", "out": "omega"}
    assert result["coverability_complete"] is True and result["dead_transitions"] == []
    assert result["pumping"]["acc"]["loop"] == ["gen"]


def test_guards_are_listed_and_weaken_the_right_verdicts():
    model = load_text(MUTEX.replace("dynamics", "var n: int = 0;\nlogic enter1 { guard n == 0; }\ndynamics"),
                      "guarded.pn").model
    (result,) = analyse_model(model).results
    assert result.guarded_transitions == ["enter1"]
    assert "deadlock_free" in result.over_approximated and "live" in result.over_approximated
    assert "bounds" not in result.over_approximated


def test_proven_bounds_for_code_generation():
    model = load_text(MUTEX, "mutex.pn").model
    assert proven_bounds(model) == {"idle1": 1, "crit1": 1, "idle2": 1, "crit2": 1, "lock": 1}
    # too big to explore: the invariants still bound every place
    assert proven_bounds(model, max_states=1) == {"idle1": 1, "crit1": 1, "idle2": 1, "crit2": 1, "lock": 1}


def test_the_humanoid_modules_all_complete(capsys):
    code, report = run_json(capsys, REPO / "models" / "humanoid", "--max-states", "20000")
    modules = [r for r in report["results"] if r["scope"] == "module"]
    assert len(modules) == len(load(REPO / "models" / "humanoid").model.modules)
    assert all(r["complete"] and r["bounded"] for r in modules)
    (composed,) = [r for r in report["results"] if r["scope"] == "model"]
    assert composed["complete"] in (True, False) and composed["guarded_transitions"]
    if not composed["complete"]:
        assert composed["states"] is None and composed["stop_reason"] in ("max-states", "memory", "unbounded")


def test_proven_bounds_cover_tokens_pushed_into_input_places():
    model = load_text("""
module m {
    places pIn, pOut, lock;
    transitions t;
    arcs { pIn -> t -> pOut; lock -> t -> lock; }
    ports in pIn;
}
dynamics { m0 = { lock: 1 }; }
""", "inputs.pn").model
    # m0 alone would give pIn = pOut = 0; any number of tokens may be pushed into pIn
    assert proven_bounds(model) == {"pIn": None, "pOut": None, "lock": 1}


def test_inhibitor_bounds_prove_bounded_without_a_complete_exploration(tmp_path, capsys):
    # a counter that a guard-free skeleton keeps below 4 only through its inhibitor arc
    text = """
module gate {
    places src, buf;
    transitions put, take;
    arcs { src -> put -> src; put -> buf; buf -> take; }
    inhibitors { buf -o put * 4; }
}
dynamics { m0 = { src: 1 }; }
"""
    code, report = run_json(capsys, write(tmp_path, "gate.pn", text), "--max-states", "2", "--require", "bounded",
                            "--engine", "explicit")
    (result,) = report["results"]
    assert code == 0 and result["complete"] is False and result["bounded"] is True
    assert result["bounds"]["buf"] == 4 and result["bound_reasons"]["buf"] == "inhibitor"
    code, report = run_json(capsys, tmp_path / "gate.pn")
    assert report["results"][0]["bounds"]["buf"] == 4  # the exploration agrees: the rule is tight here


def test_priorities_are_ignored_by_default_and_filtered_on_request():
    text = """
module prio {
    places p;
    transitions hi, lo;
    arcs { p -> hi -> p; p -> lo -> p; }
}
dynamics { m0 = { p: 1 }; ip = { hi: 1 }; }
"""
    model = load_text(text, "prio.pn").model
    (ignored,) = analyse_model(model).results
    assert ignored.priorities == "ignored" and ignored.dead_transitions == [] and ignored.live is True
    assert "live" in ignored.over_approximated
    (filtered,) = analyse_model(model, priorities="filter").results
    assert filtered.priorities == "filter" and filtered.dead_transitions == ["lo"]


def test_a_module_of_places_only_has_no_deadlock_verdict(tmp_path, capsys):
    text = MUTEX.replace("dynamics", "module semaphore { places lock; ports lock; }\ndynamics")
    text = text.replace("module mutex", "module procs") + "\nmodel m { modules procs, semaphore; }\n"
    path = write(tmp_path, "sem.pn", text)
    code, report = run_json(capsys, path, "--require", "deadlock-free")
    semaphore = next(r for r in report["results"] if r["name"] == "semaphore")
    assert code == 0 and semaphore["deadlock_free"] is None


def test_max_states_must_be_positive(tmp_path, capsys):
    assert main(["analyse", str(write(tmp_path, "mutex.pn", MUTEX)), "--max-states", "0"]) == 2
    assert "expected a positive number for --max-states" in capsys.readouterr().err
