"""The physics-simulated humanoid (issue 16, item 3): its description
(models/humanoid/robot/joints.toml and humanoid.xml) agrees with the model,
the plant loop leaves the net's run unchanged, and the closed loop in MuJoCo
brings every joint within 1° of its target after the settling time.

The MuJoCo tests skip locally without mujoco and FAIL under CI=true (the
test extra installs it, .ci/run the EGL libraries for the video).
"""

from __future__ import annotations

import csv
import math
import os
import subprocess
import sys
from pathlib import Path
from xml.etree import ElementTree

import pytest

from pnc.errors import PncError
from pnc.pipeline import load, python_controller, simulate
from pnc.simulation.plant import IdealPlant, arrivals, run_with_plant
from pnc.simulation.robot import check_against_model, load_robot, nao_angles
from pnc.simulation.run import format_trace

REPO = Path(__file__).resolve().parent.parent
HUMANOID = REPO / "models" / "humanoid"
FIGURE5 = HUMANOID / "commands" / "figure5.csv"
ROBOT = HUMANOID / "robot" / "joints.toml"
TICKS = 1000  # the humanoid's ticks per TU (precision 3)


def require_mujoco():
    """Skip (locally) or fail (CI=true) when MuJoCo is not installed."""
    try:
        import mujoco  # noqa: F401
    except ImportError:
        if os.environ.get("CI") == "true":
            pytest.fail("CI=true but mujoco is not installed (pip install '.[test]' brings it)")
        pytest.skip("mujoco not installed (pip install 'pnc[robot]')")


@pytest.fixture(scope="module")
def humanoid():
    return load(HUMANOID).model


@pytest.fixture(scope="module")
def robot():
    return load_robot(ROBOT)


def figure5_tokens(model):
    from pnc.frontend.tokens import read_tokens_csv
    from pnc.model.interface import command_place

    place = command_place(model)
    return {place: read_tokens_csv(model, place, str(FIGURE5))}


def modules(robot):
    return {j.name: j.module for j in robot.joints}


# --------------------------------------------------------------------------
# The description is data, and it agrees with the model and the MJCF


def test_the_robot_has_the_22_angles_of_table_i_with_the_models_ranges(humanoid, robot):
    ranged = [v.name for v in humanoid.variables if v.low is not None and not v.is_input]  # not the encoders
    assert list(robot.names) == ranged and len(ranged) == 22
    check_against_model(robot, humanoid)  # raises on a range that differs
    assert robot.joint("TR.gamma").low == -90 and robot.joint("LL.gamma").low == -145
    assert robot.seconds_per_tu == 0.1


def test_the_mjcf_has_one_limited_hinge_and_one_servo_per_joint(robot):
    root = ElementTree.parse(robot.mjcf).getroot()
    joints = {j.get("name"): j for j in root.find("worldbody").iter("joint")}
    assert set(joints) == set(robot.names)
    for joint in robot.joints:
        low, high = (float(v) for v in joints[joint.name].get("range").split())
        assert (low, high) == (joint.low, joint.high), joint.name
    servos = [a.get("joint") for a in root.find("actuator")]
    assert servos == list(robot.names)
    assert root.find("option").get("gravity") == "0 0 -9.81"
    assert root.find("compiler").get("angle") == "degree"


def test_the_speed_limits_are_the_nao_joints_scaled_to_the_tu(robot):
    # 4.16 rad/s (NAO's hip roll) is 23.8 degrees per TU at 0.1 s per TU; the
    # net never commands more than 0.5 degrees per 0.25 TU
    assert robot.joint("LT.beta").speed_deg_per_tu(robot.seconds_per_tu) == pytest.approx(23.835, abs=1e-3)
    assert min(j.speed_deg_per_tu(robot.seconds_per_tu) for j in robot.joints) > 0.5 / 0.25


def test_the_nao_mapping_leaves_the_trunk_out_and_clamps_to_the_nao_ranges(robot):
    pose = {name: 0.0 for name in robot.names} | {"TR.beta": -40.0, "HN.alpha": 30.0, "LF.gamma": 150.0,
                                                   "LA.alpha": 90.0, "LL.gamma": -60.0}
    nao = nao_angles(robot, pose)
    assert not {"TR.alpha", "TR.beta", "TR.gamma"} & set(nao) and len(nao) == 17
    assert math.degrees(nao["HeadPitch"]) == pytest.approx(-30.0)       # our alpha tips back, NAO's pitch down
    assert math.degrees(nao["LElbowRoll"]) == pytest.approx(-88.5)      # 150 flexion, clamped to the NAO's
    assert math.degrees(nao["LShoulderPitch"]) == pytest.approx(0.0)    # arm held forward
    assert math.degrees(nao["RShoulderPitch"]) == pytest.approx(90.0)   # arm hanging
    assert math.degrees(nao["LKneePitch"]) == pytest.approx(60.0)


def test_a_broken_robot_file_is_an_error_naming_it(tmp_path):
    bad = tmp_path / "joints.toml"
    bad.write_text('seconds_per_tu = 0.1\n[[joint]]\nname = "HN.alpha"\nrange = [-70, 70]\nsped = 7\n')
    with pytest.raises(PncError, match="joint 1: needs name, range"):
        load_robot(bad)
    bad.write_text('seconds_per_tu = 0.1\n[[joint]]\nname = "HN.alpha"\nrange = [-70, 70]\nspeed = 7\nnoa = "x"\n')
    with pytest.raises(PncError, match="unknown key 'noa'") as caught:
        load_robot(bad)
    assert caught.value.diagnostics[0].hint == "did you mean 'nao'?"


# --------------------------------------------------------------------------
# The plant loop: an ideal plant is today's run


def test_an_ideal_plant_measures_what_the_net_commands_and_leaves_the_run_as_it_was(humanoid, robot):
    program, controller = python_controller(humanoid)
    tokens = figure5_tokens(humanoid)
    plant = IdealPlant(robot.names, period_ticks=20)
    plant_run = run_with_plant(program, controller, plant, 440 * TICKS, tokens)
    assert format_trace(humanoid, plant_run.run) == format_trace(humanoid, simulate(humanoid, until=440 * TICKS,
                                                                                     tokens=tokens))
    assert all(s.measured == s.commanded for s in plant_run.samples) and len(plant_run.samples) == 4401
    found = arrivals(plant_run, modules(robot), TICKS)
    # figure 5's four commands: the third is superseded by the fourth at 180 TU
    assert [(a.joint, a.start, a.target, a.superseded) for a in found] == [
        ("HN.gamma", 0, 5.0, False), ("TR.beta", 60_000, -40.0, False),
        ("HN.alpha", 120_000, 30.0, True), ("HN.alpha", 180_000, -30.0, False)]
    assert [a.deadline for a in found] == [66_000, 126_000, 180_000, 246_000]  # + max(10 %, 2 TU)
    assert all(a.error == 0 for a in found if not a.superseded)


# --------------------------------------------------------------------------
# The closed loop in MuJoCo


def mujoco_run(humanoid, robot, until_tu: int, tokens, blocks=()):
    from pnc.simulation.mujoco_plant import MujocoPlant

    program, controller = python_controller(humanoid)
    plant = MujocoPlant(robot, TICKS)
    for joint, tick in blocks:
        plant.block(joint, tick)
    return run_with_plant(program, controller, plant, until_tu * TICKS, tokens)


def test_figure_5_on_the_simulated_humanoid_every_joint_arrives_within_1_degree(humanoid, robot):
    require_mujoco()
    tokens = figure5_tokens(humanoid)
    plant_run = mujoco_run(humanoid, robot, 250, tokens)
    # the net reads the encoders: each move completes when its joint has arrived, and none times out
    net = [(e.time, e.transition) for e in plant_run.run.events if e.kind == "start"]
    arrived = [(t, name) for t, name in net if name.endswith("Arrived")]
    assert [name for _, name in arrived] == ["tHNgArrived", "tTRbArrived", "tHNaArrived", "tHNaArrived"]
    assert [t for t, _ in arrived] <= [66_000, 126_000, 186_000, 246_000]  # each before its command's deadline
    assert not [name for _, name in net if name.endswith(("Timeout", "Refuse"))]
    found = [a for a in arrivals(plant_run, modules(robot), TICKS) if not a.superseded]
    assert [a.joint for a in found] == ["HN.gamma", "TR.beta", "HN.alpha"]
    assert all(a.error < 1.0 for a in found), [(a.joint, a.error) for a in found]
    # the still joints hold too, although the torso leans 40 degrees under them
    last = plant_run.samples[-1]
    assert max(abs(c - m) for c, m in zip(last.commanded, last.measured)) < 1.0


def test_a_random_script_on_the_simulated_humanoid_every_checked_command_arrives(humanoid, robot, tmp_path):
    """bench/robot.py measures 20 of these; one runs here (seed 1: 12 commands on 10 joints)."""
    require_mujoco()
    from robotscripts import random_script, write_script

    from pnc.frontend.tokens import read_tokens_csv
    from pnc.model.interface import command_place

    script = write_script(tmp_path / "random.csv", random_script(robot, seed=1))
    place = command_place(humanoid)
    plant_run = mujoco_run(humanoid, robot, 170, {place: read_tokens_csv(humanoid, place, str(script))})
    found = arrivals(plant_run, modules(robot), TICKS)
    checked = [a for a in found if not a.superseded]
    assert len(found) == 12 and len(checked) >= 8
    assert all(a.arrived for a in checked), [(a.joint, a.target, round(a.error, 3)) for a in checked]


def test_a_blocked_joint_does_not_arrive_and_the_others_do(humanoid, robot):
    require_mujoco()
    plant_run = mujoco_run(humanoid, robot, 250, figure5_tokens(humanoid), [("HN.alpha", 150 * TICKS)])
    found = {(a.joint, a.target): a for a in arrivals(plant_run, modules(robot), TICKS) if not a.superseded}
    assert not found[("HN.alpha", 30.0)].arrived and ("HN.alpha", -30.0) not in found  # refused, never started
    assert found[("HN.alpha", 30.0)].measured == pytest.approx(15.0, abs=1.0)  # where it was at 150 TU
    assert found[("HN.gamma", 5.0)].arrived and found[("TR.beta", -40.0)].arrived
    # the net itself reports it: the axis faults at its command's deadline (120 + 60 + 6 TU) and says why,
    # refuses the next command for HN.alpha (at 180 TU), and the other joints finish
    lines = format_trace(humanoid, plant_run.run).splitlines()
    assert "186.000 warn tHNaTimeout the joint did not arrive within 1° of its target by the command's deadline: " \
           "the axis is faulted" in lines
    assert "186.000 start tHNaTimeout" in lines and "186.000 start tHNaRefuse" in lines
    assert not [line for line in lines if "tHNaDispatcher" in line and float(line.split()[0]) >= 180]
    assert " marking pHNaFault=1 " in lines[-1]  # faulted for good, at the end of the run


def test_pnc_simulate_with_the_mujoco_plant_writes_angles_plot_and_video(humanoid, tmp_path):
    require_mujoco()
    angles, plot, video = tmp_path / "angles.csv", tmp_path / "track.png", tmp_path / "robot.mp4"
    run = subprocess.run([sys.executable, "-m", "pnc", "simulate", str(HUMANOID), "--plant", "mujoco",
                          "--commands", str(FIGURE5), "--until", "8", "--angles", str(angles), "--plot", str(plot),
                          "--video", str(video), "--video-speed", "4"],
                         check=False, capture_output=True, text=True, cwd=tmp_path, env=os.environ | {"MUJOCO_GL": "egl"})
    assert run.returncode == 0, run.stderr
    assert run.stdout == format_trace(humanoid, simulate(humanoid, until=8 * TICKS, tokens=figure5_tokens(humanoid)))
    assert "pnc: plant: 0 command(s) checked" in run.stderr  # figure 5's first deadline is at 66 TU
    with open(angles, newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0])[:3] == ["time", "HN.alpha", "HN.alpha_measured"] and len(rows[0]) == 45
    assert [r["time"] for r in rows[:2]] == ["0.000", "0.100"] and rows[-1]["time"] == "8.000"
    assert rows[-1]["HN.gamma"] == "0.500" and abs(float(rows[-1]["HN.gamma_measured"]) - 0.5) < 0.05
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    import imageio.v2 as imageio

    frames = imageio.get_reader(video).count_frames()
    assert frames == 6  # 0.8 s of robot time at 4x speed, 25 frames per second: 0, 1.6, ... 8 TU


@pytest.mark.parametrize("options, message", [
    (["--video", "x.mp4"], "error: --video needs a physics plant"),
    (["--plant", "mujoco", "--plant-block", "HN.alfa@3"], "'HN.alfa' is not a joint of the robot"),
    (["--plant", "mujoco", "--plant-block", "HN.alpha"], "--plant-block expects JOINT@T"),
    (["--plant", "mujoco", "--video", "x.avi"], "the file name must end in .mp4"),
    (["--plant", "mujoco", "--pose", "p.png"], "--pose draws the net's own run"),
])
def test_bad_plant_options_are_refused_before_the_run(tmp_path, options, message):
    if "--plant" in options:
        require_mujoco()
    run = subprocess.run([sys.executable, "-m", "pnc", "simulate", str(HUMANOID), "--until", "1", *options],
                         check=False, capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 2 and message in run.stderr and "Traceback" not in run.stderr
    assert run.stdout == "" and list(tmp_path.iterdir()) == []


def test_the_python_example_drives_the_simulated_humanoid(tmp_path):
    """examples/python/drive_humanoid.py --plant mujoco: the generated controller
    (generated/humanoid.py, not pnc's) and the physics in lock step."""
    require_mujoco()
    example = REPO / "examples" / "python" / "drive_humanoid.py"
    run = subprocess.run([sys.executable, str(example), "--plant", "mujoco", "--until", "130"], check=False,
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    lines = run.stdout.splitlines()
    assert lines[0] == ("t=0.000 HN.alpha=0.000 HN.gamma=0.000 TR.beta=0.000 "
                        "measured HN.alpha=0.000 HN.gamma=0.000 TR.beta=0.000")
    last = dict(item.split("=") for item in lines[-2].split(" measured ")[1].split())
    assert lines[-2].startswith("t=130.000 HN.alpha=4.500 HN.gamma=5.000 TR.beta=-40.000 measured ")
    assert abs(float(last["TR.beta"]) + 40) < 1 and abs(float(last["HN.gamma"]) - 5) < 1
    assert abs(float(last["HN.alpha"]) - 4.5) < 1  # still moving (--until: every instant before 130)
