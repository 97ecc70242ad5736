"""The humanoid of the seed paper, end to end through the real CLI.

The expected trajectories are computed here from the paper's formulas
(section V: Δ, n = Δ/δ, T_cycle = duration/n, pause = T_cycle − T_ta; a
"pause, then move" cycle), independently of the model, and compared with
every change of every angle that the simulator reports.
"""

from __future__ import annotations

import csv
import math
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "models" / "humanoid"
FIGURE5 = MODEL / "commands" / "figure5.csv"
EXAMPLE = ROOT / "examples" / "python" / "drive_humanoid.py"

DELTA = Fraction(1, 2)      # δ: degrees per firing
FIRING = Fraction(1, 4)     # T_ta: firing time of a moving transition
HEADER = "module,axis,action,degrees,start_at,duration"

# Table I, as the paper prints it (LF/RF/LL/RL have gamma only).
TABLE_I = {
    "HN": ((-70, 70), (-63, 63), (-60, 30)),
    "LA": ((-30, 130), (-40, 170), (-40, 170)),
    "RA": ((-130, 30), (-170, 40), (-40, 170)),
    "LF": (None, None, (0, 150)),
    "RF": (None, None, (0, 150)),
    "TR": ((-30, 30), (-40, 40), (-90, 30)),
    "LT": ((-50, 45), (-30, 45), (-15, 90)),
    "RT": ((-45, 50), (-45, 30), (-15, 90)),
    "LL": (None, None, (-145, 0)),
    "RL": (None, None, (-145, 0)),
}
ANGLES = [f"{link}.{axis}" for link, roms in TABLE_I.items()
          for axis, rom in zip(("alpha", "beta", "gamma"), roms) if rom is not None]


def pnc(*args: str, cwd: Path = ROOT, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pnc.cli", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


# ---------------------------------------------------------------- the paper's formulas

def expected_trajectories(commands: list[dict]) -> dict[str, list[tuple[Fraction, Fraction]]]:
    """Every change of every angle, as (time, value), from section V.

    A command for an angle starts at max(start_at, the end of the previous
    command for that angle); its n = |Δ|/δ cycles are "pause, then move", so
    the k-th firing completes at start + k·(pause + T_ta) = start + k·T_cycle.
    """
    value = {name: Fraction(0) for name in ANGLES}
    free_at = {name: Fraction(0) for name in ANGLES}
    changes: dict[str, list[tuple[Fraction, Fraction]]] = {name: [] for name in ANGLES}
    for command in commands:
        name = f"{command['module']}.{command['axis']}"
        degrees = Fraction(command["degrees"])
        goal = degrees if command["action"] == "goto" else value[name] + degrees
        delta = goal - value[name]
        n = math.ceil(abs(delta) / DELTA)
        start = max(Fraction(command["start_at"]), free_at[name])
        cycle = Fraction(command["duration"]) / n
        pause = cycle - FIRING
        assert pause >= 0, "the figure-5 commands never need a negative pause"
        direction = 1 if delta > 0 else -1
        for k in range(1, n + 1):
            changes[name].append((start + k * (pause + FIRING), value[name] + direction * min(k * DELTA, abs(delta))))
        value[name] = goal
        free_at[name] = start + Fraction(command["duration"])
    return changes


def read_commands(path: Path) -> list[dict]:
    lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
    return list(csv.DictReader(lines))


def changes_from_csv(path: Path) -> dict[str, list[tuple[Fraction, Fraction]]]:
    """Per angle, the (time, value) of every row where it differs from the row before."""
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    changes: dict[str, list[tuple[Fraction, Fraction]]] = {name: [] for name in rows[0] if name != "time"}
    for before, row in zip(rows, rows[1:]):
        for name in changes:
            if row[name] != before[name]:
                changes[name].append((Fraction(row["time"]), Fraction(row[name])))
    return changes


def simulate(tmp_path: Path, commands_csv: str, *extra: str, until: int = 440) -> tuple[str, Path]:
    commands = tmp_path / "commands.csv"
    commands.write_text(commands_csv)
    angles = tmp_path / "angles.csv"
    result = pnc("simulate", MODEL, "--commands", commands, "--until", until, "--angles", angles, *extra)
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    return result.stdout, angles


# ---------------------------------------------------------------- the model

def test_check_reads_the_whole_humanoid():
    result = pnc("check", MODEL, "-v")
    assert result.returncode == 0, result.stderr
    summary = result.stdout.splitlines()[0]
    # Commands + 10 links + 22 angle submodules; 22 axes x 7 variables (the angle, its encoder, 5 helpers);
    # 22 axes x 13 transitions + 10 link dispatchers + tRejectCommand; 22 x 6 + 10 + 2 properties
    assert summary.startswith("humanoid: 33 modules, 187 places, 297 transitions, ")
    assert "154 variables" in summary and "144 properties" in summary
    for module in ("HN", "HNa", "TRb", "RLg", "Commands"):
        assert f"  module {module}:" in result.stdout
    alone = pnc("check", MODEL / "humanoid.pn")        # its imports make the file the whole model
    assert alone.returncode == 0 and alone.stdout.splitlines()[0] == summary


def test_every_angle_has_its_table_i_range():
    from pnc.frontend.load import load

    model = load(MODEL).model
    ranged = {v.name: (v.low, v.high) for v in model.variables if v.low is not None and not v.is_input}
    # each angle's encoder reads the whole turn (docs/humanoid.md, "Closing the loop")
    encoders = {v.name: (v.low, v.high) for v in model.variables if v.is_input}
    assert encoders == {f"{name}_measured": (-180 * model.tick_scale(), 180 * model.tick_scale()) for name in ANGLES}
    scale = model.tick_scale()
    expected = {}
    for link, roms in TABLE_I.items():
        for axis, rom in zip(("alpha", "beta", "gamma"), roms):
            if rom is not None:
                expected[f"{link}.{axis}"] = (rom[0] * scale, rom[1] * scale)
    assert ranged == expected
    assert [v.name for v in model.variables if v.low is not None and not v.is_input] == ANGLES


def test_figure5_commands_file_is_the_paper_s():
    assert read_commands(FIGURE5) == [
        {"module": "HN", "axis": "gamma", "action": "add", "degrees": "5", "start_at": "0", "duration": "60"},
        {"module": "TR", "axis": "beta", "action": "goto", "degrees": "-40", "start_at": "60", "duration": "60"},
        {"module": "HN", "axis": "alpha", "action": "goto", "degrees": "30", "start_at": "120", "duration": "60"},
        {"module": "HN", "axis": "alpha", "action": "goto", "degrees": "-30", "start_at": "180", "duration": "60"},
    ]


# ---------------------------------------------------------------- figure 5, the whole trajectory

@pytest.fixture(scope="module")
def figure5_run(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("figure5")
    angles, plot, pose = tmp / "angles.csv", tmp / "angles.png", tmp / "pose.png"
    result = pnc("simulate", MODEL, "--commands", FIGURE5, "--until", 440, "--angles", angles,
                 "--plot", plot, "--pose", pose, "--pose-times", "0,60,120,180,240")
    assert result.returncode == 0, result.stderr
    return result.stdout, angles, plot, pose


def test_figure5_whole_trajectory_matches_the_paper(figure5_run):
    _, angles, _, _ = figure5_run
    expected = expected_trajectories(read_commands(FIGURE5))
    got = changes_from_csv(angles)
    assert set(got) == set(ANGLES)
    for name in ANGLES:
        assert got[name] == expected[name], name


def test_figure5_reaches_the_paper_s_end_points(figure5_run):
    _, angles, _, _ = figure5_run
    got = changes_from_csv(angles)
    assert got["HN.gamma"][-1] == (60, 5)
    assert got["TR.beta"][-1] == (120, -40)
    assert (180, 30) in got["HN.alpha"]
    assert got["HN.alpha"][-1] == (240, -30)
    # command 4: 120 firings of tHNa- with a 0.25 TU pause, one every 0.5 TU
    fourth = [change for change in got["HN.alpha"] if change[0] > 180]
    assert len(fourth) == 120
    assert [t for t, _ in fourth] == [180 + Fraction(k, 2) for k in range(1, 121)]
    moving = {name for name, changes in got.items() if changes}
    assert moving == {"HN.gamma", "TR.beta", "HN.alpha"}


def test_figure5_trace_moves_with_the_right_transitions(figure5_run):
    trace, _, _, _ = figure5_run
    lines = trace.splitlines()
    completes = [line.split()[2] for line in lines if line.split()[1] == "complete"]
    assert completes.count("tHNg+") == 10
    assert completes.count("tTRb-") == 80
    assert completes.count("tHNa+") == 60
    assert completes.count("tHNa-") == 120
    assert not [line for line in lines if " warn " in line]
    # once the last command is done nothing can happen before new commands
    # arrive, and the command queue is empty: the run ends quiescent, every axis idle
    assert lines[-2] == "240.000 end quiescent"
    assert lines[-1] == "240.000 marking " + " ".join(
        f"p{name.split('.')[0]}{name.split('.')[1][0]}Idle=1" for name in ANGLES)
    # the fourth command's firings of tHNa- start 0.25 TU before they complete
    assert "180.250 start tHNa-" in lines
    assert any(line.startswith("180.500 complete tHNa- HN.alpha=29.500") for line in lines)


def test_angles_csv_format(figure5_run):
    _, angles, _, _ = figure5_run
    lines = angles.read_text().splitlines()
    assert lines[0] == ",".join(["time", *ANGLES])
    assert lines[1] == ",".join(["0.000"] + ["0.000"] * len(ANGLES))
    times = [line.split(",")[0] for line in lines[1:]]
    assert all(len(t.split(".")[1]) == 3 for t in times)
    assert [Fraction(t) for t in times] == sorted({Fraction(t) for t in times})  # one row per instant
    assert lines[-1].split(",")[0] == "240.000"
    # header, initial row, and 10 + 80 + 60 + 120 changes at as many distinct instants
    assert len(lines) == 1 + 1 + 10 + 80 + 60 + 120


def test_plot_and_pose_are_pngs(figure5_run):
    pytest.importorskip("matplotlib", reason="matplotlib is in the test extra; install pnc[test]")
    _, _, plot, pose = figure5_run
    for picture in (plot, pose):
        data = picture.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
        assert len(data) > 10_000


# ---------------------------------------------------------------- the decisions of docs/humanoid.md

def test_out_of_range_targets_are_clamped_with_a_warning(tmp_path):
    trace, angles = simulate(tmp_path, f"{HEADER}\nHN,alpha,goto,100,0,70\nHN,gamma,add,40,0,30\n")
    got = changes_from_csv(angles)
    assert got["HN.alpha"][-1] == (70, 70)        # clamped to 70: 140 steps, one every 0.5 TU
    assert len(got["HN.alpha"]) == 140
    assert got["HN.gamma"][-1] == (30, 30)        # clamped to 30: 60 steps, one every 0.5 TU
    warnings = [line for line in trace.splitlines() if " warn " in line]
    assert warnings == [
        "0.000 warn tHNaDispatcher target outside the range of motion (Table I): clamped to the limit",
        "0.000 warn tHNgDispatcher target outside the range of motion (Table I): clamped to the limit",
    ]


def test_overlapping_commands_wait_in_fifo_order(tmp_path):
    _, angles = simulate(tmp_path, f"{HEADER}\nHN,alpha,goto,10,0,20\nHN,alpha,goto,0,5,10\n")
    got = changes_from_csv(angles)["HN.alpha"]
    assert got[:20] == [(Fraction(k), Fraction(k, 2)) for k in range(1, 21)]   # 10° over 20 TU
    assert got[20:] == [(20 + Fraction(k, 2), 10 - Fraction(k, 2)) for k in range(1, 21)]  # starts at 20, not 5


def test_a_remainder_below_delta_is_the_last_step(tmp_path):
    _, angles = simulate(tmp_path, f"{HEADER}\nHN,beta,add,1.25,0,3\n")
    assert changes_from_csv(angles)["HN.beta"] == [(1, Fraction(1, 2)), (2, 1), (3, Fraction(5, 4))]


def test_too_short_a_duration_runs_the_steps_back_to_back(tmp_path):
    trace, angles = simulate(tmp_path, f"{HEADER}\nLA,alpha,goto,10,0,1\n")
    got = changes_from_csv(angles)["LA.alpha"]
    assert got == [(Fraction(k, 4), Fraction(k, 2)) for k in range(1, 21)]    # 20 x 0.25 TU = 5 TU
    assert "0.000 warn tLAaDispatcher duration shorter than n firings of 0.25 TU: the steps run back to back" \
        in trace.splitlines()


def test_start_at_waits_for_the_clock_even_when_nothing_else_happens(tmp_path):
    _, angles = simulate(tmp_path, f"{HEADER}\nRL,gamma,goto,-1,100.5,2\n", until=200)
    assert changes_from_csv(angles)["RL.gamma"] == [(Fraction("101.5"), Fraction(-1, 2)), (Fraction("102.5"), -1)]


def test_a_command_for_a_missing_axis_is_dropped_with_a_warning(tmp_path):
    trace, angles = simulate(tmp_path, f"{HEADER}\nLF,alpha,add,10,0,10\nLF,gamma,add,1,0,2\n")
    assert "0.000 warn tRejectCommand command for an axis that forearms and legs do not have" \
           " (they move on gamma only): dropped" in trace.splitlines()
    got = changes_from_csv(angles)
    assert got["LF.gamma"] == [(1, Fraction(1, 2)), (2, 1)]
    assert {name for name, changes in got.items() if changes} == {"LF.gamma"}


def test_more_commands_than_the_buffer_holds_are_refused_and_the_run_goes_on(tmp_path):
    commands = tmp_path / "many.csv"
    commands.write_text(HEADER + "\n" + "HN,alpha,add,0.5,0,1\n" * 65)
    result = pnc("simulate", MODEL, "--commands", commands, "--until", 100)
    assert result.returncode == 0
    assert "warning: pCommandsBuffer was full: 1 of the 65 tokens pushed into it refused (the first is token 65)" \
        in result.stderr
    # the 64 it took run: 64 moves of 0.5 degrees
    lines = result.stdout.splitlines()
    assert lines[-2] == "64.000 end quiescent"
    assert [line for line in lines if "HN.alpha=" in line][-1] == "64.000 complete tHNa+ HN.alpha=32.000"


def test_an_unknown_link_in_the_script_is_a_located_error(tmp_path):
    commands = tmp_path / "bad.csv"
    commands.write_text(f"{HEADER}\nHM,alpha,add,10,0,10\n")
    result = pnc("simulate", MODEL, "--commands", commands, "--until", 10)
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
    assert f"{commands}:2:" in result.stderr


# ---------------------------------------------------------------- the example

def test_python_example_drives_the_generated_controller(tmp_path):
    generated = tmp_path / "generated"
    compiled = pnc("compile", MODEL, "-o", generated)
    assert compiled.returncode == 0, compiled.stderr
    result = subprocess.run([sys.executable, EXAMPLE, "--generated", generated], capture_output=True,
                            text=True, timeout=120, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert "t=440.000 HN.alpha=-30.000 HN.gamma=5.000 TR.beta=-40.000" in lines
    assert "t=60.000 HN.alpha=0.000 HN.gamma=5.000 TR.beta=0.000" in lines


# ---------------------------------------------------------------- verification

def test_analyse_verifies_every_module(tmp_path):
    import json

    report = tmp_path / "report.json"
    # the composed model (22 concurrent axes) is far too large to explore: the symbolic engine answers
    # about 30 s of CPU (the symbolic engine's liveness search takes up to its 60 s): room for a loaded machine
    result = pnc("analyse", MODEL, "--format", "json", "--max-states", 2000, "--no-progress", "-o", report,
                 timeout=900)
    assert result.returncode == 0, result.stderr
    results = json.loads(report.read_text())["results"]
    modules = {r["name"]: r for r in results if r["scope"] == "module"}
    assert len(modules) == 33
    axes = {name: r for name, r in modules.items() if len(name) == 3}
    assert len(axes) == 22
    for name, r in modules.items():
        assert r["complete"] and r["bounded"] and r["deadlock_free"], name
        assert r["dead_transitions"] == [], name
        # a fault is for good (until init): an axis that reaches its fault place never leaves it
        assert (r["live"], r["reversible"]) == ((False, False) if name in axes else (True, True)), name
    # one token circulates per axis (the P-invariant pIdle + p + p+ + p+Ready + p- + p-Ready + pSettle + pFault
    # = 1), and the environment fills the link buffer up to its capacity of 8: 8 x 9 markings
    for r in axes.values():
        assert r["states"] == 8 * 9 and r["k_bound"] == 8
        idle = next(p for p in r["bounds"] if p.endswith("Idle"))
        assert all(b == 1 for p, b in r["bounds"].items() if not p.endswith("buffer"))
        assert any(inv.get(idle) == 1 and len(inv) == 8 for inv in r["p_invariants"])
        # the loop's properties: fault within the timeout, refusal per axis (docs/humanoid.md, "Closing the loop")
        verdicts = {p["id"][4:]: p for p in r["properties"]}
        for prop in ("one_command", "fault_stops", "fault_refuses", "times_out"):
            assert verdicts[prop]["value"] is True and verdicts[prop]["timed"]["value"] is True, prop
        assert verdicts["fault_reachable"]["value"] is True
    for link in ("HN", "LA", "RA", "LF", "RF", "TR", "LT", "RT", "LL", "RL"):
        assert modules[link]["bounds"][f"p{link}buffer"] == 8   # the inhibitor arc's bound
    composed = next(r for r in results if r["scope"] == "model")
    assert composed["engine"] == "symbolic" and composed["complete"] is True
    # every combination: 65 queue fillings x 9 per link buffer x 8 states per axis
    assert composed["states"] == 65 * 9 ** 10 * 8 ** 22
    assert composed["deadlock_free"]
    # every property holds in the composed model too, the other axes going on while one is faulted among them
    assert all(p["value"] is True for p in composed["properties"])
    assert {"others_go_on", "others_move"} <= {p["id"] for p in composed["properties"]}
    # quiescent: every axis idle or faulted, every buffer empty (m0 among them); the witness is one of them
    assert composed["quiescent_states"] == 2 ** 22
    quiet_marking = composed["quiescent_witness"]["marking"]
    assert {p for p, v in quiet_marking.items() if v and not p.endswith(("Idle", "Fault"))} == set()
    # the same predicate as the traces' `end quiescent` (pnc.model.interface.dead_end_reason)
    from pnc.model.interface import dead_end_reason
    from pnc.pipeline import load

    model = load(MODEL).model
    quiet = composed["quiescent_witness"]["marking"]
    assert dead_end_reason(model, [quiet.get(p.name, 0) for p in model.places]) == "quiescent"
    assert "capacity 64" in composed["closure"][0]


def test_python_example_runs_on_the_committed_controller():
    import os

    if not (ROOT / "generated" / "humanoid.py").exists():
        if os.environ.get("CI"):
            pytest.fail("generated/humanoid.py is missing: run `pnc compile models/humanoid -o generated/`")
        pytest.skip("generated/humanoid.py not committed yet (the lead regenerates generated/)")
    result = subprocess.run([sys.executable, EXAMPLE], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert result.returncode == 0, result.stderr
    assert "t=240.000 HN.alpha=-30.000 HN.gamma=5.000 TR.beta=-40.000" in result.stdout.splitlines()
