"""Every model under models/examples/ through the real CLI, as a new user runs it.

The models were written from the docs alone (each has a header saying what
it models and which verdicts to expect); the verdicts asserted here were
worked out by hand from the nets, not copied from pnc's output:
check passes, analyse says what the net really does, simulate runs, and
`pnc simulate`, the generated Python and the generated C print the same
trace byte for byte.
"""

from __future__ import annotations

import json
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest
from tools import require_tools

REPO = Path(__file__).resolve().parent.parent
EXAMPLES = REPO / "models" / "examples"
STRICT_C = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-Wconversion", "-Wshadow"]

# path under models/examples, the generated files' base name, --until
MODELS = {
    "mutex.pn": ("mutex", "30"),
    "philosophers.pn": ("philosophers", "50"),
    "producer_unbounded.pn": ("producer_unbounded", "20"),
    "cell": ("cell", "60"),
    "traffic_light.pn": ("traffic", "80"),
    "conveyor.pn": ("conveyor", "100"),
    "paint_shop.pn": ("paint_shop", "40"),
    "gpensim_printshop": ("gpensim_printshop", "40"),
    "gpensim_bottling": ("gpensim_bottling", "60"),
}

#: the run-time rules each example is compared under (GPenSIM's examples run GPenSIM's loop, in every execution)
RULES: dict[str, list[str]] = {}


def pnc(*args: str, check_rc: int | None = 0) -> subprocess.CompletedProcess:
    run = subprocess.run([sys.executable, "-m", "pnc.cli", *args], capture_output=True, text=True, cwd=REPO,
                         timeout=60)
    assert "Traceback" not in run.stderr, run.stderr
    if check_rc is not None:
        assert run.returncode == check_rc, (args, run.stdout, run.stderr)
    return run


@cache
def report(example: str) -> dict:
    """The composed model's result of `pnc analyse --format json` (one run per model)."""
    results = json.loads(pnc("analyse", f"models/examples/{example}", "--format", "json").stdout)["results"]
    (composed,) = [r for r in results if r["scope"] == "model"]
    return composed


def need_gcc() -> None:
    require_tools("gcc")


def test_every_example_is_listed():
    on_disk = {p.name for p in EXAMPLES.iterdir() if p.suffix == ".pn" or p.is_dir()}
    assert on_disk == set(MODELS)


@pytest.mark.parametrize("example", MODELS)
def test_check_passes_without_warnings(example):
    run = pnc("check", f"models/examples/{example}")
    assert run.stderr == ""
    assert run.stdout.startswith(f"{MODELS[example][0]}: ")


# ---------------------------------------------------------------------------
# the verdicts, worked out by hand


def test_mutex_is_safe_live_and_reversible_with_the_mutual_exclusion_invariant():
    r = report("mutex.pn")
    assert (r["complete"], r["safe"], r["deadlock_free"], r["live"], r["reversible"]) == (True, True, True, True, True)
    # states: each process idle/waiting/critical, never both critical: 3 * 3 - 1
    assert r["states"] == 8
    assert {"pSem": 1, "pCrit1": 1, "pCrit2": 1} in r["p_invariants"]
    # process1 alone never loses the semaphore to process2: its verdicts are about it alone, so a
    # requirement on them alone fails (the composed model meets them: the next test)
    alone = pnc("analyse", "models/examples/mutex.pn", "--module", "process1",
                "--require", "deadlock-free,bounded,safe,live,reversible", check_rc=1)
    assert ("requirement not met: module process1: deadlock-free holds for module process1 alone; pSem is written "
            "by process2; not checked on the composed model (analysed with --module)") in alone.stderr


def test_mutex_meets_every_requirement():
    pnc("analyse", "models/examples/mutex.pn", "--require", "deadlock-free,bounded,safe,live,reversible")


def test_philosophers_deadlock_when_all_hold_their_left_fork():
    r = report("philosophers.pn")
    assert r["complete"] and r["safe"] and r["deadlock_free"] is False and r["live"] is False
    (dead,) = r["deadlocks"]
    assert dead["marking"] == {"pLeft0": 1, "pLeft1": 1, "pLeft2": 1}
    assert sorted(dead["trace"]) == ["tTakeLeft0", "tTakeLeft1", "tTakeLeft2"]
    failed = pnc("analyse", "models/examples/philosophers.pn", "--require", "deadlock-free", check_rc=1)
    assert "deadlock-free" in failed.stderr
    text = pnc("analyse", "models/examples/philosophers.pn").stdout
    assert "deadlock 1: pLeft0=1, pLeft1=1, pLeft2=1" in text and "shortest trace (3 firings)" in text


def test_the_unbounded_producer_has_omega_on_the_store_only():
    r = report("producer_unbounded.pn")
    assert r["bounded"] is False
    assert r["bounds"] == {"pReady": 1, "pStore": "omega", "pPacker": 1}
    assert r["pumping"]["pStore"]["loop"] == ["tProduce"]
    pnc("analyse", "models/examples/producer_unbounded.pn", "--require", "bounded", check_rc=1)


def test_the_cell_is_bounded_by_its_inhibitors_and_live():
    r = report("cell")
    assert r["complete"] and r["bounded"] and r["deadlock_free"] and r["live"] and r["reversible"]
    bounds = r["bounds"]
    assert (bounds["pRaw"], bounds["pBuffer"]) == (3, 2)
    assert all(bound == 1 for place, bound in bounds.items() if place not in ("pRaw", "pBuffer"))


def test_the_traffic_light_never_shows_two_greens():
    r = report("traffic_light.pn")
    assert r["complete"] and r["safe"] and r["deadlock_free"] and r["live"] and r["reversible"]
    # pClear + every non-red light = 1: at most one road is not red
    assert {"pClear": 1, "pMainGreen": 1, "pMainYellow": 1, "pSideGreen": 1, "pSideYellow": 1} in r["p_invariants"]
    assert r["guarded_transitions"] == ["tPress"]  # tSideCaution only has a firing_time: it forbids nothing


def test_the_conveyor_ends_with_every_parcel_in_a_lane():
    r = report("conveyor.pn")
    assert r["complete"] and r["bounded"] and r["k_bound"] == 3 and r["conservative"]
    assert r["deadlock_free"] is False and r["live"] is False
    # the skeleton ignores the `where` clauses: 3 parcels in 3 lanes, C(5, 2) = 10 dead markings
    assert len(r["deadlocks"]) == 10
    assert all(sum(d["marking"].values()) == 3 and set(d["marking"]) <= {"pNorth", "pSouth", "pFreight"}
               for d in r["deadlocks"])


def test_the_gpensim_printshop_is_bounded_and_deadlock_free():
    r = report("gpensim_printshop")
    assert r["complete"] and r["bounded"] and r["deadlock_free"] and r["reversible"]
    assert (r["bounds"]["pQueue"], r["bounds"]["pPaper"]) == (3, 2)


def test_the_printshop_second_printer_is_not_dead():
    run = pnc("simulate", "models/examples/gpensim_printshop")
    assert "start tPrint2" in run.stdout
    r = report("gpensim_printshop")
    assert r["dead_transitions"] == [] and r["live"]
    # the packer alone: its in port is fed enough for the weight-2 arc, so tPack is not dead
    results = json.loads(pnc("analyse", "models/examples/producer_unbounded.pn", "--module", "packer",
                             "--format", "json").stdout)["results"]
    assert results[0]["dead_transitions"] == []


def test_analyse_formats_module_and_output_file(tmp_path):
    out = tmp_path / "report.md"
    pnc("analyse", "models/examples/cell", "--format", "markdown", "-o", str(out))
    markdown = out.read_text()
    assert markdown.startswith("# Analysis of `cell`")
    assert "| model | `cell` | yes | 108 |" in markdown  # ip ignored by default (94 with the priority filter)
    alone = pnc("analyse", "models/examples/cell", "--module", "machineA").stdout
    assert "module machineA" in alone and "model cell" not in alone
    missing = pnc("analyse", "models/examples/cell", "--module", "machineC", check_rc=2)
    assert "error: no module named 'machineC' in model 'cell'" in missing.stderr
    assert "did you mean 'machineB'?" in missing.stderr


# ---------------------------------------------------------------------------
# simulate, compile, and the three traces


@pytest.fixture(scope="module")
def compiled(tmp_path_factory):
    """Every example compiled once, and its C trace program built with strict warnings."""
    need_gcc()
    root = tmp_path_factory.mktemp("examples")
    for example, (name, _) in MODELS.items():
        out = root / name
        pnc("compile", f"models/examples/{example}", "-o", str(out), *RULES.get(example, []))
        build = subprocess.run(["gcc", *STRICT_C, str(out / f"{name}_trace.c"), "-o", str(out / "trace")],
                               capture_output=True, text=True)
        assert build.returncode == 0, build.stderr
    return root


def three_traces(compiled: Path, example: str, *tokens: tuple[str, Path]) -> tuple[str, str, str]:
    name, until = MODELS[example]
    token_args = [arg for place, csv in tokens for arg in ("--tokens", f"{place}={csv}")]
    reference = pnc("simulate", f"models/examples/{example}", "--until", until, *token_args,
                    *RULES.get(example, [])).stdout
    python = subprocess.run([sys.executable, str(compiled / name / f"{name}.py"), "--until", until, *token_args],
                            capture_output=True, text=True, check=True).stdout
    c_args = [arg for place, csv in tokens for arg in (place, str(csv))]
    c = subprocess.run([str(compiled / name / "trace"), until, *c_args],
                       capture_output=True, text=True, check=True).stdout
    return reference, python, c


@pytest.mark.parametrize("example", MODELS)
def test_the_three_traces_are_identical(compiled, example):
    reference, python, c = three_traces(compiled, example)
    assert reference.splitlines()[-2].split()[1] == "end"
    assert python == reference
    assert c == reference


def test_the_timed_runs_do_what_the_headers_say(compiled):
    philosophers = three_traces(compiled, "philosophers.pn")[0].splitlines()
    assert philosophers[-2:] == ["1.000 end deadlock", "1.000 marking pLeft0=1 pLeft1=1 pLeft2=1"]
    producer = three_traces(compiled, "producer_unbounded.pn")[0].splitlines()
    # 19 parts made by 19; tPack takes 2 at 2, 7, 12 and 17; at 20 both transitions are firing
    # (their tokens are out of pReady and pPacker), so the store shows 19 - 8 = 11, and the
    # two firings in flight are listed with their completion times
    assert producer[-1] == "20.000 marking pStore=11 firing tProduce@20.000 tPack@22.000"
    conveyor = three_traces(compiled, "conveyor.pn")[0]
    assert "0.75 warn tScan overweight parcel\n0.75 start tScan scanned=2" in conveyor
    assert conveyor.endswith("4.00 end quiescent\n4.00 marking pNorth=1 pSouth=1 pFreight=1\n")
    traffic = three_traces(compiled, "traffic_light.pn")[0]
    assert "warn tSideCaution pedestrians are queueing up" in traffic


def test_tokens_from_a_csv_reach_all_three_alike(compiled, tmp_path):
    csv = tmp_path / "parcels.csv"
    csv.write_text("# two more parcels\nweight,dest,size\n3.25,north,SMALL\n21,south,large\n")
    reference, python, c = three_traces(compiled, "conveyor.pn", ("pIncoming", csv))
    assert reference.endswith("6.50 end quiescent\n6.50 marking pNorth=2 pSouth=1 pFreight=2\n")
    assert python == reference and c == reference


def test_gpensim_to_pn_and_pn_to_pnml_round_trips(tmp_path):
    converted = tmp_path / "printshop.pn"
    pnc("convert", "models/examples/gpensim_printshop", "-o", str(converted))
    original = pnc("simulate", "models/examples/gpensim_printshop").stdout
    assert pnc("simulate", str(converted)).stdout == original
    net = tmp_path / "philosophers.pnml"
    pnc("convert", "models/examples/philosophers.pn", "--to", "pnml", "-o", str(net))
    back = tmp_path / "philosophers_back.pn"
    pnc("convert", str(net), "-o", str(back))
    r = json.loads(pnc("analyse", str(back), "--format", "json").stdout)["results"][-1]
    assert r["deadlocks"][0]["marking"] == {"pLeft0": 1, "pLeft1": 1, "pLeft2": 1}


# ---------------------------------------------------------------------------
# misuse: a located error, exit 2, no traceback, nothing half written


@pytest.mark.parametrize("args, message", [
    (["check", "models/examples/nowhere.pn"], "no such file or directory"),
    (["simulate", "models/examples/mutex.pn", "--until", "soon"], "--until expects a non-negative time"),
    (["simulate", "models/examples/mutex.pn", "--until", "1.2345"], "at most 3 decimals"),
    (["simulate", "models/examples/conveyor.pn", "--tokens", "pNowhere=x.csv"], "'pNowhere' is not a place of conveyor"),
    (["analyse", "models/examples/mutex.pn", "--require", "fast"], "unknown property 'fast'"),
])
def test_misuse_is_a_clear_error(args, message):
    run = pnc(*args, check_rc=2)
    assert message in run.stderr and run.stdout == ""


def test_bad_token_csv_points_at_the_cell(tmp_path):
    csv = tmp_path / "bad.csv"
    csv.write_text("weight,dest,size\n1,west,small\n")
    run = pnc("simulate", "models/examples/conveyor.pn", "--tokens", f"pIncoming={csv}", check_rc=2)
    assert f"{csv}:2:3: error: 'west' is not a member of Dest (field dest): expected one of north, south" in run.stderr


def test_an_empty_directory_is_an_error(tmp_path):
    run = pnc("check", str(tmp_path), check_rc=2)
    assert "holds no .pn files" in run.stderr
    (tmp_path / "empty.pn").write_text("# nothing yet\n")
    out = tmp_path / "out"
    run = pnc("compile", str(tmp_path), "-o", str(out), check_rc=2)
    assert "empty.pn:1:1: error: the model has no places and no transitions" in run.stderr
    assert not out.exists()


def test_unwritable_outputs_are_errors_and_nothing_is_half_written(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    for args in (["compile", "models/examples/mutex.pn", "-o", str(blocker / "out")],
                 ["analyse", "models/examples/mutex.pn", "-o", str(blocker / "report.txt")],
                 ["simulate", "models/examples/mutex.pn", "--trace", str(blocker / "trace.txt")]):
        run = pnc(*args, check_rc=2)
        assert "error: cannot write" in run.stderr, args
    half = tmp_path / "half"
    (half / "mutex.py").mkdir(parents=True)  # the controller's file name is taken by a directory
    run = pnc("compile", "models/examples/mutex.pn", "-o", str(half), check_rc=2)
    assert f"cannot write '{half / 'mutex.py'}'" in run.stderr
    assert sorted(p.name for p in half.iterdir()) == ["mutex.py"]  # no mutex.h, no mutex_trace.c


def test_an_empty_token_csv_is_an_error():
    run = pnc("simulate", "models/examples/conveyor.pn", "--tokens", "pIncoming=/dev/null", check_rc=2)
    assert "error: missing header row (expected size, weight, dest)" in run.stderr
