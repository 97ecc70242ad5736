"""`pnc simulate --plant mujoco`: the generated controller driving the
physics-simulated humanoid (pnc.simulation.plant, pnc.simulation.mujoco_plant).

Everything that can be wrong is checked before the run (the robot's files,
the joint names of --plant-block, the output file names, MuJoCo's presence),
so a mistake costs no run and leaves no half-written file.
"""

from __future__ import annotations

import sys
from pathlib import Path

from pnc.errors import did_you_mean, error
from pnc.model import Model


def plant_options_used(args) -> list[str]:
    """The options that only a run with a physics plant understands."""
    return [option for option, name in (("--video", "video"), ("--plant-block", "plant_block"),
                                         ("--video-speed", "video_speed"), ("--robot", "robot"))
            if getattr(args, name, None)]


def robot_of(model: Model, args):
    from pnc.simulation.robot import JOINTS_FILE, check_against_model, load_robot, robot_path

    given = getattr(args, "robot", None)
    path = Path(given) / JOINTS_FILE if given and Path(given).is_dir() else Path(given) if given else robot_path(args.path)
    if path is None:
        raise error(f"--plant mujoco needs a robot beside the model: robot/{JOINTS_FILE} next to its files",
                    hint="see models/humanoid/robot/, or name one with --robot DIR")
    robot = load_robot(path)
    check_against_model(robot, model)
    return robot


def blocks_of(robot, model: Model, args) -> list[tuple[str, int]]:
    """--plant-block JOINT@T: (joint, tick) pairs."""
    from pnc.frontend.tokens import parse_time

    out = []
    for item in getattr(args, "plant_block", None) or []:
        joint, at, when = item.partition("@")
        if not at or not when:
            raise error(f"--plant-block expects JOINT@T (a joint and a time in TU), got {item!r}",
                        hint="for example --plant-block HN.alpha@200")
        if joint not in robot.names:
            raise error(f"--plant-block: '{joint}' is not a joint of the robot", hint=did_you_mean(joint, robot.names))
        out.append((joint, parse_time(when, model.precision, "--plant-block")))
    return out


def _speed(args) -> float:
    text = getattr(args, "video_speed", None) or "1"
    try:
        speed = float(text)
    except ValueError:
        speed = 0.0
    if not 0 < speed < 1e6:
        raise error(f"--video-speed expects a number above 0 (2: twice as fast as the robot), got {text!r}")
    return speed


def simulate_with_plant(model: Model, args, until: int, pushes, arrivals):
    """Run the controller with the MuJoCo plant; write --angles, --plot and
    --video; print the arrival of every command on stderr.  Returns the run."""
    from pnc.pipeline import python_controller
    from pnc.reports.plots import check_options
    from pnc.simulation.mujoco_plant import MujocoPlant, VideoRecorder
    from pnc.simulation.plant import run_with_plant
    from pnc.simulation.run import Watch

    robot = robot_of(model, args)
    blocks = blocks_of(robot, model, args)
    if getattr(args, "plot", None):
        check_options(model, args.plot)
    program, controller = python_controller(model, grow=True)  # as pnc simulate without a plant runs
    initial = {row.name: row.initial / model.tick_scale() for row in program.variables}
    plant = MujocoPlant(robot, model.tick_scale(), [initial[name] for name in robot.names])
    for joint, tick in blocks:
        plant.block(joint, tick)
    video = VideoRecorder(plant, args.video, _speed(args)) if getattr(args, "video", None) else None
    watch = Watch(getattr(args, "max_events", None), getattr(args, "max_memory", None))
    plant_run = run_with_plant(program, controller, plant, until, pushes, arrivals,
                               observers=[video] if video else [], watch=watch)
    _write_outputs(model, robot, plant, plant_run, args, video)
    return plant_run.run


def _write_outputs(model: Model, robot, plant, plant_run, args, video) -> None:
    from pnc.output import write_atomically
    from pnc.simulation.plant import arrivals, samples_csv

    if getattr(args, "angles", None):
        write_atomically(args.angles, samples_csv(plant_run, model.precision))
    found = arrivals(plant_run, {j.name: j.module for j in robot.joints if j.module}, model.tick_scale())
    if getattr(args, "plot", None):
        from pnc.reports.plots import plot_tracking

        plot_tracking(model, plant_run, args.plot, found, plant.blocked)
    if video is not None:
        video.save()
    _print_arrivals(model, found, plant.blocked)


def _print_arrivals(model: Model, found, blocked: dict[str, int]) -> None:
    from pnc.simulation.plant import ARRIVAL_TOLERANCE
    from pnc.simulation.trajectory import format_decimal

    def tu(tick: int) -> str:
        return format_decimal(tick, model.precision)

    checked = [a for a in found if not a.superseded]
    late = [a for a in checked if not a.arrived]
    worst = max((a.error for a in checked), default=0.0)
    print(f"pnc: plant: {len(checked)} command(s) checked, {len(checked) - len(late)} arrived within "
          f"{ARRIVAL_TOLERANCE:g}° of the target after the settling time (worst {worst:.3f}°)"
          + (f"; {len(found) - len(checked)} superseded by the joint's next command" if len(found) > len(checked)
             else ""), file=sys.stderr)
    for a in late:
        why = f" (blocked at {tu(blocked[a.joint])} TU)" if a.joint in blocked else ""
        print(f"pnc: plant: warning: {a.joint} did not arrive at {a.target:g}° by {tu(a.deadline)} TU: "
              f"measured {a.measured:.3f}°{why}", file=sys.stderr)
