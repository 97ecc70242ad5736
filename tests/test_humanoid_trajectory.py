"""pnc.simulation.trajectory and pnc.reports.plots on hand-made runs (no parser, no simulator)."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from pnc.errors import PncError
from pnc.model import FIXED, INT, Model, Variable
from pnc.simulation.robot import load_robot
from pnc.simulation.trajectory import (angle_rows, angles_csv, default_pose_ticks, format_decimal, movement_ends,
                            trajectories, write_angles)

#: the humanoid's robot description: its [[link]] tables are the stick figure
HUMANOID_ROBOT = load_robot(Path(__file__).resolve().parent.parent / "models" / "humanoid" / "robot" / "joints.toml")


@dataclass(frozen=True)
class FakeEvent:
    time: int
    kind: str
    transition: str | None
    changes: tuple = ()
    message: str = ""


@dataclass(frozen=True)
class FakeRun:
    events: tuple
    end_time: int = 0


MODEL = Model("robot", (), (), (), (), variables=(
    Variable("A.alpha", FIXED, 0, -70_000, 70_000),
    Variable("helper", FIXED, 0),                    # no range: not an angle
    Variable("B.gamma", FIXED, 1_500, -145_000, 0),
    Variable("count", INT, 3, 0, 10),
))


def run_of(*events) -> FakeRun:
    return FakeRun(tuple(FakeEvent(*e) for e in events), end_time=max(e[0] for e in events))


def test_format_decimal_keeps_the_sign_and_precision():
    assert format_decimal(-500, 3) == "-0.500"
    assert format_decimal(60_250, 3) == "60.250"
    assert format_decimal(0, 3) == "0.000"
    assert format_decimal(-7, 0) == "-7"
    assert format_decimal(5, 1) == "0.5"


def test_trajectories_start_with_the_initial_value_and_skip_unranged_variables():
    run = run_of((1000, "complete", "t", (("A.alpha", 500), ("helper", 9))),
                 (2000, "complete", "t", (("A.alpha", 1000),)))
    result = trajectories(MODEL, run)
    assert list(result) == ["A.alpha", "B.gamma", "count"]
    assert result["A.alpha"].points == ((0, 0), (1000, 500), (2000, 1000))
    assert result["B.gamma"].points == ((0, 1500),)
    assert not result["B.gamma"].moved
    assert result["A.alpha"].value_at(1999) == 500
    assert result["A.alpha"].value_at(2000) == 1000


def test_one_row_per_instant_even_when_several_events_change_angles_then():
    run = run_of((1000, "complete", "t1", (("A.alpha", 500),)),
                 (1000, "complete", "t2", (("B.gamma", -500),)),
                 (1000, "start", "t3", (("helper", 4),)),
                 (3000, "complete", "t1", (("count", 4),)),
                 (4000, "end", None, (), "stop"))
    assert angle_rows(MODEL, run) == [(0, (0, 1500, 3)), (1000, (500, -500, 3)), (3000, (500, -500, 4))]
    assert angles_csv(MODEL, run) == (
        "time,A.alpha,B.gamma,count\n"
        "0.000,0.000,1.500,3\n"
        "1.000,0.500,-0.500,3\n"
        "3.000,0.500,-0.500,4\n")


def test_write_angles_writes_the_file(tmp_path):
    target = tmp_path / "sub" / "angles.csv"
    write_angles(MODEL, run_of((1000, "complete", "t", (("A.alpha", -250),))), target)
    assert target.read_text().splitlines()[-1] == "1.000,-0.250,1.500,3"


def test_movement_ends_are_reversals_rests_and_the_last_change():
    steps = [(1000 * k, (("A.alpha", 500 * k),)) for k in range(1, 5)]            # up to 2.0 by t=4
    steps += [(4000 + 500 * k, (("A.alpha", 2000 - 500 * k),)) for k in range(1, 3)]  # reverse: 1.0 by t=5
    steps += [(20_000, (("A.alpha", 1500),))]                                     # after a long rest
    run = run_of(*[(t, "complete", "t", c) for t, c in steps])
    assert movement_ends(trajectories(MODEL, run)["A.alpha"]) == [4000, 5000, 20_000]
    assert default_pose_ticks(MODEL, run) == [0, 4000, 5000, 20_000]


def test_forward_kinematics_moves_what_the_angles_say():
    from pnc.reports.plots import body_of, forward_kinematics

    body = body_of(HUMANOID_ROBOT)

    rest = forward_kinematics({}, body)
    assert np.allclose(rest["HN"][1], [0, 0, 0.8])                   # head on top of the torso
    assert np.allclose(rest["LL"][1], [-0.1, 0, -0.9])               # left foot under the left hip
    bent = forward_kinematics({"TR.beta": 90.0}, body)
    assert np.allclose(bent["TR"][1], [0.55, 0, 0])                   # torso turned about y, onto x
    assert np.allclose(bent["HN"][1], [0.8, 0, 0])                    # and the head with it
    elbow = forward_kinematics({"LF.gamma": 90.0}, body)
    assert np.allclose(elbow["LF"][1] - elbow["LF"][0], [0, 0.27, 0])  # forearm flexed forward
    mirrored_l = forward_kinematics({"LA.alpha": 90.0}, body)["LA"]
    mirrored_r = forward_kinematics({"RA.alpha": -90.0}, body)["RA"]
    assert np.allclose(mirrored_l[1] - mirrored_l[0], mirrored_r[1] - mirrored_r[0])  # Table I mirror


def test_plots_are_pngs_even_when_nothing_moved(tmp_path):
    pytest.importorskip("matplotlib", reason="matplotlib is in the test extra; install pnc[test]")
    from pnc.reports.plots import plot_run, plot_pose

    robot = Model("robot", (), (), (), (), variables=(Variable("HN.alpha", FIXED, 0, -70_000, 70_000),))
    moving = run_of((1000, "complete", "t", (("HN.alpha", 500),)), (2000, "end", None, (), "stop"))
    still = run_of((5000, "end", None, (), "stop"))
    for name, run in (("moving", moving), ("still", still)):
        plot_run(robot, run, tmp_path / f"{name}.png")
        plot_pose(robot, run, tmp_path / f"{name}_pose.png", [0, 1000], robot=HUMANOID_ROBOT)
        for picture in (tmp_path / f"{name}.png", tmp_path / f"{name}_pose.png"):
            assert picture.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_missing_matplotlib_is_a_clear_error(tmp_path, monkeypatch):
    from pnc.reports.plots import plot_run

    monkeypatch.setitem(sys.modules, "matplotlib", None)   # makes `import matplotlib` fail
    with pytest.raises(PncError) as problem:
        plot_run(MODEL, run_of((1000, "end", None, (), "stop")), tmp_path / "x.png")
    assert "matplotlib" in str(problem.value)
    assert not (tmp_path / "x.png").exists()


def test_pose_of_a_model_without_joint_angles_is_an_error(tmp_path):
    from pnc.reports.plots import plot_pose

    other = Model("pump", (), (), (), (), variables=(Variable("level", INT, 0, 0, 9),))
    with pytest.raises(PncError) as problem:
        plot_pose(other, run_of((1000, "end", None, (), "stop")), tmp_path / "x.png", [0], robot=HUMANOID_ROBOT)
    assert "none of its joint angles" in str(problem.value)


def test_negative_pose_time_is_an_error(tmp_path):
    pytest.importorskip("matplotlib", reason="matplotlib is in the test extra; install pnc[test]")
    from pnc.reports.plots import plot_pose

    robot = Model("robot", (), (), (), (), variables=(Variable("HN.alpha", FIXED, 0, -70_000, 70_000),))
    with pytest.raises(PncError):
        plot_pose(robot, run_of((1000, "end", None, (), "stop")), tmp_path / "x.png", [-1], robot=HUMANOID_ROBOT)
