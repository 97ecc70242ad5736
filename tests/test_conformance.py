"""pnc against the Model Checking Contest: 43 published P/T nets with their
oracle state-space results (tests/data/mcc/EXPECTED.tsv, see its README for
the provenance).  Every net must match exactly: states, firings
(edges), max tokens in a place, max token sum, deadlock verdict; and the
same exploration answers the net's 48 MCC formulas (ReachabilityCardinality,
ReachabilityFireability, UpperBounds), each as the published oracle does."""

from __future__ import annotations

import csv
import json

import pytest

from pnc.analysis.analyse import analyse_model
from pnc.analysis.invariants import p_invariants, structural_bounds
from pnc.analysis.properties import PropertyObserver
from pnc.cli import main
from pnc.frontend.mcc import read_properties
from pnc.model.net import net_of
from pnc.frontend.pnml import read_pnml
from pnc.analysis.engines import replay
from pnc.analysis.reachability import explore
from pnc.model import Model

from conftest import MCC

ROWS = list(csv.DictReader((MCC / "EXPECTED.tsv").open(), delimiter="\t"))
FULL_ANALYSIS_LIMIT = 100_000  # nets up to this size also go through the whole analyse pipeline


def expected(row):
    return (int(row["states"]), int(row["edges_or_firings"]), int(row["max_tokens_in_place"]),
            int(row["max_token_sum"]), row["deadlock"] == "TRUE")


def test_the_conformance_folder_is_there():
    assert len(ROWS) == 43, f"expected 43 MCC nets in {MCC}"


EXAMINATIONS = {"RC": "ReachabilityCardinality", "RF": "ReachabilityFireability", "UB": "UpperBounds"}


def mcc_formulas(model, name: str, folder=MCC):
    """The net's 48 properties and the published answer of each."""
    properties, answers = [], {}
    for short, examination in EXAMINATIONS.items():
        properties += read_properties(folder / "properties" / name / f"{examination}.xml", model)
        for line in (folder / "oracles" / f"{name}-{short}.out").read_text().splitlines():
            if line.startswith("FORMULA "):
                _, ident, value, *_ = line.split()
                answers[ident] = value == "TRUE" if value in ("TRUE", "FALSE") else int(value)
    return properties, answers


@pytest.mark.parametrize("row", ROWS, ids=[r["file"] for r in ROWS])
def test_state_space_and_formulas_match_the_mcc_oracle(row):
    model = read_pnml(MCC / row["file"])
    net = net_of(model)
    assert (len(net.places), len(net.transitions)) == (int(row["places"]), int(row["transitions"]))
    properties, answers = mcc_formulas(model, row["model_name"])
    assert len(properties) == len(answers) == 48
    observer = PropertyObserver(net, properties, structural_bounds(net, p_invariants(net))[0],
                                stop_when_decided=False)
    space = explore(net, record_graph=False, observer=observer)
    assert space.complete
    found = (space.n_states, space.n_edges, int(space.place_max.max()), space.max_token_sum,
             bool(len(space.dead_states)))
    assert found == expected(row)
    results = observer.results(space)
    unknown = [r.id for r in results if r.value is None]
    assert unknown == []  # stated, never guessed: none is left open on these nets
    assert {r.id: r.value for r in results} == answers


SMALL = [r for r in ROWS if int(r["states"]) <= FULL_ANALYSIS_LIMIT]


@pytest.mark.parametrize("row", SMALL, ids=[r["file"] for r in SMALL])
def test_full_analysis_agrees_with_the_oracle(row):
    model = read_pnml(MCC / row["file"])
    (result,) = analyse_model(model).results
    states, edges, max_tokens, max_sum, deadlock = expected(row)
    assert (result.states, result.edges, result.k_bound, result.max_token_sum) == (states, edges, max_tokens, max_sum)
    assert result.deadlock_free is (not deadlock)
    assert result.bounded is True and result.safe is (max_tokens <= 1)
    if deadlock:
        assert result.live is False and result.deadlocks
    # every P-invariant found is one: y . M is the same in m0 and in each deadlock
    net = net_of(model)
    for dead in result.deadlocks:
        for y in result.p_invariants:
            weight = sum(c * dead.marking.get(p, 0) for p, c in y.items())
            start = sum(c * int(net.m0[net.index_of_place(p)]) for p, c in y.items())
            assert weight == start


def test_cli_json_on_a_million_state_net(capsys):
    """The whole `pnc analyse` (liveness, witnesses) on ResAllocation-PT-R003C010."""
    assert main(["analyse", str(MCC / "ResAllocation-PT-R003C010.pnml"), "--format", "json", "--no-progress"]) == 0
    (result,) = json.loads(capsys.readouterr().out)["results"]
    assert (result["states"], result["edges"], result["deadlock_free"]) == (823552, 6286720, False)
    assert result["bounds"] and set(result["bounds"].values()) == {1}
    assert result["live"] is False and result["reversible"] is False
    assert all(d["trace"] for d in result["deadlocks"])


LARGE = sorted((MCC / "large").glob("*.pnml"))
INDEX = {r["model_name"]: r for r in csv.DictReader((MCC / "ORACLE_INDEX_PT.tsv").open(), delimiter="\t")}


@pytest.mark.parametrize("path", LARGE, ids=[p.stem for p in LARGE])
def test_decision_diagrams_match_the_oracle_beyond_explicit_reach(path):
    """States (up to 7.2e23), firings, bounds, max token sum and the deadlock verdict, exactly."""
    from pnc.analysis.engines import Budget, explore as explore_with

    row = INDEX[path.stem]
    net = net_of(read_pnml(path))
    found = explore_with(net, Budget(), "symbolic", liveness=False)  # no clock: memory and states alone
    assert found.complete and found.engine == "symbolic"
    assert (found.states, found.edges, max(found.bounds.values()), found.max_token_sum, not found.deadlock_free) == \
        (int(row["states"]), int(row["firings"]), int(row["max_tokens_in_place"]), int(row["max_token_sum"]),
         row["deadlock"] == "TRUE")
    for dead in found.deadlocks:  # witnesses replay on the full net
        end = replay(net, dead.trace)
        assert not net.fireable(end).any()


def test_the_large_nets_are_there():
    assert len(LARGE) == 11 and all(p.stem in INDEX for p in LARGE)


# The four of them the symbolic engine answers fastest (bench/properties.py --large runs all seven).
LARGE_FORMULAS = ["FMS-PT-00010", "Eratosthenes-PT-050", "JoinFreeModules-PT-0005", "Kanban-PT-00010"]


@pytest.mark.parametrize("name", LARGE_FORMULAS)
def test_formulas_beyond_explicit_reach_match_the_oracle(name):
    """--properties-only under --engine auto: what the explicit probe leaves
    open, one symbolic reachable set answers (about 1e9 to 1e10 markings)."""
    model = read_pnml(MCC / "large" / f"{name}.pnml")
    properties, answers = mcc_formulas(model, name, MCC / "large")
    model = Model(**{**model.__dict__, "properties": tuple(properties)})
    (result,) = analyse_model(model, properties_only=True).results
    assert {r.id: r.value for r in result.properties} == answers
    assert "symbolic" in {r.method for r in result.properties}


def test_a_small_budget_leaves_formulas_unknown_with_a_reason_and_answers_the_rest_right():
    model = read_pnml(MCC / "Kanban-PT-00005.pnml")
    properties, answers = mcc_formulas(model, "Kanban-PT-00005")
    model = Model(**{**model.__dict__, "properties": tuple(properties)})
    (result,) = analyse_model(model, properties_only=True, engine="explicit", max_states=1_000).results
    unknown = [r for r in result.properties if r.value is None]
    assert unknown and all("--max-states" in r.reason for r in unknown)
    assert all(r.value == answers[r.id] for r in result.properties if r.value is not None)
